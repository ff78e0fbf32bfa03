//! The client's side of stdout. tower-lsp-server writes its frames into an [`Output`], which
//! passes each whole frame to one queue; the framing thread (`framing.rs`) puts its own
//! answers (errors with `id: null`, which tower cannot send) into the same queue, and one task
//! writes the queue to stdout: frames from both never interleave.

use std::pin::Pin;
use std::task::{Context, Poll};
use tokio::io::{AsyncWrite, AsyncWriteExt};
use tokio::sync::mpsc::{UnboundedReceiver, UnboundedSender};

/// An `AsyncWrite` that cuts what is written into LSP frames and queues each whole one.
pub struct Output {
    buf: Vec<u8>,
    tx: UnboundedSender<Vec<u8>>,
}

impl Output {
    pub fn new(tx: UnboundedSender<Vec<u8>>) -> Output {
        Output { buf: Vec::new(), tx }
    }
}

/// The length of the first whole frame of `b` (header and body), if `b` holds one. A header
/// without a readable Content-Length (tower always writes one) passes on as it is.
fn frame_len(b: &[u8]) -> Option<usize> {
    let end = b.windows(4).position(|w| w == b"\r\n\r\n")? + 4;
    let head = std::str::from_utf8(&b[..end]).ok();
    let len = head.and_then(|h| {
        h.lines().find_map(|l| {
            let (k, v) = l.split_once(':')?;
            k.trim().eq_ignore_ascii_case("content-length").then(|| v.trim().parse::<usize>().ok()).flatten()
        })
    });
    match len {
        Some(n) => (b.len() >= end + n).then_some(end + n),
        None => Some(end),
    }
}

impl AsyncWrite for Output {
    fn poll_write(self: Pin<&mut Self>, _: &mut Context<'_>, data: &[u8]) -> Poll<std::io::Result<usize>> {
        let me = self.get_mut();
        me.buf.extend_from_slice(data);
        while let Some(n) = frame_len(&me.buf) {
            let f: Vec<u8> = me.buf.drain(..n).collect();
            if me.tx.send(f).is_err() {
                return Poll::Ready(Err(std::io::ErrorKind::BrokenPipe.into()));
            }
        }
        Poll::Ready(Ok(data.len()))
    }
    fn poll_flush(self: Pin<&mut Self>, _: &mut Context<'_>) -> Poll<std::io::Result<()>> {
        Poll::Ready(Ok(()))
    }
    fn poll_shutdown(self: Pin<&mut Self>, _: &mut Context<'_>) -> Poll<std::io::Result<()>> {
        Poll::Ready(Ok(()))
    }
}

/// Writes the queued frames to stdout, in order, until the queue or stdout closes.
pub async fn write_stdout(mut rx: UnboundedReceiver<Vec<u8>>) {
    let mut out = tokio::io::stdout();
    while let Some(f) = rx.recv().await {
        if out.write_all(&f).await.is_err() || out.flush().await.is_err() {
            return;
        }
    }
}

#[cfg(test)]
#[test]
fn frames_pass_whole_whatever_the_writes() {
    let (tx, mut rx) = tokio::sync::mpsc::unbounded_channel();
    let mut o = Output::new(tx);
    let a = b"Content-Length: 2\r\n\r\n{}Content-Length: 4\r\n\r\n[1,2]".to_vec();
    let rt = tokio::runtime::Builder::new_current_thread().build().unwrap();
    rt.block_on(async {
        for c in a[..30].chunks(7) {
            o.write_all(c).await.unwrap();
        }
        assert_eq!(rx.try_recv().unwrap(), b"Content-Length: 2\r\n\r\n{}".to_vec());
        assert!(rx.try_recv().is_err(), "the second frame is not whole yet");
        o.write_all(&a[30..]).await.unwrap();
        assert_eq!(rx.try_recv().unwrap(), b"Content-Length: 4\r\n\r\n[1,2".to_vec());
    });
}
