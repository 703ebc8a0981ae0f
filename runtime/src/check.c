/* check.c - symbolic vs numeric Jacobian comparison at one point and over a model's points. */
#include "rt_internal.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

void aerolin_check_options_init(aerolin_check_options *opts)
{
    *opts = (aerolin_check_options){.rtol = 1e-6, .fd_factor = 100.0, .err_factor = 2.0,
                                    .samples = 10, .seed = 1, .box_rel = 0.1, .box_abs = 1.0,
                                    .box_abs_angle = 0.1, .max_report = 10, .verbose = 0};
}

static const char *const block_names[6] = {"fx", "fxd", "fu", "yx", "yxd", "yu"};

const char *aerolin_check_label(const aerolin_model *m, const aerolin_check_entry *e, char *buf,
                                size_t size)
{
    if (!buf || size == 0)
        return buf;
    if (!m || !e || e->block < 0 || e->block > 5) {
        snprintf(buf, size, "?");
        return buf;
    }
    const char *row = e->block < 3 ? m->state_names[e->row] : m->output_names[e->row];
    int b = e->block % 3; /* 0: x, 1: xd, 2: u */
    char col[128];
    rt_colname(m, b == 0 ? RT_COL_STATE : b == 1 ? RT_COL_XDOT : RT_COL_INPUT, e->col, col,
               sizeof col);
    if (e->deriv >= 0 && e->deriv < m->nderiv)
        snprintf(buf, size, "%s[%s][%s] (%s)", block_names[e->block], row, col,
                 m->derivatives[e->deriv].name);
    else
        snprintf(buf, size, "%s[%s][%s]", block_names[e->block], row, col);
    return buf;
}

/* a comes before b in a worst-first list */
static int worse(const aerolin_check_entry *a, const aerolin_check_entry *b)
{
    if (a->ratio != b->ratio)
        return a->ratio > b->ratio;
    if (a->block != b->block)
        return a->block < b->block;
    if (a->row != b->row)
        return a->row < b->row;
    return a->col < b->col;
}

/* Heap sort, worst first; qsort may allocate, and per-point code must not. */
static void sift_down(aerolin_check_entry *v, int start, int end)
{
    int root = start;
    while (2 * root + 1 < end) {
        int child = 2 * root + 1;
        /* a min-heap on "worse" leaves the worst entries at the front after sorting */
        if (child + 1 < end && worse(&v[child], &v[child + 1]))
            child++;
        if (!worse(&v[root], &v[child]))
            return;
        aerolin_check_entry t = v[root];
        v[root] = v[child];
        v[child] = t;
        root = child;
    }
}

static void sort_worst_first(aerolin_check_entry *v, int n)
{
    for (int start = n / 2 - 1; start >= 0; start--)
        sift_down(v, start, n);
    for (int end = n - 1; end > 0; end--) {
        aerolin_check_entry t = v[0];
        v[0] = v[end];
        v[end] = t;
        sift_down(v, 0, end);
    }
}

static int find_derivative(const aerolin_model *m, int block, int row, int col)
{
    if (block > 2)
        return -1;
    for (int k = 0; k < m->nderiv; k++) {
        const aerolin_derivative *d = &m->derivatives[k];
        if (d->block == block && d->row == row && d->col == col)
            return k;
    }
    return -1;
}

/* T_i: max |F_i| seen, or the sum over the row's columns of |J_ij| s_j. */
static void row_magnitudes(int rows, const double *mag, const double *const sym[3],
                           const double *const num[3], const int ncols[3],
                           const double *const s[3], double *T)
{
    for (int i = 0; i < rows; i++) {
        double sum = 0.0;
        for (int b = 0; b < 3; b++)
            for (int j = 0; j < ncols[b]; j++) {
                double a = fabs(sym[b][i + j * rows]), c = fabs(num[b][i + j * rows]);
                sum += (a > c ? a : c) * s[b][j];
            }
        T[i] = mag[i] > sum ? mag[i] : sum;
    }
}

int aerolin_check_point(aerolin_ws *ws, const double *x, const double *xd, const double *u,
                        const double *p, const aerolin_check_options *opts,
                        aerolin_check_report *out)
{
    if (!ws || !out)
        return ws ? rt_fail(ws, AEROLIN_ERR_ARGUMENT, "no report struct") : AEROLIN_ERR_ARGUMENT;
    aerolin_check_options defaults;
    if (!opts) {
        aerolin_check_options_init(&defaults);
        opts = &defaults;
    }
    if (!(opts->rtol >= 0) || !(opts->fd_factor >= 0) || !(opts->err_factor >= 0))
        return rt_fail(ws, AEROLIN_ERR_ARGUMENT, "check tolerances must be non-negative");
    if (!p)
        p = ws->m->param_defaults;
    int nx = ws->nx, nu = ws->nu, ny = ws->ny, rc;
    aerolin_numjac nj;
    if ((rc = aerolin_numeric_jacobians(ws, x, xd, u, p, &nj)) != AEROLIN_OK ||
        (rc = rt_call_jac(ws, x, xd, u, p, ws->ck_fx, ws->ck_fxd, ws->ck_fu)) != AEROLIN_OK ||
        (rc = rt_call_out_jac(ws, x, xd, u, p, ws->ck_yx, ws->ck_yxd, ws->ck_yu)) != AEROLIN_OK)
        return rc;
    const char *ctx = "symbolic Jacobian";
    if ((rc = rt_scan(ws, "fx", ws->ck_fx, RT_ROW_STATE, nx, RT_COL_STATE, nx, ctx)) ||
        (rc = rt_scan(ws, "fxd", ws->ck_fxd, RT_ROW_STATE, nx, RT_COL_XDOT, nx, ctx)) ||
        (rc = rt_scan(ws, "fu", ws->ck_fu, RT_ROW_STATE, nx, RT_COL_INPUT, nu, ctx)))
        return rc;
    if (ny && ((rc = rt_scan(ws, "yx", ws->ck_yx, RT_ROW_OUTPUT, ny, RT_COL_STATE, nx, ctx)) ||
               (rc = rt_scan(ws, "yxd", ws->ck_yxd, RT_ROW_OUTPUT, ny, RT_COL_XDOT, nx, ctx)) ||
               (rc = rt_scan(ws, "yu", ws->ck_yu, RT_ROW_OUTPUT, ny, RT_COL_INPUT, nu, ctx))))
        return rc;

    double *T_f = ws->ck_tf, *T_y = ws->ck_ty;
    const int ncols[3] = {nx, nx, nu};
    const double *sym[6] = {ws->ck_fx, ws->ck_fxd, ws->ck_fu, ws->ck_yx, ws->ck_yxd, ws->ck_yu};
    const double *num[6] = {nj.fx, nj.fxd, nj.fu, nj.yx, nj.yxd, nj.yu};
    const double *err[6] = {nj.err_fx, nj.err_fxd, nj.err_fu, nj.err_yx, nj.err_yxd, nj.err_yu};
    double *s_x = ws->ck_sx, *s_xd = ws->ck_sxd, *s_u = ws->ck_su;
    for (int j = 0; j < nx; j++) {
        s_x[j] = rt_step_scale(x[j], ws->scale_x[j]);
        s_xd[j] = rt_step_scale(xd[j], ws->scale_xd[j]);
    }
    for (int j = 0; j < nu; j++)
        s_u[j] = rt_step_scale(u[j], ws->scale_u[j]);
    const double *s[3] = {s_x, s_xd, s_u};
    row_magnitudes(nx, nj.magnitude_f, sym, num, ncols, s, T_f);
    if (ny)
        row_magnitudes(ny, nj.magnitude_y, sym + 3, num + 3, ncols, s, T_y);

    const double fd_unit = opts->fd_factor * pow(DBL_EPSILON, 2.0 / 3.0);
    int n = 0, nfail = 0;
    for (int b = 0; b < 6; b++) {
        int rows = b < 3 ? nx : ny, cols = ncols[b % 3];
        const double *T = b < 3 ? T_f : T_y;
        for (int j = 0; j < cols; j++)
            for (int i = 0; i < rows; i++) {
                aerolin_check_entry *e = &ws->ck_entries[n++];
                int k = i + j * rows;
                double a = sym[b][k], c = num[b][k];
                double big = fabs(a) > fabs(c) ? fabs(a) : fabs(c);
                e->block = b;
                e->row = i;
                e->col = j;
                e->deriv = find_derivative(ws->m, b, i, j);
                e->sym = a;
                e->num = c;
                e->abs_err = fabs(a - c);
                e->rel_err = big > 0 ? e->abs_err / big : 0.0;
                e->tol = opts->rtol * big + fd_unit * T[i] / s[b % 3][j] +
                         opts->err_factor * err[b][k];
                e->ratio = e->abs_err == 0 ? 0.0 : e->tol > 0 ? e->abs_err / e->tol : HUGE_VAL;
                e->point = -1;
                e->sample = -1;
                if (!(e->abs_err <= e->tol))
                    nfail++;
            }
    }
    sort_worst_first(ws->ck_entries, n);
    out->nentries = n;
    out->nfail = nfail;
    out->entries = ws->ck_entries;
    if (nfail > 0) {
        char label[256];
        aerolin_check_label(ws->m, &ws->ck_entries[0], label, sizeof label);
        return rt_fail(ws, AEROLIN_CHECK_FAILED,
                       "%d of %d Jacobian entries disagree; worst %s: symbolic %.10g, numeric "
                       "%.10g (tolerance %.3g)",
                       nfail, n, label, ws->ck_entries[0].sym, ws->ck_entries[0].num,
                       ws->ck_entries[0].tol);
    }
    return AEROLIN_OK;
}

/* ---- over all points ------------------------------------------------------- */

static uint64_t splitmix64(uint64_t *state)
{
    uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

/* uniform in [-1, 1) */
static double uniform_pm1(uint64_t *state)
{
    return (double)(splitmix64(state) >> 11) * 0x1.0p-52 - 1.0;
}

static double box_half_width(const aerolin_check_options *o, double v, const char *unit)
{
    double a = (unit && strncmp(unit, "rad", 3) == 0) ? o->box_abs_angle : o->box_abs;
    return o->box_rel * fabs(v) + a;
}

/* Keeps ws->ck_worst the worst distinct (block,row,col) entries, at most cap. */
static void keep_worst(aerolin_ws *ws, int *nworst, int cap, const aerolin_check_entry *e)
{
    aerolin_check_entry *w = ws->ck_worst;
    int at = -1;
    for (int k = 0; k < *nworst; k++)
        if (w[k].block == e->block && w[k].row == e->row && w[k].col == e->col) {
            at = k;
            break;
        }
    if (at >= 0) {
        if (!worse(e, &w[at]))
            return;
    } else if (*nworst < cap) {
        at = (*nworst)++;
    } else if (worse(e, &w[*nworst - 1])) {
        at = *nworst - 1;
    } else {
        return;
    }
    w[at] = *e;
    while (at > 0 && worse(&w[at], &w[at - 1])) {
        aerolin_check_entry t = w[at];
        w[at] = w[at - 1];
        w[at - 1] = t;
        at--;
    }
}

static const char *centre_name(const aerolin_model *m, int c)
{
    return c >= 0 ? m->points[c].name : "(default)";
}

/* Lookup arguments of a named point on a breakpoint where the table's derivative jumps: the
 * symbolic Jacobian there is one of the one-sided derivatives, and the numeric one straddles the
 * jump. No allocation: at most a fixed number are listed. */
static void warn_breakpoints(FILE *log, const aerolin_model *m, const char *point, const double *x,
                             const double *xd, const double *u, const double *p)
{
    enum { MAX_HITS = 32 };
    if (!log || m->abi_version < 2 || !m->breakpoint_hits)
        return;
    aerolin_breakpoint_hit hits[MAX_HITS];
    int n = m->breakpoint_hits(x, xd, u, p, hits, MAX_HITS);
    for (int k = 0; k < n && k < MAX_HITS; k++) {
        const aerolin_breakpoint_hit *h = &hits[k];
        if (h->table < 0 || h->table >= m->ntables)
            continue;
        const aerolin_table_info *t = &m->tables[h->table];
        fprintf(log, "warning: point '%s': argument %d of table %s lies on breakpoint %.17g "
                     "(%s: derivative jumps here)\n",
                point, h->arg + 1, t->name, h->value,
                t->interpolation == AEROLIN_INTERP_LINEAR ? "linear table" : "clamped end");
    }
    if (n > MAX_HITS)
        fprintf(log, "warning: point '%s': %d more table arguments lie on breakpoints\n", point,
                n - MAX_HITS);
}

static void print_values(FILE *log, const aerolin_model *m, const double *x, const double *u)
{
    fprintf(log, "      at");
    for (int i = 0; i < m->nx; i++)
        fprintf(log, " %s=%.17g", m->state_names[i], x[i]);
    for (int i = 0; i < m->nu; i++)
        fprintf(log, " %s=%.17g", m->input_names[i], u[i]);
    fprintf(log, "\n");
}

int aerolin_check_model(aerolin_ws *ws, const aerolin_check_options *opts, FILE *log,
                        aerolin_check_summary *out)
{
    if (!ws || !out)
        return ws ? rt_fail(ws, AEROLIN_ERR_ARGUMENT, "no summary struct") : AEROLIN_ERR_ARGUMENT;
    aerolin_check_options defaults;
    if (!opts) {
        aerolin_check_options_init(&defaults);
        opts = &defaults;
    }
    if (opts->samples < 0 || !(opts->box_rel >= 0) || !(opts->box_abs >= 0) ||
        !(opts->box_abs_angle >= 0))
        return rt_fail(ws, AEROLIN_ERR_ARGUMENT, "bad check options (negative samples or box)");
    const aerolin_model *m = ws->m;
    int nx = ws->nx, nu = ws->nu;
    int cap = opts->max_report > 1 ? opts->max_report : 1;
    if (cap > ws->ck_nentries)
        cap = ws->ck_nentries;
    *out = (aerolin_check_summary){0};
    int nworst = 0;
    char first_error[RT_MESSAGE_SIZE + 128] = "";
    int ncentres = m->npoints > 0 ? m->npoints : 1;
    for (int ci = 0; ci < ncentres; ci++) {
        int c = m->npoints > 0 ? ci : -1;
        rt_load_point(m, c >= 0 ? &m->points[c] : NULL, ws->ck_cx, ws->ck_cu, ws->ck_p);
        for (int s = -1; s < opts->samples; s++) {
            /* a named point must work; samples and the synthetic default may be skipped */
            int must = s < 0 && c >= 0;
            if (s < 0) {
                memcpy(ws->ck_x, ws->ck_cx, sizeof(double) * (size_t)nx);
                if (nu)
                    memcpy(ws->ck_u, ws->ck_cu, sizeof(double) * (size_t)nu);
            } else {
                uint64_t st = (uint64_t)opts->seed * 0x100000001B3ull ^
                              ((uint64_t)(ci + 1) << 32) ^ (uint64_t)(s + 1);
                for (int i = 0; i < nx; i++)
                    ws->ck_x[i] = ws->ck_cx[i] + uniform_pm1(&st) *
                                      box_half_width(opts, ws->ck_cx[i], rt_unit(m->state_units, i));
                for (int i = 0; i < nu; i++)
                    ws->ck_u[i] = ws->ck_cu[i] + uniform_pm1(&st) *
                                      box_half_width(opts, ws->ck_cu[i], rt_unit(m->input_units, i));
            }
            memset(ws->ck_xd, 0, sizeof(double) * (size_t)nx);
            aerolin_check_report rep;
            int rc = aerolin_resolve_xd(ws, ws->ck_x, ws->ck_u, ws->ck_p, ws->ck_xd);
            if (rc == AEROLIN_OK)
                rc = aerolin_check_point(ws, ws->ck_x, ws->ck_xd, ws->ck_u, ws->ck_p, opts, &rep);
            if (rc < 0)
                return rc; /* fatal: bad arguments or LAPACK misuse */
            if (rc != AEROLIN_OK && rc != AEROLIN_CHECK_FAILED) {
                if (must) {
                    out->points_failed++;
                    if (!first_error[0])
                        snprintf(first_error, sizeof first_error, "point %s: %s",
                                 centre_name(m, c), ws->message);
                    if (log)
                        fprintf(log, "  point %s: FAILED: %s\n", centre_name(m, c), ws->message);
                } else {
                    out->points_skipped++;
                    if (log && opts->verbose >= 1) {
                        fprintf(log, "  point %s sample %d: skipped: %s\n", centre_name(m, c), s,
                                ws->message);
                    }
                }
                continue;
            }
            if (must)
                warn_breakpoints(log, m, centre_name(m, c), ws->ck_x, ws->ck_xd, ws->ck_u,
                                 ws->ck_p);
            out->points_checked++;
            out->entries_checked += rep.nentries;
            out->entries_failed += rep.nfail;
            if (rep.nfail > 0) {
                out->points_failed++;
                if (!first_error[0])
                    snprintf(first_error, sizeof first_error, "point %s%s: %s",
                             centre_name(m, c), s >= 0 ? " (random sample)" : "", ws->message);
            }
            for (int k = 0; k < rep.nentries; k++) {
                aerolin_check_entry e = rep.entries[k];
                e.point = c;
                e.sample = s;
                if (nworst == cap && !worse(&e, &ws->ck_worst[nworst - 1]))
                    break; /* sorted: nothing later can enter */
                keep_worst(ws, &nworst, cap, &e);
            }
            /* quiet mode names failing named points only; the summary has the rest */
            if (log && (opts->verbose >= 1 || (rep.nfail > 0 && s < 0))) {
                char label[256];
                aerolin_check_label(m, &rep.entries[0], label, sizeof label);
                if (s < 0)
                    fprintf(log, "  point %s: %d entries, %d failed, worst %.3g of tolerance: %s\n",
                            centre_name(m, c), rep.nentries, rep.nfail, rep.entries[0].ratio,
                            label);
                else
                    fprintf(log,
                            "  point %s sample %d: %d entries, %d failed, worst %.3g of tolerance: "
                            "%s\n",
                            centre_name(m, c), s, rep.nentries, rep.nfail, rep.entries[0].ratio,
                            label);
                if (rep.nfail > 0 || opts->verbose >= 2)
                    print_values(log, m, ws->ck_x, ws->ck_u);
            }
            if (log && opts->verbose >= 2) {
                for (int k = 0; k < rep.nentries; k++) {
                    char label[256];
                    const aerolin_check_entry *e = &rep.entries[k];
                    aerolin_check_label(m, e, label, sizeof label);
                    fprintf(log, "      %-32s %24.17g %24.17g  rel %.2e  ratio %.3g%s\n", label,
                            e->sym, e->num, e->rel_err, e->ratio,
                            e->abs_err <= e->tol ? "" : "  FAIL");
                }
            }
        }
    }
    out->nworst = nworst;
    out->worst = ws->ck_worst;
    if (out->points_failed > 0) {
        return rt_fail(ws, AEROLIN_CHECK_FAILED, "%s", first_error);
    }
    if (out->points_checked == 0)
        return rt_fail(ws, AEROLIN_CHECK_FAILED,
                       "no point could be checked (all %d were skipped)", out->points_skipped);
    return AEROLIN_OK;
}
