/* bench_util.h - what aerolin's benchmarks share: the clock, the central-difference step and Jacobian, medians, a fixed random sequence. */
/* Header-only (static inline), so each benchmark stays one translation unit plus its generated model
 * (bench.c through CMake, bench/peer/peer_time.c compiled by peer_bench.py with -I bench). The
 * model is reached through its descriptor only (aerolin_model.h). */
#ifndef AEROLIN_BENCH_UTIL_H
#define AEROLIN_BENCH_UTIL_H

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "aerolin_model.h"

/* CLOCK_MONOTONIC in ns (needs _POSIX_C_SOURCE >= 199309L before the first #include). */
static inline double bench_now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

/* The usual central-difference step: cbrt(eps) relative, made exactly representable. */
static inline double bench_fd_step(double v)
{
    double h = cbrt(DBL_EPSILON) * fmax(1.0, fabs(v));
    volatile double t = v + h;
    return t - v;
}

/* Scratch and results of bench_fd_jacobian: xw (nx), uw (nu), fp, fm (nx); fd_x (nx*nx), fd_u
 * (nx*nu), column-major like the generated Jacobians. */
typedef struct bench_fd {
    double *xw, *uw, *fp, *fm;
    double *fd_x, *fd_u;
} bench_fd;

/* df/dx and df/du at fixed xd by central differences: 2*(nx+nu) evaluations of f. Returns the
 * or of f's return codes. */
static inline int bench_fd_jacobian(const aerolin_model *m, const bench_fd *s, const double *x,
                                    const double *xd, const double *u, const double *p)
{
    int nx = m->nx, nu = m->nu, rc = 0;
    memcpy(s->xw, x, (size_t)nx * sizeof *x);
    memcpy(s->uw, u, (size_t)nu * sizeof *u);
    for (int j = 0; j < nx + nu; j++) {
        double *v = j < nx ? &s->xw[j] : &s->uw[j - nx];
        double *col = j < nx ? s->fd_x + (size_t)j * nx : s->fd_u + (size_t)(j - nx) * nx;
        double v0 = *v, h = bench_fd_step(v0);
        *v = v0 + h;
        rc |= m->f(s->xw, xd, s->uw, p, s->fp);
        *v = v0 - h;
        rc |= m->f(s->xw, xd, s->uw, p, s->fm);
        *v = v0;
        for (int i = 0; i < nx; i++)
            col[i] = (s->fp[i] - s->fm[i]) / (2 * h);
    }
    return rc;
}

static inline int bench_cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Sorts v (n > 0) and returns its median. */
static inline double bench_median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, bench_cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* xorshift64* in [-1, 1): a fixed, portable sequence, so every run times the same inputs. Start
 * *state at BENCH_RNG_SEED. */
#define BENCH_RNG_SEED 0x9E3779B97F4A7C15ull
static inline double bench_uniform_pm1(unsigned long long *state)
{
    *state ^= *state >> 12;
    *state ^= *state << 25;
    *state ^= *state >> 27;
    unsigned long long r = *state * 2685821657736338717ull;
    return (double)(r >> 11) / 9007199254740992.0 * 2.0 - 1.0;
}

/* n zeroed doubles (at least one); exits with "who: out of memory" if there are none to have. */
static inline double *bench_alloc(size_t n, const char *who)
{
    double *v = calloc(n ? n : 1, sizeof *v);
    if (!v) {
        fprintf(stderr, "%s: out of memory\n", who);
        exit(1);
    }
    return v;
}

#endif /* AEROLIN_BENCH_UTIL_H */
