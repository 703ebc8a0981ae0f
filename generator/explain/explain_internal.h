/* explain_internal.h - what the files of the derivation report share: its context, renderings and derivative entries. */
#ifndef AEROLIN_EXPLAIN_INTERNAL_H
#define AEROLIN_EXPLAIN_INTERNAL_H

#include <stdlib.h>
#include "explain/explain.h"
#include "base/buf.h"

/* The functions the files share are named xp_ (or xctx_): aerolin_gen is one library, and
 * names such as render or at_point would clash with other stages'. */

/* b's string (never NULL unless memory ran out), owned by the caller; b is left empty. */
static inline char *xp_take(aero_buf *b)
{
    if (!b->failed && !b->s)
        aero_buf_putn(b, "", 0);
    if (b->failed) {
        free(b->s);
        b->s = NULL;
    }
    char *s = b->s;
    b->s = NULL;
    b->len = b->cap = 0;
    return s;
}

/* ---- the context of one report (context.c) -------------------------------------------------- */

typedef struct xctx {
    aero_model *m;
    const aero_derived *dv;
    gx_ctx *g;
    /* Per derivative temporary: the definition and the column (diff.c's numbering: states,
     * xdots, inputs) it is the derivative of; -1 when its name does not say. */
    int ntemp;
    int *temp_def, *temp_col;
    /* The point: every state, xdot and input symbol with its value expression, then the
     * parameter overrides (applied second, so state values written with parameters see them). */
    const aero_point *pt;
    int nvar;
    gx_ex *var_sym, *var_val;
    int nover;
    gx_ex *over_sym, *over_val;
    double *param_value;  /* np: the default, or the point's override */
    int sign_assumption;
} xctx;

/* The context of m and its derivatives dv (may be NULL when nothing printed uses a derivative
 * temporary), without a point (xp_setup_point adds one). 0, or -1 out of memory; xctx_free
 * either way. */
int xctx_init(xctx *X, aero_model *m, const aero_derived *dv);
void xctx_free(xctx *X);
/* The text label of column col (diff.c's numbering: states, xdots, inputs): u, wdot, de. */
void xp_column_label(const aero_model *m, int col, aero_buf *b);
/* The point named name (NULL: the model's first); NULL if there is none. */
const aero_point *xp_find_point(const aero_model *m, const char *name);
/* The point's value expressions (parameters symbolic) for every state, xdot (0) and input. */
int xp_setup_point(xctx *X, const aero_point *pt, aero_diag *d);

/* ---- TeX names (tex.c) ---------------------------------------------------------------------- */

/* An identifier: words split at '_' become subscripts; CL0, Cm_q become C_{L_{0}}, C_{m_{q}}. */
void xp_name_tex(const char *name, aero_buf *b);
void xp_column_tex(const aero_model *m, int col, aero_buf *b);

/* ---- the canonical printer (print.c) -------------------------------------------------------- */

/* The magnitude of an expression in text and TeX; neg: the expression is minus that. */
typedef struct rendered {
    char *text, *tex;
    int neg, prec;
} rendered;

void xp_rendered_free(rendered *r);
int xp_render(xctx *X, gx_ex e, rendered *out);
/* The full text (latex 0) or TeX (1) of e, sign included. */
char *xp_print_ex(xctx *X, gx_ex e, int latex);

/* ---- simplification (simplify.c) ------------------------------------------------------------ */

/* Numeric value of an expression of parameters only, with the point's parameter values. */
int xp_param_numeric(xctx *X, gx_ex e, double *v);
/* e with sqrt(x^2), abs(x), sign(x), atan2 resolved by the signs of the values at the point. */
gx_ex xp_apply_sign_assumption(xctx *X, gx_ex e);
/* The form of e to show (at_point: e is a value at the point). */
gx_ex xp_simplest(xctx *X, gx_ex e, int at_point);

/* ---- the derivatives (derive.c) ------------------------------------------------------------- */

/* Blocks in report order; the y blocks only with outputs. */
enum { B_FX, B_FXD, B_FU, B_YX, B_YXD, B_YU, NBLOCK };

typedef struct dentry {
    char *name;
    int block, row, col;
} dentry;

/* The equation's right-hand side (or the output) with every definition expanded: cached per
 * row, since each row is differentiated by every column. */
typedef struct row_cache {
    gx_ex *f, *y;
} row_cache;

/* e at the point: substituted, then simplified; -1 when undefined there (see gx_last_error). */
gx_ex xp_at_point(xctx *X, gx_ex e);
/* The variable an entry's column differentiates by: an input or a state. */
const aero_var *xp_col_var(const aero_model *m, int block, int col);
/* The entry as diff.c left it, through the model's named intermediates. */
gx_ex xp_entry_chain(const aero_model *m, const aero_derived *dv, const dentry *en);
void xp_entries_free(dentry *es, int n);
/* Every (block, row, col) of f (and of y when with_outputs), in report order. */
int xp_list_entries(const aero_model *m, const aero_derived *dv, int with_outputs,
                    int nonzero_only, dentry **out, int *nout);
int xp_row_cache_init(const aero_model *m, row_cache *rc);
void xp_row_cache_free(row_cache *rc);
/* The entry with every definition substituted away. */
gx_ex xp_entry_general(aero_model *m, const aero_derived *dv, row_cache *rc, const dentry *en);
/* The entry named name: 0, 1 if there is none, -1 out of memory. */
int xp_find_entry(const aero_model *m, const aero_derived *dv, const char *name, dentry *out);

#endif /* AEROLIN_EXPLAIN_INTERNAL_H */
