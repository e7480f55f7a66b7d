/* The compiled vehicle model (feModel, immutable once compiled and equilibrated: flat arrays by body
   and connection), a run's options and borrowed inputs (feRun: step, contact, track, ...) and the
   simulation state that holds them (feData, what the integrator advances). MuJoCo's mjModel/mjData shape:
   every array is listed once in an X-macro table that drives allocation, copying and the Lua views,
   and marks the arrays that make the equilibrium (E rows), which drive saving and loading it. */
#ifndef FERRO_MODEL_H
#define FERRO_MODEL_H

#include "error.h"

#include <stddef.h>

#define FE_NPAR   24   // parameters per connection
#define FE_NDOF   6    // DOFs per body: x y z phi chi psi
#define FE_NWOUT  23   // outputs per wheel (contact.h: FE_WOUT)
#define FE_NFRAME 9    // track frame values per body (track_frame.h: FE_F_*)
#define FE_NGEO   10   // geometric terms per connection (track_frame.h: FE_G_*)

typedef enum {            // body levels of VOCO's I.J.K hierarchy
  FE_TRACK = 0,
  FE_CARBODY = 1,
  FE_BOGIE = 2,
  FE_WHEELSET = 3
} feBodyLevel;

typedef struct {          // numerical options, fixed for a model
  double dt;              // default time step of a run [s] (a run steps with its own feRun.dt)
  double gravity;         // gravitational acceleration [m/s2]
  double max_disp;        // divergence bound on translations relative to the track [m]
  double max_angle;       // divergence bound on roll and yaw (and pitch except wheelsets) [rad]
} feOption;

// Model arrays: X(type, name, rows, cols, comment): name has m->rows x cols elements (rows one of
// the sizes of feModel below, cols a constant), row-major. Rows E(...) are the equilibrium
// (fe_equilibrate stores them; saved and loaded with the model as one list, fe_equilibriumFields;
// fe_resetData starts from them): FE_MODEL_ARRAYS(X) lists every array, FE_MODEL_EQUILIBRIUM(E)
// those. The same table gives the Lua field views (model:array, core.model_fields).
#define FE_MODEL_ARRAYS_MARKED(X, E)                                                               \
  X(int,   body_level,    nbody,    1,       "feBodyLevel")                                                \
  X(int,   body_parent,   nbody,    1,       "parent body, -1 for carbodies and the track")                \
  X(int,   body_ijk,      nbody,    3,       "I, J, K numbers (0 where absent)")                           \
  X(int,   body_dofadr,   nbody,    1,       "first DOF in qpos, -1 for the track")                        \
  X(int,   body_name,     nbody,    1,       "offset of the name in names")                                \
  X(double, body_mass,     nbody,    1,       "mass [kg]")                                                 \
  X(double, body_inertia,  nbody,    3,       "principal inertias roll, pitch, yaw [kg m2]")               \
  X(double, body_pos,      nbody,    3,       "nominal CoG position in the vehicle frame [m]")             \
  X(double, body_r0,       nbody,    1,       "nominal rolling radius of a wheelset [m], else 0")          \
  E(double, body_qpos0,    nbody,    6,       "equilibrium displacement (x y z phi chi psi)")              \
  E(double, wheel_rail0,   nwheel,   3,       "equilibrium of the rail masses (y z phi per wheel)")        \
  X(int,   conn_type,     nconn,    1,       "feConnKind")                                                 \
  X(int,   conn_body,     nconn,    2,       "bodies a and b (0 = track)")                                 \
  X(int,   conn_load,     nconn,    1,       "connection whose force loads this one, -1 none")             \
  X(int,   conn_order,    nconn,    1,       "evaluation order (loading connections first)")               \
  X(int,   conn_stateadr, nconn,    1,       "first internal state in conn_state")                         \
  X(int,   conn_name,     nconn,    1,       "offset of the name in names")                                \
  X(double, conn_ra,       nconn,    3,       "attachment point from body a's CoG [m]")                    \
  X(double, conn_rb,       nconn,    3,       "attachment point from body b's CoG [m]")                    \
  X(double, conn_par,      nconn,    FE_NPAR, "type parameters (see conn.h)")                              \
  E(double, conn_d0,       nconn,    6,       "relative displacement at equilibrium")                      \
  E(double, conn_f0,       nconn,    6,       "force and moment on b at equilibrium [N, N m]")             \
  X(double, dof_kdiag,     ndof,     1,       "diagonal stiffness of the linear connections")              \
  X(int,   wheelset_body, nwheelset, 1,       "body of each wheelset")                                     \
  X(int,   conn_geosrc,   nconn,    1,       "connection whose track geometric terms this one shares")     \
  X(double, conn_rho,      nconn,    2,       "point: lateral position, height above rail [m]")            \
  X(double, conn_pitch,    nconn,    2,       "weight of each end body's pitch DOF: 0 on a wheelset")      \
  X(double, dof_mass,      ndof,     1,       "mass or inertia of each DOF [kg, kg m2]")                   \
  X(double, dof_invmass,   ndof,     1,       "1 / dof_mass")                                              \
  X(char,  names,         nnames,   1,       "names, NUL-separated")

#define FE_XSKIP(type, name, rows, cols, comment)
#define FE_MODEL_ARRAYS(X) FE_MODEL_ARRAYS_MARKED(X, X)
#define FE_MODEL_EQUILIBRIUM(E) FE_MODEL_ARRAYS_MARKED(FE_XSKIP, E)

enum {                    // the equilibrium arrays, in table order
#define FE_XENUM(type, name, rows, cols, comment) FE_EQUIL_##name,
  FE_MODEL_EQUILIBRIUM(FE_XENUM)
#undef FE_XENUM
  FE_NEQUIL
};

typedef struct feModel {
  int nbody;              // bodies, including body 0 (the track)
  int ndof;               // 6 * (nbody - 1)
  int nconn;              // connections
  int nstate;             // internal states of all connections
  int nnames;             // bytes in names
  int nwheelset;          // wheelsets (bodies of level FE_WHEELSET)
  int nwheel;             // 2 * nwheelset
  feOption opt;           // the compiled options (opt.dt: the default step of a run, feRun)
#define X(type, name, rows, cols, comment) type *name;
  FE_MODEL_ARRAYS(X)
#undef X
  void *buffer;           // all arrays are carved from this one allocation
} feModel;

// State arrays: X(type, name, rows, cols, comment), rows a size of the model (m->rows x cols)
#define FE_DATA_ARRAYS(X)                                                                          \
  X(double, qpos,          ndof,     1,       "displacements relative to the track frame")                 \
  X(double, qvel,          ndof,     1,       "velocities")                                                \
  X(double, qacc,          ndof,     1,       "accelerations")                                             \
  X(double, qfrc,          ndof,     1,       "generalised forces [N, N m]")                               \
  X(double, conn_d,        nconn,    6,       "relative displacement b - a at the point (3) and rotation") \
  X(double, conn_v,        nconn,    6,       "relative velocity")                                         \
  X(double, conn_f,        nconn,    6,       "force and moment on body b [N, N m]")                       \
  X(double, conn_state,    nstate,   1,       "internal states of the connections")                        \
  X(double, conn_snext,    nstate,   1,       "their next values: written by the forces, committed by fe_step") \
  X(double, dof_cdamp,     ndof,     1,       "critical damping used during equilibration [N s/m]")        \
  X(double, wheel_out,     nwheel,   FE_NWOUT, "contact outputs per wheel (contact.h FE_W_*)")             \
  X(double, wheel_N,       nwheel,   1,       "normal force of the previous step, for the jerk test [N]")  \
  X(double, wheel_Nnext,   nwheel,   1,       "normal force of this step: wheel_N once fe_step commits [N]") \
  X(double, ws_cfrc,       nwheelset, 6,       "contact force and moment on each wheelset")                \
  X(double, ws_torque,     nwheelset, 1,       "input: drive (+) or brake (-) torque on each axle [N m]")  \
  X(int,   ws_nsub,       nwheelset, 1,       "contact sub-steps planned for this step, 0: none")          \
  X(double, ws_cdamp,      nwheelset, 36,      "creep damping matrix of each wheelset (6 x 6, row-major)") \
  X(double, ws_kcont,      nwheelset, 36,      "normal contact stiffness matrix of each wheelset (6 x 6)") \
  X(double, ws_rail,       nwheelset, 8,       "rails at each wheelset this step: offsets (2 x 2), rates") \
  X(double, rail_state,    nwheel,   6,       "co-running rail masses: y z phi and their rates per wheel") \
  X(double, rail_frc,      nwheel,   3,       "contact reaction on each rail mass (y, z, roll)")           \
  X(double, rail_kwr,      nwheelset, 36,      "contact stiffness coupling wheelset and rail DOFs (6 x 6)") \
  X(double, rail_krr,      nwheelset, 36,      "contact stiffness between the rail DOFs (6 x 6)")          \
  X(int,   ws_implicit,   nwheelset, 1,       "1: the creep damping is integrated implicitly this step")   \
  X(double, body_frame,    nbody,    FE_NFRAME, "track frame at each body (track_frame.h FE_F_*)")         \
  X(double, body_frame0,   nbody,    FE_NFRAME, "the same at the last exact evaluation")                   \
  X(double, conn_geo,      nconn,    FE_NGEO, "track geometric terms of each connection (FE_G_*)")         \
  X(double, conn_geo0,     nconn,    FE_NGEO, "the same at the last exact evaluation")                     \
  X(int,   body_cursor,   nbody,    4,       "track lookup hints per body")                                \
  X(int,   conn_cursor,   nconn,    4,       "track lookup hints per connection")                          \
  X(int,   irr_hint,      nwheelset, 1,       "irregularity lookup hints per wheelset")        \
  X(double, wheel_nadal,   nwheel,   1,       "distance run with Y/Q above the Nadal limit, unbroken [m]")

/* One run's options and borrowed inputs, beside the immutable model: the simulation (or the
   equilibration) sets them in its feData before the first step; the engine reads them, never writes
   them. The pointers are borrowed: their owner keeps them alive while the run lives. */
typedef struct feRun {
  double dt;              // time step [s] (fe_makeData: the model's opt.dt)
  const struct feContact *contact;  // wheel-rail contact (contact.h), NULL: none
  const struct feTrack *track;      // track geometry (track.h), NULL: straight level
  const struct feIrregularity *irr; // rail irregularities (irregularity.h), NULL: none
  const struct feSpeed *speed;      // speed profile (speed.h), NULL: constant d->speed
  double s_start;         // abscissa of the vehicle's reference (x = 0) at distance 0 [m]
  int track_ends;         // 1: the run stops at the ends of the described track, track_s0 and track_s1
  double track_s0, track_s1;  // described range of the track [m] (with track_ends)
  double irr_fade_in;     // irregularities rise from 0 over the first this many metres run [m] (0: none)
  double track_refresh;   // exact track frames every this many metres, Taylor steps between [m]
  double track_gauge;     // the gauge of the contact geometry tables [m]
  double hold_speed;      // > 0: each carbody is held at the running speed by a longitudinal
                          //    critically damped spring of this natural frequency [Hz] (traction)
  const struct feDerail *derail;    // derailment criteria (derail.h), NULL: none checked
} feRun;

typedef struct feData {
  double time;            // simulated time [s]
  double dist;            // distance run along the track [m]
  double speed;           // running speed [m/s]
  double gscale;          // fraction of gravity applied (ramped by equilibration)
  double accel;           // dV/dt of the running speed [m/s2]
  double frame_s;         // distance of the last exact track frame evaluation [m]
  int frame_valid;        // 0: the next step evaluates the track frames exactly
  int frozen;             // 1: the vehicle does not advance along the track (fe_settle)
  int settling;           // 1: per-DOF critical damping added to all forces (fe_settle)
  long long nstep;        // steps taken
  int equilibrating;      // nonzero: connection damping replaced by critical damping
  double min_substep;     // smallest contact sub-step used [s], 0 if none
  int conn_diverged;      // 1 + connection that reported a numerical divergence, 0 none
  int derail_wheel;       // the derailment of FE_DERAILED: wheel (2 w + side), criterion (feDerailKind),
  int derail_kind;        //   the value that met it and its limit
  double derail_value, derail_limit;
  char message[FE_ERRLEN];  // diagnosis of the last failure
  feRun run;              // the run's options and inputs (set before the first step; kept by fe_resetData)
#define X(type, name, rows, cols, comment) type *name;
  FE_DATA_ARRAYS(X)
#undef X
  void *buffer;
  size_t nbuffer;         // its size [bytes]
} feData;

// sizes for the model: fill nbody, nconn, nstate, nnames, then call fe_allocModel
int fe_allocModel(feModel *m);
void fe_freeModel(feModel *m);
int fe_copyModel(feModel *dst, const feModel *src);   // a deep copy (its own arrays)

typedef struct {          // one array of the equilibrium
  const char *name;       // field name (body_qpos0)
  const char *key;        // its key in a saved model: the name after its object prefix (qpos0)
  double *data;
  int count;
} feEquilField;

// the equilibrium arrays of a model (FE_NEQUIL of them, FE_MODEL_EQUILIBRIUM order)
void fe_equilibriumFields(feModel *m, feEquilField f[FE_NEQUIL]);

// the run options of a model's default run: its opt.dt, no contact, straight level track, no
// irregularities, constant speed, track frames refreshed every 0.2 m at the standard gauge
void fe_defaultRun(const feModel *m, feRun *r);

// state: allocate for a model, set to the equilibrium at rest, d->run to fe_defaultRun
int fe_makeData(const feModel *m, feData *d);
void fe_freeData(feData *d);
void fe_resetData(const feModel *m, feData *d);
// bytes held by the states made and not yet freed, all simulations together (a leak check)
size_t fe_dataBytes(void);

// names
const char *fe_bodyName(const feModel *m, int body);
const char *fe_connName(const feModel *m, int conn);
int fe_name2body(const feModel *m, const char *name);
int fe_name2conn(const feModel *m, const char *name);

#endif
