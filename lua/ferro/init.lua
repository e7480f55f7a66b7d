-- The ferro library: the table returned by require "ferro" (and the global `ferro` in the binary).
-- It gathers the DSL: vehicles, connections, tracks, simulations, model files and named models.
local core = require "ferro.core"
local util = require "ferro.util"
local vehicle = require "ferro.vehicle"
local connections = require "ferro.connections"
local simulation = require "ferro.simulation"
local contact = require "ferro.contact"
local track = require "ferro.track"
local datafile = require "ferro.datafile"

local ferro = { version = core.version, core = core }

ferro.vehicle = vehicle.new
ferro.simulation = simulation.new
ferro.spring = connections.spring
ferro.profile = contact.profile
ferro.contact_geometry = contact.geometry
ferro.track = track.new
ferro.track_from_spec = track.from_spec
for _, kind in ipairs { "straight", "transition", "curve", "vertical", "gauge", "irregularities" } do
  ferro[kind] = track[kind]
end
for kind in pairs(connections.registry) do   -- every type of the engine's registry (conn.h)
  ferro[kind] = connections[kind] or error("connection type '" .. kind .. "' has no Lua constructor")
end
ferro.util = util
local stability = require "ferro.stability"
ferro.root_locus = stability.root_locus
ferro.critical_speed = stability.critical_speed
ferro.campaign = require("ferro.campaign").new   -- parameter sweeps, one process a case (doc/campaigns.md)
ferro.pretty = require "ferro.pretty"
ferro.plot = require "ferro.plot"
ferro.metadata = require("ferro.meta").read
ferro.help = require "ferro.help"
ferro.bifurcation = require "ferro.bifurcation"       -- nonlinear critical speed: ramp, ladder, diagrams
ferro.nonlinear_critical_speed = ferro.bifurcation.critical_speed
ferro.contact_table = require "ferro.contact_table"   -- pre-computed contact tables: read, write
local series = require "ferro.series"
ferro.read = series.read
ferro.series = series.new
ferro.assess = require "ferro.assess"

-- ferro.load(path, { allow_files = true }): a saved model file, read as data by a parser that runs
-- no code (ferro.datafile); every field is checked as the DSL checks it. Profiles read from other
-- files (wheel = { file = ... }) are refused unless allow_files is true.
local LOAD_OPTS = util.set { "allow_files" }
function ferro.load(path, opts)
  if type(path) ~= "string" then util.fail("ferro.load: expected a file name") end
  opts = opts or {}
  util.check_fields(opts, LOAD_OPTS, "ferro.load")
  local ok, data = pcall(datafile.load, path)
  if not ok then util.fail("ferro.load: %s", type(data) == "table" and data.msg or tostring(data)) end
  return vehicle.from_data(data, path, { allow_files = opts.allow_files == true })
end

-- environment of model scripts: the standard globals and ferro, undefined names are errors
local function strict_env()
  local env = { ferro = ferro }
  return setmetatable(env, {
    __index = function(_, k)
      local v = _G[k]
      if v == nil then error("undefined global '" .. tostring(k) .. "'", 2) end
      return v
    end,
    __newindex = function(_, k)
      error("assignment to undefined global '" .. tostring(k) .. "' (declare it local)", 2)
    end,
  })
end
ferro.strict_env = strict_env

ferro.model_path = os.getenv("FERRO_MODELS") or "models"

-- the folders ferro.model searches, in order: ferro.model_path (FERRO_MODELS, else ./models), then
-- beside the binary or module (a checkout), then the installed share/lua/5.4/ferro/models of its
-- prefix (make install, luarocks); last, ferro/models/<name>.lua along package.path
function ferro.model_dirs()
  local dirs = { ferro.model_path }
  local lib = core.library_path and core.library_path()
  local dir = lib and lib:match("^(.*)/[^/]*$")
  local function up(d, n)   -- d without its last n components
    for _ = 1, n do d = d:match("^(.*)/[^/]*$") or "" end
    return d
  end
  if dir then
    dirs[#dirs + 1] = dir .. "/models"
    dirs[#dirs + 1] = up(dir, 1) .. "/share/lua/5.4/ferro/models"   -- <prefix>/bin/ferro
    dirs[#dirs + 1] = up(dir, 3) .. "/share/lua/5.4/ferro/models"   -- <prefix>/lib/lua/5.4/ferro.so
  end
  return dirs
end

local function readable(path)
  local f = io.open(path, "r")
  if f then f:close() end
  return f ~= nil
end

local function find_model(name)
  if name:find("%.lua$") or name:find("/") then return name end
  local tried = {}
  for _, d in ipairs(ferro.model_dirs()) do
    local path = d .. "/" .. name .. ".lua"
    if readable(path) then return path end
    tried[#tried + 1] = path
  end
  local path = package.searchpath("ferro.models." .. name, package.path)
  if path then return path end
  util.fail("ferro.model: no model '%s' (looked for %s, and ferro/models/%s.lua along package.path); "
            .. "FERRO_MODELS names a folder of models", name, table.concat(tried, ", "), name)
end

local function option_names(options)
  local names = {}
  for k in pairs(options) do names[#names + 1] = k end
  table.sort(names)
  return names
end

-- a model's options read through a proxy that notes each name the model reads (models that do not
-- declare their options: an option never read is then an error)
local function watched(opts)
  local read = {}
  local proxy = setmetatable({}, {
    __index = function(_, k) read[k] = true; return opts[k] end,
    __newindex = function(_, k, val) read[k] = true; opts[k] = val end,
    __pairs = function() for k in pairs(opts) do read[k] = true end; return next, opts, nil end,
  })
  return proxy, read
end

-- ferro.model(name, opts): a vehicle from <dir>/<name>.lua (ferro.model_dirs), which returns
-- function(opts) -> vehicle (and any parts it hands back) and, optionally, a table of its options
-- { name = "what it does" }.
-- Options are checked like every constructor's fields: a name the model does not know is an error
function ferro.model(name, opts)
  if type(name) ~= "string" then util.fail("ferro.model: expected a model name") end
  if opts ~= nil and type(opts) ~= "table" then util.fail("ferro.model: expected a table of options, got %s", type(opts)) end
  opts = opts or {}
  local path = find_model(name)
  local chunk, err = loadfile(path, "t", strict_env())
  if not chunk then util.fail("ferro.model: %s", err) end
  local make, options = chunk()
  if type(make) ~= "function" then util.fail("ferro.model: %s must return function(opts) -> vehicle", path) end
  local where = string.format("ferro.model(%q)", name)
  local made
  if options ~= nil then
    if type(options) ~= "table" then util.fail("ferro.model: %s: its second value must be a table of options", path) end
    local allowed = util.set(option_names(options))
    util.check_fields(opts, allowed, where)
    made = table.pack(make(opts))
  else
    local proxy, read = watched(opts)
    made = table.pack(make(proxy))
    for k in pairs(opts) do
      if not read[k] then util.fail("%s: unknown option '%s' (the model does not use it)", where, tostring(k)) end
    end
  end
  local v = made[1]
  if type(v) == "table" and v.model then   -- what made it, for the metadata of recordings
    v.made_by = { name = name, file = path, options = require("ferro.meta").plain(opts, 0),
                  option_docs = options }
  end
  return table.unpack(made, 1, made.n)     -- a model may return more than its vehicle (its parts)
end

return ferro
