/* Tests of compile.c: a small vehicle compiled from its spec gives the flat arrays worked out by
   hand (DOF addresses and masses, attachment arms from each CoG, axlebox pitch weights, the diagonal
   stiffness of the springs, shared track terms, evaluation order), and bad specs are refused with
   the body, connection and field named. */
#include <string.h>

#include "compile.h"
#include "conn.h"
#include "error.h"
#include "t.h"

static char err[FE_ERRLEN];

static const double KX = 1e5, KY = 2e5, KZ = 1e6;   // primary spring stiffness [N/m]

/* carbody "1" on two wheelsets "1.1" (x = +5 m) and "1.2" (x = -5 m), each by two springs at
   y = +-1 m, 0.8 m below the carbody's CoG; each wheelset on the track by one spring "rail" */
static int two_axle(feModel *m, feConnSpec *c, int *nconn) {
  feBodySpec b[4] = {
    { .name = "track", .level = FE_TRACK, .parent = -1 },
    { .name = "1", .level = FE_CARBODY, .parent = -1, .ijk = { 1 }, .mass = 20000,
      .inertia = { 3e4, 4e5, 4e5 }, .pos = { 0, 0, 1.26 } },
    { .name = "1.1", .level = FE_WHEELSET, .parent = 1, .ijk = { 1, 1 }, .mass = 1400,
      .inertia = { 700, 90, 700 }, .pos = { 5, 0, 0.46 }, .r0 = 0.46 },
    { .name = "1.2", .level = FE_WHEELSET, .parent = 1, .ijk = { 1, 2 }, .mass = 1400,
      .inertia = { 700, 90, 700 }, .pos = { -5, 0, 0.46 }, .r0 = 0.46 } };
  int n = 0;
  for (int w = 0; w < 2; w++)
    for (int side = -1; side <= 1; side += 2) {
      feConnSpec s = { .name = w ? "p2" : "p1", .type = FE_CONN_SPRING, .a = 1, .b = 2 + w,
                       .load = -1, .at = { w ? -5 : 5, side, -0.8 } };
      s.par[FE_SPRING_K + 0] = KX; s.par[FE_SPRING_K + 1] = KY; s.par[FE_SPRING_K + 2] = KZ;
      c[n++] = s;
    }
  for (int w = 0; w < 2; w++) {
    feConnSpec t = { .name = w ? "rail2" : "rail1", .type = FE_CONN_SPRING, .a = 0, .b = 2 + w,
                     .load = -1, .at = { 0.5, 0, 0 } };
    t.par[FE_SPRING_K + 2] = 3 * KZ;
    c[n++] = t;
  }
  *nconn = n;
  return fe_compile(m, b, 4, c, n, NULL, err, sizeof(err));
}

static void test_sizes_and_bodies(void) {
  feModel m;
  feConnSpec c[8];
  int n;
  if (!CHECK(two_axle(&m, c, &n) == FE_OK)) { printf("# %s\n", err); return; }
  CHECK(m.nbody == 4 && m.ndof == 18 && m.nconn == 6 && m.nstate == 0);
  CHECK(m.nwheelset == 2 && m.nwheel == 4);
  CHECK(m.wheelset_body[0] == 2 && m.wheelset_body[1] == 3);
  CHECK(m.body_dofadr[0] == -1 && m.body_dofadr[1] == 0 && m.body_dofadr[2] == 6 && m.body_dofadr[3] == 12);
  CHECK(m.body_level[1] == FE_CARBODY && m.body_level[3] == FE_WHEELSET && m.body_parent[3] == 1);
  CHECK(m.body_ijk[3 * 3 + 1] == 2);
  NEAR(m.body_r0[2], 0.46, 0);
  const double want[6] = { 1400, 1400, 1400, 700, 90, 700 };
  for (int k = 0; k < 6; k++) {
    NEAR(m.dof_mass[6 + k], want[k], 0);
    NEAR(m.dof_invmass[6 + k], 1 / want[k], 1e-15);
  }
  NEAR(m.dof_mass[0], 20000, 0);
  NEAR(m.dof_mass[4], 4e5, 0);
  CHECK(fe_name2body(&m, "1.2") == 3 && fe_name2conn(&m, "rail2") == 5);
  NEAR(m.opt.dt, 2.5e-4, 0);                   // fe_defaultOption
  NEAR(m.opt.gravity, 9.81, 0);
  fe_freeModel(&m);
}

/* arms from each CoG; the track's end is the rail-level point under body b */
static void test_arms_and_pitch(void) {
  feModel m;
  feConnSpec c[8];
  int n;
  if (!CHECK(two_axle(&m, c, &n) == FE_OK)) return;
  // connection 1: carbody (0, 0, 1.26) + (5, 1, -0.8) = (5, 1, 0.46), the CoG of wheelset 1.1
  NEAR(m.conn_ra[3 * 1 + 0], 5, 0); NEAR(m.conn_ra[3 * 1 + 1], 1, 0); NEAR(m.conn_ra[3 * 1 + 2], -0.8, 0);
  NEAR(m.conn_rb[3 * 1 + 0], 0, 1e-15); NEAR(m.conn_rb[3 * 1 + 1], 1, 1e-15); NEAR(m.conn_rb[3 * 1 + 2], 0, 1e-15);
  // connection 5 (track to 1.2): rail level under 1.2 is (-5, 0, 0); + (0.5, 0, 0) from the CoG (-5, 0, 0.46)
  NEAR(m.conn_rb[3 * 5 + 0], 0.5, 1e-15); NEAR(m.conn_rb[3 * 5 + 1], 0, 0); NEAR(m.conn_rb[3 * 5 + 2], -0.46, 1e-15);
  // an end on a wheelset is an axlebox: its pitch weight is 0 (the wheelset's spin)
  CHECK(m.conn_pitch[2 * 0] == 1 && m.conn_pitch[2 * 0 + 1] == 0);
  CHECK(m.conn_pitch[2 * 4] == 1 && m.conn_pitch[2 * 4 + 1] == 0);
  // the point's lateral position and height above rail: (+-1, 1.26 - 0.8)
  NEAR(m.conn_rho[2 * 0], -1, 0); NEAR(m.conn_rho[2 * 0 + 1], 0.46, 1e-15);
  const double par[6] = { KX, KY, KZ, 0, 0, 0 };
  for (int k = 0; k < 6; k++) NEAR(m.conn_par[FE_NPAR * 0 + k], par[k], 0);
  fe_freeModel(&m);
}

/* diagonal stiffness of the carbody from four springs at (+-5, +-1, -0.8): roll ky rz^2 + kz ry^2,
   pitch kx rz^2 + kz rx^2, yaw kx ry^2 + ky rx^2, each times four; the wheelset's spin gets none */
static void test_diagonal_stiffness(void) {
  feModel m;
  feConnSpec c[8];
  int n;
  if (!CHECK(two_axle(&m, c, &n) == FE_OK)) return;
  const double *k = m.dof_kdiag;
  NEAR(k[0], 4 * KX, 0); NEAR(k[1], 4 * KY, 0); NEAR(k[2], 4 * KZ, 0);
  NEAR_REL(k[3], 4 * (KY * 0.64 + KZ * 1), 1e-14);
  NEAR_REL(k[4], 4 * (KX * 0.64 + KZ * 25), 1e-14);
  NEAR_REL(k[5], 4 * (KX * 1 + KY * 25), 1e-14);
  const double *kw = m.dof_kdiag + 6;       // wheelset 1.1: two springs at rb = (0, +-1, 0), the rail spring
  NEAR(kw[2], 2 * KZ + 3 * KZ, 0);
  NEAR_REL(kw[3], 2 * KZ * 1 + 3 * KZ * 0, 1e-14);
  NEAR(kw[4], 0, 0);
  NEAR_REL(kw[5], 2 * KX * 1, 1e-14);
  fe_freeModel(&m);
}

/* springs between the same bodies at the same abscissa share their track terms; loading connections
   are evaluated first */
static void test_shared_terms_and_order(void) {
  feModel m;
  feConnSpec c[8];
  int n;
  if (!CHECK(two_axle(&m, c, &n) == FE_OK)) return;
  CHECK(m.conn_geosrc[0] == 0 && m.conn_geosrc[1] == 0);
  CHECK(m.conn_geosrc[2] == 2 && m.conn_geosrc[3] == 2);
  CHECK(m.conn_geosrc[4] == 4 && m.conn_geosrc[5] == 5);
  fe_freeModel(&m);
  feBodySpec bodies[3] = {
    { .name = "track", .level = FE_TRACK, .parent = -1 },
    { .name = "1", .level = FE_CARBODY, .parent = -1, .mass = 1, .inertia = { 1, 1, 1 } },
    { .name = "2", .level = FE_CARBODY, .parent = -1, .mass = 1, .inertia = { 1, 1, 1 } } };
  feConnSpec cs[3] = {
    { .name = "f", .type = FE_CONN_SPRING, .a = 1, .b = 2, .load = 2 },
    { .name = "s1", .type = FE_CONN_SPRING, .a = 0, .b = 1, .load = -1 },
    { .name = "s2", .type = FE_CONN_SPRING, .a = 0, .b = 2, .load = -1 } };
  if (!CHECK(fe_compile(&m, bodies, 3, cs, 3, NULL, err, sizeof(err)) == FE_OK)) return;
  CHECK(m.conn_order[0] == 1 && m.conn_order[1] == 2 && m.conn_order[2] == 0);
  CHECK(m.conn_load[0] == 2 && m.conn_load[1] == -1);
  fe_freeModel(&m);
}

static int refused(const feBodySpec *b, int nb, const feConnSpec *c, int nc, const char *want) {
  feModel m;
  err[0] = 0;
  int st = fe_compile(&m, b, nb, c, nc, NULL, err, sizeof(err));
  if (st == FE_OK) fe_freeModel(&m);
  int ok = st == FE_ERROR && strstr(err, want) != NULL;
  if (!ok) printf("#   message: %s\n", err);
  return ok;
}

static void test_refused_with_the_field_named(void) {
  feBodySpec b[2] = {
    { .name = "track", .level = FE_TRACK, .parent = -1 },
    { .name = "1.1", .level = FE_WHEELSET, .parent = -1, .mass = 1000, .inertia = { 1, 1, 1 }, .r0 = 0 } };
  CHECK(refused(b, 2, NULL, 0, "body 1.1: field 'r0' must be a finite number > 0, got 0"));
  b[1].r0 = 0.46;
  b[1].inertia[1] = NAN;
  CHECK(refused(b, 2, NULL, 0, "body 1.1: field 'inertia[2]'"));
  b[1].inertia[1] = 1;
  feConnSpec c = { .name = "k", .type = FE_CONN_SPRING, .a = 1, .b = 1, .load = -1 };
  CHECK(refused(b, 2, &c, 1, "connection k joins body 1 to itself"));
  c.a = 1; c.b = 0;
  CHECK(refused(b, 2, &c, 1, "connection k: the track must be its first body"));
  c.a = 0; c.b = 1; c.at[2] = INFINITY;
  CHECK(refused(b, 2, &c, 1, "connection k: field 'at[3]' is not finite"));
  c.at[2] = 0; c.type = FE_CONN_NTYPE;
  CHECK(refused(b, 2, &c, 1, "connection k: unknown type"));
  CHECK(refused(b, 1, NULL, 0, "at least one body besides the track"));
}

/* counts and indices among the parameters are checked before any force reads them: a table of
   more points than FE_TAB_MAX would read past the connection's row into the next ones */
static void test_counts_and_indices_checked(void) {
  feBodySpec b[3] = {
    { .name = "track", .level = FE_TRACK, .parent = -1 },
    { .name = "1", .level = FE_CARBODY, .parent = -1, .mass = 1e4, .inertia = { 1, 1, 1 }, .pos = { 0, 0, 1 } },
    { .name = "1.1", .level = FE_BOGIE, .parent = 1, .mass = 1e3, .inertia = { 1, 1, 1 }, .pos = { 5, 0, 0.6 } } };
  feConnSpec c = { .name = "tab", .type = FE_CONN_TABLE_SPRING, .a = 0, .b = 1, .load = -1, .par = { 0, 0, 1 } };
  feModel m;
  const double counts[] = { 2 * FE_TAB_MAX, FE_TAB_MAX + 1, 1, 2.5, 1e300, -1, NAN };
  for (size_t i = 0; i < sizeof(counts) / sizeof(*counts); i++) {
    c.par[FE_TAB_NTAB] = counts[i];
    int st = fe_compile(&m, b, 3, &c, 1, NULL, err, sizeof(err));
    if (st == FE_OK) fe_freeModel(&m);
    if (!CHECK(st == FE_ERROR && strstr(err, "connection tab") &&
          (strstr(err, "table points") || strstr(err, "not finite")))) printf("#   count %g: %s\n", counts[i], err);
  }
  c.par[FE_TAB_NTAB] = FE_TAB_MAX;
  for (int k = 0; k < FE_TAB_MAX; k++) c.par[FE_TAB_TAB + 2 * k] = k;
  CHECK(fe_compile(&m, b, 3, &c, 1, NULL, err, sizeof(err)) == FE_OK);
  fe_freeModel(&m);
  feConnSpec s = { .name = "stop", .type = FE_CONN_BUMPSTOP, .a = 1, .b = 2, .load = -1, .par = { 0, 1, 0 } };
  s.par[FE_BUMP_NTAB] = 4800;
  CHECK(fe_compile(&m, b, 3, &s, 1, NULL, err, sizeof(err)) == FE_ERROR && strstr(err, "connection stop"));
  s.par[FE_BUMP_NTAB] = 2;
  s.par[FE_BUMP_SIDES] = 7;
  CHECK(fe_compile(&m, b, 3, &s, 1, NULL, err, sizeof(err)) == FE_ERROR && strstr(err, "sides"));
  feConnSpec f = { .name = "fric", .type = FE_CONN_FRICTION, .a = 1, .b = 2, .load = -1, .par = { 1, 0, 0 } };
  f.par[FE_FRIC_KS] = 1e6; f.par[FE_FRIC_MU] = 0.3; f.par[FE_FRIC_F0] = 1e3;
  f.par[FE_FRIC_LOADC] = 99;
  CHECK(fe_compile(&m, b, 3, &f, 1, NULL, err, sizeof(err)) == FE_ERROR && strstr(err, "load component"));
  f.par[FE_FRIC_LOADC] = 2; f.par[FE_FRIC_GAIN] = 1;
  CHECK(fe_compile(&m, b, 3, &f, 1, NULL, err, sizeof(err)) == FE_ERROR && strstr(err, "load_from"));
}

/* a bogie hangs from a carbody, never from the track or from a later body; options are bounded */
static void test_parents_and_options_checked(void) {
  feBodySpec b[3] = {
    { .name = "track", .level = FE_TRACK, .parent = -1 },
    { .name = "1", .level = FE_CARBODY, .parent = -1, .mass = 1e4, .inertia = { 1, 1, 1 }, .pos = { 0, 0, 1 } },
    { .name = "1.1", .level = FE_BOGIE, .parent = 0, .mass = 1e3, .inertia = { 1, 1, 1 }, .pos = { 5, 0, 0.6 } } };
  feModel m;
  CHECK(fe_compile(&m, b, 3, NULL, 0, NULL, err, sizeof(err)) == FE_ERROR && strstr(err, "body 1.1: parent"));
  b[2].parent = 1;
  b[1].parent = 2;
  CHECK(fe_compile(&m, b, 3, NULL, 0, NULL, err, sizeof(err)) == FE_ERROR && strstr(err, "body 1: parent"));
  b[1].parent = -1;
  feOption o;
  fe_defaultOption(&o);
  o.max_disp = NAN;
  CHECK(fe_compile(&m, b, 3, NULL, 0, &o, err, sizeof(err)) == FE_ERROR && strstr(err, "max_disp"));
  fe_defaultOption(&o);
  o.dt = 1e300;
  CHECK(fe_compile(&m, b, 3, NULL, 0, &o, err, sizeof(err)) == FE_ERROR && strstr(err, "'dt'"));
  fe_defaultOption(&o);
  CHECK(fe_compile(&m, b, 3, NULL, 0, &o, err, sizeof(err)) == FE_OK);
  fe_freeModel(&m);
}

/* body and connection counts bounded (FE_BODY_MAX, FE_CONN_MAX), checked before any body is read */
static void test_count_limits(void) {
  int nb = FE_BODY_MAX + 2;   // the track and one body more than the limit
  feBodySpec *b = calloc((size_t)nb, sizeof *b);
  CHECK(b != NULL);
  b[0] = (feBodySpec){ .name = "track", .level = FE_TRACK, .parent = -1 };
  for (int i = 1; i < nb; i++)
    b[i] = (feBodySpec){ .name = "c", .level = FE_CARBODY, .parent = -1, .mass = 1e4, .inertia = { 1, 1, 1 } };
  CHECK(refused(b, nb, NULL, 0, "100001 bodies, at most 100000 (besides the track)"));
  int nc = FE_CONN_MAX + 1;
  feConnSpec *c = calloc((size_t)nc, sizeof *c);
  CHECK(c != NULL);
  CHECK(refused(b, 2, c, nc, "1000001 connections, at most 1000000"));
  free(b); free(c);
}

int main(void) {
  T_RUN(test_sizes_and_bodies);
  T_RUN(test_arms_and_pitch);
  T_RUN(test_diagonal_stiffness);
  T_RUN(test_shared_terms_and_order);
  T_RUN(test_refused_with_the_field_named);
  T_RUN(test_counts_and_indices_checked);
  T_RUN(test_parents_and_options_checked);
  T_RUN(test_count_limits);
  return t_done();
}
