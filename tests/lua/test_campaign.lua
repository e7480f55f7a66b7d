-- Campaigns (ferro.campaign, ferro campaign FILE): a 20-case sweep of a mass on a spring checked
-- against the free vibration z0 cos(w t), run by the local pool, by a one-node Slurm started here
-- and by GNU parallel, with identical merged tables; failures, killed workers, Ctrl-C and resume.
local files = dofile("tests/lua/files.lua")
local T = {}

local core = ferro.core
local FERRO = core.realpath(os.getenv("FERRO") or "./ferro")
local here = core.realpath(".")

local function sh(s) return "'" .. tostring(s):gsub("'", "'\\''") .. "'" end

local read_all = files.read   -- the whole file, or nil

local write = files.write

local function rows(csv)
  local out = {}
  for line in (csv or ""):gmatch("[^\n]+") do out[#out + 1] = line end
  return out
end

local function split(line)
  local out = {}
  for field in (line .. ","):gmatch("([^,]*),") do out[#out + 1] = field end
  return out
end

-- a fresh folder under the test output
local function fresh(t, name)
  core.mkdir(t.tmpdir)
  local dir = core.realpath(t.tmpdir) .. "/campaign_" .. name
  os.execute("rm -rf " .. sh(dir))
  core.mkdir(dir)
  return dir
end

-- the mass-spring campaign: 5 stiffnesses x 4 masses, z after 0.1 s of free vibration from 10 mm
local OSC = [[
return ferro.campaign { name = "osc", dir = DIR, vary = { k = { 2e5, 5e5, 1e6, 2e6, 4e6 }, m = { 250, 500, 1000, 2000 } },
  run = function(case)
    local v = ferro.vehicle { name = "osc", gravity = 0 }
    local body = v:carbody { mass = case.m, inertia = { 1, 1, 1 }, h = 1 }
    v:connect(v.track, body, ferro.spring { k = { 0, 0, case.k } })
    local sim = ferro.simulation { vehicle = v, dt = 5e-5 }
    sim:set { ["1.z"] = 0.01 }
    sim:run { time = 0.1 }
    return { z = sim:get("1.z"), f = math.sqrt(case.k / case.m) / (2 * math.pi) }
  end }
]]

local function osc_file(dir)
  local path = dir .. "/osc.lua"
  write(path, "local DIR = " .. string.format("%q", dir .. "/out") .. "\n" .. OSC)
  return path
end

-- a command from the checkout, stopped after 10 min (exit status 124) so that a campaign waiting for
-- ever fails this test instead of hanging the suite
local function run(cmd)
  local ok, _, code = os.execute("cd " .. sh(here) .. " && timeout -k 10 600 sh -c " .. sh(cmd))
  return ok and 0 or code
end

local function check_osc_table(t, csv, what)
  local r = rows(csv)
  t.equal(#r, 21, what .. ": a header and 20 rows")
  t.equal(r[1], "case,k,m,f,z,error", what .. ": the case's parameters first, then the quantities, then the error")
  -- the explicit integrator (symplectic Euler, dt = 5e-5 s) staggers position and velocity by half a
  -- step: z departs from z0 cos(w t) by z0 w dt / 2 |sin(w t)| (32 um at most, the stiffest case),
  -- plus a phase error of order (w dt)^2 w t / 24
  local worst = 0
  for i = 2, #r do
    local f = split(r[i])
    local k, m, z = tonumber(f[2]), tonumber(f[3]), tonumber(f[5])
    local w = math.sqrt(k / m)
    local bound = 0.01 * w * 5e-5 / 2
    worst = math.max(worst, z and math.abs(z - 0.01 * math.cos(w * 0.1)) / bound or math.huge)
  end
  t.check(worst <= 1.05, what .. string.format(": every z(0.1 s) within 1.05 z0 w dt / 2 of z0 cos(w t) (worst: %.4f of it)", worst))
end

-- the local run of the 20 cases, shared by the Slurm and parallel comparisons
local function local_table(t)
  if T._local then return T._local end
  local dir = fresh(t, "local")
  local st = run(sh(FERRO) .. " campaign " .. sh(osc_file(dir)) .. " --jobs 2 --quiet")
  T._local = { status = st, csv = read_all(dir .. "/out/osc.csv") }
  return T._local
end

function T.local_pool_twenty_cases(t)
  local r = local_table(t)
  t.equal(r.status, 0, "ferro campaign exits 0 when every case finished")
  check_osc_table(t, r.csv, "local")
end

function T.slurm_job_array_matches_local(t)
  local reference = local_table(t)
  local dir = fresh(t, "slurm")
  -- a folder as deep as a CI checkout's: slurmd's and munged's sockets must not depend on its length
  -- (a Unix socket path holds 108 bytes at most)
  local node = dir .. "/node"
  core.mkdir(node)
  while #node < 120 do node = node .. "/deeper"; core.mkdir(node) end
  local p = io.popen("sh tests/slurm/node.sh start " .. sh(node) .. " " .. core.pid() .. " 2>&1")
  local out = p:read("a")
  local up = p:close()
  if not up then
    os.execute("sh tests/slurm/node.sh stop " .. sh(node) .. " >/dev/null 2>&1")
    t.skip("a one-node Slurm cannot start here: " .. out:gsub("%s+$", ""))
  end
  local conf = out:match("SLURM_CONF=(%S+)")
  local ok, err = pcall(function()
    local st = run("SLURM_CONF=" .. sh(conf) .. " " .. sh(FERRO) .. " campaign " .. sh(osc_file(dir)) ..
                   " --on slurm --throttle 2 --chunk 3 --timeout 300 --quiet")
    t.equal(st, 0, "the job array ran every case")
    local script = read_all(dir .. "/out/slurm/campaign.sbatch") or ""
    t.check(script:find("#SBATCH --array=1-7%2", 1, true) ~= nil, "20 cases in chunks of 3: 7 array tasks, 2 at a time")
    t.equal(read_all(dir .. "/out/osc.csv"), reference.csv, "the merged table is identical to the local run's")
    -- as on a cluster: submit and return, then merge once the array has left the queue
    os.execute("rm -rf " .. sh(dir .. "/out/cases"))
    local env = "SLURM_CONF=" .. sh(conf) .. " "
    local p2 = io.popen("cd " .. sh(here) .. " && " .. env .. "timeout -k 10 120 " .. sh(FERRO) .. " campaign " .. sh(dir .. "/osc.lua") ..
                        " --on slurm --chunk 20 --no-wait --quiet")
    local job = p2:read("a"):match("^(%d+)%s*$")
    p2:close()
    t.check(job ~= nil, "--no-wait prints the job id alone")
    for _ = 1, 600 do
      local q = io.popen(env .. "squeue -h -j " .. (job or 0) .. " -o %T 2>/dev/null")
      local state = q:read("a")
      q:close()
      if not state:find("%u") then break end
      os.execute("sleep 0.1")
    end
    t.equal(run(env .. sh(FERRO) .. " campaign " .. sh(dir .. "/osc.lua") .. " --merge --quiet"), 0, "--merge finds every case")
    t.equal(read_all(dir .. "/out/osc.csv"), reference.csv, "the table merged afterwards is the same")
    -- a job that can never start (held) is reported at once with Slurm's reason, not waited for
    os.execute("rm -rf " .. sh(dir .. "/out/cases"))
    local held = io.popen("cd " .. sh(here) .. " && " .. env .. "timeout -k 10 120 " .. sh(FERRO) .. " campaign " ..
                          sh(dir .. "/osc.lua") .. " --on slurm --sbatch --hold --timeout 60 --quiet 2>&1")
    local msg = held:read("a")
    local held_ok = held:close()
    t.check(not held_ok and msg:find("will not run unless it is released", 1, true) and msg:find("JobHeldUser", 1, true),
            "a held job array stops the wait with Slurm's reason (got: " .. msg:gsub("%s+$", "") .. ")")
    local held_job = msg:match("Slurm job (%d+)")
    if held_job then os.execute(env .. "scancel " .. held_job .. " >/dev/null 2>&1") end
  end)
  os.execute("sh tests/slurm/node.sh stop " .. sh(node) .. " >/dev/null 2>&1")
  local left = io.popen("for f in " .. sh(node) .. "/*.pid; do [ -f \"$f\" ] && echo \"$f\"; done"):read("a")
  t.equal(left, "", "the daemons are stopped (no pid file left)")
  if not ok then error(err, 0) end
end

function T.gnu_parallel_matches_local(t)
  if not os.execute("command -v parallel >/dev/null 2>&1") then t.skip("GNU parallel is not installed (Debian: parallel)") end
  local reference = local_table(t)
  local dir = fresh(t, "parallel")
  local st = run(sh(FERRO) .. " campaign " .. sh(osc_file(dir)) .. " --on parallel --jobs 2 --quiet")
  t.equal(st, 0, "GNU parallel ran every case")
  local log = rows(read_all(dir .. "/out/parallel/joblog"))
  t.equal(#log, 21, "the joblog has a header and a line a case (for --resume-failed)")
  t.equal(read_all(dir .. "/out/osc.csv"), reference.csv, "the merged table is identical to the local run's")
end

-- case 2 raises, case 3 exits without a result, case 4 kills its own worker until a marker exists
local FAILING = [[
local DIR = %q
return ferro.campaign { name = "fail", dir = DIR .. "/out", cases = DIR .. "/jobs.txt",
  run = function(case)
    local f = io.open(DIR .. "/ran.txt", "a"); f:write(case.n, "\n"); f:close()
    if case.what == "raise" then error("spring " .. case.n .. " broke") end
    if case.what == "exit" then os.exit(3) end
    if case.what == "kill" and not io.open(DIR .. "/marker") then
      local pid = io.open("/proc/self/stat"):read("l"):match("^(%%d+)")
      os.execute("kill -KILL " .. pid)
    end
    return { twice = 2 * case.n }
  end }
]]

function T.failures_reported_others_finish_killed_rerun(t)
  local dir = fresh(t, "fail")
  write(dir .. "/jobs.txt", "# one case a line\nn=1 what=ok\nn=2 what=raise\nn=3 what=exit\n\nn=4 what=kill\nn=5 what=ok\n")
  local file = dir .. "/fail.lua"
  write(file, string.format(FAILING, dir))
  local st = run(sh(FERRO) .. " campaign " .. sh(file) .. " --jobs 2 --quiet")
  t.equal(st, 1, "ferro campaign exits 1 when cases failed")
  local r = rows(read_all(dir .. "/out/fail.csv"))
  t.equal(#r, 6, "one row a case, the failed ones included")
  t.equal(r[1], "case,n,what,twice,error", "job-list parameters in their order, then the quantities, then the error")
  t.equal(r[2], "1,1,ok,2,", "case 1 finished")
  t.check(r[3]:find("^2,2,raise,,.*spring 2 broke$") ~= nil, "case 2 is listed with its error: " .. tostring(r[3]))
  t.check(r[4]:find("^3,3,exit,,.*exited with status 3") ~= nil, "case 3: its worker's exit status: " .. tostring(r[4]))
  t.check(r[5]:find("^4,4,kill,,.*killed by signal 9") ~= nil, "case 4: the signal that killed its worker: " .. tostring(r[5]))
  t.equal(r[6], "5,5,ok,10,", "case 5 finished after the failures")
  local failed = rows(read_all(dir .. "/out/failed.csv"))
  t.equal(#failed, 4, "failed.csv lists the three failed cases")
  write(dir .. "/marker", "")
  write(dir .. "/ran.txt", "")
  run(sh(FERRO) .. " campaign " .. sh(file) .. " --jobs 2 --quiet")
  local again = rows(read_all(dir .. "/ran.txt"))
  table.sort(again)
  t.equal(table.concat(again, " "), "3 4", "on resume only the killed workers' cases run again (not the finished, not the raised)")
  r = rows(read_all(dir .. "/out/fail.csv"))
  t.equal(r[5], "4,4,kill,8,", "the killed case finished on resume")
  -- a result cut short (as a writer without the rename could leave it) is not taken as a result
  local whole = read_all(dir .. "/out/cases/00005.lua")
  write(dir .. "/out/cases/00005.lua", whole:sub(1, #whole // 2))
  write(dir .. "/ran.txt", "")
  run(sh(FERRO) .. " campaign " .. sh(file) .. " --jobs 2 --quiet")
  again = rows(read_all(dir .. "/ran.txt"))
  table.sort(again)
  t.equal(table.concat(again, " "), "3 5", "a half-written result counts as none: case 5 runs again (and case 3, still without one)")
  local d = require("ferro.datafile").load(dir .. "/out/cases/00005.lua")
  t.equal(d.result.twice, 10, "and its result is whole again")
  local tmp = io.popen("ls " .. sh(dir .. "/out/cases")):read("a")
  t.check(not tmp:find("tmp"), "no temporary file left in the cases folder")
  write(dir .. "/ran.txt", "")
  run(sh(FERRO) .. " campaign " .. sh(file) .. " --retry-failed --quiet")
  again = rows(read_all(dir .. "/ran.txt"))
  table.sort(again)
  t.equal(table.concat(again, " "), "2 3", "--retry-failed reruns the failed cases alone")
  -- the job list edited: case 1 now has other parameters, so its old result is not taken
  write(dir .. "/jobs.txt", "n=7 what=ok\nn=2 what=raise\nn=3 what=exit\nn=4 what=kill\nn=5 what=ok\n")
  write(dir .. "/ran.txt", "")
  run(sh(FERRO) .. " campaign " .. sh(file) .. " --jobs 1 --quiet")
  t.equal(read_all(dir .. "/ran.txt"), "7\n3\n", "a case whose parameters changed runs again (and the one without a result)")
  t.equal(rows(read_all(dir .. "/out/fail.csv"))[2], "1,7,ok,14,", "with its new parameters")
end

-- the same failures with every worker a new program (--exec), as Slurm and GNU parallel start them
function T.failures_reported_with_exec_workers(t)
  local dir = fresh(t, "fail_exec")
  write(dir .. "/jobs.txt", "n=1 what=ok\nn=2 what=raise\nn=3 what=exit\nn=4 what=kill\n")
  local file = dir .. "/fail.lua"
  write(file, string.format(FAILING, dir))
  t.equal(run(sh(FERRO) .. " campaign " .. sh(file) .. " --jobs 2 --quiet --exec"), 1, "ferro campaign --exec exits 1 when cases failed")
  local r = rows(read_all(dir .. "/out/fail.csv"))
  t.equal(r[2], "1,1,ok,2,", "case 1 finished")
  t.check((r[3] or ""):find("^2,2,raise,,.*spring 2 broke$") ~= nil, "case 2 is listed with its error: " .. tostring(r[3]))
  t.check((r[4] or ""):find("^3,3,exit,,.*exited with status 3") ~= nil, "case 3: its worker's exit status: " .. tostring(r[4]))
  t.check((r[5] or ""):find("^4,4,kill,,.*killed by signal 9") ~= nil, "case 4: the signal that killed its worker: " .. tostring(r[5]))
end

-- SIGINT to the pool: the workers stop, the finished cases stay, a rerun finishes the others
function T.interrupt_keeps_finished_cases(t)
  local dir = fresh(t, "interrupt")
  local file = dir .. "/slow.lua"
  write(file, string.format([[
return ferro.campaign { name = "slow", dir = %q, vary = { n = { 1, 2, 3, 4, 5, 6, 7, 8 } },
  run = function(case)
    local t0 = os.clock()
    while os.clock() - t0 < 0.4 do end
    return { square = case.n * case.n }
  end }
]], dir .. "/out"))
  local pidfile = dir .. "/pid"
  local inner = "echo $$ > " .. sh(pidfile) .. "; exec " .. sh(FERRO) .. " campaign " .. sh(file) .. " --jobs 2 --quiet"
  run("(sh -c " .. sh(inner) .. " > " .. sh(dir .. "/log") .. " 2>&1; echo $? > " .. sh(dir .. "/status") .. ") &")
  for _ = 1, 100 do
    if (read_all(pidfile) or ""):find("%d") then break end
    os.execute("sleep 0.05")
  end
  local pid = read_all(pidfile):match("%d+")
  -- wait until a case has finished, then Ctrl-C
  for _ = 1, 200 do
    if io.open(dir .. "/out/cases/00001.lua") or io.open(dir .. "/out/cases/00002.lua") then break end
    os.execute("sleep 0.05")
  end
  os.execute("kill -INT " .. pid)
  for _ = 1, 200 do
    if not os.execute("kill -0 " .. pid .. " 2>/dev/null") then break end
    os.execute("sleep 0.05")
  end
  t.check(not os.execute("kill -0 " .. pid .. " 2>/dev/null"), "the pool ended after Ctrl-C")
  for _ = 1, 100 do
    if read_all(dir .. "/status") then break end
    os.execute("sleep 0.05")
  end
  t.equal(tonumber(read_all(dir .. "/status")), 130, "ferro campaign exits 130 (interrupted)")
  local busy = io.popen("pgrep -f -- " .. sh("[c]ampaign " .. file) .. " | wc -l"):read("a")
  t.equal(tonumber(busy), 0, "no worker left running")
  local r = rows(read_all(dir .. "/out/slow.csv"))
  local done = 0
  for i = 2, #r do if r[i]:find(",$") then done = done + 1 end end
  t.check(done >= 1 and done < 8, "some cases finished before the interrupt, not all: " .. done)
  t.check((read_all(dir .. "/log") or ""):find("interrupted", 1, true) ~= nil, "the pool says it was interrupted")
  run(sh(FERRO) .. " campaign " .. sh(file) .. " --jobs 2 --quiet")
  r = rows(read_all(dir .. "/out/slow.csv"))
  t.equal(r[9], "8,8,64,", "the rerun finished the rest")
end

-- a campaign's model is built and equilibrated once and saved; each case loads it
function T.saved_model_shared_by_cases(t)
  local dir = fresh(t, "model")
  local file = dir .. "/model.lua"
  write(file, string.format([[
local load = ferro.load   -- each load of the saved model noted in loads.txt
function ferro.load(...)
  local f = io.open(%q, "a"); f:write(ferro.core.pid(), "\n"); f:close()
  return load(...)
end
return ferro.campaign { name = "load", dir = %q, vary = { g = { 1, 2 } },
  model = function()
    local v = ferro.vehicle { name = "block" }
    local b = v:carbody { mass = 1000, inertia = { 1, 1, 1 }, h = 1 }
    v:connect(v.track, b, ferro.spring { name = "s", k = { 1e6, 1e6, 2e6 } })
    v:equilibrate()
    return v
  end,
  run = function(case, info)
    local v = info.vehicle()
    local sim = ferro.simulation { vehicle = v }
    return { z = sim:get("1.z"), fresh = info.vehicle() ~= v }
  end }
]], dir .. "/loads.txt", dir .. "/out"))
  t.equal(run(sh(FERRO) .. " campaign " .. sh(file) .. " --quiet"), 0, "both cases finished")
  t.check(io.open(dir .. "/out/model.lua") ~= nil, "the model was saved in the campaign folder")
  local r = rows(read_all(dir .. "/out/load.csv"))
  local z = tonumber(split(r[2])[4])
  t.near(z, -1000 * 9.81 / 2e6, 1e-6, "the loaded model is the equilibrated one: z = -m g / k")
  t.equal(split(r[2])[3], "true", "a second info.vehicle() in a case is a vehicle of its own")
  -- the forked workers find the model loaded by the pool: one load for the cases' first calls, plus
  -- the second call of each case; with --exec each case loads it twice
  t.equal(#rows(read_all(dir .. "/loads.txt")), 1 + 2, "the pool loaded the saved model once for the forked workers")
  os.execute("rm -f " .. sh(dir .. "/loads.txt") .. " " .. sh(dir .. "/out/cases") .. "/*")
  t.equal(run(sh(FERRO) .. " campaign " .. sh(file) .. " --quiet --exec"), 0, "--exec: both cases finished")
  t.equal(#rows(read_all(dir .. "/loads.txt")), 4, "--exec: each case loads the model itself")
  t.equal(rows(read_all(dir .. "/out/load.csv"))[2], r[2], "--exec: the same result")
end

-- the local pool of `ferro campaign` forks its workers: the program starts and the campaign file
-- runs once, in the pool; each case still runs in a process of its own with a log of its own, and
-- --exec (every worker a new program) gives the same table
local FORKED = [[
local DIR = %q
local f = io.open(DIR .. "/loads.txt", "a"); f:write(ferro.core.pid(), "\n"); f:close()
return ferro.campaign { name = "fork", dir = DIR .. "/out", vary = { n = { 1, 2, 3, 4, 5, 6 } },
  run = function(case)
    print("case " .. case.n .. " says hello")
    return { square = case.n * case.n, pid = ferro.core.pid() }
  end }
]]

function T.forked_workers_load_the_file_once(t)
  local dir = fresh(t, "fork")
  local file = dir .. "/fork.lua"
  write(file, string.format(FORKED, dir))
  t.equal(run(sh(FERRO) .. " campaign " .. sh(file) .. " --jobs 2 --quiet"), 0, "every case finished")
  local loads = rows(read_all(dir .. "/loads.txt"))
  t.equal(#loads, 1, "the campaign file ran once, in the pool (the workers are forked from it)")
  local r = rows(read_all(dir .. "/out/fork.csv"))
  t.equal(r[1], "case,n,pid,square,error", "the table's columns")
  local pids, distinct = {}, 0
  for i = 2, #r do
    local f = split(r[i])
    t.equal(tonumber(f[4]), (i - 1) ^ 2, "case " .. (i - 1) .. "'s result")
    if not pids[f[3]] then distinct = distinct + 1; pids[f[3]] = true end
    t.check(f[3] ~= loads[1], "case " .. (i - 1) .. " ran in a worker, not in the pool")
    t.check((read_all(string.format("%s/out/logs/%05d.log", dir, i - 1)) or ""):find("case " .. (i - 1) .. " says hello", 1, true) ~= nil,
            "case " .. (i - 1) .. "'s output is in its own log")
  end
  t.equal(distinct, 6, "each case in a process of its own")
  os.execute("rm -rf " .. sh(dir .. "/out") .. " && : > " .. sh(dir .. "/loads.txt"))
  t.equal(run(sh(FERRO) .. " campaign " .. sh(file) .. " --jobs 2 --quiet --exec"), 0, "--exec: every case finished")
  t.equal(#rows(read_all(dir .. "/loads.txt")), 7, "--exec: the pool and each of the 6 workers ran the file")
  local e = rows(read_all(dir .. "/out/fork.csv"))
  for i = 2, #e do t.equal(split(e[i])[4], split(r[i])[4], "--exec: case " .. (i - 1) .. " the same result") end
end

-- a simulation of one mass on a spring, for the fixtures below (campaign files)
local ONE_MASS = [[
local function one_mass()
  local v = ferro.vehicle { name = "m", gravity = 0 }
  local body = v:carbody { mass = 1000, inertia = { 1, 1, 1 }, h = 1 }
  v:connect(v.track, body, ferro.spring { k = { 0, 0, 1e6 } })
  return ferro.simulation { vehicle = v, dt = 1e-4 }
end]]

-- a forked worker ends without closing its Lua state, but what a case leaves open is not lost: its
-- simulations' recordings are finished and its files flushed; a simulation the pool had open
-- before forking is left to the pool
function T.forked_worker_finalises_what_a_case_left_open(t)
  local dir = fresh(t, "finalise")
  local file = dir .. "/open.lua"
  write(file, string.format([[
local DIR = %q
%s
return ferro.campaign { name = "open", dir = DIR .. "/out", vary = { n = { 1, 2 } },
  run = function(case)
    local sim = one_mass()
    sim:set { ["1.z"] = 0.01 }
    sim:record { file = DIR .. "/rec" .. case.n .. ".csv", rate = 1000 }
    sim:run { time = 0.5 }                                        -- never closed
    local f = io.open(DIR .. "/text" .. case.n .. ".txt", "w")
    f:write(string.rep("x", 100000))                               -- never closed either
    return { n2 = case.n * case.n }
  end }
]], dir, ONE_MASS))
  t.equal(run(sh(FERRO) .. " campaign " .. sh(file) .. " --jobs 2 --quiet"), 0, "both cases finished")
  for n = 1, 2 do
    local rec = rows(read_all(dir .. "/rec" .. n .. ".csv"))
    t.check(#rec >= 501, string.format("case %d: the recording left open has all its rows (%d lines)", n, #rec))
    t.equal(#(read_all(dir .. "/text" .. n .. ".txt") or ""), 100000, "case " .. n .. ": the file left open is whole")
  end
end

function T.forked_workers_leave_the_pools_recording_alone(t)
  local dir = fresh(t, "poolrec")
  local file = dir .. "/pool.lua"
  write(file, string.format([[
local DIR = %q
%s
local sim = one_mass()
sim:record { file = DIR .. "/pool.csv", rate = 1000 }
sim:run { time = 0.2 }
local c = ferro.campaign { name = "p", dir = DIR .. "/out", vary = { n = { 1, 2, 3 } },
                           run = function(case) return { n2 = case.n * case.n } end }
local s = c:run { fork = true, progress = false }
assert(s.done == 3, "the three cases")
sim:run { time = 0.2 }
sim:close()
]], dir, ONE_MASS))
  t.equal(run(sh(FERRO) .. " " .. sh(file)), 0, "the script ran")
  local rec = rows(read_all(dir .. "/pool.csv"))
  local last, ok = -1, true
  for i = 2, #rec do
    local tt = tonumber(rec[i]:match("^[^,]+"))
    if not tt or tt <= last then ok = false end
    last = tt or last
  end
  t.check(ok and #rec >= 401 and #rec <= 403, string.format("the pool's recording is whole, once, in order (%d lines)", #rec))
end

function T.bad_input_is_named(t)
  local ok_run = function() return {} end
  t.check_error(function() ferro.campaign { name = "a b", vary = { x = { 1 } }, run = ok_run } end, "field 'name'")
  t.check_error(function() ferro.campaign { name = "a", run = ok_run } end, "give either 'vary' or 'cases'")
  t.check_error(function() ferro.campaign { name = "a", vary = { x = {} }, run = ok_run } end, "vary.x must be a non%-empty list")
  t.check_error(function() ferro.campaign { name = "a", vary = { x = { 0 / 0 } }, run = ok_run } end, "vary.x%[1%] must be a finite number")
  t.check_error(function() ferro.campaign { name = "a", vary = { x = { 1 } } } end, "field 'run' must be a function")
  t.check_error(function() ferro.campaign { name = "a", vary = { x = { 1 }, y = { 2 } }, order = { "x" }, run = ok_run } end,
                "order: 'y' of 'vary' is missing")
  local c = ferro.campaign { name = "a", vary = { x = { 1, 2 }, y = { "p", "q", "r" } }, order = { "y", "x" }, run = ok_run }
  t.equal(#c.cases, 6, "every combination")
  t.equal(c.cases[2].y .. c.cases[2].x, "p2", "the first name of order varies slowest")
  t.check_error(function() c:run { on = "cloud" } end, "field 'on' must be \"local\", \"slurm\" or \"parallel\"")
  t.check_error(function() c:run { fork = "yes" } end, "field 'fork' must be true or false")
  local p = io.popen(sh(FERRO) .. " campaign --bogus 2>&1")
  local msg = p:read("a")
  p:close()
  t.check(msg:find("unknown option '--bogus'", 1, true) ~= nil, "ferro campaign names a bad option")
end

return T
