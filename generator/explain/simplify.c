/* simplify.c - the form a formula is shown in: common factors taken out, the sign assumptions, the shortest candidate. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "explain/explain_internal.h"

/* A product split into its numeric coefficient and factors base^expo (expo numeric). */
typedef struct pfactor {
    gx_ex base, expo;
} pfactor;

static int split_product(gx_ctx *g, gx_ex e, gx_ex *coef, pfactor **fs, int *nf)
{
    gx_kind k = gx_kind_of(g, e);
    int n = k == GX_MUL ? gx_nops(g, e) : 1;
    *fs = calloc((size_t)(n > 0 ? n : 1), sizeof **fs);
    *nf = 0;
    *coef = gx_integer(g, 1);
    if (!*fs || n < 0 || *coef < 0)
        return -1;
    for (int i = 0; i < n; i++) {
        gx_ex f = k == GX_MUL ? gx_op(g, e, i) : e;
        if (f < 0)
            return -1;
        gx_kind fk = gx_kind_of(g, f);
        if (fk == GX_NUMERIC) {
            *coef = gx_mul(g, *coef, f);
            if (*coef < 0)
                return -1;
            continue;
        }
        pfactor p = {f, gx_integer(g, 1)};
        if (fk == GX_POWER) {
            gx_ex ex = gx_op(g, f, 1);
            if (ex >= 0 && gx_kind_of(g, ex) == GX_NUMERIC) {
                p.base = gx_op(g, f, 0);
                p.expo = ex;
            }
        }
        if (p.base < 0 || p.expo < 0)
            return -1;
        (*fs)[(*nf)++] = p;
    }
    return 0;
}

static double numeric_value(gx_ctx *g, gx_ex e)
{
    double v = 0;
    gx_numeric(g, e, &v, NULL, NULL, NULL, NULL);
    return v;
}

static long gcd_long(long a, long b)
{
    if (a < 0)
        a = -a;
    if (b < 0)
        b = -b;
    while (b) {
        long t = a % b;
        a = b;
        b = t;
    }
    return a;
}

/* Sign of a term: 1 when its numeric coefficient is negative. */
static int term_negative(gx_ctx *g, gx_ex t)
{
    gx_kind k = gx_kind_of(g, t);
    if (k == GX_NUMERIC)
        return numeric_value(g, t) < 0;
    if (k != GX_MUL)
        return 0;
    int n = gx_nops(g, t);
    for (int i = 0; i < n; i++) {
        gx_ex f = gx_op(g, t, i);
        if (f >= 0 && gx_kind_of(g, f) == GX_NUMERIC)
            return numeric_value(g, f) < 0;
    }
    return 0;
}

/* The coefficients whose gcd can be taken out of a sum: the ones the printer shows exactly. */
enum { CONTENT_DEN_MAX = 1000000000 };
#define CONTENT_NUM_MAX 1000000000000000L

/* s (a sum) = content * primitive: the content holds the exact rational gcd of the coefficients
 * and the common powers of symbols, with the sign that leaves the primitive with no more minus
 * signs than plus signs (on a tie: a plus sign on its first term in printed order). */
static int sum_content(xctx *X, gx_ex s, gx_ex *content, gx_ex *primitive)
{
    gx_ctx *g = X->g;
    int n = gx_nops(g, s);
    if (n < 2)
        return -1;
    long cg = 0, cl = 1;
    int exact = 1;
    pfactor *common = NULL;
    int ncommon = 0, rc = 0;
    for (int i = 0; i < n && rc == 0; i++) {
        gx_ex t = gx_op(g, s, i), coef;
        pfactor *fs = NULL;
        int nf = 0;
        if (t < 0 || split_product(g, t, &coef, &fs, &nf) != 0) {
            free(fs);
            rc = -1;
            break;
        }
        long num = 0, den = 0;
        int is_int = 0;
        long ival = 0;
        /* A float of the model is an exact rational with a large power of two below (see
         * gx_exact): taking it out as content would only scale the sum by that power. */
        if (gx_numeric(g, coef, NULL, &is_int, &ival, &num, &den) != 0 || den <= 0 ||
            den > CONTENT_DEN_MAX || num > CONTENT_NUM_MAX || num < -CONTENT_NUM_MAX)
            exact = 0;
        if (exact) {
            cg = gcd_long(cg, num);
            long q = gcd_long(cl, den);
            if (cl / q > INT32_MAX / (den > 0 ? den : 1))
                exact = 0; /* the lcm would grow too large to be worth showing */
            else
                cl = cl / q * den;
        }
        if (i == 0) {
            common = fs;
            ncommon = 0;
            for (int k = 0; k < nf; k++)
                if (gx_kind_of(g, fs[k].base) == GX_SYMBOL && numeric_value(g, fs[k].expo) > 0)
                    common[ncommon++] = fs[k];
            continue;
        }
        /* Keep the common symbols that this term has too, at the smaller exponent. */
        int kept = 0;
        for (int c = 0; c < ncommon; c++) {
            int id = gx_symbol_id(g, common[c].base);
            for (int k = 0; k < nf; k++)
                if (gx_kind_of(g, fs[k].base) == GX_SYMBOL && gx_symbol_id(g, fs[k].base) == id &&
                    numeric_value(g, fs[k].expo) > 0) {
                    pfactor p = common[c];
                    if (numeric_value(g, fs[k].expo) < numeric_value(g, p.expo))
                        p.expo = fs[k].expo;
                    common[kept++] = p;
                    break;
                }
        }
        ncommon = kept;
        free(fs);
    }
    gx_ex c = -1;
    if (rc == 0)
        c = exact && cg > 0 ? gx_div(g, gx_integer(g, cg), gx_integer(g, cl)) : gx_integer(g, 1);
    for (int k = 0; k < ncommon && c >= 0; k++)
        c = gx_mul(g, c, gx_pow(g, common[k].base, common[k].expo));
    free(common);
    if (rc || c < 0)
        return -1;
    /* Term by term, so that sums nested in the terms stay as they are. */
    gx_ex p = gx_integer(g, 0);
    int trivial = gx_is_zero(g, gx_sub(g, c, gx_integer(g, 1))) == 1;
    for (int i = 0; i < n && p >= 0; i++) {
        gx_ex t = gx_op(g, s, i);
        p = t < 0 ? -1 : gx_add(g, p, trivial ? t : gx_div(g, t, c));
    }
    if (p < 0)
        return -1;
    /* The sign: fewer minus signs than plus signs, or on a tie a plus on the printed first. */
    if (gx_kind_of(g, p) == GX_ADD) {
        int np = gx_nops(g, p), neg = 0;
        for (int i = 0; i < np; i++) {
            gx_ex t = gx_op(g, p, i);
            if (t < 0)
                return -1;
            neg += term_negative(g, t);
        }
        int first_neg = 0;
        if (2 * neg == np) {
            char *text = xp_print_ex(X, p, 0);
            if (!text)
                return -1;
            first_neg = text[0] == '-';
            free(text);
        }
        if (2 * neg > np || first_neg) {
            gx_ex minus = gx_integer(g, -1);
            p = gx_mul(g, p, minus); /* GiNaC distributes a number over a sum */
            c = gx_mul(g, c, minus);
        }
    } else if (term_negative(g, p)) {
        gx_ex minus = gx_integer(g, -1);
        p = gx_mul(g, p, minus);
        c = gx_mul(g, c, minus);
    }
    if (p < 0 || c < 0)
        return -1;
    *content = c;
    *primitive = p;
    return 0;
}

/* Every polynomial factor of e (e itself if it is a sum) written as content * primitive; with
 * with_normal, of normal(e), the rational normal form. */
static gx_ex tidy(xctx *X, gx_ex e, int with_normal)
{
    gx_ctx *g = X->g;
    gx_ex n = with_normal ? gx_normal(g, e) : e, coef;
    if (n < 0)
        return -1;
    if (gx_kind_of(g, n) == GX_ADD) {
        gx_ex content, prim;
        if (sum_content(X, n, &content, &prim) != 0)
            return n;
        return gx_mul(g, content, prim);
    }
    pfactor *fs = NULL;
    int nf = 0;
    if (split_product(g, n, &coef, &fs, &nf) != 0) {
        free(fs);
        return -1;
    }
    gx_ex out = coef;
    for (int k = 0; k < nf && out >= 0; k++) {
        gx_ex base = fs[k].base, expo = fs[k].expo, content, prim;
        int is_int = 0;
        long ival = 0;
        gx_numeric(g, expo, NULL, &is_int, &ival, NULL, NULL);
        if (gx_kind_of(g, base) == GX_ADD && is_int && sum_content(X, base, &content, &prim) == 0)
            out = gx_mul(g, out, gx_mul(g, gx_pow(g, content, expo), gx_pow(g, prim, expo)));
        else
            out = gx_mul(g, out, gx_pow(g, base, expo));
    }
    free(fs);
    return out;
}

/* Numeric value of an expression of parameters only, with the point's parameter values. */
int xp_param_numeric(xctx *X, gx_ex e, double *v)
{
    const aero_model *m = X->m;
    gx_ex *syms = malloc((size_t)(m->np ? m->np : 1) * sizeof *syms);
    gx_ex *vals = malloc((size_t)(m->np ? m->np : 1) * sizeof *vals);
    int rc = syms && vals ? 0 : -1;
    for (int i = 0; i < m->np && rc == 0; i++) {
        syms[i] = m->params[i].sym;
        vals[i] = gx_number(X->g, X->param_value[i]);
        if (vals[i] < 0)
            rc = -1;
    }
    gx_ex r = rc == 0 ? gx_subs(X->g, e, m->np, syms, vals) : -1;
    free(syms);
    free(vals);
    return r >= 0 && gx_to_double(X->g, r, v) == 0 ? 0 : -1;
}

/* The sign of e's value at the point's parameter values: 1, -1, or 0 (zero, or e depends on
 * more than parameters). */
static int value_sign(xctx *X, gx_ex e)
{
    double v;
    if (xp_param_numeric(X, e, &v) != 0)
        return 0;
    return v > 0 ? 1 : v < 0 ? -1 : 0;
}

typedef struct replacements {
    int n, cap;
    gx_ex *from, *to;
    int failed;
} replacements;

static void add_replacement(replacements *r, gx_ex from, gx_ex to)
{
    if (to < 0) {
        r->failed = 1;
        return;
    }
    if (r->n == r->cap) {
        int cap = r->cap ? 2 * r->cap : 16;
        gx_ex *f = realloc(r->from, (size_t)cap * sizeof *f);
        if (f)
            r->from = f;
        gx_ex *t = realloc(r->to, (size_t)cap * sizeof *t);
        if (t)
            r->to = t;
        if (!f || !t) {
            r->failed = 1;
            return;
        }
        r->cap = cap;
    }
    r->from[r->n] = from;
    r->to[r->n++] = to;
}

static int is_call(gx_ctx *g, gx_ex e, const char *name)
{
    const char *f = gx_kind_of(g, e) == GX_FUNCTION ? gx_func_name(g, e) : NULL;
    return f && !strcmp(f, name);
}

static int equal_ex(gx_ctx *g, gx_ex a, gx_ex b)
{
    gx_ex d = a >= 0 && b >= 0 ? gx_sub(g, a, b) : -1;
    return d >= 0 && gx_is_zero(g, d) == 1;
}

/* In product e, the skip-th factor fn(arg)^expo (fn "sin" or "cos"): the call fn(arg), or -1. */
static gx_ex trig_factor(gx_ctx *g, gx_ex e, const char *fn, long expo, int skip)
{
    gx_ex coef, call = -1;
    pfactor *fs = NULL;
    int nf = 0;
    if (split_product(g, e, &coef, &fs, &nf) == 0)
        for (int k = 0; k < nf && call < 0; k++) {
            int is_int = 0;
            long ival = 0;
            gx_numeric(g, fs[k].expo, NULL, &is_int, &ival, NULL, NULL);
            if (is_int && ival == expo && is_call(g, fs[k].base, fn) && skip-- <= 0)
                call = fs[k].base;
        }
    free(fs);
    return call;
}

/* (x1^(2k1) x2^(2k2) ... c)^(j/2) with c > 0: |x1^k1 x2^k2 ...|^j c^(j/2), the sign taken from the
 * value. -1 when e is not of that form or the sign is unknown. */
static gx_ex even_root(xctx *X, gx_ex base, gx_ex expo)
{
    gx_ctx *g = X->g;
    gx_ex coef, inner = gx_integer(g, 1);
    pfactor *fs = NULL;
    int nf = 0, ok = split_product(g, base, &coef, &fs, &nf) == 0 && nf > 0;
    double c = 0;
    ok = ok && gx_numeric(g, coef, &c, NULL, NULL, NULL, NULL) == 0 && c > 0;
    for (int k = 0; k < nf && ok; k++) {
        int is_int = 0;
        long ival = 0;
        gx_numeric(g, fs[k].expo, NULL, &is_int, &ival, NULL, NULL);
        ok = is_int && ival % 2 == 0;
        if (ok)
            inner = gx_mul(g, inner, gx_pow(g, fs[k].base, gx_integer(g, ival / 2)));
    }
    free(fs);
    int sign = ok ? value_sign(X, inner) : 0;
    if (!sign)
        return -1;
    gx_ex two_q = gx_mul(g, expo, gx_integer(g, 2));
    return gx_mul(g, gx_pow(g, coef, expo), gx_pow(g, gx_mul(g, inner, gx_integer(g, sign)), two_q));
}

/* atan2(k*sin(a), k*cos(a)) = a when k > 0 and -pi < a < pi at the parameter values; -1 if the
 * arguments are not of that form. */
static gx_ex atan2_of_angle(xctx *X, gx_ex y, gx_ex x)
{
    gx_ctx *g = X->g;
    for (int skip = 0; skip < 4; skip++) {
        gx_ex cx = trig_factor(g, x, "cos", 1, skip);
        if (cx < 0)
            return -1;
        gx_ex a = gx_op(g, cx, 0), kx = gx_div(g, x, cx);
        for (int s2 = 0; s2 < 4; s2++) {
            gx_ex sy = trig_factor(g, y, "sin", 1, s2);
            if (sy < 0)
                break;
            if (!equal_ex(g, a, gx_op(g, sy, 0)) || !equal_ex(g, kx, gx_div(g, y, sy)))
                continue;
            double av;
            if (value_sign(X, kx) <= 0 || xp_param_numeric(X, a, &av) != 0 ||
                !(av > -3.14159265358979 && av < 3.14159265358979))
                return -1;
            return a;
        }
    }
    return -1;
}

/* A sum with terms r*cos(a)^2 and r*sin(a)^2: the sum with the two replaced by r; -1 if none. */
static gx_ex pythagoras(gx_ctx *g, gx_ex sum)
{
    int n = gx_nops(g, sum);
    for (int i = 0; i < n; i++) {
        gx_ex ti = gx_op(g, sum, i), c = ti >= 0 ? trig_factor(g, ti, "cos", 2, 0) : -1;
        if (c < 0)
            continue;
        gx_ex a = gx_op(g, c, 0), ri = gx_div(g, ti, gx_pow(g, c, gx_integer(g, 2)));
        for (int j = 0; j < n; j++) {
            gx_ex tj = j == i ? -1 : gx_op(g, sum, j);
            gx_ex sn = tj >= 0 ? trig_factor(g, tj, "sin", 2, 0) : -1;
            if (sn < 0 || !equal_ex(g, a, gx_op(g, sn, 0)))
                continue;
            gx_ex rj = gx_div(g, tj, gx_pow(g, sn, gx_integer(g, 2)));
            if (equal_ex(g, ri, rj))
                return gx_add(g, gx_sub(g, gx_sub(g, sum, ti), tj), ri);
        }
    }
    return -1;
}

/* The rewrites valid for the signs (and, for atan2, the ranges) of the values at the point:
 * (x^2)^(j/2) = |x|^j, abs(x), sign(x), atan2(0, x), atan2(k*sin(a), k*cos(a)) = a, and
 * r*cos(a)^2 + r*sin(a)^2 = r. Stops at a node it rewrites (the next round looks inside). */
static void find_sign_rewrites(xctx *X, gx_ex e, replacements *r)
{
    gx_ctx *g = X->g;
    gx_kind k = gx_kind_of(g, e);
    if (k == GX_NUMERIC || k == GX_SYMBOL || r->failed)
        return;
    if (k == GX_POWER) {
        gx_ex base = gx_op(g, e, 0), expo = gx_op(g, e, 1);
        int is_int = 1;
        long num = 0, den = 0;
        if (base >= 0 && expo >= 0 && gx_kind_of(g, expo) == GX_NUMERIC &&
            gx_numeric(g, expo, NULL, &is_int, NULL, &num, &den) == 0 && !is_int && den == 2) {
            gx_ex root = even_root(X, base, expo);
            if (root >= 0) {
                add_replacement(r, e, root);
                return;
            }
        }
    } else if (k == GX_FUNCTION) {
        int n = gx_nops(g, e);
        gx_ex a0 = n >= 1 ? gx_op(g, e, 0) : -1;
        int s = n == 1 && a0 >= 0 ? value_sign(X, a0) : 0;
        if (s && is_call(g, e, "fabs")) {
            add_replacement(r, e, gx_mul(g, a0, gx_integer(g, s)));
            return;
        }
        if (s && is_call(g, e, "sign")) {
            add_replacement(r, e, gx_integer(g, s));
            return;
        }
        if (n == 2 && a0 >= 0 && is_call(g, e, "atan2")) {
            gx_ex a1 = gx_op(g, e, 1);
            gx_ex angle = gx_is_zero(g, a0) == 1 && value_sign(X, a1) > 0 ? gx_integer(g, 0)
                                                                          : atan2_of_angle(X, a0, a1);
            if (angle >= 0) {
                add_replacement(r, e, angle);
                return;
            }
        }
    } else if (k == GX_ADD) {
        gx_ex reduced = pythagoras(g, e);
        if (reduced >= 0) {
            add_replacement(r, e, reduced);
            return;
        }
    }
    int n = gx_nops(g, e);
    for (int i = 0; i < n && !r->failed; i++) {
        gx_ex o = gx_op(g, e, i);
        if (o < 0)
            r->failed = 1;
        else
            find_sign_rewrites(X, o, r);
    }
}

gx_ex xp_apply_sign_assumption(xctx *X, gx_ex e)
{
    for (int round = 0; round < 8 && e >= 0; round++) {
        replacements r = {0};
        find_sign_rewrites(X, e, &r);
        gx_ex next = r.failed ? -1 : r.n ? gx_subs(X->g, e, r.n, r.from, r.to) : e;
        int changed = r.n > 0;
        free(r.from);
        free(r.to);
        e = next;
        if (!changed)
            break;
    }
    return e;
}

/* Up to these printed lengths the factored forms are tried, and normal() on a general form:
 * normal() of the long general forms of a six-degree-of-freedom model costs far more than it
 * saves (Navion: 0.5 s for 0.3 % shorter). */
enum { TIDY_LIMIT = 6000, NORMAL_LIMIT_GENERAL = 600 };

static size_t printed_length(xctx *X, gx_ex e)
{
    char *t = e >= 0 ? xp_print_ex(X, e, 0) : NULL;
    size_t n = t ? strlen(t) : SIZE_MAX;
    free(t);
    return n;
}

/* 1 if e is a rational function of symbols and of function calls whose arguments are such, with
 * exact rational numbers: no fractional powers, no floats. Only then is normal() canonical
 * (coprime numerator and denominator, unique up to a constant that tidy() and the printer fix).
 * With sqrt() atoms or floats GiNaC's result depends on its internal term order, which follows
 * hash values that change from run to run (the report must not). */
static int rational_exact(xctx *X, gx_ex e)
{
    gx_ctx *g = X->g;
    switch (gx_kind_of(g, e)) {
    case GX_SYMBOL: return 1;
    case GX_NUMERIC: {
        long num = 0, den = 0;
        int is_int = 0;
        if (gx_numeric(g, e, NULL, &is_int, NULL, &num, &den) != 0)
            return 0;
        if (is_int || den > 0)
            return 1;
        char *t = gx_to_text(g, e); /* an exact number too large for a long has no '.' */
        int exact = t && !strchr(t, '.') && !strchr(t, 'E') && !strchr(t, 'e');
        free(t);
        return exact;
    }
    case GX_POWER: {
        gx_ex expo = gx_op(g, e, 1);
        int is_int = 0;
        if (expo < 0 || gx_kind_of(g, expo) != GX_NUMERIC ||
            gx_numeric(g, expo, NULL, &is_int, NULL, NULL, NULL) != 0 || !is_int)
            return 0;
        gx_ex base = gx_op(g, e, 0);
        return base >= 0 && rational_exact(X, base);
    }
    case GX_ADD:
    case GX_MUL: {
        int n = gx_nops(g, e);
        for (int i = 0; i < n; i++) {
            gx_ex o = gx_op(g, e, i);
            if (o < 0 || !rational_exact(X, o))
                return 0;
        }
        return n >= 0;
    }
    case GX_FUNCTION: {
        int n = gx_nops(g, e);
        for (int i = 0; i < n; i++) {
            gx_ex o = gx_op(g, e, i);
            if (o < 0 || !rational_exact(X, o))
                return 0;
        }
        return n >= 0;
    }
    default: return 0;
    }
}

/* The form to show. Candidates: e as it is and expand(e) (at a point); and the factored ones:
 * tidy() of normal(e), one fraction as the textbooks write a derivative (when e is a rational
 * function, see rational_exact), and tidy() of e itself. A factored form is kept unless it is
 * over a fifth longer than the shorter plain one; each step depends only on the expression, not
 * on GiNaC's term order, so the report is the same in every run. */
gx_ex xp_simplest(xctx *X, gx_ex e, int at_point)
{
    e = gx_exact(X->g, e); /* exact numbers: expand() and normal() then ignore GiNaC's term order */
    size_t len = printed_length(X, e);
    if (len == SIZE_MAX)
        return -1;
    gx_ex plain = e;
    if (at_point) {
        gx_ex x = gx_expand(X->g, e);
        size_t lx = printed_length(X, x);
        if (lx < len) {
            plain = x;
            len = lx;
        }
    }
    if (len > TIDY_LIMIT)
        return plain;
    gx_ex best = -1;
    size_t best_len = SIZE_MAX;
    int try_normal = (at_point || len <= NORMAL_LIMIT_GENERAL) && rational_exact(X, e);
    for (int with_normal = try_normal; with_normal >= 0; with_normal--) {
        gx_ex t = tidy(X, e, with_normal);
        size_t lt = printed_length(X, t);
        if (lt < best_len) {
            best = t;
            best_len = lt;
        }
    }
    return best >= 0 && 5 * best_len <= 6 * len ? best : plain;
}

