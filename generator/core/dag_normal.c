/* dag_normal.c - sums, products and powers in normal form, so that equal values are one node.
 *
 * Like terms and like factors are merged and numeric coefficients folded (in
 * an order that depends on their values only); a product carries its sign
 * outermost and a sum is kept in a sign normal form, because the sign GiNaC
 * gives a sum varies from run to run; factors common to every term of a sum
 * are taken out; a product's operand products are kept whole (shared defs)
 * unless a factor of one cancels its reciprocal in another ((rho*V)*(u/V)
 * is rho*u). Nodes are made by dag.c's interning (dag_internal.h).
 *
 * The constructors call one another, but only a bounded number of levels
 * deep whatever the model: they look at their operands' own kids (already
 * normal), never further down. A sum's common factors are all taken out at
 * once, so the inner sum factor_sum builds has none left (one more level);
 * a power of a negated or a power base recurses once on a base that is
 * neither (normal form); negate_term only interns.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "core/dag_internal.h"

/* ---- products ------------------------------------------------------------ */

/* A power factor of a product: base^e with e an exact rational (a power
 * with any other exponent is a factor of its own, e = 1). */
typedef struct factor {
    int base;
    numval e;
} factor;

static void split_factor(const aero_dag *g, int id, factor *f)
{
    const aero_node *n = &g->nodes[id];
    if (n->kind == AN_POW) {
        int ex = aero_kids(g, id)[1];
        if (dag_is_num(g, ex) && g->nodes[ex].den > 0) {
            f->base = aero_kids(g, id)[0];
            f->e = dag_numval(g, ex);
            return;
        }
    }
    f->base = id;
    f->e = nv_rat(1, 1);
}

/* Combines numbers in an order that depends only on their values, so the
 * rounding of inexact ones does not depend on GiNaC's operand order. */
static int cmp_numval(const numval *a, const numval *b)
{
    if (a->v != b->v) return a->v < b->v ? -1 : 1;
    if (a->den != b->den) return a->den < b->den ? -1 : 1;
    return a->num < b->num ? -1 : a->num > b->num;
}

/* By magnitude first: GiNaC may hand over a sum or product with its signs
 * flipped (c*(a - b) as -c*(b - a)), and folding the magnitudes in the same
 * order makes the result the same up to its sign, which is exact. */
static int cmp_magnitude(const numval *a, const numval *b)
{
    double x = fabs(a->v), y = fabs(b->v);
    if (x != y) return x < y ? -1 : 1;
    return cmp_numval(a, b);
}

static numval combine(numval *vs, int n, int product)
{
    for (int i = 1; i < n; i++) {
        numval v = vs[i];
        int j = i;
        while (j > 0 && cmp_magnitude(&vs[j - 1], &v) > 0) {
            vs[j] = vs[j - 1];
            j--;
        }
        vs[j] = v;
    }
    numval acc = nv_rat(product ? 1 : 0, 1);
    for (int i = 0; i < n; i++) acc = product ? nv_mul(acc, vs[i]) : nv_add(acc, vs[i]);
    return acc;
}

static int negate_term(aero_dag *g, int t);

/* The normal form of the product of ops (aero_dag_mul's, once the
 * cancelling operands are opened). */
static int mul_normal(aero_dag *g, int n, const int *ops)
{
    factor *fs = malloc((size_t)(n ? n : 1) * sizeof *fs);
    int *ids = malloc((size_t)(n + 1) * sizeof *ids);
    /* cs: at most one number per operand plus one per factor. */
    numval *cs = malloc((size_t)(2 * n + 1) * sizeof *cs);
    int nf = 0, nid = 0, nc = 0, result = -1;
    if (!fs || !ids || !cs) {
        result = dag_fail(g, "out of memory");
        goto out;
    }
    for (int i = 0; i < n; i++) {
        int id = ops[i];
        if (id < 0) goto out;
        if (dag_is_num(g, id)) {
            cs[nc++] = dag_numval(g, id);
            continue;
        }
        /* A factor with a negative coefficient gives its sign to ours: the
         * sign of a sum inside a product is GiNaC's choice and varies from
         * run to run, so a canonical product has its sign outermost. It is
         * free (a sum subtracts). The factor itself stays whole: products
         * with other coefficients may be shared defs (qbar = 0.5*rho*V^2),
         * and taking them apart would repeat their products at every use. */
        const aero_node *nd = &g->nodes[id];
        if (nd->kind == AN_MUL && dag_is_num(g, aero_kids(g, id)[0]) &&
            g->nodes[aero_kids(g, id)[0]].v < 0) {
            cs[nc++] = nv_rat(-1, 1);
            id = negate_term(g, id);
            if (id < 0) goto out;
        }
        factor f;
        split_factor(g, id, &f);
        int j;
        for (j = 0; j < nf; j++)
            if (fs[j].base == f.base) break;
        if (j < nf)
            fs[j].e = nv_add(fs[j].e, f.e); /* exact: exponents are rationals */
        else
            fs[nf++] = f;
    }
    for (int j = 0; j < nf; j++) {
        if (nv_is(fs[j].e, 0)) continue;
        int id = fs[j].base;
        if (!nv_is(fs[j].e, 1)) {
            int ex = dag_mk_num(g, fs[j].e);
            if (ex < 0) goto out;
            id = aero_dag_pow(g, id, ex);
            if (id < 0) goto out;
        }
        if (dag_is_num(g, id))
            cs[nc++] = dag_numval(g, id);
        else
            ids[nid++] = id;
    }
    numval coef = combine(cs, nc, 1);
    if (nv_is(coef, 0) || nid == 0) {
        result = dag_mk_num(g, nv_is(coef, 0) ? nv_rat(0, 1) : coef);
        goto out;
    }
    if (nid == 1 && nv_is(coef, 1)) {
        result = ids[0];
        goto out;
    }
    /* -P of a product P is negate_term's flat form, the one a sum's sign
     * normal form makes: -H (GiNaC's -1*H for a def H = c*a*b) and the
     * negated term of (H - k) must be one node, whichever sign GiNaC chose. */
    if (nid == 1 && nv_is(coef, -1) && g->nodes[ids[0]].kind == AN_MUL) {
        result = negate_term(g, ids[0]);
        goto out;
    }
    if (!nv_is(coef, 1)) {
        int c = dag_mk_num(g, coef);
        if (c < 0) goto out;
        ids[nid++] = c;
    }
    result = dag_intern_sorted(g, AN_MUL, ids, nid);
out:
    free(fs);
    free(ids);
    free(cs);
    return result;
}

/* A factor of an operand of a product: base^e, from operand op. */
typedef struct opfactor {
    int base, op;
    numval e;
} opfactor;

static int cmp_opfactor(const void *a, const void *b)
{
    const opfactor *x = a, *y = b;
    if (x->base != y->base) return x->base < y->base ? -1 : 1;
    return x->op < y->op ? -1 : x->op > y->op;
}

/* The operands of a product with every product operand that has a factor
 * b^e where another operand has b^-e (an operand's factors are its kids
 * when it is a product, else itself) replaced by its kids, so that the
 * factor and its reciprocal meet and vanish: (rho*V)*(u*(1/V)), what the
 * chain rule leaves of d(rho*V^2/2)/du, is rho*u, one product instead of
 * two, and exact. Taking a shared def apart costs its products again, so
 * only where something cancels. The factors are sorted by base, so this
 * costs what sorting them does. *out: malloc'd, or NULL when nothing
 * cancels; returns the new count (-1 on failure). */
static int open_cancelling(aero_dag *g, int n, const int *ops, int **out)
{
    size_t nf = 0;
    int m = 0, any = 0, nmul = 0;
    *out = NULL;
    for (int i = 0; i < n; i++) {
        if (ops[i] < 0) return n; /* mul_normal reports it */
        nmul += g->nodes[ops[i]].kind == AN_MUL;
        nf += g->nodes[ops[i]].kind == AN_MUL ? (size_t)g->nodes[ops[i]].nkids : 1;
    }
    if (!nmul || n < 2) return n;
    opfactor *fs = malloc(nf * sizeof *fs);
    char *open = calloc((size_t)n, 1);
    if (!fs || !open) {
        free(fs);
        free(open);
        return dag_fail(g, "out of memory");
    }
    nf = 0;
    for (int i = 0; i < n; i++) {
        int one = ops[i], mul = g->nodes[ops[i]].kind == AN_MUL;
        const int *k = mul ? aero_kids(g, ops[i]) : &one;
        for (int j = 0; j < (mul ? g->nodes[ops[i]].nkids : 1); j++) {
            factor f;
            if (dag_is_num(g, k[j])) continue;
            split_factor(g, k[j], &f);
            fs[nf++] = (opfactor){f.base, i, f.e};
        }
    }
    qsort(fs, nf, sizeof *fs, cmp_opfactor);
    for (size_t a = 0; a < nf; a++)
        for (size_t b = a + 1; b < nf && fs[b].base == fs[a].base; b++)
            if (fs[b].op != fs[a].op && nv_is(nv_add(fs[a].e, fs[b].e), 0)) {
                any = 1;
                open[fs[a].op] |= g->nodes[ops[fs[a].op]].kind == AN_MUL;
                open[fs[b].op] |= g->nodes[ops[fs[b].op]].kind == AN_MUL;
            }
    free(fs);
    if (!any) {
        free(open);
        return n;
    }
    for (int i = 0; i < n; i++) m += open[i] ? g->nodes[ops[i]].nkids : 1;
    *out = malloc((size_t)m * sizeof **out);
    if (!*out) {
        free(open);
        return dag_fail(g, "out of memory");
    }
    m = 0;
    for (int i = 0; i < n; i++) {
        if (!open[i]) {
            (*out)[m++] = ops[i];
            continue;
        }
        const int *k = aero_kids(g, ops[i]);
        for (int j = 0; j < g->nodes[ops[i]].nkids; j++) (*out)[m++] = k[j];
    }
    free(open);
    return m;
}

int aero_dag_mul(aero_dag *g, int n, const int *ops)
{
    int *opened = NULL;
    int m = open_cancelling(g, n, ops, &opened);
    if (m < 0) return -1;
    if (!opened) return mul_normal(g, n, ops);
    int r = mul_normal(g, m, opened);
    free(opened);
    return r;
}

/* ---- sums ---------------------------------------------------------------- */

/* A term of a sum as coef * rest; terms with the same rest are merged. */
typedef struct term {
    numval coef;
    int rest;
    int orig;   /* the term's own node */
    int group;  /* index of the first term with the same rest */
} term;

/* The content hash the term would have without its coefficient (that of
 * the product of its other kids, or of its only other kid). */
static uint64_t rest_hash(const aero_dag *g, int t)
{
    const aero_node *nd = &g->nodes[t];
    const int *k = aero_kids(g, t);
    if (nd->kind != AN_MUL || !dag_is_num(g, k[0])) return nd->hash;
    if (nd->nkids == 2) return g->nodes[k[1]].hash;
    uint64_t h = dag_hash_step(0x243f6a8885a308d3ULL, (uint64_t)AN_MUL);
    h = dag_hash_step(h, 0);
    h = dag_hash_step(h, 0);
    for (int i = 1; i < nd->nkids; i++) h = dag_hash_step(h, g->nodes[k[i]].hash);
    return h;
}

static double term_sign(const aero_dag *g, int t)
{
    const aero_node *nd = &g->nodes[t];
    const int *k = aero_kids(g, t);
    return nd->kind == AN_MUL && dag_is_num(g, k[0]) && g->nodes[k[0]].v < 0 ? -1 : 1;
}

/* The sign the sum is normalised to: that of its constant if it has one,
 * else that of the term whose coefficient-free hash is smallest (0 on a
 * tie: left alone). */
static int sum_sign(const aero_dag *g, const int *ids, int n, numval cst)
{
    if (!nv_is(cst, 0)) return cst.v < 0 ? -1 : 1;
    int best = -1, tie = 0;
    uint64_t bh = 0;
    for (int i = 0; i < n; i++) {
        uint64_t h = rest_hash(g, ids[i]);
        if (best < 0 || h < bh) {
            best = i;
            bh = h;
            tie = 0;
        } else if (h == bh) {
            tie = 1;
        }
    }
    if (best < 0 || tie) return 0;
    return term_sign(g, ids[best]) < 0 ? -1 : 1;
}

/* -t, keeping products flat: -(c*a*b) is (-c)*a*b. */
static int negate_term(aero_dag *g, int t)
{
    const aero_node *nd = &g->nodes[t];
    if (nd->kind == AN_NUM) return dag_mk_num(g, nv_mul(dag_numval(g, t), nv_rat(-1, 1)));
    int nk = nd->nkids;
    if (nd->kind == AN_MUL && dag_is_num(g, aero_kids(g, t)[0])) {
        numval c = nv_mul(dag_numval(g, aero_kids(g, t)[0]), nv_rat(-1, 1));
        if (nv_is(c, 1) && nk == 2) return aero_kids(g, t)[1];
        int *kk = malloc((size_t)nk * sizeof *kk);
        if (!kk) return dag_fail(g, "out of memory");
        memcpy(kk, aero_kids(g, t), (size_t)nk * sizeof *kk);
        int r;
        if (nv_is(c, 1)) {
            r = dag_intern(g, AN_MUL, -1, -1, nv_inexact(0.0), kk + 1, nk - 1);
        } else {
            kk[0] = dag_mk_num(g, c);
            r = kk[0] < 0 ? -1 : dag_intern(g, AN_MUL, -1, -1, nv_inexact(0.0), kk, nk);
        }
        free(kk);
        return r;
    }
    int m1 = dag_mk_num(g, nv_rat(-1, 1));
    if (m1 < 0) return -1;
    if (nd->kind == AN_MUL) {
        int *kk = malloc((size_t)(nk + 1) * sizeof *kk);
        if (!kk) return dag_fail(g, "out of memory");
        kk[0] = m1;
        memcpy(kk + 1, aero_kids(g, t), (size_t)nk * sizeof *kk);
        int r = dag_intern(g, AN_MUL, -1, -1, nv_inexact(0.0), kk, nk + 1);
        free(kk);
        return r;
    }
    int kk[2] = {m1, t};
    return dag_intern(g, AN_MUL, -1, -1, nv_inexact(0.0), kk, 2);
}

/* The factors of a term other than its coefficient, and the coefficient. */
static const int *term_factors(const aero_dag *g, const int *id, int *nf, numval *coef)
{
    const aero_node *nd = &g->nodes[*id];
    *coef = nv_rat(1, 1);
    if (nd->kind != AN_MUL) {
        *nf = 1;
        return id;
    }
    const int *k = aero_kids(g, *id);
    if (dag_is_num(g, k[0])) {
        *coef = dag_numval(g, k[0]);
        *nf = nd->nkids - 1;
        return k + 1;
    }
    *nf = nd->nkids;
    return k;
}

static int contains(const int *v, int n, int x)
{
    for (int i = 0; i < n; i++)
        if (v[i] == x) return 1;
    return 0;
}

/* a*x*y + b*x*z -> x*(a*y + b*z), and c*y - c*z -> c*(y - z): saves a
 * product per term and is what diff.c's chain rule leaves behind (the
 * S*b of every rolling-moment derivative). Returns -2 when nothing is
 * common. Factors are compared as nodes, so the result depends on content
 * only. */
static int factor_sum(aero_dag *g, const int *terms, int n)
{
    int n0;
    numval c0, ci;
    const int *f0 = term_factors(g, &terms[0], &n0, &c0);
    int *common = malloc((size_t)n0 * sizeof *common);
    if (!common) return dag_fail(g, "out of memory");
    int ncommon = 0, same_coef = !nv_is(c0, 1) && !nv_is(c0, -1);
    numval abs0 = c0.v < 0 ? nv_mul(c0, nv_rat(-1, 1)) : c0;
    for (int j = 0; j < n0; j++) {
        int everywhere = 1;
        for (int i = 1; i < n && everywhere; i++) {
            int ni;
            const int *fi = term_factors(g, &terms[i], &ni, &ci);
            everywhere = contains(fi, ni, f0[j]);
        }
        if (everywhere) common[ncommon++] = f0[j];
    }
    for (int i = 1; i < n && same_coef; i++) {
        int ni;
        term_factors(g, &terms[i], &ni, &ci);
        numval absi = ci.v < 0 ? nv_mul(ci, nv_rat(-1, 1)) : ci;
        same_coef = cmp_numval(&absi, &abs0) == 0;
    }
    if (!ncommon && !same_coef) {
        free(common);
        return -2;
    }
    /* A term that is nothing but the common factors would leave a bare
     * coefficient inside: still correct, and x*y + x stays x*(y + 1). */
    int *inner = malloc((size_t)n * sizeof *inner);
    int cap = n0 + 2; /* room for a coefficient, the factors and the sum */
    for (int i = 0; i < n; i++) {
        int ni;
        term_factors(g, &terms[i], &ni, &ci);
        if (ni + 2 > cap) cap = ni + 2;
    }
    int *rest = malloc((size_t)cap * sizeof *rest);
    int result = -1;
    if (!inner || !rest) {
        result = dag_fail(g, "out of memory");
        goto out;
    }
    for (int i = 0; i < n; i++) {
        int ni, nr = 0;
        const int *fi = term_factors(g, &terms[i], &ni, &ci);
        numval c = same_coef ? nv_mul(ci, nv_rat(abs0.den, abs0.num)) : ci;
        if (same_coef && abs0.den <= 0) c = nv_from_double(ci.v / abs0.v);
        /* Copy before constructing: g->kids may move. */
        int *copy = malloc((size_t)(ni ? ni : 1) * sizeof *copy);
        if (!copy) {
            result = dag_fail(g, "out of memory");
            goto out;
        }
        memcpy(copy, fi, (size_t)ni * sizeof *copy);
        int cn = dag_mk_num(g, c);
        if (cn < 0) {
            free(copy);
            goto out;
        }
        rest[nr++] = cn;
        for (int j = 0; j < ni; j++)
            if (!contains(common, ncommon, copy[j])) rest[nr++] = copy[j];
        free(copy);
        inner[i] = aero_dag_mul(g, nr, rest);
        if (inner[i] < 0) goto out;
    }
    int sum = aero_dag_add(g, n, inner);
    if (sum < 0) goto out;
    int nm = 0;
    if (same_coef) {
        int cn = dag_mk_num(g, abs0);
        if (cn < 0) goto out;
        rest[nm++] = cn;
    }
    for (int j = 0; j < ncommon; j++) rest[nm++] = common[j];
    rest[nm++] = sum;
    result = aero_dag_mul(g, nm, rest);
out:
    free(common);
    free(inner);
    free(rest);
    return result;
}

int aero_dag_add(aero_dag *g, int n, const int *ops)
{
    term *ts = malloc((size_t)(n ? n : 1) * sizeof *ts);
    int *ids = malloc((size_t)(n + 1) * sizeof *ids);
    numval *cs = malloc((size_t)(n + 1) * sizeof *cs);
    numval *gc = malloc((size_t)(n + 1) * sizeof *gc);
    int nt = 0, nid = 0, nc = 0, result = -1;
    if (!ts || !ids || !cs || !gc) {
        result = dag_fail(g, "out of memory");
        goto out;
    }
    for (int i = 0; i < n; i++) {
        int id = ops[i];
        if (id < 0) goto out;
        if (dag_is_num(g, id)) {
            cs[nc++] = dag_numval(g, id);
            continue;
        }
        term t;
        t.coef = nv_rat(1, 1);
        t.rest = id;
        t.orig = id;
        const aero_node *nd = &g->nodes[id];
        if (nd->kind == AN_MUL && dag_is_num(g, aero_kids(g, id)[0])) {
            t.coef = dag_numval(g, aero_kids(g, id)[0]);
            if (nd->nkids == 2) {
                t.rest = aero_kids(g, id)[1];
            } else {
                /* The product without its coefficient (kids stay sorted). */
                int k = nd->nkids - 1;
                int *rest = malloc((size_t)k * sizeof *rest);
                if (!rest) {
                    result = dag_fail(g, "out of memory");
                    goto out;
                }
                memcpy(rest, aero_kids(g, id) + 1, (size_t)k * sizeof *rest);
                t.rest = dag_intern(g, AN_MUL, -1, -1, nv_inexact(0.0), rest, k);
                free(rest);
                if (t.rest < 0) goto out;
            }
        }
        t.group = nt;
        for (int j = 0; j < nt; j++)
            if (ts[j].rest == t.rest) {
                t.group = ts[j].group;
                break;
            }
        ts[nt++] = t;
    }
    for (int j = 0; j < nt; j++) {
        if (ts[j].group != j) continue;
        int members = 0, id;
        for (int k = j; k < nt; k++)
            if (ts[k].group == j) gc[members++] = ts[k].coef;
        if (members == 1) {
            id = ts[j].orig; /* untouched: keeps its structure and sharing */
        } else {
            numval c = combine(gc, members, 0);
            if (nv_is(c, 0)) continue;
            if (nv_is(c, 1)) {
                id = ts[j].rest;
            } else {
                int cn = dag_mk_num(g, c);
                if (cn < 0) goto out;
                id = aero_dag_mul2(g, cn, ts[j].rest);
                if (id < 0) goto out;
            }
        }
        if (dag_is_num(g, id))
            cs[nc++] = dag_numval(g, id);
        else
            ids[nid++] = id;
    }
    numval cst = combine(cs, nc, 0);
    if (nid == 0) {
        result = dag_mk_num(g, cst);
        goto out;
    }
    if (nid >= 2 && nv_is(cst, 0)) {
        int r = factor_sum(g, ids, nid);
        if (r != -2) {
            result = r;
            goto out;
        }
    }
    if (nid == 1 && nv_is(cst, 0)) {
        result = ids[0];
        goto out;
    }
    /* Sign normal form: a - b and b - a become one node and its negation. */
    int negate = sum_sign(g, ids, nid, cst) < 0;
    if (negate) {
        cst = nv_mul(cst, nv_rat(-1, 1));
        for (int i = 0; i < nid; i++) {
            ids[i] = negate_term(g, ids[i]);
            if (ids[i] < 0) goto out;
        }
    }
    if (!nv_is(cst, 0)) {
        int c = dag_mk_num(g, cst);
        if (c < 0) goto out;
        ids[nid++] = c;
    }
    result = dag_intern_sorted(g, AN_ADD, ids, nid);
    if (negate && result >= 0) {
        int m1 = dag_mk_num(g, nv_rat(-1, 1));
        int kk[2] = {m1, result};
        result = m1 < 0 ? -1 : dag_intern(g, AN_MUL, -1, -1, nv_inexact(0.0), kk, 2);
    }
out:
    free(ts);
    free(ids);
    free(cs);
    free(gc);
    return result;
}

int aero_dag_add2(aero_dag *g, int a, int b)
{
    int two[2] = {a, b};
    return aero_dag_add(g, 2, two);
}

int aero_dag_mul2(aero_dag *g, int a, int b)
{
    int two[2] = {a, b};
    return aero_dag_mul(g, 2, two);
}

/* ---- powers -------------------------------------------------------------- */

/* b^e for exact b and a small integer e, exactly when it fits. */
static int exact_ipow(numval b, long e, numval *r)
{
    if (b.den <= 0 || e < -64 || e > 64) return 0;
    if (e < 0) {
        if (b.num == 0) return 0;
        b = nv_rat(b.den, b.num);
        e = -e;
    }
    numval acc = nv_rat(1, 1);
    for (long i = 0; i < e; i++) {
        acc = nv_mul(acc, b);
        if (acc.den <= 0) return 0;
    }
    *r = acc;
    return 1;
}

int aero_dag_pow(aero_dag *g, int base, int expo)
{
    if (base < 0 || expo < 0) return -1;
    if (dag_is_num(g, expo)) {
        numval e = dag_numval(g, expo);
        if (nv_is(e, 0)) return dag_mk_num(g, nv_rat(1, 1));
        if (nv_is(e, 1)) return base;
        if (dag_is_num(g, base)) {
            numval b = dag_numval(g, base), r;
            if (e.den == 1 && exact_ipow(b, e.num, &r)) return dag_mk_num(g, r);
            double v;
            if (e.den == 2 && e.num == 1)
                v = sqrt(b.v);
            else if (e.den == 2 && e.num == -1)
                v = 1.0 / sqrt(b.v);
            else
                v = pow(b.v, e.v);
            if (!isfinite(v)) {
                snprintf(g->err, sizeof g->err,
                         "the constant (%.17g)^(%.17g) is not a finite real number", b.v,
                         e.v);
                return -1;
            }
            return dag_mk_num(g, nv_from_double(v));
        }
        /* (-X)^k = (-1)^k X^k: the sign leaves the base (see aero_dag_mul). */
        const aero_node *bm = &g->nodes[base];
        if (e.den == 1 && bm->kind == AN_MUL && dag_is_num(g, aero_kids(g, base)[0]) &&
            g->nodes[aero_kids(g, base)[0]].v < 0) {
            int pos = negate_term(g, base);
            int r = pos < 0 ? -1 : aero_dag_pow(g, pos, expo);
            if (r < 0 || !(e.num & 1)) return r;
            int m1 = dag_mk_num(g, nv_rat(-1, 1));
            return m1 < 0 ? -1 : aero_dag_mul2(g, m1, r);
        }
        /* (b^e1)^e = b^(e1*e) holds for real b when e is an integer. */
        const aero_node *bn = &g->nodes[base];
        if (e.den == 1 && bn->kind == AN_POW && dag_is_num(g, aero_kids(g, base)[1]) &&
            g->nodes[aero_kids(g, base)[1]].den > 0) {
            int ne = dag_mk_num(g, nv_mul(dag_numval(g, aero_kids(g, base)[1]), e));
            if (ne < 0) return -1;
            return aero_dag_pow(g, aero_kids(g, base)[0], ne);
        }
    } else if (dag_is_num(g, base) && nv_is(dag_numval(g, base), 1)) {
        return base;
    }
    int kids[2] = {base, expo};
    int sq = -1;
    if (dag_is_num(g, expo) && g->nodes[expo].den == 2 && g->nodes[expo].num != 1) {
        int half = dag_mk_num(g, nv_rat(1, 2));
        if (half < 0) return -1;
        int hk[2] = {base, half};
        sq = dag_intern(g, AN_POW, -1, -1, nv_inexact(0.0), hk, 2);
        if (sq < 0) return -1;
    }
    /* b^-k can be r^k with r = 1/b, and 1/b can be s*s with s = b^(-1/2),
     * when lowering finds r or s computed anyway. */
    int alt = -1, alt_pow = 0;
    if (dag_is_num(g, expo) && g->nodes[expo].den == 1 && g->nodes[expo].num <= -1 &&
        g->nodes[expo].num >= -8) {
        long k = -g->nodes[expo].num;
        int e = k >= 2 ? dag_mk_num(g, nv_rat(-1, 1)) : dag_mk_num(g, nv_rat(-1, 2));
        if (e < 0) return -1;
        int ak[2] = {base, e};
        alt = dag_intern(g, AN_POW, -1, -1, nv_inexact(0.0), ak, 2);
        if (alt < 0) return -1;
        alt_pow = k >= 2 ? (int)k : 2;
    }
    int id = dag_intern(g, AN_POW, -1, -1, nv_inexact(0.0), kids, 2);
    if (id >= 0 && sq >= 0) g->nodes[id].aux = sq;
    if (id >= 0 && alt >= 0) {
        g->nodes[id].alt = alt;
        g->nodes[id].alt_pow = alt_pow;
    }
    return id;
}
