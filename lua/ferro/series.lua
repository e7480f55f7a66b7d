-- Series: recorded runs read back as C-backed columns (ferro.read), one channel as a series with its
-- time and distance (r:series, sim:series), and the named forms of the C methods (s:lowpass, ...).
-- The numerics are C's (series.c, signal_*.c); this file only names and checks.
local core = require "ferro.core"
local util = require "ferro.util"

local series = {}
local methods = core.series_methods

-- ferro.read(path) -> the run's table: r:series(name), r:names(), r:rows(), r:write(path, {names})
function series.read(path)
  if type(path) ~= "string" then util.fail("ferro.read: expected a file name") end
  local ok, r = pcall(core.read, path)
  if not ok then util.fail("ferro.read: %s", r) end
  return r
end

-- ferro.series(values, { time = {...}, s = {...}, name = "x", unit = "m" }): a series from Lua lists
function series.new(values, opts)
  if type(values) ~= "table" then util.fail("ferro.series: expected a list of numbers") end
  if opts ~= nil then util.check_fields(opts, util.set { "time", "s", "name", "unit" }, "ferro.series") end
  local ok, s = pcall(core.series, values, opts)
  if not ok then util.fail("ferro.series: %s", s) end
  return s
end

local FILTER_FIELDS = util.set { "order", "zero_phase", "fs" }

local function filter(kind, where)
  return function(s, f, opts)
    opts = opts or {}
    util.check_fields(opts, FILTER_FIELDS, where)
    local o = { kind = kind, f = f, order = opts.order, zero_phase = opts.zero_phase, fs = opts.fs }
    local ok, r = pcall(methods.filter, s, o)
    if not ok then util.fail("%s: %s", where, r) end
    return r
  end
end

-- s:lowpass(20, { order = 4, zero_phase = true }), s:highpass(0.4), s:bandpass({ 0.4, 10 })
methods.lowpass = filter("lowpass", "lowpass")
methods.highpass = filter("highpass", "highpass")
methods.bandpass = filter("bandpass", "bandpass")

-- s:sliding_mean(2, 0.5) and s:sliding_rms(100, 10): windows of L metres every step metres
function methods.sliding_mean(s, window, step) return s:sliding { window = window, step = step or window / 4 } end
function methods.sliding_rms(s, window, step) return s:sliding { window = window, step = step or window / 10, rms = true } end

-- s:summary() -> a table of the usual statistics (n, min, max, mean, rms, std, p0.15, p50, p99.85)
function methods.summary(s)
  local st = s:stats()
  st.p0_15, st.p50, st.p99_85 = s:percentile(0.15, 50, 99.85)
  st.name, st.unit = s.name, s.unit
  return st
end

return series
