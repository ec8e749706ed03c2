//! Interreflections end to end: `gonio calc` and `gonio render` on a closed cube, against the
//! energy balance, against each other, and the transfer cache.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use std::process::Output;

use crate::stderr;

/// 100 cd in every direction: Φ = 400π lm.
const IES: &str =
    "IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 3 1 1 2 0 0 0\n1 1 0\n0 90 180\n0\n100 100 100\n";

/// A closed 2 m cube of reflectance `rho` with the light at its centre, the camera above the
/// light looking straight down (40° field: it sees the floor from 0.31 to 1.69 m), `grids`.
fn cube(dir: &Path, rho: f64, grids: &str) -> PathBuf {
    let mut obj = String::from("mtllib cube.mtl\nusemtl paint\n");
    let v = |x: i32, y: i32, z: i32| format!("v {} {} {}\n", 2 * x, 2 * y, 2 * z);
    for (x, y, z) in [(0, 0, 0), (1, 0, 0), (1, 0, 1), (0, 0, 1)] {
        obj += &v(x, y, z);
    }
    for (x, y, z) in [(0, 1, 0), (1, 1, 0), (1, 1, 1), (0, 1, 1)] {
        obj += &v(x, y, z);
    }
    // Floor, ceiling and the four walls (1-based indices: bottom 1–4, top 5–8).
    obj += "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
    std::fs::write(dir.join("cube.obj"), obj).unwrap();
    std::fs::write(
        dir.join("cube.mtl"),
        format!("newmtl paint\nKd {rho} {rho} {rho}\n"),
    )
    .unwrap();
    std::fs::write(dir.join("iso.ies"), IES).unwrap();
    let path = dir.join("cube.toml");
    std::fs::write(
        &path,
        format!(
            "[camera]\nposition = [1.0, 1.9, 1.0]\nlook_at = [1.0, 0.0, 1.0]\n\
             up = [0.0, 0.0, -1.0]\nfov_y_deg = 40.0\n\n\
             [render]\nwidth = 64\nheight = 64\nshadows = false\n\n\
             [indirect]\npatch_size = 0.25\n\n\
             [[model]]\npath = \"cube.obj\"\n\n\
             [[light]]\nname = \"iso\"\nies = \"iso.ies\"\nposition = [1.0, 1.0, 1.0]\n\
             aim = [0.0, -1.0, 0.0]\n\n{grids}"
        ),
    )
    .unwrap();
    path
}

/// The whole floor, 10 × 10 points.
const FLOOR: &str = "[[grid]]\nname = \"floor\"\nheight = 0.0\nmin = [0.0, 0.0]\n\
                     max = [2.0, 2.0]\nspacing = 0.2\n";
/// The part of the floor the camera sees, 14 × 14 points.
const SEEN: &str = "[[grid]]\nname = \"seen\"\nheight = 0.0\nmin = [0.30853, 0.30853]\n\
                    max = [1.69147, 1.69147]\nspacing = 0.0988\n";

fn gonio(args: &[&str], cache: &Path) -> Output {
    crate::gonio_command()
        .args(args)
        .env("GONIO_CACHE_DIR", cache)
        .output()
        .unwrap()
}

fn calc_json(scene: &Path, cache: &Path, extra: &[&str]) -> serde_json::Value {
    let mut args = vec!["calc", scene.to_str().unwrap(), "--json"];
    args.extend(extra);
    let o = gonio(&args, cache);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    serde_json::from_slice(&o.stdout).expect("one JSON object")
}

fn num(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("{v} is not a number"))
}

fn numbers(v: &serde_json::Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(num).collect()
}

#[test]
fn a_closed_cube_balances_energy_and_direct_only_is_the_direct_part() {
    let dir = tempfile::tempdir().unwrap();
    let cache = dir.path().join("cache");
    let rho = 0.5;
    let scene = cube(dir.path(), rho, FLOOR);
    let v = calc_json(&scene, &cache, &[]);
    let g = &v["grids"][0];
    // Every face of the cube is alike, so the floor's mean indirect irradiance is the cube's:
    // Φ ρ / (A (1 − ρ)) with Φ = 400π lm and A = 24 m².
    let want = 400.0 * PI * rho / (24.0 * (1.0 - rho));
    let indirect = num(&g["e_avg"]) - num(&g["e_avg_direct"]);
    assert!(
        (indirect - want).abs() / want < 0.03,
        "indirect {indirect} vs {want}"
    );
    let share = num(&g["indirect_share"]);
    assert!((share - indirect / num(&g["e_avg"])).abs() < 1e-9);
    assert!(
        g["method"]
            .as_str()
            .unwrap()
            .starts_with("direct + interreflections")
    );
    // --direct-only gives the direct part, bit for bit.
    let d = calc_json(&scene, &cache, &["--direct-only"]);
    let direct_only: Vec<f64> = d["grids"][0]["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| num(&p[3]))
        .collect();
    assert_eq!(direct_only, numbers(&g["direct_lux"]));
    assert_eq!(d["grids"][0]["indirect_share"], serde_json::json!(0.0));
    assert_eq!(
        d["grids"][0]["method"],
        serde_json::json!("direct light only")
    );
}

#[test]
fn the_transfer_is_cached_and_a_damaged_or_stale_cache_is_recomputed() {
    let dir = tempfile::tempdir().unwrap();
    let cache = dir.path().join("cache");
    let scene = cube(dir.path(), 0.5, FLOOR);
    let p = scene.to_str().unwrap();
    let run = || {
        let o = gonio(&["calc", p, "--json", "-v"], &cache);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        (stderr(&o), String::from_utf8(o.stdout).unwrap())
    };
    let (first, figures) = run();
    assert!(first.contains("rays cast"), "{first}");
    let files: Vec<PathBuf> = std::fs::read_dir(&cache)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(files.len(), 1, "{files:?}");
    let (second, again) = run();
    assert!(second.contains("read from the cache"), "{second}");
    assert_eq!(again, figures, "the cached transfer gives the same figures");
    // Truncated: refused, recomputed, rewritten, same figures.
    let bytes = std::fs::read(&files[0]).unwrap();
    std::fs::write(&files[0], &bytes[..bytes.len() / 2]).unwrap();
    let (third, after) = run();
    assert!(third.contains("cached copy refused"), "{third}");
    // Said without -v too: a note, not a warning (nothing is wrong with the result).
    assert!(
        third.contains("note: the cached interreflection transfer was refused (")
            && third.contains("truncated or padded): cast again and re-cached"),
        "{third}"
    );
    assert_eq!(after, figures);
    assert_eq!(std::fs::read(&files[0]).unwrap(), bytes);
    // Another material: another key, so rays are cast again.
    std::fs::write(
        dir.path().join("cube.mtl"),
        "newmtl paint\nKd 0.6 0.6 0.6\n",
    )
    .unwrap();
    let (fourth, _) = run();
    assert!(
        fourth.contains("rays cast") && !fourth.contains("refused"),
        "{fourth}"
    );
}

#[test]
fn two_runs_caching_one_transfer_at_once_leave_one_whole_cache() {
    let dir = tempfile::tempdir().unwrap();
    let cache = dir.path().join("cache");
    let scene = cube(dir.path(), 0.5, FLOOR);
    let p = scene.to_str().unwrap();
    let spawn = || {
        crate::gonio_command()
            .args(["calc", p, "--json", "-v"])
            .env("GONIO_CACHE_DIR", &cache)
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap()
    };
    let (one, two) = (spawn(), spawn());
    let outs: Vec<Output> = [one, two]
        .into_iter()
        .map(|c| c.wait_with_output().unwrap())
        .collect();
    for o in &outs {
        assert_eq!(o.status.code(), Some(0), "{}", stderr(o));
    }
    assert_eq!(outs[0].stdout, outs[1].stdout);
    // One file, whole: the next run takes it.
    assert_eq!(std::fs::read_dir(&cache).unwrap().count(), 1);
    let o = gonio(&["calc", p, "--json", "-v"], &cache);
    assert!(stderr(&o).contains("read from the cache"), "{}", stderr(&o));
    assert_eq!(o.stdout, outs[0].stdout);
}

/// The mean luminance (Rec. 709) of an OpenEXR file's pixels.
fn mean_lux(path: &Path) -> f64 {
    use exr::prelude::*;
    let img = read_first_rgba_layer_from_file(
        path,
        |res, _| vec![vec![0f64; res.width()]; res.height()],
        |px: &mut Vec<Vec<f64>>, p: Vec2<usize>, (r, g, b, _): (f32, f32, f32, f32)| {
            px[p.y()][p.x()] =
                0.2126 * f64::from(r) + 0.7152 * f64::from(g) + 0.0722 * f64::from(b);
        },
    )
    .unwrap();
    let px: Vec<f64> = img.layer_data.channel_data.pixels.concat();
    px.iter().sum::<f64>() / px.len() as f64
}

#[test]
fn the_rendered_floor_agrees_with_the_calculation_with_interreflections() {
    let dir = tempfile::tempdir().unwrap();
    let cache = dir.path().join("cache");
    let scene = cube(dir.path(), 0.7, SEEN);
    let s = scene.to_str().unwrap();
    let render = |name: &str, extra: &[&str]| {
        let png = dir.path().join(format!("{name}.png"));
        let exr = dir.path().join(format!("{name}.exr"));
        let mut args = vec![
            "render",
            s,
            "-o",
            png.to_str().unwrap(),
            "--illuminance",
            exr.to_str().unwrap(),
        ];
        args.extend(extra);
        let o = gonio(&args, &cache);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        mean_lux(&exr)
    };
    let with = render("with", &[]);
    let without = render("without", &["--no-indirect"]);
    let v = calc_json(&scene, &cache, &[]);
    let g = &v["grids"][0];
    let (total, direct) = (num(&g["e_avg"]), num(&g["e_avg_direct"]));
    // The renderer's direct light is the calculation's (a fraction of a percent); its indirect
    // light, interpolated at the vertices, agrees with the final gather within a few percent.
    assert!(
        (without - direct).abs() / direct < 0.01,
        "direct: rendered {without}, calc {direct}"
    );
    assert!(
        (with - total).abs() / total < 0.03,
        "total: rendered {with}, calc {total}"
    );
    let (ri, ci) = (with - without, total - direct);
    assert!(
        ci > 0.5 * direct,
        "a bright closed box reflects a lot: {ci} of {direct}"
    );
    assert!(
        (ri - ci).abs() / ci < 0.06,
        "indirect: rendered {ri}, calc {ci}"
    );
}
