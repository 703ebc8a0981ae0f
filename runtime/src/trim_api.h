/* trim_api.h - trim (equilibrium) solver declarations, written as they should be merged into aerolin.h. */
#ifndef AEROLIN_TRIM_API_H
#define AEROLIN_TRIM_API_H

#include <stdio.h>
#include "aerolin.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- trim ------------------------------------------------------------------
 * Finds an equilibrium of the model: values of chosen FREE VARIABLES (states,
 * inputs or parameters, each with optional bounds) for which chosen EQUATIONS
 * vanish. Every other state, input and parameter keeps the value it has in
 * the workspace's current point when aerolin_trim_solve is called, and the
 * free variables start from their values there (the initial guess).
 *
 * Equations (each "value - target = 0"):
 *   der(s) = c   a resolved state derivative. The model is implicit,
 *                xdot = f(x, xd, u, p): at every iterate the solver resolves xd
 *                CONSISTENTLY for all states (aerolin_resolve_xd, so xd = f
 *                exactly), then asks the selected xd_i to equal their targets.
 *                States without an equation keep whatever derivative f gives
 *                them (e.g. der(theta) = q in a pull-up). At the solution this
 *                is the same as substituting xd_i = target for the selected
 *                states and solving for the others.
 *   y = c        an output of the model, y(x, xd, u, p) with the resolved xd.
 *   V, alpha, beta, gamma, turn_rate = c
 *                when the model declares no output of that name, a built-in
 *                quantity computed from the standard states (u v w p q r phi
 *                theta; a state the model lacks counts as 0):
 *                  V = sqrt(u^2+v^2+w^2), alpha = atan2(w, u), beta = asin(v/V),
 *                  gamma = asin((u sin(theta) - v sin(phi) cos(theta)
 *                                - w cos(phi) cos(theta)) / V),
 *                  turn_rate = psi dot = (q sin(phi) + r cos(phi)) / cos(theta).
 *
 * Method: Newton's method on the square system r(z) = 0, z = the free
 * variables, with the Jacobian from the GENERATED derivatives: for a state or
 * input column, d der(x)/d(x, u) = A, B = (I - fxd)^-1 (fx, fu) and
 * dy/d(x, u) = C, D = yx + yxd A, yu + yxd B (aerolin_linearize_at); built-in
 * quantities have analytic gradients. The ABI has no parameter Jacobian, so a
 * PARAMETER column alone is a central difference of the residuals,
 * h = cbrt(eps) * scale (2 extra linearisations per free parameter).
 * Scaling: variable z_j by d_j (default max(|initial z_j|, 1) for states and
 * inputs, |initial p_j| (1 if 0) for parameters), equation i by s_i (default
 * max(|target_i|, |r_i|, sum_j |J_ij| d_j) at the initial guess: the size of the
 * terms that must cancel). Both may be overridden (aerolin_trim_set_scale).
 * The scaled system S^-1 J D is solved by full Newton steps (LU, dgetrf) while
 * they reduce phi = |S^-1 r|^2 / 2; otherwise (far away, or a singular
 * Jacobian) by Levenberg-Marquardt steps (J'J + lambda diag(J'J)) dz = -J'r
 * with lambda raised tenfold on each rejected step and lowered tenfold (to 0,
 * pure Newton, below 1e-10) on each accepted one. A trial point where the
 * model fails (NaN, unresolvable xd) is a rejected step. Bounds: every trial
 * point is clamped into [lower, upper]; a variable at a bound whose
 * descent direction points outwards is held fixed for that step.
 * Converged when max_i |r_i| / s_i <= tolerance (default 1e-10); up to 3 more
 * Newton steps then polish the solution while they still lower phi (typically
 * to rounding level, ~1e-16 scaled).
 *
 * Failure statuses (the message always names the equation with the largest
 * scaled residual, its value, and the free variables it depends on, e.g.
 * "trim failed: der(q) = 0.31 did not vanish ...; free variables involved:
 * de, theta"):
 *   AEROLIN_TRIM_BOUND      stopped with a free variable held at a bound
 *   AEROLIN_TRIM_SINGULAR   stopped with a singular Jacobian (reciprocal
 *                           condition below 1e-10); names the variables and
 *                           equations of the null directions
 *   AEROLIN_TRIM_NOT_CONVERGED  iteration limit or no further decrease
 *   AEROLIN_NONFINITE, AEROLIN_MODEL_FAILED, AEROLIN_SINGULAR (I - df/dxdot),
 *   AEROLIN_NOT_CONVERGED (xd resolution)
 *                           at the initial guess, or when the only steps left
 *                           lead where the model fails
 *   AEROLIN_ERR_TRIM_SHAPE  more (or fewer) equations than free variables
 *   AEROLIN_ERR_UNKNOWN     unknown variable, state or output name
 *   AEROLIN_ERR_ARGUMENT / AEROLIN_ERR_VALUE  duplicates, bad bounds or
 *                           conditions
 * Nothing in a report is ever NaN or Inf, except condition_number, which is
 * HUGE_VAL for an exactly singular Jacobian (printed as null in JSON). */

/* Status codes of the trim solver, to be merged into AEROLIN_STATUS_LIST. */
#define AEROLIN_TRIM_STATUS_LIST(X)                                                    \
    X(AEROLIN_TRIM_NOT_CONVERGED,  6, "trim did not converge")                          \
    X(AEROLIN_TRIM_SINGULAR,       7, "the trim Jacobian is singular")                  \
    X(AEROLIN_TRIM_BOUND,          8, "trim stopped at a bound of a free variable")     \
    X(AEROLIN_ERR_TRIM_SHAPE,     -8, "trim equations and free variables differ in number")
/* Until the merge, the same codes as macros: */
#define AEROLIN_TRIM_NOT_CONVERGED 6
#define AEROLIN_TRIM_SINGULAR 7
#define AEROLIN_TRIM_BOUND 8
#define AEROLIN_ERR_TRIM_SHAPE (-8)

/* aerolin_status_string / aerolin_status_name extended with the trim codes
 * (identical to them for every other code). */
const char *aerolin_trim_status_string(int status);
const char *aerolin_trim_status_name(int status);

/* Built-in trim kinds (see aerolin_trim_setup for the equations of each). */
typedef enum aerolin_trim_kind {
    AEROLIN_TRIM_GENERAL = 0, /* free variables and equations given one by one */
    AEROLIN_TRIM_LEVEL = 1,   /* steady wings-level flight at V and gamma */
    AEROLIN_TRIM_TURN = 2,    /* steady coordinated turn at V, bank or turn rate */
    AEROLIN_TRIM_PULLUP = 3   /* steady symmetric pull-up at V, load factor or q */
} aerolin_trim_kind;

/* "general", "level", "turn", "pullup" (NULL for other values). */
const char *aerolin_trim_kind_name(int kind);
/* The kind named (also "climb" = level, "pull-up" = pullup); -1 if unknown. */
int aerolin_trim_kind_from_name(const char *name);

/* A flight condition in model units (angles in rad). A field that is NaN is
 * "not given"; aerolin_trim_condition_init sets every field so. */
typedef struct aerolin_trim_condition {
    double V;           /* airspeed: required by every kind */
    double gamma;       /* flight-path angle; not given = 0 */
    double bank;        /* turn: bank angle phi (exactly one of bank, turn_rate) */
    double turn_rate;   /* turn: psi dot, rate of turn about the vertical */
    double load_factor; /* pull-up: n (exactly one of load_factor, pitch_rate) */
    double pitch_rate;  /* pull-up: q */
    double rho;         /* sets the model's parameter "rho" */
    double h;           /* sets the model's parameter "h" (altitude) */
} aerolin_trim_condition;

void aerolin_trim_condition_init(aerolin_trim_condition *c);

/* Sets one field by name: V, gamma, bank (or phi), turn_rate, n (or
 * load_factor), q (or pitch_rate), rho, h. AEROLIN_ERR_UNKNOWN for another
 * name, AEROLIN_ERR_VALUE for a non-finite value. */
int aerolin_trim_condition_set(aerolin_trim_condition *c, const char *name, double value);

typedef struct aerolin_trim aerolin_trim;

/* A trim problem on workspace ws (which must outlive it), allocated once
 * through the workspace's allocator; solving allocates nothing. NULL on out of
 * memory (ws message set). Starts empty (kind general). */
aerolin_trim *aerolin_trim_create(aerolin_ws *ws);
void aerolin_trim_free(aerolin_trim *t);
aerolin_ws *aerolin_trim_ws(aerolin_trim *t);

/* Forgets every free variable and equation (kind back to general). */
void aerolin_trim_clear(aerolin_trim *t);

/* Adds a free variable (state, input or parameter name) with bounds (use
 * -HUGE_VAL / HUGE_VAL for none). AEROLIN_ERR_UNKNOWN, or AEROLIN_ERR_ARGUMENT
 * if already free, or AEROLIN_ERR_VALUE if lower > upper or a bound is NaN. */
int aerolin_trim_add_free(aerolin_trim *t, const char *name, double lower, double upper);

/* The same from a spec "name" or "name[lower,upper]" (either bound may be
 * empty: "thrust[0,]"), as a command line gives it. */
int aerolin_trim_add_free_spec(aerolin_trim *t, const char *spec);

/* Changes the bounds of a free variable (AEROLIN_ERR_UNKNOWN if not free). */
int aerolin_trim_set_bounds(aerolin_trim *t, const char *name, double lower, double upper);

/* Equation der(state) = target. AEROLIN_ERR_UNKNOWN, AEROLIN_ERR_ARGUMENT if
 * the equation is already there, AEROLIN_ERR_VALUE if target is not finite. */
int aerolin_trim_add_xdot(aerolin_trim *t, const char *state, double target);

/* Equation name = target for an output of the model, or else a built-in
 * quantity (V, alpha, beta, gamma, turn_rate). Errors as aerolin_trim_add_xdot. */
int aerolin_trim_add_target(aerolin_trim *t, const char *name, double target);

/* The same from text "der(q) = 0" or "V = 176" (AEROLIN_ERR_VALUE if
 * malformed). */
int aerolin_trim_add_equation(aerolin_trim *t, const char *text);

/* Overrides the scale of a free variable (by name) or an equation (by label,
 * "der(q)", "V"): scale > 0, finite. */
int aerolin_trim_set_scale(aerolin_trim *t, const char *label, double scale);

/* Replaces the problem with built-in kind `kind` at condition c, writing the
 * condition's fixed values into the workspace's current point (other values
 * stay as the caller set them, e.g. from aerolin_ws_use_point(ws,
 * "reference")). Names used: states u v w p q r phi theta, inputs thrust (or
 * T), de, da, dr, parameters rho, h, g. Lateral-directional variables
 * (v p r phi, da dr) take part when the model has all of them; a model with
 * none is longitudinal (the turn needs them). Other states stay fixed.
 *
 *   level   (V, gamma):  fixed p = q = r = 0.
 *       free u w theta thrust de [v phi da dr]
 *       eqs  der(u) der(w) der(q) = 0, V = V_t, gamma = gamma_t
 *            [der(v) der(p) der(r) = 0, beta = 0]
 *       (der(phi) = der(theta) = 0 hold identically with p = q = r = 0.)
 *   turn    (V, gamma, bank or turn_rate): bank given: fixed phi = bank.
 *       free u v w p q r theta thrust de da dr [phi if turn_rate given]
 *       eqs  der(u v w p q r) = 0, der(phi) = der(theta) = 0 (so p, q, r are
 *            the body components of a turn rate about the vertical:
 *            p = -W sin(theta), q = W sin(phi) cos(theta),
 *            r = W cos(phi) cos(theta)), V = V_t, gamma = gamma_t,
 *            beta = 0 (coordinated) [turn_rate = W_t]
 *   pullup  (V, gamma, load_factor or pitch_rate): the instant of a symmetric
 *       pull-up: fixed p = r = 0, q = q_t with q_t = pitch_rate or, from the
 *       load factor n = (force normal to the flight path in the plane of
 *       symmetry) / weight = cos(gamma) + V q / g, q_t = g (n - cos(gamma)) / V
 *       (g = the model's parameter "g"). Free variables and equations as for
 *       level; der(theta) = q is left free.
 * Initial guesses: if u = v = w = 0, u starts at V; a turn whose p, q, r are all
 * 0 starts them (and phi, if free and 0) at the turn rate g tan(phi) / V.
 * Errors: AEROLIN_ERR_VALUE (condition missing, both of a pair, non-finite),
 * AEROLIN_ERR_UNKNOWN (model lacks a name the kind needs; message says which). */
int aerolin_trim_setup(aerolin_trim *t, int kind, const aerolin_trim_condition *c);

typedef struct aerolin_trim_options {
    int max_iterations; /* 100 (outer, accepted or not) */
    double tolerance;   /* 1e-10 on max_i |r_i| / s_i */
    FILE *log;          /* NULL, or one line per iteration */
} aerolin_trim_options;

void aerolin_trim_options_init(aerolin_trim_options *o);

/* The result. Arrays point into the trim object and stay valid until the next
 * solve, clear or setup on it. */
typedef struct aerolin_trim_report {
    const aerolin_model *model;
    int status;                       /* as returned by aerolin_trim_solve */
    int kind;                         /* aerolin_trim_kind */
    aerolin_trim_condition condition; /* of aerolin_trim_setup (all NaN = not given) */
    int nfree;
    const char *const *free_names;    /* model names */
    const int *free_kind, *free_index;/* aerolin_kind, index in x/u/p */
    const double *free_initial;       /* the guess */
    const double *free_value;         /* solution; on failure the last accepted iterate */
    const double *free_lower, *free_upper;
    const int *free_at_bound;         /* -1 at lower, +1 at upper, 0 inside */
    int neq;
    const char *const *eq_names;      /* "der(q)", "V", ... */
    const double *eq_target, *eq_value, *eq_residual; /* residual = value - target */
    const double *eq_scale;           /* s_i */
    double max_scaled_residual;       /* max_i |r_i| / s_i */
    int evaluated;                    /* 0: set-up error, eq_value/residual are 0 */
    int iterations, evaluations;      /* Newton/LM iterations; residual evaluations
                                         (linearisations), not counting the central
                                         differences of parameter columns */
    double condition_number;          /* 2-norm, of the scaled Jacobian S^-1 J D
                                         at the final iterate (dgesvd) */
    const char *message;              /* "" on a clean success, a note (e.g. a
                                         variable at its bound), or the error */
    int have_linear;                  /* status 0: linear is the linearisation at
                                         the trim point (workspace-owned) */
    aerolin_linear linear;
} aerolin_trim_report;

/* Solves. On success (0) the workspace's current point holds the trim point
 * (free variables written back). On failure the current point is unchanged and
 * the report shows the last accepted iterate. out may be NULL (options NULL =
 * defaults). */
int aerolin_trim_solve(aerolin_trim *t, const aerolin_trim_options *opts,
                       aerolin_trim_report *out);

/* Text: kind and condition, status, iterations, condition number, the free
 * variables (initial, final, bounds, units) and the equations (target, value,
 * residual, scaled residual). AEROLIN_ERR_IO on a write error. */
int aerolin_print_trim_text(const aerolin_trim_report *r, FILE *out);

/* JSON: one object, the value of the linearize JSON's "trim" key (no trailing
 * newline). Keys in this order: "kind" (string), "status" (int),
 * "status_name" (string), "message" (string), "condition" (object of the
 * given condition fields: V gamma bank turn_rate load_factor pitch_rate rho h),
 * "free" (name -> value), "initial" (name -> value), "at_bound" (array of
 * names), "residuals" (equation -> value - target), "targets" (equation ->
 * target), "scaled_residuals" (equation -> |r| / s), "max_scaled_residual",
 * "iterations", "evaluations", "condition_number" (number, or null if
 * singular). Residual objects are {} when not evaluated. Numbers %.17g. */
int aerolin_print_trim_json(const aerolin_trim_report *r, FILE *out);

#ifdef __cplusplus
}
#endif

#endif /* AEROLIN_TRIM_API_H */
