/* axes.c - body/stability-axis rotation of a linearisation, named dimensional and nondimensional flight derivatives, 4x4 subsystems. */
#include "aerolin.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FLIGHT_MESSAGE_SIZE 512
#define FLIGHT_MAX_ITEMS 128
#define SUB_SLOTS 3

/* The states, inputs, outputs and parameters the flight-mechanics names refer to. */
enum { S_U, S_V, S_W, S_P, S_Q, S_R, S_PHI, S_THETA, S_COUNT };
static const char *const state_role_names[S_COUNT] = {"u", "v", "w", "p", "q", "r", "phi", "theta"};

enum { I_DE, I_DA, I_DR, I_THRUST, I_COUNT };
static const char *const input_aliases[I_COUNT][4] = {
    {"de", "delta_e", "elevator", NULL},
    {"da", "delta_a", "aileron", NULL},
    {"dr", "delta_r", "rudder", NULL},
    {"thrust", "T", NULL, NULL}};

enum { O_CL, O_CD, O_CM, O_CY, O_CLROLL, O_CN, O_COUNT };
static const char *const output_role_names[O_COUNT] = {"CL", "CD", "Cm", "CY", "Cl", "Cn"};

enum { P_IX, P_IZ, P_IXZ, P_CBAR, P_B, P_COUNT };

/* One linearisation's worth of arrays. */
typedef struct linbuf {
    double *x, *xd, *f, *u, *p, *y;
    double *A, *B, *C, *D, *fx, *fxd, *fu, *yx, *yxd, *yu, *deriv;
} linbuf;

typedef struct subslot {
    int *states;
    const char **names;
    const char **inputs;
    double *A, *B;
} subslot;

struct aerolin_flight {
    const aerolin_model *m;
    aerolin_alloc_fn alloc;
    void *alloc_ud;
    int nx, nu, ny, np, nd;
    int state[S_COUNT], input[I_COUNT], output[O_COUNT], param[P_COUNT];
    char message[FLIGHT_MESSAGE_SIZE];
    linbuf rot; /* aerolin_axes_rotate results */
    linbuf drv; /* private rotation for the derivative tables */
    aerolin_flight_derivative *items[2]; /* one table per axes */
    subslot sub[SUB_SLOTS];
    aerolin_modal *modal;
};

static int fail(aerolin_flight *fl, int status, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(fl->message, sizeof fl->message, fmt, ap);
    va_end(ap);
    return status;
}

const char *aerolin_flight_message(const aerolin_flight *fl)
{
    return fl ? fl->message : "";
}

const char *aerolin_axes_name(int axes)
{
    return axes == AEROLIN_AXES_BODY ? "body" : axes == AEROLIN_AXES_STABILITY ? "stability" : NULL;
}

int aerolin_axes_parse(const char *text, int *axes)
{
    if (!text || !axes)
        return AEROLIN_ERR_ARGUMENT;
    if (strcmp(text, "body") == 0)
        *axes = AEROLIN_AXES_BODY;
    else if (strcmp(text, "stability") == 0)
        *axes = AEROLIN_AXES_STABILITY;
    else
        return AEROLIN_ERR_VALUE;
    return AEROLIN_OK;
}

const char *aerolin_subsystem_name(int which)
{
    static const char *const names[SUB_SLOTS] = {"full", "longitudinal", "lateral"};
    return which >= 0 && which < SUB_SLOTS ? names[which] : NULL;
}

/* ---- creation -------------------------------------------------------------- */

static void *default_alloc(void *ud, void *ptr, size_t size)
{
    (void)ud;
    if (size == 0) {
        free(ptr);
        return NULL;
    }
    return malloc(size);
}

static int find(const char *const *names, int n, const char *name)
{
    for (int i = 0; names && i < n; i++)
        if (names[i] && strcmp(names[i], name) == 0)
            return i;
    return -1;
}

typedef struct carver {
    char *base;
    size_t used;
} carver;

static void *carve(carver *c, size_t bytes)
{
    const size_t a = sizeof(double) > sizeof(void *) ? sizeof(double) : sizeof(void *);
    void *p = c->base ? c->base + c->used : NULL;
    c->used += (bytes + a - 1) / a * a;
    return p;
}

static void layout_lin(const aerolin_flight *fl, linbuf *b, carver *c)
{
    size_t nx = (size_t)fl->nx, nu = (size_t)fl->nu, ny = (size_t)fl->ny, d = sizeof(double);
    b->x = carve(c, nx * d);
    b->xd = carve(c, nx * d);
    b->f = carve(c, nx * d);
    b->u = carve(c, nu * d);
    b->p = carve(c, (size_t)fl->np * d);
    b->y = carve(c, ny * d);
    b->A = carve(c, nx * nx * d);
    b->B = carve(c, nx * nu * d);
    b->C = carve(c, ny * nx * d);
    b->D = carve(c, ny * nu * d);
    b->fx = carve(c, nx * nx * d);
    b->fxd = carve(c, nx * nx * d);
    b->fu = carve(c, nx * nu * d);
    b->yx = carve(c, ny * nx * d);
    b->yxd = carve(c, ny * nx * d);
    b->yu = carve(c, ny * nu * d);
    b->deriv = carve(c, (size_t)fl->nd * d);
}

static void layout(aerolin_flight *fl, carver *c)
{
    layout_lin(fl, &fl->rot, c);
    layout_lin(fl, &fl->drv, c);
    for (int k = 0; k < 2; k++)
        fl->items[k] = carve(c, FLIGHT_MAX_ITEMS * sizeof(aerolin_flight_derivative));
    size_t nx = (size_t)fl->nx, nu = (size_t)fl->nu;
    for (int k = 0; k < SUB_SLOTS; k++) {
        fl->sub[k].states = carve(c, nx * sizeof(int));
        fl->sub[k].names = carve(c, nx * sizeof(const char *));
        fl->sub[k].inputs = carve(c, (nu ? nu : 1) * sizeof(const char *));
        fl->sub[k].A = carve(c, nx * nx * sizeof(double));
        fl->sub[k].B = carve(c, nx * nu * sizeof(double));
    }
}

static int names_ok(const char *const *names, int n)
{
    if (n > 0 && !names)
        return 0;
    for (int i = 0; i < n; i++)
        if (!names[i])
            return 0;
    return 1;
}

static void report(int *status, int code, char *errbuf, size_t errlen, const char *text)
{
    if (status)
        *status = code;
    if (errbuf && errlen > 0)
        snprintf(errbuf, errlen, "%s", text);
}

aerolin_flight *aerolin_flight_create_ex(const aerolin_model *m, aerolin_alloc_fn alloc, void *ud,
                                         int *status, char *errbuf, size_t errlen)
{
    if (!m || m->nx < 1 || m->nu < 0 || m->ny < 0 || m->np < 0 || m->nderiv < 0 ||
        !names_ok(m->state_names, m->nx) || !names_ok(m->input_names, m->nu) ||
        !names_ok(m->output_names, m->ny) || !names_ok(m->param_names, m->np) ||
        (m->nderiv > 0 && !m->derivatives)) {
        report(status, AEROLIN_ERR_ABI, errbuf, errlen,
               "flight workspace: invalid model descriptor (sizes or names)");
        return NULL;
    }
    for (int k = 0; k < m->nderiv; k++) {
        const aerolin_derivative *d = &m->derivatives[k];
        int ncols = d->block == AEROLIN_BLOCK_FU ? m->nu : m->nx;
        if (d->block < AEROLIN_BLOCK_FX || d->block > AEROLIN_BLOCK_FU || d->row < 0 ||
            d->row >= m->nx || d->col < 0 || d->col >= ncols) {
            report(status, AEROLIN_ERR_ABI, errbuf, errlen,
                   "flight workspace: a named derivative has a bad block, row or column");
            return NULL;
        }
    }
    if (!alloc)
        alloc = default_alloc;
    aerolin_flight probe = {.m = m, .nx = m->nx, .nu = m->nu, .ny = m->ny, .np = m->np,
                            .nd = m->nderiv};
    carver c = {NULL, 0};
    layout(&probe, &c);
    carver head = {NULL, 0};
    carve(&head, sizeof(aerolin_flight));
    size_t total = head.used + c.used;
    char *block = alloc(ud, NULL, total);
    if (!block) {
        report(status, AEROLIN_ERR_NOMEM, errbuf, errlen, "out of memory");
        return NULL;
    }
    memset(block, 0, total);
    aerolin_flight *fl = (aerolin_flight *)block;
    *fl = probe;
    fl->alloc = alloc;
    fl->alloc_ud = ud;
    carver real = {block + head.used, 0};
    layout(fl, &real);
    for (int k = 0; k < S_COUNT; k++)
        fl->state[k] = find(m->state_names, m->nx, state_role_names[k]);
    for (int k = 0; k < I_COUNT; k++) {
        fl->input[k] = -1;
        for (int a = 0; a < 4 && input_aliases[k][a] && fl->input[k] < 0; a++)
            fl->input[k] = find(m->input_names, m->nu, input_aliases[k][a]);
    }
    for (int k = 0; k < O_COUNT; k++)
        fl->output[k] = find(m->output_names, m->ny, output_role_names[k]);
    fl->param[P_IX] = find(m->param_names, m->np, "Ix");
    fl->param[P_IZ] = find(m->param_names, m->np, "Iz");
    fl->param[P_IXZ] = find(m->param_names, m->np, "Ixz");
    fl->param[P_CBAR] = find(m->param_names, m->np, "cbar");
    if (fl->param[P_CBAR] < 0)
        fl->param[P_CBAR] = find(m->param_names, m->np, "c");
    fl->param[P_B] = find(m->param_names, m->np, "b");
    int st = AEROLIN_OK;
    fl->modal = aerolin_modal_create_ex(m->nx, alloc, ud, &st, errbuf, errlen);
    if (!fl->modal) {
        if (status)
            *status = st;
        alloc(ud, block, 0);
        return NULL;
    }
    if (status)
        *status = AEROLIN_OK;
    return fl;
}

aerolin_flight *aerolin_flight_create(const aerolin_model *m)
{
    return aerolin_flight_create_ex(m, NULL, NULL, NULL, NULL, 0);
}

void aerolin_flight_free(aerolin_flight *fl)
{
    if (!fl)
        return;
    aerolin_modal_free(fl->modal);
    fl->alloc(fl->alloc_ud, fl, 0);
}

/* ---- rotation -------------------------------------------------------------- */

/* Rows i and k of an nrows x ncols matrix: (a, b) -> (c a + s b, -s a + c b). */
static void rotate_rows(double *M, int nrows, int ncols, int i, int k, double c, double s)
{
    for (int j = 0; j < ncols; j++) {
        double a = M[i + j * nrows], b = M[k + j * nrows];
        M[i + j * nrows] = c * a + s * b;
        M[k + j * nrows] = -s * a + c * b;
    }
}

/* Columns i and k: M T^T with T's rows (c, s), (-s, c) on (i, k). */
static void rotate_cols(double *M, int nrows, int i, int k, double c, double s)
{
    for (int r = 0; r < nrows; r++) {
        double a = M[r + i * nrows], b = M[r + k * nrows];
        M[r + i * nrows] = c * a + s * b;
        M[r + k * nrows] = -s * a + c * b;
    }
}

static void copy(double *dst, const double *src, int count)
{
    if (count > 0 && dst != src)
        memmove(dst, src, sizeof(double) * (size_t)count);
}

static int dim_of(const aerolin_flight *fl, char kind)
{
    return kind == 'S' ? fl->nx : kind == 'I' ? fl->nu : kind == 'O' ? fl->ny : fl->np;
}

static const char *name_of(const aerolin_flight *fl, char kind, int i)
{
    const aerolin_model *m = fl->m;
    return kind == 'S' ? m->state_names[i]
           : kind == 'I' ? m->input_names[i]
           : kind == 'O' ? m->output_names[i]
                         : m->param_names[i];
}

static int check_linear(aerolin_flight *fl, const aerolin_linear *in)
{
    if (!in)
        return fail(fl, AEROLIN_ERR_ARGUMENT, "no linearisation given");
    if (in->model != fl->m || in->nx != fl->nx || in->nu != fl->nu || in->ny != fl->ny ||
        in->np != fl->np)
        return fail(fl, AEROLIN_ERR_ARGUMENT,
                    "the linearisation is not of model %s (or its sizes differ)", fl->m->name);
    int nx = fl->nx, nu = fl->nu, ny = fl->ny;
    if (!in->x || !in->A || !in->fx || !in->fxd || (nu && (!in->u || !in->B || !in->fu)) ||
        (fl->np && !in->p) || (fl->nd && !in->deriv) ||
        (ny && (!in->y || !in->C || !in->D || !in->yx || !in->yxd || !in->yu)))
        return fail(fl, AEROLIN_ERR_ARGUMENT, "the linearisation has missing arrays");
    /* rows and columns named: 'S' state, 'I' input, 'O' output, 'P' parameter, 0 none */
    const struct {
        const char *name;
        const double *v;
        char rowk, colk;
    } arrays[] = {{"x", in->x, 'S', 0},      {"p", in->p, 'P', 0},     {"A", in->A, 'S', 'S'},
                  {"B", in->B, 'S', 'I'},    {"fx", in->fx, 'S', 'S'}, {"fxd", in->fxd, 'S', 'S'},
                  {"fu", in->fu, 'S', 'I'},  {"C", in->C, 'O', 'S'},   {"D", in->D, 'O', 'I'},
                  {"yx", in->yx, 'O', 'S'},  {"yxd", in->yxd, 'O', 'S'}, {"yu", in->yu, 'O', 'I'}};
    for (size_t a = 0; a < sizeof arrays / sizeof arrays[0]; a++) {
        int rows = dim_of(fl, arrays[a].rowk), cols = arrays[a].colk ? dim_of(fl, arrays[a].colk) : 1;
        for (int j = 0; j < cols; j++)
            for (int i = 0; i < rows; i++) {
                double v = arrays[a].v[i + j * rows];
                if (isfinite(v))
                    continue;
                const char *what = isnan(v) ? "NaN" : "Inf";
                if (!arrays[a].colk)
                    return fail(fl, AEROLIN_NONFINITE, "%s[%s] of the linearisation is %s",
                                arrays[a].name, name_of(fl, arrays[a].rowk, i), what);
                return fail(fl, AEROLIN_NONFINITE, "%s[%s][%s] of the linearisation is %s",
                            arrays[a].name, name_of(fl, arrays[a].rowk, i),
                            name_of(fl, arrays[a].colk, j), what);
            }
    }
    if (in->xd && in->f)
        for (int i = 0; i < nx; i++)
            if (!isfinite(in->xd[i]) || !isfinite(in->f[i]))
                return fail(fl, AEROLIN_NONFINITE, "xd or f of state %s is not finite",
                            fl->m->state_names[i]);
    return AEROLIN_OK;
}

static void rotate_into(aerolin_flight *fl, const aerolin_linear *in, double angle, linbuf *b,
                        aerolin_linear *out)
{
    int nx = fl->nx, nu = fl->nu, ny = fl->ny;
    copy(b->x, in->x, nx);
    if (in->xd)
        copy(b->xd, in->xd, nx);
    else
        memset(b->xd, 0, sizeof(double) * (size_t)nx);
    if (in->f)
        copy(b->f, in->f, nx);
    else
        memset(b->f, 0, sizeof(double) * (size_t)nx);
    copy(b->u, in->u, nu);
    copy(b->p, in->p, fl->np);
    copy(b->y, in->y, ny);
    copy(b->A, in->A, nx * nx);
    copy(b->B, in->B, nx * nu);
    copy(b->C, in->C, ny * nx);
    copy(b->D, in->D, ny * nu);
    copy(b->fx, in->fx, nx * nx);
    copy(b->fxd, in->fxd, nx * nx);
    copy(b->fu, in->fu, nx * nu);
    copy(b->yx, in->yx, ny * nx);
    copy(b->yxd, in->yxd, ny * nx);
    copy(b->yu, in->yu, ny * nu);

    double c = cos(angle), s = sin(angle);
    int pairs[2][2] = {{fl->state[S_U], fl->state[S_W]}, {fl->state[S_P], fl->state[S_R]}};
    for (int k = 0; k < 2; k++) {
        int i = pairs[k][0], j = pairs[k][1];
        if (i < 0 || j < 0 || angle == 0.0)
            continue;
        double *square[] = {b->A, b->fx, b->fxd};
        for (int q = 0; q < 3; q++) {
            rotate_rows(square[q], nx, nx, i, j, c, s);
            rotate_cols(square[q], nx, i, j, c, s);
        }
        rotate_rows(b->B, nx, nu, i, j, c, s);
        rotate_rows(b->fu, nx, nu, i, j, c, s);
        rotate_rows(b->x, nx, 1, i, j, c, s);
        rotate_rows(b->xd, nx, 1, i, j, c, s);
        rotate_rows(b->f, nx, 1, i, j, c, s);
        rotate_cols(b->C, ny, i, j, c, s);
        rotate_cols(b->yx, ny, i, j, c, s);
        rotate_cols(b->yxd, ny, i, j, c, s);
    }
    const double *blocks[3] = {b->fx, b->fxd, b->fu};
    for (int k = 0; k < fl->nd; k++) {
        const aerolin_derivative *d = &fl->m->derivatives[k];
        b->deriv[k] = blocks[d->block][d->row + d->col * nx];
    }
    *out = (aerolin_linear){
        .model = fl->m, .nx = nx, .nu = nu, .ny = ny, .np = fl->np, .nderiv = fl->nd,
        .x = b->x, .u = b->u, .p = b->p, .xd = b->xd, .f = b->f, .y = b->y, .A = b->A, .B = b->B,
        .C = b->C, .D = b->D, .fx = b->fx, .fxd = b->fxd, .fu = b->fu, .yx = b->yx,
        .yxd = b->yxd, .yu = b->yu, .deriv = b->deriv, .residual = in->residual,
        .iterations = in->iterations};
}

int aerolin_axes_alpha0(aerolin_flight *fl, const aerolin_linear *body, double *alpha0)
{
    if (!fl)
        return AEROLIN_ERR_ARGUMENT;
    if (!body || !body->x || !alpha0)
        return fail(fl, AEROLIN_ERR_ARGUMENT, "alpha0: missing linearisation or result");
    int iu = fl->state[S_U], iw = fl->state[S_W];
    if (iu < 0 || iw < 0)
        return fail(fl, AEROLIN_ERR_UNKNOWN,
                    "stability axes need states named u and w (model %s has %s%s)", fl->m->name,
                    iu < 0 ? "no u" : "u", iw < 0 ? ", no w" : ", w");
    double u0 = body->x[iu], w0 = body->x[iw];
    if (!isfinite(u0) || !isfinite(w0) || (u0 == 0.0 && w0 == 0.0))
        return fail(fl, AEROLIN_ERR_VALUE,
                    "alpha0 = atan2(w0, u0) is undefined at u0 = %g, w0 = %g", u0, w0);
    *alpha0 = atan2(w0, u0);
    return AEROLIN_OK;
}

int aerolin_axes_rotate(aerolin_flight *fl, const aerolin_linear *in, double angle,
                        aerolin_linear *out)
{
    if (!fl)
        return AEROLIN_ERR_ARGUMENT;
    if (!out)
        return fail(fl, AEROLIN_ERR_ARGUMENT, "rotate: no result struct");
    if (!isfinite(angle))
        return fail(fl, AEROLIN_ERR_VALUE, "rotate: the angle is not finite");
    int rc = check_linear(fl, in);
    if (rc != AEROLIN_OK)
        return rc;
    if (fl->state[S_U] < 0 || fl->state[S_W] < 0)
        return fail(fl, AEROLIN_ERR_UNKNOWN, "rotation about y needs states named u and w");
    rotate_into(fl, in, angle, &fl->rot, out);
    return AEROLIN_OK;
}

int aerolin_axes_transform(aerolin_flight *fl, const aerolin_linear *body, int axes,
                           aerolin_linear *out, double *alpha0)
{
    if (!fl)
        return AEROLIN_ERR_ARGUMENT;
    double angle = 0.0;
    int rc;
    if (axes == AEROLIN_AXES_STABILITY) {
        if ((rc = aerolin_axes_alpha0(fl, body, &angle)) != AEROLIN_OK)
            return rc;
    } else if (axes != AEROLIN_AXES_BODY) {
        return fail(fl, AEROLIN_ERR_ARGUMENT, "unknown axes %d", axes);
    }
    if (!out)
        return fail(fl, AEROLIN_ERR_ARGUMENT, "transform: no result struct");
    if ((rc = check_linear(fl, body)) != AEROLIN_OK)
        return rc;
    rotate_into(fl, body, angle, &fl->rot, out);
    if (alpha0)
        *alpha0 = angle;
    return AEROLIN_OK;
}

/* ---- named derivatives --------------------------------------------------------- */

/* Where an entry's column comes from. */
enum colkind { C_STATE, C_XDOT, C_INPUT };
enum rowkind { ROW_PLAIN, ROW_PRIMED, ROW_UNPRIMED };

typedef struct dimdef {
    const char *name;
    int row;      /* S_* of the equation */
    int colkind;  /* C_STATE / C_XDOT: col is S_*, C_INPUT: col is I_* */
    int col;
    int times_v;  /* per radian of sideslip: V times the v column */
    int rowkind;
    const char *definition;
} dimdef;

static const dimdef dimdefs[] = {
    {"X_u", S_U, C_STATE, S_U, 0, ROW_PLAIN, "fx[u][u]"},
    {"X_w", S_U, C_STATE, S_W, 0, ROW_PLAIN, "fx[u][w]"},
    {"X_q", S_U, C_STATE, S_Q, 0, ROW_PLAIN, "fx[u][q]"},
    {"X_de", S_U, C_INPUT, I_DE, 0, ROW_PLAIN, "fu[u][de]"},
    {"X_dT", S_U, C_INPUT, I_THRUST, 0, ROW_PLAIN, "fu[u][thrust]"},
    {"Z_u", S_W, C_STATE, S_U, 0, ROW_PLAIN, "fx[w][u]"},
    {"Z_w", S_W, C_STATE, S_W, 0, ROW_PLAIN, "fx[w][w]"},
    {"Z_wdot", S_W, C_XDOT, S_W, 0, ROW_PLAIN, "fxd[w][w]"},
    {"Z_q", S_W, C_STATE, S_Q, 0, ROW_PLAIN, "fx[w][q]"},
    {"Z_de", S_W, C_INPUT, I_DE, 0, ROW_PLAIN, "fu[w][de]"},
    {"M_u", S_Q, C_STATE, S_U, 0, ROW_PLAIN, "fx[q][u]"},
    {"M_w", S_Q, C_STATE, S_W, 0, ROW_PLAIN, "fx[q][w]"},
    {"M_wdot", S_Q, C_XDOT, S_W, 0, ROW_PLAIN, "fxd[q][w]"},
    {"M_q", S_Q, C_STATE, S_Q, 0, ROW_PLAIN, "fx[q][q]"},
    {"M_de", S_Q, C_INPUT, I_DE, 0, ROW_PLAIN, "fu[q][de]"},
    {"Y_v", S_V, C_STATE, S_V, 0, ROW_PLAIN, "fx[v][v]"},
    {"Y_beta", S_V, C_STATE, S_V, 1, ROW_PLAIN, "V*fx[v][v]"},
    {"Y_p", S_V, C_STATE, S_P, 0, ROW_PLAIN, "fx[v][p]"},
    {"Y_r", S_V, C_STATE, S_R, 0, ROW_PLAIN, "fx[v][r]"},
    {"Y_da", S_V, C_INPUT, I_DA, 0, ROW_PLAIN, "fu[v][da]"},
    {"Y_dr", S_V, C_INPUT, I_DR, 0, ROW_PLAIN, "fu[v][dr]"},
    {"L'_beta", S_P, C_STATE, S_V, 1, ROW_PRIMED, "V*dpdot/dv (p-r der() coupling solved)"},
    {"L'_p", S_P, C_STATE, S_P, 0, ROW_PRIMED, "dpdot/dp (p-r der() coupling solved)"},
    {"L'_r", S_P, C_STATE, S_R, 0, ROW_PRIMED, "dpdot/dr (p-r der() coupling solved)"},
    {"L'_da", S_P, C_INPUT, I_DA, 0, ROW_PRIMED, "dpdot/dda (p-r der() coupling solved)"},
    {"L'_dr", S_P, C_INPUT, I_DR, 0, ROW_PRIMED, "dpdot/ddr (p-r der() coupling solved)"},
    {"N'_beta", S_R, C_STATE, S_V, 1, ROW_PRIMED, "V*drdot/dv (p-r der() coupling solved)"},
    {"N'_p", S_R, C_STATE, S_P, 0, ROW_PRIMED, "drdot/dp (p-r der() coupling solved)"},
    {"N'_r", S_R, C_STATE, S_R, 0, ROW_PRIMED, "drdot/dr (p-r der() coupling solved)"},
    {"N'_da", S_R, C_INPUT, I_DA, 0, ROW_PRIMED, "drdot/dda (p-r der() coupling solved)"},
    {"N'_dr", S_R, C_INPUT, I_DR, 0, ROW_PRIMED, "drdot/ddr (p-r der() coupling solved)"},
    {"L_beta", S_P, C_STATE, S_V, 1, ROW_UNPRIMED, "L'_beta - (Ixz/Ix) N'_beta"},
    {"L_p", S_P, C_STATE, S_P, 0, ROW_UNPRIMED, "L'_p - (Ixz/Ix) N'_p"},
    {"L_r", S_P, C_STATE, S_R, 0, ROW_UNPRIMED, "L'_r - (Ixz/Ix) N'_r"},
    {"L_da", S_P, C_INPUT, I_DA, 0, ROW_UNPRIMED, "L'_da - (Ixz/Ix) N'_da"},
    {"L_dr", S_P, C_INPUT, I_DR, 0, ROW_UNPRIMED, "L'_dr - (Ixz/Ix) N'_dr"},
    {"N_beta", S_R, C_STATE, S_V, 1, ROW_UNPRIMED, "N'_beta - (Ixz/Iz) L'_beta"},
    {"N_p", S_R, C_STATE, S_P, 0, ROW_UNPRIMED, "N'_p - (Ixz/Iz) L'_p"},
    {"N_r", S_R, C_STATE, S_R, 0, ROW_UNPRIMED, "N'_r - (Ixz/Iz) L'_r"},
    {"N_da", S_R, C_INPUT, I_DA, 0, ROW_UNPRIMED, "N'_da - (Ixz/Iz) L'_da"},
    {"N_dr", S_R, C_INPUT, I_DR, 0, ROW_UNPRIMED, "N'_dr - (Ixz/Iz) L'_dr"},
};

/* Nondimensional: per coefficient output, its five variables. */
enum { V_ALPHA, V_U, V_ALPHADOT, V_Q, V_DE, V_BETA, V_P, V_R, V_DA, V_DR };
static const int lon_vars[5] = {V_ALPHA, V_U, V_ALPHADOT, V_Q, V_DE};
static const int lat_vars[5] = {V_BETA, V_P, V_R, V_DA, V_DR};
static const char *const nondim_names[O_COUNT][5] = {
    {"CL_alpha", "CL_u", "CL_alphadot", "CL_q", "CL_de"},
    {"CD_alpha", "CD_u", "CD_alphadot", "CD_q", "CD_de"},
    {"Cm_alpha", "Cm_u", "Cm_alphadot", "Cm_q", "Cm_de"},
    {"CY_beta", "CY_p", "CY_r", "CY_da", "CY_dr"},
    {"Cl_beta", "Cl_p", "Cl_r", "Cl_da", "Cl_dr"},
    {"Cn_beta", "Cn_p", "Cn_r", "Cn_da", "Cn_dr"}};
static const char *const nondim_definitions[10] = {
    "u0 dC/dw - w0 dC/du",
    "u0 dC/du + v0 dC/dv + w0 dC/dw",
    "(2V/cbar) (u0 dC/dwdot - w0 dC/dudot)",
    "(2V/cbar) dC/dq",
    "dC/dde",
    "-(u0 v0/Vxz) dC/du + Vxz dC/dv - (w0 v0/Vxz) dC/dw, Vxz = sqrt(u0^2 + w0^2)",
    "(2V/b) dC/dp",
    "(2V/b) dC/dr",
    "dC/dda",
    "dC/ddr"};

_Static_assert(sizeof dimdefs / sizeof dimdefs[0] + O_COUNT * 5 <= FLIGHT_MAX_ITEMS,
               "the derivative table must fit its buffer");

typedef struct dctx {
    aerolin_flight *fl;
    const aerolin_linear *r; /* rotated linearisation */
    double V;
    double primed_det, fxd_pr, fxd_rp; /* p-r der() coupling */
    int have_unprimed;
    double ix, iz, ixz;                /* inertias of the report's axes */
} dctx;

/* Raw entry of the rotated blocks; 0 and a found flag. */
static int raw_entry(const dctx *c, int row_state, int colkind, int col, double *v)
{
    const aerolin_flight *fl = c->fl;
    int nx = fl->nx;
    if (row_state < 0)
        return 0;
    int j = colkind == C_INPUT ? fl->input[col] : fl->state[col];
    if (j < 0)
        return 0;
    const double *M = colkind == C_STATE ? c->r->fx : colkind == C_XDOT ? c->r->fxd : c->r->fu;
    *v = M[row_state + j * nx];
    return 1;
}

static int dim_value(const dctx *c, const dimdef *d, double *value)
{
    const aerolin_flight *fl = c->fl;
    double v;
    if (d->rowkind == ROW_PLAIN) {
        if (!raw_entry(c, fl->state[d->row], d->colkind, d->col, &v))
            return 0;
    } else {
        int ip = fl->state[S_P], ir = fl->state[S_R];
        double lp, nr;
        if (ip < 0 || ir < 0 || !raw_entry(c, ip, d->colkind, d->col, &lp) ||
            !raw_entry(c, ir, d->colkind, d->col, &nr))
            return 0;
        /* [1 -a; -b 1] [pdot; rdot] = [row p; row r]  ->  primed rows */
        double Lp = (lp + c->fxd_pr * nr) / c->primed_det;
        double Np = (c->fxd_rp * lp + nr) / c->primed_det;
        if (d->rowkind == ROW_PRIMED)
            v = d->row == S_P ? Lp : Np;
        else if (!c->have_unprimed)
            return 0;
        else
            v = d->row == S_P ? Lp - (c->ixz / c->ix) * Np : Np - (c->ixz / c->iz) * Lp;
    }
    *value = d->times_v ? c->V * v : v;
    return 1;
}

static int nondim_value(const dctx *c, int output, int var, double *value)
{
    const aerolin_flight *fl = c->fl;
    int o = fl->output[output];
    if (o < 0)
        return 0;
    int ny = fl->ny;
    const aerolin_linear *r = c->r;
    const int *st = fl->state;
    double u0 = st[S_U] >= 0 ? r->x[st[S_U]] : 0.0, v0 = st[S_V] >= 0 ? r->x[st[S_V]] : 0.0;
    double w0 = st[S_W] >= 0 ? r->x[st[S_W]] : 0.0;
#define YX(s) (r->yx[o + st[s] * ny])
#define YXD(s) (r->yxd[o + st[s] * ny])
    double cbar = fl->param[P_CBAR] >= 0 ? r->p[fl->param[P_CBAR]] : 0.0;
    double b = fl->param[P_B] >= 0 ? r->p[fl->param[P_B]] : 0.0;
    double V = c->V;
    switch (var) {
    case V_ALPHA:
        if (st[S_U] < 0 || st[S_W] < 0)
            return 0;
        *value = u0 * YX(S_W) - w0 * YX(S_U);
        return 1;
    case V_U:
        if (st[S_U] < 0 || st[S_W] < 0)
            return 0;
        *value = u0 * YX(S_U) + w0 * YX(S_W) + (st[S_V] >= 0 ? v0 * YX(S_V) : 0.0);
        return 1;
    case V_ALPHADOT:
        if (st[S_U] < 0 || st[S_W] < 0 || fl->param[P_CBAR] < 0 || cbar == 0.0)
            return 0;
        *value = (2.0 * V / cbar) * (u0 * YXD(S_W) - w0 * YXD(S_U));
        return 1;
    case V_Q:
        if (st[S_Q] < 0 || fl->param[P_CBAR] < 0 || cbar == 0.0)
            return 0;
        *value = (2.0 * V / cbar) * YX(S_Q);
        return 1;
    case V_BETA: {
        if (st[S_U] < 0 || st[S_W] < 0 || st[S_V] < 0)
            return 0;
        double vxz = hypot(u0, w0);
        if (vxz == 0.0)
            return 0;
        *value = -(u0 * v0 / vxz) * YX(S_U) + vxz * YX(S_V) - (w0 * v0 / vxz) * YX(S_W);
        return 1;
    }
    case V_P:
    case V_R: {
        int s = var == V_P ? S_P : S_R;
        if (st[s] < 0 || fl->param[P_B] < 0 || b == 0.0)
            return 0;
        *value = (2.0 * V / b) * YX(s);
        return 1;
    }
    default: {
        int in = var == V_DE ? I_DE : var == V_DA ? I_DA : I_DR;
        if (fl->input[in] < 0)
            return 0;
        *value = r->yu[o + fl->input[in] * ny];
        return 1;
    }
    }
#undef YX
#undef YXD
}

int aerolin_flight_derivatives(aerolin_flight *fl, const aerolin_linear *body, int axes,
                               aerolin_flight_derivs *out)
{
    if (!fl)
        return AEROLIN_ERR_ARGUMENT;
    if (!out)
        return fail(fl, AEROLIN_ERR_ARGUMENT, "derivatives: no result struct");
    int rc = check_linear(fl, body);
    if (rc != AEROLIN_OK)
        return rc;
    double angle = 0.0;
    if (axes == AEROLIN_AXES_STABILITY) {
        if ((rc = aerolin_axes_alpha0(fl, body, &angle)) != AEROLIN_OK)
            return rc;
    } else if (axes != AEROLIN_AXES_BODY) {
        return fail(fl, AEROLIN_ERR_ARGUMENT, "unknown axes %d", axes);
    }
    aerolin_linear rl;
    rotate_into(fl, body, angle, &fl->drv, &rl);

    dctx c = {.fl = fl, .r = &rl, .primed_det = 1.0};
    double vv = 0.0;
    for (int s = S_U; s <= S_W; s++)
        if (fl->state[s] >= 0)
            vv += rl.x[fl->state[s]] * rl.x[fl->state[s]];
    c.V = sqrt(vv);
    if (!(c.V > 0.0))
        return fail(fl, AEROLIN_ERR_VALUE,
                    "derivatives: the airspeed |(u, v, w)| is 0 at this point");
    int ip = fl->state[S_P], ir = fl->state[S_R], nx = fl->nx;
    if (ip >= 0 && ir >= 0) {
        c.fxd_pr = rl.fxd[ip + ir * nx];
        c.fxd_rp = rl.fxd[ir + ip * nx];
        c.primed_det = 1.0 - c.fxd_pr * c.fxd_rp;
        if (!(fabs(c.primed_det) > 1e-12))
            return fail(fl, AEROLIN_ERR_VALUE,
                        "derivatives: the der(p)/der(r) coupling of the p and r equations is "
                        "singular (1 - fxd[p][r] fxd[r][p] = %g)",
                        c.primed_det);
    }
    if (fl->param[P_IX] >= 0 && fl->param[P_IZ] >= 0 && fl->param[P_IXZ] >= 0) {
        double Ix = rl.p[fl->param[P_IX]], Iz = rl.p[fl->param[P_IZ]];
        double Ixz = rl.p[fl->param[P_IXZ]];
        double ca = cos(angle), sa = sin(angle), s2 = sin(2.0 * angle), c2 = cos(2.0 * angle);
        c.ix = Ix * ca * ca + Iz * sa * sa - Ixz * s2;
        c.iz = Ix * sa * sa + Iz * ca * ca + Ixz * s2;
        c.ixz = 0.5 * (Ix - Iz) * s2 + Ixz * c2;
        if (!(c.ix > 0.0) || !(c.iz > 0.0))
            return fail(fl, AEROLIN_ERR_VALUE,
                        "derivatives: inertias Ix = %g, Iz = %g (in %s axes) must be positive",
                        c.ix, c.iz, aerolin_axes_name(axes));
        c.have_unprimed = 1;
    }

    aerolin_flight_derivative *items = fl->items[axes];
    int n = 0;
    for (size_t k = 0; k < sizeof dimdefs / sizeof dimdefs[0]; k++) {
        double v;
        if (!dim_value(&c, &dimdefs[k], &v))
            continue;
        int kind = dimdefs[k].rowkind == ROW_PRIMED     ? AEROLIN_DERIV_PRIMED
                   : dimdefs[k].rowkind == ROW_UNPRIMED ? AEROLIN_DERIV_UNPRIMED
                                                        : AEROLIN_DERIV_DIMENSIONAL;
        items[n++] = (aerolin_flight_derivative){dimdefs[k].name, v, kind,
                                                     dimdefs[k].definition};
    }
    for (int o = 0; o < O_COUNT; o++)
        for (int k = 0; k < 5; k++) {
            int var = o < O_CY ? lon_vars[k] : lat_vars[k];
            double v;
            if (!nondim_value(&c, o, var, &v))
                continue;
            items[n++] = (aerolin_flight_derivative){
                nondim_names[o][k], v, AEROLIN_DERIV_NONDIMENSIONAL, nondim_definitions[var]};
        }
    for (int k = 0; k < n; k++)
        if (!isfinite(items[k].value))
            return fail(fl, AEROLIN_NONFINITE, "derivative %s is %s", items[k].name,
                        isnan(items[k].value) ? "NaN" : "Inf");
    *out = (aerolin_flight_derivs){.axes = axes, .alpha0 = angle, .V = c.V, .n = n,
                                   .items = items};
    return AEROLIN_OK;
}

int aerolin_flight_derivative_get(const aerolin_flight_derivs *d, const char *name, double *value)
{
    if (!d || !name)
        return AEROLIN_ERR_ARGUMENT;
    for (int k = 0; k < d->n; k++)
        if (strcmp(d->items[k].name, name) == 0) {
            if (value)
                *value = d->items[k].value;
            return AEROLIN_OK;
        }
    return AEROLIN_ERR_UNKNOWN;
}

static int derivs_ok(const aerolin_flight_derivs *d, FILE *out)
{
    if (!d || !out || d->n < 0 || (d->n > 0 && !d->items))
        return AEROLIN_ERR_ARGUMENT;
    for (int k = 0; k < d->n; k++)
        if (!isfinite(d->items[k].value))
            return AEROLIN_NONFINITE;
    return AEROLIN_OK;
}

int aerolin_print_flight_derivatives_text(const aerolin_flight_derivs *d, FILE *out)
{
    int rc = derivs_ok(d, out);
    if (rc != AEROLIN_OK)
        return rc;
    static const char *const kinds[] = {"dimensional", "primed", "unprimed", "nondimensional"};
    fprintf(out, "Derivatives in %s axes (alpha0 = %.6g deg, V = %.6g)\n",
            aerolin_axes_name(d->axes) ? aerolin_axes_name(d->axes) : "?",
            d->alpha0 * (180.0 / 3.14159265358979323846), d->V);
    int last = -1;
    for (int k = 0; k < d->n; k++) {
        const aerolin_flight_derivative *it = &d->items[k];
        if (it->kind != last && it->kind >= 0 && it->kind < 4)
            fprintf(out, "  %s:\n", kinds[it->kind]);
        last = it->kind;
        /* no "-0" in a table meant for people */
        fprintf(out, "    %-12s %15.6g   %s\n", it->name, it->value == 0.0 ? 0.0 : it->value,
                it->definition);
    }
    return ferror(out) ? AEROLIN_ERR_IO : AEROLIN_OK;
}

int aerolin_print_flight_derivatives_json(const aerolin_flight_derivs *d, FILE *out)
{
    int rc = derivs_ok(d, out);
    if (rc != AEROLIN_OK)
        return rc;
    fputc('{', out);
    for (int k = 0; k < d->n; k++)
        fprintf(out, "%s\"%s\": %.17g", k ? ", " : "", d->items[k].name, d->items[k].value);
    fputc('}', out);
    return ferror(out) ? AEROLIN_ERR_IO : AEROLIN_OK;
}

/* ---- subsystems ---------------------------------------------------------------- */

int aerolin_flight_subsystem(aerolin_flight *fl, const aerolin_linear *lin, int which,
                             aerolin_statespace *out)
{
    if (!fl)
        return AEROLIN_ERR_ARGUMENT;
    if (!out)
        return fail(fl, AEROLIN_ERR_ARGUMENT, "subsystem: no result struct");
    if (which < 0 || which >= SUB_SLOTS)
        return fail(fl, AEROLIN_ERR_ARGUMENT, "unknown subsystem %d", which);
    int rc = check_linear(fl, lin);
    if (rc != AEROLIN_OK)
        return rc;
    static const int lon[4] = {S_U, S_W, S_Q, S_THETA}, lat[4] = {S_V, S_P, S_R, S_PHI};
    subslot *s = &fl->sub[which];
    int n;
    if (which == AEROLIN_SUB_FULL) {
        n = fl->nx;
        for (int i = 0; i < n; i++)
            s->states[i] = i;
    } else {
        const int *roles = which == AEROLIN_SUB_LONGITUDINAL ? lon : lat;
        n = 4;
        for (int i = 0; i < 4; i++) {
            s->states[i] = fl->state[roles[i]];
            if (s->states[i] < 0)
                return fail(fl, AEROLIN_ERR_UNKNOWN,
                            "the %s subsystem needs a state named %s (model %s has none)",
                            aerolin_subsystem_name(which), state_role_names[roles[i]],
                            fl->m->name);
        }
    }
    int nx = fl->nx, nu = fl->nu;
    for (int i = 0; i < n; i++) {
        s->names[i] = fl->m->state_names[s->states[i]];
        for (int j = 0; j < n; j++)
            s->A[i + j * n] = lin->A[s->states[i] + s->states[j] * nx];
        for (int j = 0; j < nu; j++)
            s->B[i + j * n] = lin->B[s->states[i] + j * nx];
    }
    for (int j = 0; j < nu; j++)
        s->inputs[j] = fl->m->input_names[j];
    double vv = 0.0;
    for (int r = S_U; r <= S_W; r++)
        if (fl->state[r] >= 0)
            vv += lin->x[fl->state[r]] * lin->x[fl->state[r]];
    *out = (aerolin_statespace){.which = which, .n = n, .nu = nu, .state_names = s->names,
                                .input_names = nu ? s->inputs : NULL, .states = s->states,
                                .A = s->A, .B = nu ? s->B : NULL, .V0 = sqrt(vv)};
    return AEROLIN_OK;
}

int aerolin_flight_modes(aerolin_flight *fl, const aerolin_linear *lin, int which,
                         aerolin_mode_set *out)
{
    if (!fl)
        return AEROLIN_ERR_ARGUMENT;
    aerolin_statespace ss;
    int rc = aerolin_flight_subsystem(fl, lin, which, &ss);
    if (rc != AEROLIN_OK)
        return rc;
    rc = aerolin_modal_compute(fl->modal, &ss, out);
    if (rc != AEROLIN_OK)
        return fail(fl, rc, "%s", aerolin_modal_message(fl->modal));
    return AEROLIN_OK;
}
