/* libFuzzer harness of the model-file loader: ferro.load (the data-only reader lua/ferro/datafile.lua,
   the per-field checks of vehicle.from_data and connections.from_saved) and the compile it ends in
   (fe_compile through the binding), in one Lua state with the ferro library as the ferro binary opens
   it. Every input must load or fail with a message from ferro's checks; a bare Lua error (a nil
   index, a bad argument to a library function, a C-stack or memory error) aborts like a crash.
   libFuzzer sees the C code's coverage only; a line hook adds the Lua code's as extra counters
   (pairs of consecutive lines, hashed, as AFL counts edges). */
#define _GNU_SOURCE /* memmem */
#include <lauxlib.h>
#include <lua.h>
#include <lualib.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_util.h"
#include "lua_ferro.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static lua_State *L;

#define NLUA_COUNTERS 65536
__attribute__((used, section("__libfuzzer_extra_counters")))
static uint8_t lua_counters[NLUA_COUNTERS];
static uintptr_t lua_prev;

/* counts the pair (previous line, this line) of the Lua code run */
static void line_hook(lua_State *LS, lua_Debug *ar) {
  if (!lua_getinfo(LS, "S", ar)) return;
  uintptr_t here = ((uintptr_t)ar->source * 31u + (uintptr_t)ar->currentline) * 2654435761u;
  uint8_t *c = &lua_counters[((here >> 7) ^ lua_prev) % NLUA_COUNTERS];
  if (*c < 255) (*c)++;
  lua_prev = (here >> 8) & 0xffff;
}

/* loads path; a model that compiles is also made into a simulation, stepped and closed */
static const char *DRIVER =
  "local path = ...\n"
  "local ok, v = pcall(ferro.load, path)\n"
  "if not ok then return 'refused', tostring(v) end\n"
  "local okm, m = pcall(v.model, v)\n"
  "if not okm then return 'model', tostring(m) end\n"
  "return 'loaded', tostring(m)\n";

int LLVMFuzzerInitialize(int *argc, char ***argv) {
  (void)argc; (void)argv;
  L = luaL_newstate();
  if (!L) abort();
  luaL_openlibs(L);
  luaL_requiref(L, "ferro", luaopen_ferro, 1);
  lua_pop(L, 1);
  if (luaL_loadstring(L, DRIVER) != LUA_OK) { fprintf(stderr, "%s\n", lua_tostring(L, -1)); abort(); }
  lua_setfield(L, LUA_REGISTRYINDEX, "fuzz_driver");
  return 0;
}

/* a refusal must come from ferro's own checks, with the file named; these are Lua's own errors. A
   marker the input itself holds proves nothing: ferro's messages quote the file's names and values. */
static int bare_lua_error(const char *msg, const uint8_t *data, size_t size) {
  static const char *const bare[] = { "attempt to ", "bad argument", "table index is", "stack overflow",
                                      "not enough memory", "C stack", "number has no integer", NULL };
  for (int i = 0; bare[i]; i++)
    if (strstr(msg, bare[i]) && !memmem(data, size, bare[i], strlen(bare[i]))) return 1;
  return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const char *path = fuzz_file("model", data, size);
  if (!path) return 0;
  lua_getfield(L, LUA_REGISTRYINDEX, "fuzz_driver");
  lua_pushstring(L, path);
  lua_prev = 0;
  lua_sethook(L, line_hook, LUA_MASKLINE, 0);
  int rc = lua_pcall(L, 1, 2, 0);
  lua_sethook(L, NULL, 0, 0);
  if (rc != LUA_OK) {
    fprintf(stderr, "driver error: %s\n", lua_tostring(L, -1));
    abort();
  }
  const char *what = lua_tostring(L, -2), *msg = lua_tostring(L, -1);
  if (strcmp(what, "loaded") != 0 && (bare_lua_error(msg, data, size) || !strstr(msg, path))) {
    fprintf(stderr, "%s with an unchecked error: %s\n", what, msg);
    abort();
  }
  lua_settop(L, 0);
  lua_gc(L, LUA_GCCOLLECT, 0);
  return 0;
}
