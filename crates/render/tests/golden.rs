//! Golden images: three fixture scenes (the Cornell box, a room, the Kenney car) rendered from
//! their scene files and compared with committed references using FLIP (mean error < 0.02).
//!
//! A missing reference is written (and the test passes, saying so); on a mismatch the test writes
//! `reference-actual.png` and `reference-difference.png` beside the reference for inspection.

mod common;
use gonio_render::*;
use std::path::{Path, PathBuf};

/// Largest mean FLIP error accepted.
const TOLERANCE: f32 = 0.02;

fn golden(name: &str) {
    let dir: PathBuf = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/golden")
        .join(name);
    let scene_file = dir.join(format!("{name}.toml"));
    let text = std::fs::read_to_string(&scene_file).unwrap();
    let root = dir.clone();
    let assets = move |p: &Path| std::fs::read(root.join(p)).map_err(|e| e.to_string());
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

    let reference = dir.join("reference.png");
    let actual_png = encode_png(w, h, &img.rgba8).unwrap();
    if !reference.exists() {
        std::fs::write(&reference, &actual_png).unwrap();
        #[allow(clippy::print_stderr)]
        {
            eprintln!("{name}: no reference image; wrote {}", reference.display());
        }
        return;
    }
    let want = image::open(&reference).unwrap().into_rgb8();
    assert_eq!(want.dimensions(), (w, h), "{name}: reference size");
    let got: Vec<u8> = img
        .rgba8
        .chunks_exact(4)
        .flat_map(|p| [p[0], p[1], p[2]])
        .collect();
    let error = nv_flip::flip(
        nv_flip::FlipImageRgb8::with_data(w, h, want.as_raw()),
        nv_flip::FlipImageRgb8::with_data(w, h, &got),
        nv_flip::DEFAULT_PIXELS_PER_DEGREE,
    );
    let mean = nv_flip::FlipPool::from_image(&error).mean();
    if mean >= TOLERANCE {
        std::fs::write(dir.join("reference-actual.png"), &actual_png).unwrap();
        let diff = error.apply_color_lut(&nv_flip::magma_lut());
        let diff = image::RgbImage::from_raw(w, h, diff.to_vec()).unwrap();
        diff.save(dir.join("reference-difference.png")).unwrap();
        panic!(
            "{name}: mean FLIP error {mean:.4} ≥ {TOLERANCE}; see reference-actual.png and reference-difference.png in {}",
            dir.display()
        );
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

#[test]
fn the_comparison_detects_a_changed_image() {
    // FLIP is not a rubber stamp: a shifted gradient is far above the tolerance.
    let (w, h) = (64, 64);
    let a: Vec<u8> = (0..w * h).flat_map(|i| [(i % w * 4) as u8; 3]).collect();
    let b: Vec<u8> = (0..w * h)
        .flat_map(|i| [255 - (i % w * 4) as u8; 3])
        .collect();
    let e = nv_flip::flip(
        nv_flip::FlipImageRgb8::with_data(w, h, &a),
        nv_flip::FlipImageRgb8::with_data(w, h, &b),
        nv_flip::DEFAULT_PIXELS_PER_DEGREE,
    );
    assert!(nv_flip::FlipPool::from_image(&e).mean() > 0.1);
}
