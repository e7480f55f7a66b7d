-- The embedded Lua library (scripts/embed_lua.sh): loaded from the bytecode made at build time, with
-- its file names and lines kept (errors still point at the user's line), and the same library when
-- loaded from its sources (FERRO_LUA_SOURCE, or a Lua of another release).
local T = {}
local FERRO = ferro.core.realpath(os.getenv("FERRO") or "./ferro")

local function sh(s) return "'" .. tostring(s):gsub("'", "'\\''") .. "'" end

local function capture(cmd)
  local p = io.popen(cmd .. " 2>&1")
  local out = p:read("a")
  p:close()
  return (out:gsub("%s+$", ""))
end

-- the line of lua/ferro/<file> where text first appears
local function line_of(file, text)
  local n = 0
  for line in io.lines("lua/ferro/" .. file) do
    n = n + 1
    if line:find(text, 1, true) then return n end
  end
end

function T.every_module_loaded_from_bytecode(t)
  local forms = require "ferro.embedded"
  local n, bytecode = 0, 0
  for _, form in pairs(forms) do
    n = n + 1
    if form == "bytecode" then bytecode = bytecode + 1 end
  end
  local files = 0
  for _ in io.popen("ls lua/ferro/*.lua"):lines() do files = files + 1 end
  t.equal(n, files, "every file of lua/ferro is embedded and loaded at start")
  t.equal(bytecode, n, "each of them from its bytecode (nothing compiled at start)")
end

function T.bytecode_keeps_file_names_and_lines(t)
  local info = debug.getinfo(ferro.load, "SL")
  t.equal(info.source, "@lua/ferro/init.lua", "a library function names its file")
  t.equal(info.linedefined, line_of("init.lua", "function ferro.load("), "and the line it starts on")
  t.check(next(info.activelines) ~= nil, "its lines are known (the debug information is kept)")
  -- util.fail finds the user's line by the library's file names: an error points at this file
  local ok, err = pcall(function() ferro.vehicle { name = "v", bogus = 1 } end)
  t.check(not ok and err:find("^tests/lua/test_embed%.lua:%d+: ") ~= nil, "a DSL error points at the user's line: " .. tostring(err))
  local ok2, err2 = pcall(ferro.util.serialise, print)
  t.equal(not ok2 and tostring(err2):match("^(lua/ferro/util%.lua:%d+):"), "lua/ferro/util.lua:" .. line_of("util.lua", "cannot serialise a"),
          "an error inside the library names its file and line: " .. tostring(err2))
end

-- a mass on a spring, 0.1 s from z0 = 10 mm, in a ferro started with the library from its bytecode
-- and from its sources: the same z, within the symplectic Euler bound of z0 cos(w t)
local OSC = [[
local v = ferro.vehicle { name = "osc", gravity = 0 }
local body = v:carbody { mass = 500, inertia = { 1, 1, 1 }, h = 1 }
v:connect(v.track, body, ferro.spring { k = { 0, 0, 1e6 } })
local sim = ferro.simulation { vehicle = v, dt = 5e-5 }
sim:set { ["1.z"] = 0.01 }
sim:run { time = 0.1, progress = false }
local forms = {}
for _, f in pairs(require "ferro.embedded") do forms[f] = true end
print(string.format("%.17g", sim:get("1.z")), forms.bytecode and "bytecode" or "", forms.source and "source" or "")
]]

function T.source_fallback_is_the_same_library(t)
  ferro.core.mkdir(t.tmpdir)
  local file = ferro.core.realpath(t.tmpdir) .. "/embed_osc.lua"
  local f = io.open(file, "w"); f:write(OSC); f:close()
  local from_code = capture(sh(FERRO) .. " " .. sh(file))
  local from_src = capture("FERRO_LUA_SOURCE=1 " .. sh(FERRO) .. " " .. sh(file))
  local z1, form1 = from_code:match("^(%S+)%s+(%S*)")
  local z2 = from_src:match("^(%S+)")
  t.equal(form1, "bytecode", "by default the library is the bytecode: " .. from_code)
  t.check(from_src:find("source") ~= nil and not from_src:find("bytecode"), "FERRO_LUA_SOURCE=1: the sources alone: " .. from_src)
  t.equal(z1, z2, "the same z from both")
  local w = math.sqrt(1e6 / 500)
  local z = tonumber(z1)
  t.check(z and math.abs(z - 0.01 * math.cos(w * 0.1)) <= 1.05 * 0.01 * w * 5e-5 / 2,
          "z(0.1 s) within 1.05 z0 w dt / 2 of z0 cos(w t): " .. tostring(z1))
end

return T
