-- The vehicle DSL: symmetry and duplication give the same compiled arrays as models written out
-- by hand, bad input names the script line and the field, static loads after equilibration match
-- hand calculations, and save -> load -> run reproduces a run bit for bit.
local T = {}

local function base_vehicle()
  local v = ferro.vehicle { name = "t" }
  local car = v:carbody { mass = 32000, inertia = { 56.8e3, 1970e3, 1970e3 }, h = 1.8 }
  local bog = car:bogie { x = 9.5, mass = 2615, inertia = { 1722, 1476, 3067 }, h = 0.6 }
  local w1 = bog:wheelset { x = 1.28, mass = 1813, inertia = { 1120, 112, 1120 }, r0 = 0.46 }
  local w2 = bog:wheelset { x = -1.28, mass = 1813, inertia = { 1120, 112, 1120 }, r0 = 0.46 }
  return v, car, bog, w1, w2
end

local primary = { k = { 31.4e6, 3.7e6, 1.22e6 }, c = { 15e3, 2e3, 4e3 } }
local function prim(at) return ferro.spring { at = at, k = primary.k, c = primary.c } end
local secondary = { k = { 160e3, 160e3, 430e3 }, c = { 0, 32e3, 20e3 } }
local function sec(at) return ferro.spring { at = at, k = secondary.k, c = secondary.c } end
local function trk(at) return ferro.spring { at = at, k = { 1e7, 1e7, 2.44e6 } } end

-- rows "a b ra rb par" of the compiled model, sorted: the model's content whatever the order
local function num(x) return string.format("%.12g", x + 0.0) end  -- -0 and 0 alike

local function conn_rows(v)
  local m = v:model()
  local body, ra, rb, par, typ = m:array("conn_body"), m:array("conn_ra"), m:array("conn_rb"),
    m:array("conn_par"), m:array("conn_type")
  local rows = {}
  for c = 0, #typ - 1 do
    local r = { typ[c + 1], body[2 * c + 1], body[2 * c + 2] }
    for k = 1, 3 do r[#r + 1] = num(ra[3 * c + k]) end
    for k = 1, 3 do r[#r + 1] = num(rb[3 * c + k]) end
    for k = 1, 24 do r[#r + 1] = num(par[24 * c + k]) end
    rows[#rows + 1] = table.concat(r, " ")
  end
  table.sort(rows)
  return table.concat(rows, "\n")
end

local function body_rows(v)
  local m = v:model()
  local rows = {}
  for _, name in ipairs { "body_level", "body_parent", "body_ijk", "body_mass", "body_inertia", "body_pos", "body_r0" } do
    local a = m:array(name)
    local s = {}
    for i, x in ipairs(a) do s[i] = string.format("%.12g", x) end
    rows[#rows + 1] = name .. ": " .. table.concat(s, " ")
  end
  return table.concat(rows, "\n")
end

function T.mirror_xy_equals_hand_written(t)
  local v1, _, b1, w11 = base_vehicle()
  v1:connect(b1, w11, prim { 1.28 - 1.28, 1.0, -0.0 }, { mirror = "xy" })
  local v2, _, b2, w21, w22 = base_vehicle()
  v2:connect(b2, w21, prim { 0, 1.0, 0 })
  v2:connect(b2, w21, prim { 0, -1.0, 0 })
  v2:connect(b2, w22, prim { 0, 1.0, 0 })
  v2:connect(b2, w22, prim { 0, -1.0, 0 })
  t.equal(#v1.conns, 4, "mirror xy makes four connections")
  t.equal(conn_rows(v1), conn_rows(v2), "mirrored = hand-written (compiled connection arrays)")
end

function T.mirror_y_to_the_track(t)
  local v1, _, _, w1 = base_vehicle()
  local a, b = v1:connect(v1.track, w1, trk { 0, 0.75, 0 }, { mirror = "y" })
  t.check(a.name:find("/L$") and b.name:find("/R$"), "sides tagged /L and /R")
  t.near(b.at[2], -0.75, 0, "mirrored point")
end

function T.bogie_duplicate_equals_hand_written(t)
  local function suspension(v, car, bog, w1, w2)
    v:connect(bog, w1, prim { 0, 1, 0 }, { mirror = "y" })
    v:connect(bog, w2, prim { 0, 1, 0 }, { mirror = "y" })
    v:connect(car, bog, sec { bog.x, 1, -1 }, { mirror = "y" })
    v:connect(v.track, w1, trk { 0, 0.75, 0 }, { mirror = "y" })
    v:connect(v.track, w2, trk { 0, 0.75, 0 }, { mirror = "y" })
  end
  local v1, car1, b1, w11, w12 = base_vehicle()
  suspension(v1, car1, b1, w11, w12)
  local copy = b1:duplicate { x = -9.5 }
  t.equal(copy.name, "1.2", "copy numbered 1.2")
  t.check(v1:body("1.2.1") and v1:body("1.2.2"), "wheelsets copied as 1.2.1 and 1.2.2")
  local v2, car2, b2, w21, w22 = base_vehicle()
  suspension(v2, car2, b2, w21, w22)
  local b3 = car2:bogie { x = -9.5, mass = 2615, inertia = { 1722, 1476, 3067 }, h = 0.6 }
  local w31 = b3:wheelset { x = 1.28, mass = 1813, inertia = { 1120, 112, 1120 }, r0 = 0.46 }
  local w32 = b3:wheelset { x = -1.28, mass = 1813, inertia = { 1120, 112, 1120 }, r0 = 0.46 }
  suspension(v2, car2, b3, w31, w32)
  t.equal(#v1.conns, #v2.conns, "same number of connections")
  t.equal(body_rows(v1), body_rows(v2), "duplicated bodies = hand-written")
  t.equal(conn_rows(v1), conn_rows(v2), "duplicated connections = hand-written")
end

function T.car_duplicate_renumbers(t)
  local v, car, bog, w1, w2 = base_vehicle()
  v:connect(bog, w1, prim { 0, 1, 0 }, { mirror = "y" })
  v:connect(car, bog, sec { 9.5, 1, -1 }, { mirror = "y" })
  bog:duplicate { x = -9.5 }
  local car2 = car:duplicate { x = -26 }
  t.equal(car2.name, "2", "second car is carbody 2")
  t.check(v:body("2.1") and v:body("2.2") and v:body("2.1.1") and v:body("2.2.2"), "its bogies and wheelsets are 2.J.K")
  t.near(v:body("2.2"):pos()[1], -35.5, 1e-12, "bogie 2.2 at x = -26 - 9.5")
  t.equal(#v.conns, 2 * 8, "all connections of the car copied (4 of bogie 1.1, 4 of its copy)")
  local c = v:connection("spring/2-2.1/L")
  t.check(c ~= nil, "secondary of the copy joins 2 and 2.1")
  t.near(c.at[1], 9.5, 1e-12, "its point stays 9.5 m ahead of the carbody CoG")
end

local function here() return debug.getinfo(2, "l").currentline end

function T.errors_name_line_and_field(t)
  local v = ferro.vehicle { name = "bad" }
  local line
  t.check_error(function() line = here(); v:carbody { mass = 1000, inertia = { 1, 1, 1 }, h = 1, colour = "red" } end,
    "unknown field 'colour'")
  local ok, err = pcall(function() line = here(); v:carbody { inertia = { 1, 1, 1 }, h = 1 } end)
  t.check(not ok and err:find("test_vehicle.lua:" .. line .. ":", 1, true) and err:find("missing field 'mass'"),
          "missing mass: message names the script line (" .. tostring(err) .. ")")
  t.check_error(function() v:carbody { mass = -5, inertia = { 1, 1, 1 }, h = 1 } end, "field 'mass' must be > 0")
  t.check_error(function() v:carbody { mass = 5, inertia = { 1, 0, 1 }, h = 1 } end, "field 'inertia%[2%]' must be > 0")
  t.check_error(function() v:carbody { mass = 0 / 0, inertia = { 1, 1, 1 }, h = 1 } end, "field 'mass' must be a finite number")
  local car = v:carbody { mass = 5, inertia = { 1, 1, 1 }, h = 1 }
  t.check_error(function() v:connect(car, nil, ferro.spring { k = { 1, 1, 1 } }) end, "second body is nil")
  local other = ferro.vehicle { name = "other" }
  local car_b = other:carbody { mass = 5, inertia = { 1, 1, 1 }, h = 1 }
  t.check_error(function() v:connect(car, car_b, ferro.spring { k = { 1, 1, 1 } }) end, "belongs to another vehicle")
  local bog = car:bogie { x = 5, mass = 1, inertia = { 1, 1, 1 }, h = 0.5 }
  t.check_error(function() bog:duplicate { x = 5 } end, "would collide with bogie 1.1")
  t.check_error(function() v:connect(car, bog, ferro.spring { at = { 5, 0, 0 }, k = { 1, 1, 1 } }, { mirror = "y" }) end,
    "symmetry plane y = 0")
  t.check_error(function() v:connect(v.track, car, ferro.spring { k = { 1, 1, 1 } }, { mirror = "x" }) end,
    "symmetry plane x = 0")
  t.check_error(function() ferro.spring { k = { 1, 2 } } end, "field 'k' must be a table of 3 numbers")
  t.check_error(function() v:connect(car, bog, ferro.spring { k = { 1, 1, -1 } }) end, "must be >= 0")
end

-- two bogies on eight track springs: each carries the weight / 8; deflections by hand
function T.static_loads_by_hand(t)
  local g, mc, mb = 9.81, 32000, 2615
  local v = ferro.vehicle { name = "static" }
  local car = v:carbody { mass = mc, inertia = { 56.8e3, 1970e3, 1970e3 }, h = 1.8 }
  local bog = car:bogie { x = 9.5, mass = mb, inertia = { 1722, 1476, 3067 }, h = 0.6 }
  local kt, ks = 2.44e6, 430e3
  v:connect(car, bog, ferro.spring { at = { 9.5, 1, -1 }, k = { 160e3, 160e3, ks }, c = { 0, 3e4, 2e4 } }, { mirror = "y" })
  v:connect(v.track, bog, ferro.spring { at = { 1.28, 1, 0 }, k = { 5e6, 5e6, kt }, c = { 0, 0, 1e4 } }, { mirror = "xy" })
  bog:duplicate { x = -9.5 }
  local report = v:equilibrate()
  t.check(report.iterations > 0 and report.residual < 1e-6, "equilibrium reached: " .. tostring(report))
  local w = (mc + 2 * mb) * g
  local n = 0
  for _, c in ipairs(v.conns) do
    if c.a == v.track then
      n = n + 1
      t.near_rel(v:preload(c)[3], w / 8, 1e-3, "support " .. c.name .. " carries W/8")
    end
  end
  t.equal(n, 8, "eight supports")
  local zb = -(mc / 2 + mb) * g / (4 * kt)
  local zc = zb - (mc / 2) * g / (2 * ks)
  t.near_rel(v:static("1.1")[3], zb, 5e-3, "bogie static deflection")
  t.near_rel(v:static("1")[3], zc, 5e-3, "carbody static deflection")
end

local function read(path)
  local f = assert(io.open(path, "rb"))
  local s = f:read("a")
  f:close()
  return s
end

function T.save_load_run_is_bit_identical(t)
  local v, car, bog, w1, w2 = base_vehicle()
  v:connect(bog, w1, prim { 0, 1, 0 }, { mirror = "y" })
  v:connect(bog, w2, prim { 0, 1, 0 }, { mirror = "y" })
  v:connect(car, bog, sec { 9.5, 1, -1 }, { mirror = "y" })
  v:connect(v.track, w1, trk { 0, 0.75, 0 }, { mirror = "y" })
  v:connect(v.track, w2, trk { 0, 0.75, 0 }, { mirror = "y" })
  bog:duplicate { x = -9.5 }
  v:equilibrate()
  local file = t.tmpdir .. "/saved.model"
  v:save(file)
  local v2 = ferro.load(file)
  t.equal(tostring(v2), tostring(v), "reloaded model prints the same")
  local function run(veh, out)
    local sim = ferro.simulation { vehicle = veh, speed = 30, dt = 2.5e-4 }
    sim:set { ["1.1.1.y"] = 0.003, ["1.dpsi"] = 0.01 }
    sim:record { file = out, rate = 200 }
    sim:run { time = 1 }
    sim:close()
  end
  run(v, t.tmpdir .. "/run_a.csv")
  run(v2, t.tmpdir .. "/run_b.csv")
  local a, b = read(t.tmpdir .. "/run_a.csv"), read(t.tmpdir .. "/run_b.csv")
  t.check(#a > 1000, "output written")
  t.check(a == b, "save -> load -> run gives the same output file")
end

-- the equilibrium saved with a model is the whole of it: bodies, connection preloads and the
-- co-running rail masses; a loaded model runs bit for bit as the one it was saved from, on track
-- springs, on the cone and multi-Hertzian contacts, and on rail masses
function T.save_load_keeps_the_whole_equilibrium(t)
  local rail = ferro.profile.uic60 { incline = 1 / 40 }
  local roll = ferro.track { gauge = 1.435, rail = rail, ferro.straight { length = 100 }, rail_support = true }
  local plain = ferro.track { gauge = 1.435, rail = rail, ferro.straight { length = 100 } }
  local weight = (32000 + 2 * 2615 + 4 * 1813) * 9.81
  local function run(v, c, out)
    local sim = ferro.simulation { vehicle = v, track = c.contact and c.track, speed = 30, dt = 2.5e-4, contact = c.contact }
    local Q0 = c.contact and sim:get("1.1.1.L.Q")
    sim:set { ["1.1.1.y"] = 0.002, ["1.dpsi"] = 0.01 }
    sim:record { file = out, rate = 1000, contact = c.contact and { "1.1.1", "1.2.2" } or nil }
    sim:run { time = 0.1, progress = false }
    local values = {}
    for i, ch in ipairs(sim.recording.channels) do values[i] = sim:get(ch) end
    sim:close()
    return values, Q0
  end
  for _, c in ipairs { { name = "track springs" }, { name = "cone", contact = "cone", track = plain },
                       { name = "multi-Hertz", contact = "multi-hertz", track = plain },
                       { name = "rail masses", contact = "multi-hertz", track = roll } } do
    local v = ferro.model("manchester1", { contact = c.contact, equilibrate = false })
    v:equilibrate { contact = c.contact, track = c.contact and c.track }
    local file = t.tmpdir .. "/whole.model"
    v:save(file)
    local v2 = ferro.load(file)
    local ea, eb, keys, same_eq = v:model():equilibrium(), v2:model():equilibrium(), 0, true
    for k, x in pairs(ea) do
      keys = keys + 1
      same_eq = same_eq and #eb[k] == #x
      for i = 1, #x do same_eq = same_eq and eb[k][i] == x[i] end
    end
    t.check(same_eq and keys == 4, c.name .. ": every equilibrium array of the model comes back (" .. keys .. ")")
    if c.track == roll then
      t.near_rel(ea.rail0[2], -54595 / 100e6, 0.01, "rail masses: their equilibrium sink Q / k_z is saved")
    end
    local a, Qa = run(v, c, t.tmpdir .. "/whole_a.csv")
    local b, Qb = run(v2, c, t.tmpdir .. "/whole_b.csv")
    local same = #a == #b and #a > 0
    for i = 1, #a do same = same and a[i] == b[i] end
    t.check(same, c.name .. ": save -> load -> run gives every recorded value bit for bit (" .. #a .. " channels)")
    t.check(read(t.tmpdir .. "/whole_a.csv") == read(t.tmpdir .. "/whole_b.csv"), c.name .. ": and the same output file")
    if c.contact then
      t.check(Qb == Qa, string.format("%s: the loaded model starts at the saved static wheel load (%.2f kN, "
              .. "saved from %.2f kN)", c.name, Qb / 1e3, Qa / 1e3))
    end
    if c.contact == "multi-hertz" then
      t.near_rel(Qb, weight / 8, 2e-3, c.name .. ": an eighth of the weight on each wheel")
    end
  end
end

function T.equilibrium_of_the_wrong_size_is_refused(t)
  local v = ferro.vehicle { name = "one" }
  local car = v:carbody { mass = 1000, inertia = { 1, 1, 1 }, h = 1 }
  v:connect(v.track, car, ferro.spring { k = { 1e6, 1e6, 1e6 } })
  v:equilibrate()
  v.equilibrium.d0[#v.equilibrium.d0 + 1] = 0
  v._model = nil
  t.check_error(function() v:model() end, "equilibrium: field 'd0' has 7 values, the model expects 6")
end

function T.model_files_cannot_run_code(t)
  local file = t.tmpdir .. "/evil.model"
  local f = assert(io.open(file, "w"))
  f:write('os.execute("touch ' .. t.tmpdir .. '/pwned")\nreturn {}\n')
  f:close()
  t.check_error(function() ferro.load(file) end, "evil.model:1: expected a value.*data only")
  t.check(io.open(t.tmpdir .. "/pwned") == nil, "nothing ran")
  f = assert(io.open(file, "w"))
  f:write('while true do end\n')
  f:close()
  t.check_error(function() ferro.load(file) end, "evil.model:1: .*data only")
  f = assert(io.open(file, "wb"))
  f:write(string.dump(function() return {} end))
  f:close()
  t.check_error(function() ferro.load(file) end, "evil.model:1: expected a value")
end

function T.model_scripts_have_strict_globals(t)
  local file = t.tmpdir .. "/strict_model.lua"
  local f = assert(io.open(file, "w"))
  f:write('return function(opts) local v = ferro.vehicle{} ; undefined_thing = 1 ; return v end\n')
  f:close()
  t.check_error(function() ferro.model(file) end, "assignment to undefined global 'undefined_thing'")
end

return T
