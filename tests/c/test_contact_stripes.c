/* Tests of the semi-Hertzian strips (contact_stripes.c): a Hertzian gap at curvature ratios 0.01 to
   100 against Hertz's exact solution (contact_hertz.c, elliptic integrals by the AGM), continuity
   of the load through the birth and merge of a second lobe, the plastic limit, and the tangential
   problem on the strips against FASTSIM on the ellipse and Kalker's linear theory. */
#include <stdlib.h>
#include <string.h>

#include "contact.h"
#include "contact_stripes.h"
#include "creep.h"
#include "error.h"
#include "t.h"
#define SWEEP_FORCE_JUMPS
#include "wheelset_sweep.h"


static const double Es = 2.1e11 / (2 * (1 - 0.28 * 0.28));   // E* of two steel bodies [Pa]

/* n strips over +-half around 0 with the gap of a paraboloid: pen = delta - B y^2 */
static void hertz_strips(feStrips *s, int n, double half, double A, double B, double delta) {
  memset(s, 0, sizeof(*s));
  s->n = n;
  double w = 2 * half / n;
  for (int j = 0; j < n; j++) {
    double y = -half + (j + 0.5) * w;
    s->y[j] = s->u[j] = s->s[j] = y;
    s->w[j] = w;
    s->pen[j] = delta - B * y * y;
    s->A[j] = A;
    s->r[j] = 0.46;
  }
}

static void test_hertz_ratios(void) {
  feHertzTable t;
  fe_hertzTableInit(&t);
  double A = 1.0 / (2 * 0.46), delta = 2e-5;
  for (int i = 0; i <= 16; i++) {
    double ratio = pow(10, -2 + 0.25 * i), B = ratio * A;   // B/A from 0.01 to 100
    feHertz h;
    CHECK(fe_hertzApproach(A, B, Es, delta, &h) == FE_HERTZ_OK);
    // the strips laid as the wheel lays them: 40 over the reduced half-width sqrt(eps delta / B) x 1.25
    double half = 1.25 * sqrt(fe_stripsEps(&t, A, B) * delta / B);
    feStrips s;
    feStripsNormal o;
    hertz_strips(&s, 40, half, A, B, delta);
    CHECK(fe_stripsSolve(&s, 0, &t, Es, 0, &o) == 1);
    const feStripPatch *p = &o.patch_[0];
    printf("# B/A = %-8.3g a %.4f b %.4f area %.4f p0 %.4f N %.4f\n", ratio, p->a / h.a, p->b / h.b,
           p->area / (M_PI * h.a * h.b), p->pmax / h.p0, p->N / h.N);
    NEAR_REL(p->a, h.a, 0.02);
    NEAR_REL(p->b, h.b, 0.02);
    NEAR_REL(p->area, M_PI * h.a * h.b, 0.02);
    NEAR_REL(p->pmax, h.p0, 0.02);
    NEAR_REL(p->N, h.N, 0.01);
  }
}

/* the same gap on 96 strips over the whole rigid overlap +-sqrt(delta/B): the patch does not depend
   on how the strips are laid */
static void test_hertz_layout(void) {
  feHertzTable t;
  fe_hertzTableInit(&t);
  double A = 1.0 / (2 * 0.46), delta = 2e-5;
  for (int i = 0; i <= 4; i++) {
    double ratio = pow(10, -1 + 0.5 * i), B = ratio * A;   // 0.1 to 10: 15 strips or more in the patch
    feHertz h;
    fe_hertzApproach(A, B, Es, delta, &h);
    feStrips s;
    feStripsNormal o;
    hertz_strips(&s, 96, 1.02 * sqrt(delta / B), A, B, delta);
    CHECK(fe_stripsSolve(&s, 0, &t, Es, 0, &o) == 1);
    NEAR_REL(o.patch_[0].b, h.b, 0.02);
    NEAR_REL(o.patch_[0].area, M_PI * h.a * h.b, 0.02);
    NEAR_REL(o.patch_[0].pmax, h.p0, 0.02);
    NEAR_REL(o.patch_[0].N, h.N, 0.01);
  }
}

/* the reduction factor eps = B b^2 / delta against the exact Hertz solution, and its limits */
static void test_eps(void) {
  feHertzTable t;
  fe_hertzTableInit(&t);
  NEAR(fe_stripsEps(&t, 1, 1), 0.5, 1e-3);                 // a circle: a^2 = b^2 = delta / (2A)
  feHertz h;
  fe_hertzApproach(1.087, 0.6, Es, 1e-5, &h);              // a wheel tread on a 60E1 crown
  NEAR(fe_stripsEps(&t, 1.087, 0.6), 0.6 * h.b * h.b / 1e-5, 2e-3);
  NEAR(1.087 * h.a * h.a + 0.6 * h.b * h.b, 1e-5, 1e-9);   // A a^2 + B b^2 = delta (Hertz)
  CHECK(fe_stripsEps(&t, 1, 0.01) > 0.75);                 // wide patch: most of the overlap
  CHECK(fe_stripsEps(&t, 1, 100) < 0.25);                  // slender across: a small part of it
  NEAR(fe_stripsEps(&t, 1, 0.1) + fe_stripsEps(&t, 1, 10), 1, 2e-3);   // A and B swap roles
}

/* two paraboloids side by side whose saddle sinks into contact: the load is continuous as the
   second lobe is born and as the two merge into one patch */
static void test_merge_continuity(void) {
  feHertzTable t;
  fe_hertzTableInit(&t);
  double A = 1.087, B = 2.0, sep = 0.008, worst = 0, prevN = -1, at = 0;
  int np_seen[3] = { 0, 0, 0 };
  for (int i = 0; i <= 2000; i++) {
    double delta = 1e-6 + 1.6e-4 * i / 2000.0;      // rigid approach of the main lobe
    feStrips s;
    hertz_strips(&s, 96, 0.012, A, B, 0);
    for (int j = 0; j < s.n; j++) {
      double y = s.y[j], g1 = B * y * y, g2 = B * (y - sep) * (y - sep) + 1e-5;   // second lobe 10 um higher
      s.pen[j] = delta - fmin(g1, g2);
    }
    feStripsNormal o;
    int np = fe_stripsSolve(&s, 0, &t, Es, 0, &o);
    if (np >= 1 && np <= 2) np_seen[np]++;
    double N = 0;
    for (int k = 0; k < np; k++) N += o.patch_[k].N;
    if (prevN >= 0 && fabs(N - prevN) > worst) { worst = fabs(N - prevN); at = delta; }
    prevN = N;
  }
  printf("# two lobes: %d approaches with one patch, %d with two; largest change of N between "
         "approaches 80 nm apart %.3g %% of the last load (at %.2f um)\n", np_seen[1], np_seen[2],
         100 * worst / prevN, 1e6 * at);
  CHECK(np_seen[1] > 0 && np_seen[2] > 0);   // born, then merged
  // smooth, N ~ delta^1.5: 1.5 x 80 nm / 161 um = 0.075 % of the last load per step at most
  CHECK(worst < 0.0015 * prevN);
}

/* the load through two ties of a flat top after a steep flank, from the strips of a plastic-free
   flange contact of the sweep below (S1002 on 60E1, y = -6.36 mm, 5 mrad, strips 0.14 mm wide): the
   strip after the top rises from just below to just above the top (the lobe there dies into the
   higher one further on), and the strip before it from just below to just above the line through
   the next two (their parabola turns from concave to convex). The load may not jump: before,
   the dying lobe's peak, a parabola through the flank overshooting the top by 0.29 um, fell to the
   next one's (370 N of 103 kN), and the convex parabola's value was its middle strip's while the
   concave one's, clamped, lay a quarter of the step higher */
static double tie_load(const feHertzTable *t, double p5, double p6) {
  static const double pen_um[] = { -128.5, -40.88, 43.47, 104.6, 140.87, 152.8353, 152.8353, 152.8420,
                                   152.8294, 152.7874, 152.5, 151.9, 150.8, 149.0, 146.3, 142.6, 137.7,
                                   131.4, 123.5, 113.8, 102.0, 88.0, 71.6, 52.6, 30.8, 6.0, -22.0 };
  const int n = (int)(sizeof pen_um / sizeof pen_um[0]);
  feStrips s;
  hertz_strips(&s, n, 0.5 * n * 1.4e-4, 0.44, 0, 0);
  for (int j = 0; j < n; j++) s.pen[j] = 1e-6 * pen_um[j];
  s.pen[5] = p5;
  s.pen[6] = p6;
  feStripsNormal o;
  int np = fe_stripsSolve(&s, 0, t, Es, 0, &o);
  double N = 0;
  for (int k = 0; k < np; k++) N += o.patch_[k].N;
  return N;
}

static void test_flat_top_ties(void) {
  feHertzTable t;
  fe_hertzTableInit(&t);
  const double top = 152.8353e-6, e = 1e-15;
  double N0 = tie_load(&t, top, top - e), N1 = tie_load(&t, top, top + e);
  // strip 5 on the line through strips 6 and 7, then just below and above it (the peak at strip 7
  // leans to strip 6, whose parabola it blends in)
  double line = 2 * top - 152.8420e-6, N2 = tie_load(&t, line - e, top), N3 = tie_load(&t, line + e, top);
  printf("# flat top: the lobe's death %.3f N of %.0f N, the parabola's turn %.3f N of %.0f N\n", N1 - N0, N0,
         N3 - N2, N2);
  CHECK(N0 > 0 && N2 > 0);
  CHECK(fabs(N1 - N0) < 1e-6 * N0);
  CHECK(fabs(N3 - N2) < 1e-6 * N2);
}

/* plastic limit: with sigma_max below Hertz's peak pressure no strip exceeds it, and at the same
   load the patch is larger (solved here on the approach: the penetration that carries the load) */
static void test_plastic_limit(void) {
  feHertzTable t;
  fe_hertzTableInit(&t);
  double A = 1.087, B = 0.6, delta = 3e-5, sigma = 300e6;   // 0.6 of Hertz's peak
  feStrips s;
  feStripsNormal el, pl;
  hertz_strips(&s, 96, 1.02 * sqrt(3 * delta / B), A, B, delta);
  fe_stripsSolve(&s, 0, &t, Es, 0, &el);
  CHECK(el.patch_[0].pmax > 1.5 * sigma);
  double lo = 0, hi = 2 * delta;           // the approach carrying the elastic load, plastic
  for (int it = 0; it < 60; it++) {
    double mid = 0.5 * (lo + hi);
    fe_stripsSolve(&s, delta - mid, &t, Es, sigma, &pl);
    if ((pl.npatch ? pl.patch_[0].N : 0) < el.patch_[0].N) lo = mid; else hi = mid;
  }
  fe_stripsSolve(&s, delta - hi, &t, Es, sigma, &pl);
  printf("# plastic at %.0f MPa: p_max %.0f MPa (elastic %.0f), area %.1f mm2 (elastic %.1f)\n", 1e-6 * sigma,
         1e-6 * pl.patch_[0].pmax, 1e-6 * el.patch_[0].pmax, 1e6 * pl.patch_[0].area, 1e6 * el.patch_[0].area);
  NEAR_REL(pl.patch_[0].N, el.patch_[0].N, 1e-6);
  CHECK(pl.patch_[0].pmax <= sigma * (1 + 1e-12));
  CHECK(pl.patch_[0].area > 1.1 * el.patch_[0].area);
}

/* the serial spring: the solution is the root of ks x = N(x) (x the lowering of every penetration)
   to 1e-8 of the load, whatever the path to it, on a Hertzian gap (against Hertz's law K (delta -
   x)^1.5 with K from the unshifted strips), the same with a plastic limit, and on two lobes whose
   reductions change with the level */
static void series_root(const feStrips *s, const feHertzTable *t, double ks, double sigma, double *N, double *res) {
  feStripsNormal o, q;
  fe_stripsSolveSeries(s, ks, t, Es, sigma, &o);
  *N = 0;
  for (int k = 0; k < o.npatch; k++) *N += o.patch_[k].N;
  double x = *N / ks, Nx = 0;   // ks x = N(x) at the solution's own x
  fe_stripsSolve(s, x, t, Es, sigma, &q);
  for (int k = 0; k < q.npatch; k++) Nx += q.patch_[k].N;
  *res = fabs(ks * x - Nx) / *N;
}

static void test_series_root(void) {
  feHertzTable t;
  fe_hertzTableInit(&t);
  double A = 1.087, B = 0.6, delta = 1e-4, N, res;
  feStrips s;
  feStripsNormal o;
  hertz_strips(&s, 96, 1.02 * sqrt(delta / B), A, B, delta);
  fe_stripsSolve(&s, 0, &t, Es, 0, &o);
  double K = o.patch_[0].N / pow(delta, 1.5);
  for (int i = 0; i < 3; i++) {
    double ks = 1e8 * pow(10, i);   // soft to stiff against the contact's 1.5 N / delta
    series_root(&s, &t, ks, 0, &N, &res);
    double lo = 0, hi = delta;      // Hertz's law with the serial spring, by bisection
    for (int it = 0; it < 80; it++) {
      double mid = 0.5 * (lo + hi);
      if (ks * mid < K * pow(delta - mid, 1.5)) lo = mid; else hi = mid;
    }
    printf("# serial %.0e N/m: N %.1f N, Hertz's law %.1f N, residual %.2e\n", ks, N, ks * lo, res);
    CHECK(res < 3e-8);
    NEAR_REL(N, ks * lo, 0.01);
    series_root(&s, &t, ks, 400e6, &N, &res);
    CHECK(res < 3e-8);
  }
  // two lobes of different depths and curvatures (a saddle between them)
  feStrips g = s;
  for (int j = 0; j < g.n; j++) {
    double y = g.y[j], y1 = y + 4e-3, y2 = y - 5e-3;
    g.pen[j] = fmax(6e-5 - 2.0 * y1 * y1, 4e-5 - 0.8 * y2 * y2);
  }
  series_root(&g, &t, 1e9, 0, &N, &res);
  printf("# two lobes: N %.1f N, residual %.2e\n", N, res);
  CHECK(N > 0);
  CHECK(res < 3e-8);
}

/* tangential problem on the strips of a Hertzian patch: FASTSIM on the strips gives FASTSIM on
   the ellipse; small creepages give Kalker's linear theory, large ones full slip mu N */
/* the serial spring's root on strips laid on the real profiles (S1002 on 60E1 at 1:40: conformal
   tread patches, two patches, the flange root and the flange), where the lobes' reductions change with
   the level and the last step is taken on the held solution: at every pose of a sweep in y, pressed
   0.1 mm into the rigid contact, |ks x - N(x)| / N <= 3e-8 at the solution's own x, elastic and with
   a plastic limit of 400 MPa */
static void test_series_root_profiles(void) {
  Pair p;
  if (!CHECK(pair_build(&p, FE_CONTACT_SEMIHERTZ, FE_CREEP_FASTSIM, 0) == 0)) { printf("# %s\n", err); return; }
  static feStrips s;
  double worst[2] = { 0, 0 }, at[2] = { 0, 0 };
  int poses = 0, two = 0;
  for (int i = 0; i <= 80; i++) {
    double y = -0.010 + 2.5e-4 * i, dy, dz, dphi, N, res;
    feRigid rg;
    fe_wheelrailRigidSolve(&p.geo, y, &rg);
    for (int side = 0; side < 2; side++) {
      feZone all[FE_MAXBLEND];
      fe_wheelrailPose(&p.geo, side, y, rg.z - 1e-4, rg.phi, &dy, &dz, &dphi);
      int na = fe_wheelrailZonesAll(&p.geo, side, dy, dphi, all);
      if (!fe_stripsLay(&p.geo, side, dy, dphi, dz, all, na, &p.c.hertz, &s)) continue;
      poses++;
      for (int pl = 0; pl < 2; pl++) {
        series_root(&s, &p.c.hertz, p.c.k_serial, pl ? 400e6 : 0, &N, &res);
        if (!(res <= worst[pl])) { worst[pl] = res; at[pl] = y; }
        if (!pl) {
          feStripsNormal o;
          two += fe_stripsSolveSeries(&s, p.c.k_serial, &p.c.hertz, Es, 0, &o) > 1;
        }
      }
    }
  }
  printf("# %d wheels laid (%d with two patches): largest residual %.2e (y = %.2f mm) elastic, %.2e (y = %.2f mm) "
         "at 400 MPa\n", poses, two, worst[0], 1e3 * at[0], worst[1], 1e3 * at[1]);
  CHECK(poses > 150);
  CHECK(worst[0] <= 3e-8);
  CHECK(worst[1] <= 3e-8);
  pair_free(&p);
}

static void test_creep_on_strips(void) {
  feHertzTable t;
  fe_hertzTableInit(&t);
  double A = 1.087, B = 0.6, delta = 2e-5, G = 2.1e11 / (2 * 1.28), mu = 0.3;
  feStrips s;
  feStripsNormal o;
  hertz_strips(&s, 40, 1.25 * sqrt(fe_stripsEps(&t, A, B) * delta / B), A, B, delta);
  fe_stripsSolve(&s, 0, &t, Es, 0, &o);
  const feStripPatch *p = &o.patch_[0];
  feHertz h;
  fe_hertzApproach(A, B, Es, delta, &h);
  feKalkerCoef k;
  fe_kalkerCoef(h.a / h.b, 0.28, &k);
  struct { double xi, eta, phi; } cases[] = { { 1e-5, 0, 0 }, { 0, 1e-5, 0 }, { 2e-3, 1e-3, 0.5 }, { 0.05, 0, 0 } };
  for (int i = 0; i < 4; i++) {
    feCreepInput in = { .a = h.a, .b = h.b, .N = p->N, .mu = mu, .G = G, .nu = 0.28, .coef = &k, .nx = 40,
                        .ny = 40, .xi = cases[i].xi, .eta = cases[i].eta, .phi = cases[i].phi };
    feCreepResult st, el;
    fe_stripsCreep(&s, &o, 0, &in, 0, NULL, &st, NULL);
    fe_creep(FE_CREEP_FASTSIM, &in, &el);
    double F = fe_norm2(el.Fx, el.Fy);
    printf("# xi %g eta %g phi %g: strips Fx %.1f Fy %.1f, ellipse Fx %.1f Fy %.1f N\n", in.xi, in.eta, in.phi,
           st.Fx, st.Fy, el.Fx, el.Fy);
    NEAR(st.Fx, el.Fx, 0.03 * F);
    NEAR(st.Fy, el.Fy, 0.03 * F);
    if (i == 0) NEAR_REL(st.Fx, -G * h.a * h.b * k.C11 * in.xi, 0.05);
    if (i == 3) NEAR_REL(fe_norm2(st.Fx, st.Fy), mu * p->N, 0.01);
    fe_stripsCreep(&s, &o, 0, &in, 1, NULL, &st, NULL);   // the per-strip saturation: same limits
    if (i == 0) NEAR_REL(st.Fx, -G * h.a * h.b * k.C11 * in.xi, 0.05);
    if (i == 3) NEAR_REL(fe_norm2(st.Fx, st.Fy), mu * p->N, 0.02);
  }
}

/* ---------------------------------------------------------------- S1002 on 60E1 1:40 */

/* y = -10..10 mm in 5 um steps at yaw 0 and 5 mrad, both wheels held at Q0: through the births and
   merges of patches (tread, flange root, flange) no force may jump by more than 0.5 % of Q0, and
   every pose balances to 1e-5 Q0 (before the saddle, strip-width, grid and peak fixes of
   contact_stripes.c: jumps of 8.1 kN and about 400 poses of 4001 unbalanced; before the reduction
   factors were made continuous, the merged lobes put on the higher lobe's reduced level and the
   serial spring converged: 2 poses at 5 mrad, y = 5.225 and 5.435 mm, residuals 16.5 and 543 N) */
static void test_sweep_continuity(void) {
  Pair p;
  if (!CHECK(pair_build(&p, FE_CONTACT_SEMIHERTZ, FE_CREEP_FASTSIM, 0.01) == 0)) { printf("# %s\n", err); return; }
  const double tol = 0.005 * Q0;
  for (int k = 0; k < 2; k++) {
    double yaw = k ? 5e-3 : 0, worst_jump = 0, at_jump = 0, worst_res = 0;
    double q[6] = { 0, -0.010, 0, 0, 0, yaw }, qp[6];
    feRigid rg;
    fe_wheelrailRigidSolve(&p.geo, q[1], &rg);
    q[2] = rg.z - 1e-4;
    q[3] = rg.phi;
    feWheelResult prev[2], r[2];
    int unbalanced = 0, maxp = 0, followed = 0, changes = 0, lastnp = -1;
    for (int i = 0; i <= 4000; i++) {
      q[1] = -0.010 + 5e-6 * i;
      if (balance(&p, q, r) < 0) unbalanced++;
      worst_res = fmax(worst_res, residual(r));
      int np = r[0].npatch * 10 + r[1].npatch;
      if (lastnp >= 0 && np != lastnp) changes++;
      lastnp = np;
      for (int side = 0; side < 2; side++) if (r[side].npatch > maxp) maxp = r[side].npatch;
      if (i > 0 && step_change(r, prev) > tol) {
        followed++;
        double jump = path_jump(&p, qp, prev, q, r, tol, 24);
        if (jump > worst_jump) { worst_jump = jump; at_jump = q[1]; }
      }
      memcpy(prev, r, sizeof(r));
      memcpy(qp, q, sizeof(qp));
    }
    printf("# yaw %g mrad: %d changes of the patch count, up to %d patches per wheel; %d steps beyond %.0f N "
           "followed: largest jump %.1f N (y = %.4f mm); %d poses unbalanced, largest residual %.2f N\n", 1e3 * yaw,
           changes, maxp, followed, tol, worst_jump, 1e3 * at_jump, unbalanced, worst_res);
    CHECK(changes > 0);
    CHECK(worst_jump <= tol);          // no jump beyond what the 5 um step explains
    CHECK(unbalanced == 0);            // every pose balances to 1e-5 Q0
  }
  pair_free(&p);
}

/* around the two poses that did not balance (5 mrad, y = 5.1 .. 5.6 mm, where a tread patch is born
   beside the flange-root one), in 1 um steps: every pose balances, and neither between neighbouring
   poses nor as the wheelset is lifted or pressed by 0.5 um from each pose does a force jump by more
   than 0.05 % of Q0 (followed down to 2^-24 of the step: a continuous force changes by less, a jump
   keeps its size; before the fix, 3 poses unbalanced, and births of 1.3 kN and drops of 0.6 kN of
   the left wheel's load within 25 nm of lift at y = 5.435 mm) */
static void test_tread_birth_continuity(void) {
  Pair p;
  if (!CHECK(pair_build(&p, FE_CONTACT_SEMIHERTZ, FE_CREEP_FASTSIM, 0.01) == 0)) { printf("# %s\n", err); return; }
  const double tol = 5e-4 * Q0;
  double q[6] = { 0, 0.0051, 0, 0, 0, 5e-3 }, qp[6], worst = 0, at = 0, worst_step = 0;
  feRigid rg;
  fe_wheelrailRigidSolve(&p.geo, q[1], &rg);
  q[2] = rg.z - 1e-4;
  q[3] = rg.phi;
  feWheelResult prev[2], r[2];
  int unbalanced = 0, two = 0;
  for (int i = 0; i <= 500; i++) {
    q[1] = 0.0051 + 1e-6 * i;
    if (balance(&p, q, r) < 0) unbalanced++;
    two += r[0].npatch == 2;
    if (i > 0) {
      double d = step_change(r, prev), jump = path_jump(&p, qp, prev, q, r, tol, 24);
      worst_step = fmax(worst_step, d);
      if (jump > worst) { worst = jump; at = q[1]; }
    }
    double qa[6], qb[6];   // lifted and pressed
    feWheelResult ra[2], rb[2];
    memcpy(qa, q, sizeof qa);
    memcpy(qb, q, sizeof qb);
    qa[2] += 5e-7;
    qb[2] -= 5e-7;
    wheels(&p, qa, ra);
    wheels(&p, qb, rb);
    double jump = path_jump(&p, qa, ra, qb, rb, tol, 24);
    if (jump > worst) { worst = jump; at = q[1]; }
    memcpy(prev, r, sizeof(r));
    memcpy(qp, q, sizeof(qp));
  }
  printf("# 5 mrad, y = 5.1 .. 5.6 mm: %d poses with two patches on the left wheel, %d unbalanced; largest "
         "change per 1 um step %.1f N, largest jump %.1f N (y = %.4f mm)\n", two, unbalanced, worst_step, worst,
         1e3 * at);
  CHECK(two > 0 && two < 501);         // the tread patch is born (or merges) in the window
  CHECK(unbalanced == 0);
  CHECK(worst <= tol);
  pair_free(&p);
}

/* a wheelset pose that is not a number (a state diverging between two of the run's checks, which
   come every 8 steps) through every profile-based contact model and creep law on the strips: no
   crash, no read outside the tables (ASan and UBSan in the CI), and no wheel whose forces all come
   out finite and non-zero as if the NaN were a pose (before: the zone lookup's cell index from a
   cast of the NaN, and a crash). The wheel's spin angle (q[4]) does not enter the contact */
static void test_nan_pose(void) {
  const int kinds[3] = { FE_CONTACT_MULTIHERTZ, FE_CONTACT_SEMIHERTZ, FE_CONTACT_MHSTRIPS };
  const int laws[3] = { FE_CREEP_FASTSIM, FE_CREEP_SHE, FE_CREEP_POLACH };
  const int dofs[4] = { 1, 2, 3, 5 };
  double nan = strtod("nan", NULL);
  int cases = 0, made_up = 0;
  for (int k = 0; k < 3; k++)
    for (int l = 0; l < 3; l++) {
      Pair p;
      if (!CHECK(pair_build(&p, kinds[k], laws[l], 0.01) == 0)) { printf("# %s\n", err); return; }
      for (int d = 0; d < 4; d++) {
        double q[6] = { 0, 0.002, -1e-4, 0, 0, 1e-3 };
        q[dofs[d]] = nan;
        feWheelResult r[2];
        wheels(&p, q, r);
        for (int side = 0; side < 2; side++) {
          int finite = 0, zero = 0;
          for (int j = 0; j < 6; j++) {
            finite += isfinite(r[side].force[j]) != 0;
            zero += r[side].force[j] == 0;
          }
          made_up += finite == 6 && zero < 6;
        }
        cases++;
      }
      pair_free(&p);
    }
  printf("# %d NaN poses (3 models x 3 creep laws x 4 DOFs): %d wheels with finite forces\n", cases, made_up);
  CHECK(cases == 36);
  CHECK(made_up == 0);
}

int main(void) {
  T_RUN(test_eps);
  T_RUN(test_flat_top_ties);
  T_RUN(test_hertz_ratios);
  T_RUN(test_hertz_layout);
  T_RUN(test_merge_continuity);
  T_RUN(test_plastic_limit);
  T_RUN(test_series_root);
  T_RUN(test_series_root_profiles);
  T_RUN(test_creep_on_strips);
  T_RUN(test_sweep_continuity);
  T_RUN(test_tread_birth_continuity);
  T_RUN(test_nan_pose);
  return t_done();
}
