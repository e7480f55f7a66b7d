/* Tests of creep_polach.c: Polach's method against Kalker's linear theory in the small-creepage limit
   (slope (kA + kS)/2 of Kalker's, Polach 2005), pure spin against Kalker's C23 term, the closed-form
   value at eps = 1, saturation at mu Q, monotonicity and the falling friction law. */
#include "creep.h"
#include "t.h"


static feCreepInput base(void) {
  return (feCreepInput){.a = 6e-3, .b = 4e-3, .N = 8e4, .mu = 0.3, .G = 82e9, .nu = 0.28};
}

static void test_linear_limit(void) {
  /* pure xi and pure eta: Kalker's slope (the combined case follows the creepage direction with the
     weighted C_jj, so it is not Kalker's anisotropic force) */
  for (int dir = 0; dir < 2; dir++) {
    feCreepInput in = base();
    feCreepResult p, l;
    if (dir) in.eta = -2e-7;
    else in.xi = 1e-7;
    in.kA = in.kS = 1.0;   /* Polach 1999: no reduction */
    fe_creep(FE_CREEP_POLACH, &in, &p);
    fe_creep(FE_CREEP_LINEAR, &in, &l);
    NEAR_REL(dir ? p.Fy : p.Fx, dir ? l.Fy : l.Fx, 1e-4);
    in.kA = in.kS = 0;     /* defaults, dry: kA = 1, kS = 0.4 */
    fe_creep(FE_CREEP_POLACH, &in, &p);
    NEAR_REL(dir ? p.Fy : p.Fx, 0.5 * (FE_POLACH_KA + FE_POLACH_KS) * (dir ? l.Fy : l.Fx), 1e-4);
  }
}

static void test_spin_limit(void) {
  feCreepInput in = base();
  feCreepResult p, l;
  in.phi = 1e-4;
  fe_creep(FE_CREEP_POLACH, &in, &p);
  fe_creep(FE_CREEP_LINEAR, &in, &l);
  NEAR(p.Fx, 0, 1e-12);
  NEAR_REL(p.Fy, l.Fy, 1e-4);   /* -G c^3 C23 phi: (9/16)(2/3)(8/3) = 1 */
  in.phi = 1e3;                 /* large spin, full slip: the spin lateral force vanishes */
  fe_creep(FE_CREEP_POLACH, &in, &p);
  CHECK(fabs(p.Fy) < 0.05 * in.mu * in.N);
}

static void test_eps_one(void) {
  /* kA = kS = 1, pure xi with eps = 1: F = (2 mu Q/pi)(1/2 + pi/4) */
  feCreepInput in = base();
  feCreepResult p;
  feKalkerCoef k;
  fe_kalkerCoef(in.a / in.b, in.nu, &k);
  in.kA = in.kS = 1.0;
  in.xi = 4 * in.N * in.mu / (in.G * M_PI * in.a * in.b * k.C11);
  fe_creep(FE_CREEP_POLACH, &in, &p);
  NEAR_REL(-p.Fx, 2 * in.mu * in.N / M_PI * (0.5 + M_PI / 4), 1e-12);
}

static void test_saturation_monotonic(void) {
  feCreepInput in = base();
  feCreepResult p;
  double prev = 0;
  int mono = 1;
  for (double x = 1e-6; x < 1; x *= 1.05) {
    in.xi = x;
    fe_creep(FE_CREEP_POLACH, &in, &p);
    mono &= -p.Fx >= prev && -p.Fx <= in.mu * in.N;
    prev = -p.Fx;
  }
  CHECK(mono);
  in.xi = 10;   /* F/(mu Q) -> 1 - (2/pi)(1/kS - 1/kA)/eps */
  fe_creep(FE_CREEP_POLACH, &in, &p);
  NEAR_REL(-p.Fx, in.mu * in.N, 1e-3);
  in.xi = 0.3;
  in.eta = 0.4;
  fe_creep(FE_CREEP_POLACH, &in, &p);
  NEAR_REL(hypot(p.Fx, p.Fy), in.mu * in.N, 1e-2);
  NEAR_REL(p.Fx / p.Fy, 0.75, 1e-12);   /* along the creepage */
}

static void test_friction(void) {
  /* mu = mu0 ((1 - A) e^{-B w} + A): mu0 at w = 0, A mu0 for large w (dry: 0.55, 0.40, 0.60) */
  NEAR(fe_polachFriction(0.55, 0.4, 0.6, 0), 0.55, 1e-15);
  NEAR(fe_polachFriction(0.55, 0.4, 0.6, 1e3), 0.22, 1e-15);
  NEAR(fe_polachFriction(0.55, 0.4, 0.6, 1), 0.55 * (0.6 * exp(-0.6) + 0.4), 1e-15);
}

int main(void) {
  T_RUN(test_linear_limit);
  T_RUN(test_spin_limit);
  T_RUN(test_eps_one);
  T_RUN(test_saturation_monotonic);
  T_RUN(test_friction);
  return t_done();
}
