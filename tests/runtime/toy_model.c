/* toy_model.c - hand-written implicit 3-state test model (and twins) for the runtime tests. */
#include "toy_model.h"

#include <math.h>
#include <stddef.h>

static const char *const state_names[] = {"u", "w", "q"};
static const char *const state_units[] = {"ft/s", "ft/s", "rad/s"};
static const char *const input_names[] = {"de", "thrust"};
static const char *const input_units[] = {"rad", "lbf"};
static const char *const output_names[] = {"aoa"};
static const char *const output_units[] = {"rad"};
static const char *const param_names[] = {"mass", "Xd", "Zw", "Zde", "Ma", "Mwd",
                                          "Mq", "Mde", "tau", "Zqd", "Kud"};
static const char *const param_units[] = {"slug", "1/ft", "1/s", "1/rad/s", "ft/s^2", "1/ft",
                                          "1/s", "1/s^2", "s", "ft", "s^2/ft"};
static const double param_defaults[] = {100, 5e-4, -2, -0.3, -5, -0.004, -1.2, -8, 0.05, 0, 0};

static const aerolin_derivative derivatives[] = {
    {"X_u", "1/s", AEROLIN_BLOCK_FX, 0, 0},
    {"Z_w", "1/s", AEROLIN_BLOCK_FX, 1, 1},
    {"M_w", "1/(ft s)", AEROLIN_BLOCK_FX, 2, 1},
    {"M_q", "1/s", AEROLIN_BLOCK_FX, 2, 2},
    {"M_wdot", "1/ft", AEROLIN_BLOCK_FXD, 2, 1},
    {"M_de", "1/s^2", AEROLIN_BLOCK_FU, 2, 0},
    {"X_thrust", "ft/(lbf s^2)", AEROLIN_BLOCK_FU, 0, 1},
};

static const aerolin_point_value cruise_values[] = {
    {0, 0, 176.0}, {0, 1, 2.0}, {0, 2, 0.01}, {1, 0, -0.02}, {1, 1, 300.0}};
static const aerolin_point_value slow_values[] = {
    {0, 0, 90.0}, {0, 1, 8.0}, {1, 0, -0.05}, {1, 1, 400.0}, {2, TOY_MASS, 80.0}};
static const aerolin_point points[] = {
    {"cruise", 5, cruise_values},
    {"slow", 5, slow_values},
};

static int toy_f(const double *x, const double *xd, const double *u, const double *p, double *f)
{
    f[0] = u[1] / p[TOY_MASS] - p[TOY_XD] * x[0] * x[0] - x[2] * x[1] - p[TOY_KUD] * xd[0] * xd[0];
    f[1] = p[TOY_ZW] * x[1] + x[0] * x[2] + p[TOY_ZDE] * x[0] * u[0] + p[TOY_ZQD] * xd[2];
    f[2] = p[TOY_MA] * x[1] / x[0] + p[TOY_MWD] * xd[1] + p[TOY_MQ] * x[2] + p[TOY_MDE] * u[0];
    return 0;
}

/* fx, fxd: 3 x 3, fu: 3 x 2, column-major */
static void toy_jac_body(const double *x, const double *xd, const double *u, const double *p,
                         double *fx, double *fxd, double *fu, double mw_factor)
{
    for (int k = 0; k < 9; k++)
        fx[k] = fxd[k] = 0.0;
    for (int k = 0; k < 6; k++)
        fu[k] = 0.0;
    fx[0 + 0 * 3] = -2.0 * p[TOY_XD] * x[0];
    fx[0 + 1 * 3] = -x[2];
    fx[0 + 2 * 3] = -x[1];
    fx[1 + 0 * 3] = x[2] + p[TOY_ZDE] * u[0];
    fx[1 + 1 * 3] = p[TOY_ZW];
    fx[1 + 2 * 3] = x[0];
    fx[2 + 0 * 3] = -p[TOY_MA] * x[1] / (x[0] * x[0]);
    fx[2 + 1 * 3] = mw_factor * p[TOY_MA] / x[0];
    fx[2 + 2 * 3] = p[TOY_MQ];
    fxd[0 + 0 * 3] = -2.0 * p[TOY_KUD] * xd[0];
    fxd[1 + 2 * 3] = p[TOY_ZQD];
    fxd[2 + 1 * 3] = p[TOY_MWD];
    fu[0 + 1 * 3] = 1.0 / p[TOY_MASS];
    fu[1 + 0 * 3] = p[TOY_ZDE] * x[0];
    fu[2 + 0 * 3] = p[TOY_MDE];
}

static int toy_jac(const double *x, const double *xd, const double *u, const double *p,
                   double *fx, double *fxd, double *fu)
{
    toy_jac_body(x, xd, u, p, fx, fxd, fu, 1.0);
    return 0;
}

static int toy_jac_wrong(const double *x, const double *xd, const double *u, const double *p,
                         double *fx, double *fxd, double *fu)
{
    toy_jac_body(x, xd, u, p, fx, fxd, fu, 1.0 + 1e-3);
    return 0;
}

static int toy_out(const double *x, const double *xd, const double *u, const double *p, double *y)
{
    (void)u;
    y[0] = x[1] / x[0] + p[TOY_TAU] * xd[1];
    return 0;
}

static int toy_out_jac(const double *x, const double *xd, const double *u, const double *p,
                       double *yx, double *yxd, double *yu)
{
    (void)xd;
    (void)u;
    yx[0] = -x[1] / (x[0] * x[0]);
    yx[1] = 1.0 / x[0];
    yx[2] = 0.0;
    yxd[0] = 0.0;
    yxd[1] = p[TOY_TAU];
    yxd[2] = 0.0;
    yu[0] = 0.0;
    yu[1] = 0.0;
    return 0;
}

static int toy_eval(const double *x, const double *xd, const double *u, const double *p,
                    double *f, double *fx, double *fxd, double *fu, double *y, double *yx,
                    double *yxd, double *yu)
{
    toy_f(x, xd, u, p, f);
    toy_jac(x, xd, u, p, fx, fxd, fu);
    toy_out(x, xd, u, p, y);
    return toy_out_jac(x, xd, u, p, yx, yxd, yu);
}

static int toy_f_nan_fast(const double *x, const double *xd, const double *u, const double *p,
                          double *f)
{
    toy_f(x, xd, u, p, f);
    if (x[0] > 1000.0)
        f[1] = NAN;
    return 0;
}

/* Designated initialisers: fields a later ABI appends (tables, ...) start out zero. */
#define TOY_DESCRIPTOR(NAME, F, JAC, EVAL)                                                      \
    {                                                                                            \
        .abi_version = AEROLIN_ABI_VERSION, .name = NAME,                                        \
        .description = "hand-written implicit 3-state toy", .generator = "hand-written",         \
        .model_file = "tests/runtime/toy_model.c", .model_sha256 = "", .nx = 3, .nu = 2,         \
        .ny = 1, .np = TOY_NP, .nderiv = (int)(sizeof derivatives / sizeof derivatives[0]),     \
        .npoints = (int)(sizeof points / sizeof points[0]), .state_names = state_names,         \
        .state_units = state_units, .input_names = input_names, .input_units = input_units,     \
        .output_names = output_names, .output_units = output_units, .param_names = param_names, \
        .param_units = param_units, .param_defaults = param_defaults,                            \
        .derivatives = derivatives, .points = points, .f = F, .jac = JAC, .out = toy_out,        \
        .out_jac = toy_out_jac, .eval = EVAL                                                     \
    }

const aerolin_model toy_model = TOY_DESCRIPTOR("toy", toy_f, toy_jac, toy_eval);
const aerolin_model toy_model_wrong = TOY_DESCRIPTOR("toy_wrong", toy_f, toy_jac_wrong, NULL);
const aerolin_model toy_model_nan_fast = TOY_DESCRIPTOR("toy_nan_fast", toy_f_nan_fast, toy_jac, NULL);
