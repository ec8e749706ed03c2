//! The gonio renderer: OBJ scenes lit by goniometric luminaires, in photometric units, on any
//! wgpu adapter.
//!
//! The pieces, in the order a frame needs them:
//!
//! - The scene model (`gonio-scene`, re-exported here): [`Scene::load`] reads a scene file
//!   and what it names into a [`Scene`] on the CPU.
//! - [`Renderer`]: an opened GPU ([`gpu::device`]) and the passes; [`Renderer::upload`] makes a
//!   [`GpuScene`]; [`Renderer::render`] draws HDR luminance (cd/m²) and illuminance (lux) into a
//!   [`RenderTarget`]; [`Renderer::display`] tone-maps or false-colours it into any colour
//!   target; [`Renderer::render_image`] does all of it offscreen and reads the results back.
//!   Several passes with different views go into one submission through [`Views`]
//!   ([`Renderer::write_views`], then [`Renderer::record_forward`]).
//! - [`Renderer::meter`]: the scene model's one exposure policy ([`auto_ev100`]) on a frame.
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

mod error;
mod frame;
pub mod gpu;
mod pass;
mod renderer;
pub mod shaders;

// The scene model lives in `gonio-scene`; the renderer's users get it from here too, so one
// import names both the scene and the GPU that draws it.
/// The scene file's description (`gonio_scene::desc`), under the name the renderer's users know.
pub use gonio_scene::desc as scene;
pub use gonio_scene::{
    ArrayDesc, ArrayKind, ArrayMember, AssetReader, BakeCache, Basis, CCT_MAX_K, CCT_MIN_K, Camera,
    DEFAULT_CULL_LUX, DEFAULT_LDT_SIZE, DEFAULT_TOLERANCE, Exposure, FalseColour, HdrImage,
    IndirectDesc, IndirectMap, Light, LightDesc, LightSize, LightSource, LoadStep, Location,
    MAX_LIGHTS, Material, MaterialOrigin, MemoryAssets, Mesh, ModelDesc, NEAR_M, Opening,
    RenderSettings, RenderedImage, Scene, SceneDesc, Shading, ToneCurve, Transform, Vertex,
    auto_ev100, default_orient, distribution_from_bytes, encode_exr, encode_png, ev100_of,
    exposure_scale, false_colour, ldt, luminance, mesh, normalise, orthogonalise, parse_scene,
    sibling, white,
};

pub use error::Error;
pub use frame::{Display, FrameSettings, OutputSettings};
pub use gpu::{
    ClusterStats, GpuContext, GpuDevice, GpuOptions, GpuScene, HDR_FORMAT, LDR_FORMAT, LdtStorage,
    RenderTarget, ResolvedLight, View, Views,
};
pub use pass::forward::ForwardPass;
pub use renderer::Renderer;
