/* scale_trap.c - a one-state model whose trim from a far guess has a tiny scaled but a large unscaled residual. */
#include "test_models.h"

#include <stddef.h>

/* der(x) = u + jump sign(u): with jump > 0 there is no equilibrium (|der(x)| >= jump), with
 * jump = 0 it is u = 0. From the guess u = 1e12 the equation's scale is 1e12, so the
 * first Newton step lands at u = -1, where der(x) = -1 - jump is a scaled residual of
 * ~1e-12: "converged" by the scaled test alone, yet nowhere near an equilibrium. */
enum { P_JUMP, NP };

static double rhs(const double *u, const double *p)
{
    double s = u[0] > 0.0 ? 1.0 : u[0] < 0.0 ? -1.0 : 0.0;
    return u[0] + p[P_JUMP] * s;
}

static int trap_f(const double *x, const double *xd, const double *u, const double *p, double *f)
{
    (void)x, (void)xd;
    f[0] = rhs(u, p);
    return 0;
}

static int trap_jac(const double *x, const double *xd, const double *u, const double *p,
                    double *fx, double *fxd, double *fu)
{
    (void)x, (void)xd, (void)u, (void)p;
    fx[0] = 0.0;
    fxd[0] = 0.0;
    fu[0] = 1.0;
    return 0;
}

static int trap_out(const double *x, const double *xd, const double *u, const double *p, double *y)
{
    (void)xd, (void)p;
    y[0] = x[0] + u[0];
    return 0;
}

static int trap_out_jac(const double *x, const double *xd, const double *u, const double *p,
                        double *yx, double *yxd, double *yu)
{
    (void)x, (void)xd, (void)u, (void)p;
    yx[0] = 1.0;
    yxd[0] = 0.0;
    yu[0] = 1.0;
    return 0;
}

static const char *const state_names[] = {"x"};
static const char *const state_units[] = {"ft/s"};
static const char *const input_names[] = {"u"};
static const char *const input_units[] = {"lbf"};
static const char *const output_names[] = {"sum"};
static const char *const output_units[] = {"ft/s"};
static const char *const param_names[NP] = {"jump"};
static const double param_defaults[NP] = {1.0};

static const aerolin_point_value far_values[] = {{1, 0, 1e12}};
static const aerolin_point points[] = {{"far", 1, far_values}};

const aerolin_model trim_scale_trap = {
    .abi_version = AEROLIN_ABI_VERSION,
    .name = "scale_trap",
    .description = "hand-written: no equilibrium, hidden by scales from a far guess (trim tests)",
    .generator = "hand-written",
    .model_file = "tests/trim/scale_trap.c",
    .model_sha256 = "",
    .nx = 1, .nu = 1, .ny = 1, .np = NP, .nderiv = 0, .npoints = 1,
    .state_names = state_names, .state_units = state_units,
    .input_names = input_names, .input_units = input_units,
    .output_names = output_names, .output_units = output_units,
    .param_names = param_names, .param_units = NULL,
    .param_defaults = param_defaults,
    .derivatives = NULL, .points = points,
    .f = trap_f, .jac = trap_jac, .out = trap_out, .out_jac = trap_out_jac, .eval = NULL};
