//! The viewer's model without a window: edits, refusals, solo, layers, the GPU buffer, a loaded
//! scene and back, ids and names.

use glam::DVec3;

use super::*;

pub(crate) fn light(name: &str, layer: usize) -> LightState {
    LightState {
        desc: LightDesc {
            name: name.into(),
            source: LightSource::Ies("downlight.ies".into()),
            position: [0.0, 2.6, 0.0],
            aim: [0.0, -1.0, 0.0],
            orient: [1.0, 0.0, 0.0],
            intensity: 1.0,
            candela: None,
            lumens: None,
            cct_k: Some(3000.0),
            enabled: true,
            shadows: true,
            size: Default::default(),
            location: None,
            member: None,
            group: None,
        },
        layer,
        ldt_candela: 900.0,
        opening: gonio_render::Opening::Point,
        id: 0,
    }
}

fn state() -> ViewState {
    ViewState::new(vec![light("a", 0), light("b", 0), light("c", 0)])
}

#[test]
fn edits_change_the_light_and_mark_the_buffer_dirty() {
    let mut s = state();
    assert!(s.take_dirty().lights, "a new state must be uploaded once");
    assert!(!s.take_dirty().lights);
    s.apply(Edit::Light(1, LightEdit::Intensity(0.25))).unwrap();
    assert_eq!(s.lights()[1].desc.intensity, 0.25);
    assert!(s.take_dirty().lights);
    assert!(s.is_modified());
    // The same value again changes nothing.
    s.apply(Edit::Light(1, LightEdit::Intensity(0.25))).unwrap();
    assert!(!s.take_dirty().lights);
    s.mark_saved();
    assert!(!s.is_modified());
}

#[test]
fn invalid_edits_are_refused_and_change_nothing() {
    let mut s = state();
    s.take_dirty();
    let before = s.clone();
    for e in [
        LightEdit::Intensity(-1.0),
        LightEdit::Intensity(f64::NAN),
        LightEdit::Cct(Some(900.0)),
        LightEdit::Cct(Some(30000.0)),
        LightEdit::Aim([0.0, 0.0, 0.0]),
        LightEdit::Position([0.0, f64::INFINITY, 0.0]),
        LightEdit::Orient([0.0, 5.0, 0.0]),
        LightEdit::Candela(Some(0.0)),
    ] {
        assert!(
            s.apply(Edit::Light(0, e.clone())).is_err(),
            "{e:?} must be refused"
        );
    }
    assert!(s.apply(Edit::Light(7, LightEdit::Enabled(false))).is_err());
    assert!(s.apply(Edit::Solo(Some(3))).is_err());
    assert_eq!(s, before);
}

#[test]
fn aiming_keeps_the_frame_orthonormal() {
    let mut s = state();
    // Tilt 45° towards +X: O = +X loses its part along S.
    s.apply(Edit::Light(0, LightEdit::Aim([1.0, -1.0, 0.0])))
        .unwrap();
    let l = &s.lights()[0].desc;
    let h = std::f64::consts::FRAC_1_SQRT_2;
    assert!((DVec3::from(l.aim) - DVec3::new(h, -h, 0.0)).length() < 1e-12);
    assert!((DVec3::from(l.orient) - DVec3::new(h, h, 0.0)).length() < 1e-12);
    // Aim along +X, parallel to nothing left of O: it falls back to the default (+Z).
    s.apply(Edit::Light(1, LightEdit::Aim([2.0, 0.0, 0.0])))
        .unwrap();
    let l = &s.lights()[1].desc;
    assert_eq!(l.aim, [1.0, 0.0, 0.0]);
    assert!(DVec3::from(l.orient).dot(DVec3::X).abs() < 1e-12);
    assert!((DVec3::from(l.orient).length() - 1.0).abs() < 1e-12);
}

#[test]
fn solo_and_master_switch_decide_which_lights_are_lit() {
    let mut s = state();
    s.apply(Edit::Light(2, LightEdit::Enabled(false))).unwrap();
    assert_eq!(
        (0..3).map(|i| s.is_lit(i)).collect::<Vec<_>>(),
        [true, true, false]
    );
    s.apply(Edit::Solo(Some(1))).unwrap();
    assert_eq!(
        (0..3).map(|i| s.is_lit(i)).collect::<Vec<_>>(),
        [false, true, false]
    );
    // Soloing a light that is off shows nothing.
    s.apply(Edit::Solo(Some(2))).unwrap();
    assert_eq!(
        (0..3).map(|i| s.is_lit(i)).collect::<Vec<_>>(),
        [false, false, false]
    );
    s.apply(Edit::AllEnabled(true)).unwrap();
    assert_eq!(s.solo(), None);
    assert_eq!(
        (0..3).map(|i| s.is_lit(i)).collect::<Vec<_>>(),
        [true, true, true]
    );
    s.apply(Edit::AllEnabled(false)).unwrap();
    assert!((0..3).all(|i| !s.is_lit(i)));
}

#[test]
fn layers_are_shared_replaced_or_appended() {
    let mut s = state();
    let other = LightSource::Ldt("painted.exr".into());
    // Three lights share layer 0: a new file for one of them needs a new layer.
    assert_eq!(s.plan_layer(0, &other, 1), LayerPlan::Append(1));
    s.set_source(0, other.clone(), 1, 1.0).unwrap();
    // Now light 1 asks for the same file: reuse.
    assert_eq!(s.plan_layer(1, &other, 2), LayerPlan::Reuse(1));
    // Light 0 alone uses layer 1: another file for it overwrites that layer.
    assert_eq!(
        s.plan_layer(0, &LightSource::Ldt("x.hdr".into()), 2),
        LayerPlan::Replace(1)
    );
    assert_eq!(s.users_of_layer(0), [1, 2]);
    assert_eq!(s.lights()[0].candela_scale(), 1.0);
}

fn rec709_y(c: [f32; 3]) -> f64 {
    0.2126 * c[0] as f64 + 0.7152 * c[1] as f64 + 0.0722 * c[2] as f64
}

#[test]
fn a_light_can_stop_casting_shadows_and_the_renderer_sees_it() {
    let mut s = state();
    assert!(s.render_lights().iter().all(|l| l.shadows));
    s.apply(Edit::Light(1, LightEdit::Shadows(false))).unwrap();
    let shadows: Vec<bool> = s.render_lights().iter().map(|l| l.shadows).collect();
    assert_eq!(shadows, [true, false, true]);
}

#[test]
fn edits_reach_the_gpu_light_buffer() {
    let mut s = state();
    let g = s.gpu_lights();
    assert_eq!(g.len(), 3);
    // 900 cd LDT scale at full intensity; white(cct) keeps Y = 1, so the buffer's colour has
    // luminance 900 cd whatever the colour temperature.
    assert!(
        (rec709_y(g[0].colour) - 900.0).abs() < 0.5,
        "{:?}",
        g[0].colour
    );
    assert!(g[0].colour[0] > g[0].colour[2], "3000 K is warm");
    assert_eq!(g.iter().map(|l| l.enabled).collect::<Vec<_>>(), [1, 1, 1]);

    s.apply(Edit::Light(0, LightEdit::Intensity(0.5))).unwrap();
    s.apply(Edit::Light(0, LightEdit::Cct(None))).unwrap();
    s.apply(Edit::Light(1, LightEdit::Position([1.0, 2.0, 3.0])))
        .unwrap();
    s.apply(Edit::Light(1, LightEdit::Candela(Some(2000.0))))
        .unwrap();
    s.apply(Edit::Light(2, LightEdit::Aim([0.0, 0.0, -1.0])))
        .unwrap();
    let g = s.gpu_lights();
    // No CCT: the LDT's own (white) colour, 900 · 0.5 in every channel.
    assert_eq!(g[0].colour, [450.0; 3]);
    assert_eq!(g[1].position, [1.0, 2.0, 3.0]);
    assert!((rec709_y(g[1].colour) - 2000.0).abs() < 1.0);
    // Aimed at −Z with O = +X kept: the side vector O × S = X × (−Z) = +Y.
    assert_eq!(g[2].aim, [0.0, 0.0, -1.0]);
    assert_eq!(g[2].orient, [1.0, 0.0, 0.0]);
    assert_eq!(g[2].side, [0.0, 1.0, 0.0]);

    s.apply(Edit::Solo(Some(1))).unwrap();
    assert_eq!(
        s.gpu_lights().iter().map(|l| l.enabled).collect::<Vec<_>>(),
        [0, 1, 0]
    );
    s.apply(Edit::Solo(None)).unwrap();
    s.apply(Edit::Light(2, LightEdit::Enabled(false))).unwrap();
    assert_eq!(
        s.gpu_lights().iter().map(|l| l.enabled).collect::<Vec<_>>(),
        [1, 1, 0]
    );
    // A dimmed-to-zero light is off on the GPU too.
    s.apply(Edit::Light(0, LightEdit::Intensity(0.0))).unwrap();
    assert_eq!(s.gpu_lights()[0].enabled, 0);
    // The layer follows a source swap.
    s.set_source(1, LightSource::Ldt("x.exr".into()), 1, 50.0)
        .unwrap();
    assert_eq!(s.gpu_lights()[1].layer, 1);
}

#[test]
fn a_loaded_scene_becomes_the_state_and_back_into_the_same_lights() {
    let text = "[camera]\nposition = [0, 1, 4]\nlook_at = [0, 1, 0]\n\
                [[light]]\nname = \"a\"\nldt = \"a.hdr\"\nposition = [0, 2, 0]\naim = [0, -2, 0]\ncct_k = 2700\n\
                [[light]]\nldt = \"a.hdr\"\nposition = [1, 2, 0]\naim = [1, 0, 0]\ncandela = 50\nenabled = false\n";
    let ldt = gonio_ldt::Ldt::new(
        16,
        vec![[1.0; 3]; 256],
        gonio_ldt::Metadata {
            candela_scale: 700.0,
            ..Default::default()
        },
    )
    .unwrap();
    let mut assets = gonio_render::MemoryAssets::new();
    assets.insert("a.hdr", ldt.encode(gonio_ldt::Format::Hdr).unwrap());
    let scene = gonio_render::Scene::load(text, "s.toml", &assets).unwrap();
    let s = ViewState::from_scene(&scene);
    assert_eq!(s.lights()[1].desc.name, "light-2");
    assert_eq!(s.lights()[0].desc.aim, [0.0, -1.0, 0.0]);
    assert_eq!(s.lights()[0].desc.source, LightSource::Ldt("a.hdr".into()));
    assert_eq!(
        (s.lights()[0].candela_scale(), s.lights()[1].candela_scale()),
        (700.0, 50.0)
    );
    assert_eq!(s.render_lights(), scene.lights);
}

#[test]
fn added_and_copied_lights_get_new_ids_and_free_names_and_renames_are_checked() {
    let mut s = state();
    assert_eq!(
        s.lights().iter().map(|l| l.id).collect::<Vec<_>>(),
        [0, 1, 2]
    );
    let k = s.add(light("a", 0)).unwrap();
    assert_eq!(
        (k, s.lights()[k].id, s.lights()[k].desc.name.as_str()),
        (3, 3, "a-2")
    );
    let ids = s.copy(&[0, 3]).unwrap();
    assert_eq!(ids, [4, 5]);
    let names: Vec<&str> = s.lights().iter().map(|l| l.desc.name.as_str()).collect();
    assert_eq!(names, ["a", "b", "c", "a-2", "a-3", "a-2-2"]);
    assert!(s.take_dirty().list);
    // Renames: to a free name, not to another light's, not to nothing.
    s.apply(Edit::Light(1, LightEdit::Name(" sofa ".into())))
        .unwrap();
    assert_eq!(s.lights()[1].desc.name, "sofa");
    assert!(
        s.apply(Edit::Light(1, LightEdit::Name("c".into())))
            .is_err()
    );
    assert!(
        s.apply(Edit::Light(1, LightEdit::Name("  ".into())))
            .is_err()
    );
    // Deleting keeps solo on its light, or ends it with it.
    s.apply(Edit::Solo(Some(2))).unwrap();
    s.remove(&[0]).unwrap();
    assert_eq!(s.solo(), Some(1), "c moved up");
    s.remove(&[1]).unwrap();
    assert_eq!(s.solo(), None);
    assert!(s.remove(&[9]).is_err());
}

#[test]
fn lights_take_their_files_opening_for_the_grids_and_size_point_keeps_a_point() {
    // A 1.2 m × 0.1 m strip (LM-63 metres: width 0.1, length 1.2): the grids the viewer
    // computes spread it over the strip, as gonio calc does.
    let ies =
        "IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 3 1 1 2 0.1 1.2 0\n1 1 0\n0 45 90\n0\n100 70 0\n";
    let text = "[camera]\nposition = [0, 1, 4]\nlook_at = [0, 1, 0]\n[render]\nldt_size = 16\n\
                [[light]]\nphotometry = \"lin.ies\"\nposition = [0, 2, 0]\naim = [0, -1, 0]\n\
                [[light]]\nphotometry = \"lin.ies\"\nposition = [1, 2, 0]\naim = [0, -1, 0]\n\
                size = \"point\"\n";
    let mut assets = gonio_render::MemoryAssets::new();
    assets.insert("lin.ies", ies.as_bytes().to_vec());
    let scene = gonio_render::Scene::load(text, "s.toml", &assets).unwrap();
    let strip = gonio_render::Opening::Rectangle {
        width: 0.1,
        length: 1.2,
    };
    let mut s = ViewState::from_scene(&scene);
    let openings =
        |s: &ViewState| -> Vec<_> { s.render_lights().iter().map(|l| l.opening).collect() };
    assert_eq!(openings(&s), [strip, gonio_render::Opening::Point]);
    assert_eq!(s.render_lights(), scene.lights);
    // An LDT image in a new layer states no opening: a point.
    s.set_source(0, LightSource::Ldt("a.hdr".into()), 1, 700.0)
        .unwrap();
    assert_eq!(openings(&s), [gonio_render::Opening::Point; 2]);
    // A file read into layer 2 that states a 0.3 m disc: the light given it spreads its light
    // over the disc; the one that says `size = "point"` stays a point.
    let disc = gonio_render::Opening::Disc { diameter: 0.3 };
    s.set_layer_opening(2, disc);
    s.set_source(0, LightSource::Photometry("disc.ies".into()), 2, 500.0)
        .unwrap();
    s.set_source(1, LightSource::Photometry("disc.ies".into()), 2, 500.0)
        .unwrap();
    assert_eq!(openings(&s), [disc, gonio_render::Opening::Point]);
    // Back to the scene's file: its strip again, known from the load.
    s.set_source(0, LightSource::Photometry("lin.ies".into()), 0, 700.0)
        .unwrap();
    assert_eq!(openings(&s)[0], strip);
}
