/* diff.c - forward-mode chain-rule differentiation over the model's definitions -> aero_derived. */
#include <stdlib.h>
#include <string.h>
#include "core/core.h"

/* Columns of the variables the Jacobians are taken against: states 0..nx-1, xdots nx..2nx-1,
 * inputs 2nx..2nx+nu-1. */
typedef struct dentry {
    int col;
    gx_ex ex;   /* a number, a symbol (variable, def or temp), never a larger expression */
} dentry;

/* The non-zero derivatives of one definition, by ascending column. */
typedef struct dlist {
    int n;
    dentry *e;
} dlist;

/* aero_derived with what aero_expand_defs needs to find the temporaries' expressions again:
 * model.h gives the model no field for them, so each derived set is registered by its model. */
typedef struct derived_impl {
    aero_derived pub;   /* first member: aero_derived * and derived_impl * convert */
    const aero_model *model;
    int cap_temp;
    struct derived_impl *next;
} derived_impl;

static derived_impl *registry;

typedef struct diff_state {
    aero_model *m;
    aero_diag *d;
    derived_impl *dv;
    int nv;             /* number of columns */
    dlist *dd;          /* per def */
    gx_ex *acc;         /* nv scratch accumulators, -1 = nothing yet */
    int *touched;       /* columns with an accumulator, in first-touch order */
    int ntouched;
    gx_ex zero;
    int roles_cap;      /* room in m->roles (grown geometrically: one temp at a time) */
    /* LaTeX of the column symbols (nv, NULL until needed) and of the def whose temporaries are
     * being made (tex_def_of, -1: none): each temporary's LaTeX name uses both, and printing
     * through GiNaC twice per temporary was a fifth of the differentiation. */
    char **tex_col;
    char *tex_def;
    int tex_def_of;
} diff_state;

static int gx_failed(diff_state *s, aero_loc loc, const char *what)
{
    int line, col;
    aero_error(s->d, loc, "%s: %s", what, gx_last_error(s->m->gx, &line, &col));
    return -1;
}

static int column_of(const aero_model *m, aero_symref r)
{
    switch (r.role) {
    case AERO_ROLE_STATE: return r.index;
    case AERO_ROLE_XDOT: return m->nx + r.index;
    case AERO_ROLE_INPUT: return 2 * m->nx + r.index;
    default: return -1;
    }
}

static int accumulate(diff_state *s, int col, gx_ex term)
{
    if (s->acc[col] < 0) {
        s->acc[col] = term;
        s->touched[s->ntouched++] = col;
        return 0;
    }
    s->acc[col] = gx_add(s->m->gx, s->acc[col], term);
    return s->acc[col] < 0 ? -1 : 0;
}

static int cmp_int(const void *a, const void *b)
{
    int x = *(const int *)a, y = *(const int *)b;
    return (x > y) - (x < y);
}

/* Chain rule for one expression: acc[j] = sum over its symbols s of de/ds * D[s][j]. Leaves the
 * touched columns sorted ascending. */
static int chain(diff_state *s, gx_ex e, int self_def, aero_loc loc)
{
    aero_model *m = s->m;
    int nids = gx_symbols_in(m->gx, e, NULL, 0);
    if (nids < 0)
        return gx_failed(s, loc, "cannot list the symbols of an expression");
    int *ids = malloc((size_t)(nids ? nids : 1) * sizeof *ids);
    if (!ids) {
        aero_error(s->d, loc, "out of memory");
        return -1;
    }
    gx_symbols_in(m->gx, e, ids, nids);
    int rc = 0; /* -1: a GiNaC call failed (not yet reported); -2: reported */
    for (int k = 0; k < nids && rc == 0; k++) {
        if (ids[k] < 0 || ids[k] >= m->nsyms) {
            aero_error(s->d, loc, "internal: symbol %d has no role", ids[k]);
            rc = -2;
            break;
        }
        aero_symref r = m->roles[ids[k]];
        int col = column_of(m, r);
        if (r.role == AERO_ROLE_PARAM || (r.role == AERO_ROLE_DEF && r.index < self_def &&
                                          s->dd[r.index].n == 0))
            continue;
        if (r.role == AERO_ROLE_DTEMP || (r.role == AERO_ROLE_DEF && r.index >= self_def)) {
            aero_error(s->d, loc, "internal: '%s' is used before it is differentiated",
                       gx_symbol_name(m->gx, gx_symbol_by_id(m->gx, ids[k])));
            rc = -2;
            break;
        }
        /* Right-hand derivatives at the kinks of sign and abs (shim.h, gx_right_limits): the
         * partial's sign(x) become signr(x), so sign(b)*T(|b|) has slope T'(0+) at b = 0. */
        gx_ex partial = gx_diff(m->gx, e, gx_symbol_by_id(m->gx, ids[k]));
        if (partial >= 0)
            partial = gx_right_limits(m->gx, partial);
        if (partial < 0) {
            rc = -1;
            break;
        }
        if (gx_is_zero(m->gx, partial))
            continue;
        if (col >= 0) {
            rc = accumulate(s, col, partial);
            continue;
        }
        const dlist *dl = &s->dd[r.index];
        for (int t = 0; t < dl->n && rc == 0; t++) {
            gx_ex term = gx_mul(m->gx, partial, dl->e[t].ex);
            rc = term < 0 ? -1 : accumulate(s, dl->e[t].col, term);
        }
    }
    free(ids);
    qsort(s->touched, (size_t)s->ntouched, sizeof *s->touched, cmp_int);
    if (rc == -1)
        gx_failed(s, loc, "differentiation failed");
    return rc ? -1 : 0;
}

static void reset(diff_state *s)
{
    for (int t = 0; t < s->ntouched; t++)
        s->acc[s->touched[t]] = -1;
    s->ntouched = 0;
}

/* Name of column j as in derivative names: the state, the state + "dot", the input. */
static void column_label(const aero_model *m, int col, char *buf, size_t size)
{
    if (col < m->nx)
        snprintf(buf, size, "%s", m->states[col].name);
    else if (col < 2 * m->nx)
        snprintf(buf, size, "%sdot", m->states[col - m->nx].name);
    else
        snprintf(buf, size, "%s", m->inputs[col - 2 * m->nx].name);
}

static gx_ex column_symbol(const aero_model *m, int col)
{
    if (col < m->nx)
        return m->states[col].sym;
    if (col < 2 * m->nx)
        return m->xdots[col - m->nx].sym;
    return m->inputs[col - 2 * m->nx].sym;
}

/* A derivative temporary d_<def>_<var> standing for ex; the name gets a numeric suffix if a model
 * name already has it. */
static gx_ex new_temp(diff_state *s, int def, int col, gx_ex ex)
{
    aero_model *m = s->m;
    derived_impl *dv = s->dv;
    const aero_def *df = &m->defs[def];
    char label[256], name[600], latex[1400];
    column_label(m, col, label, sizeof label);
    if (s->tex_def_of != def || !s->tex_def) {
        free(s->tex_def);
        s->tex_def = gx_to_latex(m->gx, df->var.sym);
        s->tex_def_of = def;
    }
    if (!s->tex_col[col])
        s->tex_col[col] = gx_to_latex(m->gx, column_symbol(m, col));
    const char *tex_def = s->tex_def, *tex_var = s->tex_col[col];
    snprintf(latex, sizeof latex, "\\partial %s/\\partial %s", tex_def ? tex_def : df->var.name,
             tex_var ? tex_var : label);
    if (gx_symbol_count(m->gx) != m->nsyms) {
        aero_error(s->d, df->var.loc, "internal: symbol table and roles disagree");
        return -1;
    }
    gx_ex sym = -1;
    for (int attempt = 1; sym < 0 && attempt < 100; attempt++) {
        if (attempt == 1)
            snprintf(name, sizeof name, "d_%s_%s", df->var.name, label);
        else
            snprintf(name, sizeof name, "d_%s_%s_%d", df->var.name, label, attempt);
        sym = gx_symbol(m->gx, name, latex);
    }
    if (sym < 0)
        return gx_failed(s, df->var.loc, "cannot create a derivative temporary");
    if (dv->pub.ntemp == dv->cap_temp) {
        int cap = dv->cap_temp ? 2 * dv->cap_temp : 64;
        gx_ex *ts = realloc(dv->pub.dtemp_sym, (size_t)cap * sizeof *ts);
        if (ts)
            dv->pub.dtemp_sym = ts;
        gx_ex *te = realloc(dv->pub.dtemp_ex, (size_t)cap * sizeof *te);
        if (te)
            dv->pub.dtemp_ex = te;
        if (!ts || !te) {
            aero_error(s->d, df->var.loc, "out of memory");
            return -1;
        }
        dv->cap_temp = cap;
    }
    if (m->nsyms + 1 > s->roles_cap) {
        int cap = 2 * m->nsyms + 16;
        aero_symref *roles = realloc(m->roles, (size_t)cap * sizeof *roles);
        if (!roles) {
            aero_error(s->d, df->var.loc, "out of memory");
            return -1;
        }
        m->roles = roles;
        s->roles_cap = cap;
    }
    m->roles[m->nsyms].role = AERO_ROLE_DTEMP;
    m->roles[m->nsyms].index = dv->pub.ntemp;
    m->nsyms++;
    dv->pub.dtemp_sym[dv->pub.ntemp] = sym;
    dv->pub.dtemp_ex[dv->pub.ntemp] = ex;
    dv->pub.ntemp++;
    return sym;
}

/* D[def] from the accumulators: numbers and symbols as they are, anything else via a temp. */
static int store_def(diff_state *s, int def)
{
    dlist *dl = &s->dd[def];
    dl->e = malloc((size_t)(s->ntouched ? s->ntouched : 1) * sizeof *dl->e);
    if (!dl->e) {
        aero_error(s->d, s->m->defs[def].var.loc, "out of memory");
        return -1;
    }
    for (int t = 0; t < s->ntouched; t++) {
        int col = s->touched[t];
        gx_ex v = s->acc[col];
        if (gx_is_zero(s->m->gx, v))
            continue;
        gx_kind kind = gx_kind_of(s->m->gx, v);
        if (kind != GX_NUMERIC && kind != GX_SYMBOL)
            v = new_temp(s, def, col, v);
        if (v < 0)
            return -1;
        dl->e[dl->n].col = col;
        dl->e[dl->n].ex = v;
        dl->n++;
    }
    return 0;
}

/* Scatter the accumulators into row `row` of the blocks bx (states), bxd (xdots), bu (inputs),
 * whose column stride is `rows`. */
static void store_row(diff_state *s, int row, int rows, gx_ex *bx, gx_ex *bxd, gx_ex *bu)
{
    const aero_model *m = s->m;
    for (int t = 0; t < s->ntouched; t++) {
        int col = s->touched[t];
        gx_ex v = s->acc[col];
        if (gx_is_zero(m->gx, v))
            continue;
        if (col < m->nx)
            bx[row + col * rows] = v;
        else if (col < 2 * m->nx)
            bxd[row + (col - m->nx) * rows] = v;
        else
            bu[row + (col - 2 * m->nx) * rows] = v;
    }
}

static gx_ex *zeros(int n, gx_ex zero)
{
    gx_ex *a = malloc((size_t)(n > 0 ? n : 1) * sizeof *a);
    for (int k = 0; a && k < n; k++)
        a[k] = zero;
    return a;
}

aero_derived *aero_differentiate(aero_model *m, aero_diag *d)
{
    aero_loc noloc = {m ? m->file : NULL, 0, 0};
    if (!m || !m->gx || m->neqn != m->nx || m->nsyms != gx_symbol_count(m->gx)) {
        aero_error(d, noloc, "internal: model not ready for differentiation");
        return NULL;
    }
    diff_state s = {0};
    s.m = m;
    s.roles_cap = m->nsyms;
    s.d = d;
    s.nv = 2 * m->nx + m->nu;
    s.dv = calloc(1, sizeof *s.dv);
    s.dd = calloc((size_t)(m->ndef ? m->ndef : 1), sizeof *s.dd);
    s.acc = malloc((size_t)(s.nv ? s.nv : 1) * sizeof *s.acc);
    s.touched = malloc((size_t)(s.nv ? s.nv : 1) * sizeof *s.touched);
    s.tex_col = calloc((size_t)(s.nv ? s.nv : 1), sizeof *s.tex_col);
    s.tex_def_of = -1;
    s.zero = gx_integer(m->gx, 0);
    int rc = (!s.dv || !s.dd || !s.acc || !s.touched || !s.tex_col || s.zero < 0) ? -1 : 0;
    if (rc)
        aero_error(d, noloc, "out of memory");
    for (int j = 0; j < s.nv && rc == 0; j++)
        s.acc[j] = -1;

    if (rc == 0) {
        aero_derived *p = &s.dv->pub;
        int nx = m->nx, nu = m->nu, ny = m->ny;
        p->f = zeros(nx, s.zero);
        p->fx = zeros(nx * nx, s.zero);
        p->fxd = zeros(nx * nx, s.zero);
        p->fu = zeros(nx * nu, s.zero);
        p->y = zeros(ny, s.zero);
        p->yx = zeros(ny * nx, s.zero);
        p->yxd = zeros(ny * nx, s.zero);
        p->yu = zeros(ny * nu, s.zero);
        s.dv->model = m;
        s.dv->next = registry;
        registry = s.dv;
        if (!p->f || !p->fx || !p->fxd || !p->fu || !p->y || !p->yx || !p->yxd || !p->yu) {
            aero_error(d, noloc, "out of memory");
            rc = -1;
        }
    }
    /* Once per definition, in dependency order. */
    for (int k = 0; k < m->ndef && rc == 0; k++) {
        rc = chain(&s, m->defs[k].ex, k, m->defs[k].var.loc);
        if (rc == 0)
            rc = store_def(&s, k);
        reset(&s);
    }
    aero_derived *p = s.dv ? &s.dv->pub : NULL;
    for (int i = 0; i < m->nx && rc == 0; i++) {
        p->f[i] = m->eqns[i].ex;
        rc = chain(&s, m->eqns[i].ex, m->ndef, m->eqns[i].loc);
        if (rc == 0)
            store_row(&s, i, m->nx, p->fx, p->fxd, p->fu);
        reset(&s);
    }
    for (int o = 0; o < m->ny && rc == 0; o++) {
        int k = m->outputs[o];
        if (k < 0 || k >= m->ndef) {
            aero_error(d, noloc, "internal: output %d is not a definition", o);
            rc = -1;
            break;
        }
        p->y[o] = m->defs[k].var.sym;
        for (int t = 0; t < s.dd[k].n; t++) {
            int col = s.dd[k].e[t].col;
            s.acc[col] = s.dd[k].e[t].ex;
            s.touched[s.ntouched++] = col;
        }
        store_row(&s, o, m->ny, p->yx, p->yxd, p->yu);
        reset(&s);
    }

    for (int k = 0; s.dd && k < m->ndef; k++)
        free(s.dd[k].e);
    free(s.dd);
    free(s.acc);
    free(s.touched);
    for (int j = 0; s.tex_col && j < s.nv; j++)
        free(s.tex_col[j]);
    free(s.tex_col);
    free(s.tex_def);
    if (rc) {
        aero_derived_free(p);
        return NULL;
    }
    return p;
}

void aero_derived_free(aero_derived *dv)
{
    if (!dv)
        return;
    derived_impl *impl = (derived_impl *)dv;
    for (derived_impl **link = &registry; *link; link = &(*link)->next) {
        if (*link == impl) {
            *link = impl->next;
            break;
        }
    }
    free(dv->dtemp_sym);
    free(dv->dtemp_ex);
    free(dv->f);
    free(dv->fx);
    free(dv->fxd);
    free(dv->fu);
    free(dv->y);
    free(dv->yx);
    free(dv->yxd);
    free(dv->yu);
    free(impl);
}

/* ---- full expansion (reports and tests) ----------------------------------------------------- */

enum { MEMO_NONE = -1, MEMO_BUSY = -2 };

static const aero_derived *derived_of(const aero_model *m)
{
    for (derived_impl *p = registry; p; p = p->next)
        if (p->model == m)
            return &p->pub;
    return NULL;
}

/* The expansion of symbol id (a def or temp), memoised per call so shared definitions are
 * expanded once. */
static gx_ex expand_symbol(aero_model *m, const aero_derived *dv, gx_ex *memo, int id, int exact);

/* exact: every number made exact (gx_exact) before and after the substitution, for explain. */
static gx_ex expand_in(aero_model *m, const aero_derived *dv, gx_ex *memo, gx_ex e, int exact)
{
    int n = gx_symbols_in(m->gx, e, NULL, 0);
    if (n < 0)
        return -1;
    int *ids = malloc((size_t)(n ? n : 1) * sizeof *ids);
    gx_ex *syms = malloc((size_t)(n ? n : 1) * sizeof *syms);
    gx_ex *vals = malloc((size_t)(n ? n : 1) * sizeof *vals);
    gx_ex out = (ids && syms && vals) ? 0 : -1;
    int nsub = 0;
    if (out == 0)
        gx_symbols_in(m->gx, e, ids, n);
    for (int k = 0; k < n && out == 0; k++) {
        if (ids[k] >= m->nsyms)
            continue;
        aero_role role = m->roles[ids[k]].role;
        if (role != AERO_ROLE_DEF && role != AERO_ROLE_DTEMP)
            continue;
        syms[nsub] = gx_symbol_by_id(m->gx, ids[k]);
        vals[nsub] = expand_symbol(m, dv, memo, ids[k], exact);
        if (vals[nsub] < 0)
            out = -1;
        nsub++;
    }
    if (out == 0) {
        gx_ex own = exact ? gx_exact(m->gx, e) : e;
        out = own < 0 ? -1 : nsub ? gx_subs(m->gx, own, nsub, syms, vals) : own;
        if (exact && out >= 0 && nsub)
            out = gx_exact(m->gx, out); /* numbers only after the substitution, e.g. sqrt(2) */
    }
    free(ids);
    free(syms);
    free(vals);
    return out;
}

static gx_ex expand_symbol(aero_model *m, const aero_derived *dv, gx_ex *memo, int id, int exact)
{
    if (memo[id] >= 0)
        return memo[id];
    if (memo[id] == MEMO_BUSY)
        return -1; /* a cycle: symbols.c should have refused the model */
    aero_symref r = m->roles[id];
    gx_ex src;
    if (r.role == AERO_ROLE_DEF && r.index >= 0 && r.index < m->ndef)
        src = m->defs[r.index].ex;
    else if (r.role == AERO_ROLE_DTEMP && dv && r.index >= 0 && r.index < dv->ntemp)
        src = dv->dtemp_ex[r.index];
    else
        return -1; /* a temp whose derived set is gone: it cannot be expanded */
    memo[id] = MEMO_BUSY;
    memo[id] = expand_in(m, dv, memo, src, exact);
    return memo[id] >= 0 ? memo[id] : -1;
}

/* The defs and temps that e uses directly, as symbol ids (*ids malloc'd). */
static int defs_in(aero_model *m, gx_ex e, int **ids)
{
    int n = gx_symbols_in(m->gx, e, NULL, 0), k = 0;
    *ids = n < 0 ? NULL : malloc((size_t)(n ? n : 1) * sizeof **ids);
    if (!*ids)
        return -1;
    gx_symbols_in(m->gx, e, *ids, n);
    for (int i = 0; i < n; i++) {
        int id = (*ids)[i];
        if (id >= 0 && id < m->nsyms && (m->roles[id].role == AERO_ROLE_DEF ||
                                         m->roles[id].role == AERO_ROLE_DTEMP))
            (*ids)[k++] = id;
    }
    return k;
}

/* The body of def or temp symbol id, or -1. */
static gx_ex body_of(const aero_model *m, const aero_derived *dv, int id)
{
    aero_symref r = m->roles[id];
    if (r.role == AERO_ROLE_DEF && r.index >= 0 && r.index < m->ndef)
        return m->defs[r.index].ex;
    if (r.role == AERO_ROLE_DTEMP && dv && r.index >= 0 && r.index < dv->ntemp)
        return dv->dtemp_ex[r.index];
    return -1;
}

/* Depth-first with an explicit stack (a chain of lets is as deep as it is
 * long): depth[id] once all the definitions id uses have theirs. */
typedef struct depth_frame {
    int id, nk, next;
    int *kids;
} depth_frame;

int aero_def_depth(aero_model *m, gx_ex e)
{
    if (!m || !m->gx)
        return -1;
    const aero_derived *dv = derived_of(m);
    int *depth = malloc((size_t)(m->nsyms ? m->nsyms : 1) * sizeof *depth);
    depth_frame *st = malloc((size_t)(m->nsyms + 1) * sizeof *st);
    int sp = 0, result = -1;
    if (!depth || !st)
        goto out;
    for (int k = 0; k < m->nsyms; k++)
        depth[k] = -1; /* -1 unseen, -2 on the stack */
    st[0].id = -1;
    st[0].next = 0;
    st[0].nk = defs_in(m, e, &st[0].kids);
    if (st[0].nk < 0)
        goto out;
    sp = 1;
    while (sp) {
        depth_frame *f = &st[sp - 1];
        if (f->next < f->nk) {
            int id = f->kids[f->next++];
            gx_ex body = depth[id] == -1 ? body_of(m, dv, id) : -1;
            if (depth[id] != -1 || body < 0) {
                if (depth[id] == -1)
                    depth[id] = 1; /* a temp whose set is gone: itself only */
                continue;
            }
            depth[id] = -2; /* a cycle (refused by symbols.c) counts as nothing */
            st[sp].id = id;
            st[sp].next = 0;
            st[sp].nk = defs_in(m, body, &st[sp].kids);
            if (st[sp].nk < 0)
                goto out;
            sp++;
            continue;
        }
        int d = 0;
        for (int i = 0; i < f->nk; i++)
            if (depth[f->kids[i]] > d)
                d = depth[f->kids[i]];
        free(f->kids);
        sp--;
        if (f->id < 0)
            result = d;
        else
            depth[f->id] = d + 1;
    }
out:
    while (sp > 0)
        free(st[--sp].kids);
    free(depth);
    free(st);
    return result;
}

static gx_ex expand_defs(aero_model *m, const aero_derived *dv, gx_ex e, int exact)
{
    if (!m || !m->gx)
        return -1;
    int depth = aero_def_depth(m, e);
    if (depth < 0 || depth > AERO_EXPAND_DEPTH_MAX)
        return -1; /* bounds expand_in/expand_symbol's recursion too */
    gx_ex *memo = malloc((size_t)(m->nsyms ? m->nsyms : 1) * sizeof *memo);
    if (!memo)
        return -1;
    for (int k = 0; k < m->nsyms; k++)
        memo[k] = MEMO_NONE;
    gx_ex out = expand_in(m, dv, memo, e, exact);
    free(memo);
    return out;
}

gx_ex aero_expand_defs(aero_model *m, gx_ex e)
{
    return m ? expand_defs(m, derived_of(m), e, 0) : -1;
}

gx_ex aero_expand_defs_exact(aero_model *m, const aero_derived *dv, gx_ex e)
{
    return expand_defs(m, dv, e, 1);
}

gx_ex aero_total_derivative(aero_model *m, gx_ex e, gx_ex var)
{
    gx_ex full = aero_expand_defs(m, e);
    gx_ex partial = full < 0 ? -1 : gx_diff(m->gx, full, var);
    return partial < 0 ? -1 : gx_right_limits(m->gx, partial); /* as chain() does */
}
