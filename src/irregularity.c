/* Sampled track irregularities (irregularity.h): construction from arrays, the text reader with
   its header directives and line-numbered errors, the writer, fades, and evaluation at s. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "irregularity.h"
#include "model.h"
#include "error.h"

#define MAXLINE 4096

#define fail(...) fe_fail(FE_ERROR, __VA_ARGS__)

/* one sample of the given columns to rail positions */
static void to_rails(int columns, const double *v, double *r) {
  if (columns == FE_IRR_COLS_RAILS) {
    memcpy(r, v, 4 * sizeof *r);
    return;
  }
  r[0] = v[FE_IRR_ALIGN] + 0.5 * v[FE_IRR_GAUGE];
  r[1] = v[FE_IRR_ALIGN] - 0.5 * v[FE_IRR_GAUGE];
  r[2] = v[FE_IRR_LEVEL] - 0.5 * v[FE_IRR_CROSS];
  r[3] = v[FE_IRR_LEVEL] + 0.5 * v[FE_IRR_CROSS];
}

static void to_combined(const double *r, double *c) {
  c[FE_IRR_ALIGN] = 0.5 * (r[0] + r[1]);
  c[FE_IRR_LEVEL] = 0.5 * (r[2] + r[3]);
  c[FE_IRR_CROSS] = r[3] - r[2];
  c[FE_IRR_GAUGE] = r[0] - r[1];
}

/* three-point slopes (one-sided at the ends), for the cubic Hermite interpolation */
static void compute_slopes(feIrregularity *irr) {
  const double *s = irr->s, *v = irr->rail;
  for (int i = 0; i < irr->n; i++)
    for (int c = 0; c < 4; c++) {
      int a = i > 0 ? i - 1 : i, b = i + 1 < irr->n ? i + 1 : i;
      double dl = i > a ? (v[4 * i + c] - v[4 * a + c]) / (s[i] - s[a]) : 0;
      double dr = b > i ? (v[4 * b + c] - v[4 * i + c]) / (s[b] - s[i]) : 0;
      double hl = s[i] - s[a], hr = s[b] - s[i];
      irr->slope[4 * i + c] = a == i ? dr : b == i ? dl : (hl * dr + hr * dl) / (hl + hr);
    }
}

/* uniform grid detection: step or 0 */
static double uniform_step(const double *s, int n) {
  double ds = (s[n - 1] - s[0]) / (n - 1);
  for (int i = 1; i < n; i++)
    if (fabs(s[i] - (s[0] + i * ds)) > 1e-9 * ds) return 0;
  return ds;
}

/* takes ownership of s and rail (n x 4 rail positions) */
static int adopt(feIrregularity *irr, int n, double *s, double *rail, int cubic, char *err,
                 size_t errlen) {
  memset(irr, 0, sizeof *irr);
  irr->n = n;
  irr->s = s;
  irr->rail = rail;
  irr->ds = uniform_step(s, n);
  if (cubic) {
    irr->slope = malloc((size_t)n * 4 * sizeof *irr->slope);
    if (!irr->slope) {
      fe_irrFree(irr);
      return fail(err, errlen, "irregularities: out of memory");
    }
    compute_slopes(irr);
  }
  return FE_OK;
}

int fe_irrMake(feIrregularity *irr, int n, const double *s, const double *v, int columns, int cubic,
                char *err, size_t errlen) {
  memset(irr, 0, sizeof *irr);
  if (n < 2) return fail(err, errlen, "irregularities: %d samples, at least 2 needed", n);
  if (n > FE_IRR_SAMPLES_MAX) return fail(err, errlen, "irregularities: %d samples, at most %d", n, FE_IRR_SAMPLES_MAX);
  if (columns != FE_IRR_COLS_COMBINED && columns != FE_IRR_COLS_RAILS)
    return fail(err, errlen, "irregularities: unknown column layout %d", columns);
  for (int i = 0; i < n; i++) {
    for (int c = 0; c < 4; c++)
      if (!isfinite(v[4 * i + c]))
        return fail(err, errlen, "irregularities: sample %d: value %d is not a finite number", i + 1,
                    c + 1);
    if (!isfinite(s[i]) || (i > 0 && !(s[i] > s[i - 1])))
      return fail(err, errlen, "irregularities: sample %d: s = %g m is not greater than the one "
                  "before", i + 1, s[i]);
  }
  double *ss = malloc((size_t)n * sizeof *ss), *rail = malloc((size_t)n * 4 * sizeof *rail);
  if (!ss || !rail) {
    free(ss); free(rail);
    return fail(err, errlen, "irregularities: out of memory");
  }
  memcpy(ss, s, (size_t)n * sizeof *ss);
  for (int i = 0; i < n; i++) to_rails(columns, v + 4 * i, rail + 4 * i);
  return adopt(irr, n, ss, rail, cubic, err, errlen);
}

void fe_irrFree(feIrregularity *irr) {
  free(irr->s); free(irr->rail); free(irr->slope);
  memset(irr, 0, sizeof *irr);
}

/* ---- reader ---- */

typedef struct {          // a growing table of rows while reading
  int n, cap;
  double *s, *v;
} rows;

static int push_row(rows *r, const double *x) {
  if (r->n == r->cap) {
    int cap = r->cap ? 2 * r->cap : 1024;
    double *s = realloc(r->s, (size_t)cap * sizeof *s);
    if (s) r->s = s;
    double *v = realloc(r->v, (size_t)cap * 4 * sizeof *v);
    if (v) r->v = v;
    if (!s || !v) return -1;
    r->cap = cap;
  }
  r->s[r->n] = x[0];
  memcpy(r->v + 4 * r->n, x + 1, 4 * sizeof *x);
  r->n++;
  return 0;
}

static char *skip_space(char *p) {
  while (isspace((unsigned char)*p)) p++;
  return p;
}

/* header directive in a comment line: "columns: ..." or "unit: ..."; 1 if one was read, 0 for a
   plain comment, -1 when malformed */
static int directive(char *p, int *columns, int *unit) {
  p = skip_space(p);
  if (!strncasecmp(p, "unit:", 5)) {
    char word[16] = "";
    sscanf(p + 5, "%15s", word);
    if (!strcasecmp(word, "mm")) *unit = FE_IRR_UNIT_MM;
    else if (!strcasecmp(word, "m")) *unit = FE_IRR_UNIT_M;
    else return -1;
    return 1;
  }
  if (!strncasecmp(p, "columns:", 8)) {
    char w[5][16];
    if (sscanf(p + 8, "%15s %15s %15s %15s %15s", w[0], w[1], w[2], w[3], w[4]) != 5) return -1;
    if (strcasecmp(w[0], "s")) return -1;
    if (!strcasecmp(w[1], "align") && !strcasecmp(w[2], "level") && !strcasecmp(w[3], "cross") &&
        !strcasecmp(w[4], "gauge")) *columns = FE_IRR_COLS_COMBINED;
    else if (!strcasecmp(w[1], "yl") && !strcasecmp(w[2], "yr") && !strcasecmp(w[3], "zl") &&
             !strcasecmp(w[4], "zr")) *columns = FE_IRR_COLS_RAILS;
    else return -1;
    return 1;
  }
  return 0;
}

/* parses the 5 numbers of a data line; 0 or FE_ERROR with the message */
static int parse_row(char *p, double x[5], const char *path, int line, char *err, size_t errlen) {
  int k = 0;
  for (;;) {
    p = skip_space(p);
    if (!*p) break;
    char *end;
    errno = 0;
    double v = strtod(p, &end);
    char *tok_end = end;
    while (*tok_end && !isspace((unsigned char)*tok_end)) tok_end++;
    if (end == p || end != tok_end || !isfinite(v)) {
      *tok_end = 0;
      return fail(err, errlen, "%s:%d: column %d: '%s' is not a number", path, line, k + 1, p);
    }
    if (k == 5)
      return fail(err, errlen, "%s:%d: more than 5 columns (s and 4 irregularities)", path, line);
    x[k++] = v;
    p = end;
  }
  if (k < 5)
    return fail(err, errlen, "%s:%d: %d columns, 5 expected (s and 4 irregularities)", path, line, k);
  return 0;
}

/* reads the data rows, with columns and unit from the options or else from the header lines */
static int read_rows(FILE *f, const char *path, const feIrrOptions *o, int *columns, int *unit,
                     rows *r, char *err, size_t errlen) {
  char buf[MAXLINE];
  int line = 0;
  while (fgets(buf, sizeof buf, f)) {
    line++;
    if (!strchr(buf, '\n') && !feof(f))
      return fail(err, errlen, "%s:%d: line longer than %d characters", path, line, MAXLINE - 2);
    char *p = skip_space(buf);
    if (*p == '#') {
      int c = *columns, u = *unit, k = directive(p + 1, &c, &u);
      if (k < 0)
        return fail(err, errlen, "%s:%d: bad header line (expected 'unit: mm|m' or "
                    "'columns: s align level cross gauge' or 'columns: s yl yr zl zr')", path, line);
      if (k > 0 && r->n)
        return fail(err, errlen, "%s:%d: header line after the data", path, line);
      if (!o->columns) *columns = c;
      if (!o->unit) *unit = u;
      continue;
    }
    if (!*p) continue;
    double x[5];
    if (parse_row(p, x, path, line, err, errlen)) return FE_ERROR;
    if (*columns == FE_IRR_COLS_NONE)
      return fail(err, errlen, "%s:%d: columns not stated (a '# columns: ...' line or the option)",
                  path, line);
    if (*unit == FE_IRR_UNIT_NONE)
      return fail(err, errlen, "%s:%d: unit not stated (a '# unit: mm' or '# unit: m' line or the "
                  "option)", path, line);
    if (r->n && !(x[0] > r->s[r->n - 1]))
      return fail(err, errlen, "%s:%d: s = %g m is not greater than the previous %g m", path, line,
                  x[0], r->s[r->n - 1]);
    double scale = *unit == FE_IRR_UNIT_MM ? 1e-3 : 1;
    for (int c = 1; c < 5; c++) x[c] *= scale;
    if (r->n >= FE_IRR_SAMPLES_MAX)
      return fail(err, errlen, "%s:%d: more than %d data lines", path, line, FE_IRR_SAMPLES_MAX);
    if (push_row(r, x)) return fail(err, errlen, "%s: out of memory", path);
  }
  if (r->n < 2) return fail(err, errlen, "%s: %d data lines, at least 2 needed", path, r->n);
  return FE_OK;
}

int fe_irrRead(feIrregularity *irr, const char *path, const feIrrOptions *opt, char *err,
                size_t errlen) {
  memset(irr, 0, sizeof *irr);
  feIrrOptions o = { 0 };
  if (opt) o = *opt;
  FILE *f = fopen(path, "r");
  if (!f) return fail(err, errlen, "%s: cannot open: %s", path, strerror(errno));
  int columns = o.columns, unit = o.unit;
  rows r = { 0 };
  int st = read_rows(f, path, &o, &columns, &unit, &r, err, errlen);
  fclose(f);
  if (st != FE_OK) {
    free(r.s); free(r.v);
    return st;
  }
  for (int i = 0; i < r.n; i++) {
    double v[4];
    memcpy(v, r.v + 4 * i, sizeof v);
    to_rails(columns, v, r.v + 4 * i);
  }
  st = adopt(irr, r.n, r.s, r.v, o.cubic, err, errlen);
  if (st == FE_OK && o.fade > 0) fe_irrFade(irr, o.fade);
  return st;
}

int fe_irrWrite(const feIrregularity *irr, const char *path, int columns, int unit, char *err,
                 size_t errlen) {
  FILE *f = fopen(path, "w");
  if (!f) return fail(err, errlen, "%s: cannot create: %s", path, strerror(errno));
  double scale = unit == FE_IRR_UNIT_MM ? 1e3 : 1;
  fprintf(f, "# ferro track irregularities, %d samples\n", irr->n);
  fprintf(f, "# columns: %s\n", columns == FE_IRR_COLS_RAILS ? "s yl yr zl zr"
                                                             : "s align level cross gauge");
  fprintf(f, "# unit: %s\n", unit == FE_IRR_UNIT_MM ? "mm" : "m");
  for (int i = 0; i < irr->n; i++) {
    double c[4];
    const double *v = irr->rail + 4 * i;
    if (columns != FE_IRR_COLS_RAILS) to_combined(v, c); else memcpy(c, v, sizeof c);
    fprintf(f, "%.17g %.17g %.17g %.17g %.17g\n", irr->s[i], c[0] * scale, c[1] * scale,
            c[2] * scale, c[3] * scale);
  }
  int bad = ferror(f), errnum = bad ? errno : 0;   // an earlier write failed, or the last one
  if (fclose(f) != 0 || bad)
    return fail(err, errlen, "%s: write error: %s", path, strerror(errnum ? errnum : errno));
  return FE_OK;
}

/* ---- evaluation ---- */

double fe_smoothstep5(double u) {
  if (u <= 0) return 0;
  if (u >= 1) return 1;
  return u * u * u * (10 + u * (-15 + 6 * u));
}

void fe_irrFade(feIrregularity *irr, double length) {
  if (!(length > 0)) return;
  double a = irr->s[0], b = irr->s[irr->n - 1];
  for (int i = 0; i < irr->n; i++) {
    double q = fe_smoothstep5(fmin(irr->s[i] - a, b - irr->s[i]) / length);
    for (int c = 0; c < 4; c++) irr->rail[4 * i + c] *= q;
  }
  if (irr->slope) compute_slopes(irr);
}

static int interval(const feIrregularity *irr, double s, int *hint) {
  const double *x = irr->s;
  int n = irr->n, i;
  if (irr->ds > 0) {
    double r = (s - x[0]) / irr->ds;      // range-checked before the cast (s may be NaN or huge)
    i = r >= 0 ? (r < n - 2 ? (int)r : n - 2) : 0;
    if (s < x[i] && i > 0) i--;            // rounding at the breaks
    else if (s >= x[i + 1] && i < n - 2) i++;
    return i;
  }
  i = hint ? *hint : 0;
  if (i < 0 || i > n - 2) i = 0;
  if (!(s >= x[i] && s < x[i + 1])) {
    int lo = 0, hi = n - 1;
    while (hi - lo > 1) {
      int mid = (lo + hi) / 2;
      if (x[mid] <= s) lo = mid; else hi = mid;
    }
    i = lo;
  }
  if (hint) *hint = i;
  return i;
}

void fe_irrAt(const feIrregularity *irr, double s, int *hint, feIrrPoint *p) {
  double r[4] = { 0 }, d[4] = { 0 };
  if (irr && irr->n >= 2 && s >= irr->s[0] && s <= irr->s[irr->n - 1]) {
    int i = interval(irr, s, hint);
    double h = irr->s[i + 1] - irr->s[i], u = (s - irr->s[i]) / h;
    const double *v0 = irr->rail + 4 * i, *v1 = v0 + 4;
    if (irr->slope) {   // cubic Hermite
      const double *m0 = irr->slope + 4 * i, *m1 = m0 + 4;
      double h00 = (1 + 2 * u) * (1 - u) * (1 - u), h10 = u * (1 - u) * (1 - u);
      double h01 = u * u * (3 - 2 * u), h11 = u * u * (u - 1);
      double g00 = 6 * u * (u - 1) / h, g10 = (1 - u) * (1 - 3 * u), g11 = u * (3 * u - 2);
      for (int c = 0; c < 4; c++) {
        r[c] = h00 * v0[c] + h10 * h * m0[c] + h01 * v1[c] + h11 * h * m1[c];
        d[c] = g00 * (v0[c] - v1[c]) + g10 * m0[c] + g11 * m1[c];
      }
    } else {
      for (int c = 0; c < 4; c++) {
        d[c] = (v1[c] - v0[c]) / h;
        r[c] = v0[c] + (s - irr->s[i]) * d[c];
      }
    }
  }
  p->yl = r[0]; p->yr = r[1]; p->zl = r[2]; p->zr = r[3];
  p->dyl = d[0]; p->dyr = d[1]; p->dzl = d[2]; p->dzr = d[3];
  double c[4];
  to_combined(r, c);
  p->align = c[FE_IRR_ALIGN];
  p->level = c[FE_IRR_LEVEL];
  p->cross = c[FE_IRR_CROSS];
  p->gauge = c[FE_IRR_GAUGE];
}
