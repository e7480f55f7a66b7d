/* Wheel and rail profiles: natural cubic spline through points (C2: continuous curvature), the S1002
   and 60E1 builders from their analytic definitions, the ideal cone, and the point-file reader with
   its validation (too few points, NaN, non-monotonic y, gaps), reported with file and line. */
#include "profile.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "error.h"

#define MIN_POINTS 5

#define fail(...) fe_fail(FE_ERROR, __VA_ARGS__)

/* ---------------------------------------------------------------- spline */

/* second derivatives of the natural cubic spline (tridiagonal solve, Thomas algorithm) */
static void spline_moments(int n, const double *x, const double *f, double *m, double *work) {
  double *c = work;  /* modified super-diagonal */
  m[0] = 0;
  c[0] = 0;
  for (int i = 1; i < n - 1; i++) {
    double h0 = x[i] - x[i - 1], h1 = x[i + 1] - x[i];
    double rhs = 6 * ((f[i + 1] - f[i]) / h1 - (f[i] - f[i - 1]) / h0);
    double diag = 2 * (h0 + h1) - h0 * c[i - 1];
    c[i] = h1 / diag;
    m[i] = (rhs - h0 * m[i - 1]) / diag;
  }
  m[n - 1] = 0;
  for (int i = n - 2; i >= 1; i--) m[i] -= c[i] * m[i + 1];
}

/* the spline on each interval as a cubic in the distance from its left knot (three coefficients a
   knot interval; the constant is the knot's height): one Horner sum per evaluation */
static void power_form(int n, const double *x, const double *f, const double *m, double *c) {
  for (int i = 0; i + 1 < n; i++) {
    double h = x[i + 1] - x[i];
    c[3 * i] = (f[i + 1] - f[i]) / h - h * (2 * m[i] + m[i + 1]) / 6;
    c[3 * i + 1] = 0.5 * m[i];
    c[3 * i + 2] = (m[i + 1] - m[i]) / (6 * h);
  }
}

/* Reinsch smoothing spline: minimises sum (z_i - g_i)^2 + alpha int g''^2. Solves the symmetric
   pentadiagonal (R + alpha Q'Q) gamma = Q'z by banded LDL', then g = z - alpha Q gamma (in place). */
static int smooth_values(int n, const double *x, double *f, double alpha) {
  int m = n - 2;
  double *d0 = calloc((size_t)m * 4, sizeof(double)), *d1 = d0 + m, *d2 = d0 + 2 * m, *b = d0 + 3 * m;
  if (!d0) return -1;
  for (int i = 0; i < m; i++) {  /* column i of Q has 1/h_i, -1/h_i - 1/h_(i+1), 1/h_(i+1) at rows i..i+2 */
    double h0 = x[i + 1] - x[i], h1 = x[i + 2] - x[i + 1];
    double q0 = 1 / h0, q1 = -1 / h0 - 1 / h1, q2 = 1 / h1;
    b[i] = q0 * f[i] + q1 * f[i + 1] + q2 * f[i + 2];
    d0[i] = (h0 + h1) / 3 + alpha * (q0 * q0 + q1 * q1 + q2 * q2);
    if (i + 1 < m) {
      double h2 = x[i + 3] - x[i + 2], p0 = 1 / h1, p1 = -1 / h1 - 1 / h2;
      d1[i] = h1 / 6 + alpha * (q1 * p0 + q2 * p1);
      if (i + 2 < m) d2[i] = alpha * q2 * (1 / h2);
    }
  }
  for (int i = 0; i < m; i++) {  /* banded LDL': d0 = D, d1, d2 = L below the diagonal */
    if (i >= 1) d0[i] -= d1[i - 1] * d1[i - 1] * d0[i - 1];
    if (i >= 2) d0[i] -= d2[i - 2] * d2[i - 2] * d0[i - 2];
    if (i + 1 < m) {
      if (i >= 1) d1[i] -= d2[i - 1] * d1[i - 1] * d0[i - 1];
      d1[i] /= d0[i];
    }
    if (i + 2 < m) d2[i] /= d0[i];
  }
  for (int i = 0; i < m; i++) {  /* L y = b */
    if (i >= 1) b[i] -= d1[i - 1] * b[i - 1];
    if (i >= 2) b[i] -= d2[i - 2] * b[i - 2];
  }
  for (int i = m - 1; i >= 0; i--) {  /* D L' gamma = y */
    b[i] /= d0[i];
    if (i + 1 < m) b[i] -= d1[i] * b[i + 1];
    if (i + 2 < m) b[i] -= d2[i] * b[i + 2];
  }
  for (int i = 0; i < m; i++) {  /* g = z - alpha Q gamma */
    double h0 = x[i + 1] - x[i], h1 = x[i + 2] - x[i + 1];
    f[i] -= alpha * b[i] / h0;
    f[i + 1] -= alpha * b[i] * (-1 / h0 - 1 / h1);
    f[i + 2] -= alpha * b[i] / h1;
  }
  free(d0);
  return 0;
}

/* the cells of fe_profileInterval: as wide as the narrowest knot interval, or the width / (4 n) */
static int build_cells(feProfile *p) {
  const double *x = p->y;
  int n = p->n;
  double hmin = x[n - 1] - x[0];
  for (int i = 0; i + 1 < n; i++) hmin = fmin(hmin, x[i + 1] - x[i]);
  double w = x[n - 1] - x[0], h = fmax(hmin, w / (4.0 * n));
  int nc = (int)ceil(w / h) + 1;
  p->cell = malloc(sizeof(int) * (size_t)nc);
  if (!p->cell) return -1;
  p->ncell = nc;
  p->cell_inv = 1 / h;
  for (int k = 0, i = 0; k < nc; k++) {
    double t = x[0] + k * h;
    while (i < n - 2 && x[i + 1] <= t) i++;
    p->cell[k] = i;
  }
  return 0;
}

int fe_profileFromPoints(feProfile *p, int kind, const double *y, const double *z, int n,
                           const char *name, char *err, size_t errlen) {
  memset(p, 0, sizeof *p);
  if (n < MIN_POINTS) return fail(err, errlen, "%s: %d points, need at least %d", name, n, MIN_POINTS);
  if (n > FE_PROFILE_POINTS_MAX)
    return fail(err, errlen, "%s: %d points, at most %d", name, n, FE_PROFILE_POINTS_MAX);
  for (int i = 0; i < n; i++) {
    if (!isfinite(y[i]) || !isfinite(z[i])) return fail(err, errlen, "%s: point %d is not finite", name, i + 1);
    if (i && !(y[i] > y[i - 1]))
      return fail(err, errlen, "%s: lateral coordinate not increasing at point %d", name, i + 1);
  }
  if (y[n - 1] - y[0] > FE_PROFILE_WIDTH_MAX)
    return fail(err, errlen, "%s: %g m wide (y from %g to %g m), at most %g m (coordinates in mm read as metres?)",
                name, y[n - 1] - y[0], y[0], y[n - 1], FE_PROFILE_WIDTH_MAX);
  for (int i = 0; i < n; i++)
    if (fabs(y[i]) > FE_PROFILE_COORD_MAX || fabs(z[i]) > FE_PROFILE_COORD_MAX)
      return fail(err, errlen, "%s: point %d (y = %g m, z = %g m) is more than %g m from the origin "
                  "(coordinates in mm read as metres?)", name, i + 1, y[i], z[i], FE_PROFILE_COORD_MAX);
  double *buf = malloc(sizeof(double) * 7 * (size_t)n);
  if (!buf) return fail(err, errlen, "%s: out of memory", name);
  p->y = buf;
  p->z = buf + n;
  p->m = buf + 2 * n;
  memcpy(p->y, y, sizeof(double) * (size_t)n);
  memcpy(p->z, z, sizeof(double) * (size_t)n);
  spline_moments(n, p->y, p->z, p->m, buf + 3 * n);
  p->c = buf + 4 * n;
  power_form(n, p->y, p->z, p->m, p->c);
  p->n = n;
  if (build_cells(p) != 0) {
    free(buf);
    memset(p, 0, sizeof *p);
    return fail(err, errlen, "%s: out of memory", name);
  }
  p->kind = kind;
  p->y_back = kind == FE_WHEEL ? -0.070 : 0;
  if (kind == FE_RAIL) {
    p->z_top = z[0];
    for (int i = 1; i < n; i++) if (z[i] > p->z_top) p->z_top = z[i];
  }
  snprintf(p->name, sizeof p->name, "%s", name);
  return 0;
}

void fe_profileFree(feProfile *p) {
  free(p->y);
  free(p->cell);
  memset(p, 0, sizeof *p);
}

double fe_profileYmin(const feProfile *p) { return p->y[0]; }
double fe_profileYmax(const feProfile *p) { return p->y[p->n - 1]; }

double fe_profileEval(const feProfile *p, double t, double *dz, double *d2z) {
  const double *x = p->y, *f = p->z, *m = p->m;
  int n = p->n;
  if (t < x[0] || t > x[n - 1]) {  /* linear extension with the end slope */
    int i = t < x[0] ? 0 : n - 2, e = t < x[0] ? 0 : n - 1;
    double h = x[i + 1] - x[i];
    double s = (f[i + 1] - f[i]) / h - h * (2 * m[i] + m[i + 1]) / 6;  /* slope at x[i] */
    if (e) s = (f[i + 1] - f[i]) / h + h * (m[i] + 2 * m[i + 1]) / 6;  /* slope at x[i+1] */
    if (dz) *dz = s;
    if (d2z) *d2z = 0;
    return f[e] + s * (t - x[e]);
  }
  return fe_profileEvalAt(p, fe_profileInterval(p, t), t, dz, d2z);
}

double fe_profileEvalHint(const feProfile *p, double t, int *hint, double *dz, double *d2z) {
  if (t < p->y[0] || t > p->y[p->n - 1]) return fe_profileEval(p, t, dz, d2z);
  int i = fe_profileInterval(p, t);
  *hint = i;
  return fe_profileEvalAt(p, i, t, dz, d2z);
}

/* ---------------------------------------------------------------- S1002 */

/* S1002 sections, coefficients carried over from the
   public DLR definition ( H. Netter; EN 13715 / UIC 510-2). S [mm], F [mm] = radius increase. */
static const double AA = 1.364323640, BA = 0.066666667;
static const double BB = 3.358537058e-02, CB = 1.565681624e-03, DB = 2.810427944e-05,
                    EB = 5.844240864e-08, FB = 1.562379023e-08, GB = 5.309217349e-15,
                    HB = 5.957839843e-12, IB = 2.646656573e-13;
static const double AC = 4.320221063e+03, BC = 1.038384026e+03, CC = 1.065501873e+02,
                    DC = 6.051367875, EC = 2.054332446e-01, FC = 4.169739389e-03,
                    GC = 4.687195829e-05, HC = 2.252755540e-07;
static const double AD = 16.446, BD = 13., CD = 26.210665;
static const double AE = 93.576667419, BE = 2.747477419;
static const double AF = 8.834924130, BF = 20., CF = 58.558326413;
static const double AG = 16., BG = 12., CG = 55.;
static const double AH = 9.519259302, BH = 20.5, CH = 49.5;

static double arc_up(double a, double r, double c, double s) {  /* a + sqrt(r^2 - (s+c)^2) */
  double q = r * r - (s + c) * (s + c);
  return a + sqrt(q > 0 ? q : 0);
}

double fe_s1002_F_mm(double S) {
  if (S >= 32.15796) return AA - BA * S;
  if (S >= -26) {
    double p = IB;  /* Horner form of AB - BB S + CB S^2 - DB S^3 + EB S^4 - FB S^5 + GB S^6 - HB S^7 + IB S^8 */
    p = p * S - HB; p = p * S + GB; p = p * S - FB; p = p * S + EB;
    p = p * S - DB; p = p * S + CB; p = p * S - BB;
    return p * S;
  }
  if (S >= -35) {
    double p = -HC;
    p = p * S - GC; p = p * S - FC; p = p * S - EC; p = p * S - DC; p = p * S - CC; p = p * S - BC;
    return p * S - AC;
  }
  if (S >= -38.426669071) return AD - sqrt(BD * BD - (S + CD) * (S + CD));
  if (S >= -39.764473993) return -AE - BE * S;
  if (S >= -49.662510381) return arc_up(AF, BF, CF, S);
  if (S >= -62.764705882) return arc_up(AG, BG, CG, S);
  return arc_up(AH, BH, CH, S);
}

int fe_profileS1002(feProfile *p, char *err, size_t errlen) {
  /* sampled every 0.05 mm from S = -69.6 mm (the back face is vertical at -70) to 60 mm */
  enum { N = 2593 };
  static double y[N], z[N];
  for (int i = 0; i < N; i++) {
    double S = -69.6 + 0.05 * i;
    y[i] = S * 1e-3;
    z[i] = -fe_s1002_F_mm(S) * 1e-3;
  }
  int rc = fe_profileFromPoints(p, FE_WHEEL, y, z, N, "S1002", err, errlen);
  if (!rc) p->r0 = 0.46;
  return rc;
}

/* ---------------------------------------------------------------- 60E1 / UIC60 */

typedef struct { double *y, *z; int n, cap; } pts;

static void pts_add(pts *q, double y, double z) {
  if (q->n < q->cap) { q->y[q->n] = y; q->z[q->n] = z; q->n++; }
}

/* arc centre (cy, cz) radius r from angle a0 to a1, about `step` apart, excluding the start point */
static void pts_arc(pts *q, double cy, double cz, double r, double a0, double a1, double step) {
  double steps = ceil(fabs(a1 - a0) * r / step);
  int k = steps >= 0 && steps <= q->cap ? (int)steps : q->cap;   // never more points than fit
  for (int i = 1; i <= k; i++) {
    double a = a0 + (a1 - a0) * i / k;
    pts_add(q, cy + r * cos(a), cz + r * sin(a));
  }
}

/* upright 60E1 head, gauge (y < 0) half from the crown top outward, mm
   (EN 13674-1 construction: R300, R80, R13, flank 1:20) */
static void uic60_half(pts *q, double step) {
  const double c1y = 0, c1z = -300, c2y = -7.500533, c2z = -80.127896, c3y = -23.016030, c3z = -14.949147;
  const double e1y = -10.228, e1z = -0.174404, e2y = -26.0265, e2z = -2.302524, e3y = -35.999811,
               e3z = -14.299958;
  pts_add(q, 0, 0);
  pts_arc(q, c1y, c1z, 300, M_PI / 2, atan2(e1z - c1z, e1y - c1y), step);
  pts_arc(q, c2y, c2z, 80, atan2(e1z - c2z, e1y - c2y), atan2(e2z - c2z, e2y - c2y), step);
  pts_arc(q, c3y, c3z, 13, atan2(e2z - c3z, e2y - c3y), atan2(e3z - c3z, e3y - c3y), step);
  for (int i = 1; i <= 10; i++) pts_add(q, e3y - 0.2 * i / 20, e3z - 0.2 * i);  /* 2 mm of flank */
}

int fe_profileUic60(feProfile *p, double incline, char *err, size_t errlen) {
  enum { CAP = 4000 };
  static double hy[CAP], hz[CAP], y[2 * CAP], z[2 * CAP];
  pts half = { hy, hz, 0, CAP };
  uic60_half(&half, 0.05);
  int n = 0;
  double a = atan(incline), c = cos(a), s = sin(a);
  for (int i = half.n - 1; i >= 0; i--, n++) {  /* gauge side (y < 0), then the mirrored field side */
    y[n] = hy[i] * c - hz[i] * s;
    z[n] = hy[i] * s + hz[i] * c;
  }
  for (int i = 1; i < half.n; i++, n++) {
    y[n] = -hy[i] * c - hz[i] * s;
    z[n] = -hy[i] * s + hz[i] * c;
  }
  /* drop points that are not strictly increasing in y or steeper than 60:1 (the flank at 1:20 cant) */
  int k = 0, top = 0;
  for (int i = 0; i < n; i++) {
    if (k && (y[i] <= y[k - 1] || fabs(z[i] - z[k - 1]) > 60 * (y[i] - y[k - 1]))) continue;
    y[k] = y[i]; z[k] = z[i];
    if (z[k] > z[top]) top = k;
    k++;
  }
  double y0 = y[top], z0 = z[top];  /* refine the highest point with a parabola through 3 knots */
  if (top > 0 && top < k - 1) {
    double d1 = (z[top + 1] - z[top - 1]) / (y[top + 1] - y[top - 1]);
    double d2 = 2 * ((z[top + 1] - z[top]) / (y[top + 1] - y[top]) - (z[top] - z[top - 1]) / (y[top] - y[top - 1])) /
                (y[top + 1] - y[top - 1]);
    if (d2 < 0) { y0 = y[top] - d1 / d2; z0 = z[top] - 0.5 * d1 * d1 / d2; }
  }
  for (int i = 0; i < k; i++) { y[i] = (y[i] - y0) * 1e-3; z[i] = (z[i] - z0) * 1e-3; }
  char name[64];
  snprintf(name, sizeof name, "60E1 1:%.0f", incline > 0 ? 1 / incline : 0.0);
  int rc = fe_profileFromPoints(p, FE_RAIL, y, z, k, name, err, errlen);
  if (!rc) p->z_top = 0;
  return rc;
}

/* ---------------------------------------------------------------- cone */

int fe_profileCone(feProfile *p, double conicity, double r0, double y_flange, double flange_angle,
                    char *err, size_t errlen) {
  enum { N = 1201 };
  static double y[N], z[N];
  const double w = 0.002, t = tan(flange_angle);
  for (int i = 0; i < N; i++) {
    y[i] = -0.060 + 1e-4 * i;  /* -60 mm .. 60 mm */
    double x = (y_flange - y[i]) / w;
    double soft = x > 30 ? x : log1p(exp(x));  /* smooth max(0, x) */
    z[i] = conicity * y[i] - (flange_angle > 0 ? t * w * soft : 0);
  }
  int rc = fe_profileFromPoints(p, FE_WHEEL, y, z, N, "cone", err, errlen);
  if (!rc) { p->r0 = r0; p->y_back = y_flange - 0.030; }
  return rc;
}

/* ---------------------------------------------------------------- point files */

static int is_comment(const char *s) {
  while (isspace((unsigned char)*s)) s++;
  return *s == 0 || *s == '#' || *s == '%' || *s == '!';
}

/* "# header: key = value" lines of the SIMPACK-derived files: units.len.f > 0 (length units a
   metre), mirror.y 0 or 1; anything else an error */
static int read_header(const char *line, double *unit, int *mirror, int *simpack, char *msg, size_t cap) {
  const char *h = strstr(line, "header:");
  if (!h) return 0;
  const char *v = strchr(h, '=');
  if (!v) return 0;
  char *e;
  double x = strtod(v + 1, &e);
  int number = e != v + 1;
  if (strstr(h, "units.len.f")) {
    if (!number || !(x > 0) || !isfinite(x))
      return fail(msg, cap, "units.len.f must be a positive number of length units a metre");
    *unit = 1 / x; *simpack = 1;
  }
  if (strstr(h, "mirror.y")) {
    if (!number || (x != 0 && x != 1)) return fail(msg, cap, "mirror.y must be 0 or 1");
    *mirror = x == 1; *simpack = 1;
  }
  return 0;
}

/* exactly two numbers, separated by blanks, a comma or a semicolon, then nothing but blanks or a
   comment; msg says what is wrong otherwise */
static int parse_point(const char *s, double *a, double *b, char *msg, size_t cap) {
  char *e;
  const char *start = s;
  *a = strtod(s, &e);
  if (e == s) return fail(msg, cap, "expected two numbers");
  s = e;
  int commas = 0;
  while (isspace((unsigned char)*s) || *s == ',' || *s == ';') commas += *s++ == ',';
  *b = strtod(s, &e);
  if (e == s) return fail(msg, cap, "expected two numbers");
  s = e;
  while (isspace((unsigned char)*s)) s++;
  if (*s == 0 || is_comment(s)) return 0;
  double c = strtod(s, &e);
  (void)c;
  if (e != s) {
    if (commas || strchr(s, ','))
      return fail(msg, cap, "more than two numbers in '%.40s' (decimal commas? write 10.5, not 10,5)", start);
    return fail(msg, cap, "more than two numbers (expected two numbers: y z)");
  }
  return fail(msg, cap, "unexpected text '%.20s' after two numbers", s);
}

typedef struct { double *y, *z; int *line; int n, cap; } rawpts;

static int raw_push(rawpts *r, double y, double z, int line) {
  if (r->n == r->cap) {
    int cap = r->cap ? 2 * r->cap : 1024;
    double *ny = realloc(r->y, sizeof(double) * (size_t)cap), *nz;
    if (!ny) return -1;
    r->y = ny;
    nz = realloc(r->z, sizeof(double) * (size_t)cap);
    if (!nz) return -1;
    r->z = nz;
    int *nl = realloc(r->line, sizeof(int) * (size_t)cap);
    if (!nl) return -1;
    r->line = nl;
    r->cap = cap;
  }
  r->y[r->n] = y; r->z[r->n] = z; r->line[r->n] = line; r->n++;
  return 0;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* strictly monotonic y (either way), no gap much larger than the median step */
static int check_points(const rawpts *r, const char *path, double gap_factor, char *err, size_t errlen) {
  int dir = r->y[r->n - 1] > r->y[0] ? 1 : -1;
  for (int i = 1; i < r->n; i++)
    if (dir * (r->y[i] - r->y[i - 1]) <= 0)
      return fail(err, errlen, "%s:%d: lateral coordinate not monotonic (%g after %g)", path, r->line[i],
                  r->y[i], r->y[i - 1]);
  double *d = malloc(sizeof(double) * (size_t)(r->n - 1));
  if (!d) return fail(err, errlen, "%s: out of memory", path);
  for (int i = 1; i < r->n; i++) d[i - 1] = fabs(r->y[i] - r->y[i - 1]);
  qsort(d, (size_t)(r->n - 1), sizeof(double), cmp_double);
  double med = d[(r->n - 1) / 2];
  free(d);
  for (int i = 1; i < r->n; i++)
    if (fabs(r->y[i] - r->y[i - 1]) > gap_factor * med)
      return fail(err, errlen, "%s:%d: gap in the profile: lateral step %g, typical step %g", path, r->line[i],
                  fabs(r->y[i] - r->y[i - 1]), med);
  return 0;
}

/* the rest of a line longer than the buffer: 1 if it was only blanks */
static int skip_rest(FILE *f) {
  int c, blank = 1;
  while ((c = fgetc(f)) != EOF && c != '\n') blank &= isspace(c) != 0;
  return blank;
}

static int read_points(FILE *f, const char *path, rawpts *r, double *unit, int *mirror, int *simpack,
                       char *err, size_t errlen) {
  char line[1024], msg[FE_ERRLEN];
  int ln = 0;
  while (fgets(line, sizeof line, f)) {
    ln++;
    size_t len = strlen(line);
    int whole = len < sizeof line - 1 || line[len - 1] == '\n' || feof(f);
    if (!whole) {   // a comment of any length is skipped; a data line that long is no point
      int blank_rest = skip_rest(f);
      const char *t = line + strspn(line, " \t\r\n\f\v");
      int comment = *t == '#' || *t == '%' || *t == '!';
      if (!comment && !(*t == 0 && blank_rest))
        return fail(err, errlen, "%s:%d: line longer than %d bytes (expected two numbers)", path, ln,
                    (int)sizeof line - 2);
    }
    while (len > 0 && (line[len - 1] == '\n' || line[len - 1] == '\r')) line[--len] = 0;
    if (is_comment(line)) {
      if (read_header(line, unit, mirror, simpack, msg, sizeof msg)) return fail(err, errlen, "%s:%d: %s", path, ln, msg);
      continue;
    }
    double a, b;
    if (parse_point(line, &a, &b, msg, sizeof msg)) return fail(err, errlen, "%s:%d: %s", path, ln, msg);
    if (!isfinite(a) || !isfinite(b)) return fail(err, errlen, "%s:%d: not a finite number", path, ln);
    if (r->n >= FE_PROFILE_POINTS_MAX)
      return fail(err, errlen, "%s:%d: more than %d points", path, ln, FE_PROFILE_POINTS_MAX);
    if (raw_push(r, a, b, ln)) return fail(err, errlen, "%s: out of memory", path);
  }
  return 0;
}

static const char *base_name(const char *path) {
  const char *s = strrchr(path, '/');
  return s ? s + 1 : path;
}

int fe_profileLoad(feProfile *p, const char *path, const feProfileOpts *opt, char *err, size_t errlen) {
  feProfileOpts o = { 0 };
  if (opt) o = *opt;
  memset(p, 0, sizeof *p);
  FILE *f = fopen(path, "r");
  if (!f) return fail(err, errlen, "%s: cannot open", path);
  rawpts r = { 0 };
  double unit = o.unit_mm ? 1e-3 : 1;
  int mirror = o.mirror_y, simpack = 0;
  int rc = read_points(f, path, &r, &unit, &mirror, &simpack, err, errlen);
  fclose(f);
  if (!rc && r.n < MIN_POINTS) rc = fail(err, errlen, "%s: %d points, need at least %d", path, r.n, MIN_POINTS);
  if (!rc) rc = check_points(&r, path, o.gap_factor > 0 ? o.gap_factor : 10, err, errlen);
  if (!rc) {
    double sy = (mirror ? -unit : unit), sz = (o.z_down || simpack) ? -unit : unit;
    for (int i = 0; i < r.n; i++) { r.y[i] *= sy; r.z[i] *= sz; }
    if (r.y[r.n - 1] < r.y[0])  /* reverse into increasing y */
      for (int i = 0, j = r.n - 1; i < j; i++, j--) {
        double t = r.y[i]; r.y[i] = r.y[j]; r.y[j] = t;
        t = r.z[i]; r.z[i] = r.z[j]; r.z[j] = t;
      }
    if (o.smooth > 0) {  /* cut-off wavelength: alpha = 1 / (h k_c^4), h the mean step */
      double kc = 2 * M_PI / o.smooth, h = (r.y[r.n - 1] - r.y[0]) / (r.n - 1);
      if (smooth_values(r.n, r.y, r.z, 1 / (h * kc * kc * kc * kc))) rc = fail(err, errlen, "%s: out of memory", path);
    }
    if (!rc) rc = fe_profileFromPoints(p, o.kind, r.y, r.z, r.n, base_name(path), err, errlen);
  }
  if (!rc && o.kind == FE_RAIL && o.top_at_origin) p->z_top = 0;
  if (!rc && o.kind == FE_WHEEL) {
    p->y_back = o.y_back != 0 ? o.y_back * unit : -0.070;
    p->r0 = o.r0;
  }
  free(r.y); free(r.z); free(r.line);
  return rc;
}
