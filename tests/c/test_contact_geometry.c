/* Tests of contact_geometry.c: Manchester benchmark A-2.2 (left wheel, CONTACT reference from the
   reference data, FERRO_DATA contact_benchmark/; skipped when absent), cone analytics, symmetry, the zone-table lookup against the direct
   scan, its cost, and the strip gaps. */
#include "t.h"
#include "contact_geometry.h"
#include "error.h"

#include <stdlib.h>
#include <string.h>
#include <time.h>

static char err[FE_ERRLEN];

/* rows: y_ws [mm] (CONTACT: + to the right), ycp_r [mm] (+ towards the gauge side), deltcp [rad],
   approach [mm] */
static int read_a22(double *y, double *ycp, double *delta, double *approach) {
  FILE *f = fopen(data_path("contact_benchmark/A22_CONTACT_left.txt"), "r");
  if (!f) return 0;
  char line[1024];
  int n = 0;
  while (fgets(line, sizeof line, f) && n < 32) {
    if (strncmp(line, "left ", 5)) continue;
    double v[40];
    int k = 0;
    char *p = line + 5, *e;
    while (k < 40 && (v[k] = strtod(p, &e), e != p)) { p = e; k++; }
    if (k < 30) continue;  /* columns after side: case y z roll yaw vpitch FX FY FZ patch xcp ycp zcp delta ycp_r ... */
    y[n] = v[1]; delta[n] = v[13]; ycp[n] = v[14]; approach[n] = v[27];
    n++;
  }
  fclose(f);
  return n;
}

static void a22_case(const feProfile *w, const feProfile *r, const char *label) {
  double y[32], ycp[32], dl[32], ap[32];
  NEED_DATA("contact_benchmark/A22_CONTACT_left.txt");
  int n = read_a22(y, ycp, dl, ap);
  if (!CHECK(n == 21)) return;
  feWheelRailSpec s = { .wheel = { w, w }, .rail = { r, r }, .gauge = 1.435, .flange_back = 1.360,
                        .r0 = { 0.46, 0.46 }, .rigid_only = 1 };
  feWheelRail g;
  if (!CHECK(fe_wheelrailBuild(&g, &s, err, sizeof err) == 0)) { printf("# %s\n", err); return; }
  printf("# A-2.2 left wheel, %s (rigid contact, yaw ignored)\n", label);
  printf("# y_ws_mm  ycp_r CONTACT  ferro   diff | delta CONTACT  ferro    diff | zones\n");
  double wp = 0, wd = 0;
  for (int i = 0; i < n; i++) {
    feRigid o;
    CHECK(fe_wheelrailRigidSolve(&g, -y[i] * 1e-3, &o) == 0);  /* CONTACT's y points right */
    double pos = -o.zone[0][0].u_rail * 1e3, del = o.zone[0][0].delta;
    if (y[i] == 0) {  /* conformal: gap < 10 um over 3..19 mm, no single rigid point; CONTACT's patch centre
                         must lie in the band the wheel indents at CONTACT's approach */
      double gap[400], sw = 0, su = 0, dy, dz, dphi, lo = 1, hi = -1;
      fe_wheelrailPose(&g, FE_LEFT, o.y, o.z - ap[i] * 1e-3, o.phi, &dy, &dz, &dphi);
      fe_wheelrailGaps(&g, FE_LEFT, dy, dphi, dz, -0.030, 1e-4, 400, gap);
      for (int k = 0; k < 400; k++) {
        double u = -(-0.030 + 1e-4 * k) * 1e3;
        if (gap[k] >= 0) continue;
        sw -= gap[k]; su -= gap[k] * u;
        if (u < lo) lo = u;
        if (u > hi) hi = u;
      }
      printf("# %5.1f   %8.4f  main zone %.4f, indentation band %.2f..%.2f, weighted centre %.4f\n", y[i], ycp[i],
             pos, lo, hi, su / sw);
      CHECK(ycp[i] > lo && ycp[i] < hi);
      NEAR(del, dl[i], 0.005);
      continue;
    }
    printf("# %5.1f   %8.4f  %8.4f %7.4f | %8.4f  %8.4f %8.4f | %d\n", y[i], ycp[i], pos, pos - ycp[i], dl[i], del,
           del - dl[i], o.nzone[0]);
    NEAR(pos, ycp[i], 0.5);
    NEAR(del, dl[i], 0.005);
    if (fabs(pos - ycp[i]) > wp) wp = fabs(pos - ycp[i]);
    if (fabs(del - dl[i]) > wd) wd = fabs(del - dl[i]);
  }
  printf("# largest deviation: position %.3f mm, contact angle %.4f rad\n", wp, wd);
  fe_wheelrailFree(&g);
}

static void manchester_a22_builtin_profiles(void) {
  feProfile w, r;
  CHECK(fe_profileS1002(&w, err, sizeof err) == 0);
  CHECK(fe_profileUic60(&r, 1.0 / 40, err, sizeof err) == 0);
  a22_case(&w, &r, "built-in S1002 and 60E1 1:40");
  fe_profileFree(&w);
  fe_profileFree(&r);
}

static void manchester_a22_benchmark_point_lists(void) {
  feProfile w, r;
  NEED_DATA("profiles/MBench_S1002_v3_wheel.txt");
  NEED_DATA("profiles/MBench_UIC60_v3_rail_canted1in40.txt");
  NEED_DATA("contact_benchmark/A22_CONTACT_left.txt");
  int rc = fe_profileLoad(&w, data_path("profiles/MBench_S1002_v3_wheel.txt"), &(feProfileOpts){ .kind = FE_WHEEL },
                           err, sizeof err);
  rc |= fe_profileLoad(&r, data_path("profiles/MBench_UIC60_v3_rail_canted1in40.txt"),
                        &(feProfileOpts){ .kind = FE_RAIL }, err, sizeof err);
  if (!CHECK(rc == 0)) { printf("# %s\n", err); return; }
  a22_case(&w, &r, "MBench point lists");
  fe_profileFree(&w);
  fe_profileFree(&r);
}

/* a cone on an R300-crowned rail: delta = atan(conicity), Δr = 2 conicity y with roll held at zero */
static void cone_on_crowned_rail(void) {
  feProfile c, r;
  CHECK(fe_profileCone(&c, 0.05, 0.45, -0.035, 0, err, sizeof err) == 0);
  CHECK(fe_profileUic60(&r, 0, err, sizeof err) == 0);
  feWheelRailSpec s = { .wheel = { &c, &c }, .rail = { &r, &r }, .rigid_only = 1, .no_roll = 1, .dy_max = 0.005 };
  feWheelRail g;
  if (!CHECK(fe_wheelrailBuild(&g, &s, err, sizeof err) == 0)) { printf("# %s\n", err); return; }
  NEAR(g.r0[0], 0.45, 0);
  for (double y = -0.004; y <= 0.004; y += 0.001) {
    feRigid o;
    CHECK(fe_wheelrailRigidSolve(&g, y, &o) == 0);
    NEAR(o.dr, 2 * 0.05 * y, 1e-8);
    NEAR(o.zone[0][0].delta, atan(0.05), 1e-6);
    NEAR(o.zone[0][0].k_rail, 1 / 0.08, 0.02);  /* slope 1:20 lies on the R80 arc, convex */
    NEAR(o.zone[0][0].k_wheel, 0, 1e-6);
  }
  fe_wheelrailFree(&g);
  fe_profileFree(&c);
  fe_profileFree(&r);
}

/* a 1:40 cone on 60E1 1:40 with the roll free, over the default ±20 mm: the roll that levels both
   wheels on their rails is found wherever it lies (a fixed ±0.05 rad bracket put the left wheel off
   its rail at y = -20 mm). The contact sits on the R300 crown (cone and rail inclination both 1:40);
   the roll phi = Δr / (2 e) (e: half the contact distance) moves each wheel by (r0 + R) phi across its
   rail (r0 phi at the axle's height, R phi as the contact rolls over the crown), so
   Δr = 2 gamma (y + (r0 + R) phi) = 2 gamma y / (1 - gamma (r0 + R) / e). */
static void cone_with_free_roll(void) {
  feProfile c, r;
  const double gamma = 0.025;
  CHECK(fe_profileCone(&c, gamma, 0.46, -0.035, 0, err, sizeof err) == 0);
  CHECK(fe_profileUic60(&r, 1.0 / 40, err, sizeof err) == 0);
  feWheelRailSpec s = { .wheel = { &c, &c }, .rail = { &r, &r }, .rigid_only = 1, .dy_max = 0.020, .ddy = 1e-3 };
  feWheelRail g;
  if (!CHECK(fe_wheelrailBuild(&g, &s, err, sizeof err) == 0)) { printf("# %s\n", err); return; }
  double worst_dr = 0, worst_phi = 0;
  for (int i = 0; i < g.ndy; i++) {
    const feRigid *o = fe_wheelrailRigidNode(&g, i);
    if (fabs(o->y) < 1e-3) continue;
    double e = 0.5 * (g.y_rail[0] + o->zone[0][0].u_rail + g.y_rail[1] + o->zone[1][0].u_rail);
    worst_dr = fmax(worst_dr, fabs(o->dr * (1 - gamma * (0.46 + 0.3) / e) / (2 * gamma * o->y) - 1));
    worst_phi = fmax(worst_phi, fabs(o->phi * 2 * e / o->dr - 1));
  }
  printf("# cone 1:40 on 60E1 1:40, |y| <= 20 mm: Δr against 2 gamma y / (1 - gamma (r0 + R) / e) within %.2e (relative), roll x contact"
         " distance / Δr - 1 within %.2e\n", worst_dr, worst_phi);
  CHECK(worst_dr < 2e-3);
  CHECK(worst_phi < 0.02);
  fe_wheelrailFree(&g);
  fe_profileFree(&c);
  fe_profileFree(&r);
}

static void symmetric_wheelset(void) {
  feProfile w, r;
  fe_profileS1002(&w, err, sizeof err);
  fe_profileUic60(&r, 1.0 / 40, err, sizeof err);
  feWheelRailSpec s = { .wheel = { &w, &w }, .rail = { &r, &r }, .rigid_only = 1, .dy_max = 0.008 };
  feWheelRail g;
  CHECK(fe_wheelrailBuild(&g, &s, err, sizeof err) == 0);
  NEAR(g.y_rail[0] * 1e3, 760.5326, 0.01);  /* CONTACT: ycp_tr - ycp_r = -760.5326 mm */
  for (int i = 0; i < g.ndy; i += 7) {
    const feRigid *a = fe_wheelrailRigidNode(&g, i), *b = fe_wheelrailRigidNode(&g, g.ndy - 1 - i);
    NEAR(a->dr, -b->dr, 1e-9);
    NEAR(a->phi, -b->phi, 1e-9);
    NEAR(a->z, b->z, 1e-9);
  }
  NEAR(fe_wheelrailDeltaR(&g, 0), 0, 1e-12);
  fe_wheelrailFree(&g);
  fe_profileFree(&w);
  fe_profileFree(&r);
}

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

/* the interpolated lookup against the direct scan, and its cost */
static void zone_lookup(void) {
  feProfile w, r;
  fe_profileS1002(&w, err, sizeof err);
  fe_profileUic60(&r, 1.0 / 40, err, sizeof err);
  feWheelRailSpec s = { .wheel = { &w, &w }, .rail = { &r, &r } };
  feWheelRail g;
  double t0 = now();
  if (!CHECK(fe_wheelrailBuild(&g, &s, err, sizeof err) == 0)) { printf("# %s\n", err); return; }
  printf("# build with zone tables: %.2f s (%d x %d nodes per wheel)\n", now() - t0, g.ndy, g.nphi);
  srand(1);
  int compared = 0;
  double worst_gap = 0, worst_delta = 0;
  for (int k = 0; k < 400; k++) {
    int side = k & 1;
    double dy = (rand() / (double)RAND_MAX - 0.5) * 0.016, dphi = (rand() / (double)RAND_MAX - 0.5) * 0.03;
    feZone a[FE_MAXZONE], b[FE_MAXZONE];
    int nb = fe_wheelrailScan(&g, side, dy, dphi, 0, 0, b, 1);
    double dz = -b[0].gap - 5e-5;  /* 50 um into the lowest zone */
    int na = fe_wheelrailZones(&g, side, dy, dphi, dz, a, FE_MAXZONE);
    if (!CHECK(na >= 1 && nb == 1)) continue;
    int best = 0;
    for (int i = 1; i < na; i++) if (fabs(a[i].u_rail - b[0].u_rail) < fabs(a[best].u_rail - b[0].u_rail)) best = i;
    if (fabs(a[best].u_rail - b[0].u_rail) > 1e-3) continue;  /* next to a jump of the contact point */
    compared++;
    if (fabs(a[best].gap - b[0].gap) > worst_gap) worst_gap = fabs(a[best].gap - b[0].gap);
    if (fabs(a[best].delta - b[0].delta) > worst_delta) worst_delta = fabs(a[best].delta - b[0].delta);
  }
  printf("# lookup vs scan, %d poses: gap within %.2e m, contact angle within %.2e rad\n", compared, worst_gap,
         worst_delta);
  CHECK(compared > 300);
  CHECK(worst_gap < 5e-6);
  CHECK(worst_delta < 0.02);
  feZone z[FE_MAXZONE];
  int hits = 0, N = 1000000;
  t0 = now();
  for (int k = 0; k < N; k++) hits += fe_wheelrailZones(&g, k & 1, 1e-8 * (k % 1000), 1e-6 * (k % 7), -5e-4, z, FE_MAXZONE);
  double per = (now() - t0) / N;
  printf("# lookup cost %.1f ns per call (%d zones found)\n", per * 1e9, hits);
  /* flange contact: at +8 mm the left wheel has two zones within 1 mm, the flange one steep */
  int n = fe_wheelrailZones(&g, FE_LEFT, 0.0075, 0, -0.0025, z, FE_MAXZONE);
  double maxd = 0;
  for (int i = 0; i < n; i++) if (z[i].delta > maxd) maxd = z[i].delta;
  CHECK(maxd > 1.0);
  /* a pose that is not a number (a diverging state between two of the run's checks) looks up the
     first cell, no memory beyond the tables (before: an index from (int) NaN, and a crash) */
  feZone all[FE_MAXBLEND];
  double nan = strtod("nan", NULL);
  int nn = fe_wheelrailZonesAll(&g, FE_LEFT, nan, 0, all) + fe_wheelrailZonesAll(&g, FE_RIGHT, 0, nan, all);
  printf("# NaN poses: %d zones from the first cells\n", nn);
  CHECK(nn >= 0 && nn <= 2 * FE_MAXBLEND);
  CHECK(isnan(fe_profileEval(&r, nan, NULL, NULL)));   // the NaN carried on, not cast to an index
  fe_wheelrailFree(&g);
  fe_profileFree(&w);
  fe_profileFree(&r);
}

static void strip_gaps_match_zone_gap(void) {
  feProfile w, r;
  fe_profileS1002(&w, err, sizeof err);
  fe_profileUic60(&r, 1.0 / 40, err, sizeof err);
  feWheelRailSpec s = { .wheel = { &w, &w }, .rail = { &r, &r }, .rigid_only = 1, .dy_max = 0.001 };
  feWheelRail g;
  CHECK(fe_wheelrailBuild(&g, &s, err, sizeof err) == 0);
  for (int side = 0; side < 2; side++) {
    feZone z[1];
    fe_wheelrailScan(&g, side, 0.003, 0.004, 0, 0, z, 1);
    double gap[601], lo = 1;
    fe_wheelrailGaps(&g, side, 0.003, 0.004, 0, -0.030, 1e-4, 601, gap);
    for (int k = 0; k < 601; k++) if (gap[k] < lo) lo = gap[k];
    NEAR(lo, z[0].gap, 1e-7);
  }
  fe_wheelrailFree(&g);
  fe_profileFree(&w);
  fe_profileFree(&r);
}

int main(void) {
  T_RUN(manchester_a22_builtin_profiles);
  T_RUN(manchester_a22_benchmark_point_lists);
  T_RUN(cone_on_crowned_rail);
  T_RUN(cone_with_free_roll);
  T_RUN(symmetric_wheelset);
  T_RUN(zone_lookup);
  T_RUN(strip_gaps_match_zone_gap);
  return t_done();
}
