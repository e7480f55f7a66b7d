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

-- the rigid solution of S1002 on 60E1 at 1:40 written as a table and read back: the static load, the
-- contact ellipse and the kinematic oscillation of a lone wheelset follow the multi-Hertzian run
function T.table_from_the_geometry_runs_as_the_geometry(t)
  local rail, wheel = ferro.profile.uic60 { incline = 1 / 40 }, ferro.profile.s1002()
  local track = ferro.track { gauge = 1.435, rail = rail, ferro.straight { length = 1e4 } }
  local file = t.tmpdir .. "/s1002_60e1.tab"
  ferro.contact_table.write(ferro.contact_geometry { wheel = wheel, rail = rail }, file, { y_max = 0.01, dy = DY or 1e-4 })
  local tab = ferro.contact_table.read(file)
  t.equal(#tab:column("y"), 201, "201 rows from -10 to 10 mm")
  local mh, mh_sim = trace(lone(wheel, "multi-hertz", nil, track), "multi-hertz", nil, track, 0.002, 60)
  local opts = { table = tab }
  local tb, tb_sim = trace(lone(wheel, "table", opts, track), "table", opts, track, 0.002, 60)
  local La, Lb = wavelength(mh), wavelength(tb)
  t.near_rel(Lb, La, 0.005, string.format("wavelength %.3f m on the table, %.3f m on the geometry", Lb, La))
  local worst, amp = 0, 0
  for i = 1, #mh do worst, amp = math.max(worst, math.abs(mh[i][2] - tb[i][2])), math.max(amp, math.abs(mh[i][2])) end
  -- the rigid solution's transverse curvatures at the contact differ a little from the zone tables' (the
  -- ellipse is 1.6 % longer on the table), which shifts the phase of the motion slowly
  t.check(worst < 0.1 * amp, string.format("lateral motion within %.1f %% of its amplitude over 60 m", 100 * worst / amp))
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

return T
