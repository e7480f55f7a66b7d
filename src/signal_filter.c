/* Digital filters (see signal.h): Butterworth designs from the analog prototype's poles mapped by
   the pre-warped bilinear transform and grouped into second-order sections, analog sections
   discretised one by one, and their application forwards or forwards-backwards (zero phase). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "signal_proc.h"

static const double complex J = I;   // the imaginary unit

static int add_section(feFilter *f, feBiquad b, char *err, size_t errlen) {
  if (f->nsos >= FE_MAXSOS)
    return fe_fail(FE_ERROR, err, errlen, "filter: more than %d second-order sections", FE_MAXSOS);
  f->sos[f->nsos++] = b;
  return FE_OK;
}

static double complex section_response(const feBiquad *b, double complex w) {   // w = z^-1
  return (b->b0 + w * (b->b1 + w * b->b2)) / (1 + w * (b->a1 + w * b->a2));
}

double complex fe_filterResponse(const feFilter *f, double freq) {
  double complex w = cexp(-J * 2 * M_PI * freq / f->fs), h = 1;
  for (int k = 0; k < f->nsos; k++) h *= section_response(&f->sos[k], w);
  return h;
}

/* the section of poles p, q (a conjugate pair, two real poles, or q unused when single) with
   zeros at z = zero (+1 or -1, twice; both +1 and -1 when zero == 0), unit gain at z^-1 = wref */
static feBiquad pole_section(double complex p, double complex q, int single, int zero, double complex wref) {
  feBiquad b;
  if (single) {
    b = (feBiquad){ 1, -zero, 0, -creal(p), 0 };
  } else {
    b.a1 = -creal(p + q);
    b.a2 = creal(p * q);
    if (zero == 0) { b.b0 = 1; b.b1 = 0; b.b2 = -1; }
    else { b.b0 = 1; b.b1 = -2.0 * zero; b.b2 = 1; }
  }
  double g = cabs(section_response(&b, wref));
  b.b0 /= g; b.b1 /= g; b.b2 /= g;
  return b;
}

static double complex bilinear(double complex s, double fs) { return (2 * fs + s) / (2 * fs - s); }

/* the analog poles of the design (prototype mapped to low, high or band) in z, 2 * order at most */
static int design_poles(feFilterKind kind, int order, double w1, double w2, double fs, double complex *z) {
  int n = 0;
  for (int k = 0; k < order; k++) {
    double complex p = cexp(J * M_PI * (2.0 * k + order + 1) / (2.0 * order));
    if (kind == FE_LOWPASS) z[n++] = bilinear(w1 * p, fs);
    else if (kind == FE_HIGHPASS) z[n++] = bilinear(w1 / p, fs);
    else {
      double bw = w2 - w1, w0sq = w1 * w2;
      double complex h = p * bw / 2, r = csqrt(h * h - w0sq);
      z[n++] = bilinear(h + r, fs);
      z[n++] = bilinear(h - r, fs);
    }
  }
  return n;
}

static int check_design(feFilterKind kind, int order, double f1, double f2, double fs, char *err, size_t errlen) {
  if (!(fs > 0) || !isfinite(fs)) return fe_fail(FE_ERROR, err, errlen, "filter: the sampling rate must be > 0 Hz, got %g", fs);
  if (order < 1 || order > 20) return fe_fail(FE_ERROR, err, errlen, "filter: the order must be 1 to 20, got %d", order);
  if (!(f1 > 0 && f1 < fs / 2))
    return fe_fail(FE_ERROR, err, errlen, "filter: the cut-off must lie in (0, %g) Hz (half the sampling rate %g Hz), got %g",
                   fs / 2, fs, f1);
  if (kind == FE_BANDPASS && !(f2 > f1 && f2 < fs / 2))
    return fe_fail(FE_ERROR, err, errlen, "filter: the upper band edge must lie in (%g, %g) Hz, got %g", f1, fs / 2, f2);
  return FE_OK;
}

int fe_butter(feFilter *f, feFilterKind kind, int order, double f1, double f2, double fs, char *err,
              size_t errlen) {
  memset(f, 0, sizeof(*f));
  f->fs = fs;
  if (check_design(kind, order, f1, f2, fs, err, errlen) != FE_OK) return FE_ERROR;
  double w1 = 2 * fs * tan(M_PI * f1 / fs), w2 = kind == FE_BANDPASS ? 2 * fs * tan(M_PI * f2 / fs) : 0;
  double complex z[40];
  int n = design_poles(kind, order, w1, w2, fs, z);
  double wref_angle = kind == FE_LOWPASS ? 0 : kind == FE_HIGHPASS ? M_PI : 2 * atan(sqrt(w1 * w2) / (2 * fs));
  double complex wref = cexp(-J * wref_angle);
  int zero = kind == FE_LOWPASS ? -1 : kind == FE_HIGHPASS ? 1 : 0;
  double tol = 1e-12;
  double complex real_pending = 0;
  int have_real = 0;
  for (int i = 0; i < n; i++) {
    if (cimag(z[i]) > tol) {
      if (add_section(f, pole_section(z[i], conj(z[i]), 0, zero, wref), err, errlen) != FE_OK) return FE_ERROR;
    } else if (fabs(cimag(z[i])) <= tol) {
      if (!have_real) { real_pending = creal(z[i]); have_real = 1; continue; }
      if (add_section(f, pole_section(real_pending, creal(z[i]), 0, zero, wref), err, errlen) != FE_OK) return FE_ERROR;
      have_real = 0;
    }
  }
  if (have_real && add_section(f, pole_section(real_pending, 0, 1, zero, wref), err, errlen) != FE_OK) return FE_ERROR;
  return FE_OK;
}

int fe_filterAddAnalog(feFilter *f, const double num[3], const double den[3], double fw, char *err, size_t errlen) {
  if (!(f->fs > 0)) return fe_fail(FE_ERROR, err, errlen, "filter: the sampling rate must be set before adding sections");
  double K = 2 * f->fs;
  if (fw > 0) {
    double ww = 2 * M_PI * fw;
    K = ww / tan(ww / (2 * f->fs));
  }
  double b[3], a[3];
  if (num[2] == 0 && den[2] == 0) {          // first order: times (1 + z^-1)
    b[0] = num[0] + num[1] * K; b[1] = num[0] - num[1] * K; b[2] = 0;
    a[0] = den[0] + den[1] * K; a[1] = den[0] - den[1] * K; a[2] = 0;
  } else {                                   // second order: times (1 + z^-1)^2
    double K2 = K * K;
    b[0] = num[0] + num[1] * K + num[2] * K2; b[1] = 2 * (num[0] - num[2] * K2); b[2] = num[0] - num[1] * K + num[2] * K2;
    a[0] = den[0] + den[1] * K + den[2] * K2; a[1] = 2 * (den[0] - den[2] * K2); a[2] = den[0] - den[1] * K + den[2] * K2;
  }
  if (a[0] == 0) return fe_fail(FE_ERROR, err, errlen, "filter: the analog section has no finite discretisation");
  return add_section(f, (feBiquad){ b[0] / a[0], b[1] / a[0], b[2] / a[0], a[1] / a[0], a[2] / a[0] }, err, errlen);
}

/* forwards through every section; the states start at the steady state of a constant input x0 */
static void apply_from(const feFilter *f, const double *x, double *y, long n, double x0) {
  if (y != x) memcpy(y, x, sizeof(double) * (size_t)n);
  double u = x0;
  for (int k = 0; k < f->nsos; k++) {
    const feBiquad *b = &f->sos[k];
    double den = 1 + b->a1 + b->a2, g = fabs(den) > 1e-300 ? (b->b0 + b->b1 + b->b2) / den : 0;
    double z2 = (b->b2 - b->a2 * g) * u, z1 = (b->b1 - b->a1 * g) * u + z2;
    for (long i = 0; i < n; i++) {
      double in = y[i], out = b->b0 * in + z1;
      z1 = b->b1 * in - b->a1 * out + z2;
      z2 = b->b2 * in - b->a2 * out;
      y[i] = out;
    }
    u *= g;
  }
}

void fe_filterApply(const feFilter *f, const double *x, double *y, long n) {
  apply_from(f, x, y, n, 0);
}

void fe_filterApplyFrom(const feFilter *f, const double *x, double *y, long n) {
  if (n > 0) apply_from(f, x, y, n, x[0]);
}

/* the largest pole radius of a section: roots of z^2 + a1 z + a2 */
static double pole_radius(const feBiquad *b) {
  double disc = b->a1 * b->a1 - 4 * b->a2;
  if (disc < 0) return sqrt(b->a2);
  return fmax(fabs(-b->a1 + sqrt(disc)), fabs(-b->a1 - sqrt(disc))) / 2;
}

long fe_filterPad(const feFilter *f, long n) {
  double r = 0;
  for (int k = 0; k < f->nsos; k++) r = fmax(r, pole_radius(&f->sos[k]));
  double decay = r > 0 && r < 1 ? 8 / -log(r) : 0;   // 8 time constants of the slowest pole
  long pad = 3 * (2 * (long)f->nsos + 1);
  if (decay > (double)pad) pad = decay < 1e9 ? (long)ceil(decay) : 1000000000L;
  return pad < n - 1 ? pad : (n > 1 ? n - 1 : 0);
}

static void reverse(double *x, long n) {
  for (long i = 0, j = n - 1; i < j; i++, j--) { double t = x[i]; x[i] = x[j]; x[j] = t; }
}

void fe_filterZeroPhase(const feFilter *f, const double *x, double *y, long n, long pad, double *scratch) {
  if (n <= 0) return;
  if (pad <= 0 || pad > n - 1) pad = fe_filterPad(f, n);
  double *e = scratch;
  long m = n + 2 * pad;
  for (long i = 0; i < pad; i++) {
    e[pad - 1 - i] = 2 * x[0] - x[i + 1];
    e[pad + n + i] = 2 * x[n - 1] - x[n - 2 - i];
  }
  memcpy(e + pad, x, sizeof(double) * (size_t)n);
  apply_from(f, e, e, m, e[0]);
  reverse(e, m);
  apply_from(f, e, e, m, e[0]);
  reverse(e, m);
  memmove(y, e + pad, sizeof(double) * (size_t)n);
}
