/* Contact tables (see contact_table.h): a line reader with line-numbered errors, checks of every
   value, and the interpolated lookup (binary search, linear between rows). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "contact_table.h"
#include "error.h"

const char *const fe_contact_table_columns[FE_CT_NCOL] = {
  "y", "z", "phi", "r_L", "r_R", "delta_L", "delta_R", "yc_L", "yc_R", "kw_L", "kr_L", "kw_R", "kr_R",
  "u_L", "u_R", "s_L", "s_R"
};

#define MAXFIELD 64

/* splits a line at commas and blanks into at most MAXFIELD fields (the line is changed); -1: too many */
static int split(char *line, char **field) {
  int n = 0;
  for (char *p = strtok(line, ", \t\r\n"); p; p = strtok(NULL, ", \t\r\n")) {
    if (n == MAXFIELD) return -1;
    field[n++] = p;
  }
  return n;
}

/* the next line of text (copied into buf, comment cut): 0 at the end */
static int next_line(const char **text, char *buf, size_t len, int *lineno, int *too_long) {
  if (!**text) return 0;
  const char *end = strchr(*text, '\n');
  size_t full = end ? (size_t)(end - *text) : strlen(*text), n = full < len ? full : len - 1;
  *too_long = full >= len;
  memcpy(buf, *text, n);
  buf[n] = 0;
  char *hash = strchr(buf, '#');
  if (hash) *hash = 0;
  *text += full + (end ? 1 : 0);
  (*lineno)++;
  return 1;
}

static int blank(const char *s) {
  for (; *s; s++) if (*s != ' ' && *s != '\t' && *s != '\r' && *s != ',') return 0;
  return 1;
}

/* the column of each header field (-1 none); FE_ERROR naming an unknown, repeated or missing one */
static int read_header(char **field, int nf, int *colof, const char *name, int line, char *err, size_t errlen) {
  int seen[FE_CT_NCOL] = { 0 };
  for (int i = 0; i < nf; i++) {
    colof[i] = -1;
    for (int k = 0; k < FE_CT_NCOL; k++) if (!strcmp(field[i], fe_contact_table_columns[k])) colof[i] = k;
    if (colof[i] < 0)
      return fe_fail(FE_ERROR, err, errlen, "%s:%d: unknown column '%s' (expected y, z, phi, r_L, r_R, delta_L, "
                     "delta_R, yc_L, yc_R, kw_L, kr_L, kw_R, kr_R, and optionally u_L, u_R, s_L, s_R)", name, line, field[i]);
    if (seen[colof[i]]++) return fe_fail(FE_ERROR, err, errlen, "%s:%d: column '%s' given twice", name, line, field[i]);
  }
  for (int k = 0; k < FE_CT_NREQUIRED; k++)
    if (!seen[k]) return fe_fail(FE_ERROR, err, errlen, "%s:%d: the header has no column '%s'", name, line,
                                 fe_contact_table_columns[k]);
  return FE_OK;
}

/* a value out of its range: the message names line and column */
static int check_value(int k, double v, double prev_y, int row, const char *name, int line, char *err, size_t errlen) {
  const char *col = fe_contact_table_columns[k];
  if (k == FE_CT_Y && row > 0 && !(v > prev_y))
    return fe_fail(FE_ERROR, err, errlen, "%s:%d: column 'y' must increase, got %g after %g", name, line, v, prev_y);
  if ((k == FE_CT_R_L || k == FE_CT_R_R) && !(v > 0))
    return fe_fail(FE_ERROR, err, errlen, "%s:%d: column '%s' must be a rolling radius > 0 [m], got %g", name, line, col, v);
  if ((k == FE_CT_DELTA_L || k == FE_CT_DELTA_R) && !(fabs(v) < 1.5))
    return fe_fail(FE_ERROR, err, errlen, "%s:%d: column '%s' must be a contact angle within +-1.5 rad, got %g",
                   name, line, col, v);
  if ((k == FE_CT_YC_L && !(v > 0)) || (k == FE_CT_YC_R && !(v < 0)))
    return fe_fail(FE_ERROR, err, errlen, "%s:%d: column '%s' must be %s [m] (+ left of the wheelset centre), got %g",
                   name, line, col, k == FE_CT_YC_L ? "> 0" : "< 0", v);
  return FE_OK;
}

static int parse_rows(const char *text, const char *name, feContactTable *t, char *err, size_t errlen) {
  char buf[4096], *field[MAXFIELD];
  int colof[MAXFIELD], nf = 0, line = 0, too_long, header = 0, row = 0;
  double prev_y = 0, y = 0;
  const char *p = text;
  while (next_line(&p, buf, sizeof(buf), &line, &too_long)) {
    if (too_long) return fe_fail(FE_ERROR, err, errlen, "%s:%d: line longer than %d bytes", name, line, (int)sizeof(buf) - 1);
    if (blank(buf)) continue;
    int n = split(buf, field);
    if (n < 0) return fe_fail(FE_ERROR, err, errlen, "%s:%d: more than %d fields", name, line, MAXFIELD);
    if (!header) {
      if (read_header(field, n, colof, name, line, err, errlen) != FE_OK) return FE_ERROR;
      nf = n;
      header = 1;
      continue;
    }
    if (n != nf) return fe_fail(FE_ERROR, err, errlen, "%s:%d: %d fields, the header names %d", name, line, n, nf);
    for (int i = 0; i < n; i++) {
      char *end;
      errno = 0;
      double v = strtod(field[i], &end);
      if (*end || end == field[i] || !isfinite(v) || errno == ERANGE)
        return fe_fail(FE_ERROR, err, errlen, "%s:%d: column '%s': '%s' is not a finite number", name, line,
                       fe_contact_table_columns[colof[i]], field[i]);
      if (check_value(colof[i], v, prev_y, row, name, line, err, errlen) != FE_OK) return FE_ERROR;
      if (colof[i] == FE_CT_Y) y = v;
      if (t->buffer) t->col[colof[i]][row] = v;
    }
    prev_y = y;
    row++;
  }
  if (!header) return fe_fail(FE_ERROR, err, errlen, "%s: no header line (column names)", name);
  if (row < 2) return fe_fail(FE_ERROR, err, errlen, "%s: %d rows, at least 2 needed", name, row);
  t->n = row;
  return FE_OK;
}

int fe_contactTableParse(const char *text, const char *name, feContactTable *t, char *err, size_t errlen) {
  memset(t, 0, sizeof(*t));
  if (parse_rows(text, name, t, err, errlen) != FE_OK) return FE_ERROR;   // counts and checks
  int n = t->n;
  t->buffer = calloc((size_t)n * FE_CT_NCOL, sizeof(double));
  if (!t->buffer) return fe_fail(FE_ERROR, err, errlen, "%s: out of memory", name);
  for (int k = 0; k < FE_CT_NCOL; k++) t->col[k] = t->buffer + (size_t)k * (size_t)n;
  if (parse_rows(text, name, t, err, errlen) != FE_OK) { fe_contactTableFree(t); return FE_ERROR; }
  return FE_OK;
}

int fe_contactTableRead(const char *path, feContactTable *t, char *err, size_t errlen) {
  FILE *f = fopen(path, "rb");
  if (!f) return fe_fail(FE_ERROR, err, errlen, "cannot open contact table '%s': %s", path, strerror(errno));
  char *text = NULL;
  size_t len = 0, cap = 0;
  for (;;) {
    if (len + 4096 + 1 > cap) {
      cap = cap ? 2 * cap : 65536;
      if (cap > ((size_t)64 << 20)) { free(text); fclose(f); return fe_fail(FE_ERROR, err, errlen, "contact table '%s' is larger than 64 MB", path); }
      char *grown = realloc(text, cap);
      if (!grown) { free(text); fclose(f); return fe_fail(FE_ERROR, err, errlen, "contact table '%s': out of memory", path); }
      text = grown;
    }
    size_t got = fread(text + len, 1, 4096, f);
    len += got;
    if (got < 4096) break;
  }
  int bad = ferror(f);
  fclose(f);
  if (bad) { free(text); return fe_fail(FE_ERROR, err, errlen, "reading contact table '%s' failed", path); }
  text[len] = 0;
  if (memchr(text, 0, len)) { free(text); return fe_fail(FE_ERROR, err, errlen, "contact table '%s' is not text", path); }
  int status = fe_contactTableParse(text, path, t, err, errlen);
  free(text);
  return status;
}

void fe_contactTableFree(feContactTable *t) {
  free(t->buffer);
  memset(t, 0, sizeof(*t));
}

int fe_contactTableZone(const feContactTable *t, int side, double y, double z, double phi, double *yc,
                        feZone *zone) {
  const double *Y = t->col[FE_CT_Y];
  int lo = 0, hi = t->n - 1;
  double w = 0;
  if (y <= Y[0]) hi = 1, w = 0;
  else if (y >= Y[hi]) lo = hi - 1, w = 1;
  else {
    while (hi - lo > 1) {
      int mid = (lo + hi) / 2;
      if (Y[mid] <= y) lo = mid; else hi = mid;
    }
    w = (y - Y[lo]) / (Y[hi] - Y[lo]);
  }
#define AT(k) (t->col[k][lo] + w * (t->col[k][hi] - t->col[k][lo]))
  int r = side ? 1 : 0;
  *yc = AT(FE_CT_YC_L + r);
  double pen = (AT(FE_CT_Z) - z) + *yc * (AT(FE_CT_PHI) - phi);
  *zone = (feZone){ .pen = pen, .gap = -pen, .u_rail = AT(FE_CT_U_L + r), .s_wheel = AT(FE_CT_S_L + r),
                    .delta = AT(FE_CT_DELTA_L + r), .r = AT(FE_CT_R_L + r), .k_wheel = AT(FE_CT_KW_L + 2 * r),
                    .k_rail = AT(FE_CT_KR_L + 2 * r), .share = 1, .share2 = 1, .weight = 1 };
#undef AT
  return pen > 0;
}
