/* dag.c - GiNaC trees -> one hash-consed expression DAG in canonical order (the CSE).
 *
 * Every node is interned: a node with the same kind and the same kids is the
 * same node, so equal subexpressions anywhere in the model are shared. Defs
 * and derivative temporaries are inlined as their nodes (memoised by symbol
 * id), which keeps the model's own structure (V, alpha, qbar...) as shared
 * nodes. Operands of sums and products are sorted by a key computed from
 * content only - GiNaC's operand order follows memory addresses and changes
 * from run to run, and nothing that depends on it may reach the output.
 */
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "core/dag.h"

/* ---- numbers ------------------------------------------------------------- */

/* A numeric value, exact (den > 0) when it is a rational that fits in longs. */
typedef struct numval {
    double v;
    long num, den;
} numval;

static long gcd_long(long a, long b)
{
    if (a < 0) a = -a;
    if (b < 0) b = -b;
    while (b) {
        long t = a % b;
        a = b;
        b = t;
    }
    return a;
}

static numval nv_inexact(double v)
{
    numval r;
    r.v = v == 0.0 ? 0.0 : v; /* -0.0 is 0.0: one node, one literal */
    r.num = 0;
    r.den = 0;
    return r;
}

static numval nv_rat(long num, long den)
{
    if (den == 0 || num == LONG_MIN || den == LONG_MIN)
        return nv_inexact((double)num / (double)den);
    if (den < 0) {
        num = -num;
        den = -den;
    }
    long g = gcd_long(num, den);
    if (g > 1) {
        num /= g;
        den /= g;
    }
    numval r;
    r.num = num;
    r.den = den;
    r.v = (double)num / (double)den;
    if (r.v == 0.0) r.v = 0.0;
    return r;
}

/* Floats that are integers or halves become exact, so 0.5 and 1/2 (or 2.0
 * and 2) are one node and x^0.5 prints as sqrt(x). */
static numval nv_from_double(double v)
{
    const double limit = 4503599627370496.0; /* 2^52: every half is exact */
    if (isfinite(v) && fabs(v) < limit) {
        if (v == floor(v)) return nv_rat((long)v, 1);
        if (2.0 * v == floor(2.0 * v)) return nv_rat((long)(2.0 * v), 2);
    }
    return nv_inexact(v);
}

static numval nv_mul(numval a, numval b)
{
    if (a.den > 0 && b.den > 0) {
        long g1 = gcd_long(a.num, b.den), g2 = gcd_long(b.num, a.den);
        long an = a.num, ad = a.den, bn = b.num, bd = b.den, n, d;
        if (g1 > 1) { an /= g1; bd /= g1; }
        if (g2 > 1) { bn /= g2; ad /= g2; }
        if (!__builtin_mul_overflow(an, bn, &n) && !__builtin_mul_overflow(ad, bd, &d))
            return nv_rat(n, d);
    }
    return nv_from_double(a.v * b.v);
}

static numval nv_add(numval a, numval b)
{
    if (a.den > 0 && b.den > 0) {
        long x, y, n, d;
        if (!__builtin_mul_overflow(a.num, b.den, &x) &&
            !__builtin_mul_overflow(b.num, a.den, &y) &&
            !__builtin_add_overflow(x, y, &n) &&
            !__builtin_mul_overflow(a.den, b.den, &d))
            return nv_rat(n, d);
    }
    return nv_from_double(a.v + b.v);
}

static int nv_is(numval a, long k)
{
    return a.den > 0 ? (a.den == 1 && a.num == k) : a.v == (double)k;
}

static numval node_numval(const aero_dag *g, int id)
{
    numval r;
    r.v = g->nodes[id].v;
    r.num = g->nodes[id].num;
    r.den = g->nodes[id].den;
    return r;
}

/* ---- interning ----------------------------------------------------------- */

static uint64_t mix64(uint64_t x)
{
    x ^= x >> 30;
    x *= 0xbf58476d1ce4e5b9ULL;
    x ^= x >> 27;
    x *= 0x94d049bb133111ebULL;
    x ^= x >> 31;
    return x;
}

static uint64_t hash_step(uint64_t h, uint64_t v)
{
    return mix64(h ^ (v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2)));
}

static uint64_t double_bits(double v)
{
    uint64_t u;
    memcpy(&u, &v, sizeof u);
    return u;
}

static int fail(aero_dag *g, const char *msg)
{
    snprintf(g->err, sizeof g->err, "%s", msg);
    return -1;
}

static int table_insert(aero_dag *g, int id)
{
    size_t mask = g->tcap - 1, i = (size_t)g->nodes[id].hash & mask;
    while (g->table[i] >= 0) i = (i + 1) & mask;
    g->table[i] = id;
    return 0;
}

static int table_grow(aero_dag *g)
{
    size_t ncap = g->tcap ? g->tcap * 2 : 1024;
    int *t = malloc(ncap * sizeof *t);
    if (!t) return fail(g, "out of memory");
    free(g->table);
    g->table = t;
    g->tcap = ncap;
    for (size_t i = 0; i < ncap; i++) t[i] = -1;
    for (int id = 0; id < g->n; id++) table_insert(g, id);
    return 0;
}

static int intern(aero_dag *g, int kind, int fn, int leaf, numval nv,
                  const int *kids, int nkids)
{
    uint64_t h = hash_step(0x243f6a8885a308d3ULL, (uint64_t)kind);
    h = hash_step(h, (uint64_t)(fn + 1));
    h = hash_step(h, (uint64_t)(leaf + 1));
    if (kind == AN_NUM) {
        h = hash_step(h, double_bits(nv.v));
        h = hash_step(h, (uint64_t)nv.num);
        h = hash_step(h, (uint64_t)nv.den);
    }
    for (int i = 0; i < nkids; i++) h = hash_step(h, g->nodes[kids[i]].hash);

    if ((size_t)(g->n + 1) * 2 > g->tcap && table_grow(g) < 0) return -1;
    size_t mask = g->tcap - 1, i = (size_t)h & mask;
    for (; g->table[i] >= 0; i = (i + 1) & mask) {
        const aero_node *c = &g->nodes[g->table[i]];
        if (c->hash != h || c->kind != kind || c->fn != fn || c->leaf != leaf ||
            c->nkids != nkids)
            continue;
        if (kind == AN_NUM && (double_bits(c->v) != double_bits(nv.v) ||
                               c->num != nv.num || c->den != nv.den))
            continue;
        if (nkids && memcmp(g->kids + c->kids, kids, (size_t)nkids * sizeof *kids))
            continue;
        return g->table[i];
    }

    if (g->n == g->cap) {
        int ncap = g->cap ? g->cap * 2 : 1024;
        aero_node *nn = realloc(g->nodes, (size_t)ncap * sizeof *nn);
        if (!nn) return fail(g, "out of memory");
        g->nodes = nn;
        g->cap = ncap;
    }
    if (g->nkids + (size_t)nkids > g->kcap) {
        size_t ncap = g->kcap ? g->kcap * 2 : 4096;
        while (ncap < g->nkids + (size_t)nkids) ncap *= 2;
        int *nk = realloc(g->kids, ncap * sizeof *nk);
        if (!nk) return fail(g, "out of memory");
        g->kids = nk;
        g->kcap = ncap;
    }
    int id = g->n++;
    aero_node *nd = &g->nodes[id];
    nd->hash = h;
    nd->v = kind == AN_NUM ? nv.v : 0.0;
    nd->num = kind == AN_NUM ? nv.num : 0;
    nd->den = kind == AN_NUM ? nv.den : 0;
    nd->kind = kind;
    nd->fn = fn;
    nd->leaf = leaf;
    nd->nkids = nkids;
    nd->kids = g->nkids;
    nd->aux = -1;
    nd->alt = -1;
    nd->alt_pow = 0;
    if (nkids) memcpy(g->kids + g->nkids, kids, (size_t)nkids * sizeof *kids);
    g->nkids += (size_t)nkids;
    table_insert(g, id);
    return id;
}

aero_dag *aero_dag_new(void)
{
    aero_dag *g = calloc(1, sizeof *g);
    if (g && table_grow(g) < 0) {
        free(g);
        return NULL;
    }
    return g;
}

void aero_dag_free(aero_dag *g)
{
    if (!g) return;
    free(g->nodes);
    free(g->kids);
    free(g->table);
    free(g);
}

/* ---- canonical order ----------------------------------------------------- */

int aero_dag_compare(const aero_dag *g, int a, int b)
{
    if (a == b) return 0;
    const aero_node *x = &g->nodes[a], *y = &g->nodes[b];
    if (x->kind != y->kind) return x->kind < y->kind ? -1 : 1;
    if (x->kind == AN_NUM) {
        if (x->v != y->v) return x->v < y->v ? -1 : 1;
        if (x->den != y->den) return x->den < y->den ? -1 : 1;
        return x->num < y->num ? -1 : x->num > y->num;
    }
    if (AN_IS_LEAF(x->kind)) return x->leaf < y->leaf ? -1 : x->leaf > y->leaf;
    if (x->fn != y->fn) return x->fn < y->fn ? -1 : 1;
    if (x->leaf != y->leaf) return x->leaf < y->leaf ? -1 : 1; /* lookups: the table */
    /* Lexicographic on the (sorted) kids, then shorter first: readable
     * (x[0] before x[1], p-terms before x-terms) and, the kids being
     * canonical nodes, a total order. Equal kids are the same node and cost
     * nothing, so a comparison follows one path down the DAG. */
    const int *xk = aero_kids(g, a), *yk = aero_kids(g, b);
    int n = x->nkids < y->nkids ? x->nkids : y->nkids;
    for (int i = 0; i < n; i++) {
        int c = aero_dag_compare(g, xk[i], yk[i]);
        if (c) return c;
    }
    return x->nkids < y->nkids ? -1 : x->nkids > y->nkids;
}

/* Stable merge sort by aero_dag_compare (qsort has no context argument). */
static void sort_nodes(const aero_dag *g, int *ids, int *tmp, int n)
{
    if (n < 2) return;
    if (n < 8) {
        for (int i = 1; i < n; i++) {
            int v = ids[i], j = i;
            while (j > 0 && aero_dag_compare(g, ids[j - 1], v) > 0) {
                ids[j] = ids[j - 1];
                j--;
            }
            ids[j] = v;
        }
        return;
    }
    int h = n / 2;
    sort_nodes(g, ids, tmp, h);
    sort_nodes(g, ids + h, tmp, n - h);
    int i = 0, j = h, k = 0;
    while (i < h && j < n)
        tmp[k++] = aero_dag_compare(g, ids[j], ids[i]) < 0 ? ids[j++] : ids[i++];
    while (i < h) tmp[k++] = ids[i++];
    while (j < n) tmp[k++] = ids[j++];
    memcpy(ids, tmp, (size_t)n * sizeof *ids);
}

/* ---- constructors -------------------------------------------------------- */

static int mk_num(aero_dag *g, numval nv)
{
    if (!isfinite(nv.v)) return fail(g, "a constant is not a finite number");
    return intern(g, AN_NUM, -1, -1, nv, NULL, 0);
}

int aero_dag_number(aero_dag *g, double v)
{
    return mk_num(g, nv_from_double(v));
}

int aero_dag_rational(aero_dag *g, long num, long den)
{
    if (den == 0) return fail(g, "division by zero in a constant");
    return mk_num(g, nv_rat(num, den));
}

int aero_dag_leaf(aero_dag *g, aero_nkind kind, int index)
{
    if (!AN_IS_LEAF(kind) || kind == AN_NUM || index < 0)
        return fail(g, "bad leaf");
    return intern(g, kind, -1, index, nv_inexact(0.0), NULL, 0);
}

static int is_num(const aero_dag *g, int id)
{
    return g->nodes[id].kind == AN_NUM;
}

/* Sorted, interned compound node from a scratch list (ids may be reordered). */
static int intern_sorted(aero_dag *g, int kind, int *ids, int n)
{
    int *tmp = malloc((size_t)(n ? n : 1) * sizeof *tmp);
    if (!tmp) return fail(g, "out of memory");
    sort_nodes(g, ids, tmp, n);
    free(tmp);
    return intern(g, kind, -1, -1, nv_inexact(0.0), ids, n);
}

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
        if (is_num(g, ex) && g->nodes[ex].den > 0) {
            f->base = aero_kids(g, id)[0];
            f->e = node_numval(g, ex);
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

int aero_dag_mul(aero_dag *g, int n, const int *ops)
{
    factor *fs = malloc((size_t)(n ? n : 1) * sizeof *fs);
    int *ids = malloc((size_t)(n + 1) * sizeof *ids);
    /* cs: at most one number per operand plus one per factor. */
    numval *cs = malloc((size_t)(2 * n + 1) * sizeof *cs);
    int nf = 0, nid = 0, nc = 0, result = -1;
    if (!fs || !ids || !cs) {
        result = fail(g, "out of memory");
        goto out;
    }
    for (int i = 0; i < n; i++) {
        int id = ops[i];
        if (id < 0) goto out;
        if (is_num(g, id)) {
            cs[nc++] = node_numval(g, id);
            continue;
        }
        /* A factor with a negative coefficient gives its sign to ours: the
         * sign of a sum inside a product is GiNaC's choice and varies from
         * run to run, so a canonical product has its sign outermost. It is
         * free (a sum subtracts). The factor itself stays whole: products
         * with other coefficients may be shared defs (qbar = 0.5*rho*V^2),
         * and taking them apart would repeat their products at every use. */
        const aero_node *nd = &g->nodes[id];
        if (nd->kind == AN_MUL && is_num(g, aero_kids(g, id)[0]) &&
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
            int ex = mk_num(g, fs[j].e);
            if (ex < 0) goto out;
            id = aero_dag_pow(g, id, ex);
            if (id < 0) goto out;
        }
        if (is_num(g, id))
            cs[nc++] = node_numval(g, id);
        else
            ids[nid++] = id;
    }
    numval coef = combine(cs, nc, 1);
    if (nv_is(coef, 0) || nid == 0) {
        result = mk_num(g, nv_is(coef, 0) ? nv_rat(0, 1) : coef);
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
        int c = mk_num(g, coef);
        if (c < 0) goto out;
        ids[nid++] = c;
    }
    result = intern_sorted(g, AN_MUL, ids, nid);
out:
    free(fs);
    free(ids);
    free(cs);
    return result;
}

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
    if (nd->kind != AN_MUL || !is_num(g, k[0])) return nd->hash;
    if (nd->nkids == 2) return g->nodes[k[1]].hash;
    uint64_t h = hash_step(0x243f6a8885a308d3ULL, (uint64_t)AN_MUL);
    h = hash_step(h, 0);
    h = hash_step(h, 0);
    for (int i = 1; i < nd->nkids; i++) h = hash_step(h, g->nodes[k[i]].hash);
    return h;
}

static double term_sign(const aero_dag *g, int t)
{
    const aero_node *nd = &g->nodes[t];
    const int *k = aero_kids(g, t);
    return nd->kind == AN_MUL && is_num(g, k[0]) && g->nodes[k[0]].v < 0 ? -1 : 1;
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
    if (nd->kind == AN_NUM) return mk_num(g, nv_mul(node_numval(g, t), nv_rat(-1, 1)));
    int nk = nd->nkids;
    if (nd->kind == AN_MUL && is_num(g, aero_kids(g, t)[0])) {
        numval c = nv_mul(node_numval(g, aero_kids(g, t)[0]), nv_rat(-1, 1));
        if (nv_is(c, 1) && nk == 2) return aero_kids(g, t)[1];
        int *kk = malloc((size_t)nk * sizeof *kk);
        if (!kk) return fail(g, "out of memory");
        memcpy(kk, aero_kids(g, t), (size_t)nk * sizeof *kk);
        int r;
        if (nv_is(c, 1)) {
            r = intern(g, AN_MUL, -1, -1, nv_inexact(0.0), kk + 1, nk - 1);
        } else {
            kk[0] = mk_num(g, c);
            r = kk[0] < 0 ? -1 : intern(g, AN_MUL, -1, -1, nv_inexact(0.0), kk, nk);
        }
        free(kk);
        return r;
    }
    int m1 = mk_num(g, nv_rat(-1, 1));
    if (m1 < 0) return -1;
    if (nd->kind == AN_MUL) {
        int *kk = malloc((size_t)(nk + 1) * sizeof *kk);
        if (!kk) return fail(g, "out of memory");
        kk[0] = m1;
        memcpy(kk + 1, aero_kids(g, t), (size_t)nk * sizeof *kk);
        int r = intern(g, AN_MUL, -1, -1, nv_inexact(0.0), kk, nk + 1);
        free(kk);
        return r;
    }
    int kk[2] = {m1, t};
    return intern(g, AN_MUL, -1, -1, nv_inexact(0.0), kk, 2);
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
    if (is_num(g, k[0])) {
        *coef = node_numval(g, k[0]);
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
    if (!common) return fail(g, "out of memory");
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
        result = fail(g, "out of memory");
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
            result = fail(g, "out of memory");
            goto out;
        }
        memcpy(copy, fi, (size_t)ni * sizeof *copy);
        int cn = mk_num(g, c);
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
        int cn = mk_num(g, abs0);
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
        result = fail(g, "out of memory");
        goto out;
    }
    for (int i = 0; i < n; i++) {
        int id = ops[i];
        if (id < 0) goto out;
        if (is_num(g, id)) {
            cs[nc++] = node_numval(g, id);
            continue;
        }
        term t;
        t.coef = nv_rat(1, 1);
        t.rest = id;
        t.orig = id;
        const aero_node *nd = &g->nodes[id];
        if (nd->kind == AN_MUL && is_num(g, aero_kids(g, id)[0])) {
            t.coef = node_numval(g, aero_kids(g, id)[0]);
            if (nd->nkids == 2) {
                t.rest = aero_kids(g, id)[1];
            } else {
                /* The product without its coefficient (kids stay sorted). */
                int k = nd->nkids - 1;
                int *rest = malloc((size_t)k * sizeof *rest);
                if (!rest) {
                    result = fail(g, "out of memory");
                    goto out;
                }
                memcpy(rest, aero_kids(g, id) + 1, (size_t)k * sizeof *rest);
                t.rest = intern(g, AN_MUL, -1, -1, nv_inexact(0.0), rest, k);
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
                int cn = mk_num(g, c);
                if (cn < 0) goto out;
                id = aero_dag_mul2(g, cn, ts[j].rest);
                if (id < 0) goto out;
            }
        }
        if (is_num(g, id))
            cs[nc++] = node_numval(g, id);
        else
            ids[nid++] = id;
    }
    numval cst = combine(cs, nc, 0);
    if (nid == 0) {
        result = mk_num(g, cst);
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
        int c = mk_num(g, cst);
        if (c < 0) goto out;
        ids[nid++] = c;
    }
    result = intern_sorted(g, AN_ADD, ids, nid);
    if (negate && result >= 0) {
        int m1 = mk_num(g, nv_rat(-1, 1));
        int kk[2] = {m1, result};
        result = m1 < 0 ? -1 : intern(g, AN_MUL, -1, -1, nv_inexact(0.0), kk, 2);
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
    if (is_num(g, expo)) {
        numval e = node_numval(g, expo);
        if (nv_is(e, 0)) return mk_num(g, nv_rat(1, 1));
        if (nv_is(e, 1)) return base;
        if (is_num(g, base)) {
            numval b = node_numval(g, base), r;
            if (e.den == 1 && exact_ipow(b, e.num, &r)) return mk_num(g, r);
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
            return mk_num(g, nv_from_double(v));
        }
        /* (-X)^k = (-1)^k X^k: the sign leaves the base (see aero_dag_mul). */
        const aero_node *bm = &g->nodes[base];
        if (e.den == 1 && bm->kind == AN_MUL && is_num(g, aero_kids(g, base)[0]) &&
            g->nodes[aero_kids(g, base)[0]].v < 0) {
            int pos = negate_term(g, base);
            int r = pos < 0 ? -1 : aero_dag_pow(g, pos, expo);
            if (r < 0 || !(e.num & 1)) return r;
            int m1 = mk_num(g, nv_rat(-1, 1));
            return m1 < 0 ? -1 : aero_dag_mul2(g, m1, r);
        }
        /* (b^e1)^e = b^(e1*e) holds for real b when e is an integer. */
        const aero_node *bn = &g->nodes[base];
        if (e.den == 1 && bn->kind == AN_POW && is_num(g, aero_kids(g, base)[1]) &&
            g->nodes[aero_kids(g, base)[1]].den > 0) {
            int ne = mk_num(g, nv_mul(node_numval(g, aero_kids(g, base)[1]), e));
            if (ne < 0) return -1;
            return aero_dag_pow(g, aero_kids(g, base)[0], ne);
        }
    } else if (is_num(g, base) && nv_is(node_numval(g, base), 1)) {
        return base;
    }
    int kids[2] = {base, expo};
    int sq = -1;
    if (is_num(g, expo) && g->nodes[expo].den == 2 && g->nodes[expo].num != 1) {
        int half = mk_num(g, nv_rat(1, 2));
        if (half < 0) return -1;
        int hk[2] = {base, half};
        sq = intern(g, AN_POW, -1, -1, nv_inexact(0.0), hk, 2);
        if (sq < 0) return -1;
    }
    /* b^-k can be r^k with r = 1/b, and 1/b can be s*s with s = b^(-1/2),
     * when lowering finds r or s computed anyway. */
    int alt = -1, alt_pow = 0;
    if (is_num(g, expo) && g->nodes[expo].den == 1 && g->nodes[expo].num <= -1 &&
        g->nodes[expo].num >= -8) {
        long k = -g->nodes[expo].num;
        int e = k >= 2 ? mk_num(g, nv_rat(-1, 1)) : mk_num(g, nv_rat(-1, 2));
        if (e < 0) return -1;
        int ak[2] = {base, e};
        alt = intern(g, AN_POW, -1, -1, nv_inexact(0.0), ak, 2);
        if (alt < 0) return -1;
        alt_pow = k >= 2 ? (int)k : 2;
    }
    int id = intern(g, AN_POW, -1, -1, nv_inexact(0.0), kids, 2);
    if (id >= 0 && sq >= 0) g->nodes[id].aux = sq;
    if (id >= 0 && alt >= 0) {
        g->nodes[id].alt = alt;
        g->nodes[id].alt_pow = alt_pow;
    }
    return id;
}

static const struct {
    const char *name;
    int arity;
} fn_table[AF_COUNT] = {
    {"sin", 1},  {"cos", 1},   {"tan", 1},   {"asin", 1},  {"acos", 1},
    {"atan", 1}, {"exp", 1},   {"log", 1},   {"atan2", 2}, {"fabs", 1},
    {"sign", 1}, {"fmin", 2},  {"fmax", 2},  {"ifpos", 3}, {"ifnonneg", 3},
    {"floor", 1}, {"ceil", 1}, {"signr", 1},
};

const char *aero_fn_name(aero_fn fn)
{
    return (int)fn >= 0 && fn < AF_COUNT ? fn_table[fn].name : "?";
}

int aero_fn_arity(aero_fn fn)
{
    return (int)fn >= 0 && fn < AF_COUNT ? fn_table[fn].arity : -1;
}

int aero_fn_lookup(const char *name)
{
    if (!name) return -1;
    if (!strcmp(name, "abs")) return AF_FABS;
    for (int i = 0; i < AF_COUNT; i++)
        if (!strcmp(name, fn_table[i].name)) return i;
    return -1;
}

static double fold_call(aero_fn fn, const double *a)
{
    switch (fn) {
    case AF_SIN: return sin(a[0]);
    case AF_COS: return cos(a[0]);
    case AF_TAN: return tan(a[0]);
    case AF_ASIN: return asin(a[0]);
    case AF_ACOS: return acos(a[0]);
    case AF_ATAN: return atan(a[0]);
    case AF_EXP: return exp(a[0]);
    case AF_LOG: return log(a[0]);
    case AF_ATAN2: return atan2(a[0], a[1]);
    case AF_FABS: return fabs(a[0]);
    case AF_SIGN: return (double)((a[0] > 0) - (a[0] < 0));
    case AF_FMIN: return fmin(a[0], a[1]);
    case AF_FMAX: return fmax(a[0], a[1]);
    case AF_IFPOS: return a[0] > 0 ? a[1] : a[2];
    case AF_IFNONNEG: return a[0] >= 0 ? a[1] : a[2];
    case AF_FLOOR: return floor(a[0]);
    case AF_CEIL: return ceil(a[0]);
    case AF_SIGNR: return a[0] >= 0 ? 1.0 : -1.0;
    default: return NAN;
    }
}

int aero_dag_call(aero_dag *g, aero_fn fn, int n, const int *args)
{
    if ((int)fn < 0 || fn >= AF_COUNT) return fail(g, "unknown function");
    if (n != fn_table[fn].arity) {
        snprintf(g->err, sizeof g->err, "%s takes %d argument(s), not %d",
                 fn_table[fn].name, fn_table[fn].arity, n);
        return -1;
    }
    int all_num = 1;
    for (int i = 0; i < n; i++) {
        if (args[i] < 0) return -1;
        if (!is_num(g, args[i])) all_num = 0;
    }
    if ((fn == AF_IFPOS || fn == AF_IFNONNEG) && is_num(g, args[0])) {
        double c = g->nodes[args[0]].v;
        return (fn == AF_IFPOS ? c > 0 : c >= 0) ? args[1] : args[2];
    }
    if (all_num) {
        double a[3] = {0, 0, 0};
        for (int i = 0; i < n; i++) a[i] = g->nodes[args[i]].v;
        double v = fold_call(fn, a);
        if (!isfinite(v)) {
            snprintf(g->err, sizeof g->err,
                     "%s of constant argument(s) is not a finite number", fn_table[fn].name);
            return -1;
        }
        return mk_num(g, nv_from_double(v));
    }
    return intern(g, AN_CALL, (int)fn, -1, nv_inexact(0.0), args, n);
}

/* A lookup is never folded, even at constant arguments (GiNaC folds those
 * when it can): the generated code calls it. */
int aero_dag_lookup(aero_dag *g, int table, int n, const int *args)
{
    if (table < 0 || n < 1 || n > AERO_TABLE_MAX_DIMS) return fail(g, "bad table lookup");
    for (int i = 0; i < n; i++)
        if (args[i] < 0) return -1;
    return intern(g, AN_LOOKUP, -1, table, nv_inexact(0.0), args, n);
}

int aero_dag_table_result(aero_dag *g, int lookup, int component)
{
    if (lookup < 0) return -1;
    if (g->nodes[lookup].kind != AN_LOOKUP || component < 0 ||
        component > g->nodes[lookup].nkids)
        return fail(g, "bad table lookup result");
    return intern(g, AN_TABV, component, -1, nv_inexact(0.0), &lookup, 1);
}

/* ---- from GiNaC ---------------------------------------------------------- */

enum { SYM_UNSEEN = -1, SYM_BUSY = -2, SYM_FAILED = -3 };

typedef struct builder {
    aero_dag *g;
    aero_model *m;
    aero_derived *dv;
    aero_diag *d;
    int *sym_node;   /* symbol id -> node, or SYM_* */
    int nsym;
    aero_loc loc;    /* where to report */
    const char *what; /* what is being converted, for messages */
} builder;

static void report(builder *b, const char *msg)
{
    aero_error(b->d, b->loc, "cannot generate C for %s: %s", b->what, msg);
}

static void report_ex(builder *b, gx_ex e, const char *why)
{
    char *txt = gx_to_text(b->m->gx, e);
    char msg[600];
    snprintf(msg, sizeof msg, "%s '%.400s'", why, txt ? txt : "?");
    free(txt);
    report(b, msg);
}

static int from_gx(builder *b, gx_ex e);

static int from_symbol(builder *b, gx_ex e)
{
    aero_model *m = b->m;
    int id = gx_symbol_id(m->gx, e);
    if (id < 0 || id >= b->nsym || id >= m->nsyms) {
        report_ex(b, e, "unknown symbol");
        return -1;
    }
    int *memo = &b->sym_node[id];
    if (*memo >= 0) return *memo;
    if (*memo == SYM_FAILED) return -1; /* already reported */
    if (*memo == SYM_BUSY) {
        report_ex(b, e, "definition refers to itself:");
        return -1;
    }
    aero_symref r = m->roles[id];
    int node = -1;
    switch (r.role) {
    case AERO_ROLE_STATE:
    case AERO_ROLE_XDOT:
    case AERO_ROLE_INPUT:
    case AERO_ROLE_PARAM: {
        aero_nkind k = r.role == AERO_ROLE_STATE   ? AN_X
                       : r.role == AERO_ROLE_XDOT  ? AN_XD
                       : r.role == AERO_ROLE_INPUT ? AN_U
                                                   : AN_P;
        node = aero_dag_leaf(b->g, k, r.index);
        if (node < 0) report(b, b->g->err);
        break;
    }
    case AERO_ROLE_DEF:
    case AERO_ROLE_DTEMP: {
        gx_ex body;
        aero_loc saved_loc = b->loc;
        const char *saved_what = b->what;
        char what[300];
        if (r.role == AERO_ROLE_DEF && r.index >= 0 && r.index < m->ndef) {
            body = m->defs[r.index].ex;
            b->loc = m->defs[r.index].var.loc;
            snprintf(what, sizeof what, "'%s'", m->defs[r.index].var.name);
            b->what = what;
        } else if (r.role == AERO_ROLE_DTEMP && b->dv && r.index >= 0 &&
                   r.index < b->dv->ntemp) {
            body = b->dv->dtemp_ex[r.index];
        } else {
            report_ex(b, e, "symbol with a bad index:");
            break;
        }
        *memo = SYM_BUSY;
        node = from_gx(b, body); /* reports its own failures */
        b->loc = saved_loc;
        b->what = saved_what;
        break;
    }
    default:
        report_ex(b, e, "symbol with an unknown role:");
        break;
    }
    *memo = node >= 0 ? node : SYM_FAILED;
    return node;
}

static int from_gx(builder *b, gx_ex e)
{
    gx_ctx *gx = b->m->gx;
    aero_dag *g = b->g;
    if (e < 0) {
        report(b, gx_last_error(gx, NULL, NULL));
        return -1;
    }
    gx_kind kind = gx_kind_of(gx, e);
    switch (kind) {
    case GX_NUMERIC: {
        double v;
        int is_int = 0;
        long ival = 0, num = 0, den = 0;
        if (gx_numeric(gx, e, &v, &is_int, &ival, &num, &den) != 0 || !isfinite(v)) {
            report_ex(b, e, "not a finite real number:");
            return -1;
        }
        int id = is_int ? aero_dag_rational(g, ival, 1)
                 : den > 0 ? aero_dag_rational(g, num, den)
                           : aero_dag_number(g, v);
        if (id < 0) report(b, g->err);
        return id;
    }
    case GX_SYMBOL:
        return from_symbol(b, e);
    case GX_ADD:
    case GX_MUL:
    case GX_POWER:
    case GX_FUNCTION: {
        int n = gx_nops(gx, e), fn = -1, id = -1;
        int table, partial, nargs, first;
        if (kind == GX_FUNCTION && gx_table_ref(gx, e, &table, &partial, &nargs, &first) == 0) {
            if (table >= b->m->ntable || b->m->tables[table].ndims != nargs) {
                report_ex(b, e, "a lookup of an unknown table:");
                return -1;
            }
            int args[AERO_TABLE_MAX_DIMS];
            for (int i = 0; i < nargs; i++) {
                args[i] = from_gx(b, gx_op(gx, e, first + i));
                if (args[i] < 0) return -1;
            }
            g->err[0] = '\0';
            id = aero_dag_table_result(g, aero_dag_lookup(g, table, nargs, args), partial + 1);
            if (id < 0) report(b, g->err[0] ? g->err : "internal error");
            return id;
        }
        if (kind == GX_FUNCTION) {
            const char *name = gx_func_name(gx, e);
            if (name && !strcmp(name, "sqrt") && n == 1) {
                fn = -2; /* sqrt(x) = x^(1/2) */
            } else {
                fn = aero_fn_lookup(name);
                if (fn < 0) {
                    report_ex(b, e, "unknown function in");
                    return -1;
                }
                if (n != fn_table[fn].arity) {
                    report_ex(b, e, "wrong number of arguments in");
                    return -1;
                }
            }
        }
        if (n < 0 || (kind == GX_POWER && n != 2)) {
            report_ex(b, e, "malformed expression");
            return -1;
        }
        int *ops = malloc((size_t)(n ? n : 1) * sizeof *ops);
        if (!ops) {
            report(b, "out of memory");
            return -1;
        }
        for (int i = 0; i < n; i++) {
            ops[i] = from_gx(b, gx_op(gx, e, i));
            if (ops[i] < 0) {
                free(ops);
                return -1;
            }
        }
        g->err[0] = '\0';
        if (kind == GX_ADD)
            id = aero_dag_add(g, n, ops);
        else if (kind == GX_MUL)
            id = aero_dag_mul(g, n, ops);
        else if (kind == GX_POWER)
            id = aero_dag_pow(g, ops[0], ops[1]);
        else if (fn == -2) {
            int half = aero_dag_rational(g, 1, 2);
            id = half < 0 ? -1 : aero_dag_pow(g, ops[0], half);
        } else
            id = aero_dag_call(g, (aero_fn)fn, n, ops);
        free(ops);
        if (id < 0) report(b, g->err[0] ? g->err : "internal error");
        return id;
    }
    case GX_OTHER:
    default:
        report_ex(b, e, "unsupported construct");
        return -1;
    }
}

static int convert_block(builder *b, const gx_ex *src, int *dst, int n, int rows,
                         const char *block)
{
    aero_model *m = b->m;
    char what[300];
    int errs = 0;
    for (int k = 0; k < n; k++) {
        int row = k % rows;
        if (block[0] == 'f') {
            b->loc = m->eqns[row].loc;
            snprintf(what, sizeof what, "%s of der(%s)", block,
                     m->states[m->eqns[row].state].name);
        } else {
            const aero_def *od = &m->defs[m->outputs[row]];
            b->loc = od->var.loc;
            snprintf(what, sizeof what, "%s of output %s", block, od->var.name);
        }
        b->what = what;
        dst[k] = from_gx(b, src[k]);
        if (dst[k] < 0) errs++;
    }
    return errs;
}

int aero_dag_build(aero_dag *g, aero_model *m, aero_derived *dv,
                   aero_dag_model *dm, aero_diag *d)
{
    memset(dm, 0, sizeof *dm);
    int nx = m->nx, nu = m->nu, ny = m->ny, errors0 = d->errors;
    dm->nx = nx;
    dm->nu = nu;
    dm->ny = ny;
    size_t total = (size_t)nx * (1 + 2 * (size_t)nx + (size_t)nu) +
                   (size_t)ny * (1 + 2 * (size_t)nx + (size_t)nu);
    int *all = malloc((total ? total : 1) * sizeof *all);
    builder b;
    memset(&b, 0, sizeof b);
    b.g = g;
    b.m = m;
    b.dv = dv;
    b.d = d;
    b.nsym = gx_symbol_count(m->gx);
    b.sym_node = malloc((size_t)(b.nsym > 0 ? b.nsym : 1) * sizeof *b.sym_node);
    if (!all || !b.sym_node) {
        free(all);
        free(b.sym_node);
        aero_error(d, (aero_loc){m->file, 0, 0}, "out of memory");
        return 1;
    }
    for (int i = 0; i < b.nsym; i++) b.sym_node[i] = SYM_UNSEEN;
    dm->f = all;
    dm->fx = dm->f + nx;
    dm->fxd = dm->fx + (size_t)nx * nx;
    dm->fu = dm->fxd + (size_t)nx * nx;
    dm->y = dm->fu + (size_t)nx * nu;
    dm->yx = dm->y + ny;
    dm->yxd = dm->yx + (size_t)ny * nx;
    dm->yu = dm->yxd + (size_t)ny * nx;

    convert_block(&b, dv->f, dm->f, nx, nx ? nx : 1, "f");
    convert_block(&b, dv->fx, dm->fx, nx * nx, nx ? nx : 1, "fx");
    convert_block(&b, dv->fxd, dm->fxd, nx * nx, nx ? nx : 1, "fxd");
    convert_block(&b, dv->fu, dm->fu, nx * nu, nx ? nx : 1, "fu");
    convert_block(&b, dv->y, dm->y, ny, ny ? ny : 1, "y");
    convert_block(&b, dv->yx, dm->yx, ny * nx, ny ? ny : 1, "yx");
    convert_block(&b, dv->yxd, dm->yxd, ny * nx, ny ? ny : 1, "yxd");
    convert_block(&b, dv->yu, dm->yu, ny * nu, ny ? ny : 1, "yu");

    /* Name the nodes that are defs, first def (in dependency order) wins. */
    dm->nlabel = g->n;
    dm->label = calloc((size_t)(g->n ? g->n : 1), sizeof *dm->label);
    if (!dm->label) {
        aero_error(d, (aero_loc){m->file, 0, 0}, "out of memory");
    } else {
        for (int k = 0; k < m->ndef; k++) {
            int id = gx_symbol_id(m->gx, m->defs[k].var.sym);
            if (id < 0 || id >= b.nsym) continue;
            int node = b.sym_node[id];
            const char *name = m->defs[k].var.name;
            /* A def kept as -S (sign normal form) is computed as S = -def. */
            if (node >= 0 && g->nodes[node].kind == AN_MUL && g->nodes[node].nkids == 2 &&
                g->nodes[aero_kids(g, node)[0]].kind == AN_NUM &&
                g->nodes[aero_kids(g, node)[0]].v == -1.0) {
                node = aero_kids(g, node)[1];
                if (dm->label[node]) continue;
                char *neg = malloc(strlen(name) + 2);
                char **no = realloc(dm->owned, (size_t)(dm->nowned + 1) * sizeof *no);
                if (no) dm->owned = no;
                if (!neg || !no) {
                    free(neg);
                    aero_error(d, (aero_loc){m->file, 0, 0}, "out of memory");
                    break;
                }
                neg[0] = '-';
                strcpy(neg + 1, name);
                dm->owned[dm->nowned++] = neg;
                name = neg;
            }
            if (node >= 0 && !AN_IS_LEAF(g->nodes[node].kind) && !dm->label[node])
                dm->label[node] = name;
        }
    }
    free(b.sym_node);
    return d->errors - errors0;
}

void aero_dag_model_free(aero_dag_model *dm)
{
    if (!dm) return;
    free(dm->f); /* one allocation holds every block */
    free(dm->label);
    for (int i = 0; i < dm->nowned; i++) free(dm->owned[i]);
    free(dm->owned);
    memset(dm, 0, sizeof *dm);
}
