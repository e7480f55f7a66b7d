-- TGV Duplex trainset: power car, eight articulated double-deck trailers on nine Jacobs bogies,
-- power car (10 carbodies, 13 bogies, 26 wheelsets), the full train of the VOCO paper's Table 1
-- (Chollet, Ayasse et al., "The VOCO multibody software in the context of real time simulation").
--
-- Sources. Public: the formation and the UIC arrangement Bo'Bo'+2'2'2'2'2'2'2'2'2'+Bo'Bo', 200 m,
-- 380 t, 2.896 m wide, 4.3 m high (Alstom / SNCF fleet data as given in the Wikipedia article "TGV
-- Duplex"), wheelset loads held to about 17 t by aluminium trailer bodies (maker's material),
-- 18.7 m between Jacobs bogie centres (TGV articulated trailers), 920 mm wheels. Estimates (~): the
-- split of the 244 t of the trailers between bodies and bogies, every inertia, every suspension
-- value, the end trailers taken like the others: no public table gives them; provisional.
--
-- Numbering: car 1 the leading power car (bogies 1.1, 1.2), cars 2-9 the trailers, car I owning
-- the Jacobs bogie I.1 under its front end, its rear end resting on bogie I+1.1 of the next
-- trailer, car 9 owning the rear end bogie 9.2 too; car 10 the trailing power car.
-- Options as models/tgv_powercar.lua: opts.contact, opts.creep, opts.mu, opts.equilibrate.
local T = {
  pitch = 18.7,           -- between Jacobs bogie centres (public) [m]
  body = 23400,           -- trailer body (~) [kg]: 8 bodies + 9 bogies = 380 t - 2 x 68 t
  ws = 1600,              -- trailer wheelset with axleboxes and brake discs (~) [kg]
  frame = 3100,           -- Jacobs bogie frame with the articulation ring (~) [kg]
  half_base = 1.5,        -- Jacobs bogie semi-wheelbase: 3.0 m (~) [m]
  h = 2.0,                -- CoG of a double-deck body above rail (~) [m]
  gap = 2.9,              -- from the power car's rear coupling to the first Jacobs bogie centre (~) [m]
}

return function(opts)
  opts = opts or {}
  local v = ferro.vehicle { name = "tgv_duplex" }
  local pc_opts = { into = v, x = 0, contact = opts.contact }
  local _, pc1, PC = ferro.model("tgv_powercar", pc_opts)
  local wheel = opts.contact and ferro.profile.s1002() or nil
  local L, zs = T.pitch, 0.9 - T.h
  local x_front = -PC.length / 2 - T.gap          -- first Jacobs bogie centre

  -- trailer 1 (car 2) with its front bogie 2.1
  local r1 = v:carbody { mass = T.body, inertia = { 110e3, 1.35e6, 1.35e6 }, h = T.h, x = x_front - L / 2 }
  local b = r1:bogie { x = L / 2, mass = T.frame, inertia = { 2.2e3, 2.0e3, 4.0e3 }, h = 0.6 }
  local w = b:wheelset { x = T.half_base, mass = T.ws, inertia = { 950, 110, 950 }, r0 = 0.46,
                         wheel = wheel, flange_back = 1.360 }
  -- primary per axlebox: 1.0 m semi-span, about 45 mm static deflection under 55 kN (~)
  v:connect(w, b, ferro.spring { name = "primary", at = { 0, 1.0, 0 },
    k = { 20e6, 5e6, 1.2e6 }, c = { 0, 0, 8e3 } }, { mirror = "y" })
  if not opts.contact then
    v:connect(v.track, w, ferro.spring { name = "wheel", at = { 0, 0.75, 0 },
      k = { 10e6, 2.0e6, 1.4e9 }, c = { 0.5e6, 0.5e6, 1e4 } }, { mirror = "y" })
  end
  w:duplicate { x = -T.half_base }
  -- secondary per car end and side: air springs at 1.25 m semi-span, 0.9 m above rail, about
  -- 0.35 MN/m vertical (~), lateral and vertical dampers (~)
  local function secondary(x) return ferro.spring { name = "secondary", at = { x, 1.25, zs },
    k = { 120e3, 120e3, 350e3 }, c = { 0, 25e3, 15e3 } } end
  v:connect(r1, b, secondary(L / 2), { mirror = "y" })
  -- between the trailers at each articulation, on the bogie's axis: the ring (a stiff joint,
  -- coupler without slack, ~), and longitudinal dampers at roof level, the anti-pitch and anti-yaw
  -- links of the articulation (~)
  local function joint(x) return ferro.coupler { name = "articulation", at = { x, 0, 1.0 - T.h }, slack = 0,
    k_draw = 50e6, buffer_gap = 0, k_buffer = 50e6, c = 50e3, k_transverse = 20e6, c_transverse = 20e3 } end
  local function link(x) return ferro.damper { name = "intercar_damper", at = { x, 1.2, 3.6 - T.h },
    dir = { 1, 0, 0 }, c = 150e3, ks = 10e6 } end

  local cars = { r1 }
  for i = 2, 8 do
    if i == 2 then
      cars[2] = r1:duplicate { x = r1.x - L }
      local bn = v:body(cars[2].name .. ".1")
      v:connect(r1, bn, secondary(-L / 2), { mirror = "y" })
      v:connect(r1, cars[2], joint(-L / 2))
      v:connect(r1, cars[2], link(-L / 2), { mirror = "y" })
    else
      cars[i] = cars[i - 1]:duplicate { x = cars[i - 1].x - L, chain = cars[i - 2] }
    end
  end
  local r8 = cars[8]
  v:body(r8.name .. ".1"):duplicate { x = -L / 2 }            -- rear end bogie 9.2

  -- the trailing power car, and the couplers of both power cars (Scharfenberg-type inner
  -- couplings without slack, ~)
  local x_pc2 = r8.x - L / 2 - T.gap - PC.length / 2
  local pc2 = pc1:duplicate { x = x_pc2 }
  local function coupler(x) return ferro.coupler { name = "coupler", at = { x, 0, 1.0 - 1.45 }, slack = 0,
    k_draw = 30e6, buffer_gap = 0, k_buffer = 30e6, c = 30e3, k_transverse = 5e6, c_transverse = 10e3 } end
  v:connect(pc1, r1, coupler(-PC.length / 2))
  v:connect(r8, pc2, coupler(-L / 2 - T.gap))

  if opts.equilibrate ~= false then
    -- residual to 1e-6 of the weight (3.7 N for the 380 t train; the default 1e-9 is 4 mN, below
    -- what the 26 wheel-rail contacts settle to within the default time)
    v:equilibrate { tol = 1e-6, contact = opts.contact, creep = opts.contact and opts.creep, mu = opts.contact and opts.mu,
                    track = opts.contact and ferro.track { gauge = 1.435, rail = ferro.profile.uic60 { incline = 1 / 40 } } }
  end
  return v
end
