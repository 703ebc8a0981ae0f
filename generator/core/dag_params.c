/* dag_params.c - parameter-only factors of a product moved into the terms of its sum, so each term's parameter-only part is one shared node. */
/*
 * The chain rule leaves Jacobian entries such as (Ixz*dL + Izz*dN)/Gamma with
 * dL = S*b*X and dN = S*b*Y: per entry three products of parameters with
 * state-dependent values, although Ixz*S*b/Gamma and Izz*S*b/Gamma are the
 * same in every column. Written k1*X + k2*Y, the parameter-only products are
 * nodes of their own, computed once per call wherever they recur, and each
 * entry costs one product per term. A product is rewritten so only when every
 * term of its sum already has a parameter-only factor of its own (the term's
 * product count stays what it was and the outer product goes); a product
 * factor of a term with exactly one state-dependent factor (dL = S*b*X) is
 * opened so that its parameters join the term's. Whether that is a net gain
 * depends on the sharing, which only lowering sees: dag_build.c keeps the
 * rewritten block only when its lowered operation count is smaller.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "core/dag_internal.h"
#include "core/dag_params.h"

typedef struct pwork {
    aero_dag *g;
    char *par; /* per node: 1 if it depends on parameters and numbers only */
    int npar;
    const int *uses; /* per node of the input: its uses within the nodes rewritten */
} pwork;

/* par[] for the nodes made since the last call (kids have smaller ids). */
static int par_extend(pwork *w)
{
    aero_dag *g = w->g;
    if (w->npar >= g->n) return 0;
    char *np = realloc(w->par, (size_t)g->n);
    if (!np) return dag_fail(g, "out of memory");
    w->par = np;
    for (int v = w->npar; v < g->n; v++) {
        const aero_node *nd = &g->nodes[v];
        const int *k = aero_kids(g, v);
        int ok = nd->kind == AN_NUM || nd->kind == AN_P;
        if (nd->kind == AN_ADD || nd->kind == AN_MUL || nd->kind == AN_POW ||
            nd->kind == AN_CALL) {
            ok = 1;
            for (int i = 0; i < nd->nkids && ok; i++) ok = np[k[i]];
        }
        np[v] = (char)ok;
    }
    w->npar = g->n;
    return 0;
}

static int is_par(pwork *w, int v)
{
    if (v >= w->npar && par_extend(w) < 0) return 0;
    return w->par[v];
}

/* A sign (+-1) is not a factor worth moving: it is free where it is used. */
static int is_sign(const aero_dag *g, int v)
{
    return g->nodes[v].kind == AN_NUM && fabs(g->nodes[v].v) == 1.0;
}

/* The parameter-only factors of a term (into par, *np of them) and the
 * others (into rest, *nr); a product factor with exactly one factor that is
 * not parameter-only is opened. Returns 1 if the term has a parameter-only
 * factor of its own (or is one), else 0. */
static int split_term(pwork *w, int t, int *par, int *np, int *rest, int *nr)
{
    aero_dag *g = w->g;
    int one = t, direct = 0;
    const int *f = g->nodes[t].kind == AN_MUL ? aero_kids(g, t) : &one;
    int nf = g->nodes[t].kind == AN_MUL ? g->nodes[t].nkids : 1;
    *np = *nr = 0;
    for (int i = 0; i < nf; i++) {
        int x = f[i];
        if (is_par(w, x)) {
            if (!is_sign(g, x)) direct = 1;
            par[(*np)++] = x;
            continue;
        }
        const aero_node *nd = &g->nodes[x];
        int nonpar = 0;
        if (nd->kind == AN_MUL)
            for (int j = 0; j < nd->nkids; j++) nonpar += !is_par(w, aero_kids(g, x)[j]);
        if (nd->kind != AN_MUL || nonpar != 1) {
            rest[(*nr)++] = x;
            continue;
        }
        for (int j = 0; j < nd->nkids; j++) {
            int y = aero_kids(g, x)[j];
            if (is_par(w, y))
                par[(*np)++] = y;
            else
                rest[(*nr)++] = y;
        }
    }
    return direct || *nr == 0;
}

/* Product of kids ks[0..nk) (already rewritten; orig: as they were); v: the
 * original node, or -1 when a kid changed. A sum used elsewhere too is left
 * alone: distributing into it would compute it twice. Returns the rewritten
 * product. */
static int distribute(pwork *w, int v, const int *ks, const int *orig, int nk)
{
    aero_dag *g = w->g;
    int sum = -1, nc = 0, nterm, maxf = 1, rc = -1, ok = 1;
    for (int i = 0; i < nk; i++) {
        if (is_par(w, ks[i])) {
            nc += !is_sign(g, ks[i]);
        } else if (g->nodes[ks[i]].kind == AN_ADD) {
            if (sum >= 0 || w->uses[orig[i]] > 1) ok = 0; /* two sums, or a shared one */
            sum = ks[i];
        }
    }
    if (!ok || sum < 0 || nc == 0) return v >= 0 ? v : aero_dag_mul(g, nk, ks);
    nterm = g->nodes[sum].nkids;
    for (int i = 0; i < nterm; i++) {
        int t = aero_kids(g, sum)[i];
        int nf = g->nodes[t].kind == AN_MUL ? g->nodes[t].nkids : 1, m = nf;
        if (g->nodes[t].kind == AN_MUL)
            for (int j = 0; j < nf; j++) {
                int x = aero_kids(g, t)[j];
                if (g->nodes[x].kind == AN_MUL) m += g->nodes[x].nkids;
            }
        if (m > maxf) maxf = m;
    }
    /* Node ids only from here: making nodes may move g->kids. */
    int *terms = malloc((size_t)nterm * sizeof *terms);
    int *tk = malloc((size_t)nterm * sizeof *tk);
    int *par = malloc(((size_t)maxf + (size_t)nk + 1) * sizeof *par);
    int *rest = malloc(((size_t)maxf + 1) * sizeof *rest);
    int *outer = malloc(((size_t)nk + 1) * sizeof *outer);
    if (!terms || !tk || !par || !rest || !outer) {
        dag_fail(g, "out of memory");
        goto out;
    }
    memcpy(tk, aero_kids(g, sum), (size_t)nterm * sizeof *tk);
    for (int i = 0; i < nterm; i++) {
        int np, nr;
        if (!split_term(w, tk[i], par, &np, rest, &nr)) {
            rc = v >= 0 ? v : aero_dag_mul(g, nk, ks);
            goto out;
        }
    }
    int no = 0;
    for (int i = 0; i < nk; i++)
        if (ks[i] != sum && !(is_par(w, ks[i]) && !is_sign(g, ks[i]))) outer[no++] = ks[i];
    for (int i = 0; i < nterm; i++) {
        int np, nr;
        split_term(w, tk[i], par, &np, rest, &nr);
        for (int j = 0; j < nk; j++)
            if (ks[j] != sum && is_par(w, ks[j]) && !is_sign(g, ks[j])) par[np++] = ks[j];
        int k = aero_dag_mul(g, np, par);
        if (k < 0) goto out;
        rest[nr++] = k;
        terms[i] = aero_dag_mul(g, nr, rest);
        if (terms[i] < 0) goto out;
    }
    outer[no] = aero_dag_add(g, nterm, terms);
    if (outer[no] < 0) goto out;
    rc = aero_dag_mul(g, no + 1, outer);
out:
    free(terms);
    free(tk);
    free(par);
    free(rest);
    free(outer);
    return rc;
}

/* Node v with its kids replaced by ks (changed: some differ), products
 * distributed. */
static int rebuild(pwork *w, int v, const int *ks, int changed)
{
    aero_dag *g = w->g;
    const aero_node nd = g->nodes[v];
    if (nd.kind == AN_MUL) return distribute(w, changed ? -1 : v, ks, aero_kids(g, v), nd.nkids);
    if (!changed) return v;
    switch (nd.kind) {
    case AN_ADD:
        return aero_dag_add(g, nd.nkids, ks);
    case AN_POW:
        return aero_dag_pow(g, ks[0], ks[1]);
    case AN_CALL:
        return aero_dag_call(g, (aero_fn)nd.fn, nd.nkids, ks);
    case AN_LOOKUP:
        return aero_dag_lookup(g, nd.leaf, nd.nkids, ks);
    case AN_TABV:
        return aero_dag_table_result(g, ks[0], nd.fn);
    default:
        return v;
    }
}

int aero_dag_distribute_params(aero_dag *g, int *nodes, int n, int from)
{
    int n0 = g->n, rc = -1, sp = 0, maxk = 1;
    pwork w = {g, NULL, 0, NULL};
    int *map = malloc(((size_t)n0 + 1) * sizeof *map);
    int *uses = calloc((size_t)n0 + 1, sizeof *uses);
    int *stack = malloc(((size_t)n0 + 1) * sizeof *stack);
    char *reach = calloc((size_t)n0 + 1, 1);
    int *ks = NULL;
    if (!map || !stack || !reach || !uses || par_extend(&w) < 0) goto out;
    w.uses = uses;
    for (int i = 0; i < n; i++) {
        if (nodes[i] >= 0) uses[nodes[i]]++;
        if (nodes[i] < 0 || reach[nodes[i]]) continue;
        /* 3: reached from nodes[0..from), which come first (left alone); 1: only from the rest */
        char flag = i < from ? 3 : 1;
        reach[nodes[i]] = flag;
        stack[sp++] = nodes[i];
        while (sp) {
            int v = stack[--sp];
            const int *k = aero_kids(g, v);
            if (g->nodes[v].nkids > maxk) maxk = g->nodes[v].nkids;
            for (int j = 0; j < g->nodes[v].nkids; j++)
                if (uses[k[j]]++, !reach[k[j]]) {
                    reach[k[j]] = flag;
                    stack[sp++] = k[j];
                }
        }
    }
    ks = malloc((size_t)maxk * sizeof *ks);
    if (!ks) goto out;
    /* Kids before parents: ids ascend from kid to parent. */
    for (int v = 0; v < n0; v++) {
        map[v] = v;
        if (reach[v] != 1 || AN_IS_LEAF(g->nodes[v].kind)) continue;
        int changed = 0;
        for (int j = 0; j < g->nodes[v].nkids; j++) {
            ks[j] = map[aero_kids(g, v)[j]];
            changed |= ks[j] != aero_kids(g, v)[j];
        }
        map[v] = rebuild(&w, v, ks, changed);
        if (map[v] < 0) goto out;
    }
    for (int i = from; i < n; i++)
        if (nodes[i] >= 0) nodes[i] = map[nodes[i]];
    rc = 0;
out:
    if (rc < 0 && !g->err[0]) dag_fail(g, "out of memory");
    free(map);
    free(uses);
    free(stack);
    free(reach);
    free(ks);
    free(w.par);
    return rc;
}
