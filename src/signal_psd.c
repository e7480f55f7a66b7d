/* Spectra (see signal_proc.h): the one-sided power spectral density by
   Welch's method (averaged periodograms of overlapping windowed segments), scaled so that the
   integral of the density is the mean square of a segment (Parseval). */
#include <math.h>
#include <string.h>

#include "fft.h"
#include "signal_proc.h"

static int power_of_two(long n) { return n > 0 && (n & (n - 1)) == 0; }

static double window_value(feWindow win, long i, long n) {
  return win == FE_WIN_HANN ? 0.5 - 0.5 * cos(2 * M_PI * (double)i / (double)n) : 1;
}

int fe_welch(const double *x, long n, double fs, long nseg, double overlap, feWindow win, int detrend,
             double *psd, double *scratch, char *err, size_t errlen) {
  if (!power_of_two(nseg) || nseg < 2 || nseg > n)
    return fe_fail(FE_ERROR, err, errlen, "psd: the segment length must be a power of 2 from 2 to the %ld samples, got %ld", n, nseg);
  if (!(overlap >= 0 && overlap < 1)) return fe_fail(FE_ERROR, err, errlen, "psd: the overlap must lie in [0, 1), got %g", overlap);
  if (!(fs > 0) || !isfinite(fs)) return fe_fail(FE_ERROR, err, errlen, "psd: the sampling rate must be > 0 Hz, got %g", fs);
  long hop = nseg - (long)floor(overlap * (double)nseg + 0.5), nf = nseg / 2 + 1;
  if (hop < 1) hop = 1;
  long nsegs = (n - nseg) / hop + 1;
  double *re = scratch, *im = scratch + nseg, *w = scratch + 2 * nseg, *tw = scratch + 3 * nseg, wsum2 = 0;
  for (long i = 0; i < nseg; i++) { w[i] = window_value(win, i, nseg); wsum2 += w[i] * w[i]; }
  fe_fftTable(tw, nseg);
  memset(psd, 0, sizeof(double) * (size_t)nf);
  for (long k = 0; k < nsegs; k++) {
    const double *seg = x + k * hop;
    double mean = 0;
    if (detrend) { for (long i = 0; i < nseg; i++) mean += seg[i]; mean /= (double)nseg; }
    for (long i = 0; i < nseg; i++) { re[i] = (seg[i] - mean) * w[i]; im[i] = 0; }
    fe_fft(re, im, nseg, -1, tw);
    for (long i = 0; i < nf; i++) psd[i] += re[i] * re[i] + im[i] * im[i];
  }
  double scale = 1 / ((double)nsegs * fs * wsum2);
  for (long i = 0; i < nf; i++) psd[i] *= scale * (i == 0 || i == nseg / 2 ? 1 : 2);
  return FE_OK;
}
