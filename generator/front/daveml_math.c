/* daveml_math.c - MathML (apply, ci, cn, piecewise and conditions) as model-language expression text. */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "front/daveml_internal.h"

/* ---- expressions ------------------------------------------------------------------------------------ */
static const ex EX_FAIL = {NULL, 0};

static ex mk(const char *s, int prec)
{
    ex e = {s, prec};
    return e;
}

static const char *wrap(translator *t, ex e, int min_prec)
{
    return e.prec >= min_prec ? e.s : kprintf(t, "(%s)", e.s);
}

/* The right operand of a binary operator: a sign right after the operator is parenthesised too. */
static const char *right_operand(translator *t, ex e, int min_prec)
{
    return e.prec >= min_prec && e.s[0] != '-' ? e.s : kprintf(t, "(%s)", e.s);
}

ex number_ex(translator *t, double v)
{
    char num[40];
    aero_number_text(v, num);
    return mk(kstrdup(t, num), v < 0 ? P_NEG : P_ATOM);
}

/* Text that is cheap to repeat: a name or a number. */
static int is_simple(const char *s)
{
    if (strlen(s) > 48)
        return 0;
    for (const char *p = s; *p; p++)
        if (!(isalnum((unsigned char)*p) || *p == '_' || *p == '.' || (p == s && *p == '-')))
            return 0;
    return 1;
}

/* Text needed more than once (a branch of an expanded condition): a name or number is repeated, anything
 * else becomes a helper definition PREFIX_varID_partN so the text does not grow exponentially. */
static const char *reusable(translator *t, const char *s)
{
    if (is_simple(s))
        return s;
    const char *name;
    do
        name = kprintf(t, "%s_part%d", t->cur_ident, ++t->naux);
    while (name_taken(t, name) >= 0);
    GROW(t->names, t->nname, t->nname_cap);
    t->name_lines = xgrow(t->name_lines, (size_t)t->nname_cap * sizeof *t->name_lines);
    t->names[t->nname] = name;
    t->name_lines[t->nname] = t->cur_line;
    t->nname++;
    emit_line(t, t->cur_line, kprintf(t, "let %s = %s", name, s));
    return name;
}

static const char *cond_if(translator *t, xmlNode *c, const char *yes, const char *no);

/* The operands of an <apply>: every element after the operator except qualifiers. */
typedef struct operands {
    int n;
    xmlNode *a[64];
    xmlNode *degree, *logbase;
} operands;

static int get_operands(translator *t, xmlNode *op, operands *o)
{
    memset(o, 0, sizeof *o);
    for (xmlNode *c = next_el(op); c; c = next_el(c)) {
        if (is_el(c, "degree")) {
            o->degree = c;
        } else if (is_el(c, "logbase")) {
            o->logbase = c;
        } else if (o->n == 64) {
            dml_err(t, c, "<apply> with more than 64 operands is not supported");
            return -1;
        } else {
            o->a[o->n++] = c;
        }
    }
    return 0;
}

static int want_args(translator *t, xmlNode *op, const operands *o, int lo, int hi)
{
    if (o->n < lo || (hi >= 0 && o->n > hi)) {
        if (lo == hi)
            dml_err(t, op, "<%s> takes %d operand%s, not %d", el_name(op), lo, lo == 1 ? "" : "s", o->n);
        else if (hi < 0)
            dml_err(t, op, "<%s> takes at least %d operand%s, not %d", el_name(op), lo,
                    lo == 1 ? "" : "s", o->n);
        else
            dml_err(t, op, "<%s> takes %d to %d operands, not %d", el_name(op), lo, hi, o->n);
        return -1;
    }
    return 0;
}

/* The only child element of a qualifier such as <degree> or <logbase>. */
static ex qualifier(translator *t, xmlNode *q)
{
    xmlNode *c = first_el(q->children);
    if (!c || next_el(c)) {
        dml_err(t, q, "<%s> must hold exactly one expression", el_name(q));
        return EX_FAIL;
    }
    return translate(t, c);
}

static ex call1(translator *t, const char *fn, ex a)
{
    return a.s ? mk(kprintf(t, "%s(%s)", fn, a.s), P_ATOM) : EX_FAIL;
}

/* MathML truncating division: the integer part of a/b. */
static const char *trunc_text(translator *t, const char *q)
{
    q = reusable(t, q);
    return kprintf(t, "if(%s < 0, ceil(%s), floor(%s))", q, q, q);
}

static ex translate_cn(translator *t, xmlNode *n)
{
    const char *type = attr(t, n, "type");
    const char *base = attr(t, n, "base");
    if (base && strcmp(base, "10")) {
        dml_err(t, n, "<cn base=\"%s\"> is not supported (only base 10)", base);
        return EX_FAIL;
    }
    double v;
    if (!type || !strcmp(type, "real") || !strcmp(type, "integer") || !strcmp(type, "double")) {
        if (has_element_child(n)) {
            dml_err(t, n, "<cn> of type %s cannot contain elements", type ? type : "real");
            return EX_FAIL;
        }
        const char *s = text_of(t, n);
        if (parse_number(s, &v) != 0) {
            dml_err(t, n, "<cn>: '%s' is not a finite number", s);
            return EX_FAIL;
        }
        return number_ex(t, v);
    }
    if (!strcmp(type, "e-notation") || !strcmp(type, "rational")) {
        /* two numbers separated by <sep/> */
        sbuf parts[2] = {{0}, {0}};
        int k = 0;
        for (xmlNode *c = n->children; c; c = c->next) {
            if (is_el(c, "sep")) {
                if (++k > 1)
                    break;
            } else if (c->type == XML_TEXT_NODE && c->content) {
                sb_puts(&parts[k], (const char *)c->content);
            }
        }
        double a, b;
        int ok = k == 1 && parts[0].s && parts[1].s && parse_number(parts[0].s, &a) == 0 &&
                 parse_number(parts[1].s, &b) == 0;
        free(parts[0].s);
        free(parts[1].s);
        if (!ok) {
            dml_err(t, n, "<cn type=\"%s\"> must hold two numbers separated by <sep/>", type);
            return EX_FAIL;
        }
        if (!strcmp(type, "rational")) {
            if (b == 0) {
                dml_err(t, n, "<cn type=\"rational\"> with denominator 0");
                return EX_FAIL;
            }
            v = a / b;
        } else {
            v = a * pow(10.0, b);
        }
        if (!isfinite(v)) {
            dml_err(t, n, "<cn type=\"%s\"> is not a finite number", type);
            return EX_FAIL;
        }
        return number_ex(t, v);
    }
    dml_err(t, n, "<cn type=\"%s\"> is not supported", type);
    return EX_FAIL;
}

static ex translate_ci(translator *t, xmlNode *n)
{
    if (has_element_child(n)) {
        dml_err(t, n, "<ci> with markup inside is not supported");
        return EX_FAIL;
    }
    const char *id = text_of(t, n);
    int v = find_var(t, id);
    if (v < 0) {
        dml_err(t, n, "<ci>%s</ci>: no variableDef has varID '%s'", id, id);
        return EX_FAIL;
    }
    return mk(t->vars[v].ident, P_ATOM);
}

static ex translate_piecewise(translator *t, xmlNode *pw)
{
    xmlNode *otherwise = NULL;
    int npiece = 0;
    xmlNode *pieces[256];
    for (xmlNode *c = first_el(pw->children); c; c = next_el(c)) {
        if (is_el(c, "piece")) {
            if (otherwise) {
                dml_err(t, c, "<piece> after <otherwise>");
                return EX_FAIL;
            }
            if (npiece == 256) {
                dml_err(t, c, "<piecewise> with more than 256 pieces is not supported");
                return EX_FAIL;
            }
            pieces[npiece++] = c;
        } else if (is_el(c, "otherwise")) {
            if (otherwise) {
                dml_err(t, c, "<piecewise> has two <otherwise> elements");
                return EX_FAIL;
            }
            otherwise = c;
        } else {
            dml_err(t, c, "<%s> inside <piecewise> (only <piece> and <otherwise>)", el_name(c));
            return EX_FAIL;
        }
    }
    if (!otherwise) {
        dml_err(t, pw, "<piecewise> without <otherwise> is not supported: its value would be undefined "
                       "where no piece applies");
        return EX_FAIL;
    }
    if (count_el(otherwise) != 1) {
        dml_err(t, otherwise, "<otherwise> must hold exactly one expression");
        return EX_FAIL;
    }
    ex acc = translate(t, first_el(otherwise->children));
    if (!acc.s)
        return EX_FAIL;
    const char *text = acc.s;
    int prec = acc.prec;
    for (int k = npiece - 1; k >= 0; k--) {
        xmlNode *val = first_el(pieces[k]->children);
        xmlNode *cond = next_el(val);
        if (!val || !cond || next_el(cond)) {
            dml_err(t, pieces[k], "<piece> must hold a value and a condition");
            return EX_FAIL;
        }
        ex v = translate(t, val);
        if (!v.s)
            return EX_FAIL;
        text = cond_if(t, cond, v.s, text);
        if (!text)
            return EX_FAIL;
        prec = P_ATOM;
    }
    return mk(text, prec);
}

/* A relation's two sides. */
static int relation_sides(translator *t, xmlNode *op, const operands *o, const char **a, const char **b)
{
    if (want_args(t, op, o, 2, 2) != 0)
        return -1;
    ex ea = translate(t, o->a[0]), eb = translate(t, o->a[1]);
    if (!ea.s || !eb.s)
        return -1;
    *a = ea.s;
    *b = eb.s;
    return 0;
}

/* "if c then yes else no" as model text, for a condition built from relations and logic. Compound
 * conditions expand into nested if(); a branch that is needed twice is made reusable first. */
static const char *cond_if(translator *t, xmlNode *c, const char *yes, const char *no)
{
    if (is_el(c, "true"))
        return yes;
    if (is_el(c, "false"))
        return no;
    if (!is_el(c, "apply")) {
        dml_err(t, c, "<%s> used as a condition: a condition must be an <apply> of lt, leq, gt, geq, eq, "
                      "neq, and, or or not",
                el_name(c));
        return NULL;
    }
    xmlNode *op = first_el(c->children);
    if (!op) {
        dml_err(t, c, "empty <apply>");
        return NULL;
    }
    operands o;
    if (get_operands(t, op, &o) != 0)
        return NULL;
    const char *name = el_name(op);
    static const struct {
        const char *el, *op;
    } rel[] = {{"lt", "<"}, {"leq", "<="}, {"gt", ">"}, {"geq", ">="}};
    for (size_t k = 0; k < sizeof rel / sizeof rel[0]; k++) {
        if (!is_el(op, rel[k].el))
            continue;
        const char *a, *b;
        if (relation_sides(t, op, &o, &a, &b) != 0)
            return NULL;
        return kprintf(t, "if(%s %s %s, %s, %s)", a, rel[k].op, b, yes, no);
    }
    if (is_el(op, "eq") || is_el(op, "neq")) {
        /* a == b: neither a < b nor a > b */
        const char *a, *b;
        if (relation_sides(t, op, &o, &a, &b) != 0)
            return NULL;
        a = reusable(t, a);
        b = reusable(t, b);
        const char *differ = is_el(op, "eq") ? reusable(t, no) : reusable(t, yes);
        const char *same = is_el(op, "eq") ? yes : no;
        return kprintf(t, "if(%s < %s, %s, if(%s > %s, %s, %s))", a, b, differ, a, b, differ, same);
    }
    if (is_el(op, "and") || is_el(op, "or")) {
        if (want_args(t, op, &o, 1, -1) != 0)
            return NULL;
        int is_and = is_el(op, "and");
        /* and: c1 ? (c2 ? ... yes : no) : no; or: c1 ? yes : (c2 ? yes : ... no) */
        const char *shared = o.n > 1 ? reusable(t, is_and ? no : yes) : (is_and ? no : yes);
        const char *acc = is_and ? yes : no;
        for (int k = o.n - 1; k >= 0; k--) {
            acc = is_and ? cond_if(t, o.a[k], acc, shared) : cond_if(t, o.a[k], shared, acc);
            if (!acc)
                return NULL;
        }
        return acc;
    }
    if (is_el(op, "not")) {
        if (want_args(t, op, &o, 1, 1) != 0)
            return NULL;
        return cond_if(t, o.a[0], no, yes);
    }
    dml_err(t, op, "<%s> used as a condition: a condition must be an <apply> of lt, leq, gt, geq, eq, neq, "
                   "and, or or not",
            name);
    return NULL;
}

static int is_condition_op(xmlNode *op)
{
    static const char *const ops[] = {"lt", "leq", "gt", "geq", "eq", "neq", "and", "or", "not", NULL};
    for (int k = 0; ops[k]; k++)
        if (is_el(op, ops[k]))
            return 1;
    return 0;
}

static ex translate_apply(translator *t, xmlNode *n)
{
    xmlNode *op = first_el(n->children);
    if (!op) {
        dml_err(t, n, "empty <apply>");
        return EX_FAIL;
    }
    operands o;
    if (get_operands(t, op, &o) != 0)
        return EX_FAIL;
    const char *name = el_name(op);

    if (is_el(op, "piecewise")) { /* <apply><piecewise>...</piecewise></apply>, as DAVE-ML files write it */
        if (o.n || o.degree || o.logbase) {
            dml_err(t, op, "<piecewise> applied to operands");
            return EX_FAIL;
        }
        return translate_piecewise(t, op);
    }
    if (is_condition_op(op)) /* a relation used as a number: 1 if it holds, else 0 */
        return mk(cond_if(t, n, "1", "0"), P_ATOM);
    if ((o.degree && !is_el(op, "root")) || (o.logbase && !is_el(op, "log"))) {
        dml_err(t, o.degree ? o.degree : o.logbase, "<%s> is not a qualifier of <%s>",
                el_name(o.degree ? o.degree : o.logbase), name);
        return EX_FAIL;
    }

    ex a[64];
    for (int k = 0; k < o.n; k++) {
        a[k] = translate(t, o.a[k]);
        if (!a[k].s)
            return EX_FAIL;
    }

    if (is_el(op, "plus")) {
        if (want_args(t, op, &o, 1, -1) != 0)
            return EX_FAIL;
        if (o.n == 1)
            return a[0];
        sbuf b = {0};
        sb_puts(&b, a[0].s);
        for (int k = 1; k < o.n; k++) {
            sb_puts(&b, " + ");
            sb_puts(&b, right_operand(t, a[k], P_MUL));
        }
        return mk(keep(t, b.s), P_ADD);
    }
    if (is_el(op, "minus")) {
        if (want_args(t, op, &o, 1, 2) != 0)
            return EX_FAIL;
        if (o.n == 1)
            return mk(kprintf(t, "-%s", wrap(t, a[0], P_POW)), P_NEG);
        return mk(kprintf(t, "%s - %s", a[0].s, right_operand(t, a[1], P_MUL)), P_ADD);
    }
    if (is_el(op, "times")) {
        if (want_args(t, op, &o, 1, -1) != 0)
            return EX_FAIL;
        if (o.n == 1)
            return a[0];
        sbuf b = {0};
        sb_puts(&b, wrap(t, a[0], P_MUL));
        for (int k = 1; k < o.n; k++) {
            sb_puts(&b, "*");
            sb_puts(&b, wrap(t, a[k], P_POW));
        }
        return mk(keep(t, b.s), P_MUL);
    }
    if (is_el(op, "divide")) {
        if (want_args(t, op, &o, 2, 2) != 0)
            return EX_FAIL;
        return mk(kprintf(t, "%s/%s", wrap(t, a[0], P_MUL), wrap(t, a[1], P_POW)), P_MUL);
    }
    if (is_el(op, "power")) {
        if (want_args(t, op, &o, 2, 2) != 0)
            return EX_FAIL;
        return mk(kprintf(t, "%s^%s", wrap(t, a[0], P_ATOM), wrap(t, a[1], P_ATOM)), P_POW);
    }
    if (is_el(op, "root")) {
        if (want_args(t, op, &o, 1, 1) != 0)
            return EX_FAIL;
        if (!o.degree)
            return call1(t, "sqrt", a[0]);
        ex deg = qualifier(t, o.degree);
        if (!deg.s)
            return EX_FAIL;
        if (!strcmp(deg.s, "2"))
            return call1(t, "sqrt", a[0]);
        return mk(kprintf(t, "%s^(1/%s)", wrap(t, a[0], P_ATOM), wrap(t, deg, P_ATOM)), P_POW);
    }
    if (is_el(op, "log")) {
        if (want_args(t, op, &o, 1, 1) != 0)
            return EX_FAIL;
        const char *base = "10";
        if (o.logbase) {
            ex b = qualifier(t, o.logbase);
            if (!b.s)
                return EX_FAIL;
            base = b.s;
        }
        return mk(kprintf(t, "log(%s)/log(%s)", a[0].s, base), P_MUL);
    }
    static const struct {
        const char *el, *fn;
    } unary[] = {{"abs", "abs"},   {"sqrt", "sqrt"}, {"exp", "exp"},       {"ln", "log"},
                 {"sin", "sin"},   {"cos", "cos"},   {"tan", "tan"},       {"arcsin", "asin"},
                 {"arccos", "acos"}, {"arctan", "atan"}, {"floor", "floor"}, {"ceiling", "ceil"}};
    for (size_t k = 0; k < sizeof unary / sizeof unary[0]; k++) {
        if (!is_el(op, unary[k].el))
            continue;
        if (want_args(t, op, &o, 1, 1) != 0)
            return EX_FAIL;
        return call1(t, unary[k].fn, a[0]);
    }
    if (is_el(op, "min") || is_el(op, "max")) {
        if (want_args(t, op, &o, 1, -1) != 0)
            return EX_FAIL;
        ex acc = a[0];
        for (int k = 1; k < o.n; k++)
            acc = mk(kprintf(t, "%s(%s, %s)", name, acc.s, a[k].s), P_ATOM);
        return acc;
    }
    if (is_el(op, "quotient") || is_el(op, "rem")) {
        if (want_args(t, op, &o, 2, 2) != 0)
            return EX_FAIL;
        if (is_el(op, "quotient"))
            return mk(trunc_text(t, kprintf(t, "%s/%s", wrap(t, a[0], P_MUL), wrap(t, a[1], P_POW))),
                      P_ATOM);
        const char *b = reusable(t, a[1].s);
        const char *q = trunc_text(t, kprintf(t, "%s/%s", wrap(t, a[0], P_MUL), wrap(t, mk(b, a[1].prec),
                                                                                      P_POW)));
        return mk(kprintf(t, "%s - %s*%s", a[0].s, wrap(t, mk(b, a[1].prec), P_POW), q), P_ADD);
    }
    if (is_el(op, "csymbol")) {
        const char *url = attr(t, op, "definitionURL");
        const char *txt = text_of(t, op);
        if ((url && strstr(url, "atan2")) || !strcmp(txt, "atan2")) {
            if (want_args(t, op, &o, 2, 2) != 0)
                return EX_FAIL;
            return mk(kprintf(t, "atan2(%s, %s)", a[0].s, a[1].s), P_ATOM);
        }
        dml_err(t, op, "<csymbol> '%s'%s%s is not supported (only atan2)", txt, url ? " " : "",
                url ? url : "");
        return EX_FAIL;
    }
    dml_err(t, op, "MathML operator <%s> is not supported", name);
    return EX_FAIL;
}

ex translate(translator *t, xmlNode *n)
{
    if (is_el(n, "cn"))
        return translate_cn(t, n);
    if (is_el(n, "ci"))
        return translate_ci(t, n);
    if (is_el(n, "apply"))
        return translate_apply(t, n);
    if (is_el(n, "piecewise"))
        return translate_piecewise(t, n);
    if (is_el(n, "pi"))
        return mk("pi", P_ATOM);
    if (is_el(n, "exponentiale"))
        return mk("exp(1)", P_ATOM);
    if (is_el(n, "true"))
        return mk("1", P_ATOM);
    if (is_el(n, "false"))
        return mk("0", P_ATOM);
    dml_err(t, n, "MathML element <%s> is not supported here", el_name(n));
    return EX_FAIL;
}
