//! Read-back: the one way pixels come back from the GPU (the renderer's images, the viewer's
//! screenshots and the benchmarks all use it).

use super::device::GpuDevice;
use crate::error::Error;
use gonio_scene::HdrImage;

/// Reads a whole 2D texture back (waiting for the GPU): rows from the top, tightly packed,
/// `bytes_per_pixel` per texel. The texture needs `COPY_SRC`.
pub(crate) fn read_texture(
    gpu: &GpuDevice,
    texture: &wgpu::Texture,
    bytes_per_pixel: u32,
) -> Result<Vec<u8>, Error> {
    let (w, h) = (texture.width(), texture.height());
    let row = w * bytes_per_pixel;
    // Rows of a copy into a buffer must start at multiples of 256 bytes.
    let padded =
        row.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("read-back"),
        size: u64::from(padded) * u64::from(h),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = gpu
        .device
        .create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("read-back"),
        });
    encoder.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded),
                rows_per_image: Some(h),
            },
        },
        wgpu::Extent3d {
            width: w,
            height: h,
            depth_or_array_layers: 1,
        },
    );
    gpu.queue.submit([encoder.finish()]);
    let slice = buffer.slice(..);
    let (tx, rx) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| {
        let _ = tx.send(r);
    });
    gpu.wait_idle()?;
    rx.recv()
        .map_err(|e| Error::gpu("waiting for the read-back", e))?
        .map_err(|e| Error::gpu("mapping the read-back buffer", e))?;
    let data = slice
        .get_mapped_range()
        .map_err(|e| Error::gpu("reading the read-back buffer", e))?;
    let mut out = Vec::with_capacity((row * h) as usize);
    for y in 0..h {
        let start = (y * padded) as usize;
        out.extend_from_slice(&data[start..start + row as usize]);
    }
    drop(data);
    buffer.unmap();
    Ok(out)
}

/// Reads an `Rgba16Float` texture back as linear RGBA.
pub(crate) fn read_hdr(gpu: &GpuDevice, texture: &wgpu::Texture) -> Result<HdrImage, Error> {
    let bytes = read_texture(gpu, texture, 8)?;
    let f = |c: &[u8]| half::f16::from_le_bytes([c[0], c[1]]).to_f32();
    let pixels = bytes
        .chunks_exact(8)
        .map(|c| [f(&c[0..2]), f(&c[2..4]), f(&c[4..6]), f(&c[6..8])])
        .collect();
    Ok(HdrImage {
        width: texture.width(),
        height: texture.height(),
        pixels,
    })
}
