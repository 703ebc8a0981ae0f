/* sweep.h - `aerolin sweep` in three steps (set-up, run, output), so a parallel driver (MPI) can run the points its own way between them (sweep.c). */
#ifndef AEROLIN_CLI_SWEEP_H
#define AEROLIN_CLI_SWEEP_H

#include "flight_setup.h"
#include "sweep_input.h"

#define CLI_SWEEP_MAX_GRIDS 16

typedef struct cli_sweep_job {
    cli_flight f;                /* the point and trim options (flight_setup.h) */
    int ngrids;
    const char *grids[CLI_SWEEP_MAX_GRIDS];
    const char *points_file;     /* --points FILE */
    const char *outputs;         /* --outputs LIST */
    const char *plot;            /* --plot OUT */
    int threads, continuation, track;
    int format;                  /* AEROLIN_FORMAT_CSV (default), _JSON, _M, _MAT */
    cli_points points;
    aerolin_sweep *s;
    aerolin_sweep_options o;
    cli_progress progress;
    /* set by the MPI driver (sweep_mpi.c) before cli_sweep_output; 0 = one process */
    int ranks;
    double rank_seconds;    /* the slowest rank's points */
    double gather_seconds;  /* rank 0's gather of the records */
    double startup_seconds; /* MPI_Init to the first point, rank 0 */
} cli_sweep_job;

/* Parses argv (after "sweep"), loads the model, applies the point and --set and builds the
 * sweep (axes, trim, outputs, options) without running it. 0 or an exit status after a
 * message; cli_sweep_free either way. */
int cli_sweep_setup(cli_sweep_job *cs, int argc, char **argv);
/* After the points ran (and aerolin_sweep_finish): writes the table (-o atomically, else
 * stdout), draws --plot, prints the summary line; returns the exit status (0; 1 when every
 * point failed or the output could not be written). */
int cli_sweep_output(cli_sweep_job *cs);
void cli_sweep_free(cli_sweep_job *cs);

/* `aerolin sweep` as an MPI job: the aerolin-mpi helper's command (sweep_mpi.c). */
int cli_sweep_mpi(int argc, char **argv);

#endif /* AEROLIN_CLI_SWEEP_H */
