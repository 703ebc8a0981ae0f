/* test_scale_front.c - the front end on models far larger or deeper than any written by hand.
 *
 * Models are generated here in memory: a der() that is a flat sum of 100 000 terms (parsed,
 * built in GiNaC and differentiated, the derivative checked against its closed form), a chain of
 * 100 000 lets written in reverse order (ordered by dependency), a cycle through all of them
 * (reported, no stack overflow), expressions nested 100 000 deep (a located error, no crash) and
 * the exact-constant budget (a located "constant too large" or a double, never a hang).
 * Prints "N passed, M failed"; non-zero exit on failure. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "core/core.h"
#include "driver.h"
#include "front/expr.h"
#include "front/front.h"

static int passed, failed;

#define CHECK(c) check((c), #c, __LINE__)
static void check(int ok, const char *what, int line)
{
    if (ok) {
        passed++;
    } else {
        failed++;
        fprintf(stderr, "test_scale_front.c:%d: check failed: %s\n", line, what);
    }
}

/* A growing string. */
typedef struct text {
    char *s;
    size_t n, cap;
} text;

static void put(text *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void put(text *t, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int k = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    if (t->n + (size_t)k + 1 > t->cap) {
        t->cap = 2 * (t->n + (size_t)k + 1);
        t->s = realloc(t->s, t->cap);
        if (!t->s)
            exit(2);
    }
    va_start(ap, fmt);
    vsnprintf(t->s + t->n, (size_t)k + 1, fmt, ap);
    va_end(ap);
    t->n += (size_t)k;
}

/* Everything written to f, as a string. */
static char *slurp(FILE *f)
{
    long n = ftell(f);
    char *s = calloc(1, (size_t)(n > 0 ? n : 0) + 1);
    rewind(f);
    if (n > 0 && fread(s, 1, (size_t)n, f) != (size_t)n)
        s[0] = '\0';
    return s;
}

/* Value of e with state x (symbol id 0) and der__x (1) set, everything else 0. */
static double at(aero_model *m, gx_ex e, double x)
{
    int n = gx_symbol_count(m->gx);
    gx_ex *syms = calloc((size_t)n + 1, sizeof *syms), *vals = calloc((size_t)n + 1, sizeof *vals);
    for (int id = 0; id < n; id++) {
        syms[id] = gx_symbol_by_id(m->gx, id);
        vals[id] = gx_number(m->gx, id == 0 ? x : 0);
    }
    double v = NAN;
    gx_ex r = gx_subs(m->gx, e, n, syms, vals);
    if (r < 0 || gx_to_double(m->gx, r, &v) != 0)
        v = NAN;
    free(syms);
    free(vals);
    return v;
}

#define NTERMS 100000

/* der(x) = x + x^2 + ... + x^N: df/dx at x = 1 is N(N+1)/2; and -x + x + x ... + x (the issue's
 * form): df/dx = N - 2. */
static void test_flat_sum(void)
{
    for (int form = 0; form < 2; form++) {
        text t = {0};
        put(&t, "model flat \"a flat sum\"\nstates x\nder(x) = ");
        for (int k = 1; k <= NTERMS; k++) {
            if (form == 0)
                put(&t, k == 1 ? "x" : " + x^%d", k);
            else
                put(&t, k == 1 ? "-x" : "+x");
        }
        put(&t, "\n");
        aero_diag d;
        aero_diag_init(&d, stderr);
        aero_model *m = NULL;
        aero_derived *dv = NULL;
        int rc = aero_derive("flat.aero", t.s, t.n, &d, &m, &dv);
        CHECK(rc == 0 && d.errors == 0);
        if (rc == 0) {
            double want = form == 0 ? (double)NTERMS * (NTERMS + 1) / 2 : NTERMS - 2;
            double got = at(m, dv->fx[0], 1.0);
            CHECK(got == want);
            if (got != want)
                fprintf(stderr, "    form %d: df/dx(1) = %.17g, want %.17g\n", form, got, want);
        }
        aero_derived_free(dv);
        aero_model_free(m);
        free(t.s);
    }
}

/* let a1 = x, let a2 = a1*x, ..., written last first; der(x) = aN. */
static void test_let_chain(int cycle)
{
    text t = {0};
    put(&t, "model chain \"a chain of lets\"\nstates x\n");
    for (int k = NTERMS; k >= 1; k--) {
        if (k == 1)
            put(&t, cycle ? "let a1 = a%d*x\n" : "let a1 = x\n", NTERMS);
        else
            put(&t, "let a%d = a%d*x\n", k, k - 1);
    }
    put(&t, "der(x) = -a%d\n", NTERMS);
    FILE *out = tmpfile();
    aero_diag d;
    aero_diag_init(&d, out);
    aero_model *m = aero_parse_text("chain.aero", t.s, t.n, &d);
    CHECK(m != NULL && d.errors == 0);
    if (m) {
        int rc = aero_symbols(m, &d);
        char *msgs = slurp(out);
        if (!cycle) {
            CHECK(rc == 0 && d.errors == 0);
            /* Dependency order: a1, a2, ... */
            int ordered = m->ndef == NTERMS;
            for (int k = 0; ordered && k < m->ndef; k++) {
                char want[32];
                snprintf(want, sizeof want, "a%d", k + 1);
                ordered = strcmp(m->defs[k].var.name, want) == 0;
            }
            CHECK(ordered);
        } else {
            CHECK(rc != 0 && d.errors == 1);
            CHECK(strstr(msgs, "error: definitions form a cycle: a") != NULL);
        }
        free(msgs);
        aero_model_free(m);
    }
    fclose(out);
    free(t.s);
}

/* The one message of expr_check on text, at t.aero:3:10. */
static char *expr_message(const char *s, int *errors)
{
    FILE *out = tmpfile();
    aero_diag d;
    aero_diag_init(&d, out);
    aero_expr_src src = {(char *)s, {"t.aero", 3, 10}, 0, NULL, NULL};
    expr_info info;
    *errors = expr_check(&src, &d, &info);
    if (*errors == 0)
        expr_info_free(&info);
    char *msg = slurp(out);
    fclose(out);
    return msg;
}

static void test_depth(void)
{
    int n = NTERMS, errors;
    char want[200];
    text t = {0};
    /* ((((x+1)+1)...)+1): n nested sums. The first too deep is sum number 1000 from the inside,
     * whose first operand is the group opening at offset n - 999. */
    for (int k = 0; k < n; k++)
        put(&t, "(");
    put(&t, "x");
    for (int k = 0; k < n; k++)
        put(&t, "+1)");
    char *msg = expr_message(t.s, &errors);
    snprintf(want, sizeof want, "t.aero:3:%d: error: expression nested too deeply (%d levels; "
             "the limit is %d)\n", 10 + n - 999, n + 1, EXPR_MAX_DEPTH);
    CHECK(errors == 1 && strcmp(msg, want) == 0);
    if (strcmp(msg, want) != 0)
        fprintf(stderr, "    got  %s    want %s", msg, want);
    free(msg);

    /* Parentheses alone add no level: ((((x)))) is x. */
    t.n = 0;
    for (int k = 0; k < n; k++)
        put(&t, "(");
    put(&t, "x");
    for (int k = 0; k < n; k++)
        put(&t, ")");
    msg = expr_message(t.s, &errors);
    CHECK(errors == 0 && msg[0] == '\0');
    free(msg);

    /* - - - ... x and sin(sin(...)): too deep as well, and the limit itself is accepted. */
    t.n = 0;
    for (int k = 0; k < n; k++)
        put(&t, "-");
    put(&t, "x");
    msg = expr_message(t.s, &errors);
    CHECK(errors == 1 && strstr(msg, "error: expression nested too deeply (100001 levels; "));
    free(msg);
    t.n = 0;
    for (int k = 1; k < EXPR_MAX_DEPTH; k++)
        put(&t, "sin(");
    put(&t, "x");
    for (int k = 1; k < EXPR_MAX_DEPTH; k++)
        put(&t, ")");
    msg = expr_message(t.s, &errors);
    CHECK(errors == 0 && msg[0] == '\0');
    free(msg);

    /* In a model: the error at the file's line and column. */
    t.n = 0;
    put(&t, "model deep \"deep\"\nstates x\nder(x) = ");
    for (int k = 0; k < n; k++)
        put(&t, "(x*");
    put(&t, "x");
    for (int k = 0; k < n; k++)
        put(&t, ")");
    put(&t, "\n");
    FILE *out = tmpfile();
    aero_diag d;
    aero_diag_init(&d, out);
    aero_model *m = NULL;
    aero_derived *dv = NULL;
    CHECK(aero_derive("deep.aero", t.s, t.n, &d, &m, &dv) != 0 && d.errors == 1);
    msg = slurp(out);
    CHECK(strncmp(msg, "deep.aero:3:", 12) == 0 &&
          strstr(msg, "error: expression nested too deeply (100001 levels; the limit is 1000)"));
    free(msg);
    fclose(out);
    aero_derived_free(dv);
    aero_model_free(m);
    free(t.s);
}

/* The model's diagnostics, or NULL and *m set when it passes the front half. */
static char *derive_messages(const char *model, aero_model **m, aero_derived **dv)
{
    FILE *out = tmpfile();
    aero_diag d;
    aero_diag_init(&d, out);
    *m = NULL;
    *dv = NULL;
    int rc = aero_derive("budget.aero", model, strlen(model), &d, m, dv);
    char *msg = slurp(out);
    fclose(out);
    if (rc == 0) {
        free(msg);
        return NULL;
    }
    return msg;
}

static void test_budget(void)
{
    static const struct {
        const char *model, *want;
    } cases[] = {
        {"model b \"b\"\nstates x\nparam k = 2^(2^(2^(2^5)))\nder(x) = -k*x\n",
         "budget.aero:3:14: error: constant too large\n"},
        {"model b \"b\"\nstates x\nder(x) = 10^100000*x\n",
         "budget.aero:3:10: error: constant too large\n"},
        {"model b \"b\"\nstates x\nparam k = 10^6000*10^6000\nder(x) = -k*x\n",
         "budget.aero:3:11: error: constant too large\n"},
        {"model b \"b\"\nstates x\nder(x) = (2*x)^100000\n",
         "budget.aero:3:10: error: constant too large\n"},
        /* The exponent is exact only once the parameter is substituted. */
        {"model b \"b\"\nstates x\nparam a = 10\nparam b = a^a^a^a\nder(x) = -b*x\n",
         "budget.aero:4:11: error: the default of parameter 'b' is not a finite number\n"
         "budget.aero:4:11: note: constant too large\n"},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        aero_model *m;
        aero_derived *dv;
        char *msg = derive_messages(cases[k].model, &m, &dv);
        CHECK(msg && strcmp(msg, cases[k].want) == 0);
        if (msg && strcmp(msg, cases[k].want) != 0)
            fprintf(stderr, "    got  %s    want %s", msg, cases[k].want);
        free(msg);
        aero_derived_free(dv);
        aero_model_free(m);
    }
    /* Finite in floating point: (1/3)^1e9 underflows to 0; (1/2)^40000 too; 10^-5000*10^5001
     * stays exact (within the budget): 10. */
    aero_model *m;
    aero_derived *dv;
    char *msg = derive_messages("model b \"b\"\nstates x\nparam k = (1/3)^1e9\nparam h = "
                                "(1/2)^40000\nparam t = 10^-5000*10^5001\nder(x) = -k*x\n",
                                &m, &dv);
    CHECK(msg == NULL && m && m->np == 3);
    if (m && m->np == 3)
        CHECK(m->params[0].value == 0 && m->params[1].value == 0 && m->params[2].value == 10);
    free(msg);
    aero_derived_free(dv);
    aero_model_free(m);
}

int main(void)
{
    test_flat_sum();
    test_let_chain(0);
    test_let_chain(1);
    test_depth();
    test_budget();
    printf("%d passed, %d failed\n", passed, failed);
    return failed == 0 && passed > 0 ? 0 : 1;
}
