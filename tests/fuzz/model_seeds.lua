-- Writes the seed corpus of the model-file fuzz harness (tests/fuzz/corpus/model): the shipped
-- models built and saved with v:save, and one small vehicle using every connection type.
-- Run from the checkout's root: ./ferro tests/fuzz/model_seeds.lua
local out = arg and arg[1] or "tests/fuzz/corpus/model"

local function save(v, name) v:save(out .. "/" .. name) end

save(ferro.model("manchester1"), "manchester1")
save(ferro.model("manchester1", { equilibrate = false }), "manchester1_raw")
save(ferro.model("manchester1", { contact = true, equilibrate = false }), "manchester1_s1002")
save(ferro.model("y25wagon"), "y25wagon_laden")
save(ferro.model("y25wagon", { laden = false, equilibrate = false }), "y25wagon_tare")

-- every connection type once, wheelsets with the built-in profiles
local v = ferro.vehicle { name = "all_types" }
local car = v:carbody { mass = 30000, inertia = { 5e4, 1e6, 1e6 }, h = 1.8 }
local bog = car:bogie { x = 9, mass = 2600, inertia = { 1700, 1500, 3000 }, h = 0.6 }
local ws = bog:wheelset { x = 1.2, mass = 1800, inertia = { 1100, 100, 1100 }, r0 = 0.46,
                          wheel = ferro.profile.cone { conicity = 0.05, r0 = 0.46 } }
bog:wheelset { x = -1.2, mass = 1800, inertia = { 1100, 100, 1100 }, r0 = 0.46, wheel = ferro.profile.s1002() }
v:connect(bog, ws, ferro.spring { at = { 0, 1, 0 }, k = { 1e6, 1e6, 1e6 }, c = { 1e3, 1e3, 1e3 } }, { mirror = "y" })
local s = v:connect(car, bog, ferro.table_spring { dir = { 0, 0, 1 }, table = { { 0, 0 }, { 0.05, 4e4 }, { 0.1, 1e5 } } })
v:connect(car, bog, ferro.friction { dir = { 1, 0, 0 }, ks = 1e6, mu = 0.3, load_from = s, at = { 0, 1, 0 } })
v:connect(car, bog, ferro.friction_rotational { ks = 1e7, mu = 0.1, radius = 0.3, F0 = 1e5 })
v:connect(car, bog, ferro.friction_plane { normal = { 0, 0, 1 }, ks = 1e7, mu = 0.2, F0 = 5e4 })
v:connect(car, bog, ferro.bumpstop { dir = { 0, 1, 0 }, gap = 0.01, k = 1e6 })
v:connect(car, bog, ferro.rotational_spring { kr = { 0, 0, 1e5 } })
v:connect(car, bog, ferro.table_damper { dir = { 0, 0, 1 }, symmetric = true, table = { { 0, 0 }, { 0.04, 40e3 }, { 0.06, 1e5 } } })
v:connect(car, bog, ferro.damper { dir = { 0, 1, 0 }, c = 3e4, blowoff = 5e3, c2 = 1e4, at = { 0, 1.2, 0.2 } })
v:connect(car, bog, ferro.rod { k = 1e7, at = { 1, 1, 0 }, to = { 1.5, 1, 0 } })
v:connect(car, bog, ferro.antiroll { torsion = 1e6, arm = 0.3, span = 1.1 })
v:connect(car, bog, ferro.airspring { k1 = 3e5, k2 = 6e5, c = 2e4, at = { 0, 1, 0 } }, { mirror = "y" })
v:connect(v.track, ws, ferro.spring { at = { 0, 0.75, 0 }, k = { 1e7, 1e7, 1e7 } }, { mirror = "y" })
save(v, "all_types")

-- a two-car train: duplicated carbody, coupler between the cars
local t2 = ferro.model("manchester1", { equilibrate = false })
local c1 = t2:body("1")
local c2 = c1:duplicate { x = -24 }
t2:connect(c1, c2, ferro.coupler { dir = { 1, 0, 0 }, k_draw = 1e6, k_buffer = 2e6, buffer_gap = 0.01, at = { -12, 0, 0 } })
save(t2, "train2")
print("seeds written to " .. out)
