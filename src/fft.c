/* fe_fft (see fft.h): the in-place radix-2 FFT, decimation in time after a bit-reversal permutation,
   with its table of twiddle factors. Used by the PSD estimate and by the irregularity synthesis. */
#include <math.h>

#include "fft.h"

void fe_fftTable(double *tw, long n) {
  for (long k = 0; k < n / 2; k++) {
    tw[k] = cos(2 * M_PI * (double)k / (double)n);
    tw[n / 2 + k] = -sin(2 * M_PI * (double)k / (double)n);
  }
}

void fe_fft(double *re, double *im, long n, int sign, const double *tw) {
  for (long i = 1, j = 0; i < n; i++) {          // bit reversal
    long bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) {
      double t = re[i]; re[i] = re[j]; re[j] = t;
      t = im[i]; im[i] = im[j]; im[j] = t;
    }
  }
  for (long len = 2; len <= n; len <<= 1) {
    long half = len / 2;
    for (long k = 0; k < half; k++) {
      double ang = sign * 2 * M_PI * (double)k / (double)len;
      double wr = tw ? tw[k * (n / len)] : cos(ang), wi = tw ? -sign * tw[n / 2 + k * (n / len)] : sin(ang);
      for (long i = k; i < n; i += len) {
        long j = i + half;
        double xr = re[j] * wr - im[j] * wi, xi = re[j] * wi + im[j] * wr;
        re[j] = re[i] - xr; im[j] = im[i] - xi;
        re[i] += xr; im[i] += xi;
      }
    }
  }
}
