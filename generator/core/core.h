/* core.h - the symbolic core: a model's partial derivatives, then the expression DAG and lowering.
 *
 *   diff.c        chain-rule differentiation over the defs -> aero_derived (this header)
 *   dag.c         the DAG itself: hash-consed nodes, exact constants, canonical order, calls
 *   dag_normal.c  sums, products and powers in normal form (like terms, signs, common factors)
 *   dag_build.c   a differentiated model's GiNaC expressions -> DAG nodes (aero_dag_build)
 *   dag_params.c  the Jacobians' parameter-only factors moved into their sums (dag_params.h)
 *   lower.c       one generated function's outputs -> an assignment list with temporaries
 *   lower_pairs.c the greedy product CSE lower.c calls (lower_internal.h)
 *   shape.c       how a node prints (op counts, factor order), shared by lower.c and back/
 *   dag.h         the DAG, lowering and node shapes; dag_internal.h what dag.c gives dag_normal.c
 *
 * Receives a model the front end checked (aero_symbols returned 0): symbols with their roles and
 * the defs in dependency order, in the model's GiNaC context. Guarantees every partial derivative
 * of f and of the outputs with respect to x, xdot and u, by the chain rule with each def
 * differentiated once, right-hand at the kinks of sign and abs, and structural zeros as the
 * integer 0; then (dag.h) nodes and assignment lists that depend on the model's content only.
 * Never parses model text, never prints C or writes files, and never calls front/ or back/:
 * it uses only base/ and ginac/.
 */
#ifndef AEROLIN_GEN_CORE_H
#define AEROLIN_GEN_CORE_H

#include "base/model.h"
#include "core/dag.h"

aero_derived *aero_differentiate(aero_model *m, aero_diag *d);
void aero_derived_free(aero_derived *dv); /* NULL-safe */

/* The total derivative of an expression with respect to a state, xdot, input
 * or parameter symbol, with every def and temp substituted away (for reports
 * and tests; slow, exact). */
gx_ex aero_total_derivative(aero_model *m, gx_ex e, gx_ex var);
/* e with every def (recursively) substituted by its expression; -1 (and no
 * GiNaC call) when that nests more than AERO_EXPAND_DEPTH_MAX definitions,
 * since GiNaC recurses on the depth of what it would build. */
gx_ex aero_expand_defs(aero_model *m, gx_ex e);
/* The same with the temporaries of dv, every number made exact (gx_exact) before and after each
 * substitution, so that the result does not depend on GiNaC's term order (for explain). */
gx_ex aero_expand_defs_exact(aero_model *m, const aero_derived *dv, gx_ex e);
#define AERO_EXPAND_DEPTH_MAX 256
/* How many definitions (defs and derivative temporaries) nest in e: 0 if it
 * uses none, 1 + the deepest of theirs otherwise; -1 on failure. */
int aero_def_depth(aero_model *m, gx_ex e);

#endif /* AEROLIN_GEN_CORE_H */
