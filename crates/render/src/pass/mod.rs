//! The render passes, one file each: the shadow-depth pass (faces of the lights' cube maps,
//! recorded first), the forward (lit) pass and the display pass, all into one encoder.

use gonio_scene::Vertex;

pub(crate) mod display;
pub mod forward;
pub(crate) mod shadow;

/// A pass's shader module, from composed `wgsl`, and its pipeline layout with each bind group
/// layout in its numbered slot (`GROUP_*` of [`bindings`](crate::gpu::bindings)); slots a pass
/// does not use stay empty.
pub(crate) fn program(
    device: &wgpu::Device,
    label: &str,
    wgsl: &str,
    groups: &[(u32, &wgpu::BindGroupLayout)],
) -> (wgpu::ShaderModule, wgpu::PipelineLayout) {
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(wgsl.into()),
    });
    let slots = groups
        .iter()
        .map(|&(g, _)| g as usize + 1)
        .max()
        .unwrap_or(0);
    let mut slotted = vec![None; slots];
    for &(g, layout) in groups {
        slotted[g as usize] = Some(layout);
    }
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(label),
        bind_group_layouts: &slotted,
        immediate_size: 0,
    });
    (module, layout)
}

/// The vertex attributes at `@location(0..4)` of every scene-space pass: [`Vertex`]'s
/// position, normal, material index and texture coordinates.
const VERTEX_ATTRIBUTES: [wgpu::VertexAttribute; 4] =
    wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Uint32, 3 => Float32x2];

/// The one vertex-buffer layout of the scene's geometry, shared by every pipeline that draws it
/// (the forward pass and the shadow-depth pass).
fn vertex_layout() -> wgpu::VertexBufferLayout<'static> {
    wgpu::VertexBufferLayout {
        array_stride: std::mem::size_of::<Vertex>() as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &VERTEX_ATTRIBUTES,
    }
}

/// What differs between the pipelines of the passes (the forward pass, its luminous faces, the
/// shadow-depth pass and its clear); [`scene_pipeline`] fixes the rest.
pub(crate) struct ScenePipeline<'a> {
    pub label: &'a str,
    pub layout: &'a wgpu::PipelineLayout,
    pub module: &'a wgpu::ShaderModule,
    pub vertex_entry: &'a str,
    /// Whether the vertices come from the scene's vertex buffer ([`vertex_layout`]); else the
    /// vertex shader makes them from its index (the faces' quads, the clear's triangle).
    pub vertex_buffer: bool,
    /// `None`: depth only.
    pub fragment_entry: Option<&'a str>,
    pub options: wgpu::PipelineCompilationOptions<'a>,
    pub depth_format: wgpu::TextureFormat,
    pub depth_compare: wgpu::CompareFunction,
    pub targets: &'a [Option<wgpu::ColorTargetState>],
}

/// A pipeline over the one vertex layout ([`vertex_layout`]), or none, that draws triangles
/// from both sides (surfaces are two-sided: the forward shader flips the normal towards the
/// camera, and the back of a table top shadows the floor as its front would), writing depth.
pub(crate) fn scene_pipeline(device: &wgpu::Device, p: ScenePipeline<'_>) -> wgpu::RenderPipeline {
    let layout = [Some(vertex_layout())];
    let buffers: &[Option<wgpu::VertexBufferLayout<'_>>] =
        if p.vertex_buffer { &layout } else { &[] };
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(p.label),
        layout: Some(p.layout),
        vertex: wgpu::VertexState {
            module: p.module,
            entry_point: Some(p.vertex_entry),
            compilation_options: p.options.clone(),
            buffers,
        },
        primitive: wgpu::PrimitiveState {
            cull_mode: None,
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: p.depth_format,
            depth_write_enabled: Some(true),
            depth_compare: Some(p.depth_compare),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: Default::default(),
        fragment: p.fragment_entry.map(|entry| wgpu::FragmentState {
            module: p.module,
            entry_point: Some(entry),
            compilation_options: p.options,
            targets: p.targets,
        }),
        multiview_mask: None,
        cache: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_vertex_attributes_lie_where_the_rust_vertex_has_its_fields() {
        let offsets: Vec<u64> = VERTEX_ATTRIBUTES.iter().map(|a| a.offset).collect();
        let fields = [
            std::mem::offset_of!(Vertex, position),
            std::mem::offset_of!(Vertex, normal),
            std::mem::offset_of!(Vertex, material),
            std::mem::offset_of!(Vertex, uv),
        ];
        assert_eq!(offsets, fields.map(|f| f as u64));
        let last = VERTEX_ATTRIBUTES[3];
        assert_eq!(
            last.offset + last.format.size(),
            std::mem::size_of::<Vertex>() as u64
        );
    }
}
