/* sweep_input.h - the --points file of `aerolin sweep` and its progress bar (sweep_input.c). */
#ifndef AEROLIN_CLI_SWEEP_INPUT_H
#define AEROLIN_CLI_SWEEP_INPUT_H

#include <stdio.h>

#include "aerolin.h"

#define CLI_POINTS_MAX_COLS 16

/* A points file: a header line of column names ("name" or "name [unit]"), then one row of
 * decimal numbers per point, comma-separated; empty lines and lines starting with '#' are
 * skipped. */
typedef struct cli_points {
    int ncols;
    char *names[CLI_POINTS_MAX_COLS];
    long npoints;
    double *values; /* npoints x ncols, row-major */
} cli_points;

/* 0, or -1 with a message in err ("line 7, column V: 'x' is not a decimal number"). */
int cli_points_read(const char *path, cli_points *p, char *err, size_t errlen);
void cli_points_free(cli_points *p);

/* A progress bar with count, rate and ETA on out, drawn only when out is a terminal, at most
 * ten times a second, and erased at the end. */
typedef struct cli_progress {
    FILE *out;
    int enabled, drawn;
    double start, last;
} cli_progress;
void cli_progress_init(cli_progress *p, FILE *out);
void cli_progress_update(void *ud, long done, long total); /* aerolin_sweep_options.progress */
void cli_progress_end(cli_progress *p);
double cli_progress_elapsed(const cli_progress *p);

#endif /* AEROLIN_CLI_SWEEP_INPUT_H */
