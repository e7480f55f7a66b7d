/* libFuzzer harness of the track built from a recorded table (fe_trackFromTable), fed as the Lua
   reader feeds it: rows of up to five numbers (s kappa cant kappav gauge) parsed from the input,
   the first byte picking the columns present and the interpolation. The C side must check whatever
   it is given (non-increasing s, NaN, huge values); a track that builds is evaluated along its
   range and beyond, every value finite. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"
#include "track.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define MAXROW 4096

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size < 1) return 0;
  unsigned o = data[0];
  static double col[5][MAXROW];
  char *text = malloc(size);
  if (!text) return 0;
  memcpy(text, data + 1, size - 1);
  text[size - 1] = 0;
  int n = 0, ncol = 2 + (int)(o % 4);   // s kappa, + cant, + kappav, + gauge
  char *p = text, *e;
  while (n < MAXROW) {                  // numbers in reading order, row by row
    int k = 0;
    for (; k < ncol; k++) {
      double v = strtod(p, &e);
      if (e == p) break;
      col[k][n] = v;
      p = e;
      while (*p == ',' || *p == ' ' || *p == '\t' || *p == '\n') p++;
    }
    if (k < ncol) break;
    n++;
  }
  free(text);
  feTrackTable tab = { .n = n, .s = col[0], .kappa = col[1], .cant = ncol > 2 ? col[2] : NULL,
                       .kappav = ncol > 3 ? col[3] : NULL, .gauge = ncol > 4 ? col[4] : NULL,
                       .smooth = (o >> 2) & 1 };
  feTrack t;
  char err[FE_ERRLEN];
  if (fe_trackFromTable(&t, &tab, err, sizeof err) == FE_OK) {
    feTrackCursor cur;
    memset(&cur, 0, sizeof cur);
    for (int i = -2; i <= 66; i++) {
      feTrackPoint q;
      fe_trackAt(&t, t.s0 + (t.s1 - t.s0) * i / 64.0, &cur, &q);
      double X, Y;
      fe_trackXy(&t, t.s0 + (t.s1 - t.s0) * i / 64.0, &X, &Y);
      if (!isfinite(X) || !isfinite(Y)) abort();
    }
    fe_trackFree(&t);
  }
  return 0;
}
