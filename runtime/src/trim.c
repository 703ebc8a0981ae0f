/* trim.c - the trim problem (free variables, equations) and its damped Newton / Levenberg-Marquardt solver. */
#include "rt_internal.h"

#include <ctype.h>
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

enum { EQ_XDOT, EQ_OUTPUT, EQ_QUANTITY };
enum { Q_V, Q_ALPHA, Q_BETA, Q_GAMMA, Q_TURN_RATE, Q_COUNT };
static const char *const quantity_names[Q_COUNT] = {"V", "alpha", "beta", "gamma", "turn_rate"};
/* The standard states the built-in quantities read, in this order. */
enum { S_U, S_V, S_W, S_P, S_Q, S_R, S_PHI, S_THETA, S_COUNT };
static const char *const standard_states[S_COUNT] = {"u", "v", "w", "p", "q", "r", "phi", "theta"};

#define LAMBDA_START 1e-3  /* first Marquardt damping after a rejected Newton step */
#define LAMBDA_MAX 1e16    /* beyond this the step is nil: no decrease is possible */
#define LAMBDA_NEWTON 1e-10 /* below this, back to pure Newton steps */
#define SINGULAR_RCOND 1e-10
#define MAX_WARNINGS 16    /* breakpoint warnings kept in a report (the last may say "N more") */
#define WARNING_SIZE 192

struct aerolin_trim {
    aerolin_ws *ws;
    const aerolin_model *m;
    int nx, nu, ny, np;
    int cap_free, cap_eq;
    void *block;
    int kind;
    aerolin_trim_condition cond;
    int std_index[S_COUNT]; /* -1 if the model lacks the state */

    int nfree;
    const char **fname;
    int *fkind, *findex, *fat, *active;
    double *flo, *fhi, *fscale_user, *fscale, *finit, *fval, *ftrial;

    int neq;
    int *ekind, *eindex;
    const char **ename;
    char *elabels;
    size_t label_size;
    double *etarget, *escale_user, *escale, *evalue, *eres;

    double *x, *u, *p;             /* the point being evaluated */
    double *r, *rtrial, *rplus, *rminus, *rs;
    double *J, *Js, *M, *lu, *step, *grad, *qgrad;
    double *sv, *svd_a, *svd_u, *svd_vt, *svd_work, *gecon_work;
    int svd_lwork;
    int *ipiv, *iwork;
    char message[RT_MESSAGE_SIZE];
    char eval_message[RT_MESSAGE_SIZE];
    const char *problem; /* the named problem set up, or NULL */
    int nwarnings;
    const char *warning_ptr[MAX_WARNINGS];
    char warning_text[MAX_WARNINGS][WARNING_SIZE];
};

/* Shared with trim_kinds.c (which builds problems through the public API). */
RT_HIDDEN void rt_trim_note_kind(aerolin_trim *t, int kind, const aerolin_trim_condition *c);
RT_HIDDEN void rt_trim_note_problem(aerolin_trim *t, const char *name);

static int tfail(aerolin_trim *t, int status, const char *fmt, ...) RT_PRINTF(3, 4);
static int tfail(aerolin_trim *t, int status, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(t->message, sizeof t->message, fmt, ap);
    va_end(ap);
    return rt_fail(t->ws, status, "%s", t->message);
}

/* ---- creation: one block carved like the workspace's ------------------------ */

typedef struct carver {
    char *base;
    size_t used;
} carver;

static void *carve(carver *c, size_t bytes)
{
    size_t at = (c->used + 15) & ~(size_t)15;
    c->used = at + (bytes ? bytes : 1);
    return c->base ? c->base + at : NULL;
}

#define DOUBLES(c, n) ((double *)carve((c), sizeof(double) * (size_t)(n)))
#define INTS(c, n) ((int *)carve((c), sizeof(int) * (size_t)(n)))

static void layout(aerolin_trim *t, carver *c)
{
    size_t nf = (size_t)t->cap_free, ne = (size_t)t->cap_eq, nn = nf * nf;
    t->fname = carve(c, sizeof(const char *) * nf);
    t->fkind = INTS(c, nf);
    t->findex = INTS(c, nf);
    t->fat = INTS(c, nf);
    t->active = INTS(c, nf);
    t->flo = DOUBLES(c, nf);
    t->fhi = DOUBLES(c, nf);
    t->fscale_user = DOUBLES(c, nf);
    t->fscale = DOUBLES(c, nf);
    t->finit = DOUBLES(c, nf);
    t->fval = DOUBLES(c, nf);
    t->ftrial = DOUBLES(c, nf);
    t->ekind = INTS(c, ne);
    t->eindex = INTS(c, ne);
    t->ename = carve(c, sizeof(const char *) * ne);
    t->elabels = carve(c, t->label_size * ne);
    t->etarget = DOUBLES(c, ne);
    t->escale_user = DOUBLES(c, ne);
    t->escale = DOUBLES(c, ne);
    t->evalue = DOUBLES(c, ne);
    t->eres = DOUBLES(c, ne);
    t->x = DOUBLES(c, t->nx);
    t->u = DOUBLES(c, t->nu);
    t->p = DOUBLES(c, t->np);
    /* Solving requires neq == nfree, so square cap_free buffers suffice. */
    t->r = DOUBLES(c, nf);
    t->rtrial = DOUBLES(c, nf);
    t->rplus = DOUBLES(c, nf);
    t->rminus = DOUBLES(c, nf);
    t->rs = DOUBLES(c, nf);
    t->J = DOUBLES(c, nn);
    t->Js = DOUBLES(c, nn);
    t->M = DOUBLES(c, nn);
    t->lu = DOUBLES(c, nn);
    t->step = DOUBLES(c, nf);
    t->grad = DOUBLES(c, nf);
    t->qgrad = DOUBLES(c, t->nx);
    t->sv = DOUBLES(c, nf);
    t->svd_a = DOUBLES(c, nn);
    t->svd_u = DOUBLES(c, nn);
    t->svd_vt = DOUBLES(c, nn);
    t->svd_work = DOUBLES(c, t->svd_lwork);
    t->gecon_work = DOUBLES(c, 4 * nf);
    t->ipiv = INTS(c, nf);
    t->iwork = INTS(c, nf);
}

/* dgesvd's workspace for the largest square system, both singular vector sets. */
static int query_dgesvd(int n)
{
    double a = 0, s = 0, u = 0, vt = 0, opt = 0;
    lapack_int info = LAPACKE_dgesvd_work(LAPACK_COL_MAJOR, 'A', 'A', n, n, &a, n, &s, &u, n, &vt,
                                          n, &opt, -1);
    int lwork = info == 0 ? (int)opt : 0;
    return lwork < 5 * n ? 5 * n : lwork;
}

aerolin_trim *aerolin_trim_create(aerolin_ws *ws)
{
    if (!ws)
        return NULL;
    const aerolin_model *m = ws->m;
    aerolin_trim *t = ws->alloc(ws->alloc_ud, NULL, sizeof *t);
    if (!t) {
        rt_fail(ws, AEROLIN_ERR_NOMEM, "out of memory creating a trim problem for model %s",
                m->name);
        return NULL;
    }
    memset(t, 0, sizeof *t);
    t->ws = ws;
    t->m = m;
    t->nx = m->nx;
    t->nu = m->nu;
    t->ny = m->ny;
    t->np = m->np;
    t->cap_free = m->nx + m->nu + m->np;
    t->cap_eq = m->nx + m->ny + Q_COUNT;
    size_t longest = 10;
    for (int i = 0; i < m->nx; i++)
        if (strlen(m->state_names[i]) + 5 > longest)
            longest = strlen(m->state_names[i]) + 5;
    for (int i = 0; i < m->ny; i++)
        if (strlen(m->output_names[i]) > longest)
            longest = strlen(m->output_names[i]);
    t->label_size = longest + 1;
    t->svd_lwork = query_dgesvd(t->cap_free);
    carver c = {NULL, 0};
    layout(t, &c);
    t->block = ws->alloc(ws->alloc_ud, NULL, c.used);
    if (!t->block) {
        ws->alloc(ws->alloc_ud, t, 0);
        rt_fail(ws, AEROLIN_ERR_NOMEM, "out of memory creating a trim problem for model %s",
                m->name);
        return NULL;
    }
    memset(t->block, 0, c.used);
    carver real = {t->block, 0};
    layout(t, &real);
    for (int k = 0; k < S_COUNT; k++) {
        int kind = -1, index = -1;
        if (aerolin_find_name(m, standard_states[k], &kind, &index) != AEROLIN_OK ||
            kind != AEROLIN_KIND_STATE)
            index = -1;
        t->std_index[k] = index;
    }
    aerolin_trim_clear(t);
    return t;
}

void aerolin_trim_free(aerolin_trim *t)
{
    if (!t)
        return;
    aerolin_ws *ws = t->ws;
    ws->alloc(ws->alloc_ud, t->block, 0);
    ws->alloc(ws->alloc_ud, t, 0);
}

aerolin_ws *aerolin_trim_ws(aerolin_trim *t) { return t ? t->ws : NULL; }

void aerolin_trim_clear(aerolin_trim *t)
{
    t->nfree = 0;
    t->neq = 0;
    t->kind = AEROLIN_TRIM_GENERAL;
    aerolin_trim_condition_init(&t->cond);
    t->message[0] = '\0';
    t->problem = NULL;
}

void rt_trim_note_kind(aerolin_trim *t, int kind, const aerolin_trim_condition *c)
{
    t->kind = kind;
    if (c)
        t->cond = *c;
}

void rt_trim_note_problem(aerolin_trim *t, const char *name) { t->problem = name; }

/* ---- problem definition ------------------------------------------------------ */

static int find_free(const aerolin_trim *t, const char *name)
{
    for (int j = 0; j < t->nfree; j++)
        if (strcmp(t->fname[j], name) == 0)
            return j;
    return -1;
}

static int check_bounds(aerolin_trim *t, const char *name, double lower, double upper)
{
    if (isnan(lower) || isnan(upper) || lower > upper || lower == HUGE_VAL || upper == -HUGE_VAL)
        return tfail(t, AEROLIN_ERR_VALUE, "free variable %s: bad bounds [%g, %g]", name, lower,
                     upper);
    return AEROLIN_OK;
}

int aerolin_trim_add_free(aerolin_trim *t, const char *name, double lower, double upper)
{
    if (!t || !name)
        return t ? tfail(t, AEROLIN_ERR_ARGUMENT, "no free variable name") : AEROLIN_ERR_ARGUMENT;
    int kind, index;
    if (aerolin_find_name(t->m, name, &kind, &index) != AEROLIN_OK)
        return tfail(t, AEROLIN_ERR_UNKNOWN,
                     "trim: unknown variable '%s' (not a state, input or parameter of model %s)",
                     name, t->m->name);
    if (find_free(t, name) >= 0)
        return tfail(t, AEROLIN_ERR_ARGUMENT, "trim: %s is already a free variable", name);
    int rc = check_bounds(t, name, lower, upper);
    if (rc != AEROLIN_OK)
        return rc;
    int j = t->nfree++;
    const char *const *names = kind == AEROLIN_KIND_STATE   ? t->m->state_names
                               : kind == AEROLIN_KIND_INPUT ? t->m->input_names
                                                            : t->m->param_names;
    t->fname[j] = names[index];
    t->fkind[j] = kind;
    t->findex[j] = index;
    t->flo[j] = lower;
    t->fhi[j] = upper;
    t->fscale_user[j] = 0.0;
    return AEROLIN_OK;
}

int aerolin_trim_set_bounds(aerolin_trim *t, const char *name, double lower, double upper)
{
    if (!t || !name)
        return AEROLIN_ERR_ARGUMENT;
    int j = find_free(t, name);
    if (j < 0)
        return tfail(t, AEROLIN_ERR_UNKNOWN, "trim: %s is not a free variable", name);
    int rc = check_bounds(t, name, lower, upper);
    if (rc != AEROLIN_OK)
        return rc;
    t->flo[j] = lower;
    t->fhi[j] = upper;
    return AEROLIN_OK;
}

static int add_equation(aerolin_trim *t, int kind, int index, double target)
{
    char label[RT_MESSAGE_SIZE];
    if (kind == EQ_XDOT)
        snprintf(label, sizeof label, "der(%s)", t->m->state_names[index]);
    else
        snprintf(label, sizeof label, "%s",
                 kind == EQ_OUTPUT ? t->m->output_names[index] : quantity_names[index]);
    if (!isfinite(target))
        return tfail(t, AEROLIN_ERR_VALUE, "trim: target of %s is not finite", label);
    for (int i = 0; i < t->neq; i++)
        if (t->ekind[i] == kind && t->eindex[i] == index)
            return tfail(t, AEROLIN_ERR_ARGUMENT, "trim: equation %s is already there", label);
    int i = t->neq++;
    t->ekind[i] = kind;
    t->eindex[i] = index;
    t->etarget[i] = target;
    t->escale_user[i] = 0.0;
    char *slot = t->elabels + (size_t)i * t->label_size;
    snprintf(slot, t->label_size, "%s", label);
    t->ename[i] = slot;
    return AEROLIN_OK;
}

int aerolin_trim_add_xdot(aerolin_trim *t, const char *state, double target)
{
    if (!t || !state)
        return AEROLIN_ERR_ARGUMENT;
    for (int i = 0; i < t->nx; i++)
        if (strcmp(t->m->state_names[i], state) == 0)
            return add_equation(t, EQ_XDOT, i, target);
    return tfail(t, AEROLIN_ERR_UNKNOWN, "trim: der(%s): '%s' is not a state of model %s", state,
                 state, t->m->name);
}

int aerolin_trim_add_target(aerolin_trim *t, const char *name, double target)
{
    if (!t || !name)
        return AEROLIN_ERR_ARGUMENT;
    for (int i = 0; i < t->ny; i++)
        if (strcmp(t->m->output_names[i], name) == 0)
            return add_equation(t, EQ_OUTPUT, i, target);
    for (int q = 0; q < Q_COUNT; q++)
        if (strcmp(quantity_names[q], name) == 0)
            return add_equation(t, EQ_QUANTITY, q, target);
    return tfail(t, AEROLIN_ERR_UNKNOWN,
                 "trim: unknown target '%s' (not an output of model %s, nor V, alpha, beta, "
                 "gamma or turn_rate)",
                 name, t->m->name);
}

int aerolin_trim_set_scale(aerolin_trim *t, const char *label, double scale)
{
    if (!t || !label)
        return AEROLIN_ERR_ARGUMENT;
    if (!(scale > 0.0) || !isfinite(scale))
        return tfail(t, AEROLIN_ERR_VALUE, "trim: scale of %s must be positive and finite", label);
    int j = find_free(t, label);
    if (j >= 0) {
        t->fscale_user[j] = scale;
        return AEROLIN_OK;
    }
    for (int i = 0; i < t->neq; i++)
        if (strcmp(t->ename[i], label) == 0) {
            t->escale_user[i] = scale;
            return AEROLIN_OK;
        }
    return tfail(t, AEROLIN_ERR_UNKNOWN, "trim: %s is neither a free variable nor an equation",
                 label);
}

/* ---- evaluation ---------------------------------------------------------------- */

/* A built-in quantity and (grad != NULL) its gradient with respect to the states. */
static int quantity(aerolin_trim *t, int which, const double *x, double *value, double *grad)
{
    double s[S_COUNT], g[S_COUNT];
    for (int k = 0; k < S_COUNT; k++) {
        s[k] = t->std_index[k] >= 0 ? x[t->std_index[k]] : 0.0;
        g[k] = 0.0;
    }
    double u = s[S_U], v = s[S_V], w = s[S_W];
    double V2 = u * u + v * v + w * w, V = sqrt(V2), uw2 = u * u + w * w, uw = sqrt(uw2);
    double val = 0.0;
    switch (which) {
    case Q_V:
        val = V;
        g[S_U] = u / V, g[S_V] = v / V, g[S_W] = w / V;
        break;
    case Q_ALPHA:
        val = atan2(w, u);
        g[S_U] = -w / uw2, g[S_W] = u / uw2;
        break;
    case Q_BETA:
        val = asin(v / V);
        g[S_U] = -u * v / (V2 * uw), g[S_V] = uw / V2, g[S_W] = -w * v / (V2 * uw);
        break;
    case Q_GAMMA: {
        double sth = sin(s[S_THETA]), cth = cos(s[S_THETA]);
        double sph = sin(s[S_PHI]), cph = cos(s[S_PHI]);
        double hdot = u * sth - v * sph * cth - w * cph * cth, ratio = hdot / V;
        double dh[S_COUNT] = {0};
        dh[S_U] = sth, dh[S_V] = -sph * cth, dh[S_W] = -cph * cth;
        dh[S_PHI] = -v * cph * cth + w * sph * cth;
        dh[S_THETA] = u * cth + v * sph * sth + w * cph * sth;
        double dV[S_COUNT] = {0};
        dV[S_U] = u / V, dV[S_V] = v / V, dV[S_W] = w / V;
        double root = sqrt(1.0 - ratio * ratio);
        val = asin(ratio);
        for (int k = 0; k < S_COUNT; k++)
            g[k] = (dh[k] / V - hdot * dV[k] / V2) / root;
        break;
    }
    case Q_TURN_RATE: {
        double sph = sin(s[S_PHI]), cph = cos(s[S_PHI]), cth = cos(s[S_THETA]);
        double num = s[S_Q] * sph + s[S_R] * cph;
        val = num / cth;
        g[S_Q] = sph / cth, g[S_R] = cph / cth;
        g[S_PHI] = (s[S_Q] * cph - s[S_R] * sph) / cth;
        g[S_THETA] = num * sin(s[S_THETA]) / (cth * cth);
        break;
    }
    default: break;
    }
    int finite = isfinite(val);
    for (int k = 0; k < S_COUNT; k++)
        finite = finite && isfinite(g[k]);
    if (!finite)
        return rt_fail(t->ws, AEROLIN_NONFINITE,
                       "built-in %s is not finite at u=%g v=%g w=%g (V = %g)",
                       quantity_names[which], u, v, w, V);
    *value = val;
    if (grad) {
        for (int i = 0; i < t->nx; i++)
            grad[i] = 0.0;
        for (int k = 0; k < S_COUNT; k++)
            if (t->std_index[k] >= 0)
                grad[t->std_index[k]] = g[k];
    }
    return AEROLIN_OK;
}

/* Copies the workspace's current point into t->x/u/p. */
static void copy_ws_point(aerolin_trim *t)
{
    memcpy(t->x, aerolin_ws_x(t->ws), sizeof(double) * (size_t)t->nx);
    if (t->nu)
        memcpy(t->u, aerolin_ws_u(t->ws), sizeof(double) * (size_t)t->nu);
    if (t->np)
        memcpy(t->p, aerolin_ws_p(t->ws), sizeof(double) * (size_t)t->np);
}

/* The workspace's point with the free variables set to z, into t->x/u/p. */
static void load_point(aerolin_trim *t, const double *z)
{
    copy_ws_point(t);
    for (int j = 0; j < t->nfree; j++) {
        double *target = t->fkind[j] == AEROLIN_KIND_STATE   ? t->x
                         : t->fkind[j] == AEROLIN_KIND_INPUT ? t->u
                                                             : t->p;
        target[t->findex[j]] = z[j];
    }
}

/* Residuals r = value - target at z; lin receives the linearisation there. */
static int eval_residual(aerolin_trim *t, const double *z, double *r, aerolin_linear *lin)
{
    load_point(t, z);
    int rc = aerolin_linearize_at(t->ws, t->x, t->u, t->p, lin);
    if (rc != AEROLIN_OK)
        return rc;
    for (int i = 0; i < t->neq; i++) {
        double value = 0.0;
        switch (t->ekind[i]) {
        case EQ_XDOT: value = lin->xd[t->eindex[i]]; break;
        case EQ_OUTPUT: value = lin->y[t->eindex[i]]; break;
        default:
            if ((rc = quantity(t, t->eindex[i], t->x, &value, NULL)) != AEROLIN_OK)
                return rc;
        }
        r[i] = value - t->etarget[i];
    }
    return AEROLIN_OK;
}

/* The Jacobian dr/dz (neq x nfree) at z, whose linearisation lin is current:
 * state and input columns from A, B, C, D and the quantities' gradients,
 * parameter columns by central differences (which overwrite lin). */
static int eval_jacobian(aerolin_trim *t, const double *z, const aerolin_linear *lin, double *J)
{
    int n = t->neq, nx = t->nx, ny = t->ny, rc;
    for (int i = 0; i < n; i++) {
        int e = t->eindex[i];
        if (t->ekind[i] == EQ_QUANTITY) {
            double dummy;
            load_point(t, z);
            if ((rc = quantity(t, e, t->x, &dummy, t->qgrad)) != AEROLIN_OK)
                return rc;
        }
        for (int j = 0; j < t->nfree; j++) {
            int c = t->findex[j];
            double d = 0.0;
            if (t->fkind[j] == AEROLIN_KIND_STATE)
                d = t->ekind[i] == EQ_XDOT     ? lin->A[e + c * nx]
                    : t->ekind[i] == EQ_OUTPUT ? lin->C[e + c * ny]
                                               : t->qgrad[c];
            else if (t->fkind[j] == AEROLIN_KIND_INPUT)
                d = t->ekind[i] == EQ_XDOT     ? lin->B[e + c * nx]
                    : t->ekind[i] == EQ_OUTPUT ? lin->D[e + c * ny]
                                               : 0.0;
            J[i + j * n] = d;
        }
    }
    for (int j = 0; j < t->nfree; j++) {
        if (t->fkind[j] != AEROLIN_KIND_PARAM)
            continue;
        aerolin_linear scratch;
        double zj = z[j], h = cbrt(DBL_EPSILON) * t->fscale[j];
        volatile double up = zj + h;
        h = up - zj;
        memcpy(t->ftrial, z, sizeof(double) * (size_t)t->nfree);
        t->ftrial[j] = zj + h;
        if ((rc = eval_residual(t, t->ftrial, t->rplus, &scratch)) != AEROLIN_OK)
            return rc;
        t->ftrial[j] = zj - h;
        if ((rc = eval_residual(t, t->ftrial, t->rminus, &scratch)) != AEROLIN_OK)
            return rc;
        for (int i = 0; i < n; i++) {
            double d = (t->rplus[i] - t->rminus[i]) / (2.0 * h);
            if (!isfinite(d))
                return rt_fail(t->ws, AEROLIN_NONFINITE,
                               "d %s / d %s (central difference) is not finite", t->ename[i],
                               t->fname[j]);
            J[i + j * n] = d;
        }
    }
    return AEROLIN_OK;
}

/* ---- the solver ------------------------------------------------------------------ */

void aerolin_trim_options_init(aerolin_trim_options *o)
{
    o->max_iterations = 100;
    o->tolerance = 1e-10;
    o->log = NULL;
}

static double clamp(double v, double lo, double hi) { return v < lo ? lo : v > hi ? hi : v; }

static double max_scaled(const aerolin_trim *t, const double *r, int *worst)
{
    double best = -1.0;
    for (int i = 0; i < t->neq; i++) {
        double s = fabs(r[i]) / t->escale[i];
        if (s > best) {
            best = s;
            if (worst)
                *worst = i;
        }
    }
    return best < 0.0 ? 0.0 : best;
}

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

/* Singular values (and vectors) of Js into sv, svd_u, svd_vt; the condition number. */
static double condition(aerolin_trim *t)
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
static void append_names(char *buf, size_t size, const double *weight, int n, int stride,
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
static void describe_failure(aerolin_trim *t, int status, double cond, double tol, int iterations)
{
    int n = t->neq, worst = 0;
    double scaled = max_scaled(t, t->r, &worst);
    double value = t->r[worst] + t->etarget[worst];
    char *msg = t->message;
    size_t size = sizeof t->message;
    if (t->etarget[worst] == 0.0)
        snprintf(msg, size, "trim failed: %s = %.6g did not vanish", t->ename[worst], value);
    else
        snprintf(msg, size, "trim failed: %s = %.6g did not reach %.6g", t->ename[worst], value,
                 t->etarget[worst]);
    size_t len = strlen(msg);
    snprintf(msg + len, size - len,
             " (scaled residual %.3g > %.3g after %d iteration%s); free variables involved: ",
             scaled, tol, iterations, iterations == 1 ? "" : "s");
    len = strlen(msg);
    append_names(msg, size, t->Js + worst, n, n, t->fname, 1e-3);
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
        append_names(msg, size, t->svd_vt + (n - 1), n, n, t->fname, 0.1);
        len = strlen(msg);
        snprintf(msg + len, size - len, ", leaving ");
        append_names(msg, size, t->svd_u + (size_t)(n - 1) * (size_t)n, n, 1, t->ename, 0.1);
        len = strlen(msg);
        snprintf(msg + len, size - len, " uncontrolled");
    } else if (status != AEROLIN_TRIM_NOT_CONVERGED) {
        len = strlen(msg);
        snprintf(msg + len, size - len, "; the model failed on the steps towards a solution: %s",
                 t->eval_message);
    }
}

static void fill_report(aerolin_trim *t, int status, int evaluated, int iterations,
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
        .max_scaled_residual = evaluated ? max_scaled(t, t->r, NULL) : 0.0,
        .evaluated = evaluated, .iterations = iterations, .evaluations = evaluations,
        .condition_number = cond, .message = t->message, .have_linear = 0,
        .problem = t->problem, .nwarnings = 0, .warnings = t->warning_ptr};
}

/* The warnings about the trim point lin: lookup arguments on a breakpoint where a
 * table's derivative jumps (the linearisation there is one of the one-sided ones). */
static void breakpoint_warnings(aerolin_trim *t, const aerolin_linear *lin)
{
    const aerolin_model *m = t->m;
    t->nwarnings = 0;
    if (m->abi_version < 2 || !m->breakpoint_hits)
        return;
    aerolin_breakpoint_hit hits[MAX_WARNINGS];
    int n = m->breakpoint_hits(lin->x, lin->xd, lin->u, lin->p, hits, MAX_WARNINGS);
    int shown = n > MAX_WARNINGS ? MAX_WARNINGS - 1 : n;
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
    copy_ws_point(t);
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
            fill_report(t, AEROLIN_ERR_VALUE, 0, 0, 0, HUGE_VAL, out);
            return tfail(t, AEROLIN_ERR_VALUE, "trim: initial value of %s is not finite",
                         t->fname[j]);
        }
    }
    if (n == 0 || t->neq != n) {
        char fl[RT_MESSAGE_SIZE / 2], el[RT_MESSAGE_SIZE / 2];
        list_names(fl, sizeof fl, t->fname, n);
        list_names(el, sizeof el, t->ename, t->neq);
        rc = tfail(t, AEROLIN_ERR_TRIM_SHAPE,
                   "trim: %d equation%s (%s) but %d free variable%s (%s): a trim needs as many "
                   "of each",
                   t->neq, t->neq == 1 ? "" : "s", el, n, n == 1 ? "" : "s", fl);
        fill_report(t, rc, 0, 0, 0, HUGE_VAL, out);
        return rc;
    }
    sv->evaluations = 1;
    if ((rc = eval_residual(t, t->fval, t->r, &sv->lin)) != AEROLIN_OK ||
        (rc = eval_jacobian(t, t->fval, &sv->lin, t->J)) != AEROLIN_OK) {
        char why[RT_MESSAGE_SIZE];
        snprintf(why, sizeof why, "%s", aerolin_ws_message(t->ws));
        fill_report(t, rc, 0, 0, sv->evaluations, HUGE_VAL, out);
        return tfail(t, rc, "trim failed at the initial guess: %s", why);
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
    int rc = eval_residual(t, t->ftrial, t->rtrial, &sv->lin);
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
    int rc = eval_jacobian(t, t->fval, &sv->lin, t->J);
    if (rc != AEROLIN_OK) {
        char why[RT_MESSAGE_SIZE];
        snprintf(why, sizeof why, "%s", aerolin_ws_message(t->ws));
        return tfail(t, rc, "trim failed: the Jacobian could not be evaluated: %s", why);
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
    while (!(converged = max_scaled(t, t->r, NULL) <= sv.tol) && sv.iterations < max_iter) {
        sv.iterations++;
        int verdict = iterate(t, &sv, &lambda);
        if (opts->log)
            fprintf(opts->log, "trim %3d: max|r/s| %.3e  lambda %.1e  %s\n", sv.iterations,
                    max_scaled(t, t->r, NULL), lambda, verdict == 1 ? "accepted" : "stalled");
        if (verdict != 1 && verdict != 0) {
            fill_report(t, verdict, 1, sv.iterations, sv.evaluations, HUGE_VAL, out);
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
        if (!inside || newton_step(t) != 0 || try_step(t, &sv, &phi_trial) != 1)
            break;
        if ((rc = accept_step(t, &sv, phi_trial)) != AEROLIN_OK) {
            fill_report(t, rc, 1, sv.iterations, sv.evaluations, HUGE_VAL, out);
            return rc;
        }
    }

    double cond = condition(t);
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
        describe_failure(t, status, cond, sv.tol, sv.iterations);
        rt_fail(t->ws, status, "%s", t->message);
        fill_report(t, status, 1, sv.iterations, sv.evaluations, cond, out);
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
        append_names(t->message, sizeof t->message, t->svd_vt + (n - 1), n, n, t->fname, 0.1);
    }
    fill_report(t, AEROLIN_OK, 1, sv.iterations, sv.evaluations, cond, out);
    if (out) {
        rc = aerolin_linearize(t->ws, &out->linear);
        out->have_linear = rc == AEROLIN_OK;
        if (out->have_linear) {
            breakpoint_warnings(t, &out->linear);
            out->nwarnings = t->nwarnings;
        }
    }
    return AEROLIN_OK;
}
