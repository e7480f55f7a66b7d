/* creep.c - the entry point of the tangential contact problem (fe_creep: input checks, Kalker
   coefficients, law selection from the registry of creep_law.h, rolling direction, work measures),
   the names of the laws and FASTSIM variants, and the low-speed creepage helpers. */
#include "creep.h"

#include <math.h>
#include <stddef.h>


typedef struct {           /* a row of the registry (creep_law.h FE_CREEP_LAWS) */
  int (*fn)(const feCreepInput *in, const feKalkerCoef *k, feCreepResult *out);
  int slip;                /* 1: the law reports the slip area fraction */
  const char *doc;
} LawRow;

static const LawRow laws[FE_CREEP_NLAW] = {
#define FE_XROW(id, name, fn, slip, text) [FE_CREEP_##id] = { fe_creep##fn, slip, text },
  FE_CREEP_LAWS(FE_XROW)
#undef FE_XROW
};

const char *const fe_creep_law_names[FE_CREEP_NLAW + 1] = {
#define FE_XNAME(id, name, fn, slip, text) [FE_CREEP_##id] = name,
  FE_CREEP_LAWS(FE_XNAME)
#undef FE_XNAME
  NULL
};

const char *const fe_fastsim_flex_names[FE_FASTSIM_NFLEX + 1] = {
#define FE_XNAME(id, name, text) [FE_FASTSIM_##id] = name,
  FE_FASTSIM_FLEXES(FE_XNAME)
#undef FE_XNAME
  NULL
};

const char *fe_creepLawDoc(int law) {
  return law >= 0 && law < FE_CREEP_NLAW ? laws[law].doc : "unknown creep law";
}

static int eval(feCreepLaw law, const feCreepInput *in, const feKalkerCoef *k, feCreepResult *r) {
  r->slip = -1.0;
  return laws[law].fn(in, k, r);
}

static int bad_input(const feCreepInput *in) {
  return !(in->a > 0.0) || !(in->b > 0.0) || !(in->G > 0.0) || !isfinite(in->a * in->b * in->G) ||
         !(in->nu >= 0.0 && in->nu <= 0.5) || !(in->mu >= 0.0) ||
         !isfinite(in->xi + in->eta + in->phi + in->N + in->mu);
}

/* fe_creep's work; with_sat = 0 leaves out->sat 0 (the contact stage does not read it) */
static int creep_solve(feCreepLaw law, const feCreepInput *in, feCreepResult *out, int with_sat) {
  *out = (feCreepResult){0};
  out->slip = -1.0;
  if ((unsigned)law >= FE_CREEP_NLAW) return FE_CREEP_ELAW;
  if (bad_input(in)) return FE_CREEP_EINPUT;
  feKalkerCoef k;
  if (in->coef) k = *in->coef;
  else fe_kalkerCoef(in->a / in->b, in->nu, &k);
  out->coef = k;
  if (!(in->N > 0.0)) return FE_CREEP_OK;

  /* rolling towards -x: evaluate in the frame turned by 180 deg about z (xi, eta and Fx, Fy change
     sign, phi and Mz do not), blended with the forward result by the weight rev */
  double rev = in->rev > 0.0 ? (in->rev < 1.0 ? in->rev : 1.0) : 0.0;
  int st;
  if (rev == 0.0) {   /* rolling forward, the usual case: the forward result alone, written in place
                         (the laws write Fx, Fy, Mz and slip only) */
    if ((st = eval(law, in, &k, out))) {
      *out = (feCreepResult){ .coef = k, .slip = -1.0 };
      return st;
    }
    if (!laws[law].slip) out->slip = -1.0;
  } else {
    feCreepResult f = {0};
    if (rev < 1.0 && (st = eval(law, in, &k, &f))) return st;
    feCreepResult bw = {0};
    if (rev > 0.0) {
      feCreepInput m = *in;
      m.xi = -in->xi;
      m.eta = -in->eta;
      if ((st = eval(law, &m, &k, &bw))) return st;
      bw.Fx = -bw.Fx;
      bw.Fy = -bw.Fy;
    }
    out->Fx = (1.0 - rev) * f.Fx + rev * bw.Fx;
    out->Fy = (1.0 - rev) * f.Fy + rev * bw.Fy;
    out->Mz = (1.0 - rev) * f.Mz + rev * bw.Mz;
    out->slip = laws[law].slip ? (1.0 - rev) * f.slip + rev * bw.slip : -1.0;
  }
  out->Tg = fabs(out->Fx * in->xi) + fabs(out->Fy * in->eta);
  out->Tg_spin = fabs(out->Mz * in->phi);
  double muN = in->mu * in->N;
  if (with_sat) out->sat = muN > 0.0 ? fe_norm2(out->Fx, out->Fy) / muN : 0.0;
  return FE_CREEP_OK;
}

int fe_creep(feCreepLaw law, const feCreepInput *in, feCreepResult *out) {
  return creep_solve(law, in, out, 1);
}

int fe_creepForces(feCreepLaw law, const feCreepInput *in, feCreepResult *out) {
  return creep_solve(law, in, out, 0);
}

const char *fe_creepStrerror(int status) {
  switch (status) {
  case FE_CREEP_OK: return "ok";
  case FE_CREEP_EINPUT: return "creep input: a, b, G must be positive, 0 <= nu <= 0.5, mu >= 0";
  case FE_CREEP_ELAW: return "unknown creep law";
  case FE_CREEP_EGRID: return "FASTSIM grid must have 1..256 cells per strip and strips";
  default: return "unknown creep status";
  }
}

double fe_creepageReferenceSpeed(double V, double vmin) {
  double v = fabs(V);
  if (!(vmin > 0.0)) vmin = FE_CREEP_VMIN;
  return v >= 2.0 * vmin ? v : vmin + v * v / (4.0 * vmin);
}

double fe_creepageBackwardWeight(double V, double vmin) {
  return 0.5 * (1.0 - V / fe_creepageReferenceSpeed(V, vmin));
}

void fe_creepages(double vx, double vy, double wz, double V, double vmin, feCreepInput *in) {
  double vr = fe_creepageReferenceSpeed(V, vmin), iv = 1.0 / vr;   /* one division for three */
  in->xi = vx * iv;
  in->eta = vy * iv;
  in->phi = wz * iv;
  in->rev = 0.5 * (1.0 - V / vr);   /* V / vr: exactly 1 rolling forward, so rev is exactly 0 */
}
