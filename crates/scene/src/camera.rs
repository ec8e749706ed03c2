//! The camera model, shared by the GPU and by anything that must rebuild a pixel's ray on the CPU
//! (the photometric tests, picking in the viewer).
//!
//! The model, precisely:
//!
//! - World space is right-handed, in metres, +Y up.
//! - The camera sits at `position` and looks at `look_at`; `up` (default +Y) fixes the roll. The
//!   camera basis is `forward = normalize(look_at − position)`, `right = normalize(forward × up)`,
//!   `up' = right × forward`.
//! - `fov_y` is the full *vertical* field of view. The aspect ratio is `width / height`: pixels are
//!   square, so the horizontal field of view follows from it.
//! - Pixel `(i, j)` has `i` counted from the left edge and `j` from the top edge, both from 0, and
//!   its sample point is the pixel centre `(i + 0.5, j + 0.5)`. Its normalised device coordinates are
//!   `x = 2(i + 0.5)/width − 1`, `y = 1 − 2(j + 0.5)/height`, and its ray from `position` has the
//!   direction `forward + x·tan(fov_y/2)·aspect·right + y·tan(fov_y/2)·up'`.
//! - The projection is a perspective with an infinite far plane and reversed depth (1 at the near
//!   plane, 0 at infinity) for precision over large scenes; the near plane is [`NEAR_M`].
//!
//! This is exactly what the rasteriser does with the matrix from [`Camera::view_proj`], since wgpu
//! samples fragments at pixel centres.

use glam::{DMat4, DVec3, Mat4};

/// Distance of the near clipping plane, in metres.
pub const NEAR_M: f64 = 0.01;

/// A pinhole camera. Angles in radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Eye position, metres.
    pub position: [f64; 3],
    /// The point the camera looks at, metres.
    pub look_at: [f64; 3],
    /// Roll reference; need not be orthogonal to the view direction, only not parallel to it.
    pub up: [f64; 3],
    /// Full vertical field of view, radians.
    pub fov_y: f64,
}

/// The orthonormal basis of a camera: `forward`, `right` and true `up`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Basis {
    /// Unit view direction.
    pub forward: [f64; 3],
    /// Unit vector to the right of the image.
    pub right: [f64; 3],
    /// Unit vector to the top of the image.
    pub up: [f64; 3],
}

impl Camera {
    /// The camera basis. Degenerate input (look_at at the eye, up parallel to the view direction)
    /// is rejected when a scene is loaded; here it falls back to a valid basis rather than NaN.
    pub fn basis(&self) -> Basis {
        let pos = DVec3::from(self.position);
        let mut f = (DVec3::from(self.look_at) - pos).normalize_or_zero();
        if f == DVec3::ZERO {
            f = DVec3::NEG_Z;
        }
        let mut r = f.cross(DVec3::from(self.up)).normalize_or_zero();
        if r == DVec3::ZERO {
            r = f.any_orthonormal_vector();
        }
        let u = r.cross(f);
        Basis {
            forward: f.into(),
            right: r.into(),
            up: u.into(),
        }
    }

    /// The world-space direction (unit length) of the ray through the centre of pixel `(i, j)` of a
    /// `width × height` image, as documented in the module.
    pub fn pixel_ray(&self, i: u32, j: u32, width: u32, height: u32) -> [f64; 3] {
        self.ray_at(i as f64 + 0.5, j as f64 + 0.5, width, height)
    }

    /// The ray direction through an arbitrary image point `(px, py)` in pixels from the top-left
    /// corner (pixel centres are at half-integers).
    pub fn ray_at(&self, px: f64, py: f64, width: u32, height: u32) -> [f64; 3] {
        let b = self.basis();
        let aspect = width as f64 / height as f64;
        let t = (self.fov_y * 0.5).tan();
        let x = 2.0 * px / width as f64 - 1.0;
        let y = 1.0 - 2.0 * py / height as f64;
        let d = DVec3::from(b.forward)
            + DVec3::from(b.right) * (x * t * aspect)
            + DVec3::from(b.up) * (y * t);
        d.normalize().into()
    }

    /// The view matrix (world → camera, camera looking down −Z).
    pub fn view(&self) -> DMat4 {
        let b = self.basis();
        let pos = DVec3::from(self.position);
        DMat4::look_to_rh(pos, DVec3::from(b.forward), DVec3::from(b.up))
    }

    /// The combined view-projection matrix for an image of the given aspect ratio, in the wgpu clip
    /// space convention (reversed, infinite depth).
    pub fn view_proj(&self, width: u32, height: u32) -> Mat4 {
        let aspect = width as f64 / height.max(1) as f64;
        let proj = DMat4::perspective_infinite_reverse_rh(self.fov_y, aspect, NEAR_M);
        (proj * self.view()).as_mat4()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec4;

    fn cam() -> Camera {
        Camera {
            position: [0.3, 1.6, 4.0],
            look_at: [0.0, 1.0, 0.0],
            up: [0.0, 1.0, 0.0],
            fov_y: 60f64.to_radians(),
        }
    }

    #[test]
    fn basis_is_right_handed_and_orthonormal() {
        let b = cam().basis();
        let (f, r, u) = (
            DVec3::from(b.forward),
            DVec3::from(b.right),
            DVec3::from(b.up),
        );
        assert!((f.length() - 1.0).abs() < 1e-12 && (r.length() - 1.0).abs() < 1e-12);
        assert!(f.dot(r).abs() < 1e-12 && f.dot(u).abs() < 1e-12);
        // right × up = −forward: camera space is right-handed with the camera looking down −Z.
        assert!((r.cross(u) + f).length() < 1e-12);
        assert!(u.y > 0.0);
    }

    #[test]
    fn image_corners_span_the_vertical_field_of_view() {
        let c = cam();
        let (w, h) = (200, 100);
        let f = DVec3::from(c.basis().forward);
        // The top edge at the centre column is fov_y/2 above the axis.
        let top = DVec3::from(c.ray_at(100.0, 0.0, w, h));
        assert!((top.angle_between(f) - 30f64.to_radians()).abs() < 1e-12);
        // Horizontal: tan(hfov/2) = aspect · tan(vfov/2) (square pixels).
        let left = DVec3::from(c.ray_at(0.0, 50.0, w, h));
        let want = (2.0 * 30f64.to_radians().tan()).atan();
        assert!((left.angle_between(f) - want).abs() < 1e-12);
    }

    #[test]
    fn projection_maps_pixel_rays_back_to_their_pixel_centres() {
        let c = cam();
        let (w, h) = (64, 48);
        let vp = c.view_proj(w, h).as_dmat4();
        for (i, j) in [(0, 0), (63, 47), (10, 30), (32, 24)] {
            let d = DVec3::from(c.pixel_ray(i, j, w, h));
            let p = DVec3::from(c.position) + d * 3.7;
            let clip = vp * DVec4::new(p.x, p.y, p.z, 1.0);
            let ndc = clip.truncate() / clip.w;
            let px = (ndc.x + 1.0) * 0.5 * w as f64;
            let py = (1.0 - ndc.y) * 0.5 * h as f64;
            assert!((px - (i as f64 + 0.5)).abs() < 1e-4, "x {px} for {i}");
            assert!((py - (j as f64 + 0.5)).abs() < 1e-4, "y {py} for {j}");
            assert!(
                ndc.z > 0.0 && ndc.z < 1.0,
                "reversed depth in (0, 1): {}",
                ndc.z
            );
        }
    }
}
