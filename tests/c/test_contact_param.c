/* Tests of contact_param.c: the registries of contact models, creep laws and FASTSIM variants (named
   once, in enum order), the cone's defaults, and fe_contactCheck naming the field at fault with what
   it expected and what it got. */
#include <string.h>

#include "contact_param.h"
#include "t.h"

static void test_registries(void) {
  CHECK(!strcmp(fe_contact_model_names[FE_CONTACT_CONE], "cone"));
  CHECK(!strcmp(fe_contact_model_names[FE_CONTACT_MULTIHERTZ], "multi-hertz"));
  CHECK(!strcmp(fe_contact_model_names[FE_CONTACT_TABLE], "table"));
  CHECK(!strcmp(fe_contact_model_names[FE_CONTACT_SEMIHERTZ], "semi-hertz"));
  CHECK(!strcmp(fe_contact_model_names[FE_CONTACT_MHSTRIPS], "multi-hertz-strips"));
  CHECK(fe_contact_model_names[5] == NULL);
  const char *laws[] = { "linear", "she", "polach", "fastsim" };
  for (int i = 0; i < FE_CREEP_NLAW; i++) CHECK(fe_creep_law_names[i] && !strcmp(fe_creep_law_names[i], laws[i]));
  CHECK(FE_CREEP_NLAW == 4 && fe_creep_law_names[FE_CREEP_NLAW] == NULL);
  CHECK(FE_CREEP_POLACH == 2 && FE_CREEP_FASTSIM == 3);
  CHECK(!strcmp(fe_fastsim_flex_names[FE_FASTSIM_BLEND], "blend") && fe_fastsim_flex_names[FE_FASTSIM_NFLEX] == NULL);
  CHECK(strstr(fe_creepLawDoc(FE_CREEP_SHE), "Shen") != NULL);
  feCone cone;
  fe_coneDefaults(&cone);
  CHECK(cone.k_vertical == 1e9 && cone.b0 == 0.75 && cone.N_ref == 0);
}

/* a valid multi-Hertzian set-up of one wheelset (the geometry pointer is only tested for NULL) */
static feContact valid(const feWheelRail **geo) {
  feContact c;
  fe_contactDefaults(&c);
  c.nwheelset = 1;
  c.geo = geo;
  return c;
}

static void test_check(void) {
  static const feWheelRail *geo[1] = { (const feWheelRail *)&geo };
  static const feWheelRail *none[1] = { NULL };
  char err[FE_ERRLEN];
  feContact c = valid(geo);
  CHECK(fe_contactCheck(&c, err, sizeof(err)) == FE_OK);
  c.nu = 0.5;
  CHECK(fe_contactCheck(&c, err, sizeof(err)) == FE_ERROR && strstr(err, "field 'nu'") && strstr(err, "got 0.5"));
  c = valid(geo);
  c.E = NAN;
  CHECK(fe_contactCheck(&c, err, sizeof(err)) == FE_ERROR && strstr(err, "field 'E'"));
  c = valid(geo);
  c.law = FE_CREEP_NLAW;
  CHECK(fe_contactCheck(&c, err, sizeof(err)) == FE_ERROR && strstr(err, "field 'creep'") &&
        strstr(err, "linear, she, polach, fastsim"));
  c = valid(geo);
  c.max_substeps = 0;
  CHECK(fe_contactCheck(&c, err, sizeof(err)) == FE_ERROR && strstr(err, "field 'max_substeps'"));
  c = valid(geo);
  c.fastsim_n = FE_FASTSIM_NMAX + 1;
  CHECK(fe_contactCheck(&c, err, sizeof(err)) == FE_ERROR && strstr(err, "field 'fastsim_grid'"));
  c = valid(geo);                    // plasticity: the semi-Hertzian models' only, never silently ignored
  c.sigma_max = 400e6;
  c.kind = FE_CONTACT_SEMIHERTZ;
  CHECK(fe_contactCheck(&c, err, sizeof(err)) == FE_OK);
  c.kind = FE_CONTACT_MHSTRIPS;
  CHECK(fe_contactCheck(&c, err, sizeof(err)) == FE_OK);
  c.kind = FE_CONTACT_MULTIHERTZ;
  CHECK(fe_contactCheck(&c, err, sizeof(err)) == FE_ERROR && strstr(err, "field 'sigma_max'") &&
        strstr(err, "\"multi-hertz\""));
  c = valid(none);
  CHECK(fe_contactCheck(&c, err, sizeof(err)) == FE_ERROR && strstr(err, "wheelset 1 has no contact geometry"));
  feCone cone;
  fe_coneDefaults(&cone);
  c.kind = FE_CONTACT_CONE;
  c.cone = &cone;
  CHECK(fe_contactCheck(&c, err, sizeof(err)) == FE_ERROR && strstr(err, "field 'N_ref'"));
  cone.N_ref = 8e4, cone.a_ref = 6e-3, cone.b_ref = 4e-3;
  CHECK(fe_contactCheck(&c, err, sizeof(err)) == FE_OK);
  c.rail.on = 1;
  CHECK(fe_contactCheck(&c, err, sizeof(err)) == FE_ERROR && strstr(err, "field 'rail_support.m[1]'"));
}

int main(void) {
  T_RUN(test_registries);
  T_RUN(test_check);
  return t_done();
}
