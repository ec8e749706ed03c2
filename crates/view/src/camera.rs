//! Camera navigation: orbit around a target, or fly through the scene with WASD.
//!
//! The controller keeps its own parameters (target, distance, yaw, pitch) and produces the
//! renderer's camera model (eye position, look-at point, up, vertical field of view) on demand, so
//! the rendered view is always the documented `gonio_render::Camera` and a screenshot of an
//! unmoved camera is exactly the scene file's camera.
//!
//! Angles: yaw is measured about +Y, counter-clockwise seen from above, from the −Z axis (yaw 0
//! looks towards −Z, the way a default scene camera looks); pitch is the elevation of the view
//! direction above the horizontal plane. Pitch is kept inside ±[`MAX_PITCH`] so the view direction
//! never becomes parallel to +Y, where the roll would be undefined.

use glam::DVec3;
use gonio_render::Camera;

/// Largest elevation of the view direction, radians (89°): the view never reaches the pole.
pub const MAX_PITCH: f64 = 89.0 * std::f64::consts::PI / 180.0;
/// Smallest orbit distance, metres.
pub const MIN_DISTANCE: f64 = 0.05;

/// How mouse and keys move the camera.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NavMode {
    /// Dragging rotates the eye around the target; the wheel moves it nearer or farther.
    Orbit,
    /// Dragging turns the head; WASD (and Q/E for down/up) move the eye.
    Fly,
}

/// Orbit/fly navigation state.
#[derive(Debug, Clone, PartialEq)]
pub struct CameraController {
    /// The current navigation mode.
    pub mode: NavMode,
    target: DVec3,
    distance: f64,
    yaw: f64,
    pitch: f64,
    fov_y: f64,
    /// The scene's own up vector, used until the camera is first moved.
    initial: Camera,
    moved: bool,
}

/// The unit view direction for a yaw and pitch (see the module docs).
pub fn direction(yaw: f64, pitch: f64) -> DVec3 {
    let (sy, cy) = yaw.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    // yaw 0 → −Z; yaw +90° (counter-clockwise from above) → −X.
    DVec3::new(-sy * cp, sp, -cy * cp)
}

/// The yaw and pitch of a direction (inverse of [`direction`]); `d` need not be unit length.
pub fn yaw_pitch(d: DVec3) -> (f64, f64) {
    let d = d.normalize_or(DVec3::NEG_Z);
    let pitch = d.y.clamp(-1.0, 1.0).asin();
    let yaw = (-d.x).atan2(-d.z);
    (yaw, pitch)
}

impl CameraController {
    /// A controller that starts exactly at `pose` (orbiting around its look-at point).
    pub fn new(pose: Camera) -> CameraController {
        let eye = DVec3::from(pose.position);
        let target = DVec3::from(pose.look_at);
        let offset = target - eye;
        let distance = offset.length().max(MIN_DISTANCE);
        let (yaw, pitch) = yaw_pitch(offset);
        CameraController {
            mode: NavMode::Orbit,
            target,
            distance,
            yaw,
            pitch: pitch.clamp(-MAX_PITCH, MAX_PITCH),
            fov_y: pose.fov_y,
            initial: pose,
            moved: false,
        }
    }

    /// Back to the scene file's camera.
    pub fn reset(&mut self) {
        let mode = self.mode;
        *self = CameraController::new(self.initial);
        self.mode = mode;
    }

    /// The camera to render with: the scene's own until the first move, then the controller's
    /// (up +Y).
    pub fn camera(&self) -> Camera {
        if !self.moved {
            return self.initial;
        }
        let eye = self.eye();
        Camera {
            position: eye.into(),
            look_at: self.target.into(),
            up: [0.0, 1.0, 0.0],
            fov_y: self.fov_y,
        }
    }

    /// The eye position.
    pub fn eye(&self) -> DVec3 {
        self.target - direction(self.yaw, self.pitch) * self.distance
    }

    /// The orbit target (the point looked at).
    pub fn target(&self) -> DVec3 {
        self.target
    }

    /// Distance from the eye to the target, metres.
    pub fn distance(&self) -> f64 {
        self.distance
    }

    /// Current yaw and pitch, radians.
    pub fn angles(&self) -> (f64, f64) {
        (self.yaw, self.pitch)
    }

    /// A mouse drag of `(dx, dy)` radians (the caller scales pixels to angles). In orbit mode the
    /// eye circles the target (dragging right moves the eye right, so the scene turns left); in fly
    /// mode the head turns and the eye stays put.
    pub fn rotate(&mut self, dx: f64, dy: f64) {
        if dx == 0.0 && dy == 0.0 {
            return;
        }
        self.moved = true;
        match self.mode {
            NavMode::Orbit => {
                self.yaw += dx;
                self.pitch = (self.pitch - dy).clamp(-MAX_PITCH, MAX_PITCH);
            }
            NavMode::Fly => {
                let eye = self.eye();
                self.yaw -= dx;
                self.pitch = (self.pitch - dy).clamp(-MAX_PITCH, MAX_PITCH);
                // Keep the eye where it is: move the target in front of it.
                self.target = eye + direction(self.yaw, self.pitch) * self.distance;
            }
        }
        self.yaw = wrap_angle(self.yaw);
    }

    /// Mouse wheel: each step of +1 brings the eye 10 % nearer the target (orbit), or moves it
    /// forward by a tenth of the distance (fly).
    pub fn zoom(&mut self, steps: f64) {
        if steps == 0.0 {
            return;
        }
        self.moved = true;
        match self.mode {
            NavMode::Orbit => {
                self.distance = (self.distance * 0.9f64.powf(steps)).max(MIN_DISTANCE)
            }
            NavMode::Fly => self.translate_local(0.0, 0.0, steps * 0.1 * self.distance),
        }
    }

    /// Moves eye and target together: `right`, `up` (world +Y) and `forward` (the horizontal part
    /// of the view direction in fly mode, so walking does not change height), in metres.
    pub fn translate_local(&mut self, right: f64, up: f64, forward: f64) {
        if right == 0.0 && up == 0.0 && forward == 0.0 {
            return;
        }
        self.moved = true;
        let d = direction(self.yaw, self.pitch);
        let flat = DVec3::new(d.x, 0.0, d.z).normalize_or(DVec3::NEG_Z);
        let r = flat.cross(DVec3::Y).normalize_or(DVec3::X);
        let fwd = match self.mode {
            NavMode::Fly => flat,
            NavMode::Orbit => d,
        };
        self.target += r * right + DVec3::Y * up + fwd * forward;
    }

    /// Pans in the image plane by `(dx, dy)` in units of the target distance (middle-drag in orbit
    /// mode): the target slides right and up with the view.
    pub fn pan(&mut self, dx: f64, dy: f64) {
        if dx == 0.0 && dy == 0.0 {
            return;
        }
        self.moved = true;
        let d = direction(self.yaw, self.pitch);
        let r = d.cross(DVec3::Y).normalize_or(DVec3::X);
        let u = r.cross(d);
        self.target += (r * dx + u * dy) * self.distance;
    }

    /// One frame of WASD/QE movement: `keys` says which of forward, back, left, right, down, up
    /// are held; `speed` in m/s, `dt` in seconds.
    pub fn fly_step(&mut self, keys: FlyKeys, speed: f64, dt: f64) {
        let axis = |pos: bool, neg: bool| f64::from(u8::from(pos)) - f64::from(u8::from(neg));
        let step = speed * dt;
        self.translate_local(
            axis(keys.right, keys.left) * step,
            axis(keys.up, keys.down) * step,
            axis(keys.forward, keys.back) * step,
        );
    }
}

/// Which movement keys are held.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FlyKeys {
    /// W.
    pub forward: bool,
    /// S.
    pub back: bool,
    /// A.
    pub left: bool,
    /// D.
    pub right: bool,
    /// Q.
    pub down: bool,
    /// E.
    pub up: bool,
}

impl FlyKeys {
    /// True if any key is held.
    pub fn any(&self) -> bool {
        self.forward || self.back || self.left || self.right || self.down || self.up
    }
}

fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    (a + PI).rem_euclid(TAU) - PI
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pose() -> Camera {
        Camera {
            position: [0.0, 1.7, 2.4],
            look_at: [0.2, 0.8, -1.2],
            up: [0.0, 1.0, 0.0],
            fov_y: 1.0,
        }
    }

    fn close(a: DVec3, b: DVec3, eps: f64) -> bool {
        (a - b).length() < eps
    }

    #[test]
    fn direction_follows_the_documented_convention() {
        assert!(close(direction(0.0, 0.0), DVec3::NEG_Z, 1e-12));
        // Counter-clockwise seen from above: from −Z a quarter turn goes to −X.
        assert!(close(
            direction(std::f64::consts::FRAC_PI_2, 0.0),
            DVec3::NEG_X,
            1e-12
        ));
        assert!(close(
            direction(0.0, std::f64::consts::FRAC_PI_4),
            DVec3::new(0.0, 1.0, -1.0).normalize(),
            1e-12
        ));
        let d = DVec3::new(0.3, -0.4, 0.5).normalize();
        let (y, p) = yaw_pitch(d);
        assert!(close(direction(y, p), d, 1e-12));
    }

    #[test]
    fn an_unmoved_controller_renders_the_scene_camera_exactly() {
        let c = CameraController::new(pose());
        assert_eq!(c.camera(), pose());
        // Its own parameters reproduce the same eye.
        assert!(close(c.eye(), DVec3::from(pose().position), 1e-12));
    }

    #[test]
    fn orbiting_keeps_the_target_and_distance_and_a_full_turn_returns() {
        let mut c = CameraController::new(pose());
        let d0 = c.distance();
        let e0 = c.eye();
        c.rotate(0.7, 0.2);
        let p = c.camera();
        let eye = DVec3::from(p.position);
        assert!(((eye - c.target()).length() - d0).abs() < 1e-12);
        assert_eq!(p.look_at, pose().look_at);
        assert!(!close(eye, e0, 1e-3));
        // Undo the pitch and make the yaw a full turn: back to the start.
        c.rotate(std::f64::consts::TAU - 0.7, -0.2);
        assert!(close(c.eye(), e0, 1e-9), "{:?} vs {:?}", c.eye(), e0);
    }

    #[test]
    fn dragging_right_in_orbit_moves_the_eye_to_its_right() {
        let mut c = CameraController::new(pose());
        let d = direction(c.angles().0, c.angles().1);
        let right = d.cross(DVec3::Y).normalize();
        let e0 = c.eye();
        c.rotate(0.05, 0.0);
        assert!((c.eye() - e0).dot(right) > 0.0);
    }

    #[test]
    fn pitch_is_clamped_short_of_the_pole() {
        let mut c = CameraController::new(pose());
        c.rotate(0.0, -10.0);
        assert!((c.angles().1 - MAX_PITCH).abs() < 1e-12);
        let p = c.camera();
        let f = (DVec3::from(p.look_at) - DVec3::from(p.position)).normalize();
        assert!(
            f.cross(DVec3::Y).length() > 0.01,
            "view direction must not be parallel to up"
        );
    }

    #[test]
    fn zoom_scales_the_distance_and_never_passes_the_target() {
        let mut c = CameraController::new(pose());
        let d0 = c.distance();
        c.zoom(2.0);
        assert!((c.distance() - d0 * 0.81).abs() < 1e-12);
        c.zoom(1000.0);
        assert_eq!(c.distance(), MIN_DISTANCE);
    }

    #[test]
    fn fly_turning_keeps_the_eye_and_walking_keeps_the_height() {
        let mut c = CameraController::new(pose());
        c.mode = NavMode::Fly;
        let e0 = c.eye();
        c.rotate(0.4, 0.1);
        assert!(close(c.eye(), e0, 1e-12));
        let (yaw, pitch) = c.angles();
        // W for 2 s at 1.5 m/s: 3 m along the horizontal view direction, height unchanged.
        let keys = FlyKeys {
            forward: true,
            ..Default::default()
        };
        c.fly_step(keys, 1.5, 2.0);
        let moved = c.eye() - e0;
        let d = direction(yaw, pitch);
        let flat = DVec3::new(d.x, 0.0, d.z).normalize();
        assert!(close(moved, flat * 3.0, 1e-9), "{moved:?}");
        // E lifts straight up; A goes left.
        let e1 = c.eye();
        c.fly_step(
            FlyKeys {
                up: true,
                left: true,
                ..Default::default()
            },
            1.0,
            1.0,
        );
        let m = c.eye() - e1;
        assert!((m.y - 1.0).abs() < 1e-12);
        assert!((m.dot(flat.cross(DVec3::Y)) + 1.0).abs() < 1e-12);
    }

    #[test]
    fn reset_returns_to_the_scene_camera_and_keeps_the_mode() {
        let mut c = CameraController::new(pose());
        c.mode = NavMode::Fly;
        c.rotate(1.0, 0.3);
        c.fly_step(
            FlyKeys {
                back: true,
                ..Default::default()
            },
            2.0,
            1.0,
        );
        c.pan(0.1, 0.1);
        c.reset();
        assert_eq!(c.camera(), pose());
        assert_eq!(c.mode, NavMode::Fly);
    }

    #[test]
    fn pan_moves_the_target_in_the_image_plane() {
        let mut c = CameraController::new(pose());
        let t0 = c.target();
        let d = direction(c.angles().0, c.angles().1);
        c.pan(0.5, 0.0);
        let m = c.target() - t0;
        assert!(m.dot(d).abs() < 1e-12);
        assert!((m.length() - 0.5 * c.distance()).abs() < 1e-12);
    }
}
