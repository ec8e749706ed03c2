//! A light's aim and roll as the panel shows them: tilt from straight down, pan and roll about
//! the aim, degrees, and back to the vectors S and O.

/// Tilt from straight down and pan (azimuth from +X towards +Z), degrees, of a unit aim vector.
pub fn aim_angles(aim: [f64; 3]) -> (f64, f64) {
    let tilt = (-aim[1]).clamp(-1.0, 1.0).acos().to_degrees();
    let pan = if aim[0].abs() < 1e-12 && aim[2].abs() < 1e-12 {
        0.0
    } else {
        aim[2].atan2(aim[0]).to_degrees()
    };
    (tilt, pan)
}

/// The aim for a tilt from straight down and a pan, degrees (inverse of [`aim_angles`]).
pub fn aim_from_angles(tilt: f64, pan: f64) -> [f64; 3] {
    let (t, p) = (tilt.to_radians(), pan.to_radians());
    [t.sin() * p.cos(), -t.cos(), t.sin() * p.sin()]
}

/// The roll of O about S, degrees, measured from the default orientation for that aim.
pub fn roll_angle(aim: [f64; 3], orient: [f64; 3]) -> f64 {
    let s = glam::DVec3::from(aim);
    let base = glam::DVec3::from(gonio_render::default_orient(aim));
    let o = glam::DVec3::from(orient);
    // Counter-clockwise seen looking along S, like φ: towards O × S.
    let y = base.cross(s).dot(o);
    let x = base.dot(o);
    y.atan2(x).to_degrees()
}

/// O for a roll about S from the default orientation, degrees (inverse of [`roll_angle`]).
pub fn orient_from_roll(aim: [f64; 3], roll: f64) -> [f64; 3] {
    let s = glam::DVec3::from(aim).normalize();
    let base = glam::DVec3::from(gonio_render::default_orient(s.into()));
    // Counter-clockwise seen looking along S is clockwise about S by the right-hand rule.
    glam::DQuat::from_axis_angle(s, -roll.to_radians())
        .mul_vec3(base)
        .into()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn aim_angles_round_trip_and_match_their_meaning() {
        assert_eq!(aim_angles([0.0, -1.0, 0.0]), (0.0, 0.0));
        let a = aim_from_angles(90.0, 0.0);
        assert!(
            (a[0] - 1.0).abs() < 1e-12 && a[1].abs() < 1e-12,
            "tilt 90° pan 0° is +X: {a:?}"
        );
        let a = aim_from_angles(30.0, 120.0);
        let (t, p) = aim_angles(a);
        assert!((t - 30.0).abs() < 1e-9 && (p - 120.0).abs() < 1e-9);
    }

    #[test]
    fn roll_rotates_o_about_s_counter_clockwise_seen_along_s() {
        let s = [0.0, -1.0, 0.0];
        assert!(roll_angle(s, [1.0, 0.0, 0.0]).abs() < 1e-12);
        // Like φ: a quarter turn counter-clockwise seen looking along S goes to O × S, and for
        // S = −Y, O = +X that is X × (−Y) = −Z.
        let o = orient_from_roll(s, 90.0);
        assert!(
            (glam::DVec3::from(o) - glam::DVec3::NEG_Z).length() < 1e-12,
            "{o:?}"
        );
        assert!((roll_angle(s, o) - 90.0).abs() < 1e-9);
    }
}
