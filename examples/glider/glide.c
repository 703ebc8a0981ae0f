/* glide.c - trims each generated glider in a steady glide, linearises it there and prints its modes (aerolin runtime API). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "aerolin.h"
#include "glider.h"
#include "glider_tab.h"

static const double deg_per_rad = 180 / 3.14159265358979323846;

/* Prints "glide: MODEL: WHAT failed: STATUS (MESSAGE)" and returns 1 when status is not AEROLIN_OK. */
static int failed(const aerolin_model *m, const char *what, int status, const char *message)
{
    if (status == AEROLIN_OK)
        return 0;
    fprintf(stderr, "glide: %s: %s failed: %s (%s)%s%s\n", m->name, what, aerolin_status_string(status),
            aerolin_status_name(status) ? aerolin_status_name(status) : "?", message && *message ? ": " : "",
            message ? message : "");
    return 1;
}

/* The output named name of a linearisation (NAN if the model has none). */
static double output_value(const aerolin_linear *lin, const char *name)
{
    for (int i = 0; i < lin->model->ny; i++) {
        if (!strcmp(lin->model->output_names[i], name))
            return lin->y[i];
    }
    return NAN;
}

/* The trim problem `glide` from the model's point `start`, the linearisation at the trim, its
 * modes. Human-readable reports go to stdout, and one "result:" line per fact a script may read.
 * Returns 0, or 1 after printing what failed. */
static int analyse(const aerolin_model *m, aerolin_ws *ws, aerolin_trim *t, aerolin_flight *fl)
{
    int rc = aerolin_ws_use_point(ws, "start");
    if (failed(m, "point 'start'", rc, aerolin_ws_message(ws)))
        return 1;
    rc = aerolin_ws_use_trim_values(ws, "glide");
    if (failed(m, "trim values of 'glide'", rc, aerolin_ws_message(ws)))
        return 1;
    rc = aerolin_trim_setup_named(t, "glide", NULL);
    if (failed(m, "trim setup 'glide'", rc, aerolin_ws_message(ws)))
        return 1;
    aerolin_trim_report report;
    rc = aerolin_trim_solve(t, NULL, &report);
    if (aerolin_print_trim_text(&report, stdout) != AEROLIN_OK) {
        fprintf(stderr, "glide: %s: cannot print the trim report\n", m->name);
        return 1;
    }
    if (failed(m, "trim 'glide'", rc, report.message))
        return 1;
    printf("result: %s trim converged iterations=%d max_scaled_residual=%.3e\n", m->name,
           report.iterations, report.max_scaled_residual);

    /* The trim point is now the workspace's current point. */
    aerolin_linear lin;
    rc = aerolin_linearize(ws, &lin);
    if (failed(m, "linearisation at the trim", rc, aerolin_ws_message(ws)))
        return 1;
    if (aerolin_print_linear_text(ws, &lin, stdout) != AEROLIN_OK) {
        fprintf(stderr, "glide: %s: cannot print the linearisation\n", m->name);
        return 1;
    }
    double gamma = output_value(&lin, "gamma"), alpha = output_value(&lin, "alpha");
    printf("result: %s gamma_deg=%.6f alpha_deg=%.6f V=%.6f residual=%.3e\n", m->name,
           gamma * deg_per_rad, alpha * deg_per_rad, output_value(&lin, "V"), lin.residual);

    aerolin_mode_set modes;
    rc = aerolin_flight_modes(fl, &lin, AEROLIN_SUB_FULL, &modes);
    if (failed(m, "modes", rc, aerolin_flight_message(fl)))
        return 1;
    rc = aerolin_print_modes_text(&modes, 0, stdout);
    if (failed(m, "printing the modes", rc, ""))
        return 1;
    for (int k = 0; k < modes.nmodes; k++) {
        const aerolin_mode *md = &modes.modes[k];
        printf("result: %s mode \"%s\" named=%d wn=%.6f zeta=%.6f period=%.6f\n", m->name, md->name,
               md->named, md->wn, md->zeta, md->period);
    }
    return 0;
}

/* One model: its workspaces, made and freed here. */
static int run(const aerolin_model *m)
{
    char why[256] = "";
    int status = AEROLIN_OK;
    aerolin_ws *ws = aerolin_ws_create_ex(m, NULL, NULL, &status, why, sizeof why);
    if (!ws) {
        failed(m, "workspace", status == AEROLIN_OK ? AEROLIN_ERR_NOMEM : status, why);
        return 1;
    }
    aerolin_trim *t = aerolin_trim_create(ws);
    aerolin_flight *fl = aerolin_flight_create_ex(m, NULL, NULL, &status, why, sizeof why);
    int rc = 1;
    if (!t)
        failed(m, "trim workspace", AEROLIN_ERR_NOMEM, aerolin_ws_message(ws));
    else if (!fl)
        failed(m, "flight workspace", status == AEROLIN_OK ? AEROLIN_ERR_NOMEM : status, why);
    else
        rc = analyse(m, ws, t, fl);
    aerolin_flight_free(fl);
    aerolin_trim_free(t);
    aerolin_ws_free(ws);
    return rc;
}

int main(void)
{
    const aerolin_model *models[] = {&glider_model, &glider_tab_model};
    int failures = 0;
    for (size_t k = 0; k < sizeof models / sizeof models[0]; k++) {
        printf("==== %s: %s\n", models[k]->name, models[k]->description);
        failures += run(models[k]);
    }
    if (fflush(stdout) != 0 || ferror(stdout)) {
        fprintf(stderr, "glide: error writing the report\n");
        return 1;
    }
    return failures ? 1 : 0;
}
