//! Clustered light lists on the GPU: a culled frame's illuminance equals the unculled one's
//! (threshold 0: every fragment shades every light) within the threshold everywhere, on a
//! floor of 64 downlights seen at a grazing angle and on the living room; a light outside
//! the view that lights the visible floor keeps lighting it, by the hand value E = I cos ε / d²;
//! and cuts through the light tree (tolerance 2 %) are within 2 % + 0.1 lx of the exact frame
//! at every pixel, on the office floor and on a floor of 2,048 downlights, at three views.

use crate::common::{self, floor_point, rel};
use gonio_render::gpu::clusters::{CLUSTER_COUNT, CUT_SHARE};
use gonio_render::*;
use std::path::Path;

/// 160 × 90, fixed exposure.
fn out() -> OutputSettings {
    OutputSettings {
        width: 160,
        height: 90,
        exposure: Exposure::Ev100(0.0),
        tone_curve: ToneCurve::Aces,
        false_colour: None,
    }
}

/// Renders `scene` with clustering at the scene's threshold and with it off; returns the lux
/// of both and the stats of the culled frame.
fn culled_and_unculled(scene: &Scene) -> (HdrImage, HdrImage, ClusterStats) {
    let r = common::renderer();
    let mut gpu = r.upload(scene, scene.desc.render.ldt_size).unwrap();
    let frame = FrameSettings::from_desc(&scene.desc);
    let culled = r.render_image(&gpu, &frame, &out()).unwrap().illuminance;
    let stats = gpu.cluster_stats();
    gpu.set_cull_lux(&r, 0.0).unwrap();
    let all = r.render_image(&gpu, &frame, &out()).unwrap().illuminance;
    assert!(
        !gpu.cluster_stats().enabled,
        "threshold 0 is clustering off"
    );
    (culled, all, stats)
}

/// Asserts that `culled` is within `lux` (plus the half-float rounding of both, 2⁻¹¹ of each
/// value) of `all` at every pixel and channel; returns the largest difference.
#[track_caller]
fn assert_within(culled: &HdrImage, all: &HdrImage, lux: f64) -> f64 {
    let mut worst = 0.0f64;
    for (k, (c, a)) in culled.pixels.iter().zip(&all.pixels).enumerate() {
        for ch in 0..3 {
            let (c, a) = (f64::from(c[ch]), f64::from(a[ch]));
            let diff = (c - a).abs();
            worst = worst.max(diff);
            let allowed = lux + (c.abs() + a.abs()) / 2048.0;
            assert!(
                diff <= allowed,
                "pixel ({}, {}) channel {ch}: culled {c} lx, unculled {a} lx",
                k as u32 % culled.width,
                k as u32 / culled.width
            );
        }
    }
    worst
}

/// A 20 m floor under 64 downlights 3 m up on a 2.5 m grid, seen from 1.5 m at its edge: a
/// 200 cd spot to 35° with a 2 cd glow out to 90°, so each light matters under itself and
/// its glow, faint but everywhere, is what the threshold must account for.
fn downlight_floor() -> Scene {
    let ldt = common::bake(256, 1.0, |theta, _| {
        if theta < 35f64.to_radians() {
            1.0
        } else if theta < 90f64.to_radians() {
            0.01
        } else {
            0.0
        }
    });
    let lights = (0..64)
        .map(|k| {
            let (i, j) = (f64::from(k % 8), f64::from(k / 8));
            common::downlight(
                &format!("d{k}"),
                [-8.75 + 2.5 * i, 3.0, -8.75 + 2.5 * j],
                200.0,
            )
        })
        .collect();
    let camera = Camera {
        position: [0.0, 1.5, 12.0],
        look_at: [0.0, 0.0, -5.0],
        up: [0.0, 1.0, 0.0],
        fov_y: 60f64.to_radians(),
    };
    let mut scene = common::scene(common::floor(), vec![ldt], lights, camera, 160);
    scene.desc.render.ldt_size = 256;
    scene.desc.render.shadows = false;
    // Lists exact to the threshold: the light tree is tested on the office floor below.
    scene.desc.render.tolerance = 0.0;
    scene
}

#[test]
fn a_grid_of_64_downlights_culled_equals_unculled_within_the_threshold() {
    let scene = downlight_floor();
    assert_eq!(scene.desc.render.cull_lux, DEFAULT_CULL_LUX);
    let (culled, all, stats) = culled_and_unculled(&scene);
    let worst = assert_within(&culled, &all, DEFAULT_CULL_LUX);
    // The frame is lit (the spots give 200 / 9 = 22 lx under each light) and the lists cull:
    // a cluster lists far fewer than the 64 lights on average.
    let brightest = all.pixels.iter().map(|p| p[1]).fold(0.0f32, f32::max);
    assert!(brightest > 20.0, "{brightest} lx");
    assert!(stats.enabled && stats.overflowed == 0, "{stats:?}");
    assert!(!stats.every_light, "the frame reads its lists: {stats:?}");
    let mean = (stats.indices + 64 * stats.dense) as f64 / CLUSTER_COUNT as f64;
    assert!(mean < 16.0, "{mean} lights per cluster");
    // Each glow alone is below the threshold from 4.5 m on, but together they add about
    // 0.8 lx on the floor: lists that dropped each light for itself would be caught above.
    assert!(worst < DEFAULT_CULL_LUX, "{worst} lx");
    // And the frame did read them: they left faint lights out somewhere (a frame drawn with
    // the list-free pipeline would equal the unculled one exactly).
    assert!(
        worst > 0.0,
        "culled equals unculled exactly: no list was read"
    );
}

#[test]
fn the_living_room_culled_at_2_lx_equals_unculled_within_it() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/scenes/living-room");
    let file = dir.join("living-room.toml");
    let text = std::fs::read_to_string(&file).unwrap();
    let root = dir.clone();
    let assets = move |p: &Path| std::fs::read(root.join(p));
    let mut scene = Scene::load(&text, &file.display().to_string(), &assets).unwrap();
    // At the default 0.1 lx every downlight reaches nearly every cluster of the room, so the
    // clusters take the every-light path and culled equals unculled whatever the lists hold: no
    // test. At 2 lx the lists are sparse (each cluster keeps under 7 of the 8 lights), and the
    // guarantee is the same.
    scene.desc.render.cull_lux = 2.0;
    scene.desc.render.tolerance = 0.0;
    let (culled, all, stats) = culled_and_unculled(&scene);
    assert!(stats.enabled, "{stats:?}");
    assert!(stats.indices > 0 && stats.max_lights < 7, "{stats:?}");
    assert!(!stats.every_light, "the frame reads its lists: {stats:?}");
    let brightest = all.pixels.iter().map(|p| p[1]).fold(0.0f32, f32::max);
    assert!(brightest > 50.0, "{brightest} lx");
    let worst = assert_within(&culled, &all, 2.0);
    assert!(worst > 0.0, "lights were left out somewhere");
}

#[test]
fn a_light_outside_the_view_that_lights_the_visible_floor_is_kept() {
    // The camera 5 m up looks straight down at the floor, 40° high: it sees x within ±3.2 m.
    // The light, 100 cd in every direction (no LDT), is 1 m up at x = 6 m, outside the view
    // and far from the frustum's axis; its light reaches the whole visible floor.
    let camera = common::top_camera(5.0, 40.0);
    let light = Light {
        ldt: None,
        ..common::downlight("beside", [6.0, 1.0, 0.0], 100.0)
    };
    let mut scene = common::scene(common::floor(), vec![], vec![light], camera, 160);
    scene.desc.render.shadows = false;
    scene.desc.render.tolerance = 0.0;
    let (w, h) = (160, 90);
    let aspect = f64::from(w) / f64::from(h);
    assert!(
        6.0 > 4.0 * 20f64.to_radians().tan() * aspect,
        "outside the view at its height"
    );
    let (culled, all, stats) = culled_and_unculled(&scene);
    assert!(stats.enabled, "{stats:?}");
    assert_within(&culled, &all, DEFAULT_CULL_LUX);
    // Against the hand value at a few pixels: E = I cos ε / d².
    let p = glam::DVec3::new(6.0, 1.0, 0.0);
    for (i, j) in [(80, 45), (0, 0), (159, 89), (20, 70)] {
        let q = floor_point(&camera, i, j, w, h);
        let to = p - q;
        let want = 100.0 * (to.y / to.length()) / to.length_squared();
        let got = f64::from(culled.get(i, j)[1]);
        assert!(
            rel(got, want) < 2e-3,
            "pixel ({i}, {j}): {got} lx culled, {want} lx by hand"
        );
    }
}

#[test]
fn lists_made_for_a_view_are_reused_after_a_frame_in_another_mode() {
    // The benchmarks alternate point and physical shading on one view: the lists of each mode
    // are uploaded again, not made again, and draw the same frame.
    let scene = downlight_floor();
    let r = common::renderer();
    let gpu = r.upload(&scene, scene.desc.render.ldt_size).unwrap();
    let physical = FrameSettings::from_desc(&scene.desc);
    let point = FrameSettings {
        shading: Shading::Point,
        ..physical
    };
    let first = r.render_image(&gpu, &physical, &out()).unwrap().illuminance;
    assert!(gpu.cluster_stats().assign_ms > 0.0, "made");
    let p = r.render_image(&gpu, &point, &out()).unwrap().illuminance;
    assert!(
        gpu.cluster_stats().assign_ms > 0.0,
        "made for point shading"
    );
    let again = r.render_image(&gpu, &physical, &out()).unwrap().illuminance;
    assert_eq!(gpu.cluster_stats().assign_ms, 0.0, "reused");
    assert_eq!(first.pixels, again.pixels);
    // Point shading ignores the spot's shape: more light everywhere off the axes.
    let sum = |img: &HdrImage| img.pixels.iter().map(|p| f64::from(p[1])).sum::<f64>();
    assert!(sum(&p) > 2.0 * sum(&first));
}

/// The committed office floor (40 m × 25 m, 380 downlights and 20 wall-washers dimmed to
/// 0.25, aimed at the two long walls: three kinds of light in the tree).
fn office() -> Scene {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/scenes/office");
    let file = dir.join("office.toml");
    let text = std::fs::read_to_string(&file).unwrap();
    let root = dir.clone();
    let assets = move |p: &Path| std::fs::read(root.join(p));
    Scene::load(&text, &file.display().to_string(), &assets).unwrap()
}

/// Views of a floor of `scene`'s extent: its own camera, one across the floor from a corner
/// at eye height, and one from above looking down at the middle.
fn views(scene: &Scene) -> Vec<Camera> {
    let own = scene.desc.camera;
    vec![
        own,
        Camera {
            position: [18.0, 1.6, -11.0],
            look_at: [-5.0, 0.8, 5.0],
            ..own
        },
        Camera {
            position: [2.0, 2.8, 3.0],
            look_at: [0.0, 0.0, -1.0],
            ..own
        },
    ]
}

/// At each of `views`: renders `scene` at its tolerance f, each cluster taking its cut where
/// it holds at most `share` of its exact list's entries (∞: every cut), and exactly
/// (`cull_lux` 0, every light at every pixel), and asserts every pixel and channel of the lux within f × the exact
/// value + `cull_lux` (plus the half-float rounding of both). Returns the largest share of
/// that allowance used and the stats of the cut frames.
#[track_caller]
fn assert_cut_within_tolerance(
    scene: &Scene,
    views: &[Camera],
    share: f64,
) -> (f64, Vec<ClusterStats>) {
    let r = common::renderer();
    let mut gpu = r.upload(scene, scene.desc.render.ldt_size).unwrap();
    gpu.set_cut_share(&r, share).unwrap();
    let f = scene.desc.render.tolerance;
    let cull = scene.desc.render.cull_lux;
    assert!(f > 0.0 && cull > 0.0);
    let mut share = 0.0f64;
    let mut stats = Vec::new();
    for (v, camera) in views.iter().enumerate() {
        let frame = FrameSettings {
            camera: *camera,
            ..FrameSettings::from_desc(&scene.desc)
        };
        gpu.set_cull_lux(&r, cull).unwrap();
        let cut = r.render_image(&gpu, &frame, &out()).unwrap().illuminance;
        stats.push(gpu.cluster_stats());
        gpu.set_cull_lux(&r, 0.0).unwrap();
        let all = r.render_image(&gpu, &frame, &out()).unwrap().illuminance;
        let mut lit = 0;
        for (k, (c, a)) in cut.pixels.iter().zip(&all.pixels).enumerate() {
            lit += usize::from(a[1] > 1.0);
            for ch in 0..3 {
                let (c, a) = (f64::from(c[ch]), f64::from(a[ch]));
                let allowed = cull + f * a + (c.abs() + a.abs()) / 2048.0;
                share = share.max((c - a).abs() / allowed);
                assert!(
                    (c - a).abs() <= allowed,
                    "view {v}, pixel ({}, {}) channel {ch}: cut {c} lx, exact {a} lx",
                    k as u32 % cut.width,
                    k as u32 / cut.width
                );
            }
        }
        assert!(lit > cut.pixels.len() / 3, "view {v}: {lit} lit pixels");
    }
    (share, stats)
}

#[test]
fn the_office_floor_cut_through_the_light_tree_is_within_2_percent_plus_cull_lux_at_three_views() {
    let mut scene = office();
    assert_eq!(scene.desc.render.tolerance, DEFAULT_TOLERANCE);
    assert_eq!(DEFAULT_TOLERANCE, 0.02, "the issue's decision");
    // Shadows on, the representatives' maps standing for their nodes (small maps: the test
    // is about the lights, not the maps' detail).
    scene.desc.render.shadows = true;
    scene.desc.render.shadow_map_size = 64;
    let n = scene.lights.len();
    // Every cut taken: the cuts themselves keep the promise.
    let (share, stats) = assert_cut_within_tolerance(&scene, &views(&scene), f64::INFINITY);
    // The cuts merge: a cluster shades fewer entries than the 400 lights.
    for s in &stats {
        assert!(s.enabled && s.tolerance == 0.02, "{s:?}");
        assert!(s.mean_lights < 0.9 * n as f64, "{s:?}");
    }
    // A view whose cuts save next to nothing is drawn without them (ClusterStats::
    // every_light), exactly; the others read them.
    assert!(
        stats.iter().any(|s| !s.every_light),
        "no view reads its cuts: {stats:?}"
    );
    // The bounds are a cluster's (nearest distance, cos ε ≤ 1, visibility ≤ 1), so the real
    // error is a small share of what they allow; but the merging is seen, beyond the
    // half-float rounding, somewhere.
    assert!(
        share > 0.01,
        "nothing merged: {share} of the tolerance at most"
    );
    // With the default rule (a cut only where it holds at most half the exact list) the
    // picture keeps it too, and fewer clusters shade cuts.
    let (_, chosen) = assert_cut_within_tolerance(&scene, &views(&scene), CUT_SHARE);
    for (c, s) in chosen.iter().zip(&stats) {
        assert!(c.cuts < s.cuts, "{c:?} against {s:?}");
    }
}

/// A floor of the office's extent under `n` copies of its downlight on a grid 2.98 m up.
fn grid_floor(n: usize) -> Scene {
    let mut scene = office();
    let template = scene.lights[0].clone();
    let (cols, rows) = (64, n / 64);
    scene.lights = (0..n)
        .map(|k| Light {
            name: format!("grid-{k}"),
            position: [
                -19.7 + 39.4 * ((k % cols) as f64 + 0.5) / cols as f64,
                2.98,
                -12.2 + 24.4 * ((k / cols) as f64 + 0.5) / rows as f64,
            ],
            ..template.clone()
        })
        .collect();
    scene
}

#[test]
fn a_floor_of_2048_downlights_cut_through_the_light_tree_is_within_2_percent_plus_cull_lux() {
    let mut scene = grid_floor(2048);
    // Without shadows: 2,048 shadow atlases are another test's (and the benchmark's) work.
    scene.desc.render.shadows = false;
    let (share, stats) = assert_cut_within_tolerance(&scene, &views(&scene), f64::INFINITY);
    for s in &stats {
        assert!(s.enabled && s.mean_lights < 0.9 * 2048.0, "{s:?}");
        assert!(!s.every_light, "the frame reads its cuts: {s:?}");
    }
    assert!(
        share > 0.01,
        "nothing merged: {share} of the tolerance at most"
    );
}

#[test]
fn the_old_relative_key_is_gone_and_a_tolerance_out_of_range_is_refused() {
    let scene = downlight_floor();
    let r = common::renderer();
    let mut gpu = r.upload(&scene, scene.desc.render.ldt_size).unwrap();
    assert_eq!(gpu.tolerance(), 0.0);
    assert!(gpu.set_tolerance(&r, 0.5).is_err(), "0.5 is out of range");
    assert!(gpu.set_tolerance(&r, 0.02).is_ok());
    assert_eq!(gpu.tolerance(), 0.02);
}
