-- The first-day tutorial runs as printed: every ```lua block of doc/tutorial.md, in order, joined into
-- one script run by the ferro binary in a scratch folder; an epilogue writes what the tutorial made to
-- a file, checked here against hand calculations (wheel loads, Prud'homme's and Nadal's limits, the
-- carbody's bounce on its springs) and for the plots' image sizes. Also: a long recording's sample grid.
local files = dofile("tests/lua/files.lua")
local T = {}

local function checkout()
  return debug.getinfo(1, "S").short_src:match("^(.*)/tests/lua/") or "."
end

local function absolute(p)
  if p:sub(1, 1) == "/" then return p end
  return (os.getenv("PWD") or ".") .. "/" .. p
end

local function read(path)
  local f = io.open(path, "rb")
  if not f then return nil end
  local s = f:read("a")
  f:close()
  return s
end

local write = files.write

-- the ```lua blocks of a markdown file, in order
local function lua_blocks(path)
  local blocks, cur = {}, nil
  for line in assert(io.open(path)):lines() do
    if cur then
      if line:match("^```") then blocks[#blocks + 1] = table.concat(cur, "\n"); cur = nil
      else cur[#cur + 1] = line end
    elseif line:match("^```lua%s*$") then cur = {} end
  end
  return blocks
end

local function png_size(path)
  local s = read(path)
  if not s or #s < 33 or s:sub(1, 8) ~= "\137PNG\r\n\26\n" or s:sub(13, 16) ~= "IHDR" then return nil end
  return string.unpack(">I4I4", s, 17)
end

-- what the tutorial's globals hold, written as a Lua table for the checks
local EPILOGUE = [[

local function bounce(m)   -- the carbody's vertical mode: |lambda| / 2 pi and its damping ratio
  for _, md in ipairs(m) do
    if md.dofs[1] and md.dofs[1].dof == "1.z" and md.freq > 0.1 then
      return math.sqrt(md.re ^ 2 + md.im ^ 2) / (2 * math.pi), md.damping
    end
  end
end
local kz, cz, nspring = 0, 0, 0
for _, c in ipairs(v.conns) do
  kz, cz, nspring = kz + c.params.k[3], cz + c.params.c[3], nspring + 1
end
local fb, zb = bounce(m)
local sumy_limit
for _, row in ipairs(res.rows) do
  if row.quantity == "(sumY)2m" and row.where == "1.0.1" then sumy_limit = row.limit end
end
local out = string.format("return { mass = %.17g, car = %.17g, kz = %.17g, cz = %.17g, nspring = %d, " ..
  "q0_1 = %.17g, q0_2 = %.17g, sumy_limit = %.17g, nadal = %.17g, fb = %.17g, zb = %.17g, " ..
  "vc = %.17g, fc = %.17g, locus = %d, meta = %s }\n",
  mass, v.by_name["1"].mass, kz, cz, nspring, res:get("Q0", "1.0.1"), res:get("Q0", "1.0.2"), sumy_limit, nadal,
  fb or 0 / 0, zb or 0 / 0, c.speed or 0 / 0, c.freq or 0 / 0, #rl, tostring(ferro.metadata("run.csv") ~= nil))
local f = assert(io.open("values.lua", "w"))
f:write(out)
f:close()
print("tutorial: all blocks ran")
]]

function T.tutorial_runs_as_printed(t)
  if not ferro.plot.gnuplot() then t.skip("gnuplot not found: the tutorial draws plots") end
  local root = absolute(checkout())
  local blocks = lua_blocks(root .. "/doc/tutorial.md")
  t.check(#blocks >= 6, "the tutorial has its steps (" .. #blocks .. " lua blocks)")
  local dir = absolute(t.tmpdir .. "/tutorial")
  os.execute("rm -rf '" .. dir .. "' && mkdir -p '" .. dir .. "'")
  for i, b in ipairs(blocks) do blocks[i] = "-- block " .. i .. "\n" .. b end
  write(dir .. "/day1.lua", table.concat(blocks, "\n") .. EPILOGUE)
  local bin = absolute(os.getenv("FERRO") or "./ferro")
  local ok = os.execute(string.format("cd '%s' && FERRO_MODELS='%s/models' '%s' day1.lua > day1.log 2>&1", dir, root, bin))
  local log = read(dir .. "/day1.log") or ""
  t.check(ok and log:find("tutorial: all blocks ran", 1, true), "every block of the tutorial runs" ..
          (ok and "" or (":\n" .. log:sub(-1500))))
  if not ok then return end
  local val = dofile(dir .. "/values.lua")
  local g = 9.81
  -- wheel loads: the weight on four wheels (the run's mean, in a canted curve with irregularities)
  t.near_rel(val.q0_1, val.mass * g / 4, 0.01, "Q0 of the leading wheelset: the weight on four wheels")
  t.near_rel(val.q0_2, val.mass * g / 4, 0.01, "Q0 of the trailing wheelset")
  t.near_rel(val.sumy_limit, 10e3 + 2 * val.q0_1 / 3, 1e-12, "Prud'homme's limit 10 kN + 2 Q0 / 3")
  local tg = math.tan(math.rad(70))
  t.near(val.nadal, (tg - 0.36) / (1 + 0.36 * tg), 1e-15, "Nadal's limit (tan g - mu) / (1 + mu tan g)")
  t.check(log:find("Nadal's limit 1.2003", 1, true) ~= nil, "the tutorial prints Nadal's limit 1.2003 as it says")
  local pw, ph = png_size(dir .. "/yq.png")
  t.check(pw == 800 and ph == 500, string.format("yq.png is 800 x 500 (IHDR %s x %s)", tostring(pw), tostring(ph)))
  t.check(#(read(dir .. "/yq.png") or "") > 5000, "with curves drawn in it")
  pw, ph = png_size(dir .. "/locus.png")
  t.check(pw == 800 and ph == 600, string.format("locus.png has the default 800 x 600 (IHDR %s x %s)", tostring(pw),
                                                 tostring(ph)))
  t.check(val.meta, "the recording's metadata is read back")
  -- the carbody's bounce on its 4 springs in series with the much stiffer wheel-rail contact:
  -- f = sqrt(K / M) / 2 pi, zeta = C / (2 sqrt(K M))
  t.equal(val.nspring, 4, "four suspension springs")
  local K, C, M = val.kz, val.cz, val.car
  t.near_rel(val.fb, math.sqrt(K / M) / (2 * math.pi), 0.01, "carbody bounce frequency sqrt(K/M)/2pi")
  t.near_rel(val.zb, C / (2 * math.sqrt(K * M)), 0.01, "its damping ratio C / (2 sqrt(K M))")
  t.check(val.vc > 50 and val.vc < 60, string.format("the linear critical speed is inside the range and above the " ..
          "last stable point of the root locus (%.2f m/s)", val.vc))
  t.check(val.fc > 5, string.format("in a wheelset mode, far above the carbody modes (%.2f Hz)", val.fc))
  t.equal(val.locus, 5, "the root locus has its five speeds")
end

-- a recording at 200 Hz with a step of 0.25 ms: the time summed step by step drifts from k dt by
-- rounding; every sample must still fall on the grid (before the fix a sample slipped by one step
-- after 11.88 s, and the filters of ferro.assess refused the uneven series)
function T.recording_grid_stays_even(t)
  local v = ferro.vehicle { name = "osc", gravity = 0 }
  local body = v:carbody { mass = 1000, inertia = { 1, 1, 1 }, h = 1 }
  v:connect(v.track, body, ferro.spring { k = { 0, 0, 1e6 }, c = { 0, 0, 2e3 } })
  local sim = ferro.simulation { vehicle = v, speed = 20, dt = 2.5e-4 }
  local path = t.tmpdir .. "/grid.csv"
  sim:record { file = path, rate = 200, channels = { "1.z" } }
  sim:run { time = 30 }
  local times = sim:series("1.z"):times()
  sim:close()
  local worst = 0
  for i = 2, #times do worst = math.max(worst, math.abs(times[i] - times[i - 1] - 0.005)) end
  t.equal(#times, 6001, "one sample every 5 ms over 30 s, both ends included")
  t.check(worst < 1e-9, string.format("every step is 5 ms (largest deviation %.3g s)", worst))
end

return T
