/* Non-linear elastic elements along a line: the bump stop with free play (linear or tabulated,
   defined around the equilibrium) and the tabulated spring and damper (force against deflection
   or rate, interpolated; the spring carries static load). */
#include <math.h>
#include <stddef.h>

#include "conn.h"

/* the parameter layout by name (conn.h FE_CONN_TYPES) */
const feConnPar fe_connBumpstopPar[] = {
  { "dir", FE_BUMP_DIR, 3 }, { "sides", FE_BUMP_SIDES, 1 }, { "ntab", FE_BUMP_NTAB, 1 },
  { "c", FE_BUMP_C, 1 }, { "table", FE_BUMP_TAB, 2 * FE_TAB_MAX }, { NULL, 0, 0 }
};

const feConnPar fe_connTableSpringPar[] = {
  { "dir", FE_TAB_DIR, 3 }, { "symmetric", FE_TAB_SYM, 1 }, { "ntab", FE_TAB_NTAB, 1 },
  { "c", FE_TAB_C, 1 }, { "table", FE_TAB_TAB, 2 * FE_TAB_MAX }, { NULL, 0, 0 }
};

const feConnPar fe_connTableDamperPar[] = {
  { "dir", FE_TAB_DIR, 3 }, { "symmetric", FE_TAB_SYM, 1 }, { "ntab", FE_TAB_NTAB, 1 },
  { "table", FE_TAB_TAB, 2 * FE_TAB_MAX }, { NULL, 0, 0 }
};

static void along(const double *n, double t, double f[6]) {
  f[0] = -t * n[0]; f[1] = -t * n[1]; f[2] = -t * n[2];
  f[3] = f[4] = f[5] = 0;
}

void fe_connBumpstopForce(const feConnCtx *c, double f[6]) {
  const double *p = c->par, *n = p + FE_BUMP_DIR, *tab = p + FE_BUMP_TAB;
  double rel[3] = { c->disp[0] - c->disp0[0], c->disp[1] - c->disp0[1], c->disp[2] - c->disp0[2] };
  double e = feu_dot3(n, rel), sides = p[FE_BUMP_SIDES], sign = e >= 0 ? 1 : -1, t = 0;
  double x = fabs(e);
  if (x > tab[0] && !(sides > 0 && e < 0) && !(sides < 0 && e > 0)) {
    t = fe_tableEval(tab, (int)p[FE_BUMP_NTAB], x);
    if (c->damping) t += p[FE_BUMP_C] * sign * feu_dot3(n, c->vel);
    if (t < 0) t = 0;                            // a stop pushes, never pulls
  }
  along(n, sign * t, f);
}

void fe_connBumpstopStiffness(const double *par, double k[6]) {
  const double *n = par + FE_BUMP_DIR, *tab = par + FE_BUMP_TAB;
  int nt = (int)par[FE_BUMP_NTAB];
  double slope = (tab[2 * nt - 1] - tab[2 * nt - 3]) / (tab[2 * nt - 2] - tab[2 * nt - 4]);
  for (int i = 0; i < 3; i++) { k[i] = slope * n[i] * n[i]; k[3 + i] = 0; }
}

static double table_value(const double *p, double x) {
  const double *tab = p + FE_TAB_TAB;
  int nt = (int)p[FE_TAB_NTAB];
  if (p[FE_TAB_SYM] != 0) return x >= 0 ? fe_tableEval(tab, nt, x) : -fe_tableEval(tab, nt, -x);
  return fe_tableEval(tab, nt, x);
}

void fe_connTableSpringForce(const feConnCtx *c, double f[6]) {
  const double *p = c->par, *n = p + FE_TAB_DIR;
  double t = table_value(p, feu_dot3(n, c->disp));
  if (c->damping) t += p[FE_TAB_C] * feu_dot3(n, c->vel);
  along(n, t, f);
}

/* largest slope of the table (a safe bound for the equilibration step and damping) */
void fe_connTableSpringStiffness(const double *par, double k[6]) {
  const double *n = par + FE_TAB_DIR, *tab = par + FE_TAB_TAB;
  double slope = 0;
  for (int i = 1; i < (int)par[FE_TAB_NTAB]; i++)
    slope = fmax(slope, (tab[2 * i + 1] - tab[2 * i - 1]) / (tab[2 * i] - tab[2 * i - 2]));
  for (int i = 0; i < 3; i++) { k[i] = slope * n[i] * n[i]; k[3 + i] = 0; }
}

void fe_connTableDamperForce(const feConnCtx *c, double f[6]) {
  const double *p = c->par, *n = p + FE_TAB_DIR;
  along(n, c->damping ? table_value(p, feu_dot3(n, c->vel)) : 0, f);
}

void fe_connTableDamperStiffness(const double *par, double k[6]) {
  (void)par;
  for (int i = 0; i < 6; i++) k[i] = 0;
}
