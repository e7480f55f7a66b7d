/* Tests of creep_kalker.c: the coefficients against the nu = 0.28 and nu = 0.25 columns of
   doc/reference contact-mechanics.md 2.2 (Kalker's Table E.3), against CONTACT's exact-theory runs
   (3.1), the asymptotes, and the linear forces against CONTACT's raw totals. */
#include "creep.h"
#include "t.h"

/* a/b, then C11 C22 C23 C33 at nu = 0.28 and at nu = 0.25 (doc/reference 2.2) */
static const double REF[19][9] = {
  {0.1, 3.441, 2.521, 0.496, 8.580, 3.31, 2.52, 0.473, 8.28},
  {0.2, 3.496, 2.634, 0.622, 4.397, 3.37, 2.63, 0.603, 4.27},
  {0.3, 3.561, 2.758, 0.731, 3.032, 3.44, 2.75, 0.715, 2.96},
  {0.4, 3.648, 2.892, 0.838, 2.364, 3.53, 2.88, 0.823, 2.32},
  {0.5, 3.734, 3.026, 0.943, 1.958, 3.62, 3.01, 0.929, 1.93},
  {0.6, 3.833, 3.160, 1.045, 1.698, 3.72, 3.14, 1.03, 1.68},
  {0.7, 3.920, 3.303, 1.156, 1.510, 3.81, 3.28, 1.14, 1.50},
  {0.8, 4.019, 3.438, 1.266, 1.375, 3.91, 3.41, 1.25, 1.37},
  {0.9, 4.118, 3.572, 1.377, 1.270, 4.01, 3.54, 1.36, 1.27},
  {1.0, 4.226, 3.705, 1.488, 1.187, 4.12, 3.67, 1.47, 1.19},
  {1 / 0.9, 4.325, 3.849, 1.610, 1.104, 4.22, 3.81, 1.59, 1.11},
  {1 / 0.8, 4.465, 4.035, 1.772, 1.031, 4.36, 3.99, 1.75, 1.04},
  {1 / 0.7, 4.644, 4.261, 1.975, 0.952, 4.54, 4.21, 1.95, 0.965},
  {1 / 0.6, 4.883, 4.559, 2.259, 0.876, 4.78, 4.50, 2.23, 0.892},
  {1 / 0.5, 5.204, 4.971, 2.657, 0.799, 5.10, 4.90, 2.62, 0.819},
  {1 / 0.4, 5.673, 5.568, 3.289, 0.723, 5.57, 5.48, 3.24, 0.747},
  {1 / 0.3, 6.446, 6.516, 4.393, 0.644, 6.34, 6.40, 4.32, 0.674},
  {1 / 0.2, 7.892, 8.308, 6.759, 0.564, 7.78, 8.14, 6.63, 0.601},
  {1 / 0.1, 11.832, 13.112, 14.945, 0.476, 11.7, 12.8, 14.6, 0.526},
};

static void test_table_nu028(void) {
  double worst = 0;
  for (int i = 0; i < 19; i++) {
    feKalkerCoef k;
    CHECK(fe_kalkerCoef(REF[i][0], 0.28, &k) == FE_CREEP_OK);
    double c[4] = {k.C11, k.C22, k.C23, k.C33};
    for (int j = 0; j < 4; j++) {
      NEAR_REL(c[j], REF[i][1 + j], 1e-3);   /* the reference is rounded to 4 digits */
      if (fabs(c[j] / REF[i][1 + j] - 1) > worst) worst = fabs(c[j] / REF[i][1 + j] - 1);
    }
  }
  printf("# nu = 0.28: worst relative deviation from the reference column %.1e\n", worst);
}

static void test_table_nu025(void) {
  for (int i = 0; i < 19; i++) {
    feKalkerCoef k;
    fe_kalkerCoef(REF[i][0], 0.25, &k);
    NEAR_REL(k.C11, REF[i][5], 1e-9);
    NEAR_REL(k.C22, REF[i][6], 1e-9);
    NEAR_REL(k.C23, REF[i][7], 1e-9);
    NEAR_REL(k.C33, REF[i][8], 1e-9);
  }
}

static void test_contact_runs(void) {
  /* CONTACT exact theory, nu = 0.28 (doc/reference 3.1): C11, C22, C23 within 1.3 %, C33 within 6 % */
  static const double run[3][5] = {
    {1.0, 4.251, 3.736, 1.482, 1.207}, {0.5, 3.770, 3.054, 0.942, 1.998}, {2.0, 5.251, 5.033, 2.662, 0.845}};
  for (int i = 0; i < 3; i++) {
    feKalkerCoef k;
    fe_kalkerCoef(run[i][0], 0.28, &k);
    NEAR_REL(k.C11, run[i][1], 0.013);
    NEAR_REL(k.C22, run[i][2], 0.013);
    NEAR_REL(k.C23, run[i][3], 0.013);
    NEAR_REL(k.C33, run[i][4], 0.06);
  }
}

static void test_asymptotes(void) {
  const double nu = 0.28;
  feKalkerCoef k, lo, hi;
  /* a << b: C11 -> pi^2/(4(1-nu)), C22 -> pi^2/4 (Kalker) */
  fe_kalkerCoef(1e-4, nu, &k);
  NEAR_REL(k.C11, M_PI * M_PI / (4 * (1 - nu)), 1e-3);
  NEAR_REL(k.C22, M_PI * M_PI / 4, 1e-3);
  /* a >> b: C23 -> 2 pi/(3 g^1.5 ((1-nu) L - 2 + 4 nu)), L = ln(16/g^2) */
  double g = 1e-4, L = log(16 / (g * g));
  fe_kalkerCoef(1 / g, nu, &k);
  NEAR_REL(k.C23, 2 * M_PI / (3 * pow(g, 1.5) * ((1 - nu) * L - 2 + 4 * nu)), 2e-3);
  /* continuous where the table meets the asymptotes, on both sides */
  for (int side = 0; side < 2; side++) {
    fe_kalkerCoef(side ? 1 / 0.0999999 : 0.0999999, nu, &lo);
    fe_kalkerCoef(side ? 1 / 0.1000001 : 0.1000001, nu, &hi);
    NEAR_REL(lo.C11, hi.C11, 1e-5);
    NEAR_REL(lo.C22, hi.C22, 1e-5);
    NEAR_REL(lo.C23, hi.C23, 1e-5);
    NEAR_REL(lo.C33, hi.C33, 1e-5);
  }
  CHECK(fe_kalkerCoef(0, nu, &k) == FE_CREEP_EINPUT);
  CHECK(fe_kalkerCoef(1, 0.6, &k) == FE_CREEP_EINPUT);
}

static void test_smooth_between_nodes(void) {
  /* monotone in a/b between the nodes (C11, C22, C23 grow with a/b, C33 falls) */
  feKalkerCoef p, k;
  fe_kalkerCoef(0.05, 0.28, &p);
  int mono = 1;
  for (double r = 0.05; r < 20; r *= 1.01) {
    fe_kalkerCoef(r, 0.28, &k);
    mono &= k.C11 >= p.C11 && k.C22 >= p.C22 && k.C23 >= p.C23 && k.C33 <= p.C33;
    p = k;
  }
  CHECK(mono);
}

static void test_linear_forces(void) {
  /* CONTACT raw totals, 6 x 6 mm, G = 82 GPa, nu = 0.28 (doc/reference 3.1) */
  feCreepInput in = {.a = 6e-3, .b = 6e-3, .N = 1e4, .mu = 10, .G = 82e9, .nu = 0.28};
  feCreepResult r;
  in.xi = 1e-6;
  fe_creep(FE_CREEP_LINEAR, &in, &r);
  NEAR_REL(r.Fx, -12.55, 0.013);
  NEAR(r.Fy, 0, 1e-12);
  in.xi = 0;
  in.eta = 1e-6;
  fe_creep(FE_CREEP_LINEAR, &in, &r);
  NEAR_REL(r.Fy, -11.03, 0.013);
  NEAR_REL(r.Mz, 26.25e-3, 0.013);
  in.eta = 0;
  in.phi = 1e-4;   /* 1e-7 / mm */
  fe_creep(FE_CREEP_LINEAR, &in, &r);
  NEAR_REL(r.Fy, -2.652, 0.013);
  NEAR_REL(r.Mz, -12.83e-3, 0.02);
}

int main(void) {
  T_RUN(test_table_nu028);
  T_RUN(test_table_nu025);
  T_RUN(test_contact_runs);
  T_RUN(test_asymptotes);
  T_RUN(test_smooth_between_nodes);
  T_RUN(test_linear_forces);
  return t_done();
}
