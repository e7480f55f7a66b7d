-- The examples of doc/manual.md run as printed: every ```lua block of the manual, in order, joined
-- into one script (later blocks use the names the earlier ones made), run by the ferro binary in a
-- scratch folder so the files the examples write land there (FERRO_MODELS names the checkout's
-- models). The only file provided is the measured wheel profile the contact example reads
-- (wheel.txt: the S1002 sampled, in mm).
local files = dofile("tests/lua/files.lua")
local T = {}

local function checkout()
  return debug.getinfo(1, "S").short_src:match("^(.*)/tests/lua/") or "."
end

-- the code blocks of a markdown file, in order
local function lua_blocks(path)
  local f = assert(io.open(path))
  local blocks, cur = {}, nil
  for line in f:lines() do
    if cur then
      if line:match("^```") then blocks[#blocks + 1] = table.concat(cur, "\n"); cur = nil
      else cur[#cur + 1] = line end
    elseif line:match("^```lua%s*$") then cur = {} end
  end
  f:close()
  return blocks
end

local write = files.write

local function read(path)
  local f = io.open(path)
  if not f then return "" end
  local s = f:read("a")
  f:close()
  return s
end

-- an absolute path for a program named relative to the current folder
local function absolute(p)
  if p:sub(1, 1) == "/" then return p end
  return (os.getenv("PWD") or ".") .. "/" .. p
end

function T.manual_examples_run_as_printed(t)
  local root = absolute(checkout())
  local blocks = lua_blocks(root .. "/doc/manual.md")
  t.check(#blocks >= 8, "the manual has its examples (" .. #blocks .. " lua blocks)")
  local dir = absolute(t.tmpdir .. "/manual")
  os.execute("mkdir -p '" .. dir .. "'")
  local rows = {}
  for _, p in ipairs(ferro.profile.s1002():points(300)) do
    rows[#rows + 1] = string.format("%.6f %.6f", 1000 * p[1], 1000 * p[2])
  end
  write(dir .. "/wheel.txt", table.concat(rows, "\n") .. "\n")
  for i, b in ipairs(blocks) do blocks[i] = "-- block " .. i .. "\n" .. b end
  write(dir .. "/manual.lua", table.concat(blocks, "\n") .. "\nprint('manual: all examples ran')\n")
  local bin = absolute(os.getenv("FERRO") or "./ferro")
  local ok = os.execute(string.format("cd '%s' && FERRO_MODELS='%s/models' '%s' manual.lua > manual.log 2>&1",
                                      dir, root, bin))
  local log = read(dir .. "/manual.log")
  t.check(ok and log:find("manual: all examples ran", 1, true),
          "every example of the manual runs" .. (ok and "" or (":\n" .. log:sub(-1500))))
  t.check(log:find("equilibrium in %d+ iterations") ~= nil, "the equilibration example prints its report")
  t.check(read(dir .. "/example.model"):find("return", 1, true) ~= nil, "the saved model is written")
  t.check(#read(dir .. "/run.csv") > 0, "the recorded run is written")
end

return T
