//! What an LDT layer's lookup can return, by polar angle: how far out each texel can be read
//! ([`farthest_read`]), the largest angle anything is read at ([`cos_reach`], the shader's
//! early out) and the most read beyond each angle ([`Profile`], the clusters' bounds). Both are
//! of the layer as uploaded, so a light is never skipped where its lookup would return light.

/// The largest polar angle θ (radians, at most π) of a direction whose bilinear lookup of a
/// `size × size` layer reads texel `k`, or `None` for a texel no lookup reads.
///
/// A lookup at radius ρ = ½θ/π from the centre reads the four texels whose centres are within
/// one texel of it in s and t, so within √2 texels; one more texel of margin covers the f32
/// rounding of the shader's θ. So a texel at radius ρ is read by no direction beyond
/// θ = 2π(ρ + (√2 + 1)/n); texels beyond ρ = ½ + that margin (the corners, θ > π) are never read.
pub(crate) fn farthest_read(k: usize, size: u32) -> Option<f64> {
    let n = f64::from(size);
    let margin = (std::f64::consts::SQRT_2 + 1.0) / n;
    let (i, j) = ((k as u32 % size) as f64, (k as u32 / size) as f64);
    let rho = ((i + 0.5) / n - 0.5).hypot((j + 0.5) / n - 0.5);
    (rho <= 0.5 + margin)
        .then(|| (2.0 * std::f64::consts::PI * (rho + margin)).min(std::f64::consts::PI))
}

/// cos θ of the largest polar angle at which a bilinear lookup of this `size × size` layer (as
/// uploaded, in half floats) can return anything but zero: −2 if that is everywhere, 2 if the
/// layer is black. (Values too small for a half float upload as zero and do not count.)
pub fn cos_reach(texels_f16: &[[half::f16; 3]], size: u32) -> f32 {
    let theta = texels_f16
        .iter()
        .enumerate()
        .filter(|(_, t)| t.iter().any(|v| v.to_f32() != 0.0))
        .filter_map(|(k, _)| farthest_read(k, size))
        .fold(None, |m: Option<f64>, t| Some(m.map_or(t, |m| m.max(t))));
    match theta {
        None => 2.0,
        Some(t) if t >= std::f64::consts::PI => -2.0,
        Some(t) => t.cos() as f32,
    }
}

/// Bins of a [`Profile`].
pub const PROFILE_BINS: usize = 128;

/// The most an LDT lookup can return (any channel) in any direction whose polar angle θ is at
/// least θ_j, for bins j = 0‥[`PROFILE_BINS`] with cos θ_j = 1 − 2j / PROFILE_BINS (uniform in
/// cos θ: bin 0 is the whole sphere and holds the peak); never increasing with j.
pub type Profile = [f32; PROFILE_BINS];

/// The bin of a direction whose polar angle has cosine `cos_theta` (its θ_j is not past θ).
pub(crate) fn bin(cos_theta: f64) -> usize {
    let j = ((1.0 - cos_theta) * (PROFILE_BINS as f64 / 2.0)).floor();
    (j.max(0.0) as usize).min(PROFILE_BINS - 1)
}

/// The [`Profile`] of a `size × size` LDT layer of `linear` texels as uploaded (f32, rounded up
/// past the half-float rounding, 2⁻¹¹ relative): each texel counts in every bin up to its
/// [`farthest_read`] angle.
pub(crate) fn profile(linear: &[[f32; 3]], size: u32) -> Profile {
    let mut p = [0.0f32; PROFILE_BINS];
    for (k, t) in linear.iter().enumerate() {
        let v = t.iter().fold(0.0f32, |m, c| {
            if c.is_finite() {
                m.max(*c)
            } else {
                f32::INFINITY
            }
        });
        if v <= 0.0 {
            continue;
        }
        let Some(theta) = farthest_read(k, size) else {
            continue;
        };
        let last = bin(theta.cos());
        p[last] = p[last].max(v);
    }
    for j in (0..PROFILE_BINS - 1).rev() {
        p[j] = p[j].max(p[j + 1]);
    }
    p.map(|v| v * (1.0 + 1.0 / 1024.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn f16s(texels: &[[f32; 3]]) -> Vec<[half::f16; 3]> {
        texels.iter().map(|c| c.map(half::f16::from_f32)).collect()
    }

    #[test]
    fn reach_of_a_centre_spot_black_and_full_layers() {
        let n = 8u32;
        let centre = |k: usize| {
            let (i, j) = (k % 8, k / 8);
            if (3..=4).contains(&i) && (3..=4).contains(&j) {
                [1.0; 3]
            } else {
                [0.0; 3]
            }
        };
        let spot: Vec<[f32; 3]> = (0..64).map(centre).collect();
        // The four centre texels sit half a texel from the centre in s and t: ρ = √2/16. With
        // √2 + 1 texels of margin, θ = 2π(√2/16 + (√2 + 1)/8).
        let rho = 2f64.sqrt() / 16.0 + (2f64.sqrt() + 1.0) / 8.0;
        let want = (2.0 * std::f64::consts::PI * rho).cos() as f32;
        assert!((cos_reach(&f16s(&spot), n) - want).abs() < 1e-6);
        assert_eq!(cos_reach(&f16s(&[[0.0; 3]; 64]), n), 2.0);
        assert_eq!(cos_reach(&f16s(&[[0.5; 3]; 64]), n), -2.0);
        // Values too small for a half float upload as zero, so they do not extend the reach.
        let mut tiny = spot.clone();
        tiny[0] = [1e-9; 3];
        assert_eq!(cos_reach(&f16s(&tiny), n), cos_reach(&f16s(&spot), n));
    }

    #[test]
    fn a_profile_bounds_every_lookup_beyond_its_angle_and_is_zero_past_the_reach() {
        // A 64² layer: 8 inside radius 0.1 (θ < 36°), 0.5 out to radius 0.25 (θ < 90°),
        // 0 beyond, and 99 in the corners, which no lookup reads.
        let n = 64u32;
        let texels: Vec<[f32; 3]> = (0..n * n)
            .map(|k| {
                let (i, j) = (f64::from(k % n), f64::from(k / n));
                let rho = ((i + 0.5) / 64.0 - 0.5).hypot((j + 0.5) / 64.0 - 0.5);
                let v = if rho < 0.1 {
                    8.0
                } else if rho < 0.25 {
                    0.5
                } else if rho > 0.54 {
                    99.0
                } else {
                    0.0
                };
                [v as f32, (v * 0.5) as f32, 0.0]
            })
            .collect();
        let p = profile(&texels, n);
        let up = 1.0 + 1.0 / 1024.0;
        assert_eq!(p[0], 8.0 * up, "the peak, not the unread corners");
        assert!(p.windows(2).all(|w| w[0] >= w[1]), "never increasing");
        // Past the spot (36° + the bilinear footprint and one texel, 2π·(√2 + 1)/64 = 13.6°)
        // only 0.5 is left; past 90° + 13.6°, nothing.
        assert_eq!(p[bin(52f64.to_radians().cos())], 0.5 * up);
        assert_eq!(p[bin(105f64.to_radians().cos())], 0.0);
        // Against the CPU's bilinear sampler of the same texels at many directions.
        let ldt = gonio_scene::ldt::Ldt::new(n, texels, Default::default()).unwrap();
        for k in 0..2000 {
            let theta = std::f64::consts::PI * f64::from(k) / 2000.0;
            let phi = f64::from(k) * 2.399;
            let rho = 0.5 * theta / std::f64::consts::PI;
            let (s, t) = (0.5 + rho * phi.cos(), 0.5 - rho * phi.sin());
            let v = ldt.sample_st(s as f32, t as f32);
            let most = v.iter().fold(0.0f32, |m, c| m.max(*c));
            assert!(
                most <= p[bin(theta.cos())],
                "θ = {theta}: {most} > {}",
                p[bin(theta.cos())]
            );
        }
    }
}
