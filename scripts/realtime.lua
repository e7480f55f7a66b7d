-- Paced-run figures: N Manchester vehicle 1 coaches (multi-Hertzian contact, coupled by draw gear and
-- buffers when N > 1) run in real time at a frame rate; prints misses, jitter of frame starts and load.
-- usage: ferro scripts/realtime.lua [N=1] [rate=200] [time=20]
local N, rate, T = tonumber(arg[1] or 1), tonumber(arg[2] or 200), tonumber(arg[3] or 20)
local v
if N == 1 then
  v = ferro.model("manchester1", { contact = "multi-hertz" })
else
  v = ferro.model("manchester1", { contact = "multi-hertz", equilibrate = false })
  local car = v.by_name["1"]
  for i = 1, N - 1 do car:duplicate{ x = -26 * i } end
  for i = 1, N - 1 do    -- coupler 13 m behind car i's centre, to car i + 1
    v:connect(v.by_name[tostring(i)], v.by_name[tostring(i + 1)],
              ferro.coupler{ at = { -13, 0, 0.5 }, k_draw = 2e7, k_buffer = 1e7, buffer_gap = 0.01, c = 1e4,
                             k_transverse = 1e5, c_transverse = 1e3 })
  end
  v:equilibrate{ contact = "multi-hertz", track = ferro.track{ gauge = 1.435, rail = ferro.profile.uic60{ incline = 1 / 40 } } }
end
local sim = ferro.simulation{ vehicle = v, speed = 30, contact = "multi-hertz" }
sim:set{ ["1.1.1.y"] = 0.002 }
local r = sim:run{ time = T, realtime = 1, rate = rate }
local rt = r.realtime
print(string.format("coaches %d  wheelsets %d  rate %g Hz  frames %d  misses %d  jitter min %.1f / median %.1f / p99 %.1f / max %.1f us  load %.3f (max %.3f)  ratio unpaced-equivalent %.1f",
  N, 4 * N, rate, rt.frames, rt.misses, 1e6 * rt.jitter_min, 1e6 * rt.jitter_median, 1e6 * rt.jitter_p99,
  1e6 * rt.jitter_max, rt.load, rt.load_max, 1 / rt.load))
