/* lower.c - one generated function's outputs -> an ordered assignment list with hoisted temporaries.
 *
 * Within a function, a compound node used more than once becomes a
 * `const double tN` computed once: this is where the sharing of the DAG turns
 * into common-subexpression elimination. Libm calls in particular must be
 * hoisted - the compiler may not merge two calls of sin() because they can
 * set errno. Bases that the printer writes twice (x*x, x*sqrt(x), sign) are
 * hoisted too, so nothing is evaluated twice. Statements follow the outputs
 * in order, each preceded by the temporaries it needs (post-order, kids in
 * canonical order), so the text depends only on the DAG's content.
 */
#include <stdlib.h>
#include <string.h>
#include "dag.h"

typedef struct frame {
    int node, next;
} frame;

void aero_lowered_free(aero_lowered *L)
{
    if (!L) return;
    free(L->stmt);
    free(L->temp_of);
    memset(L, 0, sizeof *L);
}

static int is_zero_number(const aero_dag *g, int n)
{
    return g->nodes[n].kind == AN_NUM && g->nodes[n].v == 0.0;
}

int aero_lower(const aero_dag *g, const aero_output *outs, int nout, aero_lowered *L)
{
    int n = g->n, rc = -1;
    memset(L, 0, sizeof *L);
    int *uses = calloc((size_t)n + 1, sizeof *uses);
    char *hoist = calloc((size_t)n + 1, 1);
    char *seen = calloc((size_t)n + 1, 1);
    int *order = malloc(((size_t)n + 1) * sizeof *order); /* post-order */
    frame *stack = malloc(((size_t)n + 1) * sizeof *stack);
    double *tree = malloc(((size_t)n + 1) * sizeof *tree);
    double *inl = malloc(((size_t)n + 1) * sizeof *inl);
    L->temp_of = malloc(((size_t)n + 1) * sizeof *L->temp_of);
    L->stmt = malloc(((size_t)n + (size_t)nout + 1) * sizeof *L->stmt);
    int norder = 0;
    if (!uses || !hoist || !seen || !order || !stack || !tree || !inl || !L->temp_of ||
        !L->stmt)
        goto out;
    for (int i = 0; i < n; i++) L->temp_of[i] = -1;

    /* 1. Uses of every node reachable from the outputs. */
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
            if (aero_repeats_base(g, w) && !AN_IS_LEAF(g->nodes[k[0]].kind))
                hoist[k[0]] = 1;
            for (int i = 0; i < nd->nkids; i++) {
                uses[k[i]]++;
                if (!seen[k[i]]) {
                    seen[k[i]] = 1;
                    stack[sp++].node = k[i];
                }
            }
        }
    }
    for (int v = 0; v < n; v++)
        if (seen[v] && !AN_IS_LEAF(g->nodes[v].kind) && uses[v] > 1) hoist[v] = 1;

    /* 2. Statements in output order; the zero writes come last. */
    memset(seen, 0, (size_t)n);
    for (int pass = 0; pass < 2; pass++) {
        for (int o = 0; o < nout; o++) {
            int root = outs[o].node;
            if (is_zero_number(g, root) != pass) continue;
            if (!seen[root]) {
                sp = 0;
                stack[sp].node = root;
                stack[sp++].next = 0;
                seen[root] = 1;
                while (sp) {
                    frame *f = &stack[sp - 1];
                    const aero_node *nd = &g->nodes[f->node];
                    if (f->next < nd->nkids) {
                        int kid = aero_kids(g, f->node)[f->next++];
                        if (!seen[kid]) {
                            seen[kid] = 1;
                            stack[sp].node = kid;
                            stack[sp++].next = 0;
                        }
                        continue;
                    }
                    int w = f->node;
                    sp--;
                    order[norder++] = w;
                    if (hoist[w]) {
                        aero_stmt *s = &L->stmt[L->nstmt++];
                        s->kind = AERO_STMT_TEMP;
                        s->node = w;
                        s->id = L->temp_of[w] = L->ntemp++;
                    }
                }
            }
            aero_stmt *s = &L->stmt[L->nstmt++];
            s->kind = AERO_STMT_OUT;
            s->node = root;
            s->id = o;
        }
    }

    /* 3. Operation counts, kids before parents. tree[]: the node as a tree
     * without any sharing; inl[]: the node as printed (temporaries cost
     * nothing where they are used). */
    for (int i = 0; i < norder; i++) {
        int w = order[i];
        const aero_node *nd = &g->nodes[w];
        const int *k = aero_kids(g, w);
        tree[w] = inl[w] = 0;
        if (AN_IS_LEAF(nd->kind)) continue;
        tree[w] = aero_node_ops(g, w, NULL);
        inl[w] = aero_node_ops(g, w, L->temp_of);
        for (int j = 0; j < nd->nkids; j++) {
            int kid = k[j];
            tree[w] += nd->kind == AN_MUL && aero_is_denominator(g, kid, NULL)
                           ? tree[aero_kids(g, kid)[0]]
                           : tree[kid];
            if (nd->kind == AN_MUL && aero_is_denominator(g, kid, L->temp_of))
                kid = aero_kids(g, kid)[0];
            if (L->temp_of[kid] < 0) inl[w] += inl[kid];
        }
    }
    for (int o = 0; o < nout; o++) L->ops_before += tree[outs[o].node];
    for (int i = 0; i < L->nstmt; i++) {
        int w = L->stmt[i].node;
        if (L->stmt[i].kind == AERO_STMT_TEMP || L->temp_of[w] < 0) L->ops_after += inl[w];
    }
    rc = 0;
out:
    free(uses);
    free(hoist);
    free(seen);
    free(order);
    free(stack);
    free(tree);
    free(inl);
    if (rc < 0) aero_lowered_free(L);
    return rc;
}
