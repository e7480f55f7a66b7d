-- The cost of each contact model per wheel and step, for a count of instructions:
--   ./ferro scripts/bench_contact_models.lua <model> <creep> [time] [sigma_max]   (model "springs": no contact;
--   sigma_max [Pa]: the plastic limit of the pressure, semi-hertz and multi-hertz-strips)
--   valgrind --tool=callgrind --toggle-collect=fe_run ./ferro scripts/bench_contact_models.lua multi-hertz-strips polach 0.25
-- Manchester vehicle 1 (8 wheels, equilibrated on multi-hertz, saved once in build/) at 30 m/s on straight
-- 60E1 1:40 track, 1.1.1.y = 2 mm; contact per wheel and step = (count - count of "springs") / (8 steps).
local model, creep, T = arg[1] or "multi-hertz", arg[2] or "polach", tonumber(arg[3] or "0.25")
local sigma_max = arg[4] and tonumber(arg[4])
local saved = "build/bench_manchester1.model"
local f = io.open(saved, "r")
if f then f:close() else
  os.execute("mkdir -p build")
  ferro.model("manchester1", { contact = "multi-hertz" }):save(saved)
end
local sim
if model == "springs" then
  sim = ferro.simulation { vehicle = ferro.model("manchester1"), speed = 30, dt = 2.5e-4 }
else
  sim = ferro.simulation { vehicle = ferro.load(saved), speed = 30, dt = 2.5e-4, contact = model, creep = creep,
                           track = ferro.track { gauge = 1.435, rail = ferro.profile.uic60 { incline = 1 / 40 } },
                           contact_options = sigma_max and { sigma_max = sigma_max } or nil }
end
sim:set { ["1.1.1.y"] = 0.002 }
local st = sim:run { time = T, progress = false }
sim:close()
print(string.format("%s %s%s: %d steps, real-time ratio %.3g", model, creep,
                    sigma_max and string.format(" sigma_max %.3g Pa", sigma_max) or "", st.steps, st.realtime_ratio))
