/* test_modes_unit.c - modal analysis, mode naming and axis rotation on hand-built Navion and Boeing 747 matrices against published data. */
/*
 * Usage: modes_unit [NAVION_TSV B747_TSV] [--json FILE]
 * With the two TSV paths (the tree's copies: tests/data/cr96008_navion.tsv and
 * tests/data/cr2144_b747_fc2_power_approach.tsv) every published number
 * carried below is also checked against its row there. --json writes the JSON
 * of the Navion's modes to FILE for an external validity check.
 *
 * Expected values are the reports' numbers (or hand formulas stated next to
 * them), never this program's own output.
 */
#include "aerolin.h"
#include "refcheck.h"

#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#define PI 3.14159265358979323846

/* ---- published data ---------------------------------------------------------- */

/* Row groups of the reference files. */
#define DLON "dimensional_longitudinal"
#define DLAT "dimensional_lateral"
#define NDLON "nondim_longitudinal"
#define NDLAT "nondim_lateral"
#define COND "flight_condition"
#define EIG "eigenvalues_computed"

/* NASA CR-96008 (Teper 1969), Section X, Navion nominal: Table X-D (longitudinal) and X-E
 * (lateral) dimensional derivatives, stability axes, Ixz = 0; Section X condition. */
static const rc_row navion_rows[] = {
    {DLON, "X_u", -0.0451, 0}, {DLON, "X_w", 0.03607, 0}, {DLON, "Z_u", -0.3697, 0},
    {DLON, "Z_w", -2.0244, 0}, {DLON, "M_u", 0.0, 0}, {DLON, "M_w", -0.04997, 0},
    {DLON, "M_wdot", -0.005165, 0}, {DLON, "M_q", -2.0767, 0}, {DLAT, "Y_v", -0.2543, 0},
    {DLAT, "L_beta", -15.982, 0}, {DLAT, "L_p", -8.402, 0}, {DLAT, "L_r", 2.193, 0},
    {DLAT, "N_beta", 4.495, 0}, {DLAT, "N_p", -0.3498, 0}, {DLAT, "N_r", -0.7605, 0},
    {COND, "VT", 176.0, 0},
    /* eigenvalues recomputed from X-D/X-E in the reference file (the Navion roots usually
     * quoted from Nelson); its "modes" rows are the report's omega_n, zeta, 1/T */
    {EIG, "eig_short_period", -2.5105, 2.5919}, {EIG, "eig_phugoid", -0.0171, 0.2130},
    {EIG, "eig_roll", -8.4345, 0}, {EIG, "eig_spiral", -0.0088, 0},
    {EIG, "eig_dutch_roll", -0.4868, 2.3348},
};
enum { NX_U, NX_W, NZ_U, NZ_W, NM_U, NM_W, NM_WDOT, NM_Q, NY_V, NL_BETA, NL_P, NL_R, NN_BETA,
       NN_P, NN_R, N_VT, N_EIG_SP, N_EIG_PH, N_EIG_ROLL, N_EIG_SPIRAL, N_EIG_DR };
#define NAV(k) (navion_rows[k].value)
#define G_STD 32.174 /* the g the reference file's recomputation used */

/* NASA CR-2144 (Heffley & Jewell 1972), Section IX, Boeing 747-100 flight condition 2
 * (power approach): Table IX-3 (mass, condition), IX-2 (nondimensional, stability axes),
 * IX-4/IX-8 (dimensional, BODY axes, lateral primed), IX-5/IX-9 (modes). */
static const rc_row b747_rows[] = {
    /* Table IX-3 */
    {"mass", "W", 564032.0, 0}, {"mass", "Ix", 14200000.0, 0}, {"mass", "Iy", 32300000.0, 0},
    {"mass", "Iz", 45400000.0, 0}, {"mass", "Ixz", 870050.0, 0}, {COND, "VT", 278.0, 0},
    {COND, "qbar", 92.2, 0}, {COND, "alpha_trim", 5.7, 0}, {"geometry", "S", 5500.0, 0},
    {"geometry", "b", 195.68, 0}, {"geometry", "cbar", 27.31, 0}, {COND, "Mach", 0.249, 0},
    /* Table IX-4, body axes */
    {DLON, "X_u", -0.0108, 0}, {DLON, "Z_u", -0.15, 0}, {DLON, "M_u", 0.000181, 0},
    {DLON, "X_w", 0.106, 0}, {DLON, "Z_w", -0.613, 0}, {DLON, "M_w", -0.00193, 0},
    {DLON, "Z_wdot", 0.0338, 0}, {DLON, "Z_q", -7.58, 0}, {DLON, "M_wdot", -0.00024, 0},
    {DLON, "M_q", -0.437, 0}, {DLON, "X_de", 0.971, 0}, {DLON, "Z_de", -9.73, 0},
    {DLON, "M_de", -0.574, 0},
    /* Table IX-8, body axes, primed */
    {DLAT, "Y_v", -0.0997, 0}, {DLAT, "L'_beta", -1.63, 0}, {DLAT, "N'_beta", 0.247, 0},
    {DLAT, "L'_p", -1.1, 0}, {DLAT, "N'_p", -0.125, 0}, {DLAT, "L'_r", 0.198, 0},
    {DLAT, "N'_r", -0.229, 0}, {DLAT, "L'_da", 0.318, 0}, {DLAT, "N'_da", 0.03, 0},
    {DLAT, "Y*_dr", 0.0182, 0}, {DLAT, "L'_dr", 0.11, 0}, {DLAT, "N'_dr", -0.233, 0},
    /* Tables IX-5, IX-9 */
    {"modes", "short_period_omega_n", 0.91, 0}, {"modes", "short_period_zeta", 0.629, 0},
    {"modes", "phugoid_omega_n", 0.127, 0}, {"modes", "phugoid_zeta", 0.0228, 0},
    {"modes", "dutch_roll_omega_n", 0.746, 0}, {"modes", "dutch_roll_zeta", 0.107, 0},
    {"modes", "roll_subsidence_inv_T", 1.23, 0}, {"modes", "spiral_inv_T", 0.0465, 0},
    /* Table IX-2, stability axes */
    {NDLON, "CL", 1.11, 0}, {NDLON, "CD", 0.102, 0}, {NDLON, "CL_alpha", 5.7, 0},
    {NDLON, "CD_alpha", 0.66, 0}, {NDLON, "Cm_alpha", -1.26, 0}, {NDLON, "Cm_alphadot", -3.2, 0},
    {NDLON, "Cm_q", -20.8, 0}, {NDLON, "CL_M", -0.81, 0}, {NDLON, "Cm_M", 0.27, 0},
    {NDLON, "CL_de", 0.338, 0}, {NDLON, "Cm_de", -1.34, 0}, {NDLAT, "Cy_beta", -0.96, 0},
    {NDLAT, "Cl_beta", -0.221, 0}, {NDLAT, "Cn_beta", 0.15, 0}, {NDLAT, "Cl_p", -0.45, 0},
    {NDLAT, "Cn_p", -0.121, 0}, {NDLAT, "Cl_r", 0.101, 0}, {NDLAT, "Cn_r", -0.3, 0},
    {NDLAT, "Cl_da", 0.0461, 0}, {NDLAT, "Cn_da", 0.0064, 0}, {NDLAT, "Cy_dr", 0.175, 0},
    {NDLAT, "Cl_dr", 0.007, 0}, {NDLAT, "Cn_dr", -0.109, 0},
};
enum { B_W, B_IX, B_IY, B_IZ, B_IXZ, B_VT, B_QBAR, B_ALPHA, B_S, B_B, B_CBAR, B_MACH,
       B_XU, B_ZU, B_MU, B_XW, B_ZW, B_MW, B_ZWDOT, B_ZQ, B_MWDOT, B_MQ, B_XDE, B_ZDE, B_MDE,
       B_YV, B_LB, B_NB, B_LP, B_NP, B_LR, B_NR, B_LDA, B_NDA, B_YSDR, B_LDR, B_NDR,
       B_SP_WN, B_SP_Z, B_PH_WN, B_PH_Z, B_DR_WN, B_DR_Z, B_ROLL, B_SPIRAL,
       B_CL, B_CD, B_CLA, B_CDA, B_CMA, B_CMAD, B_CMQ, B_CLM, B_CMM, B_CLDE, B_CMDE, B_CYB,
       B_CLB, B_CNB, B_CLP, B_CNP, B_CLR, B_CNR, B_CLDA, B_CNDA, B_CYDR, B_CLDR, B_CNDR };
#define B7(k) (b747_rows[k].value)

/* ---- helpers -------------------------------------------------------------------- */

enum { U, V, W, P, Q, R, PHI, TH, NS };
static const char *const std_names[NS] = {"u", "v", "w", "p", "q", "r", "phi", "theta"};

static const aerolin_mode *find_kind(const aerolin_mode_set *s, int kind, int *count)
{
    const aerolin_mode *m = NULL;
    *count = 0;
    for (int k = 0; k < s->nmodes; k++)
        if (s->modes[k].kind == kind) {
            m = &s->modes[k];
            (*count)++;
        }
    return m;
}

/* The mode whose eigenvalue is nearest to (re, im >= 0). */
static const aerolin_mode *nearest(const aerolin_mode_set *s, double re, double im)
{
    const aerolin_mode *best = NULL;
    double bd = HUGE_VAL;
    for (int k = 0; k < s->nmodes; k++) {
        double d = hypot(s->modes[k].re - re, s->modes[k].im - fabs(im));
        if (d < bd) {
            bd = d;
            best = &s->modes[k];
        }
    }
    return best;
}

/* A z = lambda z for the normalised eigenvector z_i = mag_i exp(i phase_i), relative to |z|. */
static double eigen_residual(const double *A, int n, const aerolin_mode *m)
{
    double zr[16], zi[16], num = 0, den = 0;
    for (int i = 0; i < n; i++) {
        zr[i] = m->magnitude[i] * cos(m->phase_deg[i] * PI / 180);
        zi[i] = m->magnitude[i] * sin(m->phase_deg[i] * PI / 180);
        den += zr[i] * zr[i] + zi[i] * zi[i];
    }
    for (int i = 0; i < n; i++) {
        double ar = 0, ai = 0;
        for (int j = 0; j < n; j++) {
            ar += A[i + j * n] * zr[j];
            ai += A[i + j * n] * zi[j];
        }
        ar -= m->re * zr[i] - m->im * zi[i];
        ai -= m->re * zi[i] + m->im * zr[i];
        num += ar * ar + ai * ai;
    }
    return sqrt(num / den) / (hypot(m->re, m->im) + 1e-300);
}

/* The classic Navion state matrices (stability axes, u0 = VT, theta0 = 0, M_wdot substituted,
 * Z_wdot = Z_q = Y_p = Y_r = 0 as the report's tables leave them) at positions pos[] of an
 * n x n matrix. */
static void navion_matrix(double *A, int n, const int *pos, double M_w)
{
    memset(A, 0, sizeof(double) * (size_t)(n * n));
#define SET(i, j, v) A[pos[i] + pos[j] * n] = (v)
    double u0 = NAV(N_VT), g = G_STD, Mwd = NAV(NM_WDOT);
    SET(U, U, NAV(NX_U));
    SET(U, W, NAV(NX_W));
    SET(U, TH, -g);
    SET(W, U, NAV(NZ_U));
    SET(W, W, NAV(NZ_W));
    SET(W, Q, u0);
    SET(Q, U, NAV(NM_U) + Mwd * NAV(NZ_U));
    SET(Q, W, M_w + Mwd * NAV(NZ_W));
    SET(Q, Q, NAV(NM_Q) + Mwd * u0);
    SET(TH, Q, 1.0);
    /* lateral with v = beta u0: L_beta, N_beta are per radian of sideslip */
    SET(V, V, NAV(NY_V));
    SET(V, R, -u0);
    SET(V, PHI, g);
    SET(P, V, NAV(NL_BETA) / u0);
    SET(P, P, NAV(NL_P));
    SET(P, R, NAV(NL_R));
    SET(R, V, NAV(NN_BETA) / u0);
    SET(R, P, NAV(NN_P));
    SET(R, R, NAV(NN_R));
    SET(PHI, P, 1.0);
#undef SET
}

typedef struct expected_mode {
    int kind;
    double re, im;       /* published root */
    int ref;             /* expected reference state */
} expected_mode;

/* The five Navion modes: named exactly once, at the published roots (2 % in omega_n and zeta,
 * or in 1/T), with the right reference state and a true eigenvector. */
static void check_navion_modes(const aerolin_mode_set *s, const double *A, const char *label)
{
    const expected_mode want[] = {
        {AEROLIN_MODE_SHORT_PERIOD, navion_rows[N_EIG_SP].value, navion_rows[N_EIG_SP].im, TH},
        {AEROLIN_MODE_PHUGOID, navion_rows[N_EIG_PH].value, navion_rows[N_EIG_PH].im, TH},
        {AEROLIN_MODE_ROLL, navion_rows[N_EIG_ROLL].value, 0, PHI},
        {AEROLIN_MODE_SPIRAL, navion_rows[N_EIG_SPIRAL].value, 0, PHI},
        {AEROLIN_MODE_DUTCH_ROLL, navion_rows[N_EIG_DR].value, navion_rows[N_EIG_DR].im, PHI}};
    rc_check(s->nmodes == 5, "%s: 5 modes (got %d)", label, s->nmodes);
    for (size_t k = 0; k < sizeof want / sizeof want[0]; k++) {
        const expected_mode *e = &want[k];
        int count;
        const aerolin_mode *m = find_kind(s, e->kind, &count);
        const char *name = aerolin_mode_kind_name(e->kind);
        rc_check(count == 1 && m && m->named, "%s: %s found once (%d)", label, name, count);
        if (!m)
            continue;
        if (e->im != 0.0) {
            double wn = hypot(e->re, e->im), zeta = -e->re / wn;
            rc_check(rc_rel_err(m->wn, wn) <= 0.02 && rc_rel_err(m->zeta, zeta) <= 0.02,
                     "%s: %s wn %.5g (published %.5g), zeta %.4g (%.4g)", label, name, m->wn, wn,
                     m->zeta, zeta);
            /* period and time to half amplitude from the published root */
            rc_check(rc_rel_err(m->period, 2 * PI / e->im) <= 0.02 &&
                         rc_rel_err(m->t_half, log(2) / -e->re) <= 0.02 && m->t_double == 0,
                     "%s: %s period %.4g s (2pi/%.4g), t_half %.4g s", label, name, m->period,
                     e->im, m->t_half);
        } else {
            rc_check(m->im == 0 && rc_rel_err(-m->re, -e->re) <= 0.02 &&
                         rc_rel_err(m->tau, 1 / -e->re) <= 0.02 && m->period == 0,
                     "%s: %s 1/T %.5g (published %.5g), tau %.4g s", label, name, -m->re, -e->re,
                     m->tau);
        }
        rc_check(strcmp(s->state_names[m->ref], std_names[e->ref]) == 0 &&
                     fabs(m->magnitude[m->ref] - 1) < 1e-12 && fabs(m->phase_deg[m->ref]) < 1e-9,
                 "%s: %s eigenvector relative to %s", label, name, std_names[e->ref]);
        if (A) {
            double res = eigen_residual(A, s->n, m);
            rc_check(res < 1e-10, "%s: %s |A z - lambda z| / (|lambda| |z|) = %.2g", label, name,
                     res);
        }
    }
}

/* ---- Navion tests ------------------------------------------------------------------ */

static void test_navion(aerolin_modal *mw, const char *json_path)
{
    static const int order[NS] = {U, V, W, P, Q, R, PHI, TH};
    double A[64];
    navion_matrix(A, 8, order, NAV(NM_W));
    aerolin_statespace ss = {.which = AEROLIN_SUB_FULL, .n = 8, .state_names = std_names,
                             .A = A, .V0 = NAV(N_VT)};
    aerolin_mode_set s;
    int rc = aerolin_modal_compute(mw, &ss, &s);
    rc_check(rc == AEROLIN_OK, "navion 8x8: modal_compute rc %d %s", rc, aerolin_modal_message(mw));
    if (rc != AEROLIN_OK)
        return;
    check_navion_modes(&s, A, "navion 8x8");
    /* a block-diagonal A: each mode lies wholly in its group */
    int pure = 1;
    for (int k = 0; k < s.nmodes; k++)
        pure &= fmax(s.modes[k].share_longitudinal, s.modes[k].share_lateral) > 1 - 1e-12;
    rc_check(pure, "navion 8x8: every mode purely longitudinal or lateral");
    /* sorted by |lambda|: spiral, phugoid, Dutch roll, short period, roll */
    int sorted = 1;
    for (int k = 1; k < s.nmodes; k++)
        sorted &= s.modes[k].wn >= s.modes[k - 1].wn;
    rc_check(sorted, "navion 8x8: modes sorted by |lambda|");

    FILE *tmp = tmpfile();
    if (tmp) {
        rc = aerolin_print_modes_text(&s, 1, tmp);
        long size = ftell(tmp);
        char buf[8192] = {0};
        rewind(tmp);
        size_t got = fread(buf, 1, sizeof buf - 1, tmp);
        (void)got;
        fclose(tmp);
        rc_check(rc == 0 && size > 0 && strstr(buf, "short period") && strstr(buf, "Dutch roll") &&
                     strstr(buf, "eigenvector relative to theta"),
                 "navion 8x8: damp-style text table printed (%ld bytes)", size);
    }
    tmp = tmpfile();
    if (tmp) {
        rc = aerolin_print_modes_json(&s, tmp);
        char buf[16384] = {0};
        rewind(tmp);
        size_t got = fread(buf, 1, sizeof buf - 1, tmp);
        fclose(tmp);
        int depth = 0, balanced = 1;
        for (size_t i = 0; i < got; i++) {
            depth += (buf[i] == '{' || buf[i] == '[') - (buf[i] == '}' || buf[i] == ']');
            balanced &= depth >= 0;
        }
        rc_check(rc == 0 && buf[0] == '[' && got > 0 && buf[got - 1] == ']' && depth == 0 &&
                     balanced && strstr(buf, "\"name\": \"phugoid\"") &&
                     strstr(buf, "\"period\": null") && strstr(buf, "\"t_double\": null") &&
                     strstr(buf, "\"theta\": {\"magnitude\": 1, \"phase_deg\": 0}"),
                 "navion 8x8: JSON array printed (%zu bytes)", got);
    }
    if (json_path) {
        FILE *fp = fopen(json_path, "w");
        rc = fp ? aerolin_print_modes_json(&s, fp) : AEROLIN_ERR_IO;
        if (fp && fclose(fp) != 0)
            rc = AEROLIN_ERR_IO;
        rc_check(rc == 0, "navion 8x8: JSON written to %s", json_path);
    }

    /* The same aircraft with the states in another order: names follow the states. */
    static const char *const shuffled_names[NS] = {"theta", "r", "w", "phi", "u", "q", "p", "v"};
    int pos[NS];
    for (int i = 0; i < NS; i++)
        for (int j = 0; j < NS; j++)
            if (strcmp(shuffled_names[j], std_names[i]) == 0)
                pos[i] = j;
    double As[64];
    navion_matrix(As, 8, pos, NAV(NM_W));
    aerolin_statespace sh = {.which = AEROLIN_SUB_FULL, .n = 8, .state_names = shuffled_names,
                             .A = As, .V0 = NAV(N_VT)};
    rc = aerolin_modal_compute(mw, &sh, &s);
    rc_check(rc == AEROLIN_OK, "navion shuffled: rc %d", rc);
    if (rc == AEROLIN_OK) {
        int good = s.nmodes == 5;
        for (int k = 0; k < s.nmodes && good; k++)
            good &= s.modes[k].named;
        rc_check(good, "navion shuffled states: five named modes");
        const aerolin_mode *sp = nearest(&s, navion_rows[N_EIG_SP].value, navion_rows[N_EIG_SP].im);
        const aerolin_mode *sr = nearest(&s, navion_rows[N_EIG_SPIRAL].value, 0);
        rc_check(sp && sp->kind == AEROLIN_MODE_SHORT_PERIOD && sr &&
                     sr->kind == AEROLIN_MODE_SPIRAL &&
                     strcmp(s.state_names[sp->ref], "theta") == 0 &&
                     strcmp(s.state_names[sr->ref], "phi") == 0,
                 "navion shuffled states: short period and spiral at their roots, refs theta/phi");
    }

    /* The 4x4 subsystems on their own. */
    static const char *const lon_names[4] = {"u", "w", "q", "theta"};
    static const char *const lat_names[4] = {"v", "p", "r", "phi"};
    double Alon[16], Alat[16];
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            static const int lon[4] = {U, W, Q, TH}, lat[4] = {V, P, R, PHI};
            Alon[i + 4 * j] = A[lon[i] + 8 * lon[j]];
            Alat[i + 4 * j] = A[lat[i] + 8 * lat[j]];
        }
    aerolin_statespace sl = {.which = AEROLIN_SUB_LONGITUDINAL, .n = 4, .state_names = lon_names,
                             .A = Alon, .V0 = NAV(N_VT)};
    aerolin_statespace sd = {.which = AEROLIN_SUB_LATERAL, .n = 4, .state_names = lat_names,
                             .A = Alat, .V0 = NAV(N_VT)};
    aerolin_mode_set slon, slat;
    int rc1 = aerolin_modal_compute(mw, &sl, &slon), rc2 = aerolin_modal_compute(mw, &sd, &slat);
    rc_check(rc1 == 0 && rc2 == 0, "navion 4x4 subsystems computed");
    if (rc1 == 0 && rc2 == 0) {
        int c1, c2, c3, c4, c5;
        find_kind(&slon, AEROLIN_MODE_SHORT_PERIOD, &c1);
        find_kind(&slon, AEROLIN_MODE_PHUGOID, &c2);
        find_kind(&slat, AEROLIN_MODE_ROLL, &c3);
        find_kind(&slat, AEROLIN_MODE_SPIRAL, &c4);
        find_kind(&slat, AEROLIN_MODE_DUTCH_ROLL, &c5);
        rc_check(slon.nmodes == 2 && c1 == 1 && c2 == 1,
                 "navion longitudinal 4x4: short period and phugoid");
        rc_check(slat.nmodes == 3 && c3 == 1 && c4 == 1 && c5 == 1,
                 "navion lateral 4x4: roll, spiral, Dutch roll");
        /* both slots stay valid side by side */
        rc_check(slon.which == AEROLIN_SUB_LONGITUDINAL && slat.which == AEROLIN_SUB_LATERAL &&
                     strcmp(slon.state_names[0], "u") == 0 && strcmp(slat.state_names[0], "v") == 0,
                 "longitudinal and lateral results kept in separate slots");
        const aerolin_mode *dr = find_kind(&slat, AEROLIN_MODE_DUTCH_ROLL, &c5);
        rc_check(dr && eigen_residual(Alat, 4, dr) < 1e-10,
                 "navion lateral 4x4: Dutch roll eigenvector");
    }
}

/* Mixing longitudinal and lateral states (an orthogonal similarity: the eigenvalues stay, the
 * eigenvectors spread over both groups) must turn the mixed modes into "coupled" ones. */
static void test_coupled(aerolin_modal *mw)
{
    static const int order[NS] = {U, V, W, P, Q, R, PHI, TH};
    double A[64], T[64] = {0}, TA[64], M[64];
    navion_matrix(A, 8, order, NAV(NM_W));
    for (int i = 0; i < 8; i++)
        T[i + 8 * i] = 1;
    const double c = cos(PI / 4), s = sin(PI / 4);
    const int pairs[3][2] = {{W, V}, {Q, R}, {TH, PHI}};
    for (int k = 0; k < 3; k++) {
        int a = pairs[k][0], b = pairs[k][1];
        T[a + 8 * a] = c;
        T[a + 8 * b] = s;
        T[b + 8 * a] = -s;
        T[b + 8 * b] = c;
    }
    for (int i = 0; i < 8; i++) /* M = T A T^T */
        for (int j = 0; j < 8; j++) {
            double x = 0;
            for (int k = 0; k < 8; k++)
                x += T[i + 8 * k] * A[k + 8 * j];
            TA[i + 8 * j] = x;
        }
    for (int i = 0; i < 8; i++)
        for (int j = 0; j < 8; j++) {
            double x = 0;
            for (int k = 0; k < 8; k++)
                x += TA[i + 8 * k] * T[j + 8 * k];
            M[i + 8 * j] = x;
        }
    aerolin_statespace ss = {.which = AEROLIN_SUB_FULL, .n = 8, .state_names = std_names,
                             .A = M, .V0 = NAV(N_VT)};
    aerolin_mode_set set;
    int rc = aerolin_modal_compute(mw, &ss, &set);
    rc_check(rc == 0 && set.nmodes == 5, "coupled: modes computed");
    if (rc != 0)
        return;
    struct {
        const char *what;
        int row, kind;
    } want[] = {{"short-period root", N_EIG_SP, AEROLIN_MODE_COUPLED_OSCILLATORY},
                {"phugoid root", N_EIG_PH, AEROLIN_MODE_COUPLED_OSCILLATORY},
                {"Dutch-roll root", N_EIG_DR, AEROLIN_MODE_COUPLED_OSCILLATORY},
                {"spiral root", N_EIG_SPIRAL, AEROLIN_MODE_COUPLED_REAL},
                /* p is not mixed, but phi is: in nondimensional states the roll mode is
                 * mostly bank angle (p_hat = p b/2V0 = lambda b/2V0 phi is below phi; here
                 * without b, p/V0), so half of it moves into theta and it is coupled too */
                {"roll root", N_EIG_ROLL, AEROLIN_MODE_COUPLED_REAL}};
    for (size_t k = 0; k < sizeof want / sizeof want[0]; k++) {
        const aerolin_mode *m = nearest(&set, navion_rows[want[k].row].value,
                                        navion_rows[want[k].row].im);
        double wn = hypot(navion_rows[want[k].row].value, navion_rows[want[k].row].im);
        rc_check(m && m->kind == want[k].kind && rc_rel_err(m->wn, wn) < 0.02,
                 "coupled: %s -> '%s' (want '%s'), lon share %.2f lat share %.2f", want[k].what,
                 m ? m->name : "?", aerolin_mode_kind_name(want[k].kind),
                 m ? m->share_longitudinal : 0, m ? m->share_lateral : 0);
    }
}

/* A short period split into two real roots (static stability M_w cut to -0.001 1/(ft s)):
 * no mode may be called short period; the two roots are "longitudinal real". */
static void test_split_short_period(aerolin_modal *mw)
{
    static const char *const lon_names[4] = {"u", "w", "q", "theta"};
    static const int order[NS] = {U, V, W, P, Q, R, PHI, TH};
    const double Mw = -0.001;
    double A8[64], A[16];
    navion_matrix(A8, 8, order, Mw);
    static const int lon[4] = {U, W, Q, TH};
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            A[i + 4 * j] = A8[lon[i] + 8 * lon[j]];
    /* the short-period approximation lambda^2 - (Z_w + M_q') lambda + Z_w M_q' - u0 M_w' has
     * real roots here (hand check of the premise) */
    double Mq1 = NAV(NM_Q) + NAV(NM_WDOT) * NAV(N_VT), Mw1 = Mw + NAV(NM_WDOT) * NAV(NZ_W);
    double tr = NAV(NZ_W) + Mq1, det = NAV(NZ_W) * Mq1 - NAV(N_VT) * Mw1;
    rc_check(tr * tr - 4 * det > 0, "split short period: premise, discriminant %.3g > 0",
             tr * tr - 4 * det);
    aerolin_statespace ss = {.which = AEROLIN_SUB_LONGITUDINAL, .n = 4, .state_names = lon_names,
                             .A = A, .V0 = NAV(N_VT)};
    aerolin_mode_set s;
    int rc = aerolin_modal_compute(mw, &ss, &s);
    rc_check(rc == 0, "split short period: computed");
    if (rc != 0)
        return;
    int nsp, nreal, nfast_real = 0;
    find_kind(&s, AEROLIN_MODE_SHORT_PERIOD, &nsp);
    find_kind(&s, AEROLIN_MODE_LONGITUDINAL_REAL, &nreal);
    for (int k = 0; k < s.nmodes; k++)
        nfast_real += s.modes[k].im == 0 && s.modes[k].wn > 1.0 &&
                      s.modes[k].kind == AEROLIN_MODE_LONGITUDINAL_REAL;
    rc_check(nsp == 0 && nfast_real == 2,
             "split short period: no 'short period', two fast 'longitudinal real' roots (%d, %d)",
             nsp, nfast_real);
    for (int k = 0; k < s.nmodes; k++)
        printf("     %-26s %10.4g %+10.4gi\n", s.modes[k].name, s.modes[k].re, s.modes[k].im);
}

/* Two extra states forming a lightly damped oscillator (x1' = x2, x2' = -4 x1 - 0.4 x2, roots
 * -0.2 +- 1.99i) that drives the pitch equation: a third oscillatory mode that is neither
 * short period nor phugoid ("other oscillatory"); the five aircraft modes keep their names. */
static void test_extra_states(aerolin_modal *mw)
{
    static const char *const names[10] = {"u", "v", "w", "p", "q", "r", "phi", "theta", "x1", "x2"};
    static const int order[NS] = {U, V, W, P, Q, R, PHI, TH};
    double A8[64], A[100] = {0};
    navion_matrix(A8, 8, order, NAV(NM_W));
    for (int i = 0; i < 8; i++)
        for (int j = 0; j < 8; j++)
            A[i + 10 * j] = A8[i + 8 * j];
    A[8 + 10 * 9] = 1;
    A[9 + 10 * 8] = -4;
    A[9 + 10 * 9] = -0.4;
    A[Q + 10 * 8] = 0.05; /* x1 -> pitch moment */
    aerolin_modal *big = aerolin_modal_create(10);
    rc_check(big != NULL, "extra states: 10-state modal workspace");
    if (!big)
        return;
    aerolin_statespace ss = {.which = AEROLIN_SUB_FULL, .n = 10, .state_names = names, .A = A,
                             .V0 = NAV(N_VT)};
    aerolin_mode_set s;
    int rc = aerolin_modal_compute(big, &ss, &s);
    rc_check(rc == 0 && s.nmodes == 6, "extra states: 6 modes (%d)", s.nmodes);
    if (rc == 0) {
        const aerolin_mode *m = nearest(&s, -0.2, sqrt(4 - 0.04));
        rc_check(m && m->kind == AEROLIN_MODE_OTHER_OSCILLATORY && !m->named,
                 "extra states: the x1-x2 oscillation is '%s' (share of other states %.2f)",
                 m ? m->name : "?", m ? m->share_other : 0);
        int named = 0;
        for (int k = 0; k < s.nmodes; k++)
            named += s.modes[k].named;
        rc_check(named == 5, "extra states: the five aircraft modes still named (%d)", named);
    }
    aerolin_modal_free(big);
    (void)mw;
}

/* Two real lateral roots whose eigenvectors both look like a spiral (bank angle largest, yaw
 * more than roll, little sideslip): the name must go to neither. A = S diag(lambda) S^-1 with
 * chosen eigenvectors (columns of S, states v p r phi, V0 = 100 so v/V0 = v/100). */
static void test_uniqueness(aerolin_modal *mw)
{
    static const char *const lat_names[4] = {"v", "p", "r", "phi"};
    const double lambda[4] = {-0.01, -0.05, -8.0, -1.0};
    const double S[16] = {
        0.5, -0.01, 0.10, 1.0,  /* spiral-like */
        1.0, -0.05, 0.20, 1.0,  /* spiral-like too */
        2.0, -8.00, 0.30, 1.0,  /* roll: p dominated */
        100.0, 0.02, 0.05, 0.1, /* sideslip (v/V0 = 1) */
    };
    /* A S = S Lambda  <=>  S^T A^T = (S Lambda)^T: solve for A^T */
    double St[16], R[16];
    lapack_int ipiv[4];
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            St[i + 4 * j] = S[j + 4 * i];
            R[i + 4 * j] = S[j + 4 * i] * lambda[i]; /* (S Lambda)^T [i][j] = S[j][i] lambda_i */
        }
    lapack_int info = LAPACKE_dgesv(LAPACK_COL_MAJOR, 4, 4, St, 4, ipiv, R, 4);
    double A[16];
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            A[i + 4 * j] = R[j + 4 * i];
    aerolin_statespace ss = {.which = AEROLIN_SUB_LATERAL, .n = 4, .state_names = lat_names,
                             .A = A, .V0 = 100};
    aerolin_mode_set s;
    int rc = info == 0 ? aerolin_modal_compute(mw, &ss, &s) : -100;
    rc_check(rc == 0 && s.nmodes == 4, "uniqueness: 4 real lateral modes (rc %d)", rc);
    if (rc != 0)
        return;
    int nspiral, nroll, nreal;
    find_kind(&s, AEROLIN_MODE_SPIRAL, &nspiral);
    find_kind(&s, AEROLIN_MODE_ROLL, &nroll);
    find_kind(&s, AEROLIN_MODE_LATERAL_REAL, &nreal);
    const aerolin_mode *a = nearest(&s, -0.01, 0), *b = nearest(&s, -0.05, 0);
    rc_check(nspiral == 0 && nroll == 1 && nreal == 3 && a->kind == AEROLIN_MODE_LATERAL_REAL &&
                 b->kind == AEROLIN_MODE_LATERAL_REAL,
             "uniqueness: two spiral-like roots -> both 'lateral real', roll still named");
}

static void test_errors(aerolin_modal *mw)
{
    static const int order[NS] = {U, V, W, P, Q, R, PHI, TH};
    double A[64];
    navion_matrix(A, 8, order, NAV(NM_W));
    aerolin_statespace ss = {.which = AEROLIN_SUB_FULL, .n = 8, .state_names = std_names,
                             .A = A, .V0 = NAV(N_VT)};
    aerolin_mode_set s;
    A[Q + 8 * W] = NAN;
    int rc = aerolin_modal_compute(mw, &ss, &s);
    rc_check(rc == AEROLIN_NONFINITE && strstr(aerolin_modal_message(mw), "A[q][w] is NaN"),
             "errors: NaN in A -> AEROLIN_NONFINITE '%s'", aerolin_modal_message(mw));
    navion_matrix(A, 8, order, NAV(NM_W));
    ss.V0 = 0;
    rc = aerolin_modal_compute(mw, &ss, &s);
    rc_check(rc == AEROLIN_ERR_VALUE, "errors: V0 = 0 -> AEROLIN_ERR_VALUE '%s'",
             aerolin_modal_message(mw));
    ss.V0 = NAV(N_VT);
    ss.n = 9;
    rc = aerolin_modal_compute(mw, &ss, &s);
    rc_check(rc == AEROLIN_ERR_ARGUMENT,
             "errors: order above the workspace size -> argument error");
    ss.n = 8;
    ss.which = 7;
    rc = aerolin_modal_compute(mw, &ss, &s);
    rc_check(rc == AEROLIN_ERR_ARGUMENT, "errors: unknown subsystem -> argument error");
    rc_check(aerolin_modal_create(0) == NULL, "errors: modal workspace of order 0 refused");
}

/* ---- Boeing 747: a hand-built body-axis linearisation ------------------------------ */

enum { IN_DE, IN_DA, IN_DR, NU747 };
enum { OUT_CL, OUT_CM, OUT_CLROLL, NY747 };
enum { PAR_IX, PAR_IZ, PAR_IXZ, PAR_CBAR, PAR_B, NP747 };
static const char *const b747_inputs[NU747] = {"de", "da", "dr"};
static const char *const b747_outputs[NY747] = {"CL", "Cm", "Cl"};
static const char *const b747_params[NP747] = {"Ix", "Iz", "Ixz", "cbar", "b"};

typedef struct b747 {
    aerolin_model model;
    double pdef[NP747];
    double x[NS], xd[NS], f[NS], u[NU747], y[NY747];
    double A[NS * NS], B[NS * NU747], C[NY747 * NS], D[NY747 * NU747];
    double fx[NS * NS], fxd[NS * NS], fu[NS * NU747];
    double yx[NY747 * NS], yxd[NY747 * NS], yu[NY747 * NU747];
    aerolin_linear lin;
    double alpha0, V, U0, W0, mass, c0, s0;
} b747;

/* The body-axis small-perturbation equations with CR-2144's Table IX-4/IX-8 derivatives at
 * theta0 = alpha0 (level flight), in implicit form: f = fx x + fxd xdot + fu u, including the
 * rigid-body kinematic terms (-q w, q u, p w - r u) and gravity. The outputs CL, Cm, Cl are
 * built from Table IX-2 (stability axes) and carried to body axes by hand:
 * d/du_b = c d/du_s - s d/dw_s, d/dw_b = s d/du_s + c d/dw_s, likewise p, r. */
static void build_747(b747 *b)
{
    memset(b, 0, sizeof *b);
    b->pdef[PAR_IX] = B7(B_IX);
    b->pdef[PAR_IZ] = B7(B_IZ);
    b->pdef[PAR_IXZ] = B7(B_IXZ);
    b->pdef[PAR_CBAR] = B7(B_CBAR);
    b->pdef[PAR_B] = B7(B_B);
    b->model = (aerolin_model){.abi_version = AEROLIN_ABI_VERSION, .name = "b747_hand",
                               .description = "hand-built CR-2144 FC2 linearisation",
                               .nx = NS, .nu = NU747, .ny = NY747, .np = NP747,
                               .state_names = std_names, .input_names = b747_inputs,
                               .output_names = b747_outputs, .param_names = b747_params,
                               .param_defaults = b->pdef};
    double VT = B7(B_VT), a0 = B7(B_ALPHA) * PI / 180, g = G_STD;
    double c = cos(a0), s = sin(a0), U0 = VT * c, W0 = VT * s, th0 = a0;
    b->alpha0 = a0;
    b->V = VT;
    b->U0 = U0;
    b->W0 = W0;
    b->c0 = c;
    b->s0 = s;
    b->mass = B7(B_W) / g;
    b->x[U] = U0;
    b->x[W] = W0;
    b->x[TH] = th0;
#define FX(i, j) b->fx[(i) + (j) * NS]
#define FU(i, j) b->fu[(i) + (j) * NS]
    FX(U, U) = B7(B_XU);
    FX(U, W) = B7(B_XW);
    FX(U, Q) = -W0;
    FX(U, TH) = -g * cos(th0);
    FU(U, IN_DE) = B7(B_XDE);
    FX(W, U) = B7(B_ZU);
    FX(W, W) = B7(B_ZW);
    b->fxd[W + W * NS] = B7(B_ZWDOT);
    FX(W, Q) = B7(B_ZQ) + U0;
    FX(W, TH) = -g * sin(th0);
    FU(W, IN_DE) = B7(B_ZDE);
    FX(Q, U) = B7(B_MU);
    FX(Q, W) = B7(B_MW);
    b->fxd[Q + W * NS] = B7(B_MWDOT);
    FX(Q, Q) = B7(B_MQ);
    FU(Q, IN_DE) = B7(B_MDE);
    FX(TH, Q) = 1;
    FX(V, V) = B7(B_YV);
    FX(V, P) = W0;
    FX(V, R) = -U0;
    FX(V, PHI) = g * cos(th0);
    FU(V, IN_DR) = B7(B_YSDR) * VT; /* Y*_dr = Y_dr / V */
    FX(P, V) = B7(B_LB) / VT;      /* per radian of sideslip, beta = v / V */
    FX(P, P) = B7(B_LP);
    FX(P, R) = B7(B_LR);
    FU(P, IN_DA) = B7(B_LDA);
    FU(P, IN_DR) = B7(B_LDR);
    FX(R, V) = B7(B_NB) / VT;
    FX(R, P) = B7(B_NP);
    FX(R, R) = B7(B_NR);
    FU(R, IN_DA) = B7(B_NDA);
    FU(R, IN_DR) = B7(B_NDR);
    FX(PHI, P) = 1;
    FX(PHI, R) = tan(th0);
    /* A = (I - fxd)^-1 fx: only der(w) appears, in the w and q rows */
    double zw = b->fxd[W + W * NS], mwd = b->fxd[Q + W * NS];
    memcpy(b->A, b->fx, sizeof b->A);
    memcpy(b->B, b->fu, sizeof b->B);
    for (int j = 0; j < NS; j++) {
        b->A[W + j * NS] = b->fx[W + j * NS] / (1 - zw);
        b->A[Q + j * NS] = b->fx[Q + j * NS] + mwd * b->A[W + j * NS];
    }
    for (int j = 0; j < NU747; j++) {
        b->B[W + j * NS] = b->fu[W + j * NS] / (1 - zw);
        b->B[Q + j * NS] = b->fu[Q + j * NS] + mwd * b->B[W + j * NS];
    }
    /* outputs, stability-axis partials first (alpha = w_s/V, u_s/V, qhat = q cbar/2V, ...) */
    double cb = B7(B_CBAR), bs = B7(B_B), M = B7(B_MACH);
    double dCL_dus = M * B7(B_CLM) / VT, dCL_dws = B7(B_CLA) / VT;
    double dCm_dus = M * B7(B_CMM) / VT, dCm_dws = B7(B_CMA) / VT;
    double dCm_dq = B7(B_CMQ) * cb / (2 * VT), dCm_dwsdot = B7(B_CMAD) * cb / (2 * VT) / VT;
    double dCl_dvs = B7(B_CLB) / VT, dCl_dps = B7(B_CLP) * bs / (2 * VT);
    double dCl_drs = B7(B_CLR) * bs / (2 * VT);
#define YX(o, j) b->yx[(o) + (j) * NY747]
    YX(OUT_CL, U) = c * dCL_dus - s * dCL_dws;
    YX(OUT_CL, W) = s * dCL_dus + c * dCL_dws;
    YX(OUT_CM, U) = c * dCm_dus - s * dCm_dws;
    YX(OUT_CM, W) = s * dCm_dus + c * dCm_dws;
    YX(OUT_CM, Q) = dCm_dq;
    b->yxd[OUT_CM + U * NY747] = -s * dCm_dwsdot;
    b->yxd[OUT_CM + W * NY747] = c * dCm_dwsdot;
    YX(OUT_CLROLL, V) = dCl_dvs;
    YX(OUT_CLROLL, P) = c * dCl_dps - s * dCl_drs;
    YX(OUT_CLROLL, R) = s * dCl_dps + c * dCl_drs;
    b->yu[OUT_CL + IN_DE * NY747] = B7(B_CLDE);
    b->yu[OUT_CM + IN_DE * NY747] = B7(B_CMDE);
    b->yu[OUT_CLROLL + IN_DA * NY747] = B7(B_CLDA);
    b->yu[OUT_CLROLL + IN_DR * NY747] = B7(B_CLDR);
    for (int o = 0; o < NY747; o++) { /* C = yx + yxd A, D = yu + yxd B */
        for (int j = 0; j < NS; j++) {
            double v = b->yx[o + j * NY747];
            for (int k = 0; k < NS; k++)
                v += b->yxd[o + k * NY747] * b->A[k + j * NS];
            b->C[o + j * NY747] = v;
        }
        for (int j = 0; j < NU747; j++) {
            double v = b->yu[o + j * NY747];
            for (int k = 0; k < NS; k++)
                v += b->yxd[o + k * NY747] * b->B[k + j * NS];
            b->D[o + j * NY747] = v;
        }
    }
    b->lin = (aerolin_linear){.model = &b->model, .nx = NS, .nu = NU747, .ny = NY747,
                              .np = NP747, .x = b->x, .u = b->u, .p = b->pdef, .xd = b->xd,
                              .f = b->f, .y = b->y, .A = b->A, .B = b->B, .C = b->C, .D = b->D,
                              .fx = b->fx, .fxd = b->fxd, .fu = b->fu, .yx = b->yx,
                              .yxd = b->yxd, .yu = b->yu};
#undef FX
#undef FU
#undef YX
}

static double max_abs_diff(const double *a, const double *b, int n, double *scale)
{
    double d = 0, m = 0;
    for (int i = 0; i < n; i++) {
        d = fmax(d, fabs(a[i] - b[i]));
        m = fmax(m, fabs(a[i]));
    }
    *scale = m;
    return d;
}

static void test_747(void)
{
    static b747 bb;
    b747 *b = &bb;
    build_747(b);
    aerolin_flight *fl = aerolin_flight_create(&b->model);
    rc_check(fl != NULL, "747: flight workspace");
    if (!fl)
        return;
    int rc;

    /* the published modes from the published body-axis derivatives */
    aerolin_mode_set body, stab;
    rc = aerolin_flight_modes(fl, &b->lin, AEROLIN_SUB_FULL, &body);
    rc_check(rc == 0, "747 body: modes rc %d %s", rc, aerolin_flight_message(fl));
    if (rc != 0) {
        aerolin_flight_free(fl);
        return;
    }
    struct {
        int kind;
        double wn_or_invT, zeta, tol_wn, tol_zeta;
    } want[] = {{AEROLIN_MODE_SHORT_PERIOD, B7(B_SP_WN), B7(B_SP_Z), 0.03, 0.03},
                /* phugoid damping is very sensitive to rounding in the printed derivatives
                 * (reference README): 10 % */
                {AEROLIN_MODE_PHUGOID, B7(B_PH_WN), B7(B_PH_Z), 0.03, 0.10},
                {AEROLIN_MODE_DUTCH_ROLL, B7(B_DR_WN), B7(B_DR_Z), 0.03, 0.03},
                {AEROLIN_MODE_ROLL, B7(B_ROLL), 0, 0.03, 0},
                {AEROLIN_MODE_SPIRAL, B7(B_SPIRAL), 0, 0.03, 0}};
    for (size_t k = 0; k < sizeof want / sizeof want[0]; k++) {
        int count;
        const aerolin_mode *m = find_kind(&body, want[k].kind, &count);
        const char *nm = aerolin_mode_kind_name(want[k].kind);
        if (!m || count != 1) {
            rc_check(0, "747 body: %s found once (%d)", nm, count);
            continue;
        }
        if (want[k].zeta > 0)
            rc_check(rc_rel_err(m->wn, want[k].wn_or_invT) <= want[k].tol_wn &&
                         rc_rel_err(m->zeta, want[k].zeta) <= want[k].tol_zeta,
                     "747 body: %s wn %.4g (CR-2144 %.4g), zeta %.4g (%.4g)", nm, m->wn,
                     want[k].wn_or_invT, m->zeta, want[k].zeta);
        else
            rc_check(m->im == 0 && rc_rel_err(-m->re, want[k].wn_or_invT) <= want[k].tol_wn,
                     "747 body: %s 1/T %.4g (CR-2144 %.4g)", nm, -m->re, want[k].wn_or_invT);
    }

    /* rotation: alpha0, a hand-rotated entry, the round trip, invariant eigenvalues */
    double alpha0;
    rc = aerolin_axes_alpha0(fl, &b->lin, &alpha0);
    rc_check(rc == 0 && fabs(alpha0 - b->alpha0) < 1e-14, "747: alpha0 = %.6f deg (5.7)",
             alpha0 * 180 / PI);
    aerolin_linear sl;
    rc = aerolin_axes_transform(fl, &b->lin, AEROLIN_AXES_STABILITY, &sl, &alpha0);
    rc_check(rc == 0, "747: body -> stability rc %d %s", rc, aerolin_flight_message(fl));
    if (rc != 0) {
        aerolin_flight_free(fl);
        return;
    }
    double c = b->c0, s = b->s0;
    /* X_u_s = c^2 X_u + c s (X_w + Z_u) + s^2 Z_w (T fx T^T, by hand) */
    double xus = c * c * B7(B_XU) + c * s * (B7(B_XW) + B7(B_ZU)) + s * s * B7(B_ZW);
    rc_check(fabs(sl.fx[U + U * NS] - xus) < 1e-14 && fabs(sl.x[U] - b->V) < 1e-10 &&
                 fabs(sl.x[W]) < 1e-10,
             "747: stability fx[u][u] = %.6g (hand %.6g), u_s = V, w_s = 0", sl.fx[U + U * NS],
             xus);
    /* the kinematic q terms rotate into (-w_s0, u_s0) = (0, V) */
    rc_check(fabs(sl.fx[U + Q * NS] - (c * (-b->W0) + s * (B7(B_ZQ) + b->U0)) ) < 1e-12 &&
                 fabs(sl.fx[TH + TH * NS]) == 0 && fabs(sl.fx[U + TH * NS] + G_STD) < 1e-12 &&
                 fabs(sl.fx[W + TH * NS]) < 1e-12,
             "747: stability gravity terms -g (u row) and 0 (w row) at theta0 = alpha0");
    static double A_s[NS * NS], fx_s[NS * NS];
    memcpy(A_s, sl.A, sizeof A_s);
    memcpy(fx_s, sl.fx, sizeof fx_s);
    rc = aerolin_flight_modes(fl, &sl, AEROLIN_SUB_FULL, &stab);
    rc_check(rc == 0 && stab.nmodes == body.nmodes, "747 stability: modes");
    if (rc == 0) {
        int same = stab.nmodes == body.nmodes;
        for (int k = 0; k < stab.nmodes && same; k++)
            same &= fabs(stab.modes[k].re - body.modes[k].re) <= 1e-9 * body.modes[k].wn &&
                    fabs(stab.modes[k].im - body.modes[k].im) <= 1e-9 * body.modes[k].wn &&
                    stab.modes[k].kind == body.modes[k].kind;
        rc_check(same, "747: eigenvalues and names identical in body and stability axes");
    }
    aerolin_linear back;
    rc = aerolin_axes_rotate(fl, &sl, -alpha0, &back); /* in = the previous result */
    rc_check(rc == 0, "747: stability -> body rc %d", rc);
    if (rc == 0) {
        double sc, d;
        int ok = 1;
        d = max_abs_diff(b->A, back.A, NS * NS, &sc);
        ok &= d <= 1e-13 * sc;
        d = max_abs_diff(b->B, back.B, NS * NU747, &sc);
        ok &= d <= 1e-13 * sc;
        d = max_abs_diff(b->fxd, back.fxd, NS * NS, &sc);
        ok &= d <= 1e-13 * sc;
        d = max_abs_diff(b->C, back.C, NY747 * NS, &sc);
        ok &= d <= 1e-13 * sc;
        d = max_abs_diff(b->x, back.x, NS, &sc);
        ok &= d <= 1e-13 * sc;
        rc_check(ok, "747: body -> stability -> body returns A, B, fxd, C, x");
        d = max_abs_diff(A_s, b->A, NS * NS, &sc);
        rc_check(d > 1e-3 * sc, "747: the stability-axis A differs from the body-axis A (%.3g)", d);
    }

    /* Stability-axis derivatives (rotated from the printed body-axis ones, within 2 %) against
     * Table IX-2 by the textbook formulas (stability axes,
     * per unit mass / inertia, CD_M = 0 as not tabulated, thrust independent of speed):
     * X_u = -qS (2 CD)/(m V), X_w = qS (CL - CD_alpha)/(m V), Z_u = -qS (2 CL + M CL_M)/(m V),
     * Z_w = -qS (CL_alpha + CD)/(m V), M_w = qS c Cm_alpha/(Iy V), M_q = qS c^2 Cm_q/(2 Iy V),
     * Z_de = -qS CL_de/m, M_de = qS c Cm_de/Iy, Y_v = qS CY_beta/(m V), Y_dr = qS CY_dr/m,
     * L_x = qS b Cl_x/Ix_s (x = beta, da, dr), L_p = qS b^2 Cl_p/(2 V Ix_s) (also r), N with
     * Iz_s; the stability-axis inertias from the body ones (Etkin):
     * Ix_s = Ix c^2 + Iz s^2 - Ixz sin 2a, Iz_s = Ix s^2 + Iz c^2 + Ixz sin 2a,
     * Ixz_s = (Ix - Iz) sin(2a)/2 + Ixz cos 2a. Primed: the reference README's
     * L' = (L + (Ixz/Ix) N)/(1 - Ixz^2/(Ix Iz)), N' = (N + (Ixz/Iz) L)/(same). */
    aerolin_flight_derivs d;
    rc = aerolin_flight_derivatives(fl, &b->lin, AEROLIN_AXES_STABILITY, &d);
    rc_check(rc == 0 && fabs(d.alpha0 - b->alpha0) < 1e-14, "747: stability derivatives rc %d %s",
             rc, aerolin_flight_message(fl));
    if (rc == 0) {
        double qS = B7(B_QBAR) * B7(B_S), m = b->mass, V = b->V, Vb = b->V, cb = B7(B_CBAR);
        double bs = B7(B_B), a = b->alpha0, Ix = B7(B_IX), Iz = B7(B_IZ), Ixz = B7(B_IXZ);
        double Ixs = Ix * c * c + Iz * s * s - Ixz * sin(2 * a);
        double Izs = Ix * s * s + Iz * c * c + Ixz * sin(2 * a);
        double Ixzs = 0.5 * (Ix - Iz) * sin(2 * a) + Ixz * cos(2 * a);
        double Lb = qS * bs * B7(B_CLB) / Ixs, Nb = qS * bs * B7(B_CNB) / Izs;
        double Lp = qS * bs * bs * B7(B_CLP) / (2 * Vb * Ixs), Np = qS * bs * bs * B7(B_CNP) / (2 * Vb * Izs);
        double Lr = qS * bs * bs * B7(B_CLR) / (2 * Vb * Ixs), Nr = qS * bs * bs * B7(B_CNR) / (2 * Vb * Izs);
        double Lda = qS * bs * B7(B_CLDA) / Ixs, Nda = qS * bs * B7(B_CNDA) / Izs;
        double Ldr = qS * bs * B7(B_CLDR) / Ixs, Ndr = qS * bs * B7(B_CNDR) / Izs;
        double den = 1 - Ixzs * Ixzs / (Ixs * Izs);
#define PRIME_L(L, N) (((L) + (Ixzs / Ixs) * (N)) / den)
#define PRIME_N(L, N) (((N) + (Ixzs / Izs) * (L)) / den)
        struct {
            const char *name;
            double expect, tol;
        } rows[] = {
            {"X_u", -qS * 2 * B7(B_CD) / (m * V), 0.02},
            {"X_w", qS * (B7(B_CL) - B7(B_CDA)) / (m * V), 0.02},
            {"Z_u", -qS * (2 * B7(B_CL) + B7(B_MACH) * B7(B_CLM)) / (m * V), 0.02},
            {"Z_w", -qS * (B7(B_CLA) + B7(B_CD)) / (m * V), 0.02},
            {"M_w", qS * cb * B7(B_CMA) / (B7(B_IY) * V), 0.02},
            {"M_q", qS * cb * cb * B7(B_CMQ) / (2 * B7(B_IY) * V), 0.02},
            {"Z_de", -qS * B7(B_CLDE) / m, 0.02},
            {"M_de", qS * cb * B7(B_CMDE) / B7(B_IY), 0.02},
            {"Y_v", qS * B7(B_CYB) / (m * V), 0.02},
            {"Y_dr", qS * B7(B_CYDR) / m, 0.02},
            {"L_beta", Lb, 0.02}, {"L_p", Lp, 0.02}, {"L_r", Lr, 0.02},
            {"L_da", Lda, 0.02}, {"L_dr", Ldr, 0.02},
            {"N_beta", Nb, 0.02}, {"N_p", Np, 0.02}, {"N_r", Nr, 0.02},
            {"N_da", Nda, 0.02}, {"N_dr", Ndr, 0.02},
            {"L'_beta", PRIME_L(Lb, Nb), 0.02}, {"L'_p", PRIME_L(Lp, Np), 0.02},
            {"N'_beta", PRIME_N(Lb, Nb), 0.02}, {"N'_r", PRIME_N(Lr, Nr), 0.02},
            {"N'_dr", PRIME_N(Ldr, Ndr), 0.02},
        };
        for (size_t k = 0; k < sizeof rows / sizeof rows[0]; k++) {
            double v = NAN;
            int r = aerolin_flight_derivative_get(&d, rows[k].name, &v);
            rc_check(r == 0 && rc_rel_err(v, rows[k].expect) <= rows[k].tol,
                     "747 stability %-8s %11.5g  from Table IX-2 %11.5g  (%+.2f %%, tol %.0f %%)",
                     rows[k].name, v, rows[k].expect, 100 * (v - rows[k].expect) / rows[k].expect,
                     100 * rows[k].tol);
        }
        /* X_de: CD_de is not tabulated (0), so the rotated body values must nearly cancel */
        double xde = NAN;
        aerolin_flight_derivative_get(&d, "X_de", &xde);
        rc_check(fabs(xde) <= 0.02 * fabs(B7(B_XDE)), "747 stability X_de %.3g ~ 0 (CD_de = 0)",
                 xde);
        /* nondimensional: the outputs carry Table IX-2 exactly */
        struct {
            const char *name;
            double expect;
        } nd[] = {{"CL_alpha", B7(B_CLA)}, {"CL_u", B7(B_MACH) * B7(B_CLM)},
                  {"CL_de", B7(B_CLDE)},   {"Cm_alpha", B7(B_CMA)},
                  {"Cm_q", B7(B_CMQ)},     {"Cm_alphadot", B7(B_CMAD)},
                  {"Cm_u", B7(B_MACH) * B7(B_CMM)}, {"Cl_beta", B7(B_CLB)},
                  {"Cl_p", B7(B_CLP)},     {"Cl_r", B7(B_CLR)}, {"Cl_da", B7(B_CLDA)}};
        for (size_t k = 0; k < sizeof nd / sizeof nd[0]; k++) {
            double v = NAN;
            int r = aerolin_flight_derivative_get(&d, nd[k].name, &v);
            rc_check(r == 0 && fabs(v - nd[k].expect) <= 1e-12 * fabs(nd[k].expect),
                     "747 stability %-11s %.10g (Table IX-2 %.10g)", nd[k].name, v, nd[k].expect);
        }
        /* Unprimed from primed, against the README's priming formula in the other direction */
        double L = NAN, N = NAN, Lq = NAN, Nq = NAN;
        aerolin_flight_derivative_get(&d, "L_p", &L);
        aerolin_flight_derivative_get(&d, "N_p", &N);
        aerolin_flight_derivative_get(&d, "L'_p", &Lq);
        aerolin_flight_derivative_get(&d, "N'_p", &Nq);
        rc_check(fabs(PRIME_L(L, N) - Lq) <= 1e-12 * fabs(Lq) && fabs(PRIME_N(L, N) - Nq) <= 1e-12 * fabs(Nq),
                 "747: unprimed L_p, N_p re-primed by the README formula give L'_p, N'_p");
#undef PRIME_L
#undef PRIME_N
    }
    rc = aerolin_flight_derivatives(fl, &b->lin, AEROLIN_AXES_BODY, &d);
    rc_check(rc == 0, "747: body derivatives");
    if (rc == 0) {
        double zq = NAN, lb = NAN, ybeta = NAN, cla = NAN, clp = NAN, zwd = NAN;
        aerolin_flight_derivative_get(&d, "Z_q", &zq);
        aerolin_flight_derivative_get(&d, "L'_beta", &lb);
        aerolin_flight_derivative_get(&d, "Y_beta", &ybeta);
        aerolin_flight_derivative_get(&d, "CL_alpha", &cla);
        aerolin_flight_derivative_get(&d, "Cl_p", &clp);
        aerolin_flight_derivative_get(&d, "Z_wdot", &zwd);
        rc_check(fabs(zq - (B7(B_ZQ) + b->U0)) < 1e-12 && fabs(lb - B7(B_LB)) < 1e-12 &&
                     fabs(zwd - B7(B_ZWDOT)) < 1e-15,
                 "747 body: Z_q = Z_q(aero) + U0, L'_beta and Z_wdot as printed (raw entries)");
        rc_check(fabs(ybeta - B7(B_YV) * b->V) < 1e-12, "747 body: Y_beta = V Y_v = %.4g", ybeta);
        /* alpha derivative is axis-independent; roll rate in body axes is p_b = c p_s - s r_s */
        rc_check(fabs(cla - B7(B_CLA)) < 1e-12 &&
                     fabs(clp - (c * B7(B_CLP) - s * B7(B_CLR))) < 1e-12,
                 "747 body: CL_alpha %.6g invariant, Cl_p(body) = c Cl_p - s Cl_r = %.6g", cla,
                 clp);
        FILE *tmp = tmpfile();
        if (tmp) {
            int r1 = aerolin_print_flight_derivatives_text(&d, tmp);
            int r2 = aerolin_print_flight_derivatives_json(&d, tmp);
            rc_check(r1 == 0 && r2 == 0 && ftell(tmp) > 200, "747: derivative printers");
            fclose(tmp);
        }
    }

    /* subsystems of the body-axis linearisation */
    aerolin_statespace lon;
    rc = aerolin_flight_subsystem(fl, &b->lin, AEROLIN_SUB_LONGITUDINAL, &lon);
    rc_check(rc == 0 && lon.n == 4 && strcmp(lon.state_names[3], "theta") == 0 &&
                 lon.A[1 + 2 * 4] == b->A[W + Q * NS] && lon.B[2 + IN_DE * 4] == b->B[Q + IN_DE * NS] &&
                 fabs(lon.V0 - b->V) < 1e-10,
             "747: longitudinal subsystem [u w q theta] picks A and B entries");
    aerolin_mode_set lat;
    rc = aerolin_flight_modes(fl, &b->lin, AEROLIN_SUB_LATERAL, &lat);
    int nr, ns, nd;
    if (rc == 0) {
        find_kind(&lat, AEROLIN_MODE_ROLL, &nr);
        find_kind(&lat, AEROLIN_MODE_SPIRAL, &ns);
        find_kind(&lat, AEROLIN_MODE_DUTCH_ROLL, &nd);
    }
    rc_check(rc == 0 && lat.nmodes == 3 && nr == 1 && ns == 1 && nd == 1,
             "747: lateral subsystem modes roll, spiral, Dutch roll");

    /* errors */
    double saved = b->fx[Q + W * NS];
    b->fx[Q + W * NS] = INFINITY;
    rc = aerolin_axes_rotate(fl, &b->lin, 0.1, &back);
    rc_check(rc == AEROLIN_NONFINITE && strstr(aerolin_flight_message(fl), "fx[q][w]"),
             "747: Inf in fx -> AEROLIN_NONFINITE '%s'",
             aerolin_flight_message(fl));
    b->fx[Q + W * NS] = saved;
    rc_check(aerolin_axes_transform(fl, &b->lin, 5, &back, NULL) == AEROLIN_ERR_ARGUMENT,
             "747: unknown axes refused");
    int axes = -1;
    rc_check(aerolin_axes_parse("stability", &axes) == 0 && axes == AEROLIN_AXES_STABILITY &&
                 aerolin_axes_parse("wind", &axes) == AEROLIN_ERR_VALUE,
             "axes names parse");
    aerolin_flight_free(fl);
}

/* A model without theta has no longitudinal subsystem; a clear error, not a crash. */
static void test_missing_states(void)
{
    static const char *const names[3] = {"u", "w", "q"};
    static const double pdef[1] = {0};
    aerolin_model m = {.abi_version = AEROLIN_ABI_VERSION, .name = "partial", .nx = 3,
                       .state_names = names, .param_defaults = pdef};
    aerolin_flight *fl = aerolin_flight_create(&m);
    rc_check(fl != NULL, "partial model: flight workspace");
    if (!fl)
        return;
    double x[3] = {100, 0, 0}, A[9] = {-1, 0, 0, 0, -2, 0, 0, 0, -3}, z[9] = {0};
    aerolin_linear lin = {.model = &m, .nx = 3, .x = x, .A = A, .fx = A, .fxd = z};
    aerolin_statespace ss;
    int rc = aerolin_flight_subsystem(fl, &lin, AEROLIN_SUB_LONGITUDINAL, &ss);
    rc_check(rc == AEROLIN_ERR_UNKNOWN && strstr(aerolin_flight_message(fl), "theta"),
             "partial model: longitudinal subsystem -> '%s'", aerolin_flight_message(fl));
    aerolin_mode_set s;
    rc = aerolin_flight_modes(fl, &lin, AEROLIN_SUB_FULL, &s);
    int all_lon_real = rc == 0 && s.nmodes == 3;
    for (int k = 0; all_lon_real && k < 3; k++)
        all_lon_real &= s.modes[k].kind == AEROLIN_MODE_LONGITUDINAL_REAL;
    rc_check(all_lon_real, "partial model: diagonal A gives three 'longitudinal real' modes");
    aerolin_flight_free(fl);
}

int main(int argc, char **argv)
{
    const char *json_path = NULL;
    const char *tsv[2] = {NULL, NULL};
    int ntsv = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--json") == 0 && i + 1 < argc)
            json_path = argv[++i];
        else if (ntsv < 2)
            tsv[ntsv++] = argv[i];
        else {
            fprintf(stderr, "usage: %s [NAVION_TSV B747_TSV] [--json FILE]\n", argv[0]);
            return 2;
        }
    }
    if (tsv[0])
        RC_CHECK_TSV_ROWS(tsv[0], navion_rows, "Navion values");
    if (tsv[1])
        RC_CHECK_TSV_ROWS(tsv[1], b747_rows, "Boeing 747 values");

    aerolin_modal *mw = aerolin_modal_create(8);
    rc_check(mw != NULL, "modal workspace for 8 states");
    if (!mw) {
        rc_summary();
        return 1;
    }
    test_navion(mw, json_path);
    test_coupled(mw);
    test_split_short_period(mw);
    test_extra_states(mw);
    test_uniqueness(mw);
    test_errors(mw);
    aerolin_modal_free(mw);
    test_747();
    test_missing_states();
    return rc_summary();
}
