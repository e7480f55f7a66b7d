/* Assessment quantities of a run: the EN 12299 / ISO 2631 frequency weightings (Wb, Wc, Wd, Wk) and
   Sperling's B weightings as analog transfer functions and as digital filters, the comfort and ride
   indices built on them (N_MV, Wz), the limits of EN 14363 (Nadal's Y/Q, Prud'homme's sum Y), the
   wear number T gamma and a Burstow-type RCF damage function. Post-processing only. */
#ifndef FERRO_ASSESS_H
#define FERRO_ASSESS_H

#include <complex.h>

#include "error.h"
#include "signal_proc.h"

typedef enum {
  FE_WEIGHT_WB,           // EN 12299 Wb (vertical, comfort): Q4 = 0.63, Q5 = Q6 = 0.8, K = 0.4
  FE_WEIGHT_WC,           // Wc (longitudinal, seat back)
  FE_WEIGHT_WD,           // Wd (horizontal)
  FE_WEIGHT_WK,           // ISO 2631 Wk (vertical, health)
  FE_WEIGHT_WB_ISO,       // ISO 2631-4 Wb (Q4 = 0.55, Q5 = 0.9, Q6 = 0.95, K = 1.024 (f5/f6)^2)
  FE_WEIGHT_BZ,           // Sperling's vertical B_z
  FE_WEIGHT_BY,           // Sperling's lateral B_y = 1.25 B_z
  FE_NWEIGHT
} feWeight;

extern const char *const fe_weight_names[FE_NWEIGHT + 1];   // "Wb", "Wc", ... NULL-terminated

// the analog weighting at f [Hz]
double complex fe_weightResponse(feWeight w, double f);
// the weighting as a digital filter at sampling rate fs (each analog section by the bilinear
// transform pre-warped at its own corner frequency when that is below fs/4)
int fe_weightFilter(feFilter *flt, feWeight w, double fs, char *err, size_t errlen);

// Nadal's limit (tan g - mu) / (1 + mu tan g) for the flange angle g [rad] and friction mu
double fe_nadal(double flange_angle, double mu);
// Prud'homme's limit alpha (10 kN + 2 Q0 / 3) [N] for the static wheel load Q0 [N]
double fe_prudhomme(double Q0, double alpha);
// N_MV = 6 sqrt(ax^2 + ay^2 + az^2) of the 95th percentiles of the 5 s rms of the weighted
// accelerations [m/s2] (Wd, Wd, Wb)
double fe_nmv(double ax95, double ay95, double az95);
// N_VD = 3 sqrt(16 ax50^2 + 4 ay50^2 + az50^2) + 5 ay95, standing comfort from the floor's 50th and
// 95th percentiles of the 5 s rms (Wd, Wd, Wb)
double fe_nvd(double ax50, double ay50, double az50, double ay95);
// N_VA = 4 az95 + 2 sqrt(ayA95^2 + azA95^2) + 4 axD95, seated comfort: floor vertical (Wb), seat pan
// lateral (Wd) and vertical (Wb), seat back longitudinal (Wc), 95th percentiles of the 5 s rms
double fe_nva(double az95, double ayA95, double azA95, double axD95);
// Sperling's Wz from the rms of the B-weighted acceleration [m/s2]: (2 * 1e4 rms^2)^0.15
double fe_sperling(double rms_b);

// T gamma = |Fx xi| + |Fy eta| [N] per sample
void fe_tgamma(const double *Fx, const double *xi, const double *Fy, const double *eta, long n, double *out);

typedef struct {          // a Burstow-type damage function of T gamma, per axle pass
  double threshold;       // T gamma below which there is no damage [N]
  double peak;            // T gamma of the largest damage [N]
  double zero;            // T gamma where wear removes the cracks again, damage back to 0 [N]
  double peak_damage;     // damage per pass at the peak [-]
  int negative;           // above `zero`: 1 the line goes on below 0 (wear wins), 0 held at 0
} feRcf;

void fe_rcfRail(feRcf *r);     // the rail function: 20 N, 65 N (1e-5 a pass), 175 N
void fe_rcfWheel(feRcf *r);    // the wheel function's shape: 15 N, 65 N, 175 N, negative above
double fe_rcfDamage(const feRcf *r, double tgamma);

#endif
