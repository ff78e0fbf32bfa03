// The counterexample webview page from a recorded seecer.showCounterexample result (src/world.ts).
const test = require("node:test");
const assert = require("node:assert/strict");
const fs = require("node:fs");
const path = require("node:path");
const { renderCounterexample, agentSteps, escapeHtml } = require("../out/world.js");

// Recorded from seecer-lsp (test/server.test.js with SEECER_RECORD; temp paths renamed).
const fixture = JSON.parse(fs.readFileSync(path.join(__dirname, "fixtures", "counterexample.json"), "utf8"));
// Made from `seecer verify --json` before the server existed (scripts/fixture-from-cli.py):
// it has the contract's `wumpus.path` and `state`, which the recording lacks.
const cliFixture = JSON.parse(fs.readFileSync(path.join(__dirname, "fixtures", "counterexample-cli.json"), "utf8"));
const opts = { nonce: "abc123", cspSource: "vscode-webview://x" };

test("the Wumpus World grid with its objects", () => {
  const html = renderCounterexample(fixture, opts);
  const w = fixture.wumpus;
  assert.equal((html.match(/<rect class="room"/g) || []).length, w.size * w.size);
  assert.match(html, /<g class="wumpus"><title>Wumpus \(3,2\)<\/title>/);
  assert.match(html, /<g class="gold"><title>gold \(3,1\)<\/title>/);
  assert.equal((html.match(/<g class="pit">/g) || []).length, w.pits.length);
  assert.match(html, /<g class="pit"><title>pit \(3,3\)<\/title>/);
  assert.match(html, /<g class="entrance"><title>entrance \(0,0\)<\/title>/);
  assert.match(html, /the agent walked into a pit/);
  assert.match(html, /wumpus-world\.lisp:104:11/);
});

test("the agent's path: one segment per move, tagged with its step", () => {
  const html = renderCounterexample(fixture, opts);
  const moves = fixture.trace.filter((t) => /^walk → \(/.test(t.text)).length; // walks into a room
  const lines = [...html.matchAll(/<line class="path" data-step="(\d+)"/g)].map((m) => Number(m[1]));
  assert.equal(lines.length, moves);
  // Each segment's step is a walk into a new room.
  for (const s of lines) assert.match(fixture.trace[s - 1].text, /^walk → \(\d+,\d+\)$/);
  // The agent is drawn where the last step left it, (3,3): x = 28 + 3*56 + 28, y = 28 + 0*56 + 28.
  assert.match(html, /<g id="agent" class="agent" transform="translate\(224 56\)">/);
  assert.match(html, /id="agent-heading" d="[^"]*" transform="rotate\(90\)"/); // east
});

test("the slider steps through the whole trace", () => {
  const html = renderCounterexample(fixture, opts);
  const n = fixture.trace.length;
  assert.match(html, new RegExp(`<input type="range" id="step" min="0" max="${n}" value="${n}"/>`));
  assert.equal((html.match(/<li data-step=/g) || []).length, n);
  const data = JSON.parse(html.match(/<script type="application\/json" id="seecer-data">(.*?)<\/script>/s)[1]);
  assert.equal(data.steps.length, n + 1);
  assert.deepEqual(data.steps[0].position, [0, 0]);
  assert.deepEqual(data.steps[4].position, [0, 1]); // after "walk → (0,1)"
  assert.deepEqual(data.steps[n].position, [3, 3]);
  assert.equal(data.texts[n - 1], "walk → (3,3)");
});

test("the environment state, when the result has it", () => {
  const html = renderCounterexample(cliFixture, opts);
  assert.match(html, /<caption>Environment state at the violation<\/caption>/);
  assert.match(html, /<th scope="row">\*arrow\*<\/th><td><code>nil<\/code>/);
});

test("the page is themed by VS Code's variables and safe under its CSP", () => {
  const html = renderCounterexample(fixture, opts);
  assert.match(html, /var\(--vscode-editor-background\)/);
  assert.match(html, /var\(--vscode-editor-foreground\)/);
  assert.match(html, /script-src 'nonce-abc123'/);
  assert.doesNotMatch(html, /<body class=/, "VS Code sets the theme's body class itself");
  const scripts = [...html.matchAll(/<script([^>]*)>/g)].map((m) => m[1]);
  for (const attrs of scripts) assert.ok(attrs.includes('nonce="abc123"') || attrs.includes('type="application/json"'), attrs);
  assert.doesNotMatch(html, / on[a-z]+=/, "no inline event handlers");
  const dark = renderCounterexample(fixture, { nonce: "n", standalone: "dark" });
  assert.match(dark, /<body class="vscode-dark">/);
  assert.match(dark, /--vscode-editor-background: #1e1e1e;/);
  assert.match(renderCounterexample(fixture, { nonce: "n", standalone: "light" }), /<body class="vscode-light">/);
});

test("a generic environment model: symbol values, state and trace", () => {
  const generic = {
    kind: "generic",
    world: { "door-open": false, "cup-x": 3 },
    state: { "*robot-at*": ":kitchen", "*holding*": "nil" },
    trace: [{ step: 1, action: "navigate", args: [":kitchen"], result: "t", text: "navigate kitchen → t", position: null, heading: null }],
    violation: { kind: "assert", message: "the cup <b>fell</b>", uri: "file:///w/fetch.lisp", range: { start: { line: 9, character: 2 } } },
  };
  const html = renderCounterexample(generic, opts);
  assert.doesNotMatch(html, /<svg/);
  assert.match(html, /<th scope="row">door-open<\/th><td><code>false<\/code>/);
  assert.match(html, /<th scope="row">cup-x<\/th><td><code>3<\/code>/);
  assert.match(html, /<th scope="row">\*robot-at\*<\/th><td><code>:kitchen<\/code>/);
  assert.match(html, /navigate kitchen → t/);
  assert.match(html, /the cup &lt;b&gt;fell&lt;\/b&gt;/, "messages are escaped");
  assert.match(html, /fetch\.lisp:10:3/);
});

test("hostile text cannot leave the data script", () => {
  const cx = { ...fixture, trace: [{ step: 1, action: "say", text: "</script><script>alert(1)</script>", position: null, heading: null }] };
  const html = renderCounterexample(cx, opts);
  assert.equal((html.match(/<\/script>/g) || []).length, 2);
  assert.equal(escapeHtml(`<a href="x">'&`), "&lt;a href=&quot;x&quot;&gt;&#39;&amp;");
});

test("no trace, unknown positions: the recorded path is drawn whole", () => {
  const cx = { ...cliFixture, trace: [] };
  const html = renderCounterexample(cx, opts);
  assert.match(html, /<polyline class="path" points=/);
  assert.doesNotMatch(html, /type="range"/);
  assert.match(html, /No actions on the violating path/);
  assert.deepEqual(agentSteps(cx), [{ position: [0, 0], heading: null }]);
});
