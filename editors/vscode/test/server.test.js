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

test("the faulty Slalom plan through seecer-lsp", { skip: present ? false : `no seecer-lsp at ${server}` }, async () => {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "seecer-vscode-"));
  fs.cpSync(path.join(repo, "examples", "wumpus"), path.join(dir, "wumpus"), { recursive: true });
  const planPath = path.join(dir, "wumpus", "slalom-faulty.lisp");
  const uri = pathToFileURL(planPath).href;
  const proc = cp.spawn(server, ["--stdio"], { stdio: ["pipe", "pipe", "pipe"] });
  let stderr = "";
  proc.stderr.on("data", (d) => (stderr += d));
  const conn = rpc.createMessageConnection(new rpc.StreamMessageReader(proc.stdout), new rpc.StreamMessageWriter(proc.stdin));
  const diagnostics = new Map();
  const statuses = [];
  let onDiagnostics = () => {};
  conn.onNotification("textDocument/publishDiagnostics", (p) => {
    diagnostics.set(p.uri, p.diagnostics);
    onDiagnostics();
  });
  conn.onNotification("seecer/status", (s) => statuses.push(s));
  const settings = initializationOptions({ set: { "world-size": "4", "pit-count": "1" } });
  conn.onRequest("workspace/configuration", (p) => p.items.map((i) => (i.section === "seecer" ? settings.seecer : settings)));
  conn.onRequest("window/workDoneProgress/create", () => null);
  conn.onRequest("client/registerCapability", () => null);
  conn.listen();
  try {
    const init = await within(STEP_MS, "initialize", conn.sendRequest("initialize", {
      processId: process.pid,
      rootUri: pathToFileURL(dir).href,
      workspaceFolders: [{ uri: pathToFileURL(dir).href, name: "wumpus" }],
      capabilities: { textDocument: { publishDiagnostics: { relatedInformation: true } }, window: { workDoneProgress: false } },
      initializationOptions: settings,
    }));
    const commands = init.capabilities.executeCommandProvider?.commands ?? [];
    assert.ok(commands.includes("seecer.showCounterexample"), `commands: ${commands}`);
    conn.sendNotification("initialized", {});
    conn.sendNotification("workspace/didChangeConfiguration", { settings });
    conn.sendNotification("textDocument/didOpen", {
      textDocument: { uri, languageId: "commonlisp", version: 1, text: fs.readFileSync(planPath, "utf8") },
    });

    const result = await within(STEP_MS, "verificationResult", conn.sendRequest("seecer/verificationResult", { textDocument: { uri } }));
    assert.equal(result.verdict, "violated");
    assert.match(statusFromResult(result).text, /^\$\(error\) seecer: \d+ violations?$/);

    // The plan's error at go-home's (step-forward), line 12 (0-based 11).
    const planError = () => (diagnostics.get(uri) ?? []).find((d) => d.severity === 1 && d.range.start.line === 11);
    if (!planError()) await within(STEP_MS, "diagnostics", new Promise((resolve) => (onDiagnostics = () => planError() && resolve())));
    const d = planError();
    assert.match(d.message, /walked into a pit/);
    assert.equal(typeof d.data?.violation, "number");
    assert.ok(statuses.some((s) => s.uri === uri && s.state === "violated"), JSON.stringify(statuses));
    assert.match(statusFromNotification(statuses.filter((s) => s.uri === uri).pop()).text, /violation/);

    const cx = await within(STEP_MS, "showCounterexample", conn.sendRequest("workspace/executeCommand", {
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
    assert.equal((html.match(/<li data-step=/g) || []).length, cx.trace.length);
    assert.ok(cx.trace.length > 0);
    assert.match(cx.text, /\+----\+----\+----\+----\+/);

    await within(STEP_MS, "shutdown", conn.sendRequest("shutdown"));
    const exited = new Promise((resolve) => proc.once("exit", resolve));
    await conn.sendNotification("exit");
    await within(10000, "the server to exit", exited);
  } catch (e) {
    e.message += `\nserver stderr:\n${stderr.slice(-4000)}`;
    throw e;
  } finally {
    conn.dispose();
    if (proc.exitCode === null) proc.kill();
    fs.rmSync(dir, { recursive: true, force: true });
  }
});
