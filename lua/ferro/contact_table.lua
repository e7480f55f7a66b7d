-- Pre-computed wheel-rail contact tables (doc/contact_mechanics.md, "Contact tables"): read one that
-- another program wrote, so a vehicle runs on exactly its geometry (contact = "table",
-- contact_options = { table = ... }); or write what ferro's multi-Hertzian model uses in the same format.
local core = require "ferro.core"
local util = require "ferro.util"

local fail = util.fail
local M = {}

local Table = {}
Table.__index = Table
Table.__name = "ferro.ContactTable"

function Table:__tostring() return tostring(self._h) end
function Table:column(name) return self._h:column(name) end

-- ferro.contact_table.read(path) -> table (errors name the file and line)
function M.read(path)
  if type(path) ~= "string" then fail("contact_table.read: expected a file name") end
  local ok, h = pcall(core.contact_table, path)
  if not ok then fail("%s", h) end
  return setmetatable({ _h = h, path = path }, Table)
end

-- ferro.contact_table.parse(text, name) -> table, from text in memory
function M.parse(text, name)
  local ok, h = pcall(core.contact_table_parse, text, name)
  if not ok then fail("%s", h) end
  return setmetatable({ _h = h }, Table)
end

local WRITE_FIELDS = util.set { "y_max", "dy" }

local ZONE_Q = { "r", "delta", "yc", "kw", "kr", "u", "s", "gap", "depth", "share", "depth2", "share2", "weight" }

-- the column names of zone i (1, 2, ...) of wheel side ("L", "R")
local function zone_columns(i, side)
  local names = {}
  for k, q in ipairs(ZONE_Q) do names[k] = q .. "_" .. side .. (i > 1 and tostring(i) or "") end
  return names
end

local ABSENT_GAP = 1e-3   -- gap added to a zone copied into the rows where it does not exist [m]
local MATCH = 4e-3       -- a zone of the next row is the same zone within this on the rail [m]

-- the zones of one wheel over the rows, followed by their rail position: slot k holds zone k's values
-- per row (nil where it does not exist), at most FE_CT_MAXZONE slots
local function track_zones(rows, side, maxzone)
  local slots = {}
  for i, row in ipairs(rows) do
    local taken = {}
    for _, z in ipairs(row.s[side]) do
      local best, bd
      for k, sl in ipairs(slots) do
        local d = sl.last and math.abs(sl.last - z.u)
        if d and d < MATCH and not taken[k] and (not bd or d < bd) then best, bd = k, d end
      end
      if not best and #slots < maxzone then best = #slots + 1; slots[best] = { at = {} } end
      if best then
        taken[best] = true
        slots[best].at[i], slots[best].last = z, z.u
      end
    end
  end
  -- rows without the zone: a copy of the nearest row with it, lifted by ABSENT_GAP
  for _, sl in ipairs(slots) do
    for i = 1, #rows do
      if not sl.at[i] then
        local near
        for d = 1, #rows do
          local a, b = sl.at[i - d], sl.at[i + d]
          near = (a and not a.copy and a) or (b and not b.copy and b)
          if near then break end
        end
        local c = { copy = true }
        for q, v in pairs(near) do if q ~= "copy" then c[q] = v end end
        c.gap = math.max(near.gap, 0) + ABSENT_GAP
        c.share, c.share2, c.weight = 1, 1, 1
        sl.at[i] = c
      end
    end
  end
  -- the first zone of the table is the one carrying the load at the centre
  local mid = (#rows + 1) // 2
  table.sort(slots, function(p, q) return p.at[mid].gap < q.at[mid].gap end)
  return slots
end

-- ferro.contact_table.write(geometry, path, { y_max = 0.01, dy = 1e-5 }): what the multi-Hertzian model
-- of a ferro.contact_geometry uses, at shifts -y_max..y_max in the table format: the rigid position,
-- and per wheel the zones of its zone tables there, each followed over the shifts by its place on the
-- rail, with its gap (a zone copied, 1 mm higher, into the rows where it does not exist)
function M.write(geo, path, t)
  t = t or {}
  util.check_fields(t, WRITE_FIELDS, "contact_table.write")
  local ymax = util.number(t, "y_max", "contact_table.write", { default = 0.01, positive = true, hint = "m" })
  local dy = util.number(t, "dy", "contact_table.write", { default = 1e-5, positive = true, hint = "m" })
  local h = geo._h or geo
  local n, rows = math.floor(ymax / dy + 0.5), {}
  for i = -n, n do
    local y = i * dy
    local ok, r = pcall(core.contact_table_sample, h, y)
    if not ok then fail("contact_table.write: %s", r) end
    rows[#rows + 1] = { y = y, s = r }
  end
  local slots = { left = track_zones(rows, "left", M.maxzone), right = track_zones(rows, "right", M.maxzone) }
  local header = { "y", "z", "phi" }
  for _, sd in ipairs { { "left", "L" }, { "right", "R" } } do
    if #slots[sd[1]] == 0 then fail("contact_table.write: the %s wheel has no contact zone within +-%g m", sd[1], ymax) end
    for i = 1, #slots[sd[1]] do for _, c in ipairs(zone_columns(i, sd[2])) do header[#header + 1] = c end end
  end
  local lines = { "# wheel-rail contact table: the contact zones of a wheelset against its lateral shift (SI units),",
                  "# from ferro's zone tables at the rigid position", table.concat(header, " ") }
  for i, row in ipairs(rows) do
    local v = { row.y, row.s.z, row.s.phi }
    for _, side in ipairs { "left", "right" } do
      for _, sl in ipairs(slots[side]) do
        for _, q in ipairs(ZONE_Q) do v[#v + 1] = sl.at[i][q] end
      end
    end
    for k, x in ipairs(v) do v[k] = string.format("%.17g", x) end
    lines[#lines + 1] = table.concat(v, " ")
  end
  core.save_file(path, table.concat(lines, "\n") .. "\n")
  return path
end

function Table:zones() return self._h:zones() end

M.columns = core.contact_table_columns
M.maxzone = 4   -- zones a wheel a table holds
return M
