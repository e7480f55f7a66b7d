-- The derailment stop: Nadal's limit, wheel lift against the indentation of the static wheel, the
-- Nadal limit exceeded over 2 m of running (against the recorded Y/Q), flange climb, each reported as
-- a derailment (wheel, place, criterion), never as a divergence, with the output up to there kept.
local T = {}

local R0 = 0.46

local function rail() return ferro.profile.uic60 { incline = 1 / 40 } end

-- a lone S1002 wheelset held longitudinally (and in yaw, kpsi) by springs to the track
local function wheelset(track, kpsi)
  local v = ferro.vehicle { name = "ws" }
  local ws = v:wheelset { mass = 1500, inertia = { 800, 100, 800 }, r0 = R0, wheel = ferro.profile.s1002() }
  v:connect(v.track, ws, ferro.spring { at = { 0, 0, R0 }, k = { 1e5, 0, 0 }, kr = { 0, 0, kpsi or 0 } })
  v:equilibrate { contact = "multi-hertz", track = track }
  return v
end

-- Nadal: (tan d - mu) / (1 + mu tan d); 70 degrees and mu = 0.36: (2.74748 - 0.36) / (1 + 0.98909) = 1.20028
function T.nadal_limit(t)
  t.near(ferro.core.nadal_limit(math.rad(70), 0.36), 2.387477 / 1.989093, 1e-5, "Nadal limit at 70 deg, mu 0.36")
  t.near(ferro.core.nadal_limit(math.rad(45), 0), 1, 1e-12, "45 deg without friction: Y/Q = 1")
end

-- a wheelset lifted 8 mm off its rails: both wheels clear by 8 mm less the static indentation (the
-- wheel was sunk into the rail by it at equilibrium): a lift of 8 mm beyond 5 mm stops the first step
function T.wheel_lift_is_the_clearance_above_the_rail(t)
  local track = ferro.track { gauge = 1.435, rail = rail(), ferro.straight { length = 500 } }
  local v = wheelset(track)
  local sim = ferro.simulation { vehicle = v, track = track, speed = 10, contact = "multi-hertz", derailment = true }
  local pen = sim:get("0.0.1.L.pen")
  t.check(pen > 0 and pen < 1e-3, "static indentation " .. pen .. " m")
  sim:set { ["0.0.1.z"] = sim:get("0.0.1.z") + 0.008 }
  local ok, err = pcall(sim.run, sim, { time = 1, progress = false })
  t.check(not ok and tostring(err):find("derailed: left wheel of wheelset 0.0.1", 1, true), "reported as a derailment: " .. tostring(err))
  t.check(not tostring(err):find("diverged"), "not as a divergence")
  local d = sim.derailment
  t.equal(d and d.criterion, "wheel lift", "criterion named")
  t.near(d.value, 0.008 - pen, 5e-6, "lift = 8 mm less the static indentation (within 5 um: the step's fall, the tables)")
  t.near(d.time, sim.dt, 1e-12, "at the first step")
  -- 3 mm is below the limit: the wheelset falls back onto its rails and runs on
  local sim2 = ferro.simulation { vehicle = v, track = track, speed = 10, contact = "multi-hertz", derailment = true }
  sim2:set { ["0.0.1.z"] = sim2:get("0.0.1.z") + 0.003 }
  local ok2, err2 = pcall(sim2.run, sim2, { time = 0.5, progress = false })
  t.check(ok2, "3 mm of lift runs on: " .. tostring(err2))
  -- the cone model's clearance over its string: 8 mm up, less its static indentation Q / k_vertical
  local vc = ferro.vehicle { name = "cone" }
  local wc = vc:wheelset { mass = 1500, inertia = { 800, 100, 800 }, r0 = R0 }
  vc:connect(vc.track, wc, ferro.spring { at = { 0, 0, R0 }, k = { 1e5, 0, 0 } })
  vc:equilibrate { contact = "cone", contact_options = { conicity = 0.1 } }
  local sc = ferro.simulation { vehicle = vc, speed = 10, contact = "cone", contact_options = { conicity = 0.1 }, derailment = { lift = 0.005 } }
  local pc = sc:get("0.0.1.L.pen")
  sc:set { ["0.0.1.z"] = sc:get("0.0.1.z") + 0.008 }
  pcall(sc.run, sc, { time = 1, progress = false })
  t.near(sc.derailment and sc.derailment.value or 0, 0.008 - pc, 5e-6, "cone: lift = 8 mm less its indentation")
end

-- in a 200 m curve without cant at 25 m/s the outer (right) wheel flanges at Y/Q ~ 0.46; with the limit
-- set at 0.4 the run stops 2 m after Y/Q last rose above it, as the recorded Y/Q shows
function T.nadal_limit_exceeded_over_2_m(t)
  local track = ferro.track { gauge = 1.435, rail = rail(), ferro.straight { length = 20 },
    ferro.transition { length = 30, radius = 200, cant = 0 }, ferro.curve { length = 2000, radius = 200, cant = 0 } }
  local v = wheelset(track, 2e6)
  local sim = ferro.simulation { vehicle = v, track = track, speed = 25, contact = "multi-hertz", creep = "polach",
                                 derailment = { nadal = 0.4, lift = false } }
  local file = t.tmpdir .. "/nadal.csv"
  sim:record { file = file, every = 0.025, channels = { "0.0.1.R.YQ" } }
  local ok, err = pcall(sim.run, sim, { distance = 200, progress = false })
  t.check(not ok and tostring(err):find("derailed: right wheel", 1, true) and tostring(err):find("Nadal limit", 1, true)
          and tostring(err):find(file, 1, true), "a Nadal derailment of the right wheel, output kept: " .. tostring(err))
  local d = sim.derailment
  t.equal(d and d.side, "R", "the outer wheel")
  t.check(d and d.value > 0.4 and d.limit == 0.4, "Y/Q above the limit")
  local last_below, last_s = nil, nil
  for line in io.lines(file) do
    local s, yq = line:match("^[^,]+,([^,]+),([^,]+)")
    s, yq = tonumber(s), tonumber(yq)
    if s then
      if yq <= 0.4 then last_below = s end
      last_s = s
    end
  end
  t.check(last_below ~= nil and last_s > last_below, "rows above the limit before the stop")
  t.near(d.s - last_below, 2, 0.03, string.format("stop %.3f m after Y/Q last rose above 0.4 (rows every 0.025 m)", d.s - last_below))
  t.near(last_s, d.s, 0.026, "the rows go up to the derailment")
end

-- a wheelset pushed sideways through a lateral spring by a heavy body drifting at 0.1 m/s (a lateral
-- force growing by 100 kN/s) runs into its left flange and then tips over it (the right wheel lifts):
-- a climb limit of 5.5 mm on the left wheel's shift over its rail stops it in flange contact, the
-- defaults stop it at the right wheel's lift; without the criteria the same run goes on, no divergence
local function pushed_wheelset(track)
  local v = ferro.vehicle { name = "pushed" }
  local car = v:carbody { mass = 1e5, inertia = { 1e7, 1e7, 1e7 }, h = 1 }
  v:connect(v.track, car, ferro.spring { k = { 1e6, 0, 1e8 }, kr = { 1e9, 1e9, 1e9 } })
  local ws = car:wheelset { x = 0, mass = 1500, inertia = { 800, 100, 800 }, r0 = R0, wheel = ferro.profile.s1002() }
  v:connect(car, ws, ferro.spring { k = { 1e6, 1e6, 0 } })
  v:equilibrate { contact = "multi-hertz", track = track }
  return v
end

function T.flange_climb_reported(t)
  local track = ferro.track { gauge = 1.435, rail = rail(), ferro.straight { length = 500 } }
  local v = pushed_wheelset(track)
  local function sim_of(derailment)
    local sim = ferro.simulation { vehicle = v, track = track, speed = 5, contact = "multi-hertz", creep = "polach",
                                   mu = 0.5, derailment = derailment }
    sim:set { ["1.dy"] = 0.1 }
    return sim
  end
  local sim = sim_of { climb = 0.0055, lift = false, nadal = false }
  local ok, err = pcall(sim.run, sim, { time = 1.5, progress = false })
  local d = sim.derailment
  t.check(not ok and d and d.criterion == "flange climb" and d.side == "L", "flange climb of the left wheel: " .. tostring(err))
  t.check(d and d.value > 0.0055 and d.value < 0.0056, "shift just past 5.5 mm: " .. tostring(d and d.value))
  t.check(sim:get("1.0.1.L.delta") > 0.1, "the left wheel is on its flange (contact angle " .. sim:get("1.0.1.L.delta") .. " rad)")
  local lifted = sim_of(true)         -- the defaults: the right wheel lifts off first
  pcall(lifted.run, lifted, { time = 1.5, progress = false })
  t.check(lifted.derailment and lifted.derailment.criterion == "wheel lift" and lifted.derailment.side == "R",
          "with the defaults the right wheel's lift stops it first")
  local free = sim_of(nil)
  local ok2, err2 = pcall(free.run, free, { time = 1.5, progress = false })
  t.check(ok2, "without criteria the run goes on: " .. tostring(err2))
  t.check_error(function() ferro.simulation { vehicle = v, track = track, speed = 30, derailment = true } end,
                "needs a wheel%-rail contact", "criteria without a contact refused")
  t.check_error(function() ferro.simulation { vehicle = v, track = track, speed = 30, contact = "multi-hertz",
                                              derailment = { nadal = { angle = 95 } } } end, "below 90 degrees", "flange angle checked")
end

return T
