/* emit.c - aero_emit: DAG -> five C evaluators, tables and banner, filled into templates and written reproducibly.
 *
 * Output is a function of the model text, the templates and the options only:
 * no dates, no absolute paths, nothing that depends on memory addresses. A
 * file is written to a temporary in the output directory and renamed over
 * the old one, and left untouched (same mtime) when its content would not
 * change. Either every changed file is replaced or none: temporaries are
 * written first and removed on any error.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <nettle/sha2.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>
#include "back/back.h"

/* ---- units ---------------------------------------------------------------- */

#define UNIT_MAX 24

typedef struct unit_map {
    char name[UNIT_MAX][32];
    int power[UNIT_MAX];
    int n;
} unit_map;

static int um_add(unit_map *u, const char *name, size_t len, int power)
{
    if (len >= sizeof u->name[0]) return -1;
    for (int i = 0; i < u->n; i++)
        if (strlen(u->name[i]) == len && !strncmp(u->name[i], name, len)) {
            u->power[i] += power;
            return 0;
        }
    if (u->n == UNIT_MAX) return -1;
    memcpy(u->name[u->n], name, len);
    u->name[u->n][len] = '\0';
    u->power[u->n++] = power;
    return 0;
}

typedef struct uparse {
    const char *s;
    size_t pos;
} uparse;

static void up_blank(uparse *p)
{
    while (p->s[p->pos] == ' ' || p->s[p->pos] == '\t') p->pos++;
}

static int up_is_name(char c, int first)
{
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' ||
           (!first && c >= '0' && c <= '9');
}

/* [^ int] where int is [+-]digits or (int); *e = 1 without one. */
static int up_exponent(uparse *p, int *e)
{
    *e = 1;
    size_t start = p->pos;
    up_blank(p);
    if (p->s[p->pos] != '^') {
        p->pos = start; /* the blanks may separate factors ("N m") */
        return 0;
    }
    p->pos++;
    up_blank(p);
    int paren = p->s[p->pos] == '(';
    if (paren) p->pos++;
    int sign = 1;
    if (p->s[p->pos] == '-' || p->s[p->pos] == '+') sign = p->s[p->pos++] == '-' ? -1 : 1;
    if (p->s[p->pos] < '0' || p->s[p->pos] > '9') return -1;
    long v = 0;
    while (p->s[p->pos] >= '0' && p->s[p->pos] <= '9') {
        v = v * 10 + (p->s[p->pos++] - '0');
        if (v > 99) return -1;
    }
    if (paren) {
        up_blank(p);
        if (p->s[p->pos++] != ')') return -1;
    }
    *e = (int)(sign * v);
    return 0;
}

static int up_product(uparse *p, unit_map *u, int sign, int depth);

static int up_term(uparse *p, unit_map *u, int sign, int depth)
{
    up_blank(p);
    char c = p->s[p->pos];
    int e;
    if (c == '(') {
        if (depth > 8) return -1;
        unit_map inner;
        memset(&inner, 0, sizeof inner);
        p->pos++;
        if (up_product(p, &inner, 1, depth + 1) < 0) return -1;
        up_blank(p);
        if (p->s[p->pos++] != ')') return -1;
        if (up_exponent(p, &e) < 0) return -1;
        for (int i = 0; i < inner.n; i++)
            if (um_add(u, inner.name[i], strlen(inner.name[i]), sign * e * inner.power[i]) < 0)
                return -1;
        return 0;
    }
    if (c == '1' && !(p->s[p->pos + 1] >= '0' && p->s[p->pos + 1] <= '9')) {
        p->pos++; /* "1" as in 1/s */
        return up_exponent(p, &e);
    }
    if (!up_is_name(c, 1)) return -1;
    size_t start = p->pos;
    while (up_is_name(p->s[p->pos], 0)) p->pos++;
    size_t len = p->pos - start;
    if (up_exponent(p, &e) < 0) return -1;
    return um_add(u, p->s + start, len, sign * e);
}

/* term { ('*' | '/' | blank) term }; '/' divides by the next term only. */
static int up_product(uparse *p, unit_map *u, int sign, int depth)
{
    if (up_term(p, u, sign, depth) < 0) return -1;
    for (;;) {
        size_t before = p->pos;
        up_blank(p);
        char c = p->s[p->pos];
        if (c == '*' || c == '/') {
            p->pos++;
            if (up_term(p, u, c == '/' ? -sign : sign, depth) < 0) return -1;
        } else if (p->pos > before && (up_is_name(c, 1) || c == '(')) {
            if (up_term(p, u, sign, depth) < 0) return -1; /* "N m" */
        } else {
            return 0;
        }
    }
}

static int parse_unit(const char *s, unit_map *u, int sign)
{
    uparse p = {s, 0};
    if (up_product(&p, u, sign, 0) < 0) return -1;
    up_blank(&p);
    return p.s[p.pos] ? -1 : 0;
}

/* Alphabetical, with s last (ft/s, ft^2*slug, rad/(ft*s)). */
static int unit_before(const char *a, const char *b)
{
    int as = !strcmp(a, "s"), bs = !strcmp(b, "s");
    if (as != bs) return bs;
    return strcmp(a, b) < 0;
}

static void unit_put(char *out, size_t outsz, size_t *len, const char *s)
{
    size_t n = strlen(s);
    if (*len + n < outsz) {
        memcpy(out + *len, s, n + 1);
        *len += n;
    }
}

int aero_unit_ratio(char *out, size_t outsz, const char *num, const char *den,
                    int time_power)
{
    unit_map u;
    memset(&u, 0, sizeof u);
    if (outsz) out[0] = '\0';
    if (!num || !den || !*num || !*den) return -1;
    if (parse_unit(num, &u, 1) < 0 || parse_unit(den, &u, -1) < 0) return -1;
    if (time_power && um_add(&u, "s", 1, time_power) < 0) return -1;
    int order[UNIT_MAX], n = 0;
    for (int i = 0; i < u.n; i++) {
        if (!u.power[i]) continue;
        int j = n++;
        while (j > 0 && unit_before(u.name[i], u.name[order[j - 1]])) {
            order[j] = order[j - 1];
            j--;
        }
        order[j] = i;
    }
    size_t len = 0;
    char piece[48];
    int nnum = 0, nden = 0;
    for (int k = 0; k < n; k++) {
        if (u.power[order[k]] > 0)
            nnum++;
        else
            nden++;
    }
    if (!nnum) unit_put(out, outsz, &len, "1");
    for (int pass = 0; pass < 2; pass++) {
        int first = 1;
        if (pass == 1 && nden) unit_put(out, outsz, &len, nden > 1 ? "/(" : "/");
        for (int k = 0; k < n; k++) {
            int pw = u.power[order[k]];
            if ((pass == 0) != (pw > 0)) continue;
            if (pw < 0) pw = -pw;
            if (!first) unit_put(out, outsz, &len, "*");
            first = 0;
            if (pw == 1)
                snprintf(piece, sizeof piece, "%s", u.name[order[k]]);
            else
                snprintf(piece, sizeof piece, "%s^%d", u.name[order[k]], pw);
            unit_put(out, outsz, &len, piece);
        }
        if (pass == 1 && nden > 1) unit_put(out, outsz, &len, ")");
    }
    return 0;
}

/* ---- helpers --------------------------------------------------------------- */

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec / 1e6;
}

static int read_whole(const char *path, char **data, size_t *len)
{
    FILE *f = fopen(path, "rb");
    *data = NULL;
    *len = 0;
    if (!f) return -1;
    aero_buf b = {0};
    char chunk[65536];
    size_t n;
    while ((n = fread(chunk, 1, sizeof chunk, f)) > 0) aero_buf_putn(&b, chunk, n);
    int bad = ferror(f) || b.failed;
    fclose(f);
    if (bad) {
        aero_buf_free(&b);
        return -1;
    }
    if (!b.s) aero_buf_putn(&b, "", 0);
    if (b.failed) return -1;
    *data = b.s;
    *len = b.len;
    return 0;
}

/* A path as it may appear in generated files: relative paths as given, an
 * absolute one by its last component (generated files name no absolute path). */
static const char *shown_path(const char *p)
{
    if (p[0] != '/') return p;
    const char *s = strrchr(p, '/');
    return s[1] ? s + 1 : p;
}

/* A word for the regenerate command, quoted for a POSIX shell if needed. */
static void shell_word(aero_buf *b, const char *s)
{
    int plain = *s != '\0';
    for (const char *p = s; *p; p++)
        if (!strchr("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_./-+=", *p))
            plain = 0;
    if (plain) {
        aero_buf_puts(b, s);
        return;
    }
    aero_buf_putn(b, "'", 1);
    for (const char *p = s; *p; p++) {
        if (*p == '\'')
            aero_buf_puts(b, "'\\''");
        else
            aero_buf_putn(b, p, 1);
    }
    aero_buf_putn(b, "'", 1);
}

static int is_zero_node(const aero_dag *g, int n)
{
    return g->nodes[n].kind == AN_NUM && g->nodes[n].v == 0.0;
}

/* ---- the emitter ---------------------------------------------------------- */

enum { BLK_F, BLK_FX, BLK_FXD, BLK_FU, BLK_Y, BLK_YX, BLK_YXD, BLK_YU, NBLK };
static const char *const blk_array[NBLK] = {"f", "fx", "fxd", "fu", "y", "yx", "yxd", "yu"};

typedef struct fn_stats {
    const char *name;
    double before, after;
    int temps, stmts;
} fn_stats;

typedef struct emitter {
    aero_model *m;
    const aero_gen_options *opt;
    aero_diag *d;
    aero_dag *g;
    aero_dag_model dm;
    aero_loc loc;          /* the model file, for messages without a line */
    char *NAME;            /* upper-case prefix */
    int blk_len[NBLK];
    int *blk_node[NBLK];   /* node of each element (unperturbed) */
    int *jac_node[3];      /* fx, fxd, fu as the jac and eval functions see them */
    char **comment[NBLK];  /* comment of each element */
    fn_stats stats[5];
    /* Tables (per aero_model.tables index): the C name of the lookup, whether
     * some evaluator calls the value-only / the gradient lookup, and its index
     * in the generated table list (-1: not emitted). */
    char **tab_fn;
    char *tab_value, *tab_grad;
    int *tab_index;
    aero_lowered eval_lowered; /* NAME_eval's statements: the lookups in order */
} emitter;

static void oom(emitter *E)
{
    aero_error(E->d, E->loc, "out of memory");
}

/* Comments: der(u); X_u (aero_derivative_name); V; V_u, V_wdot, V_de. */
static int make_comments(emitter *E)
{
    aero_model *m = E->m;
    int nx = m->nx;
    for (int b = 0; b < NBLK; b++) {
        E->comment[b] = calloc((size_t)(E->blk_len[b] ? E->blk_len[b] : 1), sizeof(char *));
        if (!E->comment[b]) return -1;
        for (int k = 0; k < E->blk_len[b]; k++) {
            char *c = NULL;
            int rows = b < BLK_Y ? nx : m->ny;
            int row = rows ? k % rows : 0, col = rows ? k / rows : 0;
            aero_buf t = {0};
            switch (b) {
            case BLK_F:
                aero_buf_printf(&t, "der(%s)", m->states[k].name);
                c = t.s;
                break;
            case BLK_FX:
                c = aero_derivative_name(m, row, AERO_ROLE_STATE, col);
                break;
            case BLK_FXD:
                c = aero_derivative_name(m, row, AERO_ROLE_XDOT, col);
                break;
            case BLK_FU:
                c = aero_derivative_name(m, row, AERO_ROLE_INPUT, col);
                break;
            case BLK_Y:
                aero_buf_puts(&t, m->defs[m->outputs[k]].var.name);
                c = t.s;
                break;
            default:
                aero_buf_printf(&t, "%s_%s%s", m->defs[m->outputs[row]].var.name,
                                b == BLK_YU ? m->inputs[col].name : m->states[col].name,
                                b == BLK_YXD ? "dot" : "");
                c = t.s;
                break;
            }
            if (!c || t.failed) {
                free(c);
                return -1;
            }
            E->comment[b][k] = c;
        }
    }
    return 0;
}

/* --perturb NAME: jac and eval see fx/fxd/fu entry NAME as
 * v + amount*(|v| + 1); f, out and out_jac do not. */
static int apply_perturbation(emitter *E)
{
    for (int j = 0; j < 3; j++) {
        int b = BLK_FX + j;
        E->jac_node[j] = malloc((size_t)(E->blk_len[b] ? E->blk_len[b] : 1) * sizeof(int));
        if (!E->jac_node[j]) return -1;
        if (E->blk_len[b])
            memcpy(E->jac_node[j], E->blk_node[b], (size_t)E->blk_len[b] * sizeof(int));
    }
    const char *name = E->opt->perturb;
    if (!name) return 0;
    int found_b = -1, found_k = -1, matches = 0;
    for (int b = BLK_FX; b <= BLK_FU; b++)
        for (int k = 0; k < E->blk_len[b]; k++)
            if (!strcmp(E->comment[b][k], name)) {
                matches++;
                found_b = b;
                found_k = k;
            }
    if (matches != 1) {
        if (matches)
            aero_error(E->d, E->loc, "--perturb: %d Jacobian entries are named '%s'", matches,
                       name);
        else
            aero_error(E->d, E->loc, "--perturb: no Jacobian entry is named '%s'", name);
        return -2;
    }
    if (!isfinite(E->opt->perturb_amount)) {
        aero_error(E->d, E->loc, "--perturb: the amount is not a finite number");
        return -2;
    }
    aero_dag *g = E->g;
    int v = E->blk_node[found_b][found_k];
    int one = aero_dag_rational(g, 1, 1);
    int amount = aero_dag_number(g, E->opt->perturb_amount);
    int absv = aero_dag_call(g, AF_FABS, 1, &v);
    int scaled = aero_dag_mul2(g, amount, aero_dag_add2(g, absv, one));
    int r = aero_dag_add2(g, v, scaled);
    if (r < 0) {
        aero_error(E->d, E->loc, "--perturb: %s", g->err);
        return -2;
    }
    E->jac_node[found_b - BLK_FX][found_k] = r;
    return 0;
}

static const char *const in_params[4] = {"x", "xd", "u", "p"};
static const int in_kind[4] = {AN_X, AN_XD, AN_U, AN_P};

/* ---- gridded tables ----------------------------------------------------------
 * The generated file holds, for the tables its lookups use: the breakpoint sets
 * and values as static const arrays, the model's table list (the descriptor's
 * `tables`), one interpolation routine shared by every table, and per table a
 * value-only lookup NAME_lookup__T(args) and/or a lookup that fills value and
 * partials, NAME_lookup__T__grad(args, out), each only if some evaluator calls
 * it. A lookup computes every partial in one pass (lower.c makes it one
 * statement per lookup point and evaluator). The routine is the one shim.cpp
 * evaluates numerically (keep the two in step). */

/* The interpolation routine, with '@' standing for the model name. */
static const char *const interp_code[] = {
    "/* Three-point (parabolic) slope at node j of one dimension (n >= 3): weights\n"
    " * c[0..2] of the values at nodes start..start+2; returns start. */\n"
    "static int @_interp_slope(const double *bp, int n, int j, double *c)\n"
    "{\n"
    "    double h0, h1;\n"
    "    if (j == 0) {\n"
    "        h0 = bp[1] - bp[0];\n"
    "        h1 = bp[2] - bp[1];\n"
    "        c[0] = -(2.0 * h0 + h1) / (h0 * (h0 + h1));\n"
    "        c[1] = (h0 + h1) / (h0 * h1);\n"
    "        c[2] = -h0 / (h1 * (h0 + h1));\n"
    "        return 0;\n"
    "    }\n"
    "    if (j == n - 1) {\n"
    "        h0 = bp[n - 2] - bp[n - 3];\n"
    "        h1 = bp[n - 1] - bp[n - 2];\n"
    "        c[0] = h1 / (h0 * (h0 + h1));\n"
    "        c[1] = -(h0 + h1) / (h0 * h1);\n"
    "        c[2] = (2.0 * h1 + h0) / (h1 * (h0 + h1));\n"
    "        return n - 3;\n"
    "    }\n"
    "    h0 = bp[j] - bp[j - 1];\n"
    "    h1 = bp[j + 1] - bp[j];\n"
    "    c[0] = -h1 / (h0 * (h0 + h1));\n"
    "    c[1] = (h1 - h0) / (h0 * h1);\n"
    "    c[2] = h0 / (h1 * (h0 + h1));\n"
    "    return j - 1;\n"
    "}\n"
    "\n",
    "/* Weights w[0..*cnt) of the nodes start.. of one dimension at x, and their\n"
    " * derivatives dw with respect to x; returns start. Clamped, x is limited to\n"
    " * the breakpoints and dw is 0 outside them. At a breakpoint the cell to its\n"
    " * right is used (the last cell at the upper end). Cubic: Hermite on the cell\n"
    " * with three-point slopes at its nodes (C1), extrapolated linearly with the\n"
    " * end slope. */\n"
    "static int @_interp_weights(const double *bp, int n, int linear_extrap, int cubic,\n"
    "    double x, double *w, double *dw, int *cnt)\n"
    "{\n"
    "    double scale = 1.0, h, t, c[3];\n"
    "    int lo = 0, hi = n - 1, i, k, a, start, last;\n"
    "    if (!linear_extrap) {\n"
    "        if (x < bp[0]) {\n"
    "            x = bp[0];\n"
    "            scale = 0.0;\n"
    "        } else if (x > bp[n - 1]) {\n"
    "            x = bp[n - 1];\n"
    "            scale = 0.0;\n"
    "        }\n"
    "    }\n"
    "    while (hi - lo > 1) {\n"
    "        int mid = (lo + hi) / 2;\n"
    "        if (x >= bp[mid])\n"
    "            lo = mid;\n"
    "        else\n"
    "            hi = mid;\n"
    "    }\n"
    "    i = lo;\n"
    "    h = bp[i + 1] - bp[i];\n"
    "    t = (x - bp[i]) / h;\n"
    "    for (k = 0; k < 4; k++)\n"
    "        w[k] = dw[k] = 0.0;\n"
    "    if (!cubic || n == 2) {\n"
    "        w[0] = 1.0 - t;\n"
    "        w[1] = t;\n"
    "        dw[0] = -scale / h;\n"
    "        dw[1] = scale / h;\n"
    "        *cnt = 2;\n"
    "        return i;\n"
    "    }\n"
    "    if (linear_extrap && (x < bp[0] || x > bp[n - 1])) {\n"
    "        int end = x < bp[0] ? 0 : n - 1;\n"
    "        double dx = x - bp[end];\n"
    "        start = @_interp_slope(bp, n, end, c);\n"
    "        for (k = 0; k < 3; k++) {\n"
    "            w[k] = dx * c[k];\n"
    "            dw[k] = c[k];\n"
    "        }\n"
    "        w[end - start] += 1.0;\n"
    "        *cnt = 3;\n"
    "        return start;\n"
    "    }\n"
    "    start = i >= 1 ? i - 1 : 0;\n"
    "    last = i + 2 <= n - 1 ? i + 2 : n - 1;\n"
    "    {\n"
    "        double t2 = t * t, t3 = t2 * t;\n"
    "        double h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + t, h01 = -2 * t3 + 3 * t2,\n"
    "               h11 = t3 - t2;\n"
    "        double d00 = 6 * t2 - 6 * t, d10 = 3 * t2 - 4 * t + 1, d01 = -6 * t2 + 6 * t,\n"
    "               d11 = 3 * t2 - 2 * t;\n"
    "        w[i - start] += h00;\n"
    "        dw[i - start] += d00 / h;\n"
    "        w[i + 1 - start] += h01;\n"
    "        dw[i + 1 - start] += d01 / h;\n"
    "        a = @_interp_slope(bp, n, i, c);\n"
    "        for (k = 0; k < 3; k++) {\n"
    "            w[a + k - start] += h * h10 * c[k];\n"
    "            dw[a + k - start] += d10 * c[k];\n"
    "        }\n"
    "        a = @_interp_slope(bp, n, i + 1, c);\n"
    "        for (k = 0; k < 3; k++) {\n"
    "            w[a + k - start] += h * h11 * c[k];\n"
    "            dw[a + k - start] += d11 * c[k];\n"
    "        }\n"
    "    }\n"
    "    for (k = 0; k < 4; k++)\n"
    "        dw[k] *= scale;\n"
    "    *cnt = last - start + 1;\n"
    "    return start;\n"
    "}\n"
    "\n",
    "/* Table t at x[t->ndims]: out[0] the value and, when grad, out[1 + k] the\n"
    " * partial with respect to x[k]; a sum over the cell's corners (4 per\n"
    " * dimension when cubic). */\n"
    "static void @_interp(const aerolin_table_info *t, const double *x, double *out, int grad)\n"
    "{\n"
    "    double w[5][4], dw[5][4], g[5] = {0.0, 0.0, 0.0, 0.0, 0.0}, value = 0.0;\n"
    "    int start[5], cnt[5], idx[5] = {0, 0, 0, 0, 0}, d, e, nd = t->ndims;\n"
    "    for (d = 0; d < nd; d++)\n"
    "        start[d] = @_interp_weights(t->breakpoints[d], t->sizes[d],\n"
    "            t->extrapolation[d] == AEROLIN_EXTRAP_LINEAR,\n"
    "            t->interpolation == AEROLIN_INTERP_CUBIC, x[d], w[d], dw[d], &cnt[d]);\n"
    "    for (;;) {\n"
    "        long off = 0;\n"
    "        double prod = 1.0, v;\n"
    "        for (d = 0; d < nd; d++) {\n"
    "            off = off * t->sizes[d] + start[d] + idx[d];\n"
    "            prod *= w[d][idx[d]];\n"
    "        }\n"
    "        v = t->values[off];\n"
    "        value += prod * v;\n"
    "        if (grad)\n"
    "            for (d = 0; d < nd; d++) {\n"
    "                double q = dw[d][idx[d]] * v;\n"
    "                for (e = 0; e < nd; e++)\n"
    "                    if (e != d)\n"
    "                        q *= w[e][idx[e]];\n"
    "                g[d] += q;\n"
    "            }\n"
    "        for (d = nd - 1; d >= 0; d--) {\n"
    "            if (++idx[d] < cnt[d])\n"
    "                break;\n"
    "            idx[d] = 0;\n"
    "        }\n"
    "        if (d < 0)\n"
    "            break;\n"
    "    }\n"
    "    out[0] = value;\n"
    "    if (grad)\n"
    "        for (d = 0; d < nd; d++)\n"
    "            out[1 + d] = g[d];\n"
    "}\n",
    NULL};

static const char breakpoint_code[] =
    "/* Argument arg of table number table at v: the breakpoints it lies on where\n"
    " * the derivative jumps (inside a linear table, at a clamped end), within 1e-9\n"
    " * of the breakpoint range; appended to hits[n..max), the new count returned. */\n"
    "static int @_on_breakpoint(int table, int arg, double v, aerolin_breakpoint_hit *hits,\n"
    "    int max, int n)\n"
    "{\n"
    "    const aerolin_table_info *t = &@_tables[table];\n"
    "    const double *bp = t->breakpoints[arg];\n"
    "    int nb = t->sizes[arg], k;\n"
    "    double tol = 1e-9 * (bp[nb - 1] - bp[0]);\n"
    "    for (k = 0; k < nb; k++) {\n"
    "        int end = k == 0 || k == nb - 1;\n"
    "        if (end ? t->extrapolation[arg] != AEROLIN_EXTRAP_CLAMP\n"
    "                : t->interpolation != AEROLIN_INTERP_LINEAR)\n"
    "            continue;\n"
    "        if (fabs(v - bp[k]) <= tol) {\n"
    "            if (n < max) {\n"
    "                hits[n].table = table;\n"
    "                hits[n].arg = arg;\n"
    "                hits[n].index = k;\n"
    "                hits[n].value = bp[k];\n"
    "            }\n"
    "            n++;\n"
    "        }\n"
    "    }\n"
    "    return n;\n"
    "}\n";

/* text with '@' replaced by the model name. */
static void put_code(aero_buf *b, const char *text, const char *name)
{
    for (const char *p = text; *p; p++) {
        const char *at = strchr(p, '@');
        if (!at) {
            aero_buf_puts(b, p);
            return;
        }
        aero_buf_putn(b, p, (size_t)(at - p));
        aero_buf_puts(b, name);
        p = at;
    }
}

/* A list of doubles as an initializer, `per_line` to a line. */
static int put_doubles(emitter *E, aero_buf *b, const double *v, int n, int per_line,
                       const char *what)
{
    char lit[40];
    for (int k = 0; k < n; k++) {
        if (aero_format_double(lit, sizeof lit, v[k]) < 0) {
            aero_error(E->d, E->loc, "%s: a value is not a finite number", what);
            return -1;
        }
        if (k % per_line == 0) aero_buf_puts(b, k ? ",\n    " : "    ");
        else aero_buf_puts(b, ", ");
        aero_buf_puts(b, lit);
    }
    aero_buf_putn(b, "\n", 1);
    return 0;
}

/* A dimension of table k whose derivative can jump at a breakpoint. */
static int dim_can_jump(const aero_model *m, int k, int d)
{
    const aero_table *tb = &m->tables[k];
    return tb->extrap[d] == AERO_EXTRAP_CLAMP ||
           (tb->interp == AERO_INTERP_LINEAR && m->bpsets[tb->bp[d]].n > 2);
}

/* Records which lookup variants function body L calls. */
static void note_lookups(emitter *E, const aero_lowered *L)
{
    for (int v = 0; v < E->g->n; v++) {
        const aero_node *nd = &E->g->nodes[v];
        if (nd->kind != AN_LOOKUP || L->temp_of[v] < 0 || nd->leaf < 0 || nd->leaf >= E->m->ntable)
            continue;
        if (L->lookup_grad[v])
            E->tab_grad[nd->leaf] = 1;
        else
            E->tab_value[nd->leaf] = 1;
    }
}

/* The breakpoint check: every argument of every lookup (those the evaluators
 * compute, in eval's order) that can lie on a jump. */
static int breakpoint_body(emitter *E, aero_buf *body, int *nchecks)
{
    aero_model *m = E->m;
    aero_lowered *ev = &E->eval_lowered;
    int nout = 0;
    *nchecks = 0;
    for (int i = 0; i < ev->nstmt; i++) {
        const aero_stmt *s = &ev->stmt[i];
        if (s->kind != AERO_STMT_TEMP || E->g->nodes[s->node].kind != AN_LOOKUP) continue;
        const aero_node *nd = &E->g->nodes[s->node];
        for (int d = 0; d < nd->nkids; d++) nout += dim_can_jump(m, nd->leaf, d);
    }
    if (!nout) return 0;
    aero_output *outs = malloc((size_t)nout * sizeof *outs);
    aero_buf checks = {0};
    if (!outs) return -1;
    int o = 0;
    for (int i = 0; i < ev->nstmt; i++) {
        const aero_stmt *s = &ev->stmt[i];
        if (s->kind != AERO_STMT_TEMP || E->g->nodes[s->node].kind != AN_LOOKUP) continue;
        const aero_node *nd = &E->g->nodes[s->node];
        const int *k = aero_kids(E->g, s->node);
        for (int d = 0; d < nd->nkids; d++) {
            if (!dim_can_jump(m, nd->leaf, d)) continue;
            outs[o].array = "a";
            outs[o].index = o;
            outs[o].node = k[d];
            outs[o].comment = NULL;
            aero_buf_printf(&checks, "    n = %s_on_breakpoint(%d, %d, a[%d], hits, max, n);\n",
                            m->name, E->tab_index[nd->leaf], d, o);
            o++;
        }
    }
    aero_lowered L;
    if (aero_lower(E->g, outs, nout, &L) < 0) {
        free(outs);
        aero_buf_free(&checks);
        return -1;
    }
    note_lookups(E, &L);
    aero_buf_printf(body, "    double a[%d];\n    int n = 0;\n", nout);
    for (int i = 0; i < 4; i++)
        if (!L.uses_leaf[in_kind[i]]) aero_buf_printf(body, "    (void)%s;\n", in_params[i]);
    char err[256];
    int rc = aero_print_body(body, E->g, &L, outs, E->dm.label, err, sizeof err);
    if (rc < 0) aero_error(E->d, E->loc, "cannot print %s_breakpoint_hits: %s", m->name, err);
    if (checks.s) aero_buf_puts(body, checks.s);
    if (checks.failed) body->failed = 1;
    aero_lowered_free(&L);
    aero_buf_free(&checks);
    free(outs);
    *nchecks = nout;
    return rc < 0 ? -2 : 0;
}

/* The lookups block, the descriptor's table fields and the header's macro. */
static int make_lookups(emitter *E, aero_buf *b, aero_buf *desc, aero_buf *hmacros)
{
    aero_model *m = E->m;
    const char *nm = m->name;
    int used = 0;
    for (int k = 0; k < m->ntable; k++) {
        E->tab_index[k] = -1;
        if (E->tab_value[k] || E->tab_grad[k]) E->tab_index[k] = used++;
    }
    if (!used) return 0;
    aero_buf hits = {0};
    int nchecks = 0, rc = breakpoint_body(E, &hits, &nchecks);
    if (rc < 0) {
        aero_buf_free(&hits);
        return rc;
    }

    aero_buf_puts(b, "\n/* ---- gridded tables ----\n"
                     " * Breakpoints and values as given (values row-major: the last breakpoint\n"
                     " * set varies fastest), the table list of the descriptor, and the lookups.\n"
                     " * At a breakpoint a lookup uses the cell to its right (the last cell at the\n"
                     " * upper end) for its partials; outside a clamped range they are 0. */\n\n");
    /* Breakpoint sets, each once, in file order. */
    for (int s = 0; s < m->nbpset; s++) {
        int needed = 0;
        for (int k = 0; k < m->ntable && !needed; k++)
            for (int d = 0; E->tab_index[k] >= 0 && d < m->tables[k].ndims; d++)
                needed |= m->tables[k].bp[d] == s;
        if (!needed) continue;
        const aero_bpset *bs = &m->bpsets[s];
        aero_buf_printf(b, "static const double %s_bp__%s[%d] = { /* ", nm, bs->name, bs->n);
        aero_buf_comment_text(b, bs->name);
        if (bs->unit[0]) {
            aero_buf_puts(b, " [");
            aero_buf_comment_text(b, bs->unit);
            aero_buf_puts(b, "]");
        }
        aero_buf_puts(b, " */\n");
        if (put_doubles(E, b, bs->v, bs->n, 8, bs->name) < 0) rc = -2;
        aero_buf_puts(b, "};\n\n");
    }
    for (int k = 0; k < m->ntable; k++) {
        if (E->tab_index[k] < 0) continue;
        const aero_table *tb = &m->tables[k];
        const char *tn = tb->name;
        int nd = tb->ndims;
        aero_buf_printf(b, "static const int %s_sizes__%s[%d] = {", nm, tn, nd);
        for (int d = 0; d < nd; d++)
            aero_buf_printf(b, "%s%d", d ? ", " : "", m->bpsets[tb->bp[d]].n);
        aero_buf_printf(b, "};\nstatic const char *const %s_bpnames__%s[%d] = {", nm, tn, nd);
        for (int d = 0; d < nd; d++) {
            if (d) aero_buf_puts(b, ", ");
            aero_buf_c_string(b, m->bpsets[tb->bp[d]].name);
        }
        aero_buf_printf(b, "};\nstatic const double *const %s_bps__%s[%d] = {", nm, tn, nd);
        for (int d = 0; d < nd; d++)
            aero_buf_printf(b, "%s%s_bp__%s", d ? ", " : "", nm, m->bpsets[tb->bp[d]].name);
        aero_buf_printf(b, "};\nstatic const int %s_extrap__%s[%d] = {", nm, tn, nd);
        for (int d = 0; d < nd; d++)
            aero_buf_printf(b, "%s%s", d ? ", " : "",
                            tb->extrap[d] == AERO_EXTRAP_LINEAR ? "AEROLIN_EXTRAP_LINEAR"
                                                                : "AEROLIN_EXTRAP_CLAMP");
        aero_buf_printf(b, "};\nstatic const double %s_values__%s[%d] = {\n", nm, tn, tb->nvalues);
        int row = m->bpsets[tb->bp[nd - 1]].n;
        if (put_doubles(E, b, tb->values, tb->nvalues, row <= 10 ? row : 8, tn) < 0) rc = -2;
        aero_buf_puts(b, "};\n\n");
    }
    aero_buf_printf(b, "static const aerolin_table_info %s_tables[%d] = {\n", nm, used);
    for (int k = 0; k < m->ntable; k++) {
        if (E->tab_index[k] < 0) continue;
        const aero_table *tb = &m->tables[k];
        const char *tn = tb->name;
        aero_buf_puts(b, "    {");
        aero_buf_c_string(b, tn);
        aero_buf_printf(b, ", %d, %s_sizes__%s, %s_bpnames__%s, %s_bps__%s, %s_values__%s,\n"
                           "        %s_extrap__%s, %s},\n",
                        tb->ndims, nm, tn, nm, tn, nm, tn, nm, tn, nm, tn,
                        tb->interp == AERO_INTERP_CUBIC ? "AEROLIN_INTERP_CUBIC"
                                                        : "AEROLIN_INTERP_LINEAR");
    }
    aero_buf_puts(b, "};\n\n");
    for (int k = 0; interp_code[k]; k++) put_code(b, interp_code[k], nm);
    for (int k = 0; k < m->ntable; k++) {
        if (E->tab_index[k] < 0) continue;
        const aero_table *tb = &m->tables[k];
        int nd = tb->ndims, ti = E->tab_index[k];
        for (int grad = 0; grad < 2; grad++) {
            if (!(grad ? E->tab_grad[k] : E->tab_value[k])) continue;
            aero_buf_puts(b, "\n/* ");
            aero_buf_comment_text(b, tb->name);
            aero_buf_puts(b, grad ? ": out[0] the value, out[1 + k] the partial with respect to "
                                    "argument k */\n"
                                  : ": the value */\n");
            aero_buf_printf(b, "static %s %s_lookup__%s%s(", grad ? "void" : "double", nm,
                            tb->name, grad ? "__grad" : "");
            for (int d = 0; d < nd; d++) aero_buf_printf(b, "%sdouble x%d", d ? ", " : "", d);
            aero_buf_printf(b, "%s)\n{\n    const double x[%d] = {", grad ? ", double *out" : "",
                            nd);
            for (int d = 0; d < nd; d++) aero_buf_printf(b, "%sx%d", d ? ", " : "", d);
            aero_buf_puts(b, "};\n");
            if (grad) {
                aero_buf_printf(b, "    %s_interp(&%s_tables[%d], x, out, 1);\n}\n", nm, nm, ti);
            } else {
                aero_buf_printf(b, "    double out[1];\n    %s_interp(&%s_tables[%d], x, out, 0);\n"
                                   "    return out[0];\n}\n", nm, nm, ti);
            }
        }
    }
    if (nchecks) {
        aero_buf_putn(b, "\n", 1);
        put_code(b, breakpoint_code, nm);
        aero_buf_printf(b, "\n/* The lookup arguments at (x, xd, u, p) that lie on a breakpoint "
                           "where the\n * derivative jumps (the descriptor's breakpoint_hits). */\n"
                           "static int %s_breakpoint_hits(const double *x, const double *xd, "
                           "const double *u,\n    const double *p, aerolin_breakpoint_hit *hits, "
                           "int max)\n{\n", nm);
        if (hits.s) aero_buf_puts(b, hits.s);
        aero_buf_puts(b, "    return n;\n}\n");
    }
    if (hits.failed) b->failed = 1;
    aero_buf_free(&hits);
    aero_buf_printf(desc, "    .ntables = %s_NTABLES,\n    .tables = %s_tables,\n", E->NAME, nm);
    if (nchecks)
        aero_buf_printf(desc, "    .breakpoint_hits = %s_breakpoint_hits,\n", nm);
    else
        aero_buf_puts(desc, "    .breakpoint_hits = NULL,\n");
    aero_buf_printf(hmacros, "/* gridded tables in %s_model.tables */\n#define %s_NTABLES %d\n", nm,
                    E->NAME, used);
    return rc;
}


/* Lowers and prints one evaluator's body. */
static int function_body(emitter *E, int fi, const char *fname, const int *blocks, int nblocks,
                         aero_buf *body)
{
    int nout = 0;
    for (int i = 0; i < nblocks; i++) nout += E->blk_len[blocks[i]];
    aero_output *outs = malloc((size_t)(nout ? nout : 1) * sizeof *outs);
    if (!outs) return -1;
    int o = 0, perturbable = strcmp(fname, "f") != 0;
    for (int i = 0; i < nblocks; i++) {
        int b = blocks[i];
        for (int k = 0; k < E->blk_len[b]; k++, o++) {
            outs[o].array = blk_array[b];
            outs[o].index = k;
            outs[o].node = perturbable && b >= BLK_FX && b <= BLK_FU
                               ? E->jac_node[b - BLK_FX][k]
                               : E->blk_node[b][k];
            outs[o].comment = is_zero_node(E->g, outs[o].node) ? NULL : E->comment[b][k];
        }
    }
    aero_lowered L;
    if (aero_lower(E->g, outs, nout, &L) < 0) {
        free(outs);
        return -1;
    }
    for (int i = 0; i < 4; i++)
        if (!L.uses_leaf[in_kind[i]]) aero_buf_printf(body, "    (void)%s;\n", in_params[i]);
    for (int i = 0; i < nblocks; i++)
        if (!E->blk_len[blocks[i]]) aero_buf_printf(body, "    (void)%s;\n", blk_array[blocks[i]]);
    char err[256];
    int rc = aero_print_body(body, E->g, &L, outs, E->dm.label, err, sizeof err);
    if (rc < 0) aero_error(E->d, E->loc, "cannot print %s_%s: %s", E->m->name, fname, err);
    E->stats[fi].name = fname;
    E->stats[fi].before = L.ops_before;
    E->stats[fi].after = L.ops_after;
    E->stats[fi].temps = L.ntemp;
    E->stats[fi].stmts = L.nstmt;
    note_lookups(E, &L);
    if (fi == 4) {
        aero_lowered_free(&E->eval_lowered);
        E->eval_lowered = L; /* kept: the breakpoint check follows its lookups */
    } else {
        aero_lowered_free(&L);
    }
    free(outs);
    return rc < 0 ? -2 : 0;
}

/* ---- tables ------------------------------------------------------------- */

static void string_table(aero_buf *b, const char *prefix, const char *what, int n,
                         const aero_var *vars, int units)
{
    if (!n) return;
    aero_buf_printf(b, "static const char *const %s_%s[%d] = {\n", prefix, what, n);
    for (int i = 0; i < n; i++) {
        aero_buf_puts(b, "    ");
        aero_buf_c_string(b, units ? vars[i].unit : vars[i].name);
        aero_buf_puts(b, ",\n");
    }
    aero_buf_puts(b, "};\n\n");
}

static int literal(emitter *E, char *out, size_t outsz, double v, const char *what)
{
    if (aero_format_double(out, outsz, v) < 0) {
        aero_error(E->d, E->loc, "%s is not a finite number", what);
        return -1;
    }
    return 0;
}

/* "count, NAME_trimK_what", or "0, NULL" for an empty list. */
static void trim_ref(char *out, size_t size, int count, const char *nm, int k, const char *what)
{
    if (count)
        snprintf(out, size, "%d, %s_trim%d_%s", count, nm, k, what);
    else
        snprintf(out, size, "0, NULL");
}

/* The named trim problems (ABI 3): per problem its conditions, values, free
 * variables and equations, then the list the descriptor points to. */
static int make_trims(emitter *E, aero_buf *b)
{
    aero_model *m = E->m;
    const char *nm = m->name;
    char lit[40];
    int errors = 0;
    static const char *const kind_enum[] = {"0 /* general */", "1 /* level */", "2 /* turn */",
                                            "3 /* pullup */"};
    for (int k = 0; k < m->ntrim; k++) {
        const aero_trim *tr = &m->trims[k];
        int ncond = 0, nval = 0, neq = 0;
        for (int j = 0; j < tr->nentry; j++) {
            ncond += tr->entries[j].what == AERO_TRIM_CONDITION;
            nval += tr->entries[j].what == AERO_TRIM_VALUE;
            neq += tr->entries[j].what == AERO_TRIM_TARGET;
        }
        char what[300];
        if (ncond) {
            aero_buf_printf(b, "static const aerolin_trim_setting %s_trim%d_conditions[%d] = {\n",
                            nm, k, ncond);
            for (int j = 0; j < tr->nentry; j++) {
                const aero_trim_entry *e = &tr->entries[j];
                if (e->what != AERO_TRIM_CONDITION) continue;
                snprintf(what, sizeof what, "condition '%s' of trim '%s'", e->name, tr->name);
                if (literal(E, lit, sizeof lit, e->value, what) < 0) {
                    errors++;
                    continue;
                }
                aero_buf_puts(b, "    {");
                aero_buf_c_string(b, e->name);
                aero_buf_printf(b, ", %s},\n", lit);
            }
            aero_buf_puts(b, "};\n\n");
        }
        if (nval) {
            aero_buf_printf(b, "static const aerolin_point_value %s_trim%d_values[%d] = {\n", nm,
                            k, nval);
            for (int j = 0; j < tr->nentry; j++) {
                const aero_trim_entry *e = &tr->entries[j];
                if (e->what != AERO_TRIM_VALUE) continue;
                int kind = e->target.role == AERO_ROLE_STATE ? 0
                           : e->target.role == AERO_ROLE_INPUT ? 1
                                                               : 2;
                const aero_var *tv = kind == 0   ? &m->states[e->target.index]
                                     : kind == 1 ? &m->inputs[e->target.index]
                                                 : &m->params[e->target.index];
                snprintf(what, sizeof what, "the value of '%s' in trim '%s'", e->name, tr->name);
                if (literal(E, lit, sizeof lit, e->value, what) < 0) {
                    errors++;
                    continue;
                }
                aero_buf_printf(b, "    {%d, %s_%s_%s, %s},\n", kind, E->NAME,
                                kind == 0 ? "X" : kind == 1 ? "U" : "P", tv->name, lit);
            }
            aero_buf_puts(b, "};\n\n");
        }
        if (tr->nfree) {
            aero_buf_printf(b, "static const aerolin_trim_free_var %s_trim%d_free[%d] = {\n", nm,
                            k, tr->nfree);
            for (int j = 0; j < tr->nfree; j++) {
                const aero_trim_free *fv = &tr->free[j];
                int kind = fv->target.role == AERO_ROLE_STATE ? 0
                           : fv->target.role == AERO_ROLE_INPUT ? 1
                                                                : 2;
                const aero_var *tv = kind == 0   ? &m->states[fv->target.index]
                                     : kind == 1 ? &m->inputs[fv->target.index]
                                                 : &m->params[fv->target.index];
                char lo[40] = "-HUGE_VAL", hi[40] = "HUGE_VAL";
                snprintf(what, sizeof what, "a bound of '%s' in trim '%s'", fv->name, tr->name);
                if ((fv->has_bound[0] && literal(E, lo, sizeof lo, fv->bound[0], what) < 0) ||
                    (fv->has_bound[1] && literal(E, hi, sizeof hi, fv->bound[1], what) < 0)) {
                    errors++;
                    continue;
                }
                aero_buf_printf(b, "    {%d, %s_%s_%s, %s, %s},\n", kind, E->NAME,
                                kind == 0 ? "X" : kind == 1 ? "U" : "P", tv->name, lo, hi);
            }
            aero_buf_puts(b, "};\n\n");
        }
        if (neq) {
            aero_buf_printf(b, "static const aerolin_trim_equation %s_trim%d_equations[%d] = {\n",
                            nm, k, neq);
            for (int j = 0; j < tr->nentry; j++) {
                const aero_trim_entry *e = &tr->entries[j];
                if (e->what != AERO_TRIM_TARGET) continue;
                snprintf(what, sizeof what, "the target of '%s' in trim '%s'", e->name, tr->name);
                if (literal(E, lit, sizeof lit, e->value, what) < 0) {
                    errors++;
                    continue;
                }
                char label[300], state[300] = "-1";
                snprintf(label, sizeof label, e->is_der ? "der(%s)" : "%s", e->name);
                if (e->is_der)
                    snprintf(state, sizeof state, "%s_X_%s", E->NAME,
                             m->states[e->target.index].name);
                aero_buf_puts(b, "    {");
                aero_buf_c_string(b, label);
                aero_buf_printf(b, ", %s, %s},\n", state, lit);
            }
            aero_buf_puts(b, "};\n\n");
        }
    }
    if (m->ntrim) {
        aero_buf_printf(b, "static const aerolin_trim_problem %s_trims[%d] = {\n", nm, m->ntrim);
        for (int k = 0; k < m->ntrim; k++) {
            const aero_trim *tr = &m->trims[k];
            int ncond = 0, nval = 0, neq = 0;
            for (int j = 0; j < tr->nentry; j++) {
                ncond += tr->entries[j].what == AERO_TRIM_CONDITION;
                nval += tr->entries[j].what == AERO_TRIM_VALUE;
                neq += tr->entries[j].what == AERO_TRIM_TARGET;
            }
            char part[4][160];
            trim_ref(part[0], sizeof part[0], ncond, nm, k, "conditions");
            trim_ref(part[1], sizeof part[1], nval, nm, k, "values");
            trim_ref(part[2], sizeof part[2], tr->nfree, nm, k, "free");
            trim_ref(part[3], sizeof part[3], neq, nm, k, "equations");
            aero_buf_puts(b, "    {");
            aero_buf_c_string(b, tr->name);
            aero_buf_printf(b, ", %s,\n        %s, %s,\n        %s, %s},\n", kind_enum[tr->kind],
                            part[0], part[1], part[2], part[3]);
        }
        aero_buf_puts(b, "};\n\n");
    }
    return errors ? -1 : 0;
}

static int make_tables(emitter *E, aero_buf *b, int *nderiv)
{
    aero_model *m = E->m;
    const char *nm = m->name;
    char lit[40];
    int errors = 0;
    string_table(b, nm, "state_names", m->nx, m->states, 0);
    string_table(b, nm, "state_units", m->nx, m->states, 1);
    string_table(b, nm, "input_names", m->nu, m->inputs, 0);
    string_table(b, nm, "input_units", m->nu, m->inputs, 1);
    if (m->ny) {
        aero_var *ov = malloc((size_t)m->ny * sizeof *ov);
        if (!ov) return -1;
        for (int k = 0; k < m->ny; k++) ov[k] = m->defs[m->outputs[k]].var;
        string_table(b, nm, "output_names", m->ny, ov, 0);
        string_table(b, nm, "output_units", m->ny, ov, 1);
        free(ov);
    }
    string_table(b, nm, "param_names", m->np, m->params, 0);
    string_table(b, nm, "param_units", m->np, m->params, 1);
    if (m->np) {
        aero_buf_printf(b, "static const double %s_param_defaults[%d] = {\n", nm, m->np);
        for (int i = 0; i < m->np; i++) {
            char what[300];
            snprintf(what, sizeof what, "the default of parameter '%s'", m->params[i].name);
            if (literal(E, lit, sizeof lit, m->params[i].value, what) < 0) {
                errors++;
                continue;
            }
            aero_buf_printf(b, "    %s, /* %s */\n", lit, m->params[i].name);
        }
        aero_buf_puts(b, "};\n\n");
    }

    /* Named derivatives: every structurally non-zero entry of fx, fxd, fu,
     * block by block, row by row. */
    int count = 0, nx = m->nx;
    aero_buf list = {0};
    for (int b3 = 0; b3 < 3; b3++) {
        int blk = BLK_FX + b3, ncol = blk == BLK_FU ? m->nu : nx;
        static const char *const block_enum[3] = {"AEROLIN_BLOCK_FX", "AEROLIN_BLOCK_FXD",
                                                  "AEROLIN_BLOCK_FU"};
        for (int i = 0; i < nx; i++)
            for (int j = 0; j < ncol; j++) {
                int k = i + j * nx;
                if (is_zero_node(E->g, E->blk_node[blk][k])) continue;
                const aero_var *cv = blk == BLK_FU ? &m->inputs[j] : &m->states[j];
                char unit[128];
                aero_unit_ratio(unit, sizeof unit, m->states[i].unit, cv->unit,
                                blk == BLK_FXD ? 0 : -1);
                aero_buf_puts(&list, "    {");
                aero_buf_c_string(&list, E->comment[blk][k]);
                aero_buf_puts(&list, ", ");
                aero_buf_c_string(&list, unit);
                aero_buf_printf(&list, ", %s, %s_X_%s, %s_%s_%s},\n", block_enum[b3], E->NAME,
                                m->states[i].name, E->NAME, blk == BLK_FU ? "U" : "X", cv->name);
                count++;
            }
    }
    if (count) {
        aero_buf_printf(b, "static const aerolin_derivative %s_derivatives[%d] = {\n", nm, count);
        if (list.s) aero_buf_puts(b, list.s);
        aero_buf_puts(b, "};\n\n");
    }
    if (list.failed) errors++;
    aero_buf_free(&list);
    *nderiv = count;

    /* Operating points. */
    for (int k = 0; k < m->npoint; k++) {
        const aero_point *pt = &m->points[k];
        if (!pt->n) continue;
        aero_buf_printf(b, "static const aerolin_point_value %s_point%d_values[%d] = {\n", nm, k,
                        pt->n);
        for (int j = 0; j < pt->n; j++) {
            const aero_point_entry *e = &pt->entries[j];
            int kind = e->target.role == AERO_ROLE_STATE ? 0
                       : e->target.role == AERO_ROLE_INPUT ? 1
                       : e->target.role == AERO_ROLE_PARAM ? 2
                                                           : -1;
            const char *macro = kind == 0 ? "X" : kind == 1 ? "U" : "P";
            const aero_var *tv = kind == 0   ? &m->states[e->target.index]
                                 : kind == 1 ? &m->inputs[e->target.index]
                                             : &m->params[e->target.index];
            char what[300];
            snprintf(what, sizeof what, "the value of '%s' in point '%s'", e->name, pt->name);
            if (kind < 0) {
                aero_error(E->d, e->loc, "%s: not a state, input or parameter", what);
                errors++;
                continue;
            }
            if (literal(E, lit, sizeof lit, e->value, what) < 0) {
                errors++;
                continue;
            }
            aero_buf_printf(b, "    {%d, %s_%s_%s, %s},\n", kind, E->NAME, macro, tv->name, lit);
        }
        aero_buf_puts(b, "};\n\n");
    }
    if (m->npoint) {
        aero_buf_printf(b, "static const aerolin_point %s_points[%d] = {\n", nm, m->npoint);
        for (int k = 0; k < m->npoint; k++) {
            aero_buf_puts(b, "    {");
            aero_buf_c_string(b, m->points[k].name);
            if (m->points[k].n)
                aero_buf_printf(b, ", %d, %s_point%d_values},\n", m->points[k].n, nm, k);
            else
                aero_buf_puts(b, ", 0, NULL},\n");
        }
        aero_buf_puts(b, "};\n\n");
    }
    if (make_trims(E, b) < 0) errors++;
    /* The block ends without the blank line the template supplies. */
    while (b->len && b->s[b->len - 1] == '\n' && b->len >= 2 && b->s[b->len - 2] == '\n')
        b->s[--b->len] = '\0';
    return errors ? -2 : 0;
}

static void index_macros(emitter *E, aero_buf *b)
{
    aero_model *m = E->m;
    struct {
        const char *title, *letter;
        int n;
        const aero_var *vars;
    } groups[4] = {
        {"states (also the rows of fx, fxd, fu and the columns of fx, fxd, yx, yxd)", "X",
         m->nx, m->states},
        {"inputs (the columns of fu and yu)", "U", m->nu, m->inputs},
        {"outputs (the rows of yx, yxd, yu)", "Y", m->ny, NULL},
        {"parameters", "P", m->np, m->params},
    };
    for (int gi = 0; gi < 4; gi++) {
        aero_buf_printf(b, "/* Indices of the %s. */\n", groups[gi].title);
        for (int i = 0; i < groups[gi].n; i++) {
            const aero_var *v = groups[gi].vars ? &groups[gi].vars[i]
                                                : &m->defs[m->outputs[i]].var;
            aero_buf_printf(b, "#define %s_%s_%s %d", E->NAME, groups[gi].letter, v->name, i);
            if (v->unit && *v->unit) {
                aero_buf_puts(b, " /* [");
                aero_buf_comment_text(b, v->unit);
                aero_buf_puts(b, "] */");
            }
            aero_buf_putn(b, "\n", 1);
        }
        if (!groups[gi].n) aero_buf_puts(b, "/* (none) */\n");
        if (gi < 3) aero_buf_putn(b, "\n", 1);
    }
}

static void banner(emitter *E, aero_buf *b, const char *file, const char *sha)
{
    const char *model = shown_path(E->m->file);
    aero_buf_puts(b, "/* ");
    aero_buf_comment_text(b, file);
    aero_buf_printf(b, " - generated by aerolin %s from ", AEROLIN_VERSION);
    aero_buf_comment_text(b, model);
    aero_buf_puts(b, ". DO NOT EDIT.\n *\n * Model:       ");
    aero_buf_comment_text(b, E->m->name);
    if (E->m->description && *E->m->description) {
        aero_buf_puts(b, " - ");
        aero_buf_comment_text(b, E->m->description);
    }
    aero_buf_puts(b, "\n * Model file:  ");
    aero_buf_comment_text(b, model);
    aero_buf_printf(b, "\n * SHA-256:     %s", sha);
    for (int k = 0; k < E->m->nsource; k++) {
        aero_buf_puts(b, k ? "\n *              " : "\n * Data files:  ");
        aero_buf_comment_text(b, shown_path(E->m->sources[k].path));
        aero_buf_printf(b, " (SHA-256 %s)", E->m->sources[k].sha256);
    }
    aero_buf_puts(b, "\n * Regenerate:  ");
    aero_buf cmd = {0};
    aero_buf_puts(&cmd, "aerolin gen ");
    shell_word(&cmd, model);
    /* The output directory is not named: it does not change the content,
     * and a copy made elsewhere (the build tree) must be byte-identical to
     * the committed one (generated/). */
    aero_buf_puts(&cmd, " -o DIR");
    if (E->opt->perturb) {
        char amt[40];
        aero_format_double(amt, sizeof amt, E->opt->perturb_amount);
        aero_buf_puts(&cmd, " --perturb ");
        aero_buf cw = {0};
        aero_buf_printf(&cw, "%s=%s", E->opt->perturb, amt);
        if (cw.s) shell_word(&cmd, cw.s);
        aero_buf_free(&cw);
    }
    if (cmd.s) aero_buf_comment_text(b, cmd.s);
    aero_buf_free(&cmd);
    aero_buf_puts(b, "\n *              (DIR: the directory of this file)");
    if (E->opt->perturb) {
        aero_buf_puts(b, "\n *\n * FAULT INJECTED FOR TESTING: the Jacobian entry ");
        aero_buf_comment_text(b, E->opt->perturb);
        aero_buf_puts(b, " is deliberately wrong in the jac and eval functions.");
    }
    aero_buf_puts(b, "\n */\n");
}

/* ---- writing -------------------------------------------------------------- */

typedef struct out_file {
    char *path, *tmp;
    const char *data;
    size_t len;
    int unchanged;
} out_file;

static int write_all(int fd, const char *data, size_t len)
{
    while (len) {
        ssize_t w = write(fd, data, len);
        if (w < 0) {
            if (errno == EINTR) continue;
            return -1;
        }
        data += w;
        len -= (size_t)w;
    }
    return 0;
}

static int write_files(emitter *E, out_file *files, int n)
{
    int rc = 0;
    for (int i = 0; i < n && !rc; i++) {
        out_file *f = &files[i];
        char *old;
        size_t oldlen;
        if (read_whole(f->path, &old, &oldlen) == 0) {
            f->unchanged = oldlen == f->len && !memcmp(old, f->data, f->len);
            free(old);
        }
        if (f->unchanged) continue;
        aero_buf t = {0};
        const char *slash = strrchr(f->path, '/');
        for (int attempt = 0; attempt < 100; attempt++) {
            t.len = 0;
            aero_buf_printf(&t, "%.*s.%s.tmp%ld.%d", (int)(slash ? slash - f->path + 1 : 0),
                            f->path, slash ? slash + 1 : f->path, (long)getpid(), attempt);
            if (t.failed) break;
            int fd = open(t.s, O_WRONLY | O_CREAT | O_EXCL, 0666);
            if (fd < 0 && errno == EEXIST) continue;
            if (fd < 0) break;
            f->tmp = t.s;
            t.s = NULL;
            int bad = write_all(fd, f->data, f->len) < 0;
            if (close(fd) < 0) bad = 1;
            if (bad) {
                aero_error(E->d, E->loc, "cannot write %s: %s", f->tmp, strerror(errno));
                rc = -1;
            }
            break;
        }
        if (!f->tmp && !rc) {
            aero_error(E->d, E->loc, "cannot create a temporary file for %s: %s", f->path,
                       strerror(errno));
            rc = -1;
        }
        aero_buf_free(&t);
    }
    for (int i = 0; i < n && !rc; i++) {
        if (files[i].unchanged || !files[i].tmp) continue;
        if (rename(files[i].tmp, files[i].path) < 0) {
            aero_error(E->d, E->loc, "cannot rename %s to %s: %s", files[i].tmp, files[i].path,
                       strerror(errno));
            rc = -1;
            break;
        }
        free(files[i].tmp);
        files[i].tmp = NULL;
    }
    for (int i = 0; i < n; i++) {
        if (files[i].tmp) unlink(files[i].tmp);
        free(files[i].tmp);
        files[i].tmp = NULL;
    }
    return rc;
}

/* ---- aero_emit ------------------------------------------------------------ */

static int read_template(emitter *E, const char *name, char **data, size_t *len, char **path)
{
    aero_buf p = {0};
    aero_buf_printf(&p, "%s/%s", E->opt->template_dir, name);
    if (p.failed) return -1;
    if (read_whole(p.s, data, len) < 0) {
        aero_error(E->d, E->loc, "cannot read the template %s: %s", p.s, strerror(errno));
        aero_buf_free(&p);
        return -2;
    }
    *path = p.s;
    return 0;
}

int aero_emit(aero_model *m, aero_derived *dv, const aero_gen_options *opt, aero_diag *d)
{
    emitter E;
    memset(&E, 0, sizeof E);
    E.m = m;
    E.opt = opt;
    E.d = d;
    E.loc.file = m ? m->file : NULL;
    int errors0 = d->errors, failed = 0;
    char *tmpl[3] = {NULL, NULL, NULL}, *tmpl_path[3] = {NULL, NULL, NULL};
    size_t tmpl_len[3] = {0, 0, 0};
    aero_buf hbuf = {0}, cbuf = {0}, tables = {0}, macros = {0}, body[5] = {{0}};
    aero_buf lookups = {0}, tabdesc = {0}, tabmacros = {0};
    aero_buf hbanner = {0}, cbanner = {0}, desc_c = {0}, desc_lit = {0}, file_lit = {0};
    out_file files[3];
    memset(files, 0, sizeof files);
    double t0 = now_ms(), t_dag = t0, t_print = t0, t_write = t0;

    if (!m || !dv || !opt || !opt->outdir || !opt->template_dir || !m->name) {
        aero_error(d, E.loc, "aero_emit: missing model, derivatives or options");
        return -1;
    }
    struct stat st;
    if (stat(opt->outdir, &st) < 0 || !S_ISDIR(st.st_mode)) {
        aero_error(d, E.loc, "output directory '%s' does not exist", opt->outdir);
        return -1;
    }
    if (!strcmp(m->name, "aerolin_model")) {
        aero_error(d, E.loc, "a model may not be named 'aerolin_model' (its header would be "
                             "aerolin_model.h)");
        return -1;
    }
    static const char *const tmpl_names[3] = {"model.h.in", "model.c.in", "aerolin_model.h"};
    for (int i = 0; i < 3; i++)
        if (read_template(&E, tmpl_names[i], &tmpl[i], &tmpl_len[i], &tmpl_path[i]) < 0) {
            failed = 1;
            goto done;
        }

    size_t nlen = strlen(m->name);
    E.NAME = malloc(nlen + 1);
    if (!E.NAME) goto nomem;
    for (size_t i = 0; i <= nlen; i++)
        E.NAME[i] = (m->name[i] >= 'a' && m->name[i] <= 'z') ? (char)(m->name[i] - 32) : m->name[i];

    /* SHA-256 of the model text. */
    char sha[2 * SHA256_DIGEST_SIZE + 1];
    {
        struct sha256_ctx ctx;
        uint8_t digest[SHA256_DIGEST_SIZE];
        sha256_init(&ctx);
        sha256_update(&ctx, m->text_len, (const uint8_t *)(m->text ? m->text : ""));
        sha256_digest(&ctx, SHA256_DIGEST_SIZE, digest);
        for (int i = 0; i < SHA256_DIGEST_SIZE; i++) snprintf(sha + 2 * i, 3, "%02x", digest[i]);
    }

    /* 1. The DAG of everything. */
    E.g = aero_dag_new();
    if (!E.g) goto nomem;
    {
        size_t nt = (size_t)m->ntable + 1;
        E.tab_fn = calloc(nt, sizeof *E.tab_fn);
        E.tab_value = calloc(nt, 1);
        E.tab_grad = calloc(nt, 1);
        E.tab_index = calloc(nt, sizeof *E.tab_index);
        if (!E.tab_fn || !E.tab_value || !E.tab_grad || !E.tab_index) goto nomem;
        for (int k = 0; k < m->ntable; k++) {
            aero_buf fnm = {0};
            aero_buf_printf(&fnm, "%s_lookup__%s", m->name, m->tables[k].name);
            if (fnm.failed) goto nomem;
            E.tab_fn[k] = fnm.s;
        }
        E.g->ntab = m->ntable;
        E.g->tab_fn = (const char *const *)E.tab_fn;
    }
    if (aero_dag_build(E.g, m, dv, &E.dm, d) != 0) {
        failed = 1;
        goto done;
    }
    int nx = m->nx, nu = m->nu, ny = m->ny;
    int lens[NBLK] = {nx, nx * nx, nx * nx, nx * nu, ny, ny * nx, ny * nx, ny * nu};
    int *nodes[NBLK] = {E.dm.f, E.dm.fx, E.dm.fxd, E.dm.fu, E.dm.y, E.dm.yx, E.dm.yxd, E.dm.yu};
    for (int b = 0; b < NBLK; b++) {
        E.blk_len[b] = lens[b];
        E.blk_node[b] = nodes[b];
    }
    if (make_comments(&E) < 0) goto nomem;
    int pr = apply_perturbation(&E);
    if (pr == -1) goto nomem;
    if (pr < 0) {
        failed = 1;
        goto done;
    }
    /* Nodes made by the perturbation have no label. */
    if (E.dm.nlabel < E.g->n) {
        const char **nl = realloc(E.dm.label, (size_t)E.g->n * sizeof *nl);
        if (!nl) goto nomem;
        for (int i = E.dm.nlabel; i < E.g->n; i++) nl[i] = NULL;
        E.dm.label = nl;
        E.dm.nlabel = E.g->n;
    }
    t_dag = now_ms();

    /* 2. The five evaluators. */
    static const int f_blocks[] = {BLK_F}, jac_blocks[] = {BLK_FX, BLK_FXD, BLK_FU},
                     out_blocks[] = {BLK_Y}, ojac_blocks[] = {BLK_YX, BLK_YXD, BLK_YU},
                     eval_blocks[] = {BLK_F, BLK_FX, BLK_FXD, BLK_FU,
                                      BLK_Y, BLK_YX, BLK_YXD, BLK_YU};
    const struct {
        const char *name;
        const int *blocks;
        int n;
    } fns[5] = {{"f", f_blocks, 1},
                {"jac", jac_blocks, 3},
                {"out", out_blocks, 1},
                {"out_jac", ojac_blocks, 3},
                {"eval", eval_blocks, 8}};
    for (int i = 0; i < 5; i++) {
        int r = function_body(&E, i, fns[i].name, fns[i].blocks, fns[i].n, &body[i]);
        if (r == -1) goto nomem;
        if (r < 0) failed = 1;
    }
    int nderiv = 0;
    int tr = make_tables(&E, &tables, &nderiv);
    if (tr == -1) goto nomem;
    if (tr < 0) failed = 1;
    if (!failed) {
        int lr = make_lookups(&E, &lookups, &tabdesc, &tabmacros);
        if (lr == -1) goto nomem;
        if (lr < 0) failed = 1;
    }
    index_macros(&E, &macros);
    if (failed) goto done;
    t_print = now_ms();

    /* 3. Templates. */
    char fname_h[300], fname_c[300];
    snprintf(fname_h, sizeof fname_h, "%s.h", m->name);
    snprintf(fname_c, sizeof fname_c, "%s.c", m->name);
    banner(&E, &hbanner, fname_h, sha);
    banner(&E, &cbanner, fname_c, sha);
    aero_buf_comment_text(&desc_c, m->description ? m->description : "");
    aero_buf_c_string(&desc_lit, m->description ? m->description : "");
    aero_buf_c_string(&file_lit, shown_path(m->file));
    char n_s[6][24];
    int counts[6] = {nx, nu, ny, m->np, nderiv, m->npoint};
    for (int i = 0; i < 6; i++) snprintf(n_s[i], sizeof n_s[i], "%d", counts[i]);
    if (!desc_c.s) aero_buf_puts(&desc_c, "");

    aero_slot hs[] = {
        {"banner", hbanner.s, 1},      {"name", m->name, 0},      {"NAME", E.NAME, 0},
        {"description", desc_c.s, 0},  {"nx", n_s[0], 0},         {"nu", n_s[1], 0},
        {"ny", n_s[2], 0},             {"np", n_s[3], 0},         {"nderiv", n_s[4], 0},
        {"npoints", n_s[5], 0},        {"index_macros", macros.s, 1},
        {"table_macros", tabmacros.s ? tabmacros.s : "", 1},
    };
    char refs[11][320];
    static const char *const ref_names[11] = {
        "state_names", "state_units", "input_names", "input_units", "output_names",
        "output_units", "param_names", "param_units", "param_defaults", "derivatives", "points"};
    int ref_n[11] = {nx, nx, nu, nu, ny, ny, m->np, m->np, m->np, nderiv, m->npoint};
    for (int i = 0; i < 11; i++) {
        if (ref_n[i])
            snprintf(refs[i], sizeof refs[i], "%s_%s", m->name, ref_names[i]);
        else
            snprintf(refs[i], sizeof refs[i], "NULL");
    }
    char ntrims_s[24], trims_ref[320];
    snprintf(ntrims_s, sizeof ntrims_s, "%d", m->ntrim);
    if (m->ntrim)
        snprintf(trims_ref, sizeof trims_ref, "%s_trims", m->name);
    else
        snprintf(trims_ref, sizeof trims_ref, "NULL");
    aero_slot cs[] = {
        {"banner", cbanner.s, 1},
        {"name", m->name, 0},
        {"NAME", E.NAME, 0},
        {"version", AEROLIN_VERSION, 0},
        {"description_literal", desc_lit.s, 0},
        {"model_file_literal", file_lit.s, 0},
        {"sha256", sha, 0},
        {"tables", tables.s ? tables.s : "", 1},
        {"state_names", refs[0], 0},
        {"state_units", refs[1], 0},
        {"input_names", refs[2], 0},
        {"input_units", refs[3], 0},
        {"output_names", refs[4], 0},
        {"output_units", refs[5], 0},
        {"param_names", refs[6], 0},
        {"param_units", refs[7], 0},
        {"param_defaults", refs[8], 0},
        {"derivatives", refs[9], 0},
        {"points", refs[10], 0},
        {"f_body", body[0].s ? body[0].s : "", 1},
        {"jac_body", body[1].s ? body[1].s : "", 1},
        {"out_body", body[2].s ? body[2].s : "", 1},
        {"out_jac_body", body[3].s ? body[3].s : "", 1},
        {"eval_body", body[4].s ? body[4].s : "", 1},
        {"lookups", lookups.s ? lookups.s : "", 1},
        {"table_descriptor", tabdesc.s ? tabdesc.s : "", 1},
        {"ntrims", ntrims_s, 0},
        {"trims", trims_ref, 0},
    };
    for (int i = 0; i < 5; i++)
        if (body[i].failed) goto nomem;
    if (hbanner.failed || cbanner.failed || desc_c.failed || desc_lit.failed ||
        file_lit.failed || tables.failed || macros.failed || lookups.failed || tabdesc.failed ||
        tabmacros.failed)
        goto nomem;
    if (aero_template_fill(tmpl_path[0], tmpl[0], tmpl_len[0], hs, (int)(sizeof hs / sizeof hs[0]),
                           &hbuf, d) ||
        aero_template_fill(tmpl_path[1], tmpl[1], tmpl_len[1], cs, (int)(sizeof cs / sizeof cs[0]),
                           &cbuf, d)) {
        failed = 1;
        goto done;
    }
    if (hbuf.failed || cbuf.failed) goto nomem;

    /* 4. Files. */
    const char *datas[3] = {hbuf.s, cbuf.s, tmpl[2]};
    size_t dlens[3] = {hbuf.len, cbuf.len, tmpl_len[2]};
    const char *names[3] = {fname_h, fname_c, "aerolin_model.h"};
    for (int i = 0; i < 3; i++) {
        aero_buf p = {0};
        aero_buf_printf(&p, "%s/%s", opt->outdir, names[i]);
        if (p.failed) goto nomem;
        files[i].path = p.s;
        files[i].data = datas[i] ? datas[i] : "";
        files[i].len = dlens[i];
    }
    if (write_files(&E, files, 3) < 0) failed = 1;
    t_write = now_ms();

    if (opt->print_stats && !failed) {
        fprintf(stderr, "aerolin: %s: %d DAG nodes; operations (+ - * / calls) before -> after CSE:\n",
                m->name, E.g->n);
        for (int i = 0; i < 5; i++)
            fprintf(stderr, "aerolin: %s:   %-8s %8.0f -> %6.0f ops, %5d temporaries\n", m->name,
                    E.stats[i].name, E.stats[i].before, E.stats[i].after, E.stats[i].temps);
        int unchanged = files[0].unchanged + files[1].unchanged + files[2].unchanged;
        fprintf(stderr,
                "aerolin: %s: emit: dag %.2f ms, lower+print %.2f ms, templates+write %.2f ms "
                "(%d files written, %d unchanged)\n",
                m->name, t_dag - t0, t_print - t_dag, t_write - t_print, 3 - unchanged,
                unchanged);
    }
    goto done;
nomem:
    oom(&E);
    failed = 1;
done:
    for (int i = 0; i < 3; i++) {
        free(tmpl[i]);
        free(tmpl_path[i]);
        free(files[i].path);
    }
    for (int i = 0; i < 5; i++) aero_buf_free(&body[i]);
    aero_buf_free(&hbuf);
    aero_buf_free(&cbuf);
    aero_buf_free(&tables);
    aero_buf_free(&macros);
    aero_buf_free(&lookups);
    aero_buf_free(&tabdesc);
    aero_buf_free(&tabmacros);
    for (int k = 0; E.tab_fn && k < m->ntable; k++) free(E.tab_fn[k]);
    free(E.tab_fn);
    free(E.tab_value);
    free(E.tab_grad);
    free(E.tab_index);
    aero_lowered_free(&E.eval_lowered);
    aero_buf_free(&hbanner);
    aero_buf_free(&cbanner);
    aero_buf_free(&desc_c);
    aero_buf_free(&desc_lit);
    aero_buf_free(&file_lit);
    for (int b = 0; b < NBLK; b++) {
        if (E.comment[b])
            for (int k = 0; k < E.blk_len[b]; k++) free(E.comment[b][k]);
        free(E.comment[b]);
    }
    for (int j = 0; j < 3; j++) free(E.jac_node[j]);
    aero_dag_model_free(&E.dm);
    aero_dag_free(E.g);
    free(E.NAME);
    return failed || d->errors > errors0 ? -1 : 0;
}
