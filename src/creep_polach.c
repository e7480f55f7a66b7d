/* creep_polach.c - Polach's creep force method (Polach 1999, VSD Suppl. 33:728-739, with spin; and the
   reduction factors kA, kS of Polach 2005, Wear 258:992-1000), and his falling friction law. */
#include "creep_law.h"

#include <math.h>



/* Polach's spin weight K_M(eps_M): 2|eps|/3 for small eps, -> 0 for large (pure spin, full slip) */
static double spin_weight(double em) {
  const double third = 1.0 / 3.0;   /* times 1/3 rather than over 3: the same to round-off */
  double e2 = em * em, d = (e2 - 1.0) / (e2 + 1.0), q = 1.0 - d * d;
  return fabs(em) * (d * d * 0.5 - d * d * d * third - 1.0 / 6.0) + q * sqrt(q) * third;
}

int fe_creepPolach(const feCreepInput *in, const feKalkerCoef *k, feCreepResult *out) {
  double a = in->a, b = in->b, G = in->G, Q = in->N, mu = in->mu;
  double sx = in->xi, sy = in->eta, phi = in->phi;
  double kA = in->kA > 0.0 ? in->kA : FE_POLACH_KA, kS = in->kS > 0.0 ? in->kS : FE_POLACH_KS;
  /* Kalker's linear forces (fe_creepLinear, inlined to share sqrt(ab)): Polach gives no spin
     moment, Mz is the linear one, SHE-saturated below */
  double c2 = a * b, c = sqrt(c2);
  double Fxl = -G * c2 * k->C11 * sx, Fyl = -G * c2 * (k->C22 * sy + c * k->C23 * phi);
  double Mlin = G * c2 * c * (k->C23 * sy - c * k->C33 * phi), Flin = fe_norm2(Fxl, Fyl);
  out->Fx = out->Fy = out->Mz = 0.0;
  double syc = fabs(sy + phi * a) > fabs(sy) ? sy + phi * a : sy;   /* spin-corrected lateral */
  double sc = fe_norm2(sx, syc), Qmu = Q * mu;
  if (sc == 0.0 || !(Qmu > 0.0)) return FE_CREEP_OK;
  /* the reciprocals of Qmu and sc once, multiplied where they divided (the same to round-off) */
  double iQmu = 1.0 / Qmu, isc = 1.0 / sc;
  double F = 0.0, s = syc == sy ? sc : fe_norm2(sx, sy);
  if (s > 0.0) {   /* |(C11 sx, C22 sy)| / s: the creep coefficient in the direction of the creepage */
    double cjj_sc = fe_norm2(k->C11 * sx, k->C22 * sy) * (syc == sy ? 1.0 : sc / s);
    double eps = 0.25 * G * M_PI * c2 * cjj_sc * iQmu, ea = kA * eps;
    F = Qmu * (2.0 / M_PI) * (ea / (1.0 + ea * ea) + atan(kS * eps));   /* 2/pi a constant */
  }
  double ks = 1.0 + 6.3 * (1.0 - exp(-a / b));
  double em = 8.0 / 3.0 * G * b * c * k->C23 * syc * iQmu / ks;
  double fys = -9.0 / 16.0 * a * Qmu * spin_weight(em) * ks * phi * isc;
  double Fsc = F * isc;
  out->Fx = -Fsc * sx;
  out->Fy = -Fsc * sy + fys;
  double x = Flin * iQmu;
  out->Mz = Mlin * (x < 3.0 ? 1.0 - x * (1.0 / 3.0) + x * x * (1.0 / 27.0) : 1.0 / x);
  return FE_CREEP_OK;
}

double fe_polachFriction(double mu0, double A, double B, double w) {
  return mu0 * ((1.0 - A) * exp(-B * fabs(w)) + A);
}
