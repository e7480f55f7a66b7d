/* Lua binding of contact geometries ("ferro.ContactGeometry"): the tables of a wheelset on its rails
   built from two profiles, with the rigid contact, delta r, EN 15302 conicity and strip gaps. */
#ifndef FERRO_LUA_GEOMETRY_H
#define FERRO_LUA_GEOMETRY_H

#include <lua.h>

#include "contact_geometry.h"

// adds core.contact_geometry to the table on top of the stack
void fe_luaGeometryRegister(lua_State *L);

// the geometry of a valid "ferro.ContactGeometry" handle at index i, NULL for any other value; it
// lives as long as the handle (a binding that keeps the pointer keeps the handle as a user value)
const feWheelRail *fe_luaTogeometry(lua_State *L, int i);

#endif
