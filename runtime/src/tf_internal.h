/* tf_internal.h - what the transfer-function files share: the minimal-realisation staircase (tf_reduce.c) for tf.c (not installed). */
#ifndef AEROLIN_TF_INTERNAL_H
#define AEROLIN_TF_INTERNAL_H

#include "rt_internal.h"

/* Reduces the SISO system (A n x n column-major, b, c) in place by orthogonal similarity to
 *   [[Ac, *],[0, Au]] with (Ac, bc) controllable (Ac upper Hessenberg, bc = beta e_1),
 * then the controllable part the same way for observability. On return the leading *order x
 * *order block of A (leading dimension n) with b[0..order-1], c[0..order-1] is the minimal
 * realisation; the removed blocks' eigenvalues go to removed_re/im (n entries each), their count
 * to *nremoved. A coupling vector whose 2-norm is <= tol ||A||_F counts as zero, and so do b if
 * it is exactly 0 and c's part on the controllable states if it is <= tol ||c||. work: 2 n doubles. AEROLIN_OK or AEROLIN_ERR_LAPACK/NOMEM. */
RT_HIDDEN int rt_tf_minimal(int n, double *A, double *b, double *c, double tol, int *order,
                            double *removed_re, double *removed_im, int *nremoved, double *work);

/* Eigenvalues of the leading n x n block of A (leading dimension lda; A overwritten) by dgeev
 * into re/im. AEROLIN_OK, AEROLIN_ERR_LAPACK (also when dgeev did not converge), ERR_NOMEM. */
RT_HIDDEN int rt_tf_eigenvalues(int n, double *A, int lda, double *re, double *im);

#endif
