/* Track irregularities as sampled functions of s: per-rail lateral and vertical positions, built
   from arrays or read from a text file, written back in the same format, evaluated at s without
   allocation (linear or C1 cubic interpolation; zero outside the sampled range).

   Conventions (doc/track.md): y to the left, z up, metres. Combined quantities:
     alignment a = (y_l + y_r) / 2        vertical level l = (z_l + z_r) / 2
     cross level c = z_r - z_l (the sign of the design cant: adds to it)
     gauge g = y_l - y_r (the deviation from the nominal gauge; > 0 wider)
   so y_l = a + g/2, y_r = a - g/2, z_l = l - c/2, z_r = l + c/2. */
#ifndef FERRO_IRREGULARITY_H
#define FERRO_IRREGULARITY_H

#include <stddef.h>

typedef enum { FE_IRR_ALIGN, FE_IRR_LEVEL, FE_IRR_CROSS, FE_IRR_GAUGE, FE_IRR_NCHAN } feIrrChannel;

/* Limits of an irregularity: samples of a table (rows of a file, points of a synthesis, and the
   synthesis' FFT grid), 1000 km at the usual 0.25 m; the longest wavelength synthesised. */
#define FE_IRR_SAMPLES_MAX 4000000
#define FE_IRR_LAMBDA_MAX 1000.0   /* [m] (track irregularity spectra end at 150-300 m) */
typedef enum { FE_IRR_COLS_NONE, FE_IRR_COLS_COMBINED, FE_IRR_COLS_RAILS } feIrrColumns;
typedef enum { FE_IRR_UNIT_NONE, FE_IRR_UNIT_M, FE_IRR_UNIT_MM } feIrrUnit;

typedef struct feIrregularity {
  int n;                  // samples, >= 2
  double *s;              // n abscissae [m], increasing
  double *rail;           // n x 4: y_l, y_r, z_l, z_r [m]
  double *slope;          // n x 4 derivatives d/ds for cubic interpolation; NULL: linear
  double ds;              // grid step when uniform [m] (direct index), 0 otherwise
} feIrregularity;

typedef struct {          // the irregularities at one abscissa
  double yl, yr, zl, zr;          // rail positions [m]
  double dyl, dyr, dzl, dzr;      // d/ds [-]
  double align, level, cross, gauge;   // combined [m]
} feIrrPoint;

typedef struct {          // options of the reader; NONE fields come from the file's header lines
  int columns;            // feIrrColumns: "# columns: s align level cross gauge" | "s yl yr zl zr"
  int unit;               // feIrrUnit of the irregularity columns ("# unit: mm" | "# unit: m"); s in m
  int cubic;              // 1: C1 cubic Hermite interpolation, 0: linear
  double fade;            // smoothstep5 fade-in and fade-out length at both ends [m] (0: none)
} feIrrOptions;

// From n samples: v is n x 4 in the order of columns (combined: align level cross gauge; rails:
// yl yr zl zr) [m]. Allocates. FE_OK or FE_ERROR (message names the sample, 1-based).
int fe_irrMake(feIrregularity *irr, int n, const double *s, const double *v, int columns, int cubic,
                char *err, size_t errlen);
// Text file: '#' comment lines (header directives inside them), blank lines, rows of 5 numbers.
// Errors name the file and line: bad number, too few or too many columns, non-increasing s.
int fe_irrRead(feIrregularity *irr, const char *path, const feIrrOptions *opt, char *err,
                size_t errlen);
// Writes every sample in the format fe_irrRead reads, with its header lines.
int fe_irrWrite(const feIrregularity *irr, const char *path, int columns, int unit, char *err,
                 size_t errlen);
void fe_irrFree(feIrregularity *irr);

// Irregularities at s; hint (may be NULL) is the sample interval of the previous query. No allocation.
void fe_irrAt(const feIrregularity *irr, double s, int *hint, feIrrPoint *p);

// Multiplies the samples by smoothstep5 of the distance to the nearer end over length [m].
void fe_irrFade(feIrregularity *irr, double length);
double fe_smoothstep5(double u);   // 6u^5 - 15u^4 + 10u^3 on [0, 1], clamped outside

#endif
