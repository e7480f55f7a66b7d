-- Worked example of the linear stability analysis (doc/stability.md): the root locus of the
-- Manchester benchmark vehicle 1 on S1002 / 60E1 1:40 on straight track, its linear critical speed
-- and the modes there, then the same vehicle linearised in steady curving (R = 2000 m, 100 mm cant).
-- Run: ./ferro scripts/critical_speed.lua
local v = ferro.model("manchester1", { contact = "multi-hertz" })
local straight = ferro.track { gauge = 1.435, rail = ferro.profile.uic60 { incline = 1 / 40 } }

local speeds = {}
for i = 1, 40 do speeds[i] = 2.5 * i end            -- 2.5 to 100 m/s
local t0 = ferro.core.clock()
local locus = ferro.root_locus { vehicle = v, track = straight, contact = "multi-hertz", speeds = speeds }
local t_locus = ferro.core.clock() - t0
print(locus)
print(string.format("(%d speeds in %.2f s)\n", #speeds, t_locus))

local crit = ferro.critical_speed { vehicle = v, track = straight, contact = "multi-hertz", range = { 5, 100 } }
print(crit)

-- the modes at the critical speed, oscillatory ones only
local sim = ferro.simulation { vehicle = v, track = straight, speed = crit.speed or 50, contact = "multi-hertz" }
sim:settle()
local md = sim:modes()
print(string.format("\nmodes at %.4g m/s (oscillatory, above %.2g Hz):", md.speed, md.fmin))
for i, m in ipairs(md) do
  if m.freq >= md.fmin then
    local dofs = {}
    for k = 1, math.min(3, #m.dofs) do dofs[k] = string.format("%s %.0f%%", m.dofs[k].dof, 100 * m.dofs[k].share) end
    print(string.format("  %3d  %8.4f Hz  damping %7.4f  %s", i, m.freq, m.damping, table.concat(dofs, ", ")))
  end
end
sim:close()

-- steady curving: the vehicle settled 400 m into a 2000 m curve with 100 mm cant, then linearised
local curve = ferro.track { gauge = 1.435, rail = ferro.profile.uic60 { incline = 1 / 40 },
  ferro.straight { length = 100 }, ferro.transition { length = 100, radius = 2000, cant = 0.1 },
  ferro.curve { length = 2000, radius = 2000, cant = 0.1 } }
local curving = ferro.root_locus { vehicle = v, track = curve, contact = "multi-hertz", at = 600,
                                   speeds = { 20, 30, 40, 50, 60 } }
print("\nin the curve (R = 2000 m, cant 100 mm), at s = 600 m:")
print(curving)
