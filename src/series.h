/* Series: a table of named columns (a recorded run read back from CSV, or a derived result) held as
   one array of doubles per column, and the column statistics (min, max, mean, rms, percentiles) and
   look-ups (the row of a time or a distance) that work on a range of rows. Post-processing only. */
#ifndef FERRO_SERIES_H
#define FERRO_SERIES_H

#include <stddef.h>

#include "error.h"

typedef struct {
  int ncol;               // columns
  long nrow;              // rows
  long cap;               // rows allocated per column
  char **name;            // column names (ncol), "1.1.1.L.Y"
  char **unit;            // their units (ncol), "" when the header gave none
  double **col;           // col[j][i]: value of column j in row i (ncol x cap)
} feTable;

typedef struct {
  long n;                 // values counted (NaN skipped)
  double min, max, mean;
  double rms;             // sqrt(mean of squares)
  double std;             // standard deviation about the mean (divided by n)
} feStats;

// an empty table of ncol columns with room for cap rows; names/units copied (units may be NULL)
int fe_tableMake(feTable *t, int ncol, long cap, const char *const *names, const char *const *units,
                 char *err, size_t errlen);
void fe_tableFree(feTable *t);
// appends one row of ncol values (grows the columns)
int fe_tableAppend(feTable *t, const double *row, char *err, size_t errlen);
// column index of `name` (-1: none)
int fe_tableFind(const feTable *t, const char *name);

// reads a CSV file with a header line of names, each optionally followed by " [unit]"; cells are
// numbers (empty cells read as NaN); lines starting with '#' are skipped. FE_ERROR names the file,
// the line and the column of a bad cell
int fe_tableRead(feTable *t, const char *path, char *err, size_t errlen);
// writes columns cols[0..ncols) of rows [i0, i1) as CSV with a "name [unit]" header
int fe_tableWrite(const feTable *t, const char *path, const int *cols, int ncols, long i0, long i1,
                  char *err, size_t errlen);

// statistics of x[0..n) (NaN skipped)
void fe_seriesStats(const double *x, long n, feStats *st);
// the p-th percentile (0..100) of x[0..n), linear between order statistics (rank p/100·(n-1));
// scratch holds n doubles. NaN when no finite value
double fe_seriesPercentile(const double *x, long n, double p, double *scratch);
// first row i with x[i] >= v in the non-decreasing x[0..n) (n when none)
long fe_seriesLower(const double *x, long n, double v);
// 1 when x[0..n) never decreases
int fe_seriesMonotone(const double *x, long n);

#endif
