//! The polar-equidistant-v1 layout: how a direction around the luminaire becomes a texture coordinate.
//!
//! The image centre is the main axis S (θ = 0); the distance from the centre grows linearly with θ
//! and reaches the inscribed circle at θ = π; the angle around the centre is the azimuth φ,
//! counted counter-clockwise from the right (+s), with t growing downward:
//!
//! ```text
//!   s = 0.5 + 0.5·(θ/π)·cos φ          t = 0.5 − 0.5·(θ/π)·sin φ
//! ```
//!
//! Texel (i, j) has its centre at ((i + 0.5)/N, (j + 0.5)/N), as wgpu samples it.

use std::f64::consts::PI;

/// The layout name written to and required from the `GONIO_LAYOUT` metadata.
pub const LAYOUT: &str = "polar-equidistant-v1";

/// Texture coordinates of the direction at polar angle `theta` from S and azimuth `phi` from O
/// (radians).
pub fn st_from_angles(theta: f64, phi: f64) -> (f64, f64) {
    let r = 0.5 * theta / PI;
    (0.5 + r * phi.cos(), 0.5 - r * phi.sin())
}

/// The inverse of [`st_from_angles`]: `(θ, φ)` with φ in (−π, π].
///
/// Outside the inscribed circle θ exceeds π; use [`wrap_angles`] to get the direction that
/// the point continues to beyond the pole θ = π.
pub fn angles_from_st(s: f64, t: f64) -> (f64, f64) {
    let x = s - 0.5;
    let y = 0.5 - t;
    let theta = 2.0 * PI * (x * x + y * y).sqrt();
    (theta, y.atan2(x))
}

/// Folds a polar angle beyond π back onto the sphere: past the pole opposite S the map continues
/// into the azimuth on the other side, so `(π + ε, φ)` is the direction `(π − ε, φ + π)`.
///
/// This continuation is what the guard ring outside the disc holds, so that bilinear filtering
/// right at the rim blends with the true neighbouring directions rather than with black.
pub fn wrap_angles(theta: f64, phi: f64) -> (f64, f64) {
    if theta > PI {
        (2.0 * PI - theta, phi + PI)
    } else {
        (theta, phi)
    }
}

/// Rec. 709 / sRGB-primaries luminance Y of a linear RGB triple.
pub fn luminance(rgb: [f32; 3]) -> f32 {
    0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2]
}

/// The centre of texel `i` along one axis of an `n`-texel side, in texture units.
pub(crate) fn texel_centre(i: u32, n: u32) -> f64 {
    (f64::from(i) + 0.5) / f64::from(n)
}

/// Radius, in units of the disc radius (1.0 = θ = π), of texture point (s, t).
pub(crate) fn disc_radius(s: f64, t: f64) -> f64 {
    2.0 * ((s - 0.5).powi(2) + (t - 0.5).powi(2)).sqrt()
}

/// How far beyond the disc (in disc radii) texels are still baked, for an N×N image: a bilinear
/// tap inside the disc reads texels at most one texel diagonal (√2 texels) away from it.
pub(crate) fn guard_radius(n: u32) -> f64 {
    1.0 + 2.0 * (2.0f64.sqrt() + 0.01) / f64::from(n)
}

/// An orthonormal luminaire frame: S the main axis, O the orientation (φ = 0) and P = O × S
/// (φ = 90°).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// The main axis S (θ = 0), unit length.
    pub s: [f64; 3],
    /// The orientation vector O (φ = 0), unit length and orthogonal to S.
    pub o: [f64; 3],
    /// P = O × S, the direction of φ = 90°.
    pub p: [f64; 3],
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn normalise(v: [f64; 3]) -> Option<[f64; 3]> {
    let len = dot(v, v).sqrt();
    (len.is_finite() && len > 1e-300).then(|| [v[0] / len, v[1] / len, v[2] / len])
}

impl Frame {
    /// Builds the frame from an aim S and an orientation O; O is made orthogonal to S
    /// (Gram–Schmidt). Returns `None` when S is zero or not finite, or O is (nearly) parallel
    /// to S, because then φ has no meaning.
    pub fn new(aim: [f64; 3], orient: [f64; 3]) -> Option<Frame> {
        let s = normalise(aim)?;
        let d = dot(orient, s);
        let o = normalise([
            orient[0] - d * s[0],
            orient[1] - d * s[1],
            orient[2] - d * s[2],
        ])?;
        // Reject an orientation within ~0.06° of the axis: its orthogonal part is noise.
        let olen = dot(orient, orient).sqrt();
        if (1.0 - (d / olen).abs()) < 1e-12 {
            return None;
        }
        Some(Frame {
            s,
            o,
            p: cross(o, s),
        })
    }

    /// `(θ, φ)` of a direction (need not be unit length) in this frame; `None` for a zero or
    /// non-finite vector. φ is in (−π, π].
    pub fn angles(&self, dir: [f64; 3]) -> Option<(f64, f64)> {
        let d = normalise(dir)?;
        let z = dot(d, self.s);
        let x = dot(d, self.o);
        let y = dot(d, self.p);
        // atan2 of the perpendicular part keeps θ accurate near 0 and π, where acos is not.
        let theta = (x * x + y * y).sqrt().atan2(z);
        Some((theta, y.atan2(x)))
    }

    /// The unit direction at `(θ, φ)` in this frame.
    pub fn direction(&self, theta: f64, phi: f64) -> [f64; 3] {
        let (st, ct) = theta.sin_cos();
        let (sp, cp) = phi.sin_cos();
        let mut out = [0.0; 3];
        for (k, v) in out.iter_mut().enumerate() {
            *v = st * cp * self.o[k] + st * sp * self.p[k] + ct * self.s[k];
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layout_landmarks() {
        // Axis at the centre; θ = 90° lands half-way to the edge; φ = 90° points up (t < 0.5).
        assert_eq!(st_from_angles(0.0, 1.0), (0.5, 0.5));
        let (s, t) = st_from_angles(PI / 2.0, 0.0);
        assert!((s - 0.75).abs() < 1e-12 && (t - 0.5).abs() < 1e-12);
        let (s, t) = st_from_angles(PI / 2.0, PI / 2.0);
        assert!((s - 0.5).abs() < 1e-12 && (t - 0.25).abs() < 1e-12);
        let (s, t) = st_from_angles(PI, PI);
        assert!(s.abs() < 1e-12 && (t - 0.5).abs() < 1e-12);
    }

    #[test]
    fn angles_round_trip() {
        for &(theta, phi) in &[(0.3, 0.2), (1.0, -2.0), (2.9, 3.0), (1.5, 1.5)] {
            let (s, t) = st_from_angles(theta, phi);
            let (th, ph) = angles_from_st(s, t);
            assert!((th - theta).abs() < 1e-12, "{th} {theta}");
            assert!((ph - phi).abs() < 1e-12, "{ph} {phi}");
        }
    }

    #[test]
    fn wrap_continues_through_the_pole() {
        let (t, p) = wrap_angles(PI + 0.1, 0.5);
        assert!((t - (PI - 0.1)).abs() < 1e-12 && (p - (0.5 + PI)).abs() < 1e-12);
        assert_eq!(wrap_angles(1.0, 0.5), (1.0, 0.5));
    }

    #[test]
    fn downlight_frame_matches_ies_type_c() {
        // S = −Z, O = +X: φ = 90° must be +Y (counter-clockwise seen from above).
        let f = Frame::new([0.0, 0.0, -1.0], [1.0, 0.0, 0.0]).unwrap();
        assert_eq!(f.p, [0.0, 1.0, 0.0]);
        let (theta, phi) = f.angles([0.0, 1.0, -1.0]).unwrap();
        assert!((theta - PI / 4.0).abs() < 1e-12 && (phi - PI / 2.0).abs() < 1e-12);
        let d = f.direction(PI / 4.0, PI / 2.0);
        let r = std::f64::consts::FRAC_1_SQRT_2;
        assert!((d[0]).abs() < 1e-12 && (d[1] - r).abs() < 1e-12 && (d[2] + r).abs() < 1e-12);
    }

    #[test]
    fn orientation_is_made_orthogonal_and_degenerate_frames_refused() {
        let f = Frame::new([0.0, -2.0, 0.0], [1.0, 1.0, 0.0]).unwrap();
        assert_eq!(f.s, [0.0, -1.0, 0.0]);
        assert!((f.o[0] - 1.0).abs() < 1e-12 && f.o[1].abs() < 1e-12);
        assert!(Frame::new([0.0, 0.0, 0.0], [1.0, 0.0, 0.0]).is_none());
        assert!(Frame::new([0.0, 0.0, 1.0], [0.0, 0.0, -3.0]).is_none());
        assert!(Frame::new([f64::NAN, 0.0, 1.0], [1.0, 0.0, 0.0]).is_none());
        assert!(f.angles([0.0; 3]).is_none());
    }

    #[test]
    fn luminance_weights_sum_to_one() {
        assert!((luminance([1.0, 1.0, 1.0]) - 1.0).abs() < 1e-6);
        assert!((luminance([0.0, 1.0, 0.0]) - 0.7152).abs() < 1e-7);
    }
}
