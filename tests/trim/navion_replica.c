/* navion_replica.c - models/navion.aero transcribed by hand into the model ABI (Jacobians by dual numbers), for trim tests before the generator exists. */
#include "dual.h"
#include "test_models.h"

#include <string.h>

enum { NX = 8, NU = 4, NY = 10 };
enum { XU, XV, XW, XP, XQ, XR, XPHI, XTHETA };
enum { UT, UDE, UDA, UDR };

/* Parameters in the order of models/navion.aero. */
#define NAVION_PARAMS(X)                                                                          \
    X(S, 184) X(b, 33.4) X(cbar, 5.7) X(m, 85.4) X(Ix, 1048) X(Iy, 3000) X(Iz, 3530) X(Ixz, 0)     \
    X(rho, 0.002378) X(g, 32.174) X(a_sound, 1116.45) X(Mach0, 0.158) X(CL0, 0.41)                 \
    X(CL_alpha, 4.44) X(CL_alphadot, 0) X(CL_q, 0) X(CL_de, 0.355) X(CL_M, 0) X(CD0, 0.05)         \
    X(CD_alpha, 0.33) X(CD_de, 0) X(CD_M, 0) X(Cm0, 0) X(Cm_alpha, -0.683) X(Cm_alphadot, -4.36)   \
    X(Cm_q, -9.96) X(Cm_de, -0.8697) X(Cm_M, 0) X(CY_beta, -0.564) X(CY_p, 0) X(CY_r, 0)           \
    X(CY_da, 0) X(CY_dr, 0.157) X(Cl_beta, -0.074) X(Cl_p, -0.41) X(Cl_r, 0.107)                   \
    X(Cl_da, 0.1342) X(Cl_dr, 0.0118) X(Cn_beta, 0.0701) X(Cn_p, -0.0575) X(Cn_r, -0.125)          \
    X(Cn_da, -0.00346) X(Cn_dr, -0.0717)

#define P_ENUM_(name, value) P_##name,
enum { NAVION_PARAMS(P_ENUM_) NP };
#define P_NAME_(name, value) #name,
static const char *const param_names[NP] = {NAVION_PARAMS(P_NAME_)};
#define P_VALUE_(name, value) value,
static const double param_defaults[NP] = {NAVION_PARAMS(P_VALUE_)};

/* Evaluates f and y as duals seeded on x (slots 0-7), xd (8-15) and u (16-19). */
static void evaluate(const double *xv, const double *xdv, const double *uv, const double *p,
                     dual *f, dual *y)
{
    dual x[NX], xd[NX], in[NU];
    for (int i = 0; i < NX; i++) {
        x[i] = dvar(xv[i], i);
        xd[i] = dvar(xdv[i], NX + i);
    }
    for (int k = 0; k < NU; k++)
        in[k] = dvar(uv[k], 2 * NX + k);
    dual u = x[XU], v = x[XV], w = x[XW], pr = x[XP], q = x[XQ], r = x[XR];
    dual phi = x[XPHI], theta = x[XTHETA];

    dual V = dsqrt(dadd(dadd(dsq(u), dsq(v)), dsq(w)));
    dual alpha = datan2(w, u);
    dual beta = dasin(ddiv(v, V));
    dual qbar = dscale(dsq(V), p[P_rho] / 2);
    dual dMach = daddc(dscale(V, 1.0 / p[P_a_sound]), -p[P_Mach0]);
    dual alphadot = ddiv(dsub(dmul(u, xd[XW]), dmul(w, xd[XU])), dadd(dsq(u), dsq(w)));
    dual ca = dcos(alpha), sa = dsin(alpha);
    dual p_s = dadd(dmul(pr, ca), dmul(r, sa));
    dual r_s = dsub(dmul(r, ca), dmul(pr, sa));
    dual twoV = dscale(V, 2.0);
    dual qhat = ddiv(dscale(q, p[P_cbar]), twoV);
    dual phat = ddiv(dscale(p_s, p[P_b]), twoV);
    dual rhat = ddiv(dscale(r_s, p[P_b]), twoV);
    dual adhat = ddiv(dscale(alphadot, p[P_cbar]), twoV);

    dual de = in[UDE], da = in[UDA], dr = in[UDR];
    dual CL = daddc(dadd(dadd(dadd(dadd(dscale(alpha, p[P_CL_alpha]), dscale(de, p[P_CL_de])),
                                   dscale(qhat, p[P_CL_q])),
                              dscale(adhat, p[P_CL_alphadot])),
                         dscale(dMach, p[P_CL_M])),
                    p[P_CL0]);
    dual CD = daddc(dadd(dadd(dscale(alpha, p[P_CD_alpha]), dscale(de, p[P_CD_de])),
                         dscale(dMach, p[P_CD_M])),
                    p[P_CD0]);
    dual Cm = daddc(dadd(dadd(dadd(dadd(dscale(alpha, p[P_Cm_alpha]), dscale(de, p[P_Cm_de])),
                                   dscale(qhat, p[P_Cm_q])),
                              dscale(adhat, p[P_Cm_alphadot])),
                         dscale(dMach, p[P_Cm_M])),
                    p[P_Cm0]);
    dual CY = dadd(dadd(dadd(dadd(dscale(beta, p[P_CY_beta]), dscale(phat, p[P_CY_p])),
                             dscale(rhat, p[P_CY_r])),
                        dscale(da, p[P_CY_da])),
                   dscale(dr, p[P_CY_dr]));
    dual Cl = dadd(dadd(dadd(dadd(dscale(beta, p[P_Cl_beta]), dscale(phat, p[P_Cl_p])),
                             dscale(rhat, p[P_Cl_r])),
                        dscale(da, p[P_Cl_da])),
                   dscale(dr, p[P_Cl_dr]));
    dual Cn = dadd(dadd(dadd(dadd(dscale(beta, p[P_Cn_beta]), dscale(phat, p[P_Cn_p])),
                             dscale(rhat, p[P_Cn_r])),
                        dscale(da, p[P_Cn_da])),
                   dscale(dr, p[P_Cn_dr]));

    dual qS = dscale(qbar, p[P_S]);
    dual Lift = dmul(qS, CL), Drag = dmul(qS, CD);
    dual Fx = dadd(dsub(in[UT], dmul(Drag, ca)), dmul(Lift, sa));
    dual Fy = dmul(qS, CY);
    dual Fz = dsub(dscale(dmul(Drag, sa), -1.0), dmul(Lift, ca));
    dual Lroll_s = dscale(dmul(qS, Cl), p[P_b]);
    dual Nyaw_s = dscale(dmul(qS, Cn), p[P_b]);
    dual Lroll = dsub(dmul(Lroll_s, ca), dmul(Nyaw_s, sa));
    dual Mpitch = dscale(dmul(qS, Cm), p[P_cbar]);
    dual Nyaw = dadd(dmul(Lroll_s, sa), dmul(Nyaw_s, ca));

    double m = p[P_m], g = p[P_g], Ix = p[P_Ix], Iy = p[P_Iy], Iz = p[P_Iz], Ixz = p[P_Ixz];
    dual sth = dsin(theta), cth = dcos(theta), sph = dsin(phi), cph = dcos(phi);
    f[XU] = dadd(dsub(dscale(Fx, 1 / m), dscale(sth, g)), dsub(dmul(r, v), dmul(q, w)));
    f[XV] = dadd(dadd(dscale(Fy, 1 / m), dscale(dmul(cth, sph), g)), dsub(dmul(pr, w), dmul(r, u)));
    f[XW] = dadd(dadd(dscale(Fz, 1 / m), dscale(dmul(cth, cph), g)), dsub(dmul(q, u), dmul(pr, v)));
    double Gamma = Ix * Iz - Ixz * Ixz;
    dual Lroll_tot = dadd(dadd(Lroll, dscale(dmul(q, r), Iy - Iz)), dscale(dmul(pr, q), Ixz));
    dual Nyaw_tot = dsub(dadd(Nyaw, dscale(dmul(pr, q), Ix - Iy)), dscale(dmul(q, r), Ixz));
    f[XP] = dscale(dadd(dscale(Lroll_tot, Iz), dscale(Nyaw_tot, Ixz)), 1 / Gamma);
    f[XQ] = dscale(dadd(dadd(Mpitch, dscale(dmul(pr, r), Iz - Ix)),
                        dscale(dsub(dsq(r), dsq(pr)), Ixz)),
                   1 / Iy);
    f[XR] = dscale(dadd(dscale(Lroll_tot, Ixz), dscale(Nyaw_tot, Ix)), 1 / Gamma);
    f[XPHI] = dadd(pr, dmul(dtan(theta), dadd(dmul(q, sph), dmul(r, cph))));
    f[XTHETA] = dsub(dmul(q, cph), dmul(r, sph));

    dual hdot = dsub(dsub(dmul(u, sth), dmul(dmul(v, sph), cth)), dmul(dmul(w, cph), cth));
    dual gamma = dasin(ddiv(hdot, V));
    dual outs[NY] = {V, alpha, beta, CL, CD, Cm, CY, Cl, Cn, gamma};
    memcpy(y, outs, sizeof outs);
}

static void values(const dual *a, int n, double *out)
{
    for (int i = 0; i < n; i++)
        out[i] = a[i].v;
}

/* Column-major blocks: dx (n x NX) from slots 0..7, dxd from 8..15, du from 16..19. */
static void blocks(const dual *a, int n, double *dx, double *dxd, double *du)
{
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < NX; j++) {
            dx[i + j * n] = a[i].d[j];
            dxd[i + j * n] = a[i].d[NX + j];
        }
        for (int k = 0; k < NU; k++)
            du[i + k * n] = a[i].d[2 * NX + k];
    }
}

static int nav_f(const double *x, const double *xd, const double *u, const double *p, double *f)
{
    dual fd[NX], yd[NY];
    evaluate(x, xd, u, p, fd, yd);
    values(fd, NX, f);
    return 0;
}

static int nav_jac(const double *x, const double *xd, const double *u, const double *p,
                   double *fx, double *fxd, double *fu)
{
    dual fd[NX], yd[NY];
    evaluate(x, xd, u, p, fd, yd);
    blocks(fd, NX, fx, fxd, fu);
    return 0;
}

static int nav_out(const double *x, const double *xd, const double *u, const double *p, double *y)
{
    dual fd[NX], yd[NY];
    evaluate(x, xd, u, p, fd, yd);
    values(yd, NY, y);
    return 0;
}

static int nav_out_jac(const double *x, const double *xd, const double *u, const double *p,
                       double *yx, double *yxd, double *yu)
{
    dual fd[NX], yd[NY];
    evaluate(x, xd, u, p, fd, yd);
    blocks(yd, NY, yx, yxd, yu);
    return 0;
}

static int nav_eval(const double *x, const double *xd, const double *u, const double *p,
                    double *f, double *fx, double *fxd, double *fu, double *y, double *yx,
                    double *yxd, double *yu)
{
    dual fd[NX], yd[NY];
    evaluate(x, xd, u, p, fd, yd);
    values(fd, NX, f);
    blocks(fd, NX, fx, fxd, fu);
    values(yd, NY, y);
    blocks(yd, NY, yx, yxd, yu);
    return 0;
}

static const char *const state_names[NX] = {"u", "v", "w", "p", "q", "r", "phi", "theta"};
static const char *const state_units[NX] = {"ft/s",  "ft/s",  "ft/s", "rad/s",
                                            "rad/s", "rad/s", "rad",  "rad"};
static const char *const input_names[NU] = {"thrust", "de", "da", "dr"};
static const char *const input_units[NU] = {"lbf", "rad", "rad", "rad"};
static const char *const output_names[NY] = {"V",  "alpha", "beta", "CL", "CD",
                                             "Cm", "CY",    "Cl",   "Cn", "gamma"};
static const char *const output_units[NY] = {"ft/s", "rad", "rad", "", "", "", "", "", "", "rad"};

/* point reference { u = 176, w = 0, theta = 0, thrust = rho*176^2/2*S*CD0 } */
static const aerolin_point_value reference_values[] = {
    {0, XU, 176.0}, {0, XW, 0.0}, {0, XTHETA, 0.0}, {1, UT, 0.002378 * 176.0 * 176.0 / 2 * 184 * 0.05}};
static const aerolin_point points[] = {{"reference", 4, reference_values}};

const aerolin_model trim_navion_replica = {
    .abi_version = AEROLIN_ABI_VERSION,
    .name = "navion_replica",
    .description = "models/navion.aero transcribed by hand (trim tests)",
    .generator = "hand-written",
    .model_file = "tests/trim/navion_replica.c",
    .model_sha256 = "",
    .nx = NX, .nu = NU, .ny = NY, .np = NP, .nderiv = 0, .npoints = 1,
    .state_names = state_names, .state_units = state_units,
    .input_names = input_names, .input_units = input_units,
    .output_names = output_names, .output_units = output_units,
    .param_names = param_names, .param_units = NULL,
    .param_defaults = param_defaults,
    .derivatives = NULL, .points = points,
    .f = nav_f, .jac = nav_jac, .out = nav_out, .out_jac = nav_out_jac, .eval = nav_eval};
