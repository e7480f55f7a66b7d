-- Linear stability against hand-derived references: the Wickens-type wheelset on lateral and yaw
-- springs (linear critical speed from the eigenvalues vs the Hurwitz condition of its equations, and
-- vs the onset of hunting in time-domain runs), the Manchester vehicle 1 carbody modes vs a hand
-- calculation of its suspension, the two-axle wagon's linear critical speed vs its time-domain onset,
-- and the shape of the API (printable results, errors naming the field).
local T = {}

local G_E, G_NU = 2.1e11, 0.28
local R0, B0 = 0.46, 0.75

-- Kalker's coefficients of the cone model's reference ellipse (contact.lua builds it the same way:
-- Hertz for the wheel radius and a 0.3 m transverse rail radius at the static wheel load)
local function creep_coefficients(load)
  local a, b = ferro.core.hertz(0.5 / R0, 0.5 / 0.3, G_E, G_NU, load)
  local C11, C22 = ferro.core.kalker(a / b, G_NU)
  local G = G_E / (2 * (1 + G_NU))
  return { f11 = G * a * b * C11, f22 = G * a * b * C22 }
end

-- the Hurwitz condition of doc/stability.md ("A wheelset on springs"): the quartic
-- a4 s^4 + ... + a0 of (y, psi) with the roll kinematics q, creep f11 f22 and the gyroscopic term;
-- its critical speed is the root of H(V) = a1 a2 a3 - a1^2 a4 - a0 a3^2, found by bisection
local function hurwitz_speed(p)
  local f11, f22, b, r0, g = p.f.f11, p.f.f22, B0, R0, p.gamma
  local q = 1 / (1 - g * r0 / b)
  local function H(V)
    local c1, c2 = 2 * f22 * q / V, 2 * f11 * b * b / V
    local gy = p.Iy * V * q * g / (r0 * b)
    local a4 = p.m * p.I
    local a3 = p.m * c2 + p.I * c1
    local a2 = p.m * p.kpsi + p.I * p.ky + c1 * c2
    local a1 = c1 * p.kpsi + c2 * p.ky + 2 * f22 * gy
    local a0 = p.ky * p.kpsi + 4 * f11 * f22 * b * g * q / r0
    return a1 * a2 * a3 - a1 * a1 * a4 - a0 * a3 * a3, math.sqrt(a1 / a3) / (2 * math.pi)
  end
  local lo, hi = 1, 400
  assert(H(lo) > 0 and H(hi) < 0, "Hurwitz: critical speed not bracketed")
  for _ = 1, 80 do
    local mid = 0.5 * (lo + hi)
    if H(mid) > 0 then lo = mid else hi = mid end
  end
  local Vc = 0.5 * (lo + hi)
  local _, f = H(Vc)      -- on the boundary the root is s = i omega with omega^2 = a1 / a3
  return Vc, f
end

local WICKENS = { m = 1500, I = 800, Iy = 100, ky = 1e6, kpsi = 1.5e6 }

local function wickens(gamma)
  local p = setmetatable({ gamma = gamma, f = creep_coefficients(WICKENS.m * 9.81 / 2) }, { __index = WICKENS })
  local v = ferro.vehicle { name = "wickens" }
  v:wheelset { mass = p.m, inertia = { p.I, p.Iy, p.I }, r0 = R0 }
  v:connect(v.track, v:body("0.0.1"), ferro.spring { k = { 0, p.ky, 0 }, kr = { 0, 0, p.kpsi } })
  v:equilibrate { contact = "cone", contact_options = { conicity = gamma } }
  return v, p
end

local function wickens_critical(v, gamma)
  return ferro.critical_speed { vehicle = v, contact = "cone", creep = "linear", contact_options = { conicity = gamma },
                                range = { 10, 200 }, tol = 1e-3, settle = false }
end

function T.wickens_linear_critical_speed_is_the_hurwitz_value(t)
  for _, gamma in ipairs { 0.03, 0.05, 0.1 } do
    local v, p = wickens(gamma)
    local c = wickens_critical(v, gamma)
    local Vh, fh = hurwitz_speed(p)
    t.check(c.speed ~= nil, string.format("conicity %g: a critical speed in 10 to 200 m/s", gamma))
    t.near_rel(c.speed, Vh, 0.01, string.format("conicity %g: eigenvalues %.3f m/s, Hurwitz %.3f m/s, within 1 %%",
                                                 gamma, c.speed or 0, Vh))
    -- at the critical speed the pair is on the imaginary axis, at the frequency of the Hurwitz boundary
    t.check(math.abs(c.damping) < 1e-3, string.format("conicity %g: damping %.2g at the critical speed", gamma, c.damping))
    t.near_rel(c.freq, fh, 0.02, string.format("conicity %g: frequency %.4f Hz, Hurwitz sqrt(a1 / a3) %.4f Hz, within 2 %%",
                                                gamma, c.freq, fh))
    t.check(c.mode.dofs[1].dof == "0.0.1.y", "the hunting mode is led by the lateral DOF")
  end
end

-- growth (> 1) or decay (< 1) of the lateral amplitude over the last third of a run
local function growth(v, gamma, V)
  local sim = ferro.simulation { vehicle = v, speed = V, contact = "cone", creep = "linear", dt = 1e-4,
                                 contact_options = { conicity = gamma } }
  local y0 = 1e-4
  sim:set { ["0.0.1.y"] = y0, ["0.0.1.phi"] = gamma * y0 / (B0 - gamma * R0) }
  local peaks, T_end = {}, 6
  for i = 1, 300 do
    sim:run { time = T_end / 300, progress = false }
    peaks[i] = math.abs(sim:get("0.0.1.y"))
  end
  sim:close()
  local function max_of(a, b) local m = 0 for i = a, b do m = math.max(m, peaks[i]) end return m end
  return max_of(201, 300) / max_of(101, 200)
end

function T.wickens_time_domain_onset_is_the_linear_critical_speed(t)
  local gamma = 0.05
  local v = wickens(gamma)
  local Vc = wickens_critical(v, gamma).speed
  local lo, hi = 0.95 * Vc, 1.05 * Vc
  t.check(growth(v, gamma, lo) < 1 and growth(v, gamma, hi) > 1,
          string.format("decays at %.2f m/s, grows at %.2f m/s", lo, hi))
  for _ = 1, 7 do
    local mid = 0.5 * (lo + hi)
    if growth(v, gamma, mid) > 1 then hi = mid else lo = mid end
  end
  local Vs = 0.5 * (lo + hi)
  t.near_rel(Vs, Vc, 0.02, string.format("onset in runs %.3f m/s vs linear critical speed %.3f m/s, within 2 %%", Vs, Vc))
end

-- Manchester vehicle 1 with its viscous dampers taken out (the hand calculation gives undamped natural
-- frequencies): the model file loaded with ferro.spring's damping dropped
local function manchester_undamped()
  local env = setmetatable({}, { __index = _G })
  env.ferro = setmetatable({ spring = function(s) s.c, s.cr = nil, nil return ferro.spring(s) end }, { __index = ferro })
  local make = assert(loadfile(ferro.model_path .. "/manchester1.lua", "t", env))()
  return make {}
end

-- small dense helpers for the hand calculation
local function zeros(n) local a = {} for i = 1, n do a[i] = {} for j = 1, n do a[i][j] = 0 end end return a end
local function add_spring(K, k, B)   -- K += k B B' for a deflection B . x
  for i = 1, #K do for j = 1, #K do K[i][j] = K[i][j] + k * (B[i] or 0) * (B[j] or 0) end end
end
local function solve(A, b)           -- Gauss, A small and regular (copies)
  local n, M = #A, {}
  for i = 1, n do M[i] = {} for j = 1, n do M[i][j] = A[i][j] end M[i][n + 1] = b[i] end
  for c = 1, n do
    local p = c
    for r = c + 1, n do if math.abs(M[r][c]) > math.abs(M[p][c]) then p = r end end
    M[c], M[p] = M[p], M[c]
    for r = c + 1, n do
      local f = M[r][c] / M[c][c]
      for j = c, n + 1 do M[r][j] = M[r][j] - f * M[c][j] end
    end
  end
  local x = {}
  for i = n, 1, -1 do
    local s = M[i][n + 1]
    for j = i + 1, n do s = s - M[i][j] * x[j] end
    x[i] = s / M[i][i]
  end
  return x
end
-- the stiffness seen by the first nc DOFs when the others carry no inertia (static condensation)
local function condense(K, nc)
  local n = #K
  local Kuu, out = {}, {}
  for i = nc + 1, n do Kuu[i - nc] = {} for j = nc + 1, n do Kuu[i - nc][j - nc] = K[i][j] end end
  for i = 1, nc do
    out[i] = {}
    for j = 1, nc do
      local col = {}
      for r = nc + 1, n do col[r - nc] = K[r][j] end
      local x = solve(Kuu, col)
      local s = K[i][j]
      for r = nc + 1, n do s = s - K[i][r] * x[r - nc] end
      out[i][j] = s
    end
  end
  return out
end
-- the two natural frequencies [Hz] of a 2 x 2 stiffness on diagonal masses
local function two_frequencies(K, m1, m2)
  local a, b, c = m1 * m2, -(K[1][1] * m2 + K[2][2] * m1), K[1][1] * K[2][2] - K[1][2] * K[2][1]
  local d = math.sqrt(b * b - 4 * a * c)
  return math.sqrt((-b - d) / (2 * a)) / (2 * math.pi), math.sqrt((-b + d) / (2 * a)) / (2 * math.pi)
end

-- Hand calculation (doc/stability.md, "Carbody modes of the Manchester vehicle"): the carbody on its
-- two bogies, the bogies and wheelsets as massless links (their own modes lie at 7 Hz and above),
-- heights above rail: carbody CoG 1.8 m, secondary springs 0.8275 m, bogie CoG 0.6 m, axles 0.46 m,
-- wheel springs at rail level. Per bogie: 2 secondary springs (k 160 / 160 / 430 kN/m at +-1 m),
-- an anti-roll bar 940 kN m/rad, 4 primary springs (31.391 / 3.884 / 1.22 MN/m at +-1 m), 4 wheel
-- springs (10 / 2 / 1200 MN/m at +-0.75 m)
local function manchester_hand()
  local n2, kz2, ky2, kx2, arb = 2, 430e3, 160e3, 160e3, 940e3
  local kz1, ky1, n1 = 1.22e6, 3.884e6, 4
  local kyw, kzw, nw = 2.0e6, 1.2e9, 4
  local M, Ix, Iy = 32000, 56.8e3, 1970e3
  local hs, hb, ha = 0.8275 - 1.8, 0.8275 - 0.6, 0.46 - 0.6   -- secondary point from carbody / bogie CoG, axle from bogie CoG
  local r = {}
  -- bounce: springs in series per bogie, two bogies
  local function series(...) local s = 0 for _, k in ipairs { ... } do s = s + 1 / k end return 1 / s end
  local kv = series(n2 * kz2, n1 * kz1, nw * kzw)
  r.bounce = math.sqrt(2 * kv / M) / (2 * math.pi)
  -- pitch: the bogies' vertical support at +-9.5 m, and the secondary longitudinal springs at hs
  r.pitch = math.sqrt((2 * kv * 9.5 ^ 2 + 2 * n2 * kx2 * hs ^ 2) / Iy) / (2 * math.pi)
  -- sway: DOFs carbody y, phi (per bogie: half of each), bogie y, phi, wheelsets' y (both alike, roll
  -- held by the stiff wheel springs); a point at height z on a body rolled by phi moves by -phi z
  local K = zeros(5)
  add_spring(K, n2 * ky2, { 1, -hs, -1, hb })                    -- secondary lateral
  add_spring(K, n2 * kz2 * 1.0 ^ 2 + arb, { 0, 1, 0, -1 })        -- secondary vertical in roll, anti-roll bar
  add_spring(K, n1 * ky1, { 0, 0, 1, -ha, -1 })                  -- primary lateral (bogie - wheelsets)
  add_spring(K, n1 * kz1 * 1.0 ^ 2, { 0, 0, 0, 1 })              -- primary vertical in roll (wheelsets do not roll)
  add_spring(K, nw * kyw, { 0, 0, 0, 0, 1 })                     -- wheel springs, lateral, at rail level
  local Kc = condense(K, 2)
  for i = 1, 2 do for j = 1, 2 do Kc[i][j] = 2 * Kc[i][j] end end   -- two bogies
  r.lower_sway, r.upper_sway = two_frequencies(Kc, M, Ix)
  return r
end

function T.manchester_carbody_modes_match_a_hand_calculation(t)
  local hand = manchester_hand()
  local sim = ferro.simulation { vehicle = manchester_undamped(), hold_speed = false }
  local md = sim:modes()
  sim:close()
  -- the carbody's modes: the largest share on one carbody DOF
  local found = {}
  for _, m in ipairs(md) do
    local d = m.dofs[1]
    if m.freq > 0.2 and d and d.share > 0.5 then
      local f = math.sqrt(m.re ^ 2 + m.im ^ 2) / (2 * math.pi)
      if d.dof == "1.z" then found.bounce = f
      elseif d.dof == "1.chi" then found.pitch = f
      elseif d.dof == "1.y" and not found.lower_sway then found.lower_sway = f
      elseif d.dof == "1.phi" and not found.upper_sway then found.upper_sway = f end
    end
  end
  for _, k in ipairs { "bounce", "pitch", "lower_sway", "upper_sway" } do
    t.check(found[k] ~= nil, k .. " found among the modes")
    t.near_rel(found[k] or 0, hand[k], 0.02, string.format("%s: modes %.4f Hz, hand calculation %.4f Hz, within 2 %%",
                                                            k, found[k] or 0, hand[k]))
  end
  t.check(found.lower_sway < found.upper_sway, "lower sway below upper sway")
end

function T.modes_are_printable_and_named(t)
  local v = wickens(0.05)
  local sim = ferro.simulation { vehicle = v, speed = 30, contact = "cone", creep = "linear",
                                 contact_options = { conicity = 0.05 } }
  local md = sim:modes()
  t.check(md.nstate == 12, "12 states: 6 positions, 6 velocities")
  t.check(#md == 8, "8 modes (4 complex pairs or real pairs of the 12 eigenvalues)")
  local text = tostring(md)
  t.check(text:find("least damped") and text:find("0.0.1.y"), "printed with the least-damped mode and its DOFs")
  local m = md[md.least]
  t.check(m.freq > 0 and m.damping > 0, "the least-damped oscillatory mode is stable at 30 m/s")
  local total = 0
  for _, d in ipairs(m.dofs) do total = total + d.share end
  t.check(total > 0.98 and total <= 1 + 1e-9, "the DOFs' shares add up to the mode's kinetic energy")
  t.check_error(function() sim:modes { stp = 1 } end, "stp")
  t.check_error(function() sim:modes { step = -1 } end, "'step'")
  -- the analysis observes: the state is as it was
  t.near(sim:get("0.0.1.y"), 0, 0, "state unchanged")
  sim:close()
end

function T.root_locus_and_critical_speed_api(t)
  local v = wickens(0.05)
  local opts = { vehicle = v, contact = "cone", creep = "linear", contact_options = { conicity = 0.05 }, settle = false }
  opts.speeds = { 20, 60, 100, 140 }
  local rl = ferro.root_locus(opts)
  t.check(#rl == 4 and rl[1].speed == 20, "one point per speed")
  t.check(rl[1].damping > rl[4].damping, "the least damping falls with speed")
  t.check(tostring(rl):find("root locus"), "printable")
  opts.speeds = nil
  opts.range = { 5, 10 }
  local c = ferro.critical_speed(opts)
  t.check(c.speed == nil and tostring(c):find("no linear critical speed"), "none in a stable range")
  opts.range = { 10, 5 }
  t.check_error(function() ferro.critical_speed(opts) end, "range")
  t.check_error(function() ferro.root_locus { vehicle = v } end, "speeds")
  opts.range, opts.speeds = nil, { 30 }
  t.check_error(function() ferro.critical_speed(opts) end, "at least 2 speeds")
  t.check_error(function() ferro.critical_speed { vehicle = 3 } end, "vehicle")
end

-- the two-axle wagon on S1002 / 60E1 1:40: runs from its settled state with the wheelsets shifted
-- apart by 0.2 mm; the relative lateral motion of the leading wheelset and the carbody sampled
local function wagon_run(v, track, V, T, n)
  local sim = ferro.simulation { vehicle = v, track = track, speed = V, contact = "multi-hertz" }
  sim:settle()
  sim:set { ["1.0.1.y"] = sim:get("1.0.1.y") + 2e-4, ["1.0.2.y"] = sim:get("1.0.2.y") - 2e-4 }
  local y = {}
  for i = 1, n do
    sim:run { time = T / n, progress = false }
    y[i] = sim:get("1.0.1.y") - sim:get("1.y")
  end
  sim:close()
  return y
end

function T.twoaxle_wagon_linear_critical_speed_is_its_time_domain_onset(t)
  local v = ferro.model("twoaxle_wagon", {})
  local track = ferro.track { gauge = 1.435, rail = ferro.profile.uic60 { incline = 1 / 40 } }
  local c = ferro.critical_speed { vehicle = v, track = track, contact = "multi-hertz", range = { 5, 100 }, tol = 0.01 }
  t.check(c.speed ~= nil and c.mode.dofs[1].dof:find("^1%.0%.[12]%.y"), "a hunting mode of the wheelsets")
  -- unstable when the motion over the last third of 8 s exceeds that of the first third
  local function grows(V)
    local y, n = wagon_run(v, track, V, 8, 400), 400
    local function max_of(a, b) local m = 0 for i = a, b do m = math.max(m, math.abs(y[i])) end return m end
    return max_of(2 * n // 3 + 1, n) > max_of(1, n // 3)
  end
  local lo, hi = 0.95 * c.speed, 1.05 * c.speed
  t.check(not grows(lo) and grows(hi), string.format("stable at %.2f m/s, hunting at %.2f m/s", lo, hi))
  for _ = 1, 7 do
    local mid = 0.5 * (lo + hi)
    if grows(mid) then hi = mid else lo = mid end
  end
  local Vs = 0.5 * (lo + hi)
  t.near_rel(Vs, c.speed, 0.02, string.format("onset in runs %.3f m/s vs linear critical speed %.3f m/s, within 2 %%", Vs, c.speed))
  -- the frequency of the lightly damped oscillation just below the critical speed, from its upward
  -- zero crossings between 0.5 and 3 s, against the mode's
  local n, T_run = 1200, 3
  local y = wagon_run(v, track, 0.99 * c.speed, T_run, n)
  local dt, first, last, count = T_run / n, nil, nil, 0
  for i = 2, n do
    local ti = i * dt
    if ti > 0.5 and y[i - 1] < 0 and y[i] >= 0 then
      local tc = ti - dt * y[i] / (y[i] - y[i - 1])
      if first then count = count + 1 else first = tc end
      last = tc
    end
  end
  local f = count > 0 and count / (last - first) or 0
  t.near_rel(f, c.freq, 0.03, string.format("oscillation in runs %.3f Hz vs the mode's %.3f Hz, within 3 %%", f, c.freq))
end

-- steady curving: the vehicle on track springs (a linear model) settled 450 m into a 1000 m curve at
-- the cant that balances 20 m/s. The operating point is steady (small residual), the carbody sits
-- inside the track under it by about the versine of its bogie centres, 9.5^2 / (2 R), and its modes
-- are those on straight track: the curve moves the operating point of a linear suspension, not its
-- stiffness
function T.modes_in_steady_curving(t)
  local v = ferro.model("manchester1", {})
  local V, R = 20, 1000
  local cant = 1.5 * math.sin(math.atan(V * V / R / 9.81))
  local curve = ferro.track { gauge = 1.435, ferro.straight { length = 50 },
    ferro.transition { length = 100, radius = R, cant = cant }, ferro.curve { length = 1000, radius = R, cant = cant } }
  local function carbody_modes(md)
    local f = {}
    for _, m in ipairs(md) do
      local d = m.dofs[1]
      if m.freq > 0.2 and d and d.share > 0.5 and d.dof:match("^1%.%a+$") and not f[d.dof] then f[d.dof] = m end
    end
    return f
  end
  local straight = ferro.simulation { vehicle = v, speed = V }
  local a = carbody_modes(straight:modes())
  straight:close()
  local sim = ferro.simulation { vehicle = v, track = curve, speed = V, start = 500 }
  t.check(sim:settle().converged, "settled in the curve")
  local md = sim:modes()
  t.check(md.residual < 0.01, string.format("steady: residual %.3g", md.residual))
  t.near(sim:get("1.y"), 9.5 ^ 2 / (2 * R), 0.003, string.format("carbody %.4f m inside, versine %.4f m", sim:get("1.y"), 9.5 ^ 2 / (2 * R)))
  local b = carbody_modes(md)
  for _, dof in ipairs { "1.y", "1.z", "1.phi", "1.chi", "1.psi" } do
    t.check(a[dof] and b[dof], dof .. " mode found on straight track and in the curve")
    if a[dof] and b[dof] then
      t.near_rel(b[dof].freq, a[dof].freq, 1e-6, dof .. ": the same frequency in the curve")
      t.near(b[dof].damping, a[dof].damping, 1e-6, dof .. ": the same damping in the curve")
    end
  end
  sim:close()
end

return T
