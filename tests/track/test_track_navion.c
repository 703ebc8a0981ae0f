/* test_track_navion.c - the generated Navion trimmed level at V = 100..250 ft/s (and 60..660 ft/s, at whose low end the classifier still calls the phugoid generic): the tracker finds five branches, one per classical mode, each through every point, whichever way the sweep walks. */
#include "aerolin.h"
#include "navion.h"
#include "rt_test.h"
#include "track_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { P = 16, NX = 8 };

typedef struct navion_sweep {
    unsigned char *rec;
    size_t rsize;
    const track_capture *caps[P];
    double re[P][NX], im[P][NX];
    int kind[P][NX], nmodes[P];
} navion_sweep;

/* Trim level at V, the full system's modes, captured with the model's b and cbar. */
static int trim_point(aerolin_ws *ws, aerolin_flight *fl, navion_sweep *s, int k, double V)
{
    aerolin_trim *t = aerolin_trim_create(ws);
    aerolin_trim_condition c;
    aerolin_trim_condition_init(&c);
    c.V = V;
    aerolin_trim_report rep;
    int rc = t ? aerolin_ws_use_point(ws, "reference") : AEROLIN_ERR_NOMEM;
    if (rc == AEROLIN_OK)
        rc = aerolin_trim_setup(t, AEROLIN_TRIM_LEVEL, &c);
    if (rc == AEROLIN_OK)
        rc = aerolin_trim_solve(t, NULL, &rep);
    EXPECT(rc == AEROLIN_OK, "trim at V = %g: %s", V, aerolin_ws_message(ws));
    aerolin_statespace ss;
    aerolin_mode_set ms;
    double scale[NX];
    if (rc == AEROLIN_OK)
        rc = aerolin_flight_subsystem(fl, &rep.linear, AEROLIN_SUB_FULL, &ss);
    double V0 = ss.V0;
    if (rc == AEROLIN_OK)
        rc = aerolin_flight_modes(fl, &rep.linear, AEROLIN_SUB_FULL, &ms);
    if (rc == AEROLIN_OK)
        rc = aerolin_mode_nondim_scales(&navion_model, aerolin_ws_p(ws), &ms, V0, scale);
    if (rc == AEROLIN_OK)
        rc = track_capture_fill(s->rec + (size_t)k * s->rsize, s->rsize, &ms, scale);
    EXPECT(rc == AEROLIN_OK, "modes and capture at V = %g: %d", V, rc);
    if (rc == AEROLIN_OK) {
        s->nmodes[k] = ms.nmodes;
        for (int j = 0; j < ms.nmodes; j++) {
            s->re[k][j] = ms.modes[j].re;
            s->im[k][j] = ms.modes[j].im;
            s->kind[k][j] = ms.modes[j].kind;
        }
    }
    aerolin_trim_free(t);
    return rc;
}

/* The mode of branch b at point k (-1 if none). */
static int mode_of(const int *branch, int k, int b)
{
    for (int j = 0; j < NX; j++)
        if (branch[k * NX + j] == b)
            return j;
    return -1;
}

/* Physics the classifier does not use: roll subsidence is the fastest real mode and the spiral
 * the slowest, the short period is faster than the phugoid; the oscillatory ones are pairs. */
static void check_physics(const navion_sweep *s, const int *branch, const track_result *r)
{
    int id[AEROLIN_MODE_DUTCH_ROLL + 1];
    for (int k = 0; k <= AEROLIN_MODE_DUTCH_ROLL; k++)
        id[k] = -1;
    for (int b = 0; b < r->nbranches; b++)
        if (r->branches[b].kind >= 0 && r->branches[b].kind <= AEROLIN_MODE_DUTCH_ROLL)
            id[r->branches[b].kind] = b;
    for (int k = 0; k <= AEROLIN_MODE_DUTCH_ROLL; k++)
        EXPECT(id[k] >= 0, "a branch named %s", aerolin_mode_kind_name(k));
    for (int k = 0; k < P; k++) {
        int j[AEROLIN_MODE_DUTCH_ROLL + 1];
        int all = 1;
        for (int m = 0; m <= AEROLIN_MODE_DUTCH_ROLL; m++) {
            j[m] = id[m] >= 0 ? mode_of(branch, k, id[m]) : -1;
            all &= j[m] >= 0;
        }
        EXPECT(all, "every branch at point %d", k);
        if (!all)
            continue;
        double roll = s->re[k][j[AEROLIN_MODE_ROLL]], spiral = s->re[k][j[AEROLIN_MODE_SPIRAL]];
        EXPECT(s->im[k][j[AEROLIN_MODE_ROLL]] == 0 && s->im[k][j[AEROLIN_MODE_SPIRAL]] == 0,
               "roll and spiral real at point %d", k);
        for (int i = 0; i < s->nmodes[k]; i++)
            if (s->im[k][i] == 0)
                EXPECT(roll <= s->re[k][i] && fabs(spiral) <= fabs(s->re[k][i]),
                       "roll the fastest, spiral the slowest real mode at point %d", k);
        double sp = hypot(s->re[k][j[0]], s->im[k][j[0]]);
        double ph = hypot(s->re[k][j[1]], s->im[k][j[1]]);
        EXPECT(s->im[k][j[0]] > 0 && s->im[k][j[1]] > 0 && s->im[k][j[4]] > 0 && sp > 2 * ph,
               "short period, phugoid, Dutch roll pairs, short period faster at point %d", k);
    }
}

/* One level sweep V = lo, lo + step, ... (P points). hesitant: the classifier is expected to give
 * some mode a generic name at some point (the case tracking exists for). */
static void level_sweep(aerolin_ws *ws, aerolin_flight *fl, double lo, double step, int hesitant)
{
    navion_sweep s;
    memset(&s, 0, sizeof s);
    s.rsize = track_capture_size(NX);
    s.rec = calloc(P, s.rsize);
    EXPECT(s.rec != NULL, "records");
    int ok = s.rec != NULL;
    for (int k = 0; ok && k < P; k++) {
        s.caps[k] = (const track_capture *)(s.rec + (size_t)k * s.rsize);
        ok = trim_point(ws, fl, &s, k, lo + step * k) == AEROLIN_OK;
    }
    int branch[P * NX], back[P * NX];
    long pred[P];
    track_result r, rb;
    memset(&r, 0, sizeof r);
    memset(&rb, 0, sizeof rb);
    if (ok) {
        for (int k = 0; k < P; k++)
            pred[k] = k - 1;
        ok = track_resolve(P, s.caps, pred, NULL, branch, NX, &r) == AEROLIN_OK;
        EXPECT(ok, "resolve upwards: %s", r.message);
    }
    if (ok) {
        printf("V = %g..%g ft/s:", lo, lo + step * (P - 1));
        for (int b = 0; b < r.nbranches; b++)
            printf(" %d %s;", b, r.branches[b].name);
        printf("\n");
        EXPECT(r.nbranches == 5, "%d branches, expected 5", r.nbranches);
        int seen = 0, generic = 0;
        for (int b = 0; b < r.nbranches; b++) {
            const track_branch *br = &r.branches[b];
            EXPECT(br->npoints == P && br->event == TRACK_EVENT_START && br->end == TRACK_END_NONE,
                   "branch %d (%s): %ld points, event %d, end %d", b, br->name, br->npoints,
                   br->event, br->end);
            EXPECT(br->kind >= 0 && br->kind <= AEROLIN_MODE_DUTCH_ROLL, "branch %d is %s", b,
                   br->name);
            if (br->kind >= 0 && br->kind <= AEROLIN_MODE_DUTCH_ROLL)
                seen |= 1 << br->kind;
            /* where the classifier names it at all, it names it the same */
            for (int k = 0; k < P; k++) {
                int j = mode_of(branch, k, b);
                int kind = j >= 0 ? s.kind[k][j] : -1;
                generic += kind > AEROLIN_MODE_DUTCH_ROLL;
                EXPECT(j >= 0 && (kind == br->kind || kind > AEROLIN_MODE_DUTCH_ROLL),
                       "branch %s at point %d: classifier %s", br->name, k,
                       aerolin_mode_kind_name(kind) ? aerolin_mode_kind_name(kind) : "-");
            }
        }
        EXPECT(seen == 0x1f, "the five classical names, once each (mask %#x)", seen);
        if (hesitant)
            EXPECT(generic > 0, "the classifier hesitates somewhere in this range (%d)", generic);
        check_physics(&s, branch, &r);

        /* Walking down from the top speed: the same partition into branches, the same names. */
        for (int k = 0; k < P; k++)
            pred[k] = k + 1 < P ? k + 1 : -1;
        EXPECT(track_resolve(P, s.caps, pred, NULL, back, NX, &rb) == AEROLIN_OK,
               "resolve downwards: %s", rb.message);
        int same = rb.nbranches == r.nbranches;
        for (int k = 0; same && k < P; k++)
            for (int j = 0; j < s.nmodes[k]; j++) {
                int a = branch[k * NX + j], b = back[k * NX + j];
                same &= a >= 0 && b >= 0 && r.branches[a].kind == rb.branches[b].kind;
            }
        EXPECT(same, "downwards: the same branches");
    }
    track_result_free(&r);
    track_result_free(&rb);
    free(s.rec);
}

int main(void)
{
    aerolin_ws *ws = aerolin_ws_create(&navion_model);
    aerolin_flight *fl = aerolin_flight_create(&navion_model);
    EXPECT(ws && fl, "workspaces");
    if (ws && fl) {
        /* the range, 10 ft/s apart */
        level_sweep(ws, fl, 100.0, 10.0, 0);
        /* far wider and 40 ft/s apart: at 60 ft/s the classifier calls the short period
         * "longitudinal oscillatory", above about 400 the Dutch roll "lateral oscillatory" (its
         * yaw share falls below the naming threshold); tracked, each stays one named branch */
        level_sweep(ws, fl, 60.0, 40.0, 1);
    }
    aerolin_flight_free(fl);
    aerolin_ws_free(ws);
    return rt_test_finish();
}
