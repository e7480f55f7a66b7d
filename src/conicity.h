/* EN 15302 equivalent conicity: a tabulated rolling-radius-difference function Δr(y) and the
   equivalent conicity tan(γe) at a wheelset amplitude ŷ by integration of the non-linear kinematic
   wheelset equation (EN 15302 Annex B method; the wavelength compared with Klingel's formula). */
#ifndef FERRO_CONICITY_H
#define FERRO_CONICITY_H

#include <stddef.h>

#include "contact_geometry.h"

/* Δr(y) = r_left - r_right against the wheelset lateral displacement y (+ left), linear between nodes. */
typedef struct {
  int n;          /* nodes */
  double *y;      /* lateral displacements, increasing [m] (n) */
  double *dr;     /* rolling radius difference [m] (n) */
  double *S;      /* running integral of dr from y[0] [m^2] (n) */
} feDeltaR;

/* From a table (copied). FE_OK, or FE_ERROR with a message. */
int fe_deltarInit(feDeltaR *d, const double *y, const double *dr, int n, char *err, size_t errlen);
/* From the rigid solution of a wheelset on its track (its whole lateral grid). */
int fe_deltarFromWheelrail(feDeltaR *d, const feWheelRail *g, char *err, size_t errlen);
void fe_deltarFree(feDeltaR *d);

/* Equivalent conicity at amplitude amp [m] (half the peak-to-peak lateral motion of the limit cycle).
   Writes tan(γe) (0 when Δr is flat over the whole cycle). FE_OK, or FE_ERROR if the cycle leaves the
   table (its centre m, where S(m + amp) = S(m - amp), would put an end beyond the first or last node).
   Wavelength of the motion: λ = 2π sqrt(e0 r0 / tanγe) for half contact distance e0. */
int fe_conicityEn15302(const feDeltaR *d, double amp, double *tan_ge);
/* The table's reach: the largest amplitude [m] whose cycle fits the table (0 if none does). An offset
   Δr (unequal wheel radii) moves the cycle off y = 0, so the reach is less than half the table's width. */
double fe_conicityReach(const feDeltaR *d);

#endif
