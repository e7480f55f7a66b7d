/* Tests of creep.c: input checks of fe_creep, precomputed coefficients, the work measures, rolling
   backwards (the linear theory mirrored: the spin couplings change sign), and the low-speed creepage
   helpers (reference speed, direction weight, continuity through standstill). */
#include "creep.h"
#include "t.h"

static feCreepInput base(void) {
  return (feCreepInput){.a = 6e-3, .b = 4e-3, .N = 8e4, .mu = 0.3, .G = 82e9, .nu = 0.28};
}

static void test_errors(void) {
  feCreepInput in = base();
  feCreepResult r;
  in.a = 0;
  CHECK(fe_creep(FE_CREEP_SHE, &in, &r) == FE_CREEP_EINPUT);
  in = base();
  in.nu = 0.6;
  CHECK(fe_creep(FE_CREEP_SHE, &in, &r) == FE_CREEP_EINPUT);
  in = base();
  in.xi = NAN;
  CHECK(fe_creep(FE_CREEP_POLACH, &in, &r) == FE_CREEP_EINPUT);
  in = base();
  CHECK(fe_creep((feCreepLaw)99, &in, &r) == FE_CREEP_ELAW);
  CHECK(fe_creepStrerror(FE_CREEP_ELAW)[0] != 0);
  in.N = 0;   /* no contact: zero forces, coefficients still reported */
  in.xi = 0.01;
  CHECK(fe_creep(FE_CREEP_FASTSIM, &in, &r) == FE_CREEP_OK);
  CHECK(r.Fx == 0 && r.Fy == 0 && r.Mz == 0 && r.Tg == 0 && r.coef.C11 > 3);
}

static void test_given_coefficients(void) {
  feCreepInput in = base();
  feKalkerCoef k = {1, 2, 3, 4};
  feCreepResult r;
  in.coef = &k;
  in.xi = 1e-6;
  in.eta = 1e-6;
  in.phi = 1e-4;
  fe_creep(FE_CREEP_LINEAR, &in, &r);
  double c = sqrt(in.a * in.b), G = in.G;
  NEAR_REL(r.Fx, -G * c * c * 1e-6, 1e-14);
  NEAR_REL(r.Fy, -G * c * c * 2e-6 - G * c * c * c * 3e-4, 1e-14);
  NEAR_REL(r.Mz, G * c * c * c * 3e-6 - G * c * c * c * c * 4e-4, 1e-14);
  CHECK(r.coef.C33 == 4);
  NEAR_REL(r.Tg, fabs(r.Fx * in.xi) + fabs(r.Fy * in.eta), 1e-14);
  NEAR_REL(r.Tg_spin, fabs(r.Mz * in.phi), 1e-14);
  NEAR_REL(r.sat, hypot(r.Fx, r.Fy) / (in.mu * in.N), 1e-14);
}

static void test_backward(void) {
  /* rolling towards -x = the forward problem turned 180 deg about z */
  feCreepInput in = base();
  feCreepResult f, r, h;
  in.xi = 1e-6;
  in.eta = -2e-6;
  in.phi = 1e-4;
  fe_creep(FE_CREEP_LINEAR, &in, &f);
  in.rev = 1;
  fe_creep(FE_CREEP_LINEAR, &in, &r);
  double c = sqrt(in.a * in.b), G = in.G, C22 = f.coef.C22, C23 = f.coef.C23, C33 = f.coef.C33;
  NEAR_REL(r.Fx, f.Fx, 1e-14);
  NEAR_REL(r.Fy, -G * c * c * C22 * in.eta + G * c * c * c * C23 * in.phi, 1e-13);
  NEAR_REL(r.Mz, -G * c * c * c * C23 * in.eta - G * c * c * c * c * C33 * in.phi, 1e-13);
  in.rev = 0.5;
  fe_creep(FE_CREEP_LINEAR, &in, &h);
  NEAR_REL(h.Fy, 0.5 * (f.Fy + r.Fy), 1e-13);
  /* FASTSIM: pure longitudinal creepage is symmetric in the rolling direction */
  in = base();
  in.xi = 2e-3;
  fe_creep(FE_CREEP_FASTSIM, &in, &f);
  in.rev = 1;
  fe_creep(FE_CREEP_FASTSIM, &in, &r);
  NEAR_REL(r.Fx, f.Fx, 1e-12);
  NEAR(r.Fy, 0, 1e-9);
}

static void test_reference_speed(void) {
  double vm = 0.2;
  NEAR(fe_creepageReferenceSpeed(0, vm), vm, 1e-15);
  NEAR(fe_creepageReferenceSpeed(30, vm), 30, 1e-15);
  NEAR(fe_creepageReferenceSpeed(-30, vm), 30, 1e-15);
  NEAR(fe_creepageReferenceSpeed(2 * vm, vm), 2 * vm, 1e-15);
  NEAR(fe_creepageReferenceSpeed(0, 0), FE_CREEP_VMIN, 1e-15);
  /* C1 at |V| = 2 vmin: the quadratic arrives with slope 1 */
  double e = 1e-7, s1 = (fe_creepageReferenceSpeed(2 * vm, vm) - fe_creepageReferenceSpeed(2 * vm - e, vm)) / e;
  NEAR(s1, 1, 1e-6);
  NEAR(fe_creepageBackwardWeight(10, vm), 0, 1e-15);
  NEAR(fe_creepageBackwardWeight(-10, vm), 1, 1e-15);
  NEAR(fe_creepageBackwardWeight(0, vm), 0.5, 1e-15);
  feCreepInput in = base();
  fe_creepages(0.01, -0.02, 0.5, -10, vm, &in);
  NEAR(in.xi, 1e-3, 1e-15);
  NEAR(in.eta, -2e-3, 1e-15);
  NEAR(in.phi, 0.05, 1e-15);
  NEAR(in.rev, 1, 1e-15);
  fe_creepages(0.01, 0, 0, 0, vm, &in);
  NEAR(in.xi, 0.05, 1e-15);
}

static void test_stop_and_reverse(void) {
  /* fixed slip velocities while the speed passes through zero: forces stay finite and continuous */
  for (int law = FE_CREEP_SHE; law < FE_CREEP_NLAW; law++) {
    feCreepInput in = base();
    feCreepResult r, p = {0};
    double jump = 0, muN = in.mu * in.N;
    int first = 1, finite = 1;
    for (double V = 1.0; V >= -1.0; V -= 1e-3) {
      fe_creepages(1e-4, -2e-4, 2e-3, V, 0.1, &in);
      fe_creep((feCreepLaw)law, &in, &r);
      finite &= isfinite(r.Fx) && isfinite(r.Fy) && isfinite(r.Mz) && r.sat <= 1 + 1e-9;
      if (!first && fabs(r.Fy - p.Fy) > jump) jump = fabs(r.Fy - p.Fy);
      if (!first && fabs(r.Fx - p.Fx) > jump) jump = fabs(r.Fx - p.Fx);
      p = r;
      first = 0;
    }
    CHECK(finite);
    CHECK(jump < 0.01 * muN);
  }
}

int main(void) {
  T_RUN(test_errors);
  T_RUN(test_given_coefficients);
  T_RUN(test_backward);
  T_RUN(test_reference_speed);
  T_RUN(test_stop_and_reverse);
  return t_done();
}
