//! The files of `gonio new room`, as text: a closed room (floor polygon, one wall per edge,
//! ceiling) as OBJ with its MTL, and the scene file that names it, with a camera, a commented
//! example luminaire and the work-plane grids. Pure: no files, no terminal.
//!
//! Winding: every face is counter-clockwise seen from inside the room, so its geometric normal
//! (v1 − v0) × (v2 − v0), and the `vn` written with it, point into the room. That is the front
//! side the renderer shades without flipping and the radiosity's side 2p (see gonio-radiosity's
//! `patches`), as in the committed room shells of `cargo xtask scenes`.

use std::fmt::Write as _;

use super::triangulate::{self, Point};

/// The file names the command writes into DIR; the scene names the other two.
pub const SCENE: &str = "room.toml";
/// The room's surfaces.
pub const OBJ: &str = "room.obj";
/// Their reflectances.
pub const MTL: &str = "room.mtl";

/// What to make, checked by the command.
#[derive(Debug, Clone, PartialEq)]
pub struct Room {
    /// The floor outline, `[x, z]`, counter-clockwise ([`triangulate::normalise`]'s output).
    pub floor: Vec<Point>,
    /// Ceiling height above the floor (y = 0), metres.
    pub height: f64,
    /// Diffuse reflectances, 0–1: ceiling, walls, floor.
    pub reflectances: [f64; 3],
    /// Height of the work plane, metres.
    pub work_plane: f64,
    /// Band along the walls left out of the work plane, metres.
    pub border: f64,
    /// Required maintained average, lux.
    pub required_lux: Option<f64>,
    /// Required uniformity Emin / Ē.
    pub required_u0: Option<f64>,
    /// How the command line gave the room, for the files' headers (e.g. `--size 6x4x2.8`).
    pub given_as: String,
    /// The luminaire of `--luminaire`: the scene key (`photometry` or `ldt`) and the file's
    /// name beside the scene; the room then gets a field array of it on the ceiling.
    pub luminaire: Option<(&'static str, String)>,
}

/// The three files' contents.
#[derive(Debug, Clone, PartialEq)]
pub struct Files {
    /// `room.toml`.
    pub scene: String,
    /// `room.obj`.
    pub obj: String,
    /// `room.mtl`.
    pub mtl: String,
    /// How many `[[grid]]` tables the work plane took (one unless the floor is not a rectangle).
    pub grids: usize,
}

/// Why no work plane fits.
#[derive(Debug, Clone, PartialEq)]
pub struct NoWorkPlane;

/// A number as the files write it: at most six decimals (a micrometre), no trailing zeros,
/// never `-0`.
fn num(x: f64) -> String {
    let s = format!("{x:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

/// A TOML float: [`num`] with a decimal point, so every value reads as a float.
fn float(x: f64) -> String {
    let s = num(x);
    if s.contains('.') { s } else { format!("{s}.0") }
}

/// A TOML array of floats.
fn floats(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|&x| float(x)).collect();
    format!("[{}]", parts.join(", "))
}

/// The column the scene file's comments start at.
const COMMENT_AT: usize = 35;

/// One line of the scene file: `key = value`, its comment at [`COMMENT_AT`].
fn line(key: &str, value: &str, comment: &str) -> String {
    let kv = format!("{key} = {value}");
    format!("{kv:<w$}# {comment}\n", w = COMMENT_AT.max(kv.len() + 1))
}

/// Whether the floor is an axis-aligned rectangle (then one grid takes the border itself).
fn rectangle(floor: &[Point]) -> Option<(Point, Point)> {
    let axis = (0..floor.len()).all(|i| {
        let (a, b) = (floor[i], floor[(i + 1) % floor.len()]);
        a[0] == b[0] || a[1] == b[1]
    });
    (floor.len() == 4 && axis).then(|| triangulate::bounds(floor))
}

impl Room {
    /// The floor's area, m² (the shoelace formula).
    pub fn area(&self) -> f64 {
        triangulate::doubled_area(&self.floor) / 2.0
    }

    /// All three files.
    pub fn files(&self) -> Result<Files, NoWorkPlane> {
        let (grids, count) = self.grids()?;
        Ok(Files {
            scene: self.scene(&grids),
            obj: self.obj(),
            mtl: self.mtl(),
            grids: count,
        })
    }

    /// The OBJ: the floor's and the ceiling's triangles (ear clipping of the outline) and two
    /// triangles per wall, sharing the outline's corners, so every edge is shared by exactly two
    /// triangles and the room is closed.
    pub fn obj(&self) -> String {
        let p = &self.floor;
        let n = p.len();
        let tris = triangulate::ear_clip(p);
        let mut out = String::new();
        let _ = writeln!(
            out,
            "# The room of `gonio new room {}`: floor (y = 0), walls and ceiling (y = {}).\n\
             # Every face points into the room. {} triangles.",
            self.given_as,
            num(self.height),
            2 * tris.len() + 2 * n
        );
        let _ = writeln!(out, "mtllib {MTL}");
        // Vertices 1..=n: the floor's corners; n+1..=2n: the ceiling's, above them.
        for y in [0.0, self.height] {
            for q in p {
                let _ = writeln!(out, "v {} {} {}", num(q[0]), num(y), num(q[1]));
            }
        }
        let _ = writeln!(out, "vn 0 1 0\nvn 0 -1 0");
        for i in 0..n {
            let (a, b) = (p[i], p[(i + 1) % n]);
            let (dx, dz) = (b[0] - a[0], b[1] - a[1]);
            let len = dx.hypot(dz);
            // Left of the edge is inside a counter-clockwise outline.
            let _ = writeln!(out, "vn {} 0 {}", num(-dz / len), num(dx / len));
        }
        let f = |out: &mut String, v: [usize; 3], normal: usize| {
            let _ = writeln!(
                out,
                "f {0}//{3} {1}//{3} {2}//{3}",
                v[0] + 1,
                v[1] + 1,
                v[2] + 1,
                normal + 1
            );
        };
        let _ = writeln!(out, "o floor\nusemtl floor");
        for t in &tris {
            // The outline's triangles face down (−y) as they stand; the floor faces up.
            f(&mut out, [t[0], t[2], t[1]], 0);
        }
        let _ = writeln!(out, "o ceiling\nusemtl ceiling");
        for t in &tris {
            f(&mut out, [t[0] + n, t[1] + n, t[2] + n], 1);
        }
        let _ = writeln!(out, "o walls\nusemtl walls");
        for i in 0..n {
            let j = (i + 1) % n;
            // The quad a₀ b₀ b_h a_h: its normal (b − a) × up is the edge's left, inwards.
            f(&mut out, [i, j, j + n], 2 + i);
            f(&mut out, [i, j + n, i + n], 2 + i);
        }
        out
    }

    /// The MTL: one matte grey material per surface, `Kd` the reflectance.
    pub fn mtl(&self) -> String {
        let mut out = format!(
            "# Reflectances of the room of `gonio new room {}`.\n\
             # Kd: the diffuse reflectance as red, green, blue, 0 to 1 (at most 0.95: gonio's\n\
             # interreflections use 0.95 above that). Ks, Ns: no gloss.\n",
            self.given_as
        );
        let [ceiling, walls, floor] = self.reflectances;
        for (name, rho) in [("ceiling", ceiling), ("walls", walls), ("floor", floor)] {
            let r = num(rho);
            let _ = write!(out, "\nnewmtl {name}\nKd {r} {r} {r}\nKs 0 0 0\nNs 1\n");
        }
        out
    }

    /// The work plane as `[[grid]]` tables, and how many: the whole floor with its `border`
    /// for a rectangle, else the rectangles of the floor at least `border` from every wall,
    /// each its own grid with the border already taken off.
    fn grids(&self) -> Result<(String, usize), NoWorkPlane> {
        let mut out = String::new();
        let requirements = |out: &mut String| {
            let lux = "the maintained average Ē required, lux";
            out.push_str(&match self.required_lux {
                Some(e) => line("required_lux", &float(e), lux),
                None => format!(
                    "# {}",
                    line("required_lux", "500.0", &format!("{lux} (an office: 500)"))
                ),
            });
            let u0 = "the uniformity Emin / Ē required";
            out.push_str(&match self.required_u0 {
                Some(u) => line("required_u0", &float(u), u0),
                None => format!(
                    "# {}",
                    line("required_u0", "0.6", &format!("{u0} (an office: 0.6)"))
                ),
            });
            out.push_str(&format!(
                "# {}",
                line(
                    "maintenance_factor",
                    "0.8",
                    "report maintained values, MF × E (default 1)"
                )
            ));
        };
        let plane = |out: &mut String, lo: Point, hi: Point| {
            out.push_str(&line(
                "height",
                &float(self.work_plane),
                "the work plane, metres above the floor (EN 12464-1: 0.8)",
            ));
            out.push_str(&line("min", &floats(&lo), "x, z of one corner…"));
            out.push_str(&line("max", &floats(&hi), "…and of the opposite one"));
        };
        if let Some((lo, hi)) = rectangle(&self.floor) {
            if 2.0 * self.border >= (hi[0] - lo[0]).min(hi[1] - lo[1]) {
                return Err(NoWorkPlane);
            }
            out.push_str(&format!(
                "{:<COMMENT_AT$}# a calculation surface of gonio calc\n",
                "[[grid]]"
            ));
            out.push_str("name = \"work plane\"\n");
            plane(&mut out, lo, hi);
            out.push_str(&line(
                "border",
                &float(self.border),
                "the band along the walls left out (EN 12464-1: 0.5 m)",
            ));
            out.push_str(&line(
                "spacing",
                "\"auto\"",
                "EN 12464-1: p = 0.2 · 5^log10(d), d the longer side",
            ));
            requirements(&mut out);
            return Ok((out, 1));
        }
        let (lo, hi) = triangulate::bounds(&self.floor);
        let step = gonio_calc::auto_spacing((hi[0] - lo[0]).max(hi[1] - lo[1]));
        let pieces = triangulate::inset_rectangles(&self.floor, self.border, step / 2.0);
        if pieces.is_empty() {
            return Err(NoWorkPlane);
        }
        let corners: Vec<Point> = pieces.iter().flat_map(|&(l, h)| [l, h]).collect();
        let (plo, phi) = triangulate::bounds(&corners);
        // One spacing for all the pieces, the EN 12464-1 one of the whole work plane, to the mm.
        let spacing = (gonio_calc::auto_spacing((phi[0] - plo[0]).max(phi[1] - plo[1])) * 1000.0)
            .round()
            / 1000.0;
        let _ = writeln!(
            out,
            "# The floor is not a rectangle and a grid is one, so the work plane is {} rectangles:\n\
             # together, the part of the floor at least {} m from every wall (the EN 12464-1 border,\n\
             # already taken off: border = 0 below). Each grid gets its own Ē and U0.",
            pieces.len(),
            num(self.border)
        );
        for (k, (lo, hi)) in pieces.iter().enumerate() {
            out.push_str(&if k == 0 {
                format!(
                    "{:<COMMENT_AT$}# a calculation surface of gonio calc\n",
                    "[[grid]]"
                )
            } else {
                "\n[[grid]]\n".to_string()
            });
            let _ = writeln!(out, "name = \"work plane {}\"", k + 1);
            plane(&mut out, *lo, *hi);
            out.push_str(&line(
                "border",
                "0.0",
                "the band along the walls is already left out",
            ));
            out.push_str(&line(
                "spacing",
                &float(spacing),
                "EN 12464-1's p for the whole work plane, metres",
            ));
            requirements(&mut out);
        }
        Ok((out, pieces.len()))
    }

    /// Where the camera stands and looks: inside, near the corner farthest from the middle of
    /// the floor, at eye height, looking across the room at its middle, so the picture shows
    /// the floor, two walls and the ceiling.
    fn camera(&self) -> ([f64; 3], [f64; 3]) {
        let p = &self.floor;
        let n = p.len();
        let tris = triangulate::ear_clip(p);
        let area2 = |t: &[usize; 3]| {
            let (a, b, c) = (p[t[0]], p[t[1]], p[t[2]]);
            (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
        };
        let centroid =
            |t: &[usize; 3]| [0, 1].map(|k| (p[t[0]][k] + p[t[1]][k] + p[t[2]][k]) / 3.0);
        // The floor's centroid, area-weighted over its triangles.
        let total: f64 = tris.iter().map(area2).sum();
        let mut middle =
            [0, 1].map(|k| tris.iter().map(|t| area2(t) * centroid(t)[k]).sum::<f64>() / total);
        let biggest = tris
            .iter()
            .max_by(|a, b| area2(a).total_cmp(&area2(b)))
            .map_or(middle, centroid);
        if !triangulate::contains(p, middle) {
            middle = biggest;
        }
        let (lo, hi) = triangulate::bounds(p);
        let margin = (0.15 * (hi[0] - lo[0]).min(hi[1] - lo[1])).min(0.4);
        let unit = |v: Point| {
            let l = v[0].hypot(v[1]);
            [v[0] / l, v[1] / l]
        };
        // Convex corners, farthest from the middle first (ties: larger z, then smaller x, so a
        // rectangle's camera stands in its −x, +z corner looking towards −z).
        let mut corners: Vec<(f64, Point)> = (0..n)
            .filter_map(|i| {
                let (a, b, c) = (p[(i + n - 1) % n], p[i], p[(i + 1) % n]);
                let turn = (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]);
                if turn <= 0.0 {
                    return None;
                }
                let (e1, e2) = (
                    unit([b[0] - a[0], b[1] - a[1]]),
                    unit([c[0] - b[0], c[1] - b[1]]),
                );
                let (n1, n2) = ([-e1[1], e1[0]], [-e2[1], e2[0]]);
                let bis = unit([n1[0] + n2[0], n1[1] + n2[1]]);
                let s = margin / (bis[0] * n1[0] + bis[1] * n1[1]);
                let at = [b[0] + s * bis[0], b[1] + s * bis[1]];
                let far = (at[0] - middle[0]).hypot(at[1] - middle[1]);
                triangulate::contains(p, at).then_some((far, at))
            })
            .collect();
        corners.sort_by(|(fa, a), (fb, b)| {
            let round = |f: f64| (f * 1000.0).round();
            round(*fb)
                .total_cmp(&round(*fa))
                .then(b[1].total_cmp(&a[1]))
                .then(a[0].total_cmp(&b[0]))
        });
        let stand = corners.first().map_or(biggest, |c| c.1);
        let eye = (0.6 * self.height).min(1.6);
        // To the centimetre: the file is for people to read and edit.
        let cm = |v: [f64; 3]| v.map(|x| (x * 100.0).round() / 100.0);
        (
            cm([stand[0], eye, stand[1]]),
            cm([middle[0], 0.45 * self.height, middle[1]]),
        )
    }

    /// The scene file, every key explained beside it.
    fn scene(&self, grids: &str) -> String {
        let (position, look_at) = self.camera();
        let [rc, rw, rf] = self.reflectances.map(|r| num(100.0 * r));
        let section = |name: &str, comment: &str| format!("{name:<COMMENT_AT$}# {comment}\n");
        let mut out = format!(
            "# A room made by `gonio new room {}`: floor {} m², {} m high;\n\
             # reflectances ceiling {rc} %, walls {rw} %, floor {rf} % ({MTL}, Kd).\n\
             # Edit it freely: every key is said beside it, and docs/scene-file.md lists them all.\n\
             # Metres; +y is up, the floor at y = 0; x and z as the floor was given.\n\n",
            self.given_as,
            num((self.area() * 100.0).round() / 100.0),
            num(self.height),
        );
        out += &section("[camera]", "where gonio render and gonio view look from");
        out += &line("position", &floats(&position), "the eye, inside the room");
        out += &line(
            "look_at",
            &floats(&look_at),
            "the point in the middle of the picture",
        );
        out += &line("up", "[0.0, 1.0, 0.0]", "which way is up in the picture");
        out += &line("fov_y_deg", "60.0", "vertical field of view, degrees");
        out += "\n";
        out += &section("[render]", "optional; every key optional");
        out += &line("width", "1280", "the picture, pixels");
        out += "height = 720\n";
        out += &line(
            "exposure_ev",
            "\"auto\"",
            "or a number (EV100), to compare pictures",
        );
        out += &line(
            "indirect",
            "true",
            "interreflections: the light walls, ceiling and floor reflect",
        );
        out += "\n";
        out += &section("[[model]]", "the room's surfaces (one [[model]] per OBJ)");
        out += &line(
            "path",
            &format!("\"{OBJ}\""),
            &format!("faces into the room; reflectances in {MTL}"),
        );
        if let Some((key, file)) = &self.luminaire {
            out += "\n";
            out += &self.array(key, file);
            out += "\n";
            out += grids;
            return out;
        }
        out += "\n\
                # No luminaires yet: gonio calc gives 0 lx and gonio render a black picture until\n\
                # there is one. A [[light]] table per luminaire, for example (put the IES or\n\
                # EULUMDAT file beside this one and take the `# ` off these lines):\n\
                #\n\
                # [[light]]\n";
        let example = [
            line("name", "\"downlight-1\"", "unique"),
            line(
                "photometry",
                "\"downlight.ies\"",
                "IES or EULUMDAT, relative to this file",
            ),
            line(
                "position",
                &floats(&[look_at[0], self.height - 0.05, look_at[2]]),
                "the photometric centre, metres (under the ceiling)",
            ),
            line(
                "aim",
                "[0.0, -1.0, 0.0]",
                "the main axis (θ = 0): straight down",
            ),
            line("intensity", "1.0", "the dimmer"),
        ];
        for l in example {
            out += "# ";
            out += &l;
        }
        out += "\n";
        out += grids;
        out
    }

    /// The `[[array]]` of `--luminaire` (a rectangular room only): a field over the whole floor
    /// on the ceiling, its cells as near square as the room allows at a spacing of about the
    /// mounting height above the work plane (a spacing-to-height ratio of 1, where most
    /// downlights give an even work plane), for `gonio calc --fill` to refine.
    fn array(&self, key: &str, file: &str) -> String {
        let (lo, hi) = triangulate::bounds(&self.floor);
        let mounting = (self.height - self.work_plane).max(0.5);
        let count = |d: f64| ((d / mounting).round() as usize).max(1);
        let (columns, rows) = (count(hi[0] - lo[0]), count(hi[1] - lo[1]));
        let mut out = format!(
            "{:<COMMENT_AT$}# the luminaires: rows × columns over the floor\n",
            "[[array]]"
        );
        out += &line(
            "name",
            "\"luminaires\"",
            "its members are luminaires-1 … luminaires-N, row by row",
        );
        out += &line(
            key,
            &format!("\"{file}\""),
            "the luminaire's file, beside this one",
        );
        out += &line("kind", "\"field\"", "each at the centre of its cell");
        out += &line(
            "rows",
            &rows.to_string(),
            "along z (gonio calc --fill finds the fewest that pass)",
        );
        out += &line("columns", &columns.to_string(), "along x");
        out += &line(
            "min",
            &floats(&lo),
            "x, z of the rectangle the cells fill: the floor",
        );
        out += &line("max", &floats(&hi), "…its opposite corner");
        out += &line(
            "height",
            "\"ceiling\"",
            "on the ceiling above each cell (or a y, metres)",
        );
        out += &line(
            "aim",
            "[0.0, -1.0, 0.0]",
            "the main axis (θ = 0): straight down",
        );
        out += &line("intensity", "1.0", "the dimmer, the same for every member");
        out
    }

    /// Whether the floor is an axis-aligned rectangle, the shape a field array fills.
    pub fn is_rectangle(&self) -> bool {
        rectangle(&self.floor).is_some()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_written_short_and_toml_floats_keep_a_point() {
        assert_eq!(num(3.0), "3");
        assert_eq!(num(-0.0000001), "0");
        assert_eq!(num(0.7), "0.7");
        assert_eq!(float(3.0), "3.0");
        assert_eq!(float(-2.5), "-2.5");
    }
}
