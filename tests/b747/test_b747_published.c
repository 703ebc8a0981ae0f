/* test_b747_published.c - the generated Boeing 747 (FC2) Jacobian against the body-axis dimensional derivatives NASA CR-2144 prints. */
/*
 * Uses only the model descriptor (aerolin_model.h ABI): finds the operating point "reference",
 * makes xd consistent (xd = f(x, xd, u, p), the model is implicit through alpha-dot), calls jac
 * and reads each derivative by its name from the descriptor's list. The expected values are
 * CR-2144 Section IX, flight condition 2 (power approach), Table IX-4 (longitudinal, BODY axes)
 * and Table IX-8 (lateral, body axes, primed), carried here with their table; if the path of
 * tests/data's copy of the reference file is given as argv[1], every carried value is also
 * checked against that file (by group and name), so a transcription slip in this source cannot
 * go unnoticed.
 *
 * How the model's entries relate to the printed quantities (all at alpha0 = 5.7 deg, body axes):
 * - CR-2144's dimensional derivatives are per unit mass or inertia, X_u = (1/m) dX/du, which is
 *   what the model's der(u) row holds for the aerodynamic partials; the model's rows also carry
 *   the kinematic and gravity terms of the body-axis equations. Z_q is printed as the
 *   aerodynamic part only, while der(w) = Fz/m + q u + ..., so der(w)/dq = Z_q + u0: the test
 *   compares der(w)/dq - u0. (X_u, X_w, Z_u, Z_w, M_*: no kinematic term enters at v = p = q =
 *   r = 0, so the entries compare as they are.)
 * - The lateral derivatives are printed primed (Ixz-coupled); the model solves Euler's equations
 *   for pdot and rdot, so its der(p), der(r) rows are the primed ones directly.
 * - Sideslip derivatives are per radian of beta; beta ~ v/V, so L'_beta = V d(pdot)/dv,
 *   N'_beta = V d(rdot)/dv, Y_beta = V Y_v; Y*_dr = Y_dr/V.
 * - Z_wdot: CR-2144 prints CL_alphadot = -6.7 and Z_wdot = +0.0338 (consistent with each other);
 *   other texts use +6.7 and -0.034. The model keeps the printed -6.7 (see models/b747_fc2.aero);
 *   as issue 3 asks, the magnitude |Z_wdot| is compared.
 * - M_u is not checked: the printed 1.81e-4 does not follow from Table IX-2 (the nondimensional
 *   data give 2.96e-4, shared reference README), a known inconsistency in the source. Its value
 *   is printed for information only.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "b747_fc2.h"

/* How a published number relates to the model's body-axis derivative at the reference. */
typedef enum scaling {
    AS_IS = 0,       /* the same quantity */
    TIMES_V = 1,     /* published per radian of sideslip: d/dbeta = V d/dv (beta ~ v/V) */
    OVER_V = 2,      /* published Y* = Y/V (a rate of sideslip per radian) */
    MAGNITUDE = 3,   /* compared in magnitude (sign convention-dependent in the sources) */
    MINUS_U0 = 4     /* published aerodynamic part; the model entry adds the kinematic + u0 */
} scaling;

typedef struct published {
    const char *tsv_group; /* row group in cr2144_b747_fc2_power_approach.tsv (NULL: not a row) */
    const char *tsv_name;  /* row name in it */
    const char *deriv;     /* the model's named derivative */
    double value;          /* as printed */
    scaling scale;
    const char *source;    /* where the report prints it */
} published;

#define LON "dimensional_longitudinal"
#define LAT "dimensional_lateral"

/* CR-2144 Table IX-4 column 2 (body axes) and Table IX-8 column 2 (body axes, primed); copied from
 * tests/data/cr2144_b747_fc2_power_approach.tsv. */
static const published derivatives[] = {
    {LON, "X_u", "X_u", -0.0108, AS_IS, "CR-2144 Table IX-4"},
    {LON, "Z_u", "Z_u", -0.15, AS_IS, "CR-2144 Table IX-4"},
    {LON, "X_w", "X_w", 0.106, AS_IS, "CR-2144 Table IX-4"},
    {LON, "Z_w", "Z_w", -0.613, AS_IS, "CR-2144 Table IX-4"},
    {LON, "M_w", "M_w", -0.00193, AS_IS, "CR-2144 Table IX-4"},
    {LON, "Z_wdot", "Z_wdot", 0.0338, MAGNITUDE, "CR-2144 Table IX-4 (|Z_wdot|)"},
    {LON, "Z_q", "Z_q", -7.58, MINUS_U0, "CR-2144 Table IX-4 (aero part: der(w)/dq - u0)"},
    {LON, "M_wdot", "M_wdot", -0.00024, AS_IS, "CR-2144 Table IX-4"},
    {LON, "M_q", "M_q", -0.437, AS_IS, "CR-2144 Table IX-4"},
    {LON, "X_de", "X_de", 0.971, AS_IS, "CR-2144 Table IX-4"},
    {LON, "Z_de", "Z_de", -9.73, AS_IS, "CR-2144 Table IX-4"},
    {LON, "M_de", "M_de", -0.574, AS_IS, "CR-2144 Table IX-4"},
    {LAT, "Y_v", "Y_v", -0.0997, AS_IS, "CR-2144 Table IX-8"},
    {LAT, "Y_beta", "Y_v", -27.8, TIMES_V, "CR-2144 Table IX-8"},
    {LAT, "L'_beta", "L_v", -1.63, TIMES_V, "CR-2144 Table IX-8"},
    {LAT, "N'_beta", "N_v", 0.247, TIMES_V, "CR-2144 Table IX-8"},
    {LAT, "L'_p", "L_p", -1.1, AS_IS, "CR-2144 Table IX-8"},
    {LAT, "N'_p", "N_p", -0.125, AS_IS, "CR-2144 Table IX-8"},
    {LAT, "L'_r", "L_r", 0.198, AS_IS, "CR-2144 Table IX-8"},
    {LAT, "N'_r", "N_r", -0.229, AS_IS, "CR-2144 Table IX-8"},
    {LAT, "L'_da", "L_da", 0.318, AS_IS, "CR-2144 Table IX-8"},
    {LAT, "N'_da", "N_da", 0.03, AS_IS, "CR-2144 Table IX-8"},
    {LAT, "Y*_dr", "Y_dr", 0.0182, OVER_V, "CR-2144 Table IX-8"},
    {LAT, "L'_dr", "L_dr", 0.11, AS_IS, "CR-2144 Table IX-8"},
    {LAT, "N'_dr", "N_dr", -0.233, AS_IS, "CR-2144 Table IX-8"},
};
/* Issue 3, section 5: body-axis dimensional derivatives within 2 %. */
#define REL_TOL 0.02

/* Printed but not checked (see the header): shown for information. */
static const published unchecked[] = {
    {LON, "M_u", "M_u", 0.000181, AS_IS, "CR-2144 Table IX-4 (inconsistent with Table IX-2)"},
};
/* M_u recomputed from Table IX-2 (shared reference README: 2.96e-4), for the information line. */
#define M_U_RECOMPUTED 2.96e-4

/* Report rows that must match the constants this test uses itself. */
static const published constants[] = {
    {"flight_condition", "VT", NULL, 278.0, AS_IS, "CR-2144 Table IX-3"},
    {"flight_condition", "alpha_trim", NULL, 5.7, AS_IS, "CR-2144 Table IX-3"},
    {"flight_condition", "qbar", NULL, 92.2, AS_IS, "CR-2144 Table IX-3"},
    {"flight_condition", "rho_derived", NULL, 0.002386, AS_IS, "2 qbar/VT^2"},
    {"nondim_longitudinal", "CL", NULL, 1.11, AS_IS, "CR-2144 Table IX-2"},
    {"nondim_longitudinal", "CD", NULL, 0.102, AS_IS, "CR-2144 Table IX-2"},
    {"geometry", "S", NULL, 5500.0, AS_IS, "CR-2144 Table IX-3"},
    {"mass", "W", NULL, 564032.0, AS_IS, "CR-2144 Table IX-3"},
    {"flight_condition", "Mach", NULL, 0.249, AS_IS, "CR-2144 Table IX-3"},
    {"geometry", "cbar", NULL, 27.31, AS_IS, "CR-2144 Table IX-3"},
    {"nondim_longitudinal", "CL_M", NULL, -0.81, AS_IS, "CR-2144 Table IX-2"},
    {"nondim_longitudinal", "CL_alphadot", NULL, -6.7, AS_IS, "CR-2144 Table IX-2"},
};
#define PUB_VT 278.0
#define PUB_ALPHA_DEG 5.7
#define PUB_QBAR 92.2
#define PUB_RHO 0.002386
#define PUB_CL 1.11
#define PUB_CD 0.102
#define PUB_S 5500.0
#define PUB_W 564032.0
#define PUB_MACH 0.249
#define PUB_CBAR 27.31
#define PUB_CL_M -0.81
#define PUB_CL_ALPHADOT -6.7
#define STD_G 32.174
/* Sea-level speed of sound, U.S. Standard Atmosphere 1976 (not printed in CR-2144; the model's
 * a_sound): 278/1116.45 is 0.249003, a Mach deviation of 3e-6 at the reference. */
#define STD_A_SOUND 1116.45
#define PI 3.14159265358979323846

static int npassed, nfailed;

static void record(int ok) {
    if (ok)
        npassed++;
    else
        nfailed++;
}

static int find_index(const char *const *names, int n, const char *name) {
    for (int i = 0; i < n; i++)
        if (strcmp(names[i], name) == 0)
            return i;
    return -1;
}

/* The state whose equation a name's leading letter denotes (X -> u ... N -> r, else itself). */
static int equation_state(const aerolin_model *mdl, const char *eq) {
    static const char *const letters[][2] = {{"X", "u"}, {"Y", "v"}, {"Z", "w"},
                                             {"L", "p"}, {"M", "q"}, {"N", "r"}};
    for (size_t k = 0; k < sizeof letters / sizeof letters[0]; k++)
        if (strcmp(eq, letters[k][0]) == 0)
            return find_index(mdl->state_names, mdl->nx, letters[k][1]);
    return find_index(mdl->state_names, mdl->nx, eq);
}

/* Where a named derivative lives by the naming rule of docs/model-format.md; used only for
 * entries the descriptor does not list (structurally zero ones may be left out). */
static int locate_by_rule(const aerolin_model *mdl, const char *name, int *block, int *row,
                          int *col) {
    char buf[64];
    if (strlen(name) >= sizeof buf)
        return -1;
    strcpy(buf, name);
    char *sep = strchr(buf, '_');
    if (!sep)
        return -1;
    *sep = '\0';
    const char *var = sep + 1;
    *row = equation_state(mdl, buf);
    if (*row < 0)
        return -1;
    size_t len = strlen(var);
    if ((*col = find_index(mdl->state_names, mdl->nx, var)) >= 0) {
        *block = AEROLIN_BLOCK_FX;
        return 0;
    }
    if ((*col = find_index(mdl->input_names, mdl->nu, var)) >= 0) {
        *block = AEROLIN_BLOCK_FU;
        return 0;
    }
    if (len > 3 && strcmp(var + len - 3, "dot") == 0) {
        char state[64];
        memcpy(state, var, len - 3);
        state[len - 3] = '\0';
        if ((*col = find_index(mdl->state_names, mdl->nx, state)) >= 0) {
            *block = AEROLIN_BLOCK_FXD;
            return 0;
        }
    }
    return -1;
}

typedef struct jacobian {
    int nx;
    const double *fx, *fxd, *fu;
} jacobian;

static double entry(const jacobian *j, int block, int row, int col) {
    const double *m = block == AEROLIN_BLOCK_FX ? j->fx : block == AEROLIN_BLOCK_FXD ? j->fxd : j->fu;
    return m[row + col * j->nx];
}

/* Reads a derivative by name from the descriptor's list; a name it does not list is accepted
 * only when allow_unlisted (then read where the naming rule puts it). Returns 0 on success. */
static int named_value(const aerolin_model *mdl, const jacobian *j, const char *name,
                       int allow_unlisted, double *value, int *listed) {
    for (int k = 0; k < mdl->nderiv; k++) {
        const aerolin_derivative *d = &mdl->derivatives[k];
        if (strcmp(d->name, name) != 0)
            continue;
        int ncols = d->block == AEROLIN_BLOCK_FU ? mdl->nu : mdl->nx;
        if (d->block < AEROLIN_BLOCK_FX || d->block > AEROLIN_BLOCK_FU || d->row < 0 ||
            d->row >= mdl->nx || d->col < 0 || d->col >= ncols) {
            fprintf(stderr, "descriptor entry %s has an invalid block/row/col (%d, %d, %d)\n",
                    name, d->block, d->row, d->col);
            return -1;
        }
        *value = entry(j, d->block, d->row, d->col);
        *listed = 1;
        return 0;
    }
    *listed = 0;
    int block, row, col;
    if (!allow_unlisted || locate_by_rule(mdl, name, &block, &row, &col) != 0)
        return -1;
    *value = entry(j, block, row, col);
    return 0;
}

/* Checks every carried value against the TSV file: the row with the same group (column 1) and
 * name (column 2) must hold the same value (column 3). The group matters: some names (Z_wdot,
 * M_q, W, Ix, ...) also appear in the file's secondary or conflicting groups. */
static void check_against_tsv(const char *path, const published *rows, size_t n) {
    FILE *fp = fopen(path, "r");
    if (!fp) {
        fprintf(stderr, "cannot open %s\n", path);
        record(0);
        return;
    }
    int *found = calloc(n, sizeof *found);
    if (!found) {
        fclose(fp);
        fprintf(stderr, "out of memory\n");
        record(0);
        return;
    }
    char line[4096];
    while (fgets(line, sizeof line, fp)) {
        if (line[0] == '#')
            continue;
        char *group = strtok(line, "\t\n");
        char *name = strtok(NULL, "\t\n");
        char *value = strtok(NULL, "\t\n");
        if (!group || !name || !value)
            continue;
        for (size_t i = 0; i < n; i++) {
            if (strcmp(rows[i].tsv_group, group) != 0 || strcmp(rows[i].tsv_name, name) != 0)
                continue;
            char *end;
            double v = strtod(value, &end);
            int ok = end != value && fabs(v - rows[i].value) <= 1e-12 * fabs(rows[i].value);
            if (!ok)
                printf("TSV MISMATCH %s/%s carried %.10g, file has '%s'\n", group, name,
                       rows[i].value, value);
            found[i] = ok && found[i] == 0 ? 1 : -1; /* a second row of the same key is wrong too */
        }
    }
    fclose(fp);
    int bad = 0;
    for (size_t i = 0; i < n; i++) {
        if (found[i] == 0)
            printf("TSV MISSING  %s/%s (no such row in %s)\n", rows[i].tsv_group,
                   rows[i].tsv_name, path);
        bad += found[i] != 1;
    }
    free(found);
    printf("carried values against %s: %zu rows, %d wrong or missing\n", path, n, bad);
    record(bad == 0);
}

static int all_finite(const double *v, int n) {
    for (int i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

/* One pass/fail line of a value computed by hand. */
static void check_close(const char *what, double ours, double expect, double rel_tol) {
    int ok = fabs(ours - expect) <= rel_tol * fabs(expect) ||
             (expect == 0 && fabs(ours) <= rel_tol);
    printf("reference: %-44s %14.8g  expect %14.8g%s\n", what, ours, expect, ok ? "" : "  FAIL");
    record(ok);
}

int main(int argc, char **argv) {
    const aerolin_model *mdl = &b747_fc2_model;
    if (mdl->abi_version != AEROLIN_ABI_VERSION) {
        fprintf(stderr, "model ABI %d, test built for %d\n", mdl->abi_version, AEROLIN_ABI_VERSION);
        return 1;
    }
    printf("model %s (%s), %s, model file %s\n", mdl->name, mdl->description, mdl->generator,
           mdl->model_file);

    if (argc > 1) {
        check_against_tsv(argv[1], derivatives, sizeof derivatives / sizeof derivatives[0]);
        check_against_tsv(argv[1], unchecked, sizeof unchecked / sizeof unchecked[0]);
        check_against_tsv(argv[1], constants, sizeof constants / sizeof constants[0]);
    }

    const aerolin_point *ref = NULL;
    for (int k = 0; k < mdl->npoints; k++)
        if (strcmp(mdl->points[k].name, "reference") == 0)
            ref = &mdl->points[k];
    if (!ref) {
        fprintf(stderr, "the model has no operating point 'reference'\n");
        return 1;
    }

    int nx = mdl->nx, nu = mdl->nu, np = mdl->np;
    double *buf = calloc((size_t)(3 * nx + nu + np + 2 * nx * nx + nx * nu), sizeof *buf);
    if (!buf) {
        fprintf(stderr, "out of memory\n");
        return 1;
    }
    double *x = buf, *xd = x + nx, *fval = xd + nx, *u = fval + nx;
    double *p = u + nu, *fx = p + np, *fxd = fx + nx * nx, *fu = fxd + nx * nx;
    memcpy(p, mdl->param_defaults, (size_t)np * sizeof *p);
    for (int k = 0; k < ref->nvalues; k++) {
        const aerolin_point_value *pv = &ref->values[k];
        double *dst = pv->kind == 0 ? x : pv->kind == 1 ? u : p;
        int n = pv->kind == 0 ? nx : pv->kind == 1 ? nu : np;
        if (pv->kind < 0 || pv->kind > 2 || pv->index < 0 || pv->index >= n) {
            fprintf(stderr, "point 'reference' has an invalid value (kind %d, index %d)\n",
                    pv->kind, pv->index);
            free(buf);
            return 1;
        }
        dst[pv->index] = pv->value;
    }

    /* xd = f(x, xd, u, p): the implicit terms (alpha-dot, |Z_wdot| ~ 0.03) are weak, so plain
     * iteration converges in a few steps. */
    int converged = 0;
    for (int it = 0; it < 100 && !converged; it++) {
        if (mdl->f(x, xd, u, p, fval) != 0 || !all_finite(fval, nx)) {
            fprintf(stderr, "f failed or returned a non-finite value at the reference point\n");
            free(buf);
            return 1;
        }
        double change = 0, size = 0;
        for (int i = 0; i < nx; i++) {
            change = fmax(change, fabs(fval[i] - xd[i]));
            size = fmax(size, fabs(fval[i]));
        }
        memcpy(xd, fval, (size_t)nx * sizeof *xd);
        converged = change <= 1e-14 * (1 + size);
    }
    if (!converged) {
        fprintf(stderr, "xd = f(x, xd, u, p) did not converge at the reference point\n");
        free(buf);
        return 1;
    }
    if (mdl->jac(x, xd, u, p, fx, fxd, fu) != 0 || !all_finite(fx, nx * nx) ||
        !all_finite(fxd, nx * nx) || !all_finite(fu, nx * nu)) {
        fprintf(stderr, "jac failed or returned a non-finite value at the reference point\n");
        free(buf);
        return 1;
    }
    jacobian jac = {nx, fx, fxd, fu};

    int iu = find_index(mdl->state_names, nx, "u"), iv = find_index(mdl->state_names, nx, "v");
    int iw = find_index(mdl->state_names, nx, "w"), ith = find_index(mdl->state_names, nx, "theta");
    if (iu < 0 || iv < 0 || iw < 0 || ith < 0) {
        fprintf(stderr, "the model has no states u, v, w, theta\n");
        free(buf);
        return 1;
    }

    /* The reference point by hand: V = 278 ft/s at alpha = theta = 5.7 deg (level flight). The
     * point's thrust balances the body-x components of drag, lift (CL = 1.11) and weight, and the
     * printed CL leaves a small normal-force residual
     *   wdot0 = g cos(a0) - h (CD sin(a0) + CL cos(a0)),   h = qbar S/m, m = W/g.
     * At a consistent xd that residual is an alpha-dot, ad = (cos(a0) wdot - sin(a0) udot)/V,
     * which adds k ad to CL (k = CL_alphadot cbar/2V), as does the tiny Mach deviation
     * (e = CL_M (V/a - M0)). With c = h k, the two translational equations are linear in ad:
     *   udot = (h e + c ad) sin(a0),  wdot = wdot0 - (h e + c ad) cos(a0),
     *   so ad = (cos(a0) wdot0 - h e)/(V + c).
     * The printed qbar = 92.2 follows from rho and VT. */
    double V = sqrt(x[iu] * x[iu] + x[iv] * x[iv] + x[iw] * x[iw]);
    double alpha0 = PUB_ALPHA_DEG * PI / 180;
    double qbar = 0.5 * PUB_RHO * PUB_VT * PUB_VT;
    double h = qbar * PUB_S / (PUB_W / STD_G);
    double wdot0 = STD_G * cos(alpha0) - h * (PUB_CD * sin(alpha0) + PUB_CL * cos(alpha0));
    double e = PUB_CL_M * (PUB_VT / STD_A_SOUND - PUB_MACH);
    double c = h * PUB_CL_ALPHADOT * PUB_CBAR / (2 * PUB_VT);
    double alphadot_hand = (cos(alpha0) * wdot0 - h * e) / (PUB_VT + c);
    double udot_hand = (h * e + c * alphadot_hand) * sin(alpha0);
    double wdot_hand = wdot0 - (h * e + c * alphadot_hand) * cos(alpha0);
    check_close("V (ft/s)", V, PUB_VT, 1e-12);
    check_close("alpha = atan2(w, u) (deg)", atan2(x[iw], x[iu]) * 180 / PI, PUB_ALPHA_DEG,
                1e-12);
    check_close("theta (deg)", x[ith] * 180 / PI, PUB_ALPHA_DEG, 1e-12);
    check_close("qbar = rho VT^2/2 (lbf/ft^2, printed 92.2)", qbar, PUB_QBAR, 5e-4);
    check_close("udot (ft/s^2), by hand (alpha-dot lift)", xd[iu], udot_hand, 1e-9);
    check_close("wdot (ft/s^2), by hand from CL, CD, W", xd[iw], wdot_hand, 1e-9);

    printf("%-10s %-8s %14s %14s %10s  %s\n", "report", "model", "ours", "published", "rel.err",
           "source");
    for (size_t i = 0; i < sizeof derivatives / sizeof derivatives[0]; i++) {
        const published *d = &derivatives[i];
        double raw;
        int listed;
        if (named_value(mdl, &jac, d->deriv, 0, &raw, &listed) != 0) {
            printf("%-10s %-8s  not in the descriptor's derivative list  FAIL\n", d->tsv_name,
                   d->deriv);
            record(0);
            continue;
        }
        double ours = raw, published_value = d->value;
        switch (d->scale) {
        case TIMES_V: ours = raw * V; break;
        case OVER_V: ours = raw / V; break;
        case MAGNITUDE:
            ours = fabs(raw);
            published_value = fabs(d->value);
            break;
        case MINUS_U0: ours = raw - x[iu]; break;
        case AS_IS: break;
        }
        double rel = (ours - published_value) / published_value;
        int ok = fabs(rel) <= REL_TOL;
        printf("%-10s %-8s %14.6g %14.6g %9.3f%%  %s%s\n", d->tsv_name, d->deriv, ours,
               published_value, 100 * rel, d->source, ok ? "" : "  FAIL");
        record(ok);
        if (d->scale == MAGNITUDE)
            printf("%-10s %-8s %14.6g %14.6g %10s  signed values, not checked (sign is "
                   "convention-dependent)\n", "", "", raw, d->value, "");
    }

    for (size_t i = 0; i < sizeof unchecked / sizeof unchecked[0]; i++) {
        const published *d = &unchecked[i];
        double ours;
        int listed;
        if (named_value(mdl, &jac, d->deriv, 0, &ours, &listed) != 0) {
            printf("%-10s %-8s  not in the descriptor's derivative list  FAIL\n", d->tsv_name,
                   d->deriv);
            record(0);
            continue;
        }
        printf("%-10s %-8s %14.6g %14.6g %10s  %s; not checked (Table IX-2 gives %.3g)\n",
               d->tsv_name, d->deriv, ours, d->value, "-", d->source, M_U_RECOMPUTED);
    }

    /* Kinematic terms of the body-axis equations, by hand: vdot has + p w - r u, and CR-2144
     * tabulates no Cy_p, Cy_r (0), so Y_p = w0 and Y_r = -u0 exactly; Cy_da = 0 gives Y_da = 0. */
    struct {
        const char *name;
        double expect;
    } kinematic[] = {{"Y_p", x[iw]}, {"Y_r", -x[iu]}, {"Y_da", 0.0}};
    for (size_t i = 0; i < sizeof kinematic / sizeof kinematic[0]; i++) {
        double ours;
        int listed;
        if (named_value(mdl, &jac, kinematic[i].name, 1, &ours, &listed) != 0) {
            printf("%-8s cannot be located in the model\n", kinematic[i].name);
            record(0);
            continue;
        }
        int ok = fabs(ours - kinematic[i].expect) <= 1e-12 * (1 + fabs(kinematic[i].expect));
        printf("%-10s %-8s %14.6g %14.6g %10s  kinematics (u0 = %g, w0 = %g)%s%s\n", "-",
               kinematic[i].name, ours, kinematic[i].expect, "abs", x[iu], x[iw],
               listed ? "" : " (structurally zero)", ok ? "" : "  FAIL");
        record(ok);
    }

    free(buf);
    printf("%d passed, %d failed\n", npassed, nfailed);
    return nfailed == 0 ? 0 : 1;
}
