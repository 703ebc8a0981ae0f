// shim.cpp - the C API of shim.h over GiNaC: the context's handles, symbols, parser and algebra.
#include "ginac/shim_internal.hpp"

#include <algorithm>
#include <cctype>
#include <climits>
#include <cln/real.h>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <unordered_set>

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

// ---- the context ------------------------------------------------------------------------------
// gx_ctx, set_error and the GX_TRY/GX_CATCH around every entry point: shim_internal.hpp.
static char *dup_string(const std::string &s) {
    char *p = static_cast<char *>(std::malloc(s.size() + 1));
    if (!p) throw std::bad_alloc();
    std::memcpy(p, s.c_str(), s.size() + 1);
    return p;
}

template <class T> static void room_for_one(std::vector<T> &v) {
    if (v.size() == v.capacity()) v.reserve(2 * v.size() + 16);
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
    // Room for one more, grown geometrically (reserving size + 1 each time would copy every
    // symbol at every call: quadratic in a model of 100 000 names).
    room_for_one(ctx->syms);
    room_for_one(ctx->sym_names);
    room_for_one(ctx->exs);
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
        e = aero_without_pi((*ctx->reader)(in));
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
    aero_check_parsed(ctx, e);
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
    // Only the keys that can match go into the map: a symbol that does not occur in e changes
    // nothing. Callers pass every parameter for every default (n of them, n times), and the map
    // and aero_subs' scan of it for each power would make that quadratic.
    const ex &src = ctx->get(e);
    std::unordered_set<ex> present;
    for (auto it = src.preorder_begin(); it != src.preorder_end(); ++it)
        if (is_a<GiNaC::symbol>(*it)) present.insert(*it);
    GiNaC::exmap map;
    for (int k = 0; k < n; ++k) {
        const ex &key = ctx->get(syms[k]);
        const ex &val = ctx->get(vals[k]);
        if (!is_a<GiNaC::symbol>(key) || present.count(key)) map[key] = val;
    }
    return ctx->put(aero_without_pi(aero_subs(src, map)));
    GX_CATCH(ctx, -1)
}

gx_ex gx_expand(gx_ctx *ctx, gx_ex e) {
    GX_TRY(ctx, -1)
    return ctx->put(ctx->get(e).expand());
    GX_CATCH(ctx, -1)
}

// Bottom-up: a float becomes the exact rational of its value, and a node of numbers only that
// GiNaC keeps unevaluated (sqrt(2), sin(1/20), a number times such a power) the exact rational of
// its float value. Algebra on the result is exact, so it does not depend on the order GiNaC
// combines terms in (its hash order, which moves from run to run with the addresses of type names).
struct exact_map : GiNaC::map_function {
    static bool numbers_only(const ex &e, int depth) {
        if (is_a<numeric>(e)) return true;
        if (depth == 0 || is_a<GiNaC::symbol>(e) || e.nops() == 0) return false;
        for (std::size_t i = 0; i < e.nops(); ++i)
            if (!numbers_only(e.op(i), depth - 1)) return false;
        return true;
    }
    static ex exact_number(const numeric &n) {
        if (n.is_rational() || !n.is_real()) return n;
        return numeric(cln::rational(cln::the<cln::cl_R>(n.to_cl_N())));
    }
    // GiNaC takes the integer content out of a sum raised to an integer power only when the
    // sum's first term in its (hash) order has an integer coefficient. Taken out always, the
    // power is the same in every run: the primitive sum (up to a sign, which the printer fixes).
    // The same rule applies to a sum that is a factor of a product (mul::eval).
    static bool primitive_sum(const ex &sum, ex &primitive, numeric &content) {
        if (!is_a<GiNaC::add>(sum)) return false;
        for (std::size_t i = 0; i < sum.nops(); ++i) {
            const ex &t = sum.op(i);
            const ex c = is_a<GiNaC::mul>(t) ? t.op(t.nops() - 1) : t;
            if (is_a<numeric>(c) && !ex_to<numeric>(c).is_rational()) return false;
        }
        content = sum.integer_content();
        if (content.is_zero() || content.is_equal(1)) return false;
        const ex inverse = content.inverse();
        exvector terms;
        for (std::size_t i = 0; i < sum.nops(); ++i) terms.push_back(sum.op(i) * inverse);
        primitive = GiNaC::dynallocate<GiNaC::add>(terms);
        return true;
    }
    static ex primitive_power(const ex &p) {
        const ex &expo = p.op(1);
        ex primitive;
        numeric content;
        if (!is_a<numeric>(expo) || !ex_to<numeric>(expo).is_integer() ||
            !primitive_sum(p.op(0), primitive, content))
            return p;
        return GiNaC::pow(primitive, expo) * GiNaC::pow(content, expo);
    }
    static ex primitive_factors(const ex &m) {
        exvector factors;
        bool changed = false;
        for (std::size_t i = 0; i < m.nops(); ++i) {
            ex primitive;
            numeric content;
            if (primitive_sum(m.op(i), primitive, content)) {
                factors.push_back(primitive);
                factors.push_back(content);
                changed = true;
            } else {
                factors.push_back(m.op(i));
            }
        }
        return changed ? ex(GiNaC::dynallocate<GiNaC::mul>(factors)) : m;
    }
    ex operator()(const ex &e) override {
        if (is_a<numeric>(e)) return exact_number(ex_to<numeric>(e));
        if (is_a<GiNaC::symbol>(e) || e.nops() == 0) return e;
        ex inner = e.map(*this);
        if (is_a<GiNaC::power>(inner)) inner = primitive_power(inner);
        else if (is_a<GiNaC::mul>(inner)) inner = primitive_factors(inner);
        if (!is_a<numeric>(inner) && numbers_only(inner, 2)) {
            ex v = inner.evalf();
            if (is_a<numeric>(v) && ex_to<numeric>(v).is_real()) return exact_number(ex_to<numeric>(v));
        }
        return is_a<numeric>(inner) ? exact_number(ex_to<numeric>(inner)) : inner;
    }
};

gx_ex gx_exact(gx_ctx *ctx, gx_ex e) {
    GX_TRY(ctx, -1)
    exact_map to_exact;
    return ctx->put(to_exact(ctx->get(e)));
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
    // The bounds are made once: building two numerics per call cost more than the comparison
    // (the DAG builder asks this of every element of a dense Jacobian, nx^2 of them).
    static const numeric lowest(LONG_MIN), highest(LONG_MAX);
    return n.is_integer() && n >= lowest && n <= highest;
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
