/* A wheelset held at a prescribed lateral position and yaw under a vertical load per wheel, rolling
   freely at a speed: the quasi-static contact problem of the Manchester contact benchmark. Finds the
   wheelset height, roll and spin that balance the loads and the longitudinal forces (or, with the roll
   prescribed, the height that balances one wheel's load). */
#ifndef FERRO_CONTACT_SOLVE_H
#define FERRO_CONTACT_SOLVE_H

#include <stddef.h>

#include "contact.h"

typedef struct {
  double y, yaw;          // wheelset lateral displacement [m], yaw [rad]
  double load;            // vertical load on each wheel [N]
  double V;               // rolling speed [m/s]
  double r0;              // nominal rolling radius [m]
  int fix_roll;           // 1: the roll is prescribed (`roll`), only the load of wheel `wheel` is
                          //    balanced, through z (a one-wheel problem, as CONTACT solves it)
  double roll;            // prescribed roll [rad]
  int fix_omega;          // 1: the wheelset angular velocity is prescribed (`omega`)
  double omega;           // prescribed angular velocity about the axle [rad/s]
  int wheel;              // with fix_roll: the wheel whose load is balanced, FE_LEFT or FE_RIGHT
} feSolveSpec;

typedef struct {
  double z, phi;          // wheelset vertical displacement [m] and roll [rad] found
  double omega;           // wheelset angular velocity about its axle [rad/s] (free rolling)
  feWheelResult wheel[2]; // FE_LEFT, FE_RIGHT
  int iterations;
} feSolveResult;

int fe_contactSolve(const feContact *c, int w, const feSolveSpec *s, feSolveResult *out,
                    char *err, size_t errlen);

#endif
