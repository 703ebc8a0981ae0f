/* explain_cmd.h - `aerolin explain MODEL` from a model file: the front half (driver) and then the report. */
#ifndef AEROLIN_CLI_EXPLAIN_CMD_H
#define AEROLIN_CLI_EXPLAIN_CMD_H

#include <stdio.h>
#include "explain/explain.h"

/* The whole `aerolin explain MODEL` command: parse, symbols, differentiate (aero_derive), report
 * (aero_explain). Returns the exit status (0, or 1 after reporting errors to opt->diag /
 * stderr). */
int aero_explain_file(const char *model_path, const aero_explain_options *opt, FILE *out);

#endif /* AEROLIN_CLI_EXPLAIN_CMD_H */
