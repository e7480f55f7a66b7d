/* Tests of the load path check (loadpath.c): a body on nothing, a DOF without stiffness that gravity
   loads (a bogie on a wheelset whose spin would carry it), springs too soft for the bounds, and a
   sound vehicle that passes. */
#include <string.h>

#include "compile.h"
#include "conn.h"
#include "loadpath.h"
#include "t.h"

static char err[FE_ERRLEN];

static feBodySpec body(const char *name, int level, int parent, double mass, double x, double z) {
  feBodySpec b = { .name = name, .level = level, .parent = parent, .mass = mass,
                   .inertia = { 1000, 1000, 1000 }, .pos = { x, 0, z }, .r0 = level == FE_WHEELSET ? z : 0 };
  return b;
}

static feConnSpec spring(int a, int b, double x, double y, double z, double kx, double ky, double kz) {
  feConnSpec s = { .name = "s", .type = FE_CONN_SPRING, .a = a, .b = b, .load = -1, .at = { x, y, z } };
  s.par[FE_SPRING_K] = kx;
  s.par[FE_SPRING_K + 1] = ky;
  s.par[FE_SPRING_K + 2] = kz;
  return s;
}

/* a bogie (body 1) on a wheelset (2) held by track springs; primary springs at the bogie's CoG,
   1.28 m behind the axle */
static int bogie_on_wheelset(feModel *m, double kz_primary) {
  feBodySpec b[3] = { body("track", FE_TRACK, -1, 0, 0, 0), body("1", FE_CARBODY, -1, 2615, 0, 0.6),
                      body("1.0.1", FE_WHEELSET, 1, 1813, 1.28, 0.46) };
  b[0].inertia[0] = b[0].inertia[1] = b[0].inertia[2] = 0;
  feConnSpec c[4] = { spring(1, 2, 0, 1, 0, 1e6, 1e6, kz_primary), spring(1, 2, 0, -1, 0, 1e6, 1e6, kz_primary),
                      spring(0, 2, 0, 0.75, 0, 5e6, 5e6, 1.2e9), spring(0, 2, 0, -0.75, 0, 5e6, 5e6, 1.2e9) };
  return fe_compile(m, b, 3, c, 4, NULL, err, sizeof(err));
}

static void test_sound(void) {
  feModel m;
  CHECK(bogie_on_wheelset(&m, 1.22e6) == FE_OK);
  int st = fe_checkLoadPath(&m, NULL, err, sizeof(err));
  if (!CHECK(st == FE_OK)) printf("# %s\n", err);
  CHECK(m.conn_pitch[0] == 1 && m.conn_pitch[1] == 0);   // bogie end sees its pitch, wheelset end not
  fe_freeModel(&m);
}

/* the defect's mechanism: were the wheelset end to turn with the spin, the bogie would sink freely
   as the wheelset turns; the wheelset and its chi are named, and the bogie whose weight it is */
static void test_spin_would_carry_the_bogie(void) {
  feModel m;
  CHECK(bogie_on_wheelset(&m, 1.22e6) == FE_OK);
  m.conn_pitch[1] = m.conn_pitch[3] = 1;
  CHECK(fe_checkLoadPath(&m, NULL, err, sizeof(err)) == FE_ERROR);
  printf("# %s\n", err);
  CHECK(strstr(err, "body 1.0.1 has no stiffness in chi that carries the weight of 1 ") != NULL);
  CHECK(strstr(err, "1 z") && strstr(err, "1.0.1 chi"));
  fe_freeModel(&m);
}

static void test_unsupported(void) {
  feBodySpec b[3] = { body("track", FE_TRACK, -1, 0, 0, 0), body("1", FE_CARBODY, -1, 30000, 0, 1.8),
                      body("1.0.1", FE_WHEELSET, 1, 1813, 1.28, 0.46) };
  feConnSpec c = spring(1, 2, 0, 0, -1.34, 1e6, 1e6, 1e6);
  feModel m;
  CHECK(fe_compile(&m, b, 3, &c, 1, NULL, err, sizeof(err)) == FE_OK);
  CHECK(fe_checkLoadPath(&m, NULL, err, sizeof(err)) == FE_ERROR);
  printf("# %s\n", err);
  CHECK(strstr(err, "body 1.0.1 has no load path to the track") && strstr(err, "(nor to 1)") &&
        strstr(err, "wheel-rail contact"));
  double kground[12] = { 0 };
  kground[6 + 2] = 4e9;                                     // the wheelset on its contact: z, roll
  kground[6 + 3] = 2.25e9;
  int st = fe_checkLoadPath(&m, kground, err, sizeof(err));
  if (!CHECK(st == FE_OK)) printf("# %s\n", err);
  fe_freeModel(&m);
}

static void test_too_soft(void) {
  feModel m;
  CHECK(bogie_on_wheelset(&m, 100) == FE_OK);              // 2 x 100 N/m under 25.7 kN: 128 m
  CHECK(fe_checkLoadPath(&m, NULL, err, sizeof(err)) == FE_ERROR);
  printf("# %s\n", err);
  CHECK(strstr(err, "body 1 would move -128 m in z under gravity") != NULL);
  fe_freeModel(&m);
}

int main(void) {
  T_RUN(test_sound);
  T_RUN(test_spin_would_carry_the_bogie);
  T_RUN(test_unsupported);
  T_RUN(test_too_soft);
  return t_done();
}
