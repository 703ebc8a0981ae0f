/* main.c - the `aerolin` command: dispatch, and the gen, check and explain subcommands (linearize, trim, modes: cli/flight.c). */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "explain/explain.h"
#include "driver.h"
#include "verify.h"


enum { EXIT_FAIL = CLI_EXIT_FAIL, EXIT_USAGE = CLI_EXIT_USAGE };

static const char *usage_main =
    "usage: aerolin <command> [options]\n"
    "\n"
    "Symbolic-to-C code generation for aircraft flight dynamics.\n"
    "\n"
    "commands:\n"
    "  gen MODEL -o DIR        write the generated C for MODEL into DIR\n"
    "  linearize MODEL ...     generate, compile, load and print f, A, B, C, D and\n"
    "                          the named derivatives at an operating point or a trim\n"
    "  trim MODEL ...          find an equilibrium (level, turn, pull-up, general)\n"
    "  modes MODEL ...         eigenvalues and named modes (damp-style table)\n"
    "  check MODEL ...         compare symbolic and numeric Jacobians\n"
    "  explain MODEL ...       the symbolic formula behind each named derivative\n"
    "  verify FILE.dml         run a DAVE-ML file's check cases through generated C\n"
    "\n"
    "`aerolin <command> --help` describes each command. `aerolin --version`.\n";

static const char *usage_gen =
    "usage: aerolin gen MODEL -o DIR [--stats] [--templates DIR] [--perturb NAME[=REL]]\n"
    "\n"
    "Writes DIR/NAME.c, DIR/NAME.h and DIR/aerolin_model.h for the model NAME in\n"
    "MODEL. Files are replaced only when their content changes; on any error no\n"
    "file is written and the exit status is 1.\n"
    "  -o DIR            output directory (must exist)\n"
    "  --stats           print phase times and operation counts to stderr\n"
    "  --templates DIR   template directory (default: the installed templates/)\n"
    "  --perturb NAME[=REL]  testing only: make the generated Jacobian entry of\n"
    "                    derivative NAME wrong by REL (default 1e-3) relative, so\n"
    "                    the derivative check must fail\n";

static const char *usage_check =
    "usage: aerolin check MODEL [--rtol X] [--samples N] [--seed N] [--verbose]\n"
    "\n"
    "Generates, compiles and loads MODEL, then compares its symbolic Jacobians\n"
    "with central differences at every named operating point and at N random\n"
    "points around each (default 10). Prints the worst entries by name; exit\n"
    "status 0 if all agree within tolerance, 1 if not.\n";

static const char *usage_explain =
    "usage: aerolin explain MODEL [--format text|markdown] [--point NAME]\n"
    "                       [--only NAME,...] [--outputs] [--no-chain] [--no-general]\n"
    "                       [--no-sign-assumption]\n"
    "\n"
    "Prints, for each named derivative of MODEL (X_u, M_wdot, L_da, ...), its\n"
    "symbolic expression: through the model's named intermediates (chain rule),\n"
    "in general with every definition substituted, and simplified at an operating\n"
    "point (the model's first named point unless --point names another; states\n"
    "and inputs it does not set are 0), with the parameters left symbolic; each as\n"
    "plain text and as LaTeX.\n"
    "  --format FORMAT     text (default) or markdown (Markdown with $$ math)\n"
    "  --point NAME        the operating point of the simplified forms\n"
    "  --only NAME,...     only these derivatives, in this order (outputs' as\n"
    "                      OUTPUT_VAR, e.g. alpha_u)\n"
    "  --outputs           also the derivatives of the outputs (C and D entries)\n"
    "  --no-chain          leave out the chain-rule forms\n"
    "  --no-general        leave out the fully expanded general forms\n"
    "  --no-sign-assumption  keep sqrt(p^2), abs(p), sign(p) of a parameter p as\n"
    "                      they are (by default simplified with the sign of p's value)\n"
    "Exit status: 0; 1 if the model has errors or a name or point is unknown; 2 for\n"
    "a bad command line.\n";

static const char *template_dir_default(void)
{
    const char *env = getenv("AEROLIN_TEMPLATES");
    return env && *env ? env : AEROLIN_TEMPLATE_DIR;
}

static int wants_help(int argc, char **argv)
{
    for (int i = 0; i < argc; i++)
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h"))
            return 1;
    return 0;
}

/* aero_generate_ex with the error count printed; the model comes back on success. */
static int generate(const char *path, const aero_gen_options *opt, aero_model **model_out)
{
    aero_diag d;
    aero_diag_init(&d, stderr);
    int rc = aero_generate_ex(path, opt, &d, model_out);
    if (d.errors)
        fprintf(stderr, "%d error%s generated.\n", d.errors, d.errors == 1 ? "" : "s");
    return rc == 0 ? 0 : EXIT_FAIL;
}

static int cmd_gen(int argc, char **argv)
{
    aero_gen_options opt = {0};
    opt.template_dir = template_dir_default();
    opt.perturb_amount = 1e-3;
    const char *model = NULL;
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "-o") && i + 1 < argc) {
            opt.outdir = argv[++i];
        } else if (!strcmp(a, "--stats")) {
            opt.print_stats = 1;
        } else if (!strcmp(a, "--templates") && i + 1 < argc) {
            opt.template_dir = argv[++i];
        } else if (!strcmp(a, "--perturb") && i + 1 < argc) {
            static char name[256];
            snprintf(name, sizeof name, "%s", argv[++i]);
            char *eq = strchr(name, '=');
            if (eq) {
                *eq = '\0';
                char *end;
                opt.perturb_amount = strtod(eq + 1, &end);
                if (*end || end == eq + 1) {
                    fprintf(stderr, "aerolin gen: bad --perturb amount '%s'\n", eq + 1);
                    return EXIT_USAGE;
                }
            }
            opt.perturb = name;
        } else if (a[0] == '-') {
            fprintf(stderr, "aerolin gen: unknown option '%s'\n%s", a, usage_gen);
            return EXIT_USAGE;
        } else if (!model) {
            model = a;
        } else {
            fprintf(stderr, "aerolin gen: more than one model given ('%s')\n", a);
            return EXIT_USAGE;
        }
    }
    if (!model || !opt.outdir) {
        fprintf(stderr, "aerolin gen: %s\n%s", !model ? "no model file given" : "no -o DIR given",
                usage_gen);
        return EXIT_USAGE;
    }
    return generate(model, &opt, NULL);
}

int cli_load_model(const char *path, cli_model *lm)
{
    lm->model = NULL;
    if (aero_cmodule_open(&lm->cm, "model", "aerolin", stderr) != 0)
        return EXIT_FAIL;
    aero_gen_options opt = {0};
    opt.outdir = lm->cm.dir;
    opt.template_dir = template_dir_default();
    aero_model *m = NULL;
    if (generate(path, &opt, &m) != 0)
        return EXIT_FAIL;
    int rc = aero_cmodule_load(&lm->cm, m->name, NULL, "aerolin", stderr);
    aero_model_free(m);
    if (rc != 0)
        return EXIT_FAIL;
    lm->model = (const aerolin_model *)lm->cm.descriptor;
    return 0;
}

void cli_unload_model(cli_model *lm)
{
    aero_cmodule_close(&lm->cm);
    lm->model = NULL;
}

static int cmd_check(int argc, char **argv)
{
    const char *model = NULL;
    char **rest = calloc((size_t)argc + 2, sizeof *rest);
    int nrest = 0;
    if (!rest)
        return EXIT_FAIL;
    rest[nrest++] = "aerolin check";
    for (int i = 0; i < argc; i++) {
        if (argv[i][0] != '-' && !model) {
            model = argv[i];
            continue;
        }
        rest[nrest++] = argv[i];
        /* Options with a value: keep the value with its option. */
        if ((!strcmp(argv[i], "--rtol") || !strcmp(argv[i], "--samples") ||
             !strcmp(argv[i], "--seed")) && i + 1 < argc)
            rest[nrest++] = argv[++i];
    }
    if (!model) {
        fprintf(stderr, "aerolin check: no model file given\n%s", usage_check);
        free(rest);
        return EXIT_USAGE;
    }
    cli_model lm;
    int rc = cli_load_model(model, &lm);
    if (rc == 0)
        rc = aerolin_check_main(lm.model, nrest, rest);
    cli_unload_model(&lm);
    free(rest);
    return rc;
}

/* Splits "A,B,C" into names (pointers into the copy *storage, which the caller frees). */
static int split_names(const char *list, char **storage, const char ***names, int *n)
{
    *storage = strdup(list);
    *names = calloc(strlen(list) / 2 + 2, sizeof **names);
    *n = 0;
    if (!*storage || !*names)
        return -1;
    for (char *tok = strtok(*storage, ","); tok; tok = strtok(NULL, ","))
        (*names)[(*n)++] = tok;
    return *n > 0 ? 0 : -1;
}

static int cmd_explain(int argc, char **argv)
{
    aero_explain_options opt = {0};
    const char *model = NULL;
    char *storage = NULL;
    const char **names = NULL;
    int rc = EXIT_USAGE;
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i], *val = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--format") && val) {
            i++;
            if (!strcmp(val, "text") || !strcmp(val, "markdown")) {
                opt.format = !strcmp(val, "text") ? AERO_EXPLAIN_TEXT : AERO_EXPLAIN_MARKDOWN;
            } else {
                fprintf(stderr, "aerolin explain: unknown format '%s' (text or markdown)\n", val);
                goto out;
            }
        } else if (!strcmp(a, "--point") && val) {
            opt.point = argv[++i];
        } else if (!strcmp(a, "--only") && val && !names) {
            i++;
            if (split_names(val, &storage, &names, &opt.nnames) != 0) {
                fprintf(stderr, "aerolin explain: bad --only list '%s'\n", val);
                goto out;
            }
            opt.names = names;
        } else if (!strcmp(a, "--outputs")) {
            opt.include_outputs = 1;
        } else if (!strcmp(a, "--no-chain")) {
            opt.omit_chain = 1;
        } else if (!strcmp(a, "--no-general")) {
            opt.omit_general = 1;
        } else if (!strcmp(a, "--no-sign-assumption")) {
            opt.no_sign_assumption = 1;
        } else if (a[0] == '-') {
            fprintf(stderr, "aerolin explain: unknown, repeated or incomplete option '%s'\n%s", a,
                    usage_explain);
            goto out;
        } else if (!model) {
            model = a;
        } else {
            fprintf(stderr, "aerolin explain: more than one model given ('%s')\n", a);
            goto out;
        }
    }
    if (!model) {
        fprintf(stderr, "aerolin explain: no model file given\n%s", usage_explain);
        goto out;
    }
    rc = aero_explain_file(model, &opt, stdout);
    if (rc == 0 && (fflush(stdout) != 0 || ferror(stdout))) {
        fprintf(stderr, "aerolin explain: write error\n");
        rc = EXIT_FAIL;
    }
out:
    free(names);
    free(storage);
    return rc;
}

int main(int argc, char **argv)
{
    if (argc < 2 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
        fputs(usage_main, argc < 2 ? stderr : stdout);
        return argc < 2 ? EXIT_USAGE : 0;
    }
    if (!strcmp(argv[1], "--version")) {
        printf("aerolin %s\n", AEROLIN_VERSION);
        return 0;
    }
    const struct {
        const char *name, *usage;
        int (*run)(int, char **);
    } commands[] = {
        {"gen", usage_gen, cmd_gen},
        {"linearize", cli_usage_linearize, cli_linearize},
        {"trim", cli_usage_trim, cli_trim},
        {"modes", cli_usage_modes, cli_modes},
        {"check", usage_check, cmd_check},
        {"explain", usage_explain, cmd_explain},
        {"verify", aero_verify_usage, aero_verify_main},
    };
    for (size_t k = 0; k < sizeof commands / sizeof commands[0]; k++) {
        if (strcmp(argv[1], commands[k].name))
            continue;
        if (wants_help(argc - 2, argv + 2)) {
            fputs(commands[k].usage, stdout);
            return 0;
        }
        return commands[k].run(argc - 2, argv + 2);
    }
    fprintf(stderr, "aerolin: unknown command '%s'\n%s", argv[1], usage_main);
    return EXIT_USAGE;
}
