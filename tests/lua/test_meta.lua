-- What made a recording: the <file>.meta.json sidecar written by sim:record names the model and
-- its options, the track and the seed of its irregularities, speed, dt, contact model, sampling,
-- channels with units and the ferro version; the CSV itself is unchanged (its first line is the
-- header of channel names), so every CSV reader keeps working. The JSON reader round-trips.
local T = {}

local function first_line(path)
  local f = assert(io.open(path))
  local l = f:read("l")
  f:close()
  return l
end

function T.sidecar_of_a_model_run(t)
  local v = ferro.model("manchester1", { contact = "multi-hertz", mu = 0.3 })
  local track = ferro.track { ferro.straight { length = 100 }, ferro.curve { length = 200, radius = 900, cant = 0.06 },
    irregularities = ferro.irregularities.psd { spectrum = "ERRI-B176-low", seed = 17, band = { 3, 120 } } }
  local sim = ferro.simulation { vehicle = v, track = track, speed = 27.5, dt = 2e-4, contact = "multi-hertz", mu = 0.3 }
  local file = t.tmpdir .. "/meta_run.csv"
  os.remove(file .. ".meta.json")
  sim:record { file = file, rate = 50, channels = { "1.1.1.y", "1.1.1.R.YQ", "1.ay" } }
  t.equal(sim.recording.meta_file, file .. ".meta.json", "the sidecar's name is in sim.recording")
  sim:run { distance = 5 }
  sim:close()
  t.equal(first_line(file), "time [s],s [m],1.1.1.y [m],1.1.1.R.YQ [-],1.ay [m/s2]", "the CSV starts with its header as before")
  local m = ferro.metadata(file)
  t.equal(m.ferro_version, ferro.version, "ferro's version")
  t.equal(m.model.name, "manchester1", "the model")
  t.equal(m.model.options.contact, "multi-hertz", "and its options")
  t.equal(m.model.options.mu, 0.3, "every one of them")
  t.check(m.model.file:find("models/manchester1.lua", 1, true), "and the model file")
  t.equal(m.vehicle, "manchester1", "the vehicle's name")
  t.equal(m.speed, 27.5, "the speed")
  t.equal(m.dt, 2e-4, "the time step, exactly")
  t.equal(m.contact.model, "multi-hertz", "the contact model")
  t.equal(m.contact.mu, 0.3, "its friction")
  t.equal(m.irregularities.seed, 17, "the seed of the irregularities")
  t.equal(m.irregularities.spectrum, "ERRI-B176-low", "their spectrum")
  t.equal(m.track.length, 300, "the track's length")
  t.check(m.track.description[3]:find("R = 900 m", 1, true), "and its description")
  t.equal(m.sampling.rate, 50, "the sampling")
  t.equal(#m.channels, 5, "every column")
  t.equal(m.channels[4].name .. " " .. m.channels[4].unit, "1.1.1.R.YQ -", "with its unit")
  t.equal(m.channels[5].unit, "m/s2", "an acceleration's unit")
  t.check(m.created:match("^%d%d%d%d%-%d%d%-%d%dT%d%d:%d%d:%d%dZ$"), "the date in ISO 8601, UTC")
end

function T.sidecar_without_model_or_track(t)
  local v = ferro.vehicle { name = "osc", gravity = 0 }
  local body = v:carbody { mass = 1000, inertia = { 1, 1, 1 }, h = 1 }
  v:connect(v.track, body, ferro.spring { k = { 0, 0, 1e6 } })
  local sim = ferro.simulation { vehicle = v, speed = 10 }
  local file = t.tmpdir .. "/meta_osc.csv"
  sim:record { file = file, every = 0.5, channels = { "1.z" } }
  sim:close()
  local m = ferro.metadata(file .. ".meta.json")
  t.equal(m.vehicle, "osc", "a vehicle built inline is named")
  t.check(m.model == nil, "without a model entry")
  t.equal(m.irregularities, "none", "no irregularities")
  t.check(m.contact:find("^none"), "no contact")
  t.equal(m.sampling.every, 0.5, "sampling along the track")
  t.equal(m.sampling.unit, "m", "in metres")
end

function T.json_round_trip(t)
  local meta = require "ferro.meta"
  local v = { a = 1, b = { 1.5, -2e-300, 3 }, c = "quote \" and \\ and \n", d = true, e = { x = { y = "z" } }, f = 0.1 }
  local back = meta.decode(meta.json(v))
  t.equal(back.a, 1, "integers")
  t.equal(back.b[2], -2e-300, "doubles exactly")
  t.equal(back.f, 0.1, "0.1 exactly")
  t.equal(back.c, v.c, "escaped strings")
  t.equal(back.d, true, "booleans")
  t.equal(back.e.x.y, "z", "nested objects")
  t.check_error(function() meta.decode("{\"a\": }") end, "JSON: unexpected text")
  t.check_error(function() ferro.metadata(t.tmpdir .. "/no_such.csv") end, "ferro.metadata: cannot read")
end

return T
