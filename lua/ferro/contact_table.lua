-- Pre-computed wheel-rail contact tables (doc/contact_mechanics.md, "Contact tables"): read one that
-- another program wrote, so a vehicle runs on exactly its geometry (contact = "table",
-- contact_options = { table = ... }); or write ferro's own rigid contact solution in the same format.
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

-- ferro.contact_table.write(geometry, path, { y_max = 0.01, dy = 1e-4 }): the rigid contact solution of
-- a ferro.contact_geometry (the main zone of each wheel) at shifts -y_max..y_max, in the table format
function M.write(geo, path, t)
  t = t or {}
  util.check_fields(t, WRITE_FIELDS, "contact_table.write")
  local ymax = util.number(t, "y_max", "contact_table.write", { default = 0.01, positive = true, hint = "m" })
  local dy = util.number(t, "dy", "contact_table.write", { default = 1e-4, positive = true, hint = "m" })
  local lines = { "# wheel-rail contact table: rigid contact of a wheelset against its lateral shift (SI units)",
                  table.concat(core.contact_table_columns, " ") }
  local n = math.floor(ymax / dy + 0.5)
  for i = -n, n do
    local y = i * dy
    local r = geo:rigid(y)
    local L, R = r.left[1], r.right[1]
    if not L or not R then fail("contact_table.write: no contact on both wheels at y = %g m", y) end
    local row = { y, r.z, r.phi, L.r, R.r, L.delta, R.delta, r.yc_left, r.yc_right, L.k_wheel, L.k_rail, R.k_wheel,
                  R.k_rail, L.u_rail, R.u_rail, L.s_wheel, R.s_wheel }
    for k, v in ipairs(row) do row[k] = string.format("%.17g", v) end
    lines[#lines + 1] = table.concat(row, " ")
  end
  core.save_file(path, table.concat(lines, "\n") .. "\n")
  return path
end

M.columns = core.contact_table_columns
return M
