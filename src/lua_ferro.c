/* The Lua module "ferro": registers the embedded lua/ferro/<name>.lua files (their bytecode, or their
   sources) and the C core binding (ferro.core) in package.preload, then loads ferro.init, whose table
   is the module. */
#include <lauxlib.h>
#include <lua.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lua_core.h"
#include "lua_ferro.h"

typedef struct { const char *name; const char *src; size_t len; const unsigned char *code; size_t codelen; } feLuaSource;
extern const feLuaSource fe_lua_sources[];

/* whether the bytecode made at build time (scripts/lua_bytecode.c, with the headers of LUA_RELEASE) may
   run in this Lua: the library running it is of that same release (lua_ident names it), so its
   instruction set is the one the bytecode was made for; lua_load checks the rest (number sizes) */
static int bytecode_usable(void) {
  static int usable = -1;
  if (usable < 0) usable = strstr(lua_ident, LUA_RELEASE " ") != NULL && !getenv("FERRO_LUA_SOURCE");
  return usable;
}

#define FORMS "ferro.embedded"   // registry: module name -> "bytecode" | "source", as it was loaded

/* require "ferro.embedded" -> { ["ferro.<name>"] = "bytecode" | "source" } of the embedded files
   loaded so far (a copy) */
static int embedded_forms(lua_State *L) {
  luaL_getsubtable(L, LUA_REGISTRYINDEX, FORMS);
  lua_newtable(L);
  lua_pushnil(L);
  while (lua_next(L, -3)) {
    lua_pushvalue(L, -2);
    lua_insert(L, -2);
    lua_settable(L, -4);
  }
  return 1;
}

/* package.preload loader for an embedded file: its bytecode (no compiling at each start), else its
   source (a Lua of another release, or FERRO_LUA_SOURCE set); upvalue 1 is its index */
static int load_embedded(lua_State *L) {
  const feLuaSource *s = &fe_lua_sources[lua_tointeger(L, lua_upvalueindex(1))];
  char chunkname[96];
  snprintf(chunkname, sizeof(chunkname), "@lua/ferro/%s.lua", s->name + strlen("ferro."));
  int st = LUA_ERRSYNTAX;
  if (s->code && bytecode_usable()) {
    st = luaL_loadbufferx(L, (const char *)s->code, s->codelen, chunkname, "b");
    if (st != LUA_OK) lua_pop(L, 1);   // a header this Lua refuses: the source then
  }
  if (st != LUA_OK && luaL_loadbufferx(L, s->src, s->len, chunkname, "t") != LUA_OK) return lua_error(L);
  luaL_getsubtable(L, LUA_REGISTRYINDEX, FORMS);
  lua_pushstring(L, st == LUA_OK ? "bytecode" : "source");
  lua_setfield(L, -2, s->name);
  lua_pop(L, 1);
  lua_pushvalue(L, 1);
  lua_call(L, 1, 1);
  return 1;
}

int luaopen_ferro(lua_State *L) {
  luaL_getsubtable(L, LUA_REGISTRYINDEX, LUA_PRELOAD_TABLE);
  for (int i = 0; fe_lua_sources[i].name; i++) {
    lua_pushinteger(L, i);
    lua_pushcclosure(L, load_embedded, 1);
    lua_setfield(L, -2, fe_lua_sources[i].name);
  }
  lua_pushcfunction(L, luaopen_ferro_core);
  lua_setfield(L, -2, "ferro.core");
  lua_pushcfunction(L, embedded_forms);
  lua_setfield(L, -2, FORMS);
  lua_pop(L, 1);
  lua_getglobal(L, "require");
  lua_pushliteral(L, "ferro.init");
  lua_call(L, 1, 1);
  return 1;
}
