/* flight_derivs.c - the named dimensional, primed/unprimed and nondimensional flight derivatives of a linearisation. */
#include "flight_internal.h"

#include <math.h>
#include <string.h>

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
        return rt_flight_fail(fl, AEROLIN_ERR_ARGUMENT, "derivatives: no result struct");
    int rc = rt_flight_check_linear(fl, body);
    if (rc != AEROLIN_OK)
        return rc;
    double angle = 0.0;
    if (axes == AEROLIN_AXES_STABILITY) {
        if ((rc = aerolin_axes_alpha0(fl, body, &angle)) != AEROLIN_OK)
            return rc;
    } else if (axes != AEROLIN_AXES_BODY) {
        return rt_flight_fail(fl, AEROLIN_ERR_ARGUMENT, "unknown axes %d", axes);
    }
    aerolin_linear rl = *body; /* body axes: read in place (the rotation would copy it) */
    if (angle != 0.0)
        rt_flight_rotate_into(fl, body, angle, &fl->drv, &rl);

    dctx c = {.fl = fl, .r = &rl, .primed_det = 1.0};
    double vv = 0.0;
    for (int s = S_U; s <= S_W; s++)
        if (fl->state[s] >= 0)
            vv += rl.x[fl->state[s]] * rl.x[fl->state[s]];
    c.V = sqrt(vv);
    if (!(c.V > 0.0))
        return rt_flight_fail(fl, AEROLIN_ERR_VALUE,
                              "derivatives: the airspeed |(u, v, w)| is 0 at this point");
    int ip = fl->state[S_P], ir = fl->state[S_R], nx = fl->nx;
    if (ip >= 0 && ir >= 0) {
        c.fxd_pr = rl.fxd[ip + ir * nx];
        c.fxd_rp = rl.fxd[ir + ip * nx];
        c.primed_det = 1.0 - c.fxd_pr * c.fxd_rp;
        if (!(fabs(c.primed_det) > 1e-12))
            return rt_flight_fail(fl, AEROLIN_ERR_VALUE,
                                  "derivatives: the der(p)/der(r) coupling of the p and r "
                                  "equations is singular (1 - fxd[p][r] fxd[r][p] = %g)",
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
            return rt_flight_fail(fl, AEROLIN_ERR_VALUE,
                                  "derivatives: inertias Ix = %g, Iz = %g (in %s axes) must be "
                                  "positive",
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
            return rt_flight_fail(fl, AEROLIN_NONFINITE, "derivative %s is %s", items[k].name,
                                  isnan(items[k].value) ? "NaN" : "Inf");
    *out = (aerolin_flight_derivs){.axes = axes, .alpha0 = angle, .V = c.V, .n = n,
                                   .items = items};
    return AEROLIN_OK;
}

int aerolin_flight_derivative_key(const char *name, char *buf, size_t size)
{
    if (!name || !buf || size == 0)
        return AEROLIN_ERR_ARGUMENT;
    size_t i = 0;
    for (; name[i] && i + 1 < size; i++)
        buf[i] = name[i] == '\'' ? 'p' : name[i];
    buf[i] = '\0';
    return name[i] ? AEROLIN_ERR_VALUE : AEROLIN_OK;
}

/* name is the entry's name or its JSON key ("L'_p" or "Lp_p"). */
static int names_entry(const char *entry, const char *name)
{
    for (; *entry && *name; entry++, name++)
        if (*entry != *name && !(*entry == '\'' && *name == 'p'))
            return 0;
    return *entry == *name;
}

int aerolin_flight_derivative_get(const aerolin_flight_derivs *d, const char *name, double *value)
{
    if (!d || !name)
        return AEROLIN_ERR_ARGUMENT;
    for (int k = 0; k < d->n; k++)
        if (names_entry(d->items[k].name, name)) {
            if (value)
                *value = d->items[k].value;
            return AEROLIN_OK;
        }
    return AEROLIN_ERR_UNKNOWN;
}
