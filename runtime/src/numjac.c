/* numjac.c - numeric Jacobians of f and y by central differences with an error estimate per entry. */
#include "rt_internal.h"

#include <float.h>
#include <math.h>
#include <string.h>

static int first_nonfinite(const double *v, int n)
{
    for (int i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return i;
    return -1;
}

/* Evaluates f and y at the perturbed copies into slot k; on a non-finite value
 * names the element and the perturbation. */
static int eval_slot(aerolin_ws *ws, const double *p, int k, rt_colkind kind, int j, double value)
{
    int rc = rt_call_f(ws, ws->nj_x, ws->nj_xd, ws->nj_u, p, ws->nj_fev[k]);
    if (rc == AEROLIN_OK)
        rc = rt_call_out(ws, ws->nj_x, ws->nj_xd, ws->nj_u, p, ws->nj_yev[k]);
    if (rc != AEROLIN_OK)
        return rc;
    int bad_f = first_nonfinite(ws->nj_fev[k], ws->nx);
    int bad_y = first_nonfinite(ws->nj_yev[k], ws->ny);
    if (bad_f < 0 && bad_y < 0)
        return AEROLIN_OK;
    char ctx[192], col[128];
    if (kind == RT_COL_NONE)
        snprintf(ctx, sizeof ctx, "numeric Jacobian, unperturbed point");
    else {
        rt_colname(ws->m, kind, j, col, sizeof col);
        snprintf(ctx, sizeof ctx, "numeric Jacobian, %s perturbed to %.17g", col, value);
    }
    if (bad_f >= 0)
        return rt_scan(ws, "f", ws->nj_fev[k], RT_ROW_STATE, ws->nx, RT_COL_NONE, 1, ctx);
    return rt_scan(ws, "y", ws->nj_yev[k], RT_ROW_OUTPUT, ws->ny, RT_COL_NONE, 1, ctx);
}

static void track_magnitude(double *mag, const double *v, int n)
{
    for (int i = 0; i < n; i++)
        if (fabs(v[i]) > mag[i])
            mag[i] = fabs(v[i]);
}

/* Element i of one column from the evaluations ev[0..4] (base, +h, -h, +2h,
 * -2h): the central difference D1 and its error estimate |D1 - D2|. At a kink
 * (abs, min, max, if) the one-sided slopes D+ and D- differ by O(1) instead of
 * O(h f''); then any value between them is a valid derivative, so the error
 * estimate becomes |D+ - D-|, which covers that interval around D1. */
static void differences(double *const ev[5], int i, double d1, double d2, double hp, double hm,
                        double s, double *value, double *err)
{
    double D1 = (ev[1][i] - ev[2][i]) / d1;
    double D2 = (ev[3][i] - ev[4][i]) / d2;
    double Dp = (ev[1][i] - ev[0][i]) / hp, Dm = (ev[0][i] - ev[2][i]) / hm;
    double e = fabs(D1 - D2), jump = fabs(Dp - Dm);
    double size = fabs(Dp) > fabs(Dm) ? fabs(Dp) : fabs(Dm);
    double fsize = fabs(ev[0][i]) / s;
    if (fsize > size)
        size = fsize;
    if (jump > 1e-2 * size && jump > e)
        e = jump;
    *value = D1;
    *err = e;
}

/* One column j of the blocks for variable vector v (x, xd or u). */
static int column(aerolin_ws *ws, const double *p, double *v, rt_colkind kind, int j,
                  double scale, double *h_out, double *fblock, double *efblock, double *yblock,
                  double *eyblock)
{
    const double v0 = v[j];
    double h = cbrt(DBL_EPSILON) * rt_step_scale(v0, scale);
    h = (v0 + h) - v0; /* a step that is exactly representable at v0 */
    const double at[4] = {v0 + h, v0 - h, v0 + 2.0 * h, v0 - 2.0 * h};
    for (int k = 0; k < 4; k++) {
        v[j] = at[k];
        int rc = eval_slot(ws, p, k + 1, kind, j, at[k]);
        if (rc != AEROLIN_OK) {
            v[j] = v0;
            return rc;
        }
    }
    v[j] = v0;
    *h_out = h;
    const double d1 = at[0] - at[1], d2 = at[2] - at[3];
    int nx = ws->nx, ny = ws->ny;
    const double hp = at[0] - v0, hm = v0 - at[1], s = rt_step_scale(v0, scale);
    for (int i = 0; i < nx; i++)
        differences(ws->nj_fev, i, d1, d2, hp, hm, s, &fblock[i + j * nx], &efblock[i + j * nx]);
    for (int i = 0; i < ny; i++)
        differences(ws->nj_yev, i, d1, d2, hp, hm, s, &yblock[i + j * ny], &eyblock[i + j * ny]);
    for (int k = 1; k <= 4; k++) {
        track_magnitude(ws->nj_magf, ws->nj_fev[k], nx);
        track_magnitude(ws->nj_magy, ws->nj_yev[k], ny);
    }
    return AEROLIN_OK;
}

int aerolin_numeric_jacobians(aerolin_ws *ws, const double *x, const double *xd,
                              const double *u, const double *p, aerolin_numjac *out)
{
    if (!ws || !out)
        return ws ? rt_fail(ws, AEROLIN_ERR_ARGUMENT, "no result struct") : AEROLIN_ERR_ARGUMENT;
    if (!p)
        p = ws->m->param_defaults;
    int rc = rt_check_args(ws, x, u, p);
    if (rc != AEROLIN_OK)
        return rc;
    int nx = ws->nx, nu = ws->nu, ny = ws->ny;
    if (!xd)
        return rt_fail(ws, AEROLIN_ERR_ARGUMENT, "missing xd array");
    for (int i = 0; i < nx; i++)
        if (!isfinite(xd[i]))
            return rt_fail(ws, AEROLIN_ERR_VALUE, "der(%s) is not finite", ws->m->state_names[i]);
    memmove(ws->nj_x, x, sizeof(double) * (size_t)nx);
    memmove(ws->nj_xd, xd, sizeof(double) * (size_t)nx);
    if (nu)
        memmove(ws->nj_u, u, sizeof(double) * (size_t)nu);
    if ((rc = eval_slot(ws, p, 0, RT_COL_NONE, 0, 0.0)) != AEROLIN_OK)
        return rc;
    for (int i = 0; i < nx; i++)
        ws->nj_magf[i] = fabs(ws->nj_fev[0][i]);
    for (int i = 0; i < ny; i++)
        ws->nj_magy[i] = fabs(ws->nj_yev[0][i]);
    for (int j = 0; j < nx; j++)
        if ((rc = column(ws, p, ws->nj_x, RT_COL_STATE, j, ws->scale_x[j], &ws->nj_hx[j],
                         ws->nj_fx, ws->nj_efx, ws->nj_yx, ws->nj_eyx)) != AEROLIN_OK)
            return rc;
    for (int j = 0; j < nx; j++)
        if ((rc = column(ws, p, ws->nj_xd, RT_COL_XDOT, j, ws->scale_xd[j], &ws->nj_hxd[j],
                         ws->nj_fxd, ws->nj_efxd, ws->nj_yxd, ws->nj_eyxd)) != AEROLIN_OK)
            return rc;
    for (int j = 0; j < nu; j++)
        if ((rc = column(ws, p, ws->nj_u, RT_COL_INPUT, j, ws->scale_u[j], &ws->nj_hu[j],
                         ws->nj_fu, ws->nj_efu, ws->nj_yu, ws->nj_eyu)) != AEROLIN_OK)
            return rc;
    *out = (aerolin_numjac){
        .fx = ws->nj_fx, .fxd = ws->nj_fxd, .fu = ws->nj_fu,
        .yx = ws->nj_yx, .yxd = ws->nj_yxd, .yu = ws->nj_yu,
        .err_fx = ws->nj_efx, .err_fxd = ws->nj_efxd, .err_fu = ws->nj_efu,
        .err_yx = ws->nj_eyx, .err_yxd = ws->nj_eyxd, .err_yu = ws->nj_eyu,
        .magnitude_f = ws->nj_magf, .magnitude_y = ws->nj_magy,
        .step_x = ws->nj_hx, .step_xd = ws->nj_hxd, .step_u = ws->nj_hu};
    return AEROLIN_OK;
}
