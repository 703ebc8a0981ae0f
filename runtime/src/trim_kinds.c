/* trim_kinds.c - built-in trim kinds (level, turn, pull-up) over the standard names, and trim report printers. */
#include "rt_internal.h"

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

RT_HIDDEN void rt_trim_note_kind(aerolin_trim *t, int kind, const aerolin_trim_condition *c);

static const char *const kind_names[] = {"general", "level", "turn", "pullup"};

const char *aerolin_trim_kind_name(int kind)
{
    return kind >= 0 && kind <= AEROLIN_TRIM_PULLUP ? kind_names[kind] : NULL;
}

int aerolin_trim_kind_from_name(const char *name)
{
    if (!name)
        return -1;
    for (int k = 0; k <= AEROLIN_TRIM_PULLUP; k++)
        if (strcmp(name, kind_names[k]) == 0)
            return k;
    if (strcmp(name, "climb") == 0)
        return AEROLIN_TRIM_LEVEL;
    if (strcmp(name, "pull-up") == 0)
        return AEROLIN_TRIM_PULLUP;
    return -1;
}

/* ---- conditions ------------------------------------------------------------------ */

typedef struct condition_field {
    const char *name, *alias;
    size_t offset;
} condition_field;

static const condition_field fields[] = {
    {"V", NULL, offsetof(aerolin_trim_condition, V)},
    {"gamma", NULL, offsetof(aerolin_trim_condition, gamma)},
    {"bank", "phi", offsetof(aerolin_trim_condition, bank)},
    {"turn_rate", NULL, offsetof(aerolin_trim_condition, turn_rate)},
    {"load_factor", "n", offsetof(aerolin_trim_condition, load_factor)},
    {"pitch_rate", "q", offsetof(aerolin_trim_condition, pitch_rate)},
    {"rho", NULL, offsetof(aerolin_trim_condition, rho)},
    {"h", NULL, offsetof(aerolin_trim_condition, h)},
};
#define NFIELDS ((int)(sizeof fields / sizeof fields[0]))

static double *field(aerolin_trim_condition *c, int k)
{
    return (double *)((char *)c + fields[k].offset);
}

static double field_value(const aerolin_trim_condition *c, int k)
{
    return *(const double *)((const char *)c + fields[k].offset);
}

void aerolin_trim_condition_init(aerolin_trim_condition *c)
{
    for (int k = 0; k < NFIELDS; k++)
        *field(c, k) = NAN;
}

int aerolin_trim_condition_set(aerolin_trim_condition *c, const char *name, double value)
{
    if (!c || !name)
        return AEROLIN_ERR_ARGUMENT;
    for (int k = 0; k < NFIELDS; k++)
        if (strcmp(name, fields[k].name) == 0 ||
            (fields[k].alias && strcmp(name, fields[k].alias) == 0)) {
            if (!isfinite(value))
                return AEROLIN_ERR_VALUE;
            *field(c, k) = value;
            return AEROLIN_OK;
        }
    return AEROLIN_ERR_UNKNOWN;
}

/* ---- kinds ------------------------------------------------------------------------- */

static int given(double v) { return !isnan(v); }

/* Index of a state/input/parameter of the given kind, or -1. */
static int find_kind(const aerolin_model *m, const char *name, int want)
{
    int kind, index;
    if (aerolin_find_name(m, name, &kind, &index) != AEROLIN_OK || kind != want)
        return -1;
    return index;
}

#define TRY(expr)                   \
    do {                            \
        int rc_ = (expr);           \
        if (rc_ != AEROLIN_OK)      \
            return rc_;             \
    } while (0)

static int need(aerolin_ws *ws, const char *kind, const char *what, const char *name, int want)
{
    if (find_kind(aerolin_ws_model(ws), name, want) >= 0)
        return AEROLIN_OK;
    return rt_fail(ws, AEROLIN_ERR_UNKNOWN, "trim %s: model %s has no %s named '%s'", kind,
                   aerolin_ws_model(ws)->name, what, name);
}

int aerolin_trim_setup(aerolin_trim *t, int kind, const aerolin_trim_condition *c)
{
    if (!t || !c)
        return AEROLIN_ERR_ARGUMENT;
    aerolin_ws *ws = aerolin_trim_ws(t);
    const aerolin_model *m = aerolin_ws_model(ws);
    const char *kn = aerolin_trim_kind_name(kind);
    if (kind < AEROLIN_TRIM_LEVEL || kind > AEROLIN_TRIM_PULLUP)
        return rt_fail(ws, AEROLIN_ERR_ARGUMENT, "trim: %d is not a built-in trim kind", kind);

    /* the condition */
    for (int k = 0; k < NFIELDS; k++)
        if (isinf(field_value(c, k)))
            return rt_fail(ws, AEROLIN_ERR_VALUE, "trim %s: %s is infinite", kn, fields[k].name);
    if (!given(c->V) || !(c->V > 0.0))
        return rt_fail(ws, AEROLIN_ERR_VALUE, "trim %s: needs an airspeed V > 0", kn);
    double gamma = given(c->gamma) ? c->gamma : 0.0;
    if (kind == AEROLIN_TRIM_TURN && given(c->bank) == given(c->turn_rate))
        return rt_fail(ws, AEROLIN_ERR_VALUE,
                       "trim turn: give exactly one of the bank angle and the turn rate");
    if (kind == AEROLIN_TRIM_PULLUP && given(c->load_factor) == given(c->pitch_rate))
        return rt_fail(ws, AEROLIN_ERR_VALUE,
                       "trim pullup: give exactly one of the load factor and the pitch rate");
    for (int k = 0; k < NFIELDS; k++) {
        const char *f = fields[k].name;
        int used = !strcmp(f, "V") || !strcmp(f, "gamma") || !strcmp(f, "rho") || !strcmp(f, "h") ||
                   (kind == AEROLIN_TRIM_TURN && (!strcmp(f, "bank") || !strcmp(f, "turn_rate"))) ||
                   (kind == AEROLIN_TRIM_PULLUP &&
                    (!strcmp(f, "load_factor") || !strcmp(f, "pitch_rate")));
        if (given(field_value(c, k)) && !used)
            return rt_fail(ws, AEROLIN_ERR_VALUE, "trim %s: %s does not apply to this kind", kn, f);
    }

    /* the names it needs */
    static const char *const longitudinal[] = {"u", "w", "q", "theta"};
    for (int k = 0; k < 4; k++)
        TRY(need(ws, kn, "state", longitudinal[k], AEROLIN_KIND_STATE));
    const char *thrust = find_kind(m, "thrust", AEROLIN_KIND_INPUT) >= 0 ? "thrust" : "T";
    TRY(need(ws, kn, "thrust input (thrust or T)", thrust, AEROLIN_KIND_INPUT));
    TRY(need(ws, kn, "input", "de", AEROLIN_KIND_INPUT));
    static const char *const lateral[] = {"v", "p", "r", "phi", "da", "dr"};
    int nlat = 0;
    const char *missing = NULL;
    for (int k = 0; k < 6; k++) {
        int want = k < 4 ? AEROLIN_KIND_STATE : AEROLIN_KIND_INPUT;
        if (find_kind(m, lateral[k], want) >= 0)
            nlat++;
        else if (!missing)
            missing = lateral[k];
    }
    if (nlat > 0 && nlat < 6)
        return rt_fail(ws, AEROLIN_ERR_UNKNOWN,
                       "trim %s: model %s has some lateral-directional variables (v p r phi da dr) "
                       "but not '%s'; use the general form",
                       kn, m->name, missing);
    int lat = nlat == 6;
    if (kind == AEROLIN_TRIM_TURN && !lat)
        return rt_fail(ws, AEROLIN_ERR_UNKNOWN,
                       "trim turn: model %s has no lateral-directional states and inputs "
                       "(v p r phi, da dr)",
                       m->name);
    int ig = find_kind(m, "g", AEROLIN_KIND_PARAM);
    if (kind == AEROLIN_TRIM_PULLUP && given(c->load_factor) && ig < 0)
        return rt_fail(ws, AEROLIN_ERR_UNKNOWN,
                       "trim pullup: a load factor needs the model's gravity parameter 'g' (give "
                       "the pitch rate instead)");
    if (given(c->rho))
        TRY(need(ws, kn, "parameter", "rho", AEROLIN_KIND_PARAM));
    if (given(c->h))
        TRY(need(ws, kn, "parameter", "h", AEROLIN_KIND_PARAM));

    /* the fixed part of the point */
    aerolin_trim_clear(t);
    double *x = aerolin_ws_x(ws), *p = aerolin_ws_p(ws);
    if (given(c->rho))
        p[find_kind(m, "rho", AEROLIN_KIND_PARAM)] = c->rho;
    if (given(c->h))
        p[find_kind(m, "h", AEROLIN_KIND_PARAM)] = c->h;
    double g = ig >= 0 ? p[ig] : NAN;
    int iu = find_kind(m, "u", AEROLIN_KIND_STATE), iw = find_kind(m, "w", AEROLIN_KIND_STATE);
    int iq = find_kind(m, "q", AEROLIN_KIND_STATE), ith = find_kind(m, "theta", AEROLIN_KIND_STATE);
    int iv = lat ? find_kind(m, "v", AEROLIN_KIND_STATE) : -1;
    int ip = lat ? find_kind(m, "p", AEROLIN_KIND_STATE) : -1;
    int ir = lat ? find_kind(m, "r", AEROLIN_KIND_STATE) : -1;
    int iphi = lat ? find_kind(m, "phi", AEROLIN_KIND_STATE) : -1;
    if (x[iu] == 0.0 && x[iw] == 0.0 && (iv < 0 || x[iv] == 0.0))
        x[iu] = c->V;
    if (kind != AEROLIN_TRIM_TURN) {
        x[iq] = kind == AEROLIN_TRIM_PULLUP
                    ? (given(c->pitch_rate) ? c->pitch_rate
                                            : g * (c->load_factor - cos(gamma)) / c->V)
                    : 0.0;
        if (lat)
            x[ip] = x[ir] = 0.0;
    } else {
        if (given(c->bank))
            x[iphi] = c->bank;
        else if (x[iphi] == 0.0 && isfinite(g) && g != 0.0)
            x[iphi] = atan(c->turn_rate * c->V / g);
        double omega = given(c->turn_rate) ? c->turn_rate
                       : isfinite(g)       ? g * tan(x[iphi]) / c->V
                                           : 0.0;
        if (x[ip] == 0.0 && x[iq] == 0.0 && x[ir] == 0.0) {
            x[ip] = -omega * sin(x[ith]) + 0.0; /* + 0.0: no -0 in reports */
            x[iq] = omega * sin(x[iphi]) * cos(x[ith]);
            x[ir] = omega * cos(x[iphi]) * cos(x[ith]);
        }
    }
    if (!isfinite(x[iq]))
        return rt_fail(ws, AEROLIN_ERR_VALUE, "trim %s: the pitch rate is not finite", kn);

    /* unknowns and equations */
    static const char *const common_free[] = {"u", "w", "theta"};
    for (int k = 0; k < 3; k++)
        TRY(aerolin_trim_add_free(t, common_free[k], -HUGE_VAL, HUGE_VAL));
    TRY(aerolin_trim_add_free(t, thrust, -HUGE_VAL, HUGE_VAL));
    TRY(aerolin_trim_add_free(t, "de", -HUGE_VAL, HUGE_VAL));
    if (lat) {
        TRY(aerolin_trim_add_free(t, "v", -HUGE_VAL, HUGE_VAL));
        if (kind != AEROLIN_TRIM_TURN || given(c->turn_rate))
            TRY(aerolin_trim_add_free(t, "phi", -HUGE_VAL, HUGE_VAL));
        TRY(aerolin_trim_add_free(t, "da", -HUGE_VAL, HUGE_VAL));
        TRY(aerolin_trim_add_free(t, "dr", -HUGE_VAL, HUGE_VAL));
    }
    if (kind == AEROLIN_TRIM_TURN) {
        TRY(aerolin_trim_add_free(t, "p", -HUGE_VAL, HUGE_VAL));
        TRY(aerolin_trim_add_free(t, "q", -HUGE_VAL, HUGE_VAL));
        TRY(aerolin_trim_add_free(t, "r", -HUGE_VAL, HUGE_VAL));
    }
    static const char *const long_eqs[] = {"u", "w", "q"};
    for (int k = 0; k < 3; k++)
        TRY(aerolin_trim_add_xdot(t, long_eqs[k], 0.0));
    TRY(aerolin_trim_add_target(t, "V", c->V));
    TRY(aerolin_trim_add_target(t, "gamma", gamma));
    if (lat) {
        static const char *const lat_eqs[] = {"v", "p", "r"};
        for (int k = 0; k < 3; k++)
            TRY(aerolin_trim_add_xdot(t, lat_eqs[k], 0.0));
        TRY(aerolin_trim_add_target(t, "beta", 0.0));
    }
    if (kind == AEROLIN_TRIM_TURN) {
        TRY(aerolin_trim_add_xdot(t, "phi", 0.0));
        TRY(aerolin_trim_add_xdot(t, "theta", 0.0));
        if (given(c->turn_rate))
            TRY(aerolin_trim_add_target(t, "turn_rate", c->turn_rate));
    }
    rt_trim_note_kind(t, kind, c);
    return AEROLIN_OK;
}

/* ---- the problem from text (command line, model files) ------------------------------ */

static void trim_space(const char **begin, const char **end)
{
    while (*begin < *end && isspace((unsigned char)**begin))
        (*begin)++;
    while (*end > *begin && isspace((unsigned char)(*end)[-1]))
        (*end)--;
}

/* Parses [begin, end) as a finite number; empty gives `empty`. */
static int parse_number(const char *begin, const char *end, double empty, double *out)
{
    trim_space(&begin, &end);
    if (begin == end) {
        *out = empty;
        return 1;
    }
    char buf[64];
    size_t n = (size_t)(end - begin);
    if (n >= sizeof buf)
        return 0;
    memcpy(buf, begin, n);
    buf[n] = '\0';
    char *stop;
    double v = strtod(buf, &stop);
    if (*stop != '\0' || !isfinite(v))
        return 0;
    *out = v;
    return 1;
}

static int copy_name(const char *begin, const char *end, char *buf, size_t size)
{
    trim_space(&begin, &end);
    size_t n = (size_t)(end - begin);
    if (n == 0 || n >= size)
        return 0;
    memcpy(buf, begin, n);
    buf[n] = '\0';
    return 1;
}

int aerolin_trim_add_free_spec(aerolin_trim *t, const char *spec)
{
    if (!t || !spec)
        return AEROLIN_ERR_ARGUMENT;
    const char *open = strchr(spec, '['), *end = spec + strlen(spec);
    char name[128];
    double lower = -HUGE_VAL, upper = HUGE_VAL;
    if (!open)
        return copy_name(spec, end, name, sizeof name)
                   ? aerolin_trim_add_free(t, name, lower, upper)
                   : rt_fail(aerolin_trim_ws(t), AEROLIN_ERR_VALUE, "trim: bad free variable '%s'", spec);
    const char *comma = strchr(open, ','), *close = strchr(open, ']');
    const char *tail = close ? close + 1 : NULL;
    if (tail)
        trim_space(&tail, &end);
    if (!comma || !close || comma > close || tail != end ||
        !copy_name(spec, open, name, sizeof name) ||
        !parse_number(open + 1, comma, -HUGE_VAL, &lower) ||
        !parse_number(comma + 1, close, HUGE_VAL, &upper))
        return rt_fail(aerolin_trim_ws(t), AEROLIN_ERR_VALUE,
                     "trim: bad free variable '%s' (expected name or name[lower,upper])", spec);
    return aerolin_trim_add_free(t, name, lower, upper);
}

int aerolin_trim_add_equation(aerolin_trim *t, const char *text)
{
    if (!t || !text)
        return AEROLIN_ERR_ARGUMENT;
    const char *eq = strchr(text, '='), *end = text + strlen(text);
    double target;
    char name[128];
    if (!eq || !parse_number(eq + 1, end, NAN, &target) || isnan(target))
        return rt_fail(aerolin_trim_ws(t), AEROLIN_ERR_VALUE, "trim: bad equation '%s' (expected der(s) = c or y = c)",
                     text);
    const char *b = text, *e = eq;
    trim_space(&b, &e);
    if (e - b > 5 && strncmp(b, "der(", 4) == 0 && e[-1] == ')') {
        if (!copy_name(b + 4, e - 1, name, sizeof name))
            return rt_fail(aerolin_trim_ws(t), AEROLIN_ERR_VALUE, "trim: bad equation '%s'", text);
        return aerolin_trim_add_xdot(t, name, target);
    }
    if (!copy_name(b, e, name, sizeof name))
        return rt_fail(aerolin_trim_ws(t), AEROLIN_ERR_VALUE, "trim: bad equation '%s'", text);
    return aerolin_trim_add_target(t, name, target);
}

/* ---- printers ------------------------------------------------------------------------ */

static const char *unit_of(const aerolin_model *m, int kind, int index)
{
    const char *const *units = kind == AEROLIN_KIND_STATE   ? m->state_units
                               : kind == AEROLIN_KIND_INPUT ? m->input_units
                                                            : m->param_units;
    return units && units[index] ? units[index] : "";
}

static void print_condition_text(const aerolin_trim_report *r, FILE *out)
{
    int first = 1;
    for (int k = 0; k < NFIELDS; k++) {
        double v = field_value(&r->condition, k);
        if (!given(v))
            continue;
        fprintf(out, "%s%s = %.10g", first ? " (" : ", ", fields[k].name, v);
        first = 0;
    }
    if (!first)
        fputc(')', out);
}

int aerolin_print_trim_text(const aerolin_trim_report *r, FILE *out)
{
    if (!r || !out)
        return AEROLIN_ERR_ARGUMENT;
    fprintf(out, "trim %s", aerolin_trim_kind_name(r->kind) ? aerolin_trim_kind_name(r->kind) : "?");
    print_condition_text(r, out);
    fprintf(out, " of model %s: %s (%s)\n", r->model->name, aerolin_status_string(r->status),
            aerolin_status_name(r->status) ? aerolin_status_name(r->status) : "?");
    fprintf(out, "  iterations %d, evaluations %d, ", r->iterations, r->evaluations);
    if (isfinite(r->condition_number))
        fprintf(out, "condition number %.4g", r->condition_number);
    else
        fprintf(out, "condition number inf (singular)");
    if (r->evaluated)
        fprintf(out, ", max scaled residual %.3g", r->max_scaled_residual);
    fputc('\n', out);
    if (r->message && r->message[0])
        fprintf(out, "  %s\n", r->message);
    fprintf(out, "  %-14s %22s %22s %12s %12s  %s\n", "free variable", "initial", "final", "lower",
            "upper", "unit");
    for (int j = 0; j < r->nfree; j++)
        fprintf(out, "  %-14s %22.15g %22.15g %12.6g %12.6g  %s%s\n", r->free_names[j],
                r->free_initial[j], r->free_value[j], r->free_lower[j], r->free_upper[j],
                unit_of(r->model, r->free_kind[j], r->free_index[j]),
                r->free_at_bound[j] ? " (at bound)" : "");
    if (r->evaluated) {
        fprintf(out, "  %-14s %22s %22s %12s %12s\n", "equation", "target", "value", "residual",
                "scaled");
        for (int i = 0; i < r->neq; i++)
            fprintf(out, "  %-14s %22.15g %22.15g %12.3e %12.3e\n", r->eq_names[i],
                    r->eq_target[i], r->eq_value[i], r->eq_residual[i],
                    fabs(r->eq_residual[i]) / r->eq_scale[i]);
    } else {
        fprintf(out, "  equations (not evaluated):");
        for (int i = 0; i < r->neq; i++)
            fprintf(out, " %s", r->eq_names[i]);
        fputc('\n', out);
    }
    return ferror(out) ? AEROLIN_ERR_IO : AEROLIN_OK;
}

static void json_string(FILE *out, const char *s)
{
    fputc('"', out);
    for (; s && *s; s++) {
        unsigned char ch = (unsigned char)*s;
        if (ch == '"' || ch == '\\')
            fprintf(out, "\\%c", ch);
        else if (ch < 0x20)
            fprintf(out, "\\u%04x", ch);
        else
            fputc(ch, out);
    }
    fputc('"', out);
}

static void json_number(FILE *out, double v)
{
    if (isfinite(v))
        fprintf(out, "%.17g", v);
    else
        fputs("null", out);
}

/* "key": {names[i]: values[i] ...} with values computed by get. */
static void json_map(FILE *out, const char *key, const char *const *names, int n,
                     const aerolin_trim_report *r, double (*get)(const aerolin_trim_report *, int))
{
    fprintf(out, ", ");
    json_string(out, key);
    fputs(": {", out);
    for (int i = 0; i < n; i++) {
        fputs(i ? ", " : "", out);
        json_string(out, names[i]);
        fputs(": ", out);
        json_number(out, get(r, i));
    }
    fputc('}', out);
}

static double get_free(const aerolin_trim_report *r, int i) { return r->free_value[i]; }
static double get_initial(const aerolin_trim_report *r, int i) { return r->free_initial[i]; }
static double get_residual(const aerolin_trim_report *r, int i) { return r->eq_residual[i]; }
static double get_target(const aerolin_trim_report *r, int i) { return r->eq_target[i]; }
static double get_scaled(const aerolin_trim_report *r, int i)
{
    return fabs(r->eq_residual[i]) / r->eq_scale[i];
}

int aerolin_print_trim_json(const aerolin_trim_report *r, FILE *out)
{
    if (!r || !out)
        return AEROLIN_ERR_ARGUMENT;
    fputs("{\"kind\": ", out);
    json_string(out, aerolin_trim_kind_name(r->kind));
    fprintf(out, ", \"status\": %d, \"status_name\": ", r->status);
    json_string(out, aerolin_status_name(r->status));
    fputs(", \"message\": ", out);
    json_string(out, r->message);
    fputs(", \"condition\": {", out);
    int first = 1;
    for (int k = 0; k < NFIELDS; k++) {
        double v = field_value(&r->condition, k);
        if (!given(v))
            continue;
        fputs(first ? "" : ", ", out);
        json_string(out, fields[k].name);
        fputs(": ", out);
        json_number(out, v);
        first = 0;
    }
    fputc('}', out);
    json_map(out, "free", r->free_names, r->nfree, r, get_free);
    json_map(out, "initial", r->free_names, r->nfree, r, get_initial);
    fputs(", \"at_bound\": [", out);
    first = 1;
    for (int j = 0; j < r->nfree; j++)
        if (r->free_at_bound[j]) {
            fputs(first ? "" : ", ", out);
            json_string(out, r->free_names[j]);
            first = 0;
        }
    fputc(']', out);
    int ne = r->evaluated ? r->neq : 0;
    json_map(out, "residuals", r->eq_names, ne, r, get_residual);
    json_map(out, "targets", r->eq_names, r->neq, r, get_target);
    json_map(out, "scaled_residuals", r->eq_names, ne, r, get_scaled);
    fputs(", \"max_scaled_residual\": ", out);
    json_number(out, r->max_scaled_residual);
    fprintf(out, ", \"iterations\": %d, \"evaluations\": %d, \"condition_number\": ",
            r->iterations, r->evaluations);
    json_number(out, r->condition_number);
    fputc('}', out);
    return ferror(out) ? AEROLIN_ERR_IO : AEROLIN_OK;
}
