//! The lamp rules: `lamp_sets` (lines 26–26f, six lines a set, alternatives never summed) and
//! `direct_ratios` (line 27, ten room indices).

use super::{LampSet, Parser_, ROOM_INDICES};
use crate::Error;

impl Parser_<'_> {
    /// `lamp_set = lamps type flux colour colour_rendering watts`
    pub(super) fn lamp_set(&mut self, k: usize) -> Result<LampSet, Error> {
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
    pub(super) fn lamp_sets(&mut self) -> Result<Vec<LampSet>, Error> {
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
    pub(super) fn direct_ratios(&mut self) -> Result<[f64; 10], Error> {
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
}
