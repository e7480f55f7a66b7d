/* fe_linearise (see linearise.h). The derivative of the state is the time step's own: fe_forward
   gives the accelerations, the connections' next internal states over a very short step
   dt_state give their rates, the contact's reactions the rail masses' accelerations. Each column
   of A is a central difference of it about the operating point. Runs outside the time loop. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "conn.h"
#include "contact.h"
#include "linearise.h"
#include "step.h"

void fe_defaultLinOption(feLinOption *o) {
  o->step = 1;
  o->dt_state = 1e-8;
}

static int rails_on(const feData *d) {
  return d->run.contact && d->run.contact->rail.on;
}

int fe_linearSize(const feModel *m, const feData *d) {
  return 2 * m->ndof + m->nstate + (rails_on(d) ? 12 * m->nwheelset : 0);
}

void fe_linearStateName(const feModel *m, const feData *d, int i, char *buf, size_t len) {
  int nd = m->ndof;
  if (i < 2 * nd) {
    int j = i % nd, body = 1 + j / FE_NDOF;
    snprintf(buf, len, "%s.%s%s", fe_bodyName(m, body), i < nd ? "" : "d", fe_dof_names[j % FE_NDOF]);
    return;
  }
  i -= 2 * nd;
  if (i < m->nstate) {
    int c = 0;
    for (int k = 0; k < m->nconn; k++)
      if (m->conn_stateadr[k] <= i && fe_conn_types[m->conn_type[k]].nstate > 0) c = k;
    snprintf(buf, len, "state %d of %s", i - m->conn_stateadr[c], fe_connName(m, c));
    return;
  }
  i -= m->nstate;
  static const char *const rail_dof[6] = { "y", "z", "phi", "dy", "dz", "dphi" };
  (void)d;
  int w = i / 12, side = (i % 12) / 6;
  snprintf(buf, len, "rail %s.%s.%s", fe_bodyName(m, m->wheelset_body[w]), side ? "R" : "L", rail_dof[i % 6]);
}

/* perturbation of component i of x */
static double step_of(const feModel *m, const feLinOption *o, int i) {
  int nd = m->ndof;
  if (i < nd) return 1e-6 * o->step;
  if (i < 2 * nd) return 1e-5 * o->step;
  i -= 2 * nd;
  if (i < m->nstate) return 1e-6 * o->step;
  return (i - m->nstate) % 6 < 3 ? 1e-6 * o->step : 1e-5 * o->step;
}

/* x <-> the state */
static void gather(const feModel *m, const feData *d, double *x) {
  int nd = m->ndof;
  memcpy(x, d->qpos, sizeof(double) * (size_t)nd);
  memcpy(x + nd, d->qvel, sizeof(double) * (size_t)nd);
  memcpy(x + 2 * nd, d->conn_state, sizeof(double) * (size_t)m->nstate);
  if (rails_on(d)) memcpy(x + 2 * nd + m->nstate, d->rail_state, sizeof(double) * 12 * (size_t)m->nwheelset);
}

static void scatter(const feModel *m, feData *d, const double *x) {
  int nd = m->ndof;
  memcpy(d->qpos, x, sizeof(double) * (size_t)nd);
  memcpy(d->qvel, x + nd, sizeof(double) * (size_t)nd);
  memcpy(d->conn_state, x + 2 * nd, sizeof(double) * (size_t)m->nstate);
  if (rails_on(d)) memcpy(d->rail_state, x + 2 * nd + m->nstate, sizeof(double) * 12 * (size_t)m->nwheelset);
}

/* dx/dt at x: the forward stages, the internal states' rates over dt_state, the rail masses */
static void derivative(const feModel *m, feData *d, const double *x, double *f) {
  int nd = m->ndof, ns = m->nstate;
  scatter(m, d, x);
  fe_forward(m, d);
  memcpy(f, x + nd, sizeof(double) * (size_t)nd);
  memcpy(f + nd, d->qacc, sizeof(double) * (size_t)nd);
  for (int k = 0; k < ns; k++) f[2 * nd + k] = (d->conn_snext[k] - d->conn_state[k]) / d->run.dt;
  if (!rails_on(d)) return;
  const feRailSupport *rail = &d->run.contact->rail;
  for (int w = 0; w < m->nwheelset; w++)
    for (int side = 0; side < 2; side++) {
      const double *r = d->rail_state + 12 * w + 6 * side, *rf = d->rail_frc + 6 * w + 3 * side;
      double *out = f + 2 * nd + ns + 12 * w + 6 * side;
      for (int j = 0; j < 3; j++) {
        out[j] = r[3 + j];
        out[3 + j] = (rf[j] - rail->k[j] * r[j] - rail->c[j] * r[3 + j]) / rail->m[j];
      }
    }
}

int fe_linearise(const feModel *m, feData *d, const feLinOption *o, double *A, double *residual,
                 char *err, size_t errlen) {
  if (!(o->step > 0) || !isfinite(o->step))
    return fe_fail(FE_ERROR, err, errlen, "linearisation: 'step' must be a scale > 0, got %g", o->step);
  if (!(o->dt_state > 0) || !isfinite(o->dt_state))
    return fe_fail(FE_ERROR, err, errlen, "linearisation: 'dt_state' must be > 0 [s], got %g", o->dt_state);
  int n = fe_linearSize(m, d);
  double *x = malloc(sizeof(double) * 3 * (size_t)n), *backup = malloc(d->nbuffer);
  if (!x || !backup) {
    free(x);
    free(backup);
    return fe_fail(FE_ERROR, err, errlen, "linearisation: out of memory (%d states)", n);
  }
  double *fp = x + n, *fm = fp + n;
  feData saved = *d;                       // the scalars; the arrays through the buffer
  memcpy(backup, d->buffer, d->nbuffer);
  d->run.dt = o->dt_state;
  d->run.speed = NULL;                     // the speed of the operating point, held
  d->equilibrating = d->settling = 0;
  gather(m, d, x);
  derivative(m, d, x, fp);
  double res = 0;
  for (int j = 0; j < m->ndof; j++) res = fmax(res, fabs(fp[m->ndof + j]));
  int status = FE_OK;
  for (int i = 0; i < n && status == FE_OK; i++) {
    double h = step_of(m, o, i), xi = x[i];
    x[i] = xi + h;
    derivative(m, d, x, fp);
    x[i] = xi - h;
    derivative(m, d, x, fm);
    x[i] = xi;
    double *col = A + (size_t)i * n;
    for (int r = 0; r < n; r++) {
      col[r] = (fp[r] - fm[r]) / (2 * h);
      if (!isfinite(col[r])) {
        char a[96], b[96];
        fe_linearStateName(m, d, r, a, sizeof(a));
        fe_linearStateName(m, d, i, b, sizeof(b));
        status = fe_fail(FE_ERROR, err, errlen, "linearisation: the derivative of %s by %s is not finite", a, b);
        break;
      }
    }
  }
  memcpy(d->buffer, backup, d->nbuffer);
  *d = saved;
  free(x);
  free(backup);
  if (residual) *residual = res;
  return status;
}
