/* The derailment stop: after every step of a run the wheels are checked against three criteria, and
   the first one met ends the run as a derailment (FE_DERAILED: which wheel, where, which criterion),
   not as a divergence: wheel lift (the vertical clearance of an unloaded wheel above its rail beyond
   a limit), the Nadal limit on Y/Q exceeded over a running distance, and flange climb (the wheel's
   lateral shift over its rail towards the flange beyond a limit). No allocation. */
#ifndef FERRO_DERAIL_H
#define FERRO_DERAIL_H

#include "model.h"

typedef enum { FE_DERAIL_NONE = 0, FE_DERAIL_LIFT, FE_DERAIL_NADAL, FE_DERAIL_CLIMB } feDerailKind;

typedef struct feDerail {
  double lift;            // wheel lift limit [m] (0: not checked)
  double nadal;           // Y/Q limit [-] (0: not checked), e.g. Nadal's (tan d - mu) / (1 + mu tan d)
  double nadal_length;    // over this distance run with Y/Q above it without a break [m]
  double climb;           // lateral shift of a wheel over its rail towards its flange [m] (0: not checked)
} feDerail;

// Nadal's limit on Y/Q for the flange angle delta [rad] and friction coefficient mu
double fe_nadalLimit(double delta, double mu);

// the vertical clearance of wheel `side` of wheelset w above its rail [m] (<= 0 in contact) and its
// lateral shift over the rail towards its flange [m], at the state (this step's rails, d->ws_rail)
void fe_wheelClearance(const feModel *m, const feData *d, int w, int side, double *lift, double *shift);

// checks the state after a step against d->run.derail (NULL: FE_OK), ds the distance run in the step:
// FE_DERAILED with d->message and d->derail_* set, or FE_OK (the Nadal distances of d->wheel_nadal
// advanced or reset)
int fe_derailCheck(const feModel *m, feData *d, double ds);

extern const char *const fe_derail_names[4];   // "none", "wheel lift", "Nadal limit", "flange climb"

#endif
