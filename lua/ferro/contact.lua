-- Wheel-rail contact on the Lua side: profiles (ferro.profile.*), contact geometries of a wheelset
-- on its track (ferro.contact_geometry, with Δr, EN 15302 conicity, tables and the quasi-static
-- solve of the Manchester contact benchmark), and the contact set-up handed to simulations.
local core = require "ferro.core"
local util = require "ferro.util"

local fail = util.fail
local contact = {}

-- per-wheel output channels <wheelset>.<L|R>.<name> (contact.h FE_W_*)
contact.wheel_outputs = { "N", "Q", "Y", "YQ", "xi", "eta", "spin", "Fx", "Fy", "Mz", "a", "b", "p0",
                          "Tg", "u_rail", "s_wheel", "delta", "r", "pen", "nzone", "rail_y", "rail_z", "rail_phi" }

---------------------------------------------------------------- profiles

local Profile = {}
Profile.__index = Profile
Profile.__name = "ferro.Profile"

local function wrap_profile(spec, f, ...)
  local ok, h = pcall(f, ...)
  if not ok then fail("%s", tostring(h)) end
  return setmetatable({ _h = h, spec = spec, kind = h:info().kind }, Profile)
end

function Profile:__tostring() return tostring(self._h) end
function Profile:eval(y) return self._h:eval(y) end            -- z, dz/dy, d2z/dy2 [m, -, 1/m]
function Profile:info() return self._h:info() end
function Profile:describe() return self.spec end                -- data that rebuilds it

-- points {y, z} over the profile, n samples
function Profile:points(n)
  n = n or 200
  local i = self._h:info()
  local pts = {}
  for k = 0, n - 1 do
    local y = i.ymin + (i.ymax - i.ymin) * k / (n - 1)
    pts[#pts + 1] = { y, (self._h:eval(y)) }
  end
  return pts
end

local profile = {}
contact.profile = profile

function profile.s1002(t)
  if t ~= nil then util.check_fields(t, {}, "ferro.profile.s1002") end
  return wrap_profile({ builtin = "s1002" }, core.profile_s1002)
end

function profile.uic60(t)
  t = t or {}
  util.check_fields(t, util.set { "incline" }, "ferro.profile.uic60")
  local incline = util.number(t, "incline", "ferro.profile.uic60", { default = 1 / 40, nonneg = true })
  if incline > 0.1 then fail("ferro.profile.uic60: field 'incline' = %g is not a rail inclination (1/20, 1/40 or 0)", incline) end
  return wrap_profile({ builtin = "uic60", incline = incline }, core.profile_uic60, incline)
end

function profile.cone(t)
  local where = "ferro.profile.cone"
  util.check_fields(t or {}, util.set { "conicity", "r0", "flange_angle", "y_flange" }, where)
  local conicity = util.number(t, "conicity", where, { positive = true })
  local r0 = util.number(t, "r0", where, { positive = true })
  local angle = util.number(t, "flange_angle", where, { default = 0, nonneg = true })
  local yf = util.number(t, "y_flange", where, { default = -0.035 })
  return wrap_profile({ builtin = "cone", conicity = conicity, r0 = r0, flange_angle = angle, y_flange = yf },
    core.profile_cone, conicity, r0, yf, angle)
end

local LOAD_FIELDS = util.set { "kind", "unit", "mirror", "z_down", "r0", "y_back", "smooth", "top_at_origin" }

-- ferro.profile.load(path, { kind = "wheel"|"rail", unit = "mm"|"m", mirror, z_down, r0, ... })
function profile.load(path, t)
  local where = "ferro.profile.load"
  if type(path) ~= "string" then fail("%s: expected a file name", where) end
  t = t or {}
  util.check_fields(t, LOAD_FIELDS, where)
  if t.kind ~= "wheel" and t.kind ~= "rail" then fail("%s: field 'kind' must be \"wheel\" or \"rail\"", where) end
  if t.unit ~= nil and t.unit ~= "mm" and t.unit ~= "m" then fail("%s: field 'unit' must be \"mm\" or \"m\"", where) end
  local o = { kind = t.kind, unit_mm = t.unit == "mm", mirror_y = t.mirror and true or false,
              z_down = t.z_down and true or false, r0 = t.r0, y_back = t.y_back, smooth = t.smooth,
              top_at_origin = t.top_at_origin and true or false }
  local spec = { file = path }
  for k, v in pairs(t) do spec[k] = v end
  return wrap_profile(spec, core.profile_load, path, o)
end

-- a profile from its description (model files)
function profile.from_spec(s)
  if type(s) ~= "table" then return nil end
  if s.builtin == "s1002" then return profile.s1002() end
  if s.builtin == "uic60" then return profile.uic60 { incline = s.incline } end
  if s.builtin == "cone" then
    return profile.cone { conicity = s.conicity, r0 = s.r0, flange_angle = s.flange_angle, y_flange = s.y_flange }
  end
  if s.file then
    local o = {}
    for k, v in pairs(s) do if k ~= "file" then o[k] = v end end
    return profile.load(s.file, o)
  end
  fail("unknown profile description")
end

function contact.is_profile(p) return getmetatable(p) == Profile end

---------------------------------------------------------------- contact geometry

local Geometry = {}
Geometry.__index = Geometry
Geometry.__name = "ferro.ContactGeometry"

local GEO_FIELDS = util.set { "wheel", "rail", "wheel_right", "rail_right", "gauge", "flange_back",
                              "r0", "r0_right", "dy_max", "ddy", "no_roll", "r_band" }

function contact.geometry(t)
  local where = "ferro.contact_geometry"
  util.check_fields(t, GEO_FIELDS, where)
  for _, k in ipairs { "wheel", "rail" } do
    if not contact.is_profile(t[k]) then fail("%s: field '%s' must be a profile (ferro.profile.*)", where, k) end
  end
  if t.wheel.kind ~= "wheel" then fail("%s: field 'wheel' is a rail profile", where) end
  if t.rail.kind ~= "rail" then fail("%s: field 'rail' is a wheel profile", where) end
  local spec = { wheel = t.wheel._h, rail = t.rail._h,
    wheel_right = t.wheel_right and t.wheel_right._h, rail_right = t.rail_right and t.rail_right._h,
    gauge = util.number(t, "gauge", where, { default = 1.435 }),
    flange_back = util.number(t, "flange_back", where, { default = 1.360 }),
    r0 = t.r0 and util.number(t, "r0", where, { positive = true }),
    r0_right = t.r0_right and util.number(t, "r0_right", where, { positive = true }),
    -- the wheel's shift relative to its rail adds r0·phi to the wheelset's: +-20 mm covers flange
    -- contact with the roll that comes with it
    dy_max = util.number(t, "dy_max", where, { positive = true, default = 0.020 }),
    ddy = t.ddy and util.number(t, "ddy", where, { positive = true }), no_roll = t.no_roll,
    r_band = t.r_band and util.number(t, "r_band", where, { positive = true }) }
  local ok, h = pcall(core.contact_geometry, spec)
  if not ok then fail("%s", tostring(h)) end
  return setmetatable({ _h = h, wheel = t.wheel, rail = t.rail, gauge = spec.gauge,
                        flange_back = spec.flange_back, r0 = spec.r0 or t.wheel:info().r0 }, Geometry)
end

function Geometry:__tostring() return tostring(self._h) end
function Geometry:delta_r(y) return self._h:delta_r(y) end
function Geometry:rigid(y) return self._h:rigid(y) end
function Geometry:table() return self._h:table() end

-- EN 15302 equivalent conicity at a wheelset amplitude [m]
function Geometry:conicity(amplitude)
  if not util.finite(amplitude) or amplitude <= 0 then fail("conicity: expected an amplitude > 0 in m") end
  local ok, v = pcall(self._h.conicity, self._h, amplitude)
  if not ok then fail("%s", v) end
  return v
end

-- the strips of a semi-Hertzian solution (geo:solve{ model = "semi-hertz" }) as CSV, one line per
-- strip: wheel, patch, positions on rail and wheel, lateral offset from the patch's force centre,
-- width and half-length [mm], peak pressure [MPa], reduced penetration [mm], adhesion share [-]
local function export_patches(path, solved)
  local f, err = io.open(path, "w")
  if not f then fail("export: %s", err) end
  local function put(...)
    local ok, werr = f:write(...)
    if not ok then f:close(); fail("export: writing '%s' failed: %s", path, werr) end
  end
  put("wheel,patch,u_rail [mm],s_wheel [mm],y [mm],width [mm],a [mm],p [MPa],d [mm],adhesion [-]\n")
  local n = 0
  for _, side in ipairs { "left", "right" } do
    for k, p in ipairs(solved[side] or {}) do
      for _, s in ipairs(p.strips or {}) do
        put(string.format("%s,%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.4g\n", side, k, 1e3 * s.u_rail, 1e3 * s.s_wheel,
                          1e3 * s.y, 1e3 * s.width, 1e3 * s.a, 1e-6 * s.p, 1e3 * s.d, s.adhesion))
        n = n + 1
      end
    end
  end
  local ok, cerr = f:close()
  if not ok then fail("export: writing '%s' failed: %s", path, cerr) end
  if n == 0 then
    fail("export: the solution has no strips: solve with model = \"semi-hertz\" for a picture of the patch")
  end
  return path
end

-- the tables as CSV (mm and rad), for plots; with a solution of geo:solve{ model = "semi-hertz" }
-- as second argument, the strips of its patches instead
function Geometry:export(path, solved)
  if solved ~= nil then
    if type(solved) ~= "table" or (solved.left == nil and solved.right == nil) then
      fail("export: argument 2 must be a result of geo:solve, got %s", type(solved))
    end
    return export_patches(path, solved)
  end
  local t = self._h:table()
  local f, err = io.open(path, "w")
  if not f then fail("export: %s", err) end
  local function put(...)   -- every write checked: a full disk is an error naming the file
    local ok, werr = f:write(...)
    if not ok then f:close(); fail("export: writing '%s' failed: %s", path, werr) end
  end
  local cols = { "y", "z", "phi", "dr", "ddelta", "r_left", "r_right", "delta_left", "delta_right",
                 "u_left", "u_right", "s_left", "s_right", "zones_left", "zones_right" }
  local mm = { y = true, z = true, dr = true, r_left = true, r_right = true, u_left = true, u_right = true,
               s_left = true, s_right = true }
  local head = {}
  for i, c in ipairs(cols) do head[i] = c .. (mm[c] and " [mm]" or (c:find("zones") and " [-]" or " [rad]")) end
  put(table.concat(head, ","), "\n")
  for i = 1, #t.y do
    local row = {}
    for k, c in ipairs(cols) do row[k] = string.format("%.8g", mm[c] and 1e3 * t[c][i] or t[c][i]) end
    put(table.concat(row, ","), "\n")
  end
  local ok, cerr = f:close()
  if not ok then fail("export: writing '%s' failed: %s", path, cerr) end
  return path
end

local SOLVE_FIELDS = util.set { "y", "yaw", "load", "speed", "mu", "model", "creep", "E", "nu", "k_serial",
                                "roll", "omega", "wheel", "fastsim_flex", "fastsim_grid", "sigma_max" }

-- geo:solve{ y =, yaw =, load =, speed =, mu =, creep = } -> the contact of a wheelset held at y
-- and yaw under a vertical load per wheel, rolling freely (y a number or a list of numbers).
-- With roll = (prescribed roll) only one wheel's load is balanced, the left one or wheel = "right"
-- (the one-wheel problem of CONTACT); with omega = the angular velocity about the axle is prescribed
-- instead of free rolling. doc/manual.md lists every field.
function Geometry:solve(t)
  local where = "solve"
  util.check_fields(t, SOLVE_FIELDS, where)
  if t.wheel ~= nil and t.wheel ~= "left" and t.wheel ~= "right" then
    fail("%s: field 'wheel' must be \"left\" or \"right\", got %s", where, tostring(t.wheel))
  end
  if t.wheel ~= nil and t.roll == nil then
    fail("%s: field 'wheel' chooses the wheel balanced under a prescribed roll: give 'roll' too", where)
  end
  local setup = contact.setup({ self }, { model = t.model or "multi-hertz", creep = t.creep or "fastsim",
    mu = t.mu, E = t.E, nu = t.nu, k_serial = t.k_serial or 1e15, fastsim_flex = t.fastsim_flex,
    fastsim_grid = t.fastsim_grid, sigma_max = t.sigma_max }, where)
  local function pick(v, i) if type(v) == "table" then return v[i] end return v end
  local function one(y, yaw, i)
    local ok, r = pcall(setup.solve, setup, 1, { y = y, yaw = yaw, load = util.number(t, "load", where, { positive = true }),
      speed = util.number(t, "speed", where, { default = 2 }), r0 = self.r0 or 0.46,
      roll = pick(t.roll, i), omega = pick(t.omega, i), wheel = t.wheel })
    if not ok then fail("%s", r) end
    r.y, r.yaw = y, yaw
    return r
  end
  if type(t.y) == "table" then
    local out = {}
    for i, y in ipairs(t.y) do
      out[i] = one(y, pick(t.yaw, i) or 0, i)
    end
    return out
  end
  return one(util.number(t, "y", where, { default = 0 }), util.number(t, "yaw", where, { default = 0 }), 1)
end

function contact.is_geometry(g) return getmetatable(g) == Geometry end

---------------------------------------------------------------- set-ups for simulations

-- the registries and defaults of the engine (contact_param.c, creep.c): names are never repeated here
contact.models, contact.creep_laws, contact.fastsim_flexes = core.contact_models, core.creep_laws, core.fastsim_flexes
contact.defaults = core.contact_defaults()
local MODELS, LAWS = util.set(contact.models), util.set(contact.creep_laws)

local function check_names(model, creep, where)
  if model ~= nil and not MODELS[model] then
    fail("%s: contact model '%s' unknown (expected %s)", where, tostring(model), table.concat(contact.models, ", "))
  end
  if creep ~= nil and not LAWS[creep] then
    fail("%s: creep law '%s' unknown (expected %s)", where, tostring(creep), table.concat(contact.creep_laws, ", "))
  end
end

-- options: { model, creep, mu, E, nu, k_serial, c_normal, vmin, jerk_tol, max_substeps } (the engine
-- checks their ranges, fe_contactCheck); wheelsets: per wheelset a geometry (multi-hertz) or a cone table
function contact.setup(wheelsets, o, where)
  where = where or "contact"
  check_names(o.model, o.creep, where)
  local ws = {}
  for i, g in ipairs(wheelsets) do ws[i] = contact.is_geometry(g) and g._h or g end
  local spec = { wheelsets = ws }
  for k, v in pairs(o) do spec[k] = v end
  local ok, h = pcall(core.contact_setup, spec)
  if not ok then fail("%s: %s", where, tostring(h)) end
  return h
end

local geometry_cache = setmetatable({}, { __mode = "v" })

-- the geometry of a wheelset on a track, shared by every wheelset with the same wheel and rail
-- profiles (by their descriptions), gauge, flange-back distance, radius and lateral reach dy_max
-- (nil: the default of ferro.contact_geometry)
function contact.wheelset_geometry(ws, track, dy_max)
  local wheel = ws.wheel
  if not contact.is_profile(wheel) then
    fail("wheelset %s has no wheel profile (field 'wheel' = ferro.profile.s1002() ...)", ws.name)
  end
  local key = table.concat({ util.serialise(wheel:describe()), util.serialise(track.rail:describe()),
                             string.format("%.17g|%.17g|%.17g|%s", track.gauge, ws.flange_back or 1.36, ws.r0,
                                           dy_max and string.format("%.17g", dy_max) or "-") }, "|")
  local g = geometry_cache[key]
  if not g then
    g = contact.geometry { wheel = wheel, rail = track.rail, gauge = track.gauge, r0 = ws.r0,
                           flange_back = ws.flange_back, dy_max = dy_max }
    geometry_cache[key] = g
  end
  return g
end

local CONTACT_OPTS = util.set { "k_serial", "c_normal", "vmin", "jerk_tol", "max_substeps", "E", "nu",
                                "fastsim_flex", "fastsim_grid", "implicit", "implicit_speed", "dy_max", "sigma_max",
                                "conicity", "flange_gap", "k_flange", "k_vertical",
                                -- creep coefficient factors on Kalker's C11, C22, C23, the shear modulus of
                                -- the creep stiffness (default E / (2 (1 + nu))), the spin creep moment on/off
                                "f11", "f22", "f23", "G", "spin_moment",
                                -- contact = "table": a pre-computed table (a file name or ferro.contact_table.read)
                                "table" }
-- options that build the wheelsets' geometries or cones, not the set-up itself
local GEOMETRY_OPTS = util.set { "dy_max", "conicity", "flange_gap", "k_flange", "k_vertical", "table" }

-- the set-up of a vehicle on a track for contact = "multi-hertz" | "cone"
function contact.for_vehicle(v, track, model, creep, mu, opts, where)
  opts = opts or {}
  check_names(model, creep, where)
  util.check_fields(opts, CONTACT_OPTS, where .. ": contact_options")
  for k, val in pairs(opts) do   -- types checked here, so the message names contact_options (ranges: the engine)
    if k ~= "fastsim_flex" and k ~= "implicit" and k ~= "spin_moment" and k ~= "table" and type(val) ~= "number" then
      fail("%s: contact_options: field '%s' must be a number, got %s", where, k,
           type(val) == "string" and ("the string " .. util.show(val)) or type(val))
    end
  end
  local wheelsets, changes = {}, nil
  local weight = 0
  for _, b in ipairs(v.bodies) do if b.level > 0 then weight = weight + b.mass * 9.81 end end
  local nws = 0
  for _, b in ipairs(v.bodies) do if b.level == 3 then nws = nws + 1 end end
  if nws == 0 then fail("%s: contact = %q but the vehicle has no wheelset", where, model) end
  local load = weight / (2 * nws)
  local E, nu = opts.E or contact.defaults.E, opts.nu or contact.defaults.nu
  -- lateral reach of the contact tables [m]: beyond it the lookup holds the last node
  local dy_max = opts.dy_max ~= nil and util.number(opts, "dy_max", where .. ": contact_options", { positive = true }) or nil
  local tab
  if model == "table" then             -- one table for every wheelset: a file name or a table read
    tab = opts.table
    if type(tab) == "string" then
      local ok, h = pcall(core.contact_table, tab)
      if not ok then fail("%s: %s", where, tostring(h)) end
      tab = h
    elseif type(tab) == "table" and tab._h then
      tab = tab._h
    else
      fail("%s: contact = \"table\" needs contact_options.table = a file name or ferro.contact_table.read(...)", where)
    end
  elseif opts.table ~= nil then
    fail("%s: contact_options.table needs contact = \"table\"", where)
  end
  for _, b in ipairs(v.bodies) do
    if b.level == 3 then
      if tab then
        wheelsets[#wheelsets + 1] = tab
      elseif model ~= "cone" then   -- the models on the profiles: multi-hertz, semi-hertz
        wheelsets[#wheelsets + 1] = contact.wheelset_geometry(b, track, dy_max)
        for i, c in ipairs(track.rail_changes or {}) do   -- the geometry of each later rail profile
          changes = changes or {}
          changes[i] = changes[i] or { s0 = c.s, s1 = c.s + c.length, wheelsets = {} }
          local g = contact.wheelset_geometry(b, { rail = c.rail, gauge = track.gauge }, dy_max)
          changes[i].wheelsets[#wheelsets] = g._h
        end
      else
        local conicity = opts.conicity
        -- the wheel-rail geometry only when it gives the conicity (its tables take a second to build)
        local geo = not conicity and contact.is_profile(b.wheel) and contact.wheelset_geometry(b, track, dy_max)
        if not conicity then
          if not geo then fail("%s: cone contact needs contact_options.conicity or wheel profiles", where) end
          conicity = geo:conicity(0.003)
        end
        -- reference ellipse: Hertz between the wheel (radius r0, flat across) and a rail head of
        -- transverse radius 0.3 m (60E1 crown, EN 13674-1) at the mean static wheel load
        local a, bb = core.hertz(0.5 / b.r0, 0.5 / 0.3, E, nu, load)
        -- b0, k_vertical, flange_gap, k_flange: nil takes the engine's cone defaults (contact.defaults.cone)
        wheelsets[#wheelsets + 1] = { conicity = conicity, k_vertical = opts.k_vertical, flange_gap = opts.flange_gap,
          k_flange = opts.k_flange, N_ref = load, a_ref = a, b_ref = bb }
      end
    end
  end
  local o = { model = model, creep = creep, mu = mu, rail_changes = changes, rail_support = track.rail_support }
  for k, val in pairs(opts) do
    if not GEOMETRY_OPTS[k] then o[k] = val end
  end
  return contact.setup(wheelsets, o, where)
end

---------------------------------------------------------------- track

-- the track is lua/ferro/track.lua (required here on use: it requires this module for its rails)
function contact.track(t) return require("ferro.track").new(t) end
function contact.is_track(t) return require("ferro.track").is_track(t) end

return contact
