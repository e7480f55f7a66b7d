-- Simulations: a vehicle on a track at a speed, advanced by the C time loop. Lua sets initial
-- values, opens the recorder and starts runs; it is never called inside the loop.
local core = require "ferro.core"
local util = require "ferro.util"
local contact = require "ferro.contact"

local fail = util.fail
local Sim = {}
Sim.__index = Sim
Sim.__name = "ferro.Simulation"

local DOFS = { "x", "y", "z", "phi", "chi", "psi" }
local SIM_FIELDS = util.set { "vehicle", "track", "speed", "dt", "contact", "creep", "mu", "contact_options",
                              "start", "track_refresh", "hold_speed", "fade_in", "derailment" }

-- irregularities rise from 0 over the first this many metres of a simulation (smoothstep5 of the
-- distance run): the vehicle, equilibrated on smooth rails, starts at its static loads
local FADE_IN = 50
-- plausible bounds: no railway vehicle runs at 300 m/s (1080 km/h), and 1e8 m of track keeps
-- the abscissa resolved to better than 0.1 um in double precision
local MAX_SPEED, MAX_START = 300, 1e8

-- speed = 30, or a profile { time = { ... }, v = { ... } } / { distance = { ... }, v = { ... } }
local function read_speed(t)
  local sp = t.speed
  if sp == nil or type(sp) == "number" then
    return util.number(t, "speed", "ferro.simulation", { default = 0, max = MAX_SPEED, hint = "m/s" }), nil
  end
  local where = "ferro.simulation: speed profile"
  if type(sp) ~= "table" then fail("%s: expected a number or { time = {...}, v = {...} }", where) end
  util.check_fields(sp, util.set { "time", "distance", "v" }, where)
  if (sp.time == nil) == (sp.distance == nil) then fail("%s: give either 'time' or 'distance' with 'v'", where) end
  local x = sp.time or sp.distance
  if type(x) ~= "table" or type(sp.v) ~= "table" or #x < 2 or #x ~= #sp.v then
    fail("%s: 'v' and '%s' must be lists of the same length (at least 2)", where, sp.time and "time" or "distance")
  end
  local xs = util.vector(sp, sp.time and "time" or "distance", #x, where)
  local vs = util.vector(sp, "v", #x, where)
  for i = 2, #xs do
    if not (xs[i] > xs[i - 1]) then fail("%s: %s must increase (row %d)", where, sp.time and "time" or "distance", i) end
  end
  if sp.distance then
    for i = 1, #vs do if vs[i] < 0 then fail("%s: a speed profile against distance cannot reverse (row %d): give it against time", where, i) end end
  end
  return vs[1], { profile_x = xs, profile_v = vs, profile_by_distance = sp.distance ~= nil }
end

-- derailment = true (the defaults) or { lift = 0.005 (m), nadal = 1.2 (Y/Q) or { angle = 70 (deg), mu = 0.36 },
-- distance = 2 (m), climb = lateral shift of a wheel over its rail towards the flange (m) }: the run stops
-- at the first criterion met (false or 0 turns one off)
local DERAIL_FIELDS = util.set { "lift", "nadal", "distance", "climb" }
local function read_derailment(t, opts)
  local dr = t.derailment
  if dr == nil or dr == false then return end
  if t.contact == nil then fail("ferro.simulation: 'derailment' needs a wheel-rail contact (contact = ...)") end
  if dr == true then dr = {} end
  local where = "ferro.simulation: derailment"
  if type(dr) ~= "table" then fail("%s: expected true or a table { lift, nadal, distance, climb }", where) end
  util.check_fields(dr, DERAIL_FIELDS, where)
  local function num(key, default)
    if dr[key] == false then return 0 end
    return util.number(dr, key, where, { default = default, nonneg = true })
  end
  local nadal = dr.nadal
  if type(nadal) == "table" then
    util.check_fields(nadal, util.set { "angle", "mu" }, where .. ": nadal")
    local a = util.number(nadal, "angle", where .. ": nadal", { default = 70, positive = true, hint = "flange angle in degrees" })
    local mu = util.number(nadal, "mu", where .. ": nadal", { default = 0.36, nonneg = true })
    if a >= 90 then fail("%s: nadal: field 'angle' must be below 90 degrees, got %s", where, tostring(a)) end
    nadal = core.nadal_limit(math.rad(a), mu)
    if not (nadal > 0) then fail("%s: nadal: the limit (tan d - mu) / (1 + mu tan d) is %g: no flange angle above atan(mu)", where, nadal) end
  else
    nadal = num("nadal", core.nadal_limit(math.rad(70), 0.36))
  end
  opts.derail_lift, opts.derail_nadal = num("lift", 0.005), nadal
  opts.derail_nadal_length = util.number(dr, "distance", where, { default = 2, positive = true, hint = "m" })
  opts.derail_climb = num("climb", 0)
  if opts.derail_lift == 0 and opts.derail_nadal == 0 and opts.derail_climb == 0 then
    fail("%s: every criterion is off", where)
  end
end

local simulation = {}

function simulation.new(t)
  util.check_fields(t, SIM_FIELDS, "ferro.simulation")
  local v = t.vehicle
  if type(v) ~= "table" or not v.model then fail("ferro.simulation: field 'vehicle' must be a ferro.vehicle") end
  if t.track ~= nil and not contact.is_track(t.track) then
    fail("ferro.simulation: field 'track' must be a ferro.track{...}")
  end
  local speed, profile = read_speed(t)
  local dt = util.number(t, "dt", "ferro.simulation", { default = 2.5e-4, positive = true, max = 0.1, hint = "s" })
  local setup
  if t.contact ~= nil then
    setup = contact.for_vehicle(v, t.track or contact.track {}, t.contact, t.creep, t.mu, t.contact_options,
                                "ferro.simulation")
  elseif t.creep ~= nil or t.mu ~= nil then
    fail("ferro.simulation: 'creep' and 'mu' need a wheel-rail contact (contact = \"multi-hertz\" or \"cone\")")
  end
  local model = v:model()
  local opts = { dt = dt, speed = speed, start = util.number(t, "start", "ferro.simulation", { default = 0, max = MAX_START, hint = "m" }),
                 track_refresh = util.number(t, "track_refresh", "ferro.simulation", { default = 0.2, positive = true }),
                 gauge = t.track and t.track.gauge or 1.435,
                 -- traction: carbodies held at the running speed (curving resistance, creep forces
                 -- would slow a free vehicle); false: a free vehicle; a number: its frequency [Hz]
                 hold_speed = t.hold_speed == false and 0 or util.number(t.hold_speed == true and {} or t, "hold_speed", "ferro.simulation",
                                                                         { default = 0.5, positive = true }) }
  opts.fade_in = util.number(t, "fade_in", "ferro.simulation", { default = FADE_IN, nonneg = true })
  if t.track and t.track:length() ~= math.huge then     -- runs stop at the ends of the track
    local info = t.track:info()
    opts.track_s0, opts.track_s1 = info.s0, info.s1
  end
  if profile then for k, val in pairs(profile) do opts[k] = val end end
  read_derailment(t, opts)
  local ok, h = pcall(core.simulation, model, opts, setup, t.track and t.track._h)
  if not ok then fail("%s", h) end
  local sim = setmetatable({ _h = h, vehicle = v, speed = profile and "profile" or speed, dt = dt, time = 0,
                             start = opts.start, distance = opts.start, distance_run = 0, fade_in = opts.fade_in,
                             contact = t.contact, track = t.track }, Sim)
  sim._options = { speed = t.speed, creep = t.creep, mu = t.mu, hold_speed = t.hold_speed }   -- for the metadata
  sim.channel_names = sim:_channel_list()   -- plain strings: the prompt completes them by lookup
  sim:_zero_stats()
  return sim
end

-- statistics before any run (sim.stats covers every run since the simulation was made or reset)
function Sim:_zero_stats()
  local function zero() return { steps = 0, wall = 0, simulated = 0, realtime_ratio = 0, steps_per_second = 0,
                                 min_substep = 0, rows = 0 } end
  self.stats = zero()
  self.stats.last = zero()
end

function Sim:__tostring()
  if self.closed then return string.format("simulation of %q (closed)", self.vehicle.name) end
  local _, _, _, _, V = self._h:clock()
  return string.format("simulation of %q: t = %.6g s, s = %.6g m, V = %.6g m/s%s, dt = %g s", self.vehicle.name,
                       self.time, self.distance, V, self.speed == "profile" and " (profile)" or "", self.dt)
end

-- sim:set{ ["1.1.1.y"] = 0.002, ["1.1.1.dpsi"] = 0 }
function Sim:set(t)
  if type(t) ~= "table" then fail("set: expected a table of channel = value") end
  for name, value in pairs(t) do
    if type(name) ~= "string" then fail("set: channel names are strings") end
    if not util.finite(value) then fail("set: value of '%s' must be a finite number", name) end
    local ok, err = pcall(self._h.set, self._h, name, value)
    if not ok then fail("set: %s", err) end
  end
  return self
end

function Sim:get(name)
  local ok, v = pcall(self._h.get, self._h, name)
  if not ok then fail("get: %s", v) end
  return v
end

-- every body's six DOFs (positions), or with prefix "d" the velocities
local function body_channels(v, body, prefix)
  local out = {}
  for _, d in ipairs(DOFS) do out[#out + 1] = body.name .. "." .. prefix .. d end
  return out
end

local function default_channels(v)
  local ch = { "time", "s" }
  for _, b in ipairs(v.bodies) do
    if b.level > 0 then
      for _, n in ipairs(body_channels(v, b, "")) do ch[#ch + 1] = n end
    end
  end
  for _, b in ipairs(v.bodies) do
    if b.level > 0 then
      for _, n in ipairs(body_channels(v, b, "d")) do ch[#ch + 1] = n end
    end
  end
  return ch
end

-- channel list: names, a body name (its six DOFs), or a connection name (its six forces)
local function expand_channels(v, list)
  local ch = { "time", "s" }
  for _, name in ipairs(list) do
    if type(name) ~= "string" then fail("record: channels are names (strings)") end
    local b = v.by_name[name]
    local c = v.conn_by_name[name]
    if b and b.level > 0 then
      for _, n in ipairs(body_channels(v, b, "")) do ch[#ch + 1] = n end
    elseif c then
      for _, q in ipairs { "Fx", "Fy", "Fz", "Mx", "My", "Mz" } do ch[#ch + 1] = name .. "." .. q end
    elseif name ~= "time" and name ~= "s" then
      ch[#ch + 1] = name
    end
  end
  return ch
end

local RECORD_FIELDS = util.set { "file", "every", "rate", "channels", "contact" }

-- sim:record{ file = "run.csv", every = 0.022 (m) | rate = 200 (Hz), channels = { ... } }
function Sim:record(t)
  util.check_fields(t, RECORD_FIELDS, "record")
  if type(t.file) ~= "string" then fail("record: field 'file' must be a file name") end
  if (t.every == nil) == (t.rate == nil) then fail("record: give either 'every' (metres) or 'rate' (Hz)") end
  local by_distance, interval, step = false, nil, self.dt
  if t.every ~= nil then
    by_distance, interval = true, util.number(t, "every", "record", { positive = true })
    if self.speed == 0 then fail("record: 'every' samples along the track, but the simulation runs at rest; use 'rate'") end
    step = self.speed ~= "profile" and math.abs(self.speed) * self.dt or nil   -- metres a step
  else
    interval = 1 / util.number(t, "rate", "record", { positive = true })
  end
  if t.channels ~= nil and type(t.channels) ~= "table" then fail("record: field 'channels' must be a list of names") end
  local channels = t.channels and expand_channels(self.vehicle, t.channels) or default_channels(self.vehicle)
  if t.contact ~= nil then
    if not self.contact then fail("record: field 'contact' needs a wheel-rail contact in the simulation") end
    if type(t.contact) ~= "table" then fail("record: field 'contact' must be a list of wheelset names") end
    for _, name in ipairs(t.contact) do
      local b = self.vehicle.by_name[name]
      if not b or b.level ~= 3 then fail("record: contact: %s is not a wheelset", tostring(name)) end
      for _, side in ipairs { "L", "R" } do
        for _, q in ipairs(contact.wheel_outputs) do channels[#channels + 1] = name .. "." .. side .. "." .. q end
      end
    end
  end
  local ok, used, nsteps = pcall(self._h.record, self._h, t.file, channels, by_distance, interval, step)
  if not ok then fail("%s", used) end
  -- rows fall on the step grid: the interval is the nearest whole number of steps
  local rec = { file = t.file, channels = channels, interval = used, steps = nsteps > 0 and nsteps or nil }
  local key, unit, value = "rate", "Hz", 1 / used
  if by_distance then key, unit, value = "every", "m", used end
  rec[key], rec.requested = value, t[key]
  if math.abs(used - interval) > 1e-9 * interval then
    rec.warning = string.format("record: %s = %.6g %s is not a whole number of steps (dt = %g s%s): using %s = %.6g %s "
                                .. "(%d steps), so that every row falls on a step", key, t[key], unit, self.dt,
                                by_distance and string.format(", %.6g m a step", step) or "", key, value, unit, nsteps)
    io.stderr:write(rec.warning, "\n")
  end
  rec.meta_file = require("ferro.meta").write(self, rec)   -- <file>.meta.json: what made the recording
  self.recording = rec
  self._recorded_file, self._readback = t.file, nil   -- read back by sim:series
  return self
end

local RUN_FIELDS = util.set { "time", "distance", "progress", "realtime", "rate", "stream", "commands", "quiet", "ramp_to", "envelope" }
local STREAM_FIELDS = util.set { "host", "port", "channels", "file" }

-- the paced options of sim:run (realtime = factor, rate, stream = {...}, commands = "stdin" | "udp:PORT")
local function paced_options(self, t)
  local o = { factor = util.number(t, "realtime", "run", { positive = true }),
              rate = util.number(t, "rate", "run", { default = 200, positive = true }), quiet = t.quiet and true or false }
  if t.commands ~= nil then
    if type(t.commands) ~= "string" then fail("run: field 'commands' must be \"stdin\", \"udp:PORT\" or \"udp:HOST:PORT\"") end
    o.commands = t.commands
  end
  local st = t.stream
  if st ~= nil then
    if type(st) ~= "table" then fail("run: field 'stream' must be a table { port = N, channels = {...} }") end
    util.check_fields(st, STREAM_FIELDS, "run: stream")
    o.port = util.number(st, "port", "run: stream")
    if o.port ~= math.floor(o.port) or o.port < 1 or o.port > 65535 then fail("run: stream: field 'port' must be an integer 1 to 65535") end
    if st.host ~= nil and type(st.host) ~= "string" then fail("run: stream: field 'host' must be a numeric address such as \"127.0.0.1\"") end
    if st.file ~= nil and type(st.file) ~= "string" then fail("run: stream: field 'file' must be a file name") end
    if st.channels ~= nil and type(st.channels) ~= "table" then fail("run: stream: field 'channels' must be a list of names") end
    o.host, o.file = st.host, st.file
    local ch = st.channels and expand_channels(self.vehicle, st.channels) or default_channels(self.vehicle)
    o.channels = {}
    for i = 3, #ch do o.channels[#o.channels + 1] = ch[i] end   -- time and s are in the header
  elseif t.commands == nil and t.realtime == nil then
    return nil
  end
  return o
end

-- sim:run{ time = 40 } or { distance = 1000 } (from the current state); sim:run() resumes the
-- last interrupted run up to its end
function Sim:run(t)
  local time_end, dist_end
  local h = self._h
  local t0, _, _, run0 = h:clock()
  if t == nil then
    if not self._target then fail("run: give { time = } or { distance = }") end
    time_end, dist_end = self._target[1], self._target[2]
  else
    util.check_fields(t, RUN_FIELDS, "run")
    if t.time == nil and t.distance == nil then fail("run: give { time = } or { distance = }") end
    if t.time ~= nil then time_end = t0 + util.number(t, "time", "run", { positive = true }) end
    if t.distance ~= nil then
      if self.speed == 0 then fail("run: a distance needs a speed (the simulation runs at rest)") end
      dist_end = math.abs(run0) + util.number(t, "distance", "run", { positive = true })
    end
  end
  self._target = { time_end, dist_end }
  self.derailment = nil
  if t and t.ramp_to ~= nil then        -- the speed ramps linearly to ramp_to over the run's time
    if t.time == nil then fail("run: 'ramp_to' ramps the speed over the run's time: give { time = }") end
    if self.speed == "profile" and not self._ramp then fail("run: 'ramp_to' needs a simulation made with speed = a number, not a profile") end
    local v1 = util.number(t, "ramp_to", "run", { max = MAX_SPEED, hint = "m/s" })
    h:ramp(time_end, v1)
    self._ramp, self.speed = v1, "profile"
  end
  local progress = t and t.progress
  if progress == nil then progress = core.isatty(2) end
  local paced = t and t.realtime ~= nil and paced_options(self, t)
  if t and not paced and (t.rate or t.stream or t.commands) then fail("run: 'rate', 'stream' and 'commands' need 'realtime' (a factor: 1 is real time)") end
  local stats, status, msg, pace
  if paced then
    stats, status, msg, pace = h:run_paced(time_end, dist_end, paced)
    stats.last.realtime = pace
  else
    if t and t.envelope ~= nil and type(t.envelope) ~= "table" then fail("run: field 'envelope' must be { channels = {...}, window = s }") end
    if t and t.envelope and t.time == nil then fail("run: 'envelope' windows the run's time: give { time = }") end
    local env
    stats, status, msg, env = h:run(time_end, dist_end, progress, t and t.envelope)
    if env then env.channels, env.window, stats.last.envelope = t.envelope.channels, t.envelope.window or 1, env end
    self.envelope = env                 -- kept when the run stops early (a derailment)
  end
  self.time, self.distance, _, self.distance_run = h:clock()
  self.stats = stats                  -- every run so far; stats.last: this one
  if status == "interrupted" then
    error(string.format("interrupted at t = %.6g s, s = %.6g m; output flushed, state kept: sim:run() finishes the run",
                        self.time, self.distance), 2)
  elseif status == "diverged" then
    local where = self.recording and ("; output up to the divergence is in " .. self.recording.file) or ""
    error("simulation " .. msg .. where, 2)
  elseif status == "off_track" then
    local where = self.recording and ("; output up to there is in " .. self.recording.file) or ""
    error("simulation " .. msg .. where, 2)
  elseif status == "derailed" then
    self.derailment = h:derailment()
    local where = self.recording and ("; output up to there is in " .. self.recording.file) or ""
    error("simulation " .. msg .. where, 2)
  elseif status == "write_error" then
    error(string.format("%s; the run stopped at t = %.6g s", msg, self.time), 2)
  end
  self._target = nil
  if self._ramp then self:set_speed(self._ramp) end   -- the ramp done: constant speed from here
  return stats.last
end

-- sim:set_speed(V): a constant running speed from now on [m/s] (ends a ramp); not with a speed profile
function Sim:set_speed(V)
  if not util.finite(V) or math.abs(V) > MAX_SPEED then fail("set_speed: expected a speed in m/s (|V| <= %g), got %s", MAX_SPEED, tostring(V)) end
  local ok, err = pcall(self._h.set_speed, self._h, V)
  if not ok then fail("%s", err) end
  self.speed, self._ramp = V, nil
  return self
end

-- sim:snapshot(): a copy of the whole state (bodies, connection and contact states, rail masses, track
-- position, time, speed); the recorder is not part of it
function Sim:snapshot()
  return core.snapshot(self._h)
end

-- sim:restore(snap): the state of a snapshot of this model put back; the next run goes on from it exactly
-- as the run after the snapshot did. An error for another model's snapshot
function Sim:restore(snap)
  local ok, err = pcall(core.restore, self._h, snap)
  if not ok then fail("%s", err) end
  local _, _, _, _, V = self._h:clock()
  self.time, self.distance, _, self.distance_run = self._h:clock()
  if self.speed ~= "profile" then self.speed = V; pcall(self._h.set_speed, self._h, V) end
  self._target = nil
  return self
end

-- sim:settle{ time = 30 }: the vehicle settles where it stands on the track (held in place, all DOFs
-- critically damped, every force acting), e.g. at the start of a run in a curve; velocities end at 0
-- but the wheelsets' spin perturbation (part of the rolling state). An error when it does not
-- settle within the time (the state reached is kept)
function Sim:settle(t)
  t = t or {}
  util.check_fields(t, util.set { "time" }, "settle")
  local ok, r = pcall(self._h.settle, self._h, util.number(t, "time", "settle", { default = 30, positive = true }))
  if not ok then fail("%s", r) end
  return r
end

-- sim:close(): the recorder's file closed (an error naming it when its rows could not all be
-- written), the engine's memory freed; the simulation cannot be used afterwards
function Sim:close()
  self.recording, self.closed = nil, true
  local ok, err = pcall(self._h.close, self._h)
  if not ok then fail("%s", err) end
end

-- sim:close_record(): the recorder's file closed, the simulation kept
function Sim:close_record()
  self.recording = nil
  local ok, err = pcall(self._h.close_record, self._h)
  if not ok then fail("%s", err) end
end

function Sim:reset()
  self._h:reset()
  self.time, self.distance, _, self.distance_run = self._h:clock()
  self._target = nil
  self:_zero_stats()
end

-- every channel name of the simulation, in the order sim:channels lists them
local CHANNEL_FORMS = { "", "d", "dd" }
function Sim:_channel_list()
  local v, out = self.vehicle, { "time", "s" }
  local function add(name)
    if pcall(self._h.unit, self._h, name) then out[#out + 1] = name end
  end
  for _, b in ipairs(v.bodies) do
    if b.level > 0 then
      for _, form in ipairs(CHANNEL_FORMS) do
        for _, d in ipairs(DOFS) do add(b.name .. "." .. form .. d) end
      end
      for _, a in ipairs { "ax", "ay", "az", "torque" } do add(b.name .. "." .. a) end
      if b.level == 3 and self.contact then
        for _, side in ipairs { "L", "R" } do
          for _, q in ipairs(contact.wheel_outputs) do add(b.name .. "." .. side .. "." .. q) end
        end
      end
    end
  end
  for _, c in ipairs(v.conns) do
    for _, q in ipairs { "Fx", "Fy", "Fz", "Mx", "My", "Mz", "dx", "dy", "dz", "dphi", "dchi", "dpsi" } do
      add(c.name .. "." .. q)
    end
  end
  return out
end

local Channels = { __name = "ferro.Channels" }
function Channels.__tostring(list)
  local width = 0
  for _, c in ipairs(list) do width = math.max(width, #c.name) end
  local lines = {}
  for i, c in ipairs(list) do lines[i] = string.format("%-" .. width .. "s  [%s]", c.name, c.unit) end
  return table.concat(lines, "\n")
end

-- sim:channels([pattern]): every channel of the simulation with its unit, { name =, unit = } each
-- (printed one a line); a Lua pattern keeps the names it matches (sim:channels("^1%.1%.1%."))
function Sim:channels(pattern)
  if pattern ~= nil and type(pattern) ~= "string" then fail("channels: expected a Lua pattern (a string) or nothing") end
  local out = {}
  for _, name in ipairs(self.channel_names) do
    if not pattern or name:find(pattern) then out[#out + 1] = { name = name, unit = self._h:unit(name) } end
  end
  return setmetatable(out, Channels)
end

-- sim:modes{ step, dt_state, fmin }: the modes of the linearisation about the current state
-- (ferro.stability; printable)
function Sim:modes(opts)
  return require("ferro.stability").modes(self, opts)
end

-- sim:read() -> the table of what the simulation recorded, read back from its file (flushed first);
-- sim:series(channel) -> one channel of it. Nothing is kept in memory during the run: the file is
-- the record. The table read is reused until more rows are recorded.
function Sim:read()
  local file = self._recorded_file
  if not file then fail("series: the simulation records nothing; call sim:record{ file = ..., rate = ... } first") end
  if not self.closed and self.recording then
    local ok, err = pcall(self._h.flush_record, self._h)
    if not ok then fail("series: %s", err) end
  end
  local rows = self.closed and -1 or select(1, self.stats.rows)
  if self._readback and self._readback_rows == rows and self._readback_time == self.time then return self._readback end
  local ok, r = pcall(require("ferro.series").read, file)
  if not ok then fail("%s", r) end
  self._readback, self._readback_rows, self._readback_time = r, rows, self.time
  return r
end

function Sim:series(channel)
  if type(channel) ~= "string" then fail("series: expected a channel name such as \"1.1.1.y\"") end
  local r = self:read()
  local ok, s = pcall(r.series, r, channel)
  if not ok then fail("%s", s) end
  return s
end

simulation.Sim = Sim
return simulation
