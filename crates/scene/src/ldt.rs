//! The bridge to the Light Distribution Texture crate: decoding, baking photometric files (IES
//! or EULUMDAT) and resampling every LDT to the one size of the GPU texture array.

pub use gonio_ldt::{BakeOptions, Format, Ldt, Metadata, luminance, st_from_angles};

/// Parses a photometric file, IES or EULUMDAT (told apart by content, EULUMDAT with its first
/// lamp set), and bakes it into a `size × size` LDT (4 × 4 supersamples per texel), the size of
/// the texture array, so the GPU sees the bake without a second resampling.
pub fn bake_photometry(
    bytes: &[u8],
    source: &str,
    size: u32,
) -> Result<Ldt, gonio_photometry::Error> {
    let dist = gonio_photometry::read(bytes)?.distribution();
    let opts = BakeOptions {
        size,
        samples: 4,
        source: Some(source.to_string()),
    };
    Ok(Ldt::bake_fn(|theta, phi| dist.intensity(theta, phi), &opts))
}

/// The texels of `ldt` resampled to `size × size` with the bilinear filter the GPU uses (the
/// LDT's own [`Ldt::sample_st`]) at the new texel centres; a copy when the size already matches.
pub fn resample(ldt: &Ldt, size: u32) -> Vec<[f32; 3]> {
    if ldt.size() == size {
        return ldt.texels().to_vec();
    }
    let n = size as f32;
    let mut out = Vec::with_capacity((size * size) as usize);
    for j in 0..size {
        let t = (j as f32 + 0.5) / n;
        for i in 0..size {
            out.push(ldt.sample_st((i as f32 + 0.5) / n, t));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resampling_a_linear_ramp_keeps_it_linear() {
        // A ramp in s is reproduced exactly by bilinear filtering away from the clamped border.
        let n = 16u32;
        let texels = (0..n * n)
            .map(|k| [((k % n) as f32 + 0.5) / n as f32; 3])
            .collect();
        let ldt = Ldt::new(n, texels, Metadata::default()).unwrap();
        let out = resample(&ldt, 40);
        for i in 8..32u32 {
            let s = (i as f32 + 0.5) / 40.0;
            assert!((out[(5 * 40 + i) as usize][0] - s).abs() < 1e-5, "{i}");
        }
        assert_eq!(resample(&ldt, 16), ldt.texels());
    }
}
