//! `cargo fuzz run ipvl_parse`: the IPVL parser must never panic, and whatever it accepts
//! must print to text it accepts again.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    if let Ok(p) = seecer::ipvl::parse("fuzz.ipvl", &text) {
        let printed = seecer::ipvl::print(&p, false);
        let q = seecer::ipvl::parse("fuzz.ipvl", &printed).expect("printed IPVL parses");
        assert_eq!(printed, seecer::ipvl::print(&q, false));
    }
});
