/**
 * The counterexample world as a webview page, from a `seecer.showCounterexample` result
 * (lsp-contract.md "Commands"). A pure function of the result: no `vscode` import, so it is
 * unit-tested and screenshotted outside VS Code (test/world.test.js, scripts/preview.js).
 *
 * The page is static HTML for the last step plus a small script (run under the page's nonce)
 * that moves the agent and shows the path up to the step the slider selects.
 */

export type Point = [number, number];

export interface TraceStep {
  step: number;
  action: string;
  args?: unknown[];
  result?: string | null;
  text: string;
  position?: Point | null;
  heading?: string | null;
}

export interface WumpusWorld {
  size: number;
  wumpus: Point;
  gold: Point;
  pits: Point[];
  entrance?: Point;
  path?: Point[];
}

export interface Counterexample {
  text?: string;
  world?: Record<string, unknown>;
  state?: Record<string, unknown>;
  trace?: TraceStep[];
  kind?: "wumpus" | "generic";
  wumpus?: WumpusWorld;
  violation?: {
    kind?: string;
    message?: string;
    uri?: string;
    range?: { start: { line: number; character: number }; end?: { line: number; character: number } };
  };
}

export interface RenderOptions {
  /** The webview's `cspSource` (VS Code); omitted for a standalone page. */
  cspSource?: string;
  /** The nonce of the page's script and style. */
  nonce: string;
  /**
   * For a page outside VS Code (preview, screenshots): the body class VS Code would set and the
   * theme colours it would define as `--vscode-*` variables.
   */
  standalone?: "dark" | "light";
}

/** HTML-escapes text for element content and attribute values. */
export function escapeHtml(s: unknown): string {
  return String(s)
    .replace(/&/g, "&amp;")
    .replace(/</g, "&lt;")
    .replace(/>/g, "&gt;")
    .replace(/"/g, "&quot;")
    .replace(/'/g, "&#39;");
}

/** JSON that is safe inside a `<script>` element. */
function scriptJson(v: unknown): string {
  return JSON.stringify(v).replace(/</g, "\\u003c").replace(/>/g, "\\u003e").replace(/&/g, "\\u0026");
}

function isPoint(p: unknown): p is Point {
  return Array.isArray(p) && p.length === 2 && p.every((c) => typeof c === "number" && Number.isFinite(c));
}

/** The agent before step 1 and after each step: position and heading (null when unknown). */
export function agentSteps(cx: Counterexample): { position: Point | null; heading: string | null }[] {
  const trace = cx.trace ?? [];
  const start: Point | null = cx.kind === "wumpus" ? (isPoint(cx.wumpus?.entrance) ? cx.wumpus!.entrance! : [0, 0]) : null;
  const out: { position: Point | null; heading: string | null }[] = [{ position: start, heading: null }];
  for (const t of trace) {
    const prev = out[out.length - 1];
    out.push({
      position: isPoint(t.position) ? t.position : prev.position,
      heading: typeof t.heading === "string" ? t.heading : prev.heading,
    });
  }
  return out;
}

const CELL = 56;
const PAD = 28;

/** SVG coordinates of a room's centre; (0, 0) is the south-west corner. */
function centre(size: number, [x, y]: Point): [number, number] {
  return [PAD + x * CELL + CELL / 2, PAD + (size - 1 - y) * CELL + CELL / 2];
}

const ARROW: Record<string, number> = { north: 0, east: 90, south: 180, west: 270 };

function gridSvg(cx: Counterexample, steps: { position: Point | null; heading: string | null }[]): string {
  const w = cx.wumpus!;
  const size = Math.max(1, Math.min(64, Math.floor(w.size)));
  const dim = PAD + size * CELL + 4;
  const parts: string[] = [];
  parts.push(
    `<svg class="grid" role="img" aria-label="Wumpus World ${size}×${size}" viewBox="0 0 ${dim} ${dim + 22}" width="${dim}" height="${dim + 22}" xmlns="http://www.w3.org/2000/svg">`,
  );
  for (let y = 0; y < size; y++) {
    for (let x = 0; x < size; x++) {
      const [cxp, cyp] = centre(size, [x, y]);
      parts.push(`<rect class="room" x="${cxp - CELL / 2}" y="${cyp - CELL / 2}" width="${CELL}" height="${CELL}"/>`);
    }
  }
  for (let i = 0; i < size; i++) {
    const [xc] = centre(size, [i, 0]);
    const [, yc] = centre(size, [0, i]);
    parts.push(`<text class="axis" x="${xc}" y="${PAD + size * CELL + 16}">${i}</text>`);
    parts.push(`<text class="axis" x="${PAD / 2}" y="${yc + 4}">${i}</text>`);
  }
  const entrance: Point = isPoint(w.entrance) ? w.entrance : [0, 0];
  const mark = (p: Point, cls: string, label: string, title: string, dx: number, dy: number) => {
    const [x, y] = centre(size, p);
    parts.push(
      `<g class="${cls}"><title>${escapeHtml(title)} (${p[0]},${p[1]})</title><text class="mark" x="${x + dx}" y="${y + dy}">${label}</text></g>`,
    );
  };
  {
    const [x, y] = centre(size, entrance);
    parts.push(
      `<g class="entrance"><title>entrance (${entrance[0]},${entrance[1]})</title><rect x="${x - CELL / 2 + 3}" y="${y - CELL / 2 + 3}" width="${CELL - 6}" height="${CELL - 6}" rx="4"/></g>`,
    );
  }
  for (const p of (w.pits ?? []).filter(isPoint)) {
    const [x, y] = centre(size, p);
    parts.push(`<g class="pit"><title>pit (${p[0]},${p[1]})</title><circle cx="${x}" cy="${y}" r="${CELL / 2 - 9}"/></g>`);
  }
  if (isPoint(w.wumpus)) mark(w.wumpus, "wumpus", "W", "Wumpus", -12, -8);
  if (isPoint(w.gold)) mark(w.gold, "gold", "G", "gold", 12, -8);

  // The agent's path: one segment per step that moved it, shown up to the selected step.
  const known = steps.some((s, i) => i > 0 && s.position !== null);
  if (known) {
    for (let i = 1; i < steps.length; i++) {
      const a = steps[i - 1].position;
      const b = steps[i].position;
      if (!a || !b || (a[0] === b[0] && a[1] === b[1])) continue;
      const [x1, y1] = centre(size, a);
      const [x2, y2] = centre(size, b);
      parts.push(`<line class="path" data-step="${i}" x1="${x1}" y1="${y1}" x2="${x2}" y2="${y2}"/>`);
    }
  } else if (Array.isArray(w.path)) {
    const pts = w.path.filter(isPoint).map((p) => centre(size, p).join(","));
    if (pts.length > 1) parts.push(`<polyline class="path" points="${pts.join(" ")}"/>`);
  }
  const last = steps[steps.length - 1];
  const at = last.position ?? (Array.isArray(w.path) && w.path.length ? w.path[w.path.length - 1] : entrance);
  const [ax, ay] = centre(size, isPoint(at) ? at : entrance);
  const rot = last.heading && last.heading in ARROW ? ARROW[last.heading] : null;
  parts.push(
    `<g id="agent" class="agent" transform="translate(${ax} ${ay})"><title>the agent</title><circle r="11"/>` +
      `<path id="agent-heading" d="M0,-19 L6,-10 L-6,-10 Z" transform="rotate(${rot ?? 0})"${rot === null ? ' visibility="hidden"' : ""}/></g>`,
  );
  parts.push("</svg>");
  return parts.join("");
}

function valueTable(caption: string, rows: Record<string, unknown> | undefined, id: string): string {
  const entries = Object.entries(rows ?? {});
  if (entries.length === 0) return "";
  const body = entries
    .map(([k, v]) => `<tr><th scope="row">${escapeHtml(k)}</th><td><code>${escapeHtml(typeof v === "string" ? v : JSON.stringify(v))}</code></td></tr>`)
    .join("");
  return `<table class="values" id="${id}"><caption>${escapeHtml(caption)}</caption>${body}</table>`;
}

function traceList(trace: TraceStep[]): string {
  if (trace.length === 0) return `<p class="empty">No actions on the violating path.</p>`;
  const items = trace
    .map((t, i) => `<li data-step="${i + 1}"><span class="n">${i + 1}</span> ${escapeHtml(t.text ?? t.action)}</li>`)
    .join("");
  return `<ol class="trace" id="trace">${items}</ol>`;
}

function location(cx: Counterexample): string {
  const v = cx.violation;
  if (!v) return "";
  const file = typeof v.uri === "string" ? decodeURIComponent(v.uri.replace(/^file:\/\//, "")).split("/").pop() : "";
  const line = v.range ? `:${v.range.start.line + 1}:${v.range.start.character + 1}` : "";
  return `${file ?? ""}${line}`;
}

const THEMES: Record<"dark" | "light", Record<string, string>> = {
  dark: {
    "--vscode-editor-background": "#1e1e1e",
    "--vscode-editor-foreground": "#d4d4d4",
    "--vscode-font-family": "system-ui, -apple-system, 'Segoe UI', Ubuntu, sans-serif",
    "--vscode-editor-font-family": "'DejaVu Sans Mono', Menlo, Consolas, monospace",
    "--vscode-font-size": "13px",
    "--vscode-descriptionForeground": "#a0a0a0",
    "--vscode-panel-border": "#3c3c3c",
    "--vscode-list-activeSelectionBackground": "#04395e",
    "--vscode-textLink-foreground": "#3794ff",
    "--vscode-errorForeground": "#f48771",
    "--vscode-charts-red": "#f14c4c",
    "--vscode-charts-yellow": "#cca700",
    "--vscode-charts-blue": "#3794ff",
    "--vscode-charts-green": "#89d185",
    "--vscode-charts-purple": "#b180d7",
  },
  light: {
    "--vscode-editor-background": "#ffffff",
    "--vscode-editor-foreground": "#1f1f1f",
    "--vscode-font-family": "system-ui, -apple-system, 'Segoe UI', Ubuntu, sans-serif",
    "--vscode-editor-font-family": "'DejaVu Sans Mono', Menlo, Consolas, monospace",
    "--vscode-font-size": "13px",
    "--vscode-descriptionForeground": "#717171",
    "--vscode-panel-border": "#d4d4d4",
    "--vscode-list-activeSelectionBackground": "#cce6ff",
    "--vscode-textLink-foreground": "#006ab1",
    "--vscode-errorForeground": "#a1260d",
    "--vscode-charts-red": "#e51400",
    "--vscode-charts-yellow": "#bf8803",
    "--vscode-charts-blue": "#1a85ff",
    "--vscode-charts-green": "#388a34",
    "--vscode-charts-purple": "#652d90",
  },
};

const STYLE = `
body { background: var(--vscode-editor-background); color: var(--vscode-editor-foreground);
  font-family: var(--vscode-font-family); font-size: var(--vscode-font-size); margin: 0; padding: 16px 20px; }
h1 { font-size: 1.25em; margin: 0 0 4px; }
h1 .kind { color: var(--vscode-errorForeground); font-family: var(--vscode-editor-font-family); }
.where { color: var(--vscode-descriptionForeground); margin: 0 0 14px; font-family: var(--vscode-editor-font-family); }
.layout { display: flex; gap: 24px; align-items: flex-start; flex-wrap: wrap; }
.grid .room { fill: none; stroke: var(--vscode-panel-border); stroke-width: 1.5; }
.grid .axis { fill: var(--vscode-descriptionForeground); font-size: 11px; text-anchor: middle; font-family: var(--vscode-editor-font-family); }
.grid .mark { font-weight: 700; font-size: 17px; text-anchor: middle; font-family: var(--vscode-editor-font-family); }
.grid .wumpus .mark { fill: var(--vscode-charts-red); }
.grid .gold .mark { fill: var(--vscode-charts-yellow); }
.grid .pit circle { fill: var(--vscode-editor-foreground); opacity: 0.22; stroke: var(--vscode-editor-foreground); stroke-dasharray: 3 3; }
.grid .entrance rect { fill: var(--vscode-charts-green); opacity: 0.16; stroke: var(--vscode-charts-green); }
.grid .path { stroke: var(--vscode-charts-blue); stroke-width: 4; stroke-linecap: round; fill: none; opacity: 0.75; }
.grid .agent circle { fill: var(--vscode-charts-purple); }
.grid .agent path { fill: var(--vscode-charts-purple); }
.legend { color: var(--vscode-descriptionForeground); font-size: 0.9em; margin: 6px 0 0; max-width: 360px; }
.legend b.w { color: var(--vscode-charts-red); } .legend b.g { color: var(--vscode-charts-yellow); }
.legend b.p { opacity: 0.7; } .legend b.a { color: var(--vscode-charts-purple); } .legend b.e { color: var(--vscode-charts-green); }
.legend b.t { color: var(--vscode-charts-blue); }
.stepper { margin: 12px 0 4px; display: flex; gap: 10px; align-items: center; }
.stepper input { flex: 1; min-width: 180px; accent-color: var(--vscode-charts-blue); }
#step-label { font-family: var(--vscode-editor-font-family); min-width: 16em; }
table.values { border-collapse: collapse; margin: 0 0 14px; font-size: 0.95em; }
table.values caption { text-align: left; font-weight: 600; padding-bottom: 4px; }
table.values th, table.values td { text-align: left; padding: 2px 12px 2px 0; border-bottom: 1px solid var(--vscode-panel-border); }
table.values th { font-weight: normal; color: var(--vscode-descriptionForeground); font-family: var(--vscode-editor-font-family); }
code { font-family: var(--vscode-editor-font-family); }
ol.trace { list-style: none; padding: 0; margin: 0; max-height: 420px; overflow-y: auto; font-family: var(--vscode-editor-font-family); min-width: 16em; }
ol.trace li { padding: 1px 6px; border-radius: 3px; }
ol.trace li .n { display: inline-block; width: 2.5em; color: var(--vscode-descriptionForeground); text-align: right; margin-right: 6px; }
ol.trace li.future { opacity: 0.4; }
ol.trace li.current { background: var(--vscode-list-activeSelectionBackground); }
h2 { font-size: 1.05em; margin: 0 0 6px; }
`;

const SCRIPT = `
(function () {
  var data = JSON.parse(document.getElementById("seecer-data").textContent);
  var slider = document.getElementById("step");
  var label = document.getElementById("step-label");
  var agent = document.getElementById("agent");
  var heading = document.getElementById("agent-heading");
  var arrow = { north: 0, east: 90, south: 180, west: 270 };
  function show(k) {
    var s = data.steps[k];
    label.textContent = k === 0 ? "start" : "step " + k + "/" + (data.steps.length - 1) + ": " + data.texts[k - 1];
    document.querySelectorAll("[data-step]").forEach(function (el) {
      var n = Number(el.getAttribute("data-step"));
      if (el.tagName.toLowerCase() === "li") {
        el.classList.toggle("future", n > k);
        el.classList.toggle("current", n === k);
      } else {
        el.setAttribute("visibility", n <= k ? "visible" : "hidden");
      }
    });
    if (agent && s.position) {
      agent.setAttribute("transform", "translate(" + data.centres[k][0] + " " + data.centres[k][1] + ")");
    }
    if (heading) {
      if (s.heading && s.heading in arrow) {
        heading.setAttribute("transform", "rotate(" + arrow[s.heading] + ")");
        heading.setAttribute("visibility", "visible");
      } else {
        heading.setAttribute("visibility", "hidden");
      }
    }
    var cur = document.querySelector("ol.trace li.current");
    if (cur && cur.scrollIntoView) cur.scrollIntoView({ block: "nearest" });
  }
  if (slider) {
    slider.addEventListener("input", function () { show(Number(slider.value)); });
    show(Number(slider.value));
  }
})();
`;

/** The webview page of a counterexample. */
export function renderCounterexample(cx: Counterexample, opts: RenderOptions): string {
  const nonce = escapeHtml(opts.nonce);
  const trace = Array.isArray(cx.trace) ? cx.trace : [];
  const steps = agentSteps(cx);
  const wumpus = cx.kind === "wumpus" && cx.wumpus && Number.isFinite(cx.wumpus.size) && cx.wumpus.size > 0;
  const size = wumpus ? Math.max(1, Math.min(64, Math.floor(cx.wumpus!.size))) : 0;
  const centres = steps.map((s) => (wumpus && s.position ? centre(size, s.position) : null));
  const csp = [
    "default-src 'none'",
    `img-src ${opts.cspSource ?? "'self'"} data:`,
    `style-src 'nonce-${nonce}'`,
    `script-src 'nonce-${nonce}'`,
  ].join("; ");
  const themeVars = opts.standalone
    ? `:root { ${Object.entries(THEMES[opts.standalone]).map(([k, v]) => `${k}: ${v};`).join(" ")} }`
    : "";
  const bodyClass = opts.standalone ? ` class="vscode-${opts.standalone}"` : "";
  const v = cx.violation ?? {};
  const title = `${escapeHtml(v.message ?? "counterexample")}`;
  const stepper =
    trace.length > 0
      ? `<div class="stepper"><label for="step">Step</label><input type="range" id="step" min="0" max="${trace.length}" value="${trace.length}"/><span id="step-label">step ${trace.length}/${trace.length}: ${escapeHtml(trace[trace.length - 1].text ?? trace[trace.length - 1].action)}</span></div>`
      : "";
  const legend = wumpus
    ? `<p class="legend"><b class="w">W</b> Wumpus · <b class="g">G</b> gold · <b class="p">●</b> pit · <b class="e">▢</b> entrance · <b class="t">━</b> the agent's path · <b class="a">▲</b> the agent, facing its heading</p>`
    : "";
  const left = wumpus
    ? `<div class="world">${gridSvg(cx, steps)}${legend}${stepper}</div>`
    : `<div class="world">${valueTable("Counterexample: symbol values", cx.world, "world")}${stepper}</div>`;
  const right =
    `<div class="details">` +
    (wumpus ? valueTable("Counterexample: symbol values", cx.world, "world") : "") +
    valueTable("Environment state at the violation", cx.state, "state") +
    `</div>`;
  const traceCol = `<div class="actions"><h2>Actions on the violating path</h2>${traceList(trace)}</div>`;
  return `<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8"/>
<meta http-equiv="Content-Security-Policy" content="${csp}"/>
<meta name="viewport" content="width=device-width, initial-scale=1"/>
<title>seecer counterexample</title>
<style nonce="${nonce}">${themeVars}${STYLE}</style>
</head>
<body${bodyClass}>
<h1><span class="kind">${escapeHtml(v.kind ?? "violation")}</span>: ${title}</h1>
<p class="where">${escapeHtml(location(cx))}</p>
<div class="layout">${left}${traceCol}${right}</div>
<script type="application/json" id="seecer-data">${scriptJson({ steps, centres, texts: trace.map((t) => t.text ?? t.action) })}</script>
<script nonce="${nonce}">${SCRIPT}</script>
</body>
</html>
`;
}
