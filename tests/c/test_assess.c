/* Tests of assess.c: each weighting's gain against the tabulated values (ISO 8041 parameters for
   Wb, Wc, Wd, Wk, the EN 12299 variant of Wb, Sperling's B_z), the digital filters against the
   analog weightings, a sine through each weighting (rms A |W| / sqrt 2), Nadal's and Prud'homme's
   limits, N_MV, Sperling's single-sine values, T gamma and the RCF damage function by hand. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>

#include "assess.h"
#include "t.h"

static char err[FE_ERRLEN];

static void check_table(feWeight w, const double *f, const double *gain, int n, double tol) {
  for (int i = 0; i < n; i++) NEAR(cabs(fe_weightResponse(w, f[i])), gain[i], tol);
}

static void tabulated_gains(void) {
  const double f[] = { 0.5, 1, 2, 5, 10, 100 / (2 * M_PI) };
  const double wb_iso[] = { 0.3342, 0.3853, 0.4173, 1.0253, 0.9745, 0.8126 };
  const double wc[] = { 0.8431, 0.9910, 1.0117, 1.0128, 0.7762, 0.5145 };
  const double wd[] = { 0.8528, 1.0110, 0.8902, 0.4091, 0.2017, 0.1261 };
  const double wk[] = { 0.4182, 0.4825, 0.5314, 1.0388, 0.9884, 0.7718 };
  check_table(FE_WEIGHT_WB_ISO, f, wb_iso, 6, 6e-5);
  check_table(FE_WEIGHT_WC, f, wc, 6, 6e-5);
  check_table(FE_WEIGHT_WD, f, wd, 6, 6e-5);
  check_table(FE_WEIGHT_WK, f, wk, 6, 6e-5);
  const double fe[] = { 0.5, 1, 2, 4, 5, 8, 10, 100 / (2 * M_PI), 20 };
  const double wb_en[] = { 0.3354, 0.3911, 0.4367, 0.8218, 0.9570, 1.0559, 1.0484, 0.9207, 0.7979 };
  check_table(FE_WEIGHT_WB, fe, wb_en, 9, 6e-5);
  const double fb[] = { 0.5, 1, 2, 4, 5, 6, 10, 20 };
  const double bz[] = { 0.3366, 0.4891, 0.6101, 0.7728, 0.8128, 0.7921, 0.4930, 0.2140 };
  check_table(FE_WEIGHT_BZ, fb, bz, 8, 6e-5);
  NEAR(cabs(fe_weightResponse(FE_WEIGHT_BY, 5)), 1.25 * 0.8128, 1e-4);
}

/* the digital weighting at 1 kHz against the analog one, and a sine through it */
static void digital_weightings(void) {
  const double fs = 1000, f[] = { 0.8, 2, 5, 12 };
  for (int w = 0; w < FE_NWEIGHT; w++) {
    feFilter flt;
    CHECK(fe_weightFilter(&flt, (feWeight)w, fs, err, sizeof err) == FE_OK);
    for (int i = 0; i < 4; i++) {
      double a = cabs(fe_weightResponse((feWeight)w, f[i]));
      NEAR_REL(cabs(fe_filterResponse(&flt, f[i])), a, 1e-3);
      long n = (long)(40 * fs), m = (long)(10 * fs);   // 40 s; rms over the last 10 s (whole periods)
      double *x = malloc(sizeof(double) * (size_t)n), A = 0.8, sum = 0;
      for (long k = 0; k < n; k++) x[k] = A * sin(2 * M_PI * f[i] * (double)k / fs);
      fe_filterApply(&flt, x, x, n);
      for (long k = n - m; k < n; k++) sum += x[k] * x[k];
      NEAR_REL(sqrt(sum / (double)m), A * a / sqrt(2), 1e-3);
      free(x);
    }
  }
  feFilter flt;   // at 200 Hz (f2 = 100 Hz at the Nyquist frequency) the comfort band still holds
  CHECK(fe_weightFilter(&flt, FE_WEIGHT_WB, 200, err, sizeof err) == FE_OK);
  NEAR_REL(cabs(fe_filterResponse(&flt, 5)), cabs(fe_weightResponse(FE_WEIGHT_WB, 5)), 0.01);
}

static void limits_and_indices(void) {
  const double deg = M_PI / 180;
  NEAR(fe_nadal(70 * deg, 0.36), 1.2003, 1e-4);
  NEAR(fe_nadal(70 * deg, 0.30), 1.3416, 1e-4);
  NEAR(fe_nadal(60 * deg, 0.36), 0.8451, 1e-4);
  NEAR(fe_prudhomme(80e3, 1), 63.333e3, 1);      // P0 = 160 kN
  NEAR(fe_prudhomme(112.5e3, 0.85), 72.25e3, 1); // P0 = 225 kN, freight
  NEAR(fe_nmv(0.1, 0.2, 0.3), 2.2450, 1e-4);
  NEAR(fe_nvd(0.1, 0.2, 0.3, 0.25), 3 * sqrt(0.41) + 1.25, 1e-12);   // 3.170937
  NEAR(fe_nva(0.3, 0.3, 0.4, 0.1), 1.2 + 1.0 + 0.4, 1e-12);           // 4 0.3 + 2 0.5 + 4 0.1
  // a single sine a [m/s2] peak at f: Wz = (2e4 (a |B_z(f)| / sqrt 2)^2)^0.15
  NEAR(fe_sperling(0.5 * cabs(fe_weightResponse(FE_WEIGHT_BZ, 1)) / sqrt(2)), 2.6093, 2e-4);
  NEAR(fe_sperling(0.5 * cabs(fe_weightResponse(FE_WEIGHT_BZ, 5)) / sqrt(2)), 3.0387, 2e-4);
  NEAR(fe_sperling(1.0 * cabs(fe_weightResponse(FE_WEIGHT_BZ, 2)) / sqrt(2)), 3.4325, 2e-4);
}

static void wear_by_hand(void) {
  double Fx[] = { 1000, -2000, 0 }, xi[] = { 0.01, 0.005, 0.3 }, Fy[] = { -500, 3000, 0 }, eta[] = { 0.02, -0.01, 0 }, tg[3];
  fe_tgamma(Fx, xi, Fy, eta, 3, tg);
  NEAR(tg[0], 10 + 10, 1e-12);
  NEAR(tg[1], 10 + 30, 1e-12);
  NEAR(tg[2], 0, 0);
  feRcf r;
  fe_rcfRail(&r);
  NEAR(fe_rcfDamage(&r, 10), 0, 0);
  NEAR(fe_rcfDamage(&r, 20), 0, 0);
  NEAR(fe_rcfDamage(&r, 65), 1e-5, 1e-12);
  NEAR(fe_rcfDamage(&r, 120), 5e-6, 1e-12);
  NEAR(fe_rcfDamage(&r, 175), 0, 1e-15);
  NEAR(fe_rcfDamage(&r, 300), 0, 0);
  NEAR(fe_rcfDamage(&r, 42.5), 2.22e-7 * 42.5 - 4.44e-6, 2e-8);   // the published line
  fe_rcfWheel(&r);
  CHECK(fe_rcfDamage(&r, 16) > 0 && fe_rcfDamage(&r, 200) < 0);
}

int main(void) {
  T_RUN(tabulated_gains);
  T_RUN(digital_weightings);
  T_RUN(limits_and_indices);
  T_RUN(wear_by_hand);
  return t_done();
}
