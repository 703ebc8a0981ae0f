/* trim_print.c - text and JSON printers of a trim report. */
#include "trim_internal.h"

#include <math.h>
#include <string.h>

static const char *unit_of(const aerolin_model *m, int kind, int index)
{
    const char *const *units = kind == AEROLIN_KIND_STATE   ? m->state_units
                               : kind == AEROLIN_KIND_INPUT ? m->input_units
                                                            : m->param_units;
    return units && units[index] ? units[index] : "";
}

static void print_condition_text(const aerolin_trim_report *r, FILE *out)
{
    int first = 1;
    for (int k = 0; k < RT_TRIM_NFIELDS; k++) {
        double v = rt_trim_field_value(&r->condition, k);
        if (!rt_trim_given(v))
            continue;
        fprintf(out, "%s%s = %.10g", first ? " (" : ", ", rt_trim_fields[k].name, v);
        first = 0;
    }
    if (!first)
        fputc(')', out);
}

int aerolin_print_trim_text(const aerolin_trim_report *r, FILE *out)
{
    if (!r || !out)
        return AEROLIN_ERR_ARGUMENT;
    fputs("trim ", out);
    if (r->problem)
        fprintf(out, "problem %s: ", r->problem);
    fputs(aerolin_trim_kind_name(r->kind) ? aerolin_trim_kind_name(r->kind) : "?", out);
    print_condition_text(r, out);
    fprintf(out, " of model %s: %s (%s)\n", r->model->name, aerolin_status_string(r->status),
            aerolin_status_name(r->status) ? aerolin_status_name(r->status) : "?");
    fprintf(out, "  iterations %d, evaluations %d, ", r->iterations, r->evaluations);
    if (isfinite(r->condition_number))
        fprintf(out, "condition number %.4g", r->condition_number);
    else
        fprintf(out, "condition number inf (singular)");
    if (r->evaluated)
        fprintf(out, ", max scaled residual %.3g", r->max_scaled_residual);
    fputc('\n', out);
    /* each line of the message indented (a failure's flight-terms lines come first) */
    for (const char *line = r->message; line && line[0];) {
        const char *end = strchr(line, '\n');
        int n = end ? (int)(end - line) : (int)strlen(line);
        fprintf(out, "  %.*s\n", n, line);
        line = end ? end + 1 : line + n;
    }
    for (int k = 0; k < r->nwarnings; k++)
        fprintf(out, "  warning: %s\n", r->warnings[k]);
    fprintf(out, "  %-14s %22s %22s %12s %12s  %s\n", "free variable", "initial", "final", "lower",
            "upper", "unit");
    for (int j = 0; j < r->nfree; j++)
        fprintf(out, "  %-14s %22.15g %22.15g %12.6g %12.6g  %s%s\n", r->free_names[j],
                r->free_initial[j], r->free_value[j], r->free_lower[j], r->free_upper[j],
                unit_of(r->model, r->free_kind[j], r->free_index[j]),
                r->free_at_bound[j] ? " (at bound)" : "");
    if (r->evaluated) {
        fprintf(out, "  %-14s %22s %22s %12s %12s %10s  %s\n", "equation", "target", "value",
                "residual", "scaled", "tolerance", "unit");
        for (int i = 0; i < r->neq; i++)
            fprintf(out, "  %-14s %22.15g %22.15g %12.3e %12.3e %10.3g  %s\n", r->eq_names[i],
                    r->eq_target[i], r->eq_value[i], r->eq_residual[i],
                    fabs(r->eq_residual[i]) / r->eq_scale[i], r->eq_tolerance[i], r->eq_units[i]);
    } else {
        fprintf(out, "  equations (not evaluated):");
        for (int i = 0; i < r->neq; i++)
            fprintf(out, " %s", r->eq_names[i]);
        fputc('\n', out);
    }
    return ferror(out) ? AEROLIN_ERR_IO : AEROLIN_OK;
}


static void json_number(FILE *out, double v)
{
    if (isfinite(v))
        fprintf(out, "%.17g", v);
    else
        fputs("null", out);
}

/* "key": {names[i]: values[i] ...} with values computed by get. */
static void json_map(FILE *out, const char *key, const char *const *names, int n,
                     const aerolin_trim_report *r, double (*get)(const aerolin_trim_report *, int))
{
    fprintf(out, ", ");
    aerolin_print_json_string(key, out);
    fputs(": {", out);
    for (int i = 0; i < n; i++) {
        fputs(i ? ", " : "", out);
        aerolin_print_json_string(names[i], out);
        fputs(": ", out);
        json_number(out, get(r, i));
    }
    fputc('}', out);
}

static double get_free(const aerolin_trim_report *r, int i) { return r->free_value[i]; }
static double get_initial(const aerolin_trim_report *r, int i) { return r->free_initial[i]; }
static double get_residual(const aerolin_trim_report *r, int i) { return r->eq_residual[i]; }
static double get_target(const aerolin_trim_report *r, int i) { return r->eq_target[i]; }
static double get_tolerance(const aerolin_trim_report *r, int i) { return r->eq_tolerance[i]; }
static double get_scaled(const aerolin_trim_report *r, int i)
{
    return fabs(r->eq_residual[i]) / r->eq_scale[i];
}

int aerolin_print_trim_json(const aerolin_trim_report *r, FILE *out)
{
    if (!r || !out)
        return AEROLIN_ERR_ARGUMENT;
    fputs("{\"kind\": ", out);
    aerolin_print_json_string(aerolin_trim_kind_name(r->kind), out);
    fprintf(out, ", \"status\": %d, \"status_name\": ", r->status);
    aerolin_print_json_string(aerolin_status_name(r->status), out);
    fputs(", \"message\": ", out);
    aerolin_print_json_string(r->message, out);
    fputs(", \"condition\": {", out);
    int first = 1;
    for (int k = 0; k < RT_TRIM_NFIELDS; k++) {
        double v = rt_trim_field_value(&r->condition, k);
        if (!rt_trim_given(v))
            continue;
        fputs(first ? "" : ", ", out);
        aerolin_print_json_string(rt_trim_fields[k].name, out);
        fputs(": ", out);
        json_number(out, v);
        first = 0;
    }
    fputc('}', out);
    json_map(out, "free", r->free_names, r->nfree, r, get_free);
    json_map(out, "initial", r->free_names, r->nfree, r, get_initial);
    fputs(", \"at_bound\": [", out);
    first = 1;
    for (int j = 0; j < r->nfree; j++)
        if (r->free_at_bound[j]) {
            fputs(first ? "" : ", ", out);
            aerolin_print_json_string(r->free_names[j], out);
            first = 0;
        }
    fputc(']', out);
    int ne = r->evaluated ? r->neq : 0;
    json_map(out, "residuals", r->eq_names, ne, r, get_residual);
    json_map(out, "targets", r->eq_names, r->neq, r, get_target);
    json_map(out, "scaled_residuals", r->eq_names, ne, r, get_scaled);
    fputs(", \"max_scaled_residual\": ", out);
    json_number(out, r->max_scaled_residual);
    fprintf(out, ", \"iterations\": %d, \"evaluations\": %d, \"condition_number\": ",
            r->iterations, r->evaluations);
    json_number(out, r->condition_number);
    fputs(", \"problem\": ", out);
    if (r->problem)
        aerolin_print_json_string(r->problem, out);
    else
        fputs("null", out);
    fputs(", \"warnings\": [", out);
    for (int k = 0; k < r->nwarnings; k++) {
        fputs(k ? ", " : "", out);
        aerolin_print_json_string(r->warnings[k], out);
    }
    fputc(']', out);
    json_map(out, "tolerances", r->eq_names, r->neq, r, get_tolerance);
    fputs(", \"units\": {", out);
    for (int i = 0; i < r->neq; i++) {
        fputs(i ? ", " : "", out);
        aerolin_print_json_string(r->eq_names[i], out);
        fputs(": ", out);
        aerolin_print_json_string(r->eq_units[i], out);
    }
    fputs("}, \"limits\": [", out);
    for (int k = 0; k < r->nlimits; k++) {
        fputs(k ? ", " : "", out);
        aerolin_print_json_string(r->limits[k], out);
    }
    fputs("]}", out);
    return ferror(out) ? AEROLIN_ERR_IO : AEROLIN_OK;
}
