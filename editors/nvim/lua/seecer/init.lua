-- seecer for Neovim: starts seecer-lsp for lisp buffers, records its verification state
-- (seecer/status) for the statusline, and shows a violation's counterexample world in a
-- scratch buffer (:SeecerCounterexample). Works on Neovim 0.7 (vim.lsp.start_client +
-- buf_attach_client) and uses vim.lsp.start where it exists (0.8+).
local M = {}

local uv = vim.loop

M.config = {
  cmd = nil, -- { "seecer-lsp", "--stdio" }; nil finds it (see M.server_cmd)
  filetypes = { "lisp" },
  settings = { timeoutSeconds = 10, set = {}, verify = "onChange" }, -- plus maxPaths
}

--- The server's settings (lsp-contract "Settings"): invalid values fall back to the defaults.
function M.server_settings(s)
  s = s or {}
  local out = { timeoutSeconds = 10, set = vim.empty_dict(), verify = "onChange" }
  if type(s.maxPaths) == "number" and s.maxPaths >= 1 and math.floor(s.maxPaths) == s.maxPaths then
    out.maxPaths = s.maxPaths
  end
  if type(s.timeoutSeconds) == "number" and s.timeoutSeconds > 0 then
    out.timeoutSeconds = s.timeoutSeconds
  end
  if type(s.set) == "table" then
    for k, v in pairs(s.set) do
      local name = tostring(k):gsub("^%*(.*)%*$", "%1")
      if name ~= "" and type(v) ~= "table" then
        -- A Lisp boolean, as the server reads JSON booleans.
        out.set[name] = type(v) == "boolean" and (v and "t" or "nil") or tostring(v)
      end
    end
  end
  if s.verify == "onChange" or s.verify == "onSave" or s.verify == "off" then
    out.verify = s.verify
  end
  return out
end

local function is_executable(path)
  return path ~= nil and vim.fn.executable(path) == 1
end

--- The directory above `dir` (inclusive) holding `rel`, or nil. Bounded by the path's depth.
local function find_up(dir, rel)
  local d = dir
  for _ = 1, 64 do
    local candidate = d .. "/" .. rel
    if uv.fs_stat(candidate) then
      return d, candidate
    end
    local parent = vim.fn.fnamemodify(d, ":h")
    if parent == d then
      return nil
    end
    d = parent
  end
  return nil
end

--- The server's command line: config.cmd, else $SEECER_LSP, else target/release/seecer-lsp of a
--- seecer checkout above `dir`, else seecer-lsp on PATH. Nil when none is executable.
function M.server_cmd(dir)
  if M.config.cmd then
    return M.config.cmd
  end
  local env = os.getenv("SEECER_LSP")
  if env and env ~= "" then
    return is_executable(env) and { env, "--stdio" } or nil
  end
  local _, bin = find_up(dir, "target/release/seecer-lsp")
  if is_executable(bin) then
    return { bin, "--stdio" }
  end
  if is_executable("seecer-lsp") then
    return { "seecer-lsp", "--stdio" }
  end
  return nil
end

--- The workspace root: the directory of a seecer.toml above the file, else the file's directory.
function M.root_dir(file)
  local dir = vim.fn.fnamemodify(file, ":p:h")
  return find_up(dir, "seecer.toml") or dir
end

-- The last seecer/status per buffer.
M.status = {}

--- The statusline text of a buffer's verification state ("" when there is none).
function M.statusline(bufnr)
  local s = M.status[bufnr or vim.api.nvim_get_current_buf()]
  if not s then
    return ""
  end
  local n = s.violations
  if s.state == "verifying" then
    return type(s.paths) == "number" and ("seecer: verifying (" .. s.paths .. " paths)") or "seecer: verifying"
  elseif s.state == "violated" then
    n = type(n) == "number" and n or 1
    return "seecer: " .. n .. (n == 1 and " violation" or " violations")
  end
  return "seecer: " .. tostring(s.state)
end

local function on_status(_, result, _ctx)
  if type(result) ~= "table" or type(result.uri) ~= "string" then
    return
  end
  local bufnr = vim.uri_to_bufnr(result.uri)
  M.status[bufnr] = result
  vim.cmd("redrawstatus!")
  -- For a statusline/plugins that want to react: User SeecerStatus.
  if vim.fn.exists("#User#SeecerStatus") == 1 then
    vim.cmd("doautocmd <nomodeline> User SeecerStatus")
  end
end

local function as_text(v)
  if v == vim.NIL or v == nil then
    return "null"
  elseif type(v) == "string" then
    return v
  end
  return vim.fn.json_encode(v)
end

local function sorted_keys(t)
  local keys = {}
  for k in pairs(t) do
    keys[#keys + 1] = k
  end
  table.sort(keys)
  return keys
end

--- The lines of the counterexample buffer for a seecer.showCounterexample result.
function M.counterexample_lines(result)
  local lines = {}
  local v = type(result.violation) == "table" and result.violation or {}
  lines[#lines + 1] = string.format("%s: %s", as_text(v.kind or "violation"), as_text(v.message or ""))
  if type(v.uri) == "string" then
    local where = vim.uri_to_fname(v.uri)
    if type(v.range) == "table" and type(v.range.start) == "table" then
      where = string.format("%s:%d:%d", where, v.range.start.line + 1, v.range.start.character + 1)
    end
    lines[#lines + 1] = "  at " .. where
  end
  lines[#lines + 1] = ""
  if type(result.text) == "string" and result.text ~= "" then
    vim.list_extend(lines, vim.split((result.text:gsub("\n$", "")), "\n", { plain = true }))
  elseif type(result.trace) == "table" then
    lines[#lines + 1] = "trace:"
    for i, step in ipairs(result.trace) do
      lines[#lines + 1] = string.format("  %3d  %s", i, as_text(step.text or step.action))
    end
  end
  for _, section in ipairs({ { "counterexample:", result.world }, { "state at the violation:", result.state } }) do
    if type(section[2]) == "table" and next(section[2]) ~= nil then
      lines[#lines + 1] = ""
      lines[#lines + 1] = section[1]
      for _, k in ipairs(sorted_keys(section[2])) do
        lines[#lines + 1] = string.format("  %-16s %s", k, as_text(section[2][k]))
      end
    end
  end
  return lines
end

--- Shows a counterexample in the scratch buffer "seecer counterexample"; returns its number.
function M.show_world(result)
  if type(result) ~= "table" then
    vim.notify("seecer: the server has no counterexample for this violation", vim.log.levels.WARN)
    return nil
  end
  local name = "seecer counterexample"
  local buf = vim.fn.bufnr(name)
  if buf == -1 then
    buf = vim.api.nvim_create_buf(false, true)
    vim.api.nvim_buf_set_name(buf, name)
    vim.api.nvim_buf_set_option(buf, "bufhidden", "hide")
    vim.api.nvim_buf_set_option(buf, "buftype", "nofile")
  end
  vim.api.nvim_buf_set_option(buf, "modifiable", true)
  vim.api.nvim_buf_set_lines(buf, 0, -1, false, M.counterexample_lines(result))
  vim.api.nvim_buf_set_option(buf, "modifiable", false)
  if vim.fn.bufwinnr(buf) == -1 then
    vim.cmd("botright split")
    vim.api.nvim_win_set_buf(0, buf)
    vim.cmd("wincmd p")
  end
  return buf
end

local function seecer_client(bufnr)
  for _, c in pairs(vim.lsp.buf_get_clients(bufnr)) do
    if c.name == "seecer" then
      return c
    end
  end
  return nil
end

local TIMEOUT_MS = 120000

local function execute(client, bufnr, command, args)
  local resp, err = client.request_sync("workspace/executeCommand", { command = command, arguments = args }, TIMEOUT_MS, bufnr)
  if not resp then
    error("seecer: " .. command .. ": " .. tostring(err))
  elseif resp.err then
    error("seecer: " .. command .. ": " .. tostring(resp.err.message))
  end
  return resp.result
end

--- The violation of the diagnostic at the cursor (else on its line, else the buffer's first).
function M.violation_at_cursor(bufnr)
  bufnr = bufnr or vim.api.nvim_get_current_buf()
  local row, col = unpack(vim.api.nvim_win_get_cursor(0))
  row = row - 1
  local best
  for _, d in ipairs(vim.diagnostic.get(bufnr)) do
    local lsp = d.user_data and d.user_data.lsp or {}
    local data = lsp.data
    if type(data) == "table" and type(data.violation) == "number" then
      local here = d.lnum == row and col >= d.col and (d.end_col == nil or col <= d.end_col)
      local rank = here and 0 or (d.lnum == row and 1 or 2)
      if not best or rank < best.rank or (rank == best.rank and d.lnum < best.lnum) then
        best = { rank = rank, lnum = d.lnum, arg = {
          uri = data.uri or vim.uri_from_bufnr(bufnr),
          violation = data.violation,
          -- the entry version the index is of: the server refuses it once the result is newer
          version = type(data.version) == "number" and data.version or nil,
        } }
      end
    end
  end
  return best and best.arg
end

--- :SeecerCounterexample: the world of the violation at the cursor.
function M.show_counterexample()
  local bufnr = vim.api.nvim_get_current_buf()
  local client = seecer_client(bufnr)
  if not client then
    vim.notify("seecer: no seecer-lsp in this buffer", vim.log.levels.WARN)
    return nil
  end
  local at = M.violation_at_cursor(bufnr)
  if not at then
    vim.notify("seecer: no violation in this buffer", vim.log.levels.INFO)
    return nil
  end
  return M.show_world(execute(client, bufnr, "seecer.showCounterexample", { at }))
end

--- :SeecerVerify: verify the buffer's plan now.
function M.verify()
  local bufnr = vim.api.nvim_get_current_buf()
  local client = seecer_client(bufnr)
  if client then
    execute(client, bufnr, "seecer.verifyNow", { { uri = vim.uri_from_bufnr(bufnr) } })
  end
end

--- The seecer/verificationResult of a buffer's latest version (waits for it).
function M.verification_result(bufnr)
  bufnr = bufnr or vim.api.nvim_get_current_buf()
  local client = seecer_client(bufnr)
  if not client then
    return nil
  end
  local resp = client.request_sync("seecer/verificationResult", { textDocument = { uri = vim.uri_from_bufnr(bufnr) } }, TIMEOUT_MS, bufnr)
  return resp and resp.result
end

local function client_config(bufnr)
  local file = vim.api.nvim_buf_get_name(bufnr)
  local root = M.root_dir(file)
  local cmd = M.server_cmd(vim.fn.fnamemodify(file, ":p:h"))
  if not cmd then
    return nil
  end
  local settings = M.server_settings(M.config.settings)
  return {
    name = "seecer",
    cmd = cmd,
    root_dir = root,
    workspace_folders = { { uri = vim.uri_from_fname(root), name = root } },
    init_options = { seecer = settings },
    settings = { seecer = settings },
    handlers = { ["seecer/status"] = on_status },
    -- The server's code action "Show counterexample world": show the result.
    commands = {
      ["seecer.showCounterexample"] = function(command, ctx)
        local client = vim.lsp.get_client_by_id(ctx.client_id)
        if client then
          M.show_world(execute(client, ctx.bufnr, command.command, command.arguments))
        end
      end,
      -- "Copy counterexample as a test": the forms pinning the world, to the unnamed register
      -- (and the clipboard when there is one).
      ["seecer.copyCounterexampleAsTest"] = function(command, ctx)
        local client = vim.lsp.get_client_by_id(ctx.client_id)
        local result = client and execute(client, ctx.bufnr, command.command, command.arguments)
        if type(result) == "table" and type(result.text) == "string" then
          vim.fn.setreg('"', result.text)
          if vim.fn.has("clipboard") == 1 then
            pcall(vim.fn.setreg, "+", result.text)
          end
          vim.notify("seecer: the counterexample is in the unnamed register, as forms that pin its world")
        end
      end,
    },
  }
end

-- One client per root directory on 0.7 (vim.lsp.start reuses by name and root on 0.8+).
local clients = {}

--- Starts (or reuses) the server for a buffer and attaches it; returns the client id.
function M.attach(bufnr)
  bufnr = bufnr or vim.api.nvim_get_current_buf()
  local cfg = client_config(bufnr)
  if not cfg then
    vim.notify_once("seecer: no seecer-lsp found (set $SEECER_LSP, setup{cmd=...} or put it on PATH)", vim.log.levels.WARN)
    return nil
  end
  if vim.lsp.start then
    return vim.lsp.start(cfg, { bufnr = bufnr })
  end
  local id = clients[cfg.root_dir]
  if not id or not vim.lsp.get_client_by_id(id) then
    id = vim.lsp.start_client(cfg)
    clients[cfg.root_dir] = id
  end
  if id then
    vim.lsp.buf_attach_client(bufnr, id)
  end
  return id
end

--- Sends changed settings to the running servers.
function M.update_settings(settings)
  M.config.settings = vim.tbl_deep_extend("force", M.config.settings, settings or {})
  local s = { seecer = M.server_settings(M.config.settings) }
  for _, c in pairs(vim.lsp.get_active_clients()) do
    if c.name == "seecer" then
      c.config.settings = s
      c.notify("workspace/didChangeConfiguration", { settings = s })
    end
  end
end

--- setup{cmd = {...}, filetypes = {...}, settings = {maxPaths=, timeoutSeconds=, set={}, verify=}}
function M.setup(opts)
  opts = opts or {}
  M.config = vim.tbl_deep_extend("force", M.config, opts)
  local group = vim.api.nvim_create_augroup("seecer", { clear = true })
  vim.api.nvim_create_autocmd("FileType", {
    group = group,
    pattern = M.config.filetypes,
    callback = function(args)
      M.attach(args.buf)
    end,
  })
  vim.api.nvim_create_autocmd("BufWipeout", {
    group = group,
    callback = function(args)
      M.status[args.buf] = nil
    end,
  })
  vim.api.nvim_create_user_command("SeecerCounterexample", function()
    M.show_counterexample()
  end, { desc = "seecer: show the counterexample world of the violation at the cursor" })
  vim.api.nvim_create_user_command("SeecerVerify", function()
    M.verify()
  end, { desc = "seecer: verify this plan now" })
  -- Buffers already open when setup runs.
  for _, b in ipairs(vim.api.nvim_list_bufs()) do
    if vim.api.nvim_buf_is_loaded(b) and vim.tbl_contains(M.config.filetypes, vim.bo[b].filetype) then
      M.attach(b)
    end
  end
end

return M
