/* Inter-vehicle coupler: draw gear with slack in tension, buffers with a gap in compression
   (free play around the equilibrium, non-linear family), linear transverse stiffness and damping
   around the equilibrium. */
#include <stddef.h>

#include "conn.h"

/* the parameter layout by name (conn.h FE_CONN_TYPES) */
const feConnPar fe_connCouplerPar[] = {
  { "dir", FE_CPL_DIR, 3 }, { "slack", FE_CPL_GD, 1 }, { "k_draw", FE_CPL_KD, 1 },
  { "buffer_gap", FE_CPL_GB, 1 }, { "k_buffer", FE_CPL_KB, 1 }, { "c", FE_CPL_C, 1 },
  { "k_transverse", FE_CPL_KT, 1 }, { "c_transverse", FE_CPL_CT, 1 }, { NULL, 0, 0 }
};

void fe_connCouplerForce(const feConnCtx *c, double f[6]) {
  const double *p = c->par, *n = p + FE_CPL_DIR;
  double rel[3] = { c->disp[0] - c->disp0[0], c->disp[1] - c->disp0[1], c->disp[2] - c->disp0[2] };
  double e = feu_dot3(n, rel), v = feu_dot3(n, c->vel), t = 0;
  double cd = c->damping ? p[FE_CPL_C] : 0, ct = c->damping ? p[FE_CPL_CT] : 0;
  if (e > p[FE_CPL_GD]) {             // draw gear in tension
    t = p[FE_CPL_KD] * (e - p[FE_CPL_GD]) + cd * v;
    if (t < 0) t = 0;
  } else if (e < -p[FE_CPL_GB]) {     // buffers in compression
    t = p[FE_CPL_KB] * (e + p[FE_CPL_GB]) + cd * v;
    if (t > 0) t = 0;
  }
  for (int i = 0; i < 3; i++) {
    double tr = rel[i] - e * n[i], vt = c->vel[i] - v * n[i];
    f[i] = -t * n[i] - p[FE_CPL_KT] * tr - ct * vt;
  }
  f[3] = f[4] = f[5] = 0;
}

void fe_connCouplerStiffness(const double *par, double k[6]) {
  const double *n = par + FE_CPL_DIR;
  double ka = par[FE_CPL_KD] > par[FE_CPL_KB] ? par[FE_CPL_KD] : par[FE_CPL_KB];
  for (int i = 0; i < 3; i++) {
    k[i] = ka * n[i] * n[i] + par[FE_CPL_KT] * (1 - n[i] * n[i]);
    k[3 + i] = 0;
  }
}
