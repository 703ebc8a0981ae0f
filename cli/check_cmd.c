/* check_cmd.c - `aerolin check`: compile the model, compare its Jacobians with central differences. */
/* A file of its own so that aerolin-gen, which links cli_gen but never runs `check`, does not pull in
 * the runtime's linearisation (and LAPACKE/OpenBLAS with it) through aerolin_check_main. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

const char cli_usage_check[] =
    "usage: aerolin check MODEL [--rtol X] [--samples N] [--seed N] [--verbose]\n"
    "\n"
    "Generates, compiles and loads MODEL, then compares its symbolic Jacobians\n"
    "with central differences at every named operating point and at N random\n"
    "points around each (default 10). Prints the worst entries by name; exit\n"
    "status 0 if all agree within tolerance, 1 if not.\n";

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
