/* test_navion_published.c - the generated Navion Jacobian against the dimensional derivatives NASA CR-96008 prints. */
/*
 * Uses only the model descriptor (aerolin_model.h ABI): finds the operating point "reference",
 * makes xd consistent (xd = f(x, xd, u, p), the model is implicit through alpha-dot), calls jac
 * and reads each derivative by its name from the descriptor's list. The expected values are the
 * report's Tables X-D and X-E, carried here with their table; if the path of tests/data's copy of
 * the reference file is given as argv[1], every carried value is also checked against that file,
 * so a transcription slip in this source cannot go unnoticed.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "navion.h"

/* How a published number relates to the model's body-axis derivative at the reference. */
typedef enum scaling {
    AS_IS = 0,     /* the same quantity */
    TIMES_V = 1,   /* published per radian of sideslip: d/dbeta = V d/dv (beta ~ v/V) */
    OVER_V = 2     /* published Y* = Y/V (a rate of sideslip per radian) */
} scaling;

typedef struct published {
    const char *tsv_name; /* row name in cr96008_navion.tsv (NULL: not a row of it) */
    const char *deriv;    /* the model's named derivative */
    double value;         /* as printed */
    scaling scale;
    const char *source;   /* where the report prints it */
} published;

/* CR-96008 Section X, Tables X-D (longitudinal) and X-E (lateral), stability axes, Ixz = 0 so
 * primed = unprimed; copied from tests/data/cr96008_navion.tsv. */
static const published derivatives[] = {
    {"X_u", "X_u", -0.0451, AS_IS, "CR-96008 Table X-D"},
    {"X_w", "X_w", 0.03607, AS_IS, "CR-96008 Table X-D"},
    {"Z_u", "Z_u", -0.3697, AS_IS, "CR-96008 Table X-D"},
    {"Z_w", "Z_w", -2.0244, AS_IS, "CR-96008 Table X-D"},
    {"Z_de", "Z_de", -28.17, AS_IS, "CR-96008 Table X-D"},
    {"M_w", "M_w", -0.04997, AS_IS, "CR-96008 Table X-D"},
    {"M_wdot", "M_wdot", -0.005165, AS_IS, "CR-96008 Table X-D"},
    {"M_q", "M_q", -2.0767, AS_IS, "CR-96008 Table X-D"},
    {"M_de", "M_de", -11.1892, AS_IS, "CR-96008 Table X-D"},
    {"Y_v", "Y_v", -0.2543, AS_IS, "CR-96008 Table X-E"},
    {"Y*_dr", "Y_dr", 0.0708, OVER_V, "CR-96008 Table X-E"},
    {"L_beta", "L_v", -15.982, TIMES_V, "CR-96008 Table X-E"},
    {"L_p", "L_p", -8.402, AS_IS, "CR-96008 Table X-E"},
    {"L_r", "L_r", 2.193, AS_IS, "CR-96008 Table X-E"},
    {"L_da", "L_da", 28.984, AS_IS, "CR-96008 Table X-E"},
    {"L_dr", "L_dr", 2.548, AS_IS, "CR-96008 Table X-E"},
    {"N_beta", "N_v", 4.495, TIMES_V, "CR-96008 Table X-E"},
    {"N_p", "N_p", -0.3498, AS_IS, "CR-96008 Table X-E"},
    {"N_r", "N_r", -0.7605, AS_IS, "CR-96008 Table X-E"},
    {"N_da", "N_da", -0.2218, AS_IS, "CR-96008 Table X-E"},
    {"N_dr", "N_dr", -4.597, AS_IS, "CR-96008 Table X-E"},
};
#define REL_TOL 0.005

/* Entries the report gives as zero (or leaves out, "take 0"). */
static const published zeros[] = {
    {"X_de", "X_de", 0.0, AS_IS, "CR-96008 Table X-D"},
    {"M_u", "M_u", 0.0, AS_IS, "CR-96008 Table X-D"},
    {"Z_wdot, Z_q", "Z_wdot", 0.0, AS_IS, "CR-96008 Table X-D (not listed: CL_alphadot = 0)"},
    {"Y_da", "Y_da", 0.0, AS_IS, "CR-96008 Table X-E"},
};
#define ZERO_TOL 1e-9

/* Report rows that must match the constants this test uses itself. */
static const published constants[] = {
    {"VT", NULL, 176.0, AS_IS, "CR-96008 Section X nominal condition"},
    {"CL", NULL, 0.41, AS_IS, "CR-96008 Table X-B"},
    {"rho", NULL, 0.002378, AS_IS, "CR-96008 Section X nominal condition"},
    {"S", NULL, 184.0, AS_IS, "CR-96008 Figure X-1"},
    {"m", NULL, 85.4, AS_IS, "CR-96008 Table X-A"},
};
#define PUB_VT 176.0
#define PUB_CL 0.41
#define PUB_RHO 0.002378
#define PUB_S 184.0
#define PUB_M 85.4
#define STD_G 32.174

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

/* Checks every carried value against the TSV file (exact row name in column 2, value in 3). */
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
            if (strcmp(rows[i].tsv_name, name) != 0)
                continue;
            char *end;
            double v = strtod(value, &end);
            int ok = end != value && fabs(v - rows[i].value) <= 1e-12 * fabs(rows[i].value);
            if (!ok)
                printf("TSV MISMATCH %-12s carried %.10g, file has '%s'\n", name, rows[i].value,
                       value);
            found[i] = ok ? 1 : -1;
        }
    }
    fclose(fp);
    int bad = 0;
    for (size_t i = 0; i < n; i++) {
        if (found[i] == 0)
            printf("TSV MISSING  %-12s (no such row in %s)\n", rows[i].tsv_name, path);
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

int main(int argc, char **argv) {
    const aerolin_model *mdl = &navion_model;
    if (mdl->abi_version != AEROLIN_ABI_VERSION) {
        fprintf(stderr, "model ABI %d, test built for %d\n", mdl->abi_version, AEROLIN_ABI_VERSION);
        return 1;
    }
    printf("model %s (%s), %s, model file %s\n", mdl->name, mdl->description, mdl->generator,
           mdl->model_file);

    if (argc > 1) {
        check_against_tsv(argv[1], derivatives, sizeof derivatives / sizeof derivatives[0]);
        check_against_tsv(argv[1], zeros, sizeof zeros / sizeof zeros[0]);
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

    /* xd = f(x, xd, u, p): the implicit terms (alpha-dot) are weak, so plain iteration converges
     * in a few steps. */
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
    int iw = find_index(mdl->state_names, nx, "w");
    if (iu < 0 || iv < 0 || iw < 0) {
        fprintf(stderr, "the model has no states u, v, w\n");
        free(buf);
        return 1;
    }
    double V = sqrt(x[iu] * x[iu] + x[iv] * x[iv] + x[iw] * x[iw]);
    printf("reference: V = %.6g ft/s (report %.6g)\n", V, PUB_VT);
    record(fabs(V - PUB_VT) <= 1e-12 * PUB_VT);

    /* The reference point by hand: thrust equals the reference drag, so udot = 0; w = 0 puts all
     * of CL = 0.41 into -z, so wdot = g - qbar S CL / m (the report's CL is 1.1 % above weight). */
    double qbar = 0.5 * PUB_RHO * PUB_VT * PUB_VT;
    double wdot_hand = STD_G - qbar * PUB_S * PUB_CL / PUB_M;
    printf("reference: udot = %.3g (expect 0), wdot = %.6g (expect g - qbar S CL/m = %.6g)\n",
           xd[iu], xd[iw], wdot_hand);
    record(fabs(xd[iu]) <= 1e-9);
    record(fabs(xd[iw] - wdot_hand) <= 1e-9 * fabs(wdot_hand));

    printf("%-12s %-8s %14s %14s %10s  %s\n", "report", "model", "ours", "published", "rel.err",
           "source");
    for (size_t i = 0; i < sizeof derivatives / sizeof derivatives[0]; i++) {
        const published *d = &derivatives[i];
        double raw;
        int listed;
        if (named_value(mdl, &jac, d->deriv, 0, &raw, &listed) != 0) {
            printf("%-12s %-8s  not in the descriptor's derivative list  FAIL\n", d->tsv_name,
                   d->deriv);
            record(0);
            continue;
        }
        double ours = d->scale == TIMES_V ? raw * V : d->scale == OVER_V ? raw / V : raw;
        double rel = (ours - d->value) / d->value;
        int ok = fabs(rel) <= REL_TOL;
        printf("%-12s %-8s %14.6g %14.6g %9.4f%%  %s%s\n", d->tsv_name, d->deriv, ours, d->value,
               100 * rel, d->source, ok ? "" : "  FAIL");
        record(ok);
    }

    for (size_t i = 0; i < sizeof zeros / sizeof zeros[0]; i++) {
        const published *d = &zeros[i];
        double ours;
        int listed;
        if (named_value(mdl, &jac, d->deriv, 1, &ours, &listed) != 0) {
            printf("%-8s cannot be located in the model\n", d->deriv);
            record(0);
            continue;
        }
        int ok = fabs(ours) <= ZERO_TOL;
        printf("%-12s %-8s %14.3g %14d %10s  %s%s%s\n", d->tsv_name, d->deriv, ours, 0, "abs",
               d->source, listed ? "" : " (structurally zero)", ok ? "" : "  FAIL");
        record(ok);
    }

    /* Kinematic terms of the body-axis equations, by hand: wdot has + q u, vdot has + p w - r u,
     * so Z_q = u0, Y_r = -u0, Y_p = w0 = 0 (the report's aerodynamic Z_q, Y_p, Y_r are 0). */
    struct {
        const char *name;
        double expect;
    } kinematic[] = {{"Z_q", x[iu]}, {"Y_r", -x[iu]}, {"Y_p", x[iw]}};
    for (size_t i = 0; i < sizeof kinematic / sizeof kinematic[0]; i++) {
        double ours;
        int listed;
        if (named_value(mdl, &jac, kinematic[i].name, 1, &ours, &listed) != 0) {
            printf("%-8s cannot be located in the model\n", kinematic[i].name);
            record(0);
            continue;
        }
        int ok = fabs(ours - kinematic[i].expect) <= 1e-12 * (1 + fabs(kinematic[i].expect));
        printf("%-12s %-8s %14.6g %14.6g %10s  kinematics (u0 = %g)%s\n", "-", kinematic[i].name,
               ours, kinematic[i].expect, "abs", x[iu], ok ? "" : "  FAIL");
        record(ok);
    }

    free(buf);
    printf("%d passed, %d failed\n", npassed, nfailed);
    return nfailed == 0 ? 0 : 1;
}
