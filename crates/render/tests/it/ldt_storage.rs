//! The LDT texture array's storage: monochrome LDTs go into a single-channel array and must
//! render exactly as the RGBA array does; colour LDTs keep their colour, also when one replaces a
//! monochrome LDT in a live scene. The lights' reach skip must not change any pixel either.

use crate::common::*;
use gonio_render::ldt::Ldt;
use gonio_render::*;

const N: u32 = 47;

/// A beam that is zero beyond 50° with structure in φ, as a monochrome LDT.
fn beam(theta: f64, phi: f64) -> f64 {
    if theta > 50f64.to_radians() {
        0.0
    } else {
        theta.cos() * (1.0 + 0.4 * theta.sin() * phi.cos())
    }
}

fn tinted(ldt: &Ldt, rgb: [f32; 3]) -> Ldt {
    let texels = ldt
        .texels()
        .iter()
        .map(|c| [c[0] * rgb[0], c[1] * rgb[1], c[2] * rgb[2]])
        .collect();
    Ldt::new(ldt.size(), texels, ldt.meta.clone()).unwrap()
}

fn test_scene(ldt: Ldt) -> Scene {
    let lights = vec![
        downlight("a", [0.0, 2.0, 0.0], 1500.0),
        downlight("b", [1.2, 2.5, -0.4], 900.0),
    ];
    scene(floor(), vec![ldt], lights, top_camera(3.0, 110.0), N)
}

fn illuminance(r: &Renderer, g: &GpuScene, s: &Scene) -> Vec<[f32; 4]> {
    r.render_image(g, &frame(s, Shading::Physical), &out(N))
        .unwrap()
        .illuminance
        .pixels
}

#[test]
fn a_single_channel_array_renders_exactly_like_rgba() {
    let r = renderer();
    let s = test_scene(bake(64, 1500.0, beam));
    let rgba = r.upload_with(&s, 64, LdtStorage::Rgba).unwrap();
    let b = illuminance(&r, &rgba, &s);
    let max = b.iter().map(|p| p[1]).fold(0.0f32, f32::max);
    assert!(max > 100.0, "the floor is lit: {max}");
    // R16Float filters the same half-float values as RGBA16F: the sums differ at most by
    // rounding. R32Float (what `Auto` picks on lavapipe) keeps the texels unrounded: they differ
    // from half floats by at most 2⁻¹¹ relative, and the half-float attachment can then round
    // the other way, one step of 2⁻¹⁰ relative: at most 1.5·2⁻¹⁰ of the maximum in all.
    for (storage, tolerance) in [
        (LdtStorage::MonoF16, 1e-5),
        (LdtStorage::MonoF32, 1.5e-3),
        (LdtStorage::Auto, 1.5e-3),
    ] {
        let mono = r.upload_with(&s, 64, storage).unwrap();
        let a = illuminance(&r, &mono, &s);
        let lit = a.iter().filter(|p| p[1] > 0.0).count();
        assert!(lit > 100 && lit < a.len(), "a beam, not a flood: {lit}");
        for (p, q) in a.iter().zip(&b) {
            for k in 0..3 {
                assert!(
                    (p[k] - q[k]).abs() <= tolerance * max,
                    "{storage:?} {p:?} vs rgba {q:?}"
                );
            }
            // Monochrome light stays grey.
            assert_eq!(p[0], p[1]);
            assert_eq!(p[1], p[2]);
        }
    }
}

#[test]
fn a_colour_ldt_keeps_its_colour_also_when_it_replaces_a_monochrome_one() {
    let r = renderer();
    let grey = bake(64, 1500.0, beam);
    let rgb = [1.0, 0.5, 0.25];
    let colour = tinted(&grey, rgb);
    let s = test_scene(grey.clone());
    let mut g = r.upload(&s, 64).unwrap();
    let before = illuminance(&r, &g, &s);
    g.set_ldt(&r, 0, &colour).unwrap();
    let after = illuminance(&r, &g, &s);
    let fresh = {
        let s2 = test_scene(colour.clone());
        let g2 = r.upload(&s2, 64).unwrap();
        illuminance(&r, &g2, &s2)
    };
    let mut checked = 0;
    for ((p, q), f) in before.iter().zip(&after).zip(&fresh) {
        if p[1] < 10.0 {
            continue;
        }
        checked += 1;
        for k in 0..3 {
            // Each channel is the grey illuminance times the tint (half-float rounding aside).
            let want = p[k] * rgb[k];
            assert!(
                (q[k] - want).abs() <= 2e-3 * want,
                "{k}: {q:?} vs {p:?}·{rgb:?}"
            );
            assert!(
                (q[k] - f[k]).abs() <= 1e-5 * f[k].max(1.0),
                "{q:?} vs fresh {f:?}"
            );
        }
    }
    assert!(checked > 50, "{checked}");
    // And back to grey: the array returns to one channel and the light to white.
    g.set_ldt(&r, 0, &grey).unwrap();
    let again = illuminance(&r, &g, &s);
    for (p, q) in before.iter().zip(&again) {
        assert!((p[1] - q[1]).abs() <= 1e-5 * p[1].max(1.0));
        assert_eq!(q[0], q[2]);
    }
}

#[test]
fn skipping_lights_beyond_their_reach_changes_nothing() {
    // A light whose LDT is zero beyond 50° is skipped outside that cone; a second LDT that is the
    // same beam plus a tiny positive floor everywhere (so it reaches every direction and is never
    // skipped) must give the same illuminance inside the cone and only the floor outside.
    let r = renderer();
    let floor_cd = 1e-3;
    let narrow = bake(64, 1.0, beam);
    let wide = bake(64, 1.0, |t, p| beam(t, p) + floor_cd);
    let mk = |ldt: Ldt| {
        let mut l = downlight("a", [0.0, 2.0, 0.0], 1000.0);
        l.ldt = Some(0);
        scene(floor(), vec![ldt], vec![l], top_camera(3.0, 130.0), N)
    };
    let (sn, sw) = (mk(narrow), mk(wide));
    let a = illuminance(&r, &r.upload(&sn, 64).unwrap(), &sn);
    let b = illuminance(&r, &r.upload(&sw, 64).unwrap(), &sw);
    let mut outside = 0;
    for (p, q) in a.iter().zip(&b) {
        // 1000 cd · 1e-3 at ≥ 2 m: at most 0.25 lux of floor.
        assert!(q[1] - p[1] >= -1e-3 * q[1].max(1.0), "{p:?} {q:?}");
        assert!(q[1] - p[1] <= 0.25 + 1e-3 * q[1], "{p:?} {q:?}");
        if p[1] == 0.0 && q[1] > 0.0 {
            outside += 1;
        }
    }
    assert!(outside > 100, "pixels beyond the beam's reach: {outside}");
}

#[test]
fn an_ldt_array_over_the_memory_budget_is_refused_before_allocation() {
    // 40 small LDTs, asked for at 4096² each: 40 × 4096² texels × 4–16 bytes is 2.7–10.7 GB,
    // over the 2 GiB budget. Refused with what to change, and nothing allocated (the machine
    // running this test would not have that much to give).
    let ldts = vec![bake(16, 1.0, beam); 40];
    let lights = (0..40)
        .map(|k| {
            let mut l = downlight(&format!("l{k}"), [0.1 * k as f64, 2.0, 0.0], 100.0);
            l.ldt = Some(k);
            l
        })
        .collect();
    let s = scene(floor(), ldts, lights, top_camera(3.0, 110.0), 16);
    let r = renderer();
    let e = r.upload(&s, 4096).err().expect("refused");
    let text = e.to_string();
    assert!(e.is_bad_input(), "{e:?}");
    assert!(
        text.contains("40 LDTs of 4096²") && text.contains("ldt_size") && text.contains("budget"),
        "{text}"
    );
    r.gpu().wait_idle().unwrap();
    // The same lights at a size that fits upload and render.
    let g = r.upload(&s, 64).unwrap();
    r.render_image(&g, &frame(&s, Shading::Physical), &out(16))
        .unwrap();
}
