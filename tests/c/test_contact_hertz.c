/* Tests of contact_hertz.c against analytic and published references: elliptic integrals (A&S values),
   the classical Hertz m, n table of doc/reference, the circular-contact formulas, the inverse
   (approach-driven) path, the contact stiffness and the table fast path. */
#include "contact_hertz.h"
#include "t.h"


static void test_elliptic_integrals(void) {
  /* m = k^2 = 1 - g^2 -> K(m), E(m) (Abramowitz & Stegun 17.3; 25-digit values); column 0 is g */
  static const double ref[][3] = {
    {0.70710678118654752, 1.854074677301371918, 1.350643881047675503},
    {0.31622776601683793, 2.578092113348173188, 1.104774732704073326},
    {0.1, 3.695637362989874678, 1.015993545025223936},
    {1e-3, 8.294051463615439985, 1.000003897026172061},
  };
  for (int i = 0; i < 4; i++) {
    double K, E;
    fe_ellipKebd(ref[i][0], &K, &E, 0, 0);
    NEAR_REL(K, ref[i][1], 1e-13);
    NEAR_REL(E, ref[i][2], 1e-13);
  }
  double K, E, B, D;
  fe_ellipKebd(1.0, &K, &E, &B, &D);
  NEAR(K, M_PI / 2, 1e-15);
  NEAR(E, M_PI / 2, 1e-15);
  NEAR(B, M_PI / 4, 1e-15);
  NEAR(D, M_PI / 4, 1e-15);
  /* no cancellation near the circle: D - B = (K - 2E + g^2 K)/k^2 -> 0 smoothly */
  fe_ellipKebd(1.0 - 1e-12, &K, &E, &B, &D);
  NEAR(D, M_PI / 4, 1e-11);
  NEAR(B, M_PI / 4, 1e-11);
}

static void test_mn_table(void) {
  /* doc/reference contact-mechanics.md 2.1: theta, A/B, b/a, m, n (4 decimals) */
  static const double tab[][5] = {
    {10, 0.00765, 0.0470, 6.6115, 0.3110}, {20, 0.03109, 0.1080, 3.8160, 0.4121},
    {30, 0.07180, 0.1806, 2.7306, 0.4931}, {40, 0.13247, 0.2656, 2.1357, 0.5673},
    {50, 0.21744, 0.3652, 1.7541, 0.6407}, {60, 0.33333, 0.4826, 1.4858, 0.7171},
    {70, 0.49029, 0.6225, 1.2851, 0.7999}, {80, 0.70409, 0.7916, 1.1278, 0.8927},
    {90, 1.0, 1.0, 1.0, 1.0},
  };
  for (int i = 0; i < 9; i++) {
    /* A/B from theta exactly: cos(theta) = (B - A)/(A + B) with B = 1 */
    double ct = cos(tab[i][0] * M_PI / 180.0), A = (1.0 - ct) / (1.0 + ct), m, n, g;
    NEAR(A, tab[i][1], 6e-6);
    CHECK(fe_hertzMn(A, 1.0, &m, &n) == FE_HERTZ_OK);
    NEAR(m, tab[i][3], 6e-5);
    NEAR(n, tab[i][4], 6e-5);
    fe_hertzAxisRatio(A, &g);
    NEAR(g, tab[i][2], 6e-5);
  }
  /* the classical table (Timoshenko & Goodier) at 30 and 60 degrees: 2.731/0.493, 1.486/0.717 */
  double m, n;
  fe_hertzMn(0.0717968, 1.0, &m, &n);
  NEAR(m, 2.731, 6e-4);
  NEAR(n, 0.493, 6e-4);
}

static void test_ratio_roundtrip(void) {
  for (double g = 2e-5; g < 1.0; g *= 1.7) {
    double r = fe_hertzRatio(g), g2;
    CHECK(fe_hertzAxisRatio(r, &g2) == FE_HERTZ_OK);
    NEAR_REL(g2, g, 1e-12);
  }
  double g;
  CHECK(fe_hertzAxisRatio(1e-12, &g) == FE_HERTZ_ESLENDER);
}

static void test_circle(void) {
  /* equal curvatures: a = b, delta = a^2/R, N = 4 E* a^3/(3R), 1/R = A + B (Johnson 4.22) */
  double R = 0.25, A = 1.0 / (2 * R), Es = 82e9 / (1 - 0.28), N = 1e5;
  feHertz h;
  CHECK(fe_hertzForce(A, A, Es, N, &h) == FE_HERTZ_OK);
  NEAR_REL(h.a, h.b, 1e-14);
  NEAR_REL(h.a, cbrt(3 * N * R / (4 * Es)), 1e-13);
  NEAR_REL(h.delta, h.a * h.a / R, 1e-13);
  NEAR_REL(h.p0, 3 * N / (2 * M_PI * h.a * h.a), 1e-14);
  NEAR_REL(h.kn, 2 * Es * h.a, 1e-12);   /* dN/d(delta) = 2 E* a */
}

static void test_wheel_rail(void) {
  /* 920 mm wheel with flat tread on a 300 mm rail crown: wheel curvature in x, rail in y */
  double A, B, Es = fe_hertzEstar(2.1e11, 0.3, 2.1e11, 0.3), N = 1e5, m, n;
  CHECK(fe_hertzCurvatures(1 / 0.46, 0, 0, 1 / 0.3, &A, &B) == FE_HERTZ_OK);
  NEAR(Es, 2.1e11 / (2 * (1 - 0.09)), 1);
  feHertz h;
  CHECK(fe_hertzForce(A, B, Es, N, &h) == FE_HERTZ_OK);
  fe_hertzMn(A, B, &m, &n);
  double f = cbrt(3 * N / (4 * Es * (A + B)));
  NEAR_REL(h.a, m * f, 1e-12);   /* A < B: major axis in rolling direction */
  NEAR_REL(h.b, n * f, 1e-12);
  CHECK(h.a > h.b);
  /* swapping the curvatures swaps the axes */
  feHertz hs;
  fe_hertzForce(B, A, Es, N, &hs);
  NEAR_REL(hs.a, h.b, 1e-12);
  NEAR_REL(hs.b, h.a, 1e-12);
  /* N = 3 p0 pi a b / 2 and delta = (A+B) b_minor^2 K/E */
  NEAR_REL(h.N, 2 * M_PI * h.a * h.b * h.p0 / 3, 1e-14);
  NEAR_REL(h.delta, (A + B) * h.b * h.b * h.K / h.E, 1e-12);
  /* concave wheel (hollow tread, lateral radius 0.5 m) on the 0.3 m crown: still positive B */
  CHECK(fe_hertzCurvatures(1 / 0.46, -1 / 0.5, 0, 1 / 0.3, &A, &B) == FE_HERTZ_OK);
  NEAR(B, 0.5 * (1 / 0.3 - 1 / 0.5), 1e-12);
  /* conformal to the point of no contact: error */
  CHECK(fe_hertzCurvatures(1 / 0.46, -1 / 0.3, 0, 1 / 0.3, &A, &B) == FE_HERTZ_ECURV);
  CHECK(fe_hertzCurvatures(1 / 0.46, -1 / 0.2, 0, 1 / 0.3, &A, &B) == FE_HERTZ_ECURV);
  CHECK(fe_hertzForce(1, -1, Es, N, &h) == FE_HERTZ_ECURV);
  CHECK(fe_hertzForce(0, 1, Es, N, &h) == FE_HERTZ_ECURV);
  CHECK(fe_hertzForce(1, 1, 0, N, &h) == FE_HERTZ_EMAT);
  CHECK(fe_hertzForce(1, 1, Es, 0, &h) == FE_HERTZ_NOCONTACT && h.a == 0 && h.N == 0);
  CHECK(fe_hertzApproach(1, 1, Es, -1e-6, &h) == FE_HERTZ_NOCONTACT && h.kn == 0);
  NEAR(fe_hertzWheelCurvature(0.5, M_PI / 3), 1.0, 1e-14);
}

static void test_approach_inverse(void) {
  double A = 1.087, B = 1.667, Es = 1.2e11;
  for (double N = 1e3; N < 3e5; N *= 3) {
    feHertz h, h2;
    fe_hertzForce(A, B, Es, N, &h);
    CHECK(fe_hertzApproach(A, B, Es, h.delta, &h2) == FE_HERTZ_OK);
    NEAR_REL(h2.N, N, 1e-12);
    NEAR_REL(h2.a, h.a, 1e-12);
    NEAR_REL(h2.b, h.b, 1e-12);
    /* N ~ delta^(3/2): stiffness against a central difference */
    feHertz hp, hm;
    double d = h.delta * 1e-5;
    fe_hertzApproach(A, B, Es, h.delta + d, &hp);
    fe_hertzApproach(A, B, Es, h.delta - d, &hm);
    NEAR_REL(h2.kn, (hp.N - hm.N) / (2 * d), 1e-8);
  }
}

static void test_table(void) {
  static feHertzTable t;
  fe_hertzTableInit(&t);
  double worst = 0, Es = 1.2e11;
  for (double r = 1.1e-6; r <= 1.0; r *= 1.013) {
    for (int flip = 0; flip < 2; flip++) {
      double A = flip ? 0.9 : 0.9 * r, B = flip ? 0.9 * r : 0.9, N = 7e4;
      feHertz e, f, e2, f2;
      fe_hertzForce(A, B, Es, N, &e);
      fe_hertzForceTab(&t, A, B, Es, N, &f);
      fe_hertzApproach(A, B, Es, e.delta, &e2);
      fe_hertzApproachTab(&t, A, B, Es, e.delta, &f2);
      double d[] = {f.a / e.a, f.b / e.b, f.delta / e.delta, f.p0 / e.p0,
                    f2.N / e2.N, f2.a / e2.a, f2.b / e2.b, f2.kn / e2.kn};
      for (int k = 0; k < 8; k++)
        if (fabs(d[k] - 1) > worst) worst = fabs(d[k] - 1);
    }
  }
  printf("# table path: worst relative deviation from the exact path %.2e\n", worst);
  CHECK(worst < 1e-4);
  feHertz f;   /* outside the table: exact fallback */
  CHECK(fe_hertzForceTab(&t, 1e-8, 1.0, Es, 1e4, &f) == FE_HERTZ_OK && f.a > 0);
  CHECK(fe_hertzForceTab(&t, -1.0, 1.0, Es, 1e4, &f) == FE_HERTZ_ECURV);
}

/* the unit-approach solution of the multi-Hertzian contact: the table path at delta = 1 to the bit,
   the exact Hertz solution (N = K1 delta^1.5, semi-axes a1 sqrt(delta)) within the table's accuracy */
static void test_unit_table(void) {
  static feHertzTable t;
  fe_hertzTableInit(&t);
  double Es = 1.2e11, worst = 0;
  int same = 1;
  for (double r = 1.1e-6; r <= 1.0; r *= 1.05)
    for (int flip = 0; flip < 2; flip++) {
      double A = flip ? 0.9 : 0.9 * r, B = flip ? 0.9 * r : 0.9, a1, b1, K1;
      feHertz f, e;
      same = same && fe_hertzUnitTab(&t, A, B, Es, &a1, &b1, &K1) == 1;
      fe_hertzApproachTab(&t, A, B, Es, 1.0, &f);
      same = same && a1 == f.a && b1 == f.b && K1 == f.N;
      fe_hertzApproach(A, B, Es, 1e-4, &e);   /* scaled: N ~ delta^1.5, a, b ~ delta^0.5 */
      double d[] = { K1 * 1e-6 / e.N, a1 * 1e-2 / e.a, b1 * 1e-2 / e.b };
      for (int k = 0; k < 3; k++) worst = fmax(worst, fabs(d[k] - 1));
    }
  CHECK(same);   /* found in the table, and the same bits as the approach-driven path */
  printf("# unit solution: worst relative deviation from the exact Hertz solution %.2e\n", worst);
  CHECK(worst < 1e-6);
  double a1 = -1, b1 = -1, K1 = -1;
  CHECK(fe_hertzUnitTab(&t, 1e-8, 1.0, Es, &a1, &b1, &K1) == 0 && a1 == -1);   /* outside: caller falls back */
  CHECK(fe_hertzUnitTab(&t, -1.0, 1.0, Es, &a1, &b1, &K1) == 0);
}

int main(void) {
  T_RUN(test_elliptic_integrals);
  T_RUN(test_mn_table);
  T_RUN(test_ratio_roundtrip);
  T_RUN(test_circle);
  T_RUN(test_wheel_rail);
  T_RUN(test_approach_inverse);
  T_RUN(test_table);
  T_RUN(test_unit_table);
  return t_done();
}
