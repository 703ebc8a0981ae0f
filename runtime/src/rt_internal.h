/* rt_internal.h - the workspace layout and helpers shared by the runtime's modules (not installed). */
#ifndef AEROLIN_RT_INTERNAL_H
#define AEROLIN_RT_INTERNAL_H

#include "aerolin.h"

#if defined(__GNUC__)
#define RT_HIDDEN __attribute__((visibility("hidden")))
#define RT_PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define RT_HIDDEN
#define RT_PRINTF(a, b)
#endif

#define RT_MESSAGE_SIZE 512
#define RT_NEWTON_MAX_ITER 50

/* Every buffer is carved out of one block allocated by aerolin_ws_create.
 * Later features (trim, sweeps) add their buffers here and in rt_ws_layout. */
struct aerolin_ws {
    const aerolin_model *m;
    aerolin_alloc_fn alloc;
    void *alloc_ud;
    void *block;
    int nx, nu, ny, np, nd;
    char message[RT_MESSAGE_SIZE];
    const char *point_name;

    /* the current point and finite-difference scales */
    double *x, *u, *p;
    double *scale_x, *scale_xd, *scale_u;

    /* linearisation results (aerolin_linear points here) */
    double *lin_x, *lin_u, *lin_p, *lin_xd, *lin_f, *lin_y;
    double *lin_fx, *lin_fxd, *lin_fu, *lin_yx, *lin_yxd, *lin_yu;
    double *lin_A, *lin_B, *lin_C, *lin_D, *lin_deriv;

    /* Newton scratch (kept apart so aerolin_resolve_xd leaves results alone) */
    double *nw_f, *nw_fx, *nw_fxd, *nw_fu, *nw_step;
    double *lu;            /* nx x nx factors of I - fxd */
    int *ipiv;             /* nx */
    double *gecon_work;    /* 4 nx */
    int *gecon_iwork;      /* nx */
    int nw_iterations;     /* of the last aerolin_resolve_xd */

    /* numeric Jacobians */
    double *nj_x, *nj_xd, *nj_u;             /* perturbed copies */
    double *nj_fev[5], *nj_yev[5];           /* base, +h, -h, +2h, -2h */
    double *nj_fx, *nj_fxd, *nj_fu, *nj_yx, *nj_yxd, *nj_yu;
    double *nj_efx, *nj_efxd, *nj_efu, *nj_eyx, *nj_eyxd, *nj_eyu;
    double *nj_magf, *nj_magy;
    double *nj_hx, *nj_hxd, *nj_hu;

    /* check */
    double *ck_fx, *ck_fxd, *ck_fu, *ck_yx, *ck_yxd, *ck_yu; /* symbolic */
    double *ck_tf, *ck_ty;                   /* row magnitudes T_i */
    double *ck_sx, *ck_sxd, *ck_su;          /* column step scales s_j */
    double *ck_x, *ck_u, *ck_p, *ck_xd, *ck_cx, *ck_cu; /* sample, centre */
    aerolin_check_entry *ck_entries;         /* one point's entries */
    aerolin_check_entry *ck_worst;           /* worst distinct entries so far */
    int ck_nentries;                         /* entries per point */
};

RT_HIDDEN int rt_fail(aerolin_ws *ws, int status, const char *fmt, ...) RT_PRINTF(3, 4);

/* Names for messages and labels; "" for a missing unit. */
RT_HIDDEN const char *rt_unit(const char *const *units, int i);

/* Column naming of a block: states, der(states) or inputs. */
typedef enum rt_colkind { RT_COL_NONE, RT_COL_STATE, RT_COL_XDOT, RT_COL_INPUT } rt_colkind;
typedef enum rt_rowkind { RT_ROW_STATE, RT_ROW_OUTPUT } rt_rowkind;

/* Writes "name" for a column into buf: "w", "der(w)" or "de". */
RT_HIDDEN void rt_colname(const aerolin_model *m, rt_colkind kind, int j, char *buf, size_t n);

/* 0 if all rows x cols values are finite; otherwise AEROLIN_NONFINITE with
 * "<block>[row][col] is NaN (<context>)". */
RT_HIDDEN int rt_scan(aerolin_ws *ws, const char *block, const double *v, rt_rowkind rk, int rows,
                      rt_colkind ck, int cols, const char *context);

/* Calls to the model, turning a non-zero return into AEROLIN_MODEL_FAILED. */
RT_HIDDEN int rt_call_f(aerolin_ws *ws, const double *x, const double *xd, const double *u,
                        const double *p, double *f);
RT_HIDDEN int rt_call_out(aerolin_ws *ws, const double *x, const double *xd, const double *u,
                          const double *p, double *y);
RT_HIDDEN int rt_call_jac(aerolin_ws *ws, const double *x, const double *xd, const double *u,
                          const double *p, double *fx, double *fxd, double *fu);
RT_HIDDEN int rt_call_out_jac(aerolin_ws *ws, const double *x, const double *xd, const double *u,
                              const double *p, double *yx, double *yxd, double *yu);

/* Loads named point pt (NULL = none) into x, u, p: zeros and defaults first. */
RT_HIDDEN void rt_load_point(const aerolin_model *m, const aerolin_point *pt, double *x, double *u,
                             double *p);

/* Factors I - fxd into ws->lu/ws->ipiv; AEROLIN_SINGULAR if it is singular
 * or its reciprocal 1-norm condition number is below n eps. */
RT_HIDDEN int rt_factor_implicit(aerolin_ws *ws, const double *fxd, const char *context);

/* 0 if x, u and p are finite, else AEROLIN_ERR_VALUE naming the variable. */
RT_HIDDEN int rt_check_args(aerolin_ws *ws, const double *x, const double *u, const double *p);

/* The step scale s_j = max(|v|, scale). */
RT_HIDDEN double rt_step_scale(double v, double scale);

#endif /* AEROLIN_RT_INTERNAL_H */
