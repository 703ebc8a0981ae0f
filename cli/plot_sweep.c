/* plot_sweep.c - the pictures of a sweep table: the root locus of the tracked branches coloured by a swept variable, and each branch's wn or zeta against one. */
#define _GNU_SOURCE /* qsort_r */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "plot_internal.h"

enum { MAX_AXES = 32 };

typedef struct branch {
    int id, re, im, wn, zeta, name; /* columns b<id>_*; -1 when absent */
    const char *label;              /* the mode name most of its points carry, or the comment's */
    char fallback[48];              /* "branch <id>" */
} branch;

/* The sweep table as the pictures see it. */
typedef struct sweep {
    const plot_doc *d;
    const plot_table *t;
    int x;                     /* the column on x (wn, zeta) or of the colours (rootlocus) */
    int naxes, axes[MAX_AXES]; /* the grid's axis columns, in --grid order */
    int line_axis;             /* its column, -1 if none */
    int nbranches;
    branch *b;
    int *order;                /* the rows: by the other axes' values, then by x */
    char **comment_names;      /* owned: names from "# branch ID: NAME (...)" */
    int ncomment_names;
} sweep;

static void sweep_free(sweep *s)
{
    free(s->b);
    free(s->order);
    for (int i = 0; i < s->ncomment_names; i++)
        free(s->comment_names[i]);
    free(s->comment_names);
}

/* "axis LABEL: ..." and "line axis NAME" comments -> the axis columns. */
static int find_axes(sweep *s, char *err, size_t errlen)
{
    const plot_doc *d = s->d;
    const plot_table *t = s->t;
    s->line_axis = -1;
    for (int i = 0; i < d->ncomments; i++) {
        const char *c = d->comments[i];
        if (!strncmp(c, "line axis ", 10)) {
            s->line_axis = plot_col(t, c + 10);
            continue;
        }
        if (strncmp(c, "axis ", 5))
            continue;
        /* "axis V [ft/s]: 100:250:10 (16 values)": the label ends at the first ": " */
        const char *end = strstr(c + 5, ": ");
        char label[256];
        snprintf(label, sizeof label, "%.*s", end ? (int)(end - c - 5) : (int)strlen(c + 5), c + 5);
        int col = plot_col(t, label);
        if (col < 0)
            return plot_fail(err, errlen, "%s: the comment '# %s' names an axis that is no "
                                          "column", d->path, c);
        if (s->naxes < MAX_AXES)
            s->axes[s->naxes++] = col;
    }
    if (s->naxes == 0) { /* a --points sweep: the columns between point and status */
        int p = plot_col(t, "point"), st = plot_col(t, "status");
        for (int j = p + 1; p >= 0 && j < st && s->naxes < MAX_AXES; j++)
            s->axes[s->naxes++] = j;
    }
    return 0;
}

/* "branch ID: NAME (kind), ..." -> comment_names[ID]. */
static int comment_branch_names(sweep *s)
{
    for (int i = 0; i < s->d->ncomments; i++) {
        const char *c = s->d->comments[i];
        char *end;
        if (strncmp(c, "branch ", 7))
            continue;
        long id = strtol(c + 7, &end, 10);
        if (end == c + 7 || strncmp(end, ": ", 2) || id < 0 || id > 100000)
            continue;
        const char *name = end + 2, *stop = strstr(name, " (");
        if (!stop)
            stop = strchr(name, ',');
        if (id >= s->ncomment_names) {
            char **g = realloc(s->comment_names, sizeof *g * (size_t)(id + 1));
            if (!g)
                return -1;
            for (long k = s->ncomment_names; k <= id; k++)
                g[k] = NULL;
            s->comment_names = g;
            s->ncomment_names = (int)id + 1;
        }
        free(s->comment_names[id]);
        s->comment_names[id] = stop ? plot_strndup(name, (size_t)(stop - name)) : plot_strdup(name);
        if (!s->comment_names[id])
            return -1;
    }
    return 0;
}

/* The name most of the branch's points carry (the first of equal counts). */
static const char *majority_name(const plot_table *t, int col)
{
    const char *best = NULL;
    int best_count = 0;
    for (int i = 0; i < t->rows; i++) {
        const char *n = plot_text(t, i, col);
        if (!n[0] || (best && !strcmp(n, best)))
            continue;
        int count = 0;
        for (int k = i; k < t->rows; k++)
            count += !strcmp(plot_text(t, k, col), n);
        if (count > best_count)
            best = n, best_count = count;
    }
    return best;
}

static int branch_column(const plot_table *t, int id, const char *what)
{
    char name[64];
    snprintf(name, sizeof name, "b%d_%s", id, what);
    return plot_col(t, name);
}

/* Every b<id>_re column is a branch; its other columns found by id. */
static int find_branches(sweep *s, char *err, size_t errlen)
{
    const plot_table *t = s->t;
    s->b = calloc((size_t)t->cols + 1, sizeof *s->b);
    if (!s->b || comment_branch_names(s))
        return plot_fail(err, errlen, "out of memory");
    for (int j = 0; j < t->cols; j++) {
        const char *n = t->col_names[j];
        char *end;
        if (n[0] != 'b' || !(n[1] >= '0' && n[1] <= '9'))
            continue;
        long id = strtol(n + 1, &end, 10);
        if (strcmp(end, "_re") || id > 1000000)
            continue;
        branch *b = &s->b[s->nbranches++];
        b->id = (int)id;
        b->re = j;
        b->im = branch_column(t, b->id, "im");
        b->wn = branch_column(t, b->id, "wn");
        b->zeta = branch_column(t, b->id, "zeta");
        b->name = branch_column(t, b->id, "name");
        snprintf(b->fallback, sizeof b->fallback, "branch %d", b->id);
        b->label = b->name >= 0 ? majority_name(t, b->name) : NULL;
        if (!b->label && id < s->ncomment_names && s->comment_names[id])
            b->label = s->comment_names[id];
        if (!b->label)
            b->label = b->fallback;
    }
    if (s->nbranches == 0)
        return plot_fail(err, errlen, "%s: no mode columns (b<id>_re, b<id>_im, ...): not a "
                                      "sweep table", s->d->path);
    return 0;
}

static int compare_rows(const void *a, const void *b, void *ud)
{
    const sweep *s = ud;
    int i = *(const int *)a, k = *(const int *)b;
    for (int n = 0; n <= s->naxes; n++) {
        int col = n < s->naxes ? s->axes[n] : s->x;
        if (n < s->naxes && col == s->x)
            continue;
        double u = plot_num(s->t, i, col), v = plot_num(s->t, k, col);
        if (u != v && !(isnan(u) && isnan(v)))
            return isnan(u) ? 1 : isnan(v) ? -1 : u < v ? -1 : 1;
    }
    return i < k ? -1 : i > k;
}

/* Whether rows i and k (sorted neighbours) lie on one curve: equal values of the other axes. */
static int same_curve(const sweep *s, int i, int k)
{
    for (int n = 0; n < s->naxes; n++)
        if (s->axes[n] != s->x && strcmp(plot_text(s->t, i, s->axes[n]),
                                          plot_text(s->t, k, s->axes[n])))
            return 0;
    return 1;
}

static void list_axes(const sweep *s, char *buf, size_t size)
{
    size_t n = 0;
    buf[0] = '\0';
    for (int k = 0; k < s->naxes && n < size; k++) {
        char label[256];
        n += (size_t)snprintf(buf + n, size - n, "%s'%s'", k ? ", " : "",
                              plot_label(s->t, s->axes[k], label, sizeof label));
    }
}

static int sweep_open(sweep *s, const plot_doc *d, const plot_spec *sp, char *err, size_t errlen)
{
    memset(s, 0, sizeof *s);
    s->d = d;
    s->t = plot_doc_table_with(d, "b1_re");
    for (int k = 0; !s->t && k < d->ntables; k++)
        if (plot_col(&d->tables[k], "point") >= 0)
            s->t = &d->tables[k];
    if (!s->t)
        return plot_fail(err, errlen, "%s: no sweep table (columns point, ..., b<id>_re, "
                                      "b<id>_im, ...): it is a %s document", d->path, d->kind);
    if (find_axes(s, err, errlen) || find_branches(s, err, errlen))
        return -1;
    const char *x = sp->req->x;
    if (x) {
        if ((s->x = plot_col(s->t, x)) < 0) {
            char axes[1024];
            list_axes(s, axes, sizeof axes);
            return plot_fail(err, errlen, "--x '%s': no such column in %s (its axes: %s)", x,
                             d->path, s->naxes ? axes : "none");
        }
    } else {
        s->x = s->line_axis >= 0 ? s->line_axis : s->naxes ? s->axes[0] : plot_col(s->t, "point");
        if (s->x < 0)
            return plot_fail(err, errlen, "%s: no axis column and no point column: give --x",
                             d->path);
    }
    if (!(s->order = malloc(sizeof *s->order * ((size_t)s->t->rows + 1))))
        return plot_fail(err, errlen, "out of memory");
    for (int i = 0; i < s->t->rows; i++)
        s->order[i] = i;
    qsort_r(s->order, (size_t)s->t->rows, sizeof *s->order, compare_rows, s);
    return 0;
}

/* One datablock of a branch: x-sorted rows, a blank line between curves and at missing values.
 * cx, cy: the columns of the two values (cy negated when conjugate, rows with im > 0 only), cc
 * the colour's column or -1. Returns the number of points written. */
static int write_block(FILE *out, const sweep *s, const char *name, int cx, int cy, int cc,
                       int conjugate, const branch *b)
{
    int n = 0, broken = 1, prev = -1;
    fprintf(out, "%s << EOD\n", name);
    for (int k = 0; k < s->t->rows; k++) {
        int i = s->order[k];
        double u = plot_num(s->t, i, cx), v = plot_num(s->t, i, cy);
        double c = cc >= 0 ? plot_num(s->t, i, cc) : 0;
        int ok = isfinite(u) && isfinite(v) && isfinite(c) &&
                 (!conjugate || plot_num(s->t, i, b->im) > 0);
        if ((!ok || (prev >= 0 && !same_curve(s, prev, i))) && !broken) {
            fputc('\n', out);
            broken = 1;
        }
        prev = i;
        if (!ok)
            continue;
        plot_number(out, u);
        fputc(' ', out);
        plot_number(out, conjugate ? -v : v);
        if (cc >= 0) {
            fputc(' ', out);
            plot_number(out, c);
        }
        fputc('\n', out);
        n++;
        broken = 0;
    }
    fputs("EOD\n", out);
    return n;
}

/* Where a branch's label goes: its middle drawn point (upper half plane). */
static int label_row(const sweep *s, const branch *b, int cy)
{
    int count = 0, k = 0;
    for (int i = 0; i < s->t->rows; i++)
        count += isfinite(plot_num(s->t, s->order[i], b->re)) &&
                 isfinite(plot_num(s->t, s->order[i], cy));
    for (int i = 0; i < s->t->rows; i++) {
        int r = s->order[i];
        if (isfinite(plot_num(s->t, r, b->re)) && isfinite(plot_num(s->t, r, cy)) &&
            k++ == count / 2)
            return r;
    }
    return -1;
}

static void set_label(FILE *out, const char *what, const plot_table *t, int col, const char *dflt)
{
    char label[512];
    fprintf(out, "set %s ", what);
    plot_quote(out, col >= 0 ? plot_label(t, col, label, sizeof label) : dflt);
    fputc('\n', out);
}

/* set xlabel 'NAME [UNIT]' (no brackets without a unit). */
static void unit_label(FILE *out, const char *what, const char *name, const char *unit)
{
    char label[512];
    snprintf(label, sizeof label, "%s%s%s%s", name, unit[0] ? " [" : "", unit, unit[0] ? "]" : "");
    fprintf(out, "set %s ", what);
    plot_quote(out, label);
    fputc('\n', out);
}

static void title(FILE *out, const plot_spec *sp, const plot_doc *d, const char *what,
                  const plot_table *t, int x)
{
    char buf[1024], label[512];
    if (sp->req->title)
        snprintf(buf, sizeof buf, "%s", sp->req->title);
    else
        snprintf(buf, sizeof buf, "%s over %s%s%s", what, plot_label(t, x, label, sizeof label),
                 d->model[0] ? ", model " : "", d->model);
    fputs("set title ", out);
    plot_quote(out, buf);
    fputc('\n', out);
}

/* The colour range of column c (gnuplot refuses an empty one). */
static void colour_range(FILE *out, const plot_table *t, int c)
{
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (int i = 0; i < t->rows; i++) {
        double v = plot_num(t, i, c);
        if (isfinite(v))
            lo = v < lo ? v : lo, hi = v > hi ? v : hi;
    }
    if (lo < hi)
        fprintf(out, "set cbrange [%.17g:%.17g]\n", lo, hi);
    else if (lo == hi)
        fprintf(out, "set cbrange [%.17g:%.17g]\n", lo - 0.5 * (fabs(lo) + 1), hi + 0.5 * (fabs(hi) + 1));
}

static int rootlocus(FILE *out, const sweep *s, const plot_spec *sp, char *err, size_t errlen)
{
    const plot_table *t = s->t;
    for (int k = 0; k < s->nbranches; k++)
        if (s->b[k].im < 0)
            return plot_fail(err, errlen, "%s: branch %d has b%d_re but no b%d_im column",
                             s->d->path, s->b[k].id, s->b[k].id, s->b[k].id);
    title(out, sp, s->d, "Root locus", t, s->x);
    unit_label(out, "xlabel", "Re", t->col_units[s->b[0].re]);
    unit_label(out, "ylabel", "Im", t->col_units[s->b[0].im]);
    set_label(out, "cblabel", t, s->x, "");
    fputs("set palette defined (0 '#440154', 0.25 '#3b528b', 0.5 '#21918c', 0.75 '#5ec962', "
          "1 '#fde725')\nset colorbox\nset grid\nset xzeroaxis lt -1\nset yzeroaxis lt -1\n"
          "set key below horizontal height 1\nset offsets graph 0.04, graph 0.04, graph 0.04, graph 0.04\n", out);
    colour_range(out, t, s->x);
    char plot[64];
    int drawn = 0, reals = 0;
    int *count = calloc(2 * (size_t)s->nbranches, sizeof *count); /* points per block */
    if (!count)
        return plot_fail(err, errlen, "out of memory");
    for (int k = 0; k < s->nbranches; k++) {
        const branch *b = &s->b[k];
        for (int conj = 0; conj < 2; conj++) {
            snprintf(plot, sizeof plot, "$%c%d", conj ? 'c' : 'b', k);
            count[2 * k + conj] = write_block(out, s, plot, b->re, b->im, s->x, conj, b);
            drawn += count[2 * k + conj] > 0;
        }
        int r = label_row(s, b, b->im);
        if (r >= 0) {
            int real = plot_num(t, r, b->im) == 0;
            fprintf(out, "set label %d ", k + 1);
            plot_quote(out, b->label);
            fputs(" at ", out);
            plot_number(out, plot_num(t, r, b->re));
            fputc(',', out);
            plot_number(out, plot_num(t, r, b->im));
            /* real roots share the axis: their labels alternate above and below it */
            fprintf(out, " offset %s front\n", !real ? "1,1" : reals++ % 2 ? "0,1.2" : "0,-1.5");
        }
    }
    if (!drawn) {
        free(count);
        return plot_fail(err, errlen, "%s: no finite mode values to draw (did every point "
                                      "fail?)", s->d->path);
    }
    fputs("plot ", out);
    const char *sep = "";
    for (int k = 0; k < s->nbranches; k++)
        for (int conj = 0; conj < 2; conj++) {
            if (!count[2 * k + conj]) /* a real branch has no conjugate; gnuplot would warn */
                continue;
            snprintf(plot, sizeof plot, "$%c%d", conj ? 'c' : 'b', k);
            fprintf(out, "%s%s using 1:2:3 with linespoints pt %d ps 0.8 lw 1.5 lc palette ",
                    sep, plot, plot_point_type(k));
            fputs("notitle", out);
            sep = ", \\\n     ";
        }
    /* the key shows each branch's point type in black: its points carry the palette's colours */
    for (int k = 0; k < s->nbranches; k++) {
        if (!count[2 * k] && !count[2 * k + 1])
            continue;
        fprintf(out, ", \\\n     keyentry with points pt %d ps 1 lc rgb 'black' title ",
                plot_point_type(k));
        plot_quote(out, s->b[k].label);
    }
    fputc('\n', out);
    free(count);
    return 0;
}

/* wn or zeta of every branch against x. */
static int against_x(FILE *out, const sweep *s, const plot_spec *sp, int zeta, char *err,
                     size_t errlen)
{
    const plot_table *t = s->t;
    for (int k = 0; k < s->nbranches; k++)
        if ((zeta ? s->b[k].zeta : s->b[k].wn) < 0)
            return plot_fail(err, errlen, "%s: branch %d has no b%d_%s column", s->d->path,
                             s->b[k].id, s->b[k].id, zeta ? "zeta" : "wn");
    title(out, sp, s->d, zeta ? "Damping ratio of each mode" : "Natural frequency of each mode",
          t, s->x);
    set_label(out, "xlabel", t, s->x, "");
    int ycol = zeta ? s->b[0].zeta : s->b[0].wn;
    unit_label(out, "ylabel", zeta ? "zeta" : "wn", t->col_units[ycol]);
    fputs("set grid\nset key outside right top\nset autoscale xfix\n", out);
    if (zeta)
        fputs("set xzeroaxis lt -1\n", out);
    char plot[64];
    int drawn = 0;
    int *count = calloc((size_t)s->nbranches, sizeof *count);
    if (!count)
        return plot_fail(err, errlen, "out of memory");
    for (int k = 0; k < s->nbranches; k++) {
        snprintf(plot, sizeof plot, "$b%d", k);
        count[k] = write_block(out, s, plot, s->x, zeta ? s->b[k].zeta : s->b[k].wn, -1, 0,
                               &s->b[k]);
        drawn += count[k] > 0;
    }
    if (!drawn) {
        free(count);
        return plot_fail(err, errlen, "%s: no finite mode values to draw (did every point "
                                      "fail?)", s->d->path);
    }
    fputs("plot ", out);
    for (int k = 0, first = 1; k < s->nbranches; k++) {
        if (!count[k])
            continue;
        fprintf(out, "%s$b%d using 1:2 with linespoints pt %d ps 0.7 lw 1.5 lc rgb '%s' title ",
                first ? "" : ", \\\n     ", k, plot_point_type(k), plot_colour(k));
        plot_quote(out, s->b[k].label);
        first = 0;
    }
    fputc('\n', out);
    free(count);
    return 0;
}

int plot_sweep_script(FILE *out, const plot_doc *d, int kind, plot_spec *sp, char *err,
                      size_t errlen)
{
    sweep s;
    int rc = sweep_open(&s, d, sp, err, errlen);
    if (!rc && !sp->width) {
        sp->width = kind == PLOT_ROOTLOCUS ? 900 : 1000;
        sp->height = 650;
    }
    if (!rc)
        plot_preamble(out, sp);
    if (!rc)
        rc = kind == PLOT_ROOTLOCUS ? rootlocus(out, &s, sp, err, errlen)
                                    : against_x(out, &s, sp, kind == PLOT_ZETA, err, errlen);
    sweep_free(&s);
    return rc;
}
