/* test_shim_diff.c - chain-rule differentiation (diff.c) against full expansion, the textbook X_u,
 * the Navion's definitions, a deep model, and the derivative names (names.c). */
#include <time.h>
#include "testkit.h"

/* The variable columns in diff.c's order: states, xdots, inputs. */
static gx_ex column_sym(const aero_model *m, int col)
{
    if (col < m->nx)
        return m->states[col].sym;
    if (col < 2 * m->nx)
        return m->xdots[col - m->nx].sym;
    return m->inputs[col - 2 * m->nx].sym;
}

/* Entry (row, col) of the Jacobian blocks of f (rows nx) or y (rows ny). */
static gx_ex entry(const aero_model *m, const aero_derived *dv, int outputs, int row, int col)
{
    int rows = outputs ? m->ny : m->nx;
    if (col < m->nx)
        return (outputs ? dv->yx : dv->fx)[row + col * rows];
    if (col < 2 * m->nx)
        return (outputs ? dv->yxd : dv->fxd)[row + (col - m->nx) * rows];
    return (outputs ? dv->yu : dv->fu)[row + (col - 2 * m->nx) * rows];
}

/* All symbols of the model that are variables or parameters, with values for a numeric check. */
typedef struct point {
    int n;
    gx_ex syms[64];
    double vals[64];
} point;

static void point_add(point *p, gx_ex sym, double v)
{
    if (p->n < 64) {
        p->syms[p->n] = sym;
        p->vals[p->n++] = v;
    }
}

/* Exact values for the variables under a square root (u = 3, w = 4: u^2 + w^2 = 25). GiNaC's
 * normal() treats (u^2 + w^2)^(1/2) and (u^2 + w^2)^(3/2) as unrelated atoms, and evaluates
 * sin(atan(w/u)) into radicals, so two correct forms of one derivative need not normalise to the
 * same thing; on this exact slice every radical is rational and the comparison is exact in all
 * the other symbols. */
typedef struct slice {
    int n;
    gx_ex syms[4];
    long vals[4];
} slice;

static gx_ex on_slice(gx_ctx *g, const slice *sl, gx_ex e)
{
    gx_ex vals[4];
    for (int k = 0; k < sl->n; k++)
        vals[k] = gx_integer(g, sl->vals[k]);
    return gx_subs(g, e, sl->n, sl->syms, vals);
}

/* Every Jacobian entry against the total derivative of the fully expanded f or y: symbolically
 * on the slice (difference normalises to 0) when sl is given, always numerically at pt, and
 * structural zeros exactly where the derivative vanishes at the point. */
static void check_against_expansion(aero_model *m, const aero_derived *dv, const point *pt,
                                    const slice *sl, const char *what)
{
    int nv = 2 * m->nx + m->nu, bad = 0, nz = 0, whole = 0;
    for (int outputs = 0; outputs < 2; outputs++) {
        int rows = outputs ? m->ny : m->nx;
        for (int i = 0; i < rows; i++) {
            gx_ex fi = outputs ? dv->y[i] : dv->f[i];
            for (int j = 0; j < nv; j++) {
                gx_ex chain = entry(m, dv, outputs, i, j);
                gx_ex total = aero_total_derivative(m, fi, column_sym(m, j));
                gx_ex chain_full = aero_expand_defs(m, chain);
                int ok = total >= 0 && chain_full >= 0;
                /* The total derivative has signr (sign's right-hand limit) for every sign; the
                 * chain only inside partials, a def's value keeps sign: they agree off sign's
                 * kink, which the slice and the point avoid. */
                if (ok && sl)
                    chain_full = gx_right_limits(m->gx, chain_full);
                if (ok && sl) {
                    whole += tk_same(m->gx, chain_full, total);
                    ok = tk_same(m->gx, on_slice(m->gx, sl, chain_full),
                                 on_slice(m->gx, sl, total));
                }
                double a = tk_eval(m->gx, chain_full, pt->n, pt->syms, pt->vals);
                double b = tk_eval(m->gx, total, pt->n, pt->syms, pt->vals);
                ok = ok && tk_close(a, b, 1e-9);
                if (gx_is_zero(m->gx, chain))
                    ok = ok && b == 0;
                else
                    nz++;
                if (!ok && bad++ < 5) {
                    char *s = tk_text(m->gx, chain);
                    tk_check(0, "%s: %s row %d col %d: chain %s = %.12g, total %.12g", what,
                             outputs ? "y" : "f", i, j, s, a, b);
                    free(s);
                }
            }
        }
    }
    tk_check(bad == 0, "%s: %d wrong Jacobian entries", what, bad);
    tk_check(nz > 0, "%s: some non-zero entries", what);
    if (sl)
        printf("%s: %d of %d entries also normalise to 0 without the slice\n", what, whole,
               (m->nx + m->ny) * nv);
}

static int find_temp(const aero_model *m, const aero_derived *dv, const char *name)
{
    for (int k = 0; k < dv->ntemp; k++) {
        const char *n = gx_symbol_name(m->gx, dv->dtemp_sym[k]);
        if (n && strcmp(n, name) == 0)
            return k;
    }
    return -1;
}

/* Temps are appended to the roles and only use earlier temps. */
static void check_temps(const aero_model *m, const aero_derived *dv, const char *what)
{
    int ok = m->nsyms == gx_symbol_count(m->gx);
    for (int k = 0; k < dv->ntemp && ok; k++) {
        int id = gx_symbol_id(m->gx, dv->dtemp_sym[k]);
        ok = id >= 0 && id < m->nsyms && m->roles[id].role == AERO_ROLE_DTEMP &&
             m->roles[id].index == k;
        int ids[256];
        int n = gx_symbols_in(m->gx, dv->dtemp_ex[k], ids, 256);
        ok = ok && n >= 0 && n <= 256;
        for (int t = 0; ok && t < n; t++)
            if (m->roles[ids[t]].role == AERO_ROLE_DTEMP)
                ok = m->roles[ids[t]].index < k;
        const char *name = gx_symbol_name(m->gx, dv->dtemp_sym[k]);
        ok = ok && name && strncmp(name, "d_", 2) == 0;
        gx_kind kind = gx_kind_of(m->gx, dv->dtemp_ex[k]);
        ok = ok && kind != GX_NUMERIC && kind != GX_SYMBOL;
    }
    tk_check(ok, "%s: derivative temporaries are registered in dependency order", what);
}

/* ---- a small longitudinal model with every piecewise function --------------------------------- */
static const char *const small_states[] = {"u", "w", "q", "theta"};
static const char *const small_inputs[] = {"thrust", "de"};
static const char *const small_params[] = {"m", "g", "rho", "S", "c", "Iy", "CL0", "CLa", "CLde",
                                           "CD0", "k", "Cm0", "Cma", "Cmq", "Cmad", "Cmde",
                                           "Tmax", "CLmax"};
static const double small_pvals[] = {85.4, 32.174, 0.002378, 184, 5.7, 3000, 0.41, 4.44, 0.355,
                                     0.05, 0.06, 0.01, -0.683, -9.96, -4.36, -0.87, 400, 1.2};
static const tk_def small_defs[] = {
    {"V", "sqrt(u^2 + w^2)", 1},
    {"alpha", "atan2(w, u)", 1},
    {"qbar", "rho*V^2/2", 0},
    {"alphadot", "(u*der__w - w*der__u)/(u^2 + w^2)", 0},
    {"CLraw", "CL0 + CLa*alpha + CLde*de", 0},
    {"CL", "min(CLraw, CLmax)", 1},
    {"CD", "CD0 + k*CL^2 + abs(CLde*de)", 0},
    {"Lift", "qbar*S*CL", 0},
    {"Drag", "qbar*S*CD", 0},
    {"T", "ifpos(V - 10, max(min(thrust, Tmax), 0), 0)", 0},
    {"Cm", "Cm0 + Cma*alpha + Cmq*q*c/(2*V) + Cmad*alphadot*c/(2*V) + Cmde*de"
           " + sign(q)*0.1*q^2 + ifnonneg(alpha, 0, Cma*alpha^2)", 1},
};
static const char *const small_eqns[] = {
    "(T - Drag*cos(alpha) + Lift*sin(alpha))/m - g*sin(theta) - q*w",
    "(-Drag*sin(alpha) - Lift*cos(alpha))/m + g*cos(theta) + q*u",
    "qbar*S*c*Cm/Iy",
    "q",
};

static aero_model *small_model(void)
{
    return tk_model(small_states, 4, small_inputs, 2, small_params, small_pvals, 18, small_defs,
                    (int)(sizeof small_defs / sizeof small_defs[0]), small_eqns);
}

static void small_point(const aero_model *m, point *pt)
{
    static const double x[] = {170, 9, 0.05, 0.06}, xd[] = {0.3, -0.7, 0.01, 0.05},
                        u[] = {350, 0.02};
    pt->n = 0;
    for (int i = 0; i < m->nx; i++) {
        point_add(pt, m->states[i].sym, x[i]);
        point_add(pt, m->xdots[i].sym, xd[i]);
    }
    for (int i = 0; i < m->nu; i++)
        point_add(pt, m->inputs[i].sym, u[i]);
    for (int i = 0; i < m->np; i++)
        point_add(pt, m->params[i].sym, m->params[i].value);
}

static void test_small_model(void)
{
    aero_diag d;
    aero_diag_init(&d, stdout);
    aero_model *m = small_model();
    int nsyms_before = m->nsyms;
    aero_derived *dv = aero_differentiate(m, &d);
    tk_check(dv != NULL && d.errors == 0, "small model differentiates");
    if (!dv) {
        tk_model_free(m);
        return;
    }
    point pt;
    small_point(m, &pt);
    slice sl = {2, {m->states[0].sym, m->states[1].sym}, {3, 4}};
    check_against_expansion(m, dv, &pt, &sl, "small model");
    check_temps(m, dv, "small model");
    tk_check(m->nsyms == nsyms_before + dv->ntemp, "one new symbol per temporary");

    /* f is the equations; y the output definitions, in declaration order */
    tk_check(dv->f[2] == m->eqns[2].ex, "f[i] is equation i");
    tk_check(m->ny == 4 && gx_symbol_id(m->gx, dv->y[3]) == gx_symbol_id(m->gx, m->defs[10].var.sym),
             "y[3] is the output Cm");
    /* structure known by hand: der(theta) = q */
    gx_ex theta_q = dv->fx[3 + 2 * 4];
    long one = 0;
    int is_int = 0;
    tk_check(gx_kind_of(m->gx, theta_q) == GX_NUMERIC &&
             gx_numeric(m->gx, theta_q, NULL, &is_int, &one, NULL, NULL) == 0 && is_int && one == 1,
             "theta_q is the number 1");
    for (int j = 0; j < 4; j++)
        if (j != 2)
            tk_check(gx_is_zero(m->gx, dv->fx[3 + j * 4]) == 1, "theta row: structural zero %d", j);
    for (int j = 0; j < 4; j++) {
        tk_check(gx_is_zero(m->gx, dv->fxd[0 + j * 4]) == 1, "u row does not use xdot %d", j);
        tk_check(gx_is_zero(m->gx, dv->fxd[3 + j * 4]) == 1, "theta row does not use xdot %d", j);
    }
    tk_check(gx_is_zero(m->gx, dv->fu[3 + 0 * 4]) == 1 && gx_is_zero(m->gx, dv->fu[2 + 0 * 4]) == 1,
             "thrust enters neither the q nor the theta equation");
    /* M_wdot by hand: qbar*S*c/Iy * Cmad*c/(2V) * d(alphadot)/d(wdot), with d(alphadot)/d(wdot) =
     * u/(u^2 + w^2) */
    gx_ex m_wdot = aero_expand_defs(m, dv->fxd[2 + 1 * 4]);
    gx_ex hand = gx_parse(m->gx, "rho*(u^2 + w^2)/2*S*c/Iy * Cmad*c/(2*sqrt(u^2 + w^2))"
                                 " * u/(u^2 + w^2)");
    tk_check(tk_same(m->gx, on_slice(m->gx, &sl, m_wdot), on_slice(m->gx, &sl, hand)),
             "M_wdot equals the hand formula");
    tk_check(tk_close(tk_eval(m->gx, m_wdot, pt.n, pt.syms, pt.vals),
                      tk_eval(m->gx, hand, pt.n, pt.syms, pt.vals), 1e-12),
             "M_wdot equals the hand formula at a point");
    /* the alias rule: d(CLraw)/d(de) = CLde is a parameter, so there is no temporary for it, while
     * d(V)/d(u) = u/sqrt(u^2 + w^2) gets one with a TeX name */
    tk_check(find_temp(m, dv, "d_CLraw_de") < 0, "no temporary for a derivative that is a symbol");
    int kvu = find_temp(m, dv, "d_V_u");
    tk_check(kvu >= 0 && tk_same(m->gx, dv->dtemp_ex[kvu], gx_parse(m->gx, "u/sqrt(u^2 + w^2)")),
             "d_V_u = u/sqrt(u^2 + w^2)");
    char *tex = kvu >= 0 ? gx_to_latex(m->gx, dv->dtemp_sym[kvu]) : NULL;
    tk_check(tex && strstr(tex, "\\partial"), "latex of d_V_u: %s", tex ? tex : "NULL");
    free(tex);
    tk_check(find_temp(m, dv, "d_alphadot_wdot") >= 0, "xdot columns are named <state>dot");

    /* Determinism: a second identical model gives the same temporaries in the same order. */
    aero_model *m2 = small_model();
    aero_derived *dv2 = aero_differentiate(m2, &d);
    int same = dv2 && dv2->ntemp == dv->ntemp;
    for (int k = 0; same && k < dv->ntemp; k++)
        same = strcmp(gx_symbol_name(m->gx, dv->dtemp_sym[k]),
                      gx_symbol_name(m2->gx, dv2->dtemp_sym[k])) == 0;
    for (int k = 0; same && k < 16; k++)
        same = gx_is_zero(m->gx, dv->fx[k]) == gx_is_zero(m2->gx, dv2->fx[k]) &&
               gx_is_zero(m->gx, dv->fxd[k]) == gx_is_zero(m2->gx, dv2->fxd[k]);
    tk_check(same, "two runs give the same temporaries and the same sparsity");
    aero_derived_free(dv2);
    tk_model_free(m2);

    gx_ex temp = dv->dtemp_sym[0];
    aero_derived_free(dv);
    tk_check(aero_expand_defs(m, temp) < 0, "a freed derived set's temporaries cannot be expanded");
    aero_derived_free(NULL);
    tk_model_free(m);
}

/* ---- the textbook X_u --------------------------------------------------------------------------- */
static void test_textbook(void)
{
    static const char *const states[] = {"u", "w"};
    static const char *const params[] = {"T", "rho", "S", "CL0", "CD0", "CDu", "u0", "m"};
    static const tk_def defs[] = {
        {"V", "sqrt(u^2 + w^2)", 0},
        {"alpha", "atan(w/u)", 1},
        {"CD", "CD0 + CDu*(u - u0)/u0", 0},
        {"CL", "CL0", 0},
        {"L", "rho*V^2/2*S*CL", 0},
        {"D", "rho*V^2/2*S*CD", 0},
        {"X", "T + L*sin(alpha) - D*cos(alpha)", 0},
        {"Z", "-L*cos(alpha) - D*sin(alpha)", 0},
    };
    static const char *const eqns[] = {"X/m", "Z/m"};
    aero_model *m = tk_model(states, 2, NULL, 0, params, NULL, 8, defs, 8, eqns);
    aero_diag d;
    aero_diag_init(&d, stdout);
    aero_derived *dv = aero_differentiate(m, &d);
    tk_check(dv != NULL, "textbook model differentiates (no inputs)");
    if (!dv) {
        tk_model_free(m);
        return;
    }
    gx_ex u = m->states[0].sym, w = m->states[1].sym, u0 = m->params[6].sym;
    gx_ex zero = gx_integer(m->gx, 0);
    /* (1/m) dX/du at w = 0, u = u0 */
    gx_ex xu = aero_expand_defs(m, dv->fx[0]);
    xu = gx_subs(m->gx, xu, 1, &w, &zero);
    xu = gx_subs(m->gx, xu, 1, &u, &u0);
    gx_ex hand = gx_parse(m->gx, "-rho*u0*S*(2*CD0 + CDu)/(2*m)");
    char *s = tk_text(m->gx, gx_normal(m->gx, xu));
    tk_check(tk_same(m->gx, xu, hand), "X_u/m at w = 0, u = u0 is -rho*u0*S*(2*CD0 + CDu)/(2*m): %s",
             s);
    free(s);
    /* d(alpha)/du for alpha = atan(w/u) is exactly -w/(u^2 + w^2); -w/u^2 only to first order */
    gx_ex alpha = m->defs[1].var.sym;
    gx_ex dalpha = aero_total_derivative(m, alpha, u);
    tk_check(tk_same(m->gx, dalpha, gx_parse(m->gx, "-w/(u^2 + w^2)")), "d(alpha)/du exact form");
    tk_check(!tk_same(m->gx, dalpha, gx_parse(m->gx, "-w/u^2")), "-w/u^2 is not exact");
    tk_check(tk_same(m->gx, aero_expand_defs(m, dv->yx[0]), gx_parse(m->gx, "-w/(u^2 + w^2)")),
             "the output alpha's C entry (chain rule)");
    point pt = {0};
    double x[] = {176, 3}, p[] = {338, 0.002378, 184, 0.41, 0.05, 0.01, 176, 85.4};
    for (int i = 0; i < 2; i++)
        point_add(&pt, m->states[i].sym, x[i]);
    for (int i = 0; i < 8; i++)
        point_add(&pt, m->params[i].sym, p[i]);
    slice sl = {2, {u, w}, {3, 4}};
    check_against_expansion(m, dv, &pt, &sl, "textbook model");
    aero_derived_free(dv);
    tk_model_free(m);
}

/* ---- the Navion's definitions (models/navion.aero), transcribed by hand ------------------------ */
static const char *const nav_states[] = {"u", "v", "w", "p", "q", "r", "phi", "theta"};
static const char *const nav_inputs[] = {"thrust", "de", "da", "dr"};
static const char *const nav_params[] = {
    "S", "b", "cbar", "m", "Ix", "Iy", "Iz", "Ixz", "rho", "g", "a_sound", "Mach0",
    "CL0", "CL_alpha", "CL_alphadot", "CL_q", "CL_de", "CL_M", "CD0", "CD_alpha", "CD_de", "CD_M",
    "Cm0", "Cm_alpha", "Cm_alphadot", "Cm_q", "Cm_de", "Cm_M", "CY_beta", "CY_p", "CY_r", "CY_da",
    "CY_dr", "Cl_beta", "Cl_p", "Cl_r", "Cl_da", "Cl_dr", "Cn_beta", "Cn_p", "Cn_r", "Cn_da",
    "Cn_dr"};
static const double nav_pvals[] = {
    184, 33.4, 5.7, 85.4, 1048, 3000, 3530, 0, 0.002378, 32.174, 1116.45, 0.158,
    0.41, 4.44, 0, 0, 0.355, 0, 0.05, 0.33, 0, 0,
    0, -0.683, -4.36, -9.96, -0.8697, 0, -0.564, 0, 0, 0,
    0.157, -0.074, -0.41, 0.107, 0.1342, 0.0118, 0.0701, -0.0575, -0.125, -0.00346,
    -0.0717};
static const tk_def nav_defs[] = {
    {"V", "sqrt(u^2 + v^2 + w^2)", 1},
    {"alpha", "atan2(w, u)", 1},
    {"beta", "asin(v/V)", 1},
    {"qbar", "rho*V^2/2", 0},
    {"dMach", "V/a_sound - Mach0", 0},
    {"alphadot", "(u*der__w - w*der__u)/(u^2 + w^2)", 0},
    {"p_s", "p*cos(alpha) + r*sin(alpha)", 0},
    {"r_s", "r*cos(alpha) - p*sin(alpha)", 0},
    {"qhat", "q*cbar/(2*V)", 0},
    {"phat", "p_s*b/(2*V)", 0},
    {"rhat", "r_s*b/(2*V)", 0},
    {"alphadothat", "alphadot*cbar/(2*V)", 0},
    {"CL", "CL0 + CL_alpha*alpha + CL_de*de + CL_q*qhat + CL_alphadot*alphadothat + CL_M*dMach", 1},
    {"CD", "CD0 + CD_alpha*alpha + CD_de*de + CD_M*dMach", 1},
    {"Cm", "Cm0 + Cm_alpha*alpha + Cm_de*de + Cm_q*qhat + Cm_alphadot*alphadothat + Cm_M*dMach", 1},
    {"CY", "CY_beta*beta + CY_p*phat + CY_r*rhat + CY_da*da + CY_dr*dr", 1},
    {"Cl", "Cl_beta*beta + Cl_p*phat + Cl_r*rhat + Cl_da*da + Cl_dr*dr", 1},
    {"Cn", "Cn_beta*beta + Cn_p*phat + Cn_r*rhat + Cn_da*da + Cn_dr*dr", 1},
    {"Lift", "qbar*S*CL", 0},
    {"Drag", "qbar*S*CD", 0},
    {"Fx", "thrust - Drag*cos(alpha) + Lift*sin(alpha)", 0},
    {"Fy", "qbar*S*CY", 0},
    {"Fz", "-Drag*sin(alpha) - Lift*cos(alpha)", 0},
    {"Lroll_s", "qbar*S*b*Cl", 0},
    {"Nyaw_s", "qbar*S*b*Cn", 0},
    {"Lroll", "Lroll_s*cos(alpha) - Nyaw_s*sin(alpha)", 0},
    {"Mpitch", "qbar*S*cbar*Cm", 0},
    {"Nyaw", "Lroll_s*sin(alpha) + Nyaw_s*cos(alpha)", 0},
    {"Gamma", "Ix*Iz - Ixz^2", 0},
    {"Lroll_tot", "Lroll + (Iy - Iz)*q*r + Ixz*p*q", 0},
    {"Nyaw_tot", "Nyaw + (Ix - Iy)*p*q - Ixz*q*r", 0},
    {"gamma", "asin((u*sin(theta) - v*sin(phi)*cos(theta) - w*cos(phi)*cos(theta))/V)", 1},
};
static const char *const nav_eqns[] = {
    "Fx/m - g*sin(theta) + r*v - q*w",
    "Fy/m + g*cos(theta)*sin(phi) + p*w - r*u",
    "Fz/m + g*cos(theta)*cos(phi) + q*u - p*v",
    "(Iz*Lroll_tot + Ixz*Nyaw_tot)/Gamma",
    "(Mpitch + (Iz - Ix)*p*r + Ixz*(r^2 - p^2))/Iy",
    "(Ixz*Lroll_tot + Ix*Nyaw_tot)/Gamma",
    "p + tan(theta)*(q*sin(phi) + r*cos(phi))",
    "q*cos(phi) - r*sin(phi)",
};

static double seconds(clock_t a, clock_t b)
{
    return (double)(b - a) / CLOCKS_PER_SEC;
}

static void test_navion(void)
{
    clock_t t0 = clock();
    aero_model *m = tk_model(nav_states, 8, nav_inputs, 4, nav_params, nav_pvals, 43, nav_defs,
                             (int)(sizeof nav_defs / sizeof nav_defs[0]), nav_eqns);
    aero_diag d;
    aero_diag_init(&d, stdout);
    clock_t t1 = clock();
    aero_derived *dv = aero_differentiate(m, &d);
    clock_t t2 = clock();
    printf("navion: setup %.3f s, differentiate %.3f s, %d temporaries\n", seconds(t0, t1),
           seconds(t1, t2), dv ? dv->ntemp : -1);
    tk_check(dv != NULL, "navion differentiates");
    /* well under the 0.1 s budget of the whole generator without sanitizers; generous here */
    tk_check(seconds(t1, t2) < 0.5, "navion differentiation takes %.3f s", seconds(t1, t2));
    if (!dv) {
        tk_model_free(m);
        return;
    }
    point pt = {0};
    static const double x[] = {170, 5, 8, 0.1, 0.05, -0.02, 0.1, 0.05};
    static const double xd[] = {0.2, -0.1, 0.4, 0.01, -0.02, 0.005, 0, 0};
    static const double u[] = {300, 0.02, 0.01, -0.01};
    for (int i = 0; i < 8; i++) {
        point_add(&pt, m->states[i].sym, x[i]);
        point_add(&pt, m->xdots[i].sym, xd[i]);
    }
    for (int i = 0; i < 4; i++)
        point_add(&pt, m->inputs[i].sym, u[i]);
    /* the parameters that are 0 in the Navion would hide terms: use small non-zero values */
    for (int i = 0; i < m->np; i++)
        point_add(&pt, m->params[i].sym, m->params[i].value != 0 ? m->params[i].value
                                                                 : 0.01 * (i % 7 + 1));
    check_against_expansion(m, dv, &pt, NULL, "navion");
    check_temps(m, dv, "navion");
    /* derivative names on the real state set */
    static const struct { int row; aero_role role; int col; const char *name; } names[] = {
        {0, AERO_ROLE_STATE, 0, "X_u"},   {2, AERO_ROLE_STATE, 2, "Z_w"},
        {4, AERO_ROLE_STATE, 4, "M_q"},   {3, AERO_ROLE_STATE, 1, "L_v"},
        {4, AERO_ROLE_INPUT, 1, "M_de"},  {4, AERO_ROLE_XDOT, 2, "M_wdot"},
        {3, AERO_ROLE_INPUT, 2, "L_da"},  {6, AERO_ROLE_STATE, 3, "phi_p"},
        {7, AERO_ROLE_STATE, 4, "theta_q"}, {1, AERO_ROLE_INPUT, 3, "Y_dr"},
        {5, AERO_ROLE_STATE, 5, "N_r"},   {0, AERO_ROLE_INPUT, 0, "X_thrust"},
    };
    for (size_t k = 0; k < sizeof names / sizeof names[0]; k++) {
        char *n = aero_derivative_name(m, names[k].row, names[k].role, names[k].col);
        tk_check(n && strcmp(n, names[k].name) == 0, "derivative name %s (got %s)", names[k].name,
                 n ? n : "NULL");
        free(n);
    }
    tk_check(aero_derivative_name(m, 8, AERO_ROLE_STATE, 0) == NULL &&
             aero_derivative_name(m, 0, AERO_ROLE_INPUT, 4) == NULL &&
             aero_derivative_name(m, 0, AERO_ROLE_PARAM, 0) == NULL &&
             aero_derivative_name(m, 0, AERO_ROLE_XDOT, -1) == NULL,
             "derivative names out of range are refused");
    aero_derived_free(dv);
    tk_model_free(m);
}

/* ---- hundreds of definitions: linear in the number of defs, sparsity kept ---------------------- */
static void test_deep(void)
{
    enum { NDEF = 400 };
    static char texts[NDEF][96], names[NDEF][16];
    static tk_def defs[NDEF];
    int last1 = 1, last2 = 0; /* the two latest definitions that depend on the states */
    for (int k = 0; k < NDEF; k++) {
        snprintf(names[k], sizeof names[k], "a%d", k);
        if (k == 0) {
            snprintf(texts[k], sizeof texts[k], "u*w");
        } else if (k == 1) {
            snprintf(texts[k], sizeof texts[k], "u + w");
        } else if (k % 10 == 0) {
            snprintf(texts[k], sizeof texts[k], "c*%d + c^2", k); /* parameters only */
        } else {
            snprintf(texts[k], sizeof texts[k], "a%d*0.5 + sin(a%d)*c + a%d", last1, last2,
                     k - k % 10);
            last2 = last1;
            last1 = k;
        }
        defs[k].name = names[k];
        defs[k].text = texts[k];
        defs[k].is_output = 0;
    }
    static const char *const states[] = {"u", "w"};
    static const char *const params[] = {"c"};
    static char e0[64];
    snprintf(e0, sizeof e0, "a%d + a%d", NDEF - 1, NDEF - 2);
    const char *eqns[] = {e0, "a390*a10"};
    clock_t t0 = clock();
    aero_model *m = tk_model(states, 2, NULL, 0, params, NULL, 1, defs, NDEF, eqns);
    aero_diag d;
    aero_diag_init(&d, stdout);
    clock_t t1 = clock();
    aero_derived *dv = aero_differentiate(m, &d);
    clock_t t2 = clock();
    printf("deep: %d defs, setup %.3f s, differentiate %.3f s, %d temporaries\n", NDEF,
           seconds(t0, t1), seconds(t1, t2), dv ? dv->ntemp : -1);
    tk_check(dv != NULL, "deep model differentiates");
    tk_check(seconds(t1, t2) < 2.0, "deep model differentiation takes %.3f s", seconds(t1, t2));
    if (dv) {
        /* the second equation only uses parameter-only definitions: structurally zero row */
        tk_check(gx_is_zero(m->gx, dv->fx[1]) == 1 && gx_is_zero(m->gx, dv->fx[1 + 2]) == 1,
                 "a row of parameter-only definitions is structurally zero");
        tk_check(!gx_is_zero(m->gx, dv->fx[0]) && !gx_is_zero(m->gx, dv->fx[2]),
                 "the first row depends on u and w");
        tk_check(dv->ntemp <= 2 * NDEF, "at most one temporary per def and variable (%d)",
                 dv->ntemp);
        check_temps(m, dv, "deep model");
    }
    aero_derived_free(dv);
    tk_model_free(m);
}

/* ---- bad input: reported, not crashed ---------------------------------------------------------- */
/* Derivatives at the kinks of sign and abs are the right-hand ones, through the chain rule over
 * definitions: f0 = sign(x)*g(|x|), g(t) = 3t + t^2 (odd, smooth: slope g'(0) = 3 at 0 and
 * 3 + 2|x| elsewhere, by hand), f1 = |y| (slope 1 at 0) + sign(y)*y^2 (slope 2|y|). */
static void test_kinks(void)
{
    static const char *const states[] = {"x", "y"};
    static const tk_def defs[] = {{"a", "abs(x)", 0}, {"ga", "3*a + a^2", 0}};
    static const char *const eqns[] = {"sign(x)*ga", "abs(y) + sign(y)*y^2"};
    aero_model *m = tk_model(states, 2, NULL, 0, NULL, NULL, 0, defs, 2, eqns);
    aero_diag d;
    aero_diag_init(&d, stdout);
    aero_derived *dv = aero_differentiate(m, &d);
    tk_check(dv != NULL && d.errors == 0, "kink model differentiates");
    if (!dv) {
        tk_model_free(m);
        return;
    }
    gx_ex syms[2] = {m->states[0].sym, m->states[1].sym};
    gx_ex dfx = aero_expand_defs(m, dv->fx[0]), dfy = aero_expand_defs(m, dv->fx[1 + 2]);
    gx_ex f0 = aero_expand_defs(m, dv->f[0]);
    static const struct { double x, want; } px[] = {{0, 3}, {0.5, 4}, {-0.5, 4}, {1e-9, 3 + 2e-9}};
    for (size_t k = 0; k < sizeof px / sizeof px[0]; k++) {
        double vals[2] = {px[k].x, 0.25};
        double v = tk_eval(m->gx, dfx, 2, syms, vals);
        tk_check(tk_close(v, px[k].want, 1e-12), "d(sign(x)*g(|x|))/dx at %g = %.15g, want %.15g",
                 px[k].x, v, px[k].want);
    }
    double zero[2] = {0, 0};
    tk_check(tk_eval(m->gx, f0, 2, syms, zero) == 0, "the value keeps sign(0) = 0");
    static const struct { double y, want; } py[] = {{0, 1}, {0.5, 2}, {-0.5, 0}};
    for (size_t k = 0; k < sizeof py / sizeof py[0]; k++) {
        double vals[2] = {0.25, py[k].y};
        double v = tk_eval(m->gx, dfy, 2, syms, vals);
        tk_check(tk_close(v, py[k].want, 1e-12), "d(|y| + sign(y)*y^2)/dy at %g = %.15g, want %g",
                 py[k].y, v, py[k].want);
    }
    aero_derived_free(dv);
    tk_model_free(m);
}

static void test_bad_model(void)
{
    static const char *const states[] = {"u"};
    static const tk_def defs[] = {{"a", "u^2", 0}, {"b", "a + u", 0}};
    static const char *const eqns[] = {"b"};
    aero_model *m = tk_model(states, 1, NULL, 0, NULL, NULL, 0, defs, 2, eqns);
    /* definitions out of dependency order: b listed before a */
    aero_def tmp = m->defs[0];
    m->defs[0] = m->defs[1];
    m->defs[1] = tmp;
    m->roles[gx_symbol_id(m->gx, m->defs[0].var.sym)].index = 0;
    m->roles[gx_symbol_id(m->gx, m->defs[1].var.sym)].index = 1;
    FILE *sink = tmpfile();
    aero_diag d;
    aero_diag_init(&d, sink ? sink : stdout);
    aero_derived *dv = aero_differentiate(m, &d);
    tk_check(dv == NULL && d.errors == 1, "defs out of order are an error, not a wrong result");
    m->neqn = 0;
    dv = aero_differentiate(m, &d);
    tk_check(dv == NULL && d.errors == 2, "a model without its equations is refused");
    tk_check(aero_differentiate(NULL, &d) == NULL, "no model");
    if (sink)
        fclose(sink);
    m->neqn = 1;
    tk_model_free(m);
}

int main(void)
{
    test_small_model();
    test_textbook();
    test_navion();
    test_deep();
    test_kinks();
    test_bad_model();
    return tk_summary();
}
