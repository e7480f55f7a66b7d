/* The registry of connection types (see conn.h): the table made from FE_CONN_TYPES, and the
   small facilities the force functions share: the load taken from another connection, tables,
   and the divergence report. */
#include <math.h>
#include <string.h>

#include "conn.h"

const feConnType fe_conn_types[FE_CONN_NTYPE] = {
#define ROW(id, name, fn, nstate, in_eq, doc) \
  [FE_CONN_##id] = { name, nstate, in_eq, fe_conn##fn##Force, fe_conn##fn##Stiffness, fe_conn##fn##Par, doc },
  FE_CONN_TYPES(ROW)
#undef ROW
};

int fe_connKind(const char *name) {
  for (int i = 0; i < FE_CONN_NTYPE; i++)
    if (fe_conn_types[i].name && !strcmp(fe_conn_types[i].name, name)) return i;
  return -1;
}

double fe_connLoad(const feConnCtx *c, int comp) {
  int src = c->m->conn_load[c->id];
  if (src < 0) return 0;
  const double *f = c->d->conn_f + 6 * src;    // evaluated earlier in this step (conn_order)
  if (comp >= 0 && comp < 6) return f[comp];
  if (comp == 6) return sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
  if (comp == 7) return sqrt(f[3] * f[3] + f[4] * f[4] + f[5] * f[5]);
  return 0;
}

double fe_tableEval(const double *tab, int n, double x) {
  int i = 1;
  while (i < n - 1 && x > tab[2 * i]) i++;     // segment [i-1, i], or the end segments
  double x0 = tab[2 * i - 2], y0 = tab[2 * i - 1], x1 = tab[2 * i], y1 = tab[2 * i + 1];
  return y0 + (y1 - y0) * (x - x0) / (x1 - x0);
}

void fe_connDiverged(const feConnCtx *c) {
  if (!c->d->conn_diverged) c->d->conn_diverged = c->id + 1;
}
