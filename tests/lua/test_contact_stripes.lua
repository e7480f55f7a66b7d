-- The semi-Hertzian contact (contact = "semi-hertz") on the Manchester contact benchmark A-2.2 against
-- CONTACT's exact solution (left wheel, every lateral position including the conformal y = 0):
-- contact position on the rail within 0.5 mm, contact angle within 0.005 rad, area and peak
-- pressure within 10 %, FX and FS within 5 %, normal force within 1 %, and as many patches as CONTACT.
-- Where CONTACT's FX is below 5 % of mu N (y = 0: 0.28 N) 5 % of it is no measure: there FX is held
-- within 7 % of mu N, what the strips give (6.4 %, see doc/validation.md).
local T = {}

local function patches_of_contact(ref_file)
  local n = {}
  for line in io.lines(ref_file) do
    local y = line:match("^left%s+%d+%s+(%S+)")
    if y then n[tonumber(y)] = (n[tonumber(y)] or 0) + 1 end
  end
  return n
end

function T.a22_semi_hertz_left_wheel(t)
  local a22 = dofile("scripts/validate_a22.lua")
  a22.reference = t.data(a22.file)
  local rows = a22.rows("semi-hertz")
  local count = patches_of_contact(a22.reference)
  t.equal(#rows, 21, "21 positions y = 0 .. 10 mm")
  for _, r in ipairs(rows) do
    local f, tag = r.ref, string.format("y = %.1f mm: ", r.y)
    t.equal(r.patches, count[r.y], tag .. "patches as CONTACT")
    t.near(r.ycp_r, f.ycp_r, 0.5, tag .. "contact position on the rail")
    t.near(r.delta, f.delta, 0.005, tag .. "contact angle")
    t.near_rel(r.area, f.area, 0.10, tag .. "area")
    t.near_rel(r.pmax, f.pmax, 0.10, tag .. "peak pressure")
    t.near_rel(r.FN, f.FN, 0.01, tag .. "normal force")
    if math.abs(f.FX) > 0.05 * 0.3 * f.FN then t.near_rel(r.FX, f.FX, 0.05, tag .. "FX")
    else t.near(r.FX, f.FX, 0.07 * 0.3 * f.FN, tag .. "FX (CONTACT's near zero)") end
    t.near_rel(r.FS, f.FS, 0.05, tag .. "FS")
  end
end

return T
