/* contact_hertz.c - Hertz normal contact problem: complete elliptic integrals by the AGM, the axis
   ratio solved from the curvature ratio (regula falsi, Illinois variant, on logarithms), the exact
   force- and approach-driven solutions and their table-based fast path. Formulas as in
   doc/contact_mechanics.md (after CONTACT's hzcalc3d and Johnson, Contact Mechanics, ch. 4). */
#include "contact_hertz.h"

#include <math.h>

static const double G_MIN = 1e-7;   /* smallest semi-axis ratio the solver searches */

void fe_ellipKebd(double g, double *K, double *E, double *B, double *D) {
  /* AGM a_n, b_n from (1, g); e_n = (a_n - b_n)/(1 - g) kept directly so that nothing cancels
     near g = 1; K - E = K sum_{n>=0} 2^(n-1) c_n^2, c_0 = k, c_n = (a_{n-1} - b_{n-1})/2 */
  double a = 1.0, b = g, d0 = 1.0 - g, e = 1.0, w = 1.0, sum = 0.0;
  for (int n = 0; n < 60; n++) {
    sum += w * e * e;
    if (d0 * e <= 1e-16 * a) break;   /* a_n - b_n negligible: both AGM and sum converged */
    double sa = sqrt(a), sb = sqrt(b), an = 0.5 * (a + b);
    e = d0 * e * e / (2.0 * (sa + sb) * (sa + sb));
    b = sa * sb;
    a = an;
    w *= 2.0;
  }
  double kK = M_PI / (2.0 * a);
  double dD = kK * (0.5 + d0 / (4.0 * (1.0 + g)) * sum);
  double bB = kK - dD;
  if (K) *K = kK;
  if (E) *E = bB + g * g * dD;
  if (B) *B = bB;
  if (D) *D = dD;
}

double fe_hertzRatio(double g) {
  double bB, dD;
  fe_ellipKebd(g, 0, 0, &bB, &dD);
  return g * g * dD / bB;
}

int fe_hertzAxisRatio(double r, double *g) {
  if (!(r >= FE_HERTZ_RMIN)) return FE_HERTZ_ESLENDER;
  if (r >= 1.0) { *g = 1.0; return FE_HERTZ_OK; }
  /* f(u) = ln r(e^u) - ln r is increasing and nearly linear in u = ln g: Illinois regula falsi */
  double lr = log(r), ulo = log(G_MIN), uhi = 0.0;
  double flo = log(fe_hertzRatio(G_MIN)) - lr, fhi = -lr;
  if (flo > 0.0) return FE_HERTZ_ESLENDER;
  int side = 0;
  double u = uhi;
  for (int it = 0; it < 200 && uhi - ulo > 1e-15; it++) {
    u = uhi - fhi * (uhi - ulo) / (fhi - flo);
    double f = log(fe_hertzRatio(exp(u))) - lr;
    if (f == 0.0) break;
    if (f < 0.0) {
      ulo = u; flo = f;
      if (side == -1) fhi *= 0.5;
      side = -1;
    } else {
      uhi = u; fhi = f;
      if (side == 1) flo *= 0.5;
      side = 1;
    }
  }
  *g = exp(u);
  return FE_HERTZ_OK;
}

int fe_hertzCurvatures(double kwx, double kwy, double krx, double kry, double *A, double *B) {
  *A = 0.5 * (kwx + krx);
  *B = 0.5 * (kwy + kry);
  if (!(*A > 0.0) || !(*B > 0.0) || !isfinite(*A + *B)) return FE_HERTZ_ECURV;
  return FE_HERTZ_OK;
}

double fe_hertzWheelCurvature(double Rw, double gamma) { return cos(gamma) / Rw; }

double fe_hertzEstar(double E1, double nu1, double E2, double nu2) {
  return 1.0 / ((1.0 - nu1 * nu1) / E1 + (1.0 - nu2 * nu2) / E2);
}

static int check(double A, double B, double Estar) {
  if (!(A > 0.0) || !(B > 0.0) || !isfinite(A + B)) return FE_HERTZ_ECURV;
  if (!(Estar > 0.0) || !isfinite(Estar)) return FE_HERTZ_EMAT;
  return FE_HERTZ_OK;
}

static void clear(feHertz *h, double A, double B) {
  *h = (feHertz){0};
  h->A = A;
  h->B = B;
  h->g = 1.0;
}

/* semi-axes from c and sqrt(g): the major axis lies along the direction of the smaller curvature */
static void axes(feHertz *h, double c, double sg, double N, double delta) {
  h->c = c;
  if (h->A <= h->B) { h->a = c / sg; h->b = c * sg; }
  else { h->a = c * sg; h->b = c / sg; }
  h->N = N;
  h->delta = delta;
  h->p0 = 3.0 * N / (2.0 * M_PI * c * c);
  h->kn = 1.5 * N / delta;
}

static int shape(double A, double B, feHertz *h) {
  double r = A < B ? A / B : B / A;
  int st = fe_hertzAxisRatio(r, &h->g);
  if (st) return st;
  fe_ellipKebd(h->g, &h->K, &h->E, 0, 0);
  return FE_HERTZ_OK;
}

int fe_hertzMn(double A, double B, double *m, double *n) {
  feHertz h;
  int st = check(A, B, 1.0);
  if (st) return st;
  clear(&h, A, B);
  if ((st = shape(A, B, &h))) return st;
  *m = cbrt(2.0 * h.E / (M_PI * h.g * h.g));
  *n = *m * h.g;
  return FE_HERTZ_OK;
}

int fe_hertzForce(double A, double B, double Estar, double N, feHertz *h) {
  int st = check(A, B, Estar);
  clear(h, A, B);
  if (st || (st = shape(A, B, h))) return st;
  if (!(N > 0.0)) return FE_HERTZ_NOCONTACT;
  double sg = sqrt(h->g), s = A + B;
  double c = cbrt(3.0 * N * h->E / (2.0 * M_PI * Estar * s * sg));
  axes(h, c, sg, N, c * c * h->g * s * h->K / h->E);
  return FE_HERTZ_OK;
}

int fe_hertzApproach(double A, double B, double Estar, double delta, feHertz *h) {
  int st = check(A, B, Estar);
  clear(h, A, B);
  if (st || (st = shape(A, B, h))) return st;
  if (!(delta > 0.0)) return FE_HERTZ_NOCONTACT;
  double sg = sqrt(h->g), s = A + B;
  double c = sqrt(delta * h->E / (h->g * s * h->K));
  axes(h, c, sg, 2.0 * M_PI / 3.0 * Estar * s * c * c * c * sg / h->E, delta);
  return FE_HERTZ_OK;
}

void fe_hertzTableInit(feHertzTable *t) {
  t->s0 = log(FE_HERTZ_TAB_RMIN);
  double ds = -t->s0 / (FE_HERTZ_NTAB - 1);
  t->ds_inv = 1.0 / ds;
  for (int i = 0; i < FE_HERTZ_NTAB; i++) {
    double r = i == FE_HERTZ_NTAB - 1 ? 1.0 : exp(t->s0 + i * ds), g, K, E;
    fe_hertzAxisRatio(r, &g);
    fe_ellipKebd(g, &K, &E, 0, 0);
    t->sg[i] = sqrt(g);
    t->fc[i] = cbrt(E / t->sg[i]);
    t->fd[i] = g * K / E;
    t->fn[i] = t->sg[i] / E;
  }
}

/* cubic (4-point Lagrange) interpolation of the four tables at s; returns 0 outside the table */
static int lookup(const feHertzTable *t, double A, double B, double v[4]) {
  double s = log(A < B ? A / B : B / A), x = (s - t->s0) * t->ds_inv;
  if (!(x >= 0.0)) return 0;
  int i = (int)x;
  if (i < 1) i = 1;
  if (i > FE_HERTZ_NTAB - 3) i = FE_HERTZ_NTAB - 3;
  double u = x - i, up = u + 1.0, um = u - 1.0, um2 = u - 2.0;
  double w0 = -u * um * um2 / 6.0, w1 = up * um * um2 / 2.0;
  double w2 = -up * u * um2 / 2.0, w3 = up * u * um / 6.0;
  const double *col[4] = {t->sg, t->fc, t->fd, t->fn};
  for (int k = 0; k < 4; k++) {
    const double *p = col[k] + i - 1;
    v[k] = w0 * p[0] + w1 * p[1] + w2 * p[2] + w3 * p[3];
  }
  return 1;
}

int fe_hertzForceTab(const feHertzTable *t, double A, double B, double Estar, double N, feHertz *h) {
  double v[4];
  int st = check(A, B, Estar);
  if (st || !lookup(t, A, B, v)) return fe_hertzForce(A, B, Estar, N, h);
  clear(h, A, B);
  h->g = v[0] * v[0];
  h->K = h->E = NAN;   /* not tabulated */
  if (!(N > 0.0)) return FE_HERTZ_NOCONTACT;
  double s = A + B, c = v[1] * cbrt(3.0 * N / (2.0 * M_PI * Estar * s));
  axes(h, c, v[0], N, c * c * s * v[2]);
  return FE_HERTZ_OK;
}

int fe_hertzApproachTab(const feHertzTable *t, double A, double B, double Estar, double delta,
                          feHertz *h) {
  double v[4];
  int st = check(A, B, Estar);
  if (st || !lookup(t, A, B, v)) return fe_hertzApproach(A, B, Estar, delta, h);
  clear(h, A, B);
  h->g = v[0] * v[0];
  h->K = h->E = NAN;
  if (!(delta > 0.0)) return FE_HERTZ_NOCONTACT;
  double s = A + B, c = sqrt(delta / (s * v[2]));
  axes(h, c, v[0], 2.0 * M_PI / 3.0 * Estar * s * c * c * c * v[3], delta);
  return FE_HERTZ_OK;
}

int fe_hertzUnitTab(const feHertzTable *t, double A, double B, double Estar, double *a1, double *b1,
                    double *K1) {
  if (check(A, B, Estar)) return 0;
  double s = log(A < B ? A / B : B / A), x = (s - t->s0) * t->ds_inv;   /* as lookup(), columns sg, fd, fn */
  if (!(x >= 0.0)) return 0;
  int i = (int)x;
  if (i < 1) i = 1;
  if (i > FE_HERTZ_NTAB - 3) i = FE_HERTZ_NTAB - 3;
  double u = x - i, up = u + 1.0, um = u - 1.0, um2 = u - 2.0;
  double w0 = -u * um * um2 / 6.0, w1 = up * um * um2 / 2.0;
  double w2 = -up * u * um2 / 2.0, w3 = up * u * um / 6.0;
  const double *g = t->sg + i - 1, *d = t->fd + i - 1, *n = t->fn + i - 1;
  double sg = w0 * g[0] + w1 * g[1] + w2 * g[2] + w3 * g[3];
  double fd = w0 * d[0] + w1 * d[1] + w2 * d[2] + w3 * d[3];
  double fn = w0 * n[0] + w1 * n[1] + w2 * n[2] + w3 * n[3];
  double sum = A + B, c = sqrt(1.0 / (sum * fd));
  if (A <= B) { *a1 = c / sg; *b1 = c * sg; }
  else { *a1 = c * sg; *b1 = c / sg; }
  *K1 = 2.0 * M_PI / 3.0 * Estar * sum * c * c * c * fn;
  return 1;
}

const char *fe_hertzStrerror(int status) {
  switch (status) {
  case FE_HERTZ_OK: return "ok";
  case FE_HERTZ_NOCONTACT: return "no contact (normal force or approach not positive)";
  case FE_HERTZ_ECURV: return "combined curvatures A and B must both be positive";
  case FE_HERTZ_EMAT: return "combined modulus E* must be positive";
  case FE_HERTZ_ESLENDER: return "contact ellipse too slender (curvature ratio below 1e-10)";
  default: return "unknown Hertz status";
  }
}
