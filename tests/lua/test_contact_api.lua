-- The contact API from Lua: EN 15302 conicity when the limit cycle leaves the Δr table, a cone
-- profile's geometry with the roll free, the lateral reach (dy_max) of a simulation's contact tables,
-- one FASTSIM default for simulations and geo:solve (checked against CONTACT on the Manchester
-- A-2.2 case), and geo:solve's one-wheel problem on either wheel.
local T = {}

local contact = require "ferro.contact"

-- EN 15302 Annex E case E5: wheels R-UIC519-A, diameters 920 mm (right) / 918 mm (left), rail
-- S-UIC519-A, Δr tabulated over +-8.5 mm: the cycle at 8.2 mm amplitude is centred off y = 0 and does
-- not fit; the error names the amplitude and how far the table reaches
function T.conicity_beyond_the_table_is_an_error(t)
  local w = ferro.profile.load(t.data("en15302/profile_RUIC519A.txt"), { kind = "wheel", unit = "mm" })
  local r = ferro.profile.load(t.data("en15302/profile_SUIC519A.txt"), { kind = "rail", unit = "mm", top_at_origin = true })
  local g = ferro.contact_geometry { wheel = w, rail = r, r0 = 0.459, r0_right = 0.460, dy_max = 0.0085,
                                     ddy = 1e-5, no_roll = true, r_band = 1e-6 }
  t.near(g:conicity(0.0075), 0.623, 0.05, "E5 at 7.5 mm: EN 15302 reference 0.623 +- 0.05")
  t.check_error(function() return g:conicity(0.0082) end,
    "amplitude 8.200 mm does not fit the Δr table %(y from %-8.500 to 8.500 mm: its cycles reach amplitudes up to 8.0%d%d mm%)",
    "E5 at 8.2 mm: an error naming the amplitude and the table's reach (was 0)")
end

-- a 1:40 cone on 60E1 1:40 over the default +-20 mm with the roll free: Δr = 2 gamma y / (1 - gamma
-- (r0 + R) / e) with the R300 crown and e the half contact distance (tests/c/test_contact_geometry.c)
function T.cone_profile_on_60E1(t)
  local gamma = 0.025
  local ok, g = pcall(ferro.contact_geometry, { wheel = ferro.profile.cone { conicity = gamma, r0 = 0.46 },
                                                rail = ferro.profile.uic60() })
  if not t.check(ok, "cone 1:40 on 60E1 1:40 builds: " .. tostring(g)) then return end
  for _, y in ipairs { -0.02, -0.01, 0.01, 0.02 } do
    local r = g:rigid(y)
    t.near_rel(r.dr, 2 * gamma * y / (1 - gamma * (0.46 + 0.3) / 0.75), 0.005, string.format("y = %g mm: Δr", 1e3 * y))
  end
  t.check_error(function()
    return ferro.contact_geometry { wheel = ferro.profile.cone { conicity = gamma, r0 = 0.46 },
                                    rail = ferro.profile.uic60(), dy_max = 0.07 }
  end, "no rigid contact at y = %-70.00 mm %(no wheelset roll within %+%-0.256 rad", "no roll at -70 mm: the error says so")
end

-- a lone wheelset with cone wheels on 60E1 1:40 (lone wheelsets are named 0.0.1)
local function cone_wheelset(gamma)
  local v = ferro.vehicle { name = "cone wheelset" }
  v:wheelset { mass = 1500, inertia = { 800, 100, 800 }, r0 = 0.46, wheel = ferro.profile.cone { conicity = gamma, r0 = 0.46 } }
  return v
end

-- contact_options.dy_max: the contact tables of a simulation reach y = 25 mm, where a 1:40 cone keeps
-- Δr = 2 gamma y / (1 - gamma (r0 + R) / e); with the default +-20 mm the lookup stops at 20 mm
function T.simulation_sets_the_reach_of_its_contact_tables(t)
  local gamma, y = 0.025, 0.025
  local track = ferro.track { rail = ferro.profile.uic60 { incline = 1 / 40 } }
  local v = cone_wheelset(gamma)
  local ok, err = pcall(ferro.simulation, { vehicle = v, track = track, contact = "multi-hertz", creep = "fastsim",
                                            contact_options = { dy_max = 0.03 } })
  t.check(ok, "ferro.simulation takes contact_options.dy_max: " .. tostring(err))
  local okh, h = pcall(contact.for_vehicle, v, track, "multi-hertz", "fastsim", 0.3, { dy_max = 0.03 }, "test")
  if not t.check(okh, "the set-up of the simulation: " .. tostring(h)) then return end
  local r = h:solve(1, { y = y, load = 10e3, speed = 2, r0 = 0.46 })
  t.near_rel(r.left.r - r.right.r, 2 * gamma * y / (1 - gamma * (0.46 + 0.3) / 0.75), 0.01, "Δr at y = 25 mm from the tables")
  for _, bad in ipairs { -0.01, 0, 0.2, 0 / 0 } do
    t.check_error(function()
      return ferro.simulation { vehicle = v, track = track, contact = "multi-hertz", contact_options = { dy_max = bad } }
    end, "dy_max", "dy_max = " .. tostring(bad) .. " is refused, naming the field")
  end
end

-- contact_options.implicit_speed: a speed >= 0 is taken, anything else refused naming the field
function T.implicit_speed_is_an_option(t)
  local track = ferro.track { rail = ferro.profile.uic60 { incline = 1 / 40 } }
  local v = cone_wheelset(0.025)
  local ok, err = pcall(ferro.simulation, { vehicle = v, track = track, contact = "cone", contact_options = { implicit_speed = 0 } })
  t.check(ok, "implicit_speed = 0 is taken: " .. tostring(err))
  for _, bad in ipairs { -1, 0 / 0, 1 / 0 } do
    t.check_error(function()
      return ferro.simulation { vehicle = v, track = track, contact = "cone", contact_options = { implicit_speed = bad } }
    end, "field 'implicit_speed' must be a finite speed >= 0", "implicit_speed = " .. tostring(bad) .. " is refused, naming the field")
  end
end

-- A-2.2 (S1002 on 60E1 1:40) left wheel against CONTACT, as in test_contact_benchmark.lua
local function a22(t)
  t.data("contact_benchmark/A22_CONTACT_left.txt")   -- skips without the reference data
  local M = dofile("scripts/validate_a22.lua")
  return M.read()
end
local A22_E = 2 * 82e9 * 1.28

-- the set-up a simulation builds (contact_options without fastsim_flex) and geo:solve share one
-- FASTSIM default, the one that holds FX within 5 % of CONTACT over A-2.2 (y >= 2 mm)
function T.simulation_and_solve_share_the_validated_fastsim(t)
  local track = ferro.track { rail = ferro.profile.uic60 { incline = 1 / 40 } }
  local v = ferro.vehicle { name = "S1002 wheelset" }
  v:wheelset { mass = 1500, inertia = { 800, 100, 800 }, r0 = 0.46, wheel = ferro.profile.s1002() }
  local h = contact.for_vehicle(v, track, "multi-hertz", "fastsim", 0.3, { E = A22_E, nu = 0.28, k_serial = 1e15 }, "test")
  local ws
  for _, b in ipairs(v.bodies) do if b.level == 3 then ws = b end end
  local g = contact.wheelset_geometry(ws, track)
  local worst_sim, worst_solve = 0, 0
  for _, ref in ipairs(a22(t)) do
    if ref.y >= 2 then
      local q = { y = -1e-3 * ref.y, yaw = -ref.yaw, roll = ref.roll, omega = -ref.vpitch, load = 10e3, speed = 2, r0 = 0.46 }
      local rs = h:solve(1, q)
      local rg = g:solve { y = q.y, yaw = q.yaw, roll = q.roll, omega = q.omega, load = 10e3, speed = 2, mu = 0.3,
                           creep = "fastsim", E = A22_E, nu = 0.28 }
      worst_sim = math.max(worst_sim, math.abs(-rs.left.Fx / ref.FX - 1))
      worst_solve = math.max(worst_solve, math.abs(-rg.left.Fx / ref.FX - 1))
    end
  end
  t.check(worst_sim < 0.05, string.format("simulation set-up: FX within %.1f %% of CONTACT (limit 5 %%)", 100 * worst_sim))
  t.check(worst_solve < 0.05, string.format("geo:solve: FX within %.1f %% of CONTACT (limit 5 %%)", 100 * worst_solve))
end

-- the one-wheel problem (roll prescribed) on the right wheel of the mirrored A-2.2 case (y, yaw and
-- roll change sign) gives the left wheel's contact; FX against CONTACT as on the left
function T.solve_balances_either_wheel(t)
  local g = ferro.contact_geometry { wheel = ferro.profile.s1002(), rail = ferro.profile.uic60 { incline = 1 / 40 },
                                     r0 = 0.46 }
  local function solve(ref, sign, wheel)
    return g:solve { y = -sign * 1e-3 * ref.y, yaw = -sign * ref.yaw, roll = sign * ref.roll, omega = -ref.vpitch,
                     load = 10e3, speed = 2, mu = 0.3, creep = "fastsim", E = A22_E, nu = 0.28, wheel = wheel }
  end
  for _, ref in ipairs(a22(t)) do
    if ref.y >= 2 then
      local ok, rr = pcall(solve, ref, -1, "right")
      local tag = string.format("y = %.1f mm: ", ref.y)
      if not t.check(ok, tag .. "wheel = \"right\" accepted: " .. tostring(rr)) then return end
      local rl = solve(ref, 1, "left")
      local L, R = rl.left, rr.right
      t.near_rel(R.Q, 10e3, 1e-6, tag .. "right wheel load balanced")
      t.near_rel(R.N, L.N, 1e-6, tag .. "N right = N left")
      t.near_rel(R.Fx, L.Fx, 1e-4, tag .. "Fx right = Fx left")
      t.near_rel(R.Fy, -L.Fy, 1e-4, tag .. "Fy right = -Fy left (lateral, mirrored)")
      t.near_rel(R.Y, L.Y, 1e-4, tag .. "Y right = Y left (towards the field side)")
      t.near_rel(R.a * R.b, L.a * L.b, 1e-4, tag .. "patch size right = left")
      t.near(rr.z, rl.z, 1e-9, tag .. "same height")
      t.near_rel(-R.Fx, ref.FX, 0.10, tag .. "FX right against CONTACT's left")
    end
  end
  t.check_error(function() return g:solve { y = 0.005, load = 10e3, wheel = "middle", roll = 0 } end,
                "wheel", "wheel = \"middle\" is refused")
  t.check_error(function() return g:solve { y = 0.005, load = 10e3, wheel = "right" } end,
                "roll", "wheel without roll is refused")
end

-- the registries come from the engine (contact_param.c, creep_law.h) and every value out of range is
-- refused by the engine with the field named, what it must be and what it got
function T.registries_and_engine_checks(t)
  t.check(table.concat(contact.creep_laws, ",") == "linear,she,polach,fastsim", "creep laws from the engine")
  t.check(table.concat(contact.models, ",") == "cone,multi-hertz,semi-hertz,table,multi-hertz-strips", "contact models from the engine")
  t.check(table.concat(contact.fastsim_flexes, ",") == "three,one,blend", "FASTSIM variants from the engine")
  t.check(contact.defaults.E == 2.1e11 and contact.defaults.nu == 0.28 and contact.defaults.creep == "polach",
          "contact defaults from fe_contactDefaults")
  t.check(contact.defaults.cone.k_vertical == 1e9 and contact.defaults.cone.b0 == 0.75, "cone defaults")
  local g = ferro.contact_geometry { wheel = ferro.profile.s1002(), rail = ferro.profile.uic60 {} }
  t.check_error(function() return contact.setup({ g }, { nu = 0.5 }) end, "contact: field 'nu' must be >= 0 and < 0.5, got 0.5")
  t.check_error(function() return contact.setup({ g }, { fastsim_flex = "two" }) end,
                "field 'fastsim_flex' must be one of three, one, blend, got 'two'")
  t.check_error(function() return contact.setup({ g }, { creep = "kalker" }) end,
                "creep law 'kalker' unknown %(expected linear, she, polach, fastsim%)")
  t.check_error(function() return contact.setup({ {} }, { model = "cone" }) end,
                "field 'N_ref' of the cone of wheelset 1 must be > 0, got 0")
end

return T
