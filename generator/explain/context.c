/* context.c - the context of one report: the derivative temporaries by name, and the operating point's values. */
#include <ctype.h>
#include <stdlib.h>
#include <string.h>
#include "explain/explain_internal.h"
#include "front/expr.h"

void xctx_free(xctx *X)
{
    free(X->temp_def);
    free(X->temp_col);
    free(X->var_sym);
    free(X->var_val);
    free(X->over_sym);
    free(X->over_val);
    free(X->param_value);
}

void xp_column_label(const aero_model *m, int col, aero_buf *b)
{
    if (col < m->nx)
        aero_buf_puts(b, m->states[col].name);
    else if (col < 2 * m->nx)
        aero_buf_printf(b, "%sdot", m->states[col - m->nx].name);
    else
        aero_buf_puts(b, m->inputs[col - 2 * m->nx].name);
}

/* diff.c names a temporary d_<def>_<column label>, with _<n> appended on a clash. */
static int name_is_temp_of(const char *name, const char *def, const char *label)
{
    size_t nd = strlen(def), nl = strlen(label);
    if (strncmp(name, "d_", 2) || strncmp(name + 2, def, nd) || name[2 + nd] != '_' ||
        strncmp(name + 3 + nd, label, nl))
        return 0;
    const char *rest = name + 3 + nd + nl;
    if (!*rest)
        return 1;
    if (*rest++ != '_' || !*rest)
        return 0;
    for (; *rest; rest++)
        if (!isdigit((unsigned char)*rest))
            return 0;
    return 1;
}

static int map_temps(xctx *X)
{
    const aero_model *m = X->m;
    X->ntemp = X->dv ? X->dv->ntemp : 0;
    X->temp_def = malloc((size_t)(X->ntemp ? X->ntemp : 1) * sizeof *X->temp_def);
    X->temp_col = malloc((size_t)(X->ntemp ? X->ntemp : 1) * sizeof *X->temp_col);
    if (!X->temp_def || !X->temp_col)
        return -1;
    int ncol = 2 * m->nx + m->nu;
    char **labels = calloc((size_t)(ncol ? ncol : 1), sizeof *labels);
    if (!labels)
        return -1;
    int rc = 0;
    for (int c = 0; c < ncol && rc == 0; c++) {
        aero_buf b = {0};
        xp_column_label(m, c, &b);
        labels[c] = xp_take(&b);
        if (!labels[c])
            rc = -1;
    }
    for (int k = 0; k < X->ntemp && rc == 0; k++) {
        X->temp_def[k] = X->temp_col[k] = -1;
        const char *name = gx_symbol_name(X->g, X->dv->dtemp_sym[k]);
        for (int d = 0; name && d < m->ndef && X->temp_def[k] < 0; d++)
            for (int c = 0; c < ncol; c++)
                if (name_is_temp_of(name, m->defs[d].var.name, labels[c])) {
                    X->temp_def[k] = d;
                    X->temp_col[k] = c;
                    break;
                }
    }
    for (int c = 0; c < ncol; c++)
        free(labels[c]);
    free(labels);
    return rc;
}

int xctx_init(xctx *X, aero_model *m, const aero_derived *dv)
{
    memset(X, 0, sizeof *X);
    X->m = m;
    X->dv = dv;
    X->g = m->gx;
    X->sign_assumption = 1;
    X->param_value = malloc((size_t)(m->np ? m->np : 1) * sizeof *X->param_value);
    if (!X->param_value)
        return -1;
    for (int i = 0; i < m->np; i++)
        X->param_value[i] = m->params[i].value;
    return map_temps(X);
}

/* ---- the point ------------------------------------------------------------------------------ */

const aero_point *xp_find_point(const aero_model *m, const char *name)
{
    if (!name)
        return m->npoint > 0 ? &m->points[0] : NULL;
    for (int k = 0; k < m->npoint; k++)
        if (!strcmp(m->points[k].name, name))
            return &m->points[k];
    return NULL;
}

/* The point's value expressions (parameters symbolic) for every state, xdot (0) and input. */
int xp_setup_point(xctx *X, const aero_point *pt, aero_diag *d)
{
    aero_model *m = X->m;
    gx_ctx *g = X->g;
    X->pt = pt;
    int nvar = 2 * m->nx + m->nu;
    X->var_sym = malloc((size_t)(nvar ? nvar : 1) * sizeof *X->var_sym);
    X->var_val = malloc((size_t)(nvar ? nvar : 1) * sizeof *X->var_val);
    X->over_sym = malloc((size_t)(pt->n ? pt->n : 1) * sizeof *X->over_sym);
    X->over_val = malloc((size_t)(pt->n ? pt->n : 1) * sizeof *X->over_val);
    gx_ex zero = gx_integer(g, 0);
    if (!X->var_sym || !X->var_val || !X->over_sym || !X->over_val || zero < 0)
        return -1;
    for (int i = 0; i < m->nx; i++) {
        X->var_sym[i] = m->states[i].sym;
        X->var_sym[m->nx + i] = m->xdots[i].sym;
    }
    for (int i = 0; i < m->nu; i++)
        X->var_sym[2 * m->nx + i] = m->inputs[i].sym;
    for (int k = 0; k < nvar; k++)
        X->var_val[k] = zero;
    X->nvar = nvar;
    for (int e = 0; e < pt->n; e++) {
        const aero_point_entry *en = &pt->entries[e];
        expr_info info;
        gx_ex v = -1;
        if (expr_check(&en->src, d, &info) == 0) {
            int off;
            v = expr_to_gx_by_name(g, &en->src, &info, &off);
            expr_info_free(&info);
        }
        if (v < 0) {
            aero_error(d, en->loc, "cannot read the value of '%s' in point '%s': %s", en->name,
                       pt->name, gx_last_error(g, NULL, NULL));
            return -1;
        }
        switch (en->target.role) {
        case AERO_ROLE_STATE: X->var_val[en->target.index] = v; break;
        case AERO_ROLE_INPUT: X->var_val[2 * m->nx + en->target.index] = v; break;
        case AERO_ROLE_PARAM:
            X->over_sym[X->nover] = m->params[en->target.index].sym;
            X->over_val[X->nover++] = v;
            X->param_value[en->target.index] = en->value;
            break;
        default:
            aero_error(d, en->loc, "internal: point entry '%s' sets neither a state, an input "
                       "nor a parameter", en->name);
            return -1;
        }
    }
    return 0;
}

