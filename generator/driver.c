/* driver.c - aero_generate: parse -> symbols -> differentiate -> emit, timing each phase on request. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <time.h>
#include "model.h"

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec / 1e6;
}

int aero_generate(const char *model_path, const aero_gen_options *opt, aero_diag *d)
{
    return aero_generate_ex(model_path, opt, d, NULL);
}

int aero_generate_ex(const char *model_path, const aero_gen_options *opt, aero_diag *d,
                     aero_model **model_out)
{
    double t0 = now_ms(), t_parse = t0, t_sym = t0, t_diff = t0, t_emit = t0;
    aero_derived *dv = NULL;
    int rc = -1;
    aero_model *m = aero_parse_file(model_path, d);
    t_parse = now_ms();
    if (!m || d->errors) goto done;
    if (aero_symbols(m, d) != 0 || d->errors) goto done;
    t_sym = now_ms();
    dv = aero_differentiate(m, d);
    t_diff = now_ms();
    if (!dv || d->errors) goto done;
    if (aero_emit(m, dv, opt, d) != 0 || d->errors) goto done;
    t_emit = now_ms();
    rc = 0;
    if (opt->print_stats)
        fprintf(stderr,
                "aerolin: %s: phases: parse %.2f ms, symbols %.2f ms, differentiate %.2f ms, "
                "emit %.2f ms, total %.2f ms\n",
                m->name, t_parse - t0, t_sym - t_parse, t_diff - t_sym, t_emit - t_diff,
                t_emit - t0);
done:
    aero_derived_free(dv);
    if (rc == 0 && model_out)
        *model_out = m;
    else
        aero_model_free(m);
    return rc;
}
