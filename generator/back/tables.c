/* tables.c - the gridded tables in the generated file: static arrays, interpolation and lookups. */
#include <stdio.h>
#include <string.h>
#include "back/back_internal.h"

/* ---- gridded tables ----------------------------------------------------------
 * The generated file holds, for the tables its lookups use: the breakpoint sets
 * and values as static const arrays, the model's table list (the descriptor's
 * `tables`), one interpolation routine shared by every table, and per table a
 * value-only lookup NAME_lookup__T(args) and/or a lookup that fills value and
 * partials, NAME_lookup__T__grad(args, out), each only if some evaluator calls
 * it. A lookup computes every partial in one pass (lower.c makes it one
 * statement per lookup point and evaluator). The routine is the one the GiNaC
 * shim (ginac/) evaluates numerically (keep the two in step). */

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

/* The lookups block, the descriptor's table fields and the header's macro (after every
 * evaluator's body: it emits the lookups they call). */
int be_make_lookups(emitter *E, aero_buf *b, aero_buf *desc, aero_buf *hmacros)
{
    const aero_model *m = E->m;
    const char *nm = m->name;
    int used = 0;
    for (int k = 0; k < m->ntable; k++) {
        E->tab_index[k] = -1;
        if (E->tab_value[k] || E->tab_grad[k]) E->tab_index[k] = used++;
    }
    if (!used) return 0;
    aero_buf hits = {0}, args = {0};
    int nchecks = 0, rc = be_breakpoint_body(E, &hits, &nchecks, 1);
    if (rc == 0) rc = be_breakpoint_body(E, &args, &nchecks, 0);
    if (rc < 0) {
        aero_buf_free(&hits);
        aero_buf_free(&args);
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
        aero_buf_printf(b, "\n/* The same lookup arguments' values, for domain checks (the "
                           "descriptor's\n * table_args and table_arg_values). */\n"
                           "static const aerolin_table_arg %s_table_args[%d] = {\n", nm, nchecks);
        for (int o = 0; o < nchecks; o++)
            aero_buf_printf(b, "    {%d, %d},\n", E->tab_index[E->plan->check[o].table],
                            E->plan->check[o].arg);
        aero_buf_printf(b, "};\n\nstatic int %s_table_arg_values(const double *x, const double "
                           "*xd, const double *u,\n    const double *p, double *args)\n{\n", nm);
        if (args.s) aero_buf_puts(b, args.s);
        aero_buf_printf(b, "    return %d;\n}\n", nchecks);
    }
    if (hits.failed || args.failed) b->failed = 1;
    aero_buf_free(&hits);
    aero_buf_free(&args);
    aero_buf_printf(desc, "    .ntables = %s_NTABLES,\n    .tables = %s_tables,\n", E->NAME, nm);
    if (nchecks)
        aero_buf_printf(desc, "    .breakpoint_hits = %s_breakpoint_hits,\n"
                              "    .ntable_args = %d,\n    .table_args = %s_table_args,\n"
                              "    .table_arg_values = %s_table_arg_values,\n",
                        nm, nchecks, nm, nm);
    else
        aero_buf_puts(desc, "    .breakpoint_hits = NULL,\n");
    aero_buf_printf(hmacros, "/* gridded tables in %s_model.tables */\n#define %s_NTABLES %d\n", nm,
                    E->NAME, used);
    return rc;
}
