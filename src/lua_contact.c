/* Lua binding of profiles ("ferro.Profile"), contact geometries ("ferro.ContactGeometry") and
   wheel-rail contact set-ups ("ferro.Contact") handed to simulations. Argument checking and
   conversion only; the numerics are in profile.c, contact_geometry.c, conicity.c, contact*.c. */
#include <lauxlib.h>
#include <lua.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "conicity.h"
#include "contact.h"
#include "contact_solve.h"
#include "lua_ferro.h"
#include "lua_util.h"
#include "profile.h"

#define PROFILE_MT "ferro.Profile"
#define GEO_MT "ferro.ContactGeometry"
#define CONTACT_MT "ferro.Contact"

typedef struct { feProfile p; int valid; } ProfileHandle;
typedef struct { feWheelRail g; feDeltaR dr; int valid, has_dr; } GeoHandle;
typedef struct {
  feContact c;
  int valid;
  const feWheelRail **geo;  // carved after the struct
  feCone *cone;
} ContactHandle;

void fe_lua_contact_register(lua_State *L);

static double opt_number(lua_State *L, int t, const char *key, double def) {
  lua_getfield(L, t, key);
  double v = def;
  if (!lua_isnil(L, -1)) {
    if (!lua_isnumber(L, -1)) luaL_error(L, "field '%s' must be a number", key);
    v = lua_tonumber(L, -1);
  }
  lua_pop(L, 1);
  return v;
}

/* ---------------------------------------------------------------- profiles */

static ProfileHandle *new_profile(lua_State *L) {
  ProfileHandle *h = lua_newuserdatauv(L, sizeof(ProfileHandle), 0);
  memset(h, 0, sizeof(*h));
  luaL_setmetatable(L, PROFILE_MT);
  return h;
}

static int profile_done(lua_State *L, ProfileHandle *h, int rc, const char *err) {
  if (rc != 0) return luaL_error(L, "%s", err);
  h->valid = 1;
  return 1;
}

static int l_profile_s1002(lua_State *L) {
  char err[256];
  ProfileHandle *h = new_profile(L);
  return profile_done(L, h, fe_profile_s1002(&h->p, err, sizeof(err)), err);
}

static int l_profile_uic60(lua_State *L) {
  char err[256];
  double incline = luaL_checknumber(L, 1);
  ProfileHandle *h = new_profile(L);
  return profile_done(L, h, fe_profile_uic60(&h->p, incline, err, sizeof(err)), err);
}

static int l_profile_cone(lua_State *L) {
  char err[256];
  double conicity = luaL_checknumber(L, 1), r0 = luaL_checknumber(L, 2);
  double y_flange = luaL_optnumber(L, 3, -0.035), angle = luaL_optnumber(L, 4, 0);
  ProfileHandle *h = new_profile(L);
  return profile_done(L, h, fe_profile_cone(&h->p, conicity, r0, y_flange, angle, err, sizeof(err)), err);
}

/* core.profile_load(path, { kind = "wheel"|"rail", unit_mm, mirror_y, z_down, r0, y_back,
   smooth, top_at_origin }) */
static int l_profile_load(lua_State *L) {
  const char *path = luaL_checkstring(L, 1);
  luaL_checktype(L, 2, LUA_TTABLE);
  feProfileOpts o;
  memset(&o, 0, sizeof(o));
  lua_getfield(L, 2, "kind");
  const char *kind = lua_tostring(L, -1);
  if (!kind || (strcmp(kind, "wheel") && strcmp(kind, "rail")))
    return luaL_error(L, "profile.load: field 'kind' must be \"wheel\" or \"rail\"");
  o.kind = strcmp(kind, "wheel") ? FE_RAIL : FE_WHEEL;
  lua_pop(L, 1);
  lua_getfield(L, 2, "unit_mm"); o.unit_mm = lua_toboolean(L, -1); lua_pop(L, 1);
  lua_getfield(L, 2, "mirror_y"); o.mirror_y = lua_toboolean(L, -1); lua_pop(L, 1);
  lua_getfield(L, 2, "z_down"); o.z_down = lua_toboolean(L, -1); lua_pop(L, 1);
  lua_getfield(L, 2, "top_at_origin"); o.top_at_origin = lua_toboolean(L, -1); lua_pop(L, 1);
  o.r0 = opt_number(L, 2, "r0", 0);
  o.y_back = opt_number(L, 2, "y_back", 0);
  o.smooth = opt_number(L, 2, "smooth", 0);
  char err[512];
  ProfileHandle *h = new_profile(L);
  return profile_done(L, h, fe_profile_load(&h->p, path, &o, err, sizeof(err)), err);
}

static ProfileHandle *check_profile(lua_State *L, int i) {
  ProfileHandle *h = luaL_checkudata(L, i, PROFILE_MT);
  if (!h->valid) luaL_error(L, "the profile was freed");
  return h;
}

static int profile_gc(lua_State *L) {
  ProfileHandle *h = luaL_checkudata(L, 1, PROFILE_MT);
  if (h->valid) fe_profile_free(&h->p);
  h->valid = 0;
  return 0;
}

static int profile_tostring(lua_State *L) {
  ProfileHandle *h = luaL_checkudata(L, 1, PROFILE_MT);
  if (!h->valid) { lua_pushliteral(L, "ferro.Profile (freed)"); return 1; }
  lua_pushfstring(L, "ferro.Profile %s (%s, %d points, y from %f to %f mm)", h->p.name,
                  h->p.kind == FE_WHEEL ? "wheel" : "rail", h->p.n, 1e3 * fe_profile_ymin(&h->p),
                  1e3 * fe_profile_ymax(&h->p));
  return 1;
}

/* profile:eval(y) -> z, dz/dy, d2z/dy2 */
static int profile_eval(lua_State *L) {
  ProfileHandle *h = check_profile(L, 1);
  double dz, d2z, z = fe_profile_eval(&h->p, luaL_checknumber(L, 2), &dz, &d2z);
  lua_pushnumber(L, z);
  lua_pushnumber(L, dz);
  lua_pushnumber(L, d2z);
  return 3;
}

/* profile:info() -> { kind, n, ymin, ymax, r0, name, y_back, z_top } */
static int profile_info(lua_State *L) {
  ProfileHandle *h = check_profile(L, 1);
  lua_createtable(L, 0, 8);
  lua_pushstring(L, h->p.kind == FE_WHEEL ? "wheel" : "rail"); lua_setfield(L, -2, "kind");
  lua_pushinteger(L, h->p.n); lua_setfield(L, -2, "n");
  lua_pushnumber(L, fe_profile_ymin(&h->p)); lua_setfield(L, -2, "ymin");
  lua_pushnumber(L, fe_profile_ymax(&h->p)); lua_setfield(L, -2, "ymax");
  lua_pushnumber(L, h->p.r0); lua_setfield(L, -2, "r0");
  lua_pushnumber(L, h->p.y_back); lua_setfield(L, -2, "y_back");
  lua_pushnumber(L, h->p.z_top); lua_setfield(L, -2, "z_top");
  lua_pushstring(L, h->p.name); lua_setfield(L, -2, "name");
  return 1;
}

/* ---------------------------------------------------------------- contact geometry */

static const feProfile *field_profile(lua_State *L, int t, const char *key, int required) {
  lua_getfield(L, t, key);
  if (lua_isnil(L, -1) && !required) { lua_pop(L, 1); return NULL; }
  ProfileHandle *h = luaL_testudata(L, -1, PROFILE_MT);
  if (!h || !h->valid) luaL_error(L, "contact geometry: field '%s' must be a profile", key);
  lua_pop(L, 1);   // kept alive by the user value table below
  return &h->p;
}

/* core.contact_geometry{ wheel, rail, wheel_right, rail_right, gauge, flange_back, r0, r0_right,
   dy_max, ddy, no_roll, rigid_only, r_band } */
static int l_contact_geometry(lua_State *L) {
  luaL_checktype(L, 1, LUA_TTABLE);
  feWheelRailSpec s;
  memset(&s, 0, sizeof(s));
  s.wheel[0] = field_profile(L, 1, "wheel", 1);
  s.rail[0] = field_profile(L, 1, "rail", 1);
  s.wheel[1] = field_profile(L, 1, "wheel_right", 0);
  s.rail[1] = field_profile(L, 1, "rail_right", 0);
  if (!s.wheel[1]) s.wheel[1] = s.wheel[0];
  if (!s.rail[1]) s.rail[1] = s.rail[0];
  if (s.wheel[0]->kind != FE_WHEEL || s.wheel[1]->kind != FE_WHEEL)
    return luaL_error(L, "contact geometry: field 'wheel' must be a wheel profile");
  if (s.rail[0]->kind != FE_RAIL || s.rail[1]->kind != FE_RAIL)
    return luaL_error(L, "contact geometry: field 'rail' must be a rail profile");
  s.gauge = opt_number(L, 1, "gauge", 1.435);
  s.flange_back = opt_number(L, 1, "flange_back", 1.360);
  s.r0[0] = opt_number(L, 1, "r0", 0);
  s.r0[1] = opt_number(L, 1, "r0_right", s.r0[0]);
  s.dy_max = opt_number(L, 1, "dy_max", 0);
  s.ddy = opt_number(L, 1, "ddy", 0);
  s.r_band = opt_number(L, 1, "r_band", 0);
  if (!(s.dy_max >= 0 && s.dy_max < 1))      // 0: the default
    return luaL_error(L, "contact geometry: field 'dy_max' = %f m must be > 0 and below 1 m (the lateral reach of the tables)", s.dy_max);
  if (!(s.ddy >= 0 && s.ddy <= (s.dy_max > 0 ? s.dy_max : 0.012)))
    return luaL_error(L, "contact geometry: field 'ddy' = %f m must be > 0 and at most dy_max", s.ddy);
  if (!(s.r_band >= 0)) return luaL_error(L, "contact geometry: field 'r_band' = %f m must be > 0", s.r_band);
  lua_getfield(L, 1, "no_roll"); s.no_roll = lua_toboolean(L, -1); lua_pop(L, 1);
  lua_getfield(L, 1, "rigid_only"); s.rigid_only = lua_toboolean(L, -1); lua_pop(L, 1);
  if (!(s.gauge > 1 && s.gauge < 2)) return luaL_error(L, "contact geometry: field 'gauge' = %f m is not a track gauge", s.gauge);
  GeoHandle *h = lua_newuserdatauv(L, sizeof(GeoHandle), 1);
  memset(h, 0, sizeof(*h));
  luaL_setmetatable(L, GEO_MT);
  lua_pushvalue(L, 1);
  lua_setiuservalue(L, -2, 1);     // keeps the profiles alive
  char err[512];
  if (fe_wheelrail_build(&h->g, &s, err, sizeof(err)) != 0) return luaL_error(L, "contact geometry: %s", err);
  h->valid = 1;
  return 1;
}

static GeoHandle *check_geo(lua_State *L, int i) {
  GeoHandle *h = luaL_checkudata(L, i, GEO_MT);
  if (!h->valid) luaL_error(L, "the contact geometry was freed");
  return h;
}

static int geo_gc(lua_State *L) {
  GeoHandle *h = luaL_checkudata(L, 1, GEO_MT);
  if (h->valid) {
    fe_wheelrail_free(&h->g);
    if (h->has_dr) fe_deltar_free(&h->dr);
  }
  h->valid = 0;
  return 0;
}

static int geo_tostring(lua_State *L) {
  GeoHandle *h = luaL_checkudata(L, 1, GEO_MT);
  if (!h->valid) { lua_pushliteral(L, "ferro.ContactGeometry (freed)"); return 1; }
  lua_pushfstring(L, "ferro.ContactGeometry (%s on %s, gauge %f m, y within +-%f mm)",
                  h->g.spec.wheel[0]->name, h->g.spec.rail[0]->name, h->g.spec.gauge,
                  1e3 * h->g.spec.dy_max);
  return 1;
}

static void push_zone(lua_State *L, const feZone *z) {
  lua_createtable(L, 0, 8);
  lua_pushnumber(L, z->pen); lua_setfield(L, -2, "pen");
  lua_pushnumber(L, z->gap); lua_setfield(L, -2, "gap");
  lua_pushnumber(L, z->u_rail); lua_setfield(L, -2, "u_rail");
  lua_pushnumber(L, z->s_wheel); lua_setfield(L, -2, "s_wheel");
  lua_pushnumber(L, z->delta); lua_setfield(L, -2, "delta");
  lua_pushnumber(L, z->r); lua_setfield(L, -2, "r");
  lua_pushnumber(L, z->k_wheel); lua_setfield(L, -2, "k_wheel");
  lua_pushnumber(L, z->k_rail); lua_setfield(L, -2, "k_rail");
}

/* geo:rigid(y) -> { y, z, phi, dr, ddelta, left = { zones }, right = { zones } } (solved directly) */
static int geo_rigid(lua_State *L) {
  GeoHandle *h = check_geo(L, 1);
  feRigid r;
  if (fe_wheelrail_rigid_solve(&h->g, luaL_checknumber(L, 2), &r) != 0)
    return luaL_error(L, "rigid contact: no solution at y = %f m", luaL_checknumber(L, 2));
  lua_createtable(L, 0, 7);
  lua_pushnumber(L, r.y); lua_setfield(L, -2, "y");
  lua_pushnumber(L, r.z); lua_setfield(L, -2, "z");
  lua_pushnumber(L, r.phi); lua_setfield(L, -2, "phi");
  lua_pushnumber(L, r.dr); lua_setfield(L, -2, "dr");
  lua_pushnumber(L, r.ddelta); lua_setfield(L, -2, "ddelta");
  for (int side = 0; side < 2; side++) {
    lua_createtable(L, r.nzone[side], 0);
    for (int i = 0; i < r.nzone[side]; i++) { push_zone(L, &r.zone[side][i]); lua_rawseti(L, -2, i + 1); }
    lua_setfield(L, -2, side ? "right" : "left");
  }
  return 1;
}

/* geo:delta_r(y) -> tabulated rolling radius difference [m] */
static int geo_delta_r(lua_State *L) {
  GeoHandle *h = check_geo(L, 1);
  lua_pushnumber(L, fe_wheelrail_delta_r(&h->g, luaL_checknumber(L, 2)));
  return 1;
}

/* geo:table() -> { y = {}, dr = {}, z = {}, phi = {}, r_left, r_right, delta_left, delta_right,
   u_left, u_right, zones_left, zones_right } over the table nodes (SI) */
static int geo_table(lua_State *L) {
  GeoHandle *h = check_geo(L, 1);
  const char *names[] = { "y", "z", "phi", "dr", "ddelta", "r_left", "r_right", "delta_left",
                          "delta_right", "u_left", "u_right", "s_left", "s_right", "zones_left",
                          "zones_right" };
  int nn = (int)(sizeof(names) / sizeof(names[0]));
  lua_createtable(L, 0, nn);
  for (int k = 0; k < nn; k++) {
    lua_createtable(L, h->g.ndy, 0);
    for (int i = 0; i < h->g.ndy; i++) {
      const feRigid *r = fe_wheelrail_rigid_node(&h->g, i);
      static const feZone none = { NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN };
      const feZone *zl = r->nzone[0] ? &r->zone[0][0] : &none, *zr = r->nzone[1] ? &r->zone[1][0] : &none;
      double v[] = { r->y, r->z, r->phi, r->dr, r->ddelta, zl->r, zr->r, zl->delta, zr->delta,
                     zl->u_rail, zr->u_rail, zl->s_wheel, zr->s_wheel, r->nzone[0], r->nzone[1] };
      lua_pushnumber(L, v[k]);
      lua_rawseti(L, -2, i + 1);
    }
    lua_setfield(L, -2, names[k]);
  }
  return 1;
}

/* geo:conicity(amplitude) -> EN 15302 equivalent conicity from the tabulated Δr */
static int geo_conicity(lua_State *L) {
  GeoHandle *h = check_geo(L, 1);
  double amp = luaL_checknumber(L, 2), tg;
  char err[512];
  if (!h->has_dr) {
    if (fe_deltar_from_wheelrail(&h->dr, &h->g, err, sizeof(err)) != 0) return luaL_error(L, "conicity: %s", err);
    h->has_dr = 1;
  }
  if (fe_conicity_en15302(&h->dr, amp, &tg) != 0) {
    const feDeltaR *d = &h->dr;
    snprintf(err, sizeof(err), "conicity: the limit cycle at amplitude %.3f mm does not fit the Δr table "
             "(y from %.3f to %.3f mm: its cycles reach amplitudes up to %.3f mm); build the geometry with a "
             "larger dy_max", 1e3 * amp, 1e3 * d->y[0], 1e3 * d->y[d->n - 1], 1e3 * fe_conicity_reach(d));
    return luaL_error(L, "%s", err);
  }
  lua_pushnumber(L, tg);
  return 1;
}

/* geo:gaps(side, dy, dphi, dz, u0, du, n) -> gaps across lateral strips [m] */
static int geo_gaps(lua_State *L) {
  GeoHandle *h = check_geo(L, 1);
  int side = luaL_checkinteger(L, 2) ? 1 : 0;
  int n = (int)luaL_checkinteger(L, 8);
  luaL_argcheck(L, n > 0 && n <= 100000, 8, "strip count");
  double *gap = lua_newuserdatauv(L, sizeof(double) * (size_t)n, 0);
  fe_wheelrail_gaps(&h->g, side, luaL_checknumber(L, 3), luaL_checknumber(L, 4), luaL_checknumber(L, 5),
                    luaL_checknumber(L, 6), luaL_checknumber(L, 7), n, gap);
  lua_createtable(L, n, 0);
  for (int i = 0; i < n; i++) { lua_pushnumber(L, gap[i]); lua_rawseti(L, -2, i + 1); }
  return 1;
}

/* ---------------------------------------------------------------- contact set-ups */

static int parse_law(lua_State *L, const char *name) {
  static const char *const laws[] = { "linear", "she", "polach", "fastsim", NULL };
  for (int i = 0; laws[i]; i++) if (!strcmp(name, laws[i])) return i;
  return luaL_error(L, "contact: creep law '%s' unknown (expected linear, she, polach or fastsim)", name);
}

/* core.contact_setup{ model = "multi-hertz"|"cone", creep = "polach", mu, E, nu, k_serial,
   c_normal, vmin, jerk_tol, max_substeps, wheelsets = { geometry handle | cone table, ... } } */
static int l_contact_setup(lua_State *L) {
  luaL_checktype(L, 1, LUA_TTABLE);
  lua_getfield(L, 1, "wheelsets");
  luaL_checktype(L, -1, LUA_TTABLE);
  int n = (int)luaL_len(L, -1);
  lua_pop(L, 1);
  lua_getfield(L, 1, "rail_changes");
  int nch = lua_istable(L, -1) ? (int)luaL_len(L, -1) : 0;
  lua_pop(L, 1);
  size_t bytes = sizeof(ContactHandle) + (size_t)(n + 1) * (sizeof(void *) + sizeof(feCone)) +
                 (size_t)nch * (2 * sizeof(double) + (size_t)n * sizeof(void *));
  ContactHandle *h = lua_newuserdatauv(L, bytes, 1);
  memset(h, 0, bytes);
  luaL_setmetatable(L, CONTACT_MT);
  lua_pushvalue(L, 1);
  lua_setiuservalue(L, -2, 1);       // keeps the geometries alive
  h->geo = (const feWheelRail **)(void *)(h + 1);
  h->cone = (feCone *)(void *)(h->geo + n + 1);
  double *change_s = (double *)(void *)(h->cone + n + 1);
  const feWheelRail **change_geo = (const feWheelRail **)(void *)(change_s + 2 * nch);
  feContact *c = &h->c;
  fe_contactDefaults(c);
  lua_getfield(L, 1, "model");
  const char *model = luaL_optstring(L, -1, "multi-hertz");
  if (!strcmp(model, "multi-hertz")) c->kind = FE_CONTACT_MULTIHERTZ;
  else if (!strcmp(model, "cone")) c->kind = FE_CONTACT_CONE;
  else return luaL_error(L, "contact: model '%s' unknown (expected multi-hertz or cone)", model);
  lua_pop(L, 1);
  lua_getfield(L, 1, "creep");
  c->law = parse_law(L, luaL_optstring(L, -1, "polach"));
  lua_pop(L, 1);
  c->mu = opt_number(L, 1, "mu", c->mu);
  c->E = opt_number(L, 1, "E", c->E);
  c->nu = opt_number(L, 1, "nu", c->nu);
  c->k_serial = opt_number(L, 1, "k_serial", c->k_serial);
  c->c_normal = opt_number(L, 1, "c_normal", c->c_normal);
  c->vmin = opt_number(L, 1, "vmin", c->vmin);
  c->jerk_tol = opt_number(L, 1, "jerk_tol", c->jerk_tol);
  c->max_substeps = (int)opt_number(L, 1, "max_substeps", c->max_substeps);
  c->fastsim_n = (int)opt_number(L, 1, "fastsim_grid", 0);
  c->implicit_speed = opt_number(L, 1, "implicit_speed", c->implicit_speed);
  if (!(c->implicit_speed >= 0) || !isfinite(c->implicit_speed))
    return luaL_error(L, "contact: implicit_speed must be a speed >= 0 [m/s], got %f", c->implicit_speed);
  lua_getfield(L, 1, "implicit");
  c->explicit_only = lua_isboolean(L, -1) && !lua_toboolean(L, -1);
  lua_pop(L, 1);
  lua_getfield(L, 1, "fastsim_flex");       // nil: the default of fe_contactDefaults
  if (!lua_isnil(L, -1)) {
    const char *flex = lua_tostring(L, -1);
    if (!flex) return luaL_error(L, "contact: fastsim_flex must be a string (three, one or blend)");
    if (!strcmp(flex, "three")) c->fastsim_flex = FE_FASTSIM_FLEX3;
    else if (!strcmp(flex, "one")) c->fastsim_flex = FE_FASTSIM_FLEX1;
    else if (!strcmp(flex, "blend")) c->fastsim_flex = FE_FASTSIM_BLEND;
    else return luaL_error(L, "contact: fastsim_flex '%s' unknown (expected three, one or blend)", flex);
  }
  lua_pop(L, 1);
  if (c->fastsim_n < 0 || c->fastsim_n > FE_FASTSIM_NMAX)
    return luaL_error(L, "contact: fastsim_grid must be 1..%d", FE_FASTSIM_NMAX);
  if (!(c->mu >= 0) || !(c->E > 0) || !(c->nu >= 0 && c->nu < 0.5) || !(c->k_serial > 0) ||
      !(c->vmin > 0) || !(c->jerk_tol > 0) || c->max_substeps < 1 || c->max_substeps > 4096)
    return luaL_error(L, "contact: a parameter is out of range (mu >= 0, E > 0, 0 <= nu < 0.5, "
                      "k_serial > 0, vmin > 0, jerk_tol > 0, 1 <= max_substeps <= 4096)");
  lua_getfield(L, 1, "wheelsets");
  for (int w = 0; w < n; w++) {
    lua_geti(L, -1, w + 1);
    GeoHandle *g = luaL_testudata(L, -1, GEO_MT);
    if (g && g->valid) h->geo[w] = &g->g;
    else if (lua_istable(L, -1)) {
      int t = lua_gettop(L);
      feCone *cn = &h->cone[w];
      cn->conicity = opt_number(L, t, "conicity", 0.05);
      cn->b0 = opt_number(L, t, "b0", 0.75);
      cn->k_vertical = opt_number(L, t, "k_vertical", 1e9);
      cn->flange_gap = opt_number(L, t, "flange_gap", 0.008);
      cn->k_flange = opt_number(L, t, "k_flange", 40e6);
      cn->N_ref = opt_number(L, t, "N_ref", 0);
      cn->a_ref = opt_number(L, t, "a_ref", 0);
      cn->b_ref = opt_number(L, t, "b_ref", 0);
      if (!(cn->N_ref > 0 && cn->a_ref > 0 && cn->b_ref > 0))
        return luaL_error(L, "contact: cone of wheelset %d needs N_ref, a_ref, b_ref > 0", w + 1);
    } else if (c->kind == FE_CONTACT_MULTIHERTZ) {
      return luaL_error(L, "contact: wheelset %d has no contact geometry", w + 1);
    }
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
  c->nwheelset = n;
  c->geo = h->geo;
  c->cone = h->cone;
  for (int i = 0; i < nch; i++) {   // rail_changes[i] = { s0, s1, wheelsets = { geometry ... } }
    lua_getfield(L, 1, "rail_changes");
    lua_geti(L, -1, i + 1);
    int t = lua_gettop(L);
    change_s[i] = opt_number(L, t, "s0", 0);
    change_s[nch + i] = opt_number(L, t, "s1", 0);
    if (!(change_s[nch + i] > change_s[i])) return luaL_error(L, "contact: rail change %d must end after it starts", i + 1);
    lua_getfield(L, t, "wheelsets");
    for (int w = 0; w < n; w++) {
      lua_geti(L, -1, w + 1);
      GeoHandle *g = luaL_testudata(L, -1, GEO_MT);
      if (!g || !g->valid) return luaL_error(L, "contact: rail change %d has no geometry for wheelset %d", i + 1, w + 1);
      change_geo[i * n + w] = &g->g;
      lua_pop(L, 1);
    }
    lua_pop(L, 3);
  }
  lua_getfield(L, 1, "rail_support");        // { m = {3}, k = {3}, c = {3}, h = }
  if (lua_istable(L, -1)) {
    int t = lua_gettop(L);
    feRailSupport *r = &c->rail;
    const char *keys[3] = { "m", "k", "c" };
    double *dst[3] = { r->m, r->k, r->c };
    for (int q = 0; q < 3; q++) {
      lua_getfield(L, t, keys[q]);
      for (int j = 0; j < 3; j++) {
        lua_geti(L, -1, j + 1);
        dst[q][j] = lua_tonumber(L, -1);
        lua_pop(L, 1);
      }
      lua_pop(L, 1);
    }
    r->h = opt_number(L, t, "h", 0.15);
    for (int j = 0; j < 3; j++)
      if (!(r->m[j] > 0) || !(r->k[j] > 0) || !(r->c[j] >= 0))
        return luaL_error(L, "contact: rail_support needs masses and stiffnesses > 0, damping >= 0");
    r->on = 1;
  }
  lua_pop(L, 1);
  c->nchange = nch;
  c->change_s0 = change_s;
  c->change_s1 = change_s + nch;
  c->change_geo = change_geo;
  fe_contactPrepare(c);
  h->valid = 1;
  return 1;
}

static int contact_tostring(lua_State *L) {
  ContactHandle *h = luaL_checkudata(L, 1, CONTACT_MT);
  lua_pushfstring(L, "ferro.Contact (%s, %d wheelsets)",
                  h->c.kind == FE_CONTACT_CONE ? "cone" : "multi-hertz", h->c.nwheelset);
  return 1;
}

const feContact *fe_lua_checkcontact(lua_State *L, int i);
const feContact *fe_lua_checkcontact(lua_State *L, int i) {
  ContactHandle *h = luaL_checkudata(L, i, CONTACT_MT);
  if (!h->valid) luaL_error(L, "the contact set-up is not valid");
  return &h->c;
}

static void push_patch(lua_State *L, const fePatch *p) {
  lua_createtable(L, 0, 16);
  double v[] = { p->N, p->a, p->b, p->p0, p->delta, p->u_rail, p->s_wheel, p->r, p->xi, p->eta,
                 p->spin, p->Fx, p->Fy, p->Mz, M_PI * p->a * p->b };
  const char *k[] = { "N", "a", "b", "p0", "delta", "u_rail", "s_wheel", "r", "xi", "eta", "spin",
                      "Fx", "Fy", "Mz", "area" };
  for (int i = 0; i < (int)(sizeof(v) / sizeof(v[0])); i++) { lua_pushnumber(L, v[i]); lua_setfield(L, -2, k[i]); }
}

static void push_wheel(lua_State *L, const feWheelResult *r) {
  lua_createtable(L, r->npatch, FE_WOUT + 1);
  for (int i = 0; i < r->npatch; i++) { push_patch(L, &r->patch[i]); lua_rawseti(L, -2, i + 1); }
  for (int k = 0; k < FE_WOUT; k++) { lua_pushnumber(L, r->out[k]); lua_setfield(L, -2, fe_wheel_out_names[k]); }
  lua_createtable(L, 6, 0);
  for (int k = 0; k < 6; k++) { lua_pushnumber(L, r->force[k]); lua_rawseti(L, -2, k + 1); }
  lua_setfield(L, -2, "force");
}

/* contact:solve(w, { y, yaw, load, speed, r0, roll, omega, wheel = "left"|"right" })
   -> { z, phi, omega, iterations, left = {...}, right = {...} } */
static int contact_solve(lua_State *L) {
  const feContact *c = fe_lua_checkcontact(L, 1);
  int w = (int)luaL_checkinteger(L, 2) - 1;
  luaL_argcheck(L, w >= 0 && w < c->nwheelset, 2, "wheelset index");
  luaL_checktype(L, 3, LUA_TTABLE);
  feSolveSpec s = { opt_number(L, 3, "y", 0), opt_number(L, 3, "yaw", 0), opt_number(L, 3, "load", 0),
                    opt_number(L, 3, "speed", 0), opt_number(L, 3, "r0", 0.46), 0, 0, 0, 0, FE_LEFT };
  lua_getfield(L, 3, "roll");
  if (!lua_isnil(L, -1)) { s.fix_roll = 1; s.roll = luaL_checknumber(L, -1); }
  lua_getfield(L, 3, "omega");
  if (!lua_isnil(L, -1)) { s.fix_omega = 1; s.omega = luaL_checknumber(L, -1); }
  lua_getfield(L, 3, "wheel");               // the wheel balanced when the roll is prescribed
  if (!lua_isnil(L, -1)) {
    static const char *const wheels[] = { "left", "right", NULL };
    const char *name = lua_tostring(L, -1);
    int k = -1;
    for (int i = 0; name && wheels[i]; i++) if (!strcmp(name, wheels[i])) k = i;
    if (k < 0) return luaL_error(L, "solve: field 'wheel' must be \"left\" or \"right\"");
    s.wheel = k ? FE_RIGHT : FE_LEFT;
  }
  lua_pop(L, 3);
  feSolveResult *r = lua_newuserdatauv(L, sizeof(feSolveResult), 0);
  char err[256];
  if (fe_contactSolve(c, w, &s, r, err, sizeof(err)) != 0) return luaL_error(L, "%s", err);
  lua_createtable(L, 0, 6);
  lua_pushnumber(L, r->z); lua_setfield(L, -2, "z");
  lua_pushnumber(L, r->phi); lua_setfield(L, -2, "phi");
  lua_pushnumber(L, r->omega); lua_setfield(L, -2, "omega");
  lua_pushinteger(L, r->iterations); lua_setfield(L, -2, "iterations");
  push_wheel(L, &r->wheel[0]); lua_setfield(L, -2, "left");
  push_wheel(L, &r->wheel[1]); lua_setfield(L, -2, "right");
  return 1;
}


/* core.hertz(A, B, E, nu, N) -> a, b, p0, approach: the exact Hertz solution for two steel-like
   bodies of the same E and nu */
static int l_hertz(lua_State *L) {
  double A = luaL_checknumber(L, 1), B = luaL_checknumber(L, 2), E = luaL_checknumber(L, 3);
  double nu = luaL_checknumber(L, 4), N = luaL_checknumber(L, 5);
  feHertz h;
  int rc = fe_hertz_force(A, B, fe_hertz_estar(E, nu, E, nu), N, &h);
  if (rc < 0) return luaL_error(L, "hertz: %s", fe_hertz_strerror(rc));
  lua_pushnumber(L, h.a);
  lua_pushnumber(L, h.b);
  lua_pushnumber(L, h.p0);
  lua_pushnumber(L, h.delta);
  return 4;
}

/* core.kalker(a_over_b, nu) -> C11, C22, C23, C33 (Kalker's linear-theory coefficients) */
static int l_kalker(lua_State *L) {
  feKalkerCoef k;
  if (fe_kalker_coef(luaL_checknumber(L, 1), luaL_checknumber(L, 2), &k) != FE_CREEP_OK)
    return luaL_error(L, "kalker: a/b must be > 0 and 0 <= nu <= 0.5");
  lua_pushnumber(L, k.C11);
  lua_pushnumber(L, k.C22);
  lua_pushnumber(L, k.C23);
  lua_pushnumber(L, k.C33);
  return 4;
}

/* adds the functions to the core table on top of the stack */
void fe_lua_contact_register(lua_State *L) {
  static const luaL_Reg profile_methods[] = { { "eval", profile_eval }, { "info", profile_info }, { NULL, NULL } };
  static const luaL_Reg geo_methods[] = {
    { "rigid", geo_rigid }, { "delta_r", geo_delta_r }, { "table", geo_table },
    { "conicity", geo_conicity }, { "gaps", geo_gaps }, { NULL, NULL } };
  static const luaL_Reg contact_methods[] = { { "solve", contact_solve }, { NULL, NULL } };
  fe_lua_newclass(L, PROFILE_MT, profile_methods, profile_gc, profile_tostring);
  fe_lua_newclass(L, GEO_MT, geo_methods, geo_gc, geo_tostring);
  fe_lua_newclass(L, CONTACT_MT, contact_methods, NULL, contact_tostring);
  static const luaL_Reg funcs[] = {
    { "profile_s1002", l_profile_s1002 }, { "profile_uic60", l_profile_uic60 },
    { "profile_cone", l_profile_cone }, { "profile_load", l_profile_load },
    { "contact_geometry", l_contact_geometry }, { "contact_setup", l_contact_setup },
    { "hertz", l_hertz }, { "kalker", l_kalker }, { NULL, NULL } };
  luaL_setfuncs(L, funcs, 0);
}
