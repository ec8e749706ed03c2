//! False colour: illuminance in lux shown as labelled colour bands, with a legend.
//!
//! Bands are logarithmic (by default each band spans a factor of 2, ten bands cover 1024:1),
//! because the eye and lighting criteria both work in ratios. The top edge is the frame's highest
//! illuminance rounded up to 1, 2 or 5 × 10ⁿ unless the user fixes it, so legends of different
//! renders are comparable when `max_lux` is given.

use crate::image::HdrImage;

/// The band colours from lowest to highest, 8-bit sRGB.
const PALETTE_SRGB: [[u8; 3]; 10] = [
    [35, 23, 130],
    [45, 90, 220],
    [30, 160, 230],
    [30, 200, 180],
    [60, 220, 100],
    [170, 230, 50],
    [250, 210, 40],
    [250, 140, 30],
    [230, 60, 20],
    [160, 10, 10],
];
/// The colour below the lowest band, 8-bit sRGB.
const BELOW_SRGB: [u8; 3] = [20, 20, 20];

/// False-colour options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FalseColour {
    /// Top of the scale in lux; `None` takes the frame's maximum, rounded up to 1-2-5.
    pub max_lux: Option<f64>,
    /// Number of bands (1..=16).
    pub bands: u32,
    /// Width of a band in stops (log2 units); 1 = each band doubles.
    pub log2_step: f64,
}

impl Default for FalseColour {
    fn default() -> Self {
        FalseColour {
            max_lux: None,
            bands: 10,
            log2_step: 1.0,
        }
    }
}

/// A concrete scale: band `k` (0-based) covers `[min_lux · 2^(k·step), min_lux · 2^((k+1)·step))`.
#[derive(Debug, Clone, PartialEq)]
pub struct Scale {
    /// Lower edge of the first band, lux.
    pub min_lux: f64,
    /// Band width in stops.
    pub log2_step: f64,
    /// Number of bands.
    pub bands: u32,
}

/// Rounds up to 1, 2 or 5 times a power of ten.
pub fn nice_ceil(x: f64) -> f64 {
    if !(x.is_finite() && x > 0.0) {
        return 1.0;
    }
    let p = 10f64.powf(x.log10().floor());
    for m in [1.0, 2.0, 5.0, 10.0] {
        if m * p >= x * (1.0 - 1e-12) {
            return m * p;
        }
    }
    10.0 * p
}

fn srgb_to_linear(c: u8) -> f32 {
    let c = c as f32 / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

impl FalseColour {
    /// The scale for a frame: the top edge from `max_lux` or the frame's brightest pixel.
    pub fn scale_for(&self, illuminance: &HdrImage) -> Scale {
        let bands = self.bands.clamp(1, 16);
        let step = if self.log2_step.is_finite() && self.log2_step > 0.0 {
            self.log2_step
        } else {
            1.0
        };
        let max = self
            .max_lux
            .filter(|m| m.is_finite() && *m > 0.0)
            .unwrap_or_else(|| {
                let m = illuminance
                    .pixels
                    .iter()
                    .filter(|p| p[3] > 0.0)
                    .map(|p| crate::colour::luminance([p[0] as f64, p[1] as f64, p[2] as f64]))
                    .fold(0.0f64, f64::max);
                nice_ceil(m)
            });
        Scale {
            min_lux: max / 2f64.powf(bands as f64 * step),
            log2_step: step,
            bands,
        }
    }
}

impl Scale {
    /// The band edges in lux, lowest first (`bands + 1` values).
    pub fn edges(&self) -> Vec<f64> {
        (0..=self.bands)
            .map(|k| self.min_lux * 2f64.powf(k as f64 * self.log2_step))
            .collect()
    }

    /// The band a photometric illuminance falls in: `None` below the scale, the top band above it.
    pub fn band_of(&self, lux: f64) -> Option<u32> {
        if lux.is_nan() || lux <= 0.0 {
            return None;
        }
        let b = ((lux.log2() - self.min_lux.log2()) / self.log2_step).floor();
        if b < 0.0 {
            None
        } else {
            Some((b as u32).min(self.bands.max(1) - 1))
        }
    }

    /// 8-bit sRGB colour of palette slot `k`: 0 is "below the scale", `k ≥ 1` is band `k − 1`.
    pub fn colour_srgb8(&self, k: usize) -> [u8; 3] {
        if k == 0 {
            return BELOW_SRGB;
        }
        let band = (k - 1).min(self.bands.max(1) as usize - 1);
        // Spread the bands evenly over the palette.
        let x = if self.bands <= 1 {
            0.0
        } else {
            band as f32 / (self.bands - 1) as f32 * 9.0
        };
        let i = (x.floor() as usize).min(8);
        let f = x - i as f32;
        let (a, b) = (PALETTE_SRGB[i], PALETTE_SRGB[i + 1]);
        [0, 1, 2].map(|c| (a[c] as f32 + (b[c] as f32 - a[c] as f32) * f).round() as u8)
    }

    /// Linear colour of palette slot `k` (what the shader writes into an sRGB target).
    pub fn colour(&self, k: usize) -> [f32; 3] {
        self.colour_srgb8(k).map(srgb_to_linear)
    }
}

/// Formats a lux value for a legend label: three significant figures at most, `k` for thousands.
pub fn format_lux(v: f64) -> String {
    if v >= 10000.0 {
        format!("{:.0}k", v / 1000.0)
    } else if v >= 100.0 {
        format!("{v:.0}")
    } else if v >= 10.0 {
        format!("{v:.1}")
    } else if v >= 1.0 {
        format!("{v:.2}")
    } else {
        format!("{v:.3}")
    }
}

/// 5×7 glyphs, one row per byte, bit 4 the leftmost pixel.
fn glyph(c: char) -> [u8; 7] {
    match c {
        '0' => [0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E],
        '1' => [0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E],
        '2' => [0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F],
        '3' => [0x1E, 0x01, 0x01, 0x0E, 0x01, 0x01, 0x1E],
        '4' => [0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02],
        '5' => [0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E],
        '6' => [0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E],
        '7' => [0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08],
        '8' => [0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E],
        '9' => [0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C],
        '.' => [0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C],
        'l' => [0x0C, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E],
        'u' => [0x00, 0x00, 0x11, 0x11, 0x11, 0x13, 0x0D],
        'x' => [0x00, 0x00, 0x11, 0x0A, 0x04, 0x0A, 0x11],
        'k' => [0x10, 0x10, 0x12, 0x14, 0x18, 0x14, 0x12],
        '<' => [0x02, 0x04, 0x08, 0x10, 0x08, 0x04, 0x02],
        _ => [0; 7],
    }
}

/// An RGBA8 image being drawn on.
pub struct Canvas<'a> {
    /// Pixels, row-major from the top-left, 4 bytes each.
    pub rgba: &'a mut [u8],
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
}

impl Canvas<'_> {
    /// Blends `rgb` with opacity `alpha` over the rectangle [x0, x1) × [y0, y1), clipped.
    pub fn fill(&mut self, (x0, y0): (i64, i64), (x1, y1): (i64, i64), rgb: [u8; 3], alpha: f32) {
        let (w, h) = (self.width as i64, self.height as i64);
        for y in y0.max(0)..y1.min(h) {
            for x in x0.max(0)..x1.min(w) {
                let i = ((y * w + x) * 4) as usize;
                for (dst, &src) in self.rgba[i..i + 3].iter_mut().zip(&rgb) {
                    *dst = (*dst as f32 * (1.0 - alpha) + src as f32 * alpha).round() as u8;
                }
                self.rgba[i + 3] = 255;
            }
        }
    }

    /// Draws `text` with its top-left corner at `(x, y)`, each font pixel `px` image pixels.
    pub fn text(&mut self, (x, y): (i64, i64), px: i64, text: &str, rgb: [u8; 3]) {
        for (n, c) in text.chars().enumerate() {
            let g = glyph(c);
            let gx = x + n as i64 * 6 * px;
            for (row, bits) in g.iter().enumerate() {
                for col in 0..5 {
                    if bits & (0x10 >> col) != 0 {
                        let (cx, cy) = (gx + col * px, y + row as i64 * px);
                        self.fill((cx, cy), (cx + px, cy + px), rgb, 1.0);
                    }
                }
            }
        }
    }
}

/// Draws the legend (band swatches labelled with their lower edge in lux, highest at the top,
/// "<" the scale's minimum at the bottom) in a panel at the top right of an RGBA8 image.
pub fn draw_legend(rgba: &mut [u8], width: u32, height: u32, scale: &Scale) {
    if rgba.len() < (width as usize) * (height as usize) * 4 {
        return;
    }
    let mut canvas = Canvas {
        rgba,
        width,
        height,
    };
    let px = (height as i64 / 240).clamp(1, 4);
    let margin = 4 * px;
    let rows = scale.bands as i64 + 2; // title, bands, "below"
    let row_h = ((height as i64 - 2 * margin) / rows).clamp(7 * px + 2, 12 * px);
    let edges = scale.edges();
    let labels: Vec<String> = (0..scale.bands as usize)
        .rev()
        .map(|k| format_lux(edges[k]))
        .chain(std::iter::once(format!("<{}", format_lux(edges[0]))))
        .collect();
    let chars = labels
        .iter()
        .map(|l| l.chars().count())
        .max()
        .unwrap_or(3)
        .max(3) as i64;
    let swatch = 8 * px;
    let panel_w = margin + swatch + 2 * px + chars * 6 * px + margin;
    let panel_h = 2 * margin + rows * row_h;
    let x0 = width as i64 - panel_w;
    canvas.fill((x0, 0), (x0 + panel_w, panel_h), [0, 0, 0], 0.7);
    let text_x = x0 + margin + swatch + 2 * px;
    canvas.text((text_x, margin), px, "lux", [255, 255, 255]);
    for (r, label) in labels.iter().enumerate() {
        let y = margin + (r as i64 + 1) * row_h;
        let slot = if r as u32 == scale.bands {
            0
        } else {
            scale.bands as usize - r
        };
        canvas.fill(
            (x0 + margin, y),
            (x0 + margin + swatch, y + row_h - px),
            scale.colour_srgb8(slot),
            1.0,
        );
        canvas.text(
            (text_x, y + (row_h - 7 * px) / 2),
            px,
            label,
            [255, 255, 255],
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_ceil_rounds_up_to_one_two_five() {
        assert_eq!(nice_ceil(0.7), 1.0);
        assert_eq!(nice_ceil(130.0), 200.0);
        assert_eq!(nice_ceil(200.0), 200.0);
        assert_eq!(nice_ceil(201.0), 500.0);
        assert_eq!(nice_ceil(5001.0), 10000.0);
    }

    #[test]
    fn bands_double_from_the_rounded_maximum_down() {
        let img = HdrImage {
            width: 2,
            height: 1,
            pixels: vec![[300.0, 300.0, 300.0, 1.0], [9e9, 9e9, 9e9, 0.0]],
        };
        let s = FalseColour::default().scale_for(&img);
        // Background (alpha 0) is ignored; 300 lux rounds to 500; ten bands of one stop.
        let e = s.edges();
        assert!(
            (e[10] - 500.0).abs() < 1e-9
                && (e[9] - 250.0).abs() < 1e-9
                && (e[0] - 500.0 / 1024.0).abs() < 1e-12
        );
        assert_eq!(s.band_of(300.0), Some(9));
        assert_eq!(s.band_of(250.0), Some(9));
        assert_eq!(s.band_of(249.0), Some(8));
        assert_eq!(s.band_of(1e6), Some(9));
        assert_eq!(s.band_of(0.1), None);
        assert_eq!(s.colour_srgb8(1), PALETTE_SRGB[0]);
        assert_eq!(s.colour_srgb8(10), PALETTE_SRGB[9]);
    }

    #[test]
    fn legend_paints_every_band_colour_and_white_text() {
        let (w, h) = (200u32, 240u32);
        let mut img = vec![128u8; (w * h * 4) as usize];
        let s = Scale {
            min_lux: 1.0,
            log2_step: 1.0,
            bands: 10,
        };
        draw_legend(&mut img, w, h, &s);
        let has = |rgb: [u8; 3]| img.chunks_exact(4).any(|p| p[..3] == rgb);
        for k in 0..=10 {
            assert!(has(s.colour_srgb8(k)), "slot {k}");
        }
        assert!(has([255, 255, 255]));
        // The left of the image is untouched.
        assert_eq!(&img[..4], &[128, 128, 128, 128]);
    }

    #[test]
    fn a_hand_made_scale_without_bands_does_not_panic() {
        let s = Scale {
            min_lux: 1.0,
            log2_step: 1.0,
            bands: 0,
        };
        assert_eq!(s.band_of(5.0), Some(0));
        let _ = s.colour_srgb8(3);
        let mut img = vec![0u8; 64 * 64 * 4];
        draw_legend(&mut img, 64, 64, &s);
        draw_legend(&mut img[..10], 64, 64, &s);
    }

    #[test]
    fn lux_labels_are_short() {
        assert_eq!(format_lux(512.0), "512");
        assert_eq!(format_lux(12.5), "12.5");
        assert_eq!(format_lux(0.25), "0.250");
        assert_eq!(format_lux(20000.0), "20k");
    }
}
