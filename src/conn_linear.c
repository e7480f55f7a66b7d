/* Linear connections: the 3-axis spring-damper at a point with rotational stiffness and damping
   (bushing, also the rotational spring), the traction rod and the anti-roll bar. Forces are on
   body b, from the relative displacement b - a at the attachment point. */
#include <stddef.h>

#include "conn.h"

/* the parameter layout by name (conn.h FE_CONN_TYPES) */
const feConnPar fe_connSpringPar[] = {
  { "k", FE_SPRING_K, 3 }, { "c", FE_SPRING_C, 3 }, { "kr", FE_SPRING_KR, 3 },
  { "cr", FE_SPRING_CR, 3 }, { NULL, 0, 0 }
};

const feConnPar fe_connRodPar[] = {
  { "dir", FE_ROD_DIR, 3 }, { "k", FE_ROD_K, 1 }, { "c", FE_ROD_C, 1 }, { "length", FE_ROD_LEN, 1 }, { NULL, 0, 0 }
};

const feConnPar fe_connAntirollPar[] = {
  { "k_roll", FE_ARB_K, 1 }, { "c", FE_ARB_C, 1 }, { "torsion", FE_ARB_KT, 1 },
  { "arm", FE_ARB_ARM, 1 }, { "span", FE_ARB_SPAN, 1 }, { "k_link", FE_ARB_KLINK, 1 }, { NULL, 0, 0 }
};

void fe_connSpringForce(const feConnCtx *c, double f[6]) {
  const double *k = c->par + FE_SPRING_K, *cv = c->par + FE_SPRING_C;
  const double *kr = c->par + FE_SPRING_KR, *cr = c->par + FE_SPRING_CR;
  for (int i = 0; i < 3; i++) {
    f[i] = -k[i] * c->disp[i];
    f[3 + i] = -kr[i] * c->disp[3 + i];
    if (c->damping) {
      f[i] -= cv[i] * c->vel[i];
      f[3 + i] -= cr[i] * c->vel[3 + i];
    }
  }
}

void fe_connSpringStiffness(const double *par, double k[6]) {
  for (int i = 0; i < 3; i++) {
    k[i] = par[FE_SPRING_K + i];
    k[3 + i] = par[FE_SPRING_KR + i];
  }
}

/* traction rod / link: axial stiffness and damping along its own direction n; the extension
   n . (u_b - u_a) is the same at every point of the rod's line in small displacements */
void fe_connRodForce(const feConnCtx *c, double f[6]) {
  const double *n = c->par + FE_ROD_DIR;
  double t = c->par[FE_ROD_K] * feu_dot3(n, c->disp);
  if (c->damping) t += c->par[FE_ROD_C] * feu_dot3(n, c->vel);
  f[0] = -t * n[0]; f[1] = -t * n[1]; f[2] = -t * n[2];
  f[3] = f[4] = f[5] = 0;
}

void fe_connRodStiffness(const double *par, double k[6]) {
  const double *n = par + FE_ROD_DIR;
  for (int i = 0; i < 3; i++) {
    k[i] = par[FE_ROD_K] * n[i] * n[i];
    k[3 + i] = 0;
  }
}

/* anti-roll bar: the two vertical links see +-span * (relative roll) whatever the bounce and
   pitch, so the bar gives a pure roll moment -K phi - C dphi (K from conn.h's formula) */
void fe_connAntirollForce(const feConnCtx *c, double f[6]) {
  f[0] = f[1] = f[2] = f[4] = f[5] = 0;
  f[3] = -c->par[FE_ARB_K] * c->disp[3] - (c->damping ? c->par[FE_ARB_C] * c->vel[3] : 0);
}

void fe_connAntirollStiffness(const double *par, double k[6]) {
  for (int i = 0; i < 6; i++) k[i] = 0;
  k[3] = par[FE_ARB_K];
}
