/* libFuzzer harness of the profile point-file reader (fe_profileLoad): the first byte picks the
   options (wheel or rail, mm, mirror, z down, smoothing), the rest is the file. A profile that loads
   is evaluated across its range and a little beyond; every value must be finite. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "error.h"
#include "fuzz_util.h"
#include "profile.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size < 1) return 0;
  unsigned o = data[0];
  feProfileOpts opt = { .kind = o & 1 ? FE_WHEEL : FE_RAIL, .unit_mm = (o >> 1) & 1, .mirror_y = (o >> 2) & 1,
                        .z_down = (o >> 3) & 1, .smooth = (o >> 4) & 1 ? 0.004 : 0,
                        .top_at_origin = (o >> 5) & 1, .r0 = 0.46 };
  const char *path = fuzz_file("profile", data + 1, size - 1);
  if (!path) return 0;
  feProfile p;
  char err[FE_ERRLEN];
  if (fe_profileLoad(&p, path, &opt, err, sizeof err) == FE_OK) {
    double y0 = fe_profileYmin(&p), y1 = fe_profileYmax(&p);
    for (int i = -2; i <= 66; i++) {
      double dz, d2z, z = fe_profileEval(&p, y0 + (y1 - y0) * i / 64.0, &dz, &d2z);
      if (!isfinite(z) || !isfinite(dz) || !isfinite(d2z)) abort();
    }
    fe_profileFree(&p);
  }
  return 0;
}
