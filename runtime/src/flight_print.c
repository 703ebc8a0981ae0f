/* flight_print.c - text and JSON printers of the named flight derivatives. */
#include "rt_internal.h"

#include <math.h>
#include <stdio.h>

static int derivs_ok(const aerolin_flight_derivs *d, FILE *out)
{
    if (!d || !out || d->n < 0 || (d->n > 0 && !d->items))
        return AEROLIN_ERR_ARGUMENT;
    for (int k = 0; k < d->n; k++)
        if (!isfinite(d->items[k].value))
            return AEROLIN_NONFINITE;
    return AEROLIN_OK;
}

int aerolin_print_flight_derivatives_text(const aerolin_flight_derivs *d, FILE *out)
{
    int rc = derivs_ok(d, out);
    if (rc != AEROLIN_OK)
        return rc;
    static const char *const kinds[] = {"dimensional", "primed", "unprimed", "nondimensional"};
    fprintf(out, "Derivatives in %s axes (axes rotated from body by %.6g deg, V = %.6g)\n",
            aerolin_axes_name(d->axes) ? aerolin_axes_name(d->axes) : "?",
            d->alpha0 * (180.0 / 3.14159265358979323846), d->V);
    int last = -1;
    double column_max = 0.0;
    for (int k = 0; k < d->n; k++)
        if (fabs(d->items[k].value) > column_max)
            column_max = fabs(d->items[k].value);
    for (int k = 0; k < d->n; k++) {
        const aerolin_flight_derivative *it = &d->items[k];
        if (it->kind != last && it->kind >= 0 && it->kind < 4)
            fprintf(out, "  %s:\n", kinds[it->kind]);
        last = it->kind;
        /* no "-0" and no rounding noise in a table meant for people */
        fprintf(out, "    %-12s %15.6g   %s\n", it->name, aerolin_text_value(it->value, column_max),
                it->definition);
    }
    return ferror(out) ? AEROLIN_ERR_IO : AEROLIN_OK;
}

int aerolin_print_flight_derivatives_json(const aerolin_flight_derivs *d, FILE *out)
{
    int rc = derivs_ok(d, out);
    if (rc != AEROLIN_OK)
        return rc;
    char key[64];
    fputc('{', out);
    for (int k = 0; k < d->n; k++) {
        aerolin_flight_derivative_key(d->items[k].name, key, sizeof key);
        fprintf(out, "%s\"%s\": %.17g", k ? ", " : "", key, d->items[k].value);
    }
    fputc('}', out);
    return ferror(out) ? AEROLIN_ERR_IO : AEROLIN_OK;
}

int aerolin_print_flight_derivative_names_json(const aerolin_flight_derivs *d, FILE *out)
{
    if (!d || !out || d->n < 0 || (d->n > 0 && !d->items))
        return AEROLIN_ERR_ARGUMENT;
    char key[64];
    fputc('{', out);
    for (int k = 0; k < d->n; k++) {
        aerolin_flight_derivative_key(d->items[k].name, key, sizeof key);
        fprintf(out, "%s\"%s\": ", k ? ", " : "", key);
        aerolin_print_json_string(d->items[k].name, out);
    }
    fputc('}', out);
    return ferror(out) ? AEROLIN_ERR_IO : AEROLIN_OK;
}
