-- The suite stands alone: with FERRO_DATA pointing at a folder that does not exist, the tests that read
-- reference data skip (TAP "ok N - ... # SKIP reason", the reason naming FERRO_DATA) instead of failing,
-- and the script that reads the data stops with a message naming FERRO_DATA.
local FERRO = os.getenv("FERRO") or "./ferro"
local BUILD = os.getenv("BUILD") or "build"

-- runs cmd with FERRO_DATA set to folder; returns its output (stdout and stderr) and whether it exited 0
local function run(cmd, folder)
  local p = assert(io.popen(string.format("FERRO_DATA='%s' %s 2>&1", folder, cmd)))
  local out = p:read("a")
  local ok = p:close()
  return out, ok == true
end

-- counts the TAP lines: passed (ok, not skipped), failed, skipped, skips whose reason names FERRO_DATA
local function tally(out)
  local pass, fail, skip, named = 0, 0, 0, 0
  for line in out:gmatch("[^\n]+") do
    if line:match("^not ok ") then fail = fail + 1
    elseif line:match("^ok ") then
      local reason = line:match("# SKIP (.*)$")
      if reason then
        skip = skip + 1
        if reason:find("FERRO_DATA", 1, true) then named = named + 1 end
      else pass = pass + 1 end
    end
  end
  return pass, fail, skip, named
end

local function skips_cleanly(t, name, cmd)
  local out, ok = run(cmd, t.tmpdir .. "/no_such_data_folder")
  local pass, fail, skip, named = tally(out)
  t.check(ok, name .. " exits 0 without the reference data")
  t.equal(fail, 0, name .. ": no failed check without the data")
  t.check(skip > 0, name .. ": the checks that need the data are skipped (" .. skip .. ")")
  t.equal(named, skip, name .. ": every skip names FERRO_DATA")
  t.check(out:find(string.format("\n%d passed, 0 failed, %d skipped\n", pass, skip), 1, true) ~= nil,
          name .. ": closing line 'N passed, N failed, N skipped'")
  if fail > 0 or not ok then print("#   " .. out:sub(1, 2000):gsub("\n", "\n#   ")) end
  return pass
end

local T = {}

for _, name in ipairs { "test_profile", "test_conicity", "test_contact_geometry" } do
  T["c_" .. name .. "_skips_without_data"] = function(t)
    local pass = skips_cleanly(t, name, BUILD .. "/tests/" .. name)
    t.check(pass > 0, name .. ": the checks that need no data still run")
  end
end

T.lua_contact_benchmark_skips_without_data = function(t)
  skips_cleanly(t, "test_contact_benchmark", FERRO .. " tests/lua/runner.lua tests/lua/test_contact_benchmark.lua")
end

-- a test that skips after some checks keeps them, and the runner's closing line counts both
T.runner_skip_after_checks = function(t)
  local file = t.tmpdir .. "/skip_fixture.lua"
  local f = assert(io.open(file, "w"))
  f:write([[return {
  a = function(t) t.check(true, "first"); t.skip("no reason at all"); t.check(false, "never reached") end,
  b = function(t) t.data("nowhere/at_all.txt"); t.check(false, "never reached") end,
  c = function(t) t.check(true, "second") end }]])
  f:close()
  local out, ok = run(FERRO .. " tests/lua/runner.lua " .. file, t.tmpdir .. "/no_such_data_folder")
  local pass, fail, skip, named = tally(out)
  t.check(ok, "exits 0")
  t.equal(pass, 2, "two checks passed")
  t.equal(fail, 0, "none failed")
  t.equal(skip, 2, "two skips")
  t.equal(named, 1, "the missing data file's skip names FERRO_DATA")
  t.check(out:find("# SKIP no reason at all", 1, true) ~= nil, "t.skip's reason in the TAP line")
  t.check(out:find("nowhere/at_all.txt", 1, true) ~= nil, "t.data's skip names the file")
  t.check(out:find("\n2 passed, 0 failed, 2 skipped\n", 1, true) ~= nil, "closing line")
end

-- t.data gives the file under FERRO_DATA when it is there
T.data_follows_FERRO_DATA = function(t)
  local dir = t.tmpdir .. "/fake_data"
  os.execute("mkdir -p '" .. dir .. "/sub'")
  local f = assert(io.open(dir .. "/sub/x.txt", "w")); f:write("1\n"); f:close()
  local file = t.tmpdir .. "/data_fixture.lua"
  f = assert(io.open(file, "w"))
  f:write([[return { a = function(t) t.equal(t.data("sub/x.txt"), os.getenv("FERRO_DATA") .. "/sub/x.txt", "path") end }]])
  f:close()
  local out, ok = run(FERRO .. " tests/lua/runner.lua " .. file, dir)
  t.check(ok and out:find("\n1 passed, 0 failed, 0 skipped\n", 1, true) ~= nil, "t.data finds the file under FERRO_DATA")
end

T.validate_a22_script_names_FERRO_DATA = function(t)
  local out, ok = run(FERRO .. " scripts/validate_a22.lua", t.tmpdir .. "/no_such_data_folder")
  t.check(not ok, "the script stops without the reference data")
  t.check(out:find("FERRO_DATA", 1, true) ~= nil, "its message names FERRO_DATA: " .. out:gsub("\n.*", ""))
  t.check(out:find("A22_CONTACT_left.txt", 1, true) ~= nil, "and the file it needs")
  t.check(out:find("stack traceback", 1, true) == nil, "a message, not a traceback")
end

return T
