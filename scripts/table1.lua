-- The runs of Table 1 of the VOCO paper (Chollet, Ayasse et al., "The VOCO multibody software in the
-- context of real time simulation"): the TGV Duplex train (models/tgv_duplex.lua, 26 wheelsets)
-- against its power car alone (models/tgv_powercar.lua, 4 wheelsets), 1 km at 25 m/s (40 s) on a
-- sinuous track with irregularities, dt = 2.5e-4 s, 50 Hz output, contact details of wheelset 1.1.1
-- only; then the paper's figure 4: the time step raised until the train diverges in the first curve.
--   ./ferro scripts/table1.lua [time] [rows]   time: simulated seconds per run (default 40);
--   rows: the rows to run, e.g. 1 or 1,3 (default all)
-- Rows need their contact model registered (require "ferro.contact".models): a row whose model or
-- option this ferro lacks says so and is not run.
local contact = require "ferro.contact"
local T_RUN = tonumber(arg and arg[1]) or 40
local V, DT, OUT = 25, 2.5e-4, "build/table1"
os.execute("mkdir -p " .. OUT)

-- the sinuous track: 250 m of straight to hold the train, then two reverse curves R = 600 m with
-- 100 mm of cant and 50 m Bloss transitions, then straight; ERRI B176 low-level irregularities
-- (a realisation of the spectrum fitted to measured European track) over the whole 1.4 km
local R, CANT = 600, 0.10
local SECTIONS = {   -- kind, length [m], radius, name (for the diagnosis of a divergence)
  { "straight", 250, nil, "the first straight" },
  { "transition", 50, R, "the entry transition of the first curve" },
  { "curve", 200, R, "the first curve (R = 600 m, left)" },
  { "transition", 50, math.huge, "the exit transition of the first curve" },
  { "straight", 80, nil, "the straight between the curves" },
  { "transition", 50, -R, "the entry transition of the second curve" },
  { "curve", 200, -R, "the second curve (R = 600 m, right)" },
  { "transition", 50, math.huge, "the exit transition of the second curve" },
  { "straight", 470, nil, "the last straight" },
}
local function sinuous(rail_support)
  local t = { gauge = 1.435, rail = ferro.profile.uic60 { incline = 1 / 40 }, rail_support = rail_support or nil,
    irregularities = ferro.irregularities.psd { spectrum = "ERRI-B176-low", seed = 11, length = 1400, fade = 20 } }
  for _, e in ipairs(SECTIONS) do
    if e[1] == "straight" then t[#t + 1] = ferro.straight { length = e[2] }
    elseif e[1] == "curve" then t[#t + 1] = ferro.curve { length = e[2], radius = e[3], cant = CANT }
    else t[#t + 1] = ferro.transition { length = e[2], radius = e[3], cant = e[3] == math.huge and 0 or CANT, shape = "bloss" } end
  end
  return ferro.track(t)
end
local function section_at(s)
  local s0 = 0
  for _, e in ipairs(SECTIONS) do
    if s < s0 + e[2] then return e[4] end
    s0 = s0 + e[2]
  end
  return "beyond the track"
end
local START = 220            -- the leading power car's CoG: the whole train stands on the track

local function registered(model)
  for _, m in ipairs(contact.models) do if m == model then return true end end
  return false
end

-- rows of the paper: contact model, rail roll, contact options, step; the paper's figures [s]
local ROWS = {
  { label = "Multi-Hz", model = "multi-hertz", paper = { "38", "6.4", "42" } },
  { label = "Semi-Hz", model = "semi-hertz", paper = { "99", "16", "104" } },
  { label = "Semi-Hz + rail roll", model = "semi-hertz", roll = true, paper = { "154", "24", "156" } },
  { label = "Semi-Hz +rr +plast.", model = "semi-hertz", roll = true, options = { sigma_max = 400e6 },
    paper = { "168", "26", "169" } },
  { label = "  same, dt = 1e-3", model = "semi-hertz", roll = true, options = { sigma_max = 400e6 }, dt = 1e-3,
    paper = { "56", "-", "-" } },
  -- beyond the paper's rows: the multi-Hertzian contact from strips (the paper's section 5.3, one main
  -- and a few secondary strips per zone instead of the full strips), with and without rail roll
  { label = "Multi-Hz from strips", model = "multi-hertz-strips", paper = { "-", "-", "-" } },
  { label = "  same + rail roll", model = "multi-hertz-strips", roll = true, paper = { "-", "-", "-" } },
  { label = "  same +rr +plast.", model = "multi-hertz-strips", roll = true, options = { sigma_max = 400e6 },
    paper = { "-", "-", "-" } },
}

local models = {}   -- equilibrated vehicles by model name, contact model and rail roll
local function vehicle(name, row, track)
  local key = name .. "/" .. row.model .. (row.roll and "/rr" or "")
  if not models[key] then
    local v = ferro.model(name, { contact = row.model, equilibrate = false })
    local opts = { contact = row.model, track = track, creep = "polach" }
    if name == "tgv_duplex" then opts.tol = 1e-6 end
    v:equilibrate(opts)
    models[key] = v
  end
  return models[key]
end

-- one run: the processor time of the run [s] (on a shared machine steadier than the wall clock,
-- which the simulation's statistics keep) and those statistics, or nil and the error
local function run(name, row, track, t_run, record)
  local v = vehicle(name, row, track)
  local ok, sim = pcall(ferro.simulation, { vehicle = v, track = track, speed = V, dt = row.dt or DT, start = START,
    contact = row.model, creep = "polach", contact_options = row.options })
  if not ok then return nil, sim end
  if record then
    sim:record { file = string.format("%s/%s_%s.csv", OUT, name, record), rate = 50, contact = { "1.1.1" } }
  end
  local c0 = os.clock()
  local okr, st = pcall(sim.run, sim, { time = t_run, progress = false })
  local cpu = os.clock() - c0
  local stats = sim.stats
  sim:close()
  if not okr then return nil, st end
  return cpu, stats
end

print(string.format("Table 1 - simulations of a %g s run at %g m/s (%g m), dt = %g s, 50 Hz output, contact details of wheelset 1.1.1",
                    T_RUN, V, V * T_RUN, DT))
print("ferro: processor seconds of each run on this machine (VOCO's figures beside, in its layout); the last column: train / (power car x 26/4)")
print(string.format("%-22s %-22s %-22s %-22s %s", "< " .. T_RUN .. "\" real time:", "TGV Duplex, 10 cars", "TGV Duplex, power car",
                    "power car x 26/4", "train / (x 26/4)"))
local track_plain, track_roll = sinuous(false), sinuous(true)
local ONLY = nil
if arg and arg[2] then
  ONLY = {}
  for w in arg[2]:gmatch("[^,%s]+") do
    local n = math.tointeger(tonumber(w))
    if not n or not ROWS[n] then error(string.format("table1.lua: rows must be numbers from 1 to %d, got '%s'", #ROWS, w), 0) end
    ONLY[n] = true
  end
end
for i, row in ipairs(ROWS) do
  local why
  if ONLY and not ONLY[i] then
    why = "not asked for (rows " .. arg[2] .. ")"
  elseif not registered(row.model) then
    why = string.format("contact model %q not registered in this ferro (models: %s)", row.model, table.concat(contact.models, ", "))
  end
  if why then
    print(string.format("%-22s not run: %s  [VOCO %s\" / %s\" / %s\"]", row.label, why, row.paper[1], row.paper[2], row.paper[3]))
  else
    local track = row.roll and track_roll or track_plain
    local tt, et = run("tgv_duplex", row, track, T_RUN, "row" .. i)
    local tp, ep = run("tgv_powercar", row, track, T_RUN, "row" .. i)
    local function cell(t, paper) return string.format("%8.2f\" (VOCO %s\")", t, paper) end
    if tt and tp then
      print(string.format("%-22s %-22s %-22s %-22s %.3f", row.label, cell(tt, row.paper[1]), cell(tp, row.paper[2]),
                          cell(tp * 26 / 4, row.paper[3]), tt / (tp * 26 / 4)))
    else
      local msg = tostring(et or ep):gsub("\n.*", "")
      if row.options and msg:find("sigma_max", 1, true) then   -- the option, not the run, is missing
        print(string.format("%-22s not run: the plasticity option sigma_max is not known here (%s)", row.label, msg))
      else
        print(string.format("%-22s failed: %s", row.label, msg))
      end
    end
  end
end

-- figure 4: the train through the first curve at larger steps; wheelset 1.1.1's lateral
-- displacement against its flange contact, and the first step that diverges
print()
print("figure 4 - the train (multi-Hertzian, Polach) through the first curve at larger time steps:")
local row = ROWS[1]
-- the flange limit: the wheelset shift at which the contact of S1002 on 60E1 at 1:40 jumps onto the
-- flange (the rolling radius difference passes 10 mm), from ferro's own contact geometry
local flange
do
  local g = ferro.contact_geometry { wheel = ferro.profile.s1002(), rail = ferro.profile.uic60 { incline = 1 / 40 }, r0 = 0.46 }
  for i = 1, 200 do
    if g:delta_r(i * 1e-4) > 0.010 then flange = i * 1e-4; break end
  end
end
local T_CURVE = math.min(T_RUN, 20)     -- through the first curve (250-550 m) and into the second
local function curve_run(dt, options)
  local v = vehicle("tgv_duplex", row, track_plain)
  local sim = ferro.simulation { vehicle = v, track = track_plain, speed = V, dt = dt, start = START,
                                 contact = row.model, creep = "polach", contact_options = options }
  local file = string.format("%s/figure4_dt%g%s.csv", OUT, dt, options and "_nosub" or "")
  sim:record { file = file, rate = 50, channels = { "1.1.1.y" } }
  local ok, err = pcall(sim.run, sim, { time = T_CURVE, progress = false })
  sim:close()
  local y = {}
  for line in io.lines(file) do
    local tt, yy = line:match("^([^,]+),[^,]+,([^,]+)$")
    if tonumber(tt) then y[#y + 1] = { tonumber(tt), tonumber(yy) } end
  end
  return ok, err, y
end
local function ymax(y) local m = 0; for _, p in ipairs(y) do m = math.max(m, math.abs(p[2])) end; return m end
local _, _, ref = curve_run(DT)
print(string.format("  reference dt = %g s: max |y| of wheelset 1.1.1 = %.2f mm over %g s (flange contact from %.1f mm)",
                    DT, ymax(ref) * 1e3, T_CURVE, flange * 1e3))
for _, mode in ipairs { { "contact sub-steps on (ferro's default)", nil }, { "no contact sub-steps (max_substeps = 1)", { max_substeps = 1 } } } do
  print("  " .. mode[1] .. ":")
  for _, dt in ipairs { 1e-3, 2e-3, 4e-3, 5e-3, 1e-2 } do   -- whole divisors of the 50 Hz output
    local ok, err, y = curve_run(dt, mode[2])
    local dev = 0     -- largest distance from the reference trajectory at the same sample times
    for i, p in ipairs(y) do if ref[i] and math.abs(ref[i][1] - p[1]) < 1e-9 then dev = math.max(dev, math.abs(p[2] - ref[i][2])) end end
    if ok then
      print(string.format("    dt = %-6g holds: max |y| %.2f mm, at most %.2f mm from the reference", dt, ymax(y) * 1e3, dev * 1e3))
    else
      local t = tonumber(tostring(err):match("at t = ([%d.e+-]+) s"))
      print(string.format("    dt = %-6g diverges at step %s: %s", dt, t and string.format("%d", math.floor(t / dt + 0.5)) or "?",
                          (tostring(err):gsub("\n.*", ""))))
      print(string.format("              before it: max |y| %.2f mm, at most %.2f mm from the reference", ymax(y) * 1e3, dev * 1e3))
      local body, sv = tostring(err):match("body (%S+) DOF"), tonumber(tostring(err):match("s = ([%d.e+-]+) m"))
      local b = body and vehicle("tgv_duplex", row, track_plain):body(body)
      if b and sv then
        print(string.format("              diagnosis: body %s stood at s = %.1f m, in %s", body, sv + b:pos()[1],
                            section_at(sv + b:pos()[1])))
      end
      break
    end
  end
end
