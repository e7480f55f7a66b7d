-- make demo: Manchester benchmark vehicle 1 built from its Lua model (models/manchester1.lua) on
-- S1002 wheels, equilibrated on 60E1 rails at 1:40, then run at 30 m/s over a straight into a
-- R = 1200 m curve with its balancing cant, over ERRI B176 low-level irregularities, after a
-- lateral kick of the leading wheelset; prints the model, the static loads, the run and its speed.
local v = ferro.model("manchester1", { contact = "multi-hertz" })
print(v)
print()
print(v.equilibrium_report)
local V, R = 30, 1200
local h = 1.5 * math.sin(math.atan(V * V / (9.81 * R)))
local track = ferro.track { gauge = 1.435, rail = ferro.profile.uic60 { incline = 1 / 40 },
  ferro.straight { length = 150 }, ferro.transition { length = 100, radius = R, cant = h, shape = "bloss" },
  ferro.curve { length = 800, radius = R, cant = h },
  irregularities = ferro.irregularities.psd { spectrum = "ERRI-B176-low", seed = 1, s0 = 60, length = 990, fade = 20 } }
print(track)
os.execute("mkdir -p build")
local sim = ferro.simulation { vehicle = v, track = track, speed = V, contact = "multi-hertz", creep = "polach" }
print(string.format("static wheel loads: %.2f kN (left), %.2f kN (right) on wheelset 1.1.1",
                    sim:get("1.1.1.L.Q") / 1e3, sim:get("1.1.1.R.Q") / 1e3))
sim:set { ["1.1.1.y"] = 0.005 }
sim:record { file = "build/demo.csv", every = 0.12, channels = { "1.1.1.y", "1.y", "1.ay" }, contact = { "1.1.1" } }
print(string.format("%8s %8s %12s %12s %12s %10s", "t [s]", "s [m]", "1.1.1 y [mm]", "1.1.1.L Q [kN]", "Y/Q right", "car a_y"))
for k = 1, 10 do
  sim:run { time = 2 }
  print(string.format("%8.0f %8.0f %12.3f %12.2f %12.3f %10.3f", sim.time, sim.distance, 1e3 * sim:get("1.1.1.y"),
    sim:get("1.1.1.L.Q") / 1e3, sim:get("1.1.1.R.YQ"), sim:get("1.ay")))
end
sim:close()
print(string.format("%d steps at dt = %g s, %.0f times faster than real time; output in build/demo.csv",
  sim.stats.steps, sim.dt, sim.stats.realtime_ratio))
