/* peer_time.c - times a generated peer model's f, jac (A,B) and a central-difference Jacobian in one process and prints its values at the bench point. */
/*
 * Built by peer_bench.py for one level:
 *   cc -O2 -DPEER_HEADER='"peer_L0.h"' -DPEER_MODEL=peer_L0_model peer_time.c peer_L0.o -lm
 * The model is reached only through its descriptor (aerolin_model.h), as bench/bench.c does, and is
 * a separate translation unit (no LTO), so no call can be inlined or dropped.
 *
 * Method (bench/bench.c's, see bench/README.md): NPOINTS points scattered around the model's
 * `bench` point are cycled through so no call sees the inputs of the one before; every kernel runs
 * in batches calibrated to about BATCH_NS (fastest of three tries per length); the kernels are
 * interleaved within each repetition, rotating which goes first; a time is the median over the
 * repetitions and a ratio the median of the per-repetition ratios. One element of every result goes
 * into a volatile sink. The model has no der() on a right-hand side, so xd is passed as zeros.
 *
 * Output (stdout, one record per line, read by peer_bench.py):
 *   model NAME nx NX nu NU np NP
 *   param K VALUE             the descriptor's parameter defaults (%.17g)
 *   f I VALUE                 f at the bench point
 *   fx I J VALUE, fu I J VALUE, fdx I J VALUE, fdu I J VALUE   jac and central differences there
 *   time KERNEL MEDIAN_NS MIN_NS MAX_NS BATCH
 *   ratio NAME MEDIAN RATIO_OF_MINIMA
 * Usage: peer_time [repetitions]   (default 101)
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
#include PEER_HEADER

#define NPOINTS 64          /* a power of two: the index is i & (NPOINTS - 1) */
#define BATCH_NS 0.5e6      /* aim for 0.5 ms per timed batch */
#define DEFAULT_REPS 101
#define MAX_REPS 1001

static volatile double sink;

typedef struct workspace {
    const aerolin_model *m;
    int nx, nu, np;
    double *x, *xd, *u;          /* NPOINTS points */
    double *p, *f, *fx, *fxd, *fu;
    bench_fd fd;                 /* FD Jacobian and its scratch */
} workspace;

static unsigned long long rng_state = BENCH_RNG_SEED;

enum kernel { K_F, K_JAC, K_FD, NKERNELS };
static const char *const kernel_names[NKERNELS] = {"f", "jac", "fd"};

static int run_kernel(const workspace *w, int k, long i) {
    long pt = i & (NPOINTS - 1);
    const double *x = w->x + pt * w->nx, *xd = w->xd + pt * w->nx, *u = w->u + pt * w->nu;
    int rc;
    if (k == K_F) {
        rc = w->m->f(x, xd, u, w->p, w->f);
        sink += w->f[i % w->nx];
    } else if (k == K_JAC) {
        rc = w->m->jac(x, xd, u, w->p, w->fx, w->fxd, w->fu);
        sink += w->fx[i % (w->nx * w->nx)] + w->fu[i % (w->nx * w->nu)];
    } else {
        rc = bench_fd_jacobian(w->m, &w->fd, x, xd, u, w->p);
        sink += w->fd.fd_x[i % (w->nx * w->nx)];
    }
    return rc;
}

static double time_batch(const workspace *w, int k, long n, int *rc) {
    double t0 = bench_now_ns();
    for (long i = 0; i < n; i++)
        *rc |= run_kernel(w, k, i);
    return (bench_now_ns() - t0) / (double)n;
}

/* Half-widths of the scatter around the bench point (SI units), by state/input name. */
static double spread(const char *name) {
    static const struct { const char *name; double half_width; } table[] = {
        {"ub", 5}, {"vb", 1}, {"wb", 2}, {"pb", 0.05}, {"qb", 0.05}, {"rb", 0.05},
        {"phi", 0.1}, {"theta", 0.05}, {"T", 100}, {"de", 0.02}, {"da", 0.02}, {"dr", 0.02}};
    for (size_t k = 0; k < sizeof table / sizeof table[0]; k++)
        if (strcmp(table[k].name, name) == 0)
            return table[k].half_width;
    return 0.01;
}

static int parse_reps(int argc, char **argv) {
    if (argc > 2) {
        fprintf(stderr, "usage: peer_time [repetitions]\n");
        return -1;
    }
    if (argc < 2)
        return DEFAULT_REPS;
    char *end;
    errno = 0;
    long r = strtol(argv[1], &end, 10);
    if (errno || *end || end == argv[1] || r < 1 || r > MAX_REPS) {
        fprintf(stderr, "peer_time: repetitions must be an integer in 1..%d, got '%s'\n", MAX_REPS,
                argv[1]);
        return -1;
    }
    return (int)r;
}

/* x0, u0 := the model's `bench` point (unmentioned values 0); parameters keep their defaults. */
static int bench_point(const aerolin_model *m, double *x0, double *u0) {
    const aerolin_point *pt = NULL;
    for (int k = 0; k < m->npoints; k++)
        if (strcmp(m->points[k].name, "bench") == 0)
            pt = &m->points[k];
    if (!pt) {
        fprintf(stderr, "peer_time: the model has no operating point 'bench'\n");
        return -1;
    }
    for (int k = 0; k < pt->nvalues; k++) {
        const aerolin_point_value *pv = &pt->values[k];
        if (pv->kind == 0 && pv->index >= 0 && pv->index < m->nx)
            x0[pv->index] = pv->value;
        else if (pv->kind == 1 && pv->index >= 0 && pv->index < m->nu)
            u0[pv->index] = pv->value;
        else {
            fprintf(stderr, "peer_time: point 'bench' sets something other than a state or input\n");
            return -1;
        }
    }
    return 0;
}

static void print_matrix(const char *tag, const double *a, int rows, int cols) {
    for (int j = 0; j < cols; j++)
        for (int i = 0; i < rows; i++)
            printf("%s %d %d %.17g\n", tag, i, j, a[i + (size_t)j * rows]);
}

/* The values at the bench point: the model's f, jac and the central-difference Jacobian. */
static int print_values(workspace *w, const double *x0, const double *u0) {
    const aerolin_model *m = w->m;
    int rc = m->f(x0, w->xd, u0, w->p, w->f);
    rc |= m->jac(x0, w->xd, u0, w->p, w->fx, w->fxd, w->fu);
    rc |= bench_fd_jacobian(w->m, &w->fd, x0, w->xd, u0, w->p);
    printf("model %s nx %d nu %d np %d\n", m->name, w->nx, w->nu, w->np);
    for (int k = 0; k < w->np; k++)
        printf("param %d %.17g\n", k, m->param_defaults[k]);
    for (int i = 0; i < w->nx; i++)
        printf("f %d %.17g\n", i, w->f[i]);
    print_matrix("fx", w->fx, w->nx, w->nx);
    print_matrix("fu", w->fu, w->nx, w->nu);
    print_matrix("fdx", w->fd.fd_x, w->nx, w->nx);
    print_matrix("fdu", w->fd.fd_u, w->nx, w->nu);
    for (int k = 0; k < w->nx * w->nx; k++)
        if (w->fxd[k] != 0)
            rc |= 2; /* the model has no der() terms: df/dxd must be 0 */
    return rc;
}

static void time_kernels(workspace *w, int reps, int *rc) {
    long batch[NKERNELS];
    for (int k = 0; k < NKERNELS; k++) {
        long n = 4;
        for (;;) {
            double best = time_batch(w, k, n, rc);
            for (int t = 0; t < 2; t++)
                best = fmin(best, time_batch(w, k, n, rc));
            if (n >= (1L << 26) || best * (double)n >= BATCH_NS)
                break;
            n *= 2;
        }
        batch[k] = n;
    }
    double *samples = bench_alloc((size_t)NKERNELS * reps, "peer_time");
    for (int r = 0; r < reps; r++)
        for (int s = 0; s < NKERNELS; s++) {
            int k = (r + s) % NKERNELS;
            samples[(size_t)k * reps + r] = time_batch(w, k, batch[k], rc);
        }
    enum { R_JAC_F, R_FD_JAC, R_FD_F, NRATIOS };
    static const int ratio_of[NRATIOS][2] = {{K_JAC, K_F}, {K_FD, K_JAC}, {K_FD, K_F}};
    static const char *const ratio_names[NRATIOS] = {"jac/f", "fd/jac", "fd/f"};
    double *ratios = bench_alloc((size_t)NRATIOS * reps, "peer_time"), lo[NKERNELS];
    for (int q = 0; q < NRATIOS; q++)
        for (int r = 0; r < reps; r++)
            ratios[(size_t)q * reps + r] = samples[(size_t)ratio_of[q][0] * reps + r] /
                                           samples[(size_t)ratio_of[q][1] * reps + r];
    for (int k = 0; k < NKERNELS; k++) {
        double *v = samples + (size_t)k * reps, med = bench_median(v, reps);
        lo[k] = v[0];
        printf("time %s %.2f %.2f %.2f %ld\n", kernel_names[k], med, v[0], v[reps - 1], batch[k]);
    }
    for (int q = 0; q < NRATIOS; q++)
        printf("ratio %s %.4f %.4f\n", ratio_names[q], bench_median(ratios + (size_t)q * reps, reps),
               lo[ratio_of[q][0]] / lo[ratio_of[q][1]]);
    free(samples);
    free(ratios);
}

int main(int argc, char **argv) {
    int reps = parse_reps(argc, argv);
    if (reps < 0)
        return 2;
    workspace w = {0};
    const aerolin_model *m = w.m = &PEER_MODEL;
    if (m->abi_version != AEROLIN_ABI_VERSION) {
        fprintf(stderr, "peer_time: model ABI %d, built for %d\n", m->abi_version,
                AEROLIN_ABI_VERSION);
        return 1;
    }
    int nx = w.nx = m->nx, nu = w.nu = m->nu, np = w.np = m->np;
    w.x = bench_alloc((size_t)NPOINTS * nx, "peer_time");
    w.xd = bench_alloc((size_t)NPOINTS * nx, "peer_time");
    w.u = bench_alloc((size_t)NPOINTS * nu, "peer_time");
    w.p = bench_alloc((size_t)np, "peer_time");
    w.f = bench_alloc((size_t)nx, "peer_time");
    w.fx = bench_alloc((size_t)nx * nx, "peer_time");
    w.fxd = bench_alloc((size_t)nx * nx, "peer_time");
    w.fu = bench_alloc((size_t)nx * nu, "peer_time");
    w.fd.fd_x = bench_alloc((size_t)nx * nx, "peer_time");
    w.fd.fd_u = bench_alloc((size_t)nx * nu, "peer_time");
    w.fd.xw = bench_alloc((size_t)nx, "peer_time");
    w.fd.uw = bench_alloc((size_t)nu, "peer_time");
    w.fd.fp = bench_alloc((size_t)nx, "peer_time");
    w.fd.fm = bench_alloc((size_t)nx, "peer_time");
    double *x0 = bench_alloc((size_t)nx, "peer_time"), *u0 = bench_alloc((size_t)nu, "peer_time");
    memcpy(w.p, m->param_defaults, (size_t)np * sizeof *w.p);
    if (bench_point(m, x0, u0) != 0)
        return 1;
    int rc = print_values(&w, x0, u0);
    for (int k = 0; k < NPOINTS; k++) {
        for (int i = 0; i < nx; i++)
            w.x[(size_t)k * nx + i] = x0[i] + spread(m->state_names[i]) * bench_uniform_pm1(&rng_state);
        for (int i = 0; i < nu; i++)
            w.u[(size_t)k * nu + i] = u0[i] + spread(m->input_names[i]) * bench_uniform_pm1(&rng_state);
    }
    time_kernels(&w, reps, &rc);
    double *bufs[] = {w.x, w.xd, w.u, w.p, w.f, w.fx, w.fxd, w.fu, w.fd.fd_x, w.fd.fd_u,
                      w.fd.xw, w.fd.uw, w.fd.fp, w.fd.fm, x0, u0};
    for (size_t k = 0; k < sizeof bufs / sizeof bufs[0]; k++)
        free(bufs[k]);
    if (rc) {
        fprintf(stderr, "peer_time: a model function returned non-zero or df/dxd is not 0\n");
        return 1;
    }
    printf("sink %g\n", (double)sink);
    return 0;
}
