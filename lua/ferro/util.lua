-- Helpers shared by the DSL: errors that point at the user's script line, field checking of
-- constructor tables, and a serialiser of plain tables to Lua text (numbers round-trip exactly).
local util = {}

-- the first stack level whose code is not part of lua/ferro/: the user's line (0, no position,
-- when a tail call took the user's frame off the stack: never a line inside ferro)
local function user_level()
  local level = 3
  while true do
    local info = debug.getinfo(level, "S")
    if not info then return 0 end
    if not info.source:find("^@lua/ferro/") and info.what ~= "C" then return level - 1 end
    level = level + 1
  end
end

function util.fail(fmt, ...)
  error(string.format(fmt, ...), user_level())
end

local function finite(x) return type(x) == "number" and x == x and x > -math.huge and x < math.huge end
util.finite = finite

-- checks that t is a table with only the allowed fields (allowed: set of names)
function util.check_fields(t, allowed, where)
  if type(t) ~= "table" then util.fail("%s: expected a table of fields, got %s", where, type(t)) end
  for k in pairs(t) do
    if type(k) ~= "string" or not allowed[k] then
      local names = {}
      for n in pairs(allowed) do names[#names + 1] = n end
      table.sort(names)
      util.fail("%s: unknown field '%s' (expected one of: %s)", where, tostring(k),
                table.concat(names, ", "))
    end
  end
end

function util.number(t, key, where, opts)
  opts = opts or {}
  local v = t[key]
  if v == nil then
    if opts.default ~= nil then return opts.default end
    util.fail("%s: missing field '%s'%s", where, key, opts.hint and (" (" .. opts.hint .. ")") or "")
  end
  if type(v) ~= "number" then
    util.fail("%s: field '%s' must be a number, got %s%s", where, key, type(v) == "string" and "the string " or "",
              type(v) == "string" and util.show(v) or type(v))
  end
  if not finite(v) then util.fail("%s: field '%s' must be a finite number, got %s", where, key, tostring(v)) end
  if opts.positive and not (v > 0) then
    util.fail("%s: field '%s' must be > 0, got %s", where, key, tostring(v))
  end
  if opts.nonneg and v < 0 then util.fail("%s: field '%s' must be >= 0, got %s", where, key, tostring(v)) end
  if opts.max and math.abs(v) > opts.max then
    util.fail("%s: field '%s' = %s is beyond the plausible bound %s%s", where, key, tostring(v), tostring(opts.max),
              opts.hint and (" (" .. opts.hint .. ")") or "")
  end
  return v
end

-- a vector of n finite numbers (a scalar is accepted when opts.scalar: same value n times)
function util.vector(t, key, n, where, opts)
  opts = opts or {}
  local v = t[key]
  if v == nil then
    if opts.default then return { table.unpack(opts.default) } end
    util.fail("%s: missing field '%s' (a table of %d numbers)", where, key, n)
  end
  if opts.scalar and type(v) == "number" then
    local out = {}
    for i = 1, n do out[i] = v end
    v = out
  end
  if type(v) ~= "table" or #v ~= n then
    util.fail("%s: field '%s' must be a table of %d numbers", where, key, n)
  end
  local out = {}
  for i = 1, n do
    local x = v[i]
    if not finite(x) then
      util.fail("%s: field '%s[%d]' must be a finite number, got %s", where, key, i, tostring(x))
    end
    if opts.positive and not (x > 0) then
      util.fail("%s: field '%s[%d]' must be > 0, got %s", where, key, i, tostring(x))
    end
    if opts.nonneg and x < 0 then
      util.fail("%s: field '%s[%d]' must be >= 0, got %s", where, key, i, tostring(x))
    end
    out[i] = x
  end
  return out
end

-- a string with its control characters escaped (\ddd, as Lua writes them): safe to print
function util.printable(s)
  s = tostring(s)
  return (s:gsub("[%c\\]", function(c) return c == "\\" and "\\\\" or ("\\" .. c:byte()) end))
end

-- a value for a message: strings quoted and escaped, others as tostring
function util.show(v)
  if type(v) == "string" then return '"' .. util.printable(v):gsub('"', '\\"') .. '"' end
  return tostring(v)
end

function util.set(list)
  local s = {}
  for _, k in ipairs(list) do s[k] = true end
  return s
end

-- text of a plain value (numbers with 17 digits so they read back bit-identical)
local function serialise(v, indent, out)
  local tv = type(v)
  if tv == "number" then
    if math.type(v) == "integer" then out[#out + 1] = string.format("%d", v)
    elseif v ~= v then out[#out + 1] = "0/0"
    elseif v == math.huge then out[#out + 1] = "1/0"
    elseif v == -math.huge then out[#out + 1] = "-1/0"
    else out[#out + 1] = string.format("%.17g", v) end
  elseif tv == "string" then out[#out + 1] = string.format("%q", v)
  elseif tv == "boolean" then out[#out + 1] = tostring(v)
  elseif tv == "table" then
    local n = #v
    local keys = {}
    for k in pairs(v) do
      if not (math.type(k) == "integer" and k >= 1 and k <= n) then keys[#keys + 1] = k end
    end
    table.sort(keys, function(a, b) return tostring(a) < tostring(b) end)
    local inner = indent .. "  "
    local flat = #keys == 0
    for i = 1, n do if type(v[i]) == "table" then flat = false end end
    out[#out + 1] = "{"
    for i = 1, n do
      out[#out + 1] = flat and (i > 1 and ", " or "") or ("\n" .. inner)
      serialise(v[i], inner, out)
      if not flat then out[#out + 1] = "," end
    end
    for _, k in ipairs(keys) do
      out[#out + 1] = "\n" .. inner
      if type(k) == "string" and k:match("^[%a_][%w_]*$") then out[#out + 1] = k
      else out[#out + 1] = "["; serialise(k, inner, out); out[#out + 1] = "]" end
      out[#out + 1] = " = "
      serialise(v[k], inner, out)
      out[#out + 1] = ","
    end
    if not flat or #keys > 0 then out[#out + 1] = "\n" .. indent end
    out[#out + 1] = "}"
  else
    error("cannot serialise a " .. tv)
  end
end

function util.serialise(v)
  local out = {}
  serialise(v, "", out)
  return table.concat(out)
end

function util.fmtvec(v)
  local s = {}
  for i, x in ipairs(v) do s[i] = string.format("%.6g", x) end
  return "(" .. table.concat(s, ", ") .. ")"
end

return util
