-- The data-only reader of model files (ferro.datafile) against Lua's own parser: every text of the
-- data subset reads to the same values (numbers bit for bit, integer or float as Lua has them),
-- through its fast path (the entries util.serialise writes) and its general path alike.
local datafile = require "ferro.datafile"
local util = ferro.util
local T = {}

-- a and b the same data: tables key by key, numbers of the same subtype and bits (NaN, -0.0)
local function same(a, b, path)
  if type(a) ~= type(b) then return false, path .. ": " .. type(a) .. " against " .. type(b) end
  if type(a) == "number" then
    if math.type(a) ~= math.type(b) then return false, path .. ": " .. math.type(a) .. " against " .. math.type(b) end
    if a ~= a and b ~= b then return true end
    if string.pack("n", a) ~= string.pack("n", b) then return false, string.format("%s: %.17g against %.17g", path, a, b) end
    return true
  end
  if type(a) ~= "table" then return a == b, path .. ": " .. tostring(a) .. " against " .. tostring(b) end
  for k, v in pairs(a) do
    local ok, why = same(v, b[k], path .. "." .. tostring(k))
    if not ok then return false, why end
  end
  for k in pairs(b) do
    if a[k] == nil then return false, path .. "." .. tostring(k) .. ": missing" end
  end
  return true
end

local function check_text(t, text, what)
  local ok, mine = pcall(datafile.parse, text, "text")
  local lua = load("return " .. text:gsub("^%s*return", ""), "text", "t", {})()
  if not ok then return t.check(false, what .. ": " .. tostring(type(mine) == "table" and mine.msg or mine)) end
  local eq, why = same(mine, lua, "value")
  t.check(eq, what .. (why and (": " .. why) or ""))
end

function T.reads_as_lua_reads(t)
  local texts = {
    "{1, 2, 3}", "{ -5 , 7 ;}", "{x=1,y=-2.5e-3,z=\"a\"}", "{1e5, 1E+5, 2.5e-300, 0x10, .5, 5., 1/0, -1/0, - 3, 5 / 2}",
    "{a = \"x\\ny\\\"q\\65\\x41\\u{20AC}\", b = 'single', c = \"\"}", "{1, -- a comment\n 2, --[[ a long\n one ]] 3, --[==[ x ]==] 4}",
    "{-0.0, 0.0, -0, 9223372036854775807, -9223372036854775808, 9223372036854775808, 1e308, 4.9406564584124654e-324}",
    "{[1.5] = 1, [2.0] = 2, [\"k y\"] = 3, [true] = 4, t = true, f = false}", "{ { {}, {1} }, {x = {y = {z = -1}}} }",
    "return {\n  n = 1,\n  s = \"a\",\n  v = {0.1, 0.2, 0.30000000000000004},\n}\n",
    "{x = 1 , y = 2 }", "{x=1;y=2;}", "{\"a\", \"b\\\\\", 'c\"'}",
  }
  for i, text in ipairs(texts) do check_text(t, text, "text " .. i .. " " .. text:gsub("\n", " ")) end
end

-- a table of every kind of value util.serialise writes, written and read back
function T.reads_what_serialise_writes(t)
  local seed = 12345
  local function rand()   -- a small linear congruential generator: the same values on every run
    seed = (seed * 1103515245 + 12345) % 2147483648
    return seed / 2147483648
  end
  local function value(depth)
    local r = rand()
    if r < 0.25 then return math.floor(rand() * 2e6) - 1e6 | 0 end
    if r < 0.5 then return (rand() - 0.5) * 10 ^ math.floor(rand() * 40 - 20) end
    if r < 0.6 then return ({ 1 / 0, -1 / 0, -0.0, 0.1, 1 / 3, math.maxinteger, math.mininteger, 2 ^ 53 })[1 + math.floor(rand() * 8)] end
    if r < 0.7 then return ({ "plain", "with \"quotes\"", "a\nb", "tab\t", "\0\1\127", "\226\130\172", "" })[1 + math.floor(rand() * 7)] end
    if r < 0.75 then return rand() < 0.5 end
    if depth > 3 then return 1 end
    local tab = {}
    if rand() < 0.5 then
      for i = 1, math.floor(rand() * 12) do tab[i] = value(depth + 1) end
    else
      for i = 1, math.floor(rand() * 8) do tab["k" .. i] = value(depth + 1) end
    end
    return tab
  end
  local data = {}
  for i = 1, 60 do data[i] = value(1) end
  data.named = { a = 1, b = -2.5, c = "s", d = { 1, 2, 3 } }
  check_text(t, util.serialise(data), "a serialised table of 60 random values")
end

function T.errors_keep_their_lines(t)
  local cases = {
    { "{x = 1,\n x = 2}", "text:2: key x given twice" },
    { "{[1] = 5,\n 7}", "text:2: key 1 given twice" },
    { "{1,\n 2 3}", "text:2: expected ',' or '}'" },
    { "{x = 1.2.3}", "text:1: malformed number" },
    { "{x = \"a\n\"}", "text:1: unfinished string" },
    { "{\n\n x = y}", "text:3: expected a value" },
  }
  for _, c in ipairs(cases) do
    local ok, e = pcall(datafile.parse, c[1], "text")
    local msg = type(e) == "table" and e.msg or tostring(e)
    t.check(not ok and msg:find(c[2], 1, true) == 1, c[1]:gsub("\n", " ") .. ": " .. msg)
  end
end

return T
