/* main.c - the `aerolin` executable: finds the subcommand and runs it (each in its own file, see cli.h). */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "verify.h"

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

static int wants_help(int argc, char **argv)
{
    for (int i = 0; i < argc; i++)
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h"))
            return 1;
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 2 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
        fputs(usage_main, argc < 2 ? stderr : stdout);
        return argc < 2 ? CLI_EXIT_USAGE : 0;
    }
    if (!strcmp(argv[1], "--version")) {
        printf("aerolin %s\n", AEROLIN_VERSION);
        return 0;
    }
    const struct {
        const char *name, *usage;
        int (*run)(int, char **);
    } commands[] = {
        {"gen", cli_usage_gen, cli_gen},
        {"linearize", cli_usage_linearize, cli_linearize},
        {"trim", cli_usage_trim, cli_trim},
        {"modes", cli_usage_modes, cli_modes},
        {"check", cli_usage_check, cli_check},
        {"explain", cli_usage_explain, cli_explain},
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
    return CLI_EXIT_USAGE;
}
