/* Snapshots of a simulation's state (see snapshot.h): one copy of the state buffer and of the
   scalars of feData; the model fingerprint hashes the arrays of the X-macro table. */
#include <stdlib.h>
#include <string.h>

#include "snapshot.h"

static unsigned long long fnv(unsigned long long h, const void *p, size_t n) {
  const unsigned char *b = p;
  for (size_t i = 0; i < n; i++) h = (h ^ b[i]) * 1099511628211ull;
  return h;
}

unsigned long long fe_modelHash(const feModel *m) {
  unsigned long long h = 14695981039346656037ull;
  const int sizes[] = { m->nbody, m->ndof, m->nconn, m->nstate, m->nnames, m->nwheelset };
  h = fnv(h, sizes, sizeof(sizes));
  h = fnv(h, &m->opt, sizeof(m->opt));
#define X(type, name, rows, cols, comment) \
  h = fnv(h, m->name, sizeof(type) * (size_t)m->rows * (size_t)(cols));
  FE_MODEL_ARRAYS(X)
#undef X
  return h;
}

int fe_snapshotTake(const feModel *m, const feData *d, feSnapshot *s) {
  memset(s, 0, sizeof(*s));
  s->buffer = malloc(d->nbuffer ? d->nbuffer : 8);
  if (!s->buffer) return FE_ERROR;
  memcpy(s->buffer, d->buffer, d->nbuffer);
  s->nbuffer = d->nbuffer;
  s->model_hash = fe_modelHash(m);
  s->nbody = m->nbody, s->nconn = m->nconn, s->nstate = m->nstate, s->nwheel = m->nwheel;
  s->time = d->time, s->dist = d->dist, s->speed = d->speed, s->gscale = d->gscale, s->accel = d->accel;
  s->frame_s = d->frame_s, s->min_substep = d->min_substep;
  s->frame_valid = d->frame_valid, s->frozen = d->frozen, s->settling = d->settling;
  s->equilibrating = d->equilibrating, s->conn_diverged = d->conn_diverged;
  s->nstep = d->nstep;
  return FE_OK;
}

int fe_snapshotRestore(const feModel *m, feData *d, const feSnapshot *s, char *err, size_t errlen) {
  if (!s->buffer) return fe_fail(FE_ERROR, err, errlen, "restore: the snapshot is empty (freed)");
  if (s->model_hash != fe_modelHash(m) || s->nbuffer != d->nbuffer)
    return fe_fail(FE_ERROR, err, errlen, "restore: the snapshot was taken of another model (%d bodies, %d "
                   "connections, %d wheels) than this simulation's (%d bodies, %d connections, %d wheels%s)",
                   s->nbody - 1, s->nconn, s->nwheel, m->nbody - 1, m->nconn, m->nwheel,
                   s->nbody == m->nbody && s->nconn == m->nconn && s->nwheel == m->nwheel
                       ? ", the same sizes but other parameters or equilibrium" : "");
  memcpy(d->buffer, s->buffer, s->nbuffer);
  d->time = s->time, d->dist = s->dist, d->speed = s->speed, d->gscale = s->gscale, d->accel = s->accel;
  d->frame_s = s->frame_s, d->min_substep = s->min_substep;
  d->frame_valid = s->frame_valid, d->frozen = s->frozen, d->settling = s->settling;
  d->equilibrating = s->equilibrating, d->conn_diverged = s->conn_diverged;
  d->nstep = s->nstep;
  d->derail_kind = 0;
  d->message[0] = 0;
  return FE_OK;
}

void fe_snapshotFree(feSnapshot *s) {
  free(s->buffer);
  memset(s, 0, sizeof(*s));
}
