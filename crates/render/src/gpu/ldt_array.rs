//! The LDT texture array: format choice, upload, and each layer's reach.
//!
//! All LDTs of a scene live in one 2D array of one size, so adding or editing lights never
//! changes a pipeline. Layer 0 is all ones and LDT k lives in layer k + 1: a light without an LDT
//! takes the same code path (the bilinear filter of ones is exactly 1) with no per-light branch.
//! The array has its own bind group ([`GROUP_LDT`](super::bindings::GROUP_LDT)), rebuilt only
//! when the array is.

use super::bindings::{self, BINDING_LDT_SAMPLER, BINDING_LDTS};
use super::context::GpuContext;
use super::device::GpuDevice;
use super::ldt_reach::{Profile, cos_reach, profile};
use crate::error::Error;
use gonio_scene::budget::{LDT_BUDGET_BYTES, array_bytes};
use gonio_scene::ldt::{Ldt, resample};

/// Format of the LDT texture array when any LDT has colour.
pub const LDT_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba16Float;
/// Format of the LDT texture array on GPUs when every LDT is monochrome (r = g = b in every
/// texel): one half float per texel, the same precision per channel as [`LDT_FORMAT`] at a
/// quarter of the memory and of the filtering work. Software adapters get `R32Float` instead
/// (see [`LdtStorage::Auto`]).
pub const LDT_FORMAT_MONO: wgpu::TextureFormat = wgpu::TextureFormat::R16Float;

/// How the LDT texture array stores its texels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LdtStorage {
    /// One channel when every LDT is monochrome, else [`LDT_FORMAT`]. The single channel is
    /// [`LDT_FORMAT_MONO`] on GPUs, where half floats filter at full rate, and `R32Float` on
    /// software adapters that can filter it (lavapipe): there the conversion from half floats is
    /// part of every texel the filter reads, and 32-bit texels are both cheaper and exact.
    #[default]
    Auto,
    /// Always [`LDT_FORMAT`] (for comparisons).
    Rgba,
    /// [`LDT_FORMAT_MONO`] when every LDT is monochrome, else [`LDT_FORMAT`] (for comparisons).
    MonoF16,
    /// `R32Float` when every LDT is monochrome and the device can filter 32-bit floats, else
    /// as [`LdtStorage::MonoF16`] (for comparisons).
    MonoF32,
    /// Bench only (feature `bench`, which `cargo xtask bench` turns on for its lookup log): a
    /// monochrome array of `(size + 1)²` `Rgba32Float` texels each holding the four texels a
    /// bilinear lookup blends (clamp-to-edge), for a shader variant that filters by hand from
    /// one `textureLoad`. Needs `FLOAT32_FILTERABLE` to bind; else as [`LdtStorage::MonoF16`].
    /// The shipped shader cannot read it, so no user of the library gets it by accident.
    #[cfg(feature = "bench")]
    Corners,
}

impl LdtStorage {
    /// The texture format for `ldts` on `gpu`.
    fn format(self, ldts: &[Ldt], gpu: &GpuDevice) -> wgpu::TextureFormat {
        let mono = ldts
            .iter()
            .all(|l| l.texels().iter().all(|c| c[0] == c[1] && c[1] == c[2]));
        let f32_filterable = gpu
            .device
            .features()
            .contains(wgpu::Features::FLOAT32_FILTERABLE);
        let software = gpu.is_software();
        if !mono || self == LdtStorage::Rgba {
            return LDT_FORMAT;
        }
        match self {
            LdtStorage::Auto if software && f32_filterable => wgpu::TextureFormat::R32Float,
            LdtStorage::MonoF32 if f32_filterable => wgpu::TextureFormat::R32Float,
            #[cfg(feature = "bench")]
            LdtStorage::Corners if f32_filterable => wgpu::TextureFormat::Rgba32Float,
            _ => LDT_FORMAT_MONO,
        }
    }
}

/// Uploads one layer of `size × size` linear texels; returns its [`cos_reach`].
fn write_layer(
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
    size: u32,
    layer: u32,
    linear: &[[f32; 3]],
) -> f32 {
    let texels: Vec<[half::f16; 3]> = linear.iter().map(|c| c.map(half::f16::from_f32)).collect();
    let one = half::f16::ONE;
    let format = texture.format();
    let (data, bytes_per_texel, side, reach): (Vec<u8>, u32, u32, f32) = match format {
        // Only `LdtStorage::Corners` (feature `bench`) makes this format.
        #[cfg(feature = "bench")]
        wgpu::TextureFormat::Rgba32Float => {
            let side = size + 1;
            let n = size as i64;
            let at = |i: i64, j: i64| {
                let (i, j) = (i.clamp(0, n - 1), j.clamp(0, n - 1));
                linear[(j * n + i) as usize][0]
            };
            let mut data = Vec::with_capacity((side * side * 16) as usize);
            for j in 0..=n {
                for i in 0..=n {
                    for v in [at(i - 1, j - 1), at(i, j - 1), at(i - 1, j), at(i, j)] {
                        data.extend(v.to_le_bytes());
                    }
                }
            }
            (data, 16, side, cos_reach(&texels, size))
        }
        wgpu::TextureFormat::R32Float => {
            // The reach must see every texel that is non-zero in f32, also those that would
            // round to zero in half precision.
            let tiny = half::f16::from_bits(1);
            let nonzero: Vec<[half::f16; 3]> = linear
                .iter()
                .map(|c| {
                    c.map(|v| match (v == 0.0, half::f16::from_f32(v)) {
                        (false, h) if h.to_f32() == 0.0 => tiny,
                        (_, h) => h,
                    })
                })
                .collect();
            let data = linear.iter().flat_map(|c| c[0].to_le_bytes()).collect();
            (data, 4, size, cos_reach(&nonzero, size))
        }
        f if f == LDT_FORMAT_MONO => {
            let data = texels.iter().flat_map(|c| c[0].to_le_bytes()).collect();
            (data, 2, size, cos_reach(&texels, size))
        }
        _ => {
            let data = texels
                .iter()
                .flat_map(|c| [c[0], c[1], c[2], one])
                .flat_map(half::f16::to_le_bytes)
                .collect();
            (data, 8, size, cos_reach(&texels, size))
        }
    };
    queue.write_texture(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: 0,
            origin: wgpu::Origin3d {
                x: 0,
                y: 0,
                z: layer,
            },
            aspect: wgpu::TextureAspect::All,
        },
        &data,
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(side * bytes_per_texel),
            rows_per_image: Some(side),
        },
        wgpu::Extent3d {
            width: side,
            height: side,
            depth_or_array_layers: 1,
        },
    );
    reach
}

fn create_texture(
    gpu: &GpuDevice,
    ldts: &[Ldt],
    size: u32,
    storage: LdtStorage,
) -> Result<(wgpu::Texture, Vec<f32>, Vec<Profile>), Error> {
    let max = gpu.device.limits().max_texture_dimension_2d;
    if size < 2 || size > max {
        return Err(Error::Invalid {
            what: "LDT size".into(),
            message: format!("{size}; expected 2..={max}"),
        });
    }
    // Layer 0 holds ones: a light without an LDT looks it up like any other (one code path, no
    // branch per light), and gets exactly 1 (every bilinear weight of ones sums to 1).
    let layers = ldts.len() as u32 + 1;
    let max_layers = gpu.device.limits().max_texture_array_layers;
    if layers > max_layers {
        return Err(Error::Invalid {
            what: "number of LDTs".into(),
            message: format!(
                "{}; this adapter holds at most {} in one texture array",
                layers - 1,
                max_layers - 1
            ),
        });
    }
    let format = storage.format(ldts, gpu);
    let side = size + u32::from(format == wgpu::TextureFormat::Rgba32Float);
    let texel_bytes = format.block_copy_size(None).map_or(16, u64::from);
    let bytes = array_bytes(ldts.len(), side, texel_bytes);
    if bytes > LDT_BUDGET_BYTES {
        return Err(Error::Invalid {
            what: "LDT array".into(),
            message: format!(
                "{} LDTs of {size}² texels need {} MiB of GPU memory, over the budget of {} MiB: \
                 lower `[render] ldt_size` (or --ldt-size), or let lights share LDTs",
                layers - 1,
                bytes >> 20,
                LDT_BUDGET_BYTES >> 20
            ),
        });
    }
    let texture = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("ldt array"),
        size: wgpu::Extent3d {
            width: side,
            height: side,
            depth_or_array_layers: layers,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    let ones = vec![[1.0f32; 3]; (size * size) as usize];
    write_layer(&gpu.queue, &texture, size, 0, &ones);
    let (reach, profiles) = ldts
        .iter()
        .enumerate()
        .map(|(k, ldt)| {
            let linear = resample(ldt, size);
            let reach = write_layer(&gpu.queue, &texture, size, k as u32 + 1, &linear);
            (reach, profile(&linear, size))
        })
        .unzip();
    Ok((texture, reach, profiles))
}

/// The uploaded texture array, what it was made from, and its bind group.
pub(crate) struct LdtArray {
    pub texture: wgpu::Texture,
    pub size: u32,
    /// [`ResolvedLight::cos_reach`](super::lights::ResolvedLight::cos_reach) of each LDT (layer k + 1).
    pub reach: Vec<f32>,
    /// The most a lookup of each LDT can return beyond each polar angle (see [`profile`]).
    pub profiles: Vec<Profile>,
    /// The distributions as given, kept to rebuild the array when one changes its storage.
    ldts: Vec<Ldt>,
    storage: LdtStorage,
    pub bind_group: wgpu::BindGroup,
}

impl LdtArray {
    /// Uploads `ldts`, each resampled to `size × size`.
    pub fn new(
        ctx: &GpuContext,
        ldts: &[Ldt],
        size: u32,
        storage: LdtStorage,
    ) -> Result<LdtArray, Error> {
        let gpu = &ctx.gpu;
        let (texture, reach, profiles) = create_texture(gpu, ldts, size, storage)?;
        let view = texture.create_view(&wgpu::TextureViewDescriptor {
            dimension: Some(wgpu::TextureViewDimension::D2Array),
            ..Default::default()
        });
        let bind_group = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("ldt"),
            layout: &ctx.layouts.ldt,
            entries: &[
                bindings::view(BINDING_LDTS, &view),
                bindings::sampler(BINDING_LDT_SAMPLER, &ctx.ldt_sampler),
            ],
        });
        Ok(LdtArray {
            texture,
            size,
            reach,
            profiles,
            ldts: ldts.to_vec(),
            storage,
            bind_group,
        })
    }

    /// Number of LDTs (layers less the layer of ones).
    pub fn len(&self) -> usize {
        self.ldts.len()
    }

    /// Whether the array holds one channel (the shader then reads red for all three).
    pub fn single_channel(&self) -> bool {
        matches!(
            self.texture.format(),
            wgpu::TextureFormat::R16Float | wgpu::TextureFormat::R32Float
        )
    }

    /// Replaces LDT `k`. Returns `Ok(None)` when done in place, or `Ok(Some(array))` with a new
    /// array when the LDT needs another format (a colour LDT into a single-channel array, or
    /// the last colour one replaced).
    pub fn replace(
        &mut self,
        ctx: &GpuContext,
        k: usize,
        ldt: &Ldt,
    ) -> Result<Option<LdtArray>, Error> {
        let gpu = &ctx.gpu;
        if k >= self.ldts.len() {
            return Err(Error::Invalid {
                what: "LDT layer".into(),
                message: format!(
                    "{k} but only {} layers exist; use set_ldts to add",
                    self.ldts.len()
                ),
            });
        }
        let mut ldts = self.ldts.clone();
        ldts[k] = ldt.clone();
        if self.storage.format(&ldts, gpu) != self.texture.format() {
            return LdtArray::new(ctx, &ldts, self.size, self.storage).map(Some);
        }
        let linear = resample(ldt, self.size);
        self.reach[k] = write_layer(&gpu.queue, &self.texture, self.size, k as u32 + 1, &linear);
        self.profiles[k] = profile(&linear, self.size);
        self.ldts = ldts;
        Ok(None)
    }

    /// The storage policy the array was made with.
    pub fn storage(&self) -> LdtStorage {
        self.storage
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn f16s(texels: &[[f32; 3]]) -> Vec<[half::f16; 3]> {
        texels.iter().map(|c| c.map(half::f16::from_f32)).collect()
    }

    #[test]
    fn lookups_beyond_the_reach_are_exactly_zero() {
        // A 40° beam baked at 64²: the CPU sampler (wgpu's bilinear filter) must return exactly
        // zero for every direction whose cos θ is below the reach, whatever φ.
        let opts = gonio_scene::ldt::BakeOptions {
            size: 64,
            samples: 2,
            source: None,
        };
        let beam = Ldt::bake_fn(
            |theta, _| {
                if theta < 40f64.to_radians() {
                    500.0
                } else {
                    0.0
                }
            },
            &opts,
        );
        let texels: Vec<[f32; 3]> = beam
            .texels()
            .iter()
            .map(|c| c.map(|v| half::f16::from_f32(v).to_f32()))
            .collect();
        let reach = cos_reach(&f16s(&texels), 64);
        assert!(reach > -1.0 && reach < 40f32.to_radians().cos(), "{reach}");
        let rounded = Ldt::new(64, texels, Default::default()).unwrap();
        let mut checked = 0;
        for a in 0..200 {
            for b in 0..36 {
                let theta = std::f64::consts::PI * a as f64 / 199.0;
                let phi = std::f64::consts::TAU * b as f64 / 36.0;
                let (s, t) = gonio_scene::ldt::st_from_angles(theta, phi);
                let v = rounded.sample_st(s as f32, t as f32);
                if (theta.cos() as f32) < reach {
                    assert_eq!(v, [0.0; 3], "θ = {theta}, φ = {phi}");
                    checked += 1;
                }
            }
        }
        assert!(checked > 1000);
    }
}
