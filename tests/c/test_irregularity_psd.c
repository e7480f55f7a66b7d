/* Tests of the irregularity spectra and the synthesis against standards.md §1: PSD values at
   Omega = 1 rad/m, closed-form band variances and the tabulated rms, realisations whose rms matches
   the band variance, seeds, independent channels, input errors. */
#include <math.h>
#include <string.h>

#include "irregularity_psd.h"
#include "model.h"
#include "t.h"

static char err[FE_ERRLEN];

static void test_psd_values(void) {
  NEAR_REL(fe_psd(FE_PSD_FRA6, FE_IRR_LEVEL, 1), 3.42976e-7, 1e-5);
  NEAR_REL(fe_psd(FE_PSD_FRA5, FE_IRR_LEVEL, 1), 2.11957e-2 * 1e-4, 1e-5);
  NEAR_REL(fe_psd(FE_PSD_FRA5, FE_IRR_CROSS, 1), 5.06506e-2 * 1e-4, 1e-5);
  NEAR_REL(fe_psd(FE_PSD_FRA6, FE_IRR_CROSS, 1), 1.15108e-2 * 1e-4, 1e-5);
  NEAR_REL(fe_psd(FE_PSD_GERMAN_LOW, FE_IRR_LEVEL, 1), 1.63126e-7, 1e-5);
  NEAR_REL(fe_psd(FE_PSD_GERMAN_HIGH, FE_IRR_LEVEL, 1), 4.36944e-7, 1e-5);
  NEAR_REL(fe_psd(FE_PSD_GERMAN_LOW, FE_IRR_ALIGN, 1), 8.57301e-8, 1e-5);
  // cross level as a height difference over 1.5 m: the angle spectrum times 1.5^2
  NEAR_REL(fe_psd(FE_PSD_GERMAN_LOW, FE_IRR_CROSS, 1) / 2.25, 2.43322e-7, 1e-5);
  NEAR_REL(fe_psd(FE_PSD_GERMAN_LOW, FE_IRR_GAUGE, 1), 1.80590e-8, 1e-5);
  CHECK(fe_psdLookup("ERRI-B176-low") == FE_PSD_GERMAN_LOW);
  CHECK(fe_psdLookup("fra-5") == FE_PSD_FRA5 && fe_psdLookup("FRA6") == FE_PSD_FRA6);
  CHECK(fe_psdLookup("FRA7") == -1);
}

/* standards.md closed forms: FRA F(w) = -1/w - atan(w/wc)/wc; German as written there */
static double fra_closed(double A, double wc, double a, double b) {
  double Fa = -1 / a - atan(a / wc) / wc, Fb = -1 / b - atan(b / wc) / wc;
  return 0.25 * A * 1e-4 * (Fb - Fa);
}

static double german_closed(double A, double a, double b) {
  double wc = 0.8246, wr = 0.0206;
  double F = A * wc * wc / (wc * wc - wr * wr);
  return F * ((atan(b / wr) - atan(a / wr)) / wr - (atan(b / wc) - atan(a / wc)) / wc);
}

static void test_band_variance(void) {
  double a = 2 * M_PI * 0.024, b = 2 * M_PI * 0.333, d1a = 2 * M_PI / 25, d1b = 2 * M_PI / 3;
  double d2a = 2 * M_PI / 70;
  NEAR_REL(fe_psdVariance(FE_PSD_FRA5, FE_IRR_ALIGN, a, b), fra_closed(0.0762, 0.8245, a, b), 1e-10);
  NEAR_REL(fe_psdVariance(FE_PSD_GERMAN_LOW, FE_IRR_LEVEL, d1a, d1b),
           german_closed(4.032e-7, d1a, d1b), 1e-10);
  NEAR(1e3 * sqrt(fe_psdVariance(FE_PSD_FRA5, FE_IRR_ALIGN, a, b)), 3.06242, 5e-6);
  NEAR(1e3 * sqrt(fe_psdVariance(FE_PSD_FRA5, FE_IRR_LEVEL, a, b)), 5.07784, 5e-6);
  NEAR(1e3 * sqrt(fe_psdVariance(FE_PSD_FRA6, FE_IRR_ALIGN, a, b)), 2.04262, 5e-6);
  NEAR(1e3 * sqrt(fe_psdVariance(FE_PSD_FRA6, FE_IRR_LEVEL, a, b)), 2.04262, 5e-6);
  NEAR(1e3 * sqrt(fe_psdVariance(FE_PSD_FRA6, FE_IRR_LEVEL, d1a, d1b)), 1.429, 5e-4);
  NEAR(1e3 * sqrt(fe_psdVariance(FE_PSD_FRA5, FE_IRR_LEVEL, d1a, d1b)), 3.553, 5e-4);
  NEAR(1e3 * sqrt(fe_psdVariance(FE_PSD_GERMAN_LOW, FE_IRR_LEVEL, d1a, d1b)), 0.984, 5e-4);
  NEAR(1e3 * sqrt(fe_psdVariance(FE_PSD_GERMAN_LOW, FE_IRR_LEVEL, d2a, d1a)), 1.651, 5e-4);
  NEAR(1e3 * sqrt(fe_psdVariance(FE_PSD_GERMAN_HIGH, FE_IRR_LEVEL, d1a, d1b)), 1.611, 5e-4);
  NEAR(1e3 * sqrt(fe_psdVariance(FE_PSD_GERMAN_HIGH, FE_IRR_LEVEL, d2a, d1a)), 2.702, 5e-4);
  NEAR(1e3 * sqrt(fe_psdVariance(FE_PSD_GERMAN_LOW, FE_IRR_LEVEL, 0, INFINITY)), 5.477, 5e-4);
  NEAR(1e3 * sqrt(fe_psdVariance(FE_PSD_GERMAN_HIGH, FE_IRR_LEVEL, 0, INFINITY)), 8.964, 5e-4);
  double wc = 0.8246, wr = 0.0206;   // infinite band: pi A wc / (2 wr (wr + wc))
  NEAR_REL(fe_psdVariance(FE_PSD_GERMAN_LOW, FE_IRR_ALIGN, 0, INFINITY),
           M_PI * 2.119e-7 * wc / (2 * wr * (wr + wc)), 1e-7);
}

static double sample_var(const feIrregularity *irr, int channel) {
  double sum = 0, sum2 = 0;
  for (int i = 0; i < irr->n; i++) {
    feIrrPoint p;
    fe_irrAt(irr, irr->s[i], NULL, &p);
    double v = channel == FE_IRR_ALIGN ? p.align : channel == FE_IRR_LEVEL ? p.level
             : channel == FE_IRR_CROSS ? p.cross : p.gauge;
    sum += v;
    sum2 += v * v;
  }
  double m = sum / irr->n;
  return sum2 / irr->n - m * m;
}

/* rms of a long realisation against the band variance (3 %), the discrete variance (its own sum) */
static void test_synth_rms(void) {
  feIrrSynth sy = { .spectrum = FE_PSD_GERMAN_LOW, .seed = 1, .lambda_min = 3, .lambda_max = 25,
                    .length = 50000 };   // 50 km: rms within 1.5 % for any seed (0.9 % worst of 20 at 100 km)
  feIrregularity irr;
  double var[4];
  CHECK(fe_irrSynth(&irr, &sy, var, err, sizeof err) == FE_OK);
  double w0 = 2 * M_PI / 25, w1 = 2 * M_PI / 3;
  for (int c = 0; c < 4; c++) {
    double band = fe_psdVariance(FE_PSD_GERMAN_LOW, c, w0, w1), sv = sample_var(&irr, c);
    printf("# German low, channel %d: rms %.4g mm, band %.4g mm, discrete %.4g mm\n", c,
           1e3 * sqrt(sv), 1e3 * sqrt(band), 1e3 * sqrt(var[c]));
    NEAR_REL(sqrt(sv), sqrt(band), 0.03);
    NEAR_REL(var[c], band, 0.01);
  }
  NEAR_REL(1e3 * sqrt(sample_var(&irr, FE_IRR_LEVEL)), 0.984, 0.03);
  fe_irrFree(&irr);
  feIrrSynth fr = { .spectrum = FE_PSD_FRA5, .seed = 7, .lambda_min = 1 / 0.333,
                    .lambda_max = 1 / 0.024, .length = 50000, .ds = 0.1 };
  CHECK(fe_irrSynth(&irr, &fr, var, err, sizeof err) == FE_OK);
  printf("# FRA5 0.024-0.333 cyc/m: rms lateral %.4g mm, vertical %.4g mm\n",
         1e3 * sqrt(sample_var(&irr, FE_IRR_ALIGN)), 1e3 * sqrt(sample_var(&irr, FE_IRR_LEVEL)));
  NEAR_REL(1e3 * sqrt(sample_var(&irr, FE_IRR_ALIGN)), 3.06242, 0.03);
  NEAR_REL(1e3 * sqrt(sample_var(&irr, FE_IRR_LEVEL)), 5.07784, 0.03);
  fe_irrFree(&irr);
}

static double correlation(const feIrregularity *irr, int c1, int c2) {
  double s11 = 0, s22 = 0, s12 = 0;
  for (int i = 0; i < irr->n; i++) {
    double v[4], *r = irr->rail + 4 * i;
    v[FE_IRR_ALIGN] = 0.5 * (r[0] + r[1]);
    v[FE_IRR_LEVEL] = 0.5 * (r[2] + r[3]);
    s11 += v[c1] * v[c1];
    s22 += v[c2] * v[c2];
    s12 += v[c1] * v[c2];
  }
  return s12 / sqrt(s11 * s22);
}

/* same seed, same realisation; another seed, another; FRA6 lateral and vertical not the same */
static void test_synth_seed(void) {
  feIrrSynth sy = { .spectrum = FE_PSD_FRA6, .seed = 42, .length = 2000 };
  feIrregularity a, b, c;
  CHECK(fe_irrSynth(&a, &sy, NULL, err, sizeof err) == FE_OK);
  CHECK(fe_irrSynth(&b, &sy, NULL, err, sizeof err) == FE_OK);
  sy.seed = 43;
  CHECK(fe_irrSynth(&c, &sy, NULL, err, sizeof err) == FE_OK);
  CHECK(a.n == b.n && !memcmp(a.rail, b.rail, (size_t)a.n * 4 * sizeof *a.rail));
  CHECK(a.n == c.n && memcmp(a.rail, c.rail, (size_t)a.n * 4 * sizeof *a.rail));
  CHECK(fabs(correlation(&a, FE_IRR_ALIGN, FE_IRR_LEVEL)) < 0.2);
  CHECK(a.ds == 0.25 && a.s[0] == 0 && a.s[a.n - 1] == 2000);
  fe_irrFree(&a); fe_irrFree(&b); fe_irrFree(&c);
}

/* the fade envelope: smoothstep5 values of standards.md §1.5 */
static void test_fade(void) {
  NEAR(fe_smoothstep5(0.25), 0.103515625, 1e-15);
  NEAR(fe_smoothstep5(0.5), 0.5, 1e-15);
  NEAR(fe_smoothstep5(0.75), 0.896484375, 1e-15);
  feIrrSynth sy = { .spectrum = FE_PSD_GERMAN_HIGH, .seed = 3, .length = 500 };
  feIrregularity a, b;
  CHECK(fe_irrSynth(&a, &sy, NULL, err, sizeof err) == FE_OK);
  sy.fade = 40;
  CHECK(fe_irrSynth(&b, &sy, NULL, err, sizeof err) == FE_OK);
  feIrrPoint pa, pb;
  fe_irrAt(&a, 10, NULL, &pa);
  fe_irrAt(&b, 10, NULL, &pb);
  NEAR(pb.level, 0.103515625 * pa.level, 1e-15);
  fe_irrAt(&b, 480, NULL, &pb);
  fe_irrAt(&a, 480, NULL, &pa);
  NEAR(pb.align, 0.5 * pa.align, 1e-15);
  fe_irrAt(&b, 0, NULL, &pb);
  CHECK(pb.yl == 0 && pb.zr == 0);
  fe_irrFree(&a); fe_irrFree(&b);
}

static void test_synth_errors(void) {
  feIrregularity irr;
  feIrrSynth sy = { .spectrum = FE_PSD_FRA5, .length = 100, .ds = 2 };
  CHECK(fe_irrSynth(&irr, &sy, NULL, err, sizeof err) == FE_ERROR && strstr(err, "ds"));
  sy.ds = 0; sy.length = 0;
  CHECK(fe_irrSynth(&irr, &sy, NULL, err, sizeof err) == FE_ERROR && strstr(err, "length"));
  sy.length = 100; sy.lambda_min = 30; sy.lambda_max = 20;
  CHECK(fe_irrSynth(&irr, &sy, NULL, err, sizeof err) == FE_ERROR && strstr(err, "band"));
  sy.lambda_min = 0; sy.lambda_max = 0; sy.spectrum = 99;
  CHECK(fe_irrSynth(&irr, &sy, NULL, err, sizeof err) == FE_ERROR && strstr(err, "spectrum"));
}

int main(void) {
  T_RUN(test_psd_values);
  T_RUN(test_band_variance);
  T_RUN(test_synth_rms);
  T_RUN(test_synth_seed);
  T_RUN(test_fade);
  T_RUN(test_synth_errors);
  return t_done();
}
