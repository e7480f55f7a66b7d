-- Nonlinear critical speed: bifurcation diagrams (the limit-cycle amplitude of chosen channels against
-- the running speed) from a speed ramp-down in one run, or from a ladder of constant-speed runs each
-- started from the state the previous one ended in (a snapshot); the speed where the cycle collapses.
-- Lua only orders the runs: the amplitudes are measured in the time loop (envelope.c).
local core = require "ferro.core"
local util = require "ferro.util"

local fail = util.fail
local B = {}

local Diagram = {}
Diagram.__index = Diagram
Diagram.__name = "ferro.Bifurcation"

local function check_channels(t, where)
  if type(t.channels) ~= "table" or #t.channels == 0 then fail("%s: field 'channels' must be a list of channel names", where) end
  for i, c in ipairs(t.channels) do
    if type(c) ~= "string" then fail("%s: channel %d is not a name", where, i) end
  end
  return t.channels
end

-- the collapse threshold: given, or a fraction (default 0.1) of the first row's amplitude
local function finish(d, t, where)
  local a = d.amp[1]
  if #a == 0 then return d end
  d.threshold = t.threshold ~= nil and util.number(t, "threshold", where, { positive = true })
                or util.number(t, "fraction", where, { default = 0.1, positive = true }) * a[1]
  d.collapse = core.envelope_collapse(d.speed, a, d.threshold)
  return setmetatable(d, Diagram)
end

local RAMP_FIELDS = util.set { "to", "time", "channels", "window", "threshold", "fraction" }

-- bifurcation.ramp(sim, { to = V1, time = T, channels = {...}, window = 1 }): the speed ramps linearly from
-- the simulation's present speed to V1 over T seconds (start it on the limit cycle); one row per window of
-- the half peak-to-peak amplitude of each channel against the window's mean speed. A derailment or a
-- divergence ends the diagram where it happened (d.stopped says why)
function B.ramp(sim, t)
  local where = "bifurcation.ramp"
  util.check_fields(t, RAMP_FIELDS, where)
  local channels = check_channels(t, where)
  local T = util.number(t, "time", where, { positive = true, hint = "s" })
  local window = util.number(t, "window", where, { default = 1, positive = true, hint = "s" })
  local ok, err = pcall(sim.run, sim, { time = T, ramp_to = util.number(t, "to", where, { hint = "m/s" }), progress = false,
                                        envelope = { channels = channels, window = window } })
  local env = sim.envelope
  if not env then fail("%s: %s", where, tostring(err)) end
  local d = { kind = "ramp", channels = channels, speed = env.speed, time = env.time, amp = env.amp, rms = env.rms,
              mean = env.mean, stopped = not ok and tostring(err) or nil, derailment = sim.derailment }
  if not ok and sim._ramp then sim:set_speed(sim:get("speed")) end
  return finish(d, t, where)
end

local LADDER_FIELDS = util.set { "speeds", "time", "channels", "window", "threshold", "fraction" }

-- bifurcation.ladder(sim, { speeds = { 80, 78, ... }, time = 10, window = 2, channels = {...} }): one run of
-- `time` seconds at each speed, started from the state the previous run ended in (restored from its
-- snapshot: the state after the simulation's last run for the first); the amplitude of each rung is that
-- of its last window. Rows also carry the ratio of the last window's amplitude to the first's (decay < 1)
function B.ladder(sim, t)
  local where = "bifurcation.ladder"
  util.check_fields(t, LADDER_FIELDS, where)
  local channels = check_channels(t, where)
  if type(t.speeds) ~= "table" or #t.speeds < 2 then fail("%s: field 'speeds' must be a list of at least two speeds", where) end
  local T = util.number(t, "time", where, { positive = true, hint = "s" })
  local window = util.number(t, "window", where, { default = T / 4, positive = true, hint = "s" })
  if window > T then fail("%s: field 'window' (%g s) is longer than a rung (%g s)", where, window, T) end
  local d = { kind = "ladder", channels = channels, speed = {}, amp = {}, rms = {}, mean = {}, growth = {}, snapshots = {} }
  for j = 1, #channels do d.amp[j], d.rms[j], d.mean[j] = {}, {}, {} end
  local snap = sim:snapshot()
  for i, V in ipairs(t.speeds) do
    if not util.finite(V) then fail("%s: speed %d is not a number", where, i) end
    sim:restore(snap)
    sim:set_speed(V)
    local ok, st = pcall(sim.run, sim, { time = T, progress = false, envelope = { channels = channels, window = window } })
    if not ok then
      d.stopped, d.derailment = string.format("at %g m/s: %s", V, tostring(st)), sim.derailment
      break
    end
    local e, n = st.envelope, #st.envelope.speed
    d.speed[i] = V
    for j = 1, #channels do
      d.amp[j][i], d.rms[j][i], d.mean[j][i] = e.amp[j][n], e.rms[j][n], e.mean[j][n]
    end
    d.growth[i] = e.amp[1][1] > 0 and e.amp[1][n] / e.amp[1][1] or 1
    snap = sim:snapshot()
    d.snapshots[i] = snap
  end
  return finish(d, t, where)
end

-- the diagram as CSV: speed, then per channel its amplitude, RMS and mean (one row per window or rung)
function Diagram:csv(path)
  local head = { "speed [m/s]" }
  for _, c in ipairs(self.channels) do
    head[#head + 1] = c .. " amplitude"
    head[#head + 1] = c .. " rms"
    head[#head + 1] = c .. " mean"
  end
  local lines = { table.concat(head, ",") }
  for i = 1, #self.speed do
    local row = { string.format("%.10g", self.speed[i]) }
    for j = 1, #self.channels do
      for _, k in ipairs { "amp", "rms", "mean" } do row[#row + 1] = string.format("%.10g", self[k][j][i]) end
    end
    lines[#lines + 1] = table.concat(row, ",")
  end
  core.save_file(path, table.concat(lines, "\n") .. "\n")
  return self
end

function Diagram:__tostring()
  local out = { string.format("bifurcation diagram (%s), %d rows", self.kind, #self.speed) }
  local head = { string.format("%10s", "V [m/s]") }
  for _, c in ipairs(self.channels) do head[#head + 1] = string.format("%16s", c) end
  out[#out + 1] = table.concat(head, " ")
  for i = 1, #self.speed do
    local row = { string.format("%10.3f", self.speed[i]) }
    for j = 1, #self.channels do row[#row + 1] = string.format("%16.6g", self.amp[j][i]) end
    out[#out + 1] = table.concat(row, " ")
  end
  out[#out + 1] = self.collapse and string.format("limit cycle of %s collapses at %.3f m/s (%.1f km/h; amplitude below %.3g)",
                                                  self.channels[1], self.collapse, self.collapse * 3.6, self.threshold)
                  or "no collapse of the limit cycle on this diagram"
  if self.stopped then out[#out + 1] = "stopped: " .. self.stopped end
  return table.concat(out, "\n")
end

-- ferro.nonlinear_critical_speed{ simulation = { fields of ferro.simulation, speed = V0 }, kick = { channel = value },
--   warmup = 10 (s on the cycle at V0), channels = {...}, ladder = { speeds, time, window } | ramp = { to, time, window } }
-- -> the diagram (its field collapse: the nonlinear critical speed)
local NCS_FIELDS = util.set { "simulation", "kick", "warmup", "channels", "ladder", "ramp", "threshold", "fraction" }
function B.critical_speed(t)
  local where = "ferro.nonlinear_critical_speed"
  util.check_fields(t, NCS_FIELDS, where)
  if type(t.simulation) ~= "table" then fail("%s: field 'simulation' must be the fields of a ferro.simulation", where) end
  if (t.ladder == nil) == (t.ramp == nil) then fail("%s: give either 'ladder' or 'ramp'", where) end
  local sim = require("ferro.simulation").new(t.simulation)
  if t.kick then sim:set(t.kick) end
  sim:run { time = util.number(t, "warmup", where, { default = 10, positive = true, hint = "s" }), progress = false }
  local o = {}
  for k, v in pairs(t.ladder or t.ramp) do o[k] = v end
  o.channels, o.threshold, o.fraction = t.channels, t.threshold, t.fraction
  local d = t.ladder and B.ladder(sim, o) or B.ramp(sim, o)
  d.sim = sim
  return d
end

B.Diagram = Diagram
return B
