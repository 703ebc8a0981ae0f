// shim_internal.hpp - the shim's C++ side that its .cpp files share; C code sees only shim.h.
//
//   shim.cpp            the C API over a context: handles, symbols, parser, builders, calculus,
//                       inspection and text forms
//   shim_functions.cpp  the real-valued functions the model language adds to GiNaC, and the
//                       parser's function table
//   shim_tables.cpp     gridded tables: the registry, the interpolation, tab__N/tabd__N, gx_table*
//   shim_build.cpp      expressions built from a syntax tree as the parser would, and the budget
//                       on exact constants
// Every extern "C" function wraps its body in GX_TRY/GX_CATCH, so no exception crosses into C.
#ifndef AEROLIN_SHIM_INTERNAL_HPP
#define AEROLIN_SHIM_INTERNAL_HPP

#include "ginac/shim.h"

#include <ginac/ginac.h>

#include <map>
#include <memory>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

using GiNaC::ex;
using GiNaC::exvector;
using GiNaC::ex_to;
using GiNaC::is_a;
using GiNaC::numeric;

// ---- real-valued functions the model language adds (shim_functions.cpp) -----------------------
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

inline bool real_number(const ex &e) {
    return is_a<numeric>(e) && ex_to<numeric>(e).is_real();
}
inline const numeric &num(const ex &e) { return ex_to<numeric>(e); }

// The parser's function table: the built-ins we keep, ours, and the tables' (for gx_new).
GiNaC::prototype_table make_prototypes();
// true if name is a function of that table (so it cannot be a symbol).
bool is_parser_function(const std::string &name);

// ---- gridded tables (shim_tables.cpp) ---------------------------------------------------------
struct table_data {
    std::string name;
    std::vector<std::vector<double>> bp; // per dimension
    std::vector<double> values;          // last dimension fastest
    std::vector<int> linear;             // per dimension: 1 linear extrapolation, 0 clamp
    bool cubic = false;
};

// The table registered under this tag, or nullptr (unknown, or its context is freed).
std::shared_ptr<const table_data> table_by_tag(long tag);
// true and *v = e when e is an integer number.
bool integer_arg(const ex &e, long *v);
// For a lookup or partial: the number of lookup arguments (0 if e is neither).
int table_call_dims(const ex &e, bool *partial);
// The GiNaC serials of tab__N and tabd__N (N = 1..GX_TABLE_MAX_DIMS), set by
// register_table_functions. shim_functions.cpp calls it right after registering its own
// functions: GiNaC numbers functions in registration order and orders terms partly by serial.
extern unsigned tab_serial[GX_TABLE_MAX_DIMS + 1], tabd_serial[GX_TABLE_MAX_DIMS + 1];
bool register_table_functions();
} // namespace aero_fn

// ---- the context (shim.cpp; its tables in shim_tables.cpp) ------------------------------------
struct gx_ctx {
    std::vector<ex> exs;                         // handle -> expression
    std::vector<ex> syms;                        // symbol id -> symbol, creation order
    std::vector<std::string> sym_names;          // symbol id -> name
    // symbol -> id (lookup only; hashed: every symbol a walk meets is looked up, and a model has
    // tens of thousands of them)
    std::unordered_map<ex, int> sym_id;
    std::unique_ptr<GiNaC::parser> reader;       // strict, knows exactly our symbols
    std::set<std::string> func_names;            // stable storage for gx_func_name
    std::vector<long> table_tags;                // table number -> tag in the registry
    mutable std::string err;
    mutable int err_line = 0, err_col = 0;

    gx_ctx() = default;
    gx_ctx(const gx_ctx &) = delete;
    gx_ctx &operator=(const gx_ctx &) = delete;
    ~gx_ctx(); // releases its tables (shim_tables.cpp)
    int table_number(long tag) const; // the number of the table with this tag, or -1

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

// shim_build.cpp: Pi (which GiNaC's rules can produce) as its value; the checks of a whole expression
// that gx_parse and gx_finish make (real-valued, lookups of this context's tables).
ex aero_without_pi(const ex &e);
void aero_check_parsed(const gx_ctx *ctx, const ex &e);
// shim_build.cpp: subs (no patterns) that keeps exact constants within the budget.
ex aero_subs(const ex &e, const GiNaC::exmap &m);

inline void set_error(const gx_ctx *ctx, const char *msg, int line, int col) noexcept {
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

#endif // AEROLIN_SHIM_INTERNAL_HPP
