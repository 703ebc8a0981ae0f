/* lower_pairs.c - the greedy product CSE of lowering: factor pairs shared by several products become temporaries. */
/* Products are first flattened (inline product factors opened up, product_items) so that parameter-only
 * groups such as S*(1/m) are seen across entries; the pair counts live in an open-addressing map and
 * the best pair in a lazy max-heap, so each hoist costs what it touches, not a rescan. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "core/lower_internal.h"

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
int aero_find_pairs(const aero_dag *g, const char *seen, char *hoist, aero_lowered *L,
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
