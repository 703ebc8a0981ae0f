/* flight_export.h - linearize, modes and trim as documents of named matrices: --format csv, m or mat (docs/exports.md). */
#ifndef AEROLIN_CLI_FLIGHT_EXPORT_H
#define AEROLIN_CLI_FLIGHT_EXPORT_H

#include "flight_setup.h"

/* 1 for the formats written through aerolin_document_write (csv, m, mat), 0 for text and json,
 * which flight.c prints itself. */
int flight_export_format(const char *format);

/* Writes the linearisation lin (in the asked axes) with its flight derivatives (may be NULL),
 * modes (may be NULL) and trim (may be NULL) as document kind ("linearize", "modes") in
 * a->format to a->output (NULL: stdout). Returns 0 or an exit status after a message. */
int flight_export_linear(const cli_flight *a, const char *kind, const aerolin_linear *lin,
                         const aerolin_flight_derivs *fd, const aerolin_mode_set *modes);

/* Writes the successful trim a->report (point and equations) in a->format to a->output. */
int flight_export_trim(const cli_flight *a);

#endif /* AEROLIN_CLI_FLIGHT_EXPORT_H */
