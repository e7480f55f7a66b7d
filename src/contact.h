/* The wheel-rail contact in the time step: per wheel, the pose relative to the rail, the contact
   zones (contact_geometry), the normal force of each zone through a serial stiffness and Hertz
   (contact_hertz), the creepages from the full wheelset kinematics and the creep forces (creep), and
   the forces and moments back on the wheelset. Models: cone on a string, multi-Hertzian. */
#ifndef FERRO_CONTACT_H
#define FERRO_CONTACT_H

#include "contact_geometry.h"
#include "contact_hertz.h"
#include "contact_stripes.h"
#include "creep.h"
#include "model.h"

typedef enum {
  FE_CONTACT_CONE = 0,       // equivalent cone with a Hertz ellipse and a flange spring with free play
  FE_CONTACT_MULTIHERTZ = 1, // one Hertz ellipse per contact zone of the geometry tables
  FE_CONTACT_SEMIHERTZ = 2,  // semi-Hertzian strips across the interpenetration (contact_stripes.h)
  FE_CONTACT_TABLE = 3,      // one Hertz ellipse per wheel at the point of a pre-computed table (contact_table.h)
  FE_CONTACT_MHSTRIPS = 4    // one Hertz ellipse per zone shaped by a main and two secondary strips (contact_mhstrips.h)
} feContactKind;

// per-wheel outputs (wheel_out, FE_WOUT values per wheel; zone values are of the main zone)
enum {
  FE_W_N = 0,     // total normal force [N]
  FE_W_Q,         // vertical force of the rail on the wheel [N]
  FE_W_Y,         // lateral force of the wheel on the rail, + towards the field side [N]
  FE_W_YQ,        // Y / Q [-]
  FE_W_XI,        // longitudinal creepage [-]
  FE_W_ETA,       // lateral creepage [-]
  FE_W_SPIN,      // spin creepage [1/m]
  FE_W_FX,        // longitudinal creep force on the wheel [N]
  FE_W_FY,        // lateral creep force on the wheel, in the contact plane [N]
  FE_W_MZ,        // spin moment on the wheel [N m]
  FE_W_A,         // semi-axis in the rolling direction [m]
  FE_W_B,         // lateral semi-axis [m]
  FE_W_P0,        // peak pressure [Pa]
  FE_W_TG,        // frictional work per distance T gamma [N], all zones
  FE_W_URAIL,     // contact position on the rail profile [m]
  FE_W_SWHEEL,    // contact position on the wheel profile [m]
  FE_W_DELTA,     // contact angle [rad]
  FE_W_R,         // rolling radius [m]
  FE_W_PEN,       // vertical indentation [m]
  FE_W_NZONE,     // zones in contact
  FE_W_RAILY,     // co-running rail mass: lateral displacement of the rail head [m]
  FE_W_RAILZ,     // its vertical displacement [m]
  FE_W_RAILPHI,   // its roll [rad]
  FE_WOUT
};

extern const char *const fe_wheel_out_names[FE_WOUT];
extern const char *const fe_wheel_out_units[FE_WOUT];

typedef struct {          // cone on a string
  double conicity;        // equivalent conicity [-]
  double b0;              // half the distance between the nominal contact points [m]
  double k_vertical;      // linear vertical stiffness per wheel [N/m]
  double flange_gap;      // lateral free play before flange contact [m]
  double k_flange;        // flange spring stiffness [N/m]
  double a_ref, b_ref;    // Hertz semi-axes at the reference load [m]
  double N_ref;           // reference load [N]
  double delta, sd, cd;   // contact angle atan(conicity), its sine and cosine (fe_contactPrepare)
  feKalkerCoef kalker;    // Kalker's coefficients of the ellipse (fixed a/b; fe_contactPrepare)
} feCone;

#define FE_SERIES_EMIN (-16)    // the series root's table covers s in [2^-16, 2^16), 256 nodes an octave
#define FE_SERIES_NTAB (32 * 256)
#define FE_KALKER_NTAB 241  // Kalker coefficient tables over min(a/b, b/a) in [1/60, 1]

typedef struct {          // co-running rail masses under each wheel ("rail roll"), on supports
  int on;
  double m[3];            // lateral mass [kg], vertical mass [kg], roll inertia [kg m2]
  double k[3];            // support stiffness: lateral [N/m], vertical [N/m], roll [N m/rad]
  double c[3];            // support damping
  double h;               // height of the head above the rail's roll centre [m]
} feRailSupport;

typedef struct feContact {
  int kind;               // feContactKind
  int law;                // feCreepLaw
  double mu;              // friction coefficient [-]
  double E, nu, G;        // Young's modulus [Pa], Poisson ratio, shear modulus [Pa]
  double Estar;           // plane-strain modulus of the pair [Pa]
  double k_serial;        // serial stiffness between the wheelset and each contact zone [N/m]
  double c_normal;        // normal damping of each zone [N s/m]
  double vmin;            // creepage regularisation speed [m/s]
  double jerk_tol;        // normal force change in one step that calls for sub-steps [N]
  int max_substeps;       // largest number of contact sub-steps in one step
  int fastsim_flex;       // feFastsimFlex: FASTSIM's flexibilities (three, one, blended)
  int fastsim_n;          // FASTSIM grid: strips and elements per strip (0: creep.h default)
  double implicit_speed;  // below this running speed the creep damping Jacobian is formed for every
                          // patch, so the step can choose the implicit update [m/s] (5; option
                          // implicit_speed); above it only for patches whose damping exceeds c_limit
  int explicit_only;      // 1: never the implicit update (for tests of the explicit path)
  double sigma_max;       // semi-hertz, multi-hertz-strips: plastic limit of the pressure [Pa] (0: elastic)
  feRailSupport rail;     // rail masses (rail.on = 0: rigid rails)
  int nwheelset;
  const feWheelRail **geo;  // geometry per wheelset (nwheelset), multi-Hertzian
  int nchange;              // rail profile changes along the track
  const double *change_s0, *change_s1;   // each from s0 to s1 [m] (nchange)
  const feWheelRail **change_geo;        // the geometry after change i of wheelset w: [i * nwheelset + w]
  feCone *cone;             // per wheelset (nwheelset), cone model
  feHertzTable hertz;
  feKalkerCoef kalker[2][FE_KALKER_NTAB];  // a <= b, a > b; for nu, filled by fe_contactPrepare
  feFastsimGrid grid;                   // FASTSIM shape factors of the grid in use
  double creep_factor[3];   // factors on Kalker's C11, C22, C23 (f11, f22, f23; 0 taken as 1)
  double G_creep;           // shear modulus of the creep stiffness [Pa] (0: E / (2 (1 + nu)))
  int no_spin_moment;       // 1: no spin creep moment Mz on the wheel (the creep forces keep the spin)
  const struct feContactTable **table;  // per wheelset (nwheelset), the table model
  double series_alpha[FE_SERIES_NTAB + 1];  // the Hertz-serial root: alpha^2 + s alpha^3 = 1 at
                          // s = 2^(e + FE_SERIES_EMIN) (1 + j/256), node 256 e + j (fe_contactPrepare)
} feContact;

typedef struct {          // one wheelset relative to its track
  const double *q, *v;    // six DOFs and rates
  double V;               // running speed [m/s]
  double r0;              // nominal rolling radius [m]
  double frame_roll, frame_yaw;  // the track frame's rates V dphi_t/ds, V kappa [rad/s]
  double rail[2][2];      // rail displacement per side: lateral, vertical [m] (gauge, irregularities)
  double rail_rate[2][2]; // their rates [m/s]
  double s;               // abscissa of the wheelset on the track [m] (rail profile changes)
  double rail_roll[2];    // roll of the co-running rail masses [rad]
  double c_limit;         // creep damping [N s/m] beyond which the implicit Jacobians are formed
  int has_cs;             // 1: cphi, sphi hold cos, sin of q[3] (computed once for both wheels)
  double cphi, sphi;
} feWheelsetKin;

typedef struct {          // one contact patch, as the Manchester contact benchmark reports it
  double N;               // normal force [N]
  double a, b, p0;        // semi-axes [m], peak pressure [Pa]
  double delta;           // contact angle [rad]
  double u_rail, s_wheel; // positions on the rail and wheel profiles [m]
  double r;               // rolling radius [m]
  double xi, eta, spin;   // creepages [-, -, 1/m]
  double Fx, Fy, Mz;      // creep forces on the wheel in the contact plane [N], spin moment [N m]
} fePatch;

typedef struct {
  double force[6];        // force and moment on the wheelset (about its CoG), track frame
  double out[FE_WOUT];
  int npatch;
  fePatch patch[FE_MAXCONTACT];
} feWheelResult;

void fe_contactDefaults(feContact *c);
// derived values (G, E*, the Hertz and Kalker tables) after the parameters are set
void fe_contactPrepare(feContact *c);

// contact of one wheel (side FE_LEFT or FE_RIGHT) of wheelset w
void fe_contactWheel(const feContact *c, int w, int side, const feWheelsetKin *k, feWheelResult *r);

typedef struct {          // the strips of a semi-Hertzian wheel, for a picture of its patches
  feStrips s;             // geometry of the strips
  feStripsNormal n;       // normal solution
  double adh[FE_STRIPS_MAX];  // adhesion share of each strip [-]
} feStripsWheel;

// fe_contactWheel, and with the semi-Hertzian model its strips in sw (sw->s.n = 0 otherwise)
void fe_contactWheelStrips(const feContact *c, int w, int side, const feWheelsetKin *k, feWheelResult *r,
                           feStripsWheel *sw);

// stage of the step: contact forces of every wheelset into d->ws_cfrc and qfrc, outputs in
// wheel_out, the Jacobians of the implicit update (ws_cdamp, ws_kcont, rail_kwr, rail_krr), and the
// path of each wheelset's integration (step_wheelset.h): implicit (ws_implicit) when its creep
// damping is stiff for the step, else the contact sub-steps it needs in ws_nsub (0: none) when the
// contact stiffness gives omega·dt > 0.5 or a normal force jumped by more than jerk_tol since the
// last step
void fe_contactForces(const feModel *m, feData *d);

// contact of wheelset w at (q, v) on rail masses at rs (2 x 6, NULL: rigid rails), with this step's
// rails (ws_rail, from fe_contactForces): force and moment on the wheelset, reactions on the rail
// masses rf (2 x 3), outputs in wheel_out, and its creep damping matrix C (6 x 6) if C is not NULL
void fe_contactWheelset(const feModel *m, feData *d, int w, const double *q, const double *v,
                        const double *rs, double force[6], double rf[6], double C[36]);

// 1 when the creep damping C (6 x 6) of the wheelset at DOF adr is stiff for a step h: c h / m > 0.1
// on some DOF (the step then integrates it linearly implicitly)
int fe_contactStiffDamping(const feModel *m, int adr, const double C[36], double h);

// with contact tables (FE_CONTACT_TABLE): FE_OFF_TRACK with d->message when a wheelset's lateral shift
// lies beyond its table's range (the table is not extrapolated), else FE_OK
int fe_contactTableRange(const struct feModel *m, struct feData *d);

#endif
