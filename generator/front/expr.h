/* expr.h - the front end's expression checker/rewriter (expr.c). */
#ifndef AEROLIN_GEN_EXPR_H
#define AEROLIN_GEN_EXPR_H

#include <stddef.h>
#include "base/model.h"

/* A name used in an expression. */
typedef struct expr_ident {
    int off, len; /* where it is in the expression text */
    int in_der;   /* written as der(name) */
} expr_ident;

typedef struct expr_info {
    /* The expression for gx_parse: fully parenthesised (GiNaC's own parser
     * mis-reads a unary minus after an operator: it takes a*-b+c as
     * a*(-b+c)), der(s) -> der__s, if(a < b, x, y) -> ifpos((b)-(a),x,y). */
    char *gx_text;
    int nids;
    expr_ident *ids; /* every name, in order of appearance (pi excluded) */
    /* Table lookups, in order of appearance: off/len of the table's name,
     * in_der holds the table's index in the expr_tables list. */
    int ncalls;
    expr_ident *calls;
} expr_info;

/* The tables an expression may look up: a call NAME(a, b) of table k is
 * checked against ndims[k] and rewritten as tab__N(tags[k],a,b) (see shim.h). */
typedef struct expr_tables {
    int n;
    const char *const *names;
    const int *ndims;
    const int *tags;  /* NULL: every tag is 0 (a syntax check only) */
    int any_call;     /* 1: a call of any other name is accepted too (a first look,
                       * before every table is known) */
} expr_tables;

/* Check the syntax of src->text: operands and operators, parentheses, number
 * literals (finite as doubles), known functions and their arities, der() of a
 * single name, comparisons only as the first argument of if(). Each problem is
 * reported to d at its exact location (d NULL: silently). Returns the number
 * of errors; when 0 and info is non-NULL, fills *info (free with
 * expr_info_free). Names are not resolved here (symbols.c does that). */
int expr_check(const aero_expr_src *src, aero_diag *d, expr_info *info);
/* The same with table lookups (tables may be NULL: none). */
int expr_check_tables(const aero_expr_src *src, aero_diag *d, expr_info *info,
                      const expr_tables *tables);
void expr_info_free(expr_info *info);

/* 1 if name (len bytes) is a function name, der, if, pi or a statement
 * keyword, which a model may not declare. */
int expr_is_reserved(const char *name, size_t len);

#endif /* AEROLIN_GEN_EXPR_H */
