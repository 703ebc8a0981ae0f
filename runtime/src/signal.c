/* signal.c - input signals of a simulation (step, pulse, doublet, 3-2-1-1, sine, chirp, sampled table): values and jump times. */
#include "sim_internal.h"

#include <math.h>
#include <string.h>

static const char *const kind_names[] = {"step", "pulse", "doublet", "3211", "sine", "chirp", "csv"};

const char *aerolin_signal_kind_name(int kind)
{
    if (kind < 0 || kind > AEROLIN_SIGNAL_TABLE)
        return NULL;
    return kind_names[kind];
}

/* Linear interpolation in a sampled signal, the end values held outside. */
static double table_value(const aerolin_signal *s, double t)
{
    int n = s->nsamples;
    if (n <= 0)
        return 0.0;
    if (t <= s->t[0])
        return s->value[0];
    if (t >= s->t[n - 1])
        return s->value[n - 1];
    int lo = 0, hi = n - 1; /* t[lo] < t < t[hi] */
    while (hi - lo > 1) {
        int mid = lo + (hi - lo) / 2;
        if (s->t[mid] <= t)
            lo = mid;
        else
            hi = mid;
    }
    double w = (t - s->t[lo]) / (s->t[hi] - s->t[lo]);
    return s->value[lo] + w * (s->value[hi] - s->value[lo]);
}

/* +amp, -amp, +amp, -amp over 3, 2, 1, 1 widths. */
static double value_3211(const aerolin_signal *s, double tau)
{
    static const double edges[] = {3.0, 5.0, 6.0, 7.0};
    for (int k = 0; k < 4; k++)
        if (tau < edges[k] * s->width)
            return k % 2 == 0 ? s->amp : -s->amp;
    return 0.0;
}

double aerolin_signal_value(const aerolin_signal *s, double t)
{
    if (!s)
        return 0.0;
    const double two_pi = 6.283185307179586476925286766559;
    double tau = t - s->start;
    switch (s->kind) {
    case AEROLIN_SIGNAL_STEP:
        return tau >= 0.0 ? s->amp : 0.0;
    case AEROLIN_SIGNAL_PULSE:
        return tau >= 0.0 && tau < s->width ? s->amp : 0.0;
    case AEROLIN_SIGNAL_DOUBLET:
        if (tau < 0.0 || tau >= 2.0 * s->width)
            return 0.0;
        return tau < s->width ? s->amp : -s->amp;
    case AEROLIN_SIGNAL_3211:
        return tau >= 0.0 ? value_3211(s, tau) : 0.0;
    case AEROLIN_SIGNAL_SINE:
        if (tau < 0.0 || (s->duration > 0.0 && tau >= s->duration))
            return 0.0;
        return s->amp * sin(two_pi * s->freq * tau + s->phase);
    case AEROLIN_SIGNAL_CHIRP:
        if (tau < 0.0 || tau >= s->duration)
            return 0.0;
        return s->amp *
               sin(two_pi * (s->freq * tau + (s->freq_end - s->freq) * tau * tau / (2.0 * s->duration)));
    case AEROLIN_SIGNAL_TABLE:
        return table_value(s, t);
    default:
        return 0.0;
    }
}

int rt_signal_jumps(const aerolin_signal *s, double *times)
{
    switch (s->kind) {
    case AEROLIN_SIGNAL_STEP:
        times[0] = s->start;
        return 1;
    case AEROLIN_SIGNAL_PULSE:
        times[0] = s->start, times[1] = s->start + s->width;
        return 2;
    case AEROLIN_SIGNAL_DOUBLET:
        times[0] = s->start, times[1] = s->start + s->width, times[2] = s->start + 2.0 * s->width;
        return 3;
    case AEROLIN_SIGNAL_3211: {
        static const double edges[] = {0.0, 3.0, 5.0, 6.0, 7.0};
        for (int k = 0; k < 5; k++)
            times[k] = s->start + edges[k] * s->width;
        return 5;
    }
    case AEROLIN_SIGNAL_SINE:
        times[0] = s->start;
        if (s->duration > 0.0) {
            times[1] = s->start + s->duration;
            return 2;
        }
        return 1;
    case AEROLIN_SIGNAL_CHIRP:
        times[0] = s->start, times[1] = s->start + s->duration;
        return 2;
    case AEROLIN_SIGNAL_TABLE:
        /* the ends are kinks; interior samples are kinks too, but a restart at each would
         * cost more than CVODE's error control spends on them */
        times[0] = s->t[0];
        times[1] = s->t[s->nsamples - 1];
        return s->nsamples > 1 ? 2 : 1;
    default:
        return 0;
    }
}

const char *rt_signal_invalid(const aerolin_model *m, const aerolin_signal *s)
{
    if (s->input < 0 || s->input >= m->nu)
        return "input index out of range";
    if (s->kind < 0 || s->kind > AEROLIN_SIGNAL_TABLE)
        return "unknown signal kind";
    double v[] = {s->amp, s->start, s->width, s->freq, s->freq_end, s->duration, s->phase};
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++)
        if (!isfinite(v[i]))
            return "a parameter is not finite";
    if (s->kind != AEROLIN_SIGNAL_TABLE && s->start < 0.0)
        return "start must be >= 0";
    switch (s->kind) {
    case AEROLIN_SIGNAL_PULSE:
    case AEROLIN_SIGNAL_DOUBLET:
    case AEROLIN_SIGNAL_3211:
        if (!(s->width > 0.0))
            return "width must be > 0";
        break;
    case AEROLIN_SIGNAL_SINE:
        if (!(s->freq > 0.0))
            return "freq must be > 0";
        if (s->duration < 0.0)
            return "duration must be >= 0";
        break;
    case AEROLIN_SIGNAL_CHIRP:
        if (!(s->freq > 0.0) || !(s->freq_end > 0.0))
            return "f0 and f1 must be > 0";
        if (!(s->duration > 0.0))
            return "duration must be > 0";
        break;
    case AEROLIN_SIGNAL_TABLE:
        if (s->nsamples < 1 || !s->t || !s->value)
            return "a table signal needs at least one sample";
        for (int i = 0; i < s->nsamples; i++) {
            if (!isfinite(s->t[i]) || !isfinite(s->value[i]))
                return "a sample is not finite";
            if (i > 0 && !(s->t[i] > s->t[i - 1]))
                return "sample times must increase strictly";
        }
        break;
    default:
        break;
    }
    return NULL;
}
