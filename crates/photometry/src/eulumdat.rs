//! The EULUMDAT parser: bytes in, the file as written (plus warnings) out.
//!
//! EULUMDAT (`.ldt`, Stockmar 1990) is the European photometric format. Its header is one
//! field per line, in a fixed order; then come the C-plane angles, the γ angles and the
//! intensities in cd/klm. The grammar, one rule per line of it (the rules are the small
//! functions below; the numbers in brackets are the format's line numbers):
//!
//! ```text
//! file          = [bom] company[1] ityp[2] isym[3] mc[4] dc[5] ng[6] dg[7]
//!                 report[8] luminaire_name[9] luminaire_number[10] file_name[11] date_user[12]
//!                 dimensions[13–21] dff[22] lorl[23] conversion[24] tilt[25]
//!                 lamp_sets[26] direct_ratios[27] table
//! text_line     = (not CR/LF)* EOL                       any text, may be empty (UTF-8 or Latin-1)
//! int_line      = ws* integer ws* EOL                    ityp 0–3, isym 0–4, 1 ≤ mc ≤ 721, 1 ≤ ng ≤ 361
//! real_line     = ws* real ws* EOL                       real = number with "." or "," as decimal mark
//! dimensions    = real_line{9}                           mm: luminaire L, W, H; luminous area L, W;
//!                                                        luminous area heights at C0, C90, C180, C270
//! lamp_sets     = int_line(n ≥ 1) lamp_set{n}
//! lamp_set      = int_line(lamps; < 0: absolute photometry) text_line(type) real_line(total flux, lm)
//!                 text_line(colour temperature) text_line(colour rendering) real_line(watts)
//! direct_ratios = real_line{10}                          room indices k = 0.6 … 5
//! table         = real{mc} real{ng} real{planes(isym) · ng} ws*   (white space of any kind between)
//! planes(0) = mc   planes(1) = 1   planes(2) = mc/2 + 1 (C0…C180)
//! planes(3) = mc/2 + 1 (C270 … C360=C0 … C90)   planes(4) = mc/4 + 1 (C0…C90)
//! ```
//!
//! Line endings may be CRLF, LF or CR; a UTF-8 byte order mark is skipped. The header is read
//! line by line, because its text fields may hold anything; the table is a stream of numbers,
//! so files that put several numbers on a line read the same as files with one per line.
//!
//! Intensities are stored as written (cd/klm). [`crate::Distribution::from_eulumdat`] scales
//! them: candela = value × (total flux of the chosen lamp set) / 1000 × conversion factor. The
//! flux on the lamp-set line is the whole set's, so it is not multiplied by the number of lamps
//! again. A negative number of lamps marks absolute photometry (typically LED luminaires): the
//! flux is then the luminaire's own and there is no lamp flux to compare it with. Several lamp
//! sets are alternatives (the same luminaire with other lamps), never a sum.
//!
//! Like the IES parser, this one checks counts against the bytes left before it allocates, and
//! every error names line and column.

use crate::Error;
use crate::ies::{In, Warning, bom, line, line_col, number, scaled_fits, shorten, text};

/// The symmetry indicator Isym: which C-planes the file stores.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Symmetry {
    /// Isym 0: no symmetry, all `mc` planes stored.
    None,
    /// Isym 1: rotational symmetry about the vertical axis, one plane stored.
    Rotational,
    /// Isym 2: symmetric about the C0–C180 plane, C0 to C180 stored.
    C0C180,
    /// Isym 3: symmetric about the C90–C270 plane, C270 through C0 to C90 stored.
    C90C270,
    /// Isym 4: symmetric about both planes, C0 to C90 stored.
    Both,
}

impl Symmetry {
    /// The indicator as written in the file.
    pub fn isym(self) -> u8 {
        match self {
            Symmetry::None => 0,
            Symmetry::Rotational => 1,
            Symmetry::C0C180 => 2,
            Symmetry::C90C270 => 3,
            Symmetry::Both => 4,
        }
    }

    /// The symmetry of indicator `isym`, if it is one of 0–4.
    pub fn from_isym(isym: i64) -> Option<Symmetry> {
        Some(match isym {
            0 => Symmetry::None,
            1 => Symmetry::Rotational,
            2 => Symmetry::C0C180,
            3 => Symmetry::C90C270,
            4 => Symmetry::Both,
            _ => return None,
        })
    }

    /// How many C-planes of intensities a file with `mc` planes and this symmetry stores.
    pub fn stored_planes(self, mc: usize) -> usize {
        match self {
            Symmetry::None => mc,
            Symmetry::Rotational => 1,
            Symmetry::C0C180 | Symmetry::C90C270 => mc / 2 + 1,
            Symmetry::Both => mc / 4 + 1,
        }
    }

    /// In words, for messages and `gonio info`.
    pub fn describe(self) -> &'static str {
        match self {
            Symmetry::None => "none",
            Symmetry::Rotational => "rotational (about the vertical axis)",
            Symmetry::C0C180 => "about the C0–C180 plane",
            Symmetry::C90C270 => "about the C90–C270 plane",
            Symmetry::Both => "about the C0–C180 and C90–C270 planes",
        }
    }
}

/// One lamp set (lines 26a–26f): an alternative equipment of the luminaire.
#[derive(Debug, Clone, PartialEq)]
pub struct LampSet {
    /// Number of lamps as written; negative marks absolute photometry.
    pub count: i64,
    /// Type of lamps.
    pub lamp_type: String,
    /// Total luminous flux of the set in lumens (not per lamp).
    pub flux_lm: f64,
    /// Colour appearance or colour temperature, as written.
    pub colour: String,
    /// Colour rendering group or index, as written.
    pub colour_rendering: String,
    /// Wattage including ballast, W.
    pub watts: f64,
}

impl LampSet {
    /// True when the number of lamps is negative: the flux is the luminaire's (absolute
    /// photometry), not the lamps'.
    pub fn is_absolute(&self) -> bool {
        self.count < 0
    }
}

/// An EULUMDAT file as written: header, lamp sets, angles and intensities in cd/klm.
#[derive(Debug, Clone, PartialEq)]
pub struct EulumdatFile {
    /// Line 1: company identification, data bank, version.
    pub company: String,
    /// Line 2: type indicator Ityp (0 point source without symmetry, 1 rotationally symmetric
    /// point source, 2 linear luminaire, 3 point source with other symmetry).
    pub type_indicator: u8,
    /// Line 3: symmetry indicator Isym.
    pub symmetry: Symmetry,
    /// Line 4: number of C-planes Mc between 0° and 360°.
    pub mc: usize,
    /// Line 5: distance between C-planes Dc in degrees (0: not equidistant).
    pub dc: f64,
    /// Line 6: number of intensities Ng per C-plane.
    pub ng: usize,
    /// Line 7: distance between γ angles Dg in degrees (0: not equidistant).
    pub dg: f64,
    /// Line 8: measurement report number.
    pub report_number: String,
    /// Line 9: luminaire name.
    pub luminaire_name: String,
    /// Line 10: luminaire number.
    pub luminaire_number: String,
    /// Line 11: file name.
    pub file_name: String,
    /// Line 12: date and user.
    pub date_user: String,
    /// Lines 13–15: length (or diameter), width (0 for round) and height of the luminaire, mm.
    pub luminaire_mm: [f64; 3],
    /// Lines 16–17: length (or diameter) and width (0 for round) of the luminous area, mm.
    pub luminous_area_mm: [f64; 2],
    /// Lines 18–21: height of the luminous area at C0, C90, C180 and C270, mm.
    pub luminous_heights_mm: [f64; 4],
    /// Line 22: downward flux fraction DFF as stated, percent.
    pub dff_percent: f64,
    /// Line 23: light output ratio of the luminaire LORL as stated, percent.
    pub lorl_percent: f64,
    /// Line 24: conversion factor for the luminous intensities.
    pub conversion_factor: f64,
    /// Line 25: tilt of the luminaire during measurement, degrees.
    pub tilt_deg: f64,
    /// Lines 26–26f: the lamp sets, alternatives; the first is the default.
    pub lamp_sets: Vec<LampSet>,
    /// Line 27: direct ratios for room indices 0.6, 0.8, 1, 1.25, 1.5, 2, 2.5, 3, 4, 5.
    pub direct_ratios: [f64; 10],
    /// Line 28: the `mc` C-plane angles, degrees.
    pub c_angles: Vec<f64>,
    /// Line 29: the `ng` γ angles, degrees from the main axis (nadir).
    pub gamma_angles: Vec<f64>,
    /// Line 30: intensities in cd/klm, `ng` per stored plane, planes in file order
    /// (see [`Symmetry`]).
    pub intensities: Vec<f64>,
    /// Non-fatal oddities, in file order.
    pub warnings: Vec<Warning>,
}

/// The room indices the ten direct ratios are given for.
pub const ROOM_INDICES: [f64; 10] = [0.6, 0.8, 1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0];

/// The most C-planes the format allows (0.5° steps, closing plane included).
pub const MAX_C_PLANES: usize = 721;
/// The most γ angles the format allows (0.5° steps from 0° to 180°).
pub const MAX_GAMMA: usize = 361;

impl EulumdatFile {
    /// The angle of each stored plane in file order, degrees (Isym 3: C270 … C0 … C90).
    pub fn stored_plane_angles(&self) -> Vec<f64> {
        let mc = self.mc;
        let at = |k: usize| self.c_angles.get(k).copied().unwrap_or(0.0);
        match self.symmetry {
            Symmetry::Rotational => vec![at(0)],
            Symmetry::C90C270 if mc > 0 => (0..self.symmetry.stored_planes(mc))
                .map(|k| at((3 * mc / 4 + k) % mc))
                .collect(),
            s => (0..s.stored_planes(mc)).map(at).collect(),
        }
    }

    /// Intensity as written (cd/klm) at stored plane `plane`, γ index `g` (0 if out of range).
    pub fn intensity_at(&self, plane: usize, g: usize) -> f64 {
        if g >= self.ng {
            return 0.0;
        }
        self.intensities
            .get(plane * self.ng + g)
            .copied()
            .unwrap_or(0.0)
    }
}

/// Parse an EULUMDAT file.
///
/// Never panics, whatever the bytes; on failure the error names line and column.
pub fn parse(bytes: &[u8]) -> Result<EulumdatFile, Error> {
    Parser_::new(bytes).file()
}

// ---------------------------------------------------------------------------------------------
// Lexical rules
// ---------------------------------------------------------------------------------------------

/// Where a field starts: line, column and byte offset.
#[derive(Debug, Clone, Copy)]
struct At {
    line: usize,
    column: usize,
}

fn is_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\r' | b'\n' | 0x0b | 0x0c)
}

/// Why a token is not a real number.
enum Bad {
    NotNumber,
    NotFinite,
}

/// `real = [+-] digits [("." | ",") digits] [e [+-] digits]`: the whole token must be the
/// number. A comma is read as the decimal mark (German and French exports write `0,5`).
fn real(token: In) -> Result<f64, Bad> {
    let comma;
    let token = if token.contains(&b',') && !token.contains(&b'.') {
        comma = token
            .iter()
            .map(|&b| if b == b',' { b'.' } else { b })
            .collect::<Vec<u8>>();
        &comma[..]
    } else {
        token
    };
    match number(token) {
        Ok((b"", digits)) => {
            // `number` only accepts ASCII digits, signs, '.', 'e'.
            let s = std::str::from_utf8(digits).map_err(|_| Bad::NotNumber)?;
            let v: f64 = s.parse().map_err(|_| Bad::NotNumber)?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(Bad::NotFinite)
            }
        }
        _ => Err(Bad::NotNumber),
    }
}

/// A line's content without surrounding white space, and the column it starts at.
fn trimmed(raw: In) -> (In, usize) {
    let start = raw.iter().position(|&b| !is_space(b)).unwrap_or(raw.len());
    let end = raw
        .iter()
        .rposition(|&b| !is_space(b))
        .map_or(start, |e| e + 1);
    (&raw[start..end], start + 1)
}

// ---------------------------------------------------------------------------------------------
// The parser
// ---------------------------------------------------------------------------------------------

struct Parser_<'a> {
    src: &'a [u8],
    /// Byte offset of the next line.
    pos: usize,
    /// 1-based number of the next line.
    line: usize,
    warnings: Vec<Warning>,
}

impl<'a> Parser_<'a> {
    fn new(src: &'a [u8]) -> Self {
        let start = bom(src).map(|(r, _)| src.len() - r.len()).unwrap_or(0);
        Parser_ {
            src,
            pos: start,
            line: 1,
            warnings: Vec::new(),
        }
    }

    fn warn(&mut self, line: Option<usize>, message: impl Into<String>) {
        self.warnings.push(Warning {
            line,
            message: message.into(),
        });
    }

    fn end(&self) -> (usize, usize) {
        line_col(self.src, self.src.len())
    }

    /// The next line, without its ending, with its line number; an error naming `what` at
    /// the end of the file.
    fn next_line(&mut self, what: &str) -> Result<(In<'a>, usize), Error> {
        let rest = &self.src[self.pos..];
        if rest.is_empty() {
            let (line, column) = self.end();
            return Err(Error::UnexpectedEnd {
                line,
                column,
                what: what.to_owned(),
            });
        }
        let (after, raw) = line(rest).map_err(|_| {
            let (line, column) = self.end();
            Error::UnexpectedEnd {
                line,
                column,
                what: what.to_owned(),
            }
        })?;
        self.pos = self.src.len() - after.len();
        let n = self.line;
        self.line += 1;
        Ok((raw, n))
    }

    /// `text_line = (not CR/LF)* EOL`: trimmed, UTF-8 where valid and Latin-1 otherwise.
    fn text_line(&mut self, what: &str) -> Result<String, Error> {
        let (raw, _) = self.next_line(what)?;
        Ok(text(trimmed(raw).0))
    }

    /// `real_line = ws* real ws* EOL`
    fn real_line(&mut self, what: &str) -> Result<(f64, At), Error> {
        let (raw, line) = self.next_line(what)?;
        let (tok, column) = trimmed(raw);
        let at = At { line, column };
        match real(tok) {
            Ok(v) => Ok((v, at)),
            Err(Bad::NotFinite) => Err(Error::NotFinite {
                line,
                column,
                what: what.to_owned(),
                found: shorten(tok),
            }),
            Err(Bad::NotNumber) => Err(Error::ExpectedNumber {
                line,
                column,
                what: what.to_owned(),
                found: if tok.is_empty() {
                    "an empty line".into()
                } else {
                    shorten(tok)
                },
            }),
        }
    }

    /// `int_line = ws* integer ws* EOL` (`24.0` is accepted as 24; `24.5` is not).
    fn int_line(&mut self, what: &str) -> Result<(i64, At), Error> {
        let (v, at) = self.real_line(what)?;
        if v.fract() != 0.0 || v.abs() > 1e15 {
            return Err(Error::NotWholeNumber {
                line: at.line,
                column: at.column,
                what: what.to_owned(),
                value: v,
            });
        }
        Ok((v as i64, at))
    }

    /// A count on its own line that must lie in `1..=max`.
    fn count_line(&mut self, what: &str, max: usize) -> Result<(usize, At), Error> {
        let (v, at) = self.int_line(what)?;
        if v < 1 {
            return Err(Error::CountNotPositive {
                line: at.line,
                column: at.column,
                what: what.to_owned(),
                value: v as f64,
            });
        }
        if v as u64 > max as u64 {
            return Err(Error::LimitExceeded {
                line: at.line,
                column: at.column,
                what: what.to_owned(),
                value: v,
                max,
            });
        }
        Ok((v as usize, at))
    }

    /// Lines left from the cursor (a last line without an ending counts).
    fn lines_left(&self) -> usize {
        let rest = &self.src[self.pos..];
        let breaks = rest
            .iter()
            .enumerate()
            .filter(|&(i, &b)| b == b'\n' || (b == b'\r' && rest.get(i + 1) != Some(&b'\n')))
            .count();
        breaks + usize::from(!rest.is_empty() && !matches!(rest.last(), Some(b'\n' | b'\r')))
    }

    /// `lamp_set = lamps type flux colour colour_rendering watts`
    fn lamp_set(&mut self, k: usize) -> Result<LampSet, Error> {
        let (count, _) = self.int_line(&format!("the number of lamps of lamp set {k}"))?;
        let lamp_type = self.text_line(&format!("the lamp type of lamp set {k}"))?;
        let (flux_lm, at) = self.real_line(&format!("the total lamp flux of lamp set {k}"))?;
        if flux_lm < 0.0 {
            return Err(Error::NegativeFactor {
                line: at.line,
                column: at.column,
                what: format!("total lamp flux of lamp set {k}"),
                value: flux_lm,
            });
        }
        let colour = self.text_line(&format!("the colour temperature of lamp set {k}"))?;
        let colour_rendering = self.text_line(&format!("the colour rendering of lamp set {k}"))?;
        let (watts, _) = self.real_line(&format!("the wattage of lamp set {k}"))?;
        Ok(LampSet {
            count,
            lamp_type,
            flux_lm,
            colour,
            colour_rendering,
            watts,
        })
    }

    /// `lamp_sets = n lamp_set{n}`, checking that the file has the lines `n` sets need.
    fn lamp_sets(&mut self) -> Result<Vec<LampSet>, Error> {
        let (n, at) = self.int_line("the number of lamp sets")?;
        if n < 1 {
            return Err(Error::CountNotPositive {
                line: at.line,
                column: at.column,
                what: "the number of lamp sets (the intensities are per 1000 lm of a lamp set)"
                    .into(),
                value: n as f64,
            });
        }
        // Six lines per set, then ten direct ratios: a set count the file cannot hold is a
        // corrupt line, caught before reserving anything.
        let left = self.lines_left();
        if (n as u64).saturating_mul(6).saturating_add(10) > left as u64 {
            return Err(Error::LampSetsExceedLines {
                line: at.line,
                column: at.column,
                sets: n,
                lines_left: left,
            });
        }
        let mut sets = Vec::with_capacity(n as usize);
        for k in 1..=n as usize {
            sets.push(self.lamp_set(k)?);
        }
        Ok(sets)
    }

    /// `direct_ratios = real_line{10}`
    fn direct_ratios(&mut self) -> Result<[f64; 10], Error> {
        let mut dr = [0.0; 10];
        for (k, d) in dr.iter_mut().enumerate() {
            *d = self
                .real_line(&format!(
                    "the direct ratio for room index {}",
                    ROOM_INDICES[k]
                ))?
                .0;
        }
        Ok(dr)
    }

    /// `file = …` (see the module doc).
    fn file(mut self) -> Result<EulumdatFile, Error> {
        if self.src[self.pos..].iter().all(|b| b.is_ascii_whitespace()) {
            return Err(Error::Empty);
        }
        let company = self.text_line("the company identification (line 1)")?;
        let (ityp, ityp_at) = self.int_line("the type indicator Ityp")?;
        if !(0..=3).contains(&ityp) {
            return Err(Error::UnknownIndicator {
                line: ityp_at.line,
                column: ityp_at.column,
                what: "type indicator Ityp".into(),
                value: ityp,
                expected: "0 (point source, no symmetry), 1 (point source, rotationally symmetric), 2 (linear luminaire) or 3 (point source, other symmetry)".into(),
            });
        }
        let (isym, isym_at) = self.int_line("the symmetry indicator Isym")?;
        let Some(symmetry) = Symmetry::from_isym(isym) else {
            return Err(Error::UnknownIndicator {
                line: isym_at.line,
                column: isym_at.column,
                what: "symmetry indicator Isym".into(),
                value: isym,
                expected: "0 (none), 1 (rotational), 2 (about C0–C180), 3 (about C90–C270) or 4 (about both)".into(),
            });
        };
        let (mc, mc_at) = self.count_line("the number of C-planes Mc", MAX_C_PLANES)?;
        let required = match symmetry {
            Symmetry::C0C180 => 2,
            Symmetry::C90C270 | Symmetry::Both => 4,
            _ => 1,
        };
        if mc % required != 0 {
            return Err(Error::SymmetryMismatch {
                line: mc_at.line,
                column: mc_at.column,
                detail: format!(
                    "Isym {} stores {} of the Mc C-planes, so Mc must be a multiple of {required}, not {mc}",
                    symmetry.isym(),
                    if required == 2 {
                        "Mc/2 + 1"
                    } else {
                        "Mc/4 + 1 or Mc/2 + 1"
                    },
                ),
            });
        }
        let (dc, _) = self.real_line("the distance between C-planes Dc")?;
        let (ng, _) = self.count_line("the number of γ angles Ng", MAX_GAMMA)?;
        let (dg, _) = self.real_line("the distance between γ angles Dg")?;
        let report_number = self.text_line("the measurement report number (line 8)")?;
        let luminaire_name = self.text_line("the luminaire name (line 9)")?;
        let luminaire_number = self.text_line("the luminaire number (line 10)")?;
        let file_name = self.text_line("the file name (line 11)")?;
        let date_user = self.text_line("the date and user (line 12)")?;
        let mut dims = [0.0; 9];
        const DIMS: [&str; 9] = [
            "the luminaire length or diameter (mm)",
            "the luminaire width (mm)",
            "the luminaire height (mm)",
            "the luminous area length or diameter (mm)",
            "the luminous area width (mm)",
            "the luminous area height at C0 (mm)",
            "the luminous area height at C90 (mm)",
            "the luminous area height at C180 (mm)",
            "the luminous area height at C270 (mm)",
        ];
        for (d, what) in dims.iter_mut().zip(DIMS) {
            *d = self.real_line(what)?.0;
        }
        let (dff_percent, _) = self.real_line("the downward flux fraction DFF (%)")?;
        let (lorl_percent, _) = self.real_line("the light output ratio LORL (%)")?;
        let (mut conversion_factor, cf_at) =
            self.real_line("the conversion factor for luminous intensities")?;
        if conversion_factor <= 0.0 {
            self.warn(
                Some(cf_at.line),
                format!(
                    "the conversion factor for luminous intensities is {conversion_factor}; 1 is used"
                ),
            );
            conversion_factor = 1.0;
        }
        let (tilt_deg, _) = self.real_line("the tilt during measurement (°)")?;
        let lamp_sets = self.lamp_sets()?;
        let direct_ratios = self.direct_ratios()?;

        let mut table = Table::new(self.src, self.pos);
        let planes = symmetry.stored_planes(mc);
        let needed = (mc + ng + planes * ng) as u64;
        let bytes_left = table.bytes_left();
        let room = (bytes_left as u64).div_ceil(2);
        if needed > room {
            return Err(Error::CountTooLarge {
                line: mc_at.line,
                column: mc_at.column,
                what: format!(
                    "{mc} C-planes (Isym {}: {planes} stored) × {ng} γ angles",
                    symmetry.isym()
                ),
                needed,
                bytes_left,
                room,
            });
        }
        let c = table.angles(mc, "C angle", needed)?;
        check_angles(&table, &c, "C angles", "C angle", 360.0)?;
        check_symmetry(&table, symmetry, &c)?;
        let g = table.angles(ng, "γ angle", needed)?;
        check_angles(&table, &g, "γ angles", "γ angle", 180.0)?;
        let c_angles: Vec<f64> = c.iter().map(|n| n.0).collect();
        let gamma_angles: Vec<f64> = g.iter().map(|n| n.0).collect();
        self.spacing_warning(&c, dc, "Dc", "C-planes");
        self.spacing_warning(&g, dg, "Dg", "γ angles");

        let mut file = EulumdatFile {
            company,
            type_indicator: ityp as u8,
            symmetry,
            mc,
            dc,
            ng,
            dg,
            report_number,
            luminaire_name,
            luminaire_number,
            file_name,
            date_user,
            luminaire_mm: [dims[0], dims[1], dims[2]],
            luminous_area_mm: [dims[3], dims[4]],
            luminous_heights_mm: [dims[5], dims[6], dims[7], dims[8]],
            dff_percent,
            lorl_percent,
            conversion_factor,
            tilt_deg,
            lamp_sets,
            direct_ratios,
            c_angles,
            gamma_angles,
            intensities: Vec::new(),
            warnings: Vec::new(),
        };
        let plane_angles = file.stored_plane_angles();
        let mut intensities = Vec::with_capacity(planes * ng);
        let mut largest: Option<(f64, usize)> = None;
        for (p, &ca) in plane_angles.iter().enumerate() {
            for (k, &ga) in file.gamma_angles.iter().enumerate() {
                let what = || {
                    format!(
                        "intensity {} of {ng} in plane C{ca} (stored plane {} of {planes})",
                        k + 1,
                        p + 1
                    )
                };
                let (v, at) = table.next(&what, needed)?;
                if v < 0.0 {
                    let (line, column) = line_col(self.src, at);
                    return Err(Error::NegativeIntensity {
                        line,
                        column,
                        value: v,
                        c: ca,
                        gamma: ga,
                    });
                }
                if largest.is_none_or(|(l, _)| v > l) {
                    largest = Some((v, at));
                }
                intensities.push(v);
            }
        }
        file.intensities = intensities;
        // Every number was finite, but cd/klm × a lamp set's klm × the conversion factor need
        // not be: check the set that gives the largest candela values.
        if let (Some((v, at)), Some((k, set))) = (
            largest,
            file.lamp_sets
                .iter()
                .enumerate()
                .max_by(|a, b| a.1.flux_lm.total_cmp(&b.1.flux_lm)),
        ) {
            let factor = set.flux_lm / 1000.0 * file.conversion_factor;
            if !scaled_fits(v, factor) {
                let (line, column) = line_col(self.src, at);
                return Err(Error::IntensityTooLarge {
                    line,
                    column,
                    value: v,
                    factor,
                    what: format!("lamp set {}'s flux / 1000 × the conversion factor", k + 1),
                });
            }
        }
        self.trailer(&mut table, symmetry, mc, ng)?;
        file.warnings = self.warnings;
        Ok(file)
    }

    /// Dc or Dg stated but the listed angles not spaced so: the listed angles win.
    fn spacing_warning(&mut self, angles: &[(f64, usize)], step: f64, name: &str, what: &str) {
        if step <= 0.0 || angles.len() < 2 {
            return;
        }
        let first = angles[0].0;
        if let Some(k) = (1..angles.len())
            .find(|&k| (angles[k].0 - first - k as f64 * step).abs() > 1e-3 * step.max(1.0))
        {
            let (line, _) = line_col(self.src, angles[k].1);
            self.warn(
                Some(line),
                format!(
                    "{name} says {step}° between {what}, but angle {} is {}°; the angles as listed are used",
                    k + 1,
                    angles[k].0
                ),
            );
        }
    }

    /// `ws*` after the intensities. More numbers mean the counts or Isym do not describe the
    /// table: an error. Other text is ignored with a warning.
    fn trailer(
        &mut self,
        table: &mut Table,
        symmetry: Symmetry,
        mc: usize,
        ng: usize,
    ) -> Result<(), Error> {
        table.skip_space();
        let at = table.pos;
        let rest = &self.src[at..];
        let meaningful = |b: &u8| !is_space(*b) && *b != 0x1a && *b != 0;
        if !rest.iter().any(meaningful) {
            return Ok(());
        }
        let first = &rest[..rest.iter().position(|&b| is_space(b)).unwrap_or(rest.len())];
        let (line, column) = line_col(self.src, at);
        if real(first).is_ok() {
            let extra = rest
                .split(|&b| is_space(b))
                .filter(|t| !t.is_empty())
                .count();
            return Err(Error::ExtraValues {
                line,
                column,
                extra,
                detail: format!(
                    "Isym {} with Mc = {mc} and Ng = {ng} stores {} planes × {ng} intensities",
                    symmetry.isym(),
                    symmetry.stored_planes(mc)
                ),
            });
        }
        self.warn(
            Some(line),
            format!(
                "column {column}: text after the last intensity (`{}`) was ignored",
                shorten(first)
            ),
        );
        Ok(())
    }
}

/// The number stream of the table (angles and intensities), white space between numbers.
struct Table<'a> {
    src: &'a [u8],
    pos: usize,
    read: u64,
}

impl<'a> Table<'a> {
    fn new(src: &'a [u8], pos: usize) -> Self {
        Table { src, pos, read: 0 }
    }

    fn skip_space(&mut self) {
        while self.pos < self.src.len() && is_space(self.src[self.pos]) {
            self.pos += 1;
        }
    }

    fn bytes_left(&mut self) -> usize {
        self.skip_space();
        self.src.len() - self.pos
    }

    /// The next number and its offset; the end of the file is [`Error::TableTruncated`].
    fn next(&mut self, what: &dyn Fn() -> String, expected: u64) -> Result<(f64, usize), Error> {
        self.skip_space();
        let at = self.pos;
        let rest = &self.src[at..];
        if rest.is_empty() {
            let (line, column) = line_col(self.src, at);
            return Err(Error::TableTruncated {
                line,
                column,
                expected,
                found: self.read,
                detail: what(),
            });
        }
        let len = rest.iter().position(|&b| is_space(b)).unwrap_or(rest.len());
        let tok = &rest[..len];
        match real(tok) {
            Ok(v) => {
                self.pos += len;
                self.read += 1;
                Ok((v, at))
            }
            Err(bad) => {
                let (line, column) = line_col(self.src, at);
                Err(match bad {
                    Bad::NotFinite => Error::NotFinite {
                        line,
                        column,
                        what: what(),
                        found: shorten(tok),
                    },
                    Bad::NotNumber => Error::ExpectedNumber {
                        line,
                        column,
                        what: what(),
                        found: shorten(tok),
                    },
                })
            }
        }
    }

    /// `n` angles with their offsets.
    fn angles(&mut self, n: usize, what: &str, expected: u64) -> Result<Vec<(f64, usize)>, Error> {
        let mut out = Vec::with_capacity(n);
        for k in 0..n {
            out.push(self.next(&|| format!("{what} {} of {n}", k + 1), expected)?);
        }
        Ok(out)
    }

    fn lc(&self, at: usize) -> (usize, usize) {
        line_col(self.src, at)
    }
}

/// Angles ascending and within 0..=`max` degrees.
fn check_angles(
    t: &Table,
    a: &[(f64, usize)],
    what: &str,
    one: &str,
    max: f64,
) -> Result<(), Error> {
    for (k, &(v, at)) in a.iter().enumerate() {
        if !(0.0..=max).contains(&v) {
            let (line, column) = t.lc(at);
            return Err(Error::AngleOutOfRange {
                line,
                column,
                what: one.to_owned(),
                value: v,
                min: 0.0,
                max,
                kind: 'C',
            });
        }
        if k > 0 && v <= a[k - 1].0 {
            let (line, column) = t.lc(at);
            return Err(Error::NotAscending {
                line,
                column,
                what: what.to_owned(),
                index: k + 1,
                value: v,
                previous: a[k - 1].0,
            });
        }
    }
    Ok(())
}

/// The planes a symmetric file stores must end on its planes of symmetry: C0 first, and
/// C180 at Mc/2 (Isym 2), C90 at Mc/4 (Isym 3 and 4), C270 at 3·Mc/4 (Isym 3).
fn check_symmetry(t: &Table, symmetry: Symmetry, c: &[(f64, usize)]) -> Result<(), Error> {
    let mc = c.len();
    let mut want: Vec<(usize, f64)> = Vec::new();
    match symmetry {
        Symmetry::None | Symmetry::Rotational => return Ok(()),
        Symmetry::C0C180 => want.extend([(0, 0.0), (mc / 2, 180.0)]),
        Symmetry::Both => want.extend([(0, 0.0), (mc / 4, 90.0)]),
        Symmetry::C90C270 => want.extend([(0, 0.0), (mc / 4, 90.0), (3 * mc / 4, 270.0)]),
    }
    for (k, angle) in want {
        let Some(&(v, at)) = c.get(k) else { continue };
        if (v - angle).abs() > 1e-6 {
            let (line, column) = t.lc(at);
            return Err(Error::SymmetryMismatch {
                line,
                column,
                detail: format!(
                    "Isym {} needs C angle {} of {mc} to be {angle}°, but it is {v}°",
                    symmetry.isym(),
                    k + 1
                ),
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn real_rule_takes_points_and_commas() {
        for (s, v) in [
            ("1.5", 1.5),
            ("0,68625", 0.68625),
            ("-2", -2.0),
            ("1e3", 1000.0),
        ] {
            assert_eq!(real(s.as_bytes()).ok(), Some(v), "{s}");
        }
        assert!(real(b"1,5,5").is_err());
        assert!(real(b"12abc").is_err());
        assert!(real(b"").is_err());
        assert!(matches!(real(b"1e999"), Err(Bad::NotFinite)));
    }

    #[test]
    fn trimmed_gives_the_column() {
        assert_eq!(trimmed(b"  24 \r"), (&b"24"[..], 3));
        assert_eq!(trimmed(b""), (&b""[..], 1));
    }

    #[test]
    fn stored_planes_follow_isym() {
        assert_eq!(Symmetry::None.stored_planes(24), 24);
        assert_eq!(Symmetry::Rotational.stored_planes(24), 1);
        assert_eq!(Symmetry::C0C180.stored_planes(24), 13);
        assert_eq!(Symmetry::C90C270.stored_planes(24), 13);
        assert_eq!(Symmetry::Both.stored_planes(24), 7);
    }
}
