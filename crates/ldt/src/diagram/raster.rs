//! The diagram rasterised with gonio-canvas (antialiased strokes, TrueType text in its bundled
//! Ubuntu Light face) into pixels or a PNG file.

use std::f64::consts::PI;

use gonio_canvas::{Canvas, Format, Rect};

use super::{Diagram, Shape};

impl Diagram {
    /// The diagram rasterised as 8-bit RGB pixels (row-major, top row first).
    pub fn to_pixels(&self) -> Vec<u8> {
        self.render().0
    }

    /// The diagram rasterised as 8-bit RGB pixels, with the line box of each label as drawn
    /// (the same as [`Diagram::label_boxes`]).
    pub fn render(&self) -> (Vec<u8>, Vec<Rect>) {
        let mut boxes = Vec::new();
        let mut canvas = Canvas::new(self.size, self.size, Format::Rgb8, [255, 255, 255]);
        for shape in &self.shapes {
            match shape {
                Shape::Circle { c, r, colour } => {
                    let pts: Vec<(f64, f64)> = (0..=256)
                        .map(|k| {
                            let a = 2.0 * PI * f64::from(k) / 256.0;
                            (c.0 + r * a.cos(), c.1 + r * a.sin())
                        })
                        .collect();
                    canvas.polyline(&pts, 1.0, *colour);
                }
                // The same dash pattern as the SVG's: on `dash`, off 0.6 · `dash`.
                Shape::Path {
                    points,
                    colour,
                    width,
                    dash,
                } => canvas.dashed_polyline(points, *width, [*dash, dash * 0.6], *colour),
                Shape::Text(l) => {
                    boxes.push(canvas.text(
                        (l.at.0 as f32, l.at.1 as f32),
                        &l.text,
                        &self.label_style(l),
                    ));
                }
            }
        }
        (canvas.into_inner(), boxes)
    }

    /// The diagram as a PNG file.
    pub fn to_png(&self) -> Result<Vec<u8>, crate::Error> {
        use image::ImageEncoder;
        let mut out = Vec::new();
        image::codecs::png::PngEncoder::new(&mut out)
            .write_image(
                &self.to_pixels(),
                self.size,
                self.size,
                image::ExtendedColorType::Rgb8,
            )
            .map_err(|e| crate::Error::Png(e.to_string()))?;
        Ok(out)
    }
}
