//! The picture of a computed grid, as PNG and SVG: what `gonio calc --plot` writes.
//!
//! The grid's rectangle is drawn in its own coordinates, metres along `u` (right) and `v` (up)
//! from its origin, aspect kept, with ticks in metres. A horizontal plane (`height`/`min`/`max`)
//! therefore reads as a plan seen from above, +x right and −z up; a wall as seen from its lit
//! side. Inside it:
//!
//! - the maintained illuminance in false colour: the renderer's scale
//!   ([`gonio_scene::false_colour`], the one `gonio render --false-colour` uses: one-stop
//!   bands from Emax rounded up to 1-2-5), over the clamped bilinear field of the points (the
//!   value at each point, interpolated between them, constant from the outermost points to the
//!   edges), with its legend;
//! - isolux lines at round levels ([`isoline_levels`]) by marching squares, each level labelled;
//! - the value at every point, when there are at most [`PlotOptions::max_labelled_points`] and
//!   they fit their cells;
//! - every luminaire whose position, projected along the grid's normal, falls on the rectangle
//!   (or within [`MARK_MARGIN_PX`] of it), marked and named;
//! - a caption with the statistics: points and spacing, Ē, Emin, Emax, U0, Ud, MF, PASS/FAIL
//!   against the requirements, and what light the values hold (direct light only, or with the
//!   interreflections and how they were computed).
//!
//! [`plot`] returns both files' contents; it never touches the file system.

mod caption;
mod draw;
mod isolines;

use gonio_canvas::{Align, measure};
use gonio_scene::Scene;
use gonio_scene::false_colour::{FalseColour, Scale, format_lux};

use crate::compute::GridResult;
use crate::error::Error;
use crate::grid::Grid;
use caption::caption;
use draw::{Drawing, Label, Rgb, Shape};

pub use caption::format_value;

pub use isolines::{
    Isoline, decimals_for, isoline_levels, isoline_step, isolines, regions_at_least,
};

/// How far outside the rectangle a projected luminaire may fall and still be marked, pixels
/// (a downlight 2 cm above the top of a wall grid is still that wall's light).
pub const MARK_MARGIN_PX: f64 = 12.0;

/// A luminaire to mark on the plot.
#[derive(Debug, Clone, PartialEq)]
pub struct LightMark {
    /// Its name.
    pub name: String,
    /// Photometric centre, metres.
    pub position: [f64; 3],
    /// Whether it is on (off ones are drawn hollow and grey).
    pub enabled: bool,
}

impl LightMark {
    /// Every light of `scene`.
    pub fn of_scene(scene: &Scene) -> Vec<LightMark> {
        scene
            .lights
            .iter()
            .map(|l| LightMark {
                name: l.name.clone(),
                position: l.position,
                enabled: l.enabled,
            })
            .collect()
    }
}

/// How the plot is drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotOptions {
    /// The longer side of the grid's rectangle in the picture, pixels (64 to 8192; default 720).
    /// A very elongated grid gets up to four times that along its length so that its short
    /// side is still 120 pixels.
    pub size: u32,
    /// Most points whose values are printed (default 400); more, and the picture shows only
    /// colours and isolines.
    pub max_labelled_points: usize,
    /// The false-colour scale (default: the renderer's, topped at Emax rounded up to 1-2-5).
    pub false_colour: FalseColour,
}

impl Default for PlotOptions {
    fn default() -> Self {
        PlotOptions {
            size: 720,
            max_labelled_points: 400,
            false_colour: FalseColour::default(),
        }
    }
}

/// A finished plot.
#[derive(Debug, Clone)]
pub struct Plot {
    /// The PNG file.
    pub png: Vec<u8>,
    /// The SVG document.
    pub svg: String,
    /// Picture width, pixels.
    pub width: u32,
    /// Picture height, pixels.
    pub height: u32,
    /// The grid's rectangle in the picture: left, top, right, bottom (pixels, whole numbers);
    /// `u` runs right from the bottom-left corner, `v` up.
    pub frame: [f64; 4],
    /// The false-colour scale used.
    pub scale: Scale,
    /// The isolux lines drawn, one per level (lowest first), in metres along `u` and `v`.
    pub isolines: Vec<Isoline>,
    /// Whether the values are printed at the points.
    pub values_shown: bool,
}

impl Plot {
    /// The pixel position (x right, y down; pixel (i, j) spans [i, i + 1) × [j, j + 1)) of the
    /// point `a` metres along `u` and `b` along `v` from the grid's origin.
    pub fn to_pixel(&self, grid: &Grid, a: f64, b: f64) -> (f64, f64) {
        let (lu, lv) = sides(grid);
        let [x0, y0, x1, y1] = self.frame;
        (x0 + a / lu * (x1 - x0), y1 - b / lv * (y1 - y0))
    }
}

const INK: Rgb = [20, 20, 20];
const GREY: Rgb = [110, 110, 110];
const WHITE: Rgb = [255, 255, 255];
const PASS_GREEN: Rgb = [20, 120, 40];
const FAIL_RED: Rgb = [190, 20, 20];
/// Em sizes, pixels: title, caption, ticks and legend, labels on the field.
const TITLE: f32 = 18.0;
const TEXT: f32 = 14.0;
const SMALL: f32 = 12.0;
const LABEL: f32 = 11.0;
const PAD: f64 = 16.0;
/// The shortest side of the rectangle an elongated grid is stretched to, pixels.
const MIN_SHORT_PX: f64 = 120.0;
/// Isolines at least this long get a label each; a level with none gets one on its longest.
const LABEL_EVERY_PX: f64 = 90.0;

/// Sides of the grid's rectangle, |u| and |v|, metres.
fn sides(grid: &Grid) -> (f64, f64) {
    let len = |a: [f64; 3]| (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    (len(grid.u), len(grid.v))
}

fn line_height(size: f32) -> f64 {
    f64::from(measure("0", size).height())
}

fn ascent(size: f32) -> f64 {
    f64::from(measure("0", size).ascent)
}

fn text_width(text: &str, size: f32) -> f64 {
    f64::from(measure(text, size).width)
}

/// The clamped bilinear field of the points at fractions (`fa`, `fb`) of `u` and `v`.
fn field_at(grid: &Grid, lux: &[f64], fa: f64, fb: f64) -> f64 {
    let axis = |f: f64, n: usize| {
        let x = (f * n as f64 - 0.5).clamp(0.0, (n - 1) as f64);
        let i = (x.floor() as usize).min(n.saturating_sub(2));
        (i, x - i as f64, (i + 1).min(n - 1))
    };
    let (i0, tx, i1) = axis(fa, grid.nx);
    let (j0, ty, j1) = axis(fb, grid.ny);
    let at = |i: usize, j: usize| lux[j * grid.nx + i];
    let bottom = at(i0, j0) + (at(i1, j0) - at(i0, j0)) * tx;
    let top = at(i0, j1) + (at(i1, j1) - at(i0, j1)) * tx;
    bottom + (top - bottom) * ty
}

/// The scale's colour for an illuminance.
pub fn colour_of(scale: &Scale, lux: f64) -> Rgb {
    scale.colour_srgb8(scale.band_of(lux).map_or(0, |b| b as usize + 1))
}

/// Black or white, whichever reads on `background`.
fn ink_on(background: Rgb) -> Rgb {
    let y = 0.2126 * f64::from(background[0])
        + 0.7152 * f64::from(background[1])
        + 0.0722 * f64::from(background[2]);
    if y > 140.0 { INK } else { WHITE }
}

/// A text with a white box behind it, centred on `c`.
fn boxed_label(shapes: &mut Vec<Shape>, c: (f64, f64), text: String, class: &'static str) {
    let (w, h) = (text_width(&text, LABEL), line_height(LABEL));
    shapes.push(Shape::Rect {
        r: [
            c.0 - w / 2.0 - 2.0,
            c.1 - h / 2.0,
            c.0 + w / 2.0 + 2.0,
            c.1 + h / 2.0,
        ],
        fill: Some((WHITE, 0.85)),
        stroke: None,
    });
    let m = measure(&text, LABEL);
    shapes.push(Shape::Text(Label {
        at: (c.0, c.1 + f64::from(m.ascent - m.descent) / 2.0),
        text,
        size: LABEL,
        colour: INK,
        align: Align::Centre,
        class,
    }));
}

/// The point at half the length of a polyline, and the length.
fn midpoint(points: &[(f64, f64)]) -> ((f64, f64), f64) {
    let seg = |a: (f64, f64), b: (f64, f64)| ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
    let total: f64 = points.windows(2).map(|p| seg(p[0], p[1])).sum();
    let mut left = total / 2.0;
    for p in points.windows(2) {
        let l = seg(p[0], p[1]);
        if l >= left && l > 0.0 {
            let t = left / l;
            return (
                (
                    p[0].0 + (p[1].0 - p[0].0) * t,
                    p[0].1 + (p[1].1 - p[0].1) * t,
                ),
                total,
            );
        }
        left -= l;
    }
    (points.first().copied().unwrap_or((0.0, 0.0)), total)
}

/// Draws `result` on `grid`, with `lights` marked, as PNG and SVG.
///
/// Fails (never panics) when `result` does not hold one finite value per point of `grid`.
pub fn plot(
    grid: &Grid,
    result: &GridResult,
    lights: &[LightMark],
    options: &PlotOptions,
) -> Result<Plot, Error> {
    let lux = &result.lux;
    let (lu, lv) = sides(grid);
    let levels = isoline_levels(result.stats.e_min, result.stats.e_max);
    let lines = isolines(grid, lux, &levels)?;
    let scale = options.false_colour.scale_for_max(result.stats.e_max);

    // The rectangle's size: the longer side `size` pixels, stretched if the short one is thin.
    let size = f64::from(options.size.clamp(64, 8192));
    let mut s = size / lu.max(lv);
    if lu.min(lv) * s < MIN_SHORT_PX {
        s = (MIN_SHORT_PX / lu.min(lv)).min(4.0 * size / lu.max(lv));
    }
    let (fw, fh) = ((lu * s).round().max(1.0), (lv * s).round().max(1.0));

    // Ticks: the same round step in metres on both axes.
    let step = gonio_canvas::nice_step(lu.max(lv));
    let digits = decimals_for(step);
    let ticks = |len: f64| -> Vec<f64> {
        (0..)
            .map(|k| f64::from(k) * step)
            .take_while(|&t| t <= len * (1.0 + 1e-9))
            .take(200)
            .collect()
    };
    let (tu, tv) = (ticks(lu), ticks(lv));
    let tick_label = |t: f64| format!("{t:.digits$}");
    let v_label_w = tv
        .iter()
        .map(|&t| text_width(&tick_label(t), SMALL))
        .chain([text_width("v (m)", SMALL)])
        .fold(0.0, f64::max);

    let x0 = (PAD + v_label_w + 8.0).ceil();
    let y0 = (PAD + line_height(TITLE) + 6.0 + line_height(SMALL) + 4.0).ceil();
    let (x1, y1) = (x0 + fw, y0 + fh);
    let frame = [x0, y0, x1, y1];
    let px = |a: f64, b: f64| (x0 + a / lu * fw, y1 - b / lv * fh);

    // The legend's geometry, right of the rectangle.
    let row_h = 18.0;
    let edges = scale.edges();
    let bands = scale.bands as usize;
    let legend_labels: Vec<String> = (0..bands)
        .rev()
        .map(|k| format_lux(edges[k]))
        .chain([format!("<{}", format_lux(edges[0]))])
        .collect();
    let legend_x = x1 + 28.0;
    let legend_text_x = legend_x + 16.0 + 6.0;
    let legend_w = 22.0
        + legend_labels
            .iter()
            .map(|l| text_width(l, SMALL))
            .fold(text_width("lux", SMALL), f64::max);
    let legend_h = (bands as f64 + 2.0) * row_h;

    let below_h = 8.0 + 2.0 * line_height(SMALL) + 4.0;
    let captions = caption(grid, result);
    let caption_step = (1.4 * f64::from(TEXT)).round();
    let caption_top = (y1 + below_h).max(y0 + legend_h) + 12.0;
    let caption_w = captions
        .iter()
        .map(|(l, _)| text_width(l, TEXT))
        .fold(0.0, f64::max);
    let title = format!("{}: maintained illuminance (lux)", grid.name);
    let width = (legend_x + legend_w + PAD)
        .max(PAD + caption_w + PAD)
        .max(PAD + text_width(&title, TITLE) + PAD)
        .ceil();
    let height = (caption_top + captions.len() as f64 * caption_step + PAD).ceil();

    let mut shapes = Vec::new();
    shapes.push(Shape::Text(Label {
        at: (PAD, PAD + ascent(TITLE)),
        text: title,
        size: TITLE,
        colour: INK,
        align: Align::Left,
        class: "title",
    }));

    // The field: every pixel of the PNG, and for the SVG the region at or above each band edge
    // painted over the one below it.
    let (w, h) = (fw as i64, fh as i64);
    let mut pixels = Vec::with_capacity((w * h) as usize);
    for y in 0..h {
        for x in 0..w {
            let fa = (x as f64 + 0.5) / fw;
            let fb = 1.0 - (y as f64 + 0.5) / fh;
            pixels.push(colour_of(&scale, field_at(grid, lux, fa, fb)));
        }
    }
    let thresholds: Vec<f64> = edges[..bands]
        .iter()
        .copied()
        .filter(|&e| e <= result.stats.e_max)
        .collect();
    let mut regions = vec![(scale.colour_srgb8(0), format!("M{x0} {y0}H{x1}V{y1}H{x0}Z"))];
    for (k, rings) in regions_at_least(grid, lux, &thresholds)?
        .into_iter()
        .enumerate()
    {
        let mut d = String::new();
        for ring in rings {
            for (n, p) in ring.iter().enumerate() {
                let (x, y) = px(p[0], p[1]);
                d.push_str(&format!("{}{x:.2} {y:.2}", if n == 0 { "M" } else { "L" }));
            }
            d.push('Z');
        }
        if !d.is_empty() {
            regions.push((scale.colour_srgb8(k + 1), d));
        }
    }
    shapes.push(Shape::Field {
        x0: x0 as i64,
        y0: y0 as i64,
        w,
        h,
        pixels,
        regions,
    });
    shapes.push(Shape::Rect {
        r: [x0, y0, x1, y1],
        fill: None,
        stroke: Some(GREY),
    });

    // Isolux lines, then the values, then the lines' labels on top of both.
    let level_digits = isoline_step(result.stats.e_min, result.stats.e_max).map_or(0, decimals_for);
    let mut labels = Vec::new();
    for iso in &lines {
        let text = format!("{:.*}", level_digits, iso.level);
        let mut placed = Vec::new();
        for line in &iso.lines {
            let points: Vec<(f64, f64)> = line.iter().map(|p| px(p[0], p[1])).collect();
            placed.push(midpoint(&points));
            shapes.push(Shape::Line {
                points,
                width: 1.3,
                colour: INK,
                class: "isoline",
                lux: Some(iso.level),
            });
        }
        let long: Vec<(f64, f64)> = placed
            .iter()
            .filter(|(_, len)| *len >= LABEL_EVERY_PX)
            .map(|(c, _)| *c)
            .take(6)
            .collect();
        let chosen = if long.is_empty() {
            placed
                .iter()
                .max_by(|a, b| a.1.total_cmp(&b.1))
                .map(|(c, _)| vec![*c])
                .unwrap_or_default()
        } else {
            long
        };
        for c in chosen {
            labels.push((c, text.clone()));
        }
    }

    let n = grid.nx * grid.ny;
    let mut values_shown = false;
    if n <= options.max_labelled_points {
        let texts: Vec<String> = lux.iter().map(|&v| format_value(v)).collect();
        let (cw, ch) = (fw / grid.nx as f64, fh / grid.ny as f64);
        let widest = texts
            .iter()
            .max_by(|a, b| text_width(a, 12.0).total_cmp(&text_width(b, 12.0)))
            .cloned()
            .unwrap_or_default();
        let mut size = 12.0f32;
        while size >= 7.0
            && (text_width(&widest, size) > 0.85 * cw || line_height(size) > 0.95 * ch)
        {
            size -= 0.5;
        }
        if size >= 7.0 {
            values_shown = true;
            let m = measure("0", size);
            let lift = f64::from(m.ascent - m.descent) / 2.0;
            for (k, text) in texts.into_iter().enumerate() {
                let (i, j) = (k % grid.nx, k / grid.nx);
                let c = px(
                    (i as f64 + 0.5) / grid.nx as f64 * lu,
                    (j as f64 + 0.5) / grid.ny as f64 * lv,
                );
                shapes.push(Shape::Text(Label {
                    at: (c.0, c.1 + lift),
                    text,
                    size,
                    colour: ink_on(colour_of(&scale, lux[k])),
                    align: Align::Centre,
                    class: "value",
                }));
            }
        }
    }
    for (c, text) in labels {
        boxed_label(&mut shapes, c, text, "isoline-label");
    }

    // Luminaires, projected along the normal onto the plane.
    let (du, dv) = (grid.u.map(|c| c / lu), grid.v.map(|c| c / lv));
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    for light in lights {
        let d = [0, 1, 2].map(|k| light.position[k] - grid.origin[k]);
        let c = px(dot(d, du), dot(d, dv));
        let m = MARK_MARGIN_PX;
        if !(c.0 >= x0 - m && c.0 <= x1 + m && c.1 >= y0 - m && c.1 <= y1 + m) {
            continue;
        }
        let colour = if light.enabled { INK } else { GREY };
        shapes.push(Shape::Circle {
            c,
            r: 5.5,
            fill: Some(WHITE),
            stroke: Some((colour, 1.5)),
        });
        if light.enabled {
            shapes.push(Shape::Circle {
                c,
                r: 1.8,
                fill: Some(INK),
                stroke: None,
            });
        }
        let name = if light.enabled {
            light.name.clone()
        } else {
            format!("{} (off)", light.name)
        };
        let w = text_width(&name, LABEL);
        boxed_label(
            &mut shapes,
            (c.0 + 9.0 + w / 2.0, c.1 - 9.0),
            name,
            "luminaire-label",
        );
    }

    // Axes: ticks in metres below and left of the rectangle.
    for &t in &tu {
        let x = px(t, 0.0).0;
        shapes.push(Shape::Line {
            points: vec![(x, y1), (x, y1 + 4.0)],
            width: 1.0,
            colour: GREY,
            class: "tick",
            lux: None,
        });
        shapes.push(Shape::Text(Label {
            at: (x, y1 + 6.0 + ascent(SMALL)),
            text: tick_label(t),
            size: SMALL,
            colour: INK,
            align: Align::Centre,
            class: "tick",
        }));
    }
    shapes.push(Shape::Text(Label {
        at: (
            (x0 + x1) / 2.0,
            y1 + 8.0 + line_height(SMALL) + ascent(SMALL),
        ),
        text: "u (m)".into(),
        size: SMALL,
        colour: INK,
        align: Align::Centre,
        class: "tick",
    }));
    let lift = {
        let m = measure("0", SMALL);
        f64::from(m.ascent - m.descent) / 2.0
    };
    for &t in &tv {
        let y = px(0.0, t).1;
        shapes.push(Shape::Line {
            points: vec![(x0 - 4.0, y), (x0, y)],
            width: 1.0,
            colour: GREY,
            class: "tick",
            lux: None,
        });
        shapes.push(Shape::Text(Label {
            at: (x0 - 6.0, y + lift),
            text: tick_label(t),
            size: SMALL,
            colour: INK,
            align: Align::Right,
            class: "tick",
        }));
    }
    shapes.push(Shape::Text(Label {
        at: (x0 - 6.0, y0 - 6.0 - line_height(SMALL) / 2.0 + lift),
        text: "v (m)".into(),
        size: SMALL,
        colour: INK,
        align: Align::Right,
        class: "tick",
    }));

    // The legend: the renderer's bands, highest at the top, each labelled with its lower edge.
    shapes.push(Shape::Text(Label {
        at: (legend_text_x, y0 + row_h / 2.0 + lift),
        text: "lux".into(),
        size: SMALL,
        colour: INK,
        align: Align::Left,
        class: "legend",
    }));
    for (r, label) in legend_labels.into_iter().enumerate() {
        let y = y0 + (r as f64 + 1.0) * row_h;
        let slot = if r == bands { 0 } else { bands - r };
        shapes.push(Shape::Rect {
            r: [legend_x, y + 1.0, legend_x + 16.0, y + row_h - 1.0],
            fill: Some((scale.colour_srgb8(slot), 1.0)),
            stroke: None,
        });
        shapes.push(Shape::Text(Label {
            at: (legend_text_x, y + row_h / 2.0 + lift),
            text: label,
            size: SMALL,
            colour: INK,
            align: Align::Left,
            class: "legend",
        }));
    }

    for (k, (text, colour)) in captions.into_iter().enumerate() {
        shapes.push(Shape::Text(Label {
            at: (PAD, caption_top + k as f64 * caption_step + ascent(TEXT)),
            text,
            size: TEXT,
            colour,
            align: Align::Left,
            class: "caption",
        }));
    }

    let drawing = Drawing {
        width: width as u32,
        height: height as u32,
        shapes,
    };
    let png = gonio_scene::encode_png(drawing.width, drawing.height, &drawing.to_rgba()).map_err(
        |e| Error::Plot {
            grid: grid.name.clone(),
            message: e.to_string(),
            source: Some(Box::new(e)),
        },
    )?;
    Ok(Plot {
        png,
        svg: drawing.to_svg(),
        width: drawing.width,
        height: drawing.height,
        frame,
        scale,
        isolines: lines,
        values_shown,
    })
}
