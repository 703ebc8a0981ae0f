/* test_numjac.c - central-difference Jacobians against the hand-derived toy Jacobians, steps and errors. */
#include "aerolin.h"
#include "rt_test.h"
#include "toy_model.h"

#include <float.h>

#define AT(M, i, j, rows) ((M)[(i) + (j) * (rows)])

static void test_against_hand(void)
{
    aerolin_ws *ws = aerolin_ws_create(&toy_model);
    EXPECT_STATUS(aerolin_ws_use_point(ws, "cruise"), AEROLIN_OK, ws);
    EXPECT_STATUS(aerolin_ws_set(ws, "Zqd", 2.0), AEROLIN_OK, ws);
    EXPECT_STATUS(aerolin_ws_set(ws, "Kud", 0.01), AEROLIN_OK, ws);
    const double *x = aerolin_ws_x(ws), *u = aerolin_ws_u(ws), *p = aerolin_ws_p(ws);
    /* any xd works: the Jacobians are of f(x, xd, u) */
    double xd[3] = {-3.0, 0.5, 0.25};
    aerolin_numjac nj;
    EXPECT_STATUS(aerolin_numeric_jacobians(ws, x, xd, u, p, &nj), AEROLIN_OK, ws);
    double U = x[0], W = x[1], Q = x[2], DE = u[0];
    double fx[3][3] = {{-2 * p[TOY_XD] * U, -Q, -W},
                       {Q + p[TOY_ZDE] * DE, p[TOY_ZW], U},
                       {-p[TOY_MA] * W / (U * U), p[TOY_MA] / U, p[TOY_MQ]}};
    double fxd[3][3] = {{-2 * p[TOY_KUD] * xd[0], 0, 0}, {0, 0, p[TOY_ZQD]}, {0, p[TOY_MWD], 0}};
    double fu[3][2] = {{0, 1 / p[TOY_MASS]}, {p[TOY_ZDE] * U, 0}, {p[TOY_MDE], 0}};
    /* central differences with h ~ 6e-6 s: relative error ~1e-9 on this smooth model */
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            EXPECT_CLOSE(AT(nj.fx, i, j, 3), fx[i][j], 1e-8, 1e-6);
            EXPECT_CLOSE(AT(nj.fxd, i, j, 3), fxd[i][j], 1e-8, 1e-6);
            EXPECT(AT(nj.err_fx, i, j, 3) < 1e-7, "small error estimate fx[%d][%d]: %g", i, j,
                   AT(nj.err_fx, i, j, 3));
        }
        for (int j = 0; j < 2; j++)
            EXPECT_CLOSE(AT(nj.fu, i, j, 3), fu[i][j], 1e-8, 1e-6);
    }
    /* aoa = w/u + tau der(w) */
    EXPECT_CLOSE(nj.yx[0], -W / (U * U), 1e-7, 1e-8);
    EXPECT_CLOSE(nj.yx[1], 1 / U, 1e-8, 0);
    EXPECT_CLOSE(nj.yxd[1], p[TOY_TAU], 1e-8, 0);
    EXPECT(fabs(nj.yu[0]) < 1e-12 && fabs(nj.yu[1]) < 1e-12, "aoa ignores inputs");
    /* steps: h_j = cbrt(eps) max(|v_j|, 1) */
    double c = cbrt(DBL_EPSILON);
    EXPECT_CLOSE(nj.step_x[0], c * 176.0, 1e-9, 0);
    EXPECT_CLOSE(nj.step_x[2], c * 1.0, 1e-9, 0);
    EXPECT_CLOSE(nj.step_xd[0], c * 3.0, 1e-9, 0);
    EXPECT_CLOSE(nj.step_u[1], c * 300.0, 1e-9, 0);
    /* row magnitudes see at least the unperturbed |f| */
    double f1 = u[1] / p[TOY_MASS] - p[TOY_XD] * U * U - Q * W - p[TOY_KUD] * xd[0] * xd[0];
    EXPECT(nj.magnitude_f[0] >= fabs(f1) * (1 - 1e-12), "magnitude_f[u] %g >= %g",
           nj.magnitude_f[0], fabs(f1));

    /* a given scale sets the step of a small variable */
    EXPECT_STATUS(aerolin_ws_set_scale(ws, AEROLIN_KIND_STATE, 2, 0.1), AEROLIN_OK, ws);
    EXPECT_STATUS(aerolin_numeric_jacobians(ws, x, xd, u, p, &nj), AEROLIN_OK, ws);
    EXPECT_CLOSE(nj.step_x[2], c * 0.1, 1e-9, 0);
    EXPECT_STATUS(aerolin_ws_set_scale(ws, AEROLIN_KIND_STATE, 2, 1e-3), AEROLIN_OK, ws);
    EXPECT_STATUS(aerolin_numeric_jacobians(ws, x, xd, u, p, &nj), AEROLIN_OK, ws);
    EXPECT_CLOSE(nj.step_x[2], c * fabs(Q), 1e-9, 0); /* |q| = 0.01 > 1e-3 */
    aerolin_ws_free(ws);
}

/* The toy_nan_fast twin returns NaN in f[w] once u > 1000: a difference that
 * crosses it must be reported, naming the element and the perturbation. */
static void test_nonfinite(void)
{
    aerolin_ws *ws = aerolin_ws_create(&toy_model_nan_fast);
    EXPECT_STATUS(aerolin_ws_use_point(ws, "cruise"), AEROLIN_OK, ws);
    EXPECT_STATUS(aerolin_ws_set(ws, "u", 1000.0 - 1e-3), AEROLIN_OK, ws);
    double xd[3] = {0, 0, 0};
    aerolin_numjac nj;
    EXPECT_STATUS(aerolin_numeric_jacobians(ws, aerolin_ws_x(ws), xd, aerolin_ws_u(ws),
                                            aerolin_ws_p(ws), &nj),
                  AEROLIN_NONFINITE, ws);
    EXPECT_CONTAINS(aerolin_ws_message(ws), "f[w] is NaN");
    EXPECT_CONTAINS(aerolin_ws_message(ws), "u perturbed to");
    /* and the point itself is restored: well inside, everything is finite */
    EXPECT(aerolin_ws_x(ws)[0] == 1000.0 - 1e-3, "caller's x untouched");
    aerolin_ws_free(ws);
}

int main(void)
{
    test_against_hand();
    test_nonfinite();
    return rt_test_finish();
}
