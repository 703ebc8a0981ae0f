/* longitudinal.c - a hand-written nonlinear longitudinal model (drag polar, NaN fault injection) implementing the model ABI. */
#include "dual.h"
#include "test_models.h"

#include <stddef.h>

enum { NX = 4, NU = 2, NY = 2 };
enum { XU, XW, XQ, XTHETA };
enum { UT, UDE };

/* A light aircraft of the Navion's size with a parabolic polar CD = CD0 + k CL^2
 * and a nose-up Cm0, so trim needs a non-zero elevator. */
#define LONG_PARAMS(X)                                                                            \
    X(m, 85.4) X(Iy, 3000) X(S, 184) X(cbar, 5.7) X(rho, 0.002378) X(g, 32.174) X(CL0, 0.3)       \
    X(CL_alpha, 4.44) X(CL_de, 0.355) X(CD0, 0.03) X(k_induced, 0.06) X(Cm0, 0.05)                 \
    X(Cm_alpha, -0.683) X(Cm_q, -9.96) X(Cm_de, -0.8697) X(u_valid_min, -1e9)

#define P_ENUM_(name, value) P_##name,
enum { LONG_PARAMS(P_ENUM_) NP };
#define P_NAME_(name, value) #name,
static const char *const param_names[NP] = {LONG_PARAMS(P_NAME_)};
#define P_VALUE_(name, value) value,
static const double param_defaults[NP] = {LONG_PARAMS(P_VALUE_)};

static void evaluate(const double *xv, const double *uv, const double *p, dual *f, dual *y)
{
    dual u = dvar(xv[XU], XU), w = dvar(xv[XW], XW), q = dvar(xv[XQ], XQ);
    dual theta = dvar(xv[XTHETA], XTHETA);
    dual thrust = dvar(uv[UT], 2 * NX + UT), de = dvar(uv[UDE], 2 * NX + UDE);
    dual V = dsqrt(dadd(dsq(u), dsq(w)));
    dual alpha = datan2(w, u);
    dual qS = dscale(dsq(V), p[P_rho] / 2 * p[P_S]);
    dual CL = daddc(dadd(dscale(alpha, p[P_CL_alpha]), dscale(de, p[P_CL_de])), p[P_CL0]);
    dual CD = daddc(dscale(dsq(CL), p[P_k_induced]), p[P_CD0]);
    dual qhat = ddiv(dscale(q, p[P_cbar]), dscale(V, 2.0));
    dual Cm = daddc(dadd(dadd(dscale(alpha, p[P_Cm_alpha]), dscale(qhat, p[P_Cm_q])),
                         dscale(de, p[P_Cm_de])),
                    p[P_Cm0]);
    dual L = dmul(qS, CL), D = dmul(qS, CD), ca = dcos(alpha), sa = dsin(alpha);
    dual Fx = dadd(dsub(thrust, dmul(D, ca)), dmul(L, sa));
    dual Fz = dsub(dscale(dmul(D, sa), -1.0), dmul(L, ca));
    /* 0 where u >= u_valid_min, NaN below: a model that is undefined somewhere */
    dual guard = dscale(dsqrt(daddc(u, -p[P_u_valid_min])), 0.0);
    double m = p[P_m], g = p[P_g];
    f[XU] = dadd(dsub(dsub(dscale(Fx, 1 / m), dscale(dsin(theta), g)), dmul(q, w)), guard);
    f[XW] = dadd(dadd(dscale(Fz, 1 / m), dscale(dcos(theta), g)), dmul(q, u));
    f[XQ] = dscale(dmul(qS, Cm), p[P_cbar] / p[P_Iy]);
    f[XTHETA] = q;
    y[0] = CL;
    y[1] = CD;
}

static void values(const dual *a, int n, double *out)
{
    for (int i = 0; i < n; i++)
        out[i] = a[i].v;
}

static void blocks(const dual *a, int n, double *dx, double *dxd, double *du)
{
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < NX; j++) {
            dx[i + j * n] = a[i].d[j];
            dxd[i + j * n] = 0.0; /* explicit model */
        }
        for (int k = 0; k < NU; k++)
            du[i + k * n] = a[i].d[2 * NX + k];
    }
}

static int lon_f(const double *x, const double *xd, const double *u, const double *p, double *f)
{
    (void)xd;
    dual fd[NX], yd[NY];
    evaluate(x, u, p, fd, yd);
    values(fd, NX, f);
    return 0;
}

static int lon_jac(const double *x, const double *xd, const double *u, const double *p,
                   double *fx, double *fxd, double *fu)
{
    (void)xd;
    dual fd[NX], yd[NY];
    evaluate(x, u, p, fd, yd);
    blocks(fd, NX, fx, fxd, fu);
    return 0;
}

static int lon_out(const double *x, const double *xd, const double *u, const double *p, double *y)
{
    (void)xd;
    dual fd[NX], yd[NY];
    evaluate(x, u, p, fd, yd);
    values(yd, NY, y);
    return 0;
}

static int lon_out_jac(const double *x, const double *xd, const double *u, const double *p,
                       double *yx, double *yxd, double *yu)
{
    (void)xd;
    dual fd[NX], yd[NY];
    evaluate(x, u, p, fd, yd);
    blocks(yd, NY, yx, yxd, yu);
    return 0;
}

static const char *const state_names[NX] = {"u", "w", "q", "theta"};
static const char *const state_units[NX] = {"ft/s", "ft/s", "rad/s", "rad"};
static const char *const input_names[NU] = {"thrust", "de"};
static const char *const input_units[NU] = {"lbf", "rad"};
static const char *const output_names[NY] = {"CL", "CD"};
static const char *const output_units[NY] = {"", ""};

static const aerolin_point_value reference_values[] = {
    {0, XU, 176.0}, {0, XTHETA, 0.02}, {1, UT, 300.0}};
static const aerolin_point points[] = {{"reference", 3, reference_values}};

const aerolin_model trim_longitudinal = {
    .abi_version = AEROLIN_ABI_VERSION,
    .name = "longitudinal",
    .description = "hand-written longitudinal rigid body with a drag polar (trim tests)",
    .generator = "hand-written",
    .model_file = "tests/trim/longitudinal.c",
    .model_sha256 = "",
    .nx = NX, .nu = NU, .ny = NY, .np = NP, .nderiv = 0, .npoints = 1,
    .state_names = state_names, .state_units = state_units,
    .input_names = input_names, .input_units = input_units,
    .output_names = output_names, .output_units = output_units,
    .param_names = param_names, .param_units = NULL,
    .param_defaults = param_defaults,
    .derivatives = NULL, .points = points,
    .f = lon_f, .jac = lon_jac, .out = lon_out, .out_jac = lon_out_jac, .eval = NULL};
