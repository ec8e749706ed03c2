//! Writers: any [`Photometry`] as IES LM-63-2019 text or as EULUMDAT text.
//!
//! Both writers start from the expanded [`Distribution`] (candela, the full circle of C-planes
//! in degrees exactly as read or mirrored) and store the tightest symmetry that holds exactly
//! (every mirrored plane bit-identical to its original), so converting a file and back gives
//! the same grid: EULUMDAT Isym 1, 4, 2, 3 in that order of preference, else Isym 0; IES one
//! plane, 0–90°, 0–180°, 90–270°, else 0–360°. A type C grid with no plane at C0 (a 90–270°
//! IES sweep whose mirror images miss it) gets one, interpolated as the distribution itself
//! interpolates, so both formats can list their planes from C0 without changing an intensity.
//!
//! Intensities are written with 7 significant digits (a relative error below 5·10⁻⁷) and
//! angles with the shortest text that reads back to the same number, so a round trip keeps
//! every grid intensity and the zonal flux to far better than 0.01 %.
//!
//! EULUMDAT stores cd/klm relative to a lamp set's flux. From an EULUMDAT file every lamp set
//! is kept, and the intensities are divided by the flux of the set the distribution was made
//! with (so each set still gives its own candela). From an IES file with rated lamp lumens the
//! one set has those lumens; from absolute photometry (lumens −1) the set has the luminaire's
//! computed flux and a negative number of lamps, which is how EULUMDAT marks absolute data.
//! Stated values the IES file does not have (direct ratios) are written as 0; LORL and DFF are
//! computed from the distribution.

use crate::eulumdat::{LampSet, MAX_C_PLANES, MAX_GAMMA, Symmetry};
use crate::ies::{Keyword, PhotometricType};
use crate::{Distribution, Error, Photometry};
use std::fmt::Write as _;

/// Line ending of both formats (LM-63 and the EULUMDAT tools of record use CR LF).
const EOL: &str = "\r\n";

/// What the writers need besides the distribution, gathered from either format.
struct Meta {
    manufacturer: String,
    luminaire_name: String,
    luminaire_number: String,
    report: String,
    date: String,
    file_name: String,
    lamp_type: String,
    /// Lamps as a count ≥ 0.
    lamps: u64,
    /// Rated lamp lumens of the set used; `None` for absolute photometry.
    lamp_flux: Option<f64>,
    watts: f64,
    luminaire_mm: [f64; 3],
    area_mm: [f64; 2],
    heights_mm: [f64; 4],
    /// EULUMDAT only: the values as stated, kept when writing EULUMDAT again.
    ityp: Option<u8>,
    stated_dff_lorl: Option<(f64, f64)>,
    direct_ratios: [f64; 10],
    tilt_deg: f64,
    lamp_sets: Vec<LampSet>,
    /// Keywords to carry into an IES file (from an IES source, all but the ones rebuilt).
    keywords: Vec<Keyword>,
    /// Converted from another format: say so in the IES file.
    other: Option<String>,
}

fn meta(p: &Photometry, lamp_set: usize) -> Result<Meta, Error> {
    Ok(match p {
        Photometry::Ies(f) => {
            let kw = |k: &str| f.keyword(k).unwrap_or("").to_owned();
            let mm = |m: f64| (m * 1000.0).abs();
            // LM-63: width across, length along the C0 plane; negative = round (diameter).
            let round = f.width_m < 0.0 || f.length_m < 0.0;
            let area = if round {
                [mm(f.width_m.min(f.length_m)), 0.0]
            } else {
                [mm(f.length_m), mm(f.width_m)]
            };
            let h = mm(f.height_m);
            Meta {
                manufacturer: kw("MANUFAC"),
                luminaire_name: kw("LUMINAIRE"),
                luminaire_number: kw("LUMCAT"),
                report: kw("TEST"),
                date: kw("ISSUEDATE"),
                file_name: String::new(),
                lamp_type: kw("LAMP"),
                lamps: u64::from(f.lamp_count),
                lamp_flux: f.lamp_lumens().filter(|&l| l > 0.0),
                watts: f.input_watts,
                luminaire_mm: [area[0], area[1], h],
                area_mm: area,
                heights_mm: [h; 4],
                ityp: None,
                stated_dff_lorl: None,
                direct_ratios: [0.0; 10],
                tilt_deg: 0.0,
                lamp_sets: Vec::new(),
                keywords: f.keywords.clone(),
                other: None,
            }
        }
        Photometry::Eulumdat(f) => {
            let set = f.lamp_sets.get(lamp_set).ok_or(Error::LampSetOutOfRange {
                requested: lamp_set + 1,
                available: f.lamp_sets.len(),
            })?;
            Meta {
                manufacturer: f.company.clone(),
                luminaire_name: f.luminaire_name.clone(),
                luminaire_number: f.luminaire_number.clone(),
                report: f.report_number.clone(),
                date: f.date_user.clone(),
                file_name: f.file_name.clone(),
                lamp_type: set.lamp_type.clone(),
                lamps: set.count.unsigned_abs(),
                lamp_flux: (!set.is_absolute() && set.flux_lm > 0.0).then_some(set.flux_lm),
                watts: set.watts,
                luminaire_mm: f.luminaire_mm,
                area_mm: f.luminous_area_mm,
                heights_mm: f.luminous_heights_mm,
                ityp: Some(f.type_indicator),
                stated_dff_lorl: Some((f.dff_percent, f.lorl_percent)),
                direct_ratios: f.direct_ratios,
                tilt_deg: f.tilt_deg,
                lamp_sets: f.lamp_sets.clone(),
                keywords: Vec::new(),
                other: Some(if f.lamp_sets.len() > 1 {
                    format!(
                        "converted from EULUMDAT by gonio with lamp set {} of {}",
                        lamp_set + 1,
                        f.lamp_sets.len()
                    )
                } else {
                    "converted from EULUMDAT by gonio".to_owned()
                }),
            }
        }
    })
}

/// The expanded type C grid: the planes in [0°, 360°) and, when it differs from C0, C360.
///
/// A grid with no plane at C0 (a 90–270° IES sweep whose mirrored angles miss 0°, such as
/// 90 135 140 225 270 → 40 … 400°) is rotated into [0°, 360°) and given a C0 plane
/// interpolated linearly between its neighbours. The distribution interpolates linearly
/// across C-planes and its zonal flux is the trapezoid rule across them, so the added plane
/// changes neither an intensity nor the flux; without it the writers would have to list
/// angles past 360° (which EULUMDAT forbids) or refuse a valid file.
struct Grid {
    /// Plane angles, from C0, ascending, without the closing C360 plane.
    h: Vec<f64>,
    /// Candela per plane (the rows of `h`) and, last, the closing C360 plane.
    rows: Vec<Vec<f64>>,
    /// Whether the C360 row differs from C0 (then it is kept as a plane of its own).
    distinct_360: bool,
}

impl Grid {
    fn new(dist: &Distribution, format: &str) -> Result<Grid, Error> {
        let not = |reason: String| Error::NotRepresentable {
            format: format.to_owned(),
            reason,
        };
        if dist.photometric_type() != PhotometricType::C {
            return Err(not(format!(
                "the file is type {} photometry; EULUMDAT holds type C (C-planes) only",
                dist.photometric_type().letter()
            )));
        }
        let h = dist.horizontal_angles_deg();
        let (Some(&first), Some(&last)) = (h.first(), h.last()) else {
            return Err(not("the distribution has no angles".into()));
        };
        if dist.vertical_angles_deg().is_empty() || h.len() < 2 || last != first + 360.0 {
            return Err(not(
                "the C-planes do not close the circle (an unknown sweep)".into(),
            ));
        }
        let n = h.len() - 1;
        let mut rows: Vec<Vec<f64>> = (0..=n).map(|i| row(dist, i)).collect();
        let distinct_360 = rows[n] != rows[0];
        if first == 0.0 {
            return Ok(Grid {
                h: h[..n].to_vec(),
                rows,
                distinct_360,
            });
        }
        if distinct_360 {
            return Err(not(format!(
                "the C-planes start at C{first} and the plane closing the circle differs from it"
            )));
        }
        // Rotate into [0°, 360°): the sweep covers [first, first + 360°), so taken mod 360°
        // its angles fall once, at the plane that comes first.
        let k = (1..n)
            .find(|&i| h[i].rem_euclid(360.0) < h[i - 1].rem_euclid(360.0))
            .unwrap_or(0);
        let mut angles: Vec<f64> = (0..n).map(|i| h[(k + i) % n].rem_euclid(360.0)).collect();
        rows.pop();
        rows.rotate_left(k);
        if angles[0] != 0.0 {
            // C0 lies between the last plane (as a negative angle) and the first.
            let (a, b) = (angles[n - 1] - 360.0, angles[0]);
            let t = -a / (b - a);
            let c0: Vec<f64> = rows[n - 1]
                .iter()
                .zip(&rows[0])
                .map(|(&x, &y)| (1.0 - t) * x + t * y)
                .collect();
            angles.insert(0, 0.0);
            rows.insert(0, c0);
        }
        rows.push(rows[0].clone());
        Ok(Grid {
            h: angles,
            rows,
            distinct_360: false,
        })
    }

    /// Angle of plane `i`, 360° for the closing plane.
    fn angle(&self, i: usize) -> f64 {
        self.h.get(i).copied().unwrap_or(360.0)
    }

    /// Index of the plane at `a` degrees (mod 360°).
    fn find(&self, a: f64) -> Option<usize> {
        let a = a.rem_euclid(360.0);
        let i = self.h.partition_point(|&x| x < a - 1e-9);
        if self.h.get(i).is_some_and(|&x| (x - a).abs() <= 1e-9) {
            Some(i)
        } else if (a - 360.0).abs() <= 1e-9 && self.h.first() == Some(&0.0) {
            Some(0)
        } else {
            None
        }
    }

    fn rotational(&self) -> bool {
        !self.distinct_360 && self.rows.iter().all(|r| *r == self.rows[0])
    }

    /// Every plane's mirror image about the plane through `axis` degrees exists and holds
    /// the same values, bit for bit.
    fn mirror(&self, axis: f64) -> bool {
        !self.distinct_360
            && (0..self.h.len()).all(|i| {
                self.find(2.0 * axis - self.h[i])
                    .is_some_and(|j| self.rows[i] == self.rows[j])
            })
    }

    fn angle_is(&self, k: usize, a: f64) -> bool {
        self.h.get(k) == Some(&a)
    }
}

fn row(d: &Distribution, i: usize) -> Vec<f64> {
    (0..d.vertical_angles_deg().len())
        .map(|k| d.grid_candela(i, k))
        .collect()
}

/// A value with 7 significant digits, in the shortest text that reads back the same.
fn sig7(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return "0".into();
    }
    let rounded: f64 = format!("{x:.6e}").parse().unwrap_or(x);
    format!("{rounded}")
}

/// An angle or a stated value, exactly.
fn exact(x: f64) -> String {
    format!("{x}")
}

/// One line of text: line breaks would shift every later line of a line-based format.
fn one_line(s: &str) -> String {
    s.replace(['\r', '\n'], " ").trim().to_owned()
}

/// Write `p` (with lamp set `lamp_set`, 0-based, for EULUMDAT sources) as IES LM-63-2019.
pub fn to_ies(p: &Photometry, lamp_set: usize) -> Result<String, Error> {
    let dist = p.distribution_with(lamp_set)?;
    let m = meta(p, lamp_set)?;
    let kind = dist.photometric_type();
    // The horizontal planes to store: angle and candela per vertical angle.
    let planes: Vec<(f64, Vec<f64>)> = if kind == PhotometricType::C {
        let g = Grid::new(&dist, "IES LM-63-2019")?;
        let upto = |max: f64| -> Vec<usize> { (0..g.h.len()).filter(|&i| g.h[i] <= max).collect() };
        let stored = if g.rotational() {
            vec![0]
        } else if g.find(90.0).is_some()
            && g.find(180.0).is_some()
            && g.mirror(0.0)
            && g.mirror(90.0)
        {
            upto(90.0)
        } else if g.find(180.0).is_some() && g.mirror(0.0) {
            upto(180.0)
        } else if g.find(90.0).is_some() && g.find(270.0).is_some() && g.mirror(90.0) {
            (0..g.h.len())
                .filter(|&i| (90.0..=270.0).contains(&g.h[i]))
                .collect()
        } else {
            // The full circle, closing plane included (LM-63 sweeps end at 360°).
            (0..=g.h.len()).collect()
        };
        stored
            .into_iter()
            .map(|i| (g.angle(i), g.rows[i].clone()))
            .collect()
    } else {
        let h = dist.horizontal_angles_deg();
        (0..h.len()).map(|i| (h[i], row(&dist, i))).collect()
    };
    let v = dist.vertical_angles_deg();

    let mut s = String::new();
    let mut line = |t: &str| {
        s.push_str(t);
        s.push_str(EOL);
    };
    line("IES:LM-63-2019");
    let or_unknown = |v: &str| {
        if v.trim().is_empty() {
            "not stated".to_owned()
        } else {
            v.to_owned()
        }
    };
    let mut keywords: Vec<(String, String)> = vec![
        ("TEST".into(), or_unknown(&m.report)),
        (
            "TESTLAB".into(),
            or_unknown(
                m.keywords
                    .iter()
                    .find(|k| k.key.eq_ignore_ascii_case("TESTLAB"))
                    .map_or("", |k| k.value.as_str()),
            ),
        ),
        ("ISSUEDATE".into(), or_unknown(&m.date)),
        ("MANUFAC".into(), or_unknown(&m.manufacturer)),
    ];
    for (k, v) in [
        ("LUMCAT", &m.luminaire_number),
        ("LUMINAIRE", &m.luminaire_name),
        ("LAMP", &m.lamp_type),
    ] {
        if !v.trim().is_empty() {
            keywords.push((k.into(), v.clone()));
        }
    }
    let rebuilt = [
        "TEST",
        "TESTLAB",
        "ISSUEDATE",
        "MANUFAC",
        "LUMCAT",
        "LUMINAIRE",
        "LAMP",
    ];
    for k in &m.keywords {
        if !rebuilt.iter().any(|r| k.key.eq_ignore_ascii_case(r)) {
            keywords.push((k.key.clone(), k.value.clone()));
        }
    }
    if let Some(o) = &m.other {
        keywords.push(("OTHER".into(), o.clone()));
    }
    for (k, v) in keywords {
        let mut parts = v.split('\n');
        line(&format!(
            "[{k}] {}",
            parts.next().unwrap_or("").trim_end_matches('\r')
        ));
        for more in parts {
            line(&format!("[MORE] {}", more.trim_end_matches('\r')));
        }
    }
    line("TILT=NONE");
    let lamps = m.lamps.max(1);
    let lumens = m.lamp_flux.map_or(-1.0, |f| f / lamps as f64);
    let (w, l) = if m.area_mm[1] == 0.0 && m.area_mm[0] > 0.0 {
        (-m.area_mm[0] / 1000.0, -m.area_mm[0] / 1000.0)
    } else {
        (m.area_mm[1] / 1000.0, m.area_mm[0] / 1000.0)
    };
    let type_code = match kind {
        PhotometricType::C => 1,
        PhotometricType::B => 2,
        PhotometricType::A => 3,
    };
    line(&format!(
        "{lamps} {} 1 {} {} {type_code} 2 {} {} {}",
        exact(lumens),
        v.len(),
        planes.len(),
        exact(w),
        exact(l),
        exact(m.heights_mm[0] / 1000.0)
    ));
    // Ballast factor 1, file generation type 1.00001 ("undefined"), input watts.
    line(&format!("1 1.00001 {}", exact(m.watts.max(0.0))));
    let wrap = |values: &mut dyn Iterator<Item = String>| -> Vec<String> {
        let all: Vec<String> = values.collect();
        all.chunks(10).map(|c| c.join(" ")).collect()
    };
    for l in wrap(&mut v.iter().map(|&a| exact(a))) {
        line(&l);
    }
    for l in wrap(&mut planes.iter().map(|(a, _)| exact(*a))) {
        line(&l);
    }
    for (_, candela) in &planes {
        for l in wrap(&mut candela.iter().map(|&c| sig7(c))) {
            line(&l);
        }
    }
    Ok(s)
}

/// Write `p` (with lamp set `lamp_set`, 0-based, whose flux scales the cd/klm) as EULUMDAT.
pub fn to_eulumdat(p: &Photometry, lamp_set: usize) -> Result<String, Error> {
    const FORMAT: &str = "EULUMDAT";
    let dist = p.distribution_with(lamp_set)?;
    let m = meta(p, lamp_set)?;
    let g = Grid::new(&dist, FORMAT)?;
    let not = |reason: String| Error::NotRepresentable {
        format: FORMAT.into(),
        reason,
    };
    let n = g.h.len();
    let v = dist.vertical_angles_deg();
    if v.len() > MAX_GAMMA || v.iter().any(|&a| !(0.0..=180.0).contains(&a)) {
        return Err(not(format!(
            "{} vertical angles from {}° to {}°; EULUMDAT allows at most {MAX_GAMMA} γ angles within 0°–180°",
            v.len(),
            v[0],
            v[v.len() - 1]
        )));
    }
    let symmetry = if g.rotational() {
        Symmetry::Rotational
    } else if n % 4 == 0
        && g.angle_is(0, 0.0)
        && g.angle_is(n / 4, 90.0)
        && g.angle_is(n / 2, 180.0)
        && g.mirror(0.0)
        && g.mirror(90.0)
    {
        Symmetry::Both
    } else if n % 2 == 0 && g.angle_is(0, 0.0) && g.angle_is(n / 2, 180.0) && g.mirror(0.0) {
        Symmetry::C0C180
    } else if n % 4 == 0
        && g.angle_is(0, 0.0)
        && g.angle_is(n / 4, 90.0)
        && g.angle_is(3 * n / 4, 270.0)
        && g.mirror(90.0)
    {
        Symmetry::C90C270
    } else {
        Symmetry::None
    };
    // C angles as listed, and the grid rows of the stored planes in file order.
    let (c_angles, stored): (Vec<f64>, Vec<usize>) = match symmetry {
        Symmetry::Rotational => (vec![0.0], vec![0]),
        Symmetry::None if g.distinct_360 => {
            let mut c = g.h.clone();
            c.push(360.0);
            (c, (0..=n).collect())
        }
        Symmetry::None => (g.h.clone(), (0..n).collect()),
        s => {
            let k = s.stored_planes(n);
            let rows = if s == Symmetry::C90C270 {
                (0..k).map(|j| (3 * n / 4 + j) % n).collect()
            } else {
                (0..k).collect()
            };
            (g.h.clone(), rows)
        }
    };
    if c_angles.len() > MAX_C_PLANES {
        return Err(not(format!(
            "{} C-planes; EULUMDAT allows at most {MAX_C_PLANES}",
            c_angles.len()
        )));
    }
    let flux = dist.flux();
    let scale_flux = match &p {
        Photometry::Eulumdat(f) => f.lamp_sets.get(lamp_set).map_or(0.0, |s| s.flux_lm),
        Photometry::Ies(_) => m.lamp_flux.unwrap_or(flux),
    };
    let scale_flux = if scale_flux > 0.0 { scale_flux } else { 1000.0 };
    let lamp_sets = if m.lamp_sets.is_empty() {
        let lamps = m.lamps.max(1) as i64;
        vec![LampSet {
            count: if m.lamp_flux.is_some() { lamps } else { -lamps },
            lamp_type: m.lamp_type.clone(),
            flux_lm: scale_flux,
            colour: String::new(),
            colour_rendering: String::new(),
            watts: m.watts.max(0.0),
        }]
    } else {
        m.lamp_sets.clone()
    };
    let (dff, lorl) = m.stated_dff_lorl.unwrap_or_else(|| {
        let dff = dist
            .downward_flux()
            .filter(|_| flux > 0.0)
            .map_or(0.0, |d| 100.0 * d / flux);
        let lorl = m.lamp_flux.map_or(100.0, |l| 100.0 * flux / l);
        (dff, lorl)
    });
    let step = |a: &[f64]| -> f64 {
        if a.len() < 2 || a[0] != 0.0 {
            return 0.0;
        }
        let d = a[1] - a[0];
        let even = a
            .windows(2)
            .all(|w| ((w[1] - w[0]) - d).abs() <= 1e-9 * d.max(1.0));
        if even { d } else { 0.0 }
    };
    let ityp = m.ityp.unwrap_or(if symmetry == Symmetry::Rotational {
        1
    } else {
        3
    });

    let mut s = String::new();
    let mut out = |t: &str| {
        s.push_str(t);
        s.push_str(EOL);
    };
    out(&one_line(&m.manufacturer));
    out(&ityp.to_string());
    out(&symmetry.isym().to_string());
    out(&c_angles.len().to_string());
    out(&exact(if symmetry == Symmetry::Rotational {
        0.0
    } else {
        step(&c_angles)
    }));
    out(&v.len().to_string());
    out(&exact(step(v)));
    for t in [
        &m.report,
        &m.luminaire_name,
        &m.luminaire_number,
        &m.file_name,
        &m.date,
    ] {
        out(&one_line(t));
    }
    for x in m.luminaire_mm.iter().chain(&m.area_mm).chain(&m.heights_mm) {
        out(&exact(*x));
    }
    out(&sig7(dff));
    out(&sig7(lorl));
    out("1");
    out(&exact(m.tilt_deg));
    out(&lamp_sets.len().to_string());
    for set in &lamp_sets {
        out(&set.count.to_string());
        out(&one_line(&set.lamp_type));
        out(&exact(set.flux_lm));
        out(&one_line(&set.colour));
        out(&one_line(&set.colour_rendering));
        out(&exact(set.watts));
    }
    for d in m.direct_ratios {
        out(&exact(d));
    }
    for a in c_angles.iter().chain(v) {
        out(&exact(*a));
    }
    let per_klm = 1000.0 / scale_flux;
    let mut body = String::with_capacity(stored.len() * v.len() * 8);
    for &i in &stored {
        for k in 0..v.len() {
            let _ = write!(body, "{}{EOL}", sig7(g.rows[i][k] * per_klm));
        }
    }
    s.push_str(&body);
    Ok(s)
}
