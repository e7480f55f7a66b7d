/* The design track along its curvilinear abscissa s: built from segments (straight, transitions,
   circular curves, vertical curves, gauge ramps) or from recorded tables; evaluated at s without
   allocation; local geometric terms of the transformed space for connections (doc/track.md §4).

   Conventions (doc/track.md): x forward along the track, y to the left, z up, SI units.
   - kappa > 0: the track curves to the left (heading psi = int kappa ds increases).
   - cant c = z_right - z_left [m], the height of the right rail over the left one: normal cant
     raises the outer rail, so it has the sign of kappa. The track frame rolls about x by
     phi_t = -asin(c / (2 b0)), 2 b0 = 1.5 m: phi_t < 0 in a left curve with normal cant, and the
     gravity component along the track-frame y axis is -g sin(phi_t) (towards the low, inner rail).
   - kappa_v = d(gradient)/ds > 0 in a sag (valley), < 0 on a crest; gradient = dz/ds.
   - Outside the described range every channel continues with its end value (no derivative). */
#ifndef FERRO_TRACK_H
#define FERRO_TRACK_H

#include <stddef.h>

#include "track_channel.h"

#define FE_TRACK_MIN_RADIUS 10.0   // smallest radius accepted [m]
#define FE_TRACK_ROWS_MAX 4000000  // rows of a recorded track table (1000 km at 0.25 m)
#define FE_TRACK_WARN_CANT  0.2    // cant above which the build warns [m]

typedef enum { FE_SEG_STRAIGHT, FE_SEG_TRANSITION, FE_SEG_CURVE } feSegKind;
typedef enum { FE_SHAPE_CLOTHOID, FE_SHAPE_BLOSS, FE_SHAPE_COSINE } feShape;

typedef struct {          // one horizontal segment
  int kind;               // feSegKind
  double length;          // [m] > 0
  double radius;          // curve: radius [m], > 0 left, < 0 right; transition: radius reached at
                          // its end, 0 for straight (the transition starts where the last segment ended)
  double cant;            // height of the outer rail [m] (in the curve, or reached at the end of the
                          // transition); < 0 for adverse cant; outer = side of this segment's curve,
                          // or of the last curve for a straight or a transition to straight
  int shape;              // transition: feShape for both curvature and cant (clothoid: linear)
} feSegSpec;

typedef enum { FE_VERT_GRADE, FE_VERT_CURVE } feVertKind;

typedef struct {          // one element of the vertical profile, placed one after the other from s0
  int kind;               // FE_VERT_GRADE: the current gradient held over length;
                          // FE_VERT_CURVE: a vertical curve of radius from the current gradient to grade
  double length;          // grade: [m] > 0 (ignored for a curve: radius * |change of gradient|)
  double radius;          // curve: vertical radius [m] > 0
  double grade;           // curve: gradient reached at its end (dz/ds) [-]
} feVertSpec;

typedef struct {          // a gauge change: a linear ramp from the current gauge to gauge
  double s;               // start of the ramp [m], increasing, ramps not overlapping
  double length;          // [m] > 0
  double gauge;           // gauge at the end of the ramp [m]
} feGaugeSpec;

typedef struct {
  double s0;              // abscissa of the start [m]
  double gauge;           // nominal gauge [m] (0: 1.435)
  double b0;              // half the nominal contact distance [m] (0: 0.75)
  double psi0;            // heading at s0 [rad]
  double grade0;          // gradient at s0 [-]
  const feSegSpec *seg; int nseg;          // horizontal alignment and cant
  const feVertSpec *vert; int nvert;       // vertical profile (may be empty: level track)
  const feGaugeSpec *gch; int ngch;        // gauge changes (may be empty)
} feTrackSpec;

typedef struct {          // a track recorded as tables against s (recording-car style)
  int n;                  // rows, >= 2
  const double *s;        // abscissae [m], increasing
  const double *kappa;    // curvature [1/m]
  const double *cant;     // signed cant z_right - z_left [m] (NULL: none)
  const double *kappav;   // vertical curvature [1/m] (NULL: level)
  const double *gauge;    // gauge [m] (NULL: nominal)
  int smooth;             // 0: linear between rows; 1: C1 cubic Hermite (three-point slopes)
  double gauge0;          // nominal gauge if gauge is NULL [m] (0: 1.435)
  double b0;              // (0: 0.75) [m]
  double psi0, grade0;    // heading [rad] and gradient at s[0]
} feTrackTable;

typedef struct feTrack {
  double s0, s1;          // described range [m]
  double b0;              // half the nominal contact distance [m]
  double psi0, grade0;    // heading and gradient at s0
  feTrackChannel kappa, cant, kappav, gauge;
  int nknot;              // knots of the plane position (global x, y) for plots
  double *knot;           // nknot x 3: s, X, Y
} feTrack;

typedef struct { int i[4]; } feTrackCursor;   // lookup hints; zero-initialise; one per user

typedef struct {          // the track at one abscissa
  double kappa, dkappa;          // horizontal curvature [1/m], d/ds [1/m^2]
  double cant, dcant, d2cant;    // signed cant z_R - z_L [m], d/ds [-], d2/ds2 [1/m]
  double phi, dphi, d2phi;       // roll of the track frame about x [rad], d/ds [rad/m], d2/ds2
  double kappav, dkappav;        // vertical curvature [1/m], d/ds
  double grade;                  // gradient dz/ds [-]
  double gauge, dgauge;          // gauge [m], d/ds [-]
  double psi;                    // heading [rad] (accumulated from s0)
} feTrackPoint;

typedef struct {          // geometry of the track between the two ends of a connection (b minus a)
  double y;               // G_h = [T_h(s_b) + T_h'(s_b) r_bx] - [T_h(s_a) + T_h'(s_a) r_ax] [m]
  double z;               // G_v, the same with T_v [m]
  double psi;             // yaw difference T_h'(s_b) - T_h'(s_a) [rad]
  double grade;           // gradient difference T_v'(s_b) - T_v'(s_a) [-] (pitch difference: -grade)
  double phi;             // roll difference phi_t(s_b) - phi_t(s_a) [rad]
  double dy, dz;          // d/ds_c of y and z at fixed arms [-]; times V: relative velocity [m/s]
  double dpsi, dgrade, dphi;   // d/ds_c of psi, grade, phi [1/m]; times V: rates [rad/s]
} feTrackRel;

// Builds a track (allocates). FE_OK, or FE_ERROR with a message naming the segment (1-based) and
// field. On FE_OK err holds "" or a warning (cant above FE_TRACK_WARN_CANT).
int fe_trackBuild(feTrack *t, const feTrackSpec *spec, char *err, size_t errlen);
int fe_trackFromTable(feTrack *t, const feTrackTable *tab, char *err, size_t errlen);
void fe_trackFree(feTrack *t);

// Everything at s; cur may be NULL (binary search). No allocation.
void fe_trackAt(const feTrack *t, double s, feTrackCursor *cur, feTrackPoint *p);

// Geometric terms for a connection at s_c between body a (CoG at s_a = s_c - r_ax) and body b
// (s_b = s_c - r_bx), from local integrals of kappa and kappa_v over [s_a, s_c] and [s_b, s_c],
// with their derivatives along the track (velocity terms: V times them).
void fe_trackGeometric(const feTrack *t, double s_c, double r_ax, double r_bx, feTrackCursor *cur,
                        feTrackRel *out);

// 1 when the track is straight and level with a constant gauge everywhere (no frame terms at all)
int fe_trackIsStraight(const feTrack *t);

// Global plane position of the centre line (plots, tests): X, Y [m] from (0, 0) at s0.
void fe_trackXy(const feTrack *t, double s, double *X, double *Y);
// Elevation of the centre line [m] from 0 at s0 (small gradients: Z = int gradient ds).
double fe_trackZ(const feTrack *t, double s);

#endif
