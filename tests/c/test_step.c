/* Tests of the step pipeline and the integrator against analytic results: a mass on a spring
   (period, energy without drift, logarithmic decrement), the static loads of a symmetric
   two-bogie vehicle on track springs after equilibration, and a forward stage that only observes
   (connection states and the contact's jerk rule advance in the step alone). */
#include <math.h>
#include <string.h>

#include "compile.h"
#include "conn.h"
#include "contact.h"
#include "equilibrate.h"
#include "step.h"
#include "t.h"

static char err[FE_ERRLEN];

static feBodySpec track_spec(void) {
  feBodySpec t = { .name = "track", .level = FE_TRACK, .parent = -1 };
  return t;
}

/* one body of mass m on a vertical spring k (damping c) to the track, gravity off */
static int one_mass(feModel *m, double mass, double k, double c, double dt) {
  feBodySpec b[2] = { track_spec(),
    { .name = "1", .level = FE_CARBODY, .parent = -1, .ijk = { 1, 0, 0 }, .mass = mass,
      .inertia = { 1, 1, 1 }, .pos = { 0, 0, 1 } } };
  feConnSpec s = { .name = "s", .type = FE_CONN_SPRING, .a = 0, .b = 1, .load = -1 };
  s.par[FE_SPRING_K + 2] = k;
  s.par[FE_SPRING_C + 2] = c;
  feOption o;
  fe_defaultOption(&o);
  o.dt = dt;
  o.gravity = 0;
  return fe_compile(m, b, 2, &s, 1, &o, err, sizeof(err));
}

/* period from the upward zero crossings of z over n periods */
static void test_period(void) {
  feModel m; feData d;
  double mass = 1000, k = 1e6, T = 2 * M_PI * sqrt(mass / k);
  CHECK(one_mass(&m, mass, k, 0, 1e-4) == FE_OK);
  fe_makeData(&m, &d);
  d.qpos[2] = 0.01;
  double first = -1, last = -1, prev = d.qpos[2];
  int crossings = 0;
  while (d.time < 50 * T) {
    fe_step(&m, &d);
    double z = d.qpos[2];
    if (prev < 0 && z >= 0) {
      double tc = d.time - m.opt.dt * z / (z - prev);
      if (first < 0) first = tc; else crossings++;
      last = tc;
    }
    prev = z;
  }
  NEAR_REL((last - first) / crossings, T, 1e-3);
  fe_freeData(&d); fe_freeModel(&m);
}

/* symplectic: the (modified) energy stays bounded, with no drift over 1e6 steps */
static void test_energy(void) {
  feModel m; feData d;
  double mass = 1000, k = 1e6;
  CHECK(one_mass(&m, mass, k, 0, 1e-4) == FE_OK);
  fe_makeData(&m, &d);
  d.qpos[2] = 0.01;
  double e0 = 0.5 * k * 0.01 * 0.01, emax = 0, emin = 1e300, early = 0, late = 0;
  for (long i = 0; i < 1000000; i++) {
    fe_step(&m, &d);
    double e = 0.5 * mass * d.qvel[2] * d.qvel[2] + 0.5 * k * d.qpos[2] * d.qpos[2];
    emax = fmax(emax, e); emin = fmin(emin, e);
    if (i < 100000) early = fmax(early, e);
    if (i >= 900000) late = fmax(late, e);
  }
  CHECK((emax - emin) / e0 < 0.05);               // bounded oscillation of order omega·dt
  NEAR_REL(late, early, 1e-6);                    // no secular drift
  fe_freeData(&d); fe_freeModel(&m);
}

/* damped free decay: logarithmic decrement gives back the damping ratio */
static void test_decrement(void) {
  feModel m; feData d;
  double mass = 1000, k = 1e6, zeta = 0.05, c = 2 * zeta * sqrt(k * mass);
  CHECK(one_mass(&m, mass, k, c, 1e-4) == FE_OK);
  fe_makeData(&m, &d);
  d.qpos[2] = 0.01;
  double peaks[8]; int np = 0;
  double z1 = d.qpos[2], z2 = z1;
  while (np < 8 && d.time < 10) {
    fe_step(&m, &d);
    double z = d.qpos[2];
    if (z2 < z1 && z1 > z && z1 > 0) peaks[np++] = z1;
    z2 = z1; z1 = z;
  }
  CHECK(np == 8);
  double delta = log(peaks[0] / peaks[7]) / 7;
  double zeta_measured = delta / sqrt(4 * M_PI * M_PI + delta * delta);
  NEAR_REL(zeta_measured, zeta, 0.01);
  fe_freeData(&d); fe_freeModel(&m);
}

/* carbody on two bogies, each on four track springs (one per corner) */
static void test_static_loads(void) {
  double mc = 32000, mb = 2615, kz_sec = 430e3, kz_track = 2 * 1220e3, g = 9.81;
  feBodySpec b[4] = { track_spec(),
    { .name = "1", .level = FE_CARBODY, .parent = -1, .ijk = { 1 }, .mass = mc,
      .inertia = { 56.8e3, 1970e3, 1970e3 }, .pos = { 0, 0, 1.8 } },
    { .name = "1.1", .level = FE_BOGIE, .parent = 1, .ijk = { 1, 1 }, .mass = mb,
      .inertia = { 1722, 1476, 3067 }, .pos = { 9.5, 0, 0.6 } },
    { .name = "1.2", .level = FE_BOGIE, .parent = 1, .ijk = { 1, 2 }, .mass = mb,
      .inertia = { 1722, 1476, 3067 }, .pos = { -9.5, 0, 0.6 } } };
  feConnSpec c[12];
  int n = 0;
  for (int j = 0; j < 2; j++)
    for (int side = -1; side <= 1; side += 2) {
      feConnSpec s = { .name = "sec", .type = FE_CONN_SPRING, .a = 1, .b = 2 + j, .load = -1,
                       .at = { j ? -9.5 : 9.5, side * 1.0, -1.0 } };
      s.par[FE_SPRING_K + 0] = s.par[FE_SPRING_K + 1] = 160e3;
      s.par[FE_SPRING_K + 2] = kz_sec;
      s.par[FE_SPRING_C + 2] = 20e3;
      c[n++] = s;
      for (int ax = -1; ax <= 1; ax += 2) {
        feConnSpec t = { .name = "trk", .type = FE_CONN_SPRING, .a = 0, .b = 2 + j, .load = -1,
                         .at = { ax * 1.28, side * 1.0, 0 } };
        t.par[FE_SPRING_K + 0] = t.par[FE_SPRING_K + 1] = 5e6;
        t.par[FE_SPRING_K + 2] = kz_track;
        c[n++] = t;
      }
    }
  feModel m;
  CHECK(fe_compile(&m, b, 4, c, n, NULL, err, sizeof(err)) == FE_OK);
  feEquilReport r;
  int st = fe_equilibrate(&m, NULL, &r, err, sizeof(err));
  if (!CHECK(st == FE_OK)) printf("# %s\n", err);
  double w = (mc + 2 * mb) * g;
  for (int k = 0; k < n; k++)
    if (m.conn_body[2 * k] == 0) NEAR_REL(m.conn_f0[6 * k + 2], w / 8, 1e-3);
  double z_bogie = -(mc / 2 + mb) * g / (4 * kz_track);
  double z_car = z_bogie - (mc / 2) * g / (2 * kz_sec);
  NEAR_REL(m.body_qpos0[6 * 2 + 2], z_bogie, 5e-3);
  NEAR_REL(m.body_qpos0[6 * 1 + 2], z_car, 5e-3);
  NEAR(m.body_qpos0[6 * 1 + 4], 0, 1e-9);          // no pitch of a symmetric car
  fe_freeModel(&m);
}

/* bad input gives a message naming the body and the field */
static void test_errors(void) {
  feModel m;
  feBodySpec b[2] = { track_spec(),
    { .name = "1", .level = FE_CARBODY, .parent = -1, .mass = -3, .inertia = { 1, 1, 1 } } };
  CHECK(fe_compile(&m, b, 2, NULL, 0, NULL, err, sizeof(err)) == FE_ERROR);
  CHECK(strstr(err, "body 1") && strstr(err, "mass"));
  b[1].mass = 10;
  b[1].inertia[2] = NAN;
  CHECK(fe_compile(&m, b, 2, NULL, 0, NULL, err, sizeof(err)) == FE_ERROR);
  CHECK(strstr(err, "inertia[3]") != NULL);
  b[1].inertia[2] = 1;
  feConnSpec s = { .name = "bad", .type = FE_CONN_SPRING, .a = 0, .b = 5, .load = -1 };
  CHECK(fe_compile(&m, b, 2, &s, 1, NULL, err, sizeof(err)) == FE_ERROR);
  CHECK(strstr(err, "bad") && strstr(err, "does not exist"));
}

/* a run pushed past its bounds stops with the body, the DOF and the time */
static void test_divergence(void) {
  feModel m; feData d;
  CHECK(one_mass(&m, 1, 1e8, 0, 1e-3) == FE_OK);   // omega·dt = 10: unstable
  fe_makeData(&m, &d);
  d.qpos[2] = 1e-3;
  int st = FE_OK;
  for (int i = 0; i < 1000 && st == FE_OK; i++) st = fe_step(&m, &d);
  CHECK(st == FE_DIVERGED);
  CHECK(strstr(d.message, "body 1") && strstr(d.message, "DOF z") && strstr(d.message, "t ="));
  fe_freeData(&d); fe_freeModel(&m);
}


/* one stateful connection of type `type` from the track to body 1 (conn 0 is the base spring) */
static int stateful_conn(int type, feConnSpec *s) {
  *s = (feConnSpec){ .name = fe_conn_types[type].name, .type = type, .a = 0, .b = 1, .load = -1,
                     .at = { 0.3, -0.2, 0.1 } };
  double *p = s->par;
  switch (type) {
  case FE_CONN_FRICTION:        // along x, slipping under the initial velocity, with free play
    p[FE_FRIC_DIR] = 1; p[FE_FRIC_KS] = 5e7; p[FE_FRIC_MU] = 0.3; p[FE_FRIC_F0] = 1000;
    p[FE_FRIC_GAP] = 1e-3; p[FE_FRIC_RADIUS] = 1; p[FE_FRIC_CS] = 1e3;
    return 1;
  case FE_CONN_FRICTION_ROT:    // about z (a centre bowl)
    p[FE_FRIC_DIR + 2] = 1; p[FE_FRIC_KS] = 5e6; p[FE_FRIC_MU] = 0.3; p[FE_FRIC_F0] = 2000;
    p[FE_FRIC_RADIUS] = 0.1;
    return 1;
  case FE_CONN_FRICTION_PLANE:  // the horizontal plane, loaded by the base spring's force
    p[FE_FPL_N + 2] = 1; p[FE_FPL_T1] = 1; p[FE_FPL_T2 + 1] = 1; p[FE_FPL_KS] = 5e7;
    p[FE_FPL_MU] = 0.3; p[FE_FPL_F0] = 500; p[FE_FPL_GAIN] = 1e-2; p[FE_FPL_LOADC] = 6;
    s->load = 0;
    return 1;
  case FE_CONN_DAMPER:          // Maxwell element with blow-off
    p[FE_DAMP_DIR + 2] = 1; p[FE_DAMP_C] = 1e4; p[FE_DAMP_KS] = 1e6; p[FE_DAMP_FB] = 300;
    p[FE_DAMP_C2] = 1e3;
    return 1;
  case FE_CONN_AIRSPRING:       // bellows and reservoir
    p[FE_AIR_K1] = 1e5; p[FE_AIR_K2] = 2e5; p[FE_AIR_C] = 1e4; p[FE_AIR_KX] = 1e3;
    p[FE_AIR_KY] = 1e3; p[FE_AIR_CY] = 1e2;
    return 1;
  default:
    return 0;
  }
}

/* a 1000 kg body on a base spring with every connection type that has internal states, moving
   through their ranges (slip, blow-off, reservoir flow) */
static int stateful_rig(feModel *m) {
  feBodySpec b[2] = { track_spec(),
    { .name = "1", .level = FE_CARBODY, .parent = -1, .ijk = { 1, 0, 0 }, .mass = 1000,
      .inertia = { 500, 500, 500 }, .pos = { 0, 0, 1 } } };
  feConnSpec c[FE_CONN_NTYPE + 1] = {
    { .name = "base", .type = FE_CONN_SPRING, .a = 0, .b = 1, .load = -1 } };
  for (int j = 0; j < 3; j++) {
    c[0].par[FE_SPRING_K + j] = 1e6;
    c[0].par[FE_SPRING_KR + j] = 1e5;
    c[0].par[FE_SPRING_C + j] = 2e3;
  }
  int n = 1;
  for (int type = 0; type < FE_CONN_NTYPE; type++) {
    if (fe_conn_types[type].nstate == 0) continue;
    if (!CHECK(stateful_conn(type, &c[n])))
      printf("# type %s has states but no rig\n", fe_conn_types[type].name);
    else n++;
  }
  feOption o;
  fe_defaultOption(&o);
  o.dt = 2.5e-4;
  o.gravity = 0;
  return fe_compile(m, b, 2, c, n, &o, err, sizeof(err));
}

static void kick(feData *d) {
  d->qvel[0] = 0.3; d->qvel[1] = -0.2; d->qvel[2] = 0.1; d->qvel[5] = 0.5;
}

/* runs n steps, with `looks` extra calls of the forward stage (an observer) before each */
static void observed_run(const feModel *m, feData *d, int n, int looks) {
  for (int i = 0; i < n; i++) {
    for (int k = 0; k < looks; k++) fe_forward(m, d);
    fe_step(m, d);
  }
}

static int same(const double *a, const double *b, int n) {
  return n == 0 || !memcmp(a, b, sizeof(double) * (size_t)n);
}

/* the forward stage derives forces from the state and changes no state: a run with observers
   is bit-identical to one without, for every connection type that carries internal states */
static void test_forward_observes_connections(void) {
  feModel m; feData a, b;
  CHECK(stateful_rig(&m) == FE_OK);
  fe_makeData(&m, &a);
  fe_makeData(&m, &b);
  kick(&a);
  kick(&b);
  observed_run(&m, &a, 2000, 0);
  observed_run(&m, &b, 2000, 3);
  CHECK(same(a.qpos, b.qpos, m.ndof));
  CHECK(same(a.qvel, b.qvel, m.ndof));
  CHECK(same(a.conn_state, b.conn_state, m.nstate));
  CHECK(same(a.conn_f, b.conn_f, 6 * m.nconn));
  double moved = 0;                              // the states did move (slip, reservoir flow)
  for (int i = 0; i < m.nstate; i++) moved = fmax(moved, fabs(a.conn_state[i]));
  CHECK(moved > 1e-4);
  fe_freeData(&a); fe_freeData(&b); fe_freeModel(&m);
}

/* a wheelset dropped onto its rails (cone contact, 1.2 GN/m per wheel): the normal force jumps
   by more than jerk_tol (20 kN) per step, so the contact sub-steps; observing between steps must
   neither hide the jump from the jerk rule nor change the run */
static void test_forward_observes_contact(void) {
  feBodySpec b[2] = { track_spec(),
    { .name = "1.0.1", .level = FE_WHEELSET, .parent = -1, .ijk = { 1, 0, 1 }, .mass = 1813,
      .inertia = { 1120, 112, 1120 }, .pos = { 0, 0, 0.46 }, .r0 = 0.46 } };
  feOption o;
  fe_defaultOption(&o);
  o.dt = 2.5e-4;
  feModel m;
  CHECK(fe_compile(&m, b, 2, NULL, 0, &o, err, sizeof(err)) == FE_OK);
  static feContact c;
  fe_contactDefaults(&c);
  feCone cone = { .conicity = 0.05, .b0 = 0.75, .k_vertical = 1.2e9, .flange_gap = 0.008,
                  .k_flange = 5e7, .a_ref = 6e-3, .b_ref = 4e-3, .N_ref = 50e3 };
  c.kind = FE_CONTACT_CONE;
  c.nwheelset = 1;
  c.cone = &cone;
  fe_contactPrepare(&c);
  feData d1, d2;
  fe_makeData(&m, &d1);
  fe_makeData(&m, &d2);
  d1.run.contact = d2.run.contact = &c;
  for (feData *d = &d1; d; d = d == &d1 ? &d2 : NULL) {
    d->speed = 10;
    d->qpos[2] = 1e-4;                           // 0.1 mm above the rails
    d->qvel[2] = -0.1;                           // falling at 0.1 m/s: 30 kN per step and wheel
    d->qvel[1] = 0.02;
  }
  observed_run(&m, &d1, 400, 0);
  observed_run(&m, &d2, 400, 2);
  CHECK(d1.min_substep > 0 && d1.min_substep < o.dt);   // the jerk rule did sub-step
  CHECK(d2.min_substep == d1.min_substep);
  CHECK(same(d1.qpos, d2.qpos, m.ndof));
  CHECK(same(d1.qvel, d2.qvel, m.ndof));
  CHECK(same(d1.wheel_N, d2.wheel_N, m.nwheel));
  fe_freeData(&d1); fe_freeData(&d2); fe_freeModel(&m);
}

int main(void) {
  T_RUN(test_period);
  T_RUN(test_energy);
  T_RUN(test_decrement);
  T_RUN(test_static_loads);
  T_RUN(test_errors);
  T_RUN(test_divergence);
  T_RUN(test_forward_observes_connections);
  T_RUN(test_forward_observes_contact);
  return t_done();
}
