/* The interactive prompt of ferro, and the protected-call helpers main.c shares with it: running a
   chunk under lua_pcall with a traceback handler and Ctrl-C handling, and reporting its errors. */
#ifndef FERRO_REPL_H
#define FERRO_REPL_H

#include <lua.h>

/* calls the function below its narg arguments under lua_pcall with a traceback handler; Ctrl-C
   during the call sets fe_interrupt and stops Lua code with the error "interrupted!" */
int fe_replDocall(lua_State *L, int narg, int nres);

/* when status is an error, prints the message on top of the stack to stderr (after "progname: " unless
   progname is NULL) and pops it; returns status */
int fe_replReport(lua_State *L, const char *progname, int status);

/* reads, runs and prints statements until end of input: readline editing, ~/.ferro_history,
   completion by table lookup, results through ferro.pretty */
void fe_replRun(lua_State *L);

#endif
