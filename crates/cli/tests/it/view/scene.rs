//! `gonio view` on a scene file against `gonio render`: the same picture, false colour and a
//! fixed look, the viewport at the scene's size beside the panel, F12 and Ctrl+S, a new room,
//! bad input refused.

use super::*;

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

#[test]
fn f12_saves_png_and_exr_and_ctrl_s_without_edits_leaves_the_scene_alone() {
    let _focus = focus();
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
    // The title names the scene's path, which is unique to this test's folder.
    first_frame_and_focus(&x, &mut child, &shot, dir.path());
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
