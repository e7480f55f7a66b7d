/* Resampling and sliding windows in distance (see signal.h): linear interpolation onto a regular
   grid of abscissae, and means or rms over windows of a given length moved by a given step (the
   2 m sliding means of EN 14363, the 100 m sliding rms of its stability criterion). */
#include <math.h>

#include "signal_proc.h"

int fe_resample(const double *s, const double *x, long n, double s0, double ds, long m, double *out,
                char *err, size_t errlen) {
  if (n < 2) return fe_fail(FE_ERROR, err, errlen, "resample: at least 2 samples needed, got %ld", n);
  if (!(ds > 0) || !isfinite(ds)) return fe_fail(FE_ERROR, err, errlen, "resample: the spacing must be > 0 m, got %g", ds);
  for (long i = 1; i < n; i++)
    if (!(s[i] > s[i - 1]))
      return fe_fail(FE_ERROR, err, errlen, "resample: the distance must increase from row to row (row %ld: %g after %g)",
                     i + 1, s[i], s[i - 1]);
  long j = 0;
  for (long k = 0; k < m; k++) {
    double q = s0 + (double)k * ds;
    while (j < n - 2 && s[j + 1] < q) j++;
    if (q < s[0] - 1e-9 * ds || q > s[n - 1] + 1e-9 * ds) { out[k] = (double)NAN; continue; }
    double u = (q - s[j]) / (s[j + 1] - s[j]);
    out[k] = x[j] + u * (x[j + 1] - x[j]);
  }
  return FE_OK;
}

long fe_slidingCount(const double *s, long n, double L, double step) {
  if (n < 1 || !(L > 0) || !(step > 0)) return 0;
  double span = s[n - 1] - s[0];
  if (span < L * (1 - 1e-9)) return 0;
  return (long)floor((span - L) / step + 1e-9) + 1;
}

int fe_sliding(const double *s, const double *x, long n, double L, double step, int rms, double *centre,
               double *out, char *err, size_t errlen) {
  if (!(L > 0) || !isfinite(L)) return fe_fail(FE_ERROR, err, errlen, "sliding: the window must be > 0 m, got %g", L);
  if (!(step > 0) || !isfinite(step)) return fe_fail(FE_ERROR, err, errlen, "sliding: the step must be > 0 m, got %g", step);
  for (long i = 1; i < n; i++)
    if (!(s[i] >= s[i - 1]))
      return fe_fail(FE_ERROR, err, errlen, "sliding: the distance must not decrease (row %ld: %g after %g)", i + 1, s[i], s[i - 1]);
  long m = fe_slidingCount(s, n, L, step), lo = 0;
  double tol = 1e-9 * L;
  for (long k = 0; k < m; k++) {
    double c = s[0] + L / 2 + (double)k * step, sum = 0;
    while (lo < n && s[lo] < c - L / 2 - tol) lo++;
    long cnt = 0;
    for (long i = lo; i < n && s[i] <= c + L / 2 + tol; i++) {
      if (isnan(x[i])) continue;
      sum += rms ? x[i] * x[i] : x[i];
      cnt++;
    }
    centre[k] = c;
    out[k] = cnt ? (rms ? sqrt(sum / (double)cnt) : sum / (double)cnt) : (double)NAN;
  }
  return FE_OK;
}
