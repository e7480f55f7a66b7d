-- Series in Lua: a recorded run read back (ferro.read, sim:series) against the analytic motion of a
-- mass on a spring; slicing by time and distance; statistics and percentiles against their
-- definitions; arithmetic; a Butterworth filter and a weighting on a sine against their closed-form
-- gains; sliding means by hand; Welch's PSD integrating to the mean square; writing back to CSV.
local T = {}

local function oscillator(k)
  local v = ferro.vehicle { name = "osc", gravity = 0 }
  local body = v:carbody { mass = 1000, inertia = { 1, 1, 1 }, h = 1 }
  v:connect(v.track, body, ferro.spring { k = { 0, 0, k }, c = { 0, 0, 0 } })
  return v
end

function T.sim_series_is_the_recorded_motion(t)
  local k, z0 = 1e6, 0.01
  local sim = ferro.simulation { vehicle = oscillator(k), dt = 1e-4, speed = 2 }
  sim:set { ["1.z"] = z0 }
  sim:record { file = t.tmpdir .. "/series_osc.csv", rate = 1000, channels = { "1.z", "1.dz" } }
  sim:run { time = 2 * math.pi * math.sqrt(1000 / k) * 10 }   -- ten periods
  local z = sim:series("1.z")                                    -- read back while the file is open
  t.equal(#z, sim.stats.rows, "one value a recorded row")
  t.equal(z.name, "1.z", "name")
  t.equal(z.unit, "m", "unit from the header")
  t.near(z[1], z0, 1e-12, "first value is the initial position")
  t.near(z:max(), z0, 1e-6, "amplitude")
  t.near(z:min(), -z0, 1e-6, "amplitude below")
  t.near(z:rms(), z0 / math.sqrt(2), 2e-5 * z0, "rms of a cosine over whole periods")
  t.near(z:mean(), 0, 2e-4 * z0, "mean over whole periods")
  -- the median of a cosine over whole periods is 0, its 75th percentile z0 cos(pi/4)... of |cos|
  t.near(z:percentile(50), 0, 5e-3 * z0, "median")
  t.near(z:abs():percentile(50), z0 * math.cos(math.pi / 4), 5e-3 * z0, "median of |z| = z0 cos(45 deg)")
  local dz = sim:series("1.dz")
  t.near(dz:max(), z0 * math.sqrt(k / 1000), 1e-3 * z0 * math.sqrt(k / 1000), "velocity amplitude z0 omega")
  local part = z:slice_time(0.05, 0.1)
  t.near(part:times()[1], 0.05, 1e-12, "slice starts at its time")
  t.near(part:times()[#part], 0.1, 1e-12, "slice ends at its time, included")
  t.equal(#part, 51, "51 rows from 0.05 to 0.1 s at 1 kHz")
  local byd = z:slice_distance(0.1, 0.2)   -- 2 m/s: 0.05 to 0.1 s
  t.near(byd:times()[1], 0.05, 1e-9, "slice by distance: the rows of its time")
  t.equal(#byd, 51, "slice by distance: as many rows")
  sim:run { time = 0.1 }
  t.equal(#sim:series("1.z"), sim.stats.rows, "read again after more rows")
  sim:close()
  t.equal(#sim:series("1.z"), sim.stats.rows, "still readable after close")
  t.check_error(function() sim:series("2.z") end, "no channel '2.z'.*it has: time, s, 1.z, 1.dz")
end

function T.read_any_csv_and_write_back(t)
  local path = t.tmpdir .. "/series_any.csv"
  local f = assert(io.open(path, "w"))
  f:write("time,s,force [kN]\n0,0,1\n0.5,1,4\n1,2,-2\n1.5,3,5\n")
  f:close()
  local r = ferro.read(path)
  local names, units = r:names()
  t.equal(table.concat(names, ","), "time,s,force", "names")
  t.equal(units[3], "kN", "unit")
  t.equal(r:rows(), 4, "rows")
  local s = r:series("force")
  t.equal(table.concat(s:values(), ","), "1.0,4.0,-2.0,5.0", "values as a Lua list")
  t.equal(table.concat(s:distances(), ","), "0.0,1.0,2.0,3.0", "distances")
  local st = s:stats()
  t.near(st.mean, 2, 1e-15, "mean"); t.near(st.rms, math.sqrt(46 / 4), 1e-15, "rms")
  t.near(st.std, math.sqrt((1 + 4 + 16 + 9) / 4), 1e-15, "std")
  t.near(s:percentile(25), -2 + 0.75 * 3, 1e-15, "25th percentile, linear between order statistics")
  local twice = (s + s) * 0.5 - s
  t.near(twice:rms(), 0, 0, "arithmetic: (s + s) / 2 - s = 0")
  local out = t.tmpdir .. "/series_back.csv"
  s:slice_time(0.5, 1):write(out)
  local back = ferro.read(out)
  t.equal(back:rows(), 2, "written slice has its rows")
  t.equal(table.concat(back:series("force"):values(), ","), "4.0,-2.0", "and its values")
  t.equal(select(2, back:names())[3], "kN", "and its unit")
  t.check_error(function() ferro.read(t.tmpdir .. "/no_such.csv") end, "cannot open")
  local bad = t.tmpdir .. "/series_bad.csv"
  f = assert(io.open(bad, "w")); f:write("a,b\n1,2\n3,oops\n"); f:close()
  t.check_error(function() ferro.read(bad) end, "line 3, column 2 %('b'%): expected a number")
end

local function sine(n, fs, f, A)
  local x, tt = {}, {}
  for i = 1, n do tt[i] = (i - 1) / fs; x[i] = A * math.sin(2 * math.pi * f * tt[i]) end
  return ferro.series(x, { time = tt, name = "x", unit = "m/s2" })
end

function T.bad_input_named(t)
  local s = ferro.series({ 1, 2, 3 }, { time = { 0, 0.1, 0.2 } })
  t.equal(#ferro.series({ 1, 2 }), 2, "a series from a list alone")
  t.check_error(function() return s + ferro.series({ 1, 2 }) end, "has 3 samples, 'value' 2")
  t.check_error(function() return s:percentile(120) end, "p must lie in %[0, 100%], got 120")
  t.check_error(function() return s:slice_distance(0, 1) end, "no distance column")
  t.check_error(function() return s:weight("Wx") end, "unknown weighting 'Wx'")
  t.check_error(function() return s:lowpass(2, { ordr = 3 }) end, "unknown field 'ordr'")
  t.check_error(function() return s:psd { nseg = 1024 } end, "field 'nseg' must lie in %[2, 3%]")
  t.check_error(function() return ferro.series({ 1, "x" }) end, "value 2 is not a number")
  t.equal(s[4], nil, "past the end: nil")
end

function T.filters_on_a_sine(t)
  local fs, f, fc, A = 500, 30, 20, 1.5
  local x = sine(5000, fs, f, A)
  local y = x:lowpass(fc, { order = 3 }):slice_time(5, 10)
  local ratio = math.tan(math.pi * f / fs) / math.tan(math.pi * fc / fs)
  local gain = 1 / math.sqrt(1 + ratio ^ 6)
  t.near(y:rms(), A * gain / math.sqrt(2), 1e-6 * A, "Butterworth order 3 low-pass gain at 30 Hz")
  local z = x:lowpass(fc, { order = 3, zero_phase = true }):slice_time(3, 7 - 0.5 / fs)   -- whole periods
  t.near(z:rms(), A * gain ^ 2 / math.sqrt(2), 1e-6 * A, "forwards-backwards: gain squared")
  local w = sine(20000, fs, 2, A):weight("Wd"):slice_time(20, 40)
  t.near_rel(w:rms(), A * ferro.core.weight_gain("Wd", 2) / math.sqrt(2), 1e-3, "Wd on a 2 Hz sine")
  t.near(ferro.core.weight_gain("Wd", 2), 0.8902, 1e-4, "Wd tabulated gain at 2 Hz")
  t.check_error(function() x:lowpass(300) end, "cut%-off must lie in")
  local uneven = ferro.series({ 1, 2, 3, 4 }, { time = { 0, 1, 3, 4 } })
  t.check_error(function() uneven:lowpass(0.1) end, "not evenly spaced in time")
end

function T.sliding_and_resampling_by_hand(t)
  local x, s = {}, {}
  for i = 1, 41 do s[i] = (i - 1) * 0.25; x[i] = (i - 1) % 2 == 0 and 2 or 0 end   -- 2, 0, 2, 0 every 0.25 m
  local y = ferro.series(x, { s = s, name = "Y", unit = "N" })
  local m = y:sliding_mean(2, 0.5)
  -- a 2 m window holds 9 samples starting and ending on an even one: 5 twos, 4 zeros -> 10/9
  t.equal(#m, 17, "windows of 2 m every 0.5 m over 10 m")
  t.near(m[1], 10 / 9, 1e-12, "first window")
  t.near(m:distances()[1], 1, 1e-12, "centred at 1 m")
  t.near(m:max(), 10 / 9, 1e-12, "every window the same")
  local r = y:sliding_rms(2, 0.5)
  t.near(r[1], math.sqrt(5 * 4 / 9), 1e-12, "sliding rms")
  local rs = y:resample(0.125)
  t.equal(#rs, 81, "resampled every 0.125 m")
  t.near(rs[2], 1, 1e-12, "linear between samples")
end

function T.psd_integrates_to_the_mean_square(t)
  local fs, n, x = 200, 4096, {}
  local seed = 7
  for i = 1, n do seed = (seed * 1103515245 + 12345) % 2147483648; x[i] = seed / 2147483648 - 0.5 end
  local tt = {}
  for i = 1, n do tt[i] = (i - 1) / fs end
  local s = ferro.series(x, { time = tt })
  local p = s:psd { nseg = n, window = "boxcar", detrend = false }
  local sum = 0
  for k = 1, #p.psd do sum = sum + p.psd[k] * fs / n end
  t.near_rel(sum, s:rms() ^ 2, 1e-12, "Parseval")
  t.near(p.f[2], fs / n, 1e-12, "frequency step fs / nseg")
  local A, f0 = 2, 25   -- on a bin of 256-sample segments: A^2/2 in the spectrum
  local q = sine(n, fs, f0, A):psd { nseg = 256 }
  local tot = 0
  for k = 1, #q.psd do tot = tot + q.psd[k] * q.fs / 256 end
  t.near_rel(tot, A * A / 2, 1e-9, "a sine's power A^2/2")
end

return T
