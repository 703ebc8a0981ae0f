/* plot_json.c - an aerolin JSON read back for `aerolin plot`: a document of tables (docs/exports.md) or the linearize/modes report (docs/json.md), whose modes become the mode-shape tables. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "plot_internal.h"

/* A parsed JSON value. Objects keep their keys in order (the report's eigenvector order). */
enum { J_NULL, J_BOOL, J_NUM, J_STR, J_ARR, J_OBJ };
typedef struct jv {
    int type, n;
    double num;
    char *str;        /* J_STR */
    char **keys;      /* J_OBJ: n keys */
    struct jv *items; /* J_ARR, J_OBJ: n values */
} jv;

typedef struct jparser {
    const char *p, *end, *start;
    char *err;
    size_t errlen;
} jparser;

enum { MAX_DEPTH = 64 };

static void jv_free(jv *v)
{
    for (int i = 0; i < v->n; i++) {
        if (v->keys)
            free(v->keys[i]);
        if (v->items)
            jv_free(&v->items[i]);
    }
    free(v->keys);
    free(v->items);
    free(v->str);
}

static void skip_space(jparser *j)
{
    while (j->p < j->end && (*j->p == ' ' || *j->p == '\t' || *j->p == '\n' || *j->p == '\r'))
        j->p++;
}

static int bad(jparser *j, const char *what)
{
    return plot_fail(j->err, j->errlen, "not valid JSON: %s at byte %ld", what,
                     (long)(j->p - j->start));
}

/* Appends the UTF-8 of code point c. */
static size_t put_utf8(char *o, unsigned long c)
{
    if (c < 0x80)
        return o[0] = (char)c, 1;
    if (c < 0x800)
        return o[0] = (char)(0xc0 | (c >> 6)), o[1] = (char)(0x80 | (c & 0x3f)), 2;
    if (c < 0x10000)
        return o[0] = (char)(0xe0 | (c >> 12)), o[1] = (char)(0x80 | ((c >> 6) & 0x3f)),
               o[2] = (char)(0x80 | (c & 0x3f)), 3;
    return o[0] = (char)(0xf0 | (c >> 18)), o[1] = (char)(0x80 | ((c >> 12) & 0x3f)),
           o[2] = (char)(0x80 | ((c >> 6) & 0x3f)), o[3] = (char)(0x80 | (c & 0x3f)), 4;
}

static int hex4(const char *p, unsigned long *c)
{
    *c = 0;
    for (int i = 0; i < 4; i++) {
        char h = p[i];
        int d = h >= '0' && h <= '9' ? h - '0' : h >= 'a' && h <= 'f' ? h - 'a' + 10
                : h >= 'A' && h <= 'F' ? h - 'A' + 10 : -1;
        if (d < 0)
            return -1;
        *c = *c * 16 + (unsigned long)d;
    }
    return 0;
}

/* A string at j->p (the opening quote): decoded into *out (allocated). */
static int parse_string(jparser *j, char **out)
{
    const char *p = j->p + 1;
    char *s = malloc((size_t)(j->end - p) + 1), *o = s; /* decoded is never longer */
    if (!s)
        return plot_fail(j->err, j->errlen, "out of memory");
    while (p < j->end && *p != '"') {
        if ((unsigned char)*p < 0x20)
            break;
        if (*p != '\\') {
            *o++ = *p++;
            continue;
        }
        if (++p >= j->end)
            break;
        const char *esc = strchr("\"\\/bfnrt", *p);
        if (esc && *esc) {
            *o++ = "\"\\/\b\f\n\r\t"[esc - "\"\\/bfnrt"];
            p++;
            continue;
        }
        unsigned long c, lo;
        if (*p != 'u' || j->end - p < 5 || hex4(p + 1, &c))
            break;
        p += 5;
        if (c >= 0xd800 && c < 0xdc00 && j->end - p >= 6 && p[0] == '\\' && p[1] == 'u' &&
            !hex4(p + 2, &lo) && lo >= 0xdc00 && lo < 0xe000) {
            c = 0x10000 + ((c - 0xd800) << 10) + (lo - 0xdc00);
            p += 6;
        }
        o += put_utf8(o, c);
    }
    if (p >= j->end || *p != '"') {
        free(s);
        j->p = p;
        return bad(j, "a bad string");
    }
    *o = '\0';
    *out = s;
    j->p = p + 1;
    return 0;
}

static int parse_value(jparser *j, jv *v, int depth);

/* An array or object at j->p: its items (and keys) into v. */
static int parse_container(jparser *j, jv *v, int depth)
{
    int object = *j->p == '{';
    char close = object ? '}' : ']';
    int cap = 0;
    v->type = object ? J_OBJ : J_ARR;
    j->p++;
    skip_space(j);
    if (j->p < j->end && *j->p == close) {
        j->p++;
        return 0;
    }
    for (;;) {
        if (v->n == cap) {
            cap = cap ? 2 * cap : 8;
            jv *items = realloc(v->items, sizeof *items * (size_t)cap);
            char **keys = object ? realloc(v->keys, sizeof *keys * (size_t)cap) : NULL;
            if (items)
                v->items = items;
            if (keys)
                v->keys = keys;
            if (!items || (object && !keys))
                return plot_fail(j->err, j->errlen, "out of memory");
        }
        skip_space(j);
        jv *item = &v->items[v->n];
        memset(item, 0, sizeof *item);
        if (object) {
            if (j->p >= j->end || *j->p != '"')
                return bad(j, "a key expected");
            if (parse_string(j, &v->keys[v->n]))
                return -1;
            skip_space(j);
            if (j->p >= j->end || *j->p != ':') {
                free(v->keys[v->n]);
                return bad(j, "':' expected");
            }
            j->p++;
        }
        v->n++; /* counted now, so jv_free frees what the item holds on failure */
        if (parse_value(j, item, depth + 1))
            return -1;
        skip_space(j);
        if (j->p < j->end && *j->p == ',') {
            j->p++;
            continue;
        }
        if (j->p < j->end && *j->p == close) {
            j->p++;
            return 0;
        }
        return bad(j, object ? "',' or '}' expected" : "',' or ']' expected");
    }
}

static int parse_value(jparser *j, jv *v, int depth)
{
    skip_space(j);
    if (depth > MAX_DEPTH)
        return bad(j, "nesting too deep");
    if (j->p >= j->end)
        return bad(j, "a value expected");
    char c = *j->p;
    if (c == '{' || c == '[')
        return parse_container(j, v, depth);
    if (c == '"') {
        v->type = J_STR;
        return parse_string(j, &v->str);
    }
    static const char *const words[] = {"null", "true", "false"};
    for (int k = 0; k < 3; k++) {
        size_t n = strlen(words[k]);
        if ((size_t)(j->end - j->p) >= n && !memcmp(j->p, words[k], n)) {
            v->type = k ? J_BOOL : J_NULL;
            v->num = k == 1;
            j->p += n;
            return 0;
        }
    }
    char *end;
    if (c == '-' || (c >= '0' && c <= '9')) {
        v->num = strtod(j->p, &end);
        if (end > j->p) {
            v->type = J_NUM;
            j->p = end;
            return 0;
        }
    }
    return bad(j, "a value expected");
}

static const jv *member(const jv *o, const char *key)
{
    for (int i = 0; o && o->type == J_OBJ && i < o->n; i++)
        if (!strcmp(o->keys[i], key))
            return &o->items[i];
    return NULL;
}

static const char *string_of(const jv *v)
{
    return v && v->type == J_STR ? v->str : NULL;
}

/* A list of strings (or null: n NULLs) into out[n] (copies; "" for null items). */
static int copy_strings(const jv *a, int n, char **out)
{
    for (int i = 0; i < n; i++) {
        const char *s = a && a->type == J_ARR && i < a->n ? string_of(&a->items[i]) : NULL;
        if (!(out[i] = plot_strdup(s ? s : "")))
            return -1;
    }
    return 0;
}

/* One table of a document {"rows", "cols", "col_names", ..., "data": [[...]]} into d. */
static int take_table(plot_doc *d, const char *name, const jv *t, char *err, size_t errlen)
{
    const jv *rows = member(t, "rows"), *cols = member(t, "cols"), *data = member(t, "data");
    if (!rows || !cols || rows->type != J_NUM || cols->type != J_NUM || !data ||
        data->type != J_ARR || rows->num < 0 || cols->num < 0 || rows->num > 1e8 ||
        cols->num > 1e6 || data->n != (int)rows->num)
        return plot_fail(err, errlen, "table '%s' is not {rows, cols, ..., data}", name);
    int r = (int)rows->num, c = (int)cols->num;
    plot_table *pt = plot_doc_add_table(d, name);
    if (!pt || plot_table_alloc(pt, r, c) || copy_strings(member(t, "col_names"), c, pt->col_names) ||
        copy_strings(member(t, "col_units"), c, pt->col_units))
        return plot_fail(err, errlen, "out of memory");
    const jv *rn = member(t, "row_names");
    if (rn && rn->type == J_ARR) {
        if (!(pt->row_names = calloc((size_t)r + 1, sizeof *pt->row_names)) ||
            copy_strings(rn, r, pt->row_names))
            return plot_fail(err, errlen, "out of memory");
    }
    for (int i = 0; i < r; i++) {
        const jv *row = &data->items[i];
        if (row->type != J_ARR || row->n != c)
            return plot_fail(err, errlen, "table '%s' row %d does not have %d values", name, i, c);
        for (int k = 0; k < c; k++) {
            const jv *x = &row->items[k];
            char buf[32];
            snprintf(buf, sizeof buf, "%.17g", x->type == J_NUM ? x->num : NAN);
            size_t at = (size_t)i * (size_t)c + (size_t)k;
            pt->num[at] = x->type == J_NUM ? x->num : NAN;
            pt->text[at] = plot_strdup(x->type == J_STR ? x->str : x->type == J_NUM ? buf : "");
            if (!pt->text[at])
                return plot_fail(err, errlen, "out of memory");
        }
    }
    return 0;
}

/* The report's "modes" (docs/json.md): mode_magnitude and mode_phase_deg (states x modes). */
static int take_report_modes(plot_doc *d, const jv *modes, char *err, size_t errlen)
{
    const jv *ev0 = modes->n ? member(&modes->items[0], "eigenvector") : NULL;
    if (!ev0 || ev0->type != J_OBJ)
        return plot_fail(err, errlen, "the report's modes have no eigenvectors");
    int ns = ev0->n, nm = modes->n;
    static const char *const tables[] = {"mode_magnitude", "mode_phase_deg"};
    static const char *const keys[] = {"magnitude", "phase_deg"};
    for (int k = 0; k < 2; k++) {
        plot_table *t = plot_doc_add_table(d, tables[k]);
        if (!t || plot_table_alloc(t, ns, nm) ||
            !(t->row_names = calloc((size_t)ns + 1, sizeof *t->row_names)))
            return plot_fail(err, errlen, "out of memory");
        for (int s = 0; s < ns; s++)
            if (!(t->row_names[s] = plot_strdup(ev0->keys[s])))
                return plot_fail(err, errlen, "out of memory");
        for (int m = 0; m < nm; m++) {
            const char *name = string_of(member(&modes->items[m], "name"));
            const jv *ev = member(&modes->items[m], "eigenvector");
            if (!(t->col_names[m] = plot_strdup(name ? name : "mode")) ||
                !(t->col_units[m] = plot_strdup("")))
                return plot_fail(err, errlen, "out of memory");
            for (int s = 0; s < ns; s++) {
                const jv *x = member(member(ev, ev0->keys[s]), keys[k]);
                size_t at = (size_t)s * (size_t)nm + (size_t)m;
                t->num[at] = x && x->type == J_NUM ? x->num : NAN;
                if (!(t->text[at] = plot_strdup("")))
                    return plot_fail(err, errlen, "out of memory");
            }
        }
    }
    return 0;
}

/* One cell of a table made from JSON: its text (a number as %.17g, null as NaN) and number. */
static int set_cell(plot_table *t, int row, int col, const jv *v)
{
    char buf[32];
    size_t at = (size_t)row * (size_t)t->cols + (size_t)col;
    double x = v && v->type == J_NUM ? v->num : NAN;
    snprintf(buf, sizeof buf, "%.17g", x);
    t->num[at] = x;
    t->text[at] = plot_strdup(v && v->type == J_STR ? v->str : !isnan(x) ? buf : v ? "NaN" : "");
    return t->text[at] ? 0 : -1;
}

static int set_label(plot_table *t, int col, const char *name, const char *unit)
{
    t->col_names[col] = plot_strdup(name);
    t->col_units[col] = plot_strdup(unit ? unit : "");
    return t->col_names[col] && t->col_units[col] ? 0 : -1;
}

static const char *const branch_cols[] = {"re", "im", "wn", "zeta", "name"};
static const char *const branch_units[] = {"1/s", "rad/s", "rad/s", "", ""};

/* The header of a sweep table from the JSON's axes, free variables and branches (as the CSV's). */
static int sweep_header(plot_doc *d, plot_table *t, const jv *axes, const jv *fr, int nb,
                        const char *line_axis)
{
    int c = 0;
    char buf[600];
    if (set_label(t, c++, "point", NULL))
        return -1;
    for (int a = 0; a < axes->n; a++) {
        const char *name = string_of(member(&axes->items[a], "name"));
        const char *unit = string_of(member(&axes->items[a], "unit"));
        const char *spec = string_of(member(&axes->items[a], "spec"));
        snprintf(buf, sizeof buf, "axis %s%s%s%s: %s", name ? name : "?", unit && *unit ? " [" : "",
                 unit ? unit : "", unit && *unit ? "]" : "", spec ? spec : "scattered points");
        if (set_label(t, c++, name ? name : "?", unit) || plot_doc_add_comment(d, buf, strlen(buf)))
            return -1;
    }
    if (line_axis) {
        snprintf(buf, sizeof buf, "line axis %s", line_axis);
        if (plot_doc_add_comment(d, buf, strlen(buf)))
            return -1;
    }
    if (set_label(t, c++, "status", NULL) || set_label(t, c++, "iterations", NULL))
        return -1;
    for (int j = 0; fr && j < fr->n; j++)
        if (set_label(t, c++, string_of(member(&fr->items[j], "name")) ? string_of(member(
                              &fr->items[j], "name")) : "?",
                      string_of(member(&fr->items[j], "unit"))))
            return -1;
    for (int b = 1; b <= nb; b++)
        for (int k = 0; k < 5; k++) {
            snprintf(buf, sizeof buf, "b%d_%s", b, branch_cols[k]);
            if (set_label(t, c++, buf, branch_units[k]))
                return -1;
        }
    return set_label(t, c, "message", NULL);
}

/* A sweep's JSON (docs/sweep.md) as the one table of its CSV, with the CSV's comments. */
static int take_sweep(plot_doc *d, const jv *root, char *err, size_t errlen)
{
    const jv *axes = member(root, "axes"), *points = member(root, "points");
    const jv *branches = member(root, "branches"), *fr = member(root, "free");
    if (!axes || axes->type != J_ARR || !points || points->type != J_ARR)
        return plot_fail(err, errlen, "the sweep JSON has no \"axes\" and \"points\"");
    if (fr && fr->type != J_ARR)
        fr = NULL;
    int nb = 0, nf = fr ? fr->n : 0;
    char buf[600];
    for (int b = 0; branches && branches->type == J_ARR && b < branches->n; b++) {
        const jv *id = member(&branches->items[b], "id");
        const char *name = string_of(member(&branches->items[b], "name"));
        if (!id || id->type != J_NUM || id->num < 1 || id->num > 100000)
            continue;
        nb = (int)id->num > nb ? (int)id->num : nb;
        snprintf(buf, sizeof buf, "branch %d: %s (tracked)", (int)id->num, name ? name : "");
        if (plot_doc_add_comment(d, buf, strlen(buf)))
            return plot_fail(err, errlen, "out of memory");
    }
    int cols = 1 + axes->n + 2 + nf + 5 * nb + 1;
    plot_table *t = plot_doc_add_table(d, "");
    if (!t || plot_table_alloc(t, points->n, cols) ||
        sweep_header(d, t, axes, fr, nb, string_of(member(root, "line_axis"))))
        return plot_fail(err, errlen, "out of memory");
    for (int i = 0; i < points->n; i++) {
        const jv *p = &points->items[i], *grid = member(p, "grid"), *free_ = member(p, "free");
        const jv *modes = member(p, "modes");
        int c = 0, bad = set_cell(t, i, c++, member(p, "point"));
        for (int a = 0; a < axes->n; a++, c++)
            bad |= set_cell(t, i, c, member(grid, t->col_names[c]));
        bad |= set_cell(t, i, c++, member(p, "status"));
        bad |= set_cell(t, i, c++, member(p, "iterations"));
        for (int j = 0; j < nf; j++, c++)
            bad |= set_cell(t, i, c, member(free_, t->col_names[c]));
        for (int k = c; k < c + 5 * nb; k++) /* branches absent at this point: NaN, no name */
            bad |= set_cell(t, i, k, NULL);
        for (int m = 0; modes && modes->type == J_ARR && m < modes->n; m++) {
            const jv *md = &modes->items[m], *b = member(md, "branch");
            if (!b || b->type != J_NUM || b->num < 1 || b->num > nb)
                continue;
            for (int k = 0; k < 5; k++) {
                size_t at = (size_t)i * (size_t)cols + (size_t)(c + 5 * ((int)b->num - 1) + k);
                free(t->text[at]);
                bad |= set_cell(t, i, c + 5 * ((int)b->num - 1) + k, member(md, branch_cols[k]));
            }
        }
        bad |= set_cell(t, i, c + 5 * nb, member(p, "message"));
        if (bad)
            return plot_fail(err, errlen, "out of memory");
    }
    return 0;
}

static int take_root(plot_doc *d, const jv *root, char *err, size_t errlen)
{
    if (root->type != J_OBJ)
        return plot_fail(err, errlen, "not an aerolin document: the JSON is not an object");
    const char *model = string_of(member(root, "model")), *kind = string_of(member(root, "kind"));
    const jv *tables = member(root, "tables"), *modes = member(root, "modes");
    if (!model || (!(member(root, "document") && tables && tables->type == J_OBJ) &&
                   !member(root, "schema")))
        return plot_fail(err, errlen, "not an aerolin document: no \"model\" with \"document\" "
                                      "and \"tables\", or \"schema\"");
    /* the report of linearize and modes has no kind: what it holds is a linearisation */
    d->kind = plot_strdup(kind ? kind : modes && modes->type == J_ARR ? "modes" : "report");
    d->model = plot_strdup(model);
    if (!d->kind || !d->model)
        return plot_fail(err, errlen, "out of memory");
    for (int i = 0; tables && tables->type == J_OBJ && i < tables->n; i++)
        if (take_table(d, tables->keys[i], &tables->items[i], err, errlen))
            return -1;
    if (!tables && !strcmp(d->kind, "sweep"))
        return take_sweep(d, root, err, errlen);
    if (!tables && modes && modes->type == J_ARR && modes->n)
        return take_report_modes(d, modes, err, errlen);
    return 0;
}

int plot_json_parse(const char *text, size_t len, plot_doc *d, char *err, size_t errlen)
{
    jparser j = {text, text + len, text, err, errlen};
    jv root = {0};
    int rc = parse_value(&j, &root, 0);
    if (!rc) {
        skip_space(&j);
        if (j.p < j.end)
            rc = bad(&j, "text after the value");
    }
    if (!rc)
        rc = take_root(d, &root, err, errlen);
    jv_free(&root);
    return rc;
}
