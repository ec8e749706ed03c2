//! End-to-end: EULUMDAT through the real binaries. `gonio info` reports it (JSON and table),
//! `gonio convert` turns IES into EULUMDAT and back with the format from -o's extension, atomic
//! and no-clobber, and `ies2ldt` bakes an EULUMDAT `.ldt` into a texture.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

use crate::{file_names, gonio, repo, stderr};

fn fixtures() -> PathBuf {
    repo().join("fixtures")
}

fn run(bin: &str, args: &[&str]) -> Output {
    Command::new(bin)
        .args(args)
        .output()
        .expect("run the binary")
}

fn ldt_fixture(name: &str) -> String {
    fixtures()
        .join("eulumdat/valid")
        .join(name)
        .to_string_lossy()
        .into_owned()
}

fn info_json(args: &[&str]) -> Value {
    let mut all = vec!["info", "--json"];
    all.extend_from_slice(args);
    let out = gonio(&all);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * b.abs().max(1.0)
}

#[test]
fn info_reports_eulumdat_with_the_ies_keys_and_its_own() {
    let v = info_json(&[&ldt_fixture("isym1.ldt")]);
    assert_eq!(v["format"], "EULUMDAT");
    // Hand computation (see the photometry tests): 200/100/0 cd at γ 0/90/180° → 400π lm.
    let flux = v["total_flux_lm"].as_f64().unwrap();
    assert!(close(flux, 400.0 * PI), "{flux}");
    assert_eq!(v["lamp_lumens"], 2000.0);
    assert!(close(v["lor"].as_f64().unwrap(), 400.0 * PI / 2000.0));
    assert_eq!(v["luminaire_name"], "Hand-made luminaire");
    assert_eq!(v["luminaire_number"], "HM-1");
    // LORL and DFF as stated in the file (75 %, 100 %) beside the computed values.
    assert_eq!(v["lorl_percent"]["stated"], 75.0);
    assert!(close(
        v["lorl_percent"]["computed"].as_f64().unwrap(),
        100.0 * 400.0 * PI / 2000.0
    ));
    assert_eq!(v["dff_percent"]["stated"], 100.0);
    // Half of the flux goes down: 2π·150 of 2π·200.
    assert!(close(v["dff_percent"]["computed"].as_f64().unwrap(), 75.0));
    assert_eq!(v["lamp_sets"].as_array().unwrap().len(), 1);
    assert_eq!(v["lamp_sets"][0]["count"], 2);
    let dr = v["direct_ratios"].as_array().unwrap();
    assert_eq!(dr.len(), 10);
    assert_eq!(
        (dr[0]["room_index"].clone(), dr[9]["ratio"].clone()),
        (0.6.into(), 0.5.into())
    );
    // Every key of the IES report is there too.
    let ies = info_json(&[fixtures()
        .join("ies/valid/sweep-quadrant.ies")
        .to_str()
        .unwrap()]);
    assert_eq!(ies["format"], "IES");
    for key in ies.as_object().unwrap().keys() {
        assert!(v.get(key).is_some(), "EULUMDAT report lacks `{key}`");
    }
}

#[test]
fn info_picks_a_lamp_set_and_refuses_one_the_file_lacks() {
    let f = ldt_fixture("lamp-sets-alternatives.ldt");
    let one = info_json(&[&f]);
    let two = info_json(&[&f, "--lamp-set", "2"]);
    assert!(close(one["total_flux_lm"].as_f64().unwrap(), 200.0 * PI));
    assert!(close(two["total_flux_lm"].as_f64().unwrap(), 600.0 * PI));
    assert_eq!(two["lamp_set"], 2);
    let out = gonio(&["info", &f, "--lamp-set", "3"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("the file has 2 lamp sets"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn info_table_and_errors() {
    let out = gonio(&["info", &ldt_fixture("isym3.ldt")]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("format                EULUMDAT"), "{text}");
    assert!(text.contains("Isym 3: about the C90–C270 plane"), "{text}");
    assert!(text.contains("(stated 75 %)"), "{text}");
    let bad = fixtures().join("eulumdat/invalid/isym-unknown.ldt");
    let out = gonio(&["info", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out)
            .contains("isym-unknown.ldt: line 3, column 1: unknown symmetry indicator Isym 5"),
        "{}",
        stderr(&out)
    );
}

fn read_photometry(p: &Path) -> gonio_photometry::Photometry {
    gonio_photometry::read(&std::fs::read(p).unwrap()).unwrap()
}

#[test]
fn convert_goes_both_ways_by_the_output_extension() {
    let dir = tempfile::tempdir().unwrap();
    let ies = dir.path().join("lum.ies");
    let ldt = dir.path().join("back.ldt");
    let src = ldt_fixture("isym3.ldt");
    let out = gonio(&["convert", &src, "-o", ies.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let p = read_photometry(&ies);
    let gonio_photometry::Photometry::Ies(f) = &p else {
        panic!("not IES")
    };
    assert_eq!(f.version, gonio_photometry::Version::Lm63_2019);
    // Isym 3 becomes LM-63's 90–270° sweep; the flux is the hand-computed 230π lm.
    assert_eq!(f.horizontal_angles, [90.0, 180.0, 270.0]);
    assert!((p.distribution().flux() - 230.0 * PI).abs() < 1e-3);
    let out = gonio(&[
        "convert",
        ies.to_str().unwrap(),
        "-o",
        ldt.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let gonio_photometry::Photometry::Eulumdat(e) = read_photometry(&ldt) else {
        panic!("not EULUMDAT")
    };
    assert_eq!(e.symmetry.isym(), 3);
    // No clobbering without --force (exit 1, file kept); with it, replaced.
    let before = std::fs::read(&ldt).unwrap();
    let src2 = ldt_fixture("isym0.ldt");
    let out = gonio(&["convert", &src2, "-o", ldt.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stderr(&out).contains("pass --force"), "{}", stderr(&out));
    assert_eq!(std::fs::read(&ldt).unwrap(), before);
    let out = gonio(&["convert", &src2, "-o", ldt.to_str().unwrap(), "--force"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert_ne!(std::fs::read(&ldt).unwrap(), before);
    // No temporary files are left behind.
    let names = file_names(dir.path());
    assert_eq!(names.len(), 2, "{names:?}");
}

/// `gonio convert INPUT -o OUTPUT EXTRA…` must exit 2 saying `needle` on stderr.
fn assert_convert_refuses(input: &Path, output: &Path, extra: &[&str], needle: &str) {
    let mut args = vec![
        "convert",
        input.to_str().unwrap(),
        "-o",
        output.to_str().unwrap(),
    ];
    args.extend(extra);
    let out = gonio(&args);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
    assert!(stderr(&out).contains(needle), "{args:?}: {}", stderr(&out));
}

#[test]
fn convert_refuses_bad_input_with_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let src = dir.path().join("in.ldt");
    std::fs::copy(ldt_fixture("isym2.ldt"), &src).unwrap();
    // The input itself, even with --force.
    assert_convert_refuses(&src, &src, &["--force"], "refusing to overwrite the input");
    // An output extension that names neither format.
    let hdr = dir.path().join("x.hdr");
    assert_convert_refuses(&src, &hdr, &[], "must end in .ies");
    // A type B IES file has no EULUMDAT form.
    let b = fixtures().join("ies/valid/type-b.ies");
    assert_convert_refuses(&b, &dir.path().join("b.ldt"), &[], "type B");
    // A broken input names file, line and column.
    let bad = fixtures().join("eulumdat/invalid/negative-intensity.ldt");
    let needle = "negative-intensity.ldt: line 54, column 1";
    assert_convert_refuses(&bad, &dir.path().join("n.ies"), &[], needle);
    assert!(!dir.path().join("n.ies").exists());
}

#[test]
fn ies2ldt_bakes_an_eulumdat_file_into_a_texture() {
    let dir = tempfile::tempdir().unwrap();
    let src = dir.path().join("lum.ldt");
    std::fs::copy(ldt_fixture("isym1.ldt"), &src).unwrap();
    let out = run(
        env!("CARGO_BIN_EXE_ies2ldt"),
        &[src.to_str().unwrap(), "--size", "64"],
    );
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let hdr = dir.path().join("lum.hdr");
    let ldt =
        gonio_ldt::Ldt::decode(&std::fs::read(&hdr).unwrap(), gonio_ldt::Format::Hdr).unwrap();
    // 200 cd at nadir; the texel-mean bake reads a little less there, never more.
    let peak = ldt.meta.candela_scale;
    assert!(peak <= 200.0 + 1e-6 && peak > 190.0, "{peak}");
    // The input is untouched.
    assert_eq!(
        std::fs::read(&src).unwrap(),
        std::fs::read(ldt_fixture("isym1.ldt")).unwrap()
    );
}
