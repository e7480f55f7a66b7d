/* The multi-Hertzian contact from semi-Hertzian strip data (VOCO paper, section 5.3): per zone a main
   strip and a secondary strip at each edge of its reduced patch give the half-widths, lateral curvature
   and centre of one Hertz ellipse (doc/theory.md, "Multi-Hertzian contact from strips"). */
#ifndef FERRO_CONTACT_MHSTRIPS_H
#define FERRO_CONTACT_MHSTRIPS_H

#include "contact_geometry.h"
#include "contact_hertz.h"

#define FE_MHS_PASSES 1    // passes of secondary strips (each: one strip either side of each zone)
#define FE_MHS_HMAX 0.015  // largest half-width sampled either side of a main strip [m]
#ifndef FE_MHS_BFLOOR      // least secant lateral curvature of a side, as a fraction of the zone's own
#define FE_MHS_BFLOOR 0.05 // (k_wheel + k_rail at its main strip, the tables): a side strip as deep as
#endif                     // the main one then widens the patch to 1 / sqrt(0.05) = 4.5 of its own Hertz
                           // half-width, not to FE_MHS_HMAX

#define FE_MHS_NEAR 5e-5   // zones the tables put within this of overlap [m] get their main strip on the
                           // profiles, fading in over its first half (the tables' gaps are not the
                           // profiles' penetrations)

typedef struct {          // one patch of the multi-Hertzian contact from strips
  double N;               // normal force [N] (its weight included)
  double a, b, p0;        // semi-axes of its Hertz ellipse [m], peak pressure [Pa] (at most sigma_max)
  double A, B;            // longitudinal and secant lateral curvature of the ellipse [1/m]
  double pen;             // rigid penetration of the main strip normal to the rail [m]
  double pen_v;           // the same, vertical [m]
  double eps;             // reduction factor of the penetration [-]
  double hl, hr;          // half-widths of the reduced patch from the main strip, towards -u and +u,
                          // along the surface [m]
  double delta, r;        // force-weighted contact angle [rad] and rolling radius [m]
  double u_rail, s_wheel; // force-weighted positions on the rail and wheel profiles [m]
  double kn;              // normal stiffness of the patch with the serial spring [N/m]
  double weight;          // its share: merges into a higher neighbour, rail-change blends [-]
} feMhsPatch;

/* the patches of wheel `side` at the pose (dy, dphi, dz) of fe_wheelrailZones, from the zones `all`
   of fe_wheelrailZonesAll (nall of them) on the profiles of g; Estar [Pa], ks the serial stiffness
   [N/m], weight a factor on every normal force (1; rail-change blends). Writes at most maxp patches
   to out and returns their number. No allocation. */
int fe_mhsPatches(const feWheelRail *g, int side, double dy, double dphi, double dz, const feZone *all, int nall,
                  const feHertzTable *t, double Estar, double ks, double weight, feMhsPatch *out, int maxp);

/* the same with the pressure of each patch capped at sigma_max > 0 [Pa] (0: elastic, fe_mhsPatches to
   the bit): the patch of an approach is the same ellipse, its pressure p0 sqrt(1 - x^2/a^2 - y^2/b^2)
   capped, so that under a given load the serial spring leaves more approach and the patch grows */
int fe_mhsPatchesPlastic(const feWheelRail *g, int side, double dy, double dphi, double dz, const feZone *all,
                         int nall, const feHertzTable *t, double Estar, double ks, double sigma_max, double weight,
                         feMhsPatch *out, int maxp);

#endif
