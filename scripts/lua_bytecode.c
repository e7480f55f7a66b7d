/* Build-time helper of scripts/embed_lua.sh: compiles one Lua file with the liblua5.4 the library links
   and prints its bytecode (lua_dump, debug information kept: error messages keep file names and lines)
   as the bytes of a C initialiser. Usage: lua_bytecode FILE CHUNKNAME [strip] > bytes (strip: without the
   debug information, for measurements); exits 1 with a message. */
#include <lauxlib.h>
#include <lua.h>
#include <stdio.h>
#include <string.h>

/* lua_Writer: the chunk's bytes as "0x..," words, 16 a line */
static int write_bytes(lua_State *L, const void *p, size_t n, void *ud) {
  (void)L;
  size_t *count = ud;
  const unsigned char *b = p;
  for (size_t i = 0; i < n; i++, (*count)++) {
    if (printf("0x%02x,%s", b[i], *count % 16 == 15 ? "\n" : "") < 0) return 1;
  }
  return 0;
}

int main(int argc, char **argv) {
  if (argc < 3 || argc > 4 || (argc == 4 && strcmp(argv[3], "strip") != 0)) {
    fprintf(stderr, "usage: lua_bytecode FILE CHUNKNAME [strip]\n");
    return 1;
  }
  if (!strstr(lua_ident, LUA_RELEASE " ")) {   // the headers and the library of one Lua release
    fprintf(stderr, "lua_bytecode: the Lua headers are of %s, the library is not (%s)\n", LUA_RELEASE, lua_ident);
    return 1;
  }
  lua_State *L = luaL_newstate();
  if (!L) {
    fprintf(stderr, "lua_bytecode: out of memory\n");
    return 1;
  }
  FILE *f = fopen(argv[1], "rb");
  int st = f ? LUA_OK : LUA_ERRFILE;
  if (f) {
    static char buf[1 << 20];   // the library's largest file is some 40 kB
    size_t n = fread(buf, 1, sizeof(buf), f);
    if (ferror(f) || !feof(f)) st = LUA_ERRFILE;
    fclose(f);
    if (st == LUA_OK) st = luaL_loadbufferx(L, buf, n, argv[2], "t");
  }
  if (st != LUA_OK) {
    fprintf(stderr, "lua_bytecode: %s: %s\n", argv[1], st == LUA_ERRFILE ? "cannot read it whole (or over 1 MB)" : lua_tostring(L, -1));
    lua_close(L);
    return 1;
  }
  size_t count = 0;
  int bad = lua_dump(L, write_bytes, &count, argc == 4) != 0 || printf("\n") < 0 || fflush(stdout) != 0;
  lua_close(L);
  if (bad) fprintf(stderr, "lua_bytecode: %s: cannot write the bytecode\n", argv[1]);
  return bad;
}
