/* alloc.c - the front end's allocation: out of memory is reported and aborts, so callers never check. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "front/alloc.h"

static void *check_alloc(void *p)
{
    if (!p) {
        fputs("aerolin: error: out of memory\n", stderr);
        abort();
    }
    return p;
}

void *fe_alloc(size_t size) { return check_alloc(calloc(1, size ? size : 1)); }
void *fe_grow(void *p, size_t size) { return check_alloc(realloc(p, size ? size : 1)); }

char *fe_strndup(const char *s, size_t n)
{
    char *r = fe_alloc(n + 1);
    if (n)
        memcpy(r, s, n);
    r[n] = '\0';
    return r;
}
