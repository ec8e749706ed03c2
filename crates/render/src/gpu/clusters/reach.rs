//! A light as the cluster assignment sees it: where it is, its axis, and the most candela it
//! sends beyond each polar angle; [`Reach::bound`] is the most lux it can add over a ball.

use glam::DVec3;

use super::super::ldt_reach::{PROFILE_BINS, Profile, bin};
use super::super::lights::ResolvedLight;

/// A light as the assignment sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Reach {
    /// Position, metres.
    pub position: DVec3,
    /// Unit main axis S.
    pub aim: DVec3,
    /// The most candela it sends beyond each polar angle ([`Profile`] × its colour's largest
    /// channel); all zero when it gives nothing.
    pub candela: Profile,
    /// How far from `position` its light may leave: half its luminous opening's size (the
    /// picture shades an opening's cells up to there, area.wgsl), 0 for a point.
    pub spread: f64,
}

impl Reach {
    /// The light `g` with the profiles of the LDT layers (`profiles[k]` for LDT k); `point`
    /// when the frame ignores the LDTs (`Shading::Point`: the colour alone, in every direction).
    pub fn of(g: &ResolvedLight, profiles: &[Profile], point: bool) -> Reach {
        let colour = g.colour.iter().fold(0.0f32, |m, c| m.max(*c));
        let candela = match usize::try_from(g.layer) {
            _ if g.enabled == 0 => [0.0; PROFILE_BINS],
            // The layer of ones, or the LDT ignored.
            Err(_) => [colour; PROFILE_BINS],
            Ok(_) if point => [colour; PROFILE_BINS],
            Ok(k) => profiles
                .get(k)
                .map_or([f32::INFINITY; PROFILE_BINS], |p| p.map(|v| v * colour)),
        };
        Reach {
            position: DVec3::from(g.position.map(f64::from)),
            aim: DVec3::from(g.aim.map(f64::from)).normalize_or(DVec3::Z),
            candela,
            spread: f64::from(g.opening[3].max(0.0)) * 0.5,
        }
    }

    /// `d2`, a squared distance from `position`, as the squared distance from the nearest
    /// point the light may leave from (`spread` nearer).
    pub(super) fn nearest_d2(&self, d2: f64) -> f64 {
        if self.spread <= 0.0 {
            return d2;
        }
        let d = (d2.sqrt() - self.spread).max(0.0);
        d * d
    }

    /// The most candela it sends in any direction.
    pub(super) fn peak(&self) -> f64 {
        f64::from(self.candela[0])
    }

    /// The most lux it can add anywhere in the ball of `radius` around `centre`, at least `d2`
    /// square metres from `position`. A light with an opening sends from up to `spread` away:
    /// the distance shrinks by it, and the directions into the ball from any point of the
    /// opening are those from `position` into the ball grown by it.
    pub(super) fn bound(&self, d2: f64, centre: DVec3, radius: f64) -> f64 {
        let d2 = self.nearest_d2(d2);
        let radius = radius + self.spread;
        if d2 <= 0.0 {
            return f64::INFINITY;
        }
        let v = centre - self.position;
        let dist = v.length();
        if dist <= radius {
            return self.peak() / d2;
        }
        // The smallest polar angle into the ball: β − γ, β the angle of its centre from the
        // axis and γ = asin(r / dist) its angular radius, as a cosine without any acos.
        let cos_b = (v.dot(self.aim) / dist).clamp(-1.0, 1.0);
        let sin_g = radius / dist;
        let cos_g = (1.0 - sin_g * sin_g).max(0.0).sqrt();
        if cos_b >= cos_g {
            return self.peak() / d2;
        }
        let sin_b = (1.0 - cos_b * cos_b).max(0.0).sqrt();
        let cos_min = cos_b * cos_g + sin_b * sin_g;
        f64::from(self.candela[bin(cos_min)]) / d2
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reach_takes_the_ldt_profile_times_the_colour() {
        let g = ResolvedLight {
            position: [1.0, 2.0, 3.0],
            layer: 1,
            aim: [0.0, -1.0, 0.0],
            enabled: 1,
            orient: [1.0, 0.0, 0.0],
            cos_reach: 0.5,
            side: [0.0, 0.0, -1.0],
            shadow_slot: -1,
            colour: [100.0, 250.0, 80.0],
            _pad2: 0.0,
            opening: [0.0; 4],
        };
        let profiles = [[0.5; PROFILE_BINS], [3.0; PROFILE_BINS]];
        assert_eq!(
            Reach::of(&g, &profiles, false).candela,
            [750.0; PROFILE_BINS]
        );
        // Point shading ignores the LDT: the colour, everywhere; so does a light without one.
        assert_eq!(
            Reach::of(&g, &profiles, true).candela,
            [250.0; PROFILE_BINS]
        );
        let none = ResolvedLight { layer: -1, ..g };
        assert_eq!(
            Reach::of(&none, &profiles, false).candela,
            [250.0; PROFILE_BINS]
        );
        // Off: nothing.
        let off = ResolvedLight { enabled: 0, ..g };
        assert_eq!(
            Reach::of(&off, &profiles, false).candela,
            [0.0; PROFILE_BINS]
        );
    }

    #[test]
    fn an_opening_bounds_from_its_nearest_point_and_its_widest_directions() {
        // 10 cd everywhere but within 30° of the axis (straight down), where it sends 1000.
        let mut candela = [10.0f32; PROFILE_BINS];
        for (k, c) in candela.iter_mut().enumerate() {
            let cos = 1.0 - (k as f32 + 1.0) / PROFILE_BINS as f32 * 2.0;
            if cos >= 30f32.to_radians().cos() {
                *c = 1000.0;
            }
        }
        let point = Reach {
            position: DVec3::ZERO,
            aim: DVec3::NEG_Y,
            candela,
            spread: 0.0,
        };
        let strip = Reach {
            spread: 0.75,
            ..point
        };
        // A point 2 m beside the light, level with it: from the centre 10 cd over 4 m²; from a
        // 1.5 m strip's end, 1.25 m away, at least the same 10 cd.
        let beside = DVec3::new(2.0, 0.0, 0.0);
        assert_eq!(point.bound(4.0, beside, 0.0), 10.0 / 4.0);
        assert!((strip.bound(4.0, beside, 0.0) - 10.0 / 1.5625).abs() < 1e-9);
        // 1.2 m below and 1 m aside: 40° off the axis from the centre (10 cd), but within 30°
        // from the near end of the strip (0.75 m along x): the bound takes the 1000 cd.
        let below = DVec3::new(1.0, -1.2, 0.0);
        let d2 = below.length_squared();
        assert!(point.bound(d2, below, 0.0) < 20.0 / d2);
        assert!(strip.bound(d2, below, 0.0) >= 1000.0 / d2);
        // Inside the spread: no bound.
        assert_eq!(
            strip.bound(0.25, DVec3::new(0.5, 0.0, 0.0), 0.0),
            f64::INFINITY
        );
    }
}
