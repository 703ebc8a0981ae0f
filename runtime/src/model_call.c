/* model_call.c - calls into the model's generated functions, turning a non-zero return into AEROLIN_MODEL_FAILED. */
#include "rt_internal.h"

int rt_call_f(aerolin_ws *ws, const double *x, const double *xd, const double *u,
              const double *p, double *f)
{
    int rc = ws->m->f(x, xd, u, p, f);
    if (rc != 0)
        return rt_fail(ws, AEROLIN_MODEL_FAILED, "model %s: f returned %d", ws->m->name, rc);
    return AEROLIN_OK;
}

int rt_call_out(aerolin_ws *ws, const double *x, const double *xd, const double *u,
                const double *p, double *y)
{
    if (ws->ny == 0)
        return AEROLIN_OK;
    int rc = ws->m->out(x, xd, u, p, y);
    if (rc != 0)
        return rt_fail(ws, AEROLIN_MODEL_FAILED, "model %s: out returned %d", ws->m->name, rc);
    return AEROLIN_OK;
}

int rt_call_jac(aerolin_ws *ws, const double *x, const double *xd, const double *u,
                const double *p, double *fx, double *fxd, double *fu)
{
    int rc = ws->m->jac(x, xd, u, p, fx, fxd, fu);
    if (rc != 0)
        return rt_fail(ws, AEROLIN_MODEL_FAILED, "model %s: jac returned %d", ws->m->name, rc);
    return AEROLIN_OK;
}

int rt_call_out_jac(aerolin_ws *ws, const double *x, const double *xd, const double *u,
                    const double *p, double *yx, double *yxd, double *yu)
{
    if (ws->ny == 0)
        return AEROLIN_OK;
    int rc = ws->m->out_jac(x, xd, u, p, yx, yxd, yu);
    if (rc != 0)
        return rt_fail(ws, AEROLIN_MODEL_FAILED, "model %s: out_jac returned %d", ws->m->name,
                       rc);
    return AEROLIN_OK;
}
