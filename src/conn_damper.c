/* Viscous damper along a line with a series stiffness (Maxwell element: yaw dampers with their
   rubber end mounts) and an optional bilinear blow-off law. The damper deflection is a state,
   integrated exactly over the step for a deflection that varies linearly within it. */
#include <math.h>
#include <stddef.h>

#include "conn.h"

/* the parameter layout by name (conn.h FE_CONN_TYPES) */
const feConnPar fe_connDamperPar[] = {
  { "dir", FE_DAMP_DIR, 3 }, { "c", FE_DAMP_C, 1 }, { "ks", FE_DAMP_KS, 1 },
  { "blowoff", FE_DAMP_FB, 1 }, { "c2", FE_DAMP_C2, 1 }, { NULL, 0, 0 }
};

/* bilinear damper force at rate v */
static double damper_law(double v, double c1, double fb, double c2) {
  double t = c1 * v;
  if (fb > 0 && fabs(t) > fb) t = (v > 0 ? 1 : -1) * (fb + c2 * (fabs(v) - fb / c1));
  return t;
}

void fe_connDamperForce(const feConnCtx *c, double f[6]) {
  const double *p = c->par, *n = p + FE_DAMP_DIR;
  double c1 = p[FE_DAMP_C], ks = p[FE_DAMP_KS], fb = p[FE_DAMP_FB], c2 = p[FE_DAMP_C2];
  double rel[3] = { c->disp[0] - c->disp0[0], c->disp[1] - c->disp0[1], c->disp[2] - c->disp0[2] };
  double e = feu_dot3(n, rel), v = feu_dot3(n, c->vel), t;
  const double *s = c->state;
  double *next = c->next;
  next[0] = s[0];
  if (!c->damping) {                  // equilibration: dampers are out, the spring relaxed
    next[0] = e;
    t = 0;
  } else if (ks <= 0) {
    t = damper_law(v, c1, fb, c2);
  } else {
    // branch from the force at the start of the step: T = cc ds/dt + off on that branch
    double dt = c->dt, e0 = e - v * dt, t0 = ks * (e0 - s[0]), cc = c1, off = 0;
    if (fb > 0 && fabs(t0) > fb) {
      cc = c2;
      off = (t0 > 0 ? 1 : -1) * fb * (1 - c2 / c1);
    }
    // ds/dt = (e - off/ks - s) / tau, e linear in the step: exact solution
    double tau = cc / ks, a = exp(-dt / tau), shift = off / ks;
    double target1 = e - shift, target0 = e0 - shift;
    next[0] = target1 - v * tau + (s[0] - target0 + v * tau) * a;
    t = ks * (e - next[0]);
  }
  f[0] = -t * n[0]; f[1] = -t * n[1]; f[2] = -t * n[2];
  f[3] = f[4] = f[5] = 0;
}

void fe_connDamperStiffness(const double *par, double k[6]) {
  (void)par;                          // no static stiffness
  for (int i = 0; i < 6; i++) k[i] = 0;
}
