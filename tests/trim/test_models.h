/* test_models.h - the hand-written models the trim tests run on (ABI descriptors). */
#ifndef TRIM_TEST_MODELS_H
#define TRIM_TEST_MODELS_H

#include "aerolin_model.h"

/* models/navion.aero transcribed by hand: 8 states, implicit in der(u), der(w). */
extern const aerolin_model trim_navion_replica;

/* A longitudinal rigid body (u w q theta; thrust de) with a parabolic drag polar,
 * no V/alpha/gamma outputs (the trim's built-in quantities are used), and a
 * fault-injection parameter u_valid_min below which f is NaN. */
extern const aerolin_model trim_longitudinal;

/* One state x, one input u: der(x) = u + jump sign(u) (no equilibrium unless jump = 0),
 * with a point "far" at u = 1e12 where the equation's scale is huge. */
extern const aerolin_model trim_scale_trap;

#endif /* TRIM_TEST_MODELS_H */
