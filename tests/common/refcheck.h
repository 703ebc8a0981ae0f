/* refcheck.h - shared helpers of the published-data tests: pass/fail counting, relative errors, reference TSV rows by group and name, named derivatives read through the model descriptor. */
/*
 * Used by tests/navion, tests/b747 and tests/modes. Only the descriptor ABI ("aerolin_model.h")
 * is needed, not the runtime: the descriptor-level tests check the generated code without
 * trusting aerolin_rt.
 *
 * Counting: one process-wide tally (a test is one program). Every check prints one line
 * starting "ok   " or "FAIL " and counts; rc_summary prints "N passed, M failed".
 *
 * Reference files (tests/data/<report>.tsv): tab-separated, '#' lines are comments, column 1 the group,
 * column 2 the name, column 3 the value. A row is identified by (group, name): several names
 * (W, Ix, Z_wdot, phugoid_omega_n, Cn_beta, ...) appear again in the files' secondary or
 * conflicting groups with other values, so a name alone is not enough.
 */
#ifndef AEROLIN_TESTS_REFCHECK_H
#define AEROLIN_TESTS_REFCHECK_H

#include <stddef.h>

#include "aerolin_model.h"

#if defined(__GNUC__)
#define RC_PRINTF(f, a) __attribute__((format(printf, f, a)))
#else
#define RC_PRINTF(f, a)
#endif

/* ---- counting -------------------------------------------------------------------------- */

/* Counts one result without printing. */
void rc_record(int ok);
/* Prints "ok   <message>" or "FAIL <message>" and counts it. Returns ok. */
int rc_check(int ok, const char *fmt, ...) RC_PRINTF(2, 3);
/* Prints "N passed, M failed"; returns the exit status (0 when nothing failed). */
int rc_summary(void);

/* |got - want| / |want| (Inf when want = 0 and got != 0, NaN if either is NaN). */
double rc_rel_err(double got, double want);
/* |got - want| <= tol |want| (for want = 0: |got| <= tol); false for NaN. */
int rc_within(double got, double want, double tol);

/* ---- reference TSV rows ------------------------------------------------------------------- */

typedef struct rc_row {
    const char *group; /* column 1 */
    const char *name;  /* column 2 */
    double value;      /* column 3 as printed; for "re +/- im i" rows the real part */
    double im;         /* imaginary part of a "re +/- im i" row; 0 for a plain number */
} rc_row;

/* One check: every row (group, name) occurs exactly once in the file and its value equals the
 * carried one exactly (both are decimal strings rounded to the nearest double, so a faithful
 * copy compares equal). Mismatching, missing and repeated rows are printed; the check line
 * reads "N carried <what> agree with <path>". Returns the number of bad rows (-1 if the file
 * cannot be read).
 * The rows may sit inside a test's own table: first points to the rc_row of element 0 and
 * stride is the size of one element (as for qsort); RC_CHECK_TSV spells that out. */
int rc_check_tsv(const char *path, const rc_row *first, size_t n, size_t stride,
                 const char *what);
#define RC_COUNT(a) (sizeof(a) / sizeof((a)[0]))
#define RC_CHECK_TSV(path, table, member, what) \
    rc_check_tsv((path), &(table)[0].member, RC_COUNT(table), sizeof((table)[0]), (what))
/* For a plain array of rc_row. */
#define RC_CHECK_TSV_ROWS(path, rows, what) \
    rc_check_tsv((path), (rows), RC_COUNT(rows), sizeof(rc_row), (what))

/* Reads the numeric value (column 3) of row (group, name). 0 on success; -1 with a message on
 * stderr if the file cannot be read or the row is missing, repeated or not a number. */
int rc_tsv_number(const char *path, const char *group, const char *name, double *value);

/* ---- named derivatives through the descriptor ----------------------------------------------- */

/* Index of name in names[0..n-1], or -1. */
int rc_find_index(const char *const *names, int n, const char *name);

/* A model's raw Jacobians at one consistent point (xd = f(x, xd, u, p)), in one allocation. */
typedef struct rc_point_jacobian {
    const aerolin_model *model;
    int nx, nu, np;
    double *x, *xd, *u, *p;  /* the point and its resolved xd */
    double *fx, *fxd, *fu;   /* column-major, leading dimension nx */
    double *buffer;          /* owns all of the above */
} rc_point_jacobian;

/* Applies the model's named point (p from param_defaults, states and inputs it does not name 0),
 * makes xd consistent by fixed-point iteration xd <- f(x, xd, u, p) (the implicit alpha-dot
 * terms of the bundled models are weak, |Z_wdot| ~ 0.03, so it converges in a few steps; at most
 * 100, converged when max |f - xd| <= 1e-14 (1 + max |f|)) and calls jac there. 0 on success;
 * -1 with a message on stderr (unknown point, invalid point entry, non-finite or failing f/jac,
 * no convergence, out of memory). Free with rc_point_jacobian_free. */
int rc_point_jacobian_eval(const aerolin_model *m, const char *point, rc_point_jacobian *out);
void rc_point_jacobian_free(rc_point_jacobian *j);

/* Reads a derivative by name from the descriptor's list (validating its block, row and column).
 * A name the descriptor does not list is accepted only when allow_unlisted, then located by
 * the naming rule of docs/model-format.md (X Y Z L M N -> the u v w p q r equations, or a state
 * name; the column a state, an input or "<state>dot"): structurally zero entries may be left
 * out of the list. *listed tells which. 0 on success, -1 if the name cannot be located. */
int rc_named_derivative(const rc_point_jacobian *j, const char *name, int allow_unlisted,
                        double *value, int *listed);

#endif /* AEROLIN_TESTS_REFCHECK_H */
