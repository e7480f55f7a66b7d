-- Like-for-like contact inputs: creep coefficient factors on Kalker's f11, f22, f23, the shear modulus
-- of the creep stiffness apart from E, the spin creep moment on or off (against Kalker's linear theory
-- on the contact's own ellipse).
local T = {}

local R0, NU = 0.46, 0.28

local function cone_wheelset()
  local v = ferro.vehicle { name = "ws" }
  local ws = v:wheelset { mass = 1500, inertia = { 800, 100, 800 }, r0 = R0 }
  v:connect(v.track, ws, ferro.spring { at = { 0, 0, R0 }, k = { 1e5, 0, 0 } })
  v:equilibrate { contact = "cone", contact_options = { conicity = 0.1 } }
  return v
end

-- Kalker's linear theory: Fx = -G c2 C11 xi, Fy = -G c2 C22 eta - G c3 C23 phi, Mz = G c3 C23 eta - G c4 C33 phi
-- (c2 = a b), on the left wheel of a yawed, spinning-up wheelset, with the factors and modulus given
function T.creep_factors_shear_modulus_and_spin_moment(t)
  local v = cone_wheelset()
  local G0 = 2.1e11 / (2 * (1 + NU))
  for _, o in ipairs { {}, { f22 = 0.5 }, { f11 = 0.5, f23 = 0.25 }, { G = 4e10 }, { spin_moment = false },
                       { f11 = 0.8, f22 = 0.7, f23 = 0.6, G = 7e10, spin_moment = false } } do
    local opts = { conicity = 0.1 }
    for k, val in pairs(o) do opts[k] = val end
    local sim = ferro.simulation { vehicle = v, speed = 20, contact = "cone", creep = "linear", contact_options = opts }
    sim:set { ["0.0.1.psi"] = 0.001, ["0.0.1.dchi"] = 0.01 }
    local function get(q) return sim:get("0.0.1.L." .. q) end
    local a, b, xi, eta, phi = get("a"), get("b"), get("xi"), get("eta"), get("spin")
    local C11, C22, C23, C33 = ferro.core.kalker(a / b, NU)
    local G, c2 = o.G or G0, a * b
    local f11, f22 = G * c2 * C11 * (o.f11 or 1), G * c2 * C22 * (o.f22 or 1)
    local f23, f33 = G * c2 ^ 1.5 * C23 * (o.f23 or 1), G * c2 ^ 2 * C33
    local what = string.format("f11 %s f22 %s f23 %s G %s spin %s", tostring(o.f11 or 1), tostring(o.f22 or 1),
                                                 tostring(o.f23 or 1), tostring(o.G or "from E"), tostring(o.spin_moment ~= false))
    t.near_rel(get("Fx"), -f11 * xi, 1e-9, what .. ": Fx")
    t.near_rel(get("Fy"), -f22 * eta - f23 * phi, 1e-9, what .. ": Fy")
    if o.spin_moment == false then t.equal(get("Mz"), 0, what .. ": no spin moment")
    else t.near_rel(get("Mz"), f23 * eta - f33 * phi, 1e-9, what .. ": Mz") end
  end
  t.check_error(function() ferro.simulation { vehicle = v, speed = 20, contact = "cone", contact_options = { conicity = 0.1, f22 = -1 } } end,
                "'f22' must be a finite factor > 0", "a negative factor refused")
end

return T
