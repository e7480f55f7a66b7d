-- Write errors, closing and signals: a recorder on a full device or past a file size limit raises an
-- error naming the file and the rows really in it; sim:close frees the engine's memory and later
-- calls fail; SIGTERM during a run writes the recorded rows out before the process ends.
local files = dofile("tests/lua/files.lua")
local T = {}

local FERRO = os.getenv("FERRO") or "./ferro"

local function oscillator()
  local v = ferro.vehicle { name = "osc", gravity = 0 }
  local body = v:carbody { mass = 1000, inertia = { 1, 1, 1 }, h = 1 }
  v:connect(v.track, body, ferro.spring { k = { 0, 0, 1e6 } })
  return v
end

local function lines(path)
  local out = {}
  for l in io.lines(path) do out[#out + 1] = l end
  return out
end

local read_all = files.read   -- the whole file, or nil

local write_script = files.write

function T.record_on_a_full_device(t)
  local sim = ferro.simulation { vehicle = oscillator(), dt = 1e-4 }
  t.check_error(function() sim:record { file = "/dev/full", rate = 1000, channels = { "1.z" } } end,
                "'/dev/full'.*No space left on device", "the header cannot be written: the file is named")
  sim:close()
end

-- a file size limit of 64 blocks (ulimit -f; SIGXFSZ ignored so the write fails with EFBIG): a
-- 20 s run at 1000 rows a second stops with an error naming the file and the rows in it
function T.record_past_a_size_limit(t)
  local file, script = t.tmpdir .. "/limit.csv", t.tmpdir .. "/limit.lua"
  os.remove(file)
  write_script(script, string.format([[
local v = ferro.vehicle { name = "osc", gravity = 0 }
local b = v:carbody { mass = 1000, inertia = { 1, 1, 1 }, h = 1 }
v:connect(v.track, b, ferro.spring { k = { 0, 0, 1e6 } })
local sim = ferro.simulation { vehicle = v, dt = 1e-3 }
sim:record { file = %q, rate = 1000, channels = { "1.z" } }
local ok, err = pcall(sim.run, sim, { time = 20 })
print("RUN", ok, err)
print("ROWS", sim.stats.rows)
print("CLOSE", pcall(sim.close, sim))
]], file))
  local p = assert(io.popen(string.format("trap '' XFSZ; ulimit -f 64; '%s' '%s' 2>&1", FERRO, script)))
  local out = p:read("a")
  p:close()
  t.check(out:find("RUN\tfalse", 1, true), "the run fails", out)
  t.check(out:find(file, 1, true) and out:find("File too large", 1, true), "the message names the file and the cause", out)
  local rows = tonumber(out:match("ROWS\t(%d+)"))
  local said = tonumber(out:match("holds the header and (%d+) complete rows"))
  local content = read_all(file) or ""
  local n = #lines(file) - 1
  t.check(rows and rows > 0 and rows < 20001, "stats.rows counts the rows in the file, not the 20001 asked", tostring(rows))
  t.equal(rows, n, "stats.rows = rows in the file")
  t.equal(said, n, "the message gives the rows in the file")
  t.check(content:sub(-1) == "\n", "the file ends with a complete row")
  t.check(out:find("CLOSE\tfalse", 1, true) == nil or out:find("CLOSE\tfalse.*" .. file:gsub("%p", "%%%0")),
          "close after the failure names the file if it fails", out)
end

-- the contact tables and the irregularities exported to a full device: an error naming the file
function T.exports_on_a_full_device(t)
  local g = ferro.contact_geometry { wheel = ferro.profile.cone { conicity = 0.05, r0 = 0.46 },
                                     rail = ferro.profile.uic60 { incline = 1 / 40 }, dy_max = 0.005 }
  t.check_error(function() g:export("/dev/full") end, "export: .*'/dev/full'.*No space left on device",
                "geo:export says the write failed")
  local tr = ferro.track { ferro.straight { length = 300 },
    irregularities = ferro.irregularities.psd { spectrum = "ERRI-B176-low", seed = 11, band = { 2, 80 } } }
  t.check_error(function() tr:export_irregularities("/dev/full") end, "/dev/full.*No space left on device",
                "export_irregularities says the write failed")
end

function T.close_frees_the_state(t)
  local v = oscillator()
  local base = ferro.core.state_bytes()
  local sim = ferro.simulation { vehicle = v, dt = 1e-4 }
  local one = ferro.core.state_bytes() - base
  t.check(one > 0, "an open simulation holds its state", tostring(one))
  sim:close()
  t.equal(ferro.core.state_bytes(), base, "close frees it at once")
  t.check_error(function() sim:run { time = 0.01 } end, "the simulation was closed", "a run after close fails")
  t.check_error(function() sim:get "1.z" end, "the simulation was closed", "a get after close fails")
  for _ = 1, 200 do
    local s = ferro.simulation { vehicle = v, dt = 1e-4 }
    s:run { time = 1e-3 }
    s:close()
  end
  t.equal(ferro.core.state_bytes(), base, "200 simulations made and closed hold nothing")
end

-- SIGTERM while a run records: the process waits for the rows, then ends by the signal; rows reach
-- the file at least once a second of wall time, so the file has rows long before 1 MiB is buffered
function T.sigterm_writes_the_rows(t)
  local file, script = t.tmpdir .. "/term.csv", t.tmpdir .. "/term.lua"
  os.remove(file)
  write_script(script, string.format([[
local v = ferro.vehicle { name = "osc", gravity = 0 }
local b = v:carbody { mass = 1000, inertia = { 1, 1, 1 }, h = 1 }
v:connect(v.track, b, ferro.spring { k = { 0, 0, 1e6 } })
local sim = ferro.simulation { vehicle = v, dt = 1e-4 }
sim:record { file = %q, rate = 50, channels = { "1.z" } }
sim:run { time = 1e7, progress = false }
print("CONTINUED")
]], file))
  local sh = string.format([[
'%s' '%s' > '%s.log' 2>&1 & pid=$!
i=0
while [ $i -lt 600 ]; do
  n=$(wc -l 2>/dev/null < '%s' || echo 0)
  [ "$n" -ge 3 ] && break
  sleep 0.1; i=$((i + 1))
done
kill -TERM $pid; wait $pid 2>/dev/null; echo "status $?"]], FERRO, script, file, file)
  local p = assert(io.popen(sh))
  local out = p:read("a")
  p:close()
  local log = read_all(file .. ".log") or ""
  t.check(out:find("status 143", 1, true), "the process ends by SIGTERM (status 128 + 15)", out .. log)
  t.check(not log:find("CONTINUED", 1, true), "the script does not go on", log)
  local rows = lines(file)
  local content = read_all(file) or ""
  t.check(#rows >= 3, "rows reached the file while the run went on", tostring(#rows))
  t.check(content:sub(-1) == "\n", "the file ends with a complete row")
  local t_said = tonumber(log:match("terminated by signal 15 at t = ([%d.e+-]+) s"))
  local t_last = tonumber((rows[#rows] or ""):match("^([^,]+)"))
  t.check(t_said and t_last and t_said - t_last < 0.02 + 1e-9 and t_said >= t_last,
          "the last row is the last sample before the signal (rows every 0.02 s)", log)
end

-- a track table reaching 66 000 km (found by the track-table fuzzer) took longer than its time limit
-- to build; tracks are bounded at 10 000 km (longer than any line run in one simulation)
function T.tracks_longer_than_10000_km_are_refused(t)
  t.check_error(function() ferro.track { ferro.straight { length = 6.6e7 } } end, "longer than 1e%+07 m",
                "a 66 000 km straight is refused, with the bound named")
  local ok = pcall(ferro.track, { ferro.straight { length = 9e6 } })
  t.check(ok, "a 9 000 km straight is built")
end

return T
