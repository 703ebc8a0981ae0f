/* plot_time.c - the pictures of one operating point: a simulation's time response against its linear model (a panel per variable), and the mode shapes as phasor diagrams (a polar panel per mode). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "plot_internal.h"

enum { MAX_DEFAULT_PANELS = 12 };

static const double deg = 3.14159265358979323846 / 180.0;

/* The columns of --y (names or labels) into cols; every one must exist. */
static int chosen_columns(const plot_table *t, const char *list, int *cols, int *n,
                          const char *what, const char *path, char *err, size_t errlen)
{
    char **items;
    int count;
    if (plot_list_split(list, &items, &count)) {
        plot_list_free(items, count);
        return plot_fail(err, errlen, "out of memory");
    }
    *n = 0;
    int rc = count ? 0 : plot_fail(err, errlen, "--y '%s': no %s named", list, what);
    for (int i = 0; !rc && i < count; i++) {
        int c = plot_col(t, items[i]);
        if (c < 0)
            rc = plot_fail(err, errlen, "--y: '%s' is no %s of %s", items[i], what, path);
        else
            cols[(*n)++] = c;
    }
    plot_list_free(items, count);
    return rc;
}

/* The column NAME_linear of column c, or -1. */
static int linear_partner(const plot_table *t, int c)
{
    char name[512];
    snprintf(name, sizeof name, "%s_linear", t->col_names[c]);
    return plot_col(t, name);
}

static int is_linear(const plot_table *t, int c)
{
    size_t n = strlen(t->col_names[c]);
    return n > 7 && !strcmp(t->col_names[c] + n - 7, "_linear");
}

/* Without --y: every column with a NAME_linear partner, else every column but x (at most
 * MAX_DEFAULT_PANELS, with a note). */
static void default_columns(const plot_spec *sp, const plot_table *t, int x, int *cols, int *n)
{
    *n = 0;
    for (int j = 0; j < t->cols; j++)
        if (j != x && !is_linear(t, j) && linear_partner(t, j) >= 0)
            cols[(*n)++] = j;
    if (*n)
        return;
    int all = 0;
    for (int j = 0; j < t->cols; j++)
        if (j != x && !is_linear(t, j) && all++ < MAX_DEFAULT_PANELS)
            cols[(*n)++] = j;
    if (all > MAX_DEFAULT_PANELS)
        fprintf(stderr, "aerolin %s: note: %d columns, the first %d drawn (choose them with "
                        "--y NAME,NAME,...)\n", sp->req->cmd, all, MAX_DEFAULT_PANELS);
}

static void quoted_line(FILE *out, const char *command, const char *text)
{
    fprintf(out, "%s ", command);
    plot_quote(out, text);
    fputc('\n', out);
}

/* The time table as one datablock: x, then each panel's column and its linear partner. */
static void write_time_data(FILE *out, const plot_table *t, int x, const int *cols,
                            const int *lin, int n)
{
    fputs("$sim << EOD\n", out);
    for (int i = 0; i < t->rows; i++) {
        plot_number(out, plot_num(t, i, x));
        for (int k = 0; k < n; k++) {
            fputc(' ', out);
            plot_number(out, plot_num(t, i, cols[k]));
            if (lin[k] >= 0) {
                fputc(' ', out);
                plot_number(out, plot_num(t, i, lin[k]));
            }
        }
        fputc('\n', out);
    }
    fputs("EOD\n", out);
}

/* A column that never changes (a lateral state after an elevator input) gets a range around
 * its value: gnuplot would warn that the range is empty. */
static void constant_range(FILE *out, const plot_table *t, int c, int lin)
{
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (int i = 0; i < t->rows; i++)
        for (int k = 0; k < 2; k++) {
            double v = k == 0 ? plot_num(t, i, c) : lin >= 0 ? plot_num(t, i, lin) : NAN;
            if (isfinite(v))
                lo = v < lo ? v : lo, hi = v > hi ? v : hi;
        }
    if (lo == hi)
        fprintf(out, "set yrange [%.17g:%.17g]\n", lo - 0.5 * (fabs(lo) + 1), hi + 0.5 * (fabs(hi) + 1));
    else
        fputs("set autoscale y\n", out);
}

int plot_time_script(FILE *out, const plot_doc *d, plot_spec *sp, char *err, size_t errlen)
{
    const plot_table *t = plot_doc_table(d, "simulation");
    const char *xname = sp->req->x ? sp->req->x : "t";
    if (!t || plot_col(t, xname) < 0)
        t = plot_doc_table_with(d, xname);
    if (!t)
        return plot_fail(err, errlen, "%s: no time table (a table with a column %s, as "
                                      "`aerolin simulate` writes): it is a %s document",
                         d->path, xname, d->kind);
    int x = plot_col(t, xname), n = 0;
    int *cols = malloc(sizeof *cols * 2 * ((size_t)t->cols + 1)), *lin = cols + t->cols + 1;
    if (!cols)
        return plot_fail(err, errlen, "out of memory");
    if (sp->req->y && chosen_columns(t, sp->req->y, cols, &n, "column", d->path, err, errlen)) {
        free(cols);
        return -1;
    }
    if (!sp->req->y)
        default_columns(sp, t, x, cols, &n);
    if (n == 0 || t->rows == 0) {
        free(cols);
        return plot_fail(err, errlen, "%s: nothing to draw (%d rows, no column but %s)", d->path,
                         t->rows, xname);
    }
    int ncols = n <= 4 ? 1 : n <= 12 ? 2 : 3, nrows = (n + ncols - 1) / ncols, at = 2;
    if (!sp->width) {
        sp->width = ncols == 1 ? 900 : 520 * ncols;
        sp->height = nrows * 230 < 500 ? 500 : nrows * 230;
    }
    plot_preamble(out, sp);
    for (int k = 0; k < n; k++)
        lin[k] = linear_partner(t, cols[k]);
    write_time_data(out, t, x, cols, lin, n);
    char label[512], buf[1024];
    if (!sp->req->title)
        snprintf(buf, sizeof buf, "model %s: the nonlinear simulation%s", d->model,
                 lin[0] >= 0 ? " (solid) and the linear model (dashed)" : "");
    fputs("set grid\nset key top right opaque\nset autoscale xfix\n", out);
    fprintf(out, "set multiplot layout %d,%d title ", nrows, ncols);
    plot_quote(out, sp->req->title ? sp->req->title : buf);
    fputc('\n', out);
    for (int k = 0; k < n; k++) {
        quoted_line(out, "set title", plot_label(t, cols[k], label, sizeof label));
        constant_range(out, t, cols[k], lin[k]);
        quoted_line(out, "set xlabel", k + ncols >= n ? plot_label(t, x, label, sizeof label) : "");
        fprintf(out, "plot $sim using 1:%d with lines lw 1.5 lc rgb '%s' title '%s'", at,
                plot_colour(0), k ? "" : "nonlinear");
        if (lin[k] >= 0)
            fprintf(out, ", \\\n     $sim using 1:%d with lines dt 2 lw 1.5 lc rgb '%s' title '%s'",
                    at + 1, plot_colour(1), k ? "" : "linear");
        fputs(k ? "\n" : "\nunset key\n", out);
        at += lin[k] >= 0 ? 2 : 1;
    }
    fputs("unset multiplot\n", out);
    free(cols);
    return 0;
}

/* ---- shape ---------------------------------------------------------------------------- */

/* The mode-shape tables: the nondimensional ones when the document has them. */
static int shape_tables(const plot_doc *d, const plot_table **mag, const plot_table **phase,
                        int *nondim, char *err, size_t errlen)
{
    *nondim = 1;
    *mag = plot_doc_table(d, "mode_nd_magnitude");
    *phase = plot_doc_table(d, "mode_nd_phase_deg");
    if (!*mag || !*phase) {
        *nondim = 0;
        *mag = plot_doc_table(d, "mode_magnitude");
        *phase = plot_doc_table(d, "mode_phase_deg");
    }
    if (!*mag || !*phase)
        return plot_fail(err, errlen, "%s: no mode-shape tables (mode_magnitude and "
                                      "mode_phase_deg, as `aerolin modes --format csv` writes): it "
                                      "is a %s document", d->path, d->kind);
    if ((*mag)->rows != (*phase)->rows || (*mag)->cols != (*phase)->cols)
        return plot_fail(err, errlen, "%s: the magnitude and phase tables differ in size",
                         d->path);
    return 0;
}

/* One mode's polar panel: an arrow per component, normalised to the largest, named at its tip. */
static void shape_panel(FILE *out, const plot_table *mag, const plot_table *ph, int m, int k)
{
    double top = 0;
    for (int s = 0; s < mag->rows; s++)
        if (isfinite(plot_num(mag, s, m)) && plot_num(mag, s, m) > top)
            top = plot_num(mag, s, m);
    fputs("unset arrow\nunset label\n", out);
    quoted_line(out, "set title", mag->col_names[m]);
    fprintf(out, "$m%d << EOD\n0 0\n", k); /* the origin: the arrows' hub, never an empty plot */
    for (int s = 0; top > 0 && s < mag->rows; s++) {
        double r = plot_num(mag, s, m) / top, a = plot_num(ph, s, m);
        if (!isfinite(r) || !isfinite(a) || r <= 0)
            continue;
        fprintf(out, "%.17g %.17g\n", a, r);
    }
    fputs("EOD\n", out);
    for (int s = 0, n = 0; top > 0 && s < mag->rows; s++) {
        double r = plot_num(mag, s, m) / top, a = plot_num(ph, s, m);
        if (!isfinite(r) || !isfinite(a) || r <= 0)
            continue;
        n++;
        fprintf(out, "set arrow %d from 0,0 to %.17g,%.17g head filled size screen 0.012,15 "
                     "lw 2 lc rgb '%s' front\n", n, r * cos(a * deg), r * sin(a * deg),
                plot_colour(s));
        if (r < 0.02) /* a label at the origin would hide the others */
            continue;
        fprintf(out, "set label %d ", n);
        plot_quote(out, mag->row_names ? mag->row_names[s] : "?");
        fprintf(out, " at %.17g,%.17g center tc rgb '%s' boxed front\n", (r + 0.1) * cos(a * deg),
                (r + 0.1) * sin(a * deg), plot_colour(s));
    }
    fprintf(out, "plot $m%d using 1:2 with points pt 7 ps 0.5 lc rgb 'black' notitle\n", k);
}

int plot_shape_script(FILE *out, const plot_doc *d, plot_spec *sp, char *err, size_t errlen)
{
    const plot_table *mag, *ph;
    int nondim;
    if (shape_tables(d, &mag, &ph, &nondim, err, errlen))
        return -1;
    int *modes = malloc(sizeof *modes * ((size_t)mag->cols + 1)), n = 0;
    if (!modes)
        return plot_fail(err, errlen, "out of memory");
    if (sp->req->y) {
        if (chosen_columns(mag, sp->req->y, modes, &n, "mode", d->path, err, errlen)) {
            free(modes);
            return -1;
        }
    } else
        for (n = 0; n < mag->cols; n++)
            modes[n] = n;
    if (n == 0 || mag->rows == 0) {
        free(modes);
        return plot_fail(err, errlen, "%s: no modes to draw", d->path);
    }
    int ncols = n < 3 ? n : 3, nrows = (n + ncols - 1) / ncols;
    if (!sp->width) {
        sp->width = 380 * ncols;
        sp->height = 400 * nrows + 40;
    }
    plot_preamble(out, sp);
    char buf[1024];
    snprintf(buf, sizeof buf, "mode shapes of model %s: %s eigenvector components, each mode "
             "scaled to its largest", d->model, nondim ? "nondimensional" : "dimensional");
    fputs("set polar\nset angles degrees\nset size square\nunset border\nunset xtics\n"
          "unset ytics\nset grid polar 30\nset rrange [0:1.25]\nset xrange [-1.25:1.25]\n"
          "set yrange [-1.25:1.25]\nset rtics 0.5 format ''\nset ttics 0,30 format '%g°'\n"
          "unset raxis\nset style textbox opaque noborder\n", out);
    fprintf(out, "set multiplot layout %d,%d title ", nrows, ncols);
    plot_quote(out, sp->req->title ? sp->req->title : buf);
    fputc('\n', out);
    for (int k = 0; k < n; k++)
        shape_panel(out, mag, ph, modes[k], k);
    fputs("unset multiplot\n", out);
    free(modes);
    return 0;
}
