//! The lumen-method estimate that `gonio calc --fill` starts from: N = Ē · A / (Φ · CU · MF).
//!
//! - A, the room: the grid's rectangle with its border put back (the work plane of the room).
//! - Φ: one member's flux as the scene has it (candela scale, lumens, dimmer), integrated over
//!   the sphere from the member's own sampled distribution, aimed as it is.
//! - CU: the data sheet's zonal-cavity coefficient (`gonio_datasheet::cu::coefficient`, the LM-57
//!   formulas its table is made of) at the room's cavity ratio RCR = 5 h (L + W) / (L · W), h
//!   from the work plane to the luminaires, with the zonal fractions of that same distribution
//!   (so CU is per luminaire lumen and Φ is the luminaire's flux), and the room's own
//!   reflectances: the area-weighted luminance of the Kd of the scene's surfaces inside the
//!   room, ceiling (facing down at or above the luminaires), walls (vertical, between the work
//!   plane and the luminaires) and floor (facing up below the work plane); a ceiling or floor
//!   cavity deeper than 1 cm gets the IES effective cavity reflectance
//!   ρ_e = ρ a / (1 − ρ + ρ a), a = opening area / cavity surface area.
//! - MF: the grid's maintenance factor.

use glam::DVec3;
use gonio_datasheet::cu::{ZonalFractions, coefficient};
use gonio_raycast::{DirectLight, Occluder, RayCache};
use gonio_scene::{Light, Mesh, Scene};

use crate::grid::Grid;

/// The estimate and everything it was made of, for the report.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    /// The room's length along the grid's first edge, metres (border included).
    pub length_m: f64,
    /// Its width along the second edge, metres.
    pub width_m: f64,
    /// The luminaires' height above the work plane, metres.
    pub mounting_m: f64,
    /// Room cavity ratio.
    pub rcr: f64,
    /// Effective ceiling cavity reflectance (fraction).
    pub ceiling_cavity: f64,
    /// Wall reflectance between the work plane and the luminaires.
    pub walls: f64,
    /// Effective floor cavity reflectance.
    pub floor_cavity: f64,
    /// One luminaire's flux, lumens.
    pub flux_lm: f64,
    /// Coefficient of utilisation, per luminaire lumen.
    pub cu: f64,
    /// Maintenance factor.
    pub maintenance_factor: f64,
    /// The required maintained average, lux (`None`: only U0 is required, so no estimate).
    pub required_lux: Option<f64>,
    /// N, not rounded (`None` without a required Ē or when no light reaches the plane).
    pub luminaires: Option<f64>,
}

impl Estimate {
    /// The room's area, m².
    pub fn area_m2(&self) -> f64 {
        self.length_m * self.width_m
    }
}

/// Why no estimate can be made on this grid: the lumen method needs a horizontal work plane
/// facing up, below the luminaires.
pub(crate) fn estimate(
    scene: &Scene,
    grid: &Grid,
    member: &Light,
) -> Result<Estimate, &'static str> {
    let normal = DVec3::from(grid.normal);
    if normal.y < 0.999 {
        return Err("the lumen method needs a horizontal work plane facing up");
    }
    let (u, v) = (DVec3::from(grid.u), DVec3::from(grid.v));
    let origin = DVec3::from(grid.origin) - grid.border * (u.normalize() + v.normalize());
    let (length, width) = (
        u.length() + 2.0 * grid.border,
        v.length() + 2.0 * grid.border,
    );
    let plane = origin.y;
    let mounting = member.position[1] - plane;
    if mounting <= 0.0 {
        return Err("the array's luminaires are not above the work plane");
    }
    let rcr = 5.0 * mounting * (length + width) / (length * width);
    let room = Room {
        origin,
        u: u.normalize(),
        v: v.normalize(),
        length,
        width,
        plane,
        top: member.position[1],
    };
    let r = room.reflectances(&scene.mesh);
    let (fractions, flux) = zonal(scene, member);
    let cu = coefficient(&fractions, rcr, r.walls, r.ceiling_cavity, r.floor_cavity);
    let mf = grid.maintenance_factor;
    let luminaires = grid
        .required_lux
        .filter(|_| flux > 0.0 && cu > 0.0)
        .map(|e| e * length * width / (flux * cu * mf));
    Ok(Estimate {
        length_m: length,
        width_m: width,
        mounting_m: mounting,
        rcr,
        ceiling_cavity: r.ceiling_cavity,
        walls: r.walls,
        floor_cavity: r.floor_cavity,
        flux_lm: flux,
        cu,
        maintenance_factor: mf,
        required_lux: grid.required_lux,
        luminaires,
    })
}

/// The luminaire's 10° zonal fractions of its own flux, zones measured from straight down
/// (world −y, however it is aimed), and that flux (lm), by the midpoint rule over 0.5° × 2.5°
/// cells of its sampled intensity.
fn zonal(scene: &Scene, light: &Light) -> (ZonalFractions, f64) {
    let source = DirectLight::of(scene, light);
    let nothing = Occluder::new(&Mesh::new());
    let mut cache = RayCache::new(1);
    let dimming = source.dimming();
    let (steps_g, steps_p) = (360usize, 144usize);
    let (dg, dp) = (
        std::f64::consts::PI / steps_g as f64,
        std::f64::consts::TAU / steps_p as f64,
    );
    let mut zones = [0.0f64; 18];
    for i in 0..steps_g {
        let g = (i as f64 + 0.5) * dg;
        let mut ring = 0.0;
        for j in 0..steps_p {
            let p = (j as f64 + 0.5) * dp;
            // Straight down is γ = 0.
            let dir = DVec3::new(g.sin() * p.cos(), -g.cos(), g.sin() * p.sin());
            // At 1 m, facing the light, E = I.
            let at = source.position() + dir;
            ring += source.illuminance(&nothing, &mut cache, 0, at, -dir, dimming);
        }
        zones[(i * 18) / steps_g] += ring * dp * g.sin() * dg;
    }
    let flux: f64 = zones.iter().sum();
    let r = if flux > 0.0 { flux } else { 1.0 };
    let fractions = ZonalFractions {
        down: std::array::from_fn(|n| zones[n] / r),
        up: zones[9..].iter().sum::<f64>() / r,
    };
    (fractions, flux)
}

/// The room the lumen method sees: the grid's rectangle, from its work plane up to the
/// luminaires.
struct Room {
    origin: DVec3,
    u: DVec3,
    v: DVec3,
    length: f64,
    width: f64,
    plane: f64,
    top: f64,
}

/// The three reflectances the CU needs.
struct Reflectances {
    ceiling_cavity: f64,
    walls: f64,
    floor_cavity: f64,
}

/// Area-weighted sums of reflectance: (Σ ρ·a, Σ a, Σ y·a).
#[derive(Default, Clone, Copy)]
struct Sum {
    rho_area: f64,
    area: f64,
    y_area: f64,
}

impl Sum {
    fn add(&mut self, rho: f64, area: f64, y: f64) {
        self.rho_area += rho * area;
        self.area += area;
        self.y_area += y * area;
    }

    fn mean(&self) -> Option<f64> {
        (self.area > 0.0).then(|| self.rho_area / self.area)
    }

    fn mean_y(&self) -> Option<f64> {
        (self.area > 0.0).then(|| self.y_area / self.area)
    }
}

impl Room {
    /// Whether (x, z) of `p` lies in the room's rectangle, `margin` metres widened (walls lie
    /// on its edges).
    fn holds(&self, p: DVec3, margin: f64) -> bool {
        let d = p - self.origin;
        let (a, b) = (d.dot(self.u), d.dot(self.v));
        (-margin..=self.length + margin).contains(&a)
            && (-margin..=self.width + margin).contains(&b)
    }

    fn reflectances(&self, mesh: &Mesh) -> Reflectances {
        let (mut ceiling, mut floor) = (Sum::default(), Sum::default());
        let (mut walls, mut walls_above, mut walls_below) =
            (Sum::default(), Sum::default(), Sum::default());
        for t in mesh.indices.chunks_exact(3) {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| {
                mesh.vertices
                    .get(i as usize)
                    .map_or(DVec3::ZERO, |v| DVec3::from(v.position.map(f64::from)))
            });
            let cross = (b - a).cross(c - a);
            let area = 0.5 * cross.length();
            if area <= 0.0 {
                continue;
            }
            let n = cross / (2.0 * area);
            let centre = (a + b + c) / 3.0;
            if !self.holds(centre, 0.05) {
                continue;
            }
            let material = mesh.vertices[t[0] as usize].material as usize;
            let kd = mesh.materials.get(material).map_or([0.0; 3], |m| m.kd);
            let rho = gonio_scene::luminance(kd.map(f64::from)).clamp(0.0, 1.0);
            let y = centre.y;
            if n.y.abs() > 0.9 {
                if y >= self.top - 0.01 {
                    ceiling.add(rho, area, y);
                } else if y <= self.plane {
                    floor.add(rho, area, y);
                }
            } else if n.y.abs() < 0.1 {
                // A wall triangle usually spans floor to ceiling: its area is shared among the
                // three bands by how much of its height lies in each.
                let (lo, hi) = (a.y.min(b.y).min(c.y), a.y.max(b.y).max(c.y));
                let share = |from: f64, to: f64| {
                    if hi - lo <= 1e-9 {
                        f64::from(u8::from((from..to).contains(&lo)))
                    } else {
                        ((hi.min(to) - lo.max(from)) / (hi - lo)).max(0.0)
                    }
                };
                let bands = [
                    (&mut walls_below, f64::NEG_INFINITY, self.plane),
                    (&mut walls, self.plane, self.top),
                    (&mut walls_above, self.top, f64::INFINITY),
                ];
                for (sum, from, to) in bands {
                    let part = share(from, to);
                    if part > 0.0 {
                        sum.add(rho, part * area, y);
                    }
                }
            }
        }
        let opening = self.length * self.width;
        let perimeter = 2.0 * (self.length + self.width);
        let cavity = |base: Sum, sides: Sum, depth: f64| -> f64 {
            let rho_base = base.mean().unwrap_or(0.0);
            if depth <= 0.01 {
                return rho_base;
            }
            let side_area = perimeter * depth;
            let rho_sides = sides.mean().unwrap_or(rho_base);
            let total = opening + side_area;
            let rho = (rho_base * opening + rho_sides * side_area) / total;
            effective_cavity_reflectance(rho, opening / total)
        };
        let ceiling_depth = ceiling.mean_y().map_or(0.0, |y| y - self.top);
        let floor_depth = floor.mean_y().map_or(0.0, |y| self.plane - y);
        Reflectances {
            ceiling_cavity: cavity(ceiling, walls_above, ceiling_depth),
            walls: walls.mean().unwrap_or(0.0),
            floor_cavity: cavity(floor, walls_below, floor_depth),
        }
    }
}

/// The IES effective reflectance of a cavity whose surfaces reflect `rho` on average and whose
/// opening is the share `a` of its surface area.
pub fn effective_cavity_reflectance(rho: f64, a: f64) -> f64 {
    rho * a / (1.0 - rho + rho * a)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cavity_of_no_depth_is_its_base_and_a_deep_one_reflects_less() {
        assert!((effective_cavity_reflectance(0.2, 1.0) - 0.2).abs() < 1e-12);
        // A 6 × 4 m floor under 0.8 m of walls, everything 20 %: a = 24 / (24 + 16).
        let a = 24.0 / 40.0;
        let hand = 0.2 * 0.6 / (1.0 - 0.2 + 0.2 * 0.6);
        assert!((effective_cavity_reflectance(0.2, a) - hand).abs() < 1e-12);
        assert!(hand < 0.2);
    }
}
