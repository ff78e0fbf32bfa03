//! `seecer-lsp`: the JSON-RPC glue over [`crate::analysis`] (tower-lsp-server on tokio).
//! Document notifications are taken in wire order by [`ordered::Ordered`]; everything else
//! is a query run on the analysis thread ([`driver`]); what the server says on its own
//! (diagnostics, `seecer/status`, `$/progress`) goes through one ordered outgoing queue.

pub mod convert;
mod driver;
mod framing;
pub mod log;
mod ordered;
mod output;
pub mod settings;
mod wire;

use crate::analysis::{Analysis, CexError, Encoding, HoverPart, SymbolKind, TOKEN_TYPES};
use driver::{Msg, Out};
use serde_json::Value;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::Sender;
use std::sync::Arc;
use tower_lsp_server::jsonrpc::{Error, Result};
use tower_lsp_server::ls_types as ls;
use tower_lsp_server::{Client, LanguageServer, LspService, Server};

struct Shared {
    shutdown: AtomicBool,
    markdown: AtomicBool,
}

pub struct Backend {
    client: Client,
    tx: Sender<Msg>,
    shared: Arc<Shared>,
}

enum StatusNotification {}
impl ls::notification::Notification for StatusNotification {
    type Params = Value;
    const METHOD: &'static str = "seecer/status";
}

#[derive(serde::Deserialize)]
#[serde(rename_all = "camelCase")]
pub struct DocParams {
    text_document: ls::TextDocumentIdentifier,
}

const COMMANDS: &[&str] = &["seecer.showCounterexample", "seecer.copyCounterexampleAsTest", "seecer.verifyNow"];

impl Backend {
    async fn query<T: Send + 'static>(&self, f: impl FnOnce(&mut Analysis) -> T + Send + 'static) -> Result<T> {
        let (tx, rx) = tokio::sync::oneshot::channel();
        self.tx
            .send(Msg::Query(Box::new(move |a| {
                let _ = tx.send(f(a));
            })))
            .map_err(|_| Error::internal_error())?;
        rx.await.map_err(|_| Error::internal_error())
    }

    /// `seecer/verificationResult`: answers once the latest version is verified.
    async fn verification_result(&self, p: DocParams) -> Result<Value> {
        let (tx, rx) = tokio::sync::oneshot::channel();
        let path = convert::path_of(&p.text_document.uri);
        self.tx.send(Msg::WaitResult { path, reply: tx }).map_err(|_| Error::internal_error())?;
        rx.await.map_err(|_| Error::internal_error())
    }

    /// An invalid request with an id (see `framing`): answered with -32600.
    async fn invalid_request(&self, p: Value) -> Result<Value> {
        let mut e = Error::invalid_request();
        e.message = format!("invalid request: {}", p["message"].as_str().unwrap_or("?")).into();
        Err(e)
    }

    /// A `$/` request (see `framing`): answered MethodNotFound, as LSP asks.
    async fn method_not_found(&self, p: Value) -> Result<Value> {
        let mut e = Error::method_not_found();
        e.message = format!("unknown method {}", p["message"].as_str().unwrap_or("?")).into();
        Err(e)
    }

    /// `seecer/documentText`: the server's copy of a buffer (for tests of text sync).
    async fn document_text(&self, p: DocParams) -> Result<Value> {
        let path = convert::path_of(&p.text_document.uri);
        let r = self.query(move |a| a.document_text(&path)).await?;
        match r {
            Some((version, text)) => Ok(wire::document_text(version, &text)),
            None => Err(Error::invalid_params("unknown document")),
        }
    }
}

fn encoding_of(p: &ls::InitializeParams) -> Encoding {
    let offered = p.capabilities.general.as_ref().and_then(|g| g.position_encodings.as_ref());
    if offered.is_some_and(|v| v.contains(&ls::PositionEncodingKind::UTF8)) {
        Encoding::Utf8
    } else {
        Encoding::Utf16
    }
}

fn root_of(p: &ls::InitializeParams) -> Option<String> {
    if let Some(f) = p.workspace_folders.as_ref().and_then(|w| w.first()) {
        return f.uri.to_file_path().map(|x| x.to_string_lossy().to_string());
    }
    #[allow(deprecated)]
    p.root_uri.as_ref().and_then(|u| u.to_file_path()).map(|x| x.to_string_lossy().to_string())
}

impl LanguageServer for Backend {
    async fn initialize(&self, p: ls::InitializeParams) -> Result<ls::InitializeResult> {
        let encoding = encoding_of(&p);
        let markdown = p
            .capabilities
            .text_document
            .as_ref()
            .and_then(|t| t.hover.as_ref())
            .and_then(|h| h.content_format.as_ref())
            .is_some_and(|f| f.first() == Some(&ls::MarkupKind::Markdown));
        self.shared.markdown.store(markdown, Ordering::SeqCst);
        let progress = p.capabilities.window.as_ref().and_then(|w| w.work_done_progress).unwrap_or(false);
        let _ = self.tx.send(Msg::Init {
            root: root_of(&p),
            encoding,
            options: p.initialization_options.clone(),
            progress,
        });
        let caps = ls::ServerCapabilities {
            position_encoding: Some(if encoding == Encoding::Utf8 {
                ls::PositionEncodingKind::UTF8
            } else {
                ls::PositionEncodingKind::UTF16
            }),
            text_document_sync: Some(ls::TextDocumentSyncCapability::Options(ls::TextDocumentSyncOptions {
                open_close: Some(true),
                change: Some(ls::TextDocumentSyncKind::INCREMENTAL),
                save: Some(ls::TextDocumentSyncSaveOptions::Supported(true)),
                ..Default::default()
            })),
            hover_provider: Some(ls::HoverProviderCapability::Simple(true)),
            document_symbol_provider: Some(ls::OneOf::Left(true)),
            definition_provider: Some(ls::OneOf::Left(true)),
            folding_range_provider: Some(ls::FoldingRangeProviderCapability::Simple(true)),
            code_action_provider: Some(ls::CodeActionProviderCapability::Simple(true)),
            execute_command_provider: Some(ls::ExecuteCommandOptions {
                commands: COMMANDS.iter().map(|s| s.to_string()).collect(),
                ..Default::default()
            }),
            semantic_tokens_provider: Some(ls::SemanticTokensServerCapabilities::SemanticTokensOptions(
                ls::SemanticTokensOptions {
                    legend: ls::SemanticTokensLegend {
                        token_types: TOKEN_TYPES.iter().map(|t| ls::SemanticTokenType::new(t)).collect(),
                        token_modifiers: Vec::new(),
                    },
                    full: Some(ls::SemanticTokensFullOptions::Bool(true)),
                    range: None,
                    ..Default::default()
                },
            )),
            ..Default::default()
        };
        Ok(ls::InitializeResult {
            capabilities: caps,
            server_info: Some(ls::ServerInfo {
                name: "seecer-lsp".into(),
                version: Some(env!("CARGO_PKG_VERSION").into()),
            }),
            ..Default::default()
        })
    }

    async fn initialized(&self, _: ls::InitializedParams) {
        self.client.log_message(ls::MessageType::INFO, format!("seecer-lsp {} ready", env!("CARGO_PKG_VERSION"))).await;
    }

    async fn shutdown(&self) -> Result<()> {
        self.shared.shutdown.store(true, Ordering::SeqCst);
        Ok(())
    }

    async fn did_change_configuration(&self, p: ls::DidChangeConfigurationParams) {
        let _ = self.tx.send(Msg::Config(p.settings));
    }

    async fn did_change_watched_files(&self, p: ls::DidChangeWatchedFilesParams) {
        for c in p.changes {
            let _ = self.tx.send(Msg::Disk(convert::path_of(&c.uri)));
        }
    }

    async fn hover(&self, p: ls::HoverParams) -> Result<Option<ls::Hover>> {
        let path = convert::path_of(&p.text_document_position_params.text_document.uri);
        let pos = convert::pos(p.text_document_position_params.position);
        let md = self.shared.markdown.load(Ordering::SeqCst);
        let h = self.query(move |a| a.hover(&path, pos)).await?;
        Ok(h.map(|(range, parts)| {
            let mut s = String::new();
            for part in parts {
                if !s.is_empty() {
                    s.push_str("\n\n");
                }
                match (part, md) {
                    (HoverPart::Code(c), true) => s.push_str(&format!("```lisp\n{c}\n```")),
                    (HoverPart::Code(c), false) => s.push_str(&c),
                    (HoverPart::Text(t), true) => s.push_str(&t),
                    (HoverPart::Text(t), false) => s.push_str(&t.replace("**", "")),
                }
            }
            ls::Hover {
                contents: ls::HoverContents::Markup(ls::MarkupContent {
                    kind: if md { ls::MarkupKind::Markdown } else { ls::MarkupKind::PlainText },
                    value: s,
                }),
                range: Some(convert::range(range)),
            }
        }))
    }

    async fn document_symbol(&self, p: ls::DocumentSymbolParams) -> Result<Option<ls::DocumentSymbolResponse>> {
        let path = convert::path_of(&p.text_document.uri);
        let syms = self.query(move |a| a.symbols(&path)).await?;
        #[allow(deprecated)]
        let out = syms
            .into_iter()
            .map(|s| ls::DocumentSymbol {
                name: s.name,
                detail: Some(s.detail),
                kind: match s.kind {
                    SymbolKind::Function => ls::SymbolKind::FUNCTION,
                    SymbolKind::Macro => ls::SymbolKind::OPERATOR,
                    SymbolKind::Variable => ls::SymbolKind::VARIABLE,
                    SymbolKind::Constant => ls::SymbolKind::CONSTANT,
                },
                tags: None,
                deprecated: None,
                range: convert::range(s.range),
                selection_range: convert::range(s.selection),
                children: None,
            })
            .collect();
        Ok(Some(ls::DocumentSymbolResponse::Nested(out)))
    }

    async fn goto_definition(&self, p: ls::GotoDefinitionParams) -> Result<Option<ls::GotoDefinitionResponse>> {
        let path = convert::path_of(&p.text_document_position_params.text_document.uri);
        let pos = convert::pos(p.text_document_position_params.position);
        let defs = self.query(move |a| a.definition(&path, pos)).await?;
        let locs: Vec<ls::Location> = defs
            .into_iter()
            .filter_map(|(f, r)| Some(ls::Location { uri: convert::uri_of(&f)?, range: convert::range(r) }))
            .collect();
        Ok((!locs.is_empty()).then_some(ls::GotoDefinitionResponse::Array(locs)))
    }

    async fn folding_range(&self, p: ls::FoldingRangeParams) -> Result<Option<Vec<ls::FoldingRange>>> {
        let path = convert::path_of(&p.text_document.uri);
        let f = self.query(move |a| a.folding(&path)).await?;
        Ok(Some(
            f.into_iter()
                .map(|r| ls::FoldingRange { start_line: r.start_line, end_line: r.end_line, ..Default::default() })
                .collect(),
        ))
    }

    async fn semantic_tokens_full(&self, p: ls::SemanticTokensParams) -> Result<Option<ls::SemanticTokensResult>> {
        let path = convert::path_of(&p.text_document.uri);
        let toks = self.query(move |a| a.semantic_tokens(&path)).await?;
        let (mut line, mut start) = (0, 0);
        let mut data = Vec::with_capacity(toks.len());
        for t in toks {
            let dl = t.line - line;
            let ds = if dl == 0 { t.start - start } else { t.start };
            data.push(ls::SemanticToken {
                delta_line: dl,
                delta_start: ds,
                length: t.length,
                token_type: t.token_type,
                token_modifiers_bitset: 0,
            });
            line = t.line;
            start = t.start;
        }
        Ok(Some(ls::SemanticTokensResult::Tokens(ls::SemanticTokens { result_id: None, data })))
    }

    async fn code_action(&self, p: ls::CodeActionParams) -> Result<Option<ls::CodeActionResponse>> {
        let doc = p.text_document.uri.as_str().to_string();
        let mut out = Vec::new();
        for d in &p.context.diagnostics {
            let Some(data) = &d.data else { continue };
            let Some(i) = data.get("violation").and_then(Value::as_u64) else { continue };
            let args = vec![wire::command_arguments(&doc, data.get("uri"), i, data.get("version"))];
            // Two violations at one form get told apart by their messages (editor7 F10).
            let what: String = d.message.trim_end_matches(" (stale)").chars().take(100).collect();
            for (title, cmd) in [
                ("Show counterexample world", "seecer.showCounterexample"),
                ("Copy counterexample as a test", "seecer.copyCounterexampleAsTest"),
            ] {
                let title = format!("{title}: {what}");
                out.push(ls::CodeActionOrCommand::CodeAction(ls::CodeAction {
                    title: title.clone(),
                    kind: Some(ls::CodeActionKind::QUICKFIX),
                    diagnostics: Some(vec![d.clone()]),
                    command: Some(ls::Command { title, command: cmd.into(), arguments: Some(args.clone()) }),
                    ..Default::default()
                }));
            }
        }
        Ok(Some(out))
    }

    async fn execute_command(&self, p: ls::ExecuteCommandParams) -> Result<Option<Value>> {
        let arg = p.arguments.first().cloned().unwrap_or(Value::Null);
        let uri_path = |k: &str| -> Option<String> {
            let s = arg.get(k)?.as_str()?;
            let u: ls::Uri = s.parse().ok()?;
            Some(convert::path_of(&u))
        };
        let doc = uri_path("uri");
        let entry = uri_path("entry");
        let index = arg.get("violation").and_then(Value::as_u64).map(|i| i as usize);
        // The entry version the index is of (absent: not checked; null: an unversioned entry).
        let version: Option<Option<i32>> = arg.get("version").map(|v| v.as_i64().and_then(|v| i32::try_from(v).ok()));
        let cmd = p.command.clone();
        if !COMMANDS.contains(&cmd.as_str()) {
            return Err(Error::invalid_params(format!("unknown command `{cmd}`")));
        }
        let Some(doc) = doc.or(entry.clone()) else {
            // Each command's own argument shape (editor7 F12: verifyNow takes no violation).
            let shape = if cmd == "seecer.verifyNow" {
                "arguments: [{\"uri\": …}]"
            } else {
                "arguments: [{\"uri\": …, \"violation\": N, \"version\": V}]"
            };
            return Err(Error::invalid_params(shape));
        };
        let r = self
            .query(move |a| {
                if cmd == "seecer.verifyNow" {
                    a.verify_now(&doc, std::time::Instant::now());
                    return Ok(Value::Null);
                }
                let none = CexError::NoSuchViolation;
                let entry = entry.or_else(|| a.entry_for(&doc)).ok_or(none.clone())?;
                let i = index.ok_or(none)?;
                if cmd == "seecer.showCounterexample" {
                    a.show_counterexample(&entry, i, version).map(|c| wire::counterexample(&c))
                } else {
                    a.counterexample_as_test(&entry, i, version).map(wire::counterexample_test)
                }
            })
            .await?;
        r.map(Some).map_err(|e| Error::invalid_params(e.to_string()))
    }
}

/// Serves LSP on stdin/stdout until `exit` or the end of stdin; returns the exit code
/// (0 after `shutdown`, 1 otherwise, as LSP asks).
pub fn run_stdio() -> i32 {
    let rt = match tokio::runtime::Builder::new_multi_thread().worker_threads(2).enable_all().build() {
        Ok(rt) => rt,
        Err(e) => {
            log::log(&format!("cannot start the runtime: {e}"));
            return 1;
        }
    };
    rt.block_on(async {
        let (out_tx, out_rx) = tokio::sync::mpsc::unbounded_channel::<Out>();
        let tx = driver::spawn(Arc::new(crate::loader::DiskSource), out_tx);
        let shared = Arc::new(Shared { shutdown: AtomicBool::new(false), markdown: AtomicBool::new(false) });
        let sh = shared.clone();
        let tx2 = tx.clone();
        let (service, socket) = LspService::build(move |client| {
            tokio::spawn(pump(client.clone(), out_rx));
            Backend { client, tx: tx2, shared: sh }
        })
        .custom_method("seecer/verificationResult", Backend::verification_result)
        .custom_method("seecer/documentText", Backend::document_text)
        .custom_method("seecer/invalidRequest", Backend::invalid_request)
        .custom_method("seecer/methodNotFound", Backend::method_not_found)
        .finish();
        let on_exit = Arc::new(tokio::sync::Notify::new());
        let svc = ordered::Ordered { inner: service, tx, on_exit: on_exit.clone(), initialized: false };
        let (input, feed) = tokio::io::duplex(1 << 16);
        let rt = tokio::runtime::Handle::current();
        let (frames, frames_rx) = tokio::sync::mpsc::unbounded_channel();
        tokio::spawn(output::write_stdout(frames_rx));
        let replies = frames.clone();
        let _ = std::thread::Builder::new()
            .name("seecer-stdin".into())
            .spawn(move || framing::pump(std::io::stdin(), feed, rt, replies));
        let server = Server::new(input, output::Output::new(frames), socket).serve(svc);
        tokio::select! {
            _ = server => log::log("the client closed the connection"),
            _ = on_exit.notified() => {
                // Let the last responses out.
                tokio::time::sleep(std::time::Duration::from_millis(50)).await;
            }
        }
        if shared.shutdown.load(Ordering::SeqCst) {
            0
        } else {
            1
        }
    })
}

/// Sends the outgoing queue to the client, in order. Each progress token gets its own task
/// (its `window/workDoneProgress/create` must be answered before its `begin`).
async fn pump(client: Client, mut rx: tokio::sync::mpsc::UnboundedReceiver<Out>) {
    let mut progress: std::collections::HashMap<String, tokio::sync::mpsc::UnboundedSender<ls::WorkDoneProgress>> =
        std::collections::HashMap::new();
    while let Some(o) = rx.recv().await {
        match o {
            Out::Diagnostics { path, version, diags } => {
                if let Some(uri) = convert::uri_of(&path) {
                    client.publish_diagnostics(uri, diags, version).await;
                }
            }
            Out::Status(v) => client.send_notification::<StatusNotification>(v).await,
            Out::Begin { token, title, message } => {
                let (ptx, mut prx) = tokio::sync::mpsc::unbounded_channel();
                let _ = ptx.send(ls::WorkDoneProgress::Begin(ls::WorkDoneProgressBegin {
                    title,
                    cancellable: Some(false),
                    message: Some(message),
                    percentage: None,
                }));
                progress.insert(token.clone(), ptx);
                let c = client.clone();
                tokio::spawn(async move {
                    let t = ls::NumberOrString::String(token);
                    let created = c
                        .send_request::<ls::request::WorkDoneProgressCreate>(ls::WorkDoneProgressCreateParams {
                            token: t.clone(),
                        })
                        .await;
                    if created.is_err() {
                        return;
                    }
                    while let Some(v) = prx.recv().await {
                        let end = matches!(v, ls::WorkDoneProgress::End(_));
                        c.send_notification::<ls::notification::Progress>(ls::ProgressParams {
                            token: t.clone(),
                            value: ls::ProgressParamsValue::WorkDone(v),
                        })
                        .await;
                        if end {
                            return;
                        }
                    }
                });
            }
            Out::Report { token, message } => {
                if let Some(p) = progress.get(&token) {
                    let _ = p.send(ls::WorkDoneProgress::Report(ls::WorkDoneProgressReport {
                        cancellable: Some(false),
                        message: Some(message),
                        percentage: None,
                    }));
                }
            }
            Out::End { token, message } => {
                if let Some(p) = progress.remove(&token) {
                    let _ = p.send(ls::WorkDoneProgress::End(ls::WorkDoneProgressEnd { message: Some(message) }));
                }
            }
        }
    }
}
