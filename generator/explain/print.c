/* print.c - the canonical printer: terms and factors in an order that does not depend on GiNaC's, as text and LaTeX. */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "explain/explain_internal.h"

static char *dup_str(const char *s)
{
    size_t n = strlen(s) + 1;
    char *p = malloc(n);
    if (p)
        memcpy(p, s, n);
    return p;
}

/* Precedence of what a rendering shows outermost. */
enum { P_SUM = 1, P_NEG = 2, P_PROD = 3, P_POW = 4, P_ATOM = 5 };

void xp_rendered_free(rendered *r)
{
    free(r->text);
    free(r->tex);
    r->text = r->tex = NULL;
}

static int render_sum(xctx *X, gx_ex e, int free_sign, int *flipped, rendered *out);
static int render_power(xctx *X, gx_ex e, int free_sign, int *flipped, rendered *out);

/* Shortest decimal that reads back as the same double. */
static void format_double(double v, char *buf, size_t size)
{
    if (v == floor(v) && fabs(v) < 1e15) { /* 100, not 1e+02 */
        snprintf(buf, size, "%.0f", v);
        return;
    }
    for (int p = 1; p <= 17; p++) {
        snprintf(buf, size, "%.*g", p, v);
        if (strtod(buf, NULL) == v)
            return;
    }
}

/* An exact number is shown exactly up to these sizes, beyond them as the shortest decimal of its
 * double: the report's numbers are exact (see gx_exact), and a float of the model, such as 5.66,
 * is the exact rational of its binary value, 6372569313636631/1125899906842624. */
#define SHOWN_EXACT_MAX 1000000000000000L /* 10^15 */
#define SHOWN_DEN_MAX 1000000000L

static int render_number(xctx *X, gx_ex e, rendered *out)
{
    double v;
    int is_int;
    long ival, num, den;
    if (gx_numeric(X->g, e, &v, &is_int, &ival, &num, &den) != 0)
        return -1;
    aero_buf t = {0}, x = {0};
    out->prec = P_ATOM;
    if (is_int && (ival > SHOWN_EXACT_MAX || ival < -SHOWN_EXACT_MAX))
        is_int = 0, num = den = 0;
    else if (!is_int && den > 0 && (den > SHOWN_DEN_MAX || num > SHOWN_EXACT_MAX ||
                                    num < -SHOWN_EXACT_MAX))
        num = den = 0;
    if (is_int) {
        out->neg = ival < 0;
        aero_buf_printf(&t, "%lu", ival < 0 ? 0UL - (unsigned long)ival : (unsigned long)ival);
        aero_buf_puts(&x, t.s ? t.s : "");
    } else if (den > 0) {
        out->neg = num < 0;
        unsigned long a = num < 0 ? 0UL - (unsigned long)num : (unsigned long)num;
        aero_buf_printf(&t, "%lu/%ld", a, den);
        aero_buf_printf(&x, "\\frac{%lu}{%ld}", a, den);
        out->prec = P_PROD;
    } else if (num == 0 && den == 0 && gx_kind_of(X->g, e) == GX_NUMERIC && v == v) {
        /* A float, or an exact number too large to show exactly (see SHOWN_EXACT_MAX): its
         * shortest decimal; GiNaC's exact text only when it is beyond a double. */
        char *gt = isfinite(v) ? NULL : gx_to_text(X->g, e);
        out->neg = v < 0;
        if (gt && !strchr(gt, '.') && !strchr(gt, 'E') && !strchr(gt, 'e')) {
            aero_buf_puts(&t, gt + (gt[0] == '-'));
            char *gl = gx_to_latex(X->g, e);
            aero_buf_puts(&x, gl ? gl + (gl[0] == '-') : t.s ? t.s : "");
            free(gl);
            if (strchr(gt, '/'))
                out->prec = P_PROD;
        } else {
            char buf[40];
            format_double(v < 0 ? -v : v, buf, sizeof buf);
            aero_buf_puts(&t, buf);
            char *ex = strchr(buf, 'e');
            if (ex) {
                *ex = '\0';
                aero_buf_printf(&x, "%s \\cdot 10^{%d}", buf, atoi(ex + 1));
                out->prec = P_PROD;
            } else {
                aero_buf_puts(&x, buf);
            }
        }
        free(gt);
    } else {
        return -1;
    }
    out->text = xp_take(&t);
    out->tex = xp_take(&x);
    return out->text && out->tex ? 0 : -1;
}

static int render_symbol(xctx *X, gx_ex e, rendered *out)
{
    const aero_model *m = X->m;
    int id = gx_symbol_id(X->g, e);
    const char *own = gx_symbol_name(X->g, e);
    if (id < 0 || !own)
        return -1;
    aero_buf t = {0}, x = {0};
    aero_symref r = id < m->nsyms ? m->roles[id] : (aero_symref){AERO_ROLE_DTEMP, -1};
    const char *name = own;
    switch (r.role) {
    case AERO_ROLE_STATE: name = m->states[r.index].name; break;
    case AERO_ROLE_INPUT: name = m->inputs[r.index].name; break;
    case AERO_ROLE_PARAM: name = m->params[r.index].name; break;
    case AERO_ROLE_DEF: name = m->defs[r.index].var.name; break;
    default: break;
    }
    if (r.role == AERO_ROLE_XDOT) {
        aero_buf_printf(&t, "der(%s)", m->states[r.index].name);
        aero_buf_puts(&x, "\\dot{");
        xp_name_tex(m->states[r.index].name, &x);
        aero_buf_puts(&x, "}");
    } else if (r.role == AERO_ROLE_DTEMP && r.index >= 0 && r.index < X->ntemp &&
               X->temp_def[r.index] >= 0) {
        int d = X->temp_def[r.index], c = X->temp_col[r.index];
        aero_buf_printf(&t, "(d%s/d", m->defs[d].var.name);
        xp_column_label(m, c, &t);
        aero_buf_puts(&t, ")");
        aero_buf_puts(&x, "\\frac{\\partial ");
        xp_name_tex(m->defs[d].var.name, &x);
        aero_buf_puts(&x, "}{\\partial ");
        xp_column_tex(m, c, &x);
        aero_buf_puts(&x, "}");
    } else {
        aero_buf_puts(&t, name);
        xp_name_tex(name, &x);
    }
    out->neg = 0;
    out->prec = P_ATOM;
    out->text = xp_take(&t);
    out->tex = xp_take(&x);
    return out->text && out->tex ? 0 : -1;
}

/* Text and TeX of r with its sign, in parentheses when its precedence is below min_prec. */
static void put_text(aero_buf *b, const rendered *r, int min_prec)
{
    int prec = r->neg ? P_NEG : r->prec, wrap = prec < min_prec;
    if (wrap)
        aero_buf_puts(b, "(");
    if (r->neg)
        aero_buf_puts(b, "-");
    aero_buf_puts(b, r->text);
    if (wrap)
        aero_buf_puts(b, ")");
}

static void put_tex(aero_buf *b, const rendered *r, int min_prec)
{
    int prec = r->neg ? P_NEG : r->prec, wrap = prec < min_prec;
    if (wrap)
        aero_buf_puts(b, "\\left(");
    if (r->neg)
        aero_buf_puts(b, "-");
    aero_buf_puts(b, r->tex);
    if (wrap)
        aero_buf_puts(b, "\\right)");
}

/* A factor or term with the key that orders it. */
typedef struct item {
    rendered r;
    int cls;      /* factors: 0 symbol (or its power), 1 function, 2 anything else */
    int sym_id;   /* cls 0: the symbol's creation index (model-file order) */
    const char *key;
} item;

static int cmp_factor(const void *pa, const void *pb)
{
    const item *a = pa, *b = pb;
    if (a->cls != b->cls)
        return a->cls - b->cls;
    if (a->cls == 0 && a->sym_id != b->sym_id)
        return a->sym_id < b->sym_id ? -1 : 1;
    int c = strcmp(a->r.text, b->r.text);
    return c ? c : a->r.neg - b->r.neg;
}

static int cmp_term(const void *pa, const void *pb)
{
    const item *a = pa, *b = pb;
    if (a->cls != b->cls)
        return a->cls - b->cls;
    int c = strcmp(a->key, b->key);
    if (c)
        return c;
    c = strcmp(a->r.text, b->r.text);
    return c ? c : a->r.neg - b->r.neg;
}

static void items_free(item *it, int n)
{
    for (int k = 0; k < n; k++)
        xp_rendered_free(&it[k].r);
    free(it);
}

/* A factor of a product. A sum (or its integer power) may be shown negated, so that its sign
 * does not depend on GiNaC's term order (GiNaC makes the leading term of a sum factor positive,
 * and which term leads depends on its hash order); *flipped then says the factor's value was
 * negated and the product must carry the sign. */
static int factor_item(xctx *X, gx_ex e, item *it, int *flipped)
{
    it->cls = 2;
    it->sym_id = 0;
    *flipped = 0;
    gx_kind ek = gx_kind_of(X->g, e);
    gx_ex base = e;
    if (ek == GX_POWER && (base = gx_op(X->g, e, 0)) < 0)
        return -1;
    gx_kind k = gx_kind_of(X->g, base);
    if (k == GX_SYMBOL) {
        it->cls = 0;
        it->sym_id = gx_symbol_id(X->g, base);
    } else if (k == GX_FUNCTION) {
        it->cls = 1;
    }
    memset(&it->r, 0, sizeof it->r);
    if (ek == GX_ADD)
        return render_sum(X, e, 1, flipped, &it->r);
    if (ek == GX_POWER)
        return render_power(X, e, 1, flipped, &it->r);
    return xp_render(X, e, &it->r);
}

/* alone: a single factor that needs no parentheses where it goes (the whole magnitude, or a
 * numerator or denominator of \frac). */
static void join_factors_text(aero_buf *b, const char *coef, item *f, int n, int alone)
{
    int first = 1;
    if (coef) {
        aero_buf_puts(b, coef);
        first = 0;
    }
    for (int k = 0; k < n; k++) {
        if (!first)
            aero_buf_puts(b, "*");
        put_text(b, &f[k].r, alone && !coef && n == 1 ? P_SUM : P_PROD);
        first = 0;
    }
    if (first)
        aero_buf_puts(b, "1");
}

static void join_factors_tex(aero_buf *b, const char *coef, item *f, int n, int alone)
{
    int first = 1;
    if (coef) {
        aero_buf_puts(b, coef);
        first = 0;
    }
    for (int k = 0; k < n; k++) {
        int min_prec = alone && !coef && n == 1 ? P_SUM : P_PROD;
        int wrapped = (f[k].r.neg ? P_NEG : f[k].r.prec) < min_prec;
        if (!first)
            aero_buf_puts(b, !wrapped && isdigit((unsigned char)f[k].r.tex[0]) ? " \\cdot " : " ");
        put_tex(b, &f[k].r, min_prec);
        first = 0;
    }
    if (first)
        aero_buf_puts(b, "1");
}

/* The numeric coefficient of a term (1 if it has none). */
static gx_ex term_coefficient(gx_ctx *g, gx_ex t)
{
    gx_kind k = gx_kind_of(g, t);
    if (k == GX_NUMERIC)
        return t;
    int n = k == GX_MUL ? gx_nops(g, t) : 0;
    for (int i = 0; i < n; i++) {
        gx_ex f = gx_op(g, t, i);
        if (f >= 0 && gx_kind_of(g, f) == GX_NUMERIC)
            return f;
    }
    return gx_integer(g, 1);
}

/* A factor sum s (exponent 1 or -1) whose integer coefficients are too large to read, as gx_exact
 * leaves the primitive sums of float coefficients (68719476736*alt + 1433181211460616192): *k is
 * its coefficient of least magnitude and *scaled is s/k, shown instead (alt + 20855531.49606299)
 * while the product's coefficient takes k. 0 when s is readable as it is. */
static int readable_sum(gx_ctx *g, gx_ex s, gx_ex *scaled, gx_ex *k)
{
    int n = gx_kind_of(g, s) == GX_ADD ? gx_nops(g, s) : 0, large = 0;
    gx_ex least = -1;
    double least_abs = 0;
    for (int i = 0; i < n; i++) {
        gx_ex t = gx_op(g, s, i), c = t >= 0 ? term_coefficient(g, t) : -1;
        double v = 0;
        int is_int = 0;
        long ival = 0;
        if (c < 0 || gx_numeric(g, c, &v, &is_int, &ival, NULL, NULL) != 0 || !isfinite(v) || v == 0)
            return 0;
        if (!is_int || ival > SHOWN_DEN_MAX || ival < -SHOWN_DEN_MAX)
            large = 1;
        if (least < 0 || fabs(v) < least_abs) {
            least = v < 0 ? gx_mul(g, c, gx_integer(g, -1)) : c;
            least_abs = fabs(v);
        }
    }
    if (!large || least < 0)
        return 0;
    gx_ex sum = gx_integer(g, 0);
    for (int i = 0; i < n && sum >= 0; i++) {
        gx_ex t = gx_op(g, s, i);
        sum = t < 0 ? -1 : gx_add(g, sum, gx_div(g, t, least));
    }
    if (sum < 0)
        return 0;
    *scaled = sum;
    *k = least;
    return 1;
}

/* e is a product (or a single power with a negative exponent): coefficient, numerator factors,
 * denominator factors (negative powers, shown with positive exponents). */
static int render_product(xctx *X, gx_ex e, rendered *out)
{
    gx_ctx *g = X->g;
    int nops = gx_kind_of(g, e) == GX_MUL ? gx_nops(g, e) : 1;
    if (nops < 1)
        return -1;
    item *num = calloc((size_t)nops, sizeof *num), *den = calloc((size_t)nops, sizeof *den);
    int nnum = 0, nden = 0, rc = num && den ? 0 : -1, sign_flips = 0;
    gx_ex coef = -1, scale = gx_integer(g, 1); /* scale: what readable_sum took out */
    for (int k = 0; k < nops && rc == 0; k++) {
        gx_ex f = nops == 1 && gx_kind_of(g, e) != GX_MUL ? e : gx_op(g, e, k);
        if (f < 0) {
            rc = -1;
            break;
        }
        gx_kind kind = gx_kind_of(g, f);
        if (kind == GX_NUMERIC) {
            coef = f;
            continue;
        }
        double v = 1;
        gx_ex expo = kind == GX_POWER ? gx_op(g, f, 1) : -1;
        if (expo >= 0 && gx_kind_of(g, expo) == GX_NUMERIC &&
            gx_numeric(g, expo, &v, NULL, NULL, NULL, NULL) == 0 && v < 0) {
            gx_ex base = gx_op(g, f, 0);
            gx_ex pos = base < 0 ? -1 : v == -1 ? base
                                               : gx_pow(g, base, gx_mul(g, expo, gx_integer(g, -1)));
            gx_ex scaled, k;
            if (v == -1 && pos >= 0 && readable_sum(g, pos, &scaled, &k)) {
                pos = scaled;
                scale = gx_div(g, scale, k);
            }
            int flipped = 0;
            rc = pos < 0 ? -1 : factor_item(X, pos, &den[nden], &flipped);
            if (rc == 0)
                nden++;
            sign_flips ^= flipped;
        } else {
            int flipped = 0;
            gx_ex scaled, k;
            if (readable_sum(g, f, &scaled, &k)) {
                f = scaled;
                scale = gx_mul(g, scale, k);
            }
            rc = factor_item(X, f, &num[nnum], &flipped);
            if (rc == 0)
                nnum++;
            sign_flips ^= flipped;
        }
    }
    rendered c = {0};
    if (rc == 0 && (scale < 0 || gx_is_zero(g, gx_sub(g, scale, gx_integer(g, 1))) != 1))
        coef = scale < 0 ? -1 : coef >= 0 ? gx_mul(g, coef, scale) : scale;
    if (rc == 0 && coef >= 0)
        rc = render_number(X, coef, &c);
    else if (rc == 0 && scale < 0)
        rc = -1;
    if (rc == 0) {
        qsort(num, (size_t)nnum, sizeof *num, cmp_factor);
        qsort(den, (size_t)nden, sizeof *den, cmp_factor);
        /* The coefficient splits into a numerator and a denominator (p/q), or stays whole. */
        char *cnum_t = NULL, *cden_t = NULL, *cnum_x = NULL, *cden_x = NULL;
        out->neg = c.neg ^ sign_flips;
        if (c.text) {
            const char *slash = strchr(c.text, '/');
            if (slash && c.prec == P_PROD && strncmp(c.tex, "\\frac", 5) == 0) {
                size_t nl = (size_t)(slash - c.text);
                cnum_t = malloc(nl + 1);
                if (cnum_t) {
                    memcpy(cnum_t, c.text, nl);
                    cnum_t[nl] = '\0';
                }
                cden_t = dup_str(slash + 1);
                cnum_x = dup_str(cnum_t ? cnum_t : "");
                cden_x = dup_str(slash + 1);
            } else {
                cnum_t = dup_str(c.text);
                cnum_x = dup_str(c.tex);
            }
            if (cnum_t && !strcmp(cnum_t, "1") && (nnum > 0 || !cden_t)) {
                free(cnum_t);
                free(cnum_x);
                cnum_t = cnum_x = NULL;
                if (nnum == 0 && !cden_t && nden == 0)
                    cnum_t = dup_str("1"), cnum_x = dup_str("1");
            }
        }
        int nden_items = nden + (cden_t ? 1 : 0);
        aero_buf t = {0}, x = {0};
        join_factors_text(&t, cnum_t, num, nnum, nden_items == 0);
        if (nden_items) {
            aero_buf dt = {0};
            join_factors_text(&dt, cden_t, den, nden, 0);
            char *d = xp_take(&dt);
            int paren = nden_items > 1 || (nden == 1 && den[0].r.prec == P_PROD);
            aero_buf_printf(&t, paren ? "/(%s)" : "/%s", d ? d : "");
            free(d);
            aero_buf nx = {0}, dx = {0};
            join_factors_tex(&nx, cnum_x, num, nnum, 1);
            join_factors_tex(&dx, cden_x, den, nden, 1);
            char *a = xp_take(&nx), *bb = xp_take(&dx);
            aero_buf_printf(&x, "\\frac{%s}{%s}", a ? a : "", bb ? bb : "");
            free(a);
            free(bb);
            out->prec = P_PROD;
        } else {
            join_factors_tex(&x, cnum_x, num, nnum, 1);
            int items = nnum + (cnum_t ? 1 : 0);
            out->prec = P_PROD;
            if (items == 1 && nnum == 1)
                out->prec = num[0].r.prec;
            else if (items == 1 && cnum_t)
                out->prec = c.prec;
        }
        out->text = xp_take(&t);
        out->tex = xp_take(&x);
        rc = out->text && out->tex ? 0 : -1;
        free(cnum_t);
        free(cden_t);
        free(cnum_x);
        free(cden_x);
    }
    xp_rendered_free(&c);
    if (num)
        items_free(num, nops);
    if (den)
        items_free(den, nops);
    return rc;
}

/* free_sign: the caller can carry a sign, so show the sum negated when that gives fewer minus
 * signs than plus signs (on a tie: a plus on the first term); *flipped (may be NULL when
 * free_sign is 0) says it did. */
static int render_sum(xctx *X, gx_ex e, int free_sign, int *flipped, rendered *out)
{
    if (flipped)
        *flipped = 0;
    int n = gx_nops(X->g, e);
    if (n < 1)
        return -1;
    item *terms = calloc((size_t)n, sizeof *terms);
    if (!terms)
        return -1;
    int rc = 0, negs = 0;
    for (int k = 0; k < n && rc == 0; k++) {
        gx_ex t = gx_op(X->g, e, k);
        rc = t < 0 ? -1 : xp_render(X, t, &terms[k].r);
        if (rc)
            break;
        terms[k].cls = gx_kind_of(X->g, t) == GX_NUMERIC ? 1 : 0;
        negs += terms[k].r.neg;
        /* Order by the monomial, not by its numeric coefficient. */
        const char *key = terms[k].r.text;
        const char *p = key;
        while (isdigit((unsigned char)*p))
            p++;
        terms[k].key = p > key && *p == '*' ? p + 1 : key;
    }
    if (rc) {
        items_free(terms, n);
        return -1;
    }
    /* The order does not look at signs (a canonical sum has no two terms differing only in
     * sign), so the negated sum prints in the same order. */
    qsort(terms, (size_t)n, sizeof *terms, cmp_term);
    int flip = free_sign && (2 * negs > n || (2 * negs == n && terms[0].r.neg));
    if (flipped)
        *flipped = flip;
    aero_buf t = {0}, x = {0};
    for (int k = 0; k < n; k++) {
        const rendered *r = &terms[k].r;
        int neg = r->neg ^ flip;
        if (k == 0) {
            if (neg) {
                aero_buf_puts(&t, "-");
                aero_buf_puts(&x, "-");
            }
        } else {
            aero_buf_puts(&t, neg ? " - " : " + ");
            aero_buf_puts(&x, neg ? " - " : " + ");
        }
        rendered mag = *r;
        mag.neg = 0;
        put_text(&t, &mag, P_PROD);
        put_tex(&x, &mag, P_PROD);
    }
    items_free(terms, n);
    out->neg = 0;
    out->prec = P_SUM;
    out->text = xp_take(&t);
    out->tex = xp_take(&x);
    return out->text && out->tex ? 0 : -1;
}

/* free_sign as for render_sum: an integer power of a sum may show the sum negated; *flipped is
 * then set when that negates the value (odd exponents). */
static int render_power(xctx *X, gx_ex e, int free_sign, int *flipped, rendered *out)
{
    if (flipped)
        *flipped = 0;
    gx_ex base = gx_op(X->g, e, 0), expo = gx_op(X->g, e, 1);
    if (base < 0 || expo < 0)
        return -1;
    double v = 0;
    int is_int = 0;
    long ival = 0, num = 0, den = 0;
    int numeric = gx_kind_of(X->g, expo) == GX_NUMERIC &&
                  gx_numeric(X->g, expo, &v, &is_int, &ival, &num, &den) == 0;
    if (numeric && v < 0)
        return render_product(X, e, out);
    rendered b = {0}, p = {0};
    int base_flipped = 0;
    int rc = free_sign && numeric && is_int && gx_kind_of(X->g, base) == GX_ADD
                 ? render_sum(X, base, 1, &base_flipped, &b)
                 : xp_render(X, base, &b);
    if (rc != 0) {
        xp_rendered_free(&b);
        return -1;
    }
    if (flipped)
        *flipped = base_flipped && (ival % 2 != 0);
    aero_buf t = {0}, x = {0};
    if (numeric && num == 1 && den == 2) {
        aero_buf_puts(&t, "sqrt(");
        put_text(&t, &b, P_SUM);
        aero_buf_puts(&t, ")");
        aero_buf_puts(&x, "\\sqrt{");
        put_tex(&x, &b, P_SUM);
        aero_buf_puts(&x, "}");
        out->prec = P_ATOM;
    } else if (xp_render(X, expo, &p) == 0) {
        put_text(&t, &b, P_ATOM);
        if (numeric && is_int && ival > 0) {
            aero_buf_printf(&t, "^%ld", ival);
        } else {
            aero_buf_puts(&t, "^(");
            put_text(&t, &p, P_SUM);
            aero_buf_puts(&t, ")");
        }
        put_tex(&x, &b, P_ATOM);
        aero_buf_puts(&x, "^{");
        put_tex(&x, &p, P_SUM);
        aero_buf_puts(&x, "}");
        out->prec = P_POW;
    } else {
        t.failed = 1;
    }
    xp_rendered_free(&b);
    xp_rendered_free(&p);
    out->neg = 0;
    out->text = xp_take(&t);
    out->tex = xp_take(&x);
    return out->text && out->tex ? 0 : -1;
}

/* A table lookup or partial (the shim's tab__N / tabd__N) by the table's model name:
 * CX0(alpha_deg, de_deg), and its partial with respect to argument k as
 * dCX0/dargk(alpha_deg, de_deg) (TeX: \partial CX0 / \partial x_k). */
static int render_lookup(xctx *X, gx_ex e, int table, int partial, int nargs, int first_arg,
                         rendered *out)
{
    const aero_model *m = X->m;
    const char *name = NULL;
    for (int k = 0; k < m->ntable && !name; k++)
        if (m->tables[k].tag == table)
            name = m->tables[k].name;
    if (!name || nargs < 1)
        return -1;
    rendered *args = calloc((size_t)nargs, sizeof *args);
    if (!args)
        return -1;
    int rc = 0, k = 0;
    for (; k < nargs && rc == 0; k++) {
        gx_ex a = gx_op(X->g, e, first_arg + k);
        rc = a < 0 ? -1 : xp_render(X, a, &args[k]);
    }
    aero_buf t = {0}, x = {0};
    if (rc == 0) {
        if (partial >= 0) {
            aero_buf_printf(&t, "d%s/darg%d(", name, partial + 1);
            aero_buf_puts(&x, "\\frac{\\partial ");
            xp_name_tex(name, &x);
            aero_buf_printf(&x, "}{\\partial x_{%d}}\\left(", partial + 1);
        } else {
            aero_buf_printf(&t, "%s(", name);
            xp_name_tex(name, &x);
            aero_buf_puts(&x, "\\left(");
        }
        for (int j = 0; j < nargs; j++) {
            if (j) {
                aero_buf_puts(&t, ", ");
                aero_buf_puts(&x, ", ");
            }
            put_text(&t, &args[j], P_SUM);
            put_tex(&x, &args[j], P_SUM);
        }
        aero_buf_puts(&t, ")");
        aero_buf_puts(&x, "\\right)");
    }
    for (int j = 0; j < k; j++)
        xp_rendered_free(&args[j]);
    free(args);
    if (rc) {
        free(xp_take(&t));
        free(xp_take(&x));
        return -1;
    }
    out->neg = 0;
    out->prec = P_ATOM;
    out->text = xp_take(&t);
    out->tex = xp_take(&x);
    return out->text && out->tex ? 0 : -1;
}

static int render_function(xctx *X, gx_ex e, rendered *out)
{
    static const char *const table[][3] = {
        /* GiNaC name, model language, TeX */
        {"sin", "sin", "\\sin"},      {"cos", "cos", "\\cos"},       {"tan", "tan", "\\tan"},
        {"asin", "asin", "\\arcsin"}, {"acos", "acos", "\\arccos"}, {"atan", "atan", "\\arctan"},
        {"exp", "exp", "\\exp"},      {"log", "log", "\\ln"},
        {"atan2", "atan2", "\\operatorname{atan2}"},
        {"sign", "sign", "\\operatorname{sign}"},
        {"fmin", "min", "\\min"},     {"fmax", "max", "\\max"},
    };
    int tab, partial, nargs, first_arg;
    if (gx_table_ref(X->g, e, &tab, &partial, &nargs, &first_arg) == 0)
        return render_lookup(X, e, tab, partial, nargs, first_arg, out);
    const char *gname = gx_func_name(X->g, e);
    int n = gx_nops(X->g, e);
    if (!gname || n < 0)
        return -1;
    rendered *args = calloc((size_t)(n ? n : 1), sizeof *args);
    if (!args)
        return -1;
    int rc = 0, k = 0;
    for (; k < n && rc == 0; k++) {
        gx_ex a = gx_op(X->g, e, k);
        rc = a < 0 ? -1 : xp_render(X, a, &args[k]);
    }
    aero_buf t = {0}, x = {0};
    if (rc == 0 && (!strcmp(gname, "ifpos") || !strcmp(gname, "ifnonneg")) && n == 3) {
        const char *rel = gname[2] == 'p' ? ">" : ">=";
        aero_buf_puts(&t, "if(");
        put_text(&t, &args[0], P_SUM);
        aero_buf_printf(&t, " %s 0, ", rel);
        put_text(&t, &args[1], P_SUM);
        aero_buf_puts(&t, ", ");
        put_text(&t, &args[2], P_SUM);
        aero_buf_puts(&t, ")");
        aero_buf_puts(&x, "\\begin{cases} ");
        put_tex(&x, &args[1], P_SUM);
        aero_buf_puts(&x, " & ");
        put_tex(&x, &args[0], P_SUM);
        aero_buf_printf(&x, " %s 0 \\\\ ", gname[2] == 'p' ? ">" : "\\ge");
        put_tex(&x, &args[2], P_SUM);
        aero_buf_puts(&x, " & \\text{otherwise} \\end{cases}");
    } else if (rc == 0 && !strcmp(gname, "fabs") && n == 1) {
        aero_buf_puts(&t, "abs(");
        put_text(&t, &args[0], P_SUM);
        aero_buf_puts(&t, ")");
        aero_buf_puts(&x, "\\left|");
        put_tex(&x, &args[0], P_SUM);
        aero_buf_puts(&x, "\\right|");
    } else if (rc == 0) {
        const char *tname = gname, *xname = NULL;
        for (size_t j = 0; j < sizeof table / sizeof table[0]; j++)
            if (!strcmp(table[j][0], gname)) {
                tname = table[j][1];
                xname = table[j][2];
            }
        aero_buf_printf(&t, "%s(", tname);
        if (xname)
            aero_buf_printf(&x, "%s\\left(", xname);
        else
            aero_buf_printf(&x, "\\operatorname{%s}\\left(", gname);
        for (int j = 0; j < n; j++) {
            if (j) {
                aero_buf_puts(&t, ", ");
                aero_buf_puts(&x, ", ");
            }
            put_text(&t, &args[j], P_SUM);
            put_tex(&x, &args[j], P_SUM);
        }
        aero_buf_puts(&t, ")");
        aero_buf_puts(&x, "\\right)");
    }
    for (int j = 0; j < k; j++)
        xp_rendered_free(&args[j]);
    free(args);
    if (rc) {
        free(xp_take(&t));
        free(xp_take(&x));
        return -1;
    }
    out->neg = 0;
    out->prec = P_ATOM;
    out->text = xp_take(&t);
    out->tex = xp_take(&x);
    return out->text && out->tex ? 0 : -1;
}

int xp_render(xctx *X, gx_ex e, rendered *out)
{
    memset(out, 0, sizeof *out);
    switch (gx_kind_of(X->g, e)) {
    case GX_NUMERIC: return render_number(X, e, out);
    case GX_SYMBOL: return render_symbol(X, e, out);
    case GX_ADD: return render_sum(X, e, 0, NULL, out);
    case GX_MUL: return render_product(X, e, out);
    case GX_POWER: return render_power(X, e, 0, NULL, out);
    case GX_FUNCTION: return render_function(X, e, out);
    default:
        out->text = gx_to_text(X->g, e);
        out->tex = gx_to_latex(X->g, e);
        out->prec = P_SUM;
        return out->text && out->tex ? 0 : -1;
    }
}

/* The full text (latex 0) or TeX (1) of e, sign included. */
char *xp_print_ex(xctx *X, gx_ex e, int latex)
{
    rendered r;
    /* Exact numbers and primitive powers of sums (see gx_exact): the same form in every run. */
    e = e >= 0 ? gx_exact(X->g, e) : -1;
    if (e < 0 || xp_render(X, e, &r) != 0) {
        xp_rendered_free(&r);
        return NULL;
    }
    aero_buf b = {0};
    if (latex)
        put_tex(&b, &r, 0);
    else
        put_text(&b, &r, 0);
    xp_rendered_free(&r);
    return xp_take(&b);
}

char *aero_explain_print(aero_model *m, const aero_derived *dv, gx_ex e, int latex)
{
    if (!m || !m->gx)
        return NULL;
    xctx X;
    char *s = xctx_init(&X, m, dv) == 0 ? xp_print_ex(&X, e, latex) : NULL;
    xctx_free(&X);
    return s;
}
