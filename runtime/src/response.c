/* response.c - step, impulse and initial-condition responses of a linear model, sampled exactly through the zero-order-hold discretisation of lsim.c. */
#include "aerolin.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define RESPONSE_MAX_SAMPLES 100000000L
#define RESPONSE_SLACK 1e-9 /* a duration within this many steps of a multiple of dt reaches it */

static const char *const kind_names[] = {"step", "impulse", "initial"};

const char *aerolin_response_kind_name(int kind)
{
    if (kind < AEROLIN_RESPONSE_STEP || kind > AEROLIN_RESPONSE_INITIAL)
        return NULL;
    return kind_names[kind];
}

int aerolin_response_kind_from_name(const char *name)
{
    for (int k = AEROLIN_RESPONSE_STEP; name && k <= AEROLIN_RESPONSE_INITIAL; k++)
        if (strcmp(name, kind_names[k]) == 0)
            return k;
    return -1;
}

long aerolin_response_samples(const aerolin_response_spec *spec)
{
    if (!spec || !(isfinite(spec->dt) && spec->dt > 0.0) ||
        !(isfinite(spec->duration) && spec->duration > 0.0))
        return -1;
    double steps = floor(spec->duration / spec->dt + RESPONSE_SLACK);
    if (!(steps < (double)RESPONSE_MAX_SAMPLES))
        return -1;
    return (long)steps + 1;
}

/* Row k of the output table: t, x, y = C x + D u. */
static void store_row(double *out, long rows, long k, double t, int nx, int nu, int ny,
                      const double *C, const double *D, const double *x, const double *u)
{
    out[k] = t;
    for (int i = 0; i < nx; i++)
        out[k + (1 + (long)i) * rows] = x[i];
    for (int i = 0; i < ny; i++) {
        double v = 0.0;
        for (int j = 0; j < nx; j++)
            v += C[i + (size_t)j * ny] * x[j];
        for (int j = 0; u && j < nu; j++)
            v += D[i + (size_t)j * ny] * u[j];
        out[k + (1 + (long)nx + i) * rows] = v;
    }
}

static int check_spec(int nx, int nu, const aerolin_response_spec *spec)
{
    if (spec->kind < AEROLIN_RESPONSE_STEP || spec->kind > AEROLIN_RESPONSE_INITIAL)
        return AEROLIN_ERR_ARGUMENT;
    if (spec->kind != AEROLIN_RESPONSE_INITIAL && (spec->input < 0 || spec->input >= nu))
        return AEROLIN_ERR_ARGUMENT;
    if (spec->kind != AEROLIN_RESPONSE_INITIAL && !isfinite(spec->amplitude))
        return AEROLIN_ERR_VALUE;
    for (int i = 0; spec->x0 && i < nx; i++)
        if (!isfinite(spec->x0[i]))
            return AEROLIN_ERR_VALUE;
    if (aerolin_response_samples(spec) < 0)
        return AEROLIN_ERR_VALUE;
    return AEROLIN_OK;
}

int aerolin_response(int nx, int nu, int ny, const double *A, const double *B, const double *C,
                     const double *D, const aerolin_response_spec *spec, double *out)
{
    if (nx < 1 || nu < 0 || ny < 0 || !A || !spec || !out || (nu > 0 && !B) ||
        (ny > 0 && (!C || (nu > 0 && !D))))
        return AEROLIN_ERR_ARGUMENT;
    int status = check_spec(nx, nu, spec);
    if (status != AEROLIN_OK)
        return status;
    long rows = aerolin_response_samples(spec);
    aerolin_lsim *s = aerolin_lsim_create(nx, nu, ny);
    double *x = malloc(2 * (size_t)nx * sizeof(double) + ((size_t)nu + 1) * sizeof(double));
    if (!s || !x) {
        aerolin_lsim_free(s);
        free(x);
        return AEROLIN_ERR_NOMEM;
    }
    double *xn = x + nx, *u = xn + nx;
    status = aerolin_lsim_discretize(s, A, B, C, D, spec->dt);
    if (status == AEROLIN_OK) {
        for (int i = 0; i < nx; i++)
            x[i] = spec->x0 ? spec->x0[i] : 0.0;
        for (int j = 0; j < nu; j++)
            u[j] = 0.0;
        if (spec->kind == AEROLIN_RESPONSE_STEP)
            u[spec->input] = spec->amplitude;
        /* the impulse moves the state at once: x(0+) = x0 + amplitude B e_input, then u = 0 */
        if (spec->kind == AEROLIN_RESPONSE_IMPULSE)
            for (int i = 0; i < nx; i++)
                x[i] += spec->amplitude * B[i + (size_t)spec->input * nx];
        for (long k = 0; k < rows; k++) {
            store_row(out, rows, k, (double)k * spec->dt, nx, nu, ny, C, D, x, u);
            if (k + 1 < rows) {
                aerolin_lsim_step(s, x, u, xn, NULL);
                memcpy(x, xn, (size_t)nx * sizeof(double));
            }
        }
        /* an unstable model may overflow within the duration: never return Inf silently */
        for (long e = 0; e < rows * (1 + nx + ny); e++)
            if (!isfinite(out[e])) {
                status = AEROLIN_NONFINITE;
                break;
            }
    }
    aerolin_lsim_free(s);
    free(x);
    return status;
}
