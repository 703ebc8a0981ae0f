/* compile.c - `aerolin compile`: a model generated and compiled (through the compiled-model cache) into a shared object other programs load, e.g. the Python module. */
#define _XOPEN_SOURCE 700
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cache.h"
#include "cli.h"

const char cli_usage_compile[] =
    "usage: aerolin compile MODEL [-o FILE] [--print FIELD[,FIELD...]]\n"
    "\n"
    "Generates MODEL and compiles it, through the compiled-model cache as\n"
    "`aerolin linearize` does, into a shared object that exports the model's\n"
    "descriptor NAME_model (struct aerolin_model of aerolin_model.h) for a program\n"
    "to dlopen, as the Python module's aerolin.load() does. Prints the path of the\n"
    "shared object: without -o the cache entry itself (it stays until the cache\n"
    "evicts it; the cache's trailer after the object is ignored by the loader).\n"
    "  -o FILE           copy the shared object to FILE instead, atomically (a\n"
    "                    temporary file in FILE's directory renamed over FILE: on\n"
    "                    any error FILE is left as it was)\n"
    "  --print FIELDS    what to print, one line per field in the order given\n"
    "                    (default: path):\n"
    "                      name     the model name (the descriptor is name_model)\n"
    "                      path     the absolute path of the shared object\n"
    "                      symbol   the descriptor's symbol, name_model\n"
    "                      abi      the descriptor's ABI version\n"
    "                      unused   the parameters no equation or output uses,\n"
    "                               separated by spaces (an empty line if none)\n"
    "Exit status: 0; 1 if generating, compiling or writing FILE failed; 2 for a\n"
    "bad command line (also --no-cache without -o: there is no entry to print).\n";

enum { FIELD_NAME, FIELD_PATH, FIELD_SYMBOL, FIELD_ABI, FIELD_UNUSED };
static const char *const field_names[] = {"name", "path", "symbol", "abi", "unused"};
#define NFIELDS (sizeof field_names / sizeof field_names[0])
#define MAX_PRINT 16

typedef struct compile_args {
    const char *model, *out;
    int fields[MAX_PRINT], nfields;
} compile_args;

static int usage_error(const char *fmt, const char *arg)
{
    fputs("aerolin compile: ", stderr);
    fprintf(stderr, fmt, arg);
    fputs(" (see aerolin compile --help)\n", stderr);
    return CLI_EXIT_USAGE;
}

/* "name,path" into a->fields; 0 or CLI_EXIT_USAGE. */
static int parse_fields(compile_args *a, const char *text)
{
    const char *p = text;
    while (1) {
        size_t n = strcspn(p, ",");
        size_t k = 0;
        while (k < NFIELDS && (strlen(field_names[k]) != n || strncmp(p, field_names[k], n)))
            k++;
        if (k == NFIELDS)
            return usage_error("unknown --print field in '%s' (name, path, symbol, abi, unused)",
                               text);
        if (a->nfields == MAX_PRINT)
            return usage_error("too many --print fields in '%s'", text);
        a->fields[a->nfields++] = (int)k;
        if (!p[n])
            return 0;
        p += n + 1;
    }
}

static int parse_args(int argc, char **argv, compile_args *a)
{
    *a = (compile_args){0};
    for (int i = 0; i < argc; i++) {
        const char *opt = argv[i], *val = i + 1 < argc ? argv[i + 1] : NULL;
        if ((!strcmp(opt, "-o") || !strcmp(opt, "--output")) && val) {
            a->out = val;
            i++;
        } else if (!strcmp(opt, "--print") && val) {
            if (parse_fields(a, val))
                return CLI_EXIT_USAGE;
            i++;
        } else if (opt[0] == '-') {
            return usage_error("unknown or incomplete option '%s'", opt);
        } else if (!a->model) {
            a->model = opt;
        } else {
            return usage_error("more than one model given ('%s')", opt);
        }
    }
    if (!a->model)
        return usage_error("no model file given%s", "");
    if (a->out && !*a->out)
        return usage_error("-o needs a file name%s", "");
    if (!a->out && !cli_model_cache)
        return usage_error("--no-cache leaves no cache entry to print: give -o FILE%s", "");
    if (a->nfields == 0)
        a->fields[a->nfields++] = FIELD_PATH;
    return 0;
}

/* Copies the first size bytes of in to out. 0 or -1 (errno set). */
static int copy_bytes(int in, int out, long long size)
{
    char buf[65536];
    for (long long at = 0; at < size;) {
        size_t want = size - at < (long long)sizeof buf ? (size_t)(size - at) : sizeof buf;
        ssize_t got = pread(in, buf, want, (off_t)at);
        if (got <= 0) {
            if (got == 0)
                errno = EIO; /* the object shrank under us */
            return -1;
        }
        for (ssize_t done = 0; done < got;) {
            ssize_t w = write(out, buf + done, (size_t)(got - done));
            if (w < 0)
                return -1;
            done += w;
        }
        at += got;
    }
    return 0;
}

/* Writes the loaded model's shared object to path atomically: a temporary file next to it,
 * synced and renamed over it. The source is the cache entry (its bytes before the trailer) or
 * the object compiled into the temporary directory. 0, or CLI_EXIT_FAIL after saying why. */
static int write_object(const cli_model *lm, const char *name, const char *path)
{
    int in;
    long long size;
    if (lm->cm.has_entry_fd) {
        in = lm->cm.entry_fd;
        size = aero_cache_object_size(in);
    } else {
        char so[800];
        snprintf(so, sizeof so, "%s/%s.so", lm->cm.dir, name);
        struct stat st;
        in = open(so, O_RDONLY | O_CLOEXEC);
        size = in >= 0 && fstat(in, &st) == 0 ? (long long)st.st_size : -1;
    }
    if (in < 0 || size < 0) {
        fprintf(stderr, "aerolin compile: cannot read the compiled model: %s\n",
                in < 0 ? strerror(errno) : "not a shared object");
        if (in >= 0 && !lm->cm.has_entry_fd)
            close(in);
        return CLI_EXIT_FAIL;
    }
    size_t len = strlen(path);
    char *tmp = malloc(len + 16);
    if (!tmp) {
        fprintf(stderr, "aerolin compile: out of memory\n");
        if (!lm->cm.has_entry_fd)
            close(in);
        return CLI_EXIT_FAIL;
    }
    /* PATH.tmp-XXXXXX in the same directory, so the rename cannot cross file systems. */
    snprintf(tmp, len + 16, "%s.tmp-XXXXXX", path);
    int out = mkstemp(tmp);
    int rc = out < 0 ? -1 : 0;
    const char *what = "cannot create a temporary file next to it";
    if (rc == 0) {
        mode_t mask = umask(0);
        umask(mask);
        what = "cannot write it";
        rc = fchmod(out, 0755 & ~mask) != 0 || copy_bytes(in, out, size) != 0 || fsync(out) != 0
                 ? -1 : 0;
        if (close(out) != 0 && rc == 0)
            rc = -1;
        if (rc == 0 && rename(tmp, path) != 0) {
            what = "cannot rename the temporary file over it";
            rc = -1;
        }
        if (rc != 0)
            unlink(tmp);
    }
    if (rc != 0)
        fprintf(stderr, "aerolin compile: %s: %s: %s\n", path, what, strerror(errno));
    free(tmp);
    if (!lm->cm.has_entry_fd)
        close(in);
    return rc == 0 ? 0 : CLI_EXIT_FAIL;
}

/* The cache entry's path: what its descriptor, held open since it was verified, names. */
static int entry_path(const cli_model *lm, char *buf, size_t size)
{
    char link[64];
    snprintf(link, sizeof link, "/proc/self/fd/%d", lm->cm.entry_fd);
    ssize_t n = readlink(link, buf, size - 1);
    if (n < 0 || (size_t)n >= size - 1)
        return -1;
    buf[n] = '\0';
    return 0;
}

static void print_field(int field, const cli_model *lm, const char *path)
{
    const aerolin_model *m = lm->model;
    switch (field) {
    case FIELD_NAME: printf("%s\n", m->name); break;
    case FIELD_PATH: printf("%s\n", path); break;
    case FIELD_SYMBOL: printf("%s_model\n", m->name); break;
    case FIELD_ABI: printf("%d\n", m->abi_version); break;
    default:
        for (int k = 0; k < lm->nunused_params; k++)
            printf("%s%s", k ? " " : "", lm->unused_params[k]);
        putchar('\n');
    }
}

int cli_compile(int argc, char **argv)
{
    compile_args a;
    int rc = parse_args(argc, argv, &a);
    if (rc)
        return rc;
    cli_model lm = {.model = NULL};
    char path[PATH_MAX + 1];
    if ((rc = cli_load_model(a.model, &lm)))
        goto out;
    if (a.out) {
        if ((rc = write_object(&lm, lm.model->name, a.out)))
            goto out;
        if (!realpath(a.out, path)) {
            fprintf(stderr, "aerolin compile: %s: %s\n", a.out, strerror(errno));
            rc = CLI_EXIT_FAIL;
            goto out;
        }
    } else if (!lm.cm.has_entry_fd || entry_path(&lm, path, sizeof path) != 0) {
        /* The cache was refused (a warning above said why): the object is only temporary. */
        fprintf(stderr, "aerolin compile: the compiled-model cache is not in use, so there is no "
                        "entry to print: give -o FILE\n");
        rc = CLI_EXIT_FAIL;
        goto out;
    }
    for (int k = 0; k < a.nfields; k++)
        print_field(a.fields[k], &lm, path);
    if (fflush(stdout) != 0 || ferror(stdout)) {
        fprintf(stderr, "aerolin compile: cannot write to standard output\n");
        rc = CLI_EXIT_FAIL;
    }
out:
    cli_unload_model(&lm);
    return rc;
}
