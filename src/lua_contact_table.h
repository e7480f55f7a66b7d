/* Lua binding of contact tables ("ferro.ContactTable", contact_table.h): core.contact_table(path)
   reads one; a contact set-up's wheelsets may name one (fe_luaTocontacttable). */
#ifndef FERRO_LUA_CONTACT_TABLE_H
#define FERRO_LUA_CONTACT_TABLE_H

#include <lua.h>

struct feContactTable;

// adds core.contact_table and core.contact_table_parse to the table on top of the stack
void fe_luaContactTableRegister(lua_State *L);
// the table at index i, or NULL when it is not one
const struct feContactTable *fe_luaTocontacttable(lua_State *L, int i);

#endif
