/* expr.c - checks one model expression and rewrites it into unambiguous text for gx_parse. */
#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include "front/alloc.h"
#include "front/expr.h"

/* printf into a new string. */
static char *format(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static char *format(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    char *s = fe_alloc((size_t)n + 1);
    va_start(ap, fmt);
    vsnprintf(s, (size_t)n + 1, fmt, ap);
    va_end(ap);
    return s;
}

/* ---- names ----------------------------------------------------------------- */

typedef struct function {
    const char *name;
    int arity;
} function;

static const function functions[] = {
    {"sqrt", 1}, {"exp", 1},   {"log", 1},  {"sin", 1},  {"cos", 1},
    {"tan", 1},  {"asin", 1},  {"acos", 1}, {"atan", 1}, {"atan2", 2},
    {"abs", 1},  {"sign", 1},  {"min", 2},  {"max", 2},  {"if", 3},
    {"floor", 1}, {"ceil", 1}, {"der", 1},  {NULL, 0}};

static const char *const keywords[] = {"pi",    "model", "states",      "inputs", "param",
                                       "let",   "output", "point",      "breakpoints",
                                       "table", "daveml", NULL};

static int same(const char *word, const char *s, size_t n)
{
    return strlen(word) == n && memcmp(word, s, n) == 0;
}

static const function *find_function(const char *s, size_t n)
{
    for (const function *f = functions; f->name; f++)
        if (same(f->name, s, n))
            return f;
    return NULL;
}

int expr_is_reserved(const char *name, size_t len)
{
    if (find_function(name, len))
        return 1;
    for (const char *const *k = keywords; *k; k++)
        if (same(*k, name, len))
            return 1;
    return 0;
}

/* ---- tokens ---------------------------------------------------------------- */

typedef enum tkind { TK_END, TK_NUM, TK_NAME, TK_OP, TK_CMP } tkind;

typedef struct token {
    tkind kind;
    int off, len;
    char op; /* TK_OP: one of + - * / ^ ( ) ,   TK_CMP: < or > */
    int or_equal; /* TK_CMP: <= or >= */
} token;

typedef struct parser {
    const aero_expr_src *src;
    const char *s;
    int n, pos, depth;
    token tok;
    aero_diag *d;
    int errors;
    int failed; /* after a syntax error nothing more can be understood */
    expr_ident *ids;
    int nids;
    const expr_tables *tables;
    expr_ident *calls;
    int ncalls;
} parser;

static void vproblem(parser *p, int off, const char *fmt, va_list ap)
{
    if (p->failed) /* what follows a syntax error is not worth reporting */
        return;
    p->errors++;
    if (!p->d)
        return;
    char msg[256];
    vsnprintf(msg, sizeof msg, fmt, ap);
    aero_error(p->d, aero_expr_loc(p->src, off), "%s", msg);
}

/* A problem after which parsing can go on (an arity, an unknown name). */
static void problem(parser *p, int off, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void problem(parser *p, int off, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vproblem(p, off, fmt, ap);
    va_end(ap);
}

/* A syntax error: reported once, then the parse unwinds. */
static void syntax_error(parser *p, int off, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void syntax_error(parser *p, int off, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vproblem(p, off, fmt, ap);
    va_end(ap);
    p->failed = 1;
}

/* "'text'" or "end of expression", for messages. */
static const char *describe(const parser *p, const token *t, char *buf, size_t size)
{
    if (t->kind == TK_END)
        return "end of expression";
    snprintf(buf, size, "'%.*s'", t->len > 40 ? 40 : t->len, p->s + t->off);
    return buf;
}

static int is_name_char(int c) { return isalnum(c) || c == '_'; }

static int has_double_underscore(const char *s, int n)
{
    for (int i = 0; i + 1 < n; i++)
        if (s[i] == '_' && s[i + 1] == '_')
            return 1;
    return 0;
}

static void scan_number(parser *p, token *t)
{
    const char *s = p->s;
    int i = p->pos, nonzero = 0;
    while (i < p->n && (isdigit((unsigned char)s[i]) || s[i] == '.')) {
        nonzero |= s[i] >= '1' && s[i] <= '9';
        i++;
    }
    if (i < p->n && (s[i] == 'e' || s[i] == 'E')) {
        int j = i + 1;
        if (j < p->n && (s[j] == '+' || s[j] == '-'))
            j++;
        if (j < p->n && isdigit((unsigned char)s[j])) {
            i = j;
            while (i < p->n && isdigit((unsigned char)s[i]))
                i++;
        }
    }
    int end = i, dots = 0;
    for (int k = p->pos; k < end; k++)
        dots += s[k] == '.';
    while (i < p->n && (is_name_char((unsigned char)s[i]) || s[i] == '.'))
        i++;
    t->kind = TK_NUM;
    t->len = i - p->pos;
    p->pos = i;
    if (i != end || dots > 1) {
        problem(p, t->off, "invalid number '%.*s'", t->len, s + t->off);
        return;
    }
    char *text = fe_strndup(s + t->off, (size_t)t->len);
    double v = strtod(text, NULL);
    if (!isfinite(v))
        problem(p, t->off, "number '%s' is out of range (not a finite double)", text);
    else if (v == 0 && nonzero && p->d)
        aero_warning(p->d, aero_expr_loc(p->src, t->off),
                     "number '%s' is too small for a double and becomes 0", text);
    free(text);
}

static void next(parser *p)
{
    const char *s = p->s;
    token *t = &p->tok;
    while (p->pos < p->n && isspace((unsigned char)s[p->pos]))
        p->pos++;
    memset(t, 0, sizeof *t);
    t->off = p->pos;
    if (p->pos >= p->n) {
        t->kind = TK_END;
        return;
    }
    unsigned char c = (unsigned char)s[p->pos];
    if (isalpha(c) || c == '_') {
        int i = p->pos;
        while (i < p->n && is_name_char((unsigned char)s[i]))
            i++;
        t->kind = TK_NAME;
        t->len = i - p->pos;
        p->pos = i;
        if (c == '_')
            problem(p, t->off, "'%.*s' is not a valid name: names start with a letter",
                    t->len, s + t->off);
        else if (has_double_underscore(s + t->off, t->len))
            problem(p, t->off, "'%.*s' is not a valid name: names may not contain '__'",
                    t->len, s + t->off);
    } else if (isdigit(c) || (c == '.' && p->pos + 1 < p->n &&
                              isdigit((unsigned char)s[p->pos + 1]))) {
        scan_number(p, t);
    } else if (c == '<' || c == '>') {
        t->kind = TK_CMP;
        t->op = (char)c;
        t->or_equal = p->pos + 1 < p->n && s[p->pos + 1] == '=';
        t->len = 1 + t->or_equal;
        p->pos += t->len;
    } else if (strchr("+-*/^(),", c)) {
        t->kind = TK_OP;
        t->op = (char)c;
        t->len = 1;
        p->pos++;
    } else {
        int len = 1; /* a whole UTF-8 sequence, so the message shows a character */
        while (p->pos + len < p->n && ((unsigned char)s[p->pos + len] & 0xC0) == 0x80)
            len++;
        if (c < 0x20 || c == 0x7f)
            syntax_error(p, t->off, "unexpected byte 0x%02x", c);
        else
            syntax_error(p, t->off, "unexpected character '%.*s'", len, s + t->off);
        t->kind = TK_END;
    }
}

static int at_op(const parser *p, char op) { return p->tok.kind == TK_OP && p->tok.op == op; }

/* ---- grammar --------------------------------------------------------------- *
 * value   = sum                       (a comparison here is an error)
 * sum     = term { (+|-) term }
 * term    = unary { (*|/) unary }
 * unary   = - unary | power            (-x^2 is -(x^2))
 * power   = primary [ ^ unary ]        (right-associative; x^-2 allowed)
 * primary = number | name | name ( args ) | ( value )
 * Each function returns the rewritten text (NULL after a syntax error) and
 * sets *atom when the text needs no parentheses as an operand. */

static char *parse_sum(parser *p, int *atom);

static char *wrap(char *s, int atom)
{
    if (atom)
        return s;
    char *r = format("(%s)", s);
    free(s);
    return r;
}

static char *binary(char *a, int a_atom, const char *op, char *b, int b_atom)
{
    a = wrap(a, a_atom);
    b = wrap(b, b_atom);
    char *r = format("%s%s%s", a, op, b);
    free(a);
    free(b);
    return r;
}

static void add_ident(parser *p, int off, int len, int in_der)
{
    expr_ident id = {off, len, in_der};
    FE_PUSH(p->ids, p->nids, id);
}

static void skip_comparisons(parser *p)
{
    while (!p->failed && p->tok.kind == TK_CMP) {
        problem(p, p->tok.off, "a comparison is only allowed as the first argument of if()");
        next(p);
        int atom;
        free(parse_sum(p, &atom));
    }
}

static char *parse_value(parser *p, int *atom)
{
    char *s = parse_sum(p, atom);
    skip_comparisons(p);
    if (p->failed) {
        free(s);
        return NULL;
    }
    return s;
}

/* der(name): the time derivative of a state, the symbol der__name. */
static char *parse_der(parser *p, int *atom)
{
    token name = p->tok;
    if (name.kind != TK_NAME || expr_is_reserved(p->s + name.off, (size_t)name.len)) {
        syntax_error(p, name.off, "der() takes the name of a state");
        return NULL;
    }
    next(p);
    if (!at_op(p, ')')) {
        syntax_error(p, name.off, "der() takes the name of a state");
        return NULL;
    }
    next(p);
    add_ident(p, name.off, name.len, 1);
    *atom = 1;
    return format("der__%.*s", name.len, p->s + name.off);
}

/* The first argument of if(): a < b, a <= b, a > b or a >= b, rewritten as
 * the difference that ifpos/ifnonneg test. */
static char *parse_condition(parser *p, int *is_strict)
{
    int start = p->tok.off, a_atom, b_atom;
    char *a = parse_sum(p, &a_atom);
    if (!a)
        return NULL;
    if (p->tok.kind != TK_CMP) {
        problem(p, start, "the first argument of if() must be a comparison (<, <=, > or >=)");
        *is_strict = 1;
        return a;
    }
    token cmp = p->tok;
    next(p);
    char *b = parse_sum(p, &b_atom);
    if (!b) {
        free(a);
        return NULL;
    }
    if (p->tok.kind == TK_CMP) {
        problem(p, p->tok.off, "if() takes a single comparison, not a chain");
        int ignored;
        while (!p->failed && p->tok.kind == TK_CMP) {
            next(p);
            free(parse_sum(p, &ignored));
        }
    }
    if (p->failed) {
        free(a);
        free(b);
        return NULL;
    }
    *is_strict = !cmp.or_equal;
    /* a < b  <=>  b - a > 0;   a > b  <=>  a - b > 0 */
    return cmp.op == '<' ? binary(b, b_atom, "-", a, a_atom) : binary(a, a_atom, "-", b, b_atom);
}

/* The index of the table named s (n bytes), or -1. */
static int find_table(const parser *p, const char *s, size_t n)
{
    for (int k = 0; p->tables && k < p->tables->n; k++)
        if (same(p->tables->names[k], s, n))
            return k;
    return -1;
}

/* table: the index of the table being looked up, or -1 (a function, or an
 * unknown name already reported or accepted). */
static char *parse_call(parser *p, const function *f, const token *name, int table, int *atom)
{
    int open = p->tok.off;
    next(p); /* '(' */
    if (f && strcmp(f->name, "der") == 0)
        return parse_der(p, atom);
    int nargs = 0, is_strict = 1, arg_atom;
    char *text = NULL;
    if (at_op(p, ')')) {
        next(p);
    } else {
        for (;;) {
            char *arg = nargs == 0 && f && strcmp(f->name, "if") == 0
                            ? parse_condition(p, &is_strict)
                            : parse_value(p, &arg_atom);
            if (!arg) {
                free(text);
                return NULL;
            }
            char *joined = text ? format("%s,%s", text, arg) : format("%s", arg);
            free(text);
            free(arg);
            text = joined;
            nargs++;
            if (at_op(p, ',')) {
                next(p);
                continue;
            }
            if (at_op(p, ')')) {
                next(p);
                break;
            }
            char buf[64];
            if (p->tok.kind == TK_END)
                syntax_error(p, open, "missing ')' for this '('");
            else
                syntax_error(p, p->tok.off, "expected ',' or ')', found %s",
                             describe(p, &p->tok, buf, sizeof buf));
            free(text);
            return NULL;
        }
    }
    if (f && nargs != f->arity)
        problem(p, name->off, "%s() takes %d argument%s, %d given", f->name, f->arity,
                f->arity == 1 ? "" : "s", nargs);
    if (table >= 0) {
        int want = p->tables->ndims[table];
        if (nargs != want)
            problem(p, name->off, "table '%.*s' takes %d argument%s, %d given", name->len,
                    p->s + name->off, want, want == 1 ? "" : "s", nargs);
        expr_ident call = {name->off, name->len, table};
        FE_PUSH(p->calls, p->ncalls, call);
        char *r = format("tab__%d(%d,%s)", want, p->tables->tags ? p->tables->tags[table] : 0,
                         text ? text : "");
        free(text);
        *atom = 1;
        return r;
    }
    const char *gx_name = f ? f->name : "unknown";
    if (f && strcmp(f->name, "if") == 0)
        gx_name = is_strict ? "ifpos" : "ifnonneg";
    char *r = format("%s(%s)", gx_name, text ? text : "");
    free(text);
    *atom = 1;
    return r;
}

static char *parse_primary(parser *p, int *atom)
{
    token t = p->tok;
    const char *s = p->s + t.off;
    char buf[64];
    *atom = 1;
    if (t.kind == TK_NUM) {
        next(p);
        return fe_strndup(s, (size_t)t.len);
    }
    if (t.kind == TK_NAME) {
        next(p);
        const function *f = find_function(s, (size_t)t.len);
        if (same("pi", s, (size_t)t.len)) {
            if (at_op(p, '(')) {
                syntax_error(p, t.off, "'pi' is a constant, not a function");
                return NULL;
            }
            return format("pi");
        }
        if (f && !at_op(p, '(')) {
            syntax_error(p, t.off, "'%s' is a function: expected '(' after it", f->name);
            return NULL;
        }
        int table = f ? -1 : find_table(p, s, (size_t)t.len);
        if (!f && table < 0 && at_op(p, '(') && !(p->tables && p->tables->any_call))
            problem(p, t.off, "unknown function '%.*s'", t.len, s);
        if (at_op(p, '('))
            return parse_call(p, f, &t, table, atom);
        add_ident(p, t.off, t.len, 0);
        return fe_strndup(s, (size_t)t.len);
    }
    if (at_op(p, '(')) {
        next(p);
        char *inner = parse_value(p, atom);
        if (!inner)
            return NULL;
        if (!at_op(p, ')')) {
            if (p->tok.kind == TK_END)
                syntax_error(p, t.off, "missing ')' for this '('");
            else
                syntax_error(p, p->tok.off, "expected ')', found %s",
                             describe(p, &p->tok, buf, sizeof buf));
            free(inner);
            return NULL;
        }
        next(p);
        return inner;
    }
    syntax_error(p, t.off, "expected an operand, found %s", describe(p, &t, buf, sizeof buf));
    return NULL;
}

static char *parse_unary(parser *p, int *atom);

static char *parse_power(parser *p, int *atom)
{
    char *a = parse_primary(p, atom);
    if (!a || !at_op(p, '^'))
        return a;
    next(p);
    int b_atom;
    char *b = parse_unary(p, &b_atom);
    if (!b) {
        free(a);
        return NULL;
    }
    char *r = binary(a, *atom, "^", b, b_atom);
    *atom = 0;
    return r;
}

static char *parse_unary(parser *p, int *atom)
{
    /* Bounded recursion: a pathological input must not overflow the stack. */
    if (++p->depth > 200) {
        syntax_error(p, p->tok.off, "expression is nested too deeply");
        return NULL;
    }
    char *r;
    if (at_op(p, '-')) {
        next(p);
        int a_atom;
        char *a = parse_unary(p, &a_atom);
        r = NULL;
        if (a) {
            a = wrap(a, a_atom);
            r = format("-%s", a);
            free(a);
        }
        *atom = 0;
    } else {
        r = parse_power(p, atom);
    }
    p->depth--;
    return r;
}

/* term and sum: left-associative chains of one precedence level. */
static char *parse_chain(parser *p, int *atom, const char *ops,
                         char *(*operand)(parser *, int *))
{
    char *a = operand(p, atom);
    while (a && p->tok.kind == TK_OP && strchr(ops, p->tok.op)) {
        char op[2] = {p->tok.op, '\0'};
        int b_atom;
        next(p);
        char *b = operand(p, &b_atom);
        if (!b) {
            free(a);
            return NULL;
        }
        a = binary(a, *atom, op, b, b_atom);
        *atom = 0;
    }
    return a;
}

static char *parse_term(parser *p, int *atom) { return parse_chain(p, atom, "*/", parse_unary); }
static char *parse_sum(parser *p, int *atom) { return parse_chain(p, atom, "+-", parse_term); }

int expr_check(const aero_expr_src *src, aero_diag *d, expr_info *info)
{
    return expr_check_tables(src, d, info, NULL);
}

int expr_check_tables(const aero_expr_src *src, aero_diag *d, expr_info *info,
                      const expr_tables *tables)
{
    parser p = {0};
    p.src = src;
    p.tables = tables;
    p.s = src->text ? src->text : "";
    p.n = (int)strlen(p.s);
    p.d = d;
    next(&p);
    int atom;
    char *text = NULL;
    if (p.tok.kind == TK_END && !p.failed)
        syntax_error(&p, 0, "missing expression");
    else
        text = parse_value(&p, &atom);
    if (text && p.tok.kind != TK_END) {
        char buf[64];
        if (at_op(&p, ')'))
            syntax_error(&p, p.tok.off, "unmatched ')'");
        else
            syntax_error(&p, p.tok.off, "expected an operator, found %s",
                         describe(&p, &p.tok, buf, sizeof buf));
    }
    if (info && p.errors == 0) {
        info->gx_text = text;
        info->nids = p.nids;
        info->ids = p.ids;
        info->ncalls = p.ncalls;
        info->calls = p.calls;
        return 0;
    }
    free(text);
    free(p.ids);
    free(p.calls);
    return p.errors;
}

void expr_info_free(expr_info *info)
{
    if (!info)
        return;
    free(info->gx_text);
    free(info->ids);
    free(info->calls);
    info->gx_text = NULL;
    info->ids = NULL;
    info->calls = NULL;
    info->nids = 0;
    info->ncalls = 0;
}
