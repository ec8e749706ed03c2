//! Shadows against an independent reference: a CPU ray cast written here (Möller–Trumbore over
//! the scene's triangles, no shadow-map code), plus the acne, contact, wall and caching rules,
//! a light added rendering its own faces alone, lights at several sizes in one atlas, the budget that leaves lights unshadowed, and 4,096
//! shadowed lights at the default settings.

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

/// Per pixel: (GPU lux, reference lux with occlusion, reference lux without), for light `k`
/// (the only one on) of `scene`, uploaded as `gpu`, whose intensity is `intensity(world
/// direction from the light)`.
fn compare(
    r: &Renderer,
    gpu: &GpuScene,
    scene: &Scene,
    frame: &FrameSettings,
    (w, h): (u32, u32),
    k: usize,
    intensity: &dyn Fn(DVec3) -> f64,
) -> Vec<(u32, u32, f64, f64, f64)> {
    let mut output = out(w);
    output.height = h;
    let img = r.render_image(gpu, frame, &output).unwrap();
    let tris = triangles(&scene.mesh);
    let cam = scene.desc.camera;
    let light = DVec3::from(scene.lights[k].position);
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

/// A table top (a thin slab) and a tall box beside it, on the floor.
fn table_and_box() -> Mesh {
    let mut mesh = floor();
    cuboid(&mut mesh, [-0.6, 0.72, -0.4], [0.6, 0.75, 0.4]);
    cuboid(&mut mesh, [0.9, 0.0, -0.9], [1.3, 1.8, -0.5]);
    mesh
}

/// The camera that sees the table, the box and their shadows.
const TABLE_CAMERA: Camera = Camera {
    position: [2.6, 1.7, 2.9],
    look_at: [0.0, 0.3, 0.0],
    up: [0.0, 1.0, 0.0],
    fov_y: 70.0 * std::f64::consts::PI / 180.0,
};

/// Light `k`'s shadows against the ray cast: lit pixels within 1 % (median) and 5 % (95th
/// percentile), at least `min_umbra` umbra pixels, and a fraction `dark_share` of them dark.
fn assert_matches_ray_cast(
    rows: &[(u32, u32, f64, f64, f64)],
    min_umbra: usize,
    dark_share: f64,
    what: &str,
) {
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
    assert!(errors.len() > 2000, "{what}: {} lit pixels", errors.len());
    assert!(
        umbra.len() > min_umbra,
        "{what}: {} umbra pixels",
        umbra.len()
    );
    let (med, p95) = (median(&mut errors), percentile(&mut errors, 0.95));
    assert!(med <= 0.01, "{what}: median error {med:.4}");
    assert!(p95 <= 0.05, "{what}: 95th percentile {p95:.4}");
    let dark = umbra.iter().filter(|r| r.2 < 0.1 * r.4).count();
    assert!(
        dark as f64 >= dark_share * umbra.len() as f64,
        "{what}: {dark} of {} umbra pixels below 10 % (median {med:.4}, p95 {p95:.4})",
        umbra.len()
    );
}

fn table_and_box_against_the_ray_cast(r: &Renderer) {
    let bytes = fixture(IES);
    let dist = gonio_photometry::Distribution::from_ies(&gonio_photometry::parse(&bytes).unwrap());
    let mesh = table_and_box();
    let ldt = gonio_render::ldt::bake_photometry(&bytes, "a.ies", 512).unwrap();
    let mut light = downlight("a", [0.2, 2.6, 0.1], ldt.meta.candela_scale);
    light.orient = [1.0, 0.0, 0.3];
    let (s, o) = (
        DVec3::from(light.aim),
        DVec3::new(1.0, 0.0, 0.3).normalize(),
    );
    let side = o.cross(s);
    let scene = scene(mesh, vec![ldt], vec![light], TABLE_CAMERA, 128);
    let frame = frame(&scene, Shading::Physical);
    let intensity = |d: DVec3| {
        let theta = d.dot(s).clamp(-1.0, 1.0).acos();
        dist.intensity(theta, d.dot(side).atan2(d.dot(o)))
    };
    let gpu = r.upload(&scene, scene.desc.render.ldt_size).unwrap();
    let rows = compare(r, &gpu, &scene, &frame, (128, 96), 0, &intensity);
    assert_matches_ray_cast(&rows, 300, 0.99, "the IES downlight");
    let max = rows.iter().map(|r| r.3).fold(0.0, f64::max);
    // Without shadows the same pixels are lit: the test sees the difference.
    let unshadowed = FrameSettings {
        shadows: false,
        ..frame
    };
    let rows = compare(r, &gpu, &scene, &unshadowed, (128, 96), 0, &intensity);
    let lit_umbra = rows
        .iter()
        .filter(|r| r.4 >= 0.05 * max && r.3 < 0.02 * r.4 && r.2 > 0.5 * r.4)
        .count();
    assert!(lit_umbra > 300, "{lit_umbra}");
}

#[test]
fn a_bare_floor_renders_the_same_with_shadows_on_and_off() {
    let bytes = fixture(IES);
    let ldt = gonio_render::ldt::bake_photometry(&bytes, "a.ies", 256).unwrap();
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
    let ies = gonio_render::ldt::bake_photometry(&bytes, "a.ies", 64).unwrap();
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
fn a_light_added_renders_its_own_faces_alone_and_the_picture_of_a_fresh_upload() {
    // Faces of 256² in an 8 MiB budget: pages of 1024² (2048² would take 16 MiB), two at
    // most; a cube is 6 · 256² = 384 Ki texels, so two lights fill one page and a third needs
    // the second page: the atlas grows.
    let mut scene = lights_over_a_slab(2, 1.0);
    scene.lights.truncate(2);
    scene.desc.render.shadow_map_size = 256;
    scene.desc.render.shadow_budget_mb = 8;
    let r = renderer();
    let mut gpu = r.upload(&scene, 16).unwrap();
    let settings = frame(&scene, Shading::Physical);
    r.render_image(&gpu, &settings, &out(48)).unwrap();
    assert_eq!(gpu.shadow_faces_rendered(), 2 * 6);
    // A third light at the end of the list, as the viewer adds one.
    scene.lights.push(downlight("added", [0.3, 2.5, 0.4], 10.0));
    gpu.set_lights(&r, &scene.lights).unwrap();
    let added = r.render_image(&gpu, &settings, &out(48)).unwrap();
    assert_eq!(gpu.shadow_faces_rendered(), 6, "only the new light's faces");
    // The scene uploaded afresh with the three lights: the same picture, texel for texel.
    let fresh = r.upload(&scene, 16).unwrap();
    let want = r.render_image(&fresh, &settings, &out(48)).unwrap();
    assert_eq!(fresh.shadow_faces_rendered(), 3 * 6);
    let (a, w) = (&added.illuminance.pixels, &want.illuminance.pixels);
    let differ = a.iter().zip(w).filter(|(a, w)| a != w).count();
    assert_eq!((a.len(), differ), (w.len(), 0), "pixels that differ");
}

/// `n` × `n` isotropic 10 cd lights (one shared LDT) `pitch` metres apart, centred, 2.5 m up,
/// over a floor with a 1 m slab at 0.7 m, seen from above in a 48 px image.
fn lights_over_a_slab(n: usize, pitch: f64) -> Scene {
    let mut mesh = floor();
    cuboid(&mut mesh, [-0.5, 0.7, -0.5], [0.5, 0.75, 0.5]);
    let ones = Ldt::new(16, vec![[1.0; 3]; 256], Default::default()).unwrap();
    let half = (n - 1) as f64 * pitch / 2.0;
    let lights: Vec<Light> = (0..n * n)
        .map(|k| {
            let (x, z) = ((k % n) as f64 * pitch - half, (k / n) as f64 * pitch - half);
            downlight(&format!("l{k}"), [x, 2.5, z], 10.0)
        })
        .collect();
    scene(mesh, vec![ones], lights, top_camera(3.0, 90.0), 48)
}

#[test]
fn two_hundred_and_fifty_six_shadowed_lights_fit_the_budget_and_render() {
    // 256 isotropic lights under a 16 × 16 grid, 2.5 m up, over a floor with a slab at 0.7 m.
    let mut scene = lights_over_a_slab(16, 0.5);
    // The default budget (512 MiB, 2^27 texels) holds 256 cubes at 256² (2^26.6), not at 512²
    // (1.5 GiB): the 28 first (equal intensities: the earlier light wins) keep 512², since
    // 28 · 6 · 512² + 228 · 6 · 256² ≤ 2^27 < 29 · 6 · 512² + 227 · 6 · 256².
    scene.desc.render.shadow_budget_mb = 512;
    let r = renderer();
    let gpu = r.upload(&scene, 16).unwrap();
    assert_eq!(gpu.requested_shadow_map_size(), 1024);
    assert_eq!(gpu.shadow_map_size(), 512);
    let sizes = gpu.shadow_map_sizes();
    assert!(sizes[..28].iter().all(|&s| s == 512), "{sizes:?}");
    assert!(sizes[28..].iter().all(|&s| s == 256), "{sizes:?}");
    assert!(gpu.warnings().is_empty());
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

#[test]
fn lights_of_three_sizes_in_one_atlas_each_cast_the_ray_cast_shadow() {
    // Three isotropic lights of 3000, 2000 and 1000 cd around the table and the box. 12 MiB
    // makes pages of 1024² (2048² would not fit), three of them (3 Mi texels): at 512² the three
    // take 4.5 Mi, so the two weaker lights halve to 256² (2.25 Mi). The 512² light spans pages 0
    // and 1, the last one pages 1 and 2 (see the unit test of the layout).
    let ones = Ldt::new(16, vec![[1.0; 3]; 256], Default::default()).unwrap();
    let lights = vec![
        downlight("a", [0.2, 2.6, 0.1], 3000.0),
        downlight("b", [-0.9, 2.4, 0.7], 2000.0),
        downlight("c", [1.6, 2.2, 0.4], 1000.0),
    ];
    let mut scene = scene(table_and_box(), vec![ones], lights, TABLE_CAMERA, 128);
    scene.desc.render.shadow_budget_mb = 12;
    let r = renderer();
    let mut gpu = r.upload(&scene, 16).unwrap();
    assert_eq!(gpu.shadow_map_sizes(), vec![512, 256, 256]);
    let frame = frame(&scene, Shading::Physical);
    // Each light alone (the others off keep their tiles: an off light keeps its map). The lit
    // pixels match as closely as at 1024²; a 256² texel is 2 cm on the floor, a pixel 4 cm,
    // so umbra pixels within a texel of the edge may be partly lit: 95 % dark, not 99 %.
    let check = |gpu: &mut GpuScene, scene: &Scene, k: usize, what: &str| {
        let mut one = scene.clone();
        for (i, l) in one.lights.iter_mut().enumerate() {
            l.enabled = i == k;
        }
        gpu.set_lights(&r, &one.lights).unwrap();
        let cd = one.lights[k].candela_scale;
        let rows = compare(&r, gpu, &one, &frame, (128, 96), k, &|_| cd);
        assert_matches_ray_cast(&rows, 100, 0.95, what);
    };
    for k in 0..3 {
        check(&mut gpu, &scene, k, &format!("light {k}"));
    }
    // Swap the first and the last light's intensities: their tiles swap, and each face is
    // drawn over the other light's old depths, so it must be cleared first.
    scene.lights[0].candela_scale = 1000.0;
    scene.lights[2].candela_scale = 3000.0;
    gpu.set_lights(&r, &scene.lights).unwrap();
    assert_eq!(gpu.shadow_map_sizes(), vec![256, 256, 512]);
    check(&mut gpu, &scene, 0, "light 0 in light 2's old tiles");
    check(&mut gpu, &scene, 2, "light 2 in light 0's old tiles");
}

#[test]
fn a_budget_too_small_for_all_leaves_the_weakest_unshadowed_and_warns() {
    // 16 isotropic lights behind a wall, of 100 … 115 cd. 1 MiB is one 512² page: ten lights at
    // 64² (24,576 texels each, 262,144 in all); the six weakest go without.
    let mut mesh = floor();
    wall_at_x(&mut mesh, 0.0, 3.0);
    let ones = Ldt::new(16, vec![[1.0; 3]; 256], Default::default()).unwrap();
    let lights: Vec<Light> = (0..16)
        .map(|k| {
            let z = k as f64 * 0.1 - 0.75;
            downlight(&format!("lamp {k}"), [-1.0, 2.0, z], 100.0 + k as f64)
        })
        .collect();
    let mut scene = scene(mesh, vec![ones], lights, top_camera(2.5, 100.0), 48);
    scene.desc.render.shadow_budget_mb = 1;
    let r = renderer();
    let gpu = r.upload(&scene, 16).unwrap();
    let sizes = gpu.shadow_map_sizes();
    assert_eq!(&sizes[..6], &[0; 6], "{sizes:?}");
    assert_eq!(&sizes[6..], &[64; 10], "{sizes:?}");
    let warnings = gpu.warnings();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    let w = &warnings[0];
    assert!(
        w.starts_with("6 of 16 shadowed lights cast no shadow"),
        "{w}"
    );
    for k in 0..16 {
        assert_eq!(w.contains(&format!("\"lamp {k}\"")), k < 6, "lamp {k}: {w}");
    }
    // 16 · 24,576 texels take 1.5 MiB: two 512² pages, 2 MiB.
    assert!(w.contains("raise `[render] shadow_budget_mb` to 2"), "{w}");
    // An unshadowed light shines through the wall, a shadowed one does not (from 0.5 m past it:
    // nearer, a 64² map's bias of about 2 texels, 15 cm at 2.3 m, lets light under the wall).
    let far_side = |lit: usize| {
        let mut one = scene.clone();
        for (i, l) in one.lights.iter_mut().enumerate() {
            l.enabled = i == lit;
        }
        let img = r
            .render_image(
                &gpu_for(&r, &one),
                &frame(&one, Shading::Physical),
                &out(48),
            )
            .unwrap();
        let mut far = Vec::new();
        for j in 0..48 {
            for i in 0..48 {
                if floor_point(&one.desc.camera, i, j, 48, 48)[0] > 0.5 {
                    far.push(img.illuminance.get(i, j)[1]);
                }
            }
        }
        assert!(far.len() > 150, "{}", far.len());
        far
    };
    assert!(far_side(15).iter().all(|&e| e == 0.0), "a shadowed light");
    assert!(far_side(0).iter().all(|&e| e > 0.0), "an unshadowed light");
}

/// `scene` uploaded (its lights' on/off as they are).
fn gpu_for(r: &Renderer, scene: &Scene) -> GpuScene {
    r.upload(scene, 16).unwrap()
}

#[test]
fn four_thousand_and_ninety_six_lights_render_with_the_default_shadow_settings() {
    // A 64 × 64 grid of isotropic lights (one shared LDT), 0.3 m apart, 2.5 m up, over a floor
    // with a slab at 0.7 m; the defaults: 1024² asked for, 512 MiB (32 pages of 2048², 2^27
    // texels). At 128² all would take 3 · 2^27 texels; halving the last x to 64² saves 73,728
    // each, and 402,653,184 − 73,728 · x ≤ 2^27 first holds at x = 3,641: 455 lights at 128².
    // The image is tiny (48 × 27): every pixel shades 4,096 lights.
    let scene = lights_over_a_slab(64, 0.3);
    let defaults = RenderSettings::default();
    assert!(defaults.shadows);
    assert_eq!(
        (
            scene.desc.render.shadow_map_size,
            scene.desc.render.shadow_budget_mb
        ),
        (defaults.shadow_map_size, defaults.shadow_budget_mb)
    );
    let r = renderer();
    let gpu = r.upload(&scene, 16).unwrap();
    let sizes = gpu.shadow_map_sizes();
    assert_eq!(sizes.iter().filter(|&&s| s == 128).count(), 455);
    assert_eq!(sizes.iter().filter(|&&s| s == 64).count(), 3641);
    assert!(gpu.warnings().is_empty(), "{:?}", gpu.warnings());
    assert!(gpu.shadow_atlas_bytes() <= 512 << 20);
    let (w, h) = (48, 27);
    let mut output = out(w);
    output.height = h;
    let img = r
        .render_image(&gpu, &frame(&scene, Shading::Physical), &output)
        .unwrap();
    assert_eq!(gpu.shadow_faces_rendered(), 4096 * 6);
    // Lit everywhere (every pixel sees the floor or the slab under hundreds of lights), finite.
    assert!(
        img.illuminance
            .pixels
            .iter()
            .all(|p| p[1].is_finite() && p[1] > 0.0)
    );
    assert!(
        img.luminance
            .pixels
            .iter()
            .all(|p| p.iter().all(|c| c.is_finite()))
    );
    // The floor beside the slab against the ray cast summed over all 4,096 lights: at 1.2 m
    // (past where the slab's top edge hides the floor from the camera, 0.5 · 3 / 2.25 = 0.67 m)
    // the slab hides some of the light, at 3 m almost none.
    let tris = triangles(&scene.mesh);
    let row = h / 2;
    for (x, shaded) in [(1.2, true), (3.0, false)] {
        let i = (0..w)
            .min_by(|&a, &b| {
                let d = |i| (floor_point(&scene.desc.camera, i, row, w, h)[0] - x).abs();
                d(a).total_cmp(&d(b))
            })
            .unwrap();
        let p = floor_point(&scene.desc.camera, i, row, w, h);
        let (mut lit, mut free) = (0.0, 0.0);
        for l in &scene.lights {
            let to = DVec3::from(l.position) - p;
            let e = l.candela_scale * to.y / to.length() / to.length_squared();
            free += e;
            if !occluded(&tris, p, DVec3::Y, DVec3::from(l.position)) {
                lit += e;
            }
        }
        let gpu_lux = f64::from(img.illuminance.get(i, row)[1]);
        assert!(
            rel(gpu_lux, lit) < 0.03,
            "x = {:.2}: {gpu_lux} lx, ray cast {lit} lx (unshadowed {free})",
            p[0]
        );
        assert_eq!(
            lit < 0.95 * free,
            shaded,
            "x = {:.2}: {lit} of {free}",
            p[0]
        );
    }
}
