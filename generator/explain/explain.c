/* explain.c - the report writers: the text and Markdown layout of the derivation report (aero_explain). */
#include <stdlib.h>
#include <string.h>
#include "explain/explain_internal.h"
#include "front/expr.h"
#include "core/core.h"

typedef struct report {
    xctx *X;
    const aero_explain_options *opt;
    int md;
    aero_buf out;
    aero_diag *d;
} report;

/* TeX of the entry's name: X_{u}, M_{\dot{w}}, \alpha_{u}. */
static void entry_name_tex(const aero_model *m, const dentry *en, aero_buf *b)
{
    const char *var = xp_col_var(m, en->block, en->col)->name;
    size_t nl = strlen(en->name) - strlen(var) - 1 - (en->block == B_FXD || en->block == B_YXD ? 3 : 0);
    char *letter = malloc(nl + 1);
    if (!letter) {
        b->failed = 1;
        return;
    }
    memcpy(letter, en->name, nl);
    letter[nl] = '\0';
    aero_buf l = {0};
    xp_name_tex(letter, &l);
    char *lt = xp_take(&l);
    int has_sub = lt && strchr(lt, '_') != NULL;
    aero_buf_printf(b, has_sub ? "{%s}_{" : "%s_{", lt ? lt : "");
    xp_column_tex(m, en->block == B_FXD || en->block == B_YXD ? m->nx + en->col
                  : en->block == B_FU || en->block == B_YU ? 2 * m->nx + en->col : en->col, b);
    aero_buf_puts(b, "}");
    free(lt);
    free(letter);
}

/* What the entry is the derivative of, and by what: "der(u)" / "u" and their TeX. */
static void entry_meaning(const aero_model *m, const dentry *en, int latex, aero_buf *b)
{
    int is_f = en->block <= B_FU;
    int col = en->block == B_FXD || en->block == B_YXD ? m->nx + en->col
              : en->block == B_FU || en->block == B_YU ? 2 * m->nx + en->col : en->col;
    if (!latex) {
        if (is_f)
            aero_buf_printf(b, "d der(%s) / d ", m->states[en->row].name);
        else
            aero_buf_printf(b, "d %s / d ", m->defs[m->outputs[en->row]].var.name);
        if (col >= m->nx && col < 2 * m->nx)
            aero_buf_printf(b, "der(%s)", m->states[col - m->nx].name);
        else
            xp_column_label(m, col, b);
        return;
    }
    aero_buf_puts(b, "\\frac{\\partial ");
    if (is_f) {
        aero_buf_puts(b, "\\dot{");
        xp_name_tex(m->states[en->row].name, b);
        aero_buf_puts(b, "}");
    } else {
        xp_name_tex(m->defs[m->outputs[en->row]].var.name, b);
    }
    aero_buf_puts(b, "}{\\partial ");
    xp_column_tex(m, col, b);
    aero_buf_puts(b, "}");
}

static int emit_formula(report *R, const char *label, const char *lhs_text, const char *lhs_tex,
                        gx_ex e, int with_tex)
{
    char *t = xp_print_ex(R->X, e, 0);
    char *x = with_tex || R->md ? xp_print_ex(R->X, e, 1) : NULL;
    if (!t || ((with_tex || R->md) && !x)) {
        free(t);
        free(x);
        return -1;
    }
    if (R->md) {
        aero_buf_printf(&R->out, "%s\n\n$$%s = %s$$\n\n", label, lhs_tex, x);
        if (with_tex)
            aero_buf_printf(&R->out, "`%s = %s`\n\n", lhs_text, t);
    } else {
        aero_buf_printf(&R->out, "  %-14s%s = %s\n", label, lhs_text, t);
        if (with_tex)
            aero_buf_printf(&R->out, "  %-14s%s = %s\n", "", lhs_tex, x);
    }
    free(t);
    free(x);
    return 0;
}

/* The temporaries e uses, transitively, marked in used[]. */
/* Marks the temporaries e uses, and the ones those use: a worklist, since a
 * chain of lets makes a chain of temporaries as long. */
static int mark_temps(xctx *X, gx_ex e, char *used)
{
    int *work = malloc((size_t)(X->ntemp ? X->ntemp : 1) * sizeof *work);
    int nwork = 0, rc = 0;
    if (!work)
        return -1;
    for (;;) {
        int n = gx_symbols_in(X->g, e, NULL, 0);
        int *ids = n < 0 ? NULL : malloc((size_t)(n ? n : 1) * sizeof *ids);
        if (!ids) {
            rc = -1;
            break;
        }
        gx_symbols_in(X->g, e, ids, n);
        for (int k = 0; k < n; k++) {
            if (ids[k] >= X->m->nsyms || X->m->roles[ids[k]].role != AERO_ROLE_DTEMP)
                continue;
            int t = X->m->roles[ids[k]].index;
            if (t < 0 || t >= X->ntemp || used[t])
                continue;
            used[t] = 1; /* each temp enters the worklist once: ntemp is room enough */
            work[nwork++] = t;
        }
        free(ids);
        if (!nwork)
            break;
        e = X->dv->dtemp_ex[work[--nwork]];
    }
    free(work);
    return rc;
}

static int uses_intermediates(xctx *X, gx_ex e)
{
    int n = gx_symbols_in(X->g, e, NULL, 0);
    if (n <= 0)
        return 0;
    int *ids = malloc((size_t)n * sizeof *ids);
    if (!ids)
        return 0;
    gx_symbols_in(X->g, e, ids, n);
    int found = 0;
    for (int k = 0; k < n && !found; k++)
        found = ids[k] < X->m->nsyms && (X->m->roles[ids[k]].role == AERO_ROLE_DEF ||
                                         X->m->roles[ids[k]].role == AERO_ROLE_DTEMP);
    free(ids);
    return found;
}

static int emit_chain(report *R, const char *lhs_text, const char *lhs_tex, gx_ex chain)
{
    xctx *X = R->X;
    if (!uses_intermediates(X, chain))
        return 0;
    char *used = calloc((size_t)(X->ntemp ? X->ntemp : 1), 1);
    if (!used || mark_temps(X, chain, used) != 0) {
        free(used);
        return -1;
    }
    int rc = emit_formula(R, R->md ? "Chain rule through the model's named intermediates:"
                                   : "chain rule:",
                          lhs_text, lhs_tex, chain, 0);
    /* Top-down: diff.c stores temporaries after the ones they use. */
    int first = 1;
    for (int t = X->ntemp - 1; t >= 0 && rc == 0; t--) {
        if (!used[t])
            continue;
        rendered sym;
        if (xp_render(X, X->dv->dtemp_sym[t], &sym) != 0) {
            xp_rendered_free(&sym);
            rc = -1;
            break;
        }
        /* The temp's own text is "(dD/du)": drop the parentheses on the left-hand side. */
        size_t n = strlen(sym.text);
        if (n > 2 && sym.text[0] == '(' && sym.text[n - 1] == ')') {
            memmove(sym.text, sym.text + 1, n - 2);
            sym.text[n - 2] = '\0';
        }
        gx_ex shown = xp_simplest(X, X->dv->dtemp_ex[t], 0);
        if (shown < 0) {
            xp_rendered_free(&sym);
            rc = -1;
            break;
        }
        if (R->md) {
            char *x = xp_print_ex(X, shown, 1);
            if (x)
                aero_buf_printf(&R->out, "$$%s = %s$$\n\n", sym.tex, x);
            rc = x ? 0 : -1;
            free(x);
        } else {
            char *tx = xp_print_ex(X, shown, 0);
            if (tx)
                aero_buf_printf(&R->out, "  %-14s%s = %s\n", first ? "  where" : "", sym.text, tx);
            first = 0;
            rc = tx ? 0 : -1;
            free(tx);
        }
        xp_rendered_free(&sym);
    }
    free(used);
    return rc;
}

static int emit_entry(report *R, row_cache *rc, const dentry *en)
{
    xctx *X = R->X;
    aero_model *m = X->m;
    aero_buf lt = {0}, meaning = {0};
    entry_name_tex(m, en, &lt);
    char *lhs_tex = xp_take(&lt);
    entry_meaning(m, en, R->md, &meaning);
    char *what = xp_take(&meaning);
    if (!lhs_tex || !what) {
        free(lhs_tex);
        free(what);
        return -1;
    }
    const char *lhs = en->name;
    if (R->md)
        aero_buf_printf(&R->out, "## `%s`: $%s = %s$\n\n", lhs, lhs_tex, what);
    else
        aero_buf_printf(&R->out, "%s = %s\n", lhs, what);
    free(what);

    int status = 0;
    gx_ex chain = xp_entry_chain(m, X->dv, en);
    if (gx_is_zero(X->g, chain)) {
        aero_buf_puts(&R->out,
                      R->md ? "Identically zero: the equation does not depend on it.\n\n"
                            : "  identically zero: the equation does not depend on it\n\n");
        free(lhs_tex);
        return 0;
    }
    if (!R->opt->omit_chain && emit_chain(R, lhs, lhs_tex, chain) != 0)
        status = -1;
    /* The general form substitutes every definition away: GiNaC recurses on
     * its depth, so past a limit it is left out (and the point value with it). */
    int depth = status == 0 ? aero_def_depth(m, en->block <= B_FU ? X->dv->f[en->row] : X->dv->y[en->row]) : 0;
    if (depth > AERO_EXPAND_DEPTH_MAX) {
        aero_buf_printf(&R->out,
                        R->md ? "General form omitted: it nests %d definitions, more than the %d "
                                "that explain expands.\n\n"
                              : "  general form omitted: it nests %d definitions, more than the %d "
                                "that explain expands\n",
                        depth, AERO_EXPAND_DEPTH_MAX);
        if (!R->md)
            aero_buf_puts(&R->out, "\n");
        free(lhs_tex);
        return 0;
    }
    gx_ex general = status == 0 ? xp_entry_general(m, X->dv, rc, en) : -1;
    if (general < 0)
        status = -1;
    if (status == 0 && !R->opt->omit_general) {
        gx_ex shown = xp_simplest(X, general, 0);
        if (shown < 0 || emit_formula(R, R->md ? "In general:" : "general:", lhs, lhs_tex, shown,
                                      1) != 0)
            status = -1;
    }
    if (status == 0 && X->pt) {
        gx_ex at = xp_at_point(X, general);
        char label[300];
        snprintf(label, sizeof label, R->md ? "At point `%s`:" : "at %s:", X->pt->name);
        if (at < 0) {
            const char *why = gx_last_error(X->g, NULL, NULL);
            aero_warning(R->d, (aero_loc){m->file, 0, 0}, "%s is undefined at point '%s': %s",
                         en->name, X->pt->name, why);
            aero_buf_printf(&R->out,
                            R->md ? "%s undefined there (%s).\n\n" : "  %-14sundefined (%s)\n",
                            label, why);
        } else if (emit_formula(R, label, lhs, lhs_tex, at, 1) != 0) {
            status = -1;
        } else {
            double v;
            if (xp_param_numeric(X, at, &v) == 0 && R->md)
                aero_buf_printf(&R->out, "Value with the parameter values: %.6g\n\n", v);
            else if (xp_param_numeric(X, at, &v) == 0)
                aero_buf_printf(&R->out, "  %-14s%.6g with the parameter values\n", "", v);
        }
    }
    if (!R->md)
        aero_buf_puts(&R->out, "\n");
    free(lhs_tex);
    if (status)
        aero_error(R->d, (aero_loc){m->file, 0, 0}, "cannot explain %s: %s", en->name,
                   gx_last_error(X->g, NULL, NULL));
    return status;
}

static void emit_header(report *R)
{
    xctx *X = R->X;
    const aero_model *m = X->m;
    aero_buf *o = &R->out;
    if (R->md)
        aero_buf_printf(o, "# Derivation report: `%s`\n\n%s (`%s`).\n\n", m->name, m->description,
                        m->file);
    else
        aero_buf_printf(o, "Derivation report for model %s: %s\nmodel file: %s\n", m->name,
                        m->description, m->file);
    if (!X->pt) {
        aero_buf_puts(o, R->md ? "The model has no operating point: only the general forms are "
                                 "given.\n\n"
                               : "the model has no operating point: only the general forms are "
                                 "given\n");
    } else {
        aero_buf_printf(o, R->md ? "Point `%s`:" : "point %s:", X->pt->name);
        int any = 0;
        for (int e = 0; e < X->pt->n; e++) {
            const aero_point_entry *en = &X->pt->entries[e];
            char *t = NULL, *x = NULL;
            expr_info info;
            gx_ex v = -1;
            if (expr_check(&en->src, NULL, &info) == 0) {
                int off;
                v = expr_to_gx_by_name(X->g, &en->src, &info, &off);
                expr_info_free(&info);
            }
            if (v >= 0) {
                t = xp_print_ex(X, v, 0);
                x = xp_print_ex(X, v, 1);
            }
            aero_buf nt = {0};
            xp_name_tex(en->name, &nt);
            char *ntex = xp_take(&nt);
            if (R->md)
                aero_buf_printf(o, "%s $%s = %s$", any ? "," : "", ntex ? ntex : en->name,
                                x ? x : en->src.text);
            else
                aero_buf_printf(o, "%s %s = %s", any ? "," : "", en->name, t ? t : en->src.text);
            any = 1;
            free(ntex);
            free(t);
            free(x);
        }
        aero_buf_puts(o, any ? "; " : " ");
        /* The report is symbolic and never evaluates the residual, so it cannot say whether
         * the point is an equilibrium; it says what it assumes instead. */
        aero_buf_puts(o, R->md ? "every other state and input is 0, and the formulas take "
                                 "$\\dot{x} = 0$ (an assumption of this report, not a property "
                                 "of the point: `aerolin linearize` resolves $\\dot{x}$ there and "
                                 "warns when the point is not an equilibrium).\n\n"
                               : "every other state and input 0; the formulas take der(x) = 0 (an "
                                 "assumption of this report, not a property of the point: "
                                 "`aerolin linearize` resolves der(x) there and warns when the "
                                 "point is not an equilibrium)\n");
    }
    aero_buf_puts(o, R->md ? "Parameters stay symbolic" : "parameters stay symbolic");
    if (X->nover)
        aero_buf_puts(o, " except the point's overrides");
    if (X->sign_assumption && X->pt)
        aero_buf_puts(o, R->md ? "; at the point, $\\sqrt{x^2}$, $|x|$, $\\operatorname{sign}(x)$ "
                                 "and $\\operatorname{atan2}(k \\sin a, k \\cos a)$ are resolved "
                                 "with the signs (and ranges) of $x$, $k$ and $a$ at the parameter "
                                 "values, so the formulas hold for parameters near those "
                                 "values.\n\n"
                               : "; at the point, sqrt(x^2), abs(x), sign(x) and atan2(k*sin(a), "
                                 "k*cos(a)) are resolved with the signs (and ranges) of x, k and a "
                                 "at the parameter values, so the formulas hold for parameters "
                                 "near those values\n");
    else
        aero_buf_puts(o, R->md ? ".\n\n" : "\n");
    if (!R->md)
        aero_buf_puts(o, "\n");
}

int aero_explain(aero_model *m, aero_derived *dv, const aero_explain_options *opt, FILE *out)
{
    static const aero_explain_options defaults = {0};
    aero_diag fallback;
    aero_diag_init(&fallback, stderr);
    if (!opt)
        opt = &defaults;
    aero_diag *d = opt->diag ? opt->diag : &fallback;
    aero_loc at = {m ? m->file : NULL, 0, 0};
    if (!m || !m->gx || !dv || !out) {
        aero_error(d, at, "internal: explain needs a differentiated model and an output stream");
        return 1;
    }
    xctx X;
    report R = {&X, opt, opt->format == AERO_EXPLAIN_MARKDOWN, {0}, d};
    dentry *es = NULL;
    int nes = 0, status = 0;
    row_cache rc = {0};
    if (xctx_init(&X, m, dv) != 0 || xp_row_cache_init(m, &rc) != 0) {
        aero_error(d, at, "out of memory");
        status = 1;
        goto done;
    }
    X.sign_assumption = !opt->no_sign_assumption;
    const aero_point *pt = xp_find_point(m, opt->point);
    if (opt->point && !pt) {
        aero_error(d, at, "no point named '%s' in model %s", opt->point, m->name);
        status = 1;
        goto done;
    }
    if (pt && xp_setup_point(&X, pt, d) != 0) {
        status = 1;
        goto done;
    }
    if (opt->nnames > 0) {
        es = calloc((size_t)opt->nnames, sizeof *es);
        if (!es) {
            aero_error(d, at, "out of memory");
            status = 1;
            goto done;
        }
        for (int k = 0; k < opt->nnames; k++) {
            int r = xp_find_entry(m, dv, opt->names[k], &es[nes]);
            if (r == 0)
                nes++;
            else if (r > 0)
                aero_error(d, at, "model %s has no derivative named '%s'", m->name, opt->names[k]);
            else
                aero_error(d, at, "out of memory");
            if (r)
                status = 1;
        }
        if (status)
            goto done;
    } else if (xp_list_entries(m, dv, opt->include_outputs, 1, &es, &nes) != 0) {
        aero_error(d, at, "out of memory");
        status = 1;
        goto done;
    }
    emit_header(&R);
    for (int k = 0; k < nes; k++)
        if (emit_entry(&R, &rc, &es[k]) != 0)
            status = 1;
    if (R.out.failed) {
        aero_error(d, at, "out of memory");
        status = 1;
    }
    if (R.out.s && fwrite(R.out.s, 1, R.out.len, out) != R.out.len) {
        aero_error(d, at, "cannot write the report");
        status = 1;
    }
done:
    free(xp_take(&R.out));
    xp_entries_free(es, nes);
    xp_row_cache_free(&rc);
    xctx_free(&X);
    return status;
}

