-- Campaigns: parameter sweeps, each case in a process of its own (forked from the local pool, or the
-- program ferro campaign FILE --case I), run by a local process pool (ferro.core.pool_*), a Slurm job
-- array or GNU parallel; every case writes its result atomically to DIR/cases/, and the results
-- merge into one CSV (DIR/NAME.csv).
local core = require "ferro.core"
local util = require "ferro.util"
local datafile = require "ferro.datafile"

local fail = util.fail
local campaign = { define_only = false }
local C = {}
C.__index = C
C.__name = "ferro.Campaign"

local FIELDS = util.set { "name", "vary", "order", "cases", "run", "dir", "model" }
local STOP = setmetatable({}, { __tostring = function() return "campaign defined" end })

local function is_value(v)
  local tv = type(v)
  return tv == "string" or tv == "boolean" or (tv == "number" and util.finite(v))
end

local function exists(path)
  local f = io.open(path, "r")
  if f then f:close() end
  return f ~= nil
end

-- shell quoting of one word
local function sh(s)
  return "'" .. tostring(s):gsub("'", "'\\''") .. "'"
end

-- a job-list file: one case a line, key=value words; # comments and blank lines skipped
local function read_joblist(path)
  local f, msg = io.open(path, "r")
  if not f then fail("ferro.campaign: cases: %s", msg) end
  local cases, order, seen, n = {}, {}, {}, 0
  for line in f:lines() do
    n = n + 1
    line = line:gsub("#.*", "")
    if line:find("%S") then
      local case = {}
      for word in line:gmatch("%S+") do
        local k, v = word:match("^([%a_][%w_]*)=(.*)$")
        if not k then f:close(); fail("ferro.campaign: %s:%d: expected key=value words, got '%s'", path, n, word) end
        if case[k] ~= nil then f:close(); fail("ferro.campaign: %s:%d: '%s' given twice", path, n, k) end
        case[k] = tonumber(v) or (v == "true" and true) or (v ~= "false" and v)
        if not seen[k] then seen[k] = true; order[#order + 1] = k end
      end
      cases[#cases + 1] = case
    end
  end
  f:close()
  return cases, order
end

-- every combination of the values of vary, the first name of order varying slowest
local function expand(vary, order)
  local cases = { {} }
  for _, k in ipairs(order) do
    local out = {}
    for _, base in ipairs(cases) do
      for _, v in ipairs(vary[k]) do
        local c = {}
        for kk, vv in pairs(base) do c[kk] = vv end
        c[k] = v
        out[#out + 1] = c
      end
    end
    cases = out
  end
  return cases
end

local function check_vary(vary, order)
  if type(vary) ~= "table" then fail("ferro.campaign: field 'vary' must be a table { name = { values... } }") end
  local keys = {}
  for k, list in pairs(vary) do
    if type(k) ~= "string" or not k:match("^[%a_][%w_]*$") then
      fail("ferro.campaign: vary: parameter names are identifiers, got '%s'", tostring(k))
    end
    if type(list) ~= "table" or #list == 0 then fail("ferro.campaign: vary.%s must be a non-empty list of values", k) end
    for i, v in ipairs(list) do
      if not is_value(v) then fail("ferro.campaign: vary.%s[%d] must be a finite number, a string or a boolean", k, i) end
    end
    keys[#keys + 1] = k
  end
  if #keys == 0 then fail("ferro.campaign: field 'vary' names no parameter") end
  table.sort(keys)
  if order == nil then return keys end
  if type(order) ~= "table" then fail("ferro.campaign: field 'order' must be a list of the names in 'vary'") end
  local inorder = {}
  for _, k in ipairs(order) do
    if vary[k] == nil then fail("ferro.campaign: order: '%s' is not a name in 'vary'", tostring(k)) end
    if inorder[k] then fail("ferro.campaign: order: '%s' given twice", k) end
    inorder[k] = true
  end
  for _, k in ipairs(keys) do
    if not inorder[k] then fail("ferro.campaign: order: '%s' of 'vary' is missing", k) end
  end
  return order
end

local function check_cases(list, order)
  if type(list) == "string" then return read_joblist(list) end
  if type(list) ~= "table" or #list == 0 then fail("ferro.campaign: field 'cases' must be a non-empty list of tables or a job-list file name") end
  local cols, seen = {}, {}
  for i, case in ipairs(list) do
    if type(case) ~= "table" then fail("ferro.campaign: cases[%d] must be a table of parameter = value", i) end
    for k, v in pairs(case) do
      if type(k) ~= "string" or not k:match("^[%a_][%w_]*$") then fail("ferro.campaign: cases[%d]: parameter names are identifiers", i) end
      if not is_value(v) then fail("ferro.campaign: cases[%d].%s must be a finite number, a string or a boolean", i, k) end
      if not seen[k] then seen[k] = true; cols[#cols + 1] = k end
    end
  end
  table.sort(cols)
  return list, order or cols
end

-- ferro.campaign{ name = "speeds", vary = { speed = {...}, mu = {...} } | cases = {...} | "jobs.txt",
--   order = { ... }, run = function(case, info) ... return { quantity = value } end,
--   model = function() return vehicle end, dir = "campaign-speeds" }
function campaign.new(t)
  util.check_fields(t, FIELDS, "ferro.campaign")
  if type(t.name) ~= "string" or not t.name:match("^[%w_%.%-]+$") then
    fail("ferro.campaign: field 'name' must be a name of letters, digits, '_', '.' or '-'")
  end
  if type(t.run) ~= "function" then fail("ferro.campaign: field 'run' must be a function(case, info) returning a table") end
  if t.model ~= nil and type(t.model) ~= "function" then fail("ferro.campaign: field 'model' must be a function returning a vehicle") end
  if t.dir ~= nil and (type(t.dir) ~= "string" or t.dir == "") then fail("ferro.campaign: field 'dir' must be a folder name") end
  if (t.vary == nil) == (t.cases == nil) then fail("ferro.campaign: give either 'vary' or 'cases'") end
  local cases, columns
  if t.vary then
    columns = check_vary(t.vary, t.order)
    cases = expand(t.vary, columns)
  else
    cases, columns = check_cases(t.cases, t.order)
  end
  local src = debug.getinfo(2, "S").source
  local c = setmetatable({ name = t.name, cases = cases, columns = columns, run_case_fn = t.run, model = t.model,
                           dir = t.dir or ("campaign-" .. t.name),
                           file = src:sub(1, 1) == "@" and src:sub(2) or nil }, C)
  if campaign.define_only then
    campaign.defined = c
    error(STOP, 0)
  end
  return c
end

function C:__tostring()
  return string.format("campaign %q: %d cases (%s) in %s", self.name, #self.cases, table.concat(self.columns, ", "), self.dir)
end

local function id(i) return string.format("%05d", i) end
function C:result_file(i) return self.dir .. "/cases/" .. id(i) .. ".lua" end
function C:error_file(i) return self.dir .. "/cases/" .. id(i) .. ".err.lua" end
function C:log_file(i) return self.dir .. "/logs/" .. id(i) .. ".log" end
function C:model_file() return self.dir .. "/model.lua" end

-- a case's result or error file: whole or none, not synced to the disk (C:status reads it back whole,
-- and one cut short by a crash of the machine counts as no result)
local function save(path, value)
  core.save_result(path, "return " .. util.serialise(value) .. "\n")
end

-- the worker's side: case i run here, its result or its error written whole (never half a file)
function C:run_one(i)
  local case = self.cases[i]
  if not case then error(string.format("campaign %s: no case %s (it has %d)", self.name, tostring(i), #self.cases), 0) end
  if self:status(i) == "done" then return true end
  local copy = {}
  for k, v in pairs(case) do copy[k] = v end
  local info = { index = i, dir = self.dir, model_file = self:model_file() }
  function info.vehicle()
    local pre = self.preloaded   -- a forked worker's first call: the model the pool loaded before the fork
    self.preloaded = nil
    if pre then return pre end
    if not exists(info.model_file) then error("campaign " .. self.name .. ": no saved model (give the campaign a 'model' function)", 2) end
    return require("ferro").load(info.model_file)
  end
  local t0 = core.clock()
  local ok, res = xpcall(self.run_case_fn, function(e)
    io.stderr:write(debug.traceback(tostring(e), 2), "\n")
    return tostring(e)
  end, copy, info)
  if ok then
    if type(res) ~= "table" then
      ok, res = false, "run returned " .. type(res) .. ", expected a table of quantity = value"
    else
      for k, v in pairs(res) do
        if type(k) ~= "string" or not is_value(v) then
          ok, res = false, string.format("run returned %s = %s: expected name = finite number, string or boolean",
                                         tostring(k), tostring(v))
          break
        end
      end
    end
  end
  if ok then
    save(self:result_file(i), { index = i, case = case, result = res, wall = core.clock() - t0 })
    os.remove(self:error_file(i))
  else
    io.stderr:write(string.format("case %d failed: %s\n", i, res))
    save(self:error_file(i), { index = i, case = case, error = res })
  end
  return ok
end

-- state of case i from its files: "done", "failed" (with the message) or nil (pending)
-- (a file that does not read back whole, which no ferro worker writes, or that holds other
-- parameters than case i has now, because the campaign was edited, counts as pending)
local function same_case(a, b)
  if type(a) ~= "table" or type(b) ~= "table" then return false end
  for k, v in pairs(a) do if b[k] ~= v then return false end end
  for k in pairs(b) do if a[k] == nil then return false end end
  return true
end

function C:status(i)
  if exists(self:result_file(i)) then
    local ok, d = pcall(datafile.load, self:result_file(i))
    if ok and type(d) == "table" and type(d.result) == "table" and same_case(d.case, self.cases[i]) then return "done", d end
  end
  if exists(self:error_file(i)) then
    local ok, d = pcall(datafile.load, self:error_file(i))
    if ok and type(d) == "table" and same_case(d.case, self.cases[i]) then return "failed", tostring(d.error) end
  end
  return nil
end

function C:prepare(opts)
  if self.file == nil then fail("campaign %s: defined outside a file; its workers load the file, so define it in a script", self.name) end
  core.mkdir(self.dir .. "/cases")
  core.mkdir(self.dir .. "/logs")
  self.dir = core.realpath(self.dir)
  self.file = core.realpath(self.file) or fail("campaign %s: cannot find its file '%s'", self.name, self.file)
  if opts.retry_failed then
    for i = 1, #self.cases do os.remove(self:error_file(i)) end
  end
  if self.model and not exists(self:model_file()) then
    local v = self.model()
    if type(v) ~= "table" or type(v.save) ~= "function" then fail("campaign %s: 'model' must return a ferro.vehicle", self.name) end
    v:save(self:model_file())
  end
  local pending = {}
  for i = 1, #self.cases do
    if not self:status(i) then pending[#pending + 1] = i end
  end
  return pending
end

local function fmt_time(s)
  if s ~= s or s == math.huge then return "?" end
  s = math.floor(s + 0.5)
  if s >= 3600 then return string.format("%dh%02dm", s // 3600, s % 3600 // 60) end
  if s >= 60 then return string.format("%dm%02ds", s // 60, s % 60) end
  return string.format("%ds", s)
end

local function progress_printer(self, total, skipped, enabled)
  local tty, last, t0 = core.isatty(2), -1, core.clock()
  return function(done, failed, running, final)
    if not enabled then return end
    local now = core.clock()
    if not final and not tty and now - last < 5 then return end
    last = now
    local ran = done + failed - skipped
    local left = total - done - failed
    local eta = ran > 0 and (now - t0) / ran * left or 0 / 0
    local line = string.format("campaign %s: %d/%d done, %d failed, %s%s elapsed, %s left", self.name,
                               done, total, failed, running and (running .. " running, ") or "", fmt_time(now - t0),
                               left == 0 and "0s" or "~" .. fmt_time(eta))
    io.stderr:write(tty and ("\r" .. line .. "\27[K") or line, (final or not tty) and "\n" or "")
  end
end

-- the ferro program the workers run: this one, or FERRO_PROGRAM (when the library runs inside
-- another Lua host, e.g. the stock lua5.4 with ferro.so)
function campaign.program()
  local p = os.getenv("FERRO_PROGRAM")
  if p and p ~= "" then return core.realpath(p) or fail("campaign: FERRO_PROGRAM '%s' not found", p) end
  p = core.exe_path()
  if not p:match("ferro[^/]*$") then
    fail("campaign: this host (%s) is not the ferro program: the workers run 'ferro campaign'; set FERRO_PROGRAM to it", p)
  end
  return p
end

local function worker_argv(self, cases)
  return { campaign.program(), "campaign", self.file, "--dir", self.dir, "--case", cases }
end

-- a worker forked from the pool (opts.fork): case i run in it as `ferro campaign FILE --case I` runs
-- it, without starting the program and loading the file again; returns the worker's pid in the pool
function C:fork_case(i)
  local pid = core.pool_fork(self:log_file(i))
  if pid ~= 0 then return pid end
  local ok, err = pcall(self.run_one, self, i)
  if not ok then io.stderr:write("ferro: ", tostring(err), "\n") end
  core.pool_exit(ok and 0 or 1)   -- never returns
end

-- the local pool: jobs processes at a time, started anew (exec) or forked from this one (opts.fork);
-- Ctrl-C stops the workers (their cases stay pending)
function C:run_local(pending, opts)
  local jobs = opts.jobs or core.cores()
  local running, nrun, next_i, lost = {}, 0, 1, {}
  local done, failed = 0, 0
  for i = 1, #self.cases do
    local st = self:status(i)
    if st == "done" then done = done + 1 elseif st == "failed" then failed = failed + 1 end
  end
  local progress = progress_printer(self, #self.cases, done + failed, opts.progress ~= false)
  if opts.fork and #pending > 0 and exists(self:model_file()) then
    -- loaded once here, so each forked worker has it already (a load that fails is left to the cases)
    local okv, v = pcall(require("ferro").load, self:model_file())
    self.preloaded = okv and v or nil
  end
  if opts.fork then collectgarbage("collect") end
  local interrupted = false
  core.clear_interrupt()
  local ok, err = pcall(function()
    while next_i <= #pending or nrun > 0 do
      while nrun < jobs and next_i <= #pending do
        local i = pending[next_i]
        local pid = opts.fork and self:fork_case(i) or core.pool_spawn(worker_argv(self, tostring(i)), self:log_file(i))
        running[pid], nrun, next_i = i, nrun + 1, next_i + 1
      end
      local pid, code, sig = core.pool_wait()
      if pid == nil then
        if code == "interrupted" then interrupted = true end
        break
      end
      local i = running[pid]
      if i then
        running[pid], nrun = nil, nrun - 1
        local st = self:status(i)
        if st == "done" then done = done + 1
        elseif st == "failed" then failed = failed + 1
        else
          failed = failed + 1
          lost[i] = sig ~= 0 and string.format("worker killed by signal %d (rerun on resume; log %s)", sig, self:log_file(i))
                    or string.format("worker exited with status %d and no result (rerun on resume; log %s)", code, self:log_file(i))
        end
        progress(done, failed, nrun)
      end
    end
  end)
  if not ok or interrupted then
    core.pool_kill_all("TERM")   -- every worker, also one started just before the interrupt
    core.clear_interrupt()
    while core.pool_wait() ~= nil do core.clear_interrupt() end
    interrupted = true
  end
  progress(done, failed, 0, true)
  if not ok and not tostring(err):find("interrupted") then error(err, 0) end
  return lost, interrupted
end

-- a Slurm job array: DIR/slurm/jobs.txt (the cases of task k on line k), DIR/slurm/campaign.sbatch
function C:write_slurm(pending, opts)
  core.mkdir(self.dir .. "/slurm")
  local chunk = opts.chunk or 1
  local lines = {}
  for k = 1, #pending, chunk do
    local part = {}
    for j = k, math.min(k + chunk - 1, #pending) do part[#part + 1] = tostring(pending[j]) end
    lines[#lines + 1] = table.concat(part, ",")
  end
  local jobs = self.dir .. "/slurm/jobs.txt"
  core.save_file(jobs, table.concat(lines, "\n") .. "\n")
  local cwd = core.realpath(".")
  local s = { "#!/bin/sh",
              "#SBATCH --job-name=ferro-" .. self.name,
              string.format("#SBATCH --array=1-%d%s", #lines, opts.throttle and ("%" .. opts.throttle) or ""),
              "#SBATCH --ntasks=1",
              "#SBATCH --cpus-per-task=1",
              "#SBATCH --output=" .. self.dir .. "/logs/slurm-%A_%a.log",
              "#SBATCH --chdir=" .. cwd }
  for _, extra in ipairs(opts.sbatch or {}) do s[#s + 1] = "#SBATCH " .. extra end
  s[#s + 1] = "# one task a line of jobs.txt: the cases it runs; each writes DIR/cases/<case>.lua"
  s[#s + 1] = "cases=$(sed -n \"${SLURM_ARRAY_TASK_ID}p\" " .. sh(jobs) .. ")"
  s[#s + 1] = table.concat({ "exec", sh(campaign.program()), "campaign", sh(self.file), "--dir", sh(self.dir), "--case" }, " ")
              .. " \"$cases\""
  local script = self.dir .. "/slurm/campaign.sbatch"
  core.save_file(script, table.concat(s, "\n") .. "\n")
  return script, #lines
end

local function capture(cmd)
  local p = io.popen(cmd .. " 2>&1", "r")
  local out = p:read("a")
  local ok, _, code = p:close()
  return out, ok, code
end

local function sleep(s) os.execute("sleep " .. s) end

-- the result and error files in DIR/cases (a quick count for progress; the merge reads them)
function C:count_files()
  local p = io.popen("ls " .. sh(self.dir .. "/cases") .. " 2>/dev/null")
  local done, failed = 0, 0
  for name in p:lines() do
    if name:match("^%d+%.err%.lua$") then failed = failed + 1 elseif name:match("^%d+%.lua$") then done = done + 1 end
  end
  p:close()
  return done, failed
end

-- a pending reason Slurm will not get over by itself (a job held after a failed launch or by hand,
-- a request no node or account can satisfy): the job would stay in the queue for ever. A down node
-- or partition may come back, so those wait (opts.timeout bounds the wait). squeue: "STATE REASON"
local STUCK_REASONS = { "launch failed requeued held", "JobHeldAdmin", "JobHeldUser", "BadConstraints",
                        "InvalidAccount", "InvalidQOS", "DependencyNeverSatisfied" }
local function slurm_stuck(squeue_out)
  for line in squeue_out:gmatch("[^\n]+") do
    local state, reason = line:match("^%s*(%S+)%s*(.-)%s*$")
    if state == "PENDING" then
      for _, r in ipairs(STUCK_REASONS) do
        if reason:find(r, 1, true) then return string.format("state %s, reason '%s'", state, reason) end
      end
    end
  end
  return nil
end

function C:run_slurm(pending, opts)
  if #pending == 0 then return nil end
  local script, ntasks = self:write_slurm(pending, opts)
  local out, ok = capture("sbatch --parsable " .. sh(script))
  if not ok then fail("campaign %s: sbatch failed: %s", self.name, out) end
  local job = out:match("^%s*(%d+)")
  if not job then fail("campaign %s: sbatch printed no job id: %s", self.name, out) end
  if opts.progress ~= false then
    io.stderr:write(string.format("campaign %s: Slurm job %s, %d array tasks (%s)\n", self.name, job, ntasks, script))
  end
  if opts.wait == false then return job end
  local t0 = core.clock()
  local progress = progress_printer(self, #self.cases, #self.cases - #pending, opts.progress ~= false)
  while true do
    local done, failed = self:count_files()
    progress(done, failed, nil)
    local q, qok = capture("squeue -h -j " .. job .. " -o '%T %r'")
    if not qok and not q:find("Invalid job id") then fail("campaign %s: squeue failed: %s", self.name, q) end
    if not q:find("%u") or not qok then break end
    local stuck = slurm_stuck(q)
    if stuck then
      fail("campaign %s: Slurm job %s will not run unless it is released or changed by hand: %s (it is left in the " ..
           "queue; the cases finished so far are kept, --merge merges them)", self.name, job, stuck)
    end
    if opts.timeout and core.clock() - t0 > opts.timeout then
      fail("campaign %s: Slurm job %s still queued or running after %g s", self.name, job, opts.timeout)
    end
    sleep(opts.poll or 1)
  end
  return job
end

-- GNU parallel: DIR/parallel/jobs.txt (one command a case, every case, so joblog lines keep their
-- sequence numbers) and DIR/parallel/run.sh; --resume-failed reruns the killed ones
function C:write_parallel(opts)
  core.mkdir(self.dir .. "/parallel")
  local exe = campaign.program()
  local lines = {}
  for i = 1, #self.cases do
    lines[i] = table.concat({ sh(exe), "campaign", sh(self.file), "--dir", sh(self.dir), "--case", tostring(i),
                              ">", sh(self:log_file(i)), "2>&1" }, " ")
  end
  local jobs = self.dir .. "/parallel/jobs.txt"
  core.save_file(jobs, table.concat(lines, "\n") .. "\n")
  local cmd = { "parallel", "--will-cite", "--jobs", tostring(opts.jobs or "100%"), "--joblog",
                sh(self.dir .. "/parallel/joblog"), "--resume-failed" }
  if opts.sshloginfile then
    cmd[#cmd + 1] = "--sshloginfile"
    cmd[#cmd + 1] = sh(opts.sshloginfile)
    cmd[#cmd + 1] = "--workdir"              -- the same folder on every machine (a shared file system)
    cmd[#cmd + 1] = sh(core.realpath("."))
  end
  cmd[#cmd + 1] = "<"
  cmd[#cmd + 1] = sh(jobs)
  local command = table.concat(cmd, " ")
  core.save_file(self.dir .. "/parallel/run.sh", "#!/bin/sh\ncd " .. sh(core.realpath(".")) .. " && exec " .. command .. "\n")
  return command
end

function C:run_parallel(opts)
  local command = self:write_parallel(opts)
  if opts.progress ~= false then io.stderr:write("campaign ", self.name, ": ", command, "\n") end
  local out, ok = capture(command)
  if not ok and not exists(self.dir .. "/parallel/joblog") then fail("campaign %s: GNU parallel failed: %s", self.name, out) end
  return command
end

local function csv_field(v)
  if v == nil then return "" end
  if math.type(v) == "integer" then return string.format("%d", v) end
  if type(v) == "number" then
    local s = string.format("%.15g", v)
    if tonumber(s) ~= v then s = string.format("%.17g", v) end
    return s
  end
  local s = tostring(v)
  if s:find('[,"\n\r]') then s = '"' .. s:gsub('"', '""') .. '"' end
  return s
end

-- the merged table DIR/NAME.csv: one row a case (its parameters first, then the quantities in name
-- order, then the error: empty for a finished case); DIR/failed.csv lists the failed cases alone
function C:merge(notes)
  notes = notes or {}
  local results, names, seen, failed = {}, {}, {}, {}
  for i = 1, #self.cases do
    local st, msg = self:status(i)
    if st == "done" then
      results[i] = msg.result
      for k in pairs(msg.result) do
        if not seen[k] then seen[k] = true; names[#names + 1] = k end
      end
    elseif st == "failed" then
      failed[#failed + 1] = { index = i, error = msg }
    else
      failed[#failed + 1] = { index = i, error = notes[i] or "no result: not run yet, or its worker was killed (rerun to resume)" }
    end
  end
  table.sort(names)
  local errors = {}
  for _, f in ipairs(failed) do errors[f.index] = f.error end
  local head = { "case" }
  for _, k in ipairs(self.columns) do head[#head + 1] = k end
  for _, k in ipairs(names) do head[#head + 1] = k end
  head[#head + 1] = "error"
  local rows, frows = { table.concat(head, ",") }, { "case," .. table.concat(self.columns, ",") .. ",error" }
  for i, case in ipairs(self.cases) do
    local r = { tostring(i) }
    for _, k in ipairs(self.columns) do r[#r + 1] = csv_field(case[k]) end
    local p = table.concat(r, ",")
    local res = results[i] or {}
    for _, k in ipairs(names) do r[#r + 1] = csv_field(res[k]) end
    r[#r + 1] = csv_field(errors[i])
    rows[#rows + 1] = table.concat(r, ",")
    if errors[i] then frows[#frows + 1] = p .. "," .. csv_field(errors[i]) end
  end
  local file = self.dir .. "/" .. self.name .. ".csv"
  core.save_file(file, table.concat(rows, "\n") .. "\n")
  core.save_file(self.dir .. "/failed.csv", table.concat(frows, "\n") .. "\n")
  return { file = file, cases = #self.cases, done = #self.cases - #failed, failed = failed, quantities = names }
end

local RUN_FIELDS = util.set { "on", "jobs", "throttle", "chunk", "wait", "retry_failed", "sshloginfile", "sbatch",
                              "progress", "timeout", "poll", "fork" }

local function check_run_opts(o)
  util.check_fields(o, RUN_FIELDS, "campaign:run")
  if o.on ~= nil and o.on ~= "local" and o.on ~= "slurm" and o.on ~= "parallel" then
    fail("campaign:run: field 'on' must be \"local\", \"slurm\" or \"parallel\", got %s", tostring(o.on))
  end
  for _, k in ipairs { "jobs", "throttle", "chunk" } do
    local v = o[k]
    if v ~= nil and (math.type(v) ~= "integer" or v < 1) then fail("campaign:run: field '%s' must be an integer >= 1", k) end
  end
  if o.sshloginfile ~= nil and type(o.sshloginfile) ~= "string" then fail("campaign:run: field 'sshloginfile' must be a file name") end
  if o.fork ~= nil and type(o.fork) ~= "boolean" then fail("campaign:run: field 'fork' must be true or false") end
  if o.sbatch ~= nil and type(o.sbatch) ~= "table" then fail("campaign:run: field 'sbatch' must be a list of sbatch options") end
end

-- c:run{ on = "local" | "slurm" | "parallel", jobs = N, throttle = N, chunk = N, wait = true,
--        retry_failed = false, sshloginfile = FILE, fork = false } -> the merge summary (with .job for
-- Slurm). fork = true (local): each worker is forked from this process, so it starts from this
-- process's state (what `ferro campaign FILE` does: there that state is the file run up to its
-- ferro.campaign{...}, as a worker started anew has it); false: each worker starts the program anew
function C:run(opts)
  opts = opts or {}
  check_run_opts(opts)
  local pending = self:prepare(opts)
  local on, notes, interrupted, job = opts.on or "local", {}, false, nil
  if on == "local" then
    notes, interrupted = self:run_local(pending, opts)
  elseif on == "slurm" then
    job = self:run_slurm(pending, opts)
    if opts.wait == false then return { job = job, dir = self.dir } end
  else
    self:run_parallel(opts)
  end
  local summary = self:merge(notes)
  summary.job, summary.interrupted = job, interrupted
  if interrupted then
    io.stderr:write(string.format("campaign %s: interrupted; %d of %d cases finished (rerun to resume)\n", self.name,
                                  summary.done, summary.cases))
  elseif opts.progress ~= false then
    for _, f in ipairs(summary.failed) do io.stderr:write(string.format("  case %d failed: %s\n", f.index, f.error)) end
    io.stderr:write(string.format("campaign %s: %d of %d cases finished%s; table %s\n", self.name, summary.done, summary.cases,
                                  interrupted and " (interrupted: rerun to resume)" or "", summary.file))
  end
  return summary
end

-- the campaign a file defines (stopped at its ferro.campaign{...}, so a script that also runs it
-- does not run it here)
function campaign.load(path)
  local text = datafile.read(path)
  if text and not text:find("campaign", 1, true) then error(path .. ": defines no campaign (no ferro.campaign{...} in it)", 0) end
  local chunk, err = loadfile(path)
  if not chunk then error(err, 0) end
  campaign.define_only, campaign.defined = true, nil
  local ok, res = pcall(chunk)
  campaign.define_only = false
  if not ok and res ~= STOP then error(res, 0) end
  local c = campaign.defined or (ok and getmetatable(res) == C and res) or nil
  if not c then error(path .. ": defines no campaign (call ferro.campaign{...} in it)", 0) end
  c.file = path
  return c
end

local USAGE = [[
usage: ferro campaign FILE [options]
  FILE defines a campaign with ferro.campaign{ name = ..., vary = {...} | cases = ..., run = function(case, info) ... end }
  --on local|slurm|parallel  backend (default local: a process pool on this machine)
  --jobs N          processes at a time (local: default the cores this process may use, as nproc; parallel: 100%)
  --dir D           campaign folder (default campaign-NAME): cases/, logs/, NAME.csv, failed.csv
  --throttle N      Slurm: at most N array tasks at once (--array=1-T%N)
  --chunk N         Slurm: N cases per array task (default 1)
  --sbatch OPT      Slurm: an extra #SBATCH line (repeatable), e.g. --sbatch --partition=short
  --no-wait         Slurm: submit, print the job id and return (merge later with --merge)
  --sshloginfile F  GNU parallel: run on the machines listed in F (a shared file system is needed)
  --retry-failed    rerun the cases that failed (finished cases are always kept)
  --merge           only merge the results there are into the table
  --quiet           no progress
  --timeout S       Slurm: give up waiting for the job after S seconds (the job is left in the queue)
  --exec            local: start each worker as a new program (default: forked from the pool, which
                    has the library and FILE loaded already)
  --case I[,J...]   run these cases here (what every worker does)
Finished cases are skipped on a rerun; a case killed with its worker is rerun.]]

local function parse_args(args)
  local o, file, i = { sbatch = {} }, nil, 1
  local function value(name)
    i = i + 1
    if args[i] == nil then error("ferro campaign: " .. name .. " needs a value\n" .. USAGE, 0) end
    return args[i]
  end
  local function int(name)
    local v = math.tointeger(tonumber(value(name)))
    if not v or v < 1 then error("ferro campaign: " .. name .. " expects an integer >= 1, got '" .. args[i] .. "'", 0) end
    return v
  end
  while args[i] do
    local a = args[i]
    if a == "--help" or a == "-h" then o.help = true
    elseif a == "--on" then o.on = value(a)
    elseif a == "--jobs" or a == "-j" then o.jobs = int(a)
    elseif a == "--throttle" then o.throttle = int(a)
    elseif a == "--chunk" then o.chunk = int(a)
    elseif a == "--dir" then o.dir = value(a)
    elseif a == "--sbatch" then o.sbatch[#o.sbatch + 1] = value(a)
    elseif a == "--sshloginfile" then o.sshloginfile = value(a)
    elseif a == "--no-wait" then o.wait = false
    elseif a == "--retry-failed" then o.retry_failed = true
    elseif a == "--merge" then o.merge = true
    elseif a == "--quiet" then o.progress = false
    elseif a == "--exec" then o.exec = true
    elseif a == "--case" then o.case = value(a)
    elseif a == "--timeout" then
      o.timeout = tonumber(value(a))
      if not o.timeout or o.timeout <= 0 then error("ferro campaign: --timeout expects seconds > 0, got '" .. args[i] .. "'", 0) end
    elseif a:sub(1, 1) == "-" then error("ferro campaign: unknown option '" .. a .. "'\n" .. USAGE, 0)
    elseif file then error("ferro campaign: one campaign file at a time (got '" .. file .. "' and '" .. a .. "')", 0)
    else file = a end
    i = i + 1
  end
  return o, file
end

-- ferro campaign ... (src/main.c): returns the exit status (0: every case finished); errors are
-- printed as one message (a case's traceback is in its log)
local main
function main(args)
  local o, file = parse_args(args)
  if o.help then print(USAGE); return 0 end
  if not file then error("ferro campaign: no campaign file given\n" .. USAGE, 0) end
  local c = campaign.load(file)
  if o.dir then c.dir = o.dir end
  if o.case then
    local all = true
    for word in o.case:gmatch("[^,%s]+") do
      local n = math.tointeger(tonumber(word))
      if not n then error("ferro campaign: --case expects case numbers, got '" .. word .. "'", 0) end
      all = c:run_one(n) and all
    end
    return 0   -- a failed case is a result (its error file); only a crash makes the worker fail
  end
  local summary
  if o.merge then
    summary = c:merge()
    if o.progress ~= false then io.stderr:write(string.format("campaign %s: %d of %d cases finished; table %s\n", c.name, summary.done, summary.cases, summary.file)) end
  else
    local ropts = {}
    for _, k in ipairs { "on", "jobs", "throttle", "chunk", "wait", "retry_failed", "sshloginfile", "progress", "timeout" } do ropts[k] = o[k] end
    if #o.sbatch > 0 then ropts.sbatch = o.sbatch end
    ropts.fork = not o.exec and (o.on == nil or o.on == "local")
    summary = c:run(ropts)
    if summary.job and o.wait == false then print(summary.job); return 0 end
  end
  if summary.interrupted then return 130 end
  return #summary.failed == 0 and 0 or 1
end

function campaign.main(args)
  local ok, status = pcall(main, args)
  if ok then return status end
  io.stderr:write("ferro: ", tostring(status), "\n")
  return 1
end

campaign.Campaign = C
return campaign
