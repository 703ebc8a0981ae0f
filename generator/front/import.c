/* import.c - the daveml statement: the DAVE-ML file translated up front, its text parsed in place. */
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include "front/alloc.h"
#include "front/daveml.h"
#include "front/expr.h"
#include "front/parse_internal.h"
#include "front/readfile.h"

/* ---- DAVE-ML imports ----------------------------------------------------------
 * daveml PREFIX = "file.dml" { varID = expression, ... }
 * The file is translated (daveml.c) when the model is first read, so that the
 * tables it defines are known to every expression; its text is parsed in place
 * of the statement, with diagnostics naming the .dml file. */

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
    char *content;
    size_t len;
    fe_read_status st = fe_read_input(path, &content, &len);
    if (st == FE_READ_OPEN || st == FE_READ_IO) {
        aero_error(L->d, (aero_loc){path, 0, 0}, "cannot read the DAVE-ML file: %s", strerror(errno));
        aero_note(L->d, tok_loc(L, &t[3]), "in the DAVE-ML file imported here");
        goto out;
    }
    if (st != FE_READ_OK) {
        error_at(L, &t[3], "the DAVE-ML file '%s' %s", path, fe_read_problem(st));
        goto out;
    }
    /* One read: the bytes translated are the bytes hashed into the generated files' banner. */
    const char *file = add_source(m, path, content, len);
    int failed = aero_daveml_translate_data(path, content, len, prefix, nbind,
                                            (const char *const *)names, (const char *const *)exprs,
                                            &bind_loc, L->d, &text, &lines, &nlines);
    free(content);
    if (failed) {
        aero_note(L->d, tok_loc(L, &t[3]), "in the DAVE-ML file imported here");
        goto out;
    }
    sub = fe_alloc(sizeof *sub);
    size_t tlen = strlen(text);
    *sub = (lexer){m, L->d, text, (int)tlen, 0, 1, 0, NULL, 0, NULL, {NULL, 0, 0},
                   file, lines, nlines, tok_loc(L, &t[0]), L->P};
    text = NULL;
    lines = NULL;
    tokenize(sub);
    prescan_tables(sub);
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

void free_import(lexer *sub)
{
    if (!sub)
        return;
    free_lexer_tokens(sub);
    free((char *)sub->s);
    free((int *)sub->line_map);
    free(sub);
}

void prepare_imports(lexer *L)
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
void parse_import(lexer *L, const tok *t)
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
                       "table statement", tok_describe(L, t, buf, sizeof buf));
}
