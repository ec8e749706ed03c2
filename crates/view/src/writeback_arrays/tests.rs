//! Ctrl+S with arrays: the changed keys rewritten in the `[[array]]` table (comments, order and
//! number spelling of the rest kept), a detached member as a new `[[light]]`, the next load
//! giving the same lights, and undo back to the start giving the file byte for byte.

use super::*;
use crate::state::array_tests::{SCENE, assert_at, resized, state_of};
use crate::state::{ArrayEdit, Edit, LightEdit};

/// The lights the file `text` loads as: name and position.
fn reloaded(text: &str) -> Vec<(String, [f64; 3])> {
    let desc = gonio_render::parse_scene(text, "s.toml").unwrap();
    desc.lights
        .into_iter()
        .map(|l| (l.name, l.position))
        .collect()
}

#[track_caller]
fn assert_same_lights(text: &str, s: &ViewState) {
    let back = reloaded(text);
    assert_eq!(back.len(), s.lights().len(), "{text}");
    for ((name, at), l) in back.iter().zip(s.lights()) {
        assert_eq!(*name, l.desc.name, "{text}");
        assert_at(*at, l.desc.position, name);
    }
}

#[test]
fn rows_and_columns_are_rewritten_in_place_and_reload_as_the_viewer_had_them() {
    let mut s = state_of(SCENE);
    let mut w = SceneWriter::new(SCENE);
    assert_eq!(
        w.write(SCENE, "s.toml", &s).unwrap(),
        SCENE,
        "nothing changed"
    );
    s.apply(resized(&s, 3, 4)).unwrap();
    s.apply(Edit::Array(0, ArrayEdit::Light(LightEdit::Intensity(0.5))))
        .unwrap();
    let out = w.write(SCENE, "s.toml", &s).unwrap();
    let want = SCENE
        .replace(
            "rows = 2             # along z",
            "rows = 3             # along z",
        )
        .replace("columns = 3\n", "columns = 4\n")
        .replace("cct_k = 3000\n", "cct_k = 3000\nintensity = 0.5\n");
    assert_eq!(out, want);
    assert_same_lights(&out, &s);
    // Saved: the next change is written from there; undoing both gives the file back.
    s.mark_saved();
    let saved = s.snapshot();
    s.apply(resized(&s, 1, 1)).unwrap();
    let out2 = w.write(&out, "s.toml", &s).unwrap();
    assert!(
        out2.contains("rows = 1 ") && out2.contains("columns = 1\n"),
        "{out2}"
    );
    assert_same_lights(&out2, &s);
    s.mark_saved();
    s.restore(saved);
    s.restore(state_of(SCENE).snapshot());
    assert_eq!(
        w.write(&out2, "s.toml", &s).unwrap(),
        SCENE,
        "byte for byte"
    );
}

#[test]
fn a_detached_member_is_saved_as_a_light_and_undo_gives_the_file_back_byte_for_byte() {
    let mut s = state_of(SCENE);
    let loaded = s.snapshot();
    let mut w = SceneWriter::new(SCENE);
    s.apply(Edit::Array(0, ArrayEdit::Detach(4))).unwrap();
    s.apply(Edit::Light(1, LightEdit::Position([0.25, 2.7, 1.0])))
        .unwrap();
    let out = w.write(SCENE, "s.toml", &s).unwrap();
    // The array keeps its table with a hole, the member has a [[light]] of its own.
    let doc: DocumentMut = out.parse().unwrap();
    assert_eq!(doc["array"][0]["exclude"].to_string().trim(), "[5]");
    assert_eq!(doc["light"][1]["name"].as_str(), Some("down-5"));
    assert_eq!(doc["light"][1]["photometry"].as_str(), Some("x.ies"));
    assert!(out.contains("min = [-3, -2]       # x, z"), "{out}");
    // The next load gives the same lights, in the same order, to 1 µm.
    assert_same_lights(&out, &s);
    let desc = gonio_render::parse_scene(&out, "s.toml").unwrap();
    assert_eq!(
        desc.lights[1].cct_k,
        Some(3000.0),
        "the array's colour kept"
    );
    assert_eq!(desc.lights[1].member, None);
    // Saved, then undone back to the scene as loaded, and saved: the original file.
    s.mark_saved();
    s.restore(loaded);
    let back = w.write(&out, "s.toml", &s).unwrap();
    assert_eq!(back, SCENE, "byte for byte");
}

#[test]
fn a_file_whose_arrays_changed_meanwhile_is_not_overwritten() {
    let mut s = state_of(SCENE);
    s.apply(resized(&s, 3, 3)).unwrap();
    let renamed = SCENE.replace("name = \"down\"", "name = \"up\"");
    let e = SceneWriter::default()
        .write(&renamed, "s.toml", &s)
        .unwrap_err()
        .to_string();
    assert!(e.contains("s.toml") && e.contains("\"down\""), "{e}");
    let gone = SCENE.replace("[[array]]", "[[arra]]");
    assert!(SceneWriter::default().write(&gone, "s.toml", &s).is_err());
}

#[test]
fn an_arrays_distribution_swapped_goes_to_every_member_and_into_its_table() {
    let mut s = state_of(SCENE);
    // Through a member, as the panel's file row and a catalogue pick do it.
    let member = s.members_of(0)[2];
    s.set_source(
        member,
        gonio_render::LightSource::from_path("y.ies"),
        3,
        500.0,
    )
    .unwrap();
    for &i in &s.members_of(0) {
        let l = &s.lights()[i];
        assert_eq!(
            (l.desc.source.path(), l.layer, l.ldt_candela),
            ("y.ies", 3, 500.0)
        );
    }
    assert_eq!(
        s.lights()[0].desc.source.path(),
        "x.ies",
        "the lamp is no member"
    );
    let out = SceneWriter::new(SCENE).write(SCENE, "s.toml", &s).unwrap();
    let desc = gonio_render::parse_scene(&out, "s.toml").unwrap();
    let sources: Vec<&str> = desc.lights.iter().map(|l| l.source.path()).collect();
    assert_eq!(
        sources,
        [
            "x.ies", "y.ies", "y.ies", "y.ies", "y.ies", "y.ies", "y.ies"
        ]
    );
    assert!(
        out.contains("name = \"down\"        # the downlights"),
        "{out}"
    );
}
