//! `gonio render` end to end: the real binary on the scene-file fixtures.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use crate::stderr;

fn fixtures() -> PathBuf {
    crate::repo().join("fixtures/scene-files")
}

/// Runs `gonio render ARGS…`.
fn gonio(args: &[&str]) -> Output {
    crate::gonio_command()
        .arg("render")
        .args(args)
        .output()
        .unwrap()
}

/// `gonio render SCENE -o PNG EXTRA…`, which must succeed; what it said on stderr.
fn render_ok(scene: &Path, png: &Path, extra: &[&str]) -> String {
    let mut args = vec![scene.to_str().unwrap(), "-o", png.to_str().unwrap()];
    args.extend(extra);
    let o = gonio(&args);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    stderr(&o)
}

/// Renders the floor fixture with `extra` arguments into a PNG, which must succeed, and reads
/// the picture back.
fn render_floor(extra: &[&str]) -> image::RgbImage {
    let out = tempfile::tempdir().unwrap();
    let png = out.path().join("floor.png");
    render_ok(&fixtures().join("valid/floor.toml"), &png, extra);
    image::open(&png).unwrap().into_rgb8()
}

#[test]
fn renders_png_and_both_exrs_atomically() {
    let out = tempfile::tempdir().unwrap();
    let png = out.path().join("floor.png");
    let hdr = out.path().join("floor.exr");
    let lux = out.path().join("lux.exr");
    let scene = fixtures().join("valid/floor.toml");
    let said = render_ok(
        &scene,
        &png,
        &[
            "--hdr",
            hdr.to_str().unwrap(),
            "--illuminance",
            lux.to_str().unwrap(),
            "--verbose",
        ],
    );
    assert!(
        said.contains("adapter: "),
        "--verbose names the adapter: {said}"
    );
    let img = image::open(&png).unwrap().into_rgb8();
    assert_eq!(img.dimensions(), (64, 48));
    // Lit: the floor under the spot is bright, not a flat image.
    let max = img.pixels().map(|p| p[1]).max().unwrap();
    assert!(max > 150, "max green {max}");
    for exr in [&hdr, &lux] {
        let bytes = std::fs::read(exr).unwrap();
        assert_eq!(
            &bytes[..4],
            &[0x76, 0x2f, 0x31, 0x01],
            "OpenEXR magic in {}",
            exr.display()
        );
    }
    // No temporary files are left behind.
    assert_eq!(std::fs::read_dir(out.path()).unwrap().count(), 3);
}

#[test]
fn width_alone_keeps_the_aspect_ratio_and_lights_can_be_switched_off() {
    let img = render_floor(&[
        "--width", "32", "--light", "spot=off", "--light", "warm=off",
    ]);
    assert_eq!(img.dimensions(), (32, 24));
    assert!(
        img.pixels().all(|p| p.0 == [0, 0, 0]),
        "all lights off, no ambient: black"
    );
}

#[test]
fn false_colour_draws_a_legend() {
    let img = render_floor(&["--false-colour", "--width", "160"]);
    // The legend's white label text sits at the top right. It is antialiased, so count light
    // pixels: no band colour is light in all three channels, and the panel behind is dark.
    let (w, _) = img.dimensions();
    let white = (w - 40..w)
        .flat_map(|x| (0..20).map(move |y| (x, y)))
        .filter(|&(x, y)| img.get_pixel(x, y).0.iter().all(|&c| c > 150))
        .count();
    assert!(white > 10, "{white} white legend pixels");
}

#[test]
fn every_invalid_scene_exits_2_naming_file_line_and_key() {
    let out = tempfile::tempdir().unwrap();
    let png = out.path().join("x.png");
    let mut n = 0;
    for entry in std::fs::read_dir(fixtures().join("invalid")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        let spec = text
            .lines()
            .next()
            .unwrap()
            .strip_prefix("# expect: line ")
            .unwrap()
            .to_string();
        let (line, key) = spec.split_once(", key ").unwrap();
        let o = gonio(&[path.to_str().unwrap(), "-o", png.to_str().unwrap()]);
        assert_eq!(
            o.status.code(),
            Some(2),
            "{}: {}",
            path.display(),
            stderr(&o)
        );
        let err = stderr(&o);
        assert!(
            err.contains(&format!("{}:{line}:", path.display())),
            "{err}"
        );
        assert!(err.contains(key), "{err}");
        assert!(!png.exists());
        n += 1;
    }
    assert!(n >= 10);
}

#[test]
fn bad_arguments_exit_2() {
    let scene = fixtures().join("valid/floor.toml");
    let s = scene.to_str().unwrap();
    let out = tempfile::tempdir().unwrap();
    let png = out.path().join("x.png");
    let p = png.to_str().unwrap();
    for args in [
        vec![s, "-o", p, "--light", "nobody=off"],
        vec![s, "-o", p, "--light", "spot=dim"],
        vec![s, "-o", p, "--exposure", "bright"],
        vec![s, "-o", p, "--shading", "raytraced"],
        vec![s, "-o", "x.jpg"],
        vec!["no-such-scene.toml", "-o", p],
    ] {
        let o = gonio(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
    }
}

#[test]
fn an_input_is_never_overwritten() {
    let dir = tempfile::tempdir().unwrap();
    let ldt = std::fs::read(fixtures().join("../ldt/painted/sketch.png")).unwrap();
    std::fs::write(dir.path().join("spot.png"), &ldt).unwrap();
    std::fs::copy(
        fixtures().join("valid/floor.obj"),
        dir.path().join("floor.obj"),
    )
    .unwrap();
    let scene = std::fs::read_to_string(fixtures().join("valid/floor.toml"))
        .unwrap()
        .replace("soft-spot.hdr", "spot.png");
    std::fs::write(dir.path().join("scene.toml"), scene).unwrap();
    let target = dir.path().join("spot.png");
    let o = gonio(&[
        dir.path().join("scene.toml").to_str().unwrap(),
        "-o",
        target.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("refusing to overwrite"));
    assert_eq!(std::fs::read(&target).unwrap(), ldt);
}

#[cfg(target_os = "linux")]
#[test]
fn no_adapter_exits_1_saying_what_to_install() {
    // There is no Metal on Linux, so asking for it leaves no adapter.
    let out = tempfile::tempdir().unwrap();
    let png = out.path().join("x.png");
    let scene = fixtures().join("valid/floor.toml");
    let o = Command::new(env!("CARGO_BIN_EXE_gonio"))
        .args([
            "render",
            scene.to_str().unwrap(),
            "-o",
            png.to_str().unwrap(),
        ])
        .env("WGPU_BACKEND", "metal")
        .env("XDG_RUNTIME_DIR", "/tmp")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("mesa-vulkan-drivers"), "{}", stderr(&o));
    assert!(stderr(&o).contains("WGPU_BACKEND=metal"), "{}", stderr(&o));
    assert!(!png.exists());
}

/// Mean illuminance of the rows in the lower third of an OpenEXR file (the floor under the table
/// in the room fixture).
fn lower_third_lux(path: &std::path::Path) -> f64 {
    use exr::prelude::*;
    let img = read_first_rgba_layer_from_file(
        path,
        |res, _| vec![vec![0f32; res.width()]; res.height()],
        |px: &mut Vec<Vec<f32>>, p: Vec2<usize>, (_, g, _, _): (f32, f32, f32, f32)| {
            px[p.y()][p.x()] = g;
        },
    )
    .unwrap();
    let rows = &img.layer_data.channel_data.pixels;
    let lower = &rows[rows.len() * 2 / 3..];
    let n: usize = lower.iter().map(Vec::len).sum();
    lower.iter().flatten().map(|&v| f64::from(v)).sum::<f64>() / n as f64
}

#[test]
fn no_shadows_lets_light_through_the_table_and_verbose_reports_the_maps_and_clusters() {
    let out = tempfile::tempdir().unwrap();
    let room = crate::repo().join("fixtures/golden/room");
    // The room with a one-MiB shadow budget, so the maps must step down (two lights at 1024²
    // need 48 MiB; 2 · 6 · 4 · 128² = 768 KiB fits).
    let text = std::fs::read_to_string(room.join("room.toml"))
        .unwrap()
        .replace("ldt_size = 256", "ldt_size = 256\nshadow_budget_mb = 1")
        .replace("\"room.obj\"", &format!("{:?}", room.join("room.obj")))
        .replace(
            "\"downlight.ies\"",
            &format!("{:?}", room.join("downlight.ies")),
        )
        .replace(
            "\"wall-washer.hdr\"",
            &format!("{:?}", room.join("wall-washer.hdr")),
        );
    let scene = out.path().join("room.toml");
    std::fs::write(&scene, text).unwrap();
    let (on, off) = (out.path().join("on.exr"), out.path().join("off.exr"));
    let png = out.path().join("x.png");
    for (lux, extra) in [(&on, None), (&off, Some("--no-shadows"))] {
        let mut args = vec!["--illuminance", lux.to_str().unwrap(), "--verbose"];
        args.extend(extra);
        let said = render_ok(&scene, &png, &args);
        // The cuts of 16 × 9 × 24 clusters at the default 0.1 lx and 2 %, over the room's 2
        // lights, their sizes and the time to make them.
        assert!(
            said.contains(
                "clusters: 3456 per view, light-tree cuts within 0.1 lx + 2 % of each pixel's lux in "
            ) && said.contains(" clusters (the others shade their exact list: a cut must hold at most 0.5 of its entries to pay): ")
                && said.contains(" entries per cut or list on average, at most ")
                && said.contains(" of 2 lights shaded per cluster")
                && said.contains(" ms"),
            "{said}"
        );
        if extra.is_none() {
            assert!(
                said.contains("shadows: 2 of 2 lights") && said.contains("stepped down from 1024²"),
                "{said}"
            );
        } else {
            assert!(!said.contains("shadows:"), "{said}");
        }
    }
    // The floor under the table is in the table's shadow only with shadows on.
    let (shadowed, through) = (lower_third_lux(&on), lower_third_lux(&off));
    assert!(shadowed < 0.8 * through, "{shadowed} lx vs {through} lx");
}
