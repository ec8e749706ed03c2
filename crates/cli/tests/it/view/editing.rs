//! Editing the light list in a real window: a click on the ceiling adds a luminaire where the
//! pixel's ray meets it, copy, delete, undo and redo, each saved with Ctrl+S; Ctrl+F fills a
//! field array as `gonio calc --fill` does.

use std::path::Path;
use std::sync::mpsc::Receiver;
use std::time::Duration;

use super::*;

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
    let id = first_frame_and_focus(x, &mut child, &shot, dir);
    (child, log, id)
}

/// Presses the key `k` in the focused window.
fn key(x: &XDisplay, k: &str) {
    xdotool(x, &["key", "--clearmodifiers", k]);
    // One frame apart, so each key is its own event.
    std::thread::sleep(Duration::from_millis(300));
}

/// Presses `keys` in turn and waits for the viewer's log line that says what they did.
fn keys(x: &XDisplay, log: &Receiver<String>, keys: &[&str], said: &str) {
    for k in keys {
        key(x, k);
    }
    wait_for_line(log, said);
}

#[test]
fn a_click_on_the_ceiling_adds_a_luminaire_where_the_pixels_ray_meets_it_and_it_saves() {
    let _focus = focus();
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
    let _focus = focus();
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
    keys(&x, &log, &["ctrl+a", "ctrl+d"], "copied 1 lights");
    keys(&x, &log, &["ctrl+s"], "saved ");
    assert_eq!(tables(), 2);
    // Delete them all and save: none.
    keys(&x, &log, &["ctrl+a", "Delete"], "deleted 2 lights");
    keys(&x, &log, &["ctrl+s"], "saved ");
    assert_eq!(tables(), 0);
    // Undo both and save: the file as it was, comments and all.
    keys(&x, &log, &["ctrl+z"], "undo: 2 lights");
    keys(&x, &log, &["ctrl+z"], "undo: 1 lights");
    keys(&x, &log, &["ctrl+s"], "saved ");
    assert_eq!(
        String::from_utf8(std::fs::read(&scene).unwrap()).unwrap(),
        String::from_utf8(original).unwrap()
    );
    // Redo is there too: the copy comes back.
    keys(&x, &log, &["ctrl+shift+z"], "redo: 2 lights");
}

#[test]
fn ctrl_f_fills_a_field_array_as_gonio_calc_fill_does_and_ctrl_s_saves_the_same_file() {
    let _focus = focus();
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
    keys(&x, &log, &["ctrl+s"], "saved ");
    assert_eq!(std::fs::read_to_string(&scene).unwrap(), want, "{answer}");
    // One undo takes the fill back: saved, the file as it was.
    keys(&x, &log, &["ctrl+z"], "undo: ");
    keys(&x, &log, &["ctrl+s"], "saved ");
    assert_eq!(std::fs::read_to_string(&scene).unwrap(), original);
}
