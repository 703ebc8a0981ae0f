/* simulate.c - `aerolin simulate`: the nonlinear model integrated by CVODE from a point or a trim under input signals (aerolin_sim), optionally beside the linear model (aerolin_lsim), as one time table. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flight_setup.h"
#include "plot.h"

const char cli_usage_simulate[] =
    "usage: aerolin simulate MODEL --input SPEC [--input SPEC ...] --duration T [--dt DT]\n"
    "                        [--linear] [--rtol R] [--atol A] [--limit NAME=LO,HI ...]\n"
    "                        [--table-margin F]\n"
    "                        [--stats] [--point NAME] [--set NAME=VALUE ...] [--trim KIND ...]\n"
    "                        [--format csv|json|m|mat|text] [-o FILE] [--plot OUT]\n"
    "Integrates the nonlinear model x' = f(x, x', u) from the point or the trim (its der()\n"
    "terms resolved as linearize does) with SUNDIALS CVODE (BDF, the generated Jacobian),\n"
    "inputs = the point's values plus the signals, and writes one row per output sample\n"
    "t = 0, DT, 2 DT, ... T (default DT 0.01 s): t, every state, every output, every input\n"
    "(an output named like a state or input is prefixed y_). Signals (--input, repeatable; they\n"
    "add up per input):\n"
    "  NAME=step:amp=A[,start=T0]          NAME=pulse:amp=A,width=W[,start=T0]\n"
    "  NAME=doublet:amp=A,width=W[,start=T0]  NAME=3211:amp=A,width=W[,start=T0]\n"
    "  NAME=sine:amp=A,freq=F[,start=T0][,duration=D][,phase=P]\n"
    "  NAME=chirp:amp=A,f0=F0,f1=F1,duration=D[,start=T0]\n"
    "  NAME=csv:file=PATH                  lines 't, value', linear between samples\n"
    "A and P in the input's unit or with a deg suffix (de=doublet:amp=1deg,start=1,width=1);\n"
    "times s, frequencies Hz. --linear adds NAME_linear columns for every state and output:\n"
    "the linear model about the same point (exact zero-order-hold discretisation at DT; the\n"
    "inputs' deviations held over each DT), deviations added back to the point's values.\n"
    "Tolerances: --rtol (default 1e-8), --atol (default rtol * max(|x0|, 1) per state).\n"
    "The run stops, keeping the rows before it and exiting 1, when a state or f turns NaN or\n"
    "Inf, when --limit NAME=LO,HI (a state, output or input; either bound may be empty, deg\n"
    "suffix allowed) is broken at a sample, when a clamped table's argument lies outside its\n"
    "breakpoints by more than F times their span (--table-margin, default 0.5; negative: no\n"
    "check), or when CVODE fails; the message names what and\n"
    "when. --stats prints what CVODE did (steps, f and Jacobian evaluations) on stderr; the\n"
    "document also holds it as the table 'solver'. Default format csv; mat needs -o FILE;\n"
    "-o FILE is written atomically. --plot OUT.png|OUT.svg also draws each state against its\n"
    "linear model (with --linear) in gnuplot, as `aerolin plot --what time` does.\n"
    "Point and trim options as for linearize (aerolin linearize\n"
    "--help); --axes and --subsystem do not apply.\n";

typedef struct sim_opts {
    const char **inputs, **limits;
    int ninputs, nlimits, linear, stats;
    const char *duration, *dt, *rtol, *atol, *table_margin, *plot;
} sim_opts;

static int take_option(void *ud, const char *opt, const char *val, int *used)
{
    sim_opts *o = ud;
    const char **slot = !strcmp(opt, "--duration") ? &o->duration
                        : !strcmp(opt, "--dt")     ? &o->dt
                        : !strcmp(opt, "--rtol")   ? &o->rtol
                        : !strcmp(opt, "--atol")   ? &o->atol
                        : !strcmp(opt, "--table-margin") ? &o->table_margin
                        : !strcmp(opt, "--plot")   ? &o->plot
                                                   : NULL;
    if (!strcmp(opt, "--linear") || !strcmp(opt, "--stats")) {
        *(!strcmp(opt, "--linear") ? &o->linear : &o->stats) = 1;
        return 1;
    }
    int list = !strcmp(opt, "--input") || !strcmp(opt, "--limit");
    if (!slot && !list)
        return 0;
    if (!val) {
        fprintf(stderr, "aerolin simulate: option %s needs a value (see aerolin simulate --help)\n", opt);
        return -1;
    }
    *used = 1;
    if (slot)
        *slot = val;
    else if (!strcmp(opt, "--input"))
        o->inputs[o->ninputs++] = val;
    else
        o->limits[o->nlimits++] = val;
    return 1;
}

/* A number, optionally with a deg suffix (converted to rad); [b, e). 0 on success. */
static int parse_value(const char *b, const char *e, double *value)
{
    size_t n = (size_t)(e - b);
    int deg = n > 3 && !memcmp(e - 3, "deg", 3);
    char buf[64];
    if (n - (deg ? 3 : 0) >= sizeof buf)
        return -1;
    memcpy(buf, b, n - (deg ? 3 : 0));
    buf[n - (deg ? 3 : 0)] = '\0';
    if (aerolin_parse_number(buf, value) != AEROLIN_OK || !isfinite(*value))
        return -1;
    if (deg)
        *value *= 3.14159265358979323846 / 180.0;
    return 0;
}

static int parse_text(const char *text, double *value)
{
    return parse_value(text, text + strlen(text), value);
}

/* --limit NAME=LO,HI (an empty bound is none). */
static int add_limit(const cli_flight *f, aerolin_sim *s, const char *text)
{
    const char *eq = strchr(text, '='), *comma = eq ? strchr(eq, ',') : NULL;
    double lo = -HUGE_VAL, hi = HUGE_VAL;
    char name[128];
    size_t len = eq ? (size_t)(eq - text) : 0;
    if (!eq || !comma || len == 0 || len >= sizeof name ||
        (comma > eq + 1 && parse_value(eq + 1, comma, &lo)) ||
        (comma[1] && parse_text(comma + 1, &hi)))
        return cli_flight_usage_error(f, "bad --limit '%s' (expected NAME=LO,HI; a bound may be "
                                         "empty, numbers with an optional deg suffix)", text);
    memcpy(name, text, len);
    name[len] = '\0';
    if (aerolin_sim_set_limit(s, name, lo, hi) != AEROLIN_OK) {
        fprintf(stderr, "aerolin simulate: --limit %s: %s\n", text, aerolin_sim_message(s));
        return CLI_EXIT_USAGE;
    }
    return 0;
}

/* Options into sim options and the simulator's signals and limits. */
static int configure(const cli_flight *f, const sim_opts *o, aerolin_sim *s, aerolin_sim_options *so)
{
    aerolin_sim_options_init(so);
    if (!o->duration || parse_text(o->duration, &so->duration) || !(so->duration > 0))
        return cli_flight_usage_error(f, "give --duration T (seconds, > 0)%s",
                                      o->duration ? "" : ": it is missing");
    if (o->dt && (parse_text(o->dt, &so->dt) || !(so->dt > 0) || so->duration / so->dt > 1e7))
        return cli_flight_usage_error(f, "bad --dt '%s' (seconds, > 0, at most 10^7 samples)", o->dt);
    if (o->rtol && (parse_text(o->rtol, &so->rtol) || !(so->rtol > 0 && so->rtol < 1)))
        return cli_flight_usage_error(f, "bad --rtol '%s' (a number in (0, 1))", o->rtol);
    if (o->atol && (parse_text(o->atol, &so->atol) || !(so->atol > 0)))
        return cli_flight_usage_error(f, "bad --atol '%s' (a number > 0)", o->atol);
    if (o->table_margin && parse_text(o->table_margin, &so->table_margin))
        return cli_flight_usage_error(f, "bad --table-margin '%s' (a number)", o->table_margin);
    if (o->ninputs == 0)
        fprintf(stderr, "aerolin simulate: note: no --input: the run starts at the point and "
                        "gets no signal\n");
    for (int i = 0; i < o->ninputs; i++)
        if (aerolin_sim_add_input(s, o->inputs[i]) != AEROLIN_OK) {
            fprintf(stderr, "aerolin simulate: %s\n", aerolin_sim_message(s));
            return CLI_EXIT_USAGE;
        }
    for (int i = 0; i < o->nlimits; i++) {
        int rc = add_limit(f, s, o->limits[i]);
        if (rc)
            return rc;
    }
    return 0;
}

/* The linear model's states and outputs at the nonlinear run's sample times: point values plus
 * the deviations of x' = xd0 + A dx + B du, y = C dx + D du (xd0 = 0 at a trim), du held over
 * each sample step. lin_x is rows x nx, lin_y rows x ny (column-major). */
static int linear_run(const cli_flight *f, const aerolin_sim *s, const aerolin_sim_result *r,
                      double dt, double *lin_x, double *lin_y)
{
    const aerolin_linear *l = &f->lin;
    int nx = l->nx, nu = l->nu, ny = l->ny, nb = nu + nx;
    /* the point's constant xdot as nx more inputs held at 1: B_aug = [B I], D_aug = [D 0] */
    double *B = calloc((size_t)nx * (size_t)nb, sizeof *B), *D = calloc((size_t)(ny ? ny : 1) * (size_t)nb, sizeof *D);
    double *dx = calloc((size_t)nx * 2, sizeof *dx), *du = calloc((size_t)nb + 1, sizeof *du);
    double *dy = calloc((size_t)ny + 1, sizeof *dy);
    aerolin_lsim *ls = aerolin_lsim_create(nx, nb, ny);
    int rc = B && D && dx && du && dy && ls ? AEROLIN_OK : AEROLIN_ERR_NOMEM;
    if (rc == AEROLIN_OK) {
        memcpy(B, l->B, sizeof(double) * (size_t)nx * (size_t)nu);
        for (int i = 0; i < nx; i++)
            B[i + (size_t)(nu + i) * (size_t)nx] = 1.0;
        if (ny)
            memcpy(D, l->D, sizeof(double) * (size_t)ny * (size_t)nu);
        rc = aerolin_lsim_discretize(ls, l->A, B, ny ? l->C : NULL, ny ? D : NULL, dt);
    }
    for (int k = 0; rc == AEROLIN_OK && k < r->rows; k++) {
        aerolin_sim_input_deviation(s, r->data[k], du);
        for (int i = 0; i < nx; i++)
            du[nu + i] = l->xd[i];
        if ((rc = aerolin_lsim_step(ls, dx, du, dx + nx, ny ? dy : NULL)) != AEROLIN_OK)
            break;
        for (int i = 0; i < nx; i++) {
            lin_x[k + (size_t)i * (size_t)r->rows] = l->x[i] + dx[i];
            dx[i] = dx[nx + i];
        }
        for (int i = 0; i < ny; i++)
            lin_y[k + (size_t)i * (size_t)r->rows] = l->y[i] + dy[i];
    }
    aerolin_lsim_free(ls);
    free(B), free(D), free(dx), free(du), free(dy);
    return rc;
}

static int find_in(const char *const *names, int n, const char *name)
{
    for (int i = 0; i < n; i++)
        if (!strcmp(names[i], name))
            return i;
    return -1;
}

/* Column labels: the result's, an output named like a state, an input or t prefixed y_, then
 * NAME_linear for every state and output. Strings allocated in *owned (freed by the caller). */
static int label_columns(const aerolin_model *m, const aerolin_sim_result *r, int linear,
                         const char **names, const char **units, char **owned)
{
    int nx = m->nx, ny = m->ny, c = r->cols, n = 0;
    for (int i = 0; i < r->cols; i++)
        names[i] = r->col_names[i], units[i] = r->col_units[i];
    for (int i = 0; i < ny; i++) {
        const char *name = m->output_names[i];
        if (strcmp(name, "t") && find_in(m->state_names, nx, name) < 0 &&
            find_in(m->input_names, m->nu, name) < 0)
            continue;
        if (!(owned[n] = malloc(strlen(name) + 3)))
            return -1;
        sprintf(owned[n], "y_%s", name);
        names[r->col_output + i] = owned[n++];
    }
    for (int i = 0; linear && i < nx + ny; i++) {
        const char *base = names[1 + i]; /* states then outputs: columns 1 .. nx + ny */
        if (!(owned[n] = malloc(strlen(base) + 8)))
            return -1;
        sprintf(owned[n], "%s_linear", base);
        names[c + i] = owned[n++];
        units[c + i] = units[1 + i];
    }
    return 0;
}

/* The document: the time table 'simulation' and the table 'solver' (what CVODE did), to path
 * (NULL: stdout). */
static int write_document(const cli_flight *f, const aerolin_sim_result *r, int format,
                          const char *path, const double *data, int cols, const char **names,
                          const char **units)
{
    static const char *const solver_cols[] = {"t_end", "steps", "rhs_evals", "jac_evals",
                                              "lin_setups", "newton_iters", "error_test_fails",
                                              "conv_fails", "restarts", "model_f_calls",
                                              "model_jac_calls"};
    double solver[11] = {r->t_end, (double)r->steps, (double)r->rhs_evals, (double)r->jac_evals,
                         (double)r->lin_setups, (double)r->newton_iters,
                         (double)r->error_test_fails, (double)r->conv_fails, (double)r->restarts,
                         (double)r->model_f_calls, (double)r->model_jac_calls};
    char description[200];
    snprintf(description, sizeof description, "nonlinear simulation (CVODE BDF) from %s%s",
             f->trim ? "the trim" : "the point", r->stop == AEROLIN_SIM_DONE ? "" : ", stopped early");
    const aerolin_table tables[2] = {
        {"simulation", description, r->rows, cols, data, NULL, names, NULL, units},
        {"solver", "what SUNDIALS CVODE did in the run", 1, 11, solver, NULL, solver_cols, NULL, NULL},
    };
    aerolin_document doc = {f->lin.model->name, "simulate", 2, tables};
    char err[256] = "";
    int st = aerolin_document_write(&doc, format, path, err, sizeof err);
    return st == AEROLIN_OK ? 0 : cli_flight_status(f, st, err);
}

static void print_stats(const aerolin_sim_result *r)
{
    fprintf(stderr,
            "aerolin simulate: CVODE: %ld steps, %ld f evaluations, %ld Jacobian evaluations, %ld "
            "factorisations, %ld Newton iterations, %ld error-test and %ld convergence failures, "
            "%ld restarts; model: %ld f and %ld jac calls; reached t = %g s\n",
            r->steps, r->rhs_evals, r->jac_evals, r->lin_setups, r->newton_iters,
            r->error_test_fails, r->conv_fails, r->restarts, r->model_f_calls, r->model_jac_calls,
            r->t_end);
}

/* A run that ended before --duration (its rows are written): what stopped it, exit 1. */
static int stopped(const aerolin_sim_result *r, int status)
{
    const char *why = r->stop == AEROLIN_SIM_NONFINITE ? "a non-finite value"
                      : r->stop == AEROLIN_SIM_LIMIT   ? "a limit"
                                                       : "the integrator";
    fprintf(stderr, "aerolin simulate: stopped by %s (%s), %d rows written: %s\n", why,
            aerolin_status_name(status) ? aerolin_status_name(status) : "?", r->rows, r->message);
    return status < 0 ? CLI_EXIT_USAGE : CLI_EXIT_FAIL;
}

/* --plot OUT: the states against their linear model, drawn from the CSV document (-o FILE when
 * that is the CSV, else the document written again to a temporary). */
static int plot_states(const cli_flight *f, const sim_opts *o, const aerolin_sim_result *r,
                       int format, const double *data, int cols, const char **names,
                       const char **units)
{
    const aerolin_model *m = f->lin.model;
    size_t len = 1;
    for (int i = 0; i < m->nx; i++)
        len += strlen(m->state_names[i]) + 1;
    char *states = malloc(len), tmp[4096];
    if (!states) {
        fprintf(stderr, "aerolin simulate: out of memory\n");
        return CLI_EXIT_FAIL;
    }
    states[0] = '\0';
    for (int i = 0; i < m->nx; i++)
        strcat(strcat(states, i ? "," : ""), m->state_names[i]);
    cli_plot_request req = {.cmd = "simulate", .output = o->plot, .what = "time", .y = states};
    int own = format != AEROLIN_FORMAT_CSV || !f->output || !strcmp(f->output, "-");
    int rc = own ? cli_plot_temporary("simulate", tmp, sizeof tmp) : 0, made = own && !rc;
    if (made)
        rc = write_document(f, r, AEROLIN_FORMAT_CSV, tmp, data, cols, names, units);
    req.input = own ? tmp : f->output;
    if (!rc)
        rc = cli_plot_render(&req);
    if (made)
        remove(tmp);
    free(states);
    return rc;
}

/* Runs the simulation (and the linear model) and writes the table. */
static int run(cli_flight *f, const sim_opts *o, int format)
{
    aerolin_sim *s = aerolin_sim_create(f->ws);
    if (!s)
        return cli_flight_status(f, AEROLIN_ERR_NOMEM, aerolin_ws_message(f->ws));
    aerolin_sim_options so;
    int rc = configure(f, o, s, &so);
    aerolin_sim_result r;
    int st = rc ? AEROLIN_OK : aerolin_sim_run(s, f->lin.x, f->lin.u, f->lin.p, &so, &r);
    if (!rc && st != AEROLIN_OK && r.rows == 0)
        rc = cli_flight_status(f, st, aerolin_sim_message(s));
    if (!rc) {
        const aerolin_model *m = f->lin.model;
        int extra = o->linear ? m->nx + m->ny : 0, cols = r.cols + extra;
        double *data = malloc(sizeof(double) * (size_t)r.rows * (size_t)cols + 1);
        const char **names = calloc((size_t)cols * 2, sizeof *names);
        char **owned = calloc((size_t)(m->ny + extra) + 1, sizeof *owned);
        if (!data || !names || !owned ||
            label_columns(m, &r, o->linear, names, names + cols, owned)) {
            fprintf(stderr, "aerolin simulate: out of memory\n");
            rc = CLI_EXIT_FAIL;
        } else {
            memcpy(data, r.data, sizeof(double) * (size_t)r.rows * (size_t)r.cols);
            double *lx = data + (size_t)r.rows * (size_t)r.cols, *ly = lx + (size_t)r.rows * (size_t)m->nx;
            int ls = o->linear ? linear_run(f, s, &r, so.dt, lx, ly) : AEROLIN_OK;
            if (ls != AEROLIN_OK)
                rc = cli_flight_status(f, ls, "the linear model could not be discretised at --dt");
            else
                rc = write_document(f, &r, format, f->output, data, cols, names, names + cols);
            if (!rc && o->plot && r.rows > 0)
                rc = plot_states(f, o, &r, format, data, cols, names, names + cols);
        }
        if (o->stats)
            print_stats(&r);
        if (!rc && st != AEROLIN_OK)
            rc = stopped(&r, st);
        for (int i = 0; owned && owned[i]; i++)
            free(owned[i]);
        free(owned), free(names), free(data);
    }
    aerolin_sim_free(s);
    return rc;
}

int cli_simulate(int argc, char **argv)
{
    sim_opts o = {0};
    o.inputs = calloc((size_t)argc + 1, sizeof *o.inputs);
    o.limits = calloc((size_t)argc + 1, sizeof *o.limits);
    if (!o.inputs || !o.limits) {
        free(o.inputs), free(o.limits);
        fprintf(stderr, "aerolin simulate: out of memory\n");
        return CLI_EXIT_FAIL;
    }
    int format_given = 0;
    for (int i = 0; i < argc; i++)
        format_given |= !strcmp(argv[i], "--format");
    cli_flight f;
    int format = AEROLIN_FORMAT_CSV;
    int rc = cli_flight_parse(&f, "simulate", argc, argv, take_option, &o);
    if (!rc && format_given && aerolin_format_parse(f.format, &format) != AEROLIN_OK)
        rc = cli_flight_usage_error(&f, "unknown format '%s' (csv, json, m, mat or text)", f.format);
    if (!rc && format == AEROLIN_FORMAT_MAT && (!f.output || !strcmp(f.output, "-")))
        rc = cli_flight_usage_error(&f, "--format mat needs -o FILE%s", "");
    if (!rc && (f.axes != AEROLIN_AXES_BODY || f.subsystem != AEROLIN_SUB_FULL))
        rc = cli_flight_usage_error(&f, "the simulation is of the model's own states: --axes and "
                                        "--subsystem do not apply%s", "");
    if (!rc && o.plot)
        rc = cli_plot_check_output("simulate", o.plot);
    if (!rc && !o.duration) /* before the model is loaded: the rest needs its names */
        rc = cli_flight_usage_error(&f, "give --duration T (seconds, > 0)%s", "");
    if (!rc)
        rc = cli_flight_setup(&f);
    if (!rc) {
        flight_warnings_print_text(&f.fw, stderr); /* stdout holds only the table */
        rc = run(&f, &o, format);
    }
    cli_flight_free(&f);
    free(o.inputs), free(o.limits);
    return rc;
}
