-- The semi-Hertzian contact (contact = "semi-hertz") on the Manchester contact benchmark A-2.2 against
-- CONTACT's exact solution (left wheel, every lateral position including the conformal y = 0):
-- contact position on the rail within 0.5 mm, contact angle within 0.005 rad, area and peak
-- pressure within 10 %, FX and FS within 5 %, normal force within 1 %, and as many patches as CONTACT;
-- with FASTSIM on the strips and with the fast variant (one saturation per strip, creep "she").
-- Where CONTACT's FX is below 5 % of mu N (y = 0: 0.28 N of 3 kN) it is the cancellation of the
-- spin's longitudinal slip across a 16 mm wide patch, and 5 % of it is no measure: a shift of the
-- patch by d changes FX by f11 phi d = 341 N/mm in Kalker's linear theory (f11 = G a b C11 =
-- 5.26 MN, phi = 0.065 1/m), so the 0.5 mm allowed on the position alone allows 170 N. There FX is
-- held within 5 % of mu N (150 N; before the planar rigid slip and the equivalent ellipse of the
-- load's moments on the strips: 206 N; see doc/validation.md).
local T = {}

local function patches_of_contact(ref_file)
  local n = {}
  for line in io.lines(ref_file) do
    local y = line:match("^left%s+%d+%s+(%S+)")
    if y then n[tonumber(y)] = (n[tonumber(y)] or 0) + 1 end
  end
  return n
end

local function check_a22(t, creep)
  local a22 = dofile("scripts/validate_a22.lua")
  a22.reference = t.data(a22.file)
  local rows = a22.rows("semi-hertz", creep)
  local count = patches_of_contact(a22.reference)
  t.equal(#rows, 21, "21 positions y = 0 .. 10 mm")
  for _, r in ipairs(rows) do
    local f, tag = r.ref, string.format("%s, y = %.1f mm: ", creep, r.y)
    t.equal(r.patches, count[r.y], tag .. "patches as CONTACT")
    t.near(r.ycp_r, f.ycp_r, 0.5, tag .. "contact position on the rail")
    t.near(r.delta, f.delta, 0.005, tag .. "contact angle")
    t.near_rel(r.area, f.area, 0.10, tag .. "area")
    t.near_rel(r.pmax, f.pmax, 0.10, tag .. "peak pressure")
    t.near_rel(r.FN, f.FN, 0.01, tag .. "normal force")
    if math.abs(f.FX) > 0.05 * 0.3 * f.FN then t.near_rel(r.FX, f.FX, 0.05, tag .. "FX")
    else t.near(r.FX, f.FX, 0.05 * 0.3 * f.FN, tag .. "FX (CONTACT's near zero)") end
    t.near_rel(r.FS, f.FS, 0.05, tag .. "FS")
  end
end

function T.a22_semi_hertz_left_wheel(t) check_a22(t, "fastsim") end

-- the fast variant: before the strips were saturated by FASTSIM's own strip law (the ellipse's
-- cubic before), FS at y = 0 was 11 % low
function T.a22_semi_hertz_fast_variant(t) check_a22(t, "she") end

return T
