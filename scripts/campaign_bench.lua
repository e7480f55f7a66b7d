-- The campaign figures of doc/benchmarks.md ("Campaigns"): 200 cases of 5 s of Manchester vehicle 1
-- (cone contact, Shen-Hedrick-Elkins) on 1 and on 2 processes, and the overhead per case: an empty
-- case (program start, campaign file, result file), loading the saved model, building and
-- equilibrating it in each case; the 1 and 2 processes again with workers started as new programs
-- (--exec). Run: ferro scripts/campaign_bench.lua (about 1.5 min on 2 idle cores).
-- The workers read FERRO_BENCH_MODE and FERRO_BENCH_CASES, set by the driver below.
local MODE = os.getenv("FERRO_BENCH_MODE") or "saved"
local NCASES = math.tointeger(tonumber(os.getenv("FERRO_BENCH_CASES") or "200"))
local JOBS = os.getenv("FERRO_BENCH_JOBS") or "1"

local speeds = {}
for i = 1, NCASES do speeds[i] = 20 + 0.25 * (i - 1) end

local function run5s(v, speed)
  local sim = ferro.simulation { vehicle = v, speed = speed, contact = "cone", creep = "she", mu = 0.4,
                                 contact_options = { conicity = 0.2 } }
  sim:set { ["1.1.1.y"] = 0.003 }
  local st = sim:run { time = 5, progress = false }
  local y = sim:get("1.1.1.y")
  sim:close()
  return { y = y, steps = st.steps }
end

ferro.campaign {
  name = "bench", dir = string.format("build/campaign-bench/%s-%d-j%s", MODE, NCASES, JOBS),
  vary = { speed = speeds },
  model = function() return ferro.model("manchester1", { contact = "cone" }) end,
  run = function(case, info)
    if MODE == "empty" then return { speed = case.speed } end
    if MODE == "load" then return { bodies = #info.vehicle().bodies } end
    if MODE == "build" then return run5s(ferro.model("manchester1", { contact = "cone" }), case.speed) end
    return run5s(info.vehicle(), case.speed)
  end,
}

-- the driver (a plain run of this file): each campaign in a fresh folder, timed as a whole
local function sh(s) return "'" .. tostring(s):gsub("'", "'\\''") .. "'" end
local exe = ferro.core.exe_path()
local file = ferro.core.realpath(debug.getinfo(1, "S").source:sub(2))
-- exec: the workers started as new programs (--exec) instead of forked from the pool
local function campaign(mode, cases, jobs, exec)
  local dir = string.format("build/campaign-bench/%s-%d-j%d%s", mode, cases, jobs, exec and "-exec" or "")
  os.execute("rm -rf " .. sh(dir))
  local env = string.format("FERRO_BENCH_MODE=%s FERRO_BENCH_CASES=%d FERRO_BENCH_JOBS=%d", mode, cases, jobs)
  -- the saved model is built before the clock starts (the first run of a campaign does it once)
  os.execute("mkdir -p " .. sh(dir .. "/cases") .. " && " .. env .. " " .. sh(exe) .. " -e " ..
             sh("local c = require('ferro.campaign').load(" .. string.format("%q", file) .. "); c.dir = " ..
                string.format("%q", dir) .. "; c:prepare{}"))
  local t0 = ferro.core.clock()
  os.execute(env .. " " .. sh(exe) .. " campaign " .. sh(file) .. " --dir " .. sh(dir) .. " --jobs " .. jobs .. " --quiet" ..
             (exec and " --exec" or ""))
  local wall = ferro.core.clock() - t0
  print(string.format("%-6s %4d cases %d jobs%s: %8.2f s, %7.1f ms a case", mode, cases, jobs, exec and " (--exec)" or "",
                      wall, 1000 * wall / cases))
  return wall
end

local cases = NCASES
local t1 = campaign("saved", cases, 1)
local t2 = campaign("saved", cases, 2)
print(string.format("2 processes: %.3f of the 1-process time (0.5 is a perfect split)", t2 / t1))
local e1 = campaign("saved", cases, 1, true)
local e2 = campaign("saved", cases, 2, true)
print(string.format("2 processes, --exec: %.3f of the 1-process time; forked workers take %.3f of the time of new programs",
                    e2 / e1, (t1 + t2) / (e1 + e2)))
campaign("empty", cases, 1)
campaign("load", cases, 1)
campaign("build", 10, 1)
