-- Neovim: the seecer plugin against the real seecer-lsp.
-- Run: SEECER_LSP=/path/to/seecer-lsp nvim --headless -u NONE -i NONE -c "luafile tests/editors/nvim/test.lua"
-- Exits 0 when every test passed, 1 otherwise; prints TAP-like lines.
local here = vim.fn.fnamemodify(debug.getinfo(1, "S").source:sub(2), ":p:h")
local root = vim.fn.fnamemodify(here, ":h:h:h")
vim.opt.runtimepath:prepend(root .. "/editors/nvim")
vim.cmd("filetype on")

local seecer = require("seecer")
local TIMEOUT = 120000
local results = { passed = 0, failed = 0 }

local function check(cond, msg)
  if not cond then
    error(msg, 2)
  end
end

local function test(name, fn)
  local ok, err = xpcall(fn, debug.traceback)
  if ok then
    results.passed = results.passed + 1
    io.stdout:write("ok - " .. name .. "\n")
  else
    results.failed = results.failed + 1
    io.stdout:write("not ok - " .. name .. "\n" .. tostring(err) .. "\n")
  end
end

local function read_json(path)
  return vim.fn.json_decode(table.concat(vim.fn.readfile(path), "\n"))
end

test("settings become the server's", function()
  local s = seecer.server_settings({ maxPaths = 500, timeoutSeconds = 3, set = { ["*world-size*"] = 5, ["pit-count"] = "1" }, verify = "onSave" })
  check(s.maxPaths == 500 and s.timeoutSeconds == 3 and s.verify == "onSave", vim.inspect(s))
  check(s.set["world-size"] == "5" and s.set["pit-count"] == "1", vim.inspect(s.set))
  local d = seecer.server_settings({ maxPaths = -1, timeoutSeconds = "x", verify = "always" })
  check(d.maxPaths == nil and d.timeoutSeconds == 10 and d.verify == "onChange", vim.inspect(d))
  check(vim.fn.json_encode(d.set) == "{}", "an empty set encodes as an object")
end)

test("counterexample lines from a recorded result", function()
  local lines = seecer.counterexample_lines(read_json(root .. "/editors/vscode/test/fixtures/counterexample.json"))
  local text = table.concat(lines, "\n")
  check(lines[1] == "assert: the agent walked into a pit", lines[1])
  check(text:find("wumpus-world.lisp:104:11", 1, true), "location")
  check(text:find("| P@ |", 1, true), "the grid")
  check(text:find("\n  wumpus-x         3", 1, true), "symbol values")
end)

test("statusline", function()
  seecer.status[9999] = { state = "verifying", paths = 12 }
  check(seecer.statusline(9999) == "seecer: verifying (12 paths)", seecer.statusline(9999))
  seecer.status[9999] = { state = "violated", violations = 1 }
  check(seecer.statusline(9999) == "seecer: 1 violation", seecer.statusline(9999))
  seecer.status[9999] = { state = "incomplete" }
  check(seecer.statusline(9999) == "seecer: incomplete", seecer.statusline(9999))
  seecer.status[9999] = nil
  check(seecer.statusline(9999) == "", "no status")
end)

local function errors(bufnr)
  local out = {}
  for _, d in ipairs(vim.diagnostic.get(bufnr, { severity = vim.diagnostic.severity.ERROR })) do
    out[#out + 1] = d
  end
  return out
end

-- SEECER_UNIT_ONLY=1: no server here (the driver says so and counts the live test as skipped).
local live = os.getenv("SEECER_UNIT_ONLY") ~= "1"
local function live_test(name, fn)
  if live then
    test(name, fn)
  end
end

live_test("faulty slalom: diagnostic, counterexample, fix", function()
  check(seecer.server_cmd(root), "no seecer-lsp: set SEECER_LSP")
  local dir = vim.fn.tempname()
  vim.fn.mkdir(dir, "p")
  vim.fn.system({ "cp", "-r", root .. "/examples/wumpus", dir .. "/wumpus" })
  check(vim.v.shell_error == 0, "copy examples/wumpus")
  seecer.setup({ settings = { set = { ["world-size"] = "4", ["pit-count"] = "1" } } })
  vim.cmd("edit " .. vim.fn.fnameescape(dir .. "/wumpus/slalom-faulty.lisp"))
  local bufnr = vim.api.nvim_get_current_buf()
  check(vim.bo[bufnr].filetype == "lisp", "filetype " .. vim.bo[bufnr].filetype)
  check(vim.wait(TIMEOUT, function()
    return #vim.lsp.buf_get_clients(bufnr) > 0
  end, 50), "the server attached")

  -- 1. Violated; the plan's error at go-home's (step-forward), line 12 (the assert is in the model).
  local r = seecer.verification_result(bufnr)
  check(r and r.verdict == "violated", "verdict " .. vim.inspect(r and r.verdict))
  check(vim.wait(TIMEOUT, function()
    return #errors(bufnr) > 0
  end, 50), "the violation's diagnostic")
  -- Others are reached there too (the live Wumpus), and at climb-out (line 14).
  local at12
  for _, d in ipairs(errors(bufnr)) do
    if d.lnum == 11 and d.message:find("walked into a pit", 1, true) then
      at12 = d
    end
  end
  check(at12, "the pit's error on line 12: " .. vim.inspect(errors(bufnr)))
  check(vim.wait(TIMEOUT, function()
    return seecer.status[bufnr] and seecer.status[bufnr].state == "violated"
  end, 50), "seecer/status violated: " .. vim.inspect(seecer.status[bufnr]))
  check(seecer.statusline(bufnr):find("violation", 1, true), seecer.statusline(bufnr))

  -- 2. :SeecerCounterexample at the diagnostic.
  vim.api.nvim_win_set_cursor(0, { 12, at12.col })
  vim.cmd("SeecerCounterexample")
  local cx = vim.fn.bufnr("seecer counterexample")
  check(cx ~= -1, "the scratch buffer")
  check(vim.api.nvim_buf_get_option(cx, "buftype") == "nofile", "a scratch buffer")
  local text = table.concat(vim.api.nvim_buf_get_lines(cx, 0, -1, false), "\n")
  check(text:find("the agent walked into a pit", 1, true) or text:find("the agent walked into the live Wumpus", 1, true), text)
  check(text:find("+----+----+----+----+\n", 1, true), "the 4x4 grid:\n" .. text)
  check(text:find("| W", 1, true), "the Wumpus")
  check(text:find("@", 1, true), "the agent")
  check(text:find("walk → ", 1, true), "the trace")

  -- The server's code action at the diagnostic runs the same command, shown by the plugin.
  vim.api.nvim_buf_delete(cx, { force = true })
  local client = vim.lsp.buf_get_clients(bufnr)[next(vim.lsp.buf_get_clients(bufnr))]
  local resp = client.request_sync("textDocument/codeAction", {
    textDocument = { uri = vim.uri_from_bufnr(bufnr) },
    range = { start = { line = 11, character = at12.col }, ["end"] = { line = 11, character = at12.col } },
    context = { diagnostics = vim.lsp.diagnostic.get_line_diagnostics(bufnr, 11) },
  }, TIMEOUT, bufnr)
  local show
  for _, a in ipairs(resp and resp.result or {}) do
    if vim.startswith(a.title, "Show counterexample world: ") then
      show = a.command and type(a.command) == "table" and a.command or a
    end
  end
  check(show and show.command == "seecer.showCounterexample", "the code action: " .. vim.inspect(resp))
  -- As vim.lsp.buf.code_action applies it: the client's own command handler first.
  local handler = client.commands[show.command] or vim.lsp.commands[show.command]
  check(handler, "a client-side handler for " .. show.command)
  handler(show, { bufnr = bufnr, client_id = client.id })
  cx = vim.fn.bufnr("seecer counterexample")
  check(cx ~= -1, "the code action showed the scratch buffer")
  text = table.concat(vim.api.nvim_buf_get_lines(cx, 0, -1, false), "\n")
  check(text:find("+----+----+----+----+\n", 1, true), "the grid, from the code action")
  -- "Copy counterexample as a test": the world's forms in the unnamed register.
  local copy
  for _, a in ipairs(resp.result) do
    if vim.startswith(a.title, "Copy counterexample as a test: ") then
      copy = type(a.command) == "table" and a.command or a
    end
  end
  check(copy and client.commands[copy.command], "the copy code action: " .. vim.inspect(resp.result))
  vim.fn.setreg('"', "")
  client.commands[copy.command](copy, { bufnr = bufnr, client_id = client.id })
  check(vim.fn.getreg('"'):find("wumpus-x", 1, true), "the register: " .. vim.fn.getreg('"'))

  -- 3. The fix, typed: turn each walked direction around (as slalom.lisp does).
  vim.api.nvim_set_current_buf(bufnr)
  vim.cmd([[%s/(reverse \*path\*)/*path*/]])
  vim.cmd([[%s/(face d)/(face (mod (+ d 2) 4))/]])
  vim.wait(300)
  r = seecer.verification_result(bufnr)
  check(r and r.verdict == "verified", "verdict after the fix " .. vim.inspect(r))
  check(vim.wait(TIMEOUT, function()
    return #errors(bufnr) == 0
  end, 50), "the diagnostics cleared: " .. vim.inspect(errors(bufnr)))
  check(vim.wait(TIMEOUT, function()
    return seecer.status[bufnr] and seecer.status[bufnr].state == "verified"
  end, 50), "seecer/status verified: " .. vim.inspect(seecer.status[bufnr]))
  -- :SeecerVerify verifies again; still verified.
  vim.cmd("SeecerVerify")
  r = seecer.verification_result(bufnr)
  check(r and r.verdict == "verified", "verdict after :SeecerVerify " .. vim.inspect(r))
  vim.cmd("bufdo set nomodified")
  for _, c in pairs(vim.lsp.get_active_clients()) do
    c.stop()
  end
  vim.fn.delete(dir, "rf")
end)

io.stdout:write(string.format("nvim: %d passed, %d failed\n", results.passed, results.failed))
vim.cmd(results.failed == 0 and "qall!" or "cquit 1")
