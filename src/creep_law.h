/* creep_law.h - what the creep laws (creep_*.c) share with fe_creep (creep.c): the input and result of
   the tangential problem, the Kalker coefficients, the FASTSIM grid, and the registry of the laws as
   one X-macro list (FE_CREEP_LAWS) that makes the feCreepLaw enum, the law prototypes and the table
   of creep.c. The laws include this header only, never creep.h: creep.c calls them, not the reverse.
   Conventions: see creep.h. */
#ifndef FERRO_CREEP_LAW_H
#define FERRO_CREEP_LAW_H

#include <math.h>

#define FE_CREEP_OK       0
#define FE_CREEP_EINPUT (-1)   /* a, b, G not positive or not finite, nu outside [0, 0.5], mu < 0 */
#define FE_CREEP_ELAW   (-2)   /* unknown law */
#define FE_CREEP_EGRID  (-3)   /* FASTSIM grid outside 1..FE_FASTSIM_NMAX */

#define FE_FASTSIM_NX     12   /* default FASTSIM cells per strip */
#define FE_FASTSIM_NY     14   /* default FASTSIM strips */
#define FE_FASTSIM_NMAX  256   /* largest nx, ny (fixed stack arrays, no allocation) */
#define FE_POLACH_KA     1.0   /* Polach 2005, dry: reduction factor in the adhesion area */
#define FE_POLACH_KS     0.4   /* Polach 2005, dry: reduction factor in the slip area */
#define FE_CREEP_VMIN    0.1   /* default regularisation speed of fe_creepageReferenceSpeed [m/s] */

typedef enum { FE_FASTSIM_ELLIPTIC = 0, FE_FASTSIM_PARABOLIC } feFastsimBound;
/* FASTSIM's flexibilities: X(enum suffix, name in the Lua API, meaning) */
#define FE_FASTSIM_FLEXES(X)                                                                           \
  X(FLEX3, "three", "three flexibilities L1, L2, L3 from C11, C22, C23 (Kalker 1982)")                  \
  X(FLEX1, "one",   "one weighted flexibility (|xi|L1+|eta|L2+c|phi|L3)/sqrt(xi^2+eta^2+c^2phi^2)")     \
  X(BLEND, "blend", "three blended into one as creepage grows (Vollebregt & Voltr 2023)")

typedef enum {
#define FE_XENUM(id, name, text) FE_FASTSIM_##id,
  FE_FASTSIM_FLEXES(FE_XENUM)
#undef FE_XENUM
  FE_FASTSIM_NFLEX
} feFastsimFlex;

/* sqrt(x^2 + y^2) for the creep laws: their values are far from overflow, and hypot() is slow */
static inline double fe_norm2(double x, double y) { return sqrt(x * x + y * y); }

typedef struct {
  double C11, C22, C23, C33;   /* Kalker's linear-theory creep coefficients [-] */
} feKalkerCoef;

typedef struct {               /* FASTSIM pressure shape factors of one grid (fe_fastsimGrid) */
  int nx, ny, bound;
  double sx[FE_FASTSIM_NMAX];  /* along a strip, at the cell centres */
  double rj[FE_FASTSIM_NMAX];  /* across the strips */
  double S, R;                 /* their sums (R of the squares, or cubes for the parabolic bound) */
} feFastsimGrid;

typedef struct {
  double a, b;      /* semi-axes, rolling (x) / lateral (y) [m] */
  double N;         /* normal force [N]; <= 0: no contact, zero forces */
  double mu;        /* friction coefficient [-] */
  double G, nu;     /* combined shear modulus [Pa] and Poisson ratio [-] */
  double xi, eta;   /* longitudinal, lateral creepage [-] */
  double phi;       /* spin creepage [1/m] */
  double rev;       /* weight of backward rolling in [0,1] (0: rolling towards +x; see
                       fe_creepageBackwardWeight); in between, the two directions are blended */
  const feKalkerCoef *coef;  /* precomputed coefficients for a/b and nu, or NULL: computed per call */
  double kA, kS;    /* Polach reduction factors [-]; 0: FE_POLACH_KA, FE_POLACH_KS */
  int nx, ny;       /* FASTSIM cells per strip and strips; 0: FE_FASTSIM_NX, FE_FASTSIM_NY */
  int bound;        /* FASTSIM traction bound, feFastsimBound (0: elliptic, Hertz pressure) */
  int flex;         /* FASTSIM flexibilities, feFastsimFlex (0: three) */
  const feFastsimGrid *grid; /* FASTSIM: precomputed shape factors of the grid, or NULL */
} feCreepInput;

typedef struct {
  double Fx, Fy;    /* creep forces on the wheel [N] */
  double Mz;        /* spin moment on the wheel about the contact normal [N m] */
  feKalkerCoef coef;/* Kalker coefficients used */
  double Tg;        /* frictional work per distance rolled |Fx xi| + |Fy eta| [N] (wear number) */
  double Tg_spin;   /* spin part |Mz phi| [N]; the total is Tg + Tg_spin */
  double sat;       /* utilisation sqrt(Fx^2 + Fy^2) / (mu N) [-] */
  double slip;      /* FASTSIM: area fraction in slip; other laws: -1 */
} feCreepResult;

/* The creep laws: X(enum suffix, name in the Lua API, function suffix, reports slip, meaning).
   Each law is int fe_creep_<fn>(in, k, out): rolling towards +x (fe_creep adds the direction and the
   input checks), k set; returns FE_CREEP_OK or an FE_CREEP_E* status. A new law is one row here
   and its file creep_<fn>.c (doc/contact_mechanics.md, "How to add a creep law"). */
#define FE_CREEP_LAWS(X)                                                                               \
  X(LINEAR,  "linear",  Linear,  0, "Kalker's linear theory, unbounded")                                \
  X(SHE,     "she",     She,     0, "Kalker + Shen-Hedrick-Elkins saturation")                          \
  X(POLACH,  "polach",  Polach,  0, "Polach 1999/2005 with spin")                                      \
  X(FASTSIM, "fastsim", Fastsim, 1, "Kalker's FASTSIM on the ellipse")

typedef enum {
#define FE_XENUM(id, name, fn, slip, text) FE_CREEP_##id,
  FE_CREEP_LAWS(FE_XENUM)
#undef FE_XENUM
  FE_CREEP_NLAW
} feCreepLaw;

#define FE_XDECL(id, name, fn, slip, text) \
  int fe_creep##fn(const feCreepInput *in, const feKalkerCoef *k, feCreepResult *out);
FE_CREEP_LAWS(FE_XDECL)
#undef FE_XDECL

/* Kalker's coefficients for semi-axis ratio a/b > 0 and 0 <= nu <= 0.5 (Kalker 1990 Table E.3,
   quadratic in nu through 1/C; C33 from the values of doc/reference) */
int fe_kalkerCoef(double aob, double nu, feKalkerCoef *c);

/* FASTSIM's pressure shape factors of an nx x ny grid (creep_fastsim.c) */
void fe_fastsimGrid(int nx, int ny, int bound, feFastsimGrid *g);

/* Polach's falling friction mu = mu0 ((1 - A) exp(-B w) + A), w = slip velocity [m/s], B [s/m] */
double fe_polachFriction(double mu0, double A, double B, double w);

#endif
