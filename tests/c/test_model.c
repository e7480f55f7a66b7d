/* Tests of model.c: the X-macro tables carve every array of a model and of a state from one block
   (sizes from the counts, zeroed, disjoint), the names and their lookups, a deep copy, the state set
   to the stored equilibrium, and the list of the equilibrium arrays. */
#include <stdint.h>
#include <string.h>

#include "compile.h"
#include "conn.h"
#include "error.h"
#include "model.h"
#include "t.h"

static char err[FE_ERRLEN];

/* a carbody "1" on a bogie "1.1" on a wheelset "1.1.1", springs "sec", "prim", "rail" */
static int three_bodies(feModel *m) {
  feBodySpec b[4] = {
    { .name = "track", .level = FE_TRACK, .parent = -1 },
    { .name = "1", .level = FE_CARBODY, .parent = -1, .ijk = { 1 }, .mass = 30000,
      .inertia = { 5e4, 1e6, 1e6 }, .pos = { 0, 0, 1.8 } },
    { .name = "1.1", .level = FE_BOGIE, .parent = 1, .ijk = { 1, 1 }, .mass = 2600,
      .inertia = { 1700, 1500, 3000 }, .pos = { 0, 0, 0.7 } },
    { .name = "1.1.1", .level = FE_WHEELSET, .parent = 2, .ijk = { 1, 1, 1 }, .mass = 1500,
      .inertia = { 800, 100, 800 }, .pos = { 0, 0, 0.46 }, .r0 = 0.46 } };
  feConnSpec c[3] = {
    { .name = "sec", .type = FE_CONN_SPRING, .a = 1, .b = 2, .load = -1, .at = { 0, 0, -1.0 } },
    { .name = "prim", .type = FE_CONN_SPRING, .a = 2, .b = 3, .load = -1, .at = { 0, 0, -0.2 } },
    { .name = "rail", .type = FE_CONN_SPRING, .a = 0, .b = 3, .load = -1 } };
  for (int i = 0; i < 3; i++) c[i].par[FE_SPRING_K + 2] = 1e6;
  return fe_compile(m, b, 4, c, 3, NULL, err, sizeof(err));
}

/* the arrays lie one after another inside the buffer, each at least its count long */
static void test_alloc_carves_one_block(void) {
  feModel m;
  memset(&m, 0, sizeof(m));
  m.nbody = 3; m.nconn = 2; m.nstate = 0; m.nnames = 16; m.nwheelset = 1; m.nwheel = 2;
  CHECK(fe_allocModel(&m) == FE_OK);
  CHECK(m.ndof == 12);                          // 6 per body but the track
  char *lo = m.buffer;
  CHECK((char *)m.body_level == lo);            // the first array starts the block
  CHECK((char *)m.body_parent >= (char *)(m.body_level + 3));
  CHECK((char *)m.conn_par >= (char *)(m.conn_ra + 3 * 2));
  CHECK((char *)m.dof_mass >= (char *)(m.conn_pitch + 2 * 2));
  CHECK((char *)m.names >= (char *)(m.dof_invmass + 12));
  CHECK((uintptr_t)m.conn_par % sizeof(double) == 0);
  int zero = 1;
  for (int k = 0; k < 12; k++) zero &= m.dof_mass[k] == 0 && m.dof_kdiag[k] == 0;
  for (int k = 0; k < 2 * FE_NPAR; k++) zero &= m.conn_par[k] == 0;
  CHECK(zero);
  fe_freeModel(&m);
  CHECK(m.buffer == NULL && m.nbody == 0);
}

static void test_names(void) {
  feModel m;
  if (!CHECK(three_bodies(&m) == FE_OK)) { printf("# %s\n", err); return; }
  CHECK(!strcmp(fe_bodyName(&m, 0), "track"));
  CHECK(!strcmp(fe_bodyName(&m, 3), "1.1.1"));
  CHECK(!strcmp(fe_connName(&m, 1), "prim"));
  CHECK(fe_name2body(&m, "1") == 1);
  CHECK(fe_name2body(&m, "1.1") == 2);
  CHECK(fe_name2body(&m, "1.1.1") == 3);
  CHECK(fe_name2body(&m, "1.2") == -1);
  CHECK(fe_name2body(&m, "") == -1);
  CHECK(fe_name2conn(&m, "sec") == 0);
  CHECK(fe_name2conn(&m, "rail") == 2);
  CHECK(fe_name2conn(&m, "1") == -1);          // a body's name is not a connection's
  CHECK(fe_name2body(&m, "sec") == -1);
  fe_freeModel(&m);
}

/* a copy owns its arrays: writing one leaves the other */
static void test_copy_is_deep(void) {
  feModel m, c;
  if (!CHECK(three_bodies(&m) == FE_OK)) return;
  CHECK(fe_copyModel(&c, &m) == FE_OK);
  CHECK(c.buffer != m.buffer);
  CHECK(c.nbody == 4 && c.ndof == 18 && c.nconn == 3);
  CHECK(c.body_mass[1] == 30000 && c.body_mass[3] == 1500);
  CHECK(!strcmp(fe_connName(&c, 2), "rail"));
  c.body_mass[1] = 1;
  c.body_qpos0[6 + 2] = -0.1;
  CHECK(m.body_mass[1] == 30000);
  CHECK(m.body_qpos0[6 + 2] == 0);
  fe_freeModel(&c);
  fe_freeModel(&m);
}

/* a state starts (and resets) at the stored equilibrium, at rest, at time and distance zero */
static void test_data_at_equilibrium(void) {
  feModel m;
  feData d;
  if (!CHECK(three_bodies(&m) == FE_OK)) return;
  for (int i = 1; i < 4; i++) m.body_qpos0[6 * i + 2] = -0.01 * i;
  CHECK(fe_makeData(&m, &d) == FE_OK);
  NEAR(d.qpos[m.body_dofadr[3] + 2], -0.03, 0);
  NEAR(d.qpos[m.body_dofadr[1] + 2], -0.01, 0);
  CHECK(d.time == 0 && d.dist == 0 && d.nstep == 0 && d.gscale == 1);
  d.qpos[2] = 5; d.qvel[3] = 1; d.time = 2; d.nstep = 7;
  fe_resetData(&m, &d);
  NEAR(d.qpos[2], -0.01, 0);
  CHECK(d.qvel[3] == 0 && d.time == 0 && d.nstep == 0);
  fe_freeData(&d);
  fe_freeModel(&m);
}

/* the equilibrium list: every E row of the table, with its key and count */
static void test_equilibrium_fields(void) {
  feModel m;
  feEquilField f[FE_NEQUIL];
  if (!CHECK(three_bodies(&m) == FE_OK)) return;
  fe_equilibriumFields(&m, f);
  CHECK(!strcmp(f[FE_EQUIL_body_qpos0].name, "body_qpos0"));
  CHECK(!strcmp(f[FE_EQUIL_body_qpos0].key, "qpos0"));
  CHECK(f[FE_EQUIL_body_qpos0].data == m.body_qpos0 && f[FE_EQUIL_body_qpos0].count == 6 * 4);
  CHECK(!strcmp(f[FE_EQUIL_conn_f0].key, "f0") && f[FE_EQUIL_conn_f0].count == 6 * 3);
  CHECK(f[FE_EQUIL_wheel_rail0].count == 6 * m.nwheelset);
  fe_freeModel(&m);
}

int main(void) {
  T_RUN(test_alloc_carves_one_block);
  T_RUN(test_names);
  T_RUN(test_copy_is_deep);
  T_RUN(test_data_at_equilibrium);
  T_RUN(test_equilibrium_fields);
  return t_done();
}
