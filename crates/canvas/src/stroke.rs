//! Antialiased polylines, solid or dashed: the diagram's rings, spokes and candela curves.
//!
//! A pixel's coverage is `half width + ½ − distance` from its centre to the nearest segment,
//! clamped to 0..1: a one-pixel ramp at the edge, which is what makes a curve look smooth.
//! Coverage of a whole polyline is gathered first (the maximum over its segments), so joints
//! and overlaps are not painted twice.

use crate::{Canvas, Mask, Rgb};

/// A point in pixels, x right, y down; (0.5, 0.5) is the centre of the top-left pixel.
pub type Point = (f64, f64);

impl<B: AsRef<[u8]> + AsMut<[u8]>> Canvas<B> {
    /// A straight line from `a` to `b`, `width` pixels wide.
    pub fn line(&mut self, a: Point, b: Point, width: f64, colour: Rgb) {
        self.polyline(&[a, b], width, colour);
    }

    /// A line through `points`, `width` pixels wide, with round joints and ends.
    pub fn polyline(&mut self, points: &[Point], width: f64, colour: Rgb) {
        self.dashed_polyline(points, width, [0.0, 0.0], colour);
    }

    /// A line through `points` drawn in dashes of `dash[0]` pixels with gaps of `dash[1]`,
    /// measured along the line across its joints; a dash of 0 (or less) draws a solid line.
    pub fn dashed_polyline(&mut self, points: &[Point], width: f64, dash: [f64; 2], colour: Rgb) {
        let finite = |p: &&Point| p.0.is_finite() && p.1.is_finite();
        if !(width.is_finite() && width > 0.0) || points.iter().filter(finite).count() == 0 {
            return;
        }
        let half = width / 2.0;
        let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
        for p in points.iter().filter(finite) {
            (x0, y0) = (x0.min(p.0), y0.min(p.1));
            (x1, y1) = (x1.max(p.0), y1.max(p.1));
        }
        let pad = half + 1.0;
        let mut mask = Mask::new(
            (x0 - pad).floor() as i64,
            (y0 - pad).floor() as i64,
            (x1 + pad).ceil() as i64 + 1,
            (y1 + pad).ceil() as i64 + 1,
            self.width,
            self.height,
        );
        let (on, off) = (dash[0], dash[1].max(0.0));
        let dashed = on.is_finite() && on > 0.0 && off.is_finite();
        let mut travelled = 0.0;
        for pair in points.windows(2) {
            let (a, b) = (pair[0], pair[1]);
            if !(finite(&&a) && finite(&&b)) {
                continue;
            }
            let len = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
            if !dashed {
                segment(&mut mask, a, b, half);
            } else {
                // The parts of this segment that fall in the "on" phases of the pattern.
                let period = on + off;
                let at = |u: f64| (a.0 + (b.0 - a.0) * u / len, a.1 + (b.1 - a.1) * u / len);
                let mut s = 0.0;
                while s < len {
                    let phase = (travelled + s) % period;
                    let (is_on, left) = if phase < on {
                        (true, on - phase)
                    } else {
                        (false, period - phase)
                    };
                    let e = (s + left).min(len);
                    if is_on {
                        segment(&mut mask, at(s), at(e), half);
                    }
                    s = e + 1e-9;
                }
            }
            travelled += len;
        }
        mask.paint(self, colour);
    }
}

/// Adds the segment a–b of half width `half` to the mask.
fn segment(mask: &mut Mask, a: Point, b: Point, half: f64) {
    let pad = half + 1.0;
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len2 = dx * dx + dy * dy;
    let ys = (a.1.min(b.1) - pad).floor() as i64..=(a.1.max(b.1) + pad).ceil() as i64;
    let xs = (a.0.min(b.0) - pad).floor() as i64..=(a.0.max(b.0) + pad).ceil() as i64;
    // Only what the mask holds; a segment far off the image costs nothing.
    let ys = *ys.start().max(&mask.y0)..=*ys.end().min(&(mask.y0 + mask.h - 1));
    let xs = *xs.start().max(&mask.x0)..=*xs.end().min(&(mask.x0 + mask.w - 1));
    for y in ys {
        for x in xs.clone() {
            let (px, py) = (x as f64 + 0.5, y as f64 + 0.5);
            let t = if len2 > 0.0 {
                (((px - a.0) * dx + (py - a.1) * dy) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let (qx, qy) = (a.0 + t * dx - px, a.1 + t * dy - py);
            let cover = (half + 0.5 - (qx * qx + qy * qy).sqrt()).clamp(0.0, 1.0);
            if cover > 0.0 {
                mask.add(x, y, cover as f32);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::{Canvas, Format};

    fn white() -> Canvas<Vec<u8>> {
        Canvas::new(40, 20, Format::Rgb8, [255, 255, 255])
    }

    #[test]
    fn a_horizontal_line_covers_its_width_with_soft_edges() {
        let mut c = white();
        // Centre line y = 10, 2 px wide, spans y 9–11: rows 9 and 10 (centres 9.5 and 10.5,
        // ½ px from the line) are covered 1 + ½ − ½ = 1; rows 8 and 11 (1.5 px away) by 0.
        c.line((5.0, 10.0), (35.0, 10.0), 2.0, [0, 0, 0]);
        assert_eq!(c.pixel(20, 9), Some([0, 0, 0, 255]));
        assert_eq!(c.pixel(20, 10), Some([0, 0, 0, 255]));
        assert_eq!(c.pixel(20, 8), Some([255, 255, 255, 255]));
        assert_eq!(c.pixel(20, 11), Some([255, 255, 255, 255]));
        // 1 px wide at y = 10.25 spans y 9.75–10.75: a quarter of row 9 and three quarters of
        // row 10, the areas a box filter gives; intermediate values, not black or white.
        let mut c = white();
        c.line((5.0, 10.25), (35.0, 10.25), 1.0, [0, 0, 0]);
        assert_eq!(c.pixel(20, 9), Some([191, 191, 191, 255])); // 255 · ¾
        assert_eq!(c.pixel(20, 10), Some([64, 64, 64, 255])); // 255 · ¼
        assert_eq!(c.pixel(20, 11), Some([255, 255, 255, 255]));
        // Beyond the ends (round caps of radius ½ and the 1 px ramp) nothing is drawn.
        assert_eq!(c.pixel(3, 10), Some([255, 255, 255, 255]));
        assert_eq!(c.pixel(36, 10), Some([255, 255, 255, 255]));
    }

    #[test]
    fn joints_are_not_painted_twice() {
        // Two segments meeting at x = 20: beside the joint, row 9 is covered ¼ by one segment and
        // 0.1 by the other's round end. Painted one after the other it would get 255 · ¾ · 0.9
        // = 172; gathered as one mask (the maximum) it is the straight run's 191.
        let mut c = white();
        c.polyline(
            &[(5.0, 10.25), (20.0, 10.25), (35.0, 10.25)],
            1.0,
            [0, 0, 0],
        );
        assert_eq!(c.pixel(19, 9), Some([191, 191, 191, 255]));
        assert_eq!(c.pixel(20, 9), Some([191, 191, 191, 255]));
    }

    #[test]
    fn dashes_leave_gaps_where_the_pattern_says() {
        let mut c = white();
        // Dashes of 6 with gaps of 4 from x = 0: on 0–6, off 6–10, on 10–16, …
        c.dashed_polyline(&[(0.0, 10.0), (40.0, 10.0)], 2.0, [6.0, 4.0], [0, 0, 0]);
        assert_eq!(c.pixel(3, 10), Some([0, 0, 0, 255]));
        assert_eq!(c.pixel(8, 10), Some([255, 255, 255, 255]));
        assert_eq!(c.pixel(13, 10), Some([0, 0, 0, 255]));
        assert_eq!(c.pixel(18, 10), Some([255, 255, 255, 255]));
    }

    #[test]
    fn degenerate_lines_do_not_panic() {
        let mut c = white();
        c.polyline(&[], 1.0, [0, 0, 0]);
        c.polyline(&[(f64::NAN, 1.0), (3.0, f64::INFINITY)], 1.0, [0, 0, 0]);
        c.polyline(&[(1e12, 1e12), (-1e12, 5.0)], 3.0, [0, 0, 0]);
        c.line((3.0, 3.0), (3.0, 3.0), 0.0, [0, 0, 0]);
        c.line((3.0, 3.0), (3.0, 3.0), 2.0, [0, 0, 0]);
        // The zero-length 2 px line is a dot of radius 1 around (3, 3): pixel (2, 2), whose
        // centre is 0.71 px away, is covered 1.5 − 0.71 = 0.79; (0, 0) not at all.
        assert_eq!(c.pixel(2, 2), Some([53, 53, 53, 255]));
        assert_eq!(c.pixel(0, 0), Some([255, 255, 255, 255]));
    }
}
