/* expm.c - the matrix exponential by scaling and squaring with diagonal Pade approximants (Higham 2005), the rational solve by LAPACK dgesv. */
#include "aerolin.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* N. J. Higham, "The scaling and squaring method for the matrix exponential revisited", SIAM J.
 * Matrix Anal. Appl. 26(4), 2005: Table 2.3 (theta_m, the largest 1-norm for which the [m/m]
 * approximant meets unit roundoff in backward error) and the coefficients b_k of p_m(x) =
 * sum b_k x^k, q_m(x) = p_m(-x), r_m = p_m / q_m. */
static const double theta[] = {1.495585217958292e-2, 2.539398330063230e-1, 9.504178996162932e-1,
                               2.097847961257068e0, 5.371920351148152e0};
static const int degree[] = {3, 5, 7, 9, 13};
static const double b3[] = {120.0, 60.0, 12.0, 1.0};
static const double b5[] = {30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0};
static const double b7[] = {17297280.0, 8648640.0, 1995840.0, 277200.0, 25200.0, 1512.0, 56.0, 1.0};
static const double b9[] = {17643225600.0, 8821612800.0, 2075673600.0, 302702400.0, 30270240.0,
                            2162160.0, 110880.0, 3960.0, 90.0, 1.0};
static const double b13[] = {64764752532480000.0, 32382376266240000.0, 7771770303897600.0,
                             1187353796428800.0, 129060195264000.0, 10559470521600.0,
                             670442572800.0, 33522128640.0, 1323241920.0, 40840800.0, 960960.0,
                             16380.0, 182.0, 1.0};

/* Z = X Y, all n x n column-major (Z distinct from X and Y). */
static void mat_mul(int n, const double *X, const double *Y, double *Z)
{
    for (int j = 0; j < n; j++) {
        double *zj = Z + (size_t)j * n;
        for (int i = 0; i < n; i++)
            zj[i] = 0.0;
        for (int k = 0; k < n; k++) {
            double ykj = Y[k + (size_t)j * n];
            const double *xk = X + (size_t)k * n;
            for (int i = 0; i < n; i++)
                zj[i] += xk[i] * ykj;
        }
    }
}

static double norm1(int n, const double *A)
{
    double best = 0.0;
    for (int j = 0; j < n; j++) {
        double s = 0.0;
        for (int i = 0; i < n; i++)
            s += fabs(A[i + (size_t)j * n]);
        if (s > best || isnan(s))
            best = s;
    }
    return best;
}

/* Scratch of one exponential: the scaled A, its even powers, U, V and the pivots. */
typedef struct expm_work {
    double *a, *a2, *a4, *a6, *a8, *u, *v, *t;
    lapack_int *ipiv;
} expm_work;

/* out = sum_k c[k] P[k] + c0 I over the given powers (np of them). */
static void combine(int n, double *out, double c0, int np, const double *const *P, const double *c)
{
    size_t nn = (size_t)n * n;
    for (size_t e = 0; e < nn; e++) {
        double s = 0.0;
        for (int k = 0; k < np; k++)
            s += c[k] * P[k][e];
        out[e] = s;
    }
    for (int i = 0; i < n; i++)
        out[i + (size_t)i * n] += c0;
}

/* U and V of the [m/m] approximant for m < 13: U = A sum_{k odd} b_k A^{k-1}, V = sum_{k even}
 * b_k A^k, from A2 .. A8 (w->a2 is computed by the caller). */
static void pade_low(int n, int m, const double *b, expm_work *w)
{
    const double *pw[4] = {w->a2, w->a4, w->a6, w->a8};
    int np = (m - 1) / 2; /* even powers beyond I that the degree needs */
    if (np >= 2)
        mat_mul(n, w->a2, w->a2, w->a4);
    if (np >= 3)
        mat_mul(n, w->a2, w->a4, w->a6);
    if (np >= 4)
        mat_mul(n, w->a4, w->a4, w->a8);
    double codd[4], ceven[4];
    for (int k = 0; k < np; k++) {
        codd[k] = b[2 * k + 3];
        ceven[k] = b[2 * k + 2];
    }
    combine(n, w->t, b[1], np, pw, codd);
    mat_mul(n, w->a, w->t, w->u);
    combine(n, w->v, b[0], np, pw, ceven);
}

/* U and V of the [13/13] approximant with Higham's nesting (six multiplications in all). */
static void pade13(int n, expm_work *w)
{
    const double *hi[3] = {w->a6, w->a4, w->a2};
    mat_mul(n, w->a2, w->a2, w->a4);
    mat_mul(n, w->a2, w->a4, w->a6);
    const double cu_hi[3] = {b13[13], b13[11], b13[9]}, cu_lo[3] = {b13[7], b13[5], b13[3]};
    const double cv_hi[3] = {b13[12], b13[10], b13[8]}, cv_lo[3] = {b13[6], b13[4], b13[2]};
    size_t nn = (size_t)n * n;
    /* U = A [A6 (b13 A6 + b11 A4 + b9 A2) + b7 A6 + b5 A4 + b3 A2 + b1 I] */
    combine(n, w->a8, 0.0, 3, hi, cu_hi);
    mat_mul(n, w->a6, w->a8, w->t);
    combine(n, w->v, b13[1], 3, hi, cu_lo);
    for (size_t e = 0; e < nn; e++)
        w->t[e] += w->v[e];
    mat_mul(n, w->a, w->t, w->u);
    /* V = A6 (b12 A6 + b10 A4 + b8 A2) + b6 A6 + b4 A4 + b2 A2 + b0 I */
    combine(n, w->a8, 0.0, 3, hi, cv_hi);
    mat_mul(n, w->a6, w->a8, w->t);
    combine(n, w->v, b13[0], 3, hi, cv_lo);
    for (size_t e = 0; e < nn; e++)
        w->v[e] += w->t[e];
}

/* r_m(A) = (V - U)^-1 (V + U) into w->t (dgesv); then squared s times into out. */
static int solve_and_square(int n, expm_work *w, int s, double *out)
{
    size_t nn = (size_t)n * n;
    for (size_t e = 0; e < nn; e++) {
        double u = w->u[e], v = w->v[e];
        w->a2[e] = v - u; /* the powers are no longer needed: reuse their storage */
        w->t[e] = v + u;
    }
    lapack_int info = LAPACKE_dgesv_work(LAPACK_COL_MAJOR, n, n, w->a2, n, w->ipiv, w->t, n);
    if (info < 0)
        return AEROLIN_ERR_LAPACK;
    if (info > 0)
        return AEROLIN_NONFINITE; /* q_m(A) singular: only with entries at overflow */
    double *cur = w->t, *next = w->a4;
    for (int k = 0; k < s; k++) {
        mat_mul(n, cur, cur, next);
        double *swap = cur;
        cur = next;
        next = swap;
    }
    for (size_t e = 0; e < nn; e++) {
        if (!isfinite(cur[e]))
            return AEROLIN_NONFINITE;
        out[e] = cur[e];
    }
    return AEROLIN_OK;
}

int aerolin_expm(int n, const double *A, double *expA)
{
    if (n < 1 || !A || !expA)
        return AEROLIN_ERR_ARGUMENT;
    size_t nn = (size_t)n * n;
    for (size_t e = 0; e < nn; e++)
        if (!isfinite(A[e]))
            return AEROLIN_ERR_VALUE;
    if (nn > ((size_t)-1) / (9 * sizeof(double)))
        return AEROLIN_ERR_NOMEM;
    double *block = malloc(8 * nn * sizeof(double) + (size_t)n * sizeof(lapack_int));
    if (!block)
        return AEROLIN_ERR_NOMEM;
    expm_work w = {block,          block + nn,     block + 2 * nn, block + 3 * nn,
                   block + 4 * nn, block + 5 * nn, block + 6 * nn, block + 7 * nn,
                   (lapack_int *)(block + 8 * nn)};
    double norm = norm1(n, A);
    const double *const coeffs[] = {b3, b5, b7, b9};
    int s = 0, status;
    memcpy(w.a, A, nn * sizeof(double));
    int k = 0;
    while (k < 4 && norm > theta[k])
        k++;
    if (k < 4) {
        mat_mul(n, w.a, w.a, w.a2);
        pade_low(n, degree[k], coeffs[k], &w);
    } else {
        /* 2^-s A has norm <= theta_13; s is at most about 1030 for finite entries */
        s = (int)ceil(log2(norm / theta[4]));
        if (s < 0)
            s = 0;
        double scale = ldexp(1.0, -s);
        for (size_t e = 0; e < nn; e++)
            w.a[e] *= scale;
        mat_mul(n, w.a, w.a, w.a2);
        pade13(n, &w);
    }
    status = solve_and_square(n, &w, s, expA);
    free(block);
    return status;
}
