-- Linear stability: the modes of a simulation linearised about its current state (sim:modes), the
-- root locus over a list of speeds (ferro.root_locus) and the linear critical speed, where the
-- least-damped mode's damping ratio crosses zero, found by bisection (ferro.critical_speed). The
-- linearisation and the eigenvalues are the engine's (linearise.c, modes.c); here only orchestration.
local util = require "ferro.util"

local fail = util.fail
local M = {}

local Modes = { __name = "ferro.Modes" }
Modes.__index = Modes

local function dof_list(mode, n)
  local parts = {}
  for i = 1, math.min(n, #mode.dofs) do
    local d = mode.dofs[i]
    parts[#parts + 1] = string.format("%s %.0f%%", d.dof, 100 * d.share)
  end
  return table.concat(parts, ", ")
end

-- one line per mode: frequency, damping ratio, eigenvalue, dominant DOFs
function Modes:__tostring()
  local out = { string.format("%d modes of %d states at V = %.6g m/s (residual %.3g)%s", #self, self.nstate,
                              self.speed, self.residual,
                              self.least and string.format("; least damped: mode %d", self.least) or "") }
  out[#out + 1] = string.format("%5s %10s %9s %12s %12s  %s", "mode", "freq [Hz]", "damping", "re [1/s]", "im [1/s]",
                                "dominant DOFs (share of kinetic energy)")
  for i, m in ipairs(self) do
    out[#out + 1] = string.format("%5d %10.4f %9.4f %12.5g %12.5g  %s%s", i, m.freq, m.damping, m.re, m.im,
                                  dof_list(m, 3), i == self.least and "  <- least damped" or "")
  end
  return table.concat(out, "\n")
end

-- the oscillatory modes (freq >= fmin) only
function Modes:oscillatory(fmin)
  fmin = fmin or self.fmin
  local out = {}
  for _, m in ipairs(self) do if m.freq >= fmin then out[#out + 1] = m end end
  return out
end

local MODE_FIELDS = util.set { "step", "dt_state", "fmin", "shapes" }

-- sim:modes{ step = 1, dt_state = 1e-8, fmin = 0.05, shapes = "all" }; shapes = "least": the DOF shares
-- of the least-damped mode alone (the eigenvalues without eigenvectors, about half the cost)
function M.modes(sim, opts)
  if opts ~= nil then util.check_fields(opts, MODE_FIELDS, "modes") end
  local ok, r = pcall(sim._h.modes, sim._h, opts)
  if not ok then fail("%s", r) end
  return setmetatable(r, Modes)
end

local LOCUS_FIELDS = util.set { "vehicle", "track", "speeds", "contact", "creep", "mu", "contact_options", "dt",
                                "hold_speed", "at", "settle", "step", "dt_state", "fmin", "range", "tol" }

-- a simulation for the analysis (the speed set per point); settle (default: with a contact or a
-- track): settled at each speed before the linearisation, the wheelsets' spin perturbation finding
-- the rolling radius they run on and, in a curve, the steady curving state at `at` (sim:settle)
local function analysis_sim(t, where)
  local simulation = require "ferro.simulation"
  local ok, sim = pcall(simulation.new, { vehicle = t.vehicle, track = t.track, contact = t.contact, creep = t.creep,
                                          mu = t.mu, contact_options = t.contact_options, dt = t.dt,
                                          hold_speed = t.hold_speed, start = t.at, speed = 1 })
  if not ok then fail("%s: %s", where, sim) end
  return sim
end

local function modes_at(sim, t, V)
  sim:reset()
  sim._h:set_speed(V)
  local settle = t.settle
  if settle == nil then settle = t.track ~= nil or t.contact ~= nil end
  local settled = nil
  if settle then   -- a state that does not settle in time is dropped for the unsettled one (md.settled
                   -- false; md.residual says how far from steady it is)
    settled = pcall(sim.settle, sim, { time = type(settle) == "number" and settle or nil })
    if not settled then
      sim:reset()
      sim._h:set_speed(V)
    end
  end
  local md = M.modes(sim, { step = t.step, dt_state = t.dt_state, fmin = t.fmin, shapes = "least" })
  md.settled = settled
  return md
end

local function check_analysis(t, where)
  if type(t) ~= "table" then fail("%s: expected a table { vehicle = ..., ... }", where) end
  util.check_fields(t, LOCUS_FIELDS, where)
  if type(t.vehicle) ~= "table" or not t.vehicle.model then fail("%s: field 'vehicle' must be a ferro.vehicle", where) end
end

local Locus = { __name = "ferro.RootLocus" }
Locus.__index = Locus

function Locus:__tostring()
  local out = { string.format("root locus of %q: %d speeds, least-damped mode of frequency >= %g Hz", self.vehicle,
                              #self, self.fmin) }
  out[#out + 1] = string.format("%10s %10s %9s %10s  %s", "V [m/s]", "freq [Hz]", "damping", "residual", "dominant DOFs")
  for _, p in ipairs(self) do
    local res = string.format("%10.3g", p.modes.residual) .. (p.modes.settled == false and "*" or " ")
    if p.least then
      out[#out + 1] = string.format("%10.4g %10.4f %9.4f %s %s", p.speed, p.freq, p.damping, res, dof_list(p.least, 3))
    else
      out[#out + 1] = string.format("%10.4g %10s %9s %s (no oscillatory mode)", p.speed, "-", "-", res)
    end
  end
  out[#out + 1] = "(residual: largest acceleration at the operating point [m/s2, rad/s2]; * not settled)"
  return table.concat(out, "\n")
end

-- ferro.root_locus{ vehicle = v, track = t, speeds = { ... }, contact = "multi-hertz", ... }: per
-- speed the modes (p.modes) and the least-damped one (p.least, p.freq, p.damping)
function M.root_locus(t)
  local where = "ferro.root_locus"
  check_analysis(t, where)
  if type(t.speeds) ~= "table" or #t.speeds == 0 then fail("%s: field 'speeds' must be a list of speeds [m/s]", where) end
  local speeds = util.vector(t, "speeds", #t.speeds, where)
  local sim = analysis_sim(t, where)
  local out = setmetatable({ vehicle = t.vehicle.name, fmin = t.fmin or 0.05 }, Locus)
  for i, V in ipairs(speeds) do
    local md = modes_at(sim, t, V)
    local least = md.least and md[md.least]
    out[i] = { speed = V, modes = md, least = least, freq = least and least.freq, damping = least and least.damping }
  end
  sim:close()
  return out
end

local Critical = { __name = "ferro.CriticalSpeed" }
Critical.__index = Critical

function Critical:__tostring()
  if not self.speed then return string.format("no linear critical speed in %.6g to %.6g m/s (least damping %.4g at %.6g m/s)",
                                              self.range[1], self.range[2], self.damping, self.range[2]) end
  return string.format("linear critical speed %.6g m/s (%.6g km/h): mode at %.4f Hz, %s; %d linearisations",
                       self.speed, 3.6 * self.speed, self.freq, dof_list(self.mode, 3), self.evaluations)
end

-- ferro.critical_speed{ vehicle = v, range = { 5, 100 }, tol = 0.01, ... }: the least-damped
-- oscillatory mode's damping ratio against speed is scanned over the range (speeds, if given, else
-- 20 steps) for its first change of sign, which bisection then narrows to tol [m/s]. No change of
-- sign: speed is nil (stable, or unstable, over the whole range)
function M.critical_speed(t)
  local where = "ferro.critical_speed"
  check_analysis(t, where)
  local range = t.range or { 1, 100 }
  local lo_v, hi_v = type(range) == "table" and range[1], type(range) == "table" and range[2]
  if not (util.finite(lo_v) and util.finite(hi_v) and lo_v > 0 and hi_v > lo_v) then
    fail("%s: field 'range' must be { low, high } speeds with 0 < low < high [m/s]", where)
  end
  local tol = util.number(t, "tol", where, { default = 0.01, positive = true, hint = "m/s" })
  local sim = analysis_sim(t, where)
  local n = 0
  local function least(V)
    n = n + 1
    local md = modes_at(sim, t, V)
    local m = md.least and md[md.least]
    return m and m.damping or math.huge, m
  end
  local grid = {}
  if t.speeds then
    if type(t.speeds) ~= "table" or #t.speeds < 2 then fail("%s: field 'speeds' must be a list of at least 2 speeds [m/s]", where) end
    grid = util.vector(t, "speeds", #t.speeds, where)
  else
    for i = 0, 20 do grid[#grid + 1] = lo_v + (hi_v - lo_v) * i / 20 end
  end
  local prev_v, prev_z = nil, nil
  local a, b
  for _, V in ipairs(grid) do
    local z = least(V)
    if prev_z and prev_z > 0 and z <= 0 then a, b = prev_v, V break end
    prev_v, prev_z = V, z
  end
  local out = setmetatable({ range = { grid[1], grid[#grid] }, damping = prev_z }, Critical)
  if a then
    while b - a > tol do
      local mid = 0.5 * (a + b)
      if least(mid) > 0 then a = mid else b = mid end
    end
    local Vc = 0.5 * (a + b)
    local z, m = least(Vc)
    out.speed, out.freq, out.mode, out.damping = Vc, m.freq, m, z
  end
  out.evaluations = n
  sim:close()
  return out
end

return M
