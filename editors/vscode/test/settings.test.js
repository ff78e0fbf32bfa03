// Settings → server options (src/settings.ts), run on the compiled out/.
const test = require("node:test");
const assert = require("node:assert/strict");
const { serverSettings, initializationOptions, locateServer, serverArgs } = require("../out/settings.js");

test("defaults mirror the server's", () => {
  assert.deepEqual(serverSettings({}), { timeoutSeconds: 10, set: {}, verify: "onChange" });
});

test("every setting is passed through", () => {
  const s = serverSettings({ maxPaths: 500, timeoutSeconds: 2.5, set: { "world-size": "4", "pit-count": 1 }, verify: "onSave" });
  assert.deepEqual(s, { maxPaths: 500, timeoutSeconds: 2.5, set: { "world-size": "4", "pit-count": "1" }, verify: "onSave" });
  assert.deepEqual(initializationOptions({ verify: "off" }), { seecer: { timeoutSeconds: 10, set: {}, verify: "off" } });
});

test("invalid values fall back to the defaults", () => {
  const s = serverSettings({ maxPaths: -3, timeoutSeconds: "soon", set: ["world-size=4"], verify: "always" });
  assert.deepEqual(s, { timeoutSeconds: 10, set: {}, verify: "onChange" });
  assert.equal(serverSettings({ maxPaths: 1.5 }).maxPaths, undefined);
  assert.equal(serverSettings({ maxPaths: null }).maxPaths, undefined);
  assert.equal(serverSettings({ timeoutSeconds: Infinity }).timeoutSeconds, 10);
});

test("set: *earmuffs* are dropped, objects and empty names ignored", () => {
  const s = serverSettings({ set: { "*world-size*": 5, "": "1", deep: { a: 1 }, none: null, flag: true } });
  assert.deepEqual(s.set, { "world-size": "5", flag: "t" });
  assert.equal(serverSettings({ set: { off: false } }).set.off, "nil");
  assert.equal(serverSettings({ timeoutSeconds: 0 }).timeoutSeconds, 10, "the server ignores 0");
});

test("server: the setting wins, relative to the workspace", () => {
  const seen = [];
  const isExecutable = (f) => (seen.push(f), f === "/ws/bin/my-lsp");
  assert.equal(locateServer({ serverPath: "bin/my-lsp", workspaceFolders: ["/ws"], envPath: "/usr/bin", isExecutable, platform: "linux" }), "/ws/bin/my-lsp");
  // A setting that names no executable is an error, not a silent fallback to PATH.
  assert.equal(locateServer({ serverPath: "/nope", workspaceFolders: ["/ws"], envPath: "/usr/bin", isExecutable: () => false, platform: "linux" }), undefined);
});

test("server: the workspace's target/release before PATH", () => {
  const have = new Set(["/ws2/target/release/seecer-lsp", "/usr/local/bin/seecer-lsp"]);
  const isExecutable = (f) => have.has(f);
  const opts = { workspaceFolders: ["/ws1", "/ws2"], envPath: "/usr/bin::/usr/local/bin", isExecutable, platform: "linux" };
  assert.equal(locateServer(opts), "/ws2/target/release/seecer-lsp");
  assert.equal(locateServer({ ...opts, workspaceFolders: [] }), "/usr/local/bin/seecer-lsp");
  assert.equal(locateServer({ ...opts, workspaceFolders: [], envPath: "/usr/bin" }), undefined);
  assert.equal(locateServer({ workspaceFolders: ["C:\\ws"], envPath: "", isExecutable: (f) => f === "C:\\ws\\target\\release\\seecer-lsp.exe", platform: "win32" }), "C:\\ws\\target\\release\\seecer-lsp.exe");
});

test("server: the real file system (an executable file, not a directory)", () => {
  const fs = require("node:fs");
  const os = require("node:os");
  const path = require("node:path");
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "seecer-vscode-"));
  fs.mkdirSync(path.join(dir, "target", "release"), { recursive: true });
  const bin = path.join(dir, "target", "release", "seecer-lsp");
  fs.mkdirSync(bin); // a directory of that name is not the server
  assert.equal(locateServer({ workspaceFolders: [dir], envPath: "" }), undefined);
  fs.rmdirSync(bin);
  fs.writeFileSync(bin, "#!/bin/sh\n", { mode: 0o644 });
  assert.equal(locateServer({ workspaceFolders: [dir], envPath: "" }), undefined, "not executable");
  fs.chmodSync(bin, 0o755);
  assert.equal(locateServer({ workspaceFolders: [dir], envPath: "" }), bin);
  fs.rmSync(dir, { recursive: true });
});

test("server arguments", () => {
  assert.deepEqual(serverArgs(), ["--stdio"]);
  assert.deepEqual(serverArgs("/tmp/l.log"), ["--stdio", "--log-file", "/tmp/l.log"]);
});
