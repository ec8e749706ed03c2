//! The diagram checked against where the curves must be: candela labels, nadir down and C0
//! right, the SVG's rings and curves, the PNG's pixels and labels, no overlap at any size.

use gonio_canvas::Rect;

use super::*;

#[test]
fn candela_labels_group_thousands_and_drop_needless_decimals() {
    assert_eq!(format_cd(12500.0), "12 500");
    assert_eq!(format_cd(250.0), "250");
    assert_eq!(format_cd(2.5), "2.5");
}

/// A lobe I = 1000·cos θ toward nadir, brighter toward φ = 0 than φ = 180°.
fn lobe(theta: f64, phi: f64) -> f64 {
    1000.0 * theta.cos().max(0.0) * (0.75 + 0.25 * phi.cos())
}

#[test]
fn curves_are_placed_in_candela_with_nadir_down_and_c0_right() {
    let d = Diagram::polar(lobe, 800, "lobe.ies");
    assert_eq!(d.ring_max, 1000.0);
    // The first red stroke is the curve (the legend's sample line comes later).
    let Some(Shape::Path { points, .. }) = d.shapes.iter().find(
        |s| matches!(s, Shape::Path { colour, width, .. } if *colour == C0_COLOUR && *width == 2.0),
    ) else {
        panic!("no C0 curve");
    };
    // Nadir: 1000 cd straight below the centre, on the outer ring.
    let p = points[0];
    assert!((p.0 - d.centre.0).abs() < 1e-9);
    assert!((p.1 - (d.centre.1 + d.radius)).abs() < 1e-9);
    // 60° on the C0 side (right): 1000·0.5 = 500 cd; on the C180 side (left) 0.5·0.5·1000.
    let right = points[120];
    let r = ((right.0 - d.centre.0).powi(2) + (right.1 - d.centre.1).powi(2)).sqrt();
    assert!(right.0 > d.centre.0 && (r / d.radius - 0.5).abs() < 1e-9);
    let left = points[720 - 120];
    let r = ((left.0 - d.centre.0).powi(2) + (left.1 - d.centre.1).powi(2)).sqrt();
    assert!(left.0 < d.centre.0 && (r / d.radius - 0.25).abs() < 1e-9);
}

#[test]
fn svg_has_labelled_rings_and_both_curves() {
    let svg = Diagram::polar(lobe, 600, "a<b>.ies").to_svg();
    assert!(svg.starts_with("<svg"));
    assert!(svg.trim_end().ends_with("</svg>"));
    for label in [
        "200 cd",
        "1 000 cd",
        "30°",
        "C0–C180",
        "C90–C270",
        "a&lt;b&gt;.ies",
    ] {
        assert!(svg.contains(label), "missing {label}");
    }
    assert_eq!(svg.matches("<circle").count(), 5);
    assert!(svg.contains("stroke-dasharray"));
}

#[test]
fn png_pixels_show_the_curves_where_the_model_puts_them() {
    let d = Diagram::polar(lobe, 400, "lobe");
    let px = d.to_pixels();
    let at = |p: (f64, f64)| {
        let i = (p.1 as usize * 400 + p.0 as usize) * 3;
        [px[i], px[i + 1], px[i + 2]]
    };
    // On the C0 curve at 30° right of nadir the pixel is red; the background is white.
    let on = at(d.at(30f64.to_radians(), lobe(30f64.to_radians(), 0.0)));
    assert!(on[0] > 150 && on[1] < 120 && on[2] < 120, "{on:?}");
    assert_eq!(at((3.0, 3.0)), [255, 255, 255]);
    let png = d.to_png().unwrap();
    assert!(png.starts_with(b"\x89PNG"));
}

#[test]
fn png_draws_every_label_beside_its_anchor() {
    let d = Diagram::polar(lobe, 400, "lobe");
    let px = d.to_pixels();
    // Label ink is grey (90) or black, darker in every channel than the grid (200) and the
    // curves (one channel at 200): look for it just above each label's baseline, on the side
    // its anchor says the text runs.
    let dark = |x: i64, y: i64| {
        let i = (y as usize * 400 + x as usize) * 3;
        px[i..i + 3].iter().all(|&c| c < 150)
    };
    let mut labels = 0;
    for shape in &d.shapes {
        let Shape::Text(Label {
            at, align, text, ..
        }) = shape
        else {
            continue;
        };
        let (x, y) = (at.0.round() as i64, at.1.round() as i64);
        let xs = match align {
            Align::Left => x..x + 12,
            Align::Centre => x - 6..x + 6,
            Align::Right => x - 12..x,
        };
        let found = (y - 10..y).any(|y| xs.clone().any(|x| dark(x, y)));
        assert!(found, "no ink for {text:?} at {at:?}");
        // Nothing on the other side of a left- or right-anchored label's anchor.
        let beyond = match align {
            Align::Left => x - 8..x - 1,
            Align::Right => x + 2..x + 8,
            Align::Centre => 0..0,
        };
        assert!(
            !(y - 10..y).any(|y| beyond.clone().any(|x| dark(x, y))),
            "ink before the anchor of {text:?}"
        );
        labels += 1;
    }
    // 12 angle labels, the ring labels, 2 legend entries, the maximum and the title.
    let rings = d
        .label_boxes()
        .iter()
        .filter(|(_, l)| l.text.ends_with(" cd"))
        .count()
        - 1;
    assert!(rings >= 3, "{rings} ring labels");
    assert_eq!(labels, 12 + rings + 2 + 1 + 1);
}

/// Distributions that stress the layout: a broad lobe, a narrow spot of high candela (long
/// ring labels), a wide batwing, and an uplight whose curves fill the top half.
type Intensity = Box<dyn Fn(f64, f64) -> f64>;

fn stress() -> Vec<(&'static str, Intensity)> {
    vec![
        ("lobe", Box::new(lobe)),
        (
            "spot",
            Box::new(|t: f64, _| 123_456.0 * t.cos().max(0.0).powi(60)),
        ),
        (
            "batwing",
            Box::new(|t: f64, p: f64| {
                850.0 * (t.sin() * 1.6).sin().abs() * (1.2 + p.cos()) * f64::from(u8::from(t < 1.5))
            }),
        ),
        (
            "uplight",
            Box::new(|t: f64, _| 400.0 * (-t.cos()).max(0.0) + 3.0),
        ),
        ("dim", Box::new(|_, _| 0.4)),
    ]
}

#[test]
fn no_label_overlaps_another_at_any_size_gonio_draws() {
    let long = "a luminaire file with a very long name from some catalogue folder/BEGA 50975.6K3 recessed downlight.ies";
    for size in [240, 420, 800] {
        for (name, f) in stress() {
            for title in ["", "downlight.ies", long] {
                let d = Diagram::polar(&f, size, title);
                let what = format!("{name} at {size} px, title {title:?}");
                let boxed = d.label_boxes();
                let boxes: Vec<Rect> = boxed.iter().map(|b| b.0).collect();
                // The PNG draws exactly these boxes.
                assert_eq!(d.render().1, boxes, "{what}");
                let image = Rect {
                    x0: 0.0,
                    y0: 0.0,
                    x1: size as f32,
                    y1: size as f32,
                };
                for (b, l) in &boxed {
                    assert!(
                        image.contains(b),
                        "{what}: {:?} at {b:?} leaves the image",
                        l.text
                    );
                }
                // At least a pixel between any two labels.
                let grown: Vec<Rect> = boxes.iter().map(|b| b.inflated(0.5)).collect();
                let bad: Vec<_> = gonio_canvas::overlapping(&grown)
                    .into_iter()
                    .map(|(i, j)| (&boxed[i].1.text, &boxed[j].1.text))
                    .collect();
                assert!(bad.is_empty(), "{what}: overlapping labels {bad:?}");
                // The legend's sample lines touch no label.
                for s in &d.shapes {
                    // (Two-point strokes of width 2; the spokes are 1 px wide.)
                    if let Shape::Path { points, width, .. } = s
                        && points.len() == 2
                        && *width == 2.0
                    {
                        let line = Rect {
                            x0: points[0].0 as f32,
                            y0: points[0].1 as f32 - 1.0,
                            x1: points[1].0 as f32,
                            y1: points[0].1 as f32 + 1.0,
                        };
                        assert!(image.contains(&line), "{what}: sample line {line:?}");
                        for (b, l) in &boxed {
                            assert!(!b.overlaps(&line), "{what}: sample line over {:?}", l.text);
                        }
                    }
                }
                // Everything a reader needs is there: the angles outside the outer ring,
                // at least two ring labels inside it, the legend, the maximum, the title
                // (shortened in the middle to the width, never cut).
                let texts: Vec<&str> = boxed.iter().map(|b| b.1.text.as_str()).collect();
                for deg in (0..=180).step_by(30) {
                    let n = texts.iter().filter(|t| **t == format!("{deg}°")).count();
                    assert_eq!(n, if deg % 180 == 0 { 1 } else { 2 }, "{what}: {deg}°");
                }
                let (cx, cy) = (d.centre.0 as f32, d.centre.1 as f32);
                let nearest = |b: &Rect| {
                    let dx = (b.x0 - cx).max(cx - b.x1).max(0.0);
                    let dy = (b.y0 - cy).max(cy - b.y1).max(0.0);
                    dx.hypot(dy)
                };
                let mut rings = 0;
                for (b, l) in &boxed {
                    if l.text.ends_with('°') {
                        assert!(
                            nearest(b) >= d.radius as f32,
                            "{what}: {} on the plot",
                            l.text
                        );
                    } else if l
                        .text
                        .trim_end_matches(" cd")
                        .replace(' ', "")
                        .parse::<f64>()
                        .is_ok()
                    {
                        // Just below its ring, beside the spoke: within the outer ring but
                        // for a corner.
                        assert!(
                            nearest(b) < d.radius as f32 && b.y1 <= cy,
                            "{what}: {}",
                            l.text
                        );
                        rings += 1;
                    }
                }
                assert!(rings >= 2, "{what}: {rings} ring labels");
                assert!(
                    texts.contains(&"C0–C180") && texts.contains(&"C90–C270"),
                    "{what}"
                );
                assert_eq!(texts.iter().filter(|t| t.starts_with("max ")).count(), 1);
                let shown = boxed.iter().find(|b| b.1.colour == [0, 0, 0]);
                match (title, shown) {
                    ("", None) => {}
                    (t, Some((_, l))) if l.text == t => {}
                    (t, Some((_, l))) => {
                        let (a, b) = l.text.split_once('…').expect("an ellipsis");
                        assert!(t.starts_with(a) && t.ends_with(b), "{what}: {:?}", l.text);
                        assert!(size < 800 || t == long, "{what}: shortened needlessly");
                    }
                    (t, None) => panic!("{what}: no title for {t:?}"),
                }
                // A reasonable plot: the rings take most of the picture.
                assert!(
                    d.radius > 0.3 * f64::from(size),
                    "{what}: radius {}",
                    d.radius
                );
            }
        }
    }
}
