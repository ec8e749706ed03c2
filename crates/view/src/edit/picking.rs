//! What a click in the 3D view points at: the camera's ray through the pixel under the pointer
//! against the scene's triangles (gonio-raycast's closest hit), the pose of a luminaire mounted
//! where it hits, the aim at a clicked point, and the lights drawn near the pointer or inside a
//! rectangle.
//!
//! The ray is `gonio_scene::Camera::pixel_ray` of the pixel under the pointer (its centre), in
//! the render target's pixels, so it is the ray the renderer shaded that pixel with. A mounted
//! luminaire is aimed along the surface's normal on the side the camera sees, so a ceiling gives
//! an aim straight down, a wall one out of the wall and the floor one straight up; its
//! photometric centre sits `offset` metres from the surface along that aim.

use egui::{Pos2, Rect};
use glam::DVec3;
use gonio_raycast::{Occluder, RayCache};
use gonio_render::{Camera, Mesh, default_orient};

use crate::grid_view::project;
use crate::state::LightState;

/// How far from a light's drawn centre a click still picks it, points.
pub const PICK_RADIUS: f32 = 10.0;

/// The scene's triangles, ready for the view's rays.
pub struct Picker {
    occluder: Occluder,
    /// Unit geometric normal of each triangle, (v1 − v0) × (v2 − v0).
    normals: Vec<DVec3>,
}

/// Where a ray meets the scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceHit {
    /// The point hit, metres.
    pub point: DVec3,
    /// The surface's unit normal on the side the ray came from.
    pub normal: DVec3,
}

/// The pose of a luminaire: photometric centre, main axis S and orientation O.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Photometric centre, metres.
    pub position: [f64; 3],
    /// S, unit.
    pub aim: [f64; 3],
    /// O, unit and orthogonal to S.
    pub orient: [f64; 3],
}

impl Picker {
    /// The picker for `mesh`.
    pub fn new(mesh: &Mesh) -> Picker {
        let normals = mesh
            .indices
            .chunks_exact(3)
            .map(|t| {
                let p =
                    |k: usize| DVec3::from(mesh.vertices[t[k] as usize].position.map(f64::from));
                (p(1) - p(0)).cross(p(2) - p(0)).normalize_or_zero()
            })
            .collect();
        Picker {
            occluder: Occluder::new(mesh),
            normals,
        }
    }

    /// The first surface the ray from `from` along `dir` (unit) meets.
    pub fn hit(&self, from: DVec3, dir: DVec3) -> Option<SurfaceHit> {
        let mut cache = RayCache::new(1);
        let h = self
            .occluder
            .closest_hit(&mut cache, from, dir, 1e-6, f64::INFINITY)?;
        let n = self.normals.get(h.triangle as usize).copied()?;
        let normal = if n.dot(dir) > 0.0 { -n } else { n };
        Some(SurfaceHit {
            point: from + dir * h.distance,
            normal,
        })
    }

    /// The first surface under pixel `(i, j)` of a `width × height` view through `camera`.
    pub fn hit_pixel(
        &self,
        camera: &Camera,
        (i, j): (u32, u32),
        (width, height): (u32, u32),
    ) -> Option<SurfaceHit> {
        let dir = DVec3::from(camera.pixel_ray(i, j, width, height));
        self.hit(DVec3::from(camera.position), dir)
    }
}

/// The pixel of the render target (`ppp` pixels per point) under `pos` in the viewport `rect`
/// (points), or `None` outside it.
pub fn pixel_under(pos: Pos2, rect: Rect, ppp: f32) -> Option<(u32, u32)> {
    if !rect.contains(pos) {
        return None;
    }
    let d = (pos - rect.min) * ppp;
    Some((d.x.max(0.0).floor() as u32, d.y.max(0.0).floor() as u32))
}

/// A luminaire mounted on the surface hit: aimed along its normal, `offset` metres off it.
pub fn mount(hit: &SurfaceHit, offset: f64) -> Pose {
    let aim: [f64; 3] = hit.normal.into();
    Pose {
        position: (hit.point + hit.normal * offset).into(),
        aim,
        orient: default_orient(aim),
    }
}

/// The aim from a luminaire at `from` to `target`, or `None` when they coincide.
pub fn aim_at(from: [f64; 3], target: DVec3) -> Option<[f64; 3]> {
    let d = target - DVec3::from(from);
    (d.length() > 1e-6).then(|| d.normalize().into())
}

/// Where each light's photometric centre is drawn in the viewport `rect` (points).
pub fn light_points(camera: &Camera, rect: Rect, lights: &[LightState]) -> Vec<Option<Pos2>> {
    let w = rect.width().max(1.0).round() as u32;
    let h = rect.height().max(1.0).round() as u32;
    let vp = camera.view_proj(w, h);
    lights
        .iter()
        .map(|l| project(&vp, rect, DVec3::from(l.desc.position)).filter(|p| rect.contains(*p)))
        .collect()
}

/// The light drawn nearest `pos`, if one is within [`PICK_RADIUS`].
pub fn nearest(points: &[Option<Pos2>], pos: Pos2) -> Option<usize> {
    points
        .iter()
        .enumerate()
        .filter_map(|(i, p)| p.map(|p| (i, p.distance(pos))))
        .filter(|(_, d)| *d <= PICK_RADIUS)
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(i, _)| i)
}

/// The lights drawn inside `r`.
pub fn inside(points: &[Option<Pos2>], r: Rect) -> Vec<usize> {
    points
        .iter()
        .enumerate()
        .filter(|(_, p)| p.is_some_and(|p| r.contains(p)))
        .map(|(i, _)| i)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use gonio_render::MemoryAssets;

    /// A 10 m square floor at y = 0, ceiling at y = 2 and a wall at z = −3, as OBJ.
    fn room() -> Mesh {
        let obj = "v -5 0 -5\nv 5 0 -5\nv 5 0 5\nv -5 0 5\n\
                   v -5 2 -5\nv 5 2 -5\nv 5 2 5\nv -5 2 5\n\
                   v -5 0 -3\nv 5 0 -3\nv 5 2 -3\nv -5 2 -3\n\
                   f 1 2 3 4\nf 5 6 7 8\nf 9 10 11 12\n";
        let mut assets = MemoryAssets::new();
        assets.insert("room.obj", obj);
        let text = "[camera]\nposition = [0, 1, 0]\nlook_at = [0, 1, -1]\n[[model]]\npath = \"room.obj\"\n";
        gonio_render::Scene::load(text, "s.toml", &assets)
            .unwrap()
            .mesh
    }

    /// At (0, 1, 0), looking along −Z, 90° vertical field, for a 2 × 2 image.
    fn camera() -> Camera {
        Camera {
            position: [0.0, 1.0, 0.0],
            look_at: [0.0, 1.0, -1.0],
            up: [0.0, 1.0, 0.0],
            fov_y: std::f64::consts::FRAC_PI_2,
        }
    }

    fn close(a: [f64; 3], b: [f64; 3]) -> bool {
        (DVec3::from(a) - DVec3::from(b)).length() < 1e-9
    }

    #[test]
    fn a_click_on_the_ceiling_mounts_the_luminaire_aimed_down_where_the_ray_hits() {
        let p = Picker::new(&room());
        // Pixel (0, 0)'s centre (0.5, 0.5) has x = −0.5, y = +0.5 (tan 45° = 1, aspect 1): the
        // ray (−0.5, 0.5, −1) from (0, 1, 0) reaches y = 2 at t = 2, (−1, 2, −2), by hand.
        let hit = p.hit_pixel(&camera(), (0, 0), (2, 2)).unwrap();
        let pose = mount(&hit, 0.05);
        assert!(close(pose.position, [-1.0, 1.95, -2.0]), "{pose:?}");
        assert!(close(pose.aim, [0.0, -1.0, 0.0]));
        assert!(DVec3::from(pose.orient).dot(DVec3::from(pose.aim)).abs() < 1e-12);
        // Pixel (1, 1): (0.5, −0.5, −1) reaches the floor at t = 2, (1, 0, −2): aimed up.
        let pose = mount(&p.hit_pixel(&camera(), (1, 1), (2, 2)).unwrap(), 0.0);
        assert!(close(pose.position, [1.0, 0.0, -2.0]) && close(pose.aim, [0.0, 1.0, 0.0]));
        // Straight ahead the wall at z = −3, aimed out of it, towards the camera.
        let hit = p
            .hit(DVec3::new(0.0, 1.0, 0.0), DVec3::new(0.0, 0.0, -1.0))
            .unwrap();
        let pose = mount(&hit, 0.1);
        assert!(close(pose.position, [0.0, 1.0, -2.9]) && close(pose.aim, [0.0, 0.0, 1.0]));
        // Above the ceiling, looking up: nothing.
        assert!(
            p.hit(DVec3::new(0.0, 3.0, 0.0), DVec3::new(0.0, 1.0, 0.0))
                .is_none()
        );
    }

    #[test]
    fn aiming_at_a_point_and_picking_drawn_lights() {
        let a = aim_at([0.0, 2.0, 0.0], DVec3::new(3.0, 2.0, 4.0)).unwrap();
        assert!(close(a, [0.6, 0.0, 0.8]));
        assert!(aim_at([1.0, 1.0, 1.0], DVec3::ONE).is_none());
        let pts = [
            Some(Pos2::new(10.0, 10.0)),
            None,
            Some(Pos2::new(30.0, 10.0)),
        ];
        assert_eq!(nearest(&pts, Pos2::new(27.0, 14.0)), Some(2));
        assert_eq!(
            nearest(&pts, Pos2::new(20.0, 14.0)),
            None,
            "√116 px from both"
        );
        let r = Rect::from_min_max(Pos2::new(0.0, 0.0), Pos2::new(20.0, 20.0));
        assert_eq!(inside(&pts, r), [0]);
        let view = Rect::from_min_size(Pos2::new(100.0, 50.0), egui::vec2(200.0, 100.0));
        assert_eq!(pixel_under(Pos2::new(100.0, 50.0), view, 2.0), Some((0, 0)));
        assert_eq!(
            pixel_under(Pos2::new(150.7, 60.2), view, 2.0),
            Some((101, 20))
        );
        assert_eq!(pixel_under(Pos2::new(99.0, 60.0), view, 1.0), None);
    }
}
