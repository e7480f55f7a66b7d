/* fe_denseSolve (see dense.h): forward elimination with the largest pivot of each column, then
   back substitution. */
#include <math.h>

#include "dense.h"
#include "model.h"

int fe_denseSolve(int n, double *A, double *x) {
  int w = n + 1;                          // row length of the augmented matrix
  if (n < 1 || n > FE_DENSE_MAX) return FE_ERROR;
  for (int col = 0; col < n; col++) {
    int piv = col;
    for (int i = col + 1; i < n; i++) if (fabs(A[w * i + col]) > fabs(A[w * piv + col])) piv = i;
    if (!(fabs(A[w * piv + col]) > 0) || !isfinite(A[w * piv + col])) return FE_ERROR;
    if (piv != col)
      for (int j = 0; j < w; j++) { double t = A[w * col + j]; A[w * col + j] = A[w * piv + j]; A[w * piv + j] = t; }
    for (int i = col + 1; i < n; i++) {
      double r = A[w * i + col] / A[w * col + col];
      for (int j = col; j < w; j++) A[w * i + j] -= r * A[w * col + j];
    }
  }
  for (int i = n - 1; i >= 0; i--) {
    double s = A[w * i + n];
    for (int j = i + 1; j < n; j++) s -= A[w * i + j] * x[j];
    x[i] = s / A[w * i + i];
  }
  return FE_OK;
}
