//! From a file's bytes to catalogue entries: what is stored of each luminaire.
//!
//! The bytes decide what they are, by the rule every gonio reader follows
//! ([`gonio_ldt::kind_of`]): an LDT image signature is decoded as an LDT, anything else goes to
//! [`gonio_photometry::read`], which tells IES from EULUMDAT. Unlike the renderer nothing is baked: the shape is sampled from the photometry itself.

use std::f64::consts::FRAC_PI_2;

use gonio_ldt::Ldt;
use gonio_photometry::ies::{Sweep, classify_sweep};
use gonio_photometry::{Distribution, Photometry, Summary};

use crate::Error;
use crate::descriptor::Shape;

/// A distribution read from bytes: an LDT image or a photometric file.
#[derive(Debug, Clone)]
pub enum Source {
    /// An LDT image (`.hdr`, `.exr`, `.png`).
    Image(Ldt),
    /// An IES or EULUMDAT file.
    Photometry(Box<Photometry>),
}

impl Source {
    /// The intensity `(θ, φ) → cd` (radians, in the luminaire frame): the LDT's bilinear
    /// sampler, or the photometry expanded to the full sphere (its first lamp set), for drawing
    /// a distribution beside a hit's (the contact sheet, the viewer's panel).
    pub fn into_intensity(self) -> Box<dyn Fn(f64, f64) -> f64 + Send + Sync> {
        match self {
            Source::Image(ldt) => Box::new(move |t, p| ldt.intensity_angles(t, p)),
            Source::Photometry(p) => {
                let d = p.distribution();
                Box::new(move |t, ph| d.intensity(t, ph))
            }
        }
    }
}

/// Reads `bytes` as an LDT image or a photometric file, by content.
pub fn read_source(bytes: &[u8]) -> Result<Source, Error> {
    if let Ok(gonio_ldt::Kind::Image(format)) = gonio_ldt::kind_of(bytes) {
        return Ldt::decode(bytes, format)
            .map(Source::Image)
            .map_err(|source| Error::Ldt { source });
    }
    // Photometry, or neither: the reader's own error says which rule failed, with its line.
    gonio_photometry::read(bytes)
        .map(|p| Source::Photometry(Box::new(p)))
        .map_err(|source| match source {
            gonio_photometry::Error::UnknownFormat { .. }
            | gonio_photometry::Error::NotPhotometry { .. }
            | gonio_photometry::Error::Empty => Error::NotADistribution { source },
            source => Error::Photometry { source },
        })
}

/// One row of the catalogue: a luminaire (an EULUMDAT lamp set) with its data-sheet figures and
/// its shape.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    /// The EULUMDAT lamp set, 1-based; `None` for IES files and LDT images.
    pub lamp_set: Option<usize>,
    /// `"IES"`, `"EULUMDAT"` or `"LDT"`.
    pub format: &'static str,
    /// Manufacturer (`[MANUFAC]`, the EULUMDAT company).
    pub manufacturer: Option<String>,
    /// Luminaire name (`[LUMINAIRE]`, EULUMDAT luminaire name; an LDT's `GONIO_SOURCE`).
    pub luminaire: Option<String>,
    /// Catalogue number (`[LUMCAT]`, EULUMDAT luminaire number).
    pub number: Option<String>,
    /// Total luminous flux in lumens (zonal; an LDT's integrated texels).
    pub lumens: f64,
    /// Peak intensity, candela.
    pub max_candela: f64,
    /// Beam angle (50 %) in the C0–C180 and C90–C270 planes, degrees.
    pub beam_deg: (f64, f64),
    /// Field angle (10 %) in both planes, degrees.
    pub field_deg: (f64, f64),
    /// Share of the flux below the horizontal (θ < 90°), when it has a meaning.
    pub downward: Option<f64>,
    /// Input watts, when stated.
    pub watts: Option<f64>,
    /// Efficacy in lm/W, when watts are stated.
    pub efficacy: Option<f64>,
    /// Correlated colour temperature in kelvin, when a keyword or lamp field states one.
    pub cct_k: Option<f64>,
    /// `"rotational"`, `"quadrant"`, `"c0-c180"`, `"c90-c270"`, `"lateral"` or `"none"`.
    pub symmetry: &'static str,
    /// The shape descriptor.
    pub shape: Shape,
}

/// The entries of one file: one per EULUMDAT lamp set, else one.
pub fn describe(bytes: &[u8]) -> Result<Vec<Entry>, Error> {
    match read_source(bytes)? {
        Source::Image(ldt) => Ok(vec![ldt_entry(&ldt)?]),
        Source::Photometry(p) => photometry_entries(&p),
    }
}

/// The shape of any distribution a designer may search with: an LDT image, an IES file or an
/// EULUMDAT file (its first lamp set: lamp sets scale, they do not reshape).
pub fn query_shape(bytes: &[u8]) -> Result<Shape, Error> {
    match read_source(bytes)? {
        Source::Image(ldt) => Shape::of(|t, p| ldt.intensity_angles(t, p)),
        Source::Photometry(p) => {
            let dist = p.distribution();
            Shape::of(|t, ph| dist.intensity(t, ph))
        }
    }
}

fn photometry_entries(p: &Photometry) -> Result<Vec<Entry>, Error> {
    let sets = match p {
        Photometry::Ies(_) => 1,
        Photometry::Eulumdat(f) => f.lamp_sets.len().max(1),
    };
    let (manufacturer, luminaire, number, symmetry) = match p {
        Photometry::Ies(f) => (
            text(f.keyword("MANUFAC")),
            text(f.keyword("LUMINAIRE")),
            text(f.keyword("LUMCAT")),
            match classify_sweep(f.photometric_type, &f.horizontal_angles) {
                Ok(Sweep::Symmetric) => "rotational",
                Ok(Sweep::Quadrant) => "quadrant",
                Ok(Sweep::BilateralC0) => "c0-c180",
                Ok(Sweep::BilateralC90) => "c90-c270",
                Ok(Sweep::LateralSymmetric) => "lateral",
                _ => "none",
            },
        ),
        Photometry::Eulumdat(f) => (
            text(Some(&f.company)),
            text(Some(&f.luminaire_name)),
            text(Some(&f.luminaire_number)),
            match f.symmetry.isym() {
                1 => "rotational",
                2 => "c0-c180",
                3 => "c90-c270",
                4 => "quadrant",
                _ => "none",
            },
        ),
    };
    let mut out = Vec::with_capacity(sets);
    for set in 0..sets {
        let dist = p
            .distribution_with(set)
            .map_err(|source| Error::Photometry { source })?;
        let summary = Summary::from_parts(&dist, p.lamp_lumens(set), p.input_watts(set));
        let shape = Shape::of(|t, ph| dist.intensity(t, ph))?;
        out.push(Entry {
            lamp_set: matches!(p, Photometry::Eulumdat(_)).then_some(set + 1),
            format: p.format().name(),
            manufacturer: manufacturer.clone(),
            luminaire: luminaire.clone(),
            number: number.clone(),
            cct_k: cct(p, set),
            symmetry,
            ..from_summary(&summary, shape)
        });
    }
    Ok(out)
}

fn from_summary(s: &Summary, shape: Shape) -> Entry {
    Entry {
        lamp_set: None,
        format: "",
        manufacturer: None,
        luminaire: None,
        number: None,
        lumens: s.total_flux_lm,
        max_candela: s.max_candela,
        beam_deg: (s.beam_angle_deg.c0_c180, s.beam_angle_deg.c90_c270),
        field_deg: (s.field_angle_deg.c0_c180, s.field_angle_deg.c90_c270),
        downward: s.downward_flux_fraction,
        watts: s.input_watts,
        efficacy: s.efficacy_lm_per_w,
        cct_k: None,
        symmetry: "none",
        shape,
    }
}

fn ldt_entry(ldt: &Ldt) -> Result<Entry, Error> {
    let shape = Shape::of(|t, p| ldt.intensity_angles(t, p))?;
    let at = |t: f64, p: f64| ldt.intensity_angles(t, p);
    let spread =
        |phi0: f64, fraction: f64| gonio_photometry::summary::spread_deg_of(at, phi0, fraction);
    let max_candela = ldt
        .texels()
        .iter()
        .map(|&rgb| gonio_ldt::luminance(rgb))
        .fold(0.0f32, f32::max);
    let lumens = ldt.flux();
    let downward = downward_share(&shape);
    Ok(Entry {
        lamp_set: None,
        format: "LDT",
        manufacturer: None,
        luminaire: ldt.meta.source.clone(),
        number: None,
        lumens,
        max_candela: f64::from(max_candela) * ldt.meta.candela_scale,
        beam_deg: (spread(0.0, 0.5), spread(FRAC_PI_2, 0.5)),
        field_deg: (spread(0.0, 0.1), spread(FRAC_PI_2, 0.1)),
        downward: Some(downward),
        watts: None,
        efficacy: None,
        cct_k: None,
        symmetry: "none",
        shape,
    })
}

/// The share of the flux in the bands of the lower hemisphere (θ < 90°), from the shape.
fn downward_share(shape: &Shape) -> f64 {
    let coarse = shape.coarse();
    let band = |k: usize| f64::from(coarse.0[2 * k]) * band_weight(k);
    let total: f64 = (0..crate::descriptor::RINGS).map(band).sum();
    let down: f64 = (0..crate::descriptor::RINGS / 2).map(band).sum();
    if total > 0.0 { down / total } else { 0.0 }
}

/// √W_k: the band means are stored as a_k0·√W_k / Φ, so their flux share is that × √W_k.
fn band_weight(k: usize) -> f64 {
    use std::f64::consts::PI;
    let n = crate::descriptor::RINGS as f64;
    let (lo, hi) = (k as f64 * PI / n, (k + 1) as f64 * PI / n);
    (2.0 * PI * (lo.cos() - hi.cos())).sqrt()
}

/// A keyword's text, trimmed; `None` when missing or blank.
fn text(value: Option<&str>) -> Option<String> {
    value
        .map(str::trim)
        .filter(|v| !v.is_empty())
        .map(str::to_owned)
}

/// The CCT a file states: an IES `[COLORTEMP]`/`[CCT]` keyword, else a figure with a K in the
/// lamp description (`[LAMP]`, an EULUMDAT lamp set's colour or type: "3000K", "4000 K"), else
/// a three-digit colour code of the lamp set ("830" → 3000 K).
fn cct(p: &Photometry, set: usize) -> Option<f64> {
    let texts: Vec<&str> = match p {
        Photometry::Ies(f) => ["COLORTEMP", "_COLORTEMP", "CCT", "_CCT", "LAMP", "LAMPCAT"]
            .iter()
            .filter_map(|k| f.keyword(k))
            .collect(),
        Photometry::Eulumdat(f) => f
            .lamp_sets
            .get(set)
            .map(|s| vec![s.colour.as_str(), s.lamp_type.as_str()])
            .unwrap_or_default(),
    };
    for t in &texts {
        if let Some(k) = kelvin(t) {
            return Some(k);
        }
    }
    if let Photometry::Eulumdat(f) = p {
        let code = f.lamp_sets.get(set)?.colour.trim().to_owned();
        if code.len() == 3 && code.bytes().all(|b| b.is_ascii_digit()) {
            let k = code[1..].parse::<f64>().ok()? * 100.0;
            return (1000.0..=10000.0).contains(&k).then_some(k);
        }
    }
    None
}

/// A number of kelvin in free text: digits followed by `K` (or a bare number, when that is all
/// the text is), between 1000 and 25000.
fn kelvin(text: &str) -> Option<f64> {
    let t = text.trim();
    if let Ok(v) = t.parse::<f64>() {
        return (1000.0..=25000.0).contains(&v).then_some(v);
    }
    let bytes = t.as_bytes();
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i].is_ascii_digit() && (i == 0 || !bytes[i - 1].is_ascii_alphanumeric()) {
            let start = i;
            while i < bytes.len() && bytes[i].is_ascii_digit() {
                i += 1;
            }
            let end = i;
            while i < bytes.len() && bytes[i] == b' ' {
                i += 1;
            }
            if i < bytes.len()
                && bytes[i].eq_ignore_ascii_case(&b'k')
                && bytes.get(i + 1).is_none_or(|b| !b.is_ascii_alphanumeric())
            {
                let v: f64 = t[start..end].parse().ok()?;
                if (1000.0..=25000.0).contains(&v) {
                    return Some(v);
                }
            }
        } else {
            i += 1;
        }
    }
    None
}

/// The distribution of photometry `p` with lamp set `set`, for callers that draw it.
pub fn distribution(p: &Photometry, set: usize) -> Result<Distribution, Error> {
    p.distribution_with(set)
        .map_err(|source| Error::Photometry { source })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kelvin_in_free_text() {
        assert_eq!(kelvin("3000K"), Some(3000.0));
        assert_eq!(kelvin("LED 4000 K CRI 80"), Some(4000.0));
        assert_eq!(kelvin("2700"), Some(2700.0));
        assert_eq!(kelvin("LED 36W"), None);
        assert_eq!(kelvin("ww"), None);
        assert_eq!(kelvin("12K lumens"), None);
    }
}
