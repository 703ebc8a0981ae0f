/* lower.c - one generated function's outputs -> an ordered assignment list with hoisted temporaries.
 *
 * Within a function, a compound node used more than once becomes a
 * `const double tN` computed once: this is where the sharing of the DAG turns
 * into common-subexpression elimination. Libm calls in particular must be
 * hoisted - the compiler may not merge two calls of sin() because they can
 * set errno. Bases that the printer writes twice (x*x, x*sqrt(x), sign) are
 * hoisted too, so nothing is evaluated twice. Products that start with the
 * same factors (0.5*b*..., S*b*...: products print their parameters first)
 * share that leading product through a temporary as well.
 *
 * Statements follow the outputs in order, each preceded by the temporaries it
 * needs (post-order, kids in canonical order); structural zeros are written
 * last. Nothing here depends on node ids or addresses, only on content.
 */
#include <stdlib.h>
#include <string.h>
#include "dag.h"

typedef struct frame {
    int node, next;
} frame;

enum { EMITTED = 2 }; /* hoist[]: 0 inline, 1 temporary, 2 temporary already emitted */

void aero_lowered_free(aero_lowered *L)
{
    if (!L) return;
    free(L->stmt);
    free(L->temp_of);
    free(L->prefix);
    free(L->prefix_of);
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

/* ---- shared leading products ------------------------------------------- */

/* A trie over the element sequences of the function's products. picked:
 * -1, PICKED (chosen by some product), or the prefix index once numbered. */
enum { PICKED = -2 };
typedef struct trie {
    uint64_t *key;
    int *count, *child, *sibling, *depth, *picked;
    int n, cap;
} trie;

static int trie_node(trie *t, uint64_t key, int depth)
{
    if (t->n == t->cap) {
        int ncap = t->cap ? 2 * t->cap : 256;
        uint64_t *k = realloc(t->key, (size_t)ncap * sizeof *k);
        if (k) t->key = k;
        int *arrs[5] = {t->count, t->child, t->sibling, t->depth, t->picked};
        for (int i = 0; i < 5; i++) {
            int *a = realloc(arrs[i], (size_t)ncap * sizeof *a);
            if (!a) return -1;
            arrs[i] = a;
        }
        t->count = arrs[0];
        t->child = arrs[1];
        t->sibling = arrs[2];
        t->depth = arrs[3];
        t->picked = arrs[4];
        if (!k) return -1;
        t->cap = ncap;
    }
    int i = t->n++;
    t->key[i] = key;
    t->count[i] = 0;
    t->child[i] = t->sibling[i] = t->picked[i] = -1;
    t->depth[i] = depth;
    return i;
}

/* The child of parent with key, created when create is set; -1 if none. */
static int trie_step(trie *t, int parent, uint64_t key, int create)
{
    for (int c = t->child[parent]; c >= 0; c = t->sibling[c])
        if (t->key[c] == key) return c;
    if (!create) return -1;
    int c = trie_node(t, key, t->depth[parent] + 1);
    if (c < 0) return -2;
    t->sibling[c] = t->child[parent];
    t->child[parent] = c;
    return c;
}

static void trie_free(trie *t)
{
    free(t->key);
    free(t->count);
    free(t->child);
    free(t->sibling);
    free(t->depth);
    free(t->picked);
}

/* Gives each product the deepest trie node (depth >= 2) that another
 * product also passes: L->prefix_of[v] = index of that prefix, whose
 * parent is the next shallower picked node on the same path. */
static int find_prefixes(const aero_dag *g, const char *seen, char *hoist, aero_lowered *L,
                         int *pnode)
{
    int n = g->n, rc = -1;
    trie t;
    memset(&t, 0, sizeof t);
    uint64_t *keys = NULL;
    int maxk = 0;
    for (int v = 0; v < n; v++)
        if (seen[v] && g->nodes[v].kind == AN_MUL && g->nodes[v].nkids > maxk)
            maxk = g->nodes[v].nkids;
    keys = malloc((size_t)(maxk + 1) * sizeof *keys);
    L->prefix_of = malloc((size_t)(n ? n : 1) * sizeof *L->prefix_of);
    L->prefix = malloc((size_t)(n ? n : 1) * sizeof *L->prefix);
    if (!keys || !L->prefix_of || !L->prefix || trie_node(&t, 0, 0) < 0) goto out;
    for (int v = 0; v < n; v++) L->prefix_of[v] = -1;

    for (int v = 0; v < n; v++) {
        if (!seen[v] || g->nodes[v].kind != AN_MUL) continue;
        int ne = aero_mul_elements(g, v, L->temp_of, keys);
        if (ne < 0) goto out;
        for (int i = 0, at = 0; i < ne; i++) {
            at = trie_step(&t, at, keys[i], 1);
            if (at < 0) goto out;
            t.count[at]++;
        }
    }
    /* Each product's deepest shared node. The trie's shape depends only on
     * the products' content, so the choice does too. */
    for (int v = 0; v < n; v++) {
        if (!seen[v] || g->nodes[v].kind != AN_MUL) continue;
        int ne = aero_mul_elements(g, v, L->temp_of, keys), at = 0, best = -1;
        for (int i = 0; i < ne; i++) {
            at = trie_step(&t, at, keys[i], 0);
            if (i >= 1 && t.count[at] >= 2) best = at;
        }
        if (best >= 0) {
            t.picked[best] = PICKED;
            pnode[v] = best;
        }
    }
    /* Number the picked nodes and link each to its picked ancestor, walking
     * each product's path again (the elements before a node are the same for
     * every product through it). Indices are internal: temporaries are
     * numbered when emitted. */
    L->nprefix = 0;
    for (int v = 0; v < n; v++) {
        if (!seen[v] || pnode[v] < 0) continue;
        int ne = aero_mul_elements(g, v, L->temp_of, keys), at = 0, parent = -1;
        for (int i = 0; i < ne; i++) {
            at = trie_step(&t, at, keys[i], 0);
            if (t.picked[at] == PICKED) {
                aero_prefix *px = &L->prefix[L->nprefix];
                px->temp = -1;
                px->depth = t.depth[at];
                px->parent = parent;
                px->node = v;
                px->exact = -1;
                t.picked[at] = L->nprefix++;
            }
            if (t.picked[at] >= 0) parent = t.picked[at];
            if (at == pnode[v]) break;
        }
        L->prefix_of[v] = t.picked[pnode[v]];
    }
    /* A product that is nothing but its prefix: if positive and hoisted it
     * becomes the prefix's temporary (built from the shorter prefix); if
     * negative it is -tP, free where it is used, so not hoisted. */
    for (int v = 0; v < n; v++) {
        int pi = seen[v] ? L->prefix_of[v] : -1;
        if (pi < 0) continue;
        const aero_node *nd = &g->nodes[v];
        const int *k = aero_kids(g, v);
        int has_den = 0;
        for (int i = 0; i < nd->nkids; i++)
            if (aero_is_denominator(g, k[i], L->temp_of)) has_den = 1;
        if (has_den || aero_mul_elements(g, v, L->temp_of, NULL) != L->prefix[pi].depth)
            continue;
        int negative = g->nodes[k[0]].kind == AN_NUM && g->nodes[k[0]].v < 0;
        if (negative) {
            hoist[v] = 0;
            L->temp_of[v] = -1;
        } else if (hoist[v]) {
            L->prefix[pi].exact = v;
            L->prefix_of[v] = L->prefix[pi].parent;
        }
    }
    rc = 0;
out:
    free(keys);
    trie_free(&t);
    return rc;
}

/* ---- operation counts ---------------------------------------------------- */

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

/* ---- lowering ------------------------------------------------------------ */

static void add_stmt(aero_lowered *L, int kind, int node, int id)
{
    aero_stmt *s = &L->stmt[L->nstmt++];
    s->kind = kind;
    s->node = node;
    s->id = id;
}

/* Emits prefix pi (after the prefixes it builds on) unless already done;
 * a prefix that is a hoisted product is emitted as that product. */
static void emit_prefix(aero_lowered *L, char *hoist, int pi)
{
    aero_prefix *px = &L->prefix[pi];
    if (px->temp >= 0) return;
    if (px->parent >= 0) emit_prefix(L, hoist, px->parent);
    px->temp = L->ntemp++;
    if (px->exact >= 0) {
        L->temp_of[px->exact] = px->temp;
        hoist[px->exact] = EMITTED;
        add_stmt(L, AERO_STMT_TEMP, px->exact, px->temp);
    } else {
        add_stmt(L, AERO_STMT_PREFIX, px->node, pi);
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
    frame *stack = malloc(((size_t)n + 1) * sizeof *stack);
    double *tree = malloc(((size_t)n + 1) * sizeof *tree);
    double *inl = malloc(((size_t)n + 1) * sizeof *inl);
    L->temp_of = malloc(((size_t)n + 1) * sizeof *L->temp_of);
    /* statements: at most one temporary and one prefix per node, plus the outputs */
    L->stmt = malloc((2 * (size_t)n + (size_t)nout + 1) * sizeof *L->stmt);
    int norder = 0;
    if (!uses || !hoist || !seen || !order || !pnode || !stack || !tree || !inl ||
        !L->temp_of || !L->stmt)
        goto out;
    for (int i = 0; i < n; i++) L->temp_of[i] = pnode[i] = -1;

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
    for (int v = 0; v < n; v++) {
        if (seen[v] && !AN_IS_LEAF(g->nodes[v].kind) && uses[v] > 1 && !is_negated_leaf(g, v))
            hoist[v] = 1;
        if (hoist[v]) L->temp_of[v] = 0; /* numbered when emitted */
    }

    /* 2. Shared leading products (needs to know which nodes are temporaries:
     * a hoisted power is a factor, not a denominator). */
    if (find_prefixes(g, seen, hoist, L, pnode) < 0) goto out;

    /* 3. Statements in output order; the zero writes come last. */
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
                    if (L->prefix_of[w] >= 0) emit_prefix(L, hoist, L->prefix_of[w]);
                    if (hoist[w] == 1) {
                        L->temp_of[w] = L->ntemp++;
                        add_stmt(L, AERO_STMT_TEMP, w, L->temp_of[w]);
                    }
                }
            }
            add_stmt(L, AERO_STMT_OUT, root, o);
        }
    }

    /* 4. Operation counts, kids before parents. tree[]: the node as a tree
     * without any sharing; inl[]: the node as printed (temporaries cost
     * nothing where they are used, a shared leading product of depth d
     * saves d-1 products and costs its own once). */
    for (int i = 0; i < norder; i++) {
        int w = order[i];
        tree[w] = inl[w] = 0;
        if (AN_IS_LEAF(g->nodes[w].kind)) continue;
        tree[w] = aero_node_ops(g, w, NULL) + kid_ops(g, w, NULL, tree);
        inl[w] = aero_node_ops(g, w, L->temp_of) + kid_ops(g, w, L->temp_of, inl);
        if (L->prefix_of[w] >= 0) inl[w] -= L->prefix[L->prefix_of[w]].depth - 1;
    }
    for (int o = 0; o < nout; o++) L->ops_before += tree[outs[o].node];
    for (int i = 0; i < L->nstmt; i++) {
        const aero_stmt *s = &L->stmt[i];
        if (s->kind == AERO_STMT_PREFIX) {
            const aero_prefix *px = &L->prefix[s->id];
            L->ops_after +=
                px->depth - (px->parent >= 0 ? L->prefix[px->parent].depth : 1);
        } else if (s->kind == AERO_STMT_TEMP || L->temp_of[s->node] < 0) {
            L->ops_after += inl[s->node];
        }
    }
    rc = 0;
out:
    free(uses);
    free(hoist);
    free(seen);
    free(order);
    free(pnode);
    free(stack);
    free(tree);
    free(inl);
    if (rc < 0) aero_lowered_free(L);
    return rc;
}
