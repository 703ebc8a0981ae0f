/* test_trim_warm.c - warm starts with chord steps (aerolin_trim_options.chord) against full Newton solves: Navion and F-16 level trims over a range of V, far starts, changed problems, the jacobians count. */
#include "aerolin.h"
#include "rt_test.h"
#include "f16.h"
#include "navion.h"

#include <math.h>
#include <stdio.h>
#include <string.h>


#define DEG (3.14159265358979323846 / 180.0)
#define MAX_FREE 32
#define TOL 1e-10 /* aerolin_trim_options' default tolerance */

/* A level trim at V: the Navion by the built-in kind, the F-16 by its problem level_sl rebuilt
 * in the general form (the target V is an equation of the problem, so a new V needs a new set-up;
 * re-running the set-up must keep the chord state). */
typedef struct subject {
    const aerolin_model *m;
    const char *point, *problem;
} subject;

static int setup(aerolin_trim *t, const subject *s, double V)
{
    if (!s->problem) {
        aerolin_trim_condition c;
        aerolin_trim_condition_init(&c);
        c.V = V;
        return aerolin_trim_setup(t, AEROLIN_TRIM_LEVEL, &c);
    }
    static const struct {
        const char *name;
        double lo, hi;
    } free_vars[] = {{"u", -HUGE_VAL, HUGE_VAL},     {"w", -HUGE_VAL, HUGE_VAL},
                     {"theta", -HUGE_VAL, HUGE_VAL}, {"throttle", 0.0, 100.0},
                     {"de", -25 * DEG, 25 * DEG},    {"v", -HUGE_VAL, HUGE_VAL},
                     {"phi", -HUGE_VAL, HUGE_VAL},   {"da", -21.5 * DEG, 21.5 * DEG},
                     {"dr", -30 * DEG, 30 * DEG}};
    static const char *const zero[] = {"u", "w", "q", "v", "p", "r"};
    aerolin_trim_clear(t);
    int rc = AEROLIN_OK;
    for (size_t k = 0; rc == AEROLIN_OK && k < sizeof free_vars / sizeof free_vars[0]; k++)
        rc = aerolin_trim_add_free(t, free_vars[k].name, free_vars[k].lo, free_vars[k].hi);
    for (size_t k = 0; rc == AEROLIN_OK && k < sizeof zero / sizeof zero[0]; k++)
        rc = aerolin_trim_add_xdot(t, zero[k], 0.0);
    if (rc == AEROLIN_OK)
        rc = aerolin_trim_add_target(t, "gamma", 0.0);
    if (rc == AEROLIN_OK)
        rc = aerolin_trim_add_target(t, "beta", 0.0);
    if (rc == AEROLIN_OK)
        rc = aerolin_trim_add_target(t, "V", V);
    return rc;
}

/* The base guess: the named point (and the problem's values). */
static int base_guess(aerolin_ws *ws, const subject *s)
{
    int rc = aerolin_ws_use_point(ws, s->point);
    if (rc == AEROLIN_OK && s->problem)
        rc = aerolin_ws_use_trim_values(ws, s->problem);
    return rc;
}

static int solve(aerolin_trim *t, const subject *s, double V, int chord, aerolin_trim_report *r)
{
    aerolin_trim_options o;
    aerolin_trim_options_init(&o);
    o.chord = chord;
    int rc = setup(t, s, V);
    return rc == AEROLIN_OK ? aerolin_trim_solve(t, &o, r) : rc;
}

/* Does the point of ws solve the equations of report r? Each residual, evaluated here afresh
 * by aerolin_linearize (xdot) and the outputs, within its absolute tolerance. */
static int equilibrium(aerolin_ws *ws, const aerolin_trim_report *r, double *worst)
{
    aerolin_linear lin;
    if (aerolin_linearize(ws, &lin) != AEROLIN_OK)
        return 0;
    const aerolin_model *m = r->model;
    *worst = 0.0;
    for (int i = 0; i < r->neq; i++) {
        double value = NAN;
        const char *eq = r->eq_names[i];
        for (int k = 0; k < m->nx; k++) {
            char label[64];
            snprintf(label, sizeof label, "der(%s)", m->state_names[k]);
            if (strcmp(label, eq) == 0)
                value = lin.xd[k];
        }
        for (int k = 0; k < m->ny; k++)
            if (strcmp(m->output_names[k], eq) == 0)
                value = lin.y[k];
        if (isnan(value)) /* a built-in quantity: the report's own value */
            value = r->eq_value[i];
        double v = fabs(value - r->eq_target[i]) / r->eq_tolerance[i];
        *worst = v > *worst ? v : *worst;
    }
    return *worst <= 1.0;
}

/* The largest difference of two solutions in free variable j, relative to max(1, |z|). */
static double difference(const double *a, const double *b, int n)
{
    double worst = 0.0;
    for (int j = 0; j < n; j++) {
        double d = fabs(a[j] - b[j]) / (fabs(b[j]) > 1.0 ? fabs(b[j]) : 1.0);
        worst = d > worst ? d : worst;
    }
    return worst;
}

typedef struct counts {
    long jacobians, iterations, points;
} counts;

/* A line of V: newton[] from the base guess with full Newton (the reference), chord[] from the
 * neighbour with chord steps, warm[] from the neighbour with full Newton. */
static void line(const subject *s, double v0, double v1, double dv, counts *chord_n,
                 counts *warm_n)
{
    aerolin_ws *wn = aerolin_ws_create(s->m), *wc = aerolin_ws_create(s->m),
               *ww = aerolin_ws_create(s->m);
    aerolin_trim *tn = aerolin_trim_create(wn), *tc = aerolin_trim_create(wc),
                 *tw = aerolin_trim_create(ww);
    EXPECT(tn && tc && tw, "%s: workspaces", s->m->name);
    if (!tn || !tc || !tw)
        return;
    base_guess(wc, s);
    base_guess(ww, s);
    double zn[MAX_FREE], worst_diff = 0.0, worst_allowed = 0.0;
    int bad = 0;
    for (double V = v0; V <= v1 + 1e-9; V += dv) {
        aerolin_trim_report rn, rc_, rw;
        base_guess(wn, s);
        int sn = solve(tn, s, V, 0, &rn);
        int sc = solve(tc, s, V, 1, &rc_);
        int sw = solve(tw, s, V, 0, &rw);
        EXPECT(sn == AEROLIN_OK && sc == AEROLIN_OK && sw == AEROLIN_OK,
              "%s V=%g: newton %d, chord %d, warm newton %d (%s)", s->m->name, V, sn, sc, sw,
              aerolin_ws_message(wc));
        if (sn != AEROLIN_OK || sc != AEROLIN_OK || sw != AEROLIN_OK) {
            bad = 1;
            break;
        }
        int n = rn.nfree;
        memcpy(zn, rn.free_value, sizeof(double) * (size_t)n);
        /* agreement to the tolerance: both meet it, so they differ by at most what the
         * tolerance allows through the scaled Jacobian, about 2 tol cond in each scaled
         * variable (a factor n for the norms' equivalence) */
        double d = difference(rc_.free_value, zn, n);
        double allowed = 2.0 * TOL * rn.condition_number * n;
        worst_diff = d > worst_diff ? d : worst_diff;
        worst_allowed = allowed > worst_allowed ? allowed : worst_allowed;
        EXPECT(d <= allowed, "%s V=%g: chord and Newton differ by %.3g (allowed %.3g)",
              s->m->name, V, d, allowed);
        double eq = 0.0;
        EXPECT(equilibrium(wc, &rc_, &eq),
              "%s V=%g: the chord solution is an equilibrium (worst residual / tolerance %.3g)",
              s->m->name, V, eq);
        /* from a kept Jacobian: one per refresh and the one at the solution (the first
         * point has none kept and solves as full Newton does) */
        EXPECT(V == v0 || (rc_.jacobians >= 1 && rc_.jacobians <= rc_.iterations + 1),
              "%s V=%g: chord jacobians %d, iterations %d", s->m->name, V, rc_.jacobians,
              rc_.iterations);
        EXPECT(rn.jacobians >= 1 && rn.jacobians <= rn.iterations + 4,
              "%s V=%g: Newton jacobians %d, iterations %d (+ at most 3 polish steps)",
              s->m->name, V, rn.jacobians, rn.iterations);
        /* the report's linearisation is the one at the trim point */
        aerolin_linear lin;
        EXPECT(rc_.have_linear && aerolin_linearize(wc, &lin) == AEROLIN_OK &&
                  difference(rc_.linear.A, lin.A, s->m->nx * s->m->nx) <= 1e-12 &&
                  difference(rc_.linear.x, lin.x, s->m->nx) == 0.0,
              "%s V=%g: the report's linearisation is at the trim point", s->m->name, V);
        if (V > v0) { /* the first point is every line's cold seed */
            chord_n->jacobians += rc_.jacobians;
            chord_n->iterations += rc_.iterations;
            chord_n->points++;
            warm_n->jacobians += rw.jacobians;
            warm_n->iterations += rw.iterations;
            warm_n->points++;
        }
    }
    printf("%s: V %g..%g step %g: chord %ld Jacobians in %ld iterations, warm Newton %ld in %ld "
           "(%ld points); largest chord - Newton difference %.3g (allowed at most %.3g)\n",
           s->m->name, v0, v1, dv, chord_n->jacobians, chord_n->iterations, warm_n->jacobians,
           warm_n->iterations, chord_n->points, worst_diff, worst_allowed);
    EXPECT(bad || chord_n->jacobians < warm_n->jacobians,
          "%s: chord takes fewer Jacobians on a warm line (%ld) than Newton (%ld)", s->m->name,
          chord_n->jacobians, warm_n->jacobians);
    aerolin_trim_free(tn);
    aerolin_trim_free(tc);
    aerolin_trim_free(tw);
    aerolin_ws_free(wn);
    aerolin_ws_free(wc);
    aerolin_ws_free(ww);
}

/* A chord solve whose kept Jacobian is far from the new solution: the chord steps stop
 * contracting, a fresh Jacobian is taken, and the solve converges to Newton's solution. */
static void far_start(const subject *s, double v_from, double v_to)
{
    aerolin_ws *ws = aerolin_ws_create(s->m), *wn = aerolin_ws_create(s->m);
    aerolin_trim *t = aerolin_trim_create(ws), *tn = aerolin_trim_create(wn);
    aerolin_trim_report r, rn;
    base_guess(ws, s);
    base_guess(wn, s);
    int st0 = solve(t, s, v_from, 1, &r); /* no kept Jacobian yet: full Newton */
    int st1 = solve(t, s, v_to, 1, &r);   /* kept from v_from, started at v_from's solution */
    int stn = solve(tn, s, v_to, 0, &rn);
    EXPECT(st0 == AEROLIN_OK && st1 == AEROLIN_OK && stn == AEROLIN_OK,
          "%s: chord from V=%g to V=%g converges (%d %d %d: %s)", s->m->name, v_from, v_to, st0,
          st1, stn, aerolin_ws_message(ws));
    if (st1 == AEROLIN_OK && stn == AEROLIN_OK) {
        EXPECT(r.jacobians >= 2, "%s: the far chord start refreshed its Jacobian (%d Jacobians)",
              s->m->name, r.jacobians);
        double d = difference(r.free_value, rn.free_value, r.nfree);
        double allowed = 2.0 * TOL * rn.condition_number * r.nfree;
        EXPECT(d <= allowed, "%s: far chord and Newton differ by %.3g (allowed %.3g)", s->m->name,
              d, allowed);
    }
    aerolin_trim_free(t);
    aerolin_trim_free(tn);
    aerolin_ws_free(ws);
    aerolin_ws_free(wn);
}

/* A problem of another structure (a turn: more free variables and equations) does not start
 * from the level trim's Jacobian: it solves exactly as full Newton does from the same start. */
static void changed_problem(void)
{
    aerolin_ws *ws = aerolin_ws_create(&navion_model), *wn = aerolin_ws_create(&navion_model);
    aerolin_trim *t = aerolin_trim_create(ws), *tn = aerolin_trim_create(wn);
    aerolin_trim_options chord, plain;
    aerolin_trim_options_init(&chord);
    aerolin_trim_options_init(&plain);
    chord.chord = 1;
    aerolin_trim_report r, rn;
    aerolin_trim_condition c;
    aerolin_trim_condition_init(&c);
    c.V = 176;
    aerolin_ws_use_point(ws, "reference");
    int st = aerolin_trim_setup(t, AEROLIN_TRIM_LEVEL, &c);
    st = st == AEROLIN_OK ? aerolin_trim_solve(t, &chord, &r) : st;
    EXPECT(st == AEROLIN_OK, "navion: level trim at 176 ft/s (%s)", aerolin_ws_message(ws));
    /* the same start for both: the level solution */
    memcpy(aerolin_ws_x(wn), aerolin_ws_x(ws), sizeof(double) * (size_t)navion_model.nx);
    memcpy(aerolin_ws_u(wn), aerolin_ws_u(ws), sizeof(double) * (size_t)navion_model.nu);
    memcpy(aerolin_ws_p(wn), aerolin_ws_p(ws), sizeof(double) * (size_t)navion_model.np);
    c.bank = 20 * DEG;
    int s1 = aerolin_trim_setup(t, AEROLIN_TRIM_TURN, &c);
    int s2 = aerolin_trim_setup(tn, AEROLIN_TRIM_TURN, &c);
    s1 = s1 == AEROLIN_OK ? aerolin_trim_solve(t, &chord, &r) : s1;
    s2 = s2 == AEROLIN_OK ? aerolin_trim_solve(tn, &plain, &rn) : s2;
    EXPECT(s1 == AEROLIN_OK && s2 == AEROLIN_OK, "navion: turn after level (%d %d)", s1, s2);
    if (s1 == AEROLIN_OK && s2 == AEROLIN_OK) {
        EXPECT(r.nfree == rn.nfree && r.iterations == rn.iterations &&
                  r.jacobians == rn.jacobians &&
                  memcmp(r.free_value, rn.free_value, sizeof(double) * (size_t)r.nfree) == 0,
              "navion: a changed problem ignores the kept Jacobian (iterations %d / %d, "
              "Jacobians %d / %d)",
              r.iterations, rn.iterations, r.jacobians, rn.jacobians);
    }
    aerolin_trim_free(t);
    aerolin_trim_free(tn);
    aerolin_ws_free(ws);
    aerolin_ws_free(wn);
}

/* A bound that holds at the solution: chord steps cannot honour it alone, the LM fallback
 * does, and the result is the bounded Newton solution. */
static void bounded(void)
{
    aerolin_ws *ws = aerolin_ws_create(&navion_model), *wn = aerolin_ws_create(&navion_model);
    aerolin_trim *t = aerolin_trim_create(ws), *tn = aerolin_trim_create(wn);
    aerolin_trim_options chord, plain;
    aerolin_trim_options_init(&chord);
    aerolin_trim_options_init(&plain);
    chord.chord = 1;
    aerolin_trim_report r, rn;
    aerolin_trim_condition c;
    aerolin_trim_condition_init(&c);
    aerolin_ws_use_point(ws, "reference");
    aerolin_ws_use_point(wn, "reference");
    c.V = 150;
    int st = aerolin_trim_setup(t, AEROLIN_TRIM_LEVEL, &c);
    st = st == AEROLIN_OK ? aerolin_trim_solve(t, &chord, &r) : st; /* kept: unbounded */
    /* at 160 ft/s with the elevator held 0.2 rad above its trim value: no equilibrium, the solve
     * must stop at the bound the same way with and without chord */
    double de = NAN;
    for (int j = 0; st == AEROLIN_OK && j < r.nfree; j++)
        if (strcmp(r.free_names[j], "de") == 0)
            de = r.free_value[j];
    c.V = 160;
    int s1 = aerolin_trim_setup(t, AEROLIN_TRIM_LEVEL, &c);
    int s2 = aerolin_trim_setup(tn, AEROLIN_TRIM_LEVEL, &c);
    if (s1 == AEROLIN_OK)
        s1 = aerolin_trim_set_bounds(t, "de", de + 0.2, HUGE_VAL);
    if (s2 == AEROLIN_OK)
        s2 = aerolin_trim_set_bounds(tn, "de", de + 0.2, HUGE_VAL);
    memcpy(aerolin_ws_x(wn), aerolin_ws_x(ws), sizeof(double) * (size_t)navion_model.nx);
    memcpy(aerolin_ws_u(wn), aerolin_ws_u(ws), sizeof(double) * (size_t)navion_model.nu);
    s1 = s1 == AEROLIN_OK ? aerolin_trim_solve(t, &chord, &r) : s1;
    s2 = s2 == AEROLIN_OK ? aerolin_trim_solve(tn, &plain, &rn) : s2;
    EXPECT(s1 == s2 && s1 == AEROLIN_TRIM_BOUND,
          "navion: an unreachable bound fails as AEROLIN_TRIM_BOUND with and without chord "
          "(%d, %d: %s)",
          s1, s2, r.message);
    int at = -1;
    for (int j = 0; j < r.nfree; j++)
        if (strcmp(r.free_names[j], "de") == 0)
            at = r.free_at_bound[j];
    EXPECT(at == -1, "navion: de is reported at its lower bound (%d)", at);
    aerolin_trim_free(t);
    aerolin_trim_free(tn);
    aerolin_ws_free(ws);
    aerolin_ws_free(wn);
}

int main(void)
{
    const subject navion = {&navion_model, "reference", NULL};
    const subject f16 = {&f16_model, "cruise", "level_sl"};
    counts cn = {0, 0, 0}, wn = {0, 0, 0}, cf = {0, 0, 0}, wf = {0, 0, 0};
    line(&navion, 100.0, 250.0, 5.0, &cn, &wn);
    line(&f16, 350.0, 800.0, 15.0, &cf, &wf);
    far_start(&navion, 100.0, 250.0);
    far_start(&f16, 350.0, 800.0);
    changed_problem();
    bounded();
    return rt_test_finish();
}
