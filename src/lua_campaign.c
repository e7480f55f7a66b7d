/* Binding of the campaign process pool (campaign_pool.h) into ferro.core; lua/ferro/campaign.lua
   drives it. No numerics here. */
#include <lauxlib.h>
#include <lua.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <errno.h>
#include <unistd.h>

#include "campaign_pool.h"
#include "error.h"
#include "interrupt.h"
#include "lua_campaign.h"
#include "lua_sim.h"
#include "savefile.h"

#define MAX_ARGS 64

/* core.pool_spawn({ program, arg1, ... }, logfile) -> pid; raises naming the program or the log */
static int l_pool_spawn(lua_State *L) {
  luaL_checktype(L, 1, LUA_TTABLE);
  const char *log = luaL_checkstring(L, 2);
  lua_Integer n = luaL_len(L, 1);
  if (n < 1 || n >= MAX_ARGS) return luaL_error(L, "pool_spawn: expected 1 to %d arguments", MAX_ARGS - 1);
  char *argv[MAX_ARGS];
  for (lua_Integer i = 1; i <= n; i++) {
    lua_rawgeti(L, 1, i);
    argv[i - 1] = (char *)luaL_checkstring(L, -1);   // kept alive by the table
    lua_pop(L, 1);
  }
  argv[n] = NULL;
  char err[512];
  pid_t pid = fe_poolSpawn(argv, log, err, sizeof(err));
  if (pid < 0) return luaL_error(L, "%s", err);
  lua_pushinteger(L, pid);
  return 1;
}

/* core.pool_fork(logfile) -> the worker's pid in the pool, 0 in the worker (campaign_pool.h), which
   ends with core.pool_exit; raises naming the log */
static int l_pool_fork(lua_State *L) {
  char err[512];
  pid_t pid = fe_poolFork(luaL_checkstring(L, 1), err, sizeof(err));
  if (pid < 0) return luaL_error(L, "%s", err);
  if (pid == 0) fe_luaSimsDisown();   // the worker finishes its own simulations, not the pool's
  lua_pushinteger(L, pid);
  return 1;
}

/* core.pool_exit(code): a forked worker ends without closing its Lua state: closing it would walk
   the whole heap it shares copy-on-write with the pool and copy it page by page (about 4.5 ms a
   case, twice the case's own start). What a program's end must not lose is done here: every open
   simulation's recording finished, every C stream flushed; the memory and the descriptors go with
   the process. The finalisers (__gc) of the case's own Lua objects do not run (--exec runs them). */
static int l_pool_exit(lua_State *L) {
  int code = (int)luaL_checkinteger(L, 1);
  fe_luaSimsFinish();
  fflush(NULL);
  _exit(code);
}

/* core.save_result(path, text): a case's result or error file, whole or not at all, without the
   fsync of core.save_file (savefile.h): the pool reads each back whole and counts one that is not
   (after a crash of the machine) as no result, so its case runs again */
static int l_save_result(lua_State *L) {
  const char *path = luaL_checkstring(L, 1);
  size_t len;
  const char *text = luaL_checklstring(L, 2, &len);
  char err[FE_ERRLEN];
  if (fe_saveFileFlags(path, text, len, FE_SAVE_NOSYNC, err, sizeof(err)) != FE_OK) return luaL_error(L, "%s", err);
  return 0;
}

/* core.pool_wait() -> pid, exit code (-1 when killed), signal | nil, "none" | "interrupted" */
static int l_pool_wait(lua_State *L) {
  pid_t pid = 0;
  int code = 0, sig = 0;
  int st = fe_poolWait(&pid, &code, &sig);
  if (st == FE_POOL_EXITED) {
    lua_pushinteger(L, pid);
    lua_pushinteger(L, code);
    lua_pushinteger(L, sig);
    return 3;
  }
  lua_pushnil(L);
  lua_pushstring(L, st == FE_POOL_NONE ? "none" : st == FE_POOL_INTERRUPTED ? "interrupted" : "error");
  return 2;
}

/* core.pool_kill(pid, "TERM" | "KILL" | "INT"): the worker's process group */
static int l_pool_kill(lua_State *L) {
  static const char *const names[] = { "TERM", "KILL", "INT", NULL };
  static const int sigs[] = { SIGTERM, SIGKILL, SIGINT };
  pid_t pid = (pid_t)luaL_checkinteger(L, 1);
  int which = luaL_checkoption(L, 2, "TERM", names);
  lua_pushboolean(L, fe_poolKill(pid, sigs[which]) == 0);
  return 1;
}

/* core.pool_kill_all("TERM" | "KILL") -> how many workers were signalled */
static int l_pool_kill_all(lua_State *L) {
  static const char *const names[] = { "TERM", "KILL", NULL };
  static const int sigs[] = { SIGTERM, SIGKILL };
  lua_pushinteger(L, fe_poolKillAll(sigs[luaL_checkoption(L, 1, "TERM", names)]));
  return 1;
}

/* core.interrupted() -> whether Ctrl-C or SIGTERM asked to stop; core.clear_interrupt() */
static int l_interrupted(lua_State *L) {
  lua_pushboolean(L, fe_interrupt != 0);
  return 1;
}

static int l_clear_interrupt(lua_State *L) {
  (void)L;
  fe_interrupt = 0;
  return 0;
}

static int l_exe_path(lua_State *L) {
  char buf[4096];
  if (fe_poolExe(buf, sizeof(buf)) != 0) return luaL_error(L, "exe_path: cannot read /proc/self/exe");
  lua_pushstring(L, buf);
  return 1;
}

static int l_cores(lua_State *L) {
  lua_pushinteger(L, fe_poolCores());
  return 1;
}

/* core.realpath(path) -> the absolute path of an existing file or folder, or nil, message */
static int l_realpath(lua_State *L) {
  char buf[PATH_MAX];
  if (realpath(luaL_checkstring(L, 1), buf) == NULL) {
    lua_pushnil(L);
    lua_pushstring(L, "not found");
    return 2;
  }
  lua_pushstring(L, buf);
  return 1;
}

/* core.mkdir(path): the folder and its missing parents (mkdir -p); raises naming the folder */
static int l_mkdir(lua_State *L) {
  size_t len;
  const char *path = luaL_checklstring(L, 1, &len);
  char buf[PATH_MAX];
  if (len == 0 || len >= sizeof(buf)) return luaL_error(L, "mkdir: bad folder name '%s'", path);
  memcpy(buf, path, len + 1);
  for (size_t i = 1; i <= len; i++) {
    if (buf[i] != '/' && buf[i] != '\0') continue;
    char c = buf[i];
    buf[i] = '\0';
    if (mkdir(buf, 0755) != 0 && errno != EEXIST)
      return luaL_error(L, "cannot create the folder '%s': %s", buf, strerror(errno));
    buf[i] = c;
  }
  struct stat st;
  if (stat(path, &st) != 0 || !S_ISDIR(st.st_mode)) return luaL_error(L, "'%s' is not a folder", path);
  return 0;
}

static int l_pid(lua_State *L) {
  lua_pushinteger(L, getpid());
  return 1;
}

void fe_luaCampaignRegister(lua_State *L) {
  static const luaL_Reg funcs[] = { { "pool_spawn", l_pool_spawn }, { "pool_fork", l_pool_fork }, { "pool_exit", l_pool_exit },
                                    { "save_result", l_save_result },
                                    { "pool_wait", l_pool_wait },
                                    { "pool_kill", l_pool_kill }, { "pool_kill_all", l_pool_kill_all }, { "interrupted", l_interrupted },
                                    { "clear_interrupt", l_clear_interrupt }, { "exe_path", l_exe_path },
                                    { "cores", l_cores }, { "realpath", l_realpath }, { "mkdir", l_mkdir }, { "pid", l_pid }, { NULL, NULL } };
  luaL_setfuncs(L, funcs, 0);
}
