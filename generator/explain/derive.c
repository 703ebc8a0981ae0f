/* derive.c - the derivation engine: the named derivatives of f and y, their general forms and their values at a point. */
#include <stdlib.h>
#include <string.h>
#include "explain/explain_internal.h"
#include "core/core.h"

/* e with syms[k] -> exact(vals[k]), made exact again (what the values make numbers only, such as
 * sin(1/20), becomes its exact value): the algebra stays exact, see gx_exact. */
static gx_ex xp_subs_exact(gx_ctx *g, gx_ex e, int n, const gx_ex *syms, const gx_ex *vals)
{
    gx_ex *exact = malloc((size_t)(n > 0 ? n : 1) * sizeof *exact);
    int ok = exact != NULL && e >= 0;
    for (int k = 0; k < n && ok; k++)
        ok = (exact[k] = gx_exact(g, vals[k])) >= 0;
    gx_ex r = ok ? gx_subs(g, e, n, syms, exact) : -1;
    free(exact);
    return r < 0 ? -1 : gx_exact(g, r);
}

/* e at the point: substituted, then simplified. -1 when it is undefined there (or GiNaC
 * failed); the message is in gx_last_error. */
gx_ex xp_at_point(xctx *X, gx_ex e)
{
    gx_ex r = xp_subs_exact(X->g, gx_exact(X->g, e), X->nvar, X->var_sym, X->var_val);
    if (r >= 0 && X->nover)
        r = xp_subs_exact(X->g, r, X->nover, X->over_sym, X->over_val);
    if (r >= 0 && X->sign_assumption)
        r = xp_apply_sign_assumption(X, r);
    return r < 0 ? -1 : xp_simplest(X, r, 1);
}

const aero_var *xp_col_var(const aero_model *m, int block, int col)
{
    return block == B_FU || block == B_YU ? &m->inputs[col] : &m->states[col];
}

static char *entry_name(const aero_model *m, int block, int row, int col)
{
    if (block <= B_FU)
        return aero_derivative_name(m, row, block == B_FX ? AERO_ROLE_STATE
                                            : block == B_FXD ? AERO_ROLE_XDOT : AERO_ROLE_INPUT,
                                    col);
    aero_buf b = {0};
    aero_buf_printf(&b, "%s_%s%s", m->defs[m->outputs[row]].var.name,
                    xp_col_var(m, block, col)->name, block == B_YXD ? "dot" : "");
    return xp_take(&b);
}

static gx_ex *block_of(const aero_derived *dv, int block)
{
    gx_ex *const blocks[NBLOCK] = {dv->fx, dv->fxd, dv->fu, dv->yx, dv->yxd, dv->yu};
    return blocks[block];
}

gx_ex xp_entry_chain(const aero_model *m, const aero_derived *dv, const dentry *en)
{
    int rows = en->block <= B_FU ? m->nx : m->ny;
    return block_of(dv, en->block)[en->row + en->col * rows];
}

/* The variable the entry differentiates by. */
static gx_ex entry_var(const aero_model *m, const dentry *en)
{
    if (en->block == B_FXD || en->block == B_YXD)
        return m->xdots[en->col].sym;
    return xp_col_var(m, en->block, en->col)->sym;
}

void xp_entries_free(dentry *es, int n)
{
    for (int k = 0; es && k < n; k++)
        free(es[k].name);
    free(es);
}

/* Every (block, row, col) of f (and of y when with_outputs), in report order: by equation (or
 * output), then states, xdots, inputs. nonzero_only: skip structural zeros. */
int xp_list_entries(const aero_model *m, const aero_derived *dv, int with_outputs,
                    int nonzero_only, dentry **out, int *nout)
{
    int cap = (m->nx + (with_outputs ? m->ny : 0)) * (2 * m->nx + m->nu);
    dentry *es = calloc((size_t)(cap ? cap : 1), sizeof *es);
    int n = 0;
    if (!es)
        return -1;
    for (int part = 0; part < (with_outputs ? 2 : 1); part++) {
        int rows = part == 0 ? m->nx : m->ny;
        for (int row = 0; row < rows; row++)
            for (int b = part * 3; b < part * 3 + 3; b++) {
                int cols = b == B_FU || b == B_YU ? m->nu : m->nx;
                for (int col = 0; col < cols; col++) {
                    dentry en = {NULL, b, row, col};
                    if (nonzero_only && gx_is_zero(m->gx, xp_entry_chain(m, dv, &en)))
                        continue;
                    en.name = entry_name(m, b, row, col);
                    if (!en.name) {
                        xp_entries_free(es, n);
                        return -1;
                    }
                    es[n++] = en;
                }
            }
    }
    *out = es;
    *nout = n;
    return 0;
}

/* The equation's right-hand side (or the output) with every definition expanded: cached per
 * row, since each row is differentiated by every column. */
static gx_ex expanded_row(aero_model *m, const aero_derived *dv, row_cache *rc, const dentry *en)
{
    int is_f = en->block <= B_FU;
    gx_ex *slot = is_f ? &rc->f[en->row] : &rc->y[en->row];
    if (*slot < 0)
        *slot = aero_expand_defs_exact(m, dv, is_f ? dv->f[en->row] : dv->y[en->row]);
    return *slot;
}

int xp_row_cache_init(const aero_model *m, row_cache *rc)
{
    rc->f = malloc((size_t)(m->nx ? m->nx : 1) * sizeof *rc->f);
    rc->y = malloc((size_t)(m->ny ? m->ny : 1) * sizeof *rc->y);
    if (!rc->f || !rc->y)
        return -1;
    for (int i = 0; i < m->nx; i++)
        rc->f[i] = -1;
    for (int i = 0; i < m->ny; i++)
        rc->y[i] = -1;
    return 0;
}

void xp_row_cache_free(row_cache *rc)
{
    free(rc->f);
    free(rc->y);
}

gx_ex xp_entry_general(aero_model *m, const aero_derived *dv, row_cache *rc, const dentry *en)
{
    gx_ex full = expanded_row(m, dv, rc, en);
    gx_ex d = full < 0 ? -1 : gx_diff(m->gx, full, entry_var(m, en));
    return d < 0 ? -1 : gx_exact(m->gx, d); /* a table's partial may be numbers only */
}

int xp_find_entry(const aero_model *m, const aero_derived *dv, const char *name, dentry *out)
{
    dentry *all = NULL;
    int n = 0;
    if (xp_list_entries(m, dv, 1, 0, &all, &n) != 0)
        return -1;
    int found = 0;
    for (int k = 0; k < n && !found; k++)
        if (!strcmp(all[k].name, name)) {
            *out = all[k];
            out->name = all[k].name;
            all[k].name = NULL;
            found = 1;
        }
    xp_entries_free(all, n);
    return found ? 0 : 1;
}

int aero_explain_derivative(aero_model *m, aero_derived *dv, const char *name, const char *point,
                            int sign_assumption, gx_ex *general, gx_ex *at_point_out)
{
    if (general)
        *general = -1;
    if (at_point_out)
        *at_point_out = -1;
    if (!m || !m->gx || !dv || !name)
        return -1;
    dentry en;
    int r = xp_find_entry(m, dv, name, &en);
    if (r)
        return r > 0 ? 1 : -1;
    free(en.name);
    xctx X;
    row_cache rc = {0};
    int status = 0;
    if (xctx_init(&X, m, dv) != 0 || xp_row_cache_init(m, &rc) != 0) {
        status = -1;
        goto done;
    }
    X.sign_assumption = sign_assumption;
    gx_ex g = xp_entry_general(m, dv, &rc, &en);
    if (g < 0) {
        status = -1;
        goto done;
    }
    if (general)
        *general = g;
    const aero_point *pt = xp_find_point(m, point);
    if (!pt) {
        status = 2;
        goto done;
    }
    aero_diag quiet;
    aero_diag_init(&quiet, stderr);
    if (xp_setup_point(&X, pt, &quiet) != 0) {
        status = -1;
        goto done;
    }
    gx_ex a = xp_at_point(&X, g);
    if (a < 0)
        status = 3;
    else if (at_point_out)
        *at_point_out = a;
done:
    xp_row_cache_free(&rc);
    xctx_free(&X);
    return status;
}

