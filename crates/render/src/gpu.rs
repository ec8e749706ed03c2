//! The wgpu renderer: device setup, the scene and display pipelines, GPU scenes and read-back.
//!
//! A [`Renderer`] owns the device and queue and the pipelines; it can render any number of
//! [`GpuScene`]s (the uploaded form of a [`Scene`]) into [`RenderTarget`]s, then display a target
//! through the tone-mapping pass into an offscreen texture or a window surface. Light edits go
//! through [`GpuScene::set_lights`], which only rewrites the light storage buffer.

use std::collections::HashMap;
use std::sync::Mutex;

use bytemuck::{Pod, Zeroable};
use wgpu::util::DeviceExt;

use crate::camera::Camera;
use crate::error::Error;
use crate::ldt::{Ldt, resample};
use crate::load::{Light, Scene};
use crate::scene::{Exposure, Shading, ToneCurve};

/// The WGSL of the scene pass (`shaders/scene.wgsl`).
pub const SCENE_WGSL: &str = include_str!("../../../shaders/scene.wgsl");
/// The WGSL of the display pass (`shaders/tonemap.wgsl`).
pub const TONEMAP_WGSL: &str = include_str!("../../../shaders/tonemap.wgsl");

/// Format of the HDR luminance and illuminance attachments (renderable and filterable everywhere).
pub const HDR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// Format of the LDT texture array when any LDT has colour.
pub const LDT_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// Format of the LDT texture array on GPUs when every LDT is monochrome (r = g = b in every
/// texel): one half float per texel, the same precision per channel as [`LDT_FORMAT`] at a
/// quarter of the memory and of the filtering work. Software adapters get `R32Float` instead
/// (see [`LdtStorage::Auto`]).
pub const LDT_FORMAT_MONO: wgpu::TextureFormat = wgpu::TextureFormat::R16Float;

/// How the LDT texture array stores its texels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LdtStorage {
    /// One channel when every LDT is monochrome, else [`LDT_FORMAT`]. The single channel is
    /// [`LDT_FORMAT_MONO`] on GPUs, where half floats filter at full rate, and `R32Float` on
    /// software adapters that can filter it (lavapipe): there the conversion from half floats is
    /// part of every texel the filter reads, and 32-bit texels are both cheaper and exact.
    #[default]
    Auto,
    /// Always [`LDT_FORMAT`] (for comparisons).
    Rgba,
    /// [`LDT_FORMAT_MONO`] when every LDT is monochrome, else [`LDT_FORMAT`] (for comparisons).
    MonoF16,
    /// `R32Float` when every LDT is monochrome and the device can filter 32-bit floats, else
    /// as [`LdtStorage::MonoF16`] (for comparisons).
    MonoF32,
    /// For comparisons: a monochrome array of `(size + 1)²` `Rgba32Float` texels each holding
    /// the four texels a bilinear lookup blends (clamp-to-edge), for a shader that filters by
    /// hand from one `textureLoad`. Needs `FLOAT32_FILTERABLE` to bind; else as
    /// [`LdtStorage::MonoF16`]. The shipped shader cannot read it.
    Corners,
}

impl LdtStorage {
    fn format(self, ldts: &[Ldt], renderer: &Renderer) -> wgpu::TextureFormat {
        let mono = ldts
            .iter()
            .all(|l| l.texels().iter().all(|c| c[0] == c[1] && c[1] == c[2]));
        let f32_filterable = renderer
            .device
            .features()
            .contains(wgpu::Features::FLOAT32_FILTERABLE);
        let software = renderer.adapter.get_info().device_type == wgpu::DeviceType::Cpu;
        if !mono || self == LdtStorage::Rgba {
            return LDT_FORMAT;
        }
        match self {
            LdtStorage::Auto if software && f32_filterable => wgpu::TextureFormat::R32Float,
            LdtStorage::MonoF32 if f32_filterable => wgpu::TextureFormat::R32Float,
            LdtStorage::Corners if f32_filterable => wgpu::TextureFormat::Rgba32Float,
            _ => LDT_FORMAT_MONO,
        }
    }
}

/// Whether the LDT array `format` holds one channel (the shader then reads red for all three).
fn single_channel(format: wgpu::TextureFormat) -> bool {
    matches!(
        format,
        wgpu::TextureFormat::R16Float | wgpu::TextureFormat::R32Float
    )
}
/// Format of the offscreen display image (8-bit sRGB).
pub const LDR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// A light as the GPU sees it (80 bytes): the frame as three axes, for tests and tools. What the
/// storage buffer holds is the smaller record made from it (48 bytes, the shader's `Light`).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct GpuLight {
    /// Position, metres.
    pub position: [f32; 3],
    /// LDT layer, −1 for none.
    pub layer: i32,
    /// S, unit.
    pub aim: [f32; 3],
    /// 1 = on.
    pub enabled: u32,
    /// O, unit, ⟂ S.
    pub orient: [f32; 3],
    /// cos θ of the light's reach: where cos θ is below this, every texel the LDT lookup could
    /// read is zero, so the shader skips the light exactly. −2 = reaches everywhere (the value
    /// [`GpuLight::from_light`] gives; the GPU scene fills it in from its LDT layer).
    pub cos_reach: f32,
    /// O × S.
    pub side: [f32; 3],
    /// Padding.
    pub _pad1: f32,
    /// Candela per channel for an LDT value of 1.
    pub colour: [f32; 3],
    /// Padding.
    pub _pad2: f32,
}

impl GpuLight {
    /// Packs a light for the GPU.
    pub fn from_light(l: &Light) -> GpuLight {
        let (s, o, p) = l.frame();
        let f = |v: [f64; 3]| v.map(|c| c as f32);
        GpuLight {
            position: f(l.position),
            layer: l.ldt.map_or(-1, |k| k as i32),
            aim: f(s),
            enabled: u32::from(l.enabled && l.intensity > 0.0),
            orient: f(o),
            cos_reach: -2.0,
            side: f(p),
            _pad1: 0.0,
            colour: l.colour(),
            _pad2: 0.0,
        }
    }
}

/// The light as the shader reads it (48 bytes; the shader's `Light`), made from a [`GpuLight`].
///
/// It is smaller than [`GpuLight`] on purpose: on lavapipe every component a fragment reads from
/// the light buffer costs a loop over the SIMD lanes, and those reads were a third of the LDT
/// lookup's cost. The frame travels as one quaternion (4 components instead of S, O and O × S,
/// 9), and "off" is a negative layer, so the goniometric path reads 5 components more than a
/// point light instead of 11.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
struct ShaderLight {
    position: [f32; 3],
    /// Texture-array layer: 0 is the isotropic layer (all ones), LDT k is layer k + 1; −1 = off.
    layer: i32,
    /// Unit quaternion (x, y, z, w) turning the local axes (O, S × O, S) into world axes.
    frame: [f32; 4],
    colour: [f32; 3],
    cos_reach: f32,
}

impl ShaderLight {
    fn from_gpu(g: &GpuLight) -> ShaderLight {
        let v = |a: [f32; 3]| glam::DVec3::from(a.map(f64::from));
        let (o, s) = (v(g.orient), v(g.aim));
        // (O, S × O, S) is right-handed (O × (S × O) = S for unit O ⟂ S), so it is a rotation.
        let q = glam::DQuat::from_mat3(&glam::DMat3::from_cols(o, s.cross(o), s)).normalize();
        ShaderLight {
            position: g.position,
            layer: if g.enabled == 0 { -1 } else { g.layer + 1 },
            frame: [q.x as f32, q.y as f32, q.z as f32, q.w as f32],
            colour: g.colour,
            cos_reach: g.cos_reach,
        }
    }
}

fn shader_lights(lights: &[GpuLight]) -> Vec<ShaderLight> {
    lights.iter().map(ShaderLight::from_gpu).collect()
}

#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct Globals {
    view_proj: [[f32; 4]; 4],
    camera_pos: [f32; 3],
    light_count: u32,
    ambient: f32,
    /// 1 when the LDT array is single-channel ([`LDT_FORMAT_MONO`] or `R32Float`).
    mono: u32,
    _pad: [f32; 2],
}

const MAX_BANDS: usize = 16;

#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct DisplayParams {
    exposure: f32,
    mode: u32,
    encode_srgb: u32,
    band_count: u32,
    log2_lux_min: f32,
    log2_step: f32,
    _pad: [f32; 2],
    palette: [[f32; 4]; MAX_BANDS + 1],
}

/// What to draw for one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameSettings {
    /// The camera.
    pub camera: Camera,
    /// Shading model.
    pub shading: Shading,
    /// Ambient luminance of a white surface, cd/m².
    pub ambient_cd_m2: f64,
}

/// How a rendered frame becomes a displayable image.
#[derive(Debug, Clone, PartialEq)]
pub enum Display {
    /// Exposure then a tone curve, for a picture.
    Tone {
        /// Exposure value, EV100 (see [`Exposure::Ev100`]).
        ev100: f64,
        /// The tone curve.
        curve: ToneCurve,
    },
    /// Illuminance mapped to false colour bands.
    FalseColour(crate::false_colour::Scale),
}

/// The size and look of an offscreen image.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutputSettings {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Exposure (metered or fixed).
    pub exposure: Exposure,
    /// Tone curve.
    pub tone_curve: ToneCurve,
    /// Show illuminance in false colour (with a legend) instead of the tone-mapped picture.
    pub false_colour: Option<crate::false_colour::FalseColour>,
}

impl OutputSettings {
    /// The settings of a scene's `[render]` table.
    pub fn from_render(r: &crate::scene::RenderSettings) -> OutputSettings {
        OutputSettings {
            width: r.width,
            height: r.height,
            exposure: r.exposure,
            tone_curve: r.tone_curve,
            false_colour: None,
        }
    }
}

impl FrameSettings {
    /// The camera and shading of a scene file.
    pub fn from_desc(desc: &crate::scene::SceneDesc) -> FrameSettings {
        FrameSettings {
            camera: desc.camera,
            shading: desc.render.shading,
            ambient_cd_m2: desc.render.ambient_cd_m2,
        }
    }
}

/// Adapter choice.
#[derive(Debug, Clone, Default)]
pub struct GpuOptions {
    /// Backends to try; `None` honours `WGPU_BACKEND` and otherwise tries all.
    pub backends: Option<wgpu::Backends>,
    /// Prefer a discrete GPU (`HighPerformance`) or an integrated one.
    pub power_preference: wgpu::PowerPreference,
}

/// The HDR attachments (and depth) one frame renders into.
pub struct RenderTarget {
    width: u32,
    height: u32,
    hdr: wgpu::Texture,
    lux: wgpu::Texture,
    hdr_view: wgpu::TextureView,
    lux_view: wgpu::TextureView,
    depth_view: wgpu::TextureView,
}

impl RenderTarget {
    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }
    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }
    /// The luminance attachment (cd/m², [`HDR_FORMAT`]).
    pub fn luminance_texture(&self) -> &wgpu::Texture {
        &self.hdr
    }
    /// The illuminance attachment (lux, [`HDR_FORMAT`]).
    pub fn illuminance_texture(&self) -> &wgpu::Texture {
        &self.lux
    }
}

/// A scene uploaded to the GPU.
pub struct GpuScene {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
    materials: wgpu::Buffer,
    lights: wgpu::Buffer,
    light_capacity: usize,
    light_count: u32,
    ldt_texture: wgpu::Texture,
    ldt_size: u32,
    ldt_layers: u32,
    /// [`GpuLight::cos_reach`] of each LDT layer.
    ldt_reach: Vec<f32>,
    /// The distributions as given, kept to rebuild the array when one changes its storage.
    ldts: Vec<Ldt>,
    ldt_storage: LdtStorage,
    /// What the light buffer holds, kept to refill `cos_reach` when an LDT changes.
    packed_lights: Vec<GpuLight>,
    globals: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    triangles: usize,
}

impl GpuScene {
    /// Number of triangles drawn.
    pub fn triangle_count(&self) -> usize {
        self.triangles
    }
    /// Side of the LDT texture array.
    pub fn ldt_size(&self) -> u32 {
        self.ldt_size
    }
    /// Number of lights in the buffer.
    pub fn light_count(&self) -> usize {
        self.light_count as usize
    }

    /// Rewrites the light storage buffer from `lights` (grown if there are more lights than
    /// before). Light `ldt` indices must be below the number of uploaded LDT layers.
    pub fn set_lights(&mut self, renderer: &Renderer, lights: &[Light]) -> Result<(), Error> {
        if let Some(l) = lights
            .iter()
            .find(|l| l.ldt.is_some_and(|k| k as u32 >= self.ldt_layers))
        {
            return Err(Error::Invalid {
                what: format!("light \"{}\"", l.name),
                message: format!(
                    "LDT index {:?} but only {} LDTs are uploaded",
                    l.ldt, self.ldt_layers
                ),
            });
        }
        let data = pack_lights(lights, &self.ldt_reach);
        if lights.len() > self.light_capacity {
            self.lights = renderer
                .device
                .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("lights"),
                    contents: bytemuck::cast_slice(&shader_lights(&data)),
                    usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
                });
            self.light_capacity = lights.len();
            self.rebind(renderer);
        } else {
            renderer.queue.write_buffer(
                &self.lights,
                0,
                bytemuck::cast_slice(&shader_lights(&data)),
            );
        }
        self.light_count = lights.len() as u32;
        self.packed_lights = data;
        Ok(())
    }

    /// Refills the lights' `cos_reach` from `ldt_reach` after an LDT changed.
    fn refresh_reach(&mut self, renderer: &Renderer) {
        for l in &mut self.packed_lights {
            l.cos_reach = layer_reach(&self.ldt_reach, l.layer);
        }
        renderer.queue.write_buffer(
            &self.lights,
            0,
            bytemuck::cast_slice(&shader_lights(&self.packed_lights)),
        );
    }

    /// Replaces the distribution in texture-array layer `layer` (e.g. the viewer picked another
    /// file for a light, or a watched file changed); it is resampled to [`GpuScene::ldt_size`].
    pub fn set_ldt(&mut self, renderer: &Renderer, layer: usize, ldt: &Ldt) -> Result<(), Error> {
        if layer as u32 >= self.ldt_layers {
            return Err(Error::Invalid {
                what: "LDT layer".into(),
                message: format!(
                    "{layer} but only {} layers exist; use set_ldts to add",
                    self.ldt_layers
                ),
            });
        }
        let mut ldts = std::mem::take(&mut self.ldts);
        ldts[layer] = ldt.clone();
        if self.ldt_storage.format(&ldts, renderer) != self.ldt_texture.format() {
            // A colour LDT into a single-channel array (or the last colour one replaced).
            let size = self.ldt_size;
            return self.set_ldts(renderer, &ldts, size);
        }
        self.ldt_reach[layer] = write_ldt_layer(
            &renderer.queue,
            &self.ldt_texture,
            self.ldt_size,
            layer as u32 + 1,
            &resample(ldt, self.ldt_size),
        );
        self.ldts = ldts;
        self.refresh_reach(renderer);
        Ok(())
    }

    /// Replaces all distributions (the texture array is rebuilt at `size`).
    pub fn set_ldts(&mut self, renderer: &Renderer, ldts: &[Ldt], size: u32) -> Result<(), Error> {
        (self.ldt_texture, self.ldt_reach) =
            create_ldt_array(renderer, ldts, size, self.ldt_storage)?;
        self.ldts = ldts.to_vec();
        self.ldt_size = size;
        self.ldt_layers = ldts.len() as u32;
        self.rebind(renderer);
        self.refresh_reach(renderer);
        Ok(())
    }

    fn rebind(&mut self, renderer: &Renderer) {
        self.bind_group = renderer.scene_bind_group(
            &self.globals,
            &self.lights,
            &self.materials,
            &self.ldt_texture,
        );
    }
}

fn pack_lights(lights: &[Light], reach: &[f32]) -> Vec<GpuLight> {
    let mut data: Vec<GpuLight> = lights
        .iter()
        .map(|l| {
            let mut g = GpuLight::from_light(l);
            g.cos_reach = layer_reach(reach, g.layer);
            g
        })
        .collect();
    if data.is_empty() {
        // A storage binding must not be empty; the shader reads light_count = 0 entries of it.
        data.push(GpuLight::zeroed());
    }
    data
}

/// The reach of layer `layer` (−2, everywhere, for a light without an LDT).
fn layer_reach(reach: &[f32], layer: i32) -> f32 {
    usize::try_from(layer)
        .ok()
        .and_then(|k| reach.get(k).copied())
        .unwrap_or(-2.0)
}

/// cos θ of the largest polar angle at which a bilinear lookup of this `size × size` layer (as
/// uploaded, in half floats) can return anything but zero: −2 if that is everywhere, 2 if the
/// layer is black.
///
/// A lookup at radius ρ = ½θ/π from the centre reads the four texels whose centres are within one
/// texel of it in s and t, so within √2 texels; if no non-zero texel lies that close, the result is
/// exactly zero. One more texel of margin covers the f32 rounding of the shader's θ. Texels beyond
/// ρ = ½ + √2 texels (the corners, θ > π) are never read and do not count.
pub fn cos_reach(texels_f16: &[[half::f16; 3]], size: u32) -> f32 {
    let n = f64::from(size);
    let margin = (std::f64::consts::SQRT_2 + 1.0) / n;
    let mut rho_max = f64::NEG_INFINITY;
    for (k, t) in texels_f16.iter().enumerate() {
        if t.iter().all(|v| v.to_f32() == 0.0) {
            continue;
        }
        let (i, j) = ((k as u32 % size) as f64, (k as u32 / size) as f64);
        let rho = ((i + 0.5) / n - 0.5).hypot((j + 0.5) / n - 0.5);
        if rho <= 0.5 + margin {
            rho_max = rho_max.max(rho);
        }
    }
    if rho_max == f64::NEG_INFINITY {
        return 2.0;
    }
    let theta = 2.0 * std::f64::consts::PI * (rho_max + margin);
    if theta >= std::f64::consts::PI {
        -2.0
    } else {
        theta.cos() as f32
    }
}

/// Uploads one layer of `size × size` linear texels; returns its [`cos_reach`].
fn write_ldt_layer(
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
    size: u32,
    layer: u32,
    linear: &[[f32; 3]],
) -> f32 {
    let texels: Vec<[half::f16; 3]> = linear.iter().map(|c| c.map(half::f16::from_f32)).collect();
    let one = half::f16::ONE;
    let format = texture.format();
    let mut side = size;
    let (data, bytes_per_texel, reach): (Vec<u8>, u32, f32) = match format {
        wgpu::TextureFormat::Rgba32Float => {
            side = size + 1;
            let n = size as i64;
            let at = |i: i64, j: i64| {
                let (i, j) = (i.clamp(0, n - 1), j.clamp(0, n - 1));
                linear[(j * n + i) as usize][0]
            };
            let mut data = Vec::with_capacity((side * side * 16) as usize);
            for j in 0..=n {
                for i in 0..=n {
                    for v in [at(i - 1, j - 1), at(i, j - 1), at(i - 1, j), at(i, j)] {
                        data.extend(v.to_le_bytes());
                    }
                }
            }
            (data, 16, cos_reach(&texels, size))
        }
        wgpu::TextureFormat::R32Float => {
            // The reach must see every texel that is non-zero in f32, also those that would
            // round to zero in half precision.
            let tiny = half::f16::from_bits(1);
            let nonzero: Vec<[half::f16; 3]> = linear
                .iter()
                .map(|c| {
                    c.map(|v| match (v == 0.0, half::f16::from_f32(v)) {
                        (false, h) if h.to_f32() == 0.0 => tiny,
                        (_, h) => h,
                    })
                })
                .collect();
            let data = linear.iter().flat_map(|c| c[0].to_le_bytes()).collect();
            (data, 4, cos_reach(&nonzero, size))
        }
        f if f == LDT_FORMAT_MONO => {
            let data = texels.iter().flat_map(|c| c[0].to_le_bytes()).collect();
            (data, 2, cos_reach(&texels, size))
        }
        _ => {
            let data = texels
                .iter()
                .flat_map(|c| [c[0], c[1], c[2], one])
                .flat_map(half::f16::to_le_bytes)
                .collect();
            (data, 8, cos_reach(&texels, size))
        }
    };
    queue.write_texture(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: 0,
            origin: wgpu::Origin3d {
                x: 0,
                y: 0,
                z: layer,
            },
            aspect: wgpu::TextureAspect::All,
        },
        &data,
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(side * bytes_per_texel),
            rows_per_image: Some(side),
        },
        wgpu::Extent3d {
            width: side,
            height: side,
            depth_or_array_layers: 1,
        },
    );
    reach
}

fn create_ldt_array(
    renderer: &Renderer,
    ldts: &[Ldt],
    size: u32,
    storage: LdtStorage,
) -> Result<(wgpu::Texture, Vec<f32>), Error> {
    let max = renderer.device.limits().max_texture_dimension_2d;
    if size < 2 || size > max {
        return Err(Error::Invalid {
            what: "LDT size".into(),
            message: format!("{size}; expected 2..={max}"),
        });
    }
    // Layer 0 holds ones: a light without an LDT looks it up like any other (one code path, no
    // branch per light), and gets exactly 1 (every bilinear weight of ones sums to 1).
    let layers = ldts.len() as u32 + 1;
    let max_layers = renderer.device.limits().max_texture_array_layers;
    if layers > max_layers {
        return Err(Error::Invalid {
            what: "number of LDTs".into(),
            message: format!(
                "{}; this adapter holds at most {} in one texture array",
                layers - 1,
                max_layers - 1
            ),
        });
    }
    let format = storage.format(ldts, renderer);
    let side = size + u32::from(format == wgpu::TextureFormat::Rgba32Float);
    let texture = renderer.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("ldt array"),
        size: wgpu::Extent3d {
            width: side,
            height: side,
            depth_or_array_layers: layers,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    let ones = vec![[1.0f32; 3]; (size * size) as usize];
    write_ldt_layer(&renderer.queue, &texture, size, 0, &ones);
    let reach = ldts
        .iter()
        .enumerate()
        .map(|(k, ldt)| {
            write_ldt_layer(
                &renderer.queue,
                &texture,
                size,
                k as u32 + 1,
                &resample(ldt, size),
            )
        })
        .collect();
    Ok((texture, reach))
}

/// Linear HDR pixels read back from a [`RenderTarget`], row-major from the top-left.
#[derive(Debug, Clone, PartialEq)]
pub struct HdrImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// RGBA per pixel; alpha is 1 where geometry was drawn and 0 on the background.
    pub pixels: Vec<[f32; 4]>,
}

impl HdrImage {
    /// The pixel in column `x`, row `y`.
    pub fn get(&self, x: u32, y: u32) -> [f32; 4] {
        self.pixels[(y * self.width + x) as usize]
    }
}

/// A finished frame: physical buffers and the displayable picture.
#[derive(Debug, Clone)]
pub struct RenderedImage {
    /// Luminance towards the camera, cd/m² per channel.
    pub luminance: HdrImage,
    /// Direct illuminance at the visible surface, lux per channel.
    pub illuminance: HdrImage,
    /// The displayed image, 8-bit sRGB RGBA, row-major from the top-left (with the legend drawn
    /// in for false colour).
    pub rgba8: Vec<u8>,
    /// The exposure used, EV100 (the metered value when the exposure was automatic).
    pub ev100: f64,
}

/// Owns the GPU and the pipelines.
pub struct Renderer {
    instance: wgpu::Instance,
    adapter: wgpu::Adapter,
    device: wgpu::Device,
    queue: wgpu::Queue,
    scene_layout: wgpu::BindGroupLayout,
    scene_pipelines: [wgpu::RenderPipeline; 3],
    display_layout: wgpu::BindGroupLayout,
    display_pipelines: Mutex<HashMap<wgpu::TextureFormat, wgpu::RenderPipeline>>,
    sampler: wgpu::Sampler,
}

/// The backends selected by `WGPU_BACKEND` (e.g. `vulkan`, `gl`), or all.
pub fn backends_from_env() -> wgpu::Backends {
    wgpu::Backends::from_env().unwrap_or(wgpu::Backends::all())
}

/// A wgpu instance for `backends` (use [`backends_from_env`] to honour `WGPU_BACKEND`). Create
/// window surfaces from it, then pass it to [`Renderer::with_instance`].
pub fn create_instance(backends: wgpu::Backends) -> wgpu::Instance {
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle().with_env();
    desc.backends = backends;
    wgpu::Instance::new(desc)
}

impl Renderer {
    /// A renderer on any adapter: `WGPU_BACKEND` is honoured, no surface is needed.
    pub fn new(options: &GpuOptions) -> Result<Renderer, Error> {
        let backends = options.backends.unwrap_or_else(backends_from_env);
        let instance = create_instance(backends);
        pollster::block_on(Renderer::with_instance(
            instance,
            None,
            options.power_preference,
        ))
    }

    /// A renderer on an adapter of `instance` that can present to `surface` (for a window).
    pub async fn with_instance(
        instance: wgpu::Instance,
        surface: Option<&wgpu::Surface<'_>>,
        power_preference: wgpu::PowerPreference,
    ) -> Result<Renderer, Error> {
        let adapter = instance
            .request_adapter(&wgpu::RequestAdapterOptions {
                power_preference,
                force_fallback_adapter: false,
                compatible_surface: surface,
                apply_limit_buckets: false,
            })
            .await
            .map_err(|_| Error::NoAdapter {
                backend: match std::env::var("WGPU_BACKEND") {
                    Ok(b) => format!(" for WGPU_BACKEND={b}"),
                    Err(_) => String::new(),
                },
            })?;
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("gonio"),
                // Where present: monochrome LDTs then filter as `R32Float` on software adapters.
                required_features: adapter.features() & wgpu::Features::FLOAT32_FILTERABLE,
                required_limits: adapter.limits(),
                experimental_features: wgpu::ExperimentalFeatures::disabled(),
                memory_hints: wgpu::MemoryHints::Performance,
                trace: wgpu::Trace::Off,
            })
            .await
            .map_err(|e| Error::Gpu(format!("cannot open the adapter: {e}")))?;
        Ok(Renderer::from_parts(instance, adapter, device, queue))
    }

    /// Builds the pipelines on an existing device (e.g. one opened with extra features, such as
    /// `TIMESTAMP_QUERY` for the timestamps of [`Renderer::record_render`]).
    pub fn from_parts(
        instance: wgpu::Instance,
        adapter: wgpu::Adapter,
        device: wgpu::Device,
        queue: wgpu::Queue,
    ) -> Renderer {
        Renderer::from_parts_with_scene_shader(instance, adapter, device, queue, SCENE_WGSL)
    }

    /// Like [`Renderer::from_parts`], with `scene_wgsl` in place of `shaders/scene.wgsl`. It must
    /// keep that shader's bindings, entry points and `SHADING` constant; this exists so that the
    /// benchmarks can time variants of the lookup against the real pipelines.
    pub fn from_parts_with_scene_shader(
        instance: wgpu::Instance,
        adapter: wgpu::Adapter,
        device: wgpu::Device,
        queue: wgpu::Queue,
        scene_wgsl: &str,
    ) -> Renderer {
        let entry = |binding, visibility, ty| wgpu::BindGroupLayoutEntry {
            binding,
            visibility,
            ty,
            count: None,
        };
        let storage = wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only: true },
            has_dynamic_offset: false,
            min_binding_size: None,
        };
        let uniform = wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: false,
            min_binding_size: None,
        };
        let vf = wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT;
        let fs = wgpu::ShaderStages::FRAGMENT;
        let scene_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("scene"),
            entries: &[
                entry(0, vf, uniform),
                entry(1, fs, storage),
                entry(2, fs, storage),
                entry(
                    3,
                    fs,
                    wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2Array,
                        multisampled: false,
                    },
                ),
                entry(
                    4,
                    fs,
                    wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                ),
            ],
        });
        let display_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("display"),
            entries: &[
                entry(0, fs, uniform),
                entry(
                    1,
                    fs,
                    wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: false },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                ),
                entry(
                    2,
                    fs,
                    wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: false },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                ),
            ],
        });
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("scene.wgsl"),
            source: wgpu::ShaderSource::Wgsl(scene_wgsl.into()),
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("scene"),
            bind_group_layouts: &[Some(&scene_layout)],
            immediate_size: 0,
        });
        let attributes = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Uint32];
        let make = |mode: f64| {
            let constants = [("SHADING", mode)];
            let options = wgpu::PipelineCompilationOptions {
                constants: &constants,
                zero_initialize_workgroup_memory: false,
            };
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("scene"),
                layout: Some(&layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some("vs_main"),
                    compilation_options: options.clone(),
                    buffers: &[Some(wgpu::VertexBufferLayout {
                        array_stride: std::mem::size_of::<crate::mesh::Vertex>() as u64,
                        step_mode: wgpu::VertexStepMode::Vertex,
                        attributes: &attributes,
                    })],
                },
                primitive: wgpu::PrimitiveState {
                    cull_mode: None,
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(true),
                    // Reversed depth: nearer is larger.
                    depth_compare: Some(wgpu::CompareFunction::Greater),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: Default::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some("fs_main"),
                    compilation_options: options,
                    targets: &[Some(HDR_FORMAT.into()), Some(HDR_FORMAT.into())],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let scene_pipelines = [make(0.0), make(1.0), make(2.0)];
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("ldt"),
            address_mode_u: wgpu::AddressMode::ClampToEdge,
            address_mode_v: wgpu::AddressMode::ClampToEdge,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        Renderer {
            instance,
            adapter,
            device,
            queue,
            scene_layout,
            scene_pipelines,
            display_layout,
            display_pipelines: Mutex::new(HashMap::new()),
            sampler,
        }
    }

    /// The adapter in use (name, backend, driver).
    pub fn adapter_info(&self) -> wgpu::AdapterInfo {
        self.adapter.get_info()
    }
    /// A one-line description of the adapter, e.g. `llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan, Cpu)`.
    pub fn adapter_summary(&self) -> String {
        let i = self.adapter_info();
        format!(
            "{} ({:?}, {:?}{})",
            i.name,
            i.backend,
            i.device_type,
            if i.driver_info.is_empty() {
                String::new()
            } else {
                format!(", {}", i.driver_info)
            }
        )
    }
    /// The wgpu instance (for creating surfaces).
    pub fn instance(&self) -> &wgpu::Instance {
        &self.instance
    }
    /// The adapter.
    pub fn adapter(&self) -> &wgpu::Adapter {
        &self.adapter
    }
    /// The device.
    pub fn device(&self) -> &wgpu::Device {
        &self.device
    }
    /// The queue.
    pub fn queue(&self) -> &wgpu::Queue {
        &self.queue
    }

    fn scene_bind_group(
        &self,
        globals: &wgpu::Buffer,
        lights: &wgpu::Buffer,
        materials: &wgpu::Buffer,
        ldt: &wgpu::Texture,
    ) -> wgpu::BindGroup {
        let view = ldt.create_view(&wgpu::TextureViewDescriptor {
            dimension: Some(wgpu::TextureViewDimension::D2Array),
            ..Default::default()
        });
        self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("scene"),
            layout: &self.scene_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: globals.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: lights.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: materials.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: wgpu::BindingResource::TextureView(&view),
                },
                wgpu::BindGroupEntry {
                    binding: 4,
                    resource: wgpu::BindingResource::Sampler(&self.sampler),
                },
            ],
        })
    }

    /// Uploads a scene: geometry, materials, lights and every LDT resampled to `ldt_size`.
    pub fn upload(&self, scene: &Scene, ldt_size: u32) -> Result<GpuScene, Error> {
        self.upload_with(scene, ldt_size, LdtStorage::Auto)
    }

    /// [`Renderer::upload`] with a choice of LDT storage.
    pub fn upload_with(
        &self,
        scene: &Scene,
        ldt_size: u32,
        ldt_storage: LdtStorage,
    ) -> Result<GpuScene, Error> {
        let mesh = &scene.mesh;
        // Empty buffers are not allowed; a scene without geometry draws nothing.
        let vertices: &[u8] = if mesh.vertices.is_empty() {
            &[0u8; 28]
        } else {
            bytemuck::cast_slice(&mesh.vertices)
        };
        let indices: &[u8] = if mesh.indices.is_empty() {
            &[0u8; 12]
        } else {
            bytemuck::cast_slice(&mesh.indices)
        };
        let init = |label, contents, usage| {
            self.device
                .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some(label),
                    contents,
                    usage,
                })
        };
        let vertices = init("vertices", vertices, wgpu::BufferUsages::VERTEX);
        let indices = init("indices", indices, wgpu::BufferUsages::INDEX);
        let materials = init(
            "materials",
            bytemuck::cast_slice(&mesh.materials),
            wgpu::BufferUsages::STORAGE,
        );
        let (ldt_texture, ldt_reach) = create_ldt_array(self, &scene.ldts, ldt_size, ldt_storage)?;
        let light_data = pack_lights(&scene.lights, &ldt_reach);
        let lights = init(
            "lights",
            bytemuck::cast_slice(&shader_lights(&light_data)),
            wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        );
        let globals = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("globals"),
            size: std::mem::size_of::<Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = self.scene_bind_group(&globals, &lights, &materials, &ldt_texture);
        Ok(GpuScene {
            vertices,
            indices,
            index_count: mesh.indices.len() as u32,
            materials,
            lights,
            light_capacity: light_data.len(),
            light_count: scene.lights.len() as u32,
            ldt_texture,
            ldt_size,
            ldt_layers: scene.ldts.len() as u32,
            ldt_reach,
            ldts: scene.ldts.clone(),
            ldt_storage,
            packed_lights: light_data,
            globals,
            bind_group,
            triangles: mesh.triangle_count(),
        })
    }

    /// Creates the attachments for `width × height` frames.
    pub fn create_target(&self, width: u32, height: u32) -> Result<RenderTarget, Error> {
        let max = self.device.limits().max_texture_dimension_2d;
        if width == 0 || height == 0 || width > max || height > max {
            return Err(Error::Invalid {
                what: "image size".into(),
                message: format!("{width}×{height}; expected 1..={max} per side"),
            });
        }
        let make = |label, format, usage| {
            self.device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: wgpu::Extent3d {
                    width,
                    height,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let usage = wgpu::TextureUsages::RENDER_ATTACHMENT
            | wgpu::TextureUsages::TEXTURE_BINDING
            | wgpu::TextureUsages::COPY_SRC;
        let hdr = make("luminance", HDR_FORMAT, usage);
        let lux = make("illuminance", HDR_FORMAT, usage);
        let depth = make(
            "depth",
            DEPTH_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        );
        Ok(RenderTarget {
            width,
            height,
            hdr_view: hdr.create_view(&Default::default()),
            lux_view: lux.create_view(&Default::default()),
            depth_view: depth.create_view(&Default::default()),
            hdr,
            lux,
        })
    }

    /// Records and submits the scene pass into `target`.
    pub fn render(&self, scene: &GpuScene, frame: &FrameSettings, target: &RenderTarget) {
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("scene"),
            });
        self.record_render(&mut encoder, scene, frame, target, None);
        self.queue.submit([encoder.finish()]);
    }

    /// Records the scene pass into `encoder` (the caller submits), optionally writing GPU
    /// timestamps at the start and end of the pass (for benchmarks).
    ///
    /// The frame's camera goes into the scene's uniform buffer through the queue, so record at
    /// most one render of a given [`GpuScene`] per submission.
    pub fn record_render(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        scene: &GpuScene,
        frame: &FrameSettings,
        target: &RenderTarget,
        timestamp_writes: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let globals = Globals {
            view_proj: frame
                .camera
                .view_proj(target.width, target.height)
                .to_cols_array_2d(),
            camera_pos: frame.camera.position.map(|c| c as f32),
            light_count: scene.light_count,
            ambient: frame.ambient_cd_m2 as f32,
            mono: u32::from(single_channel(scene.ldt_texture.format())),
            _pad: [0.0; 2],
        };
        self.queue
            .write_buffer(&scene.globals, 0, bytemuck::bytes_of(&globals));
        {
            let clear = |view| {
                Some(wgpu::RenderPassColorAttachment {
                    view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                        store: wgpu::StoreOp::Store,
                    },
                })
            };
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("scene"),
                color_attachments: &[clear(&target.hdr_view), clear(&target.lux_view)],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &target.depth_view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(0.0),
                        store: wgpu::StoreOp::Discard,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            if scene.index_count > 0 {
                let mode = match frame.shading {
                    Shading::Physical => 0,
                    Shading::Paper => 1,
                    Shading::Point => 2,
                };
                pass.set_pipeline(&self.scene_pipelines[mode]);
                pass.set_bind_group(0, &scene.bind_group, &[]);
                pass.set_vertex_buffer(0, scene.vertices.slice(..));
                pass.set_index_buffer(scene.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..scene.index_count, 0, 0..1);
            }
        }
    }

    fn display_pipeline(&self, format: wgpu::TextureFormat) -> wgpu::RenderPipeline {
        let mut cache = self
            .display_pipelines
            .lock()
            .unwrap_or_else(|p| p.into_inner());
        cache
            .entry(format)
            .or_insert_with(|| {
                let module = self
                    .device
                    .create_shader_module(wgpu::ShaderModuleDescriptor {
                        label: Some("tonemap.wgsl"),
                        source: wgpu::ShaderSource::Wgsl(TONEMAP_WGSL.into()),
                    });
                let layout = self
                    .device
                    .create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                        label: Some("display"),
                        bind_group_layouts: &[Some(&self.display_layout)],
                        immediate_size: 0,
                    });
                self.device
                    .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                        label: Some("display"),
                        layout: Some(&layout),
                        vertex: wgpu::VertexState {
                            module: &module,
                            entry_point: Some("vs_main"),
                            compilation_options: Default::default(),
                            buffers: &[],
                        },
                        primitive: Default::default(),
                        depth_stencil: None,
                        multisample: Default::default(),
                        fragment: Some(wgpu::FragmentState {
                            module: &module,
                            entry_point: Some("fs_main"),
                            compilation_options: Default::default(),
                            targets: &[Some(format.into())],
                        }),
                        multiview_mask: None,
                        cache: None,
                    })
            })
            .clone()
    }

    /// Draws `target` through the display pass into `view` (of `format`, the same size as the
    /// target: an offscreen texture or a surface texture). sRGB encoding is done by the hardware for
    /// `*Srgb` formats and by the shader otherwise.
    pub fn display(
        &self,
        target: &RenderTarget,
        display: &Display,
        view: &wgpu::TextureView,
        format: wgpu::TextureFormat,
    ) {
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("display"),
            });
        self.record_display(&mut encoder, target, display, view, format);
        self.queue.submit([encoder.finish()]);
    }

    /// Records the display pass into `encoder` (the caller submits; e.g. together with the scene
    /// pass and a UI pass into a surface texture).
    pub fn record_display(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        target: &RenderTarget,
        display: &Display,
        view: &wgpu::TextureView,
        format: wgpu::TextureFormat,
    ) {
        let mut params = DisplayParams::zeroed();
        params.encode_srgb = u32::from(!format.is_srgb());
        match display {
            Display::Tone { ev100, curve } => {
                params.exposure = exposure_scale(*ev100) as f32;
                params.mode = match curve {
                    ToneCurve::Aces => 0,
                    ToneCurve::Agx => 1,
                };
            }
            Display::FalseColour(scale) => {
                params.mode = 2;
                params.band_count = scale.bands.min(MAX_BANDS as u32).max(1);
                params.log2_lux_min = scale.min_lux.log2() as f32;
                params.log2_step = scale.log2_step as f32;
                for (k, c) in params.palette.iter_mut().enumerate() {
                    let rgb = scale.colour(k);
                    *c = [rgb[0], rgb[1], rgb[2], 1.0];
                }
            }
        }
        // A buffer per call: several displays may be recorded into one submission.
        let params = self
            .device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("display params"),
                contents: bytemuck::bytes_of(&params),
                usage: wgpu::BufferUsages::UNIFORM,
            });
        let pipeline = self.display_pipeline(format);
        let bind = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("display"),
            layout: &self.display_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: params.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&target.hdr_view),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::TextureView(&target.lux_view),
                },
            ],
        });
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("display"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(&pipeline);
            pass.set_bind_group(0, &bind, &[]);
            pass.draw(0..3, 0..1);
        }
    }

    /// Blocks until the GPU has finished all submitted work (for timing and read-back).
    pub fn wait_idle(&self) -> Result<(), Error> {
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map(|_| ())
            .map_err(|e| Error::Gpu(format!("waiting for the GPU: {e}")))
    }

    /// Reads a whole 2D texture back (waiting for the GPU): rows from the top, tightly packed,
    /// `bytes_per_pixel` per texel. The texture needs `COPY_SRC`.
    pub fn read_texture(
        &self,
        texture: &wgpu::Texture,
        bytes_per_pixel: u32,
    ) -> Result<Vec<u8>, Error> {
        let (w, h) = (texture.width(), texture.height());
        let row = w * bytes_per_pixel;
        let padded =
            row.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let buffer = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("read-back"),
            size: (padded * h) as u64,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("read-back"),
            });
        encoder.copy_texture_to_buffer(
            texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded),
                    rows_per_image: Some(h),
                },
            },
            wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
        );
        self.queue.submit([encoder.finish()]);
        let slice = buffer.slice(..);
        let (tx, rx) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| Error::Gpu(format!("waiting for the GPU: {e}")))?;
        rx.recv()
            .map_err(|_| Error::Gpu("read-back was cancelled".into()))?
            .map_err(|e| Error::Gpu(format!("mapping the read-back buffer: {e}")))?;
        let data = slice
            .get_mapped_range()
            .map_err(|e| Error::Gpu(format!("reading the read-back buffer: {e}")))?;
        let mut out = Vec::with_capacity((row * h) as usize);
        for y in 0..h {
            let start = (y * padded) as usize;
            out.extend_from_slice(&data[start..start + row as usize]);
        }
        drop(data);
        buffer.unmap();
        Ok(out)
    }

    fn read_hdr(&self, texture: &wgpu::Texture) -> Result<HdrImage, Error> {
        let bytes = self.read_texture(texture, 8)?;
        let f = |c: &[u8]| half::f16::from_le_bytes([c[0], c[1]]).to_f32();
        let pixels = bytes
            .chunks_exact(8)
            .map(|c| [f(&c[0..2]), f(&c[2..4]), f(&c[4..6]), f(&c[6..8])])
            .collect();
        Ok(HdrImage {
            width: texture.width(),
            height: texture.height(),
            pixels,
        })
    }

    /// Reads the luminance attachment back (cd/m²).
    pub fn read_luminance(&self, target: &RenderTarget) -> Result<HdrImage, Error> {
        self.read_hdr(&target.hdr)
    }
    /// Reads the illuminance attachment back (lux).
    pub fn read_illuminance(&self, target: &RenderTarget) -> Result<HdrImage, Error> {
        self.read_hdr(&target.lux)
    }

    /// Renders one frame of `scene` and reads everything back: luminance, illuminance and the
    /// displayed 8-bit image (exposure metered on the luminance when `Auto`; false colour with its
    /// legend when asked for).
    pub fn render_image(
        &self,
        scene: &GpuScene,
        frame: &FrameSettings,
        output: &OutputSettings,
    ) -> Result<RenderedImage, Error> {
        let OutputSettings {
            width,
            height,
            exposure,
            tone_curve: curve,
            false_colour,
        } = *output;
        let false_colour = false_colour.as_ref();
        let target = self.create_target(width, height)?;
        self.render(scene, frame, &target);
        let luminance = self.read_luminance(&target)?;
        let illuminance = self.read_illuminance(&target)?;
        let ev100 = match exposure {
            Exposure::Ev100(ev) => ev,
            Exposure::Auto => auto_ev100(&luminance),
        };
        let (display, scale) = match false_colour {
            Some(fc) => {
                let scale = fc.scale_for(&illuminance);
                (Display::FalseColour(scale.clone()), Some(scale))
            }
            None => (Display::Tone { ev100, curve }, None),
        };
        let ldr = self.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("display"),
            size: wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: LDR_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        self.display(
            &target,
            &display,
            &ldr.create_view(&Default::default()),
            LDR_FORMAT,
        );
        let mut rgba8 = self.read_texture(&ldr, 4)?;
        if let Some(scale) = scale {
            crate::false_colour::draw_legend(&mut rgba8, width, height, &scale);
        }
        Ok(RenderedImage {
            luminance,
            illuminance,
            rgba8,
            ev100,
        })
    }
}

/// The factor that maps cd/m² to display-referred values for an exposure of `ev100`: a luminance
/// of `2^EV · 12.5/100` (what a reflected-light meter calls EV at ISO 100) becomes middle grey 0.18.
pub fn exposure_scale(ev100: f64) -> f64 {
    0.18 / (2f64.powf(ev100) * 12.5 / 100.0)
}

/// The EV100 a reflected-light meter would choose: log-average luminance of the pixels that show
/// geometry (alpha > 0), mapped to middle grey. An image without lit geometry gives EV 0.
pub fn auto_ev100(luminance: &HdrImage) -> f64 {
    // The floor keeps black pixels from sending the log-average to −∞.
    let floor = 1e-4;
    let (mut sum, mut n) = (0.0f64, 0usize);
    for p in &luminance.pixels {
        if p[3] > 0.0 {
            let y = crate::colour::luminance([p[0] as f64, p[1] as f64, p[2] as f64]);
            sum += y.max(floor).ln();
            n += 1;
        }
    }
    if n == 0 {
        return 0.0;
    }
    let avg = (sum / n as f64).exp();
    if avg <= floor * 1.0001 {
        return 0.0;
    }
    (avg * 100.0 / 12.5).log2()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exposure_maps_the_metered_luminance_to_middle_grey() {
        // A uniform 100 cd/m² frame meters as EV = log2(100 · 100/12.5) = log2(800).
        let img = HdrImage {
            width: 2,
            height: 1,
            pixels: vec![[100.0, 100.0, 100.0, 1.0], [0.0, 0.0, 0.0, 0.0]],
        };
        let ev = auto_ev100(&img);
        assert!((ev - 800f64.log2()).abs() < 1e-9, "{ev}");
        assert!((100.0 * exposure_scale(ev) - 0.18).abs() < 1e-12);
        // Sunny-16: EV 15 is about 4096 cd/m².
        assert!((exposure_scale(15.0) * 4096.0 - 0.18).abs() < 1e-12);
    }

    fn f16s(texels: &[[f32; 3]]) -> Vec<[half::f16; 3]> {
        texels.iter().map(|c| c.map(half::f16::from_f32)).collect()
    }

    #[test]
    fn reach_of_a_centre_spot_black_and_full_layers() {
        let n = 8u32;
        let centre = |k: usize| {
            let (i, j) = (k % 8, k / 8);
            if (3..=4).contains(&i) && (3..=4).contains(&j) {
                [1.0; 3]
            } else {
                [0.0; 3]
            }
        };
        let spot: Vec<[f32; 3]> = (0..64).map(centre).collect();
        // The four centre texels sit half a texel from the centre in s and t: ρ = √2/16. With
        // √2 + 1 texels of margin, θ = 2π(√2/16 + (√2 + 1)/8).
        let rho = 2f64.sqrt() / 16.0 + (2f64.sqrt() + 1.0) / 8.0;
        let want = (2.0 * std::f64::consts::PI * rho).cos() as f32;
        assert!((cos_reach(&f16s(&spot), n) - want).abs() < 1e-6);
        assert_eq!(cos_reach(&f16s(&[[0.0; 3]; 64]), n), 2.0);
        assert_eq!(cos_reach(&f16s(&[[0.5; 3]; 64]), n), -2.0);
        // Values too small for a half float upload as zero, so they do not extend the reach.
        let mut tiny = spot.clone();
        tiny[0] = [1e-9; 3];
        assert_eq!(cos_reach(&f16s(&tiny), n), cos_reach(&f16s(&spot), n));
    }

    #[test]
    fn lookups_beyond_the_reach_are_exactly_zero() {
        // A 40° beam baked at 64²: the CPU sampler (wgpu's bilinear filter) must return exactly
        // zero for every direction whose cos θ is below the reach, whatever φ.
        let opts = crate::ldt::BakeOptions {
            size: 64,
            samples: 2,
            source: None,
        };
        let beam = Ldt::bake_fn(
            |theta, _| {
                if theta < 40f64.to_radians() {
                    500.0
                } else {
                    0.0
                }
            },
            &opts,
        );
        let texels: Vec<[f32; 3]> = beam
            .texels()
            .iter()
            .map(|c| c.map(|v| half::f16::from_f32(v).to_f32()))
            .collect();
        let reach = cos_reach(&f16s(&texels), 64);
        assert!(reach > -1.0 && reach < 40f32.to_radians().cos(), "{reach}");
        let rounded = Ldt::new(64, texels, Default::default()).unwrap();
        let mut checked = 0;
        for a in 0..200 {
            for b in 0..36 {
                let theta = std::f64::consts::PI * a as f64 / 199.0;
                let phi = std::f64::consts::TAU * b as f64 / 36.0;
                let (s, t) = crate::ldt::st_from_angles(theta, phi);
                let v = rounded.sample_st(s as f32, t as f32);
                if (theta.cos() as f32) < reach {
                    assert_eq!(v, [0.0; 3], "θ = {theta}, φ = {phi}");
                    checked += 1;
                }
            }
        }
        assert!(checked > 1000);
    }

    #[test]
    fn the_shader_record_turns_the_local_axes_into_o_s_cross_o_and_s() {
        // Frames with every kind of rotation, including half turns (w = 0), where building a
        // quaternion from a matrix is most fragile.
        let frames = [
            ([0.0, -1.0, 0.0], [1.0, 0.0, 0.0]),
            ([0.0, 0.0, 1.0], [1.0, 0.0, 0.0]),
            ([0.0, 0.0, -1.0], [-1.0, 0.0, 0.0]),
            ([0.6, 0.0, 0.8], [0.0, 1.0, 0.0]),
            ([0.48, 0.6, 0.64], [0.8, 0.0, -0.6]),
        ];
        for (k, (aim, orient)) in frames.into_iter().enumerate() {
            let g = GpuLight {
                position: [1.0, 2.0, 3.0],
                layer: k as i32 - 1,
                aim,
                enabled: 1,
                orient,
                cos_reach: 0.25,
                side: [0.0; 3],
                _pad1: 0.0,
                colour: [5.0, 6.0, 7.0],
                _pad2: 0.0,
            };
            let l = ShaderLight::from_gpu(&g);
            let q = glam::DQuat::from_array(l.frame.map(f64::from));
            let v = |a: [f32; 3]| glam::DVec3::from(a.map(f64::from));
            let (s, o) = (v(aim), v(orient));
            // Against the axes themselves (not the matrix the quaternion was made from).
            for (local, want) in [
                (glam::DVec3::X, o),
                (glam::DVec3::Y, s.cross(o)),
                (glam::DVec3::Z, s),
            ] {
                let got = q * local;
                assert!((got - want).length() < 1e-6, "frame {k}: {got} vs {want}");
            }
            // No LDT (layer −1) reads the layer of ones, 0; LDT k reads layer k + 1.
            assert_eq!(l.layer, k as i32);
            assert_eq!(
                (l.position, l.colour, l.cos_reach),
                (g.position, g.colour, 0.25)
            );
            let off = ShaderLight::from_gpu(&GpuLight { enabled: 0, ..g });
            assert_eq!(off.layer, -1);
        }
        assert_eq!(std::mem::size_of::<ShaderLight>(), 48);
    }

    #[test]
    fn gpu_light_has_an_orthonormal_frame_and_photometric_colour() {
        let l = Light {
            name: "a".into(),
            ldt: Some(0),
            position: [0.0, 2.0, 0.0],
            aim: [0.0, -2.0, 0.0],
            orient: [1.0, 0.5, 0.0],
            intensity: 0.5,
            candela_scale: 1000.0,
            cct_k: None,
            enabled: true,
        };
        let g = GpuLight::from_light(&l);
        assert_eq!(g.aim, [0.0, -1.0, 0.0]);
        assert_eq!(g.orient, [1.0, 0.0, 0.0]);
        // O × S for S = −Y, O = +X is +Z... X × (−Y) = −Z.
        assert_eq!(g.side, [0.0, 0.0, -1.0]);
        assert_eq!(g.colour, [500.0; 3]);
        assert_eq!(std::mem::size_of::<GpuLight>(), 80);
    }
}
