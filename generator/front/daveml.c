/* daveml.c - DAVE-ML (AIAA S-119) import: reads a .dml file with libxml2 and writes model-language text. */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <libxml/parser.h>
#include <libxml/tree.h>
#include <libxml/xmlerror.h>

#include "front/daveml.h"

/* The translation works in three steps: collect every definition of the file (variables, breakpoint
 * sets, tables, functions) with its checks, then write the model text (breakpoints, tables, one `let`
 * per variable), then read the check cases. Every string made along the way goes into a pool that is
 * freed at the end, so the error paths need no bookkeeping. */

/* ---- growing strings ------------------------------------------------------------------------------ */
typedef struct sbuf {
    char *s;
    size_t len, cap;
} sbuf;

static void *xalloc(size_t n)
{
    void *p = calloc(1, n ? n : 1);
    if (!p) {
        fputs("aerolin: out of memory\n", stderr);
        abort();
    }
    return p;
}

static void *xgrow(void *p, size_t n)
{
    void *q = realloc(p, n ? n : 1);
    if (!q) {
        fputs("aerolin: out of memory\n", stderr);
        abort();
    }
    return q;
}

static char *xstrdup(const char *s)
{
    size_t n = strlen(s);
    char *r = xalloc(n + 1);
    memcpy(r, s, n);
    return r;
}

static void sb_reserve(sbuf *b, size_t extra)
{
    if (b->len + extra + 1 > b->cap) {
        size_t cap = b->cap ? b->cap : 64;
        while (cap < b->len + extra + 1)
            cap *= 2;
        b->s = xgrow(b->s, cap);
        b->cap = cap;
    }
}

static void sb_putn(sbuf *b, const char *s, size_t n)
{
    sb_reserve(b, n);
    memcpy(b->s + b->len, s, n);
    b->len += n;
    b->s[b->len] = '\0';
}

static void sb_puts(sbuf *b, const char *s) { sb_putn(b, s, strlen(s)); }

static void sb_vprintf(sbuf *b, const char *fmt, va_list ap)
{
    va_list ap2;
    va_copy(ap2, ap);
    int n = vsnprintf(NULL, 0, fmt, ap2);
    va_end(ap2);
    if (n < 0)
        return;
    sb_reserve(b, (size_t)n);
    vsnprintf(b->s + b->len, (size_t)n + 1, fmt, ap);
    b->len += (size_t)n;
}

static void sb_printf(sbuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void sb_printf(sbuf *b, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    sb_vprintf(b, fmt, ap);
    va_end(ap);
}

/* The model language's tables have 1 to 5 dimensions (GX_TABLE_MAX_DIMS). */
#define AERO_DML_MAX_DIMS 5

/* ---- what the file defines ------------------------------------------------------------------------ */
typedef struct dml_bp {
    const char *id;      /* bpID ("" for the breakpoints of an independentVarPts) */
    const char *ident;
    xmlNode *node;
    int n;
    double *v;
} dml_bp;

typedef struct dml_variant {  /* one table statement: a table with its extrapolation and interpolation */
    char *modes;              /* per argument: 'c' clamp, 'l' linear */
    int cubic;
    const char *ident;
} dml_variant;

typedef struct dml_table {
    const char *id;           /* gtID, or NULL for a table without one */
    const char *ident_base;
    xmlNode *node;
    xmlNode *data_node;
    int nbp;
    int *bps;                 /* indices into bps */
    int nval;
    double *vals;
    int nvariant;
    dml_variant *variants;
} dml_table;

typedef struct dml_arg {
    int var;
    int has_min, has_max;
    double min, max;
    int extrap_lo, extrap_hi;
    int cubic;                /* interpolate="cubicSpline" */
    xmlNode *node;
} dml_arg;

typedef struct dml_fn {
    xmlNode *node;
    int dep;                  /* the variable it defines */
    int nargs;
    dml_arg *args;
    int table, variant;
} dml_fn;

typedef struct dml_varx {     /* per variable, besides what aero_daveml_var holds */
    xmlNode *node;
    xmlNode *math;            /* the expression inside calculation/math, or NULL */
    int fn;                   /* function defining it, or -1 */
    int has_min, has_max;
    double min, max;
    const char *binding;      /* model expression it is bound to, or NULL */
} dml_varx;

typedef struct translator {
    const char *path;
    const char *prefix;
    aero_diag *d;
    int errors;

    int nvar;
    aero_daveml_var *vars;
    dml_varx *vx;
    int nbp, nbp_cap;
    dml_bp *bps;
    int ntable, ntable_cap;
    dml_table *tables;
    int nfn, nfn_cap;
    dml_fn *fns;

    /* every identifier the text defines, for collision checks */
    int nname, nname_cap;
    const char **names;
    int *name_lines;

    sbuf out;
    int nlines, lines_cap;
    int *lines;

    const char *cur_ident;    /* the variable being written (names its helper definitions) */
    int cur_line;
    int naux;

    int npool, pool_cap;
    void **pool;
    int info_only;            /* read declarations and check cases only */
    int nungridded;
    xmlNode **ungridded;      /* the ungriddedTableDefs, refused, for better messages about references */
} translator;

static void *keep(translator *t, void *p)
{
    if (t->npool == t->pool_cap) {
        t->pool_cap = t->pool_cap ? 2 * t->pool_cap : 64;
        t->pool = xgrow(t->pool, (size_t)t->pool_cap * sizeof *t->pool);
    }
    t->pool[t->npool++] = p;
    return p;
}

static char *kstrdup(translator *t, const char *s) { return keep(t, xstrdup(s)); }

static char *kprintf(translator *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static char *kprintf(translator *t, const char *fmt, ...)
{
    sbuf b = {0};
    va_list ap;
    va_start(ap, fmt);
    sb_vprintf(&b, fmt, ap);
    va_end(ap);
    if (!b.s)
        b.s = xstrdup("");
    return keep(t, b.s);
}

#define GROW(arr, n, cap)                                                   \
    do {                                                                    \
        if ((n) == (cap)) {                                                 \
            (cap) = (cap) ? 2 * (cap) : 8;                                  \
            (arr) = xgrow((arr), (size_t)(cap) * sizeof *(arr));            \
        }                                                                   \
    } while (0)

static int node_line(const xmlNode *n)
{
    long l = n ? xmlGetLineNo(n) : 0;
    return l > 0 && l < INT32_MAX ? (int)l : 0;
}

static void err(translator *t, const xmlNode *n, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void err(translator *t, const xmlNode *n, const char *fmt, ...)
{
    sbuf b = {0};
    va_list ap;
    va_start(ap, fmt);
    sb_vprintf(&b, fmt, ap);
    va_end(ap);
    aero_loc loc = {t->path, node_line(n), 0};
    aero_error(t->d, loc, "%s", b.s ? b.s : "");
    free(b.s);
    t->errors++;
}

static void warn(translator *t, const xmlNode *n, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void warn(translator *t, const xmlNode *n, const char *fmt, ...)
{
    if (t->info_only) /* the translation that follows says it */
        return;
    sbuf b = {0};
    va_list ap;
    va_start(ap, fmt);
    sb_vprintf(&b, fmt, ap);
    va_end(ap);
    aero_loc loc = {t->path, node_line(n), 0};
    aero_warning(t->d, loc, "%s", b.s ? b.s : "");
    free(b.s);
}

/* ---- XML helpers ---------------------------------------------------------------------------------- */
static int is_el(const xmlNode *n, const char *name)
{
    return n && n->type == XML_ELEMENT_NODE && !strcmp((const char *)n->name, name);
}

static const char *el_name(const xmlNode *n) { return (const char *)n->name; }

static xmlNode *first_el(xmlNode *n)
{
    for (; n; n = n->next)
        if (n->type == XML_ELEMENT_NODE)
            return n;
    return NULL;
}

static xmlNode *next_el(xmlNode *n) { return n ? first_el(n->next) : NULL; }

static int count_el(xmlNode *parent)
{
    int k = 0;
    for (xmlNode *c = first_el(parent->children); c; c = next_el(c))
        k++;
    return k;
}

static char *trim_inplace(char *s)
{
    while (*s && isspace((unsigned char)*s))
        s++;
    size_t n = strlen(s);
    while (n > 0 && isspace((unsigned char)s[n - 1]))
        s[--n] = '\0';
    return s;
}

/* The attribute's value (pooled, without surrounding white space: the file is read without its DTD,
 * so the parser does not normalise ID and IDREF values), or NULL. */
static const char *attr(translator *t, xmlNode *n, const char *name)
{
    xmlChar *v = xmlGetProp(n, (const xmlChar *)name);
    if (!v)
        return NULL;
    char *s = kstrdup(t, (const char *)v);
    xmlFree(v);
    return trim_inplace(s);
}

/* The text of an element (its text and CDATA, comments excluded), trimmed, pooled. */
static void collect_text(xmlNode *n, sbuf *b)
{
    for (xmlNode *c = n->children; c; c = c->next) {
        if (c->type == XML_TEXT_NODE || c->type == XML_CDATA_SECTION_NODE) {
            if (c->content)
                sb_puts(b, (const char *)c->content);
        } else if (c->type == XML_ELEMENT_NODE || c->type == XML_ENTITY_REF_NODE) {
            collect_text(c, b);
        }
    }
}

static char *text_of(translator *t, xmlNode *n)
{
    sbuf b = {0};
    collect_text(n, &b);
    if (!b.s)
        b.s = xstrdup("");
    keep(t, b.s);
    return trim_inplace(b.s);
}

/* Whether an element has elements inside (a number or a name must be plain text). */
static int has_element_child(xmlNode *n) { return first_el(n->children) != NULL; }

/* ---- numbers ---------------------------------------------------------------------------------------- */
static int parse_number(const char *s, double *v)
{
    while (isspace((unsigned char)*s))
        s++;
    if (!*s)
        return -1;
    char *end;
    errno = 0;
    double x = strtod(s, &end);
    if (end == s)
        return -1;
    while (isspace((unsigned char)*end))
        end++;
    if (*end || !isfinite(x) || (errno == ERANGE && fabs(x) > 1))
        return -1;
    /* strtod also reads "nan", "inf" and hex; the standard allows plain decimal notation only */
    for (const char *p = s; p < end; p++)
        if (isalpha((unsigned char)*p) && *p != 'e' && *p != 'E')
            return -1;
    *v = x;
    return 0;
}

/* A list of numbers separated by white space and/or commas. Returns the count or -1 (reported). */
static int parse_list(translator *t, xmlNode *n, const char *what, double **out)
{
    char *s = text_of(t, n);
    int cnt = 0, cap = 0;
    double *v = NULL;
    char *p = s;
    while (*p) {
        while (*p && (isspace((unsigned char)*p) || *p == ','))
            p++;
        if (!*p)
            break;
        char *q = p;
        while (*q && !isspace((unsigned char)*q) && *q != ',')
            q++;
        char save = *q;
        *q = '\0';
        double x;
        if (parse_number(p, &x) != 0) {
            err(t, n, "<%s>: '%s' is not a finite number", what, p);
            free(v);
            return -1;
        }
        *q = save;
        GROW(v, cnt, cap);
        v[cnt++] = x;
        p = q;
    }
    *out = v ? keep(t, v) : NULL;
    return cnt;
}

void aero_number_text(double v, char buf[40])
{
    if (v == 0) {
        strcpy(buf, "0");
        return;
    }
    if (fabs(v) >= 1e-4 && fabs(v) < 1e15) {
        for (int dec = 0; dec <= 20; dec++) {
            snprintf(buf, 40, "%.*f", dec, v);
            if (strtod(buf, NULL) == v)
                return;
        }
    }
    for (int prec = 1; prec <= 17; prec++) {
        snprintf(buf, 40, "%.*g", prec, v);
        if (strtod(buf, NULL) == v)
            return;
    }
}

/* ---- names ------------------------------------------------------------------------------------------ */
static int valid_ident(const char *s)
{
    if (!isalpha((unsigned char)s[0]))
        return 0;
    for (const char *p = s; *p; p++)
        if (!(isalnum((unsigned char)*p) || *p == '_') || (p[0] == '_' && p[1] == '_'))
            return 0;
    return s[strlen(s) - 1] != '_';
}

/* PREFIX_id with every character that cannot be in a model name replaced by '_', and no "__". */
static const char *make_ident(translator *t, const char *id, const char *suffix)
{
    sbuf b = {0};
    sb_puts(&b, t->prefix);
    sb_puts(&b, "_");
    for (const char *p = id; *p; p++) {
        char c = isalnum((unsigned char)*p) ? *p : '_';
        if (c == '_' && b.len > 0 && b.s[b.len - 1] == '_')
            continue;
        sb_putn(&b, &c, 1);
    }
    if (suffix) {
        if (b.s[b.len - 1] != '_')
            sb_puts(&b, "_");
        sb_puts(&b, suffix);
    }
    while (b.len > 1 && b.s[b.len - 1] == '_')
        b.s[--b.len] = '\0';
    return keep(t, b.s);
}

static int name_taken(translator *t, const char *ident)
{
    for (int k = 0; k < t->nname; k++)
        if (!strcmp(t->names[k], ident))
            return k;
    return -1;
}

/* Registers a name the text will define; two file entities mapping to one name is an error. */
static void claim_name(translator *t, const char *ident, const char *what, xmlNode *n)
{
    int k = name_taken(t, ident);
    if (k >= 0) {
        err(t, n, "%s becomes '%s', which is already the name of something defined at line %d "
                  "(names are made from IDs by replacing characters other than letters, digits "
                  "and '_')",
            what, ident, t->name_lines[k]);
        return;
    }
    GROW(t->names, t->nname, t->nname_cap);
    t->name_lines = xgrow(t->name_lines, (size_t)t->nname_cap * sizeof *t->name_lines);
    t->names[t->nname] = ident;
    t->name_lines[t->nname] = node_line(n);
    t->nname++;
}

static int find_var(translator *t, const char *varid)
{
    for (int k = 0; k < t->nvar; k++)
        if (!strcmp(t->vars[k].varid, varid))
            return k;
    return -1;
}

static int find_bp(translator *t, const char *id)
{
    for (int k = 0; k < t->nbp; k++)
        if (t->bps[k].id[0] && !strcmp(t->bps[k].id, id))
            return k;
    return -1;
}

static int find_table(translator *t, const char *id)
{
    for (int k = 0; k < t->ntable; k++)
        if (t->tables[k].id && !strcmp(t->tables[k].id, id))
            return k;
    return -1;
}

/* ---- output ----------------------------------------------------------------------------------------- */
static void emit_line(translator *t, int line, const char *text)
{
    sb_puts(&t->out, text);
    sb_puts(&t->out, "\n");
    GROW(t->lines, t->nlines, t->lines_cap);
    t->lines[t->nlines++] = line;
}

/* Writes "HEAD[v0, v1, ...]" over as many lines as needed, `per_line` values a line. */
static void emit_list(translator *t, int line, const char *head, const double *v, int n, int per_line)
{
    sbuf b = {0};
    sb_puts(&b, head);
    sb_puts(&b, "[");
    for (int k = 0; k < n; k++) {
        char num[40];
        aero_number_text(v[k], num);
        sb_puts(&b, num);
        if (k + 1 < n) {
            sb_puts(&b, ",");
            if ((k + 1) % per_line == 0) {
                emit_line(t, line, b.s);
                b.len = 0;
                sb_puts(&b, "    ");
            } else {
                sb_puts(&b, " ");
            }
        }
    }
    sb_puts(&b, "]");
    emit_line(t, line, b.s);
    free(b.s);
}

/* A unit as metadata text: characters the model language reserves become '_'. */
static const char *unit_text(translator *t, const char *units)
{
    char *u = kstrdup(t, units ? units : "");
    u = trim_inplace(u);
    for (char *p = u; *p; p++)
        if (strchr("[]{}=#\",", *p) || (unsigned char)*p < 0x20)
            *p = '_';
    return u;
}

/* ---- expressions ------------------------------------------------------------------------------------ */
/* An expression's text and how tightly it binds, so operands are parenthesised only where needed. */
enum { P_ADD = 0, P_MUL = 1, P_NEG = 2, P_POW = 3, P_ATOM = 4 };
typedef struct ex {
    const char *s; /* NULL: failed (reported) */
    int prec;
} ex;

static const ex EX_FAIL = {NULL, 0};

static ex mk(const char *s, int prec)
{
    ex e = {s, prec};
    return e;
}

static const char *wrap(translator *t, ex e, int min_prec)
{
    return e.prec >= min_prec ? e.s : kprintf(t, "(%s)", e.s);
}

/* The right operand of a binary operator: a sign right after the operator is parenthesised too. */
static const char *right_operand(translator *t, ex e, int min_prec)
{
    return e.prec >= min_prec && e.s[0] != '-' ? e.s : kprintf(t, "(%s)", e.s);
}

static ex number_ex(translator *t, double v)
{
    char num[40];
    aero_number_text(v, num);
    return mk(kstrdup(t, num), v < 0 ? P_NEG : P_ATOM);
}

/* Text that is cheap to repeat: a name or a number. */
static int is_simple(const char *s)
{
    if (strlen(s) > 48)
        return 0;
    for (const char *p = s; *p; p++)
        if (!(isalnum((unsigned char)*p) || *p == '_' || *p == '.' || (p == s && *p == '-')))
            return 0;
    return 1;
}

/* Text needed more than once (a branch of an expanded condition): a name or number is repeated, anything
 * else becomes a helper definition PREFIX_varID_partN so the text does not grow exponentially. */
static const char *reusable(translator *t, const char *s)
{
    if (is_simple(s))
        return s;
    const char *name;
    do
        name = kprintf(t, "%s_part%d", t->cur_ident, ++t->naux);
    while (name_taken(t, name) >= 0);
    GROW(t->names, t->nname, t->nname_cap);
    t->name_lines = xgrow(t->name_lines, (size_t)t->nname_cap * sizeof *t->name_lines);
    t->names[t->nname] = name;
    t->name_lines[t->nname] = t->cur_line;
    t->nname++;
    emit_line(t, t->cur_line, kprintf(t, "let %s = %s", name, s));
    return name;
}

static ex translate(translator *t, xmlNode *n);
static const char *cond_if(translator *t, xmlNode *c, const char *yes, const char *no);

/* The operands of an <apply>: every element after the operator except qualifiers. */
typedef struct operands {
    int n;
    xmlNode *a[64];
    xmlNode *degree, *logbase;
} operands;

static int get_operands(translator *t, xmlNode *op, operands *o)
{
    memset(o, 0, sizeof *o);
    for (xmlNode *c = next_el(op); c; c = next_el(c)) {
        if (is_el(c, "degree")) {
            o->degree = c;
        } else if (is_el(c, "logbase")) {
            o->logbase = c;
        } else if (o->n == 64) {
            err(t, c, "<apply> with more than 64 operands is not supported");
            return -1;
        } else {
            o->a[o->n++] = c;
        }
    }
    return 0;
}

static int want_args(translator *t, xmlNode *op, const operands *o, int lo, int hi)
{
    if (o->n < lo || (hi >= 0 && o->n > hi)) {
        if (lo == hi)
            err(t, op, "<%s> takes %d operand%s, not %d", el_name(op), lo, lo == 1 ? "" : "s", o->n);
        else if (hi < 0)
            err(t, op, "<%s> takes at least %d operand%s, not %d", el_name(op), lo,
                lo == 1 ? "" : "s", o->n);
        else
            err(t, op, "<%s> takes %d to %d operands, not %d", el_name(op), lo, hi, o->n);
        return -1;
    }
    return 0;
}

/* The only child element of a qualifier such as <degree> or <logbase>. */
static ex qualifier(translator *t, xmlNode *q)
{
    xmlNode *c = first_el(q->children);
    if (!c || next_el(c)) {
        err(t, q, "<%s> must hold exactly one expression", el_name(q));
        return EX_FAIL;
    }
    return translate(t, c);
}

static ex call1(translator *t, const char *fn, ex a)
{
    return a.s ? mk(kprintf(t, "%s(%s)", fn, a.s), P_ATOM) : EX_FAIL;
}

/* MathML truncating division: the integer part of a/b. */
static const char *trunc_text(translator *t, const char *q)
{
    q = reusable(t, q);
    return kprintf(t, "if(%s < 0, ceil(%s), floor(%s))", q, q, q);
}

static ex translate_cn(translator *t, xmlNode *n)
{
    const char *type = attr(t, n, "type");
    const char *base = attr(t, n, "base");
    if (base && strcmp(base, "10")) {
        err(t, n, "<cn base=\"%s\"> is not supported (only base 10)", base);
        return EX_FAIL;
    }
    double v;
    if (!type || !strcmp(type, "real") || !strcmp(type, "integer") || !strcmp(type, "double")) {
        if (has_element_child(n)) {
            err(t, n, "<cn> of type %s cannot contain elements", type ? type : "real");
            return EX_FAIL;
        }
        const char *s = text_of(t, n);
        if (parse_number(s, &v) != 0) {
            err(t, n, "<cn>: '%s' is not a finite number", s);
            return EX_FAIL;
        }
        return number_ex(t, v);
    }
    if (!strcmp(type, "e-notation") || !strcmp(type, "rational")) {
        /* two numbers separated by <sep/> */
        sbuf parts[2] = {{0}, {0}};
        int k = 0;
        for (xmlNode *c = n->children; c; c = c->next) {
            if (is_el(c, "sep")) {
                if (++k > 1)
                    break;
            } else if (c->type == XML_TEXT_NODE && c->content) {
                sb_puts(&parts[k], (const char *)c->content);
            }
        }
        double a, b;
        int ok = k == 1 && parts[0].s && parts[1].s && parse_number(parts[0].s, &a) == 0 &&
                 parse_number(parts[1].s, &b) == 0;
        free(parts[0].s);
        free(parts[1].s);
        if (!ok) {
            err(t, n, "<cn type=\"%s\"> must hold two numbers separated by <sep/>", type);
            return EX_FAIL;
        }
        if (!strcmp(type, "rational")) {
            if (b == 0) {
                err(t, n, "<cn type=\"rational\"> with denominator 0");
                return EX_FAIL;
            }
            v = a / b;
        } else {
            v = a * pow(10.0, b);
        }
        if (!isfinite(v)) {
            err(t, n, "<cn type=\"%s\"> is not a finite number", type);
            return EX_FAIL;
        }
        return number_ex(t, v);
    }
    err(t, n, "<cn type=\"%s\"> is not supported", type);
    return EX_FAIL;
}

static ex translate_ci(translator *t, xmlNode *n)
{
    if (has_element_child(n)) {
        err(t, n, "<ci> with markup inside is not supported");
        return EX_FAIL;
    }
    const char *id = text_of(t, n);
    int v = find_var(t, id);
    if (v < 0) {
        err(t, n, "<ci>%s</ci>: no variableDef has varID '%s'", id, id);
        return EX_FAIL;
    }
    return mk(t->vars[v].ident, P_ATOM);
}

static ex translate_piecewise(translator *t, xmlNode *pw)
{
    xmlNode *otherwise = NULL;
    int npiece = 0;
    xmlNode *pieces[256];
    for (xmlNode *c = first_el(pw->children); c; c = next_el(c)) {
        if (is_el(c, "piece")) {
            if (otherwise) {
                err(t, c, "<piece> after <otherwise>");
                return EX_FAIL;
            }
            if (npiece == 256) {
                err(t, c, "<piecewise> with more than 256 pieces is not supported");
                return EX_FAIL;
            }
            pieces[npiece++] = c;
        } else if (is_el(c, "otherwise")) {
            if (otherwise) {
                err(t, c, "<piecewise> has two <otherwise> elements");
                return EX_FAIL;
            }
            otherwise = c;
        } else {
            err(t, c, "<%s> inside <piecewise> (only <piece> and <otherwise>)", el_name(c));
            return EX_FAIL;
        }
    }
    if (!otherwise) {
        err(t, pw, "<piecewise> without <otherwise> is not supported: its value would be undefined "
                   "where no piece applies");
        return EX_FAIL;
    }
    if (count_el(otherwise) != 1) {
        err(t, otherwise, "<otherwise> must hold exactly one expression");
        return EX_FAIL;
    }
    ex acc = translate(t, first_el(otherwise->children));
    if (!acc.s)
        return EX_FAIL;
    const char *text = acc.s;
    int prec = acc.prec;
    for (int k = npiece - 1; k >= 0; k--) {
        xmlNode *val = first_el(pieces[k]->children);
        xmlNode *cond = next_el(val);
        if (!val || !cond || next_el(cond)) {
            err(t, pieces[k], "<piece> must hold a value and a condition");
            return EX_FAIL;
        }
        ex v = translate(t, val);
        if (!v.s)
            return EX_FAIL;
        text = cond_if(t, cond, v.s, text);
        if (!text)
            return EX_FAIL;
        prec = P_ATOM;
    }
    return mk(text, prec);
}

/* A relation's two sides. */
static int relation_sides(translator *t, xmlNode *op, const operands *o, const char **a, const char **b)
{
    if (want_args(t, op, o, 2, 2) != 0)
        return -1;
    ex ea = translate(t, o->a[0]), eb = translate(t, o->a[1]);
    if (!ea.s || !eb.s)
        return -1;
    *a = ea.s;
    *b = eb.s;
    return 0;
}

/* "if c then yes else no" as model text, for a condition built from relations and logic. Compound
 * conditions expand into nested if(); a branch that is needed twice is made reusable first. */
static const char *cond_if(translator *t, xmlNode *c, const char *yes, const char *no)
{
    if (is_el(c, "true"))
        return yes;
    if (is_el(c, "false"))
        return no;
    if (!is_el(c, "apply")) {
        err(t, c, "<%s> used as a condition: a condition must be an <apply> of lt, leq, gt, geq, eq, "
                  "neq, and, or or not",
            el_name(c));
        return NULL;
    }
    xmlNode *op = first_el(c->children);
    if (!op) {
        err(t, c, "empty <apply>");
        return NULL;
    }
    operands o;
    if (get_operands(t, op, &o) != 0)
        return NULL;
    const char *name = el_name(op);
    static const struct {
        const char *el, *op;
    } rel[] = {{"lt", "<"}, {"leq", "<="}, {"gt", ">"}, {"geq", ">="}};
    for (size_t k = 0; k < sizeof rel / sizeof rel[0]; k++) {
        if (!is_el(op, rel[k].el))
            continue;
        const char *a, *b;
        if (relation_sides(t, op, &o, &a, &b) != 0)
            return NULL;
        return kprintf(t, "if(%s %s %s, %s, %s)", a, rel[k].op, b, yes, no);
    }
    if (is_el(op, "eq") || is_el(op, "neq")) {
        /* a == b: neither a < b nor a > b */
        const char *a, *b;
        if (relation_sides(t, op, &o, &a, &b) != 0)
            return NULL;
        a = reusable(t, a);
        b = reusable(t, b);
        const char *differ = is_el(op, "eq") ? reusable(t, no) : reusable(t, yes);
        const char *same = is_el(op, "eq") ? yes : no;
        return kprintf(t, "if(%s < %s, %s, if(%s > %s, %s, %s))", a, b, differ, a, b, differ, same);
    }
    if (is_el(op, "and") || is_el(op, "or")) {
        if (want_args(t, op, &o, 1, -1) != 0)
            return NULL;
        int is_and = is_el(op, "and");
        /* and: c1 ? (c2 ? ... yes : no) : no; or: c1 ? yes : (c2 ? yes : ... no) */
        const char *shared = o.n > 1 ? reusable(t, is_and ? no : yes) : (is_and ? no : yes);
        const char *acc = is_and ? yes : no;
        for (int k = o.n - 1; k >= 0; k--) {
            acc = is_and ? cond_if(t, o.a[k], acc, shared) : cond_if(t, o.a[k], shared, acc);
            if (!acc)
                return NULL;
        }
        return acc;
    }
    if (is_el(op, "not")) {
        if (want_args(t, op, &o, 1, 1) != 0)
            return NULL;
        return cond_if(t, o.a[0], no, yes);
    }
    err(t, op, "<%s> used as a condition: a condition must be an <apply> of lt, leq, gt, geq, eq, neq, "
               "and, or or not",
        name);
    return NULL;
}

static int is_condition_op(xmlNode *op)
{
    static const char *const ops[] = {"lt", "leq", "gt", "geq", "eq", "neq", "and", "or", "not", NULL};
    for (int k = 0; ops[k]; k++)
        if (is_el(op, ops[k]))
            return 1;
    return 0;
}

static ex translate_apply(translator *t, xmlNode *n)
{
    xmlNode *op = first_el(n->children);
    if (!op) {
        err(t, n, "empty <apply>");
        return EX_FAIL;
    }
    operands o;
    if (get_operands(t, op, &o) != 0)
        return EX_FAIL;
    const char *name = el_name(op);

    if (is_el(op, "piecewise")) { /* <apply><piecewise>...</piecewise></apply>, as DAVE-ML files write it */
        if (o.n || o.degree || o.logbase) {
            err(t, op, "<piecewise> applied to operands");
            return EX_FAIL;
        }
        return translate_piecewise(t, op);
    }
    if (is_condition_op(op)) /* a relation used as a number: 1 if it holds, else 0 */
        return mk(cond_if(t, n, "1", "0"), P_ATOM);
    if ((o.degree && !is_el(op, "root")) || (o.logbase && !is_el(op, "log"))) {
        err(t, o.degree ? o.degree : o.logbase, "<%s> is not a qualifier of <%s>",
            el_name(o.degree ? o.degree : o.logbase), name);
        return EX_FAIL;
    }

    ex a[64];
    for (int k = 0; k < o.n; k++) {
        a[k] = translate(t, o.a[k]);
        if (!a[k].s)
            return EX_FAIL;
    }

    if (is_el(op, "plus")) {
        if (want_args(t, op, &o, 1, -1) != 0)
            return EX_FAIL;
        if (o.n == 1)
            return a[0];
        sbuf b = {0};
        sb_puts(&b, a[0].s);
        for (int k = 1; k < o.n; k++) {
            sb_puts(&b, " + ");
            sb_puts(&b, right_operand(t, a[k], P_MUL));
        }
        return mk(keep(t, b.s), P_ADD);
    }
    if (is_el(op, "minus")) {
        if (want_args(t, op, &o, 1, 2) != 0)
            return EX_FAIL;
        if (o.n == 1)
            return mk(kprintf(t, "-%s", wrap(t, a[0], P_POW)), P_NEG);
        return mk(kprintf(t, "%s - %s", a[0].s, right_operand(t, a[1], P_MUL)), P_ADD);
    }
    if (is_el(op, "times")) {
        if (want_args(t, op, &o, 1, -1) != 0)
            return EX_FAIL;
        if (o.n == 1)
            return a[0];
        sbuf b = {0};
        sb_puts(&b, wrap(t, a[0], P_MUL));
        for (int k = 1; k < o.n; k++) {
            sb_puts(&b, "*");
            sb_puts(&b, wrap(t, a[k], P_POW));
        }
        return mk(keep(t, b.s), P_MUL);
    }
    if (is_el(op, "divide")) {
        if (want_args(t, op, &o, 2, 2) != 0)
            return EX_FAIL;
        return mk(kprintf(t, "%s/%s", wrap(t, a[0], P_MUL), wrap(t, a[1], P_POW)), P_MUL);
    }
    if (is_el(op, "power")) {
        if (want_args(t, op, &o, 2, 2) != 0)
            return EX_FAIL;
        return mk(kprintf(t, "%s^%s", wrap(t, a[0], P_ATOM), wrap(t, a[1], P_ATOM)), P_POW);
    }
    if (is_el(op, "root")) {
        if (want_args(t, op, &o, 1, 1) != 0)
            return EX_FAIL;
        if (!o.degree)
            return call1(t, "sqrt", a[0]);
        ex deg = qualifier(t, o.degree);
        if (!deg.s)
            return EX_FAIL;
        if (!strcmp(deg.s, "2"))
            return call1(t, "sqrt", a[0]);
        return mk(kprintf(t, "%s^(1/%s)", wrap(t, a[0], P_ATOM), wrap(t, deg, P_ATOM)), P_POW);
    }
    if (is_el(op, "log")) {
        if (want_args(t, op, &o, 1, 1) != 0)
            return EX_FAIL;
        const char *base = "10";
        if (o.logbase) {
            ex b = qualifier(t, o.logbase);
            if (!b.s)
                return EX_FAIL;
            base = b.s;
        }
        return mk(kprintf(t, "log(%s)/log(%s)", a[0].s, base), P_MUL);
    }
    static const struct {
        const char *el, *fn;
    } unary[] = {{"abs", "abs"},   {"sqrt", "sqrt"}, {"exp", "exp"},       {"ln", "log"},
                 {"sin", "sin"},   {"cos", "cos"},   {"tan", "tan"},       {"arcsin", "asin"},
                 {"arccos", "acos"}, {"arctan", "atan"}, {"floor", "floor"}, {"ceiling", "ceil"}};
    for (size_t k = 0; k < sizeof unary / sizeof unary[0]; k++) {
        if (!is_el(op, unary[k].el))
            continue;
        if (want_args(t, op, &o, 1, 1) != 0)
            return EX_FAIL;
        return call1(t, unary[k].fn, a[0]);
    }
    if (is_el(op, "min") || is_el(op, "max")) {
        if (want_args(t, op, &o, 1, -1) != 0)
            return EX_FAIL;
        ex acc = a[0];
        for (int k = 1; k < o.n; k++)
            acc = mk(kprintf(t, "%s(%s, %s)", name, acc.s, a[k].s), P_ATOM);
        return acc;
    }
    if (is_el(op, "quotient") || is_el(op, "rem")) {
        if (want_args(t, op, &o, 2, 2) != 0)
            return EX_FAIL;
        if (is_el(op, "quotient"))
            return mk(trunc_text(t, kprintf(t, "%s/%s", wrap(t, a[0], P_MUL), wrap(t, a[1], P_POW))),
                      P_ATOM);
        const char *b = reusable(t, a[1].s);
        const char *q = trunc_text(t, kprintf(t, "%s/%s", wrap(t, a[0], P_MUL), wrap(t, mk(b, a[1].prec),
                                                                                      P_POW)));
        return mk(kprintf(t, "%s - %s*%s", a[0].s, wrap(t, mk(b, a[1].prec), P_POW), q), P_ADD);
    }
    if (is_el(op, "csymbol")) {
        const char *url = attr(t, op, "definitionURL");
        const char *txt = text_of(t, op);
        if ((url && strstr(url, "atan2")) || !strcmp(txt, "atan2")) {
            if (want_args(t, op, &o, 2, 2) != 0)
                return EX_FAIL;
            return mk(kprintf(t, "atan2(%s, %s)", a[0].s, a[1].s), P_ATOM);
        }
        err(t, op, "<csymbol> '%s'%s%s is not supported (only atan2)", txt, url ? " " : "",
            url ? url : "");
        return EX_FAIL;
    }
    err(t, op, "MathML operator <%s> is not supported", name);
    return EX_FAIL;
}

static ex translate(translator *t, xmlNode *n)
{
    if (is_el(n, "cn"))
        return translate_cn(t, n);
    if (is_el(n, "ci"))
        return translate_ci(t, n);
    if (is_el(n, "apply"))
        return translate_apply(t, n);
    if (is_el(n, "piecewise"))
        return translate_piecewise(t, n);
    if (is_el(n, "pi"))
        return mk("pi", P_ATOM);
    if (is_el(n, "exponentiale"))
        return mk("exp(1)", P_ATOM);
    if (is_el(n, "true"))
        return mk("1", P_ATOM);
    if (is_el(n, "false"))
        return mk("0", P_ATOM);
    err(t, n, "MathML element <%s> is not supported here", el_name(n));
    return EX_FAIL;
}

/* ---- collecting the file's definitions --------------------------------------------------------------- */
/* Elements that document and do not change what a model computes. */
static int is_documentation(xmlNode *c)
{
    return is_el(c, "description") || is_el(c, "provenance") || is_el(c, "provenanceRef");
}

static int attr_number(translator *t, xmlNode *n, const char *name, double *v)
{
    const char *s = attr(t, n, name);
    if (!s)
        return 0;
    if (parse_number(s, v) != 0) {
        err(t, n, "%s=\"%s\" is not a finite number", name, s);
        return -1;
    }
    return 1;
}

static void collect_variable(translator *t, xmlNode *n)
{
    const char *varid = attr(t, n, "varID");
    if (!varid || !*varid) {
        err(t, n, "<variableDef> without a varID");
        return;
    }
    if (find_var(t, varid) >= 0) {
        err(t, n, "a second variableDef with varID '%s' (the first is at line %d)", varid,
            t->vars[find_var(t, varid)].line);
        return;
    }
    int k = t->nvar++;
    t->vars = xgrow(t->vars, (size_t)t->nvar * sizeof *t->vars);
    t->vx = xgrow(t->vx, (size_t)t->nvar * sizeof *t->vx);
    aero_daveml_var *v = &t->vars[k];
    dml_varx *x = &t->vx[k];
    memset(v, 0, sizeof *v);
    memset(x, 0, sizeof *x);
    x->node = n;
    x->fn = -1;
    v->varid = (char *)varid;
    v->line = node_line(n);
    const char *name = attr(t, n, "name");
    v->name = trim_inplace(kstrdup(t, name ? name : ""));
    for (char *p = v->name; *p; p++)
        if ((unsigned char)*p < 0x20)
            *p = ' ';
    v->units = (char *)unit_text(t, attr(t, n, "units"));
    v->ident = (char *)make_ident(t, varid, NULL);
    claim_name(t, v->ident, kprintf(t, "variableDef '%s'", varid), n);
    int r = attr_number(t, n, "initialValue", &v->initial);
    v->has_initial = r > 0;
    r = attr_number(t, n, "minValue", &x->min);
    x->has_min = r > 0;
    r = attr_number(t, n, "maxValue", &x->max);
    x->has_max = r > 0;
    if (x->has_min && x->has_max && x->min > x->max)
        err(t, n, "minValue %g is larger than maxValue %g", x->min, x->max);

    for (xmlNode *c = first_el(n->children); c; c = next_el(c)) {
        if (is_documentation(c) || is_el(c, "isStdAIAA")) {
            continue;
        } else if (is_el(c, "isInput") || is_el(c, "isControl") || is_el(c, "isDisturbance") ||
                   is_el(c, "isState")) {
            /* a control or disturbance signal, or a state, is an input of the function block */
            v->is_input = 1;
        } else if (is_el(c, "isOutput") || is_el(c, "isStateDeriv")) {
            v->is_output = 1;
        } else if (is_el(c, "uncertainty")) {
            warn(t, c, "<uncertainty> of '%s' is ignored: aerolin evaluates the nominal model", varid);
        } else if (is_el(c, "calculation")) {
            xmlNode *m = first_el(c->children);
            if (!is_el(m, "math") || next_el(m)) {
                err(t, c, "<calculation> must hold exactly one <math> element");
                continue;
            }
            xmlNode *e = first_el(m->children);
            if (!e || next_el(e)) {
                err(t, m, "<math> must hold exactly one expression");
                continue;
            }
            x->math = e;
        } else {
            err(t, c, "<%s> inside <variableDef> is not supported", el_name(c));
        }
    }
}

static int add_bp(translator *t, const char *id, const char *ident, xmlNode *n, xmlNode *vals)
{
    double *v = NULL;
    int cnt = parse_list(t, vals, el_name(vals), &v);
    if (cnt < 0)
        return -1;
    if (cnt < 2) {
        err(t, vals, "<%s> holds %d breakpoint%s; aerolin's tables need at least 2 per dimension",
            el_name(vals), cnt, cnt == 1 ? "" : "s");
        return -1;
    }
    for (int k = 1; k < cnt; k++) {
        if (!(v[k] > v[k - 1])) {
            err(t, vals, "breakpoints must be strictly increasing: value %d (%g) follows %g", k + 1,
                v[k], v[k - 1]);
            return -1;
        }
    }
    GROW(t->bps, t->nbp, t->nbp_cap);
    dml_bp *b = &t->bps[t->nbp];
    b->id = id;
    b->ident = ident;
    b->node = n;
    b->n = cnt;
    b->v = v;
    claim_name(t, ident, kprintf(t, "breakpoint set '%s'", *id ? id : ident), n);
    return t->nbp++;
}

static void collect_breakpoints(translator *t, xmlNode *n)
{
    const char *id = attr(t, n, "bpID");
    if (!id || !*id) {
        err(t, n, "<breakpointDef> without a bpID");
        return;
    }
    if (find_bp(t, id) >= 0) {
        err(t, n, "a second breakpointDef with bpID '%s'", id);
        return;
    }
    xmlNode *vals = NULL;
    for (xmlNode *c = first_el(n->children); c; c = next_el(c)) {
        if (is_documentation(c))
            continue;
        if (is_el(c, "bpVals") && !vals)
            vals = c;
        else
            err(t, c, "<%s> inside <breakpointDef> is not supported", el_name(c));
    }
    if (!vals) {
        err(t, n, "<breakpointDef> '%s' has no <bpVals>", id);
        return;
    }
    add_bp(t, id, make_ident(t, id, NULL), n, vals);
}

/* A gridded table (griddedTableDef or griddedTable); ident_base names it. Returns its index or -1. */
static int collect_table(translator *t, xmlNode *n, const char *id, const char *ident_base)
{
    xmlNode *refs = NULL, *data = NULL;
    for (xmlNode *c = first_el(n->children); c; c = next_el(c)) {
        if (is_documentation(c))
            continue;
        if (is_el(c, "breakpointRefs") && !refs)
            refs = c;
        else if (is_el(c, "dataTable") && !data)
            data = c;
        else if (is_el(c, "uncertainty") || is_el(c, "confidenceBound"))
            warn(t, c, "<%s> of a table is ignored: aerolin evaluates the nominal model", el_name(c));
        else
            err(t, c, "<%s> inside <%s> is not supported", el_name(c), el_name(n));
    }
    if (!refs || !data) {
        err(t, n, "<%s> needs <breakpointRefs> and <dataTable>", el_name(n));
        return -1;
    }
    dml_table tb = {0};
    tb.id = id;
    tb.ident_base = ident_base;
    tb.node = n;
    tb.data_node = data;
    int ok = 1;
    long expect = 1;
    for (xmlNode *c = first_el(refs->children); c; c = next_el(c)) {
        if (!is_el(c, "bpRef")) {
            err(t, c, "<%s> inside <breakpointRefs> (only <bpRef>)", el_name(c));
            ok = 0;
            continue;
        }
        const char *bp = attr(t, c, "bpID");
        int k = bp ? find_bp(t, bp) : -1;
        if (k < 0) {
            err(t, c, "<bpRef bpID=\"%s\">: no breakpointDef has that bpID", bp ? bp : "");
            ok = 0;
            continue;
        }
        if (tb.nbp == AERO_DML_MAX_DIMS) {
            err(t, c, "table '%s' has more than %d dimensions, the most aerolin's tables have",
                id ? id : ident_base, AERO_DML_MAX_DIMS);
            ok = 0;
            break;
        }
        tb.bps = xgrow(tb.bps, (size_t)(tb.nbp + 1) * sizeof *tb.bps);
        tb.bps[tb.nbp++] = k;
        expect *= t->bps[k].n;
        if (expect > 100000000L) {
            err(t, refs, "table '%s' would have more than 10^8 values", id ? id : ident_base);
            ok = 0;
            break;
        }
    }
    if (tb.bps)
        keep(t, tb.bps);
    if (tb.nbp == 0 && ok) {
        err(t, refs, "<breakpointRefs> names no breakpoint set");
        ok = 0;
    }
    if (!ok)
        return -1;
    tb.nval = parse_list(t, data, "dataTable", &tb.vals);
    if (tb.nval < 0)
        return -1;
    if (tb.nval != expect) {
        sbuf dims = {0};
        for (int k = 0; k < tb.nbp; k++)
            sb_printf(&dims, "%s%d", k ? " x " : "", t->bps[tb.bps[k]].n);
        err(t, data, "table '%s' has %d values; its breakpoint sets (%s) need %ld", id ? id : ident_base,
            tb.nval, dims.s, expect);
        free(dims.s);
        return -1;
    }
    GROW(t->tables, t->ntable, t->ntable_cap);
    t->tables[t->ntable] = tb;
    return t->ntable++;
}

static void reject_ungridded(translator *t, xmlNode *n)
{
    if (is_el(n, "ungriddedTableDef")) {
        t->ungridded = xgrow(t->ungridded, (size_t)(t->nungridded + 1) * sizeof *t->ungridded);
        t->ungridded[t->nungridded++] = n;
    }
    err(t, n, "<%s>: ungridded tables are not supported by aerolin (only gridded tables: "
              "breakpointDef + griddedTableDef)",
        el_name(n));
}

/* Reads independentVarRef/independentVarPts attributes shared by both forms. */
static int read_arg(translator *t, xmlNode *c, dml_arg *a, int allow_minmax)
{
    memset(a, 0, sizeof *a);
    a->node = c;
    const char *varid = attr(t, c, "varID");
    a->var = varid ? find_var(t, varid) : -1;
    if (a->var < 0) {
        err(t, c, "<%s varID=\"%s\">: no variableDef has that varID", el_name(c), varid ? varid : "");
        return -1;
    }
    int ok = 0;
    if (allow_minmax) {
        int r1 = attr_number(t, c, "min", &a->min), r2 = attr_number(t, c, "max", &a->max);
        if (r1 < 0 || r2 < 0)
            ok = -1;
        a->has_min = r1 > 0;
        a->has_max = r2 > 0;
        if (a->has_min && a->has_max && a->min > a->max) {
            err(t, c, "min %g is larger than max %g", a->min, a->max);
            ok = -1;
        }
    }
    const char *ex = attr(t, c, "extrapolate");
    if (!ex || !strcmp(ex, "neither")) {
        a->extrap_lo = a->extrap_hi = 0;
    } else if (!strcmp(ex, "min")) {
        a->extrap_lo = 1;
    } else if (!strcmp(ex, "max")) {
        a->extrap_hi = 1;
    } else if (!strcmp(ex, "both")) {
        a->extrap_lo = a->extrap_hi = 1;
    } else {
        err(t, c, "extrapolate=\"%s\" (neither, min, max or both)", ex);
        ok = -1;
    }
    const char *ip = attr(t, c, "interpolate");
    if (!ip || !strcmp(ip, "linear")) {
        a->cubic = 0;
    } else if (!strcmp(ip, "cubicSpline")) {
        a->cubic = 1;
        warn(t, c, "interpolate=\"cubicSpline\": aerolin's cubic tables are C1 Hermite with three-point "
                   "slopes, whose values between breakpoints differ from a cubic spline's");
    } else if (!strcmp(ip, "discrete") || !strcmp(ip, "floor") || !strcmp(ip, "ceiling") ||
               !strcmp(ip, "quadraticSpline")) {
        err(t, c, "interpolate=\"%s\" is not supported (linear or cubicSpline)", ip);
        ok = -1;
    } else {
        err(t, c, "interpolate=\"%s\" is not a DAVE-ML interpolation", ip);
        ok = -1;
    }
    return ok;
}

static void define_by_function(translator *t, xmlNode *fnode, xmlNode *depnode, int fn)
{
    const char *varid = attr(t, depnode, "varID");
    int v = varid ? find_var(t, varid) : -1;
    if (v < 0) {
        err(t, depnode, "<%s varID=\"%s\">: no variableDef has that varID", el_name(depnode),
            varid ? varid : "");
        return;
    }
    if (t->vx[v].math) {
        err(t, fnode, "function defines '%s', which already has a <calculation> (line %d)", varid,
            node_line(t->vx[v].math));
        return;
    }
    if (t->vx[v].fn >= 0) {
        err(t, fnode, "a second function defines '%s' (the first is at line %d)", varid,
            node_line(t->fns[t->vx[v].fn].node));
        return;
    }
    t->vx[v].fn = fn;
    t->fns[fn].dep = v;
}

static void collect_function(translator *t, xmlNode *n)
{
    GROW(t->fns, t->nfn, t->nfn_cap);
    int fi = t->nfn;
    dml_fn *f = &t->fns[fi];
    memset(f, 0, sizeof *f);
    f->node = n;
    f->dep = -1;
    f->table = -1;
    const char *fname = attr(t, n, "name");
    xmlNode *dep = NULL, *defn = NULL, *deppts = NULL;
    int nindep_pts = 0, nindep_ref = 0, ok = 1;
    xmlNode *pts[AERO_DML_MAX_DIMS];
    for (xmlNode *c = first_el(n->children); c; c = next_el(c)) {
        if (is_documentation(c))
            continue;
        if (is_el(c, "independentVarRef")) {
            nindep_ref++;
            f->args = xgrow(f->args, (size_t)(f->nargs + 1) * sizeof *f->args);
            if (read_arg(t, c, &f->args[f->nargs], 1) == 0)
                f->nargs++;
            else
                ok = 0;
        } else if (is_el(c, "independentVarPts")) {
            if (nindep_pts == AERO_DML_MAX_DIMS) {
                err(t, c, "function '%s' has more than %d independentVarPts, the most aerolin's tables have",
                    fname ? fname : "", AERO_DML_MAX_DIMS);
                ok = 0;
                continue;
            }
            pts[nindep_pts++] = c;
            f->args = xgrow(f->args, (size_t)(f->nargs + 1) * sizeof *f->args);
            if (read_arg(t, c, &f->args[f->nargs], 0) == 0)
                f->nargs++;
            else
                ok = 0;
        } else if (is_el(c, "dependentVarRef") && !dep && !deppts) {
            dep = c;
        } else if (is_el(c, "dependentVarPts") && !dep && !deppts) {
            deppts = c;
        } else if (is_el(c, "functionDefn") && !defn) {
            defn = c;
        } else {
            err(t, c, "<%s> inside <function> is not supported here", el_name(c));
            ok = 0;
        }
    }
    if (f->args)
        keep(t, f->args);
    t->nfn++;
    if (!ok)
        return;
    if (nindep_pts && nindep_ref) {
        err(t, n, "function '%s' mixes independentVarPts and independentVarRef", fname ? fname : "");
        return;
    }
    if (nindep_pts) {
        if (!deppts) {
            err(t, n, "function '%s' with independentVarPts needs a dependentVarPts", fname ? fname : "");
            return;
        }
        define_by_function(t, n, deppts, fi);
        if (f->dep < 0)
            return;
        /* a private table: breakpoints PREFIX_var_bpK, table PREFIX_var_table */
        const char *dep_id = t->vars[f->dep].varid;
        dml_table tb = {0};
        tb.ident_base = make_ident(t, dep_id, "table");
        tb.node = n;
        tb.data_node = deppts;
        long expect = 1;
        tb.bps = keep(t, xalloc((size_t)nindep_pts * sizeof *tb.bps));
        for (int k = 0; k < nindep_pts; k++) {
            int b = add_bp(t, "", make_ident(t, dep_id, kprintf(t, "bp%d", k + 1)), pts[k], pts[k]);
            if (b < 0)
                return;
            tb.bps[k] = b;
            expect *= t->bps[b].n;
        }
        tb.nbp = nindep_pts;
        tb.nval = parse_list(t, deppts, "dependentVarPts", &tb.vals);
        if (tb.nval < 0)
            return;
        if (tb.nval != expect) {
            err(t, deppts, "dependentVarPts has %d values; the independentVarPts need %ld", tb.nval,
                expect);
            return;
        }
        GROW(t->tables, t->ntable, t->ntable_cap);
        t->tables[t->ntable] = tb;
        t->fns[fi].table = t->ntable++;
        return;
    }
    if (!nindep_ref || !dep || !defn) {
        err(t, n, "function '%s' needs independentVarRef elements, a dependentVarRef and a functionDefn",
            fname ? fname : "");
        return;
    }
    define_by_function(t, n, dep, fi);
    f = &t->fns[fi];
    if (f->dep < 0)
        return;
    xmlNode *body = first_el(defn->children);
    if (!body || next_el(body)) {
        err(t, defn, "<functionDefn> must hold exactly one table or table reference");
        return;
    }
    if (is_el(body, "griddedTableRef")) {
        const char *id = attr(t, body, "gtID");
        int k = id ? find_table(t, id) : -1;
        if (k < 0) {
            for (int u = 0; id && u < t->nungridded; u++) {
                const char *utid = attr(t, t->ungridded[u], "utID");
                if (utid && !strcmp(utid, id)) {
                    err(t, body, "<griddedTableRef gtID=\"%s\"> refers to the ungriddedTableDef at line %d; "
                                 "ungridded tables are not supported",
                        id, node_line(t->ungridded[u]));
                    return;
                }
            }
            err(t, body, "<griddedTableRef gtID=\"%s\">: no griddedTableDef has that gtID", id ? id : "");
            return;
        }
        f->table = k;
    } else if (is_el(body, "griddedTableDef")) {
        /* collected before the functions (so references to it resolve); find it by its node */
        for (int k = 0; k < t->ntable; k++)
            if (t->tables[k].node == body)
                f->table = k;
        if (f->table < 0)
            return; /* it had errors */
    } else if (is_el(body, "griddedTable")) {
        f->table = collect_table(t, body, NULL, make_ident(t, t->vars[f->dep].varid, "table"));
        if (f->table < 0)
            return;
    } else if (is_el(body, "ungriddedTableRef") || is_el(body, "ungriddedTableDef") ||
               is_el(body, "ungriddedTable")) {
        reject_ungridded(t, body);
        return;
    } else {
        err(t, body, "<%s> inside <functionDefn> is not supported", el_name(body));
        return;
    }
    if (t->tables[f->table].nbp != f->nargs) {
        err(t, n, "function '%s' has %d independent variable%s but its table has %d breakpoint set%s",
            fname ? fname : "", f->nargs, f->nargs == 1 ? "" : "s", t->tables[f->table].nbp,
            t->tables[f->table].nbp == 1 ? "" : "s");
        f->table = -1;
    }
}

/* The table statement a function uses: the table with that function's extrapolation per argument. */
static void choose_variant(translator *t, dml_fn *f)
{
    dml_table *tb = &t->tables[f->table];
    char *modes = keep(t, xalloc((size_t)f->nargs + 1));
    int cubic = f->nargs > 0 && f->args[0].cubic;
    for (int k = 0; k < f->nargs; k++) {
        modes[k] = f->args[k].extrap_lo || f->args[k].extrap_hi ? 'l' : 'c';
        if (f->args[k].cubic != cubic) {
            err(t, f->args[k].node, "interpolate differs between the arguments of one table; aerolin "
                                    "interpolates a table in one way (linear or cubicSpline)");
            f->table = -1;
            return;
        }
    }
    for (int k = 0; k < tb->nvariant; k++) {
        if (!strcmp(tb->variants[k].modes, modes) && tb->variants[k].cubic == cubic) {
            f->variant = k;
            return;
        }
    }
    tb->variants = xgrow(tb->variants, (size_t)(tb->nvariant + 1) * sizeof *tb->variants);
    dml_variant *v = &tb->variants[tb->nvariant];
    v->modes = modes;
    v->cubic = cubic;
    if (tb->nvariant == 0) {
        v->ident = tb->ident_base;
    } else {
        v->ident = kprintf(t, "%s_v%d", tb->ident_base, tb->nvariant + 1);
    }
    claim_name(t, v->ident, kprintf(t, "table '%s'", tb->id ? tb->id : tb->ident_base), tb->node);
    f->variant = tb->nvariant++;
}

/* ---- writing the model text -------------------------------------------------------------------------- */
static void emit_table(translator *t, dml_table *tb, dml_variant *v)
{
    sbuf head = {0};
    sb_printf(&head, "table %s(", v->ident);
    for (int k = 0; k < tb->nbp; k++)
        sb_printf(&head, "%s%s %s", k ? ", " : "", t->bps[tb->bps[k]].ident,
                  v->modes[k] == 'l' ? "linear" : "clamp");
    sb_printf(&head, ")%s = ", v->cubic ? " cubic" : "");
    int per_line = t->bps[tb->bps[tb->nbp - 1]].n;
    while (per_line > 12 && per_line % 2 == 0)
        per_line /= 2;
    if (per_line > 12)
        per_line = 10;
    emit_list(t, node_line(tb->data_node), head.s, tb->vals, tb->nval, per_line);
    free(head.s);
}

/* The argument of a lookup: the variable limited by the function's min/max and, where the table
 * extrapolates linearly on one side only, held at the last breakpoint on the other side. */
static const char *lookup_arg(translator *t, const dml_arg *a, const dml_bp *bp, char mode)
{
    const char *x = t->vars[a->var].ident;
    int has_lo = a->has_min, has_hi = a->has_max;
    double lo = a->min, hi = a->max;
    if (mode == 'l') {
        if (!a->extrap_lo && (!has_lo || lo < bp->v[0])) {
            has_lo = 1;
            lo = bp->v[0];
        }
        if (!a->extrap_hi && (!has_hi || hi > bp->v[bp->n - 1])) {
            has_hi = 1;
            hi = bp->v[bp->n - 1];
        }
    } else {
        /* a clamped table already holds its end values: limits outside the breakpoints change nothing */
        if (has_lo && lo <= bp->v[0])
            has_lo = 0;
        if (has_hi && hi >= bp->v[bp->n - 1])
            has_hi = 0;
    }
    char slo[40], shi[40];
    aero_number_text(lo, slo);
    aero_number_text(hi, shi);
    if (has_lo && has_hi)
        return kprintf(t, "min(max(%s, %s), %s)", x, slo, shi);
    if (has_lo)
        return kprintf(t, "max(%s, %s)", x, slo);
    if (has_hi)
        return kprintf(t, "min(%s, %s)", x, shi);
    return x;
}

static void emit_variable(translator *t, int k, const aero_loc *bind_loc)
{
    aero_daveml_var *v = &t->vars[k];
    dml_varx *x = &t->vx[k];
    t->cur_ident = v->ident;
    t->cur_line = v->line;
    t->naux = 0;
    const char *text = NULL;
    int line = v->line;
    if (x->math) {
        ex e = translate(t, x->math);
        text = e.s;
    } else if (x->fn >= 0) {
        dml_fn *f = &t->fns[x->fn];
        if (f->table < 0)
            return; /* reported */
        dml_table *tb = &t->tables[f->table];
        dml_variant *var = &tb->variants[f->variant];
        sbuf b = {0};
        sb_printf(&b, "%s(", var->ident);
        for (int a = 0; a < f->nargs; a++)
            sb_printf(&b, "%s%s", a ? ", " : "",
                      lookup_arg(t, &f->args[a], &t->bps[tb->bps[a]], var->modes[a]));
        sb_puts(&b, ")");
        text = keep(t, b.s);
        line = node_line(f->node);
    } else if (x->binding) {
        text = kprintf(t, "(%s)", x->binding);
        line = 0;
    } else if (v->has_initial) {
        text = number_ex(t, v->initial).s;
    } else {
        if (bind_loc) {
            aero_error(t->d, *bind_loc,
                       "DAVE-ML input '%s' of %s has no initialValue and is not bound here", v->varid,
                       t->path);
            aero_loc l = {t->path, v->line, 0};
            aero_note(t->d, l, "'%s' is declared here", v->varid);
            t->errors++;
        } else {
            err(t, x->node, "input variable '%s' has no initialValue and is not bound", v->varid);
        }
        return;
    }
    if (!text)
        return;
    if (x->has_min || x->has_max) {
        char slo[40], shi[40];
        aero_number_text(x->min, slo);
        aero_number_text(x->max, shi);
        if (x->has_min && x->has_max)
            text = kprintf(t, "min(max(%s, %s), %s)", text, slo, shi);
        else if (x->has_min)
            text = kprintf(t, "max(%s, %s)", text, slo);
        else
            text = kprintf(t, "min(%s, %s)", text, shi);
    }
    emit_line(t, line, kprintf(t, "let %s = %s%s%s%s", v->ident, text, v->units[0] ? " [" : "",
                               v->units, v->units[0] ? "]" : ""));
}

/* The variables an expression refers to, by <ci>. */
static void collect_refs(translator *t, xmlNode *n, int **refs, int *nrefs)
{
    for (xmlNode *c = first_el(n); c; c = next_el(c)) {
        if (is_el(c, "ci")) {
            int v = find_var(t, text_of(t, c));
            if (v >= 0) {
                *refs = xgrow(*refs, (size_t)(*nrefs + 1) * sizeof **refs);
                (*refs)[(*nrefs)++] = v;
            }
        } else {
            collect_refs(t, c->children, refs, nrefs);
        }
    }
}

/* Emits variable k after the variables it uses (state: 0 new, 1 in progress, 2 written). A cycle is
 * left for the front end to report, with the names of the variables on it. */
static void emit_in_order(translator *t, int k, int *state, const aero_loc *bind_loc)
{
    if (state[k])
        return;
    state[k] = 1;
    int *refs = NULL, nrefs = 0;
    if (t->vx[k].math) {
        collect_refs(t, t->vx[k].math, &refs, &nrefs);
    } else if (t->vx[k].fn >= 0) {
        const dml_fn *f = &t->fns[t->vx[k].fn];
        for (int a = 0; a < f->nargs; a++) {
            refs = xgrow(refs, (size_t)(nrefs + 1) * sizeof *refs);
            refs[nrefs++] = f->args[a].var;
        }
    }
    for (int r = 0; r < nrefs; r++)
        emit_in_order(t, refs[r], state, bind_loc);
    free(refs);
    emit_variable(t, k, bind_loc);
    state[k] = 2;
}

/* ---- check cases ------------------------------------------------------------------------------------- */
/* The variable a check-case signal means: by varID, or by name (several variables may share a name:
 * an input signal then means the input, an output signal the output). */
static int resolve_signal(translator *t, xmlNode *sig, const char *name, const char *varid, int want_input)
{
    if (varid) {
        int k = find_var(t, varid);
        if (k < 0)
            err(t, sig, "check case signal: no variableDef has varID '%s'", varid);
        return k;
    }
    int found = -1, nfound = 0, preferred = -1, npreferred = 0;
    for (int k = 0; k < t->nvar; k++) {
        if (strcmp(t->vars[k].name, name))
            continue;
        found = k;
        nfound++;
        int fits = want_input ? t->vars[k].role == AERO_DML_INPUT : t->vars[k].is_output;
        if (fits) {
            preferred = k;
            npreferred++;
        }
    }
    if (npreferred == 1)
        return preferred;
    if (nfound == 1)
        return found;
    if (nfound > 1) {
        err(t, sig, "check case signal '%s': %d variables have that name", name, nfound);
        return -1;
    }
    int k = find_var(t, name); /* some files give the varID as the signal name */
    if (k < 0)
        err(t, sig, "check case signal '%s': no variableDef has that name or varID", name);
    return k;
}

static int read_signals(translator *t, xmlNode *list, int want_input, int need_tol, aero_daveml_signal **out)
{
    int n = 0;
    aero_daveml_signal *s = NULL;
    for (xmlNode *c = first_el(list->children); c; c = next_el(c)) {
        if (!is_el(c, "signal")) {
            err(t, c, "<%s> inside <%s> (only <signal>)", el_name(c), el_name(list));
            continue;
        }
        const char *name = NULL, *varid = NULL, *value = NULL, *tol = NULL;
        for (xmlNode *e = first_el(c->children); e; e = next_el(e)) {
            if (is_el(e, "signalName"))
                name = text_of(t, e);
            else if (is_el(e, "varID") || is_el(e, "signalID"))
                varid = text_of(t, e);
            else if (is_el(e, "signalValue"))
                value = text_of(t, e);
            else if (is_el(e, "tol"))
                tol = text_of(t, e);
            else if (!is_el(e, "signalUnits"))
                err(t, e, "<%s> inside <signal> is not supported", el_name(e));
        }
        if ((!name && !varid) || !value) {
            err(t, c, "<signal> needs a signalName or varID and a signalValue");
            continue;
        }
        aero_daveml_signal sg = {0};
        sg.line = node_line(c);
        sg.var = resolve_signal(t, c, name, varid, want_input);
        if (sg.var < 0)
            continue;
        if (parse_number(value, &sg.value) != 0) {
            err(t, c, "signalValue '%s' is not a finite number", value);
            continue;
        }
        if (tol) {
            if (parse_number(tol, &sg.tol) != 0 || sg.tol < 0) {
                err(t, c, "tol '%s' is not a non-negative number", tol);
                continue;
            }
            sg.has_tol = 1;
        } else if (need_tol) {
            err(t, c, "output signal '%s' has no <tol>", name ? name : varid);
            continue;
        }
        s = xgrow(s, (size_t)(n + 1) * sizeof *s);
        s[n++] = sg;
    }
    *out = s;
    return n;
}

static void collect_checks(translator *t, xmlNode *cd, aero_daveml_info *info)
{
    for (xmlNode *c = first_el(cd->children); c; c = next_el(c)) {
        if (is_documentation(c))
            continue;
        if (!is_el(c, "staticShot")) {
            err(t, c, "<%s> inside <checkData> is not supported (only staticShot)", el_name(c));
            continue;
        }
        aero_daveml_shot shot = {0};
        const char *name = attr(t, c, "name");
        shot.name = xstrdup(name ? name : "");
        for (char *p = shot.name; *p; p++)
            if ((unsigned char)*p < 0x20)
                *p = ' ';
        shot.line = node_line(c);
        for (xmlNode *e = first_el(c->children); e; e = next_el(e)) {
            if (is_documentation(e))
                continue;
            if (is_el(e, "checkInputs") && !shot.in)
                shot.nin = read_signals(t, e, 1, 0, &shot.in);
            else if (is_el(e, "internalValues") && !shot.internal)
                shot.ninternal = read_signals(t, e, 0, 0, &shot.internal);
            else if (is_el(e, "checkOutputs") && !shot.out)
                shot.nout = read_signals(t, e, 0, 1, &shot.out);
            else
                err(t, e, "<%s> inside <staticShot> is not supported", el_name(e));
        }
        for (int k = 0; k < shot.nin; k++) {
            if (t->vars[shot.in[k].var].role != AERO_DML_INPUT) {
                err(t, c, "check case '%s' sets '%s', which the model computes", shot.name,
                    t->vars[shot.in[k].var].varid);
            }
        }
        info->shots = xgrow(info->shots, (size_t)(info->nshot + 1) * sizeof *info->shots);
        info->shots[info->nshot++] = shot;
    }
}

/* ---- libxml2 messages as diagnostics ------------------------------------------------------------------ */
static void xml_error(void *ctx, xmlErrorPtr e)
{
    translator *t = ctx;
    if (!e || e->level == XML_ERR_NONE)
        return;
    char msg[512];
    snprintf(msg, sizeof msg, "%s", e->message ? e->message : "XML error");
    size_t n = strlen(msg);
    while (n > 0 && (msg[n - 1] == '\n' || msg[n - 1] == ' '))
        msg[--n] = '\0';
    aero_loc loc = {t->path, e->line > 0 ? e->line : 0, e->int2 > 0 ? e->int2 : 0};
    if (e->level == XML_ERR_WARNING) {
        aero_warning(t->d, loc, "%s", msg);
    } else {
        aero_error(t->d, loc, "%s", msg);
        t->errors++;
    }
}

/* ---- the entry point ---------------------------------------------------------------------------------- */
void aero_daveml_info_free(aero_daveml_info *info)
{
    if (!info)
        return;
    for (int k = 0; k < info->nvar; k++) {
        free(info->vars[k].varid);
        free(info->vars[k].ident);
        free(info->vars[k].name);
        free(info->vars[k].units);
    }
    free(info->vars);
    for (int k = 0; k < info->nshot; k++) {
        free(info->shots[k].name);
        free(info->shots[k].in);
        free(info->shots[k].out);
        free(info->shots[k].internal);
    }
    free(info->shots);
    free(info->model_name);
    free(info->description);
    memset(info, 0, sizeof *info);
}

/* A description as one line: white space runs become one space, and a long text is cut at a word. */
static char *one_line(const char *s)
{
    size_t n = strlen(s), k = 0;
    char *r = xalloc(n + 4);
    for (const char *p = s; *p; p++) {
        if (isspace((unsigned char)*p) || (unsigned char)*p < 0x20) {
            if (k > 0 && r[k - 1] != ' ')
                r[k++] = ' ';
        } else {
            r[k++] = *p;
        }
    }
    while (k > 0 && r[k - 1] == ' ')
        k--;
    r[k] = '\0';
    if (k > 100) {
        size_t cut = 100;
        while (cut > 40 && r[cut] != ' ')
            cut--;
        strcpy(r + cut, "...");
    }
    return r;
}

static void fill_info(translator *t, xmlNode *root, aero_daveml_info *info)
{
    const char *name = NULL, *desc = NULL;
    for (xmlNode *c = first_el(root->children); c; c = next_el(c)) {
        if (!is_el(c, "fileHeader"))
            continue;
        name = attr(t, c, "name");
        for (xmlNode *e = first_el(c->children); e; e = next_el(e))
            if (is_el(e, "description"))
                desc = text_of(t, e);
    }
    if (!name || !*name) {
        const char *base = strrchr(t->path, '/');
        base = base ? base + 1 : t->path;
        char *b = kstrdup(t, base);
        char *dot = strrchr(b, '.');
        if (dot && dot != b)
            *dot = '\0';
        name = b;
    }
    info->model_name = xstrdup(name);
    info->description = one_line(desc ? desc : "");
    info->nvar = t->nvar;
    info->vars = xalloc((size_t)(t->nvar ? t->nvar : 1) * sizeof *info->vars);
    for (int k = 0; k < t->nvar; k++) {
        info->vars[k] = t->vars[k];
        info->vars[k].varid = xstrdup(t->vars[k].varid);
        info->vars[k].ident = xstrdup(t->vars[k].ident);
        info->vars[k].name = xstrdup(t->vars[k].name);
        info->vars[k].units = xstrdup(t->vars[k].units);
    }
}

/* The file's bytes, with old-Mac line ends (a CR alone) made LF: XML reads them as line ends, but
 * libxml2 counts lines by LF only, and messages need the right line. */
static char *read_file(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    size_t cap = 65536, n = 0;
    char *buf = xalloc(cap);
    size_t got;
    while ((got = fread(buf + n, 1, cap - n, f)) > 0) {
        n += got;
        if (n == cap)
            buf = xgrow(buf, cap *= 2);
    }
    int bad = ferror(f);
    fclose(f);
    if (bad) {
        free(buf);
        errno = EIO;
        return NULL;
    }
    for (size_t k = 0; k < n; k++)
        if (buf[k] == '\r' && (k + 1 == n || buf[k + 1] != '\n'))
            buf[k] = '\n';
    *len = n;
    return buf;
}

/* info_only: collect and check the definitions and read the check cases, but write no text. */
static int run(const char *path, const char *prefix, int nbind, const char *const *bind_names,
               const char *const *bind_exprs, const aero_loc *bind_loc, aero_diag *d, char **text,
               int **lines, int *nlines, aero_daveml_info *info, int info_only)
{
    translator tr = {0}, *t = &tr;
    t->info_only = info_only;
    t->path = path;
    t->prefix = prefix;
    t->d = d;
    *text = NULL;
    *lines = NULL;
    *nlines = 0;
    if (info)
        memset(info, 0, sizeof *info);
    aero_loc file_loc = {path, 0, 0};
    if (!prefix || !valid_ident(prefix)) {
        aero_error(d, bind_loc ? *bind_loc : file_loc,
                   "'%s' cannot prefix the names of a DAVE-ML file: it must be an identifier (letters, "
                   "digits and single '_', starting with a letter, not ending with '_')",
                   prefix ? prefix : "");
        return -1;
    }

    xmlDoc *doc = NULL;
    size_t len = 0;
    char *buf = read_file(path, &len);
    if (!buf) {
        aero_error(d, file_loc, "cannot read the DAVE-ML file: %s", strerror(errno));
        t->errors++;
        goto done;
    }
    xmlSetStructuredErrorFunc(t, xml_error);
    doc = len > INT32_MAX ? NULL : xmlReadMemory(buf, (int)len, path, NULL, XML_PARSE_NONET | XML_PARSE_BIG_LINES);
    xmlSetStructuredErrorFunc(NULL, NULL);
    free(buf);
    if (!doc) {
        if (!t->errors) {
            aero_error(d, file_loc, "cannot parse the DAVE-ML file");
            t->errors++;
        }
        goto done;
    }
    xmlNode *root = xmlDocGetRootElement(doc);
    if (!is_el(root, "DAVEfunc")) {
        err(t, root, "not a DAVE-ML file: the root element is <%s>, not <DAVEfunc>",
            root ? el_name(root) : "(none)");
        goto done;
    }

    /* Pass 1: variables and breakpoint sets; pass 2: tables (also those written inside functions, so
     * griddedTableRefs resolve whatever the order); pass 3: functions. */
    xmlNode *checks = NULL;
    for (xmlNode *c = first_el(root->children); c; c = next_el(c)) {
        if (is_el(c, "variableDef"))
            collect_variable(t, c);
        else if (is_el(c, "breakpointDef"))
            collect_breakpoints(t, c);
        else if (is_el(c, "checkData"))
            checks = c;
        else if (!is_el(c, "fileHeader") && !is_el(c, "griddedTableDef") &&
                 !is_el(c, "ungriddedTableDef") && !is_el(c, "function"))
            err(t, c, "<%s> is not a DAVE-ML element aerolin knows", el_name(c));
    }
    for (xmlNode *c = first_el(root->children); c; c = next_el(c)) {
        xmlNode *gt = NULL;
        if (is_el(c, "griddedTableDef")) {
            gt = c;
        } else if (is_el(c, "ungriddedTableDef")) {
            reject_ungridded(t, c);
        } else if (is_el(c, "function")) {
            for (xmlNode *e = first_el(c->children); e; e = next_el(e))
                if (is_el(e, "functionDefn") && is_el(first_el(e->children), "griddedTableDef"))
                    gt = first_el(e->children);
        }
        if (!gt)
            continue;
        const char *id = attr(t, gt, "gtID");
        if (!id || !*id) {
            err(t, gt, "<griddedTableDef> without a gtID");
            continue;
        }
        if (find_table(t, id) >= 0) {
            err(t, gt, "a second griddedTableDef with gtID '%s'", id);
            continue;
        }
        collect_table(t, gt, id, make_ident(t, id, NULL));
    }
    for (xmlNode *c = first_el(root->children); c; c = next_el(c))
        if (is_el(c, "function"))
            collect_function(t, c);

    for (int k = 0; k < t->nvar; k++)
        t->vars[k].role = t->vx[k].math || t->vx[k].fn >= 0 ? AERO_DML_COMPUTED : AERO_DML_INPUT;

    for (int b = 0; b < nbind; b++) {
        aero_loc loc = bind_loc ? *bind_loc : file_loc;
        int k = find_var(t, bind_names[b]);
        if (k < 0) {
            aero_error(d, loc, "'%s' is not a variable of %s", bind_names[b], path);
            t->errors++;
        } else if (t->vars[k].role != AERO_DML_INPUT) {
            aero_error(d, loc, "'%s' is computed by %s, so it cannot be bound", bind_names[b], path);
            aero_loc l = {path, t->vars[k].line, 0};
            aero_note(d, l, "'%s' is declared here", bind_names[b]);
            t->errors++;
        } else if (t->vx[k].binding) {
            aero_error(d, loc, "'%s' is bound twice", bind_names[b]);
            t->errors++;
        } else {
            t->vx[k].binding = bind_exprs[b];
        }
    }

    for (int f = 0; f < t->nfn; f++)
        if (t->fns[f].table >= 0)
            choose_variant(t, &t->fns[f]);

    /* The text: breakpoint sets, tables, then one definition per variable. */
    for (int b = 0; b < t->nbp && !info_only; b++) {
        dml_bp *bp = &t->bps[b];
        emit_list(t, node_line(bp->node), kprintf(t, "breakpoints %s = ", bp->ident), bp->v, bp->n, 12);
    }
    for (int k = 0; k < t->ntable && !info_only; k++) {
        dml_table *tb = &t->tables[k];
        if (tb->nvariant == 0) {
            /* not used by any function: still part of the file, written with the defaults */
            dml_fn none = {0};
            none.table = k;
            none.nargs = tb->nbp;
            none.args = keep(t, xalloc((size_t)tb->nbp * sizeof *none.args));
            choose_variant(t, &none);
        }
        for (int v = 0; v < tb->nvariant; v++)
            emit_table(t, tb, &tb->variants[v]);
    }
    if (!info_only) {
        /* dependencies first, otherwise in file order: the text reads top-down */
        int *state = xalloc((size_t)(t->nvar ? t->nvar : 1) * sizeof *state);
        for (int k = 0; k < t->nvar; k++)
            emit_in_order(t, k, state, bind_loc);
        free(state);
    }

    if (info) {
        fill_info(t, root, info);
        if (checks)
            collect_checks(t, checks, info);
    }

done:
    if (doc)
        xmlFreeDoc(doc);
    for (int k = 0; k < t->ntable; k++)
        free(t->tables[k].variants);
    free(t->vars);
    free(t->vx);
    free(t->bps);
    free(t->tables);
    free(t->fns);
    free(t->names);
    free(t->name_lines);
    free(t->ungridded);
    for (int k = 0; k < t->npool; k++)
        free(t->pool[k]);
    free(t->pool);
    if (t->errors) {
        free(t->out.s);
        free(t->lines);
        if (info)
            aero_daveml_info_free(info);
        return -1;
    }
    if (info_only) {
        free(t->out.s);
        free(t->lines);
        return 0;
    }
    *text = t->out.s ? t->out.s : xstrdup("");
    *lines = t->lines ? t->lines : xalloc(sizeof(int));
    *nlines = t->nlines;
    return 0;
}

int aero_daveml_translate(const char *path, const char *prefix, int nbind,
                          const char *const *bind_names, const char *const *bind_exprs,
                          const aero_loc *bind_loc, aero_diag *d, char **text, int **lines,
                          int *nlines, aero_daveml_info *info)
{
    return run(path, prefix, nbind, bind_names, bind_exprs, bind_loc, d, text, lines, nlines, info, 0);
}

int aero_daveml_read_info(const char *path, aero_diag *d, aero_daveml_info *info)
{
    char *text = NULL;
    int *lines = NULL, nlines = 0;
    return run(path, "dml", 0, NULL, NULL, NULL, d, &text, &lines, &nlines, info, 1);
}
