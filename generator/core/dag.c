/* dag.c - the expression DAG itself: hash-consed nodes, exact constants, canonical order, calls.
 *
 * Every node is interned: a node with the same kind and the same kids is the
 * same node, so equal subexpressions anywhere in the model are shared.
 * Operands of sums and products are sorted by a key computed from content
 * only - GiNaC's operand order follows memory addresses and changes from run
 * to run, and nothing that depends on it may reach the output. Sums, products
 * and powers are built in dag_normal.c; dag_build.c converts the model.
 */
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "core/dag_internal.h"

/* ---- numbers ------------------------------------------------------------- */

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

numval nv_inexact(double v)
{
    numval r;
    r.v = v == 0.0 ? 0.0 : v; /* -0.0 is 0.0: one node, one literal */
    r.num = 0;
    r.den = 0;
    return r;
}

numval nv_rat(long num, long den)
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
numval nv_from_double(double v)
{
    const double limit = 4503599627370496.0; /* 2^52: every half is exact */
    if (isfinite(v) && fabs(v) < limit) {
        if (v == floor(v)) return nv_rat((long)v, 1);
        if (2.0 * v == floor(2.0 * v)) return nv_rat((long)(2.0 * v), 2);
    }
    return nv_inexact(v);
}

numval nv_mul(numval a, numval b)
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

numval nv_add(numval a, numval b)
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

int nv_is(numval a, long k)
{
    return a.den > 0 ? (a.den == 1 && a.num == k) : a.v == (double)k;
}

numval dag_numval(const aero_dag *g, int id)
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

uint64_t dag_hash_step(uint64_t h, uint64_t v)
{
    return mix64(h ^ (v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2)));
}

static uint64_t double_bits(double v)
{
    uint64_t u;
    memcpy(&u, &v, sizeof u);
    return u;
}

int dag_fail(aero_dag *g, const char *msg)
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
    if (!t) return dag_fail(g, "out of memory");
    free(g->table);
    g->table = t;
    g->tcap = ncap;
    for (size_t i = 0; i < ncap; i++) t[i] = -1;
    for (int id = 0; id < g->n; id++) table_insert(g, id);
    return 0;
}

int dag_intern(aero_dag *g, int kind, int fn, int leaf, numval nv,
               const int *kids, int nkids)
{
    uint64_t h = dag_hash_step(0x243f6a8885a308d3ULL, (uint64_t)kind);
    h = dag_hash_step(h, (uint64_t)(fn + 1));
    h = dag_hash_step(h, (uint64_t)(leaf + 1));
    if (kind == AN_NUM) {
        h = dag_hash_step(h, double_bits(nv.v));
        h = dag_hash_step(h, (uint64_t)nv.num);
        h = dag_hash_step(h, (uint64_t)nv.den);
    }
    for (int i = 0; i < nkids; i++) h = dag_hash_step(h, g->nodes[kids[i]].hash);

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
        if (!nn) return dag_fail(g, "out of memory");
        g->nodes = nn;
        g->cap = ncap;
    }
    if (g->nkids + (size_t)nkids > g->kcap) {
        size_t ncap = g->kcap ? g->kcap * 2 : 4096;
        while (ncap < g->nkids + (size_t)nkids) ncap *= 2;
        int *nk = realloc(g->kids, ncap * sizeof *nk);
        if (!nk) return dag_fail(g, "out of memory");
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

/* The order of two nodes by their own content, or 0 when only their kids
 * can tell (same kind, fn and leaf; numbers and leaves always decide). */
static int compare_head(const aero_dag *g, int a, int b, int *decided)
{
    const aero_node *x = &g->nodes[a], *y = &g->nodes[b];
    *decided = 1;
    if (x->kind != y->kind) return x->kind < y->kind ? -1 : 1;
    if (x->kind == AN_NUM) {
        if (x->v != y->v) return x->v < y->v ? -1 : 1;
        if (x->den != y->den) return x->den < y->den ? -1 : 1;
        return x->num < y->num ? -1 : x->num > y->num;
    }
    if (AN_IS_LEAF(x->kind)) return x->leaf < y->leaf ? -1 : x->leaf > y->leaf;
    if (x->fn != y->fn) return x->fn < y->fn ? -1 : 1;
    if (x->leaf != y->leaf) return x->leaf < y->leaf ? -1 : 1; /* lookups: the table */
    *decided = 0;
    return 0;
}

/* Lexicographic on the (sorted) kids, then shorter first: readable (x[0]
 * before x[1], p-terms before x-terms) and, the kids being canonical nodes, a
 * total order. Equal kids are the same node and cost nothing, so a comparison
 * follows one path down the DAG - as deep as the DAG, which the model
 * controls, so the path is an explicit stack (on the C stack while short). */
typedef struct cmp_frame {
    int a, b, i;
} cmp_frame;

int aero_dag_compare(const aero_dag *g, int a, int b)
{
    cmp_frame local[64], *st = local, *heap = NULL;
    int sp = 0, cap = 64, result = 0, decided;
    if (a == b) return 0;
    result = compare_head(g, a, b, &decided);
    if (decided) return result;
    st[sp++] = (cmp_frame){a, b, 0};
    while (sp) {
        cmp_frame *f = &st[sp - 1];
        const aero_node *x = &g->nodes[f->a], *y = &g->nodes[f->b];
        int n = x->nkids < y->nkids ? x->nkids : y->nkids;
        /* skip the equal kids (the same node) */
        const int *xk = aero_kids(g, f->a), *yk = aero_kids(g, f->b);
        while (f->i < n && xk[f->i] == yk[f->i]) f->i++;
        if (f->i == n) {
            result = x->nkids < y->nkids ? -1 : x->nkids > y->nkids;
            if (result) break;
            sp--; /* equal content: cannot happen for distinct interned nodes */
            if (sp) st[sp - 1].i++;
            continue;
        }
        int ka = xk[f->i], kb = yk[f->i];
        result = compare_head(g, ka, kb, &decided);
        if (decided) {
            if (result) break;
            f->i++;
            continue;
        }
        if (sp == cap) {
            cmp_frame *nst = malloc((size_t)cap * 2 * sizeof *nst);
            if (!nst) abort(); /* a total order has no failure value */
            memcpy(nst, st, (size_t)sp * sizeof *nst);
            free(heap);
            st = heap = nst;
            cap *= 2;
        }
        st[sp++] = (cmp_frame){ka, kb, 0};
    }
    free(heap);
    return result;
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

int dag_mk_num(aero_dag *g, numval nv)
{
    if (!isfinite(nv.v)) return dag_fail(g, "a constant is not a finite number");
    return dag_intern(g, AN_NUM, -1, -1, nv, NULL, 0);
}

int aero_dag_number(aero_dag *g, double v)
{
    return dag_mk_num(g, nv_from_double(v));
}

int aero_dag_rational(aero_dag *g, long num, long den)
{
    if (den == 0) return dag_fail(g, "division by zero in a constant");
    return dag_mk_num(g, nv_rat(num, den));
}

int aero_dag_leaf(aero_dag *g, aero_nkind kind, int index)
{
    if (!AN_IS_LEAF(kind) || kind == AN_NUM || index < 0)
        return dag_fail(g, "bad leaf");
    return dag_intern(g, kind, -1, index, nv_inexact(0.0), NULL, 0);
}

int dag_is_num(const aero_dag *g, int id)
{
    return g->nodes[id].kind == AN_NUM;
}

/* Sorted, interned compound node from a scratch list (ids may be reordered). */
int dag_intern_sorted(aero_dag *g, int kind, int *ids, int n)
{
    int *tmp = malloc((size_t)(n ? n : 1) * sizeof *tmp);
    if (!tmp) return dag_fail(g, "out of memory");
    sort_nodes(g, ids, tmp, n);
    free(tmp);
    return dag_intern(g, kind, -1, -1, nv_inexact(0.0), ids, n);
}

/* ---- calls and lookups --------------------------------------------------- */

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
    if ((int)fn < 0 || fn >= AF_COUNT) return dag_fail(g, "unknown function");
    if (n != fn_table[fn].arity) {
        snprintf(g->err, sizeof g->err, "%s takes %d argument(s), not %d",
                 fn_table[fn].name, fn_table[fn].arity, n);
        return -1;
    }
    int all_num = 1;
    for (int i = 0; i < n; i++) {
        if (args[i] < 0) return -1;
        if (!dag_is_num(g, args[i])) all_num = 0;
    }
    if ((fn == AF_IFPOS || fn == AF_IFNONNEG) && dag_is_num(g, args[0])) {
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
        return dag_mk_num(g, nv_from_double(v));
    }
    return dag_intern(g, AN_CALL, (int)fn, -1, nv_inexact(0.0), args, n);
}

/* A lookup is never folded, even at constant arguments (GiNaC folds those
 * when it can): the generated code calls it. */
int aero_dag_lookup(aero_dag *g, int table, int n, const int *args)
{
    if (table < 0 || n < 1 || n > AERO_TABLE_MAX_DIMS) return dag_fail(g, "bad table lookup");
    for (int i = 0; i < n; i++)
        if (args[i] < 0) return -1;
    return dag_intern(g, AN_LOOKUP, -1, table, nv_inexact(0.0), args, n);
}

int aero_dag_table_result(aero_dag *g, int lookup, int component)
{
    if (lookup < 0) return -1;
    if (g->nodes[lookup].kind != AN_LOOKUP || component < 0 ||
        component > g->nodes[lookup].nkids)
        return dag_fail(g, "bad table lookup result");
    return dag_intern(g, AN_TABV, component, -1, nv_inexact(0.0), &lookup, 1);
}
