/* flight.c - the flight subcommands of `aerolin`: linearize (at a point or a trim), trim and modes. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "flight_warnings.h"

enum { CMD_LINEARIZE, CMD_TRIM, CMD_MODES };
static const char *const command_names[] = {"linearize", "trim", "modes"};

#define TRIM_CONDITIONS_HELP                                                                  \
    "Trim conditions: V airspeed (required); gamma flight-path angle (default 0);\n"         \
    "bank or turn_rate (turn: exactly one); n (load factor) or pitch_rate (pullup:\n"         \
    "exactly one); rho density and h altitude, which set the model's parameter of\n"          \
    "that name. Model units; angles in rad or with a deg suffix (bank=30deg).\n"              \
    "Refused up front (exit 2): V <= 0, |gamma| or |bank| >= 90 deg, rho <= 0.\n"          \
    "Numbers are decimal ([sign]digits[.digits][e[sign]digits]; no hex/inf/nan).\n"        \
    "When a trim is asked for, --set NAME=VALUE is a trim condition if NAME is a\n"           \
    "condition name and not a state, input or parameter of the model (rho and h are\n"        \
    "conditions either way); otherwise it sets that variable of the starting point\n"         \
    "(a fixed value, or the initial guess of a free variable). --cond NAME=VALUE is\n"        \
    "always a condition, for a model that has a variable named like one.\n"

const char cli_usage_linearize[] =
    "usage: aerolin linearize MODEL [--point NAME] [--set NAME=VALUE ...]\n"
    "                         [--trim KIND [--cond NAME=VALUE ...] [trim options]]\n"
    "                         [--trim-problem NAME]\n"
    "                         [--axes body|stability]\n"
    "                         [--subsystem full|longitudinal|lateral] [--format text|json]\n"
    "\n"
    "Generates MODEL, compiles it with the system C compiler ($CC, default cc),\n"
    "loads it and linearises it: at an operating point (the model's first named\n"
    "point unless --point names another, with --set overriding states, inputs and\n"
    "parameters) or, with --trim, at the equilibrium found from that point.\n"
    "Implicit der() terms are resolved, then A = (I - df/dxdot)^-1 df/dx,\n"
    "B = (I - df/dxdot)^-1 df/du, C, D, the model's named derivatives and the\n"
    "flight-mechanics derivatives (X_u ... N'_dr, CL_alpha ...); JSON adds the\n"
    "trim report and the modes.\n"
    "  --point NAME      named operating point (with --trim: the initial guess)\n"
    "  --set NAME=VALUE  set a state, input or parameter (repeatable); with\n"
    "                    --trim it may also be a trim condition (below)\n"
    "  --allow-unused    let --set change a parameter no equation uses (else an\n"
    "                    error: it would change nothing)\n"
    "  --trim-problem NAME  trim first, to the model file's `trim NAME { ... }`\n"
    "                    (also spelt --problem; --set and --cond override its values\n"
    "                    and conditions, --free/--xdot/--target add to it)\n"
    "  --trim KIND       trim first: level, turn, pullup or general; the trim\n"
    "                    options --cond, --free, --xdot, --target, --tolerance,\n"
    "                    --max-iter and --verbose are those of `aerolin trim --help`\n"
    "  --axes AXES       body (default) or stability: the axes of A, B, C, of the\n"
    "                    point's u v w and p q r, and of the derivatives\n"
    "  --subsystem SYS   whose modes the JSON lists: full (default), longitudinal\n"
    "                    [u w q theta] or lateral [v p r phi]\n"
    "  --format FORMAT   text (default) or json (schema 3, docs/json.md)\n"
    "\n"
    "Warnings (a \"warning: \" line first in text, the \"warnings\" array in JSON;\n"
    "they never change the exit status): the point is not an equilibrium (some\n"
    "|der(s)| above 1e-6 in s's unit per second, the trim's own tolerance); a trim\n"
    "from the model's first point keeps that point's values of variables it does\n"
    "not free; a parameter no equation uses.\n"
    "Text reports print a value below 1e-12 times the largest of its column as 0\n"
    "(rounding noise, e.g. M_u = 2.4e-21); JSON keeps every exact double.\n"
    "\n" TRIM_CONDITIONS_HELP
    "\n"
    "Exit status: 0; 1 if generation, the trim or the linearisation failed (a failed\n"
    "trim is never linearised: in text nothing on stdout, in JSON the trim document\n"
    "of `aerolin trim --format json`); 2 for a bad command line (unknown option,\n"
    "kind or name, malformed value, a condition outside its domain, --set of an\n"
    "unused parameter without --allow-unused).\n";

const char cli_usage_trim[] =
    "usage: aerolin trim MODEL --kind level|turn|pullup [--set NAME=VALUE ...]\n"
    "                    [--cond NAME=VALUE ...] [--free NAME[LO,HI] ...]\n"
    "                    [--xdot STATE[=VALUE] ...] [--target NAME=VALUE ...]\n"
    "                    [--tolerance EQ=TOL ...] [--point NAME] [--max-iter N]\n"
    "                    [--verbose] [--format text|json]\n"
    "       aerolin trim MODEL --free NAME[LO,HI] ... --xdot STATE ... [--target ...]\n"
    "       aerolin trim MODEL --problem NAME [--set ...] [--cond ...] [...]\n"
    "\n"
    "Finds an equilibrium of MODEL by Newton's method (Levenberg-Marquardt when far\n"
    "away) on the generated Jacobians, starting from the model's first named point\n"
    "(or --point NAME) with the --set variables applied, and prints the report:\n"
    "iterations, condition number, free variables, residual of every equation.\n"
    "Kinds (--kind, also spelt --trim):\n"
    "  level    steady wings-level flight at V and gamma (climbing or descending):\n"
    "           frees u w theta thrust de [v phi da dr]; der(u w q) = 0, V, gamma\n"
    "           [der(v p r) = 0, beta = 0]\n"
    "  turn     steady coordinated turn at V, gamma and bank or turn_rate: also\n"
    "           frees p q r; der(phi) = der(theta) = 0\n"
    "  pullup   the instant of a symmetric pull-up at V, gamma and n or pitch_rate\n"
    "  general  only what --free, --xdot and --target give (the default when they\n"
    "           appear without --kind); as many equations as free variables\n"
    "  --problem NAME      the model file's trim problem `trim NAME { ... }`: its\n"
    "                      kind and conditions, or free variables and equations;\n"
    "                      its values go into the starting point before --set;\n"
    "                      --set/--cond conditions override its conditions\n"
    "  --set NAME=VALUE    a trim condition or a starting-point variable (below)\n"
    "  --cond NAME=VALUE   a trim condition\n"
    "  --free NAME[LO,HI]  a free variable (state, input or parameter) with optional\n"
    "                      bounds (either may be empty: thrust[0,]); for a variable\n"
    "                      the kind frees already, sets its bounds\n"
    "  --xdot STATE[=VALUE]  the equation der(STATE) = VALUE (default 0)\n"
    "  --target NAME=VALUE   the equation NAME = VALUE: an output of the model, or V,\n"
    "                      alpha, beta, gamma, turn_rate computed from the states\n"
    "  --point NAME        starting point (default: the model's first named point)\n"
    "  --tolerance EQ=TOL  absolute tolerance of EQ's residual, in its unit\n"
    "  --max-iter N        iteration limit (default 100)\n"
    "  --allow-unused      let --set change a parameter no equation uses\n"
    "  --verbose           one line per iteration on stderr\n"
    "  --format FORMAT     text (default) or json: {\"schema\", \"model\", \"point_name\",\n"
    "                      \"point\", \"trim\", \"warnings\"} as in docs/json.md\n"
    "Warnings as for `aerolin linearize --help` (a trim started from the model's\n"
    "first point that keeps some of its values; unused parameters).\n"
    "\n" TRIM_CONDITIONS_HELP
    "\n"
    "Exit status: 0 converged (every residual within its tolerance, e.g. 1e-6\n"
    "ft/s^2 for der(u), and small relative to its scale); 1 the trim failed (the\n"
    "report is printed; the message names the equation that did not vanish);\n"
    "2 bad command line (unknown option, kind or name, more equations than free\n"
    "variables).\n";

const char cli_usage_modes[] =
    "usage: aerolin modes MODEL [--point NAME] [--set NAME=VALUE ...]\n"
    "                     [--trim KIND [trim options] | --trim-problem NAME]\n"
    "                     [--axes body|stability]\n"
    "                     [--subsystem full|longitudinal|lateral] [--vectors]\n"
    "                     [--format text|json]\n"
    "\n"
    "Linearises MODEL as `aerolin linearize` does (at a point, or with --trim at an\n"
    "equilibrium) and prints the modes of A, or of a 4x4 subsystem, in the style\n"
    "of MATLAB's damp: pole, damping ratio, natural frequency, period, time\n"
    "constant, time to half or to double amplitude, and the name: short period,\n"
    "phugoid, roll subsidence, spiral, Dutch roll (named from the eigenvectors), or\n"
    "the group and character of a mode that fits none (\"coupled oscillatory\"...).\n"
    "  --point, --set, --trim, --trim-problem and the trim options as for\n"
    "                    `aerolin linearize`\n"
    "  --axes AXES       body (default) or stability: the eigenvectors' axes (the\n"
    "                    eigenvalues are the same in both)\n"
    "  --subsystem SYS   full (default), longitudinal [u w q theta] or lateral\n"
    "                    [v p r phi]\n"
    "  --vectors         also each eigenvector relative to theta (longitudinal\n"
    "                    modes) or phi (lateral): magnitude, phase (deg), share\n"
    "  --format FORMAT   text (default) or json: the linearize document (schema 3)\n"
    "                    whose \"modes\" are those of --subsystem\n"
    "The header names the axes and their rotation from body axes (0 in body axes;\n"
    "in stability axes atan2(w, u) of the point) and the point's angle of attack.\n"
    "Warnings, the noise floor and the exit status as for `aerolin linearize`.\n";

/* ---- the command line ------------------------------------------------------------- */

enum { ITEM_SET, ITEM_COND, ITEM_FREE, ITEM_XDOT, ITEM_TARGET, ITEM_TOL };

typedef struct item {
    int what; /* ITEM_* */
    const char *text;
} item;

typedef struct flight_args {
    int cmd;
    const char *model, *point, *format;
    const char *problem; /* --problem NAME: the model file's trim problem */
    int kind;  /* aerolin_trim_kind, or -1: no trim asked for */
    int axes, subsystem, vectors, verbose, max_iterations;
    int allow_unused; /* --allow-unused: --set may change a parameter no equation uses */
    int nitems;
    item *items; /* --set, --cond, --free, --xdot, --target in command-line order */
} flight_args;

static int usage_error(const flight_args *a, const char *fmt, const char *arg)
{
    fprintf(stderr, "aerolin %s: ", command_names[a->cmd]);
    fprintf(stderr, fmt, arg);
    fprintf(stderr, " (see aerolin %s --help)\n", command_names[a->cmd]);
    return CLI_EXIT_USAGE;
}

static int parse_subsystem(const char *text)
{
    for (int k = AEROLIN_SUB_FULL; k <= AEROLIN_SUB_LATERAL; k++)
        if (strcmp(text, aerolin_subsystem_name(k)) == 0)
            return k;
    return -1;
}

/* Fills *a from argv; 0 or CLI_EXIT_USAGE after a message. */
static int parse_args(int cmd, int argc, char **argv, flight_args *a)
{
    *a = (flight_args){.cmd = cmd, .format = "text", .kind = -1};
    a->items = calloc((size_t)argc + 1, sizeof *a->items);
    if (!a->items) {
        fprintf(stderr, "aerolin: out of memory\n");
        return CLI_EXIT_FAIL;
    }
    int want_trim = 0;
    for (int i = 0; i < argc; i++) {
        const char *opt = argv[i], *val = i + 1 < argc ? argv[i + 1] : NULL;
        int takes_value = 1, what = -1;
        if (!strcmp(opt, "--set"))
            what = ITEM_SET;
        else if (!strcmp(opt, "--cond"))
            what = ITEM_COND;
        else if (!strcmp(opt, "--free"))
            what = ITEM_FREE;
        else if (!strcmp(opt, "--xdot"))
            what = ITEM_XDOT;
        else if (!strcmp(opt, "--target"))
            what = ITEM_TARGET;
        else if (!strcmp(opt, "--tolerance"))
            what = ITEM_TOL;
        if (what >= 0) {
            if (!val)
                return usage_error(a, "option %s needs a value", opt);
            a->items[a->nitems++] = (item){what, val};
            want_trim |= what != ITEM_SET;
        } else if (!strcmp(opt, "--point") && val) {
            a->point = val;
        } else if (!strcmp(opt, "--format") && val) {
            a->format = val;
            if (strcmp(val, "text") && strcmp(val, "json"))
                return usage_error(a, "unknown format '%s' (text or json)", val);
        } else if ((!strcmp(opt, "--problem") || !strcmp(opt, "--trim-problem")) && val) {
            a->problem = val;
        } else if ((!strcmp(opt, "--kind") || !strcmp(opt, "--trim")) && val) {
            a->kind = aerolin_trim_kind_from_name(val);
            if (a->kind < 0)
                return usage_error(a, "unknown trim kind '%s' (level, turn, pullup or general)",
                                   val);
        } else if (!strcmp(opt, "--axes") && val && cmd != CMD_TRIM) {
            if (aerolin_axes_parse(val, &a->axes) != AEROLIN_OK)
                return usage_error(a, "unknown axes '%s' (body or stability)", val);
        } else if (!strcmp(opt, "--subsystem") && val && cmd != CMD_TRIM) {
            a->subsystem = parse_subsystem(val);
            if (a->subsystem < 0)
                return usage_error(a, "unknown subsystem '%s' (full, longitudinal or lateral)",
                                   val);
        } else if (!strcmp(opt, "--max-iter") && val) {
            char *end;
            long n = strtol(val, &end, 10);
            if (*end || end == val || n < 1 || n > 100000)
                return usage_error(a, "bad --max-iter '%s' (a count from 1)", val);
            a->max_iterations = (int)n;
        } else {
            takes_value = 0;
            if (!strcmp(opt, "--verbose"))
                a->verbose = 1;
            else if (!strcmp(opt, "--allow-unused"))
                a->allow_unused = 1;
            else if (!strcmp(opt, "--vectors") && cmd == CMD_MODES)
                a->vectors = 1;
            else if (opt[0] == '-')
                return usage_error(a, "unknown or incomplete option '%s'", opt);
            else if (!a->model)
                a->model = opt;
            else
                return usage_error(a, "more than one model given ('%s')", opt);
        }
        i += takes_value;
    }
    if (!a->model)
        return usage_error(a, "no model file given%s", "");
    if (a->problem && a->kind >= 0)
        return usage_error(a, "--problem %s names the whole trim problem: it takes no --kind",
                           a->problem);
    /* The problem's kind is known once the model is loaded (resolve_problem);
     * until then it counts as a trim. */
    if (a->problem)
        a->kind = AEROLIN_TRIM_GENERAL;
    if (a->kind < 0 && want_trim)
        a->kind = AEROLIN_TRIM_GENERAL;
    if (cmd == CMD_TRIM && a->kind < 0)
        return usage_error(a, "nothing to trim: give --kind%s, --problem NAME or "
                              "--free/--xdot/--target", " level|turn|pullup");
    for (int k = 0; k < a->nitems; k++)
        if (a->kind < 0 && a->items[k].what == ITEM_COND)
            return usage_error(a, "--cond %s needs a trim (--trim KIND)", a->items[k].text);
    return 0;
}

/* ---- the starting point and the trim problem ------------------------------------ */

/* Condition names --set may mean (the aliases phi and q are states: only --cond takes them). */
static const char *const condition_names[] = {"V", "gamma", "bank", "turn_rate", "n",
                                              "load_factor", "pitch_rate", "rho", "h"};

static int is_condition_for_set(const aerolin_model *m, const char *name)
{
    for (size_t k = 0; k < sizeof condition_names / sizeof condition_names[0]; k++)
        if (strcmp(name, condition_names[k]) == 0)
            return !strcmp(name, "rho") || !strcmp(name, "h") ||
                   aerolin_find_name(m, name, NULL, NULL) != AEROLIN_OK;
    return 0;
}

/* Splits "name = value" into name (trimmed, at most size-1 chars) and the value text. */
static const char *split_assignment(const char *text, char *name, size_t size)
{
    const char *eq = strchr(text, '=');
    if (!eq)
        return NULL;
    const char *b = text, *e = eq;
    while (b < e && (*b == ' ' || *b == '\t'))
        b++;
    while (e > b && (e[-1] == ' ' || e[-1] == '\t'))
        e--;
    if (e == b || (size_t)(e - b) >= size)
        return NULL;
    memcpy(name, b, (size_t)(e - b));
    name[e - b] = '\0';
    return eq + 1;
}

/* A condition value: a decimal number (aerolin_parse_number), optionally followed by "deg"
 * (converted to rad). 1, 0 if malformed, -1 if out of range. */
static int parse_condition_value(const char *text, double *value)
{
    size_t n = strlen(text);
    while (n > 0 && (text[n - 1] == ' ' || text[n - 1] == '\t'))
        n--;
    int deg = n >= 3 && !strncmp(text + n - 3, "deg", 3);
    char *num = malloc(n + 1);
    if (!num)
        return 0;
    memcpy(num, text, n - (deg ? 3 : 0));
    num[n - (deg ? 3 : 0)] = '\0';
    double v;
    int st = aerolin_parse_number(num, &v);
    free(num);
    if (st != AEROLIN_OK)
        return isinf(v) ? -1 : 0;
    if (deg)
        v *= 3.14159265358979323846 / 180.0;
    *value = v;
    return 1;
}

static int set_condition(const flight_args *a, aerolin_trim_condition *c, const char *text)
{
    char name[64];
    const char *value_text = split_assignment(text, name, sizeof name);
    double v;
    int ok = value_text ? parse_condition_value(value_text, &v) : 0;
    if (ok < 0)
        return usage_error(a, "trim condition '%.80s': the value is out of range (beyond "
                              "+-1.8e308)", text);
    if (!ok)
        return usage_error(a, "bad trim condition '%.80s' (expected NAME=VALUE, VALUE a decimal "
                              "number, angles in rad or with a deg suffix)", text);
    if (a->kind == AEROLIN_TRIM_GENERAL)
        return usage_error(a, "the trim condition '%s' needs --trim level, turn or pullup (the "
                              "general form takes --target NAME=VALUE)", text);
    if (aerolin_trim_condition_set(c, name, v) != AEROLIN_OK)
        return usage_error(a, "unknown trim condition '%s' (V, gamma, bank, turn_rate, n, "
                              "load_factor, pitch_rate, rho, h)", name);
    return 0;
}

/* Exit status for a runtime status, after printing the message. */
static int report_status(const flight_args *a, int status, const char *message)
{
    fprintf(stderr, "aerolin %s: %s: %s\n", command_names[a->cmd], aerolin_status_string(status),
            message && *message ? message : "(no details)");
    return status < 0 ? CLI_EXIT_USAGE : CLI_EXIT_FAIL;
}

/* --problem NAME: the kind becomes the problem's (so that --set knows its conditions). */
static int resolve_problem(flight_args *a, const aerolin_model *m)
{
    if (!a->problem)
        return 0;
    const aerolin_trim_problem *tp = aerolin_trim_problem_find(m, a->problem);
    if (!tp) {
        fprintf(stderr, "aerolin %s: unknown trim problem '%s' (model %s ", command_names[a->cmd],
                a->problem, m->name);
        int n = m->abi_version >= 3 ? m->ntrims : 0;
        if (n == 0)
            fprintf(stderr, "declares none)\n");
        for (int k = 0; k < n; k++)
            fprintf(stderr, "%s%s%s", k ? ", " : "has: ", m->trims[k].name, k + 1 < n ? "" : ")\n");
        return CLI_EXIT_USAGE;
    }
    a->kind = tp->kind;
    return 0;
}

static int is_unused_parameter(const cli_model *lm, const char *name)
{
    for (int k = 0; k < lm->nunused_params; k++)
        if (strcmp(lm->unused_params[k], name) == 0)
            return 1;
    return 0;
}

/* Applies the point, the trim problem's values and the --set variables; collects the
 * trim conditions. */
static int start_point(const flight_args *a, const cli_model *lm, aerolin_ws *ws,
                       aerolin_trim_condition *cond)
{
    const aerolin_model *m = aerolin_ws_model(ws);
    int st = AEROLIN_OK;
    if (a->point)
        st = aerolin_ws_use_point(ws, a->point);
    else if (m->npoints > 0)
        st = aerolin_ws_apply_point(ws, &m->points[0]);
    if (st == AEROLIN_OK && a->problem)
        st = aerolin_ws_use_trim_values(ws, a->problem);
    if (st != AEROLIN_OK)
        return report_status(a, st, aerolin_ws_message(ws));
    aerolin_trim_condition_init(cond);
    for (int k = 0; k < a->nitems; k++) {
        const item *it = &a->items[k];
        char name[64];
        int rc = 0;
        if (it->what == ITEM_COND ||
            (it->what == ITEM_SET && a->kind >= 0 &&
             split_assignment(it->text, name, sizeof name) && is_condition_for_set(m, name))) {
            rc = set_condition(a, cond, it->text);
        } else if (it->what == ITEM_SET) {
            /* Setting what no equation reads would change nothing, silently. */
            if (!a->allow_unused && split_assignment(it->text, name, sizeof name) &&
                is_unused_parameter(lm, name))
                return usage_error(a, "parameter '%s' is not used by any equation; "
                                      "--allow-unused to set it anyway", name);
            st = aerolin_ws_set_assignment(ws, it->text);
            if (st != AEROLIN_OK)
                rc = report_status(a, st, aerolin_ws_message(ws));
            if (st == AEROLIN_ERR_UNKNOWN && a->kind < 0 &&
                split_assignment(it->text, name, sizeof name) && is_condition_for_set(m, name))
                fprintf(stderr, "  ('%s' is a trim condition: add --trim level, turn or pullup)\n",
                        name);
        }
        if (rc)
            return rc;
    }
    return 0;
}

/* --free NAME[LO,HI]: a new free variable, or new bounds for one the kind frees. */
static int add_free(aerolin_trim *t, const char *spec)
{
    const char *open = strchr(spec, '[');
    if (!open)
        return aerolin_trim_add_free_spec(t, spec);
    char name[128];
    size_t n = (size_t)(open - spec);
    while (n > 0 && spec[n - 1] == ' ')
        n--;
    const char *comma = strchr(open, ','), *close = strchr(open, ']');
    if (n == 0 || n >= sizeof name || !comma || !close || comma > close || close[1] != '\0')
        return aerolin_trim_add_free_spec(t, spec); /* its message says what is wrong */
    memcpy(name, spec, n);
    name[n] = '\0';
    char lo_text[64], hi_text[64];
    size_t nl = (size_t)(comma - open - 1), nh = (size_t)(close - comma - 1);
    if (nl >= sizeof lo_text || nh >= sizeof hi_text)
        return aerolin_trim_add_free_spec(t, spec);
    memcpy(lo_text, open + 1, nl);
    lo_text[nl] = '\0';
    memcpy(hi_text, comma + 1, nh);
    hi_text[nh] = '\0';
    double lo = -HUGE_VAL, hi = HUGE_VAL;
    if (strspn(lo_text, " ") != nl && aerolin_parse_number(lo_text, &lo) != AEROLIN_OK)
        return aerolin_trim_add_free_spec(t, spec);
    if (strspn(hi_text, " ") != nh && aerolin_parse_number(hi_text, &hi) != AEROLIN_OK)
        return aerolin_trim_add_free_spec(t, spec);
    int st = aerolin_trim_set_bounds(t, name, lo, hi);
    return st == AEROLIN_ERR_UNKNOWN ? aerolin_trim_add_free_spec(t, spec) : st;
}

/* --xdot STATE or STATE=VALUE: 0 and the state's name and target, or -1 if malformed. */
static int parse_xdot(const char *text, char *name, size_t size, double *target)
{
    const char *value = split_assignment(text, name, size);
    *target = 0.0;
    if (!value) {
        if (strchr(text, '=') || strlen(text) >= size)
            return -1;
        strcpy(name, text);
        return 0;
    }
    return aerolin_parse_number(value, target) == AEROLIN_OK ? 0 : -1;
}

/* Sets up and solves the trim. 0 with *report filled (status 0), or an exit status. */
static int run_trim(const flight_args *a, aerolin_trim *t, const aerolin_trim_condition *cond,
                    aerolin_trim_report *report, int *solved)
{
    aerolin_ws *ws = aerolin_trim_ws(t);
    int st = AEROLIN_OK;
    *solved = 0;
    if (a->problem)
        st = aerolin_trim_setup_named(t, a->problem, cond);
    else if (a->kind != AEROLIN_TRIM_GENERAL)
        st = aerolin_trim_setup(t, a->kind, cond);
    for (int k = 0; st == AEROLIN_OK && k < a->nitems; k++) {
        const item *it = &a->items[k];
        if (it->what == ITEM_FREE)
            st = add_free(t, it->text);
        else if (it->what == ITEM_XDOT) {
            char name[128];
            double target;
            if (parse_xdot(it->text, name, sizeof name, &target) != 0)
                return usage_error(a, "bad --xdot '%.80s' (expected STATE or STATE=VALUE, VALUE "
                                      "a decimal number)", it->text);
            st = aerolin_trim_add_xdot(t, name, target);
        }
        else if (it->what == ITEM_TARGET)
            st = aerolin_trim_add_equation(t, it->text);
    }
    /* After every equation exists (those of the kind and of --xdot/--target). */
    for (int k = 0; st == AEROLIN_OK && k < a->nitems; k++) {
        const item *it = &a->items[k];
        char name[128];
        const char *value = it->what == ITEM_TOL ? split_assignment(it->text, name, sizeof name)
                                                  : NULL;
        double tol;
        if (it->what != ITEM_TOL)
            continue;
        if (!value || aerolin_parse_number(value, &tol) != AEROLIN_OK)
            return usage_error(a, "bad --tolerance '%.80s' (expected EQUATION=TOLERANCE, e.g. "
                                  "der(u)=1e-4)", it->text);
        st = aerolin_trim_set_tolerance(t, name, tol);
    }
    if (st != AEROLIN_OK)
        return report_status(a, st, aerolin_ws_message(ws));
    aerolin_trim_options opts;
    aerolin_trim_options_init(&opts);
    if (a->max_iterations > 0)
        opts.max_iterations = a->max_iterations;
    if (a->verbose)
        opts.log = stderr;
    st = aerolin_trim_solve(t, &opts, report);
    *solved = 1;
    if (st != AEROLIN_OK)
        return report_status(a, st, report->message && *report->message
                                        ? report->message : aerolin_ws_message(ws));
    return 0;
}

/* ---- output -------------------------------------------------------------------------- */


static void json_point_entries(FILE *out, int *first, const char *const *names, const double *v,
                               int n)
{
    for (int i = 0; i < n; i++) {
        fputs(*first ? "\n    " : ",\n    ", out);
        *first = 0;
        aerolin_print_json_string(names[i], out);
        fprintf(out, ": %.17g", v[i]);
    }
}

/* The trim document of `aerolin trim --format json` (docs/json.md); also what linearize and
 * modes print in JSON when their trim failed. */
static int print_trim_document(aerolin_ws *ws, const aerolin_trim_report *r,
                               const flight_warnings *fw, FILE *out)
{
    const aerolin_model *m = aerolin_ws_model(ws);
    fputs("{\n  \"schema\": 3,\n  \"model\": ", out);
    aerolin_print_json_string(m->name, out);
    fputs(",\n  \"point_name\": ", out);
    if (aerolin_ws_point_name(ws))
        aerolin_print_json_string(aerolin_ws_point_name(ws), out);
    else
        fputs("null", out);
    fputs(",\n  \"point\": {", out);
    int first = 1;
    json_point_entries(out, &first, m->state_names, aerolin_ws_x(ws), m->nx);
    json_point_entries(out, &first, m->input_names, aerolin_ws_u(ws), m->nu);
    json_point_entries(out, &first, m->param_names, aerolin_ws_p(ws), m->np);
    fputs(first ? "},\n  \"trim\": " : "\n  },\n  \"trim\": ", out);
    int st = aerolin_print_trim_json(r, out);
    fputs(",\n  \"warnings\": ", out);
    if (st == AEROLIN_OK)
        st = aerolin_print_warnings_json(fw->list, fw->n, out);
    fputs("\n}\n", out);
    if (st == AEROLIN_OK && (fflush(out) != 0 || ferror(out)))
        st = AEROLIN_ERR_IO;
    return st;
}

/* "trim level of model navion: 2 iterations, ..." and the free variables on one line. */
static void print_trim_line(const aerolin_trim_report *r, FILE *out)
{
    fprintf(out, "trim %s%s%s of model %s: %d iterations, max scaled residual %.3g\n",
            r->problem ? r->problem : "", r->problem ? ": " : "", aerolin_trim_kind_name(r->kind),
            r->model->name, r->iterations, r->max_scaled_residual);
    for (int k = 0; k < r->nwarnings; k++)
        fprintf(out, "  warning: %s\n", r->warnings[k]);
    fputc(' ', out);
    for (int j = 0; j < r->nfree; j++)
        fprintf(out, "%s %s = %.8g", j ? "," : "", r->free_names[j], r->free_value[j]);
    fputc('\n', out);
}

/* The linear model in the asked axes, its flight derivatives and modes, printed. */
static int print_linear(const flight_args *a, aerolin_ws *ws, aerolin_flight *fl,
                        const aerolin_linear *body, const aerolin_trim_report *trim,
                        const flight_warnings *fw)
{
    aerolin_linear lin;
    aerolin_report rep = {.axes = a->axes, .trim = trim, .warnings = fw->list,
                          .nwarnings = fw->n};
    int st = aerolin_axes_transform(fl, body, a->axes, &lin, &rep.alpha0);
    if (st != AEROLIN_OK)
        return report_status(a, st, aerolin_flight_message(fl));
    /* The flight-mechanics table and the modes need the standard states (u v w p q r phi
     * theta) and a non-zero speed; linearize leaves them out for a model without them. */
    aerolin_flight_derivs derivs;
    st = aerolin_flight_derivatives(fl, body, a->axes, &derivs);
    if (st == AEROLIN_OK)
        rep.flight = &derivs;
    else if (st != AEROLIN_ERR_UNKNOWN)
        fprintf(stderr, "aerolin %s: note: no flight-mechanics derivatives: %s\n",
                command_names[a->cmd], aerolin_flight_message(fl));
    aerolin_mode_set modes;
    st = aerolin_flight_modes(fl, &lin, a->subsystem, &modes);
    if (st == AEROLIN_OK)
        rep.modes = &modes;
    else if (a->cmd == CMD_MODES)
        return report_status(a, st, aerolin_flight_message(fl));
    else if (st != AEROLIN_ERR_UNKNOWN)
        fprintf(stderr, "aerolin linearize: note: no modes: %s\n", aerolin_flight_message(fl));

    if (!strcmp(a->format, "json")) {
        st = aerolin_print_report_json(ws, &lin, &rep, stdout);
        return st == AEROLIN_OK ? 0 : report_status(a, st, aerolin_ws_message(ws));
    }
    flight_warnings_print_text(fw, stdout);
    if (a->cmd == CMD_MODES) {
        const aerolin_model *m = aerolin_ws_model(ws);
        if (trim)
            print_trim_line(trim, stdout);
        else
            printf("model %s at point %s\n", m->name,
                   aerolin_ws_point_name(ws) ? aerolin_ws_point_name(ws) : "(default)");
        /* The rotation of the axes is not the trim's alpha (0 in body axes at any alpha):
         * both are named, so neither is read as the other. */
        double aoa;
        printf("%s axes (axes rotation from body axes %.6g deg)", aerolin_axes_name(a->axes),
               rep.alpha0 * (180.0 / 3.14159265358979323846));
        if (aerolin_axes_alpha0(fl, body, &aoa) == AEROLIN_OK)
            printf("; angle of attack atan2(w, u) = %.6g deg",
                   aoa * (180.0 / 3.14159265358979323846));
        printf("\n\n");
        st = aerolin_print_modes_text(&modes, a->vectors, stdout);
        return st == AEROLIN_OK ? 0 : report_status(a, st, "cannot print the modes");
    }
    st = trim ? aerolin_print_trim_text(trim, stdout) : AEROLIN_OK;
    if (trim && st == AEROLIN_OK)
        fputc('\n', stdout);
    if (a->axes == AEROLIN_AXES_STABILITY)
        printf("stability axes (axes rotation from body axes %.6g deg): u v w and p q r below, "
               "A, B, C and the derivatives are stability-axis components\n\n",
               rep.alpha0 * (180.0 / 3.14159265358979323846));
    if (st == AEROLIN_OK)
        st = aerolin_print_linear_text(ws, &lin, stdout);
    if (st == AEROLIN_OK && rep.flight) {
        fputc('\n', stdout);
        st = aerolin_print_flight_derivatives_text(rep.flight, stdout);
    }
    return st == AEROLIN_OK ? 0 : report_status(a, st, aerolin_ws_message(ws));
}

/* ---- the three commands ------------------------------------------------------------- */

/* How the analysed point is named in a warning. */
static const char *point_label(const flight_args *a, aerolin_ws *ws, char *buf, size_t size)
{
    int sets = 0;
    for (int k = 0; k < a->nitems; k++)
        sets |= a->items[k].what == ITEM_SET;
    const char *name = aerolin_ws_point_name(ws);
    snprintf(buf, size, "%s%s%s", name ? "point " : "the default point (x = 0, u = 0)",
             name ? name : "", sets ? " with the --set values" : "");
    return buf;
}

/* The trim, its document (trim; linearize/modes in JSON when it failed) and the
 * carried-point warning. 0 with a successful *report, or an exit status. */
static int trim_step(const flight_args *a, aerolin_ws *ws, aerolin_trim *t,
                     const aerolin_trim_condition *cond, aerolin_trim_report *report,
                     flight_warnings *fw)
{
    const aerolin_model *m = aerolin_ws_model(ws);
    int solved;
    int rc = run_trim(a, t, cond, report, &solved);
    if (!solved)
        return rc;
    if (rc == 0 && report->status != AEROLIN_OK)
        rc = report_status(a, report->status, report->message);
    /* Without --point the start is the model's first point; whatever of it the trim keeps
     * fixed is part of the answer, so say so. */
    if (!a->point && m->npoints > 0 && flight_warn_carried(fw, ws, &m->points[0], report) != 0)
        return report_status(a, AEROLIN_ERR_NOMEM, "out of memory");
    int json = !strcmp(a->format, "json");
    /* A failed trim is never analysed: the trim document says why (JSON), the message went
     * to stderr, and the exit status is non-zero. */
    if (a->cmd == CMD_TRIM || (rc && json)) {
        if (!json)
            flight_warnings_print_text(fw, stdout);
        int pst = json ? print_trim_document(ws, report, fw, stdout)
                       : aerolin_print_trim_text(report, stdout);
        if (pst != AEROLIN_OK && rc == 0)
            rc = report_status(a, pst, "cannot print the trim report");
    }
    return rc;
}

static int run(int cmd, int argc, char **argv)
{
    flight_args a;
    int rc = parse_args(cmd, argc, argv, &a);
    cli_model lm = {.model = NULL}; /* everything zero: nothing to unload yet */
    aerolin_ws *ws = NULL;
    aerolin_flight *fl = NULL;
    aerolin_trim *t = NULL;
    flight_warnings fw;
    flight_warnings_init(&fw);
    if (rc)
        goto out;
    if ((rc = cli_load_model(a.model, &lm)) || (rc = resolve_problem(&a, lm.model)))
        goto out;
    rc = CLI_EXIT_FAIL;
    char err[256] = "";
    int st = AEROLIN_OK;
    ws = aerolin_ws_create_ex(lm.model, NULL, NULL, &st, err, sizeof err);
    if (ws && cmd != CMD_TRIM)
        fl = aerolin_flight_create_ex(lm.model, NULL, NULL, &st, err, sizeof err);
    if (!ws || (cmd != CMD_TRIM && !fl)) {
        fprintf(stderr, "aerolin %s: %s\n", command_names[cmd], err[0] ? err : "out of memory");
        goto out;
    }
    if (flight_warn_unused(&fw, (const char *const *)lm.unused_params, lm.nunused_params)) {
        rc = report_status(&a, AEROLIN_ERR_NOMEM, "out of memory");
        goto out;
    }
    aerolin_trim_condition cond;
    if ((rc = start_point(&a, &lm, ws, &cond)))
        goto out;
    aerolin_trim_report report;
    const aerolin_trim_report *trim = NULL;
    aerolin_linear lin;
    if (a.kind >= 0) {
        if (!(t = aerolin_trim_create(ws))) {
            rc = report_status(&a, AEROLIN_ERR_NOMEM, aerolin_ws_message(ws));
            goto out;
        }
        if ((rc = trim_step(&a, ws, t, &cond, &report, &fw)) || cmd == CMD_TRIM)
            goto out;
        trim = &report;
        lin = report.linear;
        /* The trim point may still not linearise (I - df/dxdot singular there). */
        if (!report.have_linear && (st = aerolin_linearize(ws, &lin)) != AEROLIN_OK) {
            rc = report_status(&a, st, aerolin_ws_message(ws));
            goto out;
        }
    } else if ((st = aerolin_linearize(ws, &lin)) != AEROLIN_OK) {
        rc = report_status(&a, st, aerolin_ws_message(ws));
        goto out;
    } else {
        char label[160];
        if (flight_warn_equilibrium(&fw, lm.model, &lin, point_label(&a, ws, label, sizeof label))) {
            rc = report_status(&a, AEROLIN_ERR_NOMEM, "out of memory");
            goto out;
        }
    }
    rc = print_linear(&a, ws, fl, &lin, trim, &fw);
out:
    flight_warnings_free(&fw);
    aerolin_trim_free(t);
    aerolin_flight_free(fl);
    aerolin_ws_free(ws);
    cli_unload_model(&lm);
    free(a.items);
    return rc;
}

int cli_linearize(int argc, char **argv) { return run(CMD_LINEARIZE, argc, argv); }
int cli_trim(int argc, char **argv) { return run(CMD_TRIM, argc, argv); }
int cli_modes(int argc, char **argv) { return run(CMD_MODES, argc, argv); }
