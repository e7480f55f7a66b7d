-- Like-for-like contact inputs: pre-computed contact tables (a cone's gives Klingel's wavelength; one
-- written from ferro's own multi-Hertzian geometry runs as the geometry does; malformed tables are
-- refused at their line), creep coefficient factors on Kalker's f11, f22, f23, the shear modulus of the
-- creep stiffness apart from E, the spin creep moment on or off (against Kalker's linear theory on the
-- contact's own ellipse).
local T = {}

local R0, NU = 0.46, 0.28

local function cone_wheelset()
  local v = ferro.vehicle { name = "ws" }
  local ws = v:wheelset { mass = 1500, inertia = { 800, 100, 800 }, r0 = R0 }
  v:connect(v.track, ws, ferro.spring { at = { 0, 0, R0 }, k = { 1e5, 0, 0 } })
  v:equilibrate { contact = "cone", contact_options = { conicity = 0.1 } }
  return v
end

-- Kalker's linear theory: Fx = -G c2 C11 xi, Fy = -G c2 C22 eta - G c3 C23 phi, Mz = G c3 C23 eta - G c4 C33 phi
-- (c2 = a b), on the left wheel of a yawed, spinning-up wheelset, with the factors and modulus given
function T.creep_factors_shear_modulus_and_spin_moment(t)
  local v = cone_wheelset()
  local G0 = 2.1e11 / (2 * (1 + NU))
  for _, o in ipairs { {}, { f22 = 0.5 }, { f11 = 0.5, f23 = 0.25 }, { G = 4e10 }, { spin_moment = false },
                       { f11 = 0.8, f22 = 0.7, f23 = 0.6, G = 7e10, spin_moment = false } } do
    local opts = { conicity = 0.1 }
    for k, val in pairs(o) do opts[k] = val end
    local sim = ferro.simulation { vehicle = v, speed = 20, contact = "cone", creep = "linear", contact_options = opts }
    sim:set { ["0.0.1.psi"] = 0.001, ["0.0.1.dchi"] = 0.01 }
    local function get(q) return sim:get("0.0.1.L." .. q) end
    local a, b, xi, eta, phi = get("a"), get("b"), get("xi"), get("eta"), get("spin")
    local C11, C22, C23, C33 = ferro.core.kalker(a / b, NU)
    local G, c2 = o.G or G0, a * b
    local f11, f22 = G * c2 * C11 * (o.f11 or 1), G * c2 * C22 * (o.f22 or 1)
    local f23, f33 = G * c2 ^ 1.5 * C23 * (o.f23 or 1), G * c2 ^ 2 * C33
    local what = string.format("f11 %s f22 %s f23 %s G %s spin %s", tostring(o.f11 or 1), tostring(o.f22 or 1),
                                                 tostring(o.f23 or 1), tostring(o.G or "from E"), tostring(o.spin_moment ~= false))
    t.near_rel(get("Fx"), -f11 * xi, 1e-9, what .. ": Fx")
    t.near_rel(get("Fy"), -f22 * eta - f23 * phi, 1e-9, what .. ": Fy")
    if o.spin_moment == false then t.equal(get("Mz"), 0, what .. ": no spin moment")
    else t.near_rel(get("Mz"), f23 * eta - f33 * phi, 1e-9, what .. ": Mz") end
  end
  t.check_error(function() ferro.simulation { vehicle = v, speed = 20, contact = "cone", contact_options = { conicity = 0.1, f22 = -1 } } end,
                "'f22' must be a finite factor > 0", "a negative factor refused")
end

local COLS = "y z phi r_L r_R delta_L delta_R yc_L yc_R kw_L kr_L kw_R kr_R"

-- the rigid contact of a coned wheelset (conicity g) on knife-edge strings b0 apart, level wheels
local function cone_table(g, b0)
  local lines = { "# cone " .. g, COLS }
  for i = -100, 100 do
    local y = i * 1e-4
    lines[#lines + 1] = string.format("%.17g 0 0 %.17g %.17g %.17g %.17g %.17g %.17g 0 %.17g 0 %.17g", y, R0 + g * y, R0 - g * y,
                                      math.atan(g), math.atan(g), b0, -b0, 1 / 0.3, 1 / 0.3)
  end
  return table.concat(lines, "\n") .. "\n"
end

-- wavelength from the upward zero crossings of samples { s, y }
local function wavelength(rows)
  local xs = {}
  for i = 2, #rows do
    local a, b = rows[i - 1], rows[i]
    if a[2] < 0 and b[2] >= 0 then xs[#xs + 1] = b[1] - (b[1] - a[1]) * b[2] / (b[2] - a[2]) end
  end
  return (xs[#xs] - xs[1]) / (#xs - 1), #xs
end

local function lone(wheel, model, opts, track)
  local v = ferro.vehicle { name = "ws" }
  local ws = v:wheelset { mass = 1500, inertia = { 800, 100, 800 }, r0 = R0, wheel = wheel }
  v:connect(v.track, ws, ferro.spring { at = { 0, 0, R0 }, k = { 1e5, 0, 0 } })
  v:equilibrate { contact = model, track = track, contact_options = opts }
  return v
end

local function trace(v, model, opts, track, y0, dist)
  local sim = ferro.simulation { vehicle = v, track = track, speed = 5, contact = model, creep = "linear", contact_options = opts }
  sim:set { ["0.0.1.y"] = y0 }
  local rows = {}
  for _ = 1, dist / 0.05 do
    sim:run { distance = 0.05, progress = false }
    rows[#rows + 1] = { sim.distance, sim:get("0.0.1.y") }
  end
  return rows, sim
end

-- Klingel: a wheelset whose rolling radii differ by 2 gamma y runs on a wavelength 2 pi sqrt(r0 b0 / gamma)
-- (to first order in gamma: at gamma = 0.2 the run is 1.3 % shorter, the tilted contact planes' share)
function T.cone_table_gives_klingels_wavelength(t)
  for _, g in ipairs { 0.05, 0.1 } do
    local file = string.format("%s/cone_%g.tab", t.tmpdir, g)
    local f = assert(io.open(file, "w"))
    f:write(cone_table(g, 0.75))
    f:close()
    local opts = { table = file }
    local v = lone(nil, "table", opts)
    local rows = trace(v, "table", opts, nil, 0.002, 120)
    local L, n = wavelength(rows)
    local klingel = 2 * math.pi * math.sqrt(R0 * 0.75 / g)
    t.check(n >= 4, n .. " periods")
    t.near_rel(L, klingel, 0.01, string.format("gamma %g: wavelength %.3f m, Klingel %.3f m", g, L, klingel))
  end
end

-- the contact of S1002 on 60E1 at 1:40 written as a table (what the multi-Hertzian model uses) and read
-- back: the static load and the kinematic oscillation of a lone wheelset follow the multi-Hertzian run
-- (before the writer sampled the zone tables: 6.8 % of the amplitude apart over 60 m)
function T.table_from_the_geometry_runs_as_the_geometry(t)
  local rail, wheel = ferro.profile.uic60 { incline = 1 / 40 }, ferro.profile.s1002()
  local track = ferro.track { gauge = 1.435, rail = rail, ferro.straight { length = 1e4 } }
  local file = t.tmpdir .. "/s1002_60e1.tab"
  ferro.contact_table.write(ferro.contact_geometry { wheel = wheel, rail = rail }, file, { y_max = 0.01 })
  local tab = ferro.contact_table.read(file)
  t.equal(#tab:column("y"), 2001, "2001 rows from -10 to 10 mm")
  local mh, mh_sim = trace(lone(wheel, "multi-hertz", nil, track), "multi-hertz", nil, track, 0.002, 60)
  local opts = { table = tab }
  local tb, tb_sim = trace(lone(wheel, "table", opts, track), "table", opts, track, 0.002, 60)
  local La, Lb = wavelength(mh), wavelength(tb)
  t.near_rel(Lb, La, 0.005, string.format("wavelength %.3f m on the table, %.3f m on the geometry", Lb, La))
  local worst, amp = 0, 0
  for i = 1, #mh do worst, amp = math.max(worst, math.abs(mh[i][2] - tb[i][2])), math.max(amp, math.abs(mh[i][2])) end
  -- the table samples the zone tables the multi-Hertzian model interpolates: what remains is linear
  -- interpolation between the table's rows, of order dy^2 (1.3 % of the amplitude at dy = 0.1 mm, 0.1 % at
  -- 0.01 mm, the default)
  t.check(worst < 1.5e-3 * amp, string.format("lateral motion within %.3f %% of its amplitude over 60 m", 100 * worst / amp))
  t.near_rel(tb_sim:get("0.0.1.L.Q") + tb_sim:get("0.0.1.R.Q"), mh_sim:get("0.0.1.L.Q") + mh_sim:get("0.0.1.R.Q"), 1e-3,
             "the same wheelset load")
end

function T.malformed_tables_are_refused_at_their_line(t)
  local ok_row = "0 0 0 0.46 0.46 0.03 0.03 0.75 -0.75 0 3.3 0 3.3"
  local function parse(text) return function() ferro.contact_table.parse(text, "t.tab") end end
  t.check_error(parse("# c\n" .. COLS .. " Q\n"), "t.tab:2: unknown column 'Q'", "unknown column", true)
  t.check_error(parse("y z phi r_L\n"), "t.tab:1: the header has no column 'delta_L'", "missing column", true)
  t.check_error(parse(COLS .. "\n" .. ok_row .. "\n\n0.001 0 0 0.46 abc 0.03 0.03 0.75 -0.75 0 3.3 0 3.3\n"),
                "t.tab:4: column 'r_R': 'abc' is not a finite number", "not a number, line 4", true)
  t.check_error(parse(COLS .. "\n" .. ok_row .. "\n" .. ok_row .. "\n"), "t.tab:3: column 'y' must increase", "y not increasing", true)
  t.check_error(parse(COLS .. "\n" .. ok_row .. "\n0.001 0 0 0.46\n"), "t.tab:3: 4 fields, the header names 13", "short row", true)
  t.check_error(parse(COLS .. "\n0.001 0 0 -0.46 0.46 0.03 0.03 0.75 -0.75 0 3.3 0 3.3\n"), "t.tab:2: column 'r_L' must be a rolling radius > 0",
                "negative radius", true)
  t.check_error(parse(COLS .. "\n" .. ok_row .. "\n"), "1 rows, at least 2", "one row", true)
  t.check_error(parse(COLS .. "\n" .. ok_row .. " 1e999\n"), "t.tab:2:", "an infinite or extra field", true)
  t.check_error(function() ferro.contact_table.read(t.tmpdir .. "/no_such.tab") end, "cannot open contact table", "missing file", true)
  local v = lone(nil, "cone", { conicity = 0.1 })
  t.check_error(function() ferro.simulation { vehicle = v, speed = 5, contact = "table" } end, "needs contact_options.table",
                "contact = table without a table", true)
end

-- a cone table with extra columns: extra(y) -> { names }, { values } appended to each row
local function cone_table_with(g, b0, y_max, extra)
  local head = { COLS }
  local names = extra and extra(0) or {}
  for _, n in ipairs(names) do head[#head + 1] = n end
  local lines = { table.concat(head, " ") }
  local n = math.floor(y_max / 1e-4 + 0.5)
  for i = -n, n do
    local y = i * 1e-4
    local row = { string.format("%.17g 0 0 %.17g %.17g %.17g %.17g %.17g %.17g 0 %.17g 0 %.17g", y, R0 + g * y, R0 - g * y,
                                math.atan(g), math.atan(g), b0, -b0, 1 / 0.3, 1 / 0.3) }
    if extra then
      local _, vals = extra(y)
      for _, v in ipairs(vals) do row[#row + 1] = string.format("%.17g", v) end
    end
    lines[#lines + 1] = table.concat(row, " ")
  end
  return table.concat(lines, "\n") .. "\n"
end

local function table_sim(text, y)
  local tab = ferro.contact_table.parse(text, "t.tab")
  local opts = { table = tab }
  local v = lone(nil, "table", opts)
  local sim = ferro.simulation { vehicle = v, speed = 20, contact = "table", creep = "linear", contact_options = opts }
  if y then sim:set { ["0.0.1.y"] = y } end
  return sim, v, opts
end

-- beyond its range a table is not held at its end rows in silence: the run stops, naming the wheelset
-- and the range (before: the end rows were held and the run went on)
function T.a_wheelset_beyond_its_table_stops_the_run(t)
  local sim = table_sim(cone_table_with(0.1, 0.75, 0.001))
  sim:run { distance = 1, progress = false }
  t.check(true, "within the table the run goes on")
  sim:set { ["0.0.1.dy"] = 0.5 }
  t.check_error(function() sim:run { distance = 5, progress = false } end,
                "left its contact table", "a shift beyond 1 mm stops the run", true)
  t.check(math.abs(sim:get("0.0.1.y")) > 1e-3 and math.abs(sim:get("0.0.1.y")) < 1.2e-3,
          string.format("stopped within a step beyond: y = %.5f mm", 1e3 * sim:get("0.0.1.y")))
  t.check_error(function() sim:run { distance = 5, progress = false } end, "the table covers -1 to 1 mm",
                "the message gives the range (and a run started beyond stops at once)", true)
end

-- two-point contact: a second zone per wheel (a flange, 60 degrees, 0.74 m out) whose gap closes at 3 mm
-- of shift. Where it appears the forces are continuous, the zone count goes to 2, and its force is that
-- of the same zone written as the only one
function T.a_second_zone_appears_with_continuous_forces(t)
  local y0, slope, d2 = 0.003, math.tan(1.05), 1.05
  local function flange(side)
    return function(y)
      local s = side == "L" and 1 or -1
      local names = { "r_" .. side .. "2", "delta_" .. side .. "2", "yc_" .. side .. "2", "kw_" .. side .. "2",
                      "kr_" .. side .. "2", "gap_" .. side .. "2" }
      return names, { R0 + 0.03, d2, s * 0.74, -20, 30, slope * (y0 - s * y) }
    end
  end
  local function both(y)
    local n1, v1 = flange("L")(y)
    local n2, v2 = flange("R")(y)
    for k = 1, #n2 do n1[#n1 + 1], v1[#v1 + 1] = n2[k], v2[k] end
    return n1, v1
  end
  local text = cone_table_with(0.1, 0.75, 0.006, both)
  local sim = table_sim(text)
  local function at(y)
    sim:set { ["0.0.1.y"] = y }
    return sim:get("0.0.1.L.Y"), sim:get("0.0.1.L.Q"), sim:get("0.0.1.L.nzone")
  end
  local ya = y0 + sim:get("0.0.1.z") / slope   -- where the flange touches, the wheelset sunk by -z
  local Ya, Qa, na = at(ya - 1e-9)
  local Yb, Qb, nb = at(ya + 1e-9)
  t.equal(na, 1, "one zone just before")
  t.equal(nb, 2, "two zones just after")
  t.check(math.abs(Yb - Ya) < 1e-3 * math.abs(Ya) + 1e-3 and math.abs(Qb - Qa) < 1e-3 * Qa,
          string.format("Y %.4f -> %.4f N, Q %.4f -> %.4f N across the appearance", Ya, Yb, Qa, Qb))
  local Y1 = at(y0 + 2e-4)
  t.check(Y1 > Ya + 100, string.format("the flange pushes back: Y %.1f N at +0.2 mm", Y1))
  -- the flange zone alone as the only zone of a table, the tread lifted by 1 mm: the same force as it
  -- gives as a second zone with the tread lifted the same way
  local lifted = text:gsub("([^\n]+)", function(line)
    if line:match("^y ") then return line .. " gap_L gap_R" end
    return line .. " 0.001 0.001"
  end)
  local s2 = table_sim(lifted, y0 + 5e-4)
  local alone = { "y z phi r_L delta_L yc_L kw_L kr_L gap_L r_R delta_R yc_R kw_R kr_R gap_R" }
  for i = -60, 60 do
    local y = i * 1e-4
    local _, vl = flange("L")(y)
    local _, vr = flange("R")(y)
    alone[#alone + 1] = string.format("%.17g 0 0 %s %s", y, table.concat(vl, " "), table.concat(vr, " "))
  end
  local s3 = table_sim(table.concat(alone, "\n") .. "\n", y0 + 5e-4)
  s2:set { ["0.0.1.z"] = -0.0005 }
  s3:set { ["0.0.1.z"] = -0.0005 }
  t.near_rel(s2:get("0.0.1.L.N"), s3:get("0.0.1.L.N"), 1e-12, "a zone written second loads as when written first")
end

-- semi-axes instead of curvatures: an ellipse given at the load N0 scales as (N / N0)^(1/3) (Hertz)
function T.semi_axes_given_give_the_hertz_ellipse(t)
  local sim = table_sim(cone_table_with(0.1, 0.75, 0.002))
  local a, b, N = sim:get("0.0.1.L.a"), sim:get("0.0.1.L.b"), sim:get("0.0.1.L.N")
  local k = 2 ^ (1 / 3)       -- the same contact at twice the load: semi-axes 2^(1/3) longer
  local function ab(side) return function() return { "a_" .. side, "b_" .. side, "N_" .. side }, { a * k, b * k, 2 * N } end end
  local s2 = table_sim(cone_table_with(0.1, 0.75, 0.002, function(y)
    local n1, v1 = ab("L")(y)
    local n2, v2 = ab("R")(y)
    for i = 1, 3 do n1[#n1 + 1], v1[#v1 + 1] = n2[i], v2[i] end
    return n1, v1
  end))
  t.near_rel(s2:get("0.0.1.L.N"), N, 1e-6, "the same static load")
  t.near_rel(s2:get("0.0.1.L.a"), a, 1e-6, "semi-axis a from the given one at twice the load")
  t.near_rel(s2:get("0.0.1.L.b"), b, 1e-6, "semi-axis b from the given one at twice the load")
  t.check_error(function() ferro.contact_table.parse(COLS .. " a_L b_L\n", "t.tab") end, "no column 'N_L'",
                "semi-axes without their load", true)
end

-- creep coefficients given: Kalker's linear theory with them instead of those of the ellipse's a/b
function T.creep_coefficients_given_are_used(t)
  local C = { 3.1, 2.7, 1.3, 0.9 }
  local function cc(y)
    local names, vals = {}, {}
    for _, side in ipairs { "L", "R" } do
      for i, q in ipairs { "c11", "c22", "c23", "c33" } do names[#names + 1], vals[#vals + 1] = q .. "_" .. side, C[i] end
    end
    return names, vals
  end
  local sim = table_sim(cone_table_with(0.1, 0.75, 0.002, cc))
  sim:set { ["0.0.1.psi"] = 0.001, ["0.0.1.dchi"] = 0.01 }
  local function get(q) return sim:get("0.0.1.L." .. q) end
  local G, ab = 2.1e11 / (2 * (1 + NU)), get("a") * get("b")
  local xi, eta, phi = get("xi"), get("eta"), get("spin")
  t.near_rel(get("Fx"), -G * ab * C[1] * xi, 1e-9, "Fx with the table's c11")
  t.near_rel(get("Fy"), -G * ab * C[2] * eta - G * ab ^ 1.5 * C[3] * phi, 1e-9, "Fy with c22, c23")
  t.near_rel(get("Mz"), G * ab ^ 1.5 * C[3] * eta - G * ab ^ 2 * C[4] * phi, 1e-9, "Mz with c23, c33")
end

return T
