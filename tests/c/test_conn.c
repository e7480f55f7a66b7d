/* Tests of the connection library against analytic references: the regulated friction loop
   (energy per cycle, no chatter, no drift when stuck), a friction limit following another
   connection's load, free play, bump stop tables, the Maxwell damper's and the air spring's
   dynamic stiffness, rods, couplers, and stability at dt = 2.5e-4 s with real serial stiffnesses
   (and divergence reported, not silent, when dt is far too large). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "compile.h"
#include "conn.h"
#include "equilibrate.h"
#include "step.h"
#include "t.h"

static char err[FE_ERRLEN];

/* ---------- a rig: one body (CoG at the attachment point) on connections to the track ---------- */

typedef struct {
  feModel m;
  feData d;
} Rig;

static feConnSpec conn(const char *name, int type, int a, int b, int load) {
  feConnSpec c = { .name = name, .type = type, .a = a, .b = b, .load = load };
  return c;
}

static int rig(Rig *r, const feConnSpec *c, int n, double mass, double dt, double g) {
  feBodySpec b[2] = {
    { .name = "track", .level = FE_TRACK, .parent = -1 },
    { .name = "1", .level = FE_CARBODY, .parent = -1, .ijk = { 1, 0, 0 }, .mass = mass,
      .inertia = { mass, mass, mass }, .pos = { 0, 0, 0 } } };
  feOption o;
  fe_defaultOption(&o);
  o.dt = dt;
  o.gravity = g;
  int st = fe_compile(&r->m, b, 2, c, n, &o, err, sizeof(err));
  if (st != FE_OK) { printf("# %s\n", err); return st; }
  return fe_makeData(&r->m, &r->d);
}

static void rig_free(Rig *r) {
  fe_freeData(&r->d);
  fe_freeModel(&r->m);
}

/* one step of an imposed motion of the body: positions and velocities, the connection forces,
   and their internal states advanced */
static void drive(Rig *r, const double q[6], const double v[6]) {
  memcpy(r->d.qpos, q, 6 * sizeof(double));
  memcpy(r->d.qvel, v, 6 * sizeof(double));
  memset(r->d.qfrc, 0, 6 * sizeof(double));
  fe_connForces(&r->m, &r->d);
  fe_commitStates(&r->m, &r->d);
  r->d.time += r->m.opt.dt;
}

/* element force T of connection c along n (the force on b is -T n) */
static double element_force(const Rig *r, int c, const double n[3], int rot) {
  const double *f = r->d.conn_f + 6 * c + (rot ? 3 : 0);
  return -(f[0] * n[0] + f[1] * n[1] + f[2] * n[2]);
}

static void set_dir(double *p, double x, double y, double z) {
  double l = sqrt(x * x + y * y + z * z);
  p[0] = x / l; p[1] = y / l; p[2] = z / l;
}

/* a sinusoidal imposed deflection of amplitude X along n (translation or rotation) over ncycle
   cycles; returns the energy dissipated in the last cycle and the sign changes of T in it */
typedef struct {
  double energy;
  int sign_changes;
  double tmax;        // largest |T| seen
} Loop;

static Loop run_loop(Rig *r, int c, const double n[3], int rot, double X, double freq, int ncycle) {
  double dt = r->m.opt.dt, w = 2 * M_PI * freq;
  long per = lround(1 / (freq * dt));
  Loop L = { 0, 0, 0 };
  double e_prev = 0, t_prev = 0;
  int s_prev = 0;
  for (long i = 1; i <= per * ncycle; i++) {
    double t = i * dt, e = X * sin(w * t), v = X * w * cos(w * t);
    double q[6] = { 0 }, qv[6] = { 0 };
    for (int k = 0; k < 3; k++) { q[k + 3 * rot] = e * n[k]; qv[k + 3 * rot] = v * n[k]; }
    drive(r, q, qv);
    double T = element_force(r, c, n, rot);
    if (i > per * (ncycle - 1)) {
      L.energy += 0.5 * (T + t_prev) * (e - e_prev);
      int s = T > 0 ? 1 : T < 0 ? -1 : 0;
      if (s != 0 && s_prev != 0 && s != s_prev) L.sign_changes++;
      if (s != 0) s_prev = s;
    }
    L.tmax = fmax(L.tmax, fabs(T));
    e_prev = e;
    t_prev = T;
  }
  return L;
}

static feConnSpec friction(double ks, double mu, double f0, double gap) {
  feConnSpec c = conn("fric", FE_CONN_FRICTION, 0, 1, -1);
  set_dir(c.par + FE_FRIC_DIR, 1, 0, 0);
  c.par[FE_FRIC_KS] = ks;
  c.par[FE_FRIC_MU] = mu;
  c.par[FE_FRIC_F0] = f0;
  c.par[FE_FRIC_GAP] = gap;
  c.par[FE_FRIC_RADIUS] = 1;
  return c;
}

/* ---------- friction ---------- */

/* X >> mu F0 / ks: the loop is a parallelogram of area 4 mu F0 (X - mu F0 / ks) */
static void test_friction_loop(void) {
  Rig r;
  double ks = 1e7, mu = 0.35, f0 = 10e3, lim = mu * f0, X = 0.01, n[3] = { 1, 0, 0 };
  feConnSpec c = friction(ks, mu, f0, 0);
  CHECK(rig(&r, &c, 1, 1000, 2.5e-4, 0) == FE_OK);
  Loop L = run_loop(&r, 0, n, 0, X, 1.0, 3);
  double ref = 4 * lim * (X - lim / ks);
  printf("# friction loop: %.6g J per cycle, analytic %.6g J (rel. error %.2e), %d sign changes "
         "of the force in the cycle\n", L.energy, ref, L.energy / ref - 1, L.sign_changes);
  NEAR_REL(L.energy, ref, 0.01);
  CHECK(L.sign_changes == 2);                 // no chatter: one reversal each way
  NEAR_REL(L.tmax, lim, 1e-12);               // never above the Coulomb limit
  // the same with 2 mm of free play in series: the loop loses 4 mu F0 gap
  rig_free(&r);
  c = friction(ks, mu, f0, 0.002);
  CHECK(rig(&r, &c, 1, 1000, 2.5e-4, 0) == FE_OK);
  L = run_loop(&r, 0, n, 0, X, 1.0, 3);
  ref = 4 * lim * (X - 0.002 - lim / ks);
  printf("# friction loop with free play: %.6g J, analytic %.6g J (rel. error %.2e)\n", L.energy,
         ref, L.energy / ref - 1);
  NEAR_REL(L.energy, ref, 0.01);
  CHECK(L.sign_changes == 2);
  rig_free(&r);
}

/* below the limit the element sticks: an imposed cycle is purely elastic, and a mass hanging on
   the element under gravity does not creep over 100 s */
static void test_friction_stick(void) {
  Rig r;
  double ks = 1e7, lim = 3500, n[3] = { 1, 0, 0 };
  feConnSpec c = friction(ks, 0.35, 10e3, 0);
  CHECK(rig(&r, &c, 1, 1000, 2.5e-4, 0) == FE_OK);
  Loop L = run_loop(&r, 0, n, 0, 0.5 * lim / ks, 1.0, 100);
  NEAR(L.energy, 0, 1e-9);
  CHECK(r.d.conn_state[0] == 0);              // the slip never moved
  rig_free(&r);
  // 1000 kg hanging on a vertical element (mu F0 = 3 m g): released, it oscillates up to 2 m g
  double mass = 1000, g = 9.81, w = mass * g;
  c = friction(ks, 0.3, 10 * w, 0);
  set_dir(c.par + FE_FRIC_DIR, 0, 0, 1);
  CHECK(rig(&r, &c, 1, mass, 2.5e-4, g) == FE_OK);
  double zmin = 0, zmax = -1, sum = 0;
  long nlast = 0;
  int st = FE_OK;
  while (r.d.time < 100 && st == FE_OK) {
    st = fe_step(&r.m, &r.d);
    double z = r.d.qpos[2];
    zmin = fmin(zmin, z);
    zmax = fmax(zmax, z);
    if (r.d.time > 90) { sum += z; nlast++; }
  }
  CHECK(st == FE_OK);
  printf("# stuck under gravity: slip %.3g m after 100 s, mean z %.6g m (static %.6g m)\n",
         r.d.conn_state[0], sum / nlast, -w / ks);
  CHECK(r.d.conn_state[0] == 0);
  NEAR_REL(sum / nlast, -w / ks, 0.01);       // no drift of the mean position
  NEAR_REL(zmin, -2 * w / ks, 0.01);          // undamped oscillation, bounded
  CHECK(zmax <= 1e-3 * w / ks);             // back to the release point, not above
  rig_free(&r);
}

/* the limit follows the force of a loading spring at every step */
static void test_friction_load(void) {
  Rig r;
  double kz = 1e6, mu = 0.4, n[3] = { 1, 0, 0 };
  feConnSpec c[2] = { conn("spring", FE_CONN_SPRING, 0, 1, -1), friction(1e7, mu, 0, 0) };
  c[0].par[FE_SPRING_K + 2] = kz;
  c[1].load = 0;
  c[1].par[FE_FRIC_GAIN] = 1;
  c[1].par[FE_FRIC_LOADC] = 2;                // Fz of the spring on the body
  CHECK(rig(&r, c, 2, 1000, 2.5e-4, 0) == FE_OK);
  double dt = r.m.opt.dt, worst = 0;
  long slipping = 0, steps = 0, above = 0;
  for (long i = 1; i <= 40000; i++) {
    double t = i * dt, w1 = 2 * M_PI, w3 = 2 * M_PI * 3;
    double z = -0.01 * (1 + 0.5 * sin(w3 * t)), x = 0.05 * sin(w1 * t);
    double q[6] = { x, 0, z, 0, 0, 0 }, v[6] = { 0.05 * w1 * cos(w1 * t), 0, -0.005 * w3 * cos(w3 * t) };
    drive(&r, q, v);
    double T = element_force(&r, 1, n, 0), lim = mu * kz * (-z);
    steps++;
    if (fabs(T) > lim * (1 + 1e-12)) above++;
    if (fabs(fabs(T) - lim) < 1e-9 * lim) slipping++;
    else if (fabs(x) < 0.045 && t > 0.01) worst = fmax(worst, fabs(fabs(T) - lim) / lim);  // after the first loading
  }
  printf("# load following: %ld of %ld steps at the current limit, worst mid-stroke gap %.3g\n",
         slipping, steps, worst);
  CHECK(above == 0);
  CHECK(slipping > 0.9 * steps);
  CHECK(worst < 1e-9);                        // sliding mid-stroke: always exactly mu N(t)
  rig_free(&r);
}

/* free play: nothing inside the gap, the serial slope outside it (below the limit) */
static void test_friction_free_play(void) {
  Rig r;
  double ks = 1e7, gap = 0.002, n[3] = { 1, 0, 0 };
  feConnSpec c = friction(ks, 0.5, 1e5, gap);
  CHECK(rig(&r, &c, 1, 1000, 2.5e-4, 0) == FE_OK);
  double v[6] = { 0 }, inside = 0;
  for (int i = 0; i <= 100; i++) {
    double q[6] = { gap * i / 100.0 };
    drive(&r, q, v);
    inside = fmax(inside, fabs(element_force(&r, 0, n, 0)));
  }
  NEAR(inside, 0, 1e-12);
  double q[6] = { gap + 0.001 };
  drive(&r, q, v);
  NEAR_REL(element_force(&r, 0, n, 0), ks * 0.001, 1e-9);
  rig_free(&r);
}

/* rotational friction (centre bowl): torque loop 4 M (theta - M / ks), M = mu N r */
static void test_friction_rotational(void) {
  Rig r;
  double ks = 1e7, mu = 0.2, N = 100e3, rad = 0.15, M = mu * N * rad, th = 0.01, n[3] = { 0, 0, 1 };
  feConnSpec c = friction(ks, mu, N, 0);
  c.type = FE_CONN_FRICTION_ROT;
  set_dir(c.par + FE_FRIC_DIR, 0, 0, 1);
  c.par[FE_FRIC_RADIUS] = rad;
  CHECK(rig(&r, &c, 1, 1000, 2.5e-4, 0) == FE_OK);
  Loop L = run_loop(&r, 0, n, 1, th, 0.5, 3);
  double ref = 4 * M * (th - M / ks);
  printf("# centre bowl loop: %.6g J, analytic %.6g J (rel. error %.2e)\n", L.energy, ref,
         L.energy / ref - 1);
  NEAR_REL(L.energy, ref, 0.01);
  CHECK(L.sign_changes == 2);
  NEAR_REL(L.tmax, M, 1e-12);
  rig_free(&r);
}

static feConnSpec plane(double ks, double mu, double f0) {
  feConnSpec c = conn("plane", FE_CONN_FRICTION_PLANE, 0, 1, -1);
  set_dir(c.par + FE_FPL_N, 1, 0, 0);
  set_dir(c.par + FE_FPL_T1, 0, 1, 0);
  set_dir(c.par + FE_FPL_T2, 0, 0, 1);
  c.par[FE_FPL_KS] = ks;
  c.par[FE_FPL_MU] = mu;
  c.par[FE_FPL_F0] = f0;
  return c;
}

/* friction plane: a straight stroke gives the 1-DOF loop; a circular stroke slides at the
   circular limit with the force opposite to the sliding velocity */
static void test_friction_plane(void) {
  Rig r;
  double ks = 2e7, mu = 0.3, f0 = 20e3, lim = mu * f0, X = 0.01, t1[3] = { 0, 1, 0 };
  feConnSpec c = plane(ks, mu, f0);
  CHECK(rig(&r, &c, 1, 1000, 2.5e-4, 0) == FE_OK);
  Loop L = run_loop(&r, 0, t1, 0, X, 2.0, 3);
  double ref = 4 * lim * (X - lim / ks);
  printf("# friction plane, straight stroke: %.6g J, analytic %.6g J (rel. error %.2e)\n",
         L.energy, ref, L.energy / ref - 1);
  NEAR_REL(L.energy, ref, 0.01);
  CHECK(L.sign_changes == 2);
  rig_free(&r);
  CHECK(rig(&r, &c, 1, 1000, 2.5e-4, 0) == FE_OK);
  double dt = r.m.opt.dt, w = 2 * M_PI, R = 0.01, energy = 0, worst_cos = 1, worst_mag = 0;
  double py = R, pz = 0;
  for (long i = 1; i <= 8000; i++) {
    double t = i * dt, y = R * cos(w * t), z = R * sin(w * t);
    double q[6] = { 0, y, z }, v[6] = { 0, -R * w * sin(w * t), R * w * cos(w * t) };
    drive(&r, q, v);
    const double *f = r.d.conn_f;
    if (i > 4000) {                           // second revolution
      double fm = hypot(f[1], f[2]), vm = hypot(v[1], v[2]);
      worst_mag = fmax(worst_mag, fabs(fm - lim) / lim);
      worst_cos = fmin(worst_cos, -(f[1] * v[1] + f[2] * v[2]) / (fm * vm));
      energy += -(f[1] * (y - py) + f[2] * (z - pz));
    }
    py = y; pz = z;
  }
  printf("# friction plane, circle: |F| within %.2g of mu N, cos(F, -v) >= %.6f, %.6g J per "
         "turn (mu N 2 pi R = %.6g J)\n", worst_mag, worst_cos, energy, lim * 2 * M_PI * R);
  NEAR(worst_mag, 0, 1e-9);
  CHECK(worst_cos > 0.999);
  NEAR_REL(energy, lim * 2 * M_PI * R, 0.01);
  rig_free(&r);
  // normal load from another connection: N = gain * Fx of a normal spring
  feConnSpec cc[2] = { conn("normal", FE_CONN_SPRING, 0, 1, -1), plane(ks, mu, 0) };
  cc[0].par[FE_SPRING_K + 0] = 1e6;
  cc[1].load = 0;
  cc[1].par[FE_FPL_GAIN] = 1;
  cc[1].par[FE_FPL_LOADC] = 0;
  CHECK(rig(&r, cc, 2, 1000, 2.5e-4, 0) == FE_OK);
  double q[6] = { -0.02, 0.05, 0 }, v[6] = { 0, 0.1, 0 };
  drive(&r, q, v);
  NEAR_REL(-r.d.conn_f[6 + 1], mu * 1e6 * 0.02, 1e-12);
  rig_free(&r);
}

/* ---------- bump stops ---------- */

static feConnSpec bumpstop(const double *tab, int n) {
  feConnSpec c = conn("stop", FE_CONN_BUMPSTOP, 0, 1, -1);
  set_dir(c.par + FE_BUMP_DIR, 0, 1, 0);
  c.par[FE_BUMP_NTAB] = n;
  memcpy(c.par + FE_BUMP_TAB, tab, 2 * (size_t)n * sizeof(double));
  return c;
}

static double stop_force(Rig *r, double y) {
  double q[6] = { 0, y }, v[6] = { 0 }, n[3] = { 0, 1, 0 };
  drive(r, q, v);
  return element_force(r, 0, n, 0);
}

static void test_bumpstop(void) {
  Rig r;
  double k = 1e6, gap = 0.01, lin[4] = { gap, 0, gap + 1, k };
  feConnSpec c = bumpstop(lin, 2);
  CHECK(rig(&r, &c, 1, 1000, 2.5e-4, 0) == FE_OK);
  NEAR(stop_force(&r, 0.0099), 0, 1e-12);
  NEAR(stop_force(&r, -0.0099), 0, 1e-12);
  NEAR_REL(stop_force(&r, 0.015), k * 0.005, 1e-12);
  NEAR_REL(stop_force(&r, -0.015), -k * 0.005, 1e-12);
  r.m.conn_d0[1] = 0.003;                     // defined around the equilibrium
  NEAR(stop_force(&r, 0.012), 0, 1e-12);
  NEAR_REL(stop_force(&r, 0.018), k * 0.005, 1e-12);
  r.m.conn_par[FE_BUMP_SIDES] = 1;            // one-sided
  NEAR(stop_force(&r, -0.05), 0, 1e-12);
  rig_free(&r);
  // Manchester vehicle 1 lateral stop: (25 mm, 0) then the published table
  double tab[18] = { 0.025, 0, 0.030, 600, 0.035, 1760, 0.040, 3730, 0.045, 6870,
                     0.050, 11580, 0.055, 17170, 0.060, 29200, 0.065, 230000 };
  c = bumpstop(tab, 9);
  CHECK(rig(&r, &c, 1, 1000, 2.5e-4, 0) == FE_OK);
  NEAR(stop_force(&r, 0.024), 0, 1e-12);
  NEAR_REL(stop_force(&r, 0.0275), 300, 1e-12);
  NEAR_REL(stop_force(&r, -0.045), -6870, 1e-12);
  NEAR_REL(stop_force(&r, 0.0625), (29200 + 230000) / 2.0, 1e-12);
  NEAR_REL(stop_force(&r, 0.066), 230000 + (230000 - 29200) * 0.2, 1e-12);  // last slope
  rig_free(&r);
}

/* tabulated spring (odd-symmetric) and damper */
static void test_tables(void) {
  Rig r;
  feConnSpec c = conn("tab", FE_CONN_TABLE_SPRING, 0, 1, -1);
  double tab[6] = { 0, 0, 0.04, 40e3, 0.06, 100e3 };
  set_dir(c.par + FE_TAB_DIR, 0, 0, 1);
  c.par[FE_TAB_SYM] = 1;
  c.par[FE_TAB_NTAB] = 3;
  memcpy(c.par + FE_TAB_TAB, tab, sizeof(tab));
  CHECK(rig(&r, &c, 1, 1000, 2.5e-4, 0) == FE_OK);
  double n[3] = { 0, 0, 1 }, v[6] = { 0 };
  double q1[6] = { 0, 0, 0.02 }, q2[6] = { 0, 0, -0.05 }, q3[6] = { 0, 0, 0.07 };
  drive(&r, q1, v); NEAR_REL(element_force(&r, 0, n, 0), 20e3, 1e-12);
  drive(&r, q2, v); NEAR_REL(element_force(&r, 0, n, 0), -70e3, 1e-12);
  drive(&r, q3, v); NEAR_REL(element_force(&r, 0, n, 0), 130e3, 1e-12);
  double k6[6];
  fe_connTableSpringStiffness(r.m.conn_par, k6);
  NEAR_REL(k6[2], 3e6, 1e-12);                // largest slope
  rig_free(&r);
  c.type = FE_CONN_TABLE_DAMPER;              // same table read as force against velocity
  CHECK(rig(&r, &c, 1, 1000, 2.5e-4, 0) == FE_OK);
  double q0[6] = { 0 }, vv[6] = { 0, 0, -0.05 };
  drive(&r, q0, vv); NEAR_REL(element_force(&r, 0, n, 0), -70e3, 1e-12);
  rig_free(&r);
}

/* ---------- dynamic stiffness ---------- */

/* complex dynamic stiffness T / e of connection 0 along n under e = X sin(w t), from the
   Fourier coefficients over the last two of ncycle cycles */
static void dynamic_stiffness(Rig *r, const double n[3], double X, double freq, int ncycle,
                              double *re, double *im) {
  double dt = r->m.opt.dt, w = 2 * M_PI * freq, a = 0, b = 0;
  long per = lround(1 / (freq * dt));
  for (long i = 1; i <= per * ncycle; i++) {
    double t = i * dt, q[6] = { 0 }, v[6] = { 0 };
    for (int k = 0; k < 3; k++) { q[k] = X * sin(w * t) * n[k]; v[k] = X * w * cos(w * t) * n[k]; }
    drive(r, q, v);
    if (i > per * (ncycle - 2)) {
      double T = element_force(r, 0, n, 0);
      a += T * sin(w * t);
      b += T * cos(w * t);
    }
  }
  *re = a / per / X;                          // (2 / (2 per)) sum
  *im = b / per / X;
}

static void compare_stiffness(const char *what, double freq, double re, double im, double are,
                              double aim) {
  double mag = hypot(re, im), amag = hypot(are, aim), ph = atan2(im, re), aph = atan2(aim, are);
  printf("# %s at %g Hz: |K| %.6g (analytic %.6g, rel. %.1e), phase %.5f rad (analytic %.5f, "
         "rel. %.1e)\n", what, freq, mag, amag, mag / amag - 1, ph, aph, ph / aph - 1);
  NEAR_REL(mag, amag, 0.01);
  NEAR_REL(ph, aph, 0.01);
}

/* Maxwell damper: K = ks i w tau / (1 + i w tau), tau = c / ks */
static void test_damper_maxwell(void) {
  double c1 = 250e3, ks = 5e6, tau = c1 / ks, n[3];
  double freqs[3] = { 0.5, 4, 10 };
  for (int k = 0; k < 3; k++) {
    Rig r;
    feConnSpec c = conn("damper", FE_CONN_DAMPER, 0, 1, -1);
    set_dir(c.par + FE_DAMP_DIR, 0.2, 1, 0.1);
    memcpy(n, c.par + FE_DAMP_DIR, sizeof(n));
    c.par[FE_DAMP_C] = c1;
    c.par[FE_DAMP_KS] = ks;
    CHECK(rig(&r, &c, 1, 1000, 2.5e-4, 0) == FE_OK);
    double re, im, wt = 2 * M_PI * freqs[k] * tau;
    int ncycle = 2 + (int)ceil(20 * tau * freqs[k]);
    dynamic_stiffness(&r, n, 0.002, freqs[k], ncycle, &re, &im);
    compare_stiffness("Maxwell damper", freqs[k], re, im, ks * wt * wt / (1 + wt * wt),
                      ks * wt / (1 + wt * wt));
    rig_free(&r);
  }
}

/* bilinear damper without series stiffness: T(v) with the blow-off knee */
static void test_damper_bilinear(void) {
  Rig r;
  double c1 = 100e3, fb = 5e3, c2 = 10e3, n[3] = { 1, 0, 0 };
  feConnSpec c = conn("damper", FE_CONN_DAMPER, 0, 1, -1);
  set_dir(c.par + FE_DAMP_DIR, 1, 0, 0);
  c.par[FE_DAMP_C] = c1;
  c.par[FE_DAMP_FB] = fb;
  c.par[FE_DAMP_C2] = c2;
  CHECK(rig(&r, &c, 1, 1000, 2.5e-4, 0) == FE_OK);
  double q[6] = { 0 }, v1[6] = { 0.02 }, v2[6] = { -0.2 };
  drive(&r, q, v1); NEAR_REL(element_force(&r, 0, n, 0), c1 * 0.02, 1e-12);
  drive(&r, q, v2); NEAR_REL(element_force(&r, 0, n, 0), -(fb + c2 * (0.2 - fb / c1)), 1e-12);
  rig_free(&r);
  // with a series stiffness, a steady velocity above the knee ends on the second slope
  c.par[FE_DAMP_KS] = 5e6;
  CHECK(rig(&r, &c, 1, 1000, 2.5e-4, 0) == FE_OK);
  double T = 0;
  for (int i = 1; i <= 4000; i++) {
    double qq[6] = { 0.2 * i * 2.5e-4 }, vv[6] = { 0.2 };
    drive(&r, qq, vv);
    T = element_force(&r, 0, n, 0);
  }
  NEAR_REL(T, fb + c2 * (0.2 - fb / c1), 1e-6);
  rig_free(&r);
}

/* air spring: K = k1 + k2 i w tau / (1 + i w tau), tau = c / k2 */
static void test_airspring(void) {
  double k1 = 0.35e6, k2 = 0.7e6, cc = 35e3, tau = cc / k2, n[3] = { 0, 0, 1 };
  double freqs[3] = { 0.5, 2, 10 };
  for (int k = 0; k < 3; k++) {
    Rig r;
    feConnSpec c = conn("air", FE_CONN_AIRSPRING, 0, 1, -1);
    c.par[FE_AIR_K1] = k1;
    c.par[FE_AIR_K2] = k2;
    c.par[FE_AIR_C] = cc;
    CHECK(rig(&r, &c, 1, 1000, 2.5e-4, 0) == FE_OK);
    double re, im, wt = 2 * M_PI * freqs[k] * tau;
    int ncycle = 2 + (int)ceil(20 * tau * freqs[k]);
    dynamic_stiffness(&r, n, 0.005, freqs[k], ncycle, &re, &im);
    compare_stiffness("air spring", freqs[k], re, im, k1 + k2 * wt * wt / (1 + wt * wt),
                      k2 * wt / (1 + wt * wt));
    rig_free(&r);
  }
}

/* ---------- rods, anti-roll bars, couplers, rotational springs ---------- */

static void test_rod_coupler(void) {
  Rig r;
  feConnSpec c = conn("rod", FE_CONN_ROD, 0, 1, -1);
  set_dir(c.par + FE_ROD_DIR, 0.6, 0.8, 0);
  c.par[FE_ROD_K] = 5e6;
  c.par[FE_ROD_C] = 1e4;
  CHECK(rig(&r, &c, 1, 1000, 2.5e-4, 0) == FE_OK);
  double q[6] = { 0.001, 0.002, 0.003 }, v[6] = { 0.1 };
  drive(&r, q, v);
  double e = 0.6 * 0.001 + 0.8 * 0.002, t = 5e6 * e + 1e4 * 0.06;
  NEAR_REL(r.d.conn_f[0], -t * 0.6, 1e-12);
  NEAR_REL(r.d.conn_f[1], -t * 0.8, 1e-12);
  NEAR(r.d.conn_f[2], 0, 1e-12);
  rig_free(&r);
  // coupler: slack 10 mm in draw, buffers 5 mm away, along -x (b behind a)
  c = conn("coupler", FE_CONN_COUPLER, 0, 1, -1);
  set_dir(c.par + FE_CPL_DIR, -1, 0, 0);
  c.par[FE_CPL_GD] = 0.01; c.par[FE_CPL_KD] = 1e6;
  c.par[FE_CPL_GB] = 0.005; c.par[FE_CPL_KB] = 2e6;
  c.par[FE_CPL_KT] = 1e5;
  CHECK(rig(&r, &c, 1, 1000, 2.5e-4, 0) == FE_OK);
  double n[3] = { -1, 0, 0 }, v0[6] = { 0 };
  double qa[6] = { -0.009 }, qb[6] = { -0.015 }, qc[6] = { 0.004 }, qd[6] = { 0.007, 0.01 };
  drive(&r, qa, v0); NEAR(element_force(&r, 0, n, 0), 0, 1e-12);          // in the slack
  drive(&r, qb, v0); NEAR_REL(element_force(&r, 0, n, 0), 1e6 * 0.005, 1e-12);   // draw
  drive(&r, qc, v0); NEAR(element_force(&r, 0, n, 0), 0, 1e-12);          // buffers apart
  drive(&r, qd, v0); NEAR_REL(element_force(&r, 0, n, 0), -2e6 * 0.002, 1e-12);  // buffing
  NEAR_REL(r.d.conn_f[1], -1e5 * 0.01, 1e-12);
  rig_free(&r);
  // rotational spring and anti-roll bar: pure moments
  feConnSpec cc[2] = { conn("rot", FE_CONN_ROTSPRING, 0, 1, -1), conn("arb", FE_CONN_ANTIROLL, 0, 1, -1) };
  cc[0].par[FE_SPRING_KR + 2] = 2e5;
  cc[1].par[FE_ARB_K] = 9.4e5;
  CHECK(rig(&r, cc, 2, 1000, 2.5e-4, 0) == FE_OK);
  double qr[6] = { 0.01, 0.02, 0.03, 0.001, 0.002, 0.003 };
  drive(&r, qr, v0);
  NEAR_REL(r.d.conn_f[5], -2e5 * 0.003, 1e-12);
  NEAR(r.d.conn_f[0] + r.d.conn_f[3], 0, 1e-12);
  NEAR_REL(r.d.conn_f[6 + 3], -9.4e5 * 0.001, 1e-12);
  NEAR(fabs(r.d.conn_f[6 + 0]) + fabs(r.d.conn_f[6 + 2]) + fabs(r.d.conn_f[6 + 4]), 0, 1e-12);
  rig_free(&r);
}

/* ---------- stability ---------- */

/* a wagon corner: carbody 20 t on a bogie frame 2 t on a wheelset 1.5 t on track springs, with
   every element type at real serial stiffnesses; 100 s at dt = 2.5e-4 s after a kick */
static int corner_model(feModel *m, double dt) {
  feBodySpec b[4] = {
    { .name = "track", .level = FE_TRACK, .parent = -1 },
    { .name = "1", .level = FE_CARBODY, .parent = -1, .ijk = { 1 }, .mass = 20000,
      .inertia = { 20e3, 2e5, 2e5 }, .pos = { 0, 0, 1.5 } },
    { .name = "1.1", .level = FE_BOGIE, .parent = 1, .ijk = { 1, 1 }, .mass = 2000,
      .inertia = { 1000, 800, 1800 }, .pos = { 0, 0, 0.6 } },
    { .name = "1.1.1", .level = FE_WHEELSET, .parent = 2, .ijk = { 1, 1, 1 }, .mass = 1500,
      .inertia = { 800, 100, 800 }, .pos = { 0, 0, 0.46 }, .r0 = 0.46 } };
  feConnSpec c[24];
  int n = 0;
  for (int s = -1; s <= 1; s += 2) {              // wheels on track springs
    feConnSpec w = conn("wheel", FE_CONN_SPRING, 0, 3, -1);
    w.at[1] = 0.75 * s;
    w.par[FE_SPRING_K] = 10e6; w.par[FE_SPRING_K + 1] = 5e6; w.par[FE_SPRING_K + 2] = 1.2e9;
    w.par[FE_SPRING_C] = 0.2e6; w.par[FE_SPRING_C + 1] = 0.2e6;
    c[n++] = w;
  }
  int prim = n;
  for (int s = -1; s <= 1; s += 2) {              // primary springs
    feConnSpec p = conn("primary", FE_CONN_SPRING, 3, 2, -1);
    p.at[1] = 1.0 * s;
    p.par[FE_SPRING_K] = 5e6; p.par[FE_SPRING_K + 1] = 3e6; p.par[FE_SPRING_K + 2] = 1.0e6;
    c[n++] = p;
  }
  feConnSpec f = friction(1e8, 0.35, 0, 0);       // Lenoir-like vertical friction
  f.a = 3; f.b = 2; f.load = prim; f.at[1] = 1.0;
  set_dir(f.par + FE_FRIC_DIR, 0, 0, 1);
  f.par[FE_FRIC_GAIN] = 0.3; f.par[FE_FRIC_LOADC] = 2;
  c[n++] = f;
  feConnSpec pl = plane(5e7, 0.35, 0);            // friction plane loaded by the other side
  pl.a = 3; pl.b = 2; pl.load = prim + 1; pl.at[1] = -1.0;
  pl.par[FE_FPL_GAIN] = 0.3; pl.par[FE_FPL_LOADC] = 2;
  c[n++] = pl;
  feConnSpec dmp = conn("damper", FE_CONN_DAMPER, 2, 1, -1);   // yaw-damper-like line
  set_dir(dmp.par + FE_DAMP_DIR, 1, 0, 0);
  dmp.at[1] = 1.2; dmp.at[2] = 0;
  dmp.par[FE_DAMP_C] = 2e5; dmp.par[FE_DAMP_KS] = 1e7; dmp.par[FE_DAMP_FB] = 10e3; dmp.par[FE_DAMP_C2] = 2e4;
  c[n++] = dmp;
  feConnSpec rod = conn("rod", FE_CONN_ROD, 2, 1, -1);
  set_dir(rod.par + FE_ROD_DIR, 1, 0, 0);
  rod.par[FE_ROD_K] = 1e7; rod.par[FE_ROD_C] = 1e4;
  c[n++] = rod;
  for (int s = -1; s <= 1; s += 2) {              // air springs
    feConnSpec a = conn("air", FE_CONN_AIRSPRING, 2, 1, -1);
    a.at[1] = 1.0 * s;
    a.par[FE_AIR_K1] = 0.4e6; a.par[FE_AIR_K2] = 0.8e6; a.par[FE_AIR_C] = 40e3;
    a.par[FE_AIR_KX] = a.par[FE_AIR_KY] = 0.15e6; a.par[FE_AIR_CY] = 20e3;
    c[n++] = a;
  }
  feConnSpec arb = conn("arb", FE_CONN_ANTIROLL, 2, 1, -1);
  arb.par[FE_ARB_K] = 1e6;
  c[n++] = arb;
  feConnSpec bowl = friction(1e8, 0.2, 0, 0);     // centre bowl yaw friction
  bowl.type = FE_CONN_FRICTION_ROT; bowl.a = 2; bowl.b = 1; bowl.load = prim + 0;
  set_dir(bowl.par + FE_FRIC_DIR, 0, 0, 1);
  bowl.par[FE_FRIC_GAIN] = 5; bowl.par[FE_FRIC_LOADC] = 2; bowl.par[FE_FRIC_RADIUS] = 0.15;
  c[n++] = bowl;
  double tab[4] = { 0.02, 0, 1.02, 5e6 };
  feConnSpec stop = bumpstop(tab, 2);
  stop.a = 2; stop.b = 1;
  c[n++] = stop;
  feConnSpec sb = friction(5e7, 0.3, 20e3, 0.002); // side bearer with free play
  sb.a = 2; sb.b = 1; sb.at[1] = 0.8;
  c[n++] = sb;
  feConnSpec ts = conn("table spring", FE_CONN_TABLE_SPRING, 3, 2, -1);   // progressive nest
  double nest[6] = { 0, 0, 0.04, 24e3, 0.12, 184e3 };
  set_dir(ts.par + FE_TAB_DIR, 0, 0, 1);
  ts.par[FE_TAB_SYM] = 1; ts.par[FE_TAB_NTAB] = 3; ts.par[FE_TAB_C] = 2e3;
  memcpy(ts.par + FE_TAB_TAB, nest, sizeof(nest));
  c[n++] = ts;
  feConnSpec td = conn("table damper", FE_CONN_TABLE_DAMPER, 2, 1, -1);
  double law[6] = { 0, 0, 0.1, 5e3, 1, 10e3 };
  set_dir(td.par + FE_TAB_DIR, 0, 1, 0);
  td.par[FE_TAB_SYM] = 1; td.par[FE_TAB_NTAB] = 3;
  memcpy(td.par + FE_TAB_TAB, law, sizeof(law));
  c[n++] = td;
  feConnSpec cp = conn("coupler", FE_CONN_COUPLER, 0, 1, -1);             // buffers to a wall
  set_dir(cp.par + FE_CPL_DIR, -1, 0, 0);
  cp.at[0] = 8;
  cp.par[FE_CPL_GD] = 0.01; cp.par[FE_CPL_KD] = 5e6; cp.par[FE_CPL_GB] = 0.002; cp.par[FE_CPL_KB] = 5e6;
  cp.par[FE_CPL_C] = 1e4; cp.par[FE_CPL_KT] = 1e5;
  c[n++] = cp;
  feConnSpec rs = conn("rotational spring", FE_CONN_ROTSPRING, 2, 1, -1);
  rs.par[FE_SPRING_KR + 2] = 5e4; rs.par[FE_SPRING_CR + 2] = 1e3;
  c[n++] = rs;
  feOption o;
  fe_defaultOption(&o);
  o.dt = dt;
  int st = fe_compile(m, b, 4, c, n, &o, err, sizeof(err));
  if (st != FE_OK) printf("# %s\n", err);
  return st;
}

static void test_stability(void) {
  feModel m;
  feData d;
  CHECK(corner_model(&m, 2.5e-4) == FE_OK);
  feEquilReport rep;
  int st = fe_equilibrate(&m, NULL, &rep, err, sizeof(err));
  if (!CHECK(st == FE_OK)) printf("# %s\n", err);
  fe_makeData(&m, &d);
  d.qvel[6 + 1] = 0.05;                           // bogie kicked laterally, wheelset in yaw
  d.qvel[12 + 5] = 0.02;
  d.qvel[0 + 3] = 0.01;
  double vmax = 0;
  st = FE_OK;
  while (d.time < 100 && st == FE_OK) {
    st = fe_step(&m, &d);
    for (int j = 0; j < m.ndof; j++) vmax = fmax(vmax, fabs(d.qvel[j]));
  }
  if (!CHECK(st == FE_OK)) printf("# %s\n", d.message);
  int types[FE_CONN_NTYPE] = { 0 }, ntypes = 0;
  for (int k = 0; k < m.nconn; k++) if (!types[m.conn_type[k]]++) ntypes++;
  printf("# wagon corner, %d connections of %d types, 100 s at dt = 2.5e-4 s: status %d, "
         "max |v| %.3g m/s\n", m.nconn, ntypes, st, vmax);
  CHECK(ntypes == FE_CONN_NTYPE);                 // every type of the library is in the run
  CHECK(vmax < 1);
  fe_freeData(&d);
  fe_freeModel(&m);
}

/* a friction element far too stiff for the step: its force alternates between the slip limits
   (bounded, so the body states stay sane) and the run must still stop with a diagnosis */
static void test_divergence_reported(void) {
  Rig r;
  feConnSpec c[2] = { conn("soft", FE_CONN_SPRING, 0, 1, -1), friction(1e8, 0.5, 2000, 0) };
  c[0].par[FE_SPRING_K] = 1e5;
  c[1].name = "stiff friction";
  CHECK(rig(&r, c, 2, 1000, 0.02, 0) == FE_OK);  // omega dt = 6.3 in the stick branch
  r.d.qvel[0] = 0.1;
  int st = FE_OK;
  while (r.d.time < 100 && st == FE_OK) st = fe_step(&r.m, &r.d);
  printf("# dt = 0.02 s: %s\n", r.d.message);
  CHECK(st == FE_DIVERGED);
  CHECK(strstr(r.d.message, "stiff friction") != NULL);
  CHECK(fabs(r.d.qpos[0]) < 1);                   // the body itself stayed within its bounds
  rig_free(&r);
  CHECK(rig(&r, c, 2, 1000, 2.5e-4, 0) == FE_OK);
  r.d.qvel[0] = 0.1;
  st = FE_OK;
  while (r.d.time < 100 && st == FE_OK) st = fe_step(&r.m, &r.d);
  CHECK(st == FE_OK);
  rig_free(&r);
}

int main(void) {
  T_RUN(test_friction_loop);
  T_RUN(test_friction_stick);
  T_RUN(test_friction_load);
  T_RUN(test_friction_free_play);
  T_RUN(test_friction_rotational);
  T_RUN(test_friction_plane);
  T_RUN(test_bumpstop);
  T_RUN(test_tables);
  T_RUN(test_damper_maxwell);
  T_RUN(test_damper_bilinear);
  T_RUN(test_airspring);
  T_RUN(test_rod_coupler);
  T_RUN(test_stability);
  T_RUN(test_divergence_reported);
  return t_done();
}
