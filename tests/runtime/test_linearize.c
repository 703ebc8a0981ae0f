/* test_linearize.c - implicit xdot resolution and A, B, C, D against hand-derived explicit forms. */
#include "aerolin.h"
#include "rt_test.h"
#include "toy_model.h"

#include <float.h>

#define AT(M, i, j, rows) ((M)[(i) + (j) * (rows)])

typedef struct toy_pt {
    double u, w, q, de, T;
} toy_pt;

/* Raw gradient rows of F1, F2, F3 (the toy's equations without der() terms),
 * differentiated by hand: columns u, w, q | de, thrust. */
static void hand_rows(const toy_pt *s, const double *p, double gx[3][3], double gu[3][2])
{
    gx[0][0] = -2 * p[TOY_XD] * s->u; gx[0][1] = -s->q; gx[0][2] = -s->w;
    gx[1][0] = s->q + p[TOY_ZDE] * s->de; gx[1][1] = p[TOY_ZW]; gx[1][2] = s->u;
    gx[2][0] = -p[TOY_MA] * s->w / (s->u * s->u); gx[2][1] = p[TOY_MA] / s->u; gx[2][2] = p[TOY_MQ];
    gu[0][0] = 0; gu[0][1] = 1 / p[TOY_MASS];
    gu[1][0] = p[TOY_ZDE] * s->u; gu[1][1] = 0;
    gu[2][0] = p[TOY_MDE]; gu[2][1] = 0;
}

static toy_pt current(aerolin_ws *ws)
{
    const double *x = aerolin_ws_x(ws), *u = aerolin_ws_u(ws);
    return (toy_pt){x[0], x[1], x[2], u[0], u[1]};
}

/* With Zqd = Kud = 0: xd2 = F2, xd3 = F3 + Mwd F2, so row q of A is gF3 + Mwd gF2. */
static void test_single_implicit(const aerolin_model *model, const char *point)
{
    aerolin_ws *ws = aerolin_ws_create(model);
    EXPECT_STATUS(aerolin_ws_use_point(ws, point), AEROLIN_OK, ws);
    const double *p = aerolin_ws_p(ws);
    toy_pt s = current(ws);
    aerolin_linear lin;
    EXPECT_STATUS(aerolin_linearize(ws, &lin), AEROLIN_OK, ws);
    double gx[3][3], gu[3][2];
    hand_rows(&s, p, gx, gu);
    double mwd = p[TOY_MWD], tau = p[TOY_TAU];
    double F1 = s.T / p[TOY_MASS] - p[TOY_XD] * s.u * s.u - s.q * s.w;
    double F2 = p[TOY_ZW] * s.w + s.u * s.q + p[TOY_ZDE] * s.u * s.de;
    double F3 = p[TOY_MA] * s.w / s.u + p[TOY_MQ] * s.q + p[TOY_MDE] * s.de;
    EXPECT_CLOSE(lin.xd[0], F1, 1e-14, 1e-14);
    EXPECT_CLOSE(lin.xd[1], F2, 1e-14, 1e-14);
    EXPECT_CLOSE(lin.xd[2], F3 + mwd * F2, 1e-14, 1e-14);
    EXPECT(lin.residual <= 1e-14, "residual %g", lin.residual);
    EXPECT(lin.iterations >= 1 && lin.iterations <= 3, "linear in xd: %d iterations",
           lin.iterations);
    for (int j = 0; j < 3; j++) {
        EXPECT_CLOSE(AT(lin.A, 0, j, 3), gx[0][j], 1e-13, 1e-15);
        EXPECT_CLOSE(AT(lin.A, 1, j, 3), gx[1][j], 1e-13, 1e-15);
        EXPECT_CLOSE(AT(lin.A, 2, j, 3), gx[2][j] + mwd * gx[1][j], 1e-13, 1e-15);
        /* aoa = w/u + tau der(w) */
        double yx = j == 0 ? -s.w / (s.u * s.u) : j == 1 ? 1 / s.u : 0;
        EXPECT_CLOSE(AT(lin.C, 0, j, 1), yx + tau * gx[1][j], 1e-13, 1e-15);
    }
    for (int j = 0; j < 2; j++) {
        EXPECT_CLOSE(AT(lin.B, 0, j, 3), gu[0][j], 1e-13, 1e-15);
        EXPECT_CLOSE(AT(lin.B, 1, j, 3), gu[1][j], 1e-13, 1e-15);
        EXPECT_CLOSE(AT(lin.B, 2, j, 3), gu[2][j] + mwd * gu[1][j], 1e-13, 1e-15);
        EXPECT_CLOSE(AT(lin.D, 0, j, 1), tau * gu[1][j], 1e-13, 1e-15);
    }
    EXPECT_CLOSE(lin.y[0], s.w / s.u + tau * F2, 1e-14, 1e-14);
    /* named derivatives are the raw entries */
    double v = 0;
    EXPECT_STATUS(aerolin_linear_derivative(&lin, "M_w", &v), AEROLIN_OK, NULL);
    EXPECT_CLOSE(v, p[TOY_MA] / s.u, 1e-15, 0);
    EXPECT_STATUS(aerolin_linear_derivative(&lin, "M_wdot", &v), AEROLIN_OK, NULL);
    EXPECT(v == mwd, "M_wdot %g", v);
    EXPECT_STATUS(aerolin_linear_derivative(&lin, "X_thrust", &v), AEROLIN_OK, NULL);
    EXPECT_CLOSE(v, 1 / p[TOY_MASS], 1e-15, 0);
    EXPECT_STATUS(aerolin_linear_derivative(&lin, "M_alpha", &v), AEROLIN_ERR_UNKNOWN, NULL);
    EXPECT(lin.deriv[0] == AT(lin.fx, 0, 0, 3), "X_u is fx[u][u]");
    /* results are copies: editing the workspace point does not change them */
    double w_before = lin.x[1];
    aerolin_ws_x(ws)[1] += 1;
    EXPECT(lin.x[1] == w_before, "lin.x is a copy");
    aerolin_ws_free(ws);
}

/* Zqd = k couples der(w) and der(q): xd2 = (F2 + k F3)/(1 - k Mwd),
 * xd3 = (F3 + Mwd F2)/(1 - k Mwd); the rows of A follow the same pattern. */
static void test_coupled_implicit(void)
{
    aerolin_ws *ws = aerolin_ws_create(&toy_model);
    EXPECT_STATUS(aerolin_ws_use_point(ws, "slow"), AEROLIN_OK, ws);
    EXPECT_STATUS(aerolin_ws_set(ws, "Zqd", 30.0), AEROLIN_OK, ws);
    const double *p = aerolin_ws_p(ws);
    toy_pt s = current(ws);
    double k = 30.0, mwd = p[TOY_MWD], det = 1 - k * mwd;
    double gx[3][3], gu[3][2];
    hand_rows(&s, p, gx, gu);
    aerolin_linear lin;
    EXPECT_STATUS(aerolin_linearize(ws, &lin), AEROLIN_OK, ws);
    double F2 = p[TOY_ZW] * s.w + s.u * s.q + p[TOY_ZDE] * s.u * s.de;
    double F3 = p[TOY_MA] * s.w / s.u + p[TOY_MQ] * s.q + p[TOY_MDE] * s.de;
    EXPECT_CLOSE(lin.xd[1], (F2 + k * F3) / det, 1e-13, 1e-14);
    EXPECT_CLOSE(lin.xd[2], (F3 + mwd * F2) / det, 1e-13, 1e-14);
    for (int j = 0; j < 3; j++) {
        EXPECT_CLOSE(AT(lin.A, 1, j, 3), (gx[1][j] + k * gx[2][j]) / det, 1e-12, 1e-14);
        EXPECT_CLOSE(AT(lin.A, 2, j, 3), (gx[2][j] + mwd * gx[1][j]) / det, 1e-12, 1e-14);
    }
    for (int j = 0; j < 2; j++) {
        EXPECT_CLOSE(AT(lin.B, 1, j, 3), (gu[1][j] + k * gu[2][j]) / det, 1e-12, 1e-14);
        EXPECT_CLOSE(AT(lin.B, 2, j, 3), (gu[2][j] + mwd * gu[1][j]) / det, 1e-12, 1e-14);
        EXPECT_CLOSE(AT(lin.D, 0, j, 1), p[TOY_TAU] * (gu[1][j] + k * gu[2][j]) / det, 1e-12,
                     1e-14);
    }
    /* k = 1/Mwd makes I - fxd singular */
    EXPECT_STATUS(aerolin_ws_set(ws, "Zqd", 1.0 / mwd), AEROLIN_OK, ws);
    EXPECT_STATUS(aerolin_linearize(ws, &lin), AEROLIN_SINGULAR, ws);
    EXPECT_CONTAINS(aerolin_ws_message(ws), "singular");
    aerolin_ws_free(ws);
}

/* Kud = K makes der(u) = F1 - K der(u)^2: the root nearest zero is
 * (-1 + sqrt(1 + 4 K F1)) / (2 K), and row u of A is gF1 / (1 + 2 K der(u)). */
static void test_nonlinear_implicit(void)
{
    aerolin_ws *ws = aerolin_ws_create(&toy_model);
    EXPECT_STATUS(aerolin_ws_use_point(ws, "cruise"), AEROLIN_OK, ws);
    const double K = 0.01;
    EXPECT_STATUS(aerolin_ws_set(ws, "Kud", K), AEROLIN_OK, ws);
    const double *p = aerolin_ws_p(ws);
    toy_pt s = current(ws);
    double F1 = s.T / p[TOY_MASS] - p[TOY_XD] * s.u * s.u - s.q * s.w;
    double root = (-1 + sqrt(1 + 4 * K * F1)) / (2 * K);
    double gx[3][3], gu[3][2];
    hand_rows(&s, p, gx, gu);
    aerolin_linear lin;
    EXPECT_STATUS(aerolin_linearize(ws, &lin), AEROLIN_OK, ws);
    EXPECT_CLOSE(lin.xd[0], root, 1e-14, 0);
    EXPECT(lin.iterations > 2, "a nonlinear solve takes several Newton steps (%d)",
           lin.iterations);
    EXPECT(lin.residual <= 8 * DBL_EPSILON * fabs(root), "residual %g", lin.residual);
    for (int j = 0; j < 3; j++)
        EXPECT_CLOSE(AT(lin.A, 0, j, 3), gx[0][j] / (1 + 2 * K * root), 1e-12, 1e-15);
    EXPECT_CLOSE(AT(lin.B, 0, 1, 3), gu[0][1] / (1 + 2 * K * root), 1e-12, 0);

    /* warm start from the solution: converges immediately to the same value */
    double xd[3] = {lin.xd[0], lin.xd[1], lin.xd[2]};
    EXPECT_STATUS(aerolin_resolve_xd(ws, aerolin_ws_x(ws), aerolin_ws_u(ws), aerolin_ws_p(ws), xd),
                  AEROLIN_OK, ws);
    EXPECT_CLOSE(xd[0], root, 1e-14, 0);

    /* 1 + 4 K F1 < 0: no real root; Newton must give up, recoverably */
    EXPECT_STATUS(aerolin_ws_set(ws, "Kud", 1.0), AEROLIN_OK, ws);
    int rc = aerolin_linearize(ws, &lin);
    EXPECT(rc == AEROLIN_NOT_CONVERGED || rc == AEROLIN_SINGULAR,
           "no real root: status %d (%s)", rc, aerolin_ws_message(ws));
    EXPECT(strlen(aerolin_ws_message(ws)) > 0, "a message");
    aerolin_ws_free(ws);
}

static void test_nonfinite(void)
{
    aerolin_ws *ws = aerolin_ws_create(&toy_model);
    aerolin_linear lin;
    /* u = 0, w = 2: Ma w / u = -Inf in f[q] */
    EXPECT_STATUS(aerolin_ws_set(ws, "w", 2.0), AEROLIN_OK, ws);
    EXPECT_STATUS(aerolin_linearize(ws, &lin), AEROLIN_NONFINITE, ws);
    EXPECT_CONTAINS(aerolin_ws_message(ws), "f[q] is Inf");
    /* u = 0, w = 0: 0/0 */
    EXPECT_STATUS(aerolin_ws_set(ws, "w", 0.0), AEROLIN_OK, ws);
    EXPECT_STATUS(aerolin_linearize(ws, &lin), AEROLIN_NONFINITE, ws);
    EXPECT_CONTAINS(aerolin_ws_message(ws), "f[q] is NaN");
    /* a non-finite argument is named before the model runs */
    double x[3] = {100, NAN, 0}, u[2] = {0, 0};
    EXPECT_STATUS(aerolin_linearize_at(ws, x, u, NULL, &lin), AEROLIN_ERR_VALUE, ws);
    EXPECT_CONTAINS(aerolin_ws_message(ws), "state w is NaN");
    aerolin_ws_free(ws);
}

int main(void)
{
    test_single_implicit(&toy_model, "cruise");
    test_single_implicit(&toy_model, "slow");
    aerolin_model no_eval = toy_model; /* the f/jac/out/out_jac path */
    no_eval.eval = NULL;
    test_single_implicit(&no_eval, "cruise");
    test_coupled_implicit();
    test_nonlinear_implicit();
    test_nonfinite();
    return rt_test_finish();
}
