//! The luminance table of EU data sheets: the average luminance L = I(γ, C) / A(γ, C) in cd/m²
//! at γ = 45°, 50°, …, 85° in each stated plane C that is a multiple of 45°, where A is the
//! luminous area the file states projected towards the viewer (see [`crate::Opening`]).

use crate::{Block, Luminaire};
use gonio_photometry::Photometry;
use serde::Serialize;

/// Elevation angles γ of the table, degrees from nadir.
pub const GAMMAS: [f64; 9] = [45.0, 50.0, 55.0, 60.0, 65.0, 70.0, 75.0, 80.0, 85.0];

/// The table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LuminanceTable {
    /// γ of the rows, degrees.
    pub gamma_deg: Vec<f64>,
    /// C of the columns, degrees.
    pub c_planes_deg: Vec<f64>,
    /// cd/m², one row per γ, one value per plane.
    pub cd_per_m2: Vec<Vec<f64>>,
}

/// The planes the file states (its own horizontal angles, mod 360°) that are multiples of 45°;
/// C0 when none is.
pub fn stated_planes(p: &Photometry) -> Vec<f64> {
    let stated: Vec<f64> = match p {
        Photometry::Ies(f) => f.horizontal_angles.clone(),
        Photometry::Eulumdat(f) => f.stored_plane_angles(),
    };
    let mut planes: Vec<f64> = (0..8)
        .map(|k| 45.0 * f64::from(k))
        .filter(|c| {
            stated
                .iter()
                .any(|a| (a.rem_euclid(360.0) - c).abs() < 1e-6)
        })
        .collect();
    if planes.is_empty() {
        planes.push(0.0);
    }
    planes
}

const STANDARD: &str =
    "average luminance I / projected luminous area (EN 13032-2 / CIE 121 data-sheet table)";
const USES: &str =
    "the candela distribution and the luminous area (length, width, heights) the file states";

/// The block: type C with a stated luminous area.
pub fn block(p: &Photometry, lum: &Luminaire) -> Block<LuminanceTable> {
    if let Some(why) =
        lum.not_type_c_with_area("the file states no luminous area (all dimensions 0)")
    {
        return Block::not_applicable(STANDARD, USES, why);
    }
    let planes = stated_planes(p);
    let rows = GAMMAS
        .iter()
        .map(|&g| {
            planes
                .iter()
                .map(|&c| {
                    let (g, c) = (g.to_radians(), c.to_radians());
                    let a = lum.opening.projected_m2(g, c);
                    if a > 0.0 {
                        lum.distribution.intensity(g, c) / a
                    } else {
                        0.0
                    }
                })
                .collect()
        })
        .collect();
    Block::new(
        STANDARD,
        USES,
        LuminanceTable {
            gamma_deg: GAMMAS.to_vec(),
            c_planes_deg: planes,
            cd_per_m2: rows,
        },
    )
}
