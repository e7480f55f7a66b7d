/* The quasi-static sweep of the contact tests (test_contact.c, test_contact_stripes.c,
   test_contact_mhstrips.c): a wheelset of S1002 wheels on 60E1 1:40 rails held at the wheel load Q0
   by a Newton on (z, phi), and the largest jump of the forces between two poses, followed down (the
   change measured by step_change: with SWEEP_FORCE_JUMPS defined, that of the wheels' forces). */
#ifndef FERRO_TEST_WHEELSET_SWEEP_H
#define FERRO_TEST_WHEELSET_SWEEP_H

#include <math.h>
#include <string.h>

#include "contact.h"
#include "error.h"

static char err[FE_ERRLEN];
static const double Q0 = 54.6e3;      /* static wheel load of the Manchester vehicle 1 [N] */

/* pair_build(p, kind, law, pitch_rate): the contact set-up of one wheelset (kind, law < 0: the
   defaults, multi-Hertzian), turning at pitch_rate against its rolling (0: free rolling) */
typedef struct {
  feProfile wheel, rail;
  feWheelRail geo;
  const feWheelRail *geop;
  feContact c;
  double v[6];            // the wheelset's velocities (a pitch rate: creep forces on every patch)
} Pair;

static int pair_build(Pair *p, int kind, int law, double pitch_rate) {
  memset(p, 0, sizeof(*p));
  if (fe_profileS1002(&p->wheel, err, sizeof err) || fe_profileUic60(&p->rail, 1.0 / 40, err, sizeof err)) return -1;
  feWheelRailSpec s = { .wheel = { &p->wheel, &p->wheel }, .rail = { &p->rail, &p->rail }, .dy_max = 0.020 };
  if (fe_wheelrailBuild(&p->geo, &s, err, sizeof err)) return -1;
  p->geop = &p->geo;
  fe_contactDefaults(&p->c);
  if (kind >= 0) p->c.kind = kind;
  if (law >= 0) p->c.law = law;
  p->v[4] = pitch_rate;
  p->c.nwheelset = 1;
  p->c.geo = &p->geop;
  fe_contactPrepare(&p->c);
  return 0;
}

static void pair_free(Pair *p) {
  fe_wheelrailFree(&p->geo);
  fe_profileFree(&p->wheel);
  fe_profileFree(&p->rail);
}

static void wheels(const Pair *p, const double q[6], feWheelResult r[2]) {
  feWheelsetKin k = { .q = q, .v = p->v, .V = 30, .r0 = 0.46, .c_limit = 1e30 };
  fe_contactWheel(&p->c, 0, FE_LEFT, &k, &r[0]);
  fe_contactWheel(&p->c, 0, FE_RIGHT, &k, &r[1]);
}

static double residual(const feWheelResult r[2]) {
  return fmax(fabs(r[0].out[FE_W_Q] - Q0), fabs(r[1].out[FE_W_Q] - Q0));
}

/* both wheel loads Q0 at q[1], q[5]: Newton on (z, phi) from the previous pose, finite-difference
   Jacobian, bounded and halved steps (the Jacobian has kinks where zones come and go) */
static int balance(const Pair *p, double q[6], feWheelResult r[2]) {
  wheels(p, q, r);
  for (int it = 0; it < 60; it++) {
    double f0 = r[0].out[FE_W_Q] - Q0, f1 = r[1].out[FE_W_Q] - Q0;
    if (fabs(f0) < 1e-5 * Q0 && fabs(f1) < 1e-5 * Q0) return it;
    if (r[0].out[FE_W_Q] <= 0 || r[1].out[FE_W_Q] <= 0) {
      q[2] -= 1e-5;
      q[3] += (r[0].out[FE_W_Q] <= 0 ? 1 : -1) * 1e-5;
      wheels(p, q, r);
      continue;
    }
    double h = 1e-8, J[2][2];
    feWheelResult d[2];
    q[2] += h; wheels(p, q, d); q[2] -= h;
    J[0][0] = (d[0].out[FE_W_Q] - Q0 - f0) / h;
    J[1][0] = (d[1].out[FE_W_Q] - Q0 - f1) / h;
    q[3] += h; wheels(p, q, d); q[3] -= h;
    J[0][1] = (d[0].out[FE_W_Q] - Q0 - f0) / h;
    J[1][1] = (d[1].out[FE_W_Q] - Q0 - f1) / h;
    double det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
    if (!(fabs(det) > 0)) return -1;
    double dz = -(J[1][1] * f0 - J[0][1] * f1) / det, dp = -(-J[1][0] * f0 + J[0][0] * f1) / det;
    double scale = fmax(1, fmax(fabs(dz), fabs(dp)) / 2e-5), res = residual(r);
    for (int half = 0; half < 12; half++, scale *= 2) {
      double z = q[2], ph = q[3];
      q[2] += dz / scale;
      q[3] += dp / scale;
      wheels(p, q, d);
      if (residual(d) < res || half == 11) break;
      q[2] = z;
      q[3] = ph;
    }
    memcpy(r, d, 2 * sizeof(feWheelResult));
  }
  return -1;
}

#ifdef SWEEP_FORCE_JUMPS   /* the jumps of the forces themselves (test_contact.c follows the zones') */
/* the larger change between two results of a wheel's normal force or of a component of its force
   on the wheelset (creep forces included) */
static double step_change(const feWheelResult r[2], const feWheelResult prev[2]) {
  double worst = 0;
  for (int side = 0; side < 2; side++) {
    worst = fmax(worst, fabs(r[side].out[FE_W_N] - prev[side].out[FE_W_N]));
    for (int j = 0; j < 3; j++) worst = fmax(worst, fabs(r[side].force[j] - prev[side].force[j]));
  }
  return worst;
}

#endif   /* SWEEP_FORCE_JUMPS */

/* the change of the forces between two results that path_jump follows: the one above, or the
   includer's own (test_contact.c: a wheel's N or one zone's) */
static double step_change(const feWheelResult r[2], const feWheelResult prev[2]);

/* the largest jump of the forces on the straight path from qa to qb, halved where they change by
   more than tol: 0 for continuous forces, the jump's size otherwise */
static double path_jump(const Pair *p, const double qa[6], const feWheelResult ra[2], const double qb[6],
                        const feWheelResult rb[2], double tol, int depth) {
  double d = step_change(ra, rb);
  if (d <= tol) return 0;
  if (depth == 0) return d;
  double qm[6];
  feWheelResult rm[2];
  for (int j = 0; j < 6; j++) qm[j] = 0.5 * (qa[j] + qb[j]);
  wheels(p, qm, rm);
  return fmax(path_jump(p, qa, ra, qm, rm, tol, depth - 1), path_jump(p, qm, rm, qb, rb, tol, depth - 1));
}


#endif
