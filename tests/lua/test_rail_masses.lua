-- Co-running rail masses under each wheel on spring-damper supports: the static deflection, stable
-- running at speed and at 0.044 m/s, and stiff supports that give back the rigid rails.
local H = dofile("tests/lua/track_dynamics.lua")
local rail, vehicle = H.rail, H.vehicle

local T = {}

-- co-running rail masses under each wheel on spring-damper supports ("rail roll"): static deflection
-- Q / k_z, stable running, and stiff supports give back the rigid rails
function T.rail_masses_on_supports(t)
  local function make(support)
    local track = ferro.track { gauge = 1.435, rail = rail(), ferro.straight { length = 2000 }, rail_support = support }
    local v = ferro.model("manchester1", { contact = "multi-hertz", equilibrate = false })
    v:equilibrate { contact = "multi-hertz", track = track }
    return v, track
  end
  local v, track = make { k = { 50e6, 100e6, 5e6 } }
  local sim = ferro.simulation { vehicle = v, track = track, speed = 30, contact = "multi-hertz" }
  local Q = sim:get("1.1.1.L.Q")
  t.near_rel(sim:get("1.1.1.L.rail_z"), -Q / 100e6, 0.01, "rail head sinks by Q / k_z at equilibrium")
  sim:set { ["1.1.1.y"] = 0.003 }
  sim:run { time = 4, progress = false }
  t.check(math.abs(sim:get("1.1.1.y")) < 1e-4, "the kick dies out on flexible rails: y = " .. sim:get("1.1.1.y"))
  local slow = ferro.simulation { vehicle = v, track = track, speed = 0.044, dt = 1.5e-3, contact = "multi-hertz" }
  slow:run { time = 5, progress = false }
  t.near_rel(slow:get("1.1.1.L.rail_z"), -Q / 100e6, 0.01, "and at 0.044 m/s with dt = 1.5 ms (implicit, 12 DOF)")
  -- supports 1000 times stiffer: the wheelset moves as on rigid rails
  local vs, ts = make { k = { 50e9, 100e9, 5e9 }, c = { 80e3, 150e3, 5e3 }, mass = { 120, 150, 8 } }
  local stiff = ferro.simulation { vehicle = vs, track = ts, speed = 30, dt = 1e-4, contact = "multi-hertz" }
  local rigid = ferro.simulation { vehicle = vehicle(), track = ferro.track { gauge = 1.435, rail = rail(), ferro.straight { length = 2000 } },
                                   speed = 30, dt = 1e-4, contact = "multi-hertz" }
  for _, sm in ipairs { stiff, rigid } do sm:set { ["1.1.1.y"] = 0.003 }; sm:run { time = 0.5, progress = false } end
  t.near(stiff:get("1.1.1.y"), rigid:get("1.1.1.y"), 2e-5, string.format("stiff supports = rigid rails: y %.6f / %.6f m", stiff:get("1.1.1.y"), rigid:get("1.1.1.y")))
end

return T
