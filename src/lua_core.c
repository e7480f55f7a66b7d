/* ferro.core (see lua_core.h): the table of the thin C binding between the Lua DSL and the engine,
   one file per handle class (lua_model.c, lua_sim.c, lua_profile.c, lua_geometry.c, lua_contact.c,
   lua_track.c); here only the small host functions and the assembly. No numerics here. */
#define _GNU_SOURCE   // dladdr
#include <dlfcn.h>
#include <lauxlib.h>
#include <limits.h>
#include <lua.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "derail.h"
#include "lua_campaign.h"
#include "lua_contact.h"
#include "lua_contact_table.h"
#include "lua_core.h"
#include "lua_ferro.h"
#include "lua_geometry.h"
#include "lua_model.h"
#include "lua_profile.h"
#include "lua_series.h"
#include "lua_sim.h"
#include "lua_snapshot.h"
#include "lua_track.h"
#include "model.h"
#include "run.h"
#include "savefile.h"
#include "compile.h"
#include "irregularity.h"
#include "output.h"
#include "profile.h"
#include "track.h"

static int l_isatty(lua_State *L) {
  lua_pushboolean(L, isatty((int)luaL_optinteger(L, 1, 2)));
  return 1;
}

static int l_clock(lua_State *L) {
  lua_pushnumber(L, fe_wallclock());
  return 1;
}

/* core.state_bytes() -> bytes held by the simulations' states not yet freed (fe_dataBytes) */
static int l_state_bytes(lua_State *L) {
  lua_pushinteger(L, (lua_Integer)fe_dataBytes());
  return 1;
}

/* core.save_file(path, text): text written whole or not at all (savefile.h); raises naming the file */
static int l_save_file(lua_State *L) {
  const char *path = luaL_checkstring(L, 1);
  size_t len;
  const char *text = luaL_checklstring(L, 2, &len);
  char err[FE_ERRLEN];
  if (fe_saveFile(path, text, len, err, sizeof(err)) != FE_OK) return luaL_error(L, "%s", err);
  return 0;
}

/* core.library_path() -> the absolute path of the file holding this code: the ferro binary or the
   ferro.so module (ferro.model finds the installed models/ from there), or nil */
static int l_library_path(lua_State *L) {
  Dl_info info;
  char path[PATH_MAX];
  const char *file = dladdr((void *)l_library_path, &info) && info.dli_fname ? info.dli_fname : "";
  if (!strchr(file, '/')) file = "/proc/self/exe";   // the main program found through $PATH
  if (!realpath(file, path)) {
    lua_pushnil(L);
    return 1;
  }
  lua_pushstring(L, path);
  return 1;
}

/* core.nadal_limit(delta, mu) -> Nadal's limit on Y/Q for flange angle delta [rad] (derail.h) */
static int l_nadal_limit(lua_State *L) {
  lua_pushnumber(L, fe_nadalLimit(luaL_checknumber(L, 1), luaL_checknumber(L, 2)));
  return 1;
}

/* core.limits() -> the sizes the engine accepts at most (compile.h, profile.h, irregularity.h,
   track.h, output.h) */
static int l_limits(lua_State *L) {
  static const struct { const char *key; double value; } lim[] = {
    { "bodies", FE_BODY_MAX }, { "connections", FE_CONN_MAX }, { "dt_max", FE_DT_MAX },
    { "profile_width", FE_PROFILE_WIDTH_MAX }, { "profile_coord", FE_PROFILE_COORD_MAX },
    { "profile_points", FE_PROFILE_POINTS_MAX }, { "irregularity_samples", FE_IRR_SAMPLES_MAX },
    { "irregularity_wavelength", FE_IRR_LAMBDA_MAX }, { "track_rows", FE_TRACK_ROWS_MAX },
    { "record_channels", FE_REC_CHANNELS_MAX }, { "record_interval_min", FE_REC_INTERVAL_MIN },
  };
  lua_createtable(L, 0, (int)(sizeof lim / sizeof lim[0]));
  for (size_t i = 0; i < sizeof lim / sizeof lim[0]; i++) {
    if (lim[i].value == (double)(lua_Integer)lim[i].value) lua_pushinteger(L, (lua_Integer)lim[i].value);
    else lua_pushnumber(L, lim[i].value);
    lua_setfield(L, -2, lim[i].key);
  }
  return 1;
}

int luaopen_ferro_core(lua_State *L) {
  static const luaL_Reg funcs[] = { { "isatty", l_isatty }, { "clock", l_clock }, { "state_bytes", l_state_bytes },
                                    { "save_file", l_save_file }, { "library_path", l_library_path },
                                    { "nadal_limit", l_nadal_limit }, { "limits", l_limits }, { NULL, NULL } };
  luaL_newlib(L, funcs);
  fe_luaModelRegister(L);
  fe_luaSimRegister(L);
  fe_luaProfileRegister(L);
  fe_luaGeometryRegister(L);
  fe_luaContactRegister(L);
  fe_luaTrackRegister(L);
  fe_luaSnapshotRegister(L);
  fe_luaEnvelopeRegister(L);
  fe_luaContactTableRegister(L);
  fe_luaSeriesRegister(L);
  fe_luaCampaignRegister(L);
  lua_pushliteral(L, FERRO_VERSION);
  lua_setfield(L, -2, "version");
  return 1;
}
