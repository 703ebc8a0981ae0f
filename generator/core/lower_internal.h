/* lower_internal.h - what lower.c shares with lower_pairs.c: the greedy product CSE. */
#ifndef AEROLIN_GEN_LOWER_INTERNAL_H
#define AEROLIN_GEN_LOWER_INTERNAL_H

#include "core/dag.h"

/* Greedy product CSE over the products seen[] marks: while two items occur together in two or more
 * products, the most frequent pair (ties broken by content) becomes a temporary (hoist[], L->pair)
 * and replaces the two in every product that has both; L->items_of/nitems/items/coef hold each
 * product's items; nflat[v] is product v's factor count after flattening (for count_ops). 0 or -1. */
int aero_find_pairs(const aero_dag *g, const char *seen, char *hoist, aero_lowered *L, int *nflat);

#endif /* AEROLIN_GEN_LOWER_INTERNAL_H */
