-- Connection types on the Lua side: each type declares its constructor fields, the values it packs
-- into the C parameter array by the names of its layout (conn.h FE_CONN_TYPES, core.conn_types) and
-- how they mirror. ferro.spring{...} and friends
-- return a prototype; v:connect(a, b, proto, opts) turns it into connections of the vehicle.
local core = require "ferro.core"
local util = require "ferro.util"

-- the engine's registry: kind, nstate, in_equilibrium, doc and the parameter layout by name per type
local connections = { types = {}, registry = core.conn_types() }

local Proto = {}
Proto.__index = Proto
Proto.__name = "ferro.Connection"

function Proto:__tostring()
  return string.format("ferro.%s%s at %s", self.kind, self.name and (" '" .. self.name .. "'") or "",
                       util.fmtvec(self.at))
end

-- def = { fields = { ... }, read = function(t, where) -> params,
--         pack = function(params) -> { layout name = number or list of numbers },
--         mirror = function(params, axis) -> params (optional: default unchanged) }
function connections.define(kind, def)
  if not connections.registry[kind] then error("connection type '" .. kind .. "' is not in the engine's registry") end
  connections.types[kind] = def
  local allowed = util.set(def.fields)
  allowed.at, allowed.name = true, true
  if def.load_from then allowed.load_from = true end
  return function(t)
    local where = "ferro." .. kind
    util.check_fields(t, allowed, where)
    if t.name ~= nil and type(t.name) ~= "string" then util.fail("%s: field 'name' must be a string", where) end
    local proto = setmetatable({ kind = kind, name = t.name,
                                 at = util.vector(t, "at", 3, where, { default = { 0, 0, 0 } }),
                                 params = def.read(t, where) }, Proto)
    if t.load_from ~= nil then
      if type(t.load_from) ~= "table" or not t.load_from.is_connection then
        util.fail("%s: field 'load_from' must be a connection returned by v:connect", where)
      end
      proto.load_from = t.load_from
    end
    return proto
  end
end

-- the conn_par row of a connection: each named value at its offset in the type's layout, zeros elsewhere
function connections.pack(kind, params)
  local layout = connections.registry[kind].par
  local par = {}
  for i = 1, core.npar do par[i] = 0 end
  for name, v in pairs(connections.types[kind].pack(params)) do
    local f = layout[name]
    if not f then error(string.format("%s: the layout has no parameter '%s'", kind, name)) end
    if type(v) == "table" then
      if #v > f.count then error(string.format("%s: parameter '%s' holds %d values, at most %d", kind, name, #v, f.count)) end
      for i = 1, #v do par[f.offset + i] = v[i] end
    else
      par[f.offset + 1] = v
    end
  end
  return par
end

function connections.mirror(kind, params, axis)
  local m = connections.types[kind].mirror
  if m then return m(params, axis) end
  return params
end

function connections.is_proto(v) return getmetatable(v) == Proto end

-- 3-axis linear spring-damper with rotational terms (conn.h FE_CONN_SPRING)
connections.spring = connections.define("spring", {
  fields = { "k", "c", "kr", "cr" },
  read = function(t, where)
    local o = { scalar = false, nonneg = true, default = { 0, 0, 0 } }
    return { k = util.vector(t, "k", 3, where, o), c = util.vector(t, "c", 3, where, o),
             kr = util.vector(t, "kr", 3, where, o), cr = util.vector(t, "cr", 3, where, o) }
  end,
  pack = function(p) return { k = p.k, c = p.c, kr = p.kr, cr = p.cr } end,
  describe = function(p)
    return "k = " .. util.fmtvec(p.k) .. " c = " .. util.fmtvec(p.c) ..
      ((p.kr[1] + p.kr[2] + p.kr[3] > 0) and (" kr = " .. util.fmtvec(p.kr)) or "") ..
      ((p.cr[1] + p.cr[2] + p.cr[3] > 0) and (" cr = " .. util.fmtvec(p.cr)) or "")
  end,
})

---------------------------------------------------------------- shared readers

local function nonneg(t, key, where, default)
  return util.number(t, key, where, { nonneg = true, default = default })
end

-- a unit vector from t[key] (normalised; a zero vector is an error)
local function direction(t, key, where, default)
  local v = util.vector(t, key, 3, where, { default = default })
  local l = math.sqrt(v[1] ^ 2 + v[2] ^ 2 + v[3] ^ 2)
  if l == 0 then util.fail("%s: field '%s' must not be the zero vector", where, key) end
  if l == 1 then return v end    -- already unit: kept bit for bit (a saved model reads back as it was)
  return { v[1] / l, v[2] / l, v[3] / l }
end

-- mirror of a direction (polar vector) and of an axis (axial vector: a rotation axis)
local function neg(x) return x == 0 and 0 or -x end   -- no -0 in printed models
local function mirror_dir(v, axis)
  if axis == "y" then return { v[1], neg(v[2]), v[3] } end
  return { neg(v[1]), v[2], v[3] }
end
local function mirror_axis(v, axis)
  if axis == "y" then return { neg(v[1]), v[2], neg(v[3]) } end
  return { v[1], neg(v[2]), neg(v[3]) }
end

local function copy(p)
  local c = {}
  for k, v in pairs(p) do c[k] = v end
  return c
end

local function dir_mirror(field, axial)
  return function(p, axis)
    local c = copy(p)
    c[field] = (axial and mirror_axis or mirror_dir)(p[field], axis)
    return c
  end
end

-- the normal load of friction elements: F0 and / or gain x a component of load_from's force
local LOAD_COMPONENTS = { Fx = 0, Fy = 1, Fz = 2, Mx = 3, My = 4, Mz = 5, ["|F|"] = 6, ["|M|"] = 7 }
-- components that change sign under a mirror in y or in x (forces are polar, moments axial)
local ODD = { y = { Fy = true, Mx = true, Mz = true }, x = { Fx = true, My = true, Mz = true } }

local function read_load(t, where, p)
  p.F0 = nonneg(t, "F0", where, 0)
  if t.load_from ~= nil then
    p.load = t.load == nil and "Fz" or t.load
    if LOAD_COMPONENTS[p.load] == nil then
      util.fail("%s: field 'load' must be one of Fx, Fy, Fz, Mx, My, Mz, |F|, |M|, got %s", where, tostring(p.load))
    end
    p.gain = util.number(t, "gain", where, { default = 1 })
  else
    if t.load ~= nil or t.gain ~= nil then
      util.fail("%s: fields 'load' and 'gain' need 'load_from' (the connection whose force loads this one)", where)
    end
    if p.F0 == 0 then util.fail("%s: give a normal load: 'F0' (N) and / or 'load_from' (a connection)", where) end
    p.load, p.gain = "Fz", 0
  end
end

local function load_mirror(p, axis)
  if p.gain ~= 0 and ODD[axis][p.load] then p.gain = -p.gain end
end

local function load_text(p)
  local s = p.F0 > 0 and string.format("F0 = %.6g", p.F0) or ""
  if p.gain ~= 0 then s = s .. (s ~= "" and " + " or "") .. string.format("%.6g * %s(load_from)", p.gain, p.load) end
  return "N = " .. s
end

-- table of points { {x, y}, ... } with increasing x (at most nmax points)
local function read_table(t, key, where, nmax)
  local tab = t[key]
  if type(tab) ~= "table" or #tab < 1 then
    util.fail("%s: field '%s' must be a list of { x, F } points", where, key)
  end
  if #tab > nmax then util.fail("%s: field '%s' has %d points, at most %d fit", where, key, #tab, nmax) end
  local out = {}
  for i, pt in ipairs(tab) do
    if type(pt) ~= "table" or #pt ~= 2 or not util.finite(pt[1]) or not util.finite(pt[2]) then
      util.fail("%s: field '%s[%d]' must be a pair of finite numbers { x, F }", where, key, i)
    end
    if i > 1 and not (pt[1] > out[i - 1][1]) then
      util.fail("%s: field '%s': x must increase (point %d at %s after %s)", where, key, i,
                tostring(pt[1]), tostring(out[i - 1][1]))
    end
    out[i] = { pt[1], pt[2] }
  end
  return out
end

-- { {x, y}, ... } as x0, y0, x1, y1, ...
local function flat_table(tab)
  local flat = {}
  for i, pt in ipairs(tab) do flat[2 * i - 1], flat[2 * i] = pt[1], pt[2] end
  return flat
end

local function fmt(x) return string.format("%.6g", x) end

---------------------------------------------------------------- rotational spring

-- rotational spring-damper (FE_CONN_ROTSPRING: the spring layout with no translational terms)
connections.rotational_spring = connections.define("rotational_spring", {
  fields = { "kr", "cr" },
  read = function(t, where)
    local o = { scalar = true, nonneg = true, default = { 0, 0, 0 } }
    return { kr = util.vector(t, "kr", 3, where, o), cr = util.vector(t, "cr", 3, where, o) }
  end,
  pack = function(p) return { kr = p.kr, cr = p.cr } end,
  describe = function(p) return "kr = " .. util.fmtvec(p.kr) .. " cr = " .. util.fmtvec(p.cr) end,
})

---------------------------------------------------------------- friction (VOCO paper §2)

-- regulated 1-DOF dry friction along dir (FE_CONN_FRICTION): ks serial stiffness [N/m], mu,
-- normal load F0 [N] and / or gain * load component of load_from, gap free play [m], cs [N s/m]
connections.friction = connections.define("friction", {
  fields = { "dir", "ks", "mu", "F0", "load", "gain", "gap", "cs" },
  load_from = true,
  read = function(t, where)
    local p = { dir = direction(t, "dir", where),
                ks = util.number(t, "ks", where, { positive = true, hint = "serial stiffness, N/m" }),
                mu = util.number(t, "mu", where, { nonneg = true, hint = "friction coefficient" }),
                gap = nonneg(t, "gap", where, 0), cs = nonneg(t, "cs", where, 0) }
    read_load(t, where, p)
    return p
  end,
  pack = function(p)
    return { dir = p.dir, ks = p.ks, mu = p.mu, F0 = p.F0, gain = p.gain, load = LOAD_COMPONENTS[p.load], gap = p.gap,
             radius = 1, cs = p.cs }
  end,
  mirror = function(p, axis)
    local c = copy(p)
    c.dir = mirror_dir(p.dir, axis)
    load_mirror(c, axis)
    return c
  end,
  describe = function(p)
    return string.format("dir = %s ks = %s mu = %s %s%s", util.fmtvec(p.dir), fmt(p.ks), fmt(p.mu), load_text(p),
                         p.gap > 0 and (" gap = " .. fmt(p.gap)) or "")
  end,
})

-- regulated rotational dry friction about axis (FE_CONN_FRICTION_ROT): torque limit mu N radius
connections.friction_rotational = connections.define("friction_rotational", {
  fields = { "axis", "ks", "mu", "radius", "F0", "load", "gain", "gap", "cs" },
  load_from = true,
  read = function(t, where)
    local p = { axis = direction(t, "axis", where, { 0, 0, 1 }),
                ks = util.number(t, "ks", where, { positive = true, hint = "serial stiffness, N m/rad" }),
                mu = util.number(t, "mu", where, { nonneg = true, hint = "friction coefficient" }),
                radius = util.number(t, "radius", where, { positive = true, hint = "effective friction radius, m" }),
                gap = nonneg(t, "gap", where, 0), cs = nonneg(t, "cs", where, 0) }
    read_load(t, where, p)
    return p
  end,
  pack = function(p)
    return { axis = p.axis, ks = p.ks, mu = p.mu, F0 = p.F0, gain = p.gain, load = LOAD_COMPONENTS[p.load], gap = p.gap,
             radius = p.radius, cs = p.cs }
  end,
  mirror = function(p, axis)
    local c = copy(p)
    c.axis = mirror_axis(p.axis, axis)
    load_mirror(c, axis)
    return c
  end,
  describe = function(p)
    return string.format("axis = %s ks = %s mu = %s radius = %s %s", util.fmtvec(p.axis), fmt(p.ks), fmt(p.mu),
                         fmt(p.radius), load_text(p))
  end,
})

-- two unit vectors completing the unit normal n to a right-handed frame (t1, t2, n)
local function plane_basis(n)
  local a = math.abs(n[1]) < 0.9 and { 1, 0, 0 } or { 0, 1, 0 }
  local d = a[1] * n[1] + a[2] * n[2] + a[3] * n[3]
  local t1 = { a[1] - d * n[1], a[2] - d * n[2], a[3] - d * n[3] }
  local l = math.sqrt(t1[1] ^ 2 + t1[2] ^ 2 + t1[3] ^ 2)
  t1 = { t1[1] / l, t1[2] / l, t1[3] / l }
  local t2 = { n[2] * t1[3] - n[3] * t1[2], n[3] * t1[1] - n[1] * t1[3], n[1] * t1[2] - n[2] * t1[1] }
  return t1, t2
end
connections.plane_basis = plane_basis

-- regulated dry friction plane (FE_CONN_FRICTION_PLANE): friction in the plane normal to
-- `normal`, circular limit mu N, N from F0 and / or load_from (Lenoir link)
connections.friction_plane = connections.define("friction_plane", {
  fields = { "normal", "ks", "mu", "F0", "load", "gain", "cs" },
  load_from = true,
  read = function(t, where)
    local p = { normal = direction(t, "normal", where),
                ks = util.number(t, "ks", where, { positive = true, hint = "serial stiffness, N/m" }),
                mu = util.number(t, "mu", where, { nonneg = true, hint = "friction coefficient" }),
                cs = nonneg(t, "cs", where, 0) }
    read_load(t, where, p)
    return p
  end,
  pack = function(p)
    local n = p.normal
    local t1, t2 = plane_basis(n)
    return { normal = n, t1 = t1, t2 = t2, ks = p.ks, mu = p.mu, F0 = p.F0, gain = p.gain,
             load = LOAD_COMPONENTS[p.load], cs = p.cs }
  end,
  mirror = function(p, axis)
    local c = copy(p)
    c.normal = mirror_dir(p.normal, axis)
    load_mirror(c, axis)
    return c
  end,
  describe = function(p)
    return string.format("normal = %s ks = %s mu = %s %s", util.fmtvec(p.normal), fmt(p.ks), fmt(p.mu), load_text(p))
  end,
})

---------------------------------------------------------------- bump stops, tables

local SIDES = { both = 0, positive = 1, negative = -1 }

-- bump stop with free play along dir (FE_CONN_BUMPSTOP): linear (k, N/m) or tabulated
-- (table = { {x, F}, ... }, x deflection from the centre [m] beyond the gap, F [N])
connections.bumpstop = connections.define("bumpstop", {
  fields = { "dir", "gap", "k", "table", "sides", "c" },
  read = function(t, where)
    local p = { dir = direction(t, "dir", where),
                gap = util.number(t, "gap", where, { nonneg = true, hint = "free play from the centre, m" }),
                sides = t.sides == nil and "both" or t.sides, c = nonneg(t, "c", where, 0) }
    if SIDES[p.sides] == nil then
      util.fail("%s: field 'sides' must be \"both\", \"positive\" or \"negative\", got %s", where, tostring(p.sides))
    end
    if (t.k == nil) == (t.table == nil) then util.fail("%s: give either 'k' (N/m) or 'table' ({ {x, F}, ... })", where) end
    if t.k ~= nil then
      p.k = util.number(t, "k", where, { positive = true })
    else
      p.table = read_table(t, "table", where, 8)
      if not (p.table[1][1] > p.gap) then
        util.fail("%s: field 'table': the first point (x = %s) must lie beyond the gap (%s)", where,
                  tostring(p.table[1][1]), tostring(p.gap))
      end
      for i, pt in ipairs(p.table) do
        if pt[2] < 0 then util.fail("%s: field 'table[%d]': a stop force must be >= 0", where, i) end
      end
    end
    return p
  end,
  pack = function(p)
    local tab = p.k and { { p.gap, 0 }, { p.gap + 1, p.k } } or { { p.gap, 0 }, table.unpack(p.table) }
    return { dir = p.dir, sides = SIDES[p.sides], ntab = #tab, c = p.c, table = flat_table(tab) }
  end,
  mirror = dir_mirror("dir"),
  describe = function(p)
    return string.format("dir = %s gap = %s %s", util.fmtvec(p.dir), fmt(p.gap),
                         p.k and ("k = " .. fmt(p.k)) or (#p.table .. "-point table"))
  end,
})

local function read_tabulated(t, where, what)
  local p = { dir = direction(t, "dir", where), symmetric = t.symmetric == true,
              table = read_table(t, "table", where, 9) }
  if t.symmetric ~= nil and type(t.symmetric) ~= "boolean" then
    util.fail("%s: field 'symmetric' must be true or false", where)
  end
  if #p.table < 2 then util.fail("%s: field 'table' needs at least 2 points", where) end
  if p.symmetric and (p.table[1][1] ~= 0 or p.table[1][2] ~= 0) then
    util.fail("%s: a symmetric table starts at { 0, 0 } (%s for %s >= 0)", where, what, what)
  end
  return p
end

local function pack_tabulated(p, c)
  return { dir = p.dir, symmetric = p.symmetric and 1 or 0, ntab = #p.table, c = c, table = flat_table(p.table) }
end

-- tabulated non-linear spring along dir (FE_CONN_TABLE_SPRING), carries the static load:
-- table = { {x, T}, ... } deflection [m] -> force [N] (tension positive), symmetric = odd table
connections.table_spring = connections.define("table_spring", {
  fields = { "dir", "table", "symmetric", "c" },
  read = function(t, where)
    local p = read_tabulated(t, where, "x")
    p.c = nonneg(t, "c", where, 0)
    return p
  end,
  pack = function(p) return pack_tabulated(p, p.c) end,
  mirror = dir_mirror("dir"),
  describe = function(p) return string.format("dir = %s %d-point table", util.fmtvec(p.dir), #p.table) end,
})

-- tabulated non-linear damper along dir (FE_CONN_TABLE_DAMPER): table = { {v, T}, ... }
connections.table_damper = connections.define("table_damper", {
  fields = { "dir", "table", "symmetric" },
  read = function(t, where) return read_tabulated(t, where, "v") end,
  pack = function(p) return pack_tabulated(p, nil) end,
  mirror = dir_mirror("dir"),
  describe = function(p) return string.format("dir = %s %d-point table", util.fmtvec(p.dir), #p.table) end,
})

---------------------------------------------------------------- dampers, rods, bars, air springs, couplers

-- viscous damper along dir with series stiffness ks (Maxwell; FE_CONN_DAMPER), optional
-- bilinear law: slope c [N s/m] up to the blow-off force [N], then c2
connections.damper = connections.define("damper", {
  fields = { "dir", "c", "ks", "blowoff", "c2" },
  read = function(t, where)
    local p = { dir = direction(t, "dir", where),
                c = util.number(t, "c", where, { positive = true, hint = "damping, N s/m" }),
                ks = nonneg(t, "ks", where, 0), blowoff = nonneg(t, "blowoff", where, 0) }
    if t.c2 ~= nil and p.blowoff == 0 then util.fail("%s: field 'c2' needs 'blowoff' (the knee force, N)", where) end
    p.c2 = p.blowoff > 0 and util.number(t, "c2", where, { nonneg = true, hint = "damping after blow-off, N s/m" }) or 0
    return p
  end,
  pack = function(p) return { dir = p.dir, c = p.c, ks = p.ks, blowoff = p.blowoff, c2 = p.c2 } end,
  mirror = dir_mirror("dir"),
  describe = function(p)
    return string.format("dir = %s c = %s%s%s", util.fmtvec(p.dir), fmt(p.c), p.ks > 0 and (" ks = " .. fmt(p.ks)) or "",
                         p.blowoff > 0 and string.format(" blowoff = %s c2 = %s", fmt(p.blowoff), fmt(p.c2)) or "")
  end,
})

-- traction rod / link (FE_CONN_ROD) from `at` along dir, or from `at` to `to` (both from body
-- a's CoG): axial stiffness k [N/m] and damping c [N s/m]
connections.rod = connections.define("rod", {
  fields = { "dir", "to", "k", "c" },
  read = function(t, where)
    local p = { k = util.number(t, "k", where, { positive = true, hint = "axial stiffness, N/m" }),
                c = nonneg(t, "c", where, 0) }
    if (t.dir == nil) == (t.to == nil) then util.fail("%s: give either 'dir' or 'to' (the other end)", where) end
    if t.dir ~= nil then
      p.dir, p.length = direction(t, "dir", where), 0
    else
      local at = util.vector(t, "at", 3, where, { default = { 0, 0, 0 } })
      local to = util.vector(t, "to", 3, where)
      local d = { to[1] - at[1], to[2] - at[2], to[3] - at[3] }
      p.length = math.sqrt(d[1] ^ 2 + d[2] ^ 2 + d[3] ^ 2)
      if p.length == 0 then util.fail("%s: fields 'at' and 'to' are the same point", where) end
      p.dir = { d[1] / p.length, d[2] / p.length, d[3] / p.length }
    end
    return p
  end,
  pack = function(p) return { dir = p.dir, k = p.k, c = p.c, length = p.length } end,
  mirror = dir_mirror("dir"),
  describe = function(p) return string.format("dir = %s k = %s c = %s", util.fmtvec(p.dir), fmt(p.k), fmt(p.c)) end,
})

-- anti-roll bar (FE_CONN_ANTIROLL): k_roll [N m/rad] directly, or torsion [N m/rad], arm [m],
-- span (lateral semi-span of the links) [m] and optional k_link [N/m]; c roll damping
connections.antiroll = connections.define("antiroll", {
  fields = { "k_roll", "torsion", "arm", "span", "k_link", "c" },
  read = function(t, where)
    local p = { c = nonneg(t, "c", where, 0) }
    if t.k_roll ~= nil then
      for _, f in ipairs { "torsion", "arm", "span", "k_link" } do
        if t[f] ~= nil then util.fail("%s: give either 'k_roll' or 'torsion', 'arm', 'span' (not '%s' with 'k_roll')", where, f) end
      end
      p.k_roll = util.number(t, "k_roll", where, { positive = true })
      p.torsion, p.arm, p.span, p.k_link = 0, 0, 0, 0
    else
      p.torsion = util.number(t, "torsion", where, { positive = true, hint = "torsional stiffness of the bar, N m/rad (or give k_roll)" })
      p.arm = util.number(t, "arm", where, { positive = true, hint = "lever arm length, m" })
      p.span = util.number(t, "span", where, { positive = true, hint = "lateral semi-span of the links, m" })
      p.k_link = nonneg(t, "k_link", where, 0)
      local compliance = p.arm ^ 2 / (4 * p.span ^ 2 * p.torsion)
      if p.k_link > 0 then compliance = compliance + 1 / (2 * p.span ^ 2 * p.k_link) end
      p.k_roll = 1 / compliance
    end
    return p
  end,
  pack = function(p)
    return { k_roll = p.k_roll, c = p.c, torsion = p.torsion, arm = p.arm, span = p.span, k_link = p.k_link }
  end,
  describe = function(p) return string.format("k_roll = %s c = %s", fmt(p.k_roll), fmt(p.c)) end,
})

-- air spring with reservoir (FE_CONN_AIRSPRING): k1 bellows (static) [N/m], k2 reservoir
-- [N/m], c orifice damping [N s/m], kx / ky shear [N/m], cy lateral damping, kr bending (3)
connections.airspring = connections.define("airspring", {
  fields = { "k1", "k2", "c", "kx", "ky", "cy", "kr" },
  read = function(t, where)
    local p = { k1 = util.number(t, "k1", where, { positive = true, hint = "bellows vertical stiffness, N/m" }),
                k2 = nonneg(t, "k2", where, 0), c = nonneg(t, "c", where, 0),
                kx = nonneg(t, "kx", where, 0), ky = nonneg(t, "ky", where, 0), cy = nonneg(t, "cy", where, 0),
                kr = util.vector(t, "kr", 3, where, { nonneg = true, scalar = true, default = { 0, 0, 0 } }) }
    if p.k2 > 0 and p.c == 0 then util.fail("%s: a reservoir (k2) needs its orifice damping 'c' (N s/m)", where) end
    return p
  end,
  pack = function(p) return { k1 = p.k1, k2 = p.k2, c = p.c, kx = p.kx, ky = p.ky, cy = p.cy, kr = p.kr } end,
  describe = function(p)
    return string.format("k1 = %s k2 = %s c = %s ky = %s", fmt(p.k1), fmt(p.k2), fmt(p.c), fmt(p.ky))
  end,
})

-- inter-vehicle coupler and buffers (FE_CONN_COUPLER): dir from body a towards body b
-- (default -x: b behind a), draw gear slack [m] and k_draw [N/m], buffer_gap [m] and k_buffer
-- [N/m], c axial damping when engaged, k_transverse / c_transverse
connections.coupler = connections.define("coupler", {
  fields = { "dir", "slack", "k_draw", "buffer_gap", "k_buffer", "c", "k_transverse", "c_transverse" },
  read = function(t, where)
    return { dir = direction(t, "dir", where, { -1, 0, 0 }), slack = nonneg(t, "slack", where, 0),
             k_draw = util.number(t, "k_draw", where, { positive = true, hint = "draw gear stiffness, N/m" }),
             buffer_gap = nonneg(t, "buffer_gap", where, 0),
             k_buffer = util.number(t, "k_buffer", where, { positive = true, hint = "buffer stiffness, N/m" }),
             c = nonneg(t, "c", where, 0), k_transverse = nonneg(t, "k_transverse", where, 0),
             c_transverse = nonneg(t, "c_transverse", where, 0) }
  end,
  pack = function(p)
    return { dir = p.dir, slack = p.slack, k_draw = p.k_draw, buffer_gap = p.buffer_gap, k_buffer = p.k_buffer, c = p.c,
             k_transverse = p.k_transverse, c_transverse = p.c_transverse }
  end,
  mirror = dir_mirror("dir"),
  describe = function(p)
    return string.format("dir = %s slack = %s k_draw = %s buffer_gap = %s k_buffer = %s", util.fmtvec(p.dir),
                         fmt(p.slack), fmt(p.k_draw), fmt(p.buffer_gap), fmt(p.k_buffer))
  end,
})

---------------------------------------------------------------- saved connections

-- the constructor fields of saved parameters (Conn.params) that differ from the params themselves
local FROM_SAVED = {}
local LOADED = { is_connection = true }   -- stands for the loading connection while checking
local function friction_fields(t, has_load)
  if has_load then t.load_from = LOADED
  elseif t.gain == 0 or t.gain == nil then t.load, t.gain = nil, nil end
end
FROM_SAVED.friction, FROM_SAVED.friction_rotational, FROM_SAVED.friction_plane = friction_fields, friction_fields, friction_fields
function FROM_SAVED.damper(t)
  if (t.blowoff == 0 or t.blowoff == nil) and t.c2 == 0 then t.c2 = nil end
end
function FROM_SAVED.antiroll(t)
  if t.torsion == 0 or t.torsion == nil then
    for _, k in ipairs { "torsion", "arm", "span", "k_link" } do if t[k] == 0 then t[k] = nil end end
  else
    t.k_roll = nil
  end
end
function FROM_SAVED.rod(t) t.length = nil end

-- the parameters of a connection read from a model file, checked by the type's own constructor
-- (the same checks, and the same messages, as building it in Lua): raises naming the field
function connections.from_saved(kind, params, has_load)
  local where = "ferro." .. kind
  if type(params) ~= "table" then util.fail("%s: field 'params' must be a table, got %s", where, type(params)) end
  local t = {}
  for k, v in pairs(params) do t[k] = v end
  if FROM_SAVED[kind] then FROM_SAVED[kind](t, has_load) end
  local p = connections[kind](t).params
  if kind == "rod" then
    p.length = util.number(params, "length", where, { nonneg = true, default = 0, hint = "rod length, m" })
  end
  return p
end

return connections
