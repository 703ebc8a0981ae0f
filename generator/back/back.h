/* back.h - the back end: C printer, template filler, units, and writing the generated files.
 *
 *   cprint.c    assignment lists -> C99 text, and the op counts
 *   template.c  fills templates/model.{c,h}.in
 *   emit.c      units, tables, banner, reproducible file writing (aero_emit)
 * Receives the DAG and lowered functions of core/; guarantees C99 that compiles warning-free
 * and byte-identical output for the same model; never changes the DAG or the model.
 */
#ifndef AEROLIN_GEN_BACK_H
#define AEROLIN_GEN_BACK_H

#include <stddef.h>
#include "base/buf.h"
#include "core/dag.h"

/* ---- C printer (cprint.c) ----------------------------------------------- */
/* Appends the C expression of node (hoisted nodes other than node itself
 * print as their temporary; temp_of may be NULL). Returns 0, or -1 with a
 * message in err (size errsz) for anything it cannot print correctly. */
int aero_print_expr(aero_buf *b, const aero_dag *g, int node,
                    const int *temp_of, char *err, size_t errsz);
/* Appends the statements of L, indented by four spaces; a temporary that
 * is a def gets its name as a comment (labels: per node or NULL). */
int aero_print_body(aero_buf *b, const aero_dag *g, const aero_lowered *L,
                    const aero_output *outs, const char *const *labels,
                    char *err, size_t errsz);
/* Shortest "%.Ng" (N <= 17) that reads back as v, always a double literal
 * ("2.0", "0.5", "1e-05"). Returns -1 for non-finite v. */
int aero_format_double(char *out, size_t outsz, double v);
/* ---- templates (template.c) --------------------------------------------- */
/* A template is text with slots: a line holding only `%%slot NAME%%` is
 * replaced by a block, `%%NAME%%` inside a line by a value. Lines starting
 * with `%%#` are template comments, not copied; among them the contract,
 * one `%%# slot NAME: what` line per slot. */
typedef struct aero_slot {
    const char *name;
    const char *text;   /* block slots: whole lines, each ending in '\n' */
    int is_block;
} aero_slot;

/* Fills tmpl into out. Errors (each reported to d at file:line): a slot in
 * the template that is not filled or not in the contract, a slot in the
 * contract that the template does not use, a block slot used twice, a slot
 * filled twice, a filled slot the template does not use, a block slot used
 * inline or the reverse, an unterminated `%%`. Returns the error count. */
int aero_template_fill(const char *tmpl_name, const char *tmpl, size_t len,
                       const aero_slot *slots, int nslots, aero_buf *out,
                       aero_diag *d);

/* ---- units (emit.c) ----------------------------------------------------- */
/* The unit of num/den * s^time_power, where num and den are products of
 * powers of base units ("ft/s", "slug*ft^2", "1/(ft*s)"), simplified and
 * printed canonically (alphabetical with s last, "1" if dimensionless). Every
 * name is its own base unit: nothing is converted (deg stays deg, lbf is not
 * slug*ft/s^2) and rad is kept. Writes "" and returns -1 when either unit is
 * empty (unknown) or does not parse; returns 0 otherwise. */
int aero_unit_ratio(char *out, size_t outsz, const char *num, const char *den,
                    int time_power);

/* ---- writing the files (emit.c) ----------------------------------------- */
typedef struct aero_gen_options {
    const char *outdir;        /* where to write NAME.c, NAME.h, aerolin_model.h */
    const char *template_dir;  /* templates/ */
    int print_stats;           /* op counts and phase times to stderr */
    /* Fault injection for testing the build-time check: add `perturb_amount`
     * (relative, plus the same absolute) to the named derivative (e.g.
     * "M_w") in the generated Jacobian. NULL: off. */
    const char *perturb;
    double perturb_amount;
} aero_gen_options;

/* Generate and write the C files. Returns 0 on success; on failure nothing is
 * left half-written (files are written to a temporary and renamed, and only
 * replaced when their content changes). */
int aero_emit(aero_model *m, aero_derived *dv, const aero_gen_options *opt,
              aero_diag *d);

#endif /* AEROLIN_GEN_BACK_H */
