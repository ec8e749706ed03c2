//! IES LM-63: parse, expand to a distribution, summarise, write back as IES and EULUMDAT.
#![no_main]

use gonio_fuzz::{check_distribution, check_summary};
use gonio_photometry::{Distribution, Photometry, Summary};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(file) = gonio_photometry::parse(data) else {
        return;
    };
    let dist = Distribution::from_ies(&file);
    check_distribution(&dist);
    check_summary(&Summary::with_distribution(&file, &dist));
    // The writers take any parsed file; what they write must read again.
    let p = Photometry::Ies(file);
    if let Ok(text) = gonio_photometry::to_ies(&p, 0) {
        let again = gonio_photometry::parse(text.as_bytes())
            .unwrap_or_else(|e| panic!("to_ies wrote a file that does not parse: {e}\n{text}"));
        check_distribution(&Distribution::from_ies(&again));
    }
    if let Ok(text) = gonio_photometry::to_eulumdat(&p, 0) {
        let again = gonio_photometry::eulumdat::parse(text.as_bytes()).unwrap_or_else(|e| {
            panic!("to_eulumdat wrote a file that does not parse: {e}\n{text}")
        });
        check_distribution(&Distribution::from_eulumdat(&again, 0).expect("one lamp set"));
    }
});
