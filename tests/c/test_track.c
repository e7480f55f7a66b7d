/* Tests of the design track against standards.md §2 (clothoid, versine, cant) and exact results:
   full circle, 10 km invariance of the geometric terms, continuity through joints, geometric terms
   against an independent quadrature of kappa, tables, input errors; cost per call. */
#include <math.h>
#include <string.h>
#include <time.h>

#include "model.h"
#include "t.h"
#include "track.h"

static char err[FE_ERRLEN];

static int build(feTrack *t, const feSegSpec *seg, int n) {
  feTrackSpec sp = { .seg = seg, .nseg = n };
  return fe_trackBuild(t, &sp, err, sizeof err);
}

static feSegSpec straight(double L) { return (feSegSpec){ FE_SEG_STRAIGHT, L, 0, 0, 0 }; }
static feSegSpec curve(double L, double R, double h) { return (feSegSpec){ FE_SEG_CURVE, L, R, h, 0 }; }
static feSegSpec trans(double L, double R, double h, int shape) {
  return (feSegSpec){ FE_SEG_TRANSITION, L, R, h, shape };
}

/* standards.md §2.2: R = 1000 m, L = 100 m clothoid */
static void test_clothoid(void) {
  feTrack t;
  feSegSpec s[] = { trans(100, 1000, 0, FE_SHAPE_CLOTHOID) };
  CHECK(build(&t, s, 1) == FE_OK);
  double X, Y, R = 1000;
  fe_trackXy(&t, 100, &X, &Y);
  feTrackPoint p;
  fe_trackAt(&t, 100, NULL, &p);
  NEAR(X, 99.975003, 1e-6);
  NEAR(Y, 1.666369, 1e-6);
  NEAR(p.psi, 0.05, 1e-15);
  NEAR(Y - R * (1 - cos(p.psi)), 0.416629, 1e-6);   // shift
  NEAR(X - R * sin(p.psi), 49.995834, 1e-6);         // x_M
  fe_trackAt(&t, 40, NULL, &p);
  NEAR(p.kappa, 40 / (R * 100), 1e-18);
  NEAR(p.dkappa, 1 / (R * 100), 1e-18);
  fe_trackFree(&t);
}

/* Bloss: kappa = (3 xi^2 - 2 xi^3) / R, shift L^2 / (40 R) to first order (standards.md §2.2) */
static void test_bloss_cosine(void) {
  feTrack t;
  double R = 1000, L = 100, h = 0.1;
  feSegSpec s[] = { trans(L, R, h, FE_SHAPE_BLOSS) };
  CHECK(build(&t, s, 1) == FE_OK);
  double X, Y;
  fe_trackXy(&t, L, &X, &Y);
  feTrackPoint p;
  fe_trackAt(&t, L, NULL, &p);
  NEAR(p.psi, L / (2 * R), 1e-15);
  NEAR(Y - R * (1 - cos(p.psi)), L * L / (40 * R), 1e-4);
  fe_trackAt(&t, 25, NULL, &p);
  NEAR(p.kappa, (3 * 0.0625 - 2 * 0.015625) / R, 1e-17);
  NEAR(p.cant, h * (3 * 0.0625 - 2 * 0.015625), 1e-15);   // cant ramps in the same shape
  fe_trackAt(&t, 50, NULL, &p);
  NEAR(p.dkappa, 1.5 / (R * L), 1e-18);
  fe_trackFree(&t);
  feSegSpec c[] = { trans(L, -R, h, FE_SHAPE_COSINE) };   // to the right
  CHECK(build(&t, c, 1) == FE_OK);
  fe_trackAt(&t, 25, NULL, &p);
  NEAR(p.kappa, -(1 - cos(M_PI / 4)) / (2 * R), 1e-17);
  NEAR(p.cant, -h * (1 - cos(M_PI / 4)) / 2, 1e-15);
  NEAR(p.dkappa, -M_PI / (2 * L) * sin(M_PI / 4) / R, 1e-18);
  fe_trackAt(&t, L, NULL, &p);
  NEAR(p.psi, -L / (2 * R), 1e-15);
  fe_trackFree(&t);
}

/* a full circle turns the heading by 2 pi and comes back to its start */
static void test_full_circle(void) {
  feTrack t;
  double R = 150;
  for (int side = -1; side <= 1; side += 2) {
    feSegSpec s[] = { curve(2 * M_PI * R, side * R, 0) };
    CHECK(build(&t, s, 1) == FE_OK);
    feTrackPoint p;
    fe_trackAt(&t, 2 * M_PI * R, NULL, &p);
    NEAR(p.psi, side * 2 * M_PI, 1e-12);
    double X, Y;
    fe_trackXy(&t, 2 * M_PI * R, &X, &Y);
    NEAR(X, 0, 1e-9);
    NEAR(Y, 0, 1e-9);
    fe_trackXy(&t, M_PI * R, &X, &Y);
    NEAR(Y, side * 2 * R, 1e-9);
    fe_trackFree(&t);
  }
}

/* standards.md §2.4: versine c^2 / (8R) is G_h for a chord end at c/2 behind the point; the
   asymmetric chord a b / (2R) from the plane coordinates */
static void test_versine(void) {
  feTrack t;
  feSegSpec s[] = { straight(50), curve(500, 1000, 0) };
  CHECK(build(&t, s, 2) == FE_OK);
  feTrackRel rel;
  fe_trackGeometric(&t, 300, 5, 0, NULL, &rel);
  NEAR(rel.y, 0.0125, 1e-12);
  fe_trackGeometric(&t, 300, 10, 0, NULL, &rel);
  NEAR(rel.y, 0.050, 1e-12);
  double xa, ya, xm, ym, xb, yb, a = 3, b = 7;
  fe_trackXy(&t, 300 - a, &xa, &ya);
  fe_trackXy(&t, 300, &xm, &ym);
  fe_trackXy(&t, 300 + b, &xb, &yb);
  double cx = xb - xa, cy = yb - ya, c = hypot(cx, cy);
  NEAR(((xm - xa) * cy - (ym - ya) * cx) / c, a * b / 2000, 1e-6);   // the arc bulges to the right
  fe_trackFree(&t);
  feSegSpec s3[] = { curve(500, 300, 0) };
  CHECK(build(&t, s3, 1) == FE_OK);
  fe_trackGeometric(&t, 100, 5, 0, NULL, &rel);
  NEAR(rel.y * 1000, 41.667, 5e-4);
  fe_trackFree(&t);
}

/* standards.md §2.1 / §2.3: phi = asin(u / 1.5), signs, and the unbalanced acceleration table */
static void test_cant(void) {
  feTrack t;
  feSegSpec s[] = { curve(100, 1000, 0.15), curve(100, -300, 0.12) };
  CHECK(build(&t, s, 2) == FE_OK);
  feTrackPoint p;
  fe_trackAt(&t, 50, NULL, &p);
  NEAR(p.phi, -0.100167, 1e-6);   // left curve: right (outer) rail up, roll negative
  CHECK(p.cant > 0);
  double g = 9.81, V = 160 / 3.6;
  NEAR(V * V * p.kappa - g * p.cant / 1.5, 0.9943, 1e-4);             // a_q, phi ~ u / 1.5
  NEAR(V * V * p.kappa * cos(p.phi) + g * sin(p.phi), 0.9844, 1e-4);  // a_q in the track plane
  NEAR(sqrt(g * sin(-p.phi) / p.kappa) * 3.6, 112.8, 0.05);           // V_eq
  fe_trackAt(&t, 150, NULL, &p);
  NEAR(p.phi, 0.080086, 1e-6);    // right curve: left rail up, roll positive
  V = 80 / 3.6;
  NEAR(-(V * V * p.kappa * cos(p.phi) + g * sin(p.phi)), 0.8560, 1e-4);
  fe_trackFree(&t);
}

/* roll rate and acceleration in a clothoid cant ramp against finite differences */
static void test_roll_derivatives(void) {
  feTrack t;
  feSegSpec s[] = { trans(60, 200, 0.16, FE_SHAPE_CLOTHOID), trans(60, 0, 0, FE_SHAPE_COSINE) };
  CHECK(build(&t, s, 2) == FE_OK);
  double hs = 1e-4;
  for (double x = 10; x < 120; x += 25.3) {   // off the joint at 60
    feTrackPoint p, pm, pp;
    fe_trackAt(&t, x, NULL, &p);
    fe_trackAt(&t, x - hs, NULL, &pm);
    fe_trackAt(&t, x + hs, NULL, &pp);
    NEAR(p.dphi, (pp.phi - pm.phi) / (2 * hs), 1e-9);
    NEAR(p.d2phi, (pp.dphi - pm.dphi) / (2 * hs), 1e-9);
    NEAR(p.dkappa, (pp.kappa - pm.kappa) / (2 * hs), 1e-11);
  }
  fe_trackFree(&t);
}

static const feSegSpec mixed[] = {
  { FE_SEG_STRAIGHT, 40, 0, 0, 0 },
  { FE_SEG_TRANSITION, 50, 300, 0.12, FE_SHAPE_CLOTHOID },
  { FE_SEG_CURVE, 80, 300, 0.12, 0 },
  { FE_SEG_TRANSITION, 70, -500, 0.08, FE_SHAPE_BLOSS },    // reverse curve
  { FE_SEG_CURVE, 30, -500, 0.08, 0 },
  { FE_SEG_TRANSITION, 60, 0, 0, FE_SHAPE_COSINE },
  { FE_SEG_STRAIGHT, 40, 0, 0, 0 },
};

/* kappa, cant and the geometric terms are continuous through every joint */
static void test_continuity(void) {
  feTrack t;
  CHECK(build(&t, mixed, 7) == FE_OK);
  double s = 0, e = 1e-11;   // the terms change by about 1e-3 e across e: a jump would show
  for (int k = 0; k + 1 < 7; k++) {
    s += mixed[k].length;
    feTrackPoint a, b;
    fe_trackAt(&t, s - e, NULL, &a);
    fe_trackAt(&t, s + e, NULL, &b);
    CHECK(fabs(a.kappa - b.kappa) < 1e-11);
    CHECK(fabs(a.phi - b.phi) < 1e-11);
    CHECK(fabs(a.psi - b.psi) < 1e-11);
    feTrackRel ra, rb;   // the joint passing under s_c, under s_a and under s_b
    double arms[3][2] = { { 2.5, -1.5 }, { 5, 0.5 }, { -3, 4 } };
    for (int j = 0; j < 3; j++) {
      double sc = s + (j == 0 ? 0 : j == 1 ? arms[j][0] : arms[j][1]);
      fe_trackGeometric(&t, sc - e, arms[j][0], arms[j][1], NULL, &ra);
      fe_trackGeometric(&t, sc + e, arms[j][0], arms[j][1], NULL, &rb);
      CHECK(fabs(ra.y - rb.y) < 1e-12 && fabs(ra.psi - rb.psi) < 1e-12 && fabs(ra.phi - rb.phi) < 1e-11);
      if (fabs(ra.y - rb.y) >= 1e-12 || fabs(ra.psi - rb.psi) >= 1e-12 || fabs(ra.phi - rb.phi) >= 1e-11)
        printf("#   joint %d arms %d: dy %.3g dpsi %.3g dphi %.3g\n", k + 1, j, ra.y - rb.y,
               ra.psi - rb.psi, ra.phi - rb.phi);
    }
  }
  fe_trackFree(&t);
}

/* kappa from fe_trackAt integrated by composite Simpson over each piece (breaks included) */
static double simpson(const feTrack *t, double a, double b, double sc, int moment) {
  int n = 2000;
  double h = (b - a) / n, sum = 0;
  for (int i = 0; i <= n; i++) {
    double u = a + i * h, w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    feTrackPoint p;
    fe_trackAt(t, u, NULL, &p);
    sum += w * p.kappa * (moment ? sc - u : 1);
  }
  return sum * h / 3;
}

static double quad(const feTrack *t, double a, double b, double sc, int moment) {
  double br[16] = { a };   // split at the joints so that Simpson sees smooth pieces
  int n = 1;
  double lo = fmin(a, b), hi = fmax(a, b), s = 0;
  for (int k = 0; k < 7; k++) {
    s += mixed[k].length;
    if (s > lo && s < hi) br[n++] = s;
  }
  if (a > b) for (int i = 1, j = n - 1; i < j; i++, j--) { double x = br[i]; br[i] = br[j]; br[j] = x; }
  br[n++] = b;
  double sum = 0;
  for (int i = 0; i + 1 < n; i++) sum += simpson(t, br[i], br[i + 1], sc, moment);
  return sum;
}

/* G_h and the yaw difference against quadrature of kappa, all along the mixed track */
static void test_geometric_quadrature(void) {
  feTrack t;
  CHECK(build(&t, mixed, 7) == FE_OK);
  double worst = 0;
  feTrackCursor cur = { { 0 } };
  for (double sc = 20; sc < 360; sc += 7.3) {
    double ra = 9.5, rb = -1.28;
    feTrackRel r;
    fe_trackGeometric(&t, sc, ra, rb, &cur, &r);
    double Ga = quad(&t, sc - ra, sc, sc, 1), Gb = quad(&t, sc - rb, sc, sc, 1);
    double Pa = quad(&t, sc - ra, sc, sc, 0), Pb = quad(&t, sc - rb, sc, sc, 0);
    worst = fmax(worst, fabs(r.y - (Ga - Gb)));
    worst = fmax(worst, fabs(r.psi - (Pa - Pb)));
  }
  printf("# geometric terms vs Simpson quadrature: worst %.3g\n", worst);
  double wd = 0, h = 1e-5;   // derivatives with s_c against central differences, off the joints
  for (double sc = 21.1; sc < 360; sc += 7.3) {
    feTrackRel r, rm, rp;
    fe_trackGeometric(&t, sc, 9.5, -1.28, NULL, &r);
    fe_trackGeometric(&t, sc - h, 9.5, -1.28, NULL, &rm);
    fe_trackGeometric(&t, sc + h, 9.5, -1.28, NULL, &rp);
    wd = fmax(wd, fabs(r.dy - (rp.y - rm.y) / (2 * h)));
    wd = fmax(wd, fabs(r.dpsi - (rp.psi - rm.psi) / (2 * h)));
    wd = fmax(wd, fabs(r.dphi - (rp.phi - rm.phi) / (2 * h)));
  }
  printf("# derivatives along the track vs central differences: worst %.3g\n", wd);
  CHECK(wd < 1e-8);
  CHECK(worst < 1e-12);
  fe_trackFree(&t);
}

/* design.md §3: after 10 km of a constant curve the terms equal the first-100-m values */
static void test_invariance(void) {
  feTrack t;
  double R = 150, k = 1 / R;
  feSegSpec s[] = { straight(100), trans(50, R, 0.15, FE_SHAPE_CLOTHOID), curve(10200, R, 0.15) };
  CHECK(build(&t, s, 3) == FE_OK);
  double arms[4][2] = { { 9.5, 0 }, { 1.28, -1.0 }, { -9.5, 2.0 }, { 11.0, -11.0 } };
  double s1 = 250, worst = 0, naive = 0;
  for (int j = 0; j < 4; j++) {
    double ra = arms[j][0], rb = arms[j][1];
    feTrackRel r1, r2;
    fe_trackGeometric(&t, s1, ra, rb, NULL, &r1);
    fe_trackGeometric(&t, s1 + 10000, ra, rb, NULL, &r2);
    NEAR(r1.y, k / 2 * (ra * ra - rb * rb), 1e-14);
    NEAR(r1.psi, k * (ra - rb), 1e-15);
    NEAR(r2.dy, 0, 1e-15);   // nothing changes along a constant curve
    NEAR(r2.dpsi, 0, 0);
    worst = fmax(worst, fmax(fabs(r2.y - r1.y), fabs(r2.psi - r1.psi)));
    worst = fmax(worst, fabs(r2.phi - r1.phi));
    // the same from two accumulated T values, for the record
    double sa = s1 + 10000 - ra, sb = s1 + 10000 - rb, Ta, Tb, Pa, Pb;
    fe_chanPrim(&t.kappa, sa, NULL, &Pa, &Ta);
    fe_chanPrim(&t.kappa, sb, NULL, &Pb, &Tb);
    naive = fmax(naive, fabs((Tb + Pb * rb) - (Ta + Pa * ra) - r1.y));
  }
  printf("# 10 km invariance: worst change %.3g (difference of accumulated T: %.3g)\n", worst, naive);
  CHECK(worst <= 1e-12);
  fe_trackFree(&t);
}

/* vertical curves: sag kappa_v > 0, crest < 0, gradient and elevation; gauge ramps */
static void test_vertical_gauge(void) {
  feVertSpec v[] = { { FE_VERT_GRADE, 100, 0, 0 }, { FE_VERT_CURVE, 0, 10000, 0.01 },
                     { FE_VERT_GRADE, 100, 0, 0 }, { FE_VERT_CURVE, 0, 5000, -0.01 } };
  feGaugeSpec g[] = { { 200, 50, 1.445 }, { 300, 20, 1.435 } };
  feSegSpec s[] = { straight(600) };
  feTrackSpec sp = { .seg = s, .nseg = 1, .vert = v, .nvert = 4, .gch = g, .ngch = 2 };
  feTrack t;
  CHECK(fe_trackBuild(&t, &sp, err, sizeof err) == FE_OK);
  feTrackPoint p;
  fe_trackAt(&t, 150, NULL, &p);
  NEAR(p.kappav, 1e-4, 1e-18);
  NEAR(p.grade, 0.005, 1e-15);
  NEAR(fe_trackZ(&t, 200), 0.5, 1e-12);
  NEAR(fe_trackZ(&t, 300), 1.5, 1e-12);
  fe_trackAt(&t, 350, NULL, &p);     // crest: 300 + 5000 * 0.02 = 400
  NEAR(p.kappav, -2e-4, 1e-18);
  NEAR(p.grade, 0, 1e-15);
  fe_trackAt(&t, 500, NULL, &p);
  NEAR(p.grade, -0.01, 1e-15);
  NEAR(p.kappav, 0, 0);
  feTrackRel r;
  fe_trackGeometric(&t, 150, 5, 0, NULL, &r);
  NEAR(r.z, 1e-4 * 12.5, 1e-16);
  NEAR(r.grade, 1e-4 * 5, 1e-17);
  fe_trackAt(&t, 225, NULL, &p);
  NEAR(p.gauge, 1.440, 1e-15);
  NEAR(p.dgauge, 0.010 / 50, 1e-17);
  fe_trackAt(&t, 280, NULL, &p);
  NEAR(p.gauge, 1.445, 1e-15);
  fe_trackAt(&t, 900, NULL, &p);
  NEAR(p.gauge, 1.435, 1e-15);
  fe_trackFree(&t);
}

/* tables: linear rows of a clothoid reproduce it exactly; smooth rows are C1 */
static void test_table(void) {
  double s[41], k[41], c[41];
  for (int i = 0; i <= 40; i++) {
    s[i] = 5.0 * i;
    k[i] = s[i] < 100 ? s[i] / (1000 * 100) : 1e-3;
    c[i] = s[i] < 100 ? 0.1 * s[i] / 100 : 0.1;
  }
  feTrackTable tb = { .n = 41, .s = s, .kappa = k, .cant = c };
  feTrack t;
  CHECK(fe_trackFromTable(&t, &tb, err, sizeof err) == FE_OK);
  double X, Y;
  fe_trackXy(&t, 100, &X, &Y);
  NEAR(X, 99.975003, 1e-6);
  NEAR(Y, 1.666369, 1e-6);
  feTrackRel r1, r2;
  fe_trackGeometric(&t, 150, 9, -2, NULL, &r1);
  fe_trackGeometric(&t, 180, 9, -2, NULL, &r2);
  NEAR(r1.y, 1e-3 / 2 * (81 - 4), 1e-15);
  NEAR(r2.y, r1.y, 1e-15);
  fe_trackFree(&t);
  tb.smooth = 1;
  CHECK(fe_trackFromTable(&t, &tb, err, sizeof err) == FE_OK);
  feTrackPoint a, b;
  for (int i = 1; i < 40; i++) {
    fe_trackAt(&t, s[i] - 1e-9, NULL, &a);
    fe_trackAt(&t, s[i] + 1e-9, NULL, &b);
    CHECK(fabs(a.kappa - k[i]) < 1e-12 && fabs(a.dkappa - b.dkappa) < 1e-12);
  }
  fe_trackFree(&t);
}

static void test_errors(void) {
  feTrack t;
  feSegSpec s1[] = { straight(10), curve(0, 300, 0) };
  CHECK(build(&t, s1, 2) == FE_ERROR && strstr(err, "segment 2") && strstr(err, "length"));
  feSegSpec s2[] = { straight(-5) };
  CHECK(build(&t, s2, 1) == FE_ERROR && strstr(err, "segment 1") && strstr(err, "length"));
  feSegSpec s3[] = { straight(10), trans(20, 5, 0, FE_SHAPE_CLOTHOID) };
  CHECK(build(&t, s3, 2) == FE_ERROR && strstr(err, "segment 2 (transition)") && strstr(err, "radius"));
  feSegSpec s4[] = { curve(20, 300, 1.6) };
  CHECK(build(&t, s4, 1) == FE_ERROR && strstr(err, "segment 1 (curve)") && strstr(err, "cant"));
  feSegSpec s5[] = { curve(20, 300, 0.25) };
  CHECK(build(&t, s5, 1) == FE_OK && strstr(err, "warning") && strstr(err, "cant"));
  fe_trackFree(&t);
  feSegSpec s6[] = { curve(20, 0, 0) };
  CHECK(build(&t, s6, 1) == FE_ERROR && strstr(err, "radius"));
  double s[] = { 0, 10, 10, 20 }, k[] = { 0, 0, 0, 0 };
  feTrackTable tb = { .n = 4, .s = s, .kappa = k };
  CHECK(fe_trackFromTable(&t, &tb, err, sizeof err) == FE_ERROR && strstr(err, "row 3") &&
        strstr(err, "s = "));
  feVertSpec v[] = { { FE_VERT_CURVE, 0, 1000, 0 } };
  feTrackSpec sp = { .seg = s5, .nseg = 1, .vert = v, .nvert = 1 };
  CHECK(fe_trackBuild(&t, &sp, err, sizeof err) == FE_ERROR && strstr(err, "vertical element 1"));
  feGaugeSpec g[] = { { 10, 5, 1.44 }, { 12, 5, 1.435 } };
  feTrackSpec sg = { .seg = s5, .nseg = 1, .gch = g, .ngch = 2 };
  CHECK(fe_trackBuild(&t, &sg, err, sizeof err) == FE_ERROR && strstr(err, "gauge change 2"));
}

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* cost per call, bodies advancing 2.5e-4 s at 25 m/s with a cursor each */
static void test_cost(void) {
  feTrack t;
  CHECK(build(&t, mixed, 7) == FE_OK);
  feTrackCursor c1 = { { 0 } }, c2 = { { 0 } };
  feTrackPoint p;
  feTrackRel r;
  double sum = 0, ds = 25 * 2.5e-4;
  int n = 2000000;
  double t0 = now();
  for (int i = 0; i < n; i++) {
    fe_trackAt(&t, fmod(i * ds, 360), &c1, &p);
    sum += p.phi;
  }
  double t1 = now();
  for (int i = 0; i < n; i++) {
    fe_trackGeometric(&t, fmod(i * ds, 360), 9.5, -1.28, &c2, &r);
    sum += r.y;
  }
  double t2 = now();
  printf("# cost: fe_trackAt %.1f ns, fe_trackGeometric %.1f ns per call (%g)\n",
         (t1 - t0) / n * 1e9, (t2 - t1) / n * 1e9, sum);
  CHECK((t2 - t1) / n < 2e-6);
  fe_trackFree(&t);
}

/* far outside its knots the plane position follows the track's ends (a straight: X = s), with a
   defined number of steps; a NaN abscissa gives NaN at once; a table has at most FE_TRACK_ROWS_MAX rows */
static void test_far_outside_and_limits(void) {
  feSegSpec seg[1] = { straight(100) };
  feTrack t;
  CHECK(build(&t, seg, 1) == FE_OK);
  double X, Y;
  fe_trackXy(&t, 1e12, &X, &Y);   // before: ceil(2e11) cast to int, no step taken, X = 100
  NEAR_REL(X, 1e12, 1e-9);
  NEAR(Y, 0, 1e-6);
  fe_trackXy(&t, -1e12, &X, &Y);
  NEAR_REL(X, -1e12, 1e-9);
  fe_trackXy(&t, NAN, &X, &Y);
  CHECK(isnan(X) && isnan(Y));
  fe_trackFree(&t);
  int n = FE_TRACK_ROWS_MAX + 1;
  double *s = calloc((size_t)n, sizeof *s), *k = calloc((size_t)n, sizeof *k);
  CHECK(s && k);
  for (int i = 0; i < n; i++) s[i] = 0.25 * i;
  feTrackTable tb = { .n = n, .s = s, .kappa = k };
  CHECK(fe_trackFromTable(&t, &tb, err, sizeof err) == FE_ERROR);
  CHECK(strstr(err, "4000001 rows, at most 4000000") != NULL);
  free(s); free(k);
}

int main(void) {
  T_RUN(test_clothoid);
  T_RUN(test_bloss_cosine);
  T_RUN(test_full_circle);
  T_RUN(test_versine);
  T_RUN(test_cant);
  T_RUN(test_roll_derivatives);
  T_RUN(test_continuity);
  T_RUN(test_geometric_quadrature);
  T_RUN(test_invariance);
  T_RUN(test_vertical_gauge);
  T_RUN(test_table);
  T_RUN(test_errors);
  T_RUN(test_cost);
  T_RUN(test_far_outside_and_limits);
  return t_done();
}
