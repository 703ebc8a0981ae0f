/* sim_bench.c - what the nonlinear simulation (SUNDIALS CVODE) costs per simulated second: Navion and F-16, an elevator doublet, steps, evaluations and CPU time. */
/* Run by hand: build/bench/aerolin_sim_bench [runs] (bench/README.md). Both aircraft start from a
 * level trim (Navion 176 ft/s; F-16 the trim problem level_sl, 500 ft/s at sea level) and get a
 * 1 deg elevator doublet (start 1 s, width 1 s) for 10 s at the default tolerances (rtol 1e-8).
 * Two output steps: 0.01 s (1000 samples, each with xdot resolved and the outputs evaluated) and
 * 10 s (two samples: the integration alone). CPU time is the process's (CLOCK_PROCESS_CPUTIME_ID),
 * the best of the runs; the counts are the run's aerolin_sim_result. */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "aerolin.h"
#include "f16.h"
#include "navion.h"

static double cpu_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Trims ws: the Navion by kind (level, V = 176), the F-16 by its named problem. */
static int trim(aerolin_ws *ws, const char *point, const char *problem)
{
    aerolin_trim *t = aerolin_trim_create(ws);
    aerolin_trim_condition c;
    aerolin_trim_condition_init(&c);
    c.V = 176;
    int rc = t ? aerolin_ws_use_point(ws, point) : AEROLIN_ERR_NOMEM;
    if (rc == AEROLIN_OK && problem && (rc = aerolin_ws_use_trim_values(ws, problem)) == AEROLIN_OK)
        rc = aerolin_trim_setup_named(t, problem, NULL);
    else if (rc == AEROLIN_OK && !problem)
        rc = aerolin_trim_setup(t, AEROLIN_TRIM_LEVEL, &c);
    if (rc == AEROLIN_OK)
        rc = aerolin_trim_solve(t, NULL, NULL);
    aerolin_trim_free(t);
    return rc;
}

static int bench(const aerolin_model *m, const char *point, const char *problem, int runs)
{
    aerolin_ws *ws = aerolin_ws_create(m);
    int rc = ws ? trim(ws, point, problem) : AEROLIN_ERR_NOMEM;
    aerolin_sim *s = rc == AEROLIN_OK ? aerolin_sim_create(ws) : NULL;
    if (!s || aerolin_sim_add_input(s, "de=doublet:amp=1deg,start=1,width=1") != AEROLIN_OK) {
        fprintf(stderr, "%s: set-up failed: %s\n", m->name, ws ? aerolin_ws_message(ws) : "");
        aerolin_sim_free(s);
        aerolin_ws_free(ws);
        return 1;
    }
    const double dts[2] = {0.01, 10.0};
    for (int k = 0; k < 2 && rc == AEROLIN_OK; k++) {
        aerolin_sim_options o;
        aerolin_sim_options_init(&o);
        o.duration = 10.0;
        o.dt = dts[k];
        aerolin_sim_result r;
        double best = HUGE_VAL;
        for (int i = 0; i < runs && rc == AEROLIN_OK; i++) {
            double t0 = cpu_seconds();
            rc = aerolin_sim_run(s, aerolin_ws_x(ws), aerolin_ws_u(ws), aerolin_ws_p(ws), &o, &r);
            double t = cpu_seconds() - t0;
            best = t < best ? t : best;
        }
        if (rc != AEROLIN_OK) {
            fprintf(stderr, "%s: %s\n", m->name, aerolin_sim_message(s));
            break;
        }
        double per = 1.0 / o.duration;
        printf("| %s | %g | %.1f | %.1f | %.2f | %.1f | %.1f | %.3f |\n", m->name, o.dt,
               r.steps * per, r.rhs_evals * per, r.jac_evals * per, r.model_f_calls * per,
               r.model_jac_calls * per, 1e3 * best * per);
    }
    aerolin_sim_free(s);
    aerolin_ws_free(ws);
    return rc != AEROLIN_OK;
}

int main(int argc, char **argv)
{
    int runs = argc > 1 ? atoi(argv[1]) : 20;
    if (runs < 1)
        runs = 1;
    printf("per simulated second, 10 s, 1 deg elevator doublet, rtol 1e-8, best of %d runs\n", runs);
    printf("| model | output step s | CVODE steps | F evaluations | Jacobians | model f calls | "
           "model jac calls | CPU ms |\n|---|---|---|---|---|---|---|---|\n");
    int bad = bench(&navion_model, "reference", NULL, runs);
    bad |= bench(&f16_model, "cruise", "level_sl", runs);
    return bad;
}
