//! Tests of the scene-file parser.

use super::*;

#[test]
fn size_overrides_keep_the_aspect_ratio_and_stay_in_range() {
    let r = RenderSettings {
        width: 1280,
        height: 720,
        ..Default::default()
    };
    assert_eq!(r.size_for(None, None).unwrap(), (1280, 720));
    assert_eq!(r.size_for(Some(320), None).unwrap(), (320, 180));
    // 100 · 16/9 = 177.8 → 178.
    assert_eq!(r.size_for(None, Some(100)).unwrap(), (178, 100));
    assert_eq!(r.size_for(Some(3), Some(5)).unwrap(), (3, 5));
    assert_eq!(r.size_for(Some(1), None).unwrap(), (1, 1));
    let e = r.size_for(Some(0), Some(3)).unwrap_err();
    assert!(e.is_bad_input() && e.to_string().contains("0×3"), "{e}");
    assert!(r.size_for(Some(8193), None).is_err());
}

const GOOD: &str = r#"
[camera]
position = [0.0, 1.6, 4.0]
look_at  = [0.0, 1.0, 0.0]
fov_y_deg = 50

[render]
width = 320
height = 200
exposure_ev = 3
ambient_cd_m2 = 0.5
shading = "point"
tone_curve = "agx"

[[model]]
path = "room.obj"
transform = { translate = [1, 0, 0], rotate_y_deg = 90, scale = 2 }

[[light]]
name = "a"
ldt = "down.hdr"
position = [0.5, 2.6, 0.0]
aim = [0.0, -2.0, 0.0]
orient = [1.0, 1.0, 0.0]
cct_k = 3000

[[light]]
ies = "x.ies"
position = [0, 2, 0]
aim = [0, -1, 0]
enabled = false
"#;

#[test]
fn a_full_scene_parses_with_normalised_frames() {
    let s = parse_scene(GOOD, "good.toml").unwrap();
    assert_eq!(s.render.width, 320);
    assert_eq!(s.render.exposure, Exposure::Ev100(3.0));
    assert_eq!(s.render.cull_lux, 0.1, "the README's threshold");
    let cam = "[camera]\nposition = [0, 1, 2]\nlook_at = [0, 0, 0]\n";
    let set = parse_scene(&format!("{cam}[render]\ncull_lux = 0\n"), "c.toml").unwrap();
    assert_eq!(set.render.cull_lux, 0.0, "0 turns clustering off");
    assert_eq!(s.render.tolerance, 0.02, "the issue's 2 % unless asked");
    let exact = parse_scene(&format!("{cam}[render]\ntolerance = 0\n"), "t.toml").unwrap();
    assert_eq!(exact.render.tolerance, 0.0);
    let bad = parse_scene(&format!("{cam}[render]\ntolerance = 0.5\n"), "b.toml");
    let msg = bad.unwrap_err().to_string();
    assert!(
        msg.contains("render.tolerance") && msg.contains("b.toml:5"),
        "{msg}"
    );
    // The old key is refused, naming the new one.
    let old = parse_scene(&format!("{cam}[render]\ncull_relative = 0.05\n"), "o.toml");
    let msg = old.unwrap_err().to_string();
    assert!(
        msg.contains("render.cull_relative")
            && msg.contains("`tolerance`")
            && msg.contains("o.toml:5"),
        "{msg}"
    );
    assert_eq!(s.render.shading, Shading::Point);
    assert_eq!(s.render.tone_curve, ToneCurve::Agx);
    assert!((s.camera.fov_y - 50f64.to_radians()).abs() < 1e-12);
    assert_eq!(s.models[0].transform.scale, 2.0);
    let a = &s.lights[0];
    assert_eq!(a.aim, [0.0, -1.0, 0.0]);
    // orient (1, 1, 0) loses its component along the aim: +X.
    assert!((a.orient[0] - 1.0).abs() < 1e-12 && a.orient[1].abs() < 1e-12);
    assert_eq!(a.cct_k, Some(3000.0));
    assert_eq!(
        a.location,
        Some(Location {
            line: 21,
            column: 7
        })
    );
    let b = &s.lights[1];
    assert_eq!(b.name, "light-2");
    assert_eq!(b.source, LightSource::Ies("x.ies".into()));
    assert!(!b.enabled);
    assert_eq!(b.orient, [1.0, 0.0, 0.0]);
}

#[test]
fn transform_is_scale_then_rotate_then_translate() {
    let t = Transform {
        translate: [1.0, 0.0, 0.0],
        rotate_y: 90f64.to_radians(),
        scale: 2.0,
    };
    // +X rotated 90° counter-clockwise seen from above (+Y) goes to −Z.
    let p = t.point([1.0, 1.0, 0.0]);
    assert!(
        (p[0] - 1.0).abs() < 1e-12 && (p[1] - 2.0).abs() < 1e-12 && (p[2] + 2.0).abs() < 1e-12,
        "{p:?}"
    );
}

fn scene_error(text: &str) -> (usize, String, String) {
    match parse_scene(text, "bad.toml") {
        Err(Error::Scene {
            file,
            location,
            key,
            message,
        }) => {
            assert_eq!(file, "bad.toml");
            (location.line, key, message)
        }
        other => panic!("expected a scene error, got {other:?}"),
    }
}

const CAM: &str = "[camera]\nposition = [0, 1, 4]\nlook_at = [0, 1, 0]\n";

#[test]
fn unknown_keys_are_named_with_their_line() {
    let (line, key, msg) = scene_error(&format!(
        "{CAM}[[light]]\nldt = \"a.hdr\"\nposition = [0,2,0]\naim = [0,-1,0]\ncolour = 3\n"
    ));
    assert_eq!((line, key.as_str()), (8, "light[0].colour"));
    assert!(msg.contains("unknown field"), "{msg}");
    let (line, key, _) = scene_error(&format!("{CAM}fov = 3\n"));
    assert_eq!((line, key.as_str()), (4, "camera.fov"));
}

#[test]
fn bad_vectors_are_rejected() {
    let light = |aim: &str, orient: &str| {
        format!(
            "{CAM}[[light]]\nldt = \"a.hdr\"\nposition = [0,2,0]\naim = {aim}\norient = {orient}\n"
        )
    };
    let (line, key, msg) = scene_error(&light("[0, 0, 0]", "[1, 0, 0]"));
    assert_eq!((line, key.as_str()), (7, "light[0].aim"));
    assert!(msg.contains("zero-length"));
    let (line, key, msg) = scene_error(&light("[0, -1, 0]", "[0, 3, 0]"));
    assert_eq!((line, key.as_str()), (8, "light[0].orient"));
    assert!(msg.contains("parallel"));
    let (line, key, msg) = scene_error(&light("[0, nan, 0]", "[1, 0, 0]"));
    assert_eq!((line, key.as_str()), (7, "light[0].aim"));
    assert!(msg.contains("finite"));
}

#[test]
fn out_of_range_values_are_rejected() {
    let base = format!("{CAM}[[light]]\nldt = \"a.hdr\"\nposition = [0,2,0]\naim = [0,-1,0]\n");
    let (line, key, msg) = scene_error(&format!("{base}cct_k = 800\n"));
    assert_eq!((line, key.as_str()), (8, "light[0].cct_k"));
    assert!(msg.contains("1000 to 25000"));
    let (_, key, _) = scene_error(&format!("{base}cct_k = 30000\n"));
    assert_eq!(key, "light[0].cct_k");
    let (_, key, _) = scene_error(&format!("{CAM}[render]\nshading = \"glossy\"\n"));
    assert_eq!(key, "render.shading");
    let (_, key, _) = scene_error(&format!("{CAM}[render]\nwidth = 0\n"));
    assert_eq!(key, "render.width");
    let (_, key, _) = scene_error(&format!("{CAM}[render]\nexposure_ev = \"bright\"\n"));
    assert_eq!(key, "render.exposure_ev");
    let (_, key, _) = scene_error("[camera]\nposition = [0, 1, 4]\nlook_at = [0, 1, 4]\n");
    assert_eq!(key, "camera.look_at");
    let (_, key, _) = scene_error("[camera]\nposition = [0, 1, 4]\nlook_at = [0, 0, 4]\n");
    assert_eq!(key, "camera.up");
}

#[test]
fn missing_keys_and_type_errors_name_the_table() {
    let (line, key, msg) = scene_error(&format!(
        "{CAM}[[light]]\nldt = \"a.hdr\"\naim = [0,-1,0]\n"
    ));
    assert_eq!(key, "light[0]");
    assert!(msg.contains("position"), "{msg}");
    assert!(line >= 4);
    let (line, key, _) = scene_error(&format!(
        "{CAM}[[light]]\nldt = 3\nposition = [0,2,0]\naim = [0,-1,0]\n"
    ));
    assert_eq!((line, key.as_str()), (5, "light[0]"));
    let (_, key, msg) = scene_error("[render]\nwidth = 3\n");
    assert!(msg.contains("camera"), "{key}: {msg}");
    let (line, _, _) = scene_error(&format!("{CAM}[[light]\n"));
    assert_eq!(line, 4);
}

#[test]
fn duplicate_names_and_double_sources_are_rejected() {
    let l = "[[light]]\nname = \"x\"\nldt = \"a.hdr\"\nposition = [0,2,0]\naim = [0,-1,0]\n";
    let (line, key, _) = scene_error(&format!("{CAM}{l}{l}"));
    assert_eq!((line, key.as_str()), (10, "light[1].name"));
    let (_, key, _) = scene_error(&format!(
        "{CAM}[[light]]\nldt = \"a.hdr\"\nies = \"a.ies\"\nposition = [0,2,0]\naim = [0,-1,0]\n"
    ));
    assert_eq!(key, "light[0].ies");
    let (line, key, msg) = scene_error(&format!(
        "{CAM}[[light]]\nies = \"a.ies\"\nphotometry = \"a.ldt\"\nposition = [0,2,0]\naim = [0,-1,0]\n"
    ));
    assert_eq!((line, key.as_str()), (6, "light[0].photometry"), "{msg}");
}

#[test]
fn photometry_takes_either_format_beside_ies() {
    let s = parse_scene(
        &format!("{CAM}[[light]]\nphotometry = \"lum.ldt\"\nposition = [0,2,0]\naim = [0,-1,0]\n"),
        "s.toml",
    )
    .unwrap();
    assert_eq!(
        s.lights[0].source,
        LightSource::Photometry("lum.ldt".into())
    );
    assert_eq!(s.lights[0].source.path(), "lum.ldt");
}

#[test]
fn default_orient_is_orthogonal_to_any_aim() {
    for aim in [
        [0.0, -1.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 0.0, -1.0],
        [0.577, 0.577, 0.577],
    ] {
        let n = glam::DVec3::from(aim).normalize();
        let o = glam::DVec3::from(default_orient(n.into()));
        assert!(
            o.dot(n).abs() < 1e-9 && (o.length() - 1.0).abs() < 1e-9,
            "{aim:?}"
        );
    }
}

#[test]
fn a_chosen_file_is_written_under_a_key_that_reads_back_as_the_same_source() {
    for (path, key) in [
        ("a/B.IES", "ies"),
        ("c.LDT", "photometry"),
        ("painted.exr", "ldt"),
        ("no-extension", "ldt"),
    ] {
        let source = LightSource::from_path(path);
        assert_eq!(source.key(), key, "{path}");
        let text = format!(
            "[camera]\nposition = [0, 1, 4]\nlook_at = [0, 1, 0]\n[[light]]\n{} = \"{}\"\n\
             position = [0, 2, 0]\naim = [0, -1, 0]\n",
            source.key(),
            source.path()
        );
        let desc = parse_scene(&text, "s.toml").unwrap();
        assert_eq!(desc.lights[0].source, source, "{path}");
    }
}
