//! Conversions between LSP types and the analysis's: URIs ↔ paths, ranges, diagnostics.

use crate::analysis::{self, EditorDiagnostic, Severity};
use tower_lsp_server::ls_types as ls;

/// The analysis's name for a document: its file path for a local `file:` URI; otherwise
/// (`untitled:Untitled-1`, `inmemory://model/1`, `file://host/x`) the URI itself with `%` and
/// `/` escaped, a single relative path component that no absolute file path can equal and
/// that path normalisation keeps as it is, so that `uri_of` gives back the URI as sent.
pub fn path_of(uri: &ls::Uri) -> String {
    let local = uri.scheme().as_str().eq_ignore_ascii_case("file")
        && uri.authority().is_none_or(|a| a.host().is_empty() || a.host().eq_ignore_ascii_case("localhost"));
    match uri.to_file_path().filter(|_| local) {
        Some(p) if p.is_absolute() => p.to_string_lossy().to_string(),
        _ => uri.as_str().replace('%', "%25").replace('/', "%2F"),
    }
}

/// The URI of an analysis name made by `path_of`.
pub fn uri_of(path: &str) -> Option<ls::Uri> {
    if path.starts_with('/') {
        return ls::Uri::from_file_path(path);
    }
    let mut s = String::with_capacity(path.len());
    let mut rest = path;
    while let Some(i) = rest.find('%') {
        s.push_str(&rest[..i]);
        let (c, n) = match rest.get(i..i + 3) {
            Some("%2F") => ('/', 3),
            Some("%25") => ('%', 3),
            _ => ('%', 1),
        };
        s.push(c);
        rest = &rest[i + n..];
    }
    s.push_str(rest);
    s.parse().ok()
}

pub fn uri_string(path: &str) -> String {
    uri_of(path).map(|u| u.as_str().to_string()).unwrap_or_else(|| path.to_string())
}

pub fn pos(p: ls::Position) -> analysis::Pos {
    analysis::Pos { line: p.line, character: p.character }
}

pub fn range_from(r: ls::Range) -> analysis::Range {
    analysis::Range { start: pos(r.start), end: pos(r.end) }
}

pub fn range(r: analysis::Range) -> ls::Range {
    ls::Range {
        start: ls::Position { line: r.start.line, character: r.start.character },
        end: ls::Position { line: r.end.line, character: r.end.character },
    }
}

pub fn diagnostic(d: &EditorDiagnostic) -> ls::Diagnostic {
    let severity = match d.severity {
        Severity::Error => ls::DiagnosticSeverity::ERROR,
        Severity::Warning => ls::DiagnosticSeverity::WARNING,
        Severity::Information => ls::DiagnosticSeverity::INFORMATION,
        Severity::Hint => ls::DiagnosticSeverity::HINT,
    };
    let related: Vec<ls::DiagnosticRelatedInformation> = d
        .related
        .iter()
        .filter_map(|r| {
            Some(ls::DiagnosticRelatedInformation {
                location: ls::Location { uri: uri_of(&r.path)?, range: range(r.range) },
                message: r.message.clone(),
            })
        })
        .collect();
    ls::Diagnostic {
        range: range(d.range),
        severity: Some(severity),
        code: d.code.clone().map(ls::NumberOrString::String),
        source: Some("seecer".into()),
        message: d.message.clone(),
        related_information: (!related.is_empty()).then_some(related),
        data: d.data.as_ref().map(super::wire::violation_ref),
        ..Default::default()
    }
}

#[cfg(test)]
mod tests {
    use super::{path_of, uri_of};

    #[test]
    fn only_local_file_uris_are_files_and_the_others_round_trip() {
        let name = |u: &str| path_of(&u.parse().expect("a URI"));
        assert_eq!(name("file:///w/a.lisp"), "/w/a.lisp");
        assert_eq!(name("file://localhost/w/a.lisp"), "/w/a.lisp");
        for u in ["untitled:Untitled-1", "inmemory://model/1", "file://host/x.lisp", "untitled:/w/a.lisp", "x:%2F/%25"]
        {
            let n = name(u);
            assert!(!n.contains('/'), "{u} → {n}");
            assert_eq!(crate::diag::normalize(std::path::Path::new(&n)), n, "{u}");
            assert_eq!(uri_of(&n).map(|x| x.as_str().to_string()).as_deref(), Some(u));
        }
    }
}
