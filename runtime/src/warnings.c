/* warnings.c - the equilibrium test of a linearisation point and the JSON of the warnings about an analysis. */
#include "rt_internal.h"

#include <math.h>
#include <stdio.h>

double aerolin_largest_xdot(const aerolin_model *m, const double *xd, int *state)
{
    double most = 0.0;
    int at = -1;
    for (int i = 0; m && xd && i < m->nx; i++)
        if (at < 0 || !(fabs(xd[i]) <= most)) { /* a NaN counts as the largest */
            most = fabs(xd[i]);
            at = i;
        }
    if (state)
        *state = at;
    return most;
}

void aerolin_rate_unit(const aerolin_model *m, int state, char *buf, size_t size)
{
    if (!buf || size == 0)
        return;
    buf[0] = '\0';
    if (m && state >= 0 && state < m->nx)
        rt_rate_unit(m, state, buf, size);
}


int aerolin_print_warnings_json(const aerolin_warning *w, int n, FILE *out)
{
    if (!out || n < 0 || (n > 0 && !w))
        return AEROLIN_ERR_ARGUMENT;
    for (int k = 0; k < n; k++) {
        if (w[k].nvalues < 0 || (w[k].nvalues > 0 && (!w[k].value_names || !w[k].values)))
            return AEROLIN_ERR_ARGUMENT;
        for (int i = 0; i < w[k].nvalues; i++)
            if (!isfinite(w[k].values[i]))
                return AEROLIN_NONFINITE;
    }
    fputc('[', out);
    for (int k = 0; k < n; k++) {
        fputs(k ? ",\n    {\"code\": " : "\n    {\"code\": ", out);
        aerolin_print_json_string(w[k].code, out);
        fputs(", \"subject\": ", out);
        aerolin_print_json_string(w[k].subject, out);
        fputs(", \"message\": ", out);
        aerolin_print_json_string(w[k].message, out);
        fputs(", \"values\": {", out);
        for (int i = 0; i < w[k].nvalues; i++) {
            if (i)
                fputs(", ", out);
            aerolin_print_json_string(w[k].value_names[i], out);
            fprintf(out, ": %.17g", w[k].values[i]);
        }
        fputs("}}", out);
    }
    fputs(n ? "\n  ]" : "]", out);
    return ferror(out) ? AEROLIN_ERR_IO : AEROLIN_OK;
}
