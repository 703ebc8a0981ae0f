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

/* Solves A^T x = b in place from dgetrf's factors (A = P L U: U^T, then L^T, then P). */
static void lu_solve_transposed(int n, const double *lu, const int *ipiv, double *b)
{
    for (int k = 0; k < n; k++) {
        for (int i = 0; i < k; i++)
            b[k] -= lu[i + k * n] * b[i];
        b[k] /= lu[k + k * n];
    }
    for (int k = n - 1; k >= 0; k--)
        for (int i = k + 1; i < n; i++)
            b[k] -= lu[i + k * n] * b[i];
    for (int i = n - 1; i >= 0; i--) {
        int k = ipiv[i] - 1;
        double tmp = b[i];
        b[i] = b[k];
        b[k] = tmp;
    }
}

static double norm1(const double *v, int n)
{
    double s = 0.0;
    for (int i = 0; i < n; i++)
        s += fabs(v[i]);
    return s;
}

/* ||A^-1||_1 estimated from below as dgecon does (Hager's method with Higham's refinements,
 * dlacn2), with plain triangular solves: x and y are n long. */
static double inverse_norm_estimate(int n, const double *lu, const int *ipiv, double *x,
                                    double *y)
{
    for (int i = 0; i < n; i++)
        y[i] = 1.0 / n;
    rt_lu_solve(n, lu, ipiv, y);
    double est = norm1(y, n);
    for (int iter = 0; iter < 5 && n > 1; iter++) {
        for (int i = 0; i < n; i++)
            x[i] = y[i] >= 0.0 ? 1.0 : -1.0;
        lu_solve_transposed(n, lu, ipiv, x); /* z = A^-T sign(y) */
        int j = 0;
        for (int i = 1; i < n; i++)
            j = fabs(x[i]) > fabs(x[j]) ? i : j;
        for (int i = 0; i < n; i++)
            y[i] = i == j ? 1.0 : 0.0;
        rt_lu_solve(n, lu, ipiv, y); /* column j of A^-1 */
        double e = norm1(y, n);
        if (!(e > est))
            break;
        est = e;
    }
    /* Higham's alternating vector guards against the method's worst cases */
    for (int i = 0; i < n; i++)
        y[i] = (i % 2 ? -1.0 : 1.0) * (1.0 + (n > 1 ? (double)i / (n - 1) : 0.0));
    rt_lu_solve(n, lu, ipiv, y);
    double alt = 2.0 * norm1(y, n) / (3.0 * n);
    return alt > est ? alt : est;
}

double rt_lu_rcond(int n, const double *lu, const int *ipiv, double anorm, double *work,
                   int *iwork)
{
    if (n > RT_SMALL_RCOND_MAX) {
        double rcond = 0.0;
        return LAPACKE_dgecon_work(LAPACK_COL_MAJOR, '1', n, lu, n, anorm, &rcond, work,
                                   iwork) != 0
                   ? -1.0
                   : rcond;
    }
    if (!(anorm > 0.0))
        return 0.0;
    double inverse_norm = inverse_norm_estimate(n, lu, ipiv, work, work + n);
    return isfinite(inverse_norm) && inverse_norm > 0.0 ? 1.0 / (anorm * inverse_norm) : 0.0;
}

int rt_lu_factor(int n, double *a, int *ipiv)
{
    for (int k = 0; k < n; k++) {
        int p = k;
        for (int i = k + 1; i < n; i++)
            p = fabs(a[i + k * n]) > fabs(a[p + k * n]) ? i : p;
        ipiv[k] = p + 1;
        if (a[p + k * n] == 0.0)
            return k + 1;
        if (p != k)
            for (int j = 0; j < n; j++) {
                double tmp = a[k + j * n];
                a[k + j * n] = a[p + j * n];
                a[p + j * n] = tmp;
            }
        double pivot = a[k + k * n];
        for (int i = k + 1; i < n; i++)
            a[i + k * n] /= pivot;
        for (int j = k + 1; j < n; j++) {
            double akj = a[k + j * n];
            for (int i = k + 1; i < n; i++)
                a[i + j * n] -= a[i + k * n] * akj;
        }
    }
    return 0;
}

int rt_factor_implicit(aerolin_ws *ws, const double *fxd, const char *context)
{
    int n = ws->nx;
    double anorm = 0.0, fnorm = 0.0;
    ws->lu_ok = 0;
    for (int j = 0; j < n; j++) {
        double colsum = 0.0, fcolsum = 0.0;
        for (int i = 0; i < n; i++) {
            double v = (i == j ? 1.0 : 0.0) - fxd[i + j * n];
            ws->lu[i + j * n] = v;
            colsum += fabs(v);
            fcolsum += fabs(fxd[i + j * n]);
        }
        anorm = colsum > anorm ? colsum : anorm;
        fnorm = fcolsum > fnorm ? fcolsum : fnorm;
    }
    lapack_int info = n <= RT_SMALL_RCOND_MAX
                          ? rt_lu_factor(n, ws->lu, ws->ipiv)
                          : LAPACKE_dgetrf_work(LAPACK_COL_MAJOR, n, n, ws->lu, n, ws->ipiv);
    if (info < 0)
        return rt_fail(ws, AEROLIN_ERR_LAPACK, "dgetrf: argument %d is illegal", (int)-info);
    if (info > 0)
        return rt_fail(ws, AEROLIN_SINGULAR,
                       "I - df/dxdot is singular (%s): zero pivot in column der(%s)", context,
                       ws->m->state_names[info - 1]);
    /* ||fxd||_1 < 1/2 bounds ||(I - fxd)^-1||_1 by 2 (Neumann series), so the reciprocal
     * condition number is at least 1/3: no estimate needed (the usual case, small der() terms) */
    double rcond = fnorm < 0.5 ? 1.0 / 3.0
                               : rt_lu_rcond(n, ws->lu, ws->ipiv, anorm, ws->gecon_work,
                                             ws->gecon_iwork);
    if (rcond < 0.0)
        return rt_fail(ws, AEROLIN_ERR_LAPACK, "dgecon failed");
    if (!(rcond >= n * DBL_EPSILON))
        return rt_fail(ws, AEROLIN_SINGULAR,
                       "I - df/dxdot is numerically singular (%s): reciprocal condition number %.3g",
                       context, rcond);
    if (fxd != ws->nw_fxd)
        memcpy(ws->nw_fxd, fxd, sizeof(double) * (size_t)(n * n));
    ws->lu_ok = 1;
    return AEROLIN_OK;
}

void rt_lu_solve(int n, const double *lu, const int *ipiv, double *b)
{
    for (int i = 0; i < n; i++) {
        int k = ipiv[i] - 1;
        double tmp = b[i];
        b[i] = b[k];
        b[k] = tmp;
    }
    for (int k = 0; k < n; k++)
        for (int i = k + 1; i < n; i++)
            b[i] -= lu[i + k * n] * b[k];
    for (int k = n - 1; k >= 0; k--) {
        b[k] /= lu[k + k * n];
        for (int i = 0; i < k; i++)
            b[i] -= lu[i + k * n] * b[k];
    }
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

/* All n values finite: the cheap test before rt_scan, which finds and names the culprit. */
static int all_finite(const double *v, int n)
{
    double acc = 0.0;
    for (int i = 0; i < n; i++)
        acc += v[i] - v[i]; /* NaN for a NaN or an infinity, else 0 */
    return acc == 0.0;
}

#define SCAN(ws, block, v, rk, rows, ck, cols, ctx)                                           \
    (all_finite((v), (rows) * ((ck) == RT_COL_NONE ? 1 : (cols)))                             \
         ? AEROLIN_OK                                                                         \
         : rt_scan((ws), (block), (v), (rk), (rows), (ck), (cols), (ctx)))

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
    ws->nw_jacobians = 0;
    if (ws->explicit_model) {
        /* f does not read xd: one evaluation is the exact answer. */
        if ((rc = rt_call_f(ws, x, xd, u, p, ws->nw_f)) != AEROLIN_OK ||
            (rc = SCAN(ws, "f", ws->nw_f, RT_ROW_STATE, n, RT_COL_NONE, 1, "evaluating f")) !=
                AEROLIN_OK)
            return rc;
        memcpy(xd, ws->nw_f, sizeof(double) * (size_t)n);
        ws->nw_iterations = 1;
        return AEROLIN_OK;
    }
    /* Newton on xd - f(x, xd, u, p) = 0 with the iteration matrix I - fxd kept while the
     * steps contract tenfold: a model linear in xd needs one factorisation. Each call starts
     * with a Jacobian of its own, so that the result is a function of the arguments alone
     * (never of what the workspace computed before). */
    double previous = HUGE_VAL, step = HUGE_VAL;
    int fresh = 1;
    for (int it = 1; it <= RT_NEWTON_MAX_ITER; it++) {
        ws->nw_iterations = it;
        if ((rc = rt_call_f(ws, x, xd, u, p, ws->nw_f)) != AEROLIN_OK ||
            (rc = SCAN(ws, "f", ws->nw_f, RT_ROW_STATE, n, RT_COL_NONE, 1, "evaluating f")) !=
                AEROLIN_OK)
            return rc;
        if (fresh) {
            ws->nw_jacobians++;
            if ((rc = rt_call_jac(ws, x, xd, u, p, ws->nw_fx, ws->nw_fxd, ws->nw_fu)) !=
                    AEROLIN_OK ||
                (rc = SCAN(ws, "fxd", ws->nw_fxd, RT_ROW_STATE, n, RT_COL_XDOT, n,
                           "evaluating jac")) != AEROLIN_OK ||
                (rc = rt_factor_implicit(ws, ws->nw_fxd, "resolving xdot")) != AEROLIN_OK)
                return rc;
            fresh = 0;
        }
        /* (I - fxd) dxd = -(xd - f) */
        for (int i = 0; i < n; i++)
            ws->nw_step[i] = ws->nw_f[i] - xd[i];
        rt_lu_solve(n, ws->lu, ws->ipiv, ws->nw_step);
        for (int i = 0; i < n; i++)
            xd[i] += ws->nw_step[i];
        if ((rc = SCAN(ws, "xdot", xd, RT_ROW_STATE, n, RT_COL_NONE, 1,
                       "Newton iterate diverged")) != AEROLIN_OK)
            return rc;
        step = max_abs(ws->nw_step, n);
        double scale = max_abs(xd, n);
        if (scale < 1.0)
            scale = 1.0;
        if (step <= 4.0 * DBL_EPSILON * scale)
            return AEROLIN_OK;
        /* not contracting tenfold: a Jacobian at this iterate, unless that was one already
         * and the steps are at the rounding floor, where more steps only add noise */
        fresh = step > 0.1 * previous;
        if (step > 0.5 * previous && step <= 1e-9 * scale)
            return AEROLIN_OK;
        previous = step;
    }
    return rt_fail(ws, AEROLIN_NOT_CONVERGED,
                   "implicit xdot did not converge in %d Newton iterations (last step %.3g)",
                   RT_NEWTON_MAX_ITER, step);
}

/* Everything at the resolved point. An explicit model's f there is the one resolve_xd
 * evaluated (f does not read xd), in ws->nw_f. */
static int eval_all(aerolin_ws *ws)
{
    const aerolin_model *m = ws->m;
    const double *x = ws->lin_x, *xd = ws->lin_xd, *u = ws->lin_u, *p = ws->lin_p;
    int rc;
    if (ws->explicit_model && !m->eval) {
        memcpy(ws->lin_f, ws->nw_f, sizeof(double) * (size_t)ws->nx);
        if ((rc = rt_call_jac(ws, x, xd, u, p, ws->lin_fx, ws->lin_fxd, ws->lin_fu)) !=
                AEROLIN_OK ||
            (rc = rt_call_out(ws, x, xd, u, p, ws->lin_y)) != AEROLIN_OK ||
            (rc = rt_call_out_jac(ws, x, xd, u, p, ws->lin_yx, ws->lin_yxd, ws->lin_yu)) !=
                AEROLIN_OK)
            return rc;
    } else if (m->eval) {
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
    if ((rc = SCAN(ws, "f", ws->lin_f, RT_ROW_STATE, nx, RT_COL_NONE, 1, ctx)) ||
        (rc = SCAN(ws, "fx", ws->lin_fx, RT_ROW_STATE, nx, RT_COL_STATE, nx, ctx)) ||
        (rc = SCAN(ws, "fxd", ws->lin_fxd, RT_ROW_STATE, nx, RT_COL_XDOT, nx, ctx)) ||
        (rc = SCAN(ws, "fu", ws->lin_fu, RT_ROW_STATE, nx, RT_COL_INPUT, nu, ctx)))
        return rc;
    if (ny > 0 &&
        ((rc = SCAN(ws, "y", ws->lin_y, RT_ROW_OUTPUT, ny, RT_COL_NONE, 1, ctx)) ||
         (rc = SCAN(ws, "yx", ws->lin_yx, RT_ROW_OUTPUT, ny, RT_COL_STATE, nx, ctx)) ||
         (rc = SCAN(ws, "yxd", ws->lin_yxd, RT_ROW_OUTPUT, ny, RT_COL_XDOT, nx, ctx)) ||
         (rc = SCAN(ws, "yu", ws->lin_yu, RT_ROW_OUTPUT, ny, RT_COL_INPUT, nu, ctx))))
        return rc;
    return AEROLIN_OK;
}

/* out = base + yxd * M  (ny x ncol), all column-major. The columns of yxd that are zero (every
 * one, when no output reads a der()) add nothing: they are skipped (cols lists the others). */
static void output_matrix(int ny, int nx, int ncol, const double *base, const double *yxd,
                          const int *cols, int ncols, const double *M, double *out)
{
    for (int j = 0; j < ncol; j++)
        for (int i = 0; i < ny; i++) {
            double s = base[i + j * ny];
            for (int c = 0; c < ncols; c++) {
                int k = cols[c];
                s += yxd[i + k * ny] * M[k + j * nx];
            }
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
    if ((rc = aerolin_resolve_xd(ws, ws->lin_x, ws->lin_u, ws->lin_p, ws->lin_xd)) !=
            AEROLIN_OK ||
        (rc = eval_all(ws)) != AEROLIN_OK)
        return rc;
    memcpy(ws->lin_A, ws->lin_fx, sizeof(double) * (size_t)(nx * nx));
    memcpy(ws->lin_B, ws->lin_fu, sizeof(double) * (size_t)(nx * nu));
    /* E = I - fxd; with fxd structurally zero E = I, and A = fx, B = fu as they are. The
     * factors resolve_xd left are E's when its fxd is this one (a model linear in xd). */
    int lu_valid =
        ws->lu_ok && memcmp(ws->nw_fxd, ws->lin_fxd, sizeof(double) * (size_t)(nx * nx)) == 0;
    if (!ws->explicit_model &&
        ((!lu_valid &&
          (rc = rt_factor_implicit(ws, ws->lin_fxd, "at the resolved point")) != AEROLIN_OK) ||
         (rc = solve_factored(ws, ws->lin_A, nx)) != AEROLIN_OK ||
         (rc = solve_factored(ws, ws->lin_B, nu)) != AEROLIN_OK))
        return rc;
    int *cols = ws->gecon_iwork, ncols = 0; /* free scratch here: the columns to use */
    for (int k = 0; k < nx; k++) {
        int zero = 1;
        for (int i = 0; i < ny && zero; i++)
            zero = ws->lin_yxd[i + k * ny] == 0.0;
        if (!zero)
            cols[ncols++] = k;
    }
    output_matrix(ny, nx, nx, ws->lin_yx, ws->lin_yxd, cols, ncols, ws->lin_A, ws->lin_C);
    output_matrix(ny, nx, nu, ws->lin_yu, ws->lin_yxd, cols, ncols, ws->lin_B, ws->lin_D);
    const char *ctx = "after solving with I - df/dxdot";
    if ((rc = SCAN(ws, "A", ws->lin_A, RT_ROW_STATE, nx, RT_COL_STATE, nx, ctx)) ||
        (rc = SCAN(ws, "B", ws->lin_B, RT_ROW_STATE, nx, RT_COL_INPUT, nu, ctx)) ||
        (ny && (rc = SCAN(ws, "C", ws->lin_C, RT_ROW_OUTPUT, ny, RT_COL_STATE, nx, ctx))) ||
        (ny && (rc = SCAN(ws, "D", ws->lin_D, RT_ROW_OUTPUT, ny, RT_COL_INPUT, nu, ctx))))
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
