/* libFuzzer harness of the irregularity file reader (fe_irrRead): the first byte picks the options
   (columns, unit, cubic, fade-in), the rest is the file. Irregularities that load are evaluated
   across their range and beyond; every value must be finite. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "error.h"
#include "fuzz_util.h"
#include "irregularity.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size < 1) return 0;
  unsigned o = data[0];
  feIrrOptions opt = { .columns = (int)(o % 3), .unit = (int)((o / 3) % 3), .cubic = (o >> 4) & 1,
                       .fade = (o >> 5) & 1 ? 10 : 0 };
  const char *path = fuzz_file("irr", data + 1, size - 1);
  if (!path) return 0;
  feIrregularity irr;
  char err[FE_ERRLEN];
  if (fe_irrRead(&irr, path, &opt, err, sizeof err) == FE_OK) {
    double s0 = irr.s[0], s1 = irr.s[irr.n - 1];
    int hint = 0;
    for (int i = -2; i <= 66; i++) {
      feIrrPoint q;
      fe_irrAt(&irr, s0 + (s1 - s0) * i / 64.0, &hint, &q);
      if (!isfinite(q.yl) || !isfinite(q.zr) || !isfinite(q.dyl) || !isfinite(q.gauge)) abort();
    }
    fe_irrFree(&irr);
  }
  return 0;
}
