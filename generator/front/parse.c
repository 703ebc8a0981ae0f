/* parse.c - reads a model file into an aero_model: statements, names, units, expression text, tables and locations. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <nettle/sha2.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include "front/daveml.h"
#include "front/expr.h"
#include "front/front.h"

/* ---- tokens ------------------------------------------------------------------
 * The whole file is tokenised first; a T_END token closes every statement, so
 * the statement parsers below never look past it and an error in one
 * statement cannot disturb the next. */

typedef enum tkind { T_END, T_NAME, T_NUM, T_STRING, T_UNIT, T_PUNCT, T_BAD } tkind;

typedef struct tok {
    tkind kind;
    int off, len; /* bytes of the token in the file */
    int line, col;
    char *text;   /* T_STRING, T_UNIT: the contents */
    const char *error; /* what is wrong with it, reported with its statement */
} tok;

/* An equation's left-hand side until states can be looked up (end of file). */
typedef struct eqn_name {
    char *name;
    aero_loc loc;
} eqn_name;

/* A table's breakpoint-set names and where its values were given, until every
 * set is known (end of file). */
typedef struct table_refs {
    char *set[AERO_TABLE_MAX_DIMS];
    aero_loc set_loc[AERO_TABLE_MAX_DIMS];
    aero_loc values_loc;
    int values_ok; /* the values were read (else their count is not checked) */
} table_refs;

struct lexer;

/* What every lexer of one model (the model's own, and one per DAVE-ML import)
 * shares while parsing. */
typedef struct parse_state {
    table_refs *refs;    /* parallel to m->tables */
    int *bp_bad;         /* parallel to m->bpsets: its values were refused */
    /* Every table name of the model with its number of arguments, found before
     * the statements are parsed, so that lookups may precede the table. */
    int ntab;
    char **tab_names;
    int *tab_ndims;
    expr_tables tabs;
    struct lexer **imports; /* per token of a daveml statement's first word: its text, or NULL */
} parse_state;

typedef struct lexer {
    aero_model *m;
    aero_diag *d;
    const char *s;
    int n, pos, line, line_start;
    tok *toks;
    int ntok;
    eqn_name *eqn_names; /* parallel to m->eqns while parsing */
    aero_loc model_loc;  /* of the model statement, once seen */
    /* Text translated from another file: diagnostics name that file, the line
     * from line_map (per text line, 1-based; 0 = a line made here, reported at
     * map_zero) and no column. */
    const char *file;
    const int *line_map;
    int nline_map;
    aero_loc map_zero;
    parse_state *P;
} lexer;

static aero_loc loc_at(const lexer *L, int line, int col)
{
    if (L->line_map) {
        int k = line - 1, fl = k >= 0 && k < L->nline_map ? L->line_map[k] : 0;
        return fl > 0 ? (aero_loc){L->file, fl, 0} : L->map_zero;
    }
    return (aero_loc){L->file ? L->file : L->m->file, line, col};
}

static aero_loc tok_loc(const lexer *L, const tok *t) { return loc_at(L, t->line, t->col); }

static int is_punct(const lexer *L, const tok *t, const char *p)
{
    return t->kind == T_PUNCT && t->len == (int)strlen(p) && memcmp(L->s + t->off, p, strlen(p)) == 0;
}

static int is_word(const lexer *L, const tok *t, const char *w)
{
    return t->kind == T_NAME && t->len == (int)strlen(w) && memcmp(L->s + t->off, w, strlen(w)) == 0;
}

static const char *const statement_words[] = {"model",  "states",      "inputs", "param",
                                              "let",    "output",      "point",  "breakpoints",
                                              "table",  "daveml",      NULL};

static int is_statement_word(const lexer *L, const tok *t)
{
    for (const char *const *w = statement_words; *w; w++)
        if (is_word(L, t, *w))
            return 1;
    return 0;
}

/* A statement continues on the next line after one of these. */
static int continues(const lexer *L, const tok *t)
{
    return t->kind == T_PUNCT && t->len == 1 && strchr("+-*/^,=", L->s[t->off]);
}

static void scan_string(lexer *L, tok *t)
{
    int i = L->pos + 1;
    while (i < L->n && L->s[i] != '"' && L->s[i] != '\n')
        i++;
    if (i < L->n && L->s[i] == '"') {
        t->text = fe_strndup(L->s + L->pos + 1, (size_t)(i - L->pos - 1));
        i++;
    } else {
        t->error = "missing closing '\"'";
        t->text = fe_strndup(L->s + L->pos + 1, (size_t)(i - L->pos - 1));
    }
    t->len = i - L->pos;
}

/* [unit]: free text up to ']', whitespace (line breaks included) collapsed to
 * single spaces. A character that cannot be in a unit means the ']' was
 * forgotten: the unit then ends with its line, so the next line still parses. */
static void scan_unit(lexer *L, tok *t)
{
    int i = L->pos + 1, line = L->line, line_start = L->line_start;
    while (i < L->n && L->s[i] != ']' && !strchr("[{}=#\",", L->s[i])) { /* NUL stops too */
        if (L->s[i] == '\n') {
            line++;
            line_start = i + 1;
        }
        i++;
    }
    int end = i; /* the contents are s[pos+1 .. end) */
    if (i < L->n && L->s[i] == ']') {
        i++;
        L->line = line;
        L->line_start = line_start;
    } else {
        t->error = "missing ']' for this '['";
        for (end = L->pos + 1; end < L->n && L->s[end] != '\n';)
            end++;
        i = end;
    }
    char *text = fe_alloc((size_t)(end - L->pos));
    int len = 0;
    for (int k = L->pos + 1; k < end; k++) {
        if (!isspace((unsigned char)L->s[k]))
            text[len++] = L->s[k];
        else if (len > 0 && text[len - 1] != ' ')
            text[len++] = ' ';
    }
    while (len > 0 && text[len - 1] == ' ')
        len--;
    text[len] = '\0';
    t->text = text;
    t->len = i - L->pos;
}

static tok scan(lexer *L)
{
    const char *s = L->s;
    unsigned char c = (unsigned char)s[L->pos];
    tok t = {T_BAD, L->pos, 1, L->line, L->pos - L->line_start + 1, NULL, NULL};
    int i = L->pos;
    if (isalpha(c) || c == '_') {
        while (i < L->n && (isalnum((unsigned char)s[i]) || s[i] == '_'))
            i++;
        t.kind = T_NAME;
        t.len = i - L->pos;
    } else if (isdigit(c) || (c == '.' && i + 1 < L->n && isdigit((unsigned char)s[i + 1]))) {
        /* Loosely: the expression checker says what is wrong with a number. */
        while (i < L->n && (isalnum((unsigned char)s[i]) || s[i] == '_' || s[i] == '.' ||
                            ((s[i] == '+' || s[i] == '-') && (s[i - 1] == 'e' || s[i - 1] == 'E') &&
                             i + 1 < L->n && isdigit((unsigned char)s[i + 1]))))
            i++;
        t.kind = T_NUM;
        t.len = i - L->pos;
    } else if (c == '"') {
        t.kind = T_STRING;
        scan_string(L, &t);
    } else if (c == '[') {
        t.kind = T_UNIT;
        scan_unit(L, &t);
    } else if (c == '<' || c == '>') {
        t.kind = T_PUNCT;
        t.len = i + 1 < L->n && s[i + 1] == '=' ? 2 : 1;
    } else if (strchr("(){},=+-*/^", c) && c != '\0') {
        t.kind = T_PUNCT;
    } else {
        if (c == '\0')
            t.error = "NUL byte in the model file";
        while (L->pos + t.len < L->n && ((unsigned char)s[L->pos + t.len] & 0xC0) == 0x80)
            t.len++; /* a whole UTF-8 sequence */
    }
    L->pos += t.len;
    return t;
}

static void push_tok(lexer *L, tok t) { FE_PUSH(L->toks, L->ntok, t); }

/* End the statement whose last token is toks[at - 1]: an end token, placed
 * just after that token, is inserted at index at. */
static void end_statement(lexer *L, int at)
{
    const tok *last = &L->toks[at - 1];
    tok end = {T_END, last->off + last->len, 0, last->line, last->col + last->len, NULL, NULL};
    push_tok(L, end);
    memmove(&L->toks[at + 1], &L->toks[at], (size_t)(L->ntok - 1 - at) * sizeof *L->toks);
    L->toks[at] = end;
}

/* toks[k...] is "der ( NAME ) =": the start of an equation. */
static int is_equation_start(const lexer *L, int k)
{
    const tok *t = &L->toks[k];
    return k + 5 == L->ntok && is_word(L, &t[0], "der") && is_punct(L, &t[1], "(") &&
           t[2].kind == T_NAME && is_punct(L, &t[3], ")") && is_punct(L, &t[4], "=");
}

/* toks[k...] is "trim NAME {": the start of a trim problem. 'trim' is no
 * reserved name, so only this spelling begins a statement on a continued line. */
static int is_trim_start(const lexer *L, int k)
{
    const tok *t = &L->toks[k];
    return k + 3 == L->ntok && is_word(L, &t[0], "trim") && t[1].kind == T_NAME &&
           is_punct(L, &t[2], "{");
}

/* In a breakpoints, table or trim statement, a '[' right after '=' opens a list
 * (of numbers; of names in a trim) (anywhere else it opens a unit). */
static int opens_list(const lexer *L, int stmt_start)
{
    const tok *first = &L->toks[stmt_start];
    return L->ntok > stmt_start &&
           (is_word(L, first, "breakpoints") || is_word(L, first, "table") ||
            is_word(L, first, "trim")) &&
           is_punct(L, &L->toks[L->ntok - 1], "=");
}

static void tokenize(lexer *L)
{
    /* line_first: index of the first token of a continued line, else -1. */
    int depth = 0, in_statement = 0, continued_line = 0, line_first = -1;
    int stmt_start = 0, in_list = 0;
    while (L->pos < L->n) {
        char c = L->s[L->pos];
        if (c == '\n') {
            const tok *last = in_statement ? &L->toks[L->ntok - 1] : NULL;
            if (last && depth == 0 && !continues(L, last)) {
                end_statement(L, L->ntok);
                in_statement = 0;
                in_list = 0;
            }
            continued_line = in_statement;
            line_first = -1;
            L->pos++;
            L->line++;
            L->line_start = L->pos;
        } else if (c != '\0' && isspace((unsigned char)c)) {
            L->pos++;
        } else if (c == '#') {
            while (L->pos < L->n && L->s[L->pos] != '\n')
                L->pos++;
        } else {
            tok t;
            if ((c == '[' && in_statement && !in_list && opens_list(L, stmt_start)) ||
                (c == ']' && in_list)) {
                t = (tok){T_PUNCT, L->pos, 1, L->line, L->pos - L->line_start + 1, NULL, NULL};
                L->pos++;
                in_list = c == '[';
            } else {
                t = scan(L);
            }
            if (continued_line)
                line_first = L->ntok;
            continued_line = 0;
            if (t.kind == T_PUNCT && strchr("({[", L->s[t.off]))
                depth++;
            else if (t.kind == T_PUNCT && strchr(")}]", L->s[t.off]) && depth > 0)
                depth--;
            if (!in_statement)
                stmt_start = L->ntok;
            push_tok(L, t);
            in_statement = 1;
            /* Statement keywords and "der(x) =" cannot be part of an
             * expression: a line that starts with one begins a new statement,
             * even if an unclosed '(' said otherwise (that error is then
             * reported with the statement before). */
            int trim_start = line_first >= 0 && is_trim_start(L, line_first);
            if (line_first >= 0 && (is_statement_word(L, &L->toks[line_first]) ||
                                    is_equation_start(L, line_first) || trim_start)) {
                end_statement(L, line_first);
                depth = trim_start; /* its '{' is open */
                in_list = 0;
                stmt_start = line_first + 1;
                line_first = -1;
            }
        }
    }
    if (in_statement)
        end_statement(L, L->ntok);
}

/* ---- statements ------------------------------------------------------------ */

static void error_at(lexer *L, const tok *t, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void error_at(lexer *L, const tok *t, const char *fmt, ...)
{
    char msg[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    aero_error(L->d, tok_loc(L, t), "%s", msg);
}

/* "'text'" or "end of statement", for messages. */
static const char *describe(const lexer *L, const tok *t, char *buf, size_t size)
{
    unsigned char c = (unsigned char)L->s[t->off];
    if (t->kind == T_END)
        return "end of statement";
    if (t->kind == T_BAD && (c < 0x20 || c == 0x7f))
        snprintf(buf, size, "byte 0x%02x", c);
    else
        snprintf(buf, size, "'%.*s'", t->len > 40 ? 40 : t->len, L->s + t->off);
    return buf;
}

static void expected(lexer *L, const tok *t, const char *what)
{
    char buf[64];
    error_at(L, t, "expected %s, found %s", what, describe(L, t, buf, sizeof buf));
}

/* A name being declared; NULL (reported) if t is not one. */
static char *declared_name(lexer *L, const tok *t, const char *what)
{
    if (t->kind != T_NAME) {
        expected(L, t, what);
        return NULL;
    }
    if (L->s[t->off] == '_') {
        error_at(L, t, "'%.*s' is not a valid name: names start with a letter", t->len, L->s + t->off);
        return NULL;
    }
    return fe_strndup(L->s + t->off, (size_t)t->len);
}

/* The expression text of tokens [first, last], comments removed, lines joined
 * with '\n', with the tables that map offsets back to the file. */
static void build_src(lexer *L, aero_expr_src *src, const tok *first, const tok *last)
{
    int start = first->off, end = last->off + last->len, lines = 1;
    for (int i = start; i < end; i++)
        lines += L->s[i] == '\n';
    char *buf = fe_alloc((size_t)(end - start) + 1);
    src->line_starts = fe_alloc((size_t)lines * sizeof(int));
    src->line_cols = fe_alloc((size_t)lines * sizeof(int));
    src->loc = tok_loc(L, first);
    src->line_cols[0] = first->col;
    int len = 0, k = 0;
    for (int i = start; i < end; i++) {
        char c = L->s[i];
        if (c == '#') {
            while (i < end && L->s[i] != '\n')
                i++;
            if (i == end)
                break;
            c = '\n';
        }
        if (c == '\n') {
            while (len > src->line_starts[k] && strchr(" \t\r", buf[len - 1]))
                len--;
            buf[len++] = '\n';
            int j = i + 1;
            while (j < end && strchr(" \t\r", L->s[j]) && L->s[j] != '\0')
                j++;
            k++;
            src->line_starts[k] = len;
            src->line_cols[k] = j - i;
            i = j - 1;
            continue;
        }
        buf[len++] = c == '\0' ? ' ' : c;
    }
    buf[len] = '\0';
    src->text = buf;
    src->nlines = k + 1;
    if (L->line_map)
        for (int j = 0; j < src->nlines; j++) {
            aero_loc at = loc_at(L, first->line + j, 0);
            src->line_cols[j] = -at.line;
        }
}

/* Index of the first token after the expression starting at i: it ends at the
 * end of the statement or a unit outside parentheses, and in a point also at
 * ',' or '}' outside parentheses. */
static int expression_end(const lexer *L, const tok *t, int i, int in_point)
{
    int depth = 0;
    for (; t[i].kind != T_END; i++) {
        if (depth == 0 && (t[i].kind == T_UNIT || (in_point && (is_punct(L, &t[i], ",") ||
                                                                 is_punct(L, &t[i], "}")))))
            break;
        if (is_punct(L, &t[i], "(") || is_punct(L, &t[i], "{"))
            depth++;
        else if ((is_punct(L, &t[i], ")") || is_punct(L, &t[i], "}")) && depth > 0)
            depth--;
    }
    return i;
}

/* Parses the expression at t[*i] into src (its syntax is checked now, so that
 * every syntax error is reported by this pass); 0 if there is none. */
static int expression(lexer *L, const tok *t, int *i, int in_point, aero_expr_src *src)
{
    int end = expression_end(L, t, *i, in_point);
    if (end == *i) {
        expected(L, &t[*i], "an expression");
        return 0;
    }
    build_src(L, src, &t[*i], &t[end - 1]);
    expr_check_tables(src, L->d, NULL, &L->P->tabs);
    *i = end;
    return 1;
}

static char *optional_unit(const tok *t, int *i)
{
    if (t[*i].kind != T_UNIT)
        return fe_strndup("", 0);
    const char *unit = t[(*i)++].text;
    return fe_strndup(unit, strlen(unit));
}

static void expect_end(lexer *L, const tok *t, const char *after)
{
    if (t->kind != T_END) {
        char buf[64];
        error_at(L, t, "unexpected %s after %s", describe(L, t, buf, sizeof buf), after);
    }
}

static void parse_model(lexer *L, const tok *t, int first_statement)
{
    aero_model *m = L->m;
    if (m->name) {
        error_at(L, t, "duplicate 'model' statement");
        aero_note(L->d, L->model_loc, "the first 'model' statement is here");
        return;
    }
    if (!first_statement)
        error_at(L, t, "'model' must be the first statement");
    L->model_loc = tok_loc(L, t);
    char *name = declared_name(L, &t[1], "the model name");
    if (!name)
        return;
    m->name = name;
    if (t[2].kind != T_STRING) {
        expected(L, &t[2], "a quoted description after the model name");
        return;
    }
    m->description = fe_strndup(t[2].text, strlen(t[2].text));
    expect_end(L, &t[3], "the description");
}

static void parse_vars(lexer *L, const tok *t, aero_var **list, int *count)
{
    int i = 1;
    if (t[i].kind == T_END) {
        expected(L, &t[i], "a name");
        return;
    }
    while (t[i].kind != T_END) {
        char *name = declared_name(L, &t[i], "a name");
        if (!name)
            return;
        aero_var v = {name, NULL, tok_loc(L, &t[i]), 0, -1};
        i++;
        v.unit = optional_unit(t, &i);
        FE_PUSH(*list, *count, v);
    }
}

static void parse_param(lexer *L, const tok *t)
{
    aero_model *m = L->m;
    int i = 1;
    char *name = declared_name(L, &t[i], "a parameter name");
    if (!name)
        return;
    aero_var v = {name, NULL, tok_loc(L, &t[i]), 0, -1};
    aero_expr_src src = {0};
    i++;
    if (!is_punct(L, &t[i], "=")) {
        expected(L, &t[i], "'=' and the default value");
        free(name);
        return;
    }
    i++;
    if (!expression(L, t, &i, 0, &src)) {
        free(name);
        return;
    }
    v.unit = optional_unit(t, &i);
    expect_end(L, &t[i], "the unit");
    int np = m->np;
    FE_PUSH(m->params, m->np, v);
    FE_PUSH(m->param_src, np, src);
}

/* let NAME = EXPR [unit], output NAME = EXPR [unit], output NAME.
 * 'output NAME' exports an existing name: it is kept as a definition whose
 * text is the name itself and with is_output == 2, which symbols.c resolves
 * (to that definition, or to a new one for a state or input). */
static void parse_def(lexer *L, const tok *t, int is_output)
{
    aero_model *m = L->m;
    int i = 1;
    char *name = declared_name(L, &t[i], is_output ? "an output name" : "a definition name");
    if (!name)
        return;
    aero_def def = {{name, NULL, tok_loc(L, &t[i]), 0, -1}, {0}, -1, is_output};
    i++;
    if (is_output && t[i].kind == T_END) {
        build_src(L, &def.src, &t[1], &t[1]);
        def.var.unit = fe_strndup("", 0);
        def.is_output = 2;
        FE_PUSH(m->defs, m->ndef, def);
        return;
    }
    if (is_output && t[i].kind == T_UNIT) {
        error_at(L, &t[i], "'output %s' exports an existing name; its unit is given where it is defined",
                 name);
        free(name);
        return;
    }
    if (!is_punct(L, &t[i], "=")) {
        expected(L, &t[i], is_output ? "'=' or end of statement" : "'='");
        free(name);
        return;
    }
    i++;
    if (!expression(L, t, &i, 0, &def.src)) {
        free(name);
        return;
    }
    def.var.unit = optional_unit(t, &i);
    expect_end(L, &t[i], "the unit");
    FE_PUSH(m->defs, m->ndef, def);
}

static void parse_eqn(lexer *L, const tok *t)
{
    aero_model *m = L->m;
    if (!is_punct(L, &t[1], "(")) {
        expected(L, &t[1], "'(' after 'der'");
        return;
    }
    if (t[2].kind != T_NAME) {
        expected(L, &t[2], "a state name");
        return;
    }
    if (!is_punct(L, &t[3], ")")) {
        expected(L, &t[3], "')'");
        return;
    }
    if (!is_punct(L, &t[4], "=")) {
        expected(L, &t[4], "'='");
        return;
    }
    aero_eqn eqn = {-1, tok_loc(L, &t[0]), {0}, -1};
    int i = 5;
    if (!expression(L, t, &i, 0, &eqn.src))
        return;
    if (t[i].kind == T_UNIT)
        error_at(L, &t[i], "an equation takes no unit (the state's unit is given with the state)");
    else
        expect_end(L, &t[i], "the equation");
    eqn_name name = {fe_strndup(L->s + t[2].off, (size_t)t[2].len), tok_loc(L, &t[2])};
    int n = m->neqn;
    FE_PUSH(m->eqns, m->neqn, eqn);
    FE_PUSH(L->eqn_names, n, name);
}

static void free_point(aero_point *pt)
{
    for (int k = 0; k < pt->n; k++) {
        free(pt->entries[k].name);
        fe_src_free(&pt->entries[k].src);
    }
    free(pt->entries);
    free(pt->name);
}

/* point NAME { a = expr, b = expr }   (a trailing comma is allowed) */
static void parse_point(lexer *L, const tok *t)
{
    aero_model *m = L->m;
    char *name = declared_name(L, &t[1], "a point name");
    if (!name)
        return;
    aero_point pt = {name, tok_loc(L, &t[1]), 0, NULL};
    const tok *open = &t[2];
    int i = 3;
    if (!is_punct(L, open, "{")) {
        expected(L, open, "'{' after the point name");
        free_point(&pt);
        return;
    }
    while (!is_punct(L, &t[i], "}")) {
        if (t[i].kind == T_END) {
            error_at(L, open, "missing '}' for this '{'");
            break;
        }
        char *entry_name = declared_name(L, &t[i], "a state, input or parameter name");
        if (!entry_name)
            break;
        aero_point_entry e = {entry_name, tok_loc(L, &t[i]), {0}, {AERO_ROLE_STATE, -1}, 0};
        i++;
        if (!is_punct(L, &t[i], "=")) {
            expected(L, &t[i], "'='");
            free(entry_name);
            break;
        }
        i++;
        if (!expression(L, t, &i, 1, &e.src)) {
            free(entry_name);
            break;
        }
        FE_PUSH(pt.entries, pt.n, e);
        if (is_punct(L, &t[i], ","))
            i++;
        else if (!is_punct(L, &t[i], "}")) {
            if (t[i].kind == T_END)
                error_at(L, open, "missing '}' for this '{'");
            else
                expected(L, &t[i], "',' or '}'");
            break;
        }
    }
    if (is_punct(L, &t[i], "}"))
        expect_end(L, &t[i + 1], "'}'");
    FE_PUSH(m->points, m->npoint, pt);
}

/* ---- trim problems -------------------------------------------------------------
 * trim NAME { kind = K, free = [a, b(lo, hi), c(lo,)], zero = [der(s), y], NAME = expr, ... }
 * kind, free and zero are keywords inside the braces; every other entry sets a
 * name to a constant expression (symbols.c decides what the name is). */

static void free_trim(aero_trim *tr)
{
    for (int k = 0; k < tr->nfree; k++) {
        free(tr->free[k].name);
        fe_src_free(&tr->free[k].bound_src[0]);
        fe_src_free(&tr->free[k].bound_src[1]);
    }
    for (int k = 0; k < tr->nentry; k++) {
        free(tr->entries[k].name);
        fe_src_free(&tr->entries[k].src);
    }
    free(tr->free);
    free(tr->entries);
    free(tr->name);
}

/* Index of the first token after the expression starting at i inside a list
 * item: it ends at ',', ')', ']' or '}' outside its own parentheses. */
static int bound_end(const lexer *L, const tok *t, int i)
{
    int depth = 0;
    for (; t[i].kind != T_END && t[i].kind != T_UNIT; i++) {
        if (depth == 0 && (is_punct(L, &t[i], ",") || is_punct(L, &t[i], ")") ||
                           is_punct(L, &t[i], "]") || is_punct(L, &t[i], "}")))
            break;
        if (is_punct(L, &t[i], "("))
            depth++;
        else if (is_punct(L, &t[i], ")"))
            depth--;
    }
    return i;
}

/* A bound of a free variable at t[*i], which may be empty (no bound). 0 after an error. */
static int trim_bound(lexer *L, const tok *t, int *i, int *given, aero_expr_src *src)
{
    int end = bound_end(L, t, *i);
    *given = end > *i;
    if (*given) {
        build_src(L, src, &t[*i], &t[end - 1]);
        if (expr_check_tables(src, L->d, NULL, &L->P->tabs) != 0)
            return 0;
    }
    *i = end;
    return 1;
}

/* [item, item, ...] at t[*i] for a trim's free or zero list; 0 after an error. */
static int trim_list(lexer *L, const tok *t, int *i, aero_trim *tr, int is_free)
{
    int k = *i;
    if (!is_punct(L, &t[k], "[")) {
        expected(L, &t[k], is_free ? "'[' and the free variables" : "'[' and the equations");
        return 0;
    }
    const tok *open = &t[k++];
    while (!is_punct(L, &t[k], "]")) {
        if (t[k].kind == T_END) {
            error_at(L, open, "missing ']' for this '['");
            return 0;
        }
        if (is_free) {
            char *name = declared_name(L, &t[k], "the name of a state, input or parameter");
            if (!name)
                return 0;
            aero_trim_free fv;
            memset(&fv, 0, sizeof fv);
            fv.name = name;
            fv.loc = tok_loc(L, &t[k]);
            fv.target = (aero_symref){AERO_ROLE_STATE, -1};
            k++;
            if (is_punct(L, &t[k], "(")) {
                const tok *paren = &t[k++];
                int ok = trim_bound(L, t, &k, &fv.has_bound[0], &fv.bound_src[0]);
                if (ok && !is_punct(L, &t[k], ",")) {
                    expected(L, &t[k], "',' between the lower and upper bound");
                    ok = 0;
                }
                if (ok) {
                    k++;
                    ok = trim_bound(L, t, &k, &fv.has_bound[1], &fv.bound_src[1]);
                }
                if (ok && !is_punct(L, &t[k], ")")) {
                    if (t[k].kind == T_END)
                        error_at(L, paren, "missing ')' for this '('");
                    else
                        expected(L, &t[k], "')' after the upper bound");
                    ok = 0;
                }
                if (!ok) {
                    free(fv.name);
                    fe_src_free(&fv.bound_src[0]);
                    fe_src_free(&fv.bound_src[1]);
                    return 0;
                }
                k++;
            }
            FE_PUSH(tr->free, tr->nfree, fv);
        } else {
            aero_trim_entry e;
            memset(&e, 0, sizeof e);
            e.in_zero = 1;
            e.what = AERO_TRIM_TARGET;
            e.target = (aero_symref){AERO_ROLE_STATE, -1};
            if (is_word(L, &t[k], "der")) {
                if (!is_punct(L, &t[k + 1], "(") || t[k + 2].kind != T_NAME ||
                    !is_punct(L, &t[k + 3], ")")) {
                    error_at(L, &t[k], "expected der(STATE)");
                    return 0;
                }
                e.is_der = 1;
                e.name = fe_strndup(L->s + t[k + 2].off, (size_t)t[k + 2].len);
                e.loc = tok_loc(L, &t[k + 2]);
                k += 4;
            } else {
                if (t[k].kind != T_NAME) {
                    expected(L, &t[k], "der(STATE) or the name of an output");
                    return 0;
                }
                e.name = fe_strndup(L->s + t[k].off, (size_t)t[k].len);
                e.loc = tok_loc(L, &t[k]);
                k++;
            }
            FE_PUSH(tr->entries, tr->nentry, e);
        }
        if (is_punct(L, &t[k], ","))
            k++;
        else if (!is_punct(L, &t[k], "]")) {
            if (t[k].kind == T_END)
                error_at(L, open, "missing ']' for this '['");
            else
                expected(L, &t[k], "',' or ']'");
            return 0;
        }
    }
    *i = k + 1;
    return 1;
}

static const struct {
    const char *name;
    int kind;
} trim_kind_names[] = {{"general", AERO_TRIM_GENERAL}, {"level", AERO_TRIM_LEVEL},
                       {"climb", AERO_TRIM_LEVEL},     {"turn", AERO_TRIM_TURN},
                       {"pullup", AERO_TRIM_PULLUP}};

/* trim NAME { ... } (a trailing comma is allowed) */
static void parse_trim(lexer *L, const tok *t)
{
    aero_model *m = L->m;
    char *name = declared_name(L, &t[1], "a trim problem name");
    if (!name)
        return;
    aero_trim tr;
    memset(&tr, 0, sizeof tr);
    tr.name = name;
    tr.loc = tok_loc(L, &t[1]);
    const tok *open = &t[2];
    int i = 3, ok = 1;
    while (ok && !is_punct(L, &t[i], "}")) {
        if (t[i].kind == T_END) {
            error_at(L, open, "missing '}' for this '{'");
            ok = 0;
            break;
        }
        if (t[i].kind != T_NAME) {
            expected(L, &t[i], "kind, free, zero or the name of a variable or condition");
            ok = 0;
            break;
        }
        const tok *key = &t[i];
        if (!is_punct(L, &t[i + 1], "=")) {
            expected(L, &t[i + 1], "'='");
            ok = 0;
            break;
        }
        i += 2;
        if (is_word(L, key, "kind")) {
            if (tr.kind_loc.file) {
                error_at(L, key, "the kind of trim '%s' is already given", tr.name);
                ok = 0;
                break;
            }
            tr.kind = -1;
            for (size_t k = 0; k < sizeof trim_kind_names / sizeof trim_kind_names[0]; k++)
                if (is_word(L, &t[i], trim_kind_names[k].name))
                    tr.kind = trim_kind_names[k].kind;
            if (tr.kind < 0) {
                char buf[64];
                error_at(L, &t[i], "unknown trim kind %s (level, climb, turn, pullup or general)",
                         describe(L, &t[i], buf, sizeof buf));
                ok = 0;
                break;
            }
            tr.kind_loc = tok_loc(L, key);
            i++;
        } else if (is_word(L, key, "free") || is_word(L, key, "zero")) {
            int is_free = is_word(L, key, "free");
            if (is_free && tr.has_free) {
                error_at(L, key, "the free variables of trim '%s' are already given", tr.name);
                ok = 0;
                break;
            }
            if (is_free) {
                tr.has_free = 1;
                tr.free_loc = tok_loc(L, key);
            }
            ok = trim_list(L, t, &i, &tr, is_free);
        } else {
            aero_trim_entry e;
            memset(&e, 0, sizeof e);
            e.name = fe_strndup(L->s + key->off, (size_t)key->len);
            e.loc = tok_loc(L, key);
            e.what = AERO_TRIM_UNRESOLVED;
            e.target = (aero_symref){AERO_ROLE_STATE, -1};
            if (!expression(L, t, &i, 1, &e.src)) {
                free(e.name);
                ok = 0;
                break;
            }
            FE_PUSH(tr.entries, tr.nentry, e);
        }
        if (!ok)
            break;
        if (is_punct(L, &t[i], ","))
            i++;
        else if (!is_punct(L, &t[i], "}")) {
            if (t[i].kind == T_END)
                error_at(L, open, "missing '}' for this '{'");
            else
                expected(L, &t[i], "',' or '}'");
            ok = 0;
        }
    }
    if (ok)
        expect_end(L, &t[i + 1], "'}'");
    /* A broken trim is dropped: its error is reported, the rest would be noise. */
    if (!ok) {
        free_trim(&tr);
        return;
    }
    FE_PUSH(m->trims, m->ntrim, tr);
}

/* ---- tables ------------------------------------------------------------------
 * breakpoints NAME = [b0, b1, ...] [unit]
 * table NAME(SET [clamp|linear], ...) [linear|cubic] = [v0, v1, ...] | csv("file")
 * Lists hold numbers (with an optional sign) separated by commas. */

/* The number a list item or CSV field spells (n bytes); 0, or -1 with *why set. */
static int read_number(const char *s, size_t n, double *v, const char **why)
{
    char buf[80];
    *why = NULL;
    if (n == 0 || n >= sizeof buf) {
        *why = n ? "is not a number" : "is empty";
        return -1;
    }
    memcpy(buf, s, n);
    buf[n] = '\0';
    char *end;
    errno = 0;
    *v = strtod(buf, &end);
    if (end != buf + n || isspace((unsigned char)buf[0])) {
        *why = "is not a number";
        return -1;
    }
    if (isnan(*v) || isinf(*v) || (errno == ERANGE && fabs(*v) > 1)) {
        *why = "is not a finite number";
        return -1;
    }
    return 0;
}

static int is_nonfinite_word(const lexer *L, const tok *t)
{
    static const char *const words[] = {"nan", "NaN", "NAN", "inf", "Inf", "INF", "infinity",
                                        "Infinity", "INFINITY", NULL};
    for (const char *const *w = words; *w; w++)
        if (is_word(L, t, *w))
            return 1;
    return 0;
}

/* The list at t[*i] ('[' ... ']'): its numbers and where each was written.
 * Returns the count, or -1 after a reported error. */
static int parse_list(lexer *L, const tok *t, int *i, double **values, aero_loc **locs)
{
    int k = *i, n = 0;
    *values = NULL;
    if (locs)
        *locs = NULL;
    if (!is_punct(L, &t[k], "[")) {
        expected(L, &t[k], "'[' and a list of numbers");
        return -1;
    }
    const tok *open = &t[k++];
    for (;;) {
        if (is_punct(L, &t[k], "]") && n > 0) {
            k++;
            break;
        }
        const tok *at = &t[k];
        int negative = 0;
        if (is_punct(L, at, "-") || is_punct(L, at, "+")) {
            negative = is_punct(L, at, "-");
            k++;
        }
        if (t[k].kind == T_END) {
            error_at(L, open, "missing ']' for this '['");
            goto fail;
        }
        if (t[k].kind == T_NAME && is_nonfinite_word(L, &t[k])) {
            error_at(L, at, "'%.*s' is not a finite number: table values and breakpoints must be "
                     "finite", t[k].len, L->s + t[k].off);
            goto fail;
        }
        if (t[k].kind != T_NUM) {
            expected(L, &t[k], n == 0 && !negative && is_punct(L, &t[k], "]")
                                   ? "at least one number"
                                   : "a number");
            goto fail;
        }
        double v;
        const char *why;
        if (read_number(L->s + t[k].off, (size_t)t[k].len, &v, &why) < 0) {
            error_at(L, &t[k], "value '%.*s' %s", t[k].len, L->s + t[k].off, why);
            goto fail;
        }
        if (negative)
            v = -v;
        if (v == 0.0)
            v = 0.0;
        if ((n & (n - 1)) == 0) {
            *values = fe_grow(*values, ((size_t)n * 2 + 1) * sizeof **values);
            if (locs)
                *locs = fe_grow(*locs, ((size_t)n * 2 + 1) * sizeof **locs);
        }
        (*values)[n] = v;
        if (locs)
            (*locs)[n] = tok_loc(L, at);
        n++;
        k++;
        if (is_punct(L, &t[k], ","))
            k++;
        else if (!is_punct(L, &t[k], "]")) {
            if (t[k].kind == T_END)
                error_at(L, open, "missing ']' for this '['");
            else
                expected(L, &t[k], "',' or ']'");
            goto fail;
        }
    }
    *i = k;
    return n;
fail:
    free(*values);
    *values = NULL;
    if (locs) {
        free(*locs);
        *locs = NULL;
    }
    return -1;
}

static void sha256_hex(const char *data, size_t len, char out[65])
{
    struct sha256_ctx ctx;
    uint8_t digest[SHA256_DIGEST_SIZE];
    sha256_init(&ctx);
    sha256_update(&ctx, len, (const uint8_t *)data);
    sha256_digest(&ctx, SHA256_DIGEST_SIZE, digest);
    for (int i = 0; i < SHA256_DIGEST_SIZE; i++)
        snprintf(out + 2 * i, 3, "%02x", digest[i]);
}

/* A file read besides the model: recorded (once) with the hash of its content;
 * returns the stored path, which lives as long as the model. */
static const char *add_source(aero_model *m, const char *path, const char *data, size_t len)
{
    for (int k = 0; k < m->nsource; k++)
        if (strcmp(m->sources[k].path, path) == 0)
            return m->sources[k].path;
    aero_source src;
    memset(&src, 0, sizeof src);
    src.path = fe_strndup(path, strlen(path));
    sha256_hex(data ? data : "", data ? len : 0, src.sha256);
    FE_PUSH(m->sources, m->nsource, src);
    return src.path;
}

/* name relative to the directory of the model file (an absolute name as it is). */
static char *beside_model(const aero_model *m, const char *name)
{
    const char *slash = strrchr(m->file, '/');
    if (name[0] == '/' || !slash)
        return fe_strndup(name, strlen(name));
    size_t dir = (size_t)(slash - m->file) + 1, n = strlen(name);
    char *r = fe_alloc(dir + n + 1);
    memcpy(r, m->file, dir);
    memcpy(r + dir, name, n + 1);
    return r;
}

static int read_file(const char *path, char **text, size_t *len)
{
    FILE *f = fopen(path, "rb");
    *text = NULL;
    *len = 0;
    if (!f)
        return -1;
    size_t cap = 0, got;
    do {
        if (*len == cap)
            *text = fe_grow(*text, cap = cap ? 2 * cap : 65536);
        got = fread(*text + *len, 1, cap - *len, f);
        *len += got;
    } while (got > 0);
    int failed = ferror(f);
    int saved = errno;
    fclose(f);
    if (failed) {
        free(*text);
        *text = NULL;
        errno = saved;
        return -1;
    }
    return 0;
}

/* csv("file"): numbers separated by commas, blanks and line breaks; '#' starts a
 * comment. Errors name the CSV file, line and column. Returns the count or -1. */
static int read_csv(lexer *L, const tok *name_tok, const char *name, double **values)
{
    aero_model *m = L->m;
    char *path = beside_model(m, name), *text;
    size_t len;
    *values = NULL;
    if (read_file(path, &text, &len) < 0) {
        error_at(L, name_tok, "cannot read the CSV file '%s': %s", path, strerror(errno));
        free(path);
        return -1;
    }
    const char *file = add_source(m, path, text, len);
    free(path);
    int n = 0, line = 1, errors = 0, comma_pending = 1; /* a field may come next */
    size_t line_start = 0;
    for (size_t i = 0; i < len && errors < 10;) {
        char c = text[i];
        if (c == '\n') {
            line++;
            line_start = ++i;
            continue;
        }
        if (c == ' ' || c == '\t' || c == '\r') {
            i++;
            continue;
        }
        if (c == '#') {
            while (i < len && text[i] != '\n')
                i++;
            continue;
        }
        aero_loc at = {file, line, (int)(i - line_start) + 1};
        if (c == ',') {
            if (comma_pending) {
                aero_error(L->d, at, "empty value before this ','");
                errors++;
            }
            comma_pending = 1;
            i++;
            continue;
        }
        size_t j = i;
        while (j < len && !strchr(", \t\r\n#", text[j]) && text[j] != '\0')
            j++;
        if (j == i) { /* a NUL byte */
            aero_error(L->d, at, "NUL byte in the CSV file");
            errors++;
            i++;
            continue;
        }
        double v;
        const char *why;
        if (read_number(text + i, j - i, &v, &why) < 0) {
            aero_error(L->d, at, "value '%.*s' %s", (int)(j - i > 40 ? 40 : j - i), text + i, why);
            errors++;
        } else {
            if ((n & (n - 1)) == 0)
                *values = fe_grow(*values, ((size_t)n * 2 + 1) * sizeof **values);
            (*values)[n++] = v == 0.0 ? 0.0 : v;
        }
        comma_pending = 0;
        i = j;
    }
    free(text);
    if (!errors && n == 0) {
        aero_error(L->d, tok_loc(L, name_tok), "the CSV file '%s' holds no values", file);
        errors++;
    }
    if (errors) {
        free(*values);
        *values = NULL;
        return -1;
    }
    return n;
}

static void parse_breakpoints(lexer *L, const tok *t)
{
    aero_model *m = L->m;
    char *name = declared_name(L, &t[1], "a breakpoint set name");
    if (!name)
        return;
    if (!is_punct(L, &t[2], "=")) {
        expected(L, &t[2], "'=' and a list of breakpoints");
        free(name);
        return;
    }
    int i = 3;
    double *v;
    aero_loc *locs;
    int n = parse_list(L, t, &i, &v, &locs);
    if (n < 0) {
        /* Kept, marked bad: the tables that use it are not reported again. */
        aero_bpset lost = {name, fe_strndup("", 0), tok_loc(L, &t[1]), 0, NULL};
        int count = m->nbpset, bad = 1;
        FE_PUSH(m->bpsets, m->nbpset, lost);
        FE_PUSH(L->P->bp_bad, count, bad);
        return;
    }
    aero_bpset set = {name, optional_unit(t, &i), tok_loc(L, &t[1]), n, v};
    expect_end(L, &t[i], "the breakpoints");
    int bad = 0;
    if (n < 2) {
        aero_error(L->d, set.loc, "breakpoint set '%s' needs at least 2 breakpoints, has %d", name,
                   n);
        bad = 1;
    }
    for (int k = 1; k < n; k++)
        if (!(v[k] > v[k - 1])) {
            aero_error(L->d, locs[k], "breakpoints of '%s' must be strictly increasing: breakpoint "
                       "%d (%.17g) does not exceed breakpoint %d (%.17g)", name, k + 1, v[k], k,
                       v[k - 1]);
            bad = 1;
        }
    free(locs);
    int count = m->nbpset;
    FE_PUSH(m->bpsets, m->nbpset, set);
    FE_PUSH(L->P->bp_bad, count, bad);
}

static void parse_table(lexer *L, const tok *t)
{
    aero_model *m = L->m;
    char *name = declared_name(L, &t[1], "a table name");
    if (!name)
        return;
    aero_table tb;
    table_refs refs;
    memset(&tb, 0, sizeof tb);
    memset(&refs, 0, sizeof refs);
    tb.name = name;
    tb.loc = tok_loc(L, &t[1]);
    tb.tag = -1;
    int i = 2, ok = 1;
    if (!is_punct(L, &t[i], "(")) {
        expected(L, &t[i], "'(' and the table's breakpoint sets");
        ok = 0;
        goto out;
    }
    i++;
    for (;;) {
        if (t[i].kind != T_NAME) {
            expected(L, &t[i], "the name of a breakpoint set");
            ok = 0;
            goto out;
        }
        if (tb.ndims == AERO_TABLE_MAX_DIMS) {
            error_at(L, &t[i], "a table has at most %d dimensions (breakpoint sets)",
                     AERO_TABLE_MAX_DIMS);
            ok = 0;
            goto out;
        }
        int d = tb.ndims++;
        refs.set[d] = fe_strndup(L->s + t[i].off, (size_t)t[i].len);
        refs.set_loc[d] = tok_loc(L, &t[i]);
        tb.extrap[d] = AERO_EXTRAP_CLAMP;
        i++;
        if (is_word(L, &t[i], "clamp") || is_word(L, &t[i], "linear")) {
            tb.extrap[d] = is_word(L, &t[i], "linear") ? AERO_EXTRAP_LINEAR : AERO_EXTRAP_CLAMP;
            i++;
        } else if (t[i].kind == T_NAME) {
            error_at(L, &t[i], "unknown extrapolation '%.*s' (clamp or linear)", t[i].len,
                     L->s + t[i].off);
            ok = 0;
            goto out;
        }
        if (is_punct(L, &t[i], ")")) {
            i++;
            break;
        }
        if (!is_punct(L, &t[i], ",")) {
            expected(L, &t[i], "',' or ')'");
            ok = 0;
            goto out;
        }
        i++;
    }
    tb.interp = AERO_INTERP_LINEAR;
    if (is_word(L, &t[i], "linear") || is_word(L, &t[i], "cubic")) {
        tb.interp = is_word(L, &t[i], "cubic") ? AERO_INTERP_CUBIC : AERO_INTERP_LINEAR;
        i++;
    } else if (t[i].kind == T_NAME) {
        error_at(L, &t[i], "unknown interpolation '%.*s' (linear or cubic)", t[i].len,
                 L->s + t[i].off);
        ok = 0;
        goto out;
    }
    if (!is_punct(L, &t[i], "=")) {
        expected(L, &t[i], "'=' and the table's values");
        ok = 0;
        goto out;
    }
    i++;
    refs.values_loc = tok_loc(L, &t[i]);
    if (is_word(L, &t[i], "csv")) {
        if (!is_punct(L, &t[i + 1], "(") || t[i + 2].kind != T_STRING ||
            !is_punct(L, &t[i + 3], ")")) {
            error_at(L, &t[i], "expected csv(\"file\")");
            goto out;
        }
        tb.nvalues = read_csv(L, &t[i + 2], t[i + 2].text, &tb.values);
        i += 4;
    } else {
        tb.nvalues = parse_list(L, t, &i, &tb.values, NULL);
        if (tb.nvalues < 0)
            goto out;
    }
    refs.values_ok = tb.nvalues >= 0;
    if (tb.nvalues < 0)
        tb.nvalues = 0;
    if (t[i].kind == T_UNIT)
        error_at(L, &t[i], "a table takes no unit (the lookup's definition may have one)");
    else
        expect_end(L, &t[i], "the values");
out:
    if (!ok) {
        free(tb.name);
        for (int d = 0; d < tb.ndims; d++)
            free(refs.set[d]);
        return;
    }
    int count = m->ntable;
    FE_PUSH(m->tables, m->ntable, tb);
    FE_PUSH(L->P->refs, count, refs);
}

/* Breakpoint sets by name (their own namespace); table arguments; value counts. */
static void resolve_tables(lexer *L)
{
    aero_model *m = L->m;
    for (int k = 0; k < m->nbpset; k++)
        for (int j = 0; j < k; j++)
            if (strcmp(m->bpsets[j].name, m->bpsets[k].name) == 0) {
                aero_error(L->d, m->bpsets[k].loc, "breakpoint set '%s' is already defined",
                           m->bpsets[k].name);
                aero_note(L->d, m->bpsets[j].loc, "'%s' was first defined here", m->bpsets[k].name);
                break;
            }
    for (int k = 0; k < m->ntable; k++) {
        aero_table *tb = &m->tables[k];
        table_refs *r = &L->P->refs[k];
        int complete = r->values_ok;
        char sizes[400] = "";
        size_t used = 0;
        double need = 1;
        for (int d = 0; d < tb->ndims; d++) {
            tb->bp[d] = -1;
            for (int j = 0; j < m->nbpset && tb->bp[d] < 0; j++)
                if (strcmp(m->bpsets[j].name, r->set[d]) == 0)
                    tb->bp[d] = j;
            if (tb->bp[d] < 0) {
                aero_error(L->d, r->set_loc[d], "unknown breakpoint set '%s'", r->set[d]);
                complete = 0;
                continue;
            }
            if (L->P->bp_bad[tb->bp[d]]) {
                complete = 0;
                continue;
            }
            const aero_bpset *bs = &m->bpsets[tb->bp[d]];
            need *= bs->n;
            int w = snprintf(sizes + used, sizeof sizes - used, "%s%s %d", d ? " x " : "",
                             bs->name, bs->n);
            if (w > 0 && (size_t)w < sizeof sizes - used)
                used += (size_t)w;
        }
        if (complete && need != tb->nvalues)
            aero_error(L->d, r->values_loc, "table '%s' needs %.0f values (%s), got %d", tb->name,
                       need, sizes, tb->nvalues);
        for (int d = 0; d < tb->ndims; d++)
            free(r->set[d]);
    }
    free(L->P->refs);
    free(L->P->bp_bad);
}

/* ---- the table names, before the statements are parsed ------------------------ */

static void add_table_name(parse_state *P, const char *name, int len, int ndims)
{
    int n = P->ntab;
    FE_PUSH(P->tab_names, n, fe_strndup(name, (size_t)len));
    FE_PUSH(P->tab_ndims, P->ntab, ndims);
}

/* table NAME ( a, b, ... ): its name and number of arguments, as far as the
 * statement can be read (parse_table reports what is wrong with it). */
static void prescan_tables(lexer *L)
{
    for (int i = 0; i < L->ntok; i++) {
        int start = i;
        while (L->toks[i].kind != T_END)
            i++;
        const tok *t = &L->toks[start];
        if (!is_word(L, t, "table") || t[1].kind != T_NAME || !is_punct(L, &t[2], "("))
            continue;
        int args = 1, depth = 0;
        for (int k = 3; t[k].kind != T_END; k++) {
            if (is_punct(L, &t[k], "("))
                depth++;
            else if (is_punct(L, &t[k], ")") && depth-- == 0)
                break;
            else if (depth == 0 && is_punct(L, &t[k], ","))
                args++;
        }
        add_table_name(L->P, L->s + t[1].off, t[1].len, args);
    }
}

static void set_table_list(parse_state *P)
{
    P->tabs.n = P->ntab;
    P->tabs.names = (const char *const *)P->tab_names;
    P->tabs.ndims = P->tab_ndims;
    P->tabs.tags = NULL;
    P->tabs.any_call = 0;
}

/* ---- DAVE-ML imports ----------------------------------------------------------
 * daveml PREFIX = "file.dml" { varID = expression, ... }
 * The file is translated (daveml.c) when the model is first read, so that the
 * tables it defines are known to every expression; its text is parsed in place
 * of the statement, with diagnostics naming the .dml file. */

static void free_lexer_tokens(lexer *L)
{
    for (int i = 0; i < L->ntok; i++)
        free(L->toks[i].text);
    free(L->toks);
    L->toks = NULL;
    L->ntok = 0;
}

static lexer *prepare_import(lexer *L, const tok *t)
{
    aero_model *m = L->m;
    char *prefix = declared_name(L, &t[1], "the prefix of the DAVE-ML names");
    if (!prefix)
        return NULL;
    lexer *sub = NULL;
    char *path = NULL, *text = NULL;
    int nbind = 0, *lines = NULL, nlines = 0, broken = 0;
    char **names = NULL, **exprs = NULL;
    aero_expr_src *srcs = NULL;
    if (!is_punct(L, &t[2], "=") || t[3].kind != T_STRING) {
        expected(L, is_punct(L, &t[2], "=") ? &t[3] : &t[2],
                 is_punct(L, &t[2], "=") ? "the quoted name of a DAVE-ML file" : "'='");
        goto out;
    }
    int i = 4;
    aero_loc bind_loc = tok_loc(L, &t[0]);
    if (is_punct(L, &t[i], "{")) {
        const tok *open = &t[i++];
        bind_loc = tok_loc(L, open);
        expr_tables loose = L->P->tabs;
        loose.any_call = 1; /* the tables of other imports are not known yet */
        while (!is_punct(L, &t[i], "}")) {
            if (t[i].kind == T_END) {
                error_at(L, open, "missing '}' for this '{'");
                broken = 1;
                break;
            }
            if (t[i].kind != T_NAME || !is_punct(L, &t[i + 1], "=")) {
                expected(L, t[i].kind != T_NAME ? &t[i] : &t[i + 1],
                         t[i].kind != T_NAME ? "the varID of a DAVE-ML variable" : "'='");
                broken = 1;
                break;
            }
            char *name = fe_strndup(L->s + t[i].off, (size_t)t[i].len);
            i += 2;
            aero_expr_src src = {0};
            int end = expression_end(L, t, i, 1);
            if (end == i) {
                expected(L, &t[i], "an expression");
                free(name);
                broken = 1;
                break;
            }
            build_src(L, &src, &t[i], &t[end - 1]);
            if (expr_check_tables(&src, L->d, NULL, &loose) != 0)
                broken = 1;
            i = end;
            int n = nbind;
            FE_PUSH(names, n, name);
            n = nbind;
            FE_PUSH(exprs, n, src.text);
            src.text = NULL;
            FE_PUSH(srcs, nbind, src);
            if (is_punct(L, &t[i], ","))
                i++;
            else if (!is_punct(L, &t[i], "}")) {
                if (t[i].kind == T_END)
                    error_at(L, open, "missing '}' for this '{'");
                else
                    expected(L, &t[i], "',' or '}'");
                broken = 1;
                break;
            }
        }
        if (!broken)
            i++;
    }
    if (!broken)
        expect_end(L, &t[i], "the DAVE-ML statement");
    if (broken)
        goto out;
    path = beside_model(m, t[3].text);
    if (aero_daveml_translate(path, prefix, nbind, (const char *const *)names,
                              (const char *const *)exprs, &bind_loc, L->d, &text, &lines, &nlines,
                              NULL) != 0) {
        aero_note(L->d, tok_loc(L, &t[3]), "in the DAVE-ML file imported here");
        goto out;
    }
    {
        char *content;
        size_t len;
        if (read_file(path, &content, &len) < 0) {
            error_at(L, &t[3], "cannot read '%s': %s", path, strerror(errno));
            goto out;
        }
        const char *file = add_source(m, path, content, len);
        free(content);
        sub = fe_alloc(sizeof *sub);
        size_t tlen = strlen(text);
        *sub = (lexer){m, L->d, text, (int)tlen, 0, 1, 0, NULL, 0, NULL, {NULL, 0, 0},
                       file, lines, nlines, tok_loc(L, &t[0]), L->P};
        text = NULL;
        lines = NULL;
        tokenize(sub);
        prescan_tables(sub);
    }
out:
    for (int k = 0; k < nbind; k++) {
        free(names[k]);
        free(exprs[k]);
        fe_src_free(&srcs[k]);
    }
    free(names);
    free(exprs);
    free(srcs);
    free(prefix);
    free(path);
    free(text);
    free(lines);
    return sub;
}

static void free_import(lexer *sub)
{
    if (!sub)
        return;
    free_lexer_tokens(sub);
    free((char *)sub->s);
    free((int *)sub->line_map);
    free(sub);
}

static void prepare_imports(lexer *L)
{
    L->P->imports = fe_alloc(((size_t)L->ntok + 1) * sizeof *L->P->imports);
    for (int i = 0; i < L->ntok; i++) {
        int start = i, broken = 0;
        for (; L->toks[i].kind != T_END; i++)
            broken |= L->toks[i].error != NULL;
        if (!broken && is_word(L, &L->toks[start], "daveml"))
            L->P->imports[start] = prepare_import(L, &L->toks[start]);
    }
}

static void parse_nested_statement(lexer *L, const tok *t);

/* The imported text in place of its statement. */
static void parse_import(lexer *L, const tok *t)
{
    lexer *sub = L->P->imports[t - L->toks];
    if (!sub)
        return; /* reported */
    for (int i = 0; i < sub->ntok; i++) {
        int start = i, broken = 0;
        for (; sub->toks[i].kind != T_END; i++)
            if (sub->toks[i].error) {
                error_at(sub, &sub->toks[i], "%s", sub->toks[i].error);
                broken = 1;
            }
        if (!broken)
            parse_nested_statement(sub, &sub->toks[start]);
    }
}

static void parse_statement(lexer *L, const tok *t, int first_statement)
{
    char buf[64];
    if (is_word(L, t, "model"))
        parse_model(L, t, first_statement);
    else if (is_word(L, t, "states"))
        parse_vars(L, t, &L->m->states, &L->m->nx);
    else if (is_word(L, t, "inputs"))
        parse_vars(L, t, &L->m->inputs, &L->m->nu);
    else if (is_word(L, t, "param"))
        parse_param(L, t);
    else if (is_word(L, t, "let"))
        parse_def(L, t, 0);
    else if (is_word(L, t, "output"))
        parse_def(L, t, 1);
    else if (is_word(L, t, "der"))
        parse_eqn(L, t);
    else if (is_word(L, t, "point"))
        parse_point(L, t);
    else if (is_word(L, t, "breakpoints"))
        parse_breakpoints(L, t);
    else if (is_word(L, t, "table"))
        parse_table(L, t);
    else if (is_word(L, t, "daveml"))
        parse_import(L, t);
    else if (is_word(L, t, "trim") && t[1].kind == T_NAME && is_punct(L, &t[2], "{"))
        parse_trim(L, t);
    else
        /* (The list stays as tests/frontend pins it; breakpoints, table and daveml are
         * statements too.) */
        error_at(L, t, "expected a statement (model, states, inputs, param, let, output, der or "
                       "point), found %s", describe(L, t, buf, sizeof buf));
}

/* A statement of an imported (translated) file: definitions and tables only. */
static void parse_nested_statement(lexer *L, const tok *t)
{
    char buf[64];
    if (is_word(L, t, "let"))
        parse_def(L, t, 0);
    else if (is_word(L, t, "breakpoints"))
        parse_breakpoints(L, t);
    else if (is_word(L, t, "table"))
        parse_table(L, t);
    else
        error_at(L, t, "internal: the DAVE-ML translation holds %s, not a let, breakpoints or "
                       "table statement", describe(L, t, buf, sizeof buf));
}

static int find_var(const aero_var *list, int n, const char *name)
{
    for (int k = 0; k < n; k++)
        if (strcmp(list[k].name, name) == 0)
            return k;
    return -1;
}

/* Equations name their state; states may be declared after them, so the
 * names are looked up once the whole file is read. After a syntax error a
 * name may be unknown only because its declaration was lost: that is not
 * reported again. */
static void resolve_equations(lexer *L, int errors_before)
{
    aero_model *m = L->m;
    int kept = 0, lost_declarations = L->d->errors > errors_before;
    for (int k = 0; k < m->neqn; k++) {
        const char *name = L->eqn_names[k].name;
        int state = find_var(m->states, m->nx, name);
        const char *kind = NULL;
        if (find_var(m->inputs, m->nu, name) >= 0)
            kind = "an input";
        else if (find_var(m->params, m->np, name) >= 0)
            kind = "a parameter";
        for (int j = 0; j < m->ndef && !kind; j++)
            if (strcmp(m->defs[j].var.name, name) == 0 && m->defs[j].is_output != 2)
                kind = "a definition";
        for (int j = 0; j < m->ntable && !kind; j++)
            if (strcmp(m->tables[j].name, name) == 0)
                kind = "a table";
        if (state >= 0) {
            m->eqns[k].state = state;
            m->eqns[kept++] = m->eqns[k];
        } else {
            if (kind)
                aero_error(L->d, L->eqn_names[k].loc, "equation for '%s', which is %s, not a state",
                           name, kind);
            else if (!lost_declarations)
                aero_error(L->d, L->eqn_names[k].loc, "unknown symbol '%s'", name);
            fe_src_free(&m->eqns[k].src);
        }
        free(L->eqn_names[k].name);
    }
    m->neqn = kept;
    free(L->eqn_names);
}

aero_model *aero_parse_text(const char *file, const char *text, size_t len, aero_diag *d)
{
    if (len > (size_t)0x7fffffff) {
        aero_error(d, (aero_loc){file, 0, 0}, "model file too large");
        return NULL;
    }
    aero_model *m = fe_alloc(sizeof *m);
    m->file = fe_strndup(file, strlen(file));
    m->text = fe_strndup(text, len);
    m->text_len = len;
    int errors_before = d->errors;
    parse_state P;
    memset(&P, 0, sizeof P);
    lexer L = {m, d, m->text, (int)len, 0, 1, 0, NULL, 0, NULL, {NULL, 0, 0},
               m->file, NULL, 0, {NULL, 0, 0}, &P};
    tokenize(&L);
    /* Every table's name first (imports translated), so lookups may come before the table. */
    prescan_tables(&L);
    set_table_list(&P);
    prepare_imports(&L);
    set_table_list(&P);

    int first = 1;
    for (int i = 0; i < L.ntok; i++) {
        /* A statement with a broken token (an unclosed string or unit) is
         * not parsed: anything said about the rest would be noise. */
        int broken = 0, start = i;
        for (; L.toks[i].kind != T_END; i++)
            if (L.toks[i].error) {
                error_at(&L, &L.toks[i], "%s", L.toks[i].error);
                broken = 1;
            }
        if (!broken)
            parse_statement(&L, &L.toks[start], first);
        first = 0;
    }
    if (!m->name && !L.model_loc.file) {
        aero_loc at = L.ntok ? tok_loc(&L, &L.toks[0]) : loc_at(&L, 1, 1);
        aero_error(d, at, "missing 'model' statement (a model file starts with 'model NAME \"description\"')");
    }
    resolve_equations(&L, errors_before);
    resolve_tables(&L);
    for (int i = 0; i < L.ntok; i++)
        free_import(P.imports[i]);
    free(P.imports);
    for (int k = 0; k < P.ntab; k++)
        free(P.tab_names[k]);
    free(P.tab_names);
    free(P.tab_ndims);
    free_lexer_tokens(&L);
    return m;
}

aero_model *aero_parse_file(const char *path, aero_diag *d)
{
    aero_loc at = {path, 0, 0};
    FILE *f = fopen(path, "rb");
    if (!f) {
        aero_error(d, at, "cannot open: %s", strerror(errno));
        return NULL;
    }
    char *text = NULL;
    size_t len = 0, cap = 0, got;
    do {
        if (len == cap)
            text = fe_grow(text, cap = cap ? 2 * cap : 65536);
        got = fread(text + len, 1, cap - len, f);
        len += got;
    } while (got > 0);
    int failed = ferror(f);
    fclose(f);
    if (failed) {
        aero_error(d, at, "cannot read: %s", strerror(errno));
        free(text);
        return NULL;
    }
    aero_model *m = aero_parse_text(path, text, len, d);
    free(text);
    return m;
}

aero_loc aero_expr_loc(const aero_expr_src *src, int offset)
{
    aero_loc loc = src->loc;
    if (offset < 0)
        offset = 0;
    if (src->nlines <= 0 || !src->line_starts || !src->line_cols) {
        loc.col += offset;
        return loc;
    }
    int k = 0;
    while (k + 1 < src->nlines && src->line_starts[k + 1] <= offset)
        k++;
    if (src->line_cols[k] < 0) { /* a line of an imported file */
        loc.line = -src->line_cols[k];
        loc.col = 0;
        return loc;
    }
    loc.line += k;
    loc.col = src->line_cols[k] + (offset - src->line_starts[k]);
    return loc;
}

static void free_var(aero_var *v)
{
    free(v->name);
    free(v->unit);
}

void aero_model_free(aero_model *m)
{
    if (!m)
        return;
    for (int k = 0; k < m->nx; k++)
        free_var(&m->states[k]);
    for (int k = 0; m->xdots && k < m->nx; k++)
        free_var(&m->xdots[k]);
    for (int k = 0; k < m->nu; k++)
        free_var(&m->inputs[k]);
    for (int k = 0; k < m->np; k++) {
        free_var(&m->params[k]);
        if (m->param_src)
            fe_src_free(&m->param_src[k]);
    }
    for (int k = 0; k < m->ndef; k++) {
        free_var(&m->defs[k].var);
        fe_src_free(&m->defs[k].src);
    }
    for (int k = 0; k < m->neqn; k++)
        fe_src_free(&m->eqns[k].src);
    for (int k = 0; k < m->npoint; k++)
        free_point(&m->points[k]);
    for (int k = 0; k < m->ntrim; k++)
        free_trim(&m->trims[k]);
    free(m->trims);
    free(m->states);
    free(m->xdots);
    free(m->inputs);
    free(m->params);
    free(m->param_src);
    free(m->defs);
    free(m->eqns);
    free(m->points);
    for (int k = 0; k < m->nbpset; k++) {
        free(m->bpsets[k].name);
        free(m->bpsets[k].unit);
        free(m->bpsets[k].v);
    }
    for (int k = 0; k < m->ntable; k++) {
        free(m->tables[k].name);
        free(m->tables[k].values);
    }
    for (int k = 0; k < m->nsource; k++)
        free(m->sources[k].path);
    free(m->bpsets);
    free(m->tables);
    free(m->sources);
    free(m->outputs);
    free(m->roles);
    gx_free(m->gx);
    free(m->name);
    free(m->description);
    free(m->file);
    free(m->text);
    free(m);
}
