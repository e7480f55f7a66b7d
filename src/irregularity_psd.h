/* Track irregularity spectra (FRA classes 1-6, the German low/high disturbance spectra used as
   "ERRI B176"), their band variances, and the synthesis of a realisation by random-phase harmonics
   (doc/track.md §7), deterministic for a seed (own splitmix64 generator).

   Units: every PSD here is one-sided in the angular wavenumber Omega [rad/m]:
   S(Omega) [m^2/(rad/m)], variance = int S dOmega. Cross level is the height difference
   c = z_r - z_l [m]; the German cross-level angle spectrum [rad^2/(rad/m)] is converted with
   c = 2 b phi, 2b = 1.5 m. The FRA tables' cm^2 are converted to m^2 (x 1e-4). */
#ifndef FERRO_IRREGULARITY_PSD_H
#define FERRO_IRREGULARITY_PSD_H

#include <stddef.h>
#include <stdint.h>

#include "irregularity.h"

typedef enum {
  FE_PSD_FRA1 = 1, FE_PSD_FRA2, FE_PSD_FRA3, FE_PSD_FRA4, FE_PSD_FRA5, FE_PSD_FRA6,
  FE_PSD_GERMAN_LOW,      // = "ERRI-B176-low" (German A_a for alignment)
  FE_PSD_GERMAN_HIGH,     // = "ERRI-B176-high"
  FE_PSD_NSPECTRUM
} feSpectrum;

int fe_psdLookup(const char *name);      // "FRA1".."FRA6", "German-low", "ERRI-B176-low", ...; -1
const char *fe_psdName(int spectrum);

// one-sided S(Omega) [m^2/(rad/m)] of a channel (feIrrChannel); 0 for an unknown spectrum
double fe_psd(int spectrum, int channel, double omega);
// variance over [omega_min, omega_max] [m^2] by Gauss-Legendre quadrature in log Omega (relative
// accuracy ~1e-12); omega_min = 0 and omega_max = inf are integrated from 1e-9 to 1e4 rad/m
double fe_psdVariance(int spectrum, int channel, double omega_min, double omega_max);

typedef struct {
  int spectrum;           // feSpectrum
  uint64_t seed;          // the same seed gives the same realisation; each channel its own stream
  double lambda_min;      // shortest wavelength [m] (0: 3)
  double lambda_max;      // longest wavelength [m] (0: 150)
  double s0, length;      // realisation over [s0, s0 + length] [m], length > 0
  double ds;              // sampling step [m] (0: min(0.25, lambda_min / 10)); < lambda_min / 2
  double fade;            // smoothstep5 fade-in and fade-out [m] (0: none)
  double scale[FE_IRR_NCHAN];  // multiplier per channel (align, level, cross, gauge); all 0: all 1
  int cubic;              // interpolation of the samples: 1 cubic Hermite, 0 linear
} feIrrSynth;

// Synthesises r(s) = sum_j a_j cos(Omega_j (s - s0) + theta_j), a_j = sqrt(2 S(Omega_j) dOmega),
// Omega_j = j dOmega on the band, theta_j uniform, evaluated on the samples by an FFT of the
// period M ds >= max(length, 8 lambda_max). var (may be NULL) receives the discrete variance
// sum a_j^2 / 2 per channel [m^2]. Allocates.
int fe_irrSynth(feIrregularity *irr, const feIrrSynth *sy, double var[FE_IRR_NCHAN], char *err,
                 size_t errlen);

#endif
