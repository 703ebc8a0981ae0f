/* driver.c - runs the generator's passes in order and owns what they hand on (see driver.h). */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <time.h>
#include "driver.h"
#include "front/front.h"
#include "core/core.h"

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec / 1e6;
}

/* Phase times of one run, printed with --stats. */
typedef struct phase_times {
    double t0, parse, symbols, differentiate, emit;
} phase_times;

/* parse -> symbols -> differentiate. Each pass runs only when every earlier one reported no error
 * (errors are counted in d; those reported before the call do not count). */
static int derive(const char *file, const char *text, size_t len, aero_diag *d, aero_model **m_out,
                  aero_derived **dv_out, phase_times *t)
{
    int errors0 = d->errors;
    aero_derived *dv = NULL;
    aero_model *m = text ? aero_parse_text(file, text, len, d) : aero_parse_file(file, d);
    t->parse = now_ms();
    if (m && d->errors == errors0 && aero_symbols(m, d) == 0 && d->errors == errors0) {
        t->symbols = now_ms();
        dv = aero_differentiate(m, d);
        t->differentiate = now_ms();
    }
    if (!dv || d->errors != errors0) {
        aero_derived_free(dv);
        aero_model_free(m);
        *m_out = NULL;
        *dv_out = NULL;
        return -1;
    }
    *m_out = m;
    *dv_out = dv;
    return 0;
}

int aero_derive(const char *file, const char *text, size_t len, aero_diag *d, aero_model **m,
                aero_derived **dv)
{
    phase_times t = {0};
    return derive(file, text, len, d, m, dv, &t);
}

static int generate(const char *file, const char *text, size_t len, const aero_gen_options *opt,
                    aero_diag *d, aero_model **model_out)
{
    phase_times t = {0};
    t.t0 = now_ms();
    aero_model *m = NULL;
    aero_derived *dv = NULL;
    if (model_out) *model_out = NULL;
    if (derive(file, text, len, d, &m, &dv, &t) != 0) return -1;
    int errors0 = d->errors;
    int rc = aero_emit(m, dv, opt, d) == 0 && d->errors == errors0 ? 0 : -1;
    t.emit = now_ms();
    if (rc == 0 && opt->print_stats)
        fprintf(stderr,
                "aerolin: %s: phases: parse %.2f ms, symbols %.2f ms, differentiate %.2f ms, "
                "emit %.2f ms, total %.2f ms\n",
                m->name, t.parse - t.t0, t.symbols - t.parse, t.differentiate - t.symbols,
                t.emit - t.differentiate, t.emit - t.t0);
    aero_derived_free(dv);
    if (rc == 0 && model_out)
        *model_out = m;
    else
        aero_model_free(m);
    return rc;
}

int aero_generate(const char *model_path, const aero_gen_options *opt, aero_diag *d)
{
    return generate(model_path, NULL, 0, opt, d, NULL);
}

int aero_generate_ex(const char *model_path, const aero_gen_options *opt, aero_diag *d,
                     aero_model **model_out)
{
    return generate(model_path, NULL, 0, opt, d, model_out);
}

int aero_generate_text(const char *file, const char *text, size_t len, const aero_gen_options *opt,
                       aero_diag *d, aero_model **model_out)
{
    return generate(file, text, len, opt, d, model_out);
}
