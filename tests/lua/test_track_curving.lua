-- Vehicles in curves through the transformed space (design.md §3): steady curving against the
-- quasi-static balance, the steady offset of a free coned wheelset, the invariance of a steady state
-- after more than a full turn and under a change of heading.
local H = dofile("tests/lua/track_dynamics.lua")
local G, rail, vehicle, curve_track = H.G, H.rail, H.vehicle, H.curve_track

local T = {}

-- balanced cant: the resultant of gravity and the centripetal acceleration is square to the track
function T.steady_curving_at_the_balancing_cant(t)
  local V, R = 30, 1200
  local h = 1.5 * math.sin(math.atan(V * V / (G * R)))
  local sim = ferro.simulation { vehicle = vehicle(), track = curve_track(R, h), speed = V, contact = "multi-hertz" }
  sim:run { distance = 450 }
  t.check(math.abs(sim:get("1.ay")) < 0.01, string.format("carbody lateral acceleration in the track plane %.2e m/s2 < 0.01", sim:get("1.ay")))
  -- the loads the axleboxes carry are equal left and right; at the rail the S1002 contact points of
  -- an off-centre wheelset sit at different distances from the axle centre, and the rail loads
  -- share the axlebox loads in the inverse ratio (the moment balance of the axle)
  for _, w in ipairs { "1.1.1", "1.1.2", "1.2.1", "1.2.2" } do
    local j = w:sub(1, 3)
    local l = sim:get("primary/" .. w .. "-" .. j .. "/L.Fz")
    local r = sim:get("primary/" .. w .. "-" .. j .. "/R.Fz")
    t.near_rel(l, r, 0.01, w .. ": left and right axlebox loads within 1 %")
  end
  local sum = 0
  for _, w in ipairs { "1.1.1", "1.1.2", "1.2.1", "1.2.2" } do sum = sum + sim:get(w .. ".L.Q") + sim:get(w .. ".R.Q") end
  t.near_rel(sum, (32000 + 2 * 2615 + 4 * 1813) * G * math.cos(math.asin(h / 1.5)) +
    (32000 + 2 * 2615 + 4 * 1813) * V * V / R * (h / 1.5), 0.002, "the rails carry the weight and the centripetal load")
end

function T.quasi_static_lateral_acceleration_with_cant_deficiency(t)
  local V, R, h = 30, 1200, 0.05
  local sim = ferro.simulation { vehicle = vehicle(), track = curve_track(R, h), speed = V, contact = "multi-hertz" }
  sim:run { distance = 450 }
  t.near_rel(sim:get("1.ay"), V * V / R - G * h / 1.5, 0.02, "carbody a_y = V^2/R - g h / (2 b0)")
end

-- a free wheelset with coned wheels settles where the rolling radius difference steers it round
-- the curve: y = -r0 b / (gamma R) (outwards)
function T.free_wheelset_offset_in_a_large_curve(t)
  local gamma, R = 0.05, 1500
  local v = ferro.vehicle { name = "free wheelset" }
  v:wheelset { mass = 1500, inertia = { 800, 100, 800 }, r0 = 0.46 }
  v:equilibrate { contact = "cone", contact_options = { conicity = gamma } }
  local track = ferro.track { ferro.straight { length = 10 }, ferro.transition { length = 50, radius = R },
                              ferro.curve { length = 1000, radius = R } }
  local sim = ferro.simulation { vehicle = v, track = track, speed = 3, contact = "cone", creep = "linear",
                                 contact_options = { conicity = gamma } }
  sim:run { distance = 300 }
  t.near_rel(sim:get("0.0.1.y"), -0.46 * 0.75 / (gamma * R), 0.02, "steady offset r0 b / (gamma R)")
end

-- the transformed space: after more than a full turn the steady state is the same as after the
-- first hundred metres, and a constant heading changes nothing
function T.steady_state_holds_after_a_full_turn(t)
  local R, V = 300, 20
  local h = 1.5 * math.sin(math.atan(V * V / (G * R)))
  local track = ferro.track { gauge = 1.435, rail = rail(), ferro.straight { length = 10 },
    ferro.transition { length = 60, radius = R, cant = h, shape = "bloss" }, ferro.curve { length = 2400, radius = R, cant = h } }
  local sim = ferro.simulation { vehicle = vehicle(), track = track, start = 120, speed = V, contact = "multi-hertz" }
  sim:settle { time = 10 }                    -- the quasi-static curving state where it stands
  sim:run { distance = 100 }
  local names = { "1.1.1.y", "1.1.2.y", "1.2.1.y", "1.2.2.y", "1.y" }
  local early = {}
  for i, n in ipairs(names) do early[i] = sim:get(n) end
  sim:run { distance = 2 * math.pi * R }
  for i, n in ipairs(names) do
    t.near(sim:get(n), early[i], 1e-6, string.format("%s after %.0f m (a full turn more) = at 100 m", n, sim.distance_run))
  end
end

function T.a_constant_heading_changes_nothing(t)
  local function run(heading, file)
    local track = ferro.track { gauge = 1.435, rail = rail(), heading = heading, ferro.straight { length = 20 },
      ferro.transition { length = 40, radius = -500, cant = 0.05 }, ferro.curve { length = 100, radius = -500, cant = 0.05 } }
    local sim = ferro.simulation { vehicle = vehicle(), track = track, speed = 25, contact = "multi-hertz" }
    sim:record { file = file, every = 0.05, channels = { "1.1.1.y", "1.y", "1.1.1.L.Q" } }
    sim:run { distance = 120 }
    sim:close()
    local f = assert(io.open(file, "rb")); local s = f:read("a"); f:close()
    return s
  end
  local a, b = run(0, t.tmpdir .. "/heading_0.csv"), run(2.345, t.tmpdir .. "/heading_2.csv")
  t.check(#a > 1000 and a == b, "the same output, bit for bit, with the track turned by 2.345 rad")
end

return T
