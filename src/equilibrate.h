/* Static equilibrium (VOCO paper §4.2, doc/theory.md "Equilibration"): the full non-linear model runs while gravity rises
   from 0 to g with an exponential saturation; viscous dampers are replaced by critical damping;
   the run stops when the kinetic energy and the force residual show a static equilibrium. */
#ifndef FERRO_EQUILIBRATE_H
#define FERRO_EQUILIBRATE_H

#include "model.h"

typedef struct {
  double tau;             // time constant of the gravity ramp [s]
  double tmax;            // give up after this simulated time [s]
  double dt;              // time step; 0: chosen from the stiffest DOF
  double residual_tol;    // force residual / total weight that counts as equilibrium
  double kinetic_tol;     // at rest: kinetic energy below kinetic_tol x total weight x 1 m [-] (both
                          //   tested every 16 steps once gravity is full; fe_settle has its own test)
  const struct feContact *contact;  // the wheelsets stand on their rails through it; NULL: on their
                                    //   connections only (borrowed for the call)
} feEquilOption;

typedef struct {
  long long steps;        // iterations (time steps) taken
  double time;            // simulated time [s]
  double dt;              // step used [s]
  double residual;        // largest generalised force imbalance / total weight
  double kinetic;         // kinetic energy at the end [J] (fe_settle: without the wheelsets' spin)
  int converged;
} feEquilReport;

void fe_defaultEquilOption(feEquilOption *o);

// Finds the equilibrium and stores it in the model (the FE_MODEL_EQUILIBRIUM arrays: body_qpos0,
// wheel_rail0, conn_d0, conn_f0): the last stage of making a model, before any simulation uses it.
// Runs its own feData, with the step chosen from the stiffest DOF (o->dt: 0) and o->contact.
int fe_equilibrate(feModel *m, const feEquilOption *o, feEquilReport *r, char *err, size_t errlen);

// Settles a running simulation where it stands: the vehicle held at its place on the track (the
// frame does not advance; in a constant curve or on straight track that is the same as running on),
// every DOF critically damped on top of all forces, until the kinetic energy of every DOF but the
// wheelsets' spin is below 1/2 M (1e-4 m/s)^2 (an rms velocity of 0.1 mm/s, M the vehicle's mass)
// and the spin torques balance to 1e-5 N m per kg of the vehicle (the spin perturbation settles to
// the rolling radius the wheelset runs on: it is kept). Other velocities are zeroed at the end;
// time is left as it was, and so is d->run (the settling steps use their own dt). FE_ERROR (err says so, with the kinetic energy) when tmax passes first;
// the state reached is kept. r->kinetic: that kinetic energy [J].
int fe_settle(const feModel *m, feData *d, double tmax, feEquilReport *r, char *err, size_t errlen);

#endif
