/* daveml_util.c - the DAVE-ML translator's helpers: string pool, messages, XML access, numbers, names. */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "front/daveml_internal.h"

/* ---- growing strings ------------------------------------------------------------------------------ */
void *xalloc(size_t n)
{
    void *p = calloc(1, n ? n : 1);
    if (!p) {
        fputs("aerolin: out of memory\n", stderr);
        abort();
    }
    return p;
}

void *xgrow(void *p, size_t n)
{
    void *q = realloc(p, n ? n : 1);
    if (!q) {
        fputs("aerolin: out of memory\n", stderr);
        abort();
    }
    return q;
}

char *xstrdup(const char *s)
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

void sb_puts(sbuf *b, const char *s) { sb_putn(b, s, strlen(s)); }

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

void sb_printf(sbuf *b, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    sb_vprintf(b, fmt, ap);
    va_end(ap);
}

void *keep(translator *t, void *p)
{
    if (t->npool == t->pool_cap) {
        t->pool_cap = t->pool_cap ? 2 * t->pool_cap : 64;
        t->pool = xgrow(t->pool, (size_t)t->pool_cap * sizeof *t->pool);
    }
    t->pool[t->npool++] = p;
    return p;
}

char *kstrdup(translator *t, const char *s) { return keep(t, xstrdup(s)); }

char *kprintf(translator *t, const char *fmt, ...)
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

int node_line(const xmlNode *n)
{
    long l = n ? xmlGetLineNo(n) : 0;
    return l > 0 && l < INT32_MAX ? (int)l : 0;
}

void dml_err(translator *t, const xmlNode *n, const char *fmt, ...)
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

void dml_warn(translator *t, const xmlNode *n, const char *fmt, ...)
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
int is_el(const xmlNode *n, const char *name)
{
    return n && n->type == XML_ELEMENT_NODE && !strcmp((const char *)n->name, name);
}

const char *el_name(const xmlNode *n) { return (const char *)n->name; }

xmlNode *first_el(xmlNode *n)
{
    for (; n; n = n->next)
        if (n->type == XML_ELEMENT_NODE)
            return n;
    return NULL;
}

xmlNode *next_el(xmlNode *n) { return n ? first_el(n->next) : NULL; }

int count_el(xmlNode *parent)
{
    int k = 0;
    for (xmlNode *c = first_el(parent->children); c; c = next_el(c))
        k++;
    return k;
}

char *trim_inplace(char *s)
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
const char *attr(translator *t, xmlNode *n, const char *name)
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

char *text_of(translator *t, xmlNode *n)
{
    sbuf b = {0};
    collect_text(n, &b);
    if (!b.s)
        b.s = xstrdup("");
    keep(t, b.s);
    return trim_inplace(b.s);
}

/* Whether an element has elements inside (a number or a name must be plain text). */
int has_element_child(xmlNode *n) { return first_el(n->children) != NULL; }

/* ---- numbers ---------------------------------------------------------------------------------------- */
int parse_number(const char *s, double *v)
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
int parse_list(translator *t, xmlNode *n, const char *what, double **out)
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
            dml_err(t, n, "<%s>: '%s' is not a finite number", what, p);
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
int valid_ident(const char *s)
{
    if (!isalpha((unsigned char)s[0]))
        return 0;
    for (const char *p = s; *p; p++)
        if (!(isalnum((unsigned char)*p) || *p == '_') || (p[0] == '_' && p[1] == '_'))
            return 0;
    return s[strlen(s) - 1] != '_';
}

/* PREFIX_id with every character that cannot be in a model name replaced by '_', and no "__". */
const char *make_ident(translator *t, const char *id, const char *suffix)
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

int name_taken(translator *t, const char *ident)
{
    for (int k = 0; k < t->nname; k++)
        if (!strcmp(t->names[k], ident))
            return k;
    return -1;
}

/* Registers a name the text will define; two file entities mapping to one name is an error. */
void claim_name(translator *t, const char *ident, const char *what, xmlNode *n)
{
    int k = name_taken(t, ident);
    if (k >= 0) {
        dml_err(t, n, "%s becomes '%s', which is already the name of something defined at line %d "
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

int find_var(translator *t, const char *varid)
{
    for (int k = 0; k < t->nvar; k++)
        if (!strcmp(t->vars[k].varid, varid))
            return k;
    return -1;
}

int find_bp(translator *t, const char *id)
{
    for (int k = 0; k < t->nbp; k++)
        if (t->bps[k].id[0] && !strcmp(t->bps[k].id, id))
            return k;
    return -1;
}

int find_table(translator *t, const char *id)
{
    for (int k = 0; k < t->ntable; k++)
        if (t->tables[k].id && !strcmp(t->tables[k].id, id))
            return k;
    return -1;
}

/* ---- output ----------------------------------------------------------------------------------------- */
void emit_line(translator *t, int line, const char *text)
{
    sb_puts(&t->out, text);
    sb_puts(&t->out, "\n");
    GROW(t->lines, t->nlines, t->lines_cap);
    t->lines[t->nlines++] = line;
}

/* Writes "HEAD[v0, v1, ...]" over as many lines as needed, `per_line` values a line. */
void emit_list(translator *t, int line, const char *head, const double *v, int n, int per_line)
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
const char *unit_text(translator *t, const char *units)
{
    char *u = kstrdup(t, units ? units : "");
    u = trim_inplace(u);
    for (char *p = u; *p; p++)
        if (strchr("[]{}=#\",", *p) || (unsigned char)*p < 0x20)
            *p = '_';
    return u;
}

/* ---- collecting the file's definitions --------------------------------------------------------------- */
/* Elements that document and do not change what a model computes. */
int is_documentation(xmlNode *c)
{
    return is_el(c, "description") || is_el(c, "provenance") || is_el(c, "provenanceRef");
}

int attr_number(translator *t, xmlNode *n, const char *name, double *v)
{
    const char *s = attr(t, n, name);
    if (!s)
        return 0;
    if (parse_number(s, v) != 0) {
        dml_err(t, n, "%s=\"%s\" is not a finite number", name, s);
        return -1;
    }
    return 1;
}
