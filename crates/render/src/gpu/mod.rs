//! GPU resources, one job per file (the pattern of Bevy's `bevy_pbr/src/render/`):
//!
//! - [`device`]: the one place that opens an adapter and device (features, limits, timestamps);
//! - [`bindings`]: the bind-group plan by update frequency and the slot numbers WGSL shares;
//! - [`views`]: view (camera) records in one buffer, bound with dynamic offsets;
//! - [`lights`]: the shader's light record and its storage buffer;
//! - [`clusters`]: the clustered light lists (which lights each part of the view can see);
//! - [`indirect`]: the light map that lays an [`IndirectMap`](gonio_scene::IndirectMap) out
//!   as a texture;
//! - `ldt_array`: the LDT texture array, its format and upload;
//! - `ldt_reach`: what a layer's lookup can return by polar angle (its reach and profile);
//! - `near`: which triangles lie near a luminous opening (drawn with the area shader);
//! - `scene`: a scene's buffers and bind groups ([`GpuScene`]);
//! - `target`: the HDR attachments a frame renders into;
//! - `readback`: the one read-back of textures to the CPU.
//!
//! (The modules without a link are the crate's own; what they offer is re-exported here.)

pub mod bindings;
pub mod clusters;
pub mod context;
pub mod device;
pub mod indirect;
pub(crate) mod ldt_array;
pub(crate) mod ldt_reach;
pub mod lights;
pub(crate) mod near;
pub(crate) mod readback;
pub(crate) mod scene;
pub mod shadows;
pub(crate) mod surface;
pub(crate) mod target;
pub mod views;

pub use clusters::ClusterStats;
pub use context::GpuContext;
pub use device::{GpuDevice, GpuOptions, backends_from_env, create_instance};
pub use ldt_array::{LDT_FORMAT, LDT_FORMAT_MONO, LdtStorage};
pub use ldt_reach::cos_reach;
pub use lights::ResolvedLight;
pub use scene::GpuScene;
pub use target::{HDR_FORMAT, LDR_FORMAT, RenderTarget, clear_pass, texture_2d, texture_layers};
pub use views::{View, Views};
