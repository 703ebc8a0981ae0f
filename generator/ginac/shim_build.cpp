// shim_build.cpp - expressions built node by node from a syntax tree, as GiNaC's parser would, within a budget.
#include "ginac/shim_internal.hpp"

#include <cln/integer.h>
#include <cln/rational.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

// ---- checks of a whole expression (for gx_parse too) ------------------------------------------
// GiNaC's own rules turn some numeric arguments into Pi (atan(1) = Pi/4); the printer only
// knows numbers, so Pi becomes its value like the model language's pi.
ex aero_without_pi(const ex &e) {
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

// What gx_parse and gx_finish guarantee of a whole expression: real numbers only, and every
// lookup names a table of this context by its tag, with its number of arguments.
void aero_check_parsed(const gx_ctx *ctx, const ex &e) {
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
}

// ---- the exact-constant budget ------------------------------------------------------------------
// Decimal digits of an exact rational: the larger of its numerator's and denominator's.
static double rational_digits(const numeric &n) {
    const double log10_2 = 0.30102999566398120;
    double a = static_cast<double>(cln::integer_length(cln::the<cln::cl_I>(n.numer().to_cl_N())));
    double b = static_cast<double>(cln::integer_length(cln::the<cln::cl_I>(n.denom().to_cl_N())));
    return (a > b ? a : b) * log10_2;
}

static bool is_exact(const ex &e) {
    return is_a<numeric>(e) && ex_to<numeric>(e).is_rational();
}

// A rational too large for the budget becomes its double when that is finite; else the build
// fails with "constant too large".
static numeric within_budget(const numeric &n) {
    if (!n.is_rational() || rational_digits(n) <= GX_MAX_DIGITS) return n;
    double d = n.to_double();
    if (!std::isfinite(d)) throw std::range_error("constant too large");
    return numeric(d);
}

// The same for the numeric coefficient of a product (its other factors kept exact).
static ex coeff_within_budget(const ex &e) {
    if (is_a<numeric>(e)) return within_budget(ex_to<numeric>(e));
    if (!is_a<GiNaC::mul>(e) || e.nops() == 0) return e;
    const ex last = e.op(e.nops() - 1);
    if (!is_exact(last) || rational_digits(ex_to<numeric>(last)) <= GX_MAX_DIGITS) return e;
    return (e / last) * within_budget(ex_to<numeric>(last));
}

// log10 |n| of a nonzero rational, also beyond a double's range (then from the bit lengths).
static double log10_abs(const numeric &n) {
    double d = std::fabs(n.to_double());
    if (std::isfinite(d) && d > 0) return std::log10(d);
    const double log10_2 = 0.30102999566398120;
    double a = static_cast<double>(cln::integer_length(cln::the<cln::cl_I>(n.numer().to_cl_N())));
    double b = static_cast<double>(cln::integer_length(cln::the<cln::cl_I>(n.denom().to_cl_N())));
    return (a - b) * log10_2;
}

// base^expo as a double through logarithms (no exact power is formed); underflow gives 0.
static double power_in_double(const numeric &base, const numeric &expo) {
    double r = std::pow(10.0, log10_abs(base) * expo.to_double());
    bool negative = base.is_negative() && expo.is_integer() && expo.is_odd();
    return negative ? -r : r;
}

// The exponent's size times the base's before CLN is asked for an exact power: too large, the
// power is a double when finite, else "constant too large". e: the base (numeric, or a product
// whose numeric coefficient the power would raise).
static ex budget_power(const ex &a, const ex &b) {
    if (!is_a<numeric>(b) || !ex_to<numeric>(b).is_real()) return GiNaC::pow(a, b);
    const numeric &x = ex_to<numeric>(b);
    numeric c = 1;
    if (is_exact(a)) c = ex_to<numeric>(a);
    else if (is_a<GiNaC::mul>(a) && x.is_integer() && a.nops() > 0 && is_exact(a.op(a.nops() - 1)))
        c = ex_to<numeric>(a.op(a.nops() - 1));
    if (c.is_zero() || c == 1 || c == -1) return GiNaC::pow(a, b);
    double size = rational_digits(c) * std::fabs(x.to_double());
    if (!(size > GX_MAX_DIGITS)) return GiNaC::pow(a, b);
    if (c.is_negative() && !x.is_integer()) return GiNaC::pow(a, b); // complex: refused later
    double r = power_in_double(c, x);
    if (!std::isfinite(r)) throw std::range_error("constant too large");
    if (is_exact(a)) return numeric(r);
    return GiNaC::pow(a / c, b) * numeric(r);
}

// A float beyond a double's range (a float base raised high) is refused like an exact one.
static ex checked(const ex &e) {
    ex r = coeff_within_budget(e);
    if (is_a<numeric>(r) && ex_to<numeric>(r).is_real() && !ex_to<numeric>(r).is_rational()) {
        double d;
        try {
            d = ex_to<numeric>(r).to_double();
        } catch (...) {
            throw std::range_error("constant too large");
        }
        if (!std::isfinite(d)) throw std::range_error("constant too large");
    }
    return r;
}

// Substitution within the budget. GiNaC's subs evaluates a power after substituting in it, so
// a = 10, b = a^a^a^a would compute 10^(10^10) exactly there: when a power's exponent has a
// substituted symbol, or a large one (|n| > 64) a substituted base, the expression is rebuilt
// bottom-up with the budget's power instead (its depth is bounded by EXPR_MAX_DEPTH). Anything
// else is GiNaC's subs, unchanged.
static bool risky_powers(const ex &e, const GiNaC::exmap &m) {
    auto has_key = [&](const ex &x) {
        for (const auto &kv : m)
            if (x.has(kv.first)) return true;
        return false;
    };
    for (auto it = e.preorder_begin(); it != e.preorder_end(); ++it) {
        if (!is_a<GiNaC::power>(*it)) continue;
        const ex &x = it->op(1);
        if (has_key(x)) return true;
        if (is_a<numeric>(x) && !(GiNaC::abs(ex_to<numeric>(x)) <= 64) && has_key(it->op(0)))
            return true;
    }
    return false;
}

struct budget_subs : GiNaC::map_function {
    const GiNaC::exmap &m;
    explicit budget_subs(const GiNaC::exmap &map) : m(map) {}
    ex operator()(const ex &e) override {
        if (is_a<GiNaC::symbol>(e)) {
            auto it = m.find(e);
            return it == m.end() ? e : it->second;
        }
        if (is_a<GiNaC::power>(e)) return checked(budget_power((*this)(e.op(0)), (*this)(e.op(1))));
        return checked(e.map(*this));
    }
};

ex aero_subs(const ex &e, const GiNaC::exmap &m) {
    if (!risky_powers(e, m)) return e.subs(m, GiNaC::subs_options::no_pattern);
    budget_subs f(m);
    return f(e);
}

// The parser's function table, looked up by name and arity (see make_prototypes).
static ex call_by_table(const std::string &name, const exvector &args) {
    static const GiNaC::prototype_table table = aero_fn::make_prototypes();
    auto it = table.find(GiNaC::prototype(name, args.size()));
    if (it == table.end())
        throw std::invalid_argument("no function '" + name + "' of " + std::to_string(args.size()) +
                                    " arguments");
    // GiNaC's encoding (see serial_reader): an odd value is a function's serial, else a reader.
    auto u = reinterpret_cast<std::uintptr_t>(it->second);
    if (u & 1u) return GiNaC::function(static_cast<unsigned>(u >> 1), args);
    return it->second(args);
}

static exvector gather(const gx_ctx *ctx, int n, const gx_ex *h) {
    if (n < 0 || (n > 0 && !h)) throw std::invalid_argument("bad operand list");
    exvector v;
    v.reserve(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) v.push_back(ctx->get(h[k]));
    return v;
}

extern "C" {

gx_ex gx_number_text(gx_ctx *ctx, const char *text, size_t len) {
    GX_TRY(ctx, -1)
    if (!text || len == 0) throw std::invalid_argument("no number");
    const std::string s(text, len);
    return ctx->put(numeric(s.c_str()));
    GX_CATCH(ctx, -1)
}

gx_ex gx_pi(gx_ctx *ctx) {
    GX_TRY(ctx, -1)
    return ctx->put(GiNaC::Pi.evalf());
    GX_CATCH(ctx, -1)
}

// The parser's a - b is a + (-1)*(+b): the one-term sum is kept so the result is its result.
gx_ex gx_sum(gx_ctx *ctx, int n, const gx_ex *terms, const unsigned char *minus) {
    GX_TRY(ctx, -1)
    exvector v = gather(ctx, n, terms);
    for (int k = 0; k < n; ++k)
        if (minus && minus[k])
            v[k] = GiNaC::dynallocate<GiNaC::mul>(GiNaC::dynallocate<GiNaC::add>(exvector{v[k]}),
                                                  numeric(-1));
    if (v.size() == 1) return ctx->put(checked(v[0]));
    return ctx->put(checked(GiNaC::dynallocate<GiNaC::add>(v)));
    GX_CATCH(ctx, -1)
}

// The parser's a / b is a * (*b)^-1; a zero divisor is refused before GiNaC throws (and leaks).
gx_ex gx_product(gx_ctx *ctx, int n, const gx_ex *factors, const unsigned char *divide) {
    GX_TRY(ctx, -1)
    exvector v = gather(ctx, n, factors);
    for (int k = 0; k < n; ++k)
        if (divide && divide[k]) {
            if (v[k].is_zero()) throw std::domain_error("division by zero");
            v[k] = budget_power(GiNaC::dynallocate<GiNaC::mul>(exvector{v[k]}), numeric(-1));
        }
    if (v.size() == 1) return ctx->put(checked(v[0]));
    return ctx->put(checked(GiNaC::dynallocate<GiNaC::mul>(v)));
    GX_CATCH(ctx, -1)
}

// The parser's -a is 0 - a.
gx_ex gx_neg(gx_ctx *ctx, gx_ex a) {
    GX_TRY(ctx, -1)
    ex minus_a = GiNaC::dynallocate<GiNaC::mul>(GiNaC::dynallocate<GiNaC::add>(exvector{ctx->get(a)}),
                                                numeric(-1));
    return ctx->put(checked(GiNaC::dynallocate<GiNaC::add>(exvector{ex(0), minus_a})));
    GX_CATCH(ctx, -1)
}

gx_ex gx_power(gx_ctx *ctx, gx_ex ha, gx_ex hb) {
    GX_TRY(ctx, -1)
    const ex &a = ctx->get(ha), &b = ctx->get(hb);
    if (a.is_zero() && is_a<numeric>(b) && ex_to<numeric>(b).is_real() &&
        ex_to<numeric>(b).is_negative())
        throw std::domain_error("pow(0, x) with x < 0 is undefined");
    return ctx->put(checked(budget_power(a, b)));
    GX_CATCH(ctx, -1)
}

gx_ex gx_call(gx_ctx *ctx, const char *name, int n, const gx_ex *args) {
    GX_TRY(ctx, -1)
    if (!name) throw std::invalid_argument("no function name");
    return ctx->put(checked(call_by_table(name, gather(ctx, n, args))));
    GX_CATCH(ctx, -1)
}

gx_ex gx_symbol_by_name(gx_ctx *ctx, const char *name, size_t len) {
    GX_TRY(ctx, -1)
    if (!name) throw std::invalid_argument("no symbol name");
    const GiNaC::symtab &table = ctx->reader->get_syms();
    auto it = table.find(std::string(name, len));
    if (it == table.end() || !is_a<GiNaC::symbol>(it->second))
        throw std::invalid_argument("unknown symbol '" + std::string(name, len) + "'");
    return ctx->put(it->second);
    GX_CATCH(ctx, -1)
}

gx_ex gx_finish(gx_ctx *ctx, gx_ex e) {
    GX_TRY(ctx, -1)
    ex r = aero_without_pi(ctx->get(e));
    aero_check_parsed(ctx, r);
    return ctx->put(r);
    GX_CATCH(ctx, -1)
}

} // extern "C"
