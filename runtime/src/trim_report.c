/* trim_report.c - what a trim solve reports: the condition number, why it failed, the report struct and breakpoint warnings. */
#include "trim_internal.h"

#include <lapacke.h>
#include <math.h>
#include <string.h>

/* Singular values (and vectors) of Js into sv, svd_u, svd_vt; the condition number. */
double rt_trim_condition_number(aerolin_trim *t)
{
    int n = t->neq;
    memcpy(t->svd_a, t->Js, sizeof(double) * (size_t)(n * n));
    lapack_int info = LAPACKE_dgesvd_work(LAPACK_COL_MAJOR, 'A', 'A', n, n, t->svd_a, n, t->sv,
                                          t->svd_u, n, t->svd_vt, n, t->svd_work, t->svd_lwork);
    if (info != 0)
        return HUGE_VAL;
    return t->sv[n - 1] > 0.0 ? t->sv[0] / t->sv[n - 1] : HUGE_VAL;
}

/* Appends ", name" for every index whose weight is at least frac of the largest,
 * largest first, at most 6. */
void rt_trim_append_names(char *buf, size_t size, const double *weight, int n, int stride,
                          const char *const *names, double frac)
{
    double top = 0.0;
    for (int k = 0; k < n; k++)
        top = fabs(weight[k * stride]) > top ? fabs(weight[k * stride]) : top;
    int used[64] = {0}, count = 0;
    while (count < 6 && count < n && count < 64) {
        int best = -1;
        for (int k = 0; k < n && k < 64; k++)
            if (!used[k] && fabs(weight[k * stride]) >= frac * top && top > 0.0 &&
                (best < 0 || fabs(weight[k * stride]) > fabs(weight[best * stride])))
                best = k;
        if (best < 0)
            break;
        used[best] = 1;
        size_t len = strlen(buf);
        snprintf(buf + len, size - len, "%s%s", count ? ", " : "", names[best]);
        count++;
    }
    if (count == 0) {
        size_t len = strlen(buf);
        snprintf(buf + len, size - len, "(none)");
    }
}

/* The failure message: worst equation, the variables it depends on, and why. */
void rt_trim_describe_failure(aerolin_trim *t, int status, double cond, double tol, int iterations)
{
    int n = t->neq, worst = 0;
    rt_trim_violation(t, t->r, tol, &worst);
    double scaled = fabs(t->r[worst]) / t->escale[worst];
    double value = t->r[worst] + t->etarget[worst];
    const char *unit = t->eunit[worst], *sp = unit[0] ? " " : "";
    char *msg = t->message;
    size_t size = sizeof t->message;
    if (t->etarget[worst] == 0.0)
        snprintf(msg, size, "trim failed: %s = %.6g%s%s did not vanish", t->ename[worst], value,
                 sp, unit);
    else
        snprintf(msg, size, "trim failed: %s = %.6g%s%s did not reach %.6g", t->ename[worst],
                 value, sp, unit, t->etarget[worst]);
    size_t len = strlen(msg);
    /* Both tests, so that a residual hidden by a large scale is seen for what it is. */
    snprintf(msg + len, size - len,
             " (residual %.3g%s%s, tolerance %.3g; scaled residual %.3g, tolerance %.3g; after %d "
             "iteration%s); free variables involved: ",
             t->r[worst], sp, unit, t->etol[worst], scaled, tol, iterations,
             iterations == 1 ? "" : "s");
    len = strlen(msg);
    rt_trim_append_names(msg, size, t->Js + worst, n, n, t->fname, 1e-3);
    if (status == AEROLIN_TRIM_BOUND) {
        for (int j = 0; j < n; j++)
            if (t->active[j]) {
                len = strlen(msg);
                snprintf(msg + len, size - len, "; %s is held at its %s bound %.6g", t->fname[j],
                         t->fat[j] < 0 ? "lower" : "upper", t->fval[j]);
            }
    } else if (status == AEROLIN_TRIM_SINGULAR) {
        len = strlen(msg);
        snprintf(msg + len, size - len,
                 "; the Jacobian is singular (condition number %.3g): it has a null direction "
                 "in free variables ",
                 cond);
        rt_trim_append_names(msg, size, t->svd_vt + (n - 1), n, n, t->fname, 0.1);
        len = strlen(msg);
        snprintf(msg + len, size - len, ", leaving ");
        rt_trim_append_names(msg, size, t->svd_u + (size_t)(n - 1) * (size_t)n, n, 1, t->ename,
                             0.1);
        len = strlen(msg);
        snprintf(msg + len, size - len, " uncontrolled");
    } else if (status != AEROLIN_TRIM_NOT_CONVERGED) {
        len = strlen(msg);
        snprintf(msg + len, size - len, "; the model failed on the steps towards a solution: %s",
                 t->eval_message);
    }
}

void rt_trim_fill_report(aerolin_trim *t, int status, int evaluated, int iterations,
                         int evaluations, double cond, aerolin_trim_report *out)
{
    if (!out)
        return;
    int n = t->neq;
    for (int i = 0; i < n; i++) {
        t->eres[i] = evaluated ? t->r[i] : 0.0;
        t->evalue[i] = evaluated ? t->r[i] + t->etarget[i] : 0.0;
        if (t->escale_user[i] == 0.0 && !evaluated)
            t->escale[i] = 1.0;
    }
    *out = (aerolin_trim_report){
        .model = t->m, .status = status, .kind = t->kind, .condition = t->cond,
        .nfree = t->nfree, .free_names = t->fname, .free_kind = t->fkind,
        .free_index = t->findex, .free_initial = t->finit, .free_value = t->fval,
        .free_lower = t->flo, .free_upper = t->fhi, .free_at_bound = t->fat, .neq = n,
        .eq_names = t->ename, .eq_target = t->etarget, .eq_value = t->evalue,
        .eq_residual = t->eres, .eq_scale = t->escale,
        .max_scaled_residual = evaluated ? rt_trim_max_scaled(t, t->r, NULL) : 0.0,
        .evaluated = evaluated, .iterations = iterations, .evaluations = evaluations,
        .condition_number = cond, .message = t->message, .have_linear = 0,
        .problem = t->problem, .nwarnings = 0, .warnings = t->warning_ptr,
        .eq_tolerance = t->etol, .eq_units = t->eunit, .nlimits = t->nlimits,
        .limits = t->limit_ptr};
}

/* The warnings about the trim point lin: lookup arguments on a breakpoint where a
 * table's derivative jumps (the linearisation there is one of the one-sided ones). */
void rt_trim_breakpoint_warnings(aerolin_trim *t, const aerolin_linear *lin)
{
    const aerolin_model *m = t->m;
    t->nwarnings = 0;
    if (m->abi_version < 2 || !m->breakpoint_hits)
        return;
    aerolin_breakpoint_hit hits[MAX_WARNINGS];
    int n = m->breakpoint_hits(lin->x, lin->xd, lin->u, lin->p, hits, MAX_WARNINGS);
    int shown = n > MAX_WARNINGS ? MAX_WARNINGS - 1 : n;
    /* The same hits as the texts were made from (a sweep, point after point): they stand. */
    int same = n == t->warning_nhits;
    for (int k = 0; same && k < shown; k++)
        same = hits[k].table == t->warning_hits[k].table && hits[k].arg == t->warning_hits[k].arg &&
               hits[k].value == t->warning_hits[k].value;
    if (same) {
        t->nwarnings = t->warning_count;
        return;
    }
    t->warning_nhits = -1; /* until the texts below are complete */
    for (int k = 0; k < shown; k++) {
        const aerolin_breakpoint_hit *h = &hits[k];
        if (h->table < 0 || h->table >= m->ntables)
            continue;
        const aerolin_table_info *tb = &m->tables[h->table];
        char *w = t->warning_text[t->nwarnings];
        snprintf(w, WARNING_SIZE, "argument %d of table %s lies on breakpoint %.17g (%s: "
                 "derivative jumps here)", h->arg + 1, tb->name, h->value,
                 tb->interpolation == AEROLIN_INTERP_LINEAR ? "linear table" : "clamped end");
        t->warning_ptr[t->nwarnings++] = w;
    }
    if (n > MAX_WARNINGS) {
        char *w = t->warning_text[t->nwarnings];
        snprintf(w, WARNING_SIZE, "%d more table arguments lie on breakpoints", n - shown);
        t->warning_ptr[t->nwarnings++] = w;
    }
    for (int k = 0; k < shown; k++)
        t->warning_hits[k] = hits[k];
    t->warning_nhits = n;
    t->warning_count = t->nwarnings;
}
