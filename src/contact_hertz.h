/* contact_hertz.h - Hertz normal contact problem for the wheel-rail ellipse: elliptic integrals by the
   arithmetic-geometric mean, axis ratio from the curvature ratio, semi-axes / approach / peak pressure
   from the normal force or from the approach, and a tabulated fast path for per-step use. SI units. */
#ifndef FERRO_CONTACT_HERTZ_H
#define FERRO_CONTACT_HERTZ_H

/* status codes: 0 = contact, 1 = no contact (N <= 0 or delta <= 0: outputs zero), < 0 = error */
#define FE_HERTZ_OK          0
#define FE_HERTZ_NOCONTACT   1
#define FE_HERTZ_ECURV     (-1)   /* A <= 0, B <= 0 or A + B <= 0 (or not finite) */
#define FE_HERTZ_EMAT      (-2)   /* E* <= 0 or not finite */
#define FE_HERTZ_ESLENDER  (-3)   /* curvature ratio below FE_HERTZ_RMIN: ellipse too slender */

#define FE_HERTZ_RMIN   1e-10     /* smallest curvature ratio min(A,B)/max(A,B) accepted */
#define FE_HERTZ_NTAB   257       /* nodes of the fast-path table */
#define FE_HERTZ_TAB_RMIN 1e-6    /* table covers min(A,B)/max(A,B) in [FE_HERTZ_TAB_RMIN, 1] */

typedef struct {
  double A, B;      /* combined curvatures, rolling (x) / lateral (y) direction [1/m] */
  double g;         /* minor / major semi-axis ratio, <= 1 [-] */
  double K, E;      /* complete elliptic integrals K(k), E(k), k^2 = 1 - g^2 [-] */
  double a, b;      /* semi-axes, rolling (x) / lateral (y) [m] */
  double c;         /* sqrt(a b) [m] */
  double N;         /* normal force [N] */
  double delta;     /* approach (penetration) [m] */
  double p0;        /* peak pressure 3N/(2 pi a b) [Pa] */
  double kn;        /* contact stiffness dN/d(delta) = 3N/(2 delta) [N/m] */
} feHertz;

/* shape factors tabulated against s = ln(min(A,B)/max(A,B)) on a uniform grid; fill once with
   fe_hertzTableInit (e.g. when the model is compiled), then read-only */
typedef struct {
  double s0, ds_inv;             /* first node ln(FE_HERTZ_TAB_RMIN), 1 / node spacing */
  double sg[FE_HERTZ_NTAB];      /* sqrt(g) */
  double fc[FE_HERTZ_NTAB];      /* (E/sqrt(g))^(1/3): c = fc * (3N/(2 pi E* (A+B)))^(1/3) */
  double fd[FE_HERTZ_NTAB];      /* g K / E: delta = c^2 (A+B) fd */
  double fn[FE_HERTZ_NTAB];      /* sqrt(g) / E: N = (2 pi/3) E* (A+B) c^3 fn */
} feHertzTable;

/* complete elliptic integrals K(k), E(k) of modulus k = sqrt(1-g^2), given g in (0, 1], by the AGM;
   also Fukushima's B = (E - g^2 K)/k^2 and D = (K - E)/k^2 without cancellation (any may be NULL) */
void fe_ellipKebd(double g, double *K, double *E, double *B, double *D);

/* curvature ratio min(A,B)/max(A,B) produced by semi-axis ratio g: g^2 D(g) / B(g) */
double fe_hertzRatio(double g);

/* inverse of fe_hertzRatio: semi-axis ratio g in (0,1] for curvature ratio r in [FE_HERTZ_RMIN, 1] */
int fe_hertzAxisRatio(double r, double *g);

/* combined curvatures A = (kwx + krx)/2, B = (kwy + kry)/2 from the principal curvatures [1/m] of wheel
   (w) and rail (r) in rolling (x) and lateral (y) direction; convex > 0, concave < 0, flat = 0 */
int fe_hertzCurvatures(double kwx, double kwy, double krx, double kry, double *A, double *B);

/* rolling-direction curvature of the wheel at contact angle gamma [rad]: cos(gamma) / Rw */
double fe_hertzWheelCurvature(double Rw, double gamma);

/* combined modulus E* from both bodies: 1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2 [Pa] */
double fe_hertzEstar(double E1, double nu1, double E2, double nu2);

/* classical Hertz coefficients m, n: a_major = m [3N/(4E*(A+B))]^(1/3), b_minor = n [...]^(1/3) */
int fe_hertzMn(double A, double B, double *m, double *n);

/* exact path: from the normal force N [N] */
int fe_hertzForce(double A, double B, double Estar, double N, feHertz *h);
/* exact path: from the approach delta [m] (penetration-based dynamics) */
int fe_hertzApproach(double A, double B, double Estar, double delta, feHertz *h);

/* fast path: the same from the table; ratios below FE_HERTZ_TAB_RMIN fall back to the exact path */
void fe_hertzTableInit(feHertzTable *t);
int fe_hertzForceTab(const feHertzTable *t, double A, double B, double Estar, double N, feHertz *h);
int fe_hertzApproachTab(const feHertzTable *t, double A, double B, double Estar, double delta,
                          feHertz *h);
/* the table's solution at unit approach (1 m), what the multi-Hertzian contact scales by sqrt(x):
   semi-axes a1, b1 [m] and the force coefficient K1 [N] (N = K1 x^1.5); the same operations as
   fe_hertzApproachTab with delta = 1, without the fields it does not need. Returns 0 (nothing set)
   when the curvatures are bad or the ratio is outside the table: call fe_hertzApproachTab then */
int fe_hertzUnitTab(const feHertzTable *t, double A, double B, double Estar, double *a1, double *b1,
                    double *K1);

const char *fe_hertzStrerror(int status);

#endif
