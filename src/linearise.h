/* Linearisation of a simulation about its current state (a steady state: at rest, running on
   straight track, or steady curving): the state-space matrix A of dx/dt = A x built by central
   differences through the same forward stages as the time step (fe_forward), the connections'
   internal states (series dampers, air-spring reservoirs) and the co-running rail masses included. */
#ifndef FERRO_LINEARISE_H
#define FERRO_LINEARISE_H

#include "model.h"

typedef struct {
  double step;            // scale of the per-DOF perturbations (1: 1e-6 m or rad on positions and
                          //   internal states, 1e-5 m/s or rad/s on velocities) [-]
  double dt_state;        // time step through which the internal states' rates are read [s]
} feLinOption;

void fe_defaultLinOption(feLinOption *o);

// size of the state vector x: qpos (ndof), qvel (ndof), the connections' internal states (nstate),
// then, with co-running rail masses, their y z phi and rates (12 per wheelset)
int fe_linearSize(const feModel *m, const feData *d);

// describes component i of x in buf ("1.1.1.y", "1.1.1.dy", "state 3 of yd1", "rail 1.1.1.L.dy")
void fe_linearStateName(const feModel *m, const feData *d, int i, char *buf, size_t len);

// A (n x n, column-major, n = fe_linearSize) about the current state; residual (if not NULL): the
// largest |qacc| at the state itself [m/s2 or rad/s2] (0 in a steady state). d is left exactly as
// it was. FE_ERROR (err) on bad options, no memory, or a non-finite derivative.
int fe_linearise(const feModel *m, feData *d, const feLinOption *o, double *A, double *residual,
                 char *err, size_t errlen);

#endif
