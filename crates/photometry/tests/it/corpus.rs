//! The real-world corpus: every copied file parses (or fails as its source says it must), the
//! values appleseed's own unit test asserts are read back, and the zonal flux agrees with an
//! independent quadrature of the interpolated intensity.

#![allow(clippy::print_stderr)] // the test reports the worst flux difference it saw

use crate::common::*;
use gonio_photometry::{Distribution, Error, IesFile, PhotometricType, parse};
use gonio_testkit::fixture;

/// The corpus file `fixtures/ies/REL`, which must parse.
fn valid(rel: &str) -> IesFile {
    let bytes = fixture(&format!("fixtures/ies/{rel}"));
    parse(&bytes).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

/// The corpus file `fixtures/ies/REL`, which must fail: its error.
fn invalid(rel: &str) -> Error {
    let bytes = fixture(&format!("fixtures/ies/{rel}"));
    parse(&bytes).expect_err(rel)
}

#[test]
fn every_valid_corpus_file_parses() {
    let files = ies_files(&fixtures().join("valid/corpus"));
    // 43 .ies files in ../shared/corpus/ies minus the three that must fail.
    assert_eq!(files.len(), 40, "{files:?}");
    for p in files {
        let bytes = std::fs::read(&p).unwrap();
        if let Err(e) = parse(&bytes) {
            panic!("{}: {e}", p.display());
        }
    }
}

#[test]
fn mdl_format_error_names_the_broken_token() {
    let e = invalid("invalid/corpus/NVIDIA+MDL-SDK/test_file_format_error.ies");
    match &e {
        Error::ExpectedNumber {
            line: 3,
            column: 1,
            found,
            ..
        } => assert_eq!(found, "file"),
        other => panic!("{other:?}"),
    }
    assert!(
        e.to_string()
            .starts_with("line 3, column 1: expected a number (the number of lamps)"),
        "{e}"
    );
}

#[test]
fn appleseed_4_is_truncated() {
    // 73 × 30 table, 73 + 30 + 2190 = 2293 numbers after the ballast line, 2220 present.
    match invalid("invalid/corpus/appleseedhq+appleseed/test_iesparser_4.ies") {
        Error::Truncated {
            expected: 2293,
            found: 2220,
            ..
        } => {}
        other => panic!("{other:?}"),
    }
}

#[test]
fn appleseed_5_lateral_sweep_from_1_degree_fails() {
    let e = invalid("invalid/corpus/appleseedhq+appleseed/test_iesparser_5.ies");
    match &e {
        Error::UnsupportedSweep { first, last, .. } => assert_eq!((*first, *last), (1.0, 90.0)),
        other => panic!("{other:?}"),
    }
    assert!(e.to_string().contains("start at 0°"), "{e}");
}

/// The first and last angle of a sweep.
fn span(angles: &[f64]) -> (f64, f64) {
    (angles[0], angles[angles.len() - 1])
}

/// Entries of the file as written that appleseed's test asserts: `(index, degrees)` of the
/// vertical and horizontal angles, `((h, v), candela)` of the table.
fn assert_entries(
    f: &IesFile,
    vertical: &[(usize, f64)],
    horizontal: &[(usize, f64)],
    candela: &[((usize, usize), f64)],
) {
    for &(i, deg) in vertical {
        assert_eq!(f.vertical_angles[i], deg, "vertical angle {i}");
    }
    for &(i, deg) in horizontal {
        assert_eq!(f.horizontal_angles[i], deg, "horizontal angle {i}");
    }
    for &((h, v), cd) in candela {
        assert_eq!(f.candela_at(h, v), cd, "candela at h {h}, v {v}");
    }
}

#[test]
fn appleseed_1_asserted_values() {
    let f = valid("valid/corpus/appleseedhq+appleseed/test_iesparser_1.ies");
    assert_eq!(f.photometric_type, PhotometricType::C);
    // "SymmetricHalvesX": horizontal angles 0..180.
    assert_eq!(span(&f.horizontal_angles), (0.0, 180.0));
    assert_eq!(f.keyword("TEST"), Some("LTL29483P14"));
    assert_eq!(f.input_watts, 170.0);
    assert_eq!(f.candela_multiplier, 0.184397039525045);
    assert_eq!(
        (f.vertical_angles.len(), f.horizontal_angles.len()),
        (73, 73)
    );
    assert_entries(
        &f,
        &[(3, 7.5)],
        &[(41, 102.5), (71, 177.5), (72, 180.0)],
        &[((0, 0), 4086.0), ((72, 72), 0.0)],
    );
}

#[test]
fn appleseed_2_asserted_values() {
    let f = valid("valid/corpus/appleseedhq+appleseed/test_iesparser_2.ies");
    assert_eq!(f.photometric_type, PhotometricType::B);
    assert_eq!(span(&f.horizontal_angles), (0.0, 90.0));
    assert_eq!(f.keyword("DISTRIBUTION"), Some("6 X 6"));
    assert_eq!(f.keyword("_LAMPPOSITION"), Some("0 , 0"));
    assert_eq!(f.candela_multiplier, 1.0);
    assert_entries(
        &f,
        &[(22, 0.0)],
        &[(2, 3.0)],
        &[((0, 3), 80.0), ((22, 44), 1.0)],
    );
}

#[test]
fn appleseed_3_parses() {
    let f = valid("valid/corpus/appleseedhq+appleseed/test_iesparser_3.ies");
    assert_eq!(
        (f.vertical_angles.len(), f.horizontal_angles.len()),
        (73, 30)
    );
}

#[test]
fn lidrs_annex_example_keeps_tilt_and_more() {
    let f = valid("valid/corpus/sammorrell+lidrs/iesna2002_example_typec.ies");
    assert_eq!(f.version, gonio_photometry::Version::Lm63_2002);
    assert_eq!(
        f.keyword("OTHER"),
        Some(
            "This luminaire is useful as an indirect flood\nand to reduce light pollution in down light applications."
        )
    );
    match &f.tilt {
        gonio_photometry::Tilt::Include(t) => {
            assert_eq!(t.geometry, 1);
            assert_eq!(t.angles.len(), 13);
            assert_eq!(t.angles[12], 180.0);
            assert_eq!(t.factors[1], 0.95);
        }
        other => panic!("{other:?}"),
    }
    assert_eq!((f.lamp_count, f.lumens_per_lamp), (1, 50000.0));
    assert_eq!(f.input_watts, 495.0);
    // Units type 1: feet.
    assert_eq!((f.width_m, f.length_m), (0.5 * 0.3048, 0.6 * 0.3048));
    assert_eq!(f.candela_at(2, 0), 100000.0);
}

#[test]
fn feet_are_converted_to_metres() {
    let f = valid("valid/corpus/dlippok+photometric-viewer/imperial_units.ies");
    assert_eq!(f.units, gonio_photometry::Units::Feet);
    // Header: width 0.12 ft, length 0.34 ft, height 0.56 ft.
    assert!((f.width_m - 0.12 * 0.3048).abs() < 1e-12);
    assert!((f.height_m - 0.56 * 0.3048).abs() < 1e-12);
}

#[test]
fn open_sweep_is_repaired_with_a_warning() {
    // 0..345 in 15° steps, no closing 360° plane.
    let f = valid("valid/corpus/mrdoob+three.js/06b4cfdc8805709e767b5e2e904be8ad.ies");
    assert!(
        f.warnings.iter().any(|w| w.message.contains("345")),
        "{:?}",
        f.warnings
    );
    let d = Distribution::from_ies(&f);
    // Continuous across φ = 0: just below 360° it tends to the 0° plane.
    for theta in [10f64, 30.0, 60.0] {
        let t = theta.to_radians();
        let a = d.intensity(t, 0.0);
        let b = d.intensity(t, (360.0f64 - 1e-9).to_radians());
        assert!((a - b).abs() <= 1e-6 * a.max(1.0), "{theta}: {a} vs {b}");
    }
}

#[test]
fn zonal_flux_agrees_with_an_independent_quadrature() {
    // The zonal sum averages four corners per cell; the quadrature integrates the bilinear
    // interpolant. They are different rules, so on coarse real grids (5° – 10° cells) they
    // differ by a fraction of a percent; a sweep expanded or mirrored wrongly would differ by
    // tens of percent.
    // The only coarse grid in the corpus is the LM-63 Annex example (22.5° vertical steps),
    // where the two rules legitimately differ by several percent; it gets 10 %.
    let mut worst: (f64, String) = (0.0, String::new());
    for p in ies_files(&fixtures().join("valid/corpus")) {
        let f = parse(&std::fs::read(&p).unwrap()).unwrap();
        let d = Distribution::from_ies(&f);
        let zonal = d.flux();
        let quad = quadrature_flux(|t, ph| d.intensity(t, ph), 360, 180);
        if zonal == 0.0 {
            assert!(quad.abs() < 1e-9, "{}", p.display());
            continue;
        }
        let rel = (zonal - quad).abs() / zonal;
        let step = f
            .vertical_angles
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(0.0, f64::max);
        let tolerance = if step <= 10.0 { 0.01 } else { 0.1 };
        assert!(
            rel < tolerance,
            "{}: zonal {zonal} vs quadrature {quad}",
            p.display()
        );
        if step <= 10.0 && rel > worst.0 {
            worst = (rel, p.display().to_string());
        }
    }
    eprintln!(
        "worst relative difference on fine grids: {} in {}",
        worst.0, worst.1
    );
}

#[test]
fn flux_matches_the_lumens_manufacturers_declare() {
    // Eleven absolute-photometry files state the luminaire's flux in their [LAMP] keyword as
    // "<lumens> lm,<watts> W" (written by the manufacturers' own software): an external figure.
    // The zonal sum of the tabulated grid agrees within 1 %; the largest gaps are the coarsest
    // grids (5° steps under a narrow beam), where any two integration rules differ that much.
    let mut checked = 0;
    let mut worst = 0.0f64;
    for p in ies_files(&fixtures().join("valid/corpus")) {
        let f = parse(&std::fs::read(&p).unwrap()).unwrap();
        let Some(lamp) = f.keyword("LAMP") else {
            continue;
        };
        let Some((lm, rest)) = lamp.split_once(" lm,") else {
            continue;
        };
        let declared: f64 = lm.trim().parse().unwrap();
        assert!(
            rest.trim().ends_with('W') && f.is_absolute(),
            "{}",
            p.display()
        );
        let flux = Distribution::from_ies(&f).flux();
        let rel = (flux - declared).abs() / declared;
        assert!(
            rel < 0.01,
            "{}: zonal {flux} lm, declared {declared} lm",
            p.display()
        );
        worst = worst.max(rel);
        checked += 1;
    }
    assert_eq!(checked, 11);
    eprintln!("worst gap to declared lumens: {:.3} %", 100.0 * worst);
}
