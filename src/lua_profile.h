/* Lua binding of wheel and rail profiles ("ferro.Profile"): the built-in standard profiles, measured
   ones read from files, evaluation. The other bindings reach the engine profile of a handle here. */
#ifndef FERRO_LUA_PROFILE_H
#define FERRO_LUA_PROFILE_H

#include <lua.h>

#include "profile.h"

// adds core.profile_s1002, profile_uic60, profile_cone, profile_load to the table on top of the stack
void fe_luaProfileRegister(lua_State *L);

// the profile of a valid "ferro.Profile" handle at index i, NULL for any other value
const feProfile *fe_luaToprofile(lua_State *L, int i);

#endif
