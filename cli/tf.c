/* tf.c - `aerolin tf`: transfer functions of chosen input -> output pairs of the linear model at a point or a trim, printed in CR-2144's factored form or written as tables (aerolin_tf_*, aerolin_document_write). */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flight_setup.h"

const char cli_usage_tf[] =
    "usage: aerolin tf MODEL --input NAME [--input NAME ...] --output NAME [--output NAME ...]\n"
    "                  [--full] [--tol X] [--point NAME] [--set NAME=VALUE ...] [--trim KIND ...]\n"
    "                  [--format text|json|csv|m|mat] [-o FILE]\n"
    "The transfer function G(s) = y(s)/u(s) of every --input -> --output pair of the linear model\n"
    "(aerolin linearize, body axes, at the point or the trim). An output is a state (its row of\n"
    "the identity) or a model output (its rows of C and D); a name that is both is the state.\n"
    "Printed in the factored form of NASA CR-2144 (Heffley & Jewell 1972):\n"
    "    gain (s + 1/T) ... [s^2 + 2(zeta)(omega)s + omega^2] ... / (denominator factors)\n"
    "with the high-frequency gain in front, then the numerator and denominator coefficients\n"
    "(highest power first), poles, transmission zeros (finite generalised eigenvalues of the\n"
    "Rosenbrock pencil [[A, b],[c, d]] - s [[I, 0],[0, 0]], LAPACK dggev) and G(0).\n"
    "The modes the input does not excite or the output does not see are removed first (orthogonal\n"
    "controllability/observability staircase, coupling below --tol, default 1e-10, times ||A||):\n"
    "they cancel exactly from G and are listed apart. --full keeps every state: all poles, and\n"
    "the removed modes reappear as coinciding zeros. Formats: text (default); json, csv, m and mat\n"
    "write for each pair the tables OUT_IN (rows num and den), OUT_IN_poles, OUT_IN_zeros (re,\n"
    "im, omega, zeta) and OUT_IN_gain (high-frequency gain, G(0)); mat needs -o FILE.\n"
    "Point and trim options as for linearize (aerolin linearize --help).\n";

/* A factored form that reproduces G(jw) less well than this gets a warning. */
#define TF_CHECK_WARN 1e-6

typedef struct tf_opts {
    const char **inputs, **outputs;
    int ninputs, noutputs, full;
    const char *tol;
} tf_opts;

static int take_option(void *ud, const char *opt, const char *val, int *used)
{
    tf_opts *o = ud;
    if (!strcmp(opt, "--full")) {
        o->full = 1;
        return 1;
    }
    int in = !strcmp(opt, "--input"), out = !strcmp(opt, "--output"), tol = !strcmp(opt, "--tol");
    if (!in && !out && !tol)
        return 0;
    if (!val) {
        fprintf(stderr, "aerolin tf: option %s needs a value (see aerolin tf --help)\n", opt);
        return -1;
    }
    *used = 1;
    if (in)
        o->inputs[o->ninputs++] = val;
    else if (out)
        o->outputs[o->noutputs++] = val;
    else
        o->tol = val;
    return 1;
}

static int find_in(const char *const *names, int n, const char *name)
{
    for (int i = 0; i < n; i++)
        if (!strcmp(names[i], name))
            return i;
    return -1;
}

/* One pair, resolved: b = column of B, c = the output's row (a state: e_i), d. */
typedef struct tf_pair {
    const char *in, *out, *in_unit, *out_unit;
    double *b, *c, d;
} tf_pair;

/* Fills pair p for input index iu and the output name; 0 or a usage error. */
static int resolve_pair(const cli_flight *f, int iu, const char *out, tf_pair *p)
{
    const aerolin_model *m = f->lin.model;
    int nx = f->lin.nx, ny = f->lin.ny;
    int is = find_in(m->state_names, nx, out), iy = is < 0 ? find_in(m->output_names, ny, out) : -1;
    if (is < 0 && iy < 0)
        return cli_flight_usage_error(f, "unknown output '%s' (not a state or an output of the model)",
                                      out);
    p->in = m->input_names[iu];
    p->in_unit = m->input_units[iu];
    p->out = out;
    p->out_unit = is >= 0 ? m->state_units[is] : m->output_units[iy];
    for (int j = 0; j < nx; j++) {
        p->b[j] = f->lin.B[j + (size_t)iu * nx];
        p->c[j] = is >= 0 ? (j == is) : f->lin.C[iy + (size_t)j * ny];
    }
    p->d = is >= 0 ? 0.0 : f->lin.D[iy + (size_t)iu * ny];
    return 0;
}

static void print_roots(FILE *out, int n, const double *re, const double *im)
{
    if (n == 0)
        fprintf(out, " none");
    for (int i = 0; i < n; i++) {
        if (im[i] != 0.0 && i + 1 < n) {
            double omega = hypot(re[i], im[i]);
            fprintf(out, " %.6g +- %.6gi (zeta %.4g, omega %.4g)", re[i], fabs(im[i]),
                    -re[i] / omega, omega);
            i++;
        } else {
            fprintf(out, " %.6g", re[i]);
        }
        if (i + 1 < n)
            fprintf(out, ",");
    }
    fprintf(out, "\n");
}

static void print_text(FILE *out, const tf_pair *p, const aerolin_tf *tf, int full)
{
    char line[4096];
    aerolin_tf_format(tf, line, sizeof line);
    fprintf(out, "%s/%s [%s per %s]\n", p->out, p->in, p->out_unit, p->in_unit);
    fprintf(out, "  G(s) = %s\n", line);
    fprintf(out, "  numerator (s^%d first):  ", tf->order);
    for (int k = 0; k <= tf->order; k++)
        fprintf(out, " %.10g", tf->num[k]);
    fprintf(out, "\n  denominator:           ");
    for (int k = 0; k <= tf->order; k++)
        fprintf(out, " %.10g", tf->den[k]);
    fprintf(out, "\n  poles:");
    print_roots(out, tf->order, tf->pole_re, tf->pole_im);
    fprintf(out, "  zeros:");
    print_roots(out, tf->nzeros, tf->zero_re, tf->zero_im);
    fprintf(out, "  high-frequency gain %.10g, G(0) = %.10g\n", tf->gain, tf->dc_gain);
    if (!full) {
        fprintf(out, "  minimal realisation: %d of %d states", tf->order, tf->nx);
        if (tf->nremoved > 0) {
            fprintf(out, "; modes %s does not excite or %s does not see (not in G):", p->in, p->out);
            print_roots(out, tf->nremoved, tf->removed_re, tf->removed_im);
        } else {
            fprintf(out, "\n");
        }
    }
    if (tf->near_cancel > 0)
        fprintf(out, "  note: %d pole-zero pair(s) within 1e-6 of each other kept (%s)\n",
                tf->near_cancel, full ? "--full" : "not removable by the staircase: kept as computed");
    fprintf(out, "  check: the factors reproduce C (jwI - A)^-1 B + D within %.2g (8 frequencies)\n\n",
            tf->check_error);
}

/* What one pair contributes to the document: four tables and the storage they point into. */
typedef struct tf_tables {
    char name[4][64];
    char description[4200];
    double *numden, *poles, *zeros, gain[2];
    char (*powers)[16];
    const char **power_names;
} tf_tables;

static const char *const numden_rows[] = {"num", "den"};
static const char *const root_cols[] = {"re", "im", "omega", "zeta"};
static const char *const gain_cols[] = {"high_frequency_gain", "dc_gain"};

static void root_table(double *t, int n, const double *re, const double *im)
{
    for (int i = 0; i < n; i++) {
        double omega = hypot(re[i], im[i]);
        t[i] = re[i];
        t[i + n] = im[i];
        t[i + 2 * n] = omega;
        t[i + 3 * n] = omega > 0 ? -re[i] / omega : 1.0; /* a root at 0: zeta 1 by convention */
    }
}

/* Copies tf into tt; 0, or CLI_EXIT_FAIL when out of memory. */
static int fill_tables(tf_tables *tt, const tf_pair *p, const aerolin_tf *tf)
{
    int r = tf->order, nz = tf->nzeros;
    tt->numden = malloc((size_t)(2 * (r + 1) + 4 * r + 4 * nz + 1) * sizeof(double));
    tt->powers = malloc((size_t)(r + 1) * sizeof *tt->powers);
    tt->power_names = malloc((size_t)(r + 1) * sizeof *tt->power_names);
    if (!tt->numden || !tt->powers || !tt->power_names)
        return CLI_EXIT_FAIL;
    tt->poles = tt->numden + 2 * (r + 1);
    tt->zeros = tt->poles + 4 * r;
    for (int k = 0; k <= r; k++) {
        tt->numden[2 * k] = tf->num[k];
        tt->numden[2 * k + 1] = tf->den[k];
        snprintf(tt->powers[k], sizeof tt->powers[k], "s^%d", r - k);
        tt->power_names[k] = tt->powers[k];
    }
    root_table(tt->poles, r, tf->pole_re, tf->pole_im);
    root_table(tt->zeros, nz, tf->zero_re, tf->zero_im);
    tt->gain[0] = tf->gain;
    tt->gain[1] = tf->dc_gain;
    /* OUT_IN as an identifier: other characters become _, a leading non-letter gets tf_ */
    char base[48];
    snprintf(base, sizeof base, "%s%s_%s", isalpha((unsigned char)p->out[0]) ? "" : "tf_", p->out,
             p->in);
    for (char *s = base; *s; s++)
        if (!isalnum((unsigned char)*s))
            *s = '_';
    static const char *const suffix[4] = {"", "_poles", "_zeros", "_gain"};
    for (int k = 0; k < 4; k++)
        snprintf(tt->name[k], sizeof tt->name[k], "%s%s", base, suffix[k]);
    char line[4096];
    aerolin_tf_format(tf, line, sizeof line);
    snprintf(tt->description, sizeof tt->description, "%s/%s [%s per %s] = %s", p->out, p->in,
             p->out_unit, p->in_unit, line);
    return 0;
}

static void free_tables(tf_tables *tt)
{
    free(tt->numden);
    free(tt->powers);
    free(tt->power_names);
}

static int write_document(const cli_flight *f, int format, tf_tables *tt, int npairs,
                          const aerolin_tf *const *tfs)
{
    aerolin_table *tables = calloc((size_t)npairs * 4 + 1, sizeof *tables);
    if (!tables) {
        fprintf(stderr, "aerolin tf: out of memory\n");
        return CLI_EXIT_FAIL;
    }
    for (int k = 0; k < npairs; k++) {
        int r = tfs[k]->order, nz = tfs[k]->nzeros;
        aerolin_table *t = tables + 4 * k;
        t[0] = (aerolin_table){tt[k].name[0], tt[k].description, 2, r + 1, tt[k].numden,
                               numden_rows, tt[k].power_names, NULL, NULL};
        t[1] = (aerolin_table){tt[k].name[1], "poles (rad/s)", r, 4, tt[k].poles, NULL, root_cols,
                               NULL, NULL};
        t[2] = (aerolin_table){tt[k].name[2], "transmission zeros (rad/s)", nz, 4, tt[k].zeros,
                               NULL, root_cols, NULL, NULL};
        t[3] = (aerolin_table){tt[k].name[3], "high-frequency gain and G(0)", 1, 2, tt[k].gain,
                               NULL, gain_cols, NULL, NULL};
    }
    aerolin_document doc = {f->lin.model->name, "tf", npairs * 4, tables};
    char err[256] = "";
    int st = aerolin_document_write(&doc, format, f->output, err, sizeof err);
    free(tables);
    return st == AEROLIN_OK ? 0 : cli_flight_status(f, st, err);
}

static int check_options(const cli_flight *f, const tf_opts *o, int *format, double *tol)
{
    if (aerolin_format_parse(f->format, format) != AEROLIN_OK)
        return cli_flight_usage_error(f, "unknown format '%s' (text, json, csv, m or mat)", f->format);
    if (*format == AEROLIN_FORMAT_MAT && (!f->output || !strcmp(f->output, "-")))
        return cli_flight_usage_error(f, "--format mat needs -o FILE%s", "");
    if (*format == AEROLIN_FORMAT_TEXT && f->output)
        return cli_flight_usage_error(f, "-o %s: the text goes to stdout (-o is for json, csv, m, mat)",
                                      f->output);
    if (o->ninputs == 0 || o->noutputs == 0)
        return cli_flight_usage_error(f, "give at least one --input NAME and one --output NAME%s", "");
    if (f->axes != AEROLIN_AXES_BODY || f->subsystem != AEROLIN_SUB_FULL)
        return cli_flight_usage_error(f, "transfer functions are of the model's own states: --axes "
                                         "and --subsystem do not apply%s", "");
    for (int i = 0; i < o->ninputs; i++)
        for (int j = 0; j < i; j++)
            if (!strcmp(o->inputs[i], o->inputs[j]))
                return cli_flight_usage_error(f, "--input %s is given twice", o->inputs[i]);
    for (int i = 0; i < o->noutputs; i++)
        for (int j = 0; j < i; j++)
            if (!strcmp(o->outputs[i], o->outputs[j]))
                return cli_flight_usage_error(f, "--output %s is given twice", o->outputs[i]);
    *tol = 0.0;
    if (o->tol && (aerolin_parse_number(o->tol, tol) != AEROLIN_OK || !(*tol > 0) || !(*tol < 1)))
        return cli_flight_usage_error(f, "bad --tol '%s' (a number between 0 and 1)", o->tol);
    return 0;
}

/* Every pair: resolve, compute, print (text) or keep for the document. */
static int run_pairs(const cli_flight *f, const tf_opts *o, int format, double tol)
{
    const aerolin_model *m = f->lin.model;
    int nx = f->lin.nx, npairs = o->ninputs * o->noutputs, rc = 0;
    aerolin_tf **tfs = calloc((size_t)npairs, sizeof *tfs);
    tf_tables *tt = calloc((size_t)npairs, sizeof *tt);
    double *bc = malloc((size_t)(2 * nx + 1) * sizeof *bc);
    if (!tfs || !tt || !bc) {
        fprintf(stderr, "aerolin tf: out of memory\n");
        rc = CLI_EXIT_FAIL;
    }
    for (int i = 0; !rc && i < o->ninputs; i++) {
        int iu = find_in(m->input_names, m->nu, o->inputs[i]);
        if (iu < 0) {
            rc = cli_flight_usage_error(f, "unknown input '%s' (not an input of the model)", o->inputs[i]);
            break;
        }
        for (int j = 0; !rc && j < o->noutputs; j++) {
            int k = i * o->noutputs + j;
            tf_pair p = {.b = bc, .c = bc + nx};
            rc = resolve_pair(f, iu, o->outputs[j], &p);
            if (rc)
                break;
            tfs[k] = aerolin_tf_create(nx);
            int st = tfs[k] ? aerolin_tf_compute(tfs[k], nx, f->lin.A, p.b, p.c, p.d, !o->full, tol)
                            : AEROLIN_ERR_NOMEM;
            if (st != AEROLIN_OK)
                rc = cli_flight_status(f, st, "the transfer function could not be computed");
            else if (format == AEROLIN_FORMAT_TEXT)
                print_text(stdout, &p, tfs[k], o->full);
            else if (fill_tables(&tt[k], &p, tfs[k])) {
                fprintf(stderr, "aerolin tf: out of memory\n");
                rc = CLI_EXIT_FAIL;
            }
            if (!rc && !(tfs[k]->check_error <= TF_CHECK_WARN))
                fprintf(format == AEROLIN_FORMAT_TEXT ? stdout : stderr,
                        "warning: %s/%s: the factors reproduce G(jw) only within %.2g: the roots are "
                        "ill-conditioned (a weak coupling or nearly cancelling pairs); trust the "
                        "frequency response more than single factors\n\n",
                        p.out, p.in, tfs[k]->check_error);
        }
    }
    if (!rc && format != AEROLIN_FORMAT_TEXT)
        rc = write_document(f, format, tt, npairs, (const aerolin_tf *const *)tfs);
    for (int k = 0; tfs && k < npairs; k++) {
        aerolin_tf_free(tfs[k]);
        free_tables(&tt[k]);
    }
    free(tfs);
    free(tt);
    free(bc);
    return rc;
}

int cli_tf(int argc, char **argv)
{
    tf_opts o = {0};
    o.inputs = calloc((size_t)argc + 1, sizeof *o.inputs);
    o.outputs = calloc((size_t)argc + 1, sizeof *o.outputs);
    cli_flight f;
    int format = AEROLIN_FORMAT_TEXT, rc;
    double tol = 0.0;
    if (!o.inputs || !o.outputs) {
        fprintf(stderr, "aerolin tf: out of memory\n");
        free(o.inputs);
        free(o.outputs);
        return CLI_EXIT_FAIL;
    }
    rc = cli_flight_parse(&f, "tf", argc, argv, take_option, &o);
    if (!rc)
        rc = check_options(&f, &o, &format, &tol);
    if (!rc)
        rc = cli_flight_setup(&f);
    if (!rc) {
        if (format == AEROLIN_FORMAT_TEXT) {
            flight_warnings_print_text(&f.fw, stdout);
            printf("model %s at %s: transfer functions of the linear model (body axes, deviations)\n\n",
                   f.lin.model->name, f.trim ? "the trim" : "the point");
        } else {
            flight_warnings_print_text(&f.fw, stderr);
        }
        rc = run_pairs(&f, &o, format, tol);
    }
    cli_flight_free(&f);
    free(o.inputs);
    free(o.outputs);
    return rc;
}
