/* EN 15302 equivalent conicity by the Annex B method: for the kinematic wheelset y'' = -Δr(y)/(2 e0 r0)
   the energy integral gives ψ² = (C - S(y))/(e0 r0), S = ∫Δr dy; the half wavelength is ∫dy/ψ between the
   turning points, and Klingel's λ = 2π sqrt(e0 r0/tanγe) turns it into tanγe = π² / I², I = ∫ dy/sqrt(C-S). */
#include "conicity.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "error.h"

#define NQUAD 4000   /* midpoint nodes in the phase variable */

#define fail(...) fe_fail(FE_ERROR, __VA_ARGS__)

int fe_deltarInit(feDeltaR *d, const double *y, const double *dr, int n, char *err, size_t errlen) {
  memset(d, 0, sizeof *d);
  if (n < 3) return fail(err, errlen, "delta_r: %d nodes, need 3", n);
  for (int i = 1; i < n; i++)
    if (!(y[i] > y[i - 1])) return fail(err, errlen, "delta_r: y not increasing at node %d", i + 1);
  d->y = malloc(sizeof(double) * 3 * (size_t)n);
  if (!d->y) return fail(err, errlen, "delta_r: out of memory");
  d->dr = d->y + n;
  d->S = d->y + 2 * n;
  d->n = n;
  memcpy(d->y, y, sizeof(double) * (size_t)n);
  memcpy(d->dr, dr, sizeof(double) * (size_t)n);
  d->S[0] = 0;
  for (int i = 1; i < n; i++) d->S[i] = d->S[i - 1] + 0.5 * (dr[i] + dr[i - 1]) * (y[i] - y[i - 1]);
  return 0;
}

int fe_deltarFromWheelrail(feDeltaR *d, const feWheelRail *g, char *err, size_t errlen) {
  double *y = malloc(sizeof(double) * 2 * (size_t)g->ndy);
  if (!y) return fail(err, errlen, "delta_r: out of memory");
  for (int i = 0; i < g->ndy; i++) { y[i] = g->rig[i].y; y[g->ndy + i] = g->rig[i].dr; }
  int rc = fe_deltarInit(d, y, y + g->ndy, g->ndy, err, errlen);
  free(y);
  return rc;
}

void fe_deltarFree(feDeltaR *d) {
  free(d->y);
  memset(d, 0, sizeof *d);
}

static int node(const feDeltaR *d, double y) {
  int lo = 0, hi = d->n - 1;
  while (hi - lo > 1) {
    int m = (lo + hi) >> 1;
    if (d->y[m] <= y) lo = m; else hi = m;
  }
  return lo;
}

/* S(y): exact integral of the piecewise linear Δr */
static double integral(const feDeltaR *d, double y) {
  int i = node(d, y);
  double h = y - d->y[i], slope = (d->dr[i + 1] - d->dr[i]) / (d->y[i + 1] - d->y[i]);
  return d->S[i] + d->dr[i] * h + 0.5 * slope * h * h;
}

/* F(m) = S(m + a) - S(m - a): zero at the centre of the cycle of amplitude a */
static double imbalance(const feDeltaR *d, double m, double a) { return integral(d, m + a) - integral(d, m - a); }

/* the centre m of the cycle [m - a, m + a] inside the table, with F(m) = 0, by bisection; -1 if F does
   not change sign over the centres the table allows (the cycle leaves the table) */
static int cycle_centre(const feDeltaR *d, double a, double *m) {
  double lo = d->y[0] + a, hi = d->y[d->n - 1] - a;
  if (!(lo <= hi) || imbalance(d, lo, a) > 0 || imbalance(d, hi, a) < 0) return -1;
  for (int it = 0; it < 100; it++) {
    double c = 0.5 * (lo + hi);
    if (imbalance(d, c, a) > 0) hi = c; else lo = c;
  }
  *m = 0.5 * (lo + hi);
  return 0;
}

double fe_conicityReach(const feDeltaR *d) {
  double m, lo = 0, hi = 0.5 * (d->y[d->n - 1] - d->y[0]);
  if (cycle_centre(d, hi, &m) == 0) return hi;
  for (int it = 0; it < 60; it++) {
    double a = 0.5 * (lo + hi);
    if (a > 0 && cycle_centre(d, a, &m) == 0) lo = a; else hi = a;
  }
  return lo;
}

int fe_conicityEn15302(const feDeltaR *d, double amp, double *tan_ge) {
  double m;
  if (!(amp > 0) || cycle_centre(d, amp, &m)) return FE_ERROR;
  double C = 0.5 * (integral(d, m + amp) + integral(d, m - amp)), I = 0, h = M_PI / NQUAD;
  for (int k = 0; k < NQUAD; k++) {  /* y = m + amp sin t, dy = amp cos t dt */
    double t = -M_PI / 2 + (k + 0.5) * h, q = C - integral(d, m + amp * sin(t));
    if (!(q > 1e-18 * amp * amp)) { *tan_ge = 0; return 0; }  /* Δr flat: no restoring, infinite wavelength */
    I += amp * cos(t) / sqrt(q) * h;
  }
  *tan_ge = M_PI * M_PI / (I * I);
  return 0;
}
