/* Air spring with reservoir: the standard three-element vertical model (bellows stiffness k1 in
   parallel with the reservoir stiffness k2 in series with the orifice damping c), plus linear
   shear and bending terms. It carries the static load through k1 (linear family). */
#include <math.h>
#include <stddef.h>

#include "conn.h"

/* the parameter layout by name (conn.h FE_CONN_TYPES) */
const feConnPar fe_connAirspringPar[] = {
  { "k1", FE_AIR_K1, 1 }, { "k2", FE_AIR_K2, 1 }, { "c", FE_AIR_C, 1 }, { "kx", FE_AIR_KX, 1 },
  { "ky", FE_AIR_KY, 1 }, { "cy", FE_AIR_CY, 1 }, { "kr", FE_AIR_KR, 3 }, { NULL, 0, 0 }
};

void fe_connAirspringForce(const feConnCtx *c, double f[6]) {
  const double *p = c->par, *d = c->disp, *v = c->vel;
  double k2 = p[FE_AIR_K2], branch = 0;
  const double *s = c->state;
  double e = d[2] - c->disp0[2];      // reservoir branch works around the equilibrium
  if (!c->damping || k2 <= 0) {
    c->next[0] = e;                   // equilibration: static stiffness k1 only
  } else {
    double dt = c->dt, tau = p[FE_AIR_C] / k2, a = exp(-dt / tau), e0 = e - v[2] * dt;
    c->next[0] = e - v[2] * tau + (s[0] - e0 + v[2] * tau) * a;
    branch = k2 * (e - c->next[0]);
  }
  f[0] = -p[FE_AIR_KX] * d[0];
  f[1] = -p[FE_AIR_KY] * d[1] - (c->damping ? p[FE_AIR_CY] * v[1] : 0);
  f[2] = -p[FE_AIR_K1] * d[2] - branch;
  for (int i = 0; i < 3; i++) f[3 + i] = -p[FE_AIR_KR + i] * d[3 + i];
}

void fe_connAirspringStiffness(const double *par, double k[6]) {
  k[0] = par[FE_AIR_KX];
  k[1] = par[FE_AIR_KY];
  k[2] = par[FE_AIR_K1];
  for (int i = 0; i < 3; i++) k[3 + i] = par[FE_AIR_KR + i];
}
