-- Trains in the DSL: articulated cars on Jacobs bogies built by chained duplication equal the same
-- train written out by hand, a shared bogie carries half of each neighbouring carbody at rest, errors
-- name the car, the print lists the links between cars, and building, specifying and printing a long
-- train cost the size of the train (Lua instruction counts, no timing).
local T = {}

local L, G = 18.7, 9.81          -- car length between bogie centres [m]; gravity of ferro.vehicle
local CAR = { mass = 24000, inertia = { 60e3, 1.2e6, 1.2e6 }, h = 1.9 }
local BOGIE = { mass = 2500, inertia = { 1.6e3, 1.5e3, 3e3 }, h = 0.6 }
local WS = { mass = 1500, inertia = { 900, 100, 900 }, r0 = 0.46 }

local function copy(t, x) local c = {}; for k, v in pairs(t) do c[k] = v end; c.x = x; return c end
local primary = ferro.spring { name = "primary", at = { 0, 1.0, 0 }, k = { 30e6, 4e6, 1.2e6 }, c = { 0, 0, 4e3 } }
local track = ferro.spring { name = "wheel", at = { 0, 0.75, 0 }, k = { 10e6, 2e6, 1.2e9 }, c = { 0.5e6, 0.5e6, 1e4 } }
local function secondary(x) return ferro.spring { name = "secondary", at = { x, 1.2, 0.8 - CAR.h },
  k = { 150e3, 150e3, 400e3 }, c = { 0, 30e3, 20e3 } } end
local function link(x) return ferro.coupler { name = "link", at = { x, 0, 1.0 - CAR.h }, slack = 0,
  k_draw = 5e6, buffer_gap = 0, k_buffer = 5e6, c = 1e4, k_transverse = 1e5, c_transverse = 1e3 } end

-- a bogie with its two wheelsets, primary springs and wheels on track springs, written out
local function bogie_by_hand(v, car, x)
  local b = car:bogie(copy(BOGIE, x))
  for _, wx in ipairs { 1.5, -1.5 } do
    local w = b:wheelset(copy(WS, wx))
    v:connect(w, b, primary, { mirror = "y" })
    v:connect(v.track, w, track, { mirror = "y" })
  end
  return b
end

-- n articulated cars: car I owns its front bogie I.1, its rear rests on bogie I+1.1 of the next
-- car; the last car owns its rear bogie too (n + 1 bogies)
local function by_chain(n)
  local v = ferro.vehicle { name = "train" }
  local cars = { v:carbody(copy(CAR, 0)) }
  local b = cars[1]:bogie(copy(BOGIE, L / 2))
  local w = b:wheelset(copy(WS, 1.5))
  v:connect(w, b, primary, { mirror = "y" })
  v:connect(v.track, w, track, { mirror = "y" })
  w:duplicate { x = -1.5 }
  v:connect(cars[1], b, secondary(L / 2), { mirror = "y" })
  if n > 1 then
    cars[2] = cars[1]:duplicate { x = -L }
    v:connect(cars[1], v:body("2.1"), secondary(-L / 2), { mirror = "y" })
    v:connect(cars[1], cars[2], link(-L / 2))
  end
  for i = 3, n do cars[i] = cars[i - 1]:duplicate { x = -(i - 1) * L, chain = cars[i - 2] } end
  v:body(n .. ".1"):duplicate { x = -L / 2 }
  return v, cars
end

local function by_hand(n)
  local v = ferro.vehicle { name = "train" }
  local cars = {}
  for i = 1, n do
    cars[i] = v:carbody(copy(CAR, -(i - 1) * L))
    bogie_by_hand(v, cars[i], L / 2)
    v:connect(cars[i], v:body(i .. ".1"), secondary(L / 2), { mirror = "y" })
    if i > 1 then
      v:connect(cars[i - 1], v:body(i .. ".1"), secondary(-L / 2), { mirror = "y" })
      v:connect(cars[i - 1], cars[i], link(-L / 2))
    end
  end
  bogie_by_hand(v, cars[n], -L / 2)
  v:connect(cars[n], v:body(n .. ".2"), secondary(-L / 2), { mirror = "y" })
  return v, cars
end

-- 12 digits, and the round-off of positions summed in another order (1e-12 m) taken as zero
local function num(x) return string.format("%.12g", math.abs(x) < 1e-12 and 0.0 or x + 0.0) end

-- the compiled connection arrays as sorted rows, and the body arrays in order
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
    local s = {}
    for i, x in ipairs(m:array(name)) do s[i] = num(x) end
    rows[#rows + 1] = name .. ": " .. table.concat(s, " ")
  end
  return table.concat(rows, "\n")
end

-- bodies of the two trains in the same order: the hand-written one makes the bogie before its
-- wheelsets, as duplication does
function T.chained_train_equals_hand_written(t)
  local v1 = by_chain(4)
  local v2 = by_hand(4)
  t.equal(#v1.bodies, #v2.bodies, "same number of bodies")
  t.equal(#v1.conns, #v2.conns, "same number of connections")
  t.equal(body_rows(v1), body_rows(v2), "chained bodies = hand-written (compiled arrays)")
  t.equal(conn_rows(v1), conn_rows(v2), "chained connections = hand-written (compiled arrays)")
  t.check(v1:body("3.1") and v1:body("4.2") and v1:body("4.2.2"), "numbering I.J.K: bogies 3.1, 4.2, wheelset 4.2.2")
  t.check(v1:connection("link/3-4") ~= nil, "inter-car link named after the two cars")
end

-- each shared bogie carries half of each neighbouring carbody (the static vertical forces of the
-- secondary springs), the end bogies half of one; the couplers carry nothing at rest
function T.shared_bogie_carries_half_of_each_car(t)
  local v = by_chain(4)
  v:equilibrate {}
  local half = CAR.mass * G / 2
  local function fz(name) return math.abs(v:preload(name .. "/L")[3]) + math.abs(v:preload(name .. "/R")[3]) end
  for i = 2, 4 do
    t.near_rel(fz("secondary/" .. (i - 1) .. "-" .. i .. ".1"), half, 5e-3,
               string.format("bogie %d.1 carries half of car %d", i, i - 1))
    t.near_rel(fz("secondary/" .. i .. "-" .. i .. ".1"), half, 5e-3,
               string.format("bogie %d.1 carries half of car %d", i, i))
  end
  t.near_rel(fz("secondary/1-1.1"), half, 5e-3, "front end bogie 1.1: half of car 1")
  t.near_rel(fz("secondary/4-4.2"), half, 5e-3, "rear end bogie 4.2: half of car 4")
  for i = 2, 4 do
    local f = v:preload("link/" .. (i - 1) .. "-" .. i)
    t.near(math.abs(f[1]) + math.abs(f[2]) + math.abs(f[3]), 0, 1e-6, "no coupler force at rest, cars " .. (i - 1) .. "-" .. i)
  end
end

function T.chain_errors_name_the_car(t)
  local v, cars = by_chain(2)      -- car 2 has bogies 2.1 and 2.2
  t.check_error(function() cars[2]:duplicate { x = -2 * L, chain = v:body("1.1") } end, "must be another carbody")
  t.check_error(function() v:body("2.1"):duplicate { x = 0, chain = cars[1] } end, "joins carbodies; bogie 2.1")
  -- car 2 has no bogie 2.3, so the link of car 1's bogie 1.3 to car 2 has no counterpart
  bogie_by_hand(v, cars[1], -L / 2 + 1)
  local b13 = bogie_by_hand(v, cars[1], -L / 2 + 2)
  v:connect(b13, cars[2], ferro.damper { name = "yaw", at = { 0, 1.4, 0 }, dir = { 1, 0, 0 }, c = 1e5 })
  t.check_error(function() cars[2]:duplicate { x = -2 * L, chain = cars[1] } end,
                "car 2 chained to car 1: bogie 1.3 has no counterpart", nil, true)
end

function T.print_shows_the_cars(t)
  local v = by_chain(3)
  local s = tostring(v)
  t.check(s:find("3 cars", 1, true) ~= nil, "header counts the cars")
  t.check(s:find("connections between cars:", 1, true) ~= nil, "links between cars listed apart")
  local between = s:match("connections between cars:\n(.*)$")
  t.check(between and between:find("secondary/1-2.1/L", 1, true) and between:find("link/2-3", 1, true),
          "the secondary of car 1 on bogie 2.1 and the link 2-3 are between cars")
  t.check(not (between or ""):find("primary", 1, true), "no connection inside a car listed between cars")
  t.check(s:find("\n    2.1 +bogie [^\n]*shared with car 1\n") ~= nil, "bogie 2.1 marked as shared with car 1")
  t.check(s:find("\n    1.1 +bogie [^\n]*shared") == nil, "the end bogie 1.1 is not marked shared")
end

-- Lua VM instructions of f (a count hook every 100 instructions)
local function work(f)
  local n = 0
  debug.sethook(function() n = n + 1 end, "", 100)
  local ok, err = pcall(f)
  debug.sethook()
  assert(ok, err)
  return n
end

-- 8x the cars costs 8x the work (within 25 %), for building by duplication, the spec handed to the
-- compiler and the print; quadratic passes would cost about 64x
function T.long_train_costs_are_linear(t)
  local function costs(n)
    local v
    local build = work(function() v = by_chain(n) end)
    local spec = work(function() v:spec() end)
    local print_ = work(function() tostring(v) end)
    return build, spec, print_
  end
  costs(8)   -- warm the caches of the modules
  local b1, s1, p1 = costs(64)
  local b2, s2, p2 = costs(512)
  t.check(b2 / b1 < 8 * 1.25, string.format("build by duplication: 512 / 64 cars = %.2f x the work", b2 / b1))
  t.check(s2 / s1 < 8 * 1.25, string.format("spec: 512 / 64 cars = %.2f x the work", s2 / s1))
  t.check(p2 / p1 < 8 * 1.25, string.format("print: 512 / 64 cars = %.2f x the work", p2 / p1))
end

-- one carbody carrying n wheelsets, each on a track spring (the widest sibling list): building and
-- printing cost n, not n^2 (each new wheelset's collision check looks at its neighbours in x only)
function T.many_siblings_cost_linear(t)
  local function costs(n)
    local v = ferro.vehicle { name = "siblings" }
    local build = work(function()
      local car = v:carbody(copy(CAR, 0))
      for i = 1, n do
        local w = car:wheelset(copy(WS, i * 0.01))
        v:connect(v.track, w, track)
      end
    end)
    return build, work(function() tostring(v) end), work(function() v:spec() end)
  end
  costs(10)
  local b1, p1, s1 = costs(500)
  local b2, p2, s2 = costs(4000)
  t.check(b2 / b1 < 8 * 1.25, string.format("build: 4000 / 500 wheelsets = %.2f x the work", b2 / b1))
  t.check(p2 / p1 < 8 * 1.25, string.format("print: 4000 / 500 wheelsets = %.2f x the work", p2 / p1))
  t.check(s2 / s1 < 8 * 1.25, string.format("spec: 4000 / 500 wheelsets = %.2f x the work", s2 / s1))
end

---------------------------------------------------------------- the TGV Duplex model

local contact = require "ferro.contact"
local built = {}
local function tgv(model)        -- built and equilibrated once per contact model
  if not built[model] then built[model] = ferro.model("tgv_duplex", { contact = model }) end
  return built[model]
end
local function plain_track(irregular)
  return ferro.track { gauge = 1.435, rail = ferro.profile.uic60 { incline = 1 / 40 }, ferro.straight { length = 1000 },
    irregularities = irregular and ferro.irregularities.psd { spectrum = "ERRI-B176-low", seed = 3, length = 1000, fade = 20 } or nil }
end

local function counts(v)
  local n, mass = { 0, 0, 0 }, 0
  for _, b in ipairs(v.bodies) do
    if b.level > 0 then n[b.level] = n[b.level] + 1; mass = mass + b.mass end
  end
  return n, mass
end

-- 2 power cars + 8 trailers on 13 bogies (2 x 2 + 9 Jacobs), 26 wheelsets, 380 t (public figures);
-- at rest each Jacobs bogie carries half of each trailer next to it, the couplers nothing
function T.tgv_duplex_topology_and_static_loads(t)
  local v = ferro.model("tgv_duplex")
  local n, mass = counts(v)
  t.equal(n[1], 10, "10 carbodies")
  t.equal(n[2], 13, "13 bogies: 2 per power car, 9 Jacobs bogies")
  t.equal(n[3], 26, "26 wheelsets")
  t.near_rel(mass, 380e3, 1e-3, "380 t")
  local trailer = v:body("2").mass * G / 2
  for i = 3, 9 do
    for _, name in ipairs { "secondary/" .. (i - 1) .. "-" .. i .. ".1", "secondary/" .. i .. "-" .. i .. ".1" } do
      local fz = math.abs(v:preload(name .. "/L")[3]) + math.abs(v:preload(name .. "/R")[3])
      t.near_rel(fz, trailer, 5e-3, "Jacobs bogie " .. i .. ".1: " .. name .. " carries half a trailer")
    end
  end
  for _, name in ipairs { "coupler/1-2", "coupler/9-10" } do
    local f = v:preload(name)
    t.near(math.abs(f[1]) + math.abs(f[2]) + math.abs(f[3]), 0, 1e-9, name .. ": no force at rest")
  end
end

-- a saved train loads back with the same compiled arrays and the same print
function T.tgv_duplex_save_load(t)
  local v = ferro.model("tgv_duplex")
  local path = t.tmpdir .. "/tgv_duplex.model"
  v:save(path)
  local w = ferro.load(path)
  t.equal(body_rows(w), body_rows(v), "bodies after save and load")
  t.equal(conn_rows(w), conn_rows(v), "connections after save and load")
  t.equal(tostring(w), tostring(v), "the same print, Jacobs bogies and links between cars included")
end

-- on its wheels (multi-Hertzian contact): the 52 wheel loads sum to the weight within 0.1 %
function T.tgv_duplex_wheel_loads_sum_to_the_weight(t)
  local v = tgv("multi-hertz")
  local _, mass = counts(v)
  local sim = ferro.simulation { vehicle = v, track = plain_track(false), speed = 0.0, start = 300,
                                 contact = "multi-hertz", creep = "polach" }
  local sum = 0
  for _, b in ipairs(v.bodies) do
    if b.level == 3 then sum = sum + sim:get(b.name .. ".L.Q") + sim:get(b.name .. ".R.Q") end
  end
  sim:close()
  t.near_rel(sum, mass * G, 1e-3, string.format("sum of the 52 wheel loads %.6g N = weight %.6g N", sum, mass * G))
end

-- 10 s at 25 m/s over irregularities without divergence, on each registered contact model (2 s, 50 m
-- of irregularities, on the strips: 52 semi-Hertzian wheels cost some 15 times the multi-Hertzian ones)
local RUN_TIME = { ["semi-hertz"] = 2 }
function T.tgv_duplex_runs_10_s_on_each_contact_model(t)
  for _, model in ipairs(contact.models) do
    -- "table" runs on a table another program wrote (test_contact_table.lua runs it)
    if model ~= "table" then
    -- on the strips the train starts from the multi-Hertzian equilibrium (the same profiles; the
    -- semi-Hertzian one of 52 wheels takes a minute and a half to find): a first small settling
    local v = tgv(model == "semi-hertz" and "multi-hertz" or model)
    local sim = ferro.simulation { vehicle = v, track = plain_track(true), speed = 25, start = 300,
                                   contact = model, creep = "polach" }
    local T_run = RUN_TIME[model] or 10
    local ok, err = pcall(sim.run, sim, { time = T_run, progress = false })
    local y = ok and sim:get("1.1.1.y") or 0 / 0
    local simulated = sim.stats.simulated
    sim:close()
    t.near(simulated, T_run, 1e-6, string.format("%s: %g s simulated", model, T_run))
    t.check(ok, string.format("%s: %g s at 25 m/s without divergence%s", model, T_run, ok and "" or (": " .. tostring(err))))
    t.check(math.abs(y) < 0.01, string.format("%s: leading wheelset within 10 mm of the track centre (%.3g mm)", model, y * 1e3))
    end
  end
end

-- only the power cars driven (a torque T on each of their 8 axles, the train free: no speed hold):
-- the train accelerates at a = 8 T / r0 / M_eff (M_eff: masses plus the wheelsets' spin inertia
-- I / r0^2) and each power car's coupler carries the trailers' share of its traction,
-- 4 T / r0 x (1 - 2 M_eff(power car) / M_eff): tension ahead, compression behind, nothing in the middle
function T.tgv_duplex_couplers_balance_the_traction(t)
  local v = tgv("multi-hertz")
  local sim = ferro.simulation { vehicle = v, track = plain_track(false), speed = 25, start = 300,
                                 contact = "multi-hertz", creep = "polach", hold_speed = false }
  t.near(sim:get("coupler/1-2.Fx"), 0, 1e-6, "coupler 1-2: no force at rest")
  local torque, set, r0 = 2000, {}, 0.46
  local M, M_pc = 0, 0
  for _, b in ipairs(v.bodies) do
    if b.level > 0 then
      local m = b.mass + (b.level == 3 and b.inertia[2] / b.r0 ^ 2 or 0)
      M = M + m
      if b.I == 1 then M_pc = M_pc + m end
      if b.level == 3 and (b.I == 1 or b.I == 10) then set[b.name .. ".torque"] = torque end
    end
  end
  sim:set(set)
  local file = t.tmpdir .. "/train_traction.csv"
  sim:record { file = file, rate = 200, channels = { "coupler/1-2.Fx", "coupler/9-10.Fx", "articulation/5-6.Fx", "5.dx" } }
  sim:run { time = 3, progress = false }
  sim:close()
  local n, f1, f2, fm, dv0, dv1, t0, t1 = 0, 0, 0, 0
  for line in io.lines(file) do
    local c = {}
    for x in line:gmatch("[^,]+") do c[#c + 1] = tonumber(x) end
    if c[1] and c[1] >= 1 then
      n, f1, f2, fm = n + 1, f1 + c[3], f2 + c[4], fm + c[5]
      if not dv0 then dv0, t0 = c[6], c[1] end
      dv1, t1 = c[6], c[1]
    end
  end
  f1, f2, fm = f1 / n, f2 / n, fm / n
  local a = 8 * torque / r0 / M
  local share = 4 * torque / r0 * (1 - 2 * M_pc / M)
  t.near_rel((dv1 - dv0) / (t1 - t0), a, 0.02, string.format("the train accelerates at 8 T / r0 / M_eff = %.4g m/s2", a))
  t.near_rel(f1, share, 0.03, string.format("coupler 1-2 pulls the trailers: mean %.5g N over 1-3 s", f1))
  t.near_rel(-f2, share, 0.03, string.format("coupler 9-10 pushes them: mean %.5g N", f2))
  t.near(fm, 0, 0.03 * share, string.format("the middle articulation 5-6 carries nothing on average (%.3g N)", fm))
end

return T
