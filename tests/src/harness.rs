//! What the end-to-end tests share: the repository's fixtures, a renderer on the CI adapter, a
//! scene seen from straight above, one frame rendered as the scene says, and the floor point
//! each pixel sees from the documented camera model (not from the renderer).

use std::path::PathBuf;

use glam::DVec3;
use gonio_render::{
    Camera, FrameSettings, GpuOptions, OutputSettings, RenderedImage, Renderer, Scene,
};

/// A file of the repository, such as `fixtures/ies/valid/…`.
pub fn fixture(path: &str) -> Vec<u8> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    std::fs::read(root.join(path)).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// A renderer on the adapter CI uses: `WGPU_BACKEND` if set, else Vulkan (lavapipe).
pub fn renderer() -> Renderer {
    let backends = wgpu::Backends::from_env().unwrap_or(wgpu::Backends::VULKAN);
    Renderer::new(&GpuOptions {
        backends: Some(backends),
        ..Default::default()
    })
    .expect("a wgpu adapter (install mesa-vulkan-drivers, set WGPU_BACKEND=vulkan)")
}

/// An OBJ quad with corners `a`, `a + u`, `a + u + v`, `a + v` (its normal is u × v).
pub fn quad_obj(a: [f64; 3], u: [f64; 3], v: [f64; 3]) -> String {
    let p = |s: f64, t: f64| [0, 1, 2].map(|k| a[k] + s * u[k] + t * v[k]);
    let mut text = String::new();
    for c in [p(0.0, 0.0), p(1.0, 0.0), p(1.0, 1.0), p(0.0, 1.0)] {
        text += &format!("v {} {} {}\n", c[0], c[1], c[2]);
    }
    text + "f 1 2 3 4\n"
}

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
    /// The `[[light]]` tables, as TOML.
    pub lights: &'a str,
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
        t + self.lights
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

/// Where pixel (i, j)'s ray meets the floor y = 0.
pub fn floor_point(camera: &Camera, i: u32, j: u32, n: u32) -> DVec3 {
    let (eye, d) = pixel_ray(camera, i, j, n);
    eye - d * (eye.y / d.y)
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

/// Relative difference |a − b| / |b|.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}
