/* export_sample.h - the sample document of the writer tests; tests/exports/sample.py and sample.m hold the same values. */
#ifndef AEROLIN_EXPORT_SAMPLE_H
#define AEROLIN_EXPORT_SAMPLE_H

#include <math.h>
#include "aerolin.h"

/* M: 2 x 3, names that need quoting in CSV (comma, quote, '#', apostrophe) and values that
 * test the exact round trip: 1/3, -0, the smallest denormal, near-overflow, pi. */
static const char *const sample_m_rows[] = {"u", "L'_beta"};
static const char *const sample_m_row_units[] = {"ft/s", ""};
static const char *const sample_m_cols[] = {"a,b", "q\"x", "#c"};
static const char *const sample_m_col_units[] = {"1/s", "rad", ""};
/* V: 3 x 1, a time column without row names. */
static const char *const sample_v_cols[] = {"t"};
static const char *const sample_v_col_units[] = {"s"};
/* E: no rows. */
static const char *const sample_e_cols[] = {"x", "y"};
/* The state-space quadruple of a damped oscillator: x1' = x2, x2' = -4 x1 - 0.4 x2 + u, y = x1. */
static const char *const sample_states[] = {"pos", "vel"};
static const char *const sample_state_units[] = {"m", "m/s"};
static const char *const sample_inputs[] = {"force"};
static const char *const sample_input_units[] = {"N"};
static const char *const sample_outputs[] = {"y_pos"};
static const char *const sample_output_units[] = {"m"};

typedef struct sample_document {
    double m[6], v[3], n[3], a[4], b[2], c[2], d[1];
    aerolin_table tables[8];
    aerolin_document doc;
} sample_document;

static void sample_init(sample_document *s)
{
    const double m[6] = {1.0 / 3.0, 1e308, -0.0, -2.5e-300, 4.9406564584124654e-324,
                         3.141592653589793}; /* column-major: rows u, L'_beta */
    const double v[3] = {0.1, 0.2, 0.1 + 0.2};
    const double n[3] = {NAN, -INFINITY, 7.0};
    const double a[4] = {0, -4, 1, -0.4}, b[2] = {0, 1}, c[2] = {1, 0}, d[1] = {0};
    for (int i = 0; i < 6; i++) s->m[i] = m[i];
    for (int i = 0; i < 3; i++) s->v[i] = v[i], s->n[i] = n[i];
    for (int i = 0; i < 4; i++) s->a[i] = a[i];
    for (int i = 0; i < 2; i++) s->b[i] = b[i], s->c[i] = c[i];
    s->d[0] = d[0];
    const aerolin_table t[8] = {
        {"M", "test matrix, with a comma", 2, 3, s->m, sample_m_rows, sample_m_cols,
         sample_m_row_units, sample_m_col_units},
        {"V", NULL, 3, 1, s->v, NULL, sample_v_cols, NULL, sample_v_col_units},
        {"E", "empty", 0, 2, NULL, NULL, sample_e_cols, NULL, NULL},
        {"N", "non-finite", 1, 3, s->n, NULL, NULL, NULL, NULL},
        {"A", "state matrix", 2, 2, s->a, sample_states, sample_states, sample_state_units,
         sample_state_units},
        {"B", "input matrix", 2, 1, s->b, sample_states, sample_inputs, sample_state_units,
         sample_input_units},
        {"C", "output matrix", 1, 2, s->c, sample_outputs, sample_states, sample_output_units,
         sample_state_units},
        {"D", "feedthrough", 1, 1, s->d, sample_outputs, sample_inputs, sample_output_units,
         sample_input_units},
    };
    for (int i = 0; i < 8; i++) s->tables[i] = t[i];
    s->doc.model = "sample";
    s->doc.kind = "test";
    s->doc.ntables = 8;
    s->doc.tables = s->tables;
}

#endif /* AEROLIN_EXPORT_SAMPLE_H */
