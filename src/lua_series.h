/* Lua binding of series ("ferro.Table", "ferro.Series"): CSV files read back as columns, one column
   over a range of rows with its time and distance, statistics, slicing, arithmetic, filters,
   weightings, resampling, sliding windows, PSD; the assessment formulas of assess.h. */
#ifndef FERRO_LUA_SERIES_H
#define FERRO_LUA_SERIES_H

#include <lua.h>

// adds core.read, core.series, the assessment formulas and core.series_methods to the table on top
void fe_luaSeriesRegister(lua_State *L);

#endif
