/* The multi-Hertzian contact from strips (see contact_mhstrips.h and doc/theory.md): main strips at
   the zones, secondary strips marched to the edges of each reduced patch by secants, the merge of a
   lower zone into a higher neighbour, the Hertz ellipses on one serial spring, and the force-weighted
   positions. Fixed arrays, no allocation. */
#include "contact_mhstrips.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "contact_stripes.h"

typedef struct {          // one zone on its strips
  double u0, cd;          // main strip's rail position [m], cosine of its contact angle
  double P, A;            // its rigid penetration [m] and longitudinal curvature [1/m]
  double Bs[2];           // secant lateral curvatures towards -u, +u [1/m]
  double h[2];            // half-widths of the reduced patch towards -u, +u [m]
  double ys[2];           // along-surface distances of the last secondary strips [m]
  double eps, B;          // reduction factor, lateral curvature of the ellipse
  double a1, b1, K1;      // its Hertz solution at unit approach
  double v[3][4];         // delta, r, u, s of the strips: -u side, main, +u side
  double w;               // weight of its load (merges and blends)
  int dead;
} Zone;

/* Hertz at unit approach for (A, B); the reduction factor eps = B b1^2 (A a^2 + B b^2 = approach) */
static int unit_hertz(const feHertzTable *t, double Estar, Zone *z) {
  double B = fmax(z->B, FE_HERTZ_TAB_RMIN * z->A);
  if (!fe_hertzUnitTab(t, z->A, B, Estar, &z->a1, &z->b1, &z->K1)) {
    feHertz h;
    if (fe_hertzApproachTab(t, z->A, B, Estar, 1.0, &h) != FE_HERTZ_OK) return 0;
    z->a1 = h.a, z->b1 = h.b, z->K1 = h.N;
  }
  double e = B * z->b1 * z->b1;
  z->eps = e > 0.02 ? (e < 0.98 ? e : 0.98) : 0.02;
  return 1;
}

/* the serial spring of the wheel's patches: ks x = sum w K1 (P - x)^1.5, by Newton from x = 0 (a
   concave, increasing residual: the iterates rise monotonically to the root) */
static double serial_shift(const Zone *z, int n, double ks) {
  double x = 0;
  for (int it = 0; it < 40; it++) {
    double f = ks * x, df = ks;
    for (int k = 0; k < n; k++) {
      double d = z[k].P - x;
      if (z[k].dead || !(d > 0)) continue;
      double s = sqrt(d), wk = z[k].w * z[k].K1;
      f -= wk * d * s;
      df += 1.5 * wk * s;
    }
    double step = f / df;
    x -= step;
    if (fabs(step) <= 1e-12 * (fabs(x) + 1e-12)) break;
  }
  return x > 0 ? x : 0;
}

/* half-width towards side q at the approach d: where the side's parabola P - Bs y^2 meets the
   reduced level P - eps d, capped at FE_MHS_HMAX */
static double half_width(const Zone *z, int q, double d) {
  double h = sqrt(z->eps * d / z->Bs[q]);
  return h < FE_MHS_HMAX ? h : FE_MHS_HMAX;
}

/* one pass: a secondary strip at each edge of each zone's reduced patch, the secant curvatures
   through them, the ellipse's lateral curvature from the mean half-width, its Hertz solution */
static void secondary_pass(const feWheelRail *g, int side, double dy, double dphi, double dz, const feHertzTable *t,
                           double Estar, double x, Zone *z, int n, feStrips *st) {
  double u[2 * FE_MAXCONTACT], s[2 * FE_MAXCONTACT];
  for (int k = 0; k < n; k++)
    for (int q = 0; q < 2; q++) {
      double d = z[k].P - x, h = z[k].dead || !(d > 0) ? 0 : half_width(&z[k], q, d);
      h = fmax(h, 1e-6);
      z[k].ys[q] = q ? h : -h;
      u[2 * k + q] = z[k].u0 + z[k].ys[q] * z[k].cd;
      s[2 * k + q] = z[k].v[1][3] + z[k].ys[q] * z[k].cd;
    }
  fe_stripsAtRail(g, side, dy, dphi, dz, u, s, 2 * n, st);
  for (int k = 0; k < n; k++) {
    if (z[k].dead) continue;
    double d = z[k].P - x;
    for (int q = 0; q < 2; q++) {
      int j = 2 * k + q;
      double y = z[k].ys[q];
      z[k].Bs[q] = fmax((z[k].P - st->pen[j]) / (y * y), 1e-3 * z[k].A);
      double *v = z[k].v[2 * q];
      v[0] = st->delta[j], v[1] = st->r[j], v[2] = st->u[j], v[3] = st->s[j];
    }
    if (!(d > 0)) continue;
    double b = 0.5 * (half_width(&z[k], 0, d) + half_width(&z[k], 1, d));
    z[k].B = z[k].eps * d / (b * b);
    if (!unit_hertz(t, Estar, &z[k])) z[k].dead = 1;
  }
}

/* the force-weighted mean of a quantity across the patch from its values at the three strips: the
   parabola through them, averaged over [c - b, c + b] with the Hertz line load (1 - (y - c)^2/b^2) */
static double weighted(const Zone *z, int i, double c, double b) {
  double yl = -z->ys[0], yr = z->ys[1], v0 = z->v[1][i];
  double gl = (z->v[0][i] - v0) / yl, gr = (z->v[2][i] - v0) / yr;
  double beta = (gr + gl) / (yl + yr), alpha = gr - beta * yr;
  return v0 + alpha * c + beta * (c * c + 0.2 * b * b);
}

/* how far a saddle S above the reduced level T of a lobe of peak P joins it to its neighbour: 0 at
   the level, 1 once the saddle is halfway from the level to the peak (as the semi-Hertzian lobes) */
static double through(double S, double T, double P) {
  double w = (S - T) / (0.5 * (P - T));
  return P > T && w > 0 ? (w < 1 ? w : 1) : 0;
}

/* the saddle between neighbouring zones L (at 0) and R (at D along the surface) where L's parabola
   towards +u, P_L - B_L y^2, meets R's towards -u, P_R - B_R (D - y)^2; its distance from L in *ys */
static double saddle(const Zone *L, const Zone *R, double D, double *ys) {
  double B1 = L->Bs[1], B2 = R->Bs[0], c = L->P - R->P + B2 * D * D;
  if (!(c > 0)) { *ys = 0; return L->P; }                       // L lies under R's parabola
  if (!(L->P - B1 * D * D - R->P < 0)) { *ys = D; return R->P; } // R lies under L's
  double a = B2 - B1, y = c / (B2 * D + sqrt(fmax(B2 * B2 * D * D - a * c, 0)));
  *ys = y;
  return L->P - B1 * y * y;
}

/* neighbouring zones in overlap whose saddle rises above the lower one's reduced level merge: each
   half-width stops at the saddle, the lower zone's load fades by (1 - w) and the higher one's
   patch reaches over the lower one's in proportion w = through(S, T_lower, P_lower); its positions
   take the lower one's in the same proportion. v: positions (delta, r, u, s), Nown: own loads */
static void merge(Zone *z, int n, double x, double v[][4], const double *Nown) {
  for (int k = 0; k + 1 < n; k++) {
    Zone *L = &z[k], *R = &z[k + 1];
    if (L->dead || R->dead || !(L->P - x > 0) || !(R->P - x > 0)) continue;
    double D = (R->u0 - L->u0) / (0.5 * (L->cd + R->cd)), ys, S = saddle(L, R, D, &ys);
    L->h[1] = fmin(L->h[1], ys);
    R->h[0] = fmin(R->h[0], D - ys);
    int lo = L->P < R->P ? k : k + 1, hi = lo == k ? k + 1 : k, q = lo == k ? 1 : 0;
    Zone *zl = &z[lo], *zh = &z[hi];
    double w = through(S, zl->P - zl->eps * (zl->P - x), zl->P);
    if (getenv("MHSDBG")) fprintf(stderr, "L P%g u%g h%g,%g Bs%g,%g eps%g / R P%g u%g h%g,%g Bs%g,%g eps%g / x%g D%g S%g ys%g w%g\n", L->P, L->u0, L->h[0], L->h[1], L->Bs[0], L->Bs[1], L->eps, R->P, R->u0, R->h[0], R->h[1], R->Bs[0], R->Bs[1], R->eps, x, D, S, ys, w);
    if (!(w > 0)) continue;
    double reach = D + zl->h[q], own = zh->h[1 - q];   // over the lower patch to its far edge
    zh->h[1 - q] = own + w * (fmax(own, reach) - own);
    double nl = w * Nown[lo], nh = Nown[hi];
    if (nl + nh > 0)
      for (int i = 0; i < 4; i++) v[hi][i] = (nh * v[hi][i] + nl * v[lo][i]) / (nh + nl);
    zl->w *= 1 - w;
  }
}

int fe_mhsPatches(const feWheelRail *g, int side, double dy, double dphi, double dz, const feZone *all, int nall,
                  const feHertzTable *t, double Estar, double ks, double weight, feMhsPatch *out, int maxp) {
  Zone z[FE_MAXCONTACT];
  feStrips st;
  double u[FE_MAXCONTACT], s[FE_MAXCONTACT];
  int n = 0;
  for (int i = 0; i < nall && n < FE_MAXCONTACT; i++) {   // zones in overlap, by rail position
    if (!(-(all[i].gap + dz) > 0) || !(all[i].weight > 0)) continue;
    int k = n++;
    for (; k > 0 && u[k - 1] > all[i].u_rail; k--) { u[k] = u[k - 1]; s[k] = s[k - 1]; z[k] = z[k - 1]; }
    u[k] = all[i].u_rail;
    s[k] = all[i].s_wheel;
    z[k] = (Zone){ .w = all[i].weight * weight, .B = 0.5 * (all[i].k_wheel + all[i].k_rail) };
    if (getenv("MHSDBG")) fprintf(stderr, "zone u%g pen%g depth%g share%g depth2%g share2%g w%g\n", all[i].u_rail, -(all[i].gap + dz), all[i].depth, all[i].share, all[i].depth2, all[i].share2, all[i].weight);
  }
  if (!n) return 0;
  fe_stripsAtRail(g, side, dy, dphi, dz, u, s, n, &st);   // the main strips
  for (int k = 0; k < n; k++) {
    Zone *q = &z[k];
    q->u0 = u[k];
    q->P = st.pen[k];
    q->A = st.A[k];
    q->cd = cos(st.delta[k]);
    q->v[1][0] = st.delta[k], q->v[1][1] = st.r[k], q->v[1][2] = st.u[k], q->v[1][3] = st.s[k];
    q->B = fmax(q->B, 1e-3 * q->A);
    q->Bs[0] = q->Bs[1] = q->B;
    q->dead = !(q->P > 0) || !unit_hertz(t, Estar, q);
  }
  double x = 0;
  for (int pass = 0; pass < FE_MHS_PASSES; pass++) {
    secondary_pass(g, side, dy, dphi, dz, t, Estar, x, z, n, &st);
    x = serial_shift(z, n, ks);
  }
  double v[FE_MAXCONTACT][4], Nown[FE_MAXCONTACT];
  for (int k = 0; k < n; k++) {   // each zone's own reduced patch and force-weighted positions
    Zone *q = &z[k];
    double d = q->P - x;
    Nown[k] = 0;
    if (q->dead || !(d > 0)) continue;
    q->h[0] = half_width(q, 0, d);
    q->h[1] = half_width(q, 1, d);
    double c = 0.5 * (q->h[1] - q->h[0]), b = 0.5 * (q->h[0] + q->h[1]);
    for (int i = 0; i < 4; i++) v[k][i] = weighted(q, i, c, b);
    Nown[k] = q->w * q->K1 * d * sqrt(d);
  }
  merge(z, n, x, v, Nown);
  for (int k = 0; k < n; k++) {   // the ellipses of the final half-widths
    Zone *q = &z[k];
    double d = q->P - x, b = 0.5 * (q->h[0] + q->h[1]);
    if (q->dead || !(d > 0) || !(b > 0)) continue;
    q->B = q->eps * d / (b * b);
    if (!unit_hertz(t, Estar, q)) q->dead = 1;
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
    p->A = q->A;
    p->B = q->B;
    p->pen = q->P;
    p->pen_v = q->P / q->cd;
    p->eps = q->eps;
    p->hl = q->h[0];
    p->hr = q->h[1];
    p->delta = v[k][0];
    p->r = v[k][1];
    p->u_rail = v[k][2];
    p->s_wheel = v[k][3];
    double kh = 1.5 * q->w * q->K1 * sd;
    p->kn = ks * kh / (ks + kh);
  }
  return np;
}
