/* plot_internal.h - what the files of `aerolin plot` share: a document read back from its CSV or JSON, the picture's settings, the gnuplot script helpers and the kinds' script writers.
 *
 * Files (each uses only those above it, so the calls form no cycle):
 *   plot_doc.c      the document in memory: tables of text cells and their numbers, look-ups
 *   plot_csv.c      an aerolin CSV document (docs/exports.md; the sweep CSV's one table)
 *   plot_json.c     an aerolin JSON document (docs/exports.md) or modes report (docs/json.md)
 *   plot_gnuplot.c  script text (quoted strings, the terminal), running gnuplot, the atomic output
 *   plot_sweep.c    rootlocus, wn and zeta of a sweep table
 *   plot_time.c     time (a simulation against its linear model) and shape (mode phasors)
 *   plot.c          `aerolin plot`, cli_plot_file: reads, picks the kind, renders
 * Errors are written into a caller's buffer (err, errlen) and returned as -1; plot.c prints them.
 */
#ifndef AEROLIN_CLI_PLOT_INTERNAL_H
#define AEROLIN_CLI_PLOT_INTERNAL_H

#include <stddef.h>
#include <stdio.h>

#include "plot.h"

/* ---- plot_doc.c ---- */

typedef struct plot_table {
    char *name;                     /* "# table NAME" or the JSON key; "" for a sweep's table */
    int rows, cols;                 /* data cells, without a row-label column */
    char **col_names, **col_units;  /* the labels "name [unit]" split; "" for no unit */
    char **row_names;               /* NULL when the table has no row labels */
    char **text;                    /* rows x cols cells as written (row-major) */
    double *num;                    /* rows x cols: the cell's number, NaN where it is none */
} plot_table;

typedef struct plot_doc {
    const char *path;               /* for messages */
    char *kind, *model;             /* "sweep", "simulate", "modes", ...; "" when unknown */
    int ncomments, ntables;
    char **comments;                /* comment lines before and between tables, without "# " */
    plot_table *tables;
} plot_doc;

/* printf into err; returns -1 (every reader and writer's failure). */
int plot_fail(char *err, size_t errlen, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
char *plot_strdup(const char *s);
char *plot_strndup(const char *s, size_t n);
void plot_doc_free(plot_doc *d);
/* A new table at the end of d (zeroed, name copied): NULL when out of memory. */
plot_table *plot_doc_add_table(plot_doc *d, const char *name);
int plot_doc_add_comment(plot_doc *d, const char *text, size_t n);
/* The label and cell arrays of a rows x cols table (cells NULL, numbers NaN): 0 or -1. */
int plot_table_alloc(plot_table *t, int rows, int cols);
/* "name [unit]" -> name and unit (allocated); "" for no unit. 0 or -1 (memory). */
int plot_split_label(const char *label, char **name, char **unit);
/* A cell's number: decimal, NaN, Inf, -Inf (as the writers print them); NaN for anything else. */
double plot_parse_number(const char *text);

const plot_table *plot_doc_table(const plot_doc *d, const char *name);
/* The first table with a column of that name (or label), NULL if none. */
const plot_table *plot_doc_table_with(const plot_doc *d, const char *column);
/* A column by its name or its full label "name [unit]": the index or -1. */
int plot_col(const plot_table *t, const char *name);
/* "name [unit]" or "name" into buf. */
const char *plot_label(const plot_table *t, int col, char *buf, size_t size);
static inline double plot_num(const plot_table *t, int row, int col)
{
    return t->num[(size_t)row * (size_t)t->cols + (size_t)col];
}
static inline const char *plot_text(const plot_table *t, int row, int col)
{
    return t->text[(size_t)row * (size_t)t->cols + (size_t)col];
}
/* Splits a comma-separated list into its items (allocated, *items freed by plot_list_free). */
int plot_list_split(const char *list, char ***items, int *n);
void plot_list_free(char **items, int n);

/* ---- plot_csv.c, plot_json.c: text (NUL-terminated, len bytes) into d ---- */

int plot_csv_parse(const char *text, size_t len, plot_doc *d, char *err, size_t errlen);
int plot_json_parse(const char *text, size_t len, plot_doc *d, char *err, size_t errlen);

/* ---- plot_gnuplot.c ---- */

enum { PLOT_PNG, PLOT_SVG };

/* One picture: the request's choices resolved. */
typedef struct plot_spec {
    const cli_plot_request *req;
    int format;                 /* PLOT_PNG or PLOT_SVG */
    int width, height;          /* the request's, or 0 until the kind picks them */
    const char *output;         /* what the script's `set output` names */
} plot_spec;

/* A gnuplot string literal: single quotes, ' doubled, control characters as spaces (a single-
 * quoted string expands no backslash, macro or backquote). */
void plot_quote(FILE *out, const char *s);
/* The terminal (pngcairo, png when it is missing; svg), its size, and `set output`. width and
 * height must be set. */
void plot_preamble(FILE *out, const plot_spec *s);
/* A finite number as %.17g; anything else as NaN (gnuplot skips it). */
void plot_number(FILE *out, double v);
/* The colours and point types the kinds cycle through. */
const char *plot_colour(int k);
int plot_point_type(int k);

/* Runs `gnuplot -d script`. 0, or -1 with the reason in err (gnuplot missing, its exit status and
 * its stderr); notes (the png fallback) are printed with the prefix "aerolin CMD: note: ". */
int plot_gnuplot_run(const char *cmd, const char *script, char *err, size_t errlen);
/* A temporary DIR/.BASE.XXXXXX next to path (created empty, mode 0666 less the umask): 0 or -1. */
int plot_temporary_next_to(const char *path, char *tmp, size_t size, char *err, size_t errlen);
/* tmp (non-empty, synced) renamed onto path, the directory synced: 0 or -1 (tmp removed). */
int plot_commit(const char *tmp, const char *path, char *err, size_t errlen);

/* ---- the kinds: the whole script (plot_preamble first, once the size is known), or -1 with
 * the reason (the caller then discards the script). Each sets s->width/height when they are 0. */

enum { PLOT_ROOTLOCUS, PLOT_WN, PLOT_ZETA, PLOT_TIME, PLOT_SHAPE };

/* plot_sweep.c: PLOT_ROOTLOCUS, PLOT_WN, PLOT_ZETA. */
int plot_sweep_script(FILE *out, const plot_doc *d, int kind, plot_spec *s, char *err,
                      size_t errlen);
/* plot_time.c */
int plot_time_script(FILE *out, const plot_doc *d, plot_spec *s, char *err, size_t errlen);
int plot_shape_script(FILE *out, const plot_doc *d, plot_spec *s, char *err, size_t errlen);

#endif /* AEROLIN_CLI_PLOT_INTERNAL_H */
