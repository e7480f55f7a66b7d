/* creep.h - tangential (creep force) problem of the wheel-rail contact ellipse: the common input and
   result (creep_law.h), the single entry point fe_creep selecting the law from the registry, the
   names of the laws and FASTSIM variants, and the low-speed creepage helpers. The laws (Kalker linear,
   Shen-Hedrick-Elkins, Polach, FASTSIM) are in creep_*.c, listed in creep_law.h.
   Conventions (SI): contact frame x = rolling direction, y = lateral, z = normal into the wheel;
   creepages are the slip velocity of the wheel relative to the rail at the contact, divided by the
   reference speed: xi = vx/V, eta = vy/V [-], phi = (omega_wheel,z - omega_rail,z)/V [1/m];
   forces Fx, Fy [N] and spin moment Mz [N m] act on the wheel (the rail receives the opposite),
   so in the linear range Fx = -G c^2 C11 xi, Fy = -G c^2 C22 eta - G c^3 C23 phi,
   Mz = G c^3 C23 eta - G c^4 C33 phi with c = sqrt(a b). */
#ifndef FERRO_CREEP_H
#define FERRO_CREEP_H

#include "creep_law.h"

/* the entry point: one law, one contact; no allocation, usable per wheel and step */
int fe_creep(feCreepLaw law, const feCreepInput *in, feCreepResult *out);
/* fe_creep without the utilisation (out->sat left 0): the contact stage's call, one square root and
   one division fewer per patch */
int fe_creepForces(feCreepLaw law, const feCreepInput *in, feCreepResult *out);
const char *fe_creepStrerror(int status);

/* the registries, NULL-terminated in enum order (luaL_checkoption lists): creep laws (feCreepLaw)
   and FASTSIM flexibilities (feFastsimFlex); fe_creepLawDoc: a law's one-line description */
extern const char *const fe_creep_law_names[FE_CREEP_NLAW + 1];
extern const char *const fe_fastsim_flex_names[FE_FASTSIM_NFLEX + 1];
const char *fe_creepLawDoc(int law);

/* low speed: reference speed V_ref = |V| for |V| >= 2 vmin, vmin + V^2/(4 vmin) below (C1, >= vmin);
   vmin <= 0 selects FE_CREEP_VMIN */
double fe_creepageReferenceSpeed(double V, double vmin);
/* weight of the backward direction, (1 - V/V_ref)/2: 0 forward, 1 backward, smooth through V = 0 */
double fe_creepageBackwardWeight(double V, double vmin);
/* creepages from the slip velocity (vx, vy) [m/s] and spin slip wz [rad/s] of wheel relative to rail
   and the rolling speed V [m/s] (signed, along +x): sets in->xi, eta, phi and rev */
void fe_creepages(double vx, double vy, double wz, double V, double vmin, feCreepInput *in);

#endif
