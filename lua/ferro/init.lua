-- The ferro library: the table returned by require "ferro" (and the global `ferro` in the binary).
-- It gathers the DSL: vehicles, connections, tracks, simulations, model files and named models.
local core = require "ferro.core"
local util = require "ferro.util"
local vehicle = require "ferro.vehicle"
local connections = require "ferro.connections"
local simulation = require "ferro.simulation"
local contact = require "ferro.contact"
local track = require "ferro.track"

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
ferro.pretty = require "ferro.pretty"

-- ferro.load(path): a saved model file, read as text in an empty environment (it cannot run code)
function ferro.load(path)
  if type(path) ~= "string" then util.fail("ferro.load: expected a file name") end
  local f, err = io.open(path, "r")
  if not f then util.fail("ferro.load: %s", err) end
  local text = f:read("a")
  f:close()
  local chunk, perr = load(text, "@" .. path, "t", {})
  if not chunk then util.fail("ferro.load: %s", perr) end
  -- a model file is data: stop it if it loops instead of returning its table
  local co = coroutine.create(chunk)
  debug.sethook(co, function() error(path .. ": a model file must only return data", 2) end, "", 1e7)
  local ok, data = coroutine.resume(co)
  if not ok then util.fail("ferro.load: %s", tostring(data)) end
  return vehicle.from_data(data, path)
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
