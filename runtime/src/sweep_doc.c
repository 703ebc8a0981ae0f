/* sweep_doc.c - a sweep as a document of named matrices (the .m and .mat exports of aerolin_document_write; docs/sweep.md lists the tables). */
#include "sweep_internal.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

enum { T_GRID, T_STATUS, T_FREE, T_OUTPUTS, T_MODE_RE, T_MODE_IM, T_MODE_WN, T_MODE_ZETA,
       T_MODE_KIND, T_BRANCH_RE, T_BRANCH_IM, T_BRANCH_WN, T_BRANCH_ZETA, T_COUNT };

static const char *const status_cols[] = {"status", "iterations", "restarted", "predecessor"};

/* The value of table t at point k, column j. */
static double cell(const aerolin_sweep *s, int t, long k, int j)
{
    int ok = s->status[k] == AEROLIN_OK;
    const aerolin_sweep_mode *m = s->modes + (size_t)k * (size_t)s->nmodes_max;
    switch (t) {
    case T_GRID: return s->grid[(size_t)k * (size_t)s->naxes + (size_t)j];
    case T_STATUS:
        return j == 0 ? s->status[k] : j == 1 ? s->iterations[k] : j == 2 ? s->restarted[k]
                                                                           : (double)s->predecessor[k];
    case T_FREE: return ok ? s->free_values[(size_t)k * (size_t)s->nfree + (size_t)j] : NAN;
    case T_OUTPUTS:
        return ok ? s->output_values[(size_t)k * (size_t)s->noutputs + (size_t)j] : NAN;
    default: break;
    }
    if (t <= T_MODE_KIND) {
        if (!ok || j >= s->nmodes[k])
            return NAN;
        const aerolin_sweep_mode *x = &m[j];
        return t == T_MODE_RE ? x->re : t == T_MODE_IM ? x->im : t == T_MODE_WN ? x->wn
               : t == T_MODE_ZETA ? x->zeta : (double)x->kind;
    }
    for (int i = 0; ok && i < s->nmodes[k]; i++)
        if (m[i].branch == j)
            return t == T_BRANCH_RE ? m[i].re : t == T_BRANCH_IM ? m[i].im
                   : t == T_BRANCH_WN ? m[i].wn : m[i].zeta;
    return NAN;
}

int rt_sweep_write_document(aerolin_sweep *s, int format, const char *path)
{
    static const char *const names[T_COUNT] = {
        "grid", "status", "trim_free", "outputs", "mode_re", "mode_im", "mode_wn", "mode_zeta",
        "mode_kind", "branch_re", "branch_im", "branch_wn", "branch_zeta"};
    static const char *const descriptions[T_COUNT] = {
        "the axis values of each point", "status (0 ok), trim iterations, restarted, predecessor",
        "the trim's free variables (NaN where the point failed)", "the extra outputs",
        "each point's modes in the classifier's order: real part [1/s]", "imaginary part [rad/s]",
        "natural frequency [rad/s]", "damping ratio", "aerolin_mode_kind of the mode",
        "tracked branch b: real part [1/s]", "imaginary part [rad/s]", "natural frequency [rad/s]",
        "damping ratio"};
    const int cols[T_COUNT] = {s->naxes, 4, s->nfree, s->noutputs, s->nmodes_max, s->nmodes_max,
                               s->nmodes_max, s->nmodes_max, s->nmodes_max, s->nbranches,
                               s->nbranches, s->nbranches, s->nbranches};
    const char *axis_names[SWEEP_MAX_AXES], *axis_units[SWEEP_MAX_AXES];
    const char *free_names[64], *free_units[64];
    const char *out_names[SWEEP_MAX_OUTPUTS], *out_units[SWEEP_MAX_OUTPUTS];
    for (int a = 0; a < s->naxes; a++)
        axis_names[a] = aerolin_sweep_axis_name(s, a, &axis_units[a]);
    for (int j = 0; j < s->nfree; j++)
        free_names[j] = aerolin_sweep_free_name(s, j, &free_units[j]);
    for (int j = 0; j < s->noutputs; j++)
        out_names[j] = aerolin_sweep_output_name(s, j, &out_units[j]);
    size_t total = 0;
    for (int t = 0; t < T_COUNT; t++)
        total += (size_t)s->npoints * (size_t)cols[t];
    double *data = rt_sweep_alloc(s, sizeof(double) * (total ? total : 1));
    if (!data)
        return AEROLIN_ERR_NOMEM;
    aerolin_table tables[T_COUNT];
    int ntables = 0;
    double *at = data;
    for (int t = 0; t < T_COUNT; t++) {
        if (cols[t] == 0)
            continue;
        for (int j = 0; j < cols[t]; j++)
            for (long k = 0; k < s->npoints; k++)
                at[(size_t)k + (size_t)j * (size_t)s->npoints] = cell(s, t, k, j);
        tables[ntables++] = (aerolin_table){
            .name = names[t], .description = descriptions[t], .rows = (int)s->npoints,
            .cols = cols[t], .data = at,
            .col_names = t == T_GRID ? axis_names : t == T_STATUS ? status_cols
                         : t == T_FREE ? free_names : t == T_OUTPUTS ? out_names : NULL,
            .col_units = t == T_GRID ? axis_units : t == T_FREE ? free_units
                         : t == T_OUTPUTS ? out_units : NULL};
        at += (size_t)s->npoints * (size_t)cols[t];
    }
    aerolin_document doc = {s->m->name, "sweep", ntables, tables};
    char err[RT_MESSAGE_SIZE];
    int st = aerolin_document_write(&doc, format, path, err, sizeof err);
    rt_sweep_release(s, data);
    return st == AEROLIN_OK ? st : rt_sweep_fail(s, st, "%s", err);
}
