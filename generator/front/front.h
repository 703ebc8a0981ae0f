/* front.h - the front end: model text -> a checked aero_model (parse.c, expr.c, symbols.c, daveml.c).
 *
 * Receives the model file (or text) and the files it names (CSV tables, DAVE-ML imports). Guarantees,
 * when it reports no error: every name resolved and declared once, every expression parsed into GiNaC,
 * definitions in dependency order, equations indexed by state, points and trim problems evaluated.
 * Reports every problem it finds at file:line:column and keeps going. Never differentiates, never
 * builds the DAG, never writes a file.
 */
#ifndef AEROLIN_GEN_FRONT_H
#define AEROLIN_GEN_FRONT_H

#include <stddef.h>
#include "base/model.h"

/* parse.c: read and parse a model file. Returns NULL only on I/O or memory
 * failure (reported); syntax errors are reported to d and counted. */
aero_model *aero_parse_file(const char *path, aero_diag *d);
aero_model *aero_parse_text(const char *file, const char *text, size_t len,
                            aero_diag *d);
/* symbols.c: returns 0 if no errors were found. */
int aero_symbols(aero_model *m, aero_diag *d);

#endif /* AEROLIN_GEN_FRONT_H */
