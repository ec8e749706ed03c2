//! Calculation surfaces: the `[[grid]]` tables of a scene file, and their points.
//!
//! ```toml
//! [[grid]]
//! name = "work plane"
//! height = 0.8                  # a horizontal plane facing up…
//! min = [-3.5, -2.5]            # …over x/z from min to max (metres)
//! max = [3.5, 2.5]
//! spacing = "auto"              # EN 12464-1: p = 0.2 · 5^log10(d), d the longer side, p ≤ 10 m
//! border = 0.5                  # metres left out along every edge (default 0)
//! maintenance_factor = 0.8      # reported values are maintained: MF × E (default 1)
//! required_lux = 500            # optional: Ē_m required
//! required_u0 = 0.6             # optional
//!
//! [[grid]]
//! name = "back wall"
//! origin = [-3.5, 0.0, -2.49]   # any rectangle: a corner and two edge vectors;
//! u = [7.0, 0.0, 0.0]           # the lit side is u × v (flip = true for the other)
//! v = [0.0, 2.7, 0.0]
//! spacing = 0.25
//! ```
//!
//! Every other table of the scene file is left to the scene parser; unknown keys inside a
//! `[[grid]]` are rejected, and every error names the file, line, column and key.

use glam::DVec3;
use gonio_scene::Location;
use gonio_scene::desc::SpanCheck;
use serde::Deserialize;
use toml::Spanned;

use crate::error::Error;

/// Most points one grid may have: a million points are minutes of ray casting, and more is
/// almost certainly a spacing typed in the wrong unit.
pub const MAX_POINTS: usize = 1_000_000;

/// The largest spacing the EN 12464-1 rule gives, metres.
pub const MAX_AUTO_SPACING: f64 = 10.0;

/// The EN 12464-1 grid spacing for a surface whose longer side is `d` metres:
/// p = 0.2 · 5^log10(d), at most [`MAX_AUTO_SPACING`].
pub fn auto_spacing(d: f64) -> f64 {
    (0.2 * 5f64.powf(d.log10())).min(MAX_AUTO_SPACING)
}

/// One calculation surface, validated: a rectangle (after its border) divided into
/// `nx × ny` cells with a point at each cell centre.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Unique name (default `grid-N`, N from 1).
    pub name: String,
    /// A corner of the calculation area (the border already taken off), metres.
    pub origin: [f64; 3],
    /// The first edge from `origin`; its cells are counted by `nx`.
    pub u: [f64; 3],
    /// The second edge from `origin`, perpendicular to `u`; its cells are counted by `ny`.
    pub v: [f64; 3],
    /// Unit normal of the lit side: u × v normalised, or its opposite with `flip`.
    pub normal: [f64; 3],
    /// The spacing asked for (given or from the EN 12464-1 rule), metres.
    pub spacing: f64,
    /// Cells along `u`: ceil(|u| / spacing).
    pub nx: usize,
    /// Cells along `v`: ceil(|v| / spacing).
    pub ny: usize,
    /// The border left out along every edge, metres.
    pub border: f64,
    /// Maintenance factor in (0, 1]; reported values are MF × E.
    pub maintenance_factor: f64,
    /// The maintained average illuminance required, lux.
    pub required_lux: Option<f64>,
    /// The uniformity Emin / Ē required.
    pub required_u0: Option<f64>,
    /// Where the table starts in the scene file.
    pub location: Location,
}

impl Grid {
    /// The points, at cell centres, row by row: index `j · nx + i` is
    /// `origin + (i + ½)/nx · u + (j + ½)/ny · v`.
    pub fn points(&self) -> Vec<[f64; 3]> {
        let (o, u, v) = (
            DVec3::from(self.origin),
            DVec3::from(self.u),
            DVec3::from(self.v),
        );
        let mut out = Vec::with_capacity(self.nx * self.ny);
        for j in 0..self.ny {
            for i in 0..self.nx {
                let a = (i as f64 + 0.5) / self.nx as f64;
                let b = (j as f64 + 0.5) / self.ny as f64;
                out.push((o + a * u + b * v).into());
            }
        }
        out
    }

    /// Whether the grid states any requirement.
    pub fn has_requirements(&self) -> bool {
        self.required_lux.is_some() || self.required_u0.is_some()
    }
}

#[derive(Deserialize)]
struct RawFile {
    // Everything else belongs to the scene parser, which checks it.
    #[serde(default)]
    grid: Vec<Spanned<RawGrid>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGrid {
    name: Option<Spanned<String>>,
    height: Option<Spanned<f64>>,
    min: Option<Spanned<[f64; 2]>>,
    max: Option<Spanned<[f64; 2]>>,
    origin: Option<Spanned<[f64; 3]>>,
    u: Option<Spanned<[f64; 3]>>,
    v: Option<Spanned<[f64; 3]>>,
    flip: Option<bool>,
    spacing: Option<Spanned<toml::Value>>,
    border: Option<Spanned<f64>>,
    maintenance_factor: Option<Spanned<f64>>,
    required_lux: Option<Spanned<f64>>,
    required_u0: Option<Spanned<f64>>,
}

/// Checks values and builds errors that point into the scene text, worded as the scene
/// parser's.
type Ctx<'a> = SpanCheck<'a, Error>;

fn grid_error(file: String, location: Location, key: String, message: String) -> Error {
    Error::Grid {
        file,
        location,
        key,
        message,
    }
}

/// Reads and validates the `[[grid]]` tables of a scene file (`file` names it in errors). A
/// scene without grids gives an empty list.
pub fn parse_grids(text: &str, file: &str) -> Result<Vec<Grid>, Error> {
    let cx = Ctx::new(file, text, grid_error);
    let raw: RawFile = toml::from_str(text).map_err(|source| {
        let offset = source.span().map_or(0, |s| s.start);
        let message = source.message().trim().to_string();
        Error::Toml {
            file: file.to_string(),
            location: Location::from_offset(text, offset),
            key: cx.toml_key(offset, &message),
            message,
            source: Box::new(source),
        }
    })?;
    let mut grids: Vec<Grid> = Vec::new();
    for (i, g) in raw.grid.iter().enumerate() {
        let grid = parse_grid(&cx, i, g.get_ref(), g.span().start)?;
        if grids.iter().any(|o| o.name == grid.name) {
            let at = g
                .get_ref()
                .name
                .as_ref()
                .map_or(g.span().start, |n| n.span().start);
            return Err(cx.err(
                at,
                format!("grid[{i}].name"),
                format!("duplicate grid name \"{}\"", grid.name),
            ));
        }
        grids.push(grid);
    }
    Ok(grids)
}

/// The rectangle as written, before the border: a corner and two edges.
struct Rect {
    origin: DVec3,
    u: DVec3,
    v: DVec3,
}

fn parse_grid(cx: &Ctx, i: usize, g: &RawGrid, start: usize) -> Result<Grid, Error> {
    let key = |k: &str| format!("grid[{i}].{k}");
    let name = match &g.name {
        Some(n) if n.get_ref().trim().is_empty() => {
            return Err(cx.err(n.span().start, key("name"), "empty name"));
        }
        Some(n) => n.get_ref().clone(),
        None => format!("grid-{}", i + 1),
    };
    let rect = rectangle(cx, i, g, start)?;
    let (lu, lv) = (rect.u.length(), rect.v.length());

    let border = match &g.border {
        Some(b) => {
            let x = cx.number(b, &key("border"), |x| x >= 0.0, "metres ≥ 0")?;
            if 2.0 * x >= lu.min(lv) {
                return Err(cx.err(
                    b.span().start,
                    key("border"),
                    format!("{x} m along every edge leaves nothing of a {lu} m × {lv} m surface"),
                ));
            }
            x
        }
        None => 0.0,
    };
    let (du, dv) = (rect.u / lu, rect.v / lv);
    let origin = rect.origin + border * (du + dv);
    let (u, v) = (rect.u - 2.0 * border * du, rect.v - 2.0 * border * dv);
    let (su, sv) = (lu - 2.0 * border, lv - 2.0 * border);

    let spacing = match &g.spacing {
        None => auto_spacing(su.max(sv)),
        Some(s) => match s.get_ref() {
            toml::Value::String(a) if a == "auto" => auto_spacing(su.max(sv)),
            toml::Value::Float(x) if x.is_finite() && *x > 0.0 => *x,
            toml::Value::Integer(x) if *x > 0 => *x as f64,
            other => {
                return Err(cx.err(
                    s.span().start,
                    key("spacing"),
                    format!("{other} is not valid; expected \"auto\" or a spacing > 0 (metres)"),
                ));
            }
        },
    };
    let cells = |side: f64| (side / spacing - 1e-9).ceil().max(1.0);
    let (nx, ny) = (cells(su), cells(sv));
    if nx * ny > MAX_POINTS as f64 {
        let at = g.spacing.as_ref().map_or(start, |s| s.span().start);
        return Err(cx.err(
            at,
            key("spacing"),
            format!(
                "{spacing} m gives {nx} × {ny} points; at most {MAX_POINTS} are allowed per grid"
            ),
        ));
    }

    let maintenance_factor = match &g.maintenance_factor {
        Some(m) => cx.number(
            m,
            &key("maintenance_factor"),
            |x| x > 0.0 && x <= 1.0,
            "0 < MF ≤ 1",
        )?,
        None => 1.0,
    };
    let required_lux = g
        .required_lux
        .as_ref()
        .map(|r| cx.number(r, &key("required_lux"), |x| x >= 0.0, "lux ≥ 0"))
        .transpose()?;
    let required_u0 = g
        .required_u0
        .as_ref()
        .map(|r| {
            cx.number(
                r,
                &key("required_u0"),
                |x| (0.0..=1.0).contains(&x),
                "0 ≤ U0 ≤ 1",
            )
        })
        .transpose()?;

    let mut normal = du.cross(dv).normalize();
    if g.flip == Some(true) {
        normal = -normal;
    }
    // x̂ × (−ẑ) has a −0 component; reports should say 0.
    let normal = normal + DVec3::ZERO;
    Ok(Grid {
        name,
        origin: origin.into(),
        u: u.into(),
        v: v.into(),
        normal: normal.into(),
        spacing,
        nx: nx as usize,
        ny: ny as usize,
        border,
        maintenance_factor,
        required_lux,
        required_u0,
        location: Location::from_offset(cx.text, start),
    })
}

/// The rectangle of a grid: `height`/`min`/`max` (a horizontal plane facing up) or
/// `origin`/`u`/`v`, never both, with a non-zero area and perpendicular edges.
fn rectangle(cx: &Ctx, i: usize, g: &RawGrid, start: usize) -> Result<Rect, Error> {
    let key = |k: &str| format!("grid[{i}].{k}");
    let plane = [g.height.is_some(), g.min.is_some(), g.max.is_some()];
    let general = [g.origin.is_some(), g.u.is_some(), g.v.is_some()];
    // The first of `keys` not `given`, named in an error about the whole table.
    let missing = |keys: [&str; 3], given: [bool; 3], why: &str| {
        let k = keys
            .iter()
            .zip(given)
            .find(|(_, g)| !g)
            .map_or(keys[0], |(k, _)| *k);
        cx.err(
            start,
            format!("grid[{i}]"),
            format!("missing key {k}: {why}"),
        )
    };
    if plane.contains(&true) && general.contains(&true) {
        let at = g.origin.as_ref().map_or(start, |o| o.span().start);
        return Err(cx.err(
            at,
            key("origin"),
            "give either height/min/max (a horizontal plane) or origin/u/v (a rectangle), not both",
        ));
    }
    if plane.contains(&true) {
        let (Some(h), Some(lo), Some(hi)) = (&g.height, &g.min, &g.max) else {
            return Err(missing(
                ["height", "min", "max"],
                plane,
                "a horizontal plane needs height, min and max",
            ));
        };
        let y = cx.number(h, &key("height"), |_| true, "metres")?;
        let lo_v = cx.finite(lo, &key("min"))?;
        let hi_v = cx.finite(hi, &key("max"))?;
        if !(hi_v[0] > lo_v[0] && hi_v[1] > lo_v[1]) {
            return Err(cx.err(
                hi.span().start,
                key("max"),
                format!(
                    "{hi_v:?} is not above min {lo_v:?} in both x and z: the plane has no area"
                ),
            ));
        }
        // Corner at (min x, max z) with u along +x and v along −z, so u × v = +y (facing up)
        // and a plan drawn with +x right and −z up reads like the scene seen from above.
        return Ok(Rect {
            origin: DVec3::new(lo_v[0], y, hi_v[1]),
            u: DVec3::new(hi_v[0] - lo_v[0], 0.0, 0.0),
            v: DVec3::new(0.0, 0.0, lo_v[1] - hi_v[1]),
        });
    }
    let (Some(o), Some(u), Some(v)) = (&g.origin, &g.u, &g.v) else {
        return Err(missing(
            ["origin", "u", "v"],
            general,
            "a grid is height/min/max (a horizontal plane) or origin/u/v (a rectangle)",
        ));
    };
    let origin = DVec3::from(cx.finite(o, &key("origin"))?);
    let uu = DVec3::from(cx.finite(u, &key("u"))?);
    let vv = DVec3::from(cx.finite(v, &key("v"))?);
    let area = uu.cross(vv).length();
    let edges = |why: &str| {
        let (a, b) = (u.get_ref(), v.get_ref());
        Err(cx.err(
            v.span().start,
            key("v"),
            format!("u = {a:?} and v = {b:?} {why}"),
        ))
    };
    if area <= 1e-9 * (1.0 + uu.length_squared() + vv.length_squared()) {
        return edges("span no area (zero or parallel edges)");
    }
    if uu.dot(vv).abs() > 1e-6 * uu.length() * vv.length() {
        return edges("are not perpendicular; a grid is a rectangle");
    }
    Ok(Rect {
        origin,
        u: uu,
        v: vv,
    })
}
