//! The polar candela diagram of `ies2ldt --diagram`: the C0–C180 and C90–C270 curves in candela
//! with labelled rings, as manufacturers print them (nadir down, C0 and C90 on the right).
//!
//! The drawing is built once as a list of shapes in pixel coordinates, then written either as
//! SVG (a few lines of text per shape, the viewer's own sans-serif font) or rasterised into a PNG
//! with `gonio-canvas` (antialiased strokes, TrueType text in its bundled Ubuntu Light face), so
//! no font files or plotting crates are needed.
//!
//! The layout is made from the labels' measured boxes (gonio-canvas's Ubuntu Light at
//! [`text_size_for`] the size): the title (shortened in the middle to fit) on top, the legend
//! and the maximum below, flowing onto a second row where one is too narrow, the plot fitted
//! between them with its angle labels outside the outer ring and its ring labels inside it.
//! [`Diagram::label_boxes`] gives those boxes, which are the ones the PNG is drawn with
//! ([`Diagram::render`]); none overlaps another, at any size. The SVG's browser font may be a
//! little wider than Ubuntu Light: the gaps between labels are a third of the text size.

mod layout;
mod raster;
mod svg;

use gonio_canvas::Align;

/// A colour, 8-bit sRGB.
pub type Rgb = [u8; 3];

/// Em size of the labels of a `size`-pixel diagram: 11 px on the contact sheet's 240 px tiles,
/// 13 px on the data sheet's 420 px, 15 px from 484 px up (`ies2ldt --diagram`'s 800 px).
pub fn text_size_for(size: u32) -> f32 {
    (0.031 * size as f32).clamp(11.0, 15.0)
}

const GRID: Rgb = [200, 200, 200];
const LABEL: Rgb = [90, 90, 90];
/// The C0–C180 curve.
pub const C0_COLOUR: Rgb = [200, 30, 30];
/// The C90–C270 curve.
pub const C90_COLOUR: Rgb = [30, 70, 200];

/// One shape of the diagram, in pixels (y down).
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A circle outline.
    Circle {
        /// Centre.
        c: (f64, f64),
        /// Radius.
        r: f64,
        /// Stroke colour.
        colour: Rgb,
    },
    /// An open or closed line through points.
    Path {
        /// The points.
        points: Vec<(f64, f64)>,
        /// Stroke colour.
        colour: Rgb,
        /// Stroke width.
        width: f64,
        /// Dash length (0 = solid).
        dash: f64,
    },
    /// A text label.
    Text(Label),
}

/// A text label of a [`Shape::Text`].
#[derive(Debug, Clone, PartialEq)]
pub struct Label {
    /// Anchor point: the left, centre or right of the baseline, as `align` says.
    pub at: (f64, f64),
    /// The text.
    pub text: String,
    /// Where the text runs from the anchor.
    pub align: Align,
    /// Colour.
    pub colour: Rgb,
}

/// A finished diagram: its size and shapes.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagram {
    /// Width and height in pixels.
    pub size: u32,
    /// The centre of the polar plot (the light).
    pub centre: (f64, f64),
    /// Pixel radius of the outermost ring.
    pub radius: f64,
    /// Candela of the outermost ring.
    pub ring_max: f64,
    /// Em size of every label, pixels (the PNG's and the SVG's `font-size`).
    pub text_size: f32,
    /// Everything to draw, in order.
    pub shapes: Vec<Shape>,
}

/// Candela with thousands grouped by a space, no needless decimals.
pub fn format_cd(v: f64) -> String {
    if v >= 1000.0 || v.fract() == 0.0 {
        let s = format!("{}", v.round() as i64);
        let mut out = String::new();
        for (k, ch) in s.chars().enumerate() {
            if k > 0 && (s.len() - k) % 3 == 0 {
                out.push(' ');
            }
            out.push(ch);
        }
        out
    } else {
        let s = format!("{v:.2}");
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    }
}

#[cfg(test)]
mod tests;
