/* test_sim_navion.c - the Navion trimmed level at 176 ft/s, elevator doublets: the nonlinear simulation against the exact-discretised linear model. */
#include "aerolin.h"
#include "navion.h"
#include "rt_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { NX = 8, NU = 4, NY_MAX = 32 };

typedef struct trim_point {
    double x[NX], u[NU];
    double A[NX * NX], B[NX * NU];
    int ny;
    double C[NY_MAX * NX], D[NY_MAX * NU];
} trim_point;

static int trim_level(aerolin_ws *ws, trim_point *tp)
{
    aerolin_trim *t = aerolin_trim_create(ws);
    aerolin_trim_condition c;
    aerolin_trim_condition_init(&c);
    c.V = 176;
    aerolin_trim_report rep;
    int rc = aerolin_ws_use_point(ws, "reference");
    if (rc == AEROLIN_OK)
        rc = aerolin_trim_setup(t, AEROLIN_TRIM_LEVEL, &c);
    if (rc == AEROLIN_OK)
        rc = aerolin_trim_solve(t, NULL, &rep);
    if (rc == AEROLIN_OK) {
        const aerolin_linear *l = &rep.linear;
        tp->ny = l->ny;
        memcpy(tp->x, l->x, sizeof tp->x);
        memcpy(tp->u, l->u, sizeof tp->u);
        memcpy(tp->A, l->A, sizeof tp->A);
        memcpy(tp->B, l->B, sizeof tp->B);
        memcpy(tp->C, l->C, sizeof(double) * (size_t)(l->ny * NX));
        memcpy(tp->D, l->D, sizeof(double) * (size_t)(l->ny * NU));
    }
    aerolin_trim_free(t);
    return rc;
}

/* The largest |(x_nl - x0) - dx_lin| of state j over the run, and the largest |dx_lin|. */
typedef struct compare {
    double err[NX], peak[NX];
} compare;

static int simulate_doublet(aerolin_ws *ws, const trim_point *tp, double amp_deg, compare *cmp,
                            aerolin_sim_result *out_stats)
{
    aerolin_sim *s = aerolin_sim_create(ws);
    aerolin_lsim *ls = aerolin_lsim_create(NX, NU, tp->ny);
    int rc = s && ls ? AEROLIN_OK : AEROLIN_ERR_NOMEM;
    char spec[96];
    snprintf(spec, sizeof spec, "de=doublet:amp=%gdeg,start=1,width=1", amp_deg);
    aerolin_sim_options o;
    aerolin_sim_options_init(&o);
    o.duration = 10.0;
    o.dt = 0.01;
    aerolin_sim_result r;
    if (rc == AEROLIN_OK && (rc = aerolin_sim_add_input(s, spec)) == AEROLIN_OK)
        rc = aerolin_sim_run(s, tp->x, tp->u, NULL, &o, &r);
    if (rc == AEROLIN_OK)
        rc = aerolin_lsim_discretize(ls, tp->A, tp->B, tp->C, tp->D, o.dt);
    if (rc != AEROLIN_OK) {
        fprintf(stderr, "simulate %s: %d %s\n", spec, rc, s ? aerolin_sim_message(s) : "");
    } else {
        double dx[NX] = {0}, next[NX], du[NU];
        memset(cmp, 0, sizeof *cmp);
        for (int k = 0; k < r.rows; k++) {
            double t = r.data[k];
            for (int j = 0; j < NX; j++) {
                double nl = r.data[k + (size_t)(1 + j) * (size_t)r.rows] - tp->x[j];
                cmp->err[j] = fmax(cmp->err[j], fabs(nl - dx[j]));
                cmp->peak[j] = fmax(cmp->peak[j], fabs(dx[j]));
            }
            aerolin_sim_input_deviation(s, t, du); /* held over [t_k, t_k+1): exact for the doublet */
            aerolin_lsim_step(ls, dx, du, next, NULL);
            memcpy(dx, next, sizeof dx);
        }
        *out_stats = r;
    }
    aerolin_lsim_free(ls);
    aerolin_sim_free(s);
    return rc;
}

int main(void)
{
    aerolin_ws *ws = aerolin_ws_create(&navion_model);
    trim_point tp;
    int rc = ws ? trim_level(ws, &tp) : AEROLIN_ERR_NOMEM;
    EXPECT(rc == AEROLIN_OK, "trim: %d %s", rc, ws ? aerolin_ws_message(ws) : "");
    if (rc != AEROLIN_OK)
        return rt_test_finish();
    compare small, large;
    aerolin_sim_result rs, rl;
    EXPECT(simulate_doublet(ws, &tp, 0.5, &small, &rs) == AEROLIN_OK, "0.5 deg doublet");
    EXPECT(simulate_doublet(ws, &tp, 5.0, &large, &rl) == AEROLIN_OK, "5 deg doublet");
    const int u = 0, w = 2, q = 4, theta = 7;
    const char *names[] = {"u", "v", "w", "p", "q", "r", "phi", "theta"};
    for (int j = 0; j < NX; j++)
        printf("%-6s 0.5 deg: err %.3e of peak %.3e (%.2f%%)   5 deg: err %.3e of peak %.3e "
               "(%.2f%%)   error ratio %.1f\n",
               names[j], small.err[j], small.peak[j],
               small.peak[j] > 0 ? 100 * small.err[j] / small.peak[j] : 0.0, large.err[j],
               large.peak[j], large.peak[j] > 0 ? 100 * large.err[j] / large.peak[j] : 0.0,
               small.err[j] > 0 ? large.err[j] / small.err[j] : 0.0);
    printf("CVODE 0.5 deg, 10 s: %ld steps, %ld rhs, %ld jac, %ld setups; 5 deg: %ld steps\n",
           rs.steps, rs.rhs_evals, rs.jac_evals, rs.lin_setups, rl.steps);
    /* The linear model is the first-order term: the difference is O(amp^2), so relative to the
     * response it is O(amp). 0.5 deg = 0.0087 rad: within 3 % of the peak for the
     * longitudinal states a doublet excites. */
    int longitudinal[] = {u, w, q, theta};
    for (int i = 0; i < 4; i++) {
        int j = longitudinal[i];
        EXPECT(small.peak[j] > 0 && small.err[j] <= 0.03 * small.peak[j],
               "%s: 0.5 deg nonlinear vs linear %.3g of peak %.3g", names[j], small.err[j],
               small.peak[j]);
        /* ten times the amplitude: the response ten times, the difference about 100 times */
        EXPECT_CLOSE(large.peak[j] / small.peak[j], 10.0, 0.05, 1.0);
        double ratio = large.err[j] / small.err[j];
        EXPECT(ratio > 50 && ratio < 200, "%s: error ratio 5 deg / 0.5 deg = %.1f (amp^2: 100)",
               names[j], ratio);
    }
    /* lateral states stay at the trim (symmetric flight, symmetric input) */
    EXPECT(small.err[1] < 1e-9 && large.err[5] < 1e-9, "lateral stays quiet");
    aerolin_ws_free(ws);
    return rt_test_finish();
}
