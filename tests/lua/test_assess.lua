-- Assessment from series: EN 14363's sliding means of sum Y and Y/Q on hand-computed series (a
-- constant load and a 1 m bump, worked out sample by sample), Prud'homme's and Nadal's limits, N_MV
-- and Sperling's Wz for sines of known amplitude through the weightings (closed form
-- A |W(f)| / sqrt 2), T gamma and the RCF damage on hand-computed creep forces, and a run of the
-- Manchester vehicle whose mean wheel load is its weight shared by eight wheels.
local T = {}

-- a CSV of rows every ds metres at speed V with the columns given as functions of s
local function write_run(path, ds, n, V, cols)
  local f = assert(io.open(path, "w"))
  local names = { "time [s]", "s [m]" }
  for _, c in ipairs(cols) do names[#names + 1] = c[1] end
  f:write(table.concat(names, ","), "\n")
  for i = 0, n - 1 do
    local s = i * ds
    local row = { string.format("%.10g", s / V), string.format("%.10g", s) }
    for _, c in ipairs(cols) do row[#row + 1] = string.format("%.10g", c[2](s)) end
    f:write(table.concat(row, ","), "\n")
  end
  f:close()
end

function T.sum_y_and_y_over_q_by_hand(t)
  -- 100 m every 0.25 m; Q = 50 kN on both wheels; YL = 20 kN, YR = -10 kN (both + towards the
  -- field side): sum Y = YL - YR = 30 kN, plus 10 kN on the left wheel over the four samples of
  -- 40 <= s <= 40.75 m. A 2 m window holds 9 samples: its mean peaks at 30 + 10 * 4 / 9 kN
  local path = t.tmpdir .. "/assess_hand.csv"
  local function bump(s) return (s >= 40 - 1e-9 and s <= 40.75 + 1e-9) and 10e3 or 0 end
  write_run(path, 0.25, 401, 10, {
    { "1.1.1.L.Y [N]", function(s) return 20e3 + bump(s) end }, { "1.1.1.L.Q [N]", function() return 50e3 end },
    { "1.1.1.R.Y [N]", function() return -10e3 end }, { "1.1.1.R.Q [N]", function() return 50e3 end } })
  local res = ferro.assess.en14363(path, { lowpass = false, f0 = 5 })
  t.near(res:get("Q0", "1.1.1"), 50e3, 1e-9, "Q0: the mean wheel load")
  t.near(res:get("(sumY)2m", "1.1.1"), 30e3 + 10e3 * 4 / 9, 1e-6, "(sumY)2m: 30 kN + 10 kN * 4/9")
  t.near(res:get("(Y/Q)2m", "1.1.1.L"), (20e3 + 10e3 * 4 / 9) / 50e3, 1e-12, "(Y/Q)2m on the left wheel")
  t.near(res:get("(Y/Q)2m", "1.1.1.R"), -0.2, 1e-12, "(Y/Q)2m on the right wheel (upper percentile)")
  t.near(res.rows[2].limit, 10e3 + 2 * 50e3 / 3, 1e-6, "Prud'homme: 10 kN + 2 Q0 / 3")
  t.near(res.nadal, 1.2003, 1e-4, "Nadal for 70 deg and mu = 0.36")
  t.near(res:get("dQ/Q0", "1.1.1.L"), 0, 1e-12, "no unloading")
  local text = tostring(res)
  t.check(text:find("(sumY)2m", 1, true) and text:find("kN", 1, true), "prints as a table")
  -- quasi-static values: the median over a section
  local q = ferro.assess.en14363(path, { lowpass = false, f0 = 5, curve = { 10, 30 } })
  t.near(q:get("Yqst", "1.1.1.L"), 20e3, 1e-9, "Yqst: median of Y over the curve section")
  t.check_error(function() ferro.assess.en14363(path, { lowpas = 20 }) end, "unknown field 'lowpas'")
end

function T.stability_rms_of_a_hunting_sum_y(t)
  -- 400 m at 40 m/s, every 0.2 m (200 Hz): the left wheel's Y oscillates at 6 Hz with 8 kN amplitude
  -- (sum Y = YL - YR = 8 kN sin), the right wheel's stays 0. Band-passed around f0 (found as the
  -- spectrum's peak) forwards-backwards the sine keeps its amplitude: the 100 m sliding rms is
  -- 8 kN / sqrt 2
  local path = t.tmpdir .. "/assess_hunting.csv"
  local A, f0, V = 8e3, 6, 40
  write_run(path, 0.2, 2001, V, {
    { "1.1.1.L.Y [N]", function(s) return A * math.sin(2 * math.pi * f0 * s / V) end },
    { "1.1.1.L.Q [N]", function() return 60e3 end },
    { "1.1.1.R.Y [N]", function() return 0 end }, { "1.1.1.R.Q [N]", function() return 60e3 end } })
  local res = ferro.assess.en14363(path, { lowpass = false })
  t.near_rel(res:get("s(sumY)", "1.1.1"), A / math.sqrt(2), 0.01, "s(sumY): the rms of the hunting sine")
  t.near(res.rows[3].limit, (10e3 + 2 * 60e3 / 3) / 2, 1e-6, "stability limit: half of Prud'homme's")
  local found = res.notes[1]:match("band ([%d.]+) %+%- 2 Hz")
  t.near(tonumber(found), f0, 200 / 1024, "f0 found at the spectrum's peak, within a bin")
  local given = ferro.assess.en14363(path, { lowpass = false, f0 = 6 })
  t.near_rel(given:get("s(sumY)", "1.1.1"), A / math.sqrt(2), 0.005, "with f0 given")
end

local function sine(fs, T_, f, A, name)
  local x, tt = {}, {}
  for i = 1, math.floor(T_ * fs) do tt[i] = (i - 1) / fs; x[i] = A * math.sin(2 * math.pi * f * tt[i]) end
  return ferro.series(x, { time = tt, name = name, unit = "m/s2" })
end

function T.comfort_of_sines_in_closed_form(t)
  local fs = 400
  local x, y, z = sine(fs, 70, 1, 0.5, "x"), sine(fs, 70, 2, 0.3, "y"), sine(fs, 70, 5, 0.8, "z")
  local res = ferro.assess.en12299(nil, { x = x, y = y, z = z, skip = 10 })
  local g = ferro.core.weight_gain
  local ax, ay, az = 0.5 * g("Wd", 1) / math.sqrt(2), 0.3 * g("Wd", 2) / math.sqrt(2), 0.8 * g("Wb", 5) / math.sqrt(2)
  t.near_rel(res:get("aXP95 (Wd)"), ax, 2e-3, "5 s rms of the Wd-weighted 1 Hz sine")
  t.near_rel(res:get("aZP95 (Wb)"), az, 2e-3, "5 s rms of the Wb-weighted 5 Hz sine")
  t.near_rel(res:get("N_MV"), 6 * math.sqrt(ax ^ 2 + ay ^ 2 + az ^ 2), 2e-3, "N_MV = 6 sqrt(ax^2 + ay^2 + az^2)")
  t.near(ax, 0.5 * 1.0110 / math.sqrt(2), 1e-4, "Wd at 1 Hz is the tabulated 1.0110")
  -- every window alike: the 50th percentiles equal the 95th
  t.near_rel(res:get("N_VD"), 3 * math.sqrt(16 * ax ^ 2 + 4 * ay ^ 2 + az ^ 2) + 5 * ay, 2e-3, "N_VD")
  local seated = ferro.assess.en12299(nil, { x = x, y = y, z = z, skip = 10, seat_y = y, seat_z = z, back_x = x })
  local axc = 0.5 * g("Wc", 1) / math.sqrt(2)
  t.near_rel(seated:get("N_VA"), 4 * az + 2 * math.sqrt(ay ^ 2 + az ^ 2) + 4 * axc, 2e-3, "N_VA (Wc on the seat back)")
  local wz = ferro.assess.sperling(sine(fs, 60, 1, 0.5, "z"), "vertical", { skip = 10 })
  t.near(wz, 2.6093, 3e-3, "Wz of a 0.5 m/s2 sine at 1 Hz")
  wz = ferro.assess.sperling(sine(fs, 60, 5, 0.5, "z"), "vertical", { skip = 10 })
  t.near(wz, 3.0387, 3e-3, "Wz of a 0.5 m/s2 sine at 5 Hz")
  t.check_error(function() ferro.assess.sperling(x, "sideways") end, "must be \"vertical\" or \"lateral\"")
end

function T.t_gamma_and_rcf_by_hand(t)
  local path = t.tmpdir .. "/assess_wear.csv"
  -- Tgamma = |Fx xi| + |Fy eta|: left 5 kN * 2e-3 + 8 kN * 5e-3 = 50 N; right 1 kN * 1e-3 + 2 kN * 5e-3 = 11 N
  write_run(path, 0.5, 21, 10, {
    { "1.1.1.L.Y [N]", function() return 0 end }, { "1.1.1.L.Q [N]", function() return 5e4 end },
    { "1.1.1.R.Y [N]", function() return 0 end }, { "1.1.1.R.Q [N]", function() return 5e4 end },
    { "1.1.1.L.Fx [N]", function() return -5e3 end }, { "1.1.1.L.xi [-]", function() return 2e-3 end },
    { "1.1.1.L.Fy [N]", function() return 8e3 end }, { "1.1.1.L.eta [-]", function() return 5e-3 end },
    { "1.1.1.R.Fx [N]", function() return 1e3 end }, { "1.1.1.R.xi [-]", function() return 1e-3 end },
    { "1.1.1.R.Fy [N]", function() return -2e3 end }, { "1.1.1.R.eta [-]", function() return 5e-3 end } })
  local res = ferro.assess.wear(path)
  t.near(res:get("Tgamma mean", "1.1.1.L"), 50, 1e-9, "T gamma on the left wheel")
  t.near(res:get("Tgamma mean", "1.1.1.R"), 11, 1e-9, "T gamma on the right wheel")
  -- rail damage function: (50 - 20) / (65 - 20) * 1e-5 on the left, nothing below 20 N on the right
  t.near(res:get("RCF damage max", "1.1.1.L"), 30 / 45 * 1e-5, 1e-15, "RCF damage per pass at 50 N")
  t.near(res:get("RCF damage max", "1.1.1.R"), 0, 0, "no RCF damage below the threshold")
end

function T.manchester_run_mean_wheel_load(t)
  local v = ferro.model("manchester1", { contact = "multi-hertz" })
  local rail = ferro.profile.uic60 { incline = 1 / 40 }
  local sim = ferro.simulation { vehicle = v, track = ferro.track { gauge = 1.435, rail = rail, ferro.straight { length = 200 } },
                                 speed = 20, contact = "multi-hertz" }
  sim:record { file = t.tmpdir .. "/assess_m1.csv", rate = 200, channels = { "1.ay" }, contact = { "1.1.1", "1.2.2" } }
  sim:run { distance = 60 }
  local res = ferro.assess.en14363(sim, { f0 = 5 })
  local mass = 0
  for _, b in ipairs(v.bodies) do mass = mass + (b.mass or 0) end
  t.near_rel(res:get("Q0", "1.1.1"), mass * 9.81 / 8, 0.01, "Q0: the vehicle's weight on eight wheels")
  t.check(res:get("(sumY)2m", "1.1.1") < 0.1 * res.rows[2].limit, "straight smooth track: small sum Y")
  local w = ferro.assess.wear(sim)
  t.check(w:get("Tgamma mean", "1.1.1.L") >= 0, "wear from the recorded creep forces")
end

function T.sum_y_in_a_curve_balances_the_uncompensated_acceleration(t)
  -- the Manchester vehicle settled in a left curve (R = 800 m, cant 60 mm) at 30 m/s: the rails carry
  -- the whole vehicle's uncompensated force, so the four wheelsets' sum Y (Y_L - Y_R, + to the left)
  -- add up to -M a_q, a_q = V^2/R cos(phi) - g sin(phi), phi = asin(0.06 / 1.5)
  local v = ferro.model("manchester1", { contact = "multi-hertz" })
  local tr = ferro.track { gauge = 1.435, rail = ferro.profile.uic60 { incline = 1 / 40 }, ferro.straight { length = 10 },
                           ferro.curve { length = 400, radius = 800, cant = 0.06 } }
  local V = 30
  local sim = ferro.simulation { vehicle = v, track = tr, speed = V, contact = "multi-hertz", start = 100 }
  t.check(sim:settle { time = 30 }.converged, "settled in the curve")
  local list = { "1.1.1", "1.1.2", "1.2.1", "1.2.2" }
  sim:record { file = t.tmpdir .. "/assess_curve.csv", rate = 200, channels = { "1.ay" }, contact = list }
  sim:run { distance = 30 }
  local M = 0
  for _, b in ipairs(v.bodies) do M = M + (b.mass or 0) end
  local phi = math.asin(0.06 / 1.5)
  local aq = V ^ 2 / 800 * math.cos(phi) - 9.81 * math.sin(phi)
  local total = 0
  for _, ws in ipairs(list) do total = total + (sim:series(ws .. ".L.Y") - sim:series(ws .. ".R.Y")):percentile(50) end
  t.near_rel(total, -M * aq, 5e-3, "sum over the wheelsets of sum Y = -M a_q")
  local res = ferro.assess.en14363(sim, { f0 = 5 })
  local last = (sim:series("1.2.2.L.Y") - sim:series("1.2.2.R.Y")):percentile(50)
  t.near_rel(res:get("(sumY)2m", "1.2.2"), math.abs(last), 5e-3, "(sumY)2m of a steady curving run: |sum Y|")
end

return T
