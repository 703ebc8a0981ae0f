// shim_tables.cpp - gridded tables: the registry, the interpolation, tab__N/tabd__N and gx_table*.
#include "ginac/shim_internal.hpp"

#include <climits>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

// GiNaC calls a function's eval, print and derivative callbacks without any context, so the
// tables live in a process-wide registry: an expression names its table by a tag (the index in
// the registry); each context keeps the tags it registered, in order, and releases them when it
// is freed. Lookups of numeric arguments are evaluated here with the algorithm the generated C
// uses (generator/back/tables.c writes it), so both can be tested against each other.
namespace aero_fn {
static std::mutex &registry_lock() {
    static std::mutex m;
    return m;
}
static std::vector<std::shared_ptr<const table_data>> &registry() {
    static std::vector<std::shared_ptr<const table_data>> r;
    return r;
}
std::shared_ptr<const table_data> table_by_tag(long tag) {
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
// dw with respect to x; returns start. Mirrors NAME_interp_weights in the generated C.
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

unsigned tab_serial[GX_TABLE_MAX_DIMS + 1], tabd_serial[GX_TABLE_MAX_DIMS + 1];

bool integer_arg(const ex &e, long *v) {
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
bool register_table_functions() {
    for (int n = 1; n <= GX_TABLE_MAX_DIMS; n++) {
        tab_serial[n] = register_table_function(n, false);
        tabd_serial[n] = register_table_function(n, true);
    }
    return true;
}

// For a lookup or partial: the number of lookup arguments (0 if e is neither).
int table_call_dims(const ex &e, bool *partial) {
    if (!is_a<GiNaC::function>(e)) return 0;
    unsigned s = ex_to<GiNaC::function>(e).get_serial();
    for (int n = 1; n <= GX_TABLE_MAX_DIMS; n++) {
        if (s == tab_serial[n]) { *partial = false; return n; }
        if (s == tabd_serial[n]) { *partial = true; return n; }
    }
    return 0;
}
} // namespace aero_fn

// ---- the context's tables ---------------------------------------------------------------------
gx_ctx::~gx_ctx() {
    std::lock_guard<std::mutex> hold(aero_fn::registry_lock());
    for (long tag : table_tags) aero_fn::registry()[static_cast<std::size_t>(tag)].reset();
}

int gx_ctx::table_number(long tag) const {
    for (std::size_t k = 0; k < table_tags.size(); k++)
        if (table_tags[k] == tag) return static_cast<int>(k);
    return -1;
}

extern "C" {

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
    // Room first, so the push_back below cannot throw after the registry holds t; grown
    // geometrically (reserving size + 1 each time copies the vector on every table).
    if (ctx->table_tags.size() == ctx->table_tags.capacity())
        ctx->table_tags.reserve(2 * ctx->table_tags.size() + 4);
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

} // extern "C"
