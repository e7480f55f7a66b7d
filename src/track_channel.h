/* One channel of the track geometry as a function of the abscissa s (curvature, cant, vertical
   curvature or gauge): pieces of a cubic plus one harmonic term, with exact local integrals and
   derivatives, constant extensions before the first and after the last break. */
#ifndef FERRO_TRACK_CHANNEL_H
#define FERRO_TRACK_CHANNEL_H

// coefficients of one piece, in t = s - org: v(t) = c0 + c1 t + c2 t^2 + c3 t^3 + a cos(w t) + b sin(w t)
enum { FE_CH_C0, FE_CH_C1, FE_CH_C2, FE_CH_C3, FE_CH_A, FE_CH_B, FE_CH_W, FE_CH_NCOEF };

typedef struct {
  int n;          // pieces, the two constant extensions included (piece 0 and piece n-1)
  int cap;        // allocated pieces (while building)
  double *brk;    // n+1 breaks [m]: brk[0] = -inf, brk[n] = +inf, increasing
  double *org;    // n local origins [m] (the piece start; the first finite break for piece 0)
  double *coef;   // n x FE_CH_NCOEF coefficients
  double *p1;     // n: primitive of v from the first finite break to org (heading, gradient)
  double *p2;     // n: primitive of p1 from the first finite break to org
} feTrackChannel;

// building (allocates): pieces are appended in order of s; finish adds the extensions and primitives.
// Returns 0, or -1 when out of memory.
int fe_chanPush(feTrackChannel *ch, double s0, double s1, const double coef[FE_CH_NCOEF]);
int fe_chanFinish(feTrackChannel *ch);
void fe_chanFree(feTrackChannel *ch);

// start of the described range (the first finite break) [m]
double fe_chanStart(const feTrackChannel *ch);

// index of the piece holding s; *hint (may be NULL) is the piece of the previous query, updated
int fe_chanFind(const feTrackChannel *ch, double s, int *hint);

// value, first and second derivatives at s in piece i: v[0..2]
void fe_chanEval(const feTrackChannel *ch, int i, double s, double v[3]);

// local integrals from the point s - r to s (r of either sign):
//   *m0 = integral of v(u) du, *m1 = integral of (s - u) v(u) du, both over [s - r, s] (oriented)
void fe_chanMoments(const feTrackChannel *ch, double s, double r, int *hint, double *m0, double *m1);

// primitives from the first finite break: P1(s) = int v, P2(s) = int P1 (accumulated; plots, heading)
void fe_chanPrim(const feTrackChannel *ch, double s, int *hint, double *P1, double *P2);

#endif
