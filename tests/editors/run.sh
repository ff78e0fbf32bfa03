#!/usr/bin/env bash
# Runs the editor integrations' tests: VS Code (npm test: the extension's logic, and the server
# driven through the same client library), Emacs (ERT, with eglot and with lsp-mode) and Neovim
# (headless), the last two driving the real seecer-lsp from the real editor.
#
#   tests/editors/run.sh            # the server: $SEECER_LSP, else target/release/seecer-lsp
#
# Prints one line per suite and closes with "N passed, N failed, N skipped". A missing editor
# (or server) is skipped with the package to install; with CI set it is a failure instead.
set -u
root=$(cd "$(dirname "$0")/../.." && pwd)
server=${SEECER_LSP:-$root/target/release/seecer-lsp}
log_dir=$(mktemp -d "${TMPDIR:-/tmp}/seecer-editors.XXXXXX")
trap 'rm -rf "$log_dir"' EXIT
passed=0 failed=0 skipped=0

pass() { echo "PASS $1"; passed=$((passed + 1)); }
fail() { echo "FAIL $1${2:+: $2}"; failed=$((failed + 1)); }
# missing SUITE WHAT: a tool is absent: a failure under CI, else a skip.
missing() {
  if [ -n "${CI:-}" ]; then fail "$1" "$2"; else echo "SKIP $1: $2"; skipped=$((skipped + 1)); fi
}
# run SUITE LOG CMD...: runs a suite, shows its log when it fails.
run() {
  local name=$1 log=$2
  shift 2
  if "$@" >"$log" 2>&1; then pass "$name"; else fail "$name" "exit $?"; sed 's/^/    /' "$log" | tail -80; fi
}

have_server=0
if [ -x "$server" ]; then
  have_server=1
  export SEECER_LSP=$server
else
  server_msg="no seecer-lsp at $server (cargo build --release, or set SEECER_LSP)"
fi

# --- VS Code: the extension (VS Code itself cannot run here). ---
vscode() {
  cd "$root/editors/vscode" || return 1
  # npm ci only when the lock file changed since the last install.
  if ! cmp -s package-lock.json node_modules/.seecer-lock 2>/dev/null; then
    npm ci --no-audit --no-fund && cp package-lock.json node_modules/.seecer-lock || return 1
  fi
  npm run compile && npm test
}
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  missing vscode "node/npm not installed (apt-get install nodejs npm)"
else
  [ $have_server = 1 ] || [ -n "${CI:-}" ] || echo "note: vscode: $server_msg; its server test skips"
  run vscode "$log_dir/vscode.log" vscode
  grep -E '^# (pass|fail|skipped) ' "$log_dir/vscode.log" | tr '\n' ' ' | sed 's/^/    /;s/ $/\n/'
fi

# --- Emacs: ERT, eglot, the real server. ---
elpa='(progn (require (quote package)) (add-to-list (quote package-directory-list) "/usr/share/emacs/site-lisp/elpa") (package-initialize) (require (quote eglot)))'
if ! command -v emacs >/dev/null; then
  missing emacs "emacs not installed (apt-get install emacs-nox)"
elif ! emacs -Q --batch --eval "$elpa" >/dev/null 2>&1; then
  missing emacs "eglot not installed (apt-get install elpa-eglot; built in from Emacs 29)"
else
  selector=t
  if [ $have_server = 0 ]; then
    missing "emacs (live)" "$server_msg"
    selector='(not seecer-faulty-slalom-then-fixed)'
  fi
  run emacs "$log_dir/emacs.log" timeout 600 emacs -Q --batch -l "$root/tests/editors/emacs/seecer-test.el" \
    --eval "(ert-run-tests-batch-and-exit (quote $selector))"
  grep -E '^Ran [0-9]+ tests' "$log_dir/emacs.log" | sed 's/^/    /'
fi

# --- Emacs with lsp-mode instead of eglot (Debian: elpa-lsp-mode). ---
lspmode='(progn (require (quote package)) (add-to-list (quote package-directory-list) "/usr/share/emacs/site-lisp/elpa") (package-initialize) (require (quote lsp-mode)))'
if ! command -v emacs >/dev/null; then
  missing "emacs lsp-mode" "emacs not installed (apt-get install emacs-nox)"
elif ! emacs -Q --batch --eval "$lspmode" >/dev/null 2>&1; then
  missing "emacs lsp-mode" "lsp-mode not installed (apt-get install elpa-lsp-mode)"
elif [ $have_server = 0 ]; then
  missing "emacs lsp-mode" "$server_msg"
else
  run "emacs lsp-mode" "$log_dir/lsp-mode.log" timeout 600 emacs -Q --batch -l "$root/tests/editors/emacs/seecer-lsp-mode-test.el" \
    -f ert-run-tests-batch-and-exit
  grep -E '^Ran [0-9]+ tests' "$log_dir/lsp-mode.log" | sed 's/^/    /'
fi

# --- Neovim: headless, the real server. ---
if ! command -v nvim >/dev/null; then
  missing nvim "nvim not installed (apt-get install neovim)"
else
  unit=0
  if [ $have_server = 0 ]; then
    missing "nvim (live)" "$server_msg"
    unit=1
  fi
  run nvim "$log_dir/nvim.log" env SEECER_UNIT_ONLY=$unit \
    timeout 600 nvim --headless -u NONE -i NONE -c "luafile $root/tests/editors/nvim/test.lua"
  grep -E '^nvim: ' "$log_dir/nvim.log" | sed 's/^/    /'
fi

echo "$passed passed, $failed failed, $skipped skipped"
[ "$failed" = 0 ]
