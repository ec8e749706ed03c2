//! The diagram laid out: the curves in candela, the rings and their labels, the angle labels,
//! the title, the legend and the maximum, each label placed from its measured box so none
//! overlaps another.

use std::f64::consts::PI;

use gonio_canvas::{Align, Rect, TextMetrics, TextStyle, VAlign, fit_middle, layout, measure};

use super::{
    C0_COLOUR, C90_COLOUR, Diagram, GRID, LABEL, Label, Rgb, Shape, format_cd, text_size_for,
};

impl Diagram {
    /// Draws the diagram of `intensity(θ, φ)` (radians, candela), `size` pixels square, titled
    /// `title` (e.g. the file name).
    pub fn polar(intensity: impl Fn(f64, f64) -> f64, size: u32, title: &str) -> Diagram {
        // Sample both planes first: the largest value sets the rings.
        let c0 = plane(&intensity, 0.0);
        let c90 = plane(&intensity, PI / 2.0);
        let max = c0.iter().chain(&c90).map(|p| p.1).fold(0.0, f64::max);
        let step = gonio_canvas::nice_step(max);
        let rings = (max / step).ceil().max(1.0) as u32;
        let ring_max = step * f64::from(rings);
        let mut p = Placer::new(size);
        let (sz, edge, gap, line) = (p.sz, p.edge, p.gap, p.line);

        // Title on top, shortened in the middle to the width.
        let mut top = edge;
        let title = fit_middle(title, p.ts, (sz - 2.0 * edge) as f32);
        if !title.is_empty() {
            p.put(Label {
                at: (sz / 2.0, top + f64::from(p.m.ascent)),
                text: title,
                align: Align::Centre,
                colour: [0, 0, 0],
            });
            top += line + gap;
        }
        let (bottom, legend_lines) = p.legend(max);

        // The plot between them: room for the angle labels (a line above and below, the widest
        // label beside) outside the outer ring.
        let below = bottom - gap;
        let side = ["30°", "60°", "90°", "120°", "150°"]
            .iter()
            .map(|t| p.width(t))
            .fold(0.0, f64::max);
        let radius = ((below - top) / 2.0 - line - gap)
            .min(sz / 2.0 - edge - gap - side)
            .max(1.0);
        let centre = (sz / 2.0, (top + below) / 2.0);
        let mut d = Diagram {
            size,
            centre,
            radius,
            ring_max,
            text_size: p.ts,
            shapes: Vec::new(),
        };
        for k in 1..=rings {
            d.shapes.push(Shape::Circle {
                c: centre,
                r: radius * f64::from(k) / f64::from(rings),
                colour: GRID,
            });
        }
        for deg in (0..360).step_by(30) {
            let a = f64::from(deg).to_radians();
            d.shapes.push(Shape::Path {
                points: vec![centre, d.at(a, ring_max)],
                colour: GRID,
                width: 1.0,
                dash: 0.0,
            });
        }
        p.angle_labels(centre, radius);
        p.ring_labels(centre, radius, rings, step);
        for (points, colour, dash) in [(&c0, C0_COLOUR, 0.0), (&c90, C90_COLOUR, 8.0)] {
            let pts = points.iter().map(|&(a, v)| d.at(a, v)).collect();
            d.shapes.push(Shape::Path {
                points: pts,
                colour,
                width: 2.0,
                dash,
            });
        }
        d.shapes.extend(legend_lines);
        d.shapes.extend(p.labels.into_iter().map(Shape::Text));
        d
    }

    /// The line box of every label, in the order of the shapes, as the PNG draws them
    /// (gonio-canvas's [`layout`] at [`Diagram::text_size`]).
    pub fn label_boxes(&self) -> Vec<(Rect, &Label)> {
        self.shapes
            .iter()
            .filter_map(|s| match s {
                Shape::Text(l) => Some((
                    layout(
                        (l.at.0 as f32, l.at.1 as f32),
                        &l.text,
                        &self.label_style(l),
                    ),
                    l,
                )),
                _ => None,
            })
            .collect()
    }

    pub(super) fn label_style(&self, l: &Label) -> TextStyle {
        TextStyle::new(self.text_size, l.colour).anchored(l.align, VAlign::Baseline)
    }

    /// The pixel position of intensity `v` at signed angle `a` from nadir (positive: right).
    pub fn at(&self, a: f64, v: f64) -> (f64, f64) {
        let r = self.radius * v / self.ring_max;
        (self.centre.0 + r * a.sin(), self.centre.1 + r * a.cos())
    }
}

/// The curve of one plane pair, C`phi_right` on the right and C`phi_right`+180 on the left, as
/// (signed angle from nadir, candela) every half degree.
fn plane(intensity: &impl Fn(f64, f64) -> f64, phi_right: f64) -> Vec<(f64, f64)> {
    let steps = 360;
    (0..=2 * steps)
        .map(|k| {
            // k in 0..=steps walks the right half from nadir to zenith, then the left half back
            // down, so the closed curve is one path.
            let (theta, phi) = if k <= steps {
                (PI * f64::from(k) / f64::from(steps), phi_right)
            } else {
                (
                    PI * f64::from(2 * steps - k) / f64::from(steps),
                    phi_right + PI,
                )
            };
            let side = if k <= steps { 1.0 } else { -1.0 };
            (side * theta, intensity(theta, phi).max(0.0))
        })
        .collect()
}

/// The labels of a diagram being laid out, each placed from its measured box, and the sizes
/// they are laid out with.
struct Placer {
    /// The picture's side, pixels.
    sz: f64,
    /// Em size of the labels.
    ts: f32,
    /// The line box of the labels' face at `ts`.
    m: TextMetrics,
    /// Height of a line.
    line: f64,
    /// Between labels and from the edges: a third of the text size, at least 3 px.
    gap: f64,
    /// From the picture's edges: 2 % of its side, at least the gap.
    edge: f64,
    /// The labels so far.
    labels: Vec<Label>,
    /// Their boxes.
    placed: Vec<Rect>,
}

impl Placer {
    fn new(size: u32) -> Placer {
        let sz = f64::from(size);
        let ts = text_size_for(size);
        let m = measure("", ts);
        let gap = f64::from(ts / 3.0).max(3.0);
        Placer {
            sz,
            ts,
            m,
            line: f64::from(m.height()),
            gap,
            edge: (0.02 * sz).max(gap),
            labels: Vec::new(),
            placed: Vec::new(),
        }
    }

    fn style(&self, align: Align) -> TextStyle {
        TextStyle::new(self.ts, LABEL).anchored(align, VAlign::Baseline)
    }

    fn width(&self, text: &str) -> f64 {
        f64::from(measure(text, self.ts).width)
    }

    fn put(&mut self, label: Label) {
        self.placed.push(layout(
            (label.at.0 as f32, label.at.1 as f32),
            &label.text,
            &self.style(label.align),
        ));
        self.labels.push(label);
    }

    /// Legend and maximum at the bottom: items flow left to right, onto a row above when the
    /// next does not fit; the maximum is pushed to the right end of its row. Returns the top of
    /// the legend and its sample lines.
    fn legend(&mut self, max: f64) -> (f64, Vec<Shape>) {
        let (sz, edge, gap, line, m) = (self.sz, self.edge, self.gap, self.line, self.m);
        let sample = 2.2 * f64::from(self.ts);
        let max_text = format!("max {} cd", format_cd(max));
        let items: Vec<(Option<(Rgb, f64)>, String)> = vec![
            (Some((C0_COLOUR, 0.0)), "C0–C180".to_owned()),
            (Some((C90_COLOUR, 8.0)), "C90–C270".to_owned()),
            (None, max_text),
        ];
        let item_width = |item: &(Option<(Rgb, f64)>, String)| {
            self.width(&item.1) + if item.0.is_some() { sample + gap } else { 0.0 }
        };
        let widths: Vec<f64> = items.iter().map(item_width).collect();
        let mut rows: Vec<Vec<usize>> = vec![Vec::new()];
        let mut used = 0.0;
        for (k, &w) in widths.iter().enumerate() {
            let row = rows.last_mut().expect("a row");
            if !row.is_empty() && used + 2.0 * gap + w > sz - 2.0 * edge {
                rows.push(vec![k]);
                used = w;
            } else {
                used += if row.is_empty() { 0.0 } else { 2.0 * gap } + w;
                row.push(k);
            }
        }
        let bottom = sz - edge - rows.len() as f64 * line - (rows.len() - 1) as f64 * gap / 2.0;
        let mut legend_lines = Vec::new();
        for (r, row) in rows.iter().enumerate() {
            let baseline = bottom + r as f64 * (line + gap / 2.0) + f64::from(m.ascent);
            let mut x = edge;
            for &k in row {
                let (sample_style, text) = &items[k];
                match sample_style {
                    Some((colour, dash)) => {
                        // The sample line at the height of the text's middle.
                        let y = baseline - f64::from(m.ascent - m.descent) / 2.0;
                        legend_lines.push(Shape::Path {
                            points: vec![(x, y), (x + sample, y)],
                            colour: *colour,
                            width: 2.0,
                            dash: *dash,
                        });
                        self.put(Label {
                            at: (x + sample + gap, baseline),
                            text: text.clone(),
                            align: Align::Left,
                            colour: LABEL,
                        });
                    }
                    None => self.put(Label {
                        at: (sz - edge, baseline),
                        text: text.clone(),
                        align: Align::Right,
                        colour: LABEL,
                    }),
                }
                x += widths[k] + 2.0 * gap;
            }
        }
        (bottom, legend_lines)
    }

    /// Angle labels outside the outer ring: 0° at the bottom, 180° at the top, both sides.
    /// Each box is pushed out along its direction until its nearest point is `gap` beyond the
    /// ring.
    fn angle_labels(&mut self, centre: (f64, f64), radius: f64) {
        let (gap, line) = (self.gap, self.line);
        for deg in (0..=180).step_by(30) {
            for sign in [1.0, -1.0] {
                if sign < 0.0 && (deg == 0 || deg == 180) {
                    continue;
                }
                let a = sign * f64::from(deg).to_radians();
                let text = format!("{deg}°");
                let (hw, hh) = (self.width(&text) / 2.0, line / 2.0);
                let (ux, uy) = (a.sin(), a.cos());
                let mut t = radius + gap;
                let mut box_centre = (0.0, 0.0);
                for _ in 0..8 {
                    box_centre = (centre.0 + t * ux + ux * hw, centre.1 + t * uy + uy * hh);
                    // Distance from the plot's centre to the nearest point of the box.
                    let dx = ((box_centre.0 - centre.0).abs() - hw).max(0.0);
                    let dy = ((box_centre.1 - centre.1).abs() - hh).max(0.0);
                    let short = radius + gap - dx.hypot(dy);
                    if short <= 0.01 {
                        break;
                    }
                    t += short;
                }
                let baseline = box_centre.1 - hh + f64::from(self.m.ascent);
                self.put(Label {
                    at: (box_centre.0, baseline),
                    text,
                    align: Align::Centre,
                    colour: LABEL,
                });
            }
        }
    }

    /// Ring labels beside the upward spoke, just below each ring, outermost first: right of the
    /// spoke, else left of it where that would touch a label already placed, else left out;
    /// rings closer than a line keep every other label. On a small plot the outer ring's
    /// "N cd" reaches the 150° label on both sides: the rings then say the bare number (the
    /// maximum below still gives the unit).
    fn ring_labels(&mut self, centre: (f64, f64), radius: f64, rings: u32, step: f64) {
        let (gap, line, m) = (self.gap, self.line, self.m);
        let spacing = radius / f64::from(rings);
        let stride = ((line + 2.0) / spacing).ceil().max(1.0) as usize;
        let place = |p: &Placer, k: u32, unit: bool| -> Option<Label> {
            let v = format_cd(step * f64::from(k));
            let text = if unit { format!("{v} cd") } else { v };
            let r = radius * f64::from(k) / f64::from(rings);
            let baseline = centre.1 - r + 2.0 + f64::from(m.ascent);
            if baseline + f64::from(m.descent) > centre.1 {
                return None;
            }
            [
                (centre.0 + gap, Align::Left),
                (centre.0 - gap, Align::Right),
            ]
            .into_iter()
            .find(|&(x, align)| {
                let b = layout((x as f32, baseline as f32), &text, &p.style(align));
                p.placed.iter().all(|q| !q.inflated(1.0).overlaps(&b))
            })
            .map(|(x, align)| Label {
                at: (x, baseline),
                text: text.clone(),
                align,
                colour: LABEL,
            })
        };
        let unit = place(self, rings, true).is_some();
        for k in (1..=rings).rev().step_by(stride) {
            if let Some(label) = place(self, k, unit) {
                self.put(label);
            }
        }
    }
}
