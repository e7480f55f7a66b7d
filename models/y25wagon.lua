-- Four-axle freight wagon on two Y25 bogies (a Sgns-like container flat wagon), the VOCO paper's
-- case for regulated dry friction: a Lenoir friction damper on every axlebox, side bearers with
-- free play, centre bowl friction.
--
-- Sources and confidence. No single public table gives a whole Y25 wagon; the values below are
-- typical public-literature figures (UIC / EN 15827 catalogue data of the Y25 bogie family:
-- 1.80 m wheelbase, 920 mm wheels, 22.5 t axle load, bogie about 4.6 t; freight-dynamics
-- reviews such as Iwnicki, Stichel, Orlova & Hecht, "Dynamics of railway freight vehicles",
-- VSD 53(7), 2015, and studies of the Lenoir damper such as Bosso, Gugliotta & Somà, VSD
-- suppl. 37, 2002, which give friction coefficients of 0.3-0.4 and a friction force proportional
-- to the vertical spring force through the link). Values marked (~) are engineering estimates
-- consistent with those sources, not transcriptions: treat them as provisional.
--
-- Options: opts.laden (default true: 90 t gross; false: tare), opts.equilibrate (default true),
-- opts.contact: nil stands each wheel on a track spring (as manchester1.lua does); "multi-hertz"
-- or "cone" puts S1002 wheels (back-to-back 1360 mm) on 60E1 rails inclined 1:40, gauge 1435 mm,
-- and equilibrates the wagon on that contact (opts.creep, opts.mu as for ferro.simulation).
local function build(opts)
  opts = opts or {}
  local laden = opts.laden ~= false
  local v = ferro.vehicle { name = laden and "y25wagon-laden" or "y25wagon-tare" }
  -- carbody: tare 16 t (wagon 20.6 t minus two bogies) (~); laden to 90 t gross: 80.8 t (~).
  -- CoG 0.95 m (tare, flat deck at 1.155 m) or 1.8 m (containers) above rail (~).
  -- inertias of a 19.6 m x 2.9 m body of that mass (~)
  local car = laden
    and v:carbody { mass = 80.8e3, inertia = { 90e3, 2.6e6, 2.6e6 }, h = 1.8 }
    or v:carbody { mass = 16e3, inertia = { 13e3, 5.2e5, 5.2e5 }, h = 0.95 }
  -- Y25 bogie frame ~1.9 t (4.7 t bogie minus two wheelsets), inertias (~); centres at +-7.1 m
  -- (14.2 m pivot distance of an Sgns wagon)
  local bog = car:bogie { x = 7.1, mass = 1900, inertia = { 1000, 1100, 2000 }, h = 0.55 }
  -- wheelsets with axleboxes ~1.4 t (~), 920 mm wheels, semi-wheelbase 0.9 m
  local ws = {}
  for k, x in ipairs { 0.9, -0.9 } do
    ws[k] = bog:wheelset { x = x, mass = 1400, inertia = { 700, 90, 700 }, r0 = 0.46,
                           wheel = opts.contact and ferro.profile.s1002() or nil, flange_back = 1.360 }
  end
  -- primary suspension per axlebox, lateral semi-span 1.0 m (~): the Y25's two-stage nest
  -- (outer coils alone for the tare wagon, inner coils engaging after ~40 mm): 0.6 MN/m up to
  -- 40 mm, then 2.0 MN/m (~) - a tabulated spring carrying the static load (in equilibrium)
  local nest = ferro.table_spring { name = "nest", at = { 0, 1.0, 0 }, dir = { 0, 0, 1 }, symmetric = true,
    table = { { 0, 0 }, { 0.040, 24e3 }, { 0.120, 184e3 } } }
  -- shear of the coil nests, longitudinal and lateral (~)
  local shear = ferro.spring { name = "shear", at = { 0, 1.0, 0 }, k = { 1.2e6, 0.9e6, 0 } }
  -- axlebox guide clearances (~): +-6 mm longitudinal, +-12 mm lateral, then the pedestal, stiff
  local guide_x = ferro.bumpstop { name = "guide_x", at = { 0, 1.0, 0 }, dir = { 1, 0, 0 }, gap = 0.006, k = 20e6 }
  local guide_y = ferro.bumpstop { name = "guide_y", at = { 0, 1.0, 0 }, dir = { 0, 1, 0 }, gap = 0.012, k = 20e6 }
  for k = 1, 2 do
    local nl = v:connect(ws[k], bog, nest, { mirror = "y" })
    v:connect(ws[k], bog, shear, { mirror = "y" })
    v:connect(ws[k], bog, guide_x, { mirror = "y" })
    v:connect(ws[k], bog, guide_y, { mirror = "y" })
    -- Lenoir damper: the inclined link presses the friction shoe on the axlebox's vertical face
    -- (normal x) with N = tan(alpha) x the load of its nest; tan(alpha) ~0.25 (~), mu = 0.35
    -- (0.3-0.4 in the literature): friction force ~9 % of the spring load in the vertical and
    -- lateral directions (one circular limit). Serial stiffness 5e7 N/m: the shoe, link and
    -- axlebox structure (~). The mirrored side loads from the mirrored nest.
    v:connect(ws[k], bog, ferro.friction_plane { name = "lenoir", at = { 0, 1.0, 0 }, normal = { 1, 0, 0 },
      ks = 5e7, mu = 0.35, load_from = nl, load = "Fz", gain = 0.25 }, { mirror = "y" })
  end
  -- centre bowl at 0.75 m above rail (~): stiff point support carrying the carbody (vertical
  -- 2e8 N/m, horizontal 5e7 N/m through the pivot pin, rocking 3e6 N m/rad in roll and pitch,
  -- all ~), and its yaw friction torque mu N r with mu = 0.2 (~, dry steel plate 0.1-0.3),
  -- effective radius 0.11 m (2/3 of a 0.165 m bowl radius, ~), ks 5e6 N m/rad (~). The bowl's
  -- force on its body b (the bogie) points down, hence gain = -1 on its Fz.
  local zbowl = 0.75 - (laden and 1.8 or 0.95)
  local bowl = v:connect(car, bog, ferro.spring { name = "bowl", at = { 7.1, 0, zbowl },
    k = { 5e7, 5e7, 2e8 }, kr = { 3e6, 3e6, 0 } })
  v:connect(car, bog, ferro.friction_rotational { name = "bowl_friction", at = { 7.1, 0, zbowl },
    axis = { 0, 0, 1 }, ks = 5e6, mu = 0.2, radius = 0.11, load_from = bowl, load = "Fz", gain = -1 })
  -- side bearers at +-0.85 m (~): vertical clearance 10 mm (~), then an elastic pad 5e6 N/m (~)
  -- pushing only (compression: carbody down on bogie); the longitudinal friction of the pad,
  -- loaded by that contact force (mu 0.3 ~, gain -1: the pad pushes the bogie down) with 1 mm
  -- free play in series (VOCO paper, figure 2)
  local bearer = v:connect(car, bog, ferro.bumpstop { name = "side_bearer", at = { 7.1, 0.85, zbowl },
    dir = { 0, 0, 1 }, gap = 0.010, k = 5e6, sides = "negative" }, { mirror = "y" })
  v:connect(car, bog, ferro.friction { name = "side_bearer_friction", at = { 7.1, 0.85, zbowl }, dir = { 1, 0, 0 },
    ks = 2e7, mu = 0.3, gap = 0.001, load_from = bearer, load = "Fz", gain = -1 }, { mirror = "y" })
  -- without a wheel-rail contact the wheels stand on track springs (as manchester1.lua)
  if not opts.contact then
    local wheel = ferro.spring { name = "wheel", at = { 0, 0.75, 0 },
      k = { 10e6, 2.0e6, 1.2e9 }, c = { 0.5e6, 0.5e6, 1e4 } }
    for k = 1, 2 do v:connect(v.track, ws[k], wheel, { mirror = "y" }) end
  end
  bog:duplicate { x = -7.1 }
  if opts.equilibrate ~= false then
    v:equilibrate { contact = opts.contact, creep = opts.contact and opts.creep, mu = opts.contact and opts.mu,
                    track = opts.contact and ferro.track { gauge = 1.435, rail = ferro.profile.uic60 { incline = 1 / 40 } } }
  end
  return v
end

return build, {
  laden = "false: the tare wagon (default true: 90 t gross)",
  contact = "nil (wheels on track springs), \"multi-hertz\" or \"cone\": S1002 wheels on 60E1 rails at 1:40",
  creep = "the creep law with a contact (as ferro.simulation's 'creep')",
  mu = "the friction coefficient with a contact",
  equilibrate = "false: the model is returned before its static equilibrium (default true)",
}
