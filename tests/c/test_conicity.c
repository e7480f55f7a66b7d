/* Tests of conicity.c: the EN 15302 Annex B integration on analytic Δr functions, on the standard's
   reference Δr tables, and the acceptance cases E1-E4 (R-UIC519 A, B, H, I on S-UIC519-A) computed
   from the profiles through contact_geometry.c, against the EN 15302 reference data (FERRO_DATA,
   en15302/; skipped when absent). */
#include "t.h"
#include "conicity.h"
#include "error.h"
#include "model.h"

#include <stdlib.h>
#include <string.h>

static char err[FE_ERRLEN];

/* reads up to 4 numeric columns of a data file (mm as stored); returns the row count */
static int read_columns(const char *rel, double c[4][200]) {
  FILE *f = fopen(data_path(rel), "r");
  if (!f) return 0;
  char line[256];
  int n = 0;
  while (fgets(line, sizeof line, f) && n < 200) {
    double v[4] = { 0, 0, 0, 0 };
    if (line[0] == '#' || sscanf(line, "%lf %lf %lf %lf", &v[0], &v[1], &v[2], &v[3]) < 2) continue;
    for (int k = 0; k < 4; k++) c[k][n] = v[k];
    n++;
  }
  fclose(f);
  return n;
}

static void cone_gives_its_conicity(void) {
  double y[201], dr[201];
  for (int i = 0; i < 201; i++) { y[i] = -0.01 + 1e-4 * i; dr[i] = 2 * 0.15 * y[i]; }
  feDeltaR d;
  CHECK(fe_deltarInit(&d, y, dr, 201, err, sizeof err) == 0);
  for (double a = 0.001; a < 0.0095; a += 0.002) {
    double t;
    CHECK(fe_conicityEn15302(&d, a, &t) == 0);
    NEAR(t, 0.15, 1e-4);
  }
  double t;
  CHECK(fe_conicityEn15302(&d, 0.0101, &t) == FE_ERROR);  /* cycle leaves the table */
  fe_deltarFree(&d);
}

static void flat_delta_r_has_zero_conicity(void) {
  double y[] = { -0.01, -0.002, 0.002, 0.01 }, dr[] = { -0.002, 0, 0, 0.002 }, t = 1;
  feDeltaR d;
  CHECK(fe_deltarInit(&d, y, dr, 4, err, sizeof err) == 0);
  CHECK(fe_conicityEn15302(&d, 0.0015, &t) == 0);
  NEAR(t, 0, 1e-12);
  CHECK(fe_conicityEn15302(&d, 0.004, &t) == 0);
  CHECK(t > 0);
  fe_deltarFree(&d);
}

/* the method on the standard's own Δr tables reproduces the reference conicity */
static void reference_delta_r_gives_reference_conicity(void) {
  static double c[4][200], r[4][200];
  for (int e = 1; e <= 4; e++) {
    char f1[64], f2[64];
    snprintf(f1, sizeof f1, "en15302/E%d_delta_r.txt", e);
    snprintf(f2, sizeof f2, "en15302/E%d_reference_conicity.txt", e);
    if (!t_have_data(f1) || !t_have_data(f2)) continue;
    int n = read_columns(f1, c), na = read_columns(f2, r);
    if (!CHECK(n > 100 && na > 60)) return;
    for (int i = 0; i < n; i++) { c[0][i] *= 1e-3; c[1][i] *= 1e-3; }
    feDeltaR d;
    CHECK(fe_deltarInit(&d, c[0], c[1], n, err, sizeof err) == 0);
    int tested = 0, worst = 0;
    double dev = 0;
    for (int i = 0; i < na; i++) {
      double t;
      if (fe_conicityEn15302(&d, r[0][i] * 1e-3, &t)) continue;  /* the table ends at 6.8 / 7.1 mm */
      tested++;
      if (fabs(t - r[1][i]) > dev) { dev = fabs(t - r[1][i]); worst = i; }
    }
    printf("# E%d from the reference Δr: %d amplitudes, largest deviation %.4f at %.1f mm\n", e, tested,
           dev, r[0][worst]);
    CHECK(tested >= 58);
    CHECK(dev < 0.001);  /* the reference values are printed to 3 decimals */
    fe_deltarFree(&d);
  }
}

/* E1-E4: wheels R-UIC519-A/B/H/I on rail S-UIC519-A, gauge 1435, flange back 1360, r0 460 mm,
   roll neglected (EN 15302 Δr convention). The tables behind the point files hold z to 0.001 mm, so the
   rolling radius is the mean over the 1 µm contact band (r_band); Δr tabulated every 0.01 mm so that the
   conicity does not smear a jump over a 0.1 mm interval. */
static int build_case(int e, feProfile *w, feProfile *rail, feWheelRail *g) {
  const char *W = "ABHI";
  char f[64];
  snprintf(f, sizeof f, "en15302/profile_RUIC519%c.txt", W[e - 1]);
  if (fe_profileLoad(w, data_path(f), &(feProfileOpts){ .kind = FE_WHEEL, .unit_mm = 1 }, err, sizeof err)) return -1;
  if (fe_profileLoad(rail, data_path("en15302/profile_SUIC519A.txt"),
                      &(feProfileOpts){ .kind = FE_RAIL, .unit_mm = 1, .top_at_origin = 1 }, err, sizeof err)) return -1;
  feWheelRailSpec s = { .wheel = { w, w }, .rail = { rail, rail }, .gauge = 1.435, .flange_back = 1.360,
                        .r0 = { 0.46, 0.46 }, .dy_max = 0.0085, .ddy = 1e-5, .rigid_only = 1, .no_roll = 1,
                        .r_band = 1e-6 };
  return fe_wheelrailBuild(g, &s, err, sizeof err);
}

/* the points that miss, measured and explained in doc/contact_geometry.md (|y| in mm; both signs miss) */
static int known_dr_miss(int e, double y) {
  static const double miss[5][16] = { { 0 }, { 4.5, 4.6, 5.9, 6.1, 6.2 }, { 0 }, { 0 },
                                      { 4.9, 5.0, 5.1, 5.2, 5.3, 5.4, 6.0, 6.1, 6.4, 6.5 } };
  for (int k = 0; k < 16 && miss[e][k] > 0; k++) if (fabs(fabs(y) - miss[e][k]) < 1e-6) return 1;
  return 0;
}
static int known_band_miss(int e, double a) { return e == 3 && fabs(a - 2.6) < 1e-6; }

/* Δr at the listed y: misses beyond 0.05 mm that are not known fail; points next to a jump of the
   reference (step > 0.5 mm) are counted apart */
static void check_delta_r(int e, const feWheelRail *g, double c[4][200], int n) {
  int miss = 0, jumps = 0, jump_miss = 0, unknown = 0;
  double worst = 0, worst_jump = 0;
  for (int i = 0; i < n; i++) {
    double d = fabs(fe_wheelrailDeltaR(g, c[0][i] * 1e-3) * 1e3 - c[1][i]);
    int near_jump = (i > 0 && fabs(c[1][i] - c[1][i - 1]) > 0.5) || (i + 1 < n && fabs(c[1][i + 1] - c[1][i]) > 0.5);
    if (near_jump) {
      jumps++;
      if (d > 0.05) jump_miss++;
      if (d > worst_jump) worst_jump = d;
      continue;
    }
    if (d > worst) worst = d;
    if (d <= 0.05) continue;
    miss++;
    if (!known_dr_miss(e, c[0][i])) { unknown++; printf("#   E%d y %.1f mm: Δr off by %.3f mm\n", e, c[0][i], d); }
  }
  printf("# E%d: Δr within 0.05 mm at %d of %d points away from jumps (largest deviation %.3f mm); next to a"
         " jump: %d points, %d beyond 0.05 mm (largest %.3f mm)\n", e, n - jumps - miss, n - jumps, worst, jumps,
         jump_miss, worst_jump);
  CHECK(unknown == 0);
}

static void check_conicity(int e, const feWheelRail *g, double r[4][200], int na) {
  feDeltaR d;
  CHECK(fe_deltarFromWheelrail(&d, g, err, sizeof err) == 0);
  int out = 0, unknown = 0;
  for (int i = 0; i < na; i++) {
    double t = -1;
    fe_conicityEn15302(&d, r[0][i] * 1e-3, &t);
    if (t <= r[2][i] + 5e-4 && t >= r[3][i] - 5e-4) continue;  /* the band is printed to 3 decimals */
    out++;
    unknown += !known_band_miss(e, r[0][i]);
    printf("#   E%d amplitude %.1f mm: tan ge %.4f outside [%.3f, %.3f] (reference %.3f)\n", e, r[0][i], t,
           r[3][i], r[2][i], r[1][i]);
  }
  printf("# E%d: tan ge inside the band at %d of %d amplitudes\n", e, na - out, na);
  CHECK(unknown == 0);
  fe_deltarFree(&d);
}

static void en15302_cases_from_profiles(void) {
  static double c[4][200], r[4][200];
  for (int e = 1; e <= 4; e++) {
    feProfile w, rail;
    feWheelRail g;
    char f0[64], f1[64], f2[64];
    snprintf(f0, sizeof f0, "en15302/profile_RUIC519%c.txt", "ABHI"[e - 1]);
    snprintf(f1, sizeof f1, "en15302/E%d_delta_r.txt", e);
    snprintf(f2, sizeof f2, "en15302/E%d_reference_conicity.txt", e);
    if (!t_have_data(f0) || !t_have_data("en15302/profile_SUIC519A.txt") || !t_have_data(f1) || !t_have_data(f2))
      continue;
    if (!CHECK(build_case(e, &w, &rail, &g) == 0)) { printf("# %s\n", err); continue; }
    int n = read_columns(f1, c), na = read_columns(f2, r);
    CHECK(n > 100 && na > 60);
    check_delta_r(e, &g, c, n);
    check_conicity(e, &g, r, na);
    fe_wheelrailFree(&g);
    fe_profileFree(&w);
    fe_profileFree(&rail);
  }
}

/* E5: wheels R-UIC519-A on both sides, diameters 920 mm (right) and 918 mm (left), rail S-UIC519-A:
   Δr is offset by -1 mm, so the limit cycle sits off centre. Reference tan ge and its band from
   EN 15302:2008 Annex E case E5 (a selection of amplitudes; band ± min(0.05, 0.5 tan ge), Annex F).
   With the Δr table ending at ±8.5 mm the cycle at 8.2 mm amplitude does not fit: no value, and the
   reach names how far it goes. */
static void e5_offset_cycle_and_the_table_reach(void) {
  static const double ref[][2] = { { 1.0, 0.280 }, { 2.0, 0.272 }, { 3.0, 0.261 }, { 4.0, 0.269 },
                                   { 5.0, 0.307 }, { 6.0, 0.395 }, { 7.0, 0.492 }, { 7.5, 0.623 } };
  feProfile w, rail;
  feWheelRail g;
  NEED_DATA("en15302/profile_RUIC519A.txt");
  NEED_DATA("en15302/profile_SUIC519A.txt");
  if (!CHECK(fe_profileLoad(&w, data_path("en15302/profile_RUIC519A.txt"),
                             &(feProfileOpts){ .kind = FE_WHEEL, .unit_mm = 1 }, err, sizeof err) == 0)) return;
  if (!CHECK(fe_profileLoad(&rail, data_path("en15302/profile_SUIC519A.txt"),
                             &(feProfileOpts){ .kind = FE_RAIL, .unit_mm = 1, .top_at_origin = 1 }, err, sizeof err) == 0)) return;
  feWheelRailSpec s = { .wheel = { &w, &w }, .rail = { &rail, &rail }, .gauge = 1.435, .flange_back = 1.360,
                        .r0 = { 0.459, 0.460 }, .dy_max = 0.0085, .ddy = 1e-5, .rigid_only = 1, .no_roll = 1,
                        .r_band = 1e-6 };
  if (!CHECK(fe_wheelrailBuild(&g, &s, err, sizeof err) == 0)) { printf("# %s\n", err); return; }
  feDeltaR d;
  CHECK(fe_deltarFromWheelrail(&d, &g, err, sizeof err) == 0);
  NEAR(d.y[d.n / 2], 0, 1e-12);                 /* the centre node, y = 0: Δr = -1 mm there */
  NEAR(d.dr[d.n / 2], -1e-3, 1e-6);
  for (int i = 0; i < (int)(sizeof ref / sizeof ref[0]); i++) {
    double t = -1, tol = fmin(0.05, 0.5 * ref[i][1]);
    CHECK(fe_conicityEn15302(&d, ref[i][0] * 1e-3, &t) == 0);
    printf("# E5 amplitude %.1f mm: tan ge %.4f, reference %.3f\n", ref[i][0], t, ref[i][1]);
    NEAR(t, ref[i][1], tol);
  }
  double t = -1, reach = fe_conicityReach(&d);
  printf("# E5 with Δr over ±8.5 mm: cycles fit up to %.3f mm amplitude\n", reach * 1e3);
  CHECK(fe_conicityEn15302(&d, 0.0082, &t) == FE_ERROR);   /* was 0 with tan ge = 0 */
  CHECK(reach > 0.0075 && reach < 0.0082);
  CHECK(fe_conicityEn15302(&d, reach * (1 - 1e-6), &t) == 0 && t > 0.6);
  CHECK(fe_conicityEn15302(&d, reach * (1 + 1e-3), &t) == FE_ERROR);
  fe_deltarFree(&d);
  fe_wheelrailFree(&g);
  fe_profileFree(&w);
  fe_profileFree(&rail);
}

/* r_band: on a cone (z linear in y) the band mean of the radius is the radius at the rigid point */
static void band_radius_on_a_cone_is_the_point_radius(void) {
  feProfile w, rail;
  feWheelRail g0, g1;
  CHECK(fe_profileCone(&w, 0.05, 0.46, -0.035, 1.2, err, sizeof err) == 0);
  CHECK(fe_profileUic60(&rail, 1.0 / 40, err, sizeof err) == 0);
  feWheelRailSpec s = { .wheel = { &w, &w }, .rail = { &rail, &rail }, .dy_max = 0.004, .ddy = 5e-4,
                        .rigid_only = 1, .no_roll = 1 };
  CHECK(fe_wheelrailBuild(&g0, &s, err, sizeof err) == 0);
  s.r_band = 1e-6;
  CHECK(fe_wheelrailBuild(&g1, &s, err, sizeof err) == 0);
  double dev = 0;
  for (int i = 0; i < g0.ndy; i++) dev = fmax(dev, fabs(g1.rig[i].dr - g0.rig[i].dr));
  printf("# cone 1:20 on 60E1 1:40, |y| <= 4 mm: Δr with r_band 1 µm differs by %.2e mm at most\n", dev * 1e3);
  CHECK(dev < 1e-9);
  fe_wheelrailFree(&g0);
  fe_wheelrailFree(&g1);
  fe_profileFree(&w);
  fe_profileFree(&rail);
}

int main(void) {
  T_RUN(cone_gives_its_conicity);
  T_RUN(flat_delta_r_has_zero_conicity);
  T_RUN(reference_delta_r_gives_reference_conicity);
  T_RUN(band_radius_on_a_cone_is_the_point_radius);
  T_RUN(en15302_cases_from_profiles);
  T_RUN(e5_offset_cycle_and_the_table_reach);
  return t_done();
}
