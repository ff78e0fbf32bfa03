//! Conversions between LSP types and the analysis's: URIs ↔ paths, ranges, diagnostics.

use crate::analysis::{self, EditorDiagnostic, Severity};
use tower_lsp_server::ls_types as ls;

/// The analysis's name for a document: its file path, or the URI itself if it is no file.
pub fn path_of(uri: &ls::Uri) -> String {
    match uri.to_file_path() {
        Some(p) => p.to_string_lossy().to_string(),
        None => uri.as_str().to_string(),
    }
}

pub fn uri_of(path: &str) -> Option<ls::Uri> {
    if path.starts_with('/') {
        ls::Uri::from_file_path(path)
    } else {
        path.parse().ok()
    }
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
