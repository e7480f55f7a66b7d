/* Small helpers shared by the Lua bindings (lua_*.c): the metatable of a handle class, and the one
   set of field readers of spec tables. Every reader names the field and what it expected, prefixed
   by `where` (the constructor or spec being read; NULL: no prefix). */
#ifndef FERRO_LUA_UTIL_H
#define FERRO_LUA_UTIL_H

#include <lauxlib.h>
#include <lua.h>

// metatable `name` with the methods as __index, gc as __gc and __close (if not NULL), __tostring
void fe_luaNewclass(lua_State *L, const char *name, const luaL_Reg *methods, lua_CFunction gc,
                     lua_CFunction tostring);

// t[key] as a number; def when nil
double fe_luaNumber(lua_State *L, int t, const char *key, double def, const char *where);
// t[key] as an integer (a number with no fraction); def when nil
int fe_luaInteger(lua_State *L, int t, const char *key, int def, const char *where);
// t[key] as a truth value (Lua's: nil and false are false)
int fe_luaFlag(lua_State *L, int t, const char *key);
// up to n numbers of the list t[key] into out; missing entries (or a nil list) leave out as it is
void fe_luaVector(lua_State *L, int t, const char *key, double *out, int n, const char *where);
// t[key] as a string, def when nil (def NULL: required); the string lives as long as the table
const char *fe_luaString(lua_State *L, int t, const char *key, const char *def, const char *where);
// the index of the string t[key] in the NULL-terminated list (luaL_checkoption's shape); def when
// nil (def < 0: required); otherwise "field 'key' must be one of a, b, c, got 'x'"
int fe_luaOption(lua_State *L, int t, const char *key, int def, const char *const list[], const char *where);
// pushes the NULL-terminated list as a Lua sequence of strings
void fe_luaPushnames(lua_State *L, const char *const list[]);

#endif
