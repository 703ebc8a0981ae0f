/* cmodule.c - compile generated model C into a temporary shared object and load its descriptor. */
#define _POSIX_C_SOURCE 200809L
#include "cmodule.h"

#include <dirent.h>
#include <dlfcn.h>
#include <errno.h>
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

static int run_compiler(const char *cc, const char *src, const char *so, const char *who,
                        FILE *err)
{
    fflush(NULL); /* the child must not flush the parent's buffers a second time */
    pid_t pid = fork();
    if (pid < 0)
        return -1;
    if (pid == 0) {
        execlp(cc, cc, "-std=c99", "-O1", "-fPIC", "-shared", "-o", so, src, "-lm", (char *)NULL);
        fprintf(err, "%s: cannot run the C compiler '%s': %s\n", who, cc, strerror(errno));
        _exit(127);
    }
    int status;
    if (waitpid(pid, &status, 0) < 0)
        return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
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
    if (run_compiler(cc, src, so, who, err) != 0) {
        fprintf(err, "%s: compiling the generated code with '%s' failed\n", who, cc);
        return -1;
    }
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

void aero_cmodule_close(aero_cmodule *cm)
{
    if (!cm)
        return;
    if (cm->handle)
        dlclose(cm->handle);
    cm->handle = NULL;
    cm->descriptor = NULL;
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
