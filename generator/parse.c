/* parse.c - reads a model file into an aero_model: statements, names, units, expression text and locations. */
#include <ctype.h>
#include <errno.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include "expr.h"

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

typedef struct lexer {
    aero_model *m;
    aero_diag *d;
    const char *s;
    int n, pos, line, line_start;
    tok *toks;
    int ntok;
    eqn_name *eqn_names; /* parallel to m->eqns while parsing */
    aero_loc model_loc;  /* of the model statement, once seen */
} lexer;

static aero_loc loc_at(const lexer *L, int line, int col)
{
    return (aero_loc){L->m->file, line, col};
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

static const char *const statement_words[] = {"model", "states", "inputs", "param",
                                              "let",   "output", "point",  NULL};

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

static void tokenize(lexer *L)
{
    /* line_first: index of the first token of a continued line, else -1. */
    int depth = 0, in_statement = 0, continued_line = 0, line_first = -1;
    while (L->pos < L->n) {
        char c = L->s[L->pos];
        if (c == '\n') {
            const tok *last = in_statement ? &L->toks[L->ntok - 1] : NULL;
            if (last && depth == 0 && !continues(L, last)) {
                end_statement(L, L->ntok);
                in_statement = 0;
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
            tok t = scan(L);
            if (continued_line)
                line_first = L->ntok;
            continued_line = 0;
            if (t.kind == T_PUNCT && strchr("({", L->s[t.off]))
                depth++;
            else if (t.kind == T_PUNCT && strchr(")}", L->s[t.off]) && depth > 0)
                depth--;
            push_tok(L, t);
            in_statement = 1;
            /* Statement keywords and "der(x) =" cannot be part of an
             * expression: a line that starts with one begins a new statement,
             * even if an unclosed '(' said otherwise (that error is then
             * reported with the statement before). */
            if (line_first >= 0 && (is_statement_word(L, &L->toks[line_first]) ||
                                    is_equation_start(L, line_first))) {
                end_statement(L, line_first);
                depth = 0;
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
    expr_check(src, L->d, NULL);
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
    else
        error_at(L, t, "expected a statement (model, states, inputs, param, let, output, der or "
                       "point), found %s", describe(L, t, buf, sizeof buf));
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
    lexer L = {m, d, m->text, (int)len, 0, 1, 0, NULL, 0, NULL, {NULL, 0, 0}};
    tokenize(&L);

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
    for (int i = 0; i < L.ntok; i++)
        free(L.toks[i].text);
    free(L.toks);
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
    free(m->states);
    free(m->xdots);
    free(m->inputs);
    free(m->params);
    free(m->param_src);
    free(m->defs);
    free(m->eqns);
    free(m->points);
    free(m->outputs);
    free(m->roles);
    gx_free(m->gx);
    free(m->name);
    free(m->description);
    free(m->file);
    free(m->text);
    free(m);
}
