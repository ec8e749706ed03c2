//! The guide layer of `ies2ldt --guide` and `gonio preview --guide`: where the angles lie on an
//! LDT of a given size, to lay over a painting as a layer in an image editor.
//!
//! It draws θ rings every 10° (labelled; 90°, the horizon of a downlight, bold), φ spokes every
//! 15° (labelled; 0° is O), the disc's rim (θ = 180°) and, dashed, the outer edge of the guard
//! ring that the baker fills beyond the rim for bilinear filtering. Every point is placed by
//! [`st_from_angles`], the layout's own angle-to-texel function, so the guide cannot drift from
//! what the sampler reads. The picture is RGBA with a transparent background; [`Guide::over`]
//! draws it over an LDT instead, shown as a PNG sketch stores it (linear, peak = 1, sRGB).

use std::f64::consts::PI;

use gonio_canvas::{Align, Canvas, Format, Rgb, TextStyle, VAlign};

use crate::layout::guard_radius;
use crate::{Error, Ldt, luminance, st_from_angles};

/// Rings and spokes: a cyan that reads over black paint and over white.
pub const LINE: Rgb = [0, 190, 255];
/// Labels.
pub const LABEL: Rgb = [255, 190, 0];
/// The rim and the guard ring.
pub const RIM: Rgb = [255, 60, 160];

/// Degrees between θ rings.
pub const RING_STEP_DEG: u32 = 10;
/// Degrees between φ spokes.
pub const SPOKE_STEP_DEG: u32 = 15;
/// The azimuth of the θ labels, between two spokes so no label sits on a line, and nearly
/// straight down, so the labels of neighbouring rings stack above one another.
pub const THETA_LABEL_PHI_DEG: f64 = -82.5;

/// Stroke width of an ordinary ring or spoke, pixels.
pub const THIN: f64 = 1.0;
/// Stroke width of the 90° ring and the rim, pixels.
pub const BOLD: f64 = 2.5;

/// The guide of an N×N LDT as RGBA pixels.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Guide {
    size: u32,
    rgba: Vec<u8>,
}

/// Pixel position (x right, y down, (0.5, 0.5) the centre of the top-left pixel) of the direction
/// (θ, φ) on an N-pixel image: the texture coordinates times N.
pub fn pixel_of(theta: f64, phi: f64, size: u32) -> (f64, f64) {
    let (s, t) = st_from_angles(theta, phi);
    let n = f64::from(size);
    (s * n, t * n)
}

impl Guide {
    /// The guide alone, on a transparent background.
    pub fn new(size: u32) -> Result<Guide, Error> {
        crate::check_size(u64::from(size))?;
        let rgba = vec![0u8; size as usize * size as usize * 4];
        Ok(Guide::draw(size, rgba))
    }

    /// The guide over `ldt` (same size), the LDT shown as a PNG sketch stores it: linear RGB
    /// divided by the peak luminance, sRGB-encoded, opaque.
    pub fn over(ldt: &Ldt) -> Guide {
        let peak = ldt
            .texels()
            .iter()
            .map(|&t| luminance(t))
            .fold(0.0f32, f32::max);
        let k = if peak > 0.0 { 1.0 / peak } else { 0.0 };
        let mut rgba = Vec::with_capacity(ldt.texels().len() * 4);
        for t in ldt.texels() {
            for c in t {
                let v = crate::formats::png::linear_to_srgb((c * k).clamp(0.0, 1.0));
                rgba.push((v * 255.0).round() as u8);
            }
            rgba.push(255);
        }
        Guide::draw(ldt.size(), rgba)
    }

    fn draw(size: u32, rgba: Vec<u8>) -> Guide {
        // Built from a buffer of exactly size² pixels, so this cannot fail.
        let Ok(mut c) = Canvas::from_buffer(rgba, size, size, Format::Rgba8) else {
            return Guide {
                size,
                rgba: Vec::new(),
            };
        };
        let n = f64::from(size);
        let text = (n / 45.0).clamp(9.0, 28.0) as f32;
        let circle = |theta: f64| -> Vec<(f64, f64)> {
            (0..=360)
                .map(|k| pixel_of(theta, f64::from(k).to_radians(), size))
                .collect()
        };
        // Spokes first, so rings and labels lie over them.
        for k in 0..(360 / SPOKE_STEP_DEG) {
            let phi = f64::from(k * SPOKE_STEP_DEG).to_radians();
            c.line(
                pixel_of(0.0, phi, size),
                pixel_of(PI, phi, size),
                THIN,
                LINE,
            );
        }
        for k in 1..(180 / RING_STEP_DEG) {
            let deg = k * RING_STEP_DEG;
            let width = if deg == 90 { BOLD } else { THIN };
            c.polyline(&circle(f64::from(deg).to_radians()), width, LINE);
        }
        c.polyline(&circle(PI), BOLD, RIM);
        // The guard ring's outer edge: θ = 180° · guard_radius, past the rim.
        let guard: Vec<(f64, f64)> = (0..=720)
            .map(|k| {
                let a = f64::from(k).to_radians() / 2.0;
                let r = 0.5 * n * guard_radius(size);
                (0.5 * n + r * a.cos(), 0.5 * n - r * a.sin())
            })
            .collect();
        c.dashed_polyline(&guard, THIN, [4.0, 3.0], RIM);
        // θ labels on their ring, on one ray between spokes; below 256² every third one, as
        // rings closer than the text's height would run their labels together.
        let phi = THETA_LABEL_PHI_DEG.to_radians();
        let every = if n / 36.0 >= f64::from(text) { 1 } else { 3 };
        for k in (1..(180 / RING_STEP_DEG)).filter(|k| k % every == 0) {
            let deg = k * RING_STEP_DEG;
            let at = pixel_of(f64::from(deg).to_radians(), phi, size);
            let style = TextStyle::new(text, LABEL).anchored(Align::Left, VAlign::Middle);
            c.text((at.0 as f32 + 2.0, at.1 as f32), &format!("{deg}°"), &style);
        }
        // φ labels just inside the rim, centred on their spoke (every third below 256²), but for
        // the spoke the θ labels run beside, which would overlap them.
        let every = if size >= 256 { 1 } else { 3 };
        let beside = |deg: u32| {
            (f64::from(deg) - THETA_LABEL_PHI_DEG.rem_euclid(360.0)).abs() < 10.0 && deg != 270
        };
        for k in (0..(360 / SPOKE_STEP_DEG)).filter(|k| k % every == 0) {
            let deg = k * SPOKE_STEP_DEG;
            if beside(deg) {
                continue;
            }
            let rad = f64::from(deg).to_radians();
            let at = pixel_of(PI * 0.86, rad, size);
            let label = if deg == 0 {
                "φ 0° = O".to_owned()
            } else {
                format!("{deg}°")
            };
            let style = TextStyle::new(text, LABEL).anchored(Align::Centre, VAlign::Middle);
            c.text((at.0 as f32, at.1 as f32), &label, &style);
        }
        Guide {
            size,
            rgba: c.into_inner(),
        }
    }

    /// Side length in pixels.
    pub fn size(&self) -> u32 {
        self.size
    }

    /// RGBA pixels, straight alpha, row-major from the top-left.
    pub fn rgba(&self) -> &[u8] {
        &self.rgba
    }

    /// The pixel at (x, y) as RGBA.
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        let i = (y as usize * self.size as usize + x as usize) * 4;
        [
            self.rgba[i],
            self.rgba[i + 1],
            self.rgba[i + 2],
            self.rgba[i + 3],
        ]
    }

    /// The guide as an 8-bit RGBA PNG file.
    pub fn to_png(&self) -> Result<Vec<u8>, Error> {
        use image::ImageEncoder;
        let mut out = Vec::new();
        image::codecs::png::PngEncoder::new(&mut out)
            .write_image(
                &self.rgba,
                self.size,
                self.size,
                image::ExtendedColorType::Rgba8,
            )
            .map_err(|e| Error::Png(e.to_string()))?;
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Alpha of the pixel whose centre is nearest `p`: a 1 px line through `p` covers it by at
    /// least 1 − √½ (the farthest its centre can be from the line).
    fn alpha_at(g: &Guide, p: (f64, f64)) -> u8 {
        g.pixel(p.0.floor() as u32, p.1.floor() as u32)[3]
    }

    /// Distinct pixels with alpha above half met along the ray at `phi` (radians) between radii
    /// `r0` and `r1` pixels from the centre of a 512² guide.
    fn inked_across(g: &Guide, phi: f64, r0: f64, r1: f64) -> usize {
        let mut seen = std::collections::BTreeSet::new();
        let mut r = r0;
        while r <= r1 {
            let p = (256.0 + r * phi.cos(), 256.0 - r * phi.sin());
            let (x, y) = (p.0.floor() as u32, p.1.floor() as u32);
            if g.pixel(x, y)[3] > 128 {
                seen.insert((x, y));
            }
            r += 0.05;
        }
        seen.len()
    }

    #[test]
    fn rings_lie_where_the_layout_puts_their_angles() {
        let g = Guide::new(512).unwrap();
        // Azimuths between spokes and away from the label rays.
        for phi_deg in [7.5f64, 52.5, 97.5, 172.5, 217.5, 322.5] {
            let phi = phi_deg.to_radians();
            for deg in (10..180).step_by(10) {
                let on = pixel_of(f64::from(deg).to_radians(), phi, 512);
                assert!(alpha_at(&g, on) > 60, "ring {deg}° at φ {phi_deg}°: {on:?}");
                // 2° (2.8 px) either side nothing is drawn (near the centre the spokes crowd in).
                for d in [-2.0, 2.0]
                    .into_iter()
                    .filter(|d| f64::from(deg) + d > 15.0)
                {
                    let off = pixel_of((f64::from(deg) + d).to_radians(), phi, 512);
                    assert_eq!(alpha_at(&g, off), 0, "{d}° off ring {deg}° at φ {phi_deg}°");
                }
            }
        }
    }

    #[test]
    fn spokes_lie_where_the_layout_puts_their_angles() {
        let g = Guide::new(512).unwrap();
        for k in 0..24 {
            let phi = f64::from(k * 15).to_radians();
            for theta_deg in [25.0f64, 65.0, 115.0, 145.0] {
                let theta = theta_deg.to_radians();
                let on = pixel_of(theta, phi, 512);
                assert!(alpha_at(&g, on) > 60, "spoke {}° at θ {theta_deg}°", k * 15);
                // Half-way to the next spoke, unless that is the ray the θ labels sit on.
                let mid = f64::from(k * 15) + 7.5 - 360.0;
                if (mid - THETA_LABEL_PHI_DEG).abs() > 1e-9 {
                    let off = pixel_of(theta, phi + 7.5f64.to_radians(), 512);
                    assert_eq!(alpha_at(&g, off), 0, "between spokes past {}°", k * 15);
                }
            }
        }
    }

    #[test]
    fn thirty_and_ninety_degrees_by_hand() {
        // 512 px: θ = 180° is the inscribed circle, radius 256 px about (256, 256), so
        // θ = 30° is 256/6 = 42.67 px from the centre and θ = 90° is 128 px.
        let g = Guide::new(512).unwrap();
        let phi = 7.5f64.to_radians();
        let at = |r: f64| (256.0 + r * phi.cos(), 256.0 - r * phi.sin());
        assert!(alpha_at(&g, at(42.67)) > 60);
        assert_eq!(alpha_at(&g, at(42.67 + 3.0)), 0);
        assert_eq!(alpha_at(&g, at(42.67 - 3.0)), 0);
        assert!(alpha_at(&g, at(128.0)) > 60);
        assert_eq!(alpha_at(&g, at(128.0 + 4.0)), 0);
        assert_eq!(alpha_at(&g, at(128.0 - 4.0)), 0);
        // 90° is bold (2.5 px), 30° is not (1 px).
        let bold = inked_across(&g, phi, 124.0, 132.0);
        let thin = inked_across(&g, phi, 38.67, 46.67);
        assert!(bold >= 2 && bold > thin, "90°: {bold} px, 30°: {thin} px");
        // The spoke φ = 0 runs right along t = 0.5, between rows 255 and 256.
        assert!(g.pixel(300, 255)[3] > 60 && g.pixel(300, 256)[3] > 60);
    }

    #[test]
    fn background_is_transparent_and_the_png_round_trips() {
        let g = Guide::new(64).unwrap();
        assert_eq!(g.pixel(0, 0), [0, 0, 0, 0]);
        let png = g.to_png().unwrap();
        let back = image::load_from_memory(&png).unwrap().into_rgba8();
        assert_eq!(back.as_raw(), g.rgba());
        assert!(Guide::new(8).is_err());
    }

    #[test]
    fn over_an_ldt_is_opaque_and_keeps_the_guide() {
        let opts = crate::BakeOptions {
            size: 64,
            samples: 2,
            source: None,
        };
        let ldt = Ldt::bake_fn(|theta, _| (PI - theta).max(0.0), &opts);
        let g = Guide::over(&ldt);
        // Centre: the peak, white under the spokes' crossing; a far corner: black, opaque.
        assert_eq!(g.pixel(1, 1), [0, 0, 0, 255]);
        let p = pixel_of(PI / 2.0, 7.5f64.to_radians(), 64);
        assert_eq!(&g.pixel(p.0 as u32, p.1 as u32)[..3], &LINE);
    }
}
