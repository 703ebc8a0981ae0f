/* buf.h - a growable text buffer, the one every stage writes C, reports and messages into. */
#ifndef AEROLIN_GEN_BUF_H
#define AEROLIN_GEN_BUF_H

#include <stddef.h>

typedef struct aero_buf {
    char *s;        /* NUL-terminated while len > 0 or after any append */
    size_t len, cap;
    int failed;     /* an allocation failed; the content is incomplete */
} aero_buf;

void aero_buf_puts(aero_buf *b, const char *s);
void aero_buf_putn(aero_buf *b, const char *s, size_t n);
void aero_buf_printf(aero_buf *b, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
void aero_buf_free(aero_buf *b);
/* s as a C string literal (with the quotes), escaping what C needs. */
void aero_buf_c_string(aero_buf *b, const char *s);
/* s as text safe inside a C block comment ("*" "/" broken up, controls dropped). */
void aero_buf_comment_text(aero_buf *b, const char *s);

#endif /* AEROLIN_GEN_BUF_H */
