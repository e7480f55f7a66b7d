-- help() and help(obj) at the prompt: what ferro offers and, for an object, its methods and fields
-- one line each. Descriptions live in help.doc by class name (the metatable's __name) and member;
-- members without one are still listed. It only looks things up: it never calls the object.
local help = {}

-- help.doc[class][member] = one line; class "ferro" is the library table itself
help.doc = {
  ferro = {
    vehicle = "ferro.vehicle{ name = } -> a vehicle to add bodies and connections to",
    simulation = "ferro.simulation{ vehicle =, track =, speed =, dt =, contact = } -> a simulation",
    model = "ferro.model(name, opts) -> a vehicle from models/<name>.lua (options checked)",
    load = "ferro.load(path) -> a vehicle from a saved model file (read as data, no code run)",
    track = "ferro.track{ gauge =, rail =, segments... } -> a track",
    straight = "ferro.straight{ length = } -> a straight track segment",
    transition = "ferro.transition{ length =, radius =, cant =, shape = } -> a transition curve",
    curve = "ferro.curve{ length =, radius =, cant = } -> a circular curve",
    vertical = "ferro.vertical{ ... } -> a vertical curve element",
    gauge = "ferro.gauge{ ... } -> a gauge change",
    irregularities = "ferro.irregularities.psd{ spectrum =, seed = } or a measured file: track irregularities",
    profile = "ferro.profile.s1002(), .uic60{ incline = }, .cone{}, .load(path, opts): wheel and rail profiles",
    contact_geometry = "ferro.contact_geometry{ wheel =, rail =, gauge = } -> contact tables, solve, conicity",
    plot = "ferro.plot{ csv =, y =, series =, patch =, limits =, file =, size = } -> a figure (gnuplot)",
    metadata = "ferro.metadata(csv) -> what made a recording (its .meta.json sidecar)",
    pretty = "ferro.pretty(value, opts) -> the text the prompt prints for a value",
    version = "the version of ferro",
    model_path = "the folder ferro.model looks in first (FERRO_MODELS, else ./models)",
    track_from_spec = "ferro.track_from_spec(data) -> a track from track:describe()",
    strict_env = "the environment model scripts run in (undefined globals are errors)",
    util = "helpers of the library (field checks, errors)",
    core = "the C engine's bindings (internal)",
    help = "help() or help(obj): this listing",
  },
  ["ferro.Simulation"] = {
    run = "sim:run{ time = | distance = , realtime =, progress = } -> statistics of the run",
    set = "sim:set{ [channel] = value }: initial positions, velocities, axle torques",
    get = "sim:get(channel) -> its current value",
    record = "sim:record{ file =, rate = (Hz) | every = (m), channels = {...} }: write a CSV",
    channels = "sim:channels([pattern]) -> every channel with its unit",
    settle = "sim:settle{ time = }: let the vehicle settle where it stands",
    reset = "sim:reset(): back to the start state",
    close = "sim:close(): close the recording and free the engine",
    close_record = "sim:close_record(): close the recording, keep the simulation",
    vehicle = "the vehicle simulated", track = "the track (nil: straight and level)",
    speed = "speed [m/s] (or \"profile\")", dt = "time step [s]", time = "simulated time [s]",
    distance = "position on the track [m]", distance_run = "distance run since the start [m]",
    start = "starting abscissa [m]", fade_in = "distance over which irregularities fade in [m]",
    contact = "wheel-rail contact model (nil: wheels on connections)", stats = "statistics of all runs",
    recording = "the open recording: file, channels, rate or every, meta_file",
    channel_names = "every channel name (the prompt completes them)",
  },
  ["ferro.Vehicle"] = {
    carbody = "v:carbody{ mass =, inertia = {Ix, Iy, Iz}, h = } -> carbody I",
    wheelset = "v:wheelset{ ... } -> a wheelset straight under the vehicle",
    connect = "v:connect(a, b, ferro.<type>{...}, { mirror = \"y\" }) -> a connection",
    equilibrate = "v:equilibrate{ contact =, track = }: static equilibrium, preloads stored",
    static = "v:static(body) -> its static displacement {x, y, z, phi, chi, psi}",
    preload = "v:preload(connection) -> its static force",
    body = "v:body(name) -> a body", connection = "v:connection(name) -> a connection",
    save = "v:save(path): a model file ferro.load reads back", data = "v:data() -> the model as plain data",
    spec = "v:spec() -> the flat specification compiled by the engine", model = "v:model() -> the compiled model",
    name = "the vehicle's name", bodies = "its bodies, in order", conns = "its connections, in order",
    by_name = "bodies by name", conn_by_name = "connections by name", track = "body 0: the track",
    made_by = "the model and options that made it (ferro.model)",
  },
  ["ferro.Body"] = {
    bogie = "car:bogie{ x =, mass =, inertia =, h = } -> bogie I.J",
    wheelset = "bog:wheelset{ x =, mass =, inertia =, r0 =, wheel = } -> wheelset I.J.K",
    duplicate = "bog:duplicate{ x = } -> a copy with its wheelsets and connections",
    pos = "body:pos() -> its position in the vehicle", name = "its name (1, 1.1, 1.1.1)",
    level = "0 track, 1 carbody, 2 bogie, 3 wheelset",
  },
  ["ferro.Track"] = {
    at = "track:at(s) -> curvature, cant and their derivatives at s", length = "track:length() -> [m]",
    info = "track:info() -> the engine's summary", xy = "track:xy(s) -> plan position",
    z = "track:z(s) -> height", irregularity = "track:irregularity(s) -> the irregularities at s",
    export_irregularities = "track:export_irregularities(path, opts): a CSV of them",
    geometric = "track:geometric(s, r_ax, r_bx) -> the track's geometry between two points",
    describe = "track:describe() -> plain data that rebuilds it", gauge = "track gauge [m]",
  },
  ["ferro.ContactGeometry"] = {
    solve = "geo:solve{ y =, yaw =, load =, speed = } -> the contact of each wheel (ferro.plot{ patch = })",
    conicity = "geo:conicity(amplitude) -> EN 15302 equivalent conicity",
    export = "geo:export(path): the contact tables as CSV (ferro.plot{ csv = })",
    delta_r = "geo:delta_r(y) -> rolling radius difference [m]", rigid = "geo:rigid(y) -> the rigid contact at y",
    table = "geo:table() -> the contact tables",
  },
  ["ferro.plot"] = {
    plot = "ferro.plot{...} (the same as calling ferro.plot): draw a figure",
    nadal = "ferro.plot.nadal(angle, mu) -> Nadal's Y/Q limit (angle in rad) for a limit line",
    gnuplot = "ferro.plot.gnuplot() -> the gnuplot program, or nil and why",
    flange_limits = "ferro.plot.flange_limits(geo) -> limit lines at full flange contact, and the flange angles",
  },
  ["ferro.Profile"] = {
    eval = "p:eval(y) -> z, dz/dy, d2z/dy2", info = "p:info() -> name, points, range",
    points = "p:points(n) -> n points of the profile", describe = "p:describe() -> data that rebuilds it",
  },
}

-- the objects that landed with the series, assessment, stability, nonlinear critical speed and campaigns
local D = help.doc
for k, line in pairs {
  read = "ferro.read(path) -> a ferro.Table of a CSV's columns (r:series(name) one of them)",
  series = "ferro.series(values, { time =, s =, name =, unit = }) -> a series from Lua lists",
  assess = "ferro.assess.en14363(sim or table or csv, opts), .en12299, .sperling, .wear -> assessment tables",
  root_locus = "ferro.root_locus{ vehicle =, track =, contact =, speeds = } -> modes over speeds (ferro.plot{ rl })",
  critical_speed = "ferro.critical_speed{ vehicle =, track =, contact =, range = } -> the linear critical speed",
  nonlinear_critical_speed = "ferro.nonlinear_critical_speed{ simulation =, kick =, channels =, ladder | ramp } -> a bifurcation diagram",
  bifurcation = "ferro.bifurcation.ramp(sim, t), .ladder(sim, t) -> bifurcation diagrams (ferro.plot{ d })",
  campaign = "ferro.campaign{ name =, vary =, run = } -> many cases run locally, with GNU parallel or Slurm",
  contact_table = "ferro.contact_table(...) -> a tabulated contact (doc/contact_mechanics.md)",
  model_dirs = "the folders ferro.model searches, in order",
} do D.ferro[k] = D.ferro[k] or line end
D.ferro.plot = "ferro.plot{ csv =, y =, series =, patch =, limits =, file =, size = } or ferro.plot{ obj, ... } -> a figure (gnuplot)"
D["ferro.Simulation"].series = "sim:series(channel) -> what the simulation recorded of it, a ferro.Series"
D["ferro.Simulation"].read = "sim:read() -> the whole recording as a ferro.Table"
D["ferro.Simulation"].modes = "sim:modes{ step =, fmin =, shapes = } -> the modes about the present state"
D["ferro.Simulation"].snapshot = "sim:snapshot() -> a copy of the whole state (sim:restore(snap) puts it back)"
D["ferro.Simulation"].restore = "sim:restore(snap): the state of a snapshot put back"
D["ferro.Simulation"].set_speed = "sim:set_speed(V): a new running speed [m/s]"
D["ferro.Series"] = {
  values = "s:values() -> a Lua list of the values", times = "s:times() -> the times [s] (nil: none recorded)",
  distances = "s:distances() -> the distances [m] (nil: none recorded)", raw = "s:raw() -> pointer and count, for C",
  write = "s:write(path): a CSV of time, s and the values", stats = "s:stats() -> { n, min, max, mean, rms, std }",
  min = "s:min()", max = "s:max()", mean = "s:mean()", rms = "s:rms()", std = "s:std() (about the mean)",
  percentile = "s:percentile(p, ...) -> percentiles, p in [0, 100]", summary = "s:summary() -> stats and percentiles",
  slice_time = "s:slice_time(t0, t1) -> the rows t0 <= t <= t1", slice_distance = "s:slice_distance(s0, s1) -> rows by distance",
  abs = "s:abs() -> |s|", filter = "s:filter{ kind =, f =, order =, zero_phase = } -> Butterworth filtered",
  lowpass = "s:lowpass(f, opts)", highpass = "s:highpass(f, opts)", bandpass = "s:bandpass({ f1, f2 }, opts)",
  weight = "s:weight(\"Wb\" | \"Wd\" | ...) -> through a comfort weighting",
  resample = "s:resample(ds) -> every ds metres", sliding = "s:sliding{ window =, step =, rms =, over = } -> window means",
  sliding_mean = "s:sliding_mean(L, step)", sliding_rms = "s:sliding_rms(L, step)",
  psd = "s:psd{ nseg =, overlap =, window = } -> Welch's PSD { f, psd }",
}
D["ferro.Table"] = {
  names = "r:names() -> the column names and their units", rows = "r:rows() -> the number of rows",
  path = "r:path() -> the file read", series = "r:series(name) -> one column as a ferro.Series",
  write = "r:write(path, { names }) -> chosen columns as CSV",
}
D["ferro.AssessResult"] = {
  get = "res:get(quantity, where) -> the value (nil: absent)", add = "res:add(quantity, where, value, limit, unit, note)",
  title = "the table's title", rows = "rows { quantity, where, value, limit, ratio, ok, unit }", notes = "notes printed below",
}
D["ferro.Modes"] = {
  oscillatory = "m:oscillatory(fmin) -> the modes of frequency >= fmin", least = "index of the least-damped mode",
  nstate = "number of states", residual = "largest acceleration at the operating point", speed = "speed [m/s]",
  fmin = "lowest frequency of the least-damped search [Hz]",
}
D["ferro.RootLocus"] = {
  vehicle = "the vehicle's name", fmin = "lowest frequency of the least-damped search [Hz]",
}
D["ferro.CriticalSpeed"] = {
  speed = "the linear critical speed [m/s]", freq = "the mode's frequency there [Hz]", mode = "the mode there",
  range = "the speeds searched", damping = "least damping ratio at the last grid point",
}
D["ferro.Bifurcation"] = {
  csv = "d:csv(path): speed, amplitude, rms and mean of each channel", speed = "speeds [m/s]",
  amp = "amp[channel][row]: half peak-to-peak amplitudes", rms = "rms[channel][row]", mean = "mean[channel][row]",
  channels = "the channels", collapse = "the speed where the limit cycle collapses [m/s]",
  threshold = "the collapse amplitude", kind = "\"ramp\" or \"ladder\"",
}
D["ferro.Campaign"] = {
  run = "c:run{ on = \"local\" | \"slurm\" | \"parallel\", jobs = } -> run the pending cases and merge", run_one = "c:run_one(i): case i here",
  status = "c:status(i) -> \"done\" and the result, \"failed\" and the error, or nil (pending)", prepare = "c:prepare(opts): the folder and its job list",
  merge = "c:merge(): the results into DIR/NAME.csv (and failed.csv)", run_local = "c:run_local(pending, opts): here, in parallel",
  run_parallel = "c:run_parallel(opts): with GNU parallel", run_slurm = "c:run_slurm(pending, opts): as a Slurm array",
  write_parallel = "c:write_parallel(opts): the GNU parallel job file", write_slurm = "c:write_slurm(pending, opts): the Slurm script",
  count_files = "c:count_files() -> results and errors written", result_file = "c:result_file(i) -> its path",
  error_file = "c:error_file(i) -> its path", log_file = "c:log_file(i) -> its path", model_file = "c:model_file() -> its path",
  cases = "the cases", columns = "the varied names", name = "the campaign's name", dir = "its folder",
}
D["ferro.assess"] = {
  en14363 = "assess.en14363(src, opts) -> EN 14363 on-track quantities (Y/Q, sum Y, Qmax, dQ/Q0, stability)",
  en12299 = "assess.en12299(src, opts) -> EN 12299 ride comfort (N_MV)", sperling = "assess.sperling(s, direction, opts) -> Wz",
  wear = "assess.wear(src, opts) -> T gamma and RCF damage per wheel",
}
D["ferro.bifurcation"] = {
  ramp = "bifurcation.ramp(sim, { to =, time =, channels = }) -> a diagram from a speed ramp",
  ladder = "bifurcation.ladder(sim, { speeds =, time =, channels = }) -> a diagram from constant-speed rungs",
  critical_speed = "bifurcation.critical_speed{ ... } (ferro.nonlinear_critical_speed)",
}
D["ferro.Snapshot"] = { info = "snap:info() -> time [s], distance run [m], speed [m/s], steps" }

local function short(v)
  local tv = type(v)
  if tv == "string" then return #v > 40 and string.format("%q...", v:sub(1, 37)) or string.format("%q", v) end
  if tv == "number" or tv == "boolean" then return tostring(v) end
  if tv == "table" then
    local mt = getmetatable(v)
    if type(mt) == "table" and type(rawget(mt, "__name")) == "string" then return rawget(mt, "__name") end
    local n = 0
    for _ in next, v do n = n + 1 end
    return n == #v and string.format("list of %d", n) or string.format("table of %d entries", n)
  end
  return tv
end

-- the members of t and of its __index tables (by raw lookups), name -> value
local function members(t, out)
  for depth = 1, 8 do
    if type(t) == "table" then
      for k, v in next, t do
        if type(k) == "string" and out[k] == nil and not k:find("^_") then out[k] = v end
      end
    end
    local mt = getmetatable(t)
    local index = type(mt) == "table" and rawget(mt, "__index")
    if type(index) == "function" and type(rawget(mt, "methods")) == "table" then index = rawget(mt, "methods") end
    if type(index) ~= "table" or index == t then break end
    t = index
    if depth == 8 then break end
  end
  return out
end

local function class_of(obj)
  local mt = getmetatable(obj)
  if type(mt) == "table" and type(rawget(mt, "__name")) == "string" then return rawget(mt, "__name") end
  return nil
end

-- the text of help(obj): the class, then methods and fields one a line, sorted
function help.text(obj, ferro)
  local ferrolib = ferro or package.loaded.ferro
  local class = obj == ferrolib and "ferro" or class_of(obj)
  for name, val in pairs(class == nil and ferrolib or {}) do   -- a module table of the library: ferro.assess
    if val == obj and help.doc["ferro." .. name] then class = "ferro." .. name end
  end
  local docs = setmetatable({}, { __index = class and help.doc[class] or {} })
  if type(obj) == "function" then
    for name, f in pairs(ferrolib or {}) do
      if f == obj then return string.format("ferro.%s: %s", name, help.doc.ferro[name] or "(no description)") end
    end
    return "a function (no description)"
  end
  if type(obj) ~= "table" and type(obj) ~= "userdata" then
    return string.format("a %s: %s", type(obj), short(obj))
  end
  local all = members(obj, {})
  local mt = getmetatable(obj)
  if type(mt) == "table" and rawget(mt, "__index") == mt then members(mt, all) end
  local methods, fields = {}, {}
  for k, v in pairs(all) do
    if type(v) == "function" then methods[#methods + 1] = k else fields[#fields + 1] = k end
  end
  if class ~= "ferro" then   -- documented fields not set on this object are shown as nil
    for k in pairs(help.doc[class] or {}) do if all[k] == nil then fields[#fields + 1] = k end end
  end
  table.sort(methods)
  table.sort(fields)
  local width = 0
  for _, k in ipairs(methods) do width = math.max(width, #k) end
  for _, k in ipairs(fields) do width = math.max(width, #k) end
  local shown = type(mt) == "table" and rawget(mt, "__tostring") and tostring(obj)
  local out = { class == "ferro" and "ferro: the library (help(obj) describes any object)"
                or string.format("%s%s", class or type(obj), shown and not shown:find("\n") and (": " .. shown) or "") }
  if class == "ferro" then   -- connection types: one constructor each
    local ok, conn = pcall(require, "ferro.connections")
    for k in pairs(ok and conn.registry or {}) do
      docs[k] = docs[k] or string.format("ferro.%s{...} -> a connection to give v:connect (doc/connections.md)", k)
    end
  end
  local sep = class == "ferro" and "." or ":"
  if #methods > 0 then out[#out + 1] = class == "ferro" and "functions:" or "methods:" end
  for _, k in ipairs(methods) do
    out[#out + 1] = string.format("  %s%-" .. width .. "s  %s", sep, k, docs[k] or "(no description)")
  end
  if #fields > 0 then out[#out + 1] = "fields:" end
  for _, k in ipairs(fields) do
    local d = docs[k]
    out[#out + 1] = string.format("  .%-" .. width .. "s  %s%s", k, short(all[k]), d and ("  -- " .. d) or "")
  end
  return table.concat(out, "\n")
end

local INTRO = [[
ferro: railway vehicle dynamics at a Lua prompt.
  v = ferro.model("manchester1")                    a vehicle from models/ (help(v) lists its methods)
  sim = ferro.simulation{ vehicle = v, speed = 30 }  a simulation (help(sim); sim:channels())
  sim:record{ file = "run.csv", rate = 100, channels = { "1.1.1.y" } }
  sim:run{ time = 10 }
  ferro.plot{ csv = "run.csv", y = "1.1.1.y", file = "run.png" }
  print(ferro.assess.en14363(sim)), sim:series("1.1.1.y"), sim:modes()   with contact = "multi-hertz"
help(obj) lists the methods and fields of any object, help(ferro) every function of the library.
A first day step by step, from a model to an EN 14363 table, a plot and the critical speed: doc/tutorial.md.
Tab completes names, channel names inside sim:get("...") and file names inside strings.]]

-- help() prints the introduction; help(obj) the object's methods and fields
function help.help(...)
  local text = select("#", ...) == 0 and INTRO or help.text(...)
  io.stdout:write(text, "\n")
  io.stdout:flush()
end

return setmetatable(help, { __call = function(_, ...) help.help(...) end })
