//! Text synchronisation in wire order. tower-lsp runs handlers concurrently, so two
//! `didChange`s can be applied out of order (tower-lsp #284). The server calls
//! `Service::call` once per message, in the order they arrive: this wrapper takes the
//! document notifications there, synchronously, and queues them for the analysis thread.

use super::convert;
use super::driver::Msg;
use crate::analysis::{Edit, Range};
type BoxFuture<T> = std::pin::Pin<Box<dyn std::future::Future<Output = T> + Send>>;
use std::sync::mpsc::Sender;
use std::sync::Arc;
use std::task::{Context, Poll};
use tower_lsp_server::jsonrpc::{Request, Response};
use tower_lsp_server::ls_types as ls;
use tower_service::Service;

pub struct Ordered<S> {
    pub inner: S,
    pub tx: Sender<Msg>,
    /// Told when `exit` arrives (the binary exits without waiting for pending requests).
    pub on_exit: Arc<tokio::sync::Notify>,
    /// `initialize` has arrived: document notifications before it are dropped, as LSP asks
    /// of every notification but `exit` (tower drops the others itself).
    pub initialized: bool,
}

fn params<T: serde::de::DeserializeOwned>(req: &Request) -> Option<T> {
    serde_json::from_value(req.params()?.clone()).ok()
}

impl<S> Ordered<S> {
    /// The queue message of a document notification, if `req` is one.
    fn document_msg(req: &Request) -> Option<Option<Msg>> {
        Some(match req.method() {
            "textDocument/didOpen" => params::<ls::DidOpenTextDocumentParams>(req).map(|p| Msg::Open {
                path: convert::path_of(&p.text_document.uri),
                text: p.text_document.text,
                version: p.text_document.version,
            }),
            "textDocument/didChange" => params::<ls::DidChangeTextDocumentParams>(req).map(|p| Msg::Change {
                path: convert::path_of(&p.text_document.uri),
                version: p.text_document.version,
                edits: p
                    .content_changes
                    .into_iter()
                    .map(|c| Edit { range: c.range.map(convert::range_from).map(|r: Range| r), text: c.text })
                    .collect(),
            }),
            "textDocument/didClose" => params::<ls::DidCloseTextDocumentParams>(req)
                .map(|p| Msg::Close { path: convert::path_of(&p.text_document.uri) }),
            "textDocument/didSave" => params::<ls::DidSaveTextDocumentParams>(req)
                .map(|p| Msg::Save { path: convert::path_of(&p.text_document.uri) }),
            _ => return None,
        })
    }
}

impl<S> Service<Request> for Ordered<S>
where
    S: Service<Request, Response = Option<Response>>,
    S::Future: Send + 'static,
    S::Error: Send + 'static,
{
    type Response = Option<Response>;
    type Error = S::Error;
    type Future = BoxFuture<Result<Option<Response>, S::Error>>;

    fn poll_ready(&mut self, cx: &mut Context<'_>) -> Poll<Result<(), Self::Error>> {
        self.inner.poll_ready(cx)
    }

    fn call(&mut self, req: Request) -> Self::Future {
        if req.method() == "initialize" {
            self.initialized = true;
        }
        if req.id().is_none() {
            if let Some(msg) = Self::document_msg(&req) {
                match msg {
                    Some(_) if !self.initialized => {
                        super::log::log(&format!("ignored {} before initialize", req.method()))
                    }
                    Some(m) => {
                        let _ = self.tx.send(m);
                    }
                    None => super::log::log(&format!("ignored malformed {}", req.method())),
                }
                return Box::pin(async { Ok(None) });
            }
            if req.method() == "exit" {
                self.on_exit.notify_one();
            }
        }
        Box::pin(self.inner.call(req))
    }
}
