/* flight_api.h - public declarations of the axes, named-derivative, subsystem and modal-analysis part of the runtime. */
/*
 * Written as it is meant to appear in aerolin.h (the section between the
 * two "----" markers below); until it is merged there, runtime/src/axes.c and
 * runtime/src/modes.c (and their tests) include it after aerolin.h.
 */
#ifndef AEROLIN_FLIGHT_API_H
#define AEROLIN_FLIGHT_API_H

#include "aerolin.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- axes, named derivatives, subsystems and modes ------------------------
 *
 * State conventions. States are found by name: u v w (body velocity
 * components), p q r (body rates), phi theta (Euler angles). A model may have
 * more states; they are carried along untouched. Inputs are found by name:
 * elevator de (or delta_e, elevator), aileron da (delta_a, aileron), rudder dr
 * (delta_r, rudder), thrust (thrust or T). Missing ones simply leave the
 * corresponding derivatives out.
 *
 * Axes. aerolin_linearize works in the model's axes, which are body axes.
 * Stability axes have x along the trim velocity projected on the plane of
 * symmetry: a rotation about body y by alpha0 = atan2(w0, u0). The state
 * transformation is x_s = T x with T = diag(R, R, I) acting on [u v w] and
 * [p q r] (R rotates the x-z components by alpha0:  u_s = u c + w s,
 * w_s = -u s + w c, likewise p, r; c = cos alpha0, s = sin alpha0), identity on
 * every other state. phi and theta stay the body Euler angles (so, when
 * alpha0 != 0, der(phi) = p + tan(theta) r reads p_s/cos(alpha0) + ... in
 * stability axes rather than the textbook p_s). Then
 *     A_s = T A T^T,  B_s = T B,  C_s = C T^T,  D_s = D,
 *     fx_s = T fx T^T, fxd_s = T fxd T^T, fu_s = T fu,
 *     yx_s = yx T^T,  yxd_s = yxd T^T,  yu_s = yu,
 *     x_s = T x, xd_s = T xd, f_s = T f  (u, p, y unchanged)
 * and lin->deriv is re-read from the rotated blocks at the descriptor's
 * (block, row, col), so "Z_q" then means the stability-axis Z_q. Eigenvalues
 * are invariant (T is orthogonal).
 */
typedef enum aerolin_axes {
    AEROLIN_AXES_BODY = 0,
    AEROLIN_AXES_STABILITY = 1
} aerolin_axes;

/* "body" / "stability" (NULL for anything else). */
const char *aerolin_axes_name(int axes);
/* Parses "body" or "stability" into *axes; AEROLIN_ERR_VALUE otherwise. */
int aerolin_axes_parse(const char *text, int *axes);

/* Which system: all states, or a 4x4 subsystem of A. */
typedef enum aerolin_subsystem {
    AEROLIN_SUB_FULL = 0,         /* every state of the model, in model order */
    AEROLIN_SUB_LONGITUDINAL = 1, /* [u w q theta] */
    AEROLIN_SUB_LATERAL = 2       /* [v p r phi] (lateral-directional) */
} aerolin_subsystem;

/* "full" / "longitudinal" / "lateral" (NULL for anything else). */
const char *aerolin_subsystem_name(int which);

/* A linear system to analyse: a (sub)system of A and B. Arrays are column-major
 * with leading dimension n. Fill one by hand to analyse any matrix. */
typedef struct aerolin_statespace {
    int which;                      /* aerolin_subsystem (also the result slot
                                       aerolin_modal_compute writes) */
    int n, nu;
    const char *const *state_names; /* n names: u v w p q r phi theta are recognised */
    const char *const *input_names; /* nu names (may be NULL when nu = 0) */
    const int *states;              /* n: the model state index of each row (NULL
                                       for a hand-built system) */
    const double *A, *B;            /* n x n, n x nu (B may be NULL when nu = 0) */
    double V0;                      /* trim speed: u v w are divided by it when
                                       modes are named; must be > 0 if the system
                                       has any of u v w */
} aerolin_statespace;

/* ---- the flight workspace: one model, one thread at a time --------------
 * Owns every buffer for rotations, derivative tables, subsystems and modes;
 * nothing is allocated after creation. Results point into it. */
typedef struct aerolin_flight aerolin_flight;

/* NULL on out-of-memory or an invalid descriptor (nx < 1, missing names). */
aerolin_flight *aerolin_flight_create(const aerolin_model *m);
aerolin_flight *aerolin_flight_create_ex(const aerolin_model *m, aerolin_alloc_fn alloc, void *ud,
                                         int *status, char *errbuf, size_t errlen);
void aerolin_flight_free(aerolin_flight *fl);
/* Message of the last error ("" if none). */
const char *aerolin_flight_message(const aerolin_flight *fl);

/* alpha0 = atan2(w0, u0) of a body-axis linearisation: AEROLIN_ERR_UNKNOWN if
 * the model has no u or w state, AEROLIN_ERR_VALUE if u0 = w0 = 0. */
int aerolin_axes_alpha0(aerolin_flight *fl, const aerolin_linear *body, double *alpha0);

/* Rotates every state-related quantity of `in` by `angle` (rad) about body y
 * as described above (angle = alpha0 takes body to stability axes, -alpha0
 * back). The result lives in fl until the next rotation; `in` may be that
 * previous result. AEROLIN_ERR_UNKNOWN if u or w (the first pair) is missing;
 * the p, r pair is rotated only if both exist. */
int aerolin_axes_rotate(aerolin_flight *fl, const aerolin_linear *in, double angle,
                        aerolin_linear *out);

/* A body-axis linearisation in the requested axes (AEROLIN_AXES_BODY: a copy).
 * *alpha0 (may be NULL) receives the rotation angle used. */
int aerolin_axes_transform(aerolin_flight *fl, const aerolin_linear *body, int axes,
                           aerolin_linear *out, double *alpha0);

/* ---- named flight-mechanics derivatives ---------------------------------
 * From a BODY-axis linearisation, in the requested axes (rotated internally;
 * a previous aerolin_axes_rotate result is not disturbed). Names (rows: the
 * equation of u -> X, v -> Y, w -> Z, p -> L, q -> M, r -> N):
 *   dimensional, raw implicit-form entries of fx, fxd, fu (per unit mass or
 *   inertia, as the model's equations give them, kinematic terms included:
 *   in body axes Z_q contains +u0, Y_r contains -u0):
 *     X_u X_w X_q X_de X_dT  Z_u Z_w Z_wdot Z_q Z_de  M_u M_w M_wdot M_q M_de
 *     Y_v Y_beta Y_p Y_r Y_da Y_dr
 *   Y_beta = V * Y_v (per radian of sideslip, exact at beta0 = 0), V = |(u,v,w)|.
 *   primed lateral (the p and r equations as the model states them, after
 *   solving any der(p)/der(r) coupling between the two rows, i.e. the rows of
 *   [1 -fxd_pr; -fxd_rp 1]^-1 [fx_p; fx_r], which is the model's own rows when
 *   it is explicit in der(p), der(r) as aerolin models are):
 *     L'_beta L'_p L'_r L'_da L'_dr  N'_beta N'_p N'_r N'_da N'_dr
 *   (L'_beta = V * L'_v.) These are the Ixz-coupled values textbooks call
 *   primed: L' = (L + (Ixz/Ix) N)/(1 - Ixz^2/(Ix Iz)), N' = (N + (Ixz/Iz) L)/(same).
 *   unprimed lateral, only if the model has parameters Ix, Iz and Ixz (body
 *   axes, Ixz = integral of x z dm): the inverse of that coupling,
 *     L = L' - (Ixz_a/Ix_a) N',   N = N' - (Ixz_a/Iz_a) L'
 *   with the inertias of the report's axes (stability, angle a = alpha0:
 *     Ix_a  = Ix c^2 + Iz s^2 - Ixz sin 2a,  Iz_a = Ix s^2 + Iz c^2 + Ixz sin 2a,
 *     Ixz_a = (Ix - Iz) sin(2a)/2 + Ixz cos 2a):
 *     L_beta L_p L_r L_da L_dr  N_beta N_p N_r N_da N_dr
 *   nondimensional, if the model has outputs CL CD Cm (longitudinal) or CY Cl
 *   Cn (lateral), from the raw output Jacobians yx, yxd, yu (partials at fixed
 *   xdot: the alphadot effect is its own derivative):
 *     C*_alpha  = u0 dC/dw - w0 dC/du         (dC/dalpha at fixed V, beta)
 *     C*_u      = u0 dC/du + v0 dC/dv + w0 dC/dw  (V dC/dV: per unit u/V)
 *     C*_alphadot = (2V/cbar)(u0 dC/dwdot - w0 dC/dudot)
 *     C*_q      = (2V/cbar) dC/dq
 *     C*_beta   = dC/dbeta at fixed V, alpha (V dC/dv at beta0 = 0)
 *     C*_p, C*_r = (2V/b) dC/dp, (2V/b) dC/dr (rates of the report's axes)
 *     C*_de, C*_da, C*_dr = dC/d(input)
 *   for CL, CD, Cm: alpha u alphadot q de; for CY, Cl, Cn: beta p r da dr.
 *   cbar is the parameter "cbar" (or "c"), b the parameter "b"; without them
 *   the rate derivatives are left out.
 * An entry is listed only when its row, column and parameters exist. */
typedef enum aerolin_deriv_kind {
    AEROLIN_DERIV_DIMENSIONAL = 0,
    AEROLIN_DERIV_PRIMED = 1,
    AEROLIN_DERIV_UNPRIMED = 2,
    AEROLIN_DERIV_NONDIMENSIONAL = 3
} aerolin_deriv_kind;

typedef struct aerolin_flight_derivative {
    const char *name;       /* "X_u", "L'_p", "CL_alpha" (static strings) */
    double value;
    int kind;               /* aerolin_deriv_kind */
    const char *definition; /* how it was formed, e.g. "fxd[q][w]", "V*fx[v][v]" */
} aerolin_flight_derivative;

typedef struct aerolin_flight_derivs {
    int axes;           /* aerolin_axes of the values */
    double alpha0;      /* angle from body to these axes (0 for body) */
    double V;           /* |(u, v, w)| at the point */
    int n;
    const aerolin_flight_derivative *items; /* in the order listed above (fl-owned) */
} aerolin_flight_derivs;

/* Fills *out (valid until the next call of this function on fl for the same
 * axes: a body and a stability table can be held side by side). Errors:
 * AEROLIN_ERR_ARGUMENT, AEROLIN_ERR_UNKNOWN (no u or w state for stability
 * axes), AEROLIN_ERR_VALUE (V = 0, or singular p-r coupling), AEROLIN_NONFINITE
 * (a non-finite entry, named). */
int aerolin_flight_derivatives(aerolin_flight *fl, const aerolin_linear *body, int axes,
                               aerolin_flight_derivs *out);
/* Value of one entry by name: 0 or AEROLIN_ERR_UNKNOWN. */
int aerolin_flight_derivative_get(const aerolin_flight_derivs *d, const char *name, double *value);
/* Aligned table: name, value, definition. */
int aerolin_print_flight_derivatives_text(const aerolin_flight_derivs *d, FILE *out);
/* One JSON object name -> value (%.17g), no trailing newline (to embed). */
int aerolin_print_flight_derivatives_json(const aerolin_flight_derivs *d, FILE *out);

/* The longitudinal [u w q theta] or lateral [v p r phi] rows and columns of
 * lin->A with the same rows of lin->B (every input column), or the full
 * system. V0 = |(u, v, w)| of lin->x. Valid until the next call for the same
 * `which` on fl. AEROLIN_ERR_UNKNOWN names a missing state. */
int aerolin_flight_subsystem(aerolin_flight *fl, const aerolin_linear *lin, int which,
                             aerolin_statespace *out);

/* ---- modes ---------------------------------------------------------------
 * Eigenvalues and right eigenvectors (LAPACKE dgeev) of a statespace's A, one
 * mode per real eigenvalue or complex pair (stored with im > 0), sorted by
 * |lambda| then real part.
 *
 * Naming. Each eigenvector x is scaled to comparable units (u, v, w divided
 * by V0, angles and rates as they are) and its share per state is
 * |x_i|^2 / sum |x_k|^2. Groups: longitudinal = u w q theta, lateral = v p r
 * phi, other = any further state. A mode is
 *   longitudinal if its longitudinal share >= 0.9, lateral if its lateral
 *   share >= 0.9, "other" if the other states' share >= 0.5, else "coupled".
 * Within a group (|x| below is a scaled magnitude, "share(a, b)" the sum of
 * the two states' shares):
 *   short period:    oscillatory, longitudinal, |w| >= 2 |u| (an angle-of-
 *                    attack oscillation at nearly constant speed) and
 *                    share(w, q) >= 0.5
 *   phugoid:         oscillatory, longitudinal, |u| >= 2 |w| (speed and
 *                    attitude at nearly constant angle of attack) and
 *                    share(u, theta) >= 0.8
 *   roll subsidence: real, lateral, |p| >= 2 |r|, |p| >= 2 |v| (rolling with
 *                    little yaw or sideslip) and share(p, phi) >= 0.8
 *   spiral:          real, lateral, phi the largest component, |r| >= |p|
 *                    (turning more than rolling) and share(phi, r) >= 0.8
 *   Dutch roll:      oscillatory, lateral, |v| >= 0.2 and |r| >= 0.1 times the
 *                    largest component (sideslip and yaw take part; a
 *                    roll-spiral oscillation has little sideslip)
 * The frequency or the position in the list is never used.
 * A name that two modes of one system qualify for is given to neither. Every
 * other mode is reported by its group and character: "longitudinal real",
 * "longitudinal oscillatory", "lateral real", "lateral oscillatory",
 * "coupled real", "coupled oscillatory", "other real", "other oscillatory".
 *
 * Per mode: wn = |lambda|, zeta = -re/wn (1 for lambda = 0), period 2 pi/im
 * (0 = real mode), t_half = ln2/|re| if re < 0 else 0, t_double = ln2/re if
 * re > 0 else 0, tau = 1/|re| (the envelope time constant, as MATLAB's damp;
 * 0 if re = 0). Eigenvector: x_i / x_ref in the states' own units, as
 * magnitude and phase (degrees, (-180, 180]); x_ref is theta for longitudinal
 * modes, phi for lateral ones, the largest scaled component otherwise (and
 * whenever the preferred reference is below 1e-6 of the largest). */
typedef enum aerolin_mode_kind {
    AEROLIN_MODE_SHORT_PERIOD = 0,
    AEROLIN_MODE_PHUGOID,
    AEROLIN_MODE_ROLL,
    AEROLIN_MODE_SPIRAL,
    AEROLIN_MODE_DUTCH_ROLL,
    AEROLIN_MODE_LONGITUDINAL_REAL,
    AEROLIN_MODE_LONGITUDINAL_OSCILLATORY,
    AEROLIN_MODE_LATERAL_REAL,
    AEROLIN_MODE_LATERAL_OSCILLATORY,
    AEROLIN_MODE_COUPLED_REAL,
    AEROLIN_MODE_COUPLED_OSCILLATORY,
    AEROLIN_MODE_OTHER_REAL,
    AEROLIN_MODE_OTHER_OSCILLATORY
} aerolin_mode_kind;

/* "short period", "phugoid", "roll subsidence", "spiral", "Dutch roll",
 * "longitudinal real", ... (NULL for an unknown kind). */
const char *aerolin_mode_kind_name(int kind);

typedef struct aerolin_mode {
    int kind;             /* aerolin_mode_kind */
    const char *name;     /* aerolin_mode_kind_name(kind) */
    int named;            /* 1 for the five classical modes */
    double re, im;        /* eigenvalue; im > 0 stands for the pair re +- i im */
    double wn, zeta, period, t_half, t_double, tau; /* 0 = not applicable */
    int ref;              /* reference state (index into the system's states) */
    const double *magnitude;  /* n: |x_i / x_ref| */
    const double *phase_deg;  /* n: arg(x_i / x_ref) in degrees */
    const double *share;      /* n: scaled share of each state (sums to 1) */
    double share_longitudinal, share_lateral, share_other;
} aerolin_mode;

typedef struct aerolin_mode_set {
    int which;                      /* the statespace's which */
    int n;                          /* system order */
    int nmodes;
    const char *const *state_names; /* n */
    const aerolin_mode *modes;
} aerolin_mode_set;

/* The modal workspace: dgeev buffers for systems up to nmax states, with the
 * optimal workspace queried once for each size used (nmax and 4) at creation.
 * One result slot per `which`. */
typedef struct aerolin_modal aerolin_modal;
aerolin_modal *aerolin_modal_create(int nmax);
aerolin_modal *aerolin_modal_create_ex(int nmax, aerolin_alloc_fn alloc, void *ud, int *status,
                                       char *errbuf, size_t errlen);
void aerolin_modal_free(aerolin_modal *mw);
const char *aerolin_modal_message(const aerolin_modal *mw);

/* Modes of ss (A is copied). The result stays valid until the next call with
 * the same ss->which. Errors: AEROLIN_ERR_ARGUMENT (n out of range, missing
 * arrays, which not a subsystem), AEROLIN_NONFINITE (A[i][j] named),
 * AEROLIN_ERR_VALUE (V0 <= 0 with velocity states), AEROLIN_NOT_CONVERGED. */
int aerolin_modal_compute(aerolin_modal *mw, const aerolin_statespace *ss, aerolin_mode_set *out);

/* Convenience: aerolin_flight_subsystem + aerolin_modal_compute with the
 * flight workspace's own modal workspace. */
int aerolin_flight_modes(aerolin_flight *fl, const aerolin_linear *lin, int which,
                         aerolin_mode_set *out);

/* A table in the style of MATLAB's damp (pole, damping, frequency, period,
 * time constant, time to half/double, name); with eigenvectors != 0, each
 * mode's normalised eigenvector follows. AEROLIN_NONFINITE (nothing printed)
 * if a value is not finite, AEROLIN_ERR_IO on a write error. */
int aerolin_print_modes_text(const aerolin_mode_set *s, int eigenvectors, FILE *out);
/* A JSON array of mode objects, keys in this order: "name", "named", "re",
 * "im", "wn", "zeta", "period", "t_half", "t_double", "tau" (null where not
 * applicable), "reference" (state name), "eigenvector": {state: {"magnitude",
 * "phase_deg"}}. No trailing newline (to embed as "modes"). */
int aerolin_print_modes_json(const aerolin_mode_set *s, FILE *out);

/* ---- end of the axes and modes section ---- */

#ifdef __cplusplus
}
#endif

#endif /* AEROLIN_FLIGHT_API_H */
