//! The photometric data sheet of one luminaire, from an IES LM-63 or EULUMDAT file: the page a
//! designer reads before choosing it (`gonio report`).
//!
//! [`Datasheet::new`] reads the bytes (either format, told apart by content) and computes every
//! block; [`Datasheet::to_json`], [`html::page`], [`pdf::sheet`] and [`plot::figures_svg`] write it
//! out (the page and the PDF from the same [`doc`] blocks). Each
//! block is its own module and says which standard it follows and which of the file's data it
//! used ([`Block`]):
//!
//! - [`header`]: luminaire, manufacturer, lamps, lumens, watts, efficacy, LOR, symmetry, test;
//! - [`plot`]: the polar diagram (gonio-ldt's) and a linear candela plot of the main planes;
//! - [`candela`]: the candela table at the file's own angles;
//! - [`zonal`]: the zonal lumen summary (IES LM-57 / Handbook zones);
//! - [`cu`]: coefficients of utilisation by the IES zonal-cavity method (LM-57 formulas);
//! - [`spacing`]: the spacing criterion in the 0–180, 90–270 planes and the diagonal;
//! - [`luminance`]: luminance at 45°–85° in the stated planes, from the stated luminous area;
//! - [`ugr`]: the UGR table by the CIE 117 formula and the CIE 190 tabular layout;
//! - [`cone`]: the illuminance cone of a spot or downlight.
//!
//! The room methods (zonal lumens, CU, spacing, UGR) assume a type C luminaire aimed down; for
//! type A/B (floodlight, automotive) photometry those blocks say so instead of inventing a
//! nadir. Nothing here touches files or panics on input.

pub mod candela;
pub mod cone;
pub mod cu;
pub mod doc;
mod error;
pub mod header;
pub mod html;
pub mod luminance;
pub mod pdf;
pub mod plot;
pub mod spacing;
pub mod ugr;
pub mod zonal;

pub use error::Error;

use gonio_photometry::{Distribution, PhotometricType, Photometry, Summary};
use serde::Serialize;

/// One block of the sheet: the standard it follows, the data it used, and its values, or in
/// words why it does not apply to this file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Block<T> {
    /// The standard or method followed.
    pub standard: &'static str,
    /// Which of the file's data the block used.
    pub uses: &'static str,
    /// The values; `None` when the block does not apply.
    pub values: Option<T>,
    /// Why the block does not apply (`None` when it does).
    pub not_applicable: Option<String>,
}

impl<T> Block<T> {
    /// A block with values.
    pub fn new(standard: &'static str, uses: &'static str, values: T) -> Block<T> {
        Block {
            standard,
            uses,
            values: Some(values),
            not_applicable: None,
        }
    }

    /// A block that does not apply, and why.
    pub fn not_applicable(standard: &'static str, uses: &'static str, why: String) -> Block<T> {
        Block {
            standard,
            uses,
            values: None,
            not_applicable: Some(why),
        }
    }
}

/// The luminous opening as the file states it, metres. Length runs along the C0–C180 axis and
/// width along C90–C270 (LM-63; EULUMDAT lines 16–17 read the same way here).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Opening {
    /// Along C0–C180 (the diameter when round).
    pub length_m: f64,
    /// Along C90–C270.
    pub width_m: f64,
    /// Height of the luminous sides seen from C0/C180 (mean of the two), metres.
    pub height_c0_m: f64,
    /// Height of the luminous sides seen from C90/C270, metres.
    pub height_c90_m: f64,
    /// A round opening (diameter `length_m`).
    pub round: bool,
}

impl Opening {
    /// The area of the opening seen from below, m².
    pub fn bottom_m2(&self) -> f64 {
        if self.round {
            std::f64::consts::PI * self.length_m * self.length_m / 4.0
        } else {
            self.length_m * self.width_m
        }
    }

    /// The projected luminous area seen from direction (γ, C) (radians, type C frame), m²:
    /// the bottom × cos γ (below the horizontal only) plus the sides × sin γ. From C0 one sees
    /// the end face (width × height), from C90 the long face (length × height).
    pub fn projected_m2(&self, gamma: f64, c: f64) -> f64 {
        let bottom = self.bottom_m2() * gamma.cos().max(0.0);
        let side = if self.round {
            self.length_m * 0.5 * (self.height_c0_m + self.height_c90_m)
        } else {
            self.width_m * self.height_c0_m * c.cos().abs()
                + self.length_m * self.height_c90_m * c.sin().abs()
        };
        bottom + side * gamma.sin().abs()
    }

    /// Whether the file states any luminous area.
    pub fn is_stated(&self) -> bool {
        self.bottom_m2() > 0.0 || self.projected_m2(std::f64::consts::FRAC_PI_2, 0.0) > 0.0
    }
}

/// What every block reads: the distribution, the flux figures and the opening.
#[derive(Debug, Clone)]
pub struct Luminaire {
    /// Intensity over the sphere, factors applied.
    pub distribution: Distribution,
    /// The designer's numbers (flux, LOR, beam angles…).
    pub summary: Summary,
    /// The luminous opening.
    pub opening: Opening,
}

impl Luminaire {
    /// The luminaire of a parsed file with lamp set `lamp_set` (0-based).
    pub fn new(p: &Photometry, lamp_set: usize) -> Result<Luminaire, Error> {
        let distribution = p.distribution_with(lamp_set)?;
        let summary = p.summary(lamp_set)?;
        let opening = match p {
            Photometry::Ies(f) => {
                // LM-63-2002: a negative dimension means a round opening, its diameter the
                // larger of the two (files write it in either field).
                let round = f.width_m < 0.0 || f.length_m < 0.0;
                let d = f.width_m.abs().max(f.length_m.abs());
                Opening {
                    length_m: if round { d } else { f.length_m },
                    width_m: if round { d } else { f.width_m },
                    height_c0_m: f.height_m.abs(),
                    height_c90_m: f.height_m.abs(),
                    round,
                }
            }
            Photometry::Eulumdat(f) => {
                let h = f.luminous_heights_mm;
                let round = f.luminous_area_mm[1] == 0.0;
                let length_m = f.luminous_area_mm[0] / 1000.0;
                Opening {
                    length_m,
                    width_m: if round {
                        length_m
                    } else {
                        f.luminous_area_mm[1] / 1000.0
                    },
                    height_c0_m: 0.5 * (h[0] + h[2]) / 1000.0,
                    height_c90_m: 0.5 * (h[1] + h[3]) / 1000.0,
                    round,
                }
            }
        };
        Ok(Luminaire {
            distribution,
            summary,
            opening,
        })
    }

    /// The flux the room methods divide by: the rated lamp lumens, or the luminaire's own flux
    /// for absolute photometry (LOR 1).
    pub fn reference_lumens(&self) -> f64 {
        self.summary
            .lamp_lumens
            .filter(|&l| l > 0.0)
            .unwrap_or(self.summary.total_flux_lm)
    }

    /// Why a method that needs a downward-aimed type C luminaire does not apply, if it does not.
    pub fn not_type_c(&self) -> Option<String> {
        match self.distribution.photometric_type() {
            PhotometricType::C => None,
            t => Some(format!(
                "type {} photometry has no nadir: the room methods need a type C luminaire aimed down",
                t.letter()
            )),
        }
    }

    /// Why a method that rates the luminous area (luminance, glare) does not apply: not type C
    /// ([`Self::not_type_c`]), or `no_area` when the file states no luminous area.
    pub fn not_type_c_with_area(&self, no_area: &str) -> Option<String> {
        self.not_type_c()
            .or_else(|| (!self.opening.is_stated()).then(|| no_area.to_owned()))
    }
}

/// The whole data sheet.
#[derive(Debug, Clone, Serialize)]
pub struct Datasheet {
    /// Who, what, which file.
    pub header: header::Header,
    /// The candela table at the file's own angles.
    pub candela: Block<candela::CandelaTable>,
    /// Zonal lumen summary.
    pub zonal_lumens: Block<zonal::ZonalSummary>,
    /// Coefficients of utilisation.
    pub coefficients_of_utilisation: Block<cu::CuTable>,
    /// Spacing criterion.
    pub spacing_criterion: Block<spacing::SpacingCriterion>,
    /// Luminance table.
    pub luminance: Block<luminance::LuminanceTable>,
    /// UGR table.
    pub ugr: Block<ugr::UgrTable>,
    /// Illuminance cone.
    pub illuminance_cone: Block<cone::Cone>,
    /// The two figures, SVG, not in the JSON.
    #[serde(skip)]
    pub figures: plot::Figures,
}

impl Datasheet {
    /// Read `bytes` (IES or EULUMDAT) named `file_name` (shown in the header) and compute the
    /// sheet with lamp set `lamp_set` (0-based; an IES file has only 0).
    pub fn new(bytes: &[u8], file_name: &str, lamp_set: usize) -> Result<Datasheet, Error> {
        let p = gonio_photometry::read(bytes)?;
        Datasheet::from_photometry(&p, file_name, lamp_set)
    }

    /// The sheet of a parsed file.
    pub fn from_photometry(
        p: &Photometry,
        file_name: &str,
        lamp_set: usize,
    ) -> Result<Datasheet, Error> {
        let lum = Luminaire::new(p, lamp_set)?;
        Ok(Datasheet {
            header: header::Header::new(p, &lum, file_name, lamp_set),
            candela: candela::block(p, lamp_set),
            zonal_lumens: zonal::block(&lum),
            coefficients_of_utilisation: cu::block(&lum),
            spacing_criterion: spacing::block(&lum),
            luminance: luminance::block(p, &lum),
            ugr: ugr::block(&lum),
            illuminance_cone: cone::block(&lum),
            figures: plot::Figures::new(&lum, file_name),
        })
    }

    /// Every number as one pretty JSON document, ending in a newline.
    pub fn to_json(&self) -> Result<String, Error> {
        let mut s = serde_json::to_string_pretty(self).map_err(Error::Json)?;
        s.push('\n');
        Ok(s)
    }
}
