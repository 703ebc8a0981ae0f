/* cmodule.h - compile generated model C into a shared object (kept in the compiled-model cache, or temporary) and load its descriptor. */
#ifndef AEROLIN_GEN_CMODULE_H
#define AEROLIN_GEN_CMODULE_H

#include <stdio.h>

/* A generated model compiled and loaded from a private temporary directory. */
typedef struct aero_cmodule {
    char dir[512];           /* the temporary directory ("" if none) */
    void *handle;            /* dlopen handle, or NULL */
    const void *descriptor;  /* the model's `NAME_model` (an aerolin_model), or NULL */
    int use_cache;           /* set after aero_cmodule_open: compile through the cache (cache.h) */
    int has_entry_fd;        /* entry_fd is the loaded cache entry, open while it is loaded */
    int entry_fd;
} aero_cmodule;

/* Creates the temporary directory ($TMPDIR or /tmp, prefix "aerolin-<tag>-") to generate into.
 * Returns 0, or -1 after printing why to err ("who: ..."). */
int aero_cmodule_open(aero_cmodule *cm, const char *tag, const char *who, FILE *err);

/* Compiles dir/NAME.c with the C compiler cc (NULL or "": $CC, else the configured compiler) as
 * C99 into a shared object, loads it and finds NAME_model. With use_cache the object comes from
 * (or goes into) the compiled-model cache, keyed by everything in dir, the compiler and the flags;
 * a cache that cannot be used only warns, and the object is compiled into dir as without it.
 * Returns 0, or -1 after printing why. */
int aero_cmodule_load(aero_cmodule *cm, const char *name, const char *cc, const char *who,
                      FILE *err);

/* Unloads and removes the directory with what was generated into it. NULL-safe, idempotent. */
void aero_cmodule_close(aero_cmodule *cm);

#endif /* AEROLIN_GEN_CMODULE_H */
