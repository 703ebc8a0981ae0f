/* table_parse.c - the breakpoints and table statements: number lists, CSV files, the files a model reads. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <nettle/sha2.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "front/alloc.h"
#include "front/parse_internal.h"
#include "front/readfile.h"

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
const char *add_source(aero_model *m, const char *path, const char *data, size_t len)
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
char *beside_model(const aero_model *m, const char *name)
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

/* csv("file"): numbers separated by commas, blanks and line breaks; '#' starts a
 * comment. Errors name the CSV file, line and column. Returns the count or -1. */
static int read_csv(lexer *L, const tok *name_tok, const char *name, double **values)
{
    aero_model *m = L->m;
    char *path = beside_model(m, name), *text;
    size_t len;
    *values = NULL;
    fe_read_status st = fe_read_input(path, &text, &len);
    if (st != FE_READ_OK) {
        if (st == FE_READ_OPEN || st == FE_READ_IO)
            error_at(L, name_tok, "cannot read the CSV file '%s': %s", path, strerror(errno));
        else
            error_at(L, name_tok, "the CSV file '%s' %s", path, fe_read_problem(st));
        free(path);
        return -1;
    }
    const char *file = add_source(m, path, text, len);
    free(path);
    int n = 0, line = 1, errors = 0, comma_pending = 1; /* a field may come next */
    /* A byte-order mark is skipped; columns count from after it. */
    size_t line_start = fe_bom_length(text, len);
    for (size_t i = line_start; i < len && errors < 10;) {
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

void parse_breakpoints(lexer *L, const tok *t)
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

void parse_table(lexer *L, const tok *t)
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
void resolve_tables(lexer *L)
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
void prescan_tables(lexer *L)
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

void set_table_list(parse_state *P)
{
    P->tabs.n = P->ntab;
    P->tabs.names = (const char *const *)P->tab_names;
    P->tabs.ndims = P->tab_ndims;
    P->tabs.tags = NULL;
    P->tabs.any_call = 0;
}
