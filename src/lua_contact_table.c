/* Lua binding of contact tables (see lua_contact_table.h): a full userdata owning an feContactTable,
   freed by __gc; reading and checking are contact_table.c's. */
#include <lauxlib.h>
#include <lua.h>
#include <string.h>

#include "contact_table.h"
#include "error.h"
#include "lua_contact_table.h"
#include "lua_geometry.h"
#include "lua_util.h"

#define TABLE_MT "ferro.ContactTable"

static int table_free(lua_State *L) {
  fe_contactTableFree(luaL_checkudata(L, 1, TABLE_MT));
  return 0;
}

static int table_tostring(lua_State *L) {
  feContactTable *t = luaL_checkudata(L, 1, TABLE_MT);
  if (!t->n) lua_pushliteral(L, "ferro.ContactTable (empty)");
  else lua_pushfstring(L, "ferro.ContactTable (%d rows, y from %f to %f m)", t->n, t->col[FE_CT_Y][0], t->col[FE_CT_Y][t->n - 1]);
  return 1;
}

/* tab:column(name) -> { values } (zeros for an optional column not given) */
static int table_column(lua_State *L) {
  feContactTable *t = luaL_checkudata(L, 1, TABLE_MT);
  const char *name = luaL_checkstring(L, 2);
  char buf[32];
  for (int k = 0; k < FE_CT_NCOL; k++) {
    if (strcmp(name, fe_contactTableColumnName(k, buf, sizeof(buf)))) continue;
    lua_createtable(L, t->n, 0);
    for (int i = 0; i < t->n; i++) { lua_pushnumber(L, t->has[k] ? t->col[k][i] : 0); lua_rawseti(L, -2, i + 1); }
    return 1;
  }
  return luaL_error(L, "contact table: no column '%s'", name);
}

/* tab:zones() -> zones of the left wheel, of the right */
static int table_zones(lua_State *L) {
  feContactTable *t = luaL_checkudata(L, 1, TABLE_MT);
  lua_pushinteger(L, t->nzone[0]);
  lua_pushinteger(L, t->nzone[1]);
  return 2;
}

/* core.contact_table_sample(geometry, y) -> { z, phi, left = { zones }, right = { zones } }, each zone
   { r, delta, yc, kw, kr, u, s, gap, depth, share, depth2, share2, weight } (what the multi-Hertzian model uses) */
static int l_contact_table_sample(lua_State *L) {
  const feWheelRail *g = fe_luaTogeometry(L, 1);
  if (!g) return luaL_error(L, "contact_table_sample: expected a contact geometry");
  double y = luaL_checknumber(L, 2), z, phi;
  feTableZone zone[2][FE_CT_MAXZONE];
  int nz[2];
  if (fe_contactTableSample(g, y, &z, &phi, zone, nz) != FE_OK)
    return luaL_error(L, "contact table: no rigid contact at y = %f m", y);
  lua_createtable(L, 0, 4);
  lua_pushnumber(L, z); lua_setfield(L, -2, "z");
  lua_pushnumber(L, phi); lua_setfield(L, -2, "phi");
  for (int side = 0; side < 2; side++) {
    lua_createtable(L, nz[side], 0);
    for (int i = 0; i < nz[side]; i++) {
      const feTableZone *o = &zone[side][i];
      const double v[8] = { o->zone.r, o->zone.delta, o->yc, o->zone.k_wheel, o->zone.k_rail, o->zone.u_rail,
                            o->zone.s_wheel, o->zone.gap };
      const double s[5] = { o->zone.depth, o->zone.share, o->zone.depth2, o->zone.share2, o->zone.weight };
      lua_createtable(L, 0, 12);
      for (int q = 0; q < 8; q++) { lua_pushnumber(L, v[q]); lua_setfield(L, -2, fe_contact_table_quantities[q]); }
      for (int q = 0; q < 5; q++) { lua_pushnumber(L, s[q]); lua_setfield(L, -2, fe_contact_table_quantities[FE_CQ_DEPTH + q]); }
      lua_rawseti(L, -2, i + 1);
    }
    lua_setfield(L, -2, side ? "right" : "left");
  }
  return 1;
}

static int push_new(lua_State *L, const char *text, const char *name) {
  feContactTable *t = lua_newuserdatauv(L, sizeof(feContactTable), 0);
  *t = (feContactTable){ 0 };
  luaL_setmetatable(L, TABLE_MT);
  char err[FE_ERRLEN];
  int status = text ? fe_contactTableParse(text, name, t, err, sizeof(err)) : fe_contactTableRead(name, t, err, sizeof(err));
  if (status != FE_OK) return luaL_error(L, "%s", err);
  return 1;
}

/* core.contact_table(path) -> table */
static int l_contact_table(lua_State *L) { return push_new(L, NULL, luaL_checkstring(L, 1)); }

/* core.contact_table_parse(text, name) -> table */
static int l_contact_table_parse(lua_State *L) {
  return push_new(L, luaL_checkstring(L, 1), luaL_optstring(L, 2, "contact table"));
}

const struct feContactTable *fe_luaTocontacttable(lua_State *L, int i) {
  feContactTable *t = luaL_testudata(L, i, TABLE_MT);
  return t && t->n ? t : NULL;
}

void fe_luaContactTableRegister(lua_State *L) {
  static const luaL_Reg methods[] = { { "column", table_column }, { "zones", table_zones }, { NULL, NULL } };
  fe_luaNewclass(L, TABLE_MT, methods, table_free, table_tostring);
  lua_pushcfunction(L, l_contact_table);
  lua_setfield(L, -2, "contact_table");
  lua_pushcfunction(L, l_contact_table_parse);
  lua_setfield(L, -2, "contact_table_parse");
  lua_pushcfunction(L, l_contact_table_sample);
  lua_setfield(L, -2, "contact_table_sample");
  lua_createtable(L, FE_CT_NCOL, 0);   // every column name, the first zone's first
  char buf[32];
  for (int k = 0; k < FE_CT_NCOL; k++) { lua_pushstring(L, fe_contactTableColumnName(k, buf, sizeof(buf))); lua_rawseti(L, -2, k + 1); }
  lua_setfield(L, -2, "contact_table_columns");
}
