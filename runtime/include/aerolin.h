/* aerolin.h - the aerolin runtime: linearisation, numeric Jacobians, checks and reports.
 *
 * This is the one public header of libaerolin_rt and reads as its reference
 * manual. It works on any model that exports the descriptor of
 * "aerolin_model.h" (generated code, or a hand-written model).
 *
 * Conventions
 *   - Every function that can fail returns an int status (aerolin_status):
 *     0 = success, negative = fatal (bad arguments, out of memory: fix the
 *     call), positive = recoverable (this point failed: a sweep may skip it).
 *   - There is no global state. A workspace (aerolin_ws) belongs to one model
 *     and one thread at a time; it carries the message of its last error
 *     (aerolin_ws_message). Several workspaces may be used concurrently.
 *   - aerolin_ws_create allocates every buffer once (through the allocator
 *     hook). Every per-point function (resolve, linearise, numeric Jacobians,
 *     point check, setters) allocates nothing, so sweeps may run
 *     millions of points.
 *   - Matrices are dense, column-major, leading dimension = number of rows
 *     (entry (i,j) of an r x c matrix at M[i + j*r]) and go straight into
 *     LAPACKE with LAPACK_COL_MAJOR.
 *   - Arrays named in a result struct point into the workspace and stay valid
 *     until the next call on that workspace that produces the same result kind
 *     (or aerolin_ws_free).
 *   - No NaN or Inf is ever returned silently: any non-finite model output is
 *     an AEROLIN_NONFINITE error whose message names the function and the
 *     first offending element, e.g. "f[w] is NaN" or "fx[q][theta] is Inf".
 */
#ifndef AEROLIN_H
#define AEROLIN_H

#include <stddef.h>
#include <stdio.h>
#include "aerolin_model.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- status codes ------------------------------------------------------
 * One list; it generates the enum and aerolin_status_string. */
#define AEROLIN_STATUS_LIST(X)                                                         \
    X(AEROLIN_OK,             0, "success")                                            \
    /* recoverable: this point (or this check) failed */                               \
    X(AEROLIN_NONFINITE,      1, "the model produced a NaN or Inf")                    \
    X(AEROLIN_SINGULAR,       2, "I - df/dxdot is singular")                           \
    X(AEROLIN_NOT_CONVERGED,  3, "the implicit xdot iteration did not converge")       \
    X(AEROLIN_MODEL_FAILED,   4, "a model evaluator returned non-zero")                \
    X(AEROLIN_CHECK_FAILED,   5, "symbolic and numeric Jacobians disagree")            \
    /* fatal: the call or the setup is wrong */                                         \
    X(AEROLIN_ERR_ARGUMENT,  -1, "invalid argument")                                   \
    X(AEROLIN_ERR_NOMEM,     -2, "out of memory")                                      \
    X(AEROLIN_ERR_ABI,       -3, "model ABI version or descriptor mismatch")           \
    X(AEROLIN_ERR_UNKNOWN,   -4, "unknown name")                                       \
    X(AEROLIN_ERR_VALUE,     -5, "invalid value")                                      \
    X(AEROLIN_ERR_LAPACK,    -6, "LAPACK reported an illegal argument")                \
    X(AEROLIN_ERR_IO,        -7, "output error")

typedef enum aerolin_status {
#define AEROLIN_STATUS_ENUM_(name, code, text) name = code,
    AEROLIN_STATUS_LIST(AEROLIN_STATUS_ENUM_)
#undef AEROLIN_STATUS_ENUM_
} aerolin_status;

/* A short constant description of a status code ("unknown status" for codes
 * not in the list). Never NULL. */
const char *aerolin_status_string(int status);
/* The enum identifier as text, e.g. "AEROLIN_SINGULAR" (NULL if unknown). */
const char *aerolin_status_name(int status);

/* ---- names and kinds ---------------------------------------------------
 * Kinds match aerolin_point_value.kind; XDOT is used for step scales only. */
typedef enum aerolin_kind {
    AEROLIN_KIND_STATE = 0,
    AEROLIN_KIND_INPUT = 1,
    AEROLIN_KIND_PARAM = 2,
    AEROLIN_KIND_XDOT = 3
} aerolin_kind;

/* Finds a state, input or parameter by exact name (searched in that order).
 * Returns 0 and sets *kind and *index, or AEROLIN_ERR_UNKNOWN. kind/index may
 * be NULL. */
int aerolin_find_name(const aerolin_model *m, const char *name, int *kind, int *index);

/* The named operating point, or NULL if the model has none by that name. */
const aerolin_point *aerolin_point_find(const aerolin_model *m, const char *name);

/* Index of a named derivative in m->derivatives, or -1. */
int aerolin_derivative_find(const aerolin_model *m, const char *name);

/* ---- workspace ----------------------------------------------------------
 * Allocator hook in the style of lua_Alloc: (ud, ptr, size) with size 0 means
 * free(ptr) and returns NULL; otherwise returns a block of size bytes (ptr is
 * always NULL here: aerolin never reallocates). */
typedef void *(*aerolin_alloc_fn)(void *ud, void *ptr, size_t size);

typedef struct aerolin_ws aerolin_ws;

/* Creates a workspace for model m (which must outlive it), with the current
 * point set to x = 0, u = 0, p = m->param_defaults and every step scale 1.
 * Validates the descriptor (ABI version, sizes, names, derivative and point
 * indices). Returns NULL on out-of-memory or an invalid descriptor; use
 * aerolin_ws_create_ex to learn why. */
aerolin_ws *aerolin_ws_create(const aerolin_model *m);

/* As aerolin_ws_create with an allocator (alloc NULL = malloc/free). On
 * failure returns NULL and, if status is not NULL, stores the status there and
 * a message in errbuf (if errbuf is not NULL; errlen bytes, NUL-terminated). */
aerolin_ws *aerolin_ws_create_ex(const aerolin_model *m, aerolin_alloc_fn alloc, void *ud,
                                 int *status, char *errbuf, size_t errlen);

/* Frees the workspace and everything it owns. NULL is allowed. */
void aerolin_ws_free(aerolin_ws *ws);

/* The message of the last error on ws ("" if none since creation or the last
 * aerolin_ws_clear_message). Owned by ws; valid until the next call on ws. */
const char *aerolin_ws_message(const aerolin_ws *ws);
void aerolin_ws_clear_message(aerolin_ws *ws);

const aerolin_model *aerolin_ws_model(const aerolin_ws *ws);

/* ---- the current operating point (owned by the workspace) ---------------
 * x (nx), u (nu) and p (np) arrays that callers may also edit directly (e.g. a
 * sweep writing u[k] before each aerolin_linearize). */
double *aerolin_ws_x(aerolin_ws *ws);
double *aerolin_ws_u(aerolin_ws *ws);
double *aerolin_ws_p(aerolin_ws *ws);

/* x = 0, u = 0, p = defaults; forgets the point name. */
void aerolin_ws_reset_point(aerolin_ws *ws);

/* Resets, then applies named point pt (NULL: just reset). AEROLIN_ERR_ABI if
 * pt holds a bad kind/index or a non-finite value. */
int aerolin_ws_apply_point(aerolin_ws *ws, const aerolin_point *pt);

/* Finds the model's point by name and applies it. On an unknown name returns
 * AEROLIN_ERR_UNKNOWN with a message listing the points that exist. */
int aerolin_ws_use_point(aerolin_ws *ws, const char *name);

/* Name of the last applied point, or NULL (also after reset). */
const char *aerolin_ws_point_name(const aerolin_ws *ws);

/* Sets one state, input or parameter of the current point by name.
 * AEROLIN_ERR_UNKNOWN ("unknown variable 'foo' (not a state, input or
 * parameter of model m)"), AEROLIN_ERR_VALUE if value is not finite. */
int aerolin_ws_set(aerolin_ws *ws, const char *name, double value);

/* Parses "name=value" (the CLI's --set; spaces around '=' allowed; value read
 * with strtod, must be finite and complete) and applies it with aerolin_ws_set.
 * AEROLIN_ERR_VALUE for a malformed assignment, AEROLIN_ERR_UNKNOWN for an
 * unknown name. */
int aerolin_ws_set_assignment(aerolin_ws *ws, const char *assignment);

/* Typical magnitude of a state (AEROLIN_KIND_STATE), state derivative
 * (AEROLIN_KIND_XDOT) or input (AEROLIN_KIND_INPUT) for finite-difference
 * steps: h_j = cbrt(eps) * max(|v_j|, scale_j). Default 1. scale > 0, finite. */
int aerolin_ws_set_scale(aerolin_ws *ws, int kind, int index, double scale);

/* ---- implicit xdot and linearisation -------------------------------------
 * The model is xdot = f(x, xd, u, p). aerolin_resolve_xd solves
 * g(xd) = xd - f(x, xd, u, p) = 0 by Newton with Jacobian I - fxd (dgetrf +
 * dgetrs). xd is in/out: it holds the initial guess (0 is fine) and receives
 * the solution. Converged when the Newton step satisfies
 * |dxd|_inf <= 4 eps max(|xd|_inf, 1), or when, after the first step, the
 * step stops shrinking (by half) while already below 1e-9 max(|xd|_inf, 1)
 * (the rounding floor). At most 50 iterations.
 * Errors: AEROLIN_SINGULAR if I - fxd is singular or its reciprocal condition
 * number (1-norm, dgecon) is below n*eps; AEROLIN_NOT_CONVERGED; AEROLIN_NONFINITE;
 * AEROLIN_MODEL_FAILED; AEROLIN_ERR_VALUE for a non-finite x, u or p (named). */
int aerolin_resolve_xd(aerolin_ws *ws, const double *x, const double *u, const double *p,
                       double *xd);

/* The linear model at one point. All arrays point into the workspace. */
typedef struct aerolin_linear {
    const aerolin_model *model;
    int nx, nu, ny, np, nderiv;
    const double *x, *u, *p;      /* the point (copies) */
    const double *xd;             /* resolved state derivatives (nx) */
    const double *f;              /* f(x, xd, u, p) at the solution (nx) */
    const double *y;              /* outputs (ny) */
    const double *A, *B;          /* nx x nx, nx x nu: (I - fxd)^-1 fx, (I - fxd)^-1 fu */
    const double *C, *D;          /* ny x nx, ny x nu: yx + yxd A, yu + yxd B */
    const double *fx, *fxd, *fu;  /* raw model Jacobians at the solution */
    const double *yx, *yxd, *yu;  /* raw output Jacobians */
    const double *deriv;          /* nderiv values: raw fx/fxd/fu entries, in
                                     m->derivatives order (names and units there) */
    double residual;              /* max_i |xd_i - f_i| at the solution */
    int iterations;               /* Newton iterations used */
} aerolin_linear;

/* Linearises at the workspace's current point. See aerolin_linearize_at. */
int aerolin_linearize(aerolin_ws *ws, aerolin_linear *out);

/* Copies x, u, p (p NULL = defaults), resolves xd from a zero guess, evaluates
 * every function once more at the solution (m->eval), and forms A, B, C, D.
 * Fails as aerolin_resolve_xd does (also AEROLIN_SINGULAR when I - fxd is
 * singular at the solution); *out is filled only on success. */
int aerolin_linearize_at(aerolin_ws *ws, const double *x, const double *u, const double *p,
                         aerolin_linear *out);

/* Value of a named derivative in a linearisation: 0 and *value, or
 * AEROLIN_ERR_UNKNOWN. */
int aerolin_linear_derivative(const aerolin_linear *lin, const char *name, double *value);

/* ---- numeric Jacobians -----------------------------------------------------
 * Central differences, one variable at a time, with the other two argument
 * vectors held fixed (so the x-derivatives are taken at fixed xd, matching the
 * model's fx): for variable v_j (a state, state derivative or input)
 *   h_j = cbrt(DBL_EPSILON) * max(|v_j|, scale_j)      (rounded so v+h-v == h)
 *   D1  = (F(v + h e_j) - F(v - h e_j)) / 2h
 *   D2  = (F(v + 2h e_j) - F(v - 2h e_j)) / 4h
 * The result is D1; err = |D1 - D2| estimates its truncation plus rounding
 * error (D2's truncation error is four times D1's). At a kink (abs, min, max,
 * if), detected when the one-sided slopes D+ = (F(v+h) - F(v))/h and
 * D- = (F(v) - F(v-h))/h differ by more than 1e-2 max(|D+|, |D-|, |F|/s_j),
 * err = max(err, |D+ - D-|): any value between D- and D+ is then a valid
 * derivative (the symbolic one is one-sided). F is f and y together.
 * magnitude_f[i] / magnitude_y[i]: the largest |f_i| (|y_i|) seen in any
 * evaluation, used by the check's tolerance. */
typedef struct aerolin_numjac {
    const double *fx, *fxd, *fu;             /* nx x nx, nx x nx, nx x nu */
    const double *yx, *yxd, *yu;             /* ny x nx, ny x nx, ny x nu */
    const double *err_fx, *err_fxd, *err_fu; /* error estimate per entry (above) */
    const double *err_yx, *err_yxd, *err_yu;
    const double *magnitude_f, *magnitude_y; /* nx, ny */
    const double *step_x, *step_xd, *step_u; /* the steps h_j used */
} aerolin_numjac;

/* Evaluates 1 + 4 (2nx + nu) times f and out. Any non-finite value: AEROLIN_NONFINITE
 * naming the function, element and perturbed variable. */
int aerolin_numeric_jacobians(aerolin_ws *ws, const double *x, const double *xd,
                              const double *u, const double *p, aerolin_numjac *out);

/* ---- symbolic vs numeric check ---------------------------------------------
 * Compared blocks: fx, fxd, fu (the model's jac) and yx, yxd, yu (out_jac).
 * Entry (i, j) of a block passes when
 *     |sym - num| <= rtol * max(|sym|, |num|) + atol_ij
 *     atol_ij = fd_factor * eps^(2/3) * T_i / s_j  +  err_factor * err_ij
 * with s_j = max(|v_j|, scale_j) the step scale of the column variable,
 * err_ij = |D1 - D2| (above), and T_i the magnitude of row i's function: the
 * largest of max|f_i| over all evaluations and sum_j max(|sym_ij|, |num_ij|) s_j
 * over the row's x, xd and u columns (a proxy for the size of the terms that
 * cancel in f_i). The first term bounds rounding error of the central
 * difference (eps |f| / h with a margin for cancellation inside f), the second
 * bounds truncation error and rounding noise (and widens the tolerance at
 * kinks of abs/min/max/if, where a one-sided symbolic derivative is correct).
 * Defaults: rtol = 1e-6, fd_factor = 100, err_factor = 2. Correct models pass
 * far below tolerance (relative error ~1e-9; the bundled Navion and B747
 * models' worst entries use under 1% of theirs); a derivative wrong by 1e-3
 * relative fails unless it is below the finite-difference noise of its row
 * (about 4e-9 T_i / s_j): each of the Navion's 62 named derivatives, made wrong
 * by 1e-5 relative, fails and is named as the worst entry. Reported relative error = |sym - num| /
 * max(|sym|, |num|) (0 when both are 0); entries sort by |sym - num| / tolerance,
 * worst first. */
typedef enum aerolin_jblock {
    AEROLIN_J_FX = AEROLIN_BLOCK_FX,
    AEROLIN_J_FXD = AEROLIN_BLOCK_FXD,
    AEROLIN_J_FU = AEROLIN_BLOCK_FU,
    AEROLIN_J_YX = 3,
    AEROLIN_J_YXD = 4,
    AEROLIN_J_YU = 5
} aerolin_jblock;

typedef struct aerolin_check_options {
    double rtol;          /* 1e-6 */
    double fd_factor;     /* 100 */
    double err_factor;    /* 2 */
    int samples;          /* random points per centre point: 10 */
    unsigned long seed;   /* 1; the same seed gives the same points */
    double box_rel;       /* 0.1: each x and u perturbed by up to
                             +-(box_rel |v| + box_abs) */
    double box_abs;       /* 1 (model units) */
    double box_abs_angle; /* 0.1 for variables whose unit starts with "rad" */
    int max_report;       /* worst entries printed: 10 */
    int verbose;          /* 0: summary; 1: per point lines; 2: every entry */
} aerolin_check_options;

void aerolin_check_options_init(aerolin_check_options *opts);

typedef struct aerolin_check_entry {
    int block;            /* aerolin_jblock */
    int row, col;         /* row: state (f blocks) or output (y blocks) index;
                             col: state (x, xd blocks) or input index */
    int deriv;            /* index into m->derivatives, or -1 */
    double sym, num;
    double abs_err, rel_err, tol; /* |sym-num|, relative error, tolerance */
    double ratio;         /* abs_err / tol (0 if both 0; HUGE_VAL if tol 0 < abs_err) */
    int point;            /* aerolin_check_model: centre point index (-1 = the
                             default point when the model has none) */
    int sample;           /* aerolin_check_model: -1 = the centre itself, else
                             random sample number */
} aerolin_check_entry;

typedef struct aerolin_check_report {
    int nentries;                        /* every compared entry */
    int nfail;
    const aerolin_check_entry *entries;  /* sorted worst first (ws-owned) */
} aerolin_check_report;

/* Compares the model's jac and out_jac with numeric Jacobians at one point
 * (xd as given: any value works; the check tests f as a function of x, xd, u).
 * Returns 0 if every entry passes, AEROLIN_CHECK_FAILED (message names the
 * worst entry) if not, or the evaluation error. opts NULL = defaults. */
int aerolin_check_point(aerolin_ws *ws, const double *x, const double *xd, const double *u,
                        const double *p, const aerolin_check_options *opts,
                        aerolin_check_report *out);

/* Writes a label like "fx[q][w] (M_w)", "fxd[q][der(w)] (M_wdot)" or
 * "yu[alpha][de]" into buf (always NUL-terminated) and returns buf. */
const char *aerolin_check_label(const aerolin_model *m, const aerolin_check_entry *e,
                                char *buf, size_t size);

typedef struct aerolin_check_summary {
    int points_checked;      /* centres + random samples actually compared */
    int points_skipped;      /* random samples where f was non-finite, or xd
                                could not be resolved */
    long entries_checked;
    long entries_failed;
    int points_failed;       /* points with at least one failing entry or an
                                evaluation error at a named point */
    int nworst;
    const aerolin_check_entry *worst; /* worst entries over all points, worst
                                         first, at most max(max_report, 1) */
} aerolin_check_summary;

/* Checks at every named point (or, if the model has none, at the default
 * point) and at opts->samples random points in the box around each: x and u
 * uniform in v +- (box_rel |v| + a), a = box_abs_angle for units starting with
 * "rad", else box_abs; parameters as at the centre; xd resolved by Newton from
 * zero at each point. Random samples with a non-finite f or an unresolvable xd
 * are skipped; a named point with either fails. log (may be NULL) receives
 * progress as opts->verbose asks. Returns 0 if everything passed,
 * AEROLIN_CHECK_FAILED otherwise (also if nothing could be checked). */
int aerolin_check_model(aerolin_ws *ws, const aerolin_check_options *opts, FILE *log,
                        aerolin_check_summary *out);

/* Prints a summary: counts, then the worst entries as a table (label, symbolic,
 * numeric, abs err, rel err, tolerance, point). */
int aerolin_print_check_summary(aerolin_ws *ws, const aerolin_check_summary *s,
                                const aerolin_check_options *opts, FILE *out);

/* The main of a per-model check program:
 *     int main(int argc, char **argv) { return aerolin_check_main(&model, argc, argv); }
 * Options: --rtol X, --samples N, --seed N, --verbose (repeatable), --help.
 * Prints the summary to stdout, errors to stderr. Returns the exit status:
 * 0 if all pass, 1 if the check fails, 2 for usage or setup errors. */
int aerolin_check_main(const aerolin_model *m, int argc, char **argv);

/* ---- report printers --------------------------------------------------------
 * Both check every value first and print nothing (AEROLIN_NONFINITE, message
 * naming the value) if any is non-finite. AEROLIN_ERR_IO on a write error.
 *
 * Text (for people; not a stable format): model line, the point (states,
 * inputs, parameters with units), xdot, outputs, A, B, C, D as aligned
 * matrices labelled with state/input/output names, and the named derivatives
 * with units. Values carry 12 significant digits, matrices 6; JSON is exact.
 *
 * JSON (stable interface, schema version 1): one object, keys in this order:
 *   "schema":        1
 *   "model":         model name (string)
 *   "point_name":    name of the applied named point, or null
 *   "states", "inputs", "outputs", "parameters": arrays of names
 *   "state_units", "input_units", "output_units", "parameter_units": arrays
 *                    of unit strings parallel to the name arrays ("" = none)
 *   "point":         object name -> value for every state, then input, then
 *                    parameter (names are unique across these three)
 *   "xdot":          object state name -> resolved derivative
 *   "y":             object output name -> value
 *   "A", "B", "C", "D": arrays of rows (A: nx rows of nx numbers, B: nx rows of
 *                    nu, C: ny rows of nx, D: ny rows of nu; a matrix with no
 *                    rows is [], a row with no columns is [])
 *   "derivatives":   object derivative name -> value (model order)
 *   "derivative_units": object derivative name -> unit string
 * Numbers are printed with %.17g (round-trip exact); strings are JSON-escaped;
 * the object ends with a newline. Consumers must ignore unknown keys: later
 * schema versions only add keys. */
int aerolin_print_linear_text(aerolin_ws *ws, const aerolin_linear *lin, FILE *out);
int aerolin_print_linear_json(aerolin_ws *ws, const aerolin_linear *lin, FILE *out);

#ifdef __cplusplus
}
#endif

#endif /* AEROLIN_H */
