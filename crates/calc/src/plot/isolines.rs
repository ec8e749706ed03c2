//! Isolux lines and filled false-colour regions of a grid, by marching squares (the `contour`
//! crate), in the grid's own coordinates: metres along `u` and `v` from its origin.
//!
//! The values sit at cell centres, half a cell in from the rectangle's edges. So that lines and
//! regions reach the edges, the values are padded with one ring that repeats the outermost
//! row and column (the field is taken as constant from the last point to the edge, the same
//! clamped bilinear field the PNG shows), and the crate's coordinates are mapped back to the
//! rectangle piecewise linearly: padded sample k of n + 2 along an axis lies at the edge for
//! k = 0 and k = n + 1, and at the point's own cell centre (k − ½)/n otherwise. Marching squares
//! interpolates linearly along each cell edge, which this map keeps exactly.
//!
//! The crate closes every ring along the outside of its grid (values outside count as below
//! every level); those stretches are not isolux lines and are cut away, which leaves open
//! lines ending on the rectangle's edge and closed rings inside it.

use contour::ContourBuilder;

use crate::error::Error;
use crate::grid::Grid;

/// One isolux level's lines.
#[derive(Debug, Clone, PartialEq)]
pub struct Isoline {
    /// The illuminance along the lines, lux.
    pub level: f64,
    /// Polylines in metres along `u` and `v` from the grid's origin; a closed ring repeats its
    /// first point at the end.
    pub lines: Vec<Vec<[f64; 2]>>,
}

/// Round isolux levels for values from `min` to `max`: every multiple of a 1, 2, 2.5 or 5 × 10ⁿ
/// step strictly between them, the step chosen so that three to five steps span the range (as
/// the polar diagram's rings are chosen). None for a range that is empty, flat or not finite.
pub fn isoline_levels(min: f64, max: f64) -> Vec<f64> {
    let Some(step) = isoline_step(min, max) else {
        return Vec::new();
    };
    let first = (min / step).floor() as i64 + 1;
    (first..)
        .map(|k| k as f64 * step)
        .take_while(|&l| l < max)
        .filter(|&l| l > min)
        .take(64)
        .collect()
}

/// The step between the levels of [`isoline_levels`]; `None` where there are none.
pub fn isoline_step(min: f64, max: f64) -> Option<f64> {
    let range = max - min;
    if !(min.is_finite() && max.is_finite()) || range <= 1e-9 * max.abs().max(1e-12) {
        return None;
    }
    Some(gonio_canvas::nice_step(range))
}

/// The decimals a multiple of `step` needs to be written exactly (at most 6).
pub fn decimals_for(step: f64) -> usize {
    (0..=6)
        .find(|&d| {
            let x = step * 10f64.powi(d as i32);
            (x - x.round()).abs() < 1e-6 * x.max(1.0)
        })
        .unwrap_or(6)
}

/// The values padded with a repeated outer ring: (nx + 2) × (ny + 2), row by row.
fn padded(grid: &Grid, lux: &[f64]) -> Vec<f64> {
    let (nx, ny) = (grid.nx, grid.ny);
    let mut out = Vec::with_capacity((nx + 2) * (ny + 2));
    for j in 0..ny + 2 {
        let jj = j.saturating_sub(1).min(ny - 1);
        for i in 0..nx + 2 {
            let ii = i.saturating_sub(1).min(nx - 1);
            out.push(lux[jj * nx + ii]);
        }
    }
    out
}

/// Maps a crate coordinate along an axis of `n` cells (padded sample k at k + ½) to the
/// fraction of the side, 0 to 1.
fn to_fraction(x: f64, n: usize) -> f64 {
    let n = n as f64;
    if x <= 0.5 {
        0.0
    } else if x <= 1.5 {
        (x - 0.5) * 0.5 / n
    } else if x <= n + 0.5 {
        (x - 1.0) / n
    } else if x <= n + 1.5 {
        (n - 0.5 + (x - n - 0.5) * 0.5) / n
    } else {
        1.0
    }
}

/// Checks what marching squares needs: as many finite values as points.
fn check(grid: &Grid, lux: &[f64]) -> Result<(), Error> {
    if grid.nx == 0 || grid.ny == 0 || lux.len() != grid.nx * grid.ny {
        return Err(Error::Plot {
            grid: grid.name.clone(),
            message: format!(
                "{} values for a grid of {} × {} points",
                lux.len(),
                grid.nx,
                grid.ny
            ),
            source: None,
        });
    }
    if let Some(bad) = lux.iter().find(|v| !v.is_finite()) {
        return Err(Error::Plot {
            grid: grid.name.clone(),
            message: format!("the value {bad} is not finite"),
            source: None,
        });
    }
    Ok(())
}

fn contour_error(grid: &Grid, e: contour::Error) -> Error {
    Error::Plot {
        grid: grid.name.clone(),
        message: format!("marching squares failed: {e:?}"),
        source: None,
    }
}

/// The values of a grid ready for marching squares: padded, with the builder over them and
/// the way back from the builder's units to metres along `u` and `v`.
struct Field {
    values: Vec<f64>,
    builder: ContourBuilder,
    nx: usize,
    ny: usize,
    /// Sides of the rectangle, metres.
    lu: f64,
    lv: f64,
}

impl Field {
    fn new(grid: &Grid, lux: &[f64]) -> Result<Field, Error> {
        check(grid, lux)?;
        let (lu, lv) = super::sides(grid);
        Ok(Field {
            values: padded(grid, lux),
            builder: ContourBuilder::new(grid.nx + 2, grid.ny + 2, true),
            nx: grid.nx,
            ny: grid.ny,
            lu,
            lv,
        })
    }

    /// A point in the builder's units, in metres along `u` and `v`.
    fn metres(&self, x: f64, y: f64) -> [f64; 2] {
        [
            self.lu * to_fraction(x, self.nx),
            self.lv * to_fraction(y, self.ny),
        ]
    }
}

/// The isolux lines of `lux` (one value per point of `grid`, as [`Grid::points`] orders them)
/// at each of `levels`, in metres along `u` and `v`.
pub fn isolines(grid: &Grid, lux: &[f64], levels: &[f64]) -> Result<Vec<Isoline>, Error> {
    let field = Field::new(grid, lux)?;
    let lines = field
        .builder
        .lines(&field.values, levels)
        .map_err(|e| contour_error(grid, e))?;
    let (dx, dy) = ((grid.nx + 2) as f64, (grid.ny + 2) as f64);
    // The crate's closing stretches run along its outer boundary (0 or dx, 0 or dy); real
    // crossings lie at least half a unit inside it.
    let outside = |x: f64, y: f64| x < 0.25 || x > dx - 0.25 || y < 0.25 || y > dy - 0.25;
    let map = |x: f64, y: f64| field.metres(x, y);
    Ok(lines
        .into_iter()
        .map(|line| {
            let level = line.threshold();
            let mut out = Vec::new();
            for ring in line.geometry().0.iter() {
                let pts: Vec<(f64, f64)> = ring.0.iter().map(|c| (c.x, c.y)).collect();
                for run in inside_runs(&pts, |p| outside(p.0, p.1)) {
                    if run.len() >= 2 {
                        out.push(run.iter().map(|p| map(p.0, p.1)).collect());
                    }
                }
            }
            Isoline { level, lines: out }
        })
        .collect())
}

/// The runs of consecutive points of a closed `ring` (first point repeated at the end) that are
/// not `outside`; a ring with no outside point comes back whole.
fn inside_runs(ring: &[(f64, f64)], outside: impl Fn(&(f64, f64)) -> bool) -> Vec<Vec<(f64, f64)>> {
    let Some(cut) = ring.iter().position(&outside) else {
        return vec![ring.to_vec()];
    };
    // Walk once round the ring starting at an outside point, so no run wraps round the end.
    let n = ring.len().saturating_sub(1).max(1);
    let mut runs = Vec::new();
    let mut run: Vec<(f64, f64)> = Vec::new();
    for k in 0..=n {
        let p = ring[(cut + k) % n];
        if outside(&p) {
            if !run.is_empty() {
                runs.push(std::mem::take(&mut run));
            }
        } else {
            run.push(p);
        }
    }
    if !run.is_empty() {
        runs.push(run);
    }
    runs
}

/// Where the values are at least `threshold`, for each threshold: rings in metres along `u`
/// and `v` (outer boundaries and holes together: filled with the even-odd rule, they cover
/// exactly that region, reaching the rectangle's edges).
pub fn regions_at_least(
    grid: &Grid,
    lux: &[f64],
    thresholds: &[f64],
) -> Result<Vec<Vec<Vec<[f64; 2]>>>, Error> {
    let field = Field::new(grid, lux)?;
    let contours = field
        .builder
        .contours(&field.values, thresholds)
        .map_err(|e| contour_error(grid, e))?;
    let map = |x: f64, y: f64| field.metres(x, y);
    Ok(contours
        .iter()
        .map(|c| {
            c.geometry()
                .0
                .iter()
                .flat_map(|poly| std::iter::once(poly.exterior()).chain(poly.interiors()))
                .map(|ring| ring.0.iter().map(|p| map(p.x, p.y)).collect())
                .collect()
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn levels_are_round_and_strictly_inside() {
        assert_eq!(
            isoline_levels(616.0, 1077.2),
            vec![700.0, 800.0, 900.0, 1000.0]
        );
        assert_eq!(isoline_levels(0.0, 217.4), vec![50.0, 100.0, 150.0, 200.0]);
        assert_eq!(isoline_levels(0.0, 200.0), vec![50.0, 100.0, 150.0]);
        assert!(isoline_levels(5.0, 5.0).is_empty());
        assert!(isoline_levels(0.0, 0.0).is_empty());
        assert!(isoline_levels(0.0, f64::NAN).is_empty());
        assert_eq!(decimals_for(50.0), 0);
        assert_eq!(decimals_for(2.5), 1);
        assert_eq!(decimals_for(0.25), 2);
    }

    #[test]
    fn the_map_puts_padded_samples_at_edges_and_cell_centres() {
        // Four cells: the padded samples at 0.5 … 5.5 go to 0, ⅛, ⅜, ⅝, ⅞, 1.
        let f: Vec<f64> = (0..6).map(|k| to_fraction(k as f64 + 0.5, 4)).collect();
        assert_eq!(f, vec![0.0, 0.125, 0.375, 0.625, 0.875, 1.0]);
        assert_eq!(to_fraction(0.0, 4), 0.0);
        assert_eq!(to_fraction(6.0, 4), 1.0);
    }

    #[test]
    fn runs_skip_the_outside_and_never_wrap() {
        let ring = [
            (1.0, 1.0),
            (0.0, 1.0),
            (0.0, 2.0),
            (1.0, 2.0),
            (2.0, 2.0),
            (1.0, 1.0),
        ];
        let runs = inside_runs(&ring, |p| p.0 < 0.5);
        assert_eq!(runs, vec![vec![(1.0, 2.0), (2.0, 2.0), (1.0, 1.0)]]);
        let closed = [(1.0, 1.0), (2.0, 1.0), (2.0, 2.0), (1.0, 1.0)];
        assert_eq!(inside_runs(&closed, |_| false), vec![closed.to_vec()]);
    }
}
