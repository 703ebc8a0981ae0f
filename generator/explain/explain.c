/* explain.c - the derivation report: every named derivative as a chain-rule form, in general and simplified at a point. */
#include <ctype.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "explain/explain.h"
#include "front/expr.h"
#include "front/front.h"
#include "core/core.h"

/* ---- growing strings ------------------------------------------------------------------------ */

typedef struct sbuf {
    char *s;
    size_t len, cap;
    int failed;
} sbuf;

static void sb_addn(sbuf *b, const char *s, size_t n)
{
    if (b->failed)
        return;
    if (b->len + n + 1 > b->cap) {
        size_t cap = b->cap ? b->cap : 64;
        while (cap < b->len + n + 1)
            cap *= 2;
        char *p = realloc(b->s, cap);
        if (!p) {
            b->failed = 1;
            return;
        }
        b->s = p;
        b->cap = cap;
    }
    memcpy(b->s + b->len, s, n);
    b->len += n;
    b->s[b->len] = '\0';
}

static void sb_add(sbuf *b, const char *s)
{
    sb_addn(b, s, strlen(s));
}

static void sb_printf(sbuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void sb_printf(sbuf *b, const char *fmt, ...)
{
    char small[256];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(small, sizeof small, fmt, ap);
    va_end(ap);
    if (n < 0) {
        b->failed = 1;
        return;
    }
    if ((size_t)n < sizeof small) {
        sb_addn(b, small, (size_t)n);
        return;
    }
    char *big = malloc((size_t)n + 1);
    if (!big) {
        b->failed = 1;
        return;
    }
    va_start(ap, fmt);
    vsnprintf(big, (size_t)n + 1, fmt, ap);
    va_end(ap);
    sb_addn(b, big, (size_t)n);
    free(big);
}

/* The string (never NULL unless memory ran out), owned by the caller. */
static char *sb_take(sbuf *b)
{
    if (!b->failed && !b->s)
        sb_addn(b, "", 0);
    if (b->failed) {
        free(b->s);
        b->s = NULL;
    }
    char *s = b->s;
    b->s = NULL;
    b->len = b->cap = 0;
    return s;
}

static char *dup_str(const char *s)
{
    size_t n = strlen(s) + 1;
    char *p = malloc(n);
    if (p)
        memcpy(p, s, n);
    return p;
}

/* ---- the context of one report -------------------------------------------------------------- */

typedef struct xctx {
    aero_model *m;
    const aero_derived *dv;
    gx_ctx *g;
    /* Per derivative temporary: the definition and the column (diff.c's numbering: states,
     * xdots, inputs) it is the derivative of; -1 when its name does not say. */
    int ntemp;
    int *temp_def, *temp_col;
    /* The point: every state, xdot and input symbol with its value expression, then the
     * parameter overrides (applied second, so state values written with parameters see them). */
    const aero_point *pt;
    int nvar;
    gx_ex *var_sym, *var_val;
    int nover;
    gx_ex *over_sym, *over_val;
    double *param_value;  /* np: the default, or the point's override */
    int sign_assumption;
} xctx;

static void xctx_free(xctx *X)
{
    free(X->temp_def);
    free(X->temp_col);
    free(X->var_sym);
    free(X->var_val);
    free(X->over_sym);
    free(X->over_val);
    free(X->param_value);
}

static void column_label(const aero_model *m, int col, sbuf *b)
{
    if (col < m->nx)
        sb_add(b, m->states[col].name);
    else if (col < 2 * m->nx)
        sb_printf(b, "%sdot", m->states[col - m->nx].name);
    else
        sb_add(b, m->inputs[col - 2 * m->nx].name);
}

/* diff.c names a temporary d_<def>_<column label>, with _<n> appended on a clash. */
static int name_is_temp_of(const char *name, const char *def, const char *label)
{
    size_t nd = strlen(def), nl = strlen(label);
    if (strncmp(name, "d_", 2) || strncmp(name + 2, def, nd) || name[2 + nd] != '_' ||
        strncmp(name + 3 + nd, label, nl))
        return 0;
    const char *rest = name + 3 + nd + nl;
    if (!*rest)
        return 1;
    if (*rest++ != '_' || !*rest)
        return 0;
    for (; *rest; rest++)
        if (!isdigit((unsigned char)*rest))
            return 0;
    return 1;
}

static int map_temps(xctx *X)
{
    const aero_model *m = X->m;
    X->ntemp = X->dv ? X->dv->ntemp : 0;
    X->temp_def = malloc((size_t)(X->ntemp ? X->ntemp : 1) * sizeof *X->temp_def);
    X->temp_col = malloc((size_t)(X->ntemp ? X->ntemp : 1) * sizeof *X->temp_col);
    if (!X->temp_def || !X->temp_col)
        return -1;
    int ncol = 2 * m->nx + m->nu;
    char **labels = calloc((size_t)(ncol ? ncol : 1), sizeof *labels);
    if (!labels)
        return -1;
    int rc = 0;
    for (int c = 0; c < ncol && rc == 0; c++) {
        sbuf b = {0};
        column_label(m, c, &b);
        labels[c] = sb_take(&b);
        if (!labels[c])
            rc = -1;
    }
    for (int k = 0; k < X->ntemp && rc == 0; k++) {
        X->temp_def[k] = X->temp_col[k] = -1;
        const char *name = gx_symbol_name(X->g, X->dv->dtemp_sym[k]);
        for (int d = 0; name && d < m->ndef && X->temp_def[k] < 0; d++)
            for (int c = 0; c < ncol; c++)
                if (name_is_temp_of(name, m->defs[d].var.name, labels[c])) {
                    X->temp_def[k] = d;
                    X->temp_col[k] = c;
                    break;
                }
    }
    for (int c = 0; c < ncol; c++)
        free(labels[c]);
    free(labels);
    return rc;
}

static int xctx_init(xctx *X, aero_model *m, const aero_derived *dv)
{
    memset(X, 0, sizeof *X);
    X->m = m;
    X->dv = dv;
    X->g = m->gx;
    X->sign_assumption = 1;
    X->param_value = malloc((size_t)(m->np ? m->np : 1) * sizeof *X->param_value);
    if (!X->param_value)
        return -1;
    for (int i = 0; i < m->np; i++)
        X->param_value[i] = m->params[i].value;
    return map_temps(X);
}

/* ---- TeX names of identifiers --------------------------------------------------------------- */

static int is_greek(const char *w, size_t n)
{
    static const char *const names[] = {
        "alpha", "beta", "gamma", "delta", "epsilon", "zeta", "eta", "theta", "iota", "kappa",
        "lambda", "mu", "nu", "xi", "pi", "rho", "sigma", "tau", "upsilon", "phi", "chi", "psi",
        "omega", "Gamma", "Delta", "Theta", "Lambda", "Xi", "Pi", "Sigma", "Upsilon", "Phi",
        "Psi", "Omega"};
    for (size_t k = 0; k < sizeof names / sizeof names[0]; k++)
        if (strlen(names[k]) == n && !strncmp(names[k], w, n))
            return 1;
    return 0;
}

/* One word (no '_'). Returns 1 when the TeX ends in a subscript (so a further subscript needs
 * braces around it). */
static int word_tex(const char *w, size_t n, sbuf *b)
{
    if (n == 0)
        return 0;
    if (is_greek(w, n)) {
        sb_addn(b, "\\", 1);
        sb_addn(b, w, n);
        return 0;
    }
    static const char *const accents[][2] = {{"dot", "\\dot"}, {"hat", "\\hat"}, {"bar", "\\bar"}};
    for (size_t k = 0; k < 3; k++)
        if (n > 3 && !strncmp(w + n - 3, accents[k][0], 3) &&
            (n - 3 == 1 || is_greek(w, n - 3) ||
             (n > 6 && (!strncmp(w + n - 6, "dot", 3) || !strncmp(w + n - 6, "hat", 3))))) {
            sb_printf(b, "%s{", accents[k][1]);
            word_tex(w, n - 3, b);
            sb_add(b, "}");
            return 0;
        }
    size_t letters = 0;
    while (letters < n && isalpha((unsigned char)w[letters]))
        letters++;
    int digits_only = letters > 0 && letters < n;
    for (size_t k = letters; k < n; k++)
        if (!isdigit((unsigned char)w[k]))
            digits_only = 0;
    if (digits_only) {
        sbuf head = {0};
        int sub = word_tex(w, letters, &head);
        char *h = sb_take(&head);
        if (sub)
            sb_printf(b, "{%s}", h ? h : "");
        else
            sb_add(b, h ? h : "");
        free(h);
        sb_add(b, "_{");
        sb_addn(b, w + letters, n - letters);
        sb_add(b, "}");
        return 1;
    }
    if (n == 1) {
        sb_addn(b, w, 1);
        return 0;
    }
    /* Ix, Ixz, Fz: a capital with axis letters. */
    int axes = isupper((unsigned char)w[0]) && n <= 3;
    for (size_t k = 1; k < n && axes; k++)
        axes = w[k] == 'x' || w[k] == 'y' || w[k] == 'z';
    if (axes) {
        sb_addn(b, w, 1);
        sb_add(b, "_{");
        sb_addn(b, w + 1, n - 1);
        sb_add(b, "}");
        return 1;
    }
    /* de, da, dr, dT: control deflections. */
    if (n == 2 && w[0] == 'd' && isalpha((unsigned char)w[1])) {
        sb_printf(b, "\\delta_{%c}", w[1]);
        return 1;
    }
    sb_add(b, "\\mathrm{");
    sb_addn(b, w, n);
    sb_add(b, "}");
    return 0;
}

/* An identifier: words split at '_' become subscripts; a coefficient CL0, Cm_q, CD_alpha becomes
 * C_{L_{0}}, C_{m_{q}}, C_{D_{\alpha}}: its letter after C, and the rest as the letter's subscript. */
static void name_tex(const char *name, sbuf *b)
{
    const char *us = strchr(name, '_');
    size_t nhead = us ? (size_t)(us - name) : strlen(name);
    int coefficient = nhead >= 2 && name[0] == 'C' && !is_greek(name, nhead) &&
                      (isupper((unsigned char)name[1]) || name[1] == 'l' || name[1] == 'm' ||
                       name[1] == 'n');
    sbuf subs = {0};
    if (coefficient && nhead > 2)
        word_tex(name + 2, nhead - 2, &subs);
    for (const char *p = us; p && *p;) {
        p++;
        const char *q = strchr(p, '_');
        size_t n = q ? (size_t)(q - p) : strlen(p);
        if (n) {
            if (subs.len)
                sb_add(&subs, ",");
            word_tex(p, n, &subs);
        }
        p = q;
    }
    char *s = sb_take(&subs);
    if (coefficient) {
        if (s && *s)
            sb_printf(b, "C_{%c_{%s}}", name[1], s);
        else
            sb_printf(b, "C_{%c}", name[1]);
    } else {
        sbuf head = {0};
        int sub = word_tex(name, nhead, &head);
        char *h = sb_take(&head);
        if (s && *s)
            sb_printf(b, sub ? "{%s}_{%s}" : "%s_{%s}", h ? h : "", s);
        else
            sb_add(b, h ? h : "");
        free(h);
    }
    free(s);
}

static void column_tex(const aero_model *m, int col, sbuf *b)
{
    if (col < m->nx) {
        name_tex(m->states[col].name, b);
    } else if (col < 2 * m->nx) {
        sb_add(b, "\\dot{");
        name_tex(m->states[col - m->nx].name, b);
        sb_add(b, "}");
    } else {
        name_tex(m->inputs[col - 2 * m->nx].name, b);
    }
}

/* ---- canonical printing --------------------------------------------------------------------- */

/* Precedence of what a rendering shows outermost. */
enum { P_SUM = 1, P_NEG = 2, P_PROD = 3, P_POW = 4, P_ATOM = 5 };

/* The magnitude of an expression in text and TeX; neg: the expression is minus that. */
typedef struct rendered {
    char *text, *tex;
    int neg, prec;
} rendered;

static void rendered_free(rendered *r)
{
    free(r->text);
    free(r->tex);
    r->text = r->tex = NULL;
}

static int render(xctx *X, gx_ex e, rendered *out);
static int render_sum(xctx *X, gx_ex e, int free_sign, int *flipped, rendered *out);
static int render_power(xctx *X, gx_ex e, int free_sign, int *flipped, rendered *out);

/* Shortest decimal that reads back as the same double. */
static void format_double(double v, char *buf, size_t size)
{
    for (int p = 1; p <= 17; p++) {
        snprintf(buf, size, "%.*g", p, v);
        if (strtod(buf, NULL) == v)
            return;
    }
}

static int render_number(xctx *X, gx_ex e, rendered *out)
{
    double v;
    int is_int;
    long ival, num, den;
    if (gx_numeric(X->g, e, &v, &is_int, &ival, &num, &den) != 0)
        return -1;
    sbuf t = {0}, x = {0};
    out->prec = P_ATOM;
    if (is_int) {
        out->neg = ival < 0;
        sb_printf(&t, "%lu", ival < 0 ? 0UL - (unsigned long)ival : (unsigned long)ival);
        sb_add(&x, t.s ? t.s : "");
    } else if (den > 0) {
        out->neg = num < 0;
        unsigned long a = num < 0 ? 0UL - (unsigned long)num : (unsigned long)num;
        sb_printf(&t, "%lu/%ld", a, den);
        sb_printf(&x, "\\frac{%lu}{%ld}", a, den);
        out->prec = P_PROD;
    } else if (num == 0 && den == 0 && gx_kind_of(X->g, e) == GX_NUMERIC && v == v) {
        /* A float, or an exact number too large for a long: GiNaC prints both exactly. */
        char *gt = gx_to_text(X->g, e);
        int exact = gt && !strchr(gt, '.') && !strchr(gt, 'E') && !strchr(gt, 'e');
        out->neg = v < 0;
        if (exact) {
            sb_add(&t, gt + (gt[0] == '-'));
            char *gl = gx_to_latex(X->g, e);
            sb_add(&x, gl ? gl + (gl[0] == '-') : t.s ? t.s : "");
            free(gl);
            if (strchr(gt, '/'))
                out->prec = P_PROD;
        } else {
            char buf[40];
            format_double(v < 0 ? -v : v, buf, sizeof buf);
            sb_add(&t, buf);
            char *ex = strchr(buf, 'e');
            if (ex) {
                *ex = '\0';
                sb_printf(&x, "%s \\cdot 10^{%d}", buf, atoi(ex + 1));
                out->prec = P_PROD;
            } else {
                sb_add(&x, buf);
            }
        }
        free(gt);
    } else {
        return -1;
    }
    out->text = sb_take(&t);
    out->tex = sb_take(&x);
    return out->text && out->tex ? 0 : -1;
}

static int render_symbol(xctx *X, gx_ex e, rendered *out)
{
    const aero_model *m = X->m;
    int id = gx_symbol_id(X->g, e);
    const char *own = gx_symbol_name(X->g, e);
    if (id < 0 || !own)
        return -1;
    sbuf t = {0}, x = {0};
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
        sb_printf(&t, "der(%s)", m->states[r.index].name);
        sb_add(&x, "\\dot{");
        name_tex(m->states[r.index].name, &x);
        sb_add(&x, "}");
    } else if (r.role == AERO_ROLE_DTEMP && r.index >= 0 && r.index < X->ntemp &&
               X->temp_def[r.index] >= 0) {
        int d = X->temp_def[r.index], c = X->temp_col[r.index];
        sb_printf(&t, "(d%s/d", m->defs[d].var.name);
        column_label(m, c, &t);
        sb_add(&t, ")");
        sb_add(&x, "\\frac{\\partial ");
        name_tex(m->defs[d].var.name, &x);
        sb_add(&x, "}{\\partial ");
        column_tex(m, c, &x);
        sb_add(&x, "}");
    } else {
        sb_add(&t, name);
        name_tex(name, &x);
    }
    out->neg = 0;
    out->prec = P_ATOM;
    out->text = sb_take(&t);
    out->tex = sb_take(&x);
    return out->text && out->tex ? 0 : -1;
}

/* Text and TeX of r with its sign, in parentheses when its precedence is below min_prec. */
static void put_text(sbuf *b, const rendered *r, int min_prec)
{
    int prec = r->neg ? P_NEG : r->prec, wrap = prec < min_prec;
    if (wrap)
        sb_add(b, "(");
    if (r->neg)
        sb_add(b, "-");
    sb_add(b, r->text);
    if (wrap)
        sb_add(b, ")");
}

static void put_tex(sbuf *b, const rendered *r, int min_prec)
{
    int prec = r->neg ? P_NEG : r->prec, wrap = prec < min_prec;
    if (wrap)
        sb_add(b, "\\left(");
    if (r->neg)
        sb_add(b, "-");
    sb_add(b, r->tex);
    if (wrap)
        sb_add(b, "\\right)");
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
        rendered_free(&it[k].r);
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
    return render(X, e, &it->r);
}

/* alone: a single factor that needs no parentheses where it goes (the whole magnitude, or a
 * numerator or denominator of \frac). */
static void join_factors_text(sbuf *b, const char *coef, item *f, int n, int alone)
{
    int first = 1;
    if (coef) {
        sb_add(b, coef);
        first = 0;
    }
    for (int k = 0; k < n; k++) {
        if (!first)
            sb_add(b, "*");
        put_text(b, &f[k].r, alone && !coef && n == 1 ? P_SUM : P_PROD);
        first = 0;
    }
    if (first)
        sb_add(b, "1");
}

static void join_factors_tex(sbuf *b, const char *coef, item *f, int n, int alone)
{
    int first = 1;
    if (coef) {
        sb_add(b, coef);
        first = 0;
    }
    for (int k = 0; k < n; k++) {
        int min_prec = alone && !coef && n == 1 ? P_SUM : P_PROD;
        int wrapped = (f[k].r.neg ? P_NEG : f[k].r.prec) < min_prec;
        if (!first)
            sb_add(b, !wrapped && isdigit((unsigned char)f[k].r.tex[0]) ? " \\cdot " : " ");
        put_tex(b, &f[k].r, min_prec);
        first = 0;
    }
    if (first)
        sb_add(b, "1");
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
    gx_ex coef = -1;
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
            int flipped = 0;
            rc = pos < 0 ? -1 : factor_item(X, pos, &den[nden], &flipped);
            if (rc == 0)
                nden++;
            sign_flips ^= flipped;
        } else {
            int flipped = 0;
            rc = factor_item(X, f, &num[nnum], &flipped);
            if (rc == 0)
                nnum++;
            sign_flips ^= flipped;
        }
    }
    rendered c = {0};
    if (rc == 0 && coef >= 0)
        rc = render_number(X, coef, &c);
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
        sbuf t = {0}, x = {0};
        join_factors_text(&t, cnum_t, num, nnum, nden_items == 0);
        if (nden_items) {
            sbuf dt = {0};
            join_factors_text(&dt, cden_t, den, nden, 0);
            char *d = sb_take(&dt);
            int paren = nden_items > 1 || (nden == 1 && den[0].r.prec == P_PROD);
            sb_printf(&t, paren ? "/(%s)" : "/%s", d ? d : "");
            free(d);
            sbuf nx = {0}, dx = {0};
            join_factors_tex(&nx, cnum_x, num, nnum, 1);
            join_factors_tex(&dx, cden_x, den, nden, 1);
            char *a = sb_take(&nx), *bb = sb_take(&dx);
            sb_printf(&x, "\\frac{%s}{%s}", a ? a : "", bb ? bb : "");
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
        out->text = sb_take(&t);
        out->tex = sb_take(&x);
        rc = out->text && out->tex ? 0 : -1;
        free(cnum_t);
        free(cden_t);
        free(cnum_x);
        free(cden_x);
    }
    rendered_free(&c);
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
        rc = t < 0 ? -1 : render(X, t, &terms[k].r);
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
    sbuf t = {0}, x = {0};
    for (int k = 0; k < n; k++) {
        const rendered *r = &terms[k].r;
        int neg = r->neg ^ flip;
        if (k == 0) {
            if (neg) {
                sb_add(&t, "-");
                sb_add(&x, "-");
            }
        } else {
            sb_add(&t, neg ? " - " : " + ");
            sb_add(&x, neg ? " - " : " + ");
        }
        rendered mag = *r;
        mag.neg = 0;
        put_text(&t, &mag, P_PROD);
        put_tex(&x, &mag, P_PROD);
    }
    items_free(terms, n);
    out->neg = 0;
    out->prec = P_SUM;
    out->text = sb_take(&t);
    out->tex = sb_take(&x);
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
                 : render(X, base, &b);
    if (rc != 0) {
        rendered_free(&b);
        return -1;
    }
    if (flipped)
        *flipped = base_flipped && (ival % 2 != 0);
    sbuf t = {0}, x = {0};
    if (numeric && num == 1 && den == 2) {
        sb_add(&t, "sqrt(");
        put_text(&t, &b, P_SUM);
        sb_add(&t, ")");
        sb_add(&x, "\\sqrt{");
        put_tex(&x, &b, P_SUM);
        sb_add(&x, "}");
        out->prec = P_ATOM;
    } else if (render(X, expo, &p) == 0) {
        put_text(&t, &b, P_ATOM);
        if (numeric && is_int && ival > 0) {
            sb_printf(&t, "^%ld", ival);
        } else {
            sb_add(&t, "^(");
            put_text(&t, &p, P_SUM);
            sb_add(&t, ")");
        }
        put_tex(&x, &b, P_ATOM);
        sb_add(&x, "^{");
        put_tex(&x, &p, P_SUM);
        sb_add(&x, "}");
        out->prec = P_POW;
    } else {
        t.failed = 1;
    }
    rendered_free(&b);
    rendered_free(&p);
    out->neg = 0;
    out->text = sb_take(&t);
    out->tex = sb_take(&x);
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
        rc = a < 0 ? -1 : render(X, a, &args[k]);
    }
    sbuf t = {0}, x = {0};
    if (rc == 0) {
        if (partial >= 0) {
            sb_printf(&t, "d%s/darg%d(", name, partial + 1);
            sb_add(&x, "\\frac{\\partial ");
            name_tex(name, &x);
            sb_printf(&x, "}{\\partial x_{%d}}\\left(", partial + 1);
        } else {
            sb_printf(&t, "%s(", name);
            name_tex(name, &x);
            sb_add(&x, "\\left(");
        }
        for (int j = 0; j < nargs; j++) {
            if (j) {
                sb_add(&t, ", ");
                sb_add(&x, ", ");
            }
            put_text(&t, &args[j], P_SUM);
            put_tex(&x, &args[j], P_SUM);
        }
        sb_add(&t, ")");
        sb_add(&x, "\\right)");
    }
    for (int j = 0; j < k; j++)
        rendered_free(&args[j]);
    free(args);
    if (rc) {
        free(sb_take(&t));
        free(sb_take(&x));
        return -1;
    }
    out->neg = 0;
    out->prec = P_ATOM;
    out->text = sb_take(&t);
    out->tex = sb_take(&x);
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
        rc = a < 0 ? -1 : render(X, a, &args[k]);
    }
    sbuf t = {0}, x = {0};
    if (rc == 0 && (!strcmp(gname, "ifpos") || !strcmp(gname, "ifnonneg")) && n == 3) {
        const char *rel = gname[2] == 'p' ? ">" : ">=";
        sb_add(&t, "if(");
        put_text(&t, &args[0], P_SUM);
        sb_printf(&t, " %s 0, ", rel);
        put_text(&t, &args[1], P_SUM);
        sb_add(&t, ", ");
        put_text(&t, &args[2], P_SUM);
        sb_add(&t, ")");
        sb_add(&x, "\\begin{cases} ");
        put_tex(&x, &args[1], P_SUM);
        sb_add(&x, " & ");
        put_tex(&x, &args[0], P_SUM);
        sb_printf(&x, " %s 0 \\\\ ", gname[2] == 'p' ? ">" : "\\ge");
        put_tex(&x, &args[2], P_SUM);
        sb_add(&x, " & \\text{otherwise} \\end{cases}");
    } else if (rc == 0 && !strcmp(gname, "fabs") && n == 1) {
        sb_add(&t, "abs(");
        put_text(&t, &args[0], P_SUM);
        sb_add(&t, ")");
        sb_add(&x, "\\left|");
        put_tex(&x, &args[0], P_SUM);
        sb_add(&x, "\\right|");
    } else if (rc == 0) {
        const char *tname = gname, *xname = NULL;
        for (size_t j = 0; j < sizeof table / sizeof table[0]; j++)
            if (!strcmp(table[j][0], gname)) {
                tname = table[j][1];
                xname = table[j][2];
            }
        sb_printf(&t, "%s(", tname);
        if (xname)
            sb_printf(&x, "%s\\left(", xname);
        else
            sb_printf(&x, "\\operatorname{%s}\\left(", gname);
        for (int j = 0; j < n; j++) {
            if (j) {
                sb_add(&t, ", ");
                sb_add(&x, ", ");
            }
            put_text(&t, &args[j], P_SUM);
            put_tex(&x, &args[j], P_SUM);
        }
        sb_add(&t, ")");
        sb_add(&x, "\\right)");
    }
    for (int j = 0; j < k; j++)
        rendered_free(&args[j]);
    free(args);
    if (rc) {
        free(sb_take(&t));
        free(sb_take(&x));
        return -1;
    }
    out->neg = 0;
    out->prec = P_ATOM;
    out->text = sb_take(&t);
    out->tex = sb_take(&x);
    return out->text && out->tex ? 0 : -1;
}

static int render(xctx *X, gx_ex e, rendered *out)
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
static char *print_ex(xctx *X, gx_ex e, int latex)
{
    rendered r;
    if (render(X, e, &r) != 0) {
        rendered_free(&r);
        return NULL;
    }
    sbuf b = {0};
    if (latex)
        put_tex(&b, &r, 0);
    else
        put_text(&b, &r, 0);
    rendered_free(&r);
    return sb_take(&b);
}

/* ---- simplification ------------------------------------------------------------------------- */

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
        if (gx_numeric(g, coef, NULL, &is_int, &ival, &num, &den) != 0 || den <= 0)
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
            char *text = print_ex(X, p, 0);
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
static int param_numeric(xctx *X, gx_ex e, double *v)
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
    if (param_numeric(X, e, &v) != 0)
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
            if (value_sign(X, kx) <= 0 || param_numeric(X, a, &av) != 0 ||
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

static gx_ex apply_sign_assumption(xctx *X, gx_ex e)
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
    char *t = e >= 0 ? print_ex(X, e, 0) : NULL;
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
static gx_ex simplest(xctx *X, gx_ex e, int at_point)
{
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

/* ---- the point ------------------------------------------------------------------------------ */

static const aero_point *find_point(const aero_model *m, const char *name)
{
    if (!name)
        return m->npoint > 0 ? &m->points[0] : NULL;
    for (int k = 0; k < m->npoint; k++)
        if (!strcmp(m->points[k].name, name))
            return &m->points[k];
    return NULL;
}

/* The point's value expressions (parameters symbolic) for every state, xdot (0) and input. */
static int setup_point(xctx *X, const aero_point *pt, aero_diag *d)
{
    aero_model *m = X->m;
    gx_ctx *g = X->g;
    X->pt = pt;
    int nvar = 2 * m->nx + m->nu;
    X->var_sym = malloc((size_t)(nvar ? nvar : 1) * sizeof *X->var_sym);
    X->var_val = malloc((size_t)(nvar ? nvar : 1) * sizeof *X->var_val);
    X->over_sym = malloc((size_t)(pt->n ? pt->n : 1) * sizeof *X->over_sym);
    X->over_val = malloc((size_t)(pt->n ? pt->n : 1) * sizeof *X->over_val);
    gx_ex zero = gx_integer(g, 0);
    if (!X->var_sym || !X->var_val || !X->over_sym || !X->over_val || zero < 0)
        return -1;
    for (int i = 0; i < m->nx; i++) {
        X->var_sym[i] = m->states[i].sym;
        X->var_sym[m->nx + i] = m->xdots[i].sym;
    }
    for (int i = 0; i < m->nu; i++)
        X->var_sym[2 * m->nx + i] = m->inputs[i].sym;
    for (int k = 0; k < nvar; k++)
        X->var_val[k] = zero;
    X->nvar = nvar;
    for (int e = 0; e < pt->n; e++) {
        const aero_point_entry *en = &pt->entries[e];
        expr_info info;
        gx_ex v = -1;
        if (expr_check(&en->src, d, &info) == 0) {
            v = gx_parse(g, info.gx_text);
            expr_info_free(&info);
        }
        if (v < 0) {
            aero_error(d, en->loc, "cannot read the value of '%s' in point '%s': %s", en->name,
                       pt->name, gx_last_error(g, NULL, NULL));
            return -1;
        }
        switch (en->target.role) {
        case AERO_ROLE_STATE: X->var_val[en->target.index] = v; break;
        case AERO_ROLE_INPUT: X->var_val[2 * m->nx + en->target.index] = v; break;
        case AERO_ROLE_PARAM:
            X->over_sym[X->nover] = m->params[en->target.index].sym;
            X->over_val[X->nover++] = v;
            X->param_value[en->target.index] = en->value;
            break;
        default:
            aero_error(d, en->loc, "internal: point entry '%s' sets neither a state, an input "
                       "nor a parameter", en->name);
            return -1;
        }
    }
    return 0;
}

/* e at the point: substituted, then simplified. -1 when it is undefined there (or GiNaC
 * failed); the message is in gx_last_error. */
static gx_ex at_point(xctx *X, gx_ex e)
{
    gx_ex r = gx_subs(X->g, e, X->nvar, X->var_sym, X->var_val);
    if (r >= 0 && X->nover)
        r = gx_subs(X->g, r, X->nover, X->over_sym, X->over_val);
    if (r >= 0 && X->sign_assumption)
        r = apply_sign_assumption(X, r);
    return r < 0 ? -1 : simplest(X, r, 1);
}

/* ---- the derivatives ------------------------------------------------------------------------ */

/* Blocks in report order; the y blocks only with outputs. */
enum { B_FX, B_FXD, B_FU, B_YX, B_YXD, B_YU, NBLOCK };

typedef struct dentry {
    char *name;
    int block, row, col;
} dentry;

static const aero_var *col_var(const aero_model *m, int block, int col)
{
    return block == B_FU || block == B_YU ? &m->inputs[col] : &m->states[col];
}

static char *entry_name(const aero_model *m, int block, int row, int col)
{
    if (block <= B_FU)
        return aero_derivative_name(m, row, block == B_FX ? AERO_ROLE_STATE
                                            : block == B_FXD ? AERO_ROLE_XDOT : AERO_ROLE_INPUT,
                                    col);
    sbuf b = {0};
    sb_printf(&b, "%s_%s%s", m->defs[m->outputs[row]].var.name, col_var(m, block, col)->name,
              block == B_YXD ? "dot" : "");
    return sb_take(&b);
}

static gx_ex *block_of(const aero_derived *dv, int block)
{
    gx_ex *const blocks[NBLOCK] = {dv->fx, dv->fxd, dv->fu, dv->yx, dv->yxd, dv->yu};
    return blocks[block];
}

static gx_ex entry_chain(const aero_model *m, const aero_derived *dv, const dentry *en)
{
    int rows = en->block <= B_FU ? m->nx : m->ny;
    return block_of(dv, en->block)[en->row + en->col * rows];
}

/* The variable the entry differentiates by. */
static gx_ex entry_var(const aero_model *m, const dentry *en)
{
    if (en->block == B_FXD || en->block == B_YXD)
        return m->xdots[en->col].sym;
    return col_var(m, en->block, en->col)->sym;
}

static void entries_free(dentry *es, int n)
{
    for (int k = 0; es && k < n; k++)
        free(es[k].name);
    free(es);
}

/* Every (block, row, col) of f (and of y when with_outputs), in report order: by equation (or
 * output), then states, xdots, inputs. nonzero_only: skip structural zeros. */
static int list_entries(const aero_model *m, const aero_derived *dv, int with_outputs,
                        int nonzero_only, dentry **out, int *nout)
{
    int cap = (m->nx + (with_outputs ? m->ny : 0)) * (2 * m->nx + m->nu);
    dentry *es = calloc((size_t)(cap ? cap : 1), sizeof *es);
    int n = 0;
    if (!es)
        return -1;
    for (int part = 0; part < (with_outputs ? 2 : 1); part++) {
        int rows = part == 0 ? m->nx : m->ny;
        for (int row = 0; row < rows; row++)
            for (int b = part * 3; b < part * 3 + 3; b++) {
                int cols = b == B_FU || b == B_YU ? m->nu : m->nx;
                for (int col = 0; col < cols; col++) {
                    dentry en = {NULL, b, row, col};
                    if (nonzero_only && gx_is_zero(m->gx, entry_chain(m, dv, &en)))
                        continue;
                    en.name = entry_name(m, b, row, col);
                    if (!en.name) {
                        entries_free(es, n);
                        return -1;
                    }
                    es[n++] = en;
                }
            }
    }
    *out = es;
    *nout = n;
    return 0;
}

/* The equation's right-hand side (or the output) with every definition expanded: cached per
 * row, since each row is differentiated by every column. */
typedef struct row_cache {
    gx_ex *f, *y;
} row_cache;

static gx_ex expanded_row(aero_model *m, const aero_derived *dv, row_cache *rc, const dentry *en)
{
    int is_f = en->block <= B_FU;
    gx_ex *slot = is_f ? &rc->f[en->row] : &rc->y[en->row];
    if (*slot < 0)
        *slot = aero_expand_defs(m, is_f ? dv->f[en->row] : dv->y[en->row]);
    return *slot;
}

static int row_cache_init(const aero_model *m, row_cache *rc)
{
    rc->f = malloc((size_t)(m->nx ? m->nx : 1) * sizeof *rc->f);
    rc->y = malloc((size_t)(m->ny ? m->ny : 1) * sizeof *rc->y);
    if (!rc->f || !rc->y)
        return -1;
    for (int i = 0; i < m->nx; i++)
        rc->f[i] = -1;
    for (int i = 0; i < m->ny; i++)
        rc->y[i] = -1;
    return 0;
}

static void row_cache_free(row_cache *rc)
{
    free(rc->f);
    free(rc->y);
}

static gx_ex entry_general(aero_model *m, const aero_derived *dv, row_cache *rc, const dentry *en)
{
    gx_ex full = expanded_row(m, dv, rc, en);
    return full < 0 ? -1 : gx_diff(m->gx, full, entry_var(m, en));
}

/* ---- the report ----------------------------------------------------------------------------- */

typedef struct report {
    xctx *X;
    const aero_explain_options *opt;
    int md;
    sbuf out;
    aero_diag *d;
} report;

/* TeX of the entry's name: X_{u}, M_{\dot{w}}, \alpha_{u}. */
static void entry_name_tex(const aero_model *m, const dentry *en, sbuf *b)
{
    const char *var = col_var(m, en->block, en->col)->name;
    size_t nl = strlen(en->name) - strlen(var) - 1 - (en->block == B_FXD || en->block == B_YXD ? 3 : 0);
    char *letter = malloc(nl + 1);
    if (!letter) {
        b->failed = 1;
        return;
    }
    memcpy(letter, en->name, nl);
    letter[nl] = '\0';
    sbuf l = {0};
    name_tex(letter, &l);
    char *lt = sb_take(&l);
    int has_sub = lt && strchr(lt, '_') != NULL;
    sb_printf(b, has_sub ? "{%s}_{" : "%s_{", lt ? lt : "");
    column_tex(m, en->block == B_FXD || en->block == B_YXD ? m->nx + en->col
                  : en->block == B_FU || en->block == B_YU ? 2 * m->nx + en->col : en->col, b);
    sb_add(b, "}");
    free(lt);
    free(letter);
}

/* What the entry is the derivative of, and by what: "der(u)" / "u" and their TeX. */
static void entry_meaning(const aero_model *m, const dentry *en, int latex, sbuf *b)
{
    int is_f = en->block <= B_FU;
    int col = en->block == B_FXD || en->block == B_YXD ? m->nx + en->col
              : en->block == B_FU || en->block == B_YU ? 2 * m->nx + en->col : en->col;
    if (!latex) {
        if (is_f)
            sb_printf(b, "d der(%s) / d ", m->states[en->row].name);
        else
            sb_printf(b, "d %s / d ", m->defs[m->outputs[en->row]].var.name);
        if (col >= m->nx && col < 2 * m->nx)
            sb_printf(b, "der(%s)", m->states[col - m->nx].name);
        else
            column_label(m, col, b);
        return;
    }
    sb_add(b, "\\frac{\\partial ");
    if (is_f) {
        sb_add(b, "\\dot{");
        name_tex(m->states[en->row].name, b);
        sb_add(b, "}");
    } else {
        name_tex(m->defs[m->outputs[en->row]].var.name, b);
    }
    sb_add(b, "}{\\partial ");
    column_tex(m, col, b);
    sb_add(b, "}");
}

static int emit_formula(report *R, const char *label, const char *lhs_text, const char *lhs_tex,
                        gx_ex e, int with_tex)
{
    char *t = print_ex(R->X, e, 0);
    char *x = with_tex || R->md ? print_ex(R->X, e, 1) : NULL;
    if (!t || ((with_tex || R->md) && !x)) {
        free(t);
        free(x);
        return -1;
    }
    if (R->md) {
        sb_printf(&R->out, "%s\n\n$$%s = %s$$\n\n", label, lhs_tex, x);
        if (with_tex)
            sb_printf(&R->out, "`%s = %s`\n\n", lhs_text, t);
    } else {
        sb_printf(&R->out, "  %-14s%s = %s\n", label, lhs_text, t);
        if (with_tex)
            sb_printf(&R->out, "  %-14s%s = %s\n", "", lhs_tex, x);
    }
    free(t);
    free(x);
    return 0;
}

/* The temporaries e uses, transitively, marked in used[]. */
static int mark_temps(xctx *X, gx_ex e, char *used)
{
    int n = gx_symbols_in(X->g, e, NULL, 0);
    if (n < 0)
        return -1;
    int *ids = malloc((size_t)(n ? n : 1) * sizeof *ids);
    if (!ids)
        return -1;
    gx_symbols_in(X->g, e, ids, n);
    int rc = 0;
    for (int k = 0; k < n && rc == 0; k++) {
        if (ids[k] >= X->m->nsyms || X->m->roles[ids[k]].role != AERO_ROLE_DTEMP)
            continue;
        int t = X->m->roles[ids[k]].index;
        if (t < 0 || t >= X->ntemp || used[t])
            continue;
        used[t] = 1;
        rc = mark_temps(X, X->dv->dtemp_ex[t], used);
    }
    free(ids);
    return rc;
}

static int uses_intermediates(xctx *X, gx_ex e)
{
    int n = gx_symbols_in(X->g, e, NULL, 0);
    if (n <= 0)
        return 0;
    int *ids = malloc((size_t)n * sizeof *ids);
    if (!ids)
        return 0;
    gx_symbols_in(X->g, e, ids, n);
    int found = 0;
    for (int k = 0; k < n && !found; k++)
        found = ids[k] < X->m->nsyms && (X->m->roles[ids[k]].role == AERO_ROLE_DEF ||
                                         X->m->roles[ids[k]].role == AERO_ROLE_DTEMP);
    free(ids);
    return found;
}

static int emit_chain(report *R, const char *lhs_text, const char *lhs_tex, gx_ex chain)
{
    xctx *X = R->X;
    if (!uses_intermediates(X, chain))
        return 0;
    char *used = calloc((size_t)(X->ntemp ? X->ntemp : 1), 1);
    if (!used || mark_temps(X, chain, used) != 0) {
        free(used);
        return -1;
    }
    int rc = emit_formula(R, R->md ? "Chain rule through the model's named intermediates:"
                                   : "chain rule:",
                          lhs_text, lhs_tex, chain, 0);
    /* Top-down: diff.c stores temporaries after the ones they use. */
    int first = 1;
    for (int t = X->ntemp - 1; t >= 0 && rc == 0; t--) {
        if (!used[t])
            continue;
        rendered sym;
        if (render(X, X->dv->dtemp_sym[t], &sym) != 0) {
            rendered_free(&sym);
            rc = -1;
            break;
        }
        /* The temp's own text is "(dD/du)": drop the parentheses on the left-hand side. */
        size_t n = strlen(sym.text);
        if (n > 2 && sym.text[0] == '(' && sym.text[n - 1] == ')') {
            memmove(sym.text, sym.text + 1, n - 2);
            sym.text[n - 2] = '\0';
        }
        gx_ex shown = simplest(X, X->dv->dtemp_ex[t], 0);
        if (shown < 0) {
            rendered_free(&sym);
            rc = -1;
            break;
        }
        if (R->md) {
            char *x = print_ex(X, shown, 1);
            if (x)
                sb_printf(&R->out, "$$%s = %s$$\n\n", sym.tex, x);
            rc = x ? 0 : -1;
            free(x);
        } else {
            char *tx = print_ex(X, shown, 0);
            if (tx)
                sb_printf(&R->out, "  %-14s%s = %s\n", first ? "  where" : "", sym.text, tx);
            first = 0;
            rc = tx ? 0 : -1;
            free(tx);
        }
        rendered_free(&sym);
    }
    free(used);
    return rc;
}

static int emit_entry(report *R, row_cache *rc, const dentry *en)
{
    xctx *X = R->X;
    aero_model *m = X->m;
    sbuf lt = {0}, meaning = {0};
    entry_name_tex(m, en, &lt);
    char *lhs_tex = sb_take(&lt);
    entry_meaning(m, en, R->md, &meaning);
    char *what = sb_take(&meaning);
    if (!lhs_tex || !what) {
        free(lhs_tex);
        free(what);
        return -1;
    }
    const char *lhs = en->name;
    if (R->md)
        sb_printf(&R->out, "## `%s`: $%s = %s$\n\n", lhs, lhs_tex, what);
    else
        sb_printf(&R->out, "%s = %s\n", lhs, what);
    free(what);

    int status = 0;
    gx_ex chain = entry_chain(m, X->dv, en);
    if (gx_is_zero(X->g, chain)) {
        sb_add(&R->out, R->md ? "Identically zero: the equation does not depend on it.\n\n"
                              : "  identically zero: the equation does not depend on it\n\n");
        free(lhs_tex);
        return 0;
    }
    if (!R->opt->omit_chain && emit_chain(R, lhs, lhs_tex, chain) != 0)
        status = -1;
    gx_ex general = status == 0 ? entry_general(m, X->dv, rc, en) : -1;
    if (general < 0)
        status = -1;
    if (status == 0 && !R->opt->omit_general) {
        gx_ex shown = simplest(X, general, 0);
        if (shown < 0 || emit_formula(R, R->md ? "In general:" : "general:", lhs, lhs_tex, shown,
                                      1) != 0)
            status = -1;
    }
    if (status == 0 && X->pt) {
        gx_ex at = at_point(X, general);
        char label[300];
        snprintf(label, sizeof label, R->md ? "At point `%s`:" : "at %s:", X->pt->name);
        if (at < 0) {
            const char *why = gx_last_error(X->g, NULL, NULL);
            aero_warning(R->d, (aero_loc){m->file, 0, 0}, "%s is undefined at point '%s': %s",
                         en->name, X->pt->name, why);
            sb_printf(&R->out, R->md ? "%s undefined there (%s).\n\n" : "  %-14sundefined (%s)\n",
                      label, why);
        } else if (emit_formula(R, label, lhs, lhs_tex, at, 1) != 0) {
            status = -1;
        } else {
            double v;
            if (param_numeric(X, at, &v) == 0 && R->md)
                sb_printf(&R->out, "Value with the parameter values: %.6g\n\n", v);
            else if (param_numeric(X, at, &v) == 0)
                sb_printf(&R->out, "  %-14s%.6g with the parameter values\n", "", v);
        }
    }
    if (!R->md)
        sb_add(&R->out, "\n");
    free(lhs_tex);
    if (status)
        aero_error(R->d, (aero_loc){m->file, 0, 0}, "cannot explain %s: %s", en->name,
                   gx_last_error(X->g, NULL, NULL));
    return status;
}

static void emit_header(report *R)
{
    xctx *X = R->X;
    const aero_model *m = X->m;
    sbuf *o = &R->out;
    if (R->md)
        sb_printf(o, "# Derivation report: `%s`\n\n%s (`%s`).\n\n", m->name, m->description,
                  m->file);
    else
        sb_printf(o, "Derivation report for model %s: %s\nmodel file: %s\n", m->name,
                  m->description, m->file);
    if (!X->pt) {
        sb_add(o, R->md ? "The model has no operating point: only the general forms are given.\n\n"
                        : "the model has no operating point: only the general forms are given\n");
    } else {
        sb_printf(o, R->md ? "Point `%s`:" : "point %s:", X->pt->name);
        int any = 0;
        for (int e = 0; e < X->pt->n; e++) {
            const aero_point_entry *en = &X->pt->entries[e];
            char *t = NULL, *x = NULL;
            expr_info info;
            gx_ex v = -1;
            if (expr_check(&en->src, NULL, &info) == 0) {
                v = gx_parse(X->g, info.gx_text);
                expr_info_free(&info);
            }
            if (v >= 0) {
                t = print_ex(X, v, 0);
                x = print_ex(X, v, 1);
            }
            sbuf nt = {0};
            name_tex(en->name, &nt);
            char *ntex = sb_take(&nt);
            if (R->md)
                sb_printf(o, "%s $%s = %s$", any ? "," : "", ntex ? ntex : en->name,
                          x ? x : en->src.text);
            else
                sb_printf(o, "%s %s = %s", any ? "," : "", en->name, t ? t : en->src.text);
            any = 1;
            free(ntex);
            free(t);
            free(x);
        }
        sb_add(o, any ? "; " : " ");
        sb_add(o, R->md ? "every other state and input is 0, and $\\dot{x} = 0$ (equilibrium).\n\n"
                        : "every other state and input 0, der(x) = 0 (equilibrium)\n");
    }
    sb_add(o, R->md ? "Parameters stay symbolic" : "parameters stay symbolic");
    if (X->nover)
        sb_add(o, " except the point's overrides");
    if (X->sign_assumption && X->pt)
        sb_add(o, R->md ? "; at the point, $\\sqrt{x^2}$, $|x|$, $\\operatorname{sign}(x)$ and "
                          "$\\operatorname{atan2}(k \\sin a, k \\cos a)$ are resolved with the signs "
                          "(and ranges) of $x$, $k$ and $a$ at the parameter values, so the formulas "
                          "hold for parameters near those values.\n\n"
                        : "; at the point, sqrt(x^2), abs(x), sign(x) and atan2(k*sin(a), k*cos(a)) "
                          "are resolved with the signs (and ranges) of x, k and a at the parameter "
                          "values, so the formulas hold for parameters near those values\n");
    else
        sb_add(o, R->md ? ".\n\n" : "\n");
    if (!R->md)
        sb_add(o, "\n");
}

static int find_entry(const aero_model *m, const aero_derived *dv, const char *name, dentry *out)
{
    dentry *all = NULL;
    int n = 0;
    if (list_entries(m, dv, 1, 0, &all, &n) != 0)
        return -1;
    int found = 0;
    for (int k = 0; k < n && !found; k++)
        if (!strcmp(all[k].name, name)) {
            *out = all[k];
            out->name = all[k].name;
            all[k].name = NULL;
            found = 1;
        }
    entries_free(all, n);
    return found ? 0 : 1;
}

int aero_explain(aero_model *m, aero_derived *dv, const aero_explain_options *opt, FILE *out)
{
    static const aero_explain_options defaults = {0};
    aero_diag fallback;
    aero_diag_init(&fallback, stderr);
    if (!opt)
        opt = &defaults;
    aero_diag *d = opt->diag ? opt->diag : &fallback;
    aero_loc at = {m ? m->file : NULL, 0, 0};
    if (!m || !m->gx || !dv || !out) {
        aero_error(d, at, "internal: explain needs a differentiated model and an output stream");
        return 1;
    }
    xctx X;
    report R = {&X, opt, opt->format == AERO_EXPLAIN_MARKDOWN, {0}, d};
    dentry *es = NULL;
    int nes = 0, status = 0;
    row_cache rc = {0};
    if (xctx_init(&X, m, dv) != 0 || row_cache_init(m, &rc) != 0) {
        aero_error(d, at, "out of memory");
        status = 1;
        goto done;
    }
    X.sign_assumption = !opt->no_sign_assumption;
    const aero_point *pt = find_point(m, opt->point);
    if (opt->point && !pt) {
        aero_error(d, at, "no point named '%s' in model %s", opt->point, m->name);
        status = 1;
        goto done;
    }
    if (pt && setup_point(&X, pt, d) != 0) {
        status = 1;
        goto done;
    }
    if (opt->nnames > 0) {
        es = calloc((size_t)opt->nnames, sizeof *es);
        if (!es) {
            aero_error(d, at, "out of memory");
            status = 1;
            goto done;
        }
        for (int k = 0; k < opt->nnames; k++) {
            int r = find_entry(m, dv, opt->names[k], &es[nes]);
            if (r == 0)
                nes++;
            else if (r > 0)
                aero_error(d, at, "model %s has no derivative named '%s'", m->name, opt->names[k]);
            else
                aero_error(d, at, "out of memory");
            if (r)
                status = 1;
        }
        if (status)
            goto done;
    } else if (list_entries(m, dv, opt->include_outputs, 1, &es, &nes) != 0) {
        aero_error(d, at, "out of memory");
        status = 1;
        goto done;
    }
    emit_header(&R);
    for (int k = 0; k < nes; k++)
        if (emit_entry(&R, &rc, &es[k]) != 0)
            status = 1;
    if (R.out.failed) {
        aero_error(d, at, "out of memory");
        status = 1;
    }
    if (R.out.s && fwrite(R.out.s, 1, R.out.len, out) != R.out.len) {
        aero_error(d, at, "cannot write the report");
        status = 1;
    }
done:
    free(sb_take(&R.out));
    entries_free(es, nes);
    row_cache_free(&rc);
    xctx_free(&X);
    return status;
}

int aero_explain_file(const char *model_path, const aero_explain_options *opt, FILE *out)
{
    aero_diag fallback;
    aero_diag_init(&fallback, stderr);
    aero_diag *d = opt && opt->diag ? opt->diag : &fallback;
    int errors0 = d->errors;
    aero_model *m = aero_parse_file(model_path, d);
    aero_derived *dv = NULL;
    int rc = 1;
    if (m && d->errors == errors0 && aero_symbols(m, d) == 0 && d->errors == errors0)
        dv = aero_differentiate(m, d);
    if (dv && d->errors == errors0)
        rc = aero_explain(m, dv, opt, out);
    int n = d->errors - errors0;
    if (n && rc)
        fprintf(d->out ? d->out : stderr, "%d error%s generated.\n", n, n == 1 ? "" : "s");
    aero_derived_free(dv);
    aero_model_free(m);
    return rc ? 1 : 0;
}

int aero_explain_derivative(aero_model *m, aero_derived *dv, const char *name, const char *point,
                            int sign_assumption, gx_ex *general, gx_ex *at_point_out)
{
    if (general)
        *general = -1;
    if (at_point_out)
        *at_point_out = -1;
    if (!m || !m->gx || !dv || !name)
        return -1;
    dentry en;
    int r = find_entry(m, dv, name, &en);
    if (r)
        return r > 0 ? 1 : -1;
    free(en.name);
    xctx X;
    row_cache rc = {0};
    int status = 0;
    if (xctx_init(&X, m, dv) != 0 || row_cache_init(m, &rc) != 0) {
        status = -1;
        goto done;
    }
    X.sign_assumption = sign_assumption;
    gx_ex g = entry_general(m, dv, &rc, &en);
    if (g < 0) {
        status = -1;
        goto done;
    }
    if (general)
        *general = g;
    const aero_point *pt = find_point(m, point);
    if (!pt) {
        status = 2;
        goto done;
    }
    aero_diag quiet;
    aero_diag_init(&quiet, stderr);
    if (setup_point(&X, pt, &quiet) != 0) {
        status = -1;
        goto done;
    }
    gx_ex a = at_point(&X, g);
    if (a < 0)
        status = 3;
    else if (at_point_out)
        *at_point_out = a;
done:
    row_cache_free(&rc);
    xctx_free(&X);
    return status;
}

char *aero_explain_print(aero_model *m, const aero_derived *dv, gx_ex e, int latex)
{
    if (!m || !m->gx)
        return NULL;
    xctx X;
    char *s = xctx_init(&X, m, dv) == 0 ? print_ex(&X, e, latex) : NULL;
    xctx_free(&X);
    return s;
}
