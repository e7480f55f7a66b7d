-- Multi-Hertzian wheel loads that an engineer can sign off: the Manchester vehicle on S1002 / 60E1
-- 1:40 through the demonstration's track (straight, transition and curve over ERRI B176 low-level
-- irregularities, 30 m/s, after a 5 mm kick) and in a steady curve (R = 1000 m, 100 mm cant). The
-- irregularities span 3-150 m (0.2-10 Hz at 30 m/s), far below the wheel-rail resonance: what lies
-- above 100 Hz in a wheel load is switching noise of the contact, and must be small; the extremes
-- must not depend on the step.
local T = {}

local WHEELS = { "1.1.1", "1.1.2", "1.2.1", "1.2.2" }
local RATE = 2000   -- Hz: a whole number of steps at both dt = 2.5e-4 and 1e-4 s

local manchester
local function vehicle()
  manchester = manchester or ferro.model("manchester1", { contact = "multi-hertz" })
  return manchester
end

local function rail() return ferro.profile.uic60 { incline = 1 / 40 } end

local function channels()
  local c = {}
  for _, w in ipairs(WHEELS) do for _, s in ipairs { "L", "R" } do c[#c + 1] = w .. "." .. s .. ".Q" end end
  return c
end

-- columns of a recorded CSV: time, s, then the channels
local function read(path)
  local rows = {}
  for line in io.lines(path) do
    local r = {}
    for x in line:gmatch("[^,]+") do r[#r + 1] = tonumber(x) end
    if r[1] then rows[#rows + 1] = r end
  end
  return rows
end

-- 4th-order Butterworth high-pass (two bilinear biquads), applied forwards
local function high_pass(x, fc, fs)
  local function biquad(q)
    local w0 = 2 * math.pi * fc / fs
    local al, c = math.sin(w0) / (2 * q), math.cos(w0)
    local a0 = 1 + al
    return { (1 + c) / 2 / a0, -(1 + c) / a0, (1 + c) / 2 / a0, -2 * c / a0, (1 - al) / a0 }
  end
  for _, st in ipairs { biquad(0.54119610), biquad(1.3065630) } do
    local y, x1, x2, y1, y2 = {}, 0, 0, 0, 0
    for i = 1, #x do
      local v = st[1] * x[i] + st[2] * x1 + st[3] * x2 - st[4] * y1 - st[5] * y2
      x2, x1, y2, y1 = x1, x[i], y1, v
      y[i] = v
    end
    x = y
  end
  return x
end

-- the demonstration's run: per wheel the extremes over 40-400 m and the rms above 100 Hz after 2 s
local function demo_run(dt, file)
  local V, R = 30, 1200
  local h = 1.5 * math.sin(math.atan(V * V / (9.81 * R)))
  local track = ferro.track { gauge = 1.435, rail = rail(),
    ferro.straight { length = 150 }, ferro.transition { length = 100, radius = R, cant = h, shape = "bloss" },
    ferro.curve { length = 800, radius = R, cant = h },
    irregularities = ferro.irregularities.psd { spectrum = "ERRI-B176-low", seed = 1, s0 = 60, length = 990, fade = 20 } }
  local sim = ferro.simulation { vehicle = vehicle(), track = track, speed = V, contact = "multi-hertz",
                                 creep = "polach", dt = dt }
  local Q0 = sim:get("1.1.1.L.Q")
  sim:set { ["1.1.1.y"] = 0.005 }
  sim:record { file = file, rate = RATE, channels = channels() }
  sim:run { distance = 400 }
  sim:close()
  local rows, out = read(file), {}
  for c, name in ipairs(channels()) do
    local x, lo, hi = {}, math.huge, -math.huge
    for i, r in ipairs(rows) do
      x[i] = r[2 + c]
      if r[2] >= 40 then lo, hi = math.min(lo, x[i]), math.max(hi, x[i]) end
    end
    local hp, ss, n = high_pass(x, 100, RATE), 0, 0
    for i, r in ipairs(rows) do if r[1] >= 2 then ss, n = ss + hp[i] ^ 2, n + 1 end end
    out[name] = { min = lo, max = hi, hf = math.sqrt(ss / n) }
  end
  return out, Q0
end

function T.demo_run_wheel_loads_are_bounded_smooth_and_step_independent(t)
  local a, Q0 = demo_run(2.5e-4, t.tmpdir .. "/continuity_dt25.csv")
  local b = demo_run(1e-4, t.tmpdir .. "/continuity_dt10.csv")
  for _, name in ipairs(channels()) do
    local ra, rb = a[name], b[name]
    local dev = math.max(ra.max - Q0, Q0 - ra.min) / Q0
    t.check(dev <= 0.5, string.format("%s: Q within %.1f..%.1f kN over 40-400 m, max |Q - Q0| / Q0 = %.3f <= 0.5",
                                     name, ra.min / 1e3, ra.max / 1e3, dev))
    t.check(ra.hf < 0.01 * Q0, string.format("%s: rms of Q above 100 Hz %.0f N = %.2f %% of Q0 (< 1 %%)", name, ra.hf, 100 * ra.hf / Q0))
    t.check(math.abs(ra.max - rb.max) < 0.05 * rb.max and math.abs(ra.min - rb.min) < 0.05 * rb.min,
            string.format("%s: extremes at dt = 2.5e-4 / 1e-4 s: max %.2f / %.2f kN, min %.2f / %.2f kN (within 5 %%)",
                          name, ra.max / 1e3, rb.max / 1e3, ra.min / 1e3, rb.min / 1e3))
  end
end

-- steady curving: once settled every wheel load is constant (two-zone contact on the outer
-- leading wheel included)
function T.steady_curve_wheel_loads_are_constant(t)
  local V, R, h = 30, 1000, 0.1
  local track = ferro.track { gauge = 1.435, rail = rail(), ferro.straight { length = 50 },
    ferro.transition { length = 100, radius = R, cant = h }, ferro.curve { length = 1500, radius = R, cant = h } }
  local sim = ferro.simulation { vehicle = vehicle(), track = track, speed = V, contact = "multi-hertz", creep = "polach" }
  local chans = channels()
  for _, w in ipairs(WHEELS) do for _, s in ipairs { "L", "R" } do chans[#chans + 1] = w .. "." .. s .. ".nzone" end end
  local file = t.tmpdir .. "/continuity_curve.csv"
  sim:record { file = file, rate = RATE, channels = chans }
  sim:run { distance = 1000 }
  sim:close()
  local rows, two = read(file), false
  for c = 1, 8 do
    local lo, hi = math.huge, -math.huge
    for _, r in ipairs(rows) do
      if r[2] > 600 then
        lo, hi = math.min(lo, r[2 + c]), math.max(hi, r[2 + c])
        two = two or r[2 + 8 + c] >= 2
      end
    end
    local pp = (hi - lo) / (0.5 * (hi + lo))
    t.check(pp <= 0.005, string.format("%s: %.3f..%.3f kN once settled, %.3f %% peak to peak (<= 0.5 %%)",
                                       chans[c], lo / 1e3, hi / 1e3, 100 * pp))
  end
  t.check(two, "a wheel runs in two-zone contact (tread and flange root)")
end

return T
