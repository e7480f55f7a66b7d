/* Lua binding of profiles ("ferro.Profile", see lua_profile.h). Argument checking and conversion
   only; the numerics are in profile.c. */
#include <lauxlib.h>
#include <lua.h>
#include <string.h>

#include "error.h"
#include "lua_profile.h"
#include "lua_util.h"

#define PROFILE_MT "ferro.Profile"

typedef struct { feProfile p; int valid; } ProfileHandle;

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
  char err[FE_ERRLEN];
  ProfileHandle *h = new_profile(L);
  return profile_done(L, h, fe_profileS1002(&h->p, err, sizeof(err)), err);
}

static int l_profile_uic60(lua_State *L) {
  char err[FE_ERRLEN];
  double incline = luaL_checknumber(L, 1);
  ProfileHandle *h = new_profile(L);
  return profile_done(L, h, fe_profileUic60(&h->p, incline, err, sizeof(err)), err);
}

static int l_profile_cone(lua_State *L) {
  char err[FE_ERRLEN];
  double conicity = luaL_checknumber(L, 1), r0 = luaL_checknumber(L, 2);
  double y_flange = luaL_optnumber(L, 3, -0.035), angle = luaL_optnumber(L, 4, 0);
  ProfileHandle *h = new_profile(L);
  return profile_done(L, h, fe_profileCone(&h->p, conicity, r0, y_flange, angle, err, sizeof(err)), err);
}

/* core.profile_load(path, { kind = "wheel"|"rail", unit_mm, mirror_y, z_down, r0, y_back,
   smooth, top_at_origin }) */
static int l_profile_load(lua_State *L) {
  const char *path = luaL_checkstring(L, 1);
  luaL_checktype(L, 2, LUA_TTABLE);
  feProfileOpts o;
  memset(&o, 0, sizeof(o));
  static const char *const kinds[] = { "wheel", "rail", NULL };
  o.kind = fe_luaOption(L, 2, "kind", -1, kinds, "profile.load") ? FE_RAIL : FE_WHEEL;
  o.unit_mm = fe_luaFlag(L, 2, "unit_mm");
  o.mirror_y = fe_luaFlag(L, 2, "mirror_y");
  o.z_down = fe_luaFlag(L, 2, "z_down");
  o.top_at_origin = fe_luaFlag(L, 2, "top_at_origin");
  o.r0 = fe_luaNumber(L, 2, "r0", 0, "profile.load");
  o.y_back = fe_luaNumber(L, 2, "y_back", 0, "profile.load");
  o.smooth = fe_luaNumber(L, 2, "smooth", 0, "profile.load");
  char err[FE_ERRLEN];
  ProfileHandle *h = new_profile(L);
  return profile_done(L, h, fe_profileLoad(&h->p, path, &o, err, sizeof(err)), err);
}

static ProfileHandle *check_profile(lua_State *L, int i) {
  ProfileHandle *h = luaL_checkudata(L, i, PROFILE_MT);
  if (!h->valid) luaL_error(L, "the profile was freed");
  return h;
}

static int profile_gc(lua_State *L) {
  ProfileHandle *h = luaL_checkudata(L, 1, PROFILE_MT);
  if (h->valid) fe_profileFree(&h->p);
  h->valid = 0;
  return 0;
}

static int profile_tostring(lua_State *L) {
  ProfileHandle *h = luaL_checkudata(L, 1, PROFILE_MT);
  if (!h->valid) { lua_pushliteral(L, "ferro.Profile (freed)"); return 1; }
  lua_pushfstring(L, "ferro.Profile %s (%s, %d points, y from %f to %f mm)", h->p.name,
                  h->p.kind == FE_WHEEL ? "wheel" : "rail", h->p.n, 1e3 * fe_profileYmin(&h->p),
                  1e3 * fe_profileYmax(&h->p));
  return 1;
}

/* profile:eval(y) -> z, dz/dy, d2z/dy2 */
static int profile_eval(lua_State *L) {
  ProfileHandle *h = check_profile(L, 1);
  double dz, d2z, z = fe_profileEval(&h->p, luaL_checknumber(L, 2), &dz, &d2z);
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
  lua_pushnumber(L, fe_profileYmin(&h->p)); lua_setfield(L, -2, "ymin");
  lua_pushnumber(L, fe_profileYmax(&h->p)); lua_setfield(L, -2, "ymax");
  lua_pushnumber(L, h->p.r0); lua_setfield(L, -2, "r0");
  lua_pushnumber(L, h->p.y_back); lua_setfield(L, -2, "y_back");
  lua_pushnumber(L, h->p.z_top); lua_setfield(L, -2, "z_top");
  lua_pushstring(L, h->p.name); lua_setfield(L, -2, "name");
  return 1;
}

const feProfile *fe_luaToprofile(lua_State *L, int i) {
  ProfileHandle *h = luaL_testudata(L, i, PROFILE_MT);
  return h && h->valid ? &h->p : NULL;
}

void fe_luaProfileRegister(lua_State *L) {
  static const luaL_Reg methods[] = { { "eval", profile_eval }, { "info", profile_info }, { NULL, NULL } };
  fe_luaNewclass(L, PROFILE_MT, methods, profile_gc, profile_tostring);
  static const luaL_Reg funcs[] = {
    { "profile_s1002", l_profile_s1002 }, { "profile_uic60", l_profile_uic60 },
    { "profile_cone", l_profile_cone }, { "profile_load", l_profile_load }, { NULL, NULL } };
  luaL_setfuncs(L, funcs, 0);
}
