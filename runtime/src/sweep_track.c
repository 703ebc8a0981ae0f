/* sweep_track.c - the sweep's bridge to the mode tracker (track_internal.h): per-point captures of the modes and the post-pass that gives them branch ids. */
#include "sweep_internal.h"
#include "track_internal.h"

#include <string.h>

size_t rt_sweep_track_capture_size(const aerolin_sweep *s)
{
    return track_capture_size(s->nmodes_max);
}

int rt_sweep_track_ctx_create(aerolin_sweep *s, sweep_ctx *c)
{
    c->track = NULL;
    if (!s->track_size)
        return AEROLIN_OK;
    c->track = rt_sweep_alloc(s, sizeof(double) * (size_t)s->nmodes_max);
    return c->track ? AEROLIN_OK : AEROLIN_ERR_NOMEM;
}

void rt_sweep_track_ctx_free(aerolin_sweep *s, sweep_ctx *c)
{
    rt_sweep_release(s, c->track);
    c->track = NULL;
}

static void *record(const aerolin_sweep *s, long k)
{
    return s->capture + (size_t)k * s->track_size;
}

int rt_sweep_track_capture(const aerolin_sweep *s, sweep_ctx *c, const aerolin_mode_set *ms,
                           const aerolin_linear *lin, long k)
{
    aerolin_statespace ss;
    double *scale = c->track;
    int st = aerolin_flight_subsystem(c->fl, lin, s->subsystem, &ss);
    if (st == AEROLIN_OK)
        st = aerolin_mode_nondim_scales(s->m, lin->p, ms, ss.V0, scale);
    if (st == AEROLIN_OK)
        st = track_capture_fill(record(s, k), s->track_size, ms, scale);
    return st;
}

void rt_sweep_track_fail(const aerolin_sweep *s, long k)
{
    if (s->track_size)
        track_capture_fail(record(s, k), s->nmodes_max);
}

/* Every mode's branch -1, no branches. */
static void untracked(aerolin_sweep *s)
{
    for (long k = 0; k < s->npoints; k++)
        for (int j = 0; j < s->nmodes[k]; j++)
            s->modes[(size_t)k * (size_t)s->nmodes_max + (size_t)j].branch = -1;
}

/* Copies the tracker's branches and the modes' ids. */
static int take_result(aerolin_sweep *s, const track_result *r, const int *branch)
{
    s->branches = rt_sweep_alloc(s, sizeof(aerolin_sweep_branch) * (size_t)(r->nbranches + 1));
    if (!s->branches)
        return AEROLIN_ERR_NOMEM;
    for (int b = 0; b < r->nbranches; b++) {
        const track_branch *t = &r->branches[b];
        s->branches[b] = (aerolin_sweep_branch){
            .id = t->id, .kind = t->kind, .name = t->name, .oscillatory = t->oscillatory,
            .first_point = t->first_point, .last_point = t->last_point, .npoints = t->npoints,
            .event = t->event, .parent1 = t->parent1, .parent2 = t->parent2,
            .event_point = t->event_point, .end = t->end, .end_point = t->end_point,
            .child1 = t->child1, .child2 = t->child2};
    }
    s->nbranches = r->nbranches;
    for (long k = 0; k < s->npoints; k++)
        for (int j = 0; j < s->nmodes[k]; j++)
            s->modes[(size_t)k * (size_t)s->nmodes_max + (size_t)j].branch =
                branch[(size_t)k * (size_t)s->nmodes_max + (size_t)j];
    return AEROLIN_OK;
}

int rt_sweep_track_resolve(aerolin_sweep *s)
{
    rt_sweep_track_release(s);
    untracked(s);
    if (!s->track_size)
        return AEROLIN_OK;
    const track_capture **caps = rt_sweep_alloc(s, sizeof *caps * (size_t)s->npoints);
    int *branch = rt_sweep_alloc(s, sizeof(int) * (size_t)s->npoints * (size_t)s->nmodes_max);
    int st = caps && branch ? AEROLIN_OK : AEROLIN_ERR_NOMEM;
    for (long k = 0; st == AEROLIN_OK && k < s->npoints; k++)
        caps[k] = s->status[k] == AEROLIN_OK ? record(s, k) : NULL;
    track_result r;
    memset(&r, 0, sizeof r);
    if (st == AEROLIN_OK) {
        st = track_resolve(s->npoints, caps, s->predecessor, NULL, branch, s->nmodes_max, &r);
        if (st != AEROLIN_OK)
            rt_sweep_fail(s, st, "sweep: mode tracking: %s", r.message);
    }
    if (st == AEROLIN_OK)
        st = take_result(s, &r, branch);
    track_result_free(&r);
    rt_sweep_release(s, caps);
    rt_sweep_release(s, branch);
    return st;
}

void rt_sweep_track_release(aerolin_sweep *s)
{
    rt_sweep_release(s, s->branches);
    s->branches = NULL;
    s->nbranches = 0;
}
