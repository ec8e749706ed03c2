//! Luminaires with size in the picture: the rendered floor's lux under a linear luminaire near
//! it against `gonio calc`'s area source (and the point source it would be otherwise), and the
//! penumbra the strip throws over a straight edge against similar triangles.

use glam::DVec3;
use gonio_calc::{Occluder, point_illuminance};
use gonio_render::{MemoryAssets, Opening, Scene};
use gonio_testkit::{lambertian_ies, quad_obj, rel, renderer};

use crate::harness::{LightToml, TopDown, floor_obj, pixel_ray, render};

/// A strip over the origin at `height`, its length along x.
fn strip(height: f64) -> LightToml<'static> {
    LightToml {
        name: "strip",
        source: ("ies", "strip.ies"),
        position: [0.0, height, 0.0],
        aim: [0.0, -1.0, 0.0],
        orient: [1.0, 0.0, 0.0],
    }
}

/// One pixel of the floor: where it is, the picture's lux, calc's with the opening and calc's
/// as a point.
type FloorRow = (DVec3, f64, f64, f64);

/// The floor seen from 3 m up under the luminaire of `ies` at `height` (the strip's frame),
/// `n` × `n` pixels, each against `gonio calc`; and the light's opening.
fn floor_against_calc(ies: String, height: f64, n: u32) -> (Vec<FloorRow>, Opening) {
    let mut assets = MemoryAssets::new();
    assets
        .insert("floor.obj", floor_obj(20.0))
        .insert("strip.ies", ies);
    let toml = TopDown {
        height: 3.0,
        fov_deg: 90.0,
        n,
        render: "",
        models: &["floor.obj"],
        lights: &[strip(height)],
    }
    .toml();
    let scene = Scene::load(&toml, "floor.toml", &assets).unwrap();
    let img = render(&renderer(), &scene);
    let occluder = Occluder::new(&scene.mesh);
    let mut point = scene.lights[0].clone();
    point.opening = Opening::Point;
    let mut rows = Vec::new();
    for j in 0..n {
        for i in 0..n {
            let (c, d) = pixel_ray(&scene.desc.camera, i, j, n);
            let p = c + (-c.y / d.y) * d;
            let area = point_illuminance(&scene, &occluder, &scene.lights[0], p, DVec3::Y);
            let pt = point_illuminance(&scene, &occluder, &point, p, DVec3::Y);
            rows.push((p, f64::from(img.illuminance.get(i, j)[1]), area, pt));
        }
    }
    (rows, scene.lights[0].opening)
}

/// Over the pixels lit to a tenth of calc's peak and more: the largest difference of the
/// picture (`k` = 1) or of the point source (`k` = 3) from calc's area source, and where.
fn worst_of(lit: &[&FloorRow], k: fn(&FloorRow) -> f64) -> (f64, DVec3) {
    lit.iter()
        .map(|r| (rel(k(r), r.2), r.0))
        .fold((0.0, DVec3::ZERO), |a, b| if b.0 > a.0 { b } else { a })
}

/// Over the pixels of `rows` lit to a tenth of calc's peak and more (more than `min_lit` of
/// them): the picture within 2 % of calc's area source everywhere, and the point source off
/// by more than `point_off` somewhere (so the agreement is the area source's). `what` names
/// the luminaire in the messages; both figures go to the log when it passes too.
#[track_caller]
fn assert_floor_matches_calc(rows: &[FloorRow], what: &str, min_lit: usize, point_off: f64) {
    let max = rows.iter().map(|r| r.2).fold(0.0, f64::max);
    let lit: Vec<_> = rows.iter().filter(|r| r.2 >= 0.1 * max).collect();
    assert!(lit.len() > min_lit, "{what}: {} lit pixels", lit.len());
    let (gpu, at) = worst_of(&lit, |r| r.1);
    let (pt, pt_at) = worst_of(&lit, |r| r.3);
    let message = format!(
        "{what}: largest difference from calc's area source: the picture {:.2} % (at \
         {at:.2}), the point source {:.1} % (at {pt_at:.2})",
        100.0 * gpu,
        100.0 * pt
    );
    assert!(gpu <= 0.02, "{message}");
    assert!(pt > point_off, "{message}");
    #[allow(clippy::print_stderr)]
    {
        eprintln!("{message}");
    }
}

#[test]
fn the_floor_under_a_near_linear_luminaire_matches_calcs_area_source_not_the_point() {
    // A 1.5 m × 0.05 m Lambertian strip 0.8 m over the floor: well inside five sizes.
    let (rows, opening) = floor_against_calc(lambertian_ies(0.05, 1.5, 0.0), 0.8, 96);
    assert!(matches!(opening, Opening::Rectangle { .. }), "{opening:?}");
    let max = rows.iter().map(|r| r.2).fold(0.0, f64::max);
    // Under the strip's centre, by hand: a Lambertian strip of length L and luminous
    // intensity I0 (per the whole) at height H gives E = (I0 / L) · ∫ H² / (H² + x²)² dx
    // = (I0 / L) · H² · [x / (2H²(H² + x²)) + atan(x / H) / (2H³)] from −L/2 to L/2
    // = (I0 / L) · [X / (H² + X²) + atan(X / H) / H] with X = L/2 (the peak's pixel lies a
    // little off the centre: within 1 %).
    let (l, h) = (1.5f64, 0.8f64);
    let x = l / 2.0;
    let by_hand = 1000.0 / l * (x / (h * h + x * x) + (x / h).atan() / h);
    assert!(rel(max, by_hand) < 0.01, "calc's peak {max} vs {by_hand}");
    // Where the floor is lit (a tenth of the peak and more), every pixel within 2 % of calc;
    // the point source is far off here: the picture's agreement is the area source's.
    assert_floor_matches_calc(&rows, "the strip", 1000, 0.1);
}

/// The plate's height, metres.
const EDGE_H: f64 = 0.75;

#[test]
fn a_strip_over_an_edge_throws_the_penumbra_similar_triangles_give_within_a_texel() {
    // A 1.2 m × 0.05 m strip at H = 2 m over the edge of a plate at h = 0.75 m (x < 0): the
    // floor sees all of the strip from x = (L/2) · h / (H − h) and none of it up to minus that,
    // so the penumbra is L · h / (H − h) = 1.2 · 0.75 / 1.25 = 0.72 m wide, centred under
    // the edge, and across it the share of the strip seen rises linearly.
    let (length, big_h) = (1.2, 2.0);
    let want = length * EDGE_H / (big_h - EDGE_H);
    let shadow_map_size = 1024.0;
    let mut assets = MemoryAssets::new();
    assets
        .insert("floor.obj", floor_obj(20.0))
        .insert(
            "plate.obj",
            quad_obj([-3.0, EDGE_H, 3.0], [3.0, 0.0, 0.0], [0.0, 0.0, -6.0]),
        )
        .insert("strip.ies", lambertian_ies(0.05, length, 0.0));
    let n = 480;
    // The camera looks down from under the plate, 0.5 m over the floor: 1.19 m of floor
    // across 480 pixels, 2.5 mm a pixel.
    let frame = |models: &[&str]| {
        let toml = TopDown {
            height: 0.5,
            fov_deg: 100.0,
            n,
            render: &format!("shadows = true\nshadow_map_size = {shadow_map_size}"),
            models,
            lights: &[strip(big_h)],
        }
        .toml();
        let scene = Scene::load(&toml, "edge.toml", &assets).unwrap();
        (render(&renderer(), &scene), scene)
    };
    let (shadowed, scene) = frame(&["floor.obj", "plate.obj"]);
    let (open, _) = frame(&["floor.obj"]);
    // Along the row of pixels over z ≈ 0: the share seen, against x.
    let j = n / 2;
    let mut profile = Vec::new();
    for i in 0..n {
        let (c, d) = pixel_ray(&scene.desc.camera, i, j, n);
        let p = c + (-c.y / d.y) * d;
        let (a, b) = (
            shadowed.illuminance.get(i, j)[1],
            open.illuminance.get(i, j)[1],
        );
        profile.push((p.x, f64::from(a) / f64::from(b)));
    }
    assert!(profile.first().unwrap().1 < 0.01 && profile.last().unwrap().1 > 0.99);
    // The rise as a distribution over x: a linear ramp over [a, b] has mean (a + b) / 2 and
    // variance (b − a)² / 12 (16 equal steps at the taps' centres: (b − a)² / 12 · (1 −
    // 1/16²), a 0.2 % narrower reading, far below a texel).
    let steps: Vec<(f64, f64)> = profile
        .windows(2)
        .map(|w| (0.5 * (w[0].0 + w[1].0), w[1].1 - w[0].1))
        .collect();
    let total: f64 = steps.iter().map(|s| s.1).sum();
    let mean = steps.iter().map(|s| s.0 * s.1).sum::<f64>() / total;
    let var = steps
        .iter()
        .map(|s| (s.0 - mean).powi(2) * s.1)
        .sum::<f64>()
        / total;
    let width = (12.0 * var * 256.0 / 255.0).sqrt();
    // One texel of the light's cube at the floor under it: 2 · H / size.
    let texel = 2.0 * big_h / shadow_map_size;
    let message = format!(
        "penumbra {width:.4} m wide centred at {mean:.4} m; similar triangles {want:.4} m at 0 \
         (one texel {texel:.4} m)"
    );
    assert!(
        (width - want).abs() < texel && mean.abs() < texel,
        "{message}"
    );
    // Both numbers in the log (`--nocapture`) when it passes too.
    #[allow(clippy::print_stderr)]
    {
        eprintln!("{message}");
    }
}

#[test]
fn solid_openings_light_the_floor_as_calcs_area_sources_do() {
    // Each solid just over the floor, its light leaving its sides as well as its bottom
    // (a Lambertian distribution below the horizon): the picture's floor within 2 % of calc's
    // area source wherever it is lit to a tenth of the peak, and the point source far off.
    let solids = [
        // LM-63's width, length, height; the centre's height over the floor.
        ("rectangle with luminous sides", (0.3, 0.6, 0.2), 0.5),
        ("vertical cylinder", (-0.3, -0.3, 0.5), 0.6),
        (
            "horizontal cylinder along the length",
            (0.0, 0.8, -0.2),
            0.5,
        ),
        ("sphere", (-0.4, -0.4, -0.4), 0.6),
    ];
    for (what, (w, l, h), height) in solids {
        let (rows, opening) = floor_against_calc(lambertian_ies(w, l, h), height, 64);
        assert_eq!(opening.name(), what);
        assert_floor_matches_calc(&rows, what, 150, 0.05);
    }
}

/// The luminaire of `ies`, aimed down from 2.5 m over a floor, seen from `eye` with a vertical
/// field of `fov_deg`, `n` × `n` pixels: the scene to render.
fn seen_from_below(ies: String, eye: DVec3, fov_deg: f64, n: u32) -> Scene {
    let mut assets = MemoryAssets::new();
    assets
        .insert("floor.obj", floor_obj(20.0))
        .insert("light.ies", ies);
    let toml = format!(
        "[camera]\nposition = [{}, {}, {}]\nlook_at = [0.0, 2.5, 0.0]\nfov_y_deg = {fov_deg}\n\n\
         [render]\nwidth = {n}\nheight = {n}\nexposure_ev = 0\n\n[[model]]\npath = \"floor.obj\"\n\n\
         [[light]]\nname = \"light\"\nies = \"light.ies\"\nposition = [0.0, 2.5, 0.0]\n\
         aim = [0.0, -1.0, 0.0]\norient = [1.0, 0.0, 0.0]\n",
        eye.x, eye.y, eye.z
    );
    Scene::load(&toml, "light.toml", &assets).unwrap()
}

#[test]
fn a_luminous_boxs_faces_read_its_intensity_over_its_projected_area() {
    // A 0.6 × 0.6 × 0.3 m box with luminous sides (Lambertian below: I = 1000 cd · cos θ)
    // centred 2.5 m up, seen obliquely from below, so that its bottom and two sides show.
    // Towards the eye (unit d, local O = x, W = z, S = −y) every face reads the one luminance
    // L = I(d) / A⊥(d), A⊥ = 4 (e_W e_S |d_O| + e_O e_S |d_W| + e_O e_W |d_S|), e the half sides.
    let n = 64;
    let centre = DVec3::new(0.0, 2.5, 0.0);
    let scene = seen_from_below(
        lambertian_ies(0.6, 0.6, 0.3),
        DVec3::new(1.4, 1.2, 1.0),
        30.0,
        n,
    );
    assert_eq!(
        scene.lights[0].opening.name(),
        "rectangle with luminous sides"
    );
    let img = render(&renderer(), &scene);
    let half = DVec3::new(0.3, 0.15, 0.3);
    let mut seen = [0; 3];
    for j in 0..n {
        for i in 0..n {
            let (c, d) = pixel_ray(&scene.desc.camera, i, j, n);
            // The ray's entry into the box (slabs), and which face it enters by.
            let (lo, hi) = (centre - half - c, centre + half - c);
            let t0 = (lo / d).min(hi / d);
            let t1 = (lo / d).max(hi / d);
            let enter = t0.max_element();
            if enter >= t1.min_element() || enter <= 0.0 {
                continue;
            }
            let hit = c + enter * d - centre;
            let axis = (0..3).find(|&k| t0[k] == enter).unwrap();
            // Well inside the face: 3 cm from its edges.
            let inside = (0..3).all(|k| k == axis || hit[k].abs() < half[k] - 0.03);
            if !inside {
                continue;
            }
            let to_eye = -d;
            let cos = to_eye.y.abs();
            let projected = 4.0
                * (half.z * half.y * to_eye.x.abs()
                    + half.x * half.y * to_eye.z.abs()
                    + half.x * half.z * to_eye.y.abs());
            let want = 1000.0 * cos / projected;
            let got = f64::from(img.luminance.get(i, j)[1]);
            assert!(
                rel(got, want) < 0.01,
                "pixel ({i}, {j}) on face {axis}: {got} cd/m², by hand {want}"
            );
            seen[axis] += 1;
        }
    }
    assert!(
        seen.iter().all(|&k| k > 20),
        "pixels on the faces x, y, z: {seen:?}"
    );
}

#[test]
fn a_lambertian_panels_face_reads_its_intensity_over_its_projected_area() {
    // A 0.6 m square Lambertian panel (I = 1000 cd · cos θ) 2.5 m up, seen obliquely from
    // below: towards the eye L = I(θ) / (A cos θ) = 1000 / 0.36 = 2778 cd/m² at every θ.
    let n = 64;
    let scene = seen_from_below(
        lambertian_ies(0.6, 0.6, 0.0),
        DVec3::new(1.2, 0.6, 0.3),
        40.0,
        n,
    );
    let img = render(&renderer(), &scene);
    let mut seen = 0;
    for j in 0..n {
        for i in 0..n {
            let (c, d) = pixel_ray(&scene.desc.camera, i, j, n);
            let p = c + ((2.5 - c.y) / d.y) * d;
            // Well inside the face (its rim's pixels are partly the background).
            if p.x.abs() > 0.27 || p.z.abs() > 0.27 {
                continue;
            }
            let cos = (c - p).normalize().y.abs();
            let want = 1000.0 * cos / (0.36 * cos);
            let got = f64::from(img.luminance.get(i, j)[1]);
            assert!(
                rel(got, want) < 0.01,
                "pixel ({i}, {j}): {got} cd/m², by hand {want}"
            );
            seen += 1;
        }
    }
    assert!(seen > 100, "{seen} pixels on the face");
}

#[test]
fn no_opening_and_size_point_render_the_point_source_bit_for_bit() {
    // The same Lambertian distribution stating no opening, and stating a 1.5 m strip with
    // size = "point": the same picture and lux, bit for bit; the strip with its opening
    // differs (it is 0.8 m from the floor, well within five sizes).
    let frame = |ies: String, point: bool| {
        let mut assets = MemoryAssets::new();
        assets
            .insert("floor.obj", floor_obj(20.0))
            .insert("strip.ies", ies);
        let mut toml = TopDown {
            height: 3.0,
            fov_deg: 90.0,
            n: 48,
            render: "shadows = true",
            models: &["floor.obj"],
            lights: &[strip(0.8)],
        }
        .toml();
        if point {
            // The last table is the light's.
            toml += "size = \"point\"\n";
        }
        let scene = Scene::load(&toml, "floor.toml", &assets).unwrap();
        render(&renderer(), &scene)
    };
    let none = frame(lambertian_ies(0.0, 0.0, 0.0), false);
    let point = frame(lambertian_ies(0.05, 1.5, 0.0), true);
    let strip = frame(lambertian_ies(0.05, 1.5, 0.0), false);
    assert!(none.illuminance == point.illuminance && none.rgba8 == point.rgba8);
    assert!(none.illuminance != strip.illuminance);
}
