//! What the benchmarks (and the parallel-scaling measurement in tests/) run: the case study's
//! plans compiled as `seecer table` compiles them.

/// The Slalom plan of the case study on an `n`×`n` world with `pits` pits, as `seecer table`
/// runs it.
pub fn slalom(n: u32, pits: u32) -> seecer::ipvl::Program {
    use seecer::compile::{Compiler, FileSet, Options};
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/wumpus");
    let mut files = FileSet::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let f = e.unwrap().path();
        if f.extension().is_some_and(|x| x == "lisp") {
            files.insert(&f.to_string_lossy(), &std::fs::read_to_string(&f).unwrap());
        }
    }
    let opts =
        Options { root: None, set: vec![("world-size".into(), n.to_string()), ("pit-count".into(), pits.to_string())] };
    Compiler::new().compile(&files, &format!("{dir}/slalom.lisp"), &opts).program.expect("slalom compiles")
}
