/**
 * The extension's settings and how they become the server's options. No `vscode` import, so
 * the mapping is unit-tested with `node --test` (see test/settings.test.js).
 */
import * as fs from "fs";
import * as path from "path";

/** The `seecer.*` settings as VS Code stores them (any may be missing or mistyped). */
export interface RawSettings {
  serverPath?: unknown;
  maxPaths?: unknown;
  timeoutSeconds?: unknown;
  set?: unknown;
  verify?: unknown;
}

/** The server's settings (lsp-contract.md "Settings"). */
export interface ServerSettings {
  maxPaths?: number;
  timeoutSeconds: number;
  set: Record<string, string>;
  verify: "onChange" | "onSave" | "off";
}

const VERIFY_MODES = ["onChange", "onSave", "off"] as const;

/**
 * The settings the server gets: invalid values fall back to the defaults instead of being sent
 * (the server would reject them, and a typo in settings.json must not stop verification).
 * `set` values are stringified (booleans as `t`/`nil`), as `--set NAME=VALUE` takes text.
 */
export function serverSettings(raw: RawSettings): ServerSettings {
  const out: ServerSettings = { timeoutSeconds: 10, set: {}, verify: "onChange" };
  if (typeof raw.maxPaths === "number" && Number.isInteger(raw.maxPaths) && raw.maxPaths > 0) {
    out.maxPaths = raw.maxPaths;
  }
  if (typeof raw.timeoutSeconds === "number" && Number.isFinite(raw.timeoutSeconds) && raw.timeoutSeconds > 0) {
    out.timeoutSeconds = raw.timeoutSeconds;
  }
  if (raw.set !== null && typeof raw.set === "object" && !Array.isArray(raw.set)) {
    for (const [name, value] of Object.entries(raw.set as Record<string, unknown>)) {
      const bare = name.replace(/^\*(.*)\*$/, "$1");
      if (bare === "" || value === null || value === undefined || typeof value === "object") continue;
      // A Lisp boolean, as the server reads JSON booleans.
      out.set[bare] = typeof value === "boolean" ? (value ? "t" : "nil") : String(value);
    }
  }
  if (typeof raw.verify === "string" && (VERIFY_MODES as readonly string[]).includes(raw.verify)) {
    out.verify = raw.verify as ServerSettings["verify"];
  }
  return out;
}

/** `initializationOptions` and `workspace/didChangeConfiguration` settings: `{"seecer": {...}}`. */
export function initializationOptions(raw: RawSettings): { seecer: ServerSettings } {
  return { seecer: serverSettings(raw) };
}

/** The binary's name on this platform. */
export function binaryName(platform: string = process.platform): string {
  return platform === "win32" ? "seecer-lsp.exe" : "seecer-lsp";
}

/** Where to look for the server, and what can answer "is this an executable file". */
export interface Locate {
  serverPath?: unknown;
  workspaceFolders: string[];
  envPath: string;
  platform?: string;
  isExecutable?: (file: string) => boolean;
}

function defaultIsExecutable(file: string): boolean {
  try {
    fs.accessSync(file, fs.constants.X_OK);
    return fs.statSync(file).isFile();
  } catch {
    return false;
  }
}

/**
 * The server binary: the `seecer.serverPath` setting when set (relative to the first workspace
 * folder), else `target/release/seecer-lsp` of a workspace folder (a checkout of seecer), else
 * `seecer-lsp` on PATH. Undefined when none exists, so the caller can say where it looked.
 */
export function locateServer(opts: Locate): string | undefined {
  const isExec = opts.isExecutable ?? defaultIsExecutable;
  const platform = opts.platform ?? process.platform;
  const name = binaryName(platform);
  const join = platform === "win32" ? path.win32.join : path.posix.join;
  if (typeof opts.serverPath === "string" && opts.serverPath.trim() !== "") {
    const p = opts.serverPath.trim();
    const abs = path.isAbsolute(p) || opts.workspaceFolders.length === 0 ? p : join(opts.workspaceFolders[0], p);
    return isExec(abs) ? abs : undefined;
  }
  for (const folder of opts.workspaceFolders) {
    const candidate = join(folder, "target", "release", name);
    if (isExec(candidate)) return candidate;
  }
  const sep = platform === "win32" ? ";" : ":";
  for (const dir of opts.envPath.split(sep)) {
    if (dir === "") continue;
    const candidate = join(dir, name);
    if (isExec(candidate)) return candidate;
  }
  return undefined;
}

/** The server's command line. */
export function serverArgs(logFile?: string): string[] {
  return logFile ? ["--stdio", "--log-file", logFile] : ["--stdio"];
}
