/* cache.h - the compiled-model cache: shared objects of generated models kept by the SHA-256 of their sources, compiler and flags.
 *
 * Where: $AEROLIN_CACHE_DIR, else $XDG_CACHE_HOME/aerolin, else $HOME/.cache/aerolin (created 0700).
 * An entry is one file KEY.so: the shared object followed by a trailer (CACHE_TRAILER_LEN bytes)
 * recording the key and the SHA-256 and size of the bytes before it, so a single rename publishes
 * both. The cache holds code that gets loaded, so it is trusted only as far as these checks go:
 * the directory and the entry belong to the effective user and are writable by nobody else, the
 * entry is not a symlink (opened with O_NOFOLLOW, checked with fstat on that descriptor and loaded
 * through /proc/self/fd/N, so what was checked is what is loaded), its trailer names the key looked
 * for and its bytes hash to the recorded SHA-256. A corrupt entry (truncated, wrong hash) is
 * rebuilt; a refused one (permissions, owner, symlink) is left alone and the model is compiled
 * without the cache. Writes go to a temporary file in the cache directory renamed into place, so
 * concurrent processes never see a torn entry. Bounded by $AEROLIN_CACHE_MAX_MB (default 200):
 * after each insertion the least recently used entries (oldest mtime; a hit touches it) go.
 * $AEROLIN_CACHE_DEBUG=1 prints one line per hit, miss and eviction on stderr. docs/cli.md. */
#ifndef AEROLIN_CLI_CACHE_H
#define AEROLIN_CLI_CACHE_H

#include <stdio.h>

#define AERO_CACHE_KEY_HEX 65 /* 64 hex digits and the NUL */

typedef struct aero_cache {
    int dirfd;      /* the verified cache directory, or -1 */
    char dir[1024]; /* its path */
    const char *who;
    FILE *err;
    int debug; /* $AEROLIN_CACHE_DEBUG */
} aero_cache;

/* Opens (creating it 0700 if missing) and checks the cache directory. Returns 0, or -1 after
 * warning on err (once per process) that the cache is not used and why. */
int aero_cache_open(aero_cache *c, const char *who, FILE *err);
void aero_cache_close(aero_cache *c);

/* The key: SHA-256 over a format tag, the compiler's identity (its resolved real path, size,
 * mtime, inode: a changed or different compiler is a different key), the flags, and the name,
 * size and bytes of every file in srcdir (what the generator wrote: NAME.c and the headers it
 * includes), in name order. Returns 0, or -1 if the compiler or a file cannot be read. */
int aero_cache_key(const char *srcdir, const char *cc, const char *flags, char key[AERO_CACHE_KEY_HEX]);

/* Looks the key up. Returns a read-only descriptor of a verified entry (touched: now most recently
 * used), -1 when there is none or it was corrupt (rebuild it), -2 when the entry was refused
 * (warned: compile without the cache). */
int aero_cache_find(aero_cache *c, const char *key);

/* Creates an empty temporary file in the cache directory for the compiler to write, its path in
 * path. Returns 0 or -1 (warned). */
int aero_cache_temp(aero_cache *c, char *path, size_t size);

/* Publishes the compiled temporary file as the key's entry (trailer appended, renamed into place)
 * and evicts what is over the bound. Returns a descriptor of the entry to load, or -1 (warned; the
 * temporary file is removed). */
int aero_cache_commit(aero_cache *c, const char *tmp_path, const char *key);

/* Removes a temporary file that did not become an entry. */
void aero_cache_discard(aero_cache *c, const char *tmp_path);

/* The size of the shared object in the entry open on fd (a descriptor aero_cache_find or
 * aero_cache_commit returned): the bytes before its trailer. -1 if fd holds no trailer. For
 * copying the object out (aerolin compile -o). */
long long aero_cache_object_size(int fd);

#endif /* AEROLIN_CLI_CACHE_H */
