/* test_modes_navion.c - the generated Navion linearised at its reference point: named modes, named derivatives and axes against NASA CR-96008. */
/*
 * Usage: modes_navion [NAVION_TSV]
 * The published numbers are carried here with their tables; given the tree's copy of the
 * reference file (tests/data/cr96008_navion.tsv) they are also checked against its rows.
 */
#include "aerolin.h"
#include "navion.h"
#include "refcheck.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

typedef struct published {
    rc_row ref;        /* its row in cr96008_navion.tsv (im: imaginary part of an eigenvalue row) */
    const char *name;  /* aerolin_flight_derivatives or mode name */
} published;

#define EIG "eigenvalues_computed"
#define LON "dimensional_longitudinal"
#define LAT "dimensional_lateral"
#define NDLON "nondim_longitudinal"
#define NDLAT "nondim_lateral"

/* NASA CR-96008 Section X: eigenvalues recomputed from Tables X-D/X-E (reference file rows
 * eig_*), Tables X-D/X-E dimensional derivatives (stability axes, Ixz = 0 so primed =
 * unprimed), Tables X-B/X-C nondimensional derivatives (stability axes, per rad). */
static const published roots[] = {
    {{EIG, "eig_short_period", -2.5105, 2.5919}, "short period"},
    {{EIG, "eig_phugoid", -0.0171, 0.2130}, "phugoid"},
    {{EIG, "eig_roll", -8.4345, 0}, "roll subsidence"},
    {{EIG, "eig_spiral", -0.0088, 0}, "spiral"},
    {{EIG, "eig_dutch_roll", -0.4868, 2.3348}, "Dutch roll"},
};
static const published dimensional[] = {
    {{LON, "X_u", -0.0451, 0}, "X_u"},         {{LON, "X_w", 0.03607, 0}, "X_w"},
    {{LON, "Z_u", -0.3697, 0}, "Z_u"},         {{LON, "Z_w", -2.0244, 0}, "Z_w"},
    {{LON, "Z_de", -28.17, 0}, "Z_de"},        {{LON, "M_w", -0.04997, 0}, "M_w"},
    {{LON, "M_wdot", -0.005165, 0}, "M_wdot"}, {{LON, "M_q", -2.0767, 0}, "M_q"},
    {{LON, "M_de", -11.1892, 0}, "M_de"},      {{LAT, "Y_v", -0.2543, 0}, "Y_v"},
    {{LAT, "L_beta", -15.982, 0}, "L_beta"},   {{LAT, "L_p", -8.402, 0}, "L_p"},
    {{LAT, "L_r", 2.193, 0}, "L_r"},           {{LAT, "L_da", 28.984, 0}, "L_da"},
    {{LAT, "L_dr", 2.548, 0}, "L_dr"},         {{LAT, "N_beta", 4.495, 0}, "N_beta"},
    {{LAT, "N_p", -0.3498, 0}, "N_p"},         {{LAT, "N_r", -0.7605, 0}, "N_r"},
    {{LAT, "N_da", -0.2218, 0}, "N_da"},       {{LAT, "N_dr", -4.597, 0}, "N_dr"},
    /* Ixz = 0: the primed ones are the same numbers */
    {{LAT, "L_beta", -15.982, 0}, "L'_beta"},  {{LAT, "L_p", -8.402, 0}, "L'_p"},
    {{LAT, "N_r", -0.7605, 0}, "N'_r"},        {{LAT, "N_dr", -4.597, 0}, "N'_dr"},
};
static const published nondimensional[] = {
    {{NDLON, "CL_alpha", 4.44, 0}, "CL_alpha"},
    {{NDLON, "CL_de", 0.355, 0}, "CL_de"},
    {{NDLON, "CD_alpha", 0.33, 0}, "CD_alpha"},
    {{NDLON, "Cm_alpha", -0.683, 0}, "Cm_alpha"},
    {{NDLON, "Cm_alphadot", -4.36, 0}, "Cm_alphadot"},
    {{NDLON, "Cm_q", -9.96, 0}, "Cm_q"},
    {{NDLON, "Cm_de", -0.8697, 0}, "Cm_de"},
    {{NDLAT, "Cy_beta", -0.564, 0}, "CY_beta"},
    {{NDLAT, "Cy_dr", 0.157, 0}, "CY_dr"},
    {{NDLAT, "Cl_beta", -0.074, 0}, "Cl_beta"},
    {{NDLAT, "Cl_p", -0.41, 0}, "Cl_p"},
    {{NDLAT, "Cl_r", 0.107, 0}, "Cl_r"},
    {{NDLAT, "Cl_da", 0.1342, 0}, "Cl_da"},
    {{NDLAT, "Cl_dr", 0.0118, 0}, "Cl_dr"},
    {{NDLAT, "Cn_beta", 0.0701, 0}, "Cn_beta"},
    {{NDLAT, "Cn_p", -0.0575, 0}, "Cn_p"},
    {{NDLAT, "Cn_r", -0.125, 0}, "Cn_r"},
    {{NDLAT, "Cn_da", -0.00346, 0}, "Cn_da"},
    {{NDLAT, "Cn_dr", -0.0717, 0}, "Cn_dr"},
};
#define COUNT(a) RC_COUNT(a)

static const aerolin_mode *by_name(const aerolin_mode_set *s, const char *name, int *count)
{
    const aerolin_mode *m = NULL;
    *count = 0;
    for (int k = 0; k < s->nmodes; k++)
        if (strcmp(s->modes[k].name, name) == 0) {
            m = &s->modes[k];
            (*count)++;
        }
    return m;
}

/* The five modes named once each and at the published roots: 2 % in wn and zeta, or 1/T. */
static void check_published_modes(const aerolin_mode_set *s, const char *label)
{
    rc_check(s->nmodes == 5, "%s: 5 modes (%d)", label, s->nmodes);
    for (size_t k = 0; k < COUNT(roots); k++) {
        int count;
        const aerolin_mode *m = by_name(s, roots[k].name, &count);
        if (!m || count != 1 || !m->named) {
            rc_check(0, "%s: %s found once (%d)", label, roots[k].name, count);
            continue;
        }
        const rc_row *r = &roots[k].ref;
        if (r->im != 0) {
            double wn = hypot(r->value, r->im), zeta = -r->value / wn;
            rc_check(rc_rel_err(m->wn, wn) <= 0.02 && rc_rel_err(m->zeta, zeta) <= 0.02,
                     "%s: %-15s %8.4f %+8.4fi  wn %.4f (%.4f, %+.2f %%) zeta %.4f (%.4f, %+.2f %%)",
                     label, m->name, m->re, m->im, m->wn, wn, 100 * (m->wn - wn) / wn, m->zeta,
                     zeta, 100 * (m->zeta - zeta) / zeta);
        } else {
            rc_check(m->im == 0 && rc_rel_err(m->re, r->value) <= 0.02,
                     "%s: %-15s %8.4f  1/T %.5f (%.5f, %+.2f %%)", label, m->name, m->re, -m->re,
                     -r->value, 100 * (m->re - r->value) / r->value);
        }
    }
}

int main(int argc, char **argv)
{
    if (argc > 1) {
        RC_CHECK_TSV(argv[1], roots, ref, "eigenvalues");
        RC_CHECK_TSV(argv[1], dimensional, ref, "dimensional derivatives");
        RC_CHECK_TSV(argv[1], nondimensional, ref, "nondimensional derivatives");
    }
    const aerolin_model *m = &navion_model;
    aerolin_ws *ws = aerolin_ws_create(m);
    aerolin_flight *fl = aerolin_flight_create(m);
    rc_check(ws && fl, "workspaces for %s", m->name);
    if (!ws || !fl) {
        aerolin_ws_free(ws);
        aerolin_flight_free(fl);
        rc_summary();
        return 1;
    }
    int rc = aerolin_ws_use_point(ws, "reference");
    rc_check(rc == 0, "point 'reference' (%s)", aerolin_ws_message(ws));
    aerolin_linear lin;
    rc = aerolin_linearize(ws, &lin);
    rc_check(rc == 0, "linearise at 'reference' (%s)", aerolin_ws_message(ws));
    if (rc != 0) {
        aerolin_ws_free(ws);
        aerolin_flight_free(fl);
        rc_summary();
        return 1;
    }

    /* ---- modes at the reference (w0 = 0: body axes are the stability axes) */
    aerolin_mode_set full, lon, lat;
    rc = aerolin_flight_modes(fl, &lin, AEROLIN_SUB_FULL, &full);
    rc_check(rc == 0, "full-system modes (%s)", aerolin_flight_message(fl));
    if (rc == 0) {
        check_published_modes(&full, "full 8x8");
        aerolin_print_modes_text(&full, 0, stdout);
    }
    int r1 = aerolin_flight_modes(fl, &lin, AEROLIN_SUB_LONGITUDINAL, &lon);
    int r2 = aerolin_flight_modes(fl, &lin, AEROLIN_SUB_LATERAL, &lat);
    rc_check(r1 == 0 && r2 == 0, "subsystem modes");
    if (r1 == 0 && r2 == 0) {
        int c;
        const aerolin_mode *sp = by_name(&lon, "short period", &c), *ph = by_name(&lon, "phugoid", &c);
        const aerolin_mode *dr = by_name(&lat, "Dutch roll", &c), *ro = by_name(&lat, "roll subsidence", &c);
        const aerolin_mode *sr = by_name(&lat, "spiral", &c);
        rc_check(lon.nmodes == 2 && lat.nmodes == 3 && sp && ph && dr && ro && sr,
                 "longitudinal 4x4: short period, phugoid; lateral 4x4: Dutch roll, roll, spiral");
        /* at the reference the two groups decouple exactly: the 4x4 roots are the 8x8 ones */
        int same = 1;
        for (int k = 0; k < full.nmodes; k++) {
            const aerolin_mode *f = &full.modes[k];
            const aerolin_mode *g = by_name(f->share_longitudinal > 0.5 ? &lon : &lat, f->name, &c);
            same &= g && fabs(g->re - f->re) <= 1e-9 * f->wn && fabs(g->im - f->im) <= 1e-9 * f->wn;
        }
        rc_check(same, "the subsystems' roots equal the full system's");
    }

    /* the eigenvalues against invariants of A computed directly: trace(A) = sum lambda,
     * trace(A^2) = sum lambda^2 (a complex pair re +- i im counts 2 re and 2 (re^2 - im^2)) */
    if (rc == 0) {
        int n = lin.nx;
        double tr = 0, tr2 = 0, s1 = 0, s2 = 0, scale = 0;
        for (int i = 0; i < n; i++) {
            tr += lin.A[i + i * n];
            for (int k = 0; k < n; k++)
                tr2 += lin.A[i + k * n] * lin.A[k + i * n];
        }
        for (int k = 0; k < full.nmodes; k++) {
            const aerolin_mode *md = &full.modes[k];
            int mult = md->im > 0 ? 2 : 1;
            s1 += mult * md->re;
            s2 += mult * (md->re * md->re - md->im * md->im);
            scale = fmax(scale, md->wn * md->wn);
        }
        rc_check(fabs(tr - s1) <= 1e-10 * sqrt(scale) && fabs(tr2 - s2) <= 1e-10 * scale,
                 "trace(A) %.10g = sum of roots %.10g; trace(A^2) %.10g = sum of squares %.10g", tr,
                 s1, tr2, s2);
    }

    /* ---- named derivatives at the reference, stability axes */
    aerolin_flight_derivs d;
    rc = aerolin_flight_derivatives(fl, &lin, AEROLIN_AXES_STABILITY, &d);
    rc_check(rc == 0 && d.alpha0 == 0 && fabs(d.V - 176) < 1e-9,
             "stability-axis derivatives at the reference (alpha0 = %g, V = %g) %s", d.alpha0, d.V,
             aerolin_flight_message(fl));
    if (rc == 0) {
        for (size_t k = 0; k < COUNT(dimensional); k++) {
            double v = NAN;
            int r = aerolin_flight_derivative_get(&d, dimensional[k].name, &v);
            double want = dimensional[k].ref.value;
            rc_check(r == 0 && rc_rel_err(v, want) <= 0.02,
                     "%-8s %12.6g  CR-96008 X-D/X-E %12.6g  (%+.2f %%)", dimensional[k].name, v,
                     want, 100 * (v - want) / want);
        }
        /* the kinematic Z_q = u0 and Y_beta = V Y_v (CR-96008: Y_beta = -44.76 ft/s^2) */
        double zq = NAN, yb = NAN;
        aerolin_flight_derivative_get(&d, "Z_q", &zq);
        aerolin_flight_derivative_get(&d, "Y_beta", &yb);
        rc_check(fabs(zq - 176) < 1e-9 && rc_rel_err(yb, -44.76) <= 0.02,
                 "Z_q = u0 = %.6g (raw, with kinematics), Y_beta = %.5g (-44.76)", zq, yb);
        for (size_t k = 0; k < COUNT(nondimensional); k++) {
            double v = NAN;
            int r = aerolin_flight_derivative_get(&d, nondimensional[k].name, &v);
            rc_check(r == 0 && rc_rel_err(v, nondimensional[k].ref.value) <= 1e-9,
                     "%-11s %10.6g  CR-96008 X-B/X-C %10.6g", nondimensional[k].name, v,
                     nondimensional[k].ref.value);
        }
        aerolin_print_flight_derivatives_text(&d, stdout);
    }

    /* ---- off the reference (w = 176 tan 5 deg): body and stability axes differ */
    double *x = aerolin_ws_x(ws);
    int iw = -1;
    aerolin_find_name(m, "w", NULL, &iw);
    x[iw] = 176 * tan(5 * 3.14159265358979323846 / 180);
    rc = aerolin_linearize(ws, &lin);
    rc_check(rc == 0, "linearise at alpha = 5 deg (%s)", aerolin_ws_message(ws));
    if (rc == 0) {
        aerolin_flight_derivs body, stab;
        int ra = aerolin_flight_derivatives(fl, &lin, AEROLIN_AXES_BODY, &body);
        int rb = aerolin_flight_derivatives(fl, &lin, AEROLIN_AXES_STABILITY, &stab);
        rc_check(ra == 0 && rb == 0 && fabs(stab.alpha0 * 180 / 3.14159265358979323846 - 5) < 1e-9,
                 "derivatives in both axes at alpha0 = 5 deg");
        /* The model's coefficients are stability-axis ones with the rates rotated by the
         * current alpha: in stability axes the rate derivatives are the parameters exactly,
         * in body axes they mix (Cl_p(body) = c Cl_p - s Cl_r); alpha, beta, q and alphadot
         * derivatives are the same in both. */
        const char *exact[] = {"Cl_p", "Cl_r", "Cn_p", "Cn_r", "CL_alpha", "Cm_alphadot",
                               "Cm_q", "CY_beta", "Cl_beta"};
        for (size_t k = 0; k < COUNT(exact); k++) {
            double v = NAN, want = NAN;
            aerolin_flight_derivative_get(&stab, exact[k], &v);
            for (size_t j = 0; j < COUNT(nondimensional); j++)
                if (strcmp(nondimensional[j].name, exact[k]) == 0)
                    want = nondimensional[j].ref.value;
            rc_check(rc_rel_err(v, want) <= 1e-9, "alpha 5 deg, stability axes: %-11s %.10g (%.6g)",
                     exact[k], v, want);
        }
        double bp = NAN, c5 = cos(5 * 3.14159265358979323846 / 180);
        double s5 = sin(5 * 3.14159265358979323846 / 180);
        aerolin_flight_derivative_get(&body, "Cl_p", &bp);
        rc_check(fabs(bp - (c5 * -0.41 - s5 * 0.107)) <= 1e-9,
                 "alpha 5 deg, body axes: Cl_p = c Cl_p - s Cl_r = %.6g", bp);

        aerolin_mode_set mb, ms;
        aerolin_linear sl;
        double a0;
        int rm1 = aerolin_flight_modes(fl, &lin, AEROLIN_SUB_FULL, &mb);
        int rm2 = aerolin_axes_transform(fl, &lin, AEROLIN_AXES_STABILITY, &sl, &a0);
        static aerolin_mode saved[8];
        int nsaved = 0;
        if (rm1 == 0)
            for (int k = 0; k < mb.nmodes && k < 8; k++)
                saved[nsaved++] = mb.modes[k];
        int rm3 = rm2 == 0 ? aerolin_flight_modes(fl, &sl, AEROLIN_SUB_FULL, &ms) : rm2;
        rc_check(rm1 == 0 && rm2 == 0 && rm3 == 0, "alpha 5 deg: modes in both axes");
        if (rm1 == 0 && rm3 == 0) {
            int same = ms.nmodes == nsaved;
            for (int k = 0; k < nsaved && same; k++)
                same &= fabs(ms.modes[k].re - saved[k].re) <= 1e-9 * saved[k].wn &&
                        fabs(ms.modes[k].im - saved[k].im) <= 1e-9 * saved[k].wn &&
                        ms.modes[k].kind == saved[k].kind;
            int named = 0;
            for (int k = 0; k < ms.nmodes; k++)
                named += ms.modes[k].named;
            rc_check(same && named == 5,
                     "alpha 5 deg: same roots and names in body and stability axes (%d named)",
                     named);
        }
    }
    aerolin_flight_free(fl);
    aerolin_ws_free(ws);
    return rc_summary();
}
