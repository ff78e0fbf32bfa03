//! seecer: verification of CRAM Plan Language robot plans by symbolic execution.
//!
//! The pipeline flows one way: [`ipvl`] (the intermediate language: syntax tree, parser,
//! printer) → [`engine`] (symbolic execution over [`term`]s, with [`solver`] at the edge) →
//! [`engine::RunResult`] (verdict, paths, violations with counterexamples). The compiler
//! and the analysis core read no files: [`loader`] brings them in (its `DiskSource` for the
//! CLI, an overlay of open buffers for the server); the binaries print.

pub mod analysis;
pub mod cancel;
pub mod compile;
pub mod diag;
pub mod engine;
pub mod ipvl;
pub mod loader;
pub mod lsp;
pub mod report;
pub mod solver;
pub mod switches;
pub mod syntax;
pub mod term;
#[cfg(test)]
mod test_rng;
pub mod wumpus;
