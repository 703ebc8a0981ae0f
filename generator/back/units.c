/* units.c - the unit of a named derivative: base units with powers, simplified and printed canonically. */
#include <stdio.h>
#include <string.h>
#include "back/back.h"

#define UNIT_MAX 24

typedef struct unit_map {
    char name[UNIT_MAX][32];
    int power[UNIT_MAX];
    int n;
} unit_map;

static int um_add(unit_map *u, const char *name, size_t len, int power)
{
    if (len >= sizeof u->name[0]) return -1;
    for (int i = 0; i < u->n; i++)
        if (strlen(u->name[i]) == len && !strncmp(u->name[i], name, len)) {
            u->power[i] += power;
            return 0;
        }
    if (u->n == UNIT_MAX) return -1;
    memcpy(u->name[u->n], name, len);
    u->name[u->n][len] = '\0';
    u->power[u->n++] = power;
    return 0;
}

typedef struct uparse {
    const char *s;
    size_t pos;
} uparse;

static void up_blank(uparse *p)
{
    while (p->s[p->pos] == ' ' || p->s[p->pos] == '\t') p->pos++;
}

static int up_is_name(char c, int first)
{
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' ||
           (!first && c >= '0' && c <= '9');
}

/* [^ int] where int is [+-]digits or (int); *e = 1 without one. */
static int up_exponent(uparse *p, int *e)
{
    *e = 1;
    size_t start = p->pos;
    up_blank(p);
    if (p->s[p->pos] != '^') {
        p->pos = start; /* the blanks may separate factors ("N m") */
        return 0;
    }
    p->pos++;
    up_blank(p);
    int paren = p->s[p->pos] == '(';
    if (paren) p->pos++;
    int sign = 1;
    if (p->s[p->pos] == '-' || p->s[p->pos] == '+') sign = p->s[p->pos++] == '-' ? -1 : 1;
    if (p->s[p->pos] < '0' || p->s[p->pos] > '9') return -1;
    long v = 0;
    while (p->s[p->pos] >= '0' && p->s[p->pos] <= '9') {
        v = v * 10 + (p->s[p->pos++] - '0');
        if (v > 99) return -1;
    }
    if (paren) {
        up_blank(p);
        if (p->s[p->pos++] != ')') return -1;
    }
    *e = (int)(sign * v);
    return 0;
}

static int up_product(uparse *p, unit_map *u, int sign, int depth);

static int up_term(uparse *p, unit_map *u, int sign, int depth)
{
    up_blank(p);
    char c = p->s[p->pos];
    int e;
    if (c == '(') {
        if (depth > 8) return -1;
        unit_map inner;
        memset(&inner, 0, sizeof inner);
        p->pos++;
        if (up_product(p, &inner, 1, depth + 1) < 0) return -1;
        up_blank(p);
        if (p->s[p->pos++] != ')') return -1;
        if (up_exponent(p, &e) < 0) return -1;
        for (int i = 0; i < inner.n; i++)
            if (um_add(u, inner.name[i], strlen(inner.name[i]), sign * e * inner.power[i]) < 0)
                return -1;
        return 0;
    }
    if (c == '1' && !(p->s[p->pos + 1] >= '0' && p->s[p->pos + 1] <= '9')) {
        p->pos++; /* "1" as in 1/s */
        return up_exponent(p, &e);
    }
    if (!up_is_name(c, 1)) return -1;
    size_t start = p->pos;
    while (up_is_name(p->s[p->pos], 0)) p->pos++;
    size_t len = p->pos - start;
    if (up_exponent(p, &e) < 0) return -1;
    return um_add(u, p->s + start, len, sign * e);
}

/* term { ('*' | '/' | blank) term }; '/' divides by the next term only. */
static int up_product(uparse *p, unit_map *u, int sign, int depth)
{
    if (up_term(p, u, sign, depth) < 0) return -1;
    for (;;) {
        size_t before = p->pos;
        up_blank(p);
        char c = p->s[p->pos];
        if (c == '*' || c == '/') {
            p->pos++;
            if (up_term(p, u, c == '/' ? -sign : sign, depth) < 0) return -1;
        } else if (p->pos > before && (up_is_name(c, 1) || c == '(')) {
            if (up_term(p, u, sign, depth) < 0) return -1; /* "N m" */
        } else {
            return 0;
        }
    }
}

static int parse_unit(const char *s, unit_map *u, int sign)
{
    uparse p = {s, 0};
    if (up_product(&p, u, sign, 0) < 0) return -1;
    up_blank(&p);
    return p.s[p.pos] ? -1 : 0;
}

/* Alphabetical, with s last (ft/s, ft^2*slug, rad/(ft*s)). */
static int unit_before(const char *a, const char *b)
{
    int as = !strcmp(a, "s"), bs = !strcmp(b, "s");
    if (as != bs) return bs;
    return strcmp(a, b) < 0;
}

static void unit_put(char *out, size_t outsz, size_t *len, const char *s)
{
    size_t n = strlen(s);
    if (*len + n < outsz) {
        memcpy(out + *len, s, n + 1);
        *len += n;
    }
}

int aero_unit_ratio(char *out, size_t outsz, const char *num, const char *den,
                    int time_power)
{
    unit_map u;
    memset(&u, 0, sizeof u);
    if (outsz) out[0] = '\0';
    if (!num || !den || !*num || !*den) return -1;
    if (parse_unit(num, &u, 1) < 0 || parse_unit(den, &u, -1) < 0) return -1;
    if (time_power && um_add(&u, "s", 1, time_power) < 0) return -1;
    int order[UNIT_MAX], n = 0;
    for (int i = 0; i < u.n; i++) {
        if (!u.power[i]) continue;
        int j = n++;
        while (j > 0 && unit_before(u.name[i], u.name[order[j - 1]])) {
            order[j] = order[j - 1];
            j--;
        }
        order[j] = i;
    }
    size_t len = 0;
    char piece[48];
    int nnum = 0, nden = 0;
    for (int k = 0; k < n; k++) {
        if (u.power[order[k]] > 0)
            nnum++;
        else
            nden++;
    }
    if (!nnum) unit_put(out, outsz, &len, "1");
    for (int pass = 0; pass < 2; pass++) {
        int first = 1;
        if (pass == 1 && nden) unit_put(out, outsz, &len, nden > 1 ? "/(" : "/");
        for (int k = 0; k < n; k++) {
            int pw = u.power[order[k]];
            if ((pass == 0) != (pw > 0)) continue;
            if (pw < 0) pw = -pw;
            if (!first) unit_put(out, outsz, &len, "*");
            first = 0;
            if (pw == 1)
                snprintf(piece, sizeof piece, "%s", u.name[order[k]]);
            else
                snprintf(piece, sizeof piece, "%s^%d", u.name[order[k]], pw);
            unit_put(out, outsz, &len, piece);
        }
        if (pass == 1 && nden > 1) unit_put(out, outsz, &len, ")");
    }
    return 0;
}
