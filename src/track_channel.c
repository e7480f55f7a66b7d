/* Piecewise track channel (track_channel.h): lookup with a cursor hint, evaluation, and exact
   integrals of a piece re-expanded about the start of each sub-interval, so that local integrals
   never subtract large accumulated values. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "track_channel.h"

/* sin(x)/x, (1 - cos x)/x^2, (x - sin x)/x^3, accurate near 0 */
static double sinc1(double x) {
  return fabs(x) < 1e-4 ? 1 - x * x / 6 : sin(x) / x;
}

static double cosc2(double x) {
  if (x == 0) return 0.5;
  double h = sin(0.5 * x) / (0.5 * x);
  return 0.5 * h * h;
}

static double sinc3(double x) {
  double x2 = x * x;
  if (fabs(x) < 0.5)
    return 1.0 / 6 - x2 * (1.0 / 120 - x2 * (1.0 / 5040 - x2 * (1.0 / 362880
           - x2 * (1.0 / 39916800 - x2 / 6227020800.0))));
  return (x - sin(x)) / (x2 * x);
}

/* integrals over [t0, t0 + h] of a piece (h of either sign, oriented):
   m0 = int v dt, m1 = int (t0 + h - t) v dt */
static void piece_int(const double *c, double t0, double h, double *m0, double *m1) {
  double d0 = c[0] + t0 * (c[1] + t0 * (c[2] + t0 * c[3]));
  double d1 = c[1] + t0 * (2 * c[2] + 3 * c[3] * t0);
  double d2 = c[2] + 3 * c[3] * t0, d3 = c[3];
  double i0 = h * (d0 + h * (d1 / 2 + h * (d2 / 3 + h * d3 / 4)));
  double i1 = h * h * (d0 / 2 + h * (d1 / 6 + h * (d2 / 12 + h * d3 / 20)));
  if (c[FE_CH_A] != 0 || c[FE_CH_B] != 0) {
    double w = c[FE_CH_W], cw = cos(w * t0), sw = sin(w * t0), x = w * h;
    double A = c[FE_CH_A] * cw + c[FE_CH_B] * sw, B = -c[FE_CH_A] * sw + c[FE_CH_B] * cw;
    double f2 = cosc2(x);
    i0 += h * (A * sinc1(x) + B * x * f2);
    i1 += h * h * (A * f2 + B * x * sinc3(x));
  }
  *m0 = i0;
  *m1 = i1;
}

static const double *piece(const feTrackChannel *ch, int i) {
  return ch->coef + FE_CH_NCOEF * i;
}

static int grow(feTrackChannel *ch) {
  int cap = ch->cap ? 2 * ch->cap : 16;
  double *brk = realloc(ch->brk, (size_t)(cap + 1) * sizeof *brk);
  if (brk) ch->brk = brk;
  double *org = realloc(ch->org, (size_t)cap * sizeof *org);
  if (org) ch->org = org;
  double *coef = realloc(ch->coef, (size_t)cap * FE_CH_NCOEF * sizeof *coef);
  if (coef) ch->coef = coef;
  if (!brk || !org || !coef) return -1;
  ch->cap = cap;
  return 0;
}

/* appends a raw piece [s0, s1) with origin org (the extensions are pieces too) */
static int append(feTrackChannel *ch, double s0, double s1, double org, const double *coef) {
  if (ch->n + 1 > ch->cap && grow(ch)) return -1;
  if (ch->n == 0) ch->brk[0] = s0;
  ch->brk[ch->n + 1] = s1;
  ch->org[ch->n] = org;
  memcpy(ch->coef + FE_CH_NCOEF * ch->n, coef, FE_CH_NCOEF * sizeof *coef);
  ch->n++;
  return 0;
}

int fe_chanPush(feTrackChannel *ch, double s0, double s1, const double coef[FE_CH_NCOEF]) {
  if (ch->n == 0) {  // placeholder for the extension before s0, filled by fe_chanFinish
    static const double zero[FE_CH_NCOEF];
    if (append(ch, -HUGE_VAL, s0, s0, zero)) return -1;
  }
  return append(ch, s0, s1, s0, coef);
}

static double constant_at(const feTrackChannel *ch, int i, double s) {
  double v[3];
  fe_chanEval(ch, i, s, v);
  return v[0];
}

/* primitives at each origin, accumulated from the first finite break */
static void primitives(feTrackChannel *ch) {
  ch->p1[0] = ch->p2[0] = 0;
  if (ch->n > 1) ch->p1[1] = ch->p2[1] = 0;
  for (int i = 1; i + 1 < ch->n; i++) {
    double h = ch->brk[i + 1] - ch->org[i], q0, q1;
    piece_int(piece(ch, i), 0, h, &q0, &q1);
    ch->p1[i + 1] = ch->p1[i] + q0;
    ch->p2[i + 1] = ch->p2[i] + ch->p1[i] * h + q1;
  }
}

int fe_chanFinish(feTrackChannel *ch) {
  double c[FE_CH_NCOEF] = { 0 };
  if (ch->n == 0) {  // empty channel: zero everywhere
    if (append(ch, -HUGE_VAL, HUGE_VAL, 0, c)) return -1;
  } else {
    int last = ch->n - 1;
    double end = ch->brk[ch->n];
    c[0] = constant_at(ch, last, end);
    if (append(ch, end, HUGE_VAL, end, c)) return -1;
    double *c0 = ch->coef;  // the extension before the first piece
    memset(c0, 0, FE_CH_NCOEF * sizeof *c0);
    c0[0] = constant_at(ch, 1, ch->brk[1]);
  }
  ch->p1 = malloc((size_t)ch->n * sizeof *ch->p1);
  ch->p2 = malloc((size_t)ch->n * sizeof *ch->p2);
  if (!ch->p1 || !ch->p2) return -1;
  primitives(ch);
  return 0;
}

void fe_chanFree(feTrackChannel *ch) {
  free(ch->brk); free(ch->org); free(ch->coef); free(ch->p1); free(ch->p2);
  memset(ch, 0, sizeof *ch);
}

double fe_chanStart(const feTrackChannel *ch) {
  return ch->n > 1 ? ch->brk[1] : 0;
}

int fe_chanFind(const feTrackChannel *ch, double s, int *hint) {
  const double *b = ch->brk;
  int i = hint ? *hint : 0;
  if (i < 0 || i >= ch->n) i = 0;
  if (s >= b[i] && s < b[i + 1]) {
    // the hint holds
  } else if (s >= b[i + 1] && i + 1 < ch->n && s < b[i + 2]) {
    i++;
  } else if (i > 0 && s >= b[i - 1] && s < b[i]) {
    i--;
  } else {  // b[lo] <= s < b[hi]; NaN ends in piece 0
    int lo = 0, hi = ch->n;
    while (hi - lo > 1) {
      int mid = (lo + hi) / 2;
      if (b[mid] <= s) lo = mid; else hi = mid;
    }
    i = lo;
  }
  if (hint) *hint = i;
  return i;
}

void fe_chanEval(const feTrackChannel *ch, int i, double s, double v[3]) {
  const double *c = piece(ch, i);
  double t = s - ch->org[i];
  v[0] = c[0] + t * (c[1] + t * (c[2] + t * c[3]));
  v[1] = c[1] + t * (2 * c[2] + 3 * c[3] * t);
  v[2] = 2 * c[2] + 6 * c[3] * t;
  if (c[FE_CH_A] != 0 || c[FE_CH_B] != 0) {
    double w = c[FE_CH_W], cw = cos(w * t), sw = sin(w * t);
    double hv = c[FE_CH_A] * cw + c[FE_CH_B] * sw;
    v[0] += hv;
    v[1] += w * (-c[FE_CH_A] * sw + c[FE_CH_B] * cw);
    v[2] -= w * w * hv;
  }
}

void fe_chanMoments(const feTrackChannel *ch, double s, double r, int *hint, double *m0, double *m1) {
  double p = s - r, lo = r > 0 ? p : s, hi = r > 0 ? s : p;
  int i = fe_chanFind(ch, lo, hint);
  if (hi <= ch->brk[i + 1]) {  // one piece: the length is r itself
    piece_int(piece(ch, i), p - ch->org[i], r, m0, m1);
    return;
  }
  double a0 = 0, a1 = 0, x = lo;
  for (; i < ch->n; i++) {
    double xe = fmin(hi, ch->brk[i + 1]), q0, q1;
    if (r > 0) {  // oriented upwards, towards s = hi
      piece_int(piece(ch, i), x - ch->org[i], xe - x, &q0, &q1);
      a1 += q1 + (s - xe) * q0;
    } else {      // oriented downwards, towards s = lo
      piece_int(piece(ch, i), xe - ch->org[i], x - xe, &q0, &q1);
      a1 += q1 + (s - x) * q0;
    }
    a0 += q0;
    if (xe >= hi) break;
    x = xe;
  }
  if (hint) *hint = i < ch->n ? i : ch->n - 1;
  *m0 = a0;
  *m1 = a1;
}

void fe_chanPrim(const feTrackChannel *ch, double s, int *hint, double *P1, double *P2) {
  int i = fe_chanFind(ch, s, hint);
  double t = s - ch->org[i], q0, q1;
  piece_int(piece(ch, i), 0, t, &q0, &q1);
  *P1 = ch->p1[i] + q0;
  *P2 = ch->p2[i] + ch->p1[i] * t + q1;
}
