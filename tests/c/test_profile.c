/* Tests of profile.c: the spline, the S1002 and 60E1 builders against the Manchester benchmark point
   lists (reference data, FERRO_DATA profiles/; skipped when absent), the cone, and the point-file reader's error messages. */
#include "t.h"
#include "error.h"
#include "model.h"
#include "profile.h"

#include <stdlib.h>
#include <string.h>

static char err[FE_ERRLEN];

/* largest normal distance [m] from the points of q (optionally shifted) to the curve p,
   over the points of q with y in [ylo, yhi] and z >= zlo */
static double max_normal_distance(const feProfile *p, const feProfile *q, double dy, double dz,
                                  double ylo, double yhi, double zlo) {
  double worst = 0;
  for (int i = 0; i < q->n; i++) {
    double y = q->y[i] + dy, z = q->z[i] + dz, s;
    if (y < ylo || y > yhi || z < zlo) continue;
    double d = fabs(z - fe_profileEval(p, y, &s, NULL)) / sqrt(1 + s * s);
    if (d > worst) worst = d;
  }
  return worst;
}

static void spline_reproduces_smooth_data(void) {
  double y[41], z[41];
  for (int i = 0; i < 41; i++) { y[i] = 0.001 * i; z[i] = 0.001 * sin(100 * y[i]); }
  feProfile p;
  CHECK(fe_profileFromPoints(&p, FE_RAIL, y, z, 41, "sine", err, sizeof err) == 0);
  double dz, d2z;
  double v = fe_profileEval(&p, 0.0205, &dz, &d2z);
  NEAR(v, 0.001 * sin(2.05), 1e-8);
  NEAR(dz, 0.1 * cos(2.05), 1e-4);
  NEAR(d2z, -10 * sin(2.05), 0.05);
  double a, b;  /* curvature continuous across a knot */
  fe_profileEval(&p, 0.02 - 1e-9, NULL, &a);
  fe_profileEval(&p, 0.02 + 1e-9, NULL, &b);
  NEAR(a, b, 1e-4);
  fe_profileFree(&p);
}

static void s1002_analytic_spot_values(void) {
  NEAR(fe_s1002_F_mm(0), 0, 1e-9);
  NEAR(fe_s1002_F_mm(-55), 28.0, 1e-6);
  NEAR(fe_s1002_F_mm(60), -2.63568, 1e-4);
  NEAR(fe_s1002_F_mm(-70), 9.51926, 1e-4);
  feProfile p;
  CHECK(fe_profileS1002(&p, err, sizeof err) == 0);
  NEAR(fe_profileEval(&p, -0.055, NULL, NULL), -0.028, 1e-8);  /* flange tip 28 mm below tape circle */
  NEAR(p.r0, 0.46, 0);
  fe_profileFree(&p);
}

static void s1002_matches_manchester_point_list(void) {
  feProfile s, mb;
  NEED_DATA("profiles/MBench_S1002_v3_wheel.txt");
  CHECK(fe_profileS1002(&s, err, sizeof err) == 0);
  int rc = fe_profileLoad(&mb, data_path("profiles/MBench_S1002_v3_wheel.txt"),
                           &(feProfileOpts){ .kind = FE_WHEEL }, err, sizeof err);
  if (!CHECK(rc == 0)) { printf("# %s\n", err); return; }
  CHECK(mb.n > 390);
  double d = max_normal_distance(&s, &mb, 0, 0, -0.0696, 0.060, -1);
  printf("# S1002 analytic vs MBench_S1002_v3: max normal distance %.2e mm\n", d * 1e3);
  CHECK(d < 1e-5);  /* < 0.01 mm */
  fe_profileFree(&s);
  fe_profileFree(&mb);
}

/* best shift (dy by search, dz by midrange) of q onto p over the head region; returns the max distance */
static double best_fit_distance(const feProfile *p, const feProfile *q, double *bdy, double *bdz) {
  double best = 1;
  for (double dy = -0.002; dy <= 0.002; dy += 2e-6) {
    double lo = 1, hi = -1;
    for (int i = 0; i < q->n; i++) {
      double y = q->y[i] + dy;
      if (q->z[i] < -0.014 || y < p->y[0] || y > p->y[p->n - 1]) continue;
      double r = q->z[i] - fe_profileEval(p, y, NULL, NULL);
      if (r < lo) lo = r;
      if (r > hi) hi = r;
    }
    double dz = -(lo + hi) / 2;
    double d = max_normal_distance(p, q, dy, dz, p->y[0], p->y[p->n - 1], -0.014 + dz);
    if (d < best) { best = d; *bdy = dy; *bdz = dz; }
  }
  return best;
}

static void uic60_canted_matches_manchester_point_list(void) {
  feProfile r, mb;
  CHECK(fe_profileUic60(&r, 1.0 / 40, err, sizeof err) == 0);
  NEAR(fe_profileEval(&r, 0, NULL, NULL), 0, 1e-9);  /* origin at the highest point */
  double s;
  fe_profileEval(&r, 0, &s, NULL);
  NEAR(s, 0, 1e-4);
  if (!t_have_data("profiles/MBench_UIC60_v3_rail_canted1in40.txt")) { fe_profileFree(&r); return; }
  int rc = fe_profileLoad(&mb, data_path("profiles/MBench_UIC60_v3_rail_canted1in40.txt"),
                           &(feProfileOpts){ .kind = FE_RAIL }, err, sizeof err);
  if (!CHECK(rc == 0)) { printf("# %s\n", err); return; }
  double dy = 0, dz = 0, d = best_fit_distance(&r, &mb, &dy, &dz);
  printf("# 60E1 1:40 arcs vs MBench_UIC60_v3: max normal distance %.4f mm over the head (top 14 mm),"
         " best shift dy %.3f mm dz %.3f mm\n", d * 1e3, dy * 1e3, dz * 1e3);
  CHECK(d <= 5e-5);
  fe_profileFree(&r);
  fe_profileFree(&mb);
}

static void uic60_upright_is_symmetric(void) {
  feProfile r;
  CHECK(fe_profileUic60(&r, 0, err, sizeof err) == 0);
  NEAR(fe_profileEval(&r, 0.020, NULL, NULL), fe_profileEval(&r, -0.020, NULL, NULL), 1e-9);
  double k;
  fe_profileEval(&r, 0.002, NULL, &k);
  NEAR(k, -1 / 0.300, 0.01);  /* crown radius 300 mm */
  fe_profileEval(&r, 0.030, NULL, &k);
  CHECK(k < -1 / 0.014);      /* gauge corner R13 */
  feProfile r20;
  CHECK(fe_profileUic60(&r20, 1.0 / 20, err, sizeof err) == 0);
  fe_profileEval(&r20, 0, &k, NULL);
  NEAR(k, 0, 1e-4);
  fe_profileFree(&r);
  fe_profileFree(&r20);
}

static void cone_profile(void) {
  feProfile c;
  CHECK(fe_profileCone(&c, 0.05, 0.45, -0.03, 0, err, sizeof err) == 0);
  double s, k;
  NEAR(fe_profileEval(&c, 0.01, &s, &k), 0.0005, 1e-12);
  NEAR(s, 0.05, 1e-9);
  NEAR(c.r0, 0.45, 0);
  fe_profileFree(&c);
  CHECK(fe_profileCone(&c, 0.05, 0.45, -0.03, 1.2, err, sizeof err) == 0);
  NEAR(fe_profileEval(&c, 0.0, NULL, NULL), 0, 1e-8);        /* flange does not touch the tread */
  fe_profileEval(&c, -0.045, &s, NULL);
  NEAR(s, 0.05 + tan(1.2), 5e-3);   /* flange flank: z falls towards the flange side */
  fe_profileFree(&c);
}

static void en15302_profiles_load(void) {
  const char *f[] = { "en15302/profile_RUIC519A.txt", "en15302/profile_RUIC519I.txt", "en15302/profile_SUIC519A.txt" };
  for (int i = 0; i < 3; i++) {
    feProfile p;
    if (!t_have_data(f[i])) continue;
    int rc = fe_profileLoad(&p, data_path(f[i]), &(feProfileOpts){ .kind = i < 2, .unit_mm = 1 }, err, sizeof err);
    if (!CHECK(rc == 0)) { printf("# %s\n", err); continue; }
    CHECK(p.n > 990);
    fe_profileFree(&p);
  }
}

/* writes text to a temporary file and tries to load it; returns the status, message in err */
/* the scratch point file, in the suite's folder for written files (FERRO_TMP) or /tmp */
static const char *bad_profile_path(void) {
  static char path[512];
  const char *dir = getenv("FERRO_TMP");
  snprintf(path, sizeof(path), "%s/bad_profile.txt", dir && *dir ? dir : "/tmp");
  return path;
}

static int load_text(const char *text, const char *path) {
  FILE *f = fopen(path, "w");
  if (!f) return 99;
  fputs(text, f);
  fclose(f);
  feProfile p;
  int rc = fe_profileLoad(&p, path, &(feProfileOpts){ .kind = FE_RAIL, .unit_mm = 1 }, err, sizeof err);
  if (rc == 0) fe_profileFree(&p);
  remove(path);
  return rc;
}

static void loader_reports_bad_files(void) {
  const char *path = bad_profile_path();
  CHECK(load_text("# two points\n0 0\n1 1\n", path) == FE_ERROR);
  CHECK(strstr(err, "bad_profile.txt") && strstr(err, "points"));
  CHECK(load_text("0 0\n1 0\n2 0\n1.5 0\n3 0\n4 0\n", path) == FE_ERROR);
  CHECK(strstr(err, "bad_profile.txt:4:") && strstr(err, "monotonic"));
  CHECK(load_text("0 0\n1 0\n2 nan\n3 0\n4 0\n5 0\n", path) == FE_ERROR);
  CHECK(strstr(err, "bad_profile.txt:3:"));
  CHECK(load_text("0 0\n1 0\n2 0\n3 0\n40 0\n41 0\n42 0\n", path) == FE_ERROR);
  CHECK(strstr(err, "bad_profile.txt:5:") && strstr(err, "gap"));
  CHECK(load_text("% ok\n0, 0\n1, 0\n2, 0\n3, 0\n4, 0\n", path) == 0);
  feProfile p;
  CHECK(fe_profileLoad(&p, "no/such/file.txt", NULL, err, sizeof err) == FE_ERROR);
  CHECK(strstr(err, "no/such/file.txt") != NULL);
}

/* silent misreads of a point file, each now an error naming the file and the line */
static void loader_rejects_misreads(void) {
  const char *path = bad_profile_path();
  char text[2048];
  CHECK(load_text("0 0\n1 0\n-10,5 0,25\n3 0\n4 0\n5 0\n", path) == FE_ERROR);   // decimal commas
  printf("# %s\n", err);
  CHECK(strstr(err, "bad_profile.txt:3:") && strstr(err, "decimal comma"));
  CHECK(load_text("0 0\n1 0\n2 0abc\n3 0\n4 0\n5 0\n", path) == FE_ERROR);       // trailing garbage
  printf("# %s\n", err);
  CHECK(strstr(err, "bad_profile.txt:3:") && strstr(err, "'abc'"));
  CHECK(load_text("0 0\n1 0 7\n2 0\n3 0\n4 0\n5 0\n", path) == FE_ERROR);       // an extra column
  printf("# %s\n", err);
  CHECK(strstr(err, "bad_profile.txt:2:") && strstr(err, "two numbers"));
  CHECK(load_text("# header: units.len.f = -1000\n0 0\n1 0\n2 0\n3 0\n4 0\n", path) == FE_ERROR);
  printf("# %s\n", err);
  CHECK(strstr(err, "bad_profile.txt:1:") && strstr(err, "units.len.f"));
  CHECK(load_text("# header: units.len.f = 0\n0 0\n1 0\n2 0\n3 0\n4 0\n", path) == FE_ERROR);
  CHECK(strstr(err, "bad_profile.txt:1:") && strstr(err, "units.len.f"));
  CHECK(load_text("# header: mirror.y = 1e300\n0 0\n1 0\n2 0\n3 0\n4 0\n", path) == FE_ERROR);
  CHECK(strstr(err, "bad_profile.txt:1:") && strstr(err, "mirror.y"));
  // a comment line of 600 bytes ending in "7 7": one comment, not a point at its tail
  int k = snprintf(text, sizeof text, "#");
  for (int i = 0; i < 596; i++) text[k++] = 'x';
  snprintf(text + k, sizeof text - (size_t)k, " 7 7\n0 0\n1 0\n2 0\n3 0\n4 0\n");
  CHECK(load_text(text, path) == FE_OK);
  if (err[0] && !strstr(err, "bad")) printf("# %s\n", err);
  // a data line too long to be two numbers is an error, not split
  k = 0;
  for (int i = 0; i < 1500; i++) text[k++] = ' ';
  snprintf(text + k, sizeof text - (size_t)k, "8 8\n0 0\n1 0\n2 0\n3 0\n4 0\n");
  CHECK(load_text(text, path) == FE_ERROR);
  printf("# %s\n", err);
  CHECK(strstr(err, "bad_profile.txt:1:") && strstr(err, "long"));
  CHECK(load_text("0 0 # tip\n1 0\n2 0\n3 0\n4 0\n", path) == FE_OK);   // a comment after the point
}

/* sizes: at most FE_PROFILE_WIDTH_MAX wide, points within FE_PROFILE_COORD_MAX; a built-in rail
   with a NaN or huge inclination is refused, not built from an undefined arc count */
static void profile_limits(void) {
  static double y[11], z[11];
  feProfile p;
  for (int i = 0; i < 11; i++) { y[i] = -0.065 + 0.013 * i; z[i] = 0.05 * y[i]; }
  CHECK(fe_profileFromPoints(&p, FE_WHEEL, y, z, 11, "ok", err, sizeof err) == FE_OK);
  fe_profileFree(&p);
  for (int i = 0; i < 11; i++) { y[i] = -65 + 13 * i; z[i] = 0.05 * y[i]; }   // mm given as m
  CHECK(fe_profileFromPoints(&p, FE_WHEEL, y, z, 11, "wide", err, sizeof err) == FE_ERROR);
  CHECK(strstr(err, "wide: 130 m wide (y from -65 to 65 m), at most 1 m") != NULL);
  for (int i = 0; i < 11; i++) { y[i] = 5 + 0.01 * i; z[i] = 0; }
  CHECK(fe_profileFromPoints(&p, FE_RAIL, y, z, 11, "far", err, sizeof err) == FE_ERROR);
  CHECK(strstr(err, "far: point 1 (y = 5 m, z = 0 m) is more than 2 m from the origin") != NULL);
  CHECK(fe_profileUic60(&p, NAN, err, sizeof err) == FE_ERROR);
  CHECK(fe_profileUic60(&p, 1e300, err, sizeof err) == FE_ERROR);
}

/* fe_profileEvalHint: the S1002 flange tip (28 mm below the tape circle, EN 13715) from any hint,
   and the same value and slopes as fe_profileEval to the bit wherever the search starts (evenly
   spaced S1002 knots, unevenly spaced sine knots; at knots, the last knot, outside, bad hints) */
static void eval_hint_matches_eval(void) {
  feProfile s, q;
  CHECK(fe_profileS1002(&s, err, sizeof err) == 0);
  static double y[60], z[60];
  for (int i = 0; i < 60; i++) { y[i] = 0.001 * i + 0.0004 * (i % 3) * (i % 3) * 0.5; z[i] = 0.001 * sin(80 * y[i]); }
  CHECK(fe_profileFromPoints(&q, FE_RAIL, y, z, 60, "uneven", err, sizeof err) == 0);
  int hints[] = { -1, 0, 1, 7, 1000, 2590, 2591, 2592, 5000 };
  int h = 2000;
  CHECK(fabs(fe_profileEvalHint(&s, -0.055, &h, NULL, NULL) + 0.028) < 1e-8);
  const feProfile *pr[2] = { &s, &q };
  int bad = 0, n = 0;
  for (int k = 0; k < 2; k++) {
    const feProfile *p = pr[k];
    double lo = p->y[0], hi = p->y[p->n - 1];
    for (int i = -3; i <= 403; i++) {
      double t = i == 403 ? hi : (i == -3 ? lo : lo + (hi - lo) * (i + 0.37) / 400.0);
      if (i == -2) t = lo - 0.001;
      if (i == -1) t = hi + 0.001;
      if (i % 50 == 7) t = p->y[(i * 13) % p->n];   // at a knot
      double z0, d0, c0;
      z0 = fe_profileEval(p, t, &d0, &c0);
      for (int m = 0; m < (int)(sizeof hints / sizeof hints[0]) + 1; m++) {
        int hint = m < (int)(sizeof hints / sizeof hints[0]) ? hints[m] % (p->n + 5) : h;   // and the last one's
        double d1, c1, z1 = fe_profileEvalHint(p, t, &hint, &d1, &c1);
        if (m == (int)(sizeof hints / sizeof hints[0])) h = hint;
        bad += memcmp(&z0, &z1, sizeof z0) || memcmp(&d0, &d1, sizeof d0) || memcmp(&c0, &c1, sizeof c0);
        n++;
      }
    }
  }
  printf("# %d evaluations from assorted hints, %d differ from fe_profileEval\n", n, bad);
  CHECK(bad == 0);
  fe_profileFree(&s);
  fe_profileFree(&q);
}

/* the interval of a point from the profile's cells is the one a bisection of the knots finds
   (y[i] <= t < y[i+1], the last interval at the last knot), at the knots, a rounding either side of
   them and between them: on S1002, on the inclined 60E1 and on knots spaced from 1 um to 5 mm
   (cells of width / (4 n), several knots a cell) */
static int bisect(const double *x, int n, double t) {
  int lo = 0, hi = n - 1;
  while (hi - lo > 1) {
    int mid = (lo + hi) >> 1;
    if (x[mid] <= t) lo = mid; else hi = mid;
  }
  return lo;
}

static void interval_matches_bisection(void) {
  feProfile s, r, q;
  CHECK(fe_profileS1002(&s, err, sizeof err) == 0);
  CHECK(fe_profileUic60(&r, 1.0 / 40, err, sizeof err) == 0);
  static double y[400], z[400];
  double at = 0;
  for (int i = 0; i < 400; i++) {
    y[i] = at;
    z[i] = 0.01 * sin(30 * at);
    at += i % 7 == 3 ? 5e-3 : (i % 5 == 1 ? 1e-6 : 2e-4);
  }
  CHECK(fe_profileFromPoints(&q, FE_RAIL, y, z, 400, "uneven", err, sizeof err) == 0);
  const feProfile *pr[3] = { &s, &r, &q };
  int bad = 0, n = 0;
  for (int k = 0; k < 3; k++) {
    const feProfile *p = pr[k];
    for (int i = 0; i < p->n; i++) {
      double x = p->y[i], ts[5] = { x, nextafter(x, -1), nextafter(x, 1), 0, 0 };
      ts[3] = i + 1 < p->n ? 0.5 * (x + p->y[i + 1]) : x;
      ts[4] = i + 1 < p->n ? x + 0.999 * (p->y[i + 1] - x) : x;
      for (int m = 0; m < 5; m++) {
        double t = ts[m];
        if (t < p->y[0] || t > p->y[p->n - 1]) continue;
        bad += fe_profileInterval(p, t) != bisect(p->y, p->n, t);
        n++;
      }
    }
  }
  printf("# %d points at, beside and between the knots: %d in another interval than the bisection's\n", n, bad);
  CHECK(n > 20000);
  CHECK(bad == 0);
  fe_profileFree(&s);
  fe_profileFree(&r);
  fe_profileFree(&q);
}

int main(void) {
  T_RUN(spline_reproduces_smooth_data);
  T_RUN(s1002_analytic_spot_values);
  T_RUN(s1002_matches_manchester_point_list);
  T_RUN(uic60_canted_matches_manchester_point_list);
  T_RUN(uic60_upright_is_symmetric);
  T_RUN(cone_profile);
  T_RUN(en15302_profiles_load);
  T_RUN(loader_reports_bad_files);
  T_RUN(loader_rejects_misreads);
  T_RUN(profile_limits);
  T_RUN(eval_hint_matches_eval);
  T_RUN(interval_matches_bisection);
  return t_done();
}
