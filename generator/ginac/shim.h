/* shim.h - the C interface to GiNaC; only the shim's .cpp files (shim_internal.hpp) include GiNaC.
 *
 * Expressions live in a context (gx_ctx) and are referred to by integer
 * handles (gx_ex, >= 0); they are freed all at once with the context. No C++
 * exception crosses this interface: a failing call returns a negative handle
 * or status and leaves a message (and, for parse errors, the 1-based line and
 * column inside the parsed text) retrievable with gx_last_error().
 *
 * Symbols must be created in model-file order: GiNaC orders terms partly by
 * creation, and the printer imposes its own canonical order on top.
 *
 * Functions the parser knows (name/arity): sin cos tan asin acos atan exp log
 * sqrt (1), atan2 (2; atan2(y, x)), abs (1, real: d|x|/dx = signr(x), see gx_right_limits),
 * sign (1), min max (2), and the conditionals ifpos(c, a, b) = (c > 0 ? a : b)
 * and ifnonneg(c, a, b) = (c >= 0 ? a : b). Inside GiNaC they are the
 * built-ins, or shim-registered functions named
 *   "fabs" "sign" "signr" "fmin" "fmax" "ifpos" "ifnonneg"
 * which gx_func_name() reports so the C printer can map them; floor and ceil
 * (1, derivative 0) are shim-registered under their own names.
 * The constant pi is a numeric, not a symbol.
 *
 * Gridded tables (see gx_table below): a lookup of an N-dimensional table is
 * tab__N(tag, x1, ..., xN) and its partial derivative with respect to argument
 * k+1 is tabd__N(tag, k, x1, ..., xN); the chain rule through them is GiNaC's.
 * The names contain "__", which model identifiers cannot.
 */
#ifndef AEROLIN_SHIM_H
#define AEROLIN_SHIM_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct gx_ctx gx_ctx;
typedef int gx_ex; /* handle; negative means error */

typedef enum gx_kind {
    GX_NUMERIC = 0, /* a number (exact rational or float) */
    GX_SYMBOL,
    GX_ADD,         /* n-ary sum, operands via gx_op */
    GX_MUL,         /* n-ary product */
    GX_POWER,       /* op 0 ^ op 1 */
    GX_FUNCTION,    /* gx_func_name(), operands are the arguments */
    GX_OTHER        /* anything the printer must refuse */
} gx_kind;

gx_ctx *gx_new(void);
void gx_free(gx_ctx *ctx); /* NULL-safe */

/* Message of the last failure ("" if none); *line, *col (may be NULL) get the
 * 1-based position inside the parsed text when the failure was a parse error,
 * else 0. */
const char *gx_last_error(const gx_ctx *ctx, int *line, int *col);

/* Create a new symbol. name is what the parser's symbol table knows it by
 * (and how it prints); latex is its TeX form (NULL: same as name). Returns its
 * handle; gx_symbol_id() of that handle is the creation index 0,1,2,... */
gx_ex gx_symbol(gx_ctx *ctx, const char *name, const char *latex);
int gx_symbol_id(const gx_ctx *ctx, gx_ex sym); /* -1 if not a symbol */
int gx_symbol_count(const gx_ctx *ctx);
gx_ex gx_symbol_by_id(const gx_ctx *ctx, int id);

/* Parse text with GiNaC's parser, strict, over the symbols created so far and
 * the function table above. Returns a handle or -1 (see gx_last_error). The generator builds
 * from its own syntax tree instead (below); GiNaC's parser recurses on the text's nesting, so
 * this is for tests and short trusted texts only. */
gx_ex gx_parse(gx_ctx *ctx, const char *text);

/* Building an expression node by node from a syntax tree, exactly as gx_parse builds it from
 * text (same GiNaC expression, no text, no recursion here): a number literal from its text
 * ("2" an exact integer, "0.5" and "1e3" floats), pi (a float), n-ary sums and products (minus[k]
 * / divide[k] non-zero: subtracted / dividing; NULL: none; a - b is a + (-1)*b, a / b is a * b^-1),
 * the negation -a, a power, a call of a function of the parser's table by name and arity (see the
 * top; a table lookup is tab__N with the tag first), and gx_finish, the checks gx_parse makes of
 * the whole result (real numbers only, lookups name this context's tables). Exact constants have a
 * budget: a rational result of more than GX_MAX_DIGITS decimal digits (a power is estimated from
 * the exponent and the base's size before it is computed) becomes its double when that is finite;
 * otherwise the call fails with gx_last_error() "constant too large". */
#define GX_MAX_DIGITS 10000
gx_ex gx_number_text(gx_ctx *ctx, const char *text, size_t len);
gx_ex gx_pi(gx_ctx *ctx);
gx_ex gx_sum(gx_ctx *ctx, int n, const gx_ex *terms, const unsigned char *minus);
gx_ex gx_product(gx_ctx *ctx, int n, const gx_ex *factors, const unsigned char *divide);
gx_ex gx_neg(gx_ctx *ctx, gx_ex a);
gx_ex gx_power(gx_ctx *ctx, gx_ex a, gx_ex b);
gx_ex gx_call(gx_ctx *ctx, const char *name, int n, const gx_ex *args);
gx_ex gx_finish(gx_ctx *ctx, gx_ex e);
/* The symbol created under this name (len bytes), or -1. */
gx_ex gx_symbol_by_name(gx_ctx *ctx, const char *name, size_t len);

/* Builders. */
gx_ex gx_number(gx_ctx *ctx, double v);
gx_ex gx_integer(gx_ctx *ctx, long v);
gx_ex gx_add(gx_ctx *ctx, gx_ex a, gx_ex b);
gx_ex gx_sub(gx_ctx *ctx, gx_ex a, gx_ex b);
gx_ex gx_mul(gx_ctx *ctx, gx_ex a, gx_ex b);
gx_ex gx_div(gx_ctx *ctx, gx_ex a, gx_ex b);
gx_ex gx_pow(gx_ctx *ctx, gx_ex a, gx_ex b);

/* Calculus and algebra. */
gx_ex gx_diff(gx_ctx *ctx, gx_ex e, gx_ex sym);
/* e with every sign(x) replaced by signr(x) = (x >= 0 ? 1 : -1), sign's right-hand
 * limit at 0. Derivatives are taken as right-hand ones at the kinks of sign and abs
 * (d|x|/dx = signr(x)), like tables' at a breakpoint: diff.c applies this to each partial, so
 * d[sign(x)*g(|x|)]/dx at x = 0 is g'(0+), not 0. Values keep sign(0) = 0. signr has
 * derivative 0, prints as "signr" and parses back, but is not in the model language. */
gx_ex gx_right_limits(gx_ctx *ctx, gx_ex e);
/* Substitute syms[k] -> vals[k] simultaneously (one pass, not recursive). A power that the
 * substitution makes exact and larger than GX_MAX_DIGITS is handled as the builders do
 * (a double, or the failure "constant too large"). */
gx_ex gx_subs(gx_ctx *ctx, gx_ex e, int n, const gx_ex *syms, const gx_ex *vals);
gx_ex gx_expand(gx_ctx *ctx, gx_ex e);
gx_ex gx_normal(gx_ctx *ctx, gx_ex e);  /* rational normal form */
/* e with every float replaced by the exact rational of its value, and every subexpression of
 * numbers only that stays unevaluated (sqrt(2), sin(1/20)) by the exact rational of its value:
 * sums and products of the result are exact, so they do not depend on GiNaC's term order. An
 * integer power of a sum is written primitive sum^n * content^n (GiNaC takes the content out only
 * when the sum's first term in its hash order has an integer coefficient). For reports only: the
 * generated code keeps the model's floats. */
gx_ex gx_exact(gx_ctx *ctx, gx_ex e);
int gx_is_zero(gx_ctx *ctx, gx_ex e);   /* 1 if e is literally 0 */
/* 1 if e depends on symbol sym. */
int gx_has(gx_ctx *ctx, gx_ex e, gx_ex sym);
/* The symbol ids e depends on, sorted ascending, without repeats; writes at
 * most max ids, returns how many there are in total (or -1 on error). */
int gx_symbols_in(gx_ctx *ctx, gx_ex e, int *ids, int max);
/* Numeric value of e after evalf; returns 0 and sets *v when e is a finite
 * real number, -1 otherwise (e still has symbols, or is complex/non-finite). */
int gx_to_double(gx_ctx *ctx, gx_ex e, double *v);

/* Inspection (for the CSE and the C printer). */
gx_kind gx_kind_of(const gx_ctx *ctx, gx_ex e);
int gx_nops(const gx_ctx *ctx, gx_ex e);
gx_ex gx_op(gx_ctx *ctx, gx_ex e, int i);
const char *gx_func_name(const gx_ctx *ctx, gx_ex e); /* GX_FUNCTION only */
const char *gx_symbol_name(const gx_ctx *ctx, gx_ex e); /* GX_SYMBOL only */
/* GX_NUMERIC: the value as a double; *is_int set when it is an integer that
 * fits in a long (then *ival holds it); *num, *den (may be NULL) get the
 * rational's parts when it is an exact rational that fits in longs, else 0/0. */
int gx_numeric(const gx_ctx *ctx, gx_ex e, double *v, int *is_int, long *ival,
               long *num, long *den);

/* ---- gridded tables ------------------------------------------------------
 * A table of 1..GX_TABLE_MAX_DIMS dimensions: sizes[d] >= 2 strictly
 * increasing finite breakpoints per dimension, values in row-major order (the
 * last dimension varies fastest), per dimension clamp (linear_extrap[d] == 0:
 * the argument is limited to [first, last] breakpoint, the partial is 0
 * outside) or linear extrapolation (the end cell continues), and multilinear
 * (cubic == 0) or tensor-product cubic Hermite interpolation with three-point
 * (parabolic) slopes (cubic == 1, C1). At a breakpoint the cell to its right is
 * used (the last cell at the upper end), which fixes the partials of a linear
 * table there. The data are copied.
 * Returns the tag (>= 0) by which expressions name the table, or -1. Tables are
 * numbered 0, 1, ... in each context in the order of these calls. */
#define GX_TABLE_MAX_DIMS 5
int gx_table(gx_ctx *ctx, const char *name, int ndims, const int *sizes,
             const double *const *breakpoints, const double *values,
             const int *linear_extrap, int cubic);
/* For a lookup (tab__N) or partial (tabd__N) of a table of this context: sets
 * *table (its number), *partial (-1 for the value, else the 0-based argument
 * it is the partial derivative for), *nargs (N, the lookup's arguments are
 * operands first_arg .. first_arg+N-1) and returns 0; -1 if e is anything else. */
int gx_table_ref(gx_ctx *ctx, gx_ex e, int *table, int *partial, int *nargs,
                 int *first_arg);
/* Numeric lookup of table number `table` at x[ndims]: out[0] the value and,
 * when grad, out[1 + k] the partial with respect to x[k]. Returns 0 or -1. */
int gx_table_eval(const gx_ctx *ctx, int table, const double *x, double *out, int grad);

/* Text forms for reports (caller frees with free()). NULL on error. A lookup
 * prints as NAME(args), a partial as D[k](NAME)(args); neither parses back. */
char *gx_to_text(gx_ctx *ctx, gx_ex e);
char *gx_to_latex(gx_ctx *ctx, gx_ex e);

#ifdef __cplusplus
}
#endif

#endif /* AEROLIN_SHIM_H */
