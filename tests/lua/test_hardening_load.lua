-- Loading and compiling models from untrusted files: a saved model is data only (no code runs,
-- no file is opened unless allowed), every field is checked as the DSL checks it, with the file
-- and the field named; the compiler checks every count and index; saving never leaves a truncated model.
local T = {}

local function base_vehicle()
  local v = ferro.vehicle { name = "hardening" }
  local car = v:carbody { mass = 30000, inertia = { 5e4, 1e6, 1e6 }, h = 1.8 }
  local bog = car:bogie { x = 9, mass = 2600, inertia = { 1700, 1500, 3000 }, h = 0.6 }
  local ws = bog:wheelset { x = 1.2, mass = 1800, inertia = { 1100, 100, 1100 }, r0 = 0.46,
                            wheel = ferro.profile.s1002() }
  v:connect(bog, ws, ferro.spring { at = { 0, 1, 0 }, k = { 1e6, 1e6, 1e6 } }, { mirror = "y" })
  local s = v:connect(car, bog, ferro.table_spring { dir = { 0, 0, 1 }, table = { { 0, 0 }, { 0.1, 1e5 } } })
  v:connect(car, bog, ferro.friction { dir = { 1, 0, 0 }, ks = 1e6, mu = 0.3, load_from = s, at = { 0, 1, 0 } })
  v:connect(car, bog, ferro.bumpstop { dir = { 0, 1, 0 }, gap = 0.01, k = 1e6 })
  v:connect(v.track, ws, ferro.spring { at = { 0, 0.75, 0 }, k = { 1e7, 1e7, 1e7 } }, { mirror = "y" })
  return v
end

-- a carbody on four springs to the track (it equilibrates)
local function simple_vehicle()
  local v = ferro.vehicle { name = "simple" }
  local car = v:carbody { mass = 30000, inertia = { 5e4, 1e6, 1e6 }, h = 1.8 }
  v:connect(v.track, car, ferro.spring { at = { 5, 1, -1 }, k = { 1e6, 1e6, 1e6 } }, { mirror = "xy" })
  return v
end

local function read(path)
  local f = assert(io.open(path, "rb"))
  local s = f:read("a")
  f:close()
  return s
end

local function write(path, text)
  local f = assert(io.open(path, "wb"))
  f:write(text)
  f:close()
end

-- the saved text of the base vehicle, with a plain replacement of `from` by `to` (must occur)
local function mutated(t, name, from, to)
  local path = t.tmpdir .. "/hard_base.model"
  base_vehicle():save(path)
  local text = read(path)
  local i, j = text:find(from, 1, true)
  assert(i, "pattern not in the saved model: " .. from)
  local out = t.tmpdir .. "/hard_" .. name .. ".model"
  write(out, text:sub(1, i - 1) .. to .. text:sub(j + 1))
  return out
end

local function spec_of(v)
  local s = v:spec()
  return s
end

---------------------------------------------------------------- 1: the compiler checks counts and indices

function T.compiler_checks_table_point_counts(t)
  local s = spec_of(base_vehicle())
  local par = s.conns[3].par                 -- the table spring: ntab at offset FE_TAB_NTAB
  par[5] = 20
  t.check_error(function() ferro.core.compile(s) end, "table_spring/1%-1%.1.*points", "20 table points rejected by the compiler")
  par[5] = 2.5
  t.check_error(function() ferro.core.compile(s) end, "table_spring/1%-1%.1", "a fractional point count rejected")
  s = spec_of(base_vehicle())
  s.conns[5].par[5] = 1e300                  -- the bump stop's count
  t.check_error(function() ferro.core.compile(s) end, "bumpstop/1%-1%.1", "1e300 bump stop points rejected")
  s = spec_of(base_vehicle())
  s.conns[4].par[8] = 99                     -- the friction's load component
  t.check_error(function() ferro.core.compile(s) end, "friction/1%-1%.1.*load", "load component 99 rejected")
  s = spec_of(base_vehicle())
  s.conns[4].load = -1                       -- gain 1 and no loading connection
  t.check_error(function() ferro.core.compile(s) end, "friction/1%-1%.1.*load", "a gain with no loading connection rejected")
end

function T.compiler_checks_parents_and_integers(t)
  local s = spec_of(base_vehicle())
  s.bodies[3].parent = 0                     -- the bogie under the track
  t.check_error(function() ferro.core.compile(s) end, "body 1%.1: parent", "the track as a bogie's parent")
  s = spec_of(base_vehicle())
  s.bodies[2].parent = 2                     -- the carbody under its own bogie (a cycle)
  t.check_error(function() ferro.core.compile(s) end, "body 1: parent", "a carbody with a parent")
  s = spec_of(base_vehicle())
  s.bodies[4].parent = 1                     -- a wheelset of the carbody is fine
  t.check(pcall(ferro.core.compile, s), "a wheelset may hang from a carbody")
  s = spec_of(base_vehicle())
  s.bodies[3].ijk = { 1, 1e300, 0 }
  t.check_error(function() ferro.core.compile(s) end, "ijk", "ijk = 1e300 rejected, not cast")
  s = spec_of(base_vehicle())
  s.option = { max_disp = 0 / 0 }
  t.check_error(function() ferro.core.compile(s) end, "max_disp", "max_disp = NaN rejected")
  s.option = { dt = 1e300 }
  t.check_error(function() ferro.core.compile(s) end, "'dt'", "dt = 1e300 rejected")
end

---------------------------------------------------------------- 2: names are strings, kept alive

function T.numeric_names_are_rejected(t)
  local s = spec_of(base_vehicle())
  s.bodies[2].name = 1
  t.check_error(function() ferro.core.compile(s) end, "field 'name' must be a string", "a numeric body name")
  s = spec_of(base_vehicle())
  s.conns[1].name = 12
  t.check_error(function() ferro.core.compile(s) end, "field 'name' must be a string", "a numeric connection name")
  local path = mutated(t, "numname", 'name = "1.1",', "name = 11,")
  t.check_error(function() ferro.load(path) end, "hard_numname.model.*name", "ferro.load: a numeric body name")
end

-- names handed out by __index functions are fresh strings: the compiler must keep them alive
function T.names_from_metamethods_stay_alive(t)
  local s = spec_of(base_vehicle())
  for i, b in ipairs(s.bodies) do
    local n = b.name
    b.name = nil
    setmetatable(b, { __index = function(_, k) if k == "name" then collectgarbage(); return n .. "" end end })
  end
  for _, c in ipairs(s.conns) do
    local n = c.name
    c.name = nil
    setmetatable(c, { __index = function(_, k) if k == "name" then collectgarbage(); return (n .. "x"):sub(1, -2) end end })
  end
  local ok, m = pcall(ferro.core.compile, s)
  t.check(ok, "compiled: " .. tostring(m))
  if ok then
    local names = m:array("names")
    t.check(names:find("table_spring/1-1.1", 1, true) ~= nil, "the connection names are copied intact")
    t.check(names:find("1.1.1", 1, true) ~= nil, "the body names are copied intact")
  end
end

---------------------------------------------------------------- 3: saving

function T.save_failure_leaves_the_old_model(t)
  local path = t.tmpdir .. "/hard_keep.model"
  base_vehicle():save(path)
  local before = read(path)
  local ferro_bin = os.getenv("FERRO") or "./ferro"
  local script = t.tmpdir .. "/hard_save.lua"
  -- a big vehicle whose text cannot fit in 4 blocks of 512 bytes
  write(script, [[
local v = ferro.vehicle { name = "big" }
for i = 1, 40 do v:carbody { mass = 1e4, inertia = { 1, 1, 1 }, h = 1, x = 30 * i } end
local ok, err = pcall(v.save, v, arg[1])
io.stderr:write(tostring(err), "\n")
os.exit(ok and 0 or 3)
]])
  local log = t.tmpdir .. "/hard_save.log"
  local cmd = string.format("trap '' XFSZ; ulimit -f 4; %s %s %s 2> %s", ferro_bin, script, path, log)
  local ok, how, code = os.execute(cmd)
  t.equal(code, 3, "the save raises an error when the disk refuses the bytes")
  t.check(read(log):find("hard_keep.model", 1, true) ~= nil, "the error names the file: " .. read(log))
  t.equal(read(path), before, "the model saved before is left whole")
  local leftovers = io.popen("ls " .. t.tmpdir .. " | grep -c 'hard_keep.model.tmp' ; true"):read("a")
  t.equal(tonumber(leftovers), 0, "no temporary file is left behind")
end

function T.save_errors_name_the_file(t)
  local v = base_vehicle()
  t.check_error(function() v:save("/nonexistent-dir/x.model") end, "/nonexistent%-dir/x%.model", "a missing folder")
  t.check_error(function() v:save(t.tmpdir) end, "directory", "a folder as the model file")
  t.check_error(function() v:save("/dev/full") end, "/dev/full", "a device as the model file")
  local f = io.open("/dev/full", "rb")
  t.check(f ~= nil, "/dev/full is still there")
  if f then f:close() end
end

---------------------------------------------------------------- 4: data only

function T.model_files_run_no_code(t)
  local cases = {
    { "strfind", 'name = "hardening",', 'name = ("a"):rep(30) .. "b",' },
    { "call", 'name = "hardening",', 'name = string.rep("x", 1e9),' },
    { "func", 'name = "hardening",', 'name = (function() while true do end end)(),' },
    { "global", 'name = "hardening",', 'name = _G,' },
    { "concat", 'name = "hardening",', 'name = "a" .. "b",' },
  }
  for _, c in ipairs(cases) do
    local path = mutated(t, c[1], c[2], c[3])
    t.check_error(function() ferro.load(path) end, "hard_" .. c[1] .. "%.model:%d+:", c[1] .. ": rejected at its line")
  end
  local path = t.tmpdir .. "/hard_loop.model"
  write(path, "while true do end\n")
  t.check_error(function() ferro.load(path) end, "hard_loop.model:1:", "a loop is not data")
end

function T.model_files_open_no_file_unless_allowed(t)
  local path = mutated(t, "zero", 'builtin = "s1002",', 'file = "/dev/zero", kind = "wheel",')
  t.check_error(function() ferro.load(path) end, "hard_zero.model.*allow_files", "a profile file is refused")
  local prof = t.tmpdir .. "/hard_wheel.txt"
  local pts = {}
  for i = 0, 40 do local y = -0.07 + i * 0.0035; pts[#pts + 1] = string.format("%.6f %.6f", y, 0.0005 * y) end
  write(prof, table.concat(pts, "\n") .. "\n")
  path = mutated(t, "prof", 'builtin = "s1002",', string.format('file = %q, kind = "wheel",', prof))
  local ok, v = pcall(ferro.load, path, { allow_files = true })
  t.check(ok, "allow_files = true reads the profile: " .. tostring(v))
  t.check_error(function() ferro.load(path, { allow = true }) end, "unknown field 'allow'", "load options are checked")
end

function T.data_reader_reads_what_save_writes(t)
  local v = ferro.vehicle { name = "q\"uote\\ \n\t\1\127 \226\130\172" }
  v:carbody { mass = 1e4, inertia = { 1, 1, 1 }, h = 1 }
  v.option = { gravity = 9.81, dt = 2.5e-4 }
  v.equilibrium = { qpos0 = { 0, 0, 0, 0, 0, 0, 1e-300, -0.0, 1 / 3, -1e300, 2 ^ 53, 0.1 }, d0 = {}, f0 = {}, rail0 = {} }
  local path = t.tmpdir .. "/hard_rt.model"
  v:save(path)
  local ok, w = pcall(ferro.load, path)
  t.check(ok, "loaded: " .. tostring(w))
  if not ok then return end
  t.equal(w.name, v.name, "the name with quotes, escapes, controls and UTF-8")
  for i = 7, 12 do t.equal(w.equilibrium.qpos0[i], v.equilibrium.qpos0[i], "qpos0[" .. i .. "] bit for bit") end
end

---------------------------------------------------------------- 5: the DSL's checks on load

function T.load_checks_every_field(t)
  local cases = {
    { "stiff", "k = {1000000, 1000000, 1000000},", 'k = "stiff",', "k" },
    { "short", "k = {1000000, 1000000, 1000000},", "k = {1},", "k" },
    { "negk", "k = {1000000, 1000000, 1000000},", "k = {-1, 0, 0},", "k%[1%]" },
    { "load99", "load_from = 3,", "load_from = 99,", "load_from" },
    { "nomass", "mass = 30000,", "", "mass" },
    { "strmass", "mass = 30000,", 'mass = "heavy",', "mass" },
    { "dupname", 'name = "1.1",', 'name = "1",', "name" },
    { "trackparent", "parent = 1,\n      x = 9,", "parent = 0,\n      x = 9,", "parent" },
    { "badkind", 'kind = "bumpstop",', 'kind = "nope",', "kind" },
    { "body99", "a = 2,", "a = 99,", "a" },
    { "table20", "{0.10000000000000001, 100000},", string.rep("{0.1, 1},", 20), "table" },
    { "extra", "ks = 1000000,", "ks = 1000000, bogus = 1,", "bogus" },
    { "nanat", "at = {0, 1, 0},", "at = {0/0, 1, 0},", "at%[1%]" },
    { "sides", 'sides = "both",', 'sides = 7,', "sides" },
  }
  for _, c in ipairs(cases) do
    local path = mutated(t, c[1], c[2], c[3])
    t.check_error(function() ferro.load(path) end, "hard_" .. c[1] .. "%.model.*" .. c[4],
                  c[1] .. ": error names the file and the field")
  end
end

function T.load_checks_options_and_equilibrium(t)
  local v = simple_vehicle()
  v:equilibrate()
  local path = t.tmpdir .. "/hard_eq.model"
  v:save(path)
  local text = read(path)
  local function variant(name, from, to)
    local out = t.tmpdir .. "/hard_" .. name .. ".model"
    local i, j = text:find(from, 1, true)
    assert(i, from)
    write(out, text:sub(1, i - 1) .. to .. text:sub(j + 1))
    return out
  end
  local p = variant("eqlen", "qpos0 = {", "qpos0 = {1, ")
  t.check_error(function() ferro.load(p) end, "hard_eqlen%.model.*qpos0", "a wrong-length equilibrium array")
  p = variant("eqnan", "qpos0 = {", "qpos0 = {0/0, ")
  t.check_error(function() ferro.load(p) end, "hard_eqnan%.model.*qpos0", "a NaN in the equilibrium")
  p = variant("opt", 'format = "ferro-model",', 'format = "ferro-model",\n  option = { max_disp = 0/0 },')
  t.check_error(function() ferro.load(p) end, "hard_opt%.model.*max_disp", "max_disp = NaN")
  p = variant("optdt", 'format = "ferro-model",', 'format = "ferro-model",\n  option = { dt = 1e300 },')
  t.check_error(function() ferro.load(p) end, "hard_optdt%.model.*dt", "dt = 1e300")
  local ok, w = pcall(ferro.load, path)
  t.check(ok, "the intact file loads: " .. tostring(w))
end

---------------------------------------------------------------- 9: extreme values

function T.extreme_run_values_are_rejected(t)
  local v = base_vehicle()
  t.check_error(function() ferro.simulation { vehicle = v, dt = 1e300 } end, "'dt'", "dt = 1e300")
  t.check_error(function() ferro.simulation { vehicle = v, speed = 1e300 } end, "'speed'", "speed = 1e300")
  t.check_error(function() ferro.simulation { vehicle = v, start = 1e308 } end, "'start'", "start = 1e308")
  v = simple_vehicle()
  t.check_error(function() v:equilibrate { tau = 0 / 0 } end, "'tau'", "equilibrate tau = NaN")
  t.check_error(function() v:equilibrate { tmax = 1e300 } end, "'tmax'", "equilibrate tmax = 1e300")
end

---------------------------------------------------------------- 11: messages

function T.clear_messages(t)
  t.check_error(function() ferro.load(t.tmpdir) end, "directory", "ferro.load of a folder")
  t.check_error(function() ferro.load("/dev/zero") end, "/dev/zero.*larger than", "ferro.load of /dev/zero")
  local v = base_vehicle()
  t.check_error(function() ferro.simulation { vehicle = v, dt = "0.001" } end, "'dt' must be a number, got the string \"0.001\"",
                "dt given as a string", true)
  local w = ferro.vehicle { name = "esc\27[2J" }
  local car = w:carbody { mass = 1e4, inertia = { 1, 1, 1 }, h = 1 }
  w:connect(w.track, car, ferro.spring { k = { 1, 1, 1 } }, { name = "bell\7" })
  local text = tostring(w)
  t.check(not text:find("[%c]", 1) or not text:gsub("\n", ""):find("%c"), "no control character printed: " .. text:gsub("%c", "?"))
  t.check(text:find("bell\\7", 1, true) ~= nil, "the control character is shown escaped")
  t.check_error(function()
    ferro.simulation { vehicle = base_vehicle(), contact = "multi-hertz", track = ferro.track {},
                       contact_options = { E = "steel" } }
  end, "contact_options: field 'E'", "contact option E named")
end

return T
