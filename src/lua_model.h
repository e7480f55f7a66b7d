/* Lua binding of compiled models ("ferro.Model"): core.compile turns the plain-table spec of
   lua/ferro/vehicle.lua into an feModel; methods give the arrays, the equilibrium and equilibrate it.
   Also the registries a spec is written against: core.conn_types, core.model_fields, core.npar. */
#ifndef FERRO_LUA_MODEL_H
#define FERRO_LUA_MODEL_H

#include <lua.h>

#include "model.h"

// adds core.compile, conn_types, model_fields and npar to the table on top of the stack
void fe_lua_model_register(lua_State *L);

// the model of the "ferro.Model" handle at index i (a Lua error if it is not one or was freed)
feModel *fe_lua_checkmodel(lua_State *L, int i);

#endif
