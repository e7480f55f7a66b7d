/* fe_modes (see modes.h): fe_linearise, then LAPACK dgeev on the state-space matrix; each complex
   pair kept once (omega >= 0); the positions' part of each eigenvector weighed by the DOF masses
   gives the DOFs' shares of the mode's kinetic energy. Runs outside the time loop; allocates. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "modes.h"

void dgeev_(const char *jobvl, const char *jobvr, const int *n, double *a, const int *lda, double *wr,
            double *wi, double *vl, const int *ldvl, double *vr, const int *ldvr, double *work,
            const int *lwork, int *info);

#define ZERO_EIG 1e-9     // |lambda| below this [1/s] is a zero eigenvalue (a rigid motion)
#define STATE_ONLY 1e-9   // positions and velocities below this part of the vector: internal states alone

void fe_freeModes(feModes *md) {
  free(md->re);
  free(md->A);
  memset(md, 0, sizeof(*md));
}

typedef struct {
  double f, re;
  int col;                // column of the eigenvalue in dgeev's output
} Order;

static int by_frequency(const void *a, const void *b) {
  const Order *x = a, *y = b;
  if (x->f != y->f) return x->f < y->f ? -1 : 1;
  if (x->re != y->re) return x->re < y->re ? -1 : 1;
  return x->col - y->col;
}

/* shares and the scaled shape of mode k from eigenvector columns (vre, vim) of length n */
static void mode_shape(feModes *md, int k, int n, const double *dof_mass, const double *vre, const double *vim) {
  int nd = md->ndof;
  double *share = md->share + (size_t)k * nd, *sr = md->shape_re + (size_t)k * nd, *si = md->shape_im + (size_t)k * nd;
  double sum = 0, all = 0, qv = 0;
  int top = 0;
  for (int j = 0; j < n; j++) {
    double a2 = vre[j] * vre[j] + (vim ? vim[j] * vim[j] : 0);
    all += a2;
    if (j < 2 * nd) qv += a2;
    if (j < nd) {
      share[j] = dof_mass[j] * a2;
      sum += share[j];
      if (share[j] > share[top]) top = j;
    }
  }
  if (!(sum > 0) || qv < STATE_ONLY * all) {
    memset(share, 0, sizeof(double) * (size_t)nd);
    return;
  }
  double tr = vre[top], ti = vim ? vim[top] : 0, t2 = tr * tr + ti * ti;
  for (int j = 0; j < nd; j++) {
    double ar = vre[j], ai = vim ? vim[j] : 0;
    share[j] /= sum;
    sr[j] = (ar * tr + ai * ti) / t2;       // (a / t) = a conj(t) / |t|^2
    si[j] = (ai * tr - ar * ti) / t2;
  }
}

int fe_modesOf(double *A, int n, int ndof, const double *dof_mass, feModes *out, char *err, size_t errlen) {
  int info = 0, lwork = -1, one = 1;
  double query;
  double *wr = malloc(sizeof(double) * (size_t)n * (2 + (size_t)n)), *work = NULL;
  Order *ord = malloc(sizeof(Order) * (size_t)n);
  if (!wr || !ord) goto nomem;
  double *wi = wr + n, *vr = wi + n;
  dgeev_("N", "V", &n, A, &n, wr, wi, NULL, &one, vr, &n, &query, &lwork, &info);
  lwork = info ? 0 : (int)query;
  if (lwork > 0 && !(work = malloc(sizeof(double) * (size_t)lwork))) goto nomem;
  if (lwork > 0) dgeev_("N", "V", &n, A, &n, wr, wi, NULL, &one, vr, &n, work, &lwork, &info);
  if (lwork <= 0 || info) {
    free(wr); free(work); free(ord);
    return fe_fail(FE_ERROR, err, errlen, "modes: the eigenvalue solver failed (LAPACK dgeev info %d)", info);
  }
  int nm = 0;
  for (int j = 0; j < n; j++) {
    if (wi[j] < 0) continue;
    ord[nm].f = wi[j] / (2 * M_PI);
    ord[nm].re = wr[j];
    ord[nm++].col = j;
  }
  qsort(ord, (size_t)nm, sizeof(Order), by_frequency);
  out->nmode = nm;
  out->ndof = ndof;
  out->nstate = n;
  size_t per = 4 + 3 * (size_t)ndof;
  if (!(out->re = calloc((size_t)nm * per, sizeof(double)))) goto nomem;
  out->im = out->re + nm;
  out->freq = out->im + nm;
  out->zeta = out->freq + nm;
  out->share = out->zeta + nm;
  out->shape_re = out->share + (size_t)nm * ndof;
  out->shape_im = out->shape_re + (size_t)nm * ndof;
  for (int k = 0; k < nm; k++) {
    int j = ord[k].col;
    double mag = hypot(wr[j], wi[j]);
    out->re[k] = wr[j];
    out->im[k] = wi[j];
    out->freq[k] = ord[k].f;
    out->zeta[k] = mag > ZERO_EIG ? -wr[j] / mag : 0;
    if (ndof > 0) mode_shape(out, k, n, dof_mass, vr + (size_t)j * n, wi[j] > 0 ? vr + (size_t)(j + 1) * n : NULL);
  }
  free(wr); free(work); free(ord);
  return FE_OK;
nomem:
  free(wr); free(work); free(ord);
  return fe_fail(FE_ERROR, err, errlen, "modes: out of memory (%d states)", n);
}

int fe_modes(const feModel *m, feData *d, const feLinOption *o, feModes *out, char *err, size_t errlen) {
  memset(out, 0, sizeof(*out));
  int n = fe_linearSize(m, d);
  double *A = malloc(sizeof(double) * (size_t)n * (size_t)n * 2);
  if (!A) return fe_fail(FE_ERROR, err, errlen, "modes: out of memory (%d states)", n);
  int status = fe_linearise(m, d, o, A, &out->residual, err, errlen);
  if (status == FE_OK) {
    memcpy(A + (size_t)n * n, A, sizeof(double) * (size_t)n * n);   // dgeev overwrites its copy
    status = fe_modesOf(A + (size_t)n * n, n, m->ndof, m->dof_mass, out, err, errlen);
  }
  out->A = A;                    // kept (its first n x n) for the caller; freed by fe_freeModes
  if (status != FE_OK) fe_freeModes(out);
  return status;
}

int fe_leastDamped(const feModes *md, double fmin) {
  int best = -1;
  for (int k = 0; k < md->nmode; k++)
    if (md->freq[k] >= fmin && (best < 0 || md->zeta[k] < md->zeta[best])) best = k;
  return best;
}
