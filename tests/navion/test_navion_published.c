/* test_navion_published.c - the generated Navion Jacobian against the dimensional derivatives NASA CR-96008 prints. */
/*
 * Uses only the model descriptor (aerolin_model.h ABI): finds the operating point "reference",
 * makes xd consistent (xd = f(x, xd, u, p), the model is implicit through alpha-dot), calls jac
 * and reads each derivative by its name from the descriptor's list. The expected values are the
 * report's Tables X-D and X-E, carried here with their table; if the path of tests/data's copy of
 * the reference file is given as argv[1], every carried value is also checked against that file
 * (by group and name), so a transcription slip in this source cannot go unnoticed.
 */
#include <math.h>
#include <stdio.h>

#include "navion.h"
#include "refcheck.h"

/* How a published number relates to the model's body-axis derivative at the reference. */
typedef enum scaling {
    AS_IS = 0,     /* the same quantity */
    TIMES_V = 1,   /* published per radian of sideslip: d/dbeta = V d/dv (beta ~ v/V) */
    OVER_V = 2     /* published Y* = Y/V (a rate of sideslip per radian) */
} scaling;

typedef struct published {
    rc_row ref;           /* group, name and printed value of its cr96008_navion.tsv row */
    const char *deriv;    /* the model's named derivative */
    scaling scale;
    const char *source;   /* where the report prints it */
} published;

#define LON "dimensional_longitudinal"
#define LAT "dimensional_lateral"

/* CR-96008 Section X, Tables X-D (longitudinal) and X-E (lateral), stability axes, Ixz = 0 so
 * primed = unprimed; copied from tests/data/cr96008_navion.tsv. */
static const published derivatives[] = {
    {{LON, "X_u", -0.0451, 0}, "X_u", AS_IS, "CR-96008 Table X-D"},
    {{LON, "X_w", 0.03607, 0}, "X_w", AS_IS, "CR-96008 Table X-D"},
    {{LON, "Z_u", -0.3697, 0}, "Z_u", AS_IS, "CR-96008 Table X-D"},
    {{LON, "Z_w", -2.0244, 0}, "Z_w", AS_IS, "CR-96008 Table X-D"},
    {{LON, "Z_de", -28.17, 0}, "Z_de", AS_IS, "CR-96008 Table X-D"},
    {{LON, "M_w", -0.04997, 0}, "M_w", AS_IS, "CR-96008 Table X-D"},
    {{LON, "M_wdot", -0.005165, 0}, "M_wdot", AS_IS, "CR-96008 Table X-D"},
    {{LON, "M_q", -2.0767, 0}, "M_q", AS_IS, "CR-96008 Table X-D"},
    {{LON, "M_de", -11.1892, 0}, "M_de", AS_IS, "CR-96008 Table X-D"},
    {{LAT, "Y_v", -0.2543, 0}, "Y_v", AS_IS, "CR-96008 Table X-E"},
    {{LAT, "Y*_dr", 0.0708, 0}, "Y_dr", OVER_V, "CR-96008 Table X-E"},
    {{LAT, "L_beta", -15.982, 0}, "L_v", TIMES_V, "CR-96008 Table X-E"},
    {{LAT, "L_p", -8.402, 0}, "L_p", AS_IS, "CR-96008 Table X-E"},
    {{LAT, "L_r", 2.193, 0}, "L_r", AS_IS, "CR-96008 Table X-E"},
    {{LAT, "L_da", 28.984, 0}, "L_da", AS_IS, "CR-96008 Table X-E"},
    {{LAT, "L_dr", 2.548, 0}, "L_dr", AS_IS, "CR-96008 Table X-E"},
    {{LAT, "N_beta", 4.495, 0}, "N_v", TIMES_V, "CR-96008 Table X-E"},
    {{LAT, "N_p", -0.3498, 0}, "N_p", AS_IS, "CR-96008 Table X-E"},
    {{LAT, "N_r", -0.7605, 0}, "N_r", AS_IS, "CR-96008 Table X-E"},
    {{LAT, "N_da", -0.2218, 0}, "N_da", AS_IS, "CR-96008 Table X-E"},
    {{LAT, "N_dr", -4.597, 0}, "N_dr", AS_IS, "CR-96008 Table X-E"},
};
#define REL_TOL 0.005

/* Entries the report gives as zero (or leaves out, "take 0"). */
static const published zeros[] = {
    {{LON, "X_de", 0.0, 0}, "X_de", AS_IS, "CR-96008 Table X-D"},
    {{LON, "M_u", 0.0, 0}, "M_u", AS_IS, "CR-96008 Table X-D"},
    {{LON, "Z_wdot, Z_q", 0.0, 0}, "Z_wdot", AS_IS, "CR-96008 Table X-D (not listed: CL_alphadot = 0)"},
    {{LAT, "Y_da", 0.0, 0}, "Y_da", AS_IS, "CR-96008 Table X-E"},
};
#define ZERO_TOL 1e-9

/* Report rows that must match the constants this test uses itself. */
static const published constants[] = {
    {{"flight_condition", "VT", 176.0, 0}, NULL, AS_IS, "CR-96008 Section X nominal condition"},
    {{"nondim_longitudinal", "CL", 0.41, 0}, NULL, AS_IS, "CR-96008 Table X-B"},
    {{"flight_condition", "rho", 0.002378, 0}, NULL, AS_IS, "CR-96008 Section X nominal condition"},
    {{"geometry", "S", 184.0, 0}, NULL, AS_IS, "CR-96008 Figure X-1"},
    {{"mass", "m", 85.4, 0}, NULL, AS_IS, "CR-96008 Table X-A"},
};
#define PUB_VT 176.0
#define PUB_CL 0.41
#define PUB_RHO 0.002378
#define PUB_S 184.0
#define PUB_M 85.4
#define STD_G 32.174

int main(int argc, char **argv) {
    const aerolin_model *mdl = &navion_model;
    if (mdl->abi_version != AEROLIN_ABI_VERSION) {
        fprintf(stderr, "model ABI %d, test built for %d\n", mdl->abi_version, AEROLIN_ABI_VERSION);
        return 1;
    }
    printf("model %s (%s), %s, model file %s\n", mdl->name, mdl->description, mdl->generator,
           mdl->model_file);

    if (argc > 1) {
        RC_CHECK_TSV(argv[1], derivatives, ref, "Table X-D/X-E derivatives");
        RC_CHECK_TSV(argv[1], zeros, ref, "zero entries");
        RC_CHECK_TSV(argv[1], constants, ref, "condition constants");
    }

    /* xd = f(x, xd, u, p) at the reference (the implicit alpha-dot terms are weak, so plain
     * iteration converges in a few steps), then jac there. */
    rc_point_jacobian jac;
    if (rc_point_jacobian_eval(mdl, "reference", &jac) != 0)
        return 1;
    const double *x = jac.x, *xd = jac.xd;
    int nx = mdl->nx;
    int iu = rc_find_index(mdl->state_names, nx, "u"), iv = rc_find_index(mdl->state_names, nx, "v");
    int iw = rc_find_index(mdl->state_names, nx, "w");
    if (iu < 0 || iv < 0 || iw < 0) {
        fprintf(stderr, "the model has no states u, v, w\n");
        rc_point_jacobian_free(&jac);
        return 1;
    }
    double V = sqrt(x[iu] * x[iu] + x[iv] * x[iv] + x[iw] * x[iw]);
    rc_check(fabs(V - PUB_VT) <= 1e-12 * PUB_VT, "reference: V = %.6g ft/s (report %.6g)", V,
             PUB_VT);

    /* The reference point by hand: thrust equals the reference drag, so udot = 0; w = 0 puts all
     * of CL = 0.41 into -z, so wdot = g - qbar S CL / m (the report's CL is 1.1 % above weight). */
    double qbar = 0.5 * PUB_RHO * PUB_VT * PUB_VT;
    double wdot_hand = STD_G - qbar * PUB_S * PUB_CL / PUB_M;
    rc_check(fabs(xd[iu]) <= 1e-9, "reference: udot = %.3g (expect 0)", xd[iu]);
    rc_check(fabs(xd[iw] - wdot_hand) <= 1e-9 * fabs(wdot_hand),
             "reference: wdot = %.6g (expect g - qbar S CL/m = %.6g)", xd[iw], wdot_hand);

    printf("     %-12s %-8s %14s %14s %10s  %s\n", "report", "model", "ours", "published",
           "rel.err", "source");
    for (size_t i = 0; i < RC_COUNT(derivatives); i++) {
        const published *d = &derivatives[i];
        double raw;
        int listed;
        if (rc_named_derivative(&jac, d->deriv, 0, &raw, &listed) != 0) {
            rc_check(0, "%-12s %-8s  not in the descriptor's derivative list", d->ref.name,
                     d->deriv);
            continue;
        }
        double ours = d->scale == TIMES_V ? raw * V : d->scale == OVER_V ? raw / V : raw;
        double rel = (ours - d->ref.value) / d->ref.value;
        rc_check(fabs(rel) <= REL_TOL, "%-12s %-8s %14.6g %14.6g %9.4f%%  %s", d->ref.name,
                 d->deriv, ours, d->ref.value, 100 * rel, d->source);
    }

    for (size_t i = 0; i < RC_COUNT(zeros); i++) {
        const published *d = &zeros[i];
        double ours;
        int listed;
        if (rc_named_derivative(&jac, d->deriv, 1, &ours, &listed) != 0) {
            rc_check(0, "%-8s cannot be located in the model", d->deriv);
            continue;
        }
        rc_check(fabs(ours) <= ZERO_TOL, "%-12s %-8s %14.3g %14d %10s  %s%s", d->ref.name,
                 d->deriv, ours, 0, "abs", d->source, listed ? "" : " (structurally zero)");
    }

    /* Kinematic terms of the body-axis equations, by hand: wdot has + q u, vdot has + p w - r u,
     * so Z_q = u0, Y_r = -u0, Y_p = w0 = 0 (the report's aerodynamic Z_q, Y_p, Y_r are 0). */
    struct {
        const char *name;
        double expect;
    } kinematic[] = {{"Z_q", x[iu]}, {"Y_r", -x[iu]}, {"Y_p", x[iw]}};
    for (size_t i = 0; i < RC_COUNT(kinematic); i++) {
        double ours;
        int listed;
        if (rc_named_derivative(&jac, kinematic[i].name, 1, &ours, &listed) != 0) {
            rc_check(0, "%-8s cannot be located in the model", kinematic[i].name);
            continue;
        }
        int ok = fabs(ours - kinematic[i].expect) <= 1e-12 * (1 + fabs(kinematic[i].expect));
        rc_check(ok, "%-12s %-8s %14.6g %14.6g %10s  kinematics (u0 = %g)", "-",
                 kinematic[i].name, ours, kinematic[i].expect, "abs", x[iu]);
    }

    rc_point_jacobian_free(&jac);
    return rc_summary();
}
