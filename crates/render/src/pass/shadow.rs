//! The shadow-depth pass: the scene's triangles into the tiles of the shadow atlas, one render
//! pass per page, each face in its tile's viewport, storing the distance from the light over
//! its range (`shaders/shadow_depth.wgsl`). Surfaces are two-sided, so nothing is culled: the
//! back of a table top shadows the floor as its front would.
//!
//! A page keeps the tiles of other lights (it is loaded, not cleared), so each face to draw is
//! first cleared on its own: a triangle over the tile's viewport at depth 1 with the depth test
//! off (`vs_clear`), then the scene with the test on.

use super::{ScenePipeline, program, scene_pipeline};
use crate::gpu::bindings::{GROUP_SCENE, GROUP_VIEW, Layouts};
use crate::gpu::scene::GpuScene;
use crate::gpu::shadows::{FaceDraw, SHADOW_FORMAT, page_pass};
use crate::gpu::views::Views;

/// The depth-only pipelines: the scene, and the tile clear.
pub(crate) struct ShadowPass {
    pipeline: wgpu::RenderPipeline,
    clear: wgpu::RenderPipeline,
}

impl ShadowPass {
    pub fn new(device: &wgpu::Device, layouts: &Layouts, wgsl: &str) -> ShadowPass {
        // The scene group for the materials and their textures (cut-outs cast no shadow).
        let (module, layout) = program(
            device,
            "shadow depth",
            wgsl,
            &[(GROUP_VIEW, &layouts.view), (GROUP_SCENE, &layouts.scene)],
        );
        let pipeline = scene_pipeline(
            device,
            ScenePipeline {
                label: "shadow depth",
                layout: &layout,
                module: &module,
                vertex_entry: "vs_depth",
                vertex_buffer: true,
                fragment_entry: Some("fs_depth"),
                options: Default::default(),
                depth_format: SHADOW_FORMAT,
                depth_compare: wgpu::CompareFunction::Less,
                targets: &[],
            },
        );
        let clear_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("shadow clear"),
            bind_group_layouts: &[],
            immediate_size: 0,
        });
        let clear = scene_pipeline(
            device,
            ScenePipeline {
                label: "shadow clear",
                layout: &clear_layout,
                module: &module,
                vertex_entry: "vs_clear",
                vertex_buffer: false,
                fragment_entry: None,
                options: Default::default(),
                depth_format: SHADOW_FORMAT,
                depth_compare: wgpu::CompareFunction::Always,
                targets: &[],
            },
        );
        ShadowPass { pipeline, clear }
    }

    /// Records the faces `faces` of one page: `scene` seen through each face's view slot of
    /// `views` into its tile of `page`.
    pub fn record_page(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        scene: &GpuScene,
        views: &Views,
        page: &wgpu::TextureView,
        faces: &[FaceDraw],
    ) {
        let mut pass = page_pass(encoder, page, wgpu::LoadOp::Load);
        let tile = |pass: &mut wgpu::RenderPass<'_>, d: &FaceDraw| {
            let t = d.tile;
            let s = t.size as f32;
            pass.set_viewport(t.x as f32, t.y as f32, s, s, 0.0, 1.0);
            // The scissor keeps a guard-band rasteriser inside the tile.
            pass.set_scissor_rect(t.x, t.y, t.size, t.size);
        };
        pass.set_pipeline(&self.clear);
        for d in faces {
            tile(&mut pass, d);
            pass.draw(0..3, 0..1);
        }
        if scene.index_count == 0 {
            return;
        }
        pass.set_pipeline(&self.pipeline);
        pass.set_vertex_buffer(0, scene.vertices.slice(..));
        pass.set_index_buffer(scene.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.set_bind_group(GROUP_SCENE, &scene.scene_group, &[]);
        for d in faces {
            tile(&mut pass, d);
            let (group, offset) = views.bind(d.view);
            pass.set_bind_group(GROUP_VIEW, group, &[offset]);
            pass.draw_indexed(0..scene.index_count, 0, 0..1);
        }
    }
}
