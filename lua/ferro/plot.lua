-- ferro.plot{...}: figures drawn by gnuplot from recorded CSV files, Lua arrays, x-y tables and
-- the contact patches of geo:solve, with limit lines, to the terminal (dumb) or to PNG, SVG and
-- text files. Data go to temporary files, gnuplot runs once on a command file; nothing stays.
local util = require "ferro.util"

local fail = util.fail
local plot = {}

local FIELDS = util.set { "file", "size", "title", "xlabel", "ylabel", "xrange", "yrange", "logx", "logy",
                          "grid", "key", "csv", "x", "y", "series", "limits", "patch", "gnuplot" }
local SERIES_FIELDS = util.set { "x", "y", "rows", "label", "style", "columns" }
local LIMIT_FIELDS = util.set { "x", "y", "label" }
local STYLES = util.set { "lines", "points", "linespoints", "steps", "dots" }
local PIXELS, CHARS = { 800, 600 }, { 79, 24 }     -- default sizes: image pixels, terminal characters
local MAX_PIXELS, MAX_CHARS = 20000, 1000

-- the gnuplot program: FERRO_GNUPLOT, else gnuplot on the PATH; nil and the reason when absent
function plot.gnuplot()
  local prog = os.getenv("FERRO_GNUPLOT") or "gnuplot"
  local p = io.popen(string.format("command -v %s 2>/dev/null", prog))
  local found = p and p:read("l")
  if p then p:close() end
  if not found or found == "" then
    return nil, string.format("gnuplot not found (%s; on Debian: apt-get install gnuplot-nox)", prog)
  end
  return found
end

local function quote(s) return "'" .. tostring(s):gsub("'", "''") .. "'" end   -- gnuplot string
local function shell_quote(s) return "'" .. tostring(s):gsub("'", "'\\''") .. "'" end

-- the terminal from the file's extension (nil: the screen, dumb) and the size
local function terminal(t)
  local ext = t.file and t.file:match("%.(%w+)$")
  ext = ext and ext:lower()
  if t.file ~= nil and not (ext == "png" or ext == "svg" or ext == "txt") then
    fail("ferro.plot: field 'file' must end in .png, .svg or .txt (a text plot), got %s", util.show(t.file))
  end
  local text = ext == nil or ext == "txt"
  local size = t.size and util.vector(t, "size", 2, "ferro.plot", { positive = true }) or (text and CHARS or PIXELS)
  local max = text and MAX_CHARS or MAX_PIXELS
  for i = 1, 2 do
    if size[i] ~= math.floor(size[i]) or size[i] < 10 or size[i] > max then
      fail("ferro.plot: field 'size[%d]' must be a whole number of %s from 10 to %d, got %s", i,
           text and "characters" or "pixels", max, tostring(size[i]))
    end
  end
  local w, h = math.tointeger(size[1]), math.tointeger(size[2])
  if ext == "png" then return string.format("pngcairo size %d,%d noenhanced", w, h), w, h, ext end
  if ext == "svg" then return string.format("svg size %d,%d noenhanced", w, h), w, h, ext end
  return string.format("dumb size %d,%d noenhanced", w, h), w, h, "txt"
end

---------------------------------------------------------------- data sources

-- the column of each name in a CSV header "time [s],s [m],1.y [m]": name -> index, unit
local function csv_columns(path)
  local f, err = io.open(path, "r")
  if not f then fail("ferro.plot: cannot read %s", err) end
  local head
  repeat head = f:read("l") until head == nil or head:sub(1, 1) ~= "#"   -- comment lines skipped
  f:close()
  if not head then fail("ferro.plot: '%s' is empty (expected a CSV header of channel names)", path) end
  local cols, order = {}, {}
  local i = 0
  for cell in (head .. ","):gmatch("([^,]*),") do
    i = i + 1
    local name, unit = cell:match("^%s*(.-)%s*%[(.*)%]%s*$")
    name = name or cell:match("^%s*(.-)%s*$")
    cols[name] = { index = i, unit = unit }
    order[#order + 1] = name
  end
  return cols, order
end

local function column(cols, order, name, path)
  local c = cols[name]
  if not c then
    fail("ferro.plot: '%s' has no column '%s' (it has: %s)", path, name, table.concat(order, ", "))
  end
  return c
end

-- csv = "a.csv" | { "a.csv", { file = "b.csv", label = "run b" } }: one curve per file and channel
local function csv_curves(t, curves, units)
  local list = type(t.csv) == "string" and { t.csv } or t.csv
  if type(list) ~= "table" then fail("ferro.plot: field 'csv' must be a file name or a list of them") end
  local ys = type(t.y) == "string" and { t.y } or t.y
  if type(ys) ~= "table" or #ys == 0 then
    fail("ferro.plot: field 'y' must name the channels to plot (a name or a list of names) with 'csv'")
  end
  local xname = t.x == nil and "time" or t.x
  if type(xname) ~= "string" then fail("ferro.plot: field 'x' must be a channel name with 'csv' (\"time\" or \"s\")") end
  for _, item in ipairs(list) do
    local path, label = item, nil
    if type(item) == "table" then
      util.check_fields(item, util.set { "file", "label" }, "ferro.plot: csv")
      path, label = item.file, item.label
    end
    if type(path) ~= "string" then fail("ferro.plot: csv: expected a file name, got %s", type(path)) end
    local cols, order = csv_columns(path)
    local cx = column(cols, order, xname, path)
    units.x[#units.x + 1] = xname .. (cx.unit and (" [" .. cx.unit .. "]") or "")
    for _, y in ipairs(ys) do
      if type(y) ~= "string" then fail("ferro.plot: field 'y' must hold channel names") end
      local cy = column(cols, order, y, path)
      units.y[#units.y + 1] = y .. (cy.unit and (" [" .. cy.unit .. "]") or "")
      local name = (label or path:match("([^/]*)$")) .. (#ys > 1 and (": " .. y) or "")
      if #list == 1 and not label then name = y end
      curves[#curves + 1] = { file = path, using = string.format("%d:%d", cx.index, cy.index), label = name,
                              style = "lines" }
    end
  end
end

local function number_at(v, i, where)
  local x = v[i]
  if type(x) ~= "number" then
    fail("ferro.plot: %s[%s] must be a number, got %s", where, type(i) == "string" and string.format("%q", i) or tostring(i), type(x))
  end
  return x
end

-- series = { { x = {...}, y = {...} } | { rows = { {x, y, ...}, ... }, columns = { 1, 3 } }
--            | { rows = { { speed = 10, damping = 0.1 }, ... }, columns = { "speed", "damping" } } }
local function series_points(s, k)
  local where = string.format("series[%d]", k)
  if s.rows ~= nil then
    if type(s.rows) ~= "table" then fail("ferro.plot: %s: field 'rows' must be a list of rows { x, y, ... }", where) end
    local cx, cy = 1, 2
    if s.columns ~= nil then   -- two positions { 2, 3 } or two keys of record rows { "speed", "damping" }
      local c = s.columns
      local function ok(k) return math.type(k) == "integer" and k >= 1 or type(k) == "string" end
      if type(c) ~= "table" or #c ~= 2 or not ok(c[1]) or not ok(c[2]) then
        fail("ferro.plot: %s: field 'columns' must be two column numbers { 1, 2 } or two keys { \"x\", \"y\" }", where)
      end
      cx, cy = c[1], c[2]
    end
    local out = {}
    for i = 1, #s.rows do
      local r = s.rows[i]
      if type(r) ~= "table" then fail("ferro.plot: %s: rows[%d] must be a table of numbers", where, i) end
      out[i] = { number_at(r, cx, where .. ".rows[" .. i .. "]"), number_at(r, cy, where .. ".rows[" .. i .. "]") }
    end
    return out
  end
  local x, y = s.x, s.y
  if x == nil or y == nil then fail("ferro.plot: %s needs 'x' and 'y' (arrays of numbers) or 'rows'", where) end
  local n = #y
  if #x ~= n then fail("ferro.plot: %s: 'x' has %d values and 'y' %d: they must have the same length", where, #x, n) end
  local out = {}
  for i = 1, n do out[i] = { number_at(x, i, where .. ".x"), number_at(y, i, where .. ".y") } end
  return out
end

local function series_curves(t, curves)
  if type(t.series) ~= "table" then fail("ferro.plot: field 'series' must be a list of { x = {...}, y = {...} }") end
  local list = (t.series.x or t.series.rows) and { t.series } or t.series
  for k, s in ipairs(list) do
    if type(s) ~= "table" then fail("ferro.plot: series[%d] must be a table { x = {...}, y = {...} }", k) end
    util.check_fields(s, SERIES_FIELDS, string.format("ferro.plot: series[%d]", k))
    if s.style ~= nil and not STYLES[s.style] then
      fail("ferro.plot: series[%d]: field 'style' must be lines, points, linespoints, steps or dots, got %s", k,
           util.show(s.style))
    end
    curves[#curves + 1] = { points = series_points(s, k), label = s.label and tostring(s.label) or ("series " .. k),
                            style = s.style or "lines" }
  end
end

-- limits = { { y = 0.8, label = "Nadal" }, { x = 120 } }: lines across the whole figure
local function read_limits(t)
  if t.limits == nil then return {} end
  if type(t.limits) ~= "table" then fail("ferro.plot: field 'limits' must be a list of { y = value, label = text }") end
  local list = (t.limits.x or t.limits.y) and { t.limits } or t.limits
  local out = {}
  for k, l in ipairs(list) do
    local where = string.format("ferro.plot: limits[%d]", k)
    util.check_fields(l, LIMIT_FIELDS, where)
    if (l.x == nil) == (l.y == nil) then fail("%s: give either 'x' (a vertical line) or 'y' (a horizontal one)", where) end
    local axis = l.x ~= nil and "x" or "y"
    out[k] = { axis = axis, value = util.number(l, axis, where), label = l.label and tostring(l.label) }
  end
  return out
end

-- the patches of geo:solve results: one ellipse per contact zone, a longitudinal and b lateral
-- semi-axis, centred at the zone's lateral position on the rail head (u_rail) [mm]
local ELLIPSE_POINTS = 73
local function patch_curves(t, panels)
  local list = t.patch.left and { t.patch } or t.patch
  if type(list) ~= "table" or #list == 0 then
    fail("ferro.plot: field 'patch' must be a result of geo:solve (or a list of them)")
  end
  for _, side in ipairs { "left", "right" } do
    local curves = {}
    for k, r in ipairs(list) do
      local wheel = type(r) == "table" and r[side]
      if type(wheel) ~= "table" then fail("ferro.plot: patch[%d] is not a result of geo:solve (no '%s' wheel)", k, side) end
      for z, p in ipairs(wheel) do
        local a, b, u = p.a, p.b, p.u_rail
        if not (util.finite(a) and util.finite(b) and util.finite(u)) then
          fail("ferro.plot: patch[%d].%s[%d]: a, b and u_rail must be numbers", k, side, z)
        end
        local pts = {}
        for i = 0, ELLIPSE_POINTS - 1 do
          local th = 2 * math.pi * i / (ELLIPSE_POINTS - 1)
          pts[#pts + 1] = { 1e3 * b * math.sin(th) + 1e3 * u, 1e3 * a * math.cos(th) }
        end
        local label = #list > 1 and string.format("y = %.4g mm", 1e3 * (r.y or 0)) or "zone"
        curves[#curves + 1] = { points = pts, label = string.format("%s, zone %d", label, z), style = "lines" }
      end
    end
    panels[#panels + 1] = { curves = curves, title = side .. " wheel", xlabel = "lateral position on the rail head [mm]",
                            ylabel = "longitudinal [mm]", square = true }
  end
end

---------------------------------------------------------------- the gnuplot script

local function write_points(path, pts)
  local f, err = io.open(path, "w")
  if not f then fail("ferro.plot: cannot write a data file: %s", err) end
  local buf = {}
  for i, p in ipairs(pts) do buf[i] = string.format("%.17g %.17g", p[1], p[2]) end
  local ok, werr = f:write(table.concat(buf, "\n"), "\n")
  f:close()
  if not ok then fail("ferro.plot: writing '%s' failed: %s", path, werr) end
end

-- the plot command of one panel (data files written beside `base`)
local function plot_command(panel, limits, base, files)
  local parts = {}
  for _, c in ipairs(panel.curves) do
    local spec
    if c.file then
      spec = string.format("%s using %s", quote(c.file), c.using)
    else
      local path = string.format("%s.%d.dat", base, #files + 1)
      files[#files + 1] = path
      write_points(path, c.points)
      spec = string.format("%s using 1:2", quote(path))
    end
    parts[#parts + 1] = string.format("%s with %s title %s", spec, c.style, quote(c.label))
  end
  for _, l in ipairs(limits) do
    if l.axis == "y" then
      parts[#parts + 1] = string.format("%.17g with lines dashtype 2 linewidth 1.5 title %s", l.value,
                                        quote(l.label or string.format("y = %g", l.value)))
    end
  end
  return "plot " .. table.concat(parts, ", \\\n     ")
end

local function panel_settings(out, panel, t, limits)
  local function range(key)
    if t[key] == nil then return "" end
    local r = util.vector(t, key, 2, "ferro.plot")
    return string.format("set %s [%.17g:%.17g]", key, r[1], r[2])
  end
  out[#out + 1] = "unset arrow"
  out[#out + 1] = panel.title and ("set title " .. quote(panel.title)) or "unset title"
  out[#out + 1] = "set xlabel " .. quote(panel.xlabel or "")
  out[#out + 1] = "set ylabel " .. quote(panel.ylabel or "")
  out[#out + 1] = range("xrange")
  out[#out + 1] = range("yrange")
  if panel.square then out[#out + 1] = "set size ratio -1" end
  for _, l in ipairs(limits) do
    if l.axis == "x" then
      out[#out + 1] = string.format("set arrow from %.17g, graph 0 to %.17g, graph 1 nohead dashtype 2", l.value, l.value)
      if l.label then
        out[#out + 1] = string.format("set label %s at %.17g, graph 0.95 right offset -0.5,0", quote(l.label), l.value)
      end
    end
  end
end

local function run_gnuplot(prog, script, base)
  local gp = base .. ".gp"
  local f, err = io.open(gp, "w")
  if not f then fail("ferro.plot: cannot write the gnuplot script: %s", err) end
  f:write(script)
  f:close()
  local p = io.popen(string.format("%s %s 2>&1", shell_quote(prog), shell_quote(gp)))
  local output = p:read("a")
  local ok = p:close()
  os.remove(gp)
  return ok, output
end

-- axis label: the one name when all curves share it, else the unit when they share that
local function common_label(list)
  if #list == 0 then return nil end
  local first, unit = list[1], list[1]:match("%[(.*)%]$")
  local same, same_unit = true, true
  for _, s in ipairs(list) do
    same = same and s == first
    same_unit = same_unit and s:match("%[(.*)%]$") == unit
  end
  if same then return first end
  if same_unit and unit then return "[" .. unit .. "]" end
  return nil
end

---------------------------------------------------------------- ferro objects

local function class_of(v)
  local mt = (type(v) == "table" or type(v) == "userdata") and getmetatable(v)
  return type(mt) == "table" and rawget(mt, "__name") or nil
end

local function choice(value, allowed, default, what)
  if value == nil then return default end
  for _, a in ipairs(allowed) do if value == a then return value end end
  fail("ferro.plot: field '%s' with %s must be %s, got %s", what[1], what[2], table.concat(allowed, " or "), util.show(value))
end

-- a ferro.Series: its values against time (x = "time", the default) or distance (x = "s")
local function series_object(s, t, k, units)
  local x = choice(t.x, { "time", "s", "distance" }, "time", { "x", "a series" })
  local xs = x == "time" and s:times() or s:distances()
  if not xs then fail("ferro.plot: series %d ('%s') has no %s column", k, s.name, x == "time" and "time" or "distance (s)") end
  units.x[#units.x + 1] = x == "time" and "time [s]" or "distance [m]"
  units.y[#units.y + 1] = (s.unit and s.unit ~= "") and string.format("%s [%s]", s.name, s.unit) or s.name
  return { x = xs, y = s:values(), label = s.name }
end

-- a ferro.RootLocus: every oscillatory mode at each speed (points) and the least-damped one (a line);
-- x = "speed" (default) or "freq", y = "damping" (default) or "re"; the stability limit at 0
local function locus_object(rl, t, units, limits)
  local x = choice(t.x, { "speed", "freq" }, "speed", { "x", "a root locus" })
  local y = choice(t.y, { "damping", "re" }, "damping", { "y", "a root locus" })
  local all, least = {}, {}
  for _, p in ipairs(rl) do
    for _, m in ipairs(p.modes or {}) do
      if m.freq >= rl.fmin then all[#all + 1] = { x == "speed" and p.speed or m.freq, m[y] } end
    end
    if p.least then least[#least + 1] = { x == "speed" and p.speed or p.least.freq, p.least[y] } end
  end
  units.x[#units.x + 1] = x == "speed" and "speed [m/s]" or "frequency [Hz]"
  units.y[#units.y + 1] = y == "damping" and "damping ratio [-]" or "real part of the eigenvalue [1/s]"
  limits[#limits + 1] = { axis = "y", value = 0, label = "stability limit" }
  if #least == 0 then fail("ferro.plot: the root locus has no oscillatory mode to draw") end
  return { { points = all, label = "modes of frequency >= " .. rl.fmin .. " Hz", style = "points" },
           { points = least, label = "least damped", style = "linespoints" } }
end

-- a ferro.Bifurcation: the amplitude (y = "amp", default) or rms of each channel against the speed,
-- the collapse speed and threshold as limit lines
local function bifurcation_object(d, t, units, limits)
  local y = choice(t.y, { "amp", "rms" }, "amp", { "y", "a bifurcation diagram" })
  if t.x ~= nil and t.x ~= "speed" then fail("ferro.plot: a bifurcation diagram is drawn against the speed (x = \"speed\")") end
  local out = {}
  for j, c in ipairs(d.channels) do
    local pts = {}
    for i = 1, #d.speed do pts[i] = { d.speed[i], d[y][j][i] } end
    out[j] = { points = pts, label = c, style = "linespoints" }
  end
  units.x[#units.x + 1] = "speed [m/s]"
  units.y[#units.y + 1] = y == "amp" and "limit-cycle amplitude (half peak to peak)" or "rms"
  if d.collapse then limits[#limits + 1] = { axis = "x", value = d.collapse, label = string.format("collapse %.4g m/s", d.collapse) } end
  if d.threshold and y == "amp" then limits[#limits + 1] = { axis = "y", value = d.threshold, label = "threshold" } end
  return out
end

local OBJECTS = { ["ferro.Series"] = true, ["ferro.RootLocus"] = true, ["ferro.Bifurcation"] = true }

-- ferro.plot{ obj1, obj2, ..., file = } and series = { ferro.Series, ... }: the objects become curves;
-- t is copied without them (x and y, which name axes for objects, are dropped)
local function from_objects(t)
  local objs = {}
  for i = 1, #t do objs[i] = t[i] end
  local list = t.series
  if list ~= nil and class_of(list) == "ferro.Series" then list = { list } end
  local plain = {}
  if type(list) == "table" and not list.x and not list.rows then
    for _, s in ipairs(list) do
      if class_of(s) == "ferro.Series" then objs[#objs + 1] = s else plain[#plain + 1] = s end
    end
  end
  if #objs == 0 then return t, {}, nil end
  if t.csv ~= nil or t.patch ~= nil then
    fail("ferro.plot: series, root loci and bifurcation diagrams draw a figure of their own: no 'csv' or 'patch' with them")
  end
  local c = {}
  for k, v in pairs(t) do if type(k) == "string" then c[k] = v end end
  c.series, c.x, c.y = nil, nil, nil
  local curves, units, extra = {}, { x = {}, y = {} }, {}
  for k, o in ipairs(objs) do
    local cls = class_of(o)
    if not OBJECTS[cls] then
      fail("ferro.plot: item %d must be a series, a root locus (ferro.root_locus) or a bifurcation diagram, got %s", k,
           cls or type(o))
    end
    if cls == "ferro.Series" then
      local sc = series_object(o, t, k, units)
      plain[#plain + 1] = sc
    else
      local made = cls == "ferro.RootLocus" and locus_object(o, t, units, extra) or bifurcation_object(o, t, units, extra)
      for _, cv in ipairs(made) do curves[#curves + 1] = cv end
    end
  end
  if #plain > 0 then c.series = plain end
  c.xlabel = c.xlabel or common_label(units.x)
  c.ylabel = c.ylabel or common_label(units.y)
  return c, extra, curves
end

-- ferro.plot{ csv = ..., x =, y =, series = ..., patch = ..., limits = ..., file =, size =, title = }
-- Returns the file name (an image or text file), or nothing after drawing on the terminal.
function plot.plot(t)
  if type(t) ~= "table" then fail("ferro.plot: expected a table of fields, got %s", type(t)) end
  local extra_limits, object_curves
  t, extra_limits, object_curves = from_objects(t)
  util.check_fields(t, FIELDS, "ferro.plot")
  if t.csv == nil and t.series == nil and t.patch == nil and not object_curves then
    fail("ferro.plot: give the data: 'csv' (recorded files) with 'y' (channels), 'series' (arrays or rows) or 'patch' (geo:solve)")
  end
  if t.patch ~= nil and (t.csv ~= nil or t.series ~= nil) then fail("ferro.plot: 'patch' draws a figure of its own: no 'csv' or 'series' with it") end
  for _, k in ipairs { "title", "xlabel", "ylabel" } do
    if t[k] ~= nil and type(t[k]) ~= "string" then fail("ferro.plot: field '%s' must be a string", k) end
  end
  local term, w, h, kind = terminal(t)
  local limits = read_limits(t)
  for _, l in ipairs(extra_limits) do limits[#limits + 1] = l end
  local panels = {}
  if t.patch ~= nil then
    patch_curves(t, panels)
  else
    local curves, units = {}, { x = {}, y = {} }
    if t.csv ~= nil then csv_curves(t, curves, units) end
    if t.series ~= nil then series_curves(t, curves) end
    for _, cv in ipairs(object_curves or {}) do curves[#curves + 1] = cv end
    panels[1] = { curves = curves, title = t.title, xlabel = t.xlabel or common_label(units.x),
                  ylabel = t.ylabel or common_label(units.y) }
  end
  local prog, why = plot.gnuplot()
  if not prog then fail("ferro.plot: %s", why) end
  local base = os.tmpname()
  local out = { "set terminal " .. term, t.file and ("set output " .. quote(t.file)) or "set output",
                "set datafile separator whitespace", "set datafile commentschars '#'" }
  if t.csv then out[#out] = "set datafile separator ','" end
  if t.grid ~= false then out[#out + 1] = "set grid" end
  if t.key == false then out[#out + 1] = "unset key" else out[#out + 1] = "set key noautotitle" end
  if t.logx then out[#out + 1] = "set logscale x" end
  if t.logy then out[#out + 1] = "set logscale y" end
  if #panels > 1 then out[#out + 1] = string.format("set multiplot layout 1,%d title %s", #panels, quote(t.title or "")) end
  if t.gnuplot ~= nil then   -- extra gnuplot commands, given as they are
    if type(t.gnuplot) ~= "string" then fail("ferro.plot: field 'gnuplot' must be a string of gnuplot commands") end
    out[#out + 1] = t.gnuplot
  end
  local files = {}
  for _, panel in ipairs(panels) do
    panel_settings(out, panel, t, limits)
    out[#out + 1] = plot_command(panel, limits, base, files)
  end
  if #panels > 1 then out[#out + 1] = "unset multiplot" end
  local ok, output = run_gnuplot(prog, table.concat(out, "\n") .. "\n", base)
  for _, f in ipairs(files) do os.remove(f) end
  os.remove(base)
  if not ok then
    fail("ferro.plot: gnuplot failed: %s", (output:gsub("%s+$", "")))
  end
  if not t.file then
    io.stdout:write(output)
    io.stdout:flush()
    return
  end
  return t.file, w, h, kind
end

-- Nadal's limit of Y/Q for flange climbing at contact angle `angle` [rad] and friction mu:
-- (tan angle - mu) / (1 + mu tan angle)
function plot.nadal(angle, mu)
  if not util.finite(angle) or angle <= 0 or angle >= math.pi / 2 then
    fail("ferro.plot.nadal: the flange angle must be in (0, pi/2) rad, got %s", tostring(angle))
  end
  if not util.finite(mu) or mu < 0 then fail("ferro.plot.nadal: mu must be a number >= 0, got %s", tostring(mu)) end
  local tg = math.tan(angle)
  return (tg - mu) / (1 + mu * tg)
end

-- flange limits of a contact geometry (ferro.contact_geometry): for each wheel the lateral
-- displacement of the wheelset at which its contact angle is largest (the flange's steepest point,
-- where flange contact is full), as limit lines for ferro.plot{ limits = }, and that angle [rad]
function plot.flange_limits(geo)
  if type(geo) ~= "table" or type(geo.table) ~= "function" then
    fail("ferro.plot.flange_limits: expected a ferro.contact_geometry")
  end
  local t = geo:table()
  local out, angles = {}, {}
  for _, side in ipairs { { "left", 1 }, { "right", -1 } } do
    local delta, best, at = t["delta_" .. side[1]], -1, nil
    for i = 1, #t.y do
      if t.y[i] * side[2] > 0 and math.abs(delta[i]) > best then best, at = math.abs(delta[i]), t.y[i] end
    end
    if not at then fail("ferro.plot.flange_limits: the contact tables do not reach the %s flange", side[1]) end
    out[#out + 1] = { y = at, label = string.format("flange contact %s (%.3g mm, %.1f deg)", side[1], 1e3 * at, math.deg(best)) }
    angles[#angles + 1] = best
  end
  return out, angles[1], angles[2]
end

-- ferro.plot{...} calls plot.plot (not as a tail call, so that errors name the caller's line)
return setmetatable(plot, { __name = "ferro.plot", __call = function(_, t)
  local file, w, h, kind = plot.plot(t)
  return file, w, h, kind
end })
