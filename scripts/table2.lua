-- The runs of Table 2 of the VOCO paper (Chollet, Ayasse et al., "The VOCO multibody software in the context of real time simulation", section 6): Manchester benchmark vehicle 1 (models/
-- manchester1.lua, S1002 wheels on 60E1 rails at 1:40) through a small-radius curve with transitions
-- and track irregularities at 0.044, 0.44, 4.4 and 11 m/s, output every 22 mm along the track (and
-- at 50 Hz in the fifth run), with the paper's nominal time steps and the contact sub-steps. Prints the
-- table in the paper's format, then probes which larger step diverges.
--   ./ferro scripts/table2.lua [model]      model: multi-hertz, semi-hertz, multi-hertz-strips or cone;
--   without one, the multi-Hertzian table (Polach), the semi-Hertzian one (its per-strip saturation,
--   creep "she"), then the multi-Hertzian one from strips (Polach on its ellipses)
local models = arg and arg[1] and { arg[1] } or { "multi-hertz", "semi-hertz", "multi-hertz-strips" }
local CREEP = { ["multi-hertz"] = "polach", cone = "polach", ["semi-hertz"] = "she", ["multi-hertz-strips"] = "polach" }
local out = "build/table2"
os.execute("mkdir -p " .. out)

-- curve R = 150 m with 100 mm of cant, 30 m Bloss transitions, irregularities ERRI B176 low level
local R, h = 150, 0.10
local track = ferro.track { gauge = 1.435, rail = ferro.profile.uic60 { incline = 1 / 40 },
  ferro.straight { length = 50 },
  ferro.transition { length = 30, radius = R, cant = h, shape = "bloss" },
  ferro.curve { length = 150, radius = R, cant = h },
  ferro.transition { length = 30, radius = math.huge, cant = 0, shape = "bloss" },
  ferro.straight { length = 500 },
  irregularities = ferro.irregularities.psd { spectrum = "ERRI-B176-low", seed = 7, length = 800, fade = 20 } }

local model, v

-- runs: speed, nominal step, distance run, start (vehicle reference), output
local runs = {
  { V = 0.044, dt = 1.5e-3, distance = 4, start = 60, every = 0.022 },
  { V = 0.44, dt = 1.5e-3, distance = 40, start = 45, every = 0.022 },
  { V = 4.4, dt = 1.5e-3, distance = 250, start = 0, every = 0.022 },
  { V = 11, dt = 1.0e-3, distance = 250, start = 0, every = 0.022 },
  { V = 11, dt = 1.0e-3, distance = 250, start = 0, rate = 50 },
}

local function simulate(r, dt, record)
  local sim = ferro.simulation { vehicle = v, track = track, speed = r.V, dt = dt, start = r.start,
                                 contact = model, creep = CREEP[model] or "polach" }
  if r.start > 0 then sim:settle() end      -- at most 30 s; an error if it does not settle
  if record then
    sim:record { file = string.format("%s/run_%s_%g_%s.csv", out, model, r.V, r.rate and "50Hz" or "22mm"),
                 every = r.every, rate = r.rate, contact = { "1.1.1" } }
  end
  local ok, err = pcall(sim.run, sim, { distance = r.distance, progress = false })
  local rec = sim.recording      -- the sampling used: rows fall on the step grid
  sim:close()
  return ok, err, sim, rec and (rec.rate or r.V / rec.every)
end

for im, m in ipairs(models) do
  model = m
  v = ferro.model("manchester1", { contact = model })
  if im > 1 then print() end
  print(string.format("Table 2 - %s contact (%s), Manchester vehicle 1, R = %g m curve with transitions and irregularities",
                      model, CREEP[model] or "polach", R))
  print(string.format("%-9s %10s %14s %14s %16s %16s", "variant", "speed", "nominal step", "minimal step", "output sampling", "real time ratio"))
  for i, r in ipairs(runs) do
    local ok, err, sim, hz = simulate(r, r.dt, true)
    local sampling = string.format("%.4g Hz", hz)
    if ok then
      print(string.format("%-9d %8g m/s %12.3g s %12.3g s %16s %16.2f", i, r.V, r.dt,
        sim.stats.min_substep > 0 and sim.stats.min_substep or r.dt, sampling, sim.stats.realtime_ratio))
    else
      print(string.format("%-9d %8g m/s %12.3g s   diverged: %s", i, r.V, r.dt, tostring(err)))
    end
  end

  -- larger steps: the first that diverges over the same run (or the largest tried that holds)
  print()
  print("larger nominal steps (same runs, contact sub-steps on):")
  for i = 1, 4 do
    local r = runs[i]
    local dt, verdict = r.dt, nil
    for _, f in ipairs { 2, 4, 8 } do
      local ok, err = simulate(r, r.dt * f, false)
      if not ok then verdict = string.format("diverges at dt = %g s: %s", r.dt * f, tostring(err):gsub("\n.*", "")); break end
      dt = r.dt * f
    end
    print(string.format("  %6g m/s: holds at dt = %g s%s", r.V, dt, verdict and ("; " .. verdict) or " (largest tried)"))
  end
end
