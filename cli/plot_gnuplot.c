/* plot_gnuplot.c - the gnuplot side of `aerolin plot`: script text (quoted strings, terminals), gnuplot run as a child with its stderr kept, and the picture's atomic placement. */
#define _DEFAULT_SOURCE /* mkstemp, fchmod, fsync */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <spawn.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "plot_internal.h"

extern char **environ;

/* What the script prints (on gnuplot's stderr) when it falls back from pngcairo to png. */
static const char fallback_marker[] = "aerolin-plot-note: no pngcairo";

void plot_quote(FILE *out, const char *s)
{
    fputc('\'', out);
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '\'')
            fputs("''", out);
        else
            fputc(c < 0x20 || c == 0x7f ? ' ' : c, out);
    }
    fputc('\'', out);
}

void plot_number(FILE *out, double v)
{
    if (isfinite(v))
        fprintf(out, "%.17g", v);
    else
        fputs("NaN", out);
}

void plot_preamble(FILE *out, const plot_spec *s)
{
    fputs("# gnuplot script written by aerolin plot (docs/plots.md); the data is inline\n"
          "set encoding utf8\n", out);
    if (s->format == PLOT_SVG) {
        fprintf(out, "set terminal svg size %d,%d noenhanced font 'Sans,11' background rgb "
                     "'white'\n", s->width, s->height);
    } else {
        /* libgd's png terminal when gnuplot was built without cairo (docs/plots.md) */
        fprintf(out,
                "if (strstrt(GPVAL_TERMINALS, ' pngcairo ') > 0) {\n"
                "    set terminal pngcairo size %d,%d noenhanced font 'Sans,10' background rgb "
                "'white'\n"
                "} else {\n"
                "    print '%s'\n"
                "    set terminal png size %d,%d noenhanced background rgb 'white'\n"
                "}\n",
                s->width, s->height, fallback_marker, s->width, s->height);
    }
    fputs("set output ", out);
    plot_quote(out, s->output);
    fputc('\n', out);
}

const char *plot_colour(int k)
{
    static const char *const colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                          "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"};
    return colours[k % (int)(sizeof colours / sizeof colours[0])];
}

int plot_point_type(int k)
{
    static const int types[] = {7, 5, 9, 11, 13, 15, 1, 2, 3, 4};
    return types[k % (int)(sizeof types / sizeof types[0])];
}

/* The file's last max - 1 bytes (gnuplot's error comes after its warnings), NUL-terminated. */
static void read_capture(int fd, char *buf, size_t max)
{
    size_t n = 0;
    off_t size = lseek(fd, 0, SEEK_END);
    lseek(fd, size > (off_t)(max - 1) ? size - (off_t)(max - 1) : 0, SEEK_SET);
    while (n + 1 < max) {
        ssize_t r = read(fd, buf + n, max - 1 - n);
        if (r <= 0)
            break;
        n += (size_t)r;
    }
    buf[n] = '\0';
}

/* Drops the fallback marker's line from text; returns whether it was there. */
static int take_marker(char *text)
{
    char *m = strstr(text, fallback_marker);
    if (!m)
        return 0;
    char *eol = strchr(m, '\n');
    memmove(m, eol ? eol + 1 : m + strlen(m), strlen(eol ? eol + 1 : m + strlen(m)) + 1);
    return 1;
}

static void trim_end(char *s)
{
    size_t n = strlen(s);
    while (n && (s[n - 1] == '\n' || s[n - 1] == ' ' || s[n - 1] == '\r'))
        s[--n] = '\0';
}

/* posix_spawnp of gnuplot -d SCRIPT, stdin from /dev/null, stdout and stderr into fd. */
static int spawn(const char *script, int fd, pid_t *pid)
{
    posix_spawn_file_actions_t fa;
    if (posix_spawn_file_actions_init(&fa))
        return ENOMEM;
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_adddup2(&fa, fd, 1);
    posix_spawn_file_actions_adddup2(&fa, fd, 2);
    /* -d: no ~/.gnuplot and no system init file, so a user's settings do not change the picture */
    char *argv[] = {"gnuplot", "-d", (char *)script, NULL};
    int rc = posix_spawnp(pid, "gnuplot", &fa, NULL, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    return rc;
}

int plot_gnuplot_run(const char *cmd, const char *script, char *err, size_t errlen)
{
    const char *dir = getenv("TMPDIR");
    char capture[PATH_MAX];
    snprintf(capture, sizeof capture, "%s/aerolin-gnuplot-XXXXXX", dir && *dir ? dir : "/tmp");
    int fd = mkstemp(capture);
    if (fd < 0)
        return plot_fail(err, errlen, "cannot create a temporary file in %s: %s",
                         dir && *dir ? dir : "/tmp", strerror(errno));
    unlink(capture); /* only the descriptor is needed */
    pid_t pid;
    int rc = spawn(script, fd, &pid), status = 0;
    if (rc) {
        close(fd);
        if (rc == ENOENT)
            return plot_fail(err, errlen, "gnuplot is not installed (no gnuplot on PATH): the "
                                          "pictures are drawn by it; on Debian `apt-get install "
                                          "gnuplot-nox` (scripts/setup.sh installs it)");
        return plot_fail(err, errlen, "cannot run gnuplot: %s", strerror(rc));
    }
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR)
        ;
    char text[4096];
    read_capture(fd, text, sizeof text);
    close(fd);
    int fallback = take_marker(text);
    trim_end(text);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        if (WIFEXITED(status) && WEXITSTATUS(status) == 127)
            return plot_fail(err, errlen, "gnuplot could not be run (exit 127): %s",
                             text[0] ? text : "no message");
        char how[64];
        if (WIFEXITED(status))
            snprintf(how, sizeof how, "exit status %d", WEXITSTATUS(status));
        else
            snprintf(how, sizeof how, "killed by signal %d", WTERMSIG(status));
        return plot_fail(err, errlen, "gnuplot failed (%s)%s%s\n(aerolin plot --script FILE.gp "
                                      "keeps the script it ran)", how, text[0] ? ":\n" : "", text);
    }
    if (fallback)
        fprintf(stderr, "aerolin %s: note: this gnuplot has no pngcairo terminal: the PNG is "
                        "drawn by its png (libgd) terminal\n", cmd);
    if (text[0])
        fprintf(stderr, "aerolin %s: note: gnuplot said:\n%s\n", cmd, text);
    return 0;
}

int plot_temporary_next_to(const char *path, char *tmp, size_t size, char *err, size_t errlen)
{
    const char *slash = strrchr(path, '/');
    int dirlen = slash ? (int)(slash - path + 1) : 0;
    int n = snprintf(tmp, size, "%.*s.%s.XXXXXX", dirlen, path, slash ? slash + 1 : path);
    if (n < 0 || (size_t)n >= size)
        return plot_fail(err, errlen, "%s: the name is too long", path);
    int fd = mkstemp(tmp);
    if (fd < 0)
        return plot_fail(err, errlen, "cannot create a file next to %s: %s", path,
                         strerror(errno));
    mode_t mask = umask(0);
    umask(mask);
    /* the picture gets the mode a new file would: mkstemp's 0600 would hide it from others */
    int bad = fchmod(fd, 0666 & ~mask) != 0;
    int e = errno;
    close(fd);
    if (bad) {
        unlink(tmp);
        return plot_fail(err, errlen, "cannot set the mode of %s: %s", tmp, strerror(e));
    }
    return 0;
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
        fsync(fd); /* best effort: the picture is in place and synced already */
        close(fd);
    }
}

int plot_commit(const char *tmp, const char *path, char *err, size_t errlen)
{
    struct stat st;
    int fd = open(tmp, O_RDONLY | O_CLOEXEC);
    int rc = 0;
    if (fd < 0 || fstat(fd, &st) != 0)
        rc = plot_fail(err, errlen, "gnuplot left no picture in %s: %s", tmp, strerror(errno));
    else if (st.st_size == 0)
        rc = plot_fail(err, errlen, "gnuplot wrote an empty picture (%s)", tmp);
    else if (fsync(fd) != 0)
        rc = plot_fail(err, errlen, "cannot sync %s: %s", tmp, strerror(errno));
    if (fd >= 0)
        close(fd);
    if (!rc && rename(tmp, path) != 0)
        rc = plot_fail(err, errlen, "cannot rename %s to %s: %s", tmp, path, strerror(errno));
    if (rc) {
        unlink(tmp);
        return rc;
    }
    sync_directory(path);
    return 0;
}
