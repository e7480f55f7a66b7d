/* Tests of signal_filter.c, signal_psd.c and signal_window.c: Butterworth gain and phase against
   the analog prototypes' polynomials (tabulated, independent of the pole formula) at chosen
   frequencies, both from the coefficients and by filtering a sine; zero phase forwards-backwards;
   Parseval for Welch's PSD; a sine's power at its bin; resampling and sliding windows by hand. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "signal_proc.h"
#include "t.h"

static char err[FE_ERRLEN];

/* the normalised Butterworth polynomial B_N(s) of order 1..4, from its tabulated coefficients */
static double complex butter_poly(int order, double complex s) {
  static const double c[5][5] = { { 0 }, { 1, 1 }, { 1, M_SQRT2, 1 }, { 1, 2, 2, 1 },
                                  { 1, 2.6131259297527530, 3.4142135623730950, 2.6131259297527530, 1 } };
  double complex v = 0;
  for (int k = order; k >= 0; k--) v = v * s + c[order][k];
  return v;
}

/* the analog response the digital design must reproduce at f: prototype at the pre-warped frequency */
static double complex expected(feFilterKind kind, int order, double f1, double f2, double fs, double f) {
  double w = tan(M_PI * f / fs), w1 = tan(M_PI * f1 / fs), w2 = tan(M_PI * f2 / fs);
  double complex s = CMPLX(0.0, w), p;
  if (kind == FE_LOWPASS) p = s / w1;
  else if (kind == FE_HIGHPASS) p = w1 / s;
  else p = (s * s + w1 * w2) / (s * (w2 - w1));
  return 1 / butter_poly(order, p);
}

/* amplitude and phase of the response to a sine at f, over the last whole periods of a long run */
static void measure_sine(const feFilter *flt, double f, int zero_phase, double *gain, double *phase) {
  double fs = flt->fs;
  long n = (long)(4 * fs), m = (long)fs;   // 4 s; fit over the middle second (zero phase) or the last
  double *x = malloc(sizeof(double) * (size_t)n), *y = malloc(sizeof(double) * (size_t)n);
  double *scratch = malloc(sizeof(double) * (size_t)(3 * n));
  for (long i = 0; i < n; i++) x[i] = sin(2 * M_PI * f * (double)i / fs);
  if (zero_phase) fe_filterZeroPhase(flt, x, y, n, 0, scratch);
  else fe_filterApply(flt, x, y, n);
  long i0 = zero_phase ? (n - m) / 2 : n - m;
  double a = 0, b = 0;
  for (long i = i0; i < i0 + m; i++) {
    double ph = 2 * M_PI * f * (double)i / fs;
    a += y[i] * sin(ph);
    b += y[i] * cos(ph);
  }
  a *= 2.0 / (double)m; b *= 2.0 / (double)m;
  *gain = hypot(a, b);
  *phase = atan2(b, a);
  free(x); free(y); free(scratch);
}

static double wrap(double a) { return remainder(a, 2 * M_PI); }

static void check_design(feFilterKind kind, int order, double f1, double f2, double fs, const double *freqs, int nf) {
  feFilter flt;
  CHECK(fe_butter(&flt, kind, order, f1, f2, fs, err, sizeof err) == FE_OK);
  for (int i = 0; i < nf; i++) {
    double complex h = fe_filterResponse(&flt, freqs[i]), e = expected(kind, order, f1, f2, fs, freqs[i]);
    NEAR(cabs(h), cabs(e), 1e-9);
    NEAR(wrap(carg(h) - carg(e)), 0, 1e-9);
    double g, ph;
    measure_sine(&flt, freqs[i], 0, &g, &ph);
    NEAR(g, cabs(e), 1e-6);
    NEAR(wrap(ph - carg(e)), 0, 1e-6);
  }
}

static void butterworth_lowpass(void) {
  const double f[] = { 5, 20, 50, 120 };
  for (int order = 1; order <= 4; order++) check_design(FE_LOWPASS, order, 50, 0, 1000, f, 4);
  feFilter flt;   // the edge: 1/sqrt(2) at the cut-off, 1/sqrt(1 + 2^(2N)) an octave above (pre-warped)
  fe_butter(&flt, FE_LOWPASS, 6, 20, 0, 200, err, sizeof err);
  NEAR(cabs(fe_filterResponse(&flt, 20)), M_SQRT1_2, 1e-12);
  double r = tan(M_PI * 40 / 200) / tan(M_PI * 20 / 200);
  NEAR(cabs(fe_filterResponse(&flt, 40)), 1 / sqrt(1 + pow(r, 12)), 1e-12);
  NEAR(cabs(fe_filterResponse(&flt, 0)), 1, 1e-12);
}

static void butterworth_highpass(void) {
  const double f[] = { 10, 30, 50, 200 };
  for (int order = 1; order <= 4; order++) check_design(FE_HIGHPASS, order, 30, 0, 1000, f, 4);
}

static void butterworth_bandpass(void) {
  const double f[] = { 4, 7, 10, 16, 40 };
  for (int order = 1; order <= 4; order++) check_design(FE_BANDPASS, order, 6, 14, 500, f, 5);
  feFilter flt;   // high orders still build and keep |H| = 1/sqrt(2) at both edges
  CHECK(fe_butter(&flt, FE_BANDPASS, 10, 3, 7, 200, err, sizeof err) == FE_OK);
  NEAR(cabs(fe_filterResponse(&flt, 3)), M_SQRT1_2, 1e-9);
  NEAR(cabs(fe_filterResponse(&flt, 7)), M_SQRT1_2, 1e-9);
  NEAR(cabs(fe_filterResponse(&flt, sqrt(3 * 7.0))), 1, 0.02);
}

static void zero_phase(void) {
  feFilter flt;
  fe_butter(&flt, FE_LOWPASS, 4, 20, 0, 1000, err, sizeof err);
  const double f[] = { 5, 20, 35 };
  for (int i = 0; i < 3; i++) {
    double g, ph, e = cabs(expected(FE_LOWPASS, 4, 20, 0, 1000, f[i]));
    measure_sine(&flt, f[i], 1, &g, &ph);
    NEAR(g, e * e, 1e-6);
    NEAR(ph, 0, 1e-6);
  }
  double x[400], y[400], sc[1200];   // a constant passes unchanged to its ends (pad < 400)
  for (int i = 0; i < 400; i++) x[i] = 3.25;
  fe_filterZeroPhase(&flt, x, y, 400, 0, sc);
  NEAR(y[0], 3.25, 1e-9);
  NEAR(y[399], 3.25, 1e-9);
  fe_filterApplyFrom(&flt, x, y, 400);   // forwards from the steady state: no transient either
  NEAR(y[0], 3.25, 1e-9);
  NEAR(y[199], 3.25, 1e-9);
  fe_butter(&flt, FE_HIGHPASS, 2, 1, 0, 1000, err, sizeof err);
  fe_filterApplyFrom(&flt, x, y, 400);   // a high-pass of a constant: 0 from the first sample
  NEAR(y[0], 0, 1e-12);
  NEAR(y[399], 0, 1e-12);
}

static void bad_designs(void) {
  feFilter flt;
  CHECK(fe_butter(&flt, FE_LOWPASS, 2, 120, 0, 200, err, sizeof err) == FE_ERROR && strstr(err, "cut-off"));
  CHECK(fe_butter(&flt, FE_LOWPASS, 0, 10, 0, 200, err, sizeof err) == FE_ERROR && strstr(err, "order"));
  CHECK(fe_butter(&flt, FE_BANDPASS, 2, 10, 5, 200, err, sizeof err) == FE_ERROR && strstr(err, "upper band edge"));
}

static unsigned long long rng = 88172645463325252ULL;
static double uniform(void) { rng ^= rng << 13; rng ^= rng >> 7; rng ^= rng << 17; return (double)(rng >> 11) / 9007199254740992.0; }

static void welch_parseval(void) {
  long n = 4096;
  double *x = malloc(sizeof(double) * (size_t)n), *psd = malloc(sizeof(double) * (size_t)(n / 2 + 1));
  double *sc = malloc(sizeof(double) * (size_t)(4 * n)), ms = 0, fs = 100;
  for (long i = 0; i < n; i++) { x[i] = uniform() - 0.3; ms += x[i] * x[i]; }
  ms /= (double)n;
  CHECK(fe_welch(x, n, fs, n, 0, FE_WIN_BOXCAR, 0, psd, sc, err, sizeof err) == FE_OK);
  double sum = 0;
  for (long k = 0; k <= n / 2; k++) sum += psd[k] * fs / (double)n;
  NEAR_REL(sum, ms, 1e-12);   // Parseval: the density integrates to the mean square
  // a sine on bin 64 of 1024-sample Hann segments: power A^2/2 within its bins, at 64 fs/1024 Hz
  long nseg = 1024;
  double A = 0.7, f0 = 64 * fs / (double)nseg;
  for (long i = 0; i < n; i++) x[i] = A * sin(2 * M_PI * f0 * (double)i / fs + 0.3);
  CHECK(fe_welch(x, n, fs, nseg, 0.5, FE_WIN_HANN, 1, psd, sc, err, sizeof err) == FE_OK);
  double peak = 0, total = 0;
  for (long k = 0; k <= nseg / 2; k++) { total += psd[k] * fs / (double)nseg; if (k >= 62 && k <= 66) peak += psd[k] * fs / (double)nseg; }
  NEAR_REL(peak, A * A / 2, 1e-9);
  NEAR_REL(total, A * A / 2, 1e-9);
  CHECK(psd[64] > psd[63] && psd[64] > psd[65]);
  CHECK(fe_welch(x, n, fs, 1000, 0.5, FE_WIN_HANN, 1, psd, sc, err, sizeof err) == FE_ERROR && strstr(err, "power of 2"));
  free(x); free(psd); free(sc);
}

static void resample_by_hand(void) {
  double s[] = { 0, 1, 3, 4 }, x[] = { 0, 2, 6, 5 }, out[5];
  CHECK(fe_resample(s, x, 4, 0, 1, 5, out, err, sizeof err) == FE_OK);
  NEAR(out[0], 0, 1e-15); NEAR(out[1], 2, 1e-15); NEAR(out[2], 4, 1e-15); NEAR(out[3], 6, 1e-15); NEAR(out[4], 5, 1e-15);
  double bad[] = { 0, 1, 1, 2 };
  CHECK(fe_resample(bad, x, 4, 0, 1, 3, out, err, sizeof err) == FE_ERROR && strstr(err, "row 3"));
}

static void sliding_by_hand(void) {
  // samples every 0.5 m from 0 to 5 m, x = s: the 2 m mean centred at c is c (5 samples), the rms
  // sqrt(c^2 + 0.5) (mean of squares of c-1, c-0.5, c, c+0.5, c+1 is c^2 + 2.5/5)
  double s[11], x[11], c[11], o[11];
  for (int i = 0; i < 11; i++) { s[i] = 0.5 * i; x[i] = s[i]; }
  long m = fe_slidingCount(s, 11, 2, 0.5);
  CHECK(m == 7);
  CHECK(fe_sliding(s, x, 11, 2, 0.5, 0, c, o, err, sizeof err) == FE_OK);
  for (int k = 0; k < m; k++) { NEAR(c[k], 1 + 0.5 * k, 1e-12); NEAR(o[k], c[k], 1e-12); }
  CHECK(fe_sliding(s, x, 11, 2, 0.5, 1, c, o, err, sizeof err) == FE_OK);
  for (int k = 0; k < m; k++) NEAR(o[k], sqrt(c[k] * c[k] + 0.5), 1e-12);
}

int main(void) {
  T_RUN(butterworth_lowpass);
  T_RUN(butterworth_highpass);
  T_RUN(butterworth_bandpass);
  T_RUN(zero_phase);
  T_RUN(bad_designs);
  T_RUN(welch_parseval);
  T_RUN(resample_by_hand);
  T_RUN(sliding_by_hand);
  return t_done();
}
