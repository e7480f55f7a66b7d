/* Tests of creep_fastsim.c: linear limit against Kalker's linear theory (within 2 %) and the spin
   moment against the simplified theory's closed form, saturation at mu N, monotonicity, and the
   a = 8, b = 4 mm case of doc/reference 3.2 against CONTACT's exact result (within 3 %). */
#include "creep.h"
#include "t.h"


static feCreepInput base(double a, double b) {
  return (feCreepInput){.a = a, .b = b, .N = 1e4, .mu = 0.3, .G = 82e9, .nu = 0.28};
}

static void test_linear_limit(void) {
  static const double ab[3][2] = {{6e-3, 6e-3}, {3e-3, 6e-3}, {8e-3, 4e-3}};
  for (int c = 0; c < 3; c++) {
    for (int n = 0; n < 3; n++) {
      feCreepInput in = base(ab[c][0], ab[c][1]);
      if (n == 0) in.xi = 1e-8;
      if (n == 1) in.eta = 1e-8;
      if (n == 2) in.phi = 1e-8 / in.a;
      feCreepResult f, l;
      CHECK(fe_creep(FE_CREEP_FASTSIM, &in, &f) == FE_CREEP_OK);
      fe_creep(FE_CREEP_LINEAR, &in, &l);
      if (n == 0) NEAR_REL(f.Fx, l.Fx, 0.02);
      else NEAR_REL(f.Fy, l.Fy, 0.02);
      CHECK(f.slip == 0.0);
      /* the simplified theory's moment: (3 pi/32) G a^2 b C22 eta and -8 a^2 b^3 phi/(15 L3) */
      double a = in.a, b = in.b, L3 = M_PI * a * sqrt(a / b) / (4 * l.coef.C23 * in.G);
      if (n == 1) NEAR_REL(f.Mz, 3 * M_PI / 32 * in.G * a * a * b * l.coef.C22 * in.eta, 0.015);
      if (n == 2) NEAR_REL(f.Mz, -8 * a * a * b * b * b * in.phi / (15 * L3), 0.015);
    }
  }
}

static void test_saturation(void) {
  feCreepInput in = base(6e-3, 4e-3);
  feCreepResult f;
  for (int bound = 0; bound < 2; bound++) {
    in.bound = bound;
    in.xi = 0.5;
    in.eta = 0;
    fe_creep(FE_CREEP_FASTSIM, &in, &f);
    NEAR_REL(-f.Fx, in.mu * in.N, 1e-12);   /* full slip: every cell on the bound */
    CHECK(f.slip == 1.0);
    in.xi = 0.3;
    in.eta = 0.4;
    fe_creep(FE_CREEP_FASTSIM, &in, &f);
    NEAR_REL(hypot(f.Fx, f.Fy), in.mu * in.N, 1e-3);
  }
}

static void test_monotonic(void) {
  feCreepInput in = base(6e-3, 4e-3);
  feCreepResult f;
  double prev = 0;
  int mono = 1;
  for (double x = 1e-6; x < 0.1; x *= 1.05) {
    in.xi = x;
    fe_creep(FE_CREEP_FASTSIM, &in, &f);
    mono &= -f.Fx >= prev * (1 - 1e-12) && -f.Fx <= in.mu * in.N * (1 + 1e-12);
    prev = -f.Fx;
  }
  CHECK(mono);
}

static void test_contact_case(void) {
  /* doc/reference 3.2: a = 8, b = 4 mm, Fn = 82 kN, mu = 0.3, eta = -6.25e-4, phi = 0.625 /m:
     CONTACT exact FY/(mu Fn) = -0.6074; CONTACT's FASTSIM with elliptic bound, 44 x 44: -0.6016 */
  feCreepInput in = base(8e-3, 4e-3);
  in.N = 82e3;
  in.eta = -6.25e-4;
  in.phi = 0.625;
  feCreepResult f;
  fe_creep(FE_CREEP_FASTSIM, &in, &f);   /* default grid, elliptic bound, three flexibilities */
  printf("# default grid: FY/(mu Fn) = %.4f (exact -0.6074), MZ = %.4g N mm (exact -4.821e4)\n",
         f.Fy / (in.mu * in.N), f.Mz * 1e3);
  NEAR_REL(f.Fy / (in.mu * in.N), -0.6074, 0.03);
  NEAR(f.Fx, 0, 1e-6);
  in.nx = in.ny = 44;
  fe_creep(FE_CREEP_FASTSIM, &in, &f);
  NEAR_REL(f.Fy / (in.mu * in.N), -0.6016, 0.01);
  NEAR_REL(f.Fy / (in.mu * in.N), -0.6074, 0.03);
  NEAR_REL(f.Mz, -48.21, 0.10);   /* the simplified theory's known spin-moment error */
  /* parabolic bound: CONTACT gives -0.6118 (44 x 44) and -0.6359 (200 x 200) */
  in.bound = FE_FASTSIM_PARABOLIC;
  fe_creep(FE_CREEP_FASTSIM, &in, &f);
  NEAR_REL(f.Fy / (in.mu * in.N), -0.6359, 0.03);
}

static void test_grid_errors(void) {
  feCreepInput in = base(6e-3, 4e-3);
  feCreepResult f;
  in.xi = 1e-3;
  in.nx = FE_FASTSIM_NMAX + 1;
  CHECK(fe_creep(FE_CREEP_FASTSIM, &in, &f) == FE_CREEP_EGRID);
  in.nx = -1;
  CHECK(fe_creep(FE_CREEP_FASTSIM, &in, &f) == FE_CREEP_EGRID);
  in.nx = FE_FASTSIM_NMAX;
  in.ny = FE_FASTSIM_NMAX;
  CHECK(fe_creep(FE_CREEP_FASTSIM, &in, &f) == FE_CREEP_OK);
}

static void test_flexibility_variants(void) {
  /* one flexibility and the blend agree with three in the linear limit of pure creepage ... */
  feCreepInput in = base(6e-3, 4e-3);
  feCreepResult f3, f1, fb;
  in.eta = 1e-8;
  fe_creep(FE_CREEP_FASTSIM, &in, &f3);
  in.flex = FE_FASTSIM_FLEX1;
  fe_creep(FE_CREEP_FASTSIM, &in, &f1);
  in.flex = FE_FASTSIM_BLEND;
  fe_creep(FE_CREEP_FASTSIM, &in, &fb);
  NEAR_REL(f1.Fy, f3.Fy, 1e-9);
  NEAR_REL(fb.Fy, f3.Fy, 1e-6);
  /* ... and all saturate at mu N */
  in.eta = 0.5;
  in.phi = 1.0;
  for (int fl = 0; fl < 3; fl++) {
    in.flex = fl;
    fe_creep(FE_CREEP_FASTSIM, &in, &f1);
    NEAR_REL(hypot(f1.Fx, f1.Fy), in.mu * in.N, 0.02);
  }
}

int main(void) {
  T_RUN(test_linear_limit);
  T_RUN(test_saturation);
  T_RUN(test_monotonic);
  T_RUN(test_contact_case);
  T_RUN(test_grid_errors);
  T_RUN(test_flexibility_variants);
  return t_done();
}
