//! The display pass: HDR luminance → exposure → tone curve → sRGB, or illuminance → false colour,
//! as one full-screen triangle into any colour target (an offscreen texture or a window
//! surface). One pipeline per target format, made the first time it is asked for.

use std::collections::HashMap;
use std::sync::Mutex;

use bytemuck::{Pod, Zeroable};
use wgpu::util::DeviceExt;

use crate::frame::Display;
use crate::gpu::bindings::{
    self, BINDING_DISPLAY_ILLUMINANCE, BINDING_DISPLAY_LUMINANCE, BINDING_DISPLAY_PARAMS,
    GROUP_DISPLAY, Layouts, whole,
};
use crate::gpu::context::GpuContext;
use crate::gpu::target::RenderTarget;
use gonio_scene::desc::ToneCurve;
use gonio_scene::exposure_scale;

/// Bands the shader's palette holds (`MAX_BANDS` in `shaders/tonemap.wgsl`).
const MAX_BANDS: usize = 16;

/// `Params` in `shaders/tonemap.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub(crate) struct DisplayParams {
    pub(crate) exposure: f32,
    pub(crate) mode: u32,
    pub(crate) encode_srgb: u32,
    pub(crate) band_count: u32,
    pub(crate) log2_lux_min: f32,
    pub(crate) log2_step: f32,
    pub(crate) _pad: [f32; 2],
    pub(crate) palette: [[f32; 4]; MAX_BANDS + 1],
}

impl DisplayParams {
    fn new(display: &Display, format: wgpu::TextureFormat) -> DisplayParams {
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
        params
    }
}

/// The display pass: its shader and a pipeline per target format.
pub(crate) struct DisplayPass {
    module: wgpu::ShaderModule,
    layout: wgpu::PipelineLayout,
    pipelines: Mutex<HashMap<wgpu::TextureFormat, wgpu::RenderPipeline>>,
}

impl DisplayPass {
    pub fn new(device: &wgpu::Device, layouts: &Layouts, wgsl: &str) -> DisplayPass {
        let (module, layout) = super::program(
            device,
            "display",
            wgsl,
            &[(GROUP_DISPLAY, &layouts.display)],
        );
        DisplayPass {
            module,
            layout,
            pipelines: Mutex::new(HashMap::new()),
        }
    }

    fn pipeline(&self, device: &wgpu::Device, format: wgpu::TextureFormat) -> wgpu::RenderPipeline {
        // A poisoned lock only means another thread panicked while inserting; the map is fine.
        let mut cache = self.pipelines.lock().unwrap_or_else(|p| p.into_inner());
        cache
            .entry(format)
            .or_insert_with(|| {
                device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                    label: Some("display"),
                    layout: Some(&self.layout),
                    vertex: wgpu::VertexState {
                        module: &self.module,
                        entry_point: Some("vs_main"),
                        compilation_options: Default::default(),
                        buffers: &[],
                    },
                    primitive: Default::default(),
                    depth_stencil: None,
                    multisample: Default::default(),
                    fragment: Some(wgpu::FragmentState {
                        module: &self.module,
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

    /// Records the pass: `target` shown as `display` into `view` (of `format`, the target's size).
    pub fn record(
        &self,
        ctx: &GpuContext,
        encoder: &mut wgpu::CommandEncoder,
        target: &RenderTarget,
        display: &Display,
        view: &wgpu::TextureView,
        format: wgpu::TextureFormat,
    ) {
        let device = ctx.device();
        // A buffer per call: several displays may be recorded into one submission.
        let params = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("display params"),
            contents: bytemuck::bytes_of(&DisplayParams::new(display, format)),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let pipeline = self.pipeline(device, format);
        let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("display"),
            layout: &ctx.layouts.display,
            entries: &[
                whole(BINDING_DISPLAY_PARAMS, &params),
                bindings::view(BINDING_DISPLAY_LUMINANCE, &target.hdr_view),
                bindings::view(BINDING_DISPLAY_ILLUMINANCE, &target.lux_view),
            ],
        });
        let mut pass = crate::gpu::clear_pass(encoder, view, "display");
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(GROUP_DISPLAY, &bind, &[]);
        pass.draw(0..3, 0..1);
    }
}
