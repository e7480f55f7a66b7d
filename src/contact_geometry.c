/* Wheel-rail contact geometry: 2-D gap scan between a rolled, displaced wheel profile and its rail,
   local minima refined by Newton on the tangency condition, the rigid wheelset solution (roll found
   by bracketing), the zone tables with their interpolated lookup, and the strip gaps. */
#include "contact_geometry.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "error.h"
#include "fastmath.h"

#define WHEEL_STEP 1e-4     /* wheel sampling step of the gap scan [m] */
#define MATCH_DU 2e-3       /* zones of table nodes next in y closer than this on the rail are the
                               same [m] */
#define MATCH_DU_ROLL 5e-3  /* the same for nodes next in roll, where the contact moves faster [m] */
#define MATCH_DU_RAIL 8e-3  /* the same for two rail profiles (a change of inclination moves it more) [m] */
#define GAUGE_DEPTH 0.014   /* gauge measured this far below the top of rail [m] */
#define BAND_SUB 20         /* sub-steps of a wheel sampling step in the band mean of the rolling radius */
#define ROLL_FIRST 1e-3     /* first half width of the roll bracket [rad] */
#define ROLL_MAX 0.256      /* widest roll tried [rad] (ROLL_FIRST doubled 8 times) */

#define fail(...) fe_fail(FE_ERROR, __VA_ARGS__)

static double pick(double v, double dflt) { return v != 0 ? v : dflt; }

/* ---------------------------------------------------------------- placement */

/* highest point of a rail profile (knot refined by golden search on the spline) */
static double rail_top(const feProfile *r, double *utop) {
  int k = 0;
  for (int i = 1; i < r->n; i++) if (r->z[i] > r->z[k]) k = i;
  double a = r->y[k > 0 ? k - 1 : 0], b = r->y[k < r->n - 1 ? k + 1 : k];
  for (int it = 0; it < 60; it++) {
    double m1 = a + 0.382 * (b - a), m2 = a + 0.618 * (b - a);
    if (fe_profileEval(r, m1, NULL, NULL) > fe_profileEval(r, m2, NULL, NULL)) b = m2; else a = m1;
  }
  *utop = 0.5 * (a + b);
  return fe_profileEval(r, *utop, NULL, NULL);
}

/* gauge point: first point GAUGE_DEPTH below the top of rail (z_top), going from the highest point
   towards the gauge side (-u) */
static int gauge_point(const feProfile *r, double *ug) {
  double ut, zt = rail_top(r, &ut), zg = r->z_top - GAUGE_DEPTH;
  (void)zt;
  int i = r->n - 1;
  while (i > 0 && r->y[i] > ut) i--;
  while (i > 0 && r->z[i] > zg) i--;
  double a = r->y[i], b = r->y[i + 1];
  if (r->z[i] > zg) {  /* just below the first knot: search the linear extension over 1 mm */
    a = r->y[0] - 1e-3;
    b = r->y[0];
    if (fe_profileEval(r, a, NULL, NULL) > zg) return -1;
  }
  for (int it = 0; it < 80; it++) {
    double m = 0.5 * (a + b);
    if (fe_profileEval(r, m, NULL, NULL) > zg) b = m; else a = m;
  }
  *ug = 0.5 * (a + b);
  return 0;
}

static int place(feWheelRail *g, char *err, size_t errlen) {
  const feWheelRailSpec *s = &g->spec;
  for (int k = 0; k < 2; k++) {
    if (!s->wheel[k] || !s->rail[k]) return fail(err, errlen, "wheelrail: missing %s profile", k ? "right" : "left");
    if (gauge_point(s->rail[k], &g->u_gauge[k]))
      return fail(err, errlen, "wheelrail: rail profile %s does not reach %g mm below its top",
                  s->rail[k]->name, GAUGE_DEPTH * 1e3);
    g->y_rail[k] = s->gauge / 2 - g->u_gauge[k];
    g->y_tape[k] = s->flange_back / 2 - s->wheel[k]->y_back;
    g->u_tape[k] = g->y_tape[k] - g->y_rail[k];
    g->r0[k] = pick(s->r0[k], pick(s->wheel[k]->r0, 0.46));
  }
  return 0;
}

static int sample_wheels(feWheelRail *g, char *err, size_t errlen) {
  double lo[2], hi[2];
  int nw = 0;
  for (int k = 0; k < 2; k++) {
    lo[k] = fe_profileYmin(g->spec.wheel[k]);
    hi[k] = fe_profileYmax(g->spec.wheel[k]);
    int n = (int)((hi[k] - lo[k]) / WHEEL_STEP) + 1;
    if (n > nw) nw = n;
  }
  g->nw = nw;
  g->ws = malloc(sizeof(double) * 4 * (size_t)nw);
  if (!g->ws) return fail(err, errlen, "wheelrail: out of memory");
  g->wz = g->ws + 2 * nw;
  for (int k = 0; k < 2; k++)
    for (int i = 0; i < nw; i++) {
      double s = lo[k] + (hi[k] - lo[k]) * i / (nw - 1);
      g->ws[k * nw + i] = s;
      g->wz[k * nw + i] = fe_profileEval(g->spec.wheel[k], s, NULL, NULL);
    }
  return 0;
}

/* ---------------------------------------------------------------- the gap scan (local axes) */

typedef struct { double c, sn, ut; } pose;   /* cos, sin of the local roll; tape point u */

static pose local_pose(const feWheelRail *g, int side, double dy, double dphi) {
  double dyl = side ? -dy : dy, th = side ? -dphi : dphi;
  return (pose){ cos(th), sin(th), g->u_tape[side] + dyl };
}

/* gap g(s), and g'(s), g''(s) along the wheel coordinate s */
static double gap_at(const feWheelRail *g, int side, const pose *p, double s, double *g1, double *g2) {
  double zw1, zw2, zw = fe_profileEval(g->spec.wheel[side], s, &zw1, &zw2);
  double u = p->ut + s * p->c - zw * p->sn, w = s * p->sn + zw * p->c;
  double u1 = p->c - zw1 * p->sn, w1 = p->sn + zw1 * p->c, u2 = -zw2 * p->sn, w2 = zw2 * p->c;
  double zr1, zr2, zr = fe_profileEval(g->spec.rail[side], u, &zr1, &zr2);
  if (g1) *g1 = w1 - zr1 * u1;
  if (g2) *g2 = w2 - zr2 * u1 * u1 - zr1 * u2;
  return w - zr;
}

/* Newton on g'(s) = 0 inside [a, b] */
static double refine_min(const feWheelRail *g, int side, const pose *p, double s, double a, double b) {
  for (int it = 0; it < 8; it++) {
    double g1, g2;
    gap_at(g, side, p, s, &g1, &g2);
    if (!(g2 > 0)) break;
    double t = s - g1 / g2;
    if (t < a) t = a;
    if (t > b) t = b;
    if (fabs(t - s) < 1e-12) { s = t; break; }
    s = t;
  }
  return s;
}

static double curvature(double d1, double d2) { return d2 / pow(1 + d1 * d1, 1.5); }

static feZone zone_at(const feWheelRail *g, int side, const pose *p, double s, double dz) {
  feZone z;
  double zw1, zw2, zw = fe_profileEval(g->spec.wheel[side], s, &zw1, &zw2);
  double u = p->ut + s * p->c - zw * p->sn;
  double zr1, zr2;
  fe_profileEval(g->spec.rail[side], u, &zr1, &zr2);
  z.gap = gap_at(g, side, p, s, NULL, NULL);
  z.pen = -(z.gap + dz);
  z.u_rail = u;
  z.s_wheel = s;
  z.delta = atan(zr1);
  z.r = g->r0[side] - zw;
  z.k_wheel = curvature(zw1, zw2);
  z.k_rail = -curvature(zr1, zr2);
  z.depth = z.depth2 = 0;
  z.share = z.share2 = 1;
  z.weight = 1;
  return z;
}

/* share of an indentation that two zones of depths own and other below their saddle split */
static double share(double own, double other) { return own + other > 0 ? own / (own + other) : 0; }

/* insert z into the list sorted by gap, at most max entries */
static void insert_zone(feZone *list, int *n, int max, feZone z) {
  int i = *n;
  if (i == max) {
    if (list[max - 1].gap <= z.gap) return;
    i = max - 1;
  } else {
    (*n)++;
  }
  while (i > 0 && list[i - 1].gap > z.gap) { list[i] = list[i - 1]; i--; }
  list[i] = z;
}

/* one side of a candidate minimum: the highest gap towards its neighbour on that side (the saddle),
   and that neighbour: another candidate, or the edge of the scan where the gap comes down again */
typedef struct {
  double top;     /* gap at the saddle (inf: none, the gap rises to the edge) */
  double nbgap;   /* gap of the neighbour beyond it */
} Saddle;

static const Saddle no_saddle = { INFINITY, 0 };

/* the saddle towards an edge of the scan where the gap ends at `edge` after rising to `top` */
static Saddle edge_saddle(double top, double edge) {
  return top > edge ? (Saddle){ top, edge } : no_saddle;
}

/* depths and shares of a candidate from its two saddles (contact_geometry.h, feZone) */
static void set_depths(feZone *z, Saddle a, Saddle b) {
  if (b.top < a.top) { Saddle t = a; a = b; b = t; }
  if (!isfinite(a.top)) return;
  double d1 = fmax(a.top - z->gap, 0), nb1 = fmax(a.top - a.nbgap, 0);
  z->depth = z->depth2 = d1;
  z->share = share(d1, nb1);
  if (!isfinite(b.top)) return;
  double d2 = fmax(b.top - z->gap, d1), nb2 = fmax(b.top - b.nbgap, 0);
  z->depth2 = d2;
  z->share2 = share(fmax(d2, d2 - d1 + nb1), nb2);   /* the merged region's depth below saddle 2 */
}

int fe_wheelrailScan(const feWheelRail *g, int side, double dy, double dphi, double dz, double tol,
                      feZone *zone, int maxzone) {
  pose p = local_pose(g, side, dy, dphi);
  const double *ws = g->ws + side * g->nw, *wz = g->wz + side * g->nw;
  const feProfile *rail = g->spec.rail[side];
  double ulo = fe_profileYmin(rail), uhi = fe_profileYmax(rail);
  double gm2 = INFINITY, gm1 = INFINITY, lowest = INFINITY;
  double top = -INFINITY, first = NAN, last = NAN;   /* highest gap since the last candidate or the
                                                        start of the run of samples on the rail; the
                                                        run's first and latest gaps */
  feZone cand[16];
  Saddle left[16], right[16];
  int nc = 0, prev = -1;                             /* the run's latest candidate */
  for (int i = 0; i <= g->nw; i++) {
    double gi = INFINITY;
    if (i < g->nw) {
      double u = p.ut + ws[i] * p.c - wz[i] * p.sn;
      if (u > ulo && u < uhi) gi = ws[i] * p.sn + wz[i] * p.c - fe_profileEval(rail, u, NULL, NULL);
    }
    if (!isfinite(gi)) {                             /* the run ends: the edge beyond its last zone */
      if (prev >= 0) right[prev] = edge_saddle(top, last);
      prev = -1;
      top = -INFINITY;
      first = NAN;
    } else if (isnan(first)) {
      first = gi;
    }
    if (i >= 2 && gm1 < gm2 && gm1 <= gi && isfinite(gm2) && isfinite(gi) && nc < 16) {
      double s = refine_min(g, side, &p, ws[i - 1], ws[i - 2], ws[i]);
      cand[nc] = zone_at(g, side, &p, s, dz);
      if (cand[nc].gap < lowest) lowest = cand[nc].gap;
      right[nc] = no_saddle;
      if (prev >= 0) {
        left[nc] = right[prev] = (Saddle){ top, 0 };
        left[nc].nbgap = cand[prev].gap;
        right[prev].nbgap = cand[nc].gap;
      } else {
        left[nc] = edge_saddle(top, first);
      }
      prev = nc++;
      top = gi;
    } else if (isfinite(gi)) {
      if (gi > top) top = gi;
      last = gi;
    }
    gm2 = gm1;
    gm1 = gi;
  }
  for (int k = 0; k < nc; k++) set_depths(&cand[k], left[k], right[k]);
  int n = 0;
  for (int k = 0; k < nc; k++)
    if (cand[k].gap <= lowest + tol) insert_zone(zone, &n, maxzone, cand[k]);
  return n;
}

/* ---------------------------------------------------------------- strips */

void fe_wheelrailGaps(const feWheelRail *g, int side, double dy, double dphi, double dz,
                       double u0, double du, int n, double *gap) {
  pose p = local_pose(g, side, dy, dphi);
  const feProfile *wheel = g->spec.wheel[side], *rail = g->spec.rail[side];
  double slo = fe_profileYmin(wheel), shi = fe_profileYmax(wheel);
  double s = u0 - p.ut;
  for (int k = 0; k < n; k++) {
    double u = u0 + k * du, zw = 0, zw1;
    if (k == 0 || !(s > slo && s < shi)) s = u - p.ut;
    for (int it = 0; it < 4; it++) {  /* the wheel point above u: p.ut + s c - zw(s) sn = u */
      zw = fe_profileEval(wheel, s, &zw1, NULL);
      s -= (p.ut + s * p.c - zw * p.sn - u) / (p.c - zw1 * p.sn);
    }
    zw = fe_profileEval(wheel, s, NULL, NULL);
    int inside = s > slo && s < shi && u > fe_profileYmin(rail) && u < fe_profileYmax(rail);
    gap[k] = inside ? s * p.sn + zw * p.c + dz - fe_profileEval(rail, u, NULL, NULL) : 1.0;
  }
}

/* ---------------------------------------------------------------- rigid wheelset */

void fe_wheelrailPoseCS(const feWheelRail *g, int side, double y, double z, double phi, double cphi,
                        double sphi, double *dy, double *dz, double *dphi) {
  double sg = side ? -1 : 1, rbar = 0.5 * (g->r0[0] + g->r0[1]), yt = g->y_tape[side], r0 = g->r0[side];
  *dy = y + sg * yt * cphi + r0 * sphi - sg * yt;
  *dz = z + rbar + sg * yt * sphi - r0 * cphi;
  *dphi = phi;
}

void fe_wheelrailPose(const feWheelRail *g, int side, double y, double z, double phi,
                       double *dy, double *dz, double *dphi) {
  fe_wheelrailPoseCS(g, side, y, z, phi, cos(phi), sin(phi), dy, dz, dphi);
}

/* lowest gap of one wheel with the wheelset at (y, z = 0, phi), plus its dz: the wheelset must move
   down by this for the wheel to touch */
static double side_clearance(const feWheelRail *g, int side, double y, double phi) {
  double dy, dz, dphi;
  feZone z[1];
  fe_wheelrailPose(g, side, y, 0, phi, &dy, &dz, &dphi);
  if (!fe_wheelrailScan(g, side, dy, dphi, 0, 0, z, 1)) return NAN;
  return z[0].gap + dz;
}

static double roll_residual(const feWheelRail *g, double y, double phi) {
  return side_clearance(g, FE_LEFT, y, phi) - side_clearance(g, FE_RIGHT, y, phi);
}

/* last point before phi_bad (residual not finite: a wheel off its rail) coming from phi_ok, by bisection */
static double last_finite(const feWheelRail *g, double y, double phi_ok, double phi_bad, double *f) {
  for (int it = 0; it < 40; it++) {
    double m = 0.5 * (phi_ok + phi_bad), fm = roll_residual(g, y, m);
    if (isfinite(fm)) { phi_ok = m; *f = fm; } else phi_bad = m;
  }
  return phi_ok;
}

/* a sign change of the roll residual on one side (dir = -1 or +1) of phi = 0 (residual f0 there): the
   half width doubled from ROLL_FIRST up to ROLL_MAX, stopping where a wheel leaves its rail. Returns 1
   with the bracket [a, b], else 0; *finite tells whether any residual on the way was finite */
static int roll_side(const feWheelRail *g, double y, double f0, double dir, double *a, double *fa, double *b,
                     double *fb, int *finite) {
  double last = 0, flast = f0;
  for (double h = ROLL_FIRST; h <= ROLL_MAX * (1 + 1e-9); h *= 2) {
    double phi = dir * h, f = roll_residual(g, y, phi);
    int edge = !isfinite(f) && isfinite(flast);
    if (edge) {   /* the edge of the rail: its last finite point */
      phi = last_finite(g, y, last, phi, &f);
      f = roll_residual(g, y, phi);
    }
    if (isfinite(f)) {
      *finite = 1;
      if (isfinite(flast) && f * flast <= 0) { *a = last; *fa = flast; *b = phi; *fb = f; return 1; }
      last = phi;
      flast = f;
    }
    if (edge) return 0;
  }
  return 0;
}

/* a bracket [a, b] of the roll residual's sign change, searched first on the side the residual at
   phi = 0 points to (it grows with phi: raising the left wheel opens its gap), then on the other.
   Returns 0, or FE_ROLL_OFF_RAIL if no roll tried puts both wheels over their rails, FE_ROLL_NO_ROOT if
   the residual does not change sign */
static int roll_bracket(const feWheelRail *g, double y, double *a, double *fa, double *b, double *fb) {
  double f0 = roll_residual(g, y, 0), first = f0 > 0 ? -1 : 1;
  int finite = isfinite(f0);
  if (f0 == 0) { *a = *b = 0; *fa = *fb = 0; return 0; }
  if (roll_side(g, y, f0, first, a, fa, b, fb, &finite) || roll_side(g, y, f0, -first, a, fa, b, fb, &finite)) return 0;
  return finite ? FE_ROLL_NO_ROOT : FE_ROLL_OFF_RAIL;
}

/* root of the roll residual by the Illinois variant of regula falsi inside the bracket */
static int solve_roll(const feWheelRail *g, double y, double *phi) {
  double a, b, fa, fb;
  int rc = roll_bracket(g, y, &a, &fa, &b, &fb);
  if (rc) return rc;
  if (fa == 0) b = a, fb = 0;
  int keep = 0;
  for (int it = 0; it < 100 && fb != 0 && fabs(b - a) > 1e-12; it++) {
    double c = (a * fb - b * fa) / (fb - fa), fc = roll_residual(g, y, c);
    if (!isfinite(fc)) return FE_ROLL_OFF_RAIL;
    if (fc * fb < 0) { a = b; fa = fb; keep = 0; }
    else if (++keep > 1) fa *= 0.5;
    b = c;
    fb = fc;
  }
  *phi = b;
  return 0;
}

/* gap at wheel coordinate s for pose p, +inf where the wheel point is off the rail */
static double gap_or_inf(const feWheelRail *g, int side, const pose *p, double s, double *zw) {
  const feProfile *rail = g->spec.rail[side];
  *zw = fe_profileEval(g->spec.wheel[side], s, NULL, NULL);
  double u = p->ut + s * p->c - *zw * p->sn;
  if (!(u > fe_profileYmin(rail) && u < fe_profileYmax(rail))) return INFINITY;
  return s * p->sn + *zw * p->c - fe_profileEval(rail, u, NULL, NULL);
}

/* rolling radius averaged over the wheel points whose gap is within `band` of the lowest gap gmin,
   weight band - (gap - gmin); wheel sampling intervals that may reach the band are sub-sampled */
static double band_radius(const feWheelRail *g, int side, const pose *p, double gmin, double band) {
  const double *ws = g->ws + side * g->nw;
  double sw = 0, swz = 0, reach = gmin + band + 1e-6;  /* 1 µm: how far a gap can dip between samples */
  for (int i = 0; i + 1 < g->nw; i++) {
    double z0, z1;
    if (fmin(gap_or_inf(g, side, p, ws[i], &z0), gap_or_inf(g, side, p, ws[i + 1], &z1)) > reach) continue;
    for (int k = 0; k < BAND_SUB; k++) {
      double s = ws[i] + (ws[i + 1] - ws[i]) * (k + 0.5) / BAND_SUB, zw, w = band - (gap_or_inf(g, side, p, s, &zw) - gmin);
      if (w > 0) { sw += w; swz += w * zw; }
    }
  }
  return sw > 0 ? g->r0[side] - swz / sw : (double)NAN;
}

int fe_wheelrailRigidSolve(const feWheelRail *g, double y, feRigid *out) {
  memset(out, 0, sizeof *out);
  out->y = y;
  double drop[2] = { 0, 0 };
  if (g->spec.no_roll) {  /* each wheel lowered onto its rail on its own, roll held at zero */
    drop[0] = side_clearance(g, FE_LEFT, y, 0);
    drop[1] = side_clearance(g, FE_RIGHT, y, 0);
    if (!isfinite(drop[0]) || !isfinite(drop[1])) return FE_ROLL_OFF_RAIL;
    out->z = -0.5 * (drop[0] + drop[1]);
    drop[0] -= -out->z;
    drop[1] -= -out->z;
  } else {
    int rc = solve_roll(g, y, &out->phi);
    if (rc) return rc;
    out->z = -side_clearance(g, FE_LEFT, y, out->phi);
  }
  for (int k = 0; k < 2; k++) {
    double dy, dz, dphi;
    fe_wheelrailPose(g, k, y, out->z - drop[k], out->phi, &dy, &dz, &dphi);
    out->nzone[k] = fe_wheelrailScan(g, k, dy, dphi, dz, g->spec.rigid_tol, out->zone[k], FE_MAXZONE);
    int n = 0;  /* keep the zones in contact within the tolerance */
    for (int i = 0; i < out->nzone[k]; i++) if (out->zone[k][i].gap + dz <= g->spec.rigid_tol) n++;
    out->nzone[k] = n;
    out->r[k] = out->zone[k][0].r;
    if (g->spec.r_band > 0 && n > 0) {
      pose p = local_pose(g, k, dy, dphi);
      double rb = band_radius(g, k, &p, out->zone[k][0].gap, g->spec.r_band);
      if (isfinite(rb)) out->r[k] = rb;
    }
  }
  out->dr = out->r[0] - out->r[1];
  out->ddelta = out->zone[0][0].delta - out->zone[1][0].delta;
  return 0;
}

const feRigid *fe_wheelrailRigidNode(const feWheelRail *g, int i) {
  return i >= 0 && i < g->ndy ? &g->rig[i] : NULL;
}

double fe_wheelrailDeltaR(const feWheelRail *g, double y) {
  double x = (y - g->dy_lo) / g->ddy;
  if (x <= 0) return g->rig[0].dr;
  if (x >= g->ndy - 1) return g->rig[g->ndy - 1].dr;
  int i = (int)x;
  double a = x - i;
  return (1 - a) * g->rig[i].dr + a * g->rig[i + 1].dr;
}

/* ---------------------------------------------------------------- zone tables and lookup */

static int build_tables(feWheelRail *g, char *err, size_t errlen) {
  size_t nodes = (size_t)g->ndy * (size_t)g->nphi;
  for (int k = 0; k < 2; k++) {
    g->tab[k] = calloc(nodes * FE_MAXZONE, sizeof(feZone));
    g->tabn[k] = calloc(nodes, 1);
    if (!g->tab[k] || !g->tabn[k]) return fail(err, errlen, "wheelrail: out of memory");
    for (int j = 0; j < g->nphi; j++)
      for (int i = 0; i < g->ndy; i++) {
        size_t node = (size_t)j * (size_t)g->ndy + (size_t)i;
        double dyl = g->dy_lo + i * g->ddy, thl = g->phi_lo + j * g->dphi;
        /* tables are in local axes: pass track axes so that local_pose gives back (dyl, thl) */
        double dy = k ? -dyl : dyl, dphi = k ? -thl : thl;
        g->tabn[k][node] = (unsigned char)fe_wheelrailScan(g, k, dy, dphi, 0, g->spec.zone_tol,
                                                           g->tab[k] + node * FE_MAXZONE, FE_MAXZONE);
      }
  }
  return 0;
}

/* the zone fields that are interpolated (every one but pen and weight) */
#define ZONE_FIELDS(X) X(gap) X(u_rail) X(s_wheel) X(delta) X(r) X(k_wheel) X(k_rail) \
  X(depth) X(share) X(depth2) X(share2)

/* the shares split the load measure of an interpenetration region, p^1.5 (Hertz: N ~ p^1.5), so
   two zones that split one region carry together about what one zone would */
static double load_measure(double p) { return p * sqrt(p); }


static double indentation(const feZone *z, double pen) {
  double d1 = z->depth, d2 = fe_max(z->depth2, d1);
  if (!(pen > d1) || (z->share >= 1 && z->share2 >= 1)) return z->weight * pen;   /* its own alone */
  double x1 = load_measure(d1), x2 = load_measure(fe_min(pen, d2));
  double x = x1 + z->share * (x2 - x1 + z->share2 * (pen > d2 ? load_measure(pen) - load_measure(d2) : 0.0));
  double c = fe_cubeRoot(x);
  return z->weight * c * c;
}

double fe_zoneIndentation(const feZone *z) { return indentation(z, z->pen); }

/* A group of zones taken for one zone of the blend: its member in each of up to four lists (table
   corners, or rail profiles), and a key to pair it by (the members' mean rail position). */
typedef struct {
  unsigned char z[4];   /* index + 1 of the member in each list (0: none) */
  double key;
  int n;
} Group;

static int groups_of(const feZone *list, int count, int slot, Group *g) {
  for (int i = 0; i < count; i++) {
    memset(&g[i], 0, sizeof(Group));
    g[i].z[slot] = (unsigned char)(i + 1);
    g[i].key = list[i].u_rail;
    g[i].n = 1;
  }
  return count;
}

/* pairs groups of a and b, closest pairs first (within tol); the pairing depends on the zone lists
   only, never on the blend weights, so the blend is continuous in them */
static int pair_groups(const Group *a, int na, const Group *b, int nb, double tol, Group *out) {
  int match[FE_MAXBLEND];
  unsigned used = 0;
  for (int i = 0; i < na; i++) match[i] = -1;
  for (;;) {
    int bi = -1, bj = -1;
    double bd = tol;
    for (int i = 0; i < na; i++) {
      if (match[i] >= 0) continue;
      for (int j = 0; j < nb; j++) {
        double d = fabs(a[i].key - b[j].key);
        if (!(used >> j & 1u) && d < bd) { bd = d; bi = i; bj = j; }
      }
    }
    if (bi < 0) break;
    match[bi] = bj;
    used |= 1u << bj;
  }
  int n = 0;
  for (int i = 0; i < na && n < FE_MAXBLEND; i++) {
    out[n] = a[i];
    const Group *m = match[i] >= 0 ? &b[match[i]] : NULL;
    if (m) {
      for (int k = 0; k < 4; k++) if (m->z[k]) out[n].z[k] = m->z[k];
      out[n].key = (a[i].key * a[i].n + m->key * m->n) / (a[i].n + m->n);
      out[n].n = a[i].n + m->n;
    }
    n++;
  }
  for (int j = 0; j < nb && n < FE_MAXBLEND; j++)
    if (!(used >> j & 1u)) out[n++] = b[j];
  return n;
}

/* the groups of cell (i, j): zones paired along y within each roll row, then the rows across */
static int corner_groups(const feWheelRail *g, int side, int i, int j, Group *all) {
  size_t n0 = (size_t)j * (size_t)g->ndy + (size_t)i, n1 = n0 + (size_t)g->ndy;
  const size_t node[4] = { n0, n0 + 1, n1, n1 + 1 };
  Group c[4][FE_MAXZONE], row[2][2 * FE_MAXZONE];
  int nc[4], nr[2];
  for (int k = 0; k < 4; k++)
    nc[k] = groups_of(g->tab[side] + node[k] * FE_MAXZONE, g->tabn[side][node[k]], k, c[k]);
  for (int r = 0; r < 2; r++)
    nr[r] = pair_groups(c[2 * r], nc[2 * r], c[2 * r + 1], nc[2 * r + 1], MATCH_DU, row[r]);
  return pair_groups(row[0], nr[0], row[1], nr[1], MATCH_DU_ROLL, all);
}

/* the zone fields that are blended (every one but pen and weight) */
#define ZONE_FIELDS(X) X(gap) X(u_rail) X(s_wheel) X(delta) X(r) X(k_wheel) X(k_rail) \
  X(depth) X(share) X(depth2) X(share2)

/* one zone per group: the fields are the weighted means over the members (member k + 1 of list l
   in zmap[4 q + l], 0: none; list weights w times the members' own), its weight their sum: a zone
   missing from some lists fades out towards them */
static int mix(const unsigned char *zmap, int ng, const feZone *const list[4], const double w[4],
               feZone *out) {
  int m = 0;
  for (int q = 0; q < ng; q++) {
    feZone *z = &out[m];
    double sum = 0;
#define ZERO(f) z->f = 0;
    ZONE_FIELDS(ZERO)     /* 0 + w f is w f exactly: no branch on the first member */
#undef ZERO
    for (int l = 0; l < 4; l++) {
      int k = zmap[4 * q + l];
      if (!k || !(w[l] > 0)) continue;
      const feZone *a = &list[l][k - 1];
      double wz = w[l] * a->weight;
#define ACCUMULATE(f) z->f += wz * a->f;
      ZONE_FIELDS(ACCUMULATE)
#undef ACCUMULATE
      sum += wz;
    }
    if (!(sum > 0)) continue;
    double inv = 1 / sum;
#define NORMALISE(f) z->f *= inv;
    ZONE_FIELDS(NORMALISE)
#undef NORMALISE
    z->weight = sum;
    z->pen = 0;
    m++;
  }
  return m;
}

int fe_wheelrailBlend(const feZone *a, int na, const feZone *b, int nb, double t, feZone *out) {
  Group ga[FE_MAXBLEND], gb[FE_MAXBLEND], g[FE_MAXBLEND];
  unsigned char zmap[4 * FE_MAXBLEND];
  const feZone *list[4] = { a, b, NULL, NULL };
  const double w[4] = { 1 - t, t, 0, 0 };
  na = groups_of(a, na < FE_MAXBLEND ? na : FE_MAXBLEND, 0, ga);
  nb = groups_of(b, nb < FE_MAXBLEND ? nb : FE_MAXBLEND, 1, gb);
  int n = pair_groups(ga, na, gb, nb, MATCH_DU_RAIL, g);
  for (int q = 0; q < n; q++) memcpy(zmap + 4 * q, g[q].z, 4);
  return mix(zmap, n, list, w, out);
}

static double cell(double x, double lo, double h, int n, int *i) {
  double f = (x - lo) / h;
  if (!(f > 0)) f = 0;   // (a NaN pose: the first cell, and NaN results for the state's check)
  if (f > n - 1) f = n - 1;
  *i = (int)f;
  if (*i > n - 2) *i = n - 2;
  return f - *i;
}

int fe_wheelrailZonesAll(const feWheelRail *g, int side, double dy, double dphi, feZone *zone) {
  double dyl = side ? -dy : dy, thl = side ? -dphi : dphi;
  int i, j;
  double a = cell(dyl, g->dy_lo, g->ddy, g->ndy, &i), b = cell(thl, g->phi_lo, g->dphi, g->nphi, &j);
  size_t c = (size_t)j * (size_t)g->ndy + (size_t)i, up = c + (size_t)g->ndy;
  const feZone *t = g->tab[side];
  const feZone *list[4] = { t + c * FE_MAXZONE, t + (c + 1) * FE_MAXZONE, t + up * FE_MAXZONE,
                            t + (up + 1) * FE_MAXZONE };
  const double w[4] = { (1 - a) * (1 - b), a * (1 - b), (1 - a) * b, a * b };
  return mix(g->cellz[side] + c * FE_MAXBLEND * 4, g->celln[side][c], list, w, zone);
}

int fe_wheelrailInContact(const feZone *all, int n, double dz, feZone *zone, int maxzone) {
  int m = 0;
  for (int k = 0; k < n; k++) {
    double pen = -(all[k].gap + dz);
    if (!(pen > 0)) continue;
    int i = m;
    if (m == maxzone) {                  /* full: replace the shallowest if this one is deeper */
      i = 0;
      for (int j = 1; j < m; j++) if (zone[j].pen < zone[i].pen) i = j;
    }
    double eff = indentation(&all[k], pen);
    if (!(eff > 0) || (m == maxzone && !(eff > zone[i].pen))) continue;
    zone[i] = all[k];
    zone[i].pen = eff;
    if (m < maxzone) m++;
  }
  return m;
}

int fe_wheelrailZones(const feWheelRail *g, int side, double dy, double dphi, double dz,
                       feZone *zone, int maxzone) {
  feZone all[FE_MAXBLEND];
  int n = fe_wheelrailZonesAll(g, side, dy, dphi, all);
  return fe_wheelrailInContact(all, n, dz, zone, maxzone);
}

/* the pairing of the zones at the corners of every cell, once (it depends on the tables only) */
static int build_cells(feWheelRail *g, char *err, size_t errlen) {
  size_t cells = (size_t)g->ndy * (size_t)g->nphi;
  for (int k = 0; k < 2; k++) {
    g->cellz[k] = calloc(cells * FE_MAXBLEND * 4, 1);
    g->celln[k] = calloc(cells, 1);
    if (!g->cellz[k] || !g->celln[k]) return fail(err, errlen, "wheelrail: out of memory");
    for (int j = 0; j + 1 < g->nphi; j++)
      for (int i = 0; i + 1 < g->ndy; i++) {
        size_t c = (size_t)j * (size_t)g->ndy + (size_t)i;
        Group all[FE_MAXBLEND];
        int n = corner_groups(g, k, i, j, all);
        g->celln[k][c] = (unsigned char)n;
        for (int q = 0; q < n; q++)
          for (int l = 0; l < 4; l++) g->cellz[k][(c * FE_MAXBLEND + (size_t)q) * 4 + (size_t)l] = all[q].z[l];
      }
  }
  return 0;
}

/* ---------------------------------------------------------------- build */

static void fill_defaults(feWheelRailSpec *s) {
  s->gauge = pick(s->gauge, 1.435);
  s->flange_back = pick(s->flange_back, 1.360);
  s->dy_max = pick(s->dy_max, 0.012);
  s->ddy = pick(s->ddy, 1e-4);
  s->dphi_max = pick(s->dphi_max, 0.02);
  if (s->nphi < 3) s->nphi = 21;
  if (!(s->nphi & 1)) s->nphi++;
  s->zone_tol = pick(s->zone_tol, 1e-3);
  s->rigid_tol = pick(s->rigid_tol, 5e-5);
}

static int build_rigid(feWheelRail *g, char *err, size_t errlen) {
  g->rig = calloc((size_t)g->ndy, sizeof(feRigid));
  if (!g->rig) return fail(err, errlen, "wheelrail: out of memory");
  for (int i = 0; i < g->ndy; i++) {
    double y = g->dy_lo + i * g->ddy;
    int rc = fe_wheelrailRigidSolve(g, y, &g->rig[i]);
    if (rc == FE_ROLL_NO_ROOT)
      return fail(err, errlen, "wheelrail: no rigid contact at y = %.2f mm (no wheelset roll within +-%.3f rad "
                  "puts both wheels on their rails at once; reduce dy_max)", y * 1e3, ROLL_MAX);
    if (rc)
      return fail(err, errlen, "wheelrail: no rigid contact at y = %.2f mm (a wheel misses its rail: the profiles "
                  "do not meet at this shift; reduce dy_max)", y * 1e3);
  }
  return 0;
}

int fe_wheelrailBuild(feWheelRail *g, const feWheelRailSpec *spec, char *err, size_t errlen) {
  memset(g, 0, sizeof *g);
  g->spec = *spec;
  fill_defaults(&g->spec);
  const feWheelRailSpec *s = &g->spec;
  if (!(s->dy_max > 0 && s->dy_max <= FE_GEO_DY_MAX))   // checked before the table size is converted to int
    return fail(err, errlen, "wheelrail: dy_max = %g m, expected > 0 and at most %g m", s->dy_max, FE_GEO_DY_MAX);
  if (!(s->ddy >= s->dy_max / FE_GEO_STEPS_MAX && s->ddy <= s->dy_max))
    return fail(err, errlen, "wheelrail: ddy = %g m, expected dy_max / %d = %g m to dy_max = %g m", s->ddy,
                FE_GEO_STEPS_MAX, s->dy_max / FE_GEO_STEPS_MAX, s->dy_max);
  g->ndy = 2 * (int)lround(s->dy_max / s->ddy) + 1;
  g->ddy = s->ddy;
  g->dy_lo = -(g->ndy / 2) * s->ddy;
  g->nphi = s->nphi;
  g->dphi = 2 * s->dphi_max / (s->nphi - 1);
  g->phi_lo = -s->dphi_max;
  int rc = place(g, err, errlen);
  if (!rc) rc = sample_wheels(g, err, errlen);
  if (!rc) rc = build_rigid(g, err, errlen);
  if (!rc && !s->rigid_only) rc = build_tables(g, err, errlen);
  if (!rc && !s->rigid_only) rc = build_cells(g, err, errlen);
  if (rc) fe_wheelrailFree(g);
  return rc;
}

void fe_wheelrailFree(feWheelRail *g) {
  free(g->ws);
  free(g->rig);
  for (int k = 0; k < 2; k++) { free(g->tab[k]); free(g->tabn[k]); free(g->cellz[k]); free(g->celln[k]); }
  memset(g, 0, sizeof *g);
}
