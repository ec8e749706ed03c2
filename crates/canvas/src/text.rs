//! Antialiased TrueType text in the Ubuntu Light face (see the crate doc for the font and its
//! licence), with the measuring callers need to lay labels out.
//!
//! Sizes are em sizes in pixels, like CSS `font-size`: at `size = 13` a line of Ubuntu Light is
//! 14.6 px tall (ascent 12.1, descent 2.5) and capitals about 9 px. Text is one line; control
//! characters take no space and draw nothing. Glyphs are placed with their pen position at
//! fractional x, but the start of a string and its baseline are rounded to whole pixels, so the
//! same label looks the same wherever it is drawn and horizontal strokes stay crisp. Coverage is
//! raised to the power 0.7 before blending, a slight emboldening: Ubuntu Light's stems are
//! about a pixel wide at label sizes and would otherwise look grey.

use std::sync::OnceLock;

use ab_glyph::{Font, FontRef, GlyphId, OutlinedGlyph, PxScale, ScaleFont, point};

use crate::{Canvas, Mask, Rgb};

/// The largest em size drawn, pixels: beyond it a glyph's outline would take long to fill and no
/// picture of gonio's needs it.
const MAX_SIZE: f32 = 1024.0;

/// The parsed font, once per process; `None` only if the bundled bytes were unreadable, in which
/// case text measures zero and draws nothing rather than failing the picture.
fn font() -> Option<&'static FontRef<'static>> {
    static FONT: OnceLock<Option<FontRef<'static>>> = OnceLock::new();
    FONT.get_or_init(|| FontRef::try_from_slice(epaint_default_fonts::UBUNTU_LIGHT).ok())
        .as_ref()
}

/// The font at em size `size`, or `None` for a size that draws nothing.
fn scaled(size: f32) -> Option<ab_glyph::PxScaleFont<&'static FontRef<'static>>> {
    let font = font()?;
    if !(size.is_finite() && size > 0.0) {
        return None;
    }
    let em = font.units_per_em()?;
    // ab_glyph scales so that ascent − descent spans the given pixels; convert from the em.
    let px = size.min(MAX_SIZE) * font.height_unscaled() / em;
    Some(font.as_scaled(PxScale::from(px)))
}

/// Whether the font has a glyph of its own for `c` (otherwise its missing-glyph box is drawn).
pub fn has_glyph(c: char) -> bool {
    font().is_some_and(|f| f.glyph_id(c) != GlyphId(0))
}

/// Horizontal placement of text relative to its anchor point.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Align {
    /// The text starts at the anchor.
    #[default]
    Left,
    /// The text is centred on the anchor.
    Centre,
    /// The text ends at the anchor.
    Right,
}

/// Vertical placement of text relative to its anchor point.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum VAlign {
    /// The anchor is the top of the line box (the font's ascent above the baseline).
    #[default]
    Top,
    /// The anchor is halfway between the top and the bottom of the line box.
    Middle,
    /// The anchor is on the baseline.
    Baseline,
    /// The anchor is the bottom of the line box (the font's descent below the baseline).
    Bottom,
}

/// How to draw a piece of text.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TextStyle {
    /// Em size in pixels (CSS `font-size`).
    pub size: f32,
    /// Colour of the ink.
    pub colour: Rgb,
    /// Horizontal placement.
    pub align: Align,
    /// Vertical placement.
    pub valign: VAlign,
}

impl TextStyle {
    /// Text of em size `size` in `colour`, anchored at its top-left.
    pub fn new(size: f32, colour: Rgb) -> TextStyle {
        TextStyle {
            size,
            colour,
            align: Align::Left,
            valign: VAlign::Top,
        }
    }

    /// The same style with another placement.
    pub fn anchored(self, align: Align, valign: VAlign) -> TextStyle {
        TextStyle {
            align,
            valign,
            ..self
        }
    }
}

/// The size of a line of text.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TextMetrics {
    /// Advance width: from the start of the first glyph to the pen position after the last.
    pub width: f32,
    /// Height of the line box above the baseline (the font's ascent).
    pub ascent: f32,
    /// Depth of the line box below the baseline (the font's descent, positive).
    pub descent: f32,
}

impl TextMetrics {
    /// Height of the line box, ascent + descent.
    pub fn height(&self) -> f32 {
        self.ascent + self.descent
    }
}

/// A rectangle in pixels, [x0, x1) × [y0, y1).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Rect {
    /// Left edge.
    pub x0: f32,
    /// Top edge.
    pub y0: f32,
    /// Right edge.
    pub x1: f32,
    /// Bottom edge.
    pub y1: f32,
}

impl Rect {
    /// Whether the two rectangles share any area (touching edges do not count).
    pub fn overlaps(&self, other: &Rect) -> bool {
        self.x0 < other.x1 && other.x0 < self.x1 && self.y0 < other.y1 && other.y0 < self.y1
    }

    /// The rectangle grown by `d` on every side (shrunk for negative `d`).
    pub fn inflated(&self, d: f32) -> Rect {
        Rect {
            x0: self.x0 - d,
            y0: self.y0 - d,
            x1: self.x1 + d,
            y1: self.y1 + d,
        }
    }

    /// The rectangle moved by `(dx, dy)`.
    pub fn offset(&self, dx: f32, dy: f32) -> Rect {
        Rect {
            x0: self.x0 + dx,
            y0: self.y0 + dy,
            x1: self.x1 + dx,
            y1: self.y1 + dy,
        }
    }

    /// Whether `other` lies wholly inside this rectangle.
    pub fn contains(&self, other: &Rect) -> bool {
        other.x0 >= self.x0 && other.x1 <= self.x1 && other.y0 >= self.y0 && other.y1 <= self.y1
    }
}

/// The pairs `(i, j)`, `i < j`, of `boxes` that overlap: empty for a layout whose labels are
/// clear of each other.
pub fn overlapping(boxes: &[Rect]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    for (i, a) in boxes.iter().enumerate() {
        for (j, b) in boxes.iter().enumerate().skip(i + 1) {
            if a.overlaps(b) {
                out.push((i, j));
            }
        }
    }
    out
}

/// The glyphs of `text` with their pen x positions (from 0) and the advance after the last.
fn shape(
    font: &ab_glyph::PxScaleFont<&'static FontRef<'static>>,
    text: &str,
) -> (Vec<(GlyphId, f32)>, f32) {
    let mut glyphs = Vec::new();
    let mut x = 0.0;
    let mut previous = None;
    for c in text.chars().filter(|c| !c.is_control()) {
        let id = font.glyph_id(c);
        if let Some(p) = previous {
            x += font.kern(p, id);
        }
        glyphs.push((id, x));
        x += font.h_advance(id);
        previous = Some(id);
    }
    (glyphs, x)
}

/// The line box of `text` at em size `size`: its advance width and the font's ascent and descent.
/// Empty text (or a size that draws nothing) has width 0.
pub fn measure(text: &str, size: f32) -> TextMetrics {
    let Some(font) = scaled(size) else {
        return TextMetrics::default();
    };
    TextMetrics {
        width: shape(&font, text).1,
        ascent: font.ascent(),
        descent: -font.descent(),
    }
}

/// `text` shortened in the middle with an ellipsis ("…") to measure at most `width` at em size
/// `size`: as much of its start and its end as fit (the end, where a path keeps its file name,
/// gets the odd character), never cut at either edge. Text that fits comes back unchanged;
/// where not even the ellipsis fits, the result is empty.
pub fn fit_middle(text: &str, size: f32, width: f32) -> String {
    if measure(text, size).width <= width {
        return text.to_owned();
    }
    let chars: Vec<char> = text.chars().collect();
    let shortened = |keep: usize| -> String {
        let head = keep / 2;
        let tail = keep - head;
        let start: String = chars[..head].iter().collect();
        let end: String = chars[chars.len() - tail..].iter().collect();
        format!("{}…{}", start.trim_end(), end.trim_start())
    };
    // The most characters kept that fit (fewer always measure narrower, but for kerning).
    let (mut lo, mut hi) = (0usize, chars.len());
    if measure(&shortened(0), size).width > width {
        return String::new();
    }
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        if measure(&shortened(mid), size).width <= width {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    shortened(lo)
}

/// Where `text` goes when drawn at `at` in `style`: the line box, with the start of the text
/// and the baseline on whole pixels. The ink lies inside it but for glyphs that overhang their
/// advance (a few italic or accented letters by a pixel or so).
pub fn layout(at: (f32, f32), text: &str, style: &TextStyle) -> Rect {
    let m = measure(text, style.size);
    let x0 = match style.align {
        Align::Left => at.0,
        Align::Centre => at.0 - m.width / 2.0,
        Align::Right => at.0 - m.width,
    }
    .round();
    let baseline = match style.valign {
        VAlign::Top => at.1 + m.ascent,
        VAlign::Middle => at.1 + (m.ascent - m.descent) / 2.0,
        VAlign::Baseline => at.1,
        VAlign::Bottom => at.1 - m.descent,
    }
    .round();
    Rect {
        x0,
        y0: baseline - m.ascent,
        x1: x0 + m.width,
        y1: baseline + m.descent,
    }
}

impl<B: AsRef<[u8]> + AsMut<[u8]>> Canvas<B> {
    /// Draws one line of `text` at `at` in `style` and returns its line box (see [`layout`]).
    pub fn text(&mut self, at: (f32, f32), text: &str, style: &TextStyle) -> Rect {
        let placed = layout(at, text, style);
        let Some(font) = scaled(style.size) else {
            return placed;
        };
        let baseline = placed.y0 + font.ascent();
        let (glyphs, _) = shape(&font, text);
        let outlined: Vec<OutlinedGlyph> = glyphs
            .into_iter()
            .filter_map(|(id, x)| {
                font.outline_glyph(
                    id.with_scale_and_position(font.scale(), point(placed.x0 + x, baseline)),
                )
            })
            .collect();
        let Some(first) = outlined.first() else {
            return placed;
        };
        let mut ink = first.px_bounds();
        for g in &outlined {
            let b = g.px_bounds();
            ink.min.x = ink.min.x.min(b.min.x);
            ink.min.y = ink.min.y.min(b.min.y);
            ink.max.x = ink.max.x.max(b.max.x);
            ink.max.y = ink.max.y.max(b.max.y);
        }
        let mut mask = Mask::new(
            ink.min.x.floor() as i64,
            ink.min.y.floor() as i64,
            ink.max.x.ceil() as i64,
            ink.max.y.ceil() as i64,
            self.width,
            self.height,
        );
        for g in &outlined {
            let b = g.px_bounds();
            // Glyphs wholly off the image cost nothing.
            if b.max.x < 0.0
                || b.max.y < 0.0
                || b.min.x > self.width as f32
                || b.min.y > self.height as f32
            {
                continue;
            }
            let (gx, gy) = (b.min.x as i64, b.min.y as i64);
            // Neighbouring glyphs share edge pixels with disjoint areas: coverage adds. Raising
            // it to 0.7 thickens the edges a little: Ubuntu Light is thin at label sizes.
            g.draw(|x, y, c| {
                mask.accumulate(gx + i64::from(x), gy + i64::from(y), c.powf(0.7));
            });
        }
        mask.paint(self, style.colour);
        placed
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Format;

    const BG: Rgb = [20, 20, 20];

    fn dark(w: u32, h: u32) -> Canvas<Vec<u8>> {
        Canvas::new(w, h, Format::Rgb8, BG)
    }

    /// Pixels that differ from the background.
    fn inked(c: &Canvas<Vec<u8>>) -> Vec<(i64, i64, [u8; 4])> {
        let mut out = Vec::new();
        for y in 0..i64::from(c.height()) {
            for x in 0..i64::from(c.width()) {
                let p = c.pixel(x, y).unwrap();
                if p[..3] != BG {
                    out.push((x, y, p));
                }
            }
        }
        out
    }

    #[test]
    fn the_font_loads_and_has_the_symbols_gonio_labels_use() {
        assert!(font().is_some());
        for c in "0123456789 cd lux °²×–θφΘΦαβγλ K".chars() {
            assert!(has_glyph(c), "no glyph for {c:?}");
        }
        assert!(
            !has_glyph('\u{e000}'),
            "a private-use character should be missing"
        );
    }

    #[test]
    fn sizes_follow_the_em_and_the_font_metrics() {
        // Ubuntu: 1000 units per em, ascent 932, descent −189 (its hhea table).
        let m = measure("x", 100.0);
        assert!((m.ascent - 93.2).abs() < 0.05, "{m:?}");
        assert!((m.descent - 18.9).abs() < 0.05, "{m:?}");
        // Twice the size, twice the width.
        let (a, b) = (measure("gonio", 12.0), measure("gonio", 24.0));
        assert!((b.width - 2.0 * a.width).abs() < 1e-3, "{a:?} {b:?}");
    }

    #[test]
    fn a_wider_string_measures_wider() {
        let short = measure("10 cd", 14.0).width;
        let long = measure("10 000 cd", 14.0).width;
        assert!(short > 20.0 && long > short + 15.0, "{short} {long}");
        assert!(measure("WWW", 14.0).width > measure("iii", 14.0).width);
        assert_eq!(measure("", 14.0).width, 0.0);
    }

    #[test]
    fn text_inks_only_inside_its_line_box_with_soft_edges() {
        let mut c = dark(200, 40);
        let style = TextStyle::new(16.0, [255, 255, 255]);
        let placed = c.text((10.3, 5.0), "Hello 30° θ φ", &style);
        assert_eq!((placed.x0, placed.y0.round()), (10.0, 5.0));
        let m = measure("Hello 30° θ φ", 16.0);
        assert!((placed.x1 - placed.x0 - m.width).abs() < 1e-3);
        assert!((placed.y1 - placed.y0 - m.height()).abs() < 1e-3);
        let ink = inked(&c);
        assert!(ink.len() > 100, "only {} pixels inked", ink.len());
        for &(x, y, _) in &ink {
            let (x, y) = (x as f32, y as f32);
            assert!(
                x >= placed.x0 - 1.0 && x < placed.x1 + 1.0 && y >= placed.y0 && y < placed.y1,
                "ink at ({x}, {y}) outside {placed:?}"
            );
        }
        // Antialiased: some edge pixels are neither background nor full ink.
        // (Ubuntu Light's stems are about a pixel wide at this size, so few pixels are full.)
        let between = ink.iter().filter(|p| p.2[0] > 40 && p.2[0] < 200).count();
        let full = ink.iter().filter(|p| p.2[0] >= 240).count();
        assert!(between > 50 && full > 5, "{between} soft, {full} full");
    }

    #[test]
    fn anchors_place_the_box_where_asked() {
        let style = TextStyle::new(12.0, [0, 0, 0]);
        let w = measure("max 1 000 cd", 12.0).width;
        let r = layout(
            (300.0, 50.0),
            "max 1 000 cd",
            &style.anchored(Align::Right, VAlign::Baseline),
        );
        assert!((r.x1 - 300.0).abs() <= 0.5 && (r.x1 - r.x0 - w).abs() < 1e-3);
        // The baseline is at y = 50: ascent above, descent below.
        let m = measure("", 12.0);
        assert!((r.y0 - (50.0 - m.ascent)).abs() < 1e-3);
        let r = layout(
            (100.0, 50.0),
            "lux",
            &style.anchored(Align::Centre, VAlign::Middle),
        );
        assert!(((r.x0 + r.x1) / 2.0 - 100.0).abs() <= 0.5);
        assert!(((r.y0 + r.y1) / 2.0 - 50.0).abs() <= 0.5);
        let r = layout(
            (0.0, 50.0),
            "lux",
            &style.anchored(Align::Left, VAlign::Bottom),
        );
        assert!((r.y1 - 50.0).abs() <= 0.5);
    }

    #[test]
    fn rectangles_overlap_only_when_they_share_area() {
        let r = |x0, y0, x1, y1| Rect { x0, y0, x1, y1 };
        let a = r(0.0, 0.0, 10.0, 5.0);
        assert!(a.overlaps(&r(9.0, 4.0, 20.0, 20.0)));
        assert!(!a.overlaps(&r(10.0, 0.0, 20.0, 5.0)), "touching edges");
        assert!(!a.overlaps(&r(0.0, 6.0, 10.0, 9.0)));
        assert!(a.inflated(1.0).overlaps(&r(10.5, 0.0, 20.0, 5.0)));
        assert_eq!(a.offset(2.0, 3.0), r(2.0, 3.0, 12.0, 8.0));
        assert!(a.contains(&r(1.0, 1.0, 10.0, 5.0)) && !a.contains(&r(1.0, 1.0, 11.0, 5.0)));
        let boxes = [a, r(20.0, 0.0, 30.0, 5.0), r(5.0, 2.0, 25.0, 3.0)];
        assert_eq!(overlapping(&boxes), [(0, 2), (1, 2)]);
    }

    #[test]
    fn long_text_is_shortened_in_the_middle_to_fit() {
        let path = "/home/designer/catalogues/BEGA/2024/downlights/recessed/50975.6K3.ies";
        assert_eq!(fit_middle(path, 14.0, 1e4), path);
        let full = measure(path, 14.0).width;
        for width in [full - 1.0, full / 2.0, 80.0, 30.0] {
            let short = fit_middle(path, 14.0, width);
            assert!(
                measure(&short, 14.0).width <= width,
                "{short:?} wider than {width}"
            );
            let (start, end) = short.split_once('…').expect("an ellipsis");
            assert!(path.starts_with(start) && path.ends_with(end), "{short:?}");
            // As much as fits: one more character of the path would not.
            let kept = start.chars().count() + end.chars().count();
            assert!(kept < path.chars().count());
            // Kept + 1 characters: the start gets half, rounded down, the end the rest.
            let n = kept + 1;
            let (h, t) = (n / 2, n - n / 2);
            let longer: String = path.chars().take(h).collect::<String>()
                + "…"
                + &path
                    .chars()
                    .skip(path.chars().count() - t)
                    .collect::<String>();
            assert!(
                measure(&longer, 14.0).width > width,
                "{short:?} could keep more"
            );
        }
        // The end (the file name) is kept first.
        assert!(fit_middle(path, 14.0, 200.0).ends_with("50975.6K3.ies"));
        assert_eq!(fit_middle(path, 14.0, 1.0), "");
        assert_eq!(fit_middle("", 14.0, 0.0), "");
    }

    #[test]
    fn empty_text_and_bad_sizes_draw_nothing() {
        let mut c = dark(50, 20);
        let style = TextStyle::new(14.0, [255, 255, 255]);
        c.text((5.0, 5.0), "", &style);
        c.text((5.0, 5.0), "   \n\t", &style);
        for size in [0.0, -3.0, f32::NAN, f32::INFINITY] {
            c.text((5.0, 5.0), "abc", &TextStyle::new(size, [255, 255, 255]));
        }
        assert!(inked(&c).is_empty());
    }

    #[test]
    fn missing_characters_and_text_off_the_image_do_not_panic() {
        let mut c = dark(60, 30);
        let style = TextStyle::new(14.0, [255, 255, 255]);
        // Characters Ubuntu lacks draw its missing-glyph box and still advance the pen.
        let r = c.text((2.0, 2.0), "\u{e000}\u{1f600}漢", &style);
        assert!(r.x1 > r.x0);
        c.text((-1e9, 1e9), "far away", &style);
        c.text((55.0, 25.0), "clipped at the corner", &style);
        c.text((2.0, 2.0), "huge", &TextStyle::new(1e7, [255, 255, 255]));
    }

    #[test]
    fn text_draws_on_rgba_too() {
        let mut px = vec![0u8; 40 * 20 * 4];
        let mut c = Canvas::from_buffer(&mut px[..], 40, 20, Format::Rgba8).unwrap();
        c.text((2.0, 2.0), "lux", &TextStyle::new(14.0, [255, 255, 255]));
        // Over transparent black, ink is white whatever its coverage; coverage becomes alpha.
        let ink: Vec<&[u8]> = px.chunks_exact(4).filter(|p| p[3] > 0).collect();
        assert!(ink.len() > 20 && ink.iter().all(|p| p[..3] == [255, 255, 255]));
        assert!(ink.iter().any(|p| p[3] > 230) && ink.iter().any(|p| p[3] < 128));
    }
}
