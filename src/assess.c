/* Assessment quantities (see assess.h): weighting filters from their corner parameters, the index
   formulas, T gamma and the RCF damage function. */
#include <math.h>
#include <string.h>

#include "assess.h"

static const double complex J = I;   // the imaginary unit (CMPLX is missing from clang 14's headers)

const char *const fe_weight_names[FE_NWEIGHT + 1] = { "Wb", "Wc", "Wd", "Wk", "Wb_iso", "Bz", "By", NULL };

typedef struct {          // ISO 8041 parameters: f5 = f6 = 0 means no upward step
  double f1, f2, f3, f4, Q4, f5, Q5, f6, Q6, K;
  int step_factor;        // 1: the step carries (f5/f6)^2 (ISO), 0: not (EN 12299's Wb)
} WeightPar;

static const WeightPar weight_par[5] = {
  { 0.4, 100, 16, 16, 0.63, 2.5, 0.8, 4, 0.8, 0.4, 0 },        // EN 12299 Wb
  { 0.4, 100, 8, 8, 0.63, 0, 1, 0, 1, 1, 0 },                  // Wc
  { 0.4, 100, 2, 2, 0.63, 0, 1, 0, 1, 1, 0 },                  // Wd
  { 0.4, 100, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91, 1, 1 }, // Wk
  { 0.4, 100, 16, 16, 0.55, 2.5, 0.9, 4, 0.95, 1.024, 1 },     // ISO 2631-4 Wb
};

/* the analog sections (num, den: coefficients of s^0, s^1, s^2) and their corner frequencies */
static int weight_sections(feWeight w, double num[4][3], double den[4][3], double fc[4]) {
  const WeightPar *p = &weight_par[w];
  double w1 = 2 * M_PI * p->f1, w2 = 2 * M_PI * p->f2, w3 = 2 * M_PI * p->f3, w4 = 2 * M_PI * p->f4;
  double q = M_SQRT1_2;
  int n = 0;
  memcpy(num[n], (double[3]){ 0, 0, 1 }, sizeof num[n]);                        // high-pass
  memcpy(den[n], (double[3]){ w1 * w1, w1 / q, 1 }, sizeof den[n]); fc[n++] = p->f1;
  memcpy(num[n], (double[3]){ w2 * w2, 0, 0 }, sizeof num[n]);                  // low-pass
  memcpy(den[n], (double[3]){ w2 * w2, w2 / q, 1 }, sizeof den[n]); fc[n++] = p->f2;
  memcpy(num[n], (double[3]){ p->K, p->K / w3, 0 }, sizeof num[n]);             // a-v transition, gain K
  memcpy(den[n], (double[3]){ 1, 1 / (p->Q4 * w4), 1 / (w4 * w4) }, sizeof den[n]); fc[n++] = p->f4;
  if (p->f5 > 0) {                                                              // upward step
    double w5 = 2 * M_PI * p->f5, w6 = 2 * M_PI * p->f6, g = p->step_factor ? (w5 * w5) / (w6 * w6) : 1;
    memcpy(num[n], (double[3]){ g, g / (p->Q5 * w5), g / (w5 * w5) }, sizeof num[n]);
    memcpy(den[n], (double[3]){ 1, 1 / (p->Q6 * w6), 1 / (w6 * w6) }, sizeof den[n]); fc[n++] = p->f6;
  }
  return n;
}

/* Sperling: B_z(p) = 0.588 (sqrt(1.911) p + 0.25 p^2) / (1 + 1.563 p + 0.277 p^2 + 0.0368 p^3),
   p = s / 2 pi (f in Hz), so that |B_z(j f)| is the published magnitude; the cubic split into a
   real root and a quadratic */
static int sperling_sections(double gain, double num[4][3], double den[4][3], double fc[4]) {
  const double c[4] = { 1, 1.563, 0.277, 0.0368 };
  double r = -1;                                   // Newton on the real root (near -0.7)
  for (int i = 0; i < 60; i++) {
    double f = ((c[3] * r + c[2]) * r + c[1]) * r + c[0], df = (3 * c[3] * r + 2 * c[2]) * r + c[1];
    r -= f / df;
  }
  // c(p) = (1 - p / r)(1 + q1 p + q2 p^2): q2 = -c3 r, q1 = c2 + q2 / r... by matching terms
  double q2 = -c[3] * r, q1 = c[1] + 1 / r;
  double k = 1 / (2 * M_PI);
  memcpy(num[0], (double[3]){ 0, gain * 0.588 * sqrt(1.911) * k, gain * 0.588 * 0.25 * k * k }, sizeof num[0]);
  memcpy(den[0], (double[3]){ 1, q1 * k, q2 * k * k }, sizeof den[0]);
  fc[0] = 1 / sqrt(q2);                           // corner of the quadratic [Hz] (p = j f)
  memcpy(num[1], (double[3]){ 1, 0, 0 }, sizeof num[1]);
  memcpy(den[1], (double[3]){ 1, -k / r, 0 }, sizeof den[1]);
  fc[1] = -r;
  return 2;
}

static int sections(feWeight w, double num[4][3], double den[4][3], double fc[4]) {
  if (w == FE_WEIGHT_BZ) return sperling_sections(1, num, den, fc);
  if (w == FE_WEIGHT_BY) return sperling_sections(1.25, num, den, fc);
  return weight_sections(w, num, den, fc);
}

double complex fe_weightResponse(feWeight w, double f) {
  double num[4][3], den[4][3], fc[4];
  int n = sections(w, num, den, fc);
  double complex s = J * 2 * M_PI * f, h = 1;
  for (int k = 0; k < n; k++)
    h *= (num[k][0] + s * (num[k][1] + s * num[k][2])) / (den[k][0] + s * (den[k][1] + s * den[k][2]));
  return h;
}

int fe_weightFilter(feFilter *flt, feWeight w, double fs, char *err, size_t errlen) {
  memset(flt, 0, sizeof(*flt));
  if ((int)w < 0 || w >= FE_NWEIGHT) return fe_fail(FE_ERROR, err, errlen, "weighting: unknown weighting %d", (int)w);
  if (!(fs > 0) || !isfinite(fs)) return fe_fail(FE_ERROR, err, errlen, "weighting: the sampling rate must be > 0 Hz, got %g", fs);
  flt->fs = fs;
  double num[4][3], den[4][3], fc[4];
  int n = sections(w, num, den, fc);
  for (int k = 0; k < n; k++)
    if (fe_filterAddAnalog(flt, num[k], den[k], fc[k] < fs / 4 ? fc[k] : 0, err, errlen) != FE_OK) return FE_ERROR;
  return FE_OK;
}

double fe_nadal(double flange_angle, double mu) {
  double t = tan(flange_angle);
  return (t - mu) / (1 + mu * t);
}

double fe_prudhomme(double Q0, double alpha) { return alpha * (10e3 + 2 * Q0 / 3); }

double fe_nmv(double ax95, double ay95, double az95) { return 6 * sqrt(ax95 * ax95 + ay95 * ay95 + az95 * az95); }

double fe_nvd(double ax50, double ay50, double az50, double ay95) {
  return 3 * sqrt(16 * ax50 * ax50 + 4 * ay50 * ay50 + az50 * az50) + 5 * ay95;
}

double fe_nva(double az95, double ayA95, double azA95, double axD95) {
  return 4 * az95 + 2 * sqrt(ayA95 * ayA95 + azA95 * azA95) + 4 * axD95;
}

double fe_sperling(double rms_b) { return pow(2e4 * rms_b * rms_b, 0.15); }

void fe_tgamma(const double *Fx, const double *xi, const double *Fy, const double *eta, long n, double *out) {
  for (long i = 0; i < n; i++) out[i] = fabs(Fx[i] * xi[i]) + fabs(Fy[i] * eta[i]);
}

void fe_rcfRail(feRcf *r) { *r = (feRcf){ 20, 65, 175, 1e-5, 0 }; }
void fe_rcfWheel(feRcf *r) { *r = (feRcf){ 15, 65, 175, 1e-5, 1 }; }

double fe_rcfDamage(const feRcf *r, double tg) {
  if (!(tg > r->threshold)) return 0;
  if (tg <= r->peak) return r->peak_damage * (tg - r->threshold) / (r->peak - r->threshold);
  double d = r->peak_damage * (r->zero - tg) / (r->zero - r->peak);
  return d < 0 && !r->negative ? 0 : d;
}
