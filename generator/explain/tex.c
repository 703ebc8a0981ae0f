/* tex.c - identifiers as TeX: Greek letters, accents, subscripts, coefficients, control deflections. */
#include <ctype.h>
#include <stdlib.h>
#include <string.h>
#include "explain/explain_internal.h"

static int is_greek(const char *w, size_t n)
{
    static const char *const names[] = {
        "alpha", "beta", "gamma", "delta", "epsilon", "zeta", "eta", "theta", "iota", "kappa",
        "lambda", "mu", "nu", "xi", "pi", "rho", "sigma", "tau", "upsilon", "phi", "chi", "psi",
        "omega", "Gamma", "Delta", "Theta", "Lambda", "Xi", "Pi", "Sigma", "Upsilon", "Phi",
        "Psi", "Omega"};
    for (size_t k = 0; k < sizeof names / sizeof names[0]; k++)
        if (strlen(names[k]) == n && !strncmp(names[k], w, n))
            return 1;
    return 0;
}

/* One word (no '_'). Returns 1 when the TeX ends in a subscript (so a further subscript needs
 * braces around it). */
static int word_tex(const char *w, size_t n, aero_buf *b)
{
    if (n == 0)
        return 0;
    if (is_greek(w, n)) {
        aero_buf_putn(b, "\\", 1);
        aero_buf_putn(b, w, n);
        return 0;
    }
    static const char *const accents[][2] = {{"dot", "\\dot"}, {"hat", "\\hat"}, {"bar", "\\bar"}};
    for (size_t k = 0; k < 3; k++)
        if (n > 3 && !strncmp(w + n - 3, accents[k][0], 3) &&
            (n - 3 == 1 || is_greek(w, n - 3) ||
             (n > 6 && (!strncmp(w + n - 6, "dot", 3) || !strncmp(w + n - 6, "hat", 3))))) {
            aero_buf_printf(b, "%s{", accents[k][1]);
            word_tex(w, n - 3, b);
            aero_buf_puts(b, "}");
            return 0;
        }
    size_t letters = 0;
    while (letters < n && isalpha((unsigned char)w[letters]))
        letters++;
    int digits_only = letters > 0 && letters < n;
    for (size_t k = letters; k < n; k++)
        if (!isdigit((unsigned char)w[k]))
            digits_only = 0;
    if (digits_only) {
        aero_buf head = {0};
        int sub = word_tex(w, letters, &head);
        char *h = xp_take(&head);
        if (sub)
            aero_buf_printf(b, "{%s}", h ? h : "");
        else
            aero_buf_puts(b, h ? h : "");
        free(h);
        aero_buf_puts(b, "_{");
        aero_buf_putn(b, w + letters, n - letters);
        aero_buf_puts(b, "}");
        return 1;
    }
    if (n == 1) {
        aero_buf_putn(b, w, 1);
        return 0;
    }
    /* Ix, Ixz, Fz: a capital with axis letters. */
    int axes = isupper((unsigned char)w[0]) && n <= 3;
    for (size_t k = 1; k < n && axes; k++)
        axes = w[k] == 'x' || w[k] == 'y' || w[k] == 'z';
    if (axes) {
        aero_buf_putn(b, w, 1);
        aero_buf_puts(b, "_{");
        aero_buf_putn(b, w + 1, n - 1);
        aero_buf_puts(b, "}");
        return 1;
    }
    /* de, da, dr, dT: control deflections. */
    if (n == 2 && w[0] == 'd' && isalpha((unsigned char)w[1])) {
        aero_buf_printf(b, "\\delta_{%c}", w[1]);
        return 1;
    }
    aero_buf_puts(b, "\\mathrm{");
    aero_buf_putn(b, w, n);
    aero_buf_puts(b, "}");
    return 0;
}

/* An identifier: words split at '_' become subscripts; a coefficient CL0, Cm_q, CD_alpha becomes
 * C_{L_{0}}, C_{m_{q}}, C_{D_{\alpha}}: its letter after C, and the rest as the letter's subscript. */
void xp_name_tex(const char *name, aero_buf *b)
{
    const char *us = strchr(name, '_');
    size_t nhead = us ? (size_t)(us - name) : strlen(name);
    int coefficient = nhead >= 2 && name[0] == 'C' && !is_greek(name, nhead) &&
                      (isupper((unsigned char)name[1]) || name[1] == 'l' || name[1] == 'm' ||
                       name[1] == 'n');
    aero_buf subs = {0};
    if (coefficient && nhead > 2)
        word_tex(name + 2, nhead - 2, &subs);
    for (const char *p = us; p && *p;) {
        p++;
        const char *q = strchr(p, '_');
        size_t n = q ? (size_t)(q - p) : strlen(p);
        if (n) {
            if (subs.len)
                aero_buf_puts(&subs, ",");
            word_tex(p, n, &subs);
        }
        p = q;
    }
    char *s = xp_take(&subs);
    if (coefficient) {
        if (s && *s)
            aero_buf_printf(b, "C_{%c_{%s}}", name[1], s);
        else
            aero_buf_printf(b, "C_{%c}", name[1]);
    } else {
        aero_buf head = {0};
        int sub = word_tex(name, nhead, &head);
        char *h = xp_take(&head);
        if (s && *s)
            aero_buf_printf(b, sub ? "{%s}_{%s}" : "%s_{%s}", h ? h : "", s);
        else
            aero_buf_puts(b, h ? h : "");
        free(h);
    }
    free(s);
}

void xp_column_tex(const aero_model *m, int col, aero_buf *b)
{
    if (col < m->nx) {
        xp_name_tex(m->states[col].name, b);
    } else if (col < 2 * m->nx) {
        aero_buf_puts(b, "\\dot{");
        xp_name_tex(m->states[col - m->nx].name, b);
        aero_buf_puts(b, "}");
    } else {
        xp_name_tex(m->inputs[col - 2 * m->nx].name, b);
    }
}
