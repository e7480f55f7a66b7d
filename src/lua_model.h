/* Lua binding of compiled models ("ferro.Model"): core.compile turns the plain-table spec of
   lua/ferro/vehicle.lua into an feModel; methods give the arrays, the equilibrium and equilibrate it.
   Also the registries a spec is written against: core.conn_types, core.model_fields, core.npar. */
#ifndef FERRO_LUA_MODEL_H
#define FERRO_LUA_MODEL_H

#include <lua.h>

#include "model.h"

// adds core.compile, conn_types, model_fields and npar to the table on top of the stack
void fe_luaModelRegister(lua_State *L);

// the model of the "ferro.Model" handle at index i (a Lua error if it is not one or was freed)
feModel *fe_luaCheckmodel(lua_State *L, int i);

// a simulation starts (+1) or stops (-1) using the model of handle h (the pointer that
// fe_luaModelhandle gives): the model is fixed while any does, and its arrays go with the last one
void *fe_luaModelhandle(lua_State *L, int i);
void fe_luaModeluse(void *h, int delta);

#endif
