/* Series tables and column statistics (see series.h): the CSV reader and writer, one-pass moments,
   percentiles by selection (O(n) on average, no sort), and binary search on time or distance. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "series.h"

static char *dup_range(const char *s, size_t n) {
  char *c = malloc(n + 1);
  if (c) { memcpy(c, s, n); c[n] = 0; }
  return c;
}

int fe_tableMake(feTable *t, int ncol, long cap, const char *const *names, const char *const *units,
                 char *err, size_t errlen) {
  memset(t, 0, sizeof(*t));
  if (ncol <= 0) return fe_fail(FE_ERROR, err, errlen, "series: a table needs at least one column");
  if (cap < 16) cap = 16;
  t->name = calloc((size_t)ncol, sizeof(char *));
  t->unit = calloc((size_t)ncol, sizeof(char *));
  t->col = calloc((size_t)ncol, sizeof(double *));
  t->ncol = ncol;
  t->cap = cap;
  int ok = t->name && t->unit && t->col;
  for (int j = 0; ok && j < ncol; j++) {
    const char *u = units && units[j] ? units[j] : "";
    t->name[j] = dup_range(names[j], strlen(names[j]));
    t->unit[j] = dup_range(u, strlen(u));
    t->col[j] = malloc(sizeof(double) * (size_t)cap);
    ok = t->name[j] && t->unit[j] && t->col[j];
  }
  if (!ok) {
    fe_tableFree(t);
    return fe_fail(FE_ERROR, err, errlen, "series: out of memory for %d columns of %ld rows", ncol, cap);
  }
  return FE_OK;
}

void fe_tableFree(feTable *t) {
  for (int j = 0; j < t->ncol; j++) {
    if (t->name) free(t->name[j]);
    if (t->unit) free(t->unit[j]);
    if (t->col) free(t->col[j]);
  }
  free(t->name);
  free(t->unit);
  free(t->col);
  memset(t, 0, sizeof(*t));
}

static int grow(feTable *t, char *err, size_t errlen) {
  long cap = t->cap * 2;
  for (int j = 0; j < t->ncol; j++) {
    double *c = realloc(t->col[j], sizeof(double) * (size_t)cap);
    if (!c) return fe_fail(FE_ERROR, err, errlen, "series: out of memory at %ld rows", t->nrow);
    t->col[j] = c;
  }
  t->cap = cap;
  return FE_OK;
}

int fe_tableAppend(feTable *t, const double *row, char *err, size_t errlen) {
  if (t->nrow == t->cap && grow(t, err, errlen) != FE_OK) return FE_ERROR;
  for (int j = 0; j < t->ncol; j++) t->col[j][t->nrow] = row[j];
  t->nrow++;
  return FE_OK;
}

int fe_tableFind(const feTable *t, const char *name) {
  for (int j = 0; j < t->ncol; j++) if (!strcmp(t->name[j], name)) return j;
  return -1;
}

/* "name [unit]" (spaces trimmed) split into two new strings */
static int parse_head(const char *s, size_t n, char **name, char **unit) {
  while (n && (*s == ' ' || *s == '"')) { s++; n--; }
  while (n && (s[n - 1] == ' ' || s[n - 1] == '\r' || s[n - 1] == '\n' || s[n - 1] == '"')) n--;
  const char *br = memchr(s, '[', n);
  size_t nn = br ? (size_t)(br - s) : n;
  while (nn && s[nn - 1] == ' ') nn--;
  *name = dup_range(s, nn);
  if (br && s[n - 1] == ']') *unit = dup_range(br + 1, (size_t)(s + n - 1 - (br + 1)));
  else *unit = dup_range("", 0);
  return *name && *unit;
}

static int read_header(feTable *t, const char *line, const char *path, char *err, size_t errlen) {
  int n = 1;
  for (const char *c = line; *c; c++) n += *c == ',';
  char **names = calloc((size_t)n, sizeof(char *)), **units = calloc((size_t)n, sizeof(char *));
  int status = names && units ? FE_OK : fe_fail(FE_ERROR, err, errlen, "series: out of memory");
  const char *c = line;
  for (int j = 0; j < n && status == FE_OK; j++) {
    const char *e = strchr(c, ',');
    size_t len = e ? (size_t)(e - c) : strlen(c);
    if (!parse_head(c, len, &names[j], &units[j]))
      status = fe_fail(FE_ERROR, err, errlen, "series: out of memory");
    else if (!names[j][0])
      status = fe_fail(FE_ERROR, err, errlen, "read '%s': column %d of the header has no name", path, j + 1);
    c = e ? e + 1 : c + len;
  }
  if (status == FE_OK)
    status = fe_tableMake(t, n, 1024, (const char *const *)names, (const char *const *)units, err, errlen);
  for (int j = 0; j < n; j++) { if (names) free(names[j]); if (units) free(units[j]); }
  free(names);
  free(units);
  return status;
}

/* a decimal number at c (Clinger's fast path: at most 19 digits and a power of ten up to 22, both
   exact in double, so one division or product rounds correctly); anything else goes to strtod */
static double parse_number(const char *c, char **end) {
  static const double pow10[23] = { 1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12,
                                    1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22 };
  const char *p = c;
  int neg = *p == '-';
  if (*p == '-' || *p == '+') p++;
  unsigned long long m = 0;
  int exp10 = 0;
  const char *d0 = p;
  for (; *p >= '0' && *p <= '9'; p++) m = m * 10 + (unsigned)(*p - '0');
  int digits = (int)(p - d0);
  if (*p == '.') {
    const char *f0 = ++p;
    for (; *p >= '0' && *p <= '9'; p++) m = m * 10 + (unsigned)(*p - '0');
    exp10 = -(int)(p - f0);
    digits -= exp10;
  }
  int any = digits > 0;   // leading zeros count too: past 19 digits strtod takes over
  if (!any || digits > 19) return strtod(c, end);
  if (*p == 'e' || *p == 'E') {
    const char *q = p + 1;
    int eneg = *q == '-', e = 0;
    if (*q == '-' || *q == '+') q++;
    if (!(*q >= '0' && *q <= '9')) return strtod(c, end);
    for (; *q >= '0' && *q <= '9' && e < 10000; q++) e = e * 10 + (*q - '0');
    exp10 += eneg ? -e : e;
    p = q;
  }
  if (m >= (1ULL << 53) || exp10 < -22 || exp10 > 22) return strtod(c, end);
  *end = (char *)p;
  double v = exp10 < 0 ? (double)m / pow10[-exp10] : (double)m * pow10[exp10];
  return neg ? -v : v;
}

/* one data line into row[0..ncol) */
static int read_row(const feTable *t, char *line, double *row, const char *path, long lineno,
                    char *err, size_t errlen) {
  char *c = line;
  for (int j = 0; j < t->ncol; j++) {
    while (*c == ' ') c++;
    if (*c == ',' || *c == '\n' || *c == '\r' || *c == 0) row[j] = NAN;
    else {
      char *end;
      row[j] = parse_number(c, &end);
      while (*end == ' ' || *end == '\r') end++;
      if (end == c || (*end != ',' && *end != '\n' && *end != 0))
        return fe_fail(FE_ERROR, err, errlen, "read '%s': line %ld, column %d ('%s'): expected a number",
                       path, lineno, j + 1, t->name[j]);
      c = end;
    }
    if (j + 1 < t->ncol) {
      if (*c != ',')
        return fe_fail(FE_ERROR, err, errlen, "read '%s': line %ld has %d cells, the header %d columns",
                       path, lineno, j + 1, t->ncol);
      c++;
    }
  }
  while (*c == ' ' || *c == '\r' || *c == '\n') c++;
  if (*c)
    return fe_fail(FE_ERROR, err, errlen, "read '%s': line %ld has more cells than the header's %d columns",
                   path, lineno, t->ncol);
  return FE_OK;
}

static int blank(const char *s) {
  while (*s == ' ' || *s == '\r' || *s == '\n' || *s == '\t') s++;
  return *s == 0;
}

int fe_tableRead(feTable *t, const char *path, char *err, size_t errlen) {
  memset(t, 0, sizeof(*t));
  FILE *f = fopen(path, "r");
  if (!f) return fe_fail(FE_ERROR, err, errlen, "read: cannot open '%s': %s", path, strerror(errno));
  char *line = NULL;
  size_t cap = 0;
  long lineno = 0;
  double *row = NULL;
  int status = FE_OK, have_header = 0;
  while (status == FE_OK && getline(&line, &cap, f) >= 0) {
    lineno++;
    if (line[0] == '#' || blank(line)) continue;
    if (!have_header) {
      status = read_header(t, line, path, err, errlen);
      have_header = 1;
      row = status == FE_OK ? malloc(sizeof(double) * (size_t)t->ncol) : NULL;
      if (status == FE_OK && !row) status = fe_fail(FE_ERROR, err, errlen, "series: out of memory");
      continue;
    }
    status = read_row(t, line, row, path, lineno, err, errlen);
    if (status == FE_OK) status = fe_tableAppend(t, row, err, errlen);
  }
  if (status == FE_OK && !have_header)
    status = fe_fail(FE_ERROR, err, errlen, "read '%s': no header line (expected names such as 'time [s],s [m],...')", path);
  free(line);
  free(row);
  fclose(f);
  if (status != FE_OK) fe_tableFree(t);
  return status;
}

int fe_tableWrite(const feTable *t, const char *path, const int *cols, int ncols, long i0, long i1,
                  char *err, size_t errlen) {
  FILE *f = fopen(path, "w");
  if (!f) return fe_fail(FE_ERROR, err, errlen, "write: cannot open '%s' for writing: %s", path, strerror(errno));
  for (int k = 0; k < ncols; k++) {
    int j = cols[k];
    fprintf(f, "%s%s", k ? "," : "", t->name[j]);
    if (t->unit[j][0]) fprintf(f, " [%s]", t->unit[j]);
  }
  fputc('\n', f);
  for (long i = i0; i < i1; i++) {
    for (int k = 0; k < ncols; k++) fprintf(f, k ? ",%.10g" : "%.10g", t->col[cols[k]][i]);
    fputc('\n', f);
  }
  int bad = ferror(f);
  if (fclose(f) != 0 || bad)
    return fe_fail(FE_ERROR, err, errlen, "write: writing '%s' failed: %s", path, strerror(errno));
  return FE_OK;
}

void fe_seriesStats(const double *x, long n, feStats *st) {
  double sum = 0, sum2 = 0, lo = INFINITY, hi = -INFINITY;
  long k = 0;
  for (long i = 0; i < n; i++) {
    double v = x[i];
    if (isnan(v)) continue;
    sum += v;
    sum2 += v * v;
    lo = v < lo ? v : lo;
    hi = v > hi ? v : hi;
    k++;
  }
  st->n = k;
  st->min = k ? lo : (double)NAN;
  st->max = k ? hi : (double)NAN;
  st->mean = k ? sum / (double)k : (double)NAN;
  st->rms = k ? sqrt(sum2 / (double)k) : (double)NAN;
  if (k) {   // about the mean, in a second pass (no cancellation)
    double s = 0;
    for (long i = 0; i < n; i++) if (!isnan(x[i])) s += (x[i] - st->mean) * (x[i] - st->mean);
    st->std = sqrt(s / (double)k);
  } else st->std = (double)NAN;
}

/* the k-th smallest of a[0..n) (Hoare's selection; a is reordered) */
static double select_kth(double *a, long n, long k) {
  long lo = 0, hi = n - 1;
  while (lo < hi) {
    double pivot = a[lo + (hi - lo) / 2];
    long i = lo, j = hi;
    while (i <= j) {
      while (a[i] < pivot) i++;
      while (a[j] > pivot) j--;
      if (i <= j) { double tmp = a[i]; a[i] = a[j]; a[j] = tmp; i++; j--; }
    }
    if (k <= j) hi = j;
    else if (k >= i) lo = i;
    else return a[k];
  }
  return a[k];
}

double fe_seriesPercentile(const double *x, long n, double p, double *scratch) {
  long m = 0;
  for (long i = 0; i < n; i++) if (!isnan(x[i])) scratch[m++] = x[i];
  if (!m || !(p >= 0 && p <= 100)) return NAN;
  double r = p / 100 * (double)(m - 1);
  long k = (long)floor(r);
  double lo = select_kth(scratch, m, k);
  if (k + 1 >= m || r == (double)k) return lo;
  double hi = scratch[k + 1];   // after selection, the smallest of the upper part is the next one
  for (long i = k + 2; i < m; i++) hi = scratch[i] < hi ? scratch[i] : hi;
  return lo + (r - (double)k) * (hi - lo);
}

long fe_seriesLower(const double *x, long n, double v) {
  long lo = 0, hi = n;
  while (lo < hi) {
    long mid = lo + (hi - lo) / 2;
    if (x[mid] < v) lo = mid + 1; else hi = mid;
  }
  return lo;
}

int fe_seriesMonotone(const double *x, long n) {
  for (long i = 1; i < n; i++) if (!(x[i] >= x[i - 1])) return 0;
  return 1;
}
