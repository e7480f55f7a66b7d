/* fe_modes (see modes.h): fe_linearise, then LAPACK dgeev on the state-space matrix; each complex
   pair kept once (omega >= 0); the positions' part of each eigenvector weighed by the DOF masses
   gives the DOFs' shares of the mode's kinetic energy. Runs outside the time loop; allocates. */
#include <complex.h>
#ifndef CMPLX   // C11, but absent from glibc's header under clang 14 (make fuzz): finite values only here
#define CMPLX(x, y) ((double)(x) + I * (double)(y))
#endif
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "modes.h"

void dgeev_(const char *jobvl, const char *jobvr, const int *n, double *a, const int *lda, double *wr,
            double *wi, double *vl, const int *ldvl, double *vr, const int *ldvr, double *work,
            const int *lwork, int *info);
void zgesv_(const int *n, const int *nrhs, double complex *a, const int *lda, int *ipiv, double complex *b,
            const int *ldb, int *info);
void zgetrs_(const char *trans, const int *n, const int *nrhs, const double complex *a, const int *lda,
             const int *ipiv, double complex *b, const int *ldb, int *info);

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

/* eigenvalues, and with vectors the right eigenvectors, of A (overwritten) into out */
static int solve(double *A, int n, int ndof, const double *dof_mass, int vectors, feModes *out, char *err,
                 size_t errlen) {
  int info = 0, lwork = -1, one = 1;
  const char *jobvr = vectors ? "V" : "N";
  double query;
  double *wr = malloc(sizeof(double) * (size_t)n * (2 + (size_t)n)), *work = NULL;
  Order *ord = malloc(sizeof(Order) * (size_t)n);
  if (!wr || !ord) goto nomem;
  double *wi = wr + n, *vr = wi + n;
  dgeev_("N", jobvr, &n, A, &n, wr, wi, NULL, &one, vr, &n, &query, &lwork, &info);
  lwork = info ? 0 : (int)query;
  if (lwork > 0 && !(work = malloc(sizeof(double) * (size_t)lwork))) goto nomem;
  if (lwork > 0) dgeev_("N", jobvr, &n, A, &n, wr, wi, NULL, &one, vr, &n, work, &lwork, &info);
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
    if (ndof > 0 && vectors)
      mode_shape(out, k, n, dof_mass, vr + (size_t)j * n, wi[j] > 0 ? vr + (size_t)(j + 1) * n : NULL);
  }
  free(wr); free(work); free(ord);
  return FE_OK;
nomem:
  free(wr); free(work); free(ord);
  return fe_fail(FE_ERROR, err, errlen, "modes: out of memory (%d states)", n);
}

int fe_modesOf(double *A, int n, int ndof, const double *dof_mass, feModes *out, char *err, size_t errlen) {
  return solve(A, n, ndof, dof_mass, 1, out, err, errlen);
}

/* the right eigenvector of A (n x n, column-major) for the eigenvalue lambda by two steps of inverse
   iteration, (A - mu I) v_{k+1} = v_k with mu a hair off lambda; re, im: its parts (n each) */
static int inverse_iteration(const double *A, int n, double complex lambda, double *re, double *im) {
  double complex *M = malloc(sizeof(double complex) * (size_t)n * ((size_t)n + 1));
  int *piv = malloc(sizeof(int) * (size_t)n), info = 0, one = 1;
  if (!M || !piv) { free(M); free(piv); return FE_ERROR; }
  double complex *b = M + (size_t)n * n, mu = lambda * (1 + 1e-10) + 1e-12;
  for (size_t k = 0; k < (size_t)n * n; k++) M[k] = A[k];
  for (int i = 0; i < n; i++) {
    M[(size_t)i * n + i] -= mu;
    b[i] = CMPLX(1.0 / sqrt((double)n), 1e-3 * (double)(i % 7));   // any start with a part on every vector
  }
  zgesv_(&n, &one, M, &n, piv, b, &n, &info);         // M is its LU factors afterwards
  for (int it = 0; it < 2 && info == 0; it++) {
    double norm = 0;
    for (int i = 0; i < n; i++) norm += creal(b[i] * conj(b[i]));
    norm = sqrt(norm);
    if (!(norm > 0) || !isfinite(norm)) { info = -1; break; }
    for (int i = 0; i < n; i++) b[i] /= norm;
    if (it == 0) zgetrs_("N", &n, &one, M, &n, piv, b, &n, &info);   // a second solve, the same factors
  }
  for (int i = 0; i < n; i++) { re[i] = creal(b[i]); im[i] = cimag(b[i]); }
  free(M);
  free(piv);
  return info == 0 ? FE_OK : FE_ERROR;
}

int fe_modesLeast(const feModel *m, feData *d, const feLinOption *o, double fmin, feModes *out, int *least,
                  char *err, size_t errlen) {
  memset(out, 0, sizeof(*out));
  *least = -1;
  int n = fe_linearSize(m, d);
  double *A = malloc(sizeof(double) * (size_t)n * (size_t)n * 2);
  if (!A) return fe_fail(FE_ERROR, err, errlen, "modes: out of memory (%d states)", n);
  int status = fe_linearise(m, d, o, A, &out->residual, err, errlen);
  if (status == FE_OK) {
    memcpy(A + (size_t)n * n, A, sizeof(double) * (size_t)n * n);
    status = solve(A + (size_t)n * n, n, m->ndof, m->dof_mass, 0, out, err, errlen);
  }
  out->A = A;
  if (status == FE_OK && (*least = fe_leastDamped(out, fmin)) >= 0) {
    double *v = A + (size_t)n * n;                     // dgeev's copy is spent: its room holds the vector
    int k = *least;
    if (inverse_iteration(A, n, CMPLX(out->re[k], out->im[k]), v, v + n) == FE_OK)
      mode_shape(out, k, n, m->dof_mass, v, v + n);
  }
  if (status != FE_OK) fe_freeModes(out);
  return status;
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
