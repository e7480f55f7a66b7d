-- The wheel-rail contact in the dynamics, against analytic results: the kinematic wavelength of a
-- lone coned wheelset and of a rigid bogie, the linear critical speed of a wheelset on springs
-- (Routh-Hurwitz on the same parameters), and the Manchester vehicle on its S1002 wheels (static
-- wheel loads, stable running at 30 m/s, contact channels, contact sub-steps).
local T = {}

local G_E, G_NU = 2.1e11, 0.28
local R0, B0 = 0.46, 0.75

-- wavelength from the upward zero crossings of a recorded channel (CSV: time, s, value)
local function wavelength(path)
  local prev, xs = nil, {}
  for line in io.lines(path) do
    local s, y = line:match("^[^,]+,([^,]+),([^,]+)")
    s, y = tonumber(s), tonumber(y)
    if s then
      if prev and prev[2] < 0 and y >= 0 then xs[#xs + 1] = s - (s - prev[1]) * y / (y - prev[2]) end
      prev = { s, y }
    end
  end
  return (xs[#xs] - xs[1]) / (#xs - 1), #xs
end

-- Kalker's coefficients of the cone model's reference ellipse (as contact.lua builds it)
local function creep_coefficients(load)
  local a, b = ferro.core.hertz(0.5 / R0, 0.5 / 0.3, G_E, G_NU, load)
  local C11, C22, C23, C33 = ferro.core.kalker(a / b, G_NU)
  local G, c = G_E / (2 * (1 + G_NU)), math.sqrt(a * b)
  return { f11 = G * c ^ 2 * C11, f22 = G * c ^ 2 * C22, f23 = G * c ^ 3 * C23, f33 = G * c ^ 4 * C33 }
end

-- a lone wheelset, held longitudinally at its axle by a soft spring to the ground (the creep work
-- of the oscillation would otherwise slow it down against the moving frame)
local function lone_wheelset(gamma)
  local v = ferro.vehicle { name = "wheelset" }
  local ws = v:wheelset { mass = 1500, inertia = { 800, 100, 800 }, r0 = R0 }
  v:connect(v.track, ws, ferro.spring { at = { 0, 0, R0 }, k = { 1e5, 0, 0 } })
  v:equilibrate { contact = "cone", contact_options = { conicity = gamma } }
  return v
end

-- the roll of a coned wheelset shifted by y with both wheels on their strings: phi = gamma (y + r0
-- phi) / b, so phi = gamma y / (b - gamma r0)
local function cone_roll(gamma, y) return gamma * y / (B0 - gamma * R0) end

-- Klingel: the kinematic oscillation of a coned wheelset has the wavelength 2 pi sqrt(r0 b / gamma).
-- With the first-order kinematics of the cone on a string (the wheel point over the string moves by
-- y + r0 phi, which sets both the rolling radii and, through the roll rate, the lateral slip) the
-- creep-free motion is y_c' = V psi, psi' = -V gamma y_c / (b r0) in y_c = y + r0 phi: Klingel's
-- formula exactly, for any conicity.
function T.klingel_wavelength_of_a_coned_wheelset(t)
  for _, gamma in ipairs { 0.02, 0.05, 0.1, 0.2, 0.4 } do
    local v = lone_wheelset(gamma)
    local sim = ferro.simulation { vehicle = v, speed = 5, contact = "cone", creep = "linear",
                                   contact_options = { conicity = gamma } }
    sim:set { ["0.0.1.y"] = 0.002, ["0.0.1.phi"] = cone_roll(gamma, 0.002) }
    local file = string.format("%s/klingel_%g.csv", t.tmpdir, gamma)
    sim:record { file = file, every = 0.005, channels = { "0.0.1.y" } }
    sim:run { distance = 120 }
    sim:close()
    local L, n = wavelength(file)
    local klingel = 2 * math.pi * math.sqrt(R0 * B0 / gamma)
    t.check(n >= 4, string.format("gamma %g: %d periods", gamma, n))
    t.near_rel(L, klingel, 0.01, string.format("gamma %g: wavelength %.4f m, Klingel %.4f m, within 1 %%", gamma, L, klingel))
  end
end

-- the same on real coned profiles (ferro.profile.cone on 60E1 1:40), multi-Hertzian contact: the
-- tabulated rigid solution gives the rolling radius difference dr = 2 gamma_e y (the roll's shift of
-- the contacts included), the roll phi = phi' y, the contact half-distance b and the radius r; the
-- creep-free motion is then Klingel's with the conicity measured against the wheel's shift at rail
-- level, gamma = gamma_e / (1 + r phi'): lambda = 2 pi sqrt(r b (1 + r phi') / gamma_e)
function T.klingel_wavelength_on_coned_profiles(t)
  local rail = ferro.profile.uic60 { incline = 1 / 40 }
  local track = ferro.track { rail = rail, ferro.straight { length = 600 } }
  for _, gamma in ipairs { 0.02, 0.05, 0.1, 0.2, 0.4 } do
    local wheel = ferro.profile.cone { conicity = gamma, r0 = R0 }
    local geo = ferro.contact_geometry { wheel = wheel, rail = rail }
    local y = 1e-3
    local ge = (geo:delta_r(y) - geo:delta_r(-y)) / (4 * y)
    local dphi = (geo:rigid(y).phi - geo:rigid(-y).phi) / (2 * y)
    local centred = geo:rigid(0).left[1]
    local b = 1.36 / 2 - wheel:info().y_back + centred.s_wheel
    local v = ferro.vehicle { name = "coned wheelset" }
    local ws = v:wheelset { mass = 1500, inertia = { 800, 100, 800 }, r0 = R0, wheel = wheel }
    v:connect(v.track, ws, ferro.spring { at = { 0, 0, R0 }, k = { 1e5, 0, 0 } })
    v:equilibrate { contact = "multi-hertz", track = track }
    local sim = ferro.simulation { vehicle = v, track = track, speed = 5, contact = "multi-hertz", creep = "linear" }
    sim:set { ["0.0.1.y"] = 0.002, ["0.0.1.phi"] = geo:rigid(0.002).phi }
    local file = string.format("%s/klingel_profile_%g.csv", t.tmpdir, gamma)
    sim:record { file = file, every = 0.005, channels = { "0.0.1.y" } }
    sim:run { distance = 150 }
    sim:close()
    local L, n = wavelength(file)
    local expect = 2 * math.pi * math.sqrt(centred.r * b * (1 + centred.r * dphi) / ge)
    t.check(n >= 5, string.format("cone %g on 60E1: %d periods", gamma, n))
    t.near_rel(L, expect, 0.01, string.format("cone %g on 60E1: gamma_e %.4f, r phi' %.4f, b %.4f m: wavelength %.4f m, Klingel %.4f m",
                                            gamma, ge, centred.r * dphi, b, L, expect))
  end
end

-- a drive torque T on one axle and a brake torque -T on the other (the input channel
-- <wheelset>.torque): once the spin settles the axle's moment balance leaves the creep forces of
-- its two wheels at T / r (cone contact: one patch a wheel, its Fx the wheel's)
function T.axle_torque_is_carried_by_the_creep_forces(t)
  local v = ferro.model("manchester1", { contact = "cone" })
  local track = ferro.track { gauge = 1.435, rail = ferro.profile.uic60 { incline = 1 / 40 } }
  local sim = ferro.simulation { vehicle = v, track = track, speed = 30, contact = "cone", creep = "polach",
                                 hold_speed = 0.5 }
  local torque = 3000
  sim:set { ["1.1.1.torque"] = torque, ["1.1.2.torque"] = -torque }
  t.equal(sim:get("1.1.1.torque"), torque, "the torque reads back")
  sim:run { time = 3, progress = false }
  for _, c in ipairs { { "1.1.1", torque }, { "1.1.2", -torque } } do
    local fx = sim:get(c[1] .. ".L.Fx") + sim:get(c[1] .. ".R.Fx")
    local r = 0.5 * (sim:get(c[1] .. ".L.r") + sim:get(c[1] .. ".R.r"))
    t.near_rel(fx, c[2] / r, 0.01, string.format("%s: creep forces %.1f N for a torque of %g N m (T / r = %.1f N)",
                                                 c[1], fx, c[2], c[2] / r))
  end
  t.check_error(function() sim:set { ["1.torque"] = 1 } end, "unknown channel", "only a wheelset has an axle torque")
end

-- rigid bogie (wheelsets at +-a held rigidly in lateral and yaw): the quasi-static creep balance with
-- the same kinematics gives lambda = 2 pi sqrt(r0 b (1 + (f22/f11) q a^2/b^2) / gamma), q = 1 / (1 - k),
-- k = gamma r0 / b (the lateral slip of the roll rate); Klingel's rigid-bogie formula is its k = 0,
-- f22 = f11 form
function T.klingel_wavelength_of_a_rigid_bogie(t)
  local gamma, a = 0.1, 1.25
  local v = ferro.vehicle { name = "rigid bogie" }
  local car = v:carbody { mass = 2000, inertia = { 1500, 1500, 2000 }, h = 0.6 }
  local w1 = car:wheelset { x = a, mass = 1500, inertia = { 800, 100, 800 }, r0 = R0 }
  car:wheelset { x = -a, mass = 1500, inertia = { 800, 100, 800 }, r0 = R0 }
  v:connect(car, w1, ferro.spring { at = { a, 0, R0 - 0.6 }, k = { 5e8, 5e8, 2e6 }, kr = { 0, 0, 5e8 } }, { mirror = "x" })
  v:equilibrate { contact = "cone", contact_options = { conicity = gamma } }
  local sim = ferro.simulation { vehicle = v, speed = 3, contact = "cone", creep = "linear",
                                 contact_options = { conicity = gamma } }
  sim:set { ["1.y"] = 0.002, ["1.0.1.y"] = 0.002, ["1.0.2.y"] = 0.002,
            ["1.0.1.phi"] = cone_roll(gamma, 0.002), ["1.0.2.phi"] = cone_roll(gamma, 0.002) }
  local file = t.tmpdir .. "/rigid_bogie.csv"
  sim:record { file = file, every = 0.005, channels = { "1.y" } }
  sim:run { distance = 150 }
  sim:close()
  local L, n = wavelength(file)
  local load = (2000 + 2 * 1500) * 9.81 / 4
  local f = creep_coefficients(load)
  local q = 1 / (1 - gamma * R0 / B0)
  local expect = 2 * math.pi * math.sqrt(R0 * B0 * (1 + f.f22 / f.f11 * q * a ^ 2 / B0 ^ 2) / gamma)
  local klingel = 2 * math.pi * math.sqrt(R0 * B0 * (1 + a ^ 2 / B0 ^ 2) / gamma)
  t.check(n >= 3, n .. " periods")
  t.near_rel(L, expect, 0.02, string.format("wavelength %.3f m vs %.3f m (Klingel's rigid-bogie formula %.3f m)", L, expect, klingel))
end

-- linear critical speed of a wheelset on lateral and yaw springs to the track: the Hurwitz
-- determinant of the 4th-order characteristic polynomial (y, psi) changes sign
local function linear_critical_speed(p)
  local f = p.f
  local function coefficients(V)
    -- the roll follows phi = q gamma y / b and the wheel over the string moves by q y, q = 1 / (1 - k)
    local q = 1 / (1 - p.gamma * R0 / B0)
    local m, I = p.m, p.I
    local cyy, cyp = 2 * f.f22 * q / V, 2 * f.f23 / V
    local kyy, kyp = p.ky + 2 * f.f23 * q * p.gamma / (R0 * B0), -2 * f.f22
    local cpp = 2 * f.f11 * B0 ^ 2 / V + 2 * f.f33 / V
    local cpy = -2 * f.f23 * q / V + p.Iy * (V / R0) * q * p.gamma / B0
    local kpp = p.kpsi + 2 * f.f23
    local kpy = 2 * f.f11 * B0 * q * p.gamma / R0 + 2 * f.f33 * q * p.gamma / (R0 * B0)
    -- det [[m s2 + cyy s + kyy, cyp s + kyp], [cpy s + kpy, I s2 + cpp s + kpp]]
    local a4 = m * I
    local a3 = m * cpp + cyy * I
    local a2 = m * kpp + cyy * cpp + kyy * I - cyp * cpy
    local a1 = cyy * kpp + kyy * cpp - cyp * kpy - kyp * cpy
    local a0 = kyy * kpp - kyp * kpy
    return a4, a3, a2, a1, a0
  end
  local function hurwitz(V)
    local a4, a3, a2, a1, a0 = coefficients(V)
    return a1 * (a2 * a3 - a1 * a4) - a0 * a3 * a3
  end
  local lo, hi = 1, 200
  assert(hurwitz(lo) > 0 and hurwitz(hi) < 0, "critical speed not bracketed")
  for _ = 1, 60 do
    local mid = 0.5 * (lo + hi)
    if hurwitz(mid) > 0 then lo = mid else hi = mid end
  end
  return 0.5 * (lo + hi)
end

function T.critical_speed_of_a_wheelset_on_springs(t)
  local p = { gamma = 0.1, m = 1500, I = 800, Iy = 100, ky = 1e6, kpsi = 1.5e6 }
  p.f = creep_coefficients(1500 * 9.81 / 2)
  local Vc = linear_critical_speed(p)
  local v = ferro.vehicle { name = "wickens" }
  v:wheelset { mass = p.m, inertia = { p.I, p.Iy, p.I }, r0 = R0 }
  v:connect(v.track, v:body("0.0.1"), ferro.spring { k = { 0, p.ky, 0 }, kr = { 0, 0, p.kpsi } })
  v:equilibrate { contact = "cone", contact_options = { conicity = p.gamma } }
  -- growth (> 1) or decay (< 1) of the lateral amplitude over the last third of a run
  local function growth(V)
    local sim = ferro.simulation { vehicle = v, speed = V, contact = "cone", creep = "linear", dt = 1e-4,
                                   contact_options = { conicity = p.gamma } }
    sim:set { ["0.0.1.y"] = 1e-4, ["0.0.1.phi"] = cone_roll(p.gamma, 1e-4) }
    local peaks, T_end = {}, 6
    for i = 1, 300 do
      sim:run { time = T_end / 300, progress = false }
      peaks[i] = math.abs(sim:get("0.0.1.y"))
    end
    local function max_of(a, b) local m = 0 for i = a, b do m = math.max(m, peaks[i]) end return m end
    return max_of(201, 300) / max_of(101, 200)
  end
  local lo, hi = 0.9 * Vc, 1.1 * Vc
  t.check(growth(lo) < 1 and growth(hi) > 1, string.format("stable at %.1f m/s, hunting at %.1f m/s", lo, hi))
  for _ = 1, 7 do
    local mid = 0.5 * (lo + hi)
    if growth(mid) > 1 then hi = mid else lo = mid end
  end
  local Vs = 0.5 * (lo + hi)
  t.near_rel(Vs, Vc, 0.03, string.format("hunting onset %.2f m/s vs linear critical speed %.2f m/s", Vs, Vc))
end

local manchester
local function manchester_on_wheels()
  manchester = manchester or ferro.model("manchester1", { contact = "multi-hertz" })
  return manchester
end

local function rail_1in40() return ferro.track { gauge = 1.435, rail = ferro.profile.uic60 { incline = 1 / 40 } } end

function T.manchester_static_wheel_loads(t)
  local v = manchester_on_wheels()
  local sim = ferro.simulation { vehicle = v, track = rail_1in40(), contact = "multi-hertz", creep = "polach" }
  local w = (32000 + 2 * 2615 + 4 * 1813) * 9.81 / 8
  for _, ws in ipairs { "1.1.1", "1.1.2", "1.2.1", "1.2.2" } do
    for _, side in ipairs { "L", "R" } do
      local Q = sim:get(ws .. "." .. side .. ".Q")
      t.near_rel(Q, 54.5e3, 0.005, ws .. "." .. side .. ": Q within 0.5 % of 54.5 kN")
      t.near_rel(Q, w, 1e-4, ws .. "." .. side .. ": Q = weight / 8")
    end
  end
end

function T.manchester_runs_straight_track_at_30_m_s(t)
  local v = manchester_on_wheels()
  local sim = ferro.simulation { vehicle = v, track = rail_1in40(), speed = 30, contact = "multi-hertz", creep = "polach" }
  sim:set { ["1.1.1.y"] = 0.003 }
  local file = t.tmpdir .. "/manchester_30.csv"
  sim:record { file = file, rate = 50, channels = { "1.1.1.y" }, contact = { "1.1.1" } }
  sim:run { time = 6 }
  sim:close_record()
  t.check(math.abs(sim:get("1.1.1.y")) < 1e-4, "the 3 mm kick has died out: y = " .. sim:get("1.1.1.y"))
  t.near_rel(sim:get("1.1.1.L.Q"), 54.6e3, 0.01, "wheel load back to its static value")
  local header = io.lines(file)()
  t.check(header:find("1.1.1.L.Q [N]", 1, true) and header:find("1.1.1.R.YQ [-]", 1, true), "contact channels in the header")
  t.check(sim.stats.min_substep > 0 and sim.stats.min_substep < sim.dt, "the kick called for contact sub-steps: " .. sim.stats.min_substep)
end

-- at 40 m/s and dt = 2.5 ms (ten times the usual step) the run holds, through the contact's own
-- sub-steps (and, where the creep damping is stiff for the step, the implicit update); on the
-- explicit path alone without sub-steps it diverges and says so
function T.contact_sub_steps_hold_a_large_step(t)
  local v = manchester_on_wheels()
  local function run(dt, opts)
    local sim = ferro.simulation { vehicle = v, track = rail_1in40(), speed = 40, dt = dt, contact = "multi-hertz",
                                   creep = "polach", contact_options = opts }
    sim:set { ["1.1.1.y"] = 0.002 }
    local ok, err = pcall(sim.run, sim, { time = 2, progress = false })
    return ok, err, sim
  end
  local ok, err, sim = run(2.5e-3)
  t.check(ok, "dt = 2.5 ms runs with contact sub-steps: " .. tostring(ok or err))
  t.check(sim.stats.min_substep > 0 and sim.stats.min_substep < 2.5e-3, "smallest sub-step reported: " .. sim.stats.min_substep)
  local ok2, err2 = run(2.5e-3, { max_substeps = 1, implicit = false })
  t.check(not ok2 and tostring(err2):find("diverged"), "without sub-steps the same step diverges and says so: " .. tostring(err2))
end

-- where the creep damping is too stiff for the step (low speed, or a large step), the wheelsets are
-- integrated implicitly: 6 m/s at dt = 1.5 ms through a R = 150 m curve
function T.stiff_creep_is_integrated_implicitly(t)
  local track = ferro.track { gauge = 1.435, rail = ferro.profile.uic60 { incline = 1 / 40 }, ferro.straight { length = 100 },
    ferro.transition { length = 30, radius = 150, cant = 0.1, shape = "bloss" }, ferro.curve { length = 300, radius = 150, cant = 0.1 } }
  for _, V in ipairs { 6, 11 } do
    local sim = ferro.simulation { vehicle = manchester_on_wheels(), track = track, speed = V, dt = 1.5e-3, contact = "multi-hertz" }
    local ok, err = pcall(sim.run, sim, { distance = 200, progress = false })
    t.check(ok, string.format("%g m/s at dt = 1.5 ms through the curve: %s", V, tostring(ok or err)))
  end
end

function T.creepages_are_well_posed_at_rest_and_in_reverse(t)
  local v = manchester_on_wheels()
  for _, V in ipairs { 0, 0.01, -0.044 } do
    local sim = ferro.simulation { vehicle = v, track = rail_1in40(), speed = V, contact = "multi-hertz", creep = "polach" }
    sim:set { ["1.1.1.y"] = 0.001 }
    sim:run { time = 0.5, progress = false }
    local xi = sim:get("1.1.1.L.xi")
    t.check(xi == xi and math.abs(xi) < 1, string.format("V = %g m/s: finite creepage %g", V, xi))
  end
end

return T
