/* sim_internal.h - what the simulation's files share: input signals' jump times, checks and spec parser (not installed). */
#ifndef AEROLIN_SIM_INTERNAL_H
#define AEROLIN_SIM_INTERNAL_H

/* Layering (see rt_internal.h): signal.c (values, jump times, checks) -> signal_parse.c (the
 * spec grammar and CSV files) -> sim.c (CVODE) -> sim_run.c (the run loop and its samples). */

#include "rt_internal.h"

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#define RT_SIM_MAX_SIGNALS 64
#define RT_SIGNAL_MAX_JUMPS 5 /* a 3-2-1-1 has five */

/* ---- signal.c ---- */

/* Writes the signal's jump (or kink) times into times (RT_SIGNAL_MAX_JUMPS); returns how many. */
RT_HIDDEN int rt_signal_jumps(const aerolin_signal *s, double *times);
/* What is wrong with a signal for model m, or NULL. */
RT_HIDDEN const char *rt_signal_invalid(const aerolin_model *m, const aerolin_signal *s);

/* ---- signal_parse.c ---- */

/* Parses spec (aerolin_sim_add_input's grammar) into *sig. A csv signal's samples are one block
 * of 2 n doubles (t then value) from alloc, returned in *block (NULL otherwise; the caller frees
 * it). Returns AEROLIN_OK or a status with the message in err. */
RT_HIDDEN int rt_signal_parse(const aerolin_model *m, const char *spec, aerolin_signal *sig,
                              aerolin_alloc_fn alloc, void *ud, double **block, char *err,
                              size_t errlen);

/* ---- sim.c ---- */

typedef struct rt_limit {
    int kind;     /* AEROLIN_KIND_STATE / INPUT, or -1 for an output */
    int index;
    double lower, upper;
} rt_limit;

struct aerolin_sim {
    aerolin_ws *ws;
    const aerolin_model *m;
    int nx, nu, ny, np;
    char message[RT_MESSAGE_SIZE];

    SUNContext ctx;
    void *cvode;
    N_Vector y, atol, dky; /* state, per-state absolute tolerances, dense-output scratch */
    SUNMatrix J;
    SUNLinearSolver ls;

    aerolin_signal signals[RT_SIM_MAX_SIGNALS];
    double *signal_block[RT_SIM_MAX_SIGNALS]; /* a csv signal's samples (or NULL) */
    int nsignals;
    rt_limit limits[RT_SIM_MAX_SIGNALS];
    int nlimits;
    double jumps[RT_SIM_MAX_SIGNALS * RT_SIGNAL_MAX_JUMPS + 1];

    /* the right-hand side's buffers */
    double *u0, *u, *p;              /* base inputs, inputs at t, parameters */
    double *xd, *xd_guess;           /* resolved xdot, the last good one (Newton's warm start) */
    double *fx, *fxd, *fu;           /* the model's jac (zeroed once: ABI 4 patterns) */
    double *yout;                    /* outputs at a sample */
    double *targs;                   /* the model's lookup arguments at a sample (ABI 5) */
    int ntargs;
    double table_margin;             /* of the running options */
    double segment_end;              /* the next jump time: F is evaluated left of it */
    int rhs_status;                  /* the last failed F's status (0: none since reset) */
    double rhs_time;                 /* and its time */
    char rhs_message[RT_MESSAGE_SIZE];
    char cv_message[RT_MESSAGE_SIZE];  /* CVODE's last error text (its handler prints nothing) */
    long model_f_calls, model_jac_calls;

    /* samples (column-major, ld = capacity) and their labels */
    double *data;
    int capacity, rows, cols;
    const char **col_names, **col_units;
};

/* Formats into s->message; returns status. */
RT_HIDDEN int rt_sim_fail(aerolin_sim *s, int status, const char *fmt, ...) RT_PRINTF(3, 4);
/* u(t) = u0 + signals into s->u. */
RT_HIDDEN void rt_sim_inputs(aerolin_sim *s, double t);
/* CVODE's callbacks. */
RT_HIDDEN int rt_sim_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *user);
RT_HIDDEN int rt_sim_jac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *user,
                         N_Vector tmp1, N_Vector tmp2, N_Vector tmp3);

#endif /* AEROLIN_SIM_INTERNAL_H */
