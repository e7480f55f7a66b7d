/* The wheel-rail contact stage of the step (see contact.h): pose, zones, normal force through a
   serial stiffness, creepages and creep forces, forces on the wheelset, the Jacobians the implicit
   update needs and the sub-steps each wheelset's contact calls for (step_wheelset.c integrates them).
   No allocation. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "contact.h"
#include "contact_mhstrips.h"
#include "contact_table.h"
#include "fastmath.h"
#include "track_frame.h"

_Static_assert(FE_WOUT == FE_NWOUT, "model.h FE_NWOUT must match contact.h FE_WOUT");

const char *const fe_wheel_out_names[FE_WOUT] = {
  "N", "Q", "Y", "YQ", "xi", "eta", "spin", "Fx", "Fy", "Mz", "a", "b", "p0", "Tg",
  "u_rail", "s_wheel", "delta", "r", "pen", "nzone", "rail_y", "rail_z", "rail_phi"
};
const char *const fe_wheel_out_units[FE_WOUT] = {
  "N", "N", "N", "-", "-", "-", "1/m", "N", "N", "N m", "m", "m", "Pa", "N",
  "m", "m", "rad", "m", "m", "-", "m", "m", "rad"
};

static void series_table(feContact *c);

/* fmax inlined (a library call at -O2): the number of the two when one is NaN */
static inline double max_num(double a, double b) { return a >= b || b != b ? a : b; }

void fe_contactDefaults(feContact *c) {
  memset(c, 0, sizeof(*c));
  c->kind = FE_CONTACT_MULTIHERTZ;
  c->law = FE_CREEP_POLACH;
  c->mu = 0.3;
  c->E = 2.1e11;
  c->nu = 0.28;
  c->G = c->E / (2 * (1 + c->nu));
  c->Estar = fe_hertzEstar(c->E, c->nu, c->E, c->nu);
  c->k_serial = 2e9;
  c->c_normal = 2e5;
  c->vmin = FE_CREEP_VMIN;
  c->jerk_tol = 20e3;
  c->max_substeps = 32;
  c->fastsim_flex = FE_FASTSIM_BLEND;   // validated against CONTACT (Manchester ): FX within 4 %
  c->implicit_speed = 5;
  fe_contactPrepare(c);
}

static const double kalker_gmin = 1.0 / 60;   // tables cover min(a/b, b/a) in [1/60, 1]

void fe_contactPrepare(feContact *c) {
  c->G = c->G_creep > 0 ? c->G_creep : c->E / (2 * (1 + c->nu));
  for (int i = 0; i < 3; i++) c->creep_factor[i] = c->creep_factor[i] > 0 ? c->creep_factor[i] : 1;
  c->Estar = fe_hertzEstar(c->E, c->nu, c->E, c->nu);
  fe_hertzTableInit(&c->hertz);
  series_table(c);
  int n = c->fastsim_n > 0 ? c->fastsim_n : FE_FASTSIM_NX;
  fe_fastsimGrid(n, c->fastsim_n > 0 ? n : FE_FASTSIM_NY, FE_FASTSIM_ELLIPTIC, &c->grid);
  for (int w = 0; w < c->nwheelset && c->cone; w++) {
    feCone *cn = &c->cone[w];
    cn->delta = atan(cn->conicity);
    cn->sd = sin(cn->delta);
    cn->cd = cos(cn->delta);
    if (cn->a_ref > 0 && cn->b_ref > 0) fe_kalkerCoef(cn->a_ref / cn->b_ref, c->nu, &cn->kalker);
  }
  for (int i = 0; i < FE_KALKER_NTAB; i++) {
    double g = kalker_gmin + (1 - kalker_gmin) * i / (FE_KALKER_NTAB - 1);
    fe_kalkerCoef(g, c->nu, &c->kalker[0][i]);       // a <= b
    fe_kalkerCoef(1 / g, c->nu, &c->kalker[1][i]);   // a > b
  }
}

/* Kalker's coefficients at a/b, interpolated linearly in the axis ratio g = min(a/b, b/a) */
static void kalker_lookup(const feContact *c, double aob, feKalkerCoef *k) {
  int longer = aob > 1;
  double g = longer ? 1 / aob : aob;
  if (!(g >= kalker_gmin)) { fe_kalkerCoef(aob, c->nu, k); return; }
  const double per_node = (FE_KALKER_NTAB - 1) / (1 - kalker_gmin);   // a product, not a division
  double x = (g - kalker_gmin) * per_node;
  int i = (int)x;
  if (i >= FE_KALKER_NTAB - 1) i = FE_KALKER_NTAB - 2;
  double w = x - i;
  const feKalkerCoef *a = &c->kalker[longer][i], *b = &c->kalker[longer][i + 1];
  k->C11 = a->C11 + w * (b->C11 - a->C11);
  k->C22 = a->C22 + w * (b->C22 - a->C22);
  k->C23 = a->C23 + w * (b->C23 - a->C23);
  k->C33 = a->C33 + w * (b->C33 - a->C33);
}

/* the root alpha in (0, 1] of alpha^2 + s alpha^3 = 1 (s > 0): bisection to the last bit */
static double series_alpha(double s) {
  double lo = 0, hi = 1;
  for (int it = 0; it < 200 && hi - lo > 0; it++) {
    double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    if (mid * mid * (1 + s * mid) > 1) hi = mid; else lo = mid;
  }
  return 0.5 * (lo + hi);
}

static void series_table(feContact *c) {
  for (int i = 0; i <= FE_SERIES_NTAB; i++)
    c->series_alpha[i] = series_alpha(ldexp(1 + (i % 256) / 256.0, i / 256 + FE_SERIES_EMIN));
}

/* elastic approach x of the Hertz contact in series with the serial stiffness ks under a total
   approach dn: K x^1.5 = ks (dn - x), solved for t = sqrt(x): K t^3 + ks t^2 - ks dn = 0, a convex,
   increasing cubic for t > 0. With t = alpha sqrt(dn) it reads alpha^2 + s alpha^3 = 1, s = K
   sqrt(dn) / ks: alpha from the table (c->series_alpha, linear in s between the nodes, within
   8.5e-7), then Halley's steps; outside the table, or without it, from t = sqrt(dn) above the root.
   Halley converges cubically, the relative error after a step within |step / t|^3 here (the
   cubic's f'''/(6 f') <= 1/3 and f''/(2 f') <= 1): a step below 2e-6 t leaves less than 1e-17,
   round-off, so one step ends it from the table. Returns t (x = t^2) */
static double series_root(const feContact *c, double K, double ks, double dn) {
  double t0 = sqrt(dn), t = t0, kd = ks * dn, s = K * t0 * (1 / ks);   // 1 / ks beside the sqrt
  uint64_t bits;
  memcpy(&bits, &s, sizeof(bits));
  int64_t node = (int64_t)(bits >> 44) - ((int64_t)(1023 + FE_SERIES_EMIN) << 8);   // 256 e + j
  if (node >= 0 && node < FE_SERIES_NTAB) {
    double f = (double)(bits & ((1ULL << 44) - 1)) * 0x1p-44;   // position in the cell, [0, 1)
    double a0 = c->series_alpha[node], a1 = c->series_alpha[node + 1];
    if (a0 > 0 && a1 > 0) t = t0 * (a0 + f * (a1 - a0));
  }
  for (int it = 0; it < 30; it++) {
    double kt = K * t, h = (kt + ks) * t * t - kd, dh = (3 * kt + 2 * ks) * t, d2h = 6 * kt + 2 * ks;
    double step = 2 * h * dh / (2 * dh * dh - h * d2h);
    t -= step;
    if (fabs(step) <= 2e-6 * t) break;
  }
  return max_num(t, 0);
}

typedef struct {          // what limits the step of a wheelset on its contacts
  double kn;              // normal stiffness, sum over zones [N/m]
  double C[36];           // creep damping matrix of the wheelset's DOFs, d(-Q)/dv of the linear
                          // creep forces: it grows as 1/V at low speed (row-major, 6 x 6); formed
                          // for the patches below implicit_speed or beyond c_limit, else 0
  double K[36];           // normal contact stiffness matrix d(-Q)/dq (formed with C)
  double Kwr[36];         // with rail masses: coupling of the wheelset DOFs (rows) to the six rail
  double Krr[36];         //   DOFs (y z phi left, y z phi right), and between the rail DOFs
  double kn_side[2];      // normal stiffness of each wheel's zones [N/m]
} Stiffness;

/* adds the linear creep damping of one patch: C += B' K B / V_ref, with B the slip velocities
   (longitudinal, lateral in the contact plane, spin) per wheelset velocity and K Kalker's
   f11, f22, f23, f33 (Mz = f23 eta - f33 phi) */
static void add_creep_damping(Stiffness *st, const double B[3][6], double f11, double f22, double f23,
                              double f33, double vr, int spin_moment) {
  const double K[3][3] = { { f11, 0, 0 }, { 0, f22, f23 }, { 0, -f23 * spin_moment, f33 * spin_moment } };
  double KB[3][6];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 6; j++) KB[i][j] = (K[i][0] * B[0][j] + K[i][1] * B[1][j] + K[i][2] * B[2][j]) / vr;
  for (int a = 0; a < 6; a++)
    for (int b = 0; b < 6; b++) st->C[6 * a + b] += B[0][a] * KB[0][b] + B[1][a] * KB[1][b] + B[2][a] * KB[2][b];
}

typedef struct {          // one zone in contact, before the creep law
  double N;               // normal force [N]
  double a, b, p0;        // ellipse [m], peak pressure [Pa]
  double delta;           // contact angle [rad]
  double sd, cd;          // its sine and cosine
  double yc, r;           // lateral position from the wheelset CoG [m], rolling radius [m]
  double u_rail, s_wheel; // positions on the rail and wheel profiles [m]
  const feKalkerCoef *kalker;  // fixed coefficients (cone), or NULL: from the table
  double kn;              // normal stiffness of the series pair [N/m]
  const feStripsWheel *sw;     // semi-Hertzian: the strips, patch ip of them (else NULL)
  int ip;
  double *adh;            // semi-Hertzian: adhesion share per strip out (may be NULL)
} Patch;

/* normal problem of one zone: Hertz in series with the serial stiffness */
static int normal_problem(const feContact *c, const feZone *z, double yc, Patch *p) {
  double sd, cd;
  fe_angleSinCos(z->delta, &sd, &cd);
  double dn = z->pen * cd;
  double A, B;
  if (!(dn > 0)) return 0;
  A = 0.5 * cd / z->r;                     // the wheel's rolling-direction curvature cos(delta)/r
  B = 0.5 * (z->k_wheel + z->k_rail);
  B = max_num(B, FE_HERTZ_TAB_RMIN * A);      // conformal limit: a very slender ellipse
  double a1, b1, K1;                       // the Hertz solution at unit approach, scaled by sqrt(x)
  if (!fe_hertzUnitTab(&c->hertz, A, B, c->Estar, &a1, &b1, &K1)) {
    feHertz h1;
    if (fe_hertzApproachTab(&c->hertz, A, B, c->Estar, 1.0, &h1) != FE_HERTZ_OK) return 0;
    a1 = h1.a, b1 = h1.b, K1 = h1.N;
  }
  double sx = series_root(c, K1, c->k_serial, dn), x = sx * sx;
  if (!(x > 0)) return 0;
  p->N = c->k_serial * (dn - x);
  p->a = a1 * sx;
  p->b = b1 * sx;
  p->p0 = 1.5 * p->N / (M_PI * p->a * p->b);
  p->delta = z->delta;
  p->sd = sd;
  p->cd = cd;
  p->yc = yc;
  p->r = z->r;
  p->u_rail = z->u_rail;
  p->s_wheel = z->s_wheel;
  p->kalker = NULL;
  p->sw = NULL;            // an ellipse, not strips
  p->adh = NULL;
  double kh = 1.5 * K1 * sx;                // the pair in series: ks kh / (ks + kh)
  p->kn = c->k_serial * kh / (c->k_serial + kh);
  return 1;
}

/* tangential problem of a patch and its force and moment on the wheelset, added to r */
static void patch_forces(const feContact *c, const Patch *p, int side, const feWheelsetKin *k,
                         feWheelResult *r, Stiffness *st, int main_zone) {
  double sg = side ? -1 : 1, sd = p->sd, cd = p->cd;
  const double *q = k->q, *v = k->v;
  double spin = k->V / k->r0 + v[4];
  double roll_rate = v[3] + k->frame_roll, yaw_rate = v[5] + k->frame_yaw;   // absolute
  // a yawed wheel touches a straight rail where its surface normal is square to the rail: the
  // contact leads the axle by x_c = sg r tan(delta) psi (flange contact of a yawed wheelset)
  double xc = sg * p->r * (sd / cd) * q[5];
  // slip velocity of the wheel at the contact relative to the (fixed) rail, track frame
  double sx = v[0] + k->V - spin * p->r - yaw_rate * p->yc;
  double sy = v[1] + roll_rate * p->r - spin * q[5] * p->r + yaw_rate * xc;
  double sz = v[2] + roll_rate * p->yc - spin * xc;
  double n[3] = { 0, -sg * sd, cd }, t[3] = { 0, cd, sg * sd };
  // wheel angular velocity about the normal: the spin axis rolled by phi, and the yaw rate
  double wn = spin * (-sg * sd + q[3] * cd) + yaw_rate * cd;
  // normal damping on the rate of approach (the rail's own shape passing under the wheel included)
  const double *rr = k->rail_rate[side];
  // never more than the elastic force either way: the zone never pulls, and a zone born (or dying)
  // at zero elastic force carries no damping force, so the total stays continuous
  double damping = c->c_normal * ((sy - rr[0]) * n[1] + (sz - rr[1]) * n[2]);
  double dc = damping < p->N ? damping : p->N;   // fmax(-N, fmin(N, damping)) inlined (N finite,
  dc = dc > -p->N ? dc : -p->N;                   // a NaN damping gives N as fmin does)
  double N = p->N - dc;
  feCreepInput in = { .a = p->a, .b = p->b, .N = N, .mu = c->mu, .G = c->G, .nu = c->nu,
                      .flex = c->fastsim_flex, .nx = c->grid.nx, .ny = c->grid.ny, .grid = &c->grid };
  feKalkerCoef kc;
  if (p->kalker) kc = *p->kalker;
  else kalker_lookup(c, p->a / p->b, &kc);
  kc.C11 *= c->creep_factor[0];            // the creep coefficient factors (1: Kalker's)
  kc.C22 *= c->creep_factor[1];
  kc.C23 *= c->creep_factor[2];
  in.coef = &kc;
  fe_creepages(sx, sy * t[1] + sz * t[2], wn, k->V, c->vmin, &in);
  feCreepResult cr;
  // on the strips, in the patch's tangent plane as the half-space theory has it (Kalker's rigid slip
  // xi - phi y, eta + phi x about the force centre): the strips' own rolling radii would add the
  // profile's curvature across a wide conformal patch, a longitudinal creepage even in y that the
  // planar problem (and CONTACT's reference solution) has not, and put the spin's longitudinal slip
  // on L1 instead of FASTSIM's L3 (doc/validation.md, A-2.2 at y = 0)
  if (p->sw && (c->law == FE_CREEP_FASTSIM || c->law == FE_CREEP_SHE))
    fe_stripsCreep(&p->sw->s, &p->sw->n, p->ip, &in, c->law == FE_CREEP_SHE, NULL, &cr, p->adh);
  else if (fe_creepForces(c->law, &in, &cr) != FE_CREEP_OK) memset(&cr, 0, sizeof(cr));
  if (c->no_spin_moment) cr.Mz = 0;
  double f[3] = { cr.Fx, cr.Fy * t[1] + N * n[1], cr.Fy * t[2] + N * n[2] };
  double rc[3] = { xc, p->yc, -p->r };
  r->force[0] += f[0];
  r->force[1] += f[1];
  r->force[2] += f[2];
  r->force[3] += rc[1] * f[2] - rc[2] * f[1] + cr.Mz * n[0];
  r->force[4] += rc[2] * f[0] - rc[0] * f[2] + cr.Mz * n[1];
  r->force[5] += rc[0] * f[1] - rc[1] * f[0] + cr.Mz * n[2];
  st->kn += p->kn;
  double vr = fe_creepageReferenceSpeed(k->V, c->vmin);
  if (!c->explicit_only &&
      (fabs(k->V) < c->implicit_speed || c->G * p->a * p->b * kc.C11 > k->c_limit * vr)) {   // vr > 0
    double ab = p->a * p->b, cc = sqrt(ab);
    double f11 = c->G * ab * kc.C11, f22 = c->G * ab * kc.C22, f23 = c->G * ab * cc * kc.C23;
    double f33 = c->G * ab * ab * kc.C33;
    const double B[3][6] = { { 1, 0, 0, 0, -p->r, -p->yc },
                             { 0, cd, sg * sd, cd * p->r + sg * sd * p->yc, 0, cd * xc },
                             { 0, 0, 0, 0, -sg * sd + q[3] * cd, cd } };
    add_creep_damping(st, B, f11, f22, f23, f33, vr, !c->no_spin_moment);
    // the normal approach per wheelset DOF, and its stiffness kn D'D
    const double D[6] = { 0, n[1], n[2], n[1] * p->r + n[2] * p->yc, 0, 0 };
    for (int a = 0; a < 6; a++)
      for (int b = 0; b < 6; b++) st->K[6 * a + b] += p->kn * D[a] * D[b];
    if (c->rail.on) {   // the rail head moves with the rail mass: y - h phi, z
      const double Dr[3] = { n[1], n[2], -c->rail.h * n[1] };
      int o = 3 * side;
      for (int a = 0; a < 6; a++)
        for (int b = 0; b < 3; b++) st->Kwr[6 * a + o + b] -= p->kn * D[a] * Dr[b];
      for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) st->Krr[6 * (o + a) + o + b] += p->kn * Dr[a] * Dr[b];
    }
  }
  st->kn_side[side] += p->kn;
  if (r->npatch < FE_MAXCONTACT)
    r->patch[r->npatch++] = (fePatch){ N, p->a, p->b, p->p0, p->delta, p->u_rail, p->s_wheel,
                                       p->r, in.xi, in.eta, in.phi, cr.Fx, cr.Fy, cr.Mz };
  double *o = r->out;
  o[FE_W_N] += N;
  o[FE_W_TG] += cr.Tg + cr.Tg_spin;
  if (!main_zone) return;
  o[FE_W_XI] = in.xi;
  o[FE_W_ETA] = in.eta;
  o[FE_W_SPIN] = in.phi;
  o[FE_W_FX] = cr.Fx;
  o[FE_W_FY] = cr.Fy;
  o[FE_W_MZ] = cr.Mz;
  o[FE_W_A] = p->a;
  o[FE_W_B] = p->b;
  o[FE_W_P0] = p->p0;
  o[FE_W_DELTA] = p->delta;
  o[FE_W_R] = p->r;
}

static void finish_outputs(int side, feWheelResult *r) {
  double sg = side ? -1 : 1;
  r->out[FE_W_Q] = r->force[2];
  r->out[FE_W_Y] = -sg * r->force[1];
  r->out[FE_W_YQ] = r->force[2] > 0 ? r->out[FE_W_Y] / r->force[2] : 0;
}

/* the geometry of wheelset w in place at abscissa s (the rail profiles changed so far) and, inside a
   rail change, the next one with its weight t in (0, 1) (*next NULL outside the changes) */
static const feWheelRail *rail_change_at(const feContact *c, int w, double s, const feWheelRail **next, double *t) {
  const feWheelRail *g = c->geo[w];
  *next = NULL;
  *t = 0;
  for (int i = 0; i < c->nchange; i++) {
    const feWheelRail *gi = c->change_geo[i * c->nwheelset + w];
    if (s >= c->change_s1[i]) { g = gi; continue; }
    if (s > c->change_s0[i]) { *next = gi; *t = (s - c->change_s0[i]) / (c->change_s1[i] - c->change_s0[i]); }
    break;
  }
  return g;
}

/* the zones of wheel `side` of wheelset w at abscissa s: from the geometry of the rail profile in
   place there, or blended between the two profiles of a rail change (the tables' own rule: zones
   paired by their position on the rail and interpolated, a zone of one profile only faded with that
   profile's weight, so forces change gradually) */
static int wheel_zones(const feContact *c, int w, int side, double s, double dy, double dphi, double dz,
                       feZone *zone) {
  const feWheelRail *next;
  double t;
  const feWheelRail *g = rail_change_at(c, w, s, &next, &t);
  if (next) {
    feZone a[FE_MAXBLEND], b[FE_MAXBLEND], all[FE_MAXBLEND];
    int na = fe_wheelrailZonesAll(g, side, dy, dphi, a);
    int nb = fe_wheelrailZonesAll(next, side, dy, dphi, b);
    int n = fe_wheelrailBlend(a, na, b, nb, t, all);
    return fe_wheelrailInContact(all, n, dz, zone, FE_MAXCONTACT);
  }
  return fe_wheelrailZones(g, side, dy, dphi, dz, zone, FE_MAXCONTACT);
}

static void multihertz_wheel(const feContact *c, int w, int side, const feWheelsetKin *k,
                             feWheelResult *r, Stiffness *st) {
  const feWheelRail *g = c->geo[w];
  double sg = side ? -1 : 1, dy, dz, dphi;
  feZone zone[FE_MAXCONTACT];
  Patch patch[FE_MAXCONTACT];
  double y = k->q[1] - k->rail[side][0], z = k->q[2] - k->rail[side][1];
  if (k->has_cs) fe_wheelrailPoseCS(g, side, y, z, k->q[3], k->cphi, k->sphi, &dy, &dz, &dphi);
  else fe_wheelrailPose(g, side, y, z, k->q[3], &dy, &dz, &dphi);
  dphi -= k->rail_roll[side];
  int nz = wheel_zones(c, w, side, k->s, dy, dphi, dz, zone), np = 0, main = -1;
  for (int i = 0; i < nz; i++) {
    if (!normal_problem(c, &zone[i], sg * (g->y_tape[side] + zone[i].s_wheel), &patch[np])) continue;
    if (main < 0 || patch[np].N > patch[main].N) {
      main = np;
      r->out[FE_W_URAIL] = zone[i].u_rail;
      r->out[FE_W_SWHEEL] = zone[i].s_wheel;
      r->out[FE_W_PEN] = zone[i].pen;
    }
    np++;
  }
  for (int i = 0; i < np; i++) patch_forces(c, &patch[i], side, k, r, st, i == main);
  r->out[FE_W_NZONE] = np;
}

/* the geometry of wheelset w at abscissa s: the rail profile in place, the next one from the middle
   of a rail change on (the strips read the profiles directly, without tables) */
static const feWheelRail *geometry_at(const feContact *c, int w, double s) {
  const feWheelRail *next;
  double t;
  const feWheelRail *g = rail_change_at(c, w, s, &next, &t);
  return next && t >= 0.5 ? next : g;
}

/* semi-Hertzian: strips across the interpenetration (contact_stripes.c), one patch per run of
   strips in contact, each on its own serial stiffness, creep forces on its strips */
static void semihertz_wheel(const feContact *c, int w, int side, const feWheelsetKin *k, feWheelResult *r,
                            Stiffness *st, feStripsWheel *sw) {
  const feWheelRail *g = geometry_at(c, w, k->s);
  double sg = side ? -1 : 1, dy, dz, dphi;
  feZone all[FE_MAXBLEND];
  fe_wheelrailPose(g, side, k->q[1] - k->rail[side][0], k->q[2] - k->rail[side][1], k->q[3], &dy, &dz, &dphi);
  dphi -= k->rail_roll[side];
  int na = fe_wheelrailZonesAll(g, side, dy, dphi, all);
  sw->s.n = sw->n.npatch = 0;
  if (!fe_stripsLay(g, side, dy, dphi, dz, all, na, &c->hertz, &sw->s)) return;
  fe_stripsSolveSeries(&sw->s, c->k_serial, &c->hertz, c->Estar, c->sigma_max, &sw->n);
  int np = sw->n.npatch, main = -1;
  for (int i = 0; i < np; i++)
    if (main < 0 || sw->n.patch_[i].N > sw->n.patch_[main].N) main = i;
  for (int i = 0; i < np; i++) {
    const feStripPatch *q = &sw->n.patch_[i];
    if (!(q->N > 0) || !(q->b > 0)) continue;
    // the equivalent ellipse for the creep coefficients and flexibilities: the Hertz one with the
    // patch's second moments of the load (exact for a Hertz patch; a thin lobe at the edge of a wide
    // conformal patch moves it little, where the edges would; smooth as strips enter the patch)
    Patch p = { .N = q->N, .b = q->be, .a = q->ae, .p0 = q->pmax, .delta = q->delta,
                .sd = sin(q->delta), .cd = cos(q->delta), .yc = sg * (g->y_tape[side] + q->s_wheel), .r = q->r,
                .u_rail = q->u_rail, .s_wheel = q->s_wheel, .kn = 1 / (1 / c->k_serial + 1 / q->kn),
                .sw = sw, .ip = i, .adh = sw->adh };
    if (i == main) {
      r->out[FE_W_URAIL] = q->u_rail;
      r->out[FE_W_SWHEEL] = q->s_wheel;
      double pm = 0;
      for (int j = q->j0; j < q->j1; j++) pm = fmax(pm, sw->s.pen[j]);
      r->out[FE_W_PEN] = pm;
    }
    patch_forces(c, &p, side, k, r, st, i == main);
  }
  r->out[FE_W_NZONE] = np;
}

/* the patches of the multi-Hertzian contact from strips on the geometry g with weight wt, appended
   to mp (at most FE_MAXCONTACT in all) */
static int mhstrips_patches(const feContact *c, const feWheelRail *g, int side, const feWheelsetKin *k, double wt,
                            feMhsPatch *mp, int np) {
  double dy, dz, dphi;
  feZone all[FE_MAXBLEND];
  double y = k->q[1] - k->rail[side][0], z = k->q[2] - k->rail[side][1];
  if (k->has_cs) fe_wheelrailPoseCS(g, side, y, z, k->q[3], k->cphi, k->sphi, &dy, &dz, &dphi);
  else fe_wheelrailPose(g, side, y, z, k->q[3], &dy, &dz, &dphi);
  dphi -= k->rail_roll[side];
  int na = fe_wheelrailZonesAll(g, side, dy, dphi, all);
  return np + fe_mhsPatchesPlastic(g, side, dy, dphi, dz, all, na, &c->hertz, c->Estar, c->k_serial, c->sigma_max, wt,
                                   mp + np, FE_MAXCONTACT - np);
}

/* multi-Hertzian from strips (contact_mhstrips.c): per zone a Hertz ellipse shaped by its main and
   secondary strips; through a rail change the patches on both profiles, each with its weight */
static void mhstrips_wheel(const feContact *c, int w, int side, const feWheelsetKin *k, feWheelResult *r,
                           Stiffness *st) {
  feMhsPatch mp[FE_MAXCONTACT];
  const feWheelRail *next;
  double t;
  const feWheelRail *g = rail_change_at(c, w, k->s, &next, &t);
  int np = mhstrips_patches(c, g, side, k, 1 - t, mp, 0);
  if (next) np = mhstrips_patches(c, next, side, k, t, mp, np);
  double sg = side ? -1 : 1;
  int main = -1;
  for (int i = 0; i < np; i++)
    if (main < 0 || mp[i].N > mp[main].N) main = i;
  for (int i = 0; i < np; i++) {
    const feMhsPatch *q = &mp[i];
    if (!(q->N > 0)) continue;
    Patch p = { .N = q->N, .a = q->a, .b = q->b, .p0 = q->p0, .delta = q->delta, .yc = sg * (g->y_tape[side] + q->s_wheel),
                .r = q->r, .u_rail = q->u_rail, .s_wheel = q->s_wheel, .kn = q->kn };
    fe_angleSinCos(q->delta, &p.sd, &p.cd);   // a tread's angle by the series, to an ulp or two
    if (i == main) {
      r->out[FE_W_URAIL] = q->u_rail;
      r->out[FE_W_SWHEEL] = q->s_wheel;
      r->out[FE_W_PEN] = q->pen_v;
    }
    patch_forces(c, &p, side, k, r, st, i == main);
  }
  r->out[FE_W_NZONE] = np;
}

/* cone on a string: linear vertical spring, a flange spring beyond the free play; the ellipse
   scales from the reference one as N^(1/3). The wheel point over the string is found to first order:
   a point r0 below the axle moves laterally by y + r0 phi when the wheelset shifts by y and rolls by
   phi, so the rolling radius there is r0 + gamma (y + r0 phi) on the left, r0 - gamma (y + r0 phi) on
   the right, and the wheel surface stands gamma (y + r0 phi) lower or higher over the string */
static void cone_wheel(const feContact *c, int w, int side, const feWheelsetKin *k,
                       feWheelResult *r, Stiffness *st) {
  const feCone *cn = &c->cone[w];
  double sg = side ? -1 : 1, y = k->q[1] - k->rail[side][0] + k->r0 * k->q[3];
  double pen = sg * cn->conicity * y - (k->q[2] - k->rail[side][1] + sg * cn->b0 * k->q[3]);
  if (pen > 0) {
    Patch p = { .N = cn->k_vertical * pen, .delta = cn->delta, .sd = cn->sd, .cd = cn->cd, .yc = sg * cn->b0,
                .kalker = &cn->kalker,
                .r = k->r0 + sg * cn->conicity * y, .kn = cn->k_vertical, .s_wheel = sg * y };
    double s = cbrt(p.N / cn->N_ref);
    p.a = cn->a_ref * s;
    p.b = cn->b_ref * s;
    p.p0 = 1.5 * p.N / (M_PI * p.a * p.b);
    patch_forces(c, &p, side, k, r, st, 1);
    r->out[FE_W_PEN] = pen;
    r->out[FE_W_SWHEEL] = sg * y;
    r->out[FE_W_NZONE] = 1;
  }
  double over = sg * y - cn->flange_gap;         // flange contact: the rail pushes the wheel back
  if (over > 0) {                                // at the flange, about r0 below the axle
    double fy = -sg * cn->k_flange * over;
    r->force[1] += fy;
    r->force[3] += k->r0 * fy;
    st->kn += cn->k_flange;
  }
}

/* a pre-computed table's zone given by its semi-axes: the Hertz problem E* A, E* B they give, in
   series with the serial stiffness (as normal_problem for the curvatures) */
static int table_semi_axes(const feContact *c, const feTableZone *t, Patch *p) {
  double sd = sin(t->zone.delta), cd = cos(t->zone.delta), dn = t->zone.pen * cd;
  feHertz h1;
  if (!(dn > 0) || fe_hertzApproachTab(&c->hertz, t->EA / c->Estar, t->EB / c->Estar, c->Estar, 1.0, &h1) != FE_HERTZ_OK)
    return 0;
  double sx = series_root(c, h1.N, c->k_serial, dn), x = sx * sx;
  if (!(x > 0)) return 0;
  *p = (Patch){ .N = c->k_serial * (dn - x), .a = h1.a * sx, .b = h1.b * sx, .delta = t->zone.delta, .sd = sd,
                .cd = cd, .yc = t->yc, .r = t->zone.r, .u_rail = t->zone.u_rail, .s_wheel = t->zone.s_wheel,
                .kn = 1 / (1 / c->k_serial + 1 / (1.5 * h1.N * sx)) };
  p->p0 = 1.5 * p->N / (M_PI * p->a * p->b);
  return 1;
}

/* a pre-computed table: each zone of the wheel at its tabulated point (curvatures or semi-axes, the
   table's creep coefficients where given), the multi-Hertzian normal and tangential problems on it;
   the wheelset's shift against the mean of its two rails */
static void table_wheel(const feContact *c, int w, int side, const feWheelsetKin *k, feWheelResult *r,
                        Stiffness *st) {
  feTableZone tz[FE_CT_MAXZONE];
  feKalkerCoef kc[FE_CT_MAXZONE];
  Patch patch[FE_CT_MAXZONE];
  double y = k->q[1] - 0.5 * (k->rail[0][0] + k->rail[1][0]);
  int nz = fe_contactTableZones(c->table[w], side, y, k->q[2] - k->rail[side][1], k->q[3] - k->rail_roll[side], tz);
  int np = 0, main = -1;
  for (int i = 0; i < nz; i++) {
    Patch *p = &patch[np];
    if (!(tz[i].zone.pen > 0)) continue;
    if (!(tz[i].EA > 0 ? table_semi_axes(c, &tz[i], p) : normal_problem(c, &tz[i].zone, tz[i].yc, p))) continue;
    if (tz[i].c[0] > 0) {
      kc[np] = (feKalkerCoef){ tz[i].c[0], tz[i].c[1], tz[i].c[2], tz[i].c[3] };
      p->kalker = &kc[np];
    }
    if (main < 0 || p->N > patch[main].N) {
      main = np;
      r->out[FE_W_URAIL] = tz[i].zone.u_rail;
      r->out[FE_W_SWHEEL] = tz[i].zone.s_wheel;
      r->out[FE_W_PEN] = tz[i].zone.pen;
    }
    np++;
  }
  for (int i = 0; i < np; i++) patch_forces(c, &patch[i], side, k, r, st, i == main);
  r->out[FE_W_NZONE] = np;
}

int fe_contactTableRange(const feModel *m, feData *d) {
  const feContact *c = d->run.contact;
  for (int w = 0; w < m->nwheelset; w++) {
    const feContactTable *t = c->table[w];
    const double *q = d->qpos + m->body_dofadr[m->wheelset_body[w]], *rail = d->ws_rail + 8 * w;
    double y = q[1] - 0.5 * (rail[0] + rail[2]);
    if (fe_contactTableCovers(t, y)) continue;
    return fe_fail(FE_OFF_TRACK, d->message, sizeof(d->message),
                   "left its contact table at t = %.6g s, s = %.6g m: wheelset %s at a lateral shift of %.6g mm, "
                   "the table covers %.6g to %.6g mm", d->time, d->run.s_start + d->dist,
                   fe_bodyName(m, m->wheelset_body[w]), 1e3 * y, 1e3 * t->col[FE_CT_Y][0], 1e3 * t->col[FE_CT_Y][t->n - 1]);
  }
  return FE_OK;
}

/* one wheel of any model, outputs finished; what limits the step added to st */
/* n doubles set to 0 by plain stores: gcc -O2 expands a memset of a few hundred bytes (the wheel's
   outputs) into `rep stos`, whose start-up costs more than the stores themselves */
static inline void clear_doubles(double *p, int n) {
  for (int i = 0; i < n; i++) {
    p[i] = 0;
#if defined(__GNUC__)
    __asm__("" : : "r"(p) : "memory");   // keeps it a loop of stores (no memset)
#endif
  }
}

static void wheel_contact(const feContact *c, int w, int side, const feWheelsetKin *k, feWheelResult *r,
                          Stiffness *st, feStripsWheel *sw) {
  memset(r->force, 0, sizeof(r->force));    // the patches are written as they come
  clear_doubles(r->out, FE_WOUT);
  r->npatch = 0;
  if (c->kind == FE_CONTACT_CONE) cone_wheel(c, w, side, k, r, st);
  else if (c->kind == FE_CONTACT_TABLE) table_wheel(c, w, side, k, r, st);
  else if (c->kind == FE_CONTACT_SEMIHERTZ) {
    feStripsWheel own;
    semihertz_wheel(c, w, side, k, r, st, sw ? sw : &own);
  } else if (c->kind == FE_CONTACT_MHSTRIPS) mhstrips_wheel(c, w, side, k, r, st);
  else multihertz_wheel(c, w, side, k, r, st);
  finish_outputs(side, r);
}

void fe_contactWheel(const feContact *c, int w, int side, const feWheelsetKin *k, feWheelResult *r) {
  Stiffness st;
  memset(&st, 0, sizeof(st));
  wheel_contact(c, w, side, k, r, &st, NULL);
}

void fe_contactWheelStrips(const feContact *c, int w, int side, const feWheelsetKin *k, feWheelResult *r,
                           feStripsWheel *sw) {
  Stiffness st;
  memset(&st, 0, sizeof(st));
  sw->s.n = sw->n.npatch = 0;
  wheel_contact(c, w, side, k, r, &st, sw);
}

/* both wheels of wheelset w at (q, v) on rails at rs (2 x 6, NULL: rigid): force on the wheelset,
   reactions on the rail masses rf (2 x 3), outputs, and what limits its step in st (written in
   place: the struct is 1.2 kB, and without rail masses its rail blocks stay unset) */
static void wheelset_contact(const feModel *m, feData *d, int w, const double *q, const double *v,
                             const double *rs, double force[6], double rf[6], Stiffness *st) {
  const feContact *c = d->run.contact;
  int b = m->wheelset_body[w];
  feWheelsetKin k;   // every field set one by one: an initialiser clears the struct with `rep stos` first
  k.q = q, k.v = v, k.V = d->speed, k.r0 = m->body_r0[b];
  k.s = d->run.s_start + d->dist + m->body_pos[3 * b];
  // creep damping of one zone that makes c dt / m exceed 0.5 on the wheelset's translation: beyond
  // it the step integrates the wheelset implicitly
  k.c_limit = 0.5 * m->body_mass[b] / d->run.dt;
  k.frame_roll = k.frame_yaw = 0;
  k.rail_roll[0] = k.rail_roll[1] = 0;
  k.has_cs = 0, k.cphi = 1, k.sphi = 0;
  if (d->run.track) {
    k.frame_roll = d->speed * d->body_frame[FE_NFRAME * b + FE_F_DPHI];
    k.frame_yaw = d->speed * d->body_frame[FE_NFRAME * b + FE_F_KAPPA];
  }
  memcpy(k.rail, d->ws_rail + 8 * w, 4 * sizeof(double));        // this step's (fe_contactForces)
  memcpy(k.rail_rate, d->ws_rail + 8 * w + 4, 4 * sizeof(double));
  if (rs)
    for (int side = 0; side < 2; side++) {
      const double *r = rs + 6 * side;
      k.rail[side][0] += r[0] - c->rail.h * r[2];
      k.rail[side][1] += r[1];
      k.rail_rate[side][0] += r[3] - c->rail.h * r[5];
      k.rail_rate[side][1] += r[4];
      k.rail_roll[side] = r[2];
    }
  if (c->kind == FE_CONTACT_MULTIHERTZ || c->kind == FE_CONTACT_MHSTRIPS) {   // the roll's cosine and sine, once for both wheels
    k.has_cs = 1;
    fe_angleSinCos(q[3], &k.sphi, &k.cphi);
  }
  memset(st, 0, rs || c->rail.on ? sizeof(*st) : offsetof(Stiffness, Kwr));
  st->kn_side[0] = st->kn_side[1] = 0;
  memset(force, 0, 6 * sizeof(double));
  for (int side = 0; side < 2; side++) {
    feWheelResult r;
    wheel_contact(c, w, side, &k, &r, st, NULL);
    for (int j = 0; j < 6; j++) force[j] += r.force[j];
    if (rs) {
      rf[3 * side] = -r.force[1];
      rf[3 * side + 1] = -r.force[2];
      rf[3 * side + 2] = c->rail.h * r.force[1];
      r.out[FE_W_RAILY] = rs[6 * side] - c->rail.h * rs[6 * side + 2];
      r.out[FE_W_RAILZ] = rs[6 * side + 1];
      r.out[FE_W_RAILPHI] = rs[6 * side + 2];
    }
    memcpy(d->wheel_out + FE_NWOUT * (2 * w + side), r.out, sizeof(r.out));
  }
}

/* omega of the stiffest rail mode under a wheel: support and contact together */
static double rail_omega(const feRailSupport *rail, const Stiffness *st) {
  double w2 = 0;
  for (int side = 0; side < 2; side++) {
    w2 = fmax(w2, (rail->k[0] + st->kn_side[side]) / rail->m[0]);
    w2 = fmax(w2, (rail->k[1] + st->kn_side[side]) / rail->m[1]);
    w2 = fmax(w2, (rail->k[2] + st->kn_side[side] * rail->h * rail->h) / rail->m[2]);
  }
  return sqrt(w2);
}

/* the creep damping needs an implicit treatment when c dt / m exceeds 0.1 on some DOF */
int fe_contactStiffDamping(const feModel *m, int adr, const double C[36], double dt) {
  for (int j = 0; j < 6; j++)
    if (C[7 * j] * dt * m->dof_invmass[adr + j] > 0.1) return 1;
  return 0;
}

void fe_contactWheelset(const feModel *m, feData *d, int w, const double *q, const double *v,
                        const double *rs, double force[6], double rf[6], double C[36]) {
  Stiffness st;
  wheelset_contact(m, d, w, q, v, rs, force, rf, &st);
  if (C) memcpy(C, st.C, sizeof(st.C));
}

void fe_contactForces(const feModel *m, feData *d) {
  if (!d->run.contact) return;
  for (int w = 0; w < m->nwheelset; w++) {
    int adr = m->body_dofadr[m->wheelset_body[w]];
    double *f = d->ws_cfrc + 6 * w;
    if (d->run.track || d->run.irr) {    // the rails at the wheelset, once a step (sub-steps reuse them)
      double rail[2][2], rate[2][2];
      fe_trackRails(m, d, w, rail, rate);
      memcpy(d->ws_rail + 8 * w, rail, sizeof(rail));
      memcpy(d->ws_rail + 8 * w + 4, rate, sizeof(rate));
    }
    const double *rs = d->run.contact->rail.on ? d->rail_state + 12 * w : NULL;
    Stiffness st;
    wheelset_contact(m, d, w, d->qpos + adr, d->qvel + adr, rs, f, d->rail_frc + 6 * w, &st);
    for (int j = 0; j < 6; j++) d->qfrc[adr + j] += f[j];
    memcpy(d->ws_cdamp + 36 * w, st.C, sizeof(st.C));
    memcpy(d->ws_kcont + 36 * w, st.K, sizeof(st.K));
    if (rs) {
      memcpy(d->rail_kwr + 36 * w, st.Kwr, sizeof(st.Kwr));
      memcpy(d->rail_krr + 36 * w, st.Krr, sizeof(st.Krr));
    }
    d->ws_implicit[w] = fe_contactStiffDamping(m, adr, st.C, d->run.dt);
    // sub-steps: the contact stiffness (omega dt <= 0.5) or the jump of the normal forces since
    // the last step
    double dt = d->run.dt, wdt = sqrt(st.kn / m->dof_mass[adr + 2]) * dt, jump = 0;
    if (rs) wdt = fmax(wdt, rail_omega(&d->run.contact->rail, &st) * dt);
    for (int side = 0; side < 2; side++) {
      int wi = 2 * w + side;
      jump = max_num(jump, fabs(d->wheel_out[FE_NWOUT * wi + FE_W_N] - d->wheel_N[wi]));
      d->wheel_Nnext[wi] = d->wheel_out[FE_NWOUT * wi + FE_W_N];   // wheel_N once fe_step commits
    }
    // sub-steps counted in double and bounded by max_substeps before the conversion (a tiny
    // jerk_tol or a diverging force would overflow an int)
    double nd = ceil(max_num(wdt / 0.5, jump / d->run.contact->jerk_tol));
    if (d->equilibrating || d->nstep == 0) nd = ceil(wdt / 0.5);
    int n = nd < d->run.contact->max_substeps ? (int)nd : d->run.contact->max_substeps;
    // a wheelset whose creep damping is stiff for the step (c dt / m > 0.1) is integrated linearly
    // implicitly with its creep damping and normal contact stiffness (step_wheelset.c): no sub-steps
    if (d->ws_implicit[w]) n = 1;
    n = n > d->run.contact->max_substeps ? d->run.contact->max_substeps : n;
    d->ws_nsub[w] = n > 1 ? n : 0;
  }
}
