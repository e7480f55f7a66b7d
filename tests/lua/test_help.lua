-- Discovery: sim:channels() lists every channel the engine accepts, with the unit the recorder
-- writes, and nothing it refuses; help(obj) lists methods and fields one line each, and every
-- documented member exists (the descriptions do not go stale).
local T = {}

function T.channels_of_a_vehicle_on_its_wheels(t)
  local v = ferro.model("manchester1", { contact = "multi-hertz" })
  local sim = ferro.simulation { vehicle = v, speed = 20, contact = "multi-hertz" }
  local list = sim:channels()
  -- 7 bodies x (18 DOF channels + ax, ay, az), 4 axle torques, 12 per connection, and each of the
  -- 8 wheels' contact outputs
  local nconn, nout = #v.conns, #require("ferro.contact").wheel_outputs
  t.equal(#list, 2 + 7 * 21 + 4 + 12 * nconn + 8 * nout, "every channel is listed")
  local seen, units, twice = {}, {}, nil
  for _, c in ipairs(list) do
    if seen[c.name] then twice = c.name end
    seen[c.name] = true
    units[c.name] = c.unit
  end
  t.check(not twice, "each channel listed once: " .. tostring(twice))
  t.equal(units["1.1.1.y"], "m", "a displacement in m")
  t.equal(units["1.dpsi"], "rad/s", "a yaw rate in rad/s")
  t.equal(units["1.ay"], "m/s2", "a felt acceleration in m/s2")
  t.equal(units["1.1.1.R.YQ"], "-", "Y/Q without unit")
  t.equal(units["1.1.2.torque"], "N m", "an axle torque in N m")
  t.equal(units[v.conns[1].name .. ".Fz"], "N", "a connection force in N")
  for _, c in ipairs(list) do
    if not seen.bad and not pcall(sim.get, sim, c.name) then seen.bad = c.name end
  end
  t.check(not seen.bad, "each listed channel can be read: " .. tostring(seen.bad))
  local wheel = sim:channels("^1%.1%.1%.L%.")
  t.equal(#wheel, nout, "a pattern keeps the matching names")
  t.check(tostring(wheel):find("1.1.1.L.Q%s+%[N%]"), "printed one a line with the unit")
  t.check_error(function() sim:channels(3) end, "expected a Lua pattern")
end

-- one of each object of the series, assessment, stability, bifurcation and campaign modules: a mass on
-- a spring and damper (frequency sqrt(k/m)/2pi, damping ratio c / (2 sqrt(k m)))
local function landed_examples(t)
  local v = ferro.vehicle { name = "osc", gravity = 0 }
  local body = v:carbody { mass = 1000, inertia = { 1, 1, 1 }, h = 1 }
  v:connect(v.track, body, ferro.spring { k = { 1e6, 1e6, 1e6 }, c = { 2e3, 2e3, 2e3 } })
  local sim = ferro.simulation { vehicle = v, speed = 10 }
  local path = t.tmpdir .. "/help_osc.csv"
  sim:set { ["1.z"] = 0.01 }
  sim:record { file = path, rate = 200, channels = { "1.z", "1.az" } }
  sim:run { time = 0.2 }
  local rl = ferro.root_locus { vehicle = v, speeds = { 5, 10 } }
  local d = ferro.bifurcation.ramp(sim, { to = 5, time = 0.2, window = 0.05, channels = { "1.z" } })
  local c = ferro.campaign { name = "help", dir = t.tmpdir .. "/help_campaign", vary = { k = { 1, 2 } },
                             run = function(case) return { k = case.k } end }
  local snap = sim:snapshot()
  local ex = { ["ferro.Series"] = sim:series("1.z"), ["ferro.Table"] = sim:read(), ["ferro.Modes"] = sim:modes(),
               ["ferro.RootLocus"] = rl, ["ferro.Bifurcation"] = d, ["ferro.Campaign"] = c, ["ferro.Snapshot"] = snap,
               ["ferro.AssessResult"] = select(2, ferro.assess.sperling(sim:series("1.az"), "vertical")),
               ["ferro.CriticalSpeed"] = ferro.critical_speed { vehicle = v, range = { 1, 10 } },
               ["ferro.assess"] = ferro.assess, ["ferro.bifurcation"] = ferro.bifurcation }
  sim:close()
  return ex
end

function T.help_lists_members(t)
  local help = ferro.help
  local v = ferro.vehicle { name = "h" }
  local car = v:carbody { mass = 1000, inertia = { 1, 1, 1 }, h = 1 }
  v:connect(v.track, car, ferro.spring { k = { 1e6, 1e6, 1e6 } })
  local sim = ferro.simulation { vehicle = v, speed = 5 }
  local text = help.text(sim)
  t.check(text:find("^ferro.Simulation: simulation of \"h\""), "the class and the object")
  t.check(text:find("\n  :run +sim:run{"), "a method with its line")
  t.check(text:find("\n  %.dt +0%.00025  %-%- time step %[s%]"), "a field with its value and meaning")
  t.check(not text:find("_h"), "no internals")
  t.check(help.text(ferro):find("\n  %.simulation +ferro%.simulation{"), "help(ferro) lists the library")
  t.check(help.text(ferro.simulation):find("^ferro%.simulation: "), "help(function) names it")
  t.check(help.text(ferro):find("\n  %.damper +ferro%.damper{...} %-> a connection"), "connection types described")
  t.check(help.text(3):find("^a number: 3"), "a plain value")
  local geo = ferro.contact_geometry { wheel = ferro.profile.s1002(), rail = ferro.profile.uic60 { incline = 1 / 40 } }
  local track = ferro.track { ferro.straight { length = 10 } }
  local examples = { ["ferro.Simulation"] = sim, ["ferro.Vehicle"] = v, ["ferro.Body"] = car, ["ferro.Track"] = track,
                     ["ferro.ContactGeometry"] = geo, ["ferro.Profile"] = ferro.profile.s1002(), ["ferro.plot"] = ferro.plot,
                     ferro = ferro }
  for class, obj in pairs(landed_examples(t)) do examples[class] = obj end
  for class, docs in pairs(help.doc) do
    local obj = examples[class]
    t.check(obj ~= nil, "an example of " .. class)
    local listed = help.text(obj)
    for member in pairs(docs) do
      if not listed:find("\n  [.:]" .. member .. " ") then t.check(false, class .. ": documented '" .. member .. "' is listed") end
    end
  end
end

function T.help_knows_the_landed_objects(t)
  local help = ferro.help
  local ex = landed_examples(t)
  t.check(help.text(ex["ferro.Series"]):find("\n  :percentile +s:percentile%(p"), "a series' methods, one line each")
  t.check(help.text(ex["ferro.Table"]):find("\n  :series +r:series%(name%)"), "a table's methods")
  local modes = help.text(ex["ferro.Modes"])
  t.check(modes:find("\n  :oscillatory +m:oscillatory") and modes:find("\n  %.least +%d+  %-%- index"), "the modes' method and fields")
  t.check(help.text(ex["ferro.RootLocus"]):find("^ferro.RootLocus"), "a root locus")
  t.check(help.text(ex["ferro.Bifurcation"]):find("\n  :csv +d:csv%(path%)"), "a bifurcation diagram")
  t.check(help.text(ex["ferro.Campaign"]):find("\n  :run +c:run{"), "a campaign")
  t.check(help.text(ex["ferro.Snapshot"]):find("\n  :info +snap:info%(%)"), "a snapshot")
  t.check(help.text(ex["ferro.AssessResult"]):find("\n  :get +res:get%(quantity"), "an assessment table")
  t.check(help.text(ferro.assess):find("\n  :en14363 +assess.en14363"), "the assessment module")
  local lib = help.text(ferro)
  for _, f in ipairs { "read", "series", "root_locus", "critical_speed", "nonlinear_critical_speed", "campaign", "assess" } do
    if not lib:find("\n  %." .. f .. " [^\n]-ferro%." .. f) then t.check(false, "help(ferro) describes ferro." .. f) end
  end
  -- the modes listed are those of the mass on its springs: f = sqrt(k/m)/2pi
  local m = ex["ferro.Modes"][ex["ferro.Modes"].least]
  t.near_rel(math.sqrt(m.re ^ 2 + m.im ^ 2) / (2 * math.pi), math.sqrt(1e6 / 1000) / (2 * math.pi), 1e-4,
             "the example's modes: sqrt(k/m)/2pi")
end

return T
