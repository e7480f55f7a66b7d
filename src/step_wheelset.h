/* The wheelset stage of the step: the wheelsets whose contact is too stiff for the explicit update
   are integrated here, each once by the path fe_contactForces chose (contact sub-steps, or the
   linearly implicit update with its creep damping and contact stiffness), and so are the
   co-running rail masses of every wheelset. */
#ifndef FERRO_STEP_WHEELSET_H
#define FERRO_STEP_WHEELSET_H

#include "model.h"

// after fe_forward, over the step d->run.dt: the wheelsets with ws_nsub[w] > 0 in that many contact
// sub-steps, those with ws_implicit[w] linearly implicitly, and the rail masses of every wheelset
// (with their wheelset when it is sub-stepped or implicit, else explicitly); qpos, qvel and
// rail_state in place. Nothing without a contact. fe_step updates the other DOFs explicitly.
void fe_wheelsetStep(const feModel *m, feData *d);

// 1 when fe_wheelsetStep integrates wheelset w in this step (fe_step's explicit update skips it)
static inline int fe_wheelsetOwnPath(const feData *d, int w) {
  return d->run.contact && (d->ws_nsub[w] || d->ws_implicit[w]);
}

#endif
