//! A light's `lumens`: the distribution scaled so its total flux is that. Checked by integrating
//! `gonio calc`'s direct illuminance over a closed box around the light (the flux onto all its
//! faces is all the light there is), and by a doubling of an IES file's own flux doubling every
//! illuminance.

use std::path::Path;

use serde_json::Value;

use crate::{gonio, info_json, repo, stderr};

const CAMERA: &str = "[camera]\nposition = [0, 1, 3]\nlook_at = [0, 1, 0]\n\n";

/// The six inner faces of the 4 m cube [−2, 2] × [0, 4] × [−2, 2], each facing in (u × v points
/// inside), as calculation grids of spacing 0.1 m.
fn closed_box() -> String {
    let faces = [
        ("floor", [-2, 0, 2], [4, 0, 0], [0, 0, -4]),
        ("ceiling", [-2, 4, -2], [4, 0, 0], [0, 0, 4]),
        ("west", [-2, 0, -2], [0, 4, 0], [0, 0, 4]),
        ("east", [2, 0, -2], [0, 0, 4], [0, 4, 0]),
        ("north", [-2, 0, -2], [4, 0, 0], [0, 4, 0]),
        ("south", [-2, 0, 2], [0, 4, 0], [4, 0, 0]),
    ];
    faces
        .iter()
        .map(|(n, o, u, v)| {
            format!(
                "[[grid]]\nname = \"{n}\"\norigin = {o:?}\nu = {u:?}\nv = {v:?}\nspacing = 0.1\n\n"
            )
        })
        .collect()
}

fn calc_json(scene: &Path) -> Value {
    let o = gonio(&["calc", scene.to_str().unwrap(), "--direct-only", "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    serde_json::from_slice(&o.stdout).unwrap()
}

/// Σ Ē · area over the grids: the flux onto them, lumens.
fn flux_onto(calc: &Value) -> f64 {
    calc["grids"]
        .as_array()
        .unwrap()
        .iter()
        .map(|g| {
            let v = |k: &str| -> Vec<f64> {
                g[k].as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_f64().unwrap())
                    .collect()
            };
            let (u, w) = (v("u"), v("v"));
            let cross = [
                u[1] * w[2] - u[2] * w[1],
                u[2] * w[0] - u[0] * w[2],
                u[0] * w[1] - u[1] * w[0],
            ];
            let area = cross.iter().map(|c| c * c).sum::<f64>().sqrt();
            g["e_avg"].as_f64().unwrap() * area
        })
        .sum()
}

#[test]
fn a_painted_ldt_scaled_to_1500_lm_puts_1500_lm_onto_a_closed_box() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(
        repo().join("fixtures/ldt/painted/soft-spot.hdr"),
        dir.path().join("spot.hdr"),
    )
    .unwrap();
    let light = "[[light]]\nldt = \"spot.hdr\"\nposition = [0, 2, 0]\naim = [0, -1, 0]\n";
    let scene = dir.path().join("box.toml");
    std::fs::write(
        &scene,
        format!("{CAMERA}{light}lumens = 1500\n\n{}", closed_box()),
    )
    .unwrap();
    let got = flux_onto(&calc_json(&scene));
    assert!((got / 1500.0 - 1.0).abs() < 0.01, "{got} lm onto the box");

    // Without `lumens` the box receives the painted file's own flux, as `gonio info` states it.
    let own = info_json(&dir.path().join("spot.hdr"))["total_flux_lm"]
        .as_f64()
        .unwrap();
    assert!(
        (own / 1500.0 - 1.0).abs() > 0.05,
        "the fixture is not already 1500 lm"
    );
    std::fs::write(&scene, format!("{CAMERA}{light}\n{}", closed_box())).unwrap();
    let got = flux_onto(&calc_json(&scene));
    assert!((got / own - 1.0).abs() < 0.01, "{got} lm vs {own}");

    // The same painting carrying `GONIO_LUMENS=1500` instead of its candela scale: `gonio info`
    // reports 1500 lm, and the box receives them with no scene key.
    let bytes = std::fs::read(dir.path().join("spot.hdr")).unwrap();
    let header_end = bytes.windows(2).position(|w| w == b"\n\n").unwrap();
    let header = String::from_utf8(bytes[..header_end].to_vec()).unwrap();
    assert!(header.contains("GONIO_CANDELA_SCALE=2000\n"), "{header}");
    let header = header.replace("GONIO_CANDELA_SCALE=2000\n", "GONIO_LUMENS=1500\n");
    let mut lumens_file = header.into_bytes();
    lumens_file.extend_from_slice(&bytes[header_end..]);
    std::fs::write(dir.path().join("spot.hdr"), lumens_file).unwrap();
    let info = info_json(&dir.path().join("spot.hdr"))["total_flux_lm"]
        .as_f64()
        .unwrap();
    assert!((info / 1500.0 - 1.0).abs() < 1e-3, "gonio info: {info} lm");
    let got = flux_onto(&calc_json(&scene));
    assert!((got / 1500.0 - 1.0).abs() < 0.01, "{got} lm onto the box");

    // Both keys: bad input naming the file, the line and both keys.
    std::fs::write(
        &scene,
        format!("{CAMERA}{light}candela = 900\nlumens = 1500\n"),
    )
    .unwrap();
    let o = gonio(&["calc", scene.to_str().unwrap()]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("box.toml:10") && e.contains("lumens") && e.contains("candela"),
        "{e}"
    );
}

#[test]
fn an_ies_light_at_twice_its_own_lumens_gives_twice_the_illuminance_everywhere() {
    let dir = tempfile::tempdir().unwrap();
    let ies = "fixtures/scenes/test-room/downlight.ies";
    std::fs::copy(repo().join(ies), dir.path().join("dl.ies")).unwrap();
    let own = info_json(&repo().join(ies))["total_flux_lm"]
        .as_f64()
        .unwrap();
    let light = "[[light]]\nies = \"dl.ies\"\nposition = [0.3, 2.5, 0.2]\naim = [0, -1, 0]\n";
    let grid =
        "[[grid]]\nname = \"floor\"\nheight = 0\nmin = [-2, -2]\nmax = [2, 2]\nspacing = 0.25\n";
    let scene = dir.path().join("s.toml");
    std::fs::write(&scene, format!("{CAMERA}{light}\n{grid}")).unwrap();
    let plain = calc_json(&scene);
    std::fs::write(
        &scene,
        format!("{CAMERA}{light}lumens = {}\n\n{grid}", 2.0 * own),
    )
    .unwrap();
    let doubled = calc_json(&scene);
    let lux = |c: &Value| -> Vec<f64> {
        c["grids"][0]["points"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| p[3].as_f64().unwrap())
            .collect()
    };
    let (a, b) = (lux(&plain), lux(&doubled));
    assert_eq!(a.len(), 256);
    for (x, y) in a.iter().zip(&b) {
        // The IES's own flux is its zonal sum; the scale is set from the baked texture's flux,
        // which agrees to well under a per cent.
        assert!(
            (y - 2.0 * x).abs() <= 0.01 * 2.0 * x + 1e-9,
            "{y} vs 2 × {x}"
        );
    }
}
