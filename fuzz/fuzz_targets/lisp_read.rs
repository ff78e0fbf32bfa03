//! `cargo fuzz run lisp_read`: the Lisp reader never panics and is lossless.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let p = seecer::syntax::parse(&text);
    assert_eq!(p.text(), text);
    for f in p.forms() {
        let _ = f.kind();
        let _ = f.items();
    }
});
