/* cache.c - the compiled-model cache (cache.h): key, verified lookup, atomic insertion, LRU eviction. */
#define _GNU_SOURCE /* O_CLOEXEC, O_NOFOLLOW, mkostemps, fdopendir, futimens */
#include "cache.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <nettle/sha2.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "aerolin.h"

/* The trailer after the shared object's bytes: tag, key, SHA-256 of the bytes before it, their size. */
#define TRAILER_TAG "AEROLIN-CACHE-1 "
#define TRAILER_LEN (sizeof TRAILER_TAG - 1 + 64 + 1 + 64 + 1 + 20 + 1)
#define DEFAULT_MAX_MB 200.0
#define STALE_TEMP_SECONDS 3600 /* a temporary file this old was left by a killed process */

static int warned; /* the cache-not-used warning is printed once per process */

static void warn(aero_cache *c, const char *fmt, const char *a, const char *b)
{
    if (warned++)
        return;
    fprintf(c->err, "%s: warning: the compiled-model cache ", c->who);
    fprintf(c->err, fmt, a, b);
    fprintf(c->err, "; compiling without it\n");
}

static void hex(const uint8_t *d, size_t n, char *out)
{
    for (size_t k = 0; k < n; k++)
        snprintf(out + 2 * k, 3, "%02x", d[k]);
}

/* ---- the directory ------------------------------------------------------------------------ */

/* mkdir -p with mode 0700 for every directory it creates. */
static int make_dirs(const char *path)
{
    char buf[1024];
    if (snprintf(buf, sizeof buf, "%s", path) >= (int)sizeof buf)
        return -1;
    for (char *p = buf + 1; *p; p++) {
        if (*p != '/')
            continue;
        *p = '\0';
        if (mkdir(buf, 0700) != 0 && errno != EEXIST)
            return -1;
        *p = '/';
    }
    return mkdir(buf, 0700) != 0 && errno != EEXIST ? -1 : 0;
}

static int cache_path(char *out, size_t size)
{
    const char *dir = getenv("AEROLIN_CACHE_DIR");
    if (dir && *dir)
        return snprintf(out, size, "%s", dir) < (int)size ? 0 : -1;
    const char *xdg = getenv("XDG_CACHE_HOME");
    if (xdg && xdg[0] == '/') /* the XDG spec: a relative value is to be ignored */
        return snprintf(out, size, "%s/aerolin", xdg) < (int)size ? 0 : -1;
    const char *home = getenv("HOME");
    if (!home || !*home)
        return -1;
    return snprintf(out, size, "%s/.cache/aerolin", home) < (int)size ? 0 : -1;
}

/* Owned by the effective user and writable by nobody else: what may hold code we load. */
static const char *untrusted(const struct stat *st)
{
    if (st->st_uid != geteuid())
        return "is owned by another user";
    if (st->st_mode & (S_IWGRP | S_IWOTH))
        return "is group- or world-writable";
    return NULL;
}

int aero_cache_open(aero_cache *c, const char *who, FILE *err)
{
    memset(c, 0, sizeof *c);
    c->dirfd = -1;
    c->who = who;
    c->err = err;
    const char *dbg = getenv("AEROLIN_CACHE_DEBUG");
    c->debug = dbg && *dbg && strcmp(dbg, "0");
    if (cache_path(c->dir, sizeof c->dir) != 0) {
        warn(c, "has no directory (%s%s)", "set AEROLIN_CACHE_DIR, XDG_CACHE_HOME or HOME", "");
        return -1;
    }
    if (make_dirs(c->dir) != 0) {
        warn(c, "directory %s cannot be created: %s", c->dir, strerror(errno));
        return -1;
    }
    c->dirfd = open(c->dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    struct stat st;
    if (c->dirfd < 0 || fstat(c->dirfd, &st) != 0) {
        warn(c, "directory %s cannot be opened: %s", c->dir, strerror(errno));
        aero_cache_close(c);
        return -1;
    }
    const char *why = untrusted(&st);
    if (!why && access(c->dir, W_OK) != 0)
        why = "is not writable";
    if (why) {
        warn(c, "directory %s %s", c->dir, why);
        aero_cache_close(c);
        return -1;
    }
    return 0;
}

void aero_cache_close(aero_cache *c)
{
    if (c->dirfd >= 0)
        close(c->dirfd);
    c->dirfd = -1;
}

/* ---- the key ------------------------------------------------------------------------------- */

/* The compiler as execvp would find it, resolved to its real file. */
static int resolve_compiler(const char *cc, char *real)
{
    if (strchr(cc, '/'))
        return realpath(cc, real) ? 0 : -1;
    const char *path = getenv("PATH");
    if (!path)
        path = "/usr/bin:/bin";
    while (*path) {
        size_t n = strcspn(path, ":");
        char cand[PATH_MAX];
        if (snprintf(cand, sizeof cand, "%.*s/%s", (int)n, n ? path : ".", cc) < (int)sizeof cand &&
            access(cand, X_OK) == 0 && realpath(cand, real))
            return 0;
        path += n;
        if (*path == ':')
            path++;
    }
    return -1;
}

static int cmp_names(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

static void hash_field(struct sha256_ctx *ctx, const char *s)
{
    sha256_update(ctx, strlen(s) + 1, (const uint8_t *)s); /* with its NUL: fields cannot run together */
}

/* name, size and bytes of srcdir/name into the hash. */
static int hash_file(struct sha256_ctx *ctx, const char *srcdir, const char *name)
{
    char path[PATH_MAX];
    snprintf(path, sizeof path, "%s/%s", srcdir, name);
    FILE *f = fopen(path, "rb");
    if (!f)
        return -1;
    struct stat st;
    char size[32];
    int rc = fstat(fileno(f), &st) == 0 && S_ISREG(st.st_mode) ? 0 : -1;
    snprintf(size, sizeof size, "%lld", (long long)st.st_size);
    hash_field(ctx, name);
    hash_field(ctx, size);
    uint8_t buf[65536];
    size_t n;
    while (rc == 0 && (n = fread(buf, 1, sizeof buf, f)) > 0)
        sha256_update(ctx, n, buf);
    if (ferror(f))
        rc = -1;
    fclose(f);
    return rc;
}

int aero_cache_key(const char *srcdir, const char *cc, const char *flags, char key[AERO_CACHE_KEY_HEX])
{
    char real[PATH_MAX], id[PATH_MAX + 128];
    struct stat st;
    if (resolve_compiler(cc, real) != 0 || stat(real, &st) != 0)
        return -1;
    snprintf(id, sizeof id, "%s size=%lld mtime=%lld.%09ld dev=%llu ino=%llu", real,
             (long long)st.st_size, (long long)st.st_mtim.tv_sec, st.st_mtim.tv_nsec,
             (unsigned long long)st.st_dev, (unsigned long long)st.st_ino);
    struct sha256_ctx ctx;
    sha256_init(&ctx);
    hash_field(&ctx, "aerolin compiled-model cache 1");
    hash_field(&ctx, id);
    hash_field(&ctx, flags);
    DIR *dp = opendir(srcdir);
    if (!dp)
        return -1;
    char **names = NULL;
    size_t n = 0;
    int rc = 0;
    struct dirent *e;
    while (rc == 0 && (e = readdir(dp))) {
        if (e->d_name[0] == '.')
            continue;
        char **grown = realloc(names, (n + 1) * sizeof *names);
        if (!grown || !(grown[n] = strdup(e->d_name)))
            rc = -1;
        if (grown)
            names = grown;
        if (rc == 0)
            n++;
    }
    closedir(dp);
    if (n)
        qsort(names, n, sizeof *names, cmp_names);
    for (size_t k = 0; k < n; k++) {
        if (rc == 0 && hash_file(&ctx, srcdir, names[k]) != 0)
            rc = -1;
        free(names[k]);
    }
    free(names);
    uint8_t d[SHA256_DIGEST_SIZE];
    sha256_digest(&ctx, sizeof d, d);
    hex(d, sizeof d, key);
    return rc;
}

/* ---- entries ------------------------------------------------------------------------------- */

/* SHA-256 of the first n bytes of fd, as hex. */
static int hash_fd(int fd, off_t n, char out[65])
{
    struct sha256_ctx ctx;
    sha256_init(&ctx);
    uint8_t buf[65536];
    off_t at = 0;
    while (at < n) {
        size_t want = (size_t)(n - at < (off_t)sizeof buf ? n - at : (off_t)sizeof buf);
        ssize_t got = pread(fd, buf, want, at);
        if (got <= 0)
            return -1;
        sha256_update(&ctx, (size_t)got, buf);
        at += got;
    }
    uint8_t d[SHA256_DIGEST_SIZE];
    sha256_digest(&ctx, sizeof d, d);
    hex(d, sizeof d, out);
    return 0;
}

/* Reads and checks the trailer of an entry of size `size`: 0 if it records `key` and its bytes hash
 * to what it records. */
static int entry_intact(int fd, off_t size, const char *key)
{
    char t[TRAILER_LEN + 1], sha[65], got[65];
    if (size < (off_t)TRAILER_LEN || pread(fd, t, TRAILER_LEN, size - (off_t)TRAILER_LEN) != (ssize_t)TRAILER_LEN)
        return -1;
    t[TRAILER_LEN] = '\0';
    const size_t tag = sizeof TRAILER_TAG - 1;
    if (memcmp(t, TRAILER_TAG, tag) || memcmp(t + tag, key, 64) || t[tag + 64] != ' ' ||
        t[tag + 129] != ' ' || t[TRAILER_LEN - 1] != '\n')
        return -1;
    memcpy(sha, t + tag + 65, 64);
    sha[64] = '\0';
    char *end;
    long long body = strtoll(t + tag + 130, &end, 10);
    if (end != t + TRAILER_LEN - 1 || body != (long long)(size - (off_t)TRAILER_LEN))
        return -1;
    return hash_fd(fd, (off_t)body, got) == 0 && !strcmp(got, sha) ? 0 : -1;
}

long long aero_cache_object_size(int fd)
{
    struct stat st;
    char tag[sizeof TRAILER_TAG - 1];
    if (fstat(fd, &st) != 0 || st.st_size < (off_t)TRAILER_LEN ||
        pread(fd, tag, sizeof tag, st.st_size - (off_t)TRAILER_LEN) != (ssize_t)sizeof tag ||
        memcmp(tag, TRAILER_TAG, sizeof tag))
        return -1;
    return (long long)(st.st_size - (off_t)TRAILER_LEN);
}

int aero_cache_find(aero_cache *c, const char *key)
{
    char name[80];
    snprintf(name, sizeof name, "%s.so", key);
    int fd = openat(c->dirfd, name, O_RDONLY | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0) {
        if (errno == ENOENT) {
            if (c->debug)
                fprintf(c->err, "%s: model cache miss %s\n", c->who, key);
            return -1;
        }
        warn(c, "entry %s cannot be opened: %s", name,
             errno == ELOOP ? "it is a symbolic link" : strerror(errno));
        return -2;
    }
    struct stat st;
    const char *why = fstat(fd, &st) != 0 ? "cannot be examined"
                      : !S_ISREG(st.st_mode) ? "is not a regular file"
                                             : untrusted(&st);
    if (why) {
        close(fd);
        warn(c, "entry %s %s", name, why);
        return -2;
    }
    if (entry_intact(fd, st.st_size, key) != 0) {
        close(fd);
        fprintf(c->err, "%s: warning: the compiled-model cache entry %s/%s is corrupt; rebuilding it\n",
                c->who, c->dir, name);
        return -1;
    }
    futimens(fd, NULL); /* most recently used now */
    if (c->debug)
        fprintf(c->err, "%s: model cache hit %s\n", c->who, key);
    return fd;
}

int aero_cache_temp(aero_cache *c, char *path, size_t size)
{
    if (snprintf(path, size, "%s/tmp-%ld-XXXXXX.so", c->dir, (long)getpid()) >= (int)size) {
        warn(c, "directory %s%s: its path is too long", c->dir, "");
        return -1;
    }
    int fd = mkostemps(path, 3, O_CLOEXEC);
    if (fd < 0) {
        warn(c, "directory %s: cannot create a file in it: %s", c->dir, strerror(errno));
        return -1;
    }
    close(fd);
    return 0;
}

void aero_cache_discard(aero_cache *c, const char *tmp_path)
{
    const char *base = strrchr(tmp_path, '/');
    unlinkat(c->dirfd, base ? base + 1 : tmp_path, 0);
}

/* ---- eviction ------------------------------------------------------------------------------ */

typedef struct entry_age {
    char name[80];
    struct timespec used;
    off_t size;
} entry_age;

static int older_first(const void *a, const void *b)
{
    const entry_age *x = a, *y = b;
    if (x->used.tv_sec != y->used.tv_sec)
        return x->used.tv_sec < y->used.tv_sec ? -1 : 1;
    return x->used.tv_nsec < y->used.tv_nsec ? -1 : x->used.tv_nsec > y->used.tv_nsec;
}

static int is_entry_name(const char *n)
{
    return strlen(n) == 67 && strspn(n, "0123456789abcdef") == 64 && !strcmp(n + 64, ".so");
}

static double max_bytes(aero_cache *c)
{
    const char *env = getenv("AEROLIN_CACHE_MAX_MB");
    double mb = DEFAULT_MAX_MB;
    if (env && *env && (aerolin_parse_number(env, &mb) != AEROLIN_OK || !(mb >= 0))) {
        fprintf(c->err, "%s: warning: AEROLIN_CACHE_MAX_MB='%s' is not a size in MB; using %g\n",
                c->who, env, DEFAULT_MAX_MB);
        mb = DEFAULT_MAX_MB;
    }
    return mb * 1024.0 * 1024.0;
}

/* Removes the least recently used entries until the rest fit the bound (the entry `keep`, just
 * made, always stays), and temporary files a killed process left. */
static void evict(aero_cache *c, const char *keep)
{
    int fd = dup(c->dirfd);
    DIR *dp = fd >= 0 ? fdopendir(fd) : NULL;
    if (!dp) {
        if (fd >= 0)
            close(fd);
        return;
    }
    rewinddir(dp);
    entry_age *all = NULL;
    size_t n = 0, cap = 0;
    double total = 0;
    time_t now = time(NULL);
    struct dirent *e;
    while ((e = readdir(dp))) {
        struct stat st;
        if (fstatat(c->dirfd, e->d_name, &st, AT_SYMLINK_NOFOLLOW) != 0 || !S_ISREG(st.st_mode))
            continue;
        if (!strncmp(e->d_name, "tmp-", 4) && now - st.st_mtime > STALE_TEMP_SECONDS) {
            unlinkat(c->dirfd, e->d_name, 0);
            continue;
        }
        if (!is_entry_name(e->d_name))
            continue;
        if (n == cap) {
            entry_age *grown = realloc(all, (cap = cap ? 2 * cap : 64) * sizeof *all);
            if (!grown)
                break;
            all = grown;
        }
        memcpy(all[n].name, e->d_name, 68); /* is_entry_name: 67 characters and the NUL */
        all[n].used = st.st_mtim;
        all[n].size = st.st_size;
        total += (double)st.st_size;
        n++;
    }
    closedir(dp);
    double bound = max_bytes(c);
    if (n > 1)
        qsort(all, n, sizeof *all, older_first);
    for (size_t k = 0; k < n && total > bound; k++) {
        if (!strncmp(all[k].name, keep, 64))
            continue;
        if (unlinkat(c->dirfd, all[k].name, 0) == 0 || errno == ENOENT) {
            total -= (double)all[k].size;
            if (c->debug)
                fprintf(c->err, "%s: model cache evicted %.64s\n", c->who, all[k].name);
        }
    }
    free(all);
}

/* ---- insertion ----------------------------------------------------------------------------- */

int aero_cache_commit(aero_cache *c, const char *tmp_path, const char *key)
{
    /* Through the directory descriptor checked at open: the file must be in that directory. */
    const char *base = strrchr(tmp_path, '/');
    base = base ? base + 1 : tmp_path;
    int fd = openat(c->dirfd, base, O_RDWR | O_NOFOLLOW | O_CLOEXEC);
    struct stat st;
    char sha[65], trailer[TRAILER_LEN + 1], name[80];
    /* The compiler made the file under the umask (perhaps group-writable): keep it to the user. */
    if (fd < 0 || fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || st.st_uid != geteuid() ||
        fchmod(fd, 0700) != 0 || hash_fd(fd, st.st_size, sha) != 0)
        goto fail;
    snprintf(trailer, sizeof trailer, "%s%s %s %020lld\n", TRAILER_TAG, key, sha, (long long)st.st_size);
    if (pwrite(fd, trailer, TRAILER_LEN, st.st_size) != (ssize_t)TRAILER_LEN)
        goto fail;
    snprintf(name, sizeof name, "%s.so", key);
    if (renameat(c->dirfd, base, c->dirfd, name) != 0)
        goto fail;
    if (c->debug)
        fprintf(c->err, "%s: model cache stored %s\n", c->who, key);
    evict(c, key);
    return fd;
fail:
    warn(c, "entry for %s cannot be written: %s", key, strerror(errno ? errno : EIO));
    if (fd >= 0)
        close(fd);
    unlinkat(c->dirfd, base, 0);
    return -1;
}
