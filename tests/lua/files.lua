-- Small file helpers the Lua tests share: read a whole file (nil when it cannot be opened) and write
-- one (an error when it cannot).
local files = {}

function files.read(path)
  local f = io.open(path, "rb")
  if not f then return nil end
  local s = f:read("a")
  f:close()
  return s
end

function files.write(path, text)
  local f = assert(io.open(path, "w"))
  f:write(text)
  f:close()
end

return files
