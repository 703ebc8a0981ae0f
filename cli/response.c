/* response.c - `aerolin response`: the step, impulse or initial-condition response of the linear model at a point or a trim, as a time table (aerolin_response, aerolin_document_write). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flight_setup.h"

const char cli_usage_response[] =
    "usage: aerolin response MODEL --kind step|impulse|initial [--input NAME] [--amplitude A]\n"
    "                        [--x0 STATE=VALUE ...] --duration T --dt DT [--absolute]\n"
    "                        [--point NAME] [--set NAME=VALUE ...] [--trim KIND ...]\n"
    "                        [--format text|csv|json|m|mat] [-o FILE]\n"
    "The response of the linear model x' = A x + B u, y = C x + D u (aerolin linearize, body\n"
    "axes, at the point or the trim) sampled exactly at t = 0, DT, 2 DT, ... up to T (zero-order-\n"
    "hold discretisation with the matrix exponential: no integration error):\n"
    "  step     u = A e_NAME for t >= 0 (A = --amplitude, default 1; model units or a deg suffix)\n"
    "  impulse  u = A delta(t) e_NAME: x(0+) = x0 + A B e_NAME, y = C x (the D delta term left out)\n"
    "  initial  u = 0 from x(0) = x0 (--x0, repeatable; states not named start at 0)\n"
    "--x0 also offsets a step or an impulse. The table has one row per sample: t [s], every state,\n"
    "then every output of the model (an output named like a state is prefixed y_), as deviations\n"
    "from the point; --absolute adds the point's values. A second table 'point' holds the point's\n"
    "states, inputs and outputs. Formats: text (default), csv, json, m, mat (mat needs -o);\n"
    "-o FILE is written atomically. --kind is the response's kind here: the trim is --trim KIND.\n"
    "Point and trim options as for linearize (aerolin linearize --help).\n";

typedef struct response_opts {
    int kind;
    const char *input, *amplitude, *duration, *dt;
    const char **x0; /* STATE=VALUE texts */
    int nx0, absolute;
    const char *bad_kind;
} response_opts;

static int take_option(void *ud, const char *opt, const char *val, int *used)
{
    response_opts *o = ud;
    const char **slot = !strcmp(opt, "--input")       ? &o->input
                        : !strcmp(opt, "--amplitude") ? &o->amplitude
                        : !strcmp(opt, "--duration")  ? &o->duration
                        : !strcmp(opt, "--dt")        ? &o->dt
                                                      : NULL;
    if (!strcmp(opt, "--absolute")) {
        o->absolute = 1;
        return 1;
    }
    if (!slot && strcmp(opt, "--x0"))
        return 0;
    if (!val) {
        fprintf(stderr, "aerolin response: option %s needs a value (see aerolin response --help)\n", opt);
        return -1;
    }
    *used = 1;
    if (slot)
        *slot = val;
    else
        o->x0[o->nx0++] = val;
    return 1;
}

/* A number, optionally with a deg suffix (converted to rad). 0 on success. */
static int parse_value(const char *text, double *value)
{
    size_t n = strlen(text);
    int deg = n > 3 && !strcmp(text + n - 3, "deg");
    char buf[64];
    if (n - (deg ? 3 : 0) >= sizeof buf)
        return -1;
    memcpy(buf, text, n - (deg ? 3 : 0));
    buf[n - (deg ? 3 : 0)] = '\0';
    if (aerolin_parse_number(buf, value) != AEROLIN_OK || !isfinite(*value))
        return -1;
    if (deg)
        *value *= 3.14159265358979323846 / 180.0;
    return 0;
}

/* Takes "--kind KIND" out of argv (the shared options read --kind as the trim's kind). */
static int take_kind(int argc, char **argv, char **rest, response_opts *o)
{
    int n = 0;
    o->kind = -1;
    for (int i = 0; i < argc; i++) {
        if (!strcmp(argv[i], "--kind") && i + 1 < argc) {
            o->kind = aerolin_response_kind_from_name(argv[i + 1]);
            if (o->kind < 0)
                o->bad_kind = argv[i + 1];
            i++;
        } else {
            rest[n++] = argv[i];
        }
    }
    return n;
}

static int check_options(const cli_flight *f, const response_opts *o, int *format)
{
    if (o->bad_kind)
        return cli_flight_usage_error(f, "unknown response kind '%s' (step, impulse or initial; a "
                                         "trim is --trim KIND)", o->bad_kind);
    if (o->kind < 0)
        return cli_flight_usage_error(f, "no response kind: give --kind step, impulse or initial%s", "");
    if (aerolin_format_parse(f->format, format) != AEROLIN_OK)
        return cli_flight_usage_error(f, "unknown format '%s' (text, csv, json, m or mat)", f->format);
    if (*format == AEROLIN_FORMAT_MAT && (!f->output || !strcmp(f->output, "-")))
        return cli_flight_usage_error(f, "--format mat needs -o FILE%s", "");
    if (o->kind != AEROLIN_RESPONSE_INITIAL && !o->input)
        return cli_flight_usage_error(f, "a %s response needs --input NAME",
                                      aerolin_response_kind_name(o->kind));
    if (o->kind == AEROLIN_RESPONSE_INITIAL && o->nx0 == 0)
        return cli_flight_usage_error(f, "an initial-condition response needs --x0 STATE=VALUE%s", "");
    if (!o->duration || !o->dt)
        return cli_flight_usage_error(f, "give --duration T and --dt DT (seconds)%s", "");
    if (f->axes != AEROLIN_AXES_BODY || f->subsystem != AEROLIN_SUB_FULL)
        return cli_flight_usage_error(f, "the response is of the model's own states: --axes and "
                                         "--subsystem do not apply%s", "");
    return 0;
}

static int find_in(const char *const *names, int n, const char *name)
{
    for (int i = 0; i < n; i++)
        if (!strcmp(names[i], name))
            return i;
    return -1;
}

/* The spec from the options, against the model's names (x0 filled, nx entries). */
static int build_spec(const cli_flight *f, const response_opts *o, aerolin_response_spec *spec,
                      double *x0)
{
    const aerolin_model *m = f->lin.model;
    *spec = (aerolin_response_spec){o->kind, 0, 1.0, x0, 0.0, 0.0};
    if (o->input) {
        spec->input = find_in(m->input_names, m->nu, o->input);
        if (spec->input < 0)
            return cli_flight_usage_error(f, "unknown input '%s' (not an input of the model)", o->input);
    }
    if (o->amplitude && parse_value(o->amplitude, &spec->amplitude))
        return cli_flight_usage_error(f, "bad --amplitude '%s' (a finite decimal number, or with deg)",
                                      o->amplitude);
    if (parse_value(o->duration, &spec->duration) || !(spec->duration > 0))
        return cli_flight_usage_error(f, "bad --duration '%s' (seconds, > 0)", o->duration);
    if (parse_value(o->dt, &spec->dt) || !(spec->dt > 0))
        return cli_flight_usage_error(f, "bad --dt '%s' (seconds, > 0)", o->dt);
    if (aerolin_response_samples(spec) < 0)
        return cli_flight_usage_error(f, "--duration / --dt gives more than 10^8 samples (%s)", o->dt);
    for (int k = 0; k < o->nx0; k++) {
        const char *eq = strchr(o->x0[k], '=');
        char name[128];
        size_t len = eq ? (size_t)(eq - o->x0[k]) : 0;
        if (!eq || len == 0 || len >= sizeof name)
            return cli_flight_usage_error(f, "bad --x0 '%s' (expected STATE=VALUE)", o->x0[k]);
        memcpy(name, o->x0[k], len);
        name[len] = '\0';
        int i = find_in(m->state_names, m->nx, name);
        if (i < 0)
            return cli_flight_usage_error(f, "--x0 %s: not a state of the model", o->x0[k]);
        if (parse_value(eq + 1, &x0[i]))
            return cli_flight_usage_error(f, "bad --x0 '%s' (a finite decimal number, or with deg)",
                                          o->x0[k]);
    }
    return 0;
}

/* Column names and units of the time table: t, the states, the outputs (y_ if a state has the
 * name, or it is t). names/units hold 1 + nx + ny entries; prefixed ones are allocated in
 * owned (ny entries). */
static void column_names(const aerolin_model *m, const char **names, const char **units,
                         char **owned)
{
    int nx = m->nx, ny = m->ny;
    names[0] = "t";
    units[0] = "s";
    for (int i = 0; i < nx; i++) {
        names[1 + i] = m->state_names[i];
        units[1 + i] = m->state_units[i];
    }
    for (int i = 0; i < ny; i++) {
        const char *name = m->output_names[i];
        owned[i] = NULL;
        if (!strcmp(name, "t") || find_in(m->state_names, nx, name) >= 0) {
            owned[i] = malloc(strlen(name) + 3);
            if (owned[i])
                sprintf(owned[i], "y_%s", name);
        }
        names[1 + nx + i] = owned[i] ? owned[i] : name;
        units[1 + nx + i] = m->output_units[i];
    }
}

static int write_tables(const cli_flight *f, const response_opts *o, int format, double *out,
                        long rows)
{
    const aerolin_model *m = f->lin.model;
    int nx = m->nx, nu = m->nu, ny = m->ny, cols = 1 + nx + ny;
    const char **names = calloc((size_t)(cols + nu) * 2, sizeof *names);
    char **owned = calloc((size_t)ny + 1, sizeof *owned);
    double *point = malloc((size_t)(nx + nu + ny + 1) * sizeof *point);
    if (!names || !owned || !point) {
        free(names);
        free(owned);
        free(point);
        fprintf(stderr, "aerolin response: out of memory\n");
        return CLI_EXIT_FAIL;
    }
    const char **units = names + cols + nu;
    column_names(m, names, units, owned);
    if (o->absolute)
        for (long k = 0; k < rows; k++) {
            for (int i = 0; i < nx; i++)
                out[k + (1 + i) * rows] += f->lin.x[i];
            for (int i = 0; i < ny; i++)
                out[k + (1 + nx + i) * rows] += f->lin.y[i];
        }
    /* the point: states, inputs, outputs (names after the time table's, inputs appended) */
    const char **pnames = calloc((size_t)(nx + nu + ny) * 2 + 1, sizeof *pnames);
    int rc = 0;
    if (!pnames) {
        fprintf(stderr, "aerolin response: out of memory\n");
        rc = CLI_EXIT_FAIL;
    } else {
        const char **punits = pnames + nx + nu + ny;
        for (int i = 0; i < nx; i++) {
            pnames[i] = names[1 + i];
            punits[i] = units[1 + i];
            point[i] = f->lin.x[i];
        }
        for (int i = 0; i < nu; i++) {
            pnames[nx + i] = m->input_names[i];
            punits[nx + i] = m->input_units[i];
            point[nx + i] = f->lin.u[i];
        }
        for (int i = 0; i < ny; i++) {
            pnames[nx + nu + i] = names[1 + nx + i];
            punits[nx + nu + i] = units[1 + nx + i];
            point[nx + nu + i] = f->lin.y[i];
        }
        char description[160];
        snprintf(description, sizeof description, "%s response%s%s of the linear model, %s",
                 aerolin_response_kind_name(o->kind), o->input ? " to " : "", o->input ? o->input : "",
                 o->absolute ? "absolute values (point + deviation)" : "deviations from the point");
        const aerolin_table tables[2] = {
            {aerolin_response_kind_name(o->kind), description, (int)rows, cols, out, NULL, names,
             NULL, units},
            {"point", f->trim ? "the trimmed point of the linearisation" : "the point of the linearisation",
             1, nx + nu + ny, point, NULL, pnames, NULL, punits},
        };
        aerolin_document doc = {m->name, aerolin_response_kind_name(o->kind), 2, tables};
        char err[256] = "";
        int st = aerolin_document_write(&doc, format, f->output, err, sizeof err);
        if (st != AEROLIN_OK)
            rc = cli_flight_status(f, st, err);
    }
    for (int i = 0; i < ny; i++)
        free(owned[i]);
    free(owned);
    free(names);
    free(pnames);
    free(point);
    return rc;
}

int cli_response(int argc, char **argv)
{
    response_opts o = {0};
    char **rest = calloc((size_t)argc + 1, sizeof *rest);
    o.x0 = calloc((size_t)argc + 1, sizeof *o.x0);
    if (!rest || !o.x0) {
        free(rest);
        free(o.x0);
        fprintf(stderr, "aerolin response: out of memory\n");
        return CLI_EXIT_FAIL;
    }
    int n = take_kind(argc, argv, rest, &o);
    cli_flight f;
    int format = AEROLIN_FORMAT_TEXT;
    int rc = cli_flight_parse(&f, "response", n, rest, take_option, &o);
    if (!rc)
        rc = check_options(&f, &o, &format);
    if (!rc)
        rc = cli_flight_setup(&f);
    double *x0 = NULL, *out = NULL;
    aerolin_response_spec spec;
    if (!rc) {
        flight_warnings_print_text(&f.fw, stderr); /* stdout holds only the table */
        int nx = f.lin.nx;
        x0 = calloc((size_t)nx, sizeof *x0);
        if (!x0) {
            fprintf(stderr, "aerolin response: out of memory\n");
            rc = CLI_EXIT_FAIL;
        } else {
            rc = build_spec(&f, &o, &spec, x0);
        }
    }
    if (!rc) {
        long rows = aerolin_response_samples(&spec);
        size_t cells = (size_t)rows * (size_t)(1 + f.lin.nx + f.lin.ny);
        out = malloc(cells * sizeof *out);
        int st = out ? aerolin_response(f.lin.nx, f.lin.nu, f.lin.ny, f.lin.A, f.lin.B, f.lin.C,
                                        f.lin.D, &spec, out)
                     : AEROLIN_ERR_NOMEM;
        if (st == AEROLIN_NONFINITE)
            rc = cli_flight_status(&f, st, "the linear response overflows within --duration (an "
                                           "unstable mode): shorten it");
        else if (st != AEROLIN_OK)
            rc = cli_flight_status(&f, st, "the response could not be computed");
        else
            rc = write_tables(&f, &o, format, out, rows);
    }
    free(out);
    free(x0);
    cli_flight_free(&f);
    free(rest);
    free(o.x0);
    return rc;
}
