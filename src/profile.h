/* Wheel and rail profiles: a C2 cubic spline z(y) in the profile's own frame, its builders (S1002,
   60E1/UIC60 at any inclination, ideal cone) and a reader for measured point files.
   Frame: y lateral, positive towards the FIELD side (outward), z up, SI units (m). */
#ifndef FERRO_PROFILE_H
#define FERRO_PROFILE_H

#include <stddef.h>

enum { FE_RAIL = 0, FE_WHEEL = 1 };

/* Limits of a profile (a wheel or rail profile is about 0.15 m wide; a file in mm read as metres
   is 1000 times that): the cost of a contact geometry grows with the width. */
#define FE_PROFILE_WIDTH_MAX 1.0       /* lateral extent y_max - y_min [m] */
#define FE_PROFILE_COORD_MAX 2.0       /* |y| and |z| of every point [m] */
#define FE_PROFILE_POINTS_MAX 100000   /* points of a profile (0.01 mm steps over 1 m) */

/* A profile. Wheel: z is the height of the running surface above the tape-circle point (z = 0 at y = 0),
   so the flange (on the y < 0 side) has z < 0 and the rolling radius at y is r0 - z(y).
   Rail: z is the height of the head surface, the origin is wherever the builder or file puts it
   (built-in rails: the highest point of the inclined head). */
typedef struct {
  int kind;              /* FE_WHEEL or FE_RAIL */
  int n;                 /* number of spline knots */
  double *y;             /* knot lateral coordinates, strictly increasing [m] (n) */
  double *z;             /* knot heights [m] (n) */
  double *m;             /* spline second derivatives d2z/dy2 at the knots [1/m] (n) */
  double *c;             /* per interval i the spline as z[i] + c1 t + c2 t^2 + c3 t^3 in t = y - y[i]:
                            c[3i], c[3i+1], c[3i+2] (n - 1 intervals; from z and m) */
  double y_back;         /* wheel: lateral coordinate of the flange back face [m]; rail: 0 */
  double r0;             /* wheel: nominal (tape circle) radius [m], 0 if unknown; rail: 0 */
  double z_top;          /* rail: height of the top of rail, the gauge is measured 14 mm below it [m]
                            (the highest knot, or 0 when loaded with top_at_origin); wheel: 0 */
  char name[64];         /* short description (builder or file name) */
  int *cell;             /* knot interval search: cell[k] is the interval holding y[0] + k / cell_inv,
                            cells no wider than the narrowest interval (at most 4 n cells), so that a
                            point's interval is its cell's or one of the next few (ncell) */
  int ncell;
  double cell_inv;       /* cells per metre */
} feProfile;

/* Options for fe_profileLoad. Zero-initialised means: metres, no mirroring, z up, auto-detect. */
typedef struct {
  int kind;              /* FE_WHEEL or FE_RAIL */
  int unit_mm;           /* 1: coordinates in the file are mm (else m; SIMPACK headers override) */
  int mirror_y;          /* 1: y -> -y (file has the flange side / gauge side at y > 0) */
  int z_down;            /* 1: z in the file points down (SIMPACK) */
  double y_back;         /* wheel: flange-back coordinate in the file's units after mirroring; 0: -70 mm */
  double r0;             /* wheel nominal radius [m] stored in the profile (0: unknown) */
  double gap_factor;     /* a lateral step > gap_factor x median step is a gap (0: 10) */
  double smooth;         /* > 0: smoothing spline (Reinsch) with this cut-off wavelength [m] instead of
                            interpolation, e.g. 0.004 against the ripple of resampled point lists */
  int top_at_origin;     /* rail: the top of rail is z = 0 of the file (EN 15302 files), not its highest point */
} feProfileOpts;

/* the spline on knot interval i (y[i] <= t <= y[i+1]) at t, in its power form; *dz, *d2z (each may
   be NULL) its slope and curvature. The evaluation behind fe_profileEval and fe_profileEvalHint,
   inlined for callers that keep their own interval. */
static inline double fe_profileEvalAt(const feProfile *p, int i, double t, double *dz, double *d2z) {
  const double *c = p->c + 3 * i;
  double u = t - p->y[i];
  if (dz) *dz = c[0] + u * (2 * c[1] + 3 * c[2] * u);
  if (d2z) *d2z = 2 * (c[1] + 3 * c[2] * u);
  return p->z[i] + u * (c[0] + u * (c[1] + u * c[2]));
}

/* the knot interval i (0 .. n - 2) with y[i] <= t < y[i+1] of a t inside the knots (y[n-1] itself
   in the last), from its cell: the interval a bisection finds, in a few instructions */
static inline int fe_profileInterval(const feProfile *p, double t) {
  const double *x = p->y;
  double g = (t - x[0]) * p->cell_inv;
  int k = g > 0 ? (g < p->ncell - 1 ? (int)g : p->ncell - 1) : 0;   // (a NaN: cell 0)
  int i = p->cell[k];
  while (i > 0 && x[i] > t) i--;                   // (rounding of the cell's edge)
  while (i < p->n - 2 && x[i + 1] <= t) i++;
  return i;
}

/* Build from points (y strictly increasing, in m). FE_OK, or FE_ERROR with a message in err. */
int fe_profileFromPoints(feProfile *p, int kind, const double *y, const double *z, int n,
                           const char *name, char *err, size_t errlen);
void fe_profileFree(feProfile *p);

/* z(y), and dz/dy, d2z/dy2 if the pointers are not NULL. Outside the knots: linear extension. */
double fe_profileEval(const feProfile *p, double y, double *dz, double *d2z);
/* the same to the bit, the interval found left in *hint (for callers that try that interval first
   for a neighbouring point, as contact_mhstrips.c's spline does) */
double fe_profileEvalHint(const feProfile *p, double t, int *hint, double *dz, double *d2z);
double fe_profileYmin(const feProfile *p);
double fe_profileYmax(const feProfile *p);

/* S1002 wheel (EN 13715, flange height 28 mm, thickness 32.5 mm) from its analytic sections. */
int fe_profileS1002(feProfile *p, char *err, size_t errlen);
/* the analytic S1002 radial coordinate F(S) [mm] (radius increase from the tape circle; S in mm,
   S > 0 field side), valid -70 <= S <= 60 */
double fe_s1002_F_mm(double S_mm);

/* 60E1 (UIC60) rail head from its arcs, inclined by `incline` (tangent: 1/20, 1/40, or 0 upright)
   towards the track centre. Origin at the highest point of the inclined head. */
int fe_profileUic60(feProfile *p, double incline, char *err, size_t errlen);

/* Ideal cone wheel: z = conicity * y on the tread. flange_angle > 0 adds a flange that starts at
   y = y_flange (< 0) and rises at that angle [rad] (smoothed over 2 mm); flange_angle = 0: no flange. */
int fe_profileCone(feProfile *p, double conicity, double r0, double y_flange, double flange_angle,
                    char *err, size_t errlen);

/* Read a point file: exactly two numbers a line (blank, comma or semicolon separated; decimal
   points), then nothing or a comment; '#' '%' '!' comments of any length. Lines
   "# header: units.len.f = 1000" (> 0) / "mirror.y = 1" (0 or 1) (SIMPACK) are honoured and imply
   z down. Points may be in increasing or decreasing y. Errors name the file and line. */
int fe_profileLoad(feProfile *p, const char *path, const feProfileOpts *opt, char *err, size_t errlen);

#endif
