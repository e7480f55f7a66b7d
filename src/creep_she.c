/* creep_she.c - Shen-Hedrick-Elkins (1983) saturation of Kalker's linear creep forces with the
   Johnson-Vermeulen cubic; the same reduction factor is applied to the spin moment. */
#include "creep_law.h"

#include <math.h>


/* reduction factor eps = F''/F' for x = F'/(mu N): 1 - x/3 + x^2/27 below 3, 1/x above */
static double she_factor(double x) { return x < 3.0 ? 1.0 - x / 3.0 + x * x / 27.0 : 1.0 / x; }

int fe_creepShe(const feCreepInput *in, const feKalkerCoef *k, feCreepResult *out) {
  fe_creepLinear(in, k, out);
  double F = fe_norm2(out->Fx, out->Fy), muN = in->mu * in->N;
  if (F == 0.0) return FE_CREEP_OK;
  double e = muN > 0.0 ? she_factor(F / muN) : 0.0;
  out->Fx *= e;
  out->Fy *= e;
  out->Mz *= e;
  return FE_CREEP_OK;
}
