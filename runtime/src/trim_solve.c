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
/* A chord step keeps the Jacobian while phi falls at least this much (the scaled residual's
 * norm fourfold); else the solve takes a fresh Jacobian and goes on as full Newton. */
#define CHORD_CONTRACTION 0.0625

void aerolin_trim_options_init(aerolin_trim_options *o)
{
    o->max_iterations = 100;
    o->tolerance = 1e-10;
    o->log = NULL;
    o->chord = 0;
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

/* The LU of the scaled Jacobian Js into t->lu: 0, or 1 if (numerically) singular. */
static int factor_scaled(aerolin_trim *t)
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
    t->lu_ok = 0;
    if (rt_lu_factor(n, t->lu, t->ipiv) != 0)
        return 1;
    if (!(rt_lu_rcond(n, t->lu, t->ipiv, anorm, t->gecon_work, t->iwork) >= n * DBL_EPSILON))
        return 1;
    /* what a later chord solve needs of this LU: the J and the scales it was made with */
    t->lu_ok = 1;
    memcpy(t->chord_J, t->J, sizeof(double) * (size_t)(n * n));
    memcpy(t->chord_fscale, t->fscale, sizeof(double) * (size_t)n);
    memcpy(t->chord_escale, t->escale, sizeof(double) * (size_t)n);
    return 0;
}

/* Newton step on the scaled system: 0 and t->step, or 1 if (numerically) singular. */
static int newton_step(aerolin_trim *t)
{
    int n = t->neq;
    if (factor_scaled(t) != 0)
        return 1;
    for (int i = 0; i < n; i++)
        t->step[i] = -t->rs[i];
    rt_lu_solve(n, t->lu, t->ipiv, t->step);
    return 0;
}

/* The chord step from the kept LU: the Newton step of the kept J, dz = -J^-1 r (whatever
 * the scales, J dz = -r), expressed in this solve's variable scales. */
static void chord_step(aerolin_trim *t)
{
    int n = t->neq;
    for (int i = 0; i < n; i++)
        t->step[i] = -t->r[i] / t->chord_escale[i];
    rt_lu_solve(n, t->lu, t->ipiv, t->step);
    for (int j = 0; j < n; j++)
        t->step[j] = t->step[j] * t->chord_fscale[j] / t->fscale[j];
}

/* The 2-norm condition number of Js from its singular values alone (no vectors), by
 * one-sided Jacobi (Hestenes): column pairs of a copy rotated until orthogonal to working
 * precision, the singular values being the column norms. For the small systems of a trim it
 * costs a fraction of dgesvd; HUGE_VAL if it does not settle in 30 sweeps. */
static double condition_number_only(aerolin_trim *t)
{
    int n = t->neq;
    double *a = t->svd_a, *norm2 = t->sv;
    memcpy(a, t->Js, sizeof(double) * (size_t)(n * n));
    for (int sweep = 0; sweep < 30; sweep++) {
        for (int j = 0; j < n; j++) {
            double s = 0.0;
            for (int i = 0; i < n; i++)
                s += a[i + j * n] * a[i + j * n];
            norm2[j] = s;
        }
        int rotated = 0;
        for (int p = 0; p < n - 1; p++)
            for (int q = p + 1; q < n; q++) {
                double *ap = a + (size_t)p * (size_t)n, *aq = a + (size_t)q * (size_t)n;
                double gamma = 0.0, alpha = norm2[p], beta = norm2[q];
                for (int i = 0; i < n; i++)
                    gamma += ap[i] * aq[i];
                if (!(fabs(gamma) > DBL_EPSILON * sqrt(alpha * beta)))
                    continue;
                rotated = 1;
                /* the rotation that makes columns p and q orthogonal */
                double zeta = (beta - alpha) / (2.0 * gamma);
                double sign = zeta >= 0.0 ? 1.0 : -1.0;
                double tn = fabs(zeta) > 1e100 ? 0.5 / zeta
                                               : sign / (fabs(zeta) + sqrt(1.0 + zeta * zeta));
                double c = 1.0 / sqrt(1.0 + tn * tn), sn = c * tn;
                for (int i = 0; i < n; i++) {
                    double x = ap[i], y = aq[i];
                    ap[i] = c * x - sn * y;
                    aq[i] = sn * x + c * y;
                }
                norm2[p] = alpha - tn * gamma;
                norm2[q] = beta + tn * gamma;
            }
        if (!rotated) {
            double big = 0.0, small = HUGE_VAL;
            for (int j = 0; j < n; j++) {
                big = norm2[j] > big ? norm2[j] : big;
                small = norm2[j] < small ? norm2[j] : small;
            }
            return small > 0.0 ? sqrt(big) / sqrt(small) : HUGE_VAL;
        }
    }
    return HUGE_VAL;
}

/* The kept LU belongs to a problem with these free variables and equations. */
static int chord_usable(const aerolin_trim *t)
{
    if (!t->chord_ok || t->chord_nfree != t->nfree || t->chord_neq != t->neq)
        return 0;
    for (int j = 0; j < t->nfree; j++)
        if (t->chord_fkind[j] != t->fkind[j] || t->chord_findex[j] != t->findex[j])
            return 0;
    for (int i = 0; i < t->neq; i++)
        if (t->chord_ekind[i] != t->ekind[i] || t->chord_eindex[i] != t->eindex[i])
            return 0;
    return 1;
}

static void chord_keep(aerolin_trim *t)
{
    t->chord_ok = t->lu_ok;
    t->chord_nfree = t->nfree;
    t->chord_neq = t->neq;
    for (int j = 0; j < t->nfree; j++) {
        t->chord_fkind[j] = t->fkind[j];
        t->chord_findex[j] = t->findex[j];
    }
    for (int i = 0; i < t->neq; i++) {
        t->chord_ekind[i] = t->ekind[i];
        t->chord_eindex[i] = t->eindex[i];
    }
}

/* A parameter is free: its Jacobian column comes from central differences, which leave the
 * workspace's linearisation at a perturbed point. */
static int has_param_column(const aerolin_trim *t)
{
    for (int j = 0; j < t->nfree; j++)
        if (t->fkind[j] == AEROLIN_KIND_PARAM)
            return 1;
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
    int iterations, evaluations, jacobians, eval_status;
    int lin_fresh; /* lin is the linearisation at t->fval, and t->r was evaluated with it */
    int params;    /* has_param_column */
} solver;

static void fill_report(aerolin_trim *t, const solver *sv, int status, int evaluated,
                        double cond, aerolin_trim_report *out)
{
    rt_trim_fill_report(t, status, evaluated, sv->iterations, sv->evaluations, cond, out);
    if (out)
        out->jacobians = sv->jacobians;
}

/* The initial guess (clamped into the bounds), variable scales, the first
 * evaluation and the equation scales. chord: the residuals alone, and the kept J for the
 * equation scales. */
static int start(aerolin_trim *t, solver *sv, aerolin_trim_report *out, int chord)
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
    sv->jacobians = chord ? 0 : 1;
    if (chord)
        rc = rt_trim_eval_residual_only(t, t->fval, t->r);
    else if ((rc = rt_trim_eval_residual(t, t->fval, t->r, &sv->lin)) == AEROLIN_OK)
        rc = rt_trim_eval_jacobian(t, t->fval, &sv->lin, t->J);
    if (rc != AEROLIN_OK) {
        char why[RT_MESSAGE_SIZE];
        snprintf(why, sizeof why, "%s", aerolin_ws_message(t->ws));
        fill_report(t, sv, rc, 0, HUGE_VAL, out);
        return rt_trim_fail(t, rc, "trim failed at the initial guess: %s", why);
    }
    sv->lin_fresh = !chord && !sv->params;
    const double *J = chord ? t->chord_J : t->J;
    for (int i = 0; i < n; i++) {
        double s = fabs(t->etarget[i]), row = 0.0;
        s = fabs(t->r[i]) > s ? fabs(t->r[i]) : s;
        for (int j = 0; j < n; j++)
            row += fabs(J[i + j * n]) * t->fscale[j];
        s = row > s ? row : s;
        t->escale[i] = t->escale_user[i] > 0.0 ? t->escale_user[i] : (s > 0.0 ? s : 1.0);
    }
    sv->phi = merit(t, t->r);
    if (!chord)
        scale_system(t);
    return AEROLIN_OK;
}

/* Evaluates z + D step (clamped): 1 if it lowers phi, 0 if not (or the model
 * failed there: sv->eval_status), -1 if the step does not move z. full: with the
 * linearisation there (which accept_step needs), else the residuals alone. */
static int try_step(aerolin_trim *t, solver *sv, double *phi_trial, int full)
{
    int n = t->nfree, moved = 0;
    for (int j = 0; j < n; j++) {
        t->ftrial[j] = clamp(t->fval[j] + t->fscale[j] * t->step[j], t->flo[j], t->fhi[j]);
        moved |= t->ftrial[j] != t->fval[j];
    }
    if (!moved)
        return -1;
    sv->evaluations++;
    if (full)
        sv->lin_fresh = 0; /* lin is overwritten at the trial point */
    int rc = full ? rt_trim_eval_residual(t, t->ftrial, t->rtrial, &sv->lin)
                  : rt_trim_eval_residual_only(t, t->ftrial, t->rtrial);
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
    sv->jacobians++;
    sv->lin_fresh = !sv->params;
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
        int verdict = try_step(t, sv, &phi_trial, 1);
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
    sv->lin_fresh = 1;
    return AEROLIN_OK;
}

/* Chord steps from the kept LU until converged: 1 converged, 0 a fresh Jacobian is needed
 * (a step that did not contract enough; one that lowered phi at all is kept). */
static int chord_iterations(aerolin_trim *t, solver *sv, int max_iter, FILE *log)
{
    size_t bytes = sizeof(double) * (size_t)t->nfree;
    while (rt_trim_violation(t, t->r, sv->tol, NULL) > 1.0) {
        if (sv->iterations >= max_iter)
            return 0;
        sv->iterations++;
        double phi_trial = sv->phi;
        chord_step(t);
        int verdict = try_step(t, sv, &phi_trial, 0);
        int contracted = verdict > 0 && phi_trial <= CHORD_CONTRACTION * sv->phi;
        if (verdict > 0) {
            memcpy(t->fval, t->ftrial, bytes);
            memcpy(t->r, t->rtrial, bytes);
            sv->phi = phi_trial;
        }
        if (log)
            fprintf(log, "trim %3d: max|r/s| %.3e  max(|r/s|/tol, |r|/abs tol) %.3e  chord  %s\n",
                    sv->iterations, rt_trim_max_scaled(t, t->r, NULL),
                    rt_trim_violation(t, t->r, sv->tol, NULL),
                    contracted ? "accepted" : verdict > 0 ? "accepted, refresh" : "refresh");
        if (!contracted)
            return rt_trim_violation(t, t->r, sv->tol, NULL) <= 1.0;
    }
    /* No polish (the Newton path's): a chord step gains a fixed factor, not digits, and the
     * iterate already meets both tolerances. */
    return 1;
}

/* The linearisation and the Jacobian at t->fval (after chord steps), scaled. */
static int fresh_jacobian(aerolin_trim *t, solver *sv)
{
    int rc = recheck(t, sv);
    if (rc != AEROLIN_OK)
        return rc;
    sv->phi = merit(t, t->r);
    sv->jacobians++;
    sv->lin_fresh = !sv->params;
    if ((rc = rt_trim_eval_jacobian(t, t->fval, &sv->lin, t->J)) != AEROLIN_OK) {
        char why[RT_MESSAGE_SIZE];
        snprintf(why, sizeof why, "%s", aerolin_ws_message(t->ws));
        return rt_trim_fail(t, rc, "trim failed: the Jacobian could not be evaluated: %s", why);
    }
    scale_system(t);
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
    solver sv = {.tol = opts->tolerance > 0.0 ? opts->tolerance : defaults.tolerance,
                 .params = has_param_column(t)};
    int max_iter = opts->max_iterations > 0 ? opts->max_iterations : defaults.max_iterations;
    int n = t->nfree, rc, converged = 0, stalled = 0;
    t->message[0] = '\0';
    t->eval_message[0] = '\0';
    t->nlimits = 0;
    int chord = opts->chord && chord_usable(t);
    t->chord_ok = 0; /* kept again only by a success */
    if ((rc = start(t, &sv, out, chord)) != AEROLIN_OK)
        return rc;

    /* Chord steps first, then the linearisation and the Jacobian where they stopped: the
     * solution's, or where one did not contract and full Newton goes on (also when the full
     * evaluation there misses the tolerance that the residuals alone met: a model's eval may
     * round its outputs differently from out). */
    int chord_converged = chord && chord_iterations(t, &sv, max_iter, opts->log);
    if (chord && (rc = fresh_jacobian(t, &sv)) != AEROLIN_OK) {
        fill_report(t, &sv, rc, 1, HUGE_VAL, out);
        return rc;
    }
    chord_converged = chord_converged && rt_trim_violation(t, t->r, sv.tol, NULL) <= 1.0;

    double lambda = 0.0;
    /* Converged only when both the scaled residuals (the solver's measure) and the unscaled
     * ones (each within its absolute tolerance, in its own unit) are small: the scales are
     * fixed at the initial guess, and a guess far off makes them large enough to hide a
     * residual that is not small at all. */
    while (!chord_converged && !(converged = rt_trim_violation(t, t->r, sv.tol, NULL) <= 1.0) &&
           sv.iterations < max_iter) {
        sv.iterations++;
        int verdict = iterate(t, &sv, &lambda);
        if (opts->log)
            fprintf(opts->log, "trim %3d: max|r/s| %.3e  max(|r/s|/tol, |r|/abs tol) %.3e  "
                    "lambda %.1e  %s\n", sv.iterations, rt_trim_max_scaled(t, t->r, NULL),
                    rt_trim_violation(t, t->r, sv.tol, NULL), lambda,
                    verdict == 1 ? "accepted" : "stalled");
        if (verdict != 1 && verdict != 0) {
            fill_report(t, &sv, verdict, 1, HUGE_VAL, out);
            return verdict;
        }
        if (verdict == 0) {
            stalled = 1;
            break;
        }
    }
    /* Polish: a converged Newton iterate is one step from machine precision, so
     * take up to 3 more full Newton steps (inside the bounds) while they lower phi. */
    for (int k = 0; !chord_converged && converged && k < 3 && sv.phi > 0.0; k++) {
        int inside = 1;
        for (int j = 0; j < n; j++)
            inside &= t->fval[j] > t->flo[j] && t->fval[j] < t->fhi[j];
        double phi_trial;
        if (!inside || newton_step(t) != 0 || try_step(t, &sv, &phi_trial, 1) != 1 ||
            rt_trim_violation(t, t->rtrial, sv.tol, NULL) > 1.0)
            break;
        if ((rc = accept_step(t, &sv, phi_trial)) != AEROLIN_OK) {
            fill_report(t, &sv, rc, 1, HUGE_VAL, out);
            return rc;
        }
    }
    converged = converged || chord_converged;

    /* Re-check at the point to be returned, evaluated afresh from the workspace's point and
     * the free variables (not the solver's last residual; when the last evaluation was the
     * full one at this very point, it is that). After chord steps, the next chord solve
     * starts from the Jacobian at this solution. */
    if (chord_converged)
        factor_scaled(t);
    if (converged && !sv.lin_fresh && (rc = recheck(t, &sv)) != AEROLIN_OK) {
        fill_report(t, &sv, rc, 1, HUGE_VAL, out);
        return rc;
    }
    converged = converged && rt_trim_violation(t, t->r, sv.tol, NULL) <= 1.0;
    /* The singular vectors only name the variables of a failure or a singular Jacobian; and
     * far from singular the Jacobi values suffice (near it, dgesvd's decide as they did). */
    double cond = converged ? condition_number_only(t) : HUGE_VAL;
    if (!converged || !(cond < 1e-2 / SINGULAR_RCOND))
        cond = rt_trim_condition_number(t);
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
        rt_trim_describe_limits(t, sv.tol);
        rt_fail(t->ws, status, "%s", t->message);
        fill_report(t, &sv, status, 1, cond, out);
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
    chord_keep(t);
    fill_report(t, &sv, AEROLIN_OK, 1, cond, out);
    if (out) {
        /* the linearisation at the trim point: the re-check's (the same point, the same
         * arrays as aerolin_linearize would fill) */
        rc = sv.lin_fresh ? AEROLIN_OK : aerolin_linearize(t->ws, &sv.lin);
        out->linear = sv.lin;
        out->have_linear = rc == AEROLIN_OK;
        if (out->have_linear) {
            rt_trim_breakpoint_warnings(t, &out->linear);
            out->nwarnings = t->nwarnings;
        }
    }
    return AEROLIN_OK;
}
