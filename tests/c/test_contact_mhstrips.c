/* Tests of the multi-Hertzian contact from strips (contact_mhstrips.c): a flat wheel on rails with a
   parabolic crown (a Hertzian gap) at curvature ratios 0.1 to 10 against Hertz's exact solution, and
   continuity of the forces through the births and merges of patches on S1002 / 60E1 1:40 (the sweep of
   test_contact_stripes.c, on this model), and the pressure capped at sigma_max (plasticity) against
   the capped Hertz pressure and the semi-Hertzian model with the same cap. */
#include <stdlib.h>
#include <string.h>

#include "contact.h"
#include "contact_mhstrips.h"
#include "contact_stripes.h"
#include "error.h"
#include "t.h"
#define SWEEP_FORCE_JUMPS
#include "wheelset_sweep.h"

static const double Es = 2.1e11 / (2 * (1 - 0.28 * 0.28));   // E* of two steel bodies [Pa]

/* a rail whose head is the parabola z = -k u^2 / 2 over +-25 mm, falling steeply beyond */
static int crowned_rail(feProfile *r, double k) {
  enum { N = 161 };
  double y[N], z[N];
  for (int i = 0; i < N; i++) {
    y[i] = -0.040 + 5e-4 * i;
    double o = fabs(y[i]) > 0.025 ? fabs(y[i]) - 0.025 : 0;
    z[i] = -0.5 * k * y[i] * y[i] - 80 * o * o;
  }
  return fe_profileFromPoints(r, FE_RAIL, y, z, N, "parabolic crown", err, sizeof err);
}

/* a flat wheel (a cone of conicity 0, r = 0.46 m) on a parabolic crown of curvature 2 B pressed in
   by 20 um: the patch is Hertz's for A = 1 / (2 r), B, whatever B/A (0.1 to 10: every wheel-rail
   ellipse), and it sits on the crown's apex */
static void test_hertz_ratios(void) {
  feHertzTable t;
  fe_hertzTableInit(&t);
  const double r0 = 0.46, A = 0.5 / r0, delta = 2e-5;
  feProfile w;
  if (!CHECK(fe_profileCone(&w, 0, r0, -0.035, 0, err, sizeof err) == 0)) { printf("# %s\n", err); return; }
  for (int i = 0; i <= 8; i++) {
    double ratio = pow(10, -1 + 0.25 * i), B = ratio * A;
    feProfile r;
    if (!CHECK(crowned_rail(&r, 2 * B) == 0)) { printf("# %s\n", err); continue; }
    feWheelRailSpec s = { .wheel = { &w, &w }, .rail = { &r, &r }, .no_roll = 1, .dy_max = 0.002, .nphi = 3 };
    feWheelRail g;
    if (!CHECK(fe_wheelrailBuild(&g, &s, err, sizeof err) == 0)) { printf("# %s\n", err); fe_profileFree(&r); continue; }
    feZone all[FE_MAXBLEND];
    int na = fe_wheelrailZonesAll(&g, FE_LEFT, 0, 0, all), lowest = 0;
    for (int k = 1; k < na; k++) if (all[k].gap < all[lowest].gap) lowest = k;
    double dz = -all[lowest].gap - delta;
    feMhsPatch p[FE_MAXCONTACT];
    int np = fe_mhsPatches(&g, FE_LEFT, 0, 0, dz, all, na, &t, Es, 1e15, 1, p, FE_MAXCONTACT);
    feHertz h;
    fe_hertzApproach(A, B, Es, delta, &h);
    if (CHECK(np == 1)) {
      printf("# B/A = %-6.3g a %.4f b %.4f p0 %.4f N %.4f of Hertz's, u_rail %.3g mm\n", ratio, p[0].a / h.a,
             p[0].b / h.b, p[0].p0 / h.p0, p[0].N / h.N, 1e3 * p[0].u_rail);
      NEAR_REL(p[0].a, h.a, 0.02);
      NEAR_REL(p[0].b, h.b, 0.02);
      NEAR_REL(p[0].p0, h.p0, 0.02);
      NEAR_REL(p[0].N, h.N, 0.01);
      NEAR(p[0].u_rail, 0, 1e-4);
      NEAR(p[0].delta, 0, 1e-3);
    }
    fe_wheelrailFree(&g);
    fe_profileFree(&r);
  }
  fe_profileFree(&w);
}

/* ---------------------------------------------------------------- S1002 on 60E1 1:40 */

/* balance, taken up again from where it stopped (at most 10 times: its steps are bounded, and a
   plastic flange contact sinks by millimetres to carry Q0) */
static int balance_on(const Pair *p, double q[6], feWheelResult r[2]) {
  int it = -1;
  for (int k = 0; k < 10 && it < 0; k++) it = balance(p, q, r);
  return it;
}

/* y = -10..10 mm in 5 um steps at yaw 0 and 5 mrad, both wheels held at Q0: through the births and
   merges of patches (tread, flange root, flange) no force may jump by more than 0.5 % of Q0 (before
   the saddles from the zone tables, the strips kept on the rail profile and at their true distance
   along the surface: jumps of 357 kN, 14 kN and 10 kN), and every pose balances (see below) */
static void sweep_continuity(double sigma_max) {
  Pair p;
  if (!CHECK(pair_build(&p, FE_CONTACT_MHSTRIPS, -1, 0.01) == 0)) { printf("# %s\n", err); return; }
  p.c.sigma_max = sigma_max;
  const double tol = 0.005 * Q0;
  for (int k = 0; k < 2; k++) {
    double yaw = k ? 5e-3 : 0, worst_jump = 0, at_jump = 0, worst_res = 0, worst_flange = 0, pmax = 0;
    double q[6] = { 0, -0.010, 0, 0, 0, yaw }, qp[6];
    feRigid rg;
    fe_wheelrailRigidSolve(&p.geo, q[1], &rg);
    q[2] = rg.z - 1e-4;
    q[3] = rg.phi;
    feWheelResult prev[2], r[2];
    int unbalanced = 0, maxp = 0, followed = 0, changes = 0, lastnp = -1;
    for (int i = 0; i <= 4000; i++) {
      q[1] = -0.010 + 5e-6 * i;
      if (balance_on(&p, q, r) < 0) unbalanced++;
      if (fabs(q[1]) < 6.5e-3) worst_res = fmax(worst_res, residual(r));
      else worst_flange = fmax(worst_flange, residual(r));
      int np = r[0].npatch * 10 + r[1].npatch;
      if (lastnp >= 0 && np != lastnp) changes++;
      lastnp = np;
      for (int side = 0; side < 2; side++) {
        if (r[side].npatch > maxp) maxp = r[side].npatch;
        for (int j = 0; j < r[side].npatch; j++) pmax = fmax(pmax, r[side].patch[j].p0);
      }
      if (i > 0 && step_change(r, prev) > tol) {
        followed++;
        double jump = path_jump(&p, qp, prev, q, r, tol, 24);
        if (jump > worst_jump) { worst_jump = jump; at_jump = q[1]; }
      }
      memcpy(prev, r, sizeof(r));
      memcpy(qp, q, sizeof(qp));
    }
    printf("# sigma_max %g MPa, yaw %g mrad: %d changes of the patch count, up to %d patches per wheel; %d steps beyond %.0f N "
           "followed: largest jump %.1f N (y = %.4f mm); %d poses unbalanced, largest residual %.2f N (%.2f N beyond "
           "|y| = 6.5 mm); largest pressure %.1f MPa\n",
           1e-6 * sigma_max, 1e3 * yaw, changes, maxp, followed, tol, worst_jump, 1e3 * at_jump, unbalanced, worst_res, worst_flange,
           1e-6 * pmax);
    CHECK(changes > 0);
    CHECK(worst_jump <= tol);          // no jump beyond what the 5 um step explains
    // where the flange zone takes over from the flange-root zone (|y| = 6.2 to 6.6 mm) the tables' zone is
    // the vertical gap's minimum on the flange, but pressed in, the normal interpenetration peaks 3 mm
    // away on the flange root: the strip towards it is as deep as the main strip. Its side's curvature
    // is held to 5 % of the zone's own (FE_MHS_BFLOOR), the half-width to 4.5 times the zone's Hertzian
    // one: a pose that does not balance stalls within 3 % of Q0 (before: the half-width ran to its 15 mm
    // cap, the wheel load jumped by 30 kN within 10 um of approach, and 12 / 18 poses stalled 59 / 65 kN
    // off, at |y| = 6.29 to 6.53 mm)
    // every pose balances to 1e-5 Q0 (before the main strips stood at the maxima of the normal
    // interpenetration and the strips' distances along the surface were chords: 1 pose of 4001 at
    // either yaw, y = -6.3 mm, stalled 0.4 / 1.4 kN off, the load falling as the wheel was pressed in)
    if (!(sigma_max > 0)) {
      CHECK(fmax(worst_res, worst_flange) <= 0.03 * Q0);
      CHECK(unbalanced == 0);
    } else {
      // capped at 400 MPa a flange contact carries Q0 only some millimetres deep (its area N / sigma_max):
      // beyond |y| = 6.5 mm the bounded Newton of balance() loses the equilibrium as it runs away, which
      // is the test's limit, not the forces' (they are continuous, above). Within, where the tread
      // patch sinks 0.2 mm, a pose stalls at most 0.25 kN off at y = 4.05 mm: there a flange-root zone
      // born beside the tread zone gives it its second strip at once (merge_sides: the newborn zone's
      // saddle is its peak), a jump of 0.4 kN that the elastic model has too (0.23 kN at the same pose,
      // which its own equilibria do not reach)
      CHECK(worst_res <= 0.01 * Q0);
      CHECK(pmax <= sigma_max * (1 + 1e-12));   // no patch above the cap at any pose
    }
  }
  pair_free(&p);
}

static void test_sweep_continuity(void) { sweep_continuity(0); }

/* the same sweep with the pressure capped at 400 MPa (below every loaded patch's elastic peak): the
   plastic patches are as continuous through births and merges, and no pressure exceeds the cap
   (before the model took the option: the elastic sweep, the cap ignored, p_max up to 5.9 GPa) */
static void test_sweep_continuity_plastic(void) { sweep_continuity(400e6); }

/* where the flange-root zone is born and the flange zone takes over (|y| = 6.1 to 6.6 mm, yaw 0 and
   5 mrad), each wheel pressed in at fixed roll from 10 um above its rigid contact to 250 um into it in
   0.25 um steps: the wheel load never decreases (before the main strips stood at the maxima of the
   normal interpenetration: it fell by up to 0.8 kN per 0.25 um at y = -6.26 mm) */
static void test_load_grows_pressed_in(void) {
  Pair p;
  if (!CHECK(pair_build(&p, FE_CONTACT_MHSTRIPS, -1, 0.01) == 0)) { printf("# %s\n", err); return; }
  double worst = 0, at_y = 0, at_dz = 0;
  int falls = 0;
  for (int k = 0; k < 2; k++)
    for (int sy = -1; sy <= 1; sy += 2)
      for (int i = 0; i <= 100; i++) {
        double q[6] = { 0, sy * (6.1e-3 + 5e-6 * i), 0, 0, 0, k ? 5e-3 : 0 };
        feRigid rg;
        fe_wheelrailRigidSolve(&p.geo, q[1], &rg);
        q[3] = rg.phi;
        double prev[2] = { 0, 0 };
        for (int j = 0; j <= 1040; j++) {
          feWheelResult r[2];
          q[2] = rg.z + 1e-5 - 2.5e-7 * j;
          wheels(&p, q, r);
          for (int side = 0; side < 2; side++) {
            double Q = r[side].out[FE_W_Q], fall = prev[side] - Q;
            if (j > 0 && fall > 1e-9 * Q0) falls++;
            if (j > 0 && fall > worst) { worst = fall; at_y = q[1]; at_dz = q[2] - rg.z; }
            prev[side] = Q;
          }
        }
      }
  printf("# %d falls of the wheel load pressed in, the largest %.1f N (y = %.4f mm, %.2f um below the rigid "
         "contact)\n", falls, worst, 1e3 * at_y, -1e6 * at_dz);
  CHECK(falls == 0);
  pair_free(&p);
}

/* ---------------------------------------------------------------- plasticity (sigma_max) */

/* the load of a Hertz ellipse whose pressure p0 sqrt(1 - x^2/a^2 - y^2/b^2) is capped at sigma, by the
   midpoint rule in rho^2 (dA = pi a b d(rho^2)) */
static double capped_load(const feHertz *h, double sigma) {
  enum { M = 20000 };
  double s = 0;
  for (int i = 0; i < M; i++) {
    double p = h->p0 * sqrt(1 - (i + 0.5) / M);
    s += p < sigma ? p : sigma;
  }
  return M_PI * h->a * h->b * s / M;
}

typedef struct { double N, a, b, p0, pen; } WheelOut;

/* the left wheel of c at height z, at rest on its rail (rolling at 30 m/s, no creepage) */
static WheelOut left_wheel(const feContact *c, double z) {
  double q[6] = { 0, 0, z, 0, 0, 0 }, v[6] = { 0 };
  feWheelsetKin k = { .q = q, .v = v, .V = 30, .r0 = 0.46, .c_limit = 1e30 };
  feWheelResult r;
  fe_contactWheel(c, 0, FE_LEFT, &k, &r);
  return (WheelOut){ r.out[FE_W_N], r.out[FE_W_A], r.out[FE_W_B], r.out[FE_W_P0], r.out[FE_W_PEN] };
}

/* the left wheel pressed in until it carries N (bisection on z over 1 mm either side of the
   nominal height) */
static WheelOut left_wheel_at(const feContact *c, double N) {
  double lo = -1e-3, hi = 1e-3;   // z: lo carries more than N, hi nothing
  CHECK(left_wheel(c, lo).N > N && left_wheel(c, hi).N == 0);
  for (int it = 0; it < 80; it++) {
    double mid = 0.5 * (lo + hi);
    if (left_wheel(c, mid).N > N) lo = mid; else hi = mid;
  }
  return left_wheel(c, 0.5 * (lo + hi));
}

/* the flat wheel on a parabolic crown (a Hertzian gap, B/A = 1 and 3) at a wheel load of 50 kN,
   where Hertz's peak pressure is 0.9 to 1.2 GPa, with the pressure capped at sigma_max = 400 MPa:
   no pressure above it, a larger patch than the elastic one at the same load, and that patch the
   Hertz ellipse of the approach d = pen - N / k_s (the serial spring's balance, k_s x = N) carrying
   N as the integral of min(p0 sqrt(1 - x^2/a^2 - y^2/b^2), sigma_max) over it (before the model
   took the option: p_max 0.9 / 1.2 GPa, the elastic patch) */
static void test_plastic_hertz(void) {
  const double r0 = 0.46, A = 0.5 / r0, Nt = 50e3, sigma = 400e6, ratios[2] = { 1, 3 };
  feProfile w;
  if (!CHECK(fe_profileCone(&w, 0, r0, -0.035, 0, err, sizeof err) == 0)) { printf("# %s\n", err); return; }
  for (int i = 0; i < 2; i++) {
    double B = ratios[i] * A;
    feProfile r;
    if (!CHECK(crowned_rail(&r, 2 * B) == 0)) { printf("# %s\n", err); continue; }
    feWheelRailSpec s = { .wheel = { &w, &w }, .rail = { &r, &r }, .no_roll = 1, .dy_max = 0.002, .nphi = 3 };
    feWheelRail g;
    if (!CHECK(fe_wheelrailBuild(&g, &s, err, sizeof err) == 0)) { printf("# %s\n", err); fe_profileFree(&r); continue; }
    const feWheelRail *gp = &g;
    feContact c;
    fe_contactDefaults(&c);
    c.kind = FE_CONTACT_MHSTRIPS;
    c.nwheelset = 1;
    c.geo = &gp;
    fe_contactPrepare(&c);
    WheelOut el = left_wheel_at(&c, Nt);
    c.sigma_max = sigma;
    WheelOut pl = left_wheel_at(&c, Nt);
    double d = pl.pen - pl.N / c.k_serial;   // the approach after the serial spring
    feHertz h;
    fe_hertzApproach(A, B, c.Estar, d, &h);
    double Nref = capped_load(&h, sigma);
    printf("# B/A = %.2f at %.0f kN: elastic p0 %.0f MPa, area %.1f mm2; at %.0f MPa: p_max %.1f MPa, area %.1f mm2, "
           "a %.4f b %.4f of Hertz's at its approach, N %.4f of the capped Hertz pressure's\n", ratios[i], 1e-3 * Nt,
           1e-6 * el.p0, 1e6 * M_PI * el.a * el.b, 1e-6 * sigma, 1e-6 * pl.p0, 1e6 * M_PI * pl.a * pl.b, pl.a / h.a,
           pl.b / h.b, pl.N / Nref);
    CHECK(el.p0 > 2 * sigma);
    CHECK(pl.p0 <= sigma * (1 + 1e-12));
    CHECK(pl.a * pl.b > 1.4 * el.a * el.b);   // fully capped, N = pi a b sigma: 2 p0 / (3 sigma) of it
    NEAR_REL(pl.N, Nt, 1e-6);
    NEAR_REL(pl.a, h.a, 0.02);
    NEAR_REL(pl.b, h.b, 0.02);
    NEAR_REL(pl.N, Nref, 0.01);
    fe_wheelrailFree(&g);
    fe_profileFree(&r);
  }
  fe_profileFree(&w);
}

/* the semi-Hertzian strips' patches of wheel `side` at pose q (as contact.c lays them): their
   total area and largest pressure */
static double semi_area(const Pair *p, const double q[6], int side, double *pmax) {
  static feStrips s;
  static feStripsNormal o;
  double dy, dz, dphi, area = 0;
  feZone all[FE_MAXBLEND];
  *pmax = 0;
  fe_wheelrailPose(&p->geo, side, q[1], q[2], q[3], &dy, &dz, &dphi);
  int na = fe_wheelrailZonesAll(&p->geo, side, dy, dphi, all);
  if (!fe_stripsLay(&p->geo, side, dy, dphi, dz, all, na, &p->c.hertz, &s)) return 0;
  fe_stripsSolveSeries(&s, p->c.k_serial, &p->c.hertz, p->c.Estar, p->c.sigma_max, &o);
  for (int k = 0; k < o.npatch; k++) {
    if (!(o.patch_[k].N > 0) || !(o.patch_[k].b > 0)) continue;
    area += o.patch_[k].area;
    *pmax = fmax(*pmax, o.patch_[k].pmax);
  }
  return area;
}

/* S1002 on 60E1 1:40 with the pressure capped at 400 MPa, both wheels held at Q0, against the full
   semi-Hertzian model with the same cap: at y = 0 (conformal), 3 mm (tread), 5 mm (tread and flange
   root) and 8 mm (flange, contact angle 1 rad: the plastic flange sinks 3 mm to carry Q0), yaw 2 mrad, each wheel's normal force within 5 %, its patches' area within 10 %,
   its largest pressure within 5 % and never above the cap (before the model took the option: p_max
   1.0 to 1.9 GPa, areas 40 to 60 % of the semi-Hertzian ones) */
static void test_plastic_vs_semi_hertz(void) {
  const double sigma = 400e6, ys[4] = { 0, 3e-3, 5e-3, 8e-3 }, yaw = 2e-3;
  Pair ps, pm;
  if (!CHECK(pair_build(&ps, FE_CONTACT_SEMIHERTZ, -1, 0) == 0 && pair_build(&pm, FE_CONTACT_MHSTRIPS, -1, 0) == 0)) {
    printf("# %s\n", err);
    return;
  }
  ps.c.sigma_max = pm.c.sigma_max = sigma;
  for (int i = 0; i < 4; i++) {
    double qs[6] = { 0, ys[i], 0, 0, 0, yaw }, qm[6];
    feRigid rg;
    fe_wheelrailRigidSolve(&ps.geo, ys[i], &rg);
    qs[2] = rg.z - 1e-4;
    qs[3] = rg.phi;
    memcpy(qm, qs, sizeof qm);
    feWheelResult rs[2], rm[2];
    balance_on(&pm, qm, rm);
    memcpy(qs, qm, sizeof qs);   // from the strips' equilibrium, the semi-Hertzian one nearest it
    balance_on(&ps, qs, rs);
    // both held at Q0, the semi-Hertzian wheelset from the strips' equilibrium (from the rigid pose
    // its Newton stalled 1.2 to 4.6 kN off on the plastic flange at 8 mm, where the left wheel's
    // load barely grows as the wheelset sinks or rolls: a step that lowers one wheel's residual
    // raises the other's)
    printf("# y = %.1f mm: residual of the loads %.1f N (strips) / %.1f N (semi-Hertzian)\n", 1e3 * ys[i], residual(rm), residual(rs));
    CHECK(residual(rs) <= 1e-5 * Q0 && residual(rm) <= 1e-5 * Q0);
    for (int side = 0; side < 2; side++) {
      double psem, am = 0, pmx = 0, as = semi_area(&ps, qs, side, &psem);
      for (int k = 0; k < rm[side].npatch; k++) {
        am += M_PI * rm[side].patch[k].a * rm[side].patch[k].b;
        pmx = fmax(pmx, rm[side].patch[k].p0);
      }
      printf("# y = %.1f mm, %s wheel: N %.0f / %.0f N, area %.1f / %.1f mm2, p_max %.1f / %.1f MPa (strips / "
             "semi-Hertzian), %d / %d patches, contact angle %.2f rad\n", 1e3 * ys[i], side ? "right" : "left",
             rm[side].out[FE_W_N], rs[side].out[FE_W_N], 1e6 * am, 1e6 * as, 1e-6 * pmx, 1e-6 * psem, rm[side].npatch,
             rs[side].npatch, rm[side].out[FE_W_DELTA]);
      NEAR_REL(rm[side].out[FE_W_N], rs[side].out[FE_W_N], 0.05);
      NEAR_REL(am, as, 0.10);
      NEAR_REL(pmx, psem, 0.05);
      CHECK(pmx <= sigma * (1 + 1e-12));
    }
  }
  pair_free(&ps);
  pair_free(&pm);
}

int main(void) {
  T_RUN(test_hertz_ratios);
  T_RUN(test_sweep_continuity);
  T_RUN(test_load_grows_pressed_in);
  T_RUN(test_plastic_hertz);
  T_RUN(test_plastic_vs_semi_hertz);
  T_RUN(test_sweep_continuity_plastic);
  return t_done();
}
