//! EULUMDAT: parse, a distribution and a summary per lamp set, write back as EULUMDAT.
#![no_main]

use gonio_fuzz::{check_distribution, check_summary};
use gonio_photometry::Photometry;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(file) = gonio_photometry::eulumdat::parse(data) else {
        return;
    };
    let sets = file.lamp_sets.len();
    let p = Photometry::Eulumdat(file);
    // Every set is an alternative; a few are enough to reach each code path.
    for set in 0..sets.min(3) {
        let dist = p
            .distribution_with(set)
            .unwrap_or_else(|e| panic!("lamp set {set} of {sets}: {e}"));
        check_distribution(&dist);
        check_summary(&p.summary(set).expect("the same lamp set"));
    }
    if let Ok(text) = gonio_photometry::to_eulumdat(&p, 0) {
        let again = gonio_photometry::eulumdat::parse(text.as_bytes()).unwrap_or_else(|e| {
            panic!("to_eulumdat wrote a file that does not parse: {e}\n{text}")
        });
        check_distribution(&Photometry::Eulumdat(again).distribution());
    }
});
