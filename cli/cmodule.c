/* cmodule.c - compile generated model C into a shared object (through the compiled-model cache, or temporary) and load its descriptor. */
#define _POSIX_C_SOURCE 200809L
#include "cmodule.h"
#include "cache.h"

#include <dirent.h>
#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#ifndef AEROLIN_C_COMPILER
#define AEROLIN_C_COMPILER "cc"
#endif

int aero_cmodule_open(aero_cmodule *cm, const char *tag, const char *who, FILE *err)
{
    memset(cm, 0, sizeof *cm);
    const char *tmp = getenv("TMPDIR");
    if (!tmp || !*tmp || strlen(tmp) > 400)
        tmp = "/tmp";
    snprintf(cm->dir, sizeof cm->dir, "%s/aerolin-%s-XXXXXX", tmp, tag);
    if (!mkdtemp(cm->dir)) {
        fprintf(err, "%s: cannot create a temporary directory: %s\n", who, strerror(errno));
        cm->dir[0] = '\0';
        return -1;
    }
    return 0;
}

/* The compiler's flags, in one place: they are part of the cache key. */
static const char *const compile_flags[] = {"-std=c99", "-O1", "-fPIC", "-shared"};
#define NFLAGS (sizeof compile_flags / sizeof compile_flags[0])

static int run_compiler(const char *cc, const char *src, const char *so, const char *who,
                        FILE *err)
{
    fflush(NULL); /* the child must not flush the parent's buffers a second time */
    pid_t pid = fork();
    if (pid < 0)
        return -1;
    if (pid == 0) {
        const char *args[NFLAGS + 7];
        size_t n = 0;
        args[n++] = cc;
        for (size_t k = 0; k < NFLAGS; k++)
            args[n++] = compile_flags[k];
        args[n++] = "-o";
        args[n++] = so;
        args[n++] = src;
        args[n++] = "-lm";
        args[n] = NULL;
        execvp(cc, (char *const *)args);
        fprintf(err, "%s: cannot run the C compiler '%s': %s\n", who, cc, strerror(errno));
        _exit(127);
    }
    int status;
    if (waitpid(pid, &status, 0) < 0)
        return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/* dlopen and dlsym; `so` is a path, or a cache entry's descriptor as /proc/self/fd/N. */
static int load_object(aero_cmodule *cm, const char *so, const char *sym, const char *who, FILE *err)
{
    cm->handle = dlopen(so, RTLD_NOW | RTLD_LOCAL);
    if (!cm->handle) {
        fprintf(err, "%s: cannot load the compiled model: %s\n", who, dlerror());
        return -1;
    }
    cm->descriptor = dlsym(cm->handle, sym);
    if (!cm->descriptor) {
        fprintf(err, "%s: the compiled model has no symbol '%s'\n", who, sym);
        return -1;
    }
    return 0;
}

/* Loads the verified cache entry open on fd: through /proc/self/fd/N, so the file checked is the
 * file loaded whatever happens to its name. dlopen reuses an object already loaded under the same
 * name, so no name may come twice in a process: the descriptor stays open while the object is
 * loaded and is moved to a number no earlier entry had (a rising floor from 100). */
static int load_entry(aero_cmodule *cm, int fd, const char *sym, const char *who, FILE *err)
{
    static int next_floor = 100;
    int moved = fcntl(fd, F_DUPFD_CLOEXEC, next_floor);
    if (moved >= 0) {
        close(fd);
        fd = moved;
        next_floor = moved + 1;
    }
    char so[64];
    snprintf(so, sizeof so, "/proc/self/fd/%d", fd);
    cm->entry_fd = fd;
    cm->has_entry_fd = 1;
    return load_object(cm, so, sym, who, err);
}

/* The cached way: 0 loaded, -1 failed (said why), 1 the cache cannot be used (warned): compile
 * without it. */
static int load_cached(aero_cmodule *cm, const char *src, const char *cc, const char *sym,
                       const char *who, FILE *err)
{
    aero_cache c;
    char key[AERO_CACHE_KEY_HEX], tmp[1200];
    if (aero_cache_open(&c, who, err) != 0)
        return 1;
    char flags[256] = "";
    for (size_t k = 0; k < NFLAGS; k++)
        snprintf(flags + strlen(flags), sizeof flags - strlen(flags), "%s ", compile_flags[k]);
    snprintf(flags + strlen(flags), sizeof flags - strlen(flags), "-o SO SRC -lm");
    if (aero_cache_key(cm->dir, cc, flags, key) != 0) {
        aero_cache_close(&c);
        return 1; /* the compiler cannot be found: compiling without the cache says so */
    }
    int fd = aero_cache_find(&c, key), rc = 1;
    if (fd >= 0) {
        rc = load_entry(cm, fd, sym, who, err);
    } else if (fd == -1 && aero_cache_temp(&c, tmp, sizeof tmp) == 0) {
        if (run_compiler(cc, src, tmp, who, err) != 0) {
            aero_cache_discard(&c, tmp);
            fprintf(err, "%s: compiling the generated code with '%s' failed\n", who, cc);
            rc = -1;
        } else if ((fd = aero_cache_commit(&c, tmp, key)) >= 0) {
            rc = load_entry(cm, fd, sym, who, err);
        }
    }
    aero_cache_close(&c);
    return rc;
}

int aero_cmodule_load(aero_cmodule *cm, const char *name, const char *cc, const char *who,
                      FILE *err)
{
    char src[800], so[800], sym[300];
    snprintf(src, sizeof src, "%s/%s.c", cm->dir, name);
    snprintf(so, sizeof so, "%s/%s.so", cm->dir, name);
    snprintf(sym, sizeof sym, "%s_model", name);
    if (!cc || !*cc)
        cc = getenv("CC");
    if (!cc || !*cc)
        cc = AEROLIN_C_COMPILER;
    if (cm->use_cache) {
        int rc = load_cached(cm, src, cc, sym, who, err);
        if (rc <= 0)
            return rc;
    }
    if (run_compiler(cc, src, so, who, err) != 0) {
        fprintf(err, "%s: compiling the generated code with '%s' failed\n", who, cc);
        return -1;
    }
    return load_object(cm, so, sym, who, err);
}

void aero_cmodule_close(aero_cmodule *cm)
{
    if (!cm)
        return;
    if (cm->handle)
        dlclose(cm->handle);
    cm->handle = NULL;
    cm->descriptor = NULL;
    if (cm->has_entry_fd)
        close(cm->entry_fd);
    cm->has_entry_fd = 0;
    if (!cm->dir[0])
        return;
    DIR *dp = opendir(cm->dir);
    if (dp) {
        struct dirent *e;
        char path[1100];
        while ((e = readdir(dp))) {
            if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) {
                snprintf(path, sizeof path, "%s/%s", cm->dir, e->d_name);
                unlink(path);
            }
        }
        closedir(dp);
    }
    rmdir(cm->dir);
    cm->dir[0] = '\0';
}
