/* test_response.c - aerolin_response against closed forms: first-order and second-order step and impulse responses, a rotation's initial-condition response, D in the step output, the sample count, bad input and overflow. */
/*
 * Usage: linear_response [DUMP]
 * With DUMP, writes a 4-state system and its step response (one line: n, A, b, c, d, nsamples,
 * then t and y per sample, %.17g) for check_response_scipy.py (scipy.signal.step).
 */
#include "aerolin.h"
#include "refcheck.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

/* column col of a response table with rows samples */
#define AT(out, rows, k, col) ((out)[(k) + (long)(col) * (rows)])

static double worst_error(const double *got, long rows, int col, double (*want)(double, const double *),
                          const double *par)
{
    double worst = 0.0;
    for (long k = 0; k < rows; k++) {
        double e = fabs(AT(got, rows, k, col) - want(AT(got, rows, k, 0), par));
        if (!(e <= worst))
            worst = e;
    }
    return worst;
}

/* x' = -a x + b u, y = c x + d u; par = {a, b, c, d, amplitude} */
static double first_step_x(double t, const double *p) { return p[4] * p[1] / p[0] * (1 - exp(-p[0] * t)); }
static double first_step_y(double t, const double *p) { return p[2] * first_step_x(t, p) + p[3] * p[4]; }
static double first_impulse_x(double t, const double *p) { return p[4] * p[1] * exp(-p[0] * t); }

static void first_order(void)
{
    const double a = 0.8, b = 2.0, c = 3.0, d = 0.5, amp = 1.5;
    const double A[1] = {-a}, B[1] = {b}, C[1] = {c}, D[1] = {d}, par[5] = {a, b, c, d, amp};
    aerolin_response_spec spec = {AEROLIN_RESPONSE_STEP, 0, amp, NULL, 0.05, 10.0};
    long rows = aerolin_response_samples(&spec);
    double *out = malloc((size_t)rows * 3 * sizeof(double));
    int st = aerolin_response(1, 1, 1, A, B, C, D, &spec, out);
    rc_check(rows == 201 && st == AEROLIN_OK && fabs(AT(out, rows, rows - 1, 0) - 10.0) <= 1e-12,
             "first order step: 201 samples, t from 0 to 10");
    double ex = worst_error(out, rows, 1, first_step_x, par), ey = worst_error(out, rows, 2, first_step_y, par);
    rc_check(ex <= 1e-13 && ey <= 1e-13 && AT(out, rows, 0, 2) == d * amp,
             "first order step: x = (A b/a)(1 - e^-at) within %.3g, y = c x + d A within %.3g, y(0) = d A",
             ex, ey);
    spec.kind = AEROLIN_RESPONSE_IMPULSE;
    st = aerolin_response(1, 1, 1, A, B, C, D, &spec, out);
    ex = worst_error(out, rows, 1, first_impulse_x, par);
    rc_check(st == AEROLIN_OK && ex <= 1e-13 && fabs(AT(out, rows, 5, 2) - c * AT(out, rows, 5, 1)) <= 1e-15,
             "first order impulse: x = A b e^-at within %.3g, y = c x (no D delta term)", ex);
    free(out);
}

/* w^2 / (s^2 + 2 zeta w s + w^2) as x1' = x2, x2' = -w^2 x1 - 2 zeta w x2 + w^2 u, y = x1 */
static double second_step(double t, const double *p)
{
    double z = p[0], w = p[1], wd = w * sqrt(1 - z * z);
    return 1 - exp(-z * w * t) * (cos(wd * t) + z / sqrt(1 - z * z) * sin(wd * t));
}
static double second_impulse(double t, const double *p)
{
    double z = p[0], w = p[1], wd = w * sqrt(1 - z * z);
    return w / sqrt(1 - z * z) * exp(-z * w * t) * sin(wd * t);
}

static void second_order(void)
{
    const double zeta = 0.3, w = 2.5, par[2] = {zeta, w};
    const double A[4] = {0, -w * w, 1, -2 * zeta * w}, B[2] = {0, w * w}, C[2] = {1, 0}, D[1] = {0};
    aerolin_response_spec spec = {AEROLIN_RESPONSE_STEP, 0, 1.0, NULL, 0.01, 12.0};
    long rows = aerolin_response_samples(&spec);
    double *out = malloc((size_t)rows * 4 * sizeof(double));
    int st = aerolin_response(2, 1, 1, A, B, C, D, &spec, out);
    double e = worst_error(out, rows, 3, second_step, par);
    rc_check(st == AEROLIN_OK && rows == 1201 && e <= 1e-12,
             "second order step (zeta 0.3, w 2.5): y = 1 - e^{-zwt}(cos + ...) within %.3g", e);
    spec.kind = AEROLIN_RESPONSE_IMPULSE;
    st = aerolin_response(2, 1, 1, A, B, C, D, &spec, out);
    e = worst_error(out, rows, 3, second_impulse, par);
    rc_check(st == AEROLIN_OK && e <= 1e-12, "second order impulse: y = w/sqrt(1-z^2) e^{-zwt} sin(wd t) within %.3g", e);
    free(out);
}

static double rot_cos(double t, const double *p) { return p[1] * cos(p[0] * t); }
static double rot_sin(double t, const double *p) { return -p[1] * sin(p[0] * t); }

static void initial_condition(void)
{
    const double w = 1.3, x0[2] = {0.4, 0.0}, par[2] = {w, 0.4};
    const double A[4] = {0, -w, w, 0}; /* x1' = w x2, x2' = -w x1 */
    aerolin_response_spec spec = {AEROLIN_RESPONSE_INITIAL, 99, NAN, x0, 0.1, 100.0};
    long rows = aerolin_response_samples(&spec);
    double *out = malloc((size_t)rows * 3 * sizeof(double));
    int st = aerolin_response(2, 0, 0, A, NULL, NULL, NULL, &spec, out);
    double e1 = worst_error(out, rows, 1, rot_cos, par), e2 = worst_error(out, rows, 2, rot_sin, par);
    rc_check(st == AEROLIN_OK && rows == 1001 && e1 <= 1e-12 && e2 <= 1e-12,
             "initial condition of a rotation over 1000 steps: x = 0.4 (cos wt, -sin wt) within %.3g, %.3g "
             "(input and amplitude ignored)", e1, e2);
    free(out);
}

static void samples_and_errors(void)
{
    aerolin_response_spec spec = {AEROLIN_RESPONSE_STEP, 0, 1.0, NULL, 0.1, 1.05};
    rc_check(aerolin_response_samples(&spec) == 11, "duration 1.05, dt 0.1: 11 samples");
    spec.duration = 0.3; /* 0.3 / 0.1 = 2.9999999999999996: the slack still reaches t = 0.3 */
    rc_check(aerolin_response_samples(&spec) == 4, "duration 0.3, dt 0.1: 4 samples");
    spec.dt = 0.0;
    rc_check(aerolin_response_samples(&spec) == -1, "dt 0: -1");
    spec.dt = 1e-12;
    spec.duration = 1e6;
    rc_check(aerolin_response_samples(&spec) == -1, "10^18 samples: -1");
    const double A[1] = {-1}, B[1] = {1};
    double out[64];
    aerolin_response_spec s2 = {AEROLIN_RESPONSE_STEP, 1, 1.0, NULL, 0.1, 1.0};
    rc_check(aerolin_response(1, 1, 0, A, B, NULL, NULL, &s2, out) == AEROLIN_ERR_ARGUMENT,
             "input index 1 of 1 input: ERR_ARGUMENT");
    s2.input = 0;
    s2.kind = 7;
    rc_check(aerolin_response(1, 1, 0, A, B, NULL, NULL, &s2, out) == AEROLIN_ERR_ARGUMENT,
             "unknown kind: ERR_ARGUMENT");
    s2.kind = AEROLIN_RESPONSE_STEP;
    s2.amplitude = INFINITY;
    rc_check(aerolin_response(1, 1, 0, A, B, NULL, NULL, &s2, out) == AEROLIN_ERR_VALUE,
             "infinite amplitude: ERR_VALUE");
    const double Aunstable[1] = {800.0};
    s2.amplitude = 1.0;
    rc_check(aerolin_response(1, 1, 0, Aunstable, B, NULL, NULL, &s2, out) == AEROLIN_NONFINITE,
             "x' = 800 x overflows within 1 s: NONFINITE");
    rc_check(aerolin_response_kind_from_name("impulse") == AEROLIN_RESPONSE_IMPULSE &&
                 aerolin_response_kind_from_name("ramp") == -1 &&
                 aerolin_response_kind_name(AEROLIN_RESPONSE_INITIAL) != NULL,
             "kind names");
}

static int dump(const char *path)
{
    const int n = 4;
    const double A[16] = {-0.5, 0.2, 0.0, 1.0, 1.0, -1.5, 0.3, 0.0, 0.0, -2.0, -0.2, 0.1, 0.0, 0.4, 0.0, -3.0};
    const double B[4] = {1.0, 0.0, 0.5, -1.0}, C[4] = {0.3, -1.0, 2.0, 0.5}, D[1] = {0.25};
    aerolin_response_spec spec = {AEROLIN_RESPONSE_STEP, 0, 1.0, NULL, 0.05, 8.0};
    long rows = aerolin_response_samples(&spec);
    double *out = malloc((size_t)rows * (1 + n + 1) * sizeof(double));
    int st = out ? aerolin_response(n, 1, 1, A, B, C, D, &spec, out) : -99;
    FILE *f = fopen(path, "w");
    if (st != AEROLIN_OK || !f) {
        free(out);
        if (f)
            fclose(f);
        return rc_check(0, "dump %s", path);
    }
    fprintf(f, "%d", n);
    for (int i = 0; i < 16; i++)
        fprintf(f, " %.17g", A[i]);
    for (int i = 0; i < 4; i++)
        fprintf(f, " %.17g", B[i]);
    for (int i = 0; i < 4; i++)
        fprintf(f, " %.17g", C[i]);
    fprintf(f, " %.17g %ld", D[0], rows);
    for (long k = 0; k < rows; k++)
        fprintf(f, " %.17g %.17g", AT(out, rows, k, 0), AT(out, rows, k, 1 + n));
    fprintf(f, "\n");
    free(out);
    return rc_check(fclose(f) == 0, "wrote %s", path);
}

int main(int argc, char **argv)
{
    first_order();
    second_order();
    initial_condition();
    samples_and_errors();
    if (argc > 1)
        dump(argv[1]);
    return rc_summary();
}
