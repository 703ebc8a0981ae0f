/* flight_warnings.h - the warnings linearize, trim and modes attach to their reports (text and the JSON "warnings" array).
 *
 * Receives the loaded model, the analysed point or trim; owns the strings and values of every
 * aerolin_warning it hands out (valid until flight_warnings_free). Decides nothing about exit
 * statuses: a warning never makes a command fail. The codes are those of aerolin.h
 * (aerolin_warning) and docs/json.md ("warnings").
 */
#ifndef AEROLIN_FLIGHT_WARNINGS_H
#define AEROLIN_FLIGHT_WARNINGS_H

#include <stdio.h>

#include "aerolin.h"

typedef struct flight_warnings {
    int n, cap;
    aerolin_warning *list;
    char **owned; /* every string and array the list points into, freed together */
    int nowned, capowned;
} flight_warnings;

void flight_warnings_init(flight_warnings *fw);
void flight_warnings_free(flight_warnings *fw);

/* "not_equilibrium" when some |der(s)| of the body-axis linearisation exceeds
 * AEROLIN_EQUILIBRIUM_TOLERANCE; point_label names the point ("reference", "reference with
 * --set values", "the default point"). 0, or -1 out of memory. */
int flight_warn_equilibrium(flight_warnings *fw, const aerolin_model *m, const aerolin_linear *body,
                            const char *point_label);

/* "carried_point": the trim started from the model's first named point pt (no --point) and
 * that point's values for variables the trim does not free are still in effect in ws (not
 * overridden by --set, the problem or a condition) and differ from the model's defaults. */
int flight_warn_carried(flight_warnings *fw, aerolin_ws *ws, const aerolin_point *pt,
                        const aerolin_trim_report *r);

/* "unused_parameter" for each named parameter (generator diagnostics already went to stderr). */
int flight_warn_unused(flight_warnings *fw, const char *const *names, int n);

/* One line "warning: MESSAGE" per warning. */
void flight_warnings_print_text(const flight_warnings *fw, FILE *out);

#endif /* AEROLIN_FLIGHT_WARNINGS_H */
