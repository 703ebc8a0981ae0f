/* flight_warnings.c - the warnings of linearize, trim and modes: a non-equilibrium point, a trim's carried point values, unused parameters. */
#include "flight_warnings.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

void flight_warnings_init(flight_warnings *fw) { *fw = (flight_warnings){0}; }

void flight_warnings_free(flight_warnings *fw)
{
    for (int k = 0; k < fw->nowned; k++)
        free(fw->owned[k]);
    free(fw->owned);
    free(fw->list);
    *fw = (flight_warnings){0};
}

/* Takes ownership of p (freed with the list); p itself, or NULL (and p freed) out of memory. */
static void *own(flight_warnings *fw, void *p)
{
    if (!p)
        return NULL;
    if (fw->nowned == fw->capowned) {
        int cap = fw->capowned ? 2 * fw->capowned : 16;
        char **grown = realloc(fw->owned, (size_t)cap * sizeof *grown);
        if (!grown) {
            free(p);
            return NULL;
        }
        fw->owned = grown;
        fw->capowned = cap;
    }
    fw->owned[fw->nowned++] = p;
    return p;
}

static char *own_printf(flight_warnings *fw, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    if (n < 0)
        return NULL;
    char *s = own(fw, malloc((size_t)n + 1));
    if (s) {
        va_start(ap, fmt);
        vsnprintf(s, (size_t)n + 1, fmt, ap);
        va_end(ap);
    }
    return s;
}

/* Appends w (its strings and arrays already owned). 0 or -1. */
static int add(flight_warnings *fw, aerolin_warning w)
{
    if (!w.code || !w.subject || !w.message)
        return -1;
    if (fw->n == fw->cap) {
        int cap = fw->cap ? 2 * fw->cap : 4;
        aerolin_warning *grown = realloc(fw->list, (size_t)cap * sizeof *grown);
        if (!grown)
            return -1;
        fw->list = grown;
        fw->cap = cap;
    }
    fw->list[fw->n++] = w;
    return 0;
}

int flight_warn_equilibrium(flight_warnings *fw, const aerolin_model *m, const aerolin_linear *body,
                            const char *point_label)
{
    int i;
    double largest = aerolin_largest_xdot(m, body->xd, &i);
    if (i < 0 || largest <= AEROLIN_EQUILIBRIUM_TOLERANCE)
        return 0;
    char unit[64];
    aerolin_rate_unit(m, i, unit, sizeof unit);
    const char **names = own(fw, malloc(2 * sizeof *names));
    double *values = own(fw, malloc(2 * sizeof *values));
    char *label = own_printf(fw, "der(%s)", m->state_names[i]);
    if (!names || !values || !label)
        return -1;
    names[0] = label;
    names[1] = "tolerance";
    values[0] = body->xd[i];
    values[1] = AEROLIN_EQUILIBRIUM_TOLERANCE;
    char *message = own_printf(
        fw, "%s is not an equilibrium: largest |der(%s)| = %.3g %s (an equilibrium has "
            "every |der(s)| <= %g in s's unit per second, the trim's tolerance); A and B describe "
            "motion about a point that is not steady (--trim finds one)",
        point_label, m->state_names[i], largest, unit, AEROLIN_EQUILIBRIUM_TOLERANCE);
    return add(fw, (aerolin_warning){.code = "not_equilibrium", .subject = m->state_names[i],
                                     .message = message, .nvalues = 2, .value_names = names,
                                     .values = values});
}

static int is_free(const aerolin_trim_report *r, const char *name)
{
    for (int j = 0; j < r->nfree; j++)
        if (strcmp(r->free_names[j], name) == 0)
            return 1;
    return 0;
}

int flight_warn_carried(flight_warnings *fw, aerolin_ws *ws, const aerolin_point *pt,
                        const aerolin_trim_report *r)
{
    const aerolin_model *m = aerolin_ws_model(ws);
    const char **names = own(fw, malloc(((size_t)pt->nvalues + 1) * sizeof *names));
    double *values = own(fw, malloc(((size_t)pt->nvalues + 1) * sizeof *values));
    if (!names || !values)
        return -1;
    int n = 0;
    size_t text_size = 1;
    for (int v = 0; v < pt->nvalues; v++) {
        const aerolin_point_value *pv = &pt->values[v];
        const char *name = pv->kind == AEROLIN_KIND_STATE   ? m->state_names[pv->index]
                           : pv->kind == AEROLIN_KIND_INPUT ? m->input_names[pv->index]
                                                            : m->param_names[pv->index];
        const double *now = pv->kind == AEROLIN_KIND_STATE   ? aerolin_ws_x(ws)
                            : pv->kind == AEROLIN_KIND_INPUT ? aerolin_ws_u(ws)
                                                             : aerolin_ws_p(ws);
        double fallback = pv->kind == AEROLIN_KIND_PARAM ? m->param_defaults[pv->index] : 0.0;
        /* An initial guess only starts the search; a fixed value that the point changed from
         * the model's default, and nothing overrode, shapes the answer. */
        if (is_free(r, name) || now[pv->index] != pv->value || pv->value == fallback)
            continue;
        names[n] = name;
        values[n++] = pv->value;
        text_size += strlen(name) + 32;
    }
    if (n == 0)
        return 0;
    char *list = own(fw, malloc(text_size));
    if (!list)
        return -1;
    size_t used = 0;
    for (int k = 0; k < n; k++)
        used += (size_t)snprintf(list + used, text_size - used, "%s%s = %.6g", k ? ", " : "",
                                 names[k], values[k]);
    char *message = own_printf(
        fw, "the trim started from point %s (the model's first; --point NAME picks another) and "
            "keeps its values of variables it does not free: %s",
        pt->name, list);
    return add(fw, (aerolin_warning){.code = "carried_point", .subject = pt->name,
                                     .message = message, .nvalues = n, .value_names = names,
                                     .values = values});
}

int flight_warn_unused(flight_warnings *fw, const char *const *names, int n)
{
    for (int k = 0; k < n; k++) {
        char *message = own_printf(fw, "parameter '%s' is not used by any equation or output: "
                                       "setting it changes nothing", names[k]);
        if (add(fw, (aerolin_warning){.code = "unused_parameter", .subject = names[k],
                                      .message = message}) != 0)
            return -1;
    }
    return 0;
}

void flight_warnings_print_text(const flight_warnings *fw, FILE *out)
{
    for (int k = 0; k < fw->n; k++)
        fprintf(out, "warning: %s\n", fw->list[k].message);
}
