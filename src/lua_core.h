/* The C core of the Lua binding, require "ferro.core": gathers the functions and handle classes of
   every binding file (lua_model, lua_sim, lua_profile, lua_geometry, lua_contact, lua_track). */
#ifndef FERRO_LUA_CORE_H
#define FERRO_LUA_CORE_H

#include <lua.h>

int luaopen_ferro_core(lua_State *L);

#endif
