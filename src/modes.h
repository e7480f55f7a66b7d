/* Modal analysis (VOCO paper §4.3: Chollet, Ayasse et al., "The VOCO multibody software in the
   context of real time simulation"): the eigenvalues and eigenvectors of the linearised state-space
   matrix (linearise.h) by LAPACK dgeev, one mode per complex pair, each with its frequency, damping
   ratio and the share of each DOF in its kinetic energy. */
#ifndef FERRO_MODES_H
#define FERRO_MODES_H

#include "linearise.h"
#include "model.h"

typedef struct {
  int nstate;             // size of the linear system (fe_linearSize)
  int nmode;              // modes: one per complex pair, one per real eigenvalue
  int ndof;               // DOFs of the model (shares and shapes per DOF)
  double residual;        // largest |qacc| at the operating point [m/s2 or rad/s2]
  double *re, *im;        // eigenvalue sigma + i omega, omega >= 0 [1/s] (nmode)
  double *freq;           // omega / 2 pi [Hz] (nmode)
  double *zeta;           // damping ratio -sigma / |lambda| (0 for a zero eigenvalue) (nmode)
  double *share;          // share of each DOF in the mode's kinetic energy, sums to 1 (nmode x ndof;
                          //   all 0 for a mode of internal states alone)
  double *shape_re, *shape_im;  // the positions' part of the eigenvector, scaled so that its
                                //   largest-share DOF is 1 (nmode x ndof)
  double *A;              // the state-space matrix (nstate x nstate, column-major)
} feModes;

// linearises d's state (fe_linearise) and solves the eigenproblem; modes sorted by frequency, then
// by decay rate. fe_freeModes releases the arrays (also after a failure). FE_ERROR with err.
int fe_modes(const feModel *m, feData *d, const feLinOption *o, feModes *out, char *err, size_t errlen);

// eigenvalues and right eigenvectors of A (n x n column-major, overwritten): the modes' fields
// (share and shape need ndof and dof_mass; ndof = 0: eigenvalues only)
int fe_modesOf(double *A, int n, int ndof, const double *dof_mass, feModes *out, char *err, size_t errlen);

// the same with the eigenvalues alone (about half the cost), and the shares and shape of the
// least-damped mode of frequency >= fmin (its index in *least, -1 none) from its eigenvector by
// inverse iteration; the other modes' shares are 0
int fe_modesLeast(const feModel *m, feData *d, const feLinOption *o, double fmin, feModes *out, int *least,
                  char *err, size_t errlen);

// the least-damped mode of frequency >= fmin [Hz] (smallest zeta), -1 when there is none
int fe_leastDamped(const feModes *md, double fmin);

void fe_freeModes(feModes *md);

#endif
