-- Two-axle freight wagon (a covered wagon of the UIC standard kind, Gbs / Hbbins-like): wheelsets
-- 1.0.1 and 1.0.2 directly under the carbody, on UIC double-link (leaf spring and link) suspension,
-- S1002 wheels on 60E1 rails inclined 1:40 (as manchester1.lua).
--
-- Sources and confidence. Values marked (p) are public figures: 920 mm wheels, 22.5 t axle load
-- class, wheelbase and length of UIC two-axle covered wagons (UIC 571-2 standard wagon family; the
-- freight-dynamics review of Iwnicki, Stichel, Orlova & Hecht, "Dynamics of railway freight
-- vehicles", VSD 53(7), 2015, which also describes the double-link suspension: its lateral and
-- longitudinal stiffnesses come from the links swinging as pendulums under the axle load, W / l).
-- Values marked (~) are engineering estimates consistent with those sources, not transcriptions:
-- treat them as provisional. The leaf springs' dry friction is represented by equivalent viscous
-- damping (~): the linear analysis needs a linear element, and the friction's small-amplitude
-- behaviour is a stiff stick, not a damper, so the stability figures are indicative only.
--
-- Options: opts.laden (default true: 40 t gross; false: tare 13.5 t), opts.contact ("multi-hertz",
-- default, or "cone"), opts.creep, opts.mu, opts.equilibrate (default true).
return function(opts)
  opts = opts or {}
  local laden = opts.laden ~= false
  local contact = opts.contact or "multi-hertz"
  local v = ferro.vehicle { name = laden and "twoaxle_wagon-laden" or "twoaxle_wagon-tare" }
  -- carbody: gross 40 t (p: two axles of the 20 t class, below the 22.5 t limit) minus two wheelsets
  -- with axleboxes and springs, 37.2 t laden; tare 13.5 t (p, the usual tare of such wagons) minus the
  -- same, 10.7 t. CoG 1.5 m laden (load on a 1.2 m floor), 1.2 m tare (~). Inertias of a 14 m x
  -- 2.9 m x 2.5 m box of that mass (~)
  local mass = laden and 37.2e3 or 10.7e3
  local car = v:carbody { mass = mass, inertia = { mass * (2.9 ^ 2 + 2.5 ^ 2) / 12, mass * (14 ^ 2 + 2.5 ^ 2) / 12,
                                                    mass * (14 ^ 2 + 2.9 ^ 2) / 12 }, h = laden and 1.5 or 1.2 }
  -- wheelsets: 920 mm wheels (p), 1.4 t with axleboxes (~), inertias (~); wheelbase 9 m (p, within the
  -- 8-10 m of the standard two-axle wagons)
  local ws = {}
  for k, x in ipairs { 4.5, -4.5 } do
    ws[k] = car:wheelset { x = x, mass = 1400, inertia = { 700, 90, 700 }, r0 = 0.46,
                           wheel = ferro.profile.s1002(), flange_back = 1.360 }
  end
  -- suspension per axlebox, lateral semi-span 1.0 m (~): leaf spring vertical stiffness 1.2 MN/m laden,
  -- 0.8 MN/m tare (~; the leaf spring is progressive); the double links' pendulum stiffness W / l with
  -- the box load W (~95 kN laden, ~33 kN tare) and an effective length ~0.2 m lateral, ~0.15 m
  -- longitudinal (~); the leaf friction as viscous damping (~)
  local W, h = (mass * 9.81) / 4, laden and 1.5 or 1.2
  for k, x in ipairs { 4.5, -4.5 } do
    v:connect(car, ws[k], ferro.spring { name = "suspension" .. k, at = { x, 1.0, 0.46 - h },
      k = { W / 0.15, W / 0.2, laden and 1.2e6 or 0.8e6 }, c = { 15e3, 10e3, 20e3 } }, { mirror = "y" })
  end
  if opts.equilibrate ~= false then
    v:equilibrate { contact = contact, creep = opts.creep, mu = opts.mu,
                    track = ferro.track { gauge = 1.435, rail = ferro.profile.uic60 { incline = 1 / 40 } } }
  end
  return v
end
