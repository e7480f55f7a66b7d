/* Lua binding of contact tables (see lua_contact_table.h): a full userdata owning an feContactTable,
   freed by __gc; reading and checking are contact_table.c's. */
#include <lauxlib.h>
#include <lua.h>
#include <string.h>

#include "contact_table.h"
#include "error.h"
#include "lua_contact_table.h"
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

/* tab:column(name) -> { values } */
static int table_column(lua_State *L) {
  feContactTable *t = luaL_checkudata(L, 1, TABLE_MT);
  const char *name = luaL_checkstring(L, 2);
  for (int k = 0; k < FE_CT_NCOL; k++) {
    if (strcmp(name, fe_contact_table_columns[k])) continue;
    lua_createtable(L, t->n, 0);
    for (int i = 0; i < t->n; i++) { lua_pushnumber(L, t->col[k][i]); lua_rawseti(L, -2, i + 1); }
    return 1;
  }
  return luaL_error(L, "contact table: no column '%s'", name);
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
  static const luaL_Reg methods[] = { { "column", table_column }, { NULL, NULL } };
  fe_luaNewclass(L, TABLE_MT, methods, table_free, table_tostring);
  lua_pushcfunction(L, l_contact_table);
  lua_setfield(L, -2, "contact_table");
  lua_pushcfunction(L, l_contact_table_parse);
  lua_setfield(L, -2, "contact_table_parse");
  lua_createtable(L, FE_CT_NCOL, 0);
  for (int k = 0; k < FE_CT_NCOL; k++) { lua_pushstring(L, fe_contact_table_columns[k]); lua_rawseti(L, -2, k + 1); }
  lua_setfield(L, -2, "contact_table_columns");
}
