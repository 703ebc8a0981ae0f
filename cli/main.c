/* main.c - the `aerolin` command: answers --help, --version and `help` itself and execs the helper program that runs a subcommand.
 *
 * Why a dispatcher: the subcommands link GiNaC, libxml2, nettle, LAPACKE and OpenBLAS, whose loading
 * and relocation cost ~10 ms of CPU before main() (bench/README.md, "The compiled-model cache").
 * This program links libc only, so `aerolin --help` costs well under a millisecond; each subcommand
 * runs in a helper under LIBEXECDIR/aerolin/ (helper_main.c), found relative to this program's real
 * file like the templates: aerolin-gen (gen, explain: no LAPACK/OpenBLAS) and aerolin-run (the
 * commands that load a compiled model, and verify); `sweep` started by an MPI launcher runs in
 * aerolin-mpi, the one helper that links MPI (docs/cluster.md). */
#define _DEFAULT_SOURCE
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "paths.h"

#ifndef AEROLIN_BIN_TO_LIBEXEC
#define AEROLIN_BIN_TO_LIBEXEC "../libexec/aerolin"
#endif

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
    "  simulate MODEL ...      the nonlinear model under input signals (SUNDIALS CVODE)\n"
    "  response MODEL ...      step, impulse or initial-condition response of the linear model\n"
    "  tf MODEL ...            transfer functions: factored form, poles, transmission zeros\n"
    "  sweep MODEL --grid ...  trim, linearise and tracked modes over a flight envelope\n"
    "  compile MODEL ...       the compiled model as a shared object (for Python)\n"
    "  explain MODEL ...       the symbolic formula behind each named derivative\n"
    "  verify FILE.dml         run a DAVE-ML file's check cases through generated C\n"
    "  plot FILE -o OUT.png    draw a sweep, simulation or modes file (gnuplot; PNG or SVG)\n"
    "  help [COMMAND]          this text, or COMMAND's (as `aerolin COMMAND --help`)\n"
    "\n"
    "`aerolin <command> --help` describes each command. `aerolin --version`.\n";

/* Which helper program runs each subcommand (helper_main.c has the same table per helper). */
static const struct {
    const char *name, *helper;
} commands[] = {
    {"gen", "aerolin-gen"},       {"explain", "aerolin-gen"}, {"linearize", "aerolin-run"},
    {"trim", "aerolin-run"},      {"modes", "aerolin-run"},   {"check", "aerolin-run"},
    {"verify", "aerolin-run"},    {"compile", "aerolin-run"},   {"simulate", "aerolin-run"},
    {"response", "aerolin-run"},  {"tf", "aerolin-run"},     {"plot", "aerolin-run"},
    {"sweep", "aerolin-run"},
};

/* Whether an MPI launcher started this process (Open MPI's mpirun, or a PMI/PMIx launcher such as
 * Slurm's srun): then `sweep` runs in aerolin-mpi, which splits the grid across the ranks. */
static long mpi_world_size(void)
{
    static const char *const vars[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"};
    for (size_t k = 0; k < sizeof vars / sizeof vars[0]; k++) {
        const char *v = getenv(vars[k]);
        if (v && *v)
            return strtol(v, NULL, 10);
    }
    return getenv("PMIX_RANK") || getenv("PMI_RANK") ? 2 : 0;
}

static const char *helper_of(const char *command)
{
    for (size_t k = 0; k < sizeof commands / sizeof commands[0]; k++)
        if (!strcmp(command, commands[k].name))
            return commands[k].helper;
    return NULL;
}

/* Replaces this process with HELPER COMMAND ARGS... (argv[0] stays "aerolin"). Returns only on error. */
static int run_helper(const char *helper, char **argv)
{
    char dir[PATH_MAX], path[PATH_MAX + 300];
    if (cli_exe_dir(dir, sizeof dir) != 0) {
        fprintf(stderr, "aerolin: cannot find the location of the running program (/proc/self/exe)\n");
        return CLI_EXIT_FAIL;
    }
    snprintf(path, sizeof path, "%s/%s/%s", dir, AEROLIN_BIN_TO_LIBEXEC, helper);
    execv(path, argv);
    fprintf(stderr, "aerolin: cannot run the helper program %s: %s (is the installation complete?)\n",
            path, strerror(errno));
    return CLI_EXIT_FAIL;
}

static int unknown_command(const char *name)
{
    fprintf(stderr, "aerolin: unknown command '%s'\n%s", name, usage_main);
    return CLI_EXIT_USAGE;
}

/* `aerolin help [COMMAND]`: the main usage, or COMMAND's usage through its helper. */
static int help(int argc, char **argv)
{
    if (argc < 3) {
        fputs(usage_main, stdout);
        return 0;
    }
    if (argc > 3) {
        fprintf(stderr, "aerolin help: one command at most ('%s' is extra)\n%s", argv[3], usage_main);
        return CLI_EXIT_USAGE;
    }
    if (!strcmp(argv[2], "help")) {
        fputs(usage_main, stdout);
        return 0;
    }
    const char *helper = helper_of(argv[2]);
    if (!helper)
        return unknown_command(argv[2]);
    char *helper_argv[] = {argv[0], argv[2], "--help", NULL};
    return run_helper(helper, helper_argv);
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
    if (!strcmp(argv[1], "help"))
        return help(argc, argv);
    const char *helper = helper_of(argv[1]);
    if (!helper)
        return unknown_command(argv[1]);
    long ranks = !strcmp(argv[1], "sweep") ? mpi_world_size() : 0;
    if (ranks > 0) {
        char dir[PATH_MAX], path[PATH_MAX + 300];
        if (cli_exe_dir(dir, sizeof dir) == 0) {
            snprintf(path, sizeof path, "%s/%s/aerolin-mpi", dir, AEROLIN_BIN_TO_LIBEXEC);
            if (access(path, X_OK) == 0)
                return run_helper("aerolin-mpi", argv);
        }
        /* Without the MPI helper every rank would run the whole sweep and write the output. */
        if (ranks > 1) {
            fprintf(stderr, "aerolin sweep: started as one of %ld MPI ranks, but this aerolin was "
                    "built without MPI (aerolin-mpi: AEROLIN_MPI=OFF, or no MPI library when it "
                    "was configured; docs/cluster.md)\n", ranks);
            return CLI_EXIT_FAIL;
        }
    }
    return run_helper(helper, argv);
}
