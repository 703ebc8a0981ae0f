/* test_sim.c - the nonlinear simulation on hand models: closed-form step response (implicit xdot), stiffness, domain stops, limits, signals and specs. */
#include "aerolin.h"
#include "domain.h"
#include "lag.h"
#include "oscillator.h"
#include "rt_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const double pi = 3.14159265358979323846;

/* The column of a result by name, or -1. */
static int column(const aerolin_sim_result *r, const char *name)
{
    for (int c = 0; c < r->cols; c++)
        if (strcmp(r->col_names[c], name) == 0)
            return c;
    return -1;
}

static double at(const aerolin_sim_result *r, int row, int col)
{
    return r->data[row + (size_t)col * (size_t)r->rows];
}

/* x(tau) of x'' + 2 zeta wn x' + wn^2 x = A/M from rest (tau >= 0), and its rate. */
static void step_response(double A, double M, double wn, double zeta, double tau, double *x,
                          double *v)
{
    double wd = wn * sqrt(1 - zeta * zeta), s = zeta * wn, e = exp(-s * tau);
    double xf = A / (M * wn * wn);
    *x = xf * (1 - e * (cos(wd * tau) + s / wd * sin(wd * tau)));
    *v = xf * e * (wn * wn / wd) * sin(wd * tau);
}

/* Step F = 0.5 N at t = 1 s: x, v and the output der(v) against the closed form, the applied
 * input column, and what CVODE reports. */
static void test_closed_form(void)
{
    aerolin_ws *ws = aerolin_ws_create(&oscillator_model);
    aerolin_sim *s = aerolin_sim_create(ws);
    EXPECT(ws && s, "create");
    if (!s)
        return;
    EXPECT_STATUS(aerolin_sim_add_input(s, "F=step:amp=0.5,start=1"), AEROLIN_OK, NULL);
    aerolin_sim_options o;
    aerolin_sim_options_init(&o);
    EXPECT(o.rtol == 1e-8 && o.dt == 0.01, "documented defaults");
    o.duration = 8.0;
    o.dt = 0.05;
    double x0[2] = {0, 0}, u0[1] = {0};
    aerolin_sim_result r;
    int rc = aerolin_sim_run(s, x0, u0, NULL, &o, &r);
    EXPECT(rc == AEROLIN_OK && r.stop == AEROLIN_SIM_DONE, "run: %d %s", rc, r.message);
    EXPECT(r.rows == 161 && r.cols == 1 + 2 + 1 + 1, "rows %d cols %d", r.rows, r.cols);
    int cx = column(&r, "x"), cv = column(&r, "v"), ca = column(&r, "acc"), cF = column(&r, "F");
    EXPECT(cx == 1 && cv == 2 && ca == 3 && cF == 4, "columns t, states, outputs, inputs");
    EXPECT(strcmp(r.col_units[0], "s") == 0 && strcmp(r.col_units[cx], "m") == 0, "units");
    double worst_x = 0, worst_v = 0, worst_a = 0;
    for (int k = 0; k < r.rows; k++) {
        double t = at(&r, k, 0), tau = t - 1.0, xe = 0, ve = 0;
        if (tau >= 0)
            step_response(0.5, 1.0, 2.0, 0.2, tau, &xe, &ve);
        double ae = (t >= 1.0 ? 0.5 : 0.0) - 4 * xe - 0.8 * ve; /* M = 1 */
        worst_x = fmax(worst_x, fabs(at(&r, k, cx) - xe));
        worst_v = fmax(worst_v, fabs(at(&r, k, cv) - ve));
        worst_a = fmax(worst_a, fabs(at(&r, k, ca) - ae));
        EXPECT(at(&r, k, cF) == (t >= 1.0 ? 0.5 : 0.0), "F(%g) = %g", t, at(&r, k, cF));
        EXPECT_CLOSE(t, 0.05 * k, 1e-12, 1.0);
    }
    /* x_final = A/k = 0.125 m: 2e-6 of it is the global error rtol 1e-8 allows over the run's
     * 200 steps (CVODE controls the local error), far below any modelling error */
    EXPECT(worst_x < 2.5e-7 && worst_v < 5e-7 && worst_a < 1e-6,
           "closed form: |dx| %.3g |dv| %.3g |dacc| %.3g", worst_x, worst_v, worst_a);
    EXPECT(r.steps > 0 && r.rhs_evals >= r.steps && r.jac_evals > 0 && r.restarts == 1,
           "stats: steps %ld rhs %ld jac %ld restarts %ld", r.steps, r.rhs_evals, r.jac_evals,
           r.restarts);
    EXPECT(r.model_f_calls > r.rhs_evals, "an implicit model resolves xd by Newton: %ld f calls",
           r.model_f_calls);
    /* A duration off the output grid ends with a sample at the duration itself. */
    aerolin_sim_options o2 = o;
    o2.duration = 1.07;
    o2.dt = 0.1;
    rc = aerolin_sim_run(s, x0, u0, NULL, &o2, &r);
    EXPECT(rc == AEROLIN_OK && r.rows == 12 && at(&r, 10, 0) == 1.0 && at(&r, 11, 0) == 1.07,
           "off-grid duration: %d rows, last t %g", r.rows, r.rows ? at(&r, r.rows - 1, 0) : -1.0);
    rc = aerolin_sim_run(s, x0, u0, NULL, &o, &r);
    /* The same run again on the same sim reproduces itself exactly. */
    double x_last = at(&r, r.rows - 1, cx);
    rc = aerolin_sim_run(s, x0, u0, NULL, &o, &r);
    EXPECT(rc == AEROLIN_OK && at(&r, r.rows - 1, cx) == x_last, "rerun");
    aerolin_sim_free(s);
    aerolin_ws_free(ws);
}

/* A 1 ms lag: BDF with the Jacobian takes far fewer steps than the explicit stability limit
 * (10 s / (2.8 ms) ~ 3600), and the response is the lag-free oscillator's to within the delay. */
static void test_stiff(void)
{
    aerolin_ws *ws = aerolin_ws_create(&lag_model);
    aerolin_sim *s = aerolin_sim_create(ws);
    if (!s)
        return;
    aerolin_sim_add_input(s, "cmd=step:amp=0.5,start=1");
    aerolin_sim_options o;
    aerolin_sim_options_init(&o);
    o.duration = 10.0;
    o.rtol = 1e-6;
    double x0[3] = {0, 0, 0}, u0[1] = {0};
    aerolin_sim_result r;
    int rc = aerolin_sim_run(s, x0, u0, NULL, &o, &r);
    EXPECT(rc == AEROLIN_OK, "%s", r.message);
    EXPECT(r.steps < 1000, "stiff lag: %ld steps (explicit stability bound ~3600)", r.steps);
    double worst = 0;
    for (int k = 0; k < r.rows; k++) {
        double tau = at(&r, k, 0) - 1.0, xe = 0, ve = 0;
        if (tau >= 0)
            step_response(0.5, 1.0, 2.0, 0.2, tau, &xe, &ve);
        worst = fmax(worst, fabs(at(&r, k, 1) - xe));
    }
    EXPECT(worst < 5e-3 * 0.125, "lagged vs lag-free response: %.3g m", worst);
    aerolin_sim_free(s);
    aerolin_ws_free(ws);
}

/* der(y) = sqrt(1 - s) with s = t: no step passes t = 1; the stop names f[y] and the time. */
static void test_domain(void)
{
    aerolin_ws *ws = aerolin_ws_create(&domain_model);
    aerolin_sim *s = aerolin_sim_create(ws);
    if (!s)
        return;
    aerolin_sim_options o;
    aerolin_sim_options_init(&o);
    o.duration = 3.0;
    o.dt = 0.1;
    double x0[2] = {0, 0}, u0[1] = {1};
    aerolin_sim_result r;
    int rc = aerolin_sim_run(s, x0, u0, NULL, &o, &r);
    EXPECT(rc == AEROLIN_NONFINITE && r.stop == AEROLIN_SIM_NONFINITE, "status %d stop %d: %s", rc,
           r.stop, r.message);
    /* the first thing to go non-finite is f[y] = NaN past t = 1, or d/ds of sqrt(1 - s) at 1 */
    EXPECT(strstr(r.message, "f[y] is NaN") || strstr(r.message, "fx[y][s] is Inf"),
           "names the element: %s", r.message);
    double t_msg = -1;
    const char *at_t = strstr(r.message, "at t = ");
    if (at_t)
        t_msg = atof(at_t + 7);
    EXPECT(fabs(t_msg - 1.0) < 1e-3, "time in the message %g (expected 1): %s", t_msg, r.message);
    /* the samples before the stop are kept: t = 0 .. 1.0 (11 rows), y = (2/3)(1 - (1-t)^1.5) */
    EXPECT(r.rows >= 10 && r.rows <= 11, "%d rows kept", r.rows);
    for (int k = 0; k < r.rows; k++) {
        double t = at(&r, k, 0);
        EXPECT(fabs(at(&r, k, 2) - 2.0 / 3.0 * (1 - pow(1 - t, 1.5))) < 1e-5, "y(%g)", t);
    }
    /* A limit on an output stops at the first sample past it. */
    EXPECT_STATUS(aerolin_sim_set_limit(s, "room", 0.25, HUGE_VAL), AEROLIN_OK, NULL);
    rc = aerolin_sim_run(s, x0, u0, NULL, &o, &r);
    EXPECT(rc == AEROLIN_DOMAIN && r.stop == AEROLIN_SIM_LIMIT, "limit: %d %s", rc, r.message);
    EXPECT_CONTAINS(r.message, "at t = 0.8 s: output room = 0.2 m is below its limit 0.25 m");
    EXPECT(r.rows == 9, "rows up to the breaking sample: %d", r.rows);
    EXPECT_STATUS(aerolin_sim_set_limit(s, "nosuch", 0, 1), AEROLIN_ERR_UNKNOWN, NULL);
    EXPECT_STATUS(aerolin_sim_set_limit(s, "s", 2, 1), AEROLIN_ERR_VALUE, NULL);
    aerolin_sim_free(s);
    aerolin_ws_free(ws);
}

/* Each kind's value at chosen times (the definitions of aerolin.h), by hand. */
static void test_signal_values(void)
{
    aerolin_ws *ws = aerolin_ws_create(&oscillator_model);
    aerolin_sim *s = aerolin_sim_create(ws);
    if (!s)
        return;
    const char *specs[] = {"F=pulse:amp=2,start=1,width=0.5",
                           "F=doublet:amp=1,width=2,start=1",
                           "F=3-2-1-1:amp=1,width=0.5",
                           "F=sine:amp=3,freq=0.25Hz,start=1s,duration=4,phase=90deg",
                           "F=chirp:amp=1,f0=0.5,f1=1.5,duration=2",
                           "F = step : amp = -1 , start = 2"};
    for (int i = 0; i < 6; i++)
        EXPECT_STATUS(aerolin_sim_add_input(s, specs[i]), AEROLIN_OK, NULL);
    EXPECT(aerolin_sim_nsignals(s) == 6, "six signals");
    const aerolin_signal *p = aerolin_sim_signal(s, 0), *d = aerolin_sim_signal(s, 1),
                         *q = aerolin_sim_signal(s, 2), *sn = aerolin_sim_signal(s, 3),
                         *ch = aerolin_sim_signal(s, 4), *st = aerolin_sim_signal(s, 5);
    EXPECT(aerolin_signal_value(p, 0.99) == 0 && aerolin_signal_value(p, 1.0) == 2 &&
               aerolin_signal_value(p, 1.49) == 2 && aerolin_signal_value(p, 1.5) == 0,
           "pulse");
    EXPECT(aerolin_signal_value(d, 2.9) == 1 && aerolin_signal_value(d, 3.0) == -1 &&
               aerolin_signal_value(d, 4.99) == -1 && aerolin_signal_value(d, 5.0) == 0,
           "doublet");
    double q_want[] = {1, 1, 1, -1, -1, 1, -1, 0}; /* at 0.25, 0.75, ... 3.75 */
    for (int k = 0; k < 8; k++)
        EXPECT(aerolin_signal_value(q, 0.25 + 0.5 * k) == q_want[k], "3211 at %g", 0.25 + 0.5 * k);
    EXPECT_CLOSE(aerolin_signal_value(sn, 1.0), 3.0, 1e-15, 1.0);  /* sin(90 deg) */
    EXPECT_CLOSE(aerolin_signal_value(sn, 2.0), 0.0, 1e-15, 1.0);  /* quarter period: cos */
    EXPECT(aerolin_signal_value(sn, 5.0) == 0 && aerolin_signal_value(sn, 0.5) == 0, "sine span");
    /* chirp phase 2 pi (0.5 t + 0.25 t^2): at t = 1, 0.75 turns = -1 */
    EXPECT_CLOSE(aerolin_signal_value(ch, 1.0), -1.0, 1e-14, 1.0);
    EXPECT(aerolin_signal_value(st, 1.9) == 0 && aerolin_signal_value(st, 2) == -1, "step");
    /* deviations add up per input */
    double du[1];
    aerolin_sim_input_deviation(s, 2.0, du);
    double sum = 0;
    for (int i = 0; i < 6; i++)
        sum += aerolin_signal_value(aerolin_sim_signal(s, i), 2.0);
    EXPECT(du[0] == sum, "deviation %g vs %g", du[0], sum);

    /* a CSV time series: header, comment, linear between samples, ends held */
    const char *path = "sim_signal_test.csv";
    FILE *f = fopen(path, "w");
    if (f) {
        fputs("t, F\n# a comment\n0, 0\n1, 2\n3 ; -2\n", f);
        fclose(f);
    }
    aerolin_sim_clear(s);
    EXPECT_STATUS(aerolin_sim_add_input(s, "F=csv:file=sim_signal_test.csv"), AEROLIN_OK, NULL);
    const aerolin_signal *c = aerolin_sim_signal(s, 0);
    EXPECT(c && c->nsamples == 3, "3 samples");
    EXPECT(aerolin_signal_value(c, 0.5) == 1 && aerolin_signal_value(c, 2) == 0 &&
               aerolin_signal_value(c, -1) == 0 && aerolin_signal_value(c, 9) == -2,
           "csv interpolation");
    remove(path);
    /* the same as a struct: the samples are copied, the caller's arrays may go */
    double ts[2] = {0, 2}, vs[2] = {1, 3};
    aerolin_signal tab = {.kind = AEROLIN_SIGNAL_TABLE, .input = 0, .nsamples = 2, .t = ts, .value = vs};
    EXPECT_STATUS(aerolin_sim_add_signal(s, &tab), AEROLIN_OK, NULL);
    ts[1] = vs[1] = 0;
    EXPECT(aerolin_signal_value(aerolin_sim_signal(s, 1), 1.0) == 2, "table signal copied");
    tab.t = vs, tab.value = ts; /* times 1, 0: not increasing */
    EXPECT(aerolin_sim_add_signal(s, &tab) == AEROLIN_ERR_VALUE, "bad table refused");
    EXPECT_CONTAINS(aerolin_sim_message(s), "sample times must increase strictly");
    aerolin_sim_free(s);
    aerolin_ws_free(ws);
}

/* Bad specs: each refused with a status and a message quoting the spec and saying what is wrong. */
static void test_bad_specs(void)
{
    aerolin_ws *ws = aerolin_ws_create(&oscillator_model);
    aerolin_sim *s = aerolin_sim_create(ws);
    if (!s)
        return;
    struct {
        const char *spec;
        int status;
        const char *says;
    } bad[] = {
        {"G=step:amp=1", AEROLIN_ERR_UNKNOWN, "'G' is not an input of model oscillator (inputs: F)"},
        {"F", AEROLIN_ERR_VALUE, "expected INPUT=KIND"},
        {"F=ramp:amp=1", AEROLIN_ERR_VALUE, "unknown signal 'ramp'"},
        {"F=step", AEROLIN_ERR_VALUE, "step needs amp="},
        {"F=doublet:amp=1", AEROLIN_ERR_VALUE, "doublet needs width="},
        {"F=doublet:amp=1,width=0", AEROLIN_ERR_VALUE, "width must be > 0"},
        {"F=step:amp=1deg", AEROLIN_ERR_VALUE, "input F is in N, not an angle"},
        {"F=step:amp=x1", AEROLIN_ERR_VALUE, "amp=x1 is not a number"},
        {"F=step:amp=1,amp=2", AEROLIN_ERR_VALUE, "key amp given twice"},
        {"F=step:amp=1,width=2", AEROLIN_ERR_VALUE, "step takes no key 'width'"},
        {"F=step:amp=1,start=-1", AEROLIN_ERR_VALUE, "start must be >= 0"},
        {"F=chirp:amp=1,f0=1,f1=2", AEROLIN_ERR_VALUE, "chirp needs duration="},
        {"F=csv:file=/nonexistent/x.csv", AEROLIN_ERR_IO, "cannot open /nonexistent/x.csv"},
        {"F=csv", AEROLIN_ERR_VALUE, "csv needs file=PATH"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        int rc = aerolin_sim_add_input(s, bad[i].spec);
        EXPECT(rc == bad[i].status, "%s: status %d", bad[i].spec, rc);
        char quoted[128];
        snprintf(quoted, sizeof quoted, "input spec '%s': ", bad[i].spec);
        EXPECT_CONTAINS(aerolin_sim_message(s), quoted);
        EXPECT_CONTAINS(aerolin_sim_message(s), bad[i].says);
    }
    EXPECT(aerolin_sim_nsignals(s) == 0, "nothing added");
    /* a csv file with a broken line names the file and the line */
    FILE *f = fopen("sim_bad_test.csv", "w");
    if (f) {
        fputs("0, 1\n1, 2, 3\n", f);
        fclose(f);
    }
    EXPECT(aerolin_sim_add_input(s, "F=csv:file=sim_bad_test.csv") == AEROLIN_ERR_VALUE, "bad csv");
    EXPECT_CONTAINS(aerolin_sim_message(s), "sim_bad_test.csv:2: expected two numbers");
    remove("sim_bad_test.csv");
    /* bad options and initial points */
    aerolin_sim_options o;
    aerolin_sim_options_init(&o);
    double x0[2] = {0, NAN}, u0[1] = {0};
    aerolin_sim_result r;
    EXPECT(aerolin_sim_run(s, x0, u0, NULL, &o, &r) == AEROLIN_ERR_VALUE && r.rows == 0,
           "duration 0 refused");
    o.duration = 1;
    EXPECT(aerolin_sim_run(s, x0, u0, NULL, &o, &r) == AEROLIN_ERR_VALUE, "NaN x0 refused");
    EXPECT_CONTAINS(r.message, "state v is NaN");
    aerolin_sim_free(s);
    aerolin_ws_free(ws);
}

int main(void)
{
    test_closed_form();
    test_stiff();
    test_domain();
    test_signal_values();
    test_bad_specs();
    (void)pi;
    return rt_test_finish();
}
