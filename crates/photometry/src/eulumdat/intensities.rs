//! The table rules: the number stream of lines 28–30 (C angles, γ angles, intensities, white
//! space of any kind between), the checks on the angles, and `ws*` after the last intensity.

use super::lexical::{Bad, is_space, real};
use super::{EulumdatFile, Parser_, Symmetry};
use crate::Error;
use crate::ies::{line_col, scaled_fits, shorten};

impl Parser_<'_> {
    /// `real{planes(isym) · ng}`: the intensities in file order, none negative, and the largest
    /// still finite once scaled by the brightest lamp set's flux and the conversion factor.
    pub(super) fn intensities(
        &self,
        table: &mut Table,
        file: &EulumdatFile,
        needed: u64,
    ) -> Result<Vec<f64>, Error> {
        let (planes, ng) = (file.symmetry.stored_planes(file.mc), file.ng);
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
        Ok(intensities)
    }

    /// Dc or Dg stated but the listed angles not spaced so: the listed angles win.
    pub(super) fn spacing_warning(
        &mut self,
        angles: &[(f64, usize)],
        step: f64,
        name: &str,
        what: &str,
    ) {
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
    pub(super) fn trailer(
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
pub(super) struct Table<'a> {
    src: &'a [u8],
    pos: usize,
    read: u64,
}

impl<'a> Table<'a> {
    pub(super) fn new(src: &'a [u8], pos: usize) -> Self {
        Table { src, pos, read: 0 }
    }

    pub(super) fn skip_space(&mut self) {
        while self.pos < self.src.len() && is_space(self.src[self.pos]) {
            self.pos += 1;
        }
    }

    pub(super) fn bytes_left(&mut self) -> usize {
        self.skip_space();
        self.src.len() - self.pos
    }

    /// The next number and its offset; the end of the file is [`Error::TableTruncated`].
    pub(super) fn next(
        &mut self,
        what: &dyn Fn() -> String,
        expected: u64,
    ) -> Result<(f64, usize), Error> {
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
    pub(super) fn angles(
        &mut self,
        n: usize,
        what: &str,
        expected: u64,
    ) -> Result<Vec<(f64, usize)>, Error> {
        let mut out = Vec::with_capacity(n);
        for k in 0..n {
            out.push(self.next(&|| format!("{what} {} of {n}", k + 1), expected)?);
        }
        Ok(out)
    }

    pub(super) fn lc(&self, at: usize) -> (usize, usize) {
        line_col(self.src, at)
    }
}

/// Angles ascending and within 0..=`max` degrees.
pub(super) fn check_angles(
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
pub(super) fn check_symmetry(
    t: &Table,
    symmetry: Symmetry,
    c: &[(f64, usize)],
) -> Result<(), Error> {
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
