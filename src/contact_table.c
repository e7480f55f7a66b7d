/* Contact tables (see contact_table.h): a line reader with line-numbered errors, checks of every
   value (several zones a wheel, semi-axes turned into their Hertz problem), the interpolated lookup
   (binary search, linear between rows), and the sampling of ferro's own zone tables for a writer. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "contact_table.h"
#include "contact_hertz.h"
#include "error.h"

const char *const fe_contact_table_quantities[FE_CQ_NQ] = {
  "r", "delta", "yc", "kw", "kr", "u", "s", "gap", "a", "b", "N", "c11", "c22", "c23", "c33",
  "depth", "share", "depth2", "share2", "weight"
};

const char *fe_contactTableColumnName(int k, char *buf, size_t len) {
  static const char *const global[FE_CT_NGLOBAL] = { "y", "z", "phi" };
  if (k < FE_CT_NGLOBAL) { snprintf(buf, len, "%s", global[k]); return buf; }
  int zq = k - FE_CT_NGLOBAL, zone = zq / (2 * FE_CQ_NQ), side = (zq / FE_CQ_NQ) % 2, q = zq % FE_CQ_NQ;
  if (zone) snprintf(buf, len, "%s_%s%d", fe_contact_table_quantities[q], side ? "R" : "L", zone + 1);
  else snprintf(buf, len, "%s_%s", fe_contact_table_quantities[q], side ? "R" : "L");
  return buf;
}

#define MAXFIELD FE_CT_NCOL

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

/* the zone columns a wheel's zone needs once any of its columns is given: FE_ERROR naming the missing one */
static int check_zone_columns(const unsigned char *seen, int zone, int side, const char *name, int line,
                              char *err, size_t errlen) {
  char buf[32];
  const unsigned char *s = seen + FE_CT_COL(zone, side, 0);
  int semi = s[FE_CQ_A] || s[FE_CQ_B] || s[FE_CQ_N], creep = 0;
  int need[FE_CQ_NQ] = { [FE_CQ_R] = 1, [FE_CQ_DELTA] = 1, [FE_CQ_YC] = 1, [FE_CQ_KW] = !semi, [FE_CQ_KR] = !semi,
                         [FE_CQ_GAP] = zone > 0, [FE_CQ_A] = semi, [FE_CQ_B] = semi, [FE_CQ_N] = semi };
  for (int q = FE_CQ_C11; q <= FE_CQ_C33; q++) creep |= s[q];
  for (int q = FE_CQ_C11; q <= FE_CQ_C33; q++) need[q] = creep;
  int saddle = s[FE_CQ_DEPTH] || s[FE_CQ_SHARE] || s[FE_CQ_DEPTH2] || s[FE_CQ_SHARE2] || s[FE_CQ_WEIGHT];
  for (int q = FE_CQ_DEPTH; q <= FE_CQ_WEIGHT; q++) need[q] = saddle;
  for (int q = 0; q < FE_CQ_NQ; q++)
    if (need[q] && !s[q])
      return fe_fail(FE_ERROR, err, errlen, "%s:%d: the header has no column '%s'%s", name, line,
                     fe_contactTableColumnName(FE_CT_COL(zone, side, q), buf, sizeof(buf)),
                     q == FE_CQ_GAP ? " (a second or further zone needs its gap)" :
                     q >= FE_CQ_A && q <= FE_CQ_N ? " (semi-axes need a, b and the load N)" :
                     q >= FE_CQ_DEPTH ? " (saddles come as depth, share, depth2, share2, weight)" :
                     q >= FE_CQ_C11 ? " (creep coefficients come as c11, c22, c23, c33)" : "");
  return FE_OK;
}

static int zone_given(const unsigned char *seen, int zone, int side) {
  for (int q = 0; q < FE_CQ_NQ; q++) if (seen[FE_CT_COL(zone, side, q)]) return 1;
  return 0;
}

/* the column of each header field (-1 none); FE_ERROR naming an unknown, repeated or missing one */
static int read_header(char **field, int nf, int *colof, feContactTable *t, const char *name, int line,
                       char *err, size_t errlen) {
  unsigned char seen[FE_CT_NCOL] = { 0 };
  char buf[32];
  for (int i = 0; i < nf; i++) {
    colof[i] = -1;
    for (int k = 0; k < FE_CT_NCOL && colof[i] < 0; k++)
      if (!strcmp(field[i], fe_contactTableColumnName(k, buf, sizeof(buf)))) colof[i] = k;
    if (colof[i] < 0)
      return fe_fail(FE_ERROR, err, errlen, "%s:%d: unknown column '%s' (expected y, z, phi, and per wheel (_L, _R) r, "
                     "delta, yc, kw, kr, optionally u, s, gap, a, b, N, c11, c22, c23, c33; a further zone's "
                     "with its number, r_L2 ... up to %d)", name, line, field[i], FE_CT_MAXZONE);
    if (seen[colof[i]]++) return fe_fail(FE_ERROR, err, errlen, "%s:%d: column '%s' given twice", name, line, field[i]);
  }
  for (int k = 0; k < FE_CT_NGLOBAL; k++)
    if (!seen[k]) return fe_fail(FE_ERROR, err, errlen, "%s:%d: the header has no column '%s'", name, line,
                                 fe_contactTableColumnName(k, buf, sizeof(buf)));
  for (int side = 0; side < 2; side++) {
    t->nzone[side] = 0;
    for (int zone = 0; zone < FE_CT_MAXZONE; zone++) {
      if (zone > 0 && !zone_given(seen, zone, side)) continue;
      if (zone > t->nzone[side])
        return fe_fail(FE_ERROR, err, errlen, "%s:%d: zone %d of the %s wheel given without zone %d", name, line,
                       zone + 1, side ? "right" : "left", zone);
      if (check_zone_columns(seen, zone, side, name, line, err, errlen) != FE_OK) return FE_ERROR;
      const unsigned char *s = seen + FE_CT_COL(zone, side, 0);
      t->semi_axes[zone][side] = s[FE_CQ_A];
      t->creep[zone][side] = s[FE_CQ_C11];
      t->nzone[side] = zone + 1;
    }
  }
  memcpy(t->has, seen, sizeof(seen));
  return FE_OK;
}

/* a value out of its range: the message names line and column */
static int check_value(int k, double v, double prev_y, int row, const char *name, int line, char *err, size_t errlen) {
  char col[32];
  fe_contactTableColumnName(k, col, sizeof(col));
  if (k == FE_CT_Y && row > 0 && !(v > prev_y))
    return fe_fail(FE_ERROR, err, errlen, "%s:%d: column 'y' must increase, got %g after %g", name, line, v, prev_y);
  if (k < FE_CT_NGLOBAL) return FE_OK;
  int q = (k - FE_CT_NGLOBAL) % FE_CQ_NQ, side = ((k - FE_CT_NGLOBAL) / FE_CQ_NQ) % 2;
  if (q == FE_CQ_R && !(v > 0))
    return fe_fail(FE_ERROR, err, errlen, "%s:%d: column '%s' must be a rolling radius > 0 [m], got %g", name, line, col, v);
  if (q == FE_CQ_DELTA && !(fabs(v) < 1.5))
    return fe_fail(FE_ERROR, err, errlen, "%s:%d: column '%s' must be a contact angle within +-1.5 rad, got %g",
                   name, line, col, v);
  if (q == FE_CQ_YC && !(side ? v < 0 : v > 0))
    return fe_fail(FE_ERROR, err, errlen, "%s:%d: column '%s' must be %s [m] (+ left of the wheelset centre), got %g",
                   name, line, col, side ? "< 0" : "> 0", v);
  if ((q == FE_CQ_A || q == FE_CQ_B) && !(v > 0))
    return fe_fail(FE_ERROR, err, errlen, "%s:%d: column '%s' must be a semi-axis > 0 [m], got %g", name, line, col, v);
  if (q == FE_CQ_N && !(v > 0))
    return fe_fail(FE_ERROR, err, errlen, "%s:%d: column '%s' must be a normal load > 0 [N], got %g", name, line, col, v);
  if ((q == FE_CQ_SHARE || q == FE_CQ_SHARE2 || q == FE_CQ_WEIGHT) && !(v >= 0 && v <= 1))
    return fe_fail(FE_ERROR, err, errlen, "%s:%d: column '%s' must be a share within [0, 1], got %g", name, line, col, v);
  if ((q == FE_CQ_DEPTH || q == FE_CQ_DEPTH2) && !(v >= 0))
    return fe_fail(FE_ERROR, err, errlen, "%s:%d: column '%s' must be a depth >= 0 [m], got %g", name, line, col, v);
  if ((q == FE_CQ_C11 || q == FE_CQ_C22 || q == FE_CQ_C33) && !(v > 0))
    return fe_fail(FE_ERROR, err, errlen, "%s:%d: column '%s' must be a creep coefficient > 0, got %g", name, line, col, v);
  return FE_OK;
}

static int parse_rows(const char *text, const char *name, feContactTable *t, char *err, size_t errlen) {
  char buf[16384], *field[MAXFIELD], col[32];
  int colof[MAXFIELD], nf = 0, line = 0, too_long, header = 0, row = 0;
  double prev_y = 0, y = 0;
  const char *p = text;
  while (next_line(&p, buf, sizeof(buf), &line, &too_long)) {
    if (too_long) return fe_fail(FE_ERROR, err, errlen, "%s:%d: line longer than %d bytes", name, line, (int)sizeof(buf) - 1);
    if (blank(buf)) continue;
    int n = split(buf, field);
    if (n < 0) return fe_fail(FE_ERROR, err, errlen, "%s:%d: more than %d fields", name, line, MAXFIELD);
    if (!header) {
      if (read_header(field, n, colof, t, name, line, err, errlen) != FE_OK) return FE_ERROR;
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
                       fe_contactTableColumnName(colof[i], col, sizeof(col)), field[i]);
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

/* E* A and E* B of the Hertz problem whose ellipse at load N has semi-axes a (rolling) and b:
   the axis ratio gives the curvature ratio, c = sqrt(a b) = (E(k)/sqrt(g))^(1/3) (3N / (2 pi E* (A+B)))^(1/3)
   their sum (Johnson, Contact Mechanics, 1985, section 4.2) */
static void hertz_from_semi_axes(double a, double b, double N, double *EA, double *EB) {
  double g = fmin(a, b) / fmax(a, b), E, c3 = pow(a * b, 1.5);
  fe_ellipKebd(g, NULL, &E, NULL, NULL);
  double sum = E / sqrt(g) * 3 * N / (2 * M_PI * c3), ratio = fe_hertzRatio(g);   // min(A,B)/max(A,B)
  double lo = sum * ratio / (1 + ratio), hi = sum / (1 + ratio);
  *EA = a >= b ? lo : hi;     // the longer axis lies along the smaller curvature
  *EB = a >= b ? hi : lo;
}

int fe_contactTableParse(const char *text, const char *name, feContactTable *t, char *err, size_t errlen) {
  memset(t, 0, sizeof(*t));
  if (parse_rows(text, name, t, err, errlen) != FE_OK) return FE_ERROR;   // counts and checks
  int n = t->n, ncol = 1;   // column 0 of the buffer: zeros, for every column absent
  for (int k = 0; k < FE_CT_NCOL; k++) ncol += t->has[k];
  for (int z = 0; z < FE_CT_MAXZONE; z++) ncol += 2 * (t->semi_axes[z][0] + t->semi_axes[z][1]);
  t->buffer = calloc((size_t)n * (size_t)ncol, sizeof(double));
  if (!t->buffer) return fe_fail(FE_ERROR, err, errlen, "%s: out of memory", name);
  double *next = t->buffer + n;
  for (int k = 0; k < FE_CT_NCOL; k++) {
    t->col[k] = t->has[k] ? next : t->buffer;
    if (t->has[k]) next += n;
  }
  if (parse_rows(text, name, t, err, errlen) != FE_OK) { fe_contactTableFree(t); return FE_ERROR; }
  for (int z = 0; z < FE_CT_MAXZONE; z++)
    for (int side = 0; side < 2; side++) {
      if (!t->semi_axes[z][side]) continue;
      double **c = t->col + FE_CT_COL(z, side, 0);
      c[FE_CQ_KW] = next;               // E* A and E* B in place of the curvatures
      c[FE_CQ_KR] = next + n;
      next += 2 * n;
      for (int i = 0; i < n; i++) hertz_from_semi_axes(c[FE_CQ_A][i], c[FE_CQ_B][i], c[FE_CQ_N][i], &c[FE_CQ_KW][i], &c[FE_CQ_KR][i]);
    }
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

int fe_contactTableCovers(const feContactTable *t, double y) {
  return y >= t->col[FE_CT_Y][0] && y <= t->col[FE_CT_Y][t->n - 1];
}

/* the rows around y and the weight of the upper one (the end rows held beyond the table) */
static void locate(const feContactTable *t, double y, int *lo_, int *hi_, double *w_) {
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
  *lo_ = lo, *hi_ = hi, *w_ = w;
}

static double at(const feContactTable *t, int k, int lo, int hi, double w) {
  return t->col[k][lo] + w * (t->col[k][hi] - t->col[k][lo]);
}

int fe_contactTableZones(const feContactTable *t, int side, double y, double z, double phi, feTableZone *zone) {
  int lo, hi;
  double w;
  // a wheelset rolled off its tabulated roll puts its wheel where the table's wheelset at Y stands
  // when Y + r phi_t(Y) = y + r phi (r the height of the axle above the contact): the row looked up
  locate(t, y, &lo, &hi, &w);
  double r1 = at(t, FE_CT_COL(0, side, FE_CQ_R), lo, hi, w), ys = y;
  for (int it = 0; it < 2; it++) {
    ys = y + r1 * (phi - at(t, FE_CT_PHI, lo, hi, w));
    locate(t, ys, &lo, &hi, &w);
  }
#define AT(k) at(t, k, lo, hi, w)
  double dz = AT(FE_CT_Z) - z, dphi = AT(FE_CT_PHI) - phi;
  for (int i = 0; i < t->nzone[side]; i++) {
    int k0 = FE_CT_COL(i, side, 0);
    feTableZone *o = &zone[i];
    o->yc = AT(k0 + FE_CQ_YC);
    double pen = dz + o->yc * dphi - AT(k0 + FE_CQ_GAP);
    o->zone = (feZone){ .pen = pen, .gap = -pen, .u_rail = AT(k0 + FE_CQ_U), .s_wheel = AT(k0 + FE_CQ_S),
                        .delta = AT(k0 + FE_CQ_DELTA), .r = AT(k0 + FE_CQ_R), .k_wheel = AT(k0 + FE_CQ_KW),
                        .k_rail = AT(k0 + FE_CQ_KR), .share = 1, .share2 = 1, .weight = 1 };
    if (t->has[k0 + FE_CQ_SHARE]) {      // beyond a saddle the zone takes its share, as in the zone tables
      o->zone.depth = AT(k0 + FE_CQ_DEPTH);
      o->zone.share = AT(k0 + FE_CQ_SHARE);
      o->zone.depth2 = AT(k0 + FE_CQ_DEPTH2);
      o->zone.share2 = AT(k0 + FE_CQ_SHARE2);
      o->zone.weight = AT(k0 + FE_CQ_WEIGHT);
      if (pen > 0) o->zone.pen = fe_zoneIndentation(&o->zone);
    }
    o->EA = o->EB = 0;
    if (t->semi_axes[i][side]) {
      o->EA = o->zone.k_wheel;
      o->EB = o->zone.k_rail;
      o->zone.k_wheel = o->zone.k_rail = 0;
    }
    o->c[0] = 0;
    if (t->creep[i][side])
      for (int q = 0; q < 4; q++) o->c[q] = AT(k0 + FE_CQ_C11 + q);
  }
#undef AT
  return t->nzone[side];
}

int fe_contactTableZone(const feContactTable *t, int side, double y, double z, double phi, double *yc,
                        feZone *zone) {
  feTableZone all[FE_CT_MAXZONE];
  fe_contactTableZones(t, side, y, z, phi, all);
  *yc = all[0].yc;
  *zone = all[0].zone;
  return zone->pen > 0;
}

/* zones sorted by their position on the rail */
static void sort_by_rail(feZone *z, int n) {
  for (int i = 1; i < n; i++)
    for (int j = i; j > 0 && z[j].u_rail < z[j - 1].u_rail; j--) { feZone s = z[j]; z[j] = z[j - 1]; z[j - 1] = s; }
}

int fe_contactTableSample(const feWheelRail *g, double y, double *z, double *phi, feTableZone zone[2][FE_CT_MAXZONE],
                          int nzone[2]) {
  feRigid rig;
  if (fe_wheelrailRigidSolve(g, y, &rig) != 0) return FE_ERROR;
  *z = rig.z;
  *phi = rig.phi;
  for (int side = 0; side < 2; side++) {
    double sg = side ? -1 : 1, dy, dz, dphi;
    feZone all[FE_MAXBLEND];
    fe_wheelrailPose(g, side, y, rig.z, rig.phi, &dy, &dz, &dphi);
    int n = fe_wheelrailZonesAll(g, side, dy, dphi, all);
    while (n > FE_CT_MAXZONE) {          // the highest gaps dropped
      int worst = 0;
      for (int i = 1; i < n; i++) if (all[i].gap > all[worst].gap) worst = i;
      all[worst] = all[--n];
    }
    sort_by_rail(all, n);
    for (int i = 0; i < n; i++)
      zone[side][i] = (feTableZone){ .zone = all[i], .yc = sg * (g->y_tape[side] + all[i].s_wheel) };
    for (int i = 0; i < n; i++) zone[side][i].zone.gap = all[i].gap + dz;   // against the wheelset's position
    nzone[side] = n;
  }
  return FE_OK;
}
