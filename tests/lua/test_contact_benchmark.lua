-- Manchester contact benchmark A-2.2 against CONTACT's exact solution (left wheel): contact
-- position on the rail within 0.5 mm, contact angle within 0.005 rad, and where the contact is
-- Hertzian (y >= 2 mm) area and peak pressure within 5 %, creep forces FX, FS within 10 %.
local T = {}

function T.a22_left_wheel(t)
  local a22 = dofile("scripts/validate_a22.lua")
  a22.reference = t.data(a22.file)   -- skips when the reference data are absent
  local rows = a22.rows()
  t.equal(#rows, 21, "21 positions y = 0 .. 10 mm")
  for _, r in ipairs(rows) do
    local f, tag = r.ref, string.format("y = %.1f mm: ", r.y)
    if r.y > 0 then   -- y = 0 is conformal (no single point; checked in test_contact_geometry)
      t.near(r.ycp_r, f.ycp_r, 0.5, tag .. "contact position on the rail")
    end
    t.near(r.delta, f.delta, 0.005, tag .. "contact angle")
    if r.y >= 2 then
      t.near_rel(r.area, f.area, 0.05, tag .. "area")
      t.near_rel(r.pmax, f.pmax, 0.05, tag .. "peak pressure")
      t.near_rel(r.FX, f.FX, 0.10, tag .. "FX")
      t.near_rel(r.FS, f.FS, 0.10, tag .. "FS")
      t.near_rel(r.FN, f.FN, 0.01, tag .. "normal force")
    end
  end
end

return T
