/* The multi-Hertzian contact from strips (see contact_mhstrips.h and doc/theory.md): main strips
   stepped from the tables' zones to the maxima of the normal interpenetration, secondary strips
   marched to the edges of each reduced patch by secants, the merge of a lower zone into a higher
   neighbour, the Hertz ellipses on one serial spring (their pressure optionally capped at
   sigma_max), and the force-weighted positions. Fixed arrays, no allocation. */
#include "contact_mhstrips.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "contact_stripes.h"
#include "fastmath.h"
#include "profile.h"


typedef struct {          // one zone on its strips
  double u0, cd;          // main strip's rail position [m], cosine of its contact angle
  double zr0;             // the rail's height there [m]
  double rk;              // the rail's knots per metre of arc there [1/m]
  double P, A;            // its rigid penetration [m] and longitudinal curvature [1/m]
  double P0;              // the penetration before a merge lowers it [m]
  double Bs[2];           // secant lateral curvatures towards -u, +u [1/m]
  double h[2];            // half-widths of the reduced patch towards -u, +u [m]
  double ys[2];           // along-surface distances of the last secondary strips [m]
  double yp[2], pp[2];    // the previous ones and their penetrations (yp 0: none yet)
  double cu[2];           // rail's u per distance along the surface towards each side [-]
  double dep[2];          // depths of the zone below its two saddles (zone tables), vertical [m]
  double S[2], D[2], wn[2];  // towards -u, +u: the saddle with a neighbour in overlap [m], the
                          // neighbour's distance along the surface [m], its table weight (0: none)
  double eps, B;          // reduction factor, lateral curvature of the ellipse
  double Bmin;            // least secant lateral curvature of a side: FE_MHS_BFLOOR of the zone's own [1/m]
  double a1, b1, K1;      // its Hertz solution at unit approach
  double dc;              // the approach at which its peak pressure reaches sigma_max (HUGE_VAL: elastic) [m]
  double v[3][4];         // delta, r, u, s of the strips: -u side, main, +u side
  double wm[2];           // weight of a second strip towards -u, +u (a merging neighbour; 0: none) [-]
  double w, w0;           // weight of its load (blends), and of its zone in the tables [-]
  int dead;
  int iz;                 // its zone in the list given
  int hint[2][2];         // knot intervals of the last strips either side on the wheel and the rail
} Zone;

typedef struct {          // the pose of a wheel over its rail (as contact_stripes.c lays its strips)
  const feProfile *wheel, *rail;
  double c, sn, ut, dz, r0; // cos, sin of the relative roll, tape point on the rail, vertical shift, radius
  double ulo, uhi;        // the rail profile's extent (strips kept inside it) [m]
  double wlo, wsc;        // the wheel's first knot [m], knot intervals per metre [1/m]
} Pose;

static Pose make_pose(const feWheelRail *g, int side, double dy, double dphi, double dz) {
  double th = side ? -dphi : dphi, t2 = th * th, c, sn;
  if (t2 < 2.5e-3) {   // the relative roll is small: Taylor to th^6, within 1e-12 of cos and sin to 0.05 rad
    c = 1 - t2 / 2 * (1 - t2 / 12 * (1 - t2 / 30));
    sn = th * (1 - t2 / 6 * (1 - t2 / 20 * (1 - t2 / 42)));
  } else {
    c = cos(th);
    sn = sin(th);
  }
  Pose p = { g->spec.wheel[side], g->spec.rail[side], c, sn, g->u_tape[side] + (side ? -dy : dy), dz,
             g->r0[side], 0, 0, 0, 0 };
  p.ulo = fe_profileYmin(p.rail) + 1e-5;
  p.uhi = fe_profileYmax(p.rail) - 1e-5;
  p.wlo = p.wheel->y[0];
  p.wsc = (p.wheel->n - 1) / (p.wheel->y[p.wheel->n - 1] - p.wlo);
  return p;
}

/* a profile's height at t and its first and second derivatives (d2 may be NULL), from the knot
   interval *hint when t lies in it (the same operations as fe_profileEvalHint, inlined: the strips
   are the model's hot path), else from fe_profileEvalHint (its interval from the profile's cells) */
static inline double spline(const feProfile *p, double t, int *hint, double *d1, double *d2) {
  const double *x = p->y;
  int i = *hint;
  if (!(x[i] <= t && t < x[i + 1])) return fe_profileEvalHint(p, t, hint, d1, d2);
  return fe_profileEvalAt(p, i, t, d1, d2);
}

/* a knot interval to start a profile's search from: in proportion to t over the knots' extent (exact
   for evenly spaced knots, the wheel's) */
static inline int first_hint(const feProfile *p, double t) {
  int n = p->n, i = (int)((t - p->y[0]) / (p->y[n - 1] - p->y[0]) * (n - 1));
  return i < 0 ? 0 : (i > n - 2 ? n - 2 : i);
}

/* from knot interval j towards that of t: two steps in proportion to the knot spacing where each
   lands (one for evenly spaced knots) */
static inline int jump_hint(const feProfile *p, int j, double t) {
  const double *x = p->y;
  int n2 = p->n - 2;
  for (int it = 0; it < 2 && !(x[j] <= t && t < x[j + 1]); it++) {
    double g = (t - x[j]) / (x[j + 1] - x[j]);
    if (g > -n2 && g < n2) j += (int)g - (g < 0);
    j = j < 0 ? 0 : (j > n2 ? n2 : j);
  }
  return j;
}

/* the knot interval of t about a distance y along the surface from interval i, for knots laid evenly
   by arc length (the rail's: its flanks' intervals are short in u), rk knots per metre of arc there;
   then jump_hint (the arc length is the chord's guess) */
static inline int arc_hint(const feProfile *p, int i, double y, double rk, double t) {
  int j = i + (int)(y * rk + (y > 0 ? 0.5 : -0.5)), n2 = p->n - 2;
  return jump_hint(p, j < 0 ? 0 : (j > n2 ? n2 : j), t);
}

/* knots per metre of arc of interval i */
static inline double arc_density(const feProfile *p, int i) {
  double hx = p->y[i + 1] - p->y[i], hz = p->z[i + 1] - p->z[i];
  return 1 / sqrt(hx * hx + hz * hz);
}

typedef struct { double pen, ic, slope, r, u, s, zr; } Strip;   // ic: 1 / cos of the rail's slope, zr its height

/* the strip at rail position u: the wheel point above it (ut + s c - zw(s) sn = u) by one Newton step
   from the point of the unrolled wheel, s = u - ut (the relative roll is small: the step leaves an
   error of order (zw' sn)^2), the wheel's height there from its Taylor series at the first point, then
   the vertical gap made normal with the rail's slope. A fixed number of operations: smooth in the pose. */
static void strip(const Pose *p, double u, int hint[2], Strip *o) {
  double s = (u - p->ut) / p->c, dzw, d2zw;
  int iw = (int)((s - p->wlo) * p->wsc), nw = p->wheel->n;   // in proportion: exact for even knots
  hint[0] = iw < 0 ? 0 : (iw > nw - 2 ? nw - 2 : iw);
  double zw = spline(p->wheel, s, &hint[0], &dzw, &d2zw);
  double ds = -(p->ut + s * p->c - zw * p->sn - u) / (p->c - dzw * p->sn);
  s += ds;
  zw += ds * (dzw + 0.5 * ds * d2zw);   // the step is of order zw sn: its cubic term is below 1e-15 m
  double dr, zr = spline(p->rail, u, &hint[1], &dr, NULL), ic = sqrt(1 + dr * dr);
  *o = (Strip){ -(s * p->sn + zw * p->c + p->dz - zr) / ic, ic, dr, p->r0 - zw, u, s, zr };
}

/* the distance along the rail's surface between two strips du apart in u, dz in height: the chord
   (signed as du). The trapezoid on 1 / cos of the two slopes it replaces ran to 100 mm for a strip
   10 mm down a gauge face, and swung with its slope */
static inline double along(double du, double dz) { return copysign(sqrt(du * du + dz * dz), du); }

/* Hertz at unit approach for (A, B); the reduction factor eps = B b1^2 (A a^2 + B b^2 = approach);
   with a plastic limit sigma > 0, the approach dc at which the peak pressure p1 sqrt(d),
   p1 = 3 K1 / (2 pi a1 b1), reaches it */
static int unit_hertz(const feHertzTable *t, double Estar, double sigma, Zone *z) {
  double B = fe_max(z->B, FE_HERTZ_TAB_RMIN * z->A);
  if (!fe_hertzUnitTab(t, z->A, B, Estar, &z->a1, &z->b1, &z->K1)) {
    feHertz h;
    if (fe_hertzApproachTab(t, z->A, B, Estar, 1.0, &h) != FE_HERTZ_OK) return 0;
    z->a1 = h.a, z->b1 = h.b, z->K1 = h.N;
  }
  double e = B * z->b1 * z->b1;
  z->eps = e > 0.02 ? (e < 0.98 ? e : 0.98) : 0.02;
  z->dc = HUGE_VAL;
  if (sigma > 0) {
    double s = sigma * M_PI * z->a1 * z->b1 / (1.5 * z->K1);
    z->dc = s * s;
  }
  return 1;
}

/* the load of a zone's ellipse at the approach d > 0 per unit weight, and its slope dN/dd in *dN:
   Hertz's K1 d^1.5 while the peak pressure is below sigma_max (d <= dc), beyond it the pressure
   p0 sqrt(1 - rho^2) capped at sigma_max = p0 s over the ellipse, pi a b p0 (s - s^3 / 3), which
   with p0 = p1 sqrt(d), s = sqrt(dc / d) is K1 sqrt(dc) (1.5 d - 0.5 dc): linear in d (the capped
   area grows as d), with the same value and slope at dc */
static inline double zone_load(const Zone *z, double d, double *dN) {
  if (d <= z->dc) {
    double s = sqrt(d);
    *dN = 1.5 * z->K1 * s;
    return z->K1 * d * s;
  }
  double S = sqrt(z->dc);
  *dN = 1.5 * z->K1 * S;
  return z->K1 * S * (1.5 * d - 0.5 * z->dc);
}

/* the serial spring of the wheel's patches: ks x = sum w K1 (P - x)^1.5 (zone_load's beyond a plastic
   limit: convex in the approach all the same), by Newton from x = 0 (a concave, increasing residual:
   the iterates rise monotonically to the root) */
static double serial_shift(const Zone *z, int n, double ks) {
  double x = 0;
  for (int it = 0; it < 40; it++) {
    double f = ks * x, df = ks;
    for (int k = 0; k < n; k++) {
      double d = z[k].P - x;
      if (z[k].dead || !(d > 0)) continue;
      if (d > z[k].dc) {   // capped at sigma_max (the elastic branch below as it was, to the bit)
        double dN, N = zone_load(&z[k], d, &dN);
        f -= z[k].w * N;
        df += z[k].w * dN;
        continue;
      }
      double s = sqrt(d), wk = z[k].w * z[k].K1;
      f -= wk * d * s;
      df += 1.5 * wk * s;
    }
    double step = f / df;
    x -= step;
    if (fabs(step) <= 1e-9 * x) break;
  }
  return x > 0 ? x : 0;
}

/* half-width towards side q at the approach d: where the side's parabola P - Bs y^2 meets the
   reduced level P - eps d, capped at FE_MHS_HMAX; towards a neighbour in overlap it stops where the
   parabola reaches their saddle (or at the neighbour), in proportion to the neighbour's weight */
static inline double half_width(const Zone *z, int q, double d) {
  double h = sqrt(z->eps * d / z->Bs[q]);
  h = h < FE_MHS_HMAX ? h : FE_MHS_HMAX;
  if (z->wn[q] > 0) {
    double cap = fe_min(sqrt(fe_max(z->P - z->S[q], 0) / z->Bs[q]), z->D[q]);
    if (cap < h) h += z->wn[q] * (cap - h);
  }
  return h;
}

/* the lateral curvature of side q that puts its edge where the penetration meets the reduced level
   T = P - eps d: from the vertex's parabola through the new strip (pen at ys), and once there is an
   earlier strip on that side, from the secant in y^2 through the two (regula falsi on the edge) */
static inline double side_curvature(const Zone *z, int q, double pen, double d) {
  double y = z->ys[q], y2 = y * y, Bv = (z->P - pen) / y2, floor = z->Bmin;
  Bv = fe_max(Bv, floor);
  if (z->yp[q] != 0 && d > 0) {   // the secant once the two strips are apart (blended in from 0.1 % to
    double yp2 = z->yp[q] * z->yp[q], dy2 = y2 - yp2, f = (fabs(dy2) / y2 - 1e-3) / 9e-3;   // 1 % of y^2)
    if (f > 0) {
      double Bsec = fe_max((z->pp[q] - pen) / dy2, 0.2 * Bv);
      double T = z->P - z->eps * d, e2 = fe_max(y2 + (pen - T) / Bsec, 0.04 * y2);   // the edge, squared
      double Bs = fe_max(z->eps * d / e2, floor);
      return f < 1 ? Bv + f * (Bs - Bv) : Bs;
    }
  }
  return Bv;
}

/* one pass: a secondary strip at each edge of each zone's reduced patch, the secant curvatures
   through them, the ellipse's lateral curvature from the mean half-width, its Hertz solution */
static void secondary_pass(const Pose *pose, const feHertzTable *t, double Estar, double sigma, double x, Zone *z,
                           int n, int last) {
  double u[2 * FE_MAXCONTACT], ulo = pose->ulo, uhi = pose->uhi;
  Strip st[2 * FE_MAXCONTACT];
  for (int k = 0; k < n; k++)
    for (int q = 0; q < 2 && !z[k].dead; q++) {   // a dead zone lays no strips
      double d = z[k].P - x, h = !(d > 0) ? 0 : half_width(&z[k], q, d);
      h = fe_max(h, 1e-6);
      // on the rail profile: a strip past its end has no gap (the edge of the gauge face)
      double uq = fe_min(fe_max(z[k].u0 + (q ? h : -h) * z[k].cu[q], ulo), uhi);
      if (fabs(uq - z[k].u0) < 1e-6 * z[k].cu[q]) uq = z[k].u0 + (q ? 1e-6 : -1e-6) * z[k].cu[q];
      z[k].ys[q] = (uq - z[k].u0) / z[k].cu[q];
      u[2 * k + q] = uq;
      z[k].hint[q][1] = arc_hint(pose->rail, z[k].hint[q][1], z[k].ys[q], z[k].rk, uq);
      strip(pose, uq, z[k].hint[q], &st[2 * k + q]);
    }
  for (int k = 0; k < n; k++) {
    if (z[k].dead) continue;
    double d = z[k].P - x;
    for (int q = 0; q < 2; q++) {
      int j = 2 * k + q;
      // its distance along the surface (the chord: on a flange root the angle turns by half a
      // radian across a patch)
      double du = u[j] - z[k].u0, y = along(du, st[j].zr - z[k].zr0);
      z[k].ys[q] = y;
      z[k].cu[q] = du / y;
      z[k].Bs[q] = side_curvature(&z[k], q, st[j].pen, d);
      z[k].yp[q] = y;
      z[k].pp[q] = st[j].pen;
      double *v = z[k].v[2 * q];
      v[0] = last ? fe_arctan(st[j].slope) : 0, v[1] = st[j].r, v[2] = st[j].u, v[3] = st[j].s;
    }
    if (last || !(d > 0)) continue;   // the last pass's ellipse comes with the final half-widths
    double b = 0.5 * (half_width(&z[k], 0, d) + half_width(&z[k], 1, d));
    z[k].B = z[k].eps * d / (b * b);
    if (!unit_hertz(t, Estar, sigma, &z[k])) z[k].dead = 1;
  }
}

/* a second strip on side q of zone z (facing a merging neighbour), from its first strip towards the
   edge that strip gave, as far as the merge weight wm: the secant through the two then places the
   edge (side_curvature); its values replace the first strip's for the force centre */
static void second_strip(const Pose *pose, double x, Zone *z, int q) {
  double d = z->P - x;
  if (z->dead || !(d > 0)) return;
  double y0 = fabs(z->ys[q]), h = fe_max(y0 + z->wm[q] * (half_width(z, q, d) - y0), 1e-6);
  double uq = fe_min(fe_max(z->u0 + (q ? h : -h) * z->cu[q], pose->ulo), pose->uhi);
  if (fabs(uq - z->u0) < 1e-6 * z->cu[q]) uq = z->u0 + (q ? 1e-6 : -1e-6) * z->cu[q];
  Strip st;
  z->hint[q][1] = arc_hint(pose->rail, z->hint[q][1], (uq - z->v[2 * q][2]) / z->cu[q], z->rk, uq);
  strip(pose, uq, z->hint[q], &st);
  double du = uq - z->u0, y = along(du, st.zr - z->zr0);
  z->ys[q] = y;
  z->cu[q] = du / y;
  z->Bs[q] = side_curvature(z, q, st.pen, d);
  z->yp[q] = y;
  z->pp[q] = st.pen;
  double *v = z->v[2 * q];
  v[0] = fe_arctan(st.slope), v[1] = st.r, v[2] = st.u, v[3] = st.s;
}

/* the weights of the three strips' values (-u side, main, +u side) in the force-weighted mean of a
   quantity across the patch: the parabola through them, averaged over [c - b, c + b] with the Hertz
   line load (1 - (y - c)^2/b^2), v(c) + v'' b^2 / 10 */
static void mean_weights(const Zone *z, double c, double b, double w[3]) {
  double yl = -z->ys[0], yr = z->ys[1], m2 = c * c + 0.2 * b * b, iyy = 1 / (yl + yr);
  // v0 + alpha c + beta m2 with gl = (vl - v0)/yl, gr = (vr - v0)/yr, beta = (gr + gl)/(yl + yr),
  // alpha = gr - beta yr: linear in vl, v0, vr
  double bl = iyy / yl, br = iyy / yr;   // beta per vl, per vr (and -(bl + br) per v0)
  double al = -bl * yr, ar = 1 / yr - br * yr;
  w[0] = al * c + bl * m2;
  w[2] = ar * c + br * m2;
  w[1] = 1 - w[0] - w[2];
}

/* the saddle between neighbouring zones L (at 0) and R (at D along the surface) where L's parabola
   towards +u, P_L - B_L y^2, meets R's towards -u, P_R - B_R (D - y)^2; its distance from L in *ys */
static double saddle(const Zone *L, const Zone *R, double D, double *ys) {
  double B1 = L->Bs[1], B2 = R->Bs[0], c = L->P - R->P + B2 * D * D;
  if (!(c > 0)) { *ys = 0; return L->P; }                       // L lies under R's parabola
  if (!(L->P - B1 * D * D - R->P < 0)) { *ys = D; return R->P; } // R lies under L's
  double a = B2 - B1, y = c / (B2 * D + sqrt(fe_max(B2 * B2 * D * D - a * c, 0)));
  *ys = y;
  return L->P - B1 * y * y;
}

/* the saddle between L and R from the zone tables: each zone's depths below its two saddles give two
   levels; the one the two zones share (the closest pair) is theirs. S (the parabolas' estimate)
   where a zone has no saddle on record */
static double table_saddle(const Zone *L, const Zone *R, double S) {
  double best = HUGE_VAL, out = S;
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++) {
      if (!(L->dep[i] > 0) || !(R->dep[j] > 0)) continue;
      double sl = L->P - L->dep[i] * L->cd, sr = R->P - R->dep[j] * R->cd, e = fabs(sl - sr);
      if (e < best) { best = e; out = 0.5 * (sl + sr); }
    }
  return fe_min(out, fe_min(L->P, R->P));
}

/* neighbouring zones both in overlap: their saddle and distance, for the half-widths */
static void neighbours(Zone *z, int n) {
  for (int k = 0; k < n; k++) z[k].wn[0] = z[k].wn[1] = 0;
  for (int k = 0; k + 1 < n; k++) {
    Zone *L = &z[k], *R = &z[k + 1];
    if (L->dead || R->dead) continue;
    double D = (R->u0 - L->u0) / (0.5 * (L->cd + R->cd)), ys, S = table_saddle(L, R, saddle(L, R, D, &ys));
    L->S[1] = R->S[0] = S;
    L->D[1] = R->D[0] = D;
    L->wn[1] = fe_min(R->w0, 1);
    R->wn[0] = fe_min(L->w0, 1);
  }
}

/* neighbouring zones in overlap whose saddle S rises above the lower one's reduced level merge as the
   semi-Hertzian lobes do: the lower zone takes the higher one's peak as its reference in proportion
   w = fe_stripsThrough(S, T_lower, P_lower), its reference rising by dR = w (P_higher - P_lower), which lowers its
   approach by dR (1 - eps) / eps (its patch shrinks under the higher one's level, and vanishes once
   submerged); in proportion to the higher zone's own weight (a zone fading out of a blend of table
   nodes acts less and less). dR of each zone into ref. */
static void merge(const Zone *z, int n, double x, double *ref) {
  for (int k = 0; k < n; k++) ref[k] = 0;
  for (int k = 0; k + 1 < n; k++) {
    const Zone *L = &z[k], *R = &z[k + 1];
    if (!(L->wn[1] > 0) || !(L->P - x > 0) || !(R->P - x > 0)) continue;
    int lo = L->P < R->P ? k : k + 1;
    const Zone *zl = &z[lo], *zh = &z[lo == k ? k + 1 : k];
    double w = fe_stripsThrough(L->S[1], zl->P - zl->eps * (zl->P - x), zl->P);
    ref[lo] = fe_max(ref[lo], w * fe_min(zh->w0, 1) * (zh->P - zl->P));
  }
}

/* where a lower zone merges into a higher neighbour (the weight w of merge()), the higher zone's patch
   runs on towards their saddle and beyond: on its side facing the lower one, one strip's parabola is
   no guide to the edge (the penetration flattens towards the saddle), and a second strip is laid, in
   proportion to w times how far the higher peak stands above the lower one (0 at equal peaks, 1 once
   the difference is half the higher zone's reduced depth eps d: nothing jumps when the two swap),
   times the zones' table weights. Never on the lower zone's side: a strip there would reach into
   the higher lobe, deeper than the lower zone's own peak */
static void merge_sides(Zone *z, int n, double x) {
  for (int k = 0; k < n; k++) z[k].wm[0] = z[k].wm[1] = 0;
  for (int k = 0; k + 1 < n; k++) {
    Zone *L = &z[k], *R = &z[k + 1];
    if (!(L->wn[1] > 0) || L->dead || R->dead || !(L->P - x > 0) || !(R->P - x > 0)) continue;
    int lo = L->P < R->P;
    Zone *zl = lo ? L : R, *zh = lo ? R : L;
    double w = fe_stripsThrough(L->S[1], zl->P - zl->eps * (zl->P - x), zl->P);
    double e = (zh->P - zl->P) / (0.5 * zh->eps * (zh->P - x));
    zh->wm[lo ? 0 : 1] = w * fe_min(e, 1) * fe_min(fe_min(zh->w0, zl->w0), 1);
  }
}

int fe_mhsPatches(const feWheelRail *g, int side, double dy, double dphi, double dz, const feZone *all, int nall,
                  const feHertzTable *t, double Estar, double ks, double weight, feMhsPatch *out, int maxp) {
  return fe_mhsPatchesPlastic(g, side, dy, dphi, dz, all, nall, t, Estar, ks, 0, weight, out, maxp);
}

int fe_mhsPatchesPlastic(const feWheelRail *g, int side, double dy, double dphi, double dz, const feZone *all,
                         int nall, const feHertzTable *t, double Estar, double ks, double sigma_max, double weight,
                         feMhsPatch *out, int maxp) {
  Zone z[FE_MAXCONTACT];
  Pose pose = make_pose(g, side, dy, dphi, dz);
  double u[FE_MAXCONTACT];
  int n = 0;
  int idx[FE_MAXCONTACT];
  double fade[FE_MAXCONTACT];
  for (int i = 0; i < nall && n < FE_MAXCONTACT; i++) {   // zones near overlap, by rail position
    double tp = -(all[i].gap + dz);   // the tables' vertical penetration: the profiles' may differ
    if (!(tp > -FE_MHS_NEAR) || !(all[i].weight > 0)) continue;
    int k = n++;
    for (; k > 0 && u[k - 1] > all[i].u_rail; k--) { u[k] = u[k - 1]; idx[k] = idx[k - 1]; fade[k] = fade[k - 1]; }
    u[k] = all[i].u_rail;
    idx[k] = i;
    double f = (tp + FE_MHS_NEAR) / (0.5 * FE_MHS_NEAR);
    fade[k] = f < 1 ? f : 1;
  }
  if (!n) return 0;
  double du[FE_MAXCONTACT], ddel[FE_MAXCONTACT];
  for (int k = 0; k < n; k++) {   // the tables' zones, and the steps to the maxima
    Zone *q = &z[k];
    const feZone *zk = &all[idx[k]];
    q->w = zk->weight * fade[k] * weight;
    q->w0 = zk->weight * fade[k];
    q->dep[0] = zk->depth;
    q->dep[1] = zk->depth2;
    q->iz = idx[k];
    q->yp[0] = q->yp[1] = 0;   // no secondary strips yet
    // the step from the tables' vertical-gap minimum to the maximum of the normal interpenetration
    // pen = V cos(delta): there V' = 0, so pen' = V (cos delta)' = V tan(delta) k_rail, and Newton with
    // the zone's own curvature, pen'' = -2 B / cos^2(delta), gives du = V sin cos k_rail / (2 B); held
    // softly (continuous in the pose) within the zone's own Hertzian half-width at that penetration
    double tp = -(zk->gap + dz), sd0, cd0;
    fe_angleSinCos(zk->delta, &sd0, &cd0);
    q->B = fe_max(0.5 * (zk->k_wheel + zk->k_rail), 1e-3 * 0.5 / zk->r);
    double d = tp * sd0 * cd0 * zk->k_rail / (2 * q->B);
    double hz = sqrt(0.5 * fe_max(tp * cd0, 1e-9) / q->B) + 1e-5;
    du[k] = d / sqrt(1 + d * d / (hz * hz));
    ddel[k] = -zk->k_rail / cd0;   // the contact angle per rail position
  }
  // towards a neighbouring zone a step goes at most a quarter of the way (a zone whose interpenetration
  // rises into its neighbour's is that one's flank, not a maximum of its own), in proportion to the
  // neighbour's weight
  for (int k = 0; k < n; k++) {
    double e;
    if (k + 1 < n && (e = du[k] - 0.25 * (u[k + 1] - u[k])) > 0) du[k] -= fe_min(z[k + 1].w0, 1) * e;
    if (k > 0 && (e = -du[k] - 0.25 * (u[k] - u[k - 1])) > 0) du[k] += fe_min(z[k - 1].w0, 1) * e;
  }
  for (int k = 0; k < n; k++) {   // the main strips there
    Zone *q = &z[k];
    const feZone *zk = &all[idx[k]];
    Strip m;
    q->u0 = fe_min(fe_max(u[k] + du[k], pose.ulo), pose.uhi);
    q->hint[0][1] = k ? arc_hint(pose.rail, z[k - 1].hint[0][1], (q->u0 - z[k - 1].u0) / z[k - 1].cd, z[k - 1].rk, q->u0)
                      : jump_hint(pose.rail, first_hint(pose.rail, q->u0), q->u0);   // from the previous zone's
    strip(&pose, q->u0, q->hint[0], &m);
    q->hint[1][0] = q->hint[0][0], q->hint[1][1] = q->hint[0][1];
    q->rk = arc_density(pose.rail, q->hint[0][1]);
    double cd = 1 / m.ic;
    q->A = 0.5 * cd / m.r;
    q->B = fe_max(q->B, 1e-3 * q->A);
    q->Bmin = fe_max(1e-3 * q->A, FE_MHS_BFLOOR * q->B);
    q->P = q->P0 = m.pen;
    q->zr0 = m.zr;
    q->cd = cd;
    q->v[1][0] = zk->delta + (q->u0 - u[k]) * ddel[k], q->v[1][1] = m.r, q->v[1][2] = q->u0, q->v[1][3] = m.s;
    q->Bs[0] = q->Bs[1] = q->B;
    q->cu[0] = q->cu[1] = q->cd;
    // where to put the secondary strips: the reduction factor of the zone's own curvatures by
    // eps ~ 1 / (1 + (B/A)^(1/3)) (Hertz's within 2 % for B/A from 0.1 to 10: 1/2 for a circle,
    // 0.549 for a tread at B/A = 0.55, and eps(B/A) + eps(A/B) = 1 as Hertz's); the ellipse's own
    // comes from the Hertz table at the end
    q->eps = 1 / (1 + fe_cubeRoot(q->B / q->A));
    q->dead = !(q->P > 0);
  }
  neighbours(z, n);
  double x = 0;
  for (int pass = 0; pass < FE_MHS_PASSES; pass++) {
    int last = pass == FE_MHS_PASSES - 1;
    secondary_pass(&pose, t, Estar, sigma_max, x, z, n, last);
    if (!last) x = serial_shift(z, n, ks);
  }
  merge_sides(z, n, x);
  for (int k = 0; k < n; k++)
    for (int q = 0; q < 2; q++)
      if (z[k].wm[q] > 0) second_strip(&pose, x, &z[k], q);
  double v[FE_MAXCONTACT][4], dR[FE_MAXCONTACT];
  for (int k = 0; k < n; k++) {   // each zone's own reduced patch and force-weighted positions
    Zone *q = &z[k];
    double d = q->P - x;
    if (q->dead || !(d > 0)) continue;
    q->h[0] = half_width(q, 0, d);
    q->h[1] = half_width(q, 1, d);
  }
  merge(z, n, x, dR);
  for (int k = 0; k < n; k++) {   // the ellipses of the final half-widths, at the lowered approach
    Zone *q = &z[k];
    double d = q->P - x, b = 0.5 * (q->h[0] + q->h[1]);
    if (q->dead || !(d > 0) || !(b > 0)) continue;
    double c = 0.5 * (q->h[1] - q->h[0]), wt[3];
    mean_weights(q, c, b, wt);
    for (int i = 0; i < 4; i++) v[k][i] = wt[0] * q->v[0][i] + wt[1] * q->v[1][i] + wt[2] * q->v[2][i];
    q->B = q->eps * d / (b * b);
    if (!unit_hertz(t, Estar, sigma_max, q)) { q->dead = 1; continue; }
    q->P -= dR[k] * (1 - q->eps) / q->eps;   // a merged zone's approach under its raised reference
  }
  x = serial_shift(z, n, ks);
  int np = 0;
  for (int k = 0; k < n && np < maxp; k++) {
    const Zone *q = &z[k];
    double d = q->P - x;
    if (q->dead || !(d > 0) || !(q->w > 0)) continue;
    double sd = sqrt(d);
    feMhsPatch *p = &out[np++];
    p->weight = q->w;
    p->N = q->w * q->K1 * d * sd;
    p->a = q->a1 * sd;
    p->b = q->b1 * sd;
    p->p0 = 1.5 * p->N / (M_PI * p->a * p->b);
    double kh = 1.5 * q->w * q->K1 * sd;
    if (d > q->dc) {   // the pressure capped at sigma_max: the larger patch of the same approach
      double dN;
      p->N = q->w * zone_load(q, d, &dN);
      p->p0 = q->w * sigma_max;
      kh = q->w * dN;
    }
    p->A = q->A;
    p->B = q->B;
    p->pen = q->P0;
    p->pen_v = q->P0 / q->cd;
    p->eps = q->eps;
    p->hl = q->h[0];
    p->hr = q->h[1];
    p->delta = v[k][0];
    p->r = v[k][1];
    p->u_rail = v[k][2];
    p->s_wheel = v[k][3];
    p->kn = ks * kh / (ks + kh);
  }
  return np;
}
