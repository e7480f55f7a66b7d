-- A data-only reader of saved model files: the subset of Lua table syntax that util.serialise
-- writes (return { ... } of tables, numbers, strings, booleans), parsed here without running any
-- code: no function, operator, global or method exists to call. Bounded in size and nesting.
local datafile = {}

datafile.MAX_BYTES = 256 * 1024 * 1024   -- a 256-car train saves to a few MB
datafile.MAX_DEPTH = 64
local CHUNK = 1024 * 1024                -- bytes read at a time

local find, sub, byte, char = string.find, string.sub, string.byte, string.char

-- reader state: src text, pos (next byte), name (for messages)
local function line_of(r, pos)
  local n = 1
  for _ in sub(r.src, 1, pos - 1):gmatch("\n") do n = n + 1 end
  return n
end

local function err(r, pos, fmt, ...)
  error({ datafile = true, msg = string.format("%s:%d: %s", r.name, line_of(r, pos), string.format(fmt, ...)) }, 0)
end

-- what stands at pos, for messages
local function token_text(r, pos)
  if pos > #r.src then return "the end of the file" end
  local word = r.src:match("^[%w_]+", pos) or r.src:match("^[^%s%w_]+", pos)
  return "'" .. sub(word, 1, 20):gsub("%c", "?") .. "'"
end

-- skips spaces and comments (-- to the end of the line, or --[[ ]] / --[==[ ]==])
local function skip(r)
  local src, pos = r.src, r.pos
  local _, e0 = find(src, "^%s*", pos)   -- the common case: spaces, then no comment
  pos = e0 + 1
  if byte(src, pos) ~= 45 or byte(src, pos + 1) ~= 45 then r.pos = pos; return end
  while true do
    local _, e = find(src, "^%s+", pos)
    if e then pos = e + 1 end
    if sub(src, pos, pos + 1) ~= "--" then break end
    local level = src:match("^%[(=*)%[", pos + 2)
    if level then
      local close = "]" .. level .. "]"
      local _, ce = find(src, close, pos + 4 + #level, true)
      if not ce then err(r, pos, "unfinished long comment") end
      pos = ce + 1
    else
      local nl = find(src, "\n", pos, true)
      pos = nl and nl + 1 or #src + 1
    end
  end
  r.pos = pos
end

local ESCAPES = { a = "\a", b = "\b", f = "\f", n = "\n", r = "\r", t = "\t", v = "\v",
                  ["\\"] = "\\", ['"'] = '"', ["'"] = "'", ["\n"] = "\n" }

-- a quoted string starting at r.pos (its quote q), with Lua's escapes
local function read_string(r)
  local src, start = r.src, r.pos
  local q = sub(src, start, start)
  local pos, out = start + 1, {}
  local stop = q == '"' and '["\\\n]' or "['\\\n]"
  while true do
    local i = find(src, stop, pos)
    if not i then err(r, start, "unfinished string") end
    out[#out + 1] = sub(src, pos, i - 1)
    local c = sub(src, i, i)
    if c == q then r.pos = i + 1; return table.concat(out) end
    if c == "\n" then err(r, i, "unfinished string") end
    local e = sub(src, i + 1, i + 1)                 -- a backslash escape
    if ESCAPES[e] then
      out[#out + 1] = ESCAPES[e]
      pos = i + 2
    elseif e == "\r" then
      out[#out + 1] = "\n"
      pos = i + 2 + (sub(src, i + 2, i + 2) == "\n" and 1 or 0)
    elseif find(e, "^%d") then
      local digits = src:match("^%d%d?%d?", i + 1)
      local v = tonumber(digits)
      if v > 255 then err(r, i, "decimal escape too large") end
      out[#out + 1] = char(v)
      pos = i + 1 + #digits
    elseif e == "x" then
      local hex = src:match("^%x%x", i + 2)
      if not hex then err(r, i, "hexadecimal escape needs two digits") end
      out[#out + 1] = char(tonumber(hex, 16))
      pos = i + 4
    elseif e == "z" then
      local _, se = find(src, "^%s*", i + 2)
      pos = se + 1
    elseif e == "u" then
      local hex = src:match("^{(%x+)}", i + 2)
      if not hex or #hex > 8 then err(r, i, "bad \\u escape") end
      local v = tonumber(hex, 16)
      if v > 0x7FFFFFFF then err(r, i, "\\u escape too large") end
      out[#out + 1] = utf8.char(v)
      pos = i + 4 + #hex
    else
      err(r, i, "invalid escape sequence '\\%s'", e:gsub("%c", "?"))
    end
  end
end

-- a numeral at r.pos (no sign), as Lua reads it
local function read_numeral(r)
  local src, pos = r.src, r.pos
  local _, e = find(src, "^%.?%d[%w%.]*", pos)
  if not e then err(r, pos, "expected a value, got %s", token_text(r, pos)) end
  local hex = find(src, "^0[xX]", pos) ~= nil
  while find(sub(src, e, e), hex and "^[pP]" or "^[eE]") and find(src, "^[+-]", e + 1) do
    local _, e2 = find(src, "^[+-][%w%.]*", e + 1)
    e = e2
  end
  local v = tonumber(sub(src, pos, e))
  if not v then err(r, pos, "malformed number '%s'", sub(src, pos, e)) end
  r.pos = e + 1
  return v
end

-- [-] numeral
local function signed(r)
  local neg = sub(r.src, r.pos, r.pos) == "-"
  if neg then r.pos = r.pos + 1; skip(r) end
  local v = read_numeral(r)
  return neg and -v or v
end

-- a number: [-] numeral [ / [-] numeral ] (the last form writes nan and the infinities: 0/0, 1/0)
local function read_number(r)
  local v = signed(r)
  skip(r)
  if sub(r.src, r.pos, r.pos) == "/" then
    r.pos = r.pos + 1
    skip(r)
    local d = signed(r)
    v = (v + 0.0) / d
  end
  return v
end

-- the entries util.serialise writes, each matched by one pattern (the fast path of read_table):
-- [name =] [-]decimal or [name =] "plain string" (no escape), then the separator or the closing
-- brace. Anything else (comments, escapes, hexadecimal, n/d, a key given twice) takes the general
-- path, which reads the same text to the same value and names every error.
local NAMED_NUM = "^%s*([%a_][%w_]*)%s*=%s*(%-?)(%d[%d%.]*[eE]?[-+]?%d*)%s*([,;}])"
local POS_NUM = "^%s*(%-?)(%d[%d%.]*[eE]?[-+]?%d*)%s*([,;}])"
local NAMED_STR = '^%s*([%a_][%w_]*)%s*=%s*"([^"\\\n]*)"%s*([,;}])'
local POS_STR = '^%s*"([^"\\\n]*)"%s*([,;}])'

-- one entry at r.pos read by the fast path: key (nil: the next position), value, separator and
-- the position after it; nil when the entry is not of those forms
local function fast_entry(src, pos)
  local _, e, name, neg, num, sep = find(src, NAMED_NUM, pos)
  if not e then _, e, neg, num, sep = find(src, POS_NUM, pos) end
  if e then
    local v = tonumber(num)
    if v == nil then return nil end
    return name, neg == "-" and -v or v, sep, e + 1
  end
  local str
  _, e, name, str, sep = find(src, NAMED_STR, pos)
  if not e then _, e, str, sep = find(src, POS_STR, pos) end
  if e then return name, str, sep, e + 1 end
  return nil
end

local read_value

local function read_table(r, depth)
  if depth > datafile.MAX_DEPTH then err(r, r.pos, "tables nested deeper than %d", datafile.MAX_DEPTH) end
  local src, t, n, open = r.src, {}, 0, r.pos
  r.pos = r.pos + 1
  while true do
    local fkey, fv, fsep, fnext = fast_entry(src, r.pos)
    if fv ~= nil and t[fkey or n + 1] == nil then
      if fkey == nil then n = n + 1; fkey = n end
      t[fkey] = fv
      r.pos = fnext
      if fsep == "}" then return t end
      goto continue
    end
    skip(r)
    local c = sub(src, r.pos, r.pos)
    if c == "}" then r.pos = r.pos + 1; return t end
    if c == "" then err(r, open, "unfinished table (no closing '}')") end
    local keypos, key = r.pos, nil
    local name = src:match("^([%a_][%w_]*)%s*=[^=]", r.pos)
    if name then
      key = name
      r.pos = find(src, "=", r.pos, true) + 1
    elseif c == "[" and sub(src, r.pos + 1, r.pos + 1) ~= "[" and sub(src, r.pos + 1, r.pos + 1) ~= "=" then
      r.pos = r.pos + 1
      skip(r)
      key = read_value(r, depth + 1)
      if type(key) == "table" then err(r, keypos, "a key must be a string, a number or a boolean") end
      if key ~= key then err(r, keypos, "a key cannot be NaN") end
      skip(r)
      if sub(src, r.pos, r.pos) ~= "]" then err(r, r.pos, "expected ']', got %s", token_text(r, r.pos)) end
      r.pos = r.pos + 1
      skip(r)
      if sub(src, r.pos, r.pos) ~= "=" then err(r, r.pos, "expected '=', got %s", token_text(r, r.pos)) end
      r.pos = r.pos + 1
    end
    local v = read_value(r, depth + 1)
    if key == nil then
      n = n + 1
      key = n
    end
    if math.type(key) == "float" and key == math.floor(key) and key >= -2 ^ 53 and key <= 2 ^ 53 then
      key = math.tointeger(key)
    end
    if t[key] ~= nil then err(r, keypos, "key %s given twice", tostring(key):gsub("%c", "?")) end
    t[key] = v
    skip(r)
    c = sub(src, r.pos, r.pos)
    if c == "," or c == ";" then r.pos = r.pos + 1
    elseif c ~= "}" then err(r, r.pos, "expected ',' or '}', got %s", token_text(r, r.pos)) end
    ::continue::
  end
end

function read_value(r, depth)
  skip(r)
  local src, pos = r.src, r.pos
  local c = sub(src, pos, pos)
  if c == "{" then return read_table(r, depth) end
  if c == '"' or c == "'" then return read_string(r) end
  if find(c, "^[%d%.%-]") then return read_number(r) end
  local word = src:match("^[%a_][%w_]*", pos)
  if word == "true" or word == "false" then
    r.pos = pos + #word
    return word == "true"
  end
  if word == "nil" then r.pos = pos + 3; return nil end
  err(r, pos, "expected a value (a table, number, string or boolean), got %s: a model file holds data only, no code",
      token_text(r, pos))
end

-- datafile.parse(text, name) -> the value of `return <value>` in text, or raises "name:line: ..."
function datafile.parse(text, name)
  local r = { src = text, pos = 1, name = name }
  skip(r)
  if r.src:match("^return[^%w_]", r.pos) or sub(r.src, r.pos) == "return" then r.pos = r.pos + 6 end
  local v = read_value(r, 1)
  skip(r)
  if r.pos <= #r.src then
    err(r, r.pos, "expected the end of the file, got %s: a model file holds data only, no code", token_text(r, r.pos))
  end
  return v
end

-- datafile.read(path) -> the text of path (a regular file of at most MAX_BYTES), or nil, message
function datafile.read(path)
  local f, msg = io.open(path, "rb")
  if not f then return nil, msg end
  -- in pieces of at most 1 MiB: f:read(n) allocates n bytes at once, 256 MB for a small file
  local parts, size = {}, 0
  while size <= datafile.MAX_BYTES do
    local piece, rerr = f:read(math.min(CHUNK, datafile.MAX_BYTES + 1 - size))
    if piece == nil then
      if rerr then
        f:close()
        if rerr:find("directory") then return nil, path .. ": is a directory, not a model file" end
        return nil, path .. ": " .. rerr
      end
      break
    end
    parts[#parts + 1] = piece
    size = size + #piece
  end
  f:close()
  if size > datafile.MAX_BYTES then
    return nil, string.format("%s: larger than %d MB: not a model file", path, datafile.MAX_BYTES // (1024 * 1024))
  end
  return table.concat(parts)
end

-- datafile.load(path) -> the data of a model file, or raises with the file and line named
function datafile.load(path)
  local text, msg = datafile.read(path)
  if not text then error({ datafile = true, msg = msg }, 0) end
  return datafile.parse(text, path)
end

return datafile
