//! The shadow-depth pass: the scene's triangles into one face of a light's cube map, storing the
//! distance from the light over its range (`shaders/shadow_depth.wgsl`). Surfaces are two-sided,
//! so nothing is culled: the back of a table top shadows the floor as its front would.

use super::{ScenePipeline, program, scene_pipeline};
use crate::gpu::bindings::{GROUP_VIEW, Layouts};
use crate::gpu::scene::GpuScene;
use crate::gpu::shadows::{SHADOW_FORMAT, clear_face};
use crate::gpu::views::Views;

/// The depth-only pipeline.
pub(crate) struct ShadowPass {
    pipeline: wgpu::RenderPipeline,
}

impl ShadowPass {
    pub fn new(device: &wgpu::Device, layouts: &Layouts, wgsl: &str) -> ShadowPass {
        let (module, layout) =
            program(device, "shadow depth", wgsl, &[(GROUP_VIEW, &layouts.view)]);
        let pipeline = scene_pipeline(
            device,
            ScenePipeline {
                label: "shadow depth",
                layout: &layout,
                module: &module,
                vertex_entry: "vs_depth",
                fragment_entry: "fs_depth",
                options: Default::default(),
                depth_format: SHADOW_FORMAT,
                depth_compare: wgpu::CompareFunction::Less,
                targets: &[],
            },
        );
        ShadowPass { pipeline }
    }

    /// Records one face: `scene` seen through slot `view` of `views` into `face`.
    pub fn record_face(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        scene: &GpuScene,
        views: &Views,
        view: usize,
        face: &wgpu::TextureView,
    ) {
        let mut pass = clear_face(encoder, face);
        if scene.index_count == 0 {
            return;
        }
        let (group, offset) = views.bind(view);
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(GROUP_VIEW, group, &[offset]);
        pass.set_vertex_buffer(0, scene.vertices.slice(..));
        pass.set_index_buffer(scene.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed(0..scene.index_count, 0, 0..1);
    }
}
