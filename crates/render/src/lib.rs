//! The gonio renderer: OBJ scenes lit by goniometric luminaires, in photometric units, on any
//! wgpu adapter.
//!
//! The pieces, in the order a frame needs them:
//!
//! - [`scene`]: the scene file (TOML) → a validated [`SceneDesc`], errors naming file/line/key.
//! - [`Scene::load`]: the description plus merged geometry ([`mesh`]) and the light
//!   distributions ([`ldt`]), read through an [`AssetReader`] (the library never touches the
//!   file system).
//! - [`Renderer`]: an opened GPU ([`gpu::device`]) and the passes; [`Renderer::upload`] makes a
//!   [`GpuScene`]; [`Renderer::render`] draws HDR luminance (cd/m²) and illuminance (lux) into a
//!   [`RenderTarget`]; [`Renderer::display`] tone-maps or false-colours it into any colour
//!   target; [`Renderer::render_image`] does all of it offscreen and reads the results back.
//!   Several passes with different views go into one submission through [`Views`]
//!   ([`Renderer::write_views`], then [`Renderer::record_forward`]).
//! - [`Camera`]: the documented camera model, shared by the GPU and CPU checks.
//! - [`white`]: `white(cct)` from Planck's law and the CIE 1931 observer.
//! - [`Renderer::meter`] and [`auto_ev100`]: the one exposure policy.
//! - [`false_colour`], [`encode_png`], [`encode_exr`]: lux legends, PNG and EXR encoding.
//! - [`shaders`]: the WGSL modules and how they are composed.
//!
//! ```no_run
//! use gonio_render::*;
//! let assets = |p: &std::path::Path| std::fs::read(p);
//! let scene = Scene::load(&std::fs::read_to_string("scene.toml")?, "scene.toml", &assets)?;
//! let renderer = Renderer::new(&GpuOptions::default())?;
//! let gpu = renderer.upload(&scene, scene.desc.render.ldt_size)?;
//! let frame = FrameSettings::from_desc(&scene.desc);
//! let output = OutputSettings::from_render(&scene.desc.render);
//! let image = renderer.render_image(&gpu, &frame, &output)?;
//! std::fs::write("out.png", encode_png(output.width, output.height, &image.rgba8)?)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod assets;
mod camera;
mod colour;
mod error;
mod exposure;
pub mod false_colour;
mod frame;
pub mod gpu;
mod image;
pub mod ldt;
mod load;
pub mod mesh;
mod output;
mod pass;
mod renderer;
pub mod scene;
pub mod shaders;

pub use assets::{AssetReader, MemoryAssets, normalise, sibling};
pub use camera::{Basis, Camera, NEAR_M};
pub use colour::{CCT_MAX_K, CCT_MIN_K, luminance, white};
pub use error::{Error, Location};
pub use exposure::{auto_ev100, ev100_of, exposure_scale};
pub use false_colour::FalseColour;
pub use frame::{Display, FrameSettings, OutputSettings};
pub use gpu::{
    ClusterStats, GpuContext, GpuDevice, GpuLight, GpuOptions, GpuScene, HDR_FORMAT, IndirectMap,
    LDR_FORMAT, LdtStorage, RenderTarget, View, Views,
};
pub use image::{HdrImage, RenderedImage};
pub use load::{BakeCache, Light, LoadStep, Scene, distribution_from_bytes};
pub use mesh::{Material, MaterialOrigin, Mesh, Vertex};
pub use output::{encode_exr, encode_png};
pub use pass::forward::ForwardPass;
pub use renderer::Renderer;
pub use scene::{
    DEFAULT_CULL_LUX, DEFAULT_CULL_RELATIVE, DEFAULT_LDT_SIZE, Exposure, IndirectDesc, LightDesc,
    LightSource, ModelDesc, RenderSettings, SceneDesc, Shading, ToneCurve, Transform,
    default_orient, orthogonalise, parse_scene,
};
