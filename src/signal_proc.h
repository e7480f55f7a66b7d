/* Signal processing of recorded series: digital filters as cascades of second-order sections
   (Butterworth low-, high- and band-pass of any order by the bilinear transform, and the analog
   weightings of assess.h), applied forwards or forwards-backwards; resampling in distance; sliding
   means and rms over a distance window; Welch's power spectral density. Post-processing only. */
#ifndef FERRO_SIGNAL_PROC_H
#define FERRO_SIGNAL_PROC_H

#include <complex.h>
#include <stddef.h>

#include "error.h"

#define FE_MAXSOS 40      // second-order sections of a filter (a band-pass of order 40 at most)

typedef struct {          // y = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2) x
  double b0, b1, b2, a1, a2;
} feBiquad;

typedef struct {
  int nsos;               // sections in cascade
  feBiquad sos[FE_MAXSOS];
  double fs;              // sampling rate it was designed for [Hz]
} feFilter;

typedef enum { FE_LOWPASS, FE_HIGHPASS, FE_BANDPASS } feFilterKind;

// Butterworth filter of `order` (1..20) at sampling rate fs [Hz]: cut-off f1 (low, high) or the
// band [f1, f2] (band-pass; order per edge, 2*order poles), gain 1 in the pass band. Cut-offs are
// pre-warped so |H| = 1/sqrt(2) exactly at each edge
int fe_butter(feFilter *f, feFilterKind kind, int order, double f1, double f2, double fs, char *err,
              size_t errlen);
// the continuous transfer function num(s)/den(s) of one section (coefficients of s^0, s^1, s^2)
// appended to f by the bilinear transform pre-warped at fw [Hz] (0: not pre-warped)
int fe_filterAddAnalog(feFilter *f, const double num[3], const double den[3], double fw, char *err, size_t errlen);
// the frequency response at freq [Hz]
double complex fe_filterResponse(const feFilter *f, double freq);
// y = filter(x), zero initial state (y may be x)
void fe_filterApply(const feFilter *f, const double *x, double *y, long n);
// the same from the steady state of a constant input x[0], as if x had been x[0] before: a signal's
// constant part (gravity in a felt acceleration) starts no transient
void fe_filterApplyFrom(const feFilter *f, const double *x, double *y, long n);
// forwards then backwards (zero phase, gain |H|^2), the ends extended by odd reflection over
// `pad` samples (0: fe_filterPad's, at most n - 1); scratch holds n + 2 pad doubles
void fe_filterZeroPhase(const feFilter *f, const double *x, double *y, long n, long pad, double *scratch);
// the pad fe_filterZeroPhase uses for pad = 0: 3 (2 sections + 1) samples, or 8 time constants of
// the slowest pole when longer, at most n - 1
long fe_filterPad(const feFilter *f, long n);

// x sampled at s[0..n) (increasing), linearly interpolated at s0 + k ds, k = 0..m-1, into out;
// FE_ERROR when s does not increase
int fe_resample(const double *s, const double *x, long n, double s0, double ds, long m, double *out,
                char *err, size_t errlen);
// windows of length L [m] centred at c_k = s[0] + L/2 + k step (k = 0..m-1, m = fe_slidingCount):
// out_k = mean (or rms when rms != 0) of the samples with |s - c_k| <= L/2 (NaN when none); centre_k = c_k
long fe_slidingCount(const double *s, long n, double L, double step);
int fe_sliding(const double *s, const double *x, long n, double L, double step, int rms, double *centre,
               double *out, char *err, size_t errlen);

typedef enum { FE_WIN_HANN, FE_WIN_BOXCAR } feWindow;
// one-sided power spectral density of x[0..n) sampled at fs by Welch's method: segments of nseg
// samples (a power of 2, <= n), overlapping by `overlap` (0 <= overlap < 1), each with its mean
// removed if detrend, windowed; nseg/2 + 1 values at k fs/nseg into psd [unit^2/Hz]. Scaled so that
// sum(psd) fs/nseg is the mean square of a segment (Parseval). scratch: 4 nseg doubles
int fe_welch(const double *x, long n, double fs, long nseg, double overlap, feWindow win, int detrend,
             double *psd, double *scratch, char *err, size_t errlen);

#include "fft.h"   // fe_fft, fe_fftTable: declared there

#endif
