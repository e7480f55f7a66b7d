/* The campaign functions of ferro.core (the process pool of campaign_pool.h): pool_spawn,
   pool_wait, pool_kill, exe_path, cores, pid. */
#ifndef FERRO_LUA_CAMPAIGN_H
#define FERRO_LUA_CAMPAIGN_H

#include <lua.h>

// adds the functions to the table on top of the stack
void fe_luaCampaignRegister(lua_State *L);

#endif
