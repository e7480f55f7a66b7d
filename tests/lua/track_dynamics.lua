-- Shared by the track dynamics test files (read with dofile; not a test file itself): the rail, the
-- Manchester vehicle 1 (built once per file) and a curve entered through a transition.
local H = {}

H.G = 9.81
function H.rail() return ferro.profile.uic60 { incline = 1 / 40 } end

local manchester
function H.vehicle()
  manchester = manchester or ferro.model("manchester1", { contact = "multi-hertz" })
  return manchester
end

function H.curve_track(R, h, shape, length)
  return ferro.track { gauge = 1.435, rail = H.rail(), ferro.straight { length = 30 },
    ferro.transition { length = 100, radius = R, cant = h, shape = shape or "bloss" },
    ferro.curve { length = length or 2000, radius = R, cant = h } }
end

return H
