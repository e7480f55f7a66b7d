/* The Lua module "ferro": registers the embedded lua/ferro/<name>.lua sources and the C core binding
   (ferro.core) in package.preload, then loads ferro.init, whose table is the module. */
#include <lauxlib.h>
#include <lua.h>
#include <stdio.h>
#include <string.h>

#include "lua_core.h"
#include "lua_ferro.h"

typedef struct { const char *name; const char *src; size_t len; } feLuaSource;
extern const feLuaSource fe_lua_sources[];

/* package.preload loader for an embedded source; upvalue 1 is its index */
static int load_embedded(lua_State *L) {
  const feLuaSource *s = &fe_lua_sources[lua_tointeger(L, lua_upvalueindex(1))];
  char chunkname[96];
  snprintf(chunkname, sizeof(chunkname), "@lua/ferro/%s.lua", s->name + strlen("ferro."));
  if (luaL_loadbufferx(L, s->src, s->len, chunkname, "t") != LUA_OK) return lua_error(L);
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
  lua_pop(L, 1);
  lua_getglobal(L, "require");
  lua_pushliteral(L, "ferro.init");
  lua_call(L, 1, 1);
  return 1;
}
