//! One ray against one triangle, double-sided, in f64: the test every ray of gonio makes.
//!
//! It lives in the scene crate so that the scene itself can cast the few rays it needs (lifting
//! an `[[array]]` onto the ceiling, brute force over the mesh) and `gonio-raycast` the many
//! (shadow rays through its BVH) with the same arithmetic. Double-sided because a wall blocks
//! light from either side, and a ceiling is met from below whichever way its normals point.

use glam::DVec3;

use crate::mesh::Mesh;

/// Where a ray from `o` along `dir` meets the triangle with corner `a` and edges `e1`, `e2`
/// (Möller–Trumbore): the distance in units of `dir`'s length, the barycentric coordinates
/// (u along `e1`, v along `e2`) and whether the ray arrives at the front (the side `e1 × e2`
/// faces). `None` when it misses or runs in the triangle's plane. The distance may be negative
/// (behind `o`): callers keep the range they want.
#[inline]
pub fn ray_triangle(
    o: DVec3,
    dir: DVec3,
    a: DVec3,
    e1: DVec3,
    e2: DVec3,
) -> Option<(f64, f64, f64, bool)> {
    let p = dir.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-14 {
        return None;
    }
    let inv = 1.0 / det;
    let s = o - a;
    let u = s.dot(p) * inv;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let v = dir.dot(q) * inv;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    // det = −dir · (e1 × e2): positive when the ray runs against the front normal.
    Some((e2.dot(q) * inv, u, v, det > 0.0))
}

/// The distance from `o` along the unit `dir` to the first triangle of `mesh` it meets (either
/// side, distance > 0), testing every triangle: for the scene's own few rays (hundreds), where
/// building a BVH would cost more than it saves.
pub fn first_hit(mesh: &Mesh, o: DVec3, dir: DVec3) -> Option<f64> {
    let at = |i: u32| DVec3::from(mesh.vertices[i as usize].position.map(f64::from));
    mesh.indices
        .chunks_exact(3)
        .filter_map(|t| {
            let a = at(t[0]);
            ray_triangle(o, dir, a, at(t[1]) - a, at(t[2]) - a).map(|(d, ..)| d)
        })
        .filter(|&d| d > 0.0)
        .min_by(f64::total_cmp)
}
