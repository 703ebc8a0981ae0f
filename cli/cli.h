/* cli.h - what the source files of the `aerolin` command (main.c and those in cli/) share: exit codes, loading a compiled model, subcommands. */
#ifndef AEROLIN_CLI_H
#define AEROLIN_CLI_H

#include "aerolin.h"
#include "cmodule.h"

/* Exit statuses of every subcommand: 0 success, CLI_EXIT_FAIL when the work
 * itself failed (model errors, a trim that did not converge), CLI_EXIT_USAGE
 * for a wrong command line (unknown option, kind or name, malformed value). */
enum { CLI_EXIT_FAIL = 1, CLI_EXIT_USAGE = 2 };

/* A generated model compiled into a temporary shared object and loaded. */
typedef struct cli_model {
    aero_cmodule cm;            /* the temporary directory and the loaded shared object */
    const aerolin_model *model; /* its descriptor */
} cli_model;

/* Generates MODEL into a fresh temporary directory, compiles it with $CC and
 * loads it. Returns 0 or CLI_EXIT_FAIL after printing why. cli_unload_model
 * must be called either way. */
int cli_load_model(const char *path, cli_model *lm);
void cli_unload_model(cli_model *lm);

/* The subcommands of cli/flight.c: argv holds the arguments after the
 * subcommand's name. Each returns the exit status. */
extern const char cli_usage_linearize[], cli_usage_trim[], cli_usage_modes[];
int cli_linearize(int argc, char **argv);
int cli_trim(int argc, char **argv);
int cli_modes(int argc, char **argv);

#endif /* AEROLIN_CLI_H */
