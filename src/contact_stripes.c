/* The semi-Hertzian normal and tangential problems on longitudinal strips (see contact_stripes.h and
   doc/theory.md, "Semi-Hertzian contact"): lobes of the interpenetration and their reference
   penetrations, the Hertz-exact reduction factor, the strips' half-lengths and pressures, the patches;
   FASTSIM or a per-strip saturation on them. Fixed arrays, no allocation. */
#include "contact_stripes.h"

#include <math.h>
#include <string.h>

double fe_stripsEps(const feHertzTable *t, double A, double B) {
  feHertz h;
  if (fe_hertzApproachTab(t, A, B, 1.0, 1.0, &h) != FE_HERTZ_OK) return 0.5;
  double e = B * h.b * h.b;   // at unit approach; A a^2 + B b^2 = 1
  return e > 0.02 ? (e < 0.98 ? e : 0.98) : 0.02;
}

typedef struct {              // a local maximum of the interpenetration
  int j;                      // its strip
  int lo, hi;                 // strips lo .. hi - 1 belong to it (split at the saddles)
  double ylo, yhi;            // the saddles' positions either side, parabola vertices (+-HUGE_VAL: none)
  double P;                   // peak penetration (parabola through the three strips) [m]
  double A;                   // longitudinal curvature there (interpolated to the vertex) [1/m]
  double R;                   // reference penetration after the saddle blending [m]
  double eps, B;              // reduction factor, equivalent lateral curvature [1/m]
  int dom;                    // the higher lobe whose reference it takes, weight w (-1: none)
  double w;
} Lobe;

static int linked(const feStrips *s, int j) { return j > 0 && j < s->n && !s->brk[j]; }   // j-1 -- j

/* the parabola through strips j-1, j, j+1 at its vertex, the offset t of the vertex in strips
   (|t| <= 1/2); the strip's own value, t = 0, at an edge or where the three are not concave */
static double vertex(const feStrips *s, const double *pen, int j, double *t) {
  *t = 0;
  if (j < 0 || j >= s->n || !linked(s, j) || !linked(s, j + 1)) return j >= 0 && j < s->n ? pen[j] : 0;
  double a = pen[j - 1], b = pen[j], c = pen[j + 1], den = a - 2 * b + c;
  if (!(den < 0)) return b;
  double x = 0.5 * (a - c) / den;
  x = x > 0.5 ? 0.5 : (x < -0.5 ? -0.5 : x);
  *t = x;
  return b + 0.5 * x * (c - a) + 0.5 * x * x * den;
}

/* peak of the interpolated interpenetration at the deepest strip j: the vertex of the parabola
   through j-1, j, j+1 blended with the one centred on the neighbour it leans to, in proportion |t|
   (so that the peak value is continuous when two strips of a flat top swap as the deepest), and
   the longitudinal curvature interpolated to the vertex */
static double peak_value(const feStrips *s, const double *pen, int j, double *A) {
  double t, tk, P = vertex(s, pen, j, &t);
  *A = s->A[j] + (t > 0 ? t * (s->A[j + 1] - s->A[j]) : -t * (s->A[j - 1] - s->A[j]));
  if (t == 0) return P;
  double Pk = vertex(s, pen, t > 0 ? j + 1 : j - 1, &tk);
  return (1 - fabs(t)) * P + fabs(t) * Pk;
}

/* the lobes: local maxima with pen > 0, split at the lowest strip between neighbours */
static int find_lobes(const feStrips *s, const double *pen, Lobe *lb, double *saddle) {
  int nl = 0;
  for (int j = 0; j < s->n && nl < FE_STRIPS_NLOBE; j++) {
    if (!(pen[j] > 0)) continue;
    int up_l = !linked(s, j) || pen[j] >= pen[j - 1];
    int up_r = !linked(s, j + 1) || pen[j] > pen[j + 1];
    if (up_l && up_r) {
      lb[nl] = (Lobe){ .j = j };
      lb[nl].P = peak_value(s, pen, j, &lb[nl].A);
      nl++;
    }
  }
  for (int l = 0; l < nl; l++) {
    lb[l].lo = l ? lb[l - 1].hi : 0;
    lb[l].hi = s->n;
    lb[l].yhi = HUGE_VAL;
    saddle[l] = -HUGE_VAL;    // between lobe l and l + 1
    if (l + 1 < nl) {
      int m = lb[l].j + 1, cut = 0;
      for (int j = lb[l].j + 1; j <= lb[l + 1].j; j++) {
        if (s->brk[j]) cut = 1;
        if (pen[j] < pen[m]) m = j;
      }
      lb[l].hi = m;
      saddle[l] = cut ? -HUGE_VAL : pen[m];
      // where the saddle lies: the vertex of the parabola through m - 1, m, m + 1, which moves
      // continuously when two strips of a flat saddle swap as the lowest
      double ys = s->y[m];
      if (!cut && linked(s, m) && linked(s, m + 1)) {
        double a = pen[m - 1], b = pen[m], c = pen[m + 1], den = a - 2 * b + c;
        if (den > 0) {
          double t = 0.5 * (a - c) / den;
          t = t > 0.5 ? 0.5 : (t < -0.5 ? -0.5 : t);
          ys = t > 0 ? s->y[m] + t * (s->y[m + 1] - s->y[m]) : s->y[m] - t * (s->y[m - 1] - s->y[m]);
        }
      }
      lb[l].yhi = cut ? HUGE_VAL : ys;
    }
  }
  for (int l = 0; l < nl; l++) lb[l].ylo = l && lb[l - 1].yhi < HUGE_VAL ? lb[l - 1].yhi : -HUGE_VAL;
  return nl;
}

/* how far past a saddle at pen S the width of a lobe reaches at the level T, towards a neighbour
   whose peak (or the lobe's own, the lower) is P: 0 while the saddle is below the level, 1 once it
   is halfway from the level to the peak, so that the width grows continuously as the level sinks
   past the saddle */
static double through(double S, double T, double P) {
  double w = (S - T) / (0.5 * (P - T));
  return P > T && w > 0 ? (w < 1 ? w : 1) : 0;
}

/* smoothing through merges: a lobe sees a higher neighbour's reference in proportion to how far
   the saddle S between them rises above the lobe's own reduced level T = (1 - eps) P, w =
   through(S, T, P): 0 while the two reduced regions are apart (separate patches, each on its own
   peak), 1 once the saddle is halfway from that level to the peak (one patch) */
static void blend_references(Lobe *lb, int nl, const double *saddle) {
  int order[FE_STRIPS_NLOBE];
  for (int l = 0; l < nl; l++) order[l] = l;
  for (int i = 1; i < nl; i++)   // by peak, highest first (insertion sort, nl small)
    for (int k = i; k > 0 && lb[order[k]].P > lb[order[k - 1]].P; k--) {
      int t = order[k]; order[k] = order[k - 1]; order[k - 1] = t;
    }
  for (int i = 0; i < nl; i++) {
    Lobe *l = &lb[order[i]];
    l->R = l->P;
    l->dom = -1;
    l->w = 0;
    for (int k = 0; k < i; k++) {
      int m = order[k], a = m < order[i] ? m : order[i], b = m < order[i] ? order[i] : m;
      double S = HUGE_VAL;
      for (int q = a; q < b; q++) S = fmin(S, saddle[q]);
      double w = through(S, (1 - l->eps) * l->P, l->P);
      if (l->P + (lb[m].R - l->P) * w > l->R) {
        l->R = l->P + (lb[m].R - l->P) * w;
        l->dom = m;
        l->w = w;
      }
    }
  }
}

/* lateral crossing of pen = T walking from strip j in direction dir (interpolated), at most to the
   lobe's own edge strip `stop` (its saddle) */
static double crossing(const feStrips *s, const double *pen, int j, int dir, double T, int stop) {
  while (1) {
    int k = j + dir;
    if (!(dir > 0 ? linked(s, k) : linked(s, j))) return s->y[j] + dir * 0.5 * s->w[j];
    if (j == stop) return s->y[j];
    if (pen[k] <= T) return s->y[j] + (s->y[k] - s->y[j]) * (pen[j] - T) / (pen[j] - pen[k]);
    j = k;
  }
}

/* reduction factor of a lobe: eps = B b^2 / R of the Hertz ellipse with the lobe's longitudinal
   curvature and the lateral curvature B = eps R / h^2 that a parabola with the lobe's half-width h
   at the level (1 - eps) R would have; a fixed point, exact in one pass for a Hertzian gap */
static void lobe_eps(const feStrips *s, const double *pen, const feHertzTable *t, Lobe *l, const double *sl,
                     const double *sr, double pl, double pr) {
  double A = l->A;
  l->eps = 0.55;
  l->B = 0;
  if (!(pen[l->j] > (1 - l->eps) * l->R)) return;
  for (int it = 0; it < 6; it++) {
    double T = (1 - l->eps) * l->R;
    if (!(pen[l->j] > T)) break;
    // the half-width on each side: to the lobe's saddle, or on through it into the neighbour in
    // proportion to the saddle's weight (a shallow saddle is no edge: continuous as lobes merge)
    double yr = fmin(crossing(s, pen, l->j, 1, T, l->hi - 1), l->yhi);
    double yl = fmax(crossing(s, pen, l->j, -1, T, l->lo), l->ylo);
    if (l->yhi < HUGE_VAL) yr = fmin(crossing(s, pen, l->j, 1, T, -1), l->yhi);   // through the strip split,
    if (l->ylo > -HUGE_VAL) yl = fmax(crossing(s, pen, l->j, -1, T, -1), l->ylo); // cut at the vertex
    double wr = sr ? through(*sr, T, fmin(l->P, pr)) : 0, wl = sl ? through(*sl, T, fmin(l->P, pl)) : 0;
    if (wr > 0) yr += wr * (crossing(s, pen, l->j, 1, T, -1) - yr);
    if (wl > 0) yl += wl * (crossing(s, pen, l->j, -1, T, -1) - yl);
    double h = 0.5 * (yr - yl);
    double B = l->eps * l->R / (h * h), e = fe_stripsEps(t, A, B);
    l->B = B;
    if (fabs(e - l->eps) < 1e-6) { l->eps = e; break; }
    l->eps = e;
  }
}

/* force per unit width of a strip: the integral over x of min(p sqrt(1 - x^2/a^2), sigma) */
static double strip_load(double p, double a, double sigma) {
  if (!(sigma > 0) || p <= sigma) return 0.5 * M_PI * p * a;
  double t = sqrt(1 - (sigma / p) * (sigma / p));
  return 2 * a * (t * sigma + p * (0.25 * M_PI - 0.5 * (t * sqrt(1 - t * t) + asin(t))));
}

/* the edge of a patch between strip j (inside) and its neighbour in direction dir */
static double edge(const feStrips *s, const double *d, int j, int dir) {
  int k = j + dir;
  if (!(dir > 0 ? linked(s, k) : linked(s, j))) return s->y[j] + dir * 0.5 * s->w[j];
  return s->y[j] + (s->y[k] - s->y[j]) * d[j] / (d[j] - d[k]);
}

static void patch_sums(const feStrips *s, feStripsNormal *o, feStripPatch *p, double sigma) {
  double N = 0, area = 0, pm = 0, am = 0, yc = 0, u = 0, sw = 0, de = 0, r = 0, dm = 0;
  for (int j = p->j0; j < p->j1; j++) {
    double f = strip_load(o->p[j], o->a[j], sigma) * s->w[j];
    N += f;
    area += 2 * o->a[j] * s->w[j];
    pm = fmax(pm, sigma > 0 ? fmin(o->p[j], sigma) : o->p[j]);
    am = fmax(am, o->a[j]);
    dm = fmax(dm, o->d[j]);
    yc += f * s->y[j];
    u += f * s->u[j];
    sw += f * s->s[j];
    de += f * s->delta[j];
    r += f * s->r[j];
    o->patch[j] = (int)(p - o->patch_);
  }
  p->N = N;
  p->area = area;
  p->pmax = pm;
  p->a = am;
  p->b = 0.5 * (edge(s, o->d, p->j1 - 1, 1) - edge(s, o->d, p->j0, -1));
  double iN = N > 0 ? 1 / N : 0;
  p->yc = yc * iN;
  p->u_rail = u * iN;
  p->s_wheel = sw * iN;
  p->delta = de * iN;
  p->r = r * iN;
  p->kn = dm > 0 ? 1.5 * N / dm : 0;   // Hertz's dN/d(delta) = 3 N / (2 delta) at the deepest strip
}

int fe_stripsSolve(const feStrips *s, double shift, const feHertzTable *t, double Estar, double sigma_max,
                   feStripsNormal *o) {
  double sh[FE_STRIPS_MAX];
  for (int j = 0; j < s->n; j++) sh[j] = shift;
  return fe_stripsSolveShift(s, sh, t, Estar, sigma_max, o);
}

int fe_stripsSolveShift(const feStrips *s, const double *shift, const feHertzTable *t, double Estar,
                        double sigma_max, feStripsNormal *o) {
  double pen[FE_STRIPS_MAX], saddle[FE_STRIPS_NLOBE];
  Lobe lb[FE_STRIPS_NLOBE];
  o->npatch = 0;
  o->sigma = sigma_max > 0 ? sigma_max : 0;
  for (int j = 0; j < s->n; j++) {
    pen[j] = s->pen[j] - shift[j];
    o->d[j] = o->a[j] = o->p[j] = 0;
    o->patch[j] = -1;
  }
  int nl = find_lobes(s, pen, lb, saddle);
  for (int pass = 0; pass < 2; pass++) {   // each lobe on its own peak, then on its reference
    int moved = 0;
    if (pass) {
      double R0[FE_STRIPS_NLOBE];
      for (int l = 0; l < nl; l++) R0[l] = lb[l].R;
      blend_references(lb, nl, saddle);
      for (int l = 0; l < nl; l++) moved |= lb[l].R != R0[l];
      if (!moved) break;                     // no lobe sees a neighbour: the first pass holds
    }
    for (int l = 0; l < nl; l++) {
      if (!pass) lb[l].R = lb[l].P;
      if (pass && lb[l].dom < 0) continue;   // its reference did not change
      lobe_eps(s, pen, t, &lb[l], l > 0 ? &saddle[l - 1] : NULL, l + 1 < nl ? &saddle[l] : NULL,
               l > 0 ? lb[l - 1].P : 0, l + 1 < nl ? lb[l + 1].P : 0);
    }
  }
  for (int l = 0; l < nl; l++) {
    if (!(lb[l].B > 0)) continue;
    // Hertz's peak pressure p0 = E* sqrt((A + B) d / fd) fn with the shape factors of the lobe's
    // curvature ratio (one table lookup per lobe): C = p0 / sqrt((A + B) d) at its peak strip
    feHertz h;
    double Al = lb[l].A, C = 0;
    if (fe_hertzApproachTab(t, Al, lb[l].B, Estar, lb[l].R, &h) == FE_HERTZ_OK)
      C = h.p0 / sqrt((Al + lb[l].B) * lb[l].R);
    for (int j = lb[l].lo; j < lb[l].hi; j++) {
      double d = lb[l].R - (lb[l].R - pen[j]) / lb[l].eps;
      o->d[j] = d;
      if (!(d > 0) || !(C > 0)) continue;
      o->a[j] = sqrt((1 - lb[l].eps) * d / s->A[j]);
      o->p[j] = C * sqrt((s->A[j] + lb[l].B) * d);
    }
  }
  for (int l = 0; l < nl; l++)   // strips outside every lobe's region keep d < 0 for the edges
    if (!(lb[l].B > 0))
      for (int j = lb[l].lo; j < lb[l].hi; j++) o->d[j] = pen[j] - lb[l].R;
  for (int j = 0; j < s->n;) {   // patches: runs of neighbouring strips in contact
    if (!(o->a[j] > 0)) { j++; continue; }
    int j1 = j + 1;
    while (j1 < s->n && linked(s, j1) && o->a[j1] > 0) j1++;
    if (o->npatch < FE_STRIPS_NPATCH) {
      feStripPatch *p = &o->patch_[o->npatch++];
      *p = (feStripPatch){ .j0 = j, .j1 = j1 };
      patch_sums(s, o, p, sigma_max);
      double e = 0;
      for (int l = 0; l < nl; l++)
        if (lb[l].j >= j && lb[l].j < j1 && lb[l].eps > e) e = lb[l].eps;
      p->eps = e;
    }
    j = j1;
  }
  return o->npatch;
}

/* ---------------------------------------------------------------- strips from the profiles */

typedef struct {              // the pose of a wheel over its rail, for the gaps across the strips
  const feProfile *wheel, *rail;
  double c, sn, ut;           // cos, sin of the wheel's roll relative to the rail, tape point on the rail
  double dz;                  // vertical displacement of the wheel [m]
  double slo, shi, ulo, uhi;  // extents of the two profiles
  double r0;
} Pose;

static Pose make_pose(const feWheelRail *g, int side, double dy, double dphi, double dz) {
  double th = side ? -dphi : dphi;
  Pose p = { g->spec.wheel[side], g->spec.rail[side], cos(th), sin(th), g->u_tape[side] + (side ? -dy : dy), dz,
             0, 0, 0, 0, g->r0[side] };
  p.slo = fe_profileYmin(p.wheel);
  p.shi = fe_profileYmax(p.wheel);
  p.ulo = fe_profileYmin(p.rail);
  p.uhi = fe_profileYmax(p.rail);
  return p;
}

/* strip j at rail position u: the wheel point above u (Newton from *s, the neighbour's), the vertical
   gap made normal with the rail's slope, width du along the surface */
static void strip_at(const Pose *p, double u, double du, double *s, feStrips *st, int j) {
  double sw = *s, zw = 0, zw1 = 0;
  if (!(sw > p->slo && sw < p->shi)) sw = u - p->ut;
  // p.ut + s c - zw(s) sn = u by Newton from a neighbour's guess, to convergence: a result that
  // depended on the guess would change with the march's starting strip
  for (int it = 0; it < 8; it++) {
    zw = fe_profileEval(p->wheel, sw, &zw1, NULL);
    double ds = (p->ut + sw * p->c - zw * p->sn - u) / (p->c - zw1 * p->sn);
    sw -= ds;
    zw -= zw1 * ds;
    if (fabs(ds) < 1e-10) break;
  }
  *s = sw;
  double dr, zr = fe_profileEval(p->rail, u, &dr, NULL), cd = 1 / sqrt(1 + dr * dr);
  int inside = sw > p->slo && sw < p->shi && u > p->ulo && u < p->uhi;
  double gap = inside ? sw * p->sn + zw * p->c + p->dz - zr : 1.0;
  st->u[j] = u;
  st->s[j] = sw;
  st->delta[j] = atan(dr);
  st->r[j] = p->r0 - zw;
  st->pen[j] = -gap * cd;
  st->w[j] = du / cd;
  st->A[j] = 0.5 * cd / st->r[j];
}

/* the strip width a zone asks for: sqrt(eps) sqrt(pen / B) / 6, about twelve across its patch; *wt
   its weight among the zones, pen B / (A + B), which vanishes as a zone is born at an inflection of
   the gap (B = 0 there, its rigid half-width unbounded) */
static double zone_width(const feZone *z, double dz, const feHertzTable *t, double *pen, double *wt) {
  *pen = -(z->gap + dz);
  *wt = 0;
  if (!(*pen > 0)) return 0;
  double cd = cos(z->delta), A = 0.5 * cd / z->r, B0 = 0.5 * (z->k_wheel + z->k_rail), B = fmax(B0, 1e-3 * A);
  double H = fmin(sqrt(*pen * cd / B), 0.03);   // along the surface; across the rail's u: H cos(delta)
  *wt = B0 > 0 ? *pen * B0 / (A + B0) : 0;
  return fmax(sqrt(fe_stripsEps(t, A, B)) * H * cd / 6, 1e-6);
}

/* the extent [lo, hi] on the rail's u of the overlap around u0 (wheel point s0), marched on a fixed
   coarse grid of step h and the ends interpolated where the penetration changes sign: continuous
   in the pose, whatever the zones */
static void overlap_extent(const Pose *p, double u0, double s0, double h, feStrips *tmp, double *lo, double *hi) {
  for (int dir = -1; dir <= 1; dir += 2) {
    double sw = s0, prev = 0, u = u0;
    strip_at(p, u0, h, &sw, tmp, 0);
    prev = tmp->pen[0];
    double end = u0;
    if (prev > 0)
      for (int k = 1; k < 200; k++) {
        double un = h * (floor(u0 / h) + (dir > 0 ? k : 1 - k));
        strip_at(p, un, h, &sw, tmp, 0);
        double pn = tmp->pen[0];
        if (!(pn > 0)) { end = u + (un - u) * prev / (prev - pn); break; }
        u = un;
        prev = pn;
        end = un;
      }
    if (dir < 0) *lo = end; else *hi = end;
  }
}

int fe_stripsLay(const feWheelRail *g, int side, double dy, double dphi, double dz, const feZone *all, int nall,
                 const feHertzTable *t, feStrips *s) {
  double wsum = 0, dsum = 0, usum = 0, pen[FE_MAXBLEND], lo[FE_MAXBLEND], hi[FE_MAXBLEND];
  s->n = 0;
  for (int i = 0; i < nall; i++) {   // the zones' widths weighted by their overlap and curvature, so
    double wt = 0, du = zone_width(&all[i], dz, t, &pen[i], &wt);   // that the width changes
    if (du > 0 && wt > 0) { wsum += wt; dsum += wt / du; usum += wt * all[i].u_rail; }   // continuously as zones come and go (a
  }                                  // harmonic mean: the narrowest patch sets it)
  if (!(wsum > 0)) return 0;
  Pose p = make_pose(g, side, dy, dphi, dz);
  feStrips scratch, *sc = &scratch;
  // the real extent of the overlaps (union over the zones) sets the width so that the strips fit
  // in the fixed arrays: 0.8 FE_STRIPS_MAX across them at most
  double span = 0, hc = 4e-3;
  int nx = 0;
  for (int i = 0; i < nall; i++) {
    if (!(pen[i] > 0)) continue;
    double a, b;
    overlap_extent(&p, all[i].u_rail, all[i].s_wheel, hc, sc, &a, &b);
    int seen = 0;
    for (int q = 0; q < nx && !seen; q++)
      if (a < hi[q] && b > lo[q]) { lo[q] = fmin(lo[q], a); hi[q] = fmax(hi[q], b); seen = 1; }
    if (!seen && nx < FE_MAXBLEND) { lo[nx] = a; hi[nx] = b; nx++; }
  }
  for (int q = 0; q < nx; q++) span += hi[q] - lo[q];
  double du = fmax(wsum / dsum, span / (0.8 * FE_STRIPS_MAX));
  // the grid u = uc + k du anchored at the zones' weighted centre (continuous as they come and go):
  // a change of du moves the strips near the patches little, not k du with k in the hundreds
  double uc = usum / wsum;
  // from each zone in overlap, strips of the fixed grid u = k du marched outwards up to the first
  // strip out of overlap (the grid moves with du only, so strips never jump); each march a segment
  // of scratch (the left ones reversed), then the segments in order of position
  typedef struct { long k0, k1; int at, dir; } Seg;   // grid strips k0..k1, in scratch from `at`
  Seg seg[2 * FE_MAXBLEND];
  int nseg = 0, nsc = 0;
  for (int i = 0; i < nall && nseg + 2 <= 2 * FE_MAXBLEND; i++) {
    if (!(pen[i] > 0)) continue;
    long kc = lround((all[i].u_rail - uc) / du);
    int covered = 0;
    for (int q = 0; q < nseg; q++) covered |= kc >= seg[q].k0 && kc <= seg[q].k1;
    if (covered) continue;
    for (int dir = -1; dir <= 1; dir += 2) {
      double sw = all[i].s_wheel;
      long k = dir < 0 ? kc : kc + 1;
      Seg g1 = { k, k, nsc, dir };
      int n = 0;
      for (; nsc < FE_STRIPS_MAX; k += dir) {
        int seen = 0;   // another zone's march got here first
        for (int q = 0; q < nseg && !seen; q++) seen = k >= seg[q].k0 && k <= seg[q].k1;
        if (seen) break;
        strip_at(&p, uc + (double)k * du, du, &sw, sc, nsc++);
        n++;
        if (!(sc->pen[nsc - 1] > 0)) break;
      }
      if (!n) continue;
      if (dir < 0) { g1.k1 = g1.k0; g1.k0 = g1.k0 - (n - 1); } else g1.k1 = g1.k0 + (n - 1);
      seg[nseg++] = g1;
    }
  }
  for (int i = 1; i < nseg; i++)   // by position (a few segments)
    for (int k = i; k > 0 && seg[k].k0 < seg[k - 1].k0; k--) { Seg x = seg[k]; seg[k] = seg[k - 1]; seg[k - 1] = x; }
  long last = 0;
  for (int q = 0; q < nseg; q++) {
    int n = (int)(seg[q].k1 - seg[q].k0 + 1);
    for (int m = 0; m < n && s->n < FE_STRIPS_MAX; m++) {
      int o = seg[q].dir > 0 ? seg[q].at + m : seg[q].at + n - 1 - m, j = s->n++;
      long k = seg[q].k0 + m;
      s->u[j] = sc->u[o]; s->s[j] = sc->s[o]; s->delta[j] = sc->delta[o]; s->r[j] = sc->r[o];
      s->pen[j] = sc->pen[o]; s->w[j] = sc->w[o]; s->A[j] = sc->A[o];
      s->brk[j] = j == 0 || k != last + 1;
      s->y[j] = s->brk[j] ? s->u[j] : s->y[j - 1] + 0.5 * (s->w[j - 1] + s->w[j]);
      last = k;
    }
  }
  return s->n;
}

int fe_stripsSolveSeries(const feStrips *s, double ks, const feHertzTable *t, double Estar, double sigma_max,
                         feStripsNormal *o) {
  // one serial spring for the wheel's strips: every penetration lowered by x with ks x = N(x). N(x)
  // between full solutions as N0 (1 - x / D)^(3/2) (Hertz's law, D the deepest reduced penetration),
  // Newton on that from x = 0 (monotone), then the full solution at x, and once more from there
  double x = 0;
  fe_stripsSolve(s, 0, t, Estar, sigma_max, o);
  for (int pass = 0; pass < 2; pass++) {
    double N0 = 0, D = 0;
    for (int k = 0; k < o->npatch; k++) N0 += o->patch_[k].N;
    for (int j = 0; j < s->n; j++) D = fmax(D, o->d[j]);
    if (!(N0 > 0) || !(D > 0)) return o->npatch;
    double y = 0;   // the further lowering from x
    for (int it = 0; it < 30; it++) {
      double q = 1 - y / D, f = ks * (x + y) - N0 * q * sqrt(q), df = ks + 1.5 * N0 * sqrt(q) / D;
      double dy = -f / df;
      y += dy;
      if (y > D) y = D;
      if (fabs(dy) <= 1e-9 * D) break;
    }
    x += y;
    fe_stripsSolve(s, x, t, Estar, sigma_max, o);
    if (fabs(y) * ks <= 1e-6 * N0) break;   // the first pass was enough (a stiff spring)
  }
  return o->npatch;
}

/* ---------------------------------------------------------------- tangential problem */

/* FASTSIM's flexibilities of the equivalent ellipse (a, b): three, one or blended as in
   creep_fastsim.c (Kalker 1982; Vollebregt & Voltr 2023 for the blend) */
static void flexibilities(const feCreepInput *in, const feKalkerCoef *k, double N, double L[3]) {
  double a = in->a, b = in->b, G = in->G, c = sqrt(a * b);
  double xi = in->xi, eta = in->eta, phi = in->phi;
  L[0] = 8.0 * a / (3.0 * k->C11 * G);
  L[1] = 8.0 * a / (3.0 * k->C22 * G);
  L[2] = M_PI * a * sqrt(a / b) / (4.0 * k->C23 * G);
  double n2 = xi * xi + eta * eta + c * c * phi * phi;
  if (!(n2 > 0)) return;
  if (in->flex == FE_FASTSIM_FLEX1) {
    double l1 = (fabs(xi) * L[0] + fabs(eta) * L[1] + c * fabs(phi) * L[2]) / sqrt(n2);
    L[0] = L[1] = L[2] = l1;
  } else if (in->flex == FE_FASTSIM_BLEND) {
    double muN = in->mu * N, cx = muN / (c * c * G * k->C11), cy = muN / (c * c * G * k->C22);
    double cp = muN / (c * c * G * k->C23);
    double f = sqrt(n2 / (cx * cx + cy * cy + cp * cp));
    double w = f < 3.0 ? f / 3.0 : 1.0, ps = phi * 3.0 * M_PI * a / 32.0;
    double lc = (xi * xi + eta * eta + ps * ps) / (xi * xi / L[0] + eta * eta / L[1] + ps * ps / L[2]);
    for (int i = 0; i < 3; i++) L[i] = (1.0 - w) * L[i] + w * lc;
  }
}

/* FASTSIM along strip j (half-length aj, peak pressure pj, lateral offset yy from the force
   centre): traction marched from the leading edge, bound mu p (capped at sigma); adds the strip's
   force and moment per unit width, returns its slipping cells */
static int strip_fastsim(double aj, double pj, double yy, double dxi, double sigma, const double L[3],
                         const feCreepInput *in, int nx, double f[3]) {
  double dx = 2 * aj / nx, gx = dx * ((in->xi + dxi) / L[0]), g0 = dx * in->eta / L[1];
  double g1 = dx * aj * in->phi / L[2], px = 0, py = 0;
  int nslip = 0;
  for (int i = 0; i < nx; i++) {
    double hf = i ? 1.0 : 0.5, cs = 1.0 - (i ? 2.0 * i : 0.5) / nx, cc = 1.0 - (2.0 * i + 1.0) / nx;
    double qx = px - hf * gx, qy = py - hf * (g0 + cs * g1);
    double bb = in->mu * pj * sqrt(1 - cc * cc);
    if (sigma > 0 && bb > in->mu * sigma) bb = in->mu * sigma;
    double q2 = qx * qx + qy * qy;
    if (q2 > bb * bb) {
      double sc = bb / sqrt(q2);
      qx *= sc;
      qy *= sc;
      nslip++;
    }
    f[0] += dx * qx;
    f[1] += dx * qy;
    f[2] += dx * (cc * aj * qy - yy * qx);
    px = qx;
    py = qy;
  }
  return nslip;
}

/* one saturation per strip: the linear (adhesion) strip forces of FASTSIM's flexibilities,
   -2 a^2 (xi - phi y)/L1 and -2 a^2 eta/L2 - 2 a^3 phi/(3 L3) per unit width, reduced by the
   Johnson-Vermeulen cubic of Shen, Hedrick & Elkins on the strip's own mu N */
static double strip_saturated(double aj, double nj, double yy, double dxi, const double L[3], const feCreepInput *in,
                              double f[3]) {
  double a2 = aj * aj, fx = -2 * a2 * (in->xi + dxi) / L[0];
  double fy = -2 * a2 * in->eta / L[1] - 2 * a2 * aj * in->phi / (3 * L[2]);
  double F = sqrt(fx * fx + fy * fy), muN = in->mu * nj;
  if (!(F > 0)) return 1;
  double x = muN > 0 ? F / muN : HUGE_VAL, e = x < 3 ? 1 - x / 3 + x * x / 27 : 1 / x;
  f[0] += e * fx;
  f[1] += e * fy;
  f[2] += e * (-yy * fx);
  return x < 3 ? (1 - x / 3) * (1 - x / 3) : 0;   // adhesion share of the strip (Haines-Ollerton)
}

/* the forward-rolling problem of fe_stripsCreep */
static void strips_forward(const feStrips *s, const feStripsNormal *nrm, const feStripPatch *p,
                           const feCreepInput *in, const feKalkerCoef *kc, int fast, const double *dxi,
                           feCreepResult *out, double *adh) {
  double L[3];
  flexibilities(in, kc, p->N, L);
  double sigma = nrm->sigma;
  int nx = in->nx > 0 ? in->nx : FE_FASTSIM_NX, nslip = 0, ncell = 0;
  double Fx = 0, Fy = 0, Mz = 0, slip_w = 0;
  for (int j = p->j0; j < p->j1; j++) {
    double f[3] = { 0, 0, 0 }, yy = s->y[j] - p->yc;
    // the strip's own longitudinal creepage; a plane patch: -phi y (spin about the normal), with
    // L3 for the spin part as FASTSIM has it
    double dx_j = dxi ? dxi[j] : -in->phi * yy * L[0] / L[2];
    if (!(nrm->a[j] > 0)) { if (adh) adh[j] = 0; continue; }
    if (fast) {
      double nj = strip_load(nrm->p[j], nrm->a[j], sigma) * s->w[j];
      double ad = strip_saturated(nrm->a[j], nj / s->w[j], yy, dx_j, L, in, f);
      if (adh) adh[j] = ad;
      slip_w += (1 - ad) * 2 * nrm->a[j] * s->w[j];
    } else {
      int ns = strip_fastsim(nrm->a[j], nrm->p[j], yy, dx_j, sigma, L, in, nx, f);
      if (adh) adh[j] = 1 - (double)ns / nx;
      nslip += ns;
      ncell += nx;
    }
    Fx += s->w[j] * f[0];
    Fy += s->w[j] * f[1];
    Mz += s->w[j] * f[2];
  }
  out->Fx = Fx;
  out->Fy = Fy;
  out->Mz = Mz;
  out->slip = fast ? (p->area > 0 ? slip_w / p->area : 0) : (ncell ? (double)nslip / ncell : 0);
}

void fe_stripsCreep(const feStrips *s, const feStripsNormal *nrm, int k, const feCreepInput *in, int fast,
                    const double *dxi, feCreepResult *out, double *adh) {
  const feStripPatch *p = &nrm->patch_[k];
  *out = (feCreepResult){ 0 };
  if (!(p->N > 0) || !(in->a > 0) || !(in->b > 0)) return;
  feKalkerCoef kc;
  if (in->coef) kc = *in->coef;
  else fe_kalkerCoef(in->a / in->b, in->nu, &kc);
  out->coef = kc;
  // rolling towards -x: the frame turned about z (xi, eta, Fx, Fy change sign), blended by rev
  double rev = in->rev > 0 ? (in->rev < 1 ? in->rev : 1) : 0;
  feCreepResult f = { 0 }, bw = { 0 };
  if (rev < 1) strips_forward(s, nrm, p, in, &kc, fast, dxi, &f, adh);
  if (rev > 0) {
    feCreepInput m = *in;
    m.xi = -in->xi;
    m.eta = -in->eta;
    double back[FE_STRIPS_MAX];
    if (dxi)
      for (int j = p->j0; j < p->j1; j++) back[j] = -dxi[j];
    strips_forward(s, nrm, p, &m, &kc, fast, dxi ? back : NULL, &bw, rev < 1 ? NULL : adh);
    bw.Fx = -bw.Fx;
    bw.Fy = -bw.Fy;
  }
  out->Fx = (1 - rev) * f.Fx + rev * bw.Fx;
  out->Fy = (1 - rev) * f.Fy + rev * bw.Fy;
  out->Mz = (1 - rev) * f.Mz + rev * bw.Mz;
  out->slip = (1 - rev) * f.slip + rev * bw.slip;
  out->Tg = fabs(out->Fx * in->xi) + fabs(out->Fy * in->eta);
  out->Tg_spin = fabs(out->Mz * in->phi);
  double muN = in->mu * p->N;
  out->sat = muN > 0 ? sqrt(out->Fx * out->Fx + out->Fy * out->Fy) / muN : 0;
}
