/* The contact set-up's parameters (see contact_param.h): the names of the contact models, the cone's
   defaults and fe_contactCheck, which rejects a value out of range with the field's name, what it
   must be and what it was. */
#include <math.h>
#include <stdio.h>

#include "contact_param.h"
#include "error.h"

const char *const fe_contact_model_names[] = {
  [FE_CONTACT_CONE] = "cone",
  [FE_CONTACT_MULTIHERTZ] = "multi-hertz",
  [FE_CONTACT_SEMIHERTZ] = "semi-hertz",
  [FE_CONTACT_TABLE] = "table",
  [FE_CONTACT_MHSTRIPS] = "multi-hertz-strips",
  NULL
};

void fe_coneDefaults(feCone *cone) {
  *cone = (feCone){ 0 };
  cone->conicity = 0.05;
  cone->b0 = 0.75;            // half the distance between the nominal contact points of 1435 mm track
  cone->k_vertical = 1e9;
  cone->flange_gap = 0.008;
  cone->k_flange = 40e6;
}

/* "field 'f' must be what, got v" unless ok */
static int need(int ok, double v, char *err, size_t errlen, const char *field, const char *what) {
  if (ok) return FE_OK;
  return fe_fail(FE_ERROR, err, errlen, "field '%s' must be %s, got %g", field, what, v);
}

static int is_positive(double v) { return v > 0 && isfinite(v); }
static int is_nonneg(double v) { return v >= 0 && isfinite(v); }

/* "one of a, b, c" from a NULL-terminated list */
static const char *one_of(const char *const *names, char *buf, size_t len) {
  size_t at = (size_t)snprintf(buf, len, "one of");
  for (int i = 0; names[i] && at < len; i++)
    at += (size_t)snprintf(buf + at, len - at, "%s %s", i ? "," : "", names[i]);
  return buf;
}

static int check_names(const feContact *c, char *err, size_t errlen) {
  char list[96];
  if (c->kind < 0 || c->kind > FE_CONTACT_MHSTRIPS)
    return need(0, c->kind, err, errlen, "model", one_of(fe_contact_model_names, list, sizeof(list)));
  if (c->law < 0 || c->law >= FE_CREEP_NLAW)
    return need(0, c->law, err, errlen, "creep", one_of(fe_creep_law_names, list, sizeof(list)));
  if (c->fastsim_flex < 0 || c->fastsim_flex >= FE_FASTSIM_NFLEX)
    return need(0, c->fastsim_flex, err, errlen, "fastsim_flex", one_of(fe_fastsim_flex_names, list, sizeof(list)));
  return FE_OK;
}

static int check_scalars(const feContact *c, char *err, size_t errlen) {
  char what[64];
  snprintf(what, sizeof(what), "0 (the default) or 1..%d", FE_FASTSIM_NMAX);
  if (need(is_nonneg(c->mu), c->mu, err, errlen, "mu", "a finite number >= 0") ||
      need(is_positive(c->E), c->E, err, errlen, "E", "a finite modulus > 0 [Pa]") ||
      need(c->nu >= 0 && c->nu < 0.5, c->nu, err, errlen, "nu", ">= 0 and < 0.5") ||
      need(is_positive(c->k_serial), c->k_serial, err, errlen, "k_serial", "a finite stiffness > 0 [N/m]") ||
      need(is_nonneg(c->c_normal), c->c_normal, err, errlen, "c_normal", "a finite damping >= 0 [N s/m]") ||
      need(is_positive(c->vmin), c->vmin, err, errlen, "vmin", "a finite speed > 0 [m/s]") ||
      need(is_positive(c->jerk_tol), c->jerk_tol, err, errlen, "jerk_tol", "a finite force > 0 [N]") ||
      need(is_nonneg(c->implicit_speed), c->implicit_speed, err, errlen, "implicit_speed",
           "a finite speed >= 0 [m/s]") ||
      need(is_nonneg(c->sigma_max), c->sigma_max, err, errlen, "sigma_max",
           "a finite pressure >= 0 [Pa] (0: elastic)") ||
      need(c->max_substeps >= 1 && c->max_substeps <= 4096, c->max_substeps, err, errlen, "max_substeps",
           "an integer from 1 to 4096") ||
      need(c->fastsim_n >= 0 && c->fastsim_n <= FE_FASTSIM_NMAX, c->fastsim_n, err, errlen, "fastsim_grid", what) ||
      need(is_positive(c->creep_factor[0]), c->creep_factor[0], err, errlen, "f11", "a finite factor > 0") ||
      need(is_positive(c->creep_factor[1]), c->creep_factor[1], err, errlen, "f22", "a finite factor > 0") ||
      need(is_positive(c->creep_factor[2]), c->creep_factor[2], err, errlen, "f23", "a finite factor > 0") ||
      need(is_nonneg(c->G_creep), c->G_creep, err, errlen, "G", "a finite shear modulus > 0 [Pa] (0: from E and nu)"))
    return FE_ERROR;
  return FE_OK;
}

static int check_cone(const feCone *cn, int w, char *err, size_t errlen) {
  const char *keys[] = { "N_ref", "a_ref", "b_ref" };
  double v[] = { cn->N_ref, cn->a_ref, cn->b_ref };
  for (int k = 0; k < 3; k++)
    if (!is_positive(v[k]))
      return fe_fail(FE_ERROR, err, errlen, "field '%s' of the cone of wheelset %d must be > 0, got %g",
                     keys[k], w + 1, v[k]);
  return FE_OK;
}

static int check_rail(const feRailSupport *r, char *err, size_t errlen) {
  const char *keys[3] = { "m", "k", "c" };
  const double *v[3] = { r->m, r->k, r->c };
  for (int q = 0; q < 3; q++)
    for (int j = 0; j < 3; j++)
      if (q < 2 ? !is_positive(v[q][j]) : !is_nonneg(v[q][j]))
        return fe_fail(FE_ERROR, err, errlen, "field 'rail_support.%s[%d]' must be %s, got %g", keys[q], j + 1,
                       q < 2 ? "> 0" : ">= 0", v[q][j]);
  return FE_OK;
}

int fe_contactCheck(const feContact *c, char *err, size_t errlen) {
  if (check_names(c, err, errlen) || check_scalars(c, err, errlen)) return FE_ERROR;
  if (c->sigma_max > 0 && c->kind != FE_CONTACT_SEMIHERTZ && c->kind != FE_CONTACT_MHSTRIPS)
    return fe_fail(FE_ERROR, err, errlen, "field 'sigma_max' (plasticity) is applied by contact = \"semi-hertz\" and "
                   "\"multi-hertz-strips\" only, not by \"%s\": remove it or use one of those models",
                   fe_contact_model_names[c->kind]);
  for (int w = 0; w < c->nwheelset; w++) {
    if ((c->kind == FE_CONTACT_MULTIHERTZ || c->kind == FE_CONTACT_SEMIHERTZ || c->kind == FE_CONTACT_MHSTRIPS) &&
        !c->geo[w])
      return fe_fail(FE_ERROR, err, errlen, "wheelset %d has no contact geometry", w + 1);
    if (c->kind == FE_CONTACT_TABLE) {
      if (!c->table || !c->table[w]) return fe_fail(FE_ERROR, err, errlen, "wheelset %d has no contact table", w + 1);
      continue;
    }
    if (!c->geo[w] && check_cone(&c->cone[w], w, err, errlen)) return FE_ERROR;
  }
  if (c->rail.on && check_rail(&c->rail, err, errlen)) return FE_ERROR;
  for (int i = 0; i < c->nchange; i++) {
    if (!(c->change_s1[i] > c->change_s0[i]))
      return fe_fail(FE_ERROR, err, errlen, "rail change %d must end after it starts (s0 = %g, s1 = %g m)", i + 1,
                     c->change_s0[i], c->change_s1[i]);
    for (int w = 0; w < c->nwheelset; w++)
      if (!c->change_geo[i * c->nwheelset + w])
        return fe_fail(FE_ERROR, err, errlen, "rail change %d has no geometry for wheelset %d", i + 1, w + 1);
  }
  return FE_OK;
}
