/* fe_contactSolve (see contact_solve.h): Newton on the two wheel loads for (z, phi) with a
   finite-difference Jacobian, alternated with a secant search of the free-rolling spin. */
#include <math.h>
#include <string.h>

#include "contact_solve.h"
#include "error.h"

typedef struct {
  const feContact *c;
  int w;
  const feSolveSpec *s;
  double q[6], v[6];
} Problem;

static void evaluate(Problem *p, feWheelResult r[2]) {
  feWheelsetKin k = { .q = p->q, .v = p->v, .V = p->s->V, .r0 = p->s->r0 };
  for (int side = 0; side < 2; side++) fe_contactWheel(p->c, p->w, side, &k, &r[side]);
}

static void load_residual(Problem *p, double res[2]) {
  feWheelResult r[2];
  evaluate(p, r);
  res[0] = r[0].out[FE_W_Q] - p->s->load;
  res[1] = r[1].out[FE_W_Q] - p->s->load;
}

/* Newton on z alone for the load of one wheel (roll prescribed) */
static int solve_one_load(Problem *p, int side) {
  double tol = 1e-7 * p->s->load;
  for (int it = 0; it < 200; it++) {
    double r[2], rz[2], hz = 1e-8;
    load_residual(p, r);
    if (fabs(r[side]) < tol) return it;
    if (r[side] <= -p->s->load) { p->q[2] -= 2e-5; continue; }
    p->q[2] += hz; load_residual(p, rz); p->q[2] -= hz;
    double dz = -r[side] / ((rz[side] - r[side]) / hz);
    p->q[2] += fmax(-5e-5, fmin(5e-5, dz));
  }
  return -1;
}

/* Newton on (z, phi) for both wheel loads; lowers the wheelset while a wheel is off its rail */
static int solve_loads(Problem *p) {
  double tol = 1e-7 * p->s->load;
  for (int it = 0; it < 200; it++) {
    double r[2], rz[2], rp[2], hz = 1e-8, hp = 1e-8;
    load_residual(p, r);
    if (fabs(r[0]) < tol && fabs(r[1]) < tol) return it;
    if (r[0] <= -p->s->load || r[1] <= -p->s->load) {   // a wheel in the air: come down
      p->q[2] -= 2e-5;
      p->q[3] += (r[0] <= -p->s->load ? 1 : -1) * 2e-5;
      continue;
    }
    p->q[2] += hz; load_residual(p, rz); p->q[2] -= hz;
    p->q[3] += hp; load_residual(p, rp); p->q[3] -= hp;
    double J[2][2] = { { (rz[0] - r[0]) / hz, (rp[0] - r[0]) / hp },
                       { (rz[1] - r[1]) / hz, (rp[1] - r[1]) / hp } };
    double det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
    if (!(fabs(det) > 0)) return -1;
    double dz = -(J[1][1] * r[0] - J[0][1] * r[1]) / det;
    double dp = -(-J[1][0] * r[0] + J[0][0] * r[1]) / det;
    double lim = 5e-5;                                   // keep Newton in its basin
    double scale = fmax(1, fmax(fabs(dz), fabs(dp)) / lim);
    p->q[2] += dz / scale;
    p->q[3] += dp / scale;
  }
  return -1;
}

static double longitudinal_force(Problem *p) {
  feWheelResult r[2];
  evaluate(p, r);
  return r[0].force[0] + r[1].force[0];
}

/* spin perturbation of free rolling: total longitudinal force zero (secant with a bracket) */
static int solve_spin(Problem *p) {
  double w0 = p->s->V / p->s->r0, a = -0.1 * w0, b = 0.1 * w0;
  p->v[4] = a; double fa = longitudinal_force(p);
  p->v[4] = b; double fb = longitudinal_force(p);
  if (!(fa * fb <= 0)) return -1;
  for (int it = 0; it < 80; it++) {
    double c = fb != fa ? b - fb * (b - a) / (fb - fa) : 0.5 * (a + b);
    if (!(c > fmin(a, b) && c < fmax(a, b))) c = 0.5 * (a + b);
    p->v[4] = c;
    double fc = longitudinal_force(p);
    if (fabs(fc) < 1e-6 * p->s->load || fabs(b - a) < 1e-12 * w0) return it;
    if (fa * fc < 0) { b = c; fb = fc; } else { a = c; fa = fc; }
  }
  return 0;
}

int fe_contactSolve(const feContact *c, int w, const feSolveSpec *s, feSolveResult *out,
                    char *err, size_t errlen) {
  Problem p = { .c = c, .w = w, .s = s };
  memset(out, 0, sizeof(*out));
  if (!(s->load > 0) || !(s->V != 0) || !(s->r0 > 0)) {
    return fe_fail(FE_ERROR, err, errlen, "solve: load, speed and r0 must be > 0");
  }
  if (s->wheel != FE_LEFT && s->wheel != FE_RIGHT) {
    return fe_fail(FE_ERROR, err, errlen, "solve: wheel must be FE_LEFT or FE_RIGHT, got %d", s->wheel);
  }
  p.q[1] = s->y;
  p.q[5] = s->yaw;
  if (c->kind != FE_CONTACT_CONE) {
    feRigid rig;
    if (fe_wheelrailRigidSolve(c->geo[w], s->y, &rig) == 0) { p.q[2] = rig.z; p.q[3] = rig.phi; }
  }
  if (s->fix_roll) p.q[3] = s->roll;
  if (s->fix_omega) p.v[4] = s->omega - s->V / s->r0;
  int total = 0;
  for (int pass = 0; pass < 4; pass++) {    // loads and spin are weakly coupled
    int n = s->fix_roll ? solve_one_load(&p, s->wheel) : solve_loads(&p);
    if (n < 0) {
      return fe_fail(FE_ERROR, err, errlen, "solve: the wheel loads did not converge at y = %g m", s->y);
    }
    int m = s->fix_omega ? 0 : solve_spin(&p);
    if (m < 0) {
      return fe_fail(FE_ERROR, err, errlen, "solve: no free-rolling spin found at y = %g m", s->y);
    }
    total += n + m;
  }
  evaluate(&p, out->wheel);
  out->z = p.q[2];
  out->phi = p.q[3];
  out->omega = s->V / s->r0 + p.v[4];
  out->iterations = total;
  return FE_OK;
}
