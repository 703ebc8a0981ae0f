/* test_mode_names_rules.c - the naming rules themselves tolerate the axes and the length scales: the generated Navion and 747 trimmed level over their speed range keep every name when the classifier is not told the angle to stability axes (the vector seen rotated by alpha0) or the reference lengths. */
/*
 * With alpha_stab and b, cbar filled (aerolin_flight_subsystem) body and stability axes give the
 * same vector to name, so they agree by construction (tests/mode_names/mode_names_test.py checks
 * that through the program). Here the classifier sees the body-axis vector as if it were in
 * stability axes (alpha_stab = 0: a rotation of (u, w) and (p, r) by the trim's angle of attack,
 * up to 20.5 deg at the Navion's 80 ft/s; at 70 ft/s, 28 deg, they do not
 * all survive: that is what alpha_stab is for) and the fallback lengths (b = cbar = 0): the rules
 * compare quantities such a rotation barely moves, so every name must stay.
 */
#include "aerolin.h"
#include "b747_fc2.h"
#include "navion.h"
#include "rt_test.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

enum { NX = 8, VARIANTS = 3 };

/* The kinds of the full system's modes, sorted as aerolin_modal_compute sorts them. */
static int kinds_of(aerolin_modal *mw, const aerolin_statespace *ss, int *kind)
{
    aerolin_mode_set ms;
    int rc = aerolin_modal_compute(mw, ss, &ms);
    if (rc != AEROLIN_OK)
        return -1;
    for (int k = 0; k < ms.nmodes; k++)
        kind[k] = ms.modes[k].kind;
    return ms.nmodes;
}

static void check_model(const aerolin_model *m, const char *point, double v_lo, double v_hi,
                        double v_step, int expect_five)
{
    aerolin_ws *ws = aerolin_ws_create(m);
    aerolin_flight *fl = aerolin_flight_create(m);
    aerolin_modal *mw = aerolin_modal_create(NX);
    aerolin_trim *t = ws ? aerolin_trim_create(ws) : NULL;
    EXPECT(ws && fl && mw && t, "%s: workspaces", m->name);
    for (double V = v_lo; t && fl && mw && V <= v_hi + 1e-9; V += v_step) {
        aerolin_trim_condition c;
        aerolin_trim_condition_init(&c);
        c.V = V;
        aerolin_trim_report rep;
        int rc = aerolin_ws_use_point(ws, point);
        if (rc == AEROLIN_OK)
            rc = aerolin_trim_setup(t, AEROLIN_TRIM_LEVEL, &c);
        if (rc == AEROLIN_OK)
            rc = aerolin_trim_solve(t, NULL, &rep);
        EXPECT(rc == AEROLIN_OK, "%s: trim level at V = %g: %s", m->name, V, aerolin_ws_message(ws));
        aerolin_statespace ss;
        if (rc == AEROLIN_OK)
            rc = aerolin_flight_subsystem(fl, &rep.linear, AEROLIN_SUB_FULL, &ss);
        EXPECT(rc == AEROLIN_OK, "%s: subsystem at V = %g", m->name, V);
        if (rc != AEROLIN_OK)
            continue;
        EXPECT(ss.b > 0 && ss.cbar > 0 && fabs(ss.alpha_stab) > 0,
               "%s at V = %g: b %g, cbar %g and alpha_stab %g filled from the model and point",
               m->name, V, ss.b, ss.cbar, ss.alpha_stab);
        int kind[VARIANTS][NX], n[VARIANTS];
        n[0] = kinds_of(mw, &ss, kind[0]);
        aerolin_statespace unrotated = ss, unscaled = ss;
        unrotated.alpha_stab = 0.0;
        unscaled.b = unscaled.cbar = 0.0;
        n[1] = kinds_of(mw, &unrotated, kind[1]);
        n[2] = kinds_of(mw, &unscaled, kind[2]);
        static const char *const what[VARIANTS] = {"", "without the angle to stability axes",
                                                   "without b and cbar"};
        for (int v = 1; v < VARIANTS; v++) {
            int same = n[v] == n[0] && n[0] > 0;
            for (int k = 0; same && k < n[0]; k++)
                same = kind[v][k] == kind[0][k];
            EXPECT(same, "%s at V = %g (alpha0 %.2f deg): the same names %s", m->name, V,
                   ss.alpha_stab * 180 / 3.14159265358979323846, what[v]);
        }
        if (expect_five) {
            int seen = 0;
            for (int k = 0; k < n[0]; k++)
                seen |= kind[0][k] <= AEROLIN_MODE_DUTCH_ROLL ? 1 << kind[0][k] : 0;
            EXPECT(seen == 31, "%s at V = %g: the five classical modes named (mask %d)", m->name,
                   V, seen);
        }
    }
    aerolin_trim_free(t);
    aerolin_modal_free(mw);
    aerolin_flight_free(fl);
    aerolin_ws_free(ws);
}

int main(void)
{
    /* CR-96008's Navion: a conventional light aircraft, the five modes over 100-300 ft/s
     * (below, near the stall, the phugoid and short period are less textbook: names only). */
    check_model(&navion_model, "reference", 100, 300, 25, 1);
    check_model(&navion_model, "reference", 80, 90, 10, 0);
    /* CR-2144's 747 in its power-approach configuration, 220-460 ft/s */
    check_model(&b747_fc2_model, "reference", 220, 460, 40, 1);
    return rt_test_finish();
}
