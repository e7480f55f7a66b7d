/* Tests of equilibrate.c against statics worked by hand: a mass on a spring settles at m g / k with
   the spring carrying m g, a beam on two unequal springs takes the lever rule's loads and its pitch,
   the step is chosen from the stiffest DOF, a state started at the equilibrium stays there, a body
   without a load path is refused by name, and fe_settle brings a displaced running state back. */
#include <math.h>
#include <string.h>

#include "compile.h"
#include "conn.h"
#include "equilibrate.h"
#include "error.h"
#include "step.h"
#include "t.h"

static char err[FE_ERRLEN];
static const double G = 9.81;

/* body "1" of mass m on a vertical spring k (damping c) to the track */
static int one_mass(feModel *m, double mass, double k, double c) {
  feBodySpec b[2] = { { .name = "track", .level = FE_TRACK, .parent = -1 },
    { .name = "1", .level = FE_CARBODY, .parent = -1, .ijk = { 1 }, .mass = mass,
      .inertia = { 10, 10, 10 }, .pos = { 0, 0, 1 } } };
  feConnSpec s = { .name = "s", .type = FE_CONN_SPRING, .a = 0, .b = 1, .load = -1 };
  s.par[FE_SPRING_K + 0] = s.par[FE_SPRING_K + 1] = s.par[FE_SPRING_K + 2] = k;
  s.par[FE_SPRING_KR + 0] = s.par[FE_SPRING_KR + 1] = s.par[FE_SPRING_KR + 2] = k;
  s.par[FE_SPRING_C + 2] = c;
  return fe_compile(m, b, 2, &s, 1, NULL, err, sizeof(err));
}

static void test_mass_on_a_spring(void) {
  feModel m;
  feEquilReport r;
  double mass = 100, k = 4e8;                  // the stiffest DOF: roll, k 1^2 + k over I = 10 kg m2
  if (!CHECK(one_mass(&m, mass, k, 5e3) == FE_OK)) return;
  int st = fe_equilibrate(&m, NULL, &r, err, sizeof(err));
  if (!CHECK(st == FE_OK)) printf("# %s\n", err);
  CHECK(r.converged);
  CHECK(r.residual < 1e-9);
  NEAR_REL(r.dt, 0.25 / sqrt(2 * k / 10), 1e-12);   // its step: w dt = 0.25
  NEAR_REL(m.body_qpos0[6 + 2], -mass * G / k, 1e-6);
  NEAR_REL(m.conn_d0[2], -mass * G / k, 1e-6);
  NEAR_REL(m.conn_f0[2], mass * G, 1e-6);      // the spring carries the weight
  NEAR(m.body_qpos0[6 + 0], 0, 1e-15);
  NEAR(m.body_qpos0[6 + 4], 0, 1e-15);
  printf("# z = %.9g m (m g / k = %.9g m) after %lld steps, %.3g s\n", m.body_qpos0[6 + 2],
         -mass * G / k, r.steps, r.time);
  fe_freeModel(&m);
}

/* a state made from the stored equilibrium does not move (with the connection damping on again) */
static void test_equilibrium_holds(void) {
  feModel m;
  feData d;
  feEquilReport r;
  if (!CHECK(one_mass(&m, 1000, 1e6, 2e4) == FE_OK)) return;
  CHECK(fe_equilibrate(&m, NULL, &r, err, sizeof(err)) == FE_OK);
  fe_makeData(&m, &d);
  double z0 = d.qpos[2], vmax = 0;
  for (int i = 0; i < 4000; i++) {
    fe_step(&m, &d);
    vmax = fmax(vmax, fabs(d.qvel[2]));
  }
  printf("# after 1 s from the equilibrium: z moved %.2e m, |dz/dt| at most %.2e m/s\n", d.qpos[2] - z0, vmax);
  NEAR(d.qpos[2], z0, 1e-9 * fabs(z0));
  CHECK(vmax < 1e-8);
  fe_freeData(&d);
  fe_freeModel(&m);
}

/* a beam of mass M with its CoG a = 2 m behind spring 1 (k1) and b = 3 m ahead of spring 2 (k2):
   F1 = M g b / (a + b), F2 = M g a / (a + b), each spring down by F / k; the beam's pitch chi from
   u(x) = z - chi x */
static void test_lever_rule(void) {
  double M = 5000, a = 2, b = 3, k1 = 2e6, k2 = 5e6;
  feBodySpec bodies[2] = { { .name = "track", .level = FE_TRACK, .parent = -1 },
    { .name = "beam", .level = FE_CARBODY, .parent = -1, .ijk = { 1 }, .mass = M,
      .inertia = { 1e3, 8e3, 8e3 }, .pos = { 0, 0, 1 } } };
  feConnSpec c[2] = {
    { .name = "k1", .type = FE_CONN_SPRING, .a = 0, .b = 1, .load = -1, .at = { a, 0, 0 } },
    { .name = "k2", .type = FE_CONN_SPRING, .a = 0, .b = 1, .load = -1, .at = { -b, 0, 0 } } };
  c[0].par[FE_SPRING_K + 2] = k1;
  c[1].par[FE_SPRING_K + 2] = k2;
  for (int i = 0; i < 2; i++) c[i].par[FE_SPRING_K + 0] = c[i].par[FE_SPRING_K + 1] = 1e6;
  feModel m;
  feEquilReport r;
  if (!CHECK(fe_compile(&m, bodies, 2, c, 2, NULL, err, sizeof(err)) == FE_OK)) return;
  if (!CHECK(fe_equilibrate(&m, NULL, &r, err, sizeof(err)) == FE_OK)) { printf("# %s\n", err); return; }
  double F1 = M * G * b / (a + b), F2 = M * G * a / (a + b), u1 = -F1 / k1, u2 = -F2 / k2;
  double chi = -(u1 - u2) / (a + b), z = u2 + (u1 - u2) * b / (a + b);
  NEAR_REL(m.conn_f0[2], F1, 1e-6);
  NEAR_REL(m.conn_f0[6 + 2], F2, 1e-6);
  NEAR_REL(m.body_qpos0[6 + 2], z, 1e-6);
  NEAR_REL(m.body_qpos0[6 + 4], chi, 1e-6);
  fe_freeModel(&m);
}

/* a body joined to nothing that carries its weight */
static void test_no_load_path(void) {
  feBodySpec b[3] = { { .name = "track", .level = FE_TRACK, .parent = -1 },
    { .name = "1", .level = FE_CARBODY, .parent = -1, .mass = 100, .inertia = { 1, 1, 1 }, .pos = { 0, 0, 1 } },
    { .name = "2", .level = FE_CARBODY, .parent = -1, .mass = 100, .inertia = { 1, 1, 1 }, .pos = { 5, 0, 1 } } };
  feConnSpec s = { .name = "s", .type = FE_CONN_SPRING, .a = 0, .b = 1, .load = -1 };
  for (int k = 0; k < 3; k++) s.par[FE_SPRING_K + k] = s.par[FE_SPRING_KR + k] = 1e6;
  feModel m;
  feEquilReport r;
  if (!CHECK(fe_compile(&m, b, 3, &s, 1, NULL, err, sizeof(err)) == FE_OK)) return;
  CHECK(fe_equilibrate(&m, NULL, &r, err, sizeof(err)) == FE_ERROR);
  CHECK(strstr(err, "body 2 has no load path to the track") != NULL);
  if (!strstr(err, "body 2")) printf("#   message: %s\n", err);
  fe_freeModel(&m);
}

/* displaced by 1 mm and moving, a state settles back to m g / k at rest; its time is kept */
static void test_settle(void) {
  feModel m;
  feData d;
  feEquilReport r;
  double mass = 1000, k = 1e6;
  if (!CHECK(one_mass(&m, mass, k, 0) == FE_OK)) return;
  CHECK(fe_equilibrate(&m, NULL, &r, err, sizeof(err)) == FE_OK);
  fe_makeData(&m, &d);
  d.time = 3;
  d.qpos[2] += 1e-3;
  d.qvel[2] = 0.05;
  int st = fe_settle(&m, &d, 20, &r, err, sizeof(err));
  if (!CHECK(st == FE_OK)) printf("# %s\n", err);
  CHECK(r.converged);
  CHECK(r.kinetic < 0.5 * mass * 1e-8);
  // at rest means an rms velocity below 1e-4 m/s: critically damped, the position is then within
  // about v / w of the equilibrium (twice that allowed)
  NEAR(d.qpos[2], -mass * G / k, 2 * 1e-4 / sqrt(k / mass));
  CHECK(d.qvel[2] == 0 && d.time == 3);
  fe_freeData(&d);
  fe_freeModel(&m);
}

int main(void) {
  T_RUN(test_mass_on_a_spring);
  T_RUN(test_equilibrium_holds);
  T_RUN(test_lever_rule);
  T_RUN(test_no_load_path);
  T_RUN(test_settle);
  return t_done();
}
