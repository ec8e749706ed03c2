//! `gonio info` on LDT images (the painted fixtures and a fresh bake).

use std::f64::consts::PI;
use std::path::PathBuf;

use crate::{gonio, info_json as json};

fn painted(name: &str) -> PathBuf {
    crate::repo().join("fixtures/ldt/painted").join(name)
}

#[test]
fn info_reports_an_ldt_with_its_flux_from_the_texture() {
    let v = json(&painted("narrow-spot.exr"));
    assert_eq!(v["kind"], "ldt");
    assert_eq!(v["layout"], "polar-equidistant-v1");
    assert_eq!(v["size"], 256);
    assert_eq!(v["candela_scale"], 25000.0);
    assert_eq!(v["max_candela"], 25000.0);
    assert_eq!(v["monochrome"], true);
    // A uniform 25 000 cd cone of 8°: Φ = I·2π(1 − cos 8°) = 1 528 lm, less the painted staircase.
    let want = 25000.0 * 2.0 * PI * (1.0 - 8f64.to_radians().cos());
    let flux = v["total_flux_lm"].as_f64().unwrap();
    assert!((flux / want - 1.0).abs() < 0.06, "{flux} vs {want}");
}

#[test]
fn info_table_for_an_ldt_without_metadata_and_a_coloured_one() {
    let out = gonio(&["info", painted("star-cookie.hdr").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("polar-equidistant-v1, 256 × 256 texels"),
        "{text}"
    );
    assert!(text.contains("no GONIO_* metadata"), "{text}");
    let v = json(&painted("coloured-gobo.exr"));
    assert_eq!(v["monochrome"], false);
    assert_eq!(
        v["source"],
        "painted by `cargo xtask ldt-fixtures`: coloured gobo"
    );
    // The wall-washer's peak is toward O (φ = 0) at about 50°.
    let v = json(&painted("wall-washer.hdr"));
    let theta = v["max_candela_direction_deg"]["theta"].as_f64().unwrap();
    let phi = v["max_candela_direction_deg"]["phi"].as_f64().unwrap();
    assert!((theta - 50.0).abs() < 2.0, "{theta}");
    assert!(!(3.0..=357.0).contains(&phi), "{phi}");
}

#[test]
fn info_on_a_broken_ldt_exits_2_naming_the_file() {
    let bad =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/ldt/invalid/truncated.hdr");
    let out = gonio(&["info", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("truncated.hdr") && err.contains("ends early"),
        "{err}"
    );
}
