/* cprint.c - prints DAG nodes and assignment lists as C99.
 *
 * Table-driven and conservative: integer powers become products (x*x,
 * (x*x)*(x*x)), half-integer powers sqrt, negative ones a division; numbers
 * are exact double literals; anything it cannot print correctly is refused.
 * Parentheses follow the DAG's structure, so the C evaluates exactly the
 * operations of the DAG in the printed order; sums print their positive terms
 * first. Which powers print without pow(), which factors form the denominator
 * and what each node costs are core/shape.c's rules, which lowering counts by.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "back/back.h"

/* ---- numbers ------------------------------------------------------------- */

int aero_format_double(char *out, size_t outsz, double v)
{
    if (!isfinite(v) || outsz < 32) return -1;
    if (v == 0.0) v = 0.0;
    /* The one-digit integers (every zero of a dense Jacobian among them) without the
     * snprintf/strtod round trip below, which gives the same text: "%.1g" is the digit. */
    if (fabs(v) <= 9.0 && v == (double)(int)v) {
        int d = (int)v, at = 0;
        if (d < 0) out[at++] = '-';
        out[at++] = (char)('0' + (d < 0 ? -d : d));
        memcpy(out + at, ".0", 3);
        return 0;
    }
    char tmp[40];
    for (int prec = 1; prec <= 17; prec++) {
        snprintf(tmp, sizeof tmp, "%.*g", prec, v);
        if (strtod(tmp, NULL) == v) break;
    }
    /* A double literal needs a '.' or an exponent. */
    if (!strpbrk(tmp, ".eE"))
        snprintf(out, outsz, "%s.0", tmp);
    else
        snprintf(out, outsz, "%s", tmp);
    return 0;
}

/* n in decimal (what "%d" prints) into out (room for 12); returns its length. */
static size_t int_text(char *out, int n)
{
    char rev[12];
    size_t len = 0, at = 0;
    unsigned long mag = n < 0 ? 0UL - (unsigned long)n : (unsigned long)n;
    do {
        rev[len++] = (char)('0' + mag % 10);
        mag /= 10;
    } while (mag);
    if (n < 0) out[at++] = '-';
    while (len) out[at++] = rev[--len];
    return at;
}

/* prefix, then n in decimal, then suffix: what "%s%d%s" prints, without printf (every
 * statement and leaf prints one; a dense Jacobian has n^2 statements). */
static void put_indexed(aero_buf *b, const char *prefix, int n, const char *suffix)
{
    char digits[16];
    size_t len = int_text(digits, n);
    aero_buf_puts(b, prefix);
    aero_buf_putn(b, digits, len);
    aero_buf_puts(b, suffix);
}

/* "    ARRAY[i] = LITERAL" for an output that is a finite constant, in one write (a dense
 * Jacobian's zeros are most of the statements); 0, or -1 when the general path must print it
 * (a long array name, a constant that is not finite). The text is the general path's. */
static int put_constant_output(aero_buf *b, const aero_output *out, double v)
{
    char line[128], lit[40];
    size_t alen = strlen(out->array);
    if (alen > 32 || aero_format_double(lit, sizeof lit, v) < 0) return -1;
    size_t at = 0, llen = strlen(lit);
    memcpy(line, "    ", 4);
    at += 4;
    memcpy(line + at, out->array, alen);
    at += alen;
    line[at++] = '[';
    at += int_text(line + at, out->index);
    memcpy(line + at, "] = ", 4);
    at += 4;
    memcpy(line + at, lit, llen);
    aero_buf_putn(b, line, at + llen);
    return 0;
}

/* ---- precedence ---------------------------------------------------------- */

enum { P_ADD = 1, P_MUL = 2, P_UNARY = 3, P_ATOM = 4 };

/* ---- printing ------------------------------------------------------------ */

typedef struct pctx {
    aero_buf *b;
    const aero_dag *g;
    const int *temp_of;
    const aero_lowered *L; /* regrouped products and pairs, or NULL */
    char *err;
    size_t errsz;
    int failed;
    int depth;             /* print_node calls under way */
} pctx;

/* print_node recurses once per level of an inline expression; lowering keeps
 * those at most AERO_INLINE_DEPTH_MAX deep (a few calls per level), so this
 * guard only stops a caller that passes no such lowering (aero_print_expr). */
enum { PRINT_DEPTH_MAX = 8 * AERO_INLINE_DEPTH_MAX };

static void refuse(pctx *c, const char *msg)
{
    if (!c->failed && c->err && c->errsz) snprintf(c->err, c->errsz, "%s", msg);
    c->failed = 1;
}

static int is_negative_term(const pctx *c, int n)
{
    const aero_node *nd = &c->g->nodes[n];
    if (aero_is_temp(c->temp_of, n)) return 0;
    if (nd->kind == AN_NUM) return nd->v < 0;
    if (nd->kind == AN_MUL) {
        int k0 = aero_kids(c->g, n)[0];
        return c->g->nodes[k0].kind == AN_NUM && c->g->nodes[k0].v < 0;
    }
    return 0;
}

/* For a product with a coefficient: its first factor that is a sum
 * printed inline, which can absorb the product's sign (b - a rather than
 * -(a - b)); else -1. (A factor in a shared pair is used twice, so it is a
 * temporary, never an inline sum.) */
static int sign_sum(const pctx *c, int n)
{
    const aero_dag *g = c->g;
    const aero_node *nd = &g->nodes[n];
    const int *k = aero_kids(g, n);
    if (nd->kind != AN_MUL) return -1;
    if (c->L && c->L->items_of && c->L->items_of[n] >= 0) {
        const int *it = c->L->items + c->L->items_of[n];
        for (int i = 0; i < c->L->nitems[n]; i++)
            if (it[i] >= 0 && it[i] < AERO_ITEM_COEF && g->nodes[it[i]].kind == AN_ADD &&
                !aero_is_temp(c->temp_of, it[i]))
                return it[i];
        return -1;
    }
    for (int i = g->nodes[k[0]].kind == AN_NUM; i < nd->nkids; i++)
        if (g->nodes[k[i]].kind == AN_ADD && !aero_is_temp(c->temp_of, k[i])) return k[i];
    return -1;
}

/* For +-1 times a product P without a coefficient, printed inline: P (the
 * sign then goes into P, where a sum may absorb it); else -1. */
static int sign_product(const pctx *c, int n)
{
    const aero_dag *g = c->g;
    const aero_node *nd = &g->nodes[n];
    const int *k = aero_kids(g, n);
    if (nd->kind != AN_MUL || nd->nkids != 2 || g->nodes[k[0]].kind != AN_NUM ||
        fabs(g->nodes[k[0]].v) != 1.0 || g->nodes[k[1]].kind != AN_MUL ||
        aero_is_temp(c->temp_of, k[1]) || g->nodes[aero_kids(g, k[1])[0]].kind == AN_NUM)
        return -1;
    if (c->L && c->L->items_of && c->L->items_of[n] >= 0) return -1;
    return k[1];
}

/* Precedence of what print_node writes for n (negated: its absolute value,
 * for terms that a sum subtracts). */
static int prec_of(const pctx *c, int n, int root, int negated)
{
    const aero_dag *g = c->g;
    const aero_node *nd = &g->nodes[n];
    long num = 0, den = 1;
    if (!root && aero_is_temp(c->temp_of, n)) return P_ATOM;
    switch (nd->kind) {
    case AN_NUM:
        return (negated ? -nd->v : nd->v) < 0 ? P_UNARY : P_ATOM;
    case AN_ADD:
        return P_ADD;
    case AN_MUL: {
        int k0 = aero_kids(g, n)[0];
        double cf = g->nodes[k0].kind == AN_NUM ? g->nodes[k0].v : 1.0;
        if (negated) cf = -cf;
        int inner = sign_product(c, n);
        if (inner >= 0) return prec_of(c, inner, 0, cf < 0);
        if (cf < 0 && sign_sum(c, n) >= 0)
            return nd->nkids == 2 && cf == -1.0 ? P_ADD : P_MUL;
        return cf < 0 ? P_UNARY : P_MUL;
    }
    case AN_POW:
        if (aero_uses_alt(g, n, c->temp_of)) return P_MUL;
        if (aero_exact_exponent(g, n, &num, &den)) {
            if (num > 0 && aero_nice_power(num, den))
                return (den == 2 && num == 1) ? P_ATOM : P_MUL;
            if (num < 0 && aero_nice_power(-num, den)) return P_MUL;
        }
        return P_ATOM;
    default:
        return P_ATOM;
    }
}

static void print_node(pctx *c, int n, int root, int negated);
static void print_add(pctx *c, int n, int negated);

static void print_wrapped(pctx *c, int n, int need_parens)
{
    if (need_parens) aero_buf_putn(c->b, "(", 1);
    print_node(c, n, 0, 0);
    if (need_parens) aero_buf_putn(c->b, ")", 1);
}

/* An operand that must read as one unit (x in x*x, a function argument in
 * a comparison...). */
static void print_atom(pctx *c, int n)
{
    print_wrapped(c, n, prec_of(c, n, 0, 0) < P_ATOM);
}

static void print_number(pctx *c, double v)
{
    char lit[40];
    if (aero_format_double(lit, sizeof lit, v) < 0) {
        refuse(c, "a constant is not a finite number");
        return;
    }
    aero_buf_puts(c->b, lit);
}

static void print_chain(pctx *c, int base, long k)
{
    if (k == 1) {
        print_atom(c, base);
    } else if (k % 2) {
        print_chain(c, base, k - 1);
        aero_buf_putn(c->b, "*", 1);
        print_atom(c, base);
    } else if (k == 2) {
        print_atom(c, base);
        aero_buf_putn(c->b, "*", 1);
        print_atom(c, base);
    } else {
        /* (x^(k/2))*(x^(k/2)): the compiler computes the repeated pure
         * product once. */
        aero_buf_putn(c->b, "(", 1);
        print_chain(c, base, k / 2);
        aero_buf_puts(c->b, ")*(");
        print_chain(c, base, k / 2);
        aero_buf_putn(c->b, ")", 1);
    }
}

/* base^(num/den) for a nice power; sq: the node sqrt(base) to print for
 * the half (a shared temporary), or -1. Returns its precedence. */
static int print_nice_power(pctx *c, int base, long num, long den, int sq)
{
    if (den == 1) {
        if (num == 1) {
            int p = prec_of(c, base, 0, 0);
            print_node(c, base, 0, 0);
            return p;
        }
        print_chain(c, base, num);
        return P_MUL;
    }
    long whole = (num - 1) / 2;
    if (whole >= 1) {
        print_chain(c, base, whole);
        aero_buf_putn(c->b, "*", 1);
    }
    if (sq >= 0) {
        print_node(c, sq, 0, 0);
    } else {
        aero_buf_puts(c->b, "sqrt(");
        print_node(c, base, 0, 0);
        aero_buf_putn(c->b, ")", 1);
    }
    return whole >= 1 ? P_MUL : P_ATOM;
}

static int nice_power_prec(long num, long den)
{
    if (den == 1) return num == 1 ? -1 : P_MUL; /* -1: that of the base */
    return num == 1 ? P_ATOM : P_MUL;
}

/* An item of a regrouped product (see aero_lowered). */
static void print_item(pctx *c, int code, int first)
{
    if (code < 0) {
        put_indexed(c->b, "t", c->L->pair[-1 - code].temp, "");
    } else if (code >= AERO_ITEM_COEF) {
        print_number(c, c->L->coef[code - AERO_ITEM_COEF]);
    } else {
        int p = prec_of(c, code, 0, 0);
        print_wrapped(c, code, p == P_UNARY || (first ? p < P_MUL : p <= P_MUL));
    }
}

/* The numerator factors el[0..nel) of product n, joined by '*'; the
 * factor flip (a sum) is printed negated. */
static void print_elements(pctx *c, int n, const int *el, int nel, int flip)
{
    for (int i = 0; i < nel; i++) {
        if (i) aero_buf_putn(c->b, "*", 1);
        if (el[i] < 0) {
            print_number(c, fabs(c->g->nodes[aero_kids(c->g, n)[0]].v));
        } else if (el[i] == flip) {
            aero_buf_putn(c->b, "(", 1);
            print_add(c, flip, 1);
            aero_buf_putn(c->b, ")", 1);
        } else {
            int p = prec_of(c, el[i], 0, 0);
            print_wrapped(c, el[i], p == P_UNARY || (i ? p <= P_MUL : p < P_MUL));
        }
    }
}

static void print_mul(pctx *c, int n, int negated)
{
    const aero_dag *g = c->g;
    const aero_node *nd = &g->nodes[n];
    const int *k = aero_kids(g, n);
    int first = g->nodes[k[0]].kind == AN_NUM;
    double cf = first ? g->nodes[k[0]].v : 1.0;
    if (negated) cf = -cf;
    int inner = sign_product(c, n);
    if (inner >= 0) {
        print_mul(c, inner, cf < 0);
        return;
    }
    int flip = cf < 0 ? sign_sum(c, n) : -1;
    if (flip >= 0 && nd->nkids == 2 && cf == -1.0) {
        print_add(c, flip, 1); /* -(a - b) as b - a */
        return;
    }
    if (cf < 0 && flip < 0) aero_buf_putn(c->b, "-", 1);
    int *el = malloc((size_t)nd->nkids * sizeof *el);
    if (!el) {
        refuse(c, "out of memory");
        return;
    }
    int nel = aero_mul_factors(g, n, c->temp_of, el), elements = 0;
    /* Factors regrouped into shared pairs (lower.c). */
    int at = c->L && c->L->items_of ? c->L->items_of[n] : -1;
    if (at >= 0) {
        const int *it = c->L->items + at;
        elements = c->L->nitems[n];
        for (int i = 0; i < elements; i++) {
            if (i) aero_buf_putn(c->b, "*", 1);
            if (it[i] == flip && flip >= 0) {
                aero_buf_putn(c->b, "(", 1);
                print_add(c, flip, 1);
                aero_buf_putn(c->b, ")", 1);
            } else {
                print_item(c, it[i], i == 0);
            }
        }
    } else {
        print_elements(c, n, el, nel, flip);
        elements = nel;
    }
    free(el);
    int nden = 0, single_atom = 0;
    for (int i = first; i < nd->nkids; i++) {
        long num = 0, den = 1;
        if (!aero_is_denominator(g, k[i], c->temp_of)) continue;
        aero_exact_exponent(g, k[i], &num, &den);
        int p = nice_power_prec(-num, den);
        if (p < 0) p = prec_of(c, aero_kids(g, k[i])[0], 0, 0);
        single_atom = p == P_ATOM;
        nden++;
    }
    if (!nden) return;
    if (!elements) aero_buf_puts(c->b, "1.0");
    aero_buf_putn(c->b, "/", 1);
    int group = nden > 1 || !single_atom;
    if (group) aero_buf_putn(c->b, "(", 1);
    int items = 0;
    for (int i = first; i < nd->nkids; i++) {
        long num = 0, den = 1;
        if (!aero_is_denominator(g, k[i], c->temp_of)) continue;
        aero_exact_exponent(g, k[i], &num, &den);
        int base = aero_kids(g, k[i])[0];
        int p = nice_power_prec(-num, den);
        if (p < 0) p = prec_of(c, base, 0, 0);
        if (items++) aero_buf_putn(c->b, "*", 1);
        int wrap = nden > 1 ? (p == P_UNARY || p < P_MUL) : 0;
        if (wrap) aero_buf_putn(c->b, "(", 1);
        print_nice_power(c, base, -num, den, g->nodes[k[i]].aux);
        if (wrap) aero_buf_putn(c->b, ")", 1);
    }
    if (group) aero_buf_putn(c->b, ")", 1);
}

/* const double tK = a * b, a pair of items. */
static void print_pair(pctx *c, const aero_pair *px)
{
    print_item(c, px->a, 1);
    aero_buf_putn(c->b, "*", 1);
    print_item(c, px->b, 0);
}

static void print_add(pctx *c, int n, int negated)
{
    const aero_node *nd = &c->g->nodes[n];
    const int *k = aero_kids(c->g, n);
    int printed = 0;
    /* Positive terms first, then the subtracted ones, each in canonical order. */
    for (int pass = 0; pass < 2; pass++) {
        for (int i = 0; i < nd->nkids; i++) {
            int own = is_negative_term(c, k[i]), neg = own ^ negated;
            if (neg != pass) continue;
            /* The term's absolute value is the term itself or its negation. */
            int p = prec_of(c, k[i], 0, own);
            if (!neg) {
                if (printed) aero_buf_puts(c->b, " + ");
                int wrap = p == P_UNARY || (printed && p <= P_ADD);
                if (wrap) aero_buf_putn(c->b, "(", 1);
                print_node(c, k[i], 0, own);
                if (wrap) aero_buf_putn(c->b, ")", 1);
            } else {
                aero_buf_puts(c->b, printed ? " - " : "-");
                int wrap = p <= P_ADD || p == P_UNARY;
                if (wrap) aero_buf_putn(c->b, "(", 1);
                print_node(c, k[i], 0, own);
                if (wrap) aero_buf_putn(c->b, ")", 1);
            }
            printed++;
        }
    }
}

static void print_pow(pctx *c, int n)
{
    const aero_dag *g = c->g;
    int base = aero_kids(g, n)[0], expo = aero_kids(g, n)[1];
    long num = 0, den = 1;
    if (aero_uses_alt(g, n, c->temp_of)) {
        print_chain(c, g->nodes[n].alt, g->nodes[n].alt_pow); /* t*t, no division */
        return;
    }
    if (aero_exact_exponent(g, n, &num, &den)) {
        if (num > 0 && aero_nice_power(num, den)) {
            print_nice_power(c, base, num, den, g->nodes[n].aux);
            return;
        }
        if (num < 0 && aero_nice_power(-num, den)) {
            int p = nice_power_prec(-num, den);
            if (p < 0) p = prec_of(c, base, 0, 0);
            aero_buf_puts(c->b, "1.0/");
            if (p < P_ATOM) aero_buf_putn(c->b, "(", 1);
            print_nice_power(c, base, -num, den, g->nodes[n].aux);
            if (p < P_ATOM) aero_buf_putn(c->b, ")", 1);
            return;
        }
    }
    aero_buf_puts(c->b, "pow(");
    print_node(c, base, 0, 0);
    aero_buf_puts(c->b, ", ");
    print_node(c, expo, 0, 0);
    aero_buf_putn(c->b, ")", 1);
}

static void print_call(pctx *c, int n)
{
    const aero_node *nd = &c->g->nodes[n];
    const int *k = aero_kids(c->g, n);
    if (nd->fn < 0 || nd->fn >= AF_COUNT || nd->nkids != aero_fn_arity((aero_fn)nd->fn)) {
        refuse(c, "unknown function");
        return;
    }
    switch (nd->fn) {
    case AF_SIGN:
        aero_buf_puts(c->b, "((double)((");
        print_atom(c, k[0]);
        aero_buf_puts(c->b, " > 0) - (");
        print_atom(c, k[0]);
        aero_buf_puts(c->b, " < 0)))");
        return;
    case AF_SIGNR:
        aero_buf_puts(c->b, "((");
        print_atom(c, k[0]);
        aero_buf_puts(c->b, ") >= 0 ? 1.0 : -1.0)");
        return;
    case AF_IFPOS:
    case AF_IFNONNEG:
        aero_buf_putn(c->b, "(", 1);
        print_atom(c, k[0]);
        aero_buf_puts(c->b, nd->fn == AF_IFPOS ? " > 0 ? " : " >= 0 ? ");
        print_atom(c, k[1]);
        aero_buf_puts(c->b, " : ");
        print_atom(c, k[2]);
        aero_buf_putn(c->b, ")", 1);
        return;
    default:
        aero_buf_puts(c->b, aero_fn_name((aero_fn)nd->fn));
        aero_buf_putn(c->b, "(", 1);
        for (int i = 0; i < nd->nkids; i++) {
            if (i) aero_buf_puts(c->b, ", ");
            print_node(c, k[i], 0, 0);
        }
        aero_buf_putn(c->b, ")", 1);
    }
}

/* A lookup's result: tK (a value-only lookup) or tK[j] (the lookup filled
 * an array: value, partials). */
static void print_table_result(pctx *c, int n)
{
    const aero_node *nd = &c->g->nodes[n];
    int lookup = aero_kids(c->g, n)[0];
    if (!aero_is_temp(c->temp_of, lookup)) {
        refuse(c, "a table lookup is printed by its own statement");
        return;
    }
    int grad = c->L && c->L->lookup_grad ? c->L->lookup_grad[lookup] : 1;
    if (grad)
        aero_buf_printf(c->b, "t%d[%d]", c->temp_of[lookup], nd->fn);
    else if (nd->fn == 0)
        aero_buf_printf(c->b, "t%d", c->temp_of[lookup]);
    else
        refuse(c, "a partial of a value-only table lookup");
}

/* The statement of a lookup: const double tK = NAME_lookup__T(args); or,
 * when partials are used, double tK[1 + N]; NAME_lookup__T__grad(args, tK); */
static void print_lookup(pctx *c, int n, int temp)
{
    const aero_node *nd = &c->g->nodes[n];
    const int *k = aero_kids(c->g, n);
    if (nd->leaf < 0 || nd->leaf >= c->g->ntab || !c->g->tab_fn || !c->g->tab_fn[nd->leaf]) {
        refuse(c, "a lookup of a table without a C function");
        return;
    }
    int grad = c->L && c->L->lookup_grad ? c->L->lookup_grad[n] : 1;
    if (grad)
        aero_buf_printf(c->b, "    double t%d[%d];\n    %s__grad(", temp, nd->nkids + 1,
                        c->g->tab_fn[nd->leaf]);
    else
        aero_buf_printf(c->b, "    const double t%d = %s(", temp, c->g->tab_fn[nd->leaf]);
    for (int i = 0; i < nd->nkids; i++) {
        if (i) aero_buf_puts(c->b, ", ");
        print_node(c, k[i], 0, 0);
    }
    if (grad) aero_buf_printf(c->b, ", t%d", temp);
    aero_buf_putn(c->b, ")", 1);
}

static void print_node_kind(pctx *c, int n, int negated);

static void print_node(pctx *c, int n, int root, int negated)
{
    if (c->failed) return;
    if (!root && aero_is_temp(c->temp_of, n)) {
        put_indexed(c->b, "t", c->temp_of[n], "");
        return;
    }
    if (++c->depth > PRINT_DEPTH_MAX) {
        refuse(c, "expression nested too deeply to print inline");
        return;
    }
    print_node_kind(c, n, negated);
    c->depth--;
}

static void print_node_kind(pctx *c, int n, int negated)
{
    const aero_node *nd = &c->g->nodes[n];
    switch (nd->kind) {
    case AN_NUM: print_number(c, negated ? -nd->v : nd->v); return;
    case AN_P: put_indexed(c->b, "p[", nd->leaf, "]"); return;
    case AN_X: put_indexed(c->b, "x[", nd->leaf, "]"); return;
    case AN_XD: put_indexed(c->b, "xd[", nd->leaf, "]"); return;
    case AN_U: put_indexed(c->b, "u[", nd->leaf, "]"); return;
    case AN_ADD: print_add(c, n, 0); return;
    case AN_MUL: print_mul(c, n, negated); return;
    case AN_POW: print_pow(c, n); return;
    case AN_CALL: print_call(c, n); return;
    case AN_TABV: print_table_result(c, n); return;
    case AN_LOOKUP: refuse(c, "a table lookup is printed by its own statement"); return;
    default: refuse(c, "unknown kind of expression node"); return;
    }
}

int aero_print_expr(aero_buf *b, const aero_dag *g, int node, const int *temp_of,
                    char *err, size_t errsz)
{
    pctx c = {b, g, temp_of, NULL, err, errsz, 0, 0};
    if (node < 0 || node >= g->n) {
        refuse(&c, "bad node");
        return -1;
    }
    print_node(&c, node, 1, 0);
    if (b->failed) refuse(&c, "out of memory");
    return c.failed ? -1 : 0;
}

int aero_print_body(aero_buf *b, const aero_dag *g, const aero_lowered *L,
                    const aero_output *outs, const char *const *labels,
                    char *err, size_t errsz)
{
    pctx c = {b, g, L->temp_of, L, err, errsz, 0, 0};
    for (int i = 0; i < L->nstmt && !c.failed; i++) {
        const aero_stmt *s = &L->stmt[i];
        const char *note = NULL;
        if (s->kind == AERO_STMT_PAIR) {
            put_indexed(b, "    const double t", L->pair[s->id].temp, " = ");
            print_pair(&c, &L->pair[s->id]);
        } else if (s->kind == AERO_STMT_TEMP && g->nodes[s->node].kind == AN_LOOKUP) {
            int v = L->lookup_value ? L->lookup_value[s->node] : -1;
            note = labels && v >= 0 ? labels[v] : NULL;
            print_lookup(&c, s->node, s->id);
        } else if (s->kind == AERO_STMT_TEMP) {
            put_indexed(b, "    const double t", s->id, " = ");
            note = labels ? labels[s->node] : NULL;
            print_node(&c, s->node, 1, 0);
        } else if (!aero_is_temp(L->temp_of, s->node) && g->nodes[s->node].kind == AN_NUM &&
                   put_constant_output(b, &outs[s->id], g->nodes[s->node].v) == 0) {
            note = outs[s->id].comment;
        } else {
            aero_buf_puts(b, "    ");
            aero_buf_puts(b, outs[s->id].array);
            put_indexed(b, "[", outs[s->id].index, "] = ");
            note = outs[s->id].comment;
            print_node(&c, s->node, 0, 0); /* its temporary if it has one */
        }
        aero_buf_putn(b, ";", 1);
        if (note) {
            aero_buf_puts(b, " /* ");
            aero_buf_comment_text(b, note);
            aero_buf_puts(b, " */");
        }
        aero_buf_putn(b, "\n", 1);
    }
    if (b->failed && !c.failed) refuse(&c, "out of memory");
    return c.failed ? -1 : 0;
}
