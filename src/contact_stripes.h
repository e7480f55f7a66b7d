/* The semi-Hertzian wheel-rail contact (after STRIPES, Ayasse & Chollet 2005, and ANALYN, Sichani,
   Enblom & Berg 2014): longitudinal strips across the interpenetration of the real profiles, each with
   its own penetration and longitudinal curvature, a Hertz-exact reduction of the penetration, the
   patches they form, and the tangential problem on the strips (FASTSIM, or one saturation per strip). */
#ifndef FERRO_CONTACT_STRIPES_H
#define FERRO_CONTACT_STRIPES_H

#include "contact_geometry.h"
#include "contact_hertz.h"
#include "creep_law.h"

#define FE_STRIPS_MAX 96      // strips of one wheel (fixed arrays)
#define FE_STRIPS_NPATCH 8    // patches of one wheel
#define FE_STRIPS_NLOBE 16    // local maxima of the interpenetration of one wheel

typedef struct {              // the strips of one wheel, across the rail profile (inputs)
  int n;
  double y[FE_STRIPS_MAX];    // lateral coordinate of the strip's centre along the surface [m]
  double w[FE_STRIPS_MAX];    // its width along the surface [m]
  double pen[FE_STRIPS_MAX];  // rigid interpenetration normal to the surface [m] (> 0: overlap)
  double A[FE_STRIPS_MAX];    // longitudinal combined curvature (k_wheel,x + k_rail,x) / 2 [1/m]
  double u[FE_STRIPS_MAX];    // position on the rail profile [m]
  double s[FE_STRIPS_MAX];    // position on the wheel profile [m]
  double delta[FE_STRIPS_MAX];// contact angle [rad]
  double r[FE_STRIPS_MAX];    // rolling radius [m]
  int brk[FE_STRIPS_MAX];     // 1: strip j and j - 1 are not neighbours (separate windows)
  int nz;                     // the zones they were laid from (fe_stripsLay; 0: none), for the
  double zA[FE_STRIPS_NLOBE]; // serial spring's start: the curvatures of their Hertz laws at their
  double zB[FE_STRIPS_NLOBE]; // probed widths, their penetrations on the profiles [m] and their
  double zP[FE_STRIPS_NLOBE]; // shares of the tables' blend
  double zW[FE_STRIPS_NLOBE];
} feStrips;

typedef struct {              // one patch: a run of strips in contact
  int j0, j1;                 // its strips j0 .. j1 - 1
  double N;                   // normal force [N]
  double area;                // area [m2]
  double pmax;                // peak pressure [Pa]
  double a, b;                // largest half-length, half of the lateral extent [m]
  double yc;                  // force centre along the surface [m]
  double u_rail, s_wheel;     // force-weighted positions on the rail and wheel profiles [m]
  double delta, r;            // force-weighted contact angle [rad] and rolling radius [m]
  double eps;                 // reduction factor of its main lobe [-]
  double kn;                  // normal stiffness dN/d(penetration) [N/m]
  double ae, be;              // equivalent ellipse: the Hertz one with the same second moments of
                              // the load in x and y, a^2/5 and b^2/5 [m] (the patch's own for Hertz)
} feStripPatch;

typedef struct {              // the normal solution on the strips
  double d[FE_STRIPS_MAX];    // penetration of the strip after the reduction [m] (<= 0: outside)
  double a[FE_STRIPS_MAX];    // half-length in the rolling direction [m] (0: outside)
  double p[FE_STRIPS_MAX];    // peak pressure of the strip (semi-elliptic in x) [Pa]
  int patch[FE_STRIPS_MAX];   // patch of the strip, -1 outside
  unsigned char lk[FE_STRIPS_MAX + 1];   // 1: strips j - 1 and j are neighbours (0 < j < n, same window)
  double sigma;               // plastic limit of the pressure [Pa] (0: elastic)
  int npatch;
  feStripPatch patch_[FE_STRIPS_NPATCH];
} feStripsNormal;

/* how far past a saddle at pen S the width of a lobe reaches at the level T, towards a neighbour
   whose peak (or the lobe's own, the lower) is P: 0 while the saddle is below the level, 1 once it
   is halfway from the level to the peak, so that the width grows continuously as the level sinks
   past the saddle (the strips' lobes, and the zones of the multi-Hertzian contact from strips) */
static inline double fe_stripsThrough(double S, double T, double P) {
  double w = (S - T) / (0.5 * (P - T));
  return P > T && w > 0 ? (w < 1 ? w : 1) : 0;
}

/* Hertz's share of the approach taken by the lateral semi-axis, eps = B b^2 / delta (A a^2 + B b^2
   = delta exactly): 1/2 for a circle, about 0.55 for a wheel tread, -> 1 as B/A -> 0 */
double fe_stripsEps(const feHertzTable *t, double A, double B);

/* the normal problem on the strips with every penetration lowered by `shift` [m]; Estar [Pa];
   sigma_max > 0: plastic limit of the pressure [Pa] (0: elastic). Returns the number of patches. */
int fe_stripsSolve(const feStrips *s, double shift, const feHertzTable *t, double Estar, double sigma_max,
                   feStripsNormal *out);

/* the same with a lowering per strip shift[j] [m] */
int fe_stripsSolveShift(const feStrips *s, const double *shift, const feHertzTable *t, double Estar,
                        double sigma_max, feStripsNormal *out);

/* lays the strips of wheel `side` at the pose (dy, dphi, dz) of fe_wheelrailZones: a window around
   each zone of `all` (fe_wheelrailZonesAll) in overlap, 1.5 times its rigid half-width sqrt(pen/B)
   either side, widened while its edges still overlap; overlapping windows merged; strips of width
   sqrt(eps) sqrt(pen/B) / 10 (about twenty across a patch). Gaps from fe_wheelrailGaps, made normal
   with the rail's slope. Returns the number of strips (0: no overlap). No allocation. */
int fe_stripsLay(const feWheelRail *g, int side, double dy, double dphi, double dz, const feZone *all, int nall,
                 const feHertzTable *t, feStrips *s);

/* the normal problem with a serial stiffness ks [N/m] in series with the wheel's strips (every
   penetration lowered by x, ks x = the normal force) */
int fe_stripsSolveSeries(const feStrips *s, double ks, const feHertzTable *t, double Estar, double sigma_max,
                         feStripsNormal *out);

/* the tangential problem of patch k: creepages at its force centre (xi, eta, phi [1/m]) in `in`
   (in->a, in->b: its equivalent ellipse, for the flexibilities; in->mu, G, nu, flex, nx, rev, coef
   used; rolling backwards, rev > 0, blended as fe_creep does), FASTSIM along each strip (fast = 0) or one
   saturation per strip with spin (fast = 1); forces on the wheel, slip fraction, per strip adhesion
   share in adh (may be NULL) */
/* dxi (may be NULL): the longitudinal creepage of each strip less the centre's, from the strip's own
   rolling radius (conformal patches); NULL: -phi (y - yc), a plane patch */
void fe_stripsCreep(const feStrips *s, const feStripsNormal *nrm, int k, const feCreepInput *in, int fast,
                    const double *dxi, feCreepResult *out, double *adh);

#endif
