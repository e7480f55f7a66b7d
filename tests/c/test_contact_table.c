/* Tests of contact_table.c: semi-axes turned back into the Hertz problem they come from (Johnson's
   closed form against the exact Hertz path), the zones of a two-point table and their indentations,
   the range, and column names. */
#include <stdio.h>
#include <string.h>

#include "contact_hertz.h"
#include "contact_table.h"
#include "error.h"
#include "t.h"

static const char *HEAD = "y z phi r_L r_R delta_L delta_R yc_L yc_R kw_L kr_L kw_R kr_R";

/* the ellipse of curvatures (A, B) at load N written as semi-axes: the table gives back E* A, E* B */
static void test_semi_axes_give_their_hertz_problem(void) {
  const double Es = 1.15e11, N = 8e4;
  const double AB[][2] = { { 1.087, 1.67 }, { 3.0, 0.4 }, { 0.05, 40.0 }, { 2.0, 2.0 }, { 1.0, 1e-2 } };
  for (size_t i = 0; i < sizeof(AB) / sizeof(AB[0]); i++) {
    feHertz h;
    CHECK(fe_hertzForce(AB[i][0], AB[i][1], Es, N, &h) == FE_HERTZ_OK);
    char text[1024], err[256];
    snprintf(text, sizeof(text), "%s a_L b_L N_L a_R b_R N_R\n"
             "-0.01 0 0 0.46 0.46 0.03 0.03 0.75 -0.75 0 0 0 0 %.17g %.17g %.17g %.17g %.17g %.17g\n"
             "0.01 0 0 0.46 0.46 0.03 0.03 0.75 -0.75 0 0 0 0 %.17g %.17g %.17g %.17g %.17g %.17g\n",
             HEAD, h.a, h.b, N, h.a, h.b, N, h.a, h.b, N, h.a, h.b, N);
    feContactTable t;
    CHECK(fe_contactTableParse(text, "t", &t, err, sizeof(err)) == FE_OK);
    feTableZone z[FE_CT_MAXZONE];
    CHECK(fe_contactTableZones(&t, FE_RIGHT, 0, -1e-4, 0, z) == 1);
    NEAR_REL(z[0].EA / Es, AB[i][0], 1e-9);
    NEAR_REL(z[0].EB / Es, AB[i][1], 1e-9);
    fe_contactTableFree(&t);
  }
}

/* a flange zone whose gap closes linearly: indentation (z_t - z) + yc (phi_t - phi) - gap per zone */
static void test_two_zones(void) {
  char text[4096], err[256];
  int n = snprintf(text, sizeof(text), "%s r_L2 delta_L2 yc_L2 kw_L2 kr_L2 gap_L2\n", HEAD);
  for (int i = -10; i <= 10; i++) {
    double y = 1e-3 * i;
    n += snprintf(text + n, sizeof(text) - (size_t)n, "%g 0 0 0.46 0.46 0.03 0.03 0.75 -0.75 0 3.3 0 3.3 0.48 1.0 0.72 -20 30 %.17g\n",
                  y, 1.5 * (0.005 - y));
  }
  feContactTable t;
  CHECK(fe_contactTableParse(text, "t", &t, err, sizeof(err)) == FE_OK);
  CHECK(t.nzone[0] == 2 && t.nzone[1] == 1);
  feTableZone z[FE_CT_MAXZONE];
  CHECK(fe_contactTableZones(&t, FE_LEFT, 0.004, -2e-4, 0, z) == 2);
  NEAR(z[0].zone.pen, 2e-4, 1e-15);
  NEAR(z[1].zone.pen, 2e-4 - 1.5e-3, 1e-15);      // still open by 1.3 mm
  CHECK(fe_contactTableZones(&t, FE_LEFT, 0.0055, -2e-4, 0, z) == 2);
  NEAR(z[1].zone.pen, 2e-4 + 0.75e-3, 1e-15);
  NEAR(z[1].zone.delta, 1.0, 1e-15);
  CHECK(fe_contactTableZones(&t, FE_LEFT, 0, 0, 1e-4, z) == 2);   // rolled: the left wheel lifts by yc phi
  NEAR(z[0].zone.pen, -0.75e-4, 1e-9);
  CHECK(fe_contactTableCovers(&t, 0.01) && !fe_contactTableCovers(&t, 0.0101) && !fe_contactTableCovers(&t, -0.0101));
  fe_contactTableFree(&t);
  // zone 3 without zone 2, a further zone without its gap
  snprintf(text, sizeof(text), "%s r_L3 delta_L3 yc_L3 kw_L3 kr_L3 gap_L3\n", HEAD);
  CHECK(fe_contactTableParse(text, "t", &t, err, sizeof(err)) == FE_ERROR && strstr(err, "zone 3 of the left wheel given without zone 2"));
  snprintf(text, sizeof(text), "%s r_R2 delta_R2 yc_R2 kw_R2 kr_R2\n", HEAD);
  CHECK(fe_contactTableParse(text, "t", &t, err, sizeof(err)) == FE_ERROR && strstr(err, "no column 'gap_R2'"));
}

static void test_column_names(void) {
  char buf[32];
  CHECK(!strcmp(fe_contactTableColumnName(FE_CT_PHI, buf, sizeof(buf)), "phi"));
  CHECK(!strcmp(fe_contactTableColumnName(FE_CT_COL(0, FE_RIGHT, FE_CQ_KR), buf, sizeof(buf)), "kr_R"));
  CHECK(!strcmp(fe_contactTableColumnName(FE_CT_COL(3, FE_LEFT, FE_CQ_C23), buf, sizeof(buf)), "c23_L4"));
}

int main(void) {
  T_RUN(test_semi_axes_give_their_hertz_problem);
  T_RUN(test_two_zones);
  T_RUN(test_column_names);
  return t_done();
}
