-- Manchester benchmark vehicle 1 (passenger coach): one carbody, two bogies, four wheelsets.
-- Data: Iwnicki (ed.), The Manchester Benchmarks for Rail Vehicle Simulation, VSD 30(3-4) 1998 and
-- VSD Suppl. 31 (1999). Values the sources leave unsure are provisional here: primary damping x / y, the secondary yaw term, the
-- anti-roll bar units.
--
-- Suspension (full): per axlebox a primary spring with its viscous damping (x / y unsure, z 4 kN s/m);
-- per bogie side a secondary spring with its yaw term and its lateral and vertical viscous dampers;
-- an anti-roll bar per bogie (ferro.antiroll, 940 kN m/rad, units assumed); a lateral bump stop per
-- bogie between carbody and bogie at 0.65 m above rail, 25 mm clearance and the published force
-- table (ferro.bumpstop, symmetric, defined around the equilibrium).
--
-- Wheels (opts.contact): nil stands each wheel on a track spring (vertical stiffness of a Hertzian
-- contact linearised at 54.5 kN, ~1.2e9 N/m, and lateral and longitudinal springs and dampers
-- standing in for the gravitational stiffness and creep damping); "multi-hertz" or "cone" puts S1002
-- wheels on 60E1 rails inclined 1:40, gauge 1435 mm, back-to-back 1360 mm (the benchmark's P8 wheel
-- and BS113A rail at 1:20 are not public), and the model is
-- equilibrated on that contact (opts.creep, opts.mu as for ferro.simulation).
local function build(opts)
  opts = opts or {}
  local v = ferro.vehicle { name = "manchester1" }
  local car = v:carbody { mass = 32000, inertia = { 56.8e3, 1970e3, 1970e3 }, h = 1.8 }
  local bog = car:bogie { x = 9.5, mass = 2615, inertia = { 1722, 1476, 3067 }, h = 0.6 }
  local ws = {}
  for k, x in ipairs { 1.28, -1.28 } do
    ws[k] = bog:wheelset { x = x, mass = 1813, inertia = { 1120, 112, 1120 }, r0 = 0.46,
                           wheel = opts.contact and ferro.profile.s1002() or nil, flange_back = 1.360 }
  end
  -- primary suspension: one spring per axlebox, lateral semi-span 1.0 m, at axle height.
  -- The benchmark's dampers are plain viscous ones (no series stiffness given) along the body axes
  -- at the spring points: they are the parallel damping of those springs (the same force law as a
  -- separate ferro.damper, at half the cost per step)
  local primary = ferro.spring { name = "primary", at = { 0, 1.0, 0 },
    k = { 31.391e6, 3.884e6, 1.220e6 }, c = { 15e3, 2e3, 4e3 } }
  for k = 1, 2 do v:connect(ws[k], bog, primary, { mirror = "y" }) end
  -- secondary suspension per bogie side: semi-span 1.0 m, height 0.8275 m above rail; springs
  -- 160 / 160 / 430 kN/m with the 10.5 kN m/rad yaw term (unsure), dampers 32 (y) and 20 (z) kN s/m
  local zsec = 0.8275 - 1.8
  v:connect(car, bog, ferro.spring { name = "secondary", at = { 9.5, 1.0, zsec },
    k = { 160e3, 160e3, 430e3 }, c = { 0, 32e3, 20e3 }, kr = { 0, 0, 10.5e3 } }, { mirror = "y" })
  -- anti-roll bar per bogie: roll stiffness 940 kN m/rad between carbody and bogie (units assumed)
  v:connect(car, bog, ferro.antiroll { name = "antiroll", at = { 9.5, 0, zsec }, k_roll = 940e3 })
  -- lateral bump stop per bogie, carbody-bogie, 0.65 m above rail: 25 mm clearance, then the
  -- published table (deflection from centre -> force), symmetric
  v:connect(car, bog, ferro.bumpstop { name = "bumpstop", at = { 9.5, 0, 0.65 - 1.8 }, dir = { 0, 1, 0 },
    gap = 0.025, table = { { 0.030, 600 }, { 0.035, 1760 }, { 0.040, 3730 }, { 0.045, 6870 },
                           { 0.050, 11580 }, { 0.055, 17170 }, { 0.060, 29200 }, { 0.065, 230000 } } })
  -- wheels on track springs
  local wheel = ferro.spring { name = "wheel", at = { 0, 0.75, 0 },
    k = { 10e6, 2.0e6, 1.2e9 }, c = { 0.5e6, 0.5e6, 1e4 } }
  if not opts.contact then
    for k = 1, 2 do v:connect(v.track, ws[k], wheel, { mirror = "y" }) end
  end
  bog:duplicate { x = -9.5 }
  if opts.equilibrate ~= false then
    v:equilibrate { contact = opts.contact, creep = opts.contact and opts.creep, mu = opts.contact and opts.mu,
                    track = opts.contact and ferro.track { gauge = 1.435, rail = ferro.profile.uic60 { incline = 1 / 40 } } }
  end
  return v
end

return build, {
  contact = "nil (wheels on track springs), \"multi-hertz\" or \"cone\": S1002 wheels on 60E1 rails at 1:40",
  creep = "the creep law with a contact (as ferro.simulation's 'creep')",
  mu = "the friction coefficient with a contact",
  equilibrate = "false: the model is returned before its static equilibrium (default true)",
}
