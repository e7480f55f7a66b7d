/* fe_equilibrate (see equilibrate.h). Reuses the step pipeline with d->equilibrating set, which
   turns connection damping off, keeps non-linear elements out, and adds per-DOF critical damping
   2·sqrt(k·m) from the diagonal stiffness of the linear connections. */
#include <math.h>
#include <string.h>

#include "conn.h"
#include "contact.h"
#include "equilibrate.h"
#include "error.h"
#include "interrupt.h"
#include "loadpath.h"
#include "step.h"

void fe_defaultEquilOption(feEquilOption *o) {
  o->tau = 0.2;
  o->tmax = 60;
  o->dt = 0;
  o->residual_tol = 1e-9;
  o->kinetic_tol = 1e-14;
  o->contact = NULL;
}

static double total_weight(const feModel *m) {
  double w = 0;
  for (int i = 1; i < m->nbody; i++) w += m->body_mass[i] * m->opt.gravity;
  return w;
}

/* an estimate of the wheel-rail contact's stiffness to the track of each DOF (two serial
   stiffnesses in z, their roll stiffness about the wheelset), 0 without contact */
static void contact_stiffness(const feModel *m, const feContact *c, double *k) {
  memset(k, 0, sizeof(double) * (size_t)m->ndof);
  if (!c) return;
  for (int w = 0; w < m->nwheelset; w++) {
    int adr = m->body_dofadr[m->wheelset_body[w]];
    double kz = c->kind == FE_CONTACT_CONE ? c->cone[w].k_vertical : c->k_serial;
    k[adr + 2] += 2 * kz;
    k[adr + 3] += 2 * kz * 0.75 * 0.75;
  }
}

/* diagonal stiffness of each DOF: the load-carrying connections plus the contact's estimate */
static void equilibrium_stiffness(const feModel *m, const feContact *c, double *k) {
  contact_stiffness(m, c, k);
  for (int j = 0; j < m->ndof; j++) k[j] += m->dof_kdiag[j];
}

/* step small enough for the stiffest DOF: omega·dt <= 0.25, and at most dt */
static double stable_dt(const feModel *m, double dt, const double *k) {
  double wmax = 0;
  for (int j = 0; j < m->ndof; j++) wmax = fmax(wmax, sqrt(k[j] / m->dof_mass[j]));
  if (wmax > 0) dt = fmin(dt, 0.25 / wmax);
  return dt;
}

/* largest static generalised force imbalance (damping excluded), relative to the weight */
static double static_residual(const feModel *m, const feData *d, double weight) {
  double r = 0;
  for (int j = 0; j < m->ndof; j++)
    r = fmax(r, fabs(d->qfrc[j] + d->dof_cdamp[j] * d->qvel[j]));
  return r / weight;
}

static void store_equilibrium(feModel *m, feData *d) {
  fe_connKinematics(m, d);
  for (int wi = 0; wi < m->nwheel; wi++)
    memcpy(m->wheel_rail0 + 3 * wi, d->rail_state + 6 * wi, 3 * sizeof(double));
  for (int i = 1; i < m->nbody; i++)
    memcpy(m->body_qpos0 + 6 * i, d->qpos + m->body_dofadr[i], 6 * sizeof(double));
  for (int c = 0; c < m->nconn; c++) {
    memcpy(m->conn_d0 + 6 * c, d->conn_d + 6 * c, 6 * sizeof(double));
    if (fe_conn_types[m->conn_type[c]].in_equilibrium)
      memcpy(m->conn_f0 + 6 * c, d->conn_f + 6 * c, 6 * sizeof(double));
    else
      memset(m->conn_f0 + 6 * c, 0, 6 * sizeof(double));
  }
}

/* residual and kinetic energy of the state reached, with the forces at its own time */
static void final_report(const feModel *m, feData *d, const feEquilOption *o, double weight,
                         feEquilReport *r) {
  d->gscale = d->time < 18 * o->tau ? 1 - exp(-d->time / o->tau) : 1;
  fe_forward(m, d);
  r->residual = static_residual(m, d, weight);
  r->kinetic = fe_kineticEnergy(m, d);
}

/* the step of the equilibration: o->dt, or omega·dt <= 0.25 on the stiffest DOF (with its contact
   estimate k) and on the rail masses on their contact and supports */
static double equilibrium_dt(const feModel *m, const feEquilOption *o, const double *k) {
  double dt = o->dt > 0 ? o->dt : stable_dt(m, m->opt.dt, k);
  const feContact *c = o->contact;
  if (c && c->rail.on)
    for (int j = 0; j < 3; j++) {
      double kr = c->rail.k[j] + (j == 2 ? c->k_serial * c->rail.h * c->rail.h : c->k_serial);
      dt = fmin(dt, 0.25 / sqrt(kr / c->rail.m[j]));
    }
  return dt;
}

/* the failure report of an equilibration that ran to tmax (the gravity ramp named if unfinished) */
static int not_converged(const feEquilOption *o, const feData *d, const feEquilReport *r, double ramp_end,
                         char *err, size_t errlen) {
  if (d->time < ramp_end)
    return fe_fail(FE_ERROR, err, errlen, "equilibration did not converge in %g s: residual %.3g of the "
                   "weight, kinetic energy %.3g J (gravity still rising: %.4g %% of g; its ramp takes "
                   "18 tau = %g s)", o->tmax, r->residual, r->kinetic, 100 * d->gscale, ramp_end);
  return fe_fail(FE_ERROR, err, errlen, "equilibration did not converge in %g s: residual %.3g of the "
                 "weight, kinetic energy %.3g J", o->tmax, r->residual, r->kinetic);
}

int fe_equilibrate(feModel *m, const feEquilOption *o, feEquilReport *r, char *err, size_t errlen) {
  feEquilOption def;
  if (!o) { fe_defaultEquilOption(&def); o = &def; }
  memset(r, 0, sizeof(*r));
  feEquilField eq[FE_NEQUIL];                   // the equilibrium found from zero
  fe_equilibriumFields(m, eq);
  for (int i = 0; i < FE_NEQUIL; i++) memset(eq[i].data, 0, sizeof(double) * (size_t)eq[i].count);
  feData d;
  if (fe_makeData(m, &d) != FE_OK) return fe_fail(FE_ERROR, err, errlen, "out of memory");
  contact_stiffness(m, o->contact, d.dof_cdamp);   // every body's weight must reach the track
  if (fe_checkLoadPath(m, d.dof_cdamp, err, errlen) != FE_OK) {
    fe_freeData(&d);
    return FE_ERROR;
  }
  equilibrium_stiffness(m, o->contact, d.dof_cdamp);
  d.run.dt = equilibrium_dt(m, o, d.dof_cdamp);    // its own step, on its contact
  d.run.contact = o->contact;
  for (int j = 0; j < m->ndof; j++) d.dof_cdamp[j] = 2 * sqrt(d.dof_cdamp[j] * m->dof_mass[j]);
  d.equilibrating = 1;
  double weight = total_weight(m), ramp_end = 18 * o->tau;
  int status = FE_OK;
  fe_running = 1;
  while (d.time < o->tmax) {
    d.gscale = d.time < ramp_end ? 1 - exp(-d.time / o->tau) : 1;
    status = fe_step(m, &d);
    if (status != FE_OK) break;
    if (fe_interrupt) { status = FE_INTERRUPTED; break; }
    if (d.gscale < 1 || d.nstep % 16) continue;
    r->residual = static_residual(m, &d, weight);
    r->kinetic = fe_kineticEnergy(m, &d);
    if (r->residual < o->residual_tol && r->kinetic < o->kinetic_tol * weight) {
      r->converged = 1;
      break;
    }
  }
  fe_running = 0;
  fe_interruptTerminate();   // SIGTERM, SIGHUP: nothing to write, the process ends
  r->steps = d.nstep;
  r->time = d.time;
  r->dt = d.run.dt;
  if (status == FE_DIVERGED) status = fe_fail(FE_DIVERGED, err, errlen, "equilibration %s", d.message);
  else if (status == FE_INTERRUPTED) status = fe_fail(FE_INTERRUPTED, err, errlen, "equilibration interrupted");
  else if (!r->converged) {
    final_report(m, &d, o, weight, r);
    status = not_converged(o, &d, r, ramp_end, err, errlen);
  }
  if (status == FE_OK) {
    d.equilibrating = 0;          // record the forces of the undamped model at rest, at the
    d.run.dt = m->opt.dt;         // model's own step (that of a run by default)
    memset(d.qvel, 0, sizeof(double) * (size_t)m->ndof);
    memset(d.qfrc, 0, sizeof(double) * (size_t)m->ndof);
    fe_connKinematics(m, &d);
    fe_connForces(m, &d);
    store_equilibrium(m, &d);
  }
  fe_freeData(&d);
  return status;
}

static int is_spin(const feModel *m, int j) {
  return j % FE_NDOF == 4 && m->body_level[1 + j / FE_NDOF] == FE_WHEELSET;
}

/* kinetic energy of the motion that settles: every DOF but the wheelsets' spin perturbation, whose
   steady value (the rolling radius the wheelset runs on) is part of the rolling state */
static double settling_energy(const feModel *m, const feData *d) {
  double e = 0;
  for (int j = 0; j < m->ndof; j++)
    if (!is_spin(m, j)) e += 0.5 * m->dof_mass[j] * d->qvel[j] * d->qvel[j];
  return e;
}

/* largest torque imbalance on a wheelset's spin [N m] */
static double spin_imbalance(const feModel *m, const feData *d) {
  double t = 0;
  for (int j = 0; j < m->ndof; j++) if (is_spin(m, j)) t = fmax(t, fabs(d->qfrc[j]));
  return t;
}

#define SETTLE_VRMS 1e-4   // at rest: mass-weighted rms velocity below this [m/s]
#define SETTLE_SPIN 1e-5   // and spin torques balanced to this x the vehicle's mass [N m / kg]

typedef struct { double energy, spin; } settleTol;   // [J], [N m]

static settleTol settle_tol(const feModel *m) {
  double mass = 0;
  for (int i = 1; i < m->nbody; i++) mass += m->body_mass[i];
  return (settleTol){ 0.5 * mass * SETTLE_VRMS * SETTLE_VRMS, SETTLE_SPIN * mass };
}

static int settled(const feModel *m, const feData *d, settleTol tol) {
  return settling_energy(m, d) < tol.energy && spin_imbalance(m, d) < tol.spin;
}

int fe_settle(const feModel *m, feData *d, double tmax, feEquilReport *r, char *err, size_t errlen) {
  memset(r, 0, sizeof(*r));
  double run_dt = d->run.dt;                     // the run's step, restored at the end
  equilibrium_stiffness(m, d->run.contact, d->dof_cdamp);
  d->run.dt = stable_dt(m, run_dt, d->dof_cdamp);
  for (int j = 0; j < m->ndof; j++) d->dof_cdamp[j] = 2 * sqrt(d->dof_cdamp[j] * m->dof_mass[j]);
  double t0 = d->time;
  settleTol tol = settle_tol(m);
  long long n0 = d->nstep;
  int status = FE_OK;
  d->frozen = d->settling = 1;
  fe_running = 1;
  while (d->time - t0 < tmax) {
    if ((status = fe_step(m, d)) != FE_OK) break;
    if (fe_interrupt) { status = FE_INTERRUPTED; break; }
    if ((d->nstep & 63) == 0 && settled(m, d, tol)) { r->converged = 1; break; }
  }
  fe_running = 0;
  fe_interruptTerminate();
  d->frozen = d->settling = 0;
  r->steps = d->nstep - n0;
  r->time = d->time - t0;
  r->dt = d->run.dt;
  d->run.dt = run_dt;
  r->kinetic = settling_energy(m, d);
  double spin = spin_imbalance(m, d);
  d->time = t0;
  d->nstep = n0;
  for (int j = 0; j < m->ndof; j++) if (!is_spin(m, j)) d->qvel[j] = 0;
  d->frame_valid = 0;
  if (status == FE_DIVERGED) status = fe_fail(FE_DIVERGED, err, errlen, "settle %s", d->message);
  else if (status == FE_INTERRUPTED) status = fe_fail(FE_INTERRUPTED, err, errlen, "settle interrupted");
  else if (!r->converged)
    status = fe_fail(FE_ERROR, err, errlen, "settle did not converge in %g s: kinetic energy %.3g J (at rest: "
                     "below %.3g J, an rms velocity of %g m/s), wheelset spin torque imbalance %.3g N m "
                     "(below %.3g N m); the state reached is kept, settle again or give a longer time",
                     tmax, r->kinetic, tol.energy, SETTLE_VRMS, spin, tol.spin);
  return status;
}
