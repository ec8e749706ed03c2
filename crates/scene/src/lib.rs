//! The scene model of gonio, on the CPU: what a scene is, independent of any GPU.
//!
//! The renderer (`gonio-render`), the shadow rays (`gonio-raycast`), the interreflections
//! (`gonio-radiosity`) and the calculation grids (`gonio-calc`) all work on the [`Scene`] this
//! crate loads; only the first needs wgpu, so the other three build without it.
//!
//! - [`desc`]: the scene file (TOML) → a validated [`SceneDesc`], errors naming file/line/key;
//!   its `[[array]]` tables become lights where [`arrangement`] puts them.
//! - [`Scene::load`]: the description plus merged geometry ([`mesh`]: OBJ + MTL, and glTF 2.0
//!   through `gltf_model`, told apart by content) and the light
//!   distributions ([`ldt`]), read through an [`AssetReader`] (the library never touches the
//!   file system); [`budget`] refuses a scene whose distributions could not fit a GPU before any
//!   is baked.
//! - [`Light`]: a luminaire's live state, what the viewer edits and the renderer uploads.
//! - [`Camera`]: the documented camera model, shared by the GPU and CPU checks.
//! - [`white`]: `white(cct)` from Planck's law and the CIE 1931 observer.
//! - [`ray`]: the one ray/triangle test (Möller–Trumbore) gonio's rays share.
//! - [`IndirectMap`]: where interreflected light lies on the triangles.
//! - [`HdrImage`], [`auto_ev100`], [`false_colour`], [`encode_png`], [`encode_exr`]: the
//!   images a render reads back, the one exposure policy, lux legends and the encoders.

pub mod arrangement;
mod assets;
pub mod budget;
mod camera;
mod colour;
pub mod desc;
mod error;
mod exposure;
pub mod false_colour;
mod gltf_model;
mod image;
pub mod indirect_map;
pub mod ldt;
mod load;
pub mod mesh;
mod output;
pub mod ray;
mod resize;
pub mod texture;

pub use assets::{AssetReader, MemoryAssets, normalise, sibling};
pub use camera::{Basis, Camera, NEAR_M};
pub use colour::{CCT_MAX_K, CCT_MIN_K, luminance, white};
pub use desc::{
    ArrayDesc, ArrayKind, ArrayMember, CircleLayout, DEFAULT_CULL_LUX, DEFAULT_LDT_SIZE,
    DEFAULT_TOLERANCE, Exposure, FieldLayout, Height, IndirectDesc, LightDesc, LightSize,
    LightSource, MAX_LIGHTS, ModelDesc, RenderSettings, SceneDesc, Shading, ToneCurve, Transform,
    default_orient, orthogonalise, parse_scene,
};
pub use error::{Error, Location};
pub use exposure::{auto_ev100, ev100_of, exposure_scale};
pub use false_colour::FalseColour;
pub use gltf_model::is_gltf;
pub use gonio_photometry::{Axis as OpeningAxis, Opening};
pub use image::{HdrImage, RenderedImage};
pub use indirect_map::IndirectMap;
pub use load::{BakeCache, Light, LoadStep, Scene, distribution_from_bytes, ldt_scale};
pub use mesh::{Material, MaterialOrigin, Mesh, Vertex};
pub use output::{encode_exr, encode_png};
