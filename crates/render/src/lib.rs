//! The gonio renderer: OBJ scenes lit by goniometric luminaires, in photometric units, on any
//! wgpu adapter.
//!
//! The pieces, in the order a frame needs them:
//!
//! - [`scene`]: the scene file (TOML) → a validated [`SceneDesc`], errors naming file/line/key.
//! - [`load`]: a [`Scene`]: the description plus merged geometry ([`mesh`]) and the light
//!   distributions, read through an [`AssetReader`] (the library never touches the file system).
//! - [`gpu`]: the [`Renderer`] (device, queue, pipelines); [`Renderer::upload`] makes a
//!   [`GpuScene`]; [`Renderer::render`] draws HDR luminance (cd/m²) and illuminance (lux) into a
//!   [`RenderTarget`]; [`Renderer::display`] tone-maps or false-colours it into any colour target;
//!   [`Renderer::render_image`] does all of it offscreen and reads the results back.
//! - [`camera`]: the documented camera model, shared by the GPU and CPU checks.
//! - [`colour`]: `white(cct)` from Planck's law and the CIE 1931 observer.
//! - [`false_colour`], [`output`]: lux legends, PNG and EXR encoding.
//!
//! ```no_run
//! use gonio_render::*;
//! let assets = |p: &std::path::Path| std::fs::read(p).map_err(|e| e.to_string());
//! let scene = Scene::load(&std::fs::read_to_string("scene.toml")?, "scene.toml", &assets)?;
//! let renderer = Renderer::new(&GpuOptions::default())?;
//! let gpu = renderer.upload(&scene, scene.desc.render.ldt_size)?;
//! let frame = FrameSettings::from_desc(&scene.desc);
//! let output = OutputSettings::from_render(&scene.desc.render);
//! let image = renderer.render_image(&gpu, &frame, &output)?;
//! std::fs::write("out.png", encode_png(output.width, output.height, &image.rgba8)?)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod assets;
pub mod camera;
pub mod colour;
pub mod error;
pub mod false_colour;
pub mod gpu;
pub mod ldt;
pub mod load;
pub mod mesh;
pub mod output;
pub mod scene;

pub use assets::{AssetReader, MemoryAssets};
pub use camera::Camera;
pub use colour::white;
pub use error::{Error, Location};
pub use false_colour::FalseColour;
pub use gpu::{
    Display, FrameSettings, GpuLight, GpuOptions, GpuScene, HdrImage, LdtStorage, OutputSettings,
    RenderTarget, RenderedImage, Renderer, auto_ev100, exposure_scale,
};
pub use load::{BakeCache, Light, Scene, distribution_from_bytes};
pub use mesh::{Material, Mesh, Vertex};
pub use output::{encode_exr, encode_png};
pub use scene::{
    Exposure, LightDesc, LightSource, ModelDesc, RenderSettings, SceneDesc, Shading, ToneCurve,
    Transform, parse_scene,
};
