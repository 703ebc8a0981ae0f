/* sweep_bench.c - what one envelope-sweep point costs (trim, linearisation, derivatives, modes), cold and warm, against one LAPACKE_dgeev of the same A. */
/*
 * Run by hand: build/bench/aerolin_sweep_bench [repetitions [max threads]] (bench/README.md,
 * "Sweeps"; max threads 0 skips the throughput runs, e.g. under a profiler).
 * Two generated models over a line of level trims: the Navion by the built-in kind (point
 * "reference", V = 100..250 ft/s step 1) and the F-16 by its general-form problem level_sl
 * rebuilt at each V (point "cruise" with the problem's values, sea level, V = 350..800 ft/s step 3).
 * A point is the per-point path of a sweep: the trim's set-up for the point's V, aerolin_trim_solve
 * (its report carries the linearisation at the trim), the flight derivatives (body axes) and the
 * modes of the full system (dgeev and naming).
 *   cold  every point from the base guess (the named point), full Newton;
 *   warm  every point from its neighbour's solution with options.chord = 1 (point 0, the seed, is
 *         solved from the base guess before the timed line).
 * In the same repetition: one LAPACKE_dgeev_work ('N', 'V', workspace allocated once) of each
 * point's 8x8 A, and one aerolin_linearize at each trim point. Every figure is the median over the
 * repetitions of that repetition's mean per point (ratios: the median of per-repetition ratios).
 * Throughput: each thread (OpenMP) runs warm (or cold) lines of its own, with its own workspaces;
 * points/s = all points / wall time. No figure is checked: timings go to stdout only; the program
 * fails (exit 1) only when a trim fails or the warm and cold solutions disagree.
 */
#define _POSIX_C_SOURCE 199309L
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "aerolin.h"
#include "f16.h"
#include "navion.h"

#define DEFAULT_REPS 21
#define MAX_REPS 1001
#define MAX_POINTS 512
#define DEG (3.14159265358979323846 / 180.0)
#define THROUGHPUT_LINES 40 /* lines per thread in the throughput runs */

/* OpenBLAS's own threads: one, so that two OpenMP threads do not oversubscribe two cores
 * (weak: absent with the reference BLAS). */
extern void openblas_set_num_threads(int n) __attribute__((weak));

typedef struct bench_model {
    const aerolin_model *m;
    const char *point;   /* the base guess */
    const char *problem; /* NULL: built-in level kind; else its values go into the base point */
    double v0, v1, dv;   /* the line of V */
    const char *unit;
} bench_model;

typedef struct runner {
    const bench_model *bm;
    aerolin_ws *ws;
    aerolin_trim *t;
    aerolin_flight *fl;
    aerolin_trim_report rep;
    aerolin_flight_derivs d;
    aerolin_mode_set ms;
} runner;

/* Per point, summed over a line: the phases in wall time, the whole line in CPU time. */
typedef struct tally {
    double setup, trim, derivs, modes; /* ns, CLOCK_MONOTONIC */
    double cpu;                        /* ns, CLOCK_THREAD_CPUTIME_ID, the points 1.. */
    long iterations, evaluations, jacobians, points;
} tally;

static volatile double sink;

static double now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

/* This thread's CPU time: what a batch cost, whatever else the shared machine ran meanwhile
 * (wall time counts the time the thread was not running; per phase it is used only for the
 * split, which is scaled to the CPU time of the line). */
static double cpu_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

static int runner_init(runner *r, const bench_model *bm)
{
    memset(r, 0, sizeof *r);
    r->bm = bm;
    r->ws = aerolin_ws_create(bm->m);
    r->t = r->ws ? aerolin_trim_create(r->ws) : NULL;
    r->fl = aerolin_flight_create(bm->m);
    return r->ws && r->t && r->fl ? 0 : -1;
}

static void runner_free(runner *r)
{
    aerolin_flight_free(r->fl);
    aerolin_trim_free(r->t);
    aerolin_ws_free(r->ws);
}

/* The F-16's level_sl (models/f16.aero) in the general form at airspeed V. */
static int setup_general(aerolin_trim *t, double V)
{
    static const struct {
        const char *name;
        double lo, hi;
    } free_vars[] = {{"u", -HUGE_VAL, HUGE_VAL},       {"w", -HUGE_VAL, HUGE_VAL},
                     {"theta", -HUGE_VAL, HUGE_VAL},   {"throttle", 0.0, 100.0},
                     {"de", -25 * DEG, 25 * DEG},      {"v", -HUGE_VAL, HUGE_VAL},
                     {"phi", -HUGE_VAL, HUGE_VAL},     {"da", -21.5 * DEG, 21.5 * DEG},
                     {"dr", -30 * DEG, 30 * DEG}};
    static const char *const zero_xdot[] = {"u", "w", "q", "v", "p", "r"};
    aerolin_trim_clear(t);
    int rc = AEROLIN_OK;
    for (size_t k = 0; rc == AEROLIN_OK && k < sizeof free_vars / sizeof free_vars[0]; k++)
        rc = aerolin_trim_add_free(t, free_vars[k].name, free_vars[k].lo, free_vars[k].hi);
    for (size_t k = 0; rc == AEROLIN_OK && k < sizeof zero_xdot / sizeof zero_xdot[0]; k++)
        rc = aerolin_trim_add_xdot(t, zero_xdot[k], 0.0);
    if (rc == AEROLIN_OK)
        rc = aerolin_trim_add_target(t, "gamma", 0.0);
    if (rc == AEROLIN_OK)
        rc = aerolin_trim_add_target(t, "beta", 0.0);
    if (rc == AEROLIN_OK)
        rc = aerolin_trim_add_target(t, "V", V);
    return rc;
}

/* One sweep point at V: cold from the base guess (full Newton), else from the workspace's
 * current point (the neighbour's solution) with chord steps. Times go into tl. */
static int run_point(runner *r, double V, int cold, tally *tl)
{
    const bench_model *bm = r->bm;
    double t0 = now_ns();
    int rc = AEROLIN_OK;
    if (cold) {
        rc = aerolin_ws_use_point(r->ws, bm->point);
        if (rc == AEROLIN_OK && bm->problem)
            rc = aerolin_ws_use_trim_values(r->ws, bm->problem);
    }
    if (rc == AEROLIN_OK && !bm->problem) {
        aerolin_trim_condition c;
        aerolin_trim_condition_init(&c);
        c.V = V;
        rc = aerolin_trim_setup(r->t, AEROLIN_TRIM_LEVEL, &c);
    } else if (rc == AEROLIN_OK) {
        rc = setup_general(r->t, V);
    }
    double t1 = now_ns();
    aerolin_trim_options o;
    aerolin_trim_options_init(&o);
    o.chord = !cold;
    if (rc == AEROLIN_OK)
        rc = aerolin_trim_solve(r->t, &o, &r->rep);
    if (rc == AEROLIN_OK && !r->rep.have_linear)
        rc = AEROLIN_ERR_VALUE;
    double t2 = now_ns();
    if (rc == AEROLIN_OK)
        rc = aerolin_flight_derivatives(r->fl, &r->rep.linear, AEROLIN_AXES_BODY, &r->d);
    double t3 = now_ns();
    if (rc == AEROLIN_OK)
        rc = aerolin_flight_modes(r->fl, &r->rep.linear, AEROLIN_SUB_FULL, &r->ms);
    double t4 = now_ns();
    if (rc != AEROLIN_OK) {
        fprintf(stderr, "%s: the point V = %g (%s) failed: %s %s\n", bm->m->name, V,
                cold ? "cold" : "warm", aerolin_ws_message(r->ws), aerolin_flight_message(r->fl));
        return rc;
    }
    sink += r->ms.modes[0].re + r->d.items[0].value;
    if (tl) {
        tl->setup += t1 - t0;
        tl->trim += t2 - t1;
        tl->derivs += t3 - t2;
        tl->modes += t4 - t3;
        tl->iterations += r->rep.iterations;
        tl->evaluations += r->rep.evaluations;
        tl->jacobians += r->rep.jacobians;
        tl->points++;
    }
    return AEROLIN_OK;
}

static int npoints_of(const bench_model *bm)
{
    int n = (int)floor((bm->v1 - bm->v0) / bm->dv + 1e-9) + 1;
    return n > MAX_POINTS ? MAX_POINTS : n;
}

static double v_at(const bench_model *bm, int i) { return bm->v0 + bm->dv * i; }

/* A line: the seed (point 0) from the base guess, untimed, then points 1.. warm or cold. */
static int run_line(runner *r, int cold, tally *tl, double *solutions)
{
    int n = npoints_of(r->bm), rc = run_point(r, v_at(r->bm, 0), 1, NULL);
    double c0 = tl ? cpu_ns() : 0.0;
    for (int i = 1; i < n && rc == AEROLIN_OK; i++) {
        rc = run_point(r, v_at(r->bm, i), cold, tl);
        if (rc == AEROLIN_OK && solutions)
            memcpy(solutions + (size_t)i * (size_t)r->rep.nfree, r->rep.free_value,
                   sizeof(double) * (size_t)r->rep.nfree);
    }
    if (tl)
        tl->cpu += cpu_ns() - c0;
    return rc;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* The A of every point of the line (from a warm line), for the dgeev reference. */
typedef struct dgeev_ref {
    int n, npts, lwork;
    double *As, *a, *wr, *wi, *vr, *work;
} dgeev_ref;

static int dgeev_init(dgeev_ref *g, int n, int npts)
{
    g->n = n;
    g->npts = npts;
    double opt = 0.0, dummy = 0.0;
    if (LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'V', n, &dummy, n, &dummy, &dummy, &dummy, 1,
                           &dummy, n, &opt, -1) != 0)
        return -1;
    g->lwork = (int)opt > 4 * n ? (int)opt : 4 * n;
    size_t nn = (size_t)n * (size_t)n;
    g->As = calloc(nn * (size_t)npts, sizeof(double));
    g->a = calloc(nn, sizeof(double));
    g->vr = calloc(nn, sizeof(double));
    g->wr = calloc((size_t)n, sizeof(double));
    g->wi = calloc((size_t)n, sizeof(double));
    g->work = calloc((size_t)g->lwork, sizeof(double));
    return g->As && g->a && g->vr && g->wr && g->wi && g->work ? 0 : -1;
}

static void dgeev_free(dgeev_ref *g)
{
    free(g->As);
    free(g->a);
    free(g->vr);
    free(g->wr);
    free(g->wi);
    free(g->work);
}

/* ns per dgeev (with the copy of A that dgeev destroys, as aerolin_modal_compute makes). */
static double dgeev_pass(dgeev_ref *g)
{
    size_t nn = (size_t)g->n * (size_t)g->n;
    double dummy = 0.0, t0 = cpu_ns();
    for (int k = 1; k < g->npts; k++) {
        memcpy(g->a, g->As + nn * (size_t)k, nn * sizeof(double));
        if (LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'V', g->n, g->a, g->n, g->wr, g->wi,
                               &dummy, 1, g->vr, g->n, g->work, g->lwork) != 0)
            return NAN;
        sink += g->wr[0];
    }
    return (cpu_ns() - t0) / (g->npts - 1);
}

/* The modes' own cost on the same A's: aerolin_modal_compute with dgeev and naming. */
static double modal_pass(dgeev_ref *g, aerolin_modal *mw, const char *const *names, double V0)
{
    aerolin_statespace ss = {.which = AEROLIN_SUB_FULL, .n = g->n, .state_names = names,
                             .V0 = V0};
    aerolin_mode_set ms;
    size_t nn = (size_t)g->n * (size_t)g->n;
    double t0 = cpu_ns();
    for (int k = 1; k < g->npts; k++) {
        ss.A = g->As + nn * (size_t)k;
        if (aerolin_modal_compute(mw, &ss, &ms) != AEROLIN_OK)
            return NAN;
        sink += ms.modes[0].re;
    }
    return (cpu_ns() - t0) / (g->npts - 1);
}

/* ns (CPU) per aerolin_linearize at each trim point of solutions (writing the free variables
 * in, a few stores, is inside the timed loop). */
static double linearize_pass(runner *r, const double *solutions, int npts)
{
    aerolin_linear lin;
    double c0 = cpu_ns();
    for (int i = 1; i < npts; i++) {
        const double *z = solutions + (size_t)i * (size_t)r->rep.nfree;
        double *dest[3] = {aerolin_ws_x(r->ws), aerolin_ws_u(r->ws), aerolin_ws_p(r->ws)};
        for (int j = 0; j < r->rep.nfree; j++)
            dest[r->rep.free_kind[j]][r->rep.free_index[j]] = z[j];
        if (aerolin_linearize(r->ws, &lin) != AEROLIN_OK)
            return NAN;
        sink += lin.A[0];
    }
    return (cpu_ns() - c0) / (npts - 1);
}

/* The largest |warm - cold| over the line relative to max(1, |cold|), per free variable. */
static double max_disagreement(const double *a, const double *b, int npts, int nfree)
{
    double worst = 0.0;
    for (int i = 1; i < npts; i++)
        for (int j = 0; j < nfree; j++) {
            double x = a[(size_t)i * nfree + j], y = b[(size_t)i * nfree + j];
            double d = fabs(x - y) / (fabs(y) > 1.0 ? fabs(y) : 1.0);
            worst = d > worst ? d : worst;
        }
    return worst;
}

typedef struct split {
    double setup, trim, derivs, modes, total, iterations, evaluations, jacobians;
} split;

/* Means per point; the phases' wall times scaled to the line's CPU time. */
static split split_of(const tally *tl)
{
    double n = tl->points > 0 ? (double)tl->points : 1.0;
    double wall = tl->setup + tl->trim + tl->derivs + tl->modes;
    double k = wall > 0.0 ? tl->cpu / wall : 0.0;
    return (split){k * tl->setup / n, k * tl->trim / n, k * tl->derivs / n, k * tl->modes / n,
                   tl->cpu / n, tl->iterations / n, tl->evaluations / n, tl->jacobians / n};
}

/* Points/s with `threads` threads, each running `lines` lines of its own (warm or cold). */
static double throughput(const bench_model *bm, int threads, int lines, int cold, int *failed)
{
    int n = npoints_of(bm);
    double t0 = now_ns();
    int bad = 0;
#ifdef _OPENMP
#pragma omp parallel num_threads(threads) reduction(| : bad)
#endif
    {
        runner r;
        if (runner_init(&r, bm) != 0)
            bad = 1;
        for (int k = 0; k < lines && !bad; k++)
            bad |= run_line(&r, cold, NULL, NULL) != AEROLIN_OK;
        runner_free(&r);
    }
    double wall = now_ns() - t0;
    *failed |= bad;
    return (double)threads * lines * n / (wall * 1e-9);
}

/* Points/s of aerolin_sweep_run (wall clock, the run alone: set-up and allocation before it)
 * over SWEEP_LINES lines of V (a second axis: the flight-path angle for the built-in kind, the
 * altitude for the F-16's problem), tracking on; 0 and a message if the sweep refuses. */
#define SWEEP_LINES 8
static double sweep_api_rate(const bench_model *bm, int threads, char *why, size_t size)
{
    aerolin_ws *base = aerolin_ws_create(bm->m);
    aerolin_sweep *s = base ? aerolin_sweep_create(base) : NULL;
    int rc = s ? aerolin_ws_use_point(base, bm->point) : AEROLIN_ERR_NOMEM;
    char axis[128], second[128];
    snprintf(axis, sizeof axis, "V=%g:%g:%g", bm->v0, bm->v1, bm->dv);
    if (bm->problem)
        snprintf(second, sizeof second, "alt=0:%d:1000", 1000 * (SWEEP_LINES - 1));
    else
        snprintf(second, sizeof second, "gamma=0:%g:0.01", 0.01 * (SWEEP_LINES - 1));
    if (rc == AEROLIN_OK && bm->problem)
        rc = aerolin_ws_use_trim_values(base, bm->problem);
    aerolin_trim_condition c;
    aerolin_trim_condition_init(&c);
    c.V = bm->v0;
    if (rc == AEROLIN_OK)
        rc = bm->problem ? aerolin_sweep_set_trim(s, -1, bm->problem, NULL)
                         : aerolin_sweep_set_trim(s, AEROLIN_TRIM_LEVEL, NULL, &c);
    if (rc == AEROLIN_OK)
        rc = aerolin_sweep_add_axis(s, second);
    if (rc == AEROLIN_OK)
        rc = aerolin_sweep_add_axis(s, axis);
    aerolin_sweep_options o;
    aerolin_sweep_options_init(&o);
    o.threads = threads;
    double t0 = now_ns(), rate = 0.0;
    if (rc == AEROLIN_OK)
        rc = aerolin_sweep_run(s, &o);
    double wall = now_ns() - t0;
    long failed = 0;
    for (long k = 0; rc == AEROLIN_OK && k < aerolin_sweep_npoints(s); k++) {
        aerolin_sweep_point pt;
        if (aerolin_sweep_point_get(s, k, &pt) == AEROLIN_OK && pt.status != AEROLIN_OK)
            failed++;
    }
    if (rc == AEROLIN_OK) {
        rate = (double)aerolin_sweep_npoints(s) / (wall * 1e-9);
        snprintf(why, size, "%ld points, %ld failed", aerolin_sweep_npoints(s), failed);
    } else {
        snprintf(why, size, "%s", s ? aerolin_sweep_message(s) : "out of memory");
    }
    aerolin_sweep_free(s);
    aerolin_ws_free(base);
    return rate;
}

/* What one model's run reports besides its rows of the point table. */
typedef struct outcome {
    int points;
    double disagreement;
    double rate[2][2]; /* points/s by [threads - 1][cold] */
} outcome;

static int bench(const bench_model *bm, int reps, int max_threads, outcome *out)
{
    tally counts[2]; /* the first repetition's cold and warm lines */
    memset(counts, 0, sizeof counts);
    runner r;
    int n = npoints_of(bm), nx = bm->m->nx;
    if (runner_init(&r, bm) != 0) {
        fprintf(stderr, "%s: out of memory\n", bm->m->name);
        return 1;
    }
    dgeev_ref g = {0};
    aerolin_modal *mw = aerolin_modal_create(nx);
    double *cold_sol = calloc((size_t)n * (size_t)(nx + bm->m->nu + bm->m->np), sizeof(double));
    double *warm_sol = calloc((size_t)n * (size_t)(nx + bm->m->nu + bm->m->np), sizeof(double));
    double *col[16];
    for (int k = 0; k < 16; k++)
        col[k] = calloc((size_t)reps, sizeof(double));
    int bad = dgeev_init(&g, nx, n) != 0 || !mw || !cold_sol || !warm_sol;
    for (int k = 0; k < 16; k++)
        bad |= !col[k];
    int nfree = 0;
    double V0 = 0.0;
    for (int rep = 0; rep < reps && !bad; rep++) {
        tally cold = {0}, warm = {0};
        int order = rep % 2; /* which of cold and warm goes first */
        for (int k = 0; k < 2 && !bad; k++) {
            int is_cold = (k == 0) != order;
            bad |= run_line(&r, is_cold, is_cold ? &cold : &warm,
                            is_cold ? cold_sol : warm_sol) != AEROLIN_OK;
        }
        if (bad)
            break;
        nfree = r.rep.nfree;
        if (rep == 0) { /* the A of every warm point (re-linearised at its solution) */
            for (int i = 1; i < n && !bad; i++) {
                aerolin_linear lin;
                double *dest[3] = {aerolin_ws_x(r.ws), aerolin_ws_u(r.ws), aerolin_ws_p(r.ws)};
                for (int j = 0; j < nfree; j++)
                    dest[r.rep.free_kind[j]][r.rep.free_index[j]] = warm_sol[(size_t)i * nfree + j];
                bad |= aerolin_linearize(r.ws, &lin) != AEROLIN_OK;
                if (!bad)
                    memcpy(g.As + (size_t)i * nx * nx, lin.A, sizeof(double) * (size_t)(nx * nx));
            }
            V0 = r.d.V;
        }
        split c = split_of(&cold), w = split_of(&warm);
        double dg = dgeev_pass(&g), md = modal_pass(&g, mw, bm->m->state_names, V0);
        double lin = linearize_pass(&r, warm_sol, n);
        bad |= isnan(dg) || isnan(md) || isnan(lin);
        double v[16] = {c.total, c.trim, c.derivs, c.modes, w.total, w.setup, w.trim, w.derivs,
                        w.modes, dg, md, lin, w.total / dg, c.total / dg, c.setup, 0};
        for (int k = 0; k < 16; k++)
            col[k][rep] = v[k];
        if (rep == 0) {
            counts[0] = cold;
            counts[1] = warm;
        }
    }
    if (!bad) {
        double m[16];
        for (int k = 0; k < 15; k++)
            m[k] = median(col[k], reps);
        split c = split_of(&counts[0]), w = split_of(&counts[1]);
        const split *sp[2] = {&c, &w};
        for (int k = 0; k < 2; k++) {
            const double *v = k ? m + 4 : m; /* total trim derivs modes (cold); warm from 4 */
            double setup = k ? m[5] : m[14], total = v[0];
            double trim = k ? m[6] : m[1], derivs = k ? m[7] : m[2], modes = k ? m[8] : m[3];
            printf("| %s | %s | %.1f | %.1f | %.1f | %.1f | %.1f | %.2f / %.2f / %.2f | %.1f | "
                   "%.1f | %.1f | %.2f |\n",
                   bm->m->name, k ? "warm, chord" : "cold", total * 1e-3, setup * 1e-3,
                   trim * 1e-3, derivs * 1e-3, modes * 1e-3, sp[k]->iterations,
                   sp[k]->evaluations, sp[k]->jacobians, m[11] * 1e-3, m[9] * 1e-3,
                   (m[10] - m[9]) * 1e-3, k ? m[12] : m[13]);
        }
        out->disagreement = max_disagreement(warm_sol, cold_sol, n, nfree);
        out->points = n - 1;
        for (int threads = 1; threads <= max_threads && threads <= 2 && !bad; threads++)
            for (int cold = 0; cold < 2; cold++)
                out->rate[threads - 1][cold] =
                    throughput(bm, threads, THROUGHPUT_LINES / (cold ? 4 : 1), cold, &bad);
    }
    for (int k = 0; k < 16; k++)
        free(col[k]);
    free(cold_sol);
    free(warm_sol);
    dgeev_free(&g);
    aerolin_modal_free(mw);
    runner_free(&r);
    if (bad)
        fprintf(stderr, "%s: failed\n", bm->m->name);
    return bad;
}

int main(int argc, char **argv)
{
    int reps = argc > 1 ? atoi(argv[1]) : DEFAULT_REPS;
    reps = reps < 1 ? 1 : reps > MAX_REPS ? MAX_REPS : reps;
    if (openblas_set_num_threads)
        openblas_set_num_threads(1);
    int max_threads = 1;
#ifdef _OPENMP
    max_threads = omp_get_num_procs() < 2 ? 2 : omp_get_num_procs();
    max_threads = max_threads > 2 ? 2 : max_threads;
#endif
    if (argc > 2) /* the largest thread count of the throughput runs; 0: none (for profilers) */
        max_threads = atoi(argv[2]) < 0 ? 0 : atoi(argv[2]);
#ifndef _OPENMP
    max_threads = max_threads > 1 ? 1 : max_threads;
    printf("(built without OpenMP: 1 thread only)\n");
#endif
    static const bench_model models[] = {
        {&navion_model, "reference", NULL, 100.0, 250.0, 1.0, "ft/s"},
        {&f16_model, "cruise", "level_sl", 350.0, 800.0, 3.0, "ft/s"},
    };
    enum { NMODELS = sizeof models / sizeof models[0] };
    outcome out[NMODELS];
    memset(out, 0, sizeof out);
    printf("Per point, us of CPU (median of %d repetitions); the phases are the wall-time split "
           "scaled to the line's CPU time\n\n",
           reps);
    printf("| model | start | point | set-up | trim (with its linearisation) | derivatives | "
           "modes | iterations / evaluations / Jacobians | one linearisation | dgeev | "
           "naming (modes - dgeev) | point / dgeev |\n"
           "|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    int bad = 0;
    for (int k = 0; k < NMODELS; k++)
        bad |= bench(&models[k], reps, max_threads, &out[k]);
    printf("\n| model | line of V | points | warm vs cold solution, max rel. difference |\n"
           "|---|---|---|---|\n");
    for (int k = 0; k < NMODELS; k++)
        printf("| %s | %g..%g %s step %g | %d | %.1e |\n", models[k].m->name,
               models[k].v0 + models[k].dv, models[k].v1, models[k].unit, models[k].dv,
               out[k].points, out[k].disagreement);
    if (max_threads > 0) {
        printf("\nThroughput (wall clock; each thread runs lines of its own: %d warm lines, %d "
               "cold)\n\n| model | threads | warm points/s | cold points/s |\n|---|---|---|---|\n",
               THROUGHPUT_LINES, THROUGHPUT_LINES / 4);
        for (int k = 0; k < NMODELS; k++)
            for (int th = 1; th <= max_threads && th <= 2; th++)
                printf("| %s | %d | %.0f | %.0f |\n", models[k].m->name, th,
                       out[k].rate[th - 1][0], out[k].rate[th - 1][1]);
        printf("\nThe sweep API (aerolin_sweep_run: continuation, chord, derivatives, modes, "
               "tracking; %d lines of V)\n\n| model | threads | points/s | |\n|---|---|---|---|\n",
               SWEEP_LINES);
        for (int k = 0; k < NMODELS; k++)
            for (int th = 1; th <= max_threads && th <= 2; th++) {
                char why[256];
                double rate = sweep_api_rate(&models[k], th, why, sizeof why);
                printf("| %s | %d | %.0f | %s |\n", models[k].m->name, th, rate, why);
            }
    }
    return bad;
}
