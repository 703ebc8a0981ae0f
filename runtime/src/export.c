/* export.c - aerolin_document_write: format names, document checks and the atomic write (temporary, fsync, rename). */
#define _POSIX_C_SOURCE 200809L
#include "export_internal.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

/* Longest table name: MATLAB's namelengthmax (63) less the longest suffix, "_description". */
#define NAME_MAX_LEN 51
#define VAR_MAX 80

static const char *const FORMAT_NAMES[] = {"text", "json", "csv", "m", "mat"};

int aerolin_format_parse(const char *text, int *format)
{
    if (!text || !format)
        return AEROLIN_ERR_ARGUMENT;
    for (int f = 0; f < (int)(sizeof FORMAT_NAMES / sizeof *FORMAT_NAMES); f++)
        if (strcmp(text, FORMAT_NAMES[f]) == 0) {
            *format = f;
            return AEROLIN_OK;
        }
    return AEROLIN_ERR_VALUE;
}

const char *aerolin_format_name(int format)
{
    if (format < 0 || format >= (int)(sizeof FORMAT_NAMES / sizeof *FORMAT_NAMES))
        return "unknown";
    return FORMAT_NAMES[format];
}

static int fail(char *err, size_t errlen, int status, const char *fmt, ...) RT_PRINTF(4, 5);
static int fail(char *err, size_t errlen, int status, const char *fmt, ...)
{
    if (err && errlen) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err, errlen, fmt, ap);
        va_end(ap);
    }
    return status;
}

/* ---- checks ---- */

/* Words MATLAB or Octave will not take as a variable name. */
static int is_keyword(const char *s)
{
    static const char *const words[] = {
        "break", "case", "catch", "classdef", "continue", "do", "else", "elseif", "end",
        "end_try_catch", "end_unwind_protect", "endclassdef", "endenumeration", "endevents",
        "endfor", "endfunction", "endif", "endmethods", "endparfor", "endproperties",
        "endspmd", "endswitch", "endwhile", "enumeration", "events", "for", "function",
        "global", "if", "methods", "otherwise", "parfor", "persistent", "properties",
        "return", "spmd", "switch", "try", "until", "unwind_protect",
        "unwind_protect_cleanup", "while"};
    for (size_t k = 0; k < sizeof words / sizeof *words; k++)
        if (strcmp(s, words[k]) == 0)
            return 1;
    return 0;
}

static int is_identifier(const char *s)
{
    size_t n = strlen(s);
    if (n == 0 || n > NAME_MAX_LEN || !((s[0] >= 'A' && s[0] <= 'Z') || (s[0] >= 'a' && s[0] <= 'z')))
        return 0;
    for (size_t i = 1; i < n; i++)
        if (!((s[i] >= 'A' && s[i] <= 'Z') || (s[i] >= 'a' && s[i] <= 'z') ||
              (s[i] >= '0' && s[i] <= '9') || s[i] == '_'))
            return 0;
    return 1;
}

/* 0, or the first control character's position + 1 (text of a file's line must stay one line). */
static size_t control_at(const char *s)
{
    for (size_t i = 0; s && s[i]; i++)
        if ((unsigned char)s[i] < 0x20 || s[i] == 0x7f)
            return i + 1;
    return 0;
}

static int check_strings(const char *table, const char *what, const char *const *s, int n,
                         char *err, size_t errlen)
{
    for (int i = 0; s && i < n; i++)
        if (control_at(s[i]))
            return fail(err, errlen, AEROLIN_ERR_VALUE,
                        "table %s: %s %d has a control character", table, what, i + 1);
    return AEROLIN_OK;
}

static int check_table(const aerolin_table *t, char *err, size_t errlen)
{
    if (!t->name)
        return fail(err, errlen, AEROLIN_ERR_ARGUMENT, "a table without a name");
    if (!is_identifier(t->name) || is_keyword(t->name))
        return fail(err, errlen, AEROLIN_ERR_VALUE,
                    "table name '%.80s' is not a variable name: [A-Za-z][A-Za-z0-9_]*, at most %d "
                    "characters, no MATLAB keyword", t->name, NAME_MAX_LEN);
    if (t->rows < 0 || t->cols < 0 || (t->cols > 0 && t->rows > INT_MAX / t->cols))
        return fail(err, errlen, AEROLIN_ERR_ARGUMENT, "table %s: bad size %d x %d", t->name,
                    t->rows, t->cols);
    if (!t->data && t->rows > 0 && t->cols > 0)
        return fail(err, errlen, AEROLIN_ERR_ARGUMENT, "table %s: no data", t->name);
    if (control_at(t->description))
        return fail(err, errlen, AEROLIN_ERR_VALUE, "table %s: the description has a control "
                    "character", t->name);
    int s;
    if ((s = check_strings(t->name, "row name", t->row_names, t->rows, err, errlen)) ||
        (s = check_strings(t->name, "row unit", t->row_units, t->rows, err, errlen)) ||
        (s = check_strings(t->name, "column name", t->col_names, t->cols, err, errlen)) ||
        (s = check_strings(t->name, "column unit", t->col_units, t->cols, err, errlen)))
        return s;
    return AEROLIN_OK;
}

/* The variables the .m and .mat define, each once: "aerolin_model", "A", "A_row_names", ... */
static int check_variables(const aerolin_document *doc, char *err, size_t errlen)
{
    static const char *const suffixes[] = {"", "_description", "_row_names", "_col_names",
                                           "_row_units", "_col_units"};
    const int ns = (int)(sizeof suffixes / sizeof *suffixes);
    for (int a = 0; a < doc->ntables; a++) {
        const char *na = doc->tables[a].name;
        if (strncmp(na, "aerolin_", 8) == 0)
            return fail(err, errlen, AEROLIN_ERR_VALUE,
                        "table name '%s': names starting aerolin_ are the document's own", na);
        if (strcmp(na, "sys") == 0 && rt_export_has_abcd(doc))
            return fail(err, errlen, AEROLIN_ERR_VALUE,
                        "table name 'sys': the .m defines sys = ss(A, B, C, D)");
        for (int b = 0; b <= a; b++)
            for (int i = 0; i < ns; i++)
                for (int j = 0; j < ns; j++) {
                    char va[VAR_MAX], vb[VAR_MAX];
                    if (a == b && i == j)
                        continue;
                    snprintf(va, sizeof va, "%s%s", na, suffixes[i]);
                    snprintf(vb, sizeof vb, "%s%s", doc->tables[b].name, suffixes[j]);
                    if (strcmp(va, vb) == 0)
                        return fail(err, errlen, AEROLIN_ERR_VALUE,
                                    "two variables named %s (tables %s and %s)", va,
                                    doc->tables[b].name, na);
                }
    }
    return AEROLIN_OK;
}

static int check_document(const aerolin_document *doc, char *err, size_t errlen)
{
    if (doc->ntables < 0 || (doc->ntables > 0 && !doc->tables))
        return fail(err, errlen, AEROLIN_ERR_ARGUMENT, "bad table list (%d tables)", doc->ntables);
    if (control_at(doc->model) || control_at(doc->kind))
        return fail(err, errlen, AEROLIN_ERR_VALUE, "the model or kind has a control character");
    for (int t = 0; t < doc->ntables; t++) {
        int s = check_table(&doc->tables[t], err, errlen);
        if (s)
            return s;
    }
    return check_variables(doc, err, errlen);
}

/* ---- writing ---- */

static void write_text(const aerolin_document *doc, int format, FILE *out)
{
    switch (format) {
    case AEROLIN_FORMAT_TEXT: rt_export_text(doc, out); break;
    case AEROLIN_FORMAT_JSON: rt_export_json(doc, out); break;
    case AEROLIN_FORMAT_CSV: rt_export_csv(doc, out); break;
    default: rt_export_m(doc, out); break;
    }
}

/* Creates DIR/.BASE.XXXXXX (exclusive; mode 0666 less the umask, as the file would get) and
 * returns its descriptor, the name in tmp; -1 with errno on failure. */
static int create_temporary(const char *path, char *tmp, size_t size)
{
    const char *slash = strrchr(path, '/');
    int dirlen = slash ? (int)(slash - path + 1) : 0;
    const char *base = slash ? slash + 1 : path;
    struct timespec ts;
    timespec_get(&ts, TIME_UTC);
    unsigned long seed = (unsigned long)ts.tv_nsec ^ ((unsigned long)getpid() << 16) ^
                         (unsigned long)(size_t)tmp;
    for (int attempt = 0; attempt < 100; attempt++) {
        seed = seed * 6364136223846793005UL + 1442695040888963407UL;
        int n = snprintf(tmp, size, "%.*s.%s.%06lx", dirlen, path, base, (seed >> 20) & 0xffffff);
        if (n < 0 || (size_t)n >= size) {
            errno = ENAMETOOLONG;
            return -1;
        }
        int fd = open(tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd >= 0 || errno != EEXIST)
            return fd;
    }
    return -1;
}

/* fsync of a file by name (matio closed its own stream) and of path's directory, so the
 * rename is durable too. */
static int sync_path(const char *path)
{
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        return -1;
    int r = fsync(fd);
    int e = errno;
    close(fd);
    errno = e;
    return r;
}

static void sync_directory(const char *path)
{
    char dir[PATH_MAX];
    const char *slash = strrchr(path, '/');
    if (!slash)
        snprintf(dir, sizeof dir, ".");
    else if (slash == path)
        snprintf(dir, sizeof dir, "/");
    else
        snprintf(dir, sizeof dir, "%.*s", (int)(slash - path), path);
    int fd = open(dir, O_RDONLY | O_CLOEXEC);
    if (fd >= 0) {
        fsync(fd); /* best effort: the data is in place and synced already */
        close(fd);
    }
}

/* The temporary's content: fill through a stream, or (doc given) matio by name. */
static int fill_temporary(const aerolin_document *doc, rt_fill_stream fill, void *ud, int fd,
                          const char *tmp, char *err, size_t errlen)
{
    if (doc) {
        close(fd);
        int s = rt_export_mat(doc, tmp, err, errlen);
        if (s)
            return s;
        if (sync_path(tmp) != 0)
            return fail(err, errlen, AEROLIN_ERR_IO, "cannot sync %s: %s", tmp, strerror(errno));
        return AEROLIN_OK;
    }
    FILE *out = fdopen(fd, "w");
    if (!out) {
        int e = errno;
        close(fd);
        return fail(err, errlen, AEROLIN_ERR_IO, "cannot write %s: %s", tmp, strerror(e));
    }
    fill(ud, out);
    int bad = fflush(out) != 0 || ferror(out) || fsync(fileno(out)) != 0;
    int e = errno;
    if (fclose(out) != 0 && !bad) {
        bad = 1;
        e = errno;
    }
    if (bad)
        return fail(err, errlen, AEROLIN_ERR_IO, "cannot write %s: %s", tmp, strerror(e));
    return AEROLIN_OK;
}

/* path atomically: the .mat of doc, or (doc NULL) what fill writes. */
static int write_file(const aerolin_document *doc, rt_fill_stream fill, void *ud, const char *path,
                      char *err, size_t errlen)
{
    /* The rename would replace whatever path is: a device (/dev/null), a FIFO or a socket
     * would become a regular file. Only a regular file (or nothing) is replaced. */
    struct stat st;
    if (lstat(path, &st) == 0 && !S_ISREG(st.st_mode))
        return fail(err, errlen, AEROLIN_ERR_IO,
                    "%s exists and is not a regular file: not replaced (stdout: -o - or no -o)",
                    path);
    char tmp[PATH_MAX];
    int fd = create_temporary(path, tmp, sizeof tmp);
    if (fd < 0)
        return fail(err, errlen, AEROLIN_ERR_IO, "cannot create a file next to %s: %s", path,
                    strerror(errno));
    int s = fill_temporary(doc, fill, ud, fd, tmp, err, errlen);
    if (s == AEROLIN_OK && rename(tmp, path) != 0)
        s = fail(err, errlen, AEROLIN_ERR_IO, "cannot rename %s to %s: %s", tmp, path,
                 strerror(errno));
    if (s != AEROLIN_OK) {
        unlink(tmp);
        return s;
    }
    sync_directory(path);
    return AEROLIN_OK;
}

int rt_write_atomic(const char *path, rt_fill_stream fill, void *ud, char *err, size_t errlen)
{
    return write_file(NULL, fill, ud, path, err, errlen);
}

typedef struct text_job {
    const aerolin_document *doc;
    int format;
} text_job;

static void fill_text(void *ud, FILE *out)
{
    const text_job *j = ud;
    write_text(j->doc, j->format, out);
}

int aerolin_document_write(const aerolin_document *doc, int format, const char *path, char *err,
                           size_t errlen)
{
    if (err && errlen)
        err[0] = '\0';
    if (!doc)
        return fail(err, errlen, AEROLIN_ERR_ARGUMENT, "no document");
    if (format < AEROLIN_FORMAT_TEXT || format > AEROLIN_FORMAT_MAT)
        return fail(err, errlen, AEROLIN_ERR_ARGUMENT, "unknown format %d", format);
    int to_stdout = !path || strcmp(path, "-") == 0;
    if (to_stdout && format == AEROLIN_FORMAT_MAT)
        return fail(err, errlen, AEROLIN_ERR_ARGUMENT,
                    "the mat format is binary and needs a file: give a path (-o FILE.mat)");
    if (!to_stdout && !*path)
        return fail(err, errlen, AEROLIN_ERR_ARGUMENT, "empty output path");
    int s = check_document(doc, err, errlen);
    if (s)
        return s;
    text_job job = {doc, format};
    if (!to_stdout)
        return write_file(format == AEROLIN_FORMAT_MAT ? doc : NULL, fill_text, &job, path, err,
                          errlen);
    write_text(doc, format, stdout);
    if (fflush(stdout) != 0 || ferror(stdout))
        return fail(err, errlen, AEROLIN_ERR_IO, "cannot write to stdout: %s", strerror(errno));
    return AEROLIN_OK;
}
