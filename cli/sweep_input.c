/* sweep_input.c - what `aerolin sweep` reads besides its options: the --points CSV file and the progress bar it draws on a terminal (sweep_input.h). */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "sweep_input.h"

void cli_points_free(cli_points *p)
{
    for (int c = 0; c < p->ncols; c++)
        free(p->names[c]);
    free(p->values);
    memset(p, 0, sizeof *p);
}

/* Strips spaces around [*b, *e). */
static void trim(const char **b, const char **e)
{
    while (*b < *e && (**b == ' ' || **b == '\t' || **b == '"'))
        (*b)++;
    while (*e > *b && ((*e)[-1] == ' ' || (*e)[-1] == '\t' || (*e)[-1] == '\r' ||
                       (*e)[-1] == '\n' || (*e)[-1] == '"'))
        (*e)--;
}

/* The header: column names, each "name" or "name [unit]" (the unit is dropped). */
static int read_header(cli_points *p, const char *line, char *err, size_t errlen)
{
    for (const char *b = line;;) {
        const char *comma = strchr(b, ','), *e = comma ? comma : b + strlen(b);
        const char *nb = b, *ne = e;
        trim(&nb, &ne);
        const char *bracket = memchr(nb, '[', (size_t)(ne - nb));
        if (bracket) {
            ne = bracket;
            trim(&nb, &ne);
        }
        if (ne == nb || p->ncols >= CLI_POINTS_MAX_COLS) {
            snprintf(err, errlen, ne == nb ? "line 1: an empty column name"
                                           : "line 1: more than 16 columns");
            return -1;
        }
        p->names[p->ncols] = strndup(nb, (size_t)(ne - nb));
        if (!p->names[p->ncols++]) {
            snprintf(err, errlen, "out of memory");
            return -1;
        }
        if (!comma)
            return 0;
        b = comma + 1;
    }
}

/* One data row into row (ncols values). */
static int read_row(const cli_points *p, const char *line, long lineno, double *row, char *err,
                    size_t errlen)
{
    int c = 0;
    for (const char *b = line;; c++) {
        const char *comma = strchr(b, ','), *e = comma ? comma : b + strlen(b);
        const char *nb = b, *ne = e;
        trim(&nb, &ne);
        char num[64];
        if (c >= p->ncols || ne - nb >= (long)sizeof num || ne == nb) {
            snprintf(err, errlen, "line %ld: %s", lineno,
                     c >= p->ncols ? "more values than columns" : "an empty or overlong value");
            return -1;
        }
        memcpy(num, nb, (size_t)(ne - nb));
        num[ne - nb] = '\0';
        if (aerolin_parse_number(num, &row[c]) != AEROLIN_OK) {
            snprintf(err, errlen, "line %ld, column %s: '%s' is not a decimal number", lineno,
                     p->names[c], num);
            return -1;
        }
        if (!comma)
            break;
        b = comma + 1;
    }
    if (c + 1 != p->ncols) {
        snprintf(err, errlen, "line %ld: %d values for %d columns", lineno, c + 1, p->ncols);
        return -1;
    }
    return 0;
}

int cli_points_read(const char *path, cli_points *p, char *err, size_t errlen)
{
    memset(p, 0, sizeof *p);
    FILE *in = fopen(path, "r");
    if (!in) {
        snprintf(err, errlen, "cannot open %s: %s", path, strerror(errno));
        return -1;
    }
    char *line = NULL;
    size_t cap = 0, rows_cap = 0;
    long lineno = 0;
    int rc = 0, have_header = 0;
    while (rc == 0 && getline(&line, &cap, in) >= 0) {
        lineno++;
        const char *b = line, *e = line + strlen(line);
        trim(&b, &e);
        if (b == e || *b == '#')
            continue;
        if (!have_header) {
            have_header = 1;
            rc = read_header(p, line, err, errlen);
            continue;
        }
        if ((size_t)p->npoints == rows_cap) {
            rows_cap = rows_cap ? 2 * rows_cap : 256;
            double *v = realloc(p->values, sizeof(double) * rows_cap * (size_t)p->ncols);
            if (!v) {
                snprintf(err, errlen, "out of memory");
                rc = -1;
                break;
            }
            p->values = v;
        }
        rc = read_row(p, line, lineno, p->values + (size_t)p->npoints * (size_t)p->ncols,
                      err, errlen);
        p->npoints += rc == 0;
    }
    free(line);
    fclose(in);
    if (rc == 0 && p->npoints == 0) {
        snprintf(err, errlen, "%s: no points (a header line of names, then rows of numbers)",
                 path);
        rc = -1;
    }
    if (rc)
        cli_points_free(p);
    return rc;
}

/* ---- the progress bar ----------------------------------------------------------------- */

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

void cli_progress_init(cli_progress *p, FILE *out)
{
    memset(p, 0, sizeof *p);
    p->out = out;
    p->enabled = isatty(fileno(out));
    p->start = now();
}

void cli_progress_update(void *ud, long done, long total)
{
    cli_progress *p = ud;
    if (!p->enabled)
        return;
    double t = now();
    if (done != total && done != 0 && t - p->last < 0.1)
        return;
    p->last = t;
    double elapsed = t - p->start, rate = elapsed > 0 ? (double)done / elapsed : 0.0;
    double eta = rate > 0 ? (double)(total - done) / rate : 0.0;
    int width = 30, filled = total > 0 ? (int)((double)width * (double)done / (double)total) : 0;
    char bar[64];
    for (int k = 0; k < width; k++)
        bar[k] = k < filled ? '#' : '.';
    bar[width] = '\0';
    fprintf(p->out, "\r[%s] %ld/%ld %3.0f%% %.0f points/s ETA %d:%02d", bar, done, total,
            total > 0 ? 100.0 * (double)done / (double)total : 100.0, rate,
            (int)(eta / 60.0), (int)fmod(eta, 60.0));
    fflush(p->out);
    p->drawn = 1;
}

void cli_progress_end(cli_progress *p)
{
    if (p->enabled && p->drawn) {
        fputs("\r\033[K", p->out);
        fflush(p->out);
    }
}

double cli_progress_elapsed(const cli_progress *p) { return now() - p->start; }
