/* Tests of output.c: channel names resolved to (kind, index) with their SI units, the sampling
   interval put on the step grid, the recorder's header, its rows on that grid (a mass on a spring
   recorded against its analytic motion) and a flush that puts every row on disk while the file
   stays open; write errors (a full device, a file size limit) reported with the file named and the
   rows actually in the file. */
#include <math.h>
#include <signal.h>
#include <sys/resource.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "compile.h"
#include "conn.h"
#include "error.h"
#include "output.h"
#include "step.h"
#include "t.h"

static char err[FE_ERRLEN];

/* body "1" of mass 1000 kg on a vertical spring "s" of 1e6 N/m to the track, gravity off */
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

static const char *tmp_path(const char *name) {
  static char buf[512];
  const char *dir = getenv("FERRO_TMP");
  snprintf(buf, sizeof(buf), "%s/%s", dir && *dir ? dir : "build/test-output", name);
  return buf;
}

static void test_channel_names(void) {
  feModel m;
  feData d;
  feChannel ch;
  const char *unit = NULL;
  if (!CHECK(one_mass(&m, 1e-3) == FE_OK)) return;
  if (!CHECK(fe_makeData(&m, &d) == FE_OK)) return;
  CHECK(fe_channelParse(&m, &d, "time", &ch, &unit) == FE_OK && ch.kind == FE_CH_TIME && !strcmp(unit, "s"));
  CHECK(fe_channelParse(&m, &d, "s", &ch, &unit) == FE_OK && ch.kind == FE_CH_DIST && !strcmp(unit, "m"));
  CHECK(fe_channelParse(&m, &d, "1.z", &ch, &unit) == FE_OK && ch.kind == FE_CH_QPOS && ch.index == 2 && !strcmp(unit, "m"));
  CHECK(fe_channelParse(&m, &d, "1.dphi", &ch, &unit) == FE_OK && ch.kind == FE_CH_QVEL && ch.index == 3 &&
        !strcmp(unit, "rad/s"));
  CHECK(fe_channelParse(&m, &d, "1.ddz", &ch, &unit) == FE_OK && ch.kind == FE_CH_QACC && !strcmp(unit, "m/s2"));
  CHECK(fe_channelParse(&m, &d, "1.az", &ch, &unit) == FE_OK && ch.kind == FE_CH_FELT && ch.index == 3 * 1 + 2);
  CHECK(fe_channelParse(&m, &d, "s.Fz", &ch, &unit) == FE_OK && ch.kind == FE_CH_CONNF && ch.index == 2 && !strcmp(unit, "N"));
  CHECK(fe_channelParse(&m, &d, "s.Mx", &ch, &unit) == FE_OK && ch.index == 3 && !strcmp(unit, "N m"));
  CHECK(fe_channelParse(&m, &d, "s.dz", &ch, &unit) == FE_OK && ch.kind == FE_CH_CONND && !strcmp(unit, "m"));
  CHECK(fe_channelParse(&m, &d, "1.w", &ch, &unit) == FE_ERROR);
  CHECK(fe_channelParse(&m, &d, "2.z", &ch, &unit) == FE_ERROR);
  CHECK(fe_channelParse(&m, &d, "track.z", &ch, &unit) == FE_ERROR);    // the track has no DOF
  CHECK(fe_channelParse(&m, &d, "1.L.Q", &ch, &unit) == FE_ERROR);      // no contact
  CHECK(fe_channelParse(&m, &d, "nodot", &ch, &unit) == FE_ERROR);
  fe_freeData(&d);
  fe_freeModel(&m);
}

/* the nearest whole number of steps, at least one */
static void test_grid(void) {
  long long n;
  NEAR(fe_recorderGrid(0.01, 2.5e-4, &n), 0.01, 1e-18); CHECK(n == 40);
  NEAR(fe_recorderGrid(0.0104, 1e-3, &n), 0.010, 1e-18); CHECK(n == 10);
  NEAR(fe_recorderGrid(0.0106, 1e-3, &n), 0.011, 1e-18); CHECK(n == 11);
  NEAR(fe_recorderGrid(1e-5, 1e-3, &n), 1e-3, 0); CHECK(n == 1);
  NEAR(fe_recorderGrid(0.5, 0, &n), 0.5, 0); CHECK(n == 0);              // speed not constant
}

static void test_open_errors(void) {
  feRecorder r;
  feChannel ch = { FE_CH_TIME, 0 };
  const char *names[1] = { "time" }, *units[1] = { "s" };
  CHECK(fe_recorderOpen(&r, tmp_path("x.csv"), &ch, names, units, 1, 0, 0, err, sizeof(err)) == FE_ERROR);
  CHECK(strstr(err, "record: the sampling interval must be > 0, got 0") != NULL);
  CHECK(fe_recorderOpen(&r, "/nonexistent-dir/x.csv", &ch, names, units, 1, 0, 0.1, err, sizeof(err)) == FE_ERROR);
  CHECK(strstr(err, "cannot open '/nonexistent-dir/x.csv' for writing") != NULL);
  CHECK(r.file == NULL);
  // the row counter floor(x / interval) must stay in range: 1e-300 would overflow it
  CHECK(fe_recorderOpen(&r, tmp_path("x.csv"), &ch, names, units, 1, 1, 1e-300, err, sizeof(err)) == FE_ERROR);
  CHECK(strstr(err, "the sampling interval must be at least 1e-06 (s or m), got 1e-300") != NULL);
  CHECK(fe_recorderOpen(&r, tmp_path("x.csv"), &ch, names, units, FE_REC_CHANNELS_MAX + 1, 0, 0.1, err,
                        sizeof(err)) == FE_ERROR);
  CHECK(strstr(err, "record: 1000001 channels, at most 1000000") != NULL);
  CHECK(r.file == NULL);
}

/* counts the lines of a file and reads its first line */
static int read_back(const char *path, char *first, size_t cap, double (*rows)[3], int max) {
  FILE *f = fopen(path, "r");
  if (!f) return -1;
  int n = 0;
  char line[256];
  if (fgets(line, sizeof(line), f)) { snprintf(first, cap, "%s", line); n = 1; }
  while (fgets(line, sizeof(line), f)) {
    if (n - 1 < max) sscanf(line, "%lf,%lf,%lf", &rows[n - 1][0], &rows[n - 1][1], &rows[n - 1][2]);
    n++;
  }
  fclose(f);
  return n;
}

/* a rate of 0.01 s at dt = 1 ms: rows at t = 0, 0.01, ... 1 s, each z = z0 cos(w t), Fz = -k z (to
   within a step) */
static void test_rows_on_the_grid_and_flush(void) {
  feModel m;
  feData d;
  feRecorder r;
  if (!CHECK(one_mass(&m, 1e-3) == FE_OK)) return;
  fe_makeData(&m, &d);
  d.qpos[2] = 0.01;
  const char *spec[3] = { "time", "1.z", "s.Fz" }, *units[3];
  feChannel ch[3];
  for (int i = 0; i < 3; i++) CHECK(fe_channelParse(&m, &d, spec[i], &ch[i], &units[i]) == FE_OK);
  char path[512];
  snprintf(path, sizeof(path), "%s", tmp_path("test_output.csv"));
  long long nsteps;
  double interval = fe_recorderGrid(0.01, m.opt.dt, &nsteps);
  if (!CHECK(fe_recorderOpen(&r, path, ch, spec, units, 3, 0, interval, err, sizeof(err)) == FE_OK)) {
    printf("# %s\n", err);
    return;
  }
  fe_forward(&m, &d);                           // forces of the first row
  fe_recorderSample(&r, &m, &d);
  while (d.time < 1 - 0.5 * m.opt.dt) {
    fe_step(&m, &d);
    fe_recorderSample(&r, &m, &d);
  }
  CHECK(r.rows == 101);
  fe_recorderFlush(&r);                        // the file stays open: the rows are on disk now
  char first[256] = "";
  static double rows[128][3];
  int lines = read_back(path, first, sizeof(first), rows, 128);
  CHECK(lines == 102);
  CHECK(!strcmp(first, "time [s],1.z [m],s.Fz [N]\n"));
  double w = sqrt(1e6 / 1000), worst_t = 0, worst_z = 0, worst_f = 0;
  for (int i = 0; i < 101 && i < lines - 1; i++) {
    worst_t = fmax(worst_t, fabs(rows[i][0] - 0.01 * i));
    worst_z = fmax(worst_z, fabs(rows[i][1] - 0.01 * cos(w * rows[i][0])));
    worst_f = fmax(worst_f, fabs(rows[i][2] + 1e6 * rows[i][1]));   // the spring pulls back: Fz on b = -k z
  }
  printf("# rows off the grid by %.2e s, z off the analytic motion by %.2e m\n", worst_t, worst_z);
  CHECK(worst_t < 1e-9);
  CHECK(worst_z < 0.01 * w * m.opt.dt);         // the integrator's phase error, order w dt
  // the forces of a row are those the step derived from its start (fe_step: forward, then advance):
  // one step behind the positions, so Fz + k z is at most k |dz/dt| dt <= k z0 w dt
  printf("# Fz + k z at most %.1f N (one step of the spring force: %.1f N)\n", worst_f, 1e6 * 0.01 * w * m.opt.dt);
  CHECK(worst_f <= 1.01 * 1e6 * 0.01 * w * m.opt.dt);
  fe_recorderWrite(&r, &m, &d);                // one row now, off the grid
  CHECK(r.rows == 102);
  fe_recorderClose(&r);
  CHECK(r.file == NULL);
  CHECK(read_back(path, first, sizeof(first), rows, 0) == 103);
  fe_freeData(&d);
  fe_freeModel(&m);
}

/* /dev/full: the header cannot be written, open says so with the file named */
static void test_full_device(void) {
  feRecorder r;
  feChannel ch = { FE_CH_TIME, 0 };
  const char *names[1] = { "time" }, *units[1] = { "s" };
  CHECK(fe_recorderOpen(&r, "/dev/full", &ch, names, units, 1, 0, 0.1, err, sizeof(err)) == FE_ERROR);
  printf("# %s\n", err);
  CHECK(strstr(err, "'/dev/full'") != NULL);
  CHECK(strstr(err, "No space left on device") != NULL);
  CHECK(r.file == NULL);
}

/* a file size limit of 1000 bytes (RLIMIT_FSIZE: writes past it fail with EFBIG, the one that crosses
   it is short): 20000 rows asked, the write fails, the recorder counts the complete rows in the file
   and cuts the partial one off */
static void test_size_limit(void) {
  feModel m;
  feData d;
  feRecorder r;
  if (!CHECK(one_mass(&m, 1e-3) == FE_OK)) return;
  fe_makeData(&m, &d);
  const char *spec[2] = { "time", "1.z" }, *units[2];
  feChannel ch[2];
  for (int i = 0; i < 2; i++) CHECK(fe_channelParse(&m, &d, spec[i], &ch[i], &units[i]) == FE_OK);
  char path[512];
  snprintf(path, sizeof(path), "%s", tmp_path("test_output_limit.csv"));
  struct rlimit old, lim;
  getrlimit(RLIMIT_FSIZE, &old);
  lim = old;
  lim.rlim_cur = 1000;
  void (*oldsig)(int) = signal(SIGXFSZ, SIG_IGN);
  setrlimit(RLIMIT_FSIZE, &lim);
  int st = fe_recorderOpen(&r, path, ch, spec, units, 2, 0, 1e-3, err, sizeof(err));
  CHECK(st == FE_OK);
  int failed = 0;
  for (int i = 0; i < 20000 && st == FE_OK && !failed; i++) {
    d.time = 1e-3 * i;
    failed = fe_recorderWrite(&r, &m, &d) != FE_OK;
  }
  if (!failed) failed = fe_recorderFlush(&r) != FE_OK;
  CHECK(failed);
  long long in_file = r.rows_written;
  CHECK(fe_recorderFinish(&r, err, sizeof(err)) == FE_ERROR);
  setrlimit(RLIMIT_FSIZE, &old);
  signal(SIGXFSZ, oldsig);
  printf("# %s\n", err);
  CHECK(strstr(err, path) != NULL);
  CHECK(strstr(err, "File too large") != NULL);
  char want[64];
  snprintf(want, sizeof(want), "%lld complete rows", in_file);
  CHECK(strstr(err, want) != NULL);
  char first[256] = "";
  int lines = read_back(path, first, sizeof(first), NULL, 0);
  printf("# %d lines in the file, %lld rows counted\n", lines, in_file);
  CHECK(in_file > 0 && lines == in_file + 1);
  FILE *f = fopen(path, "rb");
  int last = -1;
  if (f) { fseek(f, -1, SEEK_END); last = fgetc(f); fclose(f); }
  CHECK(last == '\n');                         // no partial row at the end
  fe_freeData(&d);
  fe_freeModel(&m);
}

/* one value through fe_formatG10 against the C library's "%.10g"; returns 1 when they agree */
static int same_as_printf(double v) {
  char want[64], got[64];
  snprintf(want, sizeof(want), "%.10g", v);
  int n = fe_formatG10(v, got);
  if (n == (int)strlen(want) && !strcmp(want, got)) return 1;
  printf("# %.17g: printf '%s', fe_formatG10 '%s' (%d)\n", v, want, got, n);
  return 0;
}

static uint64_t rng_state = 0x9e3779b97f4a7c15ULL;
static uint64_t rng(void) {                      /* xorshift64* */
  rng_state ^= rng_state >> 12, rng_state ^= rng_state << 25, rng_state ^= rng_state >> 27;
  return rng_state * 0x2545f4914f6cdd1dULL;
}

/* the recorder's cells: fe_formatG10 writes what printf's "%.10g" writes, byte for byte, on random
   bit patterns (every exponent, NaN and infinities among them), on decimal values of ten and eleven
   digits (exact ties such as 12345678905 and the cases next to them), on powers of ten and the
   values that round up to the next decade, on the switch between the fixed and the exponent form
   (1e-5, 1e10) and on signed zeros and subnormals */
static void test_format_g10(void) {
  int bad = 0;
  for (int i = 0; i < 300000; i++) {
    uint64_t u = rng();
    double v;
    memcpy(&v, &u, sizeof(v));
    bad += !same_as_printf(v);
  }
  for (int i = 0; i < 300000; i++) {             /* decimal mantissas, ties among them */
    double m = (double)(rng() % 100000000000ULL);
    int e = (int)(rng() % 80) - 45;
    bad += !same_as_printf(m * pow(10, e)) + !same_as_printf(-m / pow(10, -e));
    bad += !same_as_printf(nextafter(m * pow(10, e), 0)) + !same_as_printf(nextafter(m * pow(10, e), 1e300));
  }
  for (int e = -330; e <= 310; e++) {
    double p = pow(10, e);
    bad += !same_as_printf(p) + !same_as_printf(nextafter(p, 0)) + !same_as_printf(nextafter(p, 1e300));
    bad += !same_as_printf(9.9999999995 * p) + !same_as_printf(9.99999999949 * p) + !same_as_printf(-p);
  }
  const double edge[] = { 0.0, -0.0, 1e-5, 9.9999999995e-5, 0.0001, 1e10, 9999999999.5, 9999999999.4,
                          12345678905.0, 12345678915.0, 0.5, 1.5, 2.5e-7, 5e-324, 2.2250738585072014e-308,
                          1.7976931348623157e308, -1.74165315e-24, 220.5, 0.02, 1.0 / 3 };
  for (size_t i = 0; i < sizeof(edge) / sizeof(edge[0]); i++) bad += !same_as_printf(edge[i]);
  CHECK(bad == 0);
}

int main(void) {
  T_RUN(test_format_g10);
  T_RUN(test_channel_names);
  T_RUN(test_grid);
  T_RUN(test_open_errors);
  T_RUN(test_rows_on_the_grid_and_flush);
  T_RUN(test_full_device);
  T_RUN(test_size_limit);
  return t_done();
}
