//! `gonio view` and `gonio preview` end to end: the real binary in a real window on an X server.
//!
//! Each test uses `$DISPLAY` when it is set (e.g. under `xvfb-run`), and otherwise starts its own
//! Xvfb, which picks a free display itself (`-displayfd`), so the tests run the same on a desktop,
//! under `xvfb-run` and in CI where no display exists. Windows are kept small: lavapipe is slow.

mod editing;
mod preview;
mod scene;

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

/// Waits up to two minutes for a viewer's first frame (its `--screenshot` file `shot`) and
/// focuses its window, found by the name of the test's folder `dir` (in the title, as the
/// scene's path is); returns the window id.
fn first_frame_and_focus(x: &XDisplay, child: &mut KillOnDrop, shot: &Path, dir: &Path) -> String {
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
    id
}

/// The keyboard focus of the test's display, for a test that types or clicks into its window:
/// on one shared display (`xvfb-run`) two such tests at once would take the focus from each
/// other, and keys would reach the other test's window.
fn focus() -> std::sync::MutexGuard<'static, ()> {
    static FOCUS: std::sync::Mutex<()> = std::sync::Mutex::new(());
    // A test that failed holding it leaves nothing to repair.
    FOCUS
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}
