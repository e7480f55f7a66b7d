/* Lua binding of simulations ("ferro.Sim"): a handle owning an feData, a recorder and a copy of the
   model with the simulation's options (contact, track, speed, ...); set, get, record, run, settle. */
#ifndef FERRO_LUA_SIM_H
#define FERRO_LUA_SIM_H

#include <lua.h>

// adds core.simulation to the table on top of the stack
void fe_luaSimRegister(lua_State *L);

// the state and model of the simulation handle at index i (an error when it is not one or is closed)
struct feData;
struct feModel;
struct feData *fe_luaSimState(lua_State *L, int i, const struct feModel **m);

// a process about to end without closing its Lua state (a forked campaign worker): every open
// simulation's recording finished (rows flushed, file closed); returns how many were open
int fe_luaSimsFinish(void);
// in a forked process: the simulations open so far are the parent's, not to be finished here
void fe_luaSimsDisown(void);

#endif
