/* check_main.c - the command line of a per-model build-time Jacobian check program. */
#include "rt_internal.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static void usage(FILE *out, const char *prog)
{
    fprintf(out,
            "usage: %s [--rtol X] [--samples N] [--seed N] [--verbose]...\n"
            "Compares the model's symbolic Jacobians with central differences at every\n"
            "operating point and at N random points around each (default: rtol 1e-6,\n"
            "10 samples, seed 1). Exit status: 0 all pass, 1 a check failed, 2 usage error.\n",
            prog);
}

/* "--name value" or "--name=value"; returns the value text or NULL. */
static const char *option_value(const char *opt, int argc, char **argv, int *i)
{
    size_t n = strlen(opt);
    if (strncmp(argv[*i], opt, n) != 0)
        return NULL;
    if (argv[*i][n] == '=')
        return argv[*i] + n + 1;
    if (argv[*i][n] != '\0')
        return NULL;
    if (*i + 1 >= argc)
        return "";
    return argv[++*i];
}

static int parse_double(const char *text, double *out)
{
    double v;
    if (aerolin_parse_number(text, &v) != AEROLIN_OK)
        return 0;
    *out = v;
    return 1;
}

static int parse_long(const char *text, long lo, long hi, long *out)
{
    char *end = NULL;
    errno = 0;
    long v = strtol(text, &end, 10);
    if (end == text || *end != '\0' || errno == ERANGE || v < lo || v > hi)
        return 0;
    *out = v;
    return 1;
}

int aerolin_check_main(const aerolin_model *m, int argc, char **argv)
{
    const char *prog = argc > 0 && argv[0] ? argv[0] : "check";
    aerolin_check_options opts;
    aerolin_check_options_init(&opts);
    for (int i = 1; i < argc; i++) {
        const char *v;
        long n;
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            usage(stdout, prog);
            return 0;
        } else if (strcmp(argv[i], "--verbose") == 0 || strcmp(argv[i], "-v") == 0) {
            opts.verbose++;
        } else if ((v = option_value("--rtol", argc, argv, &i))) {
            if (!parse_double(v, &opts.rtol) || opts.rtol < 0) {
                fprintf(stderr, "%s: --rtol needs a non-negative number, got '%s'\n", prog, v);
                return 2;
            }
        } else if ((v = option_value("--samples", argc, argv, &i))) {
            if (!parse_long(v, 0, 1000000, &n)) {
                fprintf(stderr, "%s: --samples needs an integer in [0, 1000000], got '%s'\n",
                        prog, v);
                return 2;
            }
            opts.samples = (int)n;
        } else if ((v = option_value("--seed", argc, argv, &i))) {
            if (!parse_long(v, 0, LONG_MAX, &n)) {
                fprintf(stderr, "%s: --seed needs a non-negative integer, got '%s'\n", prog, v);
                return 2;
            }
            opts.seed = (unsigned long)n;
        } else {
            fprintf(stderr, "%s: unknown option '%s'\n", prog, argv[i]);
            usage(stderr, prog);
            return 2;
        }
    }
    int status = 0;
    char err[RT_MESSAGE_SIZE];
    aerolin_ws *ws = aerolin_ws_create_ex(m, NULL, NULL, &status, err, sizeof err);
    if (!ws) {
        fprintf(stderr, "%s: %s\n", prog, err);
        return 2;
    }
    aerolin_check_summary summary;
    int rc = aerolin_check_model(ws, &opts, stdout, &summary);
    if (rc < 0) {
        fprintf(stderr, "%s: %s\n", prog, aerolin_ws_message(ws));
        aerolin_ws_free(ws);
        return 2;
    }
    char first[RT_MESSAGE_SIZE];
    snprintf(first, sizeof first, "%s", aerolin_ws_message(ws));
    if (aerolin_print_check_summary(ws, &summary, &opts, stdout) != AEROLIN_OK) {
        fprintf(stderr, "%s: %s\n", prog, aerolin_ws_message(ws));
        aerolin_ws_free(ws);
        return 2;
    }
    if (rc != AEROLIN_OK)
        fprintf(stderr, "%s: check failed: %s\n", prog, first);
    aerolin_ws_free(ws);
    return rc == AEROLIN_OK ? 0 : 1;
}
