/* Tests of series.c: a CSV with units read back column by column, bad cells named by line and
   column, written back identically; moments and percentiles against their definitions (a sorted
   copy, numpy's linear rule); the row of a time by binary search. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "series.h"
#include "t.h"

static char err[FE_ERRLEN];

static const char *tmp(const char *name) {
  static char buf[512];
  const char *d = getenv("FERRO_TMP");
  snprintf(buf, sizeof buf, "%s/%s", d && *d ? d : "/tmp", name);
  return buf;
}

static void write_text(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  fputs(text, f);
  fclose(f);
}

static void csv_round_trip(void) {
  char path[512];
  snprintf(path, sizeof path, "%s", tmp("series_a.csv"));
  write_text(path, "# a comment\ntime [s],s [m],1.1.1.L.Y [N],plain\n0,0,1.5,7\n0.01,0.2,-2.5e3,\n0.02,0.4,3,9\n");
  feTable t;
  CHECK(fe_tableRead(&t, path, err, sizeof err) == FE_OK);
  CHECK(t.ncol == 4 && t.nrow == 3);
  CHECK(!strcmp(t.name[2], "1.1.1.L.Y") && !strcmp(t.unit[2], "N"));
  CHECK(!strcmp(t.name[3], "plain") && !strcmp(t.unit[3], ""));
  NEAR(t.col[2][1], -2500, 0);
  CHECK(isnan(t.col[3][1]));
  CHECK(fe_tableFind(&t, "s") == 1 && fe_tableFind(&t, "nope") == -1);
  char back[512];
  snprintf(back, sizeof back, "%s", tmp("series_b.csv"));
  int cols[] = { 0, 2 };
  CHECK(fe_tableWrite(&t, back, cols, 2, 1, 3, err, sizeof err) == FE_OK);
  feTable u;
  CHECK(fe_tableRead(&u, back, err, sizeof err) == FE_OK);
  CHECK(u.ncol == 2 && u.nrow == 2 && !strcmp(u.unit[1], "N"));
  NEAR(u.col[0][0], 0.01, 0);
  NEAR(u.col[1][1], 3, 0);
  fe_tableFree(&u);
  fe_tableFree(&t);
  write_text(path, "a,b\n1,2\n3,x\n");
  CHECK(fe_tableRead(&t, path, err, sizeof err) == FE_ERROR && strstr(err, "line 3, column 2 ('b')"));
  write_text(path, "a,b\n1,2,3\n");
  CHECK(fe_tableRead(&t, path, err, sizeof err) == FE_ERROR && strstr(err, "more cells"));
  CHECK(fe_tableRead(&t, tmp("no_such_file.csv"), err, sizeof err) == FE_ERROR && strstr(err, "cannot open"));
}

static int cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static void statistics(void) {
  long n = 10001;
  double *x = malloc(sizeof(double) * (size_t)n), *s = malloc(sizeof(double) * (size_t)n), *sc = malloc(sizeof(double) * (size_t)n);
  unsigned long long r = 12345;
  double sum = 0, sum2 = 0;
  for (long i = 0; i < n; i++) {
    r = r * 6364136223846793005ULL + 1442695040888963407ULL;
    x[i] = (double)(r >> 11) / 9007199254740992.0 * 10 - 3;
    sum += x[i]; sum2 += x[i] * x[i];
  }
  memcpy(s, x, sizeof(double) * (size_t)n);
  qsort(s, (size_t)n, sizeof(double), cmp);
  feStats st;
  fe_seriesStats(x, n, &st);
  NEAR(st.min, s[0], 0);
  NEAR(st.max, s[n - 1], 0);
  NEAR_REL(st.mean, sum / (double)n, 1e-12);
  NEAR_REL(st.rms, sqrt(sum2 / (double)n), 1e-12);
  NEAR_REL(st.std, sqrt(sum2 / (double)n - st.mean * st.mean), 1e-9);
  const double p[] = { 0, 0.15, 50, 99.85, 100, 37.5 };
  for (int k = 0; k < 6; k++) {
    double rank = p[k] / 100 * (double)(n - 1);
    long lo = (long)floor(rank);
    double e = lo + 1 < n ? s[lo] + (rank - (double)lo) * (s[lo + 1] - s[lo]) : s[lo];
    NEAR(fe_seriesPercentile(x, n, p[k], sc), e, 1e-12);
  }
  double four[] = { 4, 1, NAN, 3, 2 };   // NaN skipped: median of 1..4 is 2.5
  NEAR(fe_seriesPercentile(four, 5, 50, sc), 2.5, 1e-15);
  CHECK(isnan(fe_seriesPercentile(four, 5, 101, sc)));
  double tt[] = { 0, 0.1, 0.2, 0.3 };
  CHECK(fe_seriesLower(tt, 4, 0.15) == 2 && fe_seriesLower(tt, 4, -1) == 0 && fe_seriesLower(tt, 4, 9) == 4);
  CHECK(fe_seriesMonotone(tt, 4) && !fe_seriesMonotone(four, 4));
  free(x); free(s); free(sc);
}

/* numbers read exactly as strtod reads them (the reader's fast path rounds correctly) */
static void numbers_as_strtod(void) {
  char path[512];
  snprintf(path, sizeof path, "%s", tmp("series_num.csv"));
  FILE *f = fopen(path, "w");
  fprintf(f, "a,b,c\n");
  unsigned long long r = 99;
  double want[3000];
  int n = 0;
  for (int i = 0; i < 1000; i++) {
    r = r * 6364136223846793005ULL + 1442695040888963407ULL;
    double x = ((double)(r >> 11) / 9007199254740992.0 - 0.5) * pow(10, (int)(r % 40) - 20);
    char a[64], b[64], c[64];
    snprintf(a, sizeof a, "%.10g", x); snprintf(b, sizeof b, "%.17g", x); snprintf(c, sizeof c, "%.6f", x);
    fprintf(f, "%s,%s,%s\n", a, b, c);
    want[n++] = strtod(a, NULL); want[n++] = strtod(b, NULL); want[n++] = strtod(c, NULL);
  }
  fprintf(f, "1e300,-0.0000000000000000000000001234,123456789012345678901234\n");
  fclose(f);
  feTable t;
  CHECK(fe_tableRead(&t, path, err, sizeof err) == FE_OK);
  int bad = 0;
  for (int i = 0; i < 1000; i++)
    for (int j = 0; j < 3; j++) bad += t.col[j][i] != want[3 * i + j];
  CHECK(bad == 0);
  CHECK(t.col[0][1000] == 1e300 && t.col[1][1000] == strtod("-0.0000000000000000000000001234", NULL) &&
        t.col[2][1000] == strtod("123456789012345678901234", NULL));
  fe_tableFree(&t);
}

int main(void) {
  T_RUN(numbers_as_strtod);
  T_RUN(csv_round_trip);
  T_RUN(statistics);
  return t_done();
}
