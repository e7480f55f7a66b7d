/* Snapshots of a simulation's state: the whole feData (bodies, connection internal states, contact
   sub-states, rail masses, track frames and cursors, time, distance, speed) copied aside and put back
   bit for bit, so a run restored from a snapshot repeats the uninterrupted one exactly. A snapshot
   carries a fingerprint of its model and is refused by any other. */
#ifndef FERRO_SNAPSHOT_H
#define FERRO_SNAPSHOT_H

#include "model.h"

typedef struct {
  unsigned long long model_hash;  // fe_modelHash of the model the state belongs to
  int nbody, nconn, nstate, nwheel;
  double time, dist, speed, gscale, accel, frame_s, min_substep;
  int frame_valid, frozen, settling, equilibrating, conn_diverged;
  long long nstep;
  size_t nbuffer;         // bytes of the state arrays
  void *buffer;           // their copy (NULL: empty snapshot)
} feSnapshot;

// 64-bit FNV-1a fingerprint of a model: its sizes, options and every array (equilibrium included)
unsigned long long fe_modelHash(const feModel *m);

// copies the state d of model m into s (allocates; FE_ERROR out of memory)
int fe_snapshotTake(const feModel *m, const feData *d, feSnapshot *s);
// puts the state of s back into d: FE_ERROR (err) when s belongs to another model. d->run (the run's
// options and inputs) is kept: a snapshot is state only
int fe_snapshotRestore(const feModel *m, feData *d, const feSnapshot *s, char *err, size_t errlen);
void fe_snapshotFree(feSnapshot *s);

#endif
