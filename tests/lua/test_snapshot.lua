-- Snapshots, the speed channel and speed ramps: snapshot -> restore -> run repeats the uninterrupted
-- run bit for bit (contact sub-steps, co-running rail masses, dry-friction states), a snapshot of
-- another model is refused, and a ramp of the running speed follows V(t) = V0 + (V1 - V0) t / T.
local H = dofile("tests/lua/track_dynamics.lua")

local T = {}

-- every DOF and rate of every body, and the given extra channels
local function state_of(sim, extra)
  local out = {}
  for _, b in ipairs(sim.vehicle.bodies) do
    if b.level > 0 then
      for _, q in ipairs { "x", "y", "z", "phi", "chi", "psi" } do
        out[#out + 1] = sim:get(b.name .. "." .. q)
        out[#out + 1] = sim:get(b.name .. ".d" .. q)
      end
    end
  end
  for _, name in ipairs(extra or {}) do out[#out + 1] = sim:get(name) end
  out[#out + 1] = sim.time
  out[#out + 1] = sim.distance
  return out
end

local function identical(a, b)
  if #a ~= #b then return false, "lengths differ" end
  for i = 1, #a do
    if a[i] ~= b[i] then return false, string.format("value %d: %.17g vs %.17g", i, a[i], b[i]) end
  end
  return true
end

local function check_repeat(t, sim, kick, t1, t2, extra, what)
  sim:set(kick)
  sim:run { time = t1, progress = false }
  local snap = sim:snapshot()
  sim:run { time = t2, progress = false }
  local straight = state_of(sim, extra)
  sim:run { time = t2, progress = false }             -- moved on further: the snapshot is apart from it
  sim:restore(snap)
  t.near(sim.time, snap:info(), 0, what .. ": time back at the snapshot's")
  sim:run { time = t2, progress = false }
  local again = state_of(sim, extra)
  local ok, why = identical(straight, again)
  t.check(ok, what .. ": restore and run repeat the uninterrupted run bit for bit" .. (why and (" (" .. why .. ")") or ""))
end

-- the Manchester vehicle 1 on S1002 / 60E1 with co-running rail masses, kicked: contact sub-steps,
-- implicit creep, rail-mass states all repeat exactly
function T.restore_repeats_the_run_with_contact_and_rail_masses(t)
  local track = ferro.track { gauge = 1.435, rail = H.rail(), ferro.straight { length = 2000 },
                              rail_support = { k = { 50e6, 100e6, 5e6 } } }
  local v = ferro.model("manchester1", { contact = "multi-hertz", equilibrate = false })
  v:equilibrate { contact = "multi-hertz", track = track }
  local sim = ferro.simulation { vehicle = v, track = track, speed = 30, contact = "multi-hertz", creep = "polach" }
  check_repeat(t, sim, { ["1.1.1.y"] = 0.004 }, 0.3, 0.4, { "1.1.1.L.N", "1.1.1.L.rail_y", "1.2.2.R.xi", "speed" },
               "Manchester on rail masses")
  t.check(sim.stats.min_substep > 0, "the kick called for contact sub-steps")
end

-- the Y25 wagon: Lenoir dry friction dampers (internal stick-slip states) and side bearers
function T.restore_repeats_the_run_with_friction_states(t)
  local v = ferro.model("y25wagon")
  local sim = ferro.simulation { vehicle = v, speed = 20 }
  check_repeat(t, sim, { ["1.1.1.y"] = 0.002, ["1.dphi"] = 0.02 }, 0.25, 0.25, { "lenoir/1.1.1-1.1/L.Fz" }, "Y25 friction")
end

function T.snapshot_of_another_model_is_refused(t)
  local a = ferro.simulation { vehicle = ferro.model("y25wagon"), speed = 20 }
  local b = ferro.simulation { vehicle = H.vehicle(), speed = 20 }
  local snap = a:snapshot()
  t.check_error(function() b:restore(snap) end, "snapshot was taken of another model", "another vehicle's snapshot refused")
  local laden = ferro.simulation { vehicle = ferro.model("y25wagon", { laden = false }), speed = 20 }
  t.check_error(function() laden:restore(snap) end, "other parameters or equilibrium",
                "the same vehicle with other parameters refused, and said so")
  t.check_error(function() a:restore({}) end, "expected a snapshot", "a table is not a snapshot")
  local c = ferro.simulation { vehicle = ferro.model("y25wagon"), speed = 20 }   -- the same model built again
  c:restore(snap)
  t.equal(c.time, 0, "the same model compiled again takes it")
end

-- a ramp from 40 to 10 m/s over 3 s: the speed channel follows the straight line, the distance run is
-- its integral (V0 + V1) T / 2 to the step, and the speed holds at 10 m/s afterwards
function T.speed_ramp_and_speed_channel(t)
  local v = ferro.vehicle { name = "mass" }
  local b = v:carbody { mass = 1000, inertia = { 100, 100, 100 }, h = 1 }
  v:connect(v.track, b, ferro.spring { k = { 1e5, 1e5, 1e6 } })
  v:equilibrate()
  local sim = ferro.simulation { vehicle = v, speed = 40, dt = 1e-3, hold_speed = false }
  local file = t.tmpdir .. "/ramp.csv"
  sim:record { file = file, rate = 100, channels = { "speed", "accel" } }
  sim:run { time = 3, ramp_to = 10, progress = false }
  sim:close_record()
  local worst, rows = 0, 0
  for line in io.lines(file) do
    local tt, _, V, a = line:match("^([^,]+),([^,]+),([^,]+),([^,]+)")
    tt, V, a = tonumber(tt), tonumber(V), tonumber(a)
    if tt and tt > 0 and tt < 3 then
      rows = rows + 1
      worst = math.max(worst, math.abs(V - (40 - 10 * tt)), math.abs(a + 10))
    end
  end
  t.check(rows > 250, "rows of the ramp: " .. rows)
  t.near(worst, 0, 1e-9, "recorded speed on V = 40 - 10 t and accel = -10 m/s2")
  -- each step runs at the speed of its start: the left sum of V dt, (V0 + V1) T / 2 + (V0 - V1) dt / 2
  t.near(sim.distance_run, 75 + 30 * 1e-3 / 2, 1e-9, "distance run = (40 + 10) / 2 * 3 m + the steps' half-step lag")
  t.equal(sim.speed, 10, "constant speed after the ramp")
  sim:run { time = 1, progress = false }
  t.near(sim:get("speed"), 10, 0, "holds 10 m/s")
  t.check_error(function() sim:run { distance = 10, ramp_to = 5 } end, "give { time = }", "a ramp needs a time")
  local prof = ferro.simulation { vehicle = v, speed = { time = { 0, 1 }, v = { 10, 20 } } }
  t.check_error(function() prof:set_speed(5) end, "speed profile", "set_speed refused on a profile")
end

return T
