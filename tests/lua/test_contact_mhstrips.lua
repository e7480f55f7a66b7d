-- The multi-Hertzian contact from strips (contact = "multi-hertz-strips") against the full
-- semi-Hertzian model (contact = "semi-hertz") it is a reduction of: the wheel's normal force and
-- its creep forces FX, FS (sums over its patches) within 5 % of the semi-Hertzian ones on the
-- Manchester contact benchmark A-2.2 (left wheel, every lateral position, CONTACT's inputs) and on
-- flange contact of S1002 on 60E1 1:40 (lateral shifts 5 to 9 mm at 2 and 6 mrad of yaw, free
-- rolling, both wheels balanced at 50 kN); where a semi-Hertzian force is below 10 % of mu N the
-- tolerance is 5 % of mu N (y = 0 of A-2.2, conformal: FX = 53 N of the semi-Hertzian model against
-- CONTACT's 0.3 N; 44 N of it is the spin on the strips' patch, which an ellipse under spin has not,
-- and FX moves by 341 N per mm of the patch's position: see a22_conformal_force_centre).
local T = {}

local function geometry()
  return ferro.contact_geometry { wheel = ferro.profile.s1002(), rail = ferro.profile.uic60 { incline = 1 / 40 },
                                  gauge = 1.435, flange_back = 1.360, r0 = 0.46 }
end

-- the wheel's totals over its patches: normal force, creep forces on the rail (as CONTACT gives them)
local function totals(wheel)
  local t = { N = 0, FX = 0, FS = 0, n = #wheel, Y = wheel.Y, Q = wheel.Q }
  for _, p in ipairs(wheel) do t.N, t.FX, t.FS = t.N + p.N, t.FX - p.Fx, t.FS + p.Fy end
  return t
end

-- within 5 %; a force below 10 % of mu N within 5 % of mu N (5 % of a force near zero is no measure)
local function near_force(t, got, want, muN, tag)
  local tol = math.abs(want) > 0.1 * muN and 0.05 * math.abs(want) or 0.05 * muN
  t.near(got, want, tol, tag)
end

local function compare(t, solve, tag, mu)
  local s, x = totals(solve("semi-hertz")), totals(solve("multi-hertz-strips"))
  t.near_rel(x.N, s.N, 0.05, tag .. "normal force")
  near_force(t, x.FX, s.FX, mu * s.N, tag .. "FX")
  near_force(t, x.FS, s.FS, mu * s.N, tag .. "FS")
  return s, x
end

function T.a22_within_5_percent_of_semi_hertz(t)
  local a22 = dofile("scripts/validate_a22.lua")
  a22.reference = t.data(a22.file)   -- skips when the reference data are absent
  local g = geometry()
  local rows = a22.read()
  t.equal(#rows, 21, "21 positions y = 0 .. 10 mm")
  for _, ref in ipairs(rows) do
    compare(t, function(model)
      return g:solve { y = -1e-3 * ref.y, yaw = -ref.yaw, roll = ref.roll, omega = -ref.vpitch, load = 10e3,
                       speed = 2, mu = 0.3, creep = "fastsim", E = 2 * 82e9 * 1.28, nu = 0.28, model = model }.left
    end, string.format("A-2.2 y = %.1f mm: ", ref.y), 0.3)
  end
end

-- A-2.2 at y = 0 (conformal, one 16 mm wide patch through the saddle with a field-side lobe): the
-- longitudinal creepage, hence FX, follows the patch's rolling radius and force centre. With the
-- ellipse's f11 = G a b C11 = 4.2 MN and the spin 0.065 1/m, 5 % of mu N (150 N) is 36 um of radius
-- (Omega dr / V) or 0.44 mm of lateral position (f11 phi dy); held here to 16 um and 0.2 mm of the
-- semi-Hertzian patch's (before: 25 um and 0.52 mm, FX 220 N against 53 N, the field-side edge put at
-- the saddle by one strip's parabola where the patch runs on through it)
function T.a22_conformal_force_centre(t)
  local a22 = dofile("scripts/validate_a22.lua")
  a22.reference = t.data(a22.file)
  local ref = a22.read()[1]
  t.equal(ref.y, 0, "the first row is y = 0")
  local g = geometry()
  local function patch(model)
    local w = g:solve { y = 0, yaw = -ref.yaw, roll = ref.roll, omega = -ref.vpitch, load = 10e3, speed = 2, mu = 0.3,
                        creep = "fastsim", E = 2 * 82e9 * 1.28, nu = 0.28, model = model }.left
    t.equal(#w, 1, model .. ": one patch")
    return w[1]
  end
  local s, x = patch("semi-hertz"), patch("multi-hertz-strips")
  t.near(x.r, s.r, 16e-6, "rolling radius at the force centre")
  t.near(x.u_rail, s.u_rail, 0.2e-3, "force centre on the rail")
  t.near(-x.Fx, -s.Fx, 0.05 * 0.3 * s.N, "FX within 5 % of mu N")
end

function T.flange_contact_within_5_percent_of_semi_hertz(t)
  local g = geometry()
  for _, yaw in ipairs { 0.002, 0.006 } do
    for ymm = 5, 9, 0.5 do
      local s = compare(t, function(model)
        return g:solve { y = 1e-3 * ymm, yaw = yaw, load = 50e3, speed = 30, mu = 0.3, creep = "fastsim",
                         model = model }.left
      end, string.format("yaw %g mrad, y = %.1f mm: ", 1e3 * yaw, ymm), 0.3)
      if ymm >= 6.5 then t.check(s.n >= 1 and s.Y > 0.5 * s.Q, "flange contact (Y > Q / 2)") end
    end
  end
end

-- y = 6.25 mm, where the flange zone takes over from the flange-root zone: the tables blend two zones
-- (flange root 0.77, flange 0.23 at 2 mrad) whose interpolated vertical gaps are not the profiles'
-- penetrations, and the semi-Hertzian strips find one lobe on the flange root (before the main strips
-- went to the maximum of the normal interpenetration: N +12 %, FS +18 % at 2 mrad, +12 % and +9 % at 6)
function T.flange_takeover_within_5_percent_of_semi_hertz(t)
  local g = geometry()
  for _, yaw in ipairs { 0.002, 0.006 } do
    compare(t, function(model)
      return g:solve { y = 6.25e-3, yaw = yaw, load = 50e3, speed = 30, mu = 0.3, creep = "fastsim", model = model }.left
    end, string.format("yaw %g mrad, y = 6.25 mm: ", 1e3 * yaw), 0.3)
  end
end

-- the model's name comes from the engine and every place that takes a contact model takes it
function T.selectable_everywhere(t)
  local contact = require("ferro.contact")
  local found = false
  for _, m in ipairs(contact.models) do found = found or m == "multi-hertz-strips" end
  t.check(found, "multi-hertz-strips among the contact models")
  local v = ferro.model("manchester1", { contact = "multi-hertz-strips" })
  local sim = ferro.simulation { vehicle = v, track = ferro.track { gauge = 1.435, rail = ferro.profile.uic60 { incline = 1 / 40 } },
                                 speed = 10, contact = "multi-hertz-strips", creep = "polach" }
  sim:run { time = 0.2, progress = false }
  local Q = sim:get("1.1.1.L.Q")
  sim:close()
  t.near_rel(Q, 54.6e3, 0.05, "a vehicle on its wheelsets: wheel load near the static 54.6 kN")
end

local function util_split(line)
  local out = {}
  for f in (line .. ","):gmatch("([^,]*),") do out[#out + 1] = f end
  return out
end

-- plasticity (contact_options.sigma_max): the Manchester vehicle kicked 4 mm aside at 30 m/s on 60E1
-- 1:40 (flange contact at first), its wheels' peak pressures recorded at 500 Hz for 0.4 s: none above
-- sigma_max = 400 MPa (elastic: 1.9 GPa), and the wheel load back near its static value all the same
-- (before the model took the option: refused, "applied by contact = \"semi-hertz\" only")
function T.plasticity_caps_the_pressure_in_a_run(t)
  local v = ferro.model("manchester1", { contact = "multi-hertz-strips" })
  local sigma = 400e6
  local function run(opts)
    local sim = ferro.simulation { vehicle = v, track = ferro.track { gauge = 1.435, rail = ferro.profile.uic60 { incline = 1 / 40 } },
                                   speed = 30, contact = "multi-hertz-strips", creep = "polach", contact_options = opts }
    sim:set { ["1.1.1.y"] = 0.004 }
    local file = t.tmpdir .. "/mhstrips_plastic.csv"
    sim:record { file = file, rate = 500, channels = { "1.1.1.y" }, contact = { "1.1.1" } }
    sim:run { time = 0.4, progress = false }
    sim:close_record()
    local Q = sim:get("1.1.1.L.Q")
    sim:close()
    local lines = io.lines(file)
    local cols, pmax, n = {}, 0, 0
    for i, name in ipairs(util_split(lines())) do
      if name:find("%.p0 %[Pa%]$") then cols[#cols + 1] = i end
    end
    for line in lines do
      local row = util_split(line)
      for _, i in ipairs(cols) do pmax = math.max(pmax, tonumber(row[i])) end
      n = n + 1
    end
    return pmax, #cols, n, Q
  end
  local pe = run(nil)
  local pp, ncol, n, Q = run { sigma_max = sigma }
  t.equal(ncol, 2, "the peak pressure of both wheels recorded")
  t.check(n > 100, "recorded rows: " .. n)
  t.check(pe > 2 * sigma, string.format("elastic peak pressure %.0f MPa", 1e-6 * pe))
  t.check(pp <= sigma * (1 + 1e-12), string.format("plastic peak pressure %.6g MPa <= 400 MPa", 1e-6 * pp))
  t.check(pp > 0.99 * sigma, "the cap is reached")
  t.near_rel(Q, 54.6e3, 0.05, "wheel load near the static 54.6 kN")
end

return T
