//! Exact occlusion: shadow rays against every triangle of the scene, through a BVH.
//!
//! The `bvh` crate only narrows the candidates (triangles whose padded boxes the ray crosses);
//! the hit test itself is our own double-sided Möller–Trumbore in f64, because the crate's
//! culls back faces and a wall blocks light from either side.

use bvh::aabb::{Aabb, Bounded};
use bvh::bounding_hierarchy::BHShape;
use bvh::bvh::Bvh;
use bvh::ray::Ray;
use glam::DVec3;
use gonio_render::Mesh;
use nalgebra::{Point3, Vector3};

/// How far the boxes are grown, metres: an axis-aligned triangle has a flat box, which an f32
/// slab test could miss by rounding.
const PAD: f32 = 1e-4;

struct Triangle {
    a: DVec3,
    b: DVec3,
    c: DVec3,
    node: usize,
}

impl Bounded<f32, 3> for Triangle {
    fn aabb(&self) -> Aabb<f32, 3> {
        let lo = self.a.min(self.b).min(self.c).as_vec3() - PAD;
        let hi = self.a.max(self.b).max(self.c).as_vec3() + PAD;
        Aabb::with_bounds(Point3::new(lo.x, lo.y, lo.z), Point3::new(hi.x, hi.y, hi.z))
    }
}

impl BHShape<f32, 3> for Triangle {
    fn set_bh_node_index(&mut self, index: usize) {
        self.node = index;
    }
    fn bh_node_index(&self) -> usize {
        self.node
    }
}

impl Triangle {
    /// The distance along `dir` (unit) from `o` at which the ray meets the triangle, from
    /// either side; `None` when it misses or runs in the triangle's plane.
    fn hit(&self, o: DVec3, dir: DVec3) -> Option<f64> {
        let (e1, e2) = (self.b - self.a, self.c - self.a);
        let p = dir.cross(e2);
        let det = e1.dot(p);
        if det.abs() < 1e-14 {
            return None;
        }
        let inv = 1.0 / det;
        let s = o - self.a;
        let u = s.dot(p) * inv;
        if !(0.0..=1.0).contains(&u) {
            return None;
        }
        let q = s.cross(e1);
        let v = dir.dot(q) * inv;
        if v < 0.0 || u + v > 1.0 {
            return None;
        }
        Some(e2.dot(q) * inv)
    }
}

/// Every triangle of a scene, ready for shadow rays.
pub struct Occluder {
    triangles: Vec<Triangle>,
    bvh: Option<Bvh<f32, 3>>,
}

impl Occluder {
    /// Builds the BVH over the mesh's triangles (an empty mesh occludes nothing).
    pub fn new(mesh: &Mesh) -> Occluder {
        let vertex = |i: u32| DVec3::from(mesh.vertices[i as usize].position.map(f64::from));
        let mut triangles: Vec<Triangle> = mesh
            .indices
            .chunks_exact(3)
            .map(|t| Triangle {
                a: vertex(t[0]),
                b: vertex(t[1]),
                c: vertex(t[2]),
                node: 0,
            })
            .collect();
        let bvh = (!triangles.is_empty()).then(|| Bvh::build(&mut triangles));
        Occluder { triangles, bvh }
    }

    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    /// Whether any triangle lies on the open segment from `from` to `to`, leaving out the last
    /// `end_gap` metres before `to` (a luminaire sits on or in its own ceiling or housing).
    pub fn blocked(&self, from: DVec3, to: DVec3, end_gap: f64) -> bool {
        let Some(bvh) = &self.bvh else {
            return false;
        };
        let d = to - from;
        let len = d.length();
        if len <= end_gap {
            return false;
        }
        let dir = d / len;
        let (o, r) = (from.as_vec3(), dir.as_vec3());
        let ray = Ray::new(Point3::new(o.x, o.y, o.z), Vector3::new(r.x, r.y, r.z));
        let far = len - end_gap;
        bvh.traverse_iterator(&ray, &self.triangles)
            .any(|t| t.hit(from, dir).is_some_and(|s| s > 0.0 && s < far))
    }
}
