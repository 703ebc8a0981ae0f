/* tf_format.c - the factored transfer function on one line in the style of NASA CR-2144 (Heffley and Jewell 1972): gain, first-order factors (s + 1/T), second-order factors [s^2 + 2(zeta)(omega)s + omega^2]. */
#include "aerolin.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>

typedef struct appender {
    char *buf;
    size_t len, used; /* used may pass len: then only counted */
} appender;

static void put(appender *a, const char *fmt, ...)
{
    char *dst = a->used < a->len ? a->buf + a->used : NULL;
    size_t room = a->used < a->len ? a->len - a->used : 0;
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(dst, room, fmt, ap);
    va_end(ap);
    if (n > 0)
        a->used += (size_t)n;
}

/* Factors of n roots (pairs adjacent); returns how many were written. */
static int put_factors(appender *a, int n, const double *re, const double *im)
{
    int written = 0;
    for (int i = 0; i < n; i++) {
        if (im[i] != 0.0 && i + 1 < n) {
            double omega = hypot(re[i], im[i]);
            double zeta = -re[i] / omega;
            put(a, "[s^2 + 2(%.4g)(%.4g)s + %.4g^2]", zeta, omega, omega);
            i++;
        } else if (re[i] == 0.0) {
            put(a, "s");
        } else if (re[i] < 0.0) {
            put(a, "(s + %.4g)", -re[i]);
        } else {
            put(a, "(s - %.4g)", re[i]);
        }
        written++;
    }
    return written;
}

int aerolin_tf_format(const aerolin_tf *tf, char *buf, size_t len)
{
    appender a = {buf, len, 0};
    if (len > 0)
        buf[0] = '\0';
    if (!tf)
        return 0;
    put(&a, "%.5g", tf->gain);
    if (tf->gain != 0.0 && tf->nzeros > 0) {
        put(&a, " ");
        put_factors(&a, tf->nzeros, tf->zero_re, tf->zero_im);
    }
    if (tf->gain != 0.0 && tf->order > 0) {
        put(&a, " / ");
        put_factors(&a, tf->order, tf->pole_re, tf->pole_im);
    }
    return (int)a.used;
}
