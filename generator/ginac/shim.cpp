// shim.cpp - the C API of shim.h over GiNaC: handles, parser, real-valued piecewise functions.
#include "ginac/shim.h"

#include <ginac/ginac.h>

#include <algorithm>
#include <climits>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <unordered_set>
#include <vector>

using GiNaC::ex;
using GiNaC::exvector;
using GiNaC::ex_to;
using GiNaC::is_a;
using GiNaC::numeric;

// ---- real-valued functions the model language adds -------------------------------------------
// Declared in their own namespace: the C++ function `fabs` must not collide with <cmath>.
namespace aero_fn {
DECLARE_FUNCTION_1P(fabs)
DECLARE_FUNCTION_1P(sign)
DECLARE_FUNCTION_1P(signr)
DECLARE_FUNCTION_2P(fmin)
DECLARE_FUNCTION_2P(fmax)
DECLARE_FUNCTION_3P(ifpos)
DECLARE_FUNCTION_3P(ifnonneg)
DECLARE_FUNCTION_1P(floor)
DECLARE_FUNCTION_1P(ceil)

static bool real_number(const ex &e) {
    return is_a<numeric>(e) && ex_to<numeric>(e).is_real();
}
static const numeric &num(const ex &e) { return ex_to<numeric>(e); }

static ex fabs_eval(const ex &x) {
    if (real_number(x)) return GiNaC::abs(num(x));
    return fabs(x).hold();
}
static ex sign_eval(const ex &x) {
    if (real_number(x)) return num(x).is_zero() ? 0 : (num(x).is_positive() ? 1 : -1);
    return sign(x).hold();
}
// The right-hand limit of sign at 0 (1 there): what derivatives use in place of sign, see
// gx_right_limits.
static ex signr_eval(const ex &x) {
    if (real_number(x)) return num(x).is_negative() ? -1 : 1;
    return signr(x).hold();
}
static ex fmin_eval(const ex &a, const ex &b) {
    if (real_number(a) && real_number(b)) return num(b) < num(a) ? b : a;
    if (a.is_equal(b)) return a;
    return fmin(a, b).hold();
}
static ex fmax_eval(const ex &a, const ex &b) {
    if (real_number(a) && real_number(b)) return num(b) > num(a) ? b : a;
    if (a.is_equal(b)) return a;
    return fmax(a, b).hold();
}
static ex ifpos_eval(const ex &c, const ex &a, const ex &b) {
    if (real_number(c)) return num(c).is_positive() ? a : b;
    if (a.is_equal(b)) return a;
    return ifpos(c, a, b).hold();
}
static ex ifnonneg_eval(const ex &c, const ex &a, const ex &b) {
    if (real_number(c)) return num(c).is_negative() ? b : a;
    if (a.is_equal(b)) return a;
    return ifnonneg(c, a, b).hold();
}

// floor of an exact rational stays exact: floor(n/d) = (n - (n mod d)) / d with d > 0 and the
// modulus in [0, d); a float is rounded as a double.
static numeric floor_of(const numeric &x) {
    if (x.is_rational()) {
        numeric n = x.numer(), d = x.denom();
        return (n - GiNaC::mod(n, d)) / d;
    }
    return numeric(std::floor(x.to_double()));
}
static ex floor_eval(const ex &x) {
    if (real_number(x)) return floor_of(num(x));
    return floor(x).hold();
}
static ex ceil_eval(const ex &x) {
    if (real_number(x)) return -floor_of(-num(x));
    return ceil(x).hold();
}

// Real semantics: d|x| = sign(x); the derivative of a selector follows the selected branch. At a
// tie min/max credit their first argument only (as their eval returns it), so the partials sum
// to 1 there: min(x + t, y + t) = min(x, y) + t.
// The derivative of |x| at its kink is the right-hand one, 1, like a table's at a breakpoint.
static ex fabs_deriv(const ex &x, unsigned) { return signr(x); }
static ex sign_deriv(const ex &, unsigned) { return 0; }
static ex signr_deriv(const ex &, unsigned) { return 0; }
static ex fmin_deriv(const ex &a, const ex &b, unsigned i) {
    return i == 0 ? ex(ifnonneg(b - a, 1, 0)) : ex(ifnonneg(b - a, 0, 1));
}
static ex fmax_deriv(const ex &a, const ex &b, unsigned i) {
    return i == 0 ? ex(ifnonneg(a - b, 1, 0)) : ex(ifnonneg(a - b, 0, 1));
}
static ex ifpos_deriv(const ex &c, const ex &, const ex &, unsigned i) {
    return i == 0 ? ex(0) : i == 1 ? ex(ifpos(c, 1, 0)) : ex(ifpos(c, 0, 1));
}
static ex ifnonneg_deriv(const ex &c, const ex &, const ex &, unsigned i) {
    return i == 0 ? ex(0) : i == 1 ? ex(ifnonneg(c, 1, 0)) : ex(ifnonneg(c, 0, 1));
}
// Step functions: derivative 0 (almost everywhere; the jumps are not seen).
static ex floor_deriv(const ex &, unsigned) { return 0; }
static ex ceil_deriv(const ex &, unsigned) { return 0; }

// Text forms in the model language's names, so gx_to_text output parses back with gx_parse.
static void call_print(const char *name, std::initializer_list<const ex *> args,
                       const GiNaC::print_context &c) {
    c.s << name << '(';
    const char *sep = "";
    for (const ex *a : args) { c.s << sep; a->print(c); sep = ", "; }
    c.s << ')';
}
static void fabs_print(const ex &x, const GiNaC::print_context &c) { call_print("abs", {&x}, c); }
static void sign_print(const ex &x, const GiNaC::print_context &c) { call_print("sign", {&x}, c); }
static void signr_print(const ex &x, const GiNaC::print_context &c) { call_print("signr", {&x}, c); }
static void fmin_print(const ex &a, const ex &b, const GiNaC::print_context &c) {
    call_print("min", {&a, &b}, c);
}
static void fmax_print(const ex &a, const ex &b, const GiNaC::print_context &c) {
    call_print("max", {&a, &b}, c);
}
static void ifpos_print(const ex &p, const ex &a, const ex &b, const GiNaC::print_context &c) {
    call_print("ifpos", {&p, &a, &b}, c);
}
static void ifnonneg_print(const ex &p, const ex &a, const ex &b, const GiNaC::print_context &c) {
    call_print("ifnonneg", {&p, &a, &b}, c);
}
static void floor_print(const ex &x, const GiNaC::print_context &c) { call_print("floor", {&x}, c); }
static void ceil_print(const ex &x, const GiNaC::print_context &c) { call_print("ceil", {&x}, c); }
static void floor_latex(const ex &x, const GiNaC::print_context &c) {
    c.s << "\\left\\lfloor "; x.print(c); c.s << "\\right\\rfloor ";
}
static void ceil_latex(const ex &x, const GiNaC::print_context &c) {
    c.s << "\\left\\lceil "; x.print(c); c.s << "\\right\\rceil ";
}
static void fabs_latex(const ex &x, const GiNaC::print_context &c) {
    c.s << "\\left|"; x.print(c); c.s << "\\right|";
}
static void sign_latex(const ex &x, const GiNaC::print_context &c) {
    c.s << "\\operatorname{sign}\\left("; x.print(c); c.s << "\\right)";
}
static void signr_latex(const ex &x, const GiNaC::print_context &c) {
    c.s << "\\operatorname{sgn}^{+}\\left("; x.print(c); c.s << "\\right)";
}
static void minmax_latex(const char *op, const ex &a, const ex &b, const GiNaC::print_context &c) {
    c.s << op << "\\left("; a.print(c); c.s << ", "; b.print(c); c.s << "\\right)";
}
static void fmin_latex(const ex &a, const ex &b, const GiNaC::print_context &c) {
    minmax_latex("\\min", a, b, c);
}
static void fmax_latex(const ex &a, const ex &b, const GiNaC::print_context &c) {
    minmax_latex("\\max", a, b, c);
}
static void cases_latex(const char *rel, const ex &p, const ex &a, const ex &b,
                        const GiNaC::print_context &c) {
    c.s << "\\begin{cases} "; a.print(c); c.s << " & "; p.print(c);
    c.s << ' ' << rel << " 0 \\\\ "; b.print(c); c.s << " & \\text{otherwise} \\end{cases}";
}
static void ifpos_latex(const ex &p, const ex &a, const ex &b, const GiNaC::print_context &c) {
    cases_latex(">", p, a, b, c);
}
static void ifnonneg_latex(const ex &p, const ex &a, const ex &b, const GiNaC::print_context &c) {
    cases_latex("\\ge", p, a, b, c);
}

// evalf gets already evalf'd arguments, so eval folds them; without an evalf_func GiNaC would
// keep the call held.
#define AERO_FN_OPTIONS(NAME)                                                               \
    eval_func(NAME##_eval).evalf_func(NAME##_eval).derivative_func(NAME##_deriv).           \
        print_func<GiNaC::print_dflt>(NAME##_print).print_func<GiNaC::print_latex>(NAME##_latex)
REGISTER_FUNCTION(fabs, AERO_FN_OPTIONS(fabs))
REGISTER_FUNCTION(sign, AERO_FN_OPTIONS(sign))
REGISTER_FUNCTION(signr, AERO_FN_OPTIONS(signr))
REGISTER_FUNCTION(fmin, AERO_FN_OPTIONS(fmin))
REGISTER_FUNCTION(fmax, AERO_FN_OPTIONS(fmax))
REGISTER_FUNCTION(ifpos, AERO_FN_OPTIONS(ifpos))
REGISTER_FUNCTION(ifnonneg, AERO_FN_OPTIONS(ifnonneg))
REGISTER_FUNCTION(floor, AERO_FN_OPTIONS(floor))
REGISTER_FUNCTION(ceil, AERO_FN_OPTIONS(ceil))

// ---- gridded tables ----------------------------------------------------------------------------
// GiNaC calls a function's eval, print and derivative callbacks without any context, so the
// tables live in a process-wide registry: an expression names its table by a tag (the index in
// the registry); each context keeps the tags it registered, in order, and releases them when it
// is freed. Lookups of numeric arguments are evaluated here with the algorithm the generated C
// uses (templates' tables, generator/emit.c), so both can be tested against each other.
struct table_data {
    std::string name;
    std::vector<std::vector<double>> bp; // per dimension
    std::vector<double> values;          // last dimension fastest
    std::vector<int> linear;             // per dimension: 1 linear extrapolation, 0 clamp
    bool cubic = false;
};

static std::mutex &registry_lock() {
    static std::mutex m;
    return m;
}
static std::vector<std::shared_ptr<const table_data>> &registry() {
    static std::vector<std::shared_ptr<const table_data>> r;
    return r;
}
static std::shared_ptr<const table_data> table_by_tag(long tag) {
    std::lock_guard<std::mutex> hold(registry_lock());
    const auto &r = registry();
    if (tag < 0 || static_cast<std::size_t>(tag) >= r.size()) return nullptr;
    return r[static_cast<std::size_t>(tag)];
}

// The three-point (parabolic) slope at node j of one dimension as weights c[0..2] of the values
// at nodes start..start+2 (needs n >= 3); exact for quadratics.
static int slope_stencil(const double *bp, int n, int j, double c[3]) {
    double h0, h1;
    if (j == 0) {
        h0 = bp[1] - bp[0];
        h1 = bp[2] - bp[1];
        c[0] = -(2.0 * h0 + h1) / (h0 * (h0 + h1));
        c[1] = (h0 + h1) / (h0 * h1);
        c[2] = -h0 / (h1 * (h0 + h1));
        return 0;
    }
    if (j == n - 1) {
        h0 = bp[n - 2] - bp[n - 3];
        h1 = bp[n - 1] - bp[n - 2];
        c[0] = h1 / (h0 * (h0 + h1));
        c[1] = -(h0 + h1) / (h0 * h1);
        c[2] = (2.0 * h1 + h0) / (h1 * (h0 + h1));
        return n - 3;
    }
    h0 = bp[j] - bp[j - 1];
    h1 = bp[j + 1] - bp[j];
    c[0] = -h1 / (h0 * (h0 + h1));
    c[1] = (h1 - h0) / (h0 * h1);
    c[2] = h0 / (h1 * (h0 + h1));
    return j - 1;
}

// Weights w[0..cnt) of the nodes start..start+cnt-1 of one dimension at x, and their derivatives
// dw with respect to x; returns start. Mirrors NAME_tab_weights in the generated C.
static int dim_weights(const double *bp, int n, int linear, bool cubic, double x, double w[4],
                       double dw[4], int *cnt) {
    double scale = 1.0;
    if (!linear) {
        if (x < bp[0]) { x = bp[0]; scale = 0.0; }
        else if (x > bp[n - 1]) { x = bp[n - 1]; scale = 0.0; }
    }
    int lo = 0, hi = n - 1;
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (x >= bp[mid]) lo = mid; else hi = mid;
    }
    const int i = lo;
    const double h = bp[i + 1] - bp[i], t = (x - bp[i]) / h;
    for (int k = 0; k < 4; k++) w[k] = dw[k] = 0.0;
    if (!cubic || n == 2) {
        w[0] = 1.0 - t; w[1] = t;
        dw[0] = -scale / h; dw[1] = scale / h;
        *cnt = 2;
        return i;
    }
    double c[3];
    if (linear && (x < bp[0] || x > bp[n - 1])) {
        // the end value continued with the end slope
        const int end = x < bp[0] ? 0 : n - 1, start = slope_stencil(bp, n, end, c);
        const double dx = x - bp[end];
        for (int k = 0; k < 3; k++) { w[k] = dx * c[k]; dw[k] = c[k]; }
        w[end - start] += 1.0;
        *cnt = 3;
        return start;
    }
    const int start = i >= 1 ? i - 1 : 0, last = i + 2 <= n - 1 ? i + 2 : n - 1;
    const double t2 = t * t, t3 = t2 * t;
    const double h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + t, h01 = -2 * t3 + 3 * t2,
                 h11 = t3 - t2;
    const double d00 = 6 * t2 - 6 * t, d10 = 3 * t2 - 4 * t + 1, d01 = -6 * t2 + 6 * t,
                 d11 = 3 * t2 - 2 * t;
    w[i - start] += h00; dw[i - start] += d00 / h;
    w[i + 1 - start] += h01; dw[i + 1 - start] += d01 / h;
    int a = slope_stencil(bp, n, i, c);
    for (int k = 0; k < 3; k++) { w[a + k - start] += h * h10 * c[k]; dw[a + k - start] += d10 * c[k]; }
    a = slope_stencil(bp, n, i + 1, c);
    for (int k = 0; k < 3; k++) { w[a + k - start] += h * h11 * c[k]; dw[a + k - start] += d11 * c[k]; }
    for (int k = 0; k < 4; k++) dw[k] *= scale;
    *cnt = last - start + 1;
    return start;
}

static void table_lookup(const table_data &t, const double *x, double *out, bool grad) {
    const int nd = static_cast<int>(t.bp.size());
    double w[GX_TABLE_MAX_DIMS][4], dw[GX_TABLE_MAX_DIMS][4], g[GX_TABLE_MAX_DIMS] = {0};
    int start[GX_TABLE_MAX_DIMS], cnt[GX_TABLE_MAX_DIMS], idx[GX_TABLE_MAX_DIMS] = {0};
    for (int d = 0; d < nd; d++)
        start[d] = dim_weights(t.bp[d].data(), static_cast<int>(t.bp[d].size()), t.linear[d],
                               t.cubic, x[d], w[d], dw[d], &cnt[d]);
    double value = 0.0;
    for (;;) {
        std::size_t off = 0;
        double prod = 1.0;
        for (int d = 0; d < nd; d++) {
            off = off * t.bp[d].size() + static_cast<std::size_t>(start[d] + idx[d]);
            prod *= w[d][idx[d]];
        }
        const double v = t.values[off];
        value += prod * v;
        if (grad)
            for (int d = 0; d < nd; d++) {
                double p = dw[d][idx[d]] * v;
                for (int e = 0; e < nd; e++)
                    if (e != d) p *= w[e][idx[e]];
                g[d] += p;
            }
        int d = nd - 1;
        for (; d >= 0; d--) {
            if (++idx[d] < cnt[d]) break;
            idx[d] = 0;
        }
        if (d < 0) break;
    }
    out[0] = value;
    if (grad)
        for (int d = 0; d < nd; d++) out[1 + d] = g[d];
}

static unsigned tab_serial[GX_TABLE_MAX_DIMS + 1], tabd_serial[GX_TABLE_MAX_DIMS + 1];

static bool integer_arg(const ex &e, long *v) {
    if (!is_a<numeric>(e) || !ex_to<numeric>(e).is_integer()) return false;
    *v = ex_to<numeric>(e).to_long();
    return true;
}

// args: tag, [k,] x1..xn. The value (k < 0) or partial k when every x is a real number and the
// table is known; otherwise the call stays.
static bool tab_numeric(const exvector &args, bool partial, ex *result) {
    const std::size_t first = partial ? 2 : 1;
    long tag, k = -1;
    if (!integer_arg(args[0], &tag) || (partial && !integer_arg(args[1], &k))) return false;
    std::vector<double> x;
    for (std::size_t i = first; i < args.size(); i++) {
        if (!real_number(args[i])) return false;
        x.push_back(num(args[i]).to_double());
    }
    std::shared_ptr<const table_data> t = table_by_tag(tag);
    if (!t || t->bp.size() != x.size() || k >= static_cast<long>(x.size())) return false;
    double out[GX_TABLE_MAX_DIMS + 1];
    table_lookup(*t, x.data(), out, partial);
    const double v = out[partial ? 1 + k : 0];
    if (!std::isfinite(v)) return false;
    *result = numeric(v);
    return true;
}

static ex tab_eval(const exvector &args) {
    ex r;
    if (tab_numeric(args, false, &r)) return r;
    return GiNaC::function(tab_serial[args.size() - 1], args).hold();
}
static ex tabd_eval(const exvector &args) {
    ex r;
    if (tab_numeric(args, true, &r)) return r;
    return GiNaC::function(tabd_serial[args.size() - 2], args).hold();
}
static ex tab_deriv(const exvector &args, unsigned i) {
    if (i == 0) return 0; // the tag
    exvector d;
    d.reserve(args.size() + 1);
    d.push_back(args[0]);
    d.push_back(numeric(static_cast<int>(i) - 1));
    d.insert(d.end(), args.begin() + 1, args.end());
    return GiNaC::function(tabd_serial[args.size() - 1], d);
}
static ex tabd_deriv(const exvector &, unsigned i) {
    if (i <= 1) return 0; // the tag and the argument number
    throw std::domain_error("second derivatives of a table lookup are not available");
}

static std::string table_name_of(const ex &tag) {
    long t;
    std::shared_ptr<const table_data> d = integer_arg(tag, &t) ? table_by_tag(t) : nullptr;
    return d ? d->name : std::string("table");
}
static void print_args(const exvector &args, std::size_t first, const GiNaC::print_context &c,
                       bool latex) {
    c.s << (latex ? "\\left(" : "(");
    for (std::size_t i = first; i < args.size(); i++) {
        if (i > first) c.s << ", ";
        args[i].print(c);
    }
    c.s << (latex ? "\\right)" : ")");
}
static std::string latex_name(const std::string &name) {
    std::string r = "\\mathrm{";
    for (char ch : name) {
        if (ch == '_') r += "\\_"; else r += ch;
    }
    return r + "}";
}
static void tab_print(const exvector &args, const GiNaC::print_context &c) {
    c.s << table_name_of(args[0]);
    print_args(args, 1, c, false);
}
static void tabd_print(const exvector &args, const GiNaC::print_context &c) {
    c.s << "D[";
    args[1].print(c);
    c.s << "](" << table_name_of(args[0]) << ")";
    print_args(args, 2, c, false);
}
static void tab_latex(const exvector &args, const GiNaC::print_context &c) {
    c.s << latex_name(table_name_of(args[0]));
    print_args(args, 1, c, true);
}
static void tabd_latex(const exvector &args, const GiNaC::print_context &c) {
    c.s << "\\partial_{";
    long k;
    if (integer_arg(args[1], &k)) c.s << k + 1; else args[1].print(c);
    c.s << "}" << latex_name(table_name_of(args[0]));
    print_args(args, 2, c, true);
}

static unsigned register_table_function(int n, bool partial) {
    std::string name = std::string(partial ? "tabd__" : "tab__") + std::to_string(n);
    GiNaC::function_options o(name, static_cast<unsigned>(n + (partial ? 2 : 1)));
    o.eval_func(partial ? tabd_eval : tab_eval)
        .evalf_func(partial ? tabd_eval : tab_eval)
        .derivative_func(partial ? tabd_deriv : tab_deriv)
        .print_func<GiNaC::print_dflt>(partial ? tabd_print : tab_print)
        .print_func<GiNaC::print_latex>(partial ? tabd_latex : tab_latex);
    return GiNaC::function::register_new(o);
}
static bool register_table_functions() {
    for (int n = 1; n <= GX_TABLE_MAX_DIMS; n++) {
        tab_serial[n] = register_table_function(n, false);
        tabd_serial[n] = register_table_function(n, true);
    }
    return true;
}
static const bool table_functions_registered = register_table_functions();

// For a lookup or partial: the number of lookup arguments (0 if e is neither).
static int table_call_dims(const ex &e, bool *partial) {
    if (!is_a<GiNaC::function>(e)) return 0;
    unsigned s = ex_to<GiNaC::function>(e).get_serial();
    for (int n = 1; n <= GX_TABLE_MAX_DIMS; n++) {
        if (s == tab_serial[n]) { *partial = false; return n; }
        if (s == tabd_serial[n]) { *partial = true; return n; }
    }
    return 0;
}

// The parser's table maps a name/arity to a reader. GiNaC tells its own registered functions from
// real reader pointers by the low bit ((serial << 1) | 1, see its default_reader.cpp); our readers
// would be plain functions whose addresses need not be even, so ours are given as serials too.
static GiNaC::reader_func serial_reader(unsigned serial) {
    return reinterpret_cast<GiNaC::reader_func>((static_cast<std::uintptr_t>(serial) << 1) | 1u);
}

static GiNaC::prototype_table make_prototypes() {
    const GiNaC::prototype_table &builtin = GiNaC::get_builtin_reader();
    GiNaC::prototype_table t;
    const struct { const char *name; std::size_t n; } builtins[] = {
        {"sin", 1}, {"cos", 1}, {"tan", 1}, {"asin", 1}, {"acos", 1},
        {"atan", 1}, {"exp", 1}, {"log", 1}, {"sqrt", 1}, {"atan2", 2},
    };
    for (const auto &b : builtins) {
        auto it = builtin.find(GiNaC::prototype(b.name, b.n));
        if (it == builtin.end()) throw std::logic_error(std::string("GiNaC lacks ") + b.name);
        t[it->first] = it->second;
    }
    t[GiNaC::prototype("abs", 1)] = serial_reader(fabs_SERIAL::serial);
    t[GiNaC::prototype("sign", 1)] = serial_reader(sign_SERIAL::serial);
    t[GiNaC::prototype("signr", 1)] = serial_reader(signr_SERIAL::serial);
    t[GiNaC::prototype("min", 2)] = serial_reader(fmin_SERIAL::serial);
    t[GiNaC::prototype("max", 2)] = serial_reader(fmax_SERIAL::serial);
    t[GiNaC::prototype("ifpos", 3)] = serial_reader(ifpos_SERIAL::serial);
    t[GiNaC::prototype("ifnonneg", 3)] = serial_reader(ifnonneg_SERIAL::serial);
    t[GiNaC::prototype("floor", 1)] = serial_reader(floor_SERIAL::serial);
    t[GiNaC::prototype("ceil", 1)] = serial_reader(ceil_SERIAL::serial);
    if (!table_functions_registered) throw std::logic_error("table functions are not registered");
    for (int n = 1; n <= GX_TABLE_MAX_DIMS; n++) {
        t[GiNaC::prototype("tab__" + std::to_string(n), static_cast<std::size_t>(n + 1))] =
            serial_reader(tab_serial[n]);
        t[GiNaC::prototype("tabd__" + std::to_string(n), static_cast<std::size_t>(n + 2))] =
            serial_reader(tabd_serial[n]);
    }
    return t;
}

static bool is_parser_function(const std::string &name) {
    static const std::set<std::string> names = {
        "sin", "cos", "tan", "asin", "acos", "atan", "exp", "log", "sqrt", "atan2",
        "abs", "sign", "signr", "min", "max", "ifpos", "ifnonneg", "floor", "ceil",
        "tab__1", "tab__2", "tab__3", "tab__4", "tab__5",
        "tabd__1", "tabd__2", "tabd__3", "tabd__4", "tabd__5"};
    return names.count(name) != 0;
}
} // namespace aero_fn

// ---- parse positions and checks ---------------------------------------------------------------
// GiNaC's lexer counts lines from 0 and never advances its column, so positions are recomputed
// from a scan that mirrors its token rules: identifiers [A-Za-z][A-Za-z0-9_]*, numbers [0-9.]+
// with an optional exponent (the character after E is taken unconditionally), '#' comments,
// anything else one character.
struct text_token {
    std::size_t start, end;
    bool ident;
};

static bool is_ginac_literal(const std::string &w) {
    return w == "I" || w == "Pi" || w == "Euler" || w == "Catalan";
}

static std::vector<text_token> tokenize(const std::string &s) {
    std::vector<text_token> out;
    const std::size_t n = s.size();
    auto at = [&](std::size_t k) { return k < n ? static_cast<unsigned char>(s[k]) : 0; };
    for (std::size_t i = 0; i < n;) {
        int c = at(i);
        std::size_t j = i + 1;
        if (std::isspace(c)) { i = j; continue; }
        if (c == '#') {
            while (j < n && at(j) != '\n' && at(j) != '\r') ++j;
            i = j;
            continue;
        }
        bool ident = std::isalpha(c) != 0;
        if (ident) {
            while (j < n && (std::isalnum(at(j)) || at(j) == '_')) ++j;
        } else if (std::isdigit(c) || c == '.') {
            while (j < n && (std::isdigit(at(j)) || at(j) == '.')) ++j;
            if (j < n && (at(j) == 'e' || at(j) == 'E')) {
                j += j + 1 < n ? 2 : 1;
                while (j < n && std::isdigit(at(j))) ++j;
            }
        }
        out.push_back({i, j, ident});
        i = j;
    }
    return out;
}

[[noreturn]] static void throw_at(const std::string &s, std::size_t off, const std::string &msg) {
    std::size_t line = 1, col = 1;
    for (std::size_t k = 0; k < off && k < s.size(); ++k) {
        if (s[k] == '\n') { ++line; col = 1; } else { ++col; }
    }
    throw GiNaC::parse_error(msg, line, col);
}

// "GiNaC: parse error at line 0, column 0: expected EOF, got: \"y\"\n[where]" -> the middle part.
static std::string clean_message(const std::string &what) {
    std::string m = what.substr(0, what.find('\n'));
    std::size_t p = m.find("column ");
    if (m.rfind("GiNaC: parse error", 0) == 0 && p != std::string::npos) {
        std::size_t q = m.find(": ", p);
        if (q != std::string::npos) m = m.substr(q + 2);
    }
    if (m.find("power should have exactly 2 operands") != std::string::npos)
        m = "chained '^' is ambiguous: add parentheses";
    return m;
}

// GiNaC's own rules turn some numeric arguments into Pi (atan(1) = Pi/4); the printer only
// knows numbers, so Pi becomes its value like the model language's pi.
static ex without_pi(const ex &e) {
    return e.has(GiNaC::Pi) ? e.subs(GiNaC::Pi == GiNaC::Pi.evalf()) : e;
}

static bool is_real_valued(const ex &e) {
    for (auto it = e.preorder_begin(); it != e.preorder_end(); ++it) {
        if (is_a<GiNaC::constant>(*it)) return false;
        if (is_a<numeric>(*it) && (!ex_to<numeric>(*it).is_real() ||
                                   !std::isfinite(ex_to<numeric>(*it).to_double())))
            return false;
    }
    return true;
}

// ---- the context ------------------------------------------------------------------------------
struct gx_ctx {
    std::vector<ex> exs;                         // handle -> expression
    std::vector<ex> syms;                        // symbol id -> symbol, creation order
    std::vector<std::string> sym_names;          // symbol id -> name
    std::map<ex, int, GiNaC::ex_is_less> sym_id; // symbol -> id (lookup only)
    std::unique_ptr<GiNaC::parser> reader;       // strict, knows exactly our symbols
    std::set<std::string> func_names;            // stable storage for gx_func_name
    std::vector<long> table_tags;                // table number -> tag in the registry
    mutable std::string err;
    mutable int err_line = 0, err_col = 0;

    gx_ctx() = default;
    gx_ctx(const gx_ctx &) = delete;
    gx_ctx &operator=(const gx_ctx &) = delete;
    ~gx_ctx() {
        std::lock_guard<std::mutex> hold(aero_fn::registry_lock());
        for (long tag : table_tags) aero_fn::registry()[static_cast<std::size_t>(tag)].reset();
    }
    int table_number(long tag) const {
        for (std::size_t k = 0; k < table_tags.size(); k++)
            if (table_tags[k] == tag) return static_cast<int>(k);
        return -1;
    }

    gx_ex put(const ex &e) {
        exs.push_back(e);
        return static_cast<gx_ex>(exs.size() - 1);
    }
    const ex &get(gx_ex h) const {
        if (h < 0 || static_cast<std::size_t>(h) >= exs.size())
            throw std::invalid_argument("invalid expression handle " + std::to_string(h));
        return exs[static_cast<std::size_t>(h)];
    }
    const GiNaC::symbol &get_sym(gx_ex h) const {
        const ex &e = get(h);
        if (!is_a<GiNaC::symbol>(e)) throw std::invalid_argument("expression is not a symbol");
        return ex_to<GiNaC::symbol>(e);
    }
};

static void set_error(const gx_ctx *ctx, const char *msg, int line, int col) noexcept {
    if (!ctx) return;
    try {
        ctx->err = msg;
    } catch (...) { // no memory for the message: an empty one still signals the failure
        ctx->err.clear();
    }
    ctx->err_line = line;
    ctx->err_col = col;
}

// Every entry point: no exception may cross into C. bad_alloc included.
#define GX_TRY(ctx, failval)                                  \
    if (!(ctx)) return failval;                               \
    try {
#define GX_CATCH(ctx, failval)                                                    \
    }                                                                             \
    catch (const GiNaC::parse_error &e) {                                         \
        set_error(ctx, e.what(), static_cast<int>(e.line), static_cast<int>(e.column)); \
        return failval;                                                           \
    }                                                                             \
    catch (const std::exception &e) {                                             \
        set_error(ctx, e.what(), 0, 0);                                           \
        return failval;                                                           \
    }                                                                             \
    catch (...) {                                                                 \
        set_error(ctx, "unknown error in GiNaC", 0, 0);                           \
        return failval;                                                           \
    }

static char *dup_string(const std::string &s) {
    char *p = static_cast<char *>(std::malloc(s.size() + 1));
    if (!p) throw std::bad_alloc();
    std::memcpy(p, s.c_str(), s.size() + 1);
    return p;
}

extern "C" {

gx_ctx *gx_new(void) {
    try {
        std::unique_ptr<gx_ctx> ctx(new gx_ctx);
        GiNaC::symtab table;
        table["pi"] = GiNaC::Pi.evalf();
        ctx->reader.reset(new GiNaC::parser(table, true, aero_fn::make_prototypes()));
        return ctx.release();
    } catch (...) {
        return nullptr;
    }
}

void gx_free(gx_ctx *ctx) { delete ctx; }

const char *gx_last_error(const gx_ctx *ctx, int *line, int *col) {
    if (line) *line = ctx ? ctx->err_line : 0;
    if (col) *col = ctx ? ctx->err_col : 0;
    return ctx ? ctx->err.c_str() : "no context";
}

gx_ex gx_symbol(gx_ctx *ctx, const char *name, const char *latex) {
    GX_TRY(ctx, -1)
    if (!name) throw std::invalid_argument("no symbol name");
    const std::string word(name);
    std::vector<text_token> toks = tokenize(word);
    if (toks.size() != 1 || !toks[0].ident || toks[0].start != 0 || toks[0].end != word.size())
        throw std::invalid_argument("'" + word + "' is not an identifier the parser can read");
    if (is_ginac_literal(word) || aero_fn::is_parser_function(word))
        throw std::invalid_argument("'" + word + "' is reserved by the expression parser");
    GiNaC::symtab &table = ctx->reader->get_syms();
    if (table.count(word)) throw std::invalid_argument("duplicate symbol '" + word + "'");
    ex s = latex ? GiNaC::realsymbol(word, latex) : GiNaC::realsymbol(word);
    int id = static_cast<int>(ctx->syms.size());
    // All-or-nothing: everything that can throw happens before the first change is kept.
    std::string stored(word);
    ctx->syms.reserve(ctx->syms.size() + 1);
    ctx->sym_names.reserve(ctx->sym_names.size() + 1);
    ctx->exs.reserve(ctx->exs.size() + 1);
    auto entry = ctx->sym_id.emplace(s, id).first;
    try {
        table[word] = s;
    } catch (...) {
        ctx->sym_id.erase(entry);
        throw;
    }
    ctx->syms.push_back(s);
    ctx->sym_names.push_back(std::move(stored));
    return ctx->put(s);
    GX_CATCH(ctx, -1)
}

int gx_symbol_id(const gx_ctx *ctx, gx_ex sym) {
    GX_TRY(ctx, -1)
    auto it = ctx->sym_id.find(ctx->get(sym));
    return it == ctx->sym_id.end() ? -1 : it->second;
    GX_CATCH(ctx, -1)
}

int gx_symbol_count(const gx_ctx *ctx) { return ctx ? static_cast<int>(ctx->syms.size()) : 0; }

gx_ex gx_symbol_by_id(const gx_ctx *ctx, int id) {
    GX_TRY(ctx, -1)
    if (id < 0 || static_cast<std::size_t>(id) >= ctx->syms.size())
        throw std::invalid_argument("invalid symbol id " + std::to_string(id));
    return const_cast<gx_ctx *>(ctx)->put(ctx->syms[static_cast<std::size_t>(id)]);
    GX_CATCH(ctx, -1)
}

gx_ex gx_parse(gx_ctx *ctx, const char *text) {
    GX_TRY(ctx, -1)
    if (!text) throw std::invalid_argument("no text to parse");
    const std::string s(text);
    const std::vector<text_token> toks = tokenize(s);
    const GiNaC::symtab &table = ctx->reader->get_syms();
    // Names are checked here, not by GiNaC: its strict mode gives no position, and it would
    // silently read I, Pi, Euler and Catalan as its own constants.
    for (std::size_t k = 0; k < toks.size(); ++k) {
        const text_token &t = toks[k];
        const std::string word = s.substr(t.start, t.end - t.start);
        if (!t.ident) {
            if (word == "{" || word == "}") throw_at(s, t.start, "unexpected '" + word + "'");
            continue;
        }
        bool call = k + 1 < toks.size() && s[toks[k + 1].start] == '(';
        if (call && !aero_fn::is_parser_function(word))
            throw_at(s, t.start, "unknown function '" + word + "'");
        if (!call && (is_ginac_literal(word) || !table.count(word)))
            throw_at(s, t.start, "unknown symbol '" + word + "'");
    }
    std::istringstream in(s);
    ex e;
    try {
        e = without_pi((*ctx->reader)(in));
    } catch (const std::exception &err) {
        // The lexer has read one character past the current token; a failed stream means it
        // reached the end. Point at the start of the token just before that look-ahead.
        std::string msg = clean_message(err.what());
        std::streamoff pos = in.tellg();
        std::size_t look = pos < 0 ? s.size() : static_cast<std::size_t>(pos) - 1;
        std::size_t off = look;
        if (msg.find("got: EOF") != std::string::npos) {
            off = toks.empty() ? 0 : toks.back().end;
        } else {
            for (const text_token &t : toks)
                if (t.end == look) off = t.start;
        }
        throw_at(s, off, msg);
    }
    if (!is_real_valued(e))
        throw std::invalid_argument("expression is not a real double (complex, out of range, or a constant)");
    // A lookup must name a table of this context by its tag, with its number of arguments.
    for (auto it = e.preorder_begin(); it != e.preorder_end(); ++it) {
        bool partial = false;
        int n = aero_fn::table_call_dims(*it, &partial);
        if (!n) continue;
        long tag, k = 0;
        std::shared_ptr<const aero_fn::table_data> t;
        if (!aero_fn::integer_arg(it->op(0), &tag) || ctx->table_number(tag) < 0 ||
            !(t = aero_fn::table_by_tag(tag)) || static_cast<int>(t->bp.size()) != n ||
            (partial && (!aero_fn::integer_arg(it->op(1), &k) || k < 0 || k >= n)))
            throw std::invalid_argument("a table lookup names no table of this context");
    }
    return ctx->put(e);
    GX_CATCH(ctx, -1)
}

gx_ex gx_number(gx_ctx *ctx, double v) {
    GX_TRY(ctx, -1)
    if (!std::isfinite(v)) throw std::invalid_argument("non-finite number");
    return ctx->put(numeric(v));
    GX_CATCH(ctx, -1)
}

gx_ex gx_integer(gx_ctx *ctx, long v) {
    GX_TRY(ctx, -1)
    return ctx->put(numeric(v));
    GX_CATCH(ctx, -1)
}

// GiNaC throws on 0^(-n) from inside a half-built power, which it then leaks: refuse it first.
// `sign` is the sign of the exponent applied to b (-1 for a / b).
static void refuse_pole(const ex &a, const ex &b, int sign) {
    if (sign < 0 ? b.is_zero()
                 : a.is_zero() && is_a<numeric>(b) &&
                       (b.is_zero() || (ex_to<numeric>(b).is_real() && ex_to<numeric>(b).is_negative())))
        throw std::domain_error(sign < 0 ? "division by zero" : "pow(0, x) with x <= 0 is undefined");
}

// Binary builders share one shape; GiNaC evaluates (and may throw on 1/0) while building.
#define GX_BINARY(NAME, EXPR)                                  \
    gx_ex NAME(gx_ctx *ctx, gx_ex ha, gx_ex hb) {              \
        GX_TRY(ctx, -1)                                        \
        const ex &a = ctx->get(ha), &b = ctx->get(hb);         \
        return ctx->put(EXPR);                                 \
        GX_CATCH(ctx, -1)                                      \
    }
GX_BINARY(gx_add, a + b)
GX_BINARY(gx_sub, a - b)
GX_BINARY(gx_mul, a * b)
GX_BINARY(gx_div, (refuse_pole(a, b, -1), a / b))
GX_BINARY(gx_pow, (refuse_pole(a, b, 1), GiNaC::pow(a, b)))

gx_ex gx_diff(gx_ctx *ctx, gx_ex e, gx_ex sym) {
    GX_TRY(ctx, -1)
    return ctx->put(ctx->get(e).diff(ctx->get_sym(sym)));
    GX_CATCH(ctx, -1)
}

// Rebuilds every sign(...) (arguments first) as signr(...); everything else is kept.
struct right_limit_map : GiNaC::map_function {
    ex operator()(const ex &e) override {
        if (!e.has(aero_fn::sign(GiNaC::wild()))) return e;
        ex inner = e.map(*this);
        if (is_ex_the_function(inner, aero_fn::sign)) return aero_fn::signr(inner.op(0));
        return inner;
    }
};

gx_ex gx_right_limits(gx_ctx *ctx, gx_ex e) {
    GX_TRY(ctx, -1)
    right_limit_map to_right;
    return ctx->put(to_right(ctx->get(e)));
    GX_CATCH(ctx, -1)
}

gx_ex gx_subs(gx_ctx *ctx, gx_ex e, int n, const gx_ex *syms, const gx_ex *vals) {
    GX_TRY(ctx, -1)
    if (n < 0 || (n > 0 && (!syms || !vals))) throw std::invalid_argument("bad substitution list");
    GiNaC::exmap map;
    for (int k = 0; k < n; ++k) map[ctx->get(syms[k])] = ctx->get(vals[k]);
    return ctx->put(without_pi(ctx->get(e).subs(map, GiNaC::subs_options::no_pattern)));
    GX_CATCH(ctx, -1)
}

gx_ex gx_expand(gx_ctx *ctx, gx_ex e) {
    GX_TRY(ctx, -1)
    return ctx->put(ctx->get(e).expand());
    GX_CATCH(ctx, -1)
}

gx_ex gx_normal(gx_ctx *ctx, gx_ex e) {
    GX_TRY(ctx, -1)
    return ctx->put(ctx->get(e).normal());
    GX_CATCH(ctx, -1)
}

int gx_is_zero(gx_ctx *ctx, gx_ex e) {
    GX_TRY(ctx, -1)
    return ctx->get(e).is_zero() ? 1 : 0;
    GX_CATCH(ctx, -1)
}

int gx_has(gx_ctx *ctx, gx_ex e, gx_ex sym) {
    GX_TRY(ctx, -1)
    return ctx->get(e).has(ctx->get_sym(sym)) ? 1 : 0;
    GX_CATCH(ctx, -1)
}

// Walks shared subtrees once; the result is sorted by id, so the pointer set only de-duplicates.
// op() of a sum or product may build a fresh temporary, whose address a later one could reuse:
// every visited node is kept alive until the walk ends.
struct id_walk {
    const gx_ctx *ctx;
    std::unordered_set<const GiNaC::basic *> seen;
    std::vector<ex> alive;
    std::vector<int> ids;

    void visit(const ex &e) {
        if (!seen.insert(&ex_to<GiNaC::basic>(e)).second) return;
        alive.push_back(e);
        if (is_a<GiNaC::symbol>(e)) {
            auto it = ctx->sym_id.find(e);
            if (it == ctx->sym_id.end()) throw std::invalid_argument("symbol outside this context");
            ids.push_back(it->second);
            return;
        }
        for (std::size_t i = 0; i < e.nops(); ++i) visit(e.op(i));
    }
};

int gx_symbols_in(gx_ctx *ctx, gx_ex e, int *ids, int max) {
    GX_TRY(ctx, -1)
    id_walk walk{ctx, {}, {}, {}};
    walk.visit(ctx->get(e));
    std::vector<int> &found = walk.ids;
    std::sort(found.begin(), found.end());
    found.erase(std::unique(found.begin(), found.end()), found.end());
    for (std::size_t k = 0; k < found.size() && static_cast<int>(k) < max; ++k) ids[k] = found[k];
    return static_cast<int>(found.size());
    GX_CATCH(ctx, -1)
}

int gx_to_double(gx_ctx *ctx, gx_ex e, double *v) {
    GX_TRY(ctx, -1)
    ex r = ctx->get(e).evalf();
    if (!is_a<numeric>(r)) throw std::invalid_argument("expression is not a constant");
    const numeric &n = ex_to<numeric>(r);
    if (!n.is_real()) throw std::invalid_argument("expression has a complex value");
    double d = n.to_double();
    if (!std::isfinite(d)) throw std::invalid_argument("expression has a non-finite value");
    if (v) *v = d;
    return 0;
    GX_CATCH(ctx, -1)
}

gx_kind gx_kind_of(const gx_ctx *ctx, gx_ex h) {
    GX_TRY(ctx, GX_OTHER)
    const ex &e = ctx->get(h);
    if (is_a<numeric>(e)) return GX_NUMERIC;
    if (is_a<GiNaC::symbol>(e)) return GX_SYMBOL;
    if (is_a<GiNaC::add>(e)) return GX_ADD;
    if (is_a<GiNaC::mul>(e)) return GX_MUL;
    if (is_a<GiNaC::power>(e)) return GX_POWER;
    if (is_a<GiNaC::function>(e)) return GX_FUNCTION;
    return GX_OTHER;
    GX_CATCH(ctx, GX_OTHER)
}

int gx_nops(const gx_ctx *ctx, gx_ex e) {
    GX_TRY(ctx, -1)
    return static_cast<int>(ctx->get(e).nops());
    GX_CATCH(ctx, -1)
}

gx_ex gx_op(gx_ctx *ctx, gx_ex h, int i) {
    GX_TRY(ctx, -1)
    const ex &e = ctx->get(h);
    if (i < 0 || static_cast<std::size_t>(i) >= e.nops())
        throw std::invalid_argument("operand index out of range");
    return ctx->put(e.op(static_cast<std::size_t>(i)));
    GX_CATCH(ctx, -1)
}

const char *gx_func_name(const gx_ctx *ctx, gx_ex h) {
    GX_TRY(ctx, nullptr)
    const ex &e = ctx->get(h);
    if (!is_a<GiNaC::function>(e)) throw std::invalid_argument("expression is not a function");
    auto &names = const_cast<gx_ctx *>(ctx)->func_names;
    return names.insert(ex_to<GiNaC::function>(e).get_name()).first->c_str();
    GX_CATCH(ctx, nullptr)
}

const char *gx_symbol_name(const gx_ctx *ctx, gx_ex h) {
    GX_TRY(ctx, nullptr)
    auto it = ctx->sym_id.find(ctx->get_sym(h));
    if (it == ctx->sym_id.end()) throw std::invalid_argument("symbol outside this context");
    return ctx->sym_names[static_cast<std::size_t>(it->second)].c_str();
    GX_CATCH(ctx, nullptr)
}

// A numeric fits a long when it is an integer within [LONG_MIN, LONG_MAX].
static bool fits_long(const numeric &n) {
    return n.is_integer() && n >= numeric(LONG_MIN) && n <= numeric(LONG_MAX);
}

int gx_numeric(const gx_ctx *ctx, gx_ex h, double *v, int *is_int, long *ival, long *num,
               long *den) {
    GX_TRY(ctx, -1)
    const ex &e = ctx->get(h);
    if (!is_a<numeric>(e)) throw std::invalid_argument("expression is not a number");
    const numeric &n = ex_to<numeric>(e);
    if (!n.is_real()) throw std::invalid_argument("number is not real");
    bool whole = fits_long(n);
    bool ratio = n.is_rational() && fits_long(n.numer()) && fits_long(n.denom());
    if (v) *v = n.to_double();
    if (is_int) *is_int = whole ? 1 : 0;
    if (ival) *ival = whole ? n.to_long() : 0;
    if (num) *num = ratio ? n.numer().to_long() : 0;
    if (den) *den = ratio ? n.denom().to_long() : 0;
    return 0;
    GX_CATCH(ctx, -1)
}

int gx_table(gx_ctx *ctx, const char *name, int ndims, const int *sizes,
             const double *const *breakpoints, const double *values, const int *linear_extrap,
             int cubic) {
    GX_TRY(ctx, -1)
    if (!name || ndims < 1 || ndims > GX_TABLE_MAX_DIMS || !sizes || !breakpoints || !values ||
        !linear_extrap)
        throw std::invalid_argument("bad table arguments");
    auto t = std::make_shared<aero_fn::table_data>();
    t->name = name;
    t->cubic = cubic != 0;
    std::size_t count = 1;
    for (int d = 0; d < ndims; d++) {
        if (sizes[d] < 2 || !breakpoints[d])
            throw std::invalid_argument("a table dimension needs at least two breakpoints");
        std::vector<double> bp(breakpoints[d], breakpoints[d] + sizes[d]);
        for (int k = 0; k < sizes[d]; k++)
            if (!std::isfinite(bp[k]) || (k > 0 && !(bp[k] > bp[k - 1])))
                throw std::invalid_argument("breakpoints must be finite and strictly increasing");
        t->bp.push_back(std::move(bp));
        t->linear.push_back(linear_extrap[d] ? 1 : 0);
        if (count > (std::size_t(1) << 40) / static_cast<std::size_t>(sizes[d]))
            throw std::invalid_argument("table too large");
        count *= static_cast<std::size_t>(sizes[d]);
    }
    t->values.assign(values, values + count);
    for (double v : t->values)
        if (!std::isfinite(v)) throw std::invalid_argument("table values must be finite");
    ctx->table_tags.reserve(ctx->table_tags.size() + 1);
    std::lock_guard<std::mutex> hold(aero_fn::registry_lock());
    auto &r = aero_fn::registry();
    r.push_back(t);
    long tag = static_cast<long>(r.size() - 1);
    ctx->table_tags.push_back(tag);
    if (tag > INT_MAX) throw std::length_error("too many tables");
    return static_cast<int>(tag);
    GX_CATCH(ctx, -1)
}

int gx_table_ref(gx_ctx *ctx, gx_ex h, int *table, int *partial, int *nargs, int *first_arg) {
    GX_TRY(ctx, -1)
    const ex &e = ctx->get(h);
    bool is_partial = false;
    int n = aero_fn::table_call_dims(e, &is_partial);
    long tag, k = -1;
    if (!n || !aero_fn::integer_arg(e.op(0), &tag)) return -1;
    int number = ctx->table_number(tag);
    if (number < 0 || (is_partial && (!aero_fn::integer_arg(e.op(1), &k) || k < 0 || k >= n)))
        return -1;
    if (table) *table = number;
    if (partial) *partial = static_cast<int>(k);
    if (nargs) *nargs = n;
    if (first_arg) *first_arg = is_partial ? 2 : 1;
    return 0;
    GX_CATCH(ctx, -1)
}

int gx_table_eval(const gx_ctx *ctx, int table, const double *x, double *out, int grad) {
    GX_TRY(ctx, -1)
    if (table < 0 || static_cast<std::size_t>(table) >= ctx->table_tags.size() || !x || !out)
        throw std::invalid_argument("bad table lookup");
    std::shared_ptr<const aero_fn::table_data> t =
        aero_fn::table_by_tag(ctx->table_tags[static_cast<std::size_t>(table)]);
    if (!t) throw std::invalid_argument("table is gone");
    aero_fn::table_lookup(*t, x, out, grad != 0);
    return 0;
    GX_CATCH(ctx, -1)
}

char *gx_to_text(gx_ctx *ctx, gx_ex e) {
    GX_TRY(ctx, nullptr)
    std::ostringstream os;
    os << ctx->get(e);
    return dup_string(os.str());
    GX_CATCH(ctx, nullptr)
}

char *gx_to_latex(gx_ctx *ctx, gx_ex e) {
    GX_TRY(ctx, nullptr)
    std::ostringstream os;
    os << GiNaC::latex << ctx->get(e);
    return dup_string(os.str());
    GX_CATCH(ctx, nullptr)
}

} // extern "C"

#if defined(__SANITIZE_ADDRESS__)
/* CLN allocates a few bytes once per process that it never frees, and GiNaC leaks the half-built
 * object when an evaluation throws; neither is ours, so sanitizer builds of anything that links the
 * shim (the generator, its tests, the build-time generation) suppress exactly those two libraries. */
extern "C" const char *__lsan_default_suppressions(void);
extern "C" const char *__lsan_default_suppressions(void)
{
    return "leak:libcln.so\nleak:libginac.so\n";
}
#endif
