/* Helpers shared by the Lua bindings (see lua_util.h): handle classes and the field readers. */
#include <math.h>
#include <string.h>

#include "lua_util.h"

void fe_luaNewclass(lua_State *L, const char *name, const luaL_Reg *methods, lua_CFunction gc,
                     lua_CFunction tostring) {
  luaL_newmetatable(L, name);
  lua_newtable(L);
  luaL_setfuncs(L, methods, 0);
  lua_setfield(L, -2, "__index");
  if (gc) {
    lua_pushcfunction(L, gc); lua_setfield(L, -2, "__gc");
    lua_pushcfunction(L, gc); lua_setfield(L, -2, "__close");
  }
  lua_pushcfunction(L, tostring); lua_setfield(L, -2, "__tostring");
  lua_pop(L, 1);
}

/* raises "<where>: field '<key>' must be <what>" (the message of every reader) */
static int bad_field(lua_State *L, const char *where, const char *key, const char *what) {
  return luaL_error(L, "%s%sfield '%s' must be %s", where ? where : "", where ? ": " : "", key, what);
}

double fe_luaNumber(lua_State *L, int t, const char *key, double def, const char *where) {
  double v = def;
  if (lua_getfield(L, t, key) != LUA_TNIL) {
    if (!lua_isnumber(L, -1))
      bad_field(L, where, key, lua_pushfstring(L, "a number, got %s", luaL_typename(L, -1)));
    v = lua_tonumber(L, -1);
  }
  lua_pop(L, 1);
  return v;
}

int fe_luaInteger(lua_State *L, int t, const char *key, int def, const char *where) {
  double v = fe_luaNumber(L, t, key, def, where);
  if (v != floor(v) || fabs(v) > 2e9) bad_field(L, where, key, lua_pushfstring(L, "an integer, got %f", v));
  return (int)v;
}

int fe_luaFlag(lua_State *L, int t, const char *key) {
  lua_getfield(L, t, key);
  int v = lua_toboolean(L, -1);
  lua_pop(L, 1);
  return v;
}

void fe_luaVector(lua_State *L, int t, const char *key, double *out, int n, const char *where) {
  int ty = lua_getfield(L, t, key);
  if (ty == LUA_TTABLE) {
    for (int i = 0; i < n; i++) {
      if (lua_geti(L, -1, i + 1) != LUA_TNIL) {
        if (!lua_isnumber(L, -1))
          bad_field(L, where, lua_pushfstring(L, "%s[%d]", key, i + 1), "a number");
        out[i] = lua_tonumber(L, -1);
      }
      lua_pop(L, 1);
    }
  } else if (ty != LUA_TNIL) {
    bad_field(L, where, key, "a table of numbers");
  }
  lua_pop(L, 1);
}

const char *fe_luaString(lua_State *L, int t, const char *key, const char *def, const char *where) {
  if (lua_getfield(L, t, key) == LUA_TNIL && def) {
    lua_pop(L, 1);
    return def;
  }
  const char *s = lua_type(L, -1) == LUA_TSTRING ? lua_tostring(L, -1) : NULL;
  if (!s) bad_field(L, where, key, lua_pushfstring(L, "a string, got %s", luaL_typename(L, -1)));
  lua_pop(L, 1);     // the table keeps the string alive
  return s;
}

int fe_luaOption(lua_State *L, int t, const char *key, int def, const char *const list[], const char *where) {
  const char *s = fe_luaString(L, t, key, def >= 0 ? list[def] : NULL, where);
  for (int i = 0; list[i]; i++)
    if (!strcmp(s, list[i])) return i;
  luaL_Buffer b;
  luaL_buffinit(L, &b);
  luaL_addstring(&b, "one of ");
  for (int i = 0; list[i]; i++) {
    if (i) luaL_addstring(&b, ", ");
    luaL_addstring(&b, list[i]);
  }
  lua_pushfstring(L, ", got '%s'", s);
  luaL_addvalue(&b);
  luaL_pushresult(&b);
  return bad_field(L, where, key, lua_tostring(L, -1));
}

void fe_luaPushnames(lua_State *L, const char *const list[]) {
  lua_newtable(L);
  for (int i = 0; list[i]; i++) {
    lua_pushstring(L, list[i]);
    lua_rawseti(L, -2, i + 1);
  }
}
