-- Vehicles through changes of the track: smooth transients through segment joints, a stop and
-- reversal at 0.044 m/s in a curve, a change of rail profile along the track, and running over
-- synthesised irregularities.
local H = dofile("tests/lua/track_dynamics.lua")
local rail, vehicle, curve_track = H.rail, H.vehicle, H.curve_track

local T = {}

-- through the joints of clothoid transitions (curvature and cant ramps with kinks) displacements
-- stay continuous (no step between consecutive 1 cm samples beyond the typical one), and the wheel
-- load away from the joints changes smoothly (1 cm steps below 2 % of the static load). At a joint
-- the cant rate jumps: each rail's vertical speed changes by dv = (h / 2) V / L, and the wheel on
-- its contact stiffness k answers as an unsprung mass m hit at dv: no step of Q beyond dv sqrt(k m)
function T.transients_are_smooth_through_the_joints(t)
  local R, h, L, V = 400, 0.08, 60, 15
  local track = ferro.track { gauge = 1.435, rail = rail(), ferro.straight { length = 50 },
    ferro.transition { length = L, radius = R, cant = h, shape = "clothoid" }, ferro.curve { length = 200, radius = R, cant = h } }
  local sim = ferro.simulation { vehicle = vehicle(), track = track, speed = V, contact = "multi-hertz" }
  local Q0 = sim:get("1.1.1.R.Q")
  local file = t.tmpdir .. "/joints.csv"
  sim:record { file = file, every = 0.01, channels = { "1.1.1.y", "1.1.1.R.Q" } }
  sim:run { distance = 140 }
  sim:close()
  local rows = {}
  for line in io.lines(file) do
    local s, y, q = line:match("^[^,]+,([^,]+),([^,]+),([^,]+)")
    if tonumber(s) then rows[#rows + 1] = { tonumber(s), tonumber(y), tonumber(q) } end
  end
  -- the leading wheelset (x = +10.78 m) crosses the joints at s = 50 - 10.78 and 110 - 10.78
  local joints = { 50 - 10.78, 110 - 10.78 }
  local function step(i, k) return math.abs(rows[i + 1][k] - rows[i][k]) end
  local function near_joint(i)
    for _, s in ipairs(joints) do if math.abs(rows[i][1] - s) < 0.5 then return true end end
    return false
  end
  local typical = { 0, 0 }
  for i = 1, #rows - 1 do
    if not near_joint(i) and rows[i][1] > 20 then
      for k = 1, 2 do typical[k] = math.max(typical[k], step(i, k + 1)) end
    end
  end
  -- the unsprung mass on the contact: the wheelset's share under one wheel, k from Hertz in series
  -- with the serial stiffness at the static load (about 5e8 N/m on S1002 / 60E1)
  local dv, m, k = 0.5 * h * V / L, 1813 / 2, 5e8
  local impact = dv * math.sqrt(k * m)
  t.check(typical[2] < 0.02 * Q0, string.format("Q away from the joints: largest 1 cm step %.3g N (static load %.4g N)", typical[2], Q0))
  for _, s in ipairs(joints) do
    local worst = { 0, 0 }
    for i = 1, #rows - 1 do
      if math.abs(rows[i][1] - s) < 0.5 then for k = 1, 2 do worst[k] = math.max(worst[k], step(i, k + 1)) end end
    end
    t.check(worst[1] <= 1.5 * typical[1], string.format("y at the joint s = %.2f m: largest 1 cm step %.3g, elsewhere %.3g", s, worst[1], typical[1]))
    t.check(worst[2] <= impact, string.format("Q at the joint s = %.2f m: largest 1 cm step %.3g N, within the impact of the cant rate's step %.3g N", s, worst[2], impact))
  end
end

-- 0.044 m/s through a curve, slowing to a stop, then back at 0.044 m/s: the creep forces follow
-- the motion smoothly (no noise from the creepages' 1/V)
function T.stop_and_reverse_at_low_speed_in_a_curve(t)
  local R = 300
  local track = curve_track(R, 0, "bloss", 500)
  local sim = ferro.simulation { vehicle = vehicle(), track = track, start = 300, dt = 1e-3, contact = "multi-hertz",
    speed = { time = { 0, 20, 30, 40, 60 }, v = { 0.044, 0.044, 0, -0.044, -0.044 } } }
  sim:settle { time = 10 }                    -- start from the curving state at 0.044 m/s
  local fy = {}
  local ok, err = pcall(function()
    for i = 1, 300 do
      sim:run { time = 0.2, progress = false }
      fy[i] = sim:get("1.1.1.L.Fy")
    end
  end)
  t.check(ok, "the run completes: " .. tostring(err))
  if not ok then return end
  local range, jump = 0, 0
  for i = 1, #fy do range = math.max(range, math.abs(fy[i])) end
  for i = 2, #fy - 1 do jump = math.max(jump, math.abs(fy[i + 1] - 2 * fy[i] + fy[i - 1])) end
  t.check(range > 100, string.format("curving creep forces present: |Fy| up to %.0f N", range))
  -- (the speed profile has corners at 20, 30 and 40 s: the forces' slopes change there)
  t.check(jump < 0.1 * range, string.format("smooth: largest second difference %.1f N against %.0f N", jump, range))
  t.check(math.abs(sim.distance - 300) < 0.01, string.format("back where it started: s = %.4f m", sim.distance))
end

-- the rail profile changes along the track (60E1 at 1:40, then 1:20 from s = 100 m over 20 m): the
-- contact moves across gradually with no load spike, and after the change the wheelset runs as on
-- the new rail alone
function T.rail_profile_change_along_the_track(t)
  local r40, r20 = ferro.profile.uic60 { incline = 1 / 40 }, ferro.profile.uic60 { incline = 1 / 20 }
  local track = ferro.track { gauge = 1.435, rail = r40, ferro.straight { length = 300 },
    rail_changes = { { s = 100, length = 20, rail = r20 } } }
  local sim = ferro.simulation { vehicle = vehicle(), track = track, speed = 20, contact = "multi-hertz" }
  local file = t.tmpdir .. "/rail_change.csv"
  sim:record { file = file, every = 0.05, channels = { "1.1.1.L.delta", "1.1.1.L.Q" } }
  sim:run { distance = 150 }
  sim:close_record()
  local only = ferro.simulation { vehicle = vehicle(), track = ferro.track { gauge = 1.435, rail = r20, ferro.straight { length = 300 } },
                                  speed = 20, contact = "multi-hertz" }
  only:run { distance = 150 }
  local prev, step, qdev = nil, 0, 0
  for line in io.lines(file) do
    local s, d, q = line:match("^[^,]+,([^,]+),([^,]+),([^,]+)")
    s, d, q = tonumber(s), tonumber(d), tonumber(q)
    if s then
      if prev then step = math.max(step, math.abs(d - prev)) end
      qdev = math.max(qdev, math.abs(q - 54596) / 54596)
      prev = d
    end
  end
  t.check(step < 0.001, string.format("contact angle moves gradually: largest change per 5 cm %.2e rad", step))
  t.check(qdev < 0.005, string.format("no load spike: the wheel load within %.2f %% of its static value", 100 * qdev))
  t.near(sim:get("1.1.1.L.delta"), only:get("1.1.1.L.delta"), 1e-4, "after the change: contact angle as on the 1:20 rail")
  t.near(sim:get("1.1.1.L.r"), only:get("1.1.1.L.r"), 1e-6, "after the change: rolling radius as on the 1:20 rail")
end

function T.running_over_synthesised_irregularities(t)
  local track = ferro.track { gauge = 1.435, rail = rail(), ferro.straight { length = 1000 },
    irregularities = ferro.irregularities.psd { spectrum = "ERRI-B176-low", seed = 3, length = 1000 } }
  local sim = ferro.simulation { vehicle = vehicle(), track = track, speed = 30, contact = "multi-hertz" }
  local file = t.tmpdir .. "/irregular.csv"
  sim:record { file = file, every = 0.1, channels = { "1.1.1.y", "1.1.1.L.Q", "1.az" } }
  sim:run { distance = 400 }
  sim:close()
  local n, sy, sq = 0, 0, 0
  for line in io.lines(file) do
    local s, y, q = line:match("^[^,]+,([^,]+),([^,]+),([^,]+)")
    if tonumber(s) and tonumber(s) > 100 then n = n + 1; sy = sy + tonumber(y) ^ 2; sq = sq + (tonumber(q) - 54596) ^ 2 end
  end
  t.check(math.sqrt(sy / n) > 1e-4, string.format("the wheelset follows the alignment: rms y %.2f mm", 1e3 * math.sqrt(sy / n)))
  t.check(math.sqrt(sq / n) > 500, string.format("the wheel load varies with the level: rms %.0f N", math.sqrt(sq / n)))
end

return T
