-- Runs one Lua test file inside the ferro binary: the file returns a table of named test
-- functions; each gets a fresh `t` with near/check/check_error helpers, t.data (a reference data file,
-- or a skip when it is absent) and t.skip. Every assertion is one TAP line; a test function that
-- asserts nothing (and does not skip) fails. Prints a closing "N passed, N failed, N skipped" line.
local path = arg[1]
local chunk = assert(loadfile(path))
local tests = chunk()
local names = {}
for name in pairs(tests) do names[#names + 1] = name end
table.sort(names)

local pass, fail, skipped, n = 0, 0, 0, 0
local current

local function report(ok, what, detail)
  n = n + 1
  if ok then pass = pass + 1; print(string.format("ok %d - %s: %s", n, current, what))
  else
    fail = fail + 1
    print(string.format("not ok %d - %s: %s", n, current, what))
    if detail then print("#   " .. detail:gsub("\n", "\n#   ")) end
  end
  return ok
end

local function where()
  local info = debug.getinfo(3, "Sl")
  return info and (info.short_src .. ":" .. info.currentline) or "?"
end

local t = {}
function t.check(cond, what) return report(cond and true or false, what or where()) end
function t.near(a, b, tol, what)
  local ok = type(a) == "number" and type(b) == "number" and math.abs(a - b) <= tol
  return report(ok, what or where(), string.format("got %.10g, expected %.10g, tolerance %.3g", tonumber(a) or 0/0, tonumber(b) or 0/0, tol))
end
function t.near_rel(a, b, rel, what)
  local ok = type(a) == "number" and type(b) == "number" and math.abs(a - b) <= rel * math.abs(b)
  return report(ok, what or where(), string.format("got %.10g, expected %.10g, relative tolerance %.3g", tonumber(a) or 0/0, tonumber(b) or 0/0, rel))
end
-- f must raise an error whose message matches pattern (plain find when plain is true)
function t.check_error(f, pattern, what, plain)
  local ok, err = pcall(f)
  local msg = tostring(err)
  local matched = not ok and msg:find(pattern, 1, plain) ~= nil
  return report(matched, what or ("error matching '" .. pattern .. "' at " .. where()),
                ok and "no error raised" or ("message: " .. msg))
end
function t.equal(a, b, what)
  return report(a == b, what or where(), string.format("got %s, expected %s", tostring(a), tostring(b)))
end
t.tmpdir = os.getenv("FERRO_TMP") or "build/test-output"

-- t.skip(reason) ends the test function here, reported as TAP "ok N - name # SKIP reason" (checks already
-- made keep their results)
local skip_mt = { __tostring = function(s) return "skip: " .. s.reason end }
function t.skip(reason) error(setmetatable({ reason = tostring(reason) }, skip_mt), 0) end
local function is_skip(e) return getmetatable(e) == skip_mt end

-- the reference data folder: $FERRO_DATA, else $FERRO_SHARED/data (the older variable), else
-- ../shared/data (beside the checkout: the tests run from the checkout's root)
local function data_root()
  local d, s = os.getenv("FERRO_DATA"), os.getenv("FERRO_SHARED")
  if d and d ~= "" then return d end
  return (s and s ~= "" and s or "../shared") .. "/data"
end
t.data_root = data_root()
-- t.data(rel): the path of reference data file rel; skips the test when it cannot be read
function t.data(rel)
  local path = t.data_root .. "/" .. rel
  local f = io.open(path, "r")
  if not f then t.skip("reference data " .. path .. " not found (set FERRO_DATA to the reference data folder)") end
  f:close()
  return path
end

for _, name in ipairs(names) do
  current = name
  local before = n
  local ok, err = xpcall(tests[name], function(e) return is_skip(e) and e or debug.traceback(e) end, t)
  if not ok and is_skip(err) then
    n = n + 1; skipped = skipped + 1
    print(string.format("ok %d - %s # SKIP %s", n, current, (err.reason:gsub("\n", " "))))
  elseif not ok then report(false, "raised an error", tostring(err))
  elseif n == before then report(false, "checks nothing", "a test function must assert what it tests (t.check, t.near, ...)") end
end
print("1.." .. n)
print(string.format("%d passed, %d failed, %d skipped", pass, fail, skipped))
os.exit(fail == 0 and 0 or 1)
