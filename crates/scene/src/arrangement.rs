//! Where the members of an `[[array]]` stand: the pure geometry of the three arrangements, and
//! lifting a member onto the ceiling above it.
//!
//! Member k (from 0) is the light named `NAME-(k+1)`. The rules, also in the scene-file guide:
//!
//! - **field**: `rows` along z, `columns` along x over the rectangle `min`..`max` (x, z), each
//!   member at the centre of its cell (half a spacing from the edges); member k is row
//!   r = k / columns (from `min`'s z), column c = k mod columns (from `min`'s x).
//! - **line**: `count` members evenly spaced from `from` to `to`, both ends included; a count of
//!   1 stands at the midpoint.
//! - **circle**: member k at the angle 2πk / `count` from +x toward +z around `centre` (x, z),
//!   `radius` from it: member 1 on the +x side.
//!
//! [`ceiling_above`] finds the surface a `height = "ceiling"` member is lifted onto.

use glam::DVec3;

use crate::mesh::Mesh;
use crate::ray::first_hit;

/// The cell centres (x, z) of a field of `rows` × `columns` over `min`..`max`, row by row.
pub fn field(rows: usize, columns: usize, min: [f64; 2], max: [f64; 2]) -> Vec<[f64; 2]> {
    let dx = (max[0] - min[0]) / columns as f64;
    let dz = (max[1] - min[1]) / rows as f64;
    (0..rows)
        .flat_map(|r| {
            (0..columns).map(move |c| {
                [
                    min[0] + (c as f64 + 0.5) * dx,
                    min[1] + (r as f64 + 0.5) * dz,
                ]
            })
        })
        .collect()
}

/// `count` points evenly spaced from `from` to `to`, both included; the midpoint for 1.
pub fn line(from: [f64; 3], to: [f64; 3], count: usize) -> Vec<[f64; 3]> {
    let (a, b) = (DVec3::from(from), DVec3::from(to));
    if count == 1 {
        return vec![((a + b) * 0.5).into()];
    }
    let last = (count - 1) as f64;
    (0..count)
        .map(|k| a.lerp(b, k as f64 / last).into())
        .collect()
}

/// `count` points (x, z) on the circle of `radius` around `centre`, member k at the angle
/// 2πk / count from +x toward +z.
pub fn circle(centre: [f64; 2], radius: f64, count: usize) -> Vec<[f64; 2]> {
    (0..count)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / count as f64;
            let (s, c) = a.sin_cos();
            [centre[0] + radius * c, centre[1] + radius * s]
        })
        .collect()
}

/// How far above the lowest point of the mesh a ceiling search starts by default, metres: above
/// desks, tables and sofas (whose tops a ray from lower down would meet first), below any
/// ceiling a room has.
pub const DEFAULT_SEARCH_ABOVE_FLOOR: f64 = 2.0;

/// The height (y) of the first surface of `mesh` straight above (x, z), searching upward from
/// `from_y`; either side of a triangle counts. `None` when nothing is above.
pub fn ceiling_above(mesh: &Mesh, x: f64, z: f64, from_y: f64) -> Option<f64> {
    first_hit(mesh, DVec3::new(x, from_y, z), DVec3::Y).map(|d| from_y + d)
}

/// Where a ceiling search starts by default: [`DEFAULT_SEARCH_ABOVE_FLOOR`] above the lowest
/// point of `mesh` (`None` for an empty mesh).
pub fn default_search_from(mesh: &Mesh) -> Option<f64> {
    mesh.bounds()
        .map(|(lo, _)| f64::from(lo[1]) + DEFAULT_SEARCH_ABOVE_FLOOR)
}
