/* creep_kalker.c - Kalker's linear theory: the creep coefficients C11, C22, C23, C33 as functions of
   a/b and nu (Kalker 1990, Table E.3; C33 as given in doc/reference), and the linear creep forces. */
#include "creep_law.h"

#include <math.h>


/* rows: a/b = 0.1 ... 1.0, then b/a = 0.9 ... 0.1; per coefficient C11, C22, C23, C33 the values at
   nu = 0, 0.25, 0.5. C11-C23: Kalker's Table E.3; C33: doc/reference 2.2 (from memory of the same
   table, confirmed by CONTACT runs within 2-6 %). */
static const double TAB[19][4][3] = {
  {{2.51, 3.31, 4.85}, {2.51, 2.52, 2.53}, {.334, .473, .731}, {6.42, 8.28, 11.7}},
  {{2.59, 3.37, 4.81}, {2.59, 2.63, 2.66}, {.483, .603, .809}, {3.46, 4.27, 5.66}},
  {{2.68, 3.44, 4.80}, {2.68, 2.75, 2.81}, {.607, .715, .889}, {2.49, 2.96, 3.72}},
  {{2.78, 3.53, 4.82}, {2.78, 2.88, 2.98}, {.720, .823, .977}, {2.02, 2.32, 2.77}},
  {{2.88, 3.62, 4.83}, {2.88, 3.01, 3.14}, {.827, .929, 1.07}, {1.74, 1.93, 2.22}},
  {{2.98, 3.72, 4.91}, {2.98, 3.14, 3.31}, {.930, 1.03, 1.18}, {1.56, 1.68, 1.86}},
  {{3.09, 3.81, 4.97}, {3.09, 3.28, 3.48}, {1.03, 1.14, 1.29}, {1.43, 1.50, 1.60}},
  {{3.19, 3.91, 5.05}, {3.19, 3.41, 3.65}, {1.13, 1.25, 1.40}, {1.34, 1.37, 1.42}},
  {{3.29, 4.01, 5.12}, {3.29, 3.54, 3.82}, {1.23, 1.36, 1.51}, {1.27, 1.27, 1.27}},
  {{3.40, 4.12, 5.20}, {3.40, 3.67, 3.98}, {1.33, 1.47, 1.63}, {1.21, 1.19, 1.16}},
  {{3.51, 4.22, 5.30}, {3.51, 3.81, 4.16}, {1.44, 1.59, 1.77}, {1.16, 1.11, 1.06}},
  {{3.65, 4.36, 5.42}, {3.65, 3.99, 4.39}, {1.58, 1.75, 1.94}, {1.10, 1.04, .954}},
  {{3.82, 4.54, 5.58}, {3.82, 4.21, 4.67}, {1.76, 1.95, 2.18}, {1.05, .965, .852}},
  {{4.06, 4.78, 5.80}, {4.06, 4.50, 5.04}, {2.01, 2.23, 2.50}, {1.01, .892, .751}},
  {{4.37, 5.10, 6.11}, {4.37, 4.90, 5.56}, {2.35, 2.62, 2.96}, {.958, .819, .650}},
  {{4.84, 5.57, 6.57}, {4.84, 5.48, 6.31}, {2.88, 3.24, 3.70}, {.912, .747, .549}},
  {{5.57, 6.34, 7.34}, {5.57, 6.40, 7.51}, {3.79, 4.32, 5.01}, {.868, .674, .446}},
  {{6.96, 7.78, 8.82}, {6.96, 8.14, 9.79}, {5.72, 6.63, 7.89}, {.828, .601, .341}},
  {{10.7, 11.7, 12.9}, {10.7, 12.8, 16.0}, {12.2, 14.6, 18.0}, {.795, .526, .228}},
};

/* CONTACT's rule: 1/C quadratic in nu through the nu = 0, 1/4, 1/2 columns */
static double at_nu(const double c[3], double nu) {
  double r = 8.0 * (nu - 0.25) * (nu - 0.5) / c[0] - 16.0 * nu * (nu - 0.5) / c[1] +
             8.0 * nu * (nu - 0.25) / c[2];
  return 1.0 / r;
}

/* factor making each coefficient smooth (nearly linear) in g: the g -> 0 power laws removed */
static void scale(int wide, double g, double s[4]) {
  if (wide) { s[0] = 1; s[1] = 1; s[2] = 1 / sqrt(g); s[3] = g; }   /* a < b */
  else { s[0] = g; s[1] = g; s[2] = g * sqrt(g); s[3] = 1; }         /* a > b */
}

/* table value at node i (g = 0.1 (i+1)) of branch wide (a <= b) or long (a > b) */
static void node(int wide, int i, double nu, double c[4]) {
  const double (*row)[3] = TAB[wide ? i : 18 - i];
  for (int k = 0; k < 4; k++) c[k] = at_nu(row[k], nu);
}

/* 4-point Lagrange interpolation of the scaled coefficients in g in [0.1, 1] */
static void table(int wide, double g, double nu, double c[4]) {
  double t = (g - 0.1) * 10.0, s[4], v[4] = {0, 0, 0, 0};
  int i = (int)t;
  if (i < 1) i = 1;
  if (i > 7) i = 7;
  double u = t - i, w[4] = {-u * (u - 1) * (u - 2) / 6, (u + 1) * (u - 1) * (u - 2) / 2,
                            -(u + 1) * u * (u - 2) / 2, (u + 1) * u * (u - 1) / 6};
  for (int j = 0; j < 4; j++) {
    double cn[4];
    node(wide, i - 1 + j, nu, cn);
    scale(wide, 0.1 * (i + j), s);
    for (int k = 0; k < 4; k++) v[k] += w[j] * cn[k] * s[k];
  }
  scale(wide, g, s);
  for (int k = 0; k < 4; k++) c[k] = v[k] / s[k];
}

/* Kalker's asymptotes for g -> 0 (C33: pi^2/(16(1-nu)g) for a << b, held constant for a >> b) */
static void asymptote(int wide, double g, double nu, const double c01[4], double c[4]) {
  if (wide) {
    c[0] = M_PI * M_PI / (4 * (1 - nu));
    c[1] = M_PI * M_PI / 4;
    c[2] = M_PI * sqrt(g) / (3 * (1 - nu)) * (1 + nu * (log(16 / g) - 5));
    c[3] = M_PI * M_PI / (16 * (1 - nu) * g);
  } else {
    double L = log(16 / (g * g)), ln4 = log(4.0);
    c[0] = 2 * M_PI / ((L - 2 * nu) * g) * (1 + (3 - ln4) / (L - 2 * nu));
    c[1] = 2 * M_PI / g * (1 + (1 - nu) * (3 - ln4) / ((1 - nu) * L + 2 * nu)) / ((1 - nu) * L + 2 * nu);
    c[2] = 2 * M_PI / (3 * g * sqrt(g) * ((1 - nu) * L - 2 + 4 * nu));
    c[3] = c01 ? c01[3] : 0;
  }
}

int fe_kalkerCoef(double aob, double nu, feKalkerCoef *kc) {
  if (!(aob > 0.0) || !isfinite(aob) || !(nu >= 0.0 && nu <= 0.5)) return FE_CREEP_EINPUT;
  int wide = aob <= 1.0;
  double g = wide ? aob : 1.0 / aob, c[4];
  if (g >= 0.1) {
    table(wide, g, nu, c);
  } else {
    /* asymptote, scaled to meet the table at g = 0.1 and relaxed to the pure asymptote as g -> 0 */
    double t01[4], a01[4], ag[4];
    node(wide, 0, nu, t01);
    asymptote(wide, 0.1, nu, t01, a01);
    asymptote(wide, g, nu, t01, ag);
    for (int k = 0; k < 4; k++) c[k] = ag[k] * (1 + (t01[k] / a01[k] - 1) * g / 0.1);
  }
  kc->C11 = c[0];
  kc->C22 = c[1];
  kc->C23 = c[2];
  kc->C33 = c[3];
  return FE_CREEP_OK;
}

int fe_creepLinear(const feCreepInput *in, const feKalkerCoef *k, feCreepResult *out) {
  double c2 = in->a * in->b, c = sqrt(c2), G = in->G;
  out->Fx = -G * c2 * k->C11 * in->xi;
  out->Fy = -G * c2 * (k->C22 * in->eta + c * k->C23 * in->phi);
  out->Mz = G * c2 * c * (k->C23 * in->eta - c * k->C33 * in->phi);
  return FE_CREEP_OK;
}
