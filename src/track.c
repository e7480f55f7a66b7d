/* The design track (track.h): building its four channels from segments or tables, with the input
   checks; evaluation at s; the local geometric terms of a connection; plane position for plots. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"
#include "quadrature.h"
#include "track.h"
#include "error.h"

#define KNOT_STEP 5.0     // longest knot interval of the plane position [m]
#define MAX_KNOTS 2e6     // most knots of a track: 10 000 km, beyond any line run in one simulation

static const char *const seg_names[] = { "straight", "transition", "curve" };

#define fail(...) fe_fail(FE_ERROR, __VA_ARGS__)

/* coefficients of v0 -> v1 over [0, L] in the given shape (constant when v0 == v1) */
static void shape_coef(int shape, double L, double v0, double v1, double c[FE_CH_NCOEF]) {
  double dv = v1 - v0;
  memset(c, 0, FE_CH_NCOEF * sizeof *c);
  c[0] = v0;
  if (dv == 0) return;
  switch (shape) {
  case FE_SHAPE_BLOSS:  // v0 + dv (3 xi^2 - 2 xi^3)
    c[2] = 3 * dv / (L * L);
    c[3] = -2 * dv / (L * L * L);
    break;
  case FE_SHAPE_COSINE:  // v0 + dv (1 - cos(pi xi)) / 2
    c[0] = v0 + dv / 2;
    c[FE_CH_A] = -dv / 2;
    c[FE_CH_W] = M_PI / L;
    break;
  default:  // clothoid: linear
    c[1] = dv / L;
  }
}

static int push_shape(feTrackChannel *ch, double s, double L, int shape, double v0, double v1) {
  double c[FE_CH_NCOEF];
  shape_coef(shape, L, v0, v1, c);
  return fe_chanPush(ch, s, s + L, c);
}

static int const_channel(feTrackChannel *ch, double s0, double s1, double v) {
  double c[FE_CH_NCOEF] = { v };
  return fe_chanPush(ch, s0, s1, c);
}

static int oom(char *err, size_t errlen) {
  return fail(err, errlen, "track: out of memory");
}

typedef struct {          // the builder's state at the end of the last horizontal segment
  double s, kappa, cant;
  double side;            // +1 / -1: the side of the last curve (outer rail = the other side)
  int warned;
} hstate;

/* checks the fields of segment k (1-based); writes the target curvature and signed cant */
static int check_segment(const feSegSpec *g, int k, double b0, hstate *st, double *kappa1,
                         double *cant1, char *err, size_t errlen) {
  char pre[64];
  if (g->kind < FE_SEG_STRAIGHT || g->kind > FE_SEG_CURVE)
    return fail(err, errlen, "segment %d: unknown kind %d", k, g->kind);
  snprintf(pre, sizeof pre, "segment %d (%s)", k, seg_names[g->kind]);
  if (!(g->length > 0) || !isfinite(g->length))
    return fail(err, errlen, "%s: length = %g m must be > 0", pre, g->length);
  double R = g->kind == FE_SEG_STRAIGHT ? 0 : g->radius;
  if ((g->kind == FE_SEG_CURVE || R != 0) && !(fabs(R) >= FE_TRACK_MIN_RADIUS))
    return fail(err, errlen, "%s: radius = %g m: |radius| must be >= %g m%s", pre, R,
                FE_TRACK_MIN_RADIUS, g->kind == FE_SEG_TRANSITION ? " (0 for straight)" : "");
  if (g->kind == FE_SEG_TRANSITION && (g->shape < FE_SHAPE_CLOTHOID || g->shape > FE_SHAPE_COSINE))
    return fail(err, errlen, "%s: unknown shape %d", pre, g->shape);
  if (!(fabs(g->cant) < 2 * b0))
    return fail(err, errlen, "%s: cant = %g m must be below the contact distance 2 b0 = %g m", pre,
                g->cant, 2 * b0);
  if (fabs(g->cant) > FE_TRACK_WARN_CANT && !st->warned) {
    (void)fail(err, errlen, "warning: %s: cant = %g m is above %g m", pre, g->cant,
               FE_TRACK_WARN_CANT);
    st->warned = 1;
  }
  if (R != 0) st->side = R > 0 ? 1 : -1;
  else if (st->kappa != 0) st->side = st->kappa > 0 ? 1 : -1;
  *kappa1 = R != 0 ? 1 / R : 0;
  *cant1 = st->side * g->cant;
  return FE_OK;
}

static int build_horizontal(feTrack *t, const feTrackSpec *sp, char *err, size_t errlen) {
  hstate st = { .s = sp->s0, .side = 1 };
  if (sp->nseg < 1 || !sp->seg) return fail(err, errlen, "track: no segments");
  for (int k = 0; k < sp->nseg; k++) {
    const feSegSpec *g = sp->seg + k;
    double k1 = 0, c1 = 0;
    if (check_segment(g, k + 1, t->b0, &st, &k1, &c1, err, errlen)) return FE_ERROR;
    int shape = g->kind == FE_SEG_TRANSITION ? g->shape : FE_SHAPE_CLOTHOID;
    double k0 = g->kind == FE_SEG_TRANSITION ? st.kappa : k1;
    double c0 = g->kind == FE_SEG_TRANSITION ? st.cant : c1;
    if (push_shape(&t->kappa, st.s, g->length, shape, k0, k1) ||
        push_shape(&t->cant, st.s, g->length, shape, c0, c1)) return oom(err, errlen);
    st.s += g->length;
    st.kappa = k1;
    st.cant = c1;
  }
  t->s1 = st.s;
  return FE_OK;
}

static int build_vertical(feTrack *t, const feTrackSpec *sp, char *err, size_t errlen) {
  double s = sp->s0, grade = sp->grade0;
  for (int k = 0; k < sp->nvert; k++) {
    const feVertSpec *v = sp->vert + k;
    double L, kv = 0;
    if (v->kind == FE_VERT_GRADE) {
      L = v->length;
      if (!(L > 0) || !isfinite(L))
        return fail(err, errlen, "vertical element %d (grade): length = %g m must be > 0", k + 1, L);
    } else if (v->kind == FE_VERT_CURVE) {
      double dg = v->grade - grade;
      if (!(v->radius >= FE_TRACK_MIN_RADIUS) || !isfinite(v->radius))
        return fail(err, errlen, "vertical element %d (curve): radius = %g m must be >= 10 m",
                    k + 1, v->radius);
      if (!(fabs(v->grade) < 1) || dg == 0)
        return fail(err, errlen, "vertical element %d (curve): grade = %g must differ from the "
                    "current gradient and be a slope below 1", k + 1, v->grade);
      L = v->radius * fabs(dg);
      kv = dg / L;
      grade = v->grade;
    } else {
      return fail(err, errlen, "vertical element %d: unknown kind %d", k + 1, v->kind);
    }
    if (const_channel(&t->kappav, s, s + L, kv)) return oom(err, errlen);
    s += L;
  }
  if (s < t->s1 && const_channel(&t->kappav, s, t->s1, 0)) return oom(err, errlen);  // level on
  return FE_OK;
}

static int build_gauge(feTrack *t, const feTrackSpec *sp, double gauge, char *err, size_t errlen) {
  double s = sp->s0;
  for (int k = 0; k < sp->ngch; k++) {
    const feGaugeSpec *g = sp->gch + k;
    if (!(g->length > 0) || !isfinite(g->length))
      return fail(err, errlen, "gauge change %d: length = %g m must be > 0", k + 1, g->length);
    if (!(g->gauge > 0.3 && g->gauge < 3))
      return fail(err, errlen, "gauge change %d: gauge = %g m is not a gauge", k + 1, g->gauge);
    if (!isfinite(g->s) || (k > 0 && g->s < s))
      return fail(err, errlen, "gauge change %d: s = %g m overlaps the previous ramp (ends at %g m)",
                  k + 1, g->s, s);
    if (g->s > s && const_channel(&t->gauge, s, g->s, gauge)) return oom(err, errlen);
    if (push_shape(&t->gauge, g->s, g->length, FE_SHAPE_CLOTHOID, gauge, g->gauge))
      return oom(err, errlen);
    gauge = g->gauge;
    s = g->s + g->length;
  }
  if (s < t->s1 && const_channel(&t->gauge, s, t->s1, gauge)) return oom(err, errlen);
  return FE_OK;
}

static double heading(const feTrack *t, double s, int *hint) {
  double P1, P2;
  fe_chanPrim(&t->kappa, s, hint, &P1, &P2);
  return t->psi0 + P1;
}

/* adds the plane displacement from a to b (|b - a| small, kappa smooth between) */
static void plane_step(const feTrack *t, double a, double b, double *X, double *Y) {
  double m = 0.5 * (a + b), h = 0.5 * (b - a), dx = 0, dy = 0;
  int hint = 0;
  for (int j = 0; j < 4; j++)
    for (int sg = -1; sg <= 1; sg += 2) {
      double psi = heading(t, m + sg * h * feu_gl8_x[j], &hint);
      dx += feu_gl8_w[j] * cos(psi);
      dy += feu_gl8_w[j] * sin(psi);
    }
  *X += h * dx;
  *Y += h * dy;
}

/* knots at every curvature break in [s0, s1], subdivided to KNOT_STEP */
static int build_knots(feTrack *t) {
  const feTrackChannel *k = &t->kappa;
  double count = 1;   // counted in double: a cast of a count beyond INT_MAX is undefined
  for (int i = 1; i + 1 < k->n; i++) count += ceil((k->brk[i + 1] - k->brk[i]) / KNOT_STEP);
  if (!(count <= MAX_KNOTS)) return -2;
  int n = (int)count;
  t->knot = malloc((size_t)n * 3 * sizeof *t->knot);
  if (!t->knot) return -1;
  double *q = t->knot, X = 0, Y = 0;
  q[0] = k->brk[1]; q[1] = 0; q[2] = 0;
  int j = 1;
  for (int i = 1; i + 1 < k->n; i++) {
    double a = k->brk[i], b = k->brk[i + 1];
    int m = (int)ceil((b - a) / KNOT_STEP);
    for (int l = 1; l <= m; l++) {
      double s = l == m ? b : a + (b - a) * l / m;
      plane_step(t, q[3 * (j - 1)], s, &X, &Y);
      q[3 * j] = s; q[3 * j + 1] = X; q[3 * j + 2] = Y;
      j++;
    }
  }
  t->nknot = j;
  return 0;
}

static int finish(feTrack *t, char *err, size_t errlen) {
  int knots = 0;
  if (fe_chanFinish(&t->kappa) || fe_chanFinish(&t->cant) || fe_chanFinish(&t->kappav) ||
      fe_chanFinish(&t->gauge) || (knots = build_knots(t))) {
    fe_trackFree(t);
    if (knots == -2)
      return fe_fail(FE_ERROR, err, errlen, "track: longer than %g m (or a length that is not finite)",
                     MAX_KNOTS * KNOT_STEP);
    return oom(err, errlen);
  }
  return FE_OK;
}

static void init(feTrack *t, double b0, double psi0, double grade0) {
  memset(t, 0, sizeof *t);
  t->b0 = b0 > 0 ? b0 : 0.75;
  t->psi0 = psi0;
  t->grade0 = grade0;
}

int fe_trackBuild(feTrack *t, const feTrackSpec *sp, char *err, size_t errlen) {
  init(t, sp->b0, sp->psi0, sp->grade0);
  if (err && errlen) err[0] = 0;
  t->s0 = sp->s0;
  double gauge = sp->gauge > 0 ? sp->gauge : 1.435;
  if (build_horizontal(t, sp, err, errlen) || build_vertical(t, sp, err, errlen) ||
      build_gauge(t, sp, gauge, err, errlen)) {
    fe_trackFree(t);
    return FE_ERROR;
  }
  return finish(t, err, errlen);
}

/* one table column into a channel: linear, or C1 cubic Hermite with three-point slopes */
static int table_channel(feTrackChannel *ch, const double *s, const double *v, int n, int smooth) {
  for (int i = 0; i + 1 < n; i++) {
    double h = s[i + 1] - s[i], d = (v[i + 1] - v[i]) / h;
    double c[FE_CH_NCOEF] = { v[i], d };
    if (smooth) {
      double m0 = d, m1 = d;
      if (i > 0) {
        double hp = s[i] - s[i - 1], dp = (v[i] - v[i - 1]) / hp;
        m0 = (hp * d + h * dp) / (hp + h);
      }
      if (i + 2 < n) {
        double hn = s[i + 2] - s[i + 1], dn = (v[i + 2] - v[i + 1]) / hn;
        m1 = (hn * d + h * dn) / (hn + h);
      }
      c[1] = m0;
      c[2] = (3 * d - 2 * m0 - m1) / h;
      c[3] = (m0 + m1 - 2 * d) / (h * h);
    }
    if (fe_chanPush(ch, s[i], s[i + 1], c)) return -1;
  }
  return 0;
}

static int check_table(const feTrackTable *tb, double b0, char *err, size_t errlen) {
  if (tb->n < 2 || !tb->s || !tb->kappa)
    return fail(err, errlen, "track table: needs s and kappa with at least 2 rows (%d rows)", tb->n);
  if (tb->n > FE_TRACK_ROWS_MAX)
    return fail(err, errlen, "track table: %d rows, at most %d", tb->n, FE_TRACK_ROWS_MAX);
  for (int i = 0; i < tb->n; i++) {
    const char *bad = !isfinite(tb->s[i]) ? "s" : !isfinite(tb->kappa[i]) ? "kappa"
      : tb->cant && !isfinite(tb->cant[i]) ? "cant" : tb->kappav && !isfinite(tb->kappav[i]) ? "kappav"
      : tb->gauge && !isfinite(tb->gauge[i]) ? "gauge" : NULL;
    if (bad)
      return fail(err, errlen, "track table row %d: %s is not a finite number", i + 1, bad);
    if (i > 0 && !(tb->s[i] > tb->s[i - 1]))
      return fail(err, errlen, "track table row %d: s = %g m is not greater than the row before",
                  i + 1, tb->s[i]);
    if (fabs(tb->kappa[i]) > 1 / FE_TRACK_MIN_RADIUS)
      return fail(err, errlen, "track table row %d: kappa = %g 1/m is a radius below 10 m",
                  i + 1, tb->kappa[i]);
    if (tb->cant && !(fabs(tb->cant[i]) < 2 * b0))
      return fail(err, errlen, "track table row %d: cant = %g m must be below 2 b0", i + 1,
                  tb->cant[i]);
    if (tb->gauge && !(tb->gauge[i] > 0.3 && tb->gauge[i] < 3))
      return fail(err, errlen, "track table row %d: gauge = %g m is not a gauge", i + 1,
                  tb->gauge[i]);
  }
  return FE_OK;
}

int fe_trackFromTable(feTrack *t, const feTrackTable *tb, char *err, size_t errlen) {
  init(t, tb->b0, tb->psi0, tb->grade0);
  if (err && errlen) err[0] = 0;
  if (check_table(tb, t->b0, err, errlen)) return FE_ERROR;
  int n = tb->n, sm = tb->smooth;
  t->s0 = tb->s[0];
  t->s1 = tb->s[n - 1];
  double g0 = tb->gauge0 > 0 ? tb->gauge0 : 1.435;
  int bad = table_channel(&t->kappa, tb->s, tb->kappa, n, sm);
  bad |= tb->cant ? table_channel(&t->cant, tb->s, tb->cant, n, sm) : const_channel(&t->cant, t->s0, t->s1, 0);
  bad |= tb->kappav ? table_channel(&t->kappav, tb->s, tb->kappav, n, sm)
                    : const_channel(&t->kappav, t->s0, t->s1, 0);
  bad |= tb->gauge ? table_channel(&t->gauge, tb->s, tb->gauge, n, sm)
                   : const_channel(&t->gauge, t->s0, t->s1, g0);
  if (bad) {
    fe_trackFree(t);
    return oom(err, errlen);
  }
  return finish(t, err, errlen);
}

void fe_trackFree(feTrack *t) {
  fe_chanFree(&t->kappa);
  fe_chanFree(&t->cant);
  fe_chanFree(&t->kappav);
  fe_chanFree(&t->gauge);
  free(t->knot);
  t->knot = NULL;
  t->nknot = 0;
}

/* roll angle of the frame from the signed cant and its derivatives: phi = -asin(c / 2b0) */
static void cant_roll(double b0, const double c[3], double phi[3]) {
  double q = c[0] / (2 * b0), q1 = c[1] / (2 * b0), q2 = c[2] / (2 * b0);
  double w = 1 / sqrt(1 - q * q);
  phi[0] = -asin(q);
  phi[1] = -q1 * w;
  phi[2] = -(q2 * w + q1 * q1 * q * w * w * w);
}

void fe_trackAt(const feTrack *t, double s, feTrackCursor *cur, feTrackPoint *p) {
  feTrackCursor local = { { 0 } };
  if (!cur) cur = &local;
  double v[3], phi[3], P1, P2;
  const feTrackChannel *ch = &t->kappa;
  fe_chanEval(ch, fe_chanFind(ch, s, &cur->i[0]), s, v);
  p->kappa = v[0];
  p->dkappa = v[1];
  fe_chanPrim(ch, s, &cur->i[0], &P1, &P2);
  p->psi = t->psi0 + P1;
  ch = &t->cant;
  fe_chanEval(ch, fe_chanFind(ch, s, &cur->i[1]), s, v);
  p->cant = v[0]; p->dcant = v[1]; p->d2cant = v[2];
  cant_roll(t->b0, v, phi);
  p->phi = phi[0]; p->dphi = phi[1]; p->d2phi = phi[2];
  ch = &t->kappav;
  fe_chanEval(ch, fe_chanFind(ch, s, &cur->i[2]), s, v);
  p->kappav = v[0];
  p->dkappav = v[1];
  fe_chanPrim(ch, s, &cur->i[2], &P1, &P2);
  p->grade = t->grade0 + P1;
  ch = &t->gauge;
  fe_chanEval(ch, fe_chanFind(ch, s, &cur->i[3]), s, v);
  p->gauge = v[0];
  p->dgauge = v[1];
}

/* channel value and slope at s */
static void value_at(const feTrackChannel *ch, double s, int *hint, double v[3]) {
  fe_chanEval(ch, fe_chanFind(ch, s, hint), s, v);
}

/* terms of one channel: difference, its primitive difference, and their derivatives with s_c */
static void channel_rel(const feTrackChannel *ch, double s_c, double r_ax, double r_bx, int *hint,
                        double *G, double *P, double *dG, double *dP) {
  double a0, a1, b0, b1, ka[3], kb[3];
  fe_chanMoments(ch, s_c, r_ax, hint, &a0, &a1);
  fe_chanMoments(ch, s_c, r_bx, hint, &b0, &b1);
  value_at(ch, s_c - r_ax, hint, ka);
  value_at(ch, s_c - r_bx, hint, kb);
  *G = a1 - b1;
  *P = a0 - b0;
  *dG = *P - (r_ax * ka[0] - r_bx * kb[0]);   // d/ds_c of int_0^r w k(s_c - w) dw = A0 - r k(s_c - r)
  *dP = kb[0] - ka[0];
}

void fe_trackGeometric(const feTrack *t, double s_c, double r_ax, double r_bx, feTrackCursor *cur,
                        feTrackRel *out) {
  feTrackCursor local = { { 0 } };
  if (!cur) cur = &local;
  channel_rel(&t->kappa, s_c, r_ax, r_bx, &cur->i[0], &out->y, &out->psi, &out->dy, &out->dpsi);
  channel_rel(&t->kappav, s_c, r_ax, r_bx, &cur->i[2], &out->z, &out->grade, &out->dz, &out->dgrade);
  double ca[3], cb[3], pa[3], pb[3];
  value_at(&t->cant, s_c - r_ax, &cur->i[1], ca);
  value_at(&t->cant, s_c - r_bx, &cur->i[1], cb);
  ca[2] = cb[2] = 0;
  cant_roll(t->b0, ca, pa);
  cant_roll(t->b0, cb, pb);
  out->phi = pb[0] - pa[0];
  out->dphi = pb[1] - pa[1];
}

void fe_trackXy(const feTrack *t, double s, double *X, double *Y) {
  if (s != s) { *X = *Y = NAN; return; }   // no position (and no steps) for NaN
  const double *q = t->knot;
  int n = t->nknot, lo = 0, hi = n - 1;
  if (s <= q[0]) {
    lo = 0;
  } else if (s >= q[3 * (n - 1)]) {
    lo = n - 1;
  } else {
    while (hi - lo > 1) {
      int mid = (lo + hi) / 2;
      if (q[3 * mid] <= s) lo = mid; else hi = mid;
    }
  }
  double a = q[3 * lo], x = q[3 * lo + 1], y = q[3 * lo + 2];
  double steps = ceil(fabs(s - a) / KNOT_STEP);  // > 1 only outside the knots
  int m = steps <= MAX_KNOTS ? (int)steps : (int)MAX_KNOTS;   // far outside: longer steps, a defined cast
  for (int l = 0; l < m; l++) plane_step(t, a + (s - a) * l / m, a + (s - a) * (l + 1) / m, &x, &y);
  *X = x;
  *Y = y;
}

double fe_trackZ(const feTrack *t, double s) {
  double P1, P2;
  fe_chanPrim(&t->kappav, s, NULL, &P1, &P2);
  return t->grade0 * (s - fe_chanStart(&t->kappav)) + P2;
}

/* a channel that is zero (or, with any_constant, constant) over all its pieces */
static int channel_constant(const feTrackChannel *ch, int any_constant) {
  for (int i = 0; i < ch->n; i++) {
    const double *c = ch->coef + FE_CH_NCOEF * i;
    if (c[FE_CH_C1] != 0 || c[FE_CH_C2] != 0 || c[FE_CH_C3] != 0 || c[FE_CH_A] != 0 || c[FE_CH_B] != 0) return 0;
    if (!any_constant && c[FE_CH_C0] != 0) return 0;
    if (any_constant && c[FE_CH_C0] != ch->coef[FE_CH_C0]) return 0;
  }
  return 1;
}

int fe_trackIsStraight(const feTrack *t) {
  return channel_constant(&t->kappa, 0) && channel_constant(&t->cant, 0) &&
         channel_constant(&t->kappav, 0) && channel_constant(&t->gauge, 1) && t->grade0 == 0;
}
