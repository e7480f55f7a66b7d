-- Simulations through the DSL: the mass-spring period and damping against the analytic values,
-- channels and the CSV recorder (header with units, sampling in time and in distance), and
-- divergence stopping with a diagnosis while the output written so far stays valid; observing a
-- run (a recorder, sim:get) does not change it.
local T = {}

local function oscillator(k, c)
  local v = ferro.vehicle { name = "osc", gravity = 0 }
  local body = v:carbody { mass = 1000, inertia = { 1, 1, 1 }, h = 1 }
  v:connect(v.track, body, ferro.spring { k = { 0, 0, k }, c = { 0, 0, c or 0 } })
  return v
end

local function lines(path)
  local out = {}
  for l in io.lines(path) do out[#out + 1] = l end
  return out
end

function T.period_through_the_recorder(t)
  local k = 1e6
  local sim = ferro.simulation { vehicle = oscillator(k), dt = 1e-4 }
  sim:set { ["1.z"] = 0.01 }
  local file = t.tmpdir .. "/osc.csv"
  sim:record { file = file, rate = 10000, channels = { "1.z" } }
  local stats = sim:run { time = 1 }
  sim:close()
  t.equal(stats.steps, 10000, "1 s at 1e-4 s is 10000 steps")
  local rows = lines(file)
  t.equal(rows[1], "time [s],s [m],1.z [m]", "CSV header with names and units")
  t.equal(#rows, 1 + 10001, "one row per sample including t = 0")
  local prev, first, last, n
  for i = 2, #rows do
    local tt, _, z = rows[i]:match("([^,]+),([^,]+),([^,]+)")
    tt, z = tonumber(tt), tonumber(z)
    if prev and prev[2] < 0 and z >= 0 then
      local tc = tt - 1e-4 * z / (z - prev[2])
      if not first then first, n = tc, 0 else n = n + 1 end
      last = tc
    end
    prev = { tt, z }
  end
  t.near_rel((last - first) / n, 2 * math.pi * math.sqrt(1000 / k), 1e-3, "period 2 pi sqrt(m/k)")
end

function T.sampling_in_distance(t)
  local sim = ferro.simulation { vehicle = oscillator(1e6, 1e3), speed = 11, dt = 2.5e-4 }
  local file = t.tmpdir .. "/space.csv"
  sim:record { file = file, every = 0.022, channels = { "1.z" } }
  sim:run { distance = 22 }
  sim:close()
  local rows = lines(file)
  t.equal(#rows, 1 + 1001, "a row every 22 mm over 22 m")
  local s_last = tonumber(rows[#rows]:match("^[^,]+,([^,]+)"))
  t.near(s_last, 22, 11 * 2.5e-4, "last row at s = 22 m")
end

function T.divergence_is_reported(t)
  local sim = ferro.simulation { vehicle = oscillator(1e10), dt = 1e-3 }  -- omega dt = 3
  sim:set { ["1.z"] = 1e-3 }
  local file = t.tmpdir .. "/diverge.csv"
  sim:record { file = file, rate = 1000, channels = { "1.z" } }
  t.check_error(function() sim:run { time = 10 } end, "diverged: body 1 DOF z .* at t = .* s, s = .* m")
  local rows = lines(file)
  t.check(#rows > 2, "the output written so far is kept")
  local valid = true
  for i = 2, #rows do
    local a, b, c = rows[i]:match("^([^,]+),([^,]+),([^,]+)$")
    if not (tonumber(a) and tonumber(b) and tonumber(c)) then valid = false end
  end
  t.check(valid, "every row written is complete and numeric")
end

function T.channels_and_errors(t)
  local sim = ferro.simulation { vehicle = oscillator(1e6), dt = 1e-4 }
  t.check_error(function() sim:set { ["1.q"] = 1 } end, "unknown channel '1.q'")
  t.check_error(function() sim:set { ["9.z"] = 1 } end, "unknown channel '9.z'")
  t.check_error(function() sim:record { file = "/nonexistent/dir/x.csv", rate = 10 } end, "cannot open")
  t.check_error(function() sim:run {} end, "give { time = } or { distance = }")
  sim:set { ["1.z"] = 0.001 }
  t.near(sim:get("spring/track-1.Fz"), -1000, 1e-9, "connection force channel: -k z")
  t.check_error(function() ferro.simulation { vehicle = oscillator(1), dt = -1 } end, "field 'dt' must be > 0")
end

-- m z'' = -k z - T, c s' = T = ks (z - s): a body on a spring and a Maxwell damper, integrated with
-- RK4 at 1 us (the reference for the damper force at time tend)
local function maxwell_reference(m, k, c, ks, v0, tend)
  local function f(y) local T = ks * (y[1] - y[3]); return { y[2], (-k * y[1] - T) / m, T / c } end
  local y, h = { 0, v0, 0 }, 1e-6
  for _ = 1, math.floor(tend / h + 0.5) do
    local k1 = f(y)
    local y2 = { y[1] + 0.5 * h * k1[1], y[2] + 0.5 * h * k1[2], y[3] + 0.5 * h * k1[3] }
    local k2 = f(y2)
    local y3 = { y[1] + 0.5 * h * k2[1], y[2] + 0.5 * h * k2[2], y[3] + 0.5 * h * k2[3] }
    local k3 = f(y3)
    local y4 = { y[1] + h * k3[1], y[2] + h * k3[2], y[3] + h * k3[3] }
    local k4 = f(y4)
    for j = 1, 3 do y[j] = y[j] + h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]) end
  end
  return -ks * (y[1] - y[3])
end

-- a recorder's first row and sim:get before the first step evaluate the forces; they must not
-- advance the connections' internal states (the step alone does)
function T.observing_a_run_does_not_change_it(t)
  local function maxwell(look)
    local v = ferro.vehicle { name = "maxwell", gravity = 0 }
    local car = v:carbody { mass = 1000, inertia = { 1e3, 1e3, 1e3 }, h = 0 }
    v:connect(v.track, car, ferro.spring { name = "spring", k = { 1e6, 1e6, 1e6 } })
    v:connect(v.track, car, ferro.damper { name = "damper", dir = { 0, 0, 1 }, c = 1e4, ks = 1e6 })
    local sim = ferro.simulation { vehicle = v, dt = 1e-3 }
    sim:set { ["1.dz"] = 0.1 }
    look(sim)
    sim:run { time = 0.01, progress = false }
    return sim:get("damper/track-1.Fz")
  end
  local plain = maxwell(function() end)
  local recorded = maxwell(function(sim) sim:record { file = t.tmpdir .. "/maxwell.csv", rate = 1000 } end)
  local looked = maxwell(function(sim) for _ = 1, 50 do sim:get("damper/track-1.Fz") end end)
  t.check(recorded == plain, string.format("with a recorder: %.17g N, without: %.17g N", recorded, plain))
  t.check(looked == plain, string.format("after 50 sim:get: %.17g N, without: %.17g N", looked, plain))
  -- the force after 10 steps is that of the last step's start (t = 9 ms): the exact solution there
  t.near_rel(plain, maxwell_reference(1000, 1e6, 1e4, 1e6, 0.1, 0.009), 5e-3, "damper force against the exact solution")
  -- every connection type with internal states, moving through slip, blow-off and reservoir flow
  local function rig(look)
    local v = ferro.vehicle { name = "rig", gravity = 0 }
    local car = v:carbody { mass = 1000, inertia = { 500, 500, 500 }, h = 0 }
    local base = v:connect(v.track, car, ferro.spring { name = "base", k = { 1e6, 1e6, 1e6 }, kr = { 1e5, 1e5, 1e5 },
                                                         c = { 2e3, 2e3, 2e3 } })
    v:connect(v.track, car, ferro.damper { name = "damper", at = { 0.3, -0.2, 0 }, dir = { 0, 0, 1 }, c = 1e4, ks = 1e6,
                                           blowoff = 300, c2 = 1e3 })
    v:connect(v.track, car, ferro.friction { name = "friction", dir = { 1, 0, 0 }, ks = 5e7, mu = 0.3, F0 = 1000, gap = 1e-3 })
    v:connect(v.track, car, ferro.friction_rotational { name = "bowl", ks = 5e6, mu = 0.3, radius = 0.1, F0 = 2000 })
    v:connect(v.track, car, ferro.friction_plane { name = "plane", normal = { 0, 0, 1 }, ks = 5e7, mu = 0.3, F0 = 500,
                                                   load_from = base, load = "|F|", gain = 1e-2 })
    v:connect(v.track, car, ferro.airspring { name = "air", k1 = 1e5, k2 = 2e5, c = 1e4, kx = 1e3, ky = 1e3, cy = 1e2 })
    v:connect(v.track, car, ferro.coupler { name = "coupler", slack = 0.002, k_draw = 1e6, buffer_gap = 0.003,
                                            k_buffer = 2e6, c = 1e3, k_transverse = 1e4 })
    local sim = ferro.simulation { vehicle = v, dt = 2.5e-4 }
    sim:set { ["1.dx"] = 0.3, ["1.dy"] = -0.2, ["1.dz"] = 0.1, ["1.dpsi"] = 0.5 }
    look(sim)
    sim:run { time = 0.5, progress = false }
    local out = {}
    for _, c in ipairs(v.conns) do
      for _, q in ipairs { "Fx", "Fy", "Fz", "Mx", "My", "Mz" } do out[#out + 1] = sim:get(c.name .. "." .. q) end
    end
    for _, q in ipairs { "x", "y", "z", "phi", "chi", "psi" } do
      out[#out + 1] = sim:get("1." .. q)
      out[#out + 1] = sim:get("1.d" .. q)
    end
    return out
  end
  local function identical(a, b)
    for i = 1, #a do if a[i] ~= b[i] then return false end end
    return #a == #b
  end
  local base = rig(function() end)
  t.check(identical(rig(function(sim) sim:record { file = t.tmpdir .. "/rig.csv", rate = 4000 } end), base),
          "every stateful connection: a recorded run is bit-identical to an unrecorded one")
  t.check(identical(rig(function(sim)
            for i = 1, 50 do sim:get(i % 2 == 0 and "damper/track-1.Fz" or "1.ddx") end
          end), base), "and so is a run after 50 sim:get calls")
end

-- a simulation uses its model as it is, never a copy: an argument error of core.simulation leaves
-- nothing behind (under `make asan` LeakSanitizer fails the run on any leak: a copy made before the
-- checks leaked 888 bytes a call), and the model serves the next simulation unchanged
function T.simulation_argument_errors_leave_nothing(t)
  local v = oscillator(1e6)
  local m = v:model()
  local named = 0
  for _ = 1, 500 do
    local ok, err = pcall(ferro.core.simulation, m, { dt = 1e-4, fade_in = -1 })
    if not ok and tostring(err):find("field 'fade_in' must be a length >= 0", 1, true) then named = named + 1 end
    ok, err = pcall(ferro.core.simulation, m, { dt = 1e-4, track_s0 = 10, track_s1 = 5 })
    if not ok and tostring(err):find("range 10.0 to 5.0 m is empty", 1, true) then named = named + 1 end
  end
  t.equal(named, 1000, "each of the 1000 bad calls fails, naming its field")
  local sim = ferro.simulation { vehicle = v, dt = 1e-4 }   -- the same compiled model
  sim:set { ["1.z"] = 0.01 }
  local period = 2 * math.pi * math.sqrt(1000 / 1e6)
  sim:run { time = period }
  t.near(sim:get "1.z", 0.01, 2e-5, "one period later the mass is back at 10 mm (T = 2 pi sqrt(m/k))")
  sim:close()
end

-- the model is fixed while a simulation uses it: model:equilibrate refuses, model:free waits for the
-- simulation to close (it keeps running on the same arrays)
function T.model_fixed_while_simulations_use_it(t)
  local v = oscillator(1e6)
  local m = v:model()
  local h = ferro.core.simulation(m, { dt = 1e-4 })
  t.check_error(function() m:equilibrate() end, "1 simulation(s) use this model", "equilibrate refused", true)
  m:free()
  t.check_error(function() m:info() end, "the model was freed")
  h:set("1.z", 0.01)
  local period = 2 * math.pi * math.sqrt(1000 / 1e6)
  h:run(period / 2)
  t.near(h:get "1.z", -0.01, 2e-5, "the simulation runs on: half a period later the mass is at -10 mm")
  h:close()
end

return T
