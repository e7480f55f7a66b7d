-- What made a recording: the sidecar file <recording>.meta.json written beside every CSV that
-- sim:record opens (model and its options, track, speed, dt, contact model, irregularities and
-- their seed, sampling, channels with units, ferro version), as JSON that any tool reads.
local core = require "ferro.core"
local util = require "ferro.util"

local meta = {}

local function json_string(s)
  return '"' .. tostring(s):gsub('[%c"\\]', function(c)
    local named = { ['"'] = '\\"', ["\\"] = "\\\\", ["\n"] = "\\n", ["\t"] = "\\t", ["\r"] = "\\r" }
    return named[c] or string.format("\\u%04x", c:byte())
  end) .. '"'
end

-- JSON text of a plain value: tables with 1..n are arrays, others objects with sorted keys;
-- functions and userdata as their text, non-finite numbers as null
local function encode(v, indent, out, seen)
  local tv = type(v)
  if tv == "nil" then out[#out + 1] = "null"
  elseif tv == "boolean" then out[#out + 1] = tostring(v)
  elseif tv == "number" then
    if math.type(v) == "integer" then out[#out + 1] = string.format("%d", v)
    elseif util.finite(v) then   -- the shortest text that reads back to the same double
      local txt = string.format("%.15g", v)
      if tonumber(txt) ~= v then txt = string.format("%.17g", v) end
      out[#out + 1] = txt
    else out[#out + 1] = "null" end
  elseif tv == "table" and not seen[v] and getmetatable(v) == nil then
    seen[v] = true
    local n, keys = #v, {}
    for k in pairs(v) do
      if not (math.type(k) == "integer" and k >= 1 and k <= n) then keys[#keys + 1] = tostring(k) end
    end
    table.sort(keys)
    local inner = indent .. "  "
    if #keys == 0 then
      local flat = true
      for i = 1, n do flat = flat and type(v[i]) ~= "table" end
      out[#out + 1] = "["
      for i = 1, n do
        out[#out + 1] = (i > 1 and "," or "") .. (flat and (i > 1 and " " or "") or ("\n" .. inner))
        encode(v[i], inner, out, seen)
      end
      out[#out + 1] = (flat or n == 0) and "]" or ("\n" .. indent .. "]")
    else
      local flat = n == 0 and #keys <= 4
      for _, k in ipairs(keys) do flat = flat and type(v[k]) ~= "table" end
      out[#out + 1] = "{"
      for i, k in ipairs(keys) do
        out[#out + 1] = (i > 1 and "," or "") .. (flat and (i > 1 and " " or "") or ("\n" .. inner)) .. json_string(k) .. ": "
        local val = v[k]
        if val == nil then val = v[tonumber(k)] end
        encode(val, inner, out, seen)
      end
      out[#out + 1] = flat and "}" or ("\n" .. indent .. "}")
    end
    seen[v] = nil
  else
    out[#out + 1] = json_string(tostring(v))
  end
end

function meta.json(v)
  local out = {}
  encode(v, "", out, {})
  return table.concat(out)
end

-- the value of JSON text (objects and arrays as tables, null as nil); an error names the offset
function meta.decode(text)
  local pos = 1
  local function bad(what) error(string.format("JSON: %s at character %d", what, pos), 0) end
  local function skip() pos = text:find("%S", pos) or #text + 1 end
  local value
  local function str()
    local out, i = {}, pos + 1
    while true do
      local c = text:sub(i, i)
      if c == "" then bad("unfinished string") end
      if c == '"' then pos = i + 1; return table.concat(out) end
      if c == "\\" then
        local e = text:sub(i + 1, i + 1)
        local map = { n = "\n", t = "\t", r = "\r", b = "\b", f = "\f", ["/"] = "/", ["\\"] = "\\", ['"'] = '"' }
        if e == "u" then
          out[#out + 1] = utf8.char(tonumber(text:sub(i + 2, i + 5), 16) or bad("bad \\u escape"))
          i = i + 6
        else
          out[#out + 1] = map[e] or bad("bad escape")
          i = i + 2
        end
      else
        out[#out + 1] = c
        i = i + 1
      end
    end
  end
  function value()
    skip()
    local c = text:sub(pos, pos)
    if c == "{" or c == "[" then
      local t, close = {}, c == "{" and "}" or "]"
      pos = pos + 1
      skip()
      if text:sub(pos, pos) == close then pos = pos + 1; return t end
      while true do
        if close == "}" then
          skip()
          if text:sub(pos, pos) ~= '"' then bad("expected a key") end
          local k = str()
          skip()
          if text:sub(pos, pos) ~= ":" then bad("expected ':'") end
          pos = pos + 1
          t[k] = value()
        else
          t[#t + 1] = value()
        end
        skip()
        local d = text:sub(pos, pos)
        pos = pos + 1
        if d == close then return t end
        if d ~= "," then bad("expected ',' or '" .. close .. "'") end
      end
    elseif c == '"' then return str()
    elseif text:find("^true", pos) then pos = pos + 4; return true
    elseif text:find("^false", pos) then pos = pos + 5; return false
    elseif text:find("^null", pos) then pos = pos + 4; return nil
    end
    local num = text:match("^-?%d+%.?%d*[eE]?[-+]?%d*", pos)
    if not num or num == "" or not tonumber(num) then bad("unexpected text") end
    pos = pos + #num
    return math.tointeger(tonumber(num)) or tonumber(num)
  end
  local v = value()
  skip()
  if pos <= #text then bad("text after the value") end
  return v
end

-- ferro.metadata(path): the metadata of a recording (path: the CSV or its .meta.json)
function meta.read(path)
  if type(path) ~= "string" then util.fail("ferro.metadata: expected the name of a recording") end
  local file = path:find("%.meta%.json$") and path or (path .. ".meta.json")
  local f, err = io.open(file, "r")
  if not f then util.fail("ferro.metadata: cannot read %s", err) end
  local text = f:read("a")
  f:close()
  local ok, v = pcall(meta.decode, text)
  if not ok then util.fail("ferro.metadata: '%s': %s", file, v) end
  return v
end

-- options given to a model, plain values only (a profile or a track as its text)
local function plain(v, depth)
  if type(v) ~= "table" or depth > 4 then
    if type(v) == "number" or type(v) == "string" or type(v) == "boolean" then return v end
    return v ~= nil and tostring(v) or nil
  end
  if getmetatable(v) then return tostring(v) end
  local out = {}
  for k, x in pairs(v) do out[k] = plain(x, depth + 1) end
  return out
end
meta.plain = plain

local function lines(s)
  local out = {}
  for l in tostring(s):gmatch("[^\n]+") do out[#out + 1] = l end
  return out
end

local function track_info(track)
  if not track then return { description = "none: straight and level, the wheels on their connections" }, nil end
  local info = track:info()
  local r, irr = info.irregularity, nil
  if r and r.kind == "psd" then
    irr = { kind = "psd", spectrum = r.spectrum, seed = r.seed, wavelengths = { r.band[1], r.band[2] },
            from = r.s0, to = r.s1 }
  elseif r then
    irr = { kind = "measured", file = r.path, samples = r.n, from = r.s0, to = r.s1 }
  end
  return { description = lines(track), length = info.length, from = info.s0, to = info.s1, gauge = track.gauge }, irr
end

-- the metadata of the recording `rec` (sim.recording) of simulation `sim`
function meta.of(sim, rec)
  local v = sim.vehicle
  local made = v.made_by
  local track, irr = track_info(sim.track)
  local channels = {}
  for i, name in ipairs(rec.channels) do
    local ok, unit = pcall(sim._h.unit, sim._h, name)
    channels[i] = { name = name, unit = ok and unit or nil }
  end
  local o = sim._options or {}
  return {
    ferro_version = core.version,
    created = os.date("!%Y-%m-%dT%H:%M:%SZ"),
    file = rec.file,
    vehicle = v.name,
    model = made and { name = made.name, file = made.file, options = made.options } or nil,
    track = track,
    irregularities = irr or "none",
    speed = sim.speed == "profile" and { profile = o.speed } or sim.speed,
    dt = sim.dt,
    start = sim.start,
    contact = sim.contact and { model = sim.contact, creep = plain(o.creep, 0) or "default", mu = o.mu or "default" }
              or "none (wheels on connections to the track)",
    hold_speed = o.hold_speed,
    sampling = rec.every and { every = rec.every, unit = "m" } or { rate = rec.rate, unit = "Hz" },
    started_at = { time = sim.time, s = sim.distance },
    channels = channels,
  }
end

-- writes <rec.file>.meta.json (whole or nothing); returns its name (nil for a device: /dev/...)
function meta.write(sim, rec)
  if rec.file:find("^/dev/") then return nil end
  local path = rec.file .. ".meta.json"
  local ok, err = pcall(core.save_file, path, meta.json(meta.of(sim, rec)) .. "\n")
  if not ok then util.fail("record: the metadata file: %s", tostring(err)) end
  return path
end

return meta
