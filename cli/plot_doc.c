/* plot_doc.c - a document read back for `aerolin plot`: its tables as text cells with their numbers, and the look-ups the pictures use. */
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "plot_internal.h"

int plot_fail(char *err, size_t errlen, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    if (err && errlen)
        vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
    return -1;
}

char *plot_strndup(const char *s, size_t n)
{
    char *c = malloc(n + 1);
    if (c) {
        memcpy(c, s, n);
        c[n] = '\0';
    }
    return c;
}

char *plot_strdup(const char *s)
{
    return plot_strndup(s, strlen(s));
}

static void free_strings(char **s, size_t n)
{
    for (size_t i = 0; s && i < n; i++)
        free(s[i]);
    free(s);
}

void plot_doc_free(plot_doc *d)
{
    for (int k = 0; k < d->ntables; k++) {
        plot_table *t = &d->tables[k];
        size_t cells = (size_t)t->rows * (size_t)t->cols;
        free(t->name);
        free_strings(t->col_names, (size_t)t->cols);
        free_strings(t->col_units, (size_t)t->cols);
        free_strings(t->row_names, (size_t)t->rows);
        free_strings(t->text, cells);
        free(t->num);
    }
    free(d->tables);
    free_strings(d->comments, (size_t)d->ncomments);
    free(d->kind);
    free(d->model);
    d->tables = NULL;
    d->comments = NULL;
    d->kind = d->model = NULL;
    d->ntables = d->ncomments = 0;
}

plot_table *plot_doc_add_table(plot_doc *d, const char *name)
{
    plot_table *t = realloc(d->tables, sizeof *t * (size_t)(d->ntables + 1));
    if (!t)
        return NULL;
    d->tables = t;
    t += d->ntables;
    memset(t, 0, sizeof *t);
    if (!(t->name = plot_strdup(name)))
        return NULL;
    d->ntables++;
    return t;
}

int plot_doc_add_comment(plot_doc *d, const char *text, size_t n)
{
    char **c = realloc(d->comments, sizeof *c * (size_t)(d->ncomments + 1));
    if (!c)
        return -1;
    d->comments = c;
    if (!(c[d->ncomments] = plot_strndup(text, n)))
        return -1;
    d->ncomments++;
    return 0;
}

int plot_table_alloc(plot_table *t, int rows, int cols)
{
    size_t cells = (size_t)rows * (size_t)cols;
    t->col_names = calloc((size_t)cols + 1, sizeof *t->col_names);
    t->col_units = calloc((size_t)cols + 1, sizeof *t->col_units);
    t->text = calloc(cells + 1, sizeof *t->text);
    t->num = malloc(sizeof *t->num * (cells + 1));
    /* rows and cols are set only when everything exists, so plot_doc_free frees what is there */
    if (!t->col_names || !t->col_units || !t->text || !t->num)
        return -1;
    t->rows = rows;
    t->cols = cols;
    for (size_t i = 0; i < cells; i++)
        t->num[i] = NAN;
    return 0;
}

int plot_split_label(const char *label, char **name, char **unit)
{
    size_t n = strlen(label);
    const char *open = NULL;
    if (n >= 3 && label[n - 1] == ']')
        for (const char *p = label; (p = strstr(p, " [")) != NULL; p++)
            open = p; /* the last " [": a unit holds no " [" */
    *name = open ? plot_strndup(label, (size_t)(open - label)) : plot_strdup(label);
    *unit = open ? plot_strndup(open + 2, n - (size_t)(open - label) - 3) : plot_strdup("");
    return *name && *unit ? 0 : -1;
}

double plot_parse_number(const char *text)
{
    if (!strcmp(text, "Inf"))
        return HUGE_VAL;
    if (!strcmp(text, "-Inf"))
        return -HUGE_VAL;
    /* strtod also reads hex floats and "infinity": only what a writer prints is a number */
    const char *p = text + (*text == '-' || *text == '+');
    if (!((*p >= '0' && *p <= '9') || *p == '.'))
        return NAN;
    for (const char *q = p; *q; q++)
        if (*q == 'x' || *q == 'X')
            return NAN;
    char *end;
    double v = strtod(text, &end);
    return end != text && *end == '\0' ? v : NAN;
}

const plot_table *plot_doc_table(const plot_doc *d, const char *name)
{
    for (int k = 0; k < d->ntables; k++)
        if (!strcmp(d->tables[k].name, name))
            return &d->tables[k];
    return NULL;
}

const plot_table *plot_doc_table_with(const plot_doc *d, const char *column)
{
    for (int k = 0; k < d->ntables; k++)
        if (plot_col(&d->tables[k], column) >= 0)
            return &d->tables[k];
    return NULL;
}

const char *plot_label(const plot_table *t, int col, char *buf, size_t size)
{
    if (t->col_units[col][0])
        snprintf(buf, size, "%s [%s]", t->col_names[col], t->col_units[col]);
    else
        snprintf(buf, size, "%s", t->col_names[col]);
    return buf;
}

int plot_col(const plot_table *t, const char *name)
{
    for (int j = 0; j < t->cols; j++)
        if (!strcmp(t->col_names[j], name))
            return j;
    char buf[512];
    for (int j = 0; j < t->cols; j++)
        if (t->col_units[j][0] && !strcmp(plot_label(t, j, buf, sizeof buf), name))
            return j;
    return -1;
}

int plot_list_split(const char *list, char ***items, int *n)
{
    int count = 1;
    for (const char *p = list; *p; p++)
        count += *p == ',';
    *items = calloc((size_t)count, sizeof **items);
    *n = 0;
    if (!*items)
        return -1;
    const char *start = list;
    for (;;) {
        const char *end = strchr(start, ',');
        size_t len = end ? (size_t)(end - start) : strlen(start);
        while (len && *start == ' ')
            start++, len--;
        while (len && start[len - 1] == ' ')
            len--;
        if (len) {
            if (!((*items)[*n] = plot_strndup(start, len)))
                return -1;
            (*n)++;
        }
        if (!end)
            return 0;
        start = end + 1;
    }
}

void plot_list_free(char **items, int n)
{
    free_strings(items, (size_t)n);
}
