/* plot_csv.c - an aerolin CSV document read back (docs/exports.md): the first line names kind and model, "# table" blocks or a sweep's one table, RFC 4180 fields. */
#include <stdlib.h>
#include <string.h>

#include "plot_internal.h"

/* The fields of one record, and the cells of the table being read. */
typedef struct strings {
    char **s;
    size_t n, cap;
} strings;

static int push(strings *v, char *s)
{
    if (!s)
        return -1;
    if (v->n == v->cap) {
        size_t cap = v->cap ? 2 * v->cap : 64;
        char **g = realloc(v->s, sizeof *g * cap);
        if (!g) {
            free(s);
            return -1;
        }
        v->s = g;
        v->cap = cap;
    }
    v->s[v->n++] = s;
    return 0;
}

static void clear(strings *v)
{
    for (size_t i = 0; i < v->n; i++)
        free(v->s[i]);
    v->n = 0;
}

/* One RFC 4180 record at *pos (not a comment or an empty line): its fields into r, *pos after
 * its line break, *line counting the lines. 0, or -1 (an unterminated quote, memory). */
static int read_record(const char **pos, const char *end, strings *r, int *line, char *err,
                       size_t errlen)
{
    const char *p = *pos;
    int first_line = *line;
    clear(r);
    for (;;) {
        if (p < end && *p == '"') { /* quoted: "" is a quote; commas and line breaks are text */
            size_t cap = 16, n = 0;
            char *f = malloc(cap);
            for (p++;; p++) {
                if (p >= end) {
                    free(f);
                    return plot_fail(err, errlen, "line %d: a quoted field is not closed",
                                     first_line);
                }
                if (*p == '"' && (p + 1 >= end || p[1] != '"'))
                    break;
                if (*p == '"')
                    p++;
                *line += *p == '\n';
                if (f && n + 1 >= cap) {
                    char *g = realloc(f, cap *= 2);
                    if (!g)
                        free(f);
                    f = g;
                }
                if (f)
                    f[n++] = *p;
            }
            p++; /* the closing quote */
            if (f)
                f[n] = '\0';
            if (push(r, f))
                return plot_fail(err, errlen, "out of memory");
        } else {
            const char *b = p;
            while (p < end && *p != ',' && *p != '\n')
                p++;
            size_t n = (size_t)(p - b);
            if (n && b[n - 1] == '\r' && (p >= end || *p == '\n'))
                n--;
            if (push(r, plot_strndup(b, n)))
                return plot_fail(err, errlen, "out of memory");
        }
        if (p < end && *p == '\r')
            p++;
        if (p >= end || *p == '\n')
            break;
        if (*p != ',')
            return plot_fail(err, errlen, "line %d: text after a quoted field", *line);
        p++;
    }
    *pos = p < end ? p + 1 : p;
    (*line)++;
    return 0;
}

/* The table being read: its name, the header's fields, its rows' cells and labels. */
typedef struct pending {
    int open;        /* a header was read */
    int labelled;    /* the rows start with a label */
    char *name;      /* from "# table NAME:", "" without one */
    strings header, cells, row_names;
    int rows;
} pending;

static void pending_reset(pending *t)
{
    clear(&t->header);
    clear(&t->cells);
    clear(&t->row_names);
    free(t->name);
    t->name = NULL;
    t->open = t->labelled = t->rows = 0;
}

/* The pending table into d (cells moved), then reset. */
static int finish_table(pending *p, plot_doc *d, char *err, size_t errlen)
{
    if (!p->open) {
        pending_reset(p);
        return 0;
    }
    int cols = (int)p->header.n - p->labelled;
    plot_table *t = plot_doc_add_table(d, p->name ? p->name : "");
    if (!t || plot_table_alloc(t, p->rows, cols))
        return plot_fail(err, errlen, "out of memory");
    for (int j = 0; j < cols; j++)
        if (plot_split_label(p->header.s[j + p->labelled], &t->col_names[j], &t->col_units[j]))
            return plot_fail(err, errlen, "out of memory");
    for (size_t i = 0; i < p->cells.n; i++) {
        t->text[i] = p->cells.s[i];
        t->num[i] = plot_parse_number(t->text[i]);
    }
    p->cells.n = 0; /* moved */
    if (p->labelled) {
        t->row_names = p->row_names.s;
        p->row_names = (strings){0};
    }
    pending_reset(p);
    return 0;
}

/* A record: the pending table's header, or one of its rows. */
static int take_record(pending *p, strings *r, int line, char *err, size_t errlen)
{
    if (!p->open) {
        p->open = 1;
        p->labelled = p->name && p->name[0] && r->n > 1 && !strcmp(r->s[0], p->name);
        for (size_t i = 0; i < r->n; i++)
            if (push(&p->header, plot_strdup(r->s[i])))
                return plot_fail(err, errlen, "out of memory");
        return 0;
    }
    if (r->n != p->header.n)
        return plot_fail(err, errlen, "line %d: %zu fields where the header has %zu", line, r->n,
                         p->header.n);
    for (size_t i = 0; i < r->n; i++) {
        int bad = i == 0 && p->labelled ? push(&p->row_names, r->s[i]) : push(&p->cells, r->s[i]);
        r->s[i] = NULL;
        if (bad)
            return plot_fail(err, errlen, "out of memory");
    }
    r->n = 0;
    p->rows++;
    return 0;
}

/* "# aerolin KIND, model NAME[, ...]": kind and model into d. */
static int read_first_line(const char *line, size_t n, plot_doc *d, char *err, size_t errlen)
{
    static const char prefix[] = "# aerolin ";
    if (n < sizeof prefix || memcmp(line, prefix, sizeof prefix - 1))
        return plot_fail(err, errlen, "not an aerolin document: its first line is not "
                                      "'# aerolin KIND, model NAME'");
    const char *kind = line + sizeof prefix - 1, *end = line + n;
    const char *comma = memchr(kind, ',', (size_t)(end - kind));
    d->kind = plot_strndup(kind, (size_t)((comma ? comma : end) - kind));
    const char *model = comma && end - comma > 8 && !memcmp(comma, ", model ", 8) ? comma + 8 : NULL;
    const char *mend = model ? memchr(model, ',', (size_t)(end - model)) : NULL;
    d->model = model ? plot_strndup(model, (size_t)((mend ? mend : end) - model)) : plot_strdup("");
    return d->kind && d->model ? 0 : plot_fail(err, errlen, "out of memory");
}

/* A comment line (text after "#", n bytes): a table's start, or kept in d. */
static int take_comment(pending *p, plot_doc *d, const char *text, size_t n, char *err,
                        size_t errlen)
{
    if (n && text[0] == ' ')
        text++, n--;
    if (n > 6 && !memcmp(text, "table ", 6)) {
        const char *colon = memchr(text, ':', n);
        if (finish_table(p, d, err, errlen))
            return -1;
        p->name = plot_strndup(text + 6, (size_t)((colon ? colon : text + n) - text - 6));
        return p->name ? 0 : plot_fail(err, errlen, "out of memory");
    }
    return plot_doc_add_comment(d, text, n) ? plot_fail(err, errlen, "out of memory") : 0;
}

int plot_csv_parse(const char *text, size_t len, plot_doc *d, char *err, size_t errlen)
{
    const char *pos = text, *end = text + len;
    const char *nl = memchr(pos, '\n', len);
    size_t first = nl ? (size_t)(nl - pos) : len;
    if (first && pos[first - 1] == '\r')
        first--;
    if (read_first_line(pos, first, d, err, errlen))
        return -1;
    pos = nl ? nl + 1 : end;
    int line = 2, rc = 0;
    pending p = {0};
    strings r = {0};
    char msg[400];
    while (!rc && pos < end) {
        const char *eol = memchr(pos, '\n', (size_t)(end - pos));
        size_t n = eol ? (size_t)(eol - pos) : (size_t)(end - pos);
        if (n && pos[n - 1] == '\r')
            n--;
        if (n == 0 || pos[0] == '#') { /* a field starting with # is quoted by the writers */
            rc = n == 0 ? finish_table(&p, d, msg, sizeof msg)
                        : take_comment(&p, d, pos + 1, n - 1, msg, sizeof msg);
            pos = eol ? eol + 1 : end;
            line++;
            continue;
        }
        int at = line;
        rc = read_record(&pos, end, &r, &line, msg, sizeof msg);
        if (!rc)
            rc = take_record(&p, &r, at, msg, sizeof msg);
    }
    if (!rc)
        rc = finish_table(&p, d, msg, sizeof msg);
    clear(&r);
    free(r.s);
    pending_reset(&p);
    free(p.header.s), free(p.cells.s), free(p.row_names.s);
    if (rc)
        return plot_fail(err, errlen, "%s", msg);
    return 0;
}
