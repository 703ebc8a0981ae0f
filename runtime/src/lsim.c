/* lsim.c - exact zero-order-hold discretisation of a linear model (Ad, Bd from one matrix exponential of the augmented matrix) and its step. */
#include "aerolin.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

struct aerolin_lsim {
    int nx, nu, ny;
    int ready;       /* a discretisation succeeded */
    double *ad;      /* nx x nx */
    double *bd;      /* nx x nu */
    double *c, *d;   /* ny x nx, ny x nu (copies) */
    double *m, *em;  /* (nx + nu)^2: the augmented matrix and its exponential */
};

aerolin_lsim *aerolin_lsim_create(int nx, int nu, int ny)
{
    if (nx < 1 || nu < 0 || ny < 0 || nx > 100000 || nu > 100000 || ny > 100000)
        return NULL;
    size_t n = (size_t)nx + (size_t)nu;
    size_t count = (size_t)nx * nx + (size_t)nx * nu + (size_t)ny * nx + (size_t)ny * nu + 2 * n * n;
    aerolin_lsim *s = calloc(1, sizeof *s);
    double *block = calloc(count ? count : 1, sizeof(double));
    if (!s || !block) {
        free(s);
        free(block);
        return NULL;
    }
    s->nx = nx;
    s->nu = nu;
    s->ny = ny;
    s->ad = block;
    s->bd = s->ad + (size_t)nx * nx;
    s->c = s->bd + (size_t)nx * nu;
    s->d = s->c + (size_t)ny * nx;
    s->m = s->d + (size_t)ny * nu;
    s->em = s->m + n * n;
    return s;
}

void aerolin_lsim_free(aerolin_lsim *s)
{
    if (!s)
        return;
    free(s->ad);
    free(s);
}

static int all_finite(const double *v, size_t count)
{
    for (size_t i = 0; i < count; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

int aerolin_lsim_discretize(aerolin_lsim *s, const double *A, const double *B, const double *C,
                            const double *D, double dt)
{
    if (!s || !A || (s->nu > 0 && !B) || (s->ny > 0 && (!C || (s->nu > 0 && !D))))
        return AEROLIN_ERR_ARGUMENT;
    s->ready = 0;
    int nx = s->nx, nu = s->nu, ny = s->ny;
    size_t n = (size_t)nx + (size_t)nu;
    if (!(isfinite(dt) && dt > 0.0) || !all_finite(A, (size_t)nx * nx) ||
        (nu > 0 && !all_finite(B, (size_t)nx * nu)) ||
        (ny > 0 && !all_finite(C, (size_t)ny * nx)) ||
        (ny > 0 && nu > 0 && !all_finite(D, (size_t)ny * nu)))
        return AEROLIN_ERR_VALUE;
    /* exp([[A B],[0 0]] dt) = [[Ad Bd],[0 I]] (Van Loan 1978): Bd is the integral exactly,
     * also for a singular A */
    memset(s->m, 0, n * n * sizeof(double));
    for (int j = 0; j < nx; j++)
        for (int i = 0; i < nx; i++)
            s->m[i + j * n] = A[i + (size_t)j * nx] * dt;
    for (int j = 0; j < nu; j++)
        for (int i = 0; i < nx; i++)
            s->m[i + (nx + j) * n] = B[i + (size_t)j * nx] * dt;
    int status = aerolin_expm((int)n, s->m, s->em);
    if (status != AEROLIN_OK)
        return status;
    for (int j = 0; j < nx; j++)
        for (int i = 0; i < nx; i++)
            s->ad[i + (size_t)j * nx] = s->em[i + j * n];
    for (int j = 0; j < nu; j++)
        for (int i = 0; i < nx; i++)
            s->bd[i + (size_t)j * nx] = s->em[i + (nx + j) * n];
    if (ny > 0) {
        memcpy(s->c, C, (size_t)ny * nx * sizeof(double));
        if (nu > 0)
            memcpy(s->d, D, (size_t)ny * nu * sizeof(double));
    }
    s->ready = 1;
    return AEROLIN_OK;
}

int aerolin_lsim_step(const aerolin_lsim *s, const double *x, const double *u, double *x_next,
                      double *y)
{
    if (!s || !s->ready || !x || !x_next || x_next == x)
        return AEROLIN_ERR_ARGUMENT;
    int nx = s->nx, nu = s->nu, ny = s->ny;
    if (y) {
        for (int i = 0; i < ny; i++) {
            double v = 0.0;
            for (int j = 0; j < nx; j++)
                v += s->c[i + (size_t)j * ny] * x[j];
            for (int j = 0; u && j < nu; j++)
                v += s->d[i + (size_t)j * ny] * u[j];
            y[i] = v;
        }
    }
    for (int i = 0; i < nx; i++) {
        double v = 0.0;
        for (int j = 0; j < nx; j++)
            v += s->ad[i + (size_t)j * nx] * x[j];
        for (int j = 0; u && j < nu; j++)
            v += s->bd[i + (size_t)j * nx] * u[j];
        x_next[i] = v;
    }
    return AEROLIN_OK;
}

const double *aerolin_lsim_ad(const aerolin_lsim *s)
{
    return s ? s->ad : NULL;
}

const double *aerolin_lsim_bd(const aerolin_lsim *s)
{
    return s ? s->bd : NULL;
}
