/* toy_model.h - a hand-written 3-state model implementing the aerolin_model ABI, and a wrong twin. */
#ifndef AEROLIN_TEST_TOY_MODEL_H
#define AEROLIN_TEST_TOY_MODEL_H

#include "aerolin_model.h"

/* States u [ft/s], w [ft/s], q [rad/s]; inputs de [rad], thrust [lbf];
 * parameters (index, default):
 *   0 mass 100, 1 Xd 5e-4, 2 Zw -2, 3 Zde -0.3, 4 Ma -5, 5 Mwd -0.004,
 *   6 Mq -1.2, 7 Mde -8, 8 tau 0.05, 9 Zqd 0, 10 Kud 0
 *   der(u) = thrust/mass - Xd u^2 - q w - Kud der(u)^2
 *   der(w) = Zw w + u q + Zde u de + Zqd der(q)
 *   der(q) = Ma w/u + Mwd der(w) + Mq q + Mde de
 *   output aoa = w/u + tau der(w)
 * With Zqd = Kud = 0 the only implicit term is Mwd der(w). */
enum { TOY_MASS, TOY_XD, TOY_ZW, TOY_ZDE, TOY_MA, TOY_MWD, TOY_MQ, TOY_MDE, TOY_TAU, TOY_ZQD,
       TOY_KUD, TOY_NP };

extern const aerolin_model toy_model;
/* Identical except that its jac returns df_q/dw (M_w) too large by 1e-3 relative. */
extern const aerolin_model toy_model_wrong;
/* Identical to toy_model except that f returns NaN in f[w] when u > 1000. */
extern const aerolin_model toy_model_nan_fast;

#endif
