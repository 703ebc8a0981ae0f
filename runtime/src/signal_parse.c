/* signal_parse.c - the input-signal spec grammar (NAME=KIND:key=value,...) and the samples of a CSV time series. */
#include "sim_internal.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#define DEG_PER_RAD 57.295779513082320876798154814105

typedef struct parse_ctx {
    const aerolin_model *m;
    const char *spec;
    char *err;
    size_t errlen;
} parse_ctx;

static int fail(parse_ctx *c, int status, const char *fmt, ...) RT_PRINTF(3, 4);
static int fail(parse_ctx *c, int status, const char *fmt, ...)
{
    if (c->err && c->errlen > 0) {
        int n = snprintf(c->err, c->errlen, "input spec '%s': ", c->spec);
        if (n >= 0 && (size_t)n < c->errlen) {
            va_list ap;
            va_start(ap, fmt);
            vsnprintf(c->err + n, c->errlen - (size_t)n, fmt, ap);
            va_end(ap);
        }
    }
    return status;
}

/* The keys a kind takes; bit 0 of `required` is the first key. */
typedef struct kind_keys {
    const char *name;
    int kind;
    const char *keys[5];
    unsigned required;
} kind_keys;

static const kind_keys kinds[] = {
    {"step", AEROLIN_SIGNAL_STEP, {"amp", "start"}, 1u},
    {"pulse", AEROLIN_SIGNAL_PULSE, {"amp", "width", "start"}, 3u},
    {"doublet", AEROLIN_SIGNAL_DOUBLET, {"amp", "width", "start"}, 3u},
    {"3211", AEROLIN_SIGNAL_3211, {"amp", "width", "start"}, 3u},
    {"3-2-1-1", AEROLIN_SIGNAL_3211, {"amp", "width", "start"}, 3u},
    {"sine", AEROLIN_SIGNAL_SINE, {"amp", "freq", "start", "duration", "phase"}, 3u},
    {"chirp", AEROLIN_SIGNAL_CHIRP, {"amp", "f0", "f1", "duration", "start"}, 15u},
    {"csv", AEROLIN_SIGNAL_TABLE, {"file"}, 1u},
};

static int ends_with(const char *b, const char *e, const char *suffix)
{
    size_t n = strlen(suffix);
    return (size_t)(e - b) > n && memcmp(e - n, suffix, n) == 0;
}

/* An amplitude or phase: a number in the input's unit, or with a deg / rad suffix. */
static int parse_angle_or_unit(parse_ctx *c, int input, const char *key, const char *b,
                               const char *e, double *v)
{
    while (e > b && isspace((unsigned char)e[-1]))
        e--;
    const char *unit = rt_unit(c->m->input_units, input);
    double factor = 1.0;
    int is_rad = strcmp(unit, "rad") == 0, is_deg = strcmp(unit, "deg") == 0;
    if (ends_with(b, e, "deg") || ends_with(b, e, "rad")) {
        int deg = ends_with(b, e, "deg");
        if (!is_rad && !is_deg)
            return fail(c, AEROLIN_ERR_VALUE, "%s=%.*s: input %s is in %s, not an angle (rad or deg)",
                        key, (int)(e - b), b, c->m->input_names[input], *unit ? unit : "no unit");
        factor = deg == is_deg ? 1.0 : (deg ? 1.0 / DEG_PER_RAD : DEG_PER_RAD);
        e -= 3;
    }
    if (rt_parse_span(b, e, v) != AEROLIN_OK || !isfinite(*v))
        return fail(c, AEROLIN_ERR_VALUE, "%s=%.*s is not a number%s", key, (int)(e - b), b,
                    is_rad || is_deg ? " (with an optional deg or rad suffix)" : "");
    *v *= factor;
    return AEROLIN_OK;
}

/* A time (optional suffix s) or a frequency (optional suffix Hz). */
static int parse_plain(parse_ctx *c, const char *key, const char *suffix, const char *b,
                       const char *e, double *v)
{
    while (e > b && isspace((unsigned char)e[-1]))
        e--;
    const char *num_end = ends_with(b, e, suffix) ? e - strlen(suffix) : e;
    if (rt_parse_span(b, num_end, v) != AEROLIN_OK || !isfinite(*v))
        return fail(c, AEROLIN_ERR_VALUE, "%s=%.*s is not a number", key, (int)(e - b), b);
    return AEROLIN_OK;
}

static int set_key(parse_ctx *c, aerolin_signal *s, const char *key, const char *b, const char *e)
{
    if (strcmp(key, "amp") == 0)
        return parse_angle_or_unit(c, s->input, key, b, e, &s->amp);
    if (strcmp(key, "phase") == 0) {
        /* a phase is an angle whatever the input: rad unless it says deg */
        while (e > b && isspace((unsigned char)e[-1]))
            e--;
        int deg = ends_with(b, e, "deg");
        const char *ne = deg || ends_with(b, e, "rad") ? e - 3 : e;
        if (rt_parse_span(b, ne, &s->phase) != AEROLIN_OK || !isfinite(s->phase))
            return fail(c, AEROLIN_ERR_VALUE, "phase=%.*s is not a number", (int)(e - b), b);
        if (deg)
            s->phase /= DEG_PER_RAD;
        return AEROLIN_OK;
    }
    if (strcmp(key, "start") == 0)
        return parse_plain(c, key, "s", b, e, &s->start);
    if (strcmp(key, "width") == 0)
        return parse_plain(c, key, "s", b, e, &s->width);
    if (strcmp(key, "duration") == 0)
        return parse_plain(c, key, "s", b, e, &s->duration);
    if (strcmp(key, "freq") == 0 || strcmp(key, "f0") == 0)
        return parse_plain(c, key, "Hz", b, e, &s->freq);
    if (strcmp(key, "f1") == 0)
        return parse_plain(c, key, "Hz", b, e, &s->freq_end);
    return fail(c, AEROLIN_ERR_VALUE, "internal: key %s", key);
}

/* The key=value list of a kind. */
static int parse_keys(parse_ctx *c, const kind_keys *k, const char *p, aerolin_signal *s)
{
    unsigned seen = 0;
    while (p && *p) {
        const char *comma = strchr(p, ',');
        const char *end = comma ? comma : p + strlen(p);
        const char *eq = memchr(p, '=', (size_t)(end - p));
        while (p < end && isspace((unsigned char)*p))
            p++;
        if (!eq)
            return fail(c, AEROLIN_ERR_VALUE, "'%.*s' is not key=value", (int)(end - p), p);
        const char *ke = eq;
        while (ke > p && isspace((unsigned char)ke[-1]))
            ke--;
        int which = -1;
        for (int i = 0; i < 5 && k->keys[i]; i++)
            if (strlen(k->keys[i]) == (size_t)(ke - p) && memcmp(k->keys[i], p, (size_t)(ke - p)) == 0)
                which = i;
        if (which < 0) {
            char list[64] = "";
            for (int i = 0; i < 5 && k->keys[i]; i++)
                snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", i ? ", " : "",
                         k->keys[i]);
            return fail(c, AEROLIN_ERR_VALUE, "%s takes no key '%.*s' (keys: %s)", k->name,
                        (int)(ke - p), p, list);
        }
        if (seen & (1u << which))
            return fail(c, AEROLIN_ERR_VALUE, "key %s given twice", k->keys[which]);
        seen |= 1u << which;
        int rc = set_key(c, s, k->keys[which], eq + 1, end);
        if (rc != AEROLIN_OK)
            return rc;
        p = comma ? comma + 1 : NULL;
    }
    for (int i = 0; i < 5 && k->keys[i]; i++)
        if ((k->required & (1u << i)) && !(seen & (1u << i)))
            return fail(c, AEROLIN_ERR_VALUE, "%s needs %s=", k->name, k->keys[i]);
    return AEROLIN_OK;
}

/* Splits a CSV line at commas, semicolons and white space (no strtok: it keeps global state):
 * returns its number of fields (0 blank, 2 expected) and in *numbers how many of the first two
 * parse as finite numbers. */
static int csv_fields(char *line, double *a, double *b, int *numbers)
{
    char *fields[2];
    int n = 0;
    *numbers = 0;
    for (char *p = line; *p;) {
        while (*p && strchr(",; \t\r\n", *p))
            *p++ = '\0';
        if (!*p)
            break;
        if (n < 2)
            fields[n] = p;
        n++;
        while (*p && !strchr(",; \t\r\n", *p))
            p++;
    }
    if (n != 2)
        return n;
    *numbers = (aerolin_parse_number(fields[0], a) == AEROLIN_OK && isfinite(*a)) +
               (aerolin_parse_number(fields[1], b) == AEROLIN_OK && isfinite(*b));
    return n;
}

/* Reads the file twice: counts the samples, then stores them in one block. */
static int load_csv(parse_ctx *c, const char *path, aerolin_signal *s, aerolin_alloc_fn alloc,
                    void *ud, double **block)
{
    double *data = NULL;
    int count = 0;
    for (int pass = 0; pass < 2; pass++) {
        FILE *f = fopen(path, "r");
        if (!f)
            return fail(c, AEROLIN_ERR_IO, "cannot open %s: %s", path, strerror(errno));
        char line[512];
        int lineno = 0, n = 0, header = 0;
        while (fgets(line, sizeof line, f)) {
            lineno++;
            char *hash = strchr(line, '#');
            if (hash)
                *hash = '\0';
            double t, v;
            int numbers, fields = csv_fields(line, &t, &v, &numbers);
            if (fields == 0)
                continue; /* blank or a comment */
            if (fields == 2 && numbers == 0 && n == 0 && !header) {
                header = 1; /* a header line "t, de" before the samples */
                continue;
            }
            if (fields != 2 || numbers != 2) {
                fclose(f);
                return fail(c, AEROLIN_ERR_VALUE, "%s:%d: expected two numbers 't, value'", path,
                            lineno);
            }
            if (pass == 1) {
                if (n >= count) { /* the file grew between the two readings */
                    fclose(f);
                    return fail(c, AEROLIN_ERR_IO, "%s changed while being read", path);
                }
                if (n > 0 && !(t > data[n - 1])) {
                    fclose(f);
                    return fail(c, AEROLIN_ERR_VALUE, "%s:%d: time %g does not follow %g", path,
                                lineno, t, data[n - 1]);
                }
                data[n] = t;
                data[count + n] = v;
            }
            n++;
        }
        int bad = ferror(f);
        fclose(f);
        if (bad)
            return fail(c, AEROLIN_ERR_IO, "error reading %s", path);
        if (pass == 1 && n != count)
            return fail(c, AEROLIN_ERR_IO, "%s changed while being read", path);
        if (pass == 0) {
            if (n == 0)
                return fail(c, AEROLIN_ERR_VALUE, "%s holds no samples 't, value'", path);
            count = n;
            data = alloc(ud, NULL, sizeof(double) * 2 * (size_t)count);
            if (!data)
                return fail(c, AEROLIN_ERR_NOMEM, "out of memory for %d samples", count);
            *block = data;
        }
    }
    s->nsamples = count;
    s->t = data;
    s->value = data + count;
    return AEROLIN_OK;
}

int rt_signal_parse(const aerolin_model *m, const char *spec, aerolin_signal *sig,
                    aerolin_alloc_fn alloc, void *ud, double **block, char *err, size_t errlen)
{
    parse_ctx c = {m, spec ? spec : "", err, errlen};
    *block = NULL;
    memset(sig, 0, sizeof *sig);
    if (!spec)
        return fail(&c, AEROLIN_ERR_ARGUMENT, "no spec");
    const char *eq = strchr(spec, '=');
    if (!eq)
        return fail(&c, AEROLIN_ERR_VALUE, "expected INPUT=KIND[:key=value,...]");
    const char *nb = spec, *ne = eq;
    while (nb < ne && isspace((unsigned char)*nb))
        nb++;
    while (ne > nb && isspace((unsigned char)ne[-1]))
        ne--;
    sig->input = -1;
    for (int i = 0; i < m->nu; i++)
        if (strlen(m->input_names[i]) == (size_t)(ne - nb) && memcmp(m->input_names[i], nb, (size_t)(ne - nb)) == 0)
            sig->input = i;
    if (sig->input < 0) {
        char list[256] = "";
        for (int i = 0; i < m->nu; i++)
            snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s", i ? ", " : "",
                     m->input_names[i]);
        return fail(&c, AEROLIN_ERR_UNKNOWN, "'%.*s' is not an input of model %s (inputs: %s)",
                    (int)(ne - nb), nb, m->name, m->nu ? list : "none");
    }
    const char *kb = eq + 1, *colon = strchr(kb, ':');
    const char *ke = colon ? colon : kb + strlen(kb);
    while (kb < ke && isspace((unsigned char)*kb))
        kb++;
    while (ke > kb && isspace((unsigned char)ke[-1]))
        ke--;
    const kind_keys *k = NULL;
    for (size_t i = 0; i < sizeof kinds / sizeof kinds[0]; i++)
        if (strlen(kinds[i].name) == (size_t)(ke - kb) && memcmp(kinds[i].name, kb, (size_t)(ke - kb)) == 0)
            k = &kinds[i];
    if (!k)
        return fail(&c, AEROLIN_ERR_VALUE,
                    "unknown signal '%.*s' (step, pulse, doublet, 3211, sine, chirp, csv)",
                    (int)(ke - kb), kb);
    sig->kind = k->kind;
    int rc;
    if (k->kind == AEROLIN_SIGNAL_TABLE) {
        /* the path is the rest of the spec: it may hold commas */
        const char *p = colon ? colon + 1 : "";
        if (strncmp(p, "file=", 5) != 0 || !p[5])
            return fail(&c, AEROLIN_ERR_VALUE, "csv needs file=PATH");
        rc = load_csv(&c, p + 5, sig, alloc, ud, block);
    } else {
        rc = parse_keys(&c, k, colon ? colon + 1 : NULL, sig);
    }
    const char *why = rc == AEROLIN_OK ? rt_signal_invalid(m, sig) : NULL;
    if (rc == AEROLIN_OK && why)
        rc = fail(&c, AEROLIN_ERR_VALUE, "%s", why);
    if (rc != AEROLIN_OK && *block) {
        alloc(ud, *block, 0);
        *block = NULL;
    }
    return rc;
}
