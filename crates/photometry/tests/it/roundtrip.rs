//! Conversions both ways keep the photometry: IES → EULUMDAT → IES and EULUMDAT → IES →
//! EULUMDAT keep the zonal flux within 0.01 % and every intensity on the original grid within
//! 0.1 %, for every type C file of both corpora.

use crate::common::*;
use gonio_photometry::{
    Distribution, Error, Format, PhotometricType, Photometry, read, to_eulumdat, to_ies,
};
use std::path::Path;

/// Worst relative differences (flux, grid intensity) of `b` against `a` on `a`'s grid;
/// intensities below 10⁻⁶ of the peak compare absolutely against that floor.
fn compare(a: &Distribution, b: &Distribution) -> (f64, f64) {
    let floor = 1e-6 * a.max_candela();
    let mut worst: f64 = 0.0;
    for &h in a.horizontal_angles_deg() {
        for &v in a.vertical_angles_deg() {
            let (x, y) = (
                a.intensity(v.to_radians(), h.to_radians()),
                b.intensity(v.to_radians(), h.to_radians()),
            );
            worst = worst.max((x - y).abs() / x.abs().max(floor).max(1e-300));
        }
    }
    ((a.flux() - b.flux()).abs() / a.flux().max(1e-300), worst)
}

fn check(p: &Path, original: &Photometry, via: Format) {
    let a = original.distribution();
    let first = match via {
        Format::Eulumdat => to_eulumdat(original, 0),
        Format::Ies => to_ies(original, 0),
    }
    .unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    let mid = read(first.as_bytes()).unwrap_or_else(|e| panic!("{}: {e}\n{first}", p.display()));
    assert_eq!(mid.format(), via, "{}", p.display());
    let back = match via {
        Format::Eulumdat => to_ies(&mid, 0),
        Format::Ies => to_eulumdat(&mid, 0),
    }
    .unwrap();
    let end = read(back.as_bytes()).unwrap();
    assert_eq!(end.format(), original.format(), "{}", p.display());
    for (step, d) in [
        ("once", mid.distribution()),
        ("and back", end.distribution()),
    ] {
        let (flux, grid) = compare(&a, &d);
        assert!(
            flux <= 1e-4 && grid <= 1e-3,
            "{} converted {step}: flux off by {flux:e}, an intensity by {grid:e}",
            p.display()
        );
    }
}

#[test]
fn ies_to_eulumdat_and_back_keeps_flux_and_grid() {
    let mut n = 0;
    for p in ies_files(&fixtures().join("valid")) {
        let original = read(&std::fs::read(&p).unwrap()).unwrap();
        let Photometry::Ies(f) = &original else {
            panic!("{}: not read as IES", p.display())
        };
        if f.photometric_type != PhotometricType::C {
            // EULUMDAT has C-planes only: types A and B are refused, not distorted.
            assert!(matches!(
                to_eulumdat(&original, 0),
                Err(Error::NotRepresentable { .. })
            ));
            continue;
        }
        check(&p, &original, Format::Eulumdat);
        n += 1;
    }
    assert!(n >= 60, "only {n} IES files converted");
}

#[test]
fn eulumdat_to_ies_and_back_keeps_flux_and_grid() {
    let files = ldt_files(&eulumdat_fixtures().join("valid"));
    for p in &files {
        let original = read(&std::fs::read(p).unwrap()).unwrap();
        check(p, &original, Format::Ies);
    }
    assert!(files.len() >= 40);
}

#[test]
fn every_lamp_set_survives_and_keeps_its_own_candela() {
    let p =
        eulumdat_fixtures().join("valid/corpus/dlippok+photometric-viewer/multiple_lamp_sets.ldt");
    let original = read(&std::fs::read(&p).unwrap()).unwrap();
    let again = read(to_eulumdat(&original, 1).unwrap().as_bytes()).unwrap();
    for set in 0..3 {
        let (flux, grid) = compare(
            &original.distribution_with(set).unwrap(),
            &again.distribution_with(set).unwrap(),
        );
        assert!(flux <= 1e-6 && grid <= 1e-6, "set {set}: {flux:e} {grid:e}");
    }
    // IES has one lamp set: the one chosen, 1200 lm for set 2, written as 2 lamps of 600 lm.
    let ies = to_ies(&original, 1).unwrap();
    let Photometry::Ies(f) = read(ies.as_bytes()).unwrap() else {
        panic!("not IES")
    };
    assert_eq!((f.lamp_count, f.lumens_per_lamp), (2, 600.0));
    assert!(f.keyword("OTHER").unwrap().contains("lamp set 2 of 3"));
}

#[test]
fn absolute_photometry_stays_absolute() {
    let p = fixtures().join("valid/corpus/dlippok+photometric-viewer/absolute_photometry.ies");
    let original = read(&std::fs::read(&p).unwrap()).unwrap();
    let Photometry::Eulumdat(f) = read(to_eulumdat(&original, 0).unwrap().as_bytes()).unwrap()
    else {
        panic!("not EULUMDAT")
    };
    assert!(f.lamp_sets[0].is_absolute());
    // The set's flux is the luminaire's, so LORL is 100 %.
    assert!((f.lorl_percent - 100.0).abs() < 1e-9);
    let Photometry::Ies(back) =
        read(to_ies(&Photometry::Eulumdat(f), 0).unwrap().as_bytes()).unwrap()
    else {
        panic!("not IES")
    };
    assert!(back.is_absolute());
}

/// A 90–270° sweep whose mirrored planes miss C0 (found by fuzzing: the EULUMDAT writer
/// listed a plane at 400°). Both writers now start at an added C0 plane; the intensity is
/// compared off the grid too, every 2.5° × 2.5°, since the added plane must not bend the
/// distribution between the planes either side of it. The fuzzer's file has equal planes on
/// both sides of C0, so a second file gives every plane its own values: there C0 lies 45° past
/// C315 (the mirror of C225) and 40° short of C40 (the mirror of C140), and only the right
/// weights reproduce the original between them.
#[test]
fn a_sweep_without_c0_converts_to_both_formats_unchanged() {
    let fuzzed = std::fs::read(fixtures().join("valid/sweep-90-270-without-c0.ies")).unwrap();
    let distinct = "IESNA:LM-63-2002\r\nTILT=NONE\r\n1 -1 1 3 5 1 2 0 0 0\r\n1 1 10\r\n\
                    0 45 90\r\n90 135 140 225 270\r\n\
                    1000 500 0\r\n900 450 10\r\n800 400 20\r\n700 300 30\r\n600 200 40\r\n";
    for (name, bytes) in [
        ("fuzzed", &fuzzed[..]),
        ("distinct planes", distinct.as_bytes()),
    ] {
        let original = read(bytes).unwrap();
        let a = original.distribution();
        assert!(
            !a.horizontal_angles_deg()
                .iter()
                .any(|h| h.rem_euclid(360.0) == 0.0),
            "{name}: the file no longer lacks a C0 plane"
        );
        let eulumdat = to_eulumdat(&original, 0).unwrap();
        let ies = to_ies(&original, 0).unwrap();
        let Photometry::Eulumdat(e) = read(eulumdat.as_bytes()).unwrap() else {
            panic!("{name}: not EULUMDAT")
        };
        assert_eq!(e.c_angles.first(), Some(&0.0), "{name}");
        assert!(
            e.c_angles.iter().all(|c| (0.0..360.0).contains(c)),
            "{name}"
        );
        for (format, b) in [
            ("EULUMDAT", Photometry::Eulumdat(e).distribution()),
            ("IES", read(ies.as_bytes()).unwrap().distribution()),
        ] {
            let mut worst: f64 = 0.0;
            for i in 0..=144 {
                for k in 0..=36 {
                    let (phi, theta) = (
                        (2.5 * f64::from(i)).to_radians(),
                        (2.5 * f64::from(k)).to_radians(),
                    );
                    worst = worst.max((a.intensity(theta, phi) - b.intensity(theta, phi)).abs());
                }
            }
            // Values are written with 7 significant digits: 1000 cd to within 5·10⁻⁴ cd.
            assert!(
                worst <= 1e-3,
                "{name} as {format}: an intensity differs by {worst} cd"
            );
            let flux = (a.flux() - b.flux()).abs() / a.flux();
            assert!(flux <= 1e-6, "{name} as {format}: flux differs by {flux:e}");
        }
    }
}
