/* test_tf.c - aerolin_tf_* against hand-derived transfer functions: 2-state systems, the Navion short-period approximation, non-minimal systems (uncontrollable, unobservable, hidden by a rotation), relative degree 3, a pole at the origin, G = 0, the CR-2144 text, and G(jw) of the factors against C (jwI - A)^-1 B + D. */
/*
 * Usage: linear_tf [DUMP]
 * With DUMP, writes pseudo-random systems and the full-order (no reduction) num/den aerolin
 * computes for check_tf_scipy.py to compare with scipy.signal.ss2tf (one system a line: n, A,
 * b, c, d, then num (n + 1) and den (n + 1), %.17g).
 */
#include "aerolin.h"
#include "refcheck.h"

#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#define MAXN 8

static double complex root(const aerolin_tf *tf, int zero, int i)
{
    return zero ? tf->zero_re[i] + I * tf->zero_im[i] : tf->pole_re[i] + I * tf->pole_im[i];
}

/* every wanted root is matched by a distinct computed root within tol (1 + |root|) */
static int roots_match(const aerolin_tf *tf, int zero, int n, const double complex *want,
                       double tol)
{
    int have = zero ? tf->nzeros : tf->order;
    if (have != n)
        return 0;
    int used[MAXN + 1] = {0};
    for (int k = 0; k < n; k++) {
        int found = 0;
        for (int i = 0; i < have && !found; i++)
            if (!used[i] && cabs(root(tf, zero, i) - want[k]) <= tol * (1.0 + cabs(want[k])))
                used[i] = found = 1;
        if (!found)
            return 0;
    }
    return 1;
}

static int coeffs_match(const double *got, const double *want, int n, double tol)
{
    double scale = 0.0;
    for (int i = 0; i < n; i++)
        scale = fmax(scale, fabs(want[i]));
    for (int i = 0; i < n; i++)
        if (!(fabs(got[i] - want[i]) <= tol * fmax(scale, 1e-300)))
            return 0;
    return 1;
}

/* G(jw) = c (jwI - A)^-1 b + d by a complex LU here, not aerolin's */
static double complex direct(int n, const double *A, const double *b, const double *c, double d,
                             double complex s)
{
    lapack_complex_double M[MAXN * MAXN], x[MAXN];
    lapack_int ipiv[MAXN];
    for (int j = 0; j < n; j++) {
        for (int i = 0; i < n; i++)
            M[i + j * n] = (i == j ? s : 0) - A[i + j * n];
        x[j] = b[j];
    }
    LAPACKE_zgesv(LAPACK_COL_MAJOR, n, 1, M, n, ipiv, x, n);
    double complex g = d;
    for (int i = 0; i < n; i++)
        g += c[i] * x[i];
    return g;
}

/* max relative |G_factors(jw) - G(jw)| over w = 0.01 .. 100 (13 points) */
static double freq_error(const aerolin_tf *tf, int n, const double *A, const double *b,
                         const double *c, double d)
{
    double worst = 0.0;
    for (int k = 0; k <= 12; k++) {
        double w = 0.01 * pow(10.0, k / 3.0), re, im;
        double complex g = direct(n, A, b, c, d, I * w);
        aerolin_tf_eval(tf, 0.0, w, &re, &im);
        double e = cabs(re + I * im - g) / cabs(g);
        if (!(e <= worst))
            worst = e;
    }
    return worst;
}

static aerolin_tf *shared_tf; /* one for every case: also checks that a reuse starts afresh */

static aerolin_tf *compute(int n, const double *A, const double *b, const double *c, double d,
                           int reduce)
{
    aerolin_tf *tf = shared_tf;
    int st = aerolin_tf_compute(tf, n, A, b, c, d, reduce, 0.0);
    if (st != AEROLIN_OK)
        rc_check(0, "aerolin_tf_compute returned %d", st);
    return tf;
}

/* A = [[0 1],[-2 -3]]: den (s + 1)(s + 2) = s^2 + 3s + 2 */
static void two_state(void)
{
    const double A[4] = {0, -2, 1, -3}, b[2] = {0, 1};
    const double complex poles[2] = {-1, -2};
    {
        const double c[2] = {1, 0}, num[3] = {0, 0, 1}, den[3] = {1, 3, 2};
        aerolin_tf *tf = compute(2, A, b, c, 0.0, 1);
        rc_check(tf->order == 2 && tf->nzeros == 0 && fabs(tf->gain - 1) <= 1e-14 &&
                     roots_match(tf, 0, 2, poles, 1e-14) && coeffs_match(tf->num, num, 3, 1e-14) &&
                     coeffs_match(tf->den, den, 3, 1e-14) && fabs(tf->dc_gain - 0.5) <= 1e-14,
                 "1/((s+1)(s+2)): poles -1, -2, no zero, gain 1, den [1 3 2], G(0) = 0.5");
    }
    {
        const double c[2] = {3, 1}, num[3] = {0, 1, 3};
        const double complex zeros[1] = {-3};
        aerolin_tf *tf = compute(2, A, b, c, 0.0, 1);
        rc_check(tf->nzeros == 1 && roots_match(tf, 1, 1, zeros, 1e-13) &&
                     fabs(tf->gain - 1) <= 1e-13 && coeffs_match(tf->num, num, 3, 1e-13),
                 "(s+3)/((s+1)(s+2)): zero -3, gain 1, num [0 1 3]");
    }
    {
        /* d = 2: num = 2(s^2+3s+2) + (s+3) = 2s^2 + 7s + 7, zeros -7/4 +- i sqrt(7)/4 */
        const double c[2] = {3, 1}, num[3] = {2, 7, 7};
        const double complex zeros[2] = {-1.75 + I * sqrt(7.0) / 4, -1.75 - I * sqrt(7.0) / 4};
        aerolin_tf *tf = compute(2, A, b, c, 2.0, 1);
        rc_check(tf->nzeros == 2 && roots_match(tf, 1, 2, zeros, 1e-13) &&
                     fabs(tf->gain - 2) <= 1e-13 && coeffs_match(tf->num, num, 3, 1e-13) &&
                     fabs(tf->dc_gain - 3.5) <= 1e-13,
                 "(2s^2+7s+7)/(s^2+3s+2): complex zeros -1.75 +- 0.661i, gain 2, G(0) = 3.5");
        rc_check(freq_error(tf, 2, A, b, c, 2.0) <= 1e-13 && tf->check_error <= 1e-13,
                 "G(jw) of the factors = direct: %.3g (self-check %.3g)",
                 freq_error(tf, 2, A, b, c, 2.0), tf->check_error);
    }
}

/* Navion short period (w, q) from CR-96008's stability derivatives (176 ft/s):
 *   w' = Z_w w + U0 q + Z_de de,  q' = M_w' w + M_q' q + M_de' de  with the w-dot terms folded in
 *   (M_w' = M_w + M_wdot Z_w, M_q' = M_q + M_wdot U0, M_de' = M_de + M_wdot Z_de).
 * Hand derivation: q/de = (b2 s + a21 b1 - a11 b2) / (s^2 - (a11 + a22) s + a11 a22 - a12 a21),
 * w/de = (b1 s + a12 b2 - a22 b1) / (same). */
static void navion_short_period(void)
{
    const double U0 = 176, Zw = -2.0244, Mw = -0.04997, Mwd = -0.005165, Mq = -2.0767;
    const double Zde = -28.17, Mde = -11.1892;
    double a11 = Zw, a12 = U0, a21 = Mw + Mwd * Zw, a22 = Mq + Mwd * U0;
    double b1 = Zde, b2 = Mde + Mwd * Zde;
    const double A[4] = {a11, a21, a12, a22}, b[2] = {b1, b2};
    double tr = a11 + a22, det = a11 * a22 - a12 * a21;
    double complex p1 = tr / 2 + csqrt(tr * tr / 4 - det), p2 = tr / 2 - csqrt(tr * tr / 4 - det);
    const double complex poles[2] = {p1, p2};
    const double cq[2] = {0, 1}, cw[2] = {1, 0};
    const double den[3] = {1, -tr, det};
    aerolin_tf *tf = compute(2, A, b, cq, 0.0, 1);
    double zq = -(a21 * b1 - a11 * b2) / b2;
    const double complex zeros_q[1] = {zq};
    const double num_q[3] = {0, b2, a21 * b1 - a11 * b2};
    rc_check(roots_match(tf, 0, 2, poles, 1e-13) && coeffs_match(tf->den, den, 3, 1e-13) &&
                 roots_match(tf, 1, 1, zeros_q, 1e-13) && fabs(tf->gain - b2) <= 1e-13 * fabs(b2) &&
                 coeffs_match(tf->num, num_q, 3, 1e-13),
             "Navion short period q/de: poles %.4f +- %.4fi, zero %.4f (1/T_theta2), gain %.4f",
             creal(p1), fabs(cimag(p1)), zq, b2);
    /* omega_sp^2 = det, 2 zeta omega = -tr */
    double omega = sqrt(det), zeta = -tr / (2 * omega);
    char text[256];
    aerolin_tf_format(tf, text, sizeof text);
    char want[256];
    snprintf(want, sizeof want, "%.5g (s + %.4g) / [s^2 + 2(%.4g)(%.4g)s + %.4g^2]", b2, -zq, zeta,
             omega, omega);
    rc_check(strcmp(text, want) == 0, "CR-2144 form \"%s\" = \"%s\"", text, want);
    tf = compute(2, A, b, cw, 0.0, 1);
    const double num_w[3] = {0, b1, a12 * b2 - a22 * b1};
    rc_check(coeffs_match(tf->num, num_w, 3, 1e-13) && fabs(tf->gain - b1) <= 1e-13 * fabs(b1),
             "Navion short period w/de: num [0 %.4f %.4f]", num_w[1], num_w[2]);
}

/* [[0 1 0],[-2 -3 0],[0 0 -5]]: the third mode hidden from the input or from the output */
static void non_minimal(void)
{
    const double A[9] = {0, -2, 0, 1, -3, 0, 0, 0, -5};
    const double complex poles[2] = {-1, -2}, hidden[1] = {-5};
    const double den[3] = {1, 3, 2};
    {
        const double b[3] = {0, 1, 0}, c[3] = {1, 0, 1};
        aerolin_tf *tf = compute(3, A, b, c, 0.0, 1);
        rc_check(tf->order == 2 && tf->nremoved == 1 && fabs(tf->removed_re[0] + 5) <= 1e-13 &&
                     roots_match(tf, 0, 2, poles, 1e-13) && coeffs_match(tf->den, den, 3, 1e-13) &&
                     tf->nzeros == 0,
                 "uncontrollable mode -5 removed: order 2, den [1 3 2]");
        tf = compute(3, A, b, c, 0.0, 0);
        rc_check(tf->order == 3 && tf->nzeros == 1 && roots_match(tf, 1, 1, hidden, 1e-10) &&
                     tf->near_cancel == 1 && fabs(tf->gain - 1) <= 1e-12,
                 "the same without reduction: pole and zero at -5 kept, near_cancel = 1");
    }
    {
        const double b[3] = {0, 1, 1}, c[3] = {1, 0, 0};
        aerolin_tf *tf = compute(3, A, b, c, 0.0, 1);
        rc_check(tf->order == 2 && tf->nremoved == 1 && fabs(tf->removed_re[0] + 5) <= 1e-13 &&
                     coeffs_match(tf->den, den, 3, 1e-13),
                 "unobservable mode -5 removed: order 2");
    }
    {
        /* the same hidden by an orthogonal change of coordinates Q (two plane rotations) */
        const double b0[3] = {0, 1, 0}, c0[3] = {1, 0, 1};
        double Q[9], t1 = 0.7, t2 = -1.1;
        double R1[9] = {cos(t1), sin(t1), 0, -sin(t1), cos(t1), 0, 0, 0, 1};
        double R2[9] = {1, 0, 0, 0, cos(t2), sin(t2), 0, -sin(t2), cos(t2)};
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                double v = 0;
                for (int k = 0; k < 3; k++)
                    v += R1[i + 3 * k] * R2[k + 3 * j];
                Q[i + 3 * j] = v;
            }
        double Aq[9], bq[3], cq[3], T[9];
        for (int i = 0; i < 3; i++) {
            bq[i] = cq[i] = 0;
            for (int k = 0; k < 3; k++) {
                bq[i] += Q[i + 3 * k] * b0[k];
                cq[i] += c0[k] * Q[i + 3 * k]; /* c Q^T */
            }
        }
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                T[i + 3 * j] = 0;
                for (int k = 0; k < 3; k++)
                    T[i + 3 * j] += A[i + 3 * k] * Q[j + 3 * k]; /* A Q^T */
            }
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                Aq[i + 3 * j] = 0;
                for (int k = 0; k < 3; k++)
                    Aq[i + 3 * j] += Q[i + 3 * k] * T[k + 3 * j];
            }
        aerolin_tf *tf = compute(3, Aq, bq, cq, 0.0, 1);
        rc_check(tf->order == 2 && tf->nremoved == 1 && fabs(tf->removed_re[0] + 5) <= 1e-12 &&
                     coeffs_match(tf->den, den, 3, 1e-12) && tf->nzeros == 0 &&
                     freq_error(tf, 3, Aq, bq, cq, 0.0) <= 1e-12,
                 "uncontrollable mode in rotated coordinates: removed, G(jw) error %.3g",
                 freq_error(tf, 3, Aq, bq, cq, 0.0));
    }
    {
        const double b[3] = {0, 1, 0}, c[3] = {0, 0, 1};
        aerolin_tf *tf = compute(3, A, b, c, 0.0, 1);
        char text[64];
        aerolin_tf_format(tf, text, sizeof text);
        rc_check(tf->order == 0 && tf->gain == 0 && tf->nremoved == 3 && strcmp(text, "0") == 0,
                 "input and output in decoupled parts: G = 0 (\"%s\"), every mode removed", text);
    }
}

/* 1/((s+1)(s+2)(s+3)) and 6(s+4)... in companion form: relative degree 3 and 2 */
static void relative_degree(void)
{
    const double A[9] = {0, 0, -6, 1, 0, -11, 0, 1, -6}, b[3] = {0, 0, 1};
    const double complex poles[3] = {-1, -2, -3}, zero[1] = {-4};
    const double c3[3] = {1, 0, 0}, c2[3] = {24, 6, 0};
    aerolin_tf *tf = compute(3, A, b, c3, 0.0, 1);
    rc_check(tf->order == 3 && tf->nzeros == 0 && roots_match(tf, 0, 3, poles, 1e-12) &&
                 fabs(tf->gain - 1) <= 1e-12 && fabs(tf->dc_gain - 1.0 / 6) <= 1e-13,
             "relative degree 3: no finite zero, gain 1, G(0) = 1/6");
    tf = compute(3, A, b, c2, 0.0, 1);
    rc_check(tf->nzeros == 1 && roots_match(tf, 1, 1, zero, 1e-12) && fabs(tf->gain - 6) <= 1e-12,
             "6(s+4)/((s+1)(s+2)(s+3)): one zero -4, gain 6");
}

/* (A, b, c) -> (Q A Q^T, Q b, c Q^T) with Q two plane rotations: the same G in mixed coordinates */
static void rotate3(double *A, double *b, double *c)
{
    double t1 = 0.7, t2 = -1.1, Q[9], T[9], bq[3], cq[3];
    double R1[9] = {cos(t1), sin(t1), 0, -sin(t1), cos(t1), 0, 0, 0, 1};
    double R2[9] = {1, 0, 0, 0, cos(t2), sin(t2), 0, -sin(t2), cos(t2)};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            Q[i + 3 * j] = 0;
            for (int k = 0; k < 3; k++)
                Q[i + 3 * j] += R1[i + 3 * k] * R2[k + 3 * j];
        }
    for (int i = 0; i < 3; i++) {
        bq[i] = cq[i] = 0;
        for (int k = 0; k < 3; k++) {
            bq[i] += Q[i + 3 * k] * b[k];
            cq[i] += c[k] * Q[i + 3 * k];
        }
    }
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            T[i + 3 * j] = 0;
            for (int k = 0; k < 3; k++)
                T[i + 3 * j] += A[i + 3 * k] * Q[j + 3 * k];
        }
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            A[i + 3 * j] = 0;
            for (int k = 0; k < 3; k++)
                A[i + 3 * j] += Q[i + 3 * k] * T[k + 3 * j];
        }
    memcpy(b, bq, sizeof bq);
    memcpy(c, cq, sizeof cq);
}

/* A weak coupling: G = (eps (s + 2) + 1) / ((s+1)(s+2)(s+3)), gain eps = 1e-8, a zero at
 * -(2 + 1/eps), in rotated coordinates (so c b, exactly 0, is rounding noise): the gain must
 * not be fitted where that noise dominates G */
static void weak_coupling(void)
{
    const double eps = 1e-8;
    double A[9] = {-1, 1, eps, 0, -2, 1, 0, 0, -3}, b[3] = {1, 0, 0}, c[3] = {0, 0, 1};
    rotate3(A, b, c);
    aerolin_tf *tf = compute(3, A, b, c, 0.0, 1);
    const double complex zero[1] = {-(2 + 1 / eps)};
    double e = freq_error(tf, 3, A, b, c, 0.0);
    rc_check(tf->order == 3 && fabs(tf->gain - eps) <= 1e-5 * eps && roots_match(tf, 1, 1, zero, 1e-5) &&
                 e <= 1e-8 && tf->check_error <= 1e-8,
             "weak coupling: gain %.8g = 1e-8, zero %.6g = -(2 + 1e8), G(jw) error %.3g", tf->gain,
             tf->nzeros ? tf->zero_re[0] : NAN, e);
}

static void format_cases(void)
{
    /* den (s+1)(s^2+2s+4) = s^3+3s^2+6s+4, num 2s+6 */
    const double A[9] = {0, 0, -4, 1, 0, -6, 0, 1, -3}, b[3] = {0, 0, 1}, c[3] = {6, 2, 0};
    aerolin_tf *tf = compute(3, A, b, c, 0.0, 1);
    char text[128];
    int need = aerolin_tf_format(tf, text, sizeof text);
    const char *want = "2 (s + 3) / (s + 1)[s^2 + 2(0.5)(2)s + 2^2]";
    rc_check(strcmp(text, want) == 0 && need == (int)strlen(want), "format \"%s\" = \"%s\"", text,
             want);
    char small[8];
    int need_small = aerolin_tf_format(tf, small, sizeof small);
    rc_check(need_small == need && strlen(small) == 7, "format into 8 bytes: truncated, length %d",
             need_small);
    /* a pole at the origin and an unstable one: 1 / (s (s - 2)) */
    const double A2[4] = {0, 0, 1, 2}, b2[2] = {0, 1}, c2[2] = {1, 0};
    tf = compute(2, A2, b2, c2, 0.0, 1);
    aerolin_tf_format(tf, text, sizeof text);
    rc_check(strcmp(text, "1 / s(s - 2)") == 0 && isinf(tf->dc_gain),
             "pole at 0: \"%s\" = \"1 / s(s - 2)\", G(0) infinite", text);
}

/* G(jw) of the factors against the direct formula for pseudo-random 5-state systems */
static double lcg(unsigned long *state)
{
    *state = *state * 6364136223846793005UL + 1442695040888963407UL;
    return (double)(*state >> 11) / 9007199254740992.0 * 2.0 - 1.0;
}

static void random_systems(const char *dump_path)
{
    FILE *f = dump_path ? fopen(dump_path, "w") : NULL;
    unsigned long state = 777;
    double worst = 0.0;
    int count = 0;
    for (int k = 0; k < 12; k++) {
        int n = 2 + k % 5;
        double A[MAXN * MAXN], b[MAXN], c[MAXN], d = (k % 3 == 0) ? lcg(&state) : 0.0;
        for (int e = 0; e < n * n; e++)
            A[e] = 2.0 * lcg(&state);
        for (int i = 0; i < n; i++) {
            A[i + n * i] -= 2.5; /* mostly stable, not required */
            b[i] = lcg(&state);
            c[i] = lcg(&state);
        }
        aerolin_tf *tf = compute(n, A, b, c, d, 1);
        double e = freq_error(tf, n, A, b, c, d);
        worst = fmax(worst, e);
        count++;
        tf = compute(n, A, b, c, d, 0);
        if (f) {
            fprintf(f, "%d", n);
            for (int i = 0; i < n * n; i++)
                fprintf(f, " %.17g", A[i]);
            for (int i = 0; i < n; i++)
                fprintf(f, " %.17g", b[i]);
            for (int i = 0; i < n; i++)
                fprintf(f, " %.17g", c[i]);
            fprintf(f, " %.17g", d);
            for (int i = 0; i <= n; i++)
                fprintf(f, " %.17g", tf->num[i]);
            for (int i = 0; i <= n; i++)
                fprintf(f, " %.17g", tf->den[i]);
            fprintf(f, "\n");
        }
    }
    rc_check(worst <= 1e-10, "%d random systems: G(jw) of the factors = c (jwI - A)^-1 b + d within %.3g",
             count, worst);
    if (f)
        rc_check(fclose(f) == 0, "wrote %s", dump_path);
}

static void bad_input(void)
{
    aerolin_tf *tf = aerolin_tf_create(2);
    const double A[4] = {0, NAN, 1, 0}, b[2] = {0, 1}, c[2] = {1, 0};
    rc_check(aerolin_tf_compute(tf, 2, A, b, c, 0, 1, 0) == AEROLIN_ERR_VALUE, "NaN in A: ERR_VALUE");
    rc_check(aerolin_tf_compute(tf, 3, A, b, c, 0, 1, 0) == AEROLIN_ERR_ARGUMENT,
             "more states than the tf was created for: ERR_ARGUMENT");
    aerolin_tf_free(tf);
}

int main(int argc, char **argv)
{
    shared_tf = aerolin_tf_create(MAXN);
    if (!shared_tf)
        return rc_check(0, "aerolin_tf_create(%d)", MAXN), rc_summary();
    two_state();
    navion_short_period();
    non_minimal();
    relative_degree();
    weak_coupling();
    format_cases();
    random_systems(argc > 1 ? argv[1] : NULL);
    bad_input();
    aerolin_tf_free(shared_tf);
    return rc_summary();
}
