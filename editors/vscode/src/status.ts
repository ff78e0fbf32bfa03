/**
 * The status bar's text for the active plan, from the server's `seecer/status` notification or
 * a `seecer/verificationResult` answer (lsp-contract.md). No `vscode` import: unit-tested.
 */

/** `seecer/status` (server → client). */
export interface StatusNotification {
  uri: string;
  version?: number;
  state: "verifying" | "verified" | "violated" | "incomplete" | "stale" | "error" | "off";
  paths?: number;
  violations?: number;
  message?: string;
}

/** `seecer/verificationResult` (the fields the status bar uses). */
export interface VerificationResult {
  uri: string;
  version?: number;
  verdict: "verified" | "violated" | "unknown" | "error" | "off";
  paths?: number;
  timeMs?: number;
  reused?: boolean;
  vacuous?: boolean;
  reason?: string | null;
  violations?: unknown[];
}

/** What the status bar item shows: `text` may hold `$(icon)` codicons. */
export interface StatusView {
  text: string;
  tooltip: string;
  /** A theme colour id for the item's background, for states that need attention. */
  background?: "statusBarItem.errorBackground" | "statusBarItem.warningBackground";
}

function plural(n: number, word: string): string {
  return `${n} ${word}${n === 1 ? "" : "s"}`;
}

/** The view of a `seecer/status` notification. */
export function statusFromNotification(s: StatusNotification): StatusView {
  const paths = typeof s.paths === "number" ? s.paths : undefined;
  const message = s.message ?? "";
  switch (s.state) {
    case "verifying":
      return {
        text: `$(sync~spin) seecer: verifying${paths !== undefined ? ` (${plural(paths, "path")})` : ""}`,
        tooltip: message || "Verifying the plan",
      };
    case "verified":
      return {
        text: "$(check) seecer: verified",
        tooltip: message || `Verified${paths !== undefined ? `: ${plural(paths, "path")}` : ""}`,
      };
    case "violated": {
      const n = typeof s.violations === "number" ? s.violations : 1;
      return {
        text: `$(error) seecer: ${plural(n, "violation")}`,
        tooltip: message || "Violated: run 'seecer: Show counterexample world' at a diagnostic",
        background: "statusBarItem.errorBackground",
      };
    }
    case "incomplete":
      return {
        text: "$(warning) seecer: incomplete",
        tooltip: message || `Verification incomplete (a bound was hit)${paths !== undefined ? `, ${plural(paths, "path")} explored` : ""}`,
        background: "statusBarItem.warningBackground",
      };
    case "stale":
      return { text: "$(history) seecer: stale", tooltip: message || "The result is for an older version of the plan" };
    case "error":
      return {
        text: "$(circle-slash) seecer: error",
        tooltip: message || "The plan does not compile",
        background: "statusBarItem.errorBackground",
      };
    case "off":
      return { text: "$(circle-outline) seecer: off", tooltip: message || "Verification is off (seecer.verify)" };
    default:
      return { text: "seecer", tooltip: message };
  }
}

/** The view of a `seecer/verificationResult`, as the matching notification's view. */
export function statusFromResult(r: VerificationResult): StatusView {
  const n = Array.isArray(r.violations) ? r.violations.length : 0;
  const state: StatusNotification["state"] =
    r.verdict === "unknown" ? "incomplete" : r.verdict === "violated" ? "violated" : r.verdict;
  const view = statusFromNotification({ uri: r.uri, state, paths: r.paths, violations: n });
  const time = typeof r.timeMs === "number" ? `, ${Math.round(r.timeMs)} ms` : "";
  const paths = typeof r.paths === "number" ? plural(r.paths, "path") : "";
  const extra = [
    r.verdict === "unknown" && r.reason ? `bound: ${r.reason}` : "",
    r.vacuous ? "vacuous: every path was pruned by an assume" : "",
    r.reused ? "reused from the last run" : "",
  ].filter((s) => s !== "");
  const label: Record<VerificationResult["verdict"], string> = {
    verified: "Verified",
    violated: `Violated (${plural(n, "violation")})`,
    unknown: "Verification incomplete",
    error: "The plan does not compile",
    off: "Verification is off",
  };
  view.tooltip = `${label[r.verdict] ?? r.verdict}${paths ? `: ${paths}` : ""}${time}${extra.length ? ` (${extra.join("; ")})` : ""}`;
  if (r.vacuous && r.verdict === "verified") {
    view.text = "$(warning) seecer: verified (vacuous)";
    view.background = "statusBarItem.warningBackground";
  }
  return view;
}
