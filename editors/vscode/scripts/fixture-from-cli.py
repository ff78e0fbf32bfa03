#!/usr/bin/env python3
"""Builds test/fixtures/counterexample.json, a `seecer.showCounterexample` result in the shape of
notes' lsp-contract, from `seecer verify --json` output (made before seecer-lsp existed):

  seecer verify examples/wumpus/slalom-faulty.lisp --set world-size=4 --set pit-count=1 --json --first \
    | python3 editors/vscode/scripts/fixture-from-cli.py 4 TEXT > editors/vscode/test/fixtures/counterexample.json

Positions and headings are replayed from the trace as src/wumpus.rs does (start (0,0) facing north);
`state` holds only what that replay determines."""
import json, re, sys

size = int(sys.argv[1])
out = json.load(sys.stdin)
v = out["violations"][0]
cex = v["counterexample"]
heads = ["north", "east", "south", "west"]
x, y, facing, arrow, gold = 0, 0, 0, True, False
trace, path = [], [[0, 0]]
for i, line in enumerate(v["trace"], 1):
    m = re.match(r"(\w+)(?: (\S+))?(?: → (.*))?$", line)
    action, arg, result = m.group(1), m.group(2), m.group(3)
    if action == "turn":
        facing = (facing + (1 if arg == "right" else -1)) % 4
    elif action == "walk" and result and result.startswith("("):
        x, y = map(int, result.strip("()").split(","))
        path.append([x, y])
    elif action == "shoot":
        arrow = False
    elif action == "grab" and result == "t":
        gold = True
    trace.append({"step": i, "action": action, "args": [arg] if arg else [], "result": result,
                  "text": line, "position": [x, y], "heading": heads[facing]})
pits = []
for k in range(1, 100):
    if f"pit-{k}-x" not in cex:
        break
    pits.append([cex[f"pit-{k}-x"], cex[f"pit-{k}-y"]])
uri = "file:///work/examples/wumpus/" + v["file"].split("/")[-1]
res = {
    "world": cex,
    "state": {"*agent-x*": str(x), "*agent-y*": str(y), "*facing*": str(facing),
              "*arrow*": "t" if arrow else "nil", "*has-gold*": "t" if gold else "nil"},
    "trace": trace,
    "kind": "wumpus",
    "wumpus": {"size": size, "wumpus": [cex["wumpus-x"], cex["wumpus-y"]], "gold": [cex["gold-x"], cex["gold-y"]],
               "pits": pits, "entrance": [0, 0], "path": path},
    "violation": {"kind": v["kind"], "message": v["message"], "uri": uri,
                  "range": {"start": {"line": v["line"] - 1, "character": v["column"] - 1},
                            "end": {"line": v["line"] - 1, "character": v["column"] - 1}}},
}
if len(sys.argv) > 2:  # the CLI's text (trace and world), cut from its human output
    res = {"text": open(sys.argv[2]).read(), **res}
print(json.dumps(res, indent=1, ensure_ascii=False))
