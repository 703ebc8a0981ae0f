/* plot.c - `aerolin plot FILE -o OUT.png|OUT.svg` and cli_plot_file: a document read back, its picture chosen, the gnuplot script written and run, the picture put in place atomically. */
#define _DEFAULT_SOURCE /* mkstemps */
#include <errno.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "plot_internal.h"

const char cli_usage_plot[] =
    "usage: aerolin plot FILE -o OUT.png|OUT.svg [--what rootlocus|wn|zeta|time|shape]\n"
    "                    [--x NAME] [--y NAME,NAME,...] [--size WxH] [--title TEXT]\n"
    "                    [--script FILE.gp]\n"
    "\n"
    "Draws a file an aerolin command wrote, with gnuplot (run as a program: install\n"
    "gnuplot-nox or gnuplot; scripts/setup.sh does), into a PNG (pngcairo) or an SVG,\n"
    "by OUT's extension (docs/plots.md):\n"
    "  rootlocus  a sweep CSV or JSON (aerolin sweep): every tracked mode branch in the\n"
    "             complex plane, its conjugate too, coloured by a swept variable (--x;\n"
    "             default the line axis), labelled by the mode's name (default for a\n"
    "             sweep)\n"
    "  wn, zeta   a sweep CSV or JSON: each branch's natural frequency or damping ratio\n"
    "             against a swept variable (--x; default the line axis)\n"
    "  time       a simulate CSV (aerolin simulate): one panel per column, the\n"
    "             nonlinear run against its NAME_linear column when there is one\n"
    "             (--linear); --y chooses the columns (default: those with a linear\n"
    "             partner, else the first 12); --x the column on x (default t)\n"
    "  shape      a modes or linearize CSV (--format csv) or JSON: one polar phasor\n"
    "             diagram per mode, an arrow per state (the nondimensional tables\n"
    "             when the document has them), scaled to the largest; --y chooses modes\n"
    "  --size WxH     pixels of the PNG, units of the SVG (default: by the panels)\n"
    "  --title TEXT   the picture's title (default: the model and what is drawn)\n"
    "  --script FILE  also write the gnuplot script (the data inline), to edit and rerun\n"
    "Without --what the document's kind decides (sweep: rootlocus, simulate: time,\n"
    "modes/linearize: shape). OUT is written atomically (a temporary next to it, renamed\n"
    "when gnuplot succeeded); on any failure no file is left and OUT is unchanged.\n"
    "Exit status: 0; 1 when the file cannot be read or drawn (not an aerolin document,\n"
    "missing columns, gnuplot missing or failing: its messages are shown); 2 for a\n"
    "bad command line.\n";

static const char *const kind_names[] = {"rootlocus", "wn", "zeta", "time", "shape"};

/* The whole file, NUL-terminated (*len bytes): 0 or -1. */
static int read_file(const char *path, char **text, size_t *len, char *err, size_t errlen)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return plot_fail(err, errlen, "cannot open %s: %s", path, strerror(errno));
    size_t cap = 1 << 16, n = 0;
    char *buf = malloc(cap);
    while (buf) {
        if (n + 1 >= cap) {
            char *g = realloc(buf, cap *= 2);
            if (!g)
                free(buf);
            buf = g;
            if (!buf)
                break;
        }
        size_t r = fread(buf + n, 1, cap - 1 - n, f);
        n += r;
        if (r == 0)
            break;
    }
    int bad = ferror(f);
    fclose(f);
    if (!buf || bad) {
        free(buf);
        return plot_fail(err, errlen, buf ? "cannot read %s" : "%s: out of memory", path);
    }
    buf[n] = '\0';
    if (memchr(buf, '\0', n)) {
        free(buf);
        return plot_fail(err, errlen, "%s is not an aerolin document (a binary file: .mat "
                                      "files are not drawn, use --format csv)", path);
    }
    *text = buf;
    *len = n;
    return 0;
}

static int read_document(const char *path, plot_doc *d, char *err, size_t errlen)
{
    char *text = NULL;
    size_t len = 0;
    memset(d, 0, sizeof *d);
    d->path = path;
    if (read_file(path, &text, &len, err, errlen))
        return -1;
    size_t i = 0;
    while (i < len && (text[i] == ' ' || text[i] == '\n' || text[i] == '\r' || text[i] == '\t'))
        i++;
    char msg[600];
    int rc = i < len && text[i] == '{' ? plot_json_parse(text, len, d, msg, sizeof msg)
                                       : plot_csv_parse(text, len, d, msg, sizeof msg);
    free(text);
    if (rc)
        return plot_fail(err, errlen, "%s: %s", path, msg);
    return 0;
}

/* --what's kind: 0 or -1. */
static int kind_named(const char *what, int *kind, char *err, size_t errlen)
{
    for (int k = 0; k < 5; k++)
        if (!strcmp(what, kind_names[k]))
            return *kind = k, 0;
    return plot_fail(err, errlen, "unknown --what '%s' (rootlocus, wn, zeta, time or shape)",
                     what);
}

/* Without --what: the document's kind decides. */
static int kind_of(const plot_doc *d, int *kind, char *err, size_t errlen)
{
    if (!strcmp(d->kind, "sweep") || plot_doc_table_with(d, "b1_re"))
        *kind = PLOT_ROOTLOCUS;
    else if (!strcmp(d->kind, "simulate"))
        *kind = PLOT_TIME;
    else if (plot_doc_table(d, "mode_magnitude") || plot_doc_table(d, "mode_nd_magnitude"))
        *kind = PLOT_SHAPE;
    else
        return plot_fail(err, errlen, "%s: a %s document, nothing to draw (plot draws what "
                                      "sweep, simulate and modes write; or give --what)",
                         d->path, d->kind[0] ? d->kind : "unknown");
    return 0;
}

/* Writes the kind's script for the picture at output into path (a new file). */
static int write_script(const char *path, const plot_doc *d, int kind, plot_spec *sp,
                        const char *output, char *err, size_t errlen)
{
    FILE *out = fopen(path, "w");
    if (!out)
        return plot_fail(err, errlen, "cannot write %s: %s", path, strerror(errno));
    sp->output = output;
    int rc = kind <= PLOT_ZETA ? plot_sweep_script(out, d, kind, sp, err, errlen)
             : kind == PLOT_TIME ? plot_time_script(out, d, sp, err, errlen)
                                 : plot_shape_script(out, d, sp, err, errlen);
    int bad = ferror(out);
    if (fclose(out) != 0 || bad)
        rc = rc ? rc : plot_fail(err, errlen, "cannot write %s", path);
    return rc;
}

/* OUT.png or OUT.svg: 0 or -1. */
static int output_format(const char *output, int *format, char *err, size_t errlen)
{
    const char *dot = strrchr(output, '.'), *slash = strrchr(output, '/');
    if (dot && (!slash || dot > slash) && !strcasecmp(dot, ".png"))
        *format = PLOT_PNG;
    else if (dot && (!slash || dot > slash) && !strcasecmp(dot, ".svg"))
        *format = PLOT_SVG;
    else
        return plot_fail(err, errlen, "-o %s: the picture's name ends in .png or .svg", output);
    for (const char *p = output; *p; p++)
        if ((unsigned char)*p < 0x20 || *p == 0x7f) /* gnuplot's strings cannot hold them */
            return plot_fail(err, errlen, "-o: the picture's name holds a control character");
    return 0;
}

/* The rename would replace whatever is there: a device, FIFO or directory is refused, as the
 * exports do (docs/exports.md). */
static int check_target(const char *output, char *err, size_t errlen)
{
    struct stat st;
    if (lstat(output, &st) == 0 && !S_ISREG(st.st_mode))
        return plot_fail(err, errlen, "%s exists and is not a regular file: not replaced",
                         output);
    return 0;
}

/* The script into a temporary, gnuplot drawing into a temporary next to the target, renamed. */
static int render(const cli_plot_request *r, const plot_doc *d, int kind, int format,
                  char *err, size_t errlen)
{
    plot_spec sp = {r, format, r->width, r->height, NULL};
    const char *dir = getenv("TMPDIR");
    char script[PATH_MAX], picture[PATH_MAX];
    snprintf(script, sizeof script, "%s/aerolin-plot-XXXXXX.gp", dir && *dir ? dir : "/tmp");
    int fd = mkstemps(script, 3);
    if (fd < 0)
        return plot_fail(err, errlen, "cannot create a temporary file in %s: %s",
                         dir && *dir ? dir : "/tmp", strerror(errno));
    close(fd);
    if (plot_temporary_next_to(r->output, picture, sizeof picture, err, errlen)) {
        unlink(script);
        return -1;
    }
    int rc = write_script(script, d, kind, &sp, picture, err, errlen);
    if (!rc && r->script) /* the same script, drawing into the picture's own name */
        rc = write_script(r->script, d, kind, &sp, r->output, err, errlen);
    if (!rc)
        rc = plot_gnuplot_run(r->cmd, script, err, errlen);
    unlink(script);
    if (!rc)
        return plot_commit(picture, r->output, err, errlen);
    unlink(picture);
    return rc;
}

int cli_plot_render(const cli_plot_request *r)
{
    char err[4600];
    int format = PLOT_PNG, kind = 0;
    if (output_format(r->output, &format, err, sizeof err) ||
        (r->what && kind_named(r->what, &kind, err, sizeof err))) {
        fprintf(stderr, "aerolin %s: %s\n", r->cmd, err);
        return CLI_EXIT_USAGE;
    }
    plot_doc d;
    int rc = check_target(r->output, err, sizeof err);
    if (!rc)
        rc = read_document(r->input, &d, err, sizeof err);
    else
        memset(&d, 0, sizeof d);
    if (!rc && !r->what)
        rc = kind_of(&d, &kind, err, sizeof err);
    if (!rc)
        rc = render(r, &d, kind, format, err, sizeof err);
    plot_doc_free(&d);
    if (rc) {
        fprintf(stderr, "aerolin %s: %s\n", r->cmd, err);
        return CLI_EXIT_FAIL;
    }
    return 0;
}

int cli_plot_file(const char *cmd, const char *input, const char *output, const char *what,
                  const char *x)
{
    cli_plot_request r = {cmd, input, output, what, x, NULL, NULL, NULL, 0, 0};
    return cli_plot_render(&r);
}

int cli_plot_check_output(const char *cmd, const char *output)
{
    char err[600];
    int format;
    if (output_format(output, &format, err, sizeof err)) {
        fprintf(stderr, "aerolin %s: --plot %s\n", cmd, err + 3); /* err: "-o ..." */
        return CLI_EXIT_USAGE;
    }
    return 0;
}

int cli_plot_temporary(const char *cmd, char *path, size_t size)
{
    const char *dir = getenv("TMPDIR");
    int n = snprintf(path, size, "%s/aerolin-%s-XXXXXX.csv", dir && *dir ? dir : "/tmp", cmd);
    int fd = n > 0 && (size_t)n < size ? mkstemps(path, 4) : -1;
    if (fd < 0) {
        fprintf(stderr, "aerolin %s: cannot create a temporary file in %s for the plot: %s\n",
                cmd, dir && *dir ? dir : "/tmp", strerror(errno));
        return CLI_EXIT_FAIL;
    }
    close(fd);
    return 0;
}

/* "WxH" (each 16 .. 20000). */
static int parse_size(const char *text, int *w, int *h)
{
    char *end;
    long a = strtol(text, &end, 10), b;
    if (end == text || (*end != 'x' && *end != 'X'))
        return -1;
    const char *second = end + 1;
    b = strtol(second, &end, 10);
    if (end == second || *end || a < 16 || b < 16 || a > 20000 || b > 20000)
        return -1;
    *w = (int)a;
    *h = (int)b;
    return 0;
}

static int usage_error(const char *fmt, const char *arg)
{
    fputs("aerolin plot: ", stderr);
    fprintf(stderr, fmt, arg);
    fputs(" (see aerolin plot --help)\n", stderr);
    return CLI_EXIT_USAGE;
}

int cli_plot(int argc, char **argv)
{
    cli_plot_request r = {.cmd = "plot"};
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        int size = !strcmp(a, "--size");
        const char **slot = !strcmp(a, "-o") || !strcmp(a, "--output") ? &r.output
                            : !strcmp(a, "--what")                    ? &r.what
                            : !strcmp(a, "--x")                       ? &r.x
                            : !strcmp(a, "--y")                       ? &r.y
                            : !strcmp(a, "--title")                   ? &r.title
                            : !strcmp(a, "--script")                  ? &r.script
                                                                      : NULL;
        if (slot || size) {
            if (i + 1 >= argc)
                return usage_error("option %s needs a value", a);
            if (size && parse_size(argv[i + 1], &r.width, &r.height))
                return usage_error("bad --size '%s' (WxH, e.g. 800x600; 16 to 20000 each)",
                                   argv[i + 1]);
            if (slot)
                *slot = argv[i + 1];
            i++;
        } else if (a[0] == '-' && a[1]) {
            return usage_error("unknown option '%s'", a);
        } else if (r.input) {
            return usage_error("one FILE only ('%s' is extra)", a);
        } else {
            r.input = a;
        }
    }
    if (!r.input)
        return usage_error("give the FILE to draw%s", "");
    if (!r.output)
        return usage_error("give -o OUT.png or -o OUT.svg%s", "");
    return cli_plot_render(&r);
}
