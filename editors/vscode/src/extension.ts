/**
 * The VS Code side of seecer: starts `seecer-lsp --stdio` for Common Lisp files, shows the
 * verification state in the status bar and the counterexample world in a webview. The logic
 * that can be tested without VS Code lives in settings.ts, status.ts and world.ts.
 */
import * as crypto from "crypto";
import * as vscode from "vscode";
import {
  ExecuteCommandRequest,
  LanguageClient,
  LanguageClientOptions,
  ServerOptions,
  State,
} from "vscode-languageclient/node";
import { initializationOptions, locateServer, RawSettings, serverArgs } from "./settings";
import { StatusNotification, statusFromNotification, statusFromResult, StatusView, VerificationResult } from "./status";
import { Counterexample, renderCounterexample } from "./world";

const SHOW_COUNTEREXAMPLE = "seecer.showCounterexample";
const COPY_AS_TEST = "seecer.copyCounterexampleAsTest";

let client: LanguageClient | undefined;
let output: vscode.OutputChannel;
let statusItem: vscode.StatusBarItem;
let panel: vscode.WebviewPanel | undefined;
/** The last state the server reported per document URI. */
const states = new Map<string, StatusView>();

function rawSettings(): RawSettings {
  const c = vscode.workspace.getConfiguration("seecer");
  return {
    serverPath: c.get("serverPath"),
    maxPaths: c.get("maxPaths"),
    timeoutSeconds: c.get("timeoutSeconds"),
    set: c.get("set"),
    verify: c.get("verify"),
  };
}

function isPlan(doc: vscode.TextDocument | undefined): doc is vscode.TextDocument {
  return !!doc && (doc.languageId === "commonlisp" || doc.languageId === "lisp");
}

function updateStatusBar(): void {
  const doc = vscode.window.activeTextEditor?.document;
  if (!isPlan(doc)) {
    statusItem.hide();
    return;
  }
  const view = states.get(doc.uri.toString()) ?? { text: "$(circle-outline) seecer", tooltip: "Not verified yet" };
  statusItem.text = view.text;
  statusItem.tooltip = view.tooltip;
  statusItem.backgroundColor = view.background ? new vscode.ThemeColor(view.background) : undefined;
  statusItem.command = "seecer.showCounterexampleAtCursor";
  statusItem.show();
}

/** The version whose verification result is asked for, per URI. */
const asked = new Map<string, number | undefined>();

/**
 * Asks the server for a document's verification result (it answers once the latest version is
 * verified) and shows it unless a newer state came meanwhile: the status bar is right even if
 * the final `seecer/status` is lost, and for a document it knows nothing of yet.
 */
async function requestResult(uri: string, version?: number): Promise<void> {
  if (!client || client.state !== State.Running || (asked.has(uri) && asked.get(uri) === version)) return;
  asked.set(uri, version);
  try {
    const r = await client.sendRequest<VerificationResult | null>("seecer/verificationResult", { textDocument: { uri } });
    const last = lastStatus.get(uri);
    const newer = last && last.state !== "verifying" ? true : (last?.version ?? -1) > (r?.version ?? -1);
    if (r && !newer) {
      states.set(r.uri, statusFromResult(r));
      updateStatusBar();
    }
  } catch (e) {
    output.appendLine(`seecer/verificationResult: ${e}`);
  } finally {
    if (asked.get(uri) === version) asked.delete(uri);
  }
}

/** The last `seecer/status` per URI. */
const lastStatus = new Map<string, StatusNotification>();

function showWorld(result: Counterexample | null | undefined): void {
  if (!result) {
    void vscode.window.showInformationMessage("seecer: the server has no counterexample for this diagnostic (re-verify?)");
    return;
  }
  if (!panel) {
    panel = vscode.window.createWebviewPanel("seecer.counterexample", "Counterexample world", vscode.ViewColumn.Beside, {
      enableScripts: true,
      localResourceRoots: [],
    });
    panel.onDidDispose(() => (panel = undefined));
  }
  panel.title = `Counterexample: ${result.violation?.message ?? "world"}`;
  panel.webview.html = renderCounterexample(result, {
    cspSource: panel.webview.cspSource,
    nonce: crypto.randomBytes(16).toString("base64"),
  });
  panel.reveal(undefined, true);
}

/** "Copy counterexample as a test": the forms pinning the world, to the clipboard. */
async function copyAsTest(result: { text?: unknown } | null): Promise<void> {
  if (!result || typeof result.text !== "string") {
    void vscode.window.showInformationMessage("seecer: the server has no counterexample for this diagnostic");
    return;
  }
  await vscode.env.clipboard.writeText(result.text);
  void vscode.window.showInformationMessage("seecer: the counterexample is on the clipboard, as forms that pin its world");
}

/** The seecer diagnostic at the cursor (or the file's first), and its violation index. */
function violationAtCursor(editor: vscode.TextEditor): { uri: string; violation: number; version?: number } | undefined {
  const diags = vscode.languages
    .getDiagnostics(editor.document.uri)
    .filter((d) => d.source === "seecer" && typeof (d as { data?: { violation?: unknown } }).data?.violation === "number");
  const here = diags.find((d) => d.range.contains(editor.selection.active)) ??
    diags.find((d) => d.range.start.line === editor.selection.active.line) ??
    diags[0];
  if (!here) return undefined;
  const data = (here as unknown as { data: { violation: number; uri?: string; version?: unknown } }).data;
  const at: { uri: string; violation: number; version?: number } = {
    uri: data.uri ?? editor.document.uri.toString(),
    violation: data.violation,
  };
  // The entry version the index is of: the server refuses it once the result is newer.
  if (typeof data.version === "number") at.version = data.version;
  return at;
}

async function startClient(context: vscode.ExtensionContext): Promise<void> {
  const raw = rawSettings();
  const folders = (vscode.workspace.workspaceFolders ?? []).filter((f) => f.uri.scheme === "file").map((f) => f.uri.fsPath);
  const command = locateServer({ serverPath: raw.serverPath, workspaceFolders: folders, envPath: process.env.PATH ?? "" });
  if (!command) {
    const where =
      typeof raw.serverPath === "string" && raw.serverPath !== ""
        ? `seecer.serverPath (${raw.serverPath}) is not an executable file`
        : "no seecer-lsp in the workspace's target/release nor on PATH";
    output.appendLine(`seecer: cannot start the server: ${where}`);
    const pick = await vscode.window.showErrorMessage(`seecer: cannot start the server: ${where}.`, "Open settings");
    if (pick) void vscode.commands.executeCommand("workbench.action.openSettings", "seecer.serverPath");
    return;
  }
  const serverOptions: ServerOptions = { command, args: serverArgs() };
  const clientOptions: LanguageClientOptions = {
    documentSelector: [
      { scheme: "file", language: "commonlisp" },
      { scheme: "file", language: "lisp" },
      { scheme: "untitled", language: "commonlisp" },
    ],
    initializationOptions: initializationOptions(raw),
    outputChannel: output,
    middleware: {
      // The server's code action "Show counterexample world" runs this command: show its result.
      executeCommand: async (cmd, args, next) => {
        const result = await next(cmd, args);
        if (cmd === SHOW_COUNTEREXAMPLE) showWorld(result as Counterexample);
        if (cmd === COPY_AS_TEST) await copyAsTest(result as { text?: unknown } | null);
        return result;
      },
    },
  };
  client = new LanguageClient("seecer", "seecer", serverOptions, clientOptions);
  client.onNotification("seecer/status", (s: StatusNotification) => {
    lastStatus.set(s.uri, s);
    states.set(s.uri, statusFromNotification(s));
    updateStatusBar();
    if (s.state === "verifying") void requestResult(s.uri, s.version);
  });
  output.appendLine(`seecer: starting ${command} ${serverArgs().join(" ")}`);
  await client.start();
  const doc = vscode.window.activeTextEditor?.document;
  if (isPlan(doc) && !states.has(doc.uri.toString())) void requestResult(doc.uri.toString());
}

async function stopClient(): Promise<void> {
  const c = client;
  client = undefined;
  states.clear();
  lastStatus.clear();
  asked.clear();
  if (c && c.state !== State.Stopped) await c.stop();
}

export async function activate(context: vscode.ExtensionContext): Promise<void> {
  output = vscode.window.createOutputChannel("seecer");
  statusItem = vscode.window.createStatusBarItem(vscode.StatusBarAlignment.Left, 10);
  context.subscriptions.push(output, statusItem);

  context.subscriptions.push(
    vscode.commands.registerCommand("seecer.verify", async () => {
      const doc = vscode.window.activeTextEditor?.document;
      if (!client || !isPlan(doc)) return;
      await client.sendRequest(ExecuteCommandRequest.type, { command: "seecer.verifyNow", arguments: [{ uri: doc.uri.toString() }] });
    }),
    vscode.commands.registerCommand("seecer.showCounterexampleAtCursor", async () => {
      const editor = vscode.window.activeTextEditor;
      if (!client || !editor || !isPlan(editor.document)) return;
      const at = violationAtCursor(editor);
      if (!at) {
        void vscode.window.showInformationMessage("seecer: no violation in this file");
        return;
      }
      const result = await client.sendRequest(ExecuteCommandRequest.type, { command: SHOW_COUNTEREXAMPLE, arguments: [at] });
      showWorld(result as Counterexample);
    }),
    vscode.commands.registerCommand("seecer.restartServer", async () => {
      await stopClient();
      await startClient(context);
      updateStatusBar();
    }),
    vscode.commands.registerCommand("seecer.showServerLog", () => output.show(true)),
    vscode.window.onDidChangeActiveTextEditor((e) => {
      updateStatusBar();
      const uri = e?.document.uri.toString();
      if (isPlan(e?.document) && uri && !states.has(uri)) void requestResult(uri);
    }),
    vscode.workspace.onDidChangeConfiguration(async (e) => {
      if (!e.affectsConfiguration("seecer")) return;
      if (e.affectsConfiguration("seecer.serverPath")) {
        await stopClient();
        await startClient(context);
      } else if (client && client.state === State.Running) {
        await client.sendNotification("workspace/didChangeConfiguration", { settings: initializationOptions(rawSettings()) });
      }
    }),
  );
  await startClient(context);
  updateStatusBar();
}

export async function deactivate(): Promise<void> {
  await stopClient();
}
