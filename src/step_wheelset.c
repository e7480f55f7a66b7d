/* fe_wheelsetStep (see step_wheelset.h): contact sub-steps, the linearly implicit update of a
   wheelset (6 DOFs, or 12 with its two rail masses) through the dense solver, and the rail masses'
   explicit update. No allocation. */
#include <math.h>
#include <string.h>

#include "contact.h"
#include "dense.h"
#include "step_wheelset.h"

/* support forces on the rail masses at state rs (2 x 6) added to rf (2 x 3) */
static void rail_support(const feRailSupport *rail, const double *rs, double *rf) {
  for (int side = 0; side < 2; side++)
    for (int j = 0; j < 3; j++)
      rf[3 * side + j] -= rail->k[j] * rs[6 * side + j] + rail->c[j] * rs[6 * side + 3 + j];
}

/* the two rail masses rs (2 x 6) over h, explicitly (Euler-Cromer), under the contact reactions rf
   (2 x 3; their supports added) */
static void rails_explicit(const feRailSupport *rail, double *rs, double *rf, double h) {
  rail_support(rail, rs, rf);
  for (int side = 0; side < 2; side++)
    for (int j = 0; j < 3; j++) {
      double *r = rs + 6 * side;
      r[3 + j] += rf[3 * side + j] / rail->m[j] * h;
      r[j] += r[3 + j] * h;
    }
}

/* linearly implicit Euler for a wheelset: solves (M + h C + h^2 K) dv = h (f - h K v) for the six
   velocity increments (M diagonal) */
static void implicit_increment(const double *mass, const double C[36], const double K[36],
                               const double f[6], const double v[6], double h, double dv[6]) {
  double A[6 * 7];
  for (int i = 0; i < 6; i++) {
    double kv = 0;
    for (int j = 0; j < 6; j++) {
      A[7 * i + j] = h * C[6 * i + j] + h * h * K[6 * i + j] + (i == j ? mass[i] : 0);
      kv += K[6 * i + j] * v[j];
    }
    A[7 * i + 6] = h * (f[i] - h * kv);
  }
  // M + h C + h^2 K is M plus semi-definite terms: regular. Were it not, dv would be left NaN and
  // fe_checkState would report the wheelset's DOFs as not finite
  if (fe_denseSolve(6, A, dv) != FE_OK) for (int j = 0; j < 6; j++) dv[j] = NAN;
}

/* the same for the wheelset with its two rail masses: 12 DOFs, contact stiffness coupling wheelset
   and rails, creep damping on the wheelset, support springs and dampers on the rails; the rails'
   velocities updated in place, the wheelset's increments in dv */
static void implicit_with_rails(const feModel *m, feData *d, int w, int adr, const double v0[6],
                                double dt, double dv[6]) {
  const feRailSupport *rail = &d->run.contact->rail;
  const double *C = d->ws_cdamp + 36 * w, *K = d->ws_kcont + 36 * w;
  const double *Kwr = d->rail_kwr + 36 * w, *Krr = d->rail_krr + 36 * w, *rs = d->rail_state + 12 * w;
  double A[12 * 13], v[12], f[12], x[12];
  for (int j = 0; j < 6; j++) { v[j] = v0[j]; f[j] = d->qfrc[adr + j]; }
  double rf[6];
  memcpy(rf, d->rail_frc + 6 * w, sizeof(rf));
  rail_support(rail, rs, rf);
  for (int side = 0; side < 2; side++)
    for (int j = 0; j < 3; j++) {
      v[6 + 3 * side + j] = rs[6 * side + 3 + j];
      f[6 + 3 * side + j] = rf[3 * side + j];
    }
  double Cm[12][12], Km[12][12], M[12];
  memset(Cm, 0, sizeof(Cm));
  memset(Km, 0, sizeof(Km));
  for (int a = 0; a < 6; a++) {
    M[a] = m->dof_mass[adr + a];
    M[6 + a] = rail->m[a % 3];
    for (int b = 0; b < 6; b++) {
      Cm[a][b] = C[6 * a + b];
      Km[a][b] = K[6 * a + b];
      Km[a][6 + b] = Km[6 + b][a] = Kwr[6 * a + b];
      Km[6 + a][6 + b] = Krr[6 * a + b];
    }
    Cm[6 + a][6 + a] += rail->c[a % 3];
    Km[6 + a][6 + a] += rail->k[a % 3];
  }
  for (int a = 0; a < 12; a++) {
    double kv = 0;
    for (int b = 0; b < 12; b++) {
      A[13 * a + b] = dt * Cm[a][b] + dt * dt * Km[a][b] + (a == b ? M[a] : 0);
      kv += Km[a][b] * v[b];
    }
    A[13 * a + 12] = dt * (f[a] - dt * kv);
  }
  if (fe_denseSolve(12, A, x) != FE_OK) for (int j = 0; j < 12; j++) x[j] = NAN;   // as above
  for (int j = 0; j < 6; j++) dv[j] = x[j];
  double *r = d->rail_state + 12 * w;
  for (int side = 0; side < 2; side++)
    for (int j = 0; j < 3; j++) r[6 * side + 3 + j] += x[6 + 3 * side + j];
}

/* wheelset w (and its rail masses, which move with it) over one step in ws_nsub[w] sub-steps: its
   other forces held at their values of the step, the contact recomputed at every sub-step, each
   sub-step explicit or, once its creep damping is stiff for the sub-step, linearly implicit */
static void substeps(const feModel *m, feData *d, int w) {
  int adr = m->body_dofadr[m->wheelset_body[w]], n = d->ws_nsub[w];
  const feRailSupport *rail = &d->run.contact->rail;
  double h = d->run.dt / n, other[6], f[6], rf[6];
  double *q = d->qpos + adr, *v = d->qvel + adr;
  const double *cf = d->ws_cfrc + 6 * w;
  double *rs = rail->on ? d->rail_state + 12 * w : NULL;
  for (int j = 0; j < 6; j++) {
    other[j] = d->qfrc[adr + j] - cf[j];
    f[j] = cf[j];
    rf[j] = rail->on ? d->rail_frc[6 * w + j] : 0;
  }
  double C[36], tot[6], dv[6];
  memcpy(C, d->ws_cdamp + 36 * w, sizeof(C));
  int implicit = d->ws_implicit[w] || fe_contactStiffDamping(m, adr, C, h);
  for (int s = 0; s < n; s++) {
    if (s) {
      fe_contactWheelset(m, d, w, q, v, rs, f, rf, C);
      implicit = implicit || fe_contactStiffDamping(m, adr, C, h);
    }
    for (int j = 0; j < 6; j++) tot[j] = other[j] + f[j];
    if (implicit) implicit_increment(m->dof_mass + adr, C, d->ws_kcont + 36 * w, tot, v, h, dv);
    else for (int j = 0; j < 6; j++) dv[j] = tot[j] * m->dof_invmass[adr + j] * h;
    for (int j = 0; j < 6; j++) {
      v[j] += dv[j];
      q[j] += v[j] * h;
    }
    if (rs) rails_explicit(rail, rs, rf, h);   // the rails with the same sub-step
  }
  if (d->min_substep == 0 || h < d->min_substep) d->min_substep = h;
}

/* wheelset w over the step, linearly implicit in its creep damping C and contact stiffness K:
   (M + dt C + dt^2 K) dv = dt (Q - dt K v) from the velocity v at the start of the step (a
   W-method with the linear Jacobians; exact for a pure decay, and stable however large C / M grows
   at low speed); with rail masses, the 12 DOFs together, then the rails' positions */
static void implicit(const feModel *m, feData *d, int w) {
  int adr = m->body_dofadr[m->wheelset_body[w]];
  double dt = d->run.dt, dv[6], *q = d->qpos + adr, *v = d->qvel + adr;
  if (d->run.contact->rail.on) {
    implicit_with_rails(m, d, w, adr, v, dt, dv);
    double *rs = d->rail_state + 12 * w;
    for (int side = 0; side < 2; side++)
      for (int j = 0; j < 3; j++) rs[6 * side + j] += rs[6 * side + 3 + j] * dt;
  } else {
    implicit_increment(m->dof_mass + adr, d->ws_cdamp + 36 * w, d->ws_kcont + 36 * w, d->qfrc + adr,
                       v, dt, dv);
  }
  for (int j = 0; j < 6; j++) {
    v[j] += dv[j];
    q[j] += v[j] * dt;
  }
}

void fe_wheelsetStep(const feModel *m, feData *d) {
  const feContact *c = d->run.contact;
  if (!c) return;
  for (int w = 0; w < m->nwheelset; w++) {
    if (d->ws_nsub[w]) substeps(m, d, w);
    else if (d->ws_implicit[w]) implicit(m, d, w);
    else if (c->rail.on) {                  // the wheelset explicit (fe_step), its rails here
      double rf[6];
      memcpy(rf, d->rail_frc + 6 * w, sizeof(rf));
      rails_explicit(&c->rail, d->rail_state + 12 * w, rf, d->run.dt);
    }
  }
}
