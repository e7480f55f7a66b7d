-- The vehicle DSL: bodies in VOCO's I.J.K hierarchy (carbody I, bogie I.J, wheelset I.J.K, body 0 =
-- the track), connections between them, symmetry and duplication as model operations, and the
-- plain-table spec that compiles to the C model. The expanded model is plain tables throughout.
local core = require "ferro.core"
local util = require "ferro.util"
local connections = require "ferro.connections"
local contact = require "ferro.contact"

local fail = util.fail
local Vehicle, Body, Conn = {}, {}, {}
Vehicle.__index, Body.__index, Conn.__index = Vehicle, Body, Conn
Vehicle.__name, Body.__name, Conn.__name = "ferro.Vehicle", "ferro.Body", "ferro.Conn"

local LEVEL = { track = 0, carbody = 1, bogie = 2, wheelset = 3 }
local LEVEL_NAME = { [0] = "track", "carbody", "bogie", "wheelset" }
local EPS = 1e-9
local XBUCKET = 1e-3   -- width of the buckets of body abscissae that find a body standing at x [m]

local function is_body(b) return getmetatable(b) == Body end
local index, children_at   -- the look-up tables of a vehicle (section duplication)

---------------------------------------------------------------- bodies

-- absolute CoG position of a body in the vehicle frame
local function body_pos(b)
  if b.level == 0 then return { 0, 0, 0 } end
  local x = b.x + (b.parent and body_pos(b.parent)[1] or 0)
  return { x, 0, b.level == LEVEL.wheelset and b.r0 or b.h }
end

function Body:pos() return body_pos(self) end

function Body:__tostring()
  if self.level == 0 then return "track (body 0)" end
  return string.format("%s %s", LEVEL_NAME[self.level], util.printable(self.name))
end

local function changed(v)
  v._model, v.equilibrium = nil, nil
end

local function add_body(v, b)
  b.vehicle = v
  b.is_body = true
  setmetatable(b, Body)
  v.bodies[#v.bodies + 1] = b
  v.by_name[b.name] = b
  changed(v)
  return b
end

local function read_inertial(t, where)
  return util.number(t, "mass", where, { positive = true, hint = "kg" }),
         util.vector(t, "inertia", 3, where, { positive = true })
end

-- the checked physical fields of a body of the level (the constructor's table t, or a body read
-- from a model file): mass, inertia, h, x, r0, flange_back; bare: a wheelset with no parent
local function body_fields(level, t, where, bare)
  local f = {}
  f.mass, f.inertia = read_inertial(t, where)
  if level == LEVEL.wheelset then
    f.x = util.number(t, "x", where, { default = bare and 0 or nil, hint = "position from the parent CoG, m" })
    f.r0 = util.number(t, "r0", where, { positive = true, hint = "nominal rolling radius, m" })
    f.flange_back = t.flange_back ~= nil and util.number(t, "flange_back", where, { positive = true }) or nil
  else
    f.h = util.number(t, "h", where, { hint = "CoG height above rail, m" })
    f.x = util.number(t, "x", where, { default = level == LEVEL.carbody and 0 or nil,
                                       hint = "position from the carbody CoG, m" })
  end
  return f
end

local CARBODY_FIELDS = util.set { "mass", "inertia", "h", "x" }
local BOGIE_FIELDS = util.set { "mass", "inertia", "h", "x" }
local WHEELSET_FIELDS = util.set { "mass", "inertia", "x", "r0", "wheel", "flange_back" }

function Vehicle:carbody(t)
  local where = "carbody"
  util.check_fields(t, CARBODY_FIELDS, where)
  local f = body_fields(LEVEL.carbody, t, where)
  local I = ((index(self).maxnum[self.track] or {})[LEVEL.carbody] or 0) + 1
  return add_body(self, { level = LEVEL.carbody, number = I, I = I, J = 0, K = 0, name = tostring(I),
    mass = f.mass, inertia = f.inertia, h = f.h, x = f.x })
end

function Body:bogie(t)
  local where = "bogie"
  if self.level ~= LEVEL.carbody then fail("bogie: only a carbody carries bogies (%s)", tostring(self)) end
  util.check_fields(t, BOGIE_FIELDS, where)
  local f = body_fields(LEVEL.bogie, t, where)
  local v, x = self.vehicle, f.x
  for _, b in ipairs(children_at(v, self, x)) do
    if b.level == LEVEL.bogie then fail("bogie: bogie %s already stands at x = %g", b.name, x) end
  end
  local J = ((index(v).maxnum[self] or {})[LEVEL.bogie] or 0) + 1
  return add_body(v, { level = LEVEL.bogie, parent = self, number = J, I = self.I, J = J, K = 0,
    name = self.I .. "." .. J, mass = f.mass, inertia = f.inertia, x = x, h = f.h })
end

-- a bare wheelset (no carbody, no bogie) is wheelset 0.0.K of the vehicle
function Vehicle:wheelset(t)
  return Body.wheelset(self.track, t)
end

function Body:wheelset(t)
  local where = "wheelset"
  if self.level ~= LEVEL.carbody and self.level ~= LEVEL.bogie and self.level ~= 0 then
    fail("wheelset: only a bogie or a carbody carries wheelsets (%s)", tostring(self))
  end
  util.check_fields(t, WHEELSET_FIELDS, where)
  local f = body_fields(LEVEL.wheelset, t, where, self.level == 0)
  local v, x = self.vehicle, f.x
  local parent = self.level > 0 and self or nil
  for _, b in ipairs(children_at(v, parent, x)) do
    fail("wheelset: wheelset %s already stands at x = %g", b.name, x)
  end
  local K = ((index(v).maxnum[parent or v.track] or {})[LEVEL.wheelset] or 0) + 1
  local J = self.level == LEVEL.bogie and self.J or 0
  local I = parent and self.I or 0
  return add_body(v, { level = LEVEL.wheelset, parent = parent, number = K, I = I, J = J, K = K,
    name = I .. "." .. J .. "." .. K, mass = f.mass, inertia = f.inertia, x = x,
    r0 = f.r0, wheel = t.wheel, flange_back = f.flange_back })
end

---------------------------------------------------------------- connections

local function unique_name(v, base)
  v._name_n = v._name_n or {}   -- the last suffix used for base: n copies cost n, not n^2
  local name, n = base, v._name_n[base] or 1
  if v.conn_by_name[name] then name = base .. "#" .. n end
  while v.conn_by_name[name] do
    n = n + 1
    name = base .. "#" .. n
  end
  v._name_n[base] = n
  return name
end

local function add_conn(v, c)
  c.is_connection = true
  setmetatable(c, Conn)
  c.name = unique_name(v, c.name)
  v.conns[#v.conns + 1] = c
  v.conn_by_name[c.name] = c
  changed(v)
  return c
end

function Conn:__tostring()
  local p = util.printable
  return string.format("%s %s (%s -> %s)", self.kind, p(self.name), p(self.a.name), p(self.b.name))
end

-- the body mirrored in x about a: same level and parent, at the mirrored x
local function mirror_body_x(v, a, b)
  local ax = body_pos(a)[1]
  local rel = body_pos(b)[1] - ax
  if a.level == 0 or math.abs(rel) < EPS then return b end
  for _, c in ipairs(v.bodies) do
    if c.level == b.level and c.parent == b.parent and math.abs(body_pos(c)[1] - ax + rel) < EPS then
      return c
    end
  end
  return nil
end

local function conn_base_name(proto, a, b)
  return (proto.name or proto.kind) .. "/" .. a.name .. "-" .. b.name
end

local function check_body_arg(v, b, which)
  if not is_body(b) then fail("connect: the %s body is %s, not a body", which, b == nil and "nil" or type(b)) end
  if b.vehicle ~= v then fail("connect: the %s body (%s) belongs to another vehicle", which, tostring(b)) end
end

local CONNECT_OPTS = util.set { "mirror", "name" }
local MIRRORS = { x = { "x" }, y = { "y" }, xy = { "x", "y", "xy" }, yx = { "x", "y", "xy" } }

-- v:connect(a, b, proto, { mirror = "y" | "x" | "xy", name = }) -> the connections made
function Vehicle:connect(a, b, proto, opts)
  opts = opts or {}
  util.check_fields(opts, CONNECT_OPTS, "connect options")
  check_body_arg(self, a, "first")
  check_body_arg(self, b, "second")
  if a == b then fail("connect: a connection joins two different bodies (%s twice)", tostring(a)) end
  if b.level == 0 then fail("connect: the track must be the first body of a connection") end
  if not connections.is_proto(proto) then
    fail("connect: third argument must be a connection such as ferro.spring{...}, got %s", type(proto))
  end
  local mirror = opts.mirror and MIRRORS[opts.mirror]
  if opts.mirror and not mirror then fail("connect: mirror must be \"x\", \"y\" or \"xy\", got %s", tostring(opts.mirror)) end
  local base = opts.name or proto.name
  local function make(bb, at, params, tag, axis)
    local name = (base or proto.kind) .. "/" .. a.name .. "-" .. bb.name .. (tag or "")
    -- a mirrored copy takes its load from the mirror of its loading connection, if there is one
    local load = proto.load_from
    if axis and load and load.mirrors and load.mirrors[axis] then load = load.mirrors[axis] end
    return add_conn(self, { kind = proto.kind, a = a, b = bb, at = at, params = params,
                            load_from = load, name = name })
  end
  local at = proto.at
  local has_y = opts.mirror and opts.mirror ~= "x"
  local has_x = opts.mirror and opts.mirror ~= "y"
  local xb = has_x and mirror_body_x(self, a, b)
  if has_x and not xb then fail("connect: no body mirrors %s in x about %s", tostring(b), tostring(a)) end
  if has_y and math.abs(at[2]) < EPS then
    fail("connect: %s lies on the symmetry plane y = 0 and cannot be mirrored in y", conn_base_name(proto, a, b))
  end
  if has_x and xb == b and math.abs(at[1]) < EPS then
    fail("connect: %s lies on the symmetry plane x = 0 and cannot be mirrored in x", conn_base_name(proto, a, b))
  end
  -- side tags: /L or /R for a y pair, /F or /B for an x pair between the same two bodies
  local function tag(p)
    local s = ""
    if has_y then s = s .. (p[2] >= 0 and "/L" or "/R") end
    if has_x and xb == b then s = s .. (p[1] >= 0 and "/F" or "/B") end
    return s
  end
  local made = { make(b, at, proto.params, tag(at)) }
  for _, axis in ipairs(mirror or {}) do
    local mat, params, bb = { at[1], at[2], at[3] }, proto.params, b
    if axis == "x" or axis == "xy" then
      bb, mat[1] = xb, -mat[1]
      params = connections.mirror(proto.kind, params, "x")
    end
    if axis == "y" or axis == "xy" then
      mat[2] = -mat[2]
      params = connections.mirror(proto.kind, params, "y")
    end
    made[#made + 1] = make(bb, mat, params, tag(mat), axis)
    made[1].mirrors = made[1].mirrors or {}
    made[1].mirrors[axis] = made[#made]
  end
  return table.unpack(made)
end

---------------------------------------------------------------- duplication

-- lookup tables kept up to date with v.bodies and v.conns (appended to only), so that duplicating
-- costs the size of the copy, not of the vehicle: children by parent (the track for carbodies),
-- the connections of each body, the largest number by parent and level, creation order
function index(v)
  local ix = v._index
  if not ix then
    ix = { nb = 0, nc = 0, children = {}, conns_of = {}, maxnum = {}, seq = {}, near = {} }
    v._index = ix
  end
  for i = ix.nb + 1, #v.bodies do
    local b = v.bodies[i]
    ix.seq[b] = i
    if b.level > 0 then
      local p = b.parent or v.track
      local kids = ix.children[p] or {}
      ix.children[p] = kids
      kids[#kids + 1] = b
      local m = ix.maxnum[p] or {}
      ix.maxnum[p] = m
      m[b.level] = math.max(m[b.level] or 0, b.number or 0)
      local nx = ix.near[p] or {}
      ix.near[p] = nx
      local key = math.floor(b.x / XBUCKET)
      nx[key] = nx[key] or {}
      table.insert(nx[key], b)
    end
  end
  ix.nb = #v.bodies
  for i = ix.nc + 1, #v.conns do
    local c = v.conns[i]
    ix.seq[c] = i
    for _, b in ipairs { c.a, c.b } do
      local l = ix.conns_of[b] or {}
      ix.conns_of[b] = l
      if l[#l] ~= c then l[#l + 1] = c end
    end
  end
  ix.nc = #v.conns
  return ix
end

-- the children of parent p (nil: the track) standing within EPS of x: a look-up in buckets of x
function children_at(v, p, x)
  local ix, found = index(v), {}
  local nx = ix.near[p or v.track] or {}
  local key = math.floor(x / XBUCKET)
  for k = key - 1, key + 1 do
    for _, b in ipairs(nx[k] or {}) do
      if math.abs(b.x - x) < EPS then found[#found + 1] = b end
    end
  end
  return found
end

local function by_creation(ix, list)
  table.sort(list, function(p, q) return ix.seq[p] < ix.seq[q] end)
  return list
end

-- all bodies of the subtree of root (root first, in creation order)
local function subtree(v, root)
  local ix = index(v)
  local inside, list, stack = { [root] = true }, {}, { root }
  while #stack > 0 do
    local b = table.remove(stack)
    for _, c in ipairs(ix.children[b] or {}) do
      if not inside[c] then inside[c] = true; list[#list + 1] = c; stack[#stack + 1] = c end
    end
  end
  by_creation(ix, list)
  table.insert(list, 1, root)
  return inside, list
end

-- the bodies of from's subtree mapped to their counterparts under `to` (list: to's subtree): from
-- itself to `to`, the others to the body of the same level, J and K (false: none)
local function counterparts(v, from, to, list)
  local by_jk, map = {}, {}
  for _, b in ipairs(list) do by_jk[b.level .. ":" .. b.J .. ":" .. b.K] = b end
  local from_inside, from_list = subtree(v, from)
  for _, b in ipairs(from_list) do
    local c = b == from and to or by_jk[b.level .. ":" .. b.J .. ":" .. b.K]
    map[b] = c or false
  end
  return from_inside, map
end

-- copies the bodies of root's subtree with root moved to x, and the connections inside the
-- subtree or from it to the track or to root's parent; `at` keeps the absolute attachment point
-- moved with the copy. chain (a carbody, root a carbody): the connections between root's subtree
-- and chain's are copied too, between the copy's subtree and root's, each body of chain's subtree
-- standing for its counterpart under root: the copy joins root as root joins chain
local function duplicate(v, root, x, make_root, chain)
  local inside, list = subtree(v, root)
  local prev, prev_map
  if chain then prev, prev_map = counterparts(v, chain, root, list) end
  local dx = x - root.x
  local map = {}
  map[root] = make_root()
  for i = 2, #list do
    local b = list[i]
    local parent = map[b.parent]
    local copy = { level = b.level, parent = parent, number = b.number, I = parent.I,
      J = b.level == LEVEL.bogie and b.number or (parent.level == LEVEL.bogie and parent.J or 0),
      K = b.level == LEVEL.wheelset and b.number or 0, mass = b.mass,
      inertia = { table.unpack(b.inertia) }, x = b.x, h = b.h, r0 = b.r0, wheel = b.wheel,
      flange_back = b.flange_back }
    if copy.level == LEVEL.bogie then copy.name = copy.I .. "." .. copy.J
    else copy.name = copy.I .. "." .. copy.J .. "." .. copy.K end
    map[b] = add_body(v, copy)
  end
  local outside_ok = { [v.track] = true }
  if root.parent then outside_ok[root.parent] = true end
  local conns, seen, ix = {}, {}, index(v)
  for _, b in ipairs(list) do
    for _, c in ipairs(ix.conns_of[b] or {}) do
      if not seen[c] then seen[c] = true; conns[#conns + 1] = c end
    end
  end
  by_creation(ix, conns)
  local cmap = {}
  local function image(b)   -- the body a copied connection joins in place of b
    if inside[b] then return map[b] end
    if prev and prev[b] then
      local c = prev_map[b]
      if not c then
        fail("duplicate: car %s chained to car %s: %s has no counterpart (same level, J and K) in car %s",
             root.name, chain.name, tostring(b), root.name)
      end
      return c
    end
    return b
  end
  for _, c in ipairs(conns) do
    local ia, ib = inside[c.a], inside[c.b]
    local pa, pb = prev and prev[c.a], prev and prev[c.b]
    if (ia or ib) and (ia or pa or outside_ok[c.a]) and (ib or pb or outside_ok[c.b]) then
      local a2, b2 = image(c.a), image(c.b)
      local at = { c.at[1], c.at[2], c.at[3] }
      if c.a.level ~= 0 then  -- absolute point moves with the copy
        at[1] = body_pos(c.a)[1] + c.at[1] + dx - body_pos(a2)[1]
      end
      local name = c.name:gsub("/" .. c.a.name:gsub("%.", "%%.") .. "%-" .. c.b.name:gsub("%.", "%%.") ,
                               "/" .. a2.name .. "-" .. b2.name, 1)
      cmap[c] = add_conn(v, { kind = c.kind, a = a2, b = b2, at = at, params = c.params,
                              load_from = c.load_from, name = name })
    end
  end
  for _, c in pairs(cmap) do  -- a copied load keeps following the copy of its source
    if c.load_from and cmap[c.load_from] then c.load_from = cmap[c.load_from] end
  end
  return map[root]
end

local DUP_FIELDS = util.set { "x", "chain" }

function Body:duplicate(t)
  local v = self.vehicle
  util.check_fields(t, DUP_FIELDS, "duplicate")
  local x = util.number(t, "x", "duplicate", { hint = "position of the copy" })
  -- the copy may not stand where a body of the same kind under the same parent already is
  local ix = index(v)
  for _, b in ipairs(self.level > 0 and children_at(v, self.parent, x) or {}) do
    if b.level == self.level or self.level == LEVEL.wheelset then
      fail("duplicate: the copy of %s would collide with %s at x = %g", tostring(self), tostring(b), x)
    end
  end
  local chain = t.chain
  if chain ~= nil then
    if self.level ~= LEVEL.carbody then fail("duplicate: field 'chain' joins carbodies; %s is not one", tostring(self)) end
    if not is_body(chain) or chain.vehicle ~= v or chain.level ~= LEVEL.carbody or chain == self then
      fail("duplicate: field 'chain' must be another carbody of the same vehicle (the car before %s), got %s",
           tostring(self), is_body(chain) and tostring(chain) or type(chain))
    end
  end
  if self.level == LEVEL.bogie then
    return duplicate(v, self, x, function()
      local J = (ix.maxnum[self.parent] or {})[LEVEL.bogie] + 1
      return add_body(v, { level = LEVEL.bogie, parent = self.parent, number = J, I = self.I, J = J, K = 0,
        name = self.I .. "." .. J, mass = self.mass, inertia = { table.unpack(self.inertia) },
        x = x, h = self.h })
    end)
  elseif self.level == LEVEL.carbody then
    return duplicate(v, self, x, function()
      local I = (ix.maxnum[v.track] or {})[LEVEL.carbody] + 1
      return add_body(v, { level = LEVEL.carbody, number = I, I = I, J = 0, K = 0, name = tostring(I),
        mass = self.mass, inertia = { table.unpack(self.inertia) }, x = x, h = self.h })
    end, chain)
  elseif self.level == LEVEL.wheelset then
    return duplicate(v, self, x, function()
      local p = self.parent
      local K = (ix.maxnum[p or v.track] or {})[LEVEL.wheelset] + 1
      return add_body(v, { level = LEVEL.wheelset, parent = p, number = K, I = self.I, J = self.J, K = K,
        name = self.I .. "." .. self.J .. "." .. K, mass = self.mass,
        inertia = { table.unpack(self.inertia) }, x = x, r0 = self.r0, wheel = self.wheel,
        flange_back = self.flange_back })
    end)
  end
  fail("duplicate: the track cannot be duplicated")
end

---------------------------------------------------------------- spec and compile

-- the plain-table spec handed to core.compile (bodies in order, track first)
function Vehicle:spec()
  local index = {}
  local bodies = {}
  for i, b in ipairs(self.bodies) do
    index[b] = i - 1
    bodies[i] = { name = b.level == 0 and "track" or b.name, level = b.level,
      parent = b.parent and index[b.parent] or -1, ijk = { b.I or 0, b.J or 0, b.K or 0 },
      mass = b.mass or 0, inertia = b.inertia or { 0, 0, 0 }, pos = body_pos(b), r0 = b.r0 or 0 }
  end
  local cindex = {}
  for i, c in ipairs(self.conns) do cindex[c] = i - 1 end
  local conns = {}
  for i, c in ipairs(self.conns) do
    if c.load_from and not cindex[c.load_from] then
      fail("connection %s: load_from names a connection of another vehicle", c.name)
    end
    conns[i] = { name = c.name, type = c.kind, a = index[c.a], b = index[c.b],
      at = c.at, par = connections.pack(c.kind, c.params), load = c.load_from and cindex[c.load_from] or -1 }
  end
  return { bodies = bodies, conns = conns, equilibrium = self.equilibrium, option = self.option }
end

-- the compiled C model (cached until the vehicle changes)
function Vehicle:model()
  if not self._model then
    local ok, m = pcall(core.compile, self:spec())
    if not ok then fail("vehicle %s: %s", self.name, tostring(m)) end
    self._model = m
  end
  return self._model
end

local Report = {}
Report.__index = Report
function Report:__tostring()
  return string.format("equilibrium in %d iterations (%.3g s at dt = %.3g s): residual %.3g of the weight, kinetic energy %.3g J",
                       self.iterations, self.time, self.dt, self.residual, self.kinetic)
end

-- plausible bounds of the equilibration options [s, s, s, -]
local EQUIL_MAX = { tau = 100, tmax = 3600, dt = 0.1, tol = 1 }

-- static equilibrium (doc/theory.md, "Equilibration"); stored in the vehicle and saved with it
-- with contact = "multi-hertz" | "cone" the wheelsets stand on their rails (track = ferro.track{},
-- creep, mu, contact_options as for ferro.simulation) instead of only on their connections
function Vehicle:equilibrate(opts)
  opts = opts or {}
  util.check_fields(opts, util.set { "tau", "tmax", "dt", "tol", "contact", "track", "creep", "mu",
                                     "contact_options" }, "equilibrate")
  for key, max in pairs(EQUIL_MAX) do   -- nil: the engine's default
    if opts[key] ~= nil then util.number(opts, key, "equilibrate", { positive = true, max = max }) end
  end
  local setup
  if opts.contact then
    local track = opts.track or contact.track {}
    if not contact.is_track(track) then fail("equilibrate: field 'track' must be a ferro.track") end
    setup = contact.for_vehicle(self, track, opts.contact, opts.creep, opts.mu, opts.contact_options, "equilibrate")
  end
  self.equilibrium = nil
  self._model = nil
  local m = self:model()
  local ok, report = pcall(m.equilibrate, m, { tau = opts.tau, tmax = opts.tmax, dt = opts.dt, tol = opts.tol }, setup)
  if not ok then fail("vehicle %s: %s", self.name, tostring(report)) end
  self.equilibrium = m:equilibrium()
  self.equilibrium.contact = opts.contact
  self.equilibrium_report = setmetatable(report, Report)
  return self.equilibrium_report
end

-- static force of a connection at equilibrium: { Fx, Fy, Fz, Mx, My, Mz }
function Vehicle:preload(conn)
  local c = conn
  if type(conn) == "string" then c = self.conn_by_name[conn] end
  if not c then fail("preload: no connection %s", tostring(conn)) end
  if not self.equilibrium then fail("preload: the vehicle has not been equilibrated") end
  local i
  for k, cc in ipairs(self.conns) do if cc == c then i = k end end
  local f = {}
  for k = 1, 6 do f[k] = self.equilibrium.f0[6 * (i - 1) + k] end
  return f
end

-- static displacement of a body at equilibrium: { x, y, z, phi, chi, psi }
function Vehicle:static(body)
  local b = type(body) == "string" and self.by_name[body] or body
  if not is_body(b) then fail("static: no body %s", tostring(body)) end
  if not self.equilibrium then fail("static: the vehicle has not been equilibrated") end
  local i
  for k, bb in ipairs(self.bodies) do if bb == b then i = k - 1 end end
  local q = {}
  for k = 1, 6 do q[k] = self.equilibrium.qpos0[6 * i + k] end
  return q
end

function Vehicle:body(name)
  return self.by_name[name]
end

function Vehicle:connection(name)
  return self.conn_by_name[name]
end

---------------------------------------------------------------- printing

-- the car (carbody number I) a body belongs to, 0 for the track and bare wheelsets
local function car_of(b) return b.level > 0 and b.I or 0 end

function Vehicle:__tostring()
  local out = {}
  local nb = #self.bodies - 1
  local ncar = (index(self).maxnum[self.track] or {})[LEVEL.carbody] or 0
  out[1] = string.format("vehicle %s: %d bodies, %d DOF, %d connections%s%s", util.show(self.name), nb, 6 * nb,
                         #self.conns, ncar > 1 and string.format(", %d cars", ncar) or "",
                         self.equilibrium and ", equilibrated" or "")
  local kids = {}           -- children in creation order, built once: printing costs the model's size
  for _, b in ipairs(self.bodies) do
    if b.level > 0 then
      local p = b.parent or self.track
      kids[p] = kids[p] or {}
      table.insert(kids[p], b)
    end
  end
  local shared = {}         -- a bogie that carries another car too (a Jacobs bogie): those cars
  for _, c in ipairs(self.conns) do
    for _, e in ipairs { { c.a, c.b }, { c.b, c.a } } do
      local bog, other = e[1], e[2]
      if bog.level == LEVEL.bogie and other.level == LEVEL.carbody and other.I ~= bog.I then
        local l = shared[bog] or { seen = {} }
        shared[bog] = l
        if not l.seen[other.I] then l.seen[other.I] = true; l[#l + 1] = other.I end
      end
    end
  end
  local function walk(parent, indent)
    for _, b in ipairs(kids[parent] or {}) do
      local p = body_pos(b)
      out[#out + 1] = string.format("%s%-8s %-8s x = %-7.4g z = %-6.4g m = %-7.6g kg  I = %s%s%s", indent,
        util.printable(b.name), LEVEL_NAME[b.level], p[1], p[3], b.mass, util.fmtvec(b.inertia),
        b.r0 and string.format("  r0 = %g", b.r0) or "",
        shared[b] and ("  shared with car " .. table.concat(shared[b], ", ")) or "")
      walk(b, indent .. "  ")
    end
  end
  out[#out + 1] = "  track    (body 0)"
  walk(self.track, "  ")
  local inner, between = {}, {}
  for _, c in ipairs(self.conns) do
    local ca, cb = car_of(c.a), car_of(c.b)
    table.insert((ca ~= cb and ca > 0 and cb > 0) and between or inner, c)
  end
  local function conn_lines(list)
    for _, c in ipairs(list) do
      local def = connections.types[c.kind]
      local p = util.printable
      out[#out + 1] = string.format("    %-28s %-7s %s -> %s at %s  %s", p(c.name), c.kind, p(c.a.name), p(c.b.name),
        util.fmtvec(c.at), def.describe and def.describe(c.params) or "")
    end
  end
  if #inner > 0 then out[#out + 1] = "  connections:" end
  conn_lines(inner)
  if #between > 0 then out[#out + 1] = "  connections between cars:" end
  conn_lines(between)
  return table.concat(out, "\n")
end

---------------------------------------------------------------- saving and loading

local FORMAT = "ferro-model"

-- the whole expanded model as plain data
function Vehicle:data()
  local bodies, conns = {}, {}
  local index = {}
  for i, b in ipairs(self.bodies) do index[b] = i - 1 end
  for i, b in ipairs(self.bodies) do
    if b.level > 0 then
      bodies[#bodies + 1] = { name = b.name, level = b.level, parent = b.parent and index[b.parent] or -1,
        number = b.number, I = b.I, J = b.J, K = b.K, mass = b.mass, inertia = b.inertia, x = b.x,
        h = b.h, r0 = b.r0, flange_back = b.flange_back,
        wheel = type(b.wheel) == "table" and b.wheel.describe and b.wheel:describe() or nil }
    end
  end
  local cindex = {}
  for i, c in ipairs(self.conns) do cindex[c] = i end
  for _, c in ipairs(self.conns) do
    conns[#conns + 1] = { name = c.name, kind = c.kind, a = index[c.a], b = index[c.b], at = c.at,
      params = c.params, load_from = c.load_from and cindex[c.load_from] or nil }
  end
  return { format = FORMAT, version = 1, name = self.name, bodies = bodies, conns = conns,
           equilibrium = self.equilibrium, option = self.option }
end

-- the model written whole to a temporary file beside path, then renamed over it (core.save_file):
-- a full disk or a refused write raises an error naming the file and leaves any earlier file whole
function Vehicle:save(path)
  if type(path) ~= "string" then fail("save: expected a file name") end
  local text = "-- ferro model file: plain data, read by ferro.load without running any code\n" ..
               "return " .. util.serialise(self:data()) .. "\n"
  local ok, err = pcall(core.save_file, path, text)
  if not ok then fail("save: %s", tostring(err)) end
  return path
end

local vehicle = {}

function vehicle.new(t)
  t = t or {}
  util.check_fields(t, util.set { "name", "gravity" }, "ferro.vehicle")
  local v = setmetatable({ name = t.name or "vehicle", bodies = {}, by_name = {}, conns = {},
                           conn_by_name = {} }, Vehicle)
  if t.gravity ~= nil then v.option = { gravity = util.number(t, "gravity", "ferro.vehicle") } end
  v.track = add_body(v, { level = 0, name = "track", number = 0 })
  return v
end

-- the message of an error raised by util.fail, without the position it points at
local function bare(msg)
  return (tostring(msg):gsub("^[^\n:]+:%d+: ", "", 1))
end

-- t[key] as an integer in [lo, hi] (a model file's index or count)
local function integer(t, key, where, lo, hi, what)
  local v = t[key]
  if math.type(v) ~= "integer" and not (util.finite(v) and v == math.floor(v)) then
    fail("%s: field '%s' must be an integer%s, got %s", where, key, what and (" (" .. what .. ")") or "", util.show(v))
  end
  if v < lo or v > hi then
    fail("%s: field '%s' = %s is out of range: %s between %d and %d", where, key, util.show(v), what or "expected", lo, hi)
  end
  return math.tointeger(v)
end

local SAVED_FIELDS = util.set { "format", "version", "name", "bodies", "conns", "equilibrium", "option" }
local SAVED_BODY = util.set { "name", "level", "parent", "number", "I", "J", "K", "mass", "inertia", "x", "h", "r0",
                              "flange_back", "wheel" }
local SAVED_CONN = util.set { "name", "kind", "a", "b", "at", "params", "load_from" }
local SAVED_OPTION = util.set { "dt", "gravity", "max_disp", "max_angle" }
local SAVED_EQUIL = util.set { "qpos0", "rail0", "d0", "f0", "contact" }
-- the parent level a body of each level may have (nil: none)
local PARENT_OK = { [LEVEL.carbody] = { [-1] = true }, [LEVEL.bogie] = { [LEVEL.carbody] = true },
                    [LEVEL.wheelset] = { [-1] = true, [LEVEL.carbody] = true, [LEVEL.bogie] = true } }

local function list(t, key, where)
  local v = t[key]
  if v == nil then return {} end
  if type(v) ~= "table" then fail("%s: field '%s' must be a list of tables, got %s", where, key, type(v)) end
  for k in pairs(v) do
    if math.type(k) ~= "integer" or k < 1 or k > #v then fail("%s: field '%s' must be a list (key %s)", where, key, util.show(k)) end
  end
  return v
end

local function load_body(v, i, b, byindex, where, opts)
  local w = string.format("%s: body %d", where, i)
  util.check_fields(b, SAVED_BODY, w)
  if type(b.name) ~= "string" or b.name == "" then fail("%s: field 'name' must be a non-empty string, got %s", w, util.show(b.name)) end
  w = string.format("%s: body %s", where, util.printable(b.name))
  if v.by_name[b.name] then fail("%s: field 'name': a body of this name already exists", w) end
  local level = integer(b, "level", w, LEVEL.carbody, LEVEL.wheelset, "1 carbody, 2 bogie, 3 wheelset")
  local pi = integer(b, "parent", w, -1, i - 1, "an earlier body, or -1")
  local parent = pi >= 0 and byindex[pi] or nil
  if pi == 0 or not PARENT_OK[level][parent and parent.level or -1] then
    fail("%s: field 'parent': a %s cannot hang from %s", w, LEVEL_NAME[level], parent and tostring(parent) or "the track")
  end
  local f = body_fields(level, b, w, parent == nil)
  local wheel
  if b.wheel ~= nil then
    if level ~= LEVEL.wheelset then fail("%s: field 'wheel': only a wheelset has a wheel profile", w) end
    if type(b.wheel) ~= "table" then fail("%s: field 'wheel' must be a profile description", w) end
    if b.wheel.file ~= nil and not opts.allow_files then
      fail("%s: field 'wheel' reads the profile file %s: a model file opens no other file unless "
           .. "ferro.load(path, { allow_files = true })", w, util.show(b.wheel.file))
    end
    local ok, p = pcall(contact.profile.from_spec, b.wheel)
    if not ok then fail("%s: field 'wheel': %s", w, bare(p)) end
    wheel = p
  end
  return add_body(v, { level = level, parent = parent,
    number = integer(b, "number", w, 0, 1e6), I = integer(b, "I", w, 0, 1e6), J = integer(b, "J", w, 0, 1e6),
    K = integer(b, "K", w, 0, 1e6), name = b.name, mass = f.mass, inertia = f.inertia, x = f.x, h = f.h, r0 = f.r0,
    flange_back = f.flange_back, wheel = wheel })
end

local function load_conn(v, i, c, byindex, nconn, where)
  local w = string.format("%s: connection %d", where, i)
  util.check_fields(c, SAVED_CONN, w)
  if type(c.name) ~= "string" or c.name == "" then fail("%s: field 'name' must be a non-empty string, got %s", w, util.show(c.name)) end
  w = string.format("%s: connection %s", where, util.printable(c.name))
  if v.conn_by_name[c.name] then fail("%s: field 'name': a connection of this name already exists", w) end
  if type(c.kind) ~= "string" or not connections.types[c.kind] then
    fail("%s: field 'kind' must be a connection type, got %s", w, util.show(c.kind))
  end
  local nb = #v.bodies - 1
  local a = byindex[integer(c, "a", w, 0, nb, "a body index")]
  local b = byindex[integer(c, "b", w, 1, nb, "a body index other than the track")]
  if a == b then fail("%s: fields 'a' and 'b' name the same body %s", w, b.name) end
  if c.load_from ~= nil then
    local lf = integer(c, "load_from", w, 1, nconn, "another connection")
    if lf == i then fail("%s: field 'load_from' names the connection itself", w) end
  end
  local ok, params = pcall(connections.from_saved, c.kind, c.params, c.load_from ~= nil, util.vector(c, "at", 3, w))
  if not ok then fail("%s: %s", w, bare(params)) end
  local conn = add_conn(v, { kind = c.kind, a = a, b = b, at = util.vector(c, "at", 3, w), params = params,
                             name = c.name })
  if conn.name ~= c.name then fail("%s: field 'name': a connection of this name already exists", w) end
  return conn
end

local function load_option(d, where)
  if d.option == nil then return nil end
  local w = where .. ": option"
  util.check_fields(d.option, SAVED_OPTION, w)
  local o = {}
  for k in pairs(SAVED_OPTION) do
    if d.option[k] ~= nil then o[k] = util.number(d.option, k, w, { positive = k ~= "gravity", nonneg = true }) end
  end
  return o
end

local function load_equilibrium(d, where)
  if d.equilibrium == nil then return nil end
  local w = where .. ": equilibrium"
  util.check_fields(d.equilibrium, SAVED_EQUIL, w)
  local e = {}
  for k in pairs(SAVED_EQUIL) do
    local x = d.equilibrium[k]
    if k == "contact" then
      if x ~= nil and type(x) ~= "string" then fail("%s: field 'contact' must be a string", w) end
      e.contact = x
    elseif x ~= nil then
      local l = list(d.equilibrium, k, w)
      e[k] = util.vector(d.equilibrium, k, #l, w)
    end
  end
  return e
end

-- rebuilds a vehicle from the data of Vehicle:data (a loaded model file), checking each field as
-- the DSL's constructors do; opts.allow_files: profiles may be read from the files they name
function vehicle.from_data(d, where, opts)
  where, opts = where or "model", opts or {}
  if type(d) ~= "table" or d.format ~= FORMAT then fail("%s: not a ferro model (format field missing)", where) end
  util.check_fields(d, SAVED_FIELDS, where)
  if d.version ~= nil and d.version ~= 1 then fail("%s: field 'version' = %s: this ferro reads version 1", where, util.show(d.version)) end
  if d.name ~= nil and type(d.name) ~= "string" then fail("%s: field 'name' must be a string", where) end
  local v = vehicle.new { name = d.name }
  v.option = load_option(d, where)
  local byindex = { [0] = v.track }
  local limits = core.limits()
  if #list(d, "bodies", where) > limits.bodies then
    fail("%s: field 'bodies' has %d bodies, at most %d", where, #d.bodies, limits.bodies)
  end
  if #list(d, "conns", where) > limits.connections then
    fail("%s: field 'conns' has %d connections, at most %d", where, #d.conns, limits.connections)
  end
  for i, b in ipairs(list(d, "bodies", where)) do
    if type(b) ~= "table" then fail("%s: body %d is not a table", where, i) end
    byindex[i] = load_body(v, i, b, byindex, where, opts)
  end
  local conns = list(d, "conns", where)
  local made = {}
  for i, c in ipairs(conns) do
    if type(c) ~= "table" then fail("%s: connection %d is not a table", where, i) end
    made[i] = load_conn(v, i, c, byindex, #conns, where)
  end
  for i, c in ipairs(conns) do
    if c.load_from then made[i].load_from = made[c.load_from] end
  end
  v.equilibrium = load_equilibrium(d, where)
  local ok, msg = pcall(v.model, v)          -- the engine's own checks, with the file named
  if not ok then fail("%s: %s", where, bare(msg)) end
  return v
end

vehicle.Vehicle, vehicle.Body, vehicle.Conn = Vehicle, Body, Conn
vehicle.is_body = is_body
return vehicle
