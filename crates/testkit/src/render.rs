//! The renderer the GPU tests run on, and what a pixel sees of the floor, rebuilt from the
//! documented camera model (`Camera::pixel_ray`) rather than from the renderer.

use glam::DVec3;
use gonio_render::{Camera, GpuOptions, RenderedImage, Renderer};

use crate::Sample;

/// A renderer on the adapter CI uses: `WGPU_BACKEND` if set, else Vulkan (lavapipe).
pub fn renderer() -> Renderer {
    renderer_with(GpuOptions::default())
}

/// [`renderer`] with other options (e.g. `timestamps`); the backends are CI's.
pub fn renderer_with(options: GpuOptions) -> Renderer {
    let backends = wgpu::Backends::from_env().unwrap_or(wgpu::Backends::VULKAN);
    Renderer::new(&GpuOptions {
        backends: Some(backends),
        ..options
    })
    .expect(
        "a wgpu adapter (apt-get install mesa-vulkan-drivers libvulkan1, set WGPU_BACKEND=vulkan)",
    )
}

/// Where the ray through the centre of pixel (i, j) of a `w × h` picture meets the floor y = 0.
pub fn floor_point(camera: &Camera, i: u32, j: u32, w: u32, h: u32) -> DVec3 {
    let eye = DVec3::from(camera.position);
    let d = DVec3::from(camera.pixel_ray(i, j, w, h));
    let t = -eye.y / d.y;
    DVec3::new(eye.x + t * d.x, 0.0, eye.z + t * d.z)
}

/// A pixel's floor point and how a point light reaches it.
#[derive(Clone, Copy, Debug)]
pub struct FloorHit {
    /// Column and row.
    pub pixel: (u32, u32),
    /// The floor point the pixel sees.
    pub point: DVec3,
    /// The unit direction from the light to that point.
    pub dir: DVec3,
    /// The squared distance from the light (m²).
    pub d2: f64,
    /// The cosine of the angle of incidence on the floor (its normal is +Y).
    pub cos_eps: f64,
}

/// Every pixel of a square `n`-pixel picture, row by row, with the floor point it sees and how
/// a light at `light` reaches it.
pub fn floor_hits(camera: &Camera, n: u32, light: DVec3) -> impl Iterator<Item = FloorHit> + '_ {
    (0..n).flat_map(move |j| {
        (0..n).map(move |i| {
            let point = floor_point(camera, i, j, n, n);
            let to_p = point - light;
            let dir = to_p.normalize();
            FloorHit {
                pixel: (i, j),
                point,
                dir,
                d2: to_p.length_squared(),
                cos_eps: -dir.y,
            }
        })
    })
}

/// Each hit's illuminance in `frame` (lux, its green channel: these tests' lights are white, so
/// every channel holds E) beside the independent values `want` gives for it.
pub fn lux_samples<const K: usize>(
    frame: &RenderedImage,
    hits: impl Iterator<Item = FloorHit>,
    mut want: impl FnMut(&FloorHit) -> [f64; K],
) -> Vec<Sample<K>> {
    hits.map(|h| {
        let (i, j) = h.pixel;
        Sample {
            pixel: h.pixel,
            gpu: f64::from(frame.illuminance.get(i, j)[1]),
            want: want(&h),
        }
    })
    .collect()
}
