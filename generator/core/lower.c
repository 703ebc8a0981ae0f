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
 * needs (post-order, kids in canonical order); structural zeros are written
 * last. Nothing here depends on node ids or addresses, only on content.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "core/dag.h"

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

/* ---- shared pairs of factors --------------------------------------------- */

/* Counts of unordered pairs of item codes (open addressing). */
typedef struct pairmap {
    uint64_t *key;
    int *count;
    size_t cap, used;
} pairmap;

static uint64_t pair_key(int a, int b)
{
    if (a > b) {
        int t = a;
        a = b;
        b = t;
    }
    return ((uint64_t)(uint32_t)a << 32) | (uint32_t)b;
}

static int pm_add(pairmap *m, int a, int b, int delta)
{
    if ((m->used + 1) * 2 > m->cap) {
        size_t ncap = m->cap ? 2 * m->cap : 1024;
        uint64_t *nk = malloc(ncap * sizeof *nk);
        int *nc = malloc(ncap * sizeof *nc);
        if (!nk || !nc) {
            free(nk);
            free(nc);
            return -1;
        }
        for (size_t i = 0; i < ncap; i++) nc[i] = -1; /* -1: empty */
        for (size_t i = 0; i < m->cap; i++) {
            if (m->count[i] < 0) continue;
            size_t j = (size_t)(m->key[i] * 0x9e3779b97f4a7c15ULL >> 20) & (ncap - 1);
            while (nc[j] >= 0) j = (j + 1) & (ncap - 1);
            nk[j] = m->key[i];
            nc[j] = m->count[i];
        }
        free(m->key);
        free(m->count);
        m->key = nk;
        m->count = nc;
        m->cap = ncap;
    }
    uint64_t k = pair_key(a, b);
    size_t j = (size_t)(k * 0x9e3779b97f4a7c15ULL >> 20) & (m->cap - 1);
    while (m->count[j] >= 0 && m->key[j] != k) j = (j + 1) & (m->cap - 1);
    if (m->count[j] < 0) {
        m->key[j] = k;
        m->count[j] = 0;
        m->used++;
    }
    m->count[j] += delta;
    return 0;
}

/* Items in print order, by content only: coefficients (by value), then
 * pairs (by creation, itself content-determined), then nodes. */
static int item_cmp(const aero_dag *g, const aero_lowered *L, int a, int b)
{
    int ca = a >= AERO_ITEM_COEF ? 0 : a < 0 ? 1 : 2;
    int cb = b >= AERO_ITEM_COEF ? 0 : b < 0 ? 1 : 2;
    if (ca != cb) return ca < cb ? -1 : 1;
    if (ca == 0) {
        double x = L->coef[a - AERO_ITEM_COEF], y = L->coef[b - AERO_ITEM_COEF];
        return x < y ? -1 : x > y;
    }
    if (ca == 1) return a > b ? -1 : a < b; /* -1 - k: earlier pairs first */
    return aero_dag_compare(g, a, b);
}

static int has_item(const int *it, int n, int x)
{
    for (int i = 0; i < n; i++)
        if (it[i] == x) return 1;
    return 0;
}

/* Current count of a pair, 0 when it was never counted. */
static int pm_get(const pairmap *m, int a, int b)
{
    if (!m->cap) return 0;
    uint64_t k = pair_key(a, b);
    size_t j = (size_t)(k * 0x9e3779b97f4a7c15ULL >> 20) & (m->cap - 1);
    while (m->count[j] >= 0 && m->key[j] != k) j = (j + 1) & (m->cap - 1);
    return m->count[j] < 0 ? 0 : m->count[j];
}

/* A pair with the count it had when pushed; lo/hi in item order. */
typedef struct cand {
    int count, lo, hi;
} cand;

/* State of the greedy pair search. Picking the best pair by rescanning every
 * count, and regrouping by rescanning every product, made the search
 * quadratic in the number of pairs hoisted; instead counts go into a lazy
 * max-heap (an entry is valid while its count is the pair's current count,
 * and every change of a count pushes the new one), and occ lists, per item,
 * the products that had it (ascending, stale entries dropped when read). */
typedef struct pairwork {
    const aero_dag *g;
    aero_lowered *L;
    pairmap pm;
    cand *heap;
    size_t nheap, capheap;
    int *occ, *ostart, *olen; /* olen/ostart indexed by item_slot() */
    size_t nocc;
} pairwork;

/* Same order as the old full scan: higher count, then lo, then hi. */
static int cand_better(const pairwork *w, const cand *x, const cand *y)
{
    if (x->count != y->count) return x->count > y->count;
    int c = item_cmp(w->g, w->L, x->lo, y->lo);
    return c < 0 || (c == 0 && item_cmp(w->g, w->L, x->hi, y->hi) < 0);
}

static int heap_push(pairwork *w, int count, int a, int b)
{
    if (w->nheap == w->capheap) {
        size_t ncap = w->capheap ? 2 * w->capheap : 1024;
        cand *nh = realloc(w->heap, ncap * sizeof *nh);
        if (!nh) return -1;
        w->heap = nh;
        w->capheap = ncap;
    }
    if (a > b) {
        int t = a;
        a = b;
        b = t;
    }
    cand c = {count, a, b};
    if (item_cmp(w->g, w->L, a, b) > 0) {
        c.lo = b;
        c.hi = a;
    }
    size_t i = w->nheap++;
    while (i > 0 && cand_better(w, &c, &w->heap[(i - 1) / 2])) {
        w->heap[i] = w->heap[(i - 1) / 2];
        i = (i - 1) / 2;
    }
    w->heap[i] = c;
    return 0;
}

static void heap_pop(pairwork *w)
{
    cand c = w->heap[--w->nheap];
    size_t i = 0, n = w->nheap;
    for (;;) {
        size_t l = 2 * i + 1, b = l;
        if (l >= n) break;
        if (l + 1 < n && cand_better(w, &w->heap[l + 1], &w->heap[l])) b = l + 1;
        if (!cand_better(w, &w->heap[b], &c)) break;
        w->heap[i] = w->heap[b];
        i = b;
    }
    if (n) w->heap[i] = c;
}

/* The best pair occurring twice or more, or 0 when there is none. */
static int best_pair(pairwork *w, cand *best)
{
    while (w->nheap) {
        if (pm_get(&w->pm, w->heap[0].lo, w->heap[0].hi) == w->heap[0].count) {
            *best = w->heap[0];
            return 1;
        }
        heap_pop(w);
    }
    return 0;
}

/* Count changes go through here so that the heap sees every new count. */
static int bump(pairwork *w, int a, int b, int delta)
{
    if (pm_add(&w->pm, a, b, delta) < 0) return -1;
    int c = pm_get(&w->pm, a, b);
    return c >= 2 ? heap_push(w, c, a, b) : 0;
}

static int item_slot(const aero_dag *g, int x)
{
    return x >= AERO_ITEM_COEF ? g->n + (x - AERO_ITEM_COEF) : x < 0 ? 2 * g->n + (-1 - x) : x;
}

/* Product v has both blo and bhi: they become the pair code. */
static int regroup(pairwork *w, int v, int blo, int bhi, int code)
{
    aero_lowered *L = w->L;
    int m = L->nitems[v];
    int *it = L->items + L->items_of[v];
    int n = 0;
    for (int i = 0; i < m; i++) {
        if (it[i] == blo || it[i] == bhi) continue;
        if (bump(w, blo, it[i], -1) < 0 || bump(w, bhi, it[i], -1) < 0 ||
            bump(w, code, it[i], 1) < 0)
            return -1;
        it[n++] = it[i];
    }
    if (bump(w, blo, bhi, -1) < 0) return -1;
    /* insert the pair in order */
    int pos = n;
    while (pos > 0 && item_cmp(w->g, L, it[pos - 1], code) > 0) {
        it[pos] = it[pos - 1];
        pos--;
    }
    it[pos] = code;
    L->nitems[v] = n + 1;
    w->occ[w->nocc++] = v;
    w->olen[item_slot(w->g, code)]++;
    return 0;
}

/* Hoists the pair blo*bhi: regroups the products that have both, read from
 * the shorter occ list of the two, in ascending order as the old scan did
 * (so the counts change in the same sequence). */
static int hoist_pair(pairwork *w, int blo, int bhi)
{
    aero_lowered *L = w->L;
    int k = L->npair++, code = -1 - k;
    L->pair[k].temp = -1;
    L->pair[k].a = blo;
    L->pair[k].b = bhi;
    L->pair[k].exact = -1;
    int sa = item_slot(w->g, blo), sb = item_slot(w->g, bhi);
    int s = w->olen[sa] <= w->olen[sb] ? sa : sb;
    int mine = s == sa ? blo : bhi, other = s == sa ? bhi : blo;
    int sc = item_slot(w->g, code), keep = 0;
    w->ostart[sc] = (int)w->nocc;
    w->olen[sc] = 0;
    int *list = w->occ + w->ostart[s];
    for (int e = 0; e < w->olen[s]; e++) {
        int v = list[e], m = L->nitems[v];
        const int *it = L->items + L->items_of[v];
        if (!has_item(it, m, mine)) continue; /* stale: regrouped before */
        if (!has_item(it, m, other)) {
            list[keep++] = v;
            continue;
        }
        if (regroup(w, v, blo, bhi, code) < 0) return -1;
    }
    w->olen[s] = keep;
    return 0;
}

/* occ lists of the products' initial items (each product once per item). */
static int build_occ(pairwork *w, const int *prod, int nprod, size_t total)
{
    const aero_lowered *L = w->L;
    size_t nslot = 2 * (size_t)w->g->n + total;
    w->occ = malloc(2 * total * sizeof *w->occ);
    w->ostart = calloc(nslot, sizeof *w->ostart);
    w->olen = calloc(nslot, sizeof *w->olen);
    if (!w->occ || !w->ostart || !w->olen) return -1;
    for (int pass = 0; pass < 2; pass++) {
        if (pass) {
            for (size_t s = 0; s < nslot; s++) {
                w->ostart[s] = (int)w->nocc;
                w->nocc += (size_t)w->olen[s];
                w->olen[s] = 0;
            }
        }
        for (int q = 0; q < nprod; q++) {
            int v = prod[q];
            const int *it = L->items + L->items_of[v];
            for (int i = 0; i < L->nitems[v]; i++) {
                if (has_item(it, i, it[i])) continue; /* repeated factor */
                int s = item_slot(w->g, it[i]);
                if (pass) w->occ[w->ostart[s] + w->olen[s]] = v;
                w->olen[s]++;
            }
        }
    }
    return 0;
}

/* The item code of coefficient c (one code per value). */
static int coef_item(aero_lowered *L, int *ncoef, double c)
{
    int j = 0;
    while (j < *ncoef && L->coef[j] != c) j++;
    if (j == *ncoef) L->coef[(*ncoef)++] = c;
    return AERO_ITEM_COEF + j;
}

/* The numerator factors of product v as items (its |coefficient| as a
 * coefficient item); returns how many. */
static int factor_items(const aero_dag *g, aero_lowered *L, int v, int *out, int *ncoef)
{
    int k = aero_mul_factors(g, v, L->temp_of, out);
    for (int i = 0; i < k; i++)
        if (out[i] == -1) out[i] = coef_item(L, ncoef, fabs(g->nodes[aero_kids(g, v)[0]].v));
    return k;
}

/* A product printed inline as a plain run of factors - not a temporary, no
 * denominator, no sign of its own - so that the product using it may print
 * its factors among its own: (S*X)*(1/m) as S*X*(1/m), where S*(1/m) can
 * then be shared with the other entries that divide by m. */
static int absorbable(const aero_dag *g, const aero_lowered *L, int k)
{
    const aero_node *nd = &g->nodes[k];
    if (nd->kind != AN_MUL || L->temp_of[k] >= 0) return 0;
    const int *kk = aero_kids(g, k);
    if (g->nodes[kk[0]].kind == AN_NUM && g->nodes[kk[0]].v < 0) return 0;
    for (int i = 0; i < nd->nkids; i++)
        if (aero_is_denominator(g, kk[i], L->temp_of)) return 0;
    return 1;
}

/* Items of product v in item order: its factors, each inline product factor
 * replaced by that product's own factors (transitively) unless that would
 * repeat an item; those products are marked absorbed (their one use is
 * here, so they are never printed alone). scratch: room for any node's
 * kids. Returns how many items (at most the kids of v and of the absorbed). */
static int product_items(const aero_dag *g, aero_lowered *L, int v, int *it, int *ncoef,
                         char *absorbed, int *scratch)
{
    int k = factor_items(g, L, v, it, ncoef);
    for (int i = 0; i < k;) {
        int x = it[i], ok = x >= 0 && x < AERO_ITEM_COEF && !absorbed[x] &&
                            L->items_of[x] < 0 && absorbable(g, L, x);
        int m = ok ? factor_items(g, L, x, scratch, ncoef) : 0;
        for (int a = 0; a < m && ok; a++)
            for (int b = 0; b < k && ok; b++)
                if (b != i && it[b] == scratch[a]) ok = 0;
        for (int a = 0; a < m && ok; a++)
            for (int b = a + 1; b < m && ok; b++)
                if (scratch[a] == scratch[b]) ok = 0;
        if (!ok) {
            i++;
            continue;
        }
        absorbed[x] = 1;
        it[i] = scratch[0];
        for (int a = 1; a < m; a++) it[k++] = scratch[a];
    }
    for (int i = 1; i < k; i++) { /* insertion sort: short lists */
        int x = it[i], j = i;
        while (j > 0 && item_cmp(g, L, it[j - 1], x) > 0) {
            it[j] = it[j - 1];
            j--;
        }
        it[j] = x;
    }
    return k;
}

/* Greedy product CSE: while two items occur together in two or more of the
 * function's products, the most frequent such pair (ties broken by content)
 * becomes a temporary and replaces the two in every product that has both.
 * Leading runs like 0.5*b*... and scattered ones like (u/V)*(1/V^2) alike. */
static int find_pairs(const aero_dag *g, const char *seen, char *hoist, aero_lowered *L,
                      int *nflat)
{
    int n = g->n, rc = -1, nprod = 0, ncoef = 0;
    size_t nitem = 0;
    pairwork w;
    memset(&w, 0, sizeof w);
    w.g = g;
    w.L = L;
    size_t nn = n > 0 ? (size_t)n : 1, total = 1;
    int *prod = malloc(nn * sizeof *prod);
    char *absorbed = calloc(nn, 1);
    int *scratch = malloc((nn + 1) * sizeof *scratch);
    L->items_of = malloc(nn * sizeof *L->items_of);
    L->nitems = calloc(nn, sizeof *L->nitems);
    for (int v = 0; v < n; v++)
        if (seen[v] && g->nodes[v].kind == AN_MUL) total += (size_t)g->nodes[v].nkids;
    L->items = malloc(total * sizeof *L->items);
    L->coef = malloc(nn * sizeof *L->coef);
    L->pair = malloc(total * sizeof *L->pair);
    if (!prod || !absorbed || !scratch || !L->items_of || !L->nitems || !L->items || !L->coef ||
        !L->pair)
        goto out;

    for (int v = 0; v < n; v++) L->items_of[v] = -1;
    /* Parents before kids (a kid's id is smaller), so that a product takes
     * in its inline product factors before they would be listed alone. */
    for (int v = n - 1; v >= 0; v--) {
        if (!seen[v] || g->nodes[v].kind != AN_MUL || absorbed[v]) continue;
        int *it = L->items + nitem;
        int k = product_items(g, L, v, it, &ncoef, absorbed, scratch);
        L->items_of[v] = (int)nitem;
        L->nitems[v] = nflat[v] = k;
        nitem += (size_t)k;
    }
    for (int v = 0; v < n; v++) {
        if (L->items_of[v] < 0) continue;
        const int *it = L->items + L->items_of[v];
        int k = L->nitems[v];
        prod[nprod++] = v;
        for (int i = 0; i < k; i++)
            for (int j = i + 1; j < k; j++)
                if (pm_add(&w.pm, it[i], it[j], 1) < 0) goto out;
    }
    if (build_occ(&w, prod, nprod, total) < 0) goto out;
    for (size_t i = 0; i < w.pm.cap; i++) {
        if (w.pm.count[i] < 2) continue;
        int a = (int)(int32_t)(uint32_t)(w.pm.key[i] >> 32), b = (int)(int32_t)(uint32_t)w.pm.key[i];
        if (heap_push(&w, w.pm.count[i], a, b) < 0) goto out;
    }

    cand best;
    while (best_pair(&w, &best))
        if (hoist_pair(&w, best.lo, best.hi) < 0) goto out;

    /* A product that is one pair and nothing else: if positive and hoisted
     * the pair is its temporary (the product computes it); if negative it is
     * -tK, free where it is used, so not hoisted. */
    for (int q = 0; q < nprod; q++) {
        int v = prod[q];
        int *it = L->items + L->items_of[v];
        if (L->nitems[v] != 1 || it[0] >= 0) continue;
        const aero_node *nd = &g->nodes[v];
        const int *kk = aero_kids(g, v);
        int has_den = 0;
        for (int i = 0; i < nd->nkids; i++)
            if (aero_is_denominator(g, kk[i], L->temp_of)) has_den = 1;
        if (has_den) continue;
        aero_pair *px = &L->pair[-1 - it[0]];
        if (g->nodes[kk[0]].kind == AN_NUM && g->nodes[kk[0]].v < 0) {
            hoist[v] = 0;
            L->temp_of[v] = -1;
        } else if (hoist[v] && px->exact < 0) {
            px->exact = v;
            it[0] = px->a; /* room for two: it had at least two factors */
            it[1] = px->b;
            L->nitems[v] = 2;
        }
    }
    rc = 0;
out:
    free(prod);
    free(absorbed);
    free(scratch);
    free(w.pm.key);
    free(w.pm.count);
    free(w.heap);
    free(w.occ);
    free(w.ostart);
    free(w.olen);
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
        if (hoist[v]) L->temp_of[v] = 0; /* numbered when emitted */
    }

    /* Nesting: no printed expression may be deeper than AERO_INLINE_DEPTH_MAX. */
    limit_depth(g, seen, hoist, L->temp_of, tree);

    /* 2. Shared pairs of factors (needs to know which nodes are
     * temporaries: a hoisted power is a factor, not a denominator). pnode:
     * a hoisted product -> the pair it is the value of. */
    if (find_pairs(g, seen, hoist, L, nflat) < 0) goto out;
    for (int v = 0; v < n; v++) pnode[v] = -1;
    for (int i = 0; i < L->npair; i++)
        if (L->pair[i].exact >= 0) pnode[L->pair[i].exact] = i;
    pst = malloc(((size_t)L->npair + 1) * sizeof *pst);
    if (!pst) goto out;

    /* 3. Statements in output order; the zero writes come last. */
    memset(seen, 0, (size_t)n);
    for (int pass = 0; pass < 2; pass++) {
        for (int o = 0; o < nout; o++) {
            int root = outs[o].node;
            if (is_zero_number(g, root) != pass) continue;
            if (!seen[root]) {
                int sp = 0;
                stack[sp].node = root;
                stack[sp++].next = 0;
                seen[root] = 1;
                while (sp) {
                    frame *f = &stack[sp - 1];
                    const aero_node *nd = &g->nodes[f->node];
                    /* kids, then the shared sqrt, then the power's
                     * alternative base when it is used */
                    int alt = aero_uses_alt(g, f->node, L->temp_of) ? nd->alt : -1;
                    int extra = (nd->aux >= 0) + (alt >= 0);
                    if (f->next < nd->nkids + extra) {
                        int kid = f->next < nd->nkids ? aero_kids(g, f->node)[f->next]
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
                    order[norder++] = w;
                    emit_items(L, hoist, pst, w);
                    emit_temp(L, hoist, pnode, pst, w);
                }
            }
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
