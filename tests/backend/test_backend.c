/* test_backend.c - unit tests of the back end: DAG folding and order, CSE, the C printer, templates, units. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "be_check.h"
#include "back/back.h"

/* ---- helpers -------------------------------------------------------------- */

static aero_dag *g;

static int X(int i) { return aero_dag_leaf(g, AN_X, i); }
static int P(int i) { return aero_dag_leaf(g, AN_P, i); }
static int U(int i) { return aero_dag_leaf(g, AN_U, i); }
static int N(double v) { return aero_dag_number(g, v); }
static int Q(long a, long b) { return aero_dag_rational(g, a, b); }
static int add2(int a, int b) { return aero_dag_add2(g, a, b); }
static int add3(int a, int b, int c) { int v[3] = {a, b, c}; return aero_dag_add(g, 3, v); }
static int mul2(int a, int b) { return aero_dag_mul2(g, a, b); }
static int mul3(int a, int b, int c) { int v[3] = {a, b, c}; return aero_dag_mul(g, 3, v); }
static int pw(int a, int b) { return aero_dag_pow(g, a, b); }
static int neg(int a) { return mul2(N(-1), a); }
static int call1(aero_fn f, int a) { return aero_dag_call(g, f, 1, &a); }
static int call2(aero_fn f, int a, int b) { int v[2] = {a, b}; return aero_dag_call(g, f, 2, v); }
static int call3(aero_fn f, int a, int b, int c) { int v[3] = {a, b, c}; return aero_dag_call(g, f, 3, v); }

/* The expression printed without temporaries (static buffer). */
static const char *pr(int node)
{
    static char out[4096];
    aero_buf b = {0};
    char err[200];
    if (aero_print_expr(&b, g, node, NULL, err, sizeof err) < 0) {
        snprintf(out, sizeof out, "<refused: %s>", err);
    } else {
        snprintf(out, sizeof out, "%s", b.s ? b.s : "");
    }
    aero_buf_free(&b);
    return out;
}

/* A lowered and printed body for outputs f[0..n). Caller frees. */
static char *body_of(const int *nodes, int n, aero_lowered *Lout)
{
    aero_output outs[16];
    for (int i = 0; i < n; i++) {
        outs[i].array = "f";
        outs[i].index = i;
        outs[i].node = nodes[i];
        outs[i].comment = NULL;
    }
    aero_lowered L;
    if (aero_lower(g, outs, n, &L) < 0) return NULL;
    aero_buf b = {0};
    char err[200];
    if (aero_print_body(&b, g, &L, outs, NULL, err, sizeof err) < 0) {
        aero_buf_free(&b);
        aero_lowered_free(&L);
        return NULL;
    }
    if (Lout)
        *Lout = L;
    else
        aero_lowered_free(&L);
    return b.s;
}

static int count_of(const char *hay, const char *needle)
{
    int n = 0;
    for (const char *p = hay; (p = strstr(p, needle)); p += strlen(needle)) n++;
    return n;
}

/* Every temporary tN used in body is declared before its first use. */
static int temps_declared_before_use(const char *body)
{
    char decl[32];
    for (int t = 0; t < 10000; t++) {
        snprintf(decl, sizeof decl, "const double t%d = ", t);
        const char *d = strstr(body, decl);
        char use[32];
        snprintf(use, sizeof use, "t%d", t);
        /* first use as a whole word */
        const char *u = body;
        const char *first = NULL;
        size_t ul = strlen(use);
        while ((u = strstr(u, use))) {
            char before = u == body ? ' ' : u[-1], after = u[ul];
            if (!(before >= 'a' && before <= 'z') && !(after >= '0' && after <= '9')) {
                first = u;
                break;
            }
            u += ul;
        }
        if (!first) return 1; /* no more temporaries */
        if (!d || first < d + strlen("const double ")) return 0;
    }
    return 1;
}

/* ---- numbers ---------------------------------------------------------- */

static void test_numbers(void)
{
    char s[40];
    aero_format_double(s, sizeof s, 2.0);
    CHECK_STR(s, "2.0");
    aero_format_double(s, sizeof s, 0.5);
    CHECK_STR(s, "0.5");
    aero_format_double(s, sizeof s, 0.1);
    CHECK_STR(s, "0.1");
    aero_format_double(s, sizeof s, 1e-3);
    CHECK_STR(s, "0.001");
    aero_format_double(s, sizeof s, 1e20);
    CHECK_STR(s, "1e+20");
    aero_format_double(s, sizeof s, -0.0);
    CHECK_STR(s, "0.0");
    /* The one-digit integers are formatted without printf: its text, up to the first that is
     * not one ("%.1g" of 10 is 1e+01, which reads back as 10). */
    aero_format_double(s, sizeof s, 9.0);
    CHECK_STR(s, "9.0");
    aero_format_double(s, sizeof s, -7.0);
    CHECK_STR(s, "-7.0");
    aero_format_double(s, sizeof s, 10.0);
    CHECK_STR(s, "1e+01");
    aero_format_double(s, sizeof s, -9.5);
    CHECK_STR(s, "-9.5");
    aero_format_double(s, sizeof s, 1e300);
    CHECK_STR(s, "1e+300");
    /* The shortest text that reads back exactly (16 digits here). */
    aero_format_double(s, sizeof s, 1.0 / 3.0);
    CHECK_STR(s, "0.3333333333333333");
    aero_format_double(s, sizeof s, 0.1 + 0.2);
    CHECK_STR(s, "0.30000000000000004");
    aero_format_double(s, sizeof s, -1234.5);
    CHECK_STR(s, "-1234.5");
    CHECK(aero_format_double(s, sizeof s, INFINITY) < 0);
    CHECK(aero_format_double(s, sizeof s, NAN) < 0);
    /* Every literal reads back as the same double and is a double literal. */
    unsigned long long state = 12345;
    int roundtrip = 1, literal = 1;
    for (int i = 0; i < 20000; i++) {
        state = state * 6364136223846793005ULL + 1442695040888963407ULL;
        unsigned long long bits = state;
        double v;
        memcpy(&v, &bits, sizeof v);
        if (!isfinite(v)) continue;
        aero_format_double(s, sizeof s, v);
        if (strtod(s, NULL) != v) roundtrip = 0;
        if (!strpbrk(s, ".e")) literal = 0;
    }
    CHECK(roundtrip);
    CHECK(literal);
    /* In expressions: the rational 1/3 as its double, integers with ".0". */
    CHECK_STR(pr(Q(1, 3)), "0.3333333333333333");
    CHECK_STR(pr(N(7)), "7.0");
    CHECK_STR(pr(N(-7)), "-7.0");
}

/* ---- folding and canonical order ------------------------------------------- */

static void test_folding(void)
{
    int x = X(0), y = X(1), z = X(2);
    CHECK(mul2(x, N(1)) == x);
    CHECK(add2(x, N(0)) == x);
    CHECK(mul2(x, N(0)) == N(0));
    CHECK(mul3(N(2), x, N(3)) == mul2(N(6), x));
    CHECK(add3(N(2), x, N(-2)) == x);
    CHECK(add2(x, x) == mul2(N(2), x));
    CHECK(add2(mul2(N(3), x), neg(x)) == mul2(N(2), x));
    CHECK(mul2(x, x) == pw(x, N(2)));
    CHECK(mul2(pw(x, N(2)), pw(x, N(-2))) == N(1));
    CHECK(mul3(Q(1, 3), N(3), x) == x); /* exact rationals */
    CHECK(pw(x, N(1)) == x);
    CHECK(pw(x, N(0)) == N(1));
    CHECK(pw(N(2), Q(1, 2)) == N(sqrt(2.0)));
    CHECK(pw(N(2), N(10)) == N(1024));
    CHECK(pw(pw(x, Q(1, 2)), N(4)) == pw(x, N(2)));
    CHECK(call1(AF_SIN, N(0)) == N(0));
    CHECK(call3(AF_IFPOS, N(1), x, y) == x);
    CHECK(call3(AF_IFNONNEG, N(0), x, y) == x);
    CHECK(call3(AF_IFPOS, N(0), x, y) == y);
    CHECK(N(0.5) == Q(1, 2)); /* a float half and the rational are one node */
    CHECK(N(-0.0) == N(0.0));

    /* Operand order does not matter: one node. */
    CHECK(add3(x, y, z) == add3(z, x, y));
    CHECK(mul3(x, y, z) == mul3(y, z, x));
    CHECK(add2(mul2(x, y), z) == add2(z, mul2(y, x)));
    /* The canonical order is a total order consistent with identity. */
    int ids[6] = {x, y, z, add2(x, y), mul2(x, z), call1(AF_COS, y)};
    int consistent = 1;
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) {
            int c = aero_dag_compare(g, ids[i], ids[j]), d = aero_dag_compare(g, ids[j], ids[i]);
            if ((i == j) != (c == 0) || (c > 0) != (d < 0)) consistent = 0;
        }
    CHECK(consistent);

    /* Sign normal form: a - b and b - a are one node and its negation. */
    int amb = add2(x, neg(y)), bma = add2(y, neg(x));
    CHECK(amb == neg(bma) || bma == neg(amb));
    /* Common factors leave a sum: p*x*y + p*x*z = p*x*(y + z). */
    CHECK(add2(mul3(P(0), x, y), mul3(P(0), x, z)) == mul3(P(0), x, add2(y, z)));
    /* A product's sign is outermost; its factors stay whole (y*z may be a
     * shared def): x * (-(y*z)) is -(x * (y*z)). */
    int yz = mul2(y, z), sgn = mul2(x, neg(yz));
    CHECK(g->nodes[sgn].kind == AN_MUL && g->nodes[aero_kids(g, sgn)[0]].v == -1.0);
    CHECK(sgn == mul3(N(-1), x, yz));
    int pos_factors = 1;
    for (int i = 1; i < g->nodes[sgn].nkids; i++) {
        int k = aero_kids(g, sgn)[i];
        if (g->nodes[k].kind == AN_MUL && g->nodes[aero_kids(g, k)[0]].kind == AN_NUM &&
            g->nodes[aero_kids(g, k)[0]].v < 0)
            pos_factors = 0;
    }
    CHECK(pos_factors);
    CHECK(pw(neg(yz), N(2)) == pw(yz, N(2)));
    CHECK(pw(neg(yz), N(3)) == neg(pw(yz, N(3))));

    /* Refusals of constants that are not finite. */
    CHECK(aero_dag_number(g, INFINITY) < 0);
    CHECK(aero_dag_number(g, NAN) < 0);
    CHECK(aero_dag_rational(g, 1, 0) < 0);
    CHECK(pw(N(0), N(-1)) < 0);
    CHECK(strstr(g->err, "finite") != NULL);
    CHECK(call1(AF_LOG, N(0)) < 0);
    CHECK(pw(N(-1), Q(1, 2)) < 0);
    CHECK(aero_dag_call(g, AF_COUNT, 1, &x) < 0);
    CHECK(aero_dag_call(g, (aero_fn)-1, 1, &x) < 0);
    CHECK(call2(AF_SIN, x, y) < 0); /* wrong arity */
    CHECK(aero_fn_lookup("abs") == AF_FABS);
    CHECK(aero_fn_lookup("fmin") == AF_FMIN);
    CHECK(aero_fn_lookup("erf") == -1);
    CHECK(aero_fn_lookup("csgn") == -1);
}

/* ---- the printer ----------------------------------------------------------- */

static void test_printer(void)
{
    int x = X(0), y = X(1);
    CHECK_STR(pr(pw(x, N(2))), "x[0]*x[0]");
    CHECK_STR(pr(pw(x, N(3))), "x[0]*x[0]*x[0]");
    CHECK_STR(pr(pw(x, N(4))), "(x[0]*x[0])*(x[0]*x[0])");
    CHECK_STR(pr(pw(x, N(5))), "(x[0]*x[0])*(x[0]*x[0])*x[0]");
    CHECK_STR(pr(pw(x, N(9))), "pow(x[0], 9.0)");
    CHECK_STR(pr(pw(x, N(-1))), "1.0/x[0]");
    CHECK_STR(pr(pw(x, N(-2))), "1.0/(x[0]*x[0])");
    CHECK_STR(pr(pw(x, Q(1, 2))), "sqrt(x[0])");
    CHECK_STR(pr(pw(x, N(0.5))), "sqrt(x[0])");
    CHECK_STR(pr(pw(x, Q(-1, 2))), "1.0/sqrt(x[0])");
    CHECK_STR(pr(pw(x, Q(3, 2))), "x[0]*sqrt(x[0])");
    CHECK_STR(pr(pw(x, Q(-3, 2))), "1.0/(x[0]*sqrt(x[0]))");
    CHECK_STR(pr(pw(x, Q(5, 2))), "x[0]*x[0]*sqrt(x[0])");
    CHECK_STR(pr(pw(x, Q(1, 3))), "pow(x[0], 0.3333333333333333)");
    CHECK_STR(pr(pw(x, y)), "pow(x[0], x[1])");
    CHECK_STR(pr(pw(add2(x, y), N(2))), "(x[0] + x[1])*(x[0] + x[1])");
    CHECK_STR(pr(pw(add2(x, y), N(-1))), "1.0/(x[0] + x[1])");

    /* Products, quotients and signs. */
    CHECK_STR(pr(mul2(N(2), x)), "2.0*x[0]");
    CHECK_STR(pr(neg(x)), "-x[0]");
    CHECK_STR(pr(mul2(P(0), pw(x, N(-1)))), "p[0]/x[0]");
    CHECK_STR(pr(mul3(N(-2), x, pw(y, N(-2)))), "-2.0*x[0]/(x[1]*x[1])");
    CHECK_STR(pr(mul3(P(0), pw(x, N(-1)), pw(y, N(-1)))), "p[0]/(x[0]*x[1])");
    CHECK_STR(pr(mul2(x, pw(add2(y, P(0)), N(-1)))), "x[0]/(p[0] + x[1])");
    CHECK_STR(pr(mul2(N(3), pw(x, Q(-1, 2)))), "3.0/sqrt(x[0])");
    /* Sums: positive terms first; a subtracted sum keeps its parentheses. */
    CHECK_STR(pr(add2(x, neg(y))), "x[0] - x[1]");
    CHECK_STR(pr(add2(neg(x), y)), "x[1] - x[0]");
    CHECK_STR(pr(add2(neg(x), neg(y))), "-x[0] - x[1]");
    CHECK_STR(pr(add2(P(0), neg(mul2(x, y)))), "p[0] - x[0]*x[1]");
    CHECK_STR(pr(add2(x, N(1.0 / 3.0))), "0.3333333333333333 + x[0]");
    int s = add2(x, y);
    CHECK_STR(pr(mul2(P(0), s)), "p[0]*(x[0] + x[1])");
    CHECK_STR(pr(mul2(s, add2(P(0), P(1)))), "(p[0] + p[1])*(x[0] + x[1])");
    CHECK_STR(pr(add2(P(0), neg(mul2(P(1), s)))), "p[0] - p[1]*(x[0] + x[1])");
    /* The sign of a product is taken by a sum in it: -(a - b)*c as (b - a)*c. */
    CHECK_STR(pr(mul3(N(-1), add2(x, neg(y)), P(0))), "p[0]*(x[1] - x[0])");
    CHECK_STR(pr(mul2(N(-2), add2(x, y))), "2.0*(-x[0] - x[1])");

    /* Functions. */
    CHECK_STR(pr(call1(AF_SIN, x)), "sin(x[0])");
    CHECK_STR(pr(call2(AF_ATAN2, x, y)), "atan2(x[0], x[1])");
    CHECK_STR(pr(call1(AF_FABS, x)), "fabs(x[0])");
    CHECK_STR(pr(call2(AF_FMIN, x, U(0))), "fmin(x[0], u[0])");
    CHECK_STR(pr(call2(AF_FMAX, x, U(0))), "fmax(x[0], u[0])");
    CHECK_STR(pr(call1(AF_SIGN, x)), "((double)((x[0] > 0) - (x[0] < 0)))");
    CHECK_STR(pr(call3(AF_IFPOS, x, y, P(0))), "(x[0] > 0 ? x[1] : p[0])");
    CHECK_STR(pr(call3(AF_IFNONNEG, s, y, P(0))), "((x[0] + x[1]) >= 0 ? x[1] : p[0])");
    CHECK_STR(pr(call1(AF_EXP, neg(x))), "exp(-x[0])");
    CHECK_STR(pr(mul2(x, call1(AF_EXP, neg(x)))), "x[0]*exp(-x[0])");
    CHECK_STR(pr(aero_dag_leaf(g, AN_XD, 3)), "xd[3]");

    /* Nothing ever prints "--" (a decrement) or "+ -". */
    int e1 = add3(neg(x), neg(mul2(y, neg(P(0)))), neg(add2(x, neg(y))));
    int e2 = mul3(neg(x), neg(add2(y, N(-3))), pw(add2(neg(x), y), N(-3)));
    CHECK(!strstr(pr(e1), "--") && !strstr(pr(e1), "+ -"));
    CHECK(!strstr(pr(e2), "--") && !strstr(pr(e2), "+ -"));

    /* Refusals: anything the printer does not know is an error, not text. */
    aero_buf b = {0};
    char err[200] = "";
    int bad = call1(AF_COS, add2(x, P(3)));
    int saved = g->nodes[bad].fn;
    g->nodes[bad].fn = AF_COUNT + 3;
    CHECK(aero_print_expr(&b, g, bad, NULL, err, sizeof err) < 0);
    CHECK(strstr(err, "unknown function") != NULL);
    g->nodes[bad].fn = saved;
    int kind = g->nodes[bad].kind;
    g->nodes[bad].kind = 42;
    CHECK(aero_print_expr(&b, g, bad, NULL, err, sizeof err) < 0);
    g->nodes[bad].kind = kind;
    int num = N(1234.5), withnum = add2(x, num);
    g->nodes[num].v = NAN;
    CHECK(aero_print_expr(&b, g, withnum, NULL, err, sizeof err) < 0);
    CHECK(strstr(err, "finite") != NULL);
    g->nodes[num].v = 1234.5;
    CHECK(aero_print_expr(&b, g, -5, NULL, err, sizeof err) < 0);
    aero_buf_free(&b);
}

/* ---- CSE and lowering ------------------------------------------------------ */

static void test_cse(void)
{
    int x = X(0), y = X(1);
    int s = call1(AF_SIN, x);
    /* sin(x) used in two outputs and in a power: computed once. */
    int outs[3] = {add2(mul2(P(0), s), y), mul2(s, y), pw(s, N(2))};
    aero_lowered L;
    char *body = body_of(outs, 3, &L);
    CHECK(body != NULL);
    if (body) {
        CHECK(count_of(body, "sin(") == 1);
        CHECK(temps_declared_before_use(body));
        CHECK(strstr(body, "t0*t0") != NULL); /* the square of the temporary */
    }
    CHECK(L.ops_after < L.ops_before);
    /* before: (p*sin + y) 3, sin*y 2, sin^2 = sin*sin 2 -> 7; after: sin 1,
     * p*t 1, + 1, t*y 1, t*t 1 -> 5 */
    CHECK(L.ops_before == 7);
    CHECK(L.ops_after == 5);
    CHECK(L.uses_leaf[AN_X] && L.uses_leaf[AN_P] && !L.uses_leaf[AN_U] && !L.uses_leaf[AN_XD]);
    aero_lowered_free(&L);
    free(body);

    /* Zeros are written, after everything else. */
    int z[3] = {N(0), mul2(x, y), N(0)};
    body = body_of(z, 3, NULL);
    CHECK(body && strstr(body, "    f[1] = x[0]*x[1];\n    f[0] = 0.0;\n    f[2] = 0.0;\n"));
    free(body);

    /* Shared leading products: p0*p1 computed once. */
    int pp[3] = {mul3(P(0), P(1), x), mul3(P(0), P(1), y), mul3(P(0), P(1), call1(AF_COS, y))};
    body = body_of(pp, 3, NULL);
    CHECK(body && count_of(body, "p[0]*p[1]") == 1);
    CHECK(body && temps_declared_before_use(body));
    free(body);

    /* A pair shared away from the front of the products: x0*x2 once. */
    int z2 = X(2);
    int sc[3] = {mul3(P(0), x, z2), mul3(P(1), x, z2), mul3(U(0), x, z2)};
    body = body_of(sc, 3, NULL);
    CHECK(body && count_of(body, "x[0]*x[2]") == 1);
    CHECK(body && count_of(body, "*") == 4); /* x0*x2, then one product each */
    CHECK(body && temps_declared_before_use(body));
    free(body);

    /* 1/b^2 from 1/b, and 1/b from 1/sqrt(b): one division, one sqrt. */
    int rb = add2(x, y);
    int rc[3] = {pw(rb, N(-1)), mul2(P(0), pw(rb, N(-2))), pw(rb, Q(-1, 2))};
    body = body_of(rc, 3, NULL);
    CHECK(body && count_of(body, "1.0/") == 1);
    CHECK(body && count_of(body, "sqrt(") == 1);
    CHECK(body && temps_declared_before_use(body));
    free(body);

    /* One sqrt for all the half powers of a base; the reciprocal reuses it. */
    int b = add2(x, y);
    int hp[3] = {pw(b, Q(1, 2)), pw(b, Q(-1, 2)), mul2(P(0), pw(b, Q(-3, 2)))};
    body = body_of(hp, 3, NULL);
    CHECK(body && count_of(body, "sqrt(") == 1);
    CHECK(body && temps_declared_before_use(body));
    free(body);

    /* A def-like shared sum: hoisted because used twice, with no copies. */
    int v = add3(pw(x, N(2)), pw(y, N(2)), N(1));
    int dv[2] = {mul2(P(0), v), call1(AF_LOG, v)};
    body = body_of(dv, 2, NULL);
    CHECK(body && count_of(body, "x[0]*x[0]") == 1);
    CHECK(body && !strstr(body, "= t0;"));
    free(body);
}

/* Products nest (a product factor stays whole in the DAG: it may be a shared
 * def), so S*(x0 + x1) times 1/m is (S*X)*(1/m). The parameter-only part
 * S*(1/m) of two such entries is one temporary, as in X/m of a force. */
static void test_nested_pairs(void)
{
    int minv = pw(P(1), N(-1));
    int o[2] = {mul2(mul2(P(0), add2(X(0), X(1))), minv),
                mul2(mul2(P(0), add2(X(0), U(0))), minv)};
    aero_lowered L;
    char *body = body_of(o, 2, &L);
    CHECK(body != NULL);
    if (body) {
        CHECK(count_of(body, "p[0]") == 1); /* S is multiplied once */
        CHECK(count_of(body, "1.0/p[1]") == 1);
        /* S*t0, then one product per entry */
        CHECK(count_of(body, "*") == 3);
        CHECK(temps_declared_before_use(body));
    }
    /* 1/m 1, S*(1/m) 1, per entry one + and one * -> 6 (each entry alone:
     * one +, S*X and the division -> 3, 6 in all; with S multiplied per
     * entry it would be 7) */
    CHECK(L.ops_before == 6);
    CHECK(L.ops_after == 6);
    aero_lowered_free(&L);
    free(body);

    /* A nested product with a denominator of its own is left whole
     * (p[0]/x[0]*t0): its division stays where it is. */
    int d[2] = {mul2(mul2(P(0), pw(X(0), N(-1))), minv), mul2(mul2(P(0), X(1)), minv)};
    body = body_of(d, 2, NULL);
    CHECK(body && count_of(body, "1.0/p[1]") == 1);
    CHECK(body && temps_declared_before_use(body));
    free(body);
}

/* The same expressions built in different orders, with different node ids,
 * print the same text. */
static char *build_in_order(int variant)
{
    aero_dag *saved = g;
    g = aero_dag_new();
    if (variant) { /* shift every id, create in another order */
        for (int i = 0; i < 37; i++) (void)add2(X(i % 5), N(i));
        (void)call1(AF_TAN, U(1));
    }
    int x = X(0), y = X(1), z = X(2);
    int terms[4] = {mul3(P(1), x, call1(AF_SIN, y)), neg(mul2(P(2), z)), pw(x, N(2)),
                    mul2(call1(AF_COS, z), add2(y, neg(x)))};
    if (variant) {
        int t = terms[0];
        terms[0] = terms[3];
        terms[3] = t;
        t = terms[1];
        terms[1] = terms[2];
        terms[2] = t;
    }
    int e0 = aero_dag_add(g, 4, terms);
    int e1 = variant ? mul2(call1(AF_SIN, y), add2(neg(x), y)) : mul2(add2(y, neg(x)), call1(AF_SIN, y));
    int outs[2] = {e0, e1};
    char *body = body_of(outs, 2, NULL);
    aero_dag_free(g);
    g = saved;
    return body;
}

static void test_order_independence(void)
{
    char *a = build_in_order(0), *b = build_in_order(1);
    CHECK(a && b && !strcmp(a, b));
    if (a && b && strcmp(a, b)) fprintf(stderr, "--- first:\n%s--- second:\n%s", a, b);
    free(a);
    free(b);
}

/* ---- templates ------------------------------------------------------------- */

static int fill(const char *tmpl, const aero_slot *slots, int n, char **out, FILE *msgs)
{
    aero_diag d;
    aero_diag_init(&d, msgs);
    aero_buf b = {0};
    int errs = aero_template_fill("t.in", tmpl, strlen(tmpl), slots, n, &b, &d);
    *out = b.s;
    return errs;
}

static void test_templates(void)
{
    FILE *msgs = tmpfile();
    const char *good = "%%# a template\n"
                       "%%# slot head: block\n"
                       "%%# slot name: value\n"
                       "%%slot head%%\n"
                       "int %%name%%_f(void) { return %%name%%_g(); }\n"
                       "  %%slot body%%  \n"
                       "end\n";
    const char *good_contract_body = "%%# slot body: block\n";
    char tmpl[1024];
    snprintf(tmpl, sizeof tmpl, "%s%s", good_contract_body, good);
    aero_slot slots[3] = {{"head", "/* head */\n", 1}, {"name", "m", 0}, {"body", "x;\ny;", 1}};
    char *out = NULL;
    CHECK(fill(tmpl, slots, 3, &out, msgs) == 0);
    CHECK_STR(out, "/* head */\nint m_f(void) { return m_g(); }\nx;\ny;\nend\n");
    free(out);

    /* A filled slot the template does not use (missing from the template). */
    aero_slot extra[4] = {slots[0], slots[1], slots[2], {"tail", "t", 0}};
    CHECK(fill(tmpl, extra, 4, &out, msgs) == 1);
    free(out);
    /* A slot used but not filled (unknown to the generator). */
    CHECK(fill(tmpl, slots, 2, &out, msgs) >= 1);
    free(out);
    /* A block used twice. */
    snprintf(tmpl, sizeof tmpl, "%s%s%%%%slot head%%%%\n", good_contract_body, good);
    CHECK(fill(tmpl, slots, 3, &out, msgs) == 1);
    free(out);
    /* A slot filled twice. */
    aero_slot twice[4] = {slots[0], slots[1], slots[2], {"name", "n", 0}};
    snprintf(tmpl, sizeof tmpl, "%s%s", good_contract_body, good);
    CHECK(fill(tmpl, twice, 4, &out, msgs) >= 1);
    free(out);
    /* Not in the contract. */
    CHECK(fill(good, slots, 3, &out, msgs) == 1);
    free(out);
    /* In the contract, not used. */
    snprintf(tmpl, sizeof tmpl, "%%%%# slot ghost: value\n%s%s", good_contract_body, good);
    CHECK(fill(tmpl, slots, 3, &out, msgs) == 1);
    free(out);
    /* A block used inline, a value used as a block. */
    const char *mixed = "%%# slot head: b\n%%# slot name: v\nx %%head%%\n%%slot name%%\n";
    CHECK(fill(mixed, slots, 2, &out, msgs) == 2);
    free(out);
    /* Unterminated and malformed slots. */
    const char *unterminated = "%%# slot name: v\nint %%name;\n";
    CHECK(fill(unterminated, slots + 1, 1, &out, msgs) >= 1);
    free(out);
    const char *malformed = "%%# slot name: v\n%%name%% %%slot name%%\n";
    CHECK(fill(malformed, slots + 1, 1, &out, msgs) >= 1);
    free(out);
    /* Conditions: the lines of a false %%if go nowhere, but their slots count as used. */
    const char *cond = "%%# slot on: value\n%%# slot name: value\n%%# slot head: block\n"
                       "a\n%%if on%%\nint %%name%%;\n%%slot head%%\n%%endif%%\nb\n";
    aero_slot yes[3] = {{"on", "1", 0}, {"name", "m", 0}, {"head", "h;\n", 1}};
    CHECK(fill(cond, yes, 3, &out, msgs) == 0);
    CHECK_STR(out, "a\nint m;\nh;\nb\n");
    free(out);
    aero_slot no[3] = {{"on", "", 0}, {"name", "m", 0}, {"head", "h;\n", 1}};
    CHECK(fill(cond, no, 3, &out, msgs) == 0);
    CHECK_STR(out, "a\nb\n");
    free(out);
    /* ... unmatched, nested, malformed, or on a slot the generator does not fill. */
    CHECK(fill("%%# slot on: v\n%%if on%%\nx\n", yes, 1, &out, msgs) == 1);
    free(out);
    CHECK(fill("x\n%%endif%%\n", yes, 0, &out, msgs) == 1);
    free(out);
    CHECK(fill("%%# slot on: v\n%%if on%%\n%%if on%%\n%%endif%%\n", yes, 1, &out, msgs) == 1);
    free(out);
    CHECK(fill("%%# slot on: v\n%%if on\nx\n", yes, 1, &out, msgs) >= 1);
    free(out);
    CHECK(fill("%%# slot off: v\n%%if off%%\nx\n%%endif%%\n", yes, 1, &out, msgs) >= 1);
    free(out);
    /* The messages name the template file and line. */
    fflush(msgs);
    rewind(msgs);
    char text[8192];
    size_t n = fread(text, 1, sizeof text - 1, msgs);
    text[n] = '\0';
    CHECK(strstr(text, "t.in:") != NULL);
    CHECK(strstr(text, "used more than once") != NULL);
    CHECK(strstr(text, "not in the template's contract") != NULL);
    CHECK(strstr(text, "unknown slot 'body'") != NULL);
    CHECK(strstr(text, "is missing") != NULL);
    CHECK(strstr(text, "filled twice") != NULL);
    CHECK(strstr(text, "t.in:2:1: error: %%if without %%endif%%") != NULL);
    CHECK(strstr(text, "%%endif%% without %%if NAME%%") != NULL);
    CHECK(strstr(text, "conditions do not nest") != NULL);
    CHECK(strstr(text, "malformed condition") != NULL);
    fclose(msgs);
}

/* ---- units ------------------------------------------------------------------ */

static const char *unit(const char *num, const char *den, int tp)
{
    static char out[128];
    aero_unit_ratio(out, sizeof out, num, den, tp);
    return out;
}

static void test_units(void)
{
    CHECK_STR(unit("ft/s", "ft/s", -1), "1/s");           /* X_u */
    CHECK_STR(unit("rad/s", "ft/s", -1), "rad/(ft*s)");   /* M_w */
    CHECK_STR(unit("rad/s", "ft/s", 0), "rad/ft");        /* M_wdot */
    CHECK_STR(unit("rad/s", "rad", -1), "1/s^2");         /* M_de */
    CHECK_STR(unit("ft/s", "lbf", -1), "ft/(lbf*s^2)");   /* X_thrust */
    CHECK_STR(unit("rad", "rad/s", -1), "1");             /* phi_p */
    CHECK_STR(unit("ft/s", "rad", -1), "ft/(rad*s^2)");   /* X_theta */
    CHECK_STR(unit("slug*ft^2", "ft", 0), "ft*slug");
    CHECK_STR(unit("1/(ft*s)", "1", 0), "1/(ft*s)");
    CHECK_STR(unit("ft/s^2", "ft/s", 0), "1/s");
    CHECK_STR(unit("N m", "kg", 0), "N*m/kg");
    CHECK_STR(unit("m^-1", "s^(-2)", 0), "s^2/m");
    CHECK_STR(unit("deg/s", "deg", 0), "1/s");
    char out[64] = "x";
    CHECK(aero_unit_ratio(out, sizeof out, "", "ft", -1) < 0 && out[0] == '\0');
    CHECK(aero_unit_ratio(out, sizeof out, "ft/(s", "ft", -1) < 0 && out[0] == '\0');
    CHECK(aero_unit_ratio(out, sizeof out, "ft", "2*s", -1) < 0);
    CHECK(aero_unit_ratio(out, sizeof out, "ft$", "s", 0) < 0);
}

/* ---- strings in generated C ------------------------------------------------- */

static void test_c_strings(void)
{
    aero_buf b = {0};
    aero_buf_c_string(&b, "a\"b\\c\nd?\?=e\x01");
    CHECK_STR(b.s, "\"a\\\"b\\\\c\\nd?\\?=e\\001\"");
    aero_buf_free(&b);
    aero_buf_comment_text(&b, "x */ y /* z ?\?/");
    CHECK(b.s && !strstr(b.s, "*/") && !strstr(b.s, "/*") && !strstr(b.s, "?\?"));
    aero_buf_free(&b);
}

int main(void)
{
    g = aero_dag_new();
    if (!g) return 2;
    test_numbers();
    test_folding();
    test_printer();
    test_cse();
    test_nested_pairs();
    test_order_independence();
    test_templates();
    test_units();
    test_c_strings();
    aero_dag_free(g);
    return be_summary();
}
