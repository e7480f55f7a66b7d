/* Allocation, copy and naming of feModel and feData: the X-macro tables of model.h carve every
   array from one buffer, so a model or a state is a single block of memory. */
#include <stdlib.h>
#include <string.h>

#include "model.h"

#define ALIGNED(n) (((n) + 7u) & ~(size_t)7u)

#define COUNT(m, rows, cols) ((size_t)(m)->rows * (size_t)(cols))   // elements of a table row

static size_t model_bytes(const feModel *m) {
  size_t bytes = 0;
#define X(type, name, rows, cols, comment) bytes += ALIGNED(sizeof(type) * COUNT(m, rows, cols));
  FE_MODEL_ARRAYS(X)
#undef X
  return bytes;
}

int fe_allocModel(feModel *m) {
  m->ndof = FE_NDOF * (m->nbody - 1);
  m->nwheel = 2 * m->nwheelset;
  size_t bytes = model_bytes(m);
  char *p = calloc(1, bytes ? bytes : 8);
  if (!p) return FE_ERROR;
  m->buffer = p;
#define X(type, name, rows, cols, comment) \
  m->name = (type *)(void *)p; p += ALIGNED(sizeof(type) * COUNT(m, rows, cols));
  FE_MODEL_ARRAYS(X)
#undef X
  return FE_OK;
}

void fe_freeModel(feModel *m) {
  free(m->buffer);
  memset(m, 0, sizeof(*m));
}

int fe_copyModel(feModel *dst, const feModel *src) {
  *dst = *src;
  if (fe_allocModel(dst) != FE_OK) return FE_ERROR;
  memcpy(dst->buffer, src->buffer, model_bytes(src));
  return FE_OK;
}

void fe_equilibriumFields(feModel *m, feEquilField f[FE_NEQUIL]) {
  int k = 0;
#define E(type, fname, rows, cols, comment) \
  f[k++] = (feEquilField){ #fname, strchr(#fname, '_') + 1, m->fname, (int)COUNT(m, rows, cols) };
  FE_MODEL_EQUILIBRIUM(E)
#undef E
}

void fe_defaultRun(const feModel *m, feRun *r) {
  memset(r, 0, sizeof(*r));
  r->dt = m->opt.dt;
  r->track_refresh = 0.2;
  r->track_gauge = 1.435;
}

static size_t data_bytes;   // fe_dataBytes

int fe_makeData(const feModel *m, feData *d) {
  memset(d, 0, sizeof(*d));
  fe_defaultRun(m, &d->run);
  size_t bytes = 0;
#define X(type, name, rows, cols, comment) bytes += ALIGNED(sizeof(type) * COUNT(m, rows, cols));
  FE_DATA_ARRAYS(X)
#undef X
  char *p = calloc(1, bytes ? bytes : 8);
  if (!p) return FE_ERROR;
  d->buffer = p;
  d->nbuffer = bytes;
  data_bytes += bytes;
#define X(type, name, rows, cols, comment) \
  d->name = (type *)(void *)p; p += ALIGNED(sizeof(type) * COUNT(m, rows, cols));
  FE_DATA_ARRAYS(X)
#undef X
  fe_resetData(m, d);
  return FE_OK;
}

size_t fe_dataBytes(void) { return data_bytes; }

void fe_freeData(feData *d) {
  if (d->buffer) data_bytes -= d->nbuffer;
  free(d->buffer);
  memset(d, 0, sizeof(*d));
}

/* state at the stored equilibrium, at rest, time and distance zero */
void fe_resetData(const feModel *m, feData *d) {
  d->time = d->dist = d->speed = 0;
  d->gscale = 1;
  d->nstep = 0;
  d->equilibrating = 0;
  d->min_substep = 0;
  d->accel = 0;
  d->frame_s = 0;
  d->frame_valid = 0;
  d->conn_diverged = 0;
  d->derail_wheel = d->derail_kind = 0;
  d->derail_value = d->derail_limit = 0;
  d->message[0] = 0;
  for (int i = 1; i < m->nbody; i++)
    memcpy(d->qpos + m->body_dofadr[i], m->body_qpos0 + 6 * i, 6 * sizeof(double));
  memset(d->qvel, 0, sizeof(double) * (size_t)m->ndof);
  memset(d->qacc, 0, sizeof(double) * (size_t)m->ndof);
  memset(d->qfrc, 0, sizeof(double) * (size_t)m->ndof);
  memset(d->conn_state, 0, sizeof(double) * (size_t)m->nstate);
  memset(d->conn_snext, 0, sizeof(double) * (size_t)m->nstate);
  memset(d->rail_state, 0, sizeof(double) * 6 * (size_t)m->nwheel);
  memset(d->ws_torque, 0, sizeof(double) * (size_t)m->nwheelset);   // inputs back to none
  for (int wi = 0; wi < m->nwheel; wi++)    // the rail masses at their stored equilibrium
    memcpy(d->rail_state + 6 * wi, m->wheel_rail0 + 3 * wi, 3 * sizeof(double));
  memset(d->conn_f, 0, sizeof(double) * 6 * (size_t)m->nconn);
  memset(d->wheel_nadal, 0, sizeof(double) * (size_t)m->nwheel);
}

const char *fe_bodyName(const feModel *m, int body) {
  return m->names + m->body_name[body];
}

const char *fe_connName(const feModel *m, int conn) {
  return m->names + m->conn_name[conn];
}

int fe_name2body(const feModel *m, const char *name) {
  for (int i = 0; i < m->nbody; i++)
    if (!strcmp(fe_bodyName(m, i), name)) return i;
  return -1;
}

int fe_name2conn(const feModel *m, const char *name) {
  for (int i = 0; i < m->nconn; i++)
    if (!strcmp(fe_connName(m, i), name)) return i;
  return -1;
}
