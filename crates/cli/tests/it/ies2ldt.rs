//! End-to-end tests of the `ies2ldt` binary on the IES fixtures: what it writes, what it refuses,
//! its exit codes and messages.

use std::path::Path;
use std::process::{Command, Output};

use gonio_ldt::{Format, Ldt};

use crate::{file_names, repo as root, stderr};

const DOWNLIGHT: &str =
    "fixtures/ies/valid/corpus/mrdoob+three.js/06b4cfdc8805709e767b5e2e904be8ad.ies";

fn ies2ldt(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ies2ldt"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("ies2ldt runs")
}

/// A scratch folder holding a copy of the downlight as `dl.ies`.
fn scratch() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(root().join(DOWNLIGHT), dir.path().join("dl.ies")).unwrap();
    dir
}

fn photometry(path: &Path) -> gonio_photometry::Distribution {
    let file = gonio_photometry::parse(&std::fs::read(path).unwrap()).unwrap();
    gonio_photometry::Distribution::from_ies(&file)
}

#[test]
fn single_file_default_output_is_an_hdr_beside_it() {
    let dir = scratch();
    let o = ies2ldt(dir.path(), &["dl.ies"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("wrote dl.hdr"));
    // The parser's remarks reach the user: this file stops at 345° (see fixtures/ies/SOURCES.md).
    assert!(
        stderr(&o).contains("dl.ies: warning: line 15:"),
        "{}",
        stderr(&o)
    );
    let ldt = Ldt::decode(
        &std::fs::read(dir.path().join("dl.hdr")).unwrap(),
        Format::Hdr,
    )
    .unwrap();
    assert_eq!(ldt.size(), 512);
    assert_eq!(ldt.meta.source.as_deref(), Some("dl.ies"));
    // The candela scale is the brightest texel: within a per cent of the photometry's peak
    // (this one peaks sharply on the axis, which is a corner of four texels 0.5° from it).
    let dist = photometry(&dir.path().join("dl.ies"));
    let peak = dist.max_candela();
    let scale = ldt.meta.candela_scale;
    assert!(
        scale <= peak * 1.0001 && scale > 0.98 * peak,
        "{scale} vs {peak}"
    );
    assert_eq!(ldt.meta.flux_lm, Some(dist.flux()));
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = std::fs::metadata(dir.path().join("dl.hdr"))
            .unwrap()
            .permissions()
            .mode();
        assert_eq!(mode & 0o777, 0o644);
    }
}

#[test]
fn existing_output_is_kept_without_force_and_replaced_with_it() {
    let dir = scratch();
    std::fs::write(dir.path().join("out.exr"), b"precious").unwrap();
    let o = ies2ldt(dir.path(), &["dl.ies", "-o", "out.exr", "--size", "64"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("already exists; pass --force"),
        "{}",
        stderr(&o)
    );
    assert_eq!(
        std::fs::read(dir.path().join("out.exr")).unwrap(),
        b"precious"
    );
    let o = ies2ldt(
        dir.path(),
        &["dl.ies", "-o", "out.exr", "--size", "64", "--force"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let ldt = Ldt::decode(
        &std::fs::read(dir.path().join("out.exr")).unwrap(),
        Format::Exr,
    )
    .unwrap();
    assert_eq!(ldt.size(), 64);
    // No temporary files are left behind.
    let names = file_names(dir.path());
    assert_eq!(names.len(), 2, "{names:?}");
}

#[test]
fn an_input_is_never_overwritten() {
    let dir = scratch();
    let before = std::fs::read(dir.path().join("dl.ies")).unwrap();
    // An input named like an output: the conversion of dl.hdr.ies... is refused by the check.
    std::fs::copy(dir.path().join("dl.ies"), dir.path().join("dl.hdr")).unwrap();
    let o = ies2ldt(dir.path(), &["dl.hdr", "-o", "dl.hdr", "--force"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("refusing to overwrite the input"),
        "{}",
        stderr(&o)
    );
    assert_eq!(std::fs::read(dir.path().join("dl.hdr")).unwrap(), before);
    let o = ies2ldt(dir.path(), &["dl.ies", "-o", "dl.ies"]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(std::fs::read(dir.path().join("dl.ies")).unwrap(), before);
}

/// Asserts that `o` is a refusal of bad input (exit 2) whose message says each of `words`.
fn assert_refused(o: &Output, words: &[&str]) {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(words.iter().all(|w| e.contains(w)), "{e}");
}

#[test]
fn bad_input_and_bad_arguments_exit_2_with_the_file_named() {
    let dir = scratch();
    std::fs::write(dir.path().join("junk.ies"), "not an ies file\n").unwrap();
    let o = ies2ldt(dir.path(), &["junk.ies"]);
    assert_refused(&o, &["junk.ies"]);
    assert!(!dir.path().join("junk.hdr").exists());
    let o = ies2ldt(dir.path(), &["missing.ies"]);
    assert_eq!(o.status.code(), Some(2));
    let o = ies2ldt(dir.path(), &["dl.ies", "junk.ies"]);
    assert_refused(&o, &["--out-dir"]);
    let o = ies2ldt(dir.path(), &["dl.ies", "--size", "8"]);
    assert_eq!(o.status.code(), Some(2));
    let o = ies2ldt(dir.path(), &["dl.ies", "-o", "x.tiff"]);
    assert_refused(&o, &["x.tiff", "must end in .hdr or .exr"]);
    // The extension is read in any case.
    let o = ies2ldt(dir.path(), &["dl.ies", "-o", "upper.EXR"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.path().join("upper.EXR").exists());
}

#[test]
fn batch_converts_the_rest_past_a_bad_file_and_exits_1() {
    let dir = scratch();
    let lights = dir.path().join("lights");
    std::fs::create_dir_all(lights.join("sub")).unwrap();
    std::fs::copy(root().join(DOWNLIGHT), lights.join("a.ies")).unwrap();
    std::fs::copy(
        root().join("fixtures/ies/valid/corpus/appleseedhq+appleseed/test_iesparser_1.ies"),
        lights.join("sub/b.IES"),
    )
    .unwrap();
    std::fs::write(
        lights.join("sub/broken.ies"),
        "IESNA:LM-63-2002\nTILT=NONE\n1 2 3\n",
    )
    .unwrap();
    let o = ies2ldt(
        dir.path(),
        &[
            "lights",
            "dl.ies",
            "--out-dir",
            "out",
            "--format",
            "exr",
            "--size",
            "64",
        ],
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(err.contains("converted 3, failed 1"), "{err}");
    assert!(err.contains("broken.ies"), "{err}");
    for out in ["out/a.exr", "out/sub/b.exr", "out/dl.exr"] {
        let bytes = std::fs::read(dir.path().join(out)).unwrap_or_else(|e| panic!("{out}: {e}"));
        assert_eq!(Ldt::decode(&bytes, Format::Exr).unwrap().size(), 64);
    }
    assert!(!dir.path().join("out/sub/broken.exr").exists());
    // Run again: everything exists now, so without --force nothing is replaced and all fail.
    let o = ies2ldt(
        dir.path(),
        &["lights", "--out-dir", "out", "--format", "exr"],
    );
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("converted 0, failed 3"),
        "{}",
        stderr(&o)
    );
    // A batch where everything converts exits 0.
    let o = ies2ldt(dir.path(), &["dl.ies", "--out-dir", "out2", "--size", "32"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("converted 1, failed 0"));
    assert!(dir.path().join("out2/dl.hdr").exists());
}

#[test]
fn diagram_is_written_as_svg_or_png() {
    let dir = scratch();
    let o = ies2ldt(dir.path(), &["dl.ies", "--diagram", "polar.svg"]);
    assert!(o.status.success(), "{}", stderr(&o));
    // Only the diagram: no LDT unless -o is given too.
    assert!(!dir.path().join("dl.hdr").exists());
    let svg = std::fs::read_to_string(dir.path().join("polar.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains(" cd</text>") && svg.contains("C90–C270"));
    let o = ies2ldt(
        dir.path(),
        &[
            "dl.ies",
            "--diagram",
            "polar.png",
            "-o",
            "dl.exr",
            "--size",
            "32",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let png = image::open(dir.path().join("polar.png")).unwrap();
    assert_eq!((png.width(), png.height()), (800, 800));
    assert!(dir.path().join("dl.exr").exists());
    let o = ies2ldt(dir.path(), &["dl.ies", "--diagram", "polar.pdf"]);
    assert_refused(&o, &["polar.pdf", "must end in .svg or .png"]);
}

#[test]
fn batch_shows_a_progress_bar_only_on_a_terminal() {
    let dir = scratch();
    for k in 0..3 {
        std::fs::copy(root().join(DOWNLIGHT), dir.path().join(format!("l{k}.ies"))).unwrap();
    }
    // Piped stderr: no bar, just the summary.
    let o = ies2ldt(
        dir.path(),
        &["l0.ies", "l1.ies", "--out-dir", "piped", "--size", "32"],
    );
    assert!(o.status.success());
    assert!(!stderr(&o).contains("[00:"), "{}", stderr(&o));
    // On a pseudo-terminal (util-linux `script`, part of every Debian system) the bar is drawn.
    let cmd = format!(
        "{} l0.ies l1.ies l2.ies --out-dir tty --size 32",
        env!("CARGO_BIN_EXE_ies2ldt")
    );
    let o = Command::new("script")
        .current_dir(dir.path())
        .args(["-qec", &cmd, "/dev/null"])
        .output()
        .expect("util-linux `script` runs");
    let shown = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{shown}");
    assert!(shown.contains("[00:") && shown.contains("/3"), "{shown}");
    assert!(shown.contains("converted 3, failed 0"), "{shown}");
}

#[cfg(unix)]
#[test]
fn a_batch_killed_part_way_leaves_each_output_complete_or_absent() {
    let dir = scratch();
    let lights = dir.path().join("lights");
    std::fs::create_dir(&lights).unwrap();
    let n = 400;
    for k in 0..n {
        std::fs::copy(root().join(DOWNLIGHT), lights.join(format!("l{k:03}.ies"))).unwrap();
    }
    let out = dir.path().join("out");
    let mut child = Command::new(env!("CARGO_BIN_EXE_ies2ldt"))
        .current_dir(dir.path())
        .args([
            "lights",
            "--out-dir",
            "out",
            "--format",
            "exr",
            "--size",
            "256",
        ])
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let written = |out: &Path| {
        std::fs::read_dir(out).map_or(0, |d| {
            d.filter(|e| {
                let name = e.as_ref().unwrap().file_name();
                name.to_string_lossy().ends_with(".exr")
            })
            .count()
        })
    };
    // Kill it (SIGKILL: no handler runs) once it is well under way.
    let started = std::time::Instant::now();
    while written(&out) < 8 {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the batch ended before it could be killed"
        );
        assert!(
            started.elapsed().as_secs() < 120,
            "no output after 2 minutes"
        );
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let mut complete = 0;
    for name in file_names(&out) {
        let path = out.join(&name);
        if name.starts_with('.') {
            // An atomic write's temporary file, which no one could remove; never an output's
            // name.
            assert!(name.ends_with(".tmp"), "{name}");
            continue;
        }
        let ldt = Ldt::decode(&std::fs::read(&path).unwrap(), Format::Exr)
            .unwrap_or_else(|e| panic!("{name} is damaged: {e}"));
        assert_eq!(ldt.size(), 256, "{name}");
        complete += 1;
    }
    assert!(complete >= 8 && complete < n, "{complete} of {n} written");
}

#[test]
fn guide_is_a_transparent_png_with_rings_where_the_layout_puts_them() {
    let dir = scratch();
    let o = ies2ldt(dir.path(), &["--guide", "256", "-o", "guide.png"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let img = image::open(dir.path().join("guide.png"))
        .unwrap()
        .into_rgba8();
    assert_eq!(img.dimensions(), (256, 256));
    assert_eq!(img.get_pixel(0, 0).0[3], 0, "the background is transparent");
    // θ = 90° at φ = 7.5°, by the layout's own function, and by hand: 64 px from (128, 128).
    let phi = 7.5f64.to_radians();
    let (s, t) = gonio_ldt::st_from_angles(std::f64::consts::FRAC_PI_2, phi);
    let by_hand = (128.0 + 64.0 * phi.cos(), 128.0 - 64.0 * phi.sin());
    assert!((s * 256.0 - by_hand.0).abs() < 1e-9 && (t * 256.0 - by_hand.1).abs() < 1e-9);
    let a = img.get_pixel((s * 256.0) as u32, (t * 256.0) as u32).0[3];
    assert!(a > 60, "the 90° ring is drawn: alpha {a}");
    let (s, t) = gonio_ldt::st_from_angles(95f64.to_radians(), phi);
    assert_eq!(
        img.get_pixel((s * 256.0) as u32, (t * 256.0) as u32).0[3],
        0
    );

    // Over a real distribution: opaque, the same size, the peak texel white.
    let o = ies2ldt(
        dir.path(),
        &["--guide", "64", "--from", "dl.ies", "-o", "start.png"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let img = image::open(dir.path().join("start.png"))
        .unwrap()
        .into_rgba8();
    assert_eq!(img.dimensions(), (64, 64));
    assert!(img.pixels().all(|p| p.0[3] == 255));

    // Without -o, or with another extension: bad input, nothing written.
    let o = ies2ldt(dir.path(), &["--guide", "64"]);
    assert_refused(&o, &["-o"]);
    let o = ies2ldt(dir.path(), &["--guide", "64", "-o", "g.hdr"]);
    assert_refused(&o, &["g.hdr", ".png"]);
    let o = ies2ldt(dir.path(), &["--guide", "64", "-o", "guide.png"]);
    assert_eq!(o.status.code(), Some(1), "an existing output is kept");
}
