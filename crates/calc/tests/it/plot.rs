//! The grid plot (`gonio_calc::plot`) on synthetic fields whose pictures are known by hand: a
//! cone E = 1000 − 250 r whose isolux lines are circles, a field that doubles every half metre
//! whose false colours fall in known bands, and a few points whose values must be printed.

use gonio_calc::plot::{LightMark, PlotOptions, plot};
use gonio_calc::{Grid, GridResult, Stats, parse_grids};
use gonio_scene::false_colour::Scale;

const CAMERA: &str = "[camera]\nposition = [0.0, 1.0, 3.0]\nlook_at = [0.0, 0.0, 0.0]\n\n";

fn grid(body: &str) -> Grid {
    parse_grids(&format!("{CAMERA}[[grid]]\n{body}"), "scene.toml")
        .expect("the grid parses")
        .remove(0)
}

/// A result holding `f(x, z)` at every point of the horizontal `grid`, with `pass` given.
fn result(grid: &Grid, f: impl Fn(f64, f64) -> f64, pass: Option<bool>) -> GridResult {
    let points = grid.points();
    let lux: Vec<f64> = points.iter().map(|p| f(p[0], p[2])).collect();
    GridResult {
        stats: Stats::of(&lux),
        points,
        direct_lux: lux.clone(),
        lux,
        per_light_avg: Vec::new(),
        indirect: None,
        pass,
    }
}

/// The cone over a 4 m square centred on the origin, 40 × 40 points.
fn cone() -> (Grid, GridResult) {
    let g = grid(
        "name = \"cone\"\nheight = 0.0\nmin = [-2.0, -2.0]\nmax = [2.0, 2.0]\nspacing = 0.1\n\
         maintenance_factor = 0.8\nrequired_lux = 500\nrequired_u0 = 0.6\n",
    );
    // Ē ≈ 617 lx passes 500 lx, but U0 ≈ 0.5 fails 0.6 (checked below from the values).
    let r = result(&g, |x, z| 1000.0 - 250.0 * x.hypot(z), Some(false));
    (g, r)
}

fn decode(png: &[u8]) -> image::RgbaImage {
    image::load_from_memory(png)
        .expect("the PNG decodes")
        .to_rgba8()
}

#[test]
fn isolux_lines_of_a_cone_are_circles_of_the_hand_computed_radii() {
    let (g, r) = cone();
    let p = plot(&g, &r, &[], &PlotOptions::default()).unwrap();
    // The points nearest the centre are at r = 0.05·√2 (982.3 lx), the corners at
    // r = 1.95·√2 (310.6 lx): 672 lx of range, a step of 200 lx, levels 400, 600 and 800
    // on circles of radius (1000 − E) / 250 = 2.4, 1.6 and 0.8 m.
    let levels: Vec<f64> = p.isolines.iter().map(|i| i.level).collect();
    assert_eq!(levels, [400.0, 600.0, 800.0]);
    for (iso, radius) in p.isolines.iter().zip([2.4, 1.6, 0.8]) {
        assert!(!iso.lines.is_empty(), "{} lx has no line", iso.level);
        let mut angles = Vec::new();
        for line in &iso.lines {
            for q in line {
                // Metres along u (+x) and v (−z) from the corner (−2, 0, 2).
                let (x, z) = (-2.0 + q[0], 2.0 - q[1]);
                if x.abs().max(z.abs()) > 1.95 + 1e-9 {
                    // Beyond the outermost points the field is held constant, so a line
                    // runs straight on to the edge: such points are on it.
                    let on_edge = (x.abs() - 2.0).abs() < 1e-9 || (z.abs() - 2.0).abs() < 1e-9;
                    assert!(on_edge, "{} lx: ({x}, {z}) is in the margin", iso.level);
                    continue;
                }
                let d = x.hypot(z) - radius;
                // Linear interpolation along 0.1 m cell edges of a cone bends the circle by
                // h² / (8 r) ≈ 2 mm at most.
                assert!(d.abs() < 0.005, "{} lx: ({x}, {z}) is {d} m off", iso.level);
                angles.push(z.atan2(x).to_degrees());
            }
        }
        angles.sort_by(f64::total_cmp);
        let gaps: Vec<f64> = angles.windows(2).map(|w| w[1] - w[0]).collect();
        let widest = gaps.iter().copied().fold(0.0, f64::max);
        if radius < 2.0 {
            // Whole circles inside the square: closed, no gap wider than a few degrees.
            assert!(widest < 10.0, "{} lx: a gap of {widest}°", iso.level);
            for line in &iso.lines {
                assert_eq!(line.first(), line.last(), "{} lx: an open ring", iso.level);
            }
        } else {
            // 2.4 m leaves the 2 m half-square: four corner arcs, each from one edge to
            // another (each end on x = ±2 or z = ±2).
            assert_eq!(iso.lines.len(), 4);
            for line in &iso.lines {
                for q in [line[0], line[line.len() - 1]] {
                    let on_edge = [q[0], q[1]]
                        .iter()
                        .any(|c| c.abs() < 1e-9 || (c - 4.0).abs() < 1e-9);
                    assert!(on_edge, "an arc ends inside the square at {q:?}");
                }
            }
        }
    }
}

#[test]
fn the_svg_parses_labels_every_level_and_captions_the_statistics() {
    let (g, r) = cone();
    let p = plot(&g, &r, &[], &PlotOptions::default()).unwrap();
    let doc = roxmltree::Document::parse(&p.svg).expect("the SVG is XML");
    let svg = doc.root_element();
    assert_eq!(svg.tag_name().name(), "svg");
    assert_eq!(svg.attribute("width"), Some(p.width.to_string().as_str()));
    assert_eq!(svg.attribute("height"), Some(p.height.to_string().as_str()));
    let texts = |class: &str| -> Vec<String> {
        doc.descendants()
            .filter(|n| n.has_tag_name("text") && n.attribute("class") == Some(class))
            .map(|n| n.text().unwrap_or("").to_string())
            .collect()
    };
    // Every level has a label, and only levels are labelled.
    let mut labels = texts("isoline-label");
    labels.sort();
    labels.dedup();
    assert_eq!(labels, ["400", "600", "800"]);
    let mut lines: Vec<&str> = doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("isoline"))
        .filter_map(|n| n.attribute("data-lux"))
        .collect();
    lines.dedup();
    assert_eq!(lines, ["400", "600", "800"]);
    // 1600 points are too many to print.
    assert!(texts("value").is_empty());
    assert!(!p.values_shown);

    // The caption's numbers are the statistics of the values, computed here.
    let caption = texts("caption").join("\n");
    let n = r.lux.len() as f64;
    let avg = r.lux.iter().sum::<f64>() / n;
    let min = r.lux.iter().copied().fold(f64::INFINITY, f64::min);
    let max = r.lux.iter().copied().fold(0.0, f64::max);
    let after = |key: &str| -> f64 {
        let mut words = caption.split_whitespace();
        words
            .find(|w| *w == key)
            .unwrap_or_else(|| panic!("no {key} in {caption}"));
        words.next().unwrap().parse().unwrap()
    };
    assert!((after("Ē") - avg).abs() <= 0.05, "{caption}");
    assert!((after("Emin") - min).abs() <= 0.05, "{caption}");
    assert!((after("Emax") - max).abs() <= 0.05, "{caption}");
    assert!((after("U0") - min / avg).abs() <= 0.005, "{caption}");
    assert!((after("Ud") - min / max).abs() <= 0.005, "{caption}");
    assert_eq!(after("MF"), 0.8);
    // 40 × 40 points at 0.1 m; Ē passes 500 lx but U0 fails 0.6.
    assert!(
        avg > 500.0 && min / avg < 0.6,
        "the field is not as planned"
    );
    assert!(
        caption.contains("40 × 40 = 1600 points, spacing 0.100 m"),
        "{caption}"
    );
    assert!(caption.contains("FAIL"), "{caption}");
    assert!(!caption.contains("PASS"), "{caption}");
    assert!(caption.contains("Direct light only"), "{caption}");
}

#[test]
fn the_png_keeps_the_aspect_and_colours_each_point_by_the_renderers_scale() {
    // 4 m × 2 m, doubling every half metre along x and a little along z: 20 lx to 5.5 klx.
    let g =
        grid("name = \"ramp\"\nheight = 0.8\nmin = [0.0, 0.0]\nmax = [4.0, 2.0]\nspacing = 0.1\n");
    let r = result(&g, |x, z| 20.0 * 2f64.powf(2.0 * x + 0.1 * z), None);
    let p = plot(&g, &r, &[], &PlotOptions::default()).unwrap();
    let img = decode(&p.png);
    assert_eq!(img.dimensions(), (p.width, p.height));
    // The longer side is 720 px, the shorter half of it.
    let [x0, y0, x1, y1] = p.frame;
    assert_eq!((x1 - x0, y1 - y0), (720.0, 360.0));
    assert!(x0 >= 0.0 && y0 >= 0.0 && x1 <= f64::from(p.width) && y1 <= f64::from(p.height));

    // The renderer's scale: Emax at the point (3.95, 1.95), 20 · 2^(7.9 + 0.195) ≈ 5468 lx,
    // rounds up to 10 klx: ten one-stop bands down to 10000 / 1024 lx.
    let max = r.lux.iter().copied().fold(0.0, f64::max);
    assert!((5460.0..5475.0).contains(&max), "{max}");
    let scale = Scale {
        min_lux: 10000.0 / 1024.0,
        log2_step: 1.0,
        bands: 10,
    };
    assert_eq!(p.scale, scale);
    let mut checked = 0;
    let mut matched = 0;
    for (k, (q, &e)) in r.points.iter().zip(&r.lux).enumerate() {
        // The band by hand: floor(log2(E / min)), at most the top band.
        let stops = (e / scale.min_lux).log2();
        let band = (stops.floor() as usize).min(9);
        // Half a pixel from the point changes E by 0.4 %; stay clear of band edges, and of
        // the isolux lines (levels 2000 and 4000 lx; E changes by 0.8 % a pixel).
        let near_edge = (stops - stops.round()).abs() < 0.02;
        let near_line = ((e / 1000.0) - (e / 1000.0).round()).abs() * 1000.0 < 0.03 * e;
        if near_edge || near_line {
            continue;
        }
        let (i, j) = (k % g.nx, k / g.nx);
        let a = (i as f64 + 0.5) * 0.1;
        let b = (j as f64 + 0.5) * 0.1;
        // u is +x from x = 0 and v is −z from z = 2: the point's own coordinates.
        assert!((q[0] - a).abs() < 1e-9 && (q[2] - (2.0 - b)).abs() < 1e-9);
        let (px, py) = p.to_pixel(&g, a, b);
        // By hand: a of 4 m across 720 px from the left, b of 2 m up 360 px from the bottom.
        assert!((px - (x0 + a * 180.0)).abs() < 1e-9 && (py - (y1 - b * 180.0)).abs() < 1e-9);
        let pixel = img.get_pixel(px as u32, py as u32);
        checked += 1;
        if pixel.0[..3] == scale.colour_srgb8(band + 1) {
            matched += 1;
        }
    }
    // Isoline labels cover a few points; everything else is the scale's colour.
    assert!(checked > 600, "{checked}");
    assert!(
        matched as f64 >= 0.98 * checked as f64,
        "{matched} of {checked} points have their band's colour"
    );
}

#[test]
fn few_points_get_their_values_and_luminaires_are_marked_where_they_project() {
    // The living room's dining table: 1.6 m × 1 m at 0.278 m, 6 × 4 points.
    let g = grid(
        "name = \"table\"\nheight = 0.76\nmin = [1.2, -0.5]\nmax = [2.8, 0.5]\nspacing = \"auto\"\n",
    );
    assert_eq!((g.nx, g.ny), (6, 4));
    let r = result(&g, |x, z| (100.0 * x + 10.0 * z).round(), None);
    let lights = [
        LightMark {
            name: "table-1".into(),
            position: [1.7, 2.62, -0.3],
            enabled: true,
        },
        LightMark {
            name: "table-2".into(),
            position: [2.3, 2.62, 0.3],
            enabled: false,
        },
        LightMark {
            name: "sofa-1".into(),
            position: [-2.9, 2.62, -1.7],
            enabled: true,
        },
    ];
    let p = plot(&g, &r, &lights, &PlotOptions::default()).unwrap();
    let doc = roxmltree::Document::parse(&p.svg).unwrap();
    let texts = |class: &str| -> Vec<(f64, f64, String)> {
        doc.descendants()
            .filter(|n| n.has_tag_name("text") && n.attribute("class") == Some(class))
            .map(|n| {
                let at = |k: &str| n.attribute(k).unwrap().parse::<f64>().unwrap();
                (at("x"), at("y"), n.text().unwrap_or("").to_string())
            })
            .collect()
    };
    // Every point's value, centred on it: the first at (1.333, 0.375), 133 + 3.75 → "137".
    let values = texts("value");
    assert!(p.values_shown);
    assert_eq!(values.len(), 24);
    for (k, (x, _, text)) in values.iter().enumerate() {
        assert_eq!(text, &format!("{}", r.lux[k]), "point {k}");
        let (px, _) = p.to_pixel(&g, (k % 6) as f64 * 1.6 / 6.0 + 0.8 / 6.0, 0.0);
        assert!((x - px).abs() < 0.006, "point {k} is not centred");
    }
    assert_eq!(values[0].2, "137");

    // table-1 is 0.5 m along u and 0.8 m along v (z = −0.3 is 0.8 m from z = 0.5); the
    // switched-off table-2 is marked as off; the sofa light is 4 m away and not marked.
    let names: Vec<String> = texts("luminaire-label").into_iter().map(|t| t.2).collect();
    assert_eq!(names, ["table-1", "table-2 (off)"]);
    let [x0, _, x1, y1] = p.frame;
    let (cx, cy) = (x0 + 0.5 / 1.6 * (x1 - x0), y1 - 0.8 / 1.6 * (x1 - x0));
    let mark = doc
        .descendants()
        .filter(|n| n.has_tag_name("circle"))
        .map(|n| {
            let at = |k: &str| n.attribute(k).unwrap().parse::<f64>().unwrap();
            (at("cx"), at("cy"))
        })
        .any(|(x, y)| (x - cx).abs() < 0.01 && (y - cy).abs() < 0.01);
    assert!(mark, "no mark at ({cx}, {cy})");
    // In the PNG its centre dot is ink.
    let px = decode(&p.png).get_pixel(cx as u32, cy as u32).0;
    assert!(px[..3].iter().all(|&c| c < 60), "{px:?}");

    // Grids without requirements say so.
    let caption: Vec<String> = texts("caption").into_iter().map(|t| t.2).collect();
    assert!(
        caption.iter().any(|l| l == "no requirements"),
        "{caption:?}"
    );
}

#[test]
fn values_that_do_not_fit_the_grid_are_an_error_not_a_panic() {
    let (g, mut r) = cone();
    r.lux.pop();
    let e = plot(&g, &r, &[], &PlotOptions::default()).unwrap_err();
    assert!(e.to_string().contains("cone: cannot draw the plot"), "{e}");
    let (g, mut r) = cone();
    r.lux[3] = f64::NAN;
    assert!(plot(&g, &r, &[], &PlotOptions::default()).is_err());
}
