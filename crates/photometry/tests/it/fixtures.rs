//! Walks `fixtures/ies/valid` and `fixtures/ies/invalid`: everything under `valid/` parses and
//! everything under `invalid/` fails. The hand-made files (one per quirk or failure) each have
//! an expectation below, and the walk fails if a file has none, so no fixture goes unchecked.

use crate::common::*;
use gonio_photometry::{Distribution, Error, IesFile, PhotometricType, Tilt, Version, parse};
use std::f64::consts::PI;

/// Flux of the base distribution most valid fixtures encode: one plane, θ = 0/45/90°,
/// 1000/500/0 cd. Zonal by hand: 2π [ (1000+500)/2 · (cos 0 − cos 45°) + (500+0)/2 · (cos 45° − cos 90°) ].
fn base_flux() -> f64 {
    let c45 = 0.5f64.sqrt();
    2.0 * PI * (750.0 * (1.0 - c45) + 250.0 * c45)
}

/// What a valid hand-made fixture must produce, beyond parsing.
fn check_valid(name: &str, f: &IesFile) {
    let flux = Distribution::from_ies(f).flux();
    let close = |x: f64, want: f64| (x - want).abs() <= 1e-9 * want.abs().max(1.0);
    let base = base_flux();
    let expect_flux =
        |want: f64| assert!(close(flux, want), "{name}: flux {flux}, expected {want}");
    let no_warnings = || {
        assert!(
            f.warnings.is_empty(),
            "{name}: unexpected warnings {:?}",
            f.warnings
        )
    };
    let warned = |needle: &str| {
        assert!(
            f.warnings.iter().any(|w| w.message.contains(needle)),
            "{name}: no warning about {needle}: {:?}",
            f.warnings
        )
    };
    match name {
        "header-none-1986.ies" | "header-unknown-first-line.ies" => {
            assert_eq!(f.version, Version::Lm63_1986);
            warned("no LM-63 header");
            expect_flux(base);
        }
        "header-only-tilt.ies" => {
            assert_eq!(f.version, Version::Lm63_1986);
            expect_flux(base);
        }
        "header-iesna91.ies" => {
            assert_eq!(f.version, Version::Lm63_1991);
            no_warnings();
            expect_flux(base);
        }
        "header-1995.ies" => {
            assert_eq!(f.version, Version::Lm63_1995);
            expect_flux(base);
        }
        "header-2002.ies" | "header-2002-spaces.ies" => {
            assert_eq!(f.version, Version::Lm63_2002);
            assert_eq!(f.keyword("TEST"), Some("gonio fixture"));
            no_warnings();
            expect_flux(base);
        }
        "header-2019.ies" => {
            assert_eq!(f.version, Version::Lm63_2019);
            // The middle number is the file generation type, never a factor.
            assert_eq!(f.file_generation_type(), Some(1.10001));
            expect_flux(base);
        }
        "keywords-forms.ies" => {
            assert_eq!(f.keyword("LUMCAT"), Some("NO-SPACE-1"));
            assert_eq!(f.keyword("_USERKEY"), Some("user value"));
            assert_eq!(
                f.keyword("OTHER"),
                Some("first line\nsecond line\nthird line")
            );
            assert!(f.keyword("MORE").is_none());
            let keys: Vec<&str> = f.keywords.iter().map(|k| k.key.as_str()).collect();
            assert_eq!(keys, ["TEST", "MANUFAC", "LUMCAT", "_USERKEY", "OTHER"]);
            expect_flux(base);
        }
        "keywords-latin1.ies" => {
            assert_eq!(
                f.keyword("LUMINAIRE"),
                Some("Pendelleuchte für Büro, 30° Abstrahlwinkel")
            );
            expect_flux(base);
        }
        "keywords-utf8-bom.ies" => {
            assert_eq!(f.version, Version::Lm63_2002);
            assert_eq!(f.keyword("LUMINAIRE"), Some("Leuchte für Büro"));
            no_warnings();
            expect_flux(base);
        }
        "encoding-utf16le.ies" | "encoding-utf16be.ies" => {
            assert_eq!(f.version, Version::Lm63_2002);
            assert_eq!(f.keyword("LUMINAIRE"), Some("Leuchte für Büro"));
            warned("UTF-16");
            expect_flux(base);
        }
        "keywords-mention-tilt.ies" => {
            assert_eq!(f.tilt, Tilt::None);
            assert!(f.keyword("OTHER").unwrap().contains("TILT=lamp.tlt"));
            expect_flux(base);
        }
        "tilt-include.ies" => {
            let Tilt::Include(t) = &f.tilt else {
                panic!("{name}: {:?}", f.tilt)
            };
            assert_eq!((t.geometry, t.angles.len(), t.factors[6]), (1, 7, 0.8));
            // Tilt factors describe a tilted installation; the photometry itself is unchanged.
            expect_flux(base);
        }
        "tilt-file.ies" => {
            assert_eq!(f.tilt, Tilt::File("tilt-file.tlt".into()));
            expect_flux(base);
        }
        "numbers-crlf.ies"
        | "numbers-cr-only.ies"
        | "numbers-mixed-separators.ies"
        | "numbers-one-per-line.ies"
        | "numbers-wrapped-anywhere.ies"
        | "numbers-forms.ies"
        | "trailing-end.ies"
        | "trailing-whitespace.ies" => {
            no_warnings();
            assert_eq!(f.vertical_angles, [0.0, 45.0, 90.0], "{name}");
            assert_eq!(f.input_watts, 10.0, "{name}");
            expect_flux(base);
        }
        "trailing-text.ies" => {
            warned("text after the last candela value");
            expect_flux(base);
        }
        "units-feet.ies" => {
            // 1 × 2 × 0.5 ft.
            assert!(
                close(f.width_m, 0.3048) && close(f.length_m, 0.6096) && close(f.height_m, 0.1524)
            );
            expect_flux(base);
        }
        "factors-multiplier-ballast.ies" => expect_flux(2.0 * 0.75 * base),
        "factors-1991-ballast-lamp.ies" => expect_flux(0.8 * base),
        "factors-1995-future-use.ies" => expect_flux(base),
        "relative-photometry.ies" => {
            assert_eq!(f.lamp_lumens(), Some(2000.0));
            expect_flux(base);
        }
        "sweep-quadrant.ies" | "sweep-bilateral.ies" | "sweep-90-270.ies" | "sweep-full.ies" => {
            no_warnings();
            expect_flux(base);
        }
        "sweep-90-270-without-c0.ies" => {
            // Found by `cargo xtask fuzz ies`: 90 135 140 225 270 mirrored about C270 gives
            // planes 40 … 320° and no C0. All planes 1000/500/0 cd but C270's 90° value, 2 cd:
            // the two 45° cells beside C270 in the 45–90° band gain a mean of 2/4 cd each,
            // 2 · (2/4) · π/4 · (cos 45° − cos 90°) lm over the base. Its first line is a
            // fuzzer's mutation of a header.
            warned("is no LM-63 header");
            expect_flux(base + 2.0 * 0.5 * PI / 4.0 * 0.5f64.sqrt());
        }
        "sweep-open.ies" => {
            warned("without the closing 360° plane");
            expect_flux(base);
        }
        "vertical-upper-only.ies" => {
            // Measured 90–180° only: all of it goes up, and θ < 90° is dark.
            expect_flux(base);
            assert_eq!(Distribution::from_ies(f).downward_flux(), Some(0.0));
            assert_eq!(Distribution::from_ies(f).intensity(0.5, 0.0), 0.0);
        }
        "type-b.ies" | "type-b-lateral-symmetric.ies" | "type-a.ies" => {
            // 1000 cd at the axis, 0 at the four neighbours 90° away: each of the four cells
            // has one lit corner, 250 cd mean × π/2 · (sin 90° − sin 0°).
            expect_flux(4.0 * 250.0 * PI / 2.0);
            let want = if name == "type-a.ies" {
                PhotometricType::A
            } else {
                PhotometricType::B
            };
            assert_eq!(f.photometric_type, want);
        }
        other => panic!("valid fixture {other} has no expectation in tests/it/fixtures.rs"),
    }
}

/// Which error an invalid hand-made fixture must give.
fn check_invalid(name: &str, e: &Error) {
    let msg = e.to_string();
    let ok = match name {
        "empty.ies" => matches!(e, Error::Empty),
        "no-tilt.ies" => matches!(e, Error::MissingTilt { .. }),
        "text-instead-of-number.ies" => matches!(
            e,
            Error::ExpectedNumber {
                line: 6,
                column: 3,
                ..
            }
        ),
        "truncated.ies" => matches!(
            e,
            Error::Truncated {
                expected: 7,
                found: 6,
                ..
            }
        ),
        "header-numbers-end.ies" => matches!(e, Error::UnexpectedEnd { .. }),
        "huge-count.ies" => matches!(
            e,
            Error::CountTooLarge {
                needed: 4_000_000_001,
                ..
            }
        ),
        "zero-count.ies" => matches!(e, Error::CountNotPositive { .. }),
        "fractional-count.ies" => matches!(e, Error::NotWholeNumber { .. }),
        "unknown-photometric-type.ies" => matches!(e, Error::UnknownPhotometricType { .. }),
        "unknown-units.ies" => matches!(e, Error::UnknownUnitsType { .. }),
        "negative-multiplier.ies" | "negative-ballast-factor.ies" | "negative-lamp-count.ies" => {
            matches!(e, Error::NegativeFactor { .. })
        }
        "vertical-not-ascending.ies" => matches!(e, Error::NotAscending { index: 3, .. }),
        "vertical-count-mismatch.ies" => matches!(
            e,
            Error::VerticalCountMismatch {
                expected: 4,
                found: 3,
                ..
            }
        ),
        "vertical-out-of-range.ies" => matches!(e, Error::AngleOutOfRange { kind: 'C', .. }),
        "vertical-out-of-range-type-b.ies" => matches!(e, Error::AngleOutOfRange { kind: 'B', .. }),
        "horizontal-not-ascending.ies" => {
            matches!(e, Error::NotAscending { .. }) && msg.contains("horizontal")
        }
        "horizontal-out-of-range.ies" => {
            matches!(e, Error::AngleOutOfRange { .. }) && msg.contains("horizontal")
        }
        "sweep-unsupported.ies" | "sweep-type-b-from-10.ies" => {
            matches!(e, Error::UnsupportedSweep { .. })
        }
        "negative-candela.ies" => matches!(
            e,
            Error::NegativeCandela {
                line: 9,
                column: 6,
                ..
            }
        ),
        "number-too-large.ies" => matches!(e, Error::NotFinite { .. }),
        "tilt-bad-geometry.ies" => matches!(e, Error::UnknownTiltGeometry { .. }),
        // Each number finite, their product not: without the check the `ies` fuzz target's
        // invariants (finite intensities and flux) fail on it.
        "intensity-too-large.ies" => matches!(
            e,
            Error::IntensityTooLarge {
                line: 8,
                column: 4,
                value: 1e300,
                factor: 1e10,
                ..
            }
        ),
        other => panic!("invalid fixture {other} has no expectation in tests/it/fixtures.rs"),
    };
    assert!(ok, "{name}: wrong error: {e:?}");
    // Every message that points at a token says where.
    if !matches!(e, Error::Empty | Error::MissingTilt { .. }) {
        assert!(msg.starts_with("line "), "{name}: {msg}");
    }
}

#[test]
fn valid_fixtures_parse_and_read_right() {
    let files = ies_files(&fixtures().join("valid"));
    let mut hand_made = 0;
    for p in &files {
        let f =
            parse(&std::fs::read(p).unwrap()).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        if !p.components().any(|c| c.as_os_str() == "corpus") {
            check_valid(p.file_name().unwrap().to_str().unwrap(), &f);
            hand_made += 1;
        }
    }
    assert!(hand_made >= 30, "only {hand_made} hand-made valid fixtures");
}

#[test]
fn invalid_fixtures_fail_with_the_right_error() {
    let files = ies_files(&fixtures().join("invalid"));
    let mut hand_made = 0;
    for p in &files {
        let Err(e) = parse(&std::fs::read(p).unwrap()) else {
            panic!("{} parsed", p.display())
        };
        if !p.components().any(|c| c.as_os_str() == "corpus") {
            check_invalid(p.file_name().unwrap().to_str().unwrap(), &e);
            hand_made += 1;
        }
    }
    assert!(
        hand_made >= 20,
        "only {hand_made} hand-made invalid fixtures"
    );
}
