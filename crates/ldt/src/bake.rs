//! Baking: filling an LDT from a function of direction, supersampled, rows in parallel.

use rayon::prelude::*;

use crate::layout::{self, angles_from_st, wrap_angles};
use crate::{Ldt, MAX_SIZE, MIN_SIZE, Metadata};

/// How to bake an LDT.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BakeOptions {
    /// Side length N (clamped to [`MIN_SIZE`]..=[`MAX_SIZE`]); 512 by default.
    pub size: u32,
    /// Supersamples per texel along each axis (`samples²` per texel, clamped to 1..=16); 4 by
    /// default, so that a beam narrower than a texel is averaged instead of aliased.
    pub samples: u32,
    /// Name of the file the distribution came from, stored as `GONIO_SOURCE`.
    pub source: Option<String>,
}

impl Default for BakeOptions {
    fn default() -> Self {
        BakeOptions {
            size: 512,
            samples: 4,
            source: None,
        }
    }
}

impl Ldt {
    /// Bakes the photometric distribution `dist`: texel values are its intensity averaged over
    /// each texel, normalised so the brightest texel has Y = 1.0; `candela_scale` is that
    /// brightest value in candela and `flux_lm` the photometry's own (zonal) flux.
    pub fn bake(dist: &gonio_photometry::Distribution, opts: &BakeOptions) -> Ldt {
        let mut ldt = Ldt::bake_fn(|theta, phi| dist.intensity(theta, phi), opts);
        ldt.meta.flux_lm = Some(dist.flux());
        ldt
    }

    /// Bakes `f(θ, φ)`, an intensity in candela (θ from S in [0, π], φ from O, radians), into a
    /// monochrome LDT (R = G = B), normalised so the brightest texel is 1.0 and
    /// `candela_scale` holds its candela. `flux_lm` is set to [`Ldt::flux`] of the result.
    ///
    /// Each texel is the mean of `samples²` evaluations on a regular grid inside it. Texels
    /// whose centre lies in the disc, or in a one-texel guard ring outside it (which holds the
    /// continuation through θ = π, see [`layout::wrap_angles`]), are baked; the rest are 0.
    /// Negative or non-finite values of `f` count as 0. An all-dark result has scale 1.
    pub fn bake_fn(f: impl Fn(f64, f64) -> f64 + Sync, opts: &BakeOptions) -> Ldt {
        let n = opts.size.clamp(MIN_SIZE, MAX_SIZE);
        let k = opts.samples.clamp(1, 16);
        let guard = layout::guard_radius(n);
        let nf = f64::from(n);
        let kf = f64::from(k);
        let mut values = vec![0.0f64; n as usize * n as usize];
        values
            .par_chunks_mut(n as usize)
            .enumerate()
            .for_each(|(y, row)| {
                let y = y as u32;
                let tc = layout::texel_centre(y, n);
                for (x, out) in row.iter_mut().enumerate() {
                    let x = x as u32;
                    if layout::disc_radius(layout::texel_centre(x, n), tc) > guard {
                        continue;
                    }
                    let mut sum = 0.0;
                    for b in 0..k {
                        let t = (f64::from(y) + (f64::from(b) + 0.5) / kf) / nf;
                        for a in 0..k {
                            let s = (f64::from(x) + (f64::from(a) + 0.5) / kf) / nf;
                            let (theta, phi) = angles_from_st(s, t);
                            let (theta, phi) = wrap_angles(theta, phi);
                            let v = f(theta.min(std::f64::consts::PI), phi);
                            if v.is_finite() && v > 0.0 {
                                sum += v;
                            }
                        }
                    }
                    *out = sum / (kf * kf);
                }
            });
        let max = values.iter().copied().fold(0.0f64, f64::max);
        let scale = if max > 0.0 { max } else { 1.0 };
        let texels = values
            .iter()
            .map(|&v| {
                let y = (v / scale) as f32;
                [y, y, y]
            })
            .collect();
        let mut ldt = Ldt {
            size: n,
            texels,
            meta: Metadata {
                candela_scale: scale,
                source: opts.source.clone(),
                flux_lm: None,
            },
        };
        ldt.meta.flux_lm = Some(ldt.flux());
        ldt
    }
}
