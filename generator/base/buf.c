/* buf.c - the growable text buffer (base/buf.h) and its C-literal and comment escapes. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "base/buf.h"

static int buf_reserve(aero_buf *b, size_t extra)
{
    if (b->failed) return -1;
    if (b->len + extra + 1 <= b->cap) return 0;
    size_t ncap = b->cap ? b->cap : 256;
    while (ncap < b->len + extra + 1) ncap *= 2;
    char *s = realloc(b->s, ncap);
    if (!s) {
        b->failed = 1;
        return -1;
    }
    b->s = s;
    b->cap = ncap;
    return 0;
}

void aero_buf_putn(aero_buf *b, const char *s, size_t n)
{
    if (buf_reserve(b, n) < 0) return;
    memcpy(b->s + b->len, s, n);
    b->len += n;
    b->s[b->len] = '\0';
}

void aero_buf_puts(aero_buf *b, const char *s)
{
    aero_buf_putn(b, s, strlen(s));
}

void aero_buf_printf(aero_buf *b, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    char small[256];
    int n = vsnprintf(small, sizeof small, fmt, ap);
    va_end(ap);
    if (n < 0) {
        b->failed = 1;
        return;
    }
    if ((size_t)n < sizeof small) {
        aero_buf_putn(b, small, (size_t)n);
        return;
    }
    if (buf_reserve(b, (size_t)n) < 0) return;
    va_start(ap, fmt);
    vsnprintf(b->s + b->len, (size_t)n + 1, fmt, ap);
    va_end(ap);
    b->len += (size_t)n;
}

void aero_buf_free(aero_buf *b)
{
    free(b->s);
    b->s = NULL;
    b->len = b->cap = 0;
    b->failed = 0;
}

void aero_buf_c_string(aero_buf *b, const char *s)
{
    aero_buf_putn(b, "\"", 1);
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        if (*p == '"' || *p == '\\') {
            char e[2] = {'\\', (char)*p};
            aero_buf_putn(b, e, 2);
        } else if (*p == '\n') {
            aero_buf_puts(b, "\\n");
        } else if (*p == '\t') {
            aero_buf_puts(b, "\\t");
        } else if (*p == '?' && p[1] == '?') {
            aero_buf_puts(b, "?\\"); /* no trigraphs (C99 has them) */
        } else if (*p < 0x20 || *p >= 0x7f) {
            aero_buf_printf(b, "\\%03o", (unsigned)*p);
        } else {
            aero_buf_putn(b, (const char *)p, 1);
        }
    }
    aero_buf_putn(b, "\"", 1);
}

void aero_buf_comment_text(aero_buf *b, const char *s)
{
    for (const char *p = s; *p; p++) {
        unsigned char ch = (unsigned char)*p;
        if (ch == '*' && p[1] == '/')
            aero_buf_puts(b, "* ");
        else if (ch == '/' && p[1] == '*')
            aero_buf_puts(b, "/ ");
        else if (ch == '?' && p[1] == '?')
            aero_buf_puts(b, "? ");
        else if (ch < 0x20 || ch == 0x7f)
            aero_buf_putn(b, " ", 1);
        else
            aero_buf_putn(b, p, 1);
    }
}

