//! The shadow-depth pass: the scene's triangles into one face of a light's cube map, storing the
//! distance from the light over its range (`shaders/shadow_depth.wgsl`). Surfaces are two-sided,
//! so nothing is culled: the back of a table top shadows the floor as its front would.

use crate::gpu::bindings::{GROUP_VIEW, Layouts};
use crate::gpu::scene::GpuScene;
use crate::gpu::shadows::{SHADOW_FORMAT, clear_face};
use crate::gpu::views::Views;
use crate::mesh::Vertex;

/// The depth-only pipeline.
pub(crate) struct ShadowPass {
    pipeline: wgpu::RenderPipeline,
}

impl ShadowPass {
    pub fn new(device: &wgpu::Device, layouts: &Layouts, wgsl: &str) -> ShadowPass {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("shadow_depth.wgsl"),
            source: wgpu::ShaderSource::Wgsl(wgsl.into()),
        });
        let mut groups = [None; 1];
        groups[GROUP_VIEW as usize] = Some(&layouts.view);
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("shadow depth"),
            bind_group_layouts: &groups,
            immediate_size: 0,
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("shadow depth"),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_depth"),
                compilation_options: Default::default(),
                buffers: &[Some(Vertex::layout())],
            },
            primitive: wgpu::PrimitiveState {
                cull_mode: None,
                ..Default::default()
            },
            depth_stencil: Some(wgpu::DepthStencilState {
                format: SHADOW_FORMAT,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::Less),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_depth"),
                compilation_options: Default::default(),
                targets: &[],
            }),
            multiview_mask: None,
            cache: None,
        });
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
