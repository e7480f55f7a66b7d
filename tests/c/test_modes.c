/* Tests of the linearisation and the modal analysis against equations written by hand: a two-mass
   chain with stiffness-proportional damping (closed-form frequencies and damping ratios), a mass on
   a spring with a series-stiffness damper and one on an air spring with its reservoir (the roots of
   their cubic characteristic polynomials: the internal states enter), and a state left untouched. */
#include <complex.h>
#include <math.h>
#include <string.h>

#include "compile.h"
#include "conn.h"
#include "modes.h"
#include "step.h"
#include "t.h"

static char err[FE_ERRLEN];

static feBodySpec body(const char *name, int i, double mass) {
  feBodySpec b = { .name = name, .level = FE_CARBODY, .parent = -1, .ijk = { i, 0, 0 }, .mass = mass,
                   .inertia = { 1, 1, 1 }, .pos = { 0, 0, 1 } };
  return b;
}

static feConnSpec zspring(const char *name, int a, int b, double k, double c) {
  feConnSpec s = { .name = name, .type = FE_CONN_SPRING, .a = a, .b = b, .load = -1 };
  s.par[FE_SPRING_K + 2] = k;
  s.par[FE_SPRING_C + 2] = c;
  return s;
}

static int compile(feModel *m, const feBodySpec *b, int nb, const feConnSpec *c, int nc) {
  feOption o;
  fe_defaultOption(&o);
  o.gravity = 0;
  return fe_compile(m, b, nb, c, nc, &o, err, sizeof(err));
}

/* track -k1- m1 -k2- m2 in z, C = alpha K: omega^2 from det(K - w^2 M) = 0, zeta = alpha omega / 2 */
static void test_chain(void) {
  double m1 = 1000, m2 = 500, k1 = 2e6, k2 = 1e6, alpha = 0.004;
  feBodySpec b[3] = { { .name = "track", .level = FE_TRACK, .parent = -1 }, body("1", 1, m1), body("2", 2, m2) };
  feConnSpec c[2] = { zspring("k1", 0, 1, k1, alpha * k1), zspring("k2", 1, 2, k2, alpha * k2) };
  feModel m; feData d; feModes md;
  CHECK(compile(&m, b, 3, c, 2) == FE_OK);
  fe_makeData(&m, &d);
  feLinOption o;
  fe_defaultLinOption(&o);
  CHECK(fe_modes(&m, &d, &o, &md, err, sizeof(err)) == FE_OK);
  // m1 m2 w^4 - (m1 k2 + m2 (k1 + k2)) w^2 + k1 k2 = 0
  double pa = m1 * m2, pb = -(m1 * k2 + m2 * (k1 + k2)), pc = k1 * k2, disc = sqrt(pb * pb - 4 * pa * pc);
  double w[2] = { sqrt((-pb - disc) / (2 * pa)), sqrt((-pb + disc) / (2 * pa)) };
  int found = 0;
  for (int k = 0; k < md.nmode; k++) {
    if (md.freq[k] < 1) continue;        // the free DOFs (x, y, rotations) have zero eigenvalues
    int i = found < 2 ? found : 1;
    double wn = hypot(md.re[k], md.im[k]);
    NEAR_REL(wn, w[i], 1e-6);
    NEAR_REL(md.zeta[k], alpha * w[i] / 2, 1e-6);
    NEAR(md.share[(size_t)k * m.ndof + 2] + md.share[(size_t)k * m.ndof + 8], 1, 1e-9);   // z of both
    found++;
  }
  CHECK(found == 2);
  fe_freeModes(&md); fe_freeData(&d); fe_freeModel(&m);
}

/* max |P(lambda)| / scale over the modes with |lambda| > 1e-3 for the cubic a3 s^3 + a2 s^2 + a1 s + a0 */
static double cubic_residual(const feModes *md, const double a[4], int *count) {
  double worst = 0;
  *count = 0;
  for (int k = 0; k < md->nmode; k++) {
    double complex s = CMPLX(md->re[k], md->im[k]);
    if (cabs(s) < 1e-3) continue;
    double r = cabs(s);
    double scale = fabs(a[3]) * r * r * r + fabs(a[2]) * r * r + fabs(a[1]) * r + fabs(a[0]);
    worst = fmax(worst, cabs(((a[3] * s + a[2]) * s + a[1]) * s + a[0]) / scale);
    (*count) += md->im[k] > 0 ? 2 : 1;
  }
  return worst;
}

/* m z'' + k z + ks (z - u) = 0, c u' = ks (z - u): m c s^3 + m ks s^2 + (k + ks) c s + k ks = 0 */
static void test_series_damper(void) {
  double mass = 800, k = 1e6, c = 2e4, ks = 4e6;
  feBodySpec b[2] = { { .name = "track", .level = FE_TRACK, .parent = -1 }, body("1", 1, mass) };
  feConnSpec cs[2] = { zspring("k", 0, 1, k, 0),
                       { .name = "d", .type = FE_CONN_DAMPER, .a = 0, .b = 1, .load = -1 } };
  cs[1].par[FE_DAMP_DIR + 2] = 1;
  cs[1].par[FE_DAMP_C] = c;
  cs[1].par[FE_DAMP_KS] = ks;
  feModel m; feData d; feModes md;
  CHECK(compile(&m, b, 2, cs, 2) == FE_OK);
  fe_makeData(&m, &d);
  feLinOption o;
  fe_defaultLinOption(&o);
  CHECK(fe_modes(&m, &d, &o, &md, err, sizeof(err)) == FE_OK);
  CHECK(md.nstate == 13);               // 6 positions, 6 velocities, the damper's deflection
  double a[4] = { k * ks, (k + ks) * c, mass * ks, mass * c };
  int count;
  double res = cubic_residual(&md, a, &count);
  CHECK(count == 3);
  CHECK(res < 1e-6);
  if (res >= 1e-6) printf("#   residual %.3g\n", res);
  fe_freeModes(&md); fe_freeData(&d); fe_freeModel(&m);
}

/* air spring: bellows k1, reservoir k2 in series with the orifice c: the same cubic with k = k1, ks = k2 */
static void test_airspring(void) {
  double mass = 5000, k1 = 4e5, k2 = 6e5, c = 3e4;
  feBodySpec b[2] = { { .name = "track", .level = FE_TRACK, .parent = -1 }, body("1", 1, mass) };
  feConnSpec cs = { .name = "air", .type = FE_CONN_AIRSPRING, .a = 0, .b = 1, .load = -1 };
  cs.par[FE_AIR_K1] = k1;
  cs.par[FE_AIR_K2] = k2;
  cs.par[FE_AIR_C] = c;
  feModel m; feData d; feModes md;
  CHECK(compile(&m, b, 2, &cs, 1) == FE_OK);
  fe_makeData(&m, &d);
  feLinOption o;
  fe_defaultLinOption(&o);
  CHECK(fe_modes(&m, &d, &o, &md, err, sizeof(err)) == FE_OK);
  double a[4] = { k1 * k2, (k1 + k2) * c, mass * k2, mass * c };
  int count;
  double res = cubic_residual(&md, a, &count);
  CHECK(count == 3);
  CHECK(res < 1e-6);
  if (res >= 1e-6) printf("#   residual %.3g\n", res);
  fe_freeModes(&md); fe_freeData(&d); fe_freeModel(&m);
}

/* the linearisation observes: the state's buffer and scalars are as they were */
static void test_state_untouched(void) {
  feBodySpec b[2] = { { .name = "track", .level = FE_TRACK, .parent = -1 }, body("1", 1, 1000) };
  feConnSpec cs = zspring("k", 0, 1, 1e6, 1e3);
  feModel m; feData d; feModes md;
  CHECK(compile(&m, b, 2, &cs, 1) == FE_OK);
  fe_makeData(&m, &d);
  d.qpos[2] = 0.003;
  d.qvel[2] = -0.1;
  for (int i = 0; i < 10; i++) fe_step(&m, &d);
  void *copy = malloc(d.nbuffer);
  memcpy(copy, d.buffer, d.nbuffer);
  double t = d.time, dt = d.run.dt;
  feLinOption o;
  fe_defaultLinOption(&o);
  CHECK(fe_modes(&m, &d, &o, &md, err, sizeof(err)) == FE_OK);
  CHECK(memcmp(copy, d.buffer, d.nbuffer) == 0);
  CHECK(d.time == t && d.run.dt == dt);
  NEAR_REL(md.residual, fabs(-(1e6 * d.qpos[2] + 1e3 * d.qvel[2]) / 1000), 1e-6);   // not at rest
  o.step = 0;
  fe_freeModes(&md);
  CHECK(fe_modes(&m, &d, &o, &md, err, sizeof(err)) == FE_ERROR);
  CHECK(strstr(err, "'step'") != NULL);
  free(copy);
  fe_freeModes(&md); fe_freeData(&d); fe_freeModel(&m);
}


/* eigenvalues alone plus the least-damped mode by inverse iteration: the same eigenvalues and, for that
   mode, the same DOF shares as the full eigenvectors give (a chain of three masses, the middle one on a
   series-stiffness damper too) */
static void test_least_by_inverse_iteration(void) {
  feBodySpec b[4] = { { .name = "track", .level = FE_TRACK, .parent = -1 }, body("1", 1, 1000), body("2", 2, 600),
                      body("3", 3, 300) };
  feConnSpec c[4] = { zspring("k1", 0, 1, 2e6, 2e3), zspring("k2", 1, 2, 1e6, 1e3), zspring("k3", 2, 3, 5e5, 4e2),
                      { .name = "d", .type = FE_CONN_DAMPER, .a = 0, .b = 2, .load = -1 } };
  c[3].par[FE_DAMP_DIR + 2] = 1;
  c[3].par[FE_DAMP_C] = 5e3;
  c[3].par[FE_DAMP_KS] = 2e6;
  feModel m; feData d; feModes all, one;
  CHECK(compile(&m, b, 4, c, 4) == FE_OK);
  fe_makeData(&m, &d);
  feLinOption o;
  fe_defaultLinOption(&o);
  int least = -1;
  CHECK(fe_modes(&m, &d, &o, &all, err, sizeof(err)) == FE_OK);
  CHECK(fe_modesLeast(&m, &d, &o, 1.0, &one, &least, err, sizeof(err)) == FE_OK);
  CHECK(least >= 0 && least == fe_leastDamped(&all, 1.0));
  CHECK(one.nmode == all.nmode);
  for (int k = 0; k < all.nmode && k < one.nmode; k++) {
    NEAR(one.re[k], all.re[k], 1e-9 * (1 + fabs(all.re[k])));
    NEAR(one.im[k], all.im[k], 1e-9 * (1 + fabs(all.im[k])));
  }
  double worst = 0;
  for (int j = 0; least >= 0 && j < m.ndof; j++)
    worst = fmax(worst, fabs(one.share[(size_t)least * m.ndof + j] - all.share[(size_t)least * m.ndof + j]));
  CHECK(worst < 1e-6);
  if (worst >= 1e-6) printf("#   share difference %.3g\n", worst);
  fe_freeModes(&all); fe_freeModes(&one); fe_freeData(&d); fe_freeModel(&m);
}

int main(void) {
  T_RUN(test_chain);
  T_RUN(test_series_damper);
  T_RUN(test_airspring);
  T_RUN(test_state_untouched);
  T_RUN(test_least_by_inverse_iteration);
  return t_done();
}
