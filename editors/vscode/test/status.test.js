// Status bar text from seecer/status and seecer/verificationResult (src/status.ts).
const test = require("node:test");
const assert = require("node:assert/strict");
const { statusFromNotification, statusFromResult } = require("../out/status.js");

const uri = "file:///w/slalom.lisp";

test("notification states", () => {
  assert.equal(statusFromNotification({ uri, state: "verifying", paths: 120 }).text, "$(sync~spin) seecer: verifying (120 paths)");
  assert.equal(statusFromNotification({ uri, state: "verifying", paths: 1 }).text, "$(sync~spin) seecer: verifying (1 path)");
  assert.equal(statusFromNotification({ uri, state: "verifying" }).text, "$(sync~spin) seecer: verifying");
  assert.equal(statusFromNotification({ uri, state: "verified", paths: 9 }).text, "$(check) seecer: verified");
  const v = statusFromNotification({ uri, state: "violated", violations: 2 });
  assert.equal(v.text, "$(error) seecer: 2 violations");
  assert.equal(v.background, "statusBarItem.errorBackground");
  assert.equal(statusFromNotification({ uri, state: "violated", violations: 1 }).text, "$(error) seecer: 1 violation");
  assert.equal(statusFromNotification({ uri, state: "incomplete", paths: 7 }).text, "$(warning) seecer: incomplete");
  assert.equal(statusFromNotification({ uri, state: "stale" }).text, "$(history) seecer: stale");
  assert.equal(statusFromNotification({ uri, state: "error" }).text, "$(circle-slash) seecer: error");
  assert.equal(statusFromNotification({ uri, state: "off" }).text, "$(circle-outline) seecer: off");
  assert.equal(statusFromNotification({ uri, state: "verifying", message: "Verifying slalom.lisp: 120 paths" }).tooltip, "Verifying slalom.lisp: 120 paths");
});

test("verification results", () => {
  const violated = statusFromResult({ uri, version: 3, verdict: "violated", paths: 1, timeMs: 26.9, reused: false, vacuous: false, reason: null, violations: [{}, {}, {}] });
  assert.equal(violated.text, "$(error) seecer: 3 violations");
  assert.equal(violated.tooltip, "Violated (3 violations): 1 path, 27 ms");
  const verified = statusFromResult({ uri, verdict: "verified", paths: 7134, timeMs: 1500, violations: [] });
  assert.equal(verified.text, "$(check) seecer: verified");
  assert.equal(verified.tooltip, "Verified: 7134 paths, 1500 ms");
  const unknown = statusFromResult({ uri, verdict: "unknown", paths: 500, reason: "max-paths", violations: [] });
  assert.equal(unknown.text, "$(warning) seecer: incomplete");
  assert.match(unknown.tooltip, /bound: max-paths/);
  const vacuous = statusFromResult({ uri, verdict: "verified", paths: 3, vacuous: true, violations: [] });
  assert.equal(vacuous.text, "$(warning) seecer: verified (vacuous)");
  assert.equal(statusFromResult({ uri, verdict: "off", violations: [] }).text, "$(circle-outline) seecer: off");
  assert.equal(statusFromResult({ uri, verdict: "error" }).text, "$(circle-slash) seecer: error");
});
