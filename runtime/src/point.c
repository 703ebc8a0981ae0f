/* point.c - name lookup, named operating points and "name=value" overrides of the current point. */
#include "rt_internal.h"

#include <ctype.h>
#include <math.h>
#include <string.h>

static int find_in(const char *const *names, int n, const char *name)
{
    for (int i = 0; i < n; i++)
        if (strcmp(names[i], name) == 0)
            return i;
    return -1;
}

int aerolin_find_name(const aerolin_model *m, const char *name, int *kind, int *index)
{
    if (!m || !name)
        return AEROLIN_ERR_ARGUMENT;
    const char *const *lists[3] = {m->state_names, m->input_names, m->param_names};
    int sizes[3] = {m->nx, m->nu, m->np};
    for (int k = 0; k < 3; k++) {
        int i = find_in(lists[k], sizes[k], name);
        if (i >= 0) {
            if (kind)
                *kind = k;
            if (index)
                *index = i;
            return AEROLIN_OK;
        }
    }
    return AEROLIN_ERR_UNKNOWN;
}

const aerolin_point *aerolin_point_find(const aerolin_model *m, const char *name)
{
    if (!m || !name)
        return NULL;
    for (int k = 0; k < m->npoints; k++)
        if (strcmp(m->points[k].name, name) == 0)
            return &m->points[k];
    return NULL;
}

int aerolin_derivative_find(const aerolin_model *m, const char *name)
{
    if (!m || !name)
        return -1;
    for (int k = 0; k < m->nderiv; k++)
        if (strcmp(m->derivatives[k].name, name) == 0)
            return k;
    return -1;
}

void aerolin_ws_reset_point(aerolin_ws *ws)
{
    rt_load_point(ws->m, NULL, ws->x, ws->u, ws->p);
    ws->point_name = NULL;
}

int aerolin_ws_apply_point(aerolin_ws *ws, const aerolin_point *pt)
{
    if (pt) {
        /* A point may come from outside the descriptor, so check it again. */
        for (int v = 0; v < pt->nvalues; v++) {
            const aerolin_point_value *pv = &pt->values[v];
            int lim = pv->kind == 0 ? ws->nx : pv->kind == 1 ? ws->nu : pv->kind == 2 ? ws->np : -1;
            if (pv->index < 0 || pv->index >= lim || !isfinite(pv->value))
                return rt_fail(ws, AEROLIN_ERR_ABI, "point %s: bad value #%d",
                               pt->name ? pt->name : "(unnamed)", v);
        }
    }
    rt_load_point(ws->m, pt, ws->x, ws->u, ws->p);
    ws->point_name = pt ? pt->name : NULL;
    return AEROLIN_OK;
}

int aerolin_ws_use_point(aerolin_ws *ws, const char *name)
{
    if (!name)
        return rt_fail(ws, AEROLIN_ERR_ARGUMENT, "no point name given");
    const aerolin_point *pt = aerolin_point_find(ws->m, name);
    if (pt)
        return aerolin_ws_apply_point(ws, pt);
    if (ws->m->npoints == 0)
        return rt_fail(ws, AEROLIN_ERR_UNKNOWN,
                       "unknown operating point '%s' (model %s defines no points)", name,
                       ws->m->name);
    /* List what exists, cutting the list short rather than the message. */
    char list[RT_MESSAGE_SIZE / 2];
    size_t used = 0;
    list[0] = '\0';
    for (int k = 0; k < ws->m->npoints; k++) {
        const char *pn = ws->m->points[k].name;
        size_t need = strlen(pn) + (k ? 2 : 0);
        if (used + need + 5 >= sizeof list) {
            snprintf(list + used, sizeof list - used, ", ...");
            break;
        }
        used += (size_t)snprintf(list + used, sizeof list - used, "%s%s", k ? ", " : "", pn);
    }
    return rt_fail(ws, AEROLIN_ERR_UNKNOWN, "unknown operating point '%s' (model %s has: %s)",
                   name, ws->m->name, list);
}

const char *aerolin_ws_point_name(const aerolin_ws *ws)
{
    return ws->point_name;
}

int aerolin_ws_set(aerolin_ws *ws, const char *name, double value)
{
    int kind = 0, index = 0;
    if (!name)
        return rt_fail(ws, AEROLIN_ERR_ARGUMENT, "no variable name given");
    if (aerolin_find_name(ws->m, name, &kind, &index) != AEROLIN_OK)
        return rt_fail(ws, AEROLIN_ERR_UNKNOWN,
                       "unknown variable '%s' (not a state, input or parameter of model %s)",
                       name, ws->m->name);
    if (!isfinite(value))
        return rt_fail(ws, AEROLIN_ERR_VALUE, "value of %s is not finite", name);
    double *target = kind == AEROLIN_KIND_STATE ? ws->x : kind == AEROLIN_KIND_INPUT ? ws->u : ws->p;
    target[index] = value;
    return AEROLIN_OK;
}

int aerolin_ws_set_assignment(aerolin_ws *ws, const char *assignment)
{
    if (!assignment)
        return rt_fail(ws, AEROLIN_ERR_ARGUMENT, "no assignment given");
    const char *eq = strchr(assignment, '=');
    if (!eq)
        return rt_fail(ws, AEROLIN_ERR_VALUE, "expected name=value, got '%s'", assignment);
    const char *begin = assignment, *end = eq;
    while (begin < end && isspace((unsigned char)*begin))
        begin++;
    while (end > begin && isspace((unsigned char)end[-1]))
        end--;
    char name[128];
    size_t len = (size_t)(end - begin);
    if (len == 0)
        return rt_fail(ws, AEROLIN_ERR_VALUE, "missing name in '%s'", assignment);
    if (len >= sizeof name)
        return rt_fail(ws, AEROLIN_ERR_UNKNOWN, "unknown variable '%.*s...' (name too long)", 40,
                       begin);
    memcpy(name, begin, len);
    name[len] = '\0';
    const char *text = eq + 1;
    double value;
    if (aerolin_parse_number(text, &value) != AEROLIN_OK) {
        /* An unknown name is the more useful complaint when both are wrong. */
        if (aerolin_find_name(ws->m, name, NULL, NULL) != AEROLIN_OK)
            return aerolin_ws_set(ws, name, 0.0);
        if (isinf(value))
            return rt_fail(ws, AEROLIN_ERR_VALUE,
                           "bad value '%.40s' for %s (out of range: beyond +-1.8e308)", text,
                           name);
        return rt_fail(ws, AEROLIN_ERR_VALUE,
                       "bad value '%.40s' for %s (expected a decimal number such as 16, -0.5 or "
                       "2.5e-3)",
                       text, name);
    }
    return aerolin_ws_set(ws, name, value);
}
