-- Tracks through the Lua API: design geometry against standards.md §2 (clothoid end point, Bloss
-- shift, versine, cant angle, unbalanced acceleration), a full circle, vertical and gauge elements,
-- tables and table files, input errors with the script line, PSD synthesis against the closed-form
-- band variance, irregularity export and read-back, descriptions that rebuild the track.
local T = {}

local LINE = "test_track%.lua:%d+:"   -- every DSL error names the script line

-- closed-form band variance of the German (ERRI B176) vertical/lateral form, standards §1.3
local function german_variance(A, lambda_min, lambda_max)
  local Oc, Or = 0.8246, 0.0206
  local function F(w) return math.atan(w / Or) / Or - math.atan(w / Oc) / Oc end
  return A * Oc ^ 2 / (Oc ^ 2 - Or ^ 2) * (F(2 * math.pi / lambda_min) - F(2 * math.pi / lambda_max))
end

local function rms(track, field, s0, s1, ds)
  local sum, n = 0, 0
  for s = s0, s1, ds do
    local v = track:irregularity(s)[field]
    sum, n = sum + v * v, n + 1
  end
  return math.sqrt(sum / n)
end

function T.clothoid_end_point(t)   -- standards §2.2, R = 1000 m, L = 100 m
  local R = 1000
  local tr = ferro.track { ferro.transition { length = 100, radius = R } }
  local p = tr:at(100)
  t.near(p.X, 99.975003, 1e-6, "x_end 99.975003 m")
  t.near(p.Y, 1.666369, 1e-6, "y_end 1.666369 m")
  t.near(p.psi, 0.05, 1e-15, "tau_end = L / 2R = 0.05 rad")
  t.near(p.Y - R * (1 - math.cos(p.psi)), 0.416629, 1e-6, "shift 0.416629 m")
  t.near(p.X - R * math.sin(p.psi), 49.995834, 1e-6, "x_M 49.995834 m")
  t.near(tr:at(40).kappa, 40 / (R * 100), 1e-18, "kappa = s / (R L)")
  t.near(tr:length(), 100, 0, "length")
end

function T.bloss_shift(t)          -- standards §2.2: L^2 / (40 R)
  local R = 1000
  local tr = ferro.track { ferro.transition { length = 100, radius = R, shape = "bloss" } }
  local p = tr:at(100)
  t.near(p.psi, 0.05, 1e-15, "Bloss end angle L / 2R")
  t.near(p.Y - R * (1 - math.cos(p.psi)), 0.25, 2e-4, "Bloss shift 0.25 m")
  t.near(tr:at(50).dkappa, 1.5 / (R * 100), 1e-15, "Bloss dkappa/ds at mid-length 3/(2 R L)")
end

function T.versine(t)              -- standards §2.4
  local tr = ferro.track { ferro.curve { length = 500, radius = 1000 } }
  t.near(tr:geometric(250, 5, 0).y, 0.0125, 1e-15, "10 m chord on R = 1000 m: 12.5 mm")
  t.near(tr:geometric(250, 10, 0).y, 0.050, 1e-15, "20 m chord: 50 mm")
  t.near(tr:geometric(250, 5, -5).psi, 0.01, 1e-15, "yaw difference over 10 m: 10 m / R")
  local right = ferro.track { ferro.curve { length = 500, radius = -300 } }
  t.near(right:geometric(250, 5, 0).y, -0.041667, 1e-6, "R = 300 m right: -41.667 mm")
end

function T.cant_angle_and_unbalanced_acceleration(t)   -- standards §2.1, §2.3
  local left = ferro.track { ferro.curve { length = 100, radius = 1000, cant = 0.150 } }
  local p = left:at(50)
  t.near(p.phi, -0.100167, 1e-6, "h = 150 mm, left curve: phi_t = -asin(0.15/1.5)")
  t.near(p.cant, 0.150, 1e-15, "signed cant z_R - z_L = +0.15 m")
  local V, g = 160 / 3.6, 9.81
  t.near(V * V * p.kappa * math.cos(p.phi) + g * math.sin(p.phi), 0.9844, 1e-4,
         "a_q in the track plane 0.9844 m/s^2 (160 km/h, R 1000 m, D 150 mm)")
  local right = ferro.track { ferro.curve { length = 100, radius = -300, cant = 0.120 } }
  t.near(right:at(50).phi, 0.080086, 1e-6, "h = 120 mm, right curve: +0.080086 rad")
  t.near(right:at(50).cant, -0.120, 1e-15, "signed cant -0.12 m")
end

function T.cant_ramp_in_transition(t)
  local tr = ferro.track { ferro.straight { length = 100 },
    ferro.transition { length = 50, radius = 150, cant = 0.15 }, ferro.curve { length = 200, radius = 150, cant = 0.15 } }
  t.near(tr:at(125).cant, 0.075, 1e-15, "linear cant ramp: half way 75 mm")
  t.near(tr:at(125).dcant, 0.003, 1e-15, "cant gradient 3 mm/m")
  t.near(tr:at(125).kappa, 0.5 / 150, 1e-15, "half the curvature")
  t.near(tr:length(), 350, 0, "length 350 m")
  local d = ferro.track { ferro.transition { length = 50, radius = 150 }, ferro.curve { length = 20, radius = 150, cant = 0.15 },
    ferro.transition { length = 50 } }
  t.near(d:at(25).cant, 0.075, 1e-15, "a transition without cant ramps to the cant of its curve")
  t.near(d:at(95).cant, 0.075, 1e-15, "and the one out of it back to 0")
  t.check(tostring(d):find("to R = 150 m left, cant 150 mm"), "summary shows the cant reached")
  local c = ferro.track { ferro.transition { length = 60, radius = -500, cant = 0.1, shape = "cosine" } }
  t.near(c:at(30).kappa, -0.5 / 500, 1e-15, "cosine transition half way, right curve")
  t.near(c:at(60).cant, -0.1, 1e-15, "cosine cant reached, right: z_R - z_L < 0")
end

function T.heading_after_a_full_circle(t)
  local R = 150
  local tr = ferro.track { ferro.curve { length = 2 * math.pi * R, radius = R } }
  local p = tr:at(2 * math.pi * R)
  t.near(p.psi, 2 * math.pi, 1e-12, "heading 2 pi")
  t.near(p.X, 0, 1e-9, "back to X = 0")
  t.near(p.Y, 0, 1e-9, "back to Y = 0")
  t.near(tr:at(math.pi * R).Y, 2 * R, 1e-9, "half way: Y = 2R")
end

function T.vertical_elements(t)
  local tr = ferro.track { ferro.straight { length = 1000 },
    vertical = { ferro.vertical { length = 100 }, ferro.vertical { radius = 10000, gradient = 0.01 },
                 ferro.vertical { length = 200 }, ferro.vertical { length = 50, gradient = 0 } } }
  t.near(tr:at(150).kappav, 1e-4, 1e-15, "sag: kappa_v = 1 / R_v")
  t.near(tr:at(150).grade, 0.005, 1e-15, "half way up the curve")
  t.near(tr:z(400), 0.5 + 2, 1e-12, "z after the curve and 200 m at 1 %")
  t.near(tr:at(425).kappav, -0.01 / 50, 1e-15, "crest of 50 m back to level")
  t.near(tr:at(600).grade, 0, 0, "level after the last element")
  t.equal(tr:info().nvert, 4, "four vertical elements")
end

function T.vertical_profile_by_points(t)
  local tr = ferro.track { ferro.straight { length = 1000 },
    profile = { { s = 0, z = 0 }, { s = 500, z = 5, radius = 10000 }, { s = 1000, z = 0 } } }
  t.near(tr:at(100).grade, 0.01, 1e-15, "1 % up")
  t.near(tr:at(450).kappav, -1e-4, 1e-15, "crest curve 400-600 m")
  t.near(tr:z(500), 4.5, 1e-9, "z at the intersection point: 5 - R (delta g)^2 / 8")
  t.near(tr:z(1000), 0, 1e-9, "back to z = 0")
  t.near(tr:at(800).grade, -0.01, 1e-15, "1 % down")
end

function T.gauge_change(t)
  local tr = ferro.track { ferro.straight { length = 300 }, gauges = { ferro.gauge { s = 100, length = 20, to = 1.445 } } }
  t.near(tr:at(50).gauge, 1.435, 1e-15, "nominal before")
  t.near(tr:at(110).gauge, 1.440, 1e-15, "half way up the ramp")
  t.near(tr:at(110).dgauge, 0.0005, 1e-15, "ramp 0.5 mm/m")
  t.near(tr:at(200).gauge, 1.445, 1e-15, "wide after")
  t.equal(tr.gauge, 1.435, "track.gauge stays the nominal gauge (contact geometry)")
end

function T.track_as_tables(t)
  local design = ferro.track { ferro.straight { length = 100 }, ferro.transition { length = 50, radius = 400, cant = 0.1 },
    ferro.curve { length = 150, radius = 400, cant = 0.1 }, ferro.transition { length = 50, cant = 0 },
    ferro.straight { length = 50 } }
  local s = { 0, 100, 150, 300, 350, 400 }
  local k, c = {}, {}
  for i, si in ipairs(s) do local p = design:at(si); k[i], c[i] = p.kappa, p.cant end
  local tab = ferro.track { table = { s = s, kappa = k, cant = c } }
  for _, si in ipairs { 120, 200, 320, 400 } do
    local a, b = design:at(si), tab:at(si)
    t.near(b.kappa, a.kappa, 1e-15, "kappa at " .. si)
    t.near(b.phi, a.phi, 1e-15, "phi at " .. si)
    t.near(b.psi, a.psi, 1e-12, "heading at " .. si)
  end
  t.near(tab:at(400).X, design:at(400).X, 1e-9, "same end point X")
  t.near(tab:at(400).Y, design:at(400).Y, 1e-9, "same end point Y")
  t.equal(tab:info().nrow, 6, "six rows")
  t.near(tab:length(), 400, 0, "length of the table")
  -- the same rows from a file (columns named in the header, commas allowed)
  local path = t.tmpdir .. "/track_table.txt"
  local f = assert(io.open(path, "w"))
  f:write("# a recorded track\n# columns: s kappa cant\n")
  for i = 1, #s do f:write(string.format("%.17g, %.17g, %.17g\n", s[i], k[i], c[i])) end
  f:close()
  local ft = ferro.track { file = path, smooth = false }
  t.near(ft:at(320).psi, design:at(320).psi, 1e-12, "table file: heading")
  local smooth = ferro.track { table = { s = s, kappa = k, cant = c }, smooth = true }
  t.check(smooth:at(150).dkappa == smooth:at(150).dkappa, "smooth table evaluates")
end

function T.errors_name_the_line_and_field(t)
  t.check_error(function() ferro.straight { length = 0 } end, LINE .. " ferro.straight: field 'length' must be > 0")
  t.check_error(function() ferro.curve { length = -5, radius = 300 } end, LINE .. " ferro.curve: field 'length' must be > 0")
  t.check_error(function() ferro.curve { length = 50, radius = 5 } end, LINE .. " ferro.curve: field 'radius' = 5 m: |radius| must be >= 10 m")
  t.check_error(function() ferro.transition { length = 50, radius = -8 } end, LINE .. " .*radius.*math.huge for straight")
  t.check_error(function() ferro.curve { length = 50, radius = 300, cant = 1.6 } end,
                LINE .. " ferro.curve: field 'cant' = 1.6 m: .*below the contact distance 1.5 m")
  t.check_error(function() ferro.curve { length = 50, radius = 300, cnat = 0.1 } end,
                LINE .. " ferro.curve: unknown field 'cnat'")
  t.check_error(function() ferro.transition { length = 50, radius = 300, shape = "spiral" } end, LINE .. " .*shape.*spiral")
  t.check_error(function() ferro.track { ferro.straight { length = 10 }, gauge = 1.435, rial = 1 } end,
                LINE .. " ferro.track: unknown field 'rial'")
  t.check_error(function() ferro.track { table = { s = { 0, 10, 10, 20 }, kappa = { 0, 0, 0, 0 } } } end,
                LINE .. " ferro.track: field 'table': row 3: s = 10 m is not greater than the row before")
  t.check_error(function() ferro.track { ferro.vertical { length = 10 } } end, LINE .. " .*put it in field 'vertical'")
  t.check_error(function() ferro.track { ferro.straight { length = 10 }, vertical = { ferro.vertical { radius = 1e4, gradient = 0 } } } end,
                LINE .. " .*vertical element 1 %(.-test_track%.lua:%d+%): the gradient is already 0")
  t.check_error(function() ferro.irregularities.psd { spectrum = "FRA7" } end, LINE .. " .*spectrum.*FRA7.*ERRI%-B176%-low")
  t.check_error(function() ferro.irregularities.psd { spectrum = "FRA5", band = { 2, 100 }, step = 1 } end,
                LINE .. " .*'step' = 1 m must be below half the shortest wavelength")
  t.check_error(function() ferro.track { irregularities = ferro.irregularities.psd { spectrum = "FRA5" } } end,
                LINE .. " .*needs field 'length'")
  -- an engine error passed through with the segment and its own script line: cant against a small b0
  local ok, err = pcall(function()
    return ferro.track { b0 = 0.5, ferro.straight { length = 10 }, ferro.curve { length = 50, radius = 300, cant = 1.2 } }
  end)
  t.check(not ok and err:find(LINE .. " ferro.track: track: segment 2 %(curve%): cant = 1.2 m must be below .*%[.-test_track%.lua:%d+%]"),
          "engine error names segment 2 and its line: " .. tostring(err))
  local ok2, err2 = pcall(ferro.track, { file = t.tmpdir .. "/no_such_track.txt" })
  t.check(not ok2 and err2:find("no_such_track"), "missing table file named")
  local ok3, err3 = pcall(function()
    return ferro.track { ferro.straight { length = 100 }, irregularities = ferro.irregularities.file { t.tmpdir .. "/nope.txt" } }
  end)
  t.check(not ok3 and err3:find("nope%.txt: cannot open") and err3:find("%[.-test_track%.lua:%d+%]"),
          "missing irregularity file named with the constructor's line: " .. tostring(err3))
end

function T.cant_warning(t)
  local tr = ferro.track { ferro.curve { length = 100, radius = 300, cant = 0.25 } }
  t.check(tr.warnings[1] and tr.warnings[1]:find("segment 1 %(curve%): cant = 0.25 m is above 0.2 m"),
          "cant above 0.2 m warns: " .. tostring(tr.warnings[1]))
end

function T.psd_rms_against_the_band_variance(t)
  local L = 50000
  local tr = ferro.track { ferro.straight { length = L },
    irregularities = ferro.irregularities.psd { spectrum = "ERRI-B176-low", seed = 7, band = { 3, 25 } } }
  local info = tr:info().irregularity
  local v_level, v_align = german_variance(4.032e-7, 3, 25), german_variance(2.119e-7, 3, 25)
  t.near(math.sqrt(v_level), 0.984e-3, 1e-6, "closed form: low vertical rms D1 0.984 mm (standards §1.3)")
  t.near_rel(info.band_variance.level, v_level, 1e-8, "info band variance = closed form (level)")
  t.near_rel(info.band_variance.align, v_align, 1e-8, "info band variance = closed form (alignment)")
  t.near_rel(info.variance.level, v_level, 0.01, "discrete variance near the band variance")
  local r_level, r_align = rms(tr, "level", 0, L, 0.25), rms(tr, "align", 0, L, 0.25)
  T.measured = { level = r_level, align = r_align, target_level = math.sqrt(v_level), target_align = math.sqrt(v_align) }
  print(string.format("# 50 km, 3-25 m: rms level %.4f mm (closed form %.4f), align %.4f mm (%.4f)",
                      1e3 * r_level, 1e3 * math.sqrt(v_level), 1e3 * r_align, 1e3 * math.sqrt(v_align)))
  t.near_rel(r_level, math.sqrt(v_level), 0.03, "sampled vertical rms within 3 %")
  t.near_rel(r_align, math.sqrt(v_align), 0.03, "sampled alignment rms within 3 %")
  -- per-rail values are the combined ones split (irregularity.h)
  local p = tr:irregularity(1234.5)
  t.near(p.zr - p.zl, p.cross, 1e-15, "cross level z_r - z_l")
  t.near(p.yl - p.yr, p.gauge, 1e-15, "gauge y_l - y_r")
  t.near(0.5 * (p.zl + p.zr), p.level, 1e-15, "level (z_l + z_r) / 2")
end

function T.psd_default_band_long(t)
  local L = 100000
  local tr = ferro.track { ferro.straight { length = L },
    irregularities = ferro.irregularities.psd { spectrum = "ERRI-B176-high", seed = 3 } }
  local v = german_variance(10.80e-7, 3, 150)
  local r = rms(tr, "level", 0, L, 0.5)
  print(string.format("# 100 km, 3-150 m, high: rms level %.4f mm (closed form %.4f)", 1e3 * r, 1e3 * math.sqrt(v)))
  t.near_rel(r, math.sqrt(v), 0.03, "ERRI high, 3-150 m: rms within 3 %")
  t.equal(tr:info().irregularity.n, L / 0.25 + 1, "default step 0.25 m")
end

function T.psd_seed_scale_and_length(t)
  local function make(seed, scale)
    return ferro.track { ferro.straight { length = 500 },
      irregularities = ferro.irregularities.psd { spectrum = "FRA5", seed = seed, scale = scale } }
  end
  local a, b, c = make(1), make(1), make(2)
  t.equal(a:irregularity(123.4).level, b:irregularity(123.4).level, "same seed, same realisation")
  t.check(a:irregularity(123.4).level ~= c:irregularity(123.4).level, "another seed, another realisation")
  local h = make(1, { gauge = 0, cross = 0.5 })
  t.equal(h:irregularity(77).gauge, 0, "scale gauge = 0 drops it")
  t.near(h:irregularity(77).cross, 0.5 * a:irregularity(77).cross, 1e-15, "scale cross = 0.5")
  t.near(h:irregularity(77).level, a:irregularity(77).level, 1e-15, "unscaled channels unchanged")
  local i = a:info().irregularity
  t.equal(i.s1, 500, "realisation over the track length by default")
  t.equal(a:irregularity(600).level, 0, "zero beyond the realisation")
end

function T.export_and_read_back(t)
  local tr = ferro.track { ferro.straight { length = 300 },
    irregularities = ferro.irregularities.psd { spectrum = "ERRI-B176-low", seed = 11, band = { 2, 80 } } }
  for _, case in ipairs { { "combined", "m" }, { "rails", "mm" } } do
    local path = string.format("%s/irr_%s_%s.txt", t.tmpdir, case[1], case[2])
    tr:export_irregularities(path, { columns = case[1], unit = case[2] })
    -- read back with the same interpolation as the realisation (cubic by default)
    local back = ferro.track { ferro.straight { length = 300 }, irregularities = ferro.irregularities.file { path, cubic = true } }
    local worst = 0
    for s = 0, 300, 0.37 do
      local p, q = tr:irregularity(s), back:irregularity(s)
      for _, k in ipairs { "yl", "yr", "zl", "zr", "align", "level", "cross", "gauge" } do
        worst = math.max(worst, math.abs(p[k] - q[k]))
      end
    end
    t.check(worst < 1e-15, string.format("%s in %s read back: worst difference %.3g m", case[1], case[2], worst))
    t.equal(back:info().irregularity.path, path, "file named in info")
  end
  local forced = ferro.track { ferro.straight { length = 300 },
    irregularities = ferro.irregularities.file { path = t.tmpdir .. "/irr_combined_m.txt", unit = "mm" } }
  t.near(forced:irregularity(100).level, 1e-3 * tr:irregularity(100).level, 1e-18,
         "unit = \"mm\" overrides the file's \"# unit: m\"")
  t.check_error(function() ferro.track { ferro.straight { length = 10 } }:export_irregularities(t.tmpdir .. "/x.txt") end,
                "no irregularities")
end

function T.describe_rebuilds(t)
  local tr = ferro.track { gauge = 1.435, rail = ferro.profile.uic60 { incline = 1 / 20 },
    ferro.straight { length = 100 }, ferro.transition { length = 50, radius = -150, cant = 0.15, shape = "bloss" },
    ferro.curve { length = 200, radius = -150, cant = 0.15 }, ferro.transition { length = 50 },
    vertical = { ferro.vertical { length = 50 }, ferro.vertical { radius = 5000, gradient = -0.004 } },
    gauges = { ferro.gauge { s = 150, length = 10, to = 1.450 } },
    irregularities = ferro.irregularities.psd { spectrum = "FRA6", seed = 5, scale = { gauge = 0 } } }
  local text = ferro.util.serialise(tr:describe())
  local data = load("return " .. text, "describe", "t", {})()
  local back = ferro.track_from_spec(data)
  for _, s in ipairs { 20, 120, 175, 330, 390 } do
    local a, b = tr:at(s), back:at(s)
    for _, k in ipairs { "kappa", "phi", "psi", "grade", "gauge", "X", "Y", "z" } do
      t.equal(b[k], a[k], string.format("%s at %g m", k, s))
    end
    t.equal(back:irregularity(s).level, tr:irregularity(s).level, "irregularity at " .. s)
  end
  t.equal(back.rail:describe().incline, 1 / 20, "rail rebuilt")
  t.equal(ferro.util.serialise(back:describe()), text, "the description of the rebuilt track is the same")
end

function T.summary_and_simulation_compatibility(t)
  local tr = ferro.track { ferro.straight { length = 100 }, ferro.transition { length = 50, radius = 150, cant = 0.15 },
    ferro.curve { length = 200, radius = 150, cant = 0.15 },
    irregularities = ferro.irregularities.psd { spectrum = "ERRI-B176-low", seed = 1 } }
  local s = tostring(tr)
  t.check(s:find("350 m") and s:find("transition") and s:find("R = 150 m left") and s:find("ERRI%-B176%-low"),
          "summary names length, segments and spectrum")
  t.check(ferro.core.track ~= nil and tostring(tr._h):find("ferro.TrackGeometry"), "userdata handle in _h")
  t.equal(tr.gauge, 1.435, "track.gauge")
  t.equal(tr.rail:info().name, "60E1 1:40", "default rail UIC60 1:40")
  t.check(require("ferro.contact").is_track(tr), "contact.is_track on a designed track")
  t.check(require("ferro.contact").is_track(ferro.track {}), "and on the default straight track")
  t.equal(ferro.track {}:length(), math.huge, "a track without segments is straight everywhere")
  local v = ferro.vehicle { name = "box", gravity = 0 }
  local body = v:carbody { mass = 1000, inertia = { 1, 1, 1 }, h = 1 }
  v:connect(v.track, body, ferro.spring { k = { 0, 0, 1e6 } })
  local sim = ferro.simulation { vehicle = v, track = tr, speed = 10 }
  t.check(sim.track == tr, "ferro.simulation accepts the track")
  sim:close()
end

return T
