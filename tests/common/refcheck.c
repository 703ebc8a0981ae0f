/* refcheck.c - shared helpers of the published-data tests (see refcheck.h). */
#include "refcheck.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- counting -------------------------------------------------------------------------- */

static int npassed, nfailed;

void rc_record(int ok)
{
    if (ok)
        npassed++;
    else
        nfailed++;
}

int rc_check(int ok, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs(ok ? "ok   " : "FAIL ", stdout);
    vprintf(fmt, ap);
    fputc('\n', stdout);
    va_end(ap);
    rc_record(ok);
    return ok;
}

int rc_summary(void)
{
    printf("%d passed, %d failed\n", npassed, nfailed);
    return nfailed == 0 ? 0 : 1;
}

double rc_rel_err(double got, double want)
{
    return fabs(got - want) / fabs(want);
}

int rc_within(double got, double want, double tol)
{
    return fabs(got - want) <= tol * fabs(want) || (want == 0 && fabs(got) <= tol);
}

/* ---- reference TSV rows ------------------------------------------------------------------- */

/* The next data row of a reference file: its first three tab-separated fields (empty fields
 * kept as ""). Comment lines and lines with fewer than three fields are skipped; the rest of a
 * line longer than the buffer is discarded (the first three fields are short). 1 for a row,
 * 0 at the end of the file. */
static int next_row(FILE *fp, char *line, size_t size, char **group, char **name, char **value)
{
    while (fgets(line, (int)size, fp)) {
        size_t len = strlen(line);
        if (len > 0 && line[len - 1] == '\n')
            line[--len] = '\0';
        else if (!feof(fp)) {
            int c;
            while ((c = fgetc(fp)) != EOF && c != '\n')
                ;
        }
        if (len > 0 && line[len - 1] == '\r')
            line[--len] = '\0';
        if (line[0] == '#')
            continue;
        char *fields[3] = {line, NULL, NULL};
        int ok = 1;
        for (int k = 1; k < 3 && ok; k++) {
            char *tab = strchr(fields[k - 1], '\t');
            if (!tab)
                ok = 0;
            else {
                *tab = '\0';
                fields[k] = tab + 1;
            }
        }
        if (!ok)
            continue;
        char *tab = strchr(fields[2], '\t');
        if (tab)
            *tab = '\0';
        *group = fields[0];
        *name = fields[1];
        *value = fields[2];
        return 1;
    }
    return 0;
}

/* A plain number filling the whole field. */
static int parse_number(const char *text, double *value)
{
    char *end;
    *value = strtod(text, &end);
    if (end == text)
        return 0;
    while (*end == ' ')
        end++;
    return *end == '\0';
}

/* "re +/- im i" (an eigenvalue pair as the reference files write it). */
static int parse_pair(const char *text, double *re, double *im)
{
    char tail[2] = "";
    return sscanf(text, "%lf +/- %lf%1s", re, im, tail) >= 2 && (tail[0] == '\0' || tail[0] == 'i');
}

static const rc_row *row_at(const rc_row *first, size_t stride, size_t i)
{
    return (const rc_row *)(const void *)((const char *)first + i * stride);
}

int rc_check_tsv(const char *path, const rc_row *first, size_t n, size_t stride,
                 const char *what)
{
    FILE *fp = fopen(path, "r");
    if (!fp) {
        rc_check(0, "cannot open %s (to compare the carried %s)", path, what);
        return -1;
    }
    /* per row: 0 not seen, 1 seen once and equal, -1 different, -2 repeated */
    int *state = calloc(n ? n : 1, sizeof *state);
    if (!state) {
        fclose(fp);
        rc_check(0, "out of memory comparing %s", what);
        return -1;
    }
    char line[4096], *group, *name, *value;
    while (next_row(fp, line, sizeof line, &group, &name, &value)) {
        for (size_t i = 0; i < n; i++) {
            const rc_row *r = row_at(first, stride, i);
            if (strcmp(r->group, group) != 0 || strcmp(r->name, name) != 0)
                continue;
            double re = 0, im = 0;
            int ok = r->im != 0 ? parse_pair(value, &re, &im) && re == r->value && im == r->im
                                : parse_number(value, &re) && re == r->value;
            if (state[i] != 0) {
                printf("     TSV repeated %s/%s in %s\n", group, name, path);
                state[i] = -2;
            } else if (!ok) {
                if (r->im != 0)
                    printf("     TSV mismatch %s/%s: carried %.10g +/- %.10gi, file has '%s'\n",
                           group, name, r->value, r->im, value);
                else
                    printf("     TSV mismatch %s/%s: carried %.10g, file has '%s'\n", group,
                           name, r->value, value);
                state[i] = -1;
            } else
                state[i] = 1;
        }
    }
    fclose(fp);
    int bad = 0;
    for (size_t i = 0; i < n; i++) {
        if (state[i] == 0) {
            const rc_row *r = row_at(first, stride, i);
            printf("     TSV missing  %s/%s (no such row in %s)\n", r->group, r->name, path);
        }
        bad += state[i] != 1;
    }
    free(state);
    rc_check(bad == 0, "%zu carried %s agree with %s (%d wrong, missing or repeated)", n, what,
             path, bad);
    return bad;
}

int rc_tsv_number(const char *path, const char *group, const char *name, double *value)
{
    FILE *fp = fopen(path, "r");
    if (!fp) {
        fprintf(stderr, "cannot open %s\n", path);
        return -1;
    }
    char line[4096], *g, *nm, *text;
    int found = 0, ok = 0;
    while (next_row(fp, line, sizeof line, &g, &nm, &text))
        if (strcmp(g, group) == 0 && strcmp(nm, name) == 0) {
            found++;
            ok = parse_number(text, value);
            if (!ok)
                fprintf(stderr, "%s: row %s/%s: '%s' is not a number\n", path, group, name, text);
        }
    fclose(fp);
    if (found != 1) {
        fprintf(stderr, "%s: row %s/%s %s\n", path, group, name,
                found ? "appears more than once" : "is missing");
        return -1;
    }
    return ok ? 0 : -1;
}

/* ---- named derivatives through the descriptor ----------------------------------------------- */

int rc_find_index(const char *const *names, int n, const char *name)
{
    for (int i = 0; i < n; i++)
        if (strcmp(names[i], name) == 0)
            return i;
    return -1;
}

static int all_finite(const double *v, int n)
{
    for (int i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

void rc_point_jacobian_free(rc_point_jacobian *j)
{
    if (j) {
        free(j->buffer);
        memset(j, 0, sizeof *j);
    }
}

int rc_point_jacobian_eval(const aerolin_model *m, const char *point, rc_point_jacobian *out)
{
    memset(out, 0, sizeof *out);
    const aerolin_point *ref = NULL;
    for (int k = 0; k < m->npoints; k++)
        if (strcmp(m->points[k].name, point) == 0)
            ref = &m->points[k];
    if (!ref) {
        fprintf(stderr, "the model has no operating point '%s'\n", point);
        return -1;
    }
    int nx = m->nx, nu = m->nu, np = m->np;
    double *buf = calloc((size_t)(3 * nx + nu + np + 2 * nx * nx + nx * nu), sizeof *buf);
    if (!buf) {
        fprintf(stderr, "out of memory\n");
        return -1;
    }
    double *x = buf, *xd = x + nx, *fval = xd + nx, *u = fval + nx;
    double *p = u + nu, *fx = p + np, *fxd = fx + nx * nx, *fu = fxd + nx * nx;
    memcpy(p, m->param_defaults, (size_t)np * sizeof *p);
    for (int k = 0; k < ref->nvalues; k++) {
        const aerolin_point_value *pv = &ref->values[k];
        double *dst = pv->kind == 0 ? x : pv->kind == 1 ? u : p;
        int n = pv->kind == 0 ? nx : pv->kind == 1 ? nu : np;
        if (pv->kind < 0 || pv->kind > 2 || pv->index < 0 || pv->index >= n) {
            fprintf(stderr, "point '%s' has an invalid value (kind %d, index %d)\n", point,
                    pv->kind, pv->index);
            free(buf);
            return -1;
        }
        dst[pv->index] = pv->value;
    }

    int converged = 0;
    for (int it = 0; it < 100 && !converged; it++) {
        if (m->f(x, xd, u, p, fval) != 0 || !all_finite(fval, nx)) {
            fprintf(stderr, "f failed or returned a non-finite value at the point '%s'\n", point);
            free(buf);
            return -1;
        }
        double change = 0, size = 0;
        for (int i = 0; i < nx; i++) {
            change = fmax(change, fabs(fval[i] - xd[i]));
            size = fmax(size, fabs(fval[i]));
        }
        memcpy(xd, fval, (size_t)nx * sizeof *xd);
        converged = change <= 1e-14 * (1 + size);
    }
    if (!converged) {
        fprintf(stderr, "xd = f(x, xd, u, p) did not converge at the point '%s'\n", point);
        free(buf);
        return -1;
    }
    if (m->jac(x, xd, u, p, fx, fxd, fu) != 0 || !all_finite(fx, nx * nx) ||
        !all_finite(fxd, nx * nx) || !all_finite(fu, nx * nu)) {
        fprintf(stderr, "jac failed or returned a non-finite value at the point '%s'\n", point);
        free(buf);
        return -1;
    }
    *out = (rc_point_jacobian){.model = m, .nx = nx, .nu = nu, .np = np, .x = x, .xd = xd,
                               .u = u, .p = p, .fx = fx, .fxd = fxd, .fu = fu, .buffer = buf};
    return 0;
}

/* The state whose equation a name's leading letter denotes (X -> u ... N -> r, else itself). */
static int equation_state(const aerolin_model *m, const char *eq)
{
    static const char *const letters[][2] = {{"X", "u"}, {"Y", "v"}, {"Z", "w"},
                                             {"L", "p"}, {"M", "q"}, {"N", "r"}};
    for (size_t k = 0; k < sizeof letters / sizeof letters[0]; k++)
        if (strcmp(eq, letters[k][0]) == 0)
            return rc_find_index(m->state_names, m->nx, letters[k][1]);
    return rc_find_index(m->state_names, m->nx, eq);
}

/* Where a named derivative lives by the naming rule of docs/model-format.md. */
static int locate_by_rule(const aerolin_model *m, const char *name, int *block, int *row,
                          int *col)
{
    char buf[64];
    if (strlen(name) >= sizeof buf)
        return -1;
    strcpy(buf, name);
    char *sep = strchr(buf, '_');
    if (!sep)
        return -1;
    *sep = '\0';
    const char *var = sep + 1;
    *row = equation_state(m, buf);
    if (*row < 0)
        return -1;
    size_t len = strlen(var);
    if ((*col = rc_find_index(m->state_names, m->nx, var)) >= 0) {
        *block = AEROLIN_BLOCK_FX;
        return 0;
    }
    if ((*col = rc_find_index(m->input_names, m->nu, var)) >= 0) {
        *block = AEROLIN_BLOCK_FU;
        return 0;
    }
    if (len > 3 && strcmp(var + len - 3, "dot") == 0) {
        char state[64];
        memcpy(state, var, len - 3);
        state[len - 3] = '\0';
        if ((*col = rc_find_index(m->state_names, m->nx, state)) >= 0) {
            *block = AEROLIN_BLOCK_FXD;
            return 0;
        }
    }
    return -1;
}

static double entry(const rc_point_jacobian *j, int block, int row, int col)
{
    const double *mat = block == AEROLIN_BLOCK_FX    ? j->fx
                        : block == AEROLIN_BLOCK_FXD ? j->fxd
                                                     : j->fu;
    return mat[row + col * j->nx];
}

int rc_named_derivative(const rc_point_jacobian *j, const char *name, int allow_unlisted,
                        double *value, int *listed)
{
    const aerolin_model *m = j->model;
    for (int k = 0; k < m->nderiv; k++) {
        const aerolin_derivative *d = &m->derivatives[k];
        if (strcmp(d->name, name) != 0)
            continue;
        int ncols = d->block == AEROLIN_BLOCK_FU ? m->nu : m->nx;
        if (d->block < AEROLIN_BLOCK_FX || d->block > AEROLIN_BLOCK_FU || d->row < 0 ||
            d->row >= m->nx || d->col < 0 || d->col >= ncols) {
            fprintf(stderr, "descriptor entry %s has an invalid block/row/col (%d, %d, %d)\n",
                    name, d->block, d->row, d->col);
            return -1;
        }
        *value = entry(j, d->block, d->row, d->col);
        *listed = 1;
        return 0;
    }
    *listed = 0;
    int block, row, col;
    if (!allow_unlisted || locate_by_rule(m, name, &block, &row, &col) != 0)
        return -1;
    *value = entry(j, block, row, col);
    return 0;
}
