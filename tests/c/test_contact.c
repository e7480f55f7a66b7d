/* Tests of contact.c: the multi-Hertzian wheel loads are continuous functions of the wheelset's
   pose through every birth, death, split and merge of contact zones (a quasi-static sweep under
   load of S1002 wheels on 60E1 1:40 rails), and the normal damping never makes a zone pull or
   carry a force its elastic indentation does not. */
#include <math.h>
#include <string.h>

#include "contact.h"
#include "error.h"
#include "t.h"
#include "wheelset_sweep.h"


/* the largest change of one zone's normal force between two neighbouring poses: zones paired by
   their rail position (nearest within 1 mm), a zone without a partner counted with all its force */
static double zone_jump(const feWheelResult *a, const feWheelResult *b) {
  double worst = 0;
  for (int pass = 0; pass < 2; pass++) {
    const feWheelResult *x = pass ? b : a, *y = pass ? a : b;
    for (int i = 0; i < x->npatch; i++) {
      int best = -1;
      for (int j = 0; j < y->npatch; j++)
        if (fabs(x->patch[i].u_rail - y->patch[j].u_rail) < 1e-3 &&
            (best < 0 || fabs(x->patch[i].u_rail - y->patch[j].u_rail) < fabs(x->patch[i].u_rail - y->patch[best].u_rail)))
          best = j;
      double d = best < 0 ? x->patch[i].N : fabs(x->patch[i].N - y->patch[best].N);
      if (d > worst) worst = d;
    }
  }
  return worst;
}

/* the larger change between r and prev, of a wheel's total N or of one zone's */
static double step_change(const feWheelResult r[2], const feWheelResult prev[2]) {
  double worst = 0;
  for (int side = 0; side < 2; side++) {
    worst = fmax(worst, fabs(r[side].out[FE_W_N] - prev[side].out[FE_W_N]));
    worst = fmax(worst, zone_jump(&r[side], &prev[side]));
  }
  return worst;
}

/* y = -10..10 mm in 1 um steps at yaw 0 and 5 mrad, the wheelset held at each y with both wheels at
   Q0: the poses a vehicle goes through. Where a zone comes into or leaves the contact the load moves
   between zones at several hundred newtons per micrometre (a flange zone gains load tan(delta)
   times faster than the wheel moves), and the balanced pose can move fast; so between neighbouring
   poses the forces are followed along the straight path, halved where they change by more than
   0.5 % of the static load: no force may jump by more than that */
static void sweep_under_load_is_continuous(void) {
  Pair p;
  if (!CHECK(pair_build(&p, -1, -1, 0) == 0)) { printf("# %s\n", err); return; }
  const double tol = 0.005 * Q0;
  for (int k = 0; k < 2; k++) {
    double yaw = k ? 5e-3 : 0, worst = 0, worst_jump = 0, at = 0, at_jump = 0;
    double q[6] = { 0, -0.010, 0, 0, 0, yaw }, qp[6];
    feRigid rg;
    fe_wheelrailRigidSolve(&p.geo, q[1], &rg);
    q[2] = rg.z - 1e-4;
    q[3] = rg.phi;
    feWheelResult prev[2], r[2];
    int unbalanced = 0, maxzones = 0, followed = 0;
    for (int i = 0; i <= 20000; i++) {
      q[1] = -0.010 + 1e-6 * i;
      if (balance(&p, q, r) < 0) unbalanced++;
      for (int side = 0; side < 2; side++) if (r[side].npatch > maxzones) maxzones = r[side].npatch;
      double d = i > 0 ? step_change(r, prev) : 0;
      if (d > worst) { worst = d; at = q[1]; }
      if (d > tol) {
        followed++;
        double jump = path_jump(&p, qp, prev, q, r, tol, 24);
        if (jump > worst_jump) { worst_jump = jump; at_jump = q[1]; }
      }
      memcpy(prev, r, sizeof(r));
      memcpy(qp, q, sizeof(qp));
    }
    printf("# yaw %g mrad: largest change of a wheel's or a zone's N between poses 1 um apart %.1f N at "
           "y = %.4f mm; %d such changes beyond %.0f N (0.5 %% of the static load) followed along the "
           "path: largest jump %.1f N (y = %.4f mm); up to %d zones; %d poses balanced to 0.5 N only "
           "approximately\n", 1e3 * yaw, worst, 1e3 * at, followed, tol, worst_jump, 1e3 * at_jump,
           maxzones, unbalanced);
    CHECK(unbalanced < 10);
    CHECK(maxzones >= 2);
    CHECK(worst_jump <= tol);
  }
  pair_free(&p);
}

/* a zone at a small indentation approached fast carries at most twice its elastic force; pulled
   away fast it carries nothing, never a pull */
static void normal_damping_is_bounded_by_the_elastic_force(void) {
  Pair p;
  if (!CHECK(pair_build(&p, -1, -1, 0) == 0)) { printf("# %s\n", err); return; }
  feRigid rg;
  fe_wheelrailRigidSolve(&p.geo, 0, &rg);
  double q[6] = { 0, 0, rg.z - 2e-6, rg.phi, 0, 0 };
  static const double still[6] = { 0 };
  feWheelsetKin k = { .q = q, .v = still, .V = 30, .r0 = 0.46, .c_limit = 1e30 };
  feWheelResult rest, down, up;
  fe_contactWheel(&p.c, 0, FE_LEFT, &k, &rest);
  double v_down[6] = { 0, 0, -1, 0, 0, 0 }, v_up[6] = { 0, 0, 1, 0, 0, 0 };
  k.v = v_down;
  fe_contactWheel(&p.c, 0, FE_LEFT, &k, &down);
  k.v = v_up;
  fe_contactWheel(&p.c, 0, FE_LEFT, &k, &up);
  printf("# 2 um indentation: N %.1f N at rest, %.1f N approaching at 1 m/s, %.1f N leaving\n",
         rest.out[FE_W_N], down.out[FE_W_N], up.out[FE_W_N]);
  CHECK(rest.out[FE_W_N] > 0);
  CHECK(down.out[FE_W_N] <= 2 * rest.out[FE_W_N] * (1 + 1e-12));
  CHECK(down.out[FE_W_N] > rest.out[FE_W_N]);
  CHECK(up.out[FE_W_N] == 0);
  pair_free(&p);
}

/* the root of K x^1.5 = ks (dn - x) by bisection on x in [0, dn] to the last bit */
static double series_bisect(double K, double ks, double dn) {
  double lo = 0, hi = dn;
  for (int it = 0; it < 2000; it++) {
    double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    if (K * mid * sqrt(mid) > ks * (dn - mid)) hi = mid; else lo = mid;
  }
  return 0.5 * (lo + hi);
}

/* each zone's normal force is the Hertz contact (K1 x^1.5, K1 from fe_hertzUnitTab for the zone's
   curvatures) in series with the serial spring (ks (dn - x)), its approach x solved to round-off: every patch of
   both wheels at three lateral shifts (one and two zones, the flange) and serial stiffnesses from
   1e6 to 1e14 N/m (the Hertz share from almost all to almost nothing: the solver's table and the
   paths beyond it) against a bisection of the same equation */
static void serial_spring_split_to_round_off(void) {
  Pair p;
  if (!CHECK(pair_build(&p, -1, -1, 0) == 0)) { printf("# %s\n", err); return; }
  static const double still[6] = { 0 };
  double worst = 0;
  int patches = 0;
  for (double ks = 1e6; ks <= 1.01e14; ks *= 10) {
    p.c.k_serial = ks;
    for (int iy = 0; iy < 3; iy++) {
      double y = (double[]){ 0, 0.004, 0.0085 }[iy];
      feRigid rg;
      fe_wheelrailRigidSolve(&p.geo, y, &rg);
      double q[6] = { y, 0, rg.z - 4e-5, rg.phi, 0, 0 };
      feWheelsetKin k = { .q = q, .v = still, .V = 30, .r0 = 0.46, .c_limit = 1e30 };
      for (int side = 0; side < 2; side++) {
        feWheelResult r;
        fe_contactWheel(&p.c, 0, side, &k, &r);
        double dy, dz, dphi;
        fe_wheelrailPose(&p.geo, side, q[1], q[2], q[3], &dy, &dz, &dphi);
        feZone zone[FE_MAXCONTACT];
        int nz = fe_wheelrailZones(&p.geo, side, dy, dphi, dz, zone, FE_MAXCONTACT), np = 0;
        for (int i = 0; i < nz && np < r.npatch; i++) {
          double cd = cos(zone[i].delta), dn = zone[i].pen * cd, A = 0.5 * cd / zone[i].r;
          double B = fmax(0.5 * (zone[i].k_wheel + zone[i].k_rail), FE_HERTZ_TAB_RMIN * A), a1, b1, K1;
          if (!(dn > 0) || !fe_hertzUnitTab(&p.c.hertz, A, B, p.c.Estar, &a1, &b1, &K1)) continue;
          /* the Hertz approach x, seen in the semi-axis a = a1 sqrt(x) (N = ks (dn - x) loses the
             digits dn and x share when the serial spring is the stiffer, in either solution) */
          double x = series_bisect(K1, ks, dn), a = a1 * sqrt(x);
          worst = fmax(worst, fabs(r.patch[np].a - a) / a);
          np++;
        }
        patches += np;
      }
    }
  }
  printf("# %d patches: Hertz approach (semi-axis a) within %.2e of the bisected series root\n", patches, worst);
  CHECK(patches >= 9 * 6);
  CHECK(worst < 1e-14);
  pair_free(&p);
}

/* a zone of the tables born at a saddle starts from zero load; a neighbour dying into a zone hands
   its share back: the indentation rule at its limits */
static void zone_indentation_limits(void) {
  feZone z;
  memset(&z, 0, sizeof z);
  z.weight = 1;
  z.pen = 5e-5;
  z.depth = z.depth2 = 0;
  z.share = z.share2 = 1;
  NEAR(fe_zoneIndentation(&z), 5e-5, 1e-18);          /* alone: the geometric indentation */
  z.share = 0;
  NEAR(fe_zoneIndentation(&z), 0, 1e-18);             /* born at its saddle */
  z.depth = z.depth2 = 2e-5;
  z.share = 1;
  NEAR(fe_zoneIndentation(&z), 5e-5, 1e-18);          /* its neighbour gone */
  z.share = 0.5;
  double half = fe_zoneIndentation(&z);
  CHECK(half > 2e-5 && half < 5e-5);
  z.pen = 1.5e-5;
  NEAR(fe_zoneIndentation(&z), 1.5e-5, 1e-18);        /* below the saddle: its own */
  z.weight = 0.25;
  NEAR(fe_zoneIndentation(&z), 0.25 * 1.5e-5, 1e-18); /* faded in a blend */
}

/* the share rule in full: the load measure p^1.5 of the zone's region, its share beyond each saddle,
   the indentation x^(2/3) of the total (libm's cbrt here), to round-off over a range of depths */
static void zone_indentation_share_rule(void) {
  feZone z;
  memset(&z, 0, sizeof z);
  z.weight = 0.8;
  z.depth = 2e-5;
  z.depth2 = 6e-5;
  z.share = 0.6;
  z.share2 = 0.3;
  double worst = 0;
  for (double pen = 2.1e-5; pen < 4e-4; pen *= 1.07) {
    z.pen = pen;
    double lm1 = pow(z.depth, 1.5), lm2 = pow(fmin(pen, z.depth2), 1.5);
    double lm3 = pen > z.depth2 ? pow(pen, 1.5) - pow(z.depth2, 1.5) : 0;
    double x = lm1 + z.share * (lm2 - lm1 + z.share2 * lm3), c = cbrt(x);
    worst = fmax(worst, fabs(fe_zoneIndentation(&z) / (z.weight * c * c) - 1));
  }
  printf("# share rule: worst relative deviation %.2e\n", worst);
  CHECK(worst < 1e-14);
}

int main(void) {
  T_RUN(zone_indentation_limits);
  T_RUN(zone_indentation_share_rule);
  T_RUN(normal_damping_is_bounded_by_the_elastic_force);
  T_RUN(serial_spring_split_to_round_off);
  T_RUN(sweep_under_load_is_continuous);
  return t_done();
}
