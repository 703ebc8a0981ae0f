/* alloc.h - the front end's allocation helpers (alloc.c) and FE_PUSH, for every front file. */
#ifndef AEROLIN_GEN_FRONT_ALLOC_H
#define AEROLIN_GEN_FRONT_ALLOC_H

#include <stddef.h>

/* Allocation for the front end: memory exhaustion prints a message and
 * aborts (a model is small; there is nothing sensible to continue with). */
void *fe_alloc(size_t size);               /* zeroed */
void *fe_grow(void *p, size_t size);       /* realloc */
char *fe_strndup(const char *s, size_t n); /* always NUL-terminated */

/* Append item to a malloc'd array of count elements. The capacity is implied
 * by the count (it grows to 2*count+1 whenever count is a power of two), so
 * appending n items costs O(n). */
#define FE_PUSH(array, count, item)                                                  \
    do {                                                                             \
        if (((count) & ((count) - 1)) == 0)                                          \
            (array) = fe_grow((array), ((size_t)(count) * 2 + 1) * sizeof *(array)); \
        (array)[(count)++] = (item);                                                 \
    } while (0)

#endif /* AEROLIN_GEN_FRONT_ALLOC_H */
