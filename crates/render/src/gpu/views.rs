//! Views as data: camera records written into one uniform buffer before any pass is recorded.
//!
//! Each slot of a [`Views`] buffer holds one [`View`] (the camera's view-projection, the eye
//! position and the frame's ambient term) at an offset aligned to the device's uniform-offset
//! alignment, and passes bind it with a dynamic offset. So several passes with different views
//! (the camera, and later one per shadow-map face) can be recorded into one submission: nothing
//! is written to the GPU while a pass is being recorded.

use bytemuck::{Pod, Zeroable};

use super::bindings::BINDING_VIEW;
use super::context::GpuContext;
use crate::error::Error;
use gonio_scene::Camera;

/// One view: what the vertex stage projects with and what the fragment stage sees from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct View {
    /// World → clip (reversed depth, see [`Camera::view_proj`]).
    pub view_proj: glam::Mat4,
    /// Eye position, world metres.
    pub position: [f32; 3],
    /// Ambient luminance of a white surface, cd/m².
    pub ambient_cd_m2: f32,
    /// 1 / range, metres⁻¹, for a shadow face (its depth is distance / range); 0 otherwise.
    pub inv_range: f32,
}

impl View {
    /// The view of `camera` on a `width × height` target.
    pub fn from_camera(camera: &Camera, width: u32, height: u32, ambient_cd_m2: f64) -> View {
        View {
            view_proj: camera.view_proj(width, height),
            position: camera.position.map(|c| c as f32),
            ambient_cd_m2: ambient_cd_m2 as f32,
            inv_range: 0.0,
        }
    }
}

/// The record of `View` in `shaders/common.wgsl` (96 bytes).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub(crate) struct ViewRecord {
    pub(crate) view_proj: [[f32; 4]; 4],
    pub(crate) position: [f32; 3],
    pub(crate) ambient: f32,
    pub(crate) inv_range: f32,
    pub(crate) _pad: [f32; 3],
}

/// A uniform buffer of view slots and the bind group ([`GROUP_VIEW`](super::bindings::GROUP_VIEW))
/// that reads one of them through a dynamic offset.
pub struct Views {
    buffer: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    stride: u32,
    capacity: usize,
}

impl Views {
    /// A buffer of `capacity` slots (at least one).
    pub fn new(ctx: &impl AsRef<GpuContext>, capacity: usize) -> Views {
        let ctx = ctx.as_ref();
        let device = ctx.device();
        let capacity = capacity.max(1);
        let size = std::mem::size_of::<ViewRecord>() as u32;
        let align = device.limits().min_uniform_buffer_offset_alignment;
        let stride = size.div_ceil(align) * align;
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("views"),
            size: u64::from(stride) * capacity as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("views"),
            layout: &ctx.layouts.view,
            entries: &[wgpu::BindGroupEntry {
                binding: BINDING_VIEW,
                resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &buffer,
                    offset: 0,
                    size: wgpu::BufferSize::new(u64::from(size)),
                }),
            }],
        });
        Views {
            buffer,
            bind_group,
            stride,
            capacity,
        }
    }

    /// Number of slots.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// Writes `views` into slots `first..first + views.len()` (through the queue: call before
    /// recording the passes that read them, once per submission).
    pub fn write(
        &self,
        ctx: &impl AsRef<GpuContext>,
        first: usize,
        views: &[View],
    ) -> Result<(), Error> {
        if first + views.len() > self.capacity {
            return Err(Error::Invalid {
                what: "view slot".into(),
                message: format!(
                    "{}..{} but the buffer has {} slots",
                    first,
                    first + views.len(),
                    self.capacity
                ),
            });
        }
        let mut bytes = vec![0u8; self.stride as usize * views.len()];
        for (k, v) in views.iter().enumerate() {
            let record = ViewRecord {
                view_proj: v.view_proj.to_cols_array_2d(),
                position: v.position,
                ambient: v.ambient_cd_m2,
                inv_range: v.inv_range,
                _pad: [0.0; 3],
            };
            let at = k * self.stride as usize;
            bytes[at..at + std::mem::size_of::<ViewRecord>()]
                .copy_from_slice(bytemuck::bytes_of(&record));
        }
        ctx.as_ref().queue().write_buffer(
            &self.buffer,
            u64::from(self.stride) * first as u64,
            &bytes,
        );
        Ok(())
    }

    /// The bind group and the dynamic offset of slot `index`.
    pub(crate) fn bind(&self, index: usize) -> (&wgpu::BindGroup, u32) {
        (&self.bind_group, self.stride * index as u32)
    }

    /// Whether `index` is a slot of this buffer.
    pub(crate) fn has(&self, index: usize) -> bool {
        index < self.capacity
    }
}
