-- The limits ferro enforces on sizes an input sets (profile widths and points, body and connection
-- counts, irregularity lengths and samples, table rows, recorder channels): each is a clear error
-- naming the field or file and the limit, raised before the cost is paid.
local T = {}

local function write(path, text)
  local f = assert(io.open(path, "wb"))
  f:write(text)
  f:close()
end

-- a wheel-like point file: n points from y0 to y1 [m], a shallow tread z = 0.05 y
local function profile_file(t, name, y0, y1, n, zf)
  local lines = {}
  for i = 0, n - 1 do
    local y = y0 + (y1 - y0) * i / (n - 1)
    lines[#lines + 1] = string.format("%.9g %.9g", y, zf and zf(y) or 0.05 * y)
  end
  local path = t.tmpdir .. "/limits_" .. name .. ".txt"
  write(path, table.concat(lines, "\n") .. "\n")
  return path
end

---------------------------------------------------------------- profiles

function T.profile_128_m_wide_refused(t)
  -- a profile in mm read as metres: -64 .. 64 m (its contact geometry took 97 s to build)
  local path = profile_file(t, "wide", -64, 64, 129)
  t.check_error(function() ferro.profile.load(path, { kind = "wheel" }) end,
                "limits_wide.txt: 128 m wide .*at most 1 m", "128 m wide wheel profile")
  -- the same points in mm are a 128 mm profile
  local p = ferro.profile.load(path, { kind = "wheel", unit = "mm" })
  t.check(p ~= nil, "the same file read in mm loads")
end

function T.profile_plus_minus_1000_m_refused(t)
  -- five points at +-1000 m (past 300 s at 630 MB before)
  local path = profile_file(t, "pm1000", -1000, 1000, 5)
  t.check_error(function() ferro.profile.load(path, { kind = "rail" }) end,
                "limits_pm1000.txt: 2000 m wide .*at most 1 m",
                "+-1000 m profile")
  local tall = profile_file(t, "tall", -0.05, 0.05, 11, function(y) return y > 0 and 1000 or 0 end)
  t.check_error(function() ferro.profile.load(tall, { kind = "rail" }) end,
                "limits_tall.txt: point 7 %(y = 0.01 m, z = 1000 m%) is more than 2 m", "1000 m high point")
end

function T.profile_point_count_bounded(t)
  -- 100 001 points in 0.1 m: more than the reader takes, named with the line where it stops
  local path = profile_file(t, "many", -0.05, 0.05, 100001)
  t.check_error(function() ferro.profile.load(path, { kind = "wheel" }) end,
                "limits_many.txt:100001: more than 100000 points", "point count")
end

return T
