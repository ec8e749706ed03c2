//! Shadows against an independent reference: a CPU ray cast written here (Möller–Trumbore over
//! the scene's triangles, no shadow-map code), plus the acne, contact, wall and caching rules.

use crate::common::*;
use glam::DVec3;
use gonio_render::ldt::Ldt;
use gonio_render::*;

/// An asymmetric luminaire (bilateral about the 90°–270° plane, front and back differ).
const IES: &str = "fixtures/ies/valid/corpus/mrdoob+three.js/02a7562c650498ebb301153dbbf59207.ies";

/// Adds an axis-aligned box (all six faces) from `lo` to `hi`.
fn cuboid(mesh: &mut Mesh, lo: [f32; 3], hi: [f32; 3]) {
    let [x0, y0, z0] = lo;
    let [x1, y1, z1] = hi;
    let (dx, dy, dz) = (x1 - x0, y1 - y0, z1 - z0);
    let m = white_matte();
    quad(mesh, [x0, y1, z1], [dx, 0.0, 0.0], [0.0, 0.0, -dz], m); // top
    quad(mesh, [x0, y0, z0], [dx, 0.0, 0.0], [0.0, 0.0, dz], m); // bottom
    quad(mesh, [x0, y0, z1], [dx, 0.0, 0.0], [0.0, dy, 0.0], m); // +z
    quad(mesh, [x1, y0, z0], [-dx, 0.0, 0.0], [0.0, dy, 0.0], m); // −z
    quad(mesh, [x1, y0, z1], [0.0, 0.0, -dz], [0.0, dy, 0.0], m); // +x
    quad(mesh, [x0, y0, z0], [0.0, 0.0, dz], [0.0, dy, 0.0], m); // −x
}

/// The triangles of `mesh` in f64.
fn triangles(mesh: &Mesh) -> Vec<[DVec3; 3]> {
    let v = |k: u32| DVec3::from(mesh.vertices[k as usize].position.map(f64::from));
    mesh.indices
        .chunks_exact(3)
        .map(|t| [v(t[0]), v(t[1]), v(t[2])])
        .collect()
}

/// The distance along `d` (unit) from `o` to triangle `t`, Möller–Trumbore.
fn hit(o: DVec3, d: DVec3, t: &[DVec3; 3]) -> Option<f64> {
    let (e1, e2) = (t[1] - t[0], t[2] - t[0]);
    let p = d.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-12 {
        return None;
    }
    let s = o - t[0];
    let u = s.dot(p) / det;
    let q = s.cross(e1);
    let v = d.dot(q) / det;
    let dist = e2.dot(q) / det;
    (u >= 0.0 && v >= 0.0 && u + v <= 1.0 && dist > 0.0).then_some(dist)
}

/// The nearest hit of a ray: distance and the triangle's unit normal.
fn nearest(tris: &[[DVec3; 3]], o: DVec3, d: DVec3) -> Option<(f64, DVec3)> {
    tris.iter()
        .filter_map(|t| hit(o, d, t).map(|h| (h, (t[1] - t[0]).cross(t[2] - t[0]).normalize())))
        .min_by(|a, b| a.0.total_cmp(&b.0))
}

/// Whether the segment from `p` to `light` crosses a triangle (start 1 mm off the surface).
fn occluded(tris: &[[DVec3; 3]], p: DVec3, n: DVec3, light: DVec3) -> bool {
    let start = p + n * 1e-3;
    let to = light - start;
    let len = to.length();
    let d = to / len;
    tris.iter()
        .any(|t| hit(start, d, t).is_some_and(|h| h < len - 1e-6))
}

/// Per pixel: (GPU lux, reference lux with occlusion, reference lux without), for the first
/// light, whose intensity is `intensity(world direction from the light)`.
fn compare(
    r: &Renderer,
    scene: &Scene,
    frame: &FrameSettings,
    w: u32,
    h: u32,
    intensity: &dyn Fn(DVec3) -> f64,
) -> Vec<(u32, u32, f64, f64, f64)> {
    let gpu = r.upload(scene, scene.desc.render.ldt_size).unwrap();
    let mut output = out(w);
    output.height = h;
    let img = r.render_image(&gpu, frame, &output).unwrap();
    let tris = triangles(&scene.mesh);
    let cam = scene.desc.camera;
    let light = DVec3::from(scene.lights[0].position);
    let mut rows = Vec::new();
    for j in 0..h {
        for i in 0..w {
            let d = DVec3::from(cam.pixel_ray(i, j, w, h)).normalize();
            let o = DVec3::from(cam.position);
            let Some((t, mut n)) = nearest(&tris, o, d) else {
                continue;
            };
            if n.dot(d) > 0.0 {
                n = -n;
            }
            let p = o + d * t;
            let to = light - p;
            let d2 = to.length_squared();
            let dl = to / d2.sqrt();
            let cos = n.dot(dl).max(0.0);
            let free = intensity(-dl) * cos / d2;
            let lit = if occluded(&tris, p, n, light) {
                0.0
            } else {
                free
            };
            rows.push((i, j, img.illuminance.get(i, j)[1] as f64, lit, free));
        }
    }
    rows
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn percentile(v: &mut [f64], p: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * p).round() as usize]
}

#[test]
fn shadows_of_a_table_and_a_box_match_a_cpu_ray_cast() {
    table_and_box_against_the_ray_cast(&renderer());
}

#[test]
fn the_face_array_fallback_matches_the_ray_cast_too() {
    // As on an adapter without cube-map arrays: six 2D layers per light, faces chosen in WGSL.
    let r = renderer_with(GpuOptions {
        shadow_face_array: true,
        ..Default::default()
    });
    assert!(!r.gpu().cube_array_shadows);
    table_and_box_against_the_ray_cast(&r);
}

fn table_and_box_against_the_ray_cast(r: &Renderer) {
    let bytes = fixture(IES);
    let dist = gonio_photometry::Distribution::from_ies(&gonio_photometry::parse(&bytes).unwrap());
    let mut mesh = floor();
    // A table top (a thin slab) and a tall box beside it.
    cuboid(&mut mesh, [-0.6, 0.72, -0.4], [0.6, 0.75, 0.4]);
    cuboid(&mut mesh, [0.9, 0.0, -0.9], [1.3, 1.8, -0.5]);
    let ldt = gonio_render::ldt::bake_ies(&bytes, "a.ies", 512).unwrap();
    let mut light = downlight("a", [0.2, 2.6, 0.1], ldt.meta.candela_scale);
    light.orient = [1.0, 0.0, 0.3];
    let (s, o) = (
        DVec3::from(light.aim),
        DVec3::new(1.0, 0.0, 0.3).normalize(),
    );
    let side = o.cross(s);
    let camera = Camera {
        position: [2.6, 1.7, 2.9],
        look_at: [0.0, 0.3, 0.0],
        up: [0.0, 1.0, 0.0],
        fov_y: 70f64.to_radians(),
    };
    let scene = scene(mesh, vec![ldt], vec![light], camera, 128);
    let frame = frame(&scene, Shading::Physical);
    let intensity = |d: DVec3| {
        let theta = d.dot(s).clamp(-1.0, 1.0).acos();
        dist.intensity(theta, d.dot(side).atan2(d.dot(o)))
    };
    let rows = compare(r, &scene, &frame, 128, 96, &intensity);
    let max = rows.iter().map(|r| r.3).fold(0.0, f64::max);
    let mut errors: Vec<f64> = rows
        .iter()
        .filter(|r| r.3 >= 0.05 * max)
        .map(|r| rel(r.2, r.3))
        .collect();
    let umbra: Vec<_> = rows
        .iter()
        .filter(|r| r.4 >= 0.05 * max && r.3 < 0.02 * r.4)
        .collect();
    assert!(errors.len() > 2000, "{} lit pixels", errors.len());
    assert!(umbra.len() > 300, "{} umbra pixels", umbra.len());
    let (med, p95) = (median(&mut errors), percentile(&mut errors, 0.95));
    assert!(med <= 0.01, "median error {med:.4}");
    assert!(p95 <= 0.05, "95th percentile {p95:.4}");
    let dark = umbra.iter().filter(|r| r.2 < 0.1 * r.4).count();
    assert!(
        dark as f64 >= 0.99 * umbra.len() as f64,
        "{dark} of {} umbra pixels below 10 % (median {med:.4}, p95 {p95:.4})",
        umbra.len()
    );
    // Without shadows the same pixels are lit: the test sees the difference.
    let unshadowed = FrameSettings {
        shadows: false,
        ..frame
    };
    let rows = compare(r, &scene, &unshadowed, 128, 96, &intensity);
    let lit_umbra = rows
        .iter()
        .filter(|r| r.4 >= 0.05 * max && r.3 < 0.02 * r.4 && r.2 > 0.5 * r.4)
        .count();
    assert!(lit_umbra > 300, "{lit_umbra}");
}

#[test]
fn a_bare_floor_renders_the_same_with_shadows_on_and_off() {
    let bytes = fixture(IES);
    let ldt = gonio_render::ldt::bake_ies(&bytes, "a.ies", 256).unwrap();
    let light = downlight("a", [0.3, 2.5, -0.2], ldt.meta.candela_scale);
    let scene = scene(floor(), vec![ldt], vec![light], top_camera(3.0, 120.0), 128);
    let r = renderer();
    let gpu = r.upload(&scene, 256).unwrap();
    for shading in [Shading::Physical, Shading::Point] {
        let on = frame(&scene, shading);
        let off = FrameSettings {
            shadows: false,
            ..on
        };
        let a = r.render_image(&gpu, &on, &out(128)).unwrap().illuminance;
        let b = r.render_image(&gpu, &off, &out(128)).unwrap().illuminance;
        let max = b.pixels.iter().map(|p| p[1]).fold(0.0, f32::max);
        let mut checked = 0;
        for (k, (p, q)) in a.pixels.iter().zip(&b.pixels).enumerate() {
            if q[1] >= 0.01 * max {
                checked += 1;
                let e = rel(p[1] as f64, q[1] as f64);
                assert!(e <= 0.005, "{shading:?} pixel {k}: {} vs {} lx", p[1], q[1]);
            }
        }
        assert!(checked > 5000, "{checked}");
    }
}

#[test]
fn the_shadow_of_a_small_cube_starts_at_its_base() {
    // A 10 cm cube 1 m beside the nadir of an isotropic light 2.5 m up: its shadow on the floor
    // runs from its far side, x = 1.1 m, to where the ray over its top edge lands,
    // x = 1.1 · 2.5 / 2.4 = 1.1458 m.
    let mut mesh = floor();
    cuboid(&mut mesh, [1.0, 0.0, -0.05], [1.1, 0.1, 0.05]);
    let ones = Ldt::new(16, vec![[1.0; 3]; 256], Default::default()).unwrap();
    let light = downlight("a", [0.0, 2.5, 0.0], 1000.0);
    let camera = Camera {
        position: [1.13, 0.6, 0.0],
        look_at: [1.13, 0.0, 0.0],
        up: [0.0, 0.0, -1.0],
        fov_y: 10f64.to_radians(),
    };
    let n = 128;
    let scene = scene(mesh, vec![ones], vec![light], camera, n);
    let r = renderer();
    let gpu = r.upload(&scene, 16).unwrap();
    let img = r
        .render_image(&gpu, &frame(&scene, Shading::Physical), &out(n))
        .unwrap();
    // Along z = 0 (the middle row), every floor pixel: lit value 1000·cos/d².
    let j = n / 2;
    let (mut in_shadow, mut lit_beyond) = (0, 0);
    for i in 0..n {
        let p = floor_point(&camera, i, j, n, n);
        let e = img.illuminance.get(i, j)[1] as f64;
        let to = DVec3::new(-p[0], 2.5, -p[2]);
        let free = 1000.0 * (to.y / to.length()) / to.length_squared();
        if p[0] > 1.11 && p[0] < 1.135 {
            assert!(e < 0.1 * free, "x = {:.4}: {e} lx of {free}", p[0]);
            in_shadow += 1;
        }
        if p[0] > 1.16 {
            assert!(rel(e, free) < 0.01, "x = {:.4}: {e} lx of {free}", p[0]);
            lit_beyond += 1;
        }
    }
    assert!(
        in_shadow > 10 && lit_beyond > 10,
        "{in_shadow} {lit_beyond}"
    );
}

#[test]
fn a_light_behind_a_wall_does_not_light_the_far_side() {
    let mut mesh = floor();
    wall_at_x(&mut mesh, 0.0, 3.0);
    let ones = Ldt::new(16, vec![[1.0; 3]; 256], Default::default()).unwrap();
    let light = downlight("a", [-1.0, 2.0, 0.0], 1000.0);
    let scene = scene(mesh, vec![ones], vec![light], top_camera(2.5, 100.0), 96);
    let r = renderer();
    let gpu = r.upload(&scene, 16).unwrap();
    for shading in [Shading::Physical, Shading::Paper, Shading::Point] {
        let img = r
            .render_image(&gpu, &frame(&scene, shading), &out(96))
            .unwrap();
        let (mut far, mut near) = (0, 0);
        for j in 0..96 {
            for i in 0..96 {
                let p = floor_point(&scene.desc.camera, i, j, 96, 96);
                let e = img.illuminance.get(i, j)[1];
                if p[0] > 0.05 {
                    assert_eq!(e, 0.0, "{shading:?}: far side ({:.2}, {:.2})", p[0], p[2]);
                    far += 1;
                } else if p[0] < -0.05 && e > 0.0 {
                    near += 1;
                }
            }
        }
        assert!(far > 1000 && near > 1000, "{far} {near}");
    }
}

#[test]
fn shadow_maps_are_rendered_again_only_when_a_light_moves() {
    let bytes = fixture(IES);
    let ies = gonio_render::ldt::bake_ies(&bytes, "a.ies", 64).unwrap();
    let ones = Ldt::new(16, vec![[1.0; 3]; 256], Default::default()).unwrap();
    let mut mesh = floor();
    cuboid(&mut mesh, [-0.5, 0.7, -0.5], [0.5, 0.75, 0.5]);
    let mut a = downlight("a", [0.0, 2.5, 0.0], 500.0);
    a.ldt = Some(0);
    let mut b = downlight("b", [1.0, 2.5, 0.0], 500.0);
    b.ldt = None;
    let mut scene = scene(
        mesh,
        vec![ies.clone(), ones],
        vec![a, b],
        top_camera(3.0, 90.0),
        32,
    );
    let r = renderer();
    let mut gpu = r.upload(&scene, 64).unwrap();
    let target = r.create_target(32, 32).unwrap();
    let base = frame(&scene, Shading::Physical);
    let frame_faces = |gpu: &GpuScene, shading| {
        r.render(gpu, &FrameSettings { shading, ..base }, &target);
        gpu.shadow_faces_rendered()
    };
    // First frame: the downlight's five faces (nothing above its horizon), six for the
    // isotropic light.
    assert_eq!(frame_faces(&gpu, Shading::Physical), 5 + 6);
    assert_eq!(frame_faces(&gpu, Shading::Physical), 0);
    // Edits that leave the positions alone re-render nothing.
    let edits: [&dyn Fn(&mut Light); 5] = [
        &|l| l.aim = [0.1, -1.0, 0.05],
        &|l| l.orient = [0.0, 0.0, 1.0],
        &|l| l.intensity = 0.3,
        &|l| l.cct_k = Some(3000.0),
        &|l| l.enabled = !l.enabled,
    ];
    for edit in edits {
        for l in &mut scene.lights {
            edit(l);
        }
        gpu.set_lights(&r, &scene.lights).unwrap();
        assert_eq!(frame_faces(&gpu, Shading::Physical), 0);
    }
    for l in &mut scene.lights {
        l.enabled = true;
    }
    gpu.set_lights(&r, &scene.lights).unwrap();
    assert_eq!(frame_faces(&gpu, Shading::Physical), 0);
    gpu.set_ldt(&r, 0, &ies).unwrap();
    assert_eq!(frame_faces(&gpu, Shading::Physical), 0);
    // Moving one light re-renders only its faces.
    scene.lights[1].position = [1.2, 2.5, 0.0];
    gpu.set_lights(&r, &scene.lights).unwrap();
    assert_eq!(frame_faces(&gpu, Shading::Physical), 6);
    // Point shading ignores the distribution, so the downlight now needs its sixth face, once.
    assert_eq!(frame_faces(&gpu, Shading::Point), 1);
    assert_eq!(frame_faces(&gpu, Shading::Point), 0);
    // A frame without shadows renders no face.
    let unshadowed = FrameSettings {
        shadows: false,
        ..base
    };
    scene.lights[0].position = [0.1, 2.5, 0.0];
    gpu.set_lights(&r, &scene.lights).unwrap();
    r.render(&gpu, &unshadowed, &target);
    assert_eq!(gpu.shadow_faces_rendered(), 0);
}

#[test]
fn two_hundred_and_fifty_six_shadowed_lights_fit_the_budget_and_render() {
    // 256 isotropic lights under a 16 × 16 grid, 2.5 m up, over a floor with a slab at 0.7 m.
    let mut mesh = floor();
    cuboid(&mut mesh, [-0.5, 0.7, -0.5], [0.5, 0.75, 0.5]);
    let ones = Ldt::new(16, vec![[1.0; 3]; 256], Default::default()).unwrap();
    let lights: Vec<Light> = (0..256)
        .map(|k| {
            let (x, z) = ((k % 16) as f64 * 0.5 - 3.75, (k / 16) as f64 * 0.5 - 3.75);
            downlight(&format!("l{k}"), [x, 2.5, z], 10.0)
        })
        .collect();
    let mut scene = scene(mesh, vec![ones], lights, top_camera(3.0, 90.0), 48);
    // The default budget (512 MiB) holds 256 cubes at 256² (384 MiB), not at 512² (1.5 GiB).
    scene.desc.render.shadow_budget_mb = 512;
    let r = renderer();
    let gpu = r.upload(&scene, 16).unwrap();
    assert_eq!(gpu.requested_shadow_map_size(), 1024);
    assert_eq!(gpu.shadow_map_size(), 256);
    let img = r
        .render_image(&gpu, &frame(&scene, Shading::Physical), &out(48))
        .unwrap();
    assert_eq!(gpu.shadow_faces_rendered(), 256 * 6);
    // The centre of the image is the slab's top, lit by all 256; the floor just beside the slab
    // is lit by fewer (the slab hides the lights on its far side), and nothing is NaN.
    let centre = img.illuminance.get(24, 24)[1];
    assert!(centre.is_finite() && centre > 0.0, "{centre}");
    assert!(img.illuminance.pixels.iter().all(|p| p[1].is_finite()));
}
