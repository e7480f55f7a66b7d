-- Nonlinear critical speed of a Wickens-type wheelset on lateral and yaw springs (cone contact, flange
-- spring beyond an 8 mm free play): the hunting limit cycle, followed down in speed by a ladder of
-- constant-speed runs each started from the state the last one ended in, and by a speed ramp-down in
-- one run, collapses at the linear critical speed of the closed-form Hurwitz condition for a linear
-- creep law; on S1002 wheels with Polach's saturating law it collapses below the linear critical
-- speed; the diagram as a table and a CSV.
local T = {}

local G_E, G_NU = 2.1e11, 0.28
local R0, B0 = 0.46, 0.75

-- Kalker's coefficients of the cone model's reference ellipse (rail head radius 0.3 m, wheel R0)
local function creep_coefficients(load)
  local a, b = ferro.core.hertz(0.5 / R0, 0.5 / 0.3, G_E, G_NU, load)
  local C11, C22, C23, C33 = ferro.core.kalker(a / b, G_NU)
  local G, c = G_E / (2 * (1 + G_NU)), math.sqrt(a * b)
  return { f11 = G * c ^ 2 * C11, f22 = G * c ^ 2 * C22, f23 = G * c ^ 3 * C23, f33 = G * c ^ 4 * C33 }
end

-- Linear critical speed (Wickens 1965 type model, y and yaw psi): with q = 1 / (1 - gamma r0 / b) (the
-- roll phi = q gamma y / b of the coned wheels puts the wheel over its string at q y), the creep forces
-- of both wheels linearised with Kalker's f11, f22, f23, f33 and the gyroscopic yaw moment of the spin
-- V / r0 give  [m s2 + cyy s + kyy, cyp s + kyp; cpy s + kpy, I s2 + cpp s + kpp] (y, psi) = 0 with
--   cyy = 2 f22 q / V, cyp = 2 f23 / V, kyy = ky + 2 f23 q gamma / (r0 b), kyp = -2 f22,
--   cpp = 2 (f11 b2 + f33) / V, cpy = -2 f23 q / V + Iy (V / r0) q gamma / b, kpp = kpsi + 2 f23,
--   kpy = 2 f11 b q gamma / r0 + 2 f33 q gamma / (r0 b);
-- its determinant a4 s4 + a3 s3 + a2 s2 + a1 s + a0 is Hurwitz-stable while a1 (a2 a3 - a1 a4) - a0 a3^2
-- > 0 (the other conditions hold here): the critical speed is the root of that, found by bisection
local function linear_critical_speed(p)
  local f = p.f
  local q = 1 / (1 - p.gamma * R0 / B0)
  local function hurwitz(V)
    local cyy, cyp = 2 * f.f22 * q / V, 2 * f.f23 / V
    local kyy, kyp = p.ky + 2 * f.f23 * q * p.gamma / (R0 * B0), -2 * f.f22
    local cpp = 2 * (f.f11 * B0 ^ 2 + f.f33) / V
    local cpy = -2 * f.f23 * q / V + p.Iy * (V / R0) * q * p.gamma / B0
    local kpp, kpy = p.kpsi + 2 * f.f23, 2 * f.f11 * B0 * q * p.gamma / R0 + 2 * f.f33 * q * p.gamma / (R0 * B0)
    local a4, a3 = p.m * p.I, p.m * cpp + cyy * p.I
    local a2 = p.m * kpp + cyy * cpp + kyy * p.I - cyp * cpy
    local a1 = cyy * kpp + kyy * cpp - cyp * kpy - kyp * cpy
    local a0 = kyy * kpp - kyp * kpy
    return a1 * (a2 * a3 - a1 * a4) - a0 * a3 * a3
  end
  local lo, hi = 1, 300
  assert(hurwitz(lo) > 0 and hurwitz(hi) < 0, "critical speed not bracketed")
  for _ = 1, 60 do
    local mid = 0.5 * (lo + hi)
    if hurwitz(mid) > 0 then lo = mid else hi = mid end
  end
  return 0.5 * (lo + hi)
end

local P = { gamma = 0.1, m = 1500, I = 800, Iy = 100, ky = 1e6, kpsi = 1.5e6 }
local CONE = { conicity = P.gamma }

local function wickens()
  local v = ferro.vehicle { name = "wickens" }
  local ws = v:wheelset { mass = P.m, inertia = { P.I, P.Iy, P.I }, r0 = R0 }
  v:connect(v.track, ws, ferro.spring { k = { 0, P.ky, 0 }, kr = { 0, 0, P.kpsi } })
  -- held longitudinally (the creep work of the cycle would otherwise slow it against the frame)
  v:connect(v.track, ws, ferro.spring { at = { 0, 0, R0 }, k = { 1e5, 0, 0 } })
  v:equilibrate { contact = "cone", contact_options = CONE }
  return v
end

-- on the cycle at 80 m/s (above the linear critical speed) after a 5 mm kick and 10 s
local function hunting(v, creep)
  local sim = ferro.simulation { vehicle = v, speed = 80, contact = "cone", creep = creep, dt = 1e-4, contact_options = CONE }
  sim:set { ["0.0.1.y"] = 0.005 }
  sim:run { time = 10, progress = false }
  return sim
end

local function speeds(from, to, step)
  local s = {}
  for V = from, to - 1e-9, -step do s[#s + 1] = V end
  return s
end

function T.ladder_collapses_at_the_linear_critical_speed(t)
  P.f = creep_coefficients(P.m * 9.81 / 2)
  local Vc = linear_critical_speed(P)
  t.check(Vc > 60 and Vc < 80, string.format("closed-form linear critical speed %.3f m/s", Vc))
  local sim = hunting(wickens(), "linear")
  local d = ferro.bifurcation.ladder(sim, { speeds = speeds(80, 60, 1), time = 8, window = 2, channels = { "0.0.1.y", "0.0.1.psi" } })
  t.check(d.amp[1][1] > 0.005 and d.amp[1][1] < 0.0095, string.format("a limit cycle of %.2f mm at 80 m/s, held by the flange (8 mm free play)", d.amp[1][1] * 1e3))
  t.check(d.amp[1][#d.speed] < 1e-9, "no motion left at 60 m/s")
  t.near_rel(d.collapse, Vc, 0.02, string.format("ladder: the cycle collapses at %.2f m/s, linear critical speed %.2f m/s", d.collapse, Vc))
  -- each rung goes on from the last: the state it starts from is the snapshot the last one ended in
  t.check(#d.snapshots == #d.speed, "a snapshot per rung")
  local V2 = d.speed[2]
  sim:restore(d.snapshots[1])
  sim:set_speed(V2)
  local st = sim:run { time = 8, progress = false, envelope = { channels = { "0.0.1.y" }, window = 2 } }
  t.equal(st.envelope.amp[1][4], d.amp[1][2], "rung 2 repeated from rung 1's snapshot gives its amplitude exactly")
  local file = t.tmpdir .. "/bifurcation.csv"
  d:csv(file)
  local rows, header = 0, nil
  for line in io.lines(file) do
    if not header then header = line else rows = rows + 1 end
  end
  t.equal(rows, #d.speed, "one CSV row per rung")
  t.check(header:find("0.0.1.y amplitude", 1, true) and header:find("0.0.1.psi rms", 1, true), "CSV header: " .. header)
  t.check(tostring(d):find("collapses at", 1, true), "printable")
end

-- the ramp from 80 to 50 m/s over 300 s (0.1 m/s2), amplitude per 1 s window
function T.ramp_down_collapses_at_the_linear_critical_speed(t)
  P.f = creep_coefficients(P.m * 9.81 / 2)
  local Vc = linear_critical_speed(P)
  local sim = hunting(wickens(), "linear")
  local d = ferro.bifurcation.ramp(sim, { to = 50, time = 300, window = 1, channels = { "0.0.1.y" } })
  t.equal(#d.speed, 300, "300 windows")
  t.near(d.speed[1], 80 - 0.05, 1e-3, "first window's mean speed")
  t.near_rel(d.collapse, Vc, 0.02, string.format("ramp: the cycle collapses at %.2f m/s, linear critical speed %.2f m/s", d.collapse, Vc))
  t.equal(sim.speed, 50, "constant speed at the end of the ramp")
end

-- the same wheelset on S1002 wheels and 60E1 rails at 1:40 (multi-Hertzian contact, Polach's saturating
-- law): the linear critical speed, where a 10 um motion (linear) neither grows nor decays, found by
-- bisection on its growth; the hunting cycle (about 3 mm, where the S1002's rolling radius difference
-- grows steeply towards the flange) lasts far below it before it collapses: a subcritical bifurcation
function T.collapse_below_the_linear_critical_speed_on_real_profiles(t)
  local rail = ferro.profile.uic60 { incline = 1 / 40 }
  local track = ferro.track { gauge = 1.435, rail = rail, ferro.straight { length = 1e6 } }
  local v = ferro.vehicle { name = "wickens-s1002" }
  local ws = v:wheelset { mass = P.m, inertia = { P.I, P.Iy, P.I }, r0 = R0, wheel = ferro.profile.s1002() }
  v:connect(v.track, ws, ferro.spring { k = { 0, P.ky, 0 }, kr = { 0, 0, P.kpsi } })
  v:connect(v.track, ws, ferro.spring { at = { 0, 0, R0 }, k = { 1e5, 0, 0 } })
  v:equilibrate { contact = "multi-hertz", track = track }
  local function sim_at(V)
    return ferro.simulation { vehicle = v, track = track, speed = V, contact = "multi-hertz", creep = "polach" }
  end
  local function grows(V)
    local sim = sim_at(V)
    sim:set { ["0.0.1.y"] = 1e-5 }
    local a = sim:run { time = 4, progress = false, envelope = { channels = { "0.0.1.y" }, window = 1 } }.envelope.amp[1]
    return a[4] > a[1]
  end
  local lo, hi = 30, 60
  t.check(not grows(lo) and grows(hi), "a 10 um motion decays at 30 m/s and grows at 60 m/s")
  for _ = 1, 6 do
    local mid = 0.5 * (lo + hi)
    if grows(mid) then hi = mid else lo = mid end
  end
  local Vlin = 0.5 * (lo + hi)
  local sim = sim_at(60)
  sim:set { ["0.0.1.y"] = 0.006 }
  sim:run { time = 10, progress = false }
  local d = ferro.bifurcation.ladder(sim, { speeds = speeds(60, 20, 2), time = 8, window = 2, channels = { "0.0.1.y" } })
  t.check(d.collapse and d.collapse < 0.85 * Vlin, string.format("the cycle collapses at %.1f m/s, below the linear critical speed %.1f m/s",
                                                                 d.collapse or 0 / 0, Vlin))
end

-- a derailment on a rung ends the ladder there, the rows before it kept
function T.ladder_stops_at_a_derailment(t)
  local v = wickens()
  local sim = ferro.simulation { vehicle = v, speed = 80, contact = "cone", creep = "linear", dt = 1e-4, contact_options = CONE,
                                 derailment = { climb = 0.009, lift = false, nadal = false } }
  sim:set { ["0.0.1.y"] = 0.005 }
  sim:run { time = 5, progress = false }
  local d = ferro.bifurcation.ladder(sim, { speeds = { 75, 150, 250 }, time = 4, channels = { "0.0.1.y" } })
  t.check(d.stopped and d.stopped:find("derailed", 1, true) and d.derailment.criterion == "flange climb",
          "stopped by the flange climb: " .. tostring(d.stopped))
  t.check(#d.speed >= 1 and #d.speed < 3, "rows before it kept: " .. #d.speed)
end

return T
