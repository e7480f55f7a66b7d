-- Axleboxes do not spin: a connection on a wheelset follows its x, y, z, roll and yaw but not its
-- rotation about the axle, so a bogie whose primary springs sit off the axles stands on its wheels
-- with the statically determinate wheel loads and no moment on the spin. Bodies with no load path
-- to the track are named (body and DOF) before the equilibration starts.
local T = {}

local G = 9.81
local MB, MW = 2615, 1813            -- bogie and wheelset masses [kg]

local function rails() return ferro.track { gauge = 1.435, rail = ferro.profile.uic60 { incline = 1 / 40 } } end

-- a bogie on two wheelsets (x = +-1.28) whose primary springs are at x = xf (front) and xr (rear)
-- from the bogie's CoG, i.e. off the axles by xf - 1.28 and xr + 1.28
local function bogie_on_wheels(xf, xr)
  local v = ferro.vehicle { name = "offset-springs" }
  local bog = v:carbody { mass = MB, inertia = { 1722, 1476, 3067 }, h = 0.6 }
  local w = {}
  for k, x in ipairs { 1.28, -1.28 } do
    w[k] = bog:wheelset { x = x, mass = MW, inertia = { 1120, 112, 1120 }, r0 = 0.46,
                          wheel = ferro.profile.s1002(), flange_back = 1.360 }
  end
  local function primary(x)
    return ferro.spring { name = "primary", at = { x, 1.0, 0 }, k = { 31.4e6, 3.7e6, 1.22e6 }, c = { 15e3, 2e3, 4e3 } }
  end
  v:connect(bog, w[1], primary(xf), { mirror = "y" })
  v:connect(bog, w[2], primary(xr), { mirror = "y" })
  return v
end

-- the bogie is a beam on two supports: F_front (xf - xr) = W_b (0 - xr); each wheel carries half
-- of its wheelset's weight and of the spring force on that axle
local function check_static_loads(t, xf, xr)
  local v = bogie_on_wheels(xf, xr)
  local ok, err = pcall(v.equilibrate, v, { contact = "multi-hertz", track = rails() })
  if not t.check(ok, string.format("springs at x = %g, %g: equilibrium reached", xf, xr)) then
    print("#   " .. tostring(err))
    return
  end
  local Wb = MB * G
  local Ff = Wb * (-xr) / (xf - xr)
  local expect = { ["1.0.1"] = (MW * G + Ff) / 2, ["1.0.2"] = (MW * G + Wb - Ff) / 2 }
  local sim = ferro.simulation { vehicle = v, track = rails(), contact = "multi-hertz", creep = "polach" }
  for ws, q in pairs(expect) do
    for _, side in ipairs { "L", "R" } do
      local name = ws .. "." .. side
      t.near_rel(sim:get(name .. ".Q"), q, 1e-3, string.format("%s: Q = %.1f N within 0.1 %%", name, q))
      t.check(math.abs(sim:get(name .. ".Fx")) < 1e-3 * q,
              string.format("%s: no longitudinal creep force holds a spin moment (Fx = %.3g N)", name, sim:get(name .. ".Fx")))
    end
    t.near(sim:get(ws .. ".ddchi"), 0, 1e-6, ws .. ": the spin DOF is not loaded at rest")
    t.near(v:static(ws)[5], 0, 1e-9, ws .. ": no static spin displacement")
  end
end

function T.springs_inboard_of_the_axles(t) check_static_loads(t, 1.0, -1.0) end
function T.springs_off_the_axles_unequal_loads(t) check_static_loads(t, 1.0, -1.43) end

-- a wheelset point at an arm r moves with the wheelset's x, y, z, roll and yaw but not its spin
function T.connection_kinematics_on_a_wheelset(t)
  local v = ferro.vehicle { name = "kin" }
  local bog = v:carbody { mass = MB, inertia = { 1722, 1476, 3067 }, h = 0.6 }
  local w = bog:wheelset { x = 1.28, mass = MW, inertia = { 1120, 112, 1120 }, r0 = 0.46 }
  local k = { 1e6, 2e6, 3e6 }
  local kr = { 4e6, 5e6, 6e6 }
  v:connect(bog, w, ferro.spring { name = "p", at = { 0, 1.0, 0 }, k = k, kr = kr })
  local sim = ferro.simulation { vehicle = v }
  local q = { x = 1e-3, y = 2e-3, z = 3e-3, phi = 4e-3, chi = 0.5, psi = 6e-3 }
  local set = {}
  for d, x in pairs(q) do set["1.0.1." .. d] = x end
  sim:set(set)
  local r = { 0 - 1.28, 1.0, 0.6 - 0.46 }            -- the point from the wheelset's CoG
  local u = { q.x - q.psi * r[2], q.y + q.psi * r[1] - q.phi * r[3], q.z + q.phi * r[2] }
  for i, d in ipairs { "dx", "dy", "dz" } do
    t.near(sim:get("p/1-1.0.1." .. d), u[i], 1e-12, d .. " follows x, y, z, roll and yaw, not the spin")
  end
  t.near(sim:get("p/1-1.0.1.dphi"), q.phi, 1e-12, "relative roll is the wheelset's roll")
  t.near(sim:get("p/1-1.0.1.dchi"), 0, 1e-12, "relative pitch does not see the spin")
  t.near(sim:get("p/1-1.0.1.dpsi"), q.psi, 1e-12, "relative yaw is the wheelset's yaw")
  -- virtual work: the generalised forces on the wheelset are J^T f (no spin moment), on the
  -- bogie the opposite at its own arm (the track frame and gravity are off at rest: g = 0 here)
  local f = {}
  for i, d in ipairs { "Fx", "Fy", "Fz", "Mx", "My", "Mz" } do f[i] = sim:get("p/1-1.0.1." .. d) end
  t.near(f[3], -k[3] * u[3], 1e-6, "the force is the spring's")
  local Q = { f[1], f[2], f[3], r[2] * f[3] - r[3] * f[2] + f[4], 0, r[1] * f[2] - r[2] * f[1] + f[6] }
  for i, d in ipairs { "x", "y", "z", "phi", "chi", "psi" } do
    local acc = sim:get("1.0.1.dd" .. d)
    local grav = (d == "z") and -G or 0
    local mass = ({ MW, MW, MW, 1120, 112, 1120 })[i]
    t.near(acc, Q[i] / mass + grav, 1e-9 * (1 + math.abs(Q[i] / mass)), "1.0.1." .. d .. ": acceleration from J^T f")
  end
end

-- bodies without a load path are named before equilibrating. A carbody on two bogies; each bogie
-- on track springs unless free_bogie names it, joined to the carbody unless its secondary is false
local function vehicle_with(opts)
  local v = ferro.vehicle { name = "paths" }
  local car = v:carbody { mass = 32000, inertia = { 56.8e3, 1970e3, 1970e3 }, h = 1.8 }
  local bogs = {}
  for j, x in ipairs { 9.5, -9.5 } do
    local bog = car:bogie { x = x, mass = MB, inertia = { 1722, 1476, 3067 }, h = 0.6 }
    bogs[j] = bog
    if opts.free_bogie ~= j then
      v:connect(v.track, bog, ferro.spring { at = { 0, 1.0, 0 }, k = { 5e6, 5e6, 2e6 } }, { mirror = "y" })
    end
    if (opts.secondary or {})[j] ~= false then
      v:connect(car, bog, ferro.spring { at = { x, 1.0, -0.8 }, k = { 160e3, 160e3, 430e3 } }, { mirror = "y" })
    end
  end
  if opts.wheelset then bogs[1]:wheelset { x = 1.28, mass = MW, inertia = { 1120, 112, 1120 }, r0 = 0.46 } end
  return v
end

function T.no_load_path_names_the_body(t)
  local v = vehicle_with { secondary = { false, false } }
  t.check_error(function() v:equilibrate() end, "body 1 has no load path to the track", "a carbody on nothing")
  v = vehicle_with { free_bogie = 1, secondary = { true, false } }
  t.check_error(function() v:equilibrate() end, "body 1.1 has no load path to the track: .* %(nor to 1%)",
                "a carbody on a bogie that stands on nothing: the bogie is named, then the carbody", false)
  v = vehicle_with { free_bogie = 1 }
  t.check_error(function() v:equilibrate() end, "body 1.1 has no stiffness in x, z that carries the weight of 1 ",
                "a carbody on two bogies, one on nothing: the carbody pivots about the other's secondary", true)
  v = vehicle_with { wheelset = true }
  t.check_error(function() v:equilibrate() end, "body 1.1.1 has no load path to the track.*contact",
                "a wheelset without contact and without a connection: named, and the contact suggested")
end

function T.no_stiffness_in_a_loaded_dof_names_it(t)
  local v = ferro.vehicle { name = "pitch" }
  v:carbody { mass = 1000, inertia = { 100, 100, 100 }, h = 1.0 }
  v:connect(v.track, v:body("1"), ferro.spring { at = { 2.0, 0, 0 }, k = { 0, 0, 1e6 } })
  v:connect(v.track, v:body("1"), ferro.spring { at = { 0, 0, 0 }, k = { 1e6, 1e6, 0 } })
  t.check_error(function() v:equilibrate() end, "body 1 has no stiffness that carries its weight in x, z, chi",
                "one vertical spring off the CoG: pitch free and loaded")
  -- the same with a second vertical spring is fine
  v:connect(v.track, v:body("1"), ferro.spring { at = { -2.0, 0, 0 }, k = { 0, 0, 1e6 } })
  local ok, err = pcall(v.equilibrate, v)
  t.check(ok, "two vertical springs carry it: " .. tostring(err))
  if ok then t.near_rel(v:static("1")[3], -1000 * G / 2e6, 1e-3, "static deflection W / 2k") end
end

return T
