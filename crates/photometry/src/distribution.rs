//! The luminaire model: luminous intensity over the whole sphere, in one frame for all types.
//!
//! # The frame
//!
//! ```text
//!   side view of a downlight                     looking along S (from above)
//!
//!          θ = 180° (zenith)                            W = O × S (φ = 90°, C90)
//!                ▲                                      ▲
//!                │                                      │     φ grows
//!      ┌─────────┴─────────┐                            │   counter-clockwise
//!      │     luminaire     │ ──► O (φ = 0°, C0)    ─────S─────► O (φ = 0°, C0)
//!      └─────────┬─────────┘                            │
//!               ╱│                                      │
//!            θ ╱ │                                      ▼ φ = 270° (C270)
//!             ╱  ▼
//!    direction   S: main axis, θ = 0° (nadir)        d = cos θ·S + sin θ·(cos φ·O + sin φ·W)
//! ```
//!
//! θ is the angle from the luminaire's main axis S (θ = 0 on the axis, π opposite) and φ the
//! azimuth from the orientation vector O, counter-clockwise seen looking along S. A direction is
//! `d = cos θ · S + sin θ · (cos φ · O + sin φ · W)` with `W = O × S`. For a downlight with
//! S = −Z and O = +X, W = +Y. All angles here are radians.
//!
//! **Type C** files are this frame directly: θ is the vertical angle from nadir and φ the
//! horizontal angle, the C0 plane along O.
//!
//! **Type B** (floodlights): the photometric axis (H = 0, V = 0) is S. The horizontal (lateral)
//! angle H is a longitude about the pole O, counter-clockwise seen from O's tip, so H = +90°
//! points along W; the vertical angle V is the latitude towards O (V = +90° is O):
//! `d = cos V · (cos H · S + sin H · W) + sin V · O`.
//! So the C0–C180 plane (φ = 0/180°) is the vertical plane H = 0 (θ = |V|), and the C90–C270
//! plane is the lateral cone V = 0 (θ = |H|). A solid-angle cell is ΔH · (sin V₂ − sin V₁),
//! which is the zonal rule used for the flux.
//!
//! **Type A**: the same with the poles turned a quarter turn counter-clockwise about S: the pole is
//! W and H = +90° points along −O: `d = cos V · (cos H · S − sin H · O) + sin V · W`.
//!
//! Why these axes: LM-63 says the polar axis of type B photometry is the luminaire's minor axis
//! (width) and that of type A its major axis (length), both across the photometric axis; the
//! horizontal angles turn about the polar axis and the vertical angles, −90° to 90°, are
//! elevations from the plane across it. So to place a type B floodlight, aim S along its beam and
//! point O along its polar axis (its width, usually up for a flood aimed at the horizon). The two
//! principal planes (H = 0 and V = 0) are great circles either way, so beam and field angles do
//! not depend on this choice; off-axis directions and the zonal weights do.
//!
//! Types A and B only cover the hemisphere in front of the luminaire (|H| ≤ 90°); behind it the
//! intensity is 0.
//!
//! # Expansion
//!
//! The stored sweep is expanded to the full circle once, when the distribution is built: one
//! plane (rotational symmetry), 0–90° (mirrored about C90 then C180), 0–180° (mirrored about
//! C180), 90–270° (mirrored about C270), 0–360°, or 0 to less than 360° (the 0° plane is used
//! again at 360°). Types A/B with lateral angles 0–90° are mirrored about H = 0. Outside the
//! measured vertical range (e.g. a file with 0–90° only) the intensity is 0.
//!
//! `intensity` interpolates bilinearly in the angle grid, is exact at grid points and
//! continuous across φ = 0 because the expanded grid closes the circle.

use crate::Error;
use crate::eulumdat::{EulumdatFile, Symmetry};
use crate::ies::{IesFile, PhotometricType, Sweep, classify_sweep};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Luminous intensity of a luminaire over the full sphere, factors applied.
#[derive(Debug, Clone, PartialEq)]
pub struct Distribution {
    kind: PhotometricType,
    /// Horizontal angles (radians), ascending, expanded; for type C the last is first + 2π.
    h: Vec<f64>,
    /// Vertical angles (radians), ascending: θ for type C, V for types A/B.
    v: Vec<f64>,
    /// `h.len() × v.len()` intensities in candela, row per horizontal angle.
    values: Vec<f64>,
    /// Whether `h` closes the circle (type C with a known sweep).
    periodic: bool,
    /// `h` in degrees, as read or mirrored (kept so writers reproduce the angles exactly).
    h_deg: Vec<f64>,
    /// `v` in degrees.
    v_deg: Vec<f64>,
}

/// Tolerance (radians) within which an angle at the end of the measured range counts as inside,
/// so that 90° written in a file and `FRAC_PI_2` meet despite rounding.
const EDGE: f64 = 1e-9;

impl Distribution {
    /// Expand a parsed file to the full sphere and apply its factors (candela multiplier ×
    /// ballast factor, × ballast-lamp photometric factor for 1986/1991 files).
    ///
    /// Never panics, even on an [`IesFile`] assembled by hand with inconsistent data: missing
    /// candela values count as 0 and an unknown sweep is used as written, 0 outside it.
    pub fn from_ies(file: &IesFile) -> Distribution {
        let factor = file.intensity_factor();
        let nv = file.vertical_angles.len();
        let (planes, periodic) = ies_planes(file);
        let values: Vec<f64> = planes
            .iter()
            .flat_map(|&(_, r)| (0..nv).map(move |j| file.candela_at(r, j) * factor))
            .collect();
        Distribution::from_grid(
            file.photometric_type,
            planes.iter().map(|p| p.0).collect(),
            file.vertical_angles.clone(),
            values,
            periodic,
        )
    }

    /// Expand an EULUMDAT file to the full sphere with lamp set `lamp_set` (0-based; 0 is the
    /// file's first and default set): candela = value (cd/klm) × the set's total flux / 1000
    /// × the conversion factor.
    ///
    /// The stored planes are mirrored by the symmetry indicator: Isym 1 one plane all round,
    /// Isym 2 C0–C180 about C180, Isym 3 C270–C0–C90 about C90, Isym 4 C0–C90 about C90 then
    /// C180; Isym 0 files are closed with the first plane again at +360° (unless the last
    /// plane already is C360). Never panics, even on a hand-made [`EulumdatFile`]: missing
    /// values count as 0. Fails only for a lamp set the file does not have.
    pub fn from_eulumdat(file: &EulumdatFile, lamp_set: usize) -> Result<Distribution, Error> {
        let set = file
            .lamp_sets
            .get(lamp_set)
            .ok_or(Error::LampSetOutOfRange {
                requested: lamp_set + 1,
                available: file.lamp_sets.len(),
            })?;
        let factor = set.flux_lm / 1000.0 * file.conversion_factor;
        let stored = file.stored_plane_angles();
        let mut planes: Vec<(f64, usize)> = stored.iter().copied().zip(0..).collect();
        match file.symmetry {
            Symmetry::Rotational => {
                planes = vec![(0.0, 0), (360.0, 0)];
            }
            Symmetry::None => {
                if let (Some(&(first, _)), Some(&(last, _))) = (planes.first(), planes.last())
                    && last < first + 360.0 - 1e-9
                {
                    planes.push((first + 360.0, 0));
                }
            }
            Symmetry::C0C180 => mirror(&mut planes, 180.0),
            Symmetry::C90C270 => {
                // Stored C270 … C345, C0 … C90: unwrap to −90° … 90°, then mirror about C90.
                let wrap = 3 * file.mc / 4;
                for (k, p) in planes.iter_mut().enumerate() {
                    if file.mc > 0 && (wrap + k) % file.mc >= wrap && p.0 >= 180.0 {
                        p.0 -= 360.0;
                    }
                }
                mirror(&mut planes, 90.0);
            }
            Symmetry::Both => {
                mirror(&mut planes, 90.0);
                mirror(&mut planes, 180.0);
            }
        }
        let ng = file.gamma_angles.len();
        let values: Vec<f64> = planes
            .iter()
            .flat_map(|&(_, r)| (0..ng).map(move |g| file.intensity_at(r, g) * factor))
            .collect();
        let ascending = planes.windows(2).all(|w| w[0].0 < w[1].0);
        Ok(Distribution::from_grid(
            PhotometricType::C,
            planes.iter().map(|p| p.0).collect(),
            file.gamma_angles.clone(),
            values,
            ascending && planes.len() >= 2,
        ))
    }

    /// A distribution from an expanded grid in degrees: `h_deg` ascending (for a periodic
    /// type C grid, closing the circle: last = first + 360°), `v_deg` ascending, and
    /// `h_deg.len() × v_deg.len()` candela values, one row per horizontal angle.
    ///
    /// A periodic type C grid that does not start at 0° but holds a plane at 0° (mod 360°) is
    /// rotated to start there (a 90–270° IES sweep mirrored to 90–450°, an EULUMDAT Isym 3
    /// file stored from C270), so every type C grid reads C0 first, as the writers need.
    pub(crate) fn from_grid(
        kind: PhotometricType,
        mut h_deg: Vec<f64>,
        v_deg: Vec<f64>,
        mut values: Vec<f64>,
        periodic: bool,
    ) -> Distribution {
        let nv = v_deg.len();
        if periodic && h_deg.len() > 2 && values.len() == h_deg.len() * nv {
            let first = h_deg[0];
            if first.rem_euclid(360.0) != 0.0
                && let Some(k) = h_deg.iter().position(|a| a.rem_euclid(360.0) == 0.0)
            {
                // Drop the closing plane (a copy of the first), rotate, close again.
                let n = h_deg.len() - 1;
                let shift = h_deg[k];
                let mut h: Vec<f64> = (0..n)
                    .map(|i| {
                        let a = h_deg[(k + i) % n] - shift;
                        if a < 0.0 { a + 360.0 } else { a }
                    })
                    .collect();
                h.push(360.0);
                values = (0..=n)
                    .flat_map(|i| values[((k + i) % n) * nv..][..nv].iter().copied())
                    .collect();
                h_deg = h;
            }
        }
        Distribution {
            kind,
            h: h_deg.iter().map(|a| a.to_radians()).collect(),
            v: v_deg.iter().map(|a| a.to_radians()).collect(),
            h_deg,
            v_deg,
            values,
            periodic,
        }
    }

    /// A distribution that is dark everywhere (no grid).
    pub(crate) fn empty_type_c() -> Distribution {
        Distribution::from_grid(
            PhotometricType::C,
            Vec::new(),
            Vec::new(),
            Vec::new(),
            false,
        )
    }

    /// Horizontal angles of the expanded grid in degrees, ascending (type C: C-plane angles
    /// from 0° closing at 360°; types A/B: lateral angles).
    pub fn horizontal_angles_deg(&self) -> &[f64] {
        &self.h_deg
    }

    /// Vertical angles of the grid in degrees, ascending (type C: γ from the main axis S).
    pub fn vertical_angles_deg(&self) -> &[f64] {
        &self.v_deg
    }

    /// Candela at grid point (horizontal index `i`, vertical index `k`), 0 outside the grid.
    pub fn grid_candela(&self, i: usize, k: usize) -> f64 {
        if k >= self.v.len() {
            return 0.0;
        }
        self.values
            .get(i * self.v.len() + k)
            .copied()
            .unwrap_or(0.0)
    }

    /// The photometric type the data was measured in.
    pub fn photometric_type(&self) -> PhotometricType {
        self.kind
    }

    /// Luminous intensity in candela towards (θ, φ) in the luminaire frame (radians).
    ///
    /// Any real φ is accepted; outside the measured range (e.g. above 90° for a file measured
    /// 0–90°, or behind a type A/B luminaire) the intensity is 0.
    pub fn intensity(&self, theta: f64, phi: f64) -> f64 {
        match self.kind {
            PhotometricType::C => self.grid(phi, theta),
            PhotometricType::B | PhotometricType::A => {
                let (h, v) = self.grid_angles(theta, phi);
                self.grid(h, v)
            }
        }
    }

    /// For types A/B: the file's (H, V) in radians for a frame direction (θ, φ).
    fn grid_angles(&self, theta: f64, phi: f64) -> (f64, f64) {
        let (s, o, w) = (
            theta.cos(),
            theta.sin() * phi.cos(),
            theta.sin() * phi.sin(),
        );
        match self.kind {
            PhotometricType::B => (w.atan2(s), o.clamp(-1.0, 1.0).asin()),
            _ => ((-o).atan2(s), w.clamp(-1.0, 1.0).asin()),
        }
    }

    /// The frame direction (θ, φ) of the file's grid angles (radians).
    fn frame_angles(&self, h: f64, v: f64) -> (f64, f64) {
        match self.kind {
            PhotometricType::C => (v, h.rem_euclid(TAU)),
            PhotometricType::B | PhotometricType::A => {
                let (s, lateral, pole) = (v.cos() * h.cos(), v.cos() * h.sin(), v.sin());
                let (o, w) = if self.kind == PhotometricType::B {
                    (pole, lateral)
                } else {
                    (-lateral, pole)
                };
                (s.clamp(-1.0, 1.0).acos(), w.atan2(o).rem_euclid(TAU))
            }
        }
    }

    /// Bilinear lookup at horizontal `h`, vertical `v` (radians, the file's own axes).
    fn grid(&self, h: f64, v: f64) -> f64 {
        let nv = self.v.len();
        let h = if self.periodic {
            let start = self.h[0];
            if (start..=start + TAU).contains(&h) {
                h
            } else {
                start + (h - start).rem_euclid(TAU)
            }
        } else {
            h
        };
        let (Some((i, s)), Some((k, t))) = (locate(&self.h, h), locate(&self.v, v)) else {
            return 0.0;
        };
        let at = |i: usize, k: usize| self.values.get(i * nv + k).copied().unwrap_or(0.0);
        let (i1, k1) = ((i + 1).min(self.h.len() - 1), (k + 1).min(nv - 1));
        let lo = (1.0 - t) * at(i, k) + t * at(i, k1);
        let hi = (1.0 - t) * at(i1, k) + t * at(i1, k1);
        (1.0 - s) * lo + s * hi
    }

    /// The largest intensity in the grid, in candela.
    pub fn max_candela(&self) -> f64 {
        self.values.iter().copied().fold(0.0, f64::max)
    }

    /// Direction (θ, φ) in radians of the largest intensity (the first grid point holding it).
    pub fn max_direction(&self) -> (f64, f64) {
        let nv = self.v.len().max(1);
        let best = self
            .values
            .iter()
            .enumerate()
            .fold(
                (0, f64::NEG_INFINITY),
                |b, (i, &x)| if x > b.1 { (i, x) } else { b },
            );
        let (i, k) = (best.0 / nv, best.0 % nv);
        match (self.h.get(i), self.v.get(k)) {
            (Some(&h), Some(&v)) => self.frame_angles(h, v),
            _ => (0.0, 0.0),
        }
    }

    /// Total luminous flux in lumens by the zonal method: for every cell of the expanded grid,
    /// the mean of its four corner intensities × the cell's solid angle,
    /// Δφ · (cos θ₁ − cos θ₂) for type C and ΔH · (sin V₂ − sin V₁) for types A/B.
    pub fn flux(&self) -> f64 {
        self.zonal(f64::INFINITY)
    }

    /// Flux below the horizontal (θ from 0 to 90°) for type C, in lumens; `None` for types A/B,
    /// where "down" depends on how the luminaire is aimed.
    pub fn downward_flux(&self) -> Option<f64> {
        (self.kind == PhotometricType::C).then(|| self.zonal(FRAC_PI_2))
    }

    /// Zonal flux over vertical angles up to `limit` (type C θ; cells straddling it count in
    /// proportion to their solid angle on each side).
    fn zonal(&self, limit: f64) -> f64 {
        let nv = self.v.len();
        if nv < 2 || self.h.len() < 2 {
            return 0.0;
        }
        let at = |i: usize, k: usize| self.values.get(i * nv + k).copied().unwrap_or(0.0);
        let c = self.kind == PhotometricType::C;
        // Solid angle per unit Δh of the vertical band [a, b].
        let band = |a: f64, b: f64| {
            if c {
                a.cos() - b.cos()
            } else {
                b.sin() - a.sin()
            }
        };
        let mut total = 0.0;
        for k in 0..nv - 1 {
            let (a, b) = (self.v[k], self.v[k + 1]);
            let full = band(a, b);
            let share = if b <= limit {
                full
            } else if a >= limit {
                0.0
            } else {
                band(a, limit)
            };
            if share == 0.0 || full == 0.0 {
                continue;
            }
            let mut ring = 0.0;
            for i in 0..self.h.len() - 1 {
                let dh = self.h[i + 1] - self.h[i];
                let mean = 0.25 * (at(i, k) + at(i, k + 1) + at(i + 1, k) + at(i + 1, k + 1));
                ring += mean * dh;
            }
            total += ring * share;
        }
        total
    }
}

/// The expanded sweep of an IES file: (horizontal angle in degrees, source row) pairs, and
/// whether they close the circle.
fn ies_planes(file: &IesFile) -> (Vec<(f64, usize)>, bool) {
    let hs = &file.horizontal_angles;
    let sweep = classify_sweep(file.photometric_type, hs).ok();
    let mut planes: Vec<(f64, usize)> = hs.iter().copied().zip(0..).collect();
    let mut periodic = file.photometric_type == PhotometricType::C && sweep.is_some();
    match sweep {
        Some(Sweep::Symmetric) => planes = vec![(hs[0], 0), (hs[0] + 360.0, 0)],
        Some(Sweep::Quadrant) => {
            mirror(&mut planes, 90.0);
            mirror(&mut planes, 180.0);
        }
        Some(Sweep::BilateralC0) => mirror(&mut planes, 180.0),
        Some(Sweep::BilateralC90) => mirror(&mut planes, 270.0),
        Some(Sweep::Full) => {}
        Some(Sweep::FullOpen) => planes.push((hs[0] + 360.0, 0)),
        Some(Sweep::LateralSymmetric) => {
            let mut left: Vec<(f64, usize)> =
                planes.iter().skip(1).rev().map(|&(a, r)| (-a, r)).collect();
            left.extend_from_slice(&planes);
            planes = left;
        }
        Some(Sweep::LateralFull) | None => periodic = false,
    }
    (planes, periodic)
}

/// Append the mirror images about `about` (degrees) of all planes but the last, in reverse:
/// a sweep ending on a plane of symmetry continues past it.
pub(crate) fn mirror(planes: &mut Vec<(f64, usize)>, about: f64) {
    let n = planes.len();
    for k in (0..n.saturating_sub(1)).rev() {
        let (a, r) = planes[k];
        planes.push((2.0 * about - a, r));
    }
}

/// The cell of `axis` holding `x`: index `i` and fraction `t` with x = axis[i] + t·(axis[i+1] − axis[i]).
/// `None` outside the axis (beyond a small tolerance at its ends).
fn locate(axis: &[f64], x: f64) -> Option<(usize, f64)> {
    let (&first, &last) = (axis.first()?, axis.last()?);
    if !(x >= first - EDGE && x <= last + EDGE) {
        return None;
    }
    if axis.len() == 1 {
        return Some((0, 0.0));
    }
    let x = x.clamp(first, last);
    let p = axis.partition_point(|&a| a <= x);
    if p >= axis.len() {
        return Some((axis.len() - 2, 1.0));
    }
    let i = p.saturating_sub(1);
    let span = axis[i + 1] - axis[i];
    let t = if span > 0.0 {
        ((x - axis[i]) / span).clamp(0.0, 1.0)
    } else {
        0.0
    };
    Some((i, t))
}

/// θ of the opposite direction in a plane: used by the summary to walk a full plane.
pub(crate) fn signed_plane(theta_signed: f64, phi0: f64) -> (f64, f64) {
    if theta_signed >= 0.0 {
        (theta_signed, phi0)
    } else {
        (-theta_signed, phi0 + PI)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locate_finds_cells_and_ends() {
        let a = [0.0, 1.0, 3.0];
        assert_eq!(locate(&a, 0.0), Some((0, 0.0)));
        assert_eq!(locate(&a, 2.0), Some((1, 0.5)));
        assert_eq!(locate(&a, 3.0), Some((1, 1.0)));
        assert_eq!(locate(&a, 3.5), None);
        assert_eq!(locate(&a, -0.1), None);
        assert_eq!(locate(&a, f64::NAN), None);
    }
}
