/* ferro.core (see lua_core.h): the table of the thin C binding between the Lua DSL and the engine,
   one file per handle class (lua_model.c, lua_sim.c, lua_profile.c, lua_geometry.c, lua_contact.c,
   lua_track.c); here only the small host functions and the assembly. No numerics here. */
#include <lauxlib.h>
#include <lua.h>
#include <unistd.h>

#include "lua_campaign.h"
#include "lua_contact.h"
#include "lua_core.h"
#include "lua_ferro.h"
#include "lua_geometry.h"
#include "lua_model.h"
#include "lua_profile.h"
#include "lua_sim.h"
#include "lua_track.h"
#include "model.h"
#include "run.h"
#include "savefile.h"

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

int luaopen_ferro_core(lua_State *L) {
  static const luaL_Reg funcs[] = { { "isatty", l_isatty }, { "clock", l_clock }, { "state_bytes", l_state_bytes },
                                    { "save_file", l_save_file }, { NULL, NULL } };
  luaL_newlib(L, funcs);
  fe_luaModelRegister(L);
  fe_luaSimRegister(L);
  fe_luaProfileRegister(L);
  fe_luaGeometryRegister(L);
  fe_luaContactRegister(L);
  fe_luaTrackRegister(L);
  fe_luaCampaignRegister(L);
  lua_pushliteral(L, FERRO_VERSION);
  lua_setfield(L, -2, "version");
  return 1;
}
