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
    for (int i = 0; i < nx; i++) {
        double D1 = (ws->nj_fev[1][i] - ws->nj_fev[2][i]) / d1;
        double D2 = (ws->nj_fev[3][i] - ws->nj_fev[4][i]) / d2;
        fblock[i + j * nx] = D1;
        efblock[i + j * nx] = fabs(D1 - D2);
    }
    for (int i = 0; i < ny; i++) {
        double D1 = (ws->nj_yev[1][i] - ws->nj_yev[2][i]) / d1;
        double D2 = (ws->nj_yev[3][i] - ws->nj_yev[4][i]) / d2;
        yblock[i + j * ny] = D1;
        eyblock[i + j * ny] = fabs(D1 - D2);
    }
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
