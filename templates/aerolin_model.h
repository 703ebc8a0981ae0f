/* aerolin_model.h - the descriptor every generated aerolin model exports (the ABI).
 *
 * This header is copied verbatim next to every generated model and is also
 * included by the aerolin runtime. It depends on nothing but the C99 standard.
 * Licence: MIT (see README); it contains no GiNaC-derived code.
 *
 * Conventions shared by every generated evaluator:
 *   x    state vector            (nx)
 *   xd   state time derivatives  (nx) - the implicit terms der(x) of the model
 *   u    input (control) vector  (nu)
 *   p    parameter vector        (np) - start from param_defaults
 * Matrix outputs are dense, column-major, leading dimension = number of rows:
 *   fx  = df/dx    (nx x nx)   entry (i,j) at fx[i + j*nx]
 *   fxd = df/dxd   (nx x nx)
 *   fu  = df/du    (nx x nu)
 *   yx  = dy/dx    (ny x nx), yxd = dy/dxd (ny x nx), yu = dy/du (ny x nu)
 * The explicit model is xdot = f(x, xd, u, p); at a consistent point xd == f.
 * Every evaluator writes every element of its outputs (zeros included), uses
 * only stack temporaries, touches no global state and returns 0.
 */
#ifndef AEROLIN_MODEL_H
#define AEROLIN_MODEL_H

#define AEROLIN_ABI_VERSION 1

#ifdef __cplusplus
extern "C" {
#endif

/* Which Jacobian block a named derivative lives in. */
typedef enum aerolin_block {
    AEROLIN_BLOCK_FX = 0,  /* df/dx  */
    AEROLIN_BLOCK_FXD = 1, /* df/dxd */
    AEROLIN_BLOCK_FU = 2   /* df/du  */
} aerolin_block;

/* A named dimensional derivative such as X_u, M_wdot or L_da. */
typedef struct aerolin_derivative {
    const char *name;  /* e.g. "M_wdot" */
    const char *unit;  /* e.g. "1/ft" ("" if unknown) */
    int block;         /* an aerolin_block */
    int row;           /* equation (state) index */
    int col;           /* variable index (state or input) */
} aerolin_derivative;

/* One value of an operating point: kind 0 = state, 1 = input, 2 = parameter. */
typedef struct aerolin_point_value {
    int kind;
    int index;
    double value;
} aerolin_point_value;

/* A named operating point from the model file. States and inputs that it
 * does not mention are 0; parameters it does not mention keep their defaults. */
typedef struct aerolin_point {
    const char *name;
    int nvalues;
    const aerolin_point_value *values;
} aerolin_point;

typedef int (*aerolin_f_fn)(const double *x, const double *xd, const double *u,
                            const double *p, double *f);
typedef int (*aerolin_jac_fn)(const double *x, const double *xd, const double *u,
                              const double *p, double *fx, double *fxd, double *fu);
typedef int (*aerolin_out_fn)(const double *x, const double *xd, const double *u,
                              const double *p, double *y);
typedef int (*aerolin_out_jac_fn)(const double *x, const double *xd, const double *u,
                                  const double *p, double *yx, double *yxd, double *yu);
/* Everything in one call, sharing all common subexpressions. */
typedef int (*aerolin_eval_fn)(const double *x, const double *xd, const double *u,
                               const double *p, double *f, double *fx, double *fxd,
                               double *fu, double *y, double *yx, double *yxd,
                               double *yu);

typedef struct aerolin_model {
    int abi_version;              /* AEROLIN_ABI_VERSION */
    const char *name;             /* model name, also the C prefix */
    const char *description;      /* one line */
    const char *generator;        /* "aerolin X.Y.Z" */
    const char *model_file;       /* file name as given to the generator (relative) */
    const char *model_sha256;     /* hex SHA-256 of the model text */
    int nx, nu, ny, np, nderiv, npoints;
    const char *const *state_names;
    const char *const *state_units;
    const char *const *input_names;
    const char *const *input_units;
    const char *const *output_names;
    const char *const *output_units;
    const char *const *param_names;
    const char *const *param_units;
    const double *param_defaults;
    const aerolin_derivative *derivatives;
    const aerolin_point *points;
    aerolin_f_fn f;
    aerolin_jac_fn jac;
    aerolin_out_fn out;
    aerolin_out_jac_fn out_jac;
    aerolin_eval_fn eval;
} aerolin_model;

#ifdef __cplusplus
}
#endif

#endif /* AEROLIN_MODEL_H */
