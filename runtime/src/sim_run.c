/* sim_run.c - one simulation run: CVODE step by step between the inputs' jump times, samples by dense output, domain checks, statistics. */
#include "sim_internal.h"

#include <cvode/cvode.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* CVODE's counters, summed over the restarts (CVodeReInit resets them). */
typedef struct run_stats {
    long steps, rhs, jac, setups, newton, etf, ncf, restarts;
} run_stats;

static void add_counters(aerolin_sim *s, run_stats *st)
{
    long v;
    if (CVodeGetNumSteps(s->cvode, &v) == CV_SUCCESS)
        st->steps += v;
    if (CVodeGetNumRhsEvals(s->cvode, &v) == CV_SUCCESS)
        st->rhs += v;
    if (CVodeGetNumJacEvals(s->cvode, &v) == CV_SUCCESS)
        st->jac += v;
    if (CVodeGetNumLinSolvSetups(s->cvode, &v) == CV_SUCCESS)
        st->setups += v;
    if (CVodeGetNumNonlinSolvIters(s->cvode, &v) == CV_SUCCESS)
        st->newton += v;
    if (CVodeGetNumErrTestFails(s->cvode, &v) == CV_SUCCESS)
        st->etf += v;
    if (CVodeGetNumNonlinSolvConvFails(s->cvode, &v) == CV_SUCCESS)
        st->ncf += v;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The signals' jump times inside (0, duration), sorted, duplicates (within tol) merged. */
static int collect_jumps(aerolin_sim *s, double duration, double tol)
{
    int n = 0;
    for (int i = 0; i < s->nsignals; i++) {
        double t[RT_SIGNAL_MAX_JUMPS];
        int k = rt_signal_jumps(&s->signals[i], t);
        for (int j = 0; j < k; j++)
            if (t[j] > tol && t[j] < duration - tol)
                s->jumps[n++] = t[j];
    }
    qsort(s->jumps, (size_t)n, sizeof(double), cmp_double);
    int m = 0;
    for (int i = 0; i < n; i++)
        if (m == 0 || s->jumps[i] - s->jumps[m - 1] > tol)
            s->jumps[m++] = s->jumps[i];
    return m;
}

/* Why a run stopped, from the status of a sample. */
static int stop_of(int rc)
{
    return rc == AEROLIN_DOMAIN ? AEROLIN_SIM_LIMIT
           : rc == AEROLIN_NONFINITE ? AEROLIN_SIM_NONFINITE : AEROLIN_SIM_SOLVER;
}

static double sample_time(int k, int rows, double dt, double duration)
{
    return k == rows - 1 ? duration : k * dt;
}

/* A limit broken by value v of variable `what name`: AEROLIN_DOMAIN. */
static int check_limits(aerolin_sim *s, double t, const double *x)
{
    for (int i = 0; i < s->nlimits; i++) {
        const rt_limit *l = &s->limits[i];
        const char *kind = l->kind == AEROLIN_KIND_STATE ? "state"
                           : l->kind == AEROLIN_KIND_INPUT ? "input" : "output";
        double v = l->kind == AEROLIN_KIND_STATE ? x[l->index]
                   : l->kind == AEROLIN_KIND_INPUT ? s->u[l->index] : s->yout[l->index];
        const char *name = l->kind == AEROLIN_KIND_STATE ? s->m->state_names[l->index]
                           : l->kind == AEROLIN_KIND_INPUT ? s->m->input_names[l->index]
                                                           : s->m->output_names[l->index];
        const char *unit = l->kind == AEROLIN_KIND_STATE ? rt_unit(s->m->state_units, l->index)
                           : l->kind == AEROLIN_KIND_INPUT ? rt_unit(s->m->input_units, l->index)
                                                           : rt_unit(s->m->output_units, l->index);
        if (v < l->lower || v > l->upper)
            return rt_sim_fail(s, AEROLIN_DOMAIN, "at t = %.6g s: %s %s = %.6g%s%s is %s its limit %.6g%s%s",
                               t, kind, name, v, *unit ? " " : "", unit,
                               v < l->lower ? "below" : "above", v < l->lower ? l->lower : l->upper,
                               *unit ? " " : "", unit);
    }
    return AEROLIN_OK;
}

/* A clamped lookup argument further outside its breakpoints than table_margin times their span:
 * AEROLIN_DOMAIN naming the table, the argument and how far (the model has no data there). */
static int check_tables(aerolin_sim *s, double t, const double *x)
{
    if (s->ntargs == 0 || s->table_margin < 0.0)
        return AEROLIN_OK;
    const aerolin_model *m = s->m;
    m->table_arg_values(x, s->xd, s->u, s->p, s->targs);
    for (int k = 0; k < s->ntargs; k++) {
        const aerolin_table_arg *ta = &m->table_args[k];
        const aerolin_table_info *tb = &m->tables[ta->table];
        if (tb->extrapolation[ta->arg] != AEROLIN_EXTRAP_CLAMP)
            continue;
        const double *bp = tb->breakpoints[ta->arg];
        double lo = bp[0], hi = bp[tb->sizes[ta->arg] - 1], v = s->targs[k];
        double margin = s->table_margin * (hi - lo);
        if (v >= lo - margin && v <= hi + margin)
            continue;
        return rt_sim_fail(s, AEROLIN_DOMAIN,
                           "at t = %.6g s: table %s argument %d (%s) = %.6g is outside its "
                           "breakpoints [%.6g, %.6g] by more than %.3g of their span; the table "
                           "is clamped there, the model has no data (table_margin)",
                           t, tb->name, ta->arg + 1, tb->bp_names[ta->arg], v, lo, hi,
                           s->table_margin);
    }
    return AEROLIN_OK;
}

/* Row k: t, x, the outputs at (x, xd resolved, u(t)), u(t) (right of a jump at t). */
static int record(aerolin_sim *s, int k, double t, const double *x)
{
    aerolin_ws *ws = s->ws;
    int rc;
    rt_sim_inputs(s, t);
    memcpy(s->xd, s->xd_guess, sizeof(double) * (size_t)s->nx);
    if ((rc = aerolin_resolve_xd(ws, x, s->u, s->p, s->xd)) != AEROLIN_OK)
        return rt_sim_fail(s, rc, "at t = %.6g s: %s", t, aerolin_ws_message(ws));
    s->model_f_calls += ws->nw_iterations;
    if (!ws->explicit_model)
        s->model_jac_calls += ws->nw_jacobians;
    if (s->ny > 0 &&
        ((rc = rt_call_out(ws, x, s->xd, s->u, s->p, s->yout)) != AEROLIN_OK ||
         (rc = rt_scan(ws, "y", s->yout, RT_ROW_OUTPUT, s->ny, RT_COL_NONE, 1, "at a sample")) !=
             AEROLIN_OK))
        return rt_sim_fail(s, rc, "at t = %.6g s: %s", t, aerolin_ws_message(ws));
    size_t ld = (size_t)s->capacity;
    int c = 0;
    s->data[k + ld * (size_t)c++] = t;
    for (int i = 0; i < s->nx; i++)
        s->data[k + ld * (size_t)c++] = x[i];
    for (int i = 0; i < s->ny; i++)
        s->data[k + ld * (size_t)c++] = s->yout[i];
    for (int i = 0; i < s->nu; i++)
        s->data[k + ld * (size_t)c++] = s->u[i];
    s->rows = k + 1;
    rc = check_limits(s, t, x);
    return rc == AEROLIN_OK ? check_tables(s, t, x) : rc;
}

static int check_options(aerolin_sim *s, const aerolin_sim_options *o, int *rows)
{
    if (!(o->duration > 0.0) || !isfinite(o->duration))
        return rt_sim_fail(s, AEROLIN_ERR_VALUE, "duration must be a positive number of seconds");
    if (!(o->dt > 0.0) || !isfinite(o->dt) || o->duration / o->dt > 1e8)
        return rt_sim_fail(s, AEROLIN_ERR_VALUE, "output step dt must be > 0 and at least duration/1e8");
    if (!(o->rtol > 0.0) || !(o->rtol < 1.0))
        return rt_sim_fail(s, AEROLIN_ERR_VALUE, "rtol must lie in (0, 1)");
    if (!isfinite(o->atol) || !(o->max_step >= 0.0) || !isfinite(o->max_step) || o->max_steps < 1)
        return rt_sim_fail(s, AEROLIN_ERR_VALUE, "atol, max_step or max_steps out of range");
    long n = (long)floor(o->duration / o->dt + 1e-9);
    *rows = (int)n + 1 + (n * o->dt < o->duration * (1.0 - 1e-12) ? 1 : 0);
    return AEROLIN_OK;
}

/* Allocates the sample table when the run needs more rows than the last one had. */
static int reserve(aerolin_sim *s, int rows)
{
    if (rows <= s->capacity)
        return AEROLIN_OK;
    if (s->data)
        s->ws->alloc(s->ws->alloc_ud, s->data, 0);
    s->data = s->ws->alloc(s->ws->alloc_ud, NULL, sizeof(double) * (size_t)rows * (size_t)s->cols);
    s->capacity = s->data ? rows : 0;
    return s->data ? AEROLIN_OK : rt_sim_fail(s, AEROLIN_ERR_NOMEM, "out of memory for %d samples", rows);
}

/* Resets CVODE at (t, y) with the tolerances and the next stop time. */
static int restart(aerolin_sim *s, double t, double tstop, double next_jump)
{
    s->segment_end = next_jump;
    if (CVodeReInit(s->cvode, t, s->y) != CV_SUCCESS || CVodeSetStopTime(s->cvode, tstop) != CV_SUCCESS)
        return rt_sim_fail(s, AEROLIN_NOT_CONVERGED, "CVODE restart at t = %.6g s failed: %s", t,
                           s->cv_message);
    return AEROLIN_OK;
}

/* A failed CVode call: the right-hand side's own error if one caused it, else CVODE's. */
static int solver_failed(aerolin_sim *s, int flag, double t, int *stop)
{
    char *name = CVodeGetReturnFlagName(flag); /* malloc'd by SUNDIALS */
    const char *flag_name = name ? name : "?";
    int rc;
    if (s->rhs_status != AEROLIN_OK) {
        *stop = s->rhs_status == AEROLIN_NONFINITE ? AEROLIN_SIM_NONFINITE : AEROLIN_SIM_SOLVER;
        rc = rt_sim_fail(s, s->rhs_status, "at t = %.6g s: %s (CVODE could not step past it: %s)",
                         s->rhs_time, s->rhs_message, flag_name);
    } else {
        *stop = AEROLIN_SIM_SOLVER;
        rc = rt_sim_fail(s, AEROLIN_NOT_CONVERGED, "at t = %.6g s: CVODE failed (%s): %s", t,
                         flag_name, s->cv_message);
    }
    free(name);
    return rc;
}

/* CVODE steps allowed between two samples: a smooth model needs a handful even when stiff (BDF
 * with its Jacobian); thousands mean the step size collapsed on a discontinuity. */
#define RT_SIM_MAX_STEPS_PER_SAMPLE 20000L

static int stalled(aerolin_sim *s, double t, double next_sample)
{
    double h = 0.0;
    long ncf = 0;
    CVodeGetCurrentStep(s->cvode, &h);
    CVodeGetNumNonlinSolvConvFails(s->cvode, &ncf);
    return rt_sim_fail(s, AEROLIN_NOT_CONVERGED,
                       "at t = %.6g s: CVODE took %ld steps without reaching the next sample (t = "
                       "%.6g s): the step size collapsed to %.3g s (%ld convergence failures since "
                       "the last restart), as at a discontinuity of the model (a switch, a table's "
                       "end, atan2's branch cut at +-180 deg) or where it leaves its domain",
                       t, RT_SIM_MAX_STEPS_PER_SAMPLE, next_sample, h, ncf);
}

/* The loop: one CVODE step at a time, samples by interpolation, restarts at jumps. */
static int integrate(aerolin_sim *s, const aerolin_sim_options *o, int rows, int njumps,
                     run_stats *st, int *stop, double *t_end)
{
    double tol = 1e-9 * o->dt, t = 0.0;
    int jn = 0, k = 1, rc;
    long at_sample = 0; /* steps when the last sample was taken */
    int last_k = 1;
    double *y = N_VGetArrayPointer(s->y);
    double tstop = njumps > 0 ? s->jumps[0] : o->duration;
    if ((rc = restart(s, 0.0, tstop, njumps > 0 ? s->jumps[0] : HUGE_VAL)) != AEROLIN_OK)
        return *stop = AEROLIN_SIM_SOLVER, rc;
    while (k < rows) {
        s->rhs_status = AEROLIN_OK;
        int flag = CVode(s->cvode, tstop, s->y, &t, CV_ONE_STEP);
        *t_end = t;
        if (flag < 0)
            return solver_failed(s, flag, t, stop);
        for (int i = 0; i < s->nx; i++)
            if (!isfinite(y[i]))
                return *stop = AEROLIN_SIM_NONFINITE,
                       rt_sim_fail(s, AEROLIN_NONFINITE, "at t = %.6g s: state %s is %s", t,
                                   s->m->state_names[i], isnan(y[i]) ? "NaN" : "Inf");
        int reached = flag == CV_TSTOP_RETURN || t >= tstop - tol;
        double upto = reached ? tstop - tol : t;
        for (double ts; k < rows && (ts = sample_time(k, rows, o->dt, o->duration)) <= upto; k++) {
            if (CVodeGetDky(s->cvode, ts, 0, s->dky) != CV_SUCCESS)
                return *stop = AEROLIN_SIM_SOLVER,
                       rt_sim_fail(s, AEROLIN_NOT_CONVERGED, "CVodeGetDky at t = %.6g s: %s", ts,
                                   s->cv_message);
            if ((rc = record(s, k, ts, N_VGetArrayPointer(s->dky))) != AEROLIN_OK)
                return *stop = stop_of(rc), rc;
        }
        if (reached) {
            t = tstop;
            /* a sample on the stop time takes the state there and the inputs right of it */
            for (double ts; k < rows && (ts = sample_time(k, rows, o->dt, o->duration)) <= tstop + tol; k++)
                if ((rc = record(s, k, ts, y)) != AEROLIN_OK)
                    return *stop = stop_of(rc), rc;
            if (jn >= njumps)
                break;
            add_counters(s, st);
            st->restarts++;
            jn++;
            tstop = jn < njumps ? s->jumps[jn] : o->duration;
            if ((rc = restart(s, t, tstop, jn < njumps ? s->jumps[jn] : HUGE_VAL)) != AEROLIN_OK)
                return *stop = AEROLIN_SIM_SOLVER, rc;
        }
        long nst = 0;
        CVodeGetNumSteps(s->cvode, &nst);
        if (k > last_k)
            at_sample = st->steps + nst, last_k = k;
        else if (st->steps + nst - at_sample > RT_SIM_MAX_STEPS_PER_SAMPLE)
            return *stop = AEROLIN_SIM_SOLVER,
                   stalled(s, t, sample_time(k, rows, o->dt, o->duration));
        if (st->steps + nst > o->max_steps)
            return *stop = AEROLIN_SIM_SOLVER,
                   rt_sim_fail(s, AEROLIN_NOT_CONVERGED, "at t = %.6g s: more than %ld steps", t,
                               o->max_steps);
    }
    *t_end = o->duration;
    return AEROLIN_OK;
}

/* Moves the columns together when the run stopped early (ld = capacity -> ld = rows). */
static void compact(aerolin_sim *s)
{
    if (s->rows == s->capacity || s->rows == 0)
        return;
    for (int c = 1; c < s->cols; c++)
        memmove(s->data + (size_t)c * (size_t)s->rows, s->data + (size_t)c * (size_t)s->capacity,
                sizeof(double) * (size_t)s->rows);
}

static int prepare(aerolin_sim *s, const double *x0, const double *u0, const double *p,
                   const aerolin_sim_options *o, int *rows)
{
    int rc;
    if (!x0 || (s->nu > 0 && !u0) || !o)
        return rt_sim_fail(s, AEROLIN_ERR_ARGUMENT, "missing x0, u0 or options");
    if ((rc = check_options(s, o, rows)) != AEROLIN_OK)
        return rc;
    s->table_margin = isfinite(o->table_margin) ? o->table_margin : -1.0;
    if (!p)
        p = s->m->param_defaults;
    if ((rc = rt_check_args(s->ws, x0, u0, p)) != AEROLIN_OK)
        return rt_sim_fail(s, rc, "initial point: %s", aerolin_ws_message(s->ws));
    if ((rc = reserve(s, *rows)) != AEROLIN_OK)
        return rc;
    if (s->nu)
        memcpy(s->u0, u0, sizeof(double) * (size_t)s->nu);
    if (s->np)
        memcpy(s->p, p, sizeof(double) * (size_t)s->np);
    double *atol = N_VGetArrayPointer(s->atol), *y = N_VGetArrayPointer(s->y);
    for (int i = 0; i < s->nx; i++) {
        y[i] = x0[i];
        atol[i] = o->atol > 0.0 ? o->atol : o->rtol * fmax(fabs(x0[i]), s->ws->scale_x[i]);
    }
    memset(s->xd_guess, 0, sizeof(double) * (size_t)s->nx);
    if (CVodeSVtolerances(s->cvode, o->rtol, s->atol) != CV_SUCCESS ||
        CVodeSetMaxStep(s->cvode, o->max_step) != CV_SUCCESS ||
        CVodeSetMaxNumSteps(s->cvode, -1) != CV_SUCCESS)
        return rt_sim_fail(s, AEROLIN_ERR_VALUE, "CVODE options: %s", s->cv_message);
    return AEROLIN_OK;
}

int aerolin_sim_run(aerolin_sim *s, const double *x0, const double *u0, const double *p,
                    const aerolin_sim_options *opts, aerolin_sim_result *out)
{
    if (!s || !out)
        return s ? rt_sim_fail(s, AEROLIN_ERR_ARGUMENT, "no result struct") : AEROLIN_ERR_ARGUMENT;
    s->message[0] = s->cv_message[0] = '\0';
    s->rows = 0;
    s->model_f_calls = s->model_jac_calls = 0;
    run_stats st = {0};
    int rows = 0, stop = AEROLIN_SIM_SOLVER, njumps = 0, rc;
    double t_end = 0.0;
    if ((rc = prepare(s, x0, u0, p, opts, &rows)) == AEROLIN_OK) {
        njumps = collect_jumps(s, opts->duration, 1e-9 * opts->dt);
        s->segment_end = njumps > 0 ? s->jumps[0] : HUGE_VAL;
        rc = record(s, 0, 0.0, x0);
        if (rc != AEROLIN_OK) {
            stop = stop_of(rc);
        } else {
            if ((rc = integrate(s, opts, rows, njumps, &st, &stop, &t_end)) == AEROLIN_OK)
                stop = AEROLIN_SIM_DONE;
            add_counters(s, &st);
        }
    }
    if (rc == AEROLIN_OK)
        s->message[0] = '\0';
    compact(s);
    *out = (aerolin_sim_result){
        .status = rc, .stop = stop, .t_end = t_end, .rows = s->rows, .cols = s->cols,
        .data = s->data, .col_names = s->col_names, .col_units = s->col_units,
        .col_state = 1, .col_output = 1 + s->nx, .col_input = 1 + s->nx + s->ny,
        .message = s->message, .steps = st.steps, .rhs_evals = st.rhs, .jac_evals = st.jac,
        .lin_setups = st.setups, .newton_iters = st.newton, .error_test_fails = st.etf,
        .conv_fails = st.ncf, .restarts = st.restarts,
        .model_f_calls = s->model_f_calls, .model_jac_calls = s->model_jac_calls};
    return rc;
}
