//! False colour: illuminance in lux shown as labelled colour bands, with a legend.
//!
//! Bands are logarithmic (by default each band spans a factor of 2, ten bands cover 1024:1),
//! because the eye and lighting criteria both work in ratios. The top edge is the frame's highest
//! illuminance rounded up to 1, 2 or 5 × 10ⁿ unless the user fixes it, so legends of different
//! renders are comparable when `max_lux` is given. The legend is drawn with `gonio-canvas`
//! (TrueType text sized to the image).

use gonio_canvas::{Align, Canvas, Format, TextStyle, VAlign};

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
        let brightest = || {
            illuminance
                .pixels
                .iter()
                .filter(|p| p[3] > 0.0)
                .map(|p| crate::colour::luminance([p[0] as f64, p[1] as f64, p[2] as f64]))
                .fold(0.0f64, f64::max)
        };
        self.scale_with_top(brightest)
    }

    /// The scale for values whose largest is `max` lux (a calculation grid's): the top edge from
    /// `max_lux` or `max` rounded up to 1-2-5.
    pub fn scale_for_max(&self, max: f64) -> Scale {
        self.scale_with_top(|| max)
    }

    fn scale_with_top(&self, max: impl FnOnce() -> f64) -> Scale {
        let bands = self.bands.clamp(1, 16);
        let step = if self.log2_step.is_finite() && self.log2_step > 0.0 {
            self.log2_step
        } else {
            1.0
        };
        let max = self
            .max_lux
            .filter(|m| m.is_finite() && *m > 0.0)
            .unwrap_or_else(|| gonio_canvas::nice_ceil(max(), &[1.0, 2.0, 5.0]));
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
    } else {
        gonio_canvas::significant(v, 3)
    }
}

/// Draws the legend (band swatches labelled with their lower edge in lux, highest at the top,
/// "<" the scale's minimum at the bottom) in a panel at the top right of an RGBA8 image.
/// A buffer too short for `width × height` pixels is left alone.
pub fn draw_legend(rgba: &mut [u8], width: u32, height: u32, scale: &Scale) {
    let n = (width as usize) * (height as usize) * 4;
    if rgba.len() < n {
        return;
    }
    let Ok(mut canvas) = Canvas::from_buffer(&mut rgba[..n], width, height, Format::Rgba8) else {
        return;
    };
    const WHITE: [u8; 3] = [255, 255, 255];
    let rows = scale.bands as i64 + 2; // title, bands, "below"
    // Text grows with the image so the legend reads the same on a 4K frame as on a small one,
    // and shrinks on a thumbnail so that every row still fits: a row is at least a line of text
    // (1.12 em in Ubuntu Light) and the margins 0.4 em each.
    let fit = height as f32 / (rows as f32 * 1.13 + 0.8);
    let size = (height as f32 / 36.0).clamp(11.0, 32.0).min(fit).max(6.0);
    let style = TextStyle::new(size, WHITE).anchored(Align::Left, VAlign::Middle);
    let line = gonio_canvas::measure("0", size).height();
    let margin = (size * 0.4).round() as i64;
    // Rows a little taller than a line when the image has room.
    let (lo, hi) = (line.round() as i64, (line * 1.4) as i64);
    let row_h = ((height as i64 - 2 * margin) / rows).clamp(lo, hi.max(lo));
    let edges = scale.edges();
    let labels: Vec<String> = (0..scale.bands as usize)
        .rev()
        .map(|k| format_lux(edges[k]))
        .chain(std::iter::once(format!("<{}", format_lux(edges[0]))))
        .collect();
    let text_w = labels
        .iter()
        .map(String::as_str)
        .chain(["lux"])
        .map(|l| gonio_canvas::measure(l, size).width)
        .fold(0.0, f32::max)
        .ceil() as i64;
    let swatch = (size * 0.8).round() as i64;
    let gap = (size * 0.3).round() as i64;
    let panel_w = margin + swatch + gap + text_w + margin;
    let panel_h = 2 * margin + rows * row_h;
    let x0 = width as i64 - panel_w;
    canvas.fill_rect(x0, 0, x0 + panel_w, panel_h, [0, 0, 0], 0.7);
    let text_x = (x0 + margin + swatch + gap) as f32;
    let mid = |y: i64| (y as f32) + (row_h - 1) as f32 / 2.0;
    canvas.text((text_x, mid(margin)), "lux", &style);
    for (r, label) in labels.iter().enumerate() {
        let y = margin + (r as i64 + 1) * row_h;
        let slot = if r as u32 == scale.bands {
            0
        } else {
            scale.bands as usize - r
        };
        canvas.fill_rect(
            x0 + margin,
            y,
            x0 + margin + swatch,
            y + row_h - 1,
            scale.colour_srgb8(slot),
            1.0,
        );
        canvas.text((text_x, mid(y)), label, &style);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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

    /// Ten one-stop bands from 1 lux.
    const TEN_BANDS: Scale = Scale {
        min_lux: 1.0,
        log2_step: 1.0,
        bands: 10,
    };

    /// The legend of [`TEN_BANDS`] drawn on an opaque grey `w × h` RGBA8 image.
    fn legend_on_grey(w: u32, h: u32) -> Vec<u8> {
        let mut img = [128u8, 128, 128, 255].repeat((w * h) as usize);
        draw_legend(&mut img, w, h, &TEN_BANDS);
        img
    }

    #[test]
    fn legend_paints_every_band_colour_and_white_text() {
        let (w, h) = (200u32, 240u32);
        let img = legend_on_grey(w, h);
        let s = TEN_BANDS;
        let px = |x: u32, y: u32| {
            let i = ((y * w + x) * 4) as usize;
            [img[i], img[i + 1], img[i + 2], img[i + 3]]
        };
        // The panel is 70 % black over the grey: 128 · 0.3 = 38.4.
        let panel = [38, 38, 38, 255];
        assert_eq!(px(w - 1, 1), panel);
        let mut swatch_rows = Vec::new();
        for k in 0..=10 {
            let colour = s.colour_srgb8(k);
            // Every slot has a swatch …
            let rows: Vec<u32> = (0..h)
                .filter(|&y| (0..w).any(|x| px(x, y)[..3] == colour))
                .collect();
            assert!(!rows.is_empty(), "slot {k} has no swatch");
            let right = (0..w)
                .rev()
                .find(|&x| px(x, rows[0])[..3] == colour)
                .unwrap();
            // … and a label beside it: near-white ink right of the swatch, in the same rows.
            let ink = rows
                .iter()
                .flat_map(|&y| (right + 1..w).map(move |x| (x, y)))
                .filter(|&(x, y)| px(x, y)[0] > 200)
                .count();
            assert!(ink >= 5, "slot {k}: no label ({ink} bright pixels)");
            swatch_rows.push(rows[0]);
        }
        // Highest band at the top, "below the scale" at the bottom.
        swatch_rows.remove(0);
        assert!(
            swatch_rows.windows(2).all(|p| p[1] < p[0]),
            "{swatch_rows:?}"
        );
        // The title row above the first swatch has ink too (the word "lux").
        let top = *swatch_rows.last().unwrap();
        assert!((0..top).any(|y| (w / 2..w).any(|x| px(x, y)[0] > 200)));
        // The left of the image is untouched.
        assert_eq!(&img[..4], &[128, 128, 128, 255]);
    }

    #[test]
    fn the_legend_fits_a_small_image() {
        // 160 × 120: the "below the scale" swatch (the last row) is still inside the image, with
        // a label beside it.
        let (w, h) = (160u32, 120u32);
        let img = legend_on_grey(w, h);
        let below = TEN_BANDS.colour_srgb8(0);
        let rows: Vec<u32> = (0..h)
            .filter(|&y| {
                img[(y * w * 4) as usize..((y + 1) * w * 4) as usize]
                    .chunks_exact(4)
                    .any(|p| p[..3] == below)
            })
            .collect();
        assert!(!rows.is_empty(), "the last row is cut off");
        assert!(
            *rows.last().unwrap() < h - 1,
            "the last row touches the bottom"
        );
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
