-- Assessment of a run: EN 14363 on-track quantities (Y/Q, sum Y, Q, dQ/Q0, quasi-static forces, the
-- stability rms of sum Y), EN 12299 mean comfort N_MV, Sperling's Wz, wear number T gamma and RCF
-- damage. Each returns a result table that prints as a table at the prompt. The numerics (filters,
-- sliding windows, percentiles, weightings, formulas) are C's; this file picks channels and limits.
local core = require "ferro.core"
local util = require "ferro.util"
local series = require "ferro.series"

local fail = util.fail
local assess = {}

local Result = {}
Result.__index = Result
Result.__name = "ferro.AssessResult"

local function result(title, notes)
  return setmetatable({ title = title, rows = {}, notes = notes or {} }, Result)
end

-- adds a row: quantity, where (wheel, wheelset, body), value, limit (nil: none), unit
function Result:add(quantity, where, value, limit, unit, note)
  local row = { quantity = quantity, where = where, value = value, limit = limit, unit = unit or "-", note = note }
  if limit and limit ~= 0 then row.ratio = math.abs(value) / limit end
  row.ok = row.ratio == nil or row.ratio <= 1
  self.rows[#self.rows + 1] = row
  return row
end

-- the value of quantity at where (nil when absent)
function Result:get(quantity, where)
  for _, r in ipairs(self.rows) do if r.quantity == quantity and (where == nil or r.where == where) then return r.value end end
end

local function fmt(v, unit)
  if v == nil then return "-" end
  if unit == "N" and math.abs(v) >= 1000 then return string.format("%.4g kN", v / 1000) end
  return string.format("%.4g%s", v, (unit == "-" or unit == "") and "" or (" " .. unit))
end

function Result:__tostring()
  local lines = { self.title }
  local w = { 8, 5, 5, 5 }
  local cells = {}
  for i, r in ipairs(self.rows) do
    cells[i] = { r.quantity, r.where, fmt(r.value, r.unit), fmt(r.limit, r.unit),
                 r.ratio and string.format("%.3f", r.ratio) or "-", r.ratio and (r.ok and "ok" or "EXCEEDED") or "" }
    for k = 1, 4 do w[k] = math.max(w[k], #cells[i][k]) end
  end
  local head = string.format("  %-" .. w[1] .. "s  %-" .. w[2] .. "s  %" .. w[3] .. "s  %" .. w[4] .. "s  %6s", "quantity", "where",
                             "value", "limit", "ratio")
  lines[#lines + 1] = head
  for _, c in ipairs(cells) do
    lines[#lines + 1] = string.format("  %-" .. w[1] .. "s  %-" .. w[2] .. "s  %" .. w[3] .. "s  %" .. w[4] .. "s  %6s  %s",
                                      c[1], c[2], c[3], c[4], c[5], c[6])
  end
  for _, n in ipairs(self.notes) do lines[#lines + 1] = "  " .. n end
  return table.concat(lines, "\n")
end

-- the table of a source: a simulation (what it recorded), a table from ferro.read, or a file name
local function table_of(src, where)
  if type(src) == "string" then return series.read(src) end
  if type(src) == "table" and src.read and src._h then return src:read() end
  if type(src) == "userdata" and src.series and src.names then return src end
  fail("%s: expected a simulation, a table from ferro.read or a file name, got %s", where, type(src))
end

local function has(names, name)
  for _, n in ipairs(names) do if n == name then return true end end
  return false
end

-- the wheelsets with Y and Q recorded on both wheels, in the order of the columns
local function wheelsets_of(r)
  local names = r:names()
  local out, seen = {}, {}
  for _, n in ipairs(names) do
    local ws = n:match("^(.+)%.L%.Y$")
    if ws and not seen[ws] and has(names, ws .. ".L.Q") and has(names, ws .. ".R.Y") and has(names, ws .. ".R.Q") then
      seen[ws] = true
      out[#out + 1] = ws
    end
  end
  return out
end

local function column(r, name, where)
  local ok, s = pcall(r.series, r, name)
  if not ok then fail("%s: %s", where, s) end
  return s
end

-- the upper extreme of a processed quantity: the larger of |P0.15| and |P99.85|
local function extreme(s)
  local lo, hi = s:percentile(0.15, 99.85)
  return math.max(math.abs(lo), math.abs(hi)), lo, hi
end

local EN14363_FIELDS = util.set { "wheelsets", "Q0", "alpha", "yq_limit", "flange_angle", "mu", "lowpass", "window",
                                  "step", "curve", "f0", "stability_window", "stability_step", "Yqst_limit",
                                  "Qqst_limit", "Q_cap" }

local function en14363_options(opts)
  opts = opts or {}
  util.check_fields(opts, EN14363_FIELDS, "en14363")
  local o = {
    alpha = util.number(opts, "alpha", "en14363", { default = 1, positive = true }),
    yq_limit = util.number(opts, "yq_limit", "en14363", { default = 0.8, positive = true }),
    flange_angle = util.number(opts, "flange_angle", "en14363", { default = 70, positive = true, hint = "degrees" }),
    mu = util.number(opts, "mu", "en14363", { default = 0.36, nonneg = true }),
    window = util.number(opts, "window", "en14363", { default = 2, positive = true, hint = "m" }),
    step = util.number(opts, "step", "en14363", { default = 0.5, positive = true, hint = "m" }),
    stability_window = util.number(opts, "stability_window", "en14363", { default = 100, positive = true, hint = "m" }),
    stability_step = util.number(opts, "stability_step", "en14363", { default = 10, positive = true, hint = "m" }),
    Yqst_limit = util.number(opts, "Yqst_limit", "en14363", { default = 60e3, positive = true, hint = "N" }),
    Qqst_limit = util.number(opts, "Qqst_limit", "en14363", { default = 145e3, positive = true, hint = "N" }),
    Q_cap = util.number(opts, "Q_cap", "en14363", { default = 200e3, positive = true, hint = "N" }),
  }
  if opts.lowpass == false then o.lowpass = false
  else o.lowpass = util.number(opts, "lowpass", "en14363", { default = 20, positive = true, hint = "Hz" }) end
  if opts.Q0 ~= nil then o.Q0 = util.number(opts, "Q0", "en14363", { positive = true, hint = "N" }) end
  if opts.f0 ~= nil then o.f0 = util.number(opts, "f0", "en14363", { positive = true, hint = "Hz" }) end
  if opts.curve ~= nil then
    local c = opts.curve
    if type(c) ~= "table" or type(c[1]) ~= "number" or type(c[2]) ~= "number" or not (c[2] > c[1]) then
      fail("en14363: field 'curve' must be { s0, s1 } with s1 > s0 [m] (the curve section of the quasi-static values)")
    end
    o.curve = c
  end
  o.wheelsets = opts.wheelsets
  return o
end

local function lowpassed(s, o)
  if not o.lowpass then return s end
  local ok, f = pcall(s.lowpass, s, o.lowpass, { order = 4, zero_phase = true })
  if not ok then fail("en14363: low-pass %g Hz of '%s': %s (give lowpass = false to skip it)", o.lowpass, s.name, f) end
  return f
end

-- the stability frequency: given, or the peak of sum Y's spectrum between 1 Hz and 15 Hz
local function stability_f0(sy, o)
  if o.f0 then return o.f0, "given" end
  local p = sy:psd { nseg = math.min(1024, 2 ^ math.floor(math.log(#sy, 2))) }
  local best, fbest = -1, nil
  for k = 2, #p.f do
    if p.f[k] >= 1 and p.f[k] <= 15 and p.f[k] + 2 < p.fs / 2 and p.psd[k] > best then best, fbest = p.psd[k], p.f[k] end
  end
  return fbest, "the peak of the spectrum"
end

local function assess_wheel(res, r, ws, side, o, Q0)
  local where = ws .. "." .. side
  local Y = lowpassed(column(r, where .. ".Y", "en14363"), o)
  local Q = lowpassed(column(r, where .. ".Q", "en14363"), o)
  local yq = (Y / Q):sliding { window = o.window, step = o.step }
  local _, _, yq_hi = extreme(yq)
  res:add("(Y/Q)2m", where, yq_hi, o.yq_limit, "-")
  res:add("Qmax", where, Q:percentile(99.85), math.min(90e3 + Q0, o.Q_cap), "N")
  res:add("dQ/Q0", where, (Q0 - Q:percentile(0.15)) / Q0, nil, "-")
  if o.curve then
    local Yc, Qc = Y:slice_distance(o.curve[1], o.curve[2]), Q:slice_distance(o.curve[1], o.curve[2])
    if #Yc == 0 then fail("en14363: no rows in the curve section %g to %g m", o.curve[1], o.curve[2]) end
    res:add("Yqst", where, Yc:percentile(50), o.Yqst_limit, "N")
    res:add("Qqst", where, Qc:percentile(50), o.Qqst_limit, "N")
  end
end

local function assess_wheelset(res, r, ws, o)
  local YL, YR = column(r, ws .. ".L.Y", "en14363"), column(r, ws .. ".R.Y", "en14363")
  local QL, QR = column(r, ws .. ".L.Q", "en14363"), column(r, ws .. ".R.Q", "en14363")
  local Q0 = o.Q0 or (QL + QR):mean() / 2
  res:add("Q0", ws, Q0, nil, "N", o.Q0 and "given" or "mean wheel load of the run")
  local sumY = YL - YR    -- Y is + towards the field side on each rail: sum Y is + to the left
  local limit = core.prudhomme(Q0, o.alpha)
  local sy = lowpassed(sumY, o)
  res:add("(sumY)2m", ws, (extreme(sy:sliding { window = o.window, step = o.step })), limit, "N")
  local f0, how = stability_f0(sumY, o)
  local span = sumY:distances()
  if f0 and span[#span] - span[1] >= o.stability_window then
    local band = sumY:bandpass({ math.max(f0 - 2, 0.1), f0 + 2 }, { order = 4, zero_phase = true })
    local rms = band:sliding { window = o.stability_window, step = o.stability_step, rms = true }
    res:add("s(sumY)", ws, rms:max(), limit / 2, "N")
    res.notes[#res.notes + 1] = string.format("s(sumY) %s: band %.3g +- 2 Hz (f0 %s)", ws, f0, how)
  end
  assess_wheel(res, r, ws, "L", o, Q0)
  assess_wheel(res, r, ws, "R", o, Q0)
end

-- ferro.assess.en14363(sim | table | path, { wheelsets, Q0, alpha = 1, yq_limit = 0.8, flange_angle = 70,
--   mu = 0.36, lowpass = 20, window = 2, step = 0.5, curve = { s0, s1 }, f0, ... }) -> result table
function assess.en14363(src, opts)
  local o = en14363_options(opts)
  local r = table_of(src, "en14363")
  local list = o.wheelsets or wheelsets_of(r)
  if #list == 0 then
    fail("en14363: no wheelset with <ws>.L.Y, .L.Q, .R.Y and .R.Q recorded (record{ contact = { \"1.1.1\", ... } })")
  end
  local res = result("EN 14363 on-track quantities")
  for _, ws in ipairs(list) do assess_wheelset(res, r, ws, o) end
  local nadal = core.nadal(o.flange_angle * math.pi / 180, o.mu)
  res.nadal = nadal
  res.notes[#res.notes + 1] = string.format("Nadal's Y/Q limit for a %g deg flange and mu = %g: %.4f", o.flange_angle, o.mu, nadal)
  res.notes[#res.notes + 1] = string.format("(Y/Q)2m, (sumY)2m: %g m sliding means every %g m, 0.15 %% / 99.85 %% percentiles%s",
                                            o.window, o.step, o.lowpass and string.format(", after a %g Hz low-pass", o.lowpass) or "")
  return res
end

local function accel(r, name, opts, key)
  if opts[key] ~= nil then
    local s = opts[key]
    if type(s) ~= "userdata" or not s.weight then fail("en12299: field '%s' must be a series", key) end
    return s
  end
  if not r then return nil end
  return column(r, name, "en12299")
end

-- the 95th (and 50th) percentiles of the 5 s rms of s through weighting w (first `skip` seconds dropped)
local function p95(s, w, skip)
  local ok, ws = pcall(s.weight, s, w)
  if not ok then fail("en12299: %s", ws) end
  if skip > 0 then ws = ws:slice_time(ws:times()[1] + skip) end
  local rms = ws:sliding { over = "time", window = 5, step = 5, rms = true }
  if #rms == 0 then fail("en12299: '%s' covers less than 5 s", s.name) end
  return rms:percentile(95), #rms, rms:percentile(50)
end

-- ferro.assess.en12299(sim | table | path | nil, { body = "1", x = series, y = series, z = series, skip = 0,
--   seat_y, seat_z, back_x = series (seated comfort N_VA) })
-- -> N_MV (mean comfort) and N_VD (standing) from the floor accelerations of body (channels <body>.ax, .ay, .az, or the series given)
function assess.en12299(src, opts)
  opts = opts or {}
  util.check_fields(opts, util.set { "body", "x", "y", "z", "skip", "seat_y", "seat_z", "back_x" }, "en12299")
  local skip = util.number(opts, "skip", "en12299", { default = 0, nonneg = true, hint = "s" })
  local r = src and table_of(src, "en12299") or nil
  local body = opts.body or "1"
  local ax, ay, az = accel(r, body .. ".ax", opts, "x"), accel(r, body .. ".ay", opts, "y"), accel(r, body .. ".az", opts, "z")
  if not (ax and ay and az) then fail("en12299: give a source with %s.ax, .ay, .az recorded, or x, y, z series", body) end
  local res = result("EN 12299 mean comfort (simplified method)")
  local x95, nx, x50 = p95(ax, "Wd", skip)
  local y95, _, y50 = p95(ay, "Wd", skip)
  local z95, _, z50 = p95(az, "Wb", skip)
  res:add("aXP95 (Wd)", body, x95, nil, "m/s2")
  res:add("aYP95 (Wd)", body, y95, nil, "m/s2")
  res:add("aZP95 (Wb)", body, z95, nil, "m/s2")
  local n = core.nmv(x95, y95, z95)
  res:add("N_MV", body, n, nil, "-")
  res:add("N_VD", body, core.nvd(x50, y50, z50, y95), nil, "-")
  if opts.seat_y or opts.seat_z or opts.back_x then   -- seated: seat pan (Wd, Wb), seat back (Wc)
    local sy, sz, bx = accel(nil, nil, opts, "seat_y"), accel(nil, nil, opts, "seat_z"), accel(nil, nil, opts, "back_x")
    if not (sy and sz and bx) then fail("en12299: N_VA needs the three series seat_y, seat_z and back_x") end
    res:add("N_VA", body, core.nva(z95, p95(sy, "Wd", skip), p95(sz, "Wb", skip), p95(bx, "Wc", skip)), nil, "-")
  end
  local scale = n < 1 and "very comfortable" or n < 2 and "comfortable" or n < 4 and "medium" or n < 5 and "uncomfortable"
                or "very uncomfortable"
  res.notes[#res.notes + 1] = string.format("95th percentiles of %d windows of 5 s; N_MV %.3g: %s", nx, n, scale)
  return res
end

-- ferro.assess.sperling(series, "vertical" | "lateral", { skip = 0 }) -> Wz (and the result table)
function assess.sperling(s, direction, opts)
  opts = opts or {}
  util.check_fields(opts, util.set { "skip" }, "sperling")
  if type(s) ~= "userdata" or not s.weight then fail("sperling: expected a series of acceleration [m/s2]") end
  local w = direction == "lateral" and "By" or direction == "vertical" and "Bz" or nil
  if not w then fail("sperling: direction must be \"vertical\" or \"lateral\", got %s", tostring(direction)) end
  local ok, b = pcall(s.weight, s, w)
  if not ok then fail("sperling: %s", b) end
  local skip = util.number(opts, "skip", "sperling", { default = 0, nonneg = true, hint = "s" })
  if skip > 0 then b = b:slice_time(b:times()[1] + skip) end
  local wz = core.sperling(b:rms())
  local res = result("Sperling's ride index")
  res:add("Wz " .. direction, s.name, wz, nil, "-")
  return wz, res
end

-- ferro.assess.wear(sim | table | path, { wheelsets, rcf = "rail" | "wheel" }) -> T gamma and the
-- RCF damage per axle pass on each wheel, from <wheel>.Fx, .xi, .Fy, .eta
function assess.wear(src, opts)
  opts = opts or {}
  util.check_fields(opts, util.set { "wheelsets", "rcf" }, "wear")
  local kind = opts.rcf or "rail"
  if kind ~= "rail" and kind ~= "wheel" then fail("wear: field 'rcf' must be \"rail\" or \"wheel\", got %s", tostring(kind)) end
  local r = table_of(src, "wear")
  local list = opts.wheelsets or wheelsets_of(r)
  if #list == 0 then fail("wear: no wheelset with contact channels recorded (record{ contact = { \"1.1.1\", ... } })") end
  local res = result("Wear number and RCF damage (" .. kind .. " function)")
  for _, ws in ipairs(list) do
    for _, side in ipairs { "L", "R" } do
      local w = ws .. "." .. side
      local tg = core.tgamma(column(r, w .. ".Fx", "wear"), column(r, w .. ".xi", "wear"), column(r, w .. ".Fy", "wear"),
                             column(r, w .. ".eta", "wear"))
      local dmg = core.rcf(tg, kind)
      res:add("Tgamma mean", w, tg:mean(), nil, "N")
      res:add("Tgamma max", w, tg:max(), nil, "N")
      res:add("RCF damage max", w, dmg:max(), nil, "-")
      res.series = res.series or {}
      res.series[w] = { tgamma = tg, rcf = dmg }
    end
  end
  return res
end

return assess
