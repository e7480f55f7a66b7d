/* Lua binding of tracks ("ferro.TrackGeometry"): a userdata owning an feTrack and optionally an
   feIrregularity, built by core.track{...} (lua/ferro/track.lua builds the spec). These accessors let
   other bindings (the simulation) reach the engine objects. */
#ifndef FERRO_LUA_TRACK_H
#define FERRO_LUA_TRACK_H

#include <lua.h>

#include "irregularity.h"
#include "track.h"

#define FE_LUA_TRACK_MT "ferro.TrackGeometry"

// Adds core.track, core.track_min_radius, core.track_spectra to the table on top of the stack.
void fe_luaTrackRegister(lua_State *L);

// The feTrack of the value at index i: a "ferro.TrackGeometry" userdata, or a Lua track table
// (ferro.track{...}) whose field _h holds one. Raises a Lua error otherwise. The pointer lives as long
// as the userdata: a binding that keeps it must keep the userdata too (e.g. as a user value).
const feTrack *fe_luaChecktrack(lua_State *L, int i);

// The irregularities of that track, NULL if it has none (same argument rules).
const feIrregularity *fe_luaTrackirr(lua_State *L, int i);

#endif
