-- ferro.plot: each kind of figure (histories from recorded CSV files, several runs with limit lines,
-- x-y tables of points, the contact patches of geo:solve, a geometry export) rendered to PNG, SVG
-- and text, each checked to be a valid image of the size asked (the PNG IHDR chunk, the SVG root's
-- width and height, the text's lines and columns). Skipped with its reason where gnuplot is absent.
local T = {}

local function need_gnuplot(t)
  local prog, why = ferro.plot.gnuplot()
  if not prog then t.skip(why) end
end

local function read(path)
  local f = io.open(path, "rb")
  if not f then return nil end
  local s = f:read("a")
  f:close()
  return s
end

-- width and height of a PNG from its IHDR chunk (nil if it is not a PNG)
local function png_size(path)
  local s = read(path)
  if not s or #s < 33 or s:sub(1, 8) ~= "\137PNG\r\n\26\n" or s:sub(13, 16) ~= "IHDR" then return nil end
  return string.unpack(">I4I4", s, 17)
end

local function svg_size(path)
  local s = read(path)
  if not s then return nil end
  local root = s:match("<svg(.-)>")
  if not root or not s:find("</svg>%s*$") then return nil end
  return tonumber(root:match('width="(%d+)"')), tonumber(root:match('height="(%d+)"')), s
end

-- a recording: the mass-spring oscillator (period 2 pi sqrt(m/k)) at 20 m/s
local function record(t, file, z0)
  local v = ferro.vehicle { name = "osc", gravity = 0 }
  local body = v:carbody { mass = 1000, inertia = { 1, 1, 1 }, h = 1 }
  v:connect(v.track, body, ferro.spring { k = { 0, 0, 1e6 }, c = { 0, 0, 2e3 } })
  local sim = ferro.simulation { vehicle = v, speed = 20, dt = 1e-4 }
  sim:set { ["1.z"] = z0 }
  sim:record { file = file, rate = 1000, channels = { "1.z", "1.dz" } }
  sim:run { time = 0.5 }
  sim:close()
  return file
end

function T.history_png(t)
  need_gnuplot(t)
  local csv = record(t, t.tmpdir .. "/plot_a.csv", 0.01)
  local png = t.tmpdir .. "/plot_history.png"
  os.remove(png)
  local file, w, h = ferro.plot { csv = csv, x = "time", y = "1.z", file = png, size = { 640, 480 }, title = "free oscillation" }
  t.equal(file, png, "returns the file name")
  t.check(w == 640 and h == 480, "and the size asked")
  local pw, ph = png_size(png)
  t.check(pw == 640 and ph == 480, string.format("a PNG of 640 x 480 (IHDR says %s x %s)", tostring(pw), tostring(ph)))
  t.check(#read(png) > 2000, "with something drawn in it")
end

function T.runs_with_limits_svg(t)
  need_gnuplot(t)
  local a = record(t, t.tmpdir .. "/plot_a.csv", 0.01)
  local b = record(t, t.tmpdir .. "/plot_b.csv", 0.005)
  local svg = t.tmpdir .. "/plot_runs.svg"
  local nadal = ferro.plot.nadal(math.rad(70), 0.36)
  t.near(nadal, (math.tan(math.rad(70)) - 0.36) / (1 + 0.36 * math.tan(math.rad(70))), 1e-15, "Nadal's limit")
  ferro.plot { csv = { { file = a, label = "10 mm" }, { file = b, label = "5 mm" } }, x = "s", y = { "1.z" },
               limits = { { y = 0.008, label = "limit" }, { y = -0.008 }, { x = 5, label = "5 m" } },
               file = svg, size = { 900, 500 } }
  local w, h, text = svg_size(svg)
  t.check(w == 900 and h == 500, string.format("an SVG of 900 x 500 (root says %s x %s)", tostring(w), tostring(h)))
  t.check(text:find("10 mm", 1, true) and text:find("5 mm", 1, true), "both runs in the legend")
  t.check(text:find("limit", 1, true) and text:find("5 m", 1, true), "the limit lines labelled")
end

function T.xy_table_and_text(t)
  need_gnuplot(t)
  -- a root locus handed as rows { speed, real part, imaginary part }: the poles of a damped
  -- oscillator -zeta w +- i w sqrt(1 - zeta^2) for zeta from 0 to 0.9
  local rows = {}
  for i = 0, 9 do
    local zeta, w = i / 10, 2 * math.pi
    rows[#rows + 1] = { i, -zeta * w, w * math.sqrt(1 - zeta * zeta) }
  end
  local png = t.tmpdir .. "/plot_locus.png"
  ferro.plot { series = { rows = rows, columns = { 2, 3 }, style = "points", label = "poles" },
               xlabel = "real part [1/s]", ylabel = "imaginary part [rad/s]", file = png, size = { 500, 500 } }
  local w, h = png_size(png)
  t.check(w == 500 and h == 500, "a root locus as a PNG of 500 x 500")
  -- a bifurcation diagram handed as records, columns named by key
  local records = {}
  for i = 1, 20 do records[i] = { speed = 40 + i, amplitude = i > 10 and 0.001 * math.sqrt(i - 10) or 0 } end
  local svg = t.tmpdir .. "/plot_bifurcation.svg"
  ferro.plot { series = { rows = records, columns = { "speed", "amplitude" }, style = "linespoints", label = "limit cycle" },
               file = svg, size = { 700, 400 } }
  local sw, sh_ = svg_size(svg)
  t.check(sw == 700 and sh_ == 400, "a bifurcation diagram from records as an SVG of 700 x 400")
  t.check_error(function() ferro.plot { series = { rows = records, columns = { "speed", "nope" } }, file = svg } end,
                "rows%[1%]%[\"nope\"%] must be a number, got nil")
  local txt = t.tmpdir .. "/plot_locus.txt"
  local x, y = {}, {}
  for i = 1, 50 do x[i] = i / 10; y[i] = math.sin(x[i]) end
  ferro.plot { series = { { x = x, y = y, label = "sin" } }, file = txt, size = { 60, 20 } }
  local lines, widest = 0, 0
  for l in io.lines(txt) do
    if l:find("%S") or lines > 0 then lines = lines + 1 end
    widest = math.max(widest, #l:gsub("\f", ""))
  end
  t.check(lines >= 18 and lines <= 20 and widest <= 60, string.format("a text plot of 60 x 20 characters (%d lines, widest %d)", lines, widest))
  t.check(read(txt):find("*", 1, true), "with the curve drawn")
  -- without a file: the text plot on the terminal (stdout), as at the prompt
  local ferro_bin = os.getenv("FERRO") or "./ferro"
  local p = io.popen(ferro_bin .. [[ -e 'ferro.plot{ series = { x = { 0, 1, 2 }, y = { 0, 1, 4 }, label = "sq" }, size = { 50, 15 } }' 2>&1]])
  local out = p:read("a")
  p:close()
  local n = 0
  for _ in out:gmatch("\n") do n = n + 1 end
  t.check(n >= 14 and n <= 15 and out:find("sq", 1, true), "a text plot of 15 lines on stdout without 'file'")
end

function T.contact_patches(t)
  need_gnuplot(t)
  local geo = ferro.contact_geometry { wheel = ferro.profile.s1002(), rail = ferro.profile.uic60 { incline = 1 / 40 }, gauge = 1.435 }
  local r = geo:solve { y = { 0, 0.004, 0.007 }, load = 60e3, speed = 20 }
  local svg = t.tmpdir .. "/plot_patch.svg"
  ferro.plot { patch = r, file = svg, size = { 1000, 450 }, title = "contact patches" }
  local w, h, text = svg_size(svg)
  t.check(w == 1000 and h == 450, "the patches as an SVG of 1000 x 450")
  t.check(text:find("left wheel", 1, true) and text:find("right wheel", 1, true), "a panel per wheel")
  t.check(text:find("y = 4 mm, zone 1", 1, true), "each patch labelled with its displacement")
  -- flange limits from the tables: full flange contact where the contact angle is steepest, the
  -- S1002 flange's 70 degrees (EN 13715), symmetric for a symmetric wheelset on its track
  local limits, left, right = ferro.plot.flange_limits(geo)
  t.near(math.deg(left), 70, 1, string.format("left flange angle %.2f deg, the S1002's 70", math.deg(left)))
  t.near(math.deg(right), 70, 1, "and the right one")
  t.check(limits[1].y > 0.004 and limits[1].y < 0.009, string.format("left flange contact at y = %.4g mm", 1e3 * limits[1].y))
  t.near(limits[2].y, -limits[1].y, 1e-4, "the right one mirrored")
  -- the contact tables exported by geo:export, drawn as a table of columns
  local csv = geo:export(t.tmpdir .. "/plot_geo.csv")
  local png = t.tmpdir .. "/plot_geo.png"
  ferro.plot { csv = csv, x = "y", y = { "dr" }, file = png, size = { 640, 400 }, limits = {
    { x = 1e3 * limits[1].y, label = "flange left" }, { x = 1e3 * limits[2].y, label = "flange right" } } }
  local pw, ph = png_size(png)
  t.check(pw == 640 and ph == 400, "the rolling radius difference of the export as a PNG of 640 x 400")
end

function T.bad_input(t)
  t.check_error(function() ferro.plot { series = { x = { 1 }, y = { 1, 2 } }, file = "x.png" } end, "same length")
  t.check_error(function() ferro.plot { csv = "x.csv", file = "x.png" } end, "field 'y'")
  t.check_error(function() ferro.plot { series = { x = { 1 }, y = { 1 } }, file = "x.jpg" } end, "%.png, %.svg or %.txt")
  t.check_error(function() ferro.plot { series = { x = { 1 }, y = { 1 } }, size = { 5, 5 } } end, "size%[1%]")
  t.check_error(function() ferro.plot { serie = {} } end, "unknown field 'serie'")
  t.check_error(function() ferro.plot { limits = { { y = 1 } }, series = { x = { 1 }, y = { 1 } }, patch = {} } end, "patch")
  need_gnuplot(t)
  local csv = record(t, t.tmpdir .. "/plot_a.csv", 0.01)
  t.check_error(function() ferro.plot { csv = csv, y = "1.q", file = t.tmpdir .. "/x.png" } end, "has no column '1.q' %(it has: time, s, 1.z, 1.dz%)")
end

-- ferro objects handed to ferro.plot as they are: series (against time or distance), a root locus
-- (damping ratio or real part against speed or frequency) and a bifurcation diagram, of a mass on a
-- spring and damper (one mode at sqrt(k/m)/2pi = 5.03 Hz, damping ratio c / (2 sqrt(k m)) = 0.0316)
function T.objects(t)
  need_gnuplot(t)
  local v = ferro.vehicle { name = "osc", gravity = 0 }
  local body = v:carbody { mass = 1000, inertia = { 1, 1, 1 }, h = 1 }
  v:connect(v.track, body, ferro.spring { k = { 0, 0, 1e6 }, c = { 0, 0, 2e3 } })
  local sim = ferro.simulation { vehicle = v, speed = 20, dt = 1e-4 }
  sim:set { ["1.z"] = 0.01 }
  sim:record { file = t.tmpdir .. "/plot_obj.csv", rate = 1000, channels = { "1.z", "1.dz" } }
  sim:run { time = 0.5 }
  local z, dz = sim:series("1.z"), sim:series("1.dz")
  local png = t.tmpdir .. "/plot_series.png"
  os.remove(png)
  ferro.plot { series = { z, dz * 0.01 }, x = "s", file = png, size = { 700, 350 } }
  local w, h = png_size(png)
  t.check(w == 700 and h == 350, string.format("two series as a PNG of 700 x 350 (%s x %s)", tostring(w), tostring(h)))
  local svg = t.tmpdir .. "/plot_series.svg"
  ferro.plot { z, file = svg, size = { 600, 300 } }
  local sw, sh_, text = svg_size(svg)
  t.check(sw == 600 and sh_ == 300, "a series alone as an SVG of 600 x 300")
  t.check(text:find("time [s]", 1, true) and text:find("1.z [m]", 1, true), "against time, labelled with its name and unit")

  local rl = ferro.root_locus { vehicle = v, speeds = { 10, 20, 30 } }
  t.near(rl[1].freq, math.sqrt(1e6 / 1000) / (2 * math.pi) * math.sqrt(1 - 0.0316227766 ^ 2), 1e-3, "the locus' mode")
  svg = t.tmpdir .. "/plot_rl.svg"
  ferro.plot { rl, file = svg, size = { 640, 480 } }
  sw, sh_, text = svg_size(svg)
  t.check(sw == 640 and sh_ == 480, "a root locus as an SVG of 640 x 480")
  t.check(text:find("speed [m/s]", 1, true) and text:find("damping ratio", 1, true) and text:find("least damped", 1, true)
          and text:find("stability limit", 1, true), "damping ratio against speed, the least-damped mode and the limit")
  png = t.tmpdir .. "/plot_rl.png"
  ferro.plot { rl, x = "freq", y = "re", file = png, size = { 500, 400 } }
  w, h = png_size(png)
  t.check(w == 500 and h == 400, "the real part against the frequency as a PNG of 500 x 400")
  t.check_error(function() ferro.plot { rl, y = "imag", file = png } end, "field 'y' with a root locus must be damping or re")

  sim:set_speed(30)
  local d = ferro.bifurcation.ramp(sim, { to = 10, time = 0.4, window = 0.05, channels = { "1.z" } })
  svg = t.tmpdir .. "/plot_bif.svg"
  ferro.plot { d, file = svg, size = { 800, 400 }, title = "ramp" }
  sw, sh_, text = svg_size(svg)
  t.check(sw == 800 and sh_ == 400, "a bifurcation diagram as an SVG of 800 x 400")
  t.check(text:find("limit-cycle amplitude", 1, true) and text:find("1.z", 1, true), "its amplitude per channel")
  png = t.tmpdir .. "/plot_bif.png"
  ferro.plot { d, y = "rms", file = png }
  w, h = png_size(png)
  t.check(w == 800 and h == 600, "its rms at the default 800 x 600")
  sim:close()
  t.check_error(function() ferro.plot { sim, file = png } end, "item 1 must be a series, a root locus")
  t.check_error(function() ferro.plot { z, csv = "a.csv", y = "1.z", file = png } end, "no 'csv' or 'patch' with them")
end

return T
