//! TEMPORARY stand-in for the `gonio-ldt` crate while it is written in parallel: the subset of its
//! contract the renderer uses (texels, candela scale, the CPU bilinear sampler, HDR decoding).
//! It is replaced by the real crate as soon as that lands in main.
#![allow(dead_code)]

use image::ImageDecoder;

/// See `gonio_ldt::Metadata`.
#[derive(Clone, Debug, PartialEq)]
pub struct Metadata {
    /// Candela for Y = 1.
    pub candela_scale: f64,
    /// Source file.
    pub source: Option<String>,
    /// Flux.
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

/// See `gonio_ldt::Format`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Radiance.
    Hdr,
    /// OpenEXR.
    Exr,
    /// PNG.
    Png,
}

impl Format {
    /// From a file extension.
    pub fn from_extension(ext: &str) -> Option<Format> {
        match ext.to_ascii_lowercase().as_str() {
            "hdr" => Some(Format::Hdr),
            "exr" => Some(Format::Exr),
            "png" => Some(Format::Png),
            _ => None,
        }
    }
}

/// See `gonio_ldt::Ldt`.
#[derive(Clone, Debug, PartialEq)]
pub struct Ldt {
    size: u32,
    texels: Vec<[f32; 3]>,
    /// Metadata.
    pub meta: Metadata,
}

/// Errors of the shim.
#[derive(Debug)]
pub struct Error(pub String);

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

/// Rec.709 luminance.
pub fn luminance(rgb: [f32; 3]) -> f32 {
    0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2]
}

/// The layout.
pub fn st_from_angles(theta: f64, phi: f64) -> (f64, f64) {
    let r = 0.5 * theta / std::f64::consts::PI;
    (0.5 + r * phi.cos(), 0.5 - r * phi.sin())
}

impl Ldt {
    /// New.
    pub fn new(size: u32, texels: Vec<[f32; 3]>, meta: Metadata) -> Result<Ldt, Error> {
        if size < 2 || texels.len() != (size * size) as usize {
            return Err(Error(format!("bad size {size}")));
        }
        Ok(Ldt { size, texels, meta })
    }
    /// Size.
    pub fn size(&self) -> u32 {
        self.size
    }
    /// Texels.
    pub fn texels(&self) -> &[[f32; 3]] {
        &self.texels
    }
    fn texel(&self, x: u32, y: u32) -> [f32; 3] {
        self.texels[(y * self.size + x) as usize]
    }
    /// Decode (HDR only in the shim).
    pub fn decode(bytes: &[u8], format: Format) -> Result<Ldt, Error> {
        if format != Format::Hdr {
            return Err(Error("only .hdr until gonio-ldt lands".into()));
        }
        let dec = image::codecs::hdr::HdrDecoder::new(std::io::Cursor::new(bytes))
            .map_err(|e| Error(e.to_string()))?;
        let (w, h) = dec.dimensions();
        if w != h {
            return Err(Error("not square".into()));
        }
        let img = image::DynamicImage::from_decoder(dec)
            .map_err(|e| Error(e.to_string()))?
            .into_rgb32f();
        let texels = img.pixels().map(|p| p.0).collect();
        Ldt::new(w, texels, Metadata::default())
    }
    /// Bilinear as wgpu.
    pub fn sample_st(&self, s: f32, t: f32) -> [f32; 3] {
        let n = self.size as f32;
        let u = s * n - 0.5;
        let v = t * n - 0.5;
        let (u0, v0) = (u.floor(), v.floor());
        let (fu, fv) = (u - u0, v - v0);
        let last = self.size as i64 - 1;
        let c = |i: f32| (i as i64).clamp(0, last) as u32;
        let (a, b) = (self.texel(c(u0), c(v0)), self.texel(c(u0 + 1.0), c(v0)));
        let (cc, d) = (
            self.texel(c(u0), c(v0 + 1.0)),
            self.texel(c(u0 + 1.0), c(v0 + 1.0)),
        );
        let mut out = [0.0f32; 3];
        for k in 0..3 {
            let top = a[k] + (b[k] - a[k]) * fu;
            let bottom = cc[k] + (d[k] - cc[k]) * fu;
            out[k] = top + (bottom - top) * fv;
        }
        out
    }
    /// Sample by direction.
    pub fn sample(&self, dir: [f64; 3], aim: [f64; 3], orient: [f64; 3]) -> [f32; 3] {
        let s = glam::DVec3::from(aim).normalize();
        let o = glam::DVec3::from(orient);
        let o = (o - s * o.dot(s)).normalize();
        let p = o.cross(s);
        let d = glam::DVec3::from(dir).normalize();
        let (x, y, z) = (d.dot(o), d.dot(p), d.dot(s));
        let theta = (x * x + y * y).sqrt().atan2(z);
        let (st, tt) = st_from_angles(theta, y.atan2(x));
        self.sample_st(st as f32, tt as f32)
    }
    /// Intensity.
    pub fn intensity(&self, dir: [f64; 3], aim: [f64; 3], orient: [f64; 3]) -> f64 {
        self.meta.candela_scale * luminance(self.sample(dir, aim, orient)) as f64
    }
}
