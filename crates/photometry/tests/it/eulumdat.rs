//! EULUMDAT: every corpus file reads, every hand-made file gives its hand-computed flux and
//! intensities, the same luminaire written as IES and as EULUMDAT gives the same distribution,
//! and every broken file fails with the error (and the line) expected of it.

use crate::common::*;
use gonio_photometry::{
    Distribution, Error, EulumdatFile, Format, Photometry, Symmetry, read, to_eulumdat,
};
use std::f64::consts::PI;
use std::path::Path;

fn eulumdat(p: &Path) -> EulumdatFile {
    match read(&std::fs::read(p).unwrap()) {
        Ok(Photometry::Eulumdat(f)) => f,
        Ok(other) => panic!("{}: read as {:?}", p.display(), other.format()),
        Err(e) => panic!("{}: {e}", p.display()),
    }
}

fn close(x: f64, want: f64, rel: f64) -> bool {
    (x - want).abs() <= rel * want.abs().max(1e-12)
}

#[test]
fn every_corpus_file_reads_and_real_ones_match_their_stated_lorl_and_dff() {
    let files = ldt_files(&eulumdat_fixtures().join("valid/corpus"));
    assert_eq!(files.len(), 25, "the corpus has 25 EULUMDAT files");
    let mut symmetries = std::collections::BTreeSet::new();
    let mut real = 0;
    for p in &files {
        let f = eulumdat(p);
        symmetries.insert(f.symmetry.isym());
        let dist = Distribution::from_eulumdat(&f, 0).unwrap();
        let flux = dist.flux();
        assert!(flux > 0.0, "{}", p.display());
        // The dlippok files are synthetic (their stated LORL and DFF are placeholders); the
        // eulumdat-py samples are manufacturers' files, whose LORL × lamp flux is the
        // luminaire flux by the manufacturer's own integration and whose DFF is stated
        // likewise: the zonal sum over the same grid agrees closely (grids of 1°–15°).
        if !p.to_string_lossy().contains("eulumdat-py") {
            continue;
        }
        let set = &f.lamp_sets[0];
        let stated = f.lorl_percent / 100.0 * set.flux_lm;
        assert!(
            close(flux, stated, 0.005),
            "{}: zonal flux {flux:.1} lm, stated LORL {} % of {} lm = {stated:.1} lm",
            p.display(),
            f.lorl_percent,
            set.flux_lm
        );
        let dff = 100.0 * dist.downward_flux().unwrap() / flux;
        assert!(
            (dff - f.dff_percent).abs() <= 0.5,
            "{}: DFF {dff:.2} %, stated {} %",
            p.display(),
            f.dff_percent
        );
        real += 1;
    }
    assert_eq!(real, 10);
    assert_eq!(symmetries.into_iter().collect::<Vec<_>>(), [0, 1, 2, 3, 4]);
}

#[test]
fn corpus_details_read_as_written() {
    let dir = eulumdat_fixtures().join("valid/corpus");
    // sample5: UTF-8 byte order mark before `ERCO GmbH`.
    let f = eulumdat(&dir.join("123VincentB+eulumdat-py/sample5.ldt"));
    assert_eq!(f.company, "ERCO GmbH");
    assert_eq!((f.symmetry, f.mc, f.ng), (Symmetry::Rotational, 1, 91));
    // sample7: empty first line, 360 × 181, no symmetry.
    let f = eulumdat(&dir.join("123VincentB+eulumdat-py/sample7.ldt"));
    assert_eq!(f.company, "");
    assert_eq!((f.symmetry, f.mc, f.ng), (Symmetry::None, 360, 181));
    assert_eq!(f.intensities.len(), 360 * 181);
    // sample1: two lamp sets, 1983 lm and 2643 lm; the second is selectable.
    let f = eulumdat(&dir.join("123VincentB+eulumdat-py/sample1.ldt"));
    assert_eq!(f.lamp_sets.len(), 2);
    assert_eq!(
        (f.lamp_sets[0].flux_lm, f.lamp_sets[1].flux_lm),
        (1983.0, 2643.0)
    );
    let one = Distribution::from_eulumdat(&f, 0).unwrap().flux();
    let two = Distribution::from_eulumdat(&f, 1).unwrap().flux();
    assert!(close(two / one, 2643.0 / 1983.0, 1e-12));
    // dlippok multiple_lamp_sets: three alternatives, 500, 1200 and 500 lm.
    let f = eulumdat(&dir.join("dlippok+photometric-viewer/multiple_lamp_sets.ldt"));
    let fluxes: Vec<f64> = f.lamp_sets.iter().map(|s| s.flux_lm).collect();
    assert_eq!(fluxes, [500.0, 1200.0, 500.0]);
    assert_eq!(f.lamp_sets[1].count, 2);
    assert_eq!(f.lamp_sets[1].lamp_type, "Double Lamp");
    assert_eq!(f.lamp_sets[2].colour, "5000");
    // sample9: non-equidistant γ angles (Dg = 0).
    let f = eulumdat(&dir.join("123VincentB+eulumdat-py/sample9.ldt"));
    assert_eq!(f.dg, 0.0);
    // dlippok absolute: a negative number of lamps.
    let f = eulumdat(&dir.join("dlippok+photometric-viewer/absolute.ldt"));
    assert!(f.lamp_sets[0].is_absolute());
    let p = Photometry::Eulumdat(f);
    assert_eq!(p.lamp_lumens(0), None);
    assert_eq!(p.summary(0).unwrap().lor, None);
}

/// The intensities the symmetry fixtures encode at θ = 90°, for φ = 0°, 90°, 180°, 270°.
fn at_horizon(d: &Distribution) -> [f64; 4] {
    [0.0, 90.0, 180.0, 270.0].map(|phi: f64| d.intensity(PI / 2.0, phi.to_radians()))
}

/// What each hand-made valid file must give. The symmetry files all have γ = 0°, 90°, 180°
/// with 100 cd at γ 0 and 0 at γ 180, and `b` cd at γ 90 in plane C0/C90/C180/C270; every
/// zonal cell then weighs 1 sr/rad per band (cos 0° − cos 90° = cos 90° − cos 180° = 1), a
/// cell between planes i and j holds 50 + (bᵢ + bⱼ)/2 cd on average over both bands, so four
/// 90° cells give (π/2)·(4·50 + Σb).
fn check_valid(name: &str, f: &EulumdatFile) {
    let d = Distribution::from_eulumdat(f, 0).unwrap();
    let flux = d.flux();
    let expect = |want: f64| {
        assert!(
            close(flux, want, 1e-12),
            "{name}: flux {flux}, expected {want}"
        );
    };
    let horizon = |want: [f64; 4]| {
        let got = at_horizon(&d);
        for (g, w) in got.iter().zip(want) {
            assert!(
                close(*g, w, 1e-12),
                "{name}: at θ 90° {got:?}, expected {want:?}"
            );
        }
    };
    let base = 400.0 * PI; // isym1.ldt: 2 lamps, 2000 lm in all: 200/100/0 cd.
    match name {
        "isym0.ldt" => {
            assert_eq!(f.symmetry, Symmetry::None);
            expect(PI / 2.0 * (200.0 + 80.0 + 40.0 + 20.0 + 60.0));
            horizon([80.0, 40.0, 20.0, 60.0]);
        }
        "isym0-non-equidistant.ldt" => {
            // Planes C0, C90, C180 (Dc = 0): the last cell runs C180–C360, π wide.
            expect(PI / 2.0 * (50.0 + 60.0) + PI / 2.0 * (50.0 + 30.0) + PI * (50.0 + 50.0));
            assert!(close(d.intensity(PI / 2.0, 1.5 * PI), 50.0, 1e-12));
        }
        "isym1.ldt" | "conversion-factor.ldt" => {
            // The lamp line's 2000 lm is the set's total: not × 2 lamps again. The conversion
            // factor 2 with 1000 lm gives the same candela.
            expect(base);
            assert!(close(d.intensity(0.0, 1.0), 200.0, 1e-12));
        }
        "isym1-gamma-non-equidistant.ldt" => {
            let c30 = 0.75f64.sqrt();
            expect(2.0 * PI * (100.0 * (1.0 - c30) + 75.0 * c30 + 25.0));
        }
        "isym2.ldt" => {
            expect(PI / 2.0 * (200.0 + 80.0 + 40.0 + 20.0 + 40.0));
            horizon([80.0, 40.0, 20.0, 40.0]);
        }
        "isym3.ldt" => {
            // Stored C270, C0, C90: C180 mirrors C0 about the C90–C270 plane.
            expect(PI / 2.0 * (200.0 + 80.0 + 40.0 + 80.0 + 60.0));
            horizon([80.0, 40.0, 80.0, 60.0]);
        }
        "isym4.ldt" => {
            expect(PI / 2.0 * (200.0 + 80.0 + 40.0 + 80.0 + 40.0));
            horizon([80.0, 40.0, 80.0, 40.0]);
        }
        "variant-crlf.ldt"
        | "variant-cr-only.ldt"
        | "variant-comma-decimals.ldt"
        | "variant-trailing-blank-lines.ldt"
        | "variant-numbers-on-one-line.ldt"
        | "variant-padded-numbers.ldt" => {
            assert!(f.warnings.is_empty(), "{name}: {:?}", f.warnings);
            assert_eq!(f.luminaire_name, "Hand-made luminaire", "{name}");
            assert_eq!(f.direct_ratios, [0.5; 10], "{name}");
            expect(base);
        }
        "variant-latin1.ldt" | "variant-utf8-bom.ldt" => {
            assert_eq!(f.company, "Leuchten für Büro GmbH");
            expect(base);
        }
        "variant-missing-text.ldt" => {
            assert_eq!((f.company.as_str(), f.luminaire_name.as_str()), ("", ""));
            expect(base);
        }
        "lamp-sets-alternatives.ldt" => {
            // 1000 lm by default; the 3000 lm alternative triples it (not 4000 lm in sum).
            expect(200.0 * PI);
            let three = Distribution::from_eulumdat(f, 1).unwrap().flux();
            assert!(close(three, 600.0 * PI, 1e-12), "{three}");
            assert_eq!(
                Distribution::from_eulumdat(f, 2),
                Err(Error::LampSetOutOfRange {
                    requested: 3,
                    available: 2
                })
            );
        }
        "absolute.ldt" => {
            expect(200.0 * PI);
            let p = Photometry::Eulumdat(f.clone());
            let s = p.summary(0).unwrap();
            assert_eq!((s.lamp_lumens, s.lor), (None, None));
        }
        other => panic!("valid fixture {other} has no expectation in tests/it/eulumdat.rs"),
    }
}

#[test]
fn hand_made_valid_files_give_their_hand_computed_flux() {
    let mut n = 0;
    for p in ldt_files(&eulumdat_fixtures().join("valid")) {
        if p.components().any(|c| c.as_os_str() == "corpus") {
            continue;
        }
        check_valid(p.file_name().unwrap().to_str().unwrap(), &eulumdat(&p));
        n += 1;
    }
    assert!(n >= 19, "only {n} hand-made valid EULUMDAT fixtures");
}

/// The error each broken file must give, and a piece of its message.
fn check_invalid(name: &str, e: &Error) {
    let msg = e.to_string();
    let (ok, needle) = match name {
        "empty.ldt" => (matches!(e, Error::Empty), "empty"),
        "truncated.ldt" => (
            matches!(
                e,
                Error::TableTruncated {
                    expected: 16,
                    found: 13,
                    ..
                }
            ),
            "looks truncated",
        ),
        "header-truncated.ldt" => (
            matches!(e, Error::UnexpectedEnd { line: 11, .. }),
            "the file name (line 11)",
        ),
        "isym-unknown.ldt" => (
            matches!(
                e,
                Error::UnknownIndicator {
                    line: 3,
                    column: 1,
                    value: 5,
                    ..
                }
            ),
            "symmetry indicator Isym 5",
        ),
        "ityp-unknown.ldt" => (
            matches!(
                e,
                Error::UnknownIndicator {
                    line: 2,
                    value: 7,
                    ..
                }
            ),
            "type indicator Ityp 7",
        ),
        "mc-too-many.ldt" => (
            matches!(
                e,
                Error::LimitExceeded {
                    line: 4,
                    value: 722,
                    max: 721,
                    ..
                }
            ),
            "at most 721",
        ),
        "ng-too-many.ldt" => (
            matches!(
                e,
                Error::LimitExceeded {
                    line: 6,
                    value: 362,
                    max: 361,
                    ..
                }
            ),
            "at most 361",
        ),
        "mc-not-multiple.ldt" => (
            matches!(e, Error::SymmetryMismatch { line: 4, .. }),
            "multiple of 4, not 6",
        ),
        "symmetry-angles.ldt" => (
            matches!(
                e,
                Error::SymmetryMismatch {
                    line: 45,
                    column: 1,
                    ..
                }
            ),
            "C angle 3 of 4 to be 180°, but it is 170°",
        ),
        "extra-values.ldt" => (
            matches!(
                e,
                Error::ExtraValues {
                    line: 59,
                    extra: 3,
                    ..
                }
            ),
            "3 planes × 3 intensities",
        ),
        "c-not-ascending.ldt" => (
            matches!(
                e,
                Error::NotAscending {
                    line: 45,
                    index: 3,
                    ..
                }
            ),
            "C angles must ascend",
        ),
        "gamma-not-ascending.ldt" => (
            matches!(
                e,
                Error::NotAscending {
                    line: 46,
                    index: 3,
                    ..
                }
            ),
            "γ angles must ascend",
        ),
        "gamma-out-of-range.ldt" => (
            matches!(e, Error::AngleOutOfRange { line: 46, .. }),
            "γ angle 190° is outside 0°..180°",
        ),
        "c-out-of-range.ldt" => (
            matches!(e, Error::AngleOutOfRange { line: 46, .. }),
            "C angle 370° is outside 0°..360°",
        ),
        "lamp-sets-exceed-lines.ldt" => (
            matches!(
                e,
                Error::LampSetsExceedLines {
                    line: 26,
                    sets: 50,
                    ..
                }
            ),
            "50 lamp sets",
        ),
        "no-lamp-set.ldt" => (
            matches!(e, Error::CountNotPositive { line: 26, .. }),
            "number of lamp sets",
        ),
        "negative-intensity.ldt" => (
            matches!(
                e,
                Error::NegativeIntensity {
                    line: 54,
                    column: 1,
                    ..
                }
            ),
            "intensity -40 cd/klm in plane C90° at γ 90°",
        ),
        "text-intensity.ldt" => (
            matches!(e, Error::ExpectedNumber { line: 54, .. }),
            "but found `n/a`",
        ),
        "fractional-mc.ldt" => (
            matches!(e, Error::NotWholeNumber { line: 4, .. }),
            "whole number, not 4.5",
        ),
        "counts-exceed-file.ldt" => (
            matches!(e, Error::CountTooLarge { line: 4, .. }),
            "720 C-planes",
        ),
        "negative-lamp-flux.ldt" => (
            matches!(e, Error::NegativeFactor { line: 29, .. }),
            "total lamp flux of lamp set 1",
        ),
        "header-not-a-number.ldt" => (
            matches!(
                e,
                Error::ExpectedNumber {
                    line: 5,
                    column: 1,
                    ..
                }
            ),
            "distance between C-planes Dc",
        ),
        "not-photometry.ldt" => (
            matches!(e, Error::UnknownFormat { line: 2, .. }),
            "neither an IES LM-63 file",
        ),
        "image-named-ldt.ldt" => (
            matches!(e, Error::NotPhotometry { .. }),
            "this is a PNG image",
        ),
        // 1e10 cd/klm × 1e300 lm / 1000 × conversion factor 2: each number finite, their
        // product not (without the check the fuzz targets' finite-flux invariant fails).
        "intensity-too-large.ldt" => (
            matches!(
                e,
                Error::IntensityTooLarge {
                    line: 47,
                    column: 1,
                    value: 1e10,
                    factor: 2e297,
                    ..
                }
            ),
            "lamp set 1's flux / 1000 × the conversion factor",
        ),
        other => panic!("invalid fixture {other} has no expectation in tests/it/eulumdat.rs"),
    };
    assert!(ok, "{name}: wrong error: {e:?}");
    assert!(msg.contains(needle), "{name}: `{msg}` lacks `{needle}`");
    if !matches!(e, Error::Empty | Error::NotPhotometry { .. }) {
        assert!(msg.starts_with("line "), "{name}: {msg}");
    }
}

#[test]
fn broken_files_fail_with_line_column_and_what_was_expected() {
    let files = ldt_files(&eulumdat_fixtures().join("invalid"));
    for p in &files {
        let Err(e) = read(&std::fs::read(p).unwrap()) else {
            panic!("{} was read", p.display())
        };
        check_invalid(p.file_name().unwrap().to_str().unwrap(), &e);
    }
    assert!(files.len() >= 12, "only {} broken files", files.len());
}

/// Every grid point of `a` and a few points between them read the same in `b`.
fn same_at_grid(a: &Distribution, b: &Distribution, what: &str) {
    assert_eq!(
        a.horizontal_angles_deg(),
        b.horizontal_angles_deg(),
        "{what}"
    );
    assert_eq!(a.vertical_angles_deg(), b.vertical_angles_deg(), "{what}");
    for &h in a.horizontal_angles_deg() {
        for &v in a.vertical_angles_deg() {
            let (t, p) = (v.to_radians(), h.to_radians());
            assert_eq!(a.intensity(t, p), b.intensity(t, p), "{what} at C{h} γ{v}");
            let (t, p) = (t + 0.1, p + 0.2);
            assert!(close(a.intensity(t, p), b.intensity(t, p), 1e-12), "{what}");
        }
    }
    assert!(close(a.flux(), b.flux(), 1e-12), "{what}");
}

#[test]
fn the_same_luminaire_as_ies_and_eulumdat_is_the_same_distribution() {
    let v = [0.0, 90.0, 180.0];
    // b at γ 90 per plane, as in the EULUMDAT fixtures (100 cd at γ 0, 0 at γ 180).
    let cd = |b: f64| {
        move |_h: f64, vv: f64| {
            if vv == 0.0 {
                100.0
            } else if vv == 90.0 {
                b
            } else {
                0.0
            }
        }
    };
    let plane = |pairs: &'static [(f64, f64)]| {
        move |h: f64, vv: f64| cd(pairs.iter().find(|p| p.0 == h).unwrap().1)(h, vv)
    };
    // (file, IES horizontal angle → b): the IES file stores the sweep LM-63 has for it.
    let cases: [(&str, &'static [(f64, f64)]); 4] = [
        (
            "isym0.ldt",
            &[
                (0.0, 80.0),
                (90.0, 40.0),
                (180.0, 20.0),
                (270.0, 60.0),
                (360.0, 80.0),
            ],
        ),
        ("isym2.ldt", &[(0.0, 80.0), (90.0, 40.0), (180.0, 20.0)]),
        ("isym3.ldt", &[(90.0, 40.0), (180.0, 80.0), (270.0, 60.0)]),
        ("isym4.ldt", &[(0.0, 80.0), (90.0, 40.0)]),
    ];
    for (name, pairs) in cases {
        let h: Vec<f64> = pairs.iter().map(|p| p.0).collect();
        let ies = Distribution::from_ies(
            &gonio_photometry::parse(type_c(&v, &h, plane(pairs)).as_bytes()).unwrap(),
        );
        let ldt = Distribution::from_eulumdat(
            &eulumdat(&eulumdat_fixtures().join("valid").join(name)),
            0,
        )
        .unwrap();
        same_at_grid(&ies, &ldt, name);
    }
    let ies = Distribution::from_ies(
        &gonio_photometry::parse(
            type_c(&v, &[0.0], |_, vv| {
                [200.0, 100.0, 0.0][(vv / 90.0) as usize]
            })
            .as_bytes(),
        )
        .unwrap(),
    );
    let ldt =
        Distribution::from_eulumdat(&eulumdat(&eulumdat_fixtures().join("valid/isym1.ldt")), 0)
            .unwrap();
    same_at_grid(&ies, &ldt, "isym1.ldt");
}

#[test]
fn the_writer_picks_the_tightest_exact_symmetry() {
    for (name, isym) in [
        ("isym0.ldt", 0),
        ("isym1.ldt", 1),
        ("isym2.ldt", 2),
        ("isym3.ldt", 3),
        ("isym4.ldt", 4),
    ] {
        let p =
            read(&std::fs::read(eulumdat_fixtures().join("valid").join(name)).unwrap()).unwrap();
        let again = eulumdat_text(&to_eulumdat(&p, 0).unwrap());
        assert_eq!(again.symmetry.isym(), isym, "{name}");
        // And from the IES rendering of the same luminaire.
        let ies = gonio_photometry::to_ies(&p, 0).unwrap();
        let via_ies = read(ies.as_bytes()).unwrap();
        assert_eq!(via_ies.format(), Format::Ies);
        assert_eq!(
            eulumdat_text(&to_eulumdat(&via_ies, 0).unwrap())
                .symmetry
                .isym(),
            isym,
            "{name} via IES"
        );
    }
}

fn eulumdat_text(s: &str) -> EulumdatFile {
    match read(s.as_bytes()) {
        Ok(Photometry::Eulumdat(f)) => f,
        other => panic!("{other:?}\n{s}"),
    }
}
