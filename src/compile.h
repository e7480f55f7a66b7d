/* Compiling a vehicle description (bodies and connections as plain C structs, as the Lua DSL
   hands them over) into an feModel: validation with messages naming the body, connection and
   field, derived arrays (DOF addresses, attachment arms, DOF masses, evaluation order). */
#ifndef FERRO_COMPILE_H
#define FERRO_COMPILE_H

#include "model.h"

typedef struct {
  const char *name;       // "1", "1.1", "1.1.1"; "track" for body 0
  int level;              // feBodyLevel
  int parent;             // index of the parent body, -1 if none
  int ijk[3];             // I, J, K
  double mass;            // [kg]
  double inertia[3];      // roll, pitch, yaw [kg m2]
  double pos[3];          // nominal CoG position in the vehicle frame [m]
  double r0;              // wheelset rolling radius [m]
} feBodySpec;

typedef struct {
  const char *name;       // unique connection name
  int type;               // feConnKind
  int a, b;               // bodies (0 = track)
  int load;               // connection whose force loads this one, -1 none
  double at[3];           // point from body a's CoG (track: from the rail-level point under b) [m]
  double par[FE_NPAR];    // type parameters
} feConnSpec;

#define FE_BODY_MAX 100000    // bodies of a model besides the track (a train of 14 000 cars)
#define FE_CONN_MAX 1000000   // connections of a model
#define FE_DT_MAX 0.1   // largest time step accepted [s] (the explicit scheme is stable to about 1e-3 s)

void fe_defaultOption(feOption *opt);

// bodies[0] must be the track. On error returns FE_ERROR with a message in err.
int fe_compile(feModel *m, const feBodySpec *body, int nbody, const feConnSpec *conn, int nconn,
               const feOption *opt, char *err, size_t errlen);

#endif
