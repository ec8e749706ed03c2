//! `gonio preview`: reloads on save, keeps the last good LDT on garbage, survives a burst of
//! saves, takes EULUMDAT, lists a catalogue's nearest luminaires and tells each save's figures
//! as `gonio info` does.

use std::time::{Duration, Instant};

use super::*;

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
