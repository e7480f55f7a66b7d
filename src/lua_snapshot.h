/* Lua binding of snapshots ("ferro.Snapshot"): core.snapshot(sim) copies a simulation's state,
   core.restore(sim, snap) puts it back (snapshot.h); core.envelope_collapse for bifurcation diagrams. */
#ifndef FERRO_LUA_SNAPSHOT_H
#define FERRO_LUA_SNAPSHOT_H

#include <lua.h>

// adds core.snapshot and core.restore to the table on top of the stack
void fe_luaSnapshotRegister(lua_State *L);
// adds core.envelope_collapse (envelope.h) to the table on top of the stack
void fe_luaEnvelopeRegister(lua_State *L);

#endif
