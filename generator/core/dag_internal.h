/* dag_internal.h - what dag.c shares with dag_normal.c: exact constants, the interning of nodes. */
#ifndef AEROLIN_GEN_DAG_INTERNAL_H
#define AEROLIN_GEN_DAG_INTERNAL_H

#include <stdint.h>
#include "core/dag.h"

/* ---- numbers (dag.c) ----------------------------------------------------- */
/* A numeric value, exact (den > 0) when it is a rational that fits in longs. */
typedef struct numval {
    double v;
    long num, den;
} numval;

numval nv_inexact(double v);        /* v as a double only (-0.0 is 0.0) */
numval nv_rat(long num, long den);  /* num/den in lowest terms, inexact if it cannot be */
/* Floats that are integers or halves become exact, so 0.5 and 1/2 (or 2.0
 * and 2) are one node and x^0.5 prints as sqrt(x). */
numval nv_from_double(double v);
/* a*b and a+b, exact when both are and the result fits, else in double. */
numval nv_mul(numval a, numval b);
numval nv_add(numval a, numval b);
int nv_is(numval a, long k);        /* 1 if a == k */

/* ---- nodes (dag.c) ------------------------------------------------------- */
numval dag_numval(const aero_dag *g, int id); /* the value of an AN_NUM node */
int dag_is_num(const aero_dag *g, int id);
/* One step of the content hash (intern's: a kind, fn, leaf, value, kids). */
uint64_t dag_hash_step(uint64_t h, uint64_t v);
/* Sets g->err to msg and returns -1. */
int dag_fail(aero_dag *g, const char *msg);
/* The node of this content as it is (no folding, kids not sorted); -1 with
 * g->err set on allocation failure. */
int dag_intern(aero_dag *g, int kind, int fn, int leaf, numval nv, const int *kids, int nkids);
/* The number node nv; -1 if it is not finite. */
int dag_mk_num(aero_dag *g, numval nv);
/* Sorted, interned compound node from a scratch list (ids may be reordered). */
int dag_intern_sorted(aero_dag *g, int kind, int *ids, int n);

#endif /* AEROLIN_GEN_DAG_INTERNAL_H */
