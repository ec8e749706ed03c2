//! Golden images: three fixture scenes (the Cornell box, a room, the Kenney car) rendered from
//! their scene files and compared with committed references using FLIP (mean error < 0.02).
//!
//! The comparison is gonio-golden's: a missing reference fails (run with `UPDATE_GOLDEN=1` to
//! write it); on a mismatch `reference-actual.png` and `reference-difference.png` are written
//! beside the reference for inspection.

use crate::common;
use gonio_render::*;
use std::path::{Path, PathBuf};

fn golden(name: &str) {
    let dir: PathBuf = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/golden")
        .join(name);
    let scene_file = dir.join(format!("{name}.toml"));
    let text = std::fs::read_to_string(&scene_file).unwrap();
    let root = dir.clone();
    let assets = move |p: &Path| std::fs::read(root.join(p));
    let scene = Scene::load(&text, &scene_file.display().to_string(), &assets).unwrap();
    assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
    let r = common::renderer();
    let gpu = r.upload(&scene, scene.desc.render.ldt_size).unwrap();
    let out = OutputSettings::from_render(&scene.desc.render);
    let img = r
        .render_image(&gpu, &FrameSettings::from_desc(&scene.desc), &out)
        .unwrap();
    let (w, h) = (out.width, out.height);
    // Not blank: a lit scene has a spread of values.
    let lum: Vec<u8> = img.rgba8.chunks_exact(4).map(|p| p[1]).collect();
    let (lo, hi) = (lum.iter().min().unwrap(), lum.iter().max().unwrap());
    assert!(hi - lo > 100, "{name}: image is nearly flat ({lo}..{hi})");

    let got = image::RgbImage::from_raw(
        w,
        h,
        img.rgba8
            .chunks_exact(4)
            .flat_map(|p| [p[0], p[1], p[2]])
            .collect(),
    )
    .unwrap();
    match gonio_golden::Golden::new(dir.join("reference.png")).check(&got) {
        Ok(gonio_golden::Outcome::Matched { .. }) => {}
        Ok(gonio_golden::Outcome::Written { reference }) => {
            #[allow(clippy::print_stderr)]
            {
                eprintln!("{name}: UPDATE_GOLDEN: wrote {}", reference.display());
            }
        }
        Err(e) => panic!("{name}: {e}"),
    }
}

#[test]
fn cornell_box_matches_its_reference() {
    golden("cornell-box");
}

#[test]
fn room_matches_its_reference() {
    golden("room");
}

#[test]
fn car_matches_its_reference() {
    golden("car");
}
