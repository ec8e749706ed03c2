//! The designer's first numbers of an LDT, as `gonio info` reports them and `gonio preview`
//! shows them after each save: flux, peak and its direction, beam and field angles in the two
//! main planes, and the share of the flux below the horizon.
//!
//! Beam (50 %) and field (10 %) angles are measured exactly as for a photometric file
//! ([`gonio_photometry::summary::spread_deg_of`], on the LDT's own bilinear sampler), so a painted
//! distribution and a real one are compared by one rule.

use std::f64::consts::FRAC_PI_2;

use crate::{Ldt, angles_from_st, luminance};

/// The figures of one LDT.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Figures {
    /// Total flux, lumens ([`Ldt::flux`]).
    pub flux_lm: f64,
    /// The brightest texel's intensity, candela.
    pub peak_cd: f64,
    /// Its direction, degrees: θ from S, φ from O in [0, 360).
    pub peak_deg: (f64, f64),
    /// Beam angle (down to 50 % of the plane's peak), C0–C180 and C90–C270, degrees.
    pub beam_deg: (f64, f64),
    /// Field angle (down to 10 %), C0–C180 and C90–C270, degrees.
    pub field_deg: (f64, f64),
    /// The share of the flux with θ < 90° (below a downlight's horizon), 0 to 1; `None` for an
    /// LDT without light.
    pub downward: Option<f64>,
}

/// The brightest texel: its luminance and its (column, row), the first in reading order.
pub fn brightest(ldt: &Ldt) -> (f32, (u32, u32)) {
    let n = ldt.size();
    let (mut best, mut at) = (-1.0f32, (0, 0));
    for y in 0..n {
        for x in 0..n {
            let v = luminance(ldt.texel(x, y));
            if v > best {
                best = v;
                at = (x, y);
            }
        }
    }
    (best.max(0.0), at)
}

impl Figures {
    /// The figures of `ldt`.
    pub fn of(ldt: &Ldt) -> Figures {
        let n = f64::from(ldt.size());
        let (best, (x, y)) = brightest(ldt);
        let (theta, phi) = angles_from_st((f64::from(x) + 0.5) / n, (f64::from(y) + 0.5) / n);
        let flux = ldt.flux();
        let spread = |phi0: f64, fraction: f64| {
            gonio_photometry::summary::spread_deg_of(
                |t, p| ldt.intensity_angles(t, p),
                phi0,
                fraction,
            )
        };
        Figures {
            flux_lm: flux,
            peak_cd: ldt.meta.candela_scale * f64::from(best),
            peak_deg: (theta.to_degrees(), phi.to_degrees().rem_euclid(360.0)),
            beam_deg: (spread(0.0, 0.5), spread(FRAC_PI_2, 0.5)),
            field_deg: (spread(0.0, 0.1), spread(FRAC_PI_2, 0.1)),
            downward: (flux > 0.0).then(|| ldt.flux_within(FRAC_PI_2) / flux),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::BakeOptions;
    use std::f64::consts::PI;

    /// The solid angle of a cone of half-angle `half_angle_deg`, steradians.
    fn cap_solid_angle(half_angle_deg: f64) -> f64 {
        2.0 * PI * (1.0 - half_angle_deg.to_radians().cos())
    }

    fn bake(f: impl Fn(f64, f64) -> f64 + Sync) -> Ldt {
        Ldt::bake_fn(
            f,
            &BakeOptions {
                size: 512,
                samples: 4,
                source: None,
            },
        )
    }

    #[test]
    fn a_flat_disc_spot_by_hand() {
        // 25 000 cd out to 20°, nothing beyond: flux 25 000 · 2π(1 − cos 20°) = 9 473 lm, beam and
        // field both 40° (a hard edge), all of it downward, the peak on (or next to) the axis.
        let ldt = bake(|t, _| {
            if t < 20f64.to_radians() {
                25_000.0
            } else {
                0.0
            }
        });
        let f = Figures::of(&ldt);
        let flux = 25_000.0 * cap_solid_angle(20.0);
        assert!(
            (f.flux_lm / flux - 1.0).abs() < 0.01,
            "{} vs {flux}",
            f.flux_lm
        );
        assert!((f.peak_cd - 25_000.0).abs() < 1.0, "{}", f.peak_cd);
        // A flat top has no single brightest direction: any texel of it will do.
        assert!(f.peak_deg.0 < 20.0);
        // The painted edge is one texel soft (0.70° at 512²) on either side: the 50 % crossing
        // stays on it, the 10 % one sits up to a texel outside.
        for a in [f.beam_deg.0, f.beam_deg.1] {
            assert!((a - 40.0).abs() < 0.7, "beam {a}");
        }
        for a in [f.field_deg.0, f.field_deg.1] {
            assert!((40.0..41.5).contains(&a), "field {a}");
        }
        assert!((f.downward.unwrap() - 1.0).abs() < 1e-9);
    }

    #[test]
    fn a_cosine_lobe_and_a_uniform_source_by_hand() {
        // I = 1000 cos θ: 50 % at 60° (beam 120°), 10 % at acos 0.1 = 84.26° (field 168.5°).
        let f = Figures::of(&bake(|t, _| 1000.0 * t.cos().max(0.0)));
        assert!((f.beam_deg.0 - 120.0).abs() < 0.5 && (f.beam_deg.1 - 120.0).abs() < 0.5);
        assert!((f.field_deg.0 - 168.5).abs() < 0.5, "{:?}", f.field_deg);
        // Uniform: half the flux below the horizon.
        let f = Figures::of(&bake(|_, _| 10.0));
        assert!((f.downward.unwrap() - 0.5).abs() < 0.01, "{:?}", f.downward);
        assert!((f.flux_lm / (40.0 * PI) - 1.0).abs() < 0.005);
    }

    #[test]
    fn an_asymmetric_peak_is_found_where_it_was_put() {
        // A lobe aimed at θ = 50°, φ = 0 (towards O), as a wall-washer throws its light.
        let a = 50f64.to_radians();
        let ldt = bake(|t, p| {
            let cos_off = t.sin() * p.cos() * a.sin() + t.cos() * a.cos();
            500.0 * ((cos_off - 1.0) / 0.05).exp()
        });
        let f = Figures::of(&ldt);
        assert!((f.peak_deg.0 - 50.0).abs() < 1.0, "{:?}", f.peak_deg);
        assert!(
            f.peak_deg.1 < 3.0 || f.peak_deg.1 > 357.0,
            "{:?}",
            f.peak_deg
        );
    }
}
