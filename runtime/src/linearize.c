/* linearize.c - implicit xdot resolution by Newton and A, B, C, D by LU solves with I - df/dxdot. */
#include "rt_internal.h"

#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <string.h>

int rt_check_args(aerolin_ws *ws, const double *x, const double *u, const double *p)
{
    const aerolin_model *m = ws->m;
    if (!x || (ws->nu > 0 && !u) || (ws->np > 0 && !p))
        return rt_fail(ws, AEROLIN_ERR_ARGUMENT, "missing x, u or p array");
    for (int i = 0; i < ws->nx; i++)
        if (!isfinite(x[i]))
            return rt_fail(ws, AEROLIN_ERR_VALUE, "state %s is %s", m->state_names[i],
                           isnan(x[i]) ? "NaN" : "Inf");
    for (int i = 0; i < ws->nu; i++)
        if (!isfinite(u[i]))
            return rt_fail(ws, AEROLIN_ERR_VALUE, "input %s is %s", m->input_names[i],
                           isnan(u[i]) ? "NaN" : "Inf");
    for (int i = 0; i < ws->np; i++)
        if (!isfinite(p[i]))
            return rt_fail(ws, AEROLIN_ERR_VALUE, "parameter %s is %s", m->param_names[i],
                           isnan(p[i]) ? "NaN" : "Inf");
    return AEROLIN_OK;
}

int rt_factor_implicit(aerolin_ws *ws, const double *fxd, const char *context)
{
    int n = ws->nx;
    double anorm = 0.0;
    for (int j = 0; j < n; j++) {
        double colsum = 0.0;
        for (int i = 0; i < n; i++) {
            double v = (i == j ? 1.0 : 0.0) - fxd[i + j * n];
            ws->lu[i + j * n] = v;
            colsum += fabs(v);
        }
        if (colsum > anorm)
            anorm = colsum;
    }
    lapack_int info = LAPACKE_dgetrf_work(LAPACK_COL_MAJOR, n, n, ws->lu, n, ws->ipiv);
    if (info < 0)
        return rt_fail(ws, AEROLIN_ERR_LAPACK, "dgetrf: argument %d is illegal", (int)-info);
    if (info > 0)
        return rt_fail(ws, AEROLIN_SINGULAR,
                       "I - df/dxdot is singular (%s): zero pivot in column der(%s)", context,
                       ws->m->state_names[info - 1]);
    double rcond = 0.0;
    info = LAPACKE_dgecon_work(LAPACK_COL_MAJOR, '1', n, ws->lu, n, anorm, &rcond, ws->gecon_work,
                               ws->gecon_iwork);
    if (info < 0)
        return rt_fail(ws, AEROLIN_ERR_LAPACK, "dgecon: argument %d is illegal", (int)-info);
    if (!(rcond >= n * DBL_EPSILON))
        return rt_fail(ws, AEROLIN_SINGULAR,
                       "I - df/dxdot is numerically singular (%s): reciprocal condition number %.3g",
                       context, rcond);
    return AEROLIN_OK;
}

static int solve_factored(aerolin_ws *ws, double *rhs, int nrhs)
{
    if (nrhs == 0)
        return AEROLIN_OK;
    lapack_int info = LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', ws->nx, nrhs, ws->lu, ws->nx,
                                          ws->ipiv, rhs, ws->nx);
    if (info < 0)
        return rt_fail(ws, AEROLIN_ERR_LAPACK, "dgetrs: argument %d is illegal", (int)-info);
    return AEROLIN_OK;
}

static double max_abs(const double *v, int n)
{
    double m = 0.0;
    for (int i = 0; i < n; i++)
        if (fabs(v[i]) > m)
            m = fabs(v[i]);
    return m;
}

int aerolin_resolve_xd(aerolin_ws *ws, const double *x, const double *u, const double *p,
                       double *xd)
{
    if (!ws)
        return AEROLIN_ERR_ARGUMENT;
    if (!p)
        p = ws->m->param_defaults;
    int rc = rt_check_args(ws, x, u, p);
    if (rc != AEROLIN_OK)
        return rc;
    if (!xd)
        return rt_fail(ws, AEROLIN_ERR_ARGUMENT, "missing xd array");
    int n = ws->nx;
    for (int i = 0; i < n; i++)
        if (!isfinite(xd[i]))
            return rt_fail(ws, AEROLIN_ERR_VALUE, "initial guess der(%s) is not finite",
                           ws->m->state_names[i]);
    if (ws->explicit_model) {
        /* f does not read xd: one evaluation is the exact answer. */
        if ((rc = rt_call_f(ws, x, xd, u, p, ws->nw_f)) != AEROLIN_OK ||
            (rc = rt_scan(ws, "f", ws->nw_f, RT_ROW_STATE, n, RT_COL_NONE, 1, "evaluating f")) !=
                AEROLIN_OK)
            return rc;
        memcpy(xd, ws->nw_f, sizeof(double) * (size_t)n);
        ws->nw_iterations = 1;
        return AEROLIN_OK;
    }
    double previous = HUGE_VAL, step = HUGE_VAL;
    for (int it = 1; it <= RT_NEWTON_MAX_ITER; it++) {
        if ((rc = rt_call_f(ws, x, xd, u, p, ws->nw_f)) != AEROLIN_OK ||
            (rc = rt_scan(ws, "f", ws->nw_f, RT_ROW_STATE, n, RT_COL_NONE, 1, "evaluating f")) !=
                AEROLIN_OK ||
            (rc = rt_call_jac(ws, x, xd, u, p, ws->nw_fx, ws->nw_fxd, ws->nw_fu)) != AEROLIN_OK ||
            (rc = rt_scan(ws, "fxd", ws->nw_fxd, RT_ROW_STATE, n, RT_COL_XDOT, n,
                          "evaluating jac")) != AEROLIN_OK ||
            (rc = rt_factor_implicit(ws, ws->nw_fxd, "resolving xdot")) != AEROLIN_OK)
            return rc;
        /* (I - fxd) dxd = -(xd - f) */
        for (int i = 0; i < n; i++)
            ws->nw_step[i] = ws->nw_f[i] - xd[i];
        if ((rc = solve_factored(ws, ws->nw_step, 1)) != AEROLIN_OK)
            return rc;
        for (int i = 0; i < n; i++)
            xd[i] += ws->nw_step[i];
        if ((rc = rt_scan(ws, "xdot", xd, RT_ROW_STATE, n, RT_COL_NONE, 1,
                          "Newton iterate diverged")) != AEROLIN_OK)
            return rc;
        step = max_abs(ws->nw_step, n);
        double scale = max_abs(xd, n);
        if (scale < 1.0)
            scale = 1.0;
        ws->nw_iterations = it;
        if (step <= 4.0 * DBL_EPSILON * scale)
            return AEROLIN_OK;
        if (it > 1 && step > 0.5 * previous && step <= 1e-9 * scale)
            return AEROLIN_OK; /* at the rounding floor: more steps only add noise */
        previous = step;
    }
    return rt_fail(ws, AEROLIN_NOT_CONVERGED,
                   "implicit xdot did not converge in %d Newton iterations (last step %.3g)",
                   RT_NEWTON_MAX_ITER, step);
}

static int eval_all(aerolin_ws *ws)
{
    const aerolin_model *m = ws->m;
    const double *x = ws->lin_x, *xd = ws->lin_xd, *u = ws->lin_u, *p = ws->lin_p;
    int rc;
    if (m->eval) {
        rc = m->eval(x, xd, u, p, ws->lin_f, ws->lin_fx, ws->lin_fxd, ws->lin_fu, ws->lin_y,
                     ws->lin_yx, ws->lin_yxd, ws->lin_yu);
        if (rc != 0)
            return rt_fail(ws, AEROLIN_MODEL_FAILED, "model %s: eval returned %d", m->name, rc);
    } else if ((rc = rt_call_f(ws, x, xd, u, p, ws->lin_f)) != AEROLIN_OK ||
               (rc = rt_call_jac(ws, x, xd, u, p, ws->lin_fx, ws->lin_fxd, ws->lin_fu)) !=
                   AEROLIN_OK ||
               (rc = rt_call_out(ws, x, xd, u, p, ws->lin_y)) != AEROLIN_OK ||
               (rc = rt_call_out_jac(ws, x, xd, u, p, ws->lin_yx, ws->lin_yxd, ws->lin_yu)) !=
                   AEROLIN_OK)
        return rc;
    int nx = ws->nx, nu = ws->nu, ny = ws->ny;
    const char *ctx = "at the resolved point";
    if ((rc = rt_scan(ws, "f", ws->lin_f, RT_ROW_STATE, nx, RT_COL_NONE, 1, ctx)) ||
        (rc = rt_scan(ws, "fx", ws->lin_fx, RT_ROW_STATE, nx, RT_COL_STATE, nx, ctx)) ||
        (rc = rt_scan(ws, "fxd", ws->lin_fxd, RT_ROW_STATE, nx, RT_COL_XDOT, nx, ctx)) ||
        (rc = rt_scan(ws, "fu", ws->lin_fu, RT_ROW_STATE, nx, RT_COL_INPUT, nu, ctx)))
        return rc;
    if (ny > 0 &&
        ((rc = rt_scan(ws, "y", ws->lin_y, RT_ROW_OUTPUT, ny, RT_COL_NONE, 1, ctx)) ||
         (rc = rt_scan(ws, "yx", ws->lin_yx, RT_ROW_OUTPUT, ny, RT_COL_STATE, nx, ctx)) ||
         (rc = rt_scan(ws, "yxd", ws->lin_yxd, RT_ROW_OUTPUT, ny, RT_COL_XDOT, nx, ctx)) ||
         (rc = rt_scan(ws, "yu", ws->lin_yu, RT_ROW_OUTPUT, ny, RT_COL_INPUT, nu, ctx))))
        return rc;
    return AEROLIN_OK;
}

/* out = base + yxd * M  (ny x ncol), all column-major. */
static void output_matrix(int ny, int nx, int ncol, const double *base, const double *yxd,
                          const double *M, double *out)
{
    for (int j = 0; j < ncol; j++)
        for (int i = 0; i < ny; i++) {
            double s = base[i + j * ny];
            for (int k = 0; k < nx; k++)
                s += yxd[i + k * ny] * M[k + j * nx];
            out[i + j * ny] = s;
        }
}

int aerolin_linearize_at(aerolin_ws *ws, const double *x, const double *u, const double *p,
                         aerolin_linear *out)
{
    if (!ws || !out)
        return ws ? rt_fail(ws, AEROLIN_ERR_ARGUMENT, "no result struct") : AEROLIN_ERR_ARGUMENT;
    int nx = ws->nx, nu = ws->nu, ny = ws->ny, rc;
    if (!p)
        p = ws->m->param_defaults;
    if ((rc = rt_check_args(ws, x, u, p)) != AEROLIN_OK)
        return rc;
    memmove(ws->lin_x, x, sizeof(double) * (size_t)nx);
    if (nu)
        memmove(ws->lin_u, u, sizeof(double) * (size_t)nu);
    if (ws->np)
        memmove(ws->lin_p, p, sizeof(double) * (size_t)ws->np);
    memset(ws->lin_xd, 0, sizeof(double) * (size_t)nx);
    if ((rc = aerolin_resolve_xd(ws, ws->lin_x, ws->lin_u, ws->lin_p, ws->lin_xd)) != AEROLIN_OK ||
        (rc = eval_all(ws)) != AEROLIN_OK)
        return rc;
    memcpy(ws->lin_A, ws->lin_fx, sizeof(double) * (size_t)(nx * nx));
    memcpy(ws->lin_B, ws->lin_fu, sizeof(double) * (size_t)(nx * nu));
    /* E = I - fxd; with fxd structurally zero E = I, and A = fx, B = fu as they are. */
    if (!ws->explicit_model &&
        ((rc = rt_factor_implicit(ws, ws->lin_fxd, "at the resolved point")) != AEROLIN_OK ||
         (rc = solve_factored(ws, ws->lin_A, nx)) != AEROLIN_OK ||
         (rc = solve_factored(ws, ws->lin_B, nu)) != AEROLIN_OK))
        return rc;
    output_matrix(ny, nx, nx, ws->lin_yx, ws->lin_yxd, ws->lin_A, ws->lin_C);
    output_matrix(ny, nx, nu, ws->lin_yu, ws->lin_yxd, ws->lin_B, ws->lin_D);
    const char *ctx = "after solving with I - df/dxdot";
    if ((rc = rt_scan(ws, "A", ws->lin_A, RT_ROW_STATE, nx, RT_COL_STATE, nx, ctx)) ||
        (rc = rt_scan(ws, "B", ws->lin_B, RT_ROW_STATE, nx, RT_COL_INPUT, nu, ctx)) ||
        (ny && (rc = rt_scan(ws, "C", ws->lin_C, RT_ROW_OUTPUT, ny, RT_COL_STATE, nx, ctx))) ||
        (ny && (rc = rt_scan(ws, "D", ws->lin_D, RT_ROW_OUTPUT, ny, RT_COL_INPUT, nu, ctx))))
        return rc;
    const double *blocks[3] = {ws->lin_fx, ws->lin_fxd, ws->lin_fu};
    for (int k = 0; k < ws->nd; k++) {
        const aerolin_derivative *d = &ws->m->derivatives[k];
        ws->lin_deriv[k] = blocks[d->block][d->row + d->col * nx];
    }
    double residual = 0.0;
    for (int i = 0; i < nx; i++) {
        double r = fabs(ws->lin_xd[i] - ws->lin_f[i]);
        if (r > residual)
            residual = r;
    }
    *out = (aerolin_linear){
        .model = ws->m, .nx = nx, .nu = nu, .ny = ny, .np = ws->np, .nderiv = ws->nd,
        .x = ws->lin_x, .u = ws->lin_u, .p = ws->lin_p, .xd = ws->lin_xd, .f = ws->lin_f,
        .y = ws->lin_y, .A = ws->lin_A, .B = ws->lin_B, .C = ws->lin_C, .D = ws->lin_D,
        .fx = ws->lin_fx, .fxd = ws->lin_fxd, .fu = ws->lin_fu, .yx = ws->lin_yx,
        .yxd = ws->lin_yxd, .yu = ws->lin_yu, .deriv = ws->lin_deriv, .residual = residual,
        .iterations = ws->nw_iterations};
    return AEROLIN_OK;
}

int aerolin_linearize(aerolin_ws *ws, aerolin_linear *out)
{
    if (!ws)
        return AEROLIN_ERR_ARGUMENT;
    return aerolin_linearize_at(ws, ws->x, ws->u, ws->p, out);
}

int aerolin_linear_derivative(const aerolin_linear *lin, const char *name, double *value)
{
    if (!lin || !name)
        return AEROLIN_ERR_ARGUMENT;
    int k = aerolin_derivative_find(lin->model, name);
    if (k < 0)
        return AEROLIN_ERR_UNKNOWN;
    if (value)
        *value = lin->deriv[k];
    return AEROLIN_OK;
}
