/* tf_reduce.c - minimal realisation of a single-input single-output system by the orthogonal controllability and observability staircases (Householder reflections), and the eigenvalue helper of the transfer-function files. */
#include "tf_internal.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

int rt_tf_eigenvalues(int n, double *A, int lda, double *re, double *im)
{
    if (n == 0)
        return AEROLIN_OK;
    double dummy = 0.0;
    lapack_int info = LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', n, A, lda, re, im, &dummy, 1,
                                    &dummy, 1);
    if (info == LAPACK_WORK_MEMORY_ERROR)
        return AEROLIN_ERR_NOMEM;
    return info == 0 ? AEROLIN_OK : AEROLIN_ERR_LAPACK;
}

static double norm2(int len, const double *x)
{
    double scale = 0.0, ssq = 1.0; /* dnrm2's scaled sum: no overflow for large entries */
    for (int i = 0; i < len; i++) {
        double a = fabs(x[i]);
        if (a == 0.0)
            continue;
        if (scale < a) {
            ssq = 1.0 + ssq * (scale / a) * (scale / a);
            scale = a;
        } else {
            ssq += (a / scale) * (a / scale);
        }
    }
    return scale * sqrt(ssq);
}

/* H = I - beta u u^T acting on indices k..n-1 (u has n - k entries). */
typedef struct reflector {
    int k, len;
    const double *u;
    double beta;
} reflector;

static void reflect_rows(const reflector *h, int n, double *A, int lda)
{
    for (int j = 0; j < n; j++) {
        double *col = A + (size_t)j * lda + h->k;
        double s = 0.0;
        for (int i = 0; i < h->len; i++)
            s += h->u[i] * col[i];
        s *= h->beta;
        for (int i = 0; i < h->len; i++)
            col[i] -= s * h->u[i];
    }
}

static void reflect_cols(const reflector *h, int n, double *A, int lda)
{
    for (int i = 0; i < n; i++) {
        double s = 0.0;
        for (int l = 0; l < h->len; l++)
            s += A[i + (size_t)(h->k + l) * lda] * h->u[l];
        s *= h->beta;
        for (int l = 0; l < h->len; l++)
            A[i + (size_t)(h->k + l) * lda] -= s * h->u[l];
    }
}

static void reflect_vector(const reflector *h, double *v)
{
    double s = 0.0;
    for (int i = 0; i < h->len; i++)
        s += h->u[i] * v[h->k + i];
    s *= h->beta;
    for (int i = 0; i < h->len; i++)
        v[h->k + i] -= s * h->u[i];
}

/* The controllability staircase of (A, b) with c carried along: step k maps the vector that
 * couples rows k..n-1 to the part already found (b itself at k = 0, else column k-1 of A below
 * the diagonal) onto e_k. Stops when that vector is negligible (2-norm <= tol_first for b,
 * <= tol_abs after; then set to exactly 0): the first k states are the controllable ones.
 * Returns k. u: n doubles. */
static int staircase(int n, double *A, int lda, double *b, double *c, double tol_first,
                     double tol_abs, double *u)
{
    int k = 0;
    while (k < n) {
        int len = n - k;
        double *x = k == 0 ? b : A + (size_t)(k - 1) * lda + k;
        double nrm = norm2(len, x);
        if (nrm <= (k == 0 ? tol_first : tol_abs)) {
            for (int i = 0; i < len; i++)
                x[i] = 0.0;
            break;
        }
        double alpha = x[0] > 0 ? -nrm : nrm;
        memcpy(u, x, (size_t)len * sizeof(double));
        u[0] -= alpha;
        double utu = 2.0 * nrm * (nrm + fabs(x[0])); /* |x - alpha e1|^2 without cancellation */
        reflector h = {k, len, u, 2.0 / utu};
        reflect_rows(&h, n, A, lda);
        reflect_cols(&h, n, A, lda);
        reflect_vector(&h, b);
        reflect_vector(&h, c); /* c H: H is symmetric */
        x[0] = alpha;          /* exactly what the reflection makes of it */
        for (int i = 1; i < len; i++)
            x[i] = 0.0;
        k++;
    }
    return k;
}

static void transpose_block(int n, double *A, int lda)
{
    for (int j = 0; j < n; j++)
        for (int i = j + 1; i < n; i++) {
            double t = A[i + (size_t)j * lda];
            A[i + (size_t)j * lda] = A[j + (size_t)i * lda];
            A[j + (size_t)i * lda] = t;
        }
}

/* Eigenvalues of the trailing block rows/cols from..to-1 of A (copied to scratch first). */
static int block_eigenvalues(const double *A, int lda, int from, int to, double *scratch,
                             double *re, double *im)
{
    int m = to - from;
    for (int j = 0; j < m; j++)
        for (int i = 0; i < m; i++)
            scratch[i + (size_t)j * m] = A[from + i + (size_t)(from + j) * lda];
    return rt_tf_eigenvalues(m, scratch, m, re, im);
}

int rt_tf_minimal(int n, double *A, double *b, double *c, double tol, int *order,
                  double *removed_re, double *removed_im, int *nremoved, double *work)
{
    double *scratch = malloc((size_t)n * n * sizeof(double));
    if (!scratch)
        return AEROLIN_ERR_NOMEM;
    double tol_abs = tol * norm2(n * n, A), c_norm = norm2(n, c);
    /* controllable part: the leading kc states (b counts as zero only when it is exactly 0: it
     * has nothing to be small against) */
    int kc = staircase(n, A, n, b, c, 0.0, tol_abs, work);
    int status = block_eigenvalues(A, n, kc, n, scratch, removed_re, removed_im);
    int removed = n - kc;
    /* observable part of that: the staircase of the dual (A^T, c^T) on the leading block */
    int ko = 0;
    if (status == AEROLIN_OK) {
        transpose_block(kc, A, n);
        /* c on the controllable part against all of c: an output that sees only the modes
         * the input does not reach, up to rounding, sees nothing of it */
        ko = staircase(kc, A, n, c, b, tol * c_norm, tol_abs, work);
        transpose_block(kc, A, n);
        status = block_eigenvalues(A, n, ko, kc, scratch, removed_re + removed,
                                   removed_im + removed);
        removed += kc - ko;
    }
    free(scratch);
    *order = ko;
    *nremoved = removed;
    return status;
}
