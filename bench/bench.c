/* bench.c - times the generated Navion f, jac and eval against a central-difference Jacobian of f, in one run. */
/*
 * Method (see bench/README.md): NPOINTS input points scattered around the model's "reference"
 * operating point are cycled through so no call sees the inputs of the previous one; each kernel
 * runs in batches calibrated to about BATCH_NS; the kernels are interleaved within every
 * repetition (rotating which goes first) and the figure reported is the median over the
 * repetitions. Ratios are the medians of the per-repetition ratios: the kernels of one
 * repetition run within a few milliseconds of each other, so they share the machine's load.
 * One element of every result goes into a volatile sink so no call can be dropped.
 * Usage: aerolin_bench [repetitions]   (default 101)
 */
#define _POSIX_C_SOURCE 199309L
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_util.h"
#include "navion.h"

#define NPOINTS 64          /* a power of two: the index is i & (NPOINTS - 1) */
#define BATCH_NS 0.5e6      /* aim for 0.5 ms per timed batch */
#define DEFAULT_REPS 101
#define MAX_REPS 1001

static volatile double sink;

typedef struct workspace {
    const aerolin_model *m;
    int nx, nu, ny, np;
    double *x, *xd, *u;     /* NPOINTS points, each nx / nx / nu long */
    double *p;              /* np, the defaults with the point's overrides */
    double *f, *fx, *fxd, *fu, *y, *yx, *yxd, *yu;   /* outputs */
    bench_fd fd;            /* FD Jacobian (nx*nx, nx*nu) and its scratch */
} workspace;

static unsigned long long rng_state = BENCH_RNG_SEED;

enum kernel { K_F, K_JAC, K_EVAL, K_FD, NKERNELS };
static const char *const kernel_names[NKERNELS] = {"f", "jac (fx fxd fu)", "eval (all)",
                                                   "central-diff jac"};

static int run_kernel(const workspace *w, int k, long i) {
    long pt = i & (NPOINTS - 1);
    const double *x = w->x + pt * w->nx, *xd = w->xd + pt * w->nx, *u = w->u + pt * w->nu;
    int rc;
    switch (k) {
    case K_F:
        rc = w->m->f(x, xd, u, w->p, w->f);
        sink += w->f[i % w->nx];
        break;
    case K_JAC:
        rc = w->m->jac(x, xd, u, w->p, w->fx, w->fxd, w->fu);
        sink += w->fx[i % (w->nx * w->nx)] + w->fu[i % (w->nx * w->nu)];
        break;
    case K_EVAL:
        if (!w->m->eval) /* generated without --eval: time nothing, report it so */
            return 0;
        rc = w->m->eval(x, xd, u, w->p, w->f, w->fx, w->fxd, w->fu, w->y, w->yx, w->yxd, w->yu);
        sink += w->fx[i % (w->nx * w->nx)] + w->y[i % w->ny];
        break;
    default:
        rc = bench_fd_jacobian(w->m, &w->fd, x, xd, u, w->p);
        sink += w->fd.fd_x[i % (w->nx * w->nx)];
        break;
    }
    return rc;
}

/* ns per call over one batch of n calls. */
static double time_batch(const workspace *w, int k, long n, int *rc) {
    double t0 = bench_now_ns();
    for (long i = 0; i < n; i++)
        *rc |= run_kernel(w, k, i);
    return (bench_now_ns() - t0) / (double)n;
}

/* The spread of the scattered points, by state/input name (others: 0.05 of their unit). */
static double spread(const char *name) {
    static const struct { const char *name; double half_width; } table[] = {
        {"u", 10}, {"v", 5}, {"w", 5}, {"p", 0.2}, {"q", 0.2}, {"r", 0.2},
        {"phi", 0.2}, {"theta", 0.1}, {"thrust", 50}, {"de", 0.05}, {"da", 0.05}, {"dr", 0.05}};
    for (size_t k = 0; k < sizeof table / sizeof table[0]; k++)
        if (strcmp(table[k].name, name) == 0)
            return table[k].half_width;
    return 0.05;
}

static int all_finite(const double *v, int n) {
    for (int i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

int main(int argc, char **argv) {
    int reps = DEFAULT_REPS;
    if (argc > 2) {
        fprintf(stderr, "usage: aerolin_bench [repetitions]\n");
        return 2;
    }
    if (argc == 2) {
        char *end;
        errno = 0;
        long r = strtol(argv[1], &end, 10);
        if (errno || *end || end == argv[1] || r < 1 || r > MAX_REPS) {
            fprintf(stderr, "aerolin_bench: repetitions must be an integer in 1..%d, got '%s'\n",
                    MAX_REPS, argv[1]);
            return 2;
        }
        reps = (int)r;
    }

    workspace w = {0};
    const aerolin_model *m = w.m = &navion_model;
    if (m->abi_version != AEROLIN_ABI_VERSION) {
        fprintf(stderr, "aerolin_bench: model ABI %d, built for %d\n", m->abi_version,
                AEROLIN_ABI_VERSION);
        return 1;
    }
    int nx = w.nx = m->nx, nu = w.nu = m->nu, ny = w.ny = m->ny, np = w.np = m->np;
    if (nx < 1 || nu < 1 || ny < 1) {
        fprintf(stderr, "aerolin_bench: the model needs states, inputs and outputs\n");
        return 1;
    }
    w.x = bench_alloc((size_t)NPOINTS * nx, "aerolin_bench");
    w.xd = bench_alloc((size_t)NPOINTS * nx, "aerolin_bench");
    w.u = bench_alloc((size_t)NPOINTS * nu, "aerolin_bench");
    w.p = bench_alloc((size_t)np, "aerolin_bench");
    w.f = bench_alloc((size_t)nx, "aerolin_bench");
    w.fx = bench_alloc((size_t)nx * nx, "aerolin_bench");
    w.fxd = bench_alloc((size_t)nx * nx, "aerolin_bench");
    w.fu = bench_alloc((size_t)nx * nu, "aerolin_bench");
    w.y = bench_alloc((size_t)ny, "aerolin_bench");
    w.yx = bench_alloc((size_t)ny * nx, "aerolin_bench");
    w.yxd = bench_alloc((size_t)ny * nx, "aerolin_bench");
    w.yu = bench_alloc((size_t)ny * nu, "aerolin_bench");
    w.fd.fd_x = bench_alloc((size_t)nx * nx, "aerolin_bench");
    w.fd.fd_u = bench_alloc((size_t)nx * nu, "aerolin_bench");
    w.fd.xw = bench_alloc((size_t)nx, "aerolin_bench");
    w.fd.uw = bench_alloc((size_t)nu, "aerolin_bench");
    w.fd.fp = bench_alloc((size_t)nx, "aerolin_bench");
    w.fd.fm = bench_alloc((size_t)nx, "aerolin_bench");

    /* The reference point (states, inputs, parameter overrides) ... */
    const aerolin_point *ref = NULL;
    for (int k = 0; k < m->npoints; k++)
        if (strcmp(m->points[k].name, "reference") == 0)
            ref = &m->points[k];
    if (!ref) {
        fprintf(stderr, "aerolin_bench: the model has no operating point 'reference'\n");
        return 1;
    }
    double *x0 = bench_alloc((size_t)nx, "aerolin_bench"), *u0 = bench_alloc((size_t)nu, "aerolin_bench");
    memcpy(w.p, m->param_defaults, (size_t)np * sizeof *w.p);
    for (int k = 0; k < ref->nvalues; k++) {
        const aerolin_point_value *pv = &ref->values[k];
        int n = pv->kind == 0 ? nx : pv->kind == 1 ? nu : np;
        if (pv->kind < 0 || pv->kind > 2 || pv->index < 0 || pv->index >= n) {
            fprintf(stderr, "aerolin_bench: invalid value in point 'reference'\n");
            return 1;
        }
        (pv->kind == 0 ? x0 : pv->kind == 1 ? u0 : w.p)[pv->index] = pv->value;
    }
    /* ... and NPOINTS points scattered around it, each with a consistent xd = f(x, xd, u, p). */
    for (int k = 0; k < NPOINTS; k++) {
        double *x = w.x + (size_t)k * nx, *xd = w.xd + (size_t)k * nx, *u = w.u + (size_t)k * nu;
        for (int i = 0; i < nx; i++)
            x[i] = x0[i] + spread(m->state_names[i]) * bench_uniform_pm1(&rng_state);
        for (int i = 0; i < nu; i++)
            u[i] = u0[i] + spread(m->input_names[i]) * bench_uniform_pm1(&rng_state);
        for (int it = 0; it < 20; it++) {
            if (m->f(x, xd, u, w.p, w.f) != 0 || !all_finite(w.f, nx)) {
                fprintf(stderr, "aerolin_bench: f failed or is not finite at point %d\n", k);
                return 1;
            }
            memcpy(xd, w.f, (size_t)nx * sizeof *xd);
        }
    }

    /* Accuracy: FD against the generated Jacobian at every point. Element-wise relative
     * difference over the entries that are not negligible in their column (|J| >= 1e-6 of the
     * column's largest), and the column-wise norm-wise relative difference. */
    double max_rel = 0, max_col = 0;
    int rc = 0;
    for (int k = 0; k < NPOINTS; k++) {
        const double *x = w.x + (size_t)k * nx, *xd = w.xd + (size_t)k * nx;
        const double *u = w.u + (size_t)k * nu;
        rc |= m->jac(x, xd, u, w.p, w.fx, w.fxd, w.fu);
        rc |= bench_fd_jacobian(w.m, &w.fd, x, xd, u, w.p);
        for (int j = 0; j < nx + nu; j++) {
            const double *a = j < nx ? w.fx + (size_t)j * nx : w.fu + (size_t)(j - nx) * nx;
            const double *b = j < nx ? w.fd.fd_x + (size_t)j * nx : w.fd.fd_u + (size_t)(j - nx) * nx;
            double colmax = 0, diffmax = 0;
            for (int i = 0; i < nx; i++) {
                colmax = fmax(colmax, fabs(a[i]));
                diffmax = fmax(diffmax, fabs(a[i] - b[i]));
            }
            if (!isfinite(colmax) || !isfinite(diffmax)) {
                fprintf(stderr, "aerolin_bench: non-finite Jacobian at point %d\n", k);
                return 1;
            }
            if (colmax > 0) {
                max_col = fmax(max_col, diffmax / colmax);
                for (int i = 0; i < nx; i++)
                    if (fabs(a[i]) >= 1e-6 * colmax)
                        max_rel = fmax(max_rel, fabs(a[i] - b[i]) / fabs(a[i]));
            } else {
                max_col = fmax(max_col, diffmax); /* an all-zero column: FD must be ~0 too */
            }
        }
    }
    if (rc) {
        fprintf(stderr, "aerolin_bench: a model function returned non-zero\n");
        return 1;
    }

    /* Calibrate each kernel's batch length, then interleave the repetitions. */
    long batch[NKERNELS];
    for (int k = 0; k < NKERNELS; k++) {
        long n = 4;
        for (;;) {
            /* the fastest of three tries, so a moment of load does not cut the batch short */
            double best = time_batch(&w, k, n, &rc);
            for (int t = 0; t < 2; t++)
                best = fmin(best, time_batch(&w, k, n, &rc));
            if (n >= (1L << 26) || best * (double)n >= BATCH_NS)
                break;
            n *= 2;
        }
        batch[k] = n;
    }
    double *samples = bench_alloc((size_t)NKERNELS * reps, "aerolin_bench");
    for (int r = 0; r < reps; r++)
        for (int s = 0; s < NKERNELS; s++) {
            int k = (r + s) % NKERNELS;
            samples[(size_t)k * reps + r] = time_batch(&w, k, batch[k], &rc);
        }
    if (rc) {
        fprintf(stderr, "aerolin_bench: a model function returned non-zero\n");
        return 1;
    }
    /* Per-repetition ratios first (the samples are still in time order), then the sort. */
    enum { R_JAC_F, R_EVAL_JAC, R_FD_JAC, R_FD_F, NRATIOS };
    static const int ratio_of[NRATIOS][2] = {{K_JAC, K_F}, {K_EVAL, K_JAC}, {K_FD, K_JAC},
                                             {K_FD, K_F}};
    double *ratios = bench_alloc((size_t)NRATIOS * reps, "aerolin_bench");
    for (int q = 0; q < NRATIOS; q++)
        for (int r = 0; r < reps; r++)
            ratios[(size_t)q * reps + r] = samples[(size_t)ratio_of[q][0] * reps + r] /
                                           samples[(size_t)ratio_of[q][1] * reps + r];
    double med[NKERNELS], lo[NKERNELS], hi[NKERNELS], ratio_med[NRATIOS];
    for (int k = 0; k < NKERNELS; k++) {
        double *v = samples + (size_t)k * reps;
        med[k] = bench_median(v, reps);
        lo[k] = v[0];
        hi[k] = v[reps - 1];
    }
    for (int q = 0; q < NRATIOS; q++)
        ratio_med[q] = bench_median(ratios + (size_t)q * reps, reps);

    printf("aerolin_bench: model %s (%s), from %s\n", m->name, m->generator, m->model_file);
    printf("nx %d, nu %d, ny %d, np %d; %d input points; %d interleaved repetitions, medians\n",
           nx, nu, ny, np, NPOINTS, reps);
    printf("%-18s %12s %12s %12s %10s\n", "kernel", "ns/call", "min", "max", "calls/rep");
    for (int k = 0; k < NKERNELS; k++)
        printf("%-18s %12.1f %12.1f %12.1f %10ld\n", kernel_names[k], med[k], lo[k], hi[k],
               batch[k]);
    if (!m->eval)
        printf("(eval: the model was generated without --eval; its row and ratios are empty)\n");
    printf("central differences use %d evaluations of f\n", 2 * (nx + nu));
    printf("ratios (median of per-repetition ratios): jac/f %.2f   eval/jac %.2f   fd/jac %.2f   "
           "fd/f %.2f\n",
           ratio_med[R_JAC_F], ratio_med[R_EVAL_JAC], ratio_med[R_FD_JAC], ratio_med[R_FD_F]);
    printf("ratios of the minima:                     jac/f %.2f   eval/jac %.2f   fd/jac %.2f   "
           "fd/f %.2f\n",
           lo[K_JAC] / lo[K_F], lo[K_EVAL] / lo[K_JAC], lo[K_FD] / lo[K_JAC], lo[K_FD] / lo[K_F]);
    printf("accuracy of FD against jac over %d points: max rel. %.2e (entries >= 1e-6 of their "
           "column), max column-wise %.2e\n",
           NPOINTS, max_rel, max_col);

    free(samples);
    free(ratios);
    free(x0);
    free(u0);
    double *bufs[] = {w.x, w.xd, w.u, w.p, w.f, w.fx, w.fxd, w.fu, w.y, w.yx, w.yxd, w.yu,
                      w.fd.fd_x, w.fd.fd_u, w.fd.xw, w.fd.uw, w.fd.fp, w.fd.fm};
    for (size_t k = 0; k < sizeof bufs / sizeof bufs[0]; k++)
        free(bufs[k]);
    /* Central differences with this step are good to about 1e-8 here; far worse means the
     * generated Jacobian and f disagree, and the timings would be of a wrong program. */
    if (max_col > 1e-5) {
        fprintf(stderr, "aerolin_bench: jac and the FD Jacobian disagree (%.2e)\n", max_col);
        return 1;
    }
    return 0;
}
