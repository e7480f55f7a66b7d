-- What a run means to the user: positions on the track (the `s` channel and sim.distance start at
-- `start`), running off the end of the track, irregularities faded in from the start of a run, rows
-- on the step grid, equilibrate and settle reports that say what happened, and statistics over the
-- whole simulation.
local T = {}

local function oscillator(gravity)
  local v = ferro.vehicle { name = "osc", gravity = gravity or 0 }
  local body = v:carbody { mass = 1000, inertia = { 1, 1, 1 }, h = 1 }
  v:connect(v.track, body, ferro.spring { k = { 0, 0, 1e6 }, c = { 0, 0, 1e3 } })
  return v
end

-- a carbody with two wheelsets 5 m ahead of and behind its CoG, all on track springs
local function two_axle()
  local v = ferro.vehicle { name = "wagon", gravity = 0 }
  local car = v:carbody { mass = 10000, inertia = { 1e4, 1e5, 1e5 }, h = 1.5 }
  for _, x in ipairs { 5, -5 } do
    local ws = car:wheelset { x = x, mass = 1000, inertia = { 500, 100, 500 }, r0 = 0.45 }
    v:connect(v.track, ws, ferro.spring { k = { 1e6, 1e6, 1e7 }, c = { 1e4, 1e4, 1e4 } })
    v:connect(car, ws, ferro.spring { at = { x, 0, -1 }, k = { 1e6, 1e6, 1e6 }, c = { 1e3, 1e3, 1e3 } })
  end
  return v
end

local function rows(path)
  local out, f = {}, assert(io.open(path))
  f:read("l")
  for l in f:lines() do
    local r = {}
    for x in l:gmatch("[^,]+") do r[#r + 1] = tonumber(x) end
    out[#out + 1] = r
  end
  f:close()
  return out
end

---------------------------------------------------------------- positions on the track

function T.s_and_distance_are_positions_on_the_track(t)
  local track = ferro.track { ferro.straight { length = 300 } }
  local sim = ferro.simulation { vehicle = oscillator(), track = track, speed = 10, start = 120 }
  t.equal(sim.distance, 120, "sim.distance is the start position before any run")
  t.equal(sim:get("s"), 120, "the s channel reads the start position")
  local file = t.tmpdir .. "/position.csv"
  sim:record { file = file, rate = 100, channels = { "1.z" } }
  local st = sim:run { distance = 10 }
  sim:close_record()
  t.equal(st.steps, 4000, "run{ distance = 10 } runs 10 m more (10 m at 10 m/s, dt = 2.5e-4 s)")
  t.near(sim.distance, 130, 1e-9, "sim.distance after 10 m: 130 m")
  t.near(sim.distance_run, 10, 1e-9, "sim.distance_run: 10 m")
  local r = rows(file)
  t.equal(r[1][2], 120, "first row: s = 120 m")
  t.near(r[#r][2], 130, 1e-9, "last row: s = 130 m")
  t.check(tostring(sim):find("s = 130 m", 1, true), "print(sim) shows the position: " .. tostring(sim))
  sim:reset()
  t.equal(sim.distance, 120, "reset: back at the start position")
end

---------------------------------------------------------------- off the end of the track

function T.running_past_the_end_is_an_error(t)
  local track = ferro.track { ferro.straight { length = 200 } }
  local sim = ferro.simulation { vehicle = two_axle(), track = track, speed = 10, start = 120 }
  local file = t.tmpdir .. "/off_track.csv"
  sim:record { file = file, every = 0.5, channels = { "1.z" } }
  sim:run { distance = 70 }           -- leading wheelset at 195 m: on the track
  t.near(sim.distance, 190, 1e-9, "a run that stays on the track ends normally")
  t.check_error(function() sim:run { distance = 100 } end,
                "ran past the end of the track %(s = 0 to 200 m, 200 m long%).*leading body 1%.0%.1 at s = 200[%d%.]* m")
  t.check_error(function() sim:run() end, "trailing body 1%.0%.2 at s = 190", "the message names the trailing body too")
  t.near(sim.distance, 195, 10 * 2.5e-4 + 1e-9, "stopped when the leading wheelset (5 m ahead) reached 200 m")
  local r = rows(file)
  t.check(#r >= 150 and r[#r][2] >= 194.5 and r[#r][2] <= 195 + 1e-6,
          string.format("the rows written so far are kept: %d rows, s = 120 to %.6g m", #r, r[#r][2]))
  t.near(r[#r][2] - r[1][2], 0.5 * (#r - 1), 1e-6, "one row every 0.5 m up to there")
end

function T.reversing_past_the_start_is_an_error(t)
  local track = ferro.track { ferro.straight { length = 200 } }
  local sim = ferro.simulation { vehicle = two_axle(), track = track, speed = -10, start = 20 }
  t.check_error(function() sim:run { time = 5 } end,
                "ran past the start of the track %(s = 0 to 200 m, 200 m long%).*trailing body 1%.0%.2 at s = %-[%d%.e%-]+ m")
  t.near(sim.distance, 5, 10 * 2.5e-4 + 1e-9, "stopped when the trailing wheelset reached s = 0")
end

function T.a_track_without_segments_has_no_end(t)
  local sim = ferro.simulation { vehicle = oscillator(), track = ferro.track {}, speed = 100, dt = 1e-3 }
  sim:run { distance = 2000 }
  t.near(sim.distance, 2000, 1e-6, "2 km on ferro.track{} (straight everywhere)")
end

---------------------------------------------------------------- irregularities fade in

local manchester
local function manchester_mh()
  manchester = manchester or ferro.model("manchester1", { contact = "multi-hertz" })
  return manchester
end

-- static wheel load of the Manchester coach: (32000 + 2*2615 + 4*1813) * 9.81 / 8
local Q0 = (32000 + 2 * 2615 + 4 * 1813) * 9.81 / 8

local function first_rows_on_psd(t, start, name)
  local track = ferro.track { gauge = 1.435, rail = ferro.profile.uic60 { incline = 1 / 40 },
    ferro.straight { length = 1000 },
    irregularities = ferro.irregularities.psd { spectrum = "ERRI-B176-low", seed = 1 } }
  local sim = ferro.simulation { vehicle = manchester_mh(), track = track, speed = 30, contact = "multi-hertz",
                                 start = start }
  local file = t.tmpdir .. "/fade_" .. name .. ".csv"
  local ch = {}
  for _, ws in ipairs { "1.1.1", "1.1.2", "1.2.1", "1.2.2" } do
    ch[#ch + 1] = ws .. ".L.Q"; ch[#ch + 1] = ws .. ".R.Q"
  end
  sim:record { file = file, rate = 1000, channels = ch }
  sim:run { distance = 3 }
  sim:close()
  local worst = 0
  for _, r in ipairs(rows(file)) do
    for k = 3, #r do worst = math.max(worst, math.abs(r[k] - Q0) / Q0) end
  end
  t.check(worst < 0.005, string.format("%s: the first 3 m stay within 0.5 %% of the static load %.0f N (worst %.2g)",
                                      name, Q0, worst))
  return sim
end

function T.irregularities_fade_in_from_the_start_of_a_run(t)
  first_rows_on_psd(t, 0, "start 0")
  first_rows_on_psd(t, 120, "start 120 (inside the irregularities)")
end

---------------------------------------------------------------- the recording grid

function T.rows_fall_on_the_step_grid(t)
  local sim = ferro.simulation { vehicle = oscillator(), dt = 2.5e-4 }
  local file = t.tmpdir .. "/grid.csv"
  sim:record { file = file, rate = 300, channels = { "1.z" } }
  local used = sim.recording
  t.equal(used.steps, 13, "rate = 300 Hz at dt = 2.5e-4 s: 13 steps a row")
  t.near(used.rate, 1 / (13 * 2.5e-4), 1e-9, "the rate used: 307.69 Hz")
  t.equal(used.requested, 300, "the rate asked for is kept")
  t.check(used.warning and used.warning:find("rate = 300 Hz", 1, true) and used.warning:find("307.692 Hz", 1, true),
          "a message says which rate is used: " .. tostring(used.warning))
  sim:run { time = 0.1 }
  sim:close_record()
  local r = rows(file)
  local worst = 0
  for k, row in ipairs(r) do worst = math.max(worst, math.abs(row[1] - (k - 1) * 13 * 2.5e-4)) end
  t.check(worst < 1e-12, "every row at t = k * 13 dt (worst offset " .. worst .. " s)")
  t.equal(#r, 31, "rows at 0 .. 30 x 3.25 ms in 0.1 s")

  sim:record { file = file, rate = 200 }
  t.equal(sim.recording.steps, 20, "rate = 200 Hz: 20 steps, kept as asked")
  t.equal(sim.recording.warning, nil, "no message when the step divides the interval")

  local s2 = ferro.simulation { vehicle = oscillator(), speed = 11, dt = 2.5e-4 }
  s2:record { file = file, every = 0.01, channels = { "1.z" } }
  t.equal(s2.recording.steps, 4, "every = 10 mm at 2.75 mm a step: 4 steps")
  t.near(s2.recording.every, 0.011, 1e-15, "the spacing used: 11 mm")
  s2:run { distance = 1.1 }
  s2:close()
  worst = 0
  local rs = rows(file)
  for k, row in ipairs(rs) do worst = math.max(worst, math.abs(row[2] - (k - 1) * 0.011)) end
  t.check(worst < 1e-9, "every row at s = k * 11 mm (worst " .. worst .. " m)")
  t.equal(#rs, 101, "101 rows over 1.1 m")
end

---------------------------------------------------------------- equilibrate and settle reports

function T.equilibrate_reports_the_real_residual(t)
  -- mass 1000 kg on k = 1e6 N/m, critical damping c = 2 sqrt(k m), gravity ramp g (1 - exp(-t/tau)):
  -- after the transient z = -m g / k + A exp(-t/tau), A = m g / (m/tau^2 - c/tau + k); the static
  -- imbalance m z'' + c z' and the kinetic energy at t = 1 s follow
  local m, k, g, tau = 1000, 1e6, 9.81, 0.2
  local c = 2 * math.sqrt(k * m)
  local A = m * g / (m / tau ^ 2 - c / tau + k)
  local e = math.exp(-1 / tau)
  local residual = math.abs(A * e * (m / tau ^ 2 - c / tau)) / (m * g)
  local kinetic = 0.5 * m * (A * e / tau) ^ 2
  local ok, err = pcall(function() oscillator(g):equilibrate { tmax = 1 } end)
  t.check(not ok, "equilibrate{ tmax = 1 } does not converge")
  local r, ke = tostring(err):match("residual ([%d.e+-]+) of the weight, kinetic energy ([%d.e+-]+) J")
  t.near_rel(tonumber(r) or 0, residual, 0.03, "the residual reported: " .. tostring(err))
  t.near_rel(tonumber(ke) or 0, kinetic, 0.03, "the kinetic energy reported")
  t.check(tostring(err):find("gravity", 1, true), "says that gravity was still rising")
end

function T.settle_that_does_not_converge_says_so(t)
  local sim = ferro.simulation { vehicle = oscillator(9.81), speed = 10 }
  sim:set { ["1.z"] = 0.01 }
  t.check_error(function() sim:settle { time = 0.01 } end,
                "settle did not converge in 0.01 s: kinetic energy [%d.e+-]+ J")
end

function T.settle_of_the_manual_converges(t)
  local track = ferro.track { gauge = 1.435, rail = ferro.profile.uic60 { incline = 1 / 40 },
    ferro.straight { length = 100 },
    ferro.transition { length = 50, radius = 150, cant = 0.15, shape = "bloss" },
    ferro.curve { length = 200, radius = 150, cant = 0.15 },
    rail_changes = { { s = 300, length = 20, rail = ferro.profile.uic60 { incline = 1 / 20 } } },
    irregularities = ferro.irregularities.psd { spectrum = "ERRI-B176-low", seed = 1 } }
  local sim = ferro.simulation { vehicle = manchester_mh(), track = track, speed = 11, contact = "multi-hertz",
                                 start = 120 }
  local r = sim:settle()                 -- as in the manual: at most 30 s
  t.check(r.converged, string.format("converged in %.3g s, kinetic energy %.3g J", r.time, r.kinetic))
  sim:run { time = 0.2 }
  t.check(math.abs(sim:get("1.1.1.dy")) < 0.01, "the run starts from the settled state: |1.1.1.dy| = "
          .. math.abs(sim:get("1.1.1.dy")) .. " m/s")
end

---------------------------------------------------------------- statistics and printing

function T.stats_cover_the_whole_simulation(t)
  local sim = ferro.simulation { vehicle = oscillator(), dt = 1e-3 }
  local last
  for _ = 1, 3 do last = sim:run { time = 1 } end
  t.equal(sim.stats.steps, 3000, "sim.stats.steps: all three runs")
  t.near(sim.stats.simulated, 3, 1e-9, "sim.stats.simulated: 3 s")
  t.equal(sim.stats.last.steps, 1000, "sim.stats.last: the last run")
  t.equal(last.steps, 1000, "run returns the statistics of that run")
  t.check(sim.stats.wall >= sim.stats.last.wall, "wall time adds up")
  sim:reset()
  t.equal(sim.stats.steps, 0, "reset starts a new count")
end

function T.print_a_speed_profile_simulation(t)
  local sim = ferro.simulation { vehicle = oscillator(), speed = { time = { 0, 10 }, v = { 0, 10 } } }
  local ok, s = pcall(tostring, sim)
  t.check(ok, "tostring works: " .. tostring(s))
  sim:run { time = 1 }
  s = tostring(sim)
  t.check(s:find("V = 1 m/s (profile)", 1, true), "shows the speed reached: " .. s)
end

return T
