// The extension's pieces against the real seecer-lsp, outside VS Code (which cannot run here):
// the same JSON-RPC library vscode-languageclient uses, the settings the extension sends, the
// status bar text of the server's result, and the webview page of its counterexample.
// The server: $SEECER_LSP, else target/release/seecer-lsp of this repository; skipped without.
// SEECER_RECORD=FILE saves the counterexample result (for fixtures and screenshots).
const test = require("node:test");
const assert = require("node:assert/strict");
const cp = require("node:child_process");
const fs = require("node:fs");
const os = require("node:os");
const path = require("node:path");
const { pathToFileURL } = require("node:url");
const rpc = require("vscode-jsonrpc/node");
const { initializationOptions } = require("../out/settings.js");
const { statusFromResult, statusFromNotification } = require("../out/status.js");
const { renderCounterexample } = require("../out/world.js");

const repo = path.resolve(__dirname, "..", "..", "..");
const server = process.env.SEECER_LSP || path.join(repo, "target", "release", "seecer-lsp");
const present = fs.existsSync(server);
const STEP_MS = 120000;

function within(ms, what, promise) {
  let timer;
  return Promise.race([
    promise,
    new Promise((_, reject) => (timer = setTimeout(() => reject(new Error(`timed out: ${what}`)), ms))),
  ]).finally(() => clearTimeout(timer));
}

/** A session with the server: spawn, connect, initialize with the extension's settings. */
async function session(dir, rawSettings) {
  const proc = cp.spawn(server, ["--stdio"], { stdio: ["pipe", "pipe", "pipe"] });
  const s = { proc, stderr: "", diagnostics: new Map(), statuses: [], onDiagnostics: () => {} };
  proc.stderr.on("data", (d) => (s.stderr += d));
  const conn = rpc.createMessageConnection(new rpc.StreamMessageReader(proc.stdout), new rpc.StreamMessageWriter(proc.stdin));
  s.conn = conn;
  conn.onNotification("textDocument/publishDiagnostics", (p) => {
    s.diagnostics.set(p.uri, p.diagnostics);
    s.onDiagnostics();
  });
  conn.onNotification("seecer/status", (st) => s.statuses.push(st));
  const settings = initializationOptions(rawSettings);
  conn.onRequest("workspace/configuration", (p) => p.items.map((i) => (i.section === "seecer" ? settings.seecer : settings)));
  conn.onRequest("window/workDoneProgress/create", () => null);
  conn.onRequest("client/registerCapability", () => null);
  conn.listen();
  await within(STEP_MS, "initialize", conn.sendRequest("initialize", {
    processId: process.pid,
    rootUri: pathToFileURL(dir).href,
    workspaceFolders: [{ uri: pathToFileURL(dir).href, name: "plans" }],
    capabilities: { textDocument: { publishDiagnostics: { relatedInformation: true } }, window: { workDoneProgress: true } },
    initializationOptions: settings,
  }));
  conn.sendNotification("initialized", {});
  s.close = async () => {
    try {
      await within(STEP_MS, "shutdown", conn.sendRequest("shutdown"));
      const exited = new Promise((resolve) => proc.once("exit", resolve));
      await conn.sendNotification("exit");
      await within(10000, "the server to exit", exited);
    } finally {
      conn.dispose();
      if (proc.exitCode === null) proc.kill();
    }
  };
  return s;
}

test("a plan without the Wumpus World: a generic counterexample", { skip: present ? false : `no seecer-lsp at ${server}` }, async () => {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "seecer-vscode-"));
  const plan = path.join(dir, "counter.lisp");
  const text = [
    "(defparameter *count* 0)",
    "(defun bump (n) (setq *count* (+ *count* n)) *count*)",
    "(defun main ()",
    "  (let ((k (sym-int 'k 0 3)))",
    "    (bump k)",
    "    (bump 1)",
    '    (assert (< *count* 4) () "count grew too much")))',
    "(main)",
    "",
  ].join("\n");
  fs.writeFileSync(plan, text);
  const uri = pathToFileURL(plan).href;
  const s = await session(dir, {});
  try {
    s.conn.sendNotification("textDocument/didOpen", { textDocument: { uri, languageId: "commonlisp", version: 1, text } });
    const r = await within(STEP_MS, "verificationResult", s.conn.sendRequest("seecer/verificationResult", { textDocument: { uri } }));
    assert.equal(r.verdict, "violated", JSON.stringify(r));
    const err = () => (s.diagnostics.get(uri) ?? []).find((d) => d.severity === 1 && d.range.start.line === 6);
    if (!err()) await within(STEP_MS, "diagnostics", new Promise((resolve) => (s.onDiagnostics = () => err() && resolve())));
    assert.match(err().message, /count grew too much/);
    const cx = await within(STEP_MS, "showCounterexample", s.conn.sendRequest("workspace/executeCommand", {
      command: "seecer.showCounterexample",
      arguments: [{ uri: err().data.uri ?? uri, violation: err().data.violation }],
    }));
    assert.equal(cx.kind, "generic");
    assert.equal(cx.world.k, 3);
    const html = renderCounterexample(cx, { nonce: "n" });
    assert.doesNotMatch(html, /<svg/);
    assert.match(html, /<th scope="row">k<\/th><td><code>3<\/code>/);
    assert.match(html, /count grew too much/);
    await s.close();
  } catch (e) {
    e.message += `\nserver stderr:\n${s.stderr.slice(-4000)}`;
    throw e;
  } finally {
    if (s.proc.exitCode === null) s.proc.kill();
    fs.rmSync(dir, { recursive: true, force: true });
  }
});

test("the faulty Slalom plan through seecer-lsp", { skip: present ? false : `no seecer-lsp at ${server}` }, async () => {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "seecer-vscode-"));
  fs.cpSync(path.join(repo, "examples", "wumpus"), path.join(dir, "wumpus"), { recursive: true });
  const planPath = path.join(dir, "wumpus", "slalom-faulty.lisp");
  const uri = pathToFileURL(planPath).href;
  const s = await session(dir, { set: { "world-size": "4", "pit-count": "1" } });
  try {
    s.conn.sendNotification("textDocument/didOpen", {
      textDocument: { uri, languageId: "commonlisp", version: 1, text: fs.readFileSync(planPath, "utf8") },
    });
    const result = await within(STEP_MS, "verificationResult", s.conn.sendRequest("seecer/verificationResult", { textDocument: { uri } }));
    assert.equal(result.verdict, "violated");
    assert.match(statusFromResult(result).text, /^\$\(error\) seecer: \d+ violations?$/);

    // The plan's error at go-home's (step-forward), line 12 (0-based 11).
    const planError = () => (s.diagnostics.get(uri) ?? []).find((d) => d.severity === 1 && d.range.start.line === 11 && /walked into a pit/.test(d.message));
    if (!planError()) await within(STEP_MS, "diagnostics", new Promise((resolve) => (s.onDiagnostics = () => planError() && resolve())));
    const d = planError();
    assert.equal(typeof d.data?.violation, "number");
    const mine = s.statuses.filter((st) => st.uri === uri);
    assert.ok(mine.some((st) => st.state === "violated"), JSON.stringify(s.statuses));
    assert.match(statusFromNotification(mine[mine.length - 1]).text, /violation/);

    const cx = await within(STEP_MS, "showCounterexample", s.conn.sendRequest("workspace/executeCommand", {
      command: "seecer.showCounterexample",
      arguments: [{ uri: d.data.uri ?? uri, violation: d.data.violation }],
    }));
    if (process.env.SEECER_RECORD) fs.writeFileSync(process.env.SEECER_RECORD, JSON.stringify(cx, null, 1) + "\n");
    assert.equal(cx.kind, "wumpus");
    assert.equal(cx.wumpus.size, 4);
    const html = renderCounterexample(cx, { nonce: "n", cspSource: "x" });
    assert.equal((html.match(/<rect class="room"/g) || []).length, 16);
    assert.match(html, /<g class="wumpus"><title>Wumpus \(\d,\d\)<\/title>/);
    assert.equal((html.match(/<g class="pit">/g) || []).length, 1);
    assert.ok(cx.trace.length > 0);
    assert.equal((html.match(/<li data-step=/g) || []).length, cx.trace.length);
    assert.match(cx.text, /\+----\+----\+----\+----\+/);
    await s.close();
  } catch (e) {
    e.message += `\nserver stderr:\n${s.stderr.slice(-4000)}`;
    throw e;
  } finally {
    if (s.proc.exitCode === null) s.proc.kill();
    fs.rmSync(dir, { recursive: true, force: true });
  }
});
