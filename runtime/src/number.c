/* number.c - the one strict decimal number grammar of every number the runtime and the CLI read from text. */
#include "rt_internal.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* strtod alone accepts hex ("0x10"), "inf", "nan" and "1e-400" only with ERANGE, and its
 * caller must then guess what ERANGE meant; the grammar is checked here first, and strtod
 * only converts what is known to be a plain decimal number. */
int rt_parse_span(const char *begin, const char *end, double *value)
{
    *value = NAN;
    while (begin < end && isspace((unsigned char)*begin))
        begin++;
    while (end > begin && isspace((unsigned char)end[-1]))
        end--;
    const char *s = begin;
    if (s < end && (*s == '+' || *s == '-'))
        s++;
    size_t int_digits = 0, frac_digits = 0;
    while (s < end && isdigit((unsigned char)*s))
        s++, int_digits++;
    if (s < end && *s == '.') {
        s++;
        while (s < end && isdigit((unsigned char)*s))
            s++, frac_digits++;
    }
    if (int_digits + frac_digits == 0)
        return AEROLIN_ERR_VALUE;
    if (s < end && (*s == 'e' || *s == 'E')) {
        s++;
        if (s < end && (*s == '+' || *s == '-'))
            s++;
        size_t exp_digits = 0;
        while (s < end && isdigit((unsigned char)*s))
            s++, exp_digits++;
        if (exp_digits == 0)
            return AEROLIN_ERR_VALUE;
    }
    if (s != end)
        return AEROLIN_ERR_VALUE;
    /* strtod needs a terminated copy; a short one lives on the stack. */
    size_t n = (size_t)(end - begin);
    char small[128], *buf = n < sizeof small ? small : malloc(n + 1);
    if (!buf)
        return AEROLIN_ERR_NOMEM;
    memcpy(buf, begin, n);
    buf[n] = '\0';
    char *stop = NULL;
    errno = 0;
    double v = strtod(buf, &stop);
    int complete = stop == buf + n;
    if (buf != small)
        free(buf);
    if (!complete) /* a locale whose decimal point is not '.' */
        return AEROLIN_ERR_VALUE;
    *value = v;
    /* ERANGE with a finite result is underflow (a denormal or 0): accepted. */
    return isinf(v) ? AEROLIN_ERR_VALUE : AEROLIN_OK;
}

int aerolin_parse_number(const char *text, double *value)
{
    double scratch;
    if (!value)
        value = &scratch;
    if (!text) {
        *value = NAN;
        return AEROLIN_ERR_ARGUMENT;
    }
    return rt_parse_span(text, text + strlen(text), value);
}
