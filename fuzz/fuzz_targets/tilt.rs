//! The separate IES tilt file (`TILT=<file>`).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(t) = gonio_photometry::parse_tilt(data) else {
        return;
    };
    assert!((1..=3).contains(&t.geometry), "geometry {}", t.geometry);
    assert_eq!(
        t.angles.len(),
        t.factors.len(),
        "angles and factors differ in count"
    );
    assert!(!t.angles.is_empty(), "no tilt angles");
    assert!(
        t.angles.iter().chain(&t.factors).all(|v| v.is_finite()),
        "non-finite tilt data {t:?}"
    );
});
