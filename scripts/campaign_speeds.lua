-- A campaign: Manchester vehicle 1 on its cone contact over 8 speeds x 3 equivalent conicities x 2
-- friction levels (48 cases), each a 5 s run from a 3 mm lateral offset of the leading wheelset; the
-- model is built and equilibrated once and saved, each case loads it. Run it with
--   ferro campaign scripts/campaign_speeds.lua [--on local|slurm|parallel] [--jobs N]
-- or as a plain script (ferro scripts/campaign_speeds.lua: the local pool on every core).
-- The table: campaign-speeds/speeds.csv (doc/campaigns.md).
local TIME, Y0, RATE = 5, 0.003, 200

-- the leading wheelset's lateral displacement [m] recorded at RATE Hz: its largest magnitude over
-- the last second, relative to the start (above 1: it grows, hunting; well below 1: it decays)
local function last_second_peak(file)
  local peak, n = 0, 0
  for line in io.lines(file) do
    n = n + 1
    local t, _, y = line:match("^([^,]+),([^,]+),([^,]+)")
    t, y = tonumber(t), tonumber(y)
    if t and y and t >= TIME - 1 then peak = math.max(peak, math.abs(y)) end
  end
  return peak, n - 1
end

local c = ferro.campaign {
  name = "speeds",
  vary = { speed = { 20, 30, 40, 50, 60, 70, 80, 90 }, conicity = { 0.05, 0.2, 0.4 }, mu = { 0.2, 0.4 } },
  order = { "speed", "conicity", "mu" },
  model = function() return ferro.model("manchester1", { contact = "cone" }) end,
  run = function(case, info)
    local sim = ferro.simulation { vehicle = info.vehicle(), speed = case.speed, contact = "cone", creep = "she",
                                   mu = case.mu, contact_options = { conicity = case.conicity } }
    sim:set { ["1.1.1.y"] = Y0 }
    local file = string.format("%s/logs/%05d.csv", info.dir, info.index)
    sim:record { file = file, rate = RATE, channels = { "1.1.1.y" } }
    local st = sim:run { time = TIME, progress = false }
    sim:close()
    local peak, rows = last_second_peak(file)
    return { y_peak_last_s = peak, growth = peak / Y0, hunting = peak > Y0, rows = rows, steps = st.steps }
  end,
}

-- run as a plain script: the local pool, then the table printed
local summary = c:run { on = "local" }
for line in io.lines(summary.file) do print(line) end
return c
