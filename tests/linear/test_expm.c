/* test_expm.c - aerolin_expm and aerolin_lsim against closed forms: diagonal, Jordan block, rotation, triangular 2x2, large norms (scaling), Bd against A^-1 (Ad - I) B, singular A. */
/*
 * Usage: linear_expm [DUMP]
 * With DUMP, also writes a set of pseudo-random matrices and their exponentials (one matrix a
 * line: n, then A, then e^A, column-major, %.17g) for check_expm_scipy.py to compare with
 * scipy.linalg.expm.
 */
#include "aerolin.h"
#include "refcheck.h"

#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAXN 8

/* max |got - want| / max(1, max |want|) over n x n entries */
static double max_err(int n, const double *got, const double *want)
{
    double err = 0.0, scale = 1.0;
    for (int e = 0; e < n * n; e++)
        if (fabs(want[e]) > scale)
            scale = fabs(want[e]);
    for (int e = 0; e < n * n; e++) {
        double d = fabs(got[e] - want[e]);
        if (!(d <= err))
            err = d;
    }
    return err / scale;
}

static void check_expm(const char *what, int n, const double *A, const double *want, double tol)
{
    double got[MAXN * MAXN];
    int status = aerolin_expm(n, A, got);
    double err = status == AEROLIN_OK ? max_err(n, got, want) : INFINITY;
    rc_check(status == AEROLIN_OK && err <= tol, "expm %s: status %d, relative error %.3g <= %.1g",
             what, status, err, tol);
}

static void diagonal(void)
{
    /* one norm in each Pade degree's range (3, 5, 7, 9, 13 unscaled, 13 with scaling) */
    const double norms[] = {0.01, 0.2, 0.9, 2.0, 5.0, 37.0, 300.0};
    for (size_t k = 0; k < RC_COUNT(norms); k++) {
        double A[9] = {0}, want[9] = {0};
        double d[3] = {-norms[k], 0.5 * norms[k], -0.25 * norms[k]};
        for (int i = 0; i < 3; i++) {
            A[i * 4] = d[i];
            want[i * 4] = exp(d[i]);
        }
        /* relative to the largest entry: e^{-300} next to 1 */
        char what[64];
        snprintf(what, sizeof what, "diag, norm %g", norms[k]);
        double got[9];
        int status = aerolin_expm(3, A, got);
        double worst = 0.0;
        for (int i = 0; i < 3; i++) {
            double rel = fabs(got[i * 4] - want[i * 4]) / want[i * 4];
            if (!(rel <= worst))
                worst = rel;
        }
        for (int i = 0; i < 9; i++)
            if (i % 4 != 0 && got[i] != 0.0)
                worst = INFINITY;
        rc_check(status == AEROLIN_OK && worst <= 1e-13 * (1.0 + norms[k]),
                 "expm %s: each diagonal entry within %.3g relative, off-diagonal exactly 0", what,
                 worst);
    }
}

static void jordan(void)
{
    /* J = lambda I + N (N the 4x4 shift): e^{J t} = e^{lambda t} sum_k (t N)^k / k! */
    const double lambda = -0.3, ts[] = {0.5, 3.0, 20.0};
    for (size_t k = 0; k < RC_COUNT(ts); k++) {
        double t = ts[k], A[16] = {0}, want[16] = {0};
        for (int i = 0; i < 4; i++) {
            A[i + 4 * i] = lambda * t;
            if (i < 3)
                A[i + 4 * (i + 1)] = t;
        }
        double fact = 1.0;
        for (int p = 0; p < 4; p++) {
            if (p > 0)
                fact *= p;
            for (int i = 0; i + p < 4; i++)
                want[i + 4 * (i + p)] = exp(lambda * t) * pow(t, p) / fact;
        }
        char what[64];
        snprintf(what, sizeof what, "4x4 Jordan block, t = %g", t);
        check_expm(what, 4, A, want, 2e-14 * (1.0 + t));
    }
}

static void rotation(void)
{
    /* [[0 w],[-w 0]] t -> [[cos wt, sin wt],[-sin wt, cos wt]]; wt = 100 needs 5 squarings */
    const double wts[] = {0.1, 1.0, 2.5, 7.0, 100.0};
    for (size_t k = 0; k < RC_COUNT(wts); k++) {
        double a = wts[k];
        double A[4] = {0.0, -a, a, 0.0}, want[4] = {cos(a), -sin(a), sin(a), cos(a)};
        char what[64];
        snprintf(what, sizeof what, "rotation, wt = %g", a);
        /* the exponential's condition grows with wt: allow rounding times wt */
        check_expm(what, 2, A, want, 4e-15 * (1.0 + a));
    }
}

static void triangular(void)
{
    /* [[a c],[0 b]] -> [[e^a, c (e^a - e^b)/(a - b)],[0, e^b]] */
    const double cases[][3] = {{-1.0, -2.0, 1.0}, {0.3, -0.7, 2.0}, {-40.0, -1.0, 1000.0},
                               {-500.0, -3.0, 50.0}};
    for (size_t k = 0; k < RC_COUNT(cases); k++) {
        double a = cases[k][0], b = cases[k][1], c = cases[k][2];
        double A[4] = {a, 0.0, c, b};
        double want[4] = {exp(a), 0.0, c * (exp(a) - exp(b)) / (a - b), exp(b)};
        char what[96];
        snprintf(what, sizeof what, "triangular a = %g, b = %g, c = %g (norm %g)", a, b, c,
                 fabs(c) + fabs(b));
        check_expm(what, 2, A, want, 1e-13);
    }
}

static void bad_input(void)
{
    double A[4] = {1.0, NAN, 0.0, 1.0}, E[4];
    rc_check(aerolin_expm(2, A, E) == AEROLIN_ERR_VALUE, "expm of a matrix with NaN: ERR_VALUE");
    rc_check(aerolin_expm(0, A, E) == AEROLIN_ERR_ARGUMENT, "expm with n = 0: ERR_ARGUMENT");
    double big[1] = {1000.0};
    rc_check(aerolin_expm(1, big, E) == AEROLIN_NONFINITE, "expm(1000) overflows: NONFINITE");
}

/* Bd against A^-1 (Ad - I) B (dgesv here, an independent route), Ad against e^{A dt} */
static void discretise_invertible(void)
{
    const int nx = 3, nu = 2, ny = 2;
    const double A[9] = {-0.8, 0.3, 0.0, 1.2, -2.0, 0.5, 0.0, -0.4, -0.1};
    const double B[6] = {1.0, 0.0, 2.0, -1.0, 0.5, 0.0};
    const double C[6] = {1.0, 0.0, 0.0, 1.0, 2.0, -1.0};
    const double D[4] = {0.0, 0.25, 0.0, 0.0};
    const double dts[] = {0.01, 0.5, 4.0};
    aerolin_lsim *s = aerolin_lsim_create(nx, nu, ny);
    double x[3] = {0.1, -0.2, 0.3}, u[2] = {1.0, -2.0}, xn[3], y[2];
    rc_check(s && aerolin_lsim_step(s, x, u, xn, y) == AEROLIN_ERR_ARGUMENT,
             "lsim_step before a discretisation: ERR_ARGUMENT");
    for (size_t k = 0; s && k < RC_COUNT(dts); k++) {
        double dt = dts[k], Adt[9], ead[9];
        for (int e = 0; e < 9; e++)
            Adt[e] = A[e] * dt;
        int st = aerolin_lsim_discretize(s, A, B, C, D, dt);
        aerolin_expm(3, Adt, ead);
        const double *ad = aerolin_lsim_ad(s), *bd = aerolin_lsim_bd(s);
        rc_check(st == AEROLIN_OK && max_err(3, ad, ead) <= 1e-14,
                 "dt = %g: Ad = e^{A dt} (error %.3g)", dt, max_err(3, ad, ead));
        /* (Ad - I) B / A: solve A X = (Ad - I) B */
        double lu[9], rhs[6];
        lapack_int ipiv[3];
        memcpy(lu, A, sizeof lu);
        for (int j = 0; j < nu; j++)
            for (int i = 0; i < nx; i++) {
                double v = 0.0;
                for (int l = 0; l < nx; l++)
                    v += (ad[i + 3 * l] - (i == l)) * B[l + 3 * j];
                rhs[i + 3 * j] = v;
            }
        LAPACKE_dgesv(LAPACK_COL_MAJOR, nx, nu, lu, nx, ipiv, rhs, nx);
        double err = 0.0, scale = 0.0;
        for (int e = 0; e < nx * nu; e++) {
            err = fmax(err, fabs(bd[e] - rhs[e]));
            scale = fmax(scale, fabs(rhs[e]));
        }
        rc_check(err <= 1e-13 * scale, "dt = %g: Bd = A^-1 (Ad - I) B within %.3g relative", dt,
                 err / scale);
        /* one step: x_next = Ad x + Bd u, y = C x + D u */
        st = aerolin_lsim_step(s, x, u, xn, y);
        double want_y[2] = {x[0] + 2.0 * x[2] + 0.0 * u[0], 0.25 * u[0] + x[1] - x[2]};
        double step_err = fabs(y[0] - want_y[0]) + fabs(y[1] - want_y[1]);
        for (int i = 0; i < nx; i++) {
            double v = 0.0;
            for (int l = 0; l < nx; l++)
                v += ad[i + 3 * l] * x[l];
            for (int l = 0; l < nu; l++)
                v += bd[i + 3 * l] * u[l];
            step_err += fabs(xn[i] - v);
        }
        rc_check(st == AEROLIN_OK && step_err <= 1e-15, "dt = %g: lsim_step = Ad x + Bd u, C x + D u",
                 dt);
    }
    rc_check(s && aerolin_lsim_discretize(s, A, B, C, D, 0.0) == AEROLIN_ERR_VALUE &&
                 aerolin_lsim_step(s, x, u, xn, y) == AEROLIN_ERR_ARGUMENT,
             "dt = 0: ERR_VALUE, and the old discretisation is gone");
    double Abad[9];
    memcpy(Abad, A, sizeof Abad);
    Abad[4] = INFINITY;
    rc_check(s && aerolin_lsim_discretize(s, Abad, B, C, D, 0.1) == AEROLIN_ERR_VALUE,
             "A with Inf: ERR_VALUE");
    aerolin_lsim_free(s);
}

/* A singular: the double integrator, Ad = [[1 dt],[0 1]], Bd = [dt^2/2, dt] */
static void discretise_singular(void)
{
    const double A[4] = {0.0, 0.0, 1.0, 0.0}, B[2] = {0.0, 1.0};
    aerolin_lsim *s = aerolin_lsim_create(2, 1, 0);
    const double dt = 0.7;
    int st = s ? aerolin_lsim_discretize(s, A, B, NULL, NULL, dt) : -99;
    const double *ad = aerolin_lsim_ad(s), *bd = aerolin_lsim_bd(s);
    double want_ad[4] = {1.0, 0.0, dt, 1.0};
    rc_check(st == AEROLIN_OK && max_err(2, ad, want_ad) <= 1e-15 &&
                 fabs(bd[0] - dt * dt / 2) <= 1e-15 && fabs(bd[1] - dt) <= 1e-15,
             "double integrator: Ad = [[1 dt],[0 1]], Bd = [dt^2/2, dt]");
    /* 100 steps of a unit step from rest: x1(t) = t^2 / 2 exactly at t = 70 */
    double x[2] = {0.0, 0.0}, xn[2], u = 1.0;
    for (int k = 0; k < 100; k++) {
        aerolin_lsim_step(s, x, &u, xn, NULL);
        x[0] = xn[0];
        x[1] = xn[1];
    }
    rc_check(fabs(x[0] - 2450.0) <= 1e-9 && fabs(x[1] - 70.0) <= 1e-11,
             "double integrator, 100 steps: x = (%.15g, %.15g) = (2450, 70)", x[0], x[1]);
    aerolin_lsim_free(s);
}

/* deterministic pseudo-random matrices for the scipy comparison */
static double lcg(unsigned long *state)
{
    *state = *state * 6364136223846793005UL + 1442695040888963407UL;
    return (double)(*state >> 11) / 9007199254740992.0 * 2.0 - 1.0;
}

static int dump(const char *path)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return rc_check(0, "cannot write %s", path);
    unsigned long state = 12345;
    const double scales[] = {0.05, 0.5, 1.5, 3.0, 8.0, 40.0, 150.0};
    for (size_t k = 0; k < RC_COUNT(scales); k++)
        for (int n = 2; n <= MAXN; n += 3) {
            double A[MAXN * MAXN], E[MAXN * MAXN];
            for (int e = 0; e < n * n; e++)
                A[e] = scales[k] * lcg(&state) / n;
            /* keep the spectrum in the left half plane for the big ones (no overflow) */
            for (int i = 0; i < n && scales[k] > 5; i++)
                A[i + n * i] -= scales[k];
            if (aerolin_expm(n, A, E) != AEROLIN_OK)
                return rc_check(0, "expm of random matrix failed");
            fprintf(f, "%d", n);
            for (int e = 0; e < n * n; e++)
                fprintf(f, " %.17g", A[e]);
            for (int e = 0; e < n * n; e++)
                fprintf(f, " %.17g", E[e]);
            fprintf(f, "\n");
        }
    return rc_check(fclose(f) == 0, "wrote the random matrices to %s", path);
}

int main(int argc, char **argv)
{
    diagonal();
    jordan();
    rotation();
    triangular();
    bad_input();
    discretise_invertible();
    discretise_singular();
    if (argc > 1)
        dump(argv[1]);
    return rc_summary();
}
