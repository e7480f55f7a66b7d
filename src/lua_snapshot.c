/* Lua binding of snapshots (see lua_snapshot.h): a full userdata owning an feSnapshot, freed by
   __gc; and the collapse speed of an envelope (envelope.h). Argument checking only: the copying is
   snapshot.c's, the numerics envelope.c's. */
#include <lauxlib.h>
#include <lua.h>

#include "lua_sim.h"
#include "lua_snapshot.h"
#include "envelope.h"
#include "lua_util.h"
#include "snapshot.h"

#define SNAP_MT "ferro.Snapshot"

static int snap_free(lua_State *L) {
  fe_snapshotFree(luaL_checkudata(L, 1, SNAP_MT));
  return 0;
}

static int snap_tostring(lua_State *L) {
  feSnapshot *s = luaL_checkudata(L, 1, SNAP_MT);
  lua_pushfstring(L, "ferro.Snapshot (t = %f s, distance run %f m, V = %f m/s, %d bytes)", s->time, s->dist,
                  s->speed, (int)s->nbuffer);
  return 1;
}

/* snap:info() -> time [s], distance run [m], speed [m/s], steps */
static int snap_info(lua_State *L) {
  feSnapshot *s = luaL_checkudata(L, 1, SNAP_MT);
  lua_pushnumber(L, s->time);
  lua_pushnumber(L, s->dist);
  lua_pushnumber(L, s->speed);
  lua_pushinteger(L, (lua_Integer)s->nstep);
  return 4;
}

/* core.snapshot(sim) -> snapshot of its whole state */
static int l_snapshot(lua_State *L) {
  const feModel *m;
  feData *d = fe_luaSimState(L, 1, &m);
  feSnapshot *s = lua_newuserdatauv(L, sizeof(feSnapshot), 0);
  *s = (feSnapshot){ 0 };
  luaL_setmetatable(L, SNAP_MT);
  if (fe_snapshotTake(m, d, s) != FE_OK) return luaL_error(L, "snapshot: out of memory");
  return 1;
}

/* core.restore(sim, snap): the state of snap put back into sim; an error if it is another model's */
static int l_restore(lua_State *L) {
  const feModel *m;
  feData *d = fe_luaSimState(L, 1, &m);
  const feSnapshot *s = luaL_testudata(L, 2, SNAP_MT);
  if (!s) return luaL_error(L, "restore: expected a snapshot (sim:snapshot()), got %s", luaL_typename(L, 2));
  char err[FE_ERRLEN];
  if (fe_snapshotRestore(m, d, s, err, sizeof(err)) != FE_OK) return luaL_error(L, "%s", err);
  return 0;
}

void fe_luaSnapshotRegister(lua_State *L) {
  static const luaL_Reg methods[] = { { "info", snap_info }, { NULL, NULL } };
  fe_luaNewclass(L, SNAP_MT, methods, snap_free, snap_tostring);
  lua_pushcfunction(L, l_snapshot);
  lua_setfield(L, -2, "snapshot");
  lua_pushcfunction(L, l_restore);
  lua_setfield(L, -2, "restore");
}

/* core.envelope_collapse(speeds, amps, threshold) -> the speed where the amplitudes fall below the
   threshold for good (envelope.h), or nil */
static int l_collapse(lua_State *L) {
  luaL_checktype(L, 1, LUA_TTABLE);
  luaL_checktype(L, 2, LUA_TTABLE);
  double threshold = luaL_checknumber(L, 3);
  int n = (int)luaL_len(L, 1);
  if ((int)luaL_len(L, 2) != n) return luaL_error(L, "envelope_collapse: %d speeds but %d amplitudes", n, (int)luaL_len(L, 2));
  double *v = lua_newuserdatauv(L, sizeof(double) * 2 * (size_t)(n + 1), 0), *a = v + n + 1;
  for (int i = 0; i < n; i++) {
    lua_geti(L, 1, i + 1);
    lua_geti(L, 2, i + 1);
    v[i] = luaL_checknumber(L, -2);
    a[i] = luaL_checknumber(L, -1);
    lua_pop(L, 2);
  }
  double c = fe_envelopeCollapse(v, a, n, 1, threshold);
  if (c != c) return 0;
  lua_pushnumber(L, c);
  return 1;
}

void fe_luaEnvelopeRegister(lua_State *L) {
  lua_pushcfunction(L, l_collapse);
  lua_setfield(L, -2, "envelope_collapse");
}
