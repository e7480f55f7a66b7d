-- The connection library from Lua: constructors validate every field (messages name the script
-- line and the field), directions mirror as vectors, mirrored and duplicated elements take their
-- load from the matching connection, the anti-roll bar's roll stiffness, equilibration of linear
-- and non-linear elements (seed 4.2), save/load of the new types, and the two models.
local T = {}

local function line_pattern() return "test_connections%.lua:%d+:" end

function T.constructor_errors(t)
  local cases = {
    { function() ferro.friction { dir = { 0, 0, 0 }, ks = 1e7, mu = 0.3, F0 = 1 } end, "'dir' must not be the zero vector" },
    { function() ferro.friction { dir = { 1, 0, 0 }, ks = -1, mu = 0.3, F0 = 1 } end, "'ks' must be > 0" },
    { function() ferro.friction { dir = { 1, 0, 0 }, ks = 1e7, mu = 0.3 } end, "give a normal load" },
    { function() ferro.friction { dir = { 1, 0, 0 }, ks = 1e7, mu = 0.3, F0 = 1, gain = 2 } end, "need 'load_from'" },
    { function() ferro.friction { dir = { 1, 0, 0 }, ks = 1e7, mu = 0.3, load_from = {} } end, "'load_from' must be a connection" },
    { function() ferro.friction { dir = { 1, 0, 0 }, ks = 1e7, mu = 0.3, F0 = 1, speed = 2 } end, "unknown field 'speed'" },
    { function() ferro.friction { dir = { 1, 0 }, ks = 1e7, mu = 0.3, F0 = 1 } end, "'dir' must be a table of 3 numbers" },
    { function() ferro.friction_rotational { ks = 1e7, mu = 0.3, F0 = 1 } end, "missing field 'radius'" },
    { function() ferro.friction_plane { normal = { 1, 0, 0 }, ks = 1e7, mu = 0.0 / 0.0, F0 = 1 } end, "'mu' must be a finite number" },
    { function() ferro.bumpstop { dir = { 0, 1, 0 }, gap = 0.03, table = { { 0.02, 1 } } } end, "must lie beyond the gap" },
    { function() ferro.bumpstop { dir = { 0, 1, 0 }, gap = 0.01 } end, "either 'k'" },
    { function() ferro.bumpstop { dir = { 0, 1, 0 }, gap = 0.01, k = 1, sides = "left" } end, "'sides' must be" },
    { function() ferro.table_spring { dir = { 0, 0, 1 }, table = { { 0, 0 }, { -1, 3 } } } end, "x must increase" },
    { function() ferro.table_spring { dir = { 0, 0, 1 }, table = { { 0, 0 }, { 1, "a" } } } end, "'table%[2%]' must be a pair" },
    { function() ferro.table_spring { dir = { 0, 0, 1 }, symmetric = true, table = { { 0.1, 0 }, { 1, 3 } } } end, "starts at { 0, 0 }" },
    { function() ferro.damper { dir = { 1, 0, 0 } } end, "missing field 'c'" },
    { function() ferro.damper { dir = { 1, 0, 0 }, c = 1e3, c2 = 10 } end, "'c2' needs 'blowoff'" },
    { function() ferro.rod { k = 1e6 } end, "either 'dir' or 'to'" },
    { function() ferro.rod { at = { 1, 0, 0 }, to = { 1, 0, 0 }, k = 1e6 } end, "same point" },
    { function() ferro.antiroll { torsion = 1e6, arm = 0.3 } end, "missing field 'span'" },
    { function() ferro.antiroll { k_roll = 1e6, arm = 0.3 } end, "either 'k_roll'" },
    { function() ferro.airspring { k1 = 3e5, k2 = 6e5 } end, "orifice damping 'c'" },
    { function() ferro.coupler { k_draw = 1e6 } end, "missing field 'k_buffer'" },
    { function() ferro.rotational_spring { kr = { 1, 2 } } end, "'kr' must be a table of 3 numbers" },
  }
  for _, case in ipairs(cases) do
    t.check_error(case[1], case[2])
    t.check_error(case[1], line_pattern())       -- the message points at this script's line
  end
end

-- a carbody with a bogie; connections are made between them
local function two_bodies(gravity)
  local v = ferro.vehicle { name = "t", gravity = gravity }
  local car = v:carbody { mass = 30000, inertia = { 5e4, 1e6, 1e6 }, h = 0.6 }
  local bog = car:bogie { x = 5, mass = 2500, inertia = { 1700, 1500, 3000 }, h = 0.6 }
  return v, car, bog
end

function T.mirror_directions(t)
  local v, car, bog = two_bodies()
  local d1, d2 = v:connect(car, bog, ferro.damper { at = { 5, 1.2, 0 }, dir = { 0.3, 0.9, 0.1 }, c = 1e5, ks = 1e7 },
                           { mirror = "y" })
  t.near(d2.params.dir[2], -d1.params.dir[2], 0, "y mirror flips the lateral component")
  t.near(d2.params.dir[1], d1.params.dir[1], 0, "and keeps the longitudinal one")
  local r1, r2 = v:connect(car, bog, ferro.rod { at = { 5, 1, 0 }, to = { 6, 1.5, 0.2 }, k = 1e6 }, { mirror = "y" })
  t.near(r1.params.dir[2], 0.5 / math.sqrt(1.29), 1e-12, "rod direction from 'at' to 'to'")
  t.near(r2.params.dir[2], -r1.params.dir[2], 0)
  -- rotation axes are axial vectors: a y mirror flips their x and z components
  local f1, f2 = v:connect(car, bog, ferro.friction_rotational { at = { 5, 1, 0 }, axis = { 0.1, 0.2, 1 }, ks = 1e6,
                                                                 mu = 0.2, radius = 0.1, F0 = 1e4 }, { mirror = "y" })
  t.near(f2.params.axis[1], -f1.params.axis[1], 0)
  t.near(f2.params.axis[2], f1.params.axis[2], 0)
  t.near(f2.params.axis[3], -f1.params.axis[3], 0)
  -- a load taken from a lateral force changes sign with the mirror
  local s1 = v:connect(car, bog, ferro.spring { at = { 5, 1, 0 }, k = { 1e5, 1e5, 1e5 } }, { mirror = "y" })
  local p1, p2 = v:connect(car, bog, ferro.friction { at = { 5, 1, 0 }, dir = { 1, 0, 0 }, ks = 1e7, mu = 0.3,
                                                      load_from = s1, load = "Fy", gain = 2 }, { mirror = "y" })
  t.equal(p1.params.gain, 2)
  t.equal(p2.params.gain, -2)
  -- compiled layout: the plane's in-plane basis is orthonormal and normal to n
  local pl = v:connect(car, bog, ferro.friction_plane { at = { 5, 0.5, 0 }, normal = { 1, 1, 0 }, ks = 1e7, mu = 0.3, F0 = 1 })
  local par = v:model():array("conn_par")
  local base = 24 * (#v.conns - 1)
  local n, t1, t2 = {}, {}, {}
  for k = 1, 3 do n[k], t1[k], t2[k] = par[base + k], par[base + 3 + k], par[base + 6 + k] end
  local function dot(a, b) return a[1] * b[1] + a[2] * b[2] + a[3] * b[3] end
  t.near(dot(n, t1), 0, 1e-15)
  t.near(dot(n, t2), 0, 1e-15)
  t.near(dot(t1, t2), 0, 1e-15)
  t.near(dot(t1, t1), 1, 1e-15)
  t.check(pl.kind == "friction_plane")
end

function T.load_from_follows_mirror_and_duplicate(t)
  local v = ferro.model("y25wagon", { equilibrate = false })
  for _, name in ipairs { "lenoir/1.1.1-1.1/L", "lenoir/1.1.1-1.1/R", "lenoir/1.2.2-1.2/R",
                          "side_bearer_friction/1-1.2/R", "bowl_friction/1-1.2" } do
    local c = v:connection(name)
    t.check(c ~= nil, name)
    local expect = name:gsub("^lenoir", "nest"):gsub("^side_bearer_friction", "side_bearer"):gsub("^bowl_friction", "bowl")
    t.equal(c.load_from.name, expect)
  end
end

-- carbody on secondary springs and an anti-roll bar to a bogie held still: roll stiffness seen
-- by the carbody = 2 kz s^2 + 1 / (arm^2 / (4 span^2 kt) + 1 / (2 span^2 klink))
function T.antiroll_stiffness(t)
  local v, car, bog = two_bodies(0)
  local kz, s, kt, arm, span, klink = 430e3, 1.0, 1.2e6, 0.35, 1.1, 8e6
  v:connect(car, bog, ferro.spring { at = { 5, s, 0 }, k = { 0, 0, kz } }, { mirror = "y" })
  local arb = ferro.antiroll { at = { 5, 0, 0 }, torsion = kt, arm = arm, span = span, k_link = klink }
  v:connect(car, bog, arb)
  v:connect(v.track, bog, ferro.spring { at = { 0, 1, 0 }, k = { 1e7, 1e7, 1e7 } }, { mirror = "y" })
  local karb = 1 / (arm ^ 2 / (4 * span ^ 2 * kt) + 1 / (2 * span ^ 2 * klink))
  t.near_rel(arb.params.k_roll, karb, 1e-12)
  local sim = ferro.simulation { vehicle = v }
  local phi = 0.01
  sim:set { ["1.phi"] = phi }
  local moment = -5e4 * sim:get("1.ddphi")
  t.near_rel(moment / phi, 2 * kz * s ^ 2 + karb, 1e-9, "roll stiffness seen by the carbody")
  t.near(sim:get("antiroll/1-1.1.Fz"), 0, 1e-9, "no net vertical force from the bar")
end

-- seed 4.2: linear elements carry the static load, non-linear ones take none
function T.equilibrium_families(t)
  local v = ferro.vehicle { name = "eq" }
  local car = v:carbody { mass = 5000, inertia = { 1e3, 1e3, 1e3 }, h = 0.5 }
  local k, k1, kt = 1e6, 3e5, 7e5
  v:connect(v.track, car, ferro.spring { name = "spring", k = { 1e6, 1e6, k } })
  v:connect(v.track, car, ferro.airspring { name = "air", k1 = k1, k2 = 6e5, c = 3e4 })
  v:connect(v.track, car, ferro.table_spring { name = "table", dir = { 0, 0, 1 }, symmetric = true,
                                               table = { { 0, 0 }, { 0.1, kt * 0.1 } } })
  v:connect(v.track, car, ferro.friction { name = "fric", dir = { 0, 0, 1 }, ks = 5e7, mu = 0.3, F0 = 1e5 })
  v:connect(v.track, car, ferro.bumpstop { name = "stop", dir = { 0, 0, 1 }, gap = 0.005, k = 1e8 })
  v:connect(v.track, car, ferro.damper { name = "damper", dir = { 0, 0, 1 }, c = 1e4, ks = 1e7 })
  v:equilibrate()
  local w = 5000 * 9.81
  local z = v:static("1")[3]
  t.near_rel(z, -w / (k + k1 + kt), 1e-6, "static deflection from the linear elements only")
  t.near_rel(v:preload("spring/track-1")[3], w * k / (k + k1 + kt), 1e-6)
  t.near_rel(v:preload("air/track-1")[3], w * k1 / (k + k1 + kt), 1e-6)
  t.near_rel(v:preload("table/track-1")[3], w * kt / (k + k1 + kt), 1e-6)
  t.near(v:preload("fric/track-1")[3], 0, 0, "friction takes no preload")
  t.near(v:preload("stop/track-1")[3], 0, 0, "nor does the bump stop (the static deflection is beyond its gap)")
  t.check(z < -0.005, "the equilibrium lies beyond the stop's gap measured from the unloaded state")
  -- the run starts at rest: friction stuck at zero, the stop inside its gap (around equilibrium)
  local sim = ferro.simulation { vehicle = v }
  sim:run { time = 1, progress = false }
  t.near(sim:get("fric/track-1.Fz"), 0, 1e-3, "friction stays near zero (equilibrium residual 1e-9 of the weight)")
  t.near(sim:get("stop/track-1.Fz"), 0, 0)
  t.near(sim:get("1.z"), z, 1e-9, "stays at the equilibrium")
end

-- a progressive tabulated spring carries the load on its stiff branch
function T.table_spring_static(t)
  local v = ferro.vehicle { name = "tab" }
  local car = v:carbody { mass = 5000, inertia = { 1e3, 1e3, 1e3 }, h = 0.5 }
  v:connect(v.track, car, ferro.spring { k = { 1e6, 1e6, 0 }, kr = { 1e6, 1e6, 1e6 } })
  v:connect(v.track, car, ferro.table_spring { dir = { 0, 0, 1 }, symmetric = true,
                                               table = { { 0, 0 }, { 0.04, 40e3 }, { 0.06, 100e3 } } })
  v:equilibrate()
  t.near_rel(v:static("1")[3], -(0.04 + (5000 * 9.81 - 40e3) / 3e6), 1e-6)
end

function T.save_load_new_types(t)
  local v = ferro.model("y25wagon")
  local path = t.tmpdir .. "/y25.model"
  v:save(path)
  local w = ferro.load(path)
  local a, b = v:model():array("conn_par"), w:model():array("conn_par")
  local la, lb = v:model():array("conn_load"), w:model():array("conn_load")
  t.equal(#a, #b)
  local same = true
  for i = 1, #a do if a[i] ~= b[i] then same = false end end
  for i = 1, #la do if la[i] ~= lb[i] then same = false end end
  t.check(same, "parameters and load links read back identical")
  local function run(veh)
    local sim = ferro.simulation { vehicle = veh, speed = 20 }
    sim:set { ["1.1.1.y"] = 0.002, ["1.dphi"] = 0.02 }
    sim:run { time = 0.5, progress = false }
    return sim:get("1.phi"), sim:get("lenoir/1.1.1-1.1/L.Fz")
  end
  local p1, f1 = run(v)
  local p2, f2 = run(w)
  t.equal(p1, p2)
  t.equal(f1, f2)
end

function T.manchester_full_suspension(t)
  local v = ferro.model("manchester1")
  local kinds = {}
  for _, c in ipairs(v.conns) do kinds[c.kind] = (kinds[c.kind] or 0) + 1 end
  t.equal(kinds.antiroll, 2)
  t.equal(kinds.bumpstop, 2)
  t.equal(kinds.damper, nil, "viscous dampers are the springs' parallel damping")
  t.equal(kinds.spring, 20, "primary, secondary and wheel springs")
  t.near(v:preload("bumpstop/1-1.1")[2], 0, 0, "bump stop carries nothing at equilibrium")
  t.near_rel(v:preload("wheel/track-1.1.1/L")[3], (32000 + 2 * 2615 + 4 * 1813) * 9.81 / 8, 1e-3)
  local sim = ferro.simulation { vehicle = v, speed = 30 }
  sim:set { ["1.y"] = 0.035 }                  -- beyond the 25 mm clearance: the stops push back
  t.near(sim:get("bumpstop/1-1.1.Fy"), 1760, 1e-9, "stop force from the table at 35 mm")
  sim:run { time = 2, progress = false }
  t.check(math.abs(sim:get("1.y")) < 0.035)
end

function T.y25_wagon(t)
  for _, laden in ipairs { true, false } do
    local v = ferro.model("y25wagon", { laden = laden })
    local wagon = laden and 80.8e3 or 16e3
    local axlebox = (wagon / 8 + 1900 / 4) * 9.81
    t.near_rel(v:preload("nest/1.1.1-1.1/L")[3], axlebox, 1e-3, "nest load per axlebox")
    t.near_rel(v:preload("bowl/1-1.1")[3], -(wagon / 2) * 9.81, 1e-3, "centre bowl load")
    for _, c in ipairs(v.conns) do
      if c.kind:find("^friction") or c.kind == "bumpstop" then
        local f = v:preload(c.name)
        t.check(f[1] == 0 and f[2] == 0 and f[3] == 0, c.name .. " takes no preload")
      end
    end
    local sim = ferro.simulation { vehicle = v, speed = 20 }
    sim:set { ["1.1.1.y"] = 0.002, ["1.1.dpsi"] = 0.05 }
    sim:run { time = 0.05, progress = false }
    -- the Lenoir limit at this step is mu tan(alpha) times the nest's current load
    local lim = 0.35 * 0.25 * sim:get("nest/1.1.1-1.1/L.Fz")
    local f = math.sqrt(sim:get("lenoir/1.1.1-1.1/L.Fy") ^ 2 + sim:get("lenoir/1.1.1-1.1/L.Fz") ^ 2)
    t.check(f <= lim * (1 + 1e-12), "Lenoir force within mu N")
    sim:run { time = 5, progress = false }
    t.check(math.abs(sim:get("1.1.1.y")) < 0.01, "no divergence over 5 s")
  end
end

function T.divergence_is_reported(t)
  local v = ferro.model("y25wagon")
  local sim = ferro.simulation { vehicle = v, speed = 20, dt = 0.01 }
  sim:set { ["1.1.1.y"] = 0.002 }
  t.check_error(function() sim:run { time = 5, progress = false } end, "diverged")
end

-- Lua packing against the C layouts: forces of imposed states, one type at a time
function T.packed_layouts(t)
  local function rig(proto, state)
    local v = ferro.vehicle { name = "rig", gravity = 0 }
    local car = v:carbody { mass = 1000, inertia = { 1e3, 1e3, 1e3 }, h = 0 }
    local c = v:connect(v.track, car, proto)
    local sim = ferro.simulation { vehicle = v }
    sim:set(state)
    local f = {}
    for i, q in ipairs { "Fx", "Fy", "Fz", "Mx", "My", "Mz" } do f[i] = sim:get(c.name .. "." .. q) end
    return f
  end
  local f = rig(ferro.rod { to = { 0.6, 0.8, 0 }, k = 1e6, c = 1e3 }, { ["1.x"] = 0.001, ["1.dy"] = 0.1 })
  local tr = 1e6 * 0.0006 + 1e3 * 0.08
  t.near(f[1], -tr * 0.6, 1e-9, "rod")
  t.near(f[2], -tr * 0.8, 1e-9)
  f = rig(ferro.coupler { slack = 0.01, k_draw = 1e6, buffer_gap = 0.005, k_buffer = 2e6, k_transverse = 1e5 },
          { ["1.x"] = -0.015, ["1.y"] = 0.01 })
  t.near(f[1], 1e6 * 0.005, 1e-9, "coupler draw gear")
  t.near(f[2], -1e5 * 0.01, 1e-9, "coupler transverse")
  f = rig(ferro.coupler { slack = 0.01, k_draw = 1e6, buffer_gap = 0.005, k_buffer = 2e6 }, { ["1.x"] = 0.007 })
  t.near(f[1], -2e6 * 0.002, 1e-9, "buffers")
  f = rig(ferro.friction_rotational { ks = 1e6, mu = 0.2, radius = 0.1, F0 = 1e5 }, { ["1.psi"] = 0.001 })
  t.near(f[6], -1000, 1e-9, "centre bowl stuck")
  f = rig(ferro.friction_rotational { ks = 1e6, mu = 0.2, radius = 0.1, F0 = 1e4 }, { ["1.psi"] = 0.001 })
  t.near(f[6], -200, 1e-9, "centre bowl at its limit mu N r")
  f = rig(ferro.table_damper { dir = { 0, 0, 1 }, symmetric = true, table = { { 0, 0 }, { 0.04, 40e3 }, { 0.06, 100e3 } } },
          { ["1.dz"] = -0.05 })
  t.near(f[3], 70e3, 1e-9, "table damper")
  f = rig(ferro.rotational_spring { kr = { 1, 2, 3 }, cr = 10 }, { ["1.phi"] = 0.1, ["1.chi"] = 0.1, ["1.dpsi"] = 1 })
  t.near(f[4], -0.1, 1e-12)
  t.near(f[5], -0.2, 1e-12)
  t.near(f[6], -10, 1e-12)
  f = rig(ferro.friction { dir = { 0, 1, 0 }, ks = 1e7, mu = 0.5, F0 = 1e3, gap = 0.001 }, { ["1.y"] = 0.00105 })
  t.near(f[2], -500, 1e-9, "friction with free play")
  f = rig(ferro.airspring { k1 = 3e5, k2 = 6e5, c = 3e4, kx = 1e5, ky = 2e5, cy = 1e3, kr = { 1, 2, 3 } },
          { ["1.x"] = 0.01, ["1.y"] = 0.01, ["1.z"] = -0.01, ["1.dy"] = 1, ["1.psi"] = 1 })
  t.near(f[1], -1e3, 1e-9)
  t.near(f[2], -2e3 - 1e3, 1e-9)
  -- a sudden deflection meets k1 + k2, the reservoir relaxed over the first step: k2 exp(-dt / tau)
  -- (every get() before that step sees the same forces: evaluating them advances no state)
  t.near(f[3], 3e3 + 6e3 * math.exp(-2.5e-4 / (3e4 / 6e5)), 1e-6, "air spring k1 + relaxing k2")
  t.near(f[6], -3, 1e-12)
end

return T
