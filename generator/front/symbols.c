/* symbols.c - names to GiNaC symbols in file order; checks names, equations, cycles and constants; orders defs. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "front/expr.h"
#include "front/front.h"

/* A name the model declares (state, input, parameter, definition), or an
 * 'output NAME' of a state or input, which becomes a definition of its own. */
typedef struct decl {
    const char *name;
    aero_loc loc;
    aero_symref ref;
    int ok;        /* a valid name, not a duplicate: it gets a symbol */
    int is_export; /* an exported state/input (not in the name table) */
    int table;     /* a table (its index; it gets no symbol), else -1 */
} decl;

/* How an expression may use names. */
typedef enum use { USE_MODEL, USE_DEFAULT, USE_POINT, USE_TRIM } use;

typedef struct pass {
    aero_model *m;
    aero_diag *d;
    decl *decls; /* file order */
    int ndecl;
    int **deps;  /* per def: the defs its expression uses */
    int *ndeps;
    gx_ex *param_ex; /* exact default of each parameter, -1 if it failed */
    int silent_failures; /* expressions that failed without a message (parse errors) */
    expr_tables tabs;    /* the model's tables, for lookups */
    const char **tab_names;
    int *tab_ndims;
} pass;

static char *copy(const char *s) { return fe_strndup(s, strlen(s)); }

/* fmt with one or two %s filled in, as a new string. */
static char *describe(const char *fmt, const char *a, const char *b)
{
    size_t n = strlen(fmt) + strlen(a) + (b ? strlen(b) : 0) + 1;
    char *s = fe_alloc(n);
    snprintf(s, n, fmt, a, b);
    return s;
}

static int loc_cmp(const void *a, const void *b)
{
    const decl *x = a, *y = b;
    if (x->loc.line != y->loc.line)
        return x->loc.line < y->loc.line ? -1 : 1;
    return (x->loc.col > y->loc.col) - (x->loc.col < y->loc.col);
}

static void add_decl(pass *P, const char *name, aero_loc loc, aero_role role, int index, int is_export)
{
    decl dc = {name, loc, {role, index}, 1, is_export, -1};
    FE_PUSH(P->decls, P->ndecl, dc);
}

/* A table shares the names' namespace (it is called in expressions) but gets
 * no symbol; its role is one no declaration has, so nothing renumbers it. */
static void add_table_decl(pass *P, int k)
{
    decl dc = {P->m->tables[k].name, P->m->tables[k].loc, {AERO_ROLE_DTEMP, -1}, 1, 0, k};
    FE_PUSH(P->decls, P->ndecl, dc);
}

/* The first declaration of name (n bytes), or -1. */
static int lookup(const pass *P, const char *name, size_t n)
{
    for (int k = 0; k < P->ndecl; k++)
        if (!P->decls[k].is_export && strlen(P->decls[k].name) == n &&
            memcmp(P->decls[k].name, name, n) == 0)
            return k;
    return -1;
}

static int name_is_valid(pass *P, const char *name, aero_loc loc)
{
    if (expr_is_reserved(name, strlen(name))) {
        aero_error(P->d, loc, "'%s' is a reserved name (a function, keyword or constant)", name);
        return 0;
    }
    if (strstr(name, "__")) {
        aero_error(P->d, loc, "'%s' is not a valid name: names may not contain '__'", name);
        return 0;
    }
    return 1;
}

static void check_names(pass *P)
{
    for (int k = 0; k < P->ndecl; k++) {
        decl *a = &P->decls[k];
        if (!name_is_valid(P, a->name, a->loc)) {
            a->ok = 0;
            continue;
        }
        for (int j = 0; j < k; j++)
            if (P->decls[j].ok && strcmp(P->decls[j].name, a->name) == 0) {
                aero_error(P->d, a->loc, "'%s' is already declared", a->name);
                aero_note(P->d, P->decls[j].loc, "'%s' was first declared here", a->name);
                a->ok = 0;
                break;
            }
    }
}

static const char *role_name(aero_role role)
{
    switch (role) {
    case AERO_ROLE_STATE: return "a state";
    case AERO_ROLE_INPUT: return "an input";
    case AERO_ROLE_PARAM: return "a parameter";
    default: return "a definition";
    }
}

/* 'output NAME' (is_output == 2): an existing definition becomes an output;
 * a state or input gets a definition of its own whose expression is that
 * symbol. Fills the output list (original def indices, declaration order)
 * and drops the definitions that were only references. */
static void resolve_outputs(pass *P, int *outs, int *ny, aero_symref *export_of)
{
    aero_model *m = P->m;
    /* Where each definition, state or input was made an output (file == NULL: not yet). */
    aero_loc *def_exported = fe_alloc(((size_t)m->ndef + 1) * sizeof *def_exported);
    aero_loc *var_exported = fe_alloc(((size_t)P->ndecl + 1) * sizeof *var_exported);
    int *keep = fe_alloc(((size_t)m->ndef + 1) * sizeof *keep);
    for (int j = 0; j < m->ndef; j++) {
        aero_def *def = &m->defs[j];
        int target = j, var = -1; /* var: the exported state/input's decl */
        aero_loc *slot = &def_exported[j];
        keep[j] = def->is_output != 2;
        if (def->is_output == 0)
            continue;
        if (def->is_output == 2) {
            int k = lookup(P, def->var.name, strlen(def->var.name));
            const decl *dc = k >= 0 ? &P->decls[k] : NULL;
            if (!dc) {
                aero_error(P->d, def->var.loc, "unknown symbol '%s'", def->var.name);
                continue;
            }
            if (!dc->ok)
                continue;
            if (dc->table >= 0) {
                aero_error(P->d, def->var.loc, "output '%s' names a table; outputs are "
                           "definitions, states or inputs", def->var.name);
                continue;
            }
            if (dc->ref.role == AERO_ROLE_PARAM) {
                aero_error(P->d, def->var.loc, "output '%s' names a parameter; outputs are "
                           "definitions, states or inputs", def->var.name);
                continue;
            }
            if (dc->ref.role == AERO_ROLE_DEF) {
                target = dc->ref.index;
                slot = &def_exported[target];
            } else {
                var = k;
                slot = &var_exported[k];
            }
        }
        if (slot->file) {
            aero_error(P->d, def->var.loc, "'%s' is already an output", def->var.name);
            aero_note(P->d, *slot, "it was made an output here");
            continue;
        }
        *slot = def->var.loc;
        if (var >= 0) {
            const decl *dc = &P->decls[var];
            const aero_var *v = dc->ref.role == AERO_ROLE_STATE ? &m->states[dc->ref.index]
                                                                 : &m->inputs[dc->ref.index];
            export_of[j] = dc->ref;
            free(def->var.unit);
            def->var.unit = copy(v->unit);
            keep[j] = 1;
        }
        m->defs[target].is_output = 1;
        outs[(*ny)++] = target;
    }
    /* Compact, renumbering the output list and the declarations. */
    int *new_index = fe_alloc(((size_t)m->ndef + 1) * sizeof *new_index), n = 0;
    for (int j = 0; j < m->ndef; j++) {
        new_index[j] = keep[j] ? n : -1;
        if (keep[j]) {
            export_of[n] = export_of[j];
            m->defs[n++] = m->defs[j];
        } else {
            free(m->defs[j].var.name);
            free(m->defs[j].var.unit);
            fe_src_free(&m->defs[j].src);
        }
    }
    m->ndef = n;
    for (int o = 0; o < *ny; o++)
        outs[o] = new_index[outs[o]];
    for (int k = 0; k < P->ndecl; k++)
        if (P->decls[k].ref.role == AERO_ROLE_DEF)
            P->decls[k].ref.index = new_index[P->decls[k].ref.index];
    free(new_index);
    free(keep);
    free(def_exported);
    free(var_exported);
}

static int push_role(pass *P, gx_ex sym, aero_role role, int index, const char *name)
{
    aero_model *m = P->m;
    if (sym < 0 || gx_symbol_id(m->gx, sym) != m->nsyms) {
        aero_error(P->d, (aero_loc){m->file, 0, 0}, "internal: cannot create the symbol '%s': %s",
                   name, gx_last_error(m->gx, NULL, NULL));
        return -1;
    }
    m->roles = fe_grow(m->roles, ((size_t)m->nsyms + 1) * sizeof *m->roles);
    m->roles[m->nsyms++] = (aero_symref){role, index};
    return 0;
}

/* Symbols in model-file order (GiNaC orders terms partly by creation); each
 * state is followed by its der__x. */
static int create_symbols(pass *P)
{
    aero_model *m = P->m;
    m->xdots = fe_alloc(((size_t)m->nx + 1) * sizeof *m->xdots);
    for (int i = 0; i < m->nx; i++) {
        size_t n = strlen(m->states[i].name) + 6;
        m->xdots[i] = (aero_var){fe_alloc(n), copy(""), m->states[i].loc, 0, -1};
        snprintf(m->xdots[i].name, n, "der__%s", m->states[i].name);
    }
    for (int k = 0; k < P->ndecl; k++) {
        const decl *dc = &P->decls[k];
        if (!dc->ok || dc->table >= 0)
            continue;
        int i = dc->ref.index;
        aero_var *v = dc->ref.role == AERO_ROLE_STATE ? &m->states[i]
                      : dc->ref.role == AERO_ROLE_INPUT ? &m->inputs[i]
                      : dc->ref.role == AERO_ROLE_PARAM ? &m->params[i]
                                                        : &m->defs[i].var;
        if (dc->is_export) {
            /* Its own name would shadow the state or input in the parser. */
            size_t n = strlen(v->name) + 6;
            char *name = fe_alloc(n);
            snprintf(name, n, "out__%s", v->name);
            v->sym = gx_symbol(m->gx, name, v->name);
            int rc = push_role(P, v->sym, AERO_ROLE_DEF, i, name);
            free(name);
            if (rc)
                return -1;
            continue;
        }
        v->sym = gx_symbol(m->gx, v->name, NULL);
        if (push_role(P, v->sym, dc->ref.role, i, v->name))
            return -1;
        if (dc->ref.role == AERO_ROLE_STATE) {
            size_t n = strlen(v->name) + 9;
            char *latex = fe_alloc(n);
            snprintf(latex, n, "\\dot{%s}", v->name);
            m->xdots[i].sym = gx_symbol(m->gx, m->xdots[i].name, latex);
            free(latex);
            if (push_role(P, m->xdots[i].sym, AERO_ROLE_XDOT, i, m->xdots[i].name))
                return -1;
        }
    }
    return 0;
}

/* Resolve the names of an expression and parse it. Returns the expression,
 * -1 after a reported error (or a silent one, counted), -2 when gx_parse
 * itself failed (the caller reports it). self: the parameter whose default
 * this is (USE_DEFAULT) or the definition (USE_MODEL, -1 for an equation). */
static gx_ex parse_expr(pass *P, const aero_expr_src *src, use how, int self)
{
    aero_model *m = P->m;
    expr_info info;
    if (expr_check_tables(src, NULL, &info, &P->tabs) != 0) {
        P->silent_failures++; /* parse.c reported it */
        return -1;
    }
    int ok = 1;
    if (how != USE_MODEL && info.ncalls > 0) {
        const expr_ident *c = &info.calls[0];
        aero_error(P->d, aero_expr_loc(src, c->off), "a %s may only use numbers, pi and "
                   "parameters, not the table '%.*s'",
                   how == USE_DEFAULT ? "parameter default"
                   : how == USE_TRIM  ? "trim value"
                                      : "point value",
                   c->len, src->text + c->off);
        ok = 0;
    }
    for (int k = 0; k < info.ncalls; k++)
        if (P->m->tables[info.calls[k].in_der].tag < 0) {
            ok = 0; /* its data were refused (reported) */
            P->silent_failures++;
        }
    for (int k = 0; k < info.nids; k++) {
        const expr_ident *id = &info.ids[k];
        const char *name = src->text + id->off;
        aero_loc at = aero_expr_loc(src, id->off);
        int j = lookup(P, name, (size_t)id->len);
        if (j < 0) {
            aero_error(P->d, at, "unknown symbol '%.*s'", id->len, name);
            ok = 0;
            continue;
        }
        const decl *dc = &P->decls[j];
        aero_role role = dc->ref.role;
        if (dc->table >= 0) {
            aero_error(P->d, at, "'%.*s' is a table: a lookup takes its arguments, %.*s(...)",
                       id->len, name, id->len, name);
            ok = 0;
            continue;
        }
        if (id->in_der && role != AERO_ROLE_STATE) {
            aero_error(P->d, at, "der() of '%.*s', which is %s, not a state", id->len, name,
                       role_name(role));
            ok = 0;
        } else if (how == USE_DEFAULT && (role != AERO_ROLE_PARAM || dc->ref.index >= self)) {
            aero_error(P->d, at, "a parameter default may only use numbers, pi and earlier "
                       "parameters, not '%.*s'", id->len, name);
            ok = 0;
        } else if ((how == USE_POINT || how == USE_TRIM) &&
                   (role != AERO_ROLE_PARAM || id->in_der)) {
            aero_error(P->d, at, "a %s value may only use numbers, pi and parameters, not '%.*s'",
                       how == USE_TRIM ? "trim" : "point", id->len, name);
            ok = 0;
        } else if (!dc->ok || (how != USE_MODEL && P->param_ex[dc->ref.index] < 0)) {
            ok = 0; /* its own error is reported already */
            P->silent_failures++;
        } else if (how == USE_MODEL && role == AERO_ROLE_DEF && self >= 0) {
            FE_PUSH(P->deps[self], P->ndeps[self], dc->ref.index);
        }
    }
    gx_ex e = ok ? gx_parse(m->gx, info.gx_text) : -1;
    expr_info_free(&info);
    return !ok ? -1 : e < 0 ? -2 : e;
}

/* The parameters' symbols and exact default expressions, for gx_subs. */
static gx_ex substitute_params(pass *P, gx_ex e, const gx_ex *values)
{
    aero_model *m = P->m;
    gx_ex *syms = fe_alloc(((size_t)m->np + 1) * sizeof *syms);
    gx_ex *vals = fe_alloc(((size_t)m->np + 1) * sizeof *vals);
    int n = 0;
    for (int i = 0; i < m->np; i++)
        if (m->params[i].sym >= 0 && values[i] >= 0) {
            syms[n] = m->params[i].sym;
            vals[n++] = values[i];
        }
    gx_ex r = gx_subs(m->gx, e, n, syms, vals);
    free(syms);
    free(vals);
    return r;
}

/* Evaluate a constant expression; reports it (with GiNaC's reason) if it is
 * not a finite number. */
static int constant(pass *P, const aero_expr_src *src, use how, int self, const gx_ex *params,
                    gx_ex *exact, double *value, const char *what)
{
    gx_ex e = parse_expr(P, src, how, self), r = -1;
    if (e == -1)
        return -1;
    if (e == -2 || (r = substitute_params(P, e, params)) < 0 ||
        gx_to_double(P->m->gx, r, value) != 0) {
        aero_error(P->d, src->loc, "%s is not a finite number", what);
        const char *why = gx_last_error(P->m->gx, NULL, NULL);
        if (why && *why)
            aero_note(P->d, src->loc, "%s", why);
        return -1;
    }
    *exact = r;
    return 0;
}

static void evaluate_params(pass *P)
{
    aero_model *m = P->m;
    for (int i = 0; i < m->np; i++)
        P->param_ex[i] = -1;
    for (int i = 0; i < m->np; i++) {
        gx_ex exact;
        char *what = describe("the default of parameter '%s'", m->params[i].name, NULL);
        if (constant(P, &m->param_src[i], USE_DEFAULT, i, P->param_ex, &exact, &m->params[i].value,
                     what) == 0)
            P->param_ex[i] = exact;
        free(what);
    }
}

/* Parameter overrides are evaluated with the defaults, then the states and
 * inputs with the overrides applied. */
static void check_point(pass *P, aero_point *pt, const aero_point *others, int nothers)
{
    aero_model *m = P->m;
    if (name_is_valid(P, pt->name, pt->loc))
        for (int k = 0; k < nothers; k++)
            if (strcmp(others[k].name, pt->name) == 0) {
                aero_error(P->d, pt->loc, "point '%s' is already defined", pt->name);
                aero_note(P->d, others[k].loc, "'%s' was first defined here", pt->name);
                break;
            }
    gx_ex *with_overrides = fe_alloc(((size_t)m->np + 1) * sizeof *with_overrides);
    memcpy(with_overrides, P->param_ex, (size_t)m->np * sizeof *with_overrides);
    int *usable = fe_alloc(((size_t)pt->n + 1) * sizeof *usable);
    for (int e = 0; e < pt->n; e++) {
        aero_point_entry *en = &pt->entries[e];
        int j = lookup(P, en->name, strlen(en->name));
        if (j < 0) {
            aero_error(P->d, en->loc, "unknown symbol '%s'", en->name);
            continue;
        }
        en->target = P->decls[j].ref;
        if (P->decls[j].table >= 0) {
            aero_error(P->d, en->loc, "'%s' is a table; a point sets states, inputs and "
                       "parameters", en->name);
            continue;
        }
        if (en->target.role == AERO_ROLE_DEF) {
            aero_error(P->d, en->loc, "'%s' is a definition; a point sets states, inputs and "
                       "parameters", en->name);
            continue;
        }
        int twice = 0;
        for (int k = 0; k < e && !twice; k++)
            if (strcmp(pt->entries[k].name, en->name) == 0) {
                aero_error(P->d, en->loc, "'%s' is set twice in point '%s'", en->name, pt->name);
                aero_note(P->d, pt->entries[k].loc, "it was first set here");
                twice = 1;
            }
        usable[e] = !twice && P->decls[j].ok;
    }
    for (int pass_no = 0; pass_no < 2; pass_no++)
        for (int e = 0; e < pt->n; e++) {
            aero_point_entry *en = &pt->entries[e];
            int is_param = en->target.role == AERO_ROLE_PARAM;
            if (!usable[e] || is_param != (pass_no == 0))
                continue;
            gx_ex exact;
            char *what = describe("the value of '%s' in point '%s'", en->name, pt->name);
            if (constant(P, &en->src, USE_POINT, -1, pass_no == 0 ? P->param_ex : with_overrides,
                         &exact, &en->value, what) == 0 && is_param)
                with_overrides[en->target.index] = exact;
            free(what);
        }
    free(usable);
    free(with_overrides);
}

/* ---- named trim problems ------------------------------------------------------- */

/* The runtime's built-in quantities (aerolin.h), which a trim equation may name
 * when the model has no output of that name. */
static const char *const trim_quantities[] = {"V", "alpha", "beta", "gamma", "turn_rate", NULL};

/* The conditions of the built-in kinds: name, the kinds it applies to (bit per
 * aero_trim_kind; 0: every one), the canonical name. */
static const struct {
    const char *name, *canonical;
    unsigned kinds;
} trim_conditions[] = {
    {"V", "V", 0},
    {"gamma", "gamma", 0},
    {"bank", "bank", 1u << AERO_TRIM_TURN},
    {"turn_rate", "turn_rate", 1u << AERO_TRIM_TURN},
    {"load_factor", "load_factor", 1u << AERO_TRIM_PULLUP},
    {"n", "load_factor", 1u << AERO_TRIM_PULLUP},
    {"pitch_rate", "pitch_rate", 1u << AERO_TRIM_PULLUP},
    {"rho", "rho", 0},
    {"h", "h", 0},
};
#define NTRIM_CONDITIONS ((int)(sizeof trim_conditions / sizeof trim_conditions[0]))

static const char *const trim_kind_word[] = {"general", "level", "turn", "pullup"};

static int is_quantity(const char *name)
{
    for (const char *const *q = trim_quantities; *q; q++)
        if (strcmp(*q, name) == 0)
            return 1;
    return 0;
}

/* The output of that name (index in the output list), or -1. */
static int find_output(const aero_model *m, const int *outs, int ny, const char *name)
{
    for (int o = 0; o < ny; o++)
        if (outs[o] >= 0 && strcmp(m->defs[outs[o]].var.name, name) == 0)
            return o;
    return -1;
}

/* The declaration of a state, input or parameter of that name, or -1. */
static int find_variable(const pass *P, const char *name)
{
    int j = lookup(P, name, strlen(name));
    if (j < 0 || P->decls[j].table >= 0)
        return -1;
    aero_role r = P->decls[j].ref.role;
    return r == AERO_ROLE_STATE || r == AERO_ROLE_INPUT || r == AERO_ROLE_PARAM ? j : -1;
}

/* What a name that is neither a variable nor an output is, for messages. */
static const char *other_kind(const pass *P, const char *name)
{
    int j = lookup(P, name, strlen(name));
    if (j < 0)
        return NULL;
    return P->decls[j].table >= 0 ? "a table" : "a definition (not an output)";
}

/* A name used as an equation of the general form (an entry of `zero`, or
 * NAME = value when NAME is no variable): an output or a built-in quantity. */
static int resolve_trim_target(pass *P, const aero_trim *tr, aero_trim_entry *e, const int *outs,
                               int ny)
{
    aero_model *m = P->m;
    if (e->is_der) {
        int j = lookup(P, e->name, strlen(e->name));
        if (j < 0) {
            aero_error(P->d, e->loc, "unknown symbol '%s'", e->name);
            return -1;
        }
        const decl *dc = &P->decls[j];
        if (dc->table >= 0 || dc->ref.role != AERO_ROLE_STATE) {
            aero_error(P->d, e->loc, "der() of '%s', which is %s, not a state", e->name,
                       dc->table >= 0 ? "a table" : role_name(dc->ref.role));
            return -1;
        }
        e->target = dc->ref;
        return 0;
    }
    if (find_output(m, outs, ny, e->name) >= 0 || is_quantity(e->name))
        return 0;
    int var = find_variable(P, e->name);
    const char *kind = other_kind(P, e->name);
    if (var >= 0 && e->in_zero)
        aero_error(P->d, e->loc, "'%s' is %s; an equation of trim '%s' is der(STATE), an "
                   "output or V, alpha, beta, gamma, turn_rate", e->name,
                   role_name(P->decls[var].ref.role), tr->name);
    else if (kind)
        aero_error(P->d, e->loc, "'%s' is %s; an equation of trim '%s' is der(STATE), an output "
                   "or V, alpha, beta, gamma, turn_rate", e->name, kind, tr->name);
    else
        aero_error(P->d, e->loc, "unknown symbol '%s' (not a state, input, parameter or output "
                   "of the model, nor V, alpha, beta, gamma, turn_rate)", e->name);
    return -1;
}

/* A condition name of a built-in kind (index in trim_conditions), or -1; a name the
 * model declares is its variable, except rho and h (which set the parameter). */
static int find_condition(const pass *P, const char *name)
{
    for (int k = 0; k < NTRIM_CONDITIONS; k++)
        if (strcmp(trim_conditions[k].name, name) == 0)
            return !strcmp(name, "rho") || !strcmp(name, "h") || find_variable(P, name) < 0 ? k
                                                                                            : -1;
    return -1;
}

/* Entry e of a built-in kind's trim: a condition or the value of a variable. */
static int resolve_kind_entry(pass *P, const aero_trim *tr, aero_trim_entry *e)
{
    const char *kw = trim_kind_word[tr->kind];
    int c = find_condition(P, e->name);
    if (c >= 0) {
        unsigned kinds = trim_conditions[c].kinds;
        if (kinds && !(kinds & (1u << tr->kind))) {
            aero_error(P->d, e->loc, "condition '%s' does not apply to trim kind %s", e->name, kw);
            return -1;
        }
        const char *canon = trim_conditions[c].canonical;
        if ((!strcmp(canon, "rho") || !strcmp(canon, "h")) && find_variable(P, canon) < 0) {
            aero_error(P->d, e->loc, "condition '%s' sets the parameter '%s', which model %s "
                       "does not have", e->name, canon, P->m->name);
            return -1;
        }
        if (strcmp(canon, e->name) != 0) {
            free(e->name);
            e->name = copy(canon);
        }
        e->what = AERO_TRIM_CONDITION;
        return 0;
    }
    int var = find_variable(P, e->name);
    if (var >= 0) {
        e->what = AERO_TRIM_VALUE;
        e->target = P->decls[var].ref;
        return 0;
    }
    aero_error(P->d, e->loc, "'%s' is not a condition of trim kind %s (V, gamma%s, rho, h) nor "
               "a state, input or parameter", e->name, kw,
               tr->kind == AERO_TRIM_TURN     ? ", bank, turn_rate"
               : tr->kind == AERO_TRIM_PULLUP ? ", n (load_factor), pitch_rate"
                                              : "");
    return -1;
}

/* Two entries that mean the same thing (the same variable, condition or equation). */
static int same_trim_entry(const aero_trim_entry *a, const aero_trim_entry *b)
{
    if (a->what != b->what || a->what == AERO_TRIM_UNRESOLVED)
        return 0;
    if (a->what == AERO_TRIM_VALUE)
        return a->target.role == b->target.role && a->target.index == b->target.index;
    return a->is_der == b->is_der && strcmp(a->name, b->name) == 0;
}

static void check_trim(pass *P, aero_trim *tr, int index, const int *outs, int ny)
{
    aero_model *m = P->m;
    int errors = P->d->errors, general = tr->kind == AERO_TRIM_GENERAL;
    if (name_is_valid(P, tr->name, tr->loc))
        for (int k = 0; k < index; k++)
            if (strcmp(m->trims[k].name, tr->name) == 0) {
                aero_error(P->d, tr->loc, "trim '%s' is already defined", tr->name);
                aero_note(P->d, m->trims[k].loc, "'%s' was first defined here", tr->name);
                break;
            }
    if (!general && tr->has_free)
        aero_error(P->d, tr->free_loc, "trim '%s' is of kind %s, which chooses its own free "
                   "variables; 'free' and 'zero' belong to the general form (no kind)",
                   tr->name, trim_kind_word[tr->kind]);
    if (general && !tr->has_free)
        aero_error(P->d, tr->loc, "trim '%s' needs a kind (level, turn, pullup) or its free "
                   "variables (free = [...]) and equations", tr->name);

    /* free variables */
    for (int k = 0; k < tr->nfree; k++) {
        aero_trim_free *fv = &tr->free[k];
        fv->bound[0] = -HUGE_VAL;
        fv->bound[1] = HUGE_VAL;
        int var = find_variable(P, fv->name);
        const char *kind = other_kind(P, fv->name);
        if (var < 0) {
            if (kind)
                aero_error(P->d, fv->loc, "'%s' is %s; a free variable of trim '%s' is a state, "
                           "input or parameter", fv->name, kind, tr->name);
            else
                aero_error(P->d, fv->loc, "unknown symbol '%s'", fv->name);
            continue;
        }
        fv->target = P->decls[var].ref;
        for (int j = 0; j < k; j++)
            if (tr->free[j].target.index >= 0 && tr->free[j].target.role == fv->target.role &&
                tr->free[j].target.index == fv->target.index) {
                aero_error(P->d, fv->loc, "'%s' is free twice in trim '%s'", fv->name, tr->name);
                aero_note(P->d, tr->free[j].loc, "it was first made free here");
                break;
            }
    }

    /* entries: what each name is */
    for (int k = 0; k < tr->nentry; k++) {
        aero_trim_entry *e = &tr->entries[k];
        if (!general) {
            if (e->in_zero) {
                if (!tr->has_free) /* reported once with 'free' otherwise */
                    aero_error(P->d, e->loc, "trim '%s' is of kind %s, which chooses its own "
                               "equations; 'zero' belongs to the general form (no kind)",
                               tr->name, trim_kind_word[tr->kind]);
                e->what = AERO_TRIM_UNRESOLVED;
                continue;
            }
            if (resolve_kind_entry(P, tr, e) != 0)
                e->what = AERO_TRIM_UNRESOLVED;
            continue;
        }
        if (!e->in_zero) {
            int var = find_variable(P, e->name);
            if (var >= 0) {
                e->what = AERO_TRIM_VALUE;
                e->target = P->decls[var].ref;
                continue;
            }
            e->what = AERO_TRIM_TARGET;
        }
        if (resolve_trim_target(P, tr, e, outs, ny) != 0)
            e->what = AERO_TRIM_UNRESOLVED;
    }
    for (int k = 0; k < tr->nentry; k++)
        for (int j = 0; j < k; j++)
            if (same_trim_entry(&tr->entries[k], &tr->entries[j])) {
                const aero_trim_entry *e = &tr->entries[k];
                aero_error(P->d, e->loc, "%s%s%s is given twice in trim '%s'",
                           e->is_der ? "der(" : "", e->name, e->is_der ? ")" : "", tr->name);
                aero_note(P->d, tr->entries[j].loc, "it was first given here");
                tr->entries[k].what = AERO_TRIM_UNRESOLVED;
                break;
            }

    /* the shape */
    if (!general) {
        int V = 0, bank = 0, rate = 0, load = 0, pitch = 0;
        for (int k = 0; k < tr->nentry; k++) {
            const aero_trim_entry *e = &tr->entries[k];
            if (e->what != AERO_TRIM_CONDITION)
                continue;
            V |= !strcmp(e->name, "V");
            bank |= !strcmp(e->name, "bank");
            rate |= !strcmp(e->name, "turn_rate");
            load |= !strcmp(e->name, "load_factor");
            pitch |= !strcmp(e->name, "pitch_rate");
        }
        if (P->d->errors == errors) {
            if (!V)
                aero_error(P->d, tr->loc, "trim '%s' (kind %s) needs the airspeed V", tr->name,
                           trim_kind_word[tr->kind]);
            if (tr->kind == AERO_TRIM_TURN && bank == rate)
                aero_error(P->d, tr->loc, "trim '%s' (kind turn) needs exactly one of bank and "
                           "turn_rate", tr->name);
            if (tr->kind == AERO_TRIM_PULLUP && load == pitch)
                aero_error(P->d, tr->loc, "trim '%s' (kind pullup) needs exactly one of n "
                           "(load_factor) and pitch_rate", tr->name);
        }
    } else if (tr->has_free && P->d->errors == errors) {
        int neq = 0;
        for (int k = 0; k < tr->nentry; k++)
            neq += tr->entries[k].what == AERO_TRIM_TARGET;
        if (neq != tr->nfree)
            aero_error(P->d, tr->loc, "trim '%s' has %d free variable%s but %d equation%s (der() "
                       "and outputs in zero = [...], and NAME = value targets): a trim needs as "
                       "many of each", tr->name, tr->nfree, tr->nfree == 1 ? "" : "s", neq,
                       neq == 1 ? "" : "s");
    }

    /* the values: parameters first (from the defaults), then the rest with them */
    gx_ex *with_overrides = fe_alloc(((size_t)m->np + 1) * sizeof *with_overrides);
    memcpy(with_overrides, P->param_ex, (size_t)m->np * sizeof *with_overrides);
    for (int pass_no = 0; pass_no < 2; pass_no++) {
        for (int k = 0; k < tr->nentry; k++) {
            aero_trim_entry *e = &tr->entries[k];
            int is_param = e->what == AERO_TRIM_VALUE && e->target.role == AERO_ROLE_PARAM;
            if (e->in_zero || e->what == AERO_TRIM_UNRESOLVED || is_param != (pass_no == 0))
                continue;
            gx_ex exact;
            char *what = describe("the value of '%s' in trim '%s'", e->name, tr->name);
            if (constant(P, &e->src, USE_TRIM, -1, pass_no == 0 ? P->param_ex : with_overrides,
                         &exact, &e->value, what) == 0 && is_param)
                with_overrides[e->target.index] = exact;
            free(what);
        }
    }
    for (int k = 0; k < tr->nfree; k++) {
        aero_trim_free *fv = &tr->free[k];
        int ok = 1;
        for (int b = 0; b < 2; b++) {
            if (!fv->has_bound[b])
                continue;
            gx_ex exact;
            char *what = describe(b ? "the upper bound of '%s' in trim '%s'"
                                    : "the lower bound of '%s' in trim '%s'",
                                  fv->name, tr->name);
            ok &= constant(P, &fv->bound_src[b], USE_TRIM, -1, with_overrides, &exact,
                           &fv->bound[b], what) == 0;
            free(what);
        }
        if (ok && fv->bound[0] > fv->bound[1])
            aero_error(P->d, fv->loc, "bounds of '%s' in trim '%s': the lower bound %.17g exceeds "
                       "the upper bound %.17g", fv->name, tr->name, fv->bound[0], fv->bound[1]);
    }
    free(with_overrides);
}

/* ---- definitions: order and cycles ------------------------------------------ */

static void report_cycle(pass *P, const int *stack, int depth, int from)
{
    aero_model *m = P->m;
    size_t size = 1;
    for (int k = from; k < depth; k++)
        size += strlen(m->defs[stack[k]].var.name) + 4;
    size += strlen(m->defs[stack[from]].var.name);
    char *text = fe_alloc(size);
    for (int k = from; k < depth; k++) {
        strcat(text, m->defs[stack[k]].var.name);
        strcat(text, " -> ");
    }
    strcat(text, m->defs[stack[from]].var.name);
    aero_error(P->d, m->defs[stack[from]].var.loc, "definitions form a cycle: %s", text);
    free(text);
}

/* Depth-first search for cycles; color 0 new, 1 on the stack, 2 done. */
static void find_cycles(pass *P, int j, int *color, int *stack, int depth)
{
    color[j] = 1;
    stack[depth++] = j;
    for (int k = 0; k < P->ndeps[j]; k++) {
        int dep = P->deps[j][k];
        if (color[dep] == 1) {
            int from = depth - 1;
            while (stack[from] != dep)
                from--;
            report_cycle(P, stack, depth, from);
        } else if (color[dep] == 0) {
            find_cycles(P, dep, color, stack, depth);
        }
    }
    color[j] = 2;
}

/* Dependency order, stable: among definitions that are ready, the earliest in
 * the file goes first. Returns 0, or -1 (reported) if there is a cycle. */
static int order_defs(pass *P, int *outs, int ny)
{
    aero_model *m = P->m;
    int n = m->ndef;
    int *done = fe_alloc(((size_t)n + 1) * sizeof *done);
    int *order = fe_alloc(((size_t)n + 1) * sizeof *order), count = 0;
    for (int progress = 1; progress;) {
        progress = 0;
        for (int j = 0; j < n && !progress; j++) {
            if (done[j])
                continue;
            int ready = 1;
            for (int k = 0; k < P->ndeps[j] && ready; k++)
                ready = done[P->deps[j][k]];
            if (ready) {
                done[j] = 1;
                order[count++] = j;
                progress = 1;
            }
        }
    }
    int rc = 0;
    if (count < n) {
        int *color = fe_alloc(((size_t)n + 1) * sizeof *color);
        int *stack = fe_alloc(((size_t)n + 1) * sizeof *stack);
        for (int j = 0; j < n; j++)
            if (!done[j] && color[j] == 0)
                find_cycles(P, j, color, stack, 0);
        free(color);
        free(stack);
        rc = -1;
    } else {
        aero_def *sorted = fe_alloc(((size_t)n + 1) * sizeof *sorted);
        int *new_index = done; /* reused: old index -> new index */
        for (int k = 0; k < n; k++) {
            sorted[k] = m->defs[order[k]];
            new_index[order[k]] = k;
        }
        free(m->defs);
        m->defs = sorted;
        for (int o = 0; o < ny; o++)
            outs[o] = new_index[outs[o]];
        /* The symbols' roles name their definition by index: follow the new order. */
        for (int k = 0; k < n; k++) {
            int id = m->defs[k].var.sym >= 0 ? gx_symbol_id(m->gx, m->defs[k].var.sym) : -1;
            if (id >= 0 && id < m->nsyms && m->roles[id].role == AERO_ROLE_DEF)
                m->roles[id].index = k;
        }
    }
    free(order);
    free(done);
    return rc;
}

/* One equation per state; eqns[i] becomes the equation of state i. */
static void order_eqns(pass *P)
{
    aero_model *m = P->m;
    int *first = fe_alloc(((size_t)m->nx + 1) * sizeof *first), ok = m->neqn == m->nx;
    for (int i = 0; i < m->nx; i++)
        first[i] = -1;
    for (int k = 0; k < m->neqn; k++) {
        int s = m->eqns[k].state;
        if (first[s] >= 0) {
            aero_error(P->d, m->eqns[k].loc, "second equation for state '%s'", m->states[s].name);
            aero_note(P->d, m->eqns[first[s]].loc, "the first equation for '%s' is here",
                      m->states[s].name);
            ok = 0;
        } else {
            first[s] = k;
        }
    }
    for (int i = 0; i < m->nx; i++)
        if (first[i] < 0) {
            aero_error(P->d, m->states[i].loc, "state '%s' has no equation", m->states[i].name);
            ok = 0;
        }
    if (ok) {
        aero_eqn *sorted = fe_alloc(((size_t)m->nx + 1) * sizeof *sorted);
        for (int i = 0; i < m->nx; i++)
            sorted[i] = m->eqns[first[i]];
        free(m->eqns);
        m->eqns = sorted;
    }
    free(first);
}

static void parse_model_exprs(pass *P, const aero_symref *export_of)
{
    aero_model *m = P->m;
    for (int j = 0; j < m->ndef; j++) {
        aero_def *def = &m->defs[j];
        if (export_of[j].index >= 0) {
            def->ex = export_of[j].role == AERO_ROLE_STATE ? m->states[export_of[j].index].sym
                                                           : m->inputs[export_of[j].index].sym;
            continue;
        }
        def->ex = parse_expr(P, &def->src, USE_MODEL, j);
        if (def->ex == -2)
            aero_error(P->d, def->src.loc, "invalid expression: %s", gx_last_error(m->gx, NULL, NULL));
    }
    for (int k = 0; k < m->neqn; k++) {
        aero_eqn *eq = &m->eqns[k];
        eq->ex = parse_expr(P, &eq->src, USE_MODEL, -1);
        if (eq->ex == -2)
            aero_error(P->d, eq->src.loc, "invalid expression: %s", gx_last_error(m->gx, NULL, NULL));
    }
}

/* The tables whose data are complete go to GiNaC; the lookups name them by tag. */
static void register_tables(pass *P)
{
    aero_model *m = P->m;
    P->tab_names = fe_alloc(((size_t)m->ntable + 1) * sizeof *P->tab_names);
    P->tab_ndims = fe_alloc(((size_t)m->ntable + 1) * sizeof *P->tab_ndims);
    int *tags = fe_alloc(((size_t)m->ntable + 1) * sizeof *tags);
    for (int k = 0; k < m->ntable; k++) {
        aero_table *tb = &m->tables[k];
        P->tab_names[k] = tb->name;
        P->tab_ndims[k] = tb->ndims;
        tb->tag = -1;
        int sizes[AERO_TABLE_MAX_DIMS], lin[AERO_TABLE_MAX_DIMS], complete = tb->values != NULL;
        const double *bps[AERO_TABLE_MAX_DIMS];
        double need = 1;
        for (int d = 0; d < tb->ndims && complete; d++) {
            const aero_bpset *bs = tb->bp[d] >= 0 && tb->bp[d] < m->nbpset ? &m->bpsets[tb->bp[d]]
                                                                          : NULL;
            complete = bs && bs->n >= 2;
            if (!complete)
                break;
            sizes[d] = bs->n;
            bps[d] = bs->v;
            lin[d] = tb->extrap[d] == AERO_EXTRAP_LINEAR;
            need *= bs->n;
        }
        if (complete && need == tb->nvalues) {
            tb->tag = gx_table(m->gx, tb->name, tb->ndims, sizes, bps, tb->values, lin,
                               tb->interp == AERO_INTERP_CUBIC);
            if (tb->tag < 0)
                aero_error(P->d, tb->loc, "table '%s': %s", tb->name,
                           gx_last_error(m->gx, NULL, NULL));
        } else {
            P->silent_failures++; /* parse.c reported it */
        }
        tags[k] = tb->tag;
    }
    P->tabs.n = m->ntable;
    P->tabs.names = P->tab_names;
    P->tabs.ndims = P->tab_ndims;
    P->tabs.tags = tags;
    P->tabs.any_call = 0;
}

int aero_symbols(aero_model *m, aero_diag *d)
{
    int errors_before = d->errors;
    if (!m->gx && !(m->gx = gx_new())) {
        aero_error(d, (aero_loc){m->file, 0, 0}, "cannot create the GiNaC context");
        return 1;
    }
    pass P;
    memset(&P, 0, sizeof P);
    P.m = m;
    P.d = d;
    register_tables(&P);
    for (int k = 0; k < m->ntable; k++)
        add_table_decl(&P, k);
    for (int i = 0; i < m->nx; i++)
        add_decl(&P, m->states[i].name, m->states[i].loc, AERO_ROLE_STATE, i, 0);
    for (int i = 0; i < m->nu; i++)
        add_decl(&P, m->inputs[i].name, m->inputs[i].loc, AERO_ROLE_INPUT, i, 0);
    for (int i = 0; i < m->np; i++)
        add_decl(&P, m->params[i].name, m->params[i].loc, AERO_ROLE_PARAM, i, 0);
    for (int j = 0; j < m->ndef; j++)
        if (m->defs[j].is_output != 2)
            add_decl(&P, m->defs[j].var.name, m->defs[j].var.loc, AERO_ROLE_DEF, j, 0);
    if (P.ndecl > 1)
        qsort(P.decls, (size_t)P.ndecl, sizeof *P.decls, loc_cmp);
    check_names(&P);

    int *outs = fe_alloc(((size_t)m->ndef + 1) * sizeof *outs), ny = 0;
    aero_symref *export_of = fe_alloc(((size_t)m->ndef + 1) * sizeof *export_of);
    for (int j = 0; j < m->ndef; j++)
        export_of[j] = (aero_symref){AERO_ROLE_STATE, -1};
    resolve_outputs(&P, outs, &ny, export_of);
    for (int j = 0; j < m->ndef; j++)
        if (export_of[j].index >= 0)
            add_decl(&P, m->defs[j].var.name, m->defs[j].var.loc, AERO_ROLE_DEF, j, 1);
    if (P.ndecl > 1)
        qsort(P.decls, (size_t)P.ndecl, sizeof *P.decls, loc_cmp);

    P.deps = fe_alloc(((size_t)m->ndef + 1) * sizeof *P.deps);
    P.ndeps = fe_alloc(((size_t)m->ndef + 1) * sizeof *P.ndeps);
    P.param_ex = fe_alloc(((size_t)m->np + 1) * sizeof *P.param_ex);
    if (create_symbols(&P) == 0) {
        parse_model_exprs(&P, export_of);
        evaluate_params(&P);
        for (int k = 0; k < m->npoint; k++)
            check_point(&P, &m->points[k], m->points, k);
        for (int k = 0; k < m->ntrim; k++)
            check_trim(&P, &m->trims[k], k, outs, ny);
        order_eqns(&P);
        order_defs(&P, outs, ny);
    }
    m->outputs = outs;
    m->ny = ny;
    for (int j = 0; j < m->ndef; j++)
        free(P.deps[j]);
    free(P.deps);
    free(P.ndeps);
    free(P.param_ex);
    free(P.decls);
    free(P.tab_names);
    free(P.tab_ndims);
    free((int *)P.tabs.tags);
    free(export_of);
    return d->errors > errors_before || P.silent_failures > 0;
}
