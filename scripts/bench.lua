-- make bench: the reference runs (doc/benchmarks.md). Prints steps per second,
-- the cost of a step and the real-time ratio (simulated time / wall time) of each run.
-- Rows "conn<N>-<type>": one body on a base spring plus N connections of one type (cost per
-- connection and step = (us/step of the row - us/step of conn0-base) / N).
local runs = {}
local curve_run
local out = "build/bench"
os.execute("mkdir -p " .. out)

local function bench(name, v, opts)
  local sim = ferro.simulation { vehicle = v, speed = opts.speed, dt = opts.dt, track = opts.track,
                                 contact = opts.contact, creep = opts.creep }
  sim:set(opts.init or {})
  sim:record { file = out .. "/" .. name .. ".csv", rate = opts.rate }
  local st = sim:run { time = opts.time, progress = false }
  sim:close()
  runs[#runs + 1] = { name = name, steps = st.steps, wall = st.wall, ratio = st.realtime_ratio,
                      ndof = 6 * (#v.bodies - 1), nconn = #v.conns }
end

local m1 = ferro.model("manchester1")
bench("manchester1-springs", m1, { speed = 30, dt = 2.5e-4, rate = 50, time = 40,
                                   init = { ["1.1.1.y"] = 0.002 } })

-- the same vehicle on its S1002 wheels, 60E1 rails at 1:40: contact models and creep laws
local track = ferro.track { gauge = 1.435, rail = ferro.profile.uic60 { incline = 1 / 40 } }
local contact_runs = {}
for _, c in ipairs { { "multi-hertz", "polach" }, { "multi-hertz", "she" }, { "multi-hertz", "fastsim" },
                     { "cone", "she" }, { "cone", "polach" } } do
  local mc = ferro.model("manchester1", { contact = c[1], creep = c[2] })
  local name = string.format("manchester1-%s-%s", c[1] == "cone" and "cone" or "mhz", c[2])
  bench(name, mc, { speed = 30, dt = 2.5e-4, rate = 50, time = 40, track = track, contact = c[1], creep = c[2],
                    init = { ["1.1.1.y"] = 0.002 } })
  contact_runs[#contact_runs + 1] = runs[#runs]
end
local springs_run = runs[1]

-- the same run (multi-Hertzian, Polach) through a curve with transitions and over irregularities
-- the cost of the track frame terms, the geometric terms and the rail irregularities
do
  local V, R = 30, 1200
  local h = 1.5 * math.sin(math.atan(V * V / (9.81 * R)))
  local curved = ferro.track { gauge = 1.435, rail = ferro.profile.uic60 { incline = 1 / 40 },
    ferro.straight { length = 50 }, ferro.transition { length = 100, radius = R, cant = h, shape = "bloss" },
    ferro.curve { length = 1100, radius = R, cant = h },
    irregularities = ferro.irregularities.psd { spectrum = "ERRI-B176-low", seed = 1, length = 1250 } }
  local mc = ferro.model("manchester1", { contact = "multi-hertz" })
  bench("manchester1-mhz-polach-curve", mc, { speed = V, dt = 2.5e-4, rate = 50, time = 40, track = curved,
                                              contact = "multi-hertz", creep = "polach", init = {} })
  curve_run = runs[#runs]
  -- and with co-running rail masses under every wheel ("rail roll", VOCO paper Table 1)
  local roll = ferro.track { gauge = 1.435, rail = ferro.profile.uic60 { incline = 1 / 40 },
                             ferro.straight { length = 1300 }, rail_support = true }
  local mr = ferro.model("manchester1", { contact = "multi-hertz", equilibrate = false })
  mr:equilibrate { contact = "multi-hertz", track = roll }
  bench("manchester1-mhz-polach-railroll", mr, { speed = V, dt = 2.5e-4, rate = 50, time = 40, track = roll,
                                                 contact = "multi-hertz", creep = "polach", init = { ["1.1.1.y"] = 0.002 } })
end

local y25 = ferro.model("y25wagon")
bench("y25wagon-springs", y25, { speed = 20, dt = 2.5e-4, rate = 50, time = 40,
                                 init = { ["1.1.1.y"] = 0.002, ["1.dphi"] = 0.01, ["1.1.dpsi"] = 0.02 } })

-- cost per connection type: a 20 t body on a base spring-damper, plus N elements of a type
-- between the track and the body, all active (the body oscillates through their ranges)
local N = 400
local rig_types = {
  { "base", nil },
  { "spring", function() return ferro.spring { k = { 1e5, 1e5, 1e5 }, c = { 1e3, 1e3, 1e3 } } end },
  { "friction", function(base) return ferro.friction { dir = { 1, 0.2, 0 }, ks = 5e7, mu = 0.3, F0 = 20,
                                                         load_from = base, load = "|F|", gain = 1e-3 } end },
  { "friction_plane", function(base) return ferro.friction_plane { normal = { 0, 0, 1 }, ks = 5e7, mu = 0.3, F0 = 20,
                                                                   load_from = base, load = "|F|", gain = 1e-3 } end },
  { "friction_rot", function() return ferro.friction_rotational { ks = 5e6, mu = 0.3, radius = 0.1, F0 = 200 } end },
  { "bumpstop", function() return ferro.bumpstop { dir = { 1, 0, 0 }, gap = 0.01,
      table = { { 0.02, 100 }, { 0.03, 300 }, { 0.04, 600 }, { 0.05, 1000 } } } end },
  { "damper", function() return ferro.damper { dir = { 1, 0.2, 0 }, c = 1e3, ks = 1e6, blowoff = 50, c2 = 1e2 } end },
  { "airspring", function() return ferro.airspring { k1 = 1e4, k2 = 2e4, c = 1e3, kx = 1e3, ky = 1e3, cy = 1e2 } end },
}
for _, rt in ipairs(rig_types) do
  local v = ferro.vehicle { name = "rig", gravity = 0 }
  local car = v:carbody { mass = 20000, inertia = { 2e4, 2e4, 2e4 }, h = 0 }
  local base = v:connect(v.track, car, ferro.spring { name = "base", k = { 1e6, 1e6, 1e6 },
                                                       kr = { 1e6, 1e6, 1e6 }, c = { 2e3, 2e3, 2e3 } })
  if rt[2] then for _ = 1, N do v:connect(v.track, car, rt[2](base)) end end
  bench(string.format("conn%d-%s", rt[2] and N or 0, rt[1]), v, { dt = 2.5e-4, rate = 50, time = 10,
        init = { ["1.dx"] = 0.3, ["1.dy"] = 0.2, ["1.dz"] = 0.1, ["1.dpsi"] = 0.3 } })
end

print(string.format("%-28s %5s %5s %9s %8s %12s %9s %10s", "run", "DOF", "conn", "steps", "wall s",
                    "steps/s", "us/step", "real-time"))
for _, r in ipairs(runs) do
  print(string.format("%-28s %5d %5d %9d %8.3f %12.0f %9.3f %9.0fx", r.name, r.ndof, r.nconn, r.steps,
                      r.wall, r.steps / r.wall, 1e6 * r.wall / r.steps, r.ratio))
end
-- contact cost per wheel and step: the step of the vehicle on its wheels less the step of the same
-- vehicle on track springs (which also carries the 8 wheel springs), over 8 wheels
print()
local straight = contact_runs[1]
print(string.format("curve R = 1200 m with irregularities: %.3f us/step, straight: %.3f us/step (the wheelsets run",
  1e6 * curve_run.wall / curve_run.steps, 1e6 * straight.wall / straight.steps))
print("off-centre in the curve, on one contact zone a wheel instead of two: the share of the track terms")
print("themselves is measured in instructions, doc/benchmarks.md)")
print()
print(string.format("%-28s %14s", "contact evaluation", "us/wheel/step"))
for _, r in ipairs(contact_runs) do
  local us = 1e6 * (r.wall / r.steps - springs_run.wall / springs_run.steps) / 8
  print(string.format("%-28s %14.3f", r.name, us))
end
