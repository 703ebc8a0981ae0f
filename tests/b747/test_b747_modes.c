/* test_b747_modes.c - the generated Boeing 747 (CR-2144 FC2) linearised at its reference point: the five modes of the full 8x8 A, named and against CR-2144 Tables IX-5 and IX-9. */
/*
 * Usage: b747_modes B747_TSV   (the tree's copy tests/data/cr2144_b747_fc2_power_approach.tsv)
 *
 * The published modes are carried here with their tables and also read from the TSV file; the
 * two must agree, and the file's values are the ones compared. Limits (issue 3, section 5):
 * omega_n within 3 %, zeta within 3 % (1/T within 3 % for the real modes), except the phugoid,
 * whose damping is allowed 10 % (the shared reference README: phugoid damping is very sensitive
 * to rounding in the printed derivatives). The phugoid's omega_n is held to 3 % as well in (b),
 * the stricter of the two readings of the "(10 %)".
 *
 * A known problem of the source decides what can be compared. CR-2144 prints the body-axis
 * speed derivative M_u = 1.81e-4 1/(ft s) (Table IX-4), but its own nondimensional data (Table
 * IX-2: Cm_M = 0.27, Cm_alpha, alpha0 = 5.7 deg) give 2.96e-4 (reference README; the model's
 * linearisation gives 2.962e-4, checked below). The report's modes (Tables IX-5, IX-9) were
 * computed from the printed dimensional derivatives, i.e. with M_u = 1.81e-4 (the hand-built
 * linearisation of tests/modes/test_modes_unit.c, built from the printed Table IX-4/IX-8
 * values, reproduces them within the limits below; its phugoid zeta is off by -9 %, the
 * rounding of the printed derivatives). The model is written from Table IX-2, so its M_u is the consistent
 * 2.96e-4. The phugoid, a speed mode, depends directly on M_u and moves away from the printed
 * one (measured: omega_n 0.1376, +8.4 %; zeta 0.0165, -28 %); the other four modes hardly
 * depend on M_u. So the test makes two comparisons:
 *
 * (a) The model as it is. Short period, Dutch roll, roll and spiral are checked against the
 *     limits above. The phugoid is checked to be named and its omega_n to be within 10 %; its
 *     damping is printed with its error and NOT asserted: the report did not compute it from
 *     these derivatives.
 *
 * (b) The report's own condition: the comparison the report supports. M_u is the only printed
 *     derivative that the model does not reproduce (tests/b747/test_b747_published.c checks the
 *     other 25 within 2 %), and the parameter that carries it is Cm_M: it enters only the der(q)
 *     row, through dMach/du, and through dMach/dw = (w0/V)/a it moves M_w by 0.6 %. M_u (the raw
 *     df/du entry of the der(q) row, what test_b747_published.c reads as "M_u") is affine in
 *     Cm_M, so two linearisations (Cm_M = 0.27 and 0) give the Cm_M that makes it the printed
 *     1.81e-4 exactly (measured: Cm_M = -0.031; with Cm_M = 0 the body-axis M_u is still
 *     1.93e-4, the share of Cm_alpha through dalpha/du = -w0/V^2). With that Cm_M set
 *     (aerolin_ws_set) the model linearises to the derivatives the report's modes were
 *     computed from, and ALL five modes are checked against the limits, the phugoid included.
 *     Nothing else is tuned; the test also checks that M_u then equals 1.81e-4 (affinity) and
 *     that M_w still matches Table IX-4 within the 2 % of the derivative test. Measured: phugoid
 *     omega_n 0.1269 (-0.1 %), zeta 0.0229 (+0.6 %); the others as in (a) to 0.1 %.
 */
#include "aerolin.h"
#include "b747_fc2.h"
#include "refcheck.h"

#include <math.h>
#include <stdio.h>

#define MODES "modes"
#define DLON "dimensional_longitudinal"
#define NDLON "nondim_longitudinal"

/* CR-2144 Section IX, flight condition 2 (power approach), as copied in
 * tests/data/cr2144_b747_fc2_power_approach.tsv. */
static const rc_row published[] = {
    {MODES, "phugoid_omega_n", 0.127, 0},       /* CR-2144 Table IX-5 column 2 */
    {MODES, "phugoid_zeta", 0.0228, 0},         /* CR-2144 Table IX-5 column 2 */
    {MODES, "short_period_omega_n", 0.91, 0},   /* CR-2144 Table IX-5 column 2 */
    {MODES, "short_period_zeta", 0.629, 0},     /* CR-2144 Table IX-5 column 2 */
    {MODES, "spiral_inv_T", 0.0465, 0},         /* CR-2144 Table IX-9 column 2 */
    {MODES, "roll_subsidence_inv_T", 1.23, 0},  /* CR-2144 Table IX-9 column 2 */
    {MODES, "dutch_roll_omega_n", 0.746, 0},    /* CR-2144 Table IX-9 column 2 */
    {MODES, "dutch_roll_zeta", 0.107, 0},       /* CR-2144 Table IX-9 column 2 */
    {DLON, "M_u", 0.000181, 0},                 /* CR-2144 Table IX-4 column 2 (body axes) */
    {DLON, "M_w", -0.00193, 0},                 /* CR-2144 Table IX-4 column 2 (body axes) */
    {NDLON, "Cm_M", 0.27, 0},                   /* CR-2144 Table IX-2 (per unit Mach) */
};
enum { PH_WN, PH_ZETA, SP_WN, SP_ZETA, SPIRAL_INV_T, ROLL_INV_T, DR_WN, DR_ZETA, PUB_MU, PUB_MW,
       PUB_CM_M, NPUBLISHED };
/* M_u recomputed from Table IX-2 (shared reference README: 2.96e-4). */
#define M_U_FROM_TABLE_IX2 2.96e-4

/* Issue 3, section 5. */
#define TOL 0.03
#define TOL_PHUGOID_ZETA 0.10
/* Case (a) only: the phugoid frequency of the model as it is (see the header). */
#define TOL_PHUGOID_WN_AS_IS 0.10
/* Derivative limit of the body-axis derivative test (issue 3, section 5). */
#define TOL_DERIVATIVE 0.02

typedef struct expected_mode {
    int kind;
    int wn_or_inv_t;   /* index into the values: omega_n (oscillatory) or 1/T (real) */
    int zeta;          /* index of zeta, -1 for a real mode */
    double tol_wn, tol_zeta;
    int assert_zeta;   /* 0: printed with its error only */
} expected_mode;

static double value[NPUBLISHED]; /* as read from the TSV */

/* Checks one mode of set s against e; returns 1 if every asserted limit holds. */
static int check_mode(const aerolin_mode_set *s, const expected_mode *e, const char *label)
{
    const char *name = aerolin_mode_kind_name(e->kind);
    const aerolin_mode *m = NULL;
    int count = 0;
    for (int k = 0; k < s->nmodes; k++)
        if (s->modes[k].kind == e->kind) {
            m = &s->modes[k];
            count++;
        }
    if (!rc_check(m && count == 1 && m->named, "%s: %s named once (%d)", label, name, count))
        return 0;
    if (e->zeta < 0) {
        double want = value[e->wn_or_inv_t], got = -m->re;
        return rc_check(m->im == 0 && rc_rel_err(got, want) <= e->tol_wn,
                        "%s: %-15s %9.5f          1/T %.5f (CR-2144 %.5g, %+.2f %%, limit %.0f %%)",
                        label, name, m->re, got, want, 100 * (got - want) / want, 100 * e->tol_wn);
    }
    double wn = value[e->wn_or_inv_t], zeta = value[e->zeta];
    double ewn = (m->wn - wn) / wn, ezeta = (m->zeta - zeta) / zeta;
    int ok = rc_check(m->im > 0 && fabs(ewn) <= e->tol_wn,
                      "%s: %-15s %9.5f %+8.5fi  wn %.5f (CR-2144 %.4g, %+.2f %%, limit %.0f %%)",
                      label, name, m->re, m->im, m->wn, wn, 100 * ewn, 100 * e->tol_wn);
    if (e->assert_zeta)
        ok &= rc_check(fabs(ezeta) <= e->tol_zeta,
                       "%s: %-15s zeta %.5f (CR-2144 %.4g, %+.2f %%, limit %.0f %%)", label, name,
                       m->zeta, zeta, 100 * ezeta, 100 * e->tol_zeta);
    else
        printf("     %s: %-15s zeta %.5f (CR-2144 %.4g, %+.2f %%) NOT ASSERTED: the report's "
               "zeta was computed with the printed M_u, see case (b)\n",
               label, name, m->zeta, zeta, 100 * ezeta);
    return ok;
}

/* Linearises at the workspace's point and reads the raw der(q)/du entry; 0 on success. */
static int linearize_mu(aerolin_ws *ws, aerolin_linear *lin, int iq, int iu, double *mu)
{
    int rc = aerolin_linearize(ws, lin);
    if (rc != 0) {
        rc_check(0, "linearise: %s", aerolin_ws_message(ws));
        return rc;
    }
    *mu = lin->fx[iq + iu * lin->nx];
    return 0;
}

/* The modes of the full 8x8 A of lin, all five checked with want[]; prints the damp table. */
static void check_modes(aerolin_flight *fl, const aerolin_linear *lin, const expected_mode *want,
                        size_t nwant, const char *label)
{
    aerolin_mode_set s;
    int rc = aerolin_flight_modes(fl, lin, AEROLIN_SUB_FULL, &s);
    if (!rc_check(rc == 0, "%s: modes of the full 8x8 A %s", label, aerolin_flight_message(fl)))
        return;
    aerolin_print_modes_text(&s, 0, stdout);
    int named = 0;
    for (int k = 0; k < s.nmodes; k++)
        named += s.modes[k].named;
    rc_check(s.nmodes == 5 && named == 5, "%s: 5 modes, all named (%d modes, %d named)", label,
             s.nmodes, named);
    for (size_t k = 0; k < nwant; k++)
        check_mode(&s, &want[k], label);
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: %s B747_TSV\n", argv[0]);
        return 2;
    }
    /* The carried values against the file, then the file's values for the comparisons. */
    RC_CHECK_TSV_ROWS(argv[1], published, "CR-2144 values");
    int read_ok = 1;
    for (int k = 0; k < NPUBLISHED && read_ok; k++)
        read_ok = rc_tsv_number(argv[1], published[k].group, published[k].name, &value[k]) == 0;
    if (!rc_check(read_ok, "the published modes read from %s", argv[1]))
        return rc_summary();

    const aerolin_model *m = &b747_fc2_model;
    aerolin_ws *ws = aerolin_ws_create(m);
    aerolin_flight *fl = aerolin_flight_create(m);
    int iq = -1, iu = -1, icm = -1, kind = -1;
    int found = aerolin_find_name(m, "q", &kind, &iq) == 0 && kind == AEROLIN_KIND_STATE &&
                aerolin_find_name(m, "u", &kind, &iu) == 0 && kind == AEROLIN_KIND_STATE &&
                aerolin_find_name(m, "Cm_M", &kind, &icm) == 0 && kind == AEROLIN_KIND_PARAM;
    if (!rc_check(ws && fl && found, "workspaces for %s; states q, u and parameter Cm_M",
                  m->name)) {
        aerolin_flight_free(fl);
        aerolin_ws_free(ws);
        return rc_summary();
    }
    double cm_m0 = m->param_defaults[icm];
    rc_check(cm_m0 == value[PUB_CM_M], "the model's Cm_M = %g is Table IX-2's %g", cm_m0,
             value[PUB_CM_M]);

    /* ---- (a) the model as it is, at its point "reference" */
    aerolin_linear lin;
    double mu0 = NAN, mw = NAN;
    int rc = aerolin_ws_use_point(ws, "reference");
    rc_check(rc == 0, "point 'reference' %s", aerolin_ws_message(ws));
    if (rc == 0)
        rc = linearize_mu(ws, &lin, iq, iu, &mu0);
    if (rc == 0) {
        double named_mu = NAN;
        int r = aerolin_linear_derivative(&lin, "M_u", &named_mu);
        rc_check(r == 0 && named_mu == mu0, "the named derivative M_u is the raw fx[q][u] (%.6g)",
                 named_mu);
        rc_check(rc_rel_err(mu0, M_U_FROM_TABLE_IX2) <= 0.005,
                 "as is: M_u = %.6g 1/(ft s), as Table IX-2 gives (%.3g, README); "
                 "Table IX-4 prints %.3g", mu0, M_U_FROM_TABLE_IX2, value[PUB_MU]);
        const expected_mode as_is[] = {
            {AEROLIN_MODE_SHORT_PERIOD, SP_WN, SP_ZETA, TOL, TOL, 1},
            {AEROLIN_MODE_DUTCH_ROLL, DR_WN, DR_ZETA, TOL, TOL, 1},
            {AEROLIN_MODE_ROLL, ROLL_INV_T, -1, TOL, 0, 1},
            {AEROLIN_MODE_SPIRAL, SPIRAL_INV_T, -1, TOL, 0, 1},
            {AEROLIN_MODE_PHUGOID, PH_WN, PH_ZETA, TOL_PHUGOID_WN_AS_IS, 0, 0},
        };
        check_modes(fl, &lin, as_is, RC_COUNT(as_is), "(a) as is");
    }

    /* ---- (b) Cm_M such that M_u is the printed 1.81e-4: M_u(Cm_M) is affine */
    double mu1 = NAN, mub = NAN, cm_m1 = 0.0;
    if (rc == 0) {
        rc = aerolin_ws_set(ws, "Cm_M", cm_m1);
        rc_check(rc == 0, "set Cm_M = %g %s", cm_m1, aerolin_ws_message(ws));
    }
    if (rc == 0)
        rc = linearize_mu(ws, &lin, iq, iu, &mu1);
    double slope = (mu1 - mu0) / (cm_m1 - cm_m0);
    double cm_m = cm_m0 + (value[PUB_MU] - mu0) / slope;
    if (rc == 0) {
        rc_check(isfinite(cm_m) && slope != 0,
                 "dM_u/dCm_M = %.6g; Cm_M = %.6g gives M_u = %.3g (Table IX-2 prints %g)", slope,
                 cm_m, value[PUB_MU], cm_m0);
        rc = aerolin_ws_set(ws, "Cm_M", cm_m);
        rc_check(rc == 0, "set Cm_M = %.6g %s", cm_m, aerolin_ws_message(ws));
    }
    if (rc == 0)
        rc = linearize_mu(ws, &lin, iq, iu, &mub);
    if (rc == 0) {
        rc_check(rc_rel_err(mub, value[PUB_MU]) <= 1e-9,
                 "(b) M_u = %.10g 1/(ft s), the printed %.3g (affine in Cm_M)", mub,
                 value[PUB_MU]);
        int r = aerolin_linear_derivative(&lin, "M_w", &mw);
        rc_check(r == 0 && rc_rel_err(mw, value[PUB_MW]) <= TOL_DERIVATIVE,
                 "(b) M_w = %.6g still matches Table IX-4 %.4g (%+.2f %%, limit %.0f %%)", mw,
                 value[PUB_MW], 100 * (mw - value[PUB_MW]) / value[PUB_MW],
                 100 * TOL_DERIVATIVE);
        const expected_mode report[] = {
            {AEROLIN_MODE_SHORT_PERIOD, SP_WN, SP_ZETA, TOL, TOL, 1},
            {AEROLIN_MODE_DUTCH_ROLL, DR_WN, DR_ZETA, TOL, TOL, 1},
            {AEROLIN_MODE_ROLL, ROLL_INV_T, -1, TOL, 0, 1},
            {AEROLIN_MODE_SPIRAL, SPIRAL_INV_T, -1, TOL, 0, 1},
            {AEROLIN_MODE_PHUGOID, PH_WN, PH_ZETA, TOL, TOL_PHUGOID_ZETA, 1},
        };
        check_modes(fl, &lin, report, RC_COUNT(report), "(b) printed M_u");
    }

    aerolin_flight_free(fl);
    aerolin_ws_free(ws);
    return rc_summary();
}
