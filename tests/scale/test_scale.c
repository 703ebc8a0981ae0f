/* test_scale.c - checks a generated scale-test model (chain of lets or flat sum) against its closed form. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include SCALE_HEADER

static int failures;

static void check(const char *what, double got, double want)
{
    double tol = 1e-9 * (fabs(want) > 1.0 ? fabs(want) : 1.0);
    if (!(fabs(got - want) <= tol)) {
        printf("FAIL %s: got %.17g, want %.17g\n", what, got, want);
        failures++;
    } else {
        printf("ok   %s = %.17g\n", what, got);
    }
}

int main(void)
{
    const double x[1] = {0.5}, xd[1] = {0.0}, u[1] = {0.25};
    double f[1] = {NAN}, fx[1] = {NAN}, fxd[1] = {NAN}, fu[1] = {NAN};
#if defined(SCALE_CHAIN)
    /* a_0 = x, a_k = c*a_(k-1) + x: a_n = x*S with S = sum_{j=0..n} c^j = (1 - c^(n+1))/(1 - c);
     * f = a_n + u, df/dx = S, df/du = 1; y = a_n, dy/dx = S. c is a parameter, set here. */
    const double c = 0.9999, p[1] = {c};
    const double s = (1.0 - pow(c, SCALE_N + 1.0)) / (1.0 - c);
    double y[1] = {NAN}, yx[1] = {NAN}, yxd[1] = {NAN}, yu[1] = {NAN};
    if (chain_f(x, xd, u, p, f) || chain_jac(x, xd, u, p, fx, fxd, fu) ||
        chain_out(x, xd, u, p, y) || chain_out_jac(x, xd, u, p, yx, yxd, yu)) {
        printf("FAIL an evaluator reported an error\n");
        return 1;
    }
    check("f", f[0], x[0] * s + u[0]);
    check("fx", fx[0], s);
    /* der() is on no right-hand side: fxd is structurally zero, so the descriptor's pattern
     * lists no entry and jac never writes it (it keeps the NaN it was filled with). */
    if (chain_model.pattern && chain_model.pattern[AEROLIN_BLOCK_FXD].nnz == 0 && isnan(fxd[0])) {
        printf("ok   fxd: structurally zero, not written\n");
    } else {
        failures++;
        printf("FAIL fxd: a pattern entry or a write (%.17g)\n", fxd[0]);
    }
    check("fu", fu[0], 1.0);
    check("y", y[0], x[0] * s);
    check("yx", yx[0], s);
#else
    /* der(x) = -x + x + ... + x (N terms, the first negative) + u: f = (N - 2)*x + u. */
    const double *p = NULL;
    if (flatsum_f(x, xd, u, p, f) || flatsum_jac(x, xd, u, p, fx, fxd, fu)) {
        printf("FAIL an evaluator reported an error\n");
        return 1;
    }
    check("f", f[0], (SCALE_N - 2.0) * x[0] + u[0]);
    check("fx", fx[0], SCALE_N - 2.0);
    check("fu", fu[0], 1.0);
#endif
    printf("%d failed\n", failures);
    return failures != 0;
}
