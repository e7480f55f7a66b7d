-- The limits ferro enforces on sizes an input sets (profile widths and points, body and connection
-- counts, irregularity lengths and samples, table rows, recorder channels): each is a clear error
-- naming the field or file and the limit, raised before the cost is paid.
local T = {}

local function write(path, text)
  local f = assert(io.open(path, "wb"))
  f:write(text)
  f:close()
end

-- a wheel-like point file: n points from y0 to y1 [m], a shallow tread z = 0.05 y
local function profile_file(t, name, y0, y1, n, zf)
  local lines = {}
  for i = 0, n - 1 do
    local y = y0 + (y1 - y0) * i / (n - 1)
    lines[#lines + 1] = string.format("%.9g %.9g", y, zf and zf(y) or 0.05 * y)
  end
  local path = t.tmpdir .. "/limits_" .. name .. ".txt"
  write(path, table.concat(lines, "\n") .. "\n")
  return path
end

---------------------------------------------------------------- profiles

function T.profile_128_m_wide_refused(t)
  -- a profile in mm read as metres: -64 .. 64 m (its contact geometry took 97 s to build)
  local path = profile_file(t, "wide", -64, 64, 129)
  t.check_error(function() ferro.profile.load(path, { kind = "wheel" }) end,
                "limits_wide.txt: 128 m wide .*at most 1 m", "128 m wide wheel profile")
  -- the same points in mm are a 128 mm profile
  local p = ferro.profile.load(path, { kind = "wheel", unit = "mm" })
  t.check(p ~= nil, "the same file read in mm loads")
end

function T.profile_plus_minus_1000_m_refused(t)
  -- five points at +-1000 m (past 300 s at 630 MB before)
  local path = profile_file(t, "pm1000", -1000, 1000, 5)
  t.check_error(function() ferro.profile.load(path, { kind = "rail" }) end,
                "limits_pm1000.txt: 2000 m wide .*at most 1 m",
                "+-1000 m profile")
  local tall = profile_file(t, "tall", -0.05, 0.05, 11, function(y) return y > 0 and 1000 or 0 end)
  t.check_error(function() ferro.profile.load(tall, { kind = "rail" }) end,
                "limits_tall.txt: point 7 %(y = 0.01 m, z = 1000 m%) is more than 2 m", "1000 m high point")
end

function T.profile_point_count_bounded(t)
  -- 100 001 points in 0.1 m: more than the reader takes, named with the line where it stops
  local path = profile_file(t, "many", -0.05, 0.05, 100001)
  t.check_error(function() ferro.profile.load(path, { kind = "wheel" }) end,
                "limits_many.txt:100001: more than 100000 points", "point count")
end

---------------------------------------------------------------- bodies and connections

function T.body_and_connection_counts_bounded(t)
  local lim = ferro.core.limits()
  t.equal(lim.bodies, 100000, "bodies besides the track")
  t.equal(lim.connections, 1000000, "connections")
  -- a spec whose lists claim 1e9 entries: refused before 1e9 body records are allocated
  local huge = setmetatable({}, { __len = function() return 1000000000 end })
  t.check_error(function() ferro.core.compile { bodies = huge, conns = {} } end,
                "field 'bodies' has 1000000000 entries, at most 100001", "1e9 bodies")
  t.check_error(function() ferro.core.compile { bodies = {}, conns = huge } end,
                "field 'conns' has 1000000000 entries, at most 1000000", "1e9 connections")
end

---------------------------------------------------------------- irregularities and tracks

function T.irregularity_band_and_samples_bounded(t)
  -- a band to 1e12 m looped for ever doubling the FFT grid; 2000 km at 0.25 m is 8e6 samples
  t.check_error(function() ferro.irregularities.psd { spectrum = "FRA4", band = { 3, 1e12 } } end,
                "field 'band' = {3, 1e%+12}: the longest wavelength is at most 1000 m", "band to 1e12 m")
  t.check_error(function()
    ferro.track { ferro.straight { length = 300 },
                  irregularities = ferro.irregularities.psd { spectrum = "FRA4", length = 2e6 } }
  end, "length 2e%+06 m at ds = 0.25 m is 8e%+06 samples, at most 4000000", "2000 km of irregularities")
  local tr = ferro.track { ferro.straight { length = 300 },
                           irregularities = ferro.irregularities.psd { spectrum = "FRA4", band = { 3, 1000 } } }
  t.check(tr:info().length == 300, "a band to 1000 m builds")
end

function T.track_abscissa_finite(t)
  local tr = ferro.track { ferro.straight { length = 100 } }
  t.check_error(function() tr:xy(0 / 0) end, "track:xy: expected an abscissa s in m", "xy(NaN)")
  t.check_error(function() tr:z(1 / 0) end, "track:z: expected an abscissa s in m", "z(inf)")
  local X = tr:xy(1e12)   -- far beyond the end: the straight continued
  t.near(X / 1e12, 1, 1e-9, "xy(1e12) on the straight's extension")
end

---------------------------------------------------------------- contact geometry tables

function T.geometry_reach_and_step_bounded(t)
  local w, r = ferro.profile.s1002(), ferro.profile.uic60 { incline = 1 / 40 }
  -- dy_max / ddy sets the table size, converted to an int: 1e300 or 1e-300 made it undefined
  t.check_error(function() ferro.contact_geometry { wheel = w, rail = r, dy_max = 1e300 } end,
                "field 'dy_max' = .* m must be > 0 and below 1 m", "dy_max = 1e300")
  t.check_error(function() ferro.contact_geometry { wheel = w, rail = r, ddy = 1e-300 } end,
                "ddy = 1e%-300 m, expected dy_max / 10000 = 2e%-06 m to dy_max = 0.02 m", "ddy = 1e-300")
end

---------------------------------------------------------------- model files

function T.model_file_read_in_pieces(t)
  -- a model file is read up to 256 MB; reading it with one f:read(256 MB) reserved the whole
  -- buffer for every file, however small (the peak virtual size grew by 256 MB per load).
  -- Measured in a fresh process, whose peak no earlier test has raised.
  if not io.open("/proc/self/status", "r") then t.skip("no /proc/self/status") end
  local path = t.tmpdir .. "/limits_small.model"
  local v = ferro.vehicle { name = "small" }
  local car = v:carbody { mass = 30000, inertia = { 5e4, 1e6, 1e6 }, h = 1.8 }
  v:connect(v.track, car, ferro.spring { at = { 5, 1, -1 }, k = { 1e6, 1e6, 1e6 } }, { mirror = "xy" })
  v:save(path)
  local script = t.tmpdir .. "/limits_vmpeak.lua"
  local f = assert(io.open(script, "w"))
  f:write([[
local function peak() return tonumber(io.open("/proc/self/status"):read("a"):match("VmPeak:%s*(%d+)")) end
local before = peak()
local v = ferro.load(arg[1])
print(#v.bodies, peak() - before)
]])
  f:close()
  local p = assert(io.popen(string.format("'%s' '%s' '%s'", os.getenv("FERRO") or "./ferro", script, path)))
  local nb, grew = p:read("n", "n")
  p:close()
  t.check(nb == #v.bodies, "the model loads")
  t.check(grew and grew < 64 * 1024, string.format("the peak virtual size grew by %.1f MB (before: 256 MB)", (grew or 0) / 1024))
end

---------------------------------------------------------------- recorder

function T.recorder_channels_bounded(t)
  local v = ferro.vehicle { name = "rec" }
  local car = v:carbody { mass = 30000, inertia = { 5e4, 1e6, 1e6 }, h = 1.8 }
  v:connect(v.track, car, ferro.spring { at = { 5, 1, -1 }, k = { 1e6, 1e6, 1e6 } }, { mirror = "xy" })
  local sim = ferro.simulation { vehicle = v, dt = 1e-3 }
  local names = {}
  for i = 1, 1000000 do names[i] = "x" end   -- after time and s: 1 000 002 channels
  t.check_error(function() sim:record { file = t.tmpdir .. "/limits_rec.csv", rate = 100, channels = names } end,
                "record: 1000002 channels, at most 1000000", "a million channels")
  -- a rate of 1e-300 Hz is an interval of 1e300 s: its step count overflowed a long long before
  t.check_error(function() sim:record { file = t.tmpdir .. "/limits_rec.csv", rate = 1e-300 } end,
                "the sampling interval must be at most 1e%+09 %(s or m%), got 1e%+300", "rate = 1e-300 Hz")
  sim:close()
end

return T
