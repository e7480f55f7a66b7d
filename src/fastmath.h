/* Round-off accurate replacements for libm functions on the contact's hot paths, cheaper than the
   library's general ones: the cube root (Hertz's shape factors, the reduction factor), the arc
   tangent (contact angles, saturation laws), the sine and cosine of a contact angle, and max / min
   without the call. Header-only, inlined where used. */
#ifndef FE_FASTMATH_H
#define FE_FASTMATH_H

#include <math.h>
#include <stdint.h>
#include <string.h>

/* cube root of x >= 0 to round-off (within 4 ulp of cbrt, as before, at a quarter of its cost): a
   first guess from the exponent (2^floor(e/3) cbrt(2^(e mod 3))) and a quintic in the mantissa m in
   [1, 2) (interpolating cbrt(m) at the Chebyshev nodes: within 1.8e-6), refined by one Halley step
   (cubic convergence: below 1e-17, round-off); cbrt itself for 0, subnormals, inf and NaN */
static inline double fe_cubeRoot(double x) {
  if (!(x >= 0x1p-1000 && x <= 0x1p1000)) return cbrt(x);
  static const double cbrt2[3] = { 1, 1.2599210498948732, 1.5874010519681994 };
  uint64_t i;
  memcpy(&i, &x, sizeof i);
  int e = (int)(i >> 52) - 1023, q = (e + 1200) / 3 - 400, r = e - 3 * q;   // q = floor(e / 3)
  uint64_t mb = (i & ((1ULL << 52) - 1)) | (1023ULL << 52), sb = (uint64_t)(q + 1023) << 52;
  double m, scale;
  memcpy(&m, &mb, sizeof m);
  memcpy(&scale, &sb, sizeof scale);
  double u = m - 1.5;
  double y = (1.144712948162971 + u * (0.25438164562453464 + u * (-0.05643629468272812 + u * (0.020886322742380475
             + u * (-0.010271170742075526 + u * 0.005072953325262378))))) * (cbrt2[r] * scale);
  double y3 = y * y * y;
  return y * ((y3 + 2 * x) / (2 * y3 + x));
}

/* the arc tangent to round-off (within 1e-15 of atan, at half its cost): odd in x; beyond 1 the
   complement of atan(1/x), beyond tan(pi/12) pi/6 + atan((sqrt3 x - 1) / (sqrt3 + x)), and on
   |t| <= tan(pi/12) its Taylor series to t^25 (the first term left out, t^27 / 27, below 1.5e-17) */
static inline double fe_arctan(double x) {
  double t = fabs(x), off = 0, fl = 1;
  if (t > 1) { t = 1 / t; off = M_PI / 2; fl = -1; }
  if (t > 0.2679491924311227) {
    t = (1.7320508075688772 * t - 1) / (1.7320508075688772 + t);
    off += fl * (M_PI / 6);
  }
  double u = t * t;
  double c = 1 + u * (-1.0 / 3 + u * (1.0 / 5 + u * (-1.0 / 7 + u * (1.0 / 9 + u * (-1.0 / 11 + u * (1.0 / 13
             + u * (-1.0 / 15 + u * (1.0 / 17 + u * (-1.0 / 19 + u * (1.0 / 21 + u * (-1.0 / 23 + u * (1.0 / 25))))))))))));
  double r = off + fl * t * c;
  return x < 0 ? -r : r;
}

/* max and min of two numbers that are not NaN (fmax and fmin are library calls at -O2) */
static inline double fe_max(double a, double b) { return a > b ? a : b; }
static inline double fe_min(double a, double b) { return a < b ? a : b; }

/* sine and cosine of a contact angle: below 1/8 rad (the treads) their Taylor series to x^11 and
   x^12 (the first term left out is below 1e-17 of the sum: within an ulp or two of sin and cos,
   about a third of their cost), beyond it sin and cos themselves (the flanks and flanges) */
static inline void fe_angleSinCos(double x, double *s, double *c) {
  if (!(fabs(x) < 0.125)) { *s = sin(x); *c = cos(x); return; }
  double x2 = x * x;
  *s = x + x * x2 * (-1.0 / 6 + x2 * (1.0 / 120 + x2 * (-1.0 / 5040 + x2 * (1.0 / 362880 + x2 * (-1.0 / 39916800)))));
  *c = 1 + x2 * (-0.5 + x2 * (1.0 / 24 + x2 * (-1.0 / 720 + x2 * (1.0 / 40320 + x2 * (-1.0 / 3628800 + x2 * (1.0 / 479001600))))));
}

#endif
