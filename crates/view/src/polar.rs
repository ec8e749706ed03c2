//! The polar diagram of a luminaire, the way photometric data sheets draw it.
//!
//! Two planes through the main axis S: C0–C180 (containing O) and C90–C270. Each curve is the
//! intensity I(θ) plotted at angle θ from the nadir direction: the C0 (or C90) half to the right,
//! the C180 (or C270) half to the left. Coordinates are normalised so the largest intensity in
//! either plane has radius 1; +x is right and +y is *down* (towards the nadir, S), as on paper and
//! in screen coordinates.

use gonio_ldt::Ldt;

/// One plane's curve, from θ = 0 on one side round to θ = 0 again through θ = 180°.
#[derive(Debug, Clone, PartialEq)]
pub struct PolarCurves {
    /// C0 (right) – C180 (left) plane, as `[x, y]` points.
    pub c0_c180: Vec<[f32; 2]>,
    /// C90 (right) – C270 (left) plane.
    pub c90_c270: Vec<[f32; 2]>,
    /// Candela at radius 1.
    pub max_cd: f64,
}

/// Samples `intensity(θ, φ)` (cd) every `step_deg` degrees of θ in both planes.
pub fn polar_curves_fn(intensity: impl Fn(f64, f64) -> f64, step_deg: f64) -> PolarCurves {
    use std::f64::consts::PI;
    let n = (180.0 / step_deg).round().max(1.0) as usize;
    let thetas: Vec<f64> = (0..=n).map(|k| PI * k as f64 / n as f64).collect();
    // Raw (θ, I) for the four half-planes.
    let half = |phi: f64| -> Vec<(f64, f64)> {
        thetas
            .iter()
            .map(|&t| (t, intensity(t, phi).max(0.0)))
            .collect()
    };
    let (c0, c180, c90, c270) = (half(0.0), half(PI), half(PI / 2.0), half(1.5 * PI));
    let max = c0
        .iter()
        .chain(&c180)
        .chain(&c90)
        .chain(&c270)
        .map(|p| p.1)
        .fold(0.0, f64::max);
    let norm = if max > 0.0 { 1.0 / max } else { 0.0 };
    // Right side: x = r sin θ, y = r cos θ (θ = 0 points down); left side mirrored.
    let plane = |right: &[(f64, f64)], left: &[(f64, f64)]| -> Vec<[f32; 2]> {
        let pt = |(t, i): (f64, f64), sign: f64| {
            let r = i * norm;
            [(sign * r * t.sin()) as f32, (r * t.cos()) as f32]
        };
        let mut v: Vec<[f32; 2]> = right.iter().map(|&p| pt(p, 1.0)).collect();
        v.extend(left.iter().rev().skip(1).map(|&p| pt(p, -1.0)));
        v
    };
    PolarCurves {
        c0_c180: plane(&c0, &c180),
        c90_c270: plane(&c90, &c270),
        max_cd: max,
    }
}

/// The polar diagram of an LDT (candela from its metadata scale), every 2°.
pub fn polar_curves(ldt: &Ldt) -> PolarCurves {
    polar_curves_fn(|t, p| ldt.intensity_angles(t, p), 2.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use gonio_ldt::BakeOptions;

    #[test]
    fn an_isotropic_light_is_a_unit_circle() {
        let c = polar_curves_fn(|_, _| 250.0, 5.0);
        assert_eq!(c.max_cd, 250.0);
        for p in c.c0_c180.iter().chain(&c.c90_c270) {
            assert!(
                ((p[0] * p[0] + p[1] * p[1]).sqrt() - 1.0).abs() < 1e-6,
                "{p:?}"
            );
        }
        // θ = 0 round through θ = 180° and back: 2·36 + 1 points.
        assert_eq!(c.c0_c180.len(), 73);
        assert_eq!(c.c0_c180[0], [0.0, 1.0]);
    }

    #[test]
    fn a_cosine_downlight_is_a_circle_through_the_centre() {
        // I = I0 cos θ (Lambertian) in the lower half: r = cos θ is the circle of diameter 1
        // centred at (0, 0.5), the textbook shape.
        let c = polar_curves_fn(|t, _| 1000.0 * t.cos().max(0.0), 2.0);
        for p in &c.c0_c180 {
            let d = (p[0] * p[0] + (p[1] - 0.5) * (p[1] - 0.5)).sqrt();
            let on_circle = (d - 0.5).abs() < 1e-5;
            let at_centre = p[0].abs() < 1e-6 && p[1].abs() < 1e-6;
            assert!(on_circle || at_centre, "{p:?}");
        }
    }

    #[test]
    fn an_asymmetric_ldt_puts_c0_to_the_right_and_c90_in_the_other_plane() {
        // Light only towards φ ≈ 0 (the O side) at θ ≈ 45°.
        let opts = BakeOptions {
            size: 64,
            samples: 2,
            source: None,
        };
        let ldt = Ldt::bake_fn(
            |t, p| {
                if p.cos() > 0.9 && (t - 0.8).abs() < 0.3 {
                    100.0
                } else {
                    0.0
                }
            },
            &opts,
        );
        let c = polar_curves(&ldt);
        let peak = c.c0_c180.iter().copied().fold([0.0f32, 0.0], |a, p| {
            if p[0].hypot(p[1]) > a[0].hypot(a[1]) {
                p
            } else {
                a
            }
        });
        assert!(
            peak[0] > 0.5 && peak[1] > 0.3,
            "the lobe is on the C0 (right) side, below: {peak:?}"
        );
        assert!(
            c.c90_c270.iter().all(|p| p[0].hypot(p[1]) < 0.2),
            "nothing in C90–C270"
        );
    }
}
