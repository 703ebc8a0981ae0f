/* daveml_tables.c - DAVE-ML breakpoints, gridded tables and functions as table statements and lookups. */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <string.h>

#include "front/daveml_internal.h"

/* ---- collecting the tables and functions --------------------------------------------------------- */
static int add_bp(translator *t, const char *id, const char *ident, xmlNode *n, xmlNode *vals)
{
    double *v = NULL;
    int cnt = parse_list(t, vals, el_name(vals), &v);
    if (cnt < 0)
        return -1;
    if (cnt < 2) {
        dml_err(t, vals, "<%s> holds %d breakpoint%s; aerolin's tables need at least 2 per dimension",
                el_name(vals), cnt, cnt == 1 ? "" : "s");
        return -1;
    }
    for (int k = 1; k < cnt; k++) {
        if (!(v[k] > v[k - 1])) {
            dml_err(t, vals, "breakpoints must be strictly increasing: value %d (%g) follows %g", k + 1,
                    v[k], v[k - 1]);
            return -1;
        }
    }
    GROW(t->bps, t->nbp, t->nbp_cap);
    dml_bp *b = &t->bps[t->nbp];
    b->id = id;
    b->ident = ident;
    b->node = n;
    b->n = cnt;
    b->v = v;
    claim_name(t, ident, kprintf(t, "breakpoint set '%s'", *id ? id : ident), n);
    return t->nbp++;
}

void collect_breakpoints(translator *t, xmlNode *n)
{
    const char *id = attr(t, n, "bpID");
    if (!id || !*id) {
        dml_err(t, n, "<breakpointDef> without a bpID");
        return;
    }
    if (find_bp(t, id) >= 0) {
        dml_err(t, n, "a second breakpointDef with bpID '%s'", id);
        return;
    }
    xmlNode *vals = NULL;
    for (xmlNode *c = first_el(n->children); c; c = next_el(c)) {
        if (is_documentation(c))
            continue;
        if (is_el(c, "bpVals") && !vals)
            vals = c;
        else
            dml_err(t, c, "<%s> inside <breakpointDef> is not supported", el_name(c));
    }
    if (!vals) {
        dml_err(t, n, "<breakpointDef> '%s' has no <bpVals>", id);
        return;
    }
    add_bp(t, id, make_ident(t, id, NULL), n, vals);
}

/* A gridded table (griddedTableDef or griddedTable); ident_base names it. Returns its index or -1. */
int collect_table(translator *t, xmlNode *n, const char *id, const char *ident_base)
{
    xmlNode *refs = NULL, *data = NULL;
    for (xmlNode *c = first_el(n->children); c; c = next_el(c)) {
        if (is_documentation(c))
            continue;
        if (is_el(c, "breakpointRefs") && !refs)
            refs = c;
        else if (is_el(c, "dataTable") && !data)
            data = c;
        else if (is_el(c, "uncertainty") || is_el(c, "confidenceBound"))
            dml_warn(t, c, "<%s> of a table is ignored: aerolin evaluates the nominal model", el_name(c));
        else
            dml_err(t, c, "<%s> inside <%s> is not supported", el_name(c), el_name(n));
    }
    if (!refs || !data) {
        dml_err(t, n, "<%s> needs <breakpointRefs> and <dataTable>", el_name(n));
        return -1;
    }
    dml_table tb = {0};
    tb.id = id;
    tb.ident_base = ident_base;
    tb.node = n;
    tb.data_node = data;
    int ok = 1;
    long expect = 1;
    for (xmlNode *c = first_el(refs->children); c; c = next_el(c)) {
        if (!is_el(c, "bpRef")) {
            dml_err(t, c, "<%s> inside <breakpointRefs> (only <bpRef>)", el_name(c));
            ok = 0;
            continue;
        }
        const char *bp = attr(t, c, "bpID");
        int k = bp ? find_bp(t, bp) : -1;
        if (k < 0) {
            dml_err(t, c, "<bpRef bpID=\"%s\">: no breakpointDef has that bpID", bp ? bp : "");
            ok = 0;
            continue;
        }
        if (tb.nbp == AERO_DML_MAX_DIMS) {
            dml_err(t, c, "table '%s' has more than %d dimensions, the most aerolin's tables have",
                    id ? id : ident_base, AERO_DML_MAX_DIMS);
            ok = 0;
            break;
        }
        tb.bps = xgrow(tb.bps, (size_t)(tb.nbp + 1) * sizeof *tb.bps);
        tb.bps[tb.nbp++] = k;
        expect *= t->bps[k].n;
        if (expect > 100000000L) {
            dml_err(t, refs, "table '%s' would have more than 10^8 values", id ? id : ident_base);
            ok = 0;
            break;
        }
    }
    if (tb.bps)
        keep(t, tb.bps);
    if (tb.nbp == 0 && ok) {
        dml_err(t, refs, "<breakpointRefs> names no breakpoint set");
        ok = 0;
    }
    if (!ok)
        return -1;
    tb.nval = parse_list(t, data, "dataTable", &tb.vals);
    if (tb.nval < 0)
        return -1;
    if (tb.nval != expect) {
        sbuf dims = {0};
        for (int k = 0; k < tb.nbp; k++)
            sb_printf(&dims, "%s%d", k ? " x " : "", t->bps[tb.bps[k]].n);
        dml_err(t, data, "table '%s' has %d values; its breakpoint sets (%s) need %ld", id ? id : ident_base,
                tb.nval, dims.s, expect);
        free(dims.s);
        return -1;
    }
    GROW(t->tables, t->ntable, t->ntable_cap);
    t->tables[t->ntable] = tb;
    return t->ntable++;
}

void reject_ungridded(translator *t, xmlNode *n)
{
    if (is_el(n, "ungriddedTableDef")) {
        t->ungridded = xgrow(t->ungridded, (size_t)(t->nungridded + 1) * sizeof *t->ungridded);
        t->ungridded[t->nungridded++] = n;
    }
    dml_err(t, n, "<%s>: ungridded tables are not supported by aerolin (only gridded tables: "
                  "breakpointDef + griddedTableDef)",
            el_name(n));
}

/* Reads independentVarRef/independentVarPts attributes shared by both forms. */
static int read_arg(translator *t, xmlNode *c, dml_arg *a, int allow_minmax)
{
    memset(a, 0, sizeof *a);
    a->node = c;
    const char *varid = attr(t, c, "varID");
    a->var = varid ? find_var(t, varid) : -1;
    if (a->var < 0) {
        dml_err(t, c, "<%s varID=\"%s\">: no variableDef has that varID", el_name(c), varid ? varid : "");
        return -1;
    }
    int ok = 0;
    if (allow_minmax) {
        int r1 = attr_number(t, c, "min", &a->min), r2 = attr_number(t, c, "max", &a->max);
        if (r1 < 0 || r2 < 0)
            ok = -1;
        a->has_min = r1 > 0;
        a->has_max = r2 > 0;
        if (a->has_min && a->has_max && a->min > a->max) {
            dml_err(t, c, "min %g is larger than max %g", a->min, a->max);
            ok = -1;
        }
    }
    const char *ex = attr(t, c, "extrapolate");
    if (!ex || !strcmp(ex, "neither")) {
        a->extrap_lo = a->extrap_hi = 0;
    } else if (!strcmp(ex, "min")) {
        a->extrap_lo = 1;
    } else if (!strcmp(ex, "max")) {
        a->extrap_hi = 1;
    } else if (!strcmp(ex, "both")) {
        a->extrap_lo = a->extrap_hi = 1;
    } else {
        dml_err(t, c, "extrapolate=\"%s\" (neither, min, max or both)", ex);
        ok = -1;
    }
    const char *ip = attr(t, c, "interpolate");
    if (!ip || !strcmp(ip, "linear")) {
        a->cubic = 0;
    } else if (!strcmp(ip, "cubicSpline")) {
        a->cubic = 1;
        dml_warn(t, c, "interpolate=\"cubicSpline\": aerolin's cubic tables are C1 Hermite with three-point "
                       "slopes, whose values between breakpoints differ from a cubic spline's");
    } else if (!strcmp(ip, "discrete") || !strcmp(ip, "floor") || !strcmp(ip, "ceiling") ||
               !strcmp(ip, "quadraticSpline")) {
        dml_err(t, c, "interpolate=\"%s\" is not supported (linear or cubicSpline)", ip);
        ok = -1;
    } else {
        dml_err(t, c, "interpolate=\"%s\" is not a DAVE-ML interpolation", ip);
        ok = -1;
    }
    return ok;
}

static void define_by_function(translator *t, xmlNode *fnode, xmlNode *depnode, int fn)
{
    const char *varid = attr(t, depnode, "varID");
    int v = varid ? find_var(t, varid) : -1;
    if (v < 0) {
        dml_err(t, depnode, "<%s varID=\"%s\">: no variableDef has that varID", el_name(depnode),
                varid ? varid : "");
        return;
    }
    if (t->vx[v].math) {
        dml_err(t, fnode, "function defines '%s', which already has a <calculation> (line %d)", varid,
                node_line(t->vx[v].math));
        return;
    }
    if (t->vx[v].fn >= 0) {
        dml_err(t, fnode, "a second function defines '%s' (the first is at line %d)", varid,
                node_line(t->fns[t->vx[v].fn].node));
        return;
    }
    t->vx[v].fn = fn;
    t->fns[fn].dep = v;
}

void collect_function(translator *t, xmlNode *n)
{
    GROW(t->fns, t->nfn, t->nfn_cap);
    int fi = t->nfn;
    dml_fn *f = &t->fns[fi];
    memset(f, 0, sizeof *f);
    f->node = n;
    f->dep = -1;
    f->table = -1;
    const char *fname = attr(t, n, "name");
    xmlNode *dep = NULL, *defn = NULL, *deppts = NULL;
    int nindep_pts = 0, nindep_ref = 0, ok = 1;
    xmlNode *pts[AERO_DML_MAX_DIMS];
    for (xmlNode *c = first_el(n->children); c; c = next_el(c)) {
        if (is_documentation(c))
            continue;
        if (is_el(c, "independentVarRef")) {
            nindep_ref++;
            f->args = xgrow(f->args, (size_t)(f->nargs + 1) * sizeof *f->args);
            if (read_arg(t, c, &f->args[f->nargs], 1) == 0)
                f->nargs++;
            else
                ok = 0;
        } else if (is_el(c, "independentVarPts")) {
            if (nindep_pts == AERO_DML_MAX_DIMS) {
                dml_err(t, c, "function '%s' has more than %d independentVarPts, the most aerolin's tables have",
                        fname ? fname : "", AERO_DML_MAX_DIMS);
                ok = 0;
                continue;
            }
            pts[nindep_pts++] = c;
            f->args = xgrow(f->args, (size_t)(f->nargs + 1) * sizeof *f->args);
            if (read_arg(t, c, &f->args[f->nargs], 0) == 0)
                f->nargs++;
            else
                ok = 0;
        } else if (is_el(c, "dependentVarRef") && !dep && !deppts) {
            dep = c;
        } else if (is_el(c, "dependentVarPts") && !dep && !deppts) {
            deppts = c;
        } else if (is_el(c, "functionDefn") && !defn) {
            defn = c;
        } else {
            dml_err(t, c, "<%s> inside <function> is not supported here", el_name(c));
            ok = 0;
        }
    }
    if (f->args)
        keep(t, f->args);
    t->nfn++;
    if (!ok)
        return;
    if (nindep_pts && nindep_ref) {
        dml_err(t, n, "function '%s' mixes independentVarPts and independentVarRef", fname ? fname : "");
        return;
    }
    if (nindep_pts) {
        if (!deppts) {
            dml_err(t, n, "function '%s' with independentVarPts needs a dependentVarPts", fname ? fname : "");
            return;
        }
        define_by_function(t, n, deppts, fi);
        if (f->dep < 0)
            return;
        /* a private table: breakpoints PREFIX_var_bpK, table PREFIX_var_table */
        const char *dep_id = t->vars[f->dep].varid;
        dml_table tb = {0};
        tb.ident_base = make_ident(t, dep_id, "table");
        tb.node = n;
        tb.data_node = deppts;
        long expect = 1;
        tb.bps = keep(t, xalloc((size_t)nindep_pts * sizeof *tb.bps));
        for (int k = 0; k < nindep_pts; k++) {
            int b = add_bp(t, "", make_ident(t, dep_id, kprintf(t, "bp%d", k + 1)), pts[k], pts[k]);
            if (b < 0)
                return;
            tb.bps[k] = b;
            expect *= t->bps[b].n;
        }
        tb.nbp = nindep_pts;
        tb.nval = parse_list(t, deppts, "dependentVarPts", &tb.vals);
        if (tb.nval < 0)
            return;
        if (tb.nval != expect) {
            dml_err(t, deppts, "dependentVarPts has %d values; the independentVarPts need %ld", tb.nval,
                    expect);
            return;
        }
        GROW(t->tables, t->ntable, t->ntable_cap);
        t->tables[t->ntable] = tb;
        t->fns[fi].table = t->ntable++;
        return;
    }
    if (!nindep_ref || !dep || !defn) {
        dml_err(t, n, "function '%s' needs independentVarRef elements, a dependentVarRef and a functionDefn",
                fname ? fname : "");
        return;
    }
    define_by_function(t, n, dep, fi);
    f = &t->fns[fi];
    if (f->dep < 0)
        return;
    xmlNode *body = first_el(defn->children);
    if (!body || next_el(body)) {
        dml_err(t, defn, "<functionDefn> must hold exactly one table or table reference");
        return;
    }
    if (is_el(body, "griddedTableRef")) {
        const char *id = attr(t, body, "gtID");
        int k = id ? find_table(t, id) : -1;
        if (k < 0) {
            for (int u = 0; id && u < t->nungridded; u++) {
                const char *utid = attr(t, t->ungridded[u], "utID");
                if (utid && !strcmp(utid, id)) {
                    dml_err(t, body, "<griddedTableRef gtID=\"%s\"> refers to the ungriddedTableDef at line %d; "
                                     "ungridded tables are not supported",
                            id, node_line(t->ungridded[u]));
                    return;
                }
            }
            dml_err(t, body, "<griddedTableRef gtID=\"%s\">: no griddedTableDef has that gtID", id ? id : "");
            return;
        }
        f->table = k;
    } else if (is_el(body, "griddedTableDef")) {
        /* collected before the functions (so references to it resolve); find it by its node */
        for (int k = 0; k < t->ntable; k++)
            if (t->tables[k].node == body)
                f->table = k;
        if (f->table < 0)
            return; /* it had errors */
    } else if (is_el(body, "griddedTable")) {
        f->table = collect_table(t, body, NULL, make_ident(t, t->vars[f->dep].varid, "table"));
        if (f->table < 0)
            return;
    } else if (is_el(body, "ungriddedTableRef") || is_el(body, "ungriddedTableDef") ||
               is_el(body, "ungriddedTable")) {
        reject_ungridded(t, body);
        return;
    } else {
        dml_err(t, body, "<%s> inside <functionDefn> is not supported", el_name(body));
        return;
    }
    if (t->tables[f->table].nbp != f->nargs) {
        dml_err(t, n, "function '%s' has %d independent variable%s but its table has %d breakpoint set%s",
                fname ? fname : "", f->nargs, f->nargs == 1 ? "" : "s", t->tables[f->table].nbp,
                t->tables[f->table].nbp == 1 ? "" : "s");
        f->table = -1;
    }
}

/* The table statement a function uses: the table with that function's extrapolation per argument. */
void choose_variant(translator *t, dml_fn *f)
{
    dml_table *tb = &t->tables[f->table];
    char *modes = keep(t, xalloc((size_t)f->nargs + 1));
    int cubic = f->nargs > 0 && f->args[0].cubic;
    for (int k = 0; k < f->nargs; k++) {
        modes[k] = f->args[k].extrap_lo || f->args[k].extrap_hi ? 'l' : 'c';
        if (f->args[k].cubic != cubic) {
            dml_err(t, f->args[k].node, "interpolate differs between the arguments of one table; aerolin "
                                        "interpolates a table in one way (linear or cubicSpline)");
            f->table = -1;
            return;
        }
    }
    for (int k = 0; k < tb->nvariant; k++) {
        if (!strcmp(tb->variants[k].modes, modes) && tb->variants[k].cubic == cubic) {
            f->variant = k;
            return;
        }
    }
    tb->variants = xgrow(tb->variants, (size_t)(tb->nvariant + 1) * sizeof *tb->variants);
    dml_variant *v = &tb->variants[tb->nvariant];
    v->modes = modes;
    v->cubic = cubic;
    if (tb->nvariant == 0) {
        v->ident = tb->ident_base;
    } else {
        v->ident = kprintf(t, "%s_v%d", tb->ident_base, tb->nvariant + 1);
    }
    claim_name(t, v->ident, kprintf(t, "table '%s'", tb->id ? tb->id : tb->ident_base), tb->node);
    f->variant = tb->nvariant++;
}

/* ---- writing the tables and their lookups -------------------------------------------------------- */
void emit_table(translator *t, dml_table *tb, dml_variant *v)
{
    sbuf head = {0};
    sb_printf(&head, "table %s(", v->ident);
    for (int k = 0; k < tb->nbp; k++)
        sb_printf(&head, "%s%s %s", k ? ", " : "", t->bps[tb->bps[k]].ident,
                  v->modes[k] == 'l' ? "linear" : "clamp");
    sb_printf(&head, ")%s = ", v->cubic ? " cubic" : "");
    int per_line = t->bps[tb->bps[tb->nbp - 1]].n;
    while (per_line > 12 && per_line % 2 == 0)
        per_line /= 2;
    if (per_line > 12)
        per_line = 10;
    emit_list(t, node_line(tb->data_node), head.s, tb->vals, tb->nval, per_line);
    free(head.s);
}

/* The argument of a lookup: the variable limited by the function's min/max and, where the table
 * extrapolates linearly on one side only, held at the last breakpoint on the other side. */
const char *lookup_arg(translator *t, const dml_arg *a, const dml_bp *bp, char mode)
{
    const char *x = t->vars[a->var].ident;
    int has_lo = a->has_min, has_hi = a->has_max;
    double lo = a->min, hi = a->max;
    if (mode == 'l') {
        if (!a->extrap_lo && (!has_lo || lo < bp->v[0])) {
            has_lo = 1;
            lo = bp->v[0];
        }
        if (!a->extrap_hi && (!has_hi || hi > bp->v[bp->n - 1])) {
            has_hi = 1;
            hi = bp->v[bp->n - 1];
        }
    } else {
        /* a clamped table already holds its end values: limits outside the breakpoints change nothing */
        if (has_lo && lo <= bp->v[0])
            has_lo = 0;
        if (has_hi && hi >= bp->v[bp->n - 1])
            has_hi = 0;
    }
    char slo[40], shi[40];
    aero_number_text(lo, slo);
    aero_number_text(hi, shi);
    if (has_lo && has_hi)
        return kprintf(t, "min(max(%s, %s), %s)", x, slo, shi);
    if (has_lo)
        return kprintf(t, "max(%s, %s)", x, slo);
    if (has_hi)
        return kprintf(t, "min(%s, %s)", x, shi);
    return x;
}
