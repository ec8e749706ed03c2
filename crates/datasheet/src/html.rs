//! The sheet as one self-contained HTML page: inline CSS and inline SVG, no scripts, nothing
//! fetched. Every number in a table cell carries its JSON pointer into [`Datasheet::to_json`]'s
//! document (`data-json="/ugr/values/rows/0/crosswise/1"`), so a reader (and the tests) can
//! check the page against the JSON. The page is the [`blocks`] of the sheet, which the PDF
//! ([`crate::pdf::sheet`]) draws too.

use crate::doc::{self, Block, Cell, Figure, Table};
use crate::{Datasheet, header::Header};

const CSS: &str = "body{font-family:sans-serif;margin:2em;color:#222;max-width:80em}\
h1{font-size:1.5em;margin-bottom:0}h2{font-size:1.15em;margin-top:2em;border-bottom:1px solid #ccc}\
p.std{color:#555;font-size:.9em;margin:.3em 0}p.na{color:#a33}\
table{border-collapse:collapse;font-size:.85em;margin:.5em 0}\
td,th{border:1px solid #ddd;padding:.15em .45em;text-align:right}\
th{background:#f4f4f4}table.head th,table.head td{text-align:left}\
.scroll{overflow-x:auto}.figs svg{margin-right:1em;vertical-align:top}";

/// A table cell (`th` when `header`) holding `text`, pointing at `ptr`.
fn cell(header: bool, ptr: String, text: String) -> Cell {
    let c = if header {
        Cell::th(text)
    } else {
        Cell::td(text)
    };
    c.at(ptr)
}

/// A table cell holding `v` with `decimals` decimals, pointing at `ptr`.
fn num(header: bool, ptr: String, v: f64, decimals: usize) -> Cell {
    cell(header, ptr, format!("{v:.decimals$}"))
}

/// The same for an optional value: a dash for `None` (a JSON null).
fn opt(header: bool, ptr: String, v: Option<f64>, decimals: usize) -> Cell {
    match v {
        Some(v) => num(header, ptr, v, decimals),
        None => cell(header, ptr, "—".into()),
    }
}

/// A paragraph of class `std` (the method lines).
fn std_para(text: String) -> Block {
    Block::Para {
        class: Some("std"),
        text,
    }
}

/// A table with `id`, its first `header_rows` rows headings.
fn table(id: &str, header_rows: usize, scroll: bool, rows: Vec<Vec<Cell>>) -> Block {
    Block::Table(Table {
        id: Some(id.into()),
        scroll,
        header_rows,
        rows,
        ..Table::default()
    })
}

/// The heading, standard and data line of a block; the values or why not.
fn section<T>(
    out: &mut Vec<Block>,
    title: &str,
    b: &crate::Block<T>,
    body: impl FnOnce(&mut Vec<Block>, &T),
) {
    out.push(Block::Heading(title.into()));
    out.push(std_para(format!(
        "Method: {}. Uses: {}.",
        b.standard, b.uses
    )));
    match (&b.values, &b.not_applicable) {
        (Some(v), _) => body(out, v),
        (None, why) => out.push(Block::Para {
            class: Some("na"),
            text: format!("Not applicable: {}.", why.as_deref().unwrap_or("no data")),
        }),
    }
}

/// The page's title: the luminaire, else its catalogue number, else the file.
pub fn title(d: &Datasheet) -> String {
    let h = &d.header;
    h.luminaire
        .clone()
        .or_else(|| h.catalogue_number.clone())
        .unwrap_or_else(|| h.file.clone())
}

/// The page.
pub fn page(d: &Datasheet) -> String {
    doc::html(&title(d), CSS, &blocks(d))
}

/// The header table: who, what, which file.
fn header_table(h: &Header) -> Block {
    let mut rows = Vec::new();
    let mut text = |k: &str, v: &Option<String>| {
        if let Some(v) = v {
            rows.push(vec![Cell::th(k), Cell::td(v.clone())]);
        }
    };
    text("Luminaire", &h.luminaire);
    text("Catalogue number", &h.catalogue_number);
    text("Manufacturer", &h.manufacturer);
    text("Lamps", &h.lamps);
    let p = |k: &str| format!("/header/{k}");
    let numbers = [
        (
            "Lamp lumens (lm)",
            opt(false, p("lamp_lumens"), h.lamp_lumens, 0),
        ),
        (
            "Luminaire lumens (lm)",
            num(false, p("luminaire_lumens"), h.luminaire_lumens, 1),
        ),
        (
            "Input watts (W)",
            opt(false, p("input_watts"), h.input_watts, 1),
        ),
        (
            "Efficacy (lm/W)",
            opt(false, p("efficacy_lm_per_w"), h.efficacy_lm_per_w, 1),
        ),
        ("LOR", opt(false, p("lor"), h.lor, 3)),
        (
            "Peak intensity (cd)",
            num(false, p("max_candela"), h.max_candela, 1),
        ),
    ];
    for (k, cell) in numbers {
        rows.push(vec![Cell::th(k), cell]);
    }
    let mut text = |k: &str, v: &Option<String>| {
        if let Some(v) = v {
            rows.push(vec![Cell::th(k), Cell::td(v.clone())]);
        }
    };
    text("Symmetry", &Some(h.symmetry.clone()));
    text("Luminous opening", &Some(h.luminous_opening.describe()));
    text("Test", &h.test);
    text("Date", &h.date);
    text(
        "File",
        &Some(if h.format_version == h.format {
            format!("{} ({}, type {})", h.file, h.format, h.photometric_type)
        } else {
            format!(
                "{} ({} {}, type {})",
                h.file, h.format, h.format_version, h.photometric_type
            )
        }),
    );
    Block::Table(Table {
        id: Some("header".into()),
        class: Some("head"),
        rows,
        ..Table::default()
    })
}

/// The sheet's blocks, in reading order.
pub fn blocks(d: &Datasheet) -> Vec<Block> {
    let mut o = vec![
        Block::Title(title(d)),
        Block::Heading("Luminaire".into()),
        header_table(&d.header),
        Block::Heading("Intensity distribution".into()),
        std_para(
            "Polar diagram: C0–C180 red, C90–C270 blue. Linear plot: the four main half-planes."
                .into(),
        ),
        Block::Figures {
            class: Some("figs"),
            figures: [&d.figures.polar_svg, &d.figures.linear_svg]
                .into_iter()
                .map(|svg| Figure {
                    svg: svg.clone(),
                    caption: None,
                    max_width_px: None,
                })
                .collect(),
        },
    ];

    section(&mut o, "Candela table (cd)", &d.candela, |o, t| {
        let p = "/candela/values";
        if t.subset {
            o.push(std_para(
                "More planes are stated than fit; the planes at multiples of 15° are shown.".into(),
            ));
        }
        let mut head = vec![Cell::th("γ \\ C")];
        for (i, c) in t.planes_deg.iter().enumerate() {
            head.push(num(true, format!("{p}/planes_deg/{i}"), *c, 1));
        }
        let mut rows = vec![head];
        for (k, row) in t.candela.iter().enumerate() {
            let mut r = vec![num(
                true,
                format!("{p}/vertical_deg/{k}"),
                t.vertical_deg[k],
                1,
            )];
            for (i, v) in row.iter().enumerate() {
                r.push(num(false, format!("{p}/candela/{k}/{i}"), *v, 1));
            }
            rows.push(r);
        }
        o.push(Block::Table(Table {
            id: Some("candela".into()),
            scroll: true,
            header_rows: 1,
            key_columns: 1,
            rows,
            ..Table::default()
        }));
    });

    section(&mut o, "Zonal lumen summary", &d.zonal_lumens, |o, z| {
        let p = "/zonal_lumens/values";
        for (name, zones, key) in [
            ("zonal ranges", &z.ranges, "ranges"),
            ("10° zones", &z.zones, "zones"),
        ] {
            let mut rows = vec![vec![
                Cell::th(format!("{name} (°)")).span_columns(2),
                Cell::th("lm"),
                Cell::th("% lamp"),
                Cell::th("% luminaire"),
            ]];
            for (i, zn) in zones.iter().enumerate() {
                let q = format!("{p}/{key}/{i}");
                rows.push(vec![
                    num(true, format!("{q}/from_deg"), zn.from_deg, 0),
                    num(true, format!("{q}/to_deg"), zn.to_deg, 0),
                    num(false, format!("{q}/lumens"), zn.lumens, 1),
                    opt(false, format!("{q}/percent_lamp"), zn.percent_lamp, 1),
                    num(
                        false,
                        format!("{q}/percent_luminaire"),
                        zn.percent_luminaire,
                        1,
                    ),
                ]);
            }
            o.push(table(&format!("zonal-{key}"), 1, false, rows));
        }
    });

    section(
        &mut o,
        "Coefficients of utilisation (floor cavity 20 %)",
        &d.coefficients_of_utilisation,
        |o, t| {
            let p = "/coefficients_of_utilisation/values";
            let mut ceiling = vec![Cell::th("ceiling %")];
            for (i, c) in t.ceiling_percent.iter().enumerate() {
                ceiling.push(num(
                    true,
                    format!("{p}/ceiling_percent/{i}"),
                    f64::from(*c),
                    0,
                ));
            }
            let mut wall = vec![Cell::th("wall % \\ RCR")];
            for (i, w) in t.wall_percent.iter().enumerate() {
                wall.push(num(true, format!("{p}/wall_percent/{i}"), f64::from(*w), 0));
            }
            let mut rows = vec![ceiling, wall];
            for (k, row) in t.cu.iter().enumerate() {
                let mut r = vec![num(true, format!("{p}/rcr/{k}"), f64::from(t.rcr[k]), 0)];
                for (i, v) in row.iter().enumerate() {
                    r.push(num(false, format!("{p}/cu/{k}/{i}"), *v, 2));
                }
                rows.push(r);
            }
            o.push(table("cu", 2, true, rows));
        },
    );

    section(&mut o, "Spacing criterion", &d.spacing_criterion, |o, s| {
        let p = "/spacing_criterion/values";
        let rows = vec![
            vec![Cell::th("0–180"), Cell::th("90–270"), Cell::th("diagonal")],
            vec![
                opt(false, format!("{p}/c0_c180"), s.c0_c180, 2),
                opt(false, format!("{p}/c90_c270"), s.c90_c270, 2),
                opt(false, format!("{p}/diagonal"), s.diagonal, 2),
            ],
        ];
        o.push(table("spacing", 1, false, rows));
    });

    section(&mut o, "Luminance (cd/m²)", &d.luminance, |o, t| {
        let p = "/luminance/values";
        let mut head = vec![Cell::th("γ \\ C")];
        for (i, c) in t.c_planes_deg.iter().enumerate() {
            head.push(num(true, format!("{p}/c_planes_deg/{i}"), *c, 0));
        }
        let mut rows = vec![head];
        for (k, row) in t.cd_per_m2.iter().enumerate() {
            let mut r = vec![num(true, format!("{p}/gamma_deg/{k}"), t.gamma_deg[k], 0)];
            for (i, v) in row.iter().enumerate() {
                r.push(num(false, format!("{p}/cd_per_m2/{k}/{i}"), *v, 0));
            }
            rows.push(r);
        }
        o.push(table("luminance", 1, false, rows));
    });

    section(&mut o, "UGR table", &d.ugr, |o, t| {
        let p = "/ugr/values";
        o.push(std_para(format!(
            "SHR {} (luminaires {} H apart), H = {} m, lamp flux {:.0} lm. \
             Crosswise: the line of sight in the luminaire's C0–C180 plane (CIE 117 eq. 4.5; \
             across a linear luminaire with C0 across its lamps); endwise: in C90–C270.",
            t.spacing_h, t.spacing_h, t.h_m, t.lamp_lumens
        )));
        let mut head = vec![Cell::th("ρ ceiling / walls / plane").span_columns(2)];
        for view in ["crosswise", "endwise"] {
            for r in &t.reflectances {
                head.push(Cell::th(format!(
                    "{view}\n{:.0}/{:.0}/{:.0}",
                    100.0 * r.0,
                    100.0 * r.1,
                    100.0 * r.2
                )));
            }
        }
        let mut rows = vec![
            head,
            vec![
                Cell::th("X (H)"),
                Cell::th("Y (H)"),
                Cell::th("").span_columns(2 * t.reflectances.len()),
            ],
        ];
        for (k, row) in t.rows.iter().enumerate() {
            let q = format!("{p}/rows/{k}");
            let mut r = vec![
                num(true, format!("{q}/x_h"), row.x_h, 0),
                num(true, format!("{q}/y_h"), row.y_h, 0),
            ];
            for (view, values) in [("crosswise", &row.crosswise), ("endwise", &row.endwise)] {
                for (i, v) in values.iter().enumerate() {
                    r.push(opt(false, format!("{q}/{view}/{i}"), *v, 1));
                }
            }
            rows.push(r);
        }
        o.push(table("ugr", 2, true, rows));
    });

    section(&mut o, "Illuminance cone", &d.illuminance_cone, |o, c| {
        let p = "/illuminance_cone/values";
        o.push(std_para(format!(
            "Beam angle (50 %): C0–C180 {:.1}°, C90–C270 {:.1}°; axis intensity {:.1} cd.",
            c.beam_angle_deg.0, c.beam_angle_deg.1, c.axis_candela
        )));
        let mut rows = vec![vec![
            Cell::th("distance (m)"),
            Cell::th("centre (lx)"),
            Cell::th("Ø C0–C180 (m)"),
            Cell::th("Ø C90–C270 (m)"),
        ]];
        for (k, r) in c.rows.iter().enumerate() {
            let q = format!("{p}/rows/{k}");
            rows.push(vec![
                num(true, format!("{q}/distance_m"), r.distance_m, 0),
                num(false, format!("{q}/centre_lux"), r.centre_lux, 1),
                num(
                    false,
                    format!("{q}/diameter_c0_c180_m"),
                    r.diameter_c0_c180_m,
                    2,
                ),
                num(
                    false,
                    format!("{q}/diameter_c90_c270_m"),
                    r.diameter_c90_c270_m,
                    2,
                ),
            ]);
        }
        o.push(table("cone", 1, false, rows));
    });
    o
}
