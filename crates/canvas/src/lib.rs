//! The one drawing surface behind every picture gonio makes: the polar candela diagram's PNG
//! (`gonio-ldt`), the false-colour legend (`gonio-render`) and the demo figures' labels (xtask).
//!
//! A [`Canvas`] is an 8-bit sRGB image, RGB or RGBA, row-major from the top-left, over any buffer
//! (an owned `Vec<u8>`, or a borrowed `&mut [u8]` such as a rendered frame or an `image` crate
//! buffer), so callers draw in place without copying. It does what those pictures need and no
//! more: filled rectangles with opacity, antialiased polylines (solid or dashed), copying one
//! image into another, and antialiased TrueType text with measuring so labels can be laid out.
//! [`sheet`] lays square pictures and text lines out as a contact sheet.
//! The SVG twins of those pictures share the text pieces in [`svg`] (escaping, colours, points).
//! Scales and labels share their numbers: [`nice_ceil`] and [`nice_step`] for round maxima and
//! steps, [`significant`] for how many decimals a label prints.
//!
//! Text is rasterised by `ab_glyph` from the **Ubuntu Light** face that the
//! `epaint_default_fonts` crate ships as bytes (the face egui draws its interface with), so no
//! font file is committed here and pictures look the same on every machine. Ubuntu Light is
//! © Canonical Ltd., under the Ubuntu Font Licence 1.0, which allows using, embedding and
//! redistributing it with software (see `fonts/UFL.txt` in `epaint_default_fonts`). It covers
//! Latin, Greek and the symbols gonio's labels use (°, ², ×, –, θ, φ); a character it lacks is
//! drawn as the font's missing-glyph box and never fails.
//!
//! Colours blend in 8-bit sRGB, as browsers and most 2D libraries do; an RGBA surface composites
//! "source over" with straight (non-premultiplied) alpha. Nothing here allocates per pixel, reads
//! files or panics on its input.

mod number;
pub mod sheet;
mod stroke;
pub mod svg;
mod text;

pub use number::{nice_ceil, nice_step, significant};
pub use stroke::Point;
pub use text::{
    Align, Rect, TextMetrics, TextStyle, VAlign, fit_middle, has_glyph, layout, measure,
    overlapping,
};

/// An 8-bit sRGB colour.
pub type Rgb = [u8; 3];

/// How a canvas stores its pixels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Three bytes a pixel, red, green, blue; every pixel opaque.
    Rgb8,
    /// Four bytes a pixel, red, green, blue, alpha (straight, not premultiplied).
    Rgba8,
}

impl Format {
    /// Bytes per pixel.
    pub fn channels(self) -> usize {
        match self {
            Format::Rgb8 => 3,
            Format::Rgba8 => 4,
        }
    }
}

/// What can go wrong setting up a canvas.
#[derive(Debug, thiserror::Error, PartialEq, Eq)]
pub enum Error {
    /// The buffer does not hold exactly `width × height` pixels of the format.
    #[error("a {width}×{height} {format:?} image needs {expected} bytes; the buffer has {got}")]
    BufferSize {
        /// Width in pixels.
        width: u32,
        /// Height in pixels.
        height: u32,
        /// The pixel format.
        format: Format,
        /// Bytes needed.
        expected: usize,
        /// Bytes given.
        got: usize,
    },
}

/// An image being drawn on: `width × height` pixels of `format` in the buffer `B`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Canvas<B> {
    buf: B,
    width: u32,
    height: u32,
    format: Format,
}

impl Canvas<Vec<u8>> {
    /// A new canvas filled with `background` (opaque).
    pub fn new(width: u32, height: u32, format: Format, background: Rgb) -> Canvas<Vec<u8>> {
        let pixel: &[u8] = match format {
            Format::Rgb8 => &background,
            Format::Rgba8 => &[background[0], background[1], background[2], 255],
        };
        let buf = pixel.repeat(width as usize * height as usize);
        Canvas {
            buf,
            width,
            height,
            format,
        }
    }
}

impl<B: AsRef<[u8]>> Canvas<B> {
    /// Wraps `buf`, which must hold exactly `width × height` pixels of `format`.
    pub fn from_buffer(
        buf: B,
        width: u32,
        height: u32,
        format: Format,
    ) -> Result<Canvas<B>, Error> {
        let expected = (width as usize)
            .checked_mul(height as usize)
            .and_then(|n| n.checked_mul(format.channels()));
        let got = buf.as_ref().len();
        if expected != Some(got) {
            return Err(Error::BufferSize {
                width,
                height,
                format,
                expected: expected.unwrap_or(usize::MAX),
                got,
            });
        }
        Ok(Canvas {
            buf,
            width,
            height,
            format,
        })
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The pixel format.
    pub fn format(&self) -> Format {
        self.format
    }

    /// The pixel bytes, row-major from the top-left.
    pub fn bytes(&self) -> &[u8] {
        self.buf.as_ref()
    }

    /// Gives the buffer back.
    pub fn into_inner(self) -> B {
        self.buf
    }

    /// The pixel at (x, y) as RGBA (alpha 255 on an RGB canvas), or `None` outside the image.
    pub fn pixel(&self, x: i64, y: i64) -> Option<[u8; 4]> {
        let i = self.index(x, y)?;
        let p = &self.buf.as_ref()[i..i + self.format.channels()];
        Some([p[0], p[1], p[2], p.get(3).copied().unwrap_or(255)])
    }

    /// The byte offset of pixel (x, y), or `None` outside the image.
    fn index(&self, x: i64, y: i64) -> Option<usize> {
        (x >= 0 && y >= 0 && x < i64::from(self.width) && y < i64::from(self.height))
            .then(|| (y as usize * self.width as usize + x as usize) * self.format.channels())
    }
}

impl<B: AsRef<[u8]> + AsMut<[u8]>> Canvas<B> {
    /// Blends `colour` with opacity `alpha` (0 to 1) over pixel (x, y); outside the image,
    /// nothing happens.
    pub fn blend(&mut self, x: i64, y: i64, colour: Rgb, alpha: f32) {
        let a = if alpha.is_nan() {
            0.0
        } else {
            alpha.clamp(0.0, 1.0)
        };
        if a <= 0.0 {
            return;
        }
        let Some(i) = self.index(x, y) else { return };
        let format = self.format;
        let p = &mut self.buf.as_mut()[i..i + format.channels()];
        match format {
            Format::Rgb8 => {
                for (d, &s) in p.iter_mut().zip(&colour) {
                    *d = mix(*d, s, a);
                }
            }
            Format::Rgba8 => {
                // Straight-alpha "source over": the visible colour is what a viewer would
                // show over any backdrop.
                let da = f32::from(p[3]) / 255.0;
                let out_a = a + da * (1.0 - a);
                for (d, &s) in p[..3].iter_mut().zip(&colour) {
                    let v = (f32::from(s) * a + f32::from(*d) * da * (1.0 - a)) / out_a;
                    *d = v.round().clamp(0.0, 255.0) as u8;
                }
                p[3] = (out_a * 255.0).round() as u8;
            }
        }
    }

    /// Blends `colour` with opacity `alpha` over the rectangle [x0, x1) × [y0, y1), clipped to
    /// the image.
    pub fn fill_rect(&mut self, x0: i64, y0: i64, x1: i64, y1: i64, colour: Rgb, alpha: f32) {
        let (w, h) = (i64::from(self.width), i64::from(self.height));
        for y in y0.max(0)..y1.min(h) {
            for x in x0.max(0)..x1.min(w) {
                self.blend(x, y, colour, alpha);
            }
        }
    }

    /// Copies `src` with its top-left corner at (x, y), clipped; pixels are replaced, not
    /// blended (an RGBA source's alpha is dropped on an RGB canvas, an RGB source is opaque).
    pub fn blit<S: AsRef<[u8]>>(&mut self, src: &Canvas<S>, x: i64, y: i64) {
        let (dc, sc) = (self.format.channels(), src.format.channels());
        for sy in 0..i64::from(src.height) {
            for sx in 0..i64::from(src.width) {
                let (Some(d), Some(s)) = (self.index(x + sx, y + sy), src.index(sx, sy)) else {
                    continue;
                };
                let s = &src.buf.as_ref()[s..s + sc];
                let d = &mut self.buf.as_mut()[d..d + dc];
                d[..3].copy_from_slice(&s[..3]);
                if dc == 4 {
                    d[3] = s.get(3).copied().unwrap_or(255);
                }
            }
        }
    }
}

/// `d` moved toward `s` by `a`, rounded.
fn mix(d: u8, s: u8, a: f32) -> u8 {
    (f32::from(d) + (f32::from(s) - f32::from(d)) * a)
        .round()
        .clamp(0.0, 255.0) as u8
}

/// Coverage gathered for one shape over a clipped pixel rectangle, then painted once, so that
/// overlapping parts of the shape (a polyline's joints, touching glyphs) are not drawn twice.
struct Mask {
    x0: i64,
    y0: i64,
    w: i64,
    h: i64,
    cover: Vec<f32>,
}

impl Mask {
    /// A mask for pixels [x0, x1) × [y0, y1), clipped to a `width × height` image.
    fn new(x0: i64, y0: i64, x1: i64, y1: i64, width: u32, height: u32) -> Mask {
        let (x0, y0) = (x0.max(0), y0.max(0));
        let (x1, y1) = (x1.min(i64::from(width)), y1.min(i64::from(height)));
        let (w, h) = ((x1 - x0).max(0), (y1 - y0).max(0));
        Mask {
            x0,
            y0,
            w,
            h,
            cover: vec![0.0; (w * h) as usize],
        }
    }

    /// Raises the coverage of pixel (x, y) to at least `c`.
    fn add(&mut self, x: i64, y: i64, c: f32) {
        let (u, v) = (x - self.x0, y - self.y0);
        if u >= 0 && v >= 0 && u < self.w && v < self.h {
            let m = &mut self.cover[(v * self.w + u) as usize];
            *m = m.max(c);
        }
    }

    /// Adds `c` to the coverage of pixel (x, y), up to full.
    fn accumulate(&mut self, x: i64, y: i64, c: f32) {
        let (u, v) = (x - self.x0, y - self.y0);
        if u >= 0 && v >= 0 && u < self.w && v < self.h {
            let m = &mut self.cover[(v * self.w + u) as usize];
            *m = (*m + c).min(1.0);
        }
    }

    fn paint<B: AsRef<[u8]> + AsMut<[u8]>>(&self, canvas: &mut Canvas<B>, colour: Rgb) {
        for v in 0..self.h {
            for u in 0..self.w {
                let c = self.cover[(v * self.w + u) as usize];
                canvas.blend(self.x0 + u, self.y0 + v, colour, c);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_buffer_of_the_wrong_size_is_refused() {
        assert!(Canvas::from_buffer(vec![0u8; 12], 2, 2, Format::Rgb8).is_ok());
        let e = Canvas::from_buffer(vec![0u8; 12], 2, 2, Format::Rgba8).unwrap_err();
        assert_eq!(
            e,
            Error::BufferSize {
                width: 2,
                height: 2,
                format: Format::Rgba8,
                expected: 16,
                got: 12
            }
        );
    }

    #[test]
    fn fill_blends_by_opacity_and_clips() {
        let mut c = Canvas::new(4, 3, Format::Rgb8, [100, 100, 100]);
        c.fill_rect(-5, 1, 2, 99, [200, 0, 100], 0.5);
        // 100 + (200 − 100)·0.5 = 150; 100 + (0 − 100)·0.5 = 50; 100 stays.
        assert_eq!(c.pixel(0, 1), Some([150, 50, 100, 255]));
        assert_eq!(c.pixel(1, 2), Some([150, 50, 100, 255]));
        assert_eq!(c.pixel(2, 1), Some([100, 100, 100, 255]));
        assert_eq!(c.pixel(0, 0), Some([100, 100, 100, 255]));
        assert_eq!(c.pixel(4, 0), None);
    }

    #[test]
    fn rgba_composites_source_over() {
        // Over a transparent pixel the colour is the source's and the alpha the source's.
        let mut c = Canvas::from_buffer(vec![9u8, 9, 9, 0], 1, 1, Format::Rgba8).unwrap();
        c.blend(0, 0, [200, 100, 0], 0.5);
        assert_eq!(c.pixel(0, 0), Some([200, 100, 0, 128]));
        // Over an opaque pixel it is a plain mix and stays opaque.
        let mut c = Canvas::from_buffer(vec![0u8, 0, 0, 255], 1, 1, Format::Rgba8).unwrap();
        c.blend(0, 0, [255, 255, 255], 0.75);
        assert_eq!(c.pixel(0, 0), Some([191, 191, 191, 255]));
    }

    #[test]
    fn blit_copies_clipped_and_converts_formats() {
        let mut src = Canvas::new(2, 2, Format::Rgba8, [1, 2, 3]);
        src.blend(1, 1, [50, 60, 70], 1.0);
        let mut dst = Canvas::new(3, 3, Format::Rgb8, [0, 0, 0]);
        dst.blit(&src, 2, 2);
        assert_eq!(dst.pixel(2, 2), Some([1, 2, 3, 255]));
        assert_eq!(dst.pixel(1, 1), Some([0, 0, 0, 255]));
        dst.blit(&src, -1, -1);
        assert_eq!(dst.pixel(0, 0), Some([50, 60, 70, 255]));
        assert_eq!(dst.bytes().len(), 27);
    }

    #[test]
    fn drawing_in_place_on_a_borrowed_buffer() {
        let mut pixels = [0u8; 2 * 2 * 4];
        let mut c = Canvas::from_buffer(&mut pixels[..], 2, 2, Format::Rgba8).unwrap();
        c.fill_rect(0, 0, 1, 1, [255, 0, 0], 1.0);
        assert_eq!(&pixels[..8], &[255, 0, 0, 255, 0, 0, 0, 0]);
    }
}
