//! A contact sheet: rows of square pictures side by side and, beside them, a column of text lines
//! (the first of each row larger), each line shortened in the middle to fit the column. This is
//! what `gonio catalogue search --sheet` draws (the query and each hit: its LDT and its polar
//! diagram, then its figures).
//!
//! Every label's line box is kept, in sheet pixels (a picture's own labels moved to where the
//! picture lands), so a caller can check that none overlaps another or leaves the sheet.

use crate::{Canvas, Format, Rect, TextStyle, fit_middle};

/// Space between the pictures and the text, and between the text and the sheet's right edge,
/// pixels.
pub const TEXT_MARGIN: u32 = 12;

/// Space below each row, pixels.
const ROW_GAP: u32 = 10;

/// The line box and text of each label drawn, in sheet pixels.
pub type Labels = Vec<(Rect, String)>;

/// One picture of a row.
pub struct Picture {
    /// RGB pixels, the sheet's cell square, row-major from the top.
    pub pixels: Vec<u8>,
    /// The labels drawn in it, line boxes in its own pixels.
    pub labels: Labels,
}

/// A sheet being drawn: white, a fixed number of rows.
pub struct ContactSheet {
    canvas: Canvas<Vec<u8>>,
    cell: u32,
    text_x: u32,
    text_width: f32,
    labels: Labels,
}

impl ContactSheet {
    /// A white sheet of `rows` rows of `pictures` pictures `cell` pixels square, with a column
    /// `text_column` pixels wide beside them for the text (margins included).
    pub fn new(cell: u32, pictures: u32, text_column: u32, rows: u32) -> ContactSheet {
        let width = pictures * cell + text_column;
        let text_x = pictures * cell + TEXT_MARGIN;
        ContactSheet {
            canvas: Canvas::new(width, rows * (cell + ROW_GAP), Format::Rgb8, [255; 3]),
            cell,
            text_x,
            text_width: width.saturating_sub(text_x + TEXT_MARGIN) as f32,
            labels: Vec::new(),
        }
    }

    /// Draws row `k`: picture `j` in column `j` (`None`, or pixels of the wrong size, leave it
    /// white), then `lines` in the text column, the first at 17 px, the others at 14 px.
    pub fn row(&mut self, k: u32, pictures: &[Option<Picture>], lines: &[String]) {
        let cell = self.cell;
        let y = i64::from(k * (cell + ROW_GAP));
        for (j, p) in pictures.iter().enumerate() {
            let Some(p) = p else { continue };
            let x = i64::from(j as u32 * cell);
            if let Ok(c) = Canvas::from_buffer(p.pixels.as_slice(), cell, cell, Format::Rgb8) {
                self.canvas.blit(&c, x, y);
            }
            for (b, text) in &p.labels {
                self.labels
                    .push((b.offset(x as f32, y as f32), text.clone()));
            }
        }
        for (i, line) in lines.iter().enumerate() {
            let size = if i == 0 { 17.0 } else { 14.0 };
            let style = TextStyle::new(size, [30, 30, 30]);
            let line = fit_middle(line, size, self.text_width);
            let b = self.canvas.text(
                (self.text_x as f32, y as f32 + 12.0 + 22.0 * i as f32),
                &line,
                &style,
            );
            self.labels.push((b, line));
        }
    }

    /// The sheet drawn, and the boxes of its labels.
    pub fn finish(self) -> (Canvas<Vec<u8>>, Labels) {
        (self.canvas, self.labels)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pictures_land_in_their_cells_and_their_labels_move_with_them() {
        let cell = 4;
        let red = Picture {
            pixels: [255u8, 0, 0].repeat((cell * cell) as usize),
            labels: vec![(
                Rect {
                    x0: 1.0,
                    y0: 1.0,
                    x1: 2.0,
                    y1: 2.0,
                },
                "a".into(),
            )],
        };
        let mut sheet = ContactSheet::new(cell, 2, 100, 2);
        sheet.row(1, &[None, Some(red)], &[]);
        let (canvas, labels) = sheet.finish();
        assert_eq!((canvas.width(), canvas.height()), (108, 28));
        let px = |x: u32, y: u32| {
            let i = 3 * (y * canvas.width() + x) as usize;
            [
                canvas.bytes()[i],
                canvas.bytes()[i + 1],
                canvas.bytes()[i + 2],
            ]
        };
        // Row 1 starts at 4 + 10 = 14 px; column 1 at 4 px.
        assert_eq!(px(5, 15), [255, 0, 0]);
        assert_eq!(px(1, 15), [255, 255, 255], "column 0 stays white");
        assert_eq!(px(5, 1), [255, 255, 255], "row 0 stays white");
        assert_eq!(labels[0].0.x0, 5.0);
        assert_eq!(labels[0].0.y0, 15.0);
    }
}
