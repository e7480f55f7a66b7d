/* Tests of sampled irregularities: sign conventions of the combined quantities, interpolation and
   derivatives, the file reader (header directives, options, errors naming file and line), the
   writer by a round trip, and the cost per call. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "irregularity.h"
#include "irregularity_psd.h"
#include "model.h"
#include "t.h"

static char err[FE_ERRLEN];
static char path[64];

static const char *write_tmp(const char *text) {
  strcpy(path, "/tmp/ferro_irr_XXXXXX");
  int fd = mkstemp(path);
  FILE *f = fdopen(fd, "w");
  fputs(text, f);
  fclose(f);
  return path;
}

/* gauge > 0 widens (left rail left, right rail right); cross level > 0 raises the right rail */
static void test_conventions(void) {
  double s[2] = { 0, 1 }, v[8] = { 0.001, 0.002, 0.004, 0.006, 0.001, 0.002, 0.004, 0.006 };
  feIrregularity irr;
  CHECK(fe_irrMake(&irr, 2, s, v, FE_IRR_COLS_COMBINED, 0, err, sizeof err) == FE_OK);
  feIrrPoint p;
  fe_irrAt(&irr, 0.5, NULL, &p);
  NEAR(p.yl, 0.001 + 0.003, 1e-15);
  NEAR(p.yr, 0.001 - 0.003, 1e-15);
  NEAR(p.zl, 0.002 - 0.002, 1e-15);
  NEAR(p.zr, 0.002 + 0.002, 1e-15);
  NEAR(p.align, 0.001, 1e-15);
  NEAR(p.level, 0.002, 1e-15);
  NEAR(p.cross, 0.004, 1e-15);
  NEAR(p.gauge, 0.006, 1e-15);
  fe_irrAt(&irr, -0.1, NULL, &p);    // outside: ideal track
  CHECK(p.yl == 0 && p.gauge == 0);
  fe_irrAt(&irr, 1.1, NULL, &p);
  CHECK(p.zr == 0 && p.level == 0);
  fe_irrFree(&irr);
}

/* linear: exact on linear data, slopes per interval; cubic: a sine to 1e-5 of its amplitude */
static void test_interpolation(void) {
  int n = 401;
  double *s = malloc(n * sizeof *s), *v = malloc(4 * n * sizeof *v), L = 20;
  for (int i = 0; i < n; i++) {
    s[i] = 0.25 * i + (i % 3) * 0.01;    // not uniform
    double w = 2 * M_PI / L;
    v[4 * i] = 1e-3 * sin(w * s[i]);
    v[4 * i + 1] = 2e-3 * s[i];
    v[4 * i + 2] = v[4 * i + 3] = 0;
  }
  feIrregularity lin, cub;
  CHECK(fe_irrMake(&lin, n, s, v, FE_IRR_COLS_RAILS, 0, err, sizeof err) == FE_OK);
  CHECK(fe_irrMake(&cub, n, s, v, FE_IRR_COLS_RAILS, 1, err, sizeof err) == FE_OK);
  CHECK(lin.ds == 0);
  double worst = 0, worstd = 0;
  int hint = 0;
  for (double x = 1; x < 99; x += 0.377) {
    feIrrPoint p, q;
    fe_irrAt(&lin, x, &hint, &p);
    fe_irrAt(&cub, x, NULL, &q);
    CHECK(fabs(p.yr - 2e-3 * x) < 1e-15 && fabs(p.dyr - 2e-3) < 1e-12);
    worst = fmax(worst, fabs(q.yl - 1e-3 * sin(2 * M_PI / L * x)));
    worstd = fmax(worstd, fabs(q.dyl - 1e-3 * 2 * M_PI / L * cos(2 * M_PI / L * x)));
  }
  printf("# cubic on a 20 m sine sampled at 0.25 m: error %.3g m, slope %.3g\n", worst, worstd);
  CHECK(worst < 1e-3 * 1e-4 && worstd < 1e-3 * 1e-3);
  fe_irrFree(&lin); fe_irrFree(&cub);
  free(s); free(v);
}

static void test_read(void) {
  const char *p = write_tmp("# measured, left/right rails\n"
                            "#   columns: s yl yr zl zr\n"
                            "# unit: mm\n"
                            "\n"
                            "0.0  1 2 3 4\n"
                            "  0.5  -1 -2 -3 -4   \n"
                            "# a remark\n"
                            "1.0 0 0 0 1e1\n");
  feIrregularity irr;
  CHECK(fe_irrRead(&irr, p, NULL, err, sizeof err) == FE_OK);
  CHECK(irr.n == 3 && irr.ds == 0.5);
  feIrrPoint q;
  fe_irrAt(&irr, 0.25, NULL, &q);
  NEAR(q.yl, 0, 1e-18);
  fe_irrAt(&irr, 1.0, NULL, &q);
  NEAR(q.zr, 0.010, 1e-18);
  fe_irrFree(&irr);
  feIrrOptions o = { .unit = FE_IRR_UNIT_M };     // the option wins over the header
  CHECK(fe_irrRead(&irr, p, &o, err, sizeof err) == FE_OK);
  fe_irrAt(&irr, 1.0, NULL, &q);
  NEAR(q.zr, 10, 1e-15);
  fe_irrFree(&irr);
  unlink(p);
}

/* each error names the file and the line */
static void read_error(const char *text, const char *what) {
  const char *p = write_tmp(text);
  feIrregularity irr;
  char where[96];
  int st = fe_irrRead(&irr, p, NULL, err, sizeof err);
  snprintf(where, sizeof where, "%s:", p);
  if (!CHECK(st == FE_ERROR && strstr(err, where) && strstr(err, what))) printf("#   %s\n", err);
  unlink(p);
}

static void test_read_errors(void) {
  const char *h = "# columns: s align level cross gauge\n# unit: mm\n";
  char t[512];
  snprintf(t, sizeof t, "%s0 1 2 3 4\n1 1 2 x3 4\n", h);
  read_error(t, ":4: column 4: 'x3' is not a number");
  snprintf(t, sizeof t, "%s0 1 2 3 4\n1 1 2 3\n", h);
  read_error(t, ":4: 4 columns, 5 expected");
  snprintf(t, sizeof t, "%s0 1 2 3 4 5\n", h);
  read_error(t, ":3: more than 5 columns");
  snprintf(t, sizeof t, "%s0 1 2 3 4\n1 1 2 3 4\n1 1 2 3 4\n", h);
  read_error(t, ":5: s = 1 m is not greater than the previous 1 m");
  read_error("# columns: s align level cross gauge\n0 1 2 3 4\n", ":2: unit not stated");
  read_error("# unit: m\n0 1 2 3 4\n", ":2: columns not stated");
  read_error("# unit: inch\n0 1 2 3 4\n", ":1: bad header line");
  snprintf(t, sizeof t, "%s0 1 2 3 4\n", h);
  read_error(t, "1 data lines, at least 2");
  feIrregularity irr;
  CHECK(fe_irrRead(&irr, "/nonexistent/irr.txt", NULL, err, sizeof err) == FE_ERROR &&
        strstr(err, "/nonexistent/irr.txt: cannot open"));
}

/* a synthesised realisation written in mm and m, in both layouts, reads back the same */
static void test_round_trip(void) {
  feIrrSynth sy = { .spectrum = FE_PSD_GERMAN_HIGH, .seed = 5, .length = 300, .cubic = 1 };
  feIrregularity a, b;
  CHECK(fe_irrSynth(&a, &sy, NULL, err, sizeof err) == FE_OK);
  for (int layout = FE_IRR_COLS_COMBINED; layout <= FE_IRR_COLS_RAILS; layout++)
    for (int unit = FE_IRR_UNIT_M; unit <= FE_IRR_UNIT_MM; unit++) {
      strcpy(path, "/tmp/ferro_irr_XXXXXX");
      close(mkstemp(path));
      CHECK(fe_irrWrite(&a, path, layout, unit, err, sizeof err) == FE_OK);
      feIrrOptions o = { .cubic = 1 };
      CHECK(fe_irrRead(&b, path, &o, err, sizeof err) == FE_OK);
      CHECK(b.n == a.n);
      double worst = 0;
      for (int i = 0; i < a.n * 4; i++) worst = fmax(worst, fabs(a.rail[i] - b.rail[i]));
      for (double x = 0.1; x < 300; x += 1.37) {
        feIrrPoint p, q;
        fe_irrAt(&a, x, NULL, &p);
        fe_irrAt(&b, x, NULL, &q);
        worst = fmax(worst, fabs(p.cross - q.cross) + fabs(p.dzl - q.dzl));
      }
      CHECK(worst < 1e-15);
      fe_irrFree(&b);
      unlink(path);
    }
  fe_irrFree(&a);
}

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static void test_cost(void) {
  feIrrSynth sy = { .spectrum = FE_PSD_GERMAN_LOW, .seed = 9, .length = 1000 };
  feIrregularity lin, cub;
  CHECK(fe_irrSynth(&lin, &sy, NULL, err, sizeof err) == FE_OK);
  sy.cubic = 1;
  CHECK(fe_irrSynth(&cub, &sy, NULL, err, sizeof err) == FE_OK);
  int n = 2000000;
  double sum = 0, ds = 25 * 2.5e-4;
  feIrrPoint p;
  double t0 = now();
  for (int i = 0; i < n; i++) { fe_irrAt(&lin, fmod(i * ds, 1000), NULL, &p); sum += p.yl; }
  double t1 = now();
  for (int i = 0; i < n; i++) { fe_irrAt(&cub, fmod(i * ds, 1000), NULL, &p); sum += p.yl; }
  double t2 = now();
  printf("# cost: fe_irrAt linear %.1f ns, cubic %.1f ns per call (%g)\n", (t1 - t0) / n * 1e9,
         (t2 - t1) / n * 1e9, sum);
  CHECK((t2 - t1) / n < 2e-6);
  fe_irrFree(&lin); fe_irrFree(&cub);
}

/* outside the samples, NaN and 1e300 included, the irregularity is zero (the lookup's index is
   range-checked before its conversion to int) */
static void test_lookup_far_outside(void) {
  double s[3] = { 0, 1, 2 }, v[12] = { 1, 2, 3, 4, 2, 3, 4, 5, 3, 4, 5, 6 };
  feIrregularity irr;
  CHECK(fe_irrMake(&irr, 3, s, v, FE_IRR_COLS_RAILS, 0, err, sizeof err) == FE_OK);
  const double far[] = { NAN, 1e300, -1e300, INFINITY, 2.5 };
  for (int i = 0; i < 5; i++) {
    feIrrPoint p;
    int hint = 0;
    fe_irrAt(&irr, far[i], &hint, &p);
    CHECK(p.yl == 0 && p.zr == 0 && p.dyl == 0 && p.align == 0 && p.gauge == 0);
  }
  feIrrPoint p;
  fe_irrAt(&irr, 2, NULL, &p);   // the last sample itself
  NEAR(p.yl, 3, 1e-15);
  fe_irrFree(&irr);
}

/* sizes an input sets: samples of a table, of a synthesis, its longest wavelength, rows of a file */
static void test_limits(void) {
  int n = FE_IRR_SAMPLES_MAX + 1;
  double *s = calloc((size_t)n, sizeof *s), *v = calloc((size_t)n * 4, sizeof *v);
  CHECK(s && v);
  for (int i = 0; i < n; i++) s[i] = i;
  feIrregularity irr;
  CHECK(fe_irrMake(&irr, n, s, v, FE_IRR_COLS_RAILS, 0, err, sizeof err) == FE_ERROR);
  CHECK(strstr(err, "4000001 samples, at most 4000000") != NULL);
  free(s); free(v);
  // a band to 1e12 m: the FFT grid doubled past INT_MAX before (an endless loop)
  feIrrSynth sy = { .spectrum = FE_PSD_GERMAN_LOW, .seed = 1, .length = 300, .lambda_min = 3, .lambda_max = 1e12 };
  CHECK(fe_irrSynth(&irr, &sy, NULL, err, sizeof err) == FE_ERROR);
  CHECK(strstr(err, "lambda_max = 1e+12 m, at most 1000 m") != NULL);
  sy.lambda_max = 1000; sy.ds = 1e-3;   // 8 lambda_max / ds = 8e6 FFT points
  CHECK(fe_irrSynth(&irr, &sy, NULL, err, sizeof err) == FE_ERROR);
  CHECK(strstr(err, "needs 8e+06 samples, at most 4000000") != NULL);
  sy.lambda_max = 150; sy.ds = 0; sy.length = 2e6;   // 2000 km at 0.25 m: 8e6 samples
  CHECK(fe_irrSynth(&irr, &sy, NULL, err, sizeof err) == FE_ERROR);
  CHECK(strstr(err, "length 2e+06 m at ds = 0.25 m is 8e+06 samples, at most 4000000") != NULL);
  // a file of 4 000 001 rows: refused at the line past the limit
  strcpy(path, "/tmp/ferro_irr_XXXXXX");
  FILE *f = fdopen(mkstemp(path), "w");
  CHECK(f != NULL);
  fputs("# columns: s align level cross gauge\n# unit: mm\n", f);
  for (int i = 0; i <= FE_IRR_SAMPLES_MAX; i++) fprintf(f, "%d 0 0 0 0\n", i);
  fclose(f);
  feIrrOptions o = { 0 };
  CHECK(fe_irrRead(&irr, path, &o, err, sizeof err) == FE_ERROR);
  CHECK(strstr(err, ":4000003: more than 4000000 data lines") != NULL);
  unlink(path);
}

int main(void) {
  T_RUN(test_conventions);
  T_RUN(test_interpolation);
  T_RUN(test_read);
  T_RUN(test_read_errors);
  T_RUN(test_round_trip);
  T_RUN(test_cost);
  T_RUN(test_lookup_far_outside);
  T_RUN(test_limits);
  return t_done();
}
