/* Irregularity spectra, band variances and random-phase synthesis (irregularity_psd.h): the FRA and
   German formulas of doc/track.md §7, a splitmix64 generator, the harmonic sum evaluated on the
   sampling grid by the FFT of fft.c. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "error.h"
#include "fft.h"
#include "irregularity_psd.h"
#include "model.h"
#include "quadrature.h"

#define fail(...) fe_fail(FE_ERROR, __VA_ARGS__)

/* ---- spectra ---- */

static const struct { double Av, Aa, Os, Oc; } fra[6] = {   // A in cm^2 rad/m, Omega in rad/m
  { 1.2107, 3.3634, 0.6046, 0.8245 }, { 1.0181, 1.2107, 0.9308, 0.8245 },
  { 0.6816, 0.4128, 0.8520, 0.8245 }, { 0.5376, 0.3027, 1.1312, 0.8245 },
  { 0.2095, 0.0762, 0.8209, 0.8245 }, { 0.0339, 0.0339, 0.4380, 0.8245 },
};
static const double fra_k = 0.25;

static const struct { double Aa, Av, Ag; } german[2] = {     // A in m rad: low, high
  { 2.119e-7, 4.032e-7, 0.532e-7 }, { 6.125e-7, 10.80e-7, 1.032e-7 },
};
static const double ger_Oc = 0.8246, ger_Or = 0.0206, ger_Os = 0.4380, ger_b = 0.75;

static double psd_fra(int cls, int channel, double w) {
  double Oc2 = fra[cls].Oc * fra[cls].Oc, w2 = w * w, S;
  switch (channel) {
  case FE_IRR_ALIGN: S = fra_k * fra[cls].Aa * Oc2 / (w2 * (w2 + Oc2)); break;
  case FE_IRR_LEVEL: S = fra_k * fra[cls].Av * Oc2 / (w2 * (w2 + Oc2)); break;
  default: S = 4 * fra_k * fra[cls].Av * Oc2 / ((w2 + Oc2) * (w2 + fra[cls].Os * fra[cls].Os));
  }
  return 1e-4 * S;   // cm^2 -> m^2
}

static double psd_german(int level, int channel, double w) {
  double Oc2 = ger_Oc * ger_Oc, w2 = w * w, d = (w2 + ger_Or * ger_Or) * (w2 + Oc2);
  double ds = d * (w2 + ger_Os * ger_Os);
  switch (channel) {
  case FE_IRR_ALIGN: return german[level].Aa * Oc2 / d;
  case FE_IRR_LEVEL: return german[level].Av * Oc2 / d;
  case FE_IRR_CROSS:  // angle spectrum (A_v / b^2) ... times (2b)^2 for the height difference
    return german[level].Av / (ger_b * ger_b) * Oc2 * w2 / ds * (4 * ger_b * ger_b);
  default: return german[level].Ag * Oc2 * w2 / ds;
  }
}

double fe_psd(int spectrum, int channel, double omega) {
  if (channel < 0 || channel >= FE_IRR_NCHAN || !(omega > 0)) return 0;
  if (spectrum >= FE_PSD_FRA1 && spectrum <= FE_PSD_FRA6)
    return psd_fra(spectrum - FE_PSD_FRA1, channel, omega);
  if (spectrum == FE_PSD_GERMAN_LOW || spectrum == FE_PSD_GERMAN_HIGH)
    return psd_german(spectrum - FE_PSD_GERMAN_LOW, channel, omega);
  return 0;
}

double fe_psdVariance(int spectrum, int channel, double omega_min, double omega_max) {
  double a = log(fmax(omega_min, 1e-9)), b = log(fmin(omega_max, 1e4));
  if (!(b > a)) return 0;
  int np = (int)ceil((b - a) / 0.05);
  double h = (b - a) / np, sum = 0;
  for (int i = 0; i < np; i++) {
    double m = a + (i + 0.5) * h;
    for (int j = 0; j < 4; j++)
      for (int sg = -1; sg <= 1; sg += 2) {
        double w = exp(m + sg * 0.5 * h * feu_gl8_x[j]);
        sum += feu_gl8_w[j] * fe_psd(spectrum, channel, w) * w;
      }
  }
  return 0.5 * h * sum;
}

static const char *const names[FE_PSD_NSPECTRUM] = {
  NULL, "FRA1", "FRA2", "FRA3", "FRA4", "FRA5", "FRA6", "ERRI-B176-low", "ERRI-B176-high",
};

int fe_psdLookup(const char *name) {
  if (!name) return -1;
  for (int i = 1; i < FE_PSD_NSPECTRUM; i++)
    if (!strcasecmp(name, names[i])) return i;
  if (!strncasecmp(name, "FRA-", 4) && name[4] >= '1' && name[4] <= '6' && !name[5])
    return FE_PSD_FRA1 + name[4] - '1';
  if (!strcasecmp(name, "German-low")) return FE_PSD_GERMAN_LOW;
  if (!strcasecmp(name, "German-high")) return FE_PSD_GERMAN_HIGH;
  return -1;
}

const char *fe_psdName(int spectrum) {
  return spectrum > 0 && spectrum < FE_PSD_NSPECTRUM ? names[spectrum] : "unknown";
}

/* ---- synthesis ---- */

static uint64_t splitmix64(uint64_t *x) {
  uint64_t z = (*x += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

static double uniform01(uint64_t *x) {
  return (double)(splitmix64(x) >> 11) * 0x1.0p-53;
}

static int check_synth(const feIrrSynth *sy, double lmin, double lmax, double ds, char *err,
                       size_t errlen) {
  if (sy->spectrum < FE_PSD_FRA1 || sy->spectrum >= FE_PSD_NSPECTRUM)
    return fail(err, errlen, "irregularity synthesis: unknown spectrum %d", sy->spectrum);
  if (!(sy->length > 0) || !isfinite(sy->length) || !isfinite(sy->s0))
    return fail(err, errlen, "irregularity synthesis: length = %g m must be > 0", sy->length);
  if (!(lmin > 0) || !(lmax > lmin) || !isfinite(lmax))
    return fail(err, errlen, "irregularity synthesis: wavelength band %g-%g m is empty", lmin, lmax);
  if (!(ds > 0) || !(ds < lmin / 2))
    return fail(err, errlen, "irregularity synthesis: ds = %g m must be below lambda_min / 2 = %g m",
                ds, lmin / 2);
  if (lmax > FE_IRR_LAMBDA_MAX)
    return fail(err, errlen, "irregularity synthesis: lambda_max = %g m, at most %g m", lmax, FE_IRR_LAMBDA_MAX);
  if (sy->length / ds + 1 > FE_IRR_SAMPLES_MAX)
    return fail(err, errlen, "irregularity synthesis: length %g m at ds = %g m is %.4g samples, at most %d "
                "(a shorter length or a coarser step)", sy->length, ds, sy->length / ds + 1, FE_IRR_SAMPLES_MAX);
  if (8 * lmax / ds > FE_IRR_SAMPLES_MAX)
    return fail(err, errlen, "irregularity synthesis: lambda_max = %g m at ds = %g m needs %.4g samples, at most %d",
                lmax, ds, 8 * lmax / ds, FE_IRR_SAMPLES_MAX);
  return FE_OK;
}

/* one channel: harmonic amplitudes and phases on the FFT grid, summed; returns the discrete variance */
static double synth_channel(const feIrrSynth *sy, int c, double scale, int M, double dw, int j0,
                            int j1, double *re, double *im, const double *tw) {
  uint64_t st = sy->seed ^ (0x6A09E667F3BCC909ull * (uint64_t)(c + 1));
  splitmix64(&st);
  memset(re, 0, (size_t)M * sizeof *re);
  memset(im, 0, (size_t)M * sizeof *im);
  double var = 0;
  for (int j = j0; j <= j1; j++) {
    double a = scale * sqrt(2 * fe_psd(sy->spectrum, c, j * dw) * dw), th = 2 * M_PI * uniform01(&st);
    re[j] = a * cos(th);
    im[j] = a * sin(th);
    var += 0.5 * a * a;
  }
  fe_fft(re, im, M, +1, tw);
  return var;
}

int fe_irrSynth(feIrregularity *irr, const feIrrSynth *sy, double var[FE_IRR_NCHAN], char *err,
                 size_t errlen) {
  memset(irr, 0, sizeof *irr);
  double lmin = sy->lambda_min > 0 ? sy->lambda_min : 3, lmax = sy->lambda_max > 0 ? sy->lambda_max : 150;
  double ds = sy->ds > 0 ? sy->ds : fmin(0.25, lmin / 10);
  if (check_synth(sy, lmin, lmax, ds, err, errlen)) return FE_ERROR;
  int n = (int)floor(sy->length / ds + 1e-9) + 1, M = 2;
  while (M < n || M * ds < 8 * lmax) M *= 2;
  double dw = 2 * M_PI / (M * ds);
  int j0 = (int)ceil(2 * M_PI / lmax / dw), j1 = (int)floor(2 * M_PI / lmin / dw);
  if (j1 > M / 2 - 1) j1 = M / 2 - 1;
  double *s = malloc((size_t)n * sizeof *s), *v = malloc((size_t)n * 4 * sizeof *v);
  double *re = malloc((size_t)M * sizeof *re), *im = malloc((size_t)M * sizeof *im);
  double *tw = malloc((size_t)M * sizeof *tw);
  int st = FE_OK;
  if (!s || !v || !re || !im || !tw) {
    st = fail(err, errlen, "irregularity synthesis: out of memory");
  } else {
    fe_fftTable(tw, M);
    int any = 0;
    for (int c = 0; c < FE_IRR_NCHAN; c++) any |= sy->scale[c] != 0;
    for (int c = 0; c < FE_IRR_NCHAN; c++) {
      double vc = synth_channel(sy, c, any ? sy->scale[c] : 1, M, dw, j0, j1, re, im, tw);
      if (var) var[c] = vc;
      for (int k = 0; k < n; k++) v[4 * k + c] = re[k];
    }
    for (int k = 0; k < n; k++) s[k] = sy->s0 + k * ds;
    st = fe_irrMake(irr, n, s, v, FE_IRR_COLS_COMBINED, sy->cubic, err, errlen);
    if (st == FE_OK) fe_irrFade(irr, sy->fade);
  }
  free(s); free(v); free(re); free(im); free(tw);
  return st;
}
