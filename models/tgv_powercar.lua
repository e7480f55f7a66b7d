-- TGV Duplex power car (Bo'Bo', body-mounted traction motors) on two motor bogies, alone or added
-- to a train (opts.into, opts.x: models/tgv_duplex.lua builds the whole train with it).
--
-- Sources. Public: the formation 2 power cars + 8 trailers, UIC Bo'Bo'+2'2'2'2'2'2'2'2'2'+Bo'Bo',
-- 200 m, 380 t, width 2.896 m (Alstom / SNCF fleet data as given in the Wikipedia article "TGV
-- Duplex"); wheelset loads limited to 17 t (about 17.5 t quoted in the maker's material); 920 mm
-- wheels of the TGV family. Everything else is an engineering estimate (marked ~), consistent with
-- those figures and with published high-speed bogie data of the same class (Iwnicki (ed.),
-- "Handbook of Railway Vehicle Dynamics", 2006, chapter 3): no public table gives the suspension
-- of this power car; treat the values as provisional.
--
-- Options: opts.contact (nil: wheels on track springs; "multi-hertz", "cone" or any registered
-- contact model: S1002 wheels on 60E1 rails at 1:40), opts.creep, opts.mu, opts.equilibrate (default
-- true, alone only), opts.into (a vehicle to add the power car to) and opts.x (its carbody's x, m).
local M = {
  car = 68000,            -- power car in service [kg]: 4 x 17 t wheelset loads (public)
  ws = 2000,              -- wheelset with axleboxes, brake discs (~) [kg]
  frame = 3400,           -- motor bogie frame (motors on the carbody) (~) [kg]
  half_base = 1.5,        -- bogie semi-wheelbase: 3.0 m wheelbase (~) [m]
  half_pivot = 7.0,       -- semi-distance of the bogie centres: 14 m (~) [m]
  length = 22.15,         -- over couplers (~) [m]
}
M.body = M.car - 2 * (M.frame + 2 * M.ws)   -- carbody [kg]: 53 t

return function(opts)
  opts = opts or {}
  local alone = opts.into == nil
  local v = opts.into or ferro.vehicle { name = "tgv_powercar" }
  local x0 = opts.x or 0
  local wheel = opts.contact and ferro.profile.s1002() or nil
  -- carbody: CoG 1.45 m above rail (~); inertias of a 53 t, 22 m x 2.9 m x 3.5 m box (~)
  local car = v:carbody { mass = M.body, inertia = { 95e3, 2.2e6, 2.2e6 }, h = 1.45, x = x0 }
  local bog = car:bogie { x = M.half_pivot, mass = M.frame, inertia = { 2.0e3, 2.5e3, 4.0e3 }, h = 0.65 }
  local w = bog:wheelset { x = M.half_base, mass = M.ws, inertia = { 1200, 130, 1200 }, r0 = 0.46,
                           wheel = wheel, flange_back = 1.360 }
  -- primary: coil springs per axlebox at 1.0 m semi-span, 60 mm static deflection under 80 kN (~);
  -- longitudinal and lateral guidance stiffness of the axlebox (~); vertical dampers 10 kN s/m (~)
  v:connect(w, bog, ferro.spring { name = "primary", at = { 0, 1.0, 0 },
    k = { 25e6, 6e6, 1.35e6 }, c = { 0, 0, 10e3 } }, { mirror = "y" })
  if not opts.contact then   -- wheels on track springs (a linearised Hertzian contact, as manchester1.lua)
    v:connect(v.track, w, ferro.spring { name = "wheel", at = { 0, 0.75, 0 },
      k = { 10e6, 2.0e6, 1.4e9 }, c = { 0.5e6, 0.5e6, 1e4 } }, { mirror = "y" })
  end
  w:duplicate { x = -M.half_base }
  -- secondary: flexicoil springs per bogie side at 1.05 m semi-span, 0.85 m above rail, about
  -- 100 mm static deflection (~), with lateral and vertical dampers (~)
  local zs = 0.85 - 1.45
  v:connect(car, bog, ferro.spring { name = "secondary", at = { M.half_pivot, 1.05, zs },
    k = { 180e3, 180e3, 1.3e6 }, c = { 0, 30e3, 25e3 }, kr = { 0, 0, 20e3 } }, { mirror = "y" })
  -- yaw (anti-hunting) dampers, longitudinal at 1.35 m semi-span (~), with a series stiffness (~)
  v:connect(car, bog, ferro.damper { name = "yaw_damper", at = { M.half_pivot, 1.35, zs }, dir = { 1, 0, 0 },
    c = 250e3, ks = 8e6 }, { mirror = "y" })
  -- traction rod bogie -> carbody, 2 m long at 0.5 m above rail (~)
  v:connect(car, bog, ferro.rod { name = "traction_rod", at = { M.half_pivot + 1.0, 0, 0.5 - 1.45 },
    to = { M.half_pivot - 1.0, 0, 0.5 - 1.45 }, k = 10e6, c = 5e3 })
  bog:duplicate { x = -M.half_pivot }
  if alone and opts.equilibrate ~= false then
    v:equilibrate { contact = opts.contact, creep = opts.contact and opts.creep, mu = opts.contact and opts.mu,
                    track = opts.contact and ferro.track { gauge = 1.435, rail = ferro.profile.uic60 { incline = 1 / 40 } } }
  end
  return v, car, M
end
