/* trim_solve.c - the damped Newton / Levenberg-Marquardt solver of a trim problem (aerolin_trim_solve). */
#include "trim_internal.h"

#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <string.h>

#define LAMBDA_START 1e-3  /* first Marquardt damping after a rejected Newton step */
#define LAMBDA_MAX 1e16    /* beyond this the step is nil: no decrease is possible */
#define LAMBDA_NEWTON 1e-10 /* below this, back to pure Newton steps */
#define SINGULAR_RCOND 1e-10

void aerolin_trim_options_init(aerolin_trim_options *o)
{
    o->max_iterations = 100;
    o->tolerance = 1e-10;
    o->log = NULL;
}

static double clamp(double v, double lo, double hi) { return v < lo ? lo : v > hi ? hi : v; }

/* Half the sum of the squared scaled residuals, which every accepted step lowers. */
static double merit(const aerolin_trim *t, const double *r)
{
    double phi = 0.0;
    for (int i = 0; i < t->neq; i++) {
        double s = r[i] / t->escale[i];
        phi += s * s;
    }
    return 0.5 * phi;
}

/* Js = S^-1 J D, rs = S^-1 r, grad = Js' rs. */
static void scale_system(aerolin_trim *t)
{
    int n = t->neq;
    for (int i = 0; i < n; i++)
        t->rs[i] = t->r[i] / t->escale[i];
    for (int j = 0; j < n; j++) {
        double g = 0.0;
        for (int i = 0; i < n; i++) {
            double v = t->J[i + j * n] * t->fscale[j] / t->escale[i];
            t->Js[i + j * n] = v;
            g += v * t->rs[i];
        }
        t->grad[j] = g;
    }
}

/* Newton step on the scaled system: 0 and t->step, or 1 if (numerically) singular. */
static int newton_step(aerolin_trim *t)
{
    int n = t->neq;
    double anorm = 0.0;
    for (int j = 0; j < n; j++) {
        double col = 0.0;
        for (int i = 0; i < n; i++)
            col += fabs(t->Js[i + j * n]);
        anorm = col > anorm ? col : anorm;
    }
    memcpy(t->lu, t->Js, sizeof(double) * (size_t)(n * n));
    if (LAPACKE_dgetrf_work(LAPACK_COL_MAJOR, n, n, t->lu, n, t->ipiv) != 0)
        return 1;
    double rcond = 0.0;
    if (LAPACKE_dgecon_work(LAPACK_COL_MAJOR, '1', n, t->lu, n, anorm, &rcond, t->gecon_work,
                            t->iwork) != 0 ||
        !(rcond >= n * DBL_EPSILON))
        return 1;
    for (int i = 0; i < n; i++)
        t->step[i] = -t->rs[i];
    LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', n, 1, t->lu, n, t->ipiv, t->step, n);
    return 0;
}

/* Levenberg-Marquardt step (J'J + lambda diag(J'J)) dz = -J'r with the active
 * (bound-held) variables removed: 0 and t->step, or 1 if Cholesky fails. */
static int lm_step(aerolin_trim *t, double lambda)
{
    int n = t->neq;
    double dmax = 0.0;
    for (int j = 0; j < n; j++)
        for (int k = 0; k <= j; k++) {
            double s = 0.0;
            for (int i = 0; i < n; i++)
                s += t->Js[i + j * n] * t->Js[i + k * n];
            t->M[j + k * n] = t->M[k + j * n] = s;
            if (j == k && s > dmax)
                dmax = s;
        }
    double floor = dmax > 0.0 ? 1e-12 * dmax : 1.0;
    for (int j = 0; j < n; j++) {
        double d = t->M[j + j * n];
        t->M[j + j * n] = d + lambda * (d > floor ? d : floor);
        t->step[j] = -t->grad[j];
        if (t->active[j]) {
            for (int k = 0; k < n; k++)
                t->M[j + k * n] = t->M[k + j * n] = 0.0;
            t->M[j + j * n] = 1.0;
            t->step[j] = 0.0;
        }
    }
    if (LAPACKE_dpotrf_work(LAPACK_COL_MAJOR, 'L', n, t->M, n) != 0)
        return 1;
    LAPACKE_dpotrs_work(LAPACK_COL_MAJOR, 'L', n, 1, t->M, n, t->step, n);
    for (int j = 0; j < n; j++)
        if (!isfinite(t->step[j]))
            return 1;
    return 0;
}

static void list_names(char *buf, size_t size, const char *const *names, int n)
{
    buf[0] = '\0';
    for (int k = 0; k < n; k++) {
        size_t len = strlen(buf);
        snprintf(buf + len, size - len, "%s%s", k ? ", " : "", names[k]);
    }
}

typedef struct solver {
    aerolin_linear lin; /* of the last evaluated point (overwritten by trials) */
    double phi, tol;
    int iterations, evaluations, eval_status;
} solver;

/* The initial guess (clamped into the bounds), variable scales, the first
 * evaluation and the equation scales. */
static int start(aerolin_trim *t, solver *sv, aerolin_trim_report *out)
{
    int n = t->nfree, rc;
    rt_trim_set_tolerances(t);
    rt_trim_copy_ws_point(t);
    for (int j = 0; j < n; j++) {
        const double *src = t->fkind[j] == AEROLIN_KIND_STATE   ? t->x
                            : t->fkind[j] == AEROLIN_KIND_INPUT ? t->u
                                                                : t->p;
        double v = src[t->findex[j]], a = fabs(v);
        t->finit[j] = isfinite(v) ? v : 0.0;
        t->fval[j] = clamp(t->finit[j], t->flo[j], t->fhi[j]);
        t->fat[j] = t->active[j] = 0;
        t->fscale[j] = t->fscale_user[j] > 0.0               ? t->fscale_user[j]
                       : t->fkind[j] == AEROLIN_KIND_PARAM ? (a > 0.0 ? a : 1.0)
                                                           : (a > 1.0 ? a : 1.0);
        if (!isfinite(v)) {
            rt_trim_fill_report(t, AEROLIN_ERR_VALUE, 0, 0, 0, HUGE_VAL, out);
            return rt_trim_fail(t, AEROLIN_ERR_VALUE, "trim: initial value of %s is not finite",
                                t->fname[j]);
        }
    }
    if (n == 0 || t->neq != n) {
        char fl[RT_MESSAGE_SIZE / 2], el[RT_MESSAGE_SIZE / 2];
        list_names(fl, sizeof fl, t->fname, n);
        list_names(el, sizeof el, t->ename, t->neq);
        rc = rt_trim_fail(t, AEROLIN_ERR_TRIM_SHAPE,
                          "trim: %d equation%s (%s) but %d free variable%s (%s): a trim needs as "
                          "many of each",
                          t->neq, t->neq == 1 ? "" : "s", el, n, n == 1 ? "" : "s", fl);
        rt_trim_fill_report(t, rc, 0, 0, 0, HUGE_VAL, out);
        return rc;
    }
    sv->evaluations = 1;
    if ((rc = rt_trim_eval_residual(t, t->fval, t->r, &sv->lin)) != AEROLIN_OK ||
        (rc = rt_trim_eval_jacobian(t, t->fval, &sv->lin, t->J)) != AEROLIN_OK) {
        char why[RT_MESSAGE_SIZE];
        snprintf(why, sizeof why, "%s", aerolin_ws_message(t->ws));
        rt_trim_fill_report(t, rc, 0, 0, sv->evaluations, HUGE_VAL, out);
        return rt_trim_fail(t, rc, "trim failed at the initial guess: %s", why);
    }
    for (int i = 0; i < n; i++) {
        double s = fabs(t->etarget[i]), row = 0.0;
        s = fabs(t->r[i]) > s ? fabs(t->r[i]) : s;
        for (int j = 0; j < n; j++)
            row += fabs(t->J[i + j * n]) * t->fscale[j];
        s = row > s ? row : s;
        t->escale[i] = t->escale_user[i] > 0.0 ? t->escale_user[i] : (s > 0.0 ? s : 1.0);
    }
    sv->phi = merit(t, t->r);
    scale_system(t);
    return AEROLIN_OK;
}

/* Evaluates z + D step (clamped): 1 if it lowers phi, 0 if not (or the model
 * failed there: sv->eval_status), -1 if the step does not move z. */
static int try_step(aerolin_trim *t, solver *sv, double *phi_trial)
{
    int n = t->nfree, moved = 0;
    for (int j = 0; j < n; j++) {
        t->ftrial[j] = clamp(t->fval[j] + t->fscale[j] * t->step[j], t->flo[j], t->fhi[j]);
        moved |= t->ftrial[j] != t->fval[j];
    }
    if (!moved)
        return -1;
    sv->evaluations++;
    int rc = rt_trim_eval_residual(t, t->ftrial, t->rtrial, &sv->lin);
    if (rc != AEROLIN_OK) {
        sv->eval_status = rc;
        snprintf(t->eval_message, sizeof t->eval_message, "%s", aerolin_ws_message(t->ws));
        return 0;
    }
    *phi_trial = merit(t, t->rtrial);
    return *phi_trial < sv->phi;
}

/* Moves to the trial point just evaluated and takes the Jacobian there. */
static int accept_step(aerolin_trim *t, solver *sv, double phi_trial)
{
    size_t bytes = sizeof(double) * (size_t)t->nfree;
    memcpy(t->fval, t->ftrial, bytes);
    memcpy(t->r, t->rtrial, bytes);
    sv->phi = phi_trial;
    int rc = rt_trim_eval_jacobian(t, t->fval, &sv->lin, t->J);
    if (rc != AEROLIN_OK) {
        char why[RT_MESSAGE_SIZE];
        snprintf(why, sizeof why, "%s", aerolin_ws_message(t->ws));
        return rt_trim_fail(t, rc, "trim failed: the Jacobian could not be evaluated: %s", why);
    }
    scale_system(t);
    return AEROLIN_OK;
}

/* One outer iteration: Newton, else Levenberg-Marquardt with rising lambda, until
 * a step lowers phi. 1 = accepted, 0 = stalled, < 0 or > 1: an error status. */
static int iterate(aerolin_trim *t, solver *sv, double *lambda)
{
    int n = t->nfree, nactive = 0;
    for (int j = 0; j < n; j++) {
        t->active[j] = (t->fval[j] <= t->flo[j] && t->grad[j] > 0.0) ||
                       (t->fval[j] >= t->fhi[j] && t->grad[j] < 0.0);
        nactive += t->active[j];
    }
    sv->eval_status = AEROLIN_OK; /* any model failure among this iteration's trials */
    for (;;) {
        if (*lambda == 0.0 && nactive == 0) {
            if (newton_step(t) != 0) {
                *lambda = LAMBDA_START;
                continue;
            }
        } else if (lm_step(t, *lambda > 0.0 ? *lambda : LAMBDA_NEWTON) != 0) {
            *lambda = *lambda > 0.0 ? *lambda * 10.0 : LAMBDA_START;
            if (*lambda > LAMBDA_MAX)
                return 0;
            continue;
        }
        double phi_trial = sv->phi;
        int verdict = try_step(t, sv, &phi_trial);
        if (verdict < 0)
            return 0;
        if (verdict > 0) {
            *lambda = *lambda / 10.0 < LAMBDA_NEWTON ? 0.0 : *lambda / 10.0;
            int rc = accept_step(t, sv, phi_trial);
            return rc == AEROLIN_OK ? 1 : rc;
        }
        *lambda = *lambda > 0.0 ? *lambda * 10.0 : LAMBDA_START;
        if (*lambda > LAMBDA_MAX)
            return 0;
    }
}

/* The residuals at the returned point into t->r; a model failure there is an error. */
static int recheck(aerolin_trim *t, solver *sv)
{
    sv->evaluations++;
    int rc = rt_trim_eval_residual(t, t->fval, t->rtrial, &sv->lin);
    if (rc != AEROLIN_OK) {
        char why[RT_MESSAGE_SIZE];
        snprintf(why, sizeof why, "%s", aerolin_ws_message(t->ws));
        return rt_trim_fail(t, rc, "trim failed: the model fails at the solution: %s", why);
    }
    memcpy(t->r, t->rtrial, sizeof(double) * (size_t)t->neq);
    return AEROLIN_OK;
}

int aerolin_trim_solve(aerolin_trim *t, const aerolin_trim_options *opts, aerolin_trim_report *out)
{
    if (!t)
        return AEROLIN_ERR_ARGUMENT;
    aerolin_trim_options defaults;
    aerolin_trim_options_init(&defaults);
    if (!opts)
        opts = &defaults;
    solver sv = {.tol = opts->tolerance > 0.0 ? opts->tolerance : defaults.tolerance};
    int max_iter = opts->max_iterations > 0 ? opts->max_iterations : defaults.max_iterations;
    int n = t->nfree, rc, converged, stalled = 0;
    t->message[0] = '\0';
    t->eval_message[0] = '\0';
    if ((rc = start(t, &sv, out)) != AEROLIN_OK)
        return rc;

    double lambda = 0.0;
    /* Converged only when both the scaled residuals (the solver's measure) and the unscaled
     * ones (each within its absolute tolerance, in its own unit) are small: the scales are
     * fixed at the initial guess, and a guess far off makes them large enough to hide a
     * residual that is not small at all. */
    while (!(converged = rt_trim_violation(t, t->r, sv.tol, NULL) <= 1.0) &&
           sv.iterations < max_iter) {
        sv.iterations++;
        int verdict = iterate(t, &sv, &lambda);
        if (opts->log)
            fprintf(opts->log, "trim %3d: max|r/s| %.3e  max(|r/s|/tol, |r|/abs tol) %.3e  "
                    "lambda %.1e  %s\n", sv.iterations, rt_trim_max_scaled(t, t->r, NULL),
                    rt_trim_violation(t, t->r, sv.tol, NULL), lambda,
                    verdict == 1 ? "accepted" : "stalled");
        if (verdict != 1 && verdict != 0) {
            rt_trim_fill_report(t, verdict, 1, sv.iterations, sv.evaluations, HUGE_VAL, out);
            return verdict;
        }
        if (verdict == 0) {
            stalled = 1;
            break;
        }
    }
    /* Polish: a converged Newton iterate is one step from machine precision, so
     * take up to 3 more full Newton steps (inside the bounds) while they lower phi. */
    for (int k = 0; converged && k < 3 && sv.phi > 0.0; k++) {
        int inside = 1;
        for (int j = 0; j < n; j++)
            inside &= t->fval[j] > t->flo[j] && t->fval[j] < t->fhi[j];
        double phi_trial;
        if (!inside || newton_step(t) != 0 || try_step(t, &sv, &phi_trial) != 1 ||
            rt_trim_violation(t, t->rtrial, sv.tol, NULL) > 1.0)
            break;
        if ((rc = accept_step(t, &sv, phi_trial)) != AEROLIN_OK) {
            rt_trim_fill_report(t, rc, 1, sv.iterations, sv.evaluations, HUGE_VAL, out);
            return rc;
        }
    }

    /* Re-check at the point to be returned, evaluated afresh from the workspace's point and
     * the free variables (not the solver's last residual). */
    if (converged && (rc = recheck(t, &sv)) != AEROLIN_OK) {
        rt_trim_fill_report(t, rc, 1, sv.iterations, sv.evaluations, HUGE_VAL, out);
        return rc;
    }
    converged = converged && rt_trim_violation(t, t->r, sv.tol, NULL) <= 1.0;
    double cond = rt_trim_condition_number(t);
    int nbound = 0;
    for (int j = 0; j < n; j++) {
        t->fat[j] = t->fval[j] <= t->flo[j] ? -1 : t->fval[j] >= t->fhi[j] ? 1 : 0;
        t->active[j] = (t->fat[j] < 0 && t->grad[j] > 0.0) || (t->fat[j] > 0 && t->grad[j] < 0.0);
        nbound += t->active[j];
    }
    int singular = !(cond * SINGULAR_RCOND < 1.0);
    if (!converged) {
        int status = nbound                                   ? AEROLIN_TRIM_BOUND
                     : singular                               ? AEROLIN_TRIM_SINGULAR
                     : stalled && sv.eval_status != AEROLIN_OK ? sv.eval_status
                                                              : AEROLIN_TRIM_NOT_CONVERGED;
        rt_trim_describe_failure(t, status, cond, sv.tol, sv.iterations);
        rt_fail(t->ws, status, "%s", t->message);
        rt_trim_fill_report(t, status, 1, sv.iterations, sv.evaluations, cond, out);
        return status;
    }

    /* success: write the free variables back, note bounds and non-uniqueness */
    double *dest[3] = {aerolin_ws_x(t->ws), aerolin_ws_u(t->ws), aerolin_ws_p(t->ws)};
    for (int j = 0; j < n; j++)
        dest[t->fkind[j]][t->findex[j]] = t->fval[j];
    for (int j = 0; j < n; j++)
        if (t->fat[j]) {
            size_t len = strlen(t->message);
            snprintf(t->message + len, sizeof t->message - len, "%s%s is at its %s bound %.6g",
                     len ? "; " : "converged with ", t->fname[j],
                     t->fat[j] < 0 ? "lower" : "upper", t->fval[j]);
        }
    if (singular) {
        size_t len = strlen(t->message);
        snprintf(t->message + len, sizeof t->message - len,
                 "%sthe Jacobian is singular at the solution (condition number %.3g): the trim "
                 "is not unique in ",
                 len ? "; " : "", cond);
        rt_trim_append_names(t->message, sizeof t->message, t->svd_vt + (n - 1), n, n, t->fname,
                             0.1);
    }
    rt_trim_fill_report(t, AEROLIN_OK, 1, sv.iterations, sv.evaluations, cond, out);
    if (out) {
        rc = aerolin_linearize(t->ws, &out->linear);
        out->have_linear = rc == AEROLIN_OK;
        if (out->have_linear) {
            rt_trim_breakpoint_warnings(t, &out->linear);
            out->nwarnings = t->nwarnings;
        }
    }
    return AEROLIN_OK;
}
