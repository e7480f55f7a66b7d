/* Tiny test harness for the C tests: TAP lines, check / near helpers, skips for absent reference data,
   and a closing "N passed, N failed, N skipped" line. One test file per engine file; each calls T_RUN
   for its cases. */
#ifndef FERRO_TEST_H
#define FERRO_TEST_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static int t_pass, t_fail, t_skip_n, t_todo_n, t_num;
static const char *t_case = "";

/* record one check; prints a TAP line */
static int t_report(int ok, const char *file, int line, const char *what) {
  t_num++;
  if (ok) {
    t_pass++;
    printf("ok %d - %s: %s\n", t_num, t_case, what);
  } else {
    t_fail++;
    printf("not ok %d - %s: %s (%s:%d)\n", t_num, t_case, what, file, line);
  }
  return ok;
}

#define CHECK(cond) t_report((cond) != 0, __FILE__, __LINE__, #cond)

/* |a - b| <= tol, printing both values on failure */
#define NEAR(a, b, tol) do { \
    double t_a_ = (a), t_b_ = (b), t_t_ = (tol); \
    if (!t_report(fabs(t_a_ - t_b_) <= t_t_, __FILE__, __LINE__, #a " ~ " #b)) \
      printf("#   got %.10g, expected %.10g, tolerance %.3g\n", t_a_, t_b_, t_t_); \
  } while (0)

/* relative tolerance: |a - b| <= rel * |b| */
#define NEAR_REL(a, b, rel) do { \
    double t_a_ = (a), t_b_ = (b), t_r_ = (rel); \
    if (!t_report(fabs(t_a_ - t_b_) <= t_r_ * fabs(t_b_), __FILE__, __LINE__, #a " ~ " #b)) \
      printf("#   got %.10g, expected %.10g, relative tolerance %.3g\n", t_a_, t_b_, t_r_); \
  } while (0)

/* the reference data folder: $FERRO_DATA, else $FERRO_SHARED/data (the older variable), else
   ../shared/data (beside the checkout: the tests run from the checkout's root) */
static inline const char *data_root(void) {
  static char buf[1024];
  const char *d = getenv("FERRO_DATA"), *s = getenv("FERRO_SHARED");
  if (d && *d) return d;
  if (snprintf(buf, sizeof buf, "%s/data", s && *s ? s : "../shared") >= (int)sizeof buf)
    printf("# FERRO_SHARED cut to %d characters\n", (int)sizeof buf - 1);
  return buf;
}

/* path of a reference data file: data_root()/rel (one static buffer: copy it to keep two) */
static inline const char *data_path(const char *rel) {
  static char buf[2048];
  if (snprintf(buf, sizeof buf, "%s/%s", data_root(), rel) >= (int)sizeof buf)
    printf("# reference data path cut to %d characters: %s\n", (int)sizeof buf - 1, buf);
  return buf;
}

/* records a skipped check: TAP "ok N - case # SKIP reason" */
static inline void t_skip(const char *reason) {
  t_num++;
  t_skip_n++;
  printf("ok %d - %s # SKIP %s\n", t_num, t_case, reason);
}

/* a check known to fail, not yet fixed (TAP TODO): "not ok N - case: what # TODO reason" while it
   fails, counted as a known failure (not a failure, never a skip); "ok ... # TODO" once it passes */
static inline void t_todo(int ok, const char *what, const char *reason) {
  t_num++;
  if (ok) t_pass++;
  else t_todo_n++;
  printf("%sok %d - %s: %s # TODO %s\n", ok ? "" : "not ", t_num, t_case, what, reason);
}

/* 1 when the reference data file rel can be read; else records a skip naming it and FERRO_DATA */
static inline int t_have_data(const char *rel) {
  FILE *f = fopen(data_path(rel), "r");
  if (f) { fclose(f); return 1; }
  char why[2200];
  snprintf(why, sizeof why, "reference data %s not found (set FERRO_DATA to the reference data folder)",
           data_path(rel));
  t_skip(why);
  return 0;
}

/* returns from the test case, as a skip, when the reference data file rel is absent */
#define NEED_DATA(rel) do { if (!t_have_data(rel)) return; } while (0)

#define T_RUN(fn) do { t_case = #fn; fn(); } while (0)

static int t_done(void) {
  printf("1..%d\n", t_num);
  if (t_todo_n) printf("%d passed, %d failed, %d skipped, %d known failures\n", t_pass, t_fail, t_skip_n, t_todo_n);
  else printf("%d passed, %d failed, %d skipped\n", t_pass, t_fail, t_skip_n);
  return t_fail ? 1 : 0;
}

#endif
