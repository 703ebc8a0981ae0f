/* dual.h - forward-mode dual numbers, so the hand-written test models get exact Jacobians without finite differences. */
#ifndef TRIM_TEST_DUAL_H
#define TRIM_TEST_DUAL_H

#include <math.h>

/* Enough slots for 8 states, 8 state derivatives and 4 inputs. */
#define DUAL_N 20

typedef struct dual {
    double v;
    double d[DUAL_N];
} dual;

static inline dual dc(double v)
{
    dual r = {v, {0}};
    return r;
}

static inline dual dvar(double v, int slot)
{
    dual r = dc(v);
    r.d[slot] = 1.0;
    return r;
}

/* r = a * f'(a.v) chain rule: value fv, derivative factor df. */
static inline dual dchain(dual a, double fv, double df)
{
    dual r;
    r.v = fv;
    for (int k = 0; k < DUAL_N; k++)
        r.d[k] = df * a.d[k];
    return r;
}

static inline dual dadd(dual a, dual b)
{
    dual r;
    r.v = a.v + b.v;
    for (int k = 0; k < DUAL_N; k++)
        r.d[k] = a.d[k] + b.d[k];
    return r;
}

static inline dual dsub(dual a, dual b)
{
    dual r;
    r.v = a.v - b.v;
    for (int k = 0; k < DUAL_N; k++)
        r.d[k] = a.d[k] - b.d[k];
    return r;
}

static inline dual dmul(dual a, dual b)
{
    dual r;
    r.v = a.v * b.v;
    for (int k = 0; k < DUAL_N; k++)
        r.d[k] = a.d[k] * b.v + a.v * b.d[k];
    return r;
}

static inline dual ddiv(dual a, dual b)
{
    dual r;
    r.v = a.v / b.v;
    for (int k = 0; k < DUAL_N; k++)
        r.d[k] = (a.d[k] * b.v - a.v * b.d[k]) / (b.v * b.v);
    return r;
}

static inline dual dscale(dual a, double c) { return dchain(a, c * a.v, c); }
static inline dual daddc(dual a, double c)
{
    a.v += c;
    return a;
}
static inline dual dsq(dual a) { return dmul(a, a); }
static inline dual dsqrt(dual a) { return dchain(a, sqrt(a.v), 0.5 / sqrt(a.v)); }
static inline dual dsin(dual a) { return dchain(a, sin(a.v), cos(a.v)); }
static inline dual dcos(dual a) { return dchain(a, cos(a.v), -sin(a.v)); }
static inline dual dtan(dual a) { return dchain(a, tan(a.v), 1.0 / (cos(a.v) * cos(a.v))); }
static inline dual dasin(dual a) { return dchain(a, asin(a.v), 1.0 / sqrt(1.0 - a.v * a.v)); }

static inline dual datan2(dual y, dual x)
{
    dual r;
    double den = x.v * x.v + y.v * y.v;
    r.v = atan2(y.v, x.v);
    for (int k = 0; k < DUAL_N; k++)
        r.d[k] = (x.v * y.d[k] - y.v * x.d[k]) / den;
    return r;
}

#endif /* TRIM_TEST_DUAL_H */
