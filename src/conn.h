/* Connection types: the registry that maps a conn_type to its force law, its parameter layout and
   its family (linear elements carry the static loads in equilibration; non-linear ones are defined
   around the equilibrium). Each type's force function lives in a conn_<family>.c file. */
#ifndef FERRO_CONN_H
#define FERRO_CONN_H

#include "model.h"

/* The registry of connection types, one row each: X(kind suffix, name in Lua, function suffix, internal
   states, in_equilibrium, meaning). It makes feConnKind (FE_CONN_<kind>), the prototypes of the force
   and stiffness functions fe_conn_<fn>_force / _stiffness and of the parameter layout by name
   fe_conn_<fn>_par (all in a conn_<family>.c file), and conn.c's table fe_conn_types. A new type is a
   row here with its layout enum below, its conn_<family>.c functions and its Lua constructor
   (doc/connections.md, "How to add a connection type"). in_equilibrium 1: carries static load
   (linear family); 0: a non-linear element defined around the equilibrium. */
#define FE_CONN_TYPES(X)                                                                                 \
  X(SPRING,         "spring",              Spring,         0,              1,                            \
    "3-axis linear spring-damper at a point, with rotational terms")                                     \
  X(ROTSPRING,      "rotational_spring",   Spring,         0,              1,                            \
    "rotational spring-damper (the spring layout, translations zero)")                                   \
  X(FRICTION,       "friction",            Friction,       FE_FRIC_NSTATE, 0,                            \
    "regulated 1-DOF dry friction along a line, optional free play")                                     \
  X(FRICTION_ROT,   "friction_rotational", FrictionRot,   FE_FRIC_NSTATE, 0,                            \
    "regulated rotational dry friction about an axis (centre bowl)")                                     \
  X(FRICTION_PLANE, "friction_plane",      FrictionPlane, FE_FPL_NSTATE,  0,                            \
    "regulated dry friction in a plane, circular Coulomb limit")                                         \
  X(BUMPSTOP,       "bumpstop",            Bumpstop,       0,              0,                            \
    "bump stop with free play, linear or tabulated, along a line")                                       \
  X(TABLE_SPRING,   "table_spring",        TableSpring,   0,              1,                            \
    "tabulated non-linear spring along a line (carries load)")                                           \
  X(TABLE_DAMPER,   "table_damper",        TableDamper,   0,              1,                            \
    "tabulated non-linear damper along a line")                                                          \
  X(DAMPER,         "damper",              Damper,         FE_DAMP_NSTATE, 1,                            \
    "viscous damper along a line with series stiffness, bilinear")                                       \
  X(ROD,            "rod",                 Rod,            0,              1,                            \
    "traction rod / link: axial stiffness and damping along the rod")                                    \
  X(ANTIROLL,       "antiroll",            Antiroll,       0,              1,                            \
    "anti-roll bar: roll moment from torsion bar and two vertical links")                                \
  X(AIRSPRING,      "airspring",           Airspring,      FE_AIR_NSTATE,  1,                            \
    "air spring: bellows + reservoir through an orifice, shear terms")                                   \
  X(COUPLER,        "coupler",             Coupler,        0,              0,                            \
    "inter-vehicle draw gear and buffers with free play")

typedef enum {
#define FE_XENUM(id, name, fn, nstate, in_eq, doc) FE_CONN_##id,
  FE_CONN_TYPES(FE_XENUM)
#undef FE_XENUM
  FE_CONN_NTYPE
} feConnKind;

/* Conventions for every type below. A "line" element has a unit direction n (packed by the Lua
   constructor, normalised, mirrored with the connection); its deflection is e = n . disp (linear
   family) or e = n . (disp - disp0) (non-linear family, defined around the equilibrium); the
   force on body b is -T n where T is the element's force (tension positive for a spring).
   Loads from another connection (load_from): L = component FE_*_LOADC of that connection's force
   on its body b (0..5: Fx Fy Fz Mx My Mz, 6: norm of the force, 7: norm of the moment), and the
   normal load is N = max(0, F0 + gain * L) [N]. Internal states are relative to the equilibrium
   (0 at rest in the stored equilibrium). A force function reads them (state) and writes all of
   their values one step of dt later (next); it changes nothing else, so it may be called any
   number of times on one state (an observer: a recorder's first row, sim:get). fe_step commits
   next into state after its integration, as MuJoCo's mj_forward derives and mj_Euler advances. */

// parameter layout of FE_CONN_SPRING and FE_CONN_ROTSPRING
enum {
  FE_SPRING_K = 0,        // translational stiffness x y z [N/m] (3)
  FE_SPRING_C = 3,        // translational damping x y z [N s/m] (3)
  FE_SPRING_KR = 6,       // rotational stiffness roll pitch yaw [N m/rad] (3)
  FE_SPRING_CR = 9        // rotational damping roll pitch yaw [N m s/rad] (3)
};

// parameter layout of FE_CONN_FRICTION (translational) and FE_CONN_FRICTION_ROT (rotational).
// VOCO paper §2, figure 1: serial stiffness ks between A and the intermediate point I, Coulomb
// contact between I and B. Stick while |ks dz(e - p)| < limit, else slip with |force| = limit;
// dz is the free play dead zone (VOCO paper, figure 2). limit = mu N (translational, [N]) or
// mu N radius (rotational, [N m]). States: slip p [m or rad], last slip sign, chatter count.
enum {
  FE_FRIC_DIR = 0,        // unit direction (translational) or axis (rotational) (3)
  FE_FRIC_KS = 3,         // serial stiffness [N/m] or [N m/rad]
  FE_FRIC_MU = 4,         // friction coefficient [-]
  FE_FRIC_F0 = 5,         // constant normal load [N]
  FE_FRIC_GAIN = 6,       // gain on the load of the loading connection [-] (0: none)
  FE_FRIC_LOADC = 7,      // component of the loading connection's force (see above)
  FE_FRIC_GAP = 8,        // free play on each side, in series [m or rad]
  FE_FRIC_RADIUS = 9,     // effective friction radius [m] (rotational; 1 for translational)
  FE_FRIC_CS = 10         // damping parallel to ks, in the stick branch [N s/m or N m s/rad]
};
#define FE_FRIC_NSTATE 3

// parameter layout of FE_CONN_FRICTION_PLANE: friction in the plane of t1, t2 (normal n), one
// circular limit mu N, isotropic serial stiffness; radial return of the trial force.
// States: slip (2) in t1, t2 [m], last slip direction (2), chatter count.
enum {
  FE_FPL_N = 0,           // unit normal of the plane (3)
  FE_FPL_T1 = 3,          // first unit direction in the plane (3)
  FE_FPL_T2 = 6,          // second unit direction in the plane, n x t1 (3)
  FE_FPL_KS = 9,          // serial stiffness in the plane [N/m]
  FE_FPL_MU = 10,         // friction coefficient [-]
  FE_FPL_F0 = 11,         // constant normal load [N]
  FE_FPL_GAIN = 12,       // gain on the load of the loading connection [-]
  FE_FPL_LOADC = 13,      // component of the loading connection's force
  FE_FPL_CS = 14          // damping parallel to ks in the stick branch [N s/m]
};
#define FE_FPL_NSTATE 5

// parameter layout of FE_CONN_BUMPSTOP (non-linear: e = n . (disp - disp0)). The force grows
// with |e| along the table of points (x = deflection from the centre [m], F [N]), linear between
// points and extrapolated with the last slope; the first point is (gap, 0). A linear stop of
// stiffness k is the table (gap, 0), (gap + 1, k).
enum {
  FE_BUMP_DIR = 0,        // unit direction (3)
  FE_BUMP_SIDES = 3,      // 0: both sides, 1: e > 0 only, -1: e < 0 only
  FE_BUMP_NTAB = 4,       // number of table points (2..FE_TAB_MAX)
  FE_BUMP_C = 5,          // damping while in contact [N s/m] (the stop never pulls)
  FE_BUMP_TAB = 6         // x0, F0, x1, F1, ... (2 * FE_TAB_MAX)
};
#define FE_TAB_MAX 9      // table points of bump stops and tabulated springs and dampers

// parameter layout of FE_CONN_TABLE_SPRING (linear family: e = n . disp, carries the static
// load) and FE_CONN_TABLE_DAMPER (table of T against the rate de/dt = n . vel). Table points
// x [m] or v [m/s] increasing, T [N]; linear between points, last slopes outside; with
// SYM = 1 the table holds x >= 0 only and T(-x) = -T(x).
enum {
  FE_TAB_DIR = 0,         // unit direction (3)
  FE_TAB_SYM = 3,         // 1: odd-symmetric table given for x >= 0
  FE_TAB_NTAB = 4,        // number of points (2..FE_TAB_MAX)
  FE_TAB_C = 5,           // parallel linear damping (table spring only) [N s/m]
  FE_TAB_TAB = 6          // x0, T0, x1, T1, ...
};

// parameter layout of FE_CONN_DAMPER: Maxwell element, series stiffness ks and damper with a
// bilinear force-velocity law (slope c up to the blow-off force fb, then c2). State: damper
// deflection s [m] from the equilibrium; integrated exactly for a deflection linear in the step.
// ks = 0: no series stiffness (a plain damper, T = Fd(de/dt)).
enum {
  FE_DAMP_DIR = 0,        // unit direction (3)
  FE_DAMP_C = 3,          // damping coefficient [N s/m]
  FE_DAMP_KS = 4,         // series stiffness [N/m], 0: none
  FE_DAMP_FB = 5,         // blow-off force [N], 0: linear
  FE_DAMP_C2 = 6          // damping after blow-off [N s/m]
};
#define FE_DAMP_NSTATE 1

// parameter layout of FE_CONN_ROD: a link whose line passes through the attachment point; its
// axial extension is exact in small displacements whatever point of the line is used.
enum {
  FE_ROD_DIR = 0,         // unit direction of the rod (3)
  FE_ROD_K = 3,           // axial stiffness [N/m]
  FE_ROD_C = 4,           // axial damping [N s/m]
  FE_ROD_LEN = 5          // length [m] (informative)
};

// parameter layout of FE_CONN_ANTIROLL: torsion bar on body a, two vertical links at +-span to
// body b. Relative roll phi gives link deflections +-span phi, bar twist 2 span phi / arm; the
// roll stiffness is K = 1 / (arm^2 / (4 span^2 kt) + 1 / (2 span^2 klink)) [N m/rad].
enum {
  FE_ARB_K = 0,           // resulting roll stiffness [N m/rad]
  FE_ARB_C = 1,           // roll damping [N m s/rad]
  FE_ARB_KT = 2,          // torsional stiffness of the bar [N m/rad] (informative)
  FE_ARB_ARM = 3,         // lever arm length [m] (informative)
  FE_ARB_SPAN = 4,        // lateral semi-span of the links [m] (informative)
  FE_ARB_KLINK = 5        // stiffness of one link [N/m] (informative, 0 = rigid)
};

// parameter layout of FE_CONN_AIRSPRING: vertical three-element model, bellows k1 in parallel
// with the reservoir stiffness k2 in series with the orifice damping c (state s [m], from the
// equilibrium); static stiffness k1, dynamic k1 + k2; shear and bending terms are linear.
enum {
  FE_AIR_K1 = 0,          // bellows (static) vertical stiffness [N/m]
  FE_AIR_K2 = 1,          // reservoir stiffness [N/m]
  FE_AIR_C = 2,           // orifice damping [N s/m]
  FE_AIR_KX = 3,          // longitudinal shear stiffness [N/m]
  FE_AIR_KY = 4,          // lateral shear stiffness [N/m]
  FE_AIR_CY = 5,          // lateral damping [N s/m]
  FE_AIR_KR = 6           // bending / torsion stiffness roll pitch yaw [N m/rad] (3)
};
#define FE_AIR_NSTATE 1

// parameter layout of FE_CONN_COUPLER (non-linear: e = n . (disp - disp0), n from a to b):
// e > gap_draw: tension kd (e - gd); e < -gap_buf: compression kb (e + gb); damping c when
// engaged; transverse stiffness and damping linear around the equilibrium.
enum {
  FE_CPL_DIR = 0,         // unit direction from body a's coupling point towards body b (3)
  FE_CPL_GD = 3,          // draw gear slack [m]
  FE_CPL_KD = 4,          // draw gear stiffness [N/m]
  FE_CPL_GB = 5,          // buffer gap [m]
  FE_CPL_KB = 6,          // buffer stiffness (both buffers) [N/m]
  FE_CPL_C = 7,           // axial damping when engaged [N s/m]
  FE_CPL_KT = 8,          // transverse stiffness [N/m]
  FE_CPL_CT = 9           // transverse damping [N s/m]
};

typedef struct {
  const feModel *m;
  feData *d;
  int id;                 // connection index
  const double *par;      // m->conn_par + FE_NPAR * id
  const double *disp;     // relative displacement b - a: point (3) then rotation (3)
  const double *vel;      // relative velocity
  const double *disp0;    // relative displacement at equilibrium (m->conn_d0 + 6 * id)
  const double *state;    // internal states (nstate of the type), at the start of the step
  double *next;           // the same after the step: every one written by the force function
  double dt;              // time step [s]
  int damping;            // 0 during equilibration: viscous terms off
} feConnCtx;

typedef struct {          // one named entry of a parameter layout (the Lua constructors pack by name)
  const char *name;       // its name in the packed Lua table
  int offset, count;      // first element in conn_par's row, number of elements
} feConnPar;

typedef struct {
  const char *name;       // type name, as in the Lua constructor
  int nstate;             // internal states per connection
  int in_equilibrium;     // 1: carries static load (linear family, contact); 0: non-linear element
                          //    defined around the equilibrium (friction, bump stops)
  // force and moment on body b (f[0..2] force, f[3..5] moment), in the track frame
  void (*force)(const feConnCtx *c, double f[6]);
  // diagonal stiffness of the element per relative DOF (for critical damping in equilibration)
  void (*stiffness)(const double *par, double k[6]);
  const feConnPar *par;   // parameter layout by name, ended by a NULL name
  const char *doc;        // one line on the element
} feConnType;

extern const feConnType fe_conn_types[FE_CONN_NTYPE];

int fe_connKind(const char *name);  // -1 when unknown

static inline double feu_dot3(const double *a, const double *b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// load of a connection from its loading connection (conn_load): component comp of the loading
// connection's current force (0..5, 6 = |force|, 7 = |moment|), 0 when there is none
double fe_connLoad(const feConnCtx *c, int comp);

// piecewise linear table of n points (x, y pairs), last slopes outside
double fe_tableEval(const double *tab, int n, double x);

// a connection reports a numerical divergence (fe_checkState names it)
void fe_connDiverged(const feConnCtx *c);

#define FE_CONN_DECL(id, name, fn, nstate, in_eq, doc) \
  void fe_conn##fn##Force(const feConnCtx *c, double f[6]); \
  void fe_conn##fn##Stiffness(const double *par, double k[6]); \
  extern const feConnPar fe_conn##fn##Par[];
FE_CONN_TYPES(FE_CONN_DECL)
#undef FE_CONN_DECL

#endif
