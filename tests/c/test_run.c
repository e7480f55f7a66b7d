/* Tests of run.c: fe_run to a time and to a distance ends on the step grid with the expected step
   count, a second run goes on from the first, the recorder gets its rows (the first one at the start,
   then one per interval) and is flushed, and the motion is the analytic one of a mass on a spring. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "compile.h"
#include "conn.h"
#include "error.h"
#include "interrupt.h"
#include "run.h"
#include "step.h"
#include "t.h"

static char err[FE_ERRLEN];

/* body "1" of 1000 kg on a vertical spring of 1e6 N/m (w = 31.6 rad/s), gravity off */
static int one_mass(feModel *m, double dt) {
  feBodySpec b[2] = { { .name = "track", .level = FE_TRACK, .parent = -1 },
    { .name = "1", .level = FE_CARBODY, .parent = -1, .ijk = { 1 }, .mass = 1000,
      .inertia = { 1, 1, 1 }, .pos = { 0, 0, 1 } } };
  feConnSpec s = { .name = "s", .type = FE_CONN_SPRING, .a = 0, .b = 1, .load = -1 };
  s.par[FE_SPRING_K + 2] = 1e6;
  feOption o;
  fe_defaultOption(&o);
  o.dt = dt;
  o.gravity = 0;
  return fe_compile(m, b, 2, &s, 1, &o, err, sizeof(err));
}

static void test_to_a_time(void) {
  feModel m;
  feData d;
  feRunStats st;
  if (!CHECK(one_mass(&m, 2.5e-4) == FE_OK)) return;
  fe_makeData(&m, &d);
  d.qpos[2] = 0.01;
  feRunOption o = { .time_end = 0.5, .dist_end = INFINITY };
  CHECK(fe_run(&m, &d, NULL, &o, &st) == FE_OK);
  CHECK(st.steps == 2000);                      // 0.5 s / 2.5e-4 s, no step more or less
  CHECK(d.nstep == 2000);
  NEAR(d.time, 0.5, 1e-12);
  NEAR(st.simulated, 0.5, 1e-12);
  CHECK(st.wall >= 0 && st.realtime_ratio > 0);
  double w = sqrt(1e3);
  NEAR(d.qpos[2], 0.01 * cos(w * d.time), 0.01 * w * m.opt.dt);   // phase error of order w dt
  o.time_end = 1.25;                            // a second run goes on from where the first stopped
  CHECK(fe_run(&m, &d, NULL, &o, &st) == FE_OK);
  CHECK(st.steps == 3000 && d.nstep == 5000);
  NEAR(st.simulated, 0.75, 1e-12);
  CHECK(fe_run(&m, &d, NULL, &o, &st) == FE_OK && st.steps == 0);   // already there
  fe_freeData(&d);
  fe_freeModel(&m);
}

/* at 20 m/s, 50 m is 2.5 s: 10000 steps of 2.5e-4 s; running backward the distance counts in size */
static void test_to_a_distance(void) {
  feModel m;
  feData d;
  feRunStats st;
  if (!CHECK(one_mass(&m, 2.5e-4) == FE_OK)) return;
  fe_makeData(&m, &d);
  d.speed = 20;
  feRunOption o = { .time_end = INFINITY, .dist_end = 50 };
  CHECK(fe_run(&m, &d, NULL, &o, &st) == FE_OK);
  CHECK(st.steps == 10000);
  NEAR(d.dist, 50, 1e-9);
  NEAR(d.time, 2.5, 1e-12);
  fe_resetData(&m, &d);
  d.speed = -20;
  CHECK(fe_run(&m, &d, NULL, &o, &st) == FE_OK);
  CHECK(st.steps == 10000);
  NEAR(d.dist, -50, 1e-9);
  o.time_end = 1;                               // the first end reached stops the run
  o.dist_end = 1e6;
  fe_resetData(&m, &d);
  d.speed = 20;
  CHECK(fe_run(&m, &d, NULL, &o, &st) == FE_OK && st.steps == 4000);
  NEAR(d.dist, 20, 1e-9);
  fe_freeData(&d);
  fe_freeModel(&m);
}

static int count_lines(const char *path) {
  FILE *f = fopen(path, "r");
  if (!f) return -1;
  int n = 0, c;
  while ((c = fgetc(f)) != EOF) n += c == '\n';
  fclose(f);
  return n;
}

/* a run records its first row at the start and one every 0.01 s, and leaves them on disk */
static void test_recorded_run(void) {
  feModel m;
  feData d;
  feRunStats st;
  feRecorder r;
  if (!CHECK(one_mass(&m, 1e-3) == FE_OK)) return;
  fe_makeData(&m, &d);
  d.qpos[2] = 0.01;
  const char *names[2] = { "time", "1.z" }, *units[2];
  feChannel ch[2];
  for (int i = 0; i < 2; i++) CHECK(fe_channelParse(&m, &d, names[i], &ch[i], &units[i]) == FE_OK);
  char path[512];
  const char *dir = getenv("FERRO_TMP");
  snprintf(path, sizeof(path), "%s/test_run.csv", dir && *dir ? dir : "build/test-output");
  if (!CHECK(fe_recorderOpen(&r, path, ch, names, units, 2, 0, 0.01, err, sizeof(err)) == FE_OK)) return;
  feRunOption o = { .time_end = 0.5, .dist_end = INFINITY };
  CHECK(fe_run(&m, &d, &r, &o, &st) == FE_OK);
  CHECK(st.steps == 500);
  CHECK(r.rows == 51);                          // t = 0, 0.01, ..., 0.5
  CHECK(count_lines(path) == 52);               // flushed by the run: header and rows on disk
  fe_recorderClose(&r);
  fe_freeData(&d);
  fe_freeModel(&m);
}

/* an interrupt asked for before the run is cleared by it (fe_run resets the flag on entry) */
static void test_interrupt_flag_cleared(void) {
  feModel m;
  feData d;
  feRunStats st;
  if (!CHECK(one_mass(&m, 1e-3) == FE_OK)) return;
  fe_makeData(&m, &d);
  fe_interrupt = 1;
  feRunOption o = { .time_end = 0.01, .dist_end = INFINITY };
  CHECK(fe_run(&m, &d, NULL, &o, &st) == FE_OK && st.steps == 10);
  CHECK(fe_interrupt == 0 && fe_running == 0);
  fe_freeData(&d);
  fe_freeModel(&m);
}

int main(void) {
  T_RUN(test_to_a_time);
  T_RUN(test_to_a_distance);
  T_RUN(test_recorded_run);
  T_RUN(test_interrupt_flag_cleared);
  return t_done();
}
