// shim_functions.cpp - the model language's real-valued functions in GiNaC, and the parser table.
#include "ginac/shim_internal.hpp"

#include <cmath>
#include <cstdint>
#include <set>
#include <string>

namespace aero_fn {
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

// The tables' functions come next, as they always have (see tab_serial).
static const bool table_functions_registered = register_table_functions();

// The parser's table maps a name/arity to a reader. GiNaC tells its own registered functions from
// real reader pointers by the low bit ((serial << 1) | 1, see its default_reader.cpp); our readers
// would be plain functions whose addresses need not be even, so ours are given as serials too.
static GiNaC::reader_func serial_reader(unsigned serial) {
    return reinterpret_cast<GiNaC::reader_func>((static_cast<std::uintptr_t>(serial) << 1) | 1u);
}

GiNaC::prototype_table make_prototypes() {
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

bool is_parser_function(const std::string &name) {
    static const std::set<std::string> names = {
        "sin", "cos", "tan", "asin", "acos", "atan", "exp", "log", "sqrt", "atan2",
        "abs", "sign", "signr", "min", "max", "ifpos", "ifnonneg", "floor", "ceil",
        "tab__1", "tab__2", "tab__3", "tab__4", "tab__5",
        "tabd__1", "tabd__2", "tabd__3", "tabd__4", "tabd__5"};
    return names.count(name) != 0;
}
} // namespace aero_fn
