/* lower.c - one generated function's outputs -> an ordered assignment list with hoisted temporaries.
 *
 * Within a function, a compound node used more than once becomes a
 * `const double tN` computed once: this is where the sharing of the DAG turns
 * into common-subexpression elimination. Libm calls in particular must be
 * hoisted - the compiler may not merge two calls of sin() because they can
 * set errno. Bases that the printer writes twice (x*x, x*sqrt(x), sign) are
 * hoisted too, so nothing is evaluated twice. Pairs of factors that several
 * products have in common (0.5*b, S*b, (u/V)*(1/V^2)) become temporaries as
 * well: the products are regrouped around them.
 *
 * Statements follow the outputs in order, each preceded by the temporaries it
 * needs (post-order, kids in canonical order), except that every libm call
 * (a temporary even when used once) comes first, with what it needs, in the
 * order the outputs reach them: a call clobbers every floating-point
 * register, so arithmetic interleaved with calls spills its live
 * temporaries (peer model L0: f 77 -> 72 ns, jac 131 -> 120 ns). Structural
 * zeros are written last. Nothing here depends on node ids or addresses,
 * only on content.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "core/lower_internal.h"

typedef struct frame {
    int node, next;
} frame;

enum { EMITTED = 2 }; /* hoist[]: 0 inline, 1 temporary, 2 temporary already emitted */

void aero_lowered_free(aero_lowered *L)
{
    if (!L) return;
    free(L->stmt);
    free(L->temp_of);
    free(L->pair);
    free(L->items_of);
    free(L->nitems);
    free(L->items);
    free(L->coef);
    free(L->lookup_grad);
    free(L->lookup_value);
    memset(L, 0, sizeof *L);
}

static int is_zero_number(const aero_dag *g, int n)
{
    return g->nodes[n].kind == AN_NUM && g->nodes[n].v == 0.0;
}

static int is_negated_leaf(const aero_dag *g, int n)
{
    const aero_node *nd = &g->nodes[n];
    const int *k = aero_kids(g, n);
    return nd->kind == AN_MUL && nd->nkids == 2 && g->nodes[k[0]].kind == AN_NUM &&
           g->nodes[k[0]].v == -1.0 && AN_IS_LEAF(g->nodes[k[1]].kind);
}

/* What node x adds where it is used: nothing if it is a temporary. */
static double val_of(const int *temp_of, const double *val, int x)
{
    return temp_of && temp_of[x] >= 0 ? 0 : val[x];
}

/* The operands a power prints: its base, or for b^(k/2) the shared sqrt(b)
 * and, when k > 1, b for the whole part. */
static double pow_parts(const aero_dag *g, int pw, const int *temp_of, const double *val)
{
    const aero_node *nd = &g->nodes[pw];
    const int *k = aero_kids(g, pw);
    if (nd->aux < 0) return val_of(temp_of, val, k[0]) + val_of(temp_of, val, k[1]);
    long num = g->nodes[k[1]].num;
    return val_of(temp_of, val, nd->aux) + ((num > 1 || num < -1) ? val_of(temp_of, val, k[0]) : 0);
}

/* Operations of the operands of w as printed inline within w. */
static double kid_ops(const aero_dag *g, int w, const int *temp_of, const double *val)
{
    const aero_node *nd = &g->nodes[w];
    const int *k = aero_kids(g, w);
    if (nd->kind == AN_POW && aero_uses_alt(g, w, temp_of)) return 0; /* r is a temporary */
    if (nd->kind == AN_POW) return pow_parts(g, w, temp_of, val);
    double r = 0;
    for (int j = 0; j < nd->nkids; j++) {
        if (nd->kind == AN_MUL && aero_is_denominator(g, k[j], temp_of))
            r += pow_parts(g, k[j], temp_of, val); /* the product prints it */
        else
            r += val_of(temp_of, val, k[j]);
    }
    return r;
}

/* ---- lowering ------------------------------------------------------------ */

static void add_stmt(aero_lowered *L, int kind, int node, int id)
{
    aero_stmt *s = &L->stmt[L->nstmt++];
    s->kind = kind;
    s->node = node;
    s->id = id;
}

/* Emits pair k (after the pairs it is made of) unless already done; a pair
 * that is a hoisted product's value is emitted as that product. Pairs nest
 * as deep as a product has factors, so the post-order walk keeps its own
 * stack (st: room for every pair; a pair refers only to earlier ones). */
static void emit_pair(aero_lowered *L, char *hoist, int *st, int k)
{
    int sp = 0;
    if (L->pair[k].temp >= 0) return;
    st[sp++] = k;
    while (sp) {
        aero_pair *px = &L->pair[st[sp - 1]];
        if (px->temp >= 0) {
            sp--;
            continue;
        }
        if (px->a < 0 && L->pair[-1 - px->a].temp < 0) {
            st[sp++] = -1 - px->a;
            continue;
        }
        if (px->b < 0 && L->pair[-1 - px->b].temp < 0) {
            st[sp++] = -1 - px->b;
            continue;
        }
        px->temp = L->ntemp++;
        if (px->exact >= 0) {
            L->temp_of[px->exact] = px->temp;
            hoist[px->exact] = EMITTED;
            add_stmt(L, AERO_STMT_TEMP, px->exact, px->temp);
        } else {
            add_stmt(L, AERO_STMT_PAIR, -1, st[sp - 1]);
        }
        sp--;
    }
}

/* The pairs product w prints, before w. */
static void emit_items(aero_lowered *L, char *hoist, int *st, int w)
{
    if (L->items_of[w] < 0) return;
    const int *it = L->items + L->items_of[w];
    for (int i = 0; i < L->nitems[w]; i++)
        if (it[i] < 0) emit_pair(L, hoist, st, -1 - it[i]);
}

/* Emits hoisted node w unless done; a product that is a pair's value is
 * emitted as that pair, whichever of the two is needed first. */
static void emit_temp(aero_lowered *L, char *hoist, const int *exact_of, int *st, int w)
{
    if (hoist[w] != 1) return;
    if (exact_of[w] >= 0) {
        emit_pair(L, hoist, st, exact_of[w]);
        return;
    }
    L->temp_of[w] = L->ntemp++;
    hoist[w] = EMITTED;
    add_stmt(L, AERO_STMT_TEMP, w, L->temp_of[w]);
}

/* 1 if node v, as printed, calls libm (or a lookup function): such a call
 * clobbers every floating-point register, so temporaries live across it are
 * spilled. fabs, sign, fmin, fmax and the conditionals compile to inline
 * instructions. */
static int prints_call(const aero_dag *g, int v, const int *temp_of)
{
    const aero_node *nd = &g->nodes[v];
    long num = 0, den = 1;
    switch (nd->kind) {
    case AN_LOOKUP:
        return 1;
    case AN_CALL:
        return nd->fn != AF_FABS && nd->fn != AF_SIGN && nd->fn != AF_FMIN && nd->fn != AF_FMAX &&
               nd->fn != AF_IFPOS && nd->fn != AF_IFNONNEG && nd->fn != AF_SIGNR;
    case AN_POW:
        if (aero_uses_alt(g, v, temp_of)) return 0;
        if (!aero_exact_exponent(g, v, &num, &den)) return 1; /* pow() */
        if (num < 0) num = -num;
        if (!aero_nice_power(num, den)) return 1;
        return den == 2 && nd->aux < 0; /* its own sqrt */
    default:
        return 0;
    }
}

/* mark[v] (g->n entries, reset here) = 1 for every temporary that prints a
 * call and everything it needs: parents have larger ids than their kids, so
 * one pass down the ids closes the set. */
static void mark_call_closure(const aero_dag *g, const char *seen, const int *temp_of, int *mark)
{
    for (int v = 0; v < g->n; v++) mark[v] = seen[v] && temp_of[v] >= 0 && prints_call(g, v, temp_of);
    for (int v = g->n - 1; v >= 0; v--) {
        if (!mark[v]) continue;
        const aero_node *nd = &g->nodes[v];
        const int *k = aero_kids(g, v);
        for (int i = 0; i < nd->nkids; i++) mark[k[i]] = 1;
        if (nd->aux >= 0) mark[nd->aux] = 1;
        if (aero_uses_alt(g, v, temp_of)) mark[nd->alt] = 1;
    }
}

/* Post-order walk from root over the nodes not yet seen: kids, then the
 * shared sqrt, then the power's alternative base when it is used; each node
 * emits its pairs and its temporary. With only (non-NULL) just the nodes
 * only[] marks emit; with order (non-NULL) every node walked is appended. */
static void walk_emit(const aero_dag *g, aero_lowered *L, int root, char *seen, frame *stack,
                      const int *only, char *hoist, const int *pnode, int *pst, int *order,
                      int *norder)
{
    int sp = 0;
    if (seen[root]) return;
    stack[sp].node = root;
    stack[sp++].next = 0;
    seen[root] = 1;
    while (sp) {
        frame *f = &stack[sp - 1];
        const aero_node *nd = &g->nodes[f->node];
        int alt = aero_uses_alt(g, f->node, L->temp_of) ? nd->alt : -1;
        int extra = (nd->aux >= 0) + (alt >= 0);
        if (f->next < nd->nkids + extra) {
            int kid = f->next < nd->nkids                    ? aero_kids(g, f->node)[f->next]
                      : (f->next == nd->nkids && nd->aux >= 0) ? nd->aux
                                                               : alt;
            f->next++;
            if (!seen[kid]) {
                seen[kid] = 1;
                stack[sp].node = kid;
                stack[sp++].next = 0;
            }
            continue;
        }
        int w = f->node;
        sp--;
        if (order) order[(*norder)++] = w;
        if (only && !only[w]) continue;
        emit_items(L, hoist, pst, w);
        emit_temp(L, hoist, pnode, pst, w);
    }
}

/* Makes a temporary of every reachable node whose inline expression would
 * nest deeper than AERO_INLINE_DEPTH_MAX (a chain of lets used once each is
 * one expression as deep as the chain is long): so the printer's recursion,
 * and the compiler's, is bounded by that constant. Kids have smaller ids than
 * their parents (a node is interned after its kids), so one pass in id order
 * sees every kid first. depth[] is scratch (g->n entries). */
static void limit_depth(const aero_dag *g, const char *seen, char *hoist, int *temp_of,
                        double *depth)
{
    for (int v = 0; v < g->n; v++) {
        const aero_node *nd = &g->nodes[v];
        depth[v] = 0;
        if (!seen[v] || AN_IS_LEAF(nd->kind)) continue;
        const int *k = aero_kids(g, v);
        double d = 0;
        for (int i = 0; i < nd->nkids; i++)
            if (!hoist[k[i]] && depth[k[i]] > d) d = depth[k[i]];
        /* the shared sqrt(b) of b^(k/2) prints inline one level below b */
        if (nd->aux >= 0 && nd->kind == AN_POW && !hoist[nd->aux] && depth[k[0]] + 1 > d)
            d = depth[k[0]] + 1;
        depth[v] = d + 1;
        if (depth[v] > AERO_INLINE_DEPTH_MAX && nd->kind != AN_TABV) {
            hoist[v] = 1;
            temp_of[v] = 0; /* numbered when emitted */
        }
    }
}

/* Counts the uses of every node reachable from the outputs (a power's shared
 * sqrt included), hoists the bases the printer writes twice and the lookups,
 * and notes the leaves and lookup results read. */
static void count_uses(const aero_dag *g, const aero_output *outs, int nout, int *uses,
                       char *hoist, char *seen, frame *stack, aero_lowered *L)
{
    int sp = 0;
    for (int o = 0; o < nout; o++) {
        int v = outs[o].node;
        uses[v]++;
        if (seen[v]) continue;
        seen[v] = 1;
        stack[sp++].node = v;
        while (sp) {
            int w = stack[--sp].node;
            const aero_node *nd = &g->nodes[w];
            const int *k = aero_kids(g, w);
            if (AN_IS_LEAF(nd->kind)) {
                if (nd->kind != AN_NUM) L->uses_leaf[nd->kind] = 1;
                continue;
            }
            if (aero_repeats_base(g, w) && !AN_IS_LEAF(g->nodes[k[0]].kind) &&
                g->nodes[k[0]].kind != AN_TABV)
                hoist[k[0]] = 1;
            /* A lookup is a statement filling the results its function uses. */
            if (nd->kind == AN_LOOKUP) hoist[w] = 1;
            if (nd->kind == AN_TABV && nd->fn > 0) L->lookup_grad[k[0]] = 1;
            if (nd->kind == AN_TABV && nd->fn == 0) L->lookup_value[k[0]] = w;
            for (int i = 0; i < nd->nkids; i++) {
                uses[k[i]]++;
                if (!seen[k[i]]) {
                    seen[k[i]] = 1;
                    stack[sp++].node = k[i];
                }
            }
            /* b^(k/2) is printed with the shared sqrt(b). */
            if (nd->aux >= 0) {
                uses[nd->aux]++;
                if (!seen[nd->aux]) {
                    seen[nd->aux] = 1;
                    stack[sp++].node = nd->aux;
                }
            }
        }
    }
}

/* Operation counts, kids before parents. tree[]: the node as a tree
 * without any sharing; inl[]: the node as printed (temporaries cost
 * nothing where they are used, a shared leading product of depth d
 * saves d-1 products and costs its own once). */
static void count_ops(const aero_dag *g, const aero_output *outs, int nout, const int *order,
                      int norder, const int *nflat, double *tree, double *inl, aero_lowered *L)
{
    for (int i = 0; i < norder; i++) {
        int w = order[i];
        tree[w] = inl[w] = 0;
        if (AN_IS_LEAF(g->nodes[w].kind)) continue;
        tree[w] = aero_node_ops(g, w, NULL) + kid_ops(g, w, NULL, tree);
        inl[w] = aero_node_ops(g, w, L->temp_of) + kid_ops(g, w, L->temp_of, inl);
        if (L->items_of[w] >= 0) inl[w] -= nflat[w] - L->nitems[w];
    }
    for (int o = 0; o < nout; o++) L->ops_before += tree[outs[o].node];
    for (int i = 0; i < L->nstmt; i++) {
        const aero_stmt *s = &L->stmt[i];
        if (s->kind == AERO_STMT_PAIR) {
            L->ops_after += 1;
        } else if (s->kind == AERO_STMT_TEMP || L->temp_of[s->node] < 0) {
            L->ops_after += inl[s->node];
        }
    }
}

int aero_lower(const aero_dag *g, const aero_output *outs, int nout, aero_lowered *L)
{
    int n = g->n, rc = -1;
    memset(L, 0, sizeof *L);
    int *uses = calloc((size_t)n + 1, sizeof *uses);
    char *hoist = calloc((size_t)n + 1, 1);
    char *seen = calloc((size_t)n + 1, 1);
    int *order = malloc(((size_t)n + 1) * sizeof *order); /* post-order */
    int *pnode = malloc(((size_t)n + 1) * sizeof *pnode);
    int *nflat = malloc(((size_t)n + 1) * sizeof *nflat); /* products: items before pairing */
    frame *stack = malloc(((size_t)n + 1) * sizeof *stack);
    double *tree = malloc(((size_t)n + 1) * sizeof *tree);
    double *inl = malloc(((size_t)n + 1) * sizeof *inl);
    L->temp_of = malloc(((size_t)n + 1) * sizeof *L->temp_of);
    /* statements: a temporary per node, a pair per factor of a product (each
     * pair removes one factor), the outputs */
    L->stmt = malloc(((size_t)n + g->nkids + (size_t)nout + 1) * sizeof *L->stmt);
    L->lookup_grad = calloc((size_t)n + 1, 1);
    L->lookup_value = malloc(((size_t)n + 1) * sizeof *L->lookup_value);
    int norder = 0, *pst = NULL;
    if (!uses || !hoist || !seen || !order || !pnode || !nflat || !stack || !tree || !inl ||
        !L->temp_of || !L->stmt || !L->lookup_grad || !L->lookup_value)
        goto out;
    for (int i = 0; i < n; i++) L->temp_of[i] = pnode[i] = L->lookup_value[i] = -1;

    /* 1. Uses of every node reachable from the outputs. */
    count_uses(g, outs, nout, uses, hoist, seen, stack, L);
    /* b^-k as a power of r = 1/b (or 1/b as s*s, s = b^(-1/2)) when r is
     * computed anyway: one more use of r, which hoists it. */
    for (int v = 0; v < n; v++) {
        int r = g->nodes[v].kind == AN_POW ? g->nodes[v].alt : -1;
        if (seen[v] && r >= 0 && seen[r]) uses[r]++;
    }
    /* -leaf costs nothing (a sum subtracts it): never worth a temporary. */
    for (int v = 0; v < n; v++) {
        /* A lookup's result is read from the lookup's statement: never a temporary. */
        if (seen[v] && !AN_IS_LEAF(g->nodes[v].kind) && uses[v] > 1 && !is_negated_leaf(g, v) &&
            g->nodes[v].kind != AN_TABV)
            hoist[v] = 1;
        /* A libm call is a temporary even when used once, so that it can
         * be computed ahead of the arithmetic (step 3). */
        if (seen[v] && g->nodes[v].kind == AN_CALL && prints_call(g, v, NULL)) hoist[v] = 1;
        if (hoist[v]) L->temp_of[v] = 0; /* numbered when emitted */
    }

    /* Nesting: no printed expression may be deeper than AERO_INLINE_DEPTH_MAX. */
    limit_depth(g, seen, hoist, L->temp_of, tree);

    /* 2. Shared pairs of factors (needs to know which nodes are
     * temporaries: a hoisted power is a factor, not a denominator). pnode:
     * a hoisted product -> the pair it is the value of. */
    if (aero_find_pairs(g, seen, hoist, L, nflat) < 0) goto out;
    for (int v = 0; v < n; v++) pnode[v] = -1;
    for (int i = 0; i < L->npair; i++)
        if (L->pair[i].exact >= 0) pnode[L->pair[i].exact] = i;
    pst = malloc(((size_t)L->npair + 1) * sizeof *pst);
    if (!pst) goto out;

    /* 3. The libm calls and what they need first, then the statements in
     * output order; the zero writes come last. */
    mark_call_closure(g, seen, L->temp_of, uses); /* uses[] is free again: the mark */
    memset(seen, 0, (size_t)n);
    for (int o = 0; o < nout; o++)
        if (!is_zero_number(g, outs[o].node))
            walk_emit(g, L, outs[o].node, seen, stack, uses, hoist, pnode, pst, NULL, NULL);
    memset(seen, 0, (size_t)n);
    for (int pass = 0; pass < 2; pass++) {
        for (int o = 0; o < nout; o++) {
            int root = outs[o].node;
            if (is_zero_number(g, root) != pass) continue;
            walk_emit(g, L, root, seen, stack, NULL, hoist, pnode, pst, order, &norder);
            add_stmt(L, AERO_STMT_OUT, root, o);
        }
    }

    /* 4. Operation counts. */
    count_ops(g, outs, nout, order, norder, nflat, tree, inl, L);
    rc = 0;
out:
    free(uses);
    free(hoist);
    free(seen);
    free(order);
    free(pnode);
    free(nflat);
    free(stack);
    free(tree);
    free(inl);
    free(pst);
    if (rc < 0) aero_lowered_free(L);
    return rc;
}
