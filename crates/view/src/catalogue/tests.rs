//! The catalogue in the viewer on a small real catalogue: each file finds itself, the worker
//! answers the newest request, a pick lights the room as the query did and back restores it.

use std::path::{Path, PathBuf};
use std::time::Duration;

use glam::DVec3;
use gonio_catalogue::{Catalogue, IndexWriter, content_hash, describe, read_source};
use gonio_render::LightSource;

use super::*;
use crate::state::ViewState;
use gonio_ldt::{BakeOptions, Frame, Ldt};

const FIXTURES: [&str; 3] = [
    // A real asymmetric luminaire (Isym 0, 72 C-planes), a rotational one and a quadrant one.
    "eulumdat/valid/corpus/123VincentB+eulumdat-py/sample8.ldt",
    "eulumdat/valid/corpus/123VincentB+eulumdat-py/sample5.ldt",
    "eulumdat/valid/corpus/123VincentB+eulumdat-py/sample9.ldt",
];

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures")
}

/// The three fixtures copied into `dir/cat/` and indexed, as `gonio catalogue index` would
/// (absolute paths), into `dir/lights.sqlite`; returns the copies.
fn small_catalogue(dir: &Path) -> (PathBuf, Vec<PathBuf>) {
    let cat = dir.join("cat");
    std::fs::create_dir_all(&cat).unwrap();
    let db = dir.join("lights.sqlite");
    let mut w = IndexWriter::create(&db).unwrap();
    let mut copies = Vec::new();
    for f in FIXTURES {
        let to = cat.join(Path::new(f).file_name().unwrap());
        std::fs::copy(fixtures().join(f), &to).unwrap();
        let to = std::fs::canonicalize(&to).unwrap();
        let bytes = std::fs::read(&to).unwrap();
        let entries = describe(&bytes).unwrap();
        w.add(&to.to_string_lossy(), &content_hash(&bytes), &entries)
            .unwrap();
        copies.push(to);
    }
    w.finish().unwrap();
    (db, copies)
}

/// The test room copied into `dir/room/`, its luminaire lit by `ldt = "query.exr"`.
fn room_with(dir: &Path, query: &Ldt) -> PathBuf {
    let room = dir.join("room");
    std::fs::create_dir_all(&room).unwrap();
    let src = fixtures().join("scenes/test-room");
    for f in ["test-room.obj", "test-room.mtl"] {
        std::fs::copy(src.join(f), room.join(f)).unwrap();
    }
    let toml = std::fs::read_to_string(src.join("test-room.toml"))
        .unwrap()
        .replace("ies = \"downlight.ies\"", "ldt = \"query.exr\"");
    std::fs::write(room.join("test-room.toml"), toml).unwrap();
    std::fs::write(
        room.join("query.exr"),
        query.encode(gonio_ldt::Format::Exr).unwrap(),
    )
    .unwrap();
    room.join("test-room.toml")
}

fn intensity(file: &Path) -> Box<dyn Fn(f64, f64) -> f64 + Send + Sync> {
    read_source(&std::fs::read(file).unwrap())
        .unwrap()
        .into_intensity()
}

/// Relative RMS difference of two luminaires seen from the world, over the lower
/// hemisphere every 5°, after the least-squares scale of `b` onto `a`: how differently they
/// light the room, whatever their lumens.
fn world_difference(a: &dyn Fn([f64; 3]) -> f64, b: &dyn Fn([f64; 3]) -> f64) -> f64 {
    let mut pairs = Vec::new();
    for i in 1..18 {
        for j in 0..72 {
            let (t, p) = ((5.0 * i as f64).to_radians(), (5.0 * j as f64).to_radians());
            let d = [t.sin() * p.cos(), -t.cos(), t.sin() * p.sin()];
            pairs.push((a(d), b(d)));
        }
    }
    let ab: f64 = pairs.iter().map(|(x, y)| x * y).sum();
    let bb: f64 = pairs.iter().map(|(_, y)| y * y).sum();
    let aa: f64 = pairs.iter().map(|(x, _)| x * x).sum();
    let k = ab / bb;
    let err: f64 = pairs.iter().map(|(x, y)| (x - k * y).powi(2)).sum();
    (err / aa).sqrt()
}

#[test]
fn each_file_of_a_small_catalogue_finds_itself_first() {
    let dir = tempfile::tempdir().unwrap();
    let (db, copies) = small_catalogue(dir.path());
    let cat = Catalogue::open(&db).unwrap();
    for f in &copies {
        let found = search(&cat, f).unwrap();
        assert_eq!(found.rows, 3);
        assert_eq!(found.suggestions.len(), 3, "fewer rows than NEAREST: all");
        let first = &found.suggestions[0];
        assert_eq!(Path::new(&first.hit.path), f);
        assert!(first.hit.distance < 1e-3, "{}", first.hit.distance);
        assert!((first.hit.scale - 1.0).abs() < 0.01, "{}", first.hit.scale);
        assert!(first.polar.is_some());
        // The others are farther, in order.
        let d: Vec<f64> = found.suggestions.iter().map(|s| s.hit.distance).collect();
        assert!(
            d.windows(2).all(|w| w[0] <= w[1]) && d[1] > 10.0 * d[0],
            "{d:?}"
        );
    }
    let e = search(&cat, &dir.path().join("gone.exr")).unwrap_err();
    assert!(e.contains("gone.exr: cannot read"), "{e}");
    std::fs::write(dir.path().join("junk.exr"), b"not a distribution").unwrap();
    let e = search(&cat, &dir.path().join("junk.exr")).unwrap_err();
    assert!(
        e.starts_with(&format!("{}:", dir.path().join("junk.exr").display())),
        "{e}"
    );
}

#[test]
fn the_worker_answers_the_newest_request_off_the_calling_thread() {
    let dir = tempfile::tempdir().unwrap();
    let (db, copies) = small_catalogue(dir.path());
    let woken = std::sync::Arc::new(std::sync::atomic::AtomicUsize::new(0));
    let w2 = woken.clone();
    let mut w = CatalogueWorker::start(Catalogue::open(&db).unwrap(), move || {
        w2.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
    })
    .unwrap();
    assert!(!w.pending() && w.poll().is_none());
    w.request(0, copies[0].clone());
    let newest = w.request(2, copies[2].clone());
    assert!(w.pending());
    assert!(w.wait(Duration::from_secs(60)), "no answer");
    let s = w.poll().unwrap();
    assert_eq!((s.generation, s.light), (newest, 2));
    let found = s.outcome.unwrap();
    assert_eq!(Path::new(&found.suggestions[0].hit.path), copies[2]);
    assert!(!w.pending() && w.poll().is_none(), "taken once");
    assert!(woken.load(std::sync::atomic::Ordering::SeqCst) >= 1);
}

#[test]
fn a_picked_hit_is_turned_to_light_the_room_as_the_query_and_saved_as_photometry() {
    let dir = tempfile::tempdir().unwrap();
    let (db, copies) = small_catalogue(dir.path());
    let asym = &copies[0];
    // The query: the asymmetric luminaire turned by 40° about its axis, I(θ, φ − 40°),
    // baked into an LDT image (as a designer's painted file would be).
    let f = intensity(asym);
    let alpha = 40f64.to_radians();
    let tau = std::f64::consts::TAU;
    let query = Ldt::bake_fn(
        |t, p| f(t, (p - alpha).rem_euclid(tau)),
        &BakeOptions {
            size: 128,
            samples: 2,
            source: None,
        },
    );
    let scene = room_with(dir.path(), &query);
    let (loaded, _) = crate::session::load_scene(&scene, Some(32)).unwrap();
    let mut state = ViewState::from_scene(&loaded);
    state.take_dirty();
    let before = state.lights()[0].desc.clone();

    let mut panel = CataloguePanel::new(db.display().to_string());
    let cat = Catalogue::open(&db).unwrap();
    let q = scene
        .parent()
        .unwrap()
        .join(panel.query_source(&state, 0).unwrap().path());
    panel.take(Searched {
        generation: 1,
        light: 0,
        outcome: search(&cat, &q),
        latency: Duration::ZERO,
    });
    let first = &panel.suggestions[0].hit;
    assert_eq!(Path::new(&first.path), asym.as_path());
    let rot = first.rotation_deg.unwrap();
    assert!((rot - 40.0).abs() < 2.0, "rotation {rot}°");

    let swap = panel.plan_pick(0, &state, Some(&scene)).unwrap();
    assert_eq!(
        swap.source,
        LightSource::Photometry("../cat/sample8.ldt".into())
    );
    assert_eq!(swap.file, *asym);
    apply_swap(&mut state, &swap, 0, 1.0).unwrap();
    panel.picked(0);
    let after = state.lights()[0].desc.clone();
    assert!(state.take_dirty().lights && state.is_modified());
    assert_eq!(after.source, swap.source);
    assert_eq!(after.aim, before.aim);

    // Seen from the room, the swapped luminaire in its turned frame throws the query's
    // light; in the original frame it would not.
    let frame = |o: [f64; 3]| Frame::new(before.aim, o).unwrap();
    let (fq, fs, f0) = (
        frame(before.orient),
        frame(after.orient),
        frame(before.orient),
    );
    let seen_query = |d: [f64; 3]| {
        let (t, p) = fq.angles(d).unwrap();
        query.intensity_angles(t, p)
    };
    let seen_swapped = |d: [f64; 3]| {
        let (t, p) = fs.angles(d).unwrap();
        f(t, p)
    };
    let seen_unturned = |d: [f64; 3]| {
        let (t, p) = f0.angles(d).unwrap();
        f(t, p)
    };
    let turned_err = world_difference(&seen_query, &seen_swapped);
    let unturned_err = world_difference(&seen_query, &seen_unturned);
    assert!(turned_err < 0.05, "turned: {turned_err}");
    assert!(
        unturned_err > 4.0 * turned_err,
        "{unturned_err} vs {turned_err}"
    );

    // Ctrl+S writes the path relative to the scene under `photometry`, and the scene loads
    // again with the catalogue's file.
    assert!(crate::session::save_scene(&scene, state.saved(), state.lights(), true).unwrap());
    let text = std::fs::read_to_string(&scene).unwrap();
    assert!(
        text.contains("photometry = \"../cat/sample8.ldt\""),
        "{text}"
    );
    assert!(!text.contains("ldt = \"query.exr\""), "{text}");
    let (again, _) = crate::session::load_scene(&scene, Some(32)).unwrap();
    assert_eq!(again.desc.lights[0].source, swap.source);
    let o = again.desc.lights[0].orient;
    assert!(
        (DVec3::from(o) - DVec3::from(after.orient)).length() < 1e-5,
        "{o:?} vs {:?}",
        after.orient
    );
}

#[test]
fn back_restores_the_original_and_the_query_stays_the_original() {
    let dir = tempfile::tempdir().unwrap();
    let (db, copies) = small_catalogue(dir.path());
    let cat = Catalogue::open(&db).unwrap();
    let mut state = ViewState::new(vec![crate::state::tests::light("a", 0)]);
    let original = state.lights()[0].desc.clone();
    let mut panel = CataloguePanel::new("lights.sqlite");
    assert!(panel.back().is_none(), "nothing picked");
    panel.take(Searched {
        generation: 1,
        light: 0,
        outcome: search(&cat, &copies[0]),
        latency: Duration::ZERO,
    });
    // Two picks in a row: the second turns from the original, not from the first pick.
    for k in [1, 0] {
        let swap = panel.plan_pick(k, &state, None).unwrap();
        let rot = panel.suggestions[k].hit.rotation_deg.unwrap_or(0.0);
        let want = turned(original.aim, original.orient, rot);
        assert!((DVec3::from(swap.orient) - DVec3::from(want)).length() < 1e-12);
        // No scene file: the catalogue's absolute path.
        assert_eq!(swap.source.path(), panel.suggestions[k].hit.path);
        apply_swap(&mut state, &swap, 1, 2.0).unwrap();
        panel.picked(k);
        assert_eq!(panel.query_source(&state, 0), Some(&original.source));
    }
    let (i, o) = panel.back().unwrap();
    assert_eq!(i, 0);
    restore(&mut state, i, &o, 0, 900.0).unwrap();
    let l = &state.lights()[0];
    assert_eq!(
        (l.desc.source.clone(), l.layer),
        (original.source.clone(), 0)
    );
    assert!((DVec3::from(l.desc.orient) - DVec3::from(original.orient)).length() < 1e-12);
    assert_eq!(panel.chosen, None);
    assert!(panel.back().is_none());
    // Another light: the list goes, and a result for the old light is dropped.
    panel.select(3);
    assert!(panel.suggestions.is_empty() && panel.pending);
    panel.take(Searched {
        generation: 2,
        light: 0,
        outcome: search(&cat, &copies[0]),
        latency: Duration::ZERO,
    });
    assert!(panel.suggestions.is_empty());
}

#[test]
fn turning_follows_phi_and_paths_are_made_relative_where_they_can() {
    // S = −Y, O = +X: φ = 90° is P = O × S = −Z.
    let o = turned([0.0, -1.0, 0.0], [1.0, 0.0, 0.0], 90.0);
    assert!((DVec3::from(o) - DVec3::NEG_Z).length() < 1e-12, "{o:?}");
    let rel = |b: &str, t: &str| relative_to(Path::new(b), Path::new(t));
    assert_eq!(
        rel("/nowhere/a/b", "/nowhere/a/c/d.ies"),
        Some(PathBuf::from("../c/d.ies"))
    );
    assert_eq!(
        rel("/nowhere/a", "/nowhere/a/x.ldt"),
        Some(PathBuf::from("x.ldt"))
    );
    assert_eq!(
        rel("/nowhere/a", "/elsewhere/x.ldt"),
        None,
        "only the root shared"
    );
}
