/* Tests of the dense solver (dense.c) against systems with known solutions: one that needs a row
   exchange, a 12 x 12 Hilbert-like system built from a chosen x, a diagonal one, and the refusals
   (singular matrix, n out of range). */
#include <math.h>
#include <string.h>

#include "dense.h"
#include "model.h"
#include "t.h"

/* 2 x 0 + ... : a zero first pivot, so the first row must be exchanged; solution (1, 2, 3) */
static void test_pivoting(void) {
  double A[3 * 4] = { 0, 2, 1, 7,
                      1, 1, 1, 6,
                      2, 1, 3, 13 };
  double x[3];
  CHECK(fe_denseSolve(3, A, x) == FE_OK);
  NEAR(x[0], 1, 1e-14);
  NEAR(x[1], 2, 1e-14);
  NEAR(x[2], 3, 1e-14);
}

/* A = 1 / (i + j + 1) + 12 I (well conditioned, full), b = A x for x_i = (-1)^i (i + 1) / 7 */
static void test_twelve(void) {
  enum { n = 12 };
  double A[n * (n + 1)], A0[n][n], xt[n], x[n];
  for (int i = 0; i < n; i++) xt[i] = (i % 2 ? -1 : 1) * (i + 1) / 7.0;
  for (int i = 0; i < n; i++) {
    double b = 0;
    for (int j = 0; j < n; j++) {
      A0[i][j] = 1.0 / (i + j + 1) + (i == j ? 12 : 0);
      A[(n + 1) * i + j] = A0[i][j];
      b += A0[i][j] * xt[j];
    }
    A[(n + 1) * i + n] = b;
  }
  CHECK(fe_denseSolve(n, A, x) == FE_OK);
  double worst = 0;
  for (int i = 0; i < n; i++) worst = fmax(worst, fabs(x[i] - xt[i]));
  NEAR(worst, 0, 1e-13);
}

/* the 6 x 6 shape of a wheelset's update (M + h C) dv = h f with M, C diagonal: dv = h f / (m + h c) */
static void test_diagonal(void) {
  double A[6 * 7], x[6], m[6] = { 1800, 1800, 1800, 1000, 200, 1000 }, h = 1e-3;
  memset(A, 0, sizeof(A));
  for (int i = 0; i < 6; i++) {
    A[7 * i + i] = m[i] + h * 3e6;
    A[7 * i + 6] = h * 1e4 * (i + 1);
  }
  CHECK(fe_denseSolve(6, A, x) == FE_OK);
  for (int i = 0; i < 6; i++) NEAR_REL(x[i], h * 1e4 * (i + 1) / (m[i] + h * 3e6), 1e-15);
}

/* a singular matrix and sizes out of range are refused, x left as it was */
static void test_refusals(void) {
  double A[2 * 3] = { 1, 2, 3,
                      2, 4, 6 }, x[2] = { 5, 5 };
  CHECK(fe_denseSolve(2, A, x) == FE_ERROR);
  CHECK(x[0] == 5 && x[1] == 5);
  double B[1 * 2] = { 1, 1 };
  CHECK(fe_denseSolve(0, B, x) == FE_ERROR);
  CHECK(fe_denseSolve(FE_DENSE_MAX + 1, B, x) == FE_ERROR);
  double N[1 * 2] = { NAN, 1 };
  CHECK(fe_denseSolve(1, N, x) == FE_ERROR);
}

int main(void) {
  T_RUN(test_pivoting);
  T_RUN(test_twelve);
  T_RUN(test_diagonal);
  T_RUN(test_refusals);
  return t_done();
}
