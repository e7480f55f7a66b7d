-- Tests of ferro.pretty, the printer of the prompt: scalars, sorted keys, layout, depth limit, cycle
-- marks, __tostring, and that it never runs __index or __pairs. Returns the named test functions.
local pretty = require "ferro.pretty"

local T = {}

function T.scalars(t)
  t.equal(pretty(1), "1")
  t.equal(pretty(-7), "-7")
  t.equal(pretty(1.0), "1.0")
  t.equal(pretty(0.1), "0.1")
  t.equal(pretty(1 / 3), "0.333333")
  t.equal(pretty(1e20), "1e+20")
  t.equal(pretty(math.huge), "inf")
  t.equal(pretty(nil), "nil")
  t.equal(pretty(true), "true")
end

function T.strings_quoted(t)
  t.equal(pretty("abc"), '"abc"')
  t.equal(pretty('a"b\\c'), [["a\"b\\c"]])
  t.equal(pretty("x\ny\tz\r"), [["x\ny\tz\r"]])
  t.equal(pretty("\1\127"), [["\001\127"]])
  t.equal(load("return " .. pretty("\1\0002\n\"\\"))(), "\1\0002\n\"\\")  -- reads back
end

function T.sorted_keys(t)
  t.equal(pretty({ b = 2, a = 1, c = { 1, 2 } }), "{ a = 1, b = 2, c = { 1, 2 } }")
  t.equal(pretty({ b = 2, a = 1, [2] = 20, [1] = 10 }), "{ 10, 20, a = 1, b = 2 }")
  t.equal(pretty({ [2] = "x" }), '{ [2] = "x" }')
  t.equal(pretty({ [true] = 1, [1.5] = 2, x = 3 }), "{ [1.5] = 2, x = 3, [true] = 1 }")
  t.equal(pretty({ ["a b"] = 1, ["end"] = 2 }), '{ ["a b"] = 1, ["end"] = 2 }')
  t.equal(pretty({}), "{}")
end

function T.long_tables_span_lines(t)
  local tab = {}
  for i = 1, 30 do tab["key" .. i] = i end
  local s = pretty(tab)
  t.check(s:find("^{\n  key1 = 1,\n  key10 = 10,\n") ~= nil, "first lines")
  t.check(s:find("\n  key9 = 9,\n}$") ~= nil, "last line")
  local nested = pretty({ inner = tab })
  t.check(nested:find("^{\n  inner = {\n    key1 = 1,\n") ~= nil, "nested: indented")
  t.check(nested:find("\n  },\n}$") ~= nil, "nested: closed")
end

function T.depth_limit(t)
  t.equal(pretty({ { { { 1 } } } }), "{ { { {...} } } }")
  t.equal(pretty({ { 1 } }, { depth = 1 }), "{ {...} }")
  local old = pretty.depth
  pretty.depth = 2
  t.equal(pretty({ { { 1 } } }), "{ { {...} } }")
  pretty.depth = old
end

function T.cycles_marked(t)
  local tab = {}
  tab.self = tab
  t.equal(pretty(tab), "{ self = <cycle> }")
  local shared = { 1 }
  t.equal(pretty({ shared, shared }), "{ { 1 }, { 1 } }")
end

function T.items_limit(t)
  local tab = {}
  for i = 1, 300 do tab[i] = i end
  local s = pretty(tab, { items = 10 })
  t.check(s:find("{ 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, ... (290 more) }", 1, true) ~= nil, "ten items and a count")
end

function T.tostring_honoured(t)
  local obj = setmetatable({}, { __tostring = function() return "OBJ" end })
  t.equal(pretty(obj), "OBJ")
  t.equal(pretty({ obj }), "{ OBJ }")
  local bad = setmetatable({}, { __tostring = function() error("no") end })
  t.check(pretty(bad):find("__tostring failed", 1, true) ~= nil, "a failing __tostring is named")
  t.check(pretty(io.stdout):find("^file %(") ~= nil, "a file handle prints as a file")
end

function T.no_code_run(t)
  local mt = { __index = function() error("__index called") end,
               __pairs = function() error("__pairs called") end }
  t.equal(pretty(setmetatable({ a = 1 }, mt)), "{ a = 1 }")
end

function T.format_and_ferro_pretty(t)
  t.equal(pretty.format({ 1 }), "{ 1 }")
  if ferro and ferro.pretty then t.check(ferro.pretty == pretty, "ferro.pretty is the module") end
end

return T
