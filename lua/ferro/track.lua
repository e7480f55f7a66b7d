-- Tracks on the Lua side: constructors of the design geometry (ferro.straight, transition, curve,
-- vertical, gauge; tables and files of s, kappa, cant) and of irregularities (PSD synthesis, files),
-- and ferro.track{...}, which validates them, builds the engine track (core.track) and wraps it.
local core = require "ferro.core"
local util = require "ferro.util"
local contact = require "ferro.contact"

local fail = util.fail
local M = {}

local MIN_RADIUS = core.track_min_radius      -- 10 m (track.h)
local B0 = 0.75                               -- half the nominal contact distance [m]
local SHAPES = { clothoid = true, bloss = true, cosine = true }
local CHANNELS = { "align", "level", "cross", "gauge" }

-- "file:line" of the user's code that called the constructor (first level outside lua/ferro/)
local function origin()
  local level = 3
  while true do
    local info = debug.getinfo(level, "Sl")
    if not info then return "?" end
    if info.what ~= "C" and not info.source:find("^@lua/ferro/") then
      return info.short_src .. ":" .. (info.currentline or 0)
    end
    level = level + 1
  end
end

---------------------------------------------------------------- elements

local Element = {}
Element.__index = Element
Element.__name = "ferro.TrackElement"

local function element(kind, fields, where)
  fields.kind, fields.where = kind, where
  return setmetatable(fields, Element)
end

function Element:__tostring()
  local parts = {}
  for _, k in ipairs { "length", "radius", "cant", "shape", "gradient", "s", "to" } do
    if self[k] ~= nil then parts[#parts + 1] = k .. " = " .. tostring(self[k]) end
  end
  return string.format("ferro.%s{ %s }", self.kind, table.concat(parts, ", "))
end

function M.is_element(e) return getmetatable(e) == Element end

local function check_cant(t, where)
  local cant = util.number(t, "cant", where, { default = 0 })
  if math.abs(cant) >= 2 * B0 then
    fail("%s: field 'cant' = %g m: the cant (height of the outer rail) must be below the contact distance %g m",
         where, cant, 2 * B0)
  end
  return cant
end

-- a curve radius: |R| >= 10 m, signed (+ left, - right); inf (or nil with allow_inf) for straight
local function check_radius(t, where, allow_inf)
  local R = t.radius
  if R == nil and allow_inf then return math.huge end
  if type(R) ~= "number" or R ~= R then
    fail("%s: %s field 'radius' (m, > 0 left, < 0 right%s)", where, R == nil and "missing" or "bad",
         allow_inf and ", math.huge for straight" or "")
  end
  if math.abs(R) == math.huge then
    if allow_inf then return R end
    fail("%s: field 'radius' must be finite (use ferro.straight for a straight)", where)
  end
  if math.abs(R) < MIN_RADIUS then
    fail("%s: field 'radius' = %g m: |radius| must be >= %g m%s", where, R, MIN_RADIUS,
         allow_inf and " (math.huge for straight)" or "")
  end
  return R
end

local STRAIGHT_FIELDS = util.set { "length" }
local TRANSITION_FIELDS = util.set { "length", "radius", "cant", "shape" }
local CURVE_FIELDS = util.set { "length", "radius", "cant" }

-- ferro.straight{ length }
function M.straight(t)
  local where = "ferro.straight"
  util.check_fields(t, STRAIGHT_FIELDS, where)
  return element("straight", { length = util.number(t, "length", where, { positive = true }) }, origin())
end

-- ferro.transition{ length, radius = (curve reached: + left, - right, math.huge: straight),
--                   cant = (outer-rail height reached, m), shape = "clothoid"|"bloss"|"cosine" }
-- Without cant, a transition into a curve of the same radius takes that curve's cant (else 0).
function M.transition(t)
  local where = "ferro.transition"
  util.check_fields(t, TRANSITION_FIELDS, where)
  local shape = t.shape or "clothoid"
  if not SHAPES[shape] then
    fail("%s: field 'shape' = %s unknown (expected \"clothoid\", \"bloss\" or \"cosine\")", where, tostring(shape))
  end
  return element("transition", { length = util.number(t, "length", where, { positive = true }),
    radius = check_radius(t, where, true), cant = t.cant ~= nil and check_cant(t, where) or nil, shape = shape },
    origin())
end

-- ferro.curve{ length, radius (+ left, - right), cant = (height of the outer rail, m) }
function M.curve(t)
  local where = "ferro.curve"
  util.check_fields(t, CURVE_FIELDS, where)
  return element("curve", { length = util.number(t, "length", where, { positive = true }),
    radius = check_radius(t, where, false), cant = check_cant(t, where) }, origin())
end

local VERTICAL_FIELDS = util.set { "length", "radius", "gradient" }

-- ferro.vertical{ length }: the current gradient held over length;
-- ferro.vertical{ gradient, radius | length }: a vertical curve (parabola) from the current gradient
-- to gradient (dz/ds), of vertical radius radius (its length is radius * |change of gradient|) or of
-- the given length
function M.vertical(t)
  local where = "ferro.vertical"
  util.check_fields(t, VERTICAL_FIELDS, where)
  if t.gradient == nil then
    if t.radius ~= nil then fail("%s: a vertical curve needs field 'gradient' (the gradient it reaches)", where) end
    return element("vertical", { length = util.number(t, "length", where, { positive = true }) }, origin())
  end
  local g = util.number(t, "gradient", where)
  if math.abs(g) >= 0.5 then fail("%s: field 'gradient' = %g is not a railway gradient (dz/ds, |g| < 0.5)", where, g) end
  if (t.radius == nil) == (t.length == nil) then
    fail("%s: a vertical curve takes field 'radius' or field 'length' (one of them)", where)
  end
  local e = { gradient = g }
  if t.radius ~= nil then
    e.radius = util.number(t, "radius", where, { positive = true })
    if e.radius < MIN_RADIUS then fail("%s: field 'radius' = %g m must be >= %g m", where, e.radius, MIN_RADIUS) end
  else
    e.length = util.number(t, "length", where, { positive = true })
  end
  return element("vertical", e, origin())
end

local GAUGE_FIELDS = util.set { "s", "length", "to" }

local function check_gauge(g, where, key)
  if g < 1.0 or g > 1.7 then fail("%s: field '%s' = %g m is not a track gauge (1.0 to 1.7 m)", where, key, g) end
  return g
end

-- ferro.gauge{ s = (start of the ramp, m), length, to = (gauge at its end, m) }: a linear change
function M.gauge(t)
  local where = "ferro.gauge"
  util.check_fields(t, GAUGE_FIELDS, where)
  return element("gauge", { s = util.number(t, "s", where), length = util.number(t, "length", where, { positive = true }),
    to = check_gauge(util.number(t, "to", where), where, "to") }, origin())
end

---------------------------------------------------------------- irregularities

local Irr = {}
Irr.__index = Irr
Irr.__name = "ferro.Irregularities"

local irregularities = {}
M.irregularities = irregularities

function M.is_irregularities(x) return getmetatable(x) == Irr end

local function spectrum_names()
  return table.concat(core.track_spectra, ", ")
end

-- per-channel multipliers: a number (all four) or { align =, level =, cross =, gauge = } (missing: 1)
local function check_scale(t, where)
  local s = t.scale
  if s == nil then return nil end
  local out = {}
  if type(s) == "number" then
    for i = 1, 4 do out[i] = util.number(t, "scale", where, { nonneg = true }) end
  elseif type(s) == "table" then
    util.check_fields(s, util.set(CHANNELS), where .. ": field 'scale'")
    for i, c in ipairs(CHANNELS) do out[i] = util.number(s, c, where .. ": field 'scale'", { default = 1, nonneg = true }) end
  else
    fail("%s: field 'scale' must be a number or { align =, level =, cross =, gauge = }", where)
  end
  if out[1] + out[2] + out[3] + out[4] == 0 then
    fail("%s: field 'scale' is zero on every channel (leave the irregularities out instead)", where)
  end
  return out
end

local PSD_FIELDS = util.set { "spectrum", "seed", "band", "length", "step", "scale", "fade", "cubic", "s0" }

-- ferro.irregularities.psd{ spectrum = "ERRI-B176-low"|"ERRI-B176-high"|"FRA1".."FRA6", seed = 1,
--   band = { 3, 150 } (wavelengths, m), length (default: the track's), step (sampling, m),
--   scale (number or per channel), fade (smoothstep fade-in and -out, m), cubic (default true: the
--   band-limited realisation interpolated C1, without the kinks of straight lines between samples), s0 }
function irregularities.psd(t)
  local where = "ferro.irregularities.psd"
  util.check_fields(t, PSD_FIELDS, where)
  local spectrum = t.spectrum
  if type(spectrum) ~= "string" or not pcall(core.psd, spectrum, "level", 1) then
    fail("%s: field 'spectrum' = %s unknown (expected one of: %s)", where, tostring(spectrum), spectrum_names())
  end
  local seed = util.number(t, "seed", where, { default = 1, nonneg = true })
  if seed ~= math.floor(seed) or seed >= 2 ^ 63 then fail("%s: field 'seed' must be an integer >= 0", where) end
  local band = util.vector(t, "band", 2, where, { positive = true, default = { 3, 150 } })
  if not (band[1] < band[2]) then fail("%s: field 'band' = {%g, %g}: the shortest wavelength comes first", where, band[1], band[2]) end
  local lmax = core.limits().irregularity_wavelength
  if band[2] > lmax then fail("%s: field 'band' = {%g, %g}: the longest wavelength is at most %g m", where, band[1], band[2], lmax) end
  local step = t.step ~= nil and util.number(t, "step", where, { positive = true }) or nil
  if step and step >= band[1] / 2 then
    fail("%s: field 'step' = %g m must be below half the shortest wavelength (%g m)", where, step, band[1] / 2)
  end
  if t.cubic ~= nil and type(t.cubic) ~= "boolean" then fail("%s: field 'cubic' must be true or false", where) end
  return setmetatable({ kind = "psd", spectrum = spectrum, seed = math.tointeger(seed), band = band,
    length = t.length ~= nil and util.number(t, "length", where, { positive = true }) or nil,
    s0 = t.s0 ~= nil and util.number(t, "s0", where) or nil, step = step, scale = check_scale(t, where),
    fade = util.number(t, "fade", where, { default = 0, nonneg = true }), cubic = t.cubic ~= false,
    where = origin() }, Irr)
end

local FILE_FIELDS = util.set { 1, "path", "unit", "columns", "cubic", "fade" }

-- ferro.irregularities.file{ path, unit = "m"|"mm", columns = "combined"|"rails", cubic, fade }
-- (unit and columns override the file's "# unit:" and "# columns:" header lines)
function irregularities.file(t)
  local where = "ferro.irregularities.file"
  if type(t) == "string" then t = { path = t } end
  if type(t) ~= "table" then fail("%s: expected { path, unit =, columns = }", where) end
  for k in pairs(t) do
    if not FILE_FIELDS[k] then fail("%s: unknown field '%s' (expected one of: path, unit, columns, cubic, fade)", where, tostring(k)) end
  end
  local path = t.path or t[1]
  if type(path) ~= "string" then fail("%s: expected a file name (field 'path')", where) end
  if t.unit ~= nil and t.unit ~= "m" and t.unit ~= "mm" then fail("%s: field 'unit' must be \"m\" or \"mm\"", where) end
  if t.columns ~= nil and t.columns ~= "combined" and t.columns ~= "rails" then
    fail("%s: field 'columns' must be \"combined\" (s align level cross gauge) or \"rails\" (s yl yr zl zr)", where)
  end
  return setmetatable({ kind = "file", path = path, unit = t.unit, columns = t.columns, cubic = t.cubic or false,
    fade = util.number(t, "fade", where, { default = 0, nonneg = true }), where = origin() }, Irr)
end

function Irr:__tostring()
  if self.kind == "file" then return string.format("ferro.irregularities.file{ %q }", self.path) end
  return string.format("ferro.irregularities.psd{ spectrum = %q, seed = %d, band = {%g, %g} }", self.spectrum,
                       self.seed, self.band[1], self.band[2])
end

-- plain data (the constructor's arguments)
function Irr:describe()
  local d = {}
  for k, v in pairs(self) do if k ~= "where" then d[k] = v end end
  if d.scale then
    local s = {}
    for i, c in ipairs(CHANNELS) do s[c] = d.scale[i] end
    d.scale = s
  end
  return d
end

local function irr_spec(irr, s0, length, where)
  if irr.kind == "file" then
    return { kind = "file", path = irr.path, unit = irr.unit, columns = irr.columns, cubic = irr.cubic, fade = irr.fade }
  end
  local L = irr.length or length
  if not L or L == math.huge then
    fail("%s: the track has no segments: ferro.irregularities.psd needs field 'length'", where)
  end
  return { kind = "psd", spectrum = irr.spectrum, seed = irr.seed, lambda_min = irr.band[1], lambda_max = irr.band[2],
           s0 = irr.s0 or s0, length = L, ds = irr.step, fade = irr.fade, scale = irr.scale, cubic = irr.cubic }
end

---------------------------------------------------------------- track specs

-- the vertical element list to engine elements (from the initial gradient g0)
local function vertical_spec(list, g0, where)
  local out, g = {}, g0
  for i, e in ipairs(list) do
    if not (M.is_element(e) and e.kind == "vertical") then
      fail("%s: field 'vertical', element %d: expected a ferro.vertical{...}", where, i)
    end
    if e.gradient == nil then
      out[i] = { kind = "grade", length = e.length }
    else
      local dg = e.gradient - g
      if dg == 0 then
        fail("%s: vertical element %d (%s): the gradient is already %g; a constant grade is ferro.vertical{ length = }",
             where, i, e.where, g)
      end
      local R = e.radius or e.length / math.abs(dg)
      if R < MIN_RADIUS then
        fail("%s: vertical element %d (%s): radius = %g m (length / change of gradient) must be >= %g m", where, i,
             e.where, R, MIN_RADIUS)
      end
      out[i] = { kind = "curve", radius = R, grade = e.gradient }
      g = e.gradient
    end
  end
  return out
end

-- a vertical profile by points of intersection { {s =, z =, radius =}, ... } (radius at the inner
-- points: a parabolic vertical curve centred on the point) to engine elements; returns them, grade0
local function profile_spec(pts, s0, where)
  local w = where .. ": field 'profile'"
  if type(pts) ~= "table" or #pts < 2 then fail("%s: expected a list of at least 2 points { s =, z =, radius = }", w) end
  local g = {}
  for i, p in ipairs(pts) do
    if type(p) ~= "table" then fail("%s: point %d is not a table", w, i) end
    util.check_fields(p, util.set { "s", "z", "radius" }, string.format("%s, point %d", w, i))
    util.number(p, "s", string.format("%s, point %d", w, i))
    util.number(p, "z", string.format("%s, point %d", w, i))
    if i > 1 then
      if not (p.s > pts[i - 1].s) then fail("%s: point %d: s = %g m is not greater than the previous %g m", w, i, p.s, pts[i - 1].s) end
      g[i - 1] = (p.z - pts[i - 1].z) / (p.s - pts[i - 1].s)
    end
  end
  local out, pos = {}, s0
  for i = 2, #pts - 1 do
    local dg = g[i] - g[i - 1]
    if dg ~= 0 then
      local R = util.number(pts[i], "radius", string.format("%s, point %d", w, i), { positive = true })
      local L = R * math.abs(dg)
      local start = pts[i].s - L / 2
      if start < pos - 1e-9 then
        fail("%s, point %d: its vertical curve (%g m long) overlaps the previous one or the start", w, i, L)
      end
      if start > pos then out[#out + 1] = { kind = "grade", length = start - pos } end
      out[#out + 1] = { kind = "curve", radius = R, grade = g[i] }
      pos = start + L
    end
  end
  if pts[#pts].s > pos then out[#out + 1] = { kind = "grade", length = pts[#pts].s - pos } end
  return out, g[1]
end

local function gauges_spec(list, where)
  local out = {}
  for i, e in ipairs(list) do
    if not (M.is_element(e) and e.kind == "gauge") then
      fail("%s: field 'gauges', element %d: expected a ferro.gauge{...}", where, i)
    end
    out[i] = { s = e.s, length = e.length, gauge = e.to }
  end
  return out
end

local TABLE_COLUMNS = { "s", "kappa", "cant", "kappav", "gauge" }

-- checks the columns of a recorded table; returns a copy
local function check_table(tab, where)
  local w = where .. ": field 'table'"
  if type(tab) ~= "table" then fail("%s: expected { s = {...}, kappa = {...}, cant = {...} }", w) end
  util.check_fields(tab, util.set(TABLE_COLUMNS), w)
  for _, c in ipairs { "s", "kappa" } do
    if type(tab[c]) ~= "table" then fail("%s: missing column '%s'", w, c) end
  end
  local n, out = #tab.s, {}
  if n < 2 then fail("%s: %d rows, at least 2 needed", w, n) end
  if n > core.limits().track_rows then fail("%s: %d rows, at most %d", w, n, core.limits().track_rows) end
  for _, c in ipairs(TABLE_COLUMNS) do
    local col = tab[c]
    if col ~= nil then
      if type(col) ~= "table" or #col ~= n then fail("%s: column '%s' must have %d rows like s", w, c, n) end
      out[c] = {}
      for i = 1, n do
        if not util.finite(col[i]) then fail("%s: column '%s', row %d: not a finite number", w, c, i) end
        out[c][i] = col[i]
      end
    end
  end
  for i = 2, n do
    if not (out.s[i] > out.s[i - 1]) then
      fail("%s: row %d: s = %g m is not greater than the row before (%g m)", w, i, out.s[i], out.s[i - 1])
    end
  end
  return out
end

-- reads a table file: '#' comments, an optional "# columns: s kappa cant ..." line (default
-- s kappa cant), rows of numbers separated by spaces, tabs or commas
local function read_table_file(path, where)
  local f, err = io.open(path, "r")
  if not f then fail("%s: field 'file': %s", where, err) end
  local cols, tab, line, rows, max_rows = { "s", "kappa", "cant" }, {}, 0, 0, core.limits().track_rows
  for l in f:lines() do
    line = line + 1
    local dir = l:match("^%s*#%s*columns:%s*(.-)%s*$")
    if dir then
      cols = {}
      for c in dir:gmatch("[^%s,]+") do
        if not util.set(TABLE_COLUMNS)[c] then f:close(); fail("%s: %s:%d: unknown column '%s'", where, path, line, c) end
        cols[#cols + 1] = c
      end
    elseif not l:find("^%s*#") and l:find("%S") then
      rows = rows + 1
      if rows > max_rows then f:close(); fail("%s: %s:%d: more than %d rows", where, path, line, max_rows) end
      local k = 0
      for x in l:gmatch("[^%s,]+") do
        k = k + 1
        local v = tonumber(x)
        if not v or not cols[k] then
          f:close()
          fail("%s: %s:%d: %s", where, path, line, v and ("more than " .. #cols .. " columns") or ("'" .. x .. "' is not a number"))
        end
        tab[cols[k]] = tab[cols[k]] or {}
        table.insert(tab[cols[k]], v)
      end
      if k < #cols then f:close(); fail("%s: %s:%d: %d columns, %d expected", where, path, line, k, #cols) end
    end
  end
  f:close()
  return tab
end

---------------------------------------------------------------- the track

local Track = {}
Track.__index = Track
Track.__name = "ferro.Track"

local TRACK_FIELDS = util.set { "gauge", "rail", "rail_right", "vertical", "profile", "gauges", "table", "file",
                                "smooth", "irregularities", "s0", "heading", "grade", "b0", "rail_changes",
                                "rail_support" }

-- rail_support = { mass = { lateral, vertical, roll inertia }, k = { ... }, c = { ... }, height = }:
-- a co-running mass under each wheel ("rail roll"): the rail head moves laterally, vertically and in
-- roll about a centre `height` below it, on spring-damper supports; the defaults are typical of a
-- ballasted track with 60E1 rails (effective co-moving rail masses and the 100-150 Hz rail modes
-- of the rail-on-pads models, e.g. Knothe & Grassie, VSD 22 (1993)): indicative, to be fitted
local RAIL_SUPPORT = { mass = { 120, 150, 8 }, k = { 50e6, 100e6, 5e6 }, c = { 80e3, 150e3, 5e3 }, height = 0.15 }
local function check_rail_support(t, where)
  if t == nil then return nil end
  if t == true then t = {} end
  local w = where .. ": rail_support"
  util.check_fields(t, util.set { "mass", "k", "c", "height" }, w)
  return { m = util.vector(t, "mass", 3, w, { positive = true, default = RAIL_SUPPORT.mass }),
           k = util.vector(t, "k", 3, w, { positive = true, default = RAIL_SUPPORT.k }),
           c = util.vector(t, "c", 3, w, { nonneg = true, default = RAIL_SUPPORT.c }),
           h = util.number(t, "height", w, { positive = true, default = RAIL_SUPPORT.height }) }
end

-- rail_changes = { { s = 200, length = 20, rail = ferro.profile.uic60{ incline = 1/20 } }, ... }: from
-- abscissa s the rail profile changes gradually (the contact zones of the two profiles blended)
-- into the new one over length metres; changes follow one another
local function check_rail_changes(list, where)
  if list == nil then return nil end
  if type(list) ~= "table" or #list == 0 then fail("%s: field 'rail_changes' must be a list of { s =, length =, rail = }", where) end
  local out, last = {}, -math.huge
  for i, c in ipairs(list) do
    local w = string.format("%s: rail_changes[%d]", where, i)
    util.check_fields(c, util.set { "s", "length", "rail" }, w)
    local s0 = util.number(c, "s", w)
    local len = util.number(c, "length", w, { positive = true })
    if not contact.is_profile(c.rail) or c.rail.kind ~= "rail" then fail("%s: field 'rail' must be a rail profile", w) end
    if s0 < last then fail("%s: field 's' = %g m starts before the previous change ends (%g m)", w, s0, last) end
    last = s0 + len
    out[i] = { s = s0, length = len, rail = c.rail }
  end
  return out
end

local default_rail
local function check_rail(t, key, where)
  local r = t[key]
  if r == nil then
    if key == "rail_right" then return nil end
    default_rail = default_rail or contact.profile.uic60 { incline = 1 / 40 }
    return default_rail
  end
  if not contact.is_profile(r) or r.kind ~= "rail" then fail("%s: field '%s' must be a rail profile (ferro.profile.uic60{...})", where, key) end
  return r
end

local function segment_list(t, where)
  local segs = {}
  for k in pairs(t) do
    if math.type(k) == "integer" and (k < 1 or k > #t) then fail("%s: the segments must form a list (index %d)", where, k) end
  end
  for i, e in ipairs(t) do
    if not M.is_element(e) then
      fail("%s: element %d of the segment list is not a segment (ferro.straight, ferro.transition, ferro.curve)", where, i)
    end
    if e.kind == "vertical" then fail("%s: element %d (%s) is a vertical element: put it in field 'vertical'", where, i, e.where) end
    if e.kind == "gauge" then fail("%s: element %d (%s) is a gauge change: put it in field 'gauges'", where, i, e.where) end
    segs[i] = e
  end
  return segs
end

local function segments_spec(segs)
  local out = {}
  for i, e in ipairs(segs) do
    local R = e.radius
    if R and math.abs(R) == math.huge then R = 0 end
    local cant = e.cant
    if cant == nil then   -- a transition without cant: that of the curve it leads to
      local nxt = segs[i + 1]
      cant = nxt and nxt.kind == "curve" and nxt.radius == e.radius and nxt.cant or 0
    end
    out[i] = { kind = e.kind, length = e.length, radius = R, cant = cant, shape = e.shape }
  end
  return out
end

-- the constructor's element behind an engine message "segment 3 ..." / "vertical element 2 ..."
local function locate(msg, segs, vert, gauges)
  local function at(list, k)
    local e = list and list[tonumber(k)]
    return e and e.where and (" [" .. e.where .. "]") or ""
  end
  local k = msg:match("segment (%d+)")
  if k then return msg .. at(segs, k) end
  k = msg:match("vertical element (%d+)")
  if k then return msg .. at(vert, k) end
  k = msg:match("gauge change (%d+)")
  if k then return msg .. at(gauges, k) end
  return msg
end

local function geometry_spec(t, where)
  local spec = { s0 = util.number(t, "s0", where, { default = 0 }), psi0 = util.number(t, "heading", where, { default = 0 }),
                 grade0 = util.number(t, "grade", where, { default = 0 }),
                 b0 = util.number(t, "b0", where, { default = B0, positive = true }) }
  local segs = segment_list(t, where)
  if (t.table ~= nil or t.file ~= nil) and #segs > 0 then
    fail("%s: give segments or a table (field 'table' or 'file'), not both", where)
  end
  if t.table ~= nil and t.file ~= nil then fail("%s: give field 'table' or field 'file', not both", where) end
  if t.vertical ~= nil and t.profile ~= nil then fail("%s: give field 'vertical' or field 'profile', not both", where) end
  if t.smooth ~= nil and t.table == nil and t.file == nil then fail("%s: field 'smooth' applies to tables only", where) end
  local desc = { segs = segs }
  if t.table ~= nil or t.file ~= nil then
    if t.vertical or t.profile or t.gauges then
      fail("%s: a table gives the vertical curvature and the gauge as columns (kappav, gauge)", where)
    end
    if t.file ~= nil and type(t.file) ~= "string" then fail("%s: field 'file' must be a file name", where) end
    spec.table = check_table(t.file and read_table_file(t.file, where) or t.table, where)
    spec.table.smooth = t.smooth and true or false
    return spec, desc
  end
  desc.unbounded = #segs == 0
  spec.segments = desc.unbounded and { { kind = "straight", length = 1 } } or segments_spec(segs)
  if t.vertical ~= nil then
    if type(t.vertical) ~= "table" then fail("%s: field 'vertical' must be a list of ferro.vertical{...}", where) end
    desc.vert = t.vertical
    spec.vertical = vertical_spec(t.vertical, spec.grade0, where)
  elseif t.profile ~= nil then
    if t.grade ~= nil then fail("%s: field 'grade' is given by the profile", where) end
    spec.vertical, spec.grade0 = profile_spec(t.profile, spec.s0, where)
  end
  if t.gauges ~= nil then
    if type(t.gauges) ~= "table" then fail("%s: field 'gauges' must be a list of ferro.gauge{...}", where) end
    desc.gauges = t.gauges
    spec.gauges = gauges_spec(t.gauges, where)
  end
  return spec, desc
end

-- ferro.track{ gauge = 1.435, rail = ferro.profile.uic60{ incline = 1/40 }, rail_right =,
--   [segments: ferro.straight / transition / curve ...], vertical = { ferro.vertical ... } | profile =
--   { {s =, z =, radius =} ... }, gauges = { ferro.gauge ... }, table = { s, kappa, cant, kappav,
--   gauge } | file = path, smooth, irregularities = ferro.irregularities.psd{...} | .file{...},
--   s0, heading, grade, b0 }
function M.new(t)
  local where = "ferro.track"
  t = t or {}
  if type(t) ~= "table" then fail("%s: expected a table of fields and segments", where) end
  local named = {}
  for k, v in pairs(t) do if math.type(k) ~= "integer" then named[k] = v end end
  util.check_fields(named, TRACK_FIELDS, where)
  local gauge = check_gauge(util.number(t, "gauge", where, { default = 1.435 }), where, "gauge")
  local rail, rail_right = check_rail(t, "rail", where), check_rail(t, "rail_right", where)
  local spec, desc = geometry_spec(t, where)
  spec.gauge = gauge
  local irr = t.irregularities
  if irr ~= nil then
    if not M.is_irregularities(irr) then
      fail("%s: field 'irregularities' must be ferro.irregularities.psd{...} or ferro.irregularities.file{...}", where)
    end
    local length = desc.unbounded and math.huge or nil
    if not length then
      if spec.table then length = spec.table.s[#spec.table.s] - spec.table.s[1]
      else length = 0; for _, s in ipairs(spec.segments) do length = length + s.length end end
    end
    local s0 = spec.table and spec.table.s[1] or spec.s0
    spec.irregularities = irr_spec(irr, s0, length, where)
  end
  local ok, h, warning = pcall(core.track, spec)
  if not ok then
    local msg = locate(tostring(h), desc.segs, desc.vert, desc.gauges)
    if irr and msg:find("^irregularities") then msg = msg .. " [" .. irr.where .. "]" end
    fail("%s: %s", where, msg)
  end
  local self = setmetatable({ _h = h, gauge = gauge, rail = rail, rail_right = rail_right, irregularities = irr,
                              unbounded = desc.unbounded, warnings = {},
                              rail_changes = check_rail_changes(t.rail_changes, where),
                              rail_support = check_rail_support(t.rail_support, where) }, Track)
  if warning then
    local w = locate(warning, desc.segs)
    self.warnings[1] = w
    io.stderr:write(origin(), ": ", where, ": ", w, "\n")
  end
  self._desc = M.describe_input(t, gauge, rail, rail_right)
  self._segments = not desc.unbounded and spec.segments or nil   -- as built (cant resolved)
  return self
end

function M.is_track(t) return getmetatable(t) == Track end

---------------------------------------------------------------- methods

-- everything at s: kappa, dkappa, cant, dcant, d2cant, phi, dphi, d2phi, kappav, dkappav, grade,
-- gauge, dgauge, psi (track.h feTrackPoint), plus X, Y (plane position) and z (elevation)
function Track:at(s)
  if not util.finite(s) then fail("track:at: expected an abscissa s in m") end
  local p = self._h:at(s)
  p.X, p.Y = self._h:xy(s)
  p.z = self._h:z(s)
  return p
end

-- geometric terms of a connection at s_c between arms r_ax and r_bx (track.h feTrackRel)
function Track:geometric(s_c, r_ax, r_bx)
  if not (util.finite(s_c) and util.finite(r_ax) and util.finite(r_bx)) then
    fail("track:geometric: expected s_c, r_ax, r_bx in m")
  end
  return self._h:geometric(s_c, r_ax, r_bx)
end

function Track:xy(s)
  if not util.finite(s) then fail("track:xy: expected an abscissa s in m, got %s", util.show(s)) end
  return self._h:xy(s)
end
function Track:z(s)
  if not util.finite(s) then fail("track:z: expected an abscissa s in m, got %s", util.show(s)) end
  return self._h:z(s)
end

-- irregularities at s: yl, yr, zl, zr, their d/ds, and align, level, cross, gauge [m] (zero if none)
function Track:irregularity(s)
  if not util.finite(s) then fail("track:irregularity: expected an abscissa s in m") end
  return self._h:irregularity(s)
end

-- writes the irregularities in the format ferro.irregularities.file reads;
-- opts: columns = "combined"|"rails", unit = "m"|"mm"
function Track:export_irregularities(path, opts)
  local where = "export_irregularities"
  if type(path) ~= "string" then fail("%s: expected a file name", where) end
  opts = opts or {}
  util.check_fields(opts, util.set { "columns", "unit" }, where)
  local columns, unit = opts.columns or "combined", opts.unit or "m"
  if columns ~= "combined" and columns ~= "rails" then fail("%s: columns must be \"combined\" or \"rails\"", where) end
  if unit ~= "m" and unit ~= "mm" then fail("%s: unit must be \"m\" or \"mm\"", where) end
  local ok, err = pcall(self._h.export_irregularities, self._h, path, columns, unit)
  if not ok then fail("%s", err) end
  return path
end

-- designed length [m] (math.huge for a track without segments: straight and level everywhere)
function Track:length()
  if self.unbounded then return math.huge end
  local i = self._h:info()
  return i.length
end

-- the engine's summary: s0, s1, length, b0, nseg, nvert, ngauge, nrow, npieces, irregularity
function Track:info() return self._h:info() end

-- plain data that rebuilds the track with M.from_spec (ferro.track_from_spec)
function Track:describe() return self._desc end

local function fmt_radius(R)
  if not R or R == 0 or math.abs(R) == math.huge then return "straight" end
  return string.format("R = %g m %s", math.abs(R), R > 0 and "left" or "right")
end

function Track:__tostring()
  local i = self._h:info()
  local out = {}
  local rail = self.rail:info().name
  if self.unbounded then
    out[1] = string.format("ferro.track: straight and level, gauge %g m, rail %s", self.gauge, rail)
  else
    out[1] = string.format("ferro.track: %.6g m (s %.6g to %.6g m), gauge %g m, rail %s", i.length, i.s0, i.s1,
                           self.gauge, rail)
  end
  local d = self._desc
  local s = d.s0 or 0
  for k, e in ipairs(self._segments or {}) do
    local what = e.kind == "straight" and "" or (e.kind == "transition" and "to " or "") .. fmt_radius(e.radius)
    if (e.cant or 0) ~= 0 then what = what .. string.format(", cant %g mm", 1e3 * e.cant) end
    if e.kind == "transition" then what = what .. " (" .. e.shape .. ")" end
    out[#out + 1] = string.format("  %2d %-10s %9.6g to %9.6g m%s", k, e.kind, s, s + e.length,
                                  what ~= "" and ("   " .. what) or "")
    s = s + e.length
  end
  if d.table or d.file then out[#out + 1] = string.format("  table of %d rows%s", i.nrow, d.file and (" from " .. d.file) or "") end
  if i.nvert > 0 then out[#out + 1] = string.format("  vertical: %d elements", i.nvert) end
  if i.ngauge > 0 then out[#out + 1] = string.format("  gauge changes: %d", i.ngauge) end
  local r = i.irregularity
  if r and r.kind == "psd" then
    local rms = {}
    for _, c in ipairs(CHANNELS) do rms[#rms + 1] = string.format("%s %.3g", c, 1e3 * math.sqrt(r.variance[c])) end
    out[#out + 1] = string.format("  irregularities: %s, seed %d, wavelengths %g-%g m, %.6g-%.6g m; rms [mm] %s",
      r.spectrum, r.seed, r.band[1], r.band[2], r.s0, r.s1, table.concat(rms, ", "))
  elseif r then
    out[#out + 1] = string.format("  irregularities: %s (%d samples, %.6g-%.6g m)", r.path, r.n, r.s0, r.s1)
  end
  return table.concat(out, "\n")
end

---------------------------------------------------------------- descriptions

local function element_data(e)
  local d = {}
  for k, v in pairs(e) do if k ~= "where" then d[k] = v end end
  return d
end

-- plain data of a track's input (what describe returns)
function M.describe_input(t, gauge, rail, rail_right)
  local d = { gauge = gauge, rail = rail:describe(), rail_right = rail_right and rail_right:describe(),
              s0 = t.s0, heading = t.heading, grade = t.grade, b0 = t.b0, smooth = t.smooth, file = t.file }
  if #t > 0 then
    d.segments = {}
    for i, e in ipairs(t) do d.segments[i] = element_data(e) end
  end
  for _, key in ipairs { "vertical", "gauges" } do
    if t[key] then
      d[key] = {}
      for i, e in ipairs(t[key]) do d[key][i] = element_data(e) end
    end
  end
  if t.profile then
    d.profile = {}
    for i, p in ipairs(t.profile) do d.profile[i] = { s = p.s, z = p.z, radius = p.radius } end
  end
  if t.table then d.table = check_table(t.table, "describe") end
  if t.irregularities then d.irregularities = t.irregularities:describe() end
  if t.rail_changes then
    d.rail_changes = {}
    for i, c in ipairs(t.rail_changes) do d.rail_changes[i] = { s = c.s, length = c.length, rail = c.rail:describe() } end
  end
  return d
end

-- a track from describe()'s data
function M.from_spec(d)
  if type(d) ~= "table" then fail("ferro.track_from_spec: expected the data of track:describe()") end
  local t = { gauge = d.gauge, s0 = d.s0, heading = d.heading, grade = d.grade, b0 = d.b0, smooth = d.smooth,
              file = d.file, table = d.table, profile = d.profile }
  t.rail = d.rail and contact.profile.from_spec(d.rail)
  t.rail_right = d.rail_right and contact.profile.from_spec(d.rail_right)
  if d.rail_changes then
    t.rail_changes = {}
    for i, c in ipairs(d.rail_changes) do
      t.rail_changes[i] = { s = c.s, length = c.length, rail = contact.profile.from_spec(c.rail) }
    end
  end
  for i, e in ipairs(d.segments or {}) do
    local f = element_data(e)
    f.kind = nil
    if e.kind == "straight" then f.radius, f.cant, f.shape = nil, nil, nil end
    if e.kind == "curve" then f.shape = nil end
    t[i] = M[e.kind](f)
  end
  for _, key in ipairs { "vertical", "gauges" } do
    if d[key] then
      t[key] = {}
      for i, e in ipairs(d[key]) do
        local f = element_data(e)
        f.kind = nil
        t[key][i] = M[e.kind](f)
      end
    end
  end
  local irr = d.irregularities
  if irr then
    local f = {}
    for k, v in pairs(irr) do if k ~= "kind" then f[k] = v end end
    t.irregularities = irregularities[irr.kind](f)
  end
  return M.new(t)
end

return M
