/* fe_checkLoadPath (see loadpath.h). Bodies joined by static stiffness form groups; a group with
   no stiffness to the track has no load path. In the others the static stiffness matrix K of the
   group is decomposed (LAPACK dsyev): the weight's part in the null space of K is the motion that
   gravity drives freely, and K's pseudo-inverse gives the static deflection, which must stay within
   the divergence bounds. Runs once before an equilibration, never in the time loop. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "conn.h"
#include "error.h"
#include "loadpath.h"
#include "step.h"

void dsyev_(const char *jobz, const char *uplo, const int *n, double *a, const int *lda, double *w,
            double *work, const int *lwork, int *info);

#define NULL_TOL 1e-10      // eigenvalues below this fraction of the largest are null
#define FREE_TOL 1e-6       // a free part of the weight above this fraction is a missing path
#define LIST_TOL 1e-2       // DOFs moving more than this fraction of the largest are listed
#define LIST_MAX 5          // at most this many DOFs listed

typedef struct {            // one group of bodies joined by stiffness
  int n;                    // bodies in it
  int *body;                // their indices (n)
  int *local;               // body -> position in the group; -1 not yet grouped, -2 done (nbody)
} Group;

static int find(int *root, int i) {
  while (root[i] != i) i = root[i] = root[root[i]];
  return i;
}

/* static stiffness of connection c (type's k at its arms), 0 if it has none */
static int conn_stiffness(const feModel *m, int c, double k6[6]) {
  const feConnType *t = &fe_conn_types[m->conn_type[c]];
  if (!t->in_equilibrium || !t->stiffness) return 0;
  t->stiffness(m->conn_par + FE_NPAR * c, k6);
  for (int i = 0; i < 6; i++) if (k6[i] > 0) return 1;
  return 0;
}

static int grounded_dof(const double *kground, const feModel *m, int body) {
  if (!kground) return 0;
  for (int j = 0; j < FE_NDOF; j++) if (kground[m->body_dofadr[body] + j] > 0) return 1;
  return 0;
}

/* J: the point's displacement (3) and rotation (3) from a body's six DOFs at arm r, pitch weighted
   as in the step (relative_motion) */
static void end_jacobian(const double r[3], double pitch, double J[6][6]) {
  memset(J, 0, 36 * sizeof(double));
  for (int i = 0; i < 6; i++) J[i][i] = 1;
  J[0][4] = pitch * r[2]; J[0][5] = -r[1];
  J[1][5] = r[0];         J[1][3] = -r[2];
  J[2][3] = r[1];         J[2][4] = -pitch * r[0];
  J[4][4] = pitch;
}

/* K[rows of p][cols of q] += sign Jp^T diag(k) Jq (K column-major, leading dimension n) */
static void add_block(double *K, int n, int p, int q, const double Jp[6][6], const double Jq[6][6],
                      const double k[6], double sign) {
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 6; j++) {
      double s = 0;
      for (int e = 0; e < 6; e++) s += Jp[e][i] * k[e] * Jq[e][j];
      K[(size_t)(q + j) * n + p + i] += sign * s;
    }
}

static void assemble(const feModel *m, const Group *g, const double *kground, double *K, double *f) {
  int n = 6 * g->n;
  for (int c = 0; c < m->nconn; c++) {
    double k6[6], Ja[6][6], Jb[6][6];
    int a = m->conn_body[2 * c], b = m->conn_body[2 * c + 1];
    if (g->local[b] < 0 || !conn_stiffness(m, c, k6)) continue;
    int pb = 6 * g->local[b];
    end_jacobian(m->conn_rb + 3 * c, m->conn_pitch[2 * c + 1], Jb);
    add_block(K, n, pb, pb, Jb, Jb, k6, 1);
    if (!a) continue;
    int pa = 6 * g->local[a];
    end_jacobian(m->conn_ra + 3 * c, m->conn_pitch[2 * c], Ja);
    add_block(K, n, pa, pa, Ja, Ja, k6, 1);
    add_block(K, n, pa, pb, Ja, Jb, k6, -1);
    add_block(K, n, pb, pa, Jb, Ja, k6, -1);
  }
  for (int i = 0; i < g->n; i++) {
    int body = g->body[i];
    for (int j = 0; j < FE_NDOF; j++) {
      if (kground) K[(size_t)(6 * i + j) * n + 6 * i + j] += kground[m->body_dofadr[body] + j];
      f[6 * i + j] = j == 2 ? -m->body_mass[body] * m->opt.gravity : 0;
    }
  }
}

/* "1.1 z, 1.1.1 chi" for the DOFs of d above LIST_TOL of its largest, and the body named: the one
   nearest the track (highest level) among them, then the largest motion */
static int free_motion(const feModel *m, const Group *g, const double *d, char *list, size_t len,
                       char *dofs, size_t dlen) {
  int n = 6 * g->n, listed = 0, primary = -1;
  double dmax = 0, best = 0;
  for (int j = 0; j < n; j++) dmax = fmax(dmax, fabs(d[j]));
  list[0] = dofs[0] = 0;
  for (int j = 0; j < n; j++) {
    if (fabs(d[j]) <= LIST_TOL * dmax) continue;
    int body = g->body[j / 6];
    if (listed < LIST_MAX) {
      size_t at = strlen(list);
      snprintf(list + at, len - at, "%s%s %s", listed ? ", " : "", fe_bodyName(m, body), fe_dof_names[j % 6]);
    } else if (listed == LIST_MAX) {
      size_t at = strlen(list);
      snprintf(list + at, len - at, ", ...");
    }
    listed++;
    double rank = m->body_level[body] * 10 + fabs(d[j]) / dmax;
    if (rank > best) { best = rank; primary = body; }
  }
  for (int j = 0; j < n; j++) {
    if (g->body[j / 6] != primary || fabs(d[j]) <= LIST_TOL * dmax) continue;
    size_t at = strlen(dofs);
    snprintf(dofs + at, dlen - at, "%s%s", at ? ", " : "", fe_dof_names[j % 6]);
  }
  return primary;
}

/* the body whose weight does the most work along the free motion d */
static int loaded_body(const Group *g, const double *f, const double *d) {
  int body = g->body[0];
  double best = -1;
  for (int i = 0; i < g->n; i++) {
    double w = f[6 * i + 2] * d[6 * i + 2];
    if (w > best) { best = w; body = g->body[i]; }
  }
  return body;
}

static int report_free(const feModel *m, const Group *g, const double *f, const double *d,
                       char *err, size_t errlen) {
  char list[128], dofs[48];
  int body = free_motion(m, g, d, list, sizeof(list), dofs, sizeof(dofs));
  int loaded = loaded_body(g, f, d);
  if (loaded == body)
    return fe_fail(FE_ERROR, err, errlen, "body %s has no stiffness that carries its weight in %s "
                   "(gravity moves %s freely)", fe_bodyName(m, body), dofs, list);
  return fe_fail(FE_ERROR, err, errlen, "body %s has no stiffness in %s that carries the weight of %s "
                 "(gravity moves %s freely)", fe_bodyName(m, body), dofs, fe_bodyName(m, loaded), list);
}

/* static deflection q beyond the divergence bounds (a wheelset's spin is not bounded) */
static int report_soft(const feModel *m, const Group *g, const double *q, char *err, size_t errlen) {
  int worst = -1;
  double ratio = 1;
  for (int j = 0; j < 6 * g->n; j++) {
    int body = g->body[j / 6], dof = j % 6;
    if (dof == 4 && m->body_level[body] == FE_WHEELSET) continue;
    double r = fabs(q[j]) / (dof < 3 ? m->opt.max_disp : m->opt.max_angle);
    if (r > ratio) { ratio = r; worst = j; }
  }
  if (worst < 0) return FE_OK;
  int body = g->body[worst / 6], dof = worst % 6;
  return fe_fail(FE_ERROR, err, errlen, "body %s would move %.3g %s in %s under gravity: the stiffness "
                 "that carries it is too small (the bound is %g %s)", fe_bodyName(m, body), q[worst],
                 dof < 3 ? "m" : "rad", fe_dof_names[dof], dof < 3 ? m->opt.max_disp : m->opt.max_angle,
                 dof < 3 ? "m" : "rad");
}

/* eigen-decomposition of the group's K: free part of the weight, then the static deflection */
static int check_group(const feModel *m, const Group *g, const double *kground, char *err, size_t errlen) {
  int n = 6 * g->n, info = 0, lwork = -1;
  double query, *K = calloc((size_t)n * n + 4 * (size_t)n, sizeof(double));
  if (!K) return fe_fail(FE_ERROR, err, errlen, "out of memory");
  double *w = K + (size_t)n * n, *f = w + n, *free_part = f + n, *q = free_part + n;
  assemble(m, g, kground, K, f);
  dsyev_("V", "U", &n, K, &n, w, &query, &lwork, &info);
  lwork = (int)query;
  double *work = info ? NULL : malloc(sizeof(double) * (size_t)lwork);
  int status = FE_OK;
  if (work) dsyev_("V", "U", &n, K, &n, w, work, &lwork, &info);
  if (!work || info)
    status = fe_fail(FE_ERROR, err, errlen, "load path check: the eigenvalues failed (info %d)", info);
  free(work);
  double tol = NULL_TOL * w[n - 1], fnorm = 0, free_norm = 0;
  for (int e = 0; e < n && status == FE_OK; e++) {
    const double *v = K + (size_t)e * n;
    double p = 0;
    for (int j = 0; j < n; j++) p += v[j] * f[j];
    for (int j = 0; j < n; j++) {
      if (w[e] <= tol) free_part[j] += p * v[j];
      else q[j] += p / w[e] * v[j];
    }
  }
  for (int j = 0; j < n; j++) {
    fnorm += f[j] * f[j];
    free_norm += free_part[j] * free_part[j];
  }
  if (status == FE_OK && free_norm > FREE_TOL * FREE_TOL * fnorm)
    status = report_free(m, g, f, free_part, err, errlen);
  if (status == FE_OK) status = report_soft(m, g, q, err, errlen);
  free(K);
  return status;
}

/* the bodies of the group of root r, nearest the track first */
static void collect(const feModel *m, int *root, int r, Group *g) {
  g->n = 0;
  for (int level = FE_WHEELSET; level >= FE_CARBODY; level--)
    for (int i = 1; i < m->nbody; i++)
      if (find(root, i) == r && m->body_level[i] == level) {
        g->local[i] = g->n;
        g->body[g->n++] = i;
      }
}

static int report_unsupported(const feModel *m, const Group *g, const double *kground, char *err,
                              size_t errlen) {
  char others[96] = "";
  for (int i = 1; i < g->n && i <= 3; i++) {
    size_t at = strlen(others);
    snprintf(others + at, sizeof(others) - at, "%s%s", i > 1 ? ", " : " (nor to ",
             i < 3 ? fe_bodyName(m, g->body[i]) : "...");
  }
  if (g->n > 1) strncat(others, ")", sizeof(others) - strlen(others) - 1);
  int ws = m->body_level[g->body[0]] == FE_WHEELSET, contact = 0;
  for (int j = 0; kground && j < m->ndof; j++) contact |= kground[j] > 0;
  return fe_fail(FE_ERROR, err, errlen, "body %s has no load path to the track: no stiffness joins it "
                 "to the track, to a wheelset on its rails or to a body resting on them%s%s",
                 fe_bodyName(m, g->body[0]), others,
                 ws && !contact ? "; a wheelset stands on its rails only with a wheel-rail contact" : "");
}

int fe_checkLoadPath(const feModel *m, const double *kground, char *err, size_t errlen) {
  if (!(m->opt.gravity > 0)) return FE_OK;
  int nb = m->nbody, status = FE_OK;
  int *root = malloc(sizeof(int) * 4 * (size_t)nb);
  if (!root) return fe_fail(FE_ERROR, err, errlen, "out of memory");
  int *ground = root + nb;
  Group g = { 0, root + 2 * nb, root + 3 * nb };
  for (int i = 0; i < nb; i++) { root[i] = i; ground[i] = 0; g.local[i] = -1; }
  for (int c = 0; c < m->nconn; c++) {
    double k6[6];
    int a = m->conn_body[2 * c], b = m->conn_body[2 * c + 1];
    if (a && conn_stiffness(m, c, k6)) root[find(root, a)] = find(root, b);
  }
  for (int c = 0; c < m->nconn; c++) {
    double k6[6];
    if (!m->conn_body[2 * c] && conn_stiffness(m, c, k6)) ground[find(root, m->conn_body[2 * c + 1])] = 1;
  }
  for (int i = 1; i < nb; i++) if (grounded_dof(kground, m, i)) ground[find(root, i)] = 1;
  for (int i = 1; i < nb && status == FE_OK; i++) {
    if (g.local[i] != -1) continue;                  // in a group already checked
    int r = find(root, i);
    collect(m, root, r, &g);
    status = ground[r] ? check_group(m, &g, kground, err, errlen)
                       : report_unsupported(m, &g, kground, err, errlen);
    for (int k = 0; k < g.n; k++) g.local[g.body[k]] = -2;
  }
  free(root);
  return status;
}
