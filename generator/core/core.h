/* core.h - the symbolic core: differentiation (diff.c), then the DAG/CSE and lowering (core/dag.h).
 *
 * Receives a model the front end checked (aero_symbols returned 0). Guarantees every partial
 * derivative of f and of the outputs by the chain rule, once per definition, with structural zeros
 * as the integer 0. Never parses model text and never prints C.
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
/* e with every def (recursively) substituted by its expression. */
gx_ex aero_expand_defs(aero_model *m, gx_ex e);

#endif /* AEROLIN_GEN_CORE_H */
