//! The six faces of a light's shadow cube: their axes in cube-map order, each face's view
//! projection, and which faces a light's distribution can reach at all.

use glam::{Mat4, Vec3};

/// The angle from a cube face's axis to its corners, acos(1/√3).
pub const FACE_RADIUS: f32 = 0.955_316_6;
/// Geometry nearer to a light than this (metres) casts no shadow (the luminaire's own housing
/// is not modelled).
const NEAR_M: f32 = 0.005;
/// The cube faces in layer order (+X, −X, +Y, −Y, +Z, −Z): the axis and the up vector whose view,
/// mirrored in x, puts each direction where a cube-map lookup reads it (Vulkan's face selection:
/// e.g. on +X, s = ½(1 − z/x), t = ½(1 − y/x)).
pub const FACES: [([f32; 3], [f32; 3]); 6] = [
    ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
    ([-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
    ([0.0, 1.0, 0.0], [0.0, 0.0, -1.0]),
    ([0.0, -1.0, 0.0], [0.0, 0.0, 1.0]),
    ([0.0, 0.0, 1.0], [0.0, 1.0, 0.0]),
    ([0.0, 0.0, -1.0], [0.0, 1.0, 0.0]),
];

/// The world → clip transform of face `face` of a cube map at `light`.
pub fn face_view_proj(light: [f32; 3], face: usize) -> Mat4 {
    let (dir, up) = FACES[face];
    let view = Mat4::look_to_rh(Vec3::from(light), Vec3::from(dir), Vec3::from(up));
    let proj = Mat4::perspective_infinite_rh(std::f32::consts::FRAC_PI_2, 1.0, NEAR_M);
    // Cube-map faces are seen from inside the cube: mirrored relative to a right-handed camera.
    Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0)) * proj * view
}

/// The faces (bit f for face f) a light aimed along `aim` with reach `cos_reach` (see
/// [`ResolvedLight::cos_reach`]) can light; all six when `all` (point shading).
pub fn needed_faces(aim: [f32; 3], cos_reach: f32, all: bool) -> u8 {
    if all || cos_reach <= -1.0 {
        return 0b11_1111;
    }
    if cos_reach > 1.0 {
        return 0;
    }
    let reach = cos_reach.acos();
    let s = Vec3::from(aim).normalize_or(Vec3::NEG_Y);
    let mut mask = 0;
    for (f, (axis, _)) in FACES.iter().enumerate() {
        let angle = s.dot(Vec3::from(*axis)).clamp(-1.0, 1.0).acos();
        if angle < reach + FACE_RADIUS + 1e-3 {
            mask |= 1 << f;
        }
    }
    mask
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Vulkan's cube-map face selection and (s, t) for direction `r` (the specification's table),
    /// written independently of [`FACES`].
    fn vulkan_lookup(r: Vec3) -> (usize, f32, f32) {
        let (ax, ay, az) = (r.x.abs(), r.y.abs(), r.z.abs());
        let (face, sc, tc, ma) = if ax >= ay && ax >= az {
            if r.x > 0.0 {
                (0, -r.z, -r.y, ax)
            } else {
                (1, r.z, -r.y, ax)
            }
        } else if ay >= az {
            if r.y > 0.0 {
                (2, r.x, r.z, ay)
            } else {
                (3, r.x, -r.z, ay)
            }
        } else if r.z > 0.0 {
            (4, r.x, -r.y, az)
        } else {
            (5, -r.x, -r.y, az)
        };
        (face, 0.5 * (sc / ma + 1.0), 0.5 * (tc / ma + 1.0))
    }

    #[test]
    fn each_face_draws_a_direction_where_the_cube_lookup_reads_it() {
        let light = [0.5, 2.0, -1.0];
        let mut checked = 0;
        for k in 0..500 {
            // Directions spread over the sphere (a golden-angle spiral).
            let z = 1.0 - 2.0 * (k as f32 + 0.5) / 500.0;
            let a = k as f32 * 2.399_963;
            let r = Vec3::new(
                (1.0 - z * z).sqrt() * a.cos(),
                z,
                (1.0 - z * z).sqrt() * a.sin(),
            );
            let (face, s, t) = vulkan_lookup(r);
            let clip = face_view_proj(light, face) * (Vec3::from(light) + 3.0 * r).extend(1.0);
            let ndc = clip.truncate() / clip.w;
            assert!(clip.w > 0.0, "in front of face {face}");
            // Framebuffer x grows with s, y downwards with t.
            let (x, y) = (0.5 * (ndc.x + 1.0), 0.5 * (1.0 - ndc.y));
            assert!(
                (x - s).abs() < 1e-4 && (y - t).abs() < 1e-4,
                "face {face}: {r}"
            );
            checked += 1;
        }
        assert_eq!(checked, 500);
    }

    #[test]
    fn a_downlight_needs_five_faces_a_narrow_spot_one_point_shading_six() {
        let down = [0.0, -1.0, 0.0];
        // Reach just past the horizon (95°): everything but +Y.
        let mask = needed_faces(down, 95f32.to_radians().cos(), false);
        assert_eq!(mask, 0b11_1111 & !(1 << 2));
        // A 20° spot: only −Y (the side faces start 35.3° from −Y).
        assert_eq!(needed_faces(down, 20f32.to_radians().cos(), false), 1 << 3);
        assert_eq!(
            needed_faces(down, 20f32.to_radians().cos(), true),
            0b11_1111
        );
        // Reaches everywhere (−2), or nowhere (2: a black LDT).
        assert_eq!(needed_faces(down, -2.0, false), 0b11_1111);
        assert_eq!(needed_faces(down, 2.0, false), 0);
        // A spot aimed at a cube edge between −Y and +X: both faces.
        let edge = [
            std::f32::consts::FRAC_1_SQRT_2,
            -std::f32::consts::FRAC_1_SQRT_2,
            0.0,
        ];
        assert_eq!(needed_faces(edge, 5f32.to_radians().cos(), false), 0b1001);
    }
}
