/* test_tables_check.c - `aerolin check` warns when an operating point lies on a breakpoint of a linear table.
 *
 * Uses the generated tables_plane model with its points replaced by one at alpha = 0 deg and
 * de = 0 deg (w = 0, de = 0): breakpoints of the linear tables CL(ALPHA, DE), CM(ALPHA, DE) and
 * CMQ(ALPHA); CD is cubic with linear extrapolation, smooth there. The check's log must name
 * each of those arguments (and nothing at the model's own points, which lie off breakpoints).
 * Prints "N passed, M failed". */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "aerolin.h"
#include "tables_plane.h"

static int passed, failed;

static void check(int ok, const char *what)
{
    if (ok) {
        passed++;
    } else {
        failed++;
        fprintf(stderr, "check failed: %s\n", what);
    }
}

/* The check's log for model m (everything it printed). */
static char *check_log(const aerolin_model *m)
{
    aerolin_ws *ws = aerolin_ws_create(m);
    check(ws != NULL, "workspace");
    if (!ws)
        return NULL;
    FILE *log = tmpfile();
    aerolin_check_options opts;
    aerolin_check_options_init(&opts);
    opts.samples = 0;
    aerolin_check_summary sum;
    aerolin_check_model(ws, &opts, log, &sum);
    aerolin_ws_free(ws);
    fflush(log);
    long n = ftell(log);
    char *s = calloc(1, (size_t)(n > 0 ? n : 0) + 1);
    rewind(log);
    if (n > 0 && fread(s, 1, (size_t)n, log) != (size_t)n)
        s[0] = '\0';
    fclose(log);
    return s;
}

int main(void)
{
    const aerolin_model *m = &tables_plane_model;
    check(m->ntables == TABLES_PLANE_NTABLES && m->ntables == 4, "four tables in the descriptor");
    check(m->breakpoint_hits != NULL, "the model has a breakpoint check");

    char *own = check_log(m);
    check(own && !strstr(own, "warning:"), "no warning at the model's own points");
    free(own);

    static const aerolin_point_value values[2] = {{0, TABLES_PLANE_X_u, 176.0},
                                                  {1, TABLES_PLANE_U_thrust, 300.0}};
    static const aerolin_point on_breakpoint[1] = {{"on_breakpoint", 2, values}};
    aerolin_model moved = *m;
    moved.npoints = 1;
    moved.points = on_breakpoint;
    char *log = check_log(&moved);
    static const char *const want[] = {
        "warning: point 'on_breakpoint': argument 1 of table CL lies on breakpoint 0 (linear table: "
        "derivative jumps here)\n",
        "warning: point 'on_breakpoint': argument 2 of table CL lies on breakpoint 0 (linear table: "
        "derivative jumps here)\n",
        "warning: point 'on_breakpoint': argument 1 of table CM lies on breakpoint 0 (linear table: "
        "derivative jumps here)\n",
        "warning: point 'on_breakpoint': argument 2 of table CM lies on breakpoint 0 (linear table: "
        "derivative jumps here)\n",
        "warning: point 'on_breakpoint': argument 1 of table CMQ lies on breakpoint 0 (linear "
        "table: derivative jumps here)\n",
    };
    for (size_t k = 0; k < sizeof want / sizeof want[0]; k++) {
        int ok = log && strstr(log, want[k]) != NULL;
        check(ok, want[k]);
    }
    int count = 0;
    for (const char *p = log ? strstr(log, "warning:") : NULL; p; p = strstr(p + 1, "warning:"))
        count++;
    check(count == 5, "five warnings (none for the cubic CD)");
    if (failed && log)
        fprintf(stderr, "--- the check's log:\n%s", log);
    free(log);

    /* Directly: at alpha = 20 deg, the last ALPHA breakpoint, clamped in CL and CMQ (their
     * derivative jumps to 0 there) and extrapolated linearly in CM and CD (no jump); de = 5 deg
     * is no breakpoint. */
    double x[4] = {100.0, 36.397023426620236, 0, 0}, xd[4] = {0}, u[2] = {300, 0.087266462599716474};
    aerolin_breakpoint_hit hits[8];
    int n = m->breakpoint_hits(x, xd, u, m->param_defaults, hits, 8), cl = 0, cmq = 0;
    check(n == 2, "two hits at alpha = 20 deg");
    for (int k = 0; k < n && k < 8; k++) {
        const char *t = m->tables[hits[k].table].name;
        int end = hits[k].arg == 0 && hits[k].index == 6 && hits[k].value == 20.0;
        cl += end && strcmp(t, "CL") == 0;
        cmq += end && strcmp(t, "CMQ") == 0;
    }
    check(cl == 1 && cmq == 1, "the clamped ends of CL and CMQ");
    printf("%d passed, %d failed\n", passed, failed);
    return failed ? 1 : 0;
}
