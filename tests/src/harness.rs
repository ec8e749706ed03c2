//! What the end-to-end tests share beyond gonio-testkit: a scene seen from straight above,
//! written as a scene file, one frame rendered as the scene says, and each pixel's ray from the
//! documented camera model (not from the renderer).

use glam::DVec3;
use gonio_render::{Camera, FrameSettings, OutputSettings, RenderedImage, Renderer, Scene};
use gonio_testkit::quad_obj;

/// A floor at y = 0 facing up, `side` metres square about the origin.
pub fn floor_obj(side: f64) -> String {
    let h = side / 2.0;
    quad_obj([-h, 0.0, h], [side, 0.0, 0.0], [0.0, 0.0, -side])
}

/// What a scene seen from above is made of.
pub struct TopDown<'a> {
    /// Camera height above the origin (m); it looks straight down, image top towards −Z.
    pub height: f64,
    /// Vertical field of view (degrees).
    pub fov_deg: f64,
    /// Picture side in pixels (a square picture, exposure EV 0).
    pub n: u32,
    /// More `[render]` keys, as TOML lines.
    pub render: &'a str,
    /// The OBJ files, one `[[model]]` each.
    pub models: &'a [&'a str],
    /// The lights, one `[[light]]` table each.
    pub lights: &'a [LightToml<'a>],
}

/// A `[[light]]` table: what the scene file says about a light, so that a test can take the
/// light's geometry from the same values the file was written from.
pub struct LightToml<'a> {
    /// Its name.
    pub name: &'a str,
    /// The key naming its distribution (`ies`, `ldt`) and the file.
    pub source: (&'a str, &'a str),
    /// Position (m).
    pub position: [f64; 3],
    /// Aim S, as written (the scene file normalises it).
    pub aim: [f64; 3],
    /// Orientation O, as written (made orthogonal to S on loading).
    pub orient: [f64; 3],
}

impl LightToml<'_> {
    /// The table's text.
    pub fn toml(&self) -> String {
        let v = |v: [f64; 3]| format!("[{:?}, {:?}, {:?}]", v[0], v[1], v[2]);
        format!(
            "[[light]]\nname = \"{}\"\n{} = \"{}\"\nposition = {}\naim = {}\norient = {}\n\n",
            self.name,
            self.source.0,
            self.source.1,
            v(self.position),
            v(self.aim),
            v(self.orient)
        )
    }

    /// Its frame, from the aim and orientation as written.
    pub fn frame(&self) -> LightFrame {
        LightFrame::new(DVec3::from(self.aim), DVec3::from(self.orient))
    }
}

impl TopDown<'_> {
    /// The scene file's text.
    pub fn toml(&self) -> String {
        let mut t = format!(
            "[camera]\nposition = [0.0, {}, 0.0]\nlook_at = [0.0, 0.0, 0.0]\nup = [0.0, 0.0, -1.0]\n\
             fov_y_deg = {}\n\n[render]\nwidth = {n}\nheight = {n}\nexposure_ev = 0\n{}\n",
            self.height,
            self.fov_deg,
            self.render,
            n = self.n
        );
        for m in self.models {
            t += &format!("[[model]]\npath = \"{m}\"\n\n");
        }
        for l in self.lights {
            t += &l.toml();
        }
        t
    }
}

/// One frame of `scene` as its file says, read back with its illuminance.
pub fn render(r: &Renderer, scene: &Scene) -> RenderedImage {
    let gpu = r.upload(scene, scene.desc.render.ldt_size).unwrap();
    r.render_image(
        &gpu,
        &FrameSettings::from_desc(&scene.desc),
        &OutputSettings::from_render(&scene.desc.render),
    )
    .unwrap()
}

/// The ray through the centre of pixel (i, j) of a square `n`-pixel picture: from the eye along
/// the documented camera model.
pub fn pixel_ray(camera: &Camera, i: u32, j: u32, n: u32) -> (DVec3, DVec3) {
    (
        DVec3::from(camera.position),
        DVec3::from(camera.pixel_ray(i, j, n, n)),
    )
}

/// A light's frame from its aim S and orientation O as written: φ is measured from O
/// counter-clockwise seen along S, i.e. towards O × S.
pub struct LightFrame {
    s: DVec3,
    o: DVec3,
    w: DVec3,
}

impl LightFrame {
    /// The frame of aim `s`, with `o` made orthogonal to it.
    pub fn new(s: DVec3, o: DVec3) -> LightFrame {
        let s = s.normalize();
        let o = (o - s * o.dot(s)).normalize();
        LightFrame {
            s,
            o,
            w: o.cross(s),
        }
    }

    /// (θ, φ) of the unit direction `dir`.
    pub fn angles(&self, dir: DVec3) -> (f64, f64) {
        let theta = dir.dot(self.s).clamp(-1.0, 1.0).acos();
        (theta, dir.dot(self.w).atan2(dir.dot(self.o)))
    }
}
