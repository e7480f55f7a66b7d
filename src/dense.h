/* A small dense linear solver for the engine's implicit updates (a wheelset's 6 DOFs, or 12 with its
   two rail masses): Gauss elimination with partial pivoting on an augmented matrix, no allocation. */
#ifndef FERRO_DENSE_H
#define FERRO_DENSE_H

#define FE_DENSE_MAX 12   // largest system solved

// solves A x = b for n <= FE_DENSE_MAX unknowns: A is n rows of n + 1 doubles, row-major, the last
// column b; A is overwritten. FE_OK, or FE_ERROR (x untouched) when n is out of range or a pivot
// is zero or not finite (singular or non-finite system)
int fe_denseSolve(int n, double *A, double *x);

#endif
