//! The cluster grid of one view: the frustum cut into tiles and exponential depth slices, and
//! each cluster's world box within the scene's, from the view-projection matrix alone.

use glam::{DMat3, DVec3, Mat4};

use super::CLUSTER_DIMS;

/// The cluster grid of one view.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Grid {
    /// The matrix the grid was made from, as the shader gets it.
    pub view_proj: Mat4,
    /// Inverse of the 3 × 3 of rows 0, 1 and 3 (x, y and w without their constant terms).
    inverse: DMat3,
    /// The constant terms of rows 0, 1 and 3.
    constant: DVec3,
    /// Depth where the exponential slices begin (slice 0 is the eye to here).
    pub z1: f64,
    /// Depth of the far end of the last slice.
    pub far: f64,
    /// The scene's box, padded: every fragment lies in it.
    scene: (DVec3, DVec3),
}

impl Grid {
    /// The grid of `view_proj` over the scene box `bounds` (min, max); `None` when the matrix is
    /// not a perspective or nothing of the box is in front of the eye.
    pub fn new(view_proj: Mat4, bounds: (DVec3, DVec3)) -> Option<Grid> {
        let m = view_proj.as_dmat4();
        let (r0, r1, r3) = (m.row(0), m.row(1), m.row(3));
        // An orthographic (or affine) matrix has w = 1 everywhere: no depth to slice.
        if r3.truncate().length() < 1e-9 {
            return None;
        }
        let rows = DMat3::from_cols(r0.truncate(), r1.truncate(), r3.truncate()).transpose();
        let det = rows.determinant();
        if !(det.is_finite() && det.abs() > 1e-12) {
            return None;
        }
        let (lo, hi) = bounds;
        let far = (0..8)
            .map(|k| {
                let c = DVec3::new(
                    if k & 1 == 0 { lo.x } else { hi.x },
                    if k & 2 == 0 { lo.y } else { hi.y },
                    if k & 4 == 0 { lo.z } else { hi.z },
                );
                r3.truncate().dot(c) + r3.w
            })
            .fold(f64::NEG_INFINITY, f64::max);
        if !(far.is_finite() && far > 0.0) {
            return None;
        }
        // A little beyond the box, so its farthest corner is inside the last slice.
        let far = far * 1.001 + 1e-3;
        // Slice 0 ends at 1/200 of the depth range, at least half a metre in (nearer, few
        // fragments fall and thin slices buy nothing), and never past half the range.
        let z1 = (far / 200.0).max(0.5).min(far * 0.5);
        Some(Grid {
            view_proj,
            inverse: rows.inverse(),
            constant: DVec3::new(r0.w, r1.w, r3.w),
            z1,
            far,
            scene: (lo - pad(lo, hi), hi + pad(lo, hi)),
        })
    }

    /// Where the fragments of a cluster can be: its box within the scene's, or `None` when they
    /// do not meet (no geometry there, nothing to light).
    pub fn occupied_box(&self, ix: u32, iy: u32, iz: u32) -> Option<(DVec3, DVec3)> {
        let (lo, hi) = self.cluster_box(ix, iy, iz);
        let (lo, hi) = (lo.max(self.scene.0), hi.min(self.scene.1));
        lo.cmple(hi).all().then_some((lo, hi))
    }

    /// Slices per e-fold of depth past `z1`: slice = 1 + ⌊ln(w / z1) · this⌋.
    pub fn log_scale(&self) -> f64 {
        f64::from(CLUSTER_DIMS[2] - 1) / (self.far / self.z1).ln()
    }

    /// The depth where slice `k` begins (`k` = the slice count: the far end).
    pub fn slice_start(&self, k: u32) -> f64 {
        match k {
            0 => 0.0,
            k => {
                let t = f64::from(k - 1) / f64::from(CLUSTER_DIMS[2] - 1);
                self.z1 * (self.far / self.z1).powf(t)
            }
        }
    }

    /// The world point at normalised device coordinates (x, y) and depth w.
    pub fn point(&self, x: f64, y: f64, w: f64) -> DVec3 {
        let c = self.constant;
        self.inverse * DVec3::new(x * w - c.x, y * w - c.y, w - c.z)
    }

    /// The world box (min, max) of cluster (tile `ix` from the left, `iy` from the bottom,
    /// slice `iz`), padded for the f32 arithmetic of the shader that picks it.
    pub fn cluster_box(&self, ix: u32, iy: u32, iz: u32) -> (DVec3, DVec3) {
        let [nx, ny, _] = CLUSTER_DIMS.map(f64::from);
        let xs = [ix, ix + 1].map(|i| -1.0 + 2.0 * f64::from(i) / nx);
        let ys = [iy, iy + 1].map(|i| -1.0 + 2.0 * f64::from(i) / ny);
        let ws = [self.slice_start(iz), self.slice_start(iz + 1)];
        let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        for x in xs {
            for y in ys {
                for w in ws {
                    let p = self.point(x, y, w);
                    lo = lo.min(p);
                    hi = hi.max(p);
                }
            }
        }
        (lo - pad(lo, hi), hi + pad(lo, hi))
    }
}

/// How far the box `(lo, hi)` is grown for the f32 arithmetic of the GPU (the shader that
/// picks a fragment's cluster, the vertices it interpolates).
pub(super) fn pad(lo: DVec3, hi: DVec3) -> f64 {
    1e-4 * (hi - lo).length() + 1e-6 * lo.abs().max(hi.abs()).max_element() + 1e-6
}

/// Squared distance from `p` to the box `(lo, hi)` (0 inside).
pub(super) fn distance2(p: DVec3, (lo, hi): (DVec3, DVec3)) -> f64 {
    let d = (lo - p).max(p - hi).max(DVec3::ZERO);
    d.length_squared()
}
