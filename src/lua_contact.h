/* Lua binding of wheel-rail contact set-ups ("ferro.Contact") handed to simulations, the quasi-static
   solve, the Hertz and Kalker helpers, and the registries of contact models, creep laws and FASTSIM
   variants with the contact defaults (core.contact_models, creep_laws, fastsim_flexes,
   contact_defaults): Lua reads these names, it never repeats them. */
#ifndef FERRO_LUA_CONTACT_H
#define FERRO_LUA_CONTACT_H

#include <lua.h>

#include "contact.h"

// adds core.contact_setup, hertz, kalker and the registries to the table on top of the stack
void fe_luaContactRegister(lua_State *L);

// the set-up of the "ferro.Contact" handle at index i (a Lua error otherwise)
const feContact *fe_luaCheckcontact(lua_State *L, int i);

#endif
