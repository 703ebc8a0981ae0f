/* explain.h - the symbolic derivation report (`aerolin explain MODEL`): each named derivative in general and at a point.
 *
 * Receives a model after aero_symbols and its aero_differentiate result (the driver's aero_derive
 * gives both). Guarantees terms and factors in an order that depends on the expression and the
 * model, not on GiNaC's hash order, so a report does not change with what the process computed
 * before (tests/explain checks it byte for byte). Never runs a pass itself and never prints C.
 * Files: explain.c (the text and Markdown layout), derive.c (the named derivatives, their general
 * forms and values at a point), simplify.c (the form shown, sign assumptions), print.c (the
 * canonical printer), tex.c (identifiers as TeX), context.c (what one report knows), and their
 * shared explain_internal.h.
 */
#ifndef AEROLIN_GEN_EXPLAIN_H
#define AEROLIN_GEN_EXPLAIN_H

#include <stdio.h>
#include "base/model.h"

typedef enum aero_explain_format {
    AERO_EXPLAIN_TEXT = 0,     /* plain text, with a LaTeX line under each formula */
    AERO_EXPLAIN_MARKDOWN = 1  /* Markdown with $$...$$ math and the text forms in code spans */
} aero_explain_format;

/* All-zero is the default: text, the model's first point, every structurally non-zero named
 * derivative of f, no outputs, chain-rule and general forms shown, sign assumption on. */
typedef struct aero_explain_options {
    aero_explain_format format;
    const char *point;         /* operating point name; NULL: the model's first point */
    int nnames;                /* 0: every named derivative; else only these, in this order */
    const char *const *names;  /* X_u, M_wdot, L_da, ... and, for outputs, OUTPUT_VAR (alpha_u) */
    int include_outputs;       /* also the outputs' derivatives (C and D entries) */
    int omit_chain;            /* leave out the chain-rule form through the named intermediates */
    int omit_general;          /* leave out the fully expanded general expression */
    /* By default sqrt(p^2), abs(p), sign(p) and atan2(0, p) of a parameter p are simplified with
     * the sign of p's value (default or point override), which the report states; 1: keep them. */
    int no_sign_assumption;
    aero_diag *diag;           /* errors and warnings; NULL: stderr */
} aero_explain_options;

/* Writes the report for m (after aero_symbols) and dv (aero_differentiate of m) to out.
 * Returns 0, or 1 after reporting an error (unknown point or derivative name, a GiNaC or
 * output failure). A derivative that is undefined at the point is a warning, not an error.
 * From a model file (the `aerolin explain MODEL` command): aero_explain_file, cli/explain_cmd.h. */
int aero_explain(aero_model *m, aero_derived *dv, const aero_explain_options *opt, FILE *out);

/* One named derivative (as aero_explain names them). *general: the total derivative with every
 * definition substituted away, parameters symbolic, as diff produced it (not simplified).
 * *at_point: that at point `point` (NULL: the first point; states and inputs it does not set
 * are 0, der(x) = 0, its parameter overrides applied), simplified. sign_assumption as in the
 * options (1: on). Either pointer may be NULL. Returns 0; 1 unknown derivative name; 2 unknown
 * point, or the model has none (then *general is still set); 3 undefined at the point, e.g. a
 * division by zero (*general set, *at_point -1); -1 a GiNaC failure. */
int aero_explain_derivative(aero_model *m, aero_derived *dv, const char *name, const char *point,
                            int sign_assumption, gx_ex *general, gx_ex *at_point);

/* Canonical form of an expression of m's context: terms and factors in an order that depends
 * only on the expression and the model (not on GiNaC's hash order), numbers exact, der(x) and
 * derivative temporaries by name. latex 0: text in the model language; 1: LaTeX. Caller frees;
 * NULL on failure. dv may be NULL when e has no derivative temporaries. */
char *aero_explain_print(aero_model *m, const aero_derived *dv, gx_ex e, int latex);

#endif /* AEROLIN_GEN_EXPLAIN_H */
