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
    /* -leaf costs nothing (a sum subtracts it): never worth a temporary. */
    for (int v = 0; v < n; v++)
        if (seen[v] && !AN_IS_LEAF(g->nodes[v].kind) && uses[v] > 1 && !is_negated_leaf(g, v))
            hoist[v] = 1;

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
                    if (f->next < nd->nkids + (nd->aux >= 0)) {
                        int kid = f->next < nd->nkids ? aero_kids(g, f->node)[f->next] : nd->aux;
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
        tree[w] = inl[w] = 0;
        if (AN_IS_LEAF(g->nodes[w].kind)) continue;
        tree[w] = aero_node_ops(g, w, NULL) + kid_ops(g, w, NULL, tree);
        inl[w] = aero_node_ops(g, w, L->temp_of) + kid_ops(g, w, L->temp_of, inl);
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
