/* template.c - fills a template's named slots, walking it top to bottom (as Lemon fills lempar.c).
 *
 * Syntax (documented again in the contract at the top of each template):
 *   %%# ...             a template comment line, not copied
 *   %%# slot NAME: ...  the contract entry of slot NAME
 *   %%slot NAME%%       alone on a line: replaced by the block NAME
 *   %%NAME%%            inside a line: replaced by the value NAME
 *   %%if NAME%%         alone on a line: the lines up to the matching %%endif%%
 *   %%endif%%           are copied only when the value NAME is not empty (the
 *                       slots inside count as used either way; no nesting)
 * Every mistake is an error with the template's file:line:col, so a template
 * and the generator cannot silently drift apart.
 */
#include <stdlib.h>
#include <string.h>
#include "back/back.h"

#define MAX_CONTRACT 128

typedef struct tstate {
    const char *file;
    aero_diag *d;
    const aero_slot *slots;
    int nslots;
    int *used;                      /* per slot */
    char *declared[MAX_CONTRACT];   /* contract entries */
    int ndeclared;
    int *declared_used;
    int errors;
} tstate;

static void terr(tstate *t, int line, int col, const char *fmt, const char *a)
{
    aero_loc loc = {t->file, line, col};
    aero_error(t->d, loc, fmt, a);
    t->errors++;
}

static int is_name_char(char c)
{
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
           c == '_';
}

static int find_slot(const tstate *t, const char *name, size_t n)
{
    for (int i = 0; i < t->nslots; i++)
        if (strlen(t->slots[i].name) == n && !strncmp(t->slots[i].name, name, n)) return i;
    return -1;
}

static int find_declared(const tstate *t, const char *name, size_t n)
{
    for (int i = 0; i < t->ndeclared; i++)
        if (strlen(t->declared[i]) == n && !strncmp(t->declared[i], name, n)) return i;
    return -1;
}

/* `%%# slot NAME: ...` declares NAME; other %%# lines are free text. */
static void contract_line(tstate *t, const char *s, size_t len, int line)
{
    size_t i = 3;
    while (i < len && (s[i] == ' ' || s[i] == '\t')) i++;
    if (len - i < 5 || strncmp(s + i, "slot ", 5)) return;
    i += 5;
    while (i < len && s[i] == ' ') i++;
    size_t start = i;
    while (i < len && is_name_char(s[i])) i++;
    if (i == start || (i < len && s[i] != ':' && s[i] != ' ')) {
        terr(t, line, (int)start + 1, "malformed contract entry: expected `%s`",
             "%%# slot NAME: description");
        return;
    }
    char name[128];
    size_t n = i - start < sizeof name - 1 ? i - start : sizeof name - 1;
    memcpy(name, s + start, n);
    name[n] = '\0';
    if (find_declared(t, name, n) >= 0) {
        terr(t, line, (int)start + 1, "slot '%s' is listed twice in the contract", name);
        return;
    }
    if (t->ndeclared == MAX_CONTRACT) {
        terr(t, line, 1, "too many contract entries (%s)", "limit 128");
        return;
    }
    t->declared[t->ndeclared] = malloc(n + 1);
    if (!t->declared[t->ndeclared]) {
        terr(t, line, 1, "%s", "out of memory");
        return;
    }
    memcpy(t->declared[t->ndeclared++], name, n + 1);
}

/* Records a use of slot name[0..n) as a block or a value; returns the slot
 * index or -1 (reported). */
static int use_slot(tstate *t, const char *name, size_t n, int is_block, int line, int col)
{
    char nm[128];
    size_t k = n < sizeof nm - 1 ? n : sizeof nm - 1;
    memcpy(nm, name, k);
    nm[k] = '\0';
    int di = find_declared(t, name, n);
    if (di < 0)
        terr(t, line, col, "slot '%s' is not in the template's contract", nm);
    else
        t->declared_used[di]++;
    int si = find_slot(t, name, n);
    if (si < 0) {
        terr(t, line, col, "unknown slot '%s': the generator does not fill it", nm);
        return -1;
    }
    t->used[si]++; /* even if misused: one mistake, one message */
    if (t->slots[si].is_block != is_block) {
        terr(t, line, col,
             is_block ? "slot '%s' is a value: write it inside a line as %%%%NAME%%%%"
                      : "slot '%s' is a block: write it alone on a line as %%%%slot NAME%%%%",
             nm);
        return -1;
    }
    if (is_block && t->used[si] > 1) {
        terr(t, line, col, "block slot '%s' is used more than once", nm);
        return -1;
    }
    return di < 0 ? -1 : si;
}

/* `%%if NAME%%` or `%%endif%%` alone on line s (blanks before at i): updates *open (the
 * line of the open %%if, negated when its value is not empty; 0 none). Returns 1 when the
 * line was one of them (handled or reported), else 0. */
static int conditional_line(tstate *t, const char *s, size_t ll, size_t i, int line, int *open,
                            aero_buf *discard)
{
    size_t e = ll;
    while (e > i && (s[e - 1] == ' ' || s[e - 1] == '\t')) e--;
    if (e - i == 9 && !strncmp(s + i, "%%endif%%", 9)) {
        if (!*open) terr(t, line, (int)i + 1, "%s without %%%%if NAME%%%%", "%%endif%%");
        *open = 0;
        aero_buf_free(discard);
        return 1;
    }
    if (e - i < 5 || strncmp(s + i, "%%if ", 5)) return 0;
    size_t start = i + 5, n = start;
    while (n < e && is_name_char(s[n])) n++;
    if (n == start || e - n != 2 || strncmp(s + n, "%%", 2)) {
        terr(t, line, (int)i + 1, "malformed condition: expected `%s` alone on its line",
             "%%if NAME%%");
        return 1;
    }
    if (*open) {
        terr(t, line, (int)i + 1, "%s inside another %%%%if: conditions do not nest", "%%if");
        return 1;
    }
    int si = use_slot(t, s + start, n - start, 0, line, (int)i + 1);
    int on = si >= 0 && t->slots[si].text && t->slots[si].text[0];
    *open = on ? -line : line;
    return 1;
}

int aero_template_fill(const char *tmpl_name, const char *tmpl, size_t len,
                       const aero_slot *slots, int nslots, aero_buf *out,
                       aero_diag *d)
{
    tstate t;
    memset(&t, 0, sizeof t);
    t.file = tmpl_name;
    t.d = d;
    t.slots = slots;
    t.nslots = nslots;
    t.used = calloc((size_t)nslots + 1, sizeof *t.used);
    t.declared_used = calloc(MAX_CONTRACT, sizeof *t.declared_used);
    if (!t.used || !t.declared_used) {
        free(t.used);
        free(t.declared_used);
        aero_error(d, (aero_loc){tmpl_name, 0, 0}, "out of memory");
        return 1;
    }
    for (int i = 0; i < nslots; i++)
        for (int j = 0; j < i; j++)
            if (!strcmp(slots[i].name, slots[j].name))
                terr(&t, 0, 0, "slot '%s' is filled twice", slots[i].name);

    /* The contract first, wherever its lines are. */
    int line = 0;
    for (size_t pos = 0; pos < len; line++) {
        const char *s = tmpl + pos;
        const char *nl = memchr(s, '\n', len - pos);
        size_t ll = nl ? (size_t)(nl - s) : len - pos;
        if (ll >= 3 && !strncmp(s, "%%#", 3)) contract_line(&t, s, ll, line + 1);
        pos += ll + (nl ? 1 : 0);
    }

    /* Lines inside a false %%if go to discard, so their slots are checked and counted alike. */
    aero_buf *real_out = out, discard = {0};
    int skip_from = 0; /* line of the open %%if (negated while it is true), 0: none */
    line = 0;
    for (size_t pos = 0; pos < len;) {
        const char *s = tmpl + pos;
        const char *nl = memchr(s, '\n', len - pos);
        size_t ll = nl ? (size_t)(nl - s) : len - pos;
        line++;
        pos += ll + (nl ? 1 : 0);
        if (ll >= 3 && !strncmp(s, "%%#", 3)) continue;

        size_t i = 0;
        while (i < ll && (s[i] == ' ' || s[i] == '\t')) i++;
        int cond = conditional_line(&t, s, ll, i, line, &skip_from, &discard);
        if (cond) {
            out = skip_from > 0 ? &discard : real_out;
            continue;
        }

        /* A block slot: optional blanks, %%slot NAME%%, optional blanks. */
        if (ll - i >= 7 && !strncmp(s + i, "%%slot ", 7)) {
            size_t start = i + 7, e = start;
            while (e < ll && is_name_char(s[e])) e++;
            size_t after = e + 2;
            while (after < ll && (s[after] == ' ' || s[after] == '\t')) after++;
            if (e == start || e + 2 > ll || strncmp(s + e, "%%", 2) || after != ll) {
                terr(&t, line, (int)i + 1, "malformed block slot: expected `%s` alone on its line",
                     "%%slot NAME%%");
                continue;
            }
            int si = use_slot(&t, s + start, e - start, 1, line, (int)i + 1);
            if (si >= 0 && slots[si].text) {
                size_t tl = strlen(slots[si].text);
                aero_buf_putn(out, slots[si].text, tl);
                if (tl && slots[si].text[tl - 1] != '\n') aero_buf_putn(out, "\n", 1);
            }
            continue;
        }

        /* Text with value slots. */
        size_t copied = 0;
        for (i = 0; i + 1 < ll; i++) {
            if (s[i] != '%' || s[i + 1] != '%') continue;
            size_t start = i + 2, e = start;
            while (e < ll && is_name_char(s[e])) e++;
            if (e == start || e + 1 >= ll || s[e] != '%' || s[e + 1] != '%') {
                terr(&t, line, (int)i + 1, "malformed or unterminated slot: expected `%s`",
                     "%%NAME%%");
                break;
            }
            aero_buf_putn(out, s + copied, i - copied);
            int si = use_slot(&t, s + start, e - start, 0, line, (int)i + 1);
            if (si >= 0 && slots[si].text) aero_buf_puts(out, slots[si].text);
            i = e + 1;
            copied = e + 2;
        }
        aero_buf_putn(out, s + copied, ll - copied);
        if (nl) aero_buf_putn(out, "\n", 1);
    }

    out = real_out;
    if (skip_from)
        terr(&t, skip_from < 0 ? -skip_from : skip_from, 1, "%s without %%%%endif%%%%", "%%if");
    aero_buf_free(&discard);
    for (int i = 0; i < nslots; i++)
        if (!t.used[i])
            terr(&t, 0, 0, "slot '%s' is missing: the template does not use it", slots[i].name);
    for (int i = 0; i < t.ndeclared; i++)
        if (!t.declared_used[i])
            terr(&t, 0, 0, "slot '%s' is in the contract but the template does not use it",
                 t.declared[i]);
    if (out->failed) terr(&t, 0, 0, "%s", "out of memory");
    for (int i = 0; i < t.ndeclared; i++) free(t.declared[i]);
    free(t.used);
    free(t.declared_used);
    return t.errors;
}
