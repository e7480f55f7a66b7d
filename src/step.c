/* The step pipeline of step.h: the forward stages, then the integration (the wheelset stage of
   step_wheelset.c, the explicit update of the other DOFs, the commit). Connections see the relative
   motion of their two ends in small angles; forces go back as generalised forces on both bodies.
   No allocation, no Lua. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "conn.h"
#include "contact.h"
#include "speed.h"
#include "step_wheelset.h"
#include "track_frame.h"
#include "step.h"

const char *const fe_dof_names[FE_NDOF] = { "x", "y", "z", "phi", "chi", "psi" };

static const double zero6[6] = { 0, 0, 0, 0, 0, 0 };

static const double *body_q(const feModel *m, const double *q, int body) {
  return body ? q + m->body_dofadr[body] : zero6;
}

/* relative motion (b - a) of the two ends of a connection: point (3) then rotation (3). pa, pb
   weigh each end's pitch DOF: 0 on a wheelset, whose axlebox does not turn with the axle */
static inline void relative_motion(const double *restrict qa, const double *restrict qb,
                                   const double *restrict ra, const double *restrict rb,
                                   double pa, double pb, double *restrict out) {
  double ca = pa * qa[4], cb = pb * qb[4];
  out[0] = (qb[0] + cb * rb[2] - qb[5] * rb[1]) - (qa[0] + ca * ra[2] - qa[5] * ra[1]);
  out[1] = (qb[1] + qb[5] * rb[0] - qb[3] * rb[2]) - (qa[1] + qa[5] * ra[0] - qa[3] * ra[2]);
  out[2] = (qb[2] + qb[3] * rb[1] - cb * rb[0]) - (qa[2] + qa[3] * ra[1] - ca * ra[0]);
  out[3] = qb[3] - qa[3];
  out[4] = cb - ca;
  out[5] = qb[5] - qa[5];
}

/* the same relative motion as the forces see (fe_connForces): the ends' motion plus, on a track,
   its geometric terms between them (the track frames of the state, fe_trackFrames) */
void fe_connKinematics(const feModel *m, feData *d) {
  for (int c = 0; c < m->nconn; c++) {
    int a = m->conn_body[2 * c], b = m->conn_body[2 * c + 1];
    const double *ra = m->conn_ra + 3 * c, *rb = m->conn_rb + 3 * c;
    double pa = m->conn_pitch[2 * c], pb = m->conn_pitch[2 * c + 1];
    double *disp = d->conn_d + 6 * c, *vel = d->conn_v + 6 * c;
    relative_motion(body_q(m, d->qpos, a), body_q(m, d->qpos, b), ra, rb, pa, pb, disp);
    relative_motion(body_q(m, d->qvel, a), body_q(m, d->qvel, b), ra, rb, pa, pb, vel);
    if (d->run.track) fe_trackConnection(m, d, c, disp, vel);
  }
}

/* adds force f (3) and moment (3) acting at r on the body whose forces are q, times sign: the
   transpose of relative_motion (the same virtual work), so no moment on a wheelset's spin */
static inline void apply_force(double *restrict q, const double *restrict r,
                               const double *restrict f, double sign, double pitch) {
  q[0] += sign * f[0];
  q[1] += sign * f[1];
  q[2] += sign * f[2];
  q[3] += sign * (r[1] * f[2] - r[2] * f[1] + f[3]);
  q[4] += sign * pitch * (r[2] * f[0] - r[0] * f[2] + f[4]);
  q[5] += sign * (r[0] * f[1] - r[1] * f[0] + f[5]);
}

/* kinematics and force of every connection in one pass, forces added to qfrc. The arrays are
   held in locals so that the compiler keeps them in registers across the stores. gcc's pairing of
   scalar operations into vector ones (SLP) is off here: it read the force each element type had
   just written as single doubles in pairs, a failed store-to-load forwarding (a stall of a dozen
   cycles) on every connection; the arithmetic is the same, to the bit */
#if defined(__GNUC__) && !defined(__clang__)
__attribute__((optimize("no-tree-slp-vectorize")))
#endif
void fe_connForces(const feModel *m, feData *d) {
  feConnCtx ctx = { .m = m, .d = d, .dt = d->run.dt, .damping = !d->equilibrating };
  const int *order = m->conn_order, *cbody = m->conn_body, *dofadr = m->body_dofadr;
  const int *ctype = m->conn_type, *sadr = m->conn_stateadr;
  const double *RA = m->conn_ra, *RB = m->conn_rb, *PAR = m->conn_par, *D0 = m->conn_d0;
  const double *PITCH = m->conn_pitch;
  const double *qpos = d->qpos, *qvel = d->qvel;
  double *qfrc = d->qfrc, *CD = d->conn_d, *CV = d->conn_v, *CF = d->conn_f, *CS = d->conn_state;
  double *CN = d->conn_snext;
  double sink[6];
  const struct feTrack *track = d->run.track;
  int equilibrating = d->equilibrating, n = m->nconn;
  for (int k = 0; k < n; k++) {
    int c = order[k], a = cbody[2 * c], b = cbody[2 * c + 1];
    const feConnType *type = &fe_conn_types[ctype[c]];
    const double *ra = RA + 3 * c, *rb = RB + 3 * c;
    const double *qa = a ? qpos + dofadr[a] : zero6, *va = a ? qvel + dofadr[a] : zero6;
    const double *qb = qpos + dofadr[b], *vb = qvel + dofadr[b];
    double *f = CF + 6 * c, *disp = CD + 6 * c, *vel = CV + 6 * c;
    double pa = PITCH[2 * c], pb = PITCH[2 * c + 1];
    relative_motion(qa, qb, ra, rb, pa, pb, disp);
    relative_motion(va, vb, ra, rb, pa, pb, vel);
    if (track) fe_trackConnection(m, d, c, disp, vel);
    if (equilibrating && !type->in_equilibrium) {
      memset(f, 0, 6 * sizeof(double));   // non-linear elements are defined around equilibrium
      for (int j = 0; j < type->nstate; j++) CN[sadr[c] + j] = CS[sadr[c] + j];   // states kept
      continue;
    }
    ctx.id = c;
    ctx.par = PAR + FE_NPAR * c;
    ctx.disp = disp;
    ctx.vel = vel;
    ctx.disp0 = D0 + 6 * c;
    ctx.state = CS + sadr[c];
    ctx.next = CN + sadr[c];
    type->force(&ctx, f);
    apply_force(qfrc + dofadr[b], rb, f, 1.0, pb);
    apply_force(a ? qfrc + dofadr[a] : sink, ra, f, -1.0, pa);
  }
}

/* gyroscopic moments of a spinning wheelset: spin V/r0 about y, its axle turning at the absolute
   rates (roll, yaw): the wheelset's own plus the track frame's V dphi_t/ds and V kappa */
static void wheelset_gyroscopics(const feModel *m, feData *d, int body) {
  int adr = m->body_dofadr[body];
  double spin = d->speed / m->body_r0[body] + d->qvel[adr + 4];
  double h = m->body_inertia[3 * body + 1] * spin, roll = d->qvel[adr + 3], yaw = d->qvel[adr + 5];
  if (d->run.track) {
    const double *f = d->body_frame + FE_NFRAME * body;
    roll += d->speed * f[FE_F_DPHI];
    yaw += d->speed * f[FE_F_KAPPA];
  }
  d->qfrc[adr + 3] += h * yaw;
  d->qfrc[adr + 5] -= h * roll;
}

void fe_bodyForces(const feModel *m, feData *d) {
  double g = m->opt.gravity * d->gscale;
  if (d->run.track) fe_trackBodyLoads(m, d, g);
  double w = 2 * M_PI * d->run.hold_speed;     // traction holding each carbody at the running speed
  for (int i = 1; i < m->nbody; i++) {
    d->qfrc[m->body_dofadr[i] + 2] -= m->body_mass[i] * g;
    if (w > 0 && m->body_level[i] == FE_CARBODY && !d->equilibrating) {
      int adr = m->body_dofadr[i];
      d->qfrc[adr] -= m->body_mass[i] * w * (w * d->qpos[adr] + 2 * d->qvel[adr]);
    }
    if (m->body_level[i] == FE_WHEELSET && d->speed != 0) wheelset_gyroscopics(m, d, i);
  }
  if (!d->equilibrating)                       // drive and brake torques on the axles (spin DOF)
    for (int k = 0; k < m->nwheelset; k++) d->qfrc[m->body_dofadr[m->wheelset_body[k]] + 4] += d->ws_torque[k];
  if (d->equilibrating || d->settling)
    for (int j = 0; j < m->ndof; j++) d->qfrc[j] -= d->dof_cdamp[j] * d->qvel[j];
}

void fe_forward(const feModel *m, feData *d) {
  memset(d->qfrc, 0, sizeof(double) * (size_t)m->ndof);
  if (d->run.speed) d->speed = fe_speedAt(d->run.speed, d->time, d->dist, &d->accel);
  fe_trackFrames(m, d);
  fe_connForces(m, d);
  fe_contactForces(m, d);
  fe_bodyForces(m, d);
  for (int j = 0; j < m->ndof; j++) d->qacc[j] = d->qfrc[j] * m->dof_invmass[j];
}

static int diverged(const feModel *m, feData *d, int body, int dof, double value, const char *why) {
  return fe_fail(FE_DIVERGED, d->message, sizeof(d->message),
                 "diverged: body %s DOF %s %s (value %.4g) at t = %.6g s, s = %.6g m",
                 fe_bodyName(m, body), fe_dof_names[dof], why, value, d->time, d->run.s_start + d->dist);
}

int fe_checkState(const feModel *m, feData *d) {
  if (d->conn_diverged) {
    return fe_fail(FE_DIVERGED, d->message, sizeof(d->message), "diverged: connection %s switches between "
                   "opposite slip limits at every step (dt = %g s is too large for its serial stiffness) at "
                   "t = %.6g s, s = %.6g m", fe_connName(m, d->conn_diverged - 1), d->run.dt, d->time,
                   d->run.s_start + d->dist);
  }
  for (int i = 1; i < m->nbody; i++) {
    const double *q = d->qpos + m->body_dofadr[i], *v = d->qvel + m->body_dofadr[i];
    for (int j = 0; j < FE_NDOF; j++) {
      if (!isfinite(q[j]) || !isfinite(v[j])) return diverged(m, d, i, j, q[j], "is not finite");
      if (j < 3 && fabs(q[j]) > m->opt.max_disp)
        return diverged(m, d, i, j, q[j], "left the bound on displacements");
      int spin = (j == 4 && m->body_level[i] == FE_WHEELSET);
      if (j >= 3 && !spin && fabs(q[j]) > m->opt.max_angle)
        return diverged(m, d, i, j, q[j], "left the small-angle bound");
    }
  }
  return FE_OK;
}

void fe_commitStates(const feModel *m, feData *d) {
  memcpy(d->conn_state, d->conn_snext, sizeof(double) * (size_t)m->nstate);
  if (d->run.contact) memcpy(d->wheel_N, d->wheel_Nnext, sizeof(double) * (size_t)m->nwheel);
}

/* Euler-Cromer over the DOFs [j0, j1): velocity first, then position with it */
static void euler_cromer(feData *d, int j0, int j1, double dt) {
  double *qpos = d->qpos, *qvel = d->qvel;
  const double *qacc = d->qacc;
  for (int j = j0; j < j1; j++) qvel[j] += qacc[j] * dt;
  for (int j = j0; j < j1; j++) qpos[j] += qvel[j] * dt;
}

/* one step: fe_forward derives the forces (and changes no state); the wheelset stage integrates the
   wheelsets whose contact needs sub-steps or the implicit update, and the rail masses; every other
   DOF advances explicitly (the wheelsets' DOFs lie in body order); the internal states are
   committed, and the state is checked for divergence every 8 steps (fe_checkState) */
int fe_step(const feModel *m, feData *d) {
  double dt = d->run.dt;
  fe_forward(m, d);
  fe_wheelsetStep(m, d);
  int j0 = 0;
  for (int w = 0; w < m->nwheelset; w++) {
    if (!fe_wheelsetOwnPath(d, w)) continue;
    int adr = m->body_dofadr[m->wheelset_body[w]];
    euler_cromer(d, j0, adr, dt);
    j0 = adr + FE_NDOF;
  }
  euler_cromer(d, j0, m->ndof, dt);
  fe_commitStates(m, d);
  d->time += dt;
  if (!d->frozen) d->dist += d->speed * dt;
  d->nstep++;
  return (d->nstep & 7) ? FE_OK : fe_checkState(m, d);
}

double fe_kineticEnergy(const feModel *m, const feData *d) {
  double e = 0;
  for (int j = 0; j < m->ndof; j++) e += 0.5 * m->dof_mass[j] * d->qvel[j] * d->qvel[j];
  return e;
}
