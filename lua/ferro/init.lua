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
ferro.campaign = require("ferro.campaign").new   -- parameter sweeps, one process a case (doc/campaigns.md)
ferro.pretty = require "ferro.pretty"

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

-- ferro.model(name, opts): models/<name>.lua returns function(opts) -> vehicle
function ferro.model(name, opts)
  if type(name) ~= "string" then util.fail("ferro.model: expected a model name") end
  local path = name:find("%.lua$") and name or (ferro.model_path .. "/" .. name .. ".lua")
  local chunk, err = loadfile(path, "t", strict_env())
  if not chunk then util.fail("ferro.model: %s", err) end
  local make = chunk()
  if type(make) ~= "function" then util.fail("ferro.model: %s must return function(opts) -> vehicle", path) end
  return make(opts or {})
end

return ferro
