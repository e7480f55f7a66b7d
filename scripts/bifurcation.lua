-- Nonlinear critical speed of the Manchester benchmark vehicle 1 (S1002 wheels on 60E1 rails at
-- 1:40, multi-Hertzian contact, Polach's creep law): hunting at 100 m/s after a 6 mm kick, then the
-- limit cycle followed down by a ladder of 10 s constant-speed runs (each from the state the last
-- ended in) and by a 300 s ramp-down; prints both diagrams and the speed where the cycle collapses.
-- Usage: ferro scripts/bifurcation.lua [diagram.csv]
local v = ferro.model("manchester1", { contact = "multi-hertz" })
local track = ferro.track { gauge = 1.435, rail = ferro.profile.uic60 { incline = 1 / 40 }, ferro.straight { length = 1e6 } }
local channels = { "1.1.1.y", "1.1.2.y", "1.1.y", "1.y" }
local V0, V1 = 100, 40

local function hunting()
  local sim = ferro.simulation { vehicle = v, track = track, speed = V0, contact = "multi-hertz", creep = "polach" }
  sim:set { ["1.1.1.y"] = 0.006 }
  sim:run { time = 10, progress = false }
  return sim
end

local speeds = {}
for V = V0, V1, -2 do speeds[#speeds + 1] = V end
local t0 = os.clock()
local ladder = ferro.bifurcation.ladder(hunting(), { speeds = speeds, time = 10, window = 2, channels = channels })
print(ladder)
print(string.format("(%d rungs of 10 s: %.1f s of processor time)\n", #ladder.speed, os.clock() - t0))
t0 = os.clock()
local ramp = ferro.bifurcation.ramp(hunting(), { to = V1, time = 300, window = 2, channels = channels })
print(string.format("ramp-down %g -> %g m/s over 300 s: the cycle of %s collapses at %s (%.1f s of processor time)",
                    V0, V1, channels[1], ramp.collapse and string.format("%.2f m/s (%.0f km/h)", ramp.collapse, ramp.collapse * 3.6) or "no speed",
                    os.clock() - t0))
if arg[1] then
  ladder:csv(arg[1])
  print("ladder diagram written to " .. arg[1])
end
