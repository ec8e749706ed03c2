//! `gonio view` and `gonio preview` end to end: the real binary in a real window on an X server.
//!
//! Each test uses `$DISPLAY` when it is set (e.g. under `xvfb-run`), and otherwise starts its own
//! Xvfb, which picks a free display itself (`-displayfd`), so the tests run the same on a desktop,
//! under `xvfb-run` and in CI where no display exists. Windows are kept small: lavapipe is slow.

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Child, Command, Output, Stdio};
use std::sync::mpsc::{Receiver, channel};
use std::time::{Duration, Instant};

use crate::{copy_of_fixture_scene, file_names, repo};

/// An X display for the test: `$DISPLAY`, or a private Xvfb stopped on drop.
struct XDisplay {
    name: String,
    server: Option<Child>,
}

impl XDisplay {
    fn get() -> XDisplay {
        if let Some(d) = std::env::var_os("DISPLAY").filter(|d| !d.is_empty()) {
            return XDisplay {
                name: d.to_string_lossy().into_owned(),
                server: None,
            };
        }
        let mut server = Command::new("Xvfb")
            .args([
                "-displayfd",
                "1",
                "-screen",
                "0",
                "1280x1024x24",
                "-nolisten",
                "tcp",
            ])
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("cannot start Xvfb: install it (apt-get install xvfb) or set DISPLAY");
        // Xvfb writes the display number once it accepts connections.
        let mut line = String::new();
        BufReader::new(server.stdout.take().unwrap())
            .read_line(&mut line)
            .unwrap();
        let n = line.trim();
        assert!(
            !n.is_empty() && n.chars().all(|c| c.is_ascii_digit()),
            "Xvfb did not start: {line:?}"
        );
        XDisplay {
            name: format!(":{n}"),
            server: Some(server),
        }
    }
}

impl Drop for XDisplay {
    fn drop(&mut self) {
        if let Some(s) = &mut self.server {
            let _ = s.kill();
            let _ = s.wait();
        }
    }
}

/// `gonio` on the test's display.
fn gonio(display: &XDisplay) -> Command {
    let mut cmd = crate::gonio_command();
    cmd.env("DISPLAY", &display.name)
        .env_remove("WAYLAND_DISPLAY");
    cmd
}

fn run(cmd: &mut Command) -> Output {
    let o = cmd.output().unwrap();
    assert!(
        o.status.success(),
        "{:?} failed: {}",
        cmd,
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

fn rgb(path: &Path) -> image::RgbImage {
    image::open(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .into_rgb8()
}

/// Mean FLIP error between two images of the same size.
fn flip(a: &image::RgbImage, b: &image::RgbImage) -> f32 {
    gonio_golden::flip_mean(a, b).expect("images of the same size")
}

/// Fails unless the mean FLIP error is below `tolerance`, leaving `NAME-actual.png`,
/// `NAME-expected.png` and `NAME-difference.png` in `target/view-test-failures/`.
fn assert_matches(
    actual: &image::RgbImage,
    expected: &image::RgbImage,
    name: &str,
    tolerance: f32,
) {
    let keep = repo().join("target").join("view-test-failures");
    if let Err(e) = gonio_golden::compare_images(name, actual, expected, tolerance, &keep) {
        panic!("{e}");
    }
}

fn brightest(img: &image::RgbImage) -> u8 {
    img.pixels()
        .map(|p| p[0].max(p[1]).max(p[2]))
        .max()
        .unwrap_or(0)
}

#[test]
fn view_renders_the_living_room_like_gonio_render() {
    let x = XDisplay::get();
    let dir = tempfile::tempdir().unwrap();
    let scene = repo().join("fixtures/scenes/living-room/living-room.toml");
    let shot = dir.path().join("view.png");
    let reference = dir.path().join("render.png");
    let o = run(gonio(&x)
        .arg("view")
        .arg(&scene)
        .args(["--no-ui", "--frames", "10", "--width", "320", "-v"])
        .arg("--screenshot")
        .arg(&shot));
    let log = String::from_utf8_lossy(&o.stderr);
    assert!(log.contains("10 frames"), "{log}");
    assert!(log.contains("adapter: "), "{log}");
    run(gonio(&x)
        .arg("render")
        .arg(&scene)
        .args(["--width", "320", "-o"])
        .arg(&reference));
    let (a, b) = (rgb(&shot), rgb(&reference));
    assert_eq!(
        a.dimensions(),
        (320, 180),
        "the window is the scene's size (aspect kept)"
    );
    assert!(brightest(&b) > 150, "the reference is lit");
    assert_matches(&a, &b, "living-room-view", 0.05);

    // The viewer computed the scene's calculation grids (on its worker thread) to the figures
    // `gonio calc` prints for the same scene.
    let calc = run(gonio(&x).arg("calc").arg(&scene).arg("--json"));
    let calc: serde_json::Value = serde_json::from_slice(&calc.stdout).unwrap();
    let grids = calc["grids"].as_array().unwrap();
    assert!(!grids.is_empty());
    for g in grids {
        let name = g["name"].as_str().unwrap();
        let line = log
            .lines()
            .find(|l| l.contains(&format!("grid {name}: ")))
            .unwrap_or_else(|| panic!("no figures for grid {name} in: {log}"));
        let value = |key: &str| -> f64 {
            let rest = line.split(key).nth(1).unwrap().trim_start();
            rest.split(' ').next().unwrap().parse().unwrap()
        };
        for (key, json) in [("Ē ", "e_avg"), ("Emin ", "e_min")] {
            let want = g[json].as_f64().unwrap();
            assert!(
                (value(key) - want).abs() <= 0.05 + 1e-9 * want,
                "{name}: viewer {line:?}, gonio calc {json} = {want}"
            );
        }
    }
}

#[test]
fn view_and_preview_refuse_bad_input_with_exit_code_2() {
    let x = XDisplay::get();
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(
        &bad,
        "[camera]\nposition = [0, 1, 4]\nlook_at = [0, 1, 0]\nfov = 3\n",
    )
    .unwrap();
    let o = gonio(&x).arg("view").arg(&bad).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("bad.toml:4") && err.contains("fov"), "{err}");
    let o = gonio(&x)
        .arg("preview")
        .arg(repo().join("fixtures/ldt/invalid/truncated.exr"))
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(String::from_utf8_lossy(&o.stderr).contains("truncated.exr"));
}

/// A room `gonio new room` just wrote opens in the viewer as it is (no lights: a dark frame),
/// and, with its example luminaire, shows what `gonio render` shows.
#[test]
fn view_opens_a_new_room_at_once() {
    let x = XDisplay::get();
    let dir = tempfile::tempdir().unwrap();
    let room = dir.path().join("room");
    run(gonio(&x)
        .args(["new", "room"])
        .arg(&room)
        .args(["--size", "6x4x2.8"]));
    let scene = room.join("room.toml");
    let shot = dir.path().join("dark.png");
    let o = run(gonio(&x)
        .arg("view")
        .arg(&scene)
        .args([
            "--no-ui",
            "--frames",
            "3",
            "--width",
            "160",
            "-v",
            "--screenshot",
        ])
        .arg(&shot));
    assert!(String::from_utf8_lossy(&o.stderr).contains("3 frames"));
    assert_eq!(rgb(&shot).dimensions(), (160, 90));

    crate::new::with_example_light(&scene);
    let (shot, reference) = (dir.path().join("view.png"), dir.path().join("render.png"));
    run(gonio(&x)
        .arg("view")
        .arg(&scene)
        .args([
            "--no-ui",
            "--frames",
            "10",
            "--width",
            "160",
            "--screenshot",
        ])
        .arg(&shot));
    run(gonio(&x)
        .arg("render")
        .arg(&scene)
        .args(["--width", "160", "-o"])
        .arg(&reference));
    let (a, b) = (rgb(&shot), rgb(&reference));
    assert!(brightest(&b) > 150, "the room is lit");
    assert_matches(&a, &b, "new-room-view", 0.05);
}

/// The test room with one LDT, as `gonio render` sees it: a scene beside copies of its files.
fn render_test_room(x: &XDisplay, dir: &Path, ldt: &Path, out: &Path) -> image::RgbImage {
    let room = repo().join("fixtures/scenes/test-room");
    let work = dir.join("reference-room");
    std::fs::create_dir_all(&work).unwrap();
    for f in ["test-room.obj", "test-room.mtl"] {
        std::fs::copy(room.join(f), work.join(f)).unwrap();
    }
    let name = format!("light.{}", ldt.extension().unwrap().to_str().unwrap());
    std::fs::copy(ldt, work.join(&name)).unwrap();
    let text = std::fs::read_to_string(room.join("test-room.toml"))
        .unwrap()
        .replace("ies = \"downlight.ies\"", &format!("ldt = \"{name}\""));
    assert!(text.contains(&name));
    std::fs::write(work.join("room.toml"), text).unwrap();
    run(gonio(x)
        .arg("render")
        .arg(work.join("room.toml"))
        .args(["--width", "160", "-o"])
        .arg(out));
    rgb(out)
}

/// Collects the child's stderr lines on a thread.
fn lines(child: &mut Child) -> Receiver<String> {
    let (tx, rx) = channel();
    let err = child.stderr.take().unwrap();
    std::thread::spawn(move || {
        for l in BufReader::new(err).lines().map_while(Result::ok) {
            if tx.send(l).is_err() {
                break;
            }
        }
    });
    rx
}

/// Waits (generously: lavapipe and a busy machine are slow; the test checks outcomes, not
/// speed) until the running preview's screenshot matches `want`.
/// Waits until the screenshot matches `want`, failing if the viewer exits first (so a wait
/// after a storm of saves or a delete also asserts that it is still running).
fn wait_for_match(child: &mut Child, shot: &Path, want: &image::RgbImage, what: &str) {
    let end = Instant::now() + Duration::from_secs(120);
    let mut last = f32::NAN;
    while Instant::now() < end {
        assert!(
            child.try_wait().unwrap().is_none(),
            "gonio preview exited while waiting for {what}"
        );
        if let Ok(img) = image::open(shot) {
            let img = img.into_rgb8();
            if img.dimensions() == want.dimensions() {
                last = flip(&img, want);
                if last < 0.05 {
                    return;
                }
            }
        }
        std::thread::sleep(Duration::from_millis(200));
    }
    panic!("{what}: the preview never matched (last mean FLIP {last})");
}

fn wait_for_line(rx: &Receiver<String>, needle: &str) -> String {
    let end = Instant::now() + Duration::from_secs(120);
    while Instant::now() < end {
        if let Ok(l) = rx.recv_timeout(Duration::from_millis(200))
            && l.contains(needle)
        {
            return l;
        }
    }
    panic!("no line containing {needle:?} from gonio preview");
}

fn modified(p: &Path) -> std::time::SystemTime {
    std::fs::metadata(p).and_then(|m| m.modified()).unwrap()
}

/// Waits until `p` has been replaced since `since`.
fn wait_for_rewrite(p: &Path, since: std::time::SystemTime) {
    let end = Instant::now() + Duration::from_secs(120);
    while Instant::now() < end {
        if std::fs::metadata(p)
            .and_then(|m| m.modified())
            .is_ok_and(|t| t > since)
        {
            return;
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    panic!("{} was not rewritten", p.display());
}

struct KillOnDrop(Child);

/// Starts `cmd` (a viewer that keeps running) with its stderr piped for [`lines`].
fn spawn(cmd: &mut Command) -> KillOnDrop {
    KillOnDrop(
        cmd.stderr(Stdio::piped())
            .stdout(Stdio::null())
            .spawn()
            .unwrap(),
    )
}

/// Starts `gonio preview WATCHED` without the panel at 160 px wide, writing a screenshot of
/// every frame to `shot`; and its stderr lines.
fn preview(x: &XDisplay, watched: &Path, shot: &Path) -> (KillOnDrop, Receiver<String>) {
    let mut child = spawn(
        gonio(x)
            .arg("preview")
            .arg(watched)
            .args(["--no-ui", "--width", "160", "--screenshot"])
            .arg(shot),
    );
    let log = lines(&mut child.0);
    (child, log)
}

impl Drop for KillOnDrop {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

#[test]
fn preview_reloads_on_save_and_keeps_the_last_good_ldt_on_garbage() {
    let x = XDisplay::get();
    let dir = tempfile::tempdir().unwrap();
    let painted = repo().join("fixtures/ldt/painted");
    let (spot, washer) = (
        painted.join("narrow-spot.exr"),
        painted.join("wall-washer.hdr"),
    );
    // The watched file. Both distributions go in under this one name, so both must be EXR:
    // the wall washer fixture is Radiance HDR, re-encoded here by gonio-ldt.
    let watched = dir.path().join("painting.exr");
    let washer_exr = dir.path().join("washer.exr");
    let ldt =
        gonio_ldt::Ldt::decode(&std::fs::read(&washer).unwrap(), gonio_ldt::Format::Hdr).unwrap();
    std::fs::write(&washer_exr, ldt.encode(gonio_ldt::Format::Exr).unwrap()).unwrap();
    let want_spot = render_test_room(&x, dir.path(), &spot, &dir.path().join("ref-spot.png"));
    let want_washer = render_test_room(&x, dir.path(), &washer, &dir.path().join("ref-washer.png"));
    let apart = flip(&want_spot, &want_washer);
    assert!(
        apart > 0.1,
        "the two distributions must look different for this test to mean anything ({apart})"
    );

    std::fs::copy(&spot, &watched).unwrap();
    let shot = dir.path().join("shot.png");
    let (mut child, log) = preview(&x, &watched, &shot);
    wait_for_match(&mut child.0, &shot, &want_spot, "the first LDT");

    // An atomic save, as editors do: a temporary file renamed over the watched one.
    let tmp = dir.path().join(".painting.exr.swp");
    std::fs::copy(&washer_exr, &tmp).unwrap();
    std::fs::rename(&tmp, &watched).unwrap();
    wait_for_match(
        &mut child.0,
        &shot,
        &want_washer,
        "the atomically saved LDT",
    );

    // A save in place.
    std::fs::write(&watched, std::fs::read(&spot).unwrap()).unwrap();
    wait_for_match(&mut child.0, &shot, &want_spot, "the LDT saved in place");

    // Garbage (a half-written file): the error is reported, the process keeps running and the
    // last good LDT stays on screen.
    let bytes = std::fs::read(&washer_exr).unwrap();
    std::fs::write(&watched, &bytes[..bytes.len() / 3]).unwrap();
    let before = modified(&shot);
    let line = wait_for_line(&log, "keeping the last good LDT");
    assert!(line.contains("painting.exr"), "{line}");
    assert!(
        child.0.try_wait().unwrap().is_none(),
        "still running after a bad save"
    );
    // The frame drawn after the failed reload still shows the last good LDT.
    wait_for_rewrite(&shot, before);
    wait_for_match(
        &mut child.0,
        &shot,
        &want_spot,
        "the last good LDT after garbage",
    );

    // The rest of the write arrives: the new LDT shows.
    std::fs::write(&watched, &bytes).unwrap();
    wait_for_match(
        &mut child.0,
        &shot,
        &want_washer,
        "the LDT after the bad save",
    );
}

#[test]
fn preview_survives_200_saves_in_10_s_a_delete_and_a_recreate() {
    let x = XDisplay::get();
    let dir = tempfile::tempdir().unwrap();
    let painted = repo().join("fixtures/ldt/painted");
    let spot = std::fs::read(painted.join("narrow-spot.exr")).unwrap();
    let washer = gonio_ldt::Ldt::decode(
        &std::fs::read(painted.join("wall-washer.hdr")).unwrap(),
        gonio_ldt::Format::Hdr,
    )
    .unwrap()
    .encode(gonio_ldt::Format::Exr)
    .unwrap();
    let (spot_exr, washer_exr) = (dir.path().join("spot.exr"), dir.path().join("washer.exr"));
    std::fs::write(&spot_exr, &spot).unwrap();
    std::fs::write(&washer_exr, &washer).unwrap();
    let want_spot = render_test_room(&x, dir.path(), &spot_exr, &dir.path().join("ref-spot.png"));
    let want_washer = render_test_room(
        &x,
        dir.path(),
        &washer_exr,
        &dir.path().join("ref-washer.png"),
    );

    let watched = dir.path().join("painting.exr");
    std::fs::write(&watched, &washer).unwrap();
    let shot = dir.path().join("shot.png");
    let (mut child, _log) = preview(&x, &watched, &shot);
    wait_for_match(&mut child.0, &shot, &want_washer, "the first LDT");

    // 200 saves in 10 s, in place, alternating, some of them cut short (as a save caught half
    // way); the last one is the spot, whole.
    for k in 0..200 {
        let bytes = if k % 2 == 0 { &washer } else { &spot };
        let bytes = if k % 7 == 3 && k < 199 {
            &bytes[..bytes.len() / 2]
        } else {
            &bytes[..]
        };
        std::fs::write(&watched, bytes).unwrap();
        std::thread::sleep(Duration::from_millis(50));
    }
    wait_for_match(
        &mut child.0,
        &shot,
        &want_spot,
        "the last save of the storm",
    );

    // Deleted: the preview keeps running on what it has.
    std::fs::remove_file(&watched).unwrap();
    std::thread::sleep(Duration::from_secs(2));
    wait_for_match(
        &mut child.0,
        &shot,
        &want_spot,
        "the last good LDT after the delete",
    );

    // Re-created: the new file shows.
    std::fs::write(&watched, &washer).unwrap();
    wait_for_match(&mut child.0, &shot, &want_washer, "the re-created file");
}

#[test]
fn the_panel_leaves_the_viewport_at_the_scene_size_and_aspect() {
    // With the panel shown the window is wider; the 3D view beside it keeps the scene's framing,
    // so its screenshot is the same picture as without the panel.
    let x = XDisplay::get();
    let dir = tempfile::tempdir().unwrap();
    let scene = repo().join("fixtures/scenes/test-room/test-room.toml");
    let (with, without) = (dir.path().join("ui.png"), dir.path().join("no-ui.png"));
    run(gonio(&x)
        .arg("view")
        .arg(&scene)
        .args(["--frames", "3", "--width", "160", "--screenshot"])
        .arg(&with));
    run(gonio(&x)
        .arg("view")
        .arg(&scene)
        .args(["--no-ui", "--frames", "3", "--width", "160", "--screenshot"])
        .arg(&without));
    let (a, b) = (rgb(&with), rgb(&without));
    assert_eq!(a.dimensions(), (160, 120));
    assert!(brightest(&b) > 100, "lit");
    assert_matches(&a, &b, "test-room-panel", 0.05);
    // The preview shows its panel (LDT image, polar diagram) the same way.
    let shot = dir.path().join("preview.png");
    let ies = repo().join("fixtures/scenes/test-room/downlight.ies");
    run(gonio(&x)
        .arg("preview")
        .arg(&ies)
        .args([
            "--frames",
            "3",
            "--width",
            "160",
            "--ldt-size",
            "128",
            "--screenshot",
        ])
        .arg(&shot));
    assert_eq!(rgb(&shot).dimensions(), (160, 120));
}

/// Runs `xdotool ARGS…` on the test's display.
fn xdotool(x: &XDisplay, args: &[&str]) -> String {
    let o = Command::new("xdotool")
        .args(args)
        .env("DISPLAY", &x.name)
        .output()
        .expect("cannot run xdotool: install it (apt-get install xdotool)");
    assert!(
        o.status.success(),
        "xdotool {args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

#[test]
fn f12_saves_png_and_exr_and_ctrl_s_without_edits_leaves_the_scene_alone() {
    let x = XDisplay::get();
    let dir = copy_of_fixture_scene("test-room");
    let scene = dir.path().join("test-room.toml");
    let original = std::fs::read(&scene).unwrap();
    let shot = dir.path().join("shot.png");
    let mut child = spawn(
        gonio(&x)
            .current_dir(dir.path())
            .arg("view")
            .arg(&scene)
            .args(["--width", "160", "--ldt-size", "128", "--screenshot"])
            .arg(&shot),
    );
    let log = lines(&mut child.0);
    let end = Instant::now() + Duration::from_secs(120);
    while !shot.exists() {
        assert!(Instant::now() < end, "no first frame");
        assert!(child.0.try_wait().unwrap().is_none(), "gonio view exited");
        std::thread::sleep(Duration::from_millis(100));
    }
    // The title names the scene's path, which is unique to this test's folder.
    let unique = dir
        .path()
        .file_name()
        .unwrap()
        .to_str()
        .unwrap()
        .to_string();
    let id = xdotool(&x, &["search", "--name", &unique]);
    let id = id.lines().next().unwrap().trim().to_string();
    xdotool(&x, &["windowfocus", "--sync", &id]);
    xdotool(&x, &["key", "--clearmodifiers", "F12"]);
    let line = wait_for_line(&log, "wrote ");
    let files: Vec<String> = file_names(dir.path())
        .into_iter()
        .filter(|n| n.starts_with("test-room-"))
        .collect();
    let png = files
        .iter()
        .find(|n| n.ends_with(".png"))
        .unwrap_or_else(|| panic!("{line}; {files:?}"));
    let exr = files
        .iter()
        .find(|n| n.ends_with(".exr"))
        .unwrap_or_else(|| panic!("{line}; {files:?}"));
    assert_eq!(rgb(&dir.path().join(png)).dimensions(), (160, 120));
    let bytes = std::fs::read(dir.path().join(exr)).unwrap();
    assert_eq!(&bytes[..4], &[0x76, 0x2f, 0x31, 0x01], "OpenEXR magic");

    xdotool(&x, &["key", "--clearmodifiers", "ctrl+s"]);
    wait_for_line(&log, "nothing changed since the last save");
    assert_eq!(std::fs::read(&scene).unwrap(), original);
    assert!(!dir.path().join("test-room.toml.bak").exists());
    assert!(child.0.try_wait().unwrap().is_none(), "still running");
}

#[test]
fn false_colour_and_fixed_look_match_gonio_render_too() {
    // The viewer's false-colour view (bands and legend) and a fixed exposure with the other
    // shading and tone curve go through the renderer's own display pass, like `gonio render`.
    let x = XDisplay::get();
    let dir = tempfile::tempdir().unwrap();
    let scene = repo().join("fixtures/scenes/test-room/test-room.toml");
    for (name, flags) in [
        ("false-colour", &["--false-colour"][..]),
        (
            "fixed-look",
            &["--exposure", "3", "--shading", "point", "--tone", "agx"][..],
        ),
    ] {
        let (shot, reference) = (
            dir.path().join(format!("{name}-view.png")),
            dir.path().join(format!("{name}-render.png")),
        );
        run(gonio(&x)
            .arg("view")
            .arg(&scene)
            .args(["--no-ui", "--frames", "2", "--width", "240"])
            .args(flags)
            .arg("--screenshot")
            .arg(&shot));
        run(gonio(&x)
            .arg("render")
            .arg(&scene)
            .args(["--width", "240"])
            .args(flags)
            .arg("-o")
            .arg(&reference));
        let (a, b) = (rgb(&shot), rgb(&reference));
        assert!(brightest(&b) > 100, "{name}: the reference shows something");
        assert_matches(&a, &b, &format!("test-room-{name}"), 0.05);
    }
}

#[test]
fn preview_and_scene_files_take_an_eulumdat_file() {
    // The same EULUMDAT file through `gonio preview` (decoded by content) and through a scene
    // file's `photometry = "….ldt"` key rendered by `gonio render`: the same lit picture.
    let x = XDisplay::get();
    let dir = tempfile::tempdir().unwrap();
    let ldt = repo().join("fixtures/eulumdat/valid/isym2.ldt");
    let room = repo().join("fixtures/scenes/test-room");
    for f in ["test-room.obj", "test-room.mtl"] {
        std::fs::copy(room.join(f), dir.path().join(f)).unwrap();
    }
    std::fs::copy(&ldt, dir.path().join("lum.ldt")).unwrap();
    let text = std::fs::read_to_string(room.join("test-room.toml"))
        .unwrap()
        .replace("ies = \"downlight.ies\"", "photometry = \"lum.ldt\"");
    assert!(text.contains("photometry = \"lum.ldt\""));
    std::fs::write(dir.path().join("room.toml"), text).unwrap();
    let reference = dir.path().join("render.png");
    run(gonio(&x)
        .arg("render")
        .arg(dir.path().join("room.toml"))
        .args(["--width", "160", "-o"])
        .arg(&reference));
    let shot = dir.path().join("preview.png");
    run(gonio(&x)
        .arg("preview")
        .arg(dir.path().join("lum.ldt"))
        .args(["--no-ui", "--frames", "5", "--width", "160", "--screenshot"])
        .arg(&shot));
    let (a, b) = (rgb(&shot), rgb(&reference));
    assert!(brightest(&b) > 100, "the EULUMDAT light lights the room");
    assert_matches(&a, &b, "eulumdat-preview", 0.05);
    // And it is this luminaire, not the room's own downlight.
    let own = dir.path().join("own.png");
    run(gonio(&x)
        .arg("render")
        .arg(room.join("test-room.toml"))
        .args(["--width", "160", "-o"])
        .arg(&own));
    let apart = flip(&a, &rgb(&own));
    assert!(
        apart > 0.05,
        "the preview shows the room's downlight ({apart})"
    );
}

#[test]
fn preview_with_a_catalogue_lists_the_previewed_luminaire_first() {
    // Three real EULUMDAT files indexed by `gonio catalogue index`; previewing one of them, the
    // viewer's list (searched on its worker, reported by -v when the frames are drawn) has it
    // first at distance 0 (up to rounding), then the other two.
    let x = XDisplay::get();
    let dir = tempfile::tempdir().unwrap();
    let cat = dir.path().join("cat");
    std::fs::create_dir(&cat).unwrap();
    for f in ["sample8.ldt", "sample5.ldt", "sample9.ldt"] {
        std::fs::copy(
            repo()
                .join("fixtures/eulumdat/valid/corpus/123VincentB+eulumdat-py")
                .join(f),
            cat.join(f),
        )
        .unwrap();
    }
    let db = dir.path().join("lights.sqlite");
    run(crate::gonio_command()
        .args(["catalogue", "index"])
        .arg(&cat)
        .arg("-o")
        .arg(&db));
    let o = run(gonio(&x)
        .arg("preview")
        .arg(cat.join("sample8.ldt"))
        .arg("--catalogue")
        .arg(&db)
        .args(["--frames", "2", "--width", "160", "--ldt-size", "64", "-v"]));
    let text =
        String::from_utf8_lossy(&o.stdout).into_owned() + &String::from_utf8_lossy(&o.stderr);
    let hits: Vec<&str> = text.lines().filter(|l| l.contains("catalogue ")).collect();
    assert_eq!(hits.len(), 3, "{text}");
    let distance = |line: &str| -> f64 {
        let rest = line.split(" · distance ").nth(1).unwrap();
        rest.split(' ').next().unwrap().parse().unwrap()
    };
    assert!(
        hits[0].contains("catalogue 1. ") && hits[0].ends_with("sample8.ldt"),
        "{text}"
    );
    // Zero up to the descriptor's f16 rounding; the others are far.
    assert!(distance(hits[0]) < 1e-3, "{text}");
    assert!(distance(hits[1]) > 0.1, "{text}");
    assert!(
        hits[1].contains("catalogue 2. ") && !hits[1].ends_with("sample8.ldt"),
        "{text}"
    );
}

/// The figures of a preview's `reloaded FILE: flux X lm (+N %); peak Y cd at θ A°, φ B°; …`
/// line: for each `; `-separated figure, the numbers of its value and whether it shows a change.
fn figures_of_line(line: &str) -> Vec<(Vec<f64>, bool)> {
    let (_, figures) = line
        .split_once(": flux ")
        .expect("the figures follow the file");
    figures
        .split("; ")
        .map(|part| {
            let (value, change) = match part.split_once(" (") {
                Some((v, _)) => (v, true),
                None => (part, false),
            };
            let numbers = value
                .split(|c: char| !(c.is_ascii_digit() || c == '.'))
                .filter_map(|w| w.parse::<f64>().ok())
                .collect();
            (numbers, change)
        })
        .collect()
}

#[test]
fn preview_tells_the_figures_of_each_save_as_gonio_info_does() {
    let x = XDisplay::get();
    let dir = tempfile::tempdir().unwrap();
    let painted = repo().join("fixtures/ldt/painted");
    let watched = dir.path().join("painting.hdr");
    std::fs::copy(painted.join("soft-spot.hdr"), &watched).unwrap();
    let shot = dir.path().join("shot.png");
    let (_child, log) = preview(&x, &watched, &shot);
    // Wait for the first frame, then save the wall-washer over the painting, as editors do.
    let end = Instant::now() + Duration::from_secs(120);
    while !shot.exists() && Instant::now() < end {
        std::thread::sleep(Duration::from_millis(200));
    }
    let washer = painted.join("wall-washer.hdr");
    let tmp = dir.path().join(".painting.hdr.swp");
    std::fs::copy(&washer, &tmp).unwrap();
    std::fs::rename(&tmp, &watched).unwrap();
    let line = wait_for_line(&log, "reloaded");
    let got = figures_of_line(&line);
    let info = crate::info_json(&washer);
    let f = |k: &str, sub: Option<&str>| {
        let v = &info[k];
        sub.map_or(v, |s| &v[s]).as_f64().unwrap()
    };
    let pair = |k: &str| vec![f(k, Some("c0_c180")), f(k, Some("c90_c270"))];
    let want: Vec<Vec<f64>> = vec![
        vec![f("total_flux_lm", None)],
        vec![
            f("max_candela", None),
            f("max_candela_direction_deg", Some("theta")),
            f("max_candela_direction_deg", Some("phi")),
        ],
        pair("beam_angle_deg"),
        pair("field_angle_deg"),
        vec![100.0 * f("downward_flux_fraction", None)],
    ];
    assert_eq!(got.len(), want.len(), "{line}");
    for ((numbers, _), w) in got.iter().zip(&want) {
        // "beam C0 / C90 a° / b°": the name's numbers come first, the values last.
        assert!(numbers.len() >= w.len(), "{line}");
        for (g, w) in numbers[numbers.len() - w.len()..].iter().zip(w) {
            // The line prints one decimal.
            assert!((g - w).abs() <= 0.051, "{line:?}: {g} vs {w}");
        }
    }
    // The soft spot and the wall-washer differ in flux and peak: both show their change.
    assert!(got[0].1 && got[1].1, "{line}");
    drop(_child);

    // `--lumens 1500`: the saved painting is told at 1500 lm, its angles unchanged.
    std::fs::copy(painted.join("soft-spot.hdr"), &watched).unwrap();
    let _ = std::fs::remove_file(&shot);
    let mut child = spawn(
        gonio(&x)
            .arg("preview")
            .arg(&watched)
            .args([
                "--lumens",
                "1500",
                "--guide",
                "--width",
                "160",
                "--screenshot",
            ])
            .arg(&shot),
    );
    let log = lines(&mut child.0);
    let end = Instant::now() + Duration::from_secs(120);
    while !shot.exists() && Instant::now() < end {
        std::thread::sleep(Duration::from_millis(200));
    }
    std::fs::copy(&washer, &tmp).unwrap();
    std::fs::rename(&tmp, &watched).unwrap();
    let line = wait_for_line(&log, "reloaded");
    let scaled = figures_of_line(&line);
    assert!((scaled[0].0[0] - 1500.0).abs() <= 0.051, "{line}");
    let k = 1500.0 / f("total_flux_lm", None);
    assert!(
        (scaled[1].0[0] - k * f("max_candela", None)).abs() <= 0.051,
        "{line}"
    );
    assert_eq!(scaled[2].0, got[2].0, "{line}");
}

/// A closed box room 6 m × 4 m, 2.5 m high (floor y = 0, ceiling y = 2.5), one downlight, no
/// interreflections (a quick start), seen from low down looking up towards the ceiling.
fn box_room(dir: &Path) -> std::path::PathBuf {
    let obj = "v -3 0 -2\nv 3 0 -2\nv 3 0 2\nv -3 0 2\n\
               v -3 2.5 -2\nv 3 2.5 -2\nv 3 2.5 2\nv -3 2.5 2\n\
               f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
    std::fs::write(dir.join("box.obj"), obj).unwrap();
    std::fs::copy(
        repo().join("fixtures/scenes/test-room/downlight.ies"),
        dir.join("downlight.ies"),
    )
    .unwrap();
    let toml = "# A box to light.\n[camera]\nposition = [0.0, 1.2, 1.5]\nlook_at = [0.3, 1.9, -1.0]\n\
                fov_y_deg = 60.0\n\n[render]\nwidth = 320\nheight = 240\nindirect = false\n\n\
                [[model]]\npath = \"box.obj\"\n\n[[light]]\nname = \"first\"   # the one we had\n\
                ies = \"downlight.ies\"\nposition = [-1.0, 2.45, 0.0]\naim = [0.0, -1.0, 0.0]\ncct_k = 3000\n";
    let path = dir.join("box.toml");
    std::fs::write(&path, toml).unwrap();
    path
}

/// Starts `gonio view SCENE --no-ui` (the window is the 320 × 240 view), waits for its first
/// frame and focuses it; returns the process, its stderr lines and the window id.
fn view_and_focus(
    x: &XDisplay,
    dir: &Path,
    scene: &Path,
) -> (KillOnDrop, Receiver<String>, String) {
    let shot = dir.join("shot.png");
    let mut child = spawn(
        gonio(x)
            .current_dir(dir)
            .arg("view")
            .arg(scene)
            .args(["--no-ui", "--ldt-size", "64", "--screenshot"])
            .arg(&shot),
    );
    let log = lines(&mut child.0);
    let end = Instant::now() + Duration::from_secs(120);
    while !shot.exists() {
        assert!(Instant::now() < end, "no first frame");
        assert!(child.0.try_wait().unwrap().is_none(), "gonio view exited");
        std::thread::sleep(Duration::from_millis(100));
    }
    let unique = dir.file_name().unwrap().to_str().unwrap().to_string();
    let id = xdotool(x, &["search", "--name", &unique]);
    let id = id.lines().next().unwrap().trim().to_string();
    xdotool(x, &["windowfocus", "--sync", &id]);
    (child, log, id)
}

fn key(x: &XDisplay, k: &str) {
    xdotool(x, &["key", "--clearmodifiers", k]);
    // One frame apart, so each key is its own event.
    std::thread::sleep(Duration::from_millis(300));
}

#[test]
fn a_click_on_the_ceiling_adds_a_luminaire_where_the_pixels_ray_meets_it_and_it_saves() {
    let x = XDisplay::get();
    let dir = tempfile::tempdir().unwrap();
    let scene = box_room(dir.path());
    let original = std::fs::read_to_string(&scene).unwrap();
    let (mut child, log, id) = view_and_focus(&x, dir.path(), &scene);
    // The pixel clicked, and where its ray meets the ceiling, by hand from the camera model
    // (docs: basis f, r = f × up, u = r × f; pixel centre (i + ½, j + ½); y up).
    let (i, j, w, h) = (200u32, 30u32, 320.0f64, 240.0f64);
    let (eye, look) = ([0.0, 1.2, 1.5], [0.3, 1.9, -1.0]);
    let norm = |v: [f64; 3]| {
        let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        v.map(|c| c / l)
    };
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let f = norm([0, 1, 2].map(|k| look[k] - eye[k]));
    let r = norm(cross(f, [0.0, 1.0, 0.0]));
    let u = cross(r, f);
    let t = (30f64.to_radians()).tan();
    let px = 2.0 * (f64::from(i) + 0.5) / w - 1.0;
    let py = 1.0 - 2.0 * (f64::from(j) + 0.5) / h;
    let d = [0, 1, 2].map(|k| f[k] + px * t * (w / h) * r[k] + py * t * u[k]);
    let s = (2.5 - eye[1]) / d[1];
    let want = [0, 1, 2].map(|k| eye[k] + s * d[k]);
    assert!(
        want[0].abs() < 3.0 && want[2].abs() < 2.0,
        "on the ceiling: {want:?}"
    );

    key(&x, "n");
    xdotool(
        &x,
        &["mousemove", "--window", &id, &i.to_string(), &j.to_string()],
    );
    std::thread::sleep(Duration::from_millis(300));
    xdotool(&x, &["mousedown", "1"]);
    std::thread::sleep(Duration::from_millis(100));
    xdotool(&x, &["mouseup", "1"]);
    let added = wait_for_line(&log, "added ");
    key(&x, "ctrl+s");
    wait_for_line(&log, "saved ");
    assert!(child.0.try_wait().unwrap().is_none(), "still running");

    let text = std::fs::read_to_string(&scene).unwrap();
    assert!(
        text.starts_with(&original),
        "the file as it was, the new light after it:\n{text}"
    );
    let desc = gonio_render::parse_scene(&text, "box.toml").unwrap();
    assert_eq!(desc.lights.len(), 2, "{text}");
    let new = &desc.lights[1];
    let miss = (0..3)
        .map(|k| (new.position[k] - want[k]).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!(miss < 0.01, "{:?} vs {want:?} ({added})", new.position);
    assert!(
        (new.aim[1] + 1.0).abs() < 1e-9,
        "aimed straight down: {:?}",
        new.aim
    );
    assert_eq!(new.name, "downlight");
    assert_eq!(
        new.source,
        gonio_render::LightSource::Ies("downlight.ies".into())
    );
    assert_eq!(
        new.cct_k,
        Some(3000.0),
        "the colour of the selected or first light"
    );
    // Reloaded, the scene has the lights the viewer had: the first as loaded, the new one at the
    // position the viewer said (to its four decimals), and it renders.
    let before = gonio_render::parse_scene(&original, "box.toml").unwrap();
    let same = |a: &gonio_render::LightDesc, b: &gonio_render::LightDesc| {
        let strip = |l: &gonio_render::LightDesc| gonio_render::LightDesc {
            location: None,
            ..l.clone()
        };
        strip(a) == strip(b)
    };
    assert!(same(&desc.lights[0], &before.lights[0]));
    let said: Vec<f64> = added
        .split('[')
        .nth(1)
        .unwrap()
        .trim_end_matches(']')
        .split(',')
        .map(|c| c.trim().parse().unwrap())
        .collect();
    for (said, got) in said.iter().zip(new.position) {
        assert!((said - got).abs() <= 5e-5, "{added} vs {:?}", new.position);
    }
    let out = dir.path().join("render.png");
    run(gonio(&x).arg("render").arg(&scene).arg("-o").arg(&out));
    assert!(brightest(&rgb(&out)) > 100);
}

#[test]
fn copy_delete_and_undo_back_to_the_start_give_the_scene_file_byte_for_byte() {
    let x = XDisplay::get();
    let dir = tempfile::tempdir().unwrap();
    let scene = box_room(dir.path());
    let original = std::fs::read(&scene).unwrap();
    let (_child, log, _) = view_and_focus(&x, dir.path(), &scene);
    let tables = || {
        std::fs::read_to_string(&scene)
            .unwrap()
            .matches("[[light]]")
            .count()
    };
    // Copy every light and save: two tables.
    key(&x, "ctrl+a");
    key(&x, "ctrl+d");
    wait_for_line(&log, "copied 1 lights");
    key(&x, "ctrl+s");
    wait_for_line(&log, "saved ");
    assert_eq!(tables(), 2);
    // Delete them all and save: none.
    key(&x, "ctrl+a");
    key(&x, "Delete");
    wait_for_line(&log, "deleted 2 lights");
    key(&x, "ctrl+s");
    wait_for_line(&log, "saved ");
    assert_eq!(tables(), 0);
    // Undo both and save: the file as it was, comments and all.
    key(&x, "ctrl+z");
    wait_for_line(&log, "undo: 2 lights");
    key(&x, "ctrl+z");
    wait_for_line(&log, "undo: 1 lights");
    key(&x, "ctrl+s");
    wait_for_line(&log, "saved ");
    assert_eq!(
        String::from_utf8(std::fs::read(&scene).unwrap()).unwrap(),
        String::from_utf8(original).unwrap()
    );
    // Redo is there too: the copy comes back.
    key(&x, "ctrl+shift+z");
    wait_for_line(&log, "redo: 2 lights");
}

#[test]
fn ctrl_f_fills_a_field_array_as_gonio_calc_fill_does_and_ctrl_s_saves_the_same_file() {
    let x = XDisplay::get();
    let dir = tempfile::tempdir().unwrap();
    let ies = dir.path().join("downlight.ies");
    std::fs::copy(repo().join("fixtures/scenes/office/downlight.ies"), &ies).unwrap();
    let room = dir.path().join("fillroom");
    run(gonio(&x)
        .args(["new", "room"])
        .arg(&room)
        .args(["--size", "4x3x2.6", "--required-lux", "900", "--luminaire"])
        .arg(&ies));
    let scene = room.join("room.toml");
    let original = std::fs::read_to_string(&scene).unwrap();
    // What `gonio calc --fill --write` makes of the same file, on a copy beside it.
    let expected = room.join("expected.toml");
    std::fs::write(&expected, &original).unwrap();
    run(gonio(&x)
        .arg("calc")
        .arg(&expected)
        .args(["--fill", "luminaires", "--write"]));
    let want = std::fs::read_to_string(&expected).unwrap();
    assert_ne!(want, original, "the fill changes the counts");

    let (_child, log, _) = view_and_focus(&x, &room, &scene);
    key(&x, "ctrl+f");
    let answer = wait_for_line(&log, "luminaires pass (");
    key(&x, "ctrl+s");
    wait_for_line(&log, "saved ");
    assert_eq!(std::fs::read_to_string(&scene).unwrap(), want, "{answer}");
    // One undo takes the fill back: saved, the file as it was.
    key(&x, "ctrl+z");
    wait_for_line(&log, "undo: ");
    key(&x, "ctrl+s");
    wait_for_line(&log, "saved ");
    assert_eq!(std::fs::read_to_string(&scene).unwrap(), original);
}
