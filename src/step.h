/* The time step: the forward stages (speed profile, track frames, connection kinematics and forces,
   wheel-rail contact, body forces, accelerations), then the integration: the wheelset stage
   (step_wheelset.h: contact sub-steps, the linearly implicit update, the rail masses), the explicit
   Euler-Cromer update of every other DOF, and the commit of the internal states. */
#ifndef FERRO_STEP_H
#define FERRO_STEP_H

#include "model.h"

extern const char *const fe_dof_names[FE_NDOF];  // x y z phi chi psi

void fe_connKinematics(const feModel *m, feData *d);  // conn_d, conn_v from qpos, qvel (and the track)
void fe_connForces(const feModel *m, feData *d);      // conn_f and conn_snext; adds to qfrc
void fe_bodyForces(const feModel *m, feData *d);      // gravity, gyroscopics, equilibration damping
// all stages: qfrc, qacc and the derived outputs at the current state; changes no state (the
// next internal states go to conn_snext, wheel_Nnext), so observers may call it at any time
void fe_forward(const feModel *m, feData *d);
int fe_step(const feModel *m, feData *d);             // one step (forward, integrate, commit)
// the next internal states the forces computed become the state (conn_snext -> conn_state,
// wheel_Nnext -> wheel_N); fe_step calls it after its integration, a host imposing the motion
// of the bodies itself (a test rig) after its own update
void fe_commitStates(const feModel *m, feData *d);
int fe_checkState(const feModel *m, feData *d);       // divergence test of qpos, qvel
double fe_kineticEnergy(const feModel *m, const feData *d);

#endif
