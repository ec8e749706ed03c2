//! Luminaires with a luminous opening in `gonio calc`: the penumbra a linear luminaire throws
//! over a straight edge against similar triangles, and a file stating no opening (or a light
//! made a point) giving exactly the point source's numbers.

use gonio_scene::MemoryAssets;
use gonio_testkit::{lambertian_ies, quad_obj};

use crate::run;

/// A floor, a plate at `edge_h` over x < 0 (its edge along z at x = 0) when `plate`, and the
/// light `ies` at height 2 m over the origin with its length along x; a line of points along x
/// on the floor, 5 mm apart.
fn edge_scene(plate: bool, light_extra: &str) -> String {
    let plate = if plate {
        "[[model]]\npath = \"plate.obj\"\n"
    } else {
        ""
    };
    format!(
        "[camera]\nposition = [0.0, 1.0, 3.0]\nlook_at = [0.0, 0.0, 0.0]\n\
         [[model]]\npath = \"floor.obj\"\n{plate}\
         [[light]]\nname = \"strip\"\nies = \"strip.ies\"\nposition = [0.0, 2.0, 0.0]\n\
         aim = [0.0, -1.0, 0.0]\norient = [1.0, 0.0, 0.0]\n{light_extra}\n\
         [[grid]]\nname = \"line\"\nheight = 0.0\nmin = [-0.6, -0.0025]\nmax = [0.6, 0.0025]\n\
         spacing = 0.005\n"
    )
}

fn edge_assets(ies: &str) -> MemoryAssets {
    let mut assets = MemoryAssets::new();
    assets
        .insert(
            "floor.obj",
            quad_obj([-10.0, 0.0, 10.0], [20.0, 0.0, 0.0], [0.0, 0.0, -20.0]),
        )
        // Facing up or down does not matter: surfaces are two-sided.
        .insert(
            "plate.obj",
            quad_obj([-3.0, EDGE_H, 3.0], [3.0, 0.0, 0.0], [0.0, 0.0, -6.0]),
        )
        .insert("strip.ies", ies.to_string());
    assets
}

/// The plate's height, metres.
const EDGE_H: f64 = 0.75;

#[test]
fn a_linear_luminaire_over_an_edge_throws_the_penumbra_similar_triangles_give() {
    // A 1.2 m × 0.05 m strip at H = 2 m over an edge at h = 0.75 m: the ray from the floor
    // point x through the edge (0, h) meets the strip's plane at x_s = −x (H − h) / h, so the
    // floor sees all of the strip from x = L/2 · h / (H − h) on and none of it up to minus
    // that: the penumbra is L · h / (H − h) = 1.2 · 0.75 / 1.25 = 0.72 m wide.
    let (length, h, big_h) = (1.2, EDGE_H, 2.0);
    let want = length * h / (big_h - h);
    let assets = edge_assets(&lambertian_ies(0.05, length, 0.0));
    let (_, _, shadowed) = run(&edge_scene(true, ""), &assets);
    let (_, _, open) = run(&edge_scene(false, ""), &assets);
    let (e, e0) = (&shadowed[0], &open[0]);
    assert_eq!(e.points.len(), 240);
    let lit: Vec<(f64, f64)> = e
        .points
        .iter()
        .zip(e.lux.iter().zip(&e0.lux))
        .map(|(p, (a, b))| (p[0], a / b))
        .collect();
    // The fraction of the open value rises from 0 to 1 across the penumbra, never back.
    for w in lit.windows(2) {
        assert!(w[1].1 >= w[0].1 - 1e-9, "{w:?}");
    }
    let first = |f: f64| lit.iter().find(|(_, r)| *r > f).map(|(x, _)| *x).unwrap();
    let (start, end) = (first(1e-3), first(1.0 - 1e-3));
    let width = end - start;
    assert!(
        (width - want).abs() < 0.01,
        "penumbra {start:.4} … {end:.4} m: {width:.4} m wide, similar triangles {want:.4} m"
    );
    // And it lies where the triangles put it, centred under the edge.
    assert!(
        (start + want / 2.0).abs() < 0.01 && (end - want / 2.0).abs() < 0.01,
        "{start} … {end}"
    );
    // The same strip as a point: a hard edge, dark to lit from one point to the next.
    let (_, _, point) = run(&edge_scene(true, "size = \"point\""), &assets);
    let half = point[0]
        .lux
        .iter()
        .zip(&e0.lux)
        .filter(|(a, b)| **a > 1e-3 * **b && **a < (1.0 - 1e-3) * **b)
        .count();
    assert_eq!(half, 0, "a point source has no penumbra");
}

#[test]
fn a_file_with_no_opening_and_a_light_made_a_point_give_exactly_the_point_source() {
    // The same Lambertian distribution: stating no opening, stating a 1.2 m strip, and
    // stating the strip with size = "point".
    let none = edge_assets(&lambertian_ies(0.0, 0.0, 0.0));
    let strip = edge_assets(&lambertian_ies(0.05, 1.2, 0.0));
    let (_, _, a) = run(&edge_scene(true, ""), &none);
    let (_, _, b) = run(&edge_scene(true, "size = \"point\""), &strip);
    let (_, _, c) = run(&edge_scene(true, ""), &strip);
    assert_eq!(a[0].lux, b[0].lux, "bit for bit");
    // By hand for the point: at x = 0.5 m (lit), E = I0 cos θ · cos ε / d² = I0 · H² / d⁴.
    let k = a[0]
        .points
        .iter()
        .position(|p| (p[0] - 0.5025).abs() < 1e-9)
        .unwrap();
    let d2 = 0.5025f64 * 0.5025 + 4.0;
    let by_hand = 1000.0 * 4.0 / (d2 * d2);
    assert!(
        (a[0].lux[k] - by_hand).abs() < 5e-3 * by_hand,
        "{} vs {by_hand}",
        a[0].lux[k]
    );
    // The strip itself, 2 m away (within five sizes), differs: it is no point there.
    assert!(
        a[0].lux
            .iter()
            .zip(&c[0].lux)
            .any(|(p, s)| (p - s).abs() > 1e-2 * p)
    );
}
