/* Lua binding of the modal analysis (modes.h): sim:modes{...} turns an feModes into a plain table
   of modes (frequency, damping ratio, eigenvalue, dominant DOFs and bodies with their shares). */
#ifndef FERRO_LUA_MODES_H
#define FERRO_LUA_MODES_H

#include <lua.h>

#include "model.h"

// reads the options table at index opt (none or nil: defaults; fields step, dt_state, fmin), runs
// fe_modes on (m, d) and pushes the result table; raises naming the option or the failure
int fe_luaModes(lua_State *L, const feModel *m, feData *d, int opt);

#endif
