-- Paced runs: a 5 s run at 200 Hz streamed to `ferro listen` on loopback arrives whole, in order, with
-- the recorder's values, and ends in the unpaced run's state bit for bit; commands from stdin act at
-- their frame exactly as sim:set / a speed change between two unpaced runs; bad commands are logged.
-- No timing thresholds: jitter and load are only checked to be reported and finite.
local FERRO = os.getenv("FERRO") or "./ferro"
local M = {}

local CH = { "1.1.1.y", "1.1.1.psi", "1.1.y", "1.y", "1.1.1.dy" }

local function vehicle_sim()
  local v = ferro.model("manchester1", { contact = "multi-hertz" })
  local sim = ferro.simulation{ vehicle = v, speed = 30, contact = "multi-hertz" }
  sim:set{ ["1.1.1.y"] = 0.002 }
  return sim, v
end

local function all_channels(v)
  local names = {}
  for _, b in ipairs(v.bodies) do
    if b.level > 0 then
      for _, d in ipairs { "x", "y", "z", "phi", "chi", "psi" } do
        names[#names + 1] = b.name .. "." .. d
        names[#names + 1] = b.name .. ".d" .. d
      end
    end
  end
  return names
end

local function same_state(t, a, b, v, what)
  local differ = 0
  for _, n in ipairs(all_channels(v)) do if a:get(n) ~= b:get(n) then differ = differ + 1 end end
  t.equal(differ, 0, what .. ": every position and velocity equal bit for bit")
  t.check(a.time == b.time and a.distance == b.distance, what .. ": same time and distance")
end

local function read_csv(path)
  local rows, header = {}, nil
  for line in io.lines(path) do
    local r = {}
    for x in line:gmatch("[^,]+") do r[#r + 1] = x end
    if not header then header = r else
      for i = 1, #r do r[i] = tonumber(r[i]) end
      rows[#rows + 1] = r
    end
  end
  return header, rows
end

local function finite(x) return type(x) == "number" and x == x and x ~= math.huge and x ~= -math.huge end

function M.stream_to_listener_matches_record_and_unpaced(t)
  local out = t.tmpdir .. "/rt_listen.csv"
  local rec = t.tmpdir .. "/rt_record.csv"
  local l = assert(io.popen(string.format("%s listen 0 --out %s --timeout 30", FERRO, out)))
  local port = tonumber(l:read("l"):match("listening on 127%.0%.0%.1:(%d+)"))
  t.check(port ~= nil, "the receiver reports the port it bound on 127.0.0.1")
  local sim, v = vehicle_sim()
  sim:record{ file = rec, rate = 200, channels = CH }
  local r = sim:run{ time = 5, realtime = 1, rate = 200, stream = { port = port, channels = CH } }
  sim:close_record()
  local summary = l:read("a")
  l:close()
  local rt = r.realtime
  t.equal(rt.frames, 1001, "1001 frames (the initial state and 1000 frames of 5 ms)")
  t.check(summary:find("received 1001 frames, 0 lost, 0 out of order", 1, true) ~= nil, "the receiver got them all: " .. summary)
  t.equal(rt.send_errors, 0, "no send failed")
  t.check(math.type(rt.misses) == "integer" and rt.misses >= 0, "deadline misses counted")
  for _, k in ipairs { "jitter_min", "jitter_median", "jitter_p99", "jitter_max", "load", "load_max" } do
    t.check(finite(rt[k]) and rt[k] >= 0, k .. " reported and finite")
  end
  t.check(rt.jitter_min <= rt.jitter_median and rt.jitter_median <= rt.jitter_p99 and rt.jitter_p99 <= rt.jitter_max,
          "min <= median <= 99th percentile <= max")
  local lh, lrows = read_csv(out)
  local _, rrows = read_csv(rec)
  t.equal(#lrows, #rrows, "as many frames as recorded rows")
  t.equal(lh[4], "1.1.1.y [m]", "the header names the channels with their units")
  local order, bad, maxdev = 0, 0, 0
  for i, row in ipairs(lrows) do
    if row[1] ~= i - 1 then order = order + 1 end
    local ref = rrows[i]
    if ref then
      if math.abs(row[2] - ref[1]) > 1e-9 then bad = bad + 1 end             -- time
      for c = 1, #CH do
        local dev = math.abs(row[3 + c] - ref[2 + c])   -- recorder: time, s, channels (%.10g)
        maxdev = math.max(maxdev, dev / math.max(math.abs(ref[2 + c]), 1e-12))
        if dev > 1e-9 * math.abs(ref[2 + c]) + 1e-18 then bad = bad + 1 end
      end
    end
  end
  t.equal(order, 0, "frames numbered 0, 1, 2, ... in order")
  t.equal(bad, 0, string.format("every streamed value equals the recorded one (largest relative deviation %.2g)", maxdev))
  local ref = vehicle_sim()
  ref:run{ time = 5 }
  same_state(t, sim, ref, v, "paced and unpaced runs")
end

-- a child ferro runs a paced run reading commands from its stdin; the parent writes them at once
local CHILD = [[
local v = ferro.model("manchester1", { contact = "multi-hertz" })
local sim = ferro.simulation{ vehicle = v, speed = 30, contact = "multi-hertz" }
local r = sim:run{ time = 1, realtime = 5, rate = 100, commands = "stdin", quiet = true }
local f = assert(io.open(arg[1], "w"))
for _, c in ipairs(r.realtime.commands) do
  f:write(string.format("%d|%s|%s|%s\n", c.frame, tostring(c.accepted), c.command, c.result))
end
for _, b in ipairs(v.bodies) do
  if b.level > 0 then
    for _, d in ipairs { "x", "y", "z", "phi", "chi", "psi" } do
      f:write(string.format("%s.%s=%a\n%s.d%s=%a\n", b.name, d, sim:get(b.name .. "." .. d), b.name, d, sim:get(b.name .. ".d" .. d)))
    end
  end
end
f:close()
]]

function M.stdin_commands_act_at_their_frame(t)
  local script, res = t.tmpdir .. "/rt_child.lua", t.tmpdir .. "/rt_child.out"
  local f = assert(io.open(script, "w")); f:write(CHILD); f:close()
  local p = assert(io.popen(string.format("%s %s %s", FERRO, script, res), "w"))
  p:write("@40 speed=20\n@60 1.1.1.y=0.003 1.1.1.dpsi=0.01\n@70 bogus.y=1\n@75 1.1.1.y=nan 1.1.1.L.Q=5\n@80 1.1.1.torque=800\nflap\n")
  p:close()
  local log, state = {}, {}
  for line in io.lines(res) do
    local fr, acc, cmd, why = line:match("^(%d+)|(%a+)|([^|]*)|(.*)$")
    if fr then log[#log + 1] = { frame = tonumber(fr), accepted = acc == "true", command = cmd, result = why }
    else local k, x = line:match("^(.-)=(.*)$"); state[k] = tonumber(x) end
  end
  local function find(cmd)
    for _, e in ipairs(log) do if e.command == cmd then return e end end
  end
  local e = find("speed=20")
  t.check(e and e.accepted and e.frame == 40, "speed=20 accepted at frame 40")
  e = find("1.1.1.y=0.003")
  t.check(e and e.accepted and e.frame == 60, "1.1.1.y=0.003 accepted at frame 60")
  e = find("1.1.1.dpsi=0.01")
  t.check(e and e.accepted and e.frame == 60, "1.1.1.dpsi=0.01 accepted at frame 60")
  e = find("bogus.y=1")
  t.check(e and not e.accepted and e.result:find("unknown channel", 1, true), "an unknown channel is rejected and logged")
  e = find("1.1.1.y=nan")
  t.check(e and not e.accepted and e.result:find("finite", 1, true), "a value that is not finite is rejected")
  e = find("1.1.1.L.Q=5")
  t.check(e and not e.accepted and e.result:find("cannot be set", 1, true), "an output channel cannot be set")
  e = find("1.1.1.torque=800")
  t.check(e and e.accepted and e.frame == 80, "a drive torque on an axle accepted at frame 80")
  e = find("flap")
  t.check(e and not e.accepted, "a line that is not a command is rejected")
  -- the same changes between unpaced runs: frame k is t = k / 100 s
  local sim, v = vehicle_sim()
  sim:set{ ["1.1.1.y"] = 0 }
  sim:run{ time = 0.4 }
  sim._h:set_speed(20)
  sim:run{ time = 0.2 }
  sim:set{ ["1.1.1.y"] = 0.003, ["1.1.1.dpsi"] = 0.01 }
  sim:run{ time = 0.2 }
  sim:set{ ["1.1.1.torque"] = 800 }
  sim:run{ time = 0.2 }
  local differ = 0
  for _, n in ipairs(all_channels(v)) do if state[n] ~= sim:get(n) then differ = differ + 1 end end
  t.equal(differ, 0, "the commanded paced run ends where the unpaced run with the same changes does, bit for bit")
end

function M.bad_paced_options(t)
  local sim = vehicle_sim()
  t.check_error(function() sim:run{ time = 0.1, realtime = 0 } end, "realtime")
  t.check_error(function() sim:run{ time = 0.1, realtime = 1, rate = -5 } end, "rate")
  t.check_error(function() sim:run{ time = 0.1, realtime = 1, stream = { channels = { "1.y" } } } end, "port")
  t.check_error(function() sim:run{ time = 0.1, realtime = 1, stream = { port = 9, host = "localhost" } } end, "numeric IPv4")
  t.check_error(function() sim:run{ time = 0.1, realtime = 1, commands = "tcp:5" } end, "udp:PORT")
  t.check_error(function() sim:run{ time = 0.1, rate = 100 } end, "need 'realtime'")
  t.check_error(function() sim:run{ time = 0.1, realtime = 1, stream = { port = 9, channels = { "nope" } } } end, "unknown channel")
end

return M
