/* dag_params.h - parameter-only factors distributed into the sums they multiply (dag_params.c), for dag_build.c. */
#ifndef AEROLIN_GEN_DAG_PARAMS_H
#define AEROLIN_GEN_DAG_PARAMS_H

#include "core/dag.h"

/* Rewrites nodes[from..n) in place, except what they share with
 * nodes[0..from) (left as it is, so a function computing both still shares
 * it; those nodes count as its uses too), so that a parameter-only factor
 * c of a product c*(a*X + b*Y), every term of whose sum has parameter-only
 * factors of its own, moves into the terms: (c*a)*X + (c*b)*Y, the
 * parameter-only products c*a and c*b one node each, shared wherever they
 * recur (every column of a Jacobian). Values are unchanged up to rounding;
 * the result depends on content only. 0, or -1 with g->err set. */
int aero_dag_distribute_params(aero_dag *g, int *nodes, int n, int from);

#endif /* AEROLIN_GEN_DAG_PARAMS_H */
