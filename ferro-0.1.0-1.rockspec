-- luarocks make ferro-0.1.0-1.rockspec [--tree DIR]: builds ferro with its Makefile and installs the
-- module ferro.so, the Lua library lua/ferro, the models and the ferro binary into a Lua tree.
rockspec_format = "3.0"
package = "ferro"
version = "0.1.0-1"
source = { url = "git+https://example.invalid/ferro.git", tag = "v0.1.0" }
description = {
  summary = "Railway vehicle dynamics: a C core driven from Lua 5.4",
  detailed = "Vehicles as Lua scripts, compiled to flat C arrays, equilibrated and run on real wheel-rail contact.",
  license = "see the repository",
}
dependencies = { "lua >= 5.4, < 5.5" }
build = {
  type = "make",
  build_target = "all",
  build_variables = { LUA_INCDIR = "$(LUA_INCDIR)" },
  install_target = "install",
  install_variables = { PREFIX = "$(PREFIX)", BINDIR = "$(BINDIR)", LIBDIR = "$(LIBDIR)", LUADIR = "$(LUADIR)" },
}
