/* Regulated dry friction (VOCO paper §2, figures 1 and 2): a serial stiffness between the body
   point A and an intermediate point I, Coulomb contact between I and B, optional free play in
   series. One DOF along a line, one DOF about an axis (centre bowl), and a plane (Lenoir link). */
#include <math.h>
#include <string.h>

#include <stddef.h>

#include "conn.h"

/* the parameter layout by name (conn.h FE_CONN_TYPES) */
const feConnPar fe_connFrictionPar[] = {
  { "dir", FE_FRIC_DIR, 3 }, { "ks", FE_FRIC_KS, 1 }, { "mu", FE_FRIC_MU, 1 }, { "F0", FE_FRIC_F0, 1 },
  { "gain", FE_FRIC_GAIN, 1 }, { "load", FE_FRIC_LOADC, 1 }, { "gap", FE_FRIC_GAP, 1 },
  { "radius", FE_FRIC_RADIUS, 1 }, { "cs", FE_FRIC_CS, 1 }, { NULL, 0, 0 }
};

const feConnPar fe_connFrictionRotPar[] = {
  { "axis", FE_FRIC_DIR, 3 }, { "ks", FE_FRIC_KS, 1 }, { "mu", FE_FRIC_MU, 1 },
  { "F0", FE_FRIC_F0, 1 }, { "gain", FE_FRIC_GAIN, 1 }, { "load", FE_FRIC_LOADC, 1 },
  { "gap", FE_FRIC_GAP, 1 }, { "radius", FE_FRIC_RADIUS, 1 }, { "cs", FE_FRIC_CS, 1 }, { NULL, 0, 0 }
};

const feConnPar fe_connFrictionPlanePar[] = {
  { "normal", FE_FPL_N, 3 }, { "t1", FE_FPL_T1, 3 }, { "t2", FE_FPL_T2, 3 }, { "ks", FE_FPL_KS, 1 },
  { "mu", FE_FPL_MU, 1 }, { "F0", FE_FPL_F0, 1 }, { "gain", FE_FPL_GAIN, 1 },
  { "load", FE_FPL_LOADC, 1 }, { "cs", FE_FPL_CS, 1 }, { NULL, 0, 0 }
};

#define CHATTER_LIMIT 12.0   // alternating slips (net of stick steps) that count as divergence

static double normal_load(const feConnCtx *c, double f0, double gain, double comp) {
  double n = f0;
  if (gain != 0) n += gain * fe_connLoad(c, (int)comp);
  return n > 0 ? n : 0;
}

static double dead_zone(double x, double gap) {
  return x > gap ? x - gap : x < -gap ? x + gap : 0;
}

/* Chatter watch: a slip opposite to the last slip (without crossing the stick branch long
   enough) adds one, a stick step removes a half, a slip in the same direction clears it. A
   physical motion cannot reverse its slip direction step after step; a step too large for the
   serial stiffness does. st: last sign and count now, next: after this step. */
static void watch(const feConnCtx *c, const double st[2], double next[2], double sign, double limit) {
  next[0] = sign != 0 ? sign : st[0];
  if (sign == 0) next[1] = st[1] > 0.5 ? st[1] - 0.5 : 0;
  else if (sign == -st[0] && limit > 0) {
    next[1] = st[1] + 1;
    if (next[1] >= CHATTER_LIMIT) fe_connDiverged(c);
  } else {
    next[1] = 0;
  }
}

/* one regulated DOF: deflection e, rate v, state st (slip, last sign, count) and its value after
   the step in next; returns the element force T (the force on b is -T along the direction) */
static double regulated(const feConnCtx *c, double e, double v, const double *st, double *next,
                        double ks, double cs, double gap, double limit) {
  double elastic = dead_zone(e - st[0], gap);     // spring A-I deflection beyond the free play
  double t = ks * elastic + (elastic != 0 ? cs * v : 0);
  double sign = t > limit ? 1 : t < -limit ? -1 : 0;
  next[0] = st[0];
  if (sign != 0) {                                // slip: A-I stays at the limit, I slides on B
    t = sign * limit;
    next[0] = e - sign * (limit / ks + gap);
  }
  watch(c, st + 1, next + 1, sign, limit);
  return t;
}

void fe_connFrictionForce(const feConnCtx *c, double f[6]) {
  const double *p = c->par, *n = p + FE_FRIC_DIR;
  double rel[3] = { c->disp[0] - c->disp0[0], c->disp[1] - c->disp0[1], c->disp[2] - c->disp0[2] };
  double limit = p[FE_FRIC_MU] * normal_load(c, p[FE_FRIC_F0], p[FE_FRIC_GAIN], p[FE_FRIC_LOADC]);
  double t = regulated(c, feu_dot3(n, rel), feu_dot3(n, c->vel), c->state, c->next, p[FE_FRIC_KS],
                       p[FE_FRIC_CS], p[FE_FRIC_GAP], limit);
  f[0] = -t * n[0]; f[1] = -t * n[1]; f[2] = -t * n[2];
  f[3] = f[4] = f[5] = 0;
}

void fe_connFrictionRotForce(const feConnCtx *c, double f[6]) {
  const double *p = c->par, *n = p + FE_FRIC_DIR;
  double rel[3] = { c->disp[3] - c->disp0[3], c->disp[4] - c->disp0[4], c->disp[5] - c->disp0[5] };
  double limit = p[FE_FRIC_MU] * p[FE_FRIC_RADIUS] *
                 normal_load(c, p[FE_FRIC_F0], p[FE_FRIC_GAIN], p[FE_FRIC_LOADC]);
  double t = regulated(c, feu_dot3(n, rel), feu_dot3(n, c->vel + 3), c->state, c->next,
                       p[FE_FRIC_KS], p[FE_FRIC_CS], p[FE_FRIC_GAP], limit);
  f[0] = f[1] = f[2] = 0;
  f[3] = -t * n[0]; f[4] = -t * n[1]; f[5] = -t * n[2];
}

/* plane: trial force ks (e - p) + cs v in (t1, t2); radial return onto the circle mu N */
void fe_connFrictionPlaneForce(const feConnCtx *c, double f[6]) {
  const double *p = c->par, *t1 = p + FE_FPL_T1, *t2 = p + FE_FPL_T2;
  const double *st = c->state;
  double *next = c->next, ks = p[FE_FPL_KS], cs = p[FE_FPL_CS];
  double rel[3] = { c->disp[0] - c->disp0[0], c->disp[1] - c->disp0[1], c->disp[2] - c->disp0[2] };
  double limit = p[FE_FPL_MU] * normal_load(c, p[FE_FPL_F0], p[FE_FPL_GAIN], p[FE_FPL_LOADC]);
  double e1 = feu_dot3(t1, rel), e2 = feu_dot3(t2, rel);
  double a = ks * (e1 - st[0]) + cs * feu_dot3(t1, c->vel);
  double b = ks * (e2 - st[1]) + cs * feu_dot3(t2, c->vel);
  double norm2 = a * a + b * b;
  if (norm2 > limit * limit) {
    double norm = sqrt(norm2), u1 = a / norm, u2 = b / norm;
    a = limit * u1;
    b = limit * u2;
    next[0] = e1 - a / ks;
    next[1] = e2 - b / ks;
    if (limit > 0 && u1 * st[2] + u2 * st[3] < -0.5) {     // slip direction reversed
      next[4] = st[4] + 1;
      if (next[4] >= CHATTER_LIMIT) fe_connDiverged(c);
    } else {
      next[4] = 0;
    }
    next[2] = u1;
    next[3] = u2;
  } else {
    memcpy(next, st, 4 * sizeof(double));
    next[4] = st[4] > 0.5 ? st[4] - 0.5 : 0;
  }
  for (int i = 0; i < 3; i++) f[i] = -(a * t1[i] + b * t2[i]);
  f[3] = f[4] = f[5] = 0;
}

void fe_connFrictionStiffness(const double *par, double k[6]) {
  const double *n = par + FE_FRIC_DIR;
  for (int i = 0; i < 3; i++) {
    k[i] = par[FE_FRIC_KS] * n[i] * n[i];
    k[3 + i] = 0;
  }
}

void fe_connFrictionRotStiffness(const double *par, double k[6]) {
  const double *n = par + FE_FRIC_DIR;
  for (int i = 0; i < 3; i++) {
    k[i] = 0;
    k[3 + i] = par[FE_FRIC_KS] * n[i] * n[i];
  }
}

void fe_connFrictionPlaneStiffness(const double *par, double k[6]) {
  const double *t1 = par + FE_FPL_T1, *t2 = par + FE_FPL_T2;
  for (int i = 0; i < 3; i++) {
    k[i] = par[FE_FPL_KS] * (t1[i] * t1[i] + t2[i] * t2[i]);
    k[3 + i] = 0;
  }
}
