/* tf.c - single-input single-output transfer functions: minimal realisation, poles (dgeev), transmission zeros (dggev on the Rosenbrock pencil), gain, polynomials and the frequency-response self-check. */
#include "tf_internal.h"

#include <complex.h>
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define TF_DEFAULT_TOL 1e-10   /* staircase: a coupling below this times ||A||_F is zero */
#define TF_INFINITE 1e-9       /* pencil eigenvalue with |beta| <= this |alpha| is infinite */
#define TF_SNAP 1e-12          /* |lambda| <= this times the pencil's norm is 0 exactly */
#define TF_NEAR 1e-6           /* kept pole-zero pairs closer than this (1 + |p|) are counted */
#define TF_CHECK_POINTS 8

aerolin_tf *aerolin_tf_create(int nx)
{
    if (nx < 0 || nx > 100000)
        return NULL;
    size_t n = (size_t)nx;
    aerolin_tf *tf = calloc(1, sizeof *tf);
    double *block = calloc(2 * (n + 1) + 6 * n + 1, sizeof(double));
    if (!tf || !block) {
        free(tf);
        free(block);
        return NULL;
    }
    tf->capacity = nx;
    tf->den = block;
    tf->num = tf->den + n + 1;
    tf->pole_re = tf->num + n + 1;
    tf->pole_im = tf->pole_re + n;
    tf->zero_re = tf->pole_im + n;
    tf->zero_im = tf->zero_re + n;
    tf->removed_re = tf->zero_im + n;
    tf->removed_im = tf->removed_re + n;
    return tf;
}

void aerolin_tf_free(aerolin_tf *tf)
{
    if (!tf)
        return;
    free(tf->den);
    free(tf);
}

/* Sorts roots by magnitude (slowest first), a conjugate pair staying together with +im first. */
static void sort_roots(int n, double *re, double *im)
{
    for (int i = 0; i < n; i++) {
        if (im[i] != 0.0 && i + 1 < n) { /* normalise the pair's order */
            double a = fabs(im[i]);
            im[i] = a;
            im[i + 1] = -a;
            re[i + 1] = re[i];
            i++;
        }
    }
    for (int i = 0; i < n;) {
        int len_i = im[i] != 0.0 && i + 1 < n ? 2 : 1;
        /* insertion: move the item at i left past larger ones */
        int j = i;
        while (j > 0) {
            int p = (j >= 2 && im[j - 1] != 0.0 && im[j - 2] != 0.0 && im[j - 2] == -im[j - 1])
                        ? j - 2
                        : j - 1;
            if (hypot(re[p], im[p]) <= hypot(re[j], im[j]))
                break;
            /* rotate [p, j + len_i) so the item at j comes first */
            double tr[2] = {re[j], len_i == 2 ? re[j + 1] : 0}, ti[2] = {im[j], len_i == 2 ? im[j + 1] : 0};
            int len_p = j - p;
            memmove(re + p + len_i, re + p, (size_t)len_p * sizeof(double));
            memmove(im + p + len_i, im + p, (size_t)len_p * sizeof(double));
            for (int k = 0; k < len_i; k++) {
                re[p + k] = tr[k];
                im[p + k] = ti[k];
            }
            j = p;
        }
        i += len_i;
    }
}

static void snap(int n, double *re, double *im, double tiny)
{
    for (int i = 0; i < n; i++)
        if (hypot(re[i], im[i]) <= tiny)
            re[i] = im[i] = 0.0;
}

/* coef (highest power first, deg + 1 entries) times the real factor of root i (or its pair). */
static int expand(int n, const double *re, const double *im, double lead, double *coef)
{
    int deg = 0;
    coef[0] = lead;
    for (int i = 0; i < n; i++) {
        double f1, f2 = 0.0;
        int pair = im[i] != 0.0 && i + 1 < n;
        if (pair) {
            f1 = -2.0 * re[i];
            f2 = re[i] * re[i] + im[i] * im[i];
        } else {
            f1 = -re[i];
        }
        int add = pair ? 2 : 1;
        for (int k = deg + add; k >= 0; k--) {
            double v = k <= deg ? coef[k] : 0.0;
            if (k >= 1 && k - 1 <= deg)
                v += f1 * coef[k - 1];
            if (pair && k >= 2 && k - 2 <= deg)
                v += f2 * coef[k - 2];
            coef[k] = v;
        }
        deg += add;
        i += pair;
    }
    return deg;
}

/* G(s) = c (sI - A)^-1 b + d directly (zgesv). *ok = 0 when s is a pole to working precision. */
static double complex eval_direct(int n, const double *A, int lda, const double *b,
                                  const double *c, double d, double complex s,
                                  lapack_complex_double *M, lapack_complex_double *x,
                                  lapack_int *ipiv, int *ok)
{
    *ok = 1;
    if (n == 0)
        return d;
    for (int j = 0; j < n; j++) {
        for (int i = 0; i < n; i++)
            M[i + (size_t)j * n] = (i == j ? s : 0.0) - A[i + (size_t)j * lda];
        x[j] = b[j];
    }
    lapack_int info = LAPACKE_zgesv(LAPACK_COL_MAJOR, n, 1, M, n, ipiv, x, n);
    if (info != 0) {
        *ok = 0;
        return 0.0;
    }
    double complex g = d;
    for (int i = 0; i < n; i++)
        g += c[i] * x[i];
    return g;
}

/* Finite generalised eigenvalues of [[A, b],[c, d]] - s [[I, 0],[0, 0]] (order r). */
static int pencil_zeros(aerolin_tf *tf, int r, const double *A, int lda, const double *b,
                        const double *c, double d, double *S, double *T, double *ar,
                        double *ai, double *be)
{
    int m = r + 1;
    double scale = fabs(d);
    for (int j = 0; j < r; j++)
        for (int i = 0; i < r; i++)
            scale = fmax(scale, fabs(A[i + (size_t)j * lda]));
    for (int i = 0; i < r; i++)
        scale = fmax(scale, fmax(fabs(b[i]), fabs(c[i])));
    if (scale == 0.0)
        scale = 1.0;
    memset(T, 0, (size_t)m * m * sizeof(double));
    for (int j = 0; j < m; j++)
        for (int i = 0; i < m; i++) {
            double v = i < r && j < r ? A[i + (size_t)j * lda] : i < r ? b[i] : j < r ? c[j] : d;
            S[i + (size_t)j * m] = v / scale;
        }
    for (int i = 0; i < r; i++)
        T[i + (size_t)i * m] = 1.0;
    double dummy = 0.0;
    lapack_int info = LAPACKE_dggev(LAPACK_COL_MAJOR, 'N', 'N', m, S, m, T, m, ar, ai, be, &dummy,
                                    1, &dummy, 1);
    if (info == LAPACK_WORK_MEMORY_ERROR)
        return AEROLIN_ERR_NOMEM;
    if (info != 0)
        return AEROLIN_ERR_LAPACK;
    int nz = 0;
    for (int k = 0; k < m && nz < r; k++) {
        double amag = hypot(ar[k], ai[k]);
        /* infinite (|beta| tiny against |alpha|), or 0/0 of a singular pencil (G = 0) */
        if (fabs(be[k]) <= TF_INFINITE * amag || (amag <= DBL_EPSILON && fabs(be[k]) <= DBL_EPSILON))
            continue;
        tf->zero_re[nz] = ar[k] / be[k] * scale;
        tf->zero_im[nz] = ai[k] / be[k] * scale;
        nz++;
    }
    /* dggev pairs conjugates; dropping an infinite one between never splits a pair */
    tf->nzeros = nz;
    snap(nz, tf->zero_re, tf->zero_im, TF_SNAP * scale);
    return AEROLIN_OK;
}

/* prod over roots of (s - root) */
static double complex root_product(int n, const double *re, const double *im, double complex s)
{
    double complex p = 1.0;
    for (int i = 0; i < n; i++)
        p *= s - (re[i] + I * im[i]);
    return p;
}

void aerolin_tf_eval(const aerolin_tf *tf, double re, double im, double *out_re, double *out_im)
{
    double complex s = re + I * im;
    double complex g = tf->gain * root_product(tf->nzeros, tf->zero_re, tf->zero_im, s) /
                       root_product(tf->order, tf->pole_re, tf->pole_im, s);
    *out_re = creal(g);
    *out_im = cimag(g);
}

/* G(0) as the limit of the factored form: roots at the origin cancel first. */
static double dc_gain(const aerolin_tf *tf)
{
    int zp = 0, zz = 0;
    /* a conjugate pair contributes (0 - z)(0 - conj z) = |z|^2 */
    double v = tf->gain;
    for (int i = 0; i < tf->nzeros; i++) {
        if (tf->zero_re[i] == 0.0 && tf->zero_im[i] == 0.0) {
            zz++;
        } else if (tf->zero_im[i] != 0.0) {
            v *= tf->zero_re[i] * tf->zero_re[i] + tf->zero_im[i] * tf->zero_im[i];
            i++;
        } else {
            v *= -tf->zero_re[i];
        }
    }
    for (int i = 0; i < tf->order; i++) {
        if (tf->pole_re[i] == 0.0 && tf->pole_im[i] == 0.0) {
            zp++;
        } else if (tf->pole_im[i] != 0.0) {
            v /= tf->pole_re[i] * tf->pole_re[i] + tf->pole_im[i] * tf->pole_im[i];
            i++;
        } else {
            v /= -tf->pole_re[i];
        }
    }
    if (zz > zp || v == 0.0)
        return 0.0;
    if (zp > zz)
        return v > 0 ? HUGE_VAL : -HUGE_VAL;
    return v;
}

/* Kept pole-zero pairs within TF_NEAR (1 + |p|) of each other, each zero used once. */
static int near_cancellations(const aerolin_tf *tf)
{
    int count = 0;
    unsigned char used[64] = {0}; /* only the first 64 zeros are tracked: a count, not a limit */
    for (int i = 0; i < tf->order; i++)
        for (int j = 0; j < tf->nzeros && j < 64; j++) {
            double dist = hypot(tf->pole_re[i] - tf->zero_re[j], tf->pole_im[i] - tf->zero_im[j]);
            if (!used[j] && dist <= TF_NEAR * (1.0 + hypot(tf->pole_re[i], tf->pole_im[i]))) {
                used[j] = 1;
                count++;
                break;
            }
        }
    return count;
}

typedef struct tf_scratch {
    double *a, *b, *c, *e, *s, *t, *ar, *ai, *be, *work;
    lapack_complex_double *m, *x;
    lapack_int *ipiv;
} tf_scratch;

static void *scratch_create(int n, tf_scratch *w)
{
    size_t nn = (size_t)n * n, m = (size_t)n + 1;
    size_t doubles = 2 * nn + 2 * m * m + 3 * m + 5 * (size_t)n + 1;
    size_t bytes = doubles * sizeof(double) + (nn + n + 1) * sizeof(lapack_complex_double) +
                   ((size_t)n + 1) * sizeof(lapack_int);
    char *block = malloc(bytes);
    if (!block)
        return NULL;
    w->m = (lapack_complex_double *)block;
    w->x = w->m + nn;
    double *d = (double *)(w->x + n + 1);
    w->a = d;
    w->e = w->a + nn;
    w->s = w->e + nn;
    w->t = w->s + m * m;
    w->ar = w->t + m * m;
    w->ai = w->ar + m;
    w->be = w->ai + m;
    w->b = w->be + m;
    w->c = w->b + n;
    w->work = w->c + n;
    w->ipiv = (lapack_int *)(w->work + 3 * (size_t)n + 1);
    return block;
}

/* The smallest and largest non-zero pole magnitude (1, 1 when there is none): where G is
 * sampled. */
static void pole_range(const aerolin_tf *tf, double *lo, double *hi)
{
    *lo = HUGE_VAL;
    *hi = 0.0;
    for (int i = 0; i < tf->order; i++) {
        double mag = hypot(tf->pole_re[i], tf->pole_im[i]);
        if (mag > 0.0) {
            *lo = fmin(*lo, mag);
            *hi = fmax(*hi, mag);
        }
    }
    if (!(*hi > 0.0))
        *lo = *hi = 1.0;
}

/* The high-frequency gain: K = G(s) prod(s - p) / prod(s - z) at seven points off the real axis
 * spread over the poles' magnitudes, the median of the estimates. Not beyond every root: where
 * a weak coupling puts a zero far out (F-16, q/dr: 3.8e5 rad/s), G there is dominated by the
 * rounding noise of a Markov parameter that should be 0; between the poles G is well defined,
 * and the median discards a point that falls near a root. */
#define TF_GAIN_POINTS 7
static int fit_gain(aerolin_tf *tf, int r, const tf_scratch *w, double d)
{
    double lo, hi;
    pole_range(tf, &lo, &hi);
    double k[TF_GAIN_POINTS];
    int nk = 0;
    for (int j = 0; j < TF_GAIN_POINTS; j++) {
        double radius = lo * pow(hi / lo, j / (TF_GAIN_POINTS - 1.0));
        double complex s0 = radius * cexp(I * (j % 2 ? 1.3 : 1.0));
        int ok;
        double complex g = eval_direct(r, w->a, tf->nx, w->b, w->c, d, s0, w->m, w->x, w->ipiv, &ok);
        double complex q = root_product(tf->nzeros, tf->zero_re, tf->zero_im, s0);
        if (!ok || q == 0.0)
            continue;
        double v = creal(g * root_product(tf->order, tf->pole_re, tf->pole_im, s0) / q);
        if (!isfinite(v))
            continue;
        int at = nk++; /* insertion into the sorted estimates */
        while (at > 0 && k[at - 1] > v) {
            k[at] = k[at - 1];
            at--;
        }
        k[at] = v;
    }
    if (nk == 0)
        return AEROLIN_ERR_LAPACK;
    tf->gain = nk % 2 ? k[nk / 2] : 0.5 * (k[nk / 2 - 1] + k[nk / 2]);
    return AEROLIN_OK;
}

/* max relative difference of the factored form and the full system's G(jw), see aerolin.h */
static double check_error(const aerolin_tf *tf, int n, const double *A, const double *b,
                          const double *c, double d, const tf_scratch *w)
{
    double lo, hi;
    pole_range(tf, &lo, &hi);
    lo /= 10.0;
    hi *= 10.0;
    double complex ref[TF_CHECK_POINTS], fac[TF_CHECK_POINTS];
    int valid[TF_CHECK_POINTS];
    double gmax = 0.0;
    for (int k = 0; k < TF_CHECK_POINTS; k++) {
        double omega = lo * pow(hi / lo, (k + 0.5) / TF_CHECK_POINTS);
        ref[k] = eval_direct(n, A, n, b, c, d, I * omega, w->m, w->x, w->ipiv, &valid[k]);
        double re, im;
        aerolin_tf_eval(tf, 0.0, omega, &re, &im);
        fac[k] = re + I * im;
        if (valid[k])
            gmax = fmax(gmax, cabs(ref[k]));
    }
    double err = 0.0;
    for (int k = 0; k < TF_CHECK_POINTS; k++) {
        if (!valid[k])
            continue;
        double den = fmax(cabs(ref[k]), 1e-6 * gmax);
        double e = den > 0.0 ? cabs(fac[k] - ref[k]) / den : cabs(fac[k]);
        if (!(e <= err))
            err = e;
    }
    return err;
}

static int all_finite(const double *v, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

/* Poles (eigenvalues of the leading r x r block of w->a) and zeros of the pencil. */
static int roots(aerolin_tf *tf, int r, const tf_scratch *w, double d)
{
    int n = tf->nx;
    double scale = fabs(d);
    for (int j = 0; j < r; j++)
        for (int i = 0; i < r; i++) {
            w->e[i + (size_t)j * r] = w->a[i + (size_t)j * n];
            scale = fmax(scale, fabs(w->a[i + (size_t)j * n]));
        }
    int status = rt_tf_eigenvalues(r, w->e, r, tf->pole_re, tf->pole_im);
    if (status != AEROLIN_OK)
        return status;
    tf->order = r;
    snap(r, tf->pole_re, tf->pole_im, TF_SNAP * scale);
    sort_roots(r, tf->pole_re, tf->pole_im);
    tf->nzeros = 0;
    if (r > 0)
        status = pencil_zeros(tf, r, w->a, n, w->b, w->c, d, w->s, w->t, w->ar, w->ai, w->be);
    sort_roots(tf->nzeros, tf->zero_re, tf->zero_im);
    return status;
}

int aerolin_tf_compute(aerolin_tf *tf, int nx, const double *A, const double *b, const double *c,
                       double d, int reduce, double tol)
{
    if (!tf || nx < 0 || nx > tf->capacity || (nx > 0 && (!A || !b || !c)))
        return AEROLIN_ERR_ARGUMENT;
    size_t nn = (size_t)nx * nx;
    if (!all_finite(A, nn) || !all_finite(b, (size_t)nx) || !all_finite(c, (size_t)nx) ||
        !isfinite(d))
        return AEROLIN_ERR_VALUE;
    if (!(tol > 0.0))
        tol = TF_DEFAULT_TOL;
    tf->nx = nx; /* also the leading dimension of the scratch matrices */
    tf_scratch w;
    void *block = scratch_create(nx, &w);
    if (!block)
        return AEROLIN_ERR_NOMEM;
    int r = 0, status;
    /* the minimal realisation, also in the full mode to know G = 0 (order 0 and d = 0) */
    memcpy(w.a, A, nn * sizeof(double));
    memcpy(w.b, b, (size_t)nx * sizeof(double));
    memcpy(w.c, c, (size_t)nx * sizeof(double));
    status = rt_tf_minimal(nx, w.a, w.b, w.c, tol, &r, tf->removed_re, tf->removed_im,
                           &tf->nremoved, w.work);
    int zero_function = status == AEROLIN_OK && r == 0 && d == 0.0;
    if (status == AEROLIN_OK && !reduce) {
        memcpy(w.a, A, nn * sizeof(double));
        memcpy(w.b, b, (size_t)nx * sizeof(double));
        memcpy(w.c, c, (size_t)nx * sizeof(double));
        r = nx;
        tf->nremoved = 0;
    }
    if (status == AEROLIN_OK) {
        sort_roots(tf->nremoved, tf->removed_re, tf->removed_im);
        status = roots(tf, r, &w, d);
    }
    if (status == AEROLIN_OK && zero_function) {
        tf->gain = 0.0;
        tf->nzeros = 0;
    } else if (status == AEROLIN_OK) {
        status = fit_gain(tf, r, &w, d);
    }
    if (status == AEROLIN_OK) {
        int deg = expand(r, tf->pole_re, tf->pole_im, 1.0, tf->den);
        int lead = r - tf->nzeros;
        for (int k = 0; k < lead; k++)
            tf->num[k] = 0.0;
        expand(tf->nzeros, tf->zero_re, tf->zero_im, tf->gain, tf->num + lead);
        (void)deg;
        tf->dc_gain = dc_gain(tf);
        tf->near_cancel = near_cancellations(tf);
        tf->check_error = check_error(tf, nx, A, b, c, d, &w);
    }
    free(block);
    return status;
}
