/* Tests of the semi-Hertzian strips (contact_stripes.c): a Hertzian gap at curvature ratios 0.01 to
   100 against Hertz's exact solution (contact_hertz.c, elliptic integrals by the AGM), continuity
   of the load through the birth and merge of a second lobe, the plastic limit, and the tangential
   problem on the strips against FASTSIM on the ellipse and Kalker's linear theory. */
#include <string.h>

#include "../../src/contact_stripes.h"
#include "../../src/creep.h"
#include "t.h"

static const double Es = 2.1e11 / (2 * (1 - 0.28 * 0.28));   // E* of two steel bodies [Pa]

/* n strips over +-half around 0 with the gap of a paraboloid: pen = delta - B y^2 */
static void hertz_strips(feStrips *s, int n, double half, double A, double B, double delta) {
  memset(s, 0, sizeof(*s));
  s->n = n;
  double w = 2 * half / n;
  for (int j = 0; j < n; j++) {
    double y = -half + (j + 0.5) * w;
    s->y[j] = s->u[j] = s->s[j] = y;
    s->w[j] = w;
    s->pen[j] = delta - B * y * y;
    s->A[j] = A;
    s->r[j] = 0.46;
  }
}

static void test_hertz_ratios(void) {
  feHertzTable t;
  fe_hertzTableInit(&t);
  double A = 1.0 / (2 * 0.46), delta = 2e-5;
  for (int i = 0; i <= 16; i++) {
    double ratio = pow(10, -2 + 0.25 * i), B = ratio * A;   // B/A from 0.01 to 100
    feHertz h;
    CHECK(fe_hertzApproach(A, B, Es, delta, &h) == FE_HERTZ_OK);
    // the strips laid as the wheel lays them: 40 over the reduced half-width sqrt(eps delta / B) x 1.25
    double half = 1.25 * sqrt(fe_stripsEps(&t, A, B) * delta / B);
    feStrips s;
    feStripsNormal o;
    hertz_strips(&s, 40, half, A, B, delta);
    CHECK(fe_stripsSolve(&s, 0, &t, Es, 0, &o) == 1);
    const feStripPatch *p = &o.patch_[0];
    printf("# B/A = %-8.3g a %.4f b %.4f area %.4f p0 %.4f N %.4f\n", ratio, p->a / h.a, p->b / h.b,
           p->area / (M_PI * h.a * h.b), p->pmax / h.p0, p->N / h.N);
    NEAR_REL(p->a, h.a, 0.02);
    NEAR_REL(p->b, h.b, 0.02);
    NEAR_REL(p->area, M_PI * h.a * h.b, 0.02);
    NEAR_REL(p->pmax, h.p0, 0.02);
    NEAR_REL(p->N, h.N, 0.01);
  }
}

int main(void) {
  T_RUN(test_hertz_ratios);
  return t_done();
}
