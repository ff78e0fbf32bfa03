// The contributed TextMate grammar, tokenized by the engine VS Code uses (vscode-textmate with
// the Oniguruma regex library), on a plan of the examples.
const test = require("node:test");
const assert = require("node:assert/strict");
const fs = require("node:fs");
const path = require("node:path");
const oniguruma = require("vscode-oniguruma");
const textmate = require("vscode-textmate");

const grammarPath = path.join(__dirname, "..", "syntaxes", "commonlisp.tmLanguage.json");

async function loadGrammar() {
  const wasm = fs.readFileSync(require.resolve("vscode-oniguruma/release/onig.wasm")).buffer;
  await oniguruma.loadWASM(wasm);
  const registry = new textmate.Registry({
    onigLib: Promise.resolve({
      createOnigScanner: (p) => new oniguruma.OnigScanner(p),
      createOnigString: (s) => new oniguruma.OnigString(s),
    }),
    loadGrammar: async (scope) =>
      scope === "source.commonlisp.seecer" ? textmate.parseRawGrammar(fs.readFileSync(grammarPath, "utf8"), grammarPath) : null,
  });
  return registry.loadGrammar("source.commonlisp.seecer");
}

/** [text, scopes] of each token of `lines`. */
function tokenize(grammar, lines) {
  let stack = textmate.INITIAL;
  const out = [];
  for (const line of lines) {
    const r = grammar.tokenizeLine(line, stack);
    for (const t of r.tokens) out.push([line.slice(t.startIndex, t.endIndex), t.scopes]);
    stack = r.ruleStack;
  }
  return out;
}

function scopeOf(tokens, text) {
  const t = tokens.find(([s]) => s === text);
  assert.ok(t, `no token ${JSON.stringify(text)}`);
  return t[1][t[1].length - 1];
}

test("the grammar tokenizes a plan", async () => {
  const grammar = await loadGrammar();
  const plan = fs.readFileSync(path.join(__dirname, "..", "..", "..", "examples", "wumpus", "slalom-faulty.lisp"), "utf8");
  const tokens = tokenize(grammar, plan.split("\n"));
  assert.equal(scopeOf(tokens, ";;;; slalom-faulty.lisp: the faulty Slalom Plan (paper §IV-A1). It explores as slalom.lisp"), "comment.line.semicolon.commonlisp");
  assert.equal(scopeOf(tokens, "defun"), "storage.type.function.commonlisp");
  assert.equal(scopeOf(tokens, "go-home"), "entity.name.function.commonlisp");
  assert.equal(scopeOf(tokens, "cpl:def-top-level-cram-function"), "storage.type.function.commonlisp");
  assert.equal(scopeOf(tokens, "dolist"), "keyword.control.commonlisp");
  assert.equal(scopeOf(tokens, "load"), "keyword.control.commonlisp");
});

test("strings, keywords, numbers, characters, annotations, block comments", async () => {
  const grammar = await loadGrammar();
  const tokens = tokenize(grammar, [
    '(assert (< x 10) "x is ~a, \\"small\\"")',
    "(perform (a action (type :walk))) #\\Space 'sym -3.5",
    "#| a block",
    "comment |# (sym-int 'n 0 3)",
  ]);
  assert.equal(scopeOf(tokens, "assert"), "keyword.other.annotation.seecer");
  assert.equal(scopeOf(tokens, "10"), "constant.numeric.commonlisp");
  assert.equal(scopeOf(tokens, "~a"), "constant.other.placeholder.commonlisp");
  assert.equal(scopeOf(tokens, '\\"'), "constant.character.escape.commonlisp");
  assert.equal(scopeOf(tokens, ":walk"), "constant.other.keyword.commonlisp");
  assert.equal(scopeOf(tokens, "#\\Space"), "constant.character.commonlisp");
  assert.equal(scopeOf(tokens, "sym"), "constant.other.symbol.commonlisp");
  assert.equal(scopeOf(tokens, "-3.5"), "constant.numeric.commonlisp");
  assert.equal(scopeOf(tokens, "comment "), "comment.block.commonlisp");
  assert.equal(scopeOf(tokens, "sym-int"), "keyword.other.annotation.seecer");
});
