//! Composing figures: panels side by side or in a grid, with labels drawn into the image.
//!
//! Drawing is `gonio-canvas` working in place on the `image` crate's buffers: antialiased
//! TrueType text in its bundled Ubuntu Light face, measured so that labels fit their panel and
//! titles wrap at the figure's width. Output is deterministic on every machine (no system fonts).

use gonio_canvas::{Canvas, Format, TextStyle};
use image::{Rgb, RgbImage};

/// Background of figure margins and label bars.
pub const BACKGROUND: Rgb<u8> = Rgb([24, 24, 28]);
/// Colour of label text.
pub const INK: Rgb<u8> = Rgb([235, 235, 235]);

/// Text sizes (em, pixels) for labels and titles, largest first: the largest that fits is used,
/// so the panels of one figure get the same size whenever they fit.
const SIZES: [f32; 3] = [16.0, 13.0, 11.0];
/// Padding around text in label and title bars, pixels.
const PAD: u32 = 6;

/// `img` as a canvas, drawn on in place.
fn canvas(img: &mut RgbImage) -> Canvas<&mut [u8]> {
    let (w, h) = img.dimensions();
    Canvas::from_buffer(&mut **img, w, h, Format::Rgb8)
        .expect("an RgbImage holds width × height × 3 bytes")
}

/// Width in pixels of `text` at em size `size`, rounded up.
pub fn text_width(text: &str, size: f32) -> u32 {
    gonio_canvas::measure(text, size).width.ceil() as u32
}

/// Height in pixels of a line of text at em size `size`, rounded up.
fn line_height(size: f32) -> u32 {
    gonio_canvas::measure("", size).height().ceil() as u32
}

/// Draws `text` with the top-left of its line box at (x, y); what falls outside is clipped.
pub fn draw_text(img: &mut RgbImage, x: i64, y: i64, text: &str, size: f32, colour: Rgb<u8>) {
    canvas(img).text((x as f32, y as f32), text, &TextStyle::new(size, colour.0));
}

/// Fills a rectangle, clipped to the image.
pub fn fill_rect(img: &mut RgbImage, x: u32, y: u32, w: u32, h: u32, colour: Rgb<u8>) {
    let (x, y) = (i64::from(x), i64::from(y));
    canvas(img).fill_rect(x, y, x + i64::from(w), y + i64::from(h), colour.0, 1.0);
}

/// Copies `src` into `dst` with its top-left corner at (x, y), clipped.
pub fn blit(dst: &mut RgbImage, src: &RgbImage, x: u32, y: u32) {
    let (w, h) = src.dimensions();
    let Ok(src) = Canvas::from_buffer(&**src, w, h, Format::Rgb8) else {
        return;
    };
    canvas(dst).blit(&src, i64::from(x), i64::from(y));
}

/// A panel with a label bar above it.
pub fn labelled(panel: &RgbImage, label: &str) -> RgbImage {
    let size = text_size(panel.width(), label);
    let bar = line_height(size) + 2 * PAD;
    let mut out = RgbImage::from_pixel(panel.width(), panel.height() + bar, BACKGROUND);
    draw_text(&mut out, PAD.into(), PAD.into(), label, size, INK);
    blit(&mut out, panel, 0, bar);
    out
}

/// The largest of [`SIZES`] at which `text` fits `width` with its padding (the smallest if none
/// does; a title then wraps, a label is clipped).
fn text_size(width: u32, text: &str) -> f32 {
    SIZES
        .into_iter()
        .find(|&s| text_width(text, s) + 2 * PAD <= width)
        .unwrap_or(SIZES[SIZES.len() - 1])
}

/// Panels in a grid of `columns`, separated by `gap` pixels, with a title bar on top.
/// Panels may differ in size; each cell is as large as the largest panel.
pub fn grid(panels: &[RgbImage], columns: usize, gap: u32, title: &str) -> RgbImage {
    let columns = columns.max(1);
    let rows = panels.len().div_ceil(columns);
    let cell_w = panels.iter().map(|p| p.width()).max().unwrap_or(1);
    let cell_h = panels.iter().map(|p| p.height()).max().unwrap_or(1);
    let width = columns as u32 * cell_w + (columns as u32 + 1) * gap;
    let size = text_size(width, title);
    let lines = wrap(title, width.saturating_sub(2 * gap), size);
    let line_h = line_height(size) + 4;
    let title_h = if lines.is_empty() {
        0
    } else {
        lines.len() as u32 * line_h + 2 * gap
    };
    let height = title_h + rows as u32 * cell_h + (rows as u32 + 1) * gap;
    let mut out = RgbImage::from_pixel(width, height, BACKGROUND);
    for (i, line) in lines.iter().enumerate() {
        let y = gap + i as u32 * line_h;
        draw_text(&mut out, i64::from(gap), i64::from(y), line, size, INK);
    }
    for (i, panel) in panels.iter().enumerate() {
        let (col, row) = ((i % columns) as u32, (i / columns) as u32);
        let x = gap + col * (cell_w + gap);
        let y = title_h + gap + row * (cell_h + gap);
        blit(&mut out, panel, x, y);
    }
    out
}

/// Splits `text` into lines at most `width` pixels wide at em size `size`, breaking at spaces (a
/// longer word gets a line of its own).
fn wrap(text: &str, width: u32, size: f32) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    for word in text.split_whitespace() {
        match lines.last_mut() {
            Some(line) if text_width(&format!("{line} {word}"), size) <= width => {
                line.push(' ');
                line.push_str(word);
            }
            _ => lines.push(word.to_string()),
        }
    }
    lines
}

/// Pastes `inset` into the bottom-right corner of `img` with a thin frame (Fig. 6's LDT insets).
pub fn inset_bottom_right(img: &mut RgbImage, inset: &RgbImage, margin: u32) {
    let x = img.width().saturating_sub(inset.width() + margin);
    let y = img.height().saturating_sub(inset.height() + margin);
    fill_rect(
        img,
        x.saturating_sub(2),
        y.saturating_sub(2),
        inset.width() + 4,
        inset.height() + 4,
        INK,
    );
    blit(img, inset, x, y);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_is_drawn_where_asked_and_nowhere_else() {
        let mut img = RgbImage::from_pixel(60, 30, BACKGROUND);
        draw_text(&mut img, 2, 3, "Iφ°", 16.0, INK);
        let inked: Vec<(u32, u32)> = img
            .enumerate_pixels()
            .filter(|(_, _, p)| **p != BACKGROUND)
            .map(|(x, y, _)| (x, y))
            .collect();
        assert!(inked.len() > 20, "{} pixels inked", inked.len());
        // The ink lies in the line box: from (2, 3), as wide as measured, one line high.
        let (w, h) = (text_width("Iφ°", 16.0), line_height(16.0));
        assert!(
            inked
                .iter()
                .all(|&(x, y)| (2..2 + w + 1).contains(&x) && (3..3 + h).contains(&y)),
            "{inked:?} outside {w}×{h}"
        );
    }

    #[test]
    fn labels_shrink_to_fit_and_titles_wrap_within_the_width() {
        let label = "LDT: axis at the centre, 180° at the rim";
        assert_eq!(text_size(1000, label), 16.0);
        let small = text_size(text_width(label, 13.0) + 2 * PAD, label);
        assert_eq!(small, 13.0);
        let lines = wrap("Fig. 7: switching luminaires, same exposure", 150, 16.0);
        assert!(lines.len() >= 2, "{lines:?}");
        assert!(
            lines.iter().all(|l| text_width(l, 16.0) <= 150),
            "{lines:?}"
        );
        assert_eq!(
            lines.join(" "),
            "Fig. 7: switching luminaires, same exposure"
        );
        // A word wider than the line gets a line of its own.
        assert_eq!(
            wrap("a verylongword b", 30, 16.0),
            vec!["a", "verylongword", "b"]
        );
        assert!(wrap("", 100, 16.0).is_empty());
    }

    #[test]
    fn a_label_bar_holds_its_text() {
        let panel = RgbImage::from_pixel(300, 40, Rgb([255, 0, 0]));
        let out = labelled(&panel, "8 goniometric lights");
        let bar = out.height() - 40;
        assert_eq!(bar, line_height(16.0) + 2 * PAD);
        // The text is in the bar; the panel is below it, unchanged.
        assert!((0..bar).any(|y| (0..300).any(|x| *out.get_pixel(x, y) != BACKGROUND)));
        assert!((bar..out.height()).all(|y| *out.get_pixel(150, y) == Rgb([255, 0, 0])));
    }

    #[test]
    fn grid_places_panels_in_rows() {
        let red = RgbImage::from_pixel(10, 10, Rgb([255, 0, 0]));
        let blue = RgbImage::from_pixel(10, 10, Rgb([0, 0, 255]));
        let g = grid(&[red.clone(), blue.clone(), red], 2, 4, "");
        assert_eq!(g.width(), 2 * 10 + 3 * 4);
        assert_eq!(g.height(), 2 * 10 + 3 * 4);
        assert_eq!(*g.get_pixel(4, 4), Rgb([255, 0, 0]));
        assert_eq!(*g.get_pixel(18, 4), Rgb([0, 0, 255]));
        assert_eq!(*g.get_pixel(4, 18), Rgb([255, 0, 0]));
        assert_eq!(*g.get_pixel(18, 18), BACKGROUND);
    }
}
