/* Tests of the rails at a wheelset (track_frame.c, fe_trackRails): the irregularities fade in over
   the first metres run as smoothstep5 of the distance run (q(0.25) = 0.103515625), whatever the
   start position, and the rail rates are the time derivative of the rail positions the wheelset
   sees (checked against a central difference in time). */
#include <math.h>
#include <string.h>

#include "compile.h"
#include "irregularity.h"
#include "track_frame.h"
#include "t.h"

static char err[FE_ERRLEN];

/* a wheelset alone (body 1) */
static int one_wheelset(feModel *m) {
  feBodySpec b[2] = {
    { .name = "track", .level = FE_TRACK, .parent = -1 },
    { .name = "0.0.1", .level = FE_WHEELSET, .parent = -1, .ijk = { 0, 0, 1 }, .mass = 1500,
      .inertia = { 800, 100, 800 }, .pos = { 0, 0, 0.46 }, .r0 = 0.46 } };
  feOption o;
  fe_defaultOption(&o);
  return fe_compile(m, b, 2, NULL, 0, &o, err, sizeof(err));
}

/* smooth per-rail irregularities over 0..1000 m, a sample every 0.25 m */
static int sine_irregularities(feIrregularity *irr) {
  enum { N = 4001 };
  static double s[N], v[4 * N];
  for (int i = 0; i < N; i++) {
    s[i] = 0.25 * i;
    double w = 2 * M_PI * s[i];
    v[4 * i + 0] = 2e-3 * sin(w / 40);           // y_l
    v[4 * i + 1] = 1.5e-3 * sin(w / 33 + 1);     // y_r
    v[4 * i + 2] = 3e-3 * cos(w / 57);           // z_l
    v[4 * i + 3] = -2.5e-3 * sin(w / 25 + 2);    // z_r
  }
  return fe_irrMake(irr, N, s, v, FE_IRR_COLS_RAILS, 1, err, sizeof(err));
}

static void rails_at(const feModel *m, feData *d, double dist, double rail[2][2], double rate[2][2]) {
  d->dist = dist;
  fe_trackRails(m, d, 0, rail, rate);
}

static void test_fade_in(void) {
  feModel m; feData d; feIrregularity irr;
  CHECK(one_wheelset(&m) == FE_OK);
  CHECK(sine_irregularities(&irr) == FE_OK);
  fe_makeData(&m, &d);
  d.run.irr = &irr;
  d.run.s_start = 120;
  d.run.irr_fade_in = 40;
  d.speed = 20;
  double rail[2][2], rate[2][2];
  feIrrPoint p;
  rails_at(&m, &d, 0, rail, rate);                     // at the start: no irregularity at all
  CHECK(rail[0][0] == 0 && rail[0][1] == 0 && rail[1][0] == 0 && rail[1][1] == 0);
  CHECK(rate[0][0] == 0 && rate[1][1] == 0);
  rails_at(&m, &d, 10, rail, rate);                    // a quarter of the fade-in
  fe_irrAt(&irr, 130, NULL, &p);
  NEAR(rail[0][0], 0.103515625 * p.yl, 1e-15);
  NEAR(rail[1][0], 0.103515625 * p.yr, 1e-15);
  NEAR(rail[0][1], 0.103515625 * p.zl, 1e-15);
  NEAR(rail[1][1], 0.103515625 * p.zr, 1e-15);
  rails_at(&m, &d, 40, rail, rate);                    // full amplitude from there on
  fe_irrAt(&irr, 160, NULL, &p);
  CHECK(rail[0][0] == p.yl && rail[1][1] == p.zr);
  for (int k = 0; k < 3; k++) {                        // rates: d/dt of what the wheelset sees
    double dist = (double[]){ 7, 23, 39.9 }[k], h = 1e-4, up[2][2], dn[2][2], r[2][2];
    rails_at(&m, &d, dist + d.speed * h, up, r);
    rails_at(&m, &d, dist - d.speed * h, dn, r);
    rails_at(&m, &d, dist, rail, rate);
    for (int side = 0; side < 2; side++)
      for (int c = 0; c < 2; c++) NEAR(rate[side][c], (up[side][c] - dn[side][c]) / (2 * h), 1e-6);
  }
  d.run.irr_fade_in = 0;                                 // no fade-in: the irregularities at once
  rails_at(&m, &d, 0, rail, rate);
  fe_irrAt(&irr, 120, NULL, &p);
  CHECK(rail[0][0] == p.yl && rail[1][1] == p.zr && rate[0][1] == d.speed * p.dzl);
  fe_freeData(&d);
  fe_freeModel(&m);
  fe_irrFree(&irr);
}

int main(void) {
  T_RUN(test_fade_in);
  return t_done();
}
