/* The ferro program: a Lua 5.4 host with the ferro library opened as the global `ferro`. Command line
   as lua.c's (script with `arg`, -e, -l, -i, -v, -E, -W, -), plus --help and --version; FERRO_INIT runs
   first like LUA_INIT. The interactive prompt and the protected calls live in repl.c. */
#include <lauxlib.h>
#include <lua.h>
#include <lualib.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "listen.h"
#include "interrupt.h"
#include "lua_ferro.h"
#include "repl.h"

static const char *const progname = "ferro";

enum { HAS_ERROR = 1, HAS_I = 2, HAS_V = 4, HAS_E = 8, HAS_NOENV = 16, HAS_HELP = 32 };

static void print_usage(FILE *f, const char *badoption) {
  if (badoption) {
    if (badoption[1] == 'e' || badoption[1] == 'l')
      fprintf(f, "%s: '%s' needs argument\n", progname, badoption);
    else
      fprintf(f, "%s: unrecognized option '%s'\n", progname, badoption);
  }
  fprintf(f,
          "usage: %s [options] [script [args]]\n"
          "Available options are:\n"
          "  -e stat   execute string 'stat'\n"
          "  -i        enter interactive mode after executing 'script'\n"
          "  -l mod    require library 'mod' into global 'mod'\n"
          "  -v        show version information\n"
          "  -E        ignore environment variable FERRO_INIT\n"
          "  -W        turn warnings on\n"
          "  --        stop handling options\n"
          "  -         stop handling options and execute stdin\n"
          "  --help    show this help\n"
          "  --version show version information\n"
          "or: %s listen PORT [--host ADDR] [--out FILE] [--frames N] [--timeout S]\n"
          "  receives a ferro state stream (binds 127.0.0.1 unless --host is given)\n"
          "or: %s campaign FILE [--on local|slurm|parallel] [--jobs N] [--dir D] [...]\n"
          "  runs a campaign (parameter sweep) file; %s campaign --help for its options\n"
          "With no script, ferro opens the prompt when stdin is a terminal, else runs stdin.\n",
          progname, progname, progname, progname);
  fflush(f);
}

static void print_version(void) {
  printf("ferro %s, railway vehicle dynamics (%s)\n", FERRO_VERSION, LUA_RELEASE);
  fflush(stdout);
}

/* checks the options up to the script name (its index goes to *first); returns HAS_ flags, or
   HAS_ERROR with *first at the bad option */
static int collect_args(char **argv, int *first) {
  int args = 0, i;
  for (i = 1; argv[i] != NULL; i++) {
    *first = i;
    const char *a = argv[i];
    if (a[0] != '-') return args;
    if (strcmp(a, "--help") == 0) { args |= HAS_HELP; continue; }
    if (strcmp(a, "--version") == 0) { args |= HAS_V; continue; }
    switch (a[1]) {
      case '-':
        if (a[2] != '\0') return HAS_ERROR;
        *first = i + 1;
        return args;
      case '\0':
        return args;  // script "-" is stdin
      case 'E': case 'W': case 'i': case 'v':
        if (a[2] != '\0') return HAS_ERROR;
        if (a[1] == 'E') args |= HAS_NOENV;
        if (a[1] == 'i') args |= HAS_I | HAS_V;  // -i implies -v
        if (a[1] == 'v') args |= HAS_V;
        break;
      case 'e': case 'l':
        if (a[1] == 'e') args |= HAS_E;
        if (a[2] == '\0') {
          i++;
          if (argv[i] == NULL || argv[i][0] == '-') return HAS_ERROR;
        }
        break;
      default:
        return HAS_ERROR;
    }
  }
  *first = i;
  return args;
}

/* global arg: the script at 0, its arguments from 1, the interpreter and options below 0 */
static void create_arg_table(lua_State *L, char **argv, int argc, int script) {
  if (script == argc) script = 0;
  lua_createtable(L, argc - (script + 1), script + 1);
  for (int i = 0; i < argc; i++) {
    lua_pushstring(L, argv[i]);
    lua_rawseti(L, -2, i - script);
  }
  lua_setglobal(L, "arg");
}

static int do_chunk(lua_State *L, int status) {
  if (status == LUA_OK) status = fe_replDocall(L, 0, 0);
  return fe_replReport(L, progname, status);
}

static int do_string(lua_State *L, const char *s, const char *name) {
  return do_chunk(L, luaL_loadbuffer(L, s, strlen(s), name));
}

static int do_file(lua_State *L, const char *name) {
  return do_chunk(L, luaL_loadfile(L, name));
}

/* -l mod: global mod = require "mod" */
static int do_library(lua_State *L, const char *name) {
  lua_getglobal(L, "require");
  lua_pushstring(L, name);
  int status = fe_replDocall(L, 1, 1);
  if (status == LUA_OK) lua_setglobal(L, name);
  return fe_replReport(L, progname, status);
}

/* FERRO_INIT: "@file" runs the file, anything else runs as code */
static int handle_init(lua_State *L) {
  const char *init = getenv("FERRO_INIT");
  if (init == NULL) return LUA_OK;
  if (init[0] == '@') return do_file(L, init + 1);
  return do_string(L, init, "=FERRO_INIT");
}

/* runs the -e and -l options in order; returns 0 at the first failure */
static int run_args(lua_State *L, char **argv, int n) {
  for (int i = 1; i < n; i++) {
    int option = argv[i][1];
    if (option == 'W') lua_warning(L, "@on", 0);
    if (option != 'e' && option != 'l') continue;
    const char *extra = argv[i] + 2;
    if (*extra == '\0') extra = argv[++i];
    int status = option == 'e' ? do_string(L, extra, "=(command line)") : do_library(L, extra);
    if (status != LUA_OK) return 0;
  }
  return 1;
}

/* pushes arg[1..#arg], the script's ... */
static int push_script_args(lua_State *L) {
  if (lua_getglobal(L, "arg") != LUA_TTABLE) luaL_error(L, "'arg' is not a table");
  int n = (int)luaL_len(L, -1);
  luaL_checkstack(L, n + 3, "too many arguments to script");
  for (int i = 1; i <= n; i++) lua_rawgeti(L, -i, i);
  lua_remove(L, -n - 1);
  return n;
}

static int handle_script(lua_State *L, char **argv) {
  const char *fname = argv[0];
  if (strcmp(fname, "-") == 0 && strcmp(argv[-1], "--") != 0) fname = NULL;  // stdin
  int status = luaL_loadfile(L, fname);
  if (status == LUA_OK) status = fe_replDocall(L, push_script_args(L), LUA_MULTRET);
  return fe_replReport(L, progname, status);
}

/* the ferro library as global `ferro`, with ferro.pretty when the library does not set it, and
   its help as global `help` */
static void open_ferro(lua_State *L) {
  luaL_requiref(L, "ferro", luaopen_ferro, 1);
  if (lua_getfield(L, -1, "pretty") == LUA_TNIL) {
    lua_getglobal(L, "require");
    lua_pushliteral(L, "ferro.pretty");
    if (lua_pcall(L, 1, 1, 0) == LUA_OK) lua_setfield(L, -3, "pretty");
    else lua_pop(L, 1);
  }
  lua_pop(L, 2);
  lua_getglobal(L, "ferro");        // help() and help(obj) at the prompt: ferro.help
  if (lua_getfield(L, -1, "help") != LUA_TNIL) lua_setglobal(L, "help");
  else lua_pop(L, 1);
  lua_pop(L, 1);
}

/* everything runs in here, protected: lua.c's pmain */
static int pmain(lua_State *L) {
  int argc = (int)lua_tointeger(L, 1);
  char **argv = (char **)lua_touserdata(L, 2);
  int script = argc;
  int args = argc > 0 ? collect_args(argv, &script) : 0;
  luaL_checkversion(L);
  if (args == HAS_ERROR) {
    print_usage(stderr, argv[script]);
    return 0;
  }
  if (args & HAS_HELP) {
    print_usage(stdout, NULL);
    lua_pushboolean(L, 1);
    return 1;
  }
  if (args & HAS_V) print_version();
  if (args & HAS_NOENV) {
    lua_pushboolean(L, 1);
    lua_setfield(L, LUA_REGISTRYINDEX, "LUA_NOENV");
  }
  luaL_openlibs(L);
  open_ferro(L);
  if (argc > 0) create_arg_table(L, argv, argc, script);
  lua_gc(L, LUA_GCGEN, 0, 0);
  if (!(args & HAS_NOENV) && handle_init(L) != LUA_OK) return 0;
  if (!run_args(L, argv, script)) return 0;
  if (script < argc && handle_script(L, argv + script) != LUA_OK) return 0;
  if (args & HAS_I) {
    fe_replRun(L);
  } else if (script == argc && !(args & (HAS_E | HAS_V))) {
    if (isatty(STDIN_FILENO)) {
      print_version();
      fe_replRun(L);
    } else if (do_file(L, NULL) != LUA_OK) {
      return 0;
    }
  }
  lua_pushboolean(L, 1);
  return 1;
}

/* ferro campaign ...: the arguments after "campaign" to require("ferro.campaign").main, which
   returns the exit status */
static int pcampaign(lua_State *L) {
  int argc = (int)lua_tointeger(L, 1);
  char **argv = (char **)lua_touserdata(L, 2);
  luaL_openlibs(L);
  open_ferro(L);
  create_arg_table(L, argv, argc, 0);
  lua_getglobal(L, "require");
  lua_pushliteral(L, "ferro.campaign");
  lua_call(L, 1, 1);
  lua_getfield(L, -1, "main");
  lua_createtable(L, argc, 0);
  for (int i = 2; i < argc; i++) {
    lua_pushstring(L, argv[i]);
    lua_rawseti(L, -2, i - 1);
  }
  int status = fe_replDocall(L, 1, 1);
  if (fe_replReport(L, progname, status) != LUA_OK) {
    lua_pushinteger(L, EXIT_FAILURE);
    return 1;
  }
  return 1;
}

static int campaign_main(int argc, char **argv) {
  lua_State *L = luaL_newstate();
  if (L == NULL) {
    fprintf(stderr, "%s: cannot create state: not enough memory\n", progname);
    return EXIT_FAILURE;
  }
  lua_pushcfunction(L, pcampaign);
  lua_pushinteger(L, argc);
  lua_pushlightuserdata(L, argv);
  int status = lua_pcall(L, 2, 1, 0);
  int code = status == LUA_OK && lua_isinteger(L, -1) ? (int)lua_tointeger(L, -1) : EXIT_FAILURE;
  fe_replReport(L, progname, status);
  lua_close(L);
  return code;
}

int main(int argc, char **argv) {
  if (argc >= 2 && strcmp(argv[1], "listen") == 0) return fe_listenMain(argc - 1, argv + 1);
  if (argc >= 2 && strcmp(argv[1], "campaign") == 0) {
    fe_interruptInstall();
    return campaign_main(argc, argv);
  }
  fe_interruptInstall();   // SIGTERM, SIGHUP: a run writes its rows out before the process ends
  lua_State *L = luaL_newstate();
  if (L == NULL) {
    fprintf(stderr, "%s: cannot create state: not enough memory\n", progname);
    return EXIT_FAILURE;
  }
  lua_pushcfunction(L, pmain);
  lua_pushinteger(L, argc);
  lua_pushlightuserdata(L, argv);
  int status = lua_pcall(L, 2, 1, 0);
  int result = lua_toboolean(L, -1);
  fe_replReport(L, progname, status);
  lua_close(L);
  return (result && status == LUA_OK) ? EXIT_SUCCESS : EXIT_FAILURE;
}
