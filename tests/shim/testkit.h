/* testkit.h - shared helpers of the shim tests: checks, counting, hand-built models, evaluation. */
#ifndef AEROLIN_TESTS_SHIM_TESTKIT_H
#define AEROLIN_TESTS_SHIM_TESTKIT_H

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "driver.h"
#include "front/front.h"
#include "core/core.h"

static int tk_passed, tk_failed;

static inline void tk_check(int ok, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static inline void tk_check(int ok, const char *fmt, ...)
{
    if (ok) {
        tk_passed++;
        return;
    }
    tk_failed++;
    va_list ap;
    va_start(ap, fmt);
    fputs("FAIL: ", stdout);
    vprintf(fmt, ap);
    fputc('\n', stdout);
    va_end(ap);
}

static inline int tk_summary(void)
{
    printf("%d passed, %d failed\n", tk_passed, tk_failed);
    return tk_failed == 0 && tk_passed > 0 ? 0 : 1;
}

static inline char *tk_strdup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *p = malloc(n);
    if (!p) {
        fputs("out of memory\n", stderr);
        exit(2);
    }
    memcpy(p, s, n);
    return p;
}

static inline void *tk_calloc(size_t n, size_t size)
{
    void *p = calloc(n ? n : 1, size);
    if (!p) {
        fputs("out of memory\n", stderr);
        exit(2);
    }
    return p;
}

/* ---- hand-built models (no parse.c / symbols.c needed) ---------------------------------------- */
typedef struct tk_def {
    const char *name, *text;
    int is_output;
} tk_def;

static inline void tk_add_role(aero_model *m, gx_ex sym, aero_role role, int index)
{
    int id = gx_symbol_id(m->gx, sym);
    if (sym < 0 || id != m->nsyms) {
        printf("model setup: symbol %d: %s\n", m->nsyms, gx_last_error(m->gx, NULL, NULL));
        exit(2);
    }
    m->roles = realloc(m->roles, (size_t)(m->nsyms + 1) * sizeof *m->roles);
    if (!m->roles)
        exit(2);
    m->roles[m->nsyms].role = role;
    m->roles[m->nsyms].index = index;
    m->nsyms++;
}

static inline void tk_var(aero_model *m, aero_var *v, const char *name, aero_role role, int index)
{
    v->name = tk_strdup(name);
    v->unit = tk_strdup("");
    v->loc.file = m->file;
    v->sym = gx_symbol(m->gx, name, NULL);
    tk_add_role(m, v->sym, role, index);
}

static inline gx_ex tk_parse(aero_model *m, const char *what, const char *text)
{
    gx_ex e = gx_parse(m->gx, text);
    if (e < 0) {
        int line, col;
        const char *msg = gx_last_error(m->gx, &line, &col);
        printf("model setup: %s = %s: %s (%d:%d)\n", what, text, msg, line, col);
        exit(2);
    }
    return e;
}

/* Defs must be listed in dependency order; eqns[i] is der(states[i]) and writes der(s) as der__s. */
static inline aero_model *tk_model(const char *const *states, int nx, const char *const *inputs, int nu,
                            const char *const *params, const double *pvals, int np,
                            const tk_def *defs, int ndef, const char *const *eqns)
{
    aero_model *m = tk_calloc(1, sizeof *m);
    m->name = tk_strdup("hand");
    m->file = tk_strdup("hand.aero");
    m->gx = gx_new();
    m->nx = m->neqn = nx;
    m->nu = nu;
    m->np = np;
    m->ndef = ndef;
    m->states = tk_calloc((size_t)nx, sizeof *m->states);
    m->xdots = tk_calloc((size_t)nx, sizeof *m->xdots);
    m->inputs = tk_calloc((size_t)nu, sizeof *m->inputs);
    m->params = tk_calloc((size_t)np, sizeof *m->params);
    m->defs = tk_calloc((size_t)ndef, sizeof *m->defs);
    m->eqns = tk_calloc((size_t)nx, sizeof *m->eqns);
    m->outputs = tk_calloc((size_t)ndef, sizeof *m->outputs);
    char buf[128];
    for (int i = 0; i < nx; i++)
        tk_var(m, &m->states[i], states[i], AERO_ROLE_STATE, i);
    for (int i = 0; i < nx; i++) {
        snprintf(buf, sizeof buf, "der__%s", states[i]);
        tk_var(m, &m->xdots[i], buf, AERO_ROLE_XDOT, i);
    }
    for (int i = 0; i < nu; i++)
        tk_var(m, &m->inputs[i], inputs[i], AERO_ROLE_INPUT, i);
    for (int i = 0; i < np; i++) {
        tk_var(m, &m->params[i], params[i], AERO_ROLE_PARAM, i);
        m->params[i].value = pvals ? pvals[i] : 0.0;
    }
    for (int k = 0; k < ndef; k++) {
        tk_var(m, &m->defs[k].var, defs[k].name, AERO_ROLE_DEF, k);
        m->defs[k].is_output = defs[k].is_output;
        if (defs[k].is_output)
            m->outputs[m->ny++] = k;
    }
    for (int k = 0; k < ndef; k++) {
        m->defs[k].src.text = tk_strdup(defs[k].text);
        m->defs[k].ex = tk_parse(m, defs[k].name, defs[k].text);
    }
    for (int i = 0; i < nx; i++) {
        m->eqns[i].state = i;
        m->eqns[i].src.text = tk_strdup(eqns[i]);
        m->eqns[i].ex = tk_parse(m, states[i], eqns[i]);
    }
    return m;
}

static inline void tk_free_var(aero_var *v)
{
    free(v->name);
    free(v->unit);
}

static inline void tk_model_free(aero_model *m)
{
    if (!m)
        return;
    for (int i = 0; i < m->nx; i++) {
        tk_free_var(&m->states[i]);
        tk_free_var(&m->xdots[i]);
        free(m->eqns[i].src.text);
    }
    for (int i = 0; i < m->nu; i++)
        tk_free_var(&m->inputs[i]);
    for (int i = 0; i < m->np; i++)
        tk_free_var(&m->params[i]);
    for (int k = 0; k < m->ndef; k++) {
        tk_free_var(&m->defs[k].var);
        free(m->defs[k].src.text);
    }
    free(m->states);
    free(m->xdots);
    free(m->inputs);
    free(m->params);
    free(m->defs);
    free(m->eqns);
    free(m->outputs);
    free(m->roles);
    free(m->name);
    free(m->file);
    gx_free(m->gx);
    free(m);
}

/* ---- evaluation --------------------------------------------------------------------------------- */

/* Value of e with the n symbols syms[] set to vals[]; NAN if it does not evaluate to a number. */
static inline double tk_eval(gx_ctx *g, gx_ex e, int n, const gx_ex *syms, const double *vals)
{
    gx_ex nums[64];
    if (n > 64)
        return NAN;
    for (int k = 0; k < n; k++)
        nums[k] = gx_number(g, vals[k]);
    gx_ex v = gx_subs(g, e, n, syms, nums);
    double out;
    if (v < 0 || gx_to_double(g, v, &out) != 0)
        return NAN;
    return out;
}

/* 1 if a and b agree to a relative (and absolute, near 0) tolerance. */
static inline int tk_close(double a, double b, double tol)
{
    return isfinite(a) && isfinite(b) && fabs(a - b) <= tol * (1.0 + fabs(a) + fabs(b));
}

/* 1 if a - b normalises to literally 0. */
static inline int tk_same(gx_ctx *g, gx_ex a, gx_ex b)
{
    gx_ex d = gx_normal(g, gx_sub(g, a, b));
    return d >= 0 && gx_is_zero(g, d) == 1;
}

static inline char *tk_text(gx_ctx *g, gx_ex e)
{
    char *s = gx_to_text(g, e);
    return s ? s : tk_strdup("<error>");
}

#endif /* AEROLIN_TESTS_SHIM_TESTKIT_H */
