//! The light record as the shader reads it, and the storage buffer that holds them all.
//!
//! A [`Light`] (what the viewer edits) is resolved into a [`ResolvedLight`] (its frame as three
//! unit axes, its LDT layer, reach and shadow slot: what the clusters and the shadow atlas read
//! on the CPU; never uploaded as such) and then packed into the 64-byte `LightRecord` the
//! buffer holds (48 bytes of a point's data, and its luminous opening, which the shader reads
//! one component of unless a point is near the luminaire). The
//! record is small on purpose: on lavapipe every component a fragment reads from the light buffer
//! costs a loop over the SIMD lanes, and those reads were a third of the LDT lookup's cost. The
//! frame travels as one quaternion (4 components instead of S, O and O × S, 9), and "off" is a
//! negative layer, so the goniometric path reads 5 components more than a point light instead
//! of 11.

use bytemuck::{Pod, Zeroable};
use wgpu::util::DeviceExt;

use gonio_scene::Light;

/// A light resolved for drawing: its frame as three unit axes, LDT layer, reach and shadow slot,
/// before it is packed into the shader's `LightRecord`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct ResolvedLight {
    /// Position, metres.
    pub position: [f32; 3],
    /// LDT layer, −1 for none.
    pub layer: i32,
    /// S, unit.
    pub aim: [f32; 3],
    /// 1 = on.
    pub enabled: u32,
    /// O, unit, ⟂ S.
    pub orient: [f32; 3],
    /// cos θ of the light's reach: where cos θ is below this, every texel the LDT lookup could
    /// read is zero, so the shader skips the light exactly. −2 = reaches everywhere (the value
    /// [`ResolvedLight::from_light`] gives; the GPU scene fills it in from its LDT layer).
    pub cos_reach: f32,
    /// O × S.
    pub side: [f32; 3],
    /// The light's slot in the shadow atlas (its cube record), −1 when it casts no shadow (the
    /// GPU scene fills it in).
    pub shadow_slot: i32,
    /// Candela per channel for an LDT value of 1.
    pub colour: [f32; 3],
    /// Padding.
    pub _pad2: f32,
    /// The luminous opening as the picture draws it ([`opening_record`]): half length along O,
    /// half width along W, shape (0 rectangle, 1 ellipse), size (0 for a point).
    pub opening: [f32; 4],
}

/// The opening as the shader reads it (`Light.opening`, `shaders/area.wgsl`): half its extent
/// along O, half along W, its shape (below) and its size, the diagonal the five-times rule
/// measures against (as gonio-raycast's, height included). The half height along S is not
/// stored: the shader takes it from the size (size² = the three extents' squares), which keeps
/// the light record at 64 bytes. A point is all zeros.
///
/// Shapes: 0 a flat rectangle (a line when its width is 0), 1 a flat ellipse or disc, 2 a box
/// (a rectangle with luminous sides), 3 an ellipsoid or sphere, 4 a cylinder along S
/// (vertical), 5 one along O, 6 one along W (horizontal). The first two are what the
/// cross-section across S of every shape is too: the soft shadows' taps lie on it.
pub fn opening_record(opening: &gonio_scene::Opening) -> [f32; 4] {
    use gonio_scene::Opening as O;
    use gonio_scene::OpeningAxis as Axis;
    if opening.is_point() {
        return [0.0; 4];
    }
    let [length, width, _] = opening.extents();
    let shape = match opening {
        O::Point | O::Rectangle { .. } => 0.0,
        O::Disc { .. } | O::Ellipse { .. } => 1.0,
        O::RectangleWithSides { .. } => 2.0,
        O::Sphere { .. } | O::Ellipsoid { .. } => 3.0,
        O::VerticalCylinder { .. } => 4.0,
        O::HorizontalCylinder {
            along: Axis::Length,
            ..
        } => 5.0,
        O::HorizontalCylinder {
            along: Axis::Width, ..
        } => 6.0,
    };
    [
        (length / 2.0) as f32,
        (width / 2.0) as f32,
        shape,
        opening.size() as f32,
    ]
}

impl ResolvedLight {
    /// Packs a light for the GPU.
    pub fn from_light(l: &Light) -> ResolvedLight {
        let (s, o, p) = l.frame();
        let f = |v: [f64; 3]| v.map(|c| c as f32);
        ResolvedLight {
            position: f(l.position),
            layer: l.ldt.map_or(-1, |k| k as i32),
            aim: f(s),
            enabled: u32::from(l.enabled && l.intensity > 0.0),
            orient: f(o),
            cos_reach: -2.0,
            side: f(p),
            shadow_slot: -1,
            colour: l.colour(),
            _pad2: 0.0,
            opening: opening_record(&l.opening),
        }
    }
}

/// The light as the shader reads it (64 bytes; `Light` in `shaders/light.wgsl`).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub(crate) struct LightRecord {
    pub position: [f32; 3],
    /// −1 = off; else the texture-array layer (0 is the isotropic layer of ones, LDT k is layer
    /// k + 1) in the low [`LAYER_BITS`] bits and 1 + the shadow cube (0 = none) above them.
    pub layer: i32,
    /// Unit quaternion (x, y, z, w) turning the local axes (O, S × O, S) into world axes.
    pub frame: [f32; 4],
    pub colour: [f32; 3],
    pub cos_reach: f32,
    pub opening: [f32; 4],
}

/// Bits of [`LightRecord::layer`] that hold the texture-array layer (`& 0xFFF` in the shader);
/// arrays have at most 2048 layers.
pub(crate) const LAYER_BITS: u32 = 12;

impl LightRecord {
    fn from_gpu(g: &ResolvedLight) -> LightRecord {
        let v = |a: [f32; 3]| glam::DVec3::from(a.map(f64::from));
        let (o, s) = (v(g.orient), v(g.aim));
        // (O, S × O, S) is right-handed (O × (S × O) = S for unit O ⟂ S), so it is a rotation.
        let q = glam::DQuat::from_mat3(&glam::DMat3::from_cols(o, s.cross(o), s)).normalize();
        LightRecord {
            position: g.position,
            layer: if g.enabled == 0 {
                -1
            } else {
                (g.layer + 1) | ((g.shadow_slot + 1) << LAYER_BITS)
            },
            frame: [q.x as f32, q.y as f32, q.z as f32, q.w as f32],
            colour: g.colour,
            cos_reach: g.cos_reach,
            opening: g.opening,
        }
    }
}

/// The reach of LDT `layer` (−2, everywhere, for a light without an LDT).
pub(crate) fn layer_reach(reach: &[f32], layer: i32) -> f32 {
    usize::try_from(layer)
        .ok()
        .and_then(|k| reach.get(k).copied())
        .unwrap_or(-2.0)
}

/// `lights` packed with the reach of their LDT layers (`reach[k]` for LDT k) and their shadow
/// cubes (`cubes[i]` for light i, −1 for none).
pub(crate) fn pack(lights: &[Light], reach: &[f32], cubes: &[i32]) -> Vec<ResolvedLight> {
    lights
        .iter()
        .enumerate()
        .map(|(i, l)| {
            let mut g = ResolvedLight::from_light(l);
            g.cos_reach = layer_reach(reach, g.layer);
            g.shadow_slot = cubes.get(i).copied().unwrap_or(-1);
            g
        })
        .collect()
}

/// The bytes the light buffer receives for `packed`: one `LightRecord` each, and one zeroed
/// record when there are none (a storage binding must not be empty; the shader reads
/// `light_count` = 0 entries of it).
pub(crate) fn buffer_bytes(packed: &[ResolvedLight]) -> Vec<u8> {
    let mut records: Vec<LightRecord> = packed.iter().map(LightRecord::from_gpu).collect();
    if records.is_empty() {
        records.push(LightRecord::zeroed());
    }
    bytemuck::cast_slice(&records).to_vec()
}

/// The light storage buffer and what it holds.
pub(crate) struct LightBuffer {
    pub buffer: wgpu::Buffer,
    /// Records the buffer has room for.
    capacity: usize,
    /// The lights as packed, kept to refill `cos_reach` when an LDT changes.
    pub packed: Vec<ResolvedLight>,
}

impl LightBuffer {
    pub fn new(device: &wgpu::Device, packed: Vec<ResolvedLight>) -> LightBuffer {
        let bytes = buffer_bytes(&packed);
        LightBuffer {
            buffer: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("lights"),
                contents: &bytes,
                usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
            }),
            capacity: packed.len().max(1),
            packed,
        }
    }

    /// Number of lights.
    pub fn len(&self) -> usize {
        self.packed.len()
    }

    /// Replaces the contents; returns true when the buffer had to grow (a new buffer, so the
    /// bind group that holds it must be made again).
    pub fn write(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        packed: Vec<ResolvedLight>,
    ) -> bool {
        if packed.len() > self.capacity {
            *self = LightBuffer::new(device, packed);
            return true;
        }
        queue.write_buffer(&self.buffer, 0, &buffer_bytes(&packed));
        self.packed = packed;
        false
    }

    /// Refills every light's `cos_reach` from `reach` (after an LDT changed) and uploads.
    pub fn refresh_reach(&mut self, queue: &wgpu::Queue, reach: &[f32]) {
        for l in &mut self.packed {
            l.cos_reach = layer_reach(reach, l.layer);
        }
        queue.write_buffer(&self.buffer, 0, &buffer_bytes(&self.packed));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn light(aim: [f64; 3], orient: [f64; 3], ldt: Option<usize>, enabled: bool) -> Light {
        Light {
            name: "a".into(),
            ldt,
            position: [1.0, 2.0, 3.0],
            aim,
            orient,
            intensity: 0.5,
            candela_scale: 1000.0,
            cct_k: None,
            enabled,
            shadows: true,
            opening: crate::Opening::Point,
        }
    }

    #[test]
    fn the_buffer_holds_what_the_shader_reads_frame_layer_colour_and_reach() {
        let (stride, members) = crate::shaders::struct_layout(&crate::shaders::forward(), "Light");
        let at = |field: &str| {
            members
                .iter()
                .find(|(n, _)| n == field)
                .map(|(_, o)| *o)
                .unwrap_or_else(|| panic!("no member {field}"))
        };
        assert_eq!(stride, 64, "the record is 64 bytes for the shader");
        // Frames with every kind of rotation, including half turns (w = 0), where building a
        // quaternion from a matrix is most fragile; orientations not yet orthogonal to the aim.
        let frames = [
            ([0.0, -1.0, 0.0], [1.0, 0.0, 0.0]),
            ([0.0, 0.0, 1.0], [1.0, 0.0, 0.0]),
            ([0.0, 0.0, -2.0], [-1.0, 0.0, 0.3]),
            ([0.6, 0.0, 0.8], [0.0, 1.0, 0.0]),
            ([0.48, 0.6, 0.64], [0.8, 0.0, -0.6]),
        ];
        let lights: Vec<Light> = frames
            .iter()
            .enumerate()
            .map(|(k, (a, o))| light(*a, *o, k.checked_sub(1), true))
            .chain([light([0.0, -1.0, 0.0], [1.0, 0.0, 0.0], Some(0), false)])
            .collect();
        // Light 2 is a 1.2 m × 0.1 m rectangle: half length 0.6 along O, half width 0.05
        // along W, shape 0, size √(1.2² + 0.1²); the others are points (all zeros).
        let mut lights = lights;
        lights[2].opening = crate::Opening::Rectangle {
            width: 0.1,
            length: 1.2,
        };
        let rect = [0.6, 0.05, 0.0, (1.44f64 + 0.01).sqrt()];
        let reach = [0.25, 0.5, 0.75, -0.5];
        // Lights 1 and 3 cast shadows from cubes 0 and 7.
        let cubes = [-1, 0, -1, 7, -1, -1];
        let bytes = buffer_bytes(&pack(&lights, &reach, &cubes));
        assert_eq!(bytes.len(), stride * lights.len());
        let f32s = |off: usize, n: usize| -> Vec<f64> {
            (0..n)
                .map(|i| {
                    let b = &bytes[off + 4 * i..off + 4 * i + 4];
                    f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
                })
                .collect()
        };
        let i32_at = |off: usize| {
            i32::from_le_bytes([bytes[off], bytes[off + 1], bytes[off + 2], bytes[off + 3]])
        };
        for (k, l) in lights.iter().enumerate() {
            let base = k * stride;
            let layer = i32_at(base + at("layer"));
            if !l.enabled {
                assert_eq!(layer, -1, "a light that is off reads layer −1");
                continue;
            }
            // No LDT reads the layer of ones, 0; LDT k reads layer k + 1; above 12 bits, 1 + the
            // shadow cube (as the shader unpacks it: `& 0xFFF`, `>> 12`).
            assert_eq!(
                layer & 0xFFF,
                l.ldt.map_or(0, |k| k as i32 + 1),
                "light {k}"
            );
            assert_eq!((layer >> 12) - 1, cubes[k], "light {k}");
            assert_eq!(f32s(base + at("position"), 3), vec![1.0, 2.0, 3.0]);
            let opening = f32s(base + at("opening"), 4);
            let want = if k == 2 { rect } else { [0.0; 4] };
            for (got, want) in opening.iter().zip(want) {
                assert!((got - want).abs() < 1e-6, "light {k}: opening {opening:?}");
            }
            assert_eq!(f32s(base + at("colour"), 3), vec![500.0; 3]);
            let want_reach = l.ldt.map_or(-2.0, |k| reach[k]);
            assert_eq!(f32s(base + at("cos_reach"), 1), vec![f64::from(want_reach)]);
            let q = f32s(base + at("frame"), 4);
            let q = glam::DQuat::from_xyzw(q[0], q[1], q[2], q[3]);
            // Against the axes of the frame, computed here from aim and orient by Gram–Schmidt.
            let s = glam::DVec3::from(l.aim).normalize();
            let o0 = glam::DVec3::from(l.orient);
            let o = (o0 - s * o0.dot(s)).normalize();
            for (local, want) in [
                (glam::DVec3::X, o),
                (glam::DVec3::Y, s.cross(o)),
                (glam::DVec3::Z, s),
            ] {
                let got = q * local;
                assert!((got - want).length() < 1e-6, "light {k}: {got} vs {want}");
            }
        }
        // No lights: one zeroed record, so the binding is never empty.
        assert_eq!(buffer_bytes(&[]), vec![0u8; stride]);
    }

    #[test]
    fn gpu_light_has_an_orthonormal_frame_and_photometric_colour() {
        let mut l = light([0.0, -2.0, 0.0], [1.0, 0.5, 0.0], Some(0), true);
        l.position = [0.0, 2.0, 0.0];
        let g = ResolvedLight::from_light(&l);
        assert_eq!(g.aim, [0.0, -1.0, 0.0]);
        assert_eq!(g.orient, [1.0, 0.0, 0.0]);
        // O × S for S = −Y, O = +X: X × (−Y) = −Z.
        assert_eq!(g.side, [0.0, 0.0, -1.0]);
        assert_eq!(g.colour, [500.0; 3]);
    }
}
