//! Light Distribution Textures (LDTs): a luminaire's luminous intensity over the whole sphere,
//! stored as a square polar HDR image that a GPU samples with one bilinear texture lookup.
//!
//! The layout (`polar-equidistant-v1`, see [`layout`]) puts the main axis S at the image centre
//! and θ = 180° on the inscribed circle; the azimuth φ runs counter-clockwise from the right.
//! Texels hold linear RGB; the intensity of a direction is `candela_scale · Y(rgb)`.
//!
//! This crate bakes LDTs from a photometric [`gonio_photometry::Distribution`] or any closure,
//! samples them on the CPU exactly as wgpu's `Linear` filter with clamp-to-edge does, integrates
//! their flux, and reads and writes `.hdr` (Radiance RGBE), `.exr` (OpenEXR) and `.png`.
//! It takes and returns bytes; the file system belongs to the callers.

mod bake;
pub mod diagram;
mod error;
pub mod figures;
mod formats;
pub mod guide;
mod kind;
pub mod layout;

pub use bake::BakeOptions;
pub use error::Error;
pub use kind::{Kind, kind_of};
pub use layout::{Frame, LAYOUT, angles_from_st, luminance, st_from_angles};

use std::f64::consts::PI;

/// The smallest side length an LDT may have.
pub const MIN_SIZE: u32 = 16;
/// The largest side length an LDT may have (8192² linear RGB f32 texels are 768 MiB); files
/// claiming more are refused before anything is allocated.
pub const MAX_SIZE: u32 = 8192;

/// What an LDT says about itself beyond its texels. The same names are used in every format:
/// `GONIO_CANDELA_SCALE`, `GONIO_SOURCE`, `GONIO_FLUX_LM` (and `GONIO_LAYOUT`, which is implied).
/// A file may give `GONIO_LUMENS` instead of `GONIO_CANDELA_SCALE`: the scale is then set on
/// reading so that the texels' flux is those lumens.
#[derive(Clone, Debug, PartialEq)]
pub struct Metadata {
    /// Candela for a texel of luminance Y = 1.0; 1.0 when the file does not say.
    pub candela_scale: f64,
    /// The file the LDT was made from (e.g. `"downlight.ies"`), if known.
    pub source: Option<String>,
    /// The luminaire's flux in lumens as its source states it (for a bake, the photometry's
    /// zonal flux), if known. [`Ldt::flux`] recomputes it from the texels.
    pub flux_lm: Option<f64>,
}

impl Default for Metadata {
    fn default() -> Self {
        Metadata {
            candela_scale: 1.0,
            source: None,
            flux_lm: None,
        }
    }
}

/// The image file formats an LDT can be read from and written to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Format {
    /// Radiance RGBE (`.hdr`), run-length encoded on write; flat or RLE on read.
    Hdr,
    /// OpenEXR (`.exr`): 32-bit float RGB on write; half or float, RGB, RGBA or Y on read.
    Exr,
    /// PNG (`.png`), 8 or 16 bit sRGB: for sketches. No metadata, values limited to [0, 1].
    Png,
}

impl Format {
    /// The format for a file extension (without the dot, any case): `hdr`/`pic`, `exr`, `png`.
    pub fn from_extension(ext: &str) -> Option<Format> {
        match ext.to_ascii_lowercase().as_str() {
            "hdr" | "pic" | "rgbe" => Some(Format::Hdr),
            "exr" => Some(Format::Exr),
            "png" => Some(Format::Png),
            _ => None,
        }
    }

    /// The format whose signature starts `bytes`, if any.
    pub fn sniff(bytes: &[u8]) -> Option<Format> {
        if bytes.starts_with(b"#?") {
            Some(Format::Hdr)
        } else if bytes.starts_with(&[0x76, 0x2f, 0x31, 0x01]) {
            Some(Format::Exr)
        } else if bytes.starts_with(b"\x89PNG\r\n\x1a\n") {
            Some(Format::Png)
        } else {
            None
        }
    }

    /// The format's name: `"Radiance HDR"`, `"OpenEXR"` or `"PNG"`.
    pub fn name(self) -> &'static str {
        match self {
            Format::Hdr => "Radiance HDR",
            Format::Exr => "OpenEXR",
            Format::Png => "PNG",
        }
    }

    /// The usual file extension, without the dot.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Hdr => "hdr",
            Format::Exr => "exr",
            Format::Png => "png",
        }
    }
}

/// A Light Distribution Texture: N×N linear RGB texels, row-major, row 0 at the top (t = 0).
#[derive(Clone, Debug, PartialEq)]
pub struct Ldt {
    size: u32,
    texels: Vec<[f32; 3]>,
    /// Candela scale, source and flux.
    pub meta: Metadata,
}

impl Ldt {
    /// Builds an LDT from `size × size` texels (row-major, top row first).
    ///
    /// Fails when the size is outside [`MIN_SIZE`]..=[`MAX_SIZE`], the texel count is not
    /// `size²`, a value is negative or not finite, or the candela scale is not finite and
    /// positive.
    pub fn new(size: u32, texels: Vec<[f32; 3]>, meta: Metadata) -> Result<Ldt, Error> {
        check_size(u64::from(size))?;
        let expected = (size as usize) * (size as usize);
        if texels.len() != expected {
            return Err(Error::TexelCount {
                size,
                expected,
                got: texels.len(),
            });
        }
        if !(meta.candela_scale.is_finite() && meta.candela_scale > 0.0) {
            return Err(Error::BadScale(meta.candela_scale));
        }
        for (k, rgb) in texels.iter().enumerate() {
            for &value in rgb {
                // `-0.0 >= 0.0` holds, so a signed zero from an editor is accepted.
                if !(value.is_finite() && value >= 0.0) {
                    return Err(Error::BadTexel {
                        x: (k % size as usize) as u32,
                        y: (k / size as usize) as u32,
                        value,
                    });
                }
            }
        }
        Ok(Ldt { size, texels, meta })
    }

    /// The side length N.
    pub fn size(&self) -> u32 {
        self.size
    }

    /// The N² texels, row-major, top row first.
    pub fn texels(&self) -> &[[f32; 3]] {
        &self.texels
    }

    /// The texel in column `x`, row `y` (row 0 at the top).
    pub fn texel(&self, x: u32, y: u32) -> [f32; 3] {
        self.texels[y as usize * self.size as usize + x as usize]
    }

    /// Decodes an LDT from the bytes of a file in `format`.
    pub fn decode(bytes: &[u8], format: Format) -> Result<Ldt, Error> {
        match format {
            Format::Hdr => formats::hdr::decode(bytes),
            Format::Exr => formats::openexr::decode(bytes),
            Format::Png => formats::png::decode(bytes),
        }
    }

    /// Encodes this LDT as the bytes of a file in `format`, metadata included (not for PNG).
    pub fn encode(&self, format: Format) -> Result<Vec<u8>, Error> {
        match format {
            Format::Hdr => formats::hdr::encode(self),
            Format::Exr => formats::openexr::encode(self),
            Format::Png => formats::png::encode(self),
        }
    }

    /// Bilinear sample at texture coordinates (s, t), computed as wgpu's `Linear` filter with
    /// `ClampToEdge` addressing does: texel centres at (i + 0.5)/N, the four nearest centres
    /// weighted by the fractional position, indices clamped to the image. Computed in f32 like
    /// the GPU. Non-finite coordinates give black.
    pub fn sample_st(&self, s: f32, t: f32) -> [f32; 3] {
        if !(s.is_finite() && t.is_finite()) {
            return [0.0; 3];
        }
        let n = self.size as f32;
        let u = s * n - 0.5;
        let v = t * n - 0.5;
        let u0 = u.floor();
        let v0 = v.floor();
        let fu = u - u0;
        let fv = v - v0;
        let last = self.size as i64 - 1;
        let clamp = |i: f32| (i as i64).clamp(0, last) as u32;
        let (x0, x1) = (clamp(u0), clamp(u0 + 1.0));
        let (y0, y1) = (clamp(v0), clamp(v0 + 1.0));
        let (a, b) = (self.texel(x0, y0), self.texel(x1, y0));
        let (c, d) = (self.texel(x0, y1), self.texel(x1, y1));
        let mut out = [0.0f32; 3];
        for k in 0..3 {
            let top = a[k] + (b[k] - a[k]) * fu;
            let bottom = c[k] + (d[k] - c[k]) * fu;
            out[k] = top + (bottom - top) * fv;
        }
        out
    }

    /// Bilinear sample for the direction at polar angle `theta` from S and azimuth `phi` from O.
    pub fn sample_angles(&self, theta: f64, phi: f64) -> [f32; 3] {
        let (s, t) = st_from_angles(theta, phi);
        self.sample_st(s as f32, t as f32)
    }

    /// Bilinear sample (linear RGB, Y = 1.0 means `candela_scale` cd) for `dir`, a direction
    /// from the light outwards, with the luminaire's main axis `aim` (S) and orientation
    /// `orient` (O, made orthogonal to S). Vectors need not be unit length. A zero direction,
    /// a zero aim or an orientation parallel to the aim gives black: the direction is undefined.
    pub fn sample(&self, dir: [f64; 3], aim: [f64; 3], orient: [f64; 3]) -> [f32; 3] {
        match Frame::new(aim, orient).and_then(|f| f.angles(dir)) {
            Some((theta, phi)) => self.sample_angles(theta, phi),
            None => [0.0; 3],
        }
    }

    /// Luminous intensity in candela toward `dir`: `candela_scale · Y(sample)`.
    pub fn intensity(&self, dir: [f64; 3], aim: [f64; 3], orient: [f64; 3]) -> f64 {
        self.meta.candela_scale * f64::from(luminance(self.sample(dir, aim, orient)))
    }

    /// Luminous intensity in candela at `(θ, φ)`.
    pub fn intensity_angles(&self, theta: f64, phi: f64) -> f64 {
        self.meta.candela_scale * f64::from(luminance(self.sample_angles(theta, phi)))
    }

    /// The candela scale that makes [`Ldt::flux`] equal `lumens`, or `None` when the texels
    /// hold no light (or `lumens` is not finite and ≥ 0).
    pub fn scale_for_lumens(&self, lumens: f64) -> Option<f64> {
        let per_unit_scale = self.flux() / self.meta.candela_scale;
        (lumens.is_finite() && lumens >= 0.0 && per_unit_scale > 0.0)
            .then(|| lumens / per_unit_scale)
    }

    /// Total luminous flux in lumens, integrated from the texels over the sphere.
    ///
    /// In the equidistant polar map a texture area dA covers the solid angle
    /// dΩ = 4π² · (sin θ / θ) · dA, so each texel whose centre lies in the disc contributes
    /// `candela_scale · Y · 4π²/N² · sin θ/θ` (midpoint rule; the weight falls to zero at the rim,
    /// so the staircase edge of the disc costs almost nothing).
    pub fn flux(&self) -> f64 {
        self.flux_within(PI)
    }

    /// The flux, as [`Ldt::flux`] integrates it, of the directions less than `theta_max` from S:
    /// `flux_within(π/2)` is what a downlight sends below its horizon.
    pub fn flux_within(&self, theta_max: f64) -> f64 {
        let n = self.size;
        let area = 4.0 * PI * PI / f64::from(n) / f64::from(n);
        let mut sum = 0.0;
        for y in 0..n {
            let t = layout::texel_centre(y, n);
            let mut row = 0.0;
            for x in 0..n {
                let s = layout::texel_centre(x, n);
                let (theta, _) = angles_from_st(s, t);
                if theta > PI || theta >= theta_max {
                    continue;
                }
                let y_lum = f64::from(luminance(self.texel(x, y)));
                let w = if theta < 1e-9 {
                    1.0
                } else {
                    theta.sin() / theta
                };
                row += y_lum * w;
            }
            sum += row;
        }
        self.meta.candela_scale * area * sum
    }
}

/// Checks a side length against [`MIN_SIZE`] and [`MAX_SIZE`].
pub(crate) fn check_size(size: u64) -> Result<u32, Error> {
    if size < u64::from(MIN_SIZE) || size > u64::from(MAX_SIZE) {
        return Err(Error::Size {
            size,
            min: MIN_SIZE,
            max: MAX_SIZE,
        });
    }
    Ok(size as u32)
}

/// Checks claimed file dimensions before anything is allocated: absurd, non-square, too small.
pub(crate) fn check_dimensions(
    format: &'static str,
    width: u64,
    height: u64,
) -> Result<u32, Error> {
    if width > u64::from(MAX_SIZE) || height > u64::from(MAX_SIZE) {
        return Err(Error::TooLarge {
            format,
            width,
            height,
            max: MAX_SIZE,
        });
    }
    if width != height {
        return Err(Error::NotSquare { width, height });
    }
    check_size(width)
}

#[cfg(test)]
mod tests;
