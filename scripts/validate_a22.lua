-- Manchester contact benchmark case A-2.2 (S1002 on UIC60 1:40, 10 kN per wheel, mu = 0.3,
-- y = 0..10 mm with 2.4 mrad of yaw per mm): ferro's multi-Hertzian contact with FASTSIM against
-- CONTACT's exact solution for the left wheel (reference data file contact_benchmark/A22_CONTACT_left.txt
-- in the folder FERRO_DATA names). Run as a script it prints the comparison as a Markdown table
-- (doc/validation.md); required, it returns { rows = function() ... } for the test suite.
local M = {}

-- the reference data folder: FERRO_DATA, else FERRO_SHARED/data (the older variable), else
-- ../shared/data beside the checkout this script is in
local function data_root()
  local d, s = os.getenv("FERRO_DATA"), os.getenv("FERRO_SHARED")
  if d and d ~= "" then return d end
  if s and s ~= "" then return s .. "/data" end
  local dir = debug.getinfo(1, "S").source:match("^@(.*)[/\\]") or "."
  return dir .. "/../../shared/data"
end
M.file = "contact_benchmark/A22_CONTACT_left.txt"
M.reference = data_root() .. "/" .. M.file

-- the message when the reference file cannot be read
function M.missing()
  return string.format("validate_a22: the A-2.2 reference (CONTACT's solution, %s) is not at %s: set FERRO_DATA "
                       .. "to the folder holding ferro's reference data", M.file, M.reference)
end

-- CONTACT columns after the side: case y z roll yaw vpitch FX_tr FY_tr FZ_tr patch xcp ycp zcp
-- deltcp ycp_r zcp_r xcp_w ycp_w zcp_w cksi ceta cphi FN FX FS MN pmax approach ncon nadh nslip area
local COL = { y = 2, roll = 4, yaw = 5, vpitch = 6, delta = 14, ycp_r = 15, cksi = 20, ceta = 21, cphi = 22,
              FN = 23, FX = 24, FS = 25, pmax = 27, area = 32 }

function M.read()
  local f = io.open(M.reference, "r")
  if not f then error(M.missing(), 0) end
  f:close()
  local rows = {}
  for line in io.lines(M.reference) do
    if line:match("^left ") then
      local v = {}
      for x in line:gmatch("%S+") do v[#v + 1] = tonumber(x) end   -- "left" itself is nil: skipped
      local r = {}
      for k, i in pairs(COL) do r[k] = v[i] end
      rows[#rows + 1] = r
    end
  end
  return rows
end

-- CONTACT's frame has y to the right and z down: y, yaw and the rail position change sign; its
-- forces are on the rail; the wheelset roll and pitch velocity are the benchmark's own inputs
-- model: the contact model of geo:solve (nil: its default, "multi-hertz"); creep: its creep law
-- (nil: "fastsim")
function M.rows(model, creep)
  local g = ferro.contact_geometry { wheel = ferro.profile.s1002(), rail = ferro.profile.uic60 { incline = 1 / 40 },
                                     gauge = 1.435, flange_back = 1.360, r0 = 0.46 }
  local out = {}
  for _, ref in ipairs(M.read()) do
    local r = g:solve { y = -1e-3 * ref.y, yaw = -ref.yaw, roll = ref.roll, omega = -ref.vpitch, load = 10e3,
                        speed = 2, mu = 0.3, creep = creep or "fastsim", E = 2 * 82e9 * 1.28, nu = 0.28, model = model }
    local p = r.left[1]
    for i = 2, #r.left do if r.left[i].N > p.N then p = r.left[i] end end
    out[#out + 1] = { ref = ref, y = ref.y, patches = #r.left, ycp_r = -1e3 * p.u_rail, delta = p.delta,
      area = 1e6 * p.area, pmax = 1e-6 * p.p0, FX = -p.Fx, FS = p.Fy, FN = p.N, cksi = -p.xi, ceta = -p.eta,
      cphi = 1e-3 * p.spin }
  end
  return out
end

function M.markdown(rows)
  local t = { "| y mm | ycp_r CONTACT / ferro mm | δ CONTACT / ferro rad | area CONTACT / ferro mm² | pmax CONTACT / ferro MPa | FX CONTACT / ferro N | FS CONTACT / ferro N |",
              "|---|---|---|---|---|---|---|" }
  local function pct(a, b) return string.format("%+.1f %%", 100 * (a - b) / b) end
  for _, r in ipairs(rows) do
    local f = r.ref
    t[#t + 1] = string.format("| %.1f | %.3f / %.3f | %.4f / %.4f | %.2f / %.2f (%s) | %.0f / %.0f (%s) | %.0f / %.0f (%s) | %.0f / %.0f (%s) |",
      r.y, f.ycp_r, r.ycp_r, f.delta, r.delta, f.area, r.area, pct(r.area, f.area), f.pmax, r.pmax, pct(r.pmax, f.pmax),
      f.FX, r.FX, f.FX ~= 0 and pct(r.FX, f.FX) or "-", f.FS, r.FS, pct(r.FS, f.FS))
  end
  return table.concat(t, "\n")
end

if arg and arg[0] and arg[0]:find("validate_a22") then
  local ok, rows = pcall(M.rows)
  if not ok then io.stderr:write(tostring(rows), "\n"); os.exit(1) end
  print(M.markdown(rows))
end
return M
