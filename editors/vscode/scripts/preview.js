#!/usr/bin/env node
// Writes the counterexample webview page as a standalone HTML file (for screenshots and a look
// in a browser): node scripts/preview.js RESULT.json OUT.html [dark|light] [STEP]
const fs = require("node:fs");
const { renderCounterexample } = require("../out/world.js");

const [input = `${__dirname}/../test/fixtures/counterexample.json`, out = "counterexample.html", theme = "dark", step] = process.argv.slice(2);
if (theme !== "dark" && theme !== "light") {
  console.error(`theme must be dark or light, not ${theme}`);
  process.exit(2);
}
let result = JSON.parse(fs.readFileSync(input, "utf8"));
if (result && result.result !== undefined && result.jsonrpc) result = result.result; // a recorded response
let html = renderCounterexample(result, { nonce: "preview", standalone: theme });
if (step !== undefined) html = html.replace(/(<input type="range" id="step" [^>]*value=")\d+"/, `$1${Number(step)}"`);
fs.writeFileSync(out, html);
console.log(`wrote ${out}`);
