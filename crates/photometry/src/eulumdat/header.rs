//! The header rules: lines 1–25 of the file, one field per line in a fixed order (company,
//! Ityp, Isym, Mc, Dc, Ng, Dg, the five text lines, the nine dimensions, DFF, LORL, the
//! conversion factor and the tilt), with the indicators and counts checked as they are read.

use super::lexical::At;
use super::{MAX_C_PLANES, MAX_GAMMA, Parser_, Symmetry};
use crate::Error;

/// Lines 1–25 as read, before the lamp sets.
pub(super) struct Header {
    pub(super) company: String,
    pub(super) ityp: i64,
    pub(super) symmetry: Symmetry,
    pub(super) mc: usize,
    /// Where Mc stands: the table's size errors point there.
    pub(super) mc_at: At,
    pub(super) dc: f64,
    pub(super) ng: usize,
    pub(super) dg: f64,
    pub(super) report_number: String,
    pub(super) luminaire_name: String,
    pub(super) luminaire_number: String,
    pub(super) file_name: String,
    pub(super) date_user: String,
    /// Lines 13–21 in order.
    pub(super) dims: [f64; 9],
    pub(super) dff_percent: f64,
    pub(super) lorl_percent: f64,
    pub(super) conversion_factor: f64,
    pub(super) tilt_deg: f64,
}

impl Parser_<'_> {
    /// `company[1] ityp[2] isym[3] mc[4] dc[5] ng[6] dg[7] report[8] luminaire_name[9]
    /// luminaire_number[10] file_name[11] date_user[12] dimensions[13–21] dff[22] lorl[23]
    /// conversion[24] tilt[25]`
    pub(super) fn header(&mut self) -> Result<Header, Error> {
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
        Ok(Header {
            company,
            ityp,
            symmetry,
            mc,
            mc_at,
            dc,
            ng,
            dg,
            report_number,
            luminaire_name,
            luminaire_number,
            file_name,
            date_user,
            dims,
            dff_percent,
            lorl_percent,
            conversion_factor,
            tilt_deg,
        })
    }
}
