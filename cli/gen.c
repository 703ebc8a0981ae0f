/* gen.c - `aerolin gen` (write the generated C) and `aerolin check` (compile it, compare its Jacobians with differences). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

const char cli_usage_gen[] =
    "usage: aerolin gen MODEL -o DIR [--stats] [--templates DIR] [--perturb NAME[=REL]]\n"
    "\n"
    "Writes DIR/NAME.c, DIR/NAME.h and DIR/aerolin_model.h for the model NAME in\n"
    "MODEL, all together or none: they are written into a temporary directory in\n"
    "DIR and moved into place. Files are replaced only when their content changes;\n"
    "on any error no file is changed and the exit status is 1. A run that was\n"
    "killed while moving is completed by the next one into DIR.\n"
    "  -o DIR            output directory (must exist)\n"
    "  --stats           print phase times and operation counts to stderr\n"
    "  --templates DIR   template directory (default: the installed templates/)\n"
    "  --perturb NAME[=REL]  testing only: make the generated Jacobian entry of\n"
    "                    derivative NAME wrong by REL (default 1e-3) relative, so\n"
    "                    the derivative check must fail\n";

const char cli_usage_check[] =
    "usage: aerolin check MODEL [--rtol X] [--samples N] [--seed N] [--verbose]\n"
    "\n"
    "Generates, compiles and loads MODEL, then compares its symbolic Jacobians\n"
    "with central differences at every named operating point and at N random\n"
    "points around each (default 10). Prints the worst entries by name; exit\n"
    "status 0 if all agree within tolerance, 1 if not.\n";

int cli_gen(int argc, char **argv)
{
    aero_gen_options opt = {0};
    opt.template_dir = cli_template_dir();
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
                /* The same decimal grammar as every other number of the command line. */
                if (aerolin_parse_number(eq + 1, &opt.perturb_amount) != AEROLIN_OK) {
                    fprintf(stderr, "aerolin gen: bad --perturb amount '%s'\n", eq + 1);
                    return CLI_EXIT_USAGE;
                }
            }
            opt.perturb = name;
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
    if (!model || !opt.outdir) {
        fprintf(stderr, "aerolin gen: %s\n%s", !model ? "no model file given" : "no -o DIR given",
                cli_usage_gen);
        return CLI_EXIT_USAGE;
    }
    return cli_generate(model, &opt, NULL);
}

int cli_check(int argc, char **argv)
{
    const char *model = NULL;
    char **rest = calloc((size_t)argc + 2, sizeof *rest);
    int nrest = 0;
    if (!rest)
        return CLI_EXIT_FAIL;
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
        fprintf(stderr, "aerolin check: no model file given\n%s", cli_usage_check);
        free(rest);
        return CLI_EXIT_USAGE;
    }
    cli_model lm;
    int rc = cli_load_model(model, &lm);
    if (rc == 0)
        rc = aerolin_check_main(lm.model, nrest, rest);
    cli_unload_model(&lm);
    free(rest);
    return rc;
}
