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

#include "b747_fc2.h"
#include "refcheck.h"

/* How a published number relates to the model's body-axis derivative at the reference. */
typedef enum scaling {
    AS_IS = 0,       /* the same quantity */
    TIMES_V = 1,     /* published per radian of sideslip: d/dbeta = V d/dv (beta ~ v/V) */
    OVER_V = 2,      /* published Y* = Y/V (a rate of sideslip per radian) */
    MAGNITUDE = 3,   /* compared in magnitude (sign convention-dependent in the sources) */
    MINUS_U0 = 4     /* published aerodynamic part; the model entry adds the kinematic + u0 */
} scaling;

typedef struct published {
    rc_row ref;            /* group, name and printed value of its cr2144_b747_fc2_power_approach.tsv row */
    const char *deriv;     /* the model's named derivative */
    scaling scale;
    const char *source;    /* where the report prints it */
} published;

#define LON "dimensional_longitudinal"
#define LAT "dimensional_lateral"

/* CR-2144 Table IX-4 column 2 (body axes) and Table IX-8 column 2 (body axes, primed); copied from
 * tests/data/cr2144_b747_fc2_power_approach.tsv. */
static const published derivatives[] = {
    {{LON, "X_u", -0.0108, 0}, "X_u", AS_IS, "CR-2144 Table IX-4"},
    {{LON, "Z_u", -0.15, 0}, "Z_u", AS_IS, "CR-2144 Table IX-4"},
    {{LON, "X_w", 0.106, 0}, "X_w", AS_IS, "CR-2144 Table IX-4"},
    {{LON, "Z_w", -0.613, 0}, "Z_w", AS_IS, "CR-2144 Table IX-4"},
    {{LON, "M_w", -0.00193, 0}, "M_w", AS_IS, "CR-2144 Table IX-4"},
    {{LON, "Z_wdot", 0.0338, 0}, "Z_wdot", MAGNITUDE, "CR-2144 Table IX-4 (|Z_wdot|)"},
    {{LON, "Z_q", -7.58, 0}, "Z_q", MINUS_U0, "CR-2144 Table IX-4 (aero part: der(w)/dq - u0)"},
    {{LON, "M_wdot", -0.00024, 0}, "M_wdot", AS_IS, "CR-2144 Table IX-4"},
    {{LON, "M_q", -0.437, 0}, "M_q", AS_IS, "CR-2144 Table IX-4"},
    {{LON, "X_de", 0.971, 0}, "X_de", AS_IS, "CR-2144 Table IX-4"},
    {{LON, "Z_de", -9.73, 0}, "Z_de", AS_IS, "CR-2144 Table IX-4"},
    {{LON, "M_de", -0.574, 0}, "M_de", AS_IS, "CR-2144 Table IX-4"},
    {{LAT, "Y_v", -0.0997, 0}, "Y_v", AS_IS, "CR-2144 Table IX-8"},
    {{LAT, "Y_beta", -27.8, 0}, "Y_v", TIMES_V, "CR-2144 Table IX-8"},
    {{LAT, "L'_beta", -1.63, 0}, "L_v", TIMES_V, "CR-2144 Table IX-8"},
    {{LAT, "N'_beta", 0.247, 0}, "N_v", TIMES_V, "CR-2144 Table IX-8"},
    {{LAT, "L'_p", -1.1, 0}, "L_p", AS_IS, "CR-2144 Table IX-8"},
    {{LAT, "N'_p", -0.125, 0}, "N_p", AS_IS, "CR-2144 Table IX-8"},
    {{LAT, "L'_r", 0.198, 0}, "L_r", AS_IS, "CR-2144 Table IX-8"},
    {{LAT, "N'_r", -0.229, 0}, "N_r", AS_IS, "CR-2144 Table IX-8"},
    {{LAT, "L'_da", 0.318, 0}, "L_da", AS_IS, "CR-2144 Table IX-8"},
    {{LAT, "N'_da", 0.03, 0}, "N_da", AS_IS, "CR-2144 Table IX-8"},
    {{LAT, "Y*_dr", 0.0182, 0}, "Y_dr", OVER_V, "CR-2144 Table IX-8"},
    {{LAT, "L'_dr", 0.11, 0}, "L_dr", AS_IS, "CR-2144 Table IX-8"},
    {{LAT, "N'_dr", -0.233, 0}, "N_dr", AS_IS, "CR-2144 Table IX-8"},
};
/* Issue 3, section 5: body-axis dimensional derivatives within 2 %. */
#define REL_TOL 0.02

/* Printed but not checked (see the header): shown for information. */
static const published unchecked[] = {
    {{LON, "M_u", 0.000181, 0}, "M_u", AS_IS, "CR-2144 Table IX-4 (inconsistent with Table IX-2)"},
};
/* M_u recomputed from Table IX-2 (shared reference README: 2.96e-4), for the information line. */
#define M_U_RECOMPUTED 2.96e-4

/* Report rows that must match the constants this test uses itself. */
static const published constants[] = {
    {{"flight_condition", "VT", 278.0, 0}, NULL, AS_IS, "CR-2144 Table IX-3"},
    {{"flight_condition", "alpha_trim", 5.7, 0}, NULL, AS_IS, "CR-2144 Table IX-3"},
    {{"flight_condition", "qbar", 92.2, 0}, NULL, AS_IS, "CR-2144 Table IX-3"},
    {{"flight_condition", "rho_derived", 0.002386, 0}, NULL, AS_IS, "2 qbar/VT^2"},
    {{"nondim_longitudinal", "CL", 1.11, 0}, NULL, AS_IS, "CR-2144 Table IX-2"},
    {{"nondim_longitudinal", "CD", 0.102, 0}, NULL, AS_IS, "CR-2144 Table IX-2"},
    {{"geometry", "S", 5500.0, 0}, NULL, AS_IS, "CR-2144 Table IX-3"},
    {{"mass", "W", 564032.0, 0}, NULL, AS_IS, "CR-2144 Table IX-3"},
    {{"flight_condition", "Mach", 0.249, 0}, NULL, AS_IS, "CR-2144 Table IX-3"},
    {{"geometry", "cbar", 27.31, 0}, NULL, AS_IS, "CR-2144 Table IX-3"},
    {{"nondim_longitudinal", "CL_M", -0.81, 0}, NULL, AS_IS, "CR-2144 Table IX-2"},
    {{"nondim_longitudinal", "CL_alphadot", -6.7, 0}, NULL, AS_IS, "CR-2144 Table IX-2"},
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

/* One pass/fail line of a value computed by hand. */
static void check_close(const char *what, double ours, double expect, double rel_tol) {
    rc_check(rc_within(ours, expect, rel_tol), "reference: %-44s %14.8g  expect %14.8g", what,
             ours, expect);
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
        RC_CHECK_TSV(argv[1], derivatives, ref, "Table IX-4/IX-8 derivatives");
        RC_CHECK_TSV(argv[1], unchecked, ref, "unchecked derivatives");
        RC_CHECK_TSV(argv[1], constants, ref, "condition constants");
    }

    /* xd = f(x, xd, u, p) at the reference (the implicit alpha-dot terms, |Z_wdot| ~ 0.03, are
     * weak, so plain iteration converges in a few steps), then jac there. */
    rc_point_jacobian jac;
    if (rc_point_jacobian_eval(mdl, "reference", &jac) != 0)
        return 1;
    const double *x = jac.x, *xd = jac.xd;
    int nx = mdl->nx;
    int iu = rc_find_index(mdl->state_names, nx, "u"), iv = rc_find_index(mdl->state_names, nx, "v");
    int iw = rc_find_index(mdl->state_names, nx, "w");
    int ith = rc_find_index(mdl->state_names, nx, "theta");
    if (iu < 0 || iv < 0 || iw < 0 || ith < 0) {
        fprintf(stderr, "the model has no states u, v, w, theta\n");
        rc_point_jacobian_free(&jac);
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

    printf("     %-10s %-8s %14s %14s %10s  %s\n", "report", "model", "ours", "published",
           "rel.err", "source");
    for (size_t i = 0; i < RC_COUNT(derivatives); i++) {
        const published *d = &derivatives[i];
        double raw;
        int listed;
        if (rc_named_derivative(&jac, d->deriv, 0, &raw, &listed) != 0) {
            rc_check(0, "%-10s %-8s  not in the descriptor's derivative list", d->ref.name,
                     d->deriv);
            continue;
        }
        double ours = raw, published_value = d->ref.value;
        switch (d->scale) {
        case TIMES_V: ours = raw * V; break;
        case OVER_V: ours = raw / V; break;
        case MAGNITUDE:
            ours = fabs(raw);
            published_value = fabs(d->ref.value);
            break;
        case MINUS_U0: ours = raw - x[iu]; break;
        case AS_IS: break;
        }
        double rel = (ours - published_value) / published_value;
        rc_check(fabs(rel) <= REL_TOL, "%-10s %-8s %14.6g %14.6g %9.3f%%  %s", d->ref.name,
                 d->deriv, ours, published_value, 100 * rel, d->source);
        if (d->scale == MAGNITUDE)
            printf("     %-10s %-8s %14.6g %14.6g %10s  signed values, not checked (sign is "
                   "convention-dependent)\n", "", "", raw, d->ref.value, "");
    }

    for (size_t i = 0; i < RC_COUNT(unchecked); i++) {
        const published *d = &unchecked[i];
        double ours;
        int listed;
        if (rc_named_derivative(&jac, d->deriv, 0, &ours, &listed) != 0) {
            rc_check(0, "%-10s %-8s  not in the descriptor's derivative list", d->ref.name,
                     d->deriv);
            continue;
        }
        printf("     %-10s %-8s %14.6g %14.6g %10s  %s; not checked (Table IX-2 gives %.3g)\n",
               d->ref.name, d->deriv, ours, d->ref.value, "-", d->source, M_U_RECOMPUTED);
    }

    /* Kinematic terms of the body-axis equations, by hand: vdot has + p w - r u, and CR-2144
     * tabulates no Cy_p, Cy_r (0), so Y_p = w0 and Y_r = -u0 exactly; Cy_da = 0 gives Y_da = 0. */
    struct {
        const char *name;
        double expect;
    } kinematic[] = {{"Y_p", x[iw]}, {"Y_r", -x[iu]}, {"Y_da", 0.0}};
    for (size_t i = 0; i < RC_COUNT(kinematic); i++) {
        double ours;
        int listed;
        if (rc_named_derivative(&jac, kinematic[i].name, 1, &ours, &listed) != 0) {
            rc_check(0, "%-8s cannot be located in the model", kinematic[i].name);
            continue;
        }
        int ok = fabs(ours - kinematic[i].expect) <= 1e-12 * (1 + fabs(kinematic[i].expect));
        rc_check(ok, "%-10s %-8s %14.6g %14.6g %10s  kinematics (u0 = %g, w0 = %g)%s", "-",
                 kinematic[i].name, ours, kinematic[i].expect, "abs", x[iu], x[iw],
                 listed ? "" : " (structurally zero)");
    }

    rc_point_jacobian_free(&jac);
    return rc_summary();
}
