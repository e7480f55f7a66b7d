/* The semi-Hertzian normal and tangential problems on longitudinal strips (see contact_stripes.h and
   doc/theory.md, "Semi-Hertzian contact"): lobes of the interpenetration and their reference
   penetrations, the Hertz-exact reduction factor, the strips' half-lengths and pressures, the patches;
   FASTSIM or a per-strip saturation on them. Fixed arrays, no allocation. */
#include "contact_stripes.h"

#include <math.h>
#include <string.h>

#include "fastmath.h"

double fe_stripsEps(const feHertzTable *t, double A, double B) {
  feHertz h;
  double a1, b1, K1;          // the table's unit-approach solution, to the bit as fe_hertzApproachTab's
  if (fe_hertzUnitTab(t, A, B, 1.0, &a1, &b1, &K1)) h.b = b1;
  else if (fe_hertzApproachTab(t, A, B, 1.0, 1.0, &h) != FE_HERTZ_OK) return 0.5;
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
  double ts;                  // offset of the saddle's vertex from strip hi, in strips (|ts| <= 1/2)
  double C;                   // Hertz's p0 / sqrt((A + B) d) of the lobe [Pa/m]
} Lobe;

/* lk[j] = 1 where strips j - 1 and j are neighbours, for j = 0 .. n (0 at both ends) */
static void link_strips(const feStrips *s, unsigned char *lk) {
  lk[0] = 0;
  for (int j = 1; j < s->n; j++) lk[j] = !s->brk[j];
  lk[s->n > 0 ? s->n : 0] = 0;
}

/* the parabola through strips j-1, j, j+1 at its vertex, the offset t of the vertex in strips
   (|t| <= 1/2); the strip's own value, t = 0, at an edge or where the three are not concave */
static inline double vertex(const feStrips *s, const unsigned char *lk, const double *pen, int j, double *t) {
  *t = 0;
  if (j < 0 || j >= s->n || !lk[j] || !lk[j + 1]) return j >= 0 && j < s->n ? pen[j] : 0;
  double a = pen[j - 1], b = pen[j], c = pen[j + 1], den = a - 2 * b + c;
  if (!(den < 0)) return b + 0.25 * fabs(a - c) + 0.125 * den;   // the higher end's (continuous at den = 0)
  double x = 0.5 * (a - c) / den;
  x = x > 0.5 ? 0.5 : (x < -0.5 ? -0.5 : x);
  *t = x;
  return b + 0.5 * x * (c - a) + 0.5 * x * x * den;
}

/* peak of the interpolated interpenetration at the deepest strip j: the vertex of the parabola
   through j-1, j, j+1 blended with the one centred on the neighbour it leans to, in proportion |t|
   (so that the peak value is continuous when two strips of a flat top swap as the deepest), and
   the longitudinal curvature interpolated to the vertex */
static double peak_value(const feStrips *s, const unsigned char *lk, const double *pen, int j, double *A) {
  double t, tk, P = vertex(s, lk, pen, j, &t);
  *A = s->A[j] + (t > 0 ? t * (s->A[j + 1] - s->A[j]) : -t * (s->A[j - 1] - s->A[j]));
  if (t == 0) return P;
  double Pk = vertex(s, lk, pen, t > 0 ? j + 1 : j - 1, &tk);
  return (1 - fabs(t)) * P + fabs(t) * Pk;
}

/* the lobes: local maxima with pen > 0, split at the lowest strip between neighbours */
static int find_lobes(const feStrips *s, const unsigned char *lk, const double *pen, Lobe *lb, double *saddle) {
  int nl = 0;
  for (int j = 0; j < s->n && nl < FE_STRIPS_NLOBE; j++) {
    if (!(pen[j] > 0)) continue;
    int up_l = !lk[j] || pen[j] >= pen[j - 1];
    int up_r = !lk[j + 1] || pen[j] > pen[j + 1];
    if (up_l && up_r) {
      lb[nl] = (Lobe){ .j = j };
      lb[nl].P = peak_value(s, lk, pen, j, &lb[nl].A);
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
      if (!cut && lk[m] && lk[m + 1]) {
        double a = pen[m - 1], b = pen[m], c = pen[m + 1], den = a - 2 * b + c;
        if (den > 0) {
          double t = 0.5 * (a - c) / den;
          t = t > 0.5 ? 0.5 : (t < -0.5 ? -0.5 : t);
          ys = t > 0 ? s->y[m] + t * (s->y[m + 1] - s->y[m]) : s->y[m] - t * (s->y[m - 1] - s->y[m]);
          lb[l].ts = t;
        }
      }
      lb[l].yhi = cut ? HUGE_VAL : ys;
    }
  }
  for (int l = 0; l < nl; l++) lb[l].ylo = l && lb[l - 1].yhi < HUGE_VAL ? lb[l - 1].yhi : -HUGE_VAL;
  // a lobe's peak no higher above its strip j than (pen_j - S)^2 / (pen_k - S), S the saddle to a
  // neighbour lobe and k that lobe's strip: a lobe dies when its strip and the saddle's tie (a flat
  // top running on to a higher neighbour), where the parabola through a steep flank and the flat
  // top overshoots the top by up to a quarter of the flank's step; capped, the dying lobe's peak
  // sinks to its strip, and the cap it puts on its neighbour grows without bound, as when it is gone
  for (int l = 0; l < nl; l++) {
    double pj = pen[lb[l].j], cap = HUGE_VAL;
    for (int side = 0; side < 2; side++) {
      int k = side ? l + 1 : l - 1;
      if (k < 0 || k >= nl) continue;
      double S = saddle[side ? l : l - 1], dk = pen[lb[k].j] - S;
      if (S > -HUGE_VAL && dk > 0) cap = fmin(cap, pj + (pj - S) * (pj - S) / dk);
    }
    if (lb[l].P > cap) lb[l].P = cap;
  }
  return nl;
}

/* smoothing through merges: a lobe sees a higher neighbour m's reference in proportion to how far
   the saddle S between them rises above m's reduced level T_m = (1 - eps_m) R_m, w =
   fe_stripsThrough(S, T_m, P): 0 while m's contact does not reach over the saddle (separate patches, each on
   its own peak), 1 once the saddle is halfway from that level to the lower peak (one patch). Against
   the lower lobe's own level, lobes whose saddle lay far below m's contact counted as merged, and
   the merged lobe lost its load as the wheel was pressed (the load fell with the approach) */
static void blend_references(Lobe *lb, int nl, const double *saddle) {
  int order[FE_STRIPS_NLOBE];
  double own[FE_STRIPS_NLOBE][3], Sd[FE_STRIPS_NLOBE];   // each lobe's own eps, B, A; saddle to its dom
  for (int l = 0; l < nl; l++) {
    order[l] = l;
    own[l][0] = lb[l].eps, own[l][1] = lb[l].B, own[l][2] = lb[l].A;
  }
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
      double w = fe_stripsThrough(S, (1 - lb[m].eps) * lb[m].R, l->P);
      if (l->P + (lb[m].R - l->P) * w > l->R) {
        l->R = l->P + (lb[m].R - l->P) * w;
        l->dom = m;
        l->w = w;
        Sd[order[i]] = S;
      }
    }
    // and its reduction factor, lateral curvature and its peak's longitudinal curvature in the same
    // proportion: one patch (w = 1) is one reduced interpenetration R_m - (R_m - pen) / eps_m over
    // both lobes, whatever the lower lobe's own width, and w = 0 its own solution (nothing is solved
    // again: continuous in w). Towards equal peaks the pair's values meet halfway: the higher lobe
    // takes the lower one's in proportion w phi, phi = (P - S) / (P_m - S) / 2 (0 as the lower lobe
    // dies into the saddle S, 1/2 at equal peaks), and the lower one the higher one's so mixed, so
    // that nothing jumps as the two peaks pass each other and swap roles
    if (l->dom >= 0) {
      Lobe *m = &lb[l->dom];
      double S = Sd[order[i]], span = m->P - S;
      double phi = span > 0 ? 0.5 * fmin(fmax((l->P - S) / span, 0), 1) : 0.5;
      double pair[3];
      for (int q = 0; q < 3; q++) pair[q] = own[l->dom][q] + phi * (own[order[i]][q] - own[l->dom][q]);
      l->eps += l->w * (pair[0] - l->eps);
      l->B += l->w * (pair[1] - l->B);
      l->A += l->w * (pair[2] - l->A);
      double mix = l->w * phi;
      m->eps += mix * (own[order[i]][0] - own[l->dom][0]);
      m->B += mix * (own[order[i]][1] - own[l->dom][1]);
      m->A += mix * (own[order[i]][2] - own[l->dom][2]);
    }
  }
}

/* the walk from strip j0 in direction dir, once per lobe: it reaches L strips before a window's
   edge, and rm[i] is the lowest pen of the strips j0 + dir .. j0 + (i + 1) dir, so that the first
   strip at or below a level is a bisection */
typedef struct {
  int j0, dir, L;
  double rm[FE_STRIPS_MAX];
} Walk;

static void walk_init(const unsigned char *lk, const double *pen, int j0, int dir, Walk *w) {
  w->j0 = j0;
  w->dir = dir;
  w->L = 0;
  double m = HUGE_VAL;
  for (int j = j0; dir > 0 ? lk[j + 1] : lk[j]; j += dir) {
    double p = pen[j + dir];
    if (p < m) m = p;          // a NaN never counts as at or below the level, as in the walk
    w->rm[w->L++] = m;
  }
}

/* lateral crossing of pen = T walking from the walk's strip j0 (interpolated), at most to the
   lobe's own edge strip `stop` (its saddle; -1: none), or the window's edge */
static inline double walk_crossing(const feStrips *s, const double *pen, const Walk *w, double T, int stop) {
  int S = (stop - w->j0) * w->dir, lim = S >= 0 && S < w->L ? S : w->L;
  int lo = 0, hi = lim;        // the first i < lim with rm[i] <= T, lim when none
  while (lo < hi) {
    int mid = (lo + hi) >> 1;
    if (w->rm[mid] <= T) hi = mid; else lo = mid + 1;
  }
  int j = w->j0 + lo * w->dir;
  if (lo < lim) {
    int k = j + w->dir;
    return s->y[j] + (s->y[k] - s->y[j]) * (pen[j] - T) / (pen[j] - pen[k]);
  }
  return lim == w->L ? s->y[j] + w->dir * 0.5 * s->w[j] : s->y[j];
}

/* the half-width of a lobe at the level T: to its saddle, or on through it into the neighbour in
   proportion to the saddle's weight (a shallow saddle is no edge: continuous as lobes merge); 0 when
   its deepest strip is not above T */
static double lobe_halfwidth(const feStrips *s, const double *pen, const Lobe *l, const Walk *right,
                             const Walk *left, double T, const double *sl, const double *sr, double pl, double pr) {
  if (!(pen[l->j] > T)) return 0;
  double yr = fmin(walk_crossing(s, pen, right, T, l->hi - 1), l->yhi);
  double yl = fmax(walk_crossing(s, pen, left, T, l->lo), l->ylo);
  double wr = sr ? fe_stripsThrough(*sr, T, fmin(l->P, pr)) : 0, wl = sl ? fe_stripsThrough(*sl, T, fmin(l->P, pl)) : 0;
  if (l->yhi < HUGE_VAL || wr > 0) {           // through the strip split, cut at the vertex
    double yf = walk_crossing(s, pen, right, T, -1);
    if (l->yhi < HUGE_VAL) yr = fmin(yf, l->yhi);
    if (wr > 0) yr += wr * (yf - yr);
  }
  if (l->ylo > -HUGE_VAL || wl > 0) {
    double yf = walk_crossing(s, pen, left, T, -1);
    if (l->ylo > -HUGE_VAL) yl = fmax(yf, l->ylo);
    if (wl > 0) yl += wl * (yf - yl);
  }
  return fmax(0.5 * (yr - yl), 0);
}

/* Hertz's eps of the lateral curvature B = e R / h^2 that a parabola with the lobe's half-width h at
   the level (1 - e) R would have, less e; *B that curvature (0: no width at that level) */
static double eps_residual(const feStrips *s, const double *pen, const feHertzTable *t, const Lobe *l,
                           const Walk *right, const Walk *left, double e, const double *sl, const double *sr,
                           double pl, double pr, double *B) {
  double h = lobe_halfwidth(s, pen, l, right, left, (1 - e) * l->R, sl, sr, pl, pr);
  *B = h > 0 ? e * l->R / (h * h) : 0;
  return (h > 0 ? fe_stripsEps(t, l->A, *B) : 0.02) - e;   // no width: the slender limit of eps
}

/* reduction factor of a lobe on its own peak (R = P): eps = B b^2 / R of the Hertz ellipse with the
   lobe's longitudinal curvature and B = eps R / h^2, h its half-width at the level (1 - eps) R. Two
   fixed-point steps from the tread's 0.55, the curvature B of the last step kept with its Hertz eps
   (a Hertz-consistent pair; exact in one step for a Hertzian gap, whose B does not depend on the
   level). Not iterated to a root: where the width runs on through a saddle as the level sinks, the
   map's slope exceeds 1 and it has several roots, between which a converged eps would jump as the
   pose changes; two steps are a continuous function of the pose. */
static void lobe_eps(const feStrips *s, const unsigned char *lk, const double *pen, const feHertzTable *t, Lobe *l, const double *sl,
                     const double *sr, double pl, double pr) {
  double B, e = 0.55;
  Walk right, left;
  walk_init(lk, pen, l->j, 1, &right);
  walk_init(lk, pen, l->j, -1, &left);
  for (int it = 0; it < 2; it++) e += eps_residual(s, pen, t, l, &right, &left, e, sl, sr, pl, pr, &B);
  l->eps = e;
  l->B = B;
}

/* force per unit width of a strip: the integral over x of min(p sqrt(1 - x^2/a^2), sigma); *pF
   (unless NULL) p dF/dp, the integral of the pressure over the uncapped part (F, elastic). Capped,
   with u = sigma / p and t = sqrt(1 - u^2) (the capped half-width over a): F = 2 a (t sigma + p c),
   p dF/dp = 2 a p c, c = pi/4 - (t u + asin t) / 2, asin t = atan(t / u) */
static double strip_force(double p, double a, double sigma, double *pF) {
  if (!(sigma > 0) || p <= sigma) {
    double F = 0.5 * M_PI * p * a;
    if (pF) *pF = F;
    return F;
  }
  double u = sigma / p, t = sqrt(1 - u * u), c = 0.25 * M_PI - 0.5 * (t * u + fe_arctan(t / u));
  if (pF) *pF = 2 * a * p * c;
  return 2 * a * (t * sigma + p * c);
}

static double strip_load(double p, double a, double sigma) { return strip_force(p, a, sigma, NULL); }

/* the edge of a patch between strip j (inside) and its neighbour in direction dir */
static double edge(const feStrips *s, const unsigned char *lk, const double *d, int j, int dir) {
  int k = j + dir;
  if (!(dir > 0 ? lk[k] : lk[j])) return s->y[j] + dir * 0.5 * s->w[j];
  return s->y[j] + (s->y[k] - s->y[j]) * d[j] / (d[j] - d[k]);
}

static void patch_sums(const feStrips *s, feStripsNormal *o, feStripPatch *p, double sigma) {
  double N = 0, area = 0, pm = 0, am = 0, yc = 0, u = 0, sw = 0, de = 0, r = 0, dm = 0, fl[FE_STRIPS_MAX];
  for (int j = p->j0; j < p->j1; j++) {
    double f = fl[j] = strip_load(o->p[j], o->a[j], sigma) * s->w[j];
    N += f;
    area += 2 * o->a[j] * s->w[j];
    double pj = sigma > 0 && !(o->p[j] < sigma) ? sigma : o->p[j];   // fmax, fmin as ternaries (libm
    pm = pj > pm ? pj : pm;                                          // calls otherwise), NaN-alike
    am = o->a[j] > am ? o->a[j] : am;
    dm = o->d[j] > dm ? o->d[j] : dm;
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
  p->b = 0.5 * (edge(s, o->lk, o->d, p->j1 - 1, 1) - edge(s, o->lk, o->d, p->j0, -1));
  double iN = N > 0 ? 1 / N : 0;
  p->yc = yc * iN;
  p->u_rail = u * iN;
  p->s_wheel = sw * iN;
  p->delta = de * iN;
  p->r = r * iN;
  p->kn = dm > 0 ? 1.5 * N / dm : 0;   // Hertz's dN/d(delta) = 3 N / (2 delta) at the deepest strip
  // the second moments of the load: a strip's semi-elliptic load along x has x^2 / 4 of its a^2
  // (its plastic cap ignored), its width w^2 / 12 across; an ellipse's load a^2 / 5 and b^2 / 5
  double mx = 0, my = 0;
  for (int j = p->j0; j < p->j1; j++) {
    double f = fl[j], dy = s->y[j] - p->yc;
    mx += f * 0.25 * o->a[j] * o->a[j];
    my += f * (dy * dy + s->w[j] * s->w[j] / 12);
  }
  p->ae = sqrt(5 * mx * iN);
  p->be = sqrt(5 * my * iN);
}

/* strip j's reduced penetration d = R - (R - pen) / eps, half-length sqrt((1 - eps) d / A_j) and
   peak pressure C sqrt((A_j + B) d) on lobe l, or on lobe l and the neighbour lobe nb (NULL: none)
   blended in proportion f to nb */
static inline void strip_normal(const feStrips *s, const double *pen, const Lobe *l, const Lobe *nb, double f, int j,
                         feStripsNormal *o) {
  double R = l->R, eps = l->eps, B = l->B, C = l->C;
  if (nb && f > 0) {
    R += f * (nb->R - R);
    eps += f * (nb->eps - eps);
    B += f * (nb->B - B);
    C += f * (nb->C - C);
  }
  double d = R - (R - pen[j]) / eps;
  o->d[j] = d;
  o->a[j] = o->p[j] = 0;
  if (!(d > 0) || !(C > 0) || !(B > 0)) return;
  o->a[j] = sqrt((1 - eps) * d / s->A[j]);
  o->p[j] = C * sqrt((s->A[j] + B) * d);
}

/* what a solution's loaded strips sum to without the patches' other sums (the serial spring's
   intermediate solutions): the load N, the held slope -dN/dx (strip_slope's) and the deepest reduced
   penetration D */
typedef struct { double N, S, D; } LoadSums;

/* a strip's share of -dN/dx of a solution with every penetration lowered by x, the lobes'
   references, reductions and curvatures held (summed over the loaded strips: the held slope S of
   the serial spring): each strip's reduced penetration d falls by x, its half-length and peak
   pressure go as sqrt(d), so that its load per unit width F(d) has dF/dd = (F + p dF/dp) / (2 d),
   p dF/dp the integral of the pressure over the uncapped part of the strip (F / d, elastic). Exact
   for a Hertzian gap (1.5 N / D: the sum of the strips' loads over their mean reduced penetration) */
static double strip_slope(double F, double pF, double d) { return (F + pF) / (2 * d); }

/* the normal problem with every penetration lowered by shift + (shift_j or 0); full: every patch's
   sums (patch_sums), else only their loads and *ls */
static int solve_shift(const feStrips *s, double shift, const double *shift_j, const feHertzTable *t, double Estar,
                       double sigma_max, feStripsNormal *o, int full, LoadSums *ls, int linked) {
  double pen[FE_STRIPS_MAX], saddle[FE_STRIPS_NLOBE];
  Lobe lb[FE_STRIPS_NLOBE];
  o->npatch = 0;
  o->sigma = sigma_max > 0 ? sigma_max : 0;
  for (int j = 0; j < s->n; j++) {
    pen[j] = s->pen[j] - shift - (shift_j ? shift_j[j] : 0);
    o->d[j] = o->a[j] = o->p[j] = 0;
    o->patch[j] = -1;
  }
  if (!linked) link_strips(s, o->lk);   // else o->lk holds s's already
  const unsigned char *lk = o->lk;
  int nl = find_lobes(s, lk, pen, lb, saddle);
  for (int l = 0; l < nl; l++) {   // each lobe on its own peak, then on its blended reference
    lb[l].R = lb[l].P;
    lobe_eps(s, lk, pen, t, &lb[l], l > 0 ? &saddle[l - 1] : NULL, l + 1 < nl ? &saddle[l] : NULL,
             l > 0 ? lb[l - 1].P : 0, l + 1 < nl ? lb[l + 1].P : 0);
  }
  blend_references(lb, nl, saddle);
  for (int l = 0; l < nl; l++) {   // every lobe's strips get their reduced penetration (the edges)
    // Hertz's peak pressure p0 = E* sqrt((A + B) d / fd) fn with the shape factors of the lobe's
    // curvature ratio (one table lookup per lobe): C = p0 / sqrt((A + B) d) at its peak strip
    feHertz h;
    double Al = lb[l].A;
    lb[l].C = 0;
    if (lb[l].B > 0 && fe_hertzApproachTab(t, Al, lb[l].B, Estar, lb[l].R, &h) == FE_HERTZ_OK)
      lb[l].C = h.p0 / sqrt((Al + lb[l].B) * lb[l].R);
    for (int j = lb[l].lo; j < lb[l].hi; j++) strip_normal(s, pen, &lb[l], NULL, 0, j, o);
  }
  // the strip at a saddle (the first of lobe l + 1) lies on both sides of the saddle's vertex:
  // (1/2 + ts) of it on lobe l's side, whose reference, reduction and curvatures it takes in that
  // proportion, so that nothing jumps as the lowest strip moves on (at the swap ts = +-1/2)
  for (int l = 0; l + 1 < nl; l++)
    if (lb[l].yhi < HUGE_VAL) strip_normal(s, pen, &lb[l + 1], &lb[l], 0.5 + lb[l].ts, lb[l].hi, o);
  for (int j = 0; j < s->n;) {   // patches: runs of neighbouring strips in contact
    if (!(o->a[j] > 0)) { j++; continue; }
    int j1 = j + 1;
    while (j1 < s->n && lk[j1] && o->a[j1] > 0) j1++;
    if (o->npatch < FE_STRIPS_NPATCH) {
      feStripPatch *p = &o->patch_[o->npatch++];
      *p = (feStripPatch){ .j0 = j, .j1 = j1 };
      if (full) patch_sums(s, o, p, sigma_max);
      else
        for (int q = j; q < j1; q++) {
          double pF, F = strip_force(o->p[q], o->a[q], o->sigma, &pF);
          o->patch[q] = (int)(p - o->patch_);
          p->N += F * s->w[q];
          ls->S += s->w[q] * strip_slope(F, pF, o->d[q]);
          ls->D = o->d[q] > ls->D ? o->d[q] : ls->D;
        }
      double e = 0;
      for (int l = 0; l < nl; l++)
        if (lb[l].j >= j && lb[l].j < j1 && lb[l].eps > e) e = lb[l].eps;
      p->eps = e;
    }
    j = j1;
  }
  if (!full)
    for (int k = 0; k < o->npatch; k++) ls->N += o->patch_[k].N;
  return o->npatch;
}

int fe_stripsSolve(const feStrips *s, double shift, const feHertzTable *t, double Estar, double sigma_max,
                   feStripsNormal *o) {
  return solve_shift(s, shift, NULL, t, Estar, sigma_max, o, 1, NULL, 0);
}

int fe_stripsSolveShift(const feStrips *s, const double *shift, const feHertzTable *t, double Estar,
                        double sigma_max, feStripsNormal *o) {
  return solve_shift(s, 0, shift, t, Estar, sigma_max, o, 1, NULL, 0);
}

/* ---------------------------------------------------------------- strips from the profiles */

typedef struct {              // the pose of a wheel over its rail, for the gaps across the strips
  const feProfile *wheel, *rail;
  double c, sn, ut;           // cos, sin of the wheel's roll relative to the rail, tape point on the rail
  double dz;                  // vertical displacement of the wheel [m]
  double slo, shi, ulo, uhi;  // extents of the two profiles
  double r0;
  double se, ze, z1e;         // the wheel profile's last evaluation: position, height, slope
  int has_e;
} Pose;

static Pose make_pose(const feWheelRail *g, int side, double dy, double dphi, double dz) {
  double th = side ? -dphi : dphi;
  Pose p = { g->spec.wheel[side], g->spec.rail[side], cos(th), sin(th), g->u_tape[side] + (side ? -dy : dy), dz,
             0, 0, 0, 0, g->r0[side], 0, 0, 0, 0 };
  p.slo = fe_profileYmin(p.wheel);
  p.shi = fe_profileYmax(p.wheel);
  p.ulo = fe_profileYmin(p.rail);
  p.uhi = fe_profileYmax(p.rail);
  return p;
}

/* the wheel point above rail position u: its profile position *s (from *s, the neighbour's) and
   height zw (returned) */
static inline double wheel_point(Pose *p, double u, double *s) {
  double sw = *s, zw = 0, zw1 = 0;
  if (!(sw > p->slo && sw < p->shi)) sw = u - p->ut;
  else if (p->has_e && fabs(sw - p->se) < 1e-6)   // the neighbour's point: its first step from the
    sw = p->se - (p->ut + p->se * p->c - p->ze * p->sn - u) / (p->c - p->z1e * p->sn);   // values there
  // p.ut + s c - zw(s) sn = u by Newton from a neighbour's guess, to convergence: a result that
  // depended on the guess would change with the march's starting strip. A step below 0.1 um leaves
  // an error of zw'' ds^2 / 2 < 1e-12 m in the height (taken to first order at the last point), so
  // that a strip from its neighbour's step costs one evaluation of the profile
  for (int it = 0; it < 8; it++) {
    zw = fe_profileEval(p->wheel, sw, &zw1, NULL);
    p->se = sw;
    p->ze = zw;
    p->z1e = zw1;
    p->has_e = 1;
    double ds = (p->ut + sw * p->c - zw * p->sn - u) / (p->c - zw1 * p->sn);
    sw -= ds;
    zw -= zw1 * ds;
    if (fabs(ds) < 1e-7) break;
  }
  *s = sw;
  return zw;
}

/* the gap at rail position u of the wheel point (sw, zw) above it, vertical; *dr, *cd the rail's
   slope there and its cosine (the gap times cd is normal to the rail) */
static inline double gap_at(const Pose *p, double u, double sw, double zw, double *dr, double *cd) {
  double zr = fe_profileEval(p->rail, u, dr, NULL);
  *cd = 1 / sqrt(1 + *dr * *dr);
  int inside = sw > p->slo && sw < p->shi && u > p->ulo && u < p->uhi;
  return inside ? sw * p->sn + zw * p->c + p->dz - zr : 1.0;
}

/* the penetration normal to the rail at rail position u (the wheel point from *s), as strip_at's */
static double pen_at(Pose *p, double u, double *s) {
  double zw = wheel_point(p, u, s), dr, cd, gap = gap_at(p, u, *s, zw, &dr, &cd);
  return -gap * cd;
}

/* strip j at rail position u: the wheel point above u (Newton from *s, the neighbour's), the vertical
   gap made normal with the rail's slope, width du along the surface */
static void strip_at(Pose *p, double u, double du, double *s, feStrips *st, int j) {
  double zw = wheel_point(p, u, s), sw = *s, dr, cd, gap = gap_at(p, u, sw, zw, &dr, &cd);
  st->u[j] = u;
  st->s[j] = sw;
  st->delta[j] = fe_arctan(dr);
  st->r[j] = p->r0 - zw;
  st->pen[j] = -gap * cd;
  st->w[j] = du / cd;
  st->A[j] = 0.5 * cd / st->r[j];
}

#ifndef FE_STRIPS_STOP
#define FE_STRIPS_STOP 0.5     // a march stops below this share of a zone's reduced level
#endif
#ifndef FE_STRIPS_ACROSS
#define FE_STRIPS_ACROSS 7     // strips across the half-width of a zone's overlap
#endif

/* how much wider (f > 1) or narrower the overlap around a zone is than the parabola of its lateral
   curvature says: the penetration P0 at the zone and P1 at the parabola's edge u1 = u0 + dir H (on
   the profiles, as the strips take it; u1 kept inside the rail profile, h = |u1 - u0| <= H), f = (h /
   H) sqrt(P0 / (P0 - P1)), the half-width of the parabola through the two over H; 1/2 .. 4 (a
   conformal tread's flat gap is several times wider than its curvature at one point: 24 mm across
   for an 8 mm parabola). Continuous in the pose: a probe beyond the rail's end saw no contact there,
   and the width of a flange contact near the gauge corner jumped by 9 % */
static double probe_factor(Pose *p, double u0, double s0, double P0, double H, int dir) {
  if (!(P0 > 0) || !(H > 0)) return 0.5;
  double u1 = fmin(fmax(u0 + dir * H, p->ulo + 1e-6), p->uhi - 1e-6), h = fabs(u1 - u0);
  double s = s0 + (u1 - u0), P1 = pen_at(p, u1, &s);
  P1 = fmin(P1, 0.9375 * P0);                   // f <= 4
  return fmin(fmax(h / H * sqrt(P0 / (P0 - P1)), 0.5), 4);
}

/* the strip width a zone asks for: sqrt(eps) h / 7, about fourteen across its patch, h its overlap's
   half-width: its lateral curvature's sqrt(pen / B) widened (or narrowed) by the gap on the
   profiles either side (probe_factor); *wt its weight among the zones, pen^(3/2) B / (A + B), as its
   Hertz load grows, times its share of the table's blend (a zone fading in between the nodes enters
   as it fades in; before, the width stepped by 1.3 % as one appeared by a flange contact): it vanishes as a zone is born at an inflection of the gap (B = 0 there, its
   rigid half-width unbounded), and a zone born anywhere enters the harmonic mean of the widths as
   wt / du ~ pen, smoothly (with a weight ~ pen its share grew as sqrt(pen): a zone born on the flange
   changed the width by 12 % within 50 nm). Every term continuous in the pose. *stop: FE_STRIPS_STOP
   of its reduced level; *Ae, *Be, *Pz: the curvatures of its Hertz law at that width and the
   profiles' penetration Pz there (0: none) */
static double zone_width(Pose *p, const feZone *z, double dz, const feHertzTable *t, double *pen, double *wt,
                         double *stop, double *Ae, double *Be, double *Pz) {
  *pen = -(z->gap + dz);
  *wt = 0;
  *stop = 0;
  *Ae = *Be = *Pz = 0;
  if (!(*pen > 0)) return 0;
  double cd = cos(z->delta), A = 0.5 * cd / z->r, B0 = 0.5 * (z->k_wheel + z->k_rail), B = fmax(B0, 1e-3 * A);
  double H = fmin(sqrt(*pen * cd / B), 0.03);   // along the surface; across the rail's u: H cos(delta)
  *wt = B0 > 0 ? *pen * sqrt(*pen) * B0 / (A + B0) * z->weight : 0;
  double s = z->s_wheel, P0 = pen_at(p, z->u_rail, &s);
  double f = 0.5 * (probe_factor(p, z->u_rail, s, P0, H * cd, 1) + probe_factor(p, z->u_rail, s, P0, H * cd, -1));
  H *= f;
  B /= f * f;
  double e = fe_stripsEps(t, A, B);
  *stop = P0 > 0 ? FE_STRIPS_STOP * (1 - e) * P0 : 0;
  *Ae = A, *Be = B, *Pz = P0;
  return fmax(sqrt(e) * H * cd / FE_STRIPS_ACROSS, 1e-6);
}

/* the extent [lo, hi] on the rail's u of the overlap around u0 (wheel point s0), marched on a fixed
   coarse grid of step h and the ends interpolated where the penetration changes sign: continuous
   in the pose, whatever the zones */
static void overlap_extent(Pose *p, double u0, double s0, double h, double *lo, double *hi) {
  double s1 = s0, p0 = pen_at(p, u0, &s1);   // the same start both ways
  for (int dir = -1; dir <= 1; dir += 2) {
    double sw = s1, prev = p0, u = u0;
    double end = u0;
    if (prev > 0)
      for (int k = 1; k < 200; k++) {
        double un = h * (floor(u0 / h) + (dir > 0 ? k : 1 - k));
        double pn = pen_at(p, un, &sw);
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
  Pose p = make_pose(g, side, dy, dphi, dz);
  // the marches end below half the lowest of the zones' reduced levels: a lobe's width is measured
  // at its own level through its saddles into its neighbours' strips, so no march may end above a
  // level some lobe measures at (a flange zone's own level cut the strips a tread lobe's width ran
  // on into: its eps jumped as the last strip passed that level)
  // the width: the zones' widths weighted by their overlap and curvature, so that it changes
  // continuously as zones come and go (a harmonic mean: the narrowest patch sets it); the zones'
  // Hertz laws for the serial spring's start (their curvatures: series_start solves them)
  double stop_all = HUGE_VAL;
  s->nz = 0;
  for (int i = 0; i < nall; i++) {
    double Ae, Be, Pz, stop, wt = 0, du = zone_width(&p, &all[i], dz, t, &pen[i], &wt, &stop, &Ae, &Be, &Pz);
    if (pen[i] > 0 && stop < stop_all) stop_all = stop;
    if (Pz > 0 && all[i].weight > 0 && s->nz < FE_STRIPS_NLOBE) {
      s->zA[s->nz] = Ae, s->zB[s->nz] = Be, s->zP[s->nz] = Pz, s->zW[s->nz++] = all[i].weight;
    }
    if (du > 0 && wt > 0) { wsum += wt; dsum += wt / du; usum += wt * all[i].u_rail; }
  }
  if (!(wsum > 0)) return 0;
  if (!(stop_all < HUGE_VAL)) stop_all = 0;
  feStrips scratch, *sc = &scratch;
  // the real extent of the overlaps (union over the zones) sets the width so that the strips fit
  // in the fixed arrays: 0.8 FE_STRIPS_MAX across them at most
  double span = 0, hc = 4e-3;
  int nx = 0;
  for (int i = 0; i < nall; i++) {
    if (!(pen[i] > 0)) continue;
    // a zone whose two nearest grid points lie inside an extent already found marches the same
    // grid points out to the same ends: nothing to add
    double f0 = floor(all[i].u_rail / hc), g0 = hc * (f0 + 0), g1 = hc * (f0 + 1);
    int inside = 0;
    for (int q = 0; q < nx; q++) inside |= g0 > lo[q] && g1 < hi[q];
    if (inside) continue;
    double a, b;
    overlap_extent(&p, all[i].u_rail, all[i].s_wheel, hc, &a, &b);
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
  // strip below stop_all (the strips beyond carry no load, and a flange contact's patch covers half
  // its overlap; the grid moves with du only, so strips never jump); each march a segment of
  // scratch (the left ones reversed), then the segments in order of position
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
        if (!(sc->pen[nsc - 1] > stop_all)) break;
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

/* a first lowering for the serial spring: elastic, the zones' Hertz laws at the widths their overlaps
   have on the profiles, in series with ks (on the bench's conformal tread 3.16 full solutions a wheel
   against 3.56 from the deepest strip's law); plastic (3.09 against 3.36 from the zones: their elastic
   laws overrate a capped load more), or strips laid by hand (no zones): Hertz's law K (P - x)^1.5 on
   the deepest strip's peak P, its longitudinal curvature and the lateral one of the parabola through
   it and its neighbours (0: no peak with neighbours, or no curvature) */
static double series_start(const feStrips *s, const feHertzTable *t, double ks, double Estar, int elastic) {
  if (s->nz > 0 && elastic) {   // the zones' Hertz laws at their probed widths (fe_stripsLay), in series with ks
    double K[FE_STRIPS_NLOBE];   // N = E* K (P - x)^(3/2), weighted by the zone's share of the blend
    int nk = 0;
    for (int i = 0; i < s->nz; i++) {
      feHertz h;
      double P = s->zP[i], k = 0;
      if (fe_hertzApproachTab(t, s->zA[i], s->zB[i], 1.0, P, &h) == FE_HERTZ_OK) k = h.N / (P * sqrt(P)) * s->zW[i];
      K[i] = k;
      nk += k > 0;
    }
    double x = 0;
    for (int it = 0; nk && it < 40; it++) {
      double N = 0, dN = 0;
      for (int i = 0; i < s->nz; i++) {
        double d = s->zP[i] - x;
        if (!(K[i] > 0) || !(d > 0)) continue;
        N += Estar * K[i] * d * sqrt(d);
        dN += 1.5 * Estar * K[i] * sqrt(d);
      }
      double f = ks * x - N, dx = -f / (ks + dN);
      x += dx;
      if (fabs(dx) <= 1e-12 * (fabs(x) + 1e-9)) break;
    }
    if (x > 0) return x;
  }
  int jp = -1;
  for (int j = 0; j < s->n; j++)
    if (jp < 0 || s->pen[j] > s->pen[jp]) jp = j;
  if (jp < 1 || jp + 1 >= s->n || s->brk[jp] || s->brk[jp + 1] || !(s->pen[jp] > 0)) return 0;
  double y0 = s->y[jp - 1], y1 = s->y[jp], y2 = s->y[jp + 1], P = s->pen[jp];
  double s01 = (s->pen[jp] - s->pen[jp - 1]) / (y1 - y0), s12 = (s->pen[jp + 1] - s->pen[jp]) / (y2 - y1);
  double B = -(s12 - s01) / (y2 - y0);   // pen ~ P - B (y - yc)^2
  feHertz h;
  if (!(B > 0) || fe_hertzApproachTab(t, s->A[jp], B, Estar, P, &h) != FE_HERTZ_OK || !(h.N > 0)) return 0;
  double x = 0;
  for (int it = 0; it < 30; it++) {
    double q = 1 - x / P, f = ks * x - h.N * q * sqrt(q), df = ks + 1.5 * h.N * sqrt(q) / P, dx = -f / df;
    x += dx;
    if (x > P) x = P;
    if (fabs(dx) <= 1e-12 * P) break;
  }
  return x > 0 && x < P ? x : 0;
}

/* the solution o with every reduced penetration lowered by y, the lobes' references, reductions
   and curvatures held (each strip's half-length and peak pressure as sqrt(d)), its patches' sums again */
static void held_lower(const feStrips *s, feStripsNormal *o, double y) {
  for (int j = 0; j < s->n; j++) {
    double d = o->d[j];
    if (!(d > 0) || !(o->a[j] > 0) || o->patch[j] < 0) continue;
    double q = (d - y) / d, sq = q > 0 ? sqrt(q) : 0;
    o->d[j] = d - y;
    o->a[j] *= sq;
    o->p[j] *= sq;
  }
  for (int k = 0; k < o->npatch; k++) patch_sums(s, o, &o->patch_[k], o->sigma);
}

#ifndef FE_STRIPS_HELD_TOL
#define FE_STRIPS_HELD_TOL 1e-5   // residual of the serial spring below which the last step is held
#endif

/* the last step of the serial spring without a new solution: the load N_t = ks (x + y) on the
   linear model N0 - Se y (Se the held slope S scaled by the secant's ratio), reached by lowering the
   strips of the solution held by (N0 - N_t) / S (exact for elastic strips, whose held load is
   linear in the lowering while none leaves); 0 (nothing changed) where a strip would leave its
   patch, whose sums would then need the full solution */
static int held_step(const feStrips *s, double ks, double x, double N0, double S, double Se, feStripsNormal *o) {
  if (!(S > 0)) return 0;
  double y = (N0 - ks * x) / (ks + Se), yh = (N0 - ks * (x + y)) / S;
  for (int j = 0; j < s->n; j++)
    if (o->d[j] > 0 && o->a[j] > 0 && o->patch[j] >= 0 && !(o->d[j] - yh > 0)) return 0;
  held_lower(s, o, yh);
  return 1;
}

int fe_stripsSolveSeries(const feStrips *s, double ks, const feHertzTable *t, double Estar, double sigma_max,
                         feStripsNormal *o) {
  // one serial spring for the wheel's strips: every penetration lowered by x with ks x = N(x), the
  // root of the increasing f(x) = ks x - N(x), until ks x = N(x) to 1e-8 N: the result is the root,
  // not the path to it (the unloaded solution at x = 0 may hold strips at a saddle that the loaded
  // one does not, and a fixed number of passes would carry their birth into the result). Each step
  // from the last full solution by Newton on N0 (1 - y / D)^m, a Hertz-like law with its own
  // exponent: zero where the deepest strip (reduced penetration D) leaves, m = S D / N0 fitted to the
  // slope S = -dN/dx with the lobes' reductions held (strip_slope, exact for a Hertzian gap: m =
  // 3/2), after the first solution scaled by the ratio of the last two solutions' secant to their
  // held slopes (the reductions change with the level). Kept inside the bracket of the root the
  // solutions found (a secant through its ends otherwise). The first solution at Hertz's serial
  // root on the deepest strip (series_start), from x = 0 where that leaves no contact
  double x = series_start(s, t, ks, Estar, !(sigma_max > 0)), lo = 0, hi = HUGE_VAL, flo = -HUGE_VAL, fhi = 0, xp = 0, Np = 0, Sp = 0;
  double rp = HUGE_VAL;   // the last pass's residual
  LoadSums ls = { 0, 0, 0 };
  link_strips(s, o->lk);   // once for all the solutions
  solve_shift(s, x, NULL, t, Estar, sigma_max, o, 0, &ls, 1);
  for (int pass = 0; pass < 12; pass++) {
    double N0 = ls.N, D = ls.D;
    if ((!(N0 > 0) || !(D > 0)) && x > 0) {   // the start beyond the overlap: from x = 0
      hi = x;
      fhi = ks * x;
      x = 0;
      pass--;
      ls = (LoadSums){ 0, 0, 0 };
      solve_shift(s, 0, NULL, t, Estar, sigma_max, o, 0, &ls, 1);
      continue;
    }
    if (!(N0 > 0) || !(D > 0)) break;
    double r = ks * x - N0;
    if ((pass || x > 0) && fabs(r) <= 1e-8 * N0) break;   // converged
    if (r < 0) { lo = x; flo = r; } else { hi = x; fhi = r; }
    double S = ls.S, Se = S;
    if (pass && x != xp && S + Sp > 0) {
      double c = (Np - N0) / (x - xp) / (0.5 * (S + Sp));
      if (c > 0.2 && c < 5) Se = c * S;
    }
    // close to the root the last step is taken on the held solution: its error is the secant's
    // (the second order of a step below 1e-5 of the load), far below the 1e-8 asked
    if (pass && fabs(r) <= FE_STRIPS_HELD_TOL * N0 && held_step(s, ks, x, N0, S, Se, o)) return o->npatch;
    double m = Se * D / N0;
    if (!(m > 0.5 && m < 5)) m = 1.5;
    double y = -r / (ks + m * N0 / D);   // from the linear step
    if (!(y < D)) y = 0.5 * D;
    xp = x;
    Np = N0;
    Sp = S;
    for (int it = 0; it < 30; it++) {
      double q = 1 - y / D, qm = pow(q, m - 1), f = ks * (x + y) - N0 * q * qm, df = ks + m * N0 * qm / D;
      double dy = -f / df;
      y += dy;
      if (y > D) y = D;
      if (fabs(dy) <= 1e-12 * D) break;
    }
    double xn = x + y;
    // a step that did not halve the residual is no Newton step (the local slope far from the held
    // one's: a patch being born): the secant through the bracket's ends instead, so that the passes
    // cannot swing between two points either side of the root
    int slow = fabs(r) > 0.5 * rp && hi < HUGE_VAL && flo > -HUGE_VAL;
    rp = fabs(r);
    if (slow || !(xn > lo && xn < hi))
      xn = hi == HUGE_VAL ? x + y : flo > -HUGE_VAL ? lo - flo * (hi - lo) / (fhi - flo) : 0.5 * (lo + hi);
    x = xn;
    ls = (LoadSums){ 0, 0, 0 };
    solve_shift(s, x, NULL, t, Estar, sigma_max, o, 0, &ls, 1);
  }
  for (int k = 0; k < o->npatch; k++) patch_sums(s, o, &o->patch_[k], o->sigma);   // the last solution's sums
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

/* the cells of a strip, the same for every strip of a patch: the step's share hf (half the first),
   the positions cs where the rigid slip is taken and cc of the cell centres (in half-lengths from the
   leading edge), and the elliptic pressure shape sqrt(1 - cc^2) there; tabulated up to
   FE_FASTSIM_NMAX cells, beyond computed in place */
typedef struct {
  int nx;
  double hf[FE_FASTSIM_NMAX], cs[FE_FASTSIM_NMAX], cc[FE_FASTSIM_NMAX], sq[FE_FASTSIM_NMAX];
} Cells;

static void cell_at(int i, int nx, double *hf, double *cs, double *cc, double *sq) {
  *hf = i ? 1.0 : 0.5;
  *cs = 1.0 - (i ? 2.0 * i : 0.5) / nx;
  *cc = 1.0 - (2.0 * i + 1.0) / nx;
  *sq = sqrt(1 - *cc * *cc);
}

static void cells_init(int nx, Cells *c) {
  c->nx = nx;
  for (int i = 0; i < nx && i < FE_FASTSIM_NMAX; i++) cell_at(i, nx, &c->hf[i], &c->cs[i], &c->cc[i], &c->sq[i]);
}

/* FASTSIM along strip j (half-length aj, peak pressure pj, lateral offset yy from the force
   centre): traction marched from the leading edge, bound mu p (capped at sigma); adds the strip's
   force and moment per unit width, returns its slipping cells */
static int strip_fastsim(double aj, double pj, double yy, double dxi, double sigma, const double L[3],
                         const feCreepInput *in, const Cells *cl, double f[3]) {
  int nx = cl->nx;
  double dx = 2 * aj / nx, gx = dx * ((in->xi + dxi) / L[0]), g0 = dx * in->eta / L[1];
  double g1 = dx * aj * in->phi / L[2], px = 0, py = 0;
  double mp = in->mu * pj, ms = in->mu * sigma, f0 = f[0], f1 = f[1], f2 = f[2];
  int nslip = 0;
  for (int i = 0; i < nx; i++) {
    double hf, cs, cc, sq;
    if (i < FE_FASTSIM_NMAX) { hf = cl->hf[i]; cs = cl->cs[i]; cc = cl->cc[i]; sq = cl->sq[i]; }
    else cell_at(i, nx, &hf, &cs, &cc, &sq);
    double qx = px - hf * gx, qy = py - hf * (g0 + cs * g1);
    double bb = mp * sq;
    if (sigma > 0 && bb > ms) bb = ms;
    double q2 = qx * qx + qy * qy;
    if (q2 > bb * bb) {
      double sc = bb / sqrt(q2);
      qx *= sc;
      qy *= sc;
      nslip++;
    }
    f0 += dx * qx;
    f1 += dx * qy;
    f2 += dx * (cc * aj * qy - yy * qx);
    px = qx;
    py = qy;
  }
  f[0] = f0;
  f[1] = f1;
  f[2] = f2;
  return nslip;
}

/* one saturation per strip: the linear (adhesion) strip forces of FASTSIM's flexibilities,
   -2 a^2 (xi - phi y)/L1 and -2 a^2 eta/L2 - 2 a^3 phi/(3 L3) per unit width, their resultant
   reduced as Shen, Hedrick & Elkins do, but by the strip's own law rather than the ellipse's cubic:
   FASTSIM along one strip under a creep of one direction, traction (a - x) s / L from the leading
   edge up to the bound mu p sqrt(1 - x^2/a^2), is in closed form F / (mu N) = (2/pi) (atan k +
   k / (1 + k^2)), k = pi x / 4 with x the linear force over mu N (slip from x = a (k^2 - 1) /
   (k^2 + 1) to the trailing edge: adhesion share 1 / (1 + k^2)) */
static double strip_saturated(double aj, double nj, double yy, double dxi, const double L[3], const feCreepInput *in,
                              double f[3]) {
  double a2 = aj * aj, fx = -2 * a2 * (in->xi + dxi) / L[0];
  double fy = -2 * a2 * in->eta / L[1] - 2 * a2 * aj * in->phi / (3 * L[2]);
  double F = sqrt(fx * fx + fy * fy), muN = in->mu * nj;
  if (!(F > 0)) return 1;
  double k = muN > 0 ? 0.25 * M_PI * F / muN : HUGE_VAL, k2 = k * k;
  double e = k < 1e150 ? 0.5 * (fe_arctan(k) + k / (1 + k2)) / k : 0.5 * M_PI / k;   // F_sat / F
  f[0] += e * fx;
  f[1] += e * fy;
  f[2] += e * (-yy * fx);
  return 1 / (1 + k2);   // adhesion share of the strip
}

/* the forward-rolling problem of fe_stripsCreep */
static void strips_forward(const feStrips *s, const feStripsNormal *nrm, const feStripPatch *p,
                           const feCreepInput *in, const feKalkerCoef *kc, int fast, const double *dxi,
                           feCreepResult *out, double *adh) {
  double L[3];
  flexibilities(in, kc, p->N, L);
  double sigma = nrm->sigma;
  int nx = in->nx > 0 ? in->nx : FE_FASTSIM_NX, nslip = 0, ncell = 0;
  Cells cl;
  if (!fast) cells_init(nx, &cl);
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
      int ns = strip_fastsim(nrm->a[j], nrm->p[j], yy, dx_j, sigma, L, in, &cl, f);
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
