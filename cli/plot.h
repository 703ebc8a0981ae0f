/* plot.h - pictures of what the aerolin commands wrote, drawn by gnuplot (a child process): `aerolin plot` and the --plot options of simulate, modes and sweep.
 *
 * A picture comes from a file an aerolin command wrote, never from the command's memory, so
 * `aerolin plot FILE` and `aerolin CMD --plot OUT` draw the same thing (docs/plots.md):
 *   rootlocus  a sweep CSV: each tracked branch in the complex plane, coloured by a swept variable
 *   wn, zeta   a sweep CSV: each branch's natural frequency or damping ratio against a variable
 *   time       a simulate CSV: each state (or chosen column) against its NAME_linear column
 *   shape      a modes/linearize CSV or JSON: one phasor diagram per mode
 * The picture is written atomically: gnuplot draws into a temporary next to the target, which is
 * renamed onto it when gnuplot succeeded; on any failure nothing is left.
 */
#ifndef AEROLIN_CLI_PLOT_H
#define AEROLIN_CLI_PLOT_H

#include <stddef.h>

/* Renders input (a file an aerolin command wrote) into output (.png or .svg): 0 or an exit
 * status after a message "aerolin CMD: ...". what/x may be NULL (automatic). */
int cli_plot_file(const char *cmd, const char *input, const char *output, const char *what,
                  const char *x);

/* Everything `aerolin plot` takes; cli_plot_file is this with the defaults (NULL / 0). */
typedef struct cli_plot_request {
    const char *cmd;      /* for messages: "aerolin CMD: ..." */
    const char *input;    /* the document */
    const char *output;   /* the picture: NAME.png or NAME.svg */
    const char *what;     /* rootlocus, wn, zeta, time, shape; NULL: from the document's kind */
    const char *x;        /* the variable on x (wn, zeta, time) or of the colours (rootlocus) */
    const char *y;        /* comma-separated columns (time) or modes (shape); NULL: all */
    const char *title;    /* NULL: a title naming the model and the picture */
    const char *script;   /* also write the gnuplot script (data inline) here; NULL: no */
    int width, height;    /* pixels (PNG) or SVG units; 0: a size for the number of panels */
} cli_plot_request;

int cli_plot_render(const cli_plot_request *r);

/* For a command's --plot OUT, before it does its work: 0 if OUT names a .png or .svg, else
 * CLI_EXIT_USAGE after a message. */
int cli_plot_check_output(const char *cmd, const char *output);

/* A new empty file TMPDIR/aerolin-CMD-XXXXXX.csv (TMPDIR default /tmp) for a command's CSV
 * document when its own output went elsewhere; the caller removes it. 0, or CLI_EXIT_FAIL
 * after a message. */
int cli_plot_temporary(const char *cmd, char *path, size_t size);

#endif /* AEROLIN_CLI_PLOT_H */
