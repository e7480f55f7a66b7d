/* Wheel-rail contact geometry of a wheelset on its track: the rigid-contact solution over a grid of
   lateral displacements, per-wheel tables of the gap function's local minima (contact zones) for the
   elastic contact models, their allocation-free lookup, and the gap across lateral strips. */
#ifndef FERRO_CONTACT_GEOMETRY_H
#define FERRO_CONTACT_GEOMETRY_H

#include <stddef.h>

#include "profile.h"

#define FE_GEO_DY_MAX 1.0       /* largest lateral reach dy_max of the tables [m] */
#define FE_GEO_STEPS_MAX 10000  /* most steps ddy in dy_max (tables of 2 x 10 000 + 1 nodes at most) */
#define FE_MAXZONE 4    /* contact zones kept per wheel and table node */
#define FE_MAXCONTACT 8 /* zones in contact per wheel (the deepest) */
#define FE_MAXBLEND 16  /* zones of a blended lookup (zones of neighbouring nodes that do not match are
                           both kept, each faded by its weight) */

enum { FE_LEFT = 0, FE_RIGHT = 1 };

/* One contact zone: a local minimum of the vertical gap between wheel and rail.
   Lateral positions are in the profiles' own frames (+ towards the field side), for both sides. */
typedef struct {
  double pen;      /* vertical indentation [m]: -(gap + dz), > 0 in contact (rigid solution: -gap) */
  double gap;      /* vertical gap at the minimum with the wheel at dz = 0 [m] */
  double u_rail;   /* contact position on the rail profile [m] */
  double s_wheel;  /* contact position on the wheel profile [m] */
  double delta;    /* contact angle against the rail-profile frame [rad], + when the normal on the wheel
                      tilts towards the track centre (tread ~ +0.03, flange ~ +1.2) */
  double r;        /* rolling radius, r0 - z_wheel(s_wheel) [m] */
  double k_wheel;  /* transverse curvature of the wheel profile at the contact, + convex [1/m] */
  double k_rail;   /* transverse curvature of the rail profile at the contact, + convex [1/m] */
  double depth;    /* depth of the minimum below the lower of its two neighbouring maxima of the gap,
                      the saddle through which it merges with a neighbouring zone [m] (0: none) */
  double share;    /* its share of an indentation beyond that saddle, depth / (depth + the
                      neighbour's depth below the same saddle) [-] (1: no neighbour) */
  double depth2;   /* depth below the higher saddle, on the other side [m] (depth: none) */
  double share2;   /* the share of the merged region (this zone and its first neighbour) beyond
                      the higher saddle, against the zone on the other side [-] (1: none) */
  double weight;   /* share of the zone in a blend of table nodes or rail profiles [-]: 1 for a zone
                      found on all of them, fading to 0 towards those it is missing from */
} feZone;

/* The indentation that loads a zone, continuous through every birth, death, split and merge of
   zones: the geometric indentation pen while it stays below the lower saddle (pen <= depth); above
   it the zone and its neighbour form one interpenetration region and the zone takes its share of
   the excess; above the higher saddle that region shares again with the zone beyond. A zone born at
   a saddle (depth 0, share 0) starts from zero load, and a neighbour dying into it (share -> 1) hands
   its part back gradually. Times the zone's weight in a blend. */
double fe_zoneIndentation(const feZone *z);

/* What a wheelset on its track is made of. Zeros mean the defaults given. */
typedef struct {
  const feProfile *wheel[2];  /* FE_LEFT, FE_RIGHT wheel profiles (own frames; the right one is used mirrored) */
  const feProfile *rail[2];   /* rail profiles, inclination included (own frames, mirrored on the right) */
  double gauge;               /* track gauge, 14 mm below the top of rail [m] (0: 1.435) */
  double flange_back;         /* distance between the flange back faces [m] (0: 1.360) */
  double r0[2];               /* nominal rolling radii [m] (0: the wheel profile's r0, else 0.46) */
  double dy_max;              /* tables cover lateral displacements within +-dy_max [m] (0: 0.012) */
  double ddy;                 /* lateral step of the tables [m] (0: 1e-4) */
  double dphi_max;            /* zone tables cover relative roll within +-dphi_max [rad] (0: 0.02) */
  int nphi;                   /* roll nodes of the zone tables, odd (0: 21) */
  double zone_tol;            /* zone tables keep minima with gap <= lowest + zone_tol [m] (0: 1e-3) */
  double rigid_tol;           /* rigid solution lists zones with gap <= rigid_tol [m] (0: 5e-5) */
  int rigid_only;             /* 1: build only the rigid solution (no zone tables) */
  int no_roll;                /* 1: rigid solution with the wheelset roll held at 0, each wheel lowered
                                 onto its rail on its own (the usual convention of Δr tables, EN 15302) */
  double r_band;              /* > 0: the rigid solution's rolling radii (feRigid.r, dr) are the mean of
                                 r0 - z_wheel over the wheel points whose gap lies within r_band of the
                                 contact, weighted by (r_band - gap excess) [m]; set it to the height
                                 resolution of tabulated profiles (1e-6 for tables to 0.001 mm), where
                                 conformal contact makes the single rigid point hop between ripples.
                                 0: the rolling radius at the main zone */
} feWheelRailSpec;

/* Rigid-contact state of the wheelset at lateral displacement y (both wheels touching). */
typedef struct {
  double y;                   /* wheelset lateral displacement [m] (+ left) */
  double z;                   /* wheelset vertical displacement [m] (+ up; 0: axle at the mean nominal radius) */
  double phi;                 /* wheelset roll [rad] (+ raises the left wheel) */
  double r[2];                /* rolling radii [m]: the main zone's, or the band mean (spec r_band) */
  double dr;                  /* r[FE_LEFT] - r[FE_RIGHT] [m] */
  double ddelta;              /* delta_left - delta_right of the main zones [rad] */
  int nzone[2];               /* zones per wheel, the main one (lowest gap) first */
  feZone zone[2][FE_MAXZONE];
} feRigid;

typedef struct {
  feWheelRailSpec spec;       /* the inputs, defaults filled in */
  double r0[2];               /* nominal rolling radii [m] */
  double y_rail[2];           /* distance of each rail-profile origin from the track centre [m] */
  double y_tape[2];           /* distance of each wheel's tape point from the wheelset centre [m] */
  double u_tape[2];           /* tape point in rail-profile coordinates with no displacement [m] */
  double u_gauge[2];          /* gauge point in rail-profile coordinates [m] */
  int nw;                     /* wheel samples for the gap scan */
  double *ws, *wz;            /* wheel sample coordinates and heights, per side (2 x nw) [m] */
  int ndy, nphi;              /* table nodes */
  double dy_lo, ddy, phi_lo, dphi;
  feZone *tab[2];             /* zone tables (nphi x ndy x FE_MAXZONE), per side, local axes */
  unsigned char *tabn[2];     /* zones per node (nphi x ndy) */
  unsigned char *cellz[2];    /* per table cell (nphi x ndy, the lower corner's index), the zones
                                 blended as one: for each of FE_MAXBLEND groups the zone + 1 (0: none)
                                 at its four corners (i, j), (i+1, j), (i, j+1), (i+1, j+1) */
  unsigned char *celln[2];    /* groups per cell */
  feRigid *rig;               /* rigid solution at y = dy_lo + i ddy (ndy) */
} feWheelRail;

/* Builds everything once (about a second). FE_OK, or FE_ERROR with a message. */
int fe_wheelrailBuild(feWheelRail *g, const feWheelRailSpec *spec, char *err, size_t errlen);
void fe_wheelrailFree(feWheelRail *g);

/* Pose of one wheel relative to its rail from the wheelset DOFs (track axes, y left, z up, roll phi
   about x): the displacement (dy, dz) of the wheel's tape point from its nominal place (dz = 0: tape
   point at top-of-rail height) and the relative roll dphi = phi - rail roll (rail roll 0 here). */
void fe_wheelrailPose(const feWheelRail *g, int side, double y, double z, double phi,
                       double *dy, double *dz, double *dphi);
/* the same with cos(phi), sin(phi) given (the two wheels of a wheelset share them) */
void fe_wheelrailPoseCS(const feWheelRail *g, int side, double y, double z, double phi, double cphi,
                        double sphi, double *dy, double *dz, double *dphi);

/* Contact zones of wheel `side` displaced by (dy, dz) and rolled by dphi about its tape point, all
   in TRACK axes (dy + left, dz + up, dphi + raises the left side), as fe_wheelrailPose gives them.
   Interpolated from the tables; writes the zones with an indentation pen = fe_zoneIndentation > 0
   (the deepest maxzone) and returns their number. No allocation. */
int fe_wheelrailZones(const feWheelRail *g, int side, double dy, double dphi, double dz,
                       feZone *zone, int maxzone);

/* Blends two zone lists of the same wheel on two rail profiles (a rail change): zones matched by
   their rail position (the nearest within 8 mm; the tables pair their nodes the same way, within
   2 mm in y and 5 mm in roll) are interpolated with weight t of b; a
   zone of one list only is kept with its weight scaled by that list's, so its load fades to zero
   where the list ends. Returns the number written to out (at most FE_MAXBLEND). */
int fe_wheelrailBlend(const feZone *a, int na, const feZone *b, int nb, double t, feZone *out);

/* Every zone of the tables at the pose (no indentation filter, pen unset); at most FE_MAXBLEND. */
int fe_wheelrailZonesAll(const feWheelRail *g, int side, double dy, double dphi, feZone *zone);

/* The zones of a list that are in contact with the wheel at dz: pen = fe_zoneIndentation > 0 (the
   deepest maxzone when more are). Returns their number. */
int fe_wheelrailInContact(const feZone *all, int n, double dz, feZone *zone, int maxzone);

/* Same zones computed directly from the profiles (slow; used to build the tables): every local minimum
   with gap <= lowest + tol, sorted by gap, pen = -(gap + dz). Returns their number. */
int fe_wheelrailScan(const feWheelRail *g, int side, double dy, double dphi, double dz, double tol,
                      feZone *zone, int maxzone);

/* Vertical gap [m] (+ open) between wheel and rail at the rail-profile lateral coordinates
   u0 + k du, k < n, for the same pose as fe_wheelrailZones; strips outside the profiles get 1 m.
   For a semi-Hertzian model (STRIPES: Ayasse and Chollet, VSD 43, 2005; not in ferro yet). No allocation. */
void fe_wheelrailGaps(const feWheelRail *g, int side, double dy, double dphi, double dz,
                       double u0, double du, int n, double *gap);

/* Rigid contact solved directly at wheelset lateral displacement y. The roll is bracketed from 0
   outwards (half width doubled from 1 mrad to 0.256 rad). Returns 0, FE_ROLL_OFF_RAIL if a wheel misses
   its rail at every roll tried, or FE_ROLL_NO_ROOT if no roll puts both wheels on their rails at once. */
#define FE_ROLL_OFF_RAIL (-1)
#define FE_ROLL_NO_ROOT  (-2)
int fe_wheelrailRigidSolve(const feWheelRail *g, double y, feRigid *out);

/* The tabulated rigid solution: node i (0..ndy-1, y = dy_lo + i ddy), and Δr(y) interpolated [m]. */
const feRigid *fe_wheelrailRigidNode(const feWheelRail *g, int i);
double fe_wheelrailDeltaR(const feWheelRail *g, double y);

#endif
