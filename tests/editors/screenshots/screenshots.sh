#!/usr/bin/env bash
# Renders the README's screenshots into docs/img/: the VS Code counterexample webview (dark and
# light, by headless Chromium from the page the extension builds) and Emacs's
# *seecer counterexample* buffer (emacs -nw in tmux, captured with its colours).
#   tests/editors/screenshots/screenshots.sh [RESULT.json]
# RESULT.json: a seecer.showCounterexample result (default: recorded from $SEECER_LSP when set,
# else editors/vscode/test/fixtures/counterexample.json). Needs chromium, tmux, emacs, node.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../.." && pwd)
out=$root/docs/img
tmp=$(mktemp -d)
trap 'tmux kill-session -t seecer-shot 2>/dev/null || true; rm -rf "$tmp"' EXIT
mkdir -p "$out"
result=${1:-}
if [ -z "$result" ] && [ -n "${SEECER_LSP:-}" ]; then
  result=$tmp/result.json
  (cd "$root/editors/vscode" && SEECER_RECORD=$result node --test test/server.test.js >/dev/null)
fi
result=${result:-$root/editors/vscode/test/fixtures/counterexample.json}

shot() { # HTML PNG WIDTH HEIGHT
  chromium --headless --no-sandbox --disable-gpu --hide-scrollbars --screenshot="$2" \
    --window-size="$3,$4" "file://$1" >/dev/null 2>&1
}

(cd "$root/editors/vscode" && npm run -s compile)
node "$root/editors/vscode/scripts/preview.js" "$result" "$tmp/dark.html" dark >/dev/null
node "$root/editors/vscode/scripts/preview.js" "$result" "$tmp/light.html" light 24 >/dev/null
shot "$tmp/dark.html" "$out/vscode-counterexample-dark.png" 1100 560
shot "$tmp/light.html" "$out/vscode-counterexample-light.png" 1100 560

cp -r "$root/examples/wumpus" "$tmp/wumpus"
tmux kill-session -t seecer-shot 2>/dev/null || true
tmux new-session -d -s seecer-shot -x 96 -y 44 \
  "env TERM=xterm-256color SEECER_SCENE_PLAN=$tmp/wumpus/slalom-faulty.lisp SEECER_SCENE_RESULT=$result ${SEECER_LSP:+SEECER_LSP=$SEECER_LSP} emacs -nw -Q -l $here/emacs-scene.el"
for _ in $(seq 1 120); do
  sleep 1
  tmux capture-pane -p -t seecer-shot | grep -q 'legend:' && break
done
sleep 1
tmux capture-pane -e -p -t seecer-shot | python3 "$here/ansi2html.py" "emacs — seecer-show-counterexample" > "$tmp/emacs.html"
shot "$tmp/emacs.html" "$out/emacs-counterexample.png" 940 860
echo "wrote $out/vscode-counterexample-dark.png $out/vscode-counterexample-light.png $out/emacs-counterexample.png"
