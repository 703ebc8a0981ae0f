/* test_shim_funcs.c - the GiNaC shim: parsing, hand derivatives of every function, errors, numbers. */
#include <limits.h>
#include "testkit.h"

/* Three symbols x, y, z (ids 0, 1, 2). */
static gx_ctx *g;
static gx_ex X, Y, Z;

static gx_ex P(const char *text)
{
    gx_ex e = gx_parse(g, text);
    if (e < 0)
        printf("parse of '%s' failed: %s\n", text, gx_last_error(g, NULL, NULL));
    return e;
}

static double at(gx_ex e, double x, double y)
{
    gx_ex syms[3] = {X, Y, Z};
    double vals[3] = {x, y, 0.5};
    return tk_eval(g, e, 3, syms, vals);
}

/* d(text)/d(var) must equal the hand derivative symbolically and, at each point, the central
 * difference of the function itself (points are chosen away from any switching surface). */
typedef struct dcase {
    const char *text;
    int var; /* 0: x, 1: y */
    const char *hand;
    double pts[3][2];
} dcase;

static const dcase cases[] = {
    {"sin(x^2)", 0, "2*x*cos(x^2)", {{0.3, 0}, {1.7, 0}, {-2.2, 0}}},
    {"cos(x*y)", 0, "-y*sin(x*y)", {{0.3, 2}, {1.1, -0.4}, {-2, 3}}},
    {"tan(x)", 0, "1 + tan(x)^2", {{0.3, 0}, {-1.2, 0}, {1.4, 0}}},
    {"asin(x/2)", 0, "(1/2)/sqrt(1 - (x/2)^2)", {{0.3, 0}, {-1.5, 0}, {1.9, 0}}},
    {"acos(x)", 0, "-1/sqrt(1 - x^2)", {{0.3, 0}, {-0.8, 0}, {0.95, 0}}},
    {"atan(x/y)", 0, "y/(x^2 + y^2)", {{0.3, 2}, {-4, 0.5}, {1, -1}}},
    {"atan(x/y)", 1, "-x/(x^2 + y^2)", {{0.3, 2}, {-4, 0.5}, {1, -1}}},
    {"atan2(y, x)", 0, "-y/(x^2 + y^2)", {{1, 2}, {-3, 0.5}, {-1, -1}}},
    {"atan2(y, x)", 1, "x/(x^2 + y^2)", {{1, 2}, {-3, 0.5}, {-1, -1}}},
    {"exp(2*x)", 0, "2*exp(2*x)", {{0.3, 0}, {-1, 0}, {1.5, 0}}},
    {"log(x^2 + 1)", 0, "2*x/(x^2 + 1)", {{0.3, 0}, {-3, 0}, {7, 0}}},
    {"sqrt(x^2 + y^2)", 0, "x/sqrt(x^2 + y^2)", {{0.3, 2}, {-3, 0.5}, {4, -1}}},
    {"x^y", 1, "x^y*log(x)", {{0.3, 2}, {3, 0.5}, {4, -1}}},
    {"pi*x", 0, "pi", {{0.3, 0}, {-3, 0}, {4, 0}}},
    {"abs(x^3 - y)", 0, "3*x^2*signr(x^3 - y)", {{2, 1}, {0.5, 1}, {-1, 0}}},
    {"abs(x^3 - y)", 1, "-signr(x^3 - y)", {{2, 1}, {0.5, 1}, {-1, 0}}},
    {"sign(x)*y", 0, "0", {{2, 1}, {-0.5, 1}, {-1, 3}}},
    {"sign(x)*y", 1, "sign(x)", {{2, 1}, {-0.5, 1}, {-1, 3}}},
    {"min(x^2, y)", 0, "2*x*ifnonneg(y - x^2, 1, 0)", {{0.5, 1}, {2, 1}, {-3, 4}}},
    {"min(x^2, y)", 1, "ifnonneg(y - x^2, 0, 1)", {{0.5, 1}, {2, 1}, {-3, 4}}},
    {"max(x, 2*y)", 0, "ifnonneg(x - 2*y, 1, 0)", {{3, 1}, {1, 1}, {-3, -4}}},
    {"max(x, 2*y)", 1, "2*ifnonneg(x - 2*y, 0, 1)", {{3, 1}, {1, 1}, {-3, -4}}},
    {"ifpos(x - y, x^2, y^3)", 0, "2*x*ifpos(x - y, 1, 0)", {{3, 1}, {1, 2}, {-1, -3}}},
    {"ifpos(x - y, x^2, y^3)", 1, "3*y^2*ifpos(x - y, 0, 1)", {{3, 1}, {1, 2}, {-1, -3}}},
    {"ifnonneg(x, sin(x), -x)", 0, "cos(x)*ifnonneg(x, 1, 0) - ifnonneg(x, 0, 1)",
     {{0.5, 0}, {-0.5, 0}, {2, 0}}},
};

static void test_derivatives(void)
{
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        const dcase *k = &cases[c];
        gx_ex f = P(k->text), hand = P(k->hand);
        gx_ex var = k->var ? Y : X;
        gx_ex df = gx_diff(g, f, var);
        tk_check(f >= 0 && hand >= 0 && df >= 0, "d %s: parse/diff", k->text);
        if (df < 0)
            continue;
        char *s = tk_text(g, df);
        tk_check(tk_same(g, df, hand), "d(%s)/d%c = %s, hand %s", k->text, "xy"[k->var], s,
                 k->hand);
        free(s);
        for (int p = 0; p < 3; p++) {
            double x = k->pts[p][0], y = k->pts[p][1];
            double h = 1e-6 * (1.0 + fabs(k->var ? y : x));
            double fp = k->var ? at(f, x, y + h) : at(f, x + h, y);
            double fm = k->var ? at(f, x, y - h) : at(f, x - h, y);
            double fd = (fp - fm) / (2 * h), sym = at(df, x, y);
            tk_check(tk_close(sym, fd, 1e-6), "d(%s)/d%c at (%g, %g): %.10g vs difference %.10g",
                     k->text, "xy"[k->var], x, y, sym, fd);
        }
    }
}

/* At a tie the derivative follows the documented branch: min/max credit their first argument,
 * ifpos takes its else branch at 0 and ifnonneg its then branch, abs has its right-hand slope. */
static void test_ties(void)
{
    static const struct { const char *text; int var; double x, y, want; } ties[] = {
        {"min(x, y)", 0, 1, 1, 1}, {"min(x, y)", 1, 1, 1, 0},
        {"max(x, y)", 0, 2, 2, 1}, {"max(x, y)", 1, 2, 2, 0},
        {"ifpos(x - y, 3*x, 5*x)", 0, 1, 1, 5}, {"ifnonneg(x - y, 3*x, 5*x)", 0, 1, 1, 3},
        {"abs(x)", 0, 0, 0, 1}, {"sign(x)", 0, 0, 0, 0},
    };
    for (size_t k = 0; k < sizeof ties / sizeof ties[0]; k++) {
        gx_ex df = gx_diff(g, P(ties[k].text), ties[k].var ? Y : X);
        double v = at(df, ties[k].x, ties[k].y);
        tk_check(v == ties[k].want, "d(%s)/d%c at the tie (%g, %g) = %g, want %g", ties[k].text,
                 "xy"[ties[k].var], ties[k].x, ties[k].y, v, ties[k].want);
    }
}

static void expect_value(const char *text, double want);

/* gx_right_limits: sign -> signr (1 at 0, -1 below) everywhere, nested ones too; the derivative
 * of sign(x)*g(|x|), g(t) = 3t + t^2, is then g'(0+) = 3 at 0, and 3 + 2|x| (by hand: sign(x)^2
 * * (3 + 2|x|)) elsewhere. */
static void test_right_limits(void)
{
    gx_ex f = P("sign(x)*(3*abs(x) + abs(x)^2)");
    gx_ex df = gx_right_limits(g, gx_diff(g, f, X));
    tk_check(df >= 0, "right limits of d(sign(x)*g(|x|))/dx");
    double d0 = at(df, 0, 0), dp = at(df, 0.5, 0), dm = at(df, -0.5, 0);
    tk_check(d0 == 3, "d(sign(x)*g(|x|))/dx at 0 = %g, want g'(0) = 3", d0);
    tk_check(tk_close(dp, 4, 1e-15) && tk_close(dm, 4, 1e-15),
             "d(sign(x)*g(|x|))/dx at +-0.5 = %g, %g, want 3 + 2*0.5 = 4", dp, dm);
    tk_check(at(f, 0, 0) == 0, "values keep sign(0) = 0");
    gx_ex r = gx_right_limits(g, P("sign(x - sign(y)) + y*sign(z)"));
    tk_check(tk_same(g, r, P("signr(x - signr(y)) + y*signr(z)")), "nested signs are all mapped");
    tk_check(at(r, 1, 0) == 1 && at(r, 0.5, -2) == -1, "signr(0) = 1, signr(-0.5) = -1");
    tk_check(gx_is_zero(g, gx_diff(g, P("signr(x)"), X)) == 1, "d signr(x)/dx = 0");
    tk_check(gx_right_limits(g, -1) < 0, "a bad handle is an error");
    expect_value("signr(0)", 1);
    expect_value("signr(-2/3)", -1);
}

static void expect_value(const char *text, double want)
{
    double v = NAN;
    gx_ex e = P(text);
    int rc = e < 0 ? -1 : gx_to_double(g, e, &v);
    tk_check(rc == 0 && v == want, "%s = %.17g, want %.17g", text, v, want);
}

static void test_folding_and_names(void)
{
    /* eval folds numeric arguments, with real semantics and the documented tie rules */
    expect_value("abs(-3)", 3);
    expect_value("min(2, 3)", 2);
    expect_value("max(-1.5, -2)", -1.5);
    expect_value("ifpos(0, 1, 2)", 2);
    expect_value("ifnonneg(0, 1, 2)", 1);
    expect_value("sign(-0.5)", -1);
    expect_value("sign(0)", 0);
    expect_value("sign(3/7)", 1);
    /* held symbolically until evalf: sqrt(2) - 1 is not a number before evalf */
    gx_ex held = P("ifpos(sqrt(2) - 1, 10, 20)");
    tk_check(gx_kind_of(g, held) == GX_FUNCTION, "ifpos(sqrt(2)-1, ...) stays a function");
    expect_value("ifpos(sqrt(2) - 1, 10, 20)", 10);
    expect_value("min(sqrt(2), 1.5) * 4", 4 * 1.4142135623730951);
    expect_value("pi", 3.14159265358979323846);
    expect_value("atan2(1, -1)", 3 * 3.14159265358979323846 / 4);

    static const char *const fn[][2] = {
        {"abs(x)", "fabs"},        {"sign(x)", "sign"},     {"min(x, y)", "fmin"},
        {"max(x, y)", "fmax"},     {"ifpos(x, y, z)", "ifpos"},
        {"ifnonneg(x, y, z)", "ifnonneg"}, {"atan2(y, x)", "atan2"}, {"sin(x)", "sin"},
        {"log(x)", "log"},
    };
    for (size_t k = 0; k < sizeof fn / sizeof fn[0]; k++) {
        gx_ex e = P(fn[k][0]);
        const char *name = gx_func_name(g, e);
        tk_check(gx_kind_of(g, e) == GX_FUNCTION && name && strcmp(name, fn[k][1]) == 0,
                 "%s is GiNaC function %s (got %s)", fn[k][0], fn[k][1], name ? name : "NULL");
    }
    gx_ex sq = P("sqrt(x)");
    tk_check(gx_kind_of(g, sq) == GX_POWER, "sqrt is a power");
    tk_check(gx_func_name(g, sq) == NULL, "gx_func_name refuses a power");

    /* text forms parse back to the same expression */
    const char *round = "min(x, y^2) + ifpos(x - 1, abs(y), sign(z)) + atan2(y, x) - max(z, 2)/3";
    gx_ex e = P(round);
    char *txt = tk_text(g, e);
    gx_ex back = gx_parse(g, txt);
    tk_check(back >= 0 && tk_same(g, e, back), "text round trip: %s", txt);
    free(txt);
    char *tex = gx_to_latex(g, P("abs(x) + ifpos(x, y, z) + min(x, y)"));
    tk_check(tex && strstr(tex, "\\left|x\\right|") && strstr(tex, "\\begin{cases}") &&
             strstr(tex, "\\min"), "latex forms: %s", tex ? tex : "NULL");
    free(tex);
}

static void test_numbers(void)
{
    double v = 0;
    int is_int = -1;
    long ival = -1, num = -1, den = -1;
    gx_ex third = P("1/3");
    int rc = gx_numeric(g, third, &v, &is_int, &ival, &num, &den);
    tk_check(rc == 0 && is_int == 0 && num == 1 && den == 3 && v == 1.0 / 3.0,
             "1/3: rc %d is_int %d num %ld den %ld", rc, is_int, num, den);
    rc = gx_numeric(g, P("-14/2"), &v, &is_int, &ival, &num, &den);
    tk_check(rc == 0 && is_int == 1 && ival == -7 && num == -7 && den == 1 && v == -7,
             "-14/2 is the integer -7");
    rc = gx_numeric(g, gx_number(g, 0.25), &v, &is_int, &ival, &num, &den);
    tk_check(rc == 0 && is_int == 0 && v == 0.25 && num == 0 && den == 0,
             "the float 0.25 is not an exact rational");
    rc = gx_numeric(g, P("2^70"), &v, &is_int, &ival, &num, &den);
    tk_check(rc == 0 && is_int == 0 && num == 0 && den == 0 && v == 1180591620717411303424.0,
             "2^70 does not fit a long");
    rc = gx_numeric(g, P("2^63"), &v, &is_int, &ival, &num, &den);
    tk_check(rc == 0 && is_int == 0 && num == 0 && den == 0, "2^63 is one more than a long holds");
    rc = gx_numeric(g, P("-2^63"), &v, &is_int, &ival, &num, &den);
    tk_check(rc == 0 && is_int == 1 && ival == LONG_MIN && num == LONG_MIN && den == 1,
             "-2^63 is the least long");
    rc = gx_numeric(g, gx_integer(g, 0), &v, &is_int, &ival, &num, &den);
    tk_check(rc == 0 && is_int == 1 && ival == 0 && num == 0 && den == 1 && v == 0, "0");
    rc = gx_numeric(g, gx_integer(g, -123456789L), &v, &is_int, &ival, NULL, NULL);
    tk_check(rc == 0 && is_int == 1 && ival == -123456789L, "gx_integer");
    tk_check(gx_numeric(g, X, &v, NULL, NULL, NULL, NULL) == -1, "gx_numeric refuses a symbol");
    tk_check(gx_to_double(g, P("x + 1"), &v) == -1, "gx_to_double refuses a symbolic expression");
    tk_check(gx_to_double(g, P("sqrt(2)"), &v) == 0 && v == 1.4142135623730951, "sqrt(2)");
    tk_check(gx_to_double(g, gx_div(g, X, X), &v) == 0 && v == 1, "x/x = 1");
    tk_check(gx_number(g, INFINITY) < 0, "gx_number refuses infinity");
    tk_check(gx_is_zero(g, gx_sub(g, gx_expand(g, P("(x + y)^2")), P("x^2 + 2*x*y + y^2"))) == 1,
             "expand (x+y)^2");
    gx_ex swapped = gx_subs(g, P("x - 2*y"), 2, (gx_ex[]){X, Y}, (gx_ex[]){Y, X});
    tk_check(tk_same(g, swapped, P("y - 2*x")), "gx_subs is simultaneous");
    /* gx_subs keeps only the keys that occur: that must not change what it substitutes. */
    gx_ex once = gx_subs(g, P("x + 1"), 2, (gx_ex[]){X, Y}, (gx_ex[]){Y, Z});
    tk_check(tk_same(g, once, P("y + 1")), "x -> y, y -> z on x + 1 is y + 1 (one pass)");
    gx_ex unused = gx_subs(g, P("2*x"), 1, (gx_ex[]){Z}, (gx_ex[]){Y});
    tk_check(tk_same(g, unused, P("2*x")), "a key that does not occur changes nothing");
    tk_check(gx_subs(g, P("x"), 1, (gx_ex[]){Z}, (gx_ex[]){1000000}) < 0,
             "a bad value handle is an error even for a key that does not occur");
    tk_check(gx_has(g, P("sin(x)*z"), Z) == 1 && gx_has(g, P("sin(x)*z"), Y) == 0, "gx_has");
    int ids[2] = {-1, -1};
    int n = gx_symbols_in(g, P("z*x + sin(y)*x"), ids, 2);
    tk_check(n == 3 && ids[0] == 0 && ids[1] == 1, "gx_symbols_in: %d ids, sorted, capped", n);
    tk_check(gx_symbols_in(g, P("3/4"), ids, 2) == 0, "no symbols in a number");
}

static void expect_parse_error(const char *text, const char *fragment, int line, int col)
{
    int l = -1, c = -1;
    gx_ex e = gx_parse(g, text);
    const char *msg = gx_last_error(g, &l, &c);
    tk_check(e < 0 && strstr(msg, fragment) && l == line && c == col,
             "parse of '%s' must fail with '%s' at %d:%d; got %d, '%s' at %d:%d", text, fragment,
             line, col, e, msg, l, c);
}

static void test_errors(void)
{
    expect_parse_error("x +\n * y", "unexpected token", 2, 2);
    expect_parse_error("x y", "expected EOF", 1, 3);
    expect_parse_error("sin(x", "expected ')'", 1, 6);
    expect_parse_error("x + zz*2", "unknown symbol 'zz'", 1, 5);
    expect_parse_error("x +\n   foo(y)", "unknown function 'foo'", 2, 4);
    expect_parse_error("x*I", "unknown symbol 'I'", 1, 3);
    expect_parse_error("Pi", "unknown symbol 'Pi'", 1, 1);
    expect_parse_error("1/0", "division by zero", 1, 3);
    expect_parse_error("x^2^3", "parentheses", 1, 5);
    expect_parse_error("{x}", "unexpected '{'", 1, 1);
    expect_parse_error("sin(x, y)", "no function \"sin\" with 2 arguments", 1, 9);
    int l = -1, c = -1;
    tk_check(gx_parse(g, "log(-1)") < 0 && strstr(gx_last_error(g, &l, &c), "real") && l == 0,
             "log(-1) is refused as not real");
    tk_check(gx_parse(g, "sqrt(-4)") < 0, "sqrt(-4) is refused as not real");
    gx_ex zero = gx_integer(g, 0), one = gx_integer(g, 1);
    tk_check(gx_div(g, one, zero) < 0 && strstr(gx_last_error(g, &l, &c), "division by zero") &&
             l == 0 && c == 0, "1/0 from the builder");
    tk_check(gx_pow(g, zero, gx_integer(g, -2)) < 0, "0^-2 from the builder");
    tk_check(gx_add(g, X, 1000000) < 0 && strstr(gx_last_error(g, NULL, NULL), "handle"),
             "invalid handle");
    tk_check(gx_kind_of(g, -5) == GX_OTHER && gx_nops(g, -5) == -1 && gx_op(g, X, 0) < 0,
             "inspection of bad handles");
    tk_check(gx_diff(g, X, P("x + y")) < 0, "differentiation by a non-symbol");
    tk_check(gx_symbol(g, "x", NULL) < 0 && strstr(gx_last_error(g, NULL, NULL), "duplicate"),
             "duplicate symbol");
    tk_check(gx_symbol(g, "I", NULL) < 0 && gx_symbol(g, "a b", NULL) < 0 &&
             gx_symbol(g, "pi", NULL) < 0 && gx_symbol(g, "sin", NULL) < 0,
             "names the parser could not read back are refused");
    tk_check(gx_parse(NULL, "x") < 0 && gx_parse(g, NULL) < 0, "NULL arguments");
    tk_check(gx_symbol_count(g) == 3, "failed symbol creations leave no symbol behind");
    /* the context still works after all these failures */
    tk_check(tk_same(g, gx_diff(g, P("x^3"), X), P("3*x^2")), "context usable after errors");
}

static void test_symbols(void)
{
    tk_check(gx_symbol_id(g, X) == 0 && gx_symbol_id(g, Y) == 1 && gx_symbol_id(g, Z) == 2,
             "symbol ids follow creation order");
    tk_check(gx_symbol_id(g, P("x + 1")) == -1, "not a symbol");
    tk_check(gx_symbol_id(g, gx_symbol_by_id(g, 1)) == 1 && gx_symbol_by_id(g, 3) < 0,
             "gx_symbol_by_id");
    const char *name = gx_symbol_name(g, gx_symbol_by_id(g, 2));
    tk_check(name && strcmp(name, "z") == 0, "gx_symbol_name");
    gx_ctx *h = gx_new();
    gx_ex a = gx_symbol(h, "alpha_dot", "\\dot{\\alpha}");
    char *tex = gx_to_latex(h, gx_mul(h, a, a));
    tk_check(tex && strstr(tex, "\\dot{\\alpha}"), "latex names: %s", tex ? tex : "NULL");
    free(tex);
    gx_free(h);
    gx_free(NULL);
}

int main(void)
{
    g = gx_new();
    X = gx_symbol(g, "x", NULL);
    Y = gx_symbol(g, "y", NULL);
    Z = gx_symbol(g, "z", NULL);
    if (!g || X < 0 || Y < 0 || Z < 0) {
        puts("cannot set up a context");
        return 1;
    }
    test_derivatives();
    test_ties();
    test_right_limits();
    test_folding_and_names();
    test_numbers();
    test_errors();
    test_symbols();
    gx_free(g);
    return tk_summary();
}
