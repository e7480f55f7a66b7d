-- Install and models: ferro.model checks its options (a typo is an error naming it), finds models
-- from any folder once installed by `make install PREFIX=...` (the binary, and the module in stock
-- Lua) or by `luarocks make` into a Lua tree; the Y25 wagon on real wheel-rail contact carries its
-- weight on its wheels at rest and keeps the vertical momentum balance in a canted curve.
local T = {}

local function sh(cmd)
  local p = io.popen(cmd .. " 2>&1")
  local out = p:read("a")
  local ok, _, code = p:close()
  return ok and code == 0, out
end

local function have(prog) return (sh("command -v " .. prog)) end

local function absolute(path)
  if path:sub(1, 1) == "/" then return path end
  local _, cwd = sh("pwd")
  return cwd:gsub("%s+$", "") .. "/" .. path
end

local function why(ok, out) return ok and "" or (": " .. out:gsub("\n", " | ")) end

local function q(s) return "'" .. s:gsub("'", "'\\''") .. "'" end

function T.model_options_are_checked(t)
  t.check_error(function() ferro.model("manchester1", { contakt = "multi-hertz" }) end,
                "ferro.model%(\"manchester1\"%): unknown field 'contakt' %(expected one of: contact, creep, equilibrate, mu%)")
  t.check_error(function() ferro.model("y25wagon", { laden = false, equilibrat = false }) end, "unknown field 'equilibrat'")
  t.check_error(function() ferro.model("manchester1", "multi-hertz") end, "expected a table of options")
  -- a model that does not declare its options: an option it never reads is an error
  local path = t.tmpdir .. "/undeclared_model.lua"
  local f = assert(io.open(path, "w"))
  f:write([[return function(opts)
  local v = ferro.vehicle { name = "undeclared" }
  local car = v:carbody { mass = opts.mass or 1000, inertia = { 1, 1, 1 }, h = 1 }
  v:connect(v.track, car, ferro.spring { k = { 1e6, 1e6, 1e6 } })
  return v
end
]])
  f:close()
  t.equal(ferro.model(path, { mass = 2000 }).bodies[2].mass, 2000, "an option it reads is fine")
  t.check_error(function() ferro.model(path, { mas = 2000 }) end, "unknown option 'mas' %(the model does not use it%)")
  t.check_error(function() ferro.model("no_such_model") end, "no model 'no_such_model' %(looked for models/no_such_model.lua")
end

-- sum over the wheels of the channel q
local function wheels_sum(sim, q)
  local s = 0
  for _, ws in ipairs { "1.1.1", "1.1.2", "1.2.1", "1.2.2" } do
    for _, side in ipairs { "L", "R" } do s = s + sim:get(ws .. "." .. side .. "." .. q) end
  end
  return s
end

local function rails() return ferro.track { gauge = 1.435, rail = ferro.profile.uic60 { incline = 1 / 40 } } end

function T.y25_on_wheel_rail_contact(t)
  local masses = { ["1"] = 80.8e3, ["1.1"] = 1900, ["1.2"] = 1900 }
  for _, ws in ipairs { "1.1.1", "1.1.2", "1.2.1", "1.2.2" } do masses[ws] = 1400 end
  local M = 0
  for _, m in pairs(masses) do M = M + m end
  local v = ferro.model("y25wagon", { contact = "multi-hertz" })
  t.check(v:body("1.1.1").wheel ~= nil, "the wheelsets have S1002 wheels")
  t.check(v:connection("wheel/1.1.1/L") == nil, "and stand on no track spring")
  local sim = ferro.simulation { vehicle = v, track = rails(), contact = "multi-hertz" }
  for _, ws in ipairs { "1.1.1", "1.2.2" } do
    for _, side in ipairs { "L", "R" } do
      t.near_rel(sim:get(ws .. "." .. side .. ".Q"), M * 9.81 / 8, 1e-6, ws .. "." .. side .. ": Q = weight / 8 at rest (laden)")
    end
  end
  local tare = ferro.model("y25wagon", { contact = "multi-hertz", laden = false })
  local st = ferro.simulation { vehicle = tare, track = rails(), contact = "multi-hertz" }
  t.near_rel(wheels_sum(st, "Q"), (M - 80.8e3 + 16e3) * 9.81, 1e-6, "the tare wagon's weight on its wheels")
  -- a 600 m curve with 100 mm cant at 25 m/s: in the track frame of the curve, the wheel loads
  -- carry gravity and the centripetal acceleration resolved normal to the track plane, plus what
  -- the bodies accelerate vertically: sum Q = M (g cos phi + V^2/R sin phi) + sum m z''
  local R, cant, V = 600, 0.1, 25
  local track = ferro.track { gauge = 1.435, rail = ferro.profile.uic60 { incline = 1 / 40 }, ferro.straight { length = 20 },
    ferro.transition { length = 60, radius = R, cant = cant }, ferro.curve { length = 400, radius = R, cant = cant } }
  local run = ferro.simulation { vehicle = v, track = track, speed = V, contact = "multi-hertz" }
  run:run { distance = 380 }
  local phi = math.asin(cant / 1.5)
  local inertial = 0
  for b, m in pairs(masses) do inertial = inertial + m * run:get(b .. ".ddz") end
  t.near_rel(wheels_sum(run, "Q"), M * (9.81 * math.cos(phi) + V * V / R * math.sin(phi)) + inertial, 1e-6,
             "vertical momentum balance in the curve")
  local nadal = ferro.plot.nadal(math.rad(70), 0.36)
  for _, ws in ipairs { "1.1.1", "1.1.2", "1.2.1", "1.2.2" } do
    for _, side in ipairs { "L", "R" } do
      local yq = run:get(ws .. "." .. side .. ".YQ")
      t.check(math.abs(yq) < nadal, string.format("%s.%s: Y/Q = %.3f below Nadal's %.3f", ws, side, yq, nadal))
    end
  end
end

local function prefix_of(t, name)
  local dir = absolute(t.tmpdir) .. "/" .. name
  sh("rm -rf " .. q(dir))
  return dir
end

function T.make_install(t)
  if not have("make") then t.skip("make not found") end
  local prefix = prefix_of(t, "prefix")
  local ok, out = sh(string.format("make --no-print-directory install PREFIX=%s", q(prefix)))
  t.check(ok, "make install PREFIX=... succeeds" .. why(ok, out))
  for _, f in ipairs { "/bin/ferro", "/lib/lua/5.4/ferro.so", "/share/lua/5.4/ferro/init.lua",
                       "/share/lua/5.4/ferro/models/manchester1.lua", "/share/lua/5.4/ferro/models/y25wagon.lua" } do
    t.check(io.open(prefix .. f) ~= nil, "installed " .. f)
  end
  -- from another folder, without FERRO_MODELS: the binary finds its models
  local script = "v = ferro.model('manchester1', { equilibrate = false }); print(v.name, v.made_by.file)"
  ok, out = sh(string.format("cd / && env -u FERRO_MODELS %s -e %s", q(prefix .. "/bin/ferro"), q(script)))
  t.check(ok and out:find("manchester1\t" .. prefix .. "/share/lua/5.4/ferro/models/manchester1.lua", 1, true),
          "the installed binary finds ferro.model's models from /" .. why(ok, out))
  if os.getenv("FERRO_SKIP_STOCK_LUA") or not have("lua5.4") then t.skip("stock Lua not used in this build") end
  local lua = string.format("cd / && env -u FERRO_MODELS LUA_PATH=%s LUA_CPATH=%s lua5.4 -e %s",
    q(prefix .. "/share/lua/5.4/?.lua;" .. prefix .. "/share/lua/5.4/?/init.lua;;"), q(prefix .. "/lib/lua/5.4/?.so;;"),
    q("local ferro = require 'ferro'; " .. script .. "; print(type(require('ferro.plot').nadal))"))
  ok, out = sh(lua)
  t.check(ok and out:find("manchester1\t" .. prefix .. "/share/lua/5.4/ferro/models/manchester1.lua", 1, true)
          and out:find("function"), "require 'ferro' in stock Lua finds the module and its models" .. why(ok, out))
end

function T.luarocks_make(t)
  if not have("luarocks") then t.skip("luarocks not found (on Debian: apt-get install luarocks)") end
  local tree = prefix_of(t, "tree")
  local ok, out = sh(string.format("luarocks --lua-version=5.4 --tree=%s make ferro-0.1.0-1.rockspec", q(tree)))
  t.check(ok and out:find("is now installed", 1, true), "luarocks make installs the rock" .. why(ok, out))
  t.check(io.open(tree .. "/lib/lua/5.4/ferro.so") ~= nil, "the module in the tree's lib/lua/5.4")
  t.check(io.open(tree .. "/share/lua/5.4/ferro/models/y25wagon.lua") ~= nil, "the models in its share/lua/5.4/ferro")
  if os.getenv("FERRO_SKIP_STOCK_LUA") or not have("lua5.4") then t.skip("stock Lua not used in this build") end
  ok, out = sh(string.format("cd / && eval \"$(luarocks --lua-version=5.4 --tree=%s path)\" && env -u FERRO_MODELS lua5.4 -e %s",
    q(tree), q("local ferro = require 'ferro'; print(ferro.model('y25wagon', { equilibrate = false }).name)")))
  t.check(ok and out:find("y25wagon-laden", 1, true), "the tree's ferro runs a model from /" .. why(ok, out))
end

return T
