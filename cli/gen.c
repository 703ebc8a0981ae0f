/* gen.c - `aerolin gen`: write the generated C, optionally a depfile. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"

const char cli_usage_gen[] =
    "usage: aerolin gen MODEL -o DIR [--eval] [--depfile FILE] [--stats]\n"
    "                  [--templates DIR] [--perturb NAME[=REL]]\n"
    "\n"
    "Writes DIR/NAME.c, DIR/NAME.h and DIR/aerolin_model.h for the model NAME in\n"
    "MODEL, all together or none: they are written into a temporary directory in\n"
    "DIR and moved into place. Files are replaced only when their content changes;\n"
    "on any error no file is changed and the exit status is 1. A run that was\n"
    "killed while moving is completed by the next one into DIR.\n"
    "  -o DIR            output directory (created, with its parents, if missing)\n"
    "  --eval            also generate NAME_eval: f, jac, out and out_jac in one\n"
    "                    function sharing their subexpressions (off by default: it\n"
    "                    is as large as the four together; the runtime uses it when\n"
    "                    present, for one call per linearisation instead of four)\n"
    "  --depfile FILE    after a successful run, write FILE in Makefile syntax:\n"
    "                    DIR/NAME.c depends on MODEL, every CSV and DAVE-ML file\n"
    "                    it read and the templates used (absolute paths), for\n"
    "                    build systems (CMake's DEPFILE, make, ninja)\n"
    "  --stats           print phase times and operation counts to stderr\n"
    "  --templates DIR   template directory (default: the installed templates/)\n"
    "  --perturb NAME[=REL]  testing only: make the generated Jacobian entry of\n"
    "                    derivative NAME wrong by REL (default 1e-3) relative, so\n"
    "                    the derivative check must fail\n";

/* The templates the generator reads from its template directory (aero_read_templates in
 * generator/back/write.c): a change to any of them changes the output, so the depfile lists them. */
static const char *const template_names[] = {"model.h.in", "model.c.in", "aerolin_model.h"};

/* The directories of -o DIR that did not exist, created by make_outdir (deepest last), so a
 * failed run can remove them again and leave nothing behind. */
typedef struct made_dirs {
    char *path[64];
    int n;
} made_dirs;

/* Creates dir and its missing parents (mode 0777 less the umask), recording each one it made in
 * *made (unmake_outdir forgets or removes them). Returns 0, or prints why not and returns -1. */
static int make_outdir(const char *dir, made_dirs *made)
{
    made->n = 0;
    struct stat st;
    if (stat(dir, &st) == 0 || (errno != ENOENT && errno != ENOTDIR))
        return 0; /* exists, or a problem the generator names (not a directory, no access) */
    size_t len = strlen(dir);
    char *path = malloc(len + 1);
    if (!path) {
        fprintf(stderr, "aerolin gen: out of memory\n");
        return -1;
    }
    memcpy(path, dir, len + 1);
    /* Each prefix ending before a '/', then the whole path. */
    for (size_t i = 1; i <= len; i++) {
        if (i < len && (path[i] != '/' || path[i - 1] == '/'))
            continue;
        char saved = path[i];
        path[i] = '\0';
        if (mkdir(path, 0777) == 0) {
            /* Past 64 levels (or out of memory) a directory made is merely not removed again. */
            char *copy = made->n < (int)(sizeof made->path / sizeof made->path[0]) ? strdup(path) : NULL;
            if (copy)
                made->path[made->n++] = copy;
        } else if (errno != EEXIST || stat(path, &st) != 0 || !S_ISDIR(st.st_mode)) {
            int err = errno == EEXIST ? ENOTDIR : errno;
            fprintf(stderr, "aerolin gen: cannot create the output directory '%s': '%s': %s\n", dir,
                    path, strerror(err));
            path[i] = saved;
            free(path);
            return -1;
        }
        path[i] = saved;
    }
    free(path);
    return 0;
}

/* Removes the directories make_outdir created (only if still empty) and forgets them. */
static void unmake_outdir(made_dirs *made, int remove)
{
    for (int k = made->n - 1; k >= 0; k--) {
        if (remove)
            rmdir(made->path[k]);
        free(made->path[k]);
    }
    made->n = 0;
}

/* Text as make and ninja read it in a depfile: blank, '#' and backslash escaped, '$' doubled. */
static void put_escaped(FILE *f, const char *text)
{
    for (const char *c = text; *c; c++) {
        if (*c == ' ' || *c == '#' || *c == '\\')
            fputc('\\', f);
        if (*c == '$')
            fputc('$', f);
        fputc(*c, f);
    }
}

/* One path of a depfile, absolute (cwd prefixed to a relative one): build tools run it from
 * another directory than the generator's. */
static void put_dep_path(FILE *f, const char *cwd, const char *path)
{
    if (path[0] != '/') {
        put_escaped(f, cwd);
        if (strcmp(cwd, "/") != 0)
            fputc('/', f);
        while (!strncmp(path, "./", 2))
            path += 2;
    }
    put_escaped(f, path);
}

/* Writes the depfile of a successful run: "DIR/NAME.c: MODEL DATA... TEMPLATES...", written to
 * FILE.tmp.PID and renamed over FILE, so a reader never sees half of it. Returns 0 or prints why
 * not and returns CLI_EXIT_FAIL. */
static int write_depfile(const char *depfile, const aero_model *m, const aero_gen_options *opt)
{
    char cwd[PATH_MAX];
    if (!getcwd(cwd, sizeof cwd)) {
        fprintf(stderr, "aerolin gen: --depfile: cannot find the current directory: %s\n",
                strerror(errno));
        return CLI_EXIT_FAIL;
    }
    /* The target: the generated C file, the first of the outputs a build rule names. */
    size_t olen = strlen(opt->outdir) + strlen(m->name) + 4, n = strlen(depfile) + 32;
    char *target = malloc(olen), *tmp = malloc(n);
    if (!target || !tmp) {
        fprintf(stderr, "aerolin gen: out of memory\n");
        free(target);
        free(tmp);
        return CLI_EXIT_FAIL;
    }
    int slash = opt->outdir[strlen(opt->outdir) - 1] == '/';
    snprintf(target, olen, "%s%s%s.c", opt->outdir, slash ? "" : "/", m->name);
    snprintf(tmp, n, "%s.tmp.%ld", depfile, (long)getpid());
    FILE *f = fopen(tmp, "w");
    if (!f) {
        fprintf(stderr, "aerolin gen: cannot write the depfile '%s': %s\n", tmp, strerror(errno));
        free(target);
        free(tmp);
        return CLI_EXIT_FAIL;
    }
    int bad = 0;
    put_dep_path(f, cwd, target);
    free(target);
    fputs(": \\\n  ", f);
    put_dep_path(f, cwd, m->file);
    for (int k = 0; k < m->nsource; k++) {
        fputs(" \\\n  ", f);
        put_dep_path(f, cwd, m->sources[k].path);
    }
    for (size_t k = 0; k < sizeof template_names / sizeof template_names[0]; k++) {
        size_t tlen = strlen(opt->template_dir) + strlen(template_names[k]) + 2;
        char *t = malloc(tlen);
        if (!t) {
            errno = ENOMEM;
            bad = 1;
            break;
        }
        snprintf(t, tlen, "%s/%s", opt->template_dir, template_names[k]);
        fputs(" \\\n  ", f);
        put_dep_path(f, cwd, t);
        free(t);
    }
    fputc('\n', f);
    bad = bad || ferror(f);
    if (fclose(f) != 0 || bad || rename(tmp, depfile) != 0) {
        fprintf(stderr, "aerolin gen: cannot write the depfile '%s': %s\n", depfile,
                strerror(errno));
        remove(tmp);
        free(tmp);
        return CLI_EXIT_FAIL;
    }
    free(tmp);
    return 0;
}

/* Reads --perturb NAME[=REL] into opt (the name lives in static storage). Returns 0 or
 * CLI_EXIT_USAGE. */
static int parse_perturb(const char *arg, aero_gen_options *opt)
{
    static char name[256];
    snprintf(name, sizeof name, "%s", arg);
    char *eq = strchr(name, '=');
    if (eq) {
        *eq = '\0';
        /* The same decimal grammar as every other number of the command line. */
        if (aerolin_parse_number(eq + 1, &opt->perturb_amount) != AEROLIN_OK) {
            fprintf(stderr, "aerolin gen: bad --perturb amount '%s'\n", eq + 1);
            return CLI_EXIT_USAGE;
        }
    }
    opt->perturb = name;
    return 0;
}

int cli_gen(int argc, char **argv)
{
    aero_gen_options opt = {0};
    opt.perturb_amount = 1e-3; /* template_dir: --templates, else cli_template_dir() below */
    const char *model = NULL, *depfile = NULL;
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "-o") && i + 1 < argc) {
            opt.outdir = argv[++i];
        } else if (!strcmp(a, "--depfile") && i + 1 < argc) {
            depfile = argv[++i];
        } else if (!strcmp(a, "--stats")) {
            opt.print_stats = 1;
        } else if (!strcmp(a, "--eval")) {
            opt.eval = 1;
        } else if (!strcmp(a, "--templates") && i + 1 < argc) {
            opt.template_dir = argv[++i];
        } else if (!strcmp(a, "--perturb") && i + 1 < argc) {
            if (parse_perturb(argv[++i], &opt) != 0)
                return CLI_EXIT_USAGE;
        } else if (a[0] == '-') {
            fprintf(stderr, "aerolin gen: unknown option '%s'\n%s", a, cli_usage_gen);
            return CLI_EXIT_USAGE;
        } else if (!model) {
            model = a;
        } else {
            fprintf(stderr, "aerolin gen: more than one model given ('%s')\n", a);
            return CLI_EXIT_USAGE;
        }
    }
    if (!model || !opt.outdir || !*opt.outdir || (depfile && !*depfile)) {
        fprintf(stderr, "aerolin gen: %s\n%s",
                !model ? "no model file given"
                : !opt.outdir || !*opt.outdir ? "no -o DIR given" : "empty --depfile name",
                cli_usage_gen);
        return CLI_EXIT_USAGE;
    }
    if (!opt.template_dir && !(opt.template_dir = cli_template_dir()))
        return CLI_EXIT_FAIL;
    made_dirs made;
    if (make_outdir(opt.outdir, &made) != 0) {
        unmake_outdir(&made, 1);
        return CLI_EXIT_FAIL;
    }
    aero_model *m = NULL;
    int rc = cli_generate(model, &opt, depfile ? &m : NULL);
    if (rc == 0 && depfile)
        rc = write_depfile(depfile, m, &opt);
    aero_model_free(m);
    /* A failed run leaves no directory it made (the generator wrote nothing into it). */
    unmake_outdir(&made, rc != 0);
    return rc;
}
