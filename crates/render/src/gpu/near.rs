//! Which triangles lie near a luminous opening: the forward pass draws those with the area
//! sources' shader (`AREA` = 1, `shaders/area.wgsl`) and every other triangle with the point
//! shader, so the area code costs only the pixels that can need it.
//!
//! Why a split of the geometry and not a branch: lavapipe runs every branch and one pass of
//! every loop of a fragment shader for every SIMD group, taken or not, so the area code in the
//! shader of a whole scene costs every pixel (the living room lit through its downlights' 0.12 m
//! discs took 1.43× the point frame so). A triangle is near when its bounding box comes within
//! five sizes of an opening's centre, the distance at which the shader itself begins to treat
//! the light as an area source (`area_near`): a fragment of a far triangle could never take
//! the area path, so drawing it with the point shader changes nothing in the picture.
//!
//! The index buffer holds the far triangles first and the near ones after them, each group in
//! the mesh's own order; a scene without an opening keeps the mesh's order exactly.

use super::lights::ResolvedLight;
use glam::Vec3;

/// The triangles' boxes and the mesh's own index order, kept to split again when lights move.
pub(crate) struct NearSplit {
    /// Per triangle its box (min, max corner).
    boxes: Vec<[Vec3; 2]>,
    /// The mesh's indices, three per triangle.
    indices: Vec<u32>,
}

/// The index order to draw and how many triangles at its end are near an opening.
#[derive(Debug, PartialEq)]
pub(crate) struct Split {
    pub indices: Vec<u32>,
    pub near_triangles: u32,
}

/// An opening's near field: centre and the radius (five sizes) within which the shader shades
/// the light as an area source.
struct Field {
    centre: Vec3,
    radius2: f32,
}

impl NearSplit {
    /// The boxes of the triangles of `indices` over `positions` (a corner past the end of
    /// `positions` counts as the origin, as the shader's bounds checks would read zeros).
    pub fn new(positions: &[[f32; 3]], indices: &[u32]) -> NearSplit {
        let boxes = indices
            .chunks_exact(3)
            .map(|t| {
                let p = [t[0], t[1], t[2]]
                    .map(|i| positions.get(i as usize).map_or(Vec3::ZERO, |&p| p.into()));
                [p[0].min(p[1]).min(p[2]), p[0].max(p[1]).max(p[2])]
            })
            .collect();
        NearSplit {
            boxes,
            indices: indices.to_vec(),
        }
    }

    /// The mesh's own order of the indices: the draw order while no opening is near anything.
    pub fn mesh_order(&self) -> &[u32] {
        &self.indices
    }

    /// The draw order for `lights`: far triangles, then those within five sizes of an opening
    /// of a light that is on. `None` when no light that is on has an opening: the mesh's
    /// order then ([`NearSplit::mesh_order`]), and no near triangle.
    pub fn split(&self, lights: &[ResolvedLight]) -> Option<Split> {
        let mut fields: Vec<Field> = lights
            .iter()
            .filter(|l| l.enabled == 1 && l.opening[3] > 0.0)
            .map(|l| {
                // A hair beyond the shader's reach: a fragment's interpolated position may
                // lie a rounding step outside its triangle's box.
                let r = 5.0 * l.opening[3] * (1.0 + 1e-4) + 1e-5;
                Field {
                    centre: Vec3::from(l.position),
                    radius2: r * r,
                }
            })
            .collect();
        if fields.is_empty() {
            return None;
        }
        // Sorted along x, so each box tests only the fields whose x range can reach it.
        fields.sort_by(|a, b| a.centre.x.total_cmp(&b.centre.x));
        let reach = fields
            .iter()
            .map(|f| f.radius2.sqrt())
            .fold(0.0f32, f32::max);
        let near: Vec<bool> = self
            .boxes
            .iter()
            .map(|&[lo, hi]| {
                let first = fields.partition_point(|f| f.centre.x < lo.x - reach);
                fields[first..]
                    .iter()
                    .take_while(|f| f.centre.x <= hi.x + reach)
                    .any(|f| {
                        let gap = (lo - f.centre).max(f.centre - hi).max(Vec3::ZERO);
                        gap.length_squared() < f.radius2
                    })
            })
            .collect();
        let triangles = self.indices.chunks_exact(3).zip(&near);
        let mut indices = Vec::with_capacity(self.indices.len());
        for want in [false, true] {
            for (t, _) in triangles.clone().filter(|&(_, &n)| n == want) {
                indices.extend_from_slice(t);
            }
        }
        Some(Split {
            indices,
            near_triangles: near.iter().filter(|&&n| n).count() as u32,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn light(position: [f32; 3], size: f32) -> ResolvedLight {
        ResolvedLight {
            position,
            layer: -1,
            aim: [0.0, 0.0, -1.0],
            enabled: 1,
            orient: [1.0, 0.0, 0.0],
            cos_reach: -2.0,
            side: [0.0, 1.0, 0.0],
            shadow_slot: -1,
            colour: [1.0; 3],
            _pad2: 0.0,
            opening: [size / 2.0, 0.0, 0.0, size],
        }
    }

    /// Three unit triangles in the plane z = 0, with their lower left corners at x = 0, 10 and
    /// 20.
    fn strip() -> NearSplit {
        let mut positions = Vec::new();
        for x in [0.0, 10.0, 20.0] {
            positions.extend([[x, 0.0, 0.0], [x + 1.0, 0.0, 0.0], [x, 1.0, 0.0]]);
        }
        NearSplit::new(&positions, &(0..9).collect::<Vec<u32>>())
    }

    #[test]
    fn without_an_opening_the_mesh_keeps_its_order_and_nothing_is_near() {
        let near = strip();
        assert_eq!(near.split(&[light([10.0, 0.0, 1.0], 0.0)]), None);
        assert_eq!(near.mesh_order(), (0..9).collect::<Vec<u32>>());
    }

    #[test]
    fn a_triangle_within_five_sizes_of_an_opening_is_drawn_last_and_one_beyond_is_not() {
        // A 0.2 m opening reaches 1 m. 0.9 m above the middle triangle's corner: near.
        let s = strip().split(&[light([10.0, 0.0, 0.9], 0.2)]).unwrap();
        assert_eq!(s.near_triangles, 1);
        assert_eq!(s.indices, vec![0, 1, 2, 6, 7, 8, 3, 4, 5]);
        // 1.1 m above it (and 9 m or more from the others): nothing is near.
        let s = strip().split(&[light([10.0, 0.0, 1.1], 0.2)]).unwrap();
        assert_eq!(s.near_triangles, 0);
        // Beside the box: 0.7 m right of the middle triangle's right corner (x = 11) and
        // 0.7 m above it, √0.98 ≈ 0.99 m < 1 m away from the box.
        let s = strip().split(&[light([11.7, 0.0, 0.7], 0.2)]).unwrap();
        assert_eq!(s.near_triangles, 1);
    }

    #[test]
    fn a_light_that_is_off_brings_no_near_field_and_every_light_on_brings_its_own() {
        let mut off = light([10.0, 0.0, 0.5], 0.2);
        off.enabled = 0;
        assert_eq!(strip().split(&[off]), None);
        // Lights near the first and last triangles, given out of order along x.
        let s = strip()
            .split(&[light([20.0, 0.0, 0.5], 0.2), light([0.0, 0.0, 0.5], 0.2)])
            .unwrap();
        assert_eq!(s.near_triangles, 2);
        assert_eq!(s.indices, vec![3, 4, 5, 0, 1, 2, 6, 7, 8]);
    }
}
