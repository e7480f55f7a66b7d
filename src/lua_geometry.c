/* Lua binding of contact geometries ("ferro.ContactGeometry", see lua_geometry.h). Argument checking
   and conversion only; the numerics are in contact_geometry.c and conicity.c. */
#include <lauxlib.h>
#include <lua.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "conicity.h"
#include "error.h"
#include "lua_geometry.h"
#include "lua_profile.h"
#include "lua_util.h"

#define GEO_MT "ferro.ContactGeometry"

typedef struct { feWheelRail g; feDeltaR dr; int valid, has_dr; } GeoHandle;

static const feProfile *field_profile(lua_State *L, int t, const char *key, int required) {
  lua_getfield(L, t, key);
  if (lua_isnil(L, -1) && !required) { lua_pop(L, 1); return NULL; }
  const feProfile *p = fe_luaToprofile(L, -1);
  if (!p) luaL_error(L, "contact geometry: field '%s' must be a profile", key);
  lua_pop(L, 1);   // kept alive by the user value table below
  return p;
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
  s.gauge = fe_luaNumber(L, 1, "gauge", 1.435, "contact geometry");
  s.flange_back = fe_luaNumber(L, 1, "flange_back", 1.360, "contact geometry");
  s.r0[0] = fe_luaNumber(L, 1, "r0", 0, "contact geometry");
  s.r0[1] = fe_luaNumber(L, 1, "r0_right", s.r0[0], "contact geometry");
  s.dy_max = fe_luaNumber(L, 1, "dy_max", 0, "contact geometry");
  s.ddy = fe_luaNumber(L, 1, "ddy", 0, "contact geometry");
  s.r_band = fe_luaNumber(L, 1, "r_band", 0, "contact geometry");
  if (!(s.dy_max >= 0 && s.dy_max < 1))      // 0: the default
    return luaL_error(L, "contact geometry: field 'dy_max' = %f m must be > 0 and below 1 m (the lateral reach of the tables)", s.dy_max);
  if (!(s.ddy >= 0 && s.ddy <= (s.dy_max > 0 ? s.dy_max : 0.012)))
    return luaL_error(L, "contact geometry: field 'ddy' = %f m must be > 0 and at most dy_max", s.ddy);
  if (!(s.r_band >= 0)) return luaL_error(L, "contact geometry: field 'r_band' = %f m must be > 0", s.r_band);
  s.no_roll = fe_luaFlag(L, 1, "no_roll");
  s.rigid_only = fe_luaFlag(L, 1, "rigid_only");
  if (!(s.gauge > 1 && s.gauge < 2)) return luaL_error(L, "contact geometry: field 'gauge' = %f m is not a track gauge", s.gauge);
  GeoHandle *h = lua_newuserdatauv(L, sizeof(GeoHandle), 1);
  memset(h, 0, sizeof(*h));
  luaL_setmetatable(L, GEO_MT);
  lua_pushvalue(L, 1);
  lua_setiuservalue(L, -2, 1);     // keeps the profiles alive
  char err[FE_ERRLEN];
  if (fe_wheelrailBuild(&h->g, &s, err, sizeof(err)) != 0) return luaL_error(L, "contact geometry: %s", err);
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
    fe_wheelrailFree(&h->g);
    if (h->has_dr) fe_deltarFree(&h->dr);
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
  if (fe_wheelrailRigidSolve(&h->g, luaL_checknumber(L, 2), &r) != 0)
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
  for (int side = 0; side < 2; side++) {   // lateral position of the main contact from the wheelset centre
    double sg = side ? -1 : 1;
    lua_pushnumber(L, r.nzone[side] ? sg * (h->g.y_tape[side] + r.zone[side][0].s_wheel) : (double)NAN);
    lua_setfield(L, -2, side ? "yc_right" : "yc_left");
  }
  return 1;
}

/* geo:delta_r(y) -> tabulated rolling radius difference [m] */
static int geo_delta_r(lua_State *L) {
  GeoHandle *h = check_geo(L, 1);
  lua_pushnumber(L, fe_wheelrailDeltaR(&h->g, luaL_checknumber(L, 2)));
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
      const feRigid *r = fe_wheelrailRigidNode(&h->g, i);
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
  char err[FE_ERRLEN];
  if (!h->has_dr) {
    if (fe_deltarFromWheelrail(&h->dr, &h->g, err, sizeof(err)) != 0) return luaL_error(L, "conicity: %s", err);
    h->has_dr = 1;
  }
  if (fe_conicityEn15302(&h->dr, amp, &tg) != 0) {
    const feDeltaR *d = &h->dr;
    fe_fail(FE_ERROR, err, sizeof(err), "conicity: the limit cycle at amplitude %.3f mm does not fit the Δr "
            "table (y from %.3f to %.3f mm: its cycles reach amplitudes up to %.3f mm); build the geometry "
            "with a larger dy_max", 1e3 * amp, 1e3 * d->y[0], 1e3 * d->y[d->n - 1], 1e3 * fe_conicityReach(d));
    return luaL_error(L, "%s", err);
  }
  lua_pushnumber(L, tg);
  return 1;
}

/* geo:gaps(side, dy, dphi, dz, u0, du, n) -> gaps across lateral strips [m] */
static int geo_gaps(lua_State *L) {
  GeoHandle *h = check_geo(L, 1);
  int side = luaL_checkinteger(L, 2) ? 1 : 0;
  lua_Integer ni = luaL_checkinteger(L, 8);   // range-checked before the conversion to int
  luaL_argcheck(L, ni > 0 && ni <= 100000, 8, "strip count");
  int n = (int)ni;
  double *gap = lua_newuserdatauv(L, sizeof(double) * (size_t)n, 0);
  fe_wheelrailGaps(&h->g, side, luaL_checknumber(L, 3), luaL_checknumber(L, 4), luaL_checknumber(L, 5),
                    luaL_checknumber(L, 6), luaL_checknumber(L, 7), n, gap);
  lua_createtable(L, n, 0);
  for (int i = 0; i < n; i++) { lua_pushnumber(L, gap[i]); lua_rawseti(L, -2, i + 1); }
  return 1;
}

const feWheelRail *fe_luaTogeometry(lua_State *L, int i) {
  GeoHandle *h = luaL_testudata(L, i, GEO_MT);
  return h && h->valid ? &h->g : NULL;
}

void fe_luaGeometryRegister(lua_State *L) {
  static const luaL_Reg methods[] = {
    { "rigid", geo_rigid }, { "delta_r", geo_delta_r }, { "table", geo_table },
    { "conicity", geo_conicity }, { "gaps", geo_gaps }, { NULL, NULL } };
  fe_luaNewclass(L, GEO_MT, methods, geo_gc, geo_tostring);
  lua_pushcfunction(L, l_contact_geometry);
  lua_setfield(L, -2, "contact_geometry");
}
