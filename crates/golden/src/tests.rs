//! The check's contract: a missing reference fails unless updating, updating writes it, a
//! different picture fails and leaves the two diagnostic files, the same picture passes.

use super::*;
use gonio_testkit::file_names;

/// A horizontal grey ramp with a red square: enough structure for FLIP to see a change.
fn picture(w: u32, h: u32) -> RgbImage {
    RgbImage::from_fn(w, h, |x, y| {
        let g = (x * 255 / (w - 1)) as u8;
        if (8..24).contains(&x) && (8..24).contains(&y) {
            image::Rgb([220, 30, 30])
        } else {
            image::Rgb([g, g, g])
        }
    })
}

/// A scratch folder holding `name`, the test picture (64 × 48) saved as a reference: the folder,
/// the reference's path and the picture.
fn saved_reference(name: &str) -> (tempfile::TempDir, PathBuf, RgbImage) {
    let dir = tempfile::tempdir().unwrap();
    let reference = dir.path().join(name);
    let img = picture(64, 48);
    img.save(&reference).unwrap();
    (dir, reference, img)
}

#[test]
fn a_missing_reference_fails_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let reference = dir.path().join("reference.png");
    let e = Golden::new(&reference)
        .update(false)
        .check(&picture(64, 48))
        .unwrap_err();
    assert!(
        matches!(&e, Error::Missing { reference: r } if r == &reference),
        "{e:?}"
    );
    let text = e.to_string();
    assert!(
        text.contains("reference.png") && text.contains("UPDATE_GOLDEN=1"),
        "{text}"
    );
    assert_eq!(file_names(dir.path()), Vec::<String>::new());
}

#[test]
fn updating_writes_the_missing_reference_and_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let reference = dir.path().join("sub/reference.png");
    let img = picture(64, 48);
    let outcome = Golden::new(&reference).update(true).check(&img).unwrap();
    assert_eq!(
        outcome,
        Outcome::Written {
            reference: reference.clone()
        }
    );
    // The file is a PNG of exactly these pixels, and now the check passes without updating.
    assert_eq!(image::open(&reference).unwrap().into_rgb8(), img);
    let again = Golden::new(&reference).update(false).check(&img).unwrap();
    assert_eq!(again, Outcome::Matched { mean: 0.0 });
    assert_eq!(file_names(&dir.path().join("sub")), ["reference.png"]);
}

#[test]
fn the_same_picture_passes_and_a_barely_different_one_too() {
    let (dir, reference, img) = saved_reference("room.png");
    let golden = Golden::new(&reference).update(false);
    assert_eq!(golden.check(&img).unwrap(), Outcome::Matched { mean: 0.0 });
    // One grey level on one pixel is noise, not a change: the tolerance is not zero.
    let mut nudged = img.clone();
    nudged.get_pixel_mut(40, 40).0[1] += 1;
    let Outcome::Matched { mean } = golden.check(&nudged).unwrap() else {
        panic!("a one-level change must pass")
    };
    assert!(mean > 0.0 && mean < 1e-3, "{mean}");
    assert_eq!(file_names(dir.path()), ["room.png"]);
}

#[test]
fn a_different_picture_fails_and_leaves_actual_and_difference_beside_the_reference() {
    let (dir, reference, want) = saved_reference("reference.png");
    // The ramp reversed: the same histogram, a different picture.
    let got = image::imageops::flip_horizontal(&want);
    let e = Golden::new(&reference)
        .update(false)
        .check(&got)
        .unwrap_err();
    let Error::Mismatch {
        mean,
        actual,
        difference,
        ..
    } = &e
    else {
        panic!("{e:?}")
    };
    assert!(*mean > 0.1, "{mean}");
    assert_eq!(actual, &dir.path().join("reference-actual.png"));
    assert_eq!(difference, &dir.path().join("reference-difference.png"));
    let text = e.to_string();
    assert!(
        text.contains("reference-actual.png") && text.contains("reference-difference.png"),
        "{text}"
    );
    assert_eq!(image::open(actual).unwrap().into_rgb8(), got);
    assert_eq!(
        image::open(difference).unwrap().into_rgb8().dimensions(),
        (64, 48)
    );
    // The reference itself is untouched.
    assert_eq!(image::open(&reference).unwrap().into_rgb8(), want);
}

#[test]
fn diagnostics_go_into_the_folder_asked_for() {
    let (dir, reference, _) = saved_reference("car.png");
    let out = dir.path().join("failures");
    let e = Golden::new(&reference)
        .update(false)
        .diagnostics_in(&out)
        .check(&RgbImage::new(64, 48))
        .unwrap_err();
    assert!(matches!(e, Error::Mismatch { .. }), "{e:?}");
    assert_eq!(file_names(&out), ["car-actual.png", "car-difference.png"]);
}

#[test]
fn a_picture_of_another_size_fails_naming_both_sizes() {
    let (dir, reference, _) = saved_reference("reference.png");
    let e = Golden::new(&reference)
        .update(false)
        .check(&picture(32, 48))
        .unwrap_err();
    let text = e.to_string();
    assert!(text.contains("32×48") && text.contains("64×48"), "{text}");
    assert!(dir.path().join("reference-actual.png").exists());
}

#[test]
fn updating_replaces_a_differing_reference_but_leaves_a_matching_one_alone() {
    let (dir, reference, img) = saved_reference("reference.png");
    let before = std::fs::metadata(&reference).unwrap().modified().unwrap();
    let golden = Golden::new(&reference).update(true);
    assert!(matches!(
        golden.check(&img).unwrap(),
        Outcome::Matched { .. }
    ));
    assert_eq!(
        std::fs::metadata(&reference).unwrap().modified().unwrap(),
        before
    );
    let black = RgbImage::new(64, 48);
    assert!(matches!(
        golden.check(&black).unwrap(),
        Outcome::Written { .. }
    ));
    assert_eq!(image::open(&reference).unwrap().into_rgb8(), black);
    // No diagnostics: nothing failed.
    assert_eq!(file_names(dir.path()), ["reference.png"]);
}

#[test]
fn two_pictures_made_in_the_test_are_kept_with_the_expected_one_on_failure() {
    let dir = tempfile::tempdir().unwrap();
    let a = picture(64, 48);
    assert_eq!(
        compare_images("same", &a, &a, 0.05, dir.path()).unwrap(),
        0.0
    );
    let b = image::imageops::flip_horizontal(&a);
    assert!(compare_images("swapped", &b, &a, 0.05, dir.path()).is_err());
    assert_eq!(
        file_names(dir.path()),
        [
            "swapped-actual.png",
            "swapped-difference.png",
            "swapped-expected.png"
        ]
    );
    assert_eq!(flip_mean(&a, &picture(32, 48)), None);
}

#[test]
fn update_golden_is_on_for_any_value_but_empty_or_zero() {
    assert!(update_requested(Some(OsStr::new("1"))));
    assert!(update_requested(Some(OsStr::new("yes"))));
    assert!(!update_requested(Some(OsStr::new("0"))));
    assert!(!update_requested(Some(OsStr::new(""))));
    assert!(!update_requested(None));
}
