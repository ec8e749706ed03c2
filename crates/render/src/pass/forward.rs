//! The forward pass: every fragment lit by the lights of its cluster (see
//! [`clusters`](crate::gpu::clusters); every light when clustering is off), into the HDR
//! luminance and illuminance attachments. One pipeline per [`Shading`] mode, shadows on or
//! off and the other override constants (`Variant`), so no fragment branches on them (a frame
//! without shadows runs exactly the unshadowed shader). In physical shading the triangles near
//! a luminous opening (`gpu/near.rs`) are drawn last with the `AREA` pipelines (1 flat
//! openings, 2 solids too), every other triangle with the point pipeline. Where the lists save
//! next to nothing (`ClusterStats::every_light`), the point pipeline is one made with
//! `CLUSTERED` = 0, which reads none; a scene without textures or without a light map is drawn
//! with `TEXTURED` or `INDIRECT` = 0, which sample none.

use super::{ScenePipeline, program, scene_pipeline};
use crate::gpu::bindings::{GROUP_LDT, GROUP_SCENE, GROUP_SHADOW, GROUP_VIEW, Layouts};
use crate::gpu::scene::GpuScene;
use crate::gpu::target::{DEPTH_FORMAT, HDR_FORMAT, RenderTarget};
use crate::gpu::views::Views;
use gonio_scene::desc::Shading;

/// One forward pass: what is drawn, from which view, how, and into what.
#[derive(Clone, Copy)]
pub struct ForwardPass<'a> {
    /// The uploaded scene.
    pub scene: &'a GpuScene,
    /// The views, written before the pass is recorded.
    pub views: &'a Views,
    /// The slot of `views` to see the scene from.
    pub view: usize,
    /// Which shading model.
    pub shading: Shading,
    /// Whether lights look up their shadow maps (recorded before, in the same encoder).
    pub shadows: bool,
    /// Where the luminance and illuminance go.
    pub target: &'a RenderTarget,
}

/// What a draw's forward pipeline is specialised for beyond shadows on or off: the shader's
/// `SHADING`, `AREA`, `CLUSTERED`, `TEXTURED` and `INDIRECT` constants. lavapipe runs every
/// branch of a fragment shader whether a lane takes it or not, so code a draw cannot need is
/// compiled out rather than skipped:
/// - `area`: the area sources of `area.wgsl` (1 flat openings, 2 solids too; physical shading
///   only), for the triangles near a luminous opening (gpu/near.rs). With the area code in
///   it, the paper's workload lit by points took 1,016 ms with shadows and 561 ms without,
///   against 443 and 312 ms without it (one run each, idle machine).
/// - `clustered`: off for frames whose lists save nothing (no cluster found, no list read;
///   see `ClusterStats::every_light`). The paper's workload, whose eight lights reach nearly
///   every cluster, took 230 ms a frame with the lists and 214 ms without, 298 against
///   322 ms with shadows (two runs each, idle machine).
/// - `textured`, `indirect`: off for scenes without any material texture, or without a
///   light map: the texel's sample and the light map's three loads at every pixel. The
///   paper's workload (neither) took 268–352 ms a frame without them against 324–386 ms
///   with them, 416–533 against 450–558 ms with shadows (three rounds, the machine loaded).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Variant {
    shading: Shading,
    area: u8,
    clustered: bool,
    textured: bool,
    indirect: bool,
}

/// How many [`Variant`]s there are: 3 shadings × 3 areas × 2 × 2 × 2.
const VARIANTS: usize = 72;

impl Variant {
    /// Its slot among [`VARIANTS`].
    fn slot(self) -> usize {
        let shading = shading_constant(self.shading) as usize;
        let bits = usize::from(self.clustered) << 2
            | usize::from(self.textured) << 1
            | usize::from(self.indirect);
        (shading * 3 + usize::from(self.area.min(2))) * 8 + bits
    }
}

/// The forward pass's pipelines: per [`Variant`], without and with shadow lookups; and the
/// luminous faces (`shaders/face.wgsl`), drawn after the scene in physical shading.
pub(crate) struct ForwardPipelines {
    /// Made on first use: lavapipe takes a while to compile each, and a scene draws with one
    /// or two.
    pairs: Box<[std::sync::OnceLock<[wgpu::RenderPipeline; 2]>]>,
    /// What `pairs` are made from.
    device: wgpu::Device,
    module: wgpu::ShaderModule,
    layout: wgpu::PipelineLayout,
    faces: wgpu::RenderPipeline,
}

/// The value of the shader's `SHADING` constant for `shading`.
fn shading_constant(shading: Shading) -> f64 {
    match shading {
        Shading::Physical => 0.0,
        Shading::Paper => 1.0,
        Shading::Point => 2.0,
    }
}

impl ForwardPipelines {
    /// Builds the pipelines from `wgsl`, the composed forward shader (or a variant of it with
    /// the same bindings, entry points and override constants).
    pub fn new(device: &wgpu::Device, layouts: &Layouts, wgsl: &str) -> ForwardPipelines {
        let (module, layout) = program(
            device,
            "forward",
            wgsl,
            &[
                (GROUP_VIEW, &layouts.view),
                (GROUP_SCENE, &layouts.scene),
                (GROUP_LDT, &layouts.ldt),
                (GROUP_SHADOW, &layouts.shadow),
            ],
        );
        ForwardPipelines {
            pairs: (0..VARIANTS).map(|_| std::sync::OnceLock::new()).collect(),
            faces: face_pipeline(device, &layout, &module),
            device: device.clone(),
            module,
            layout,
        }
    }

    /// The pipeline for `variant`, shadows or not.
    fn pipeline(&self, variant: Variant, shadows: bool) -> &wgpu::RenderPipeline {
        let pair = self.pairs[variant.slot()]
            .get_or_init(|| forward_pair(&self.device, &self.layout, &self.module, variant));
        &pair[usize::from(shadows)]
    }

    /// Records the pass as `p` says into `encoder`, optionally with GPU timestamps at its start
    /// and end.
    pub fn record(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        p: &ForwardPass<'_>,
        timestamp_writes: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        let ForwardPass {
            scene,
            views,
            view,
            shading,
            shadows,
            target,
        } = *p;
        let clear = |view| {
            Some(wgpu::RenderPassColorAttachment {
                view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                    store: wgpu::StoreOp::Store,
                },
            })
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("forward"),
            color_attachments: &[clear(&target.hdr_view), clear(&target.lux_view)],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &target.depth_view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(0.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        if scene.index_count == 0 {
            return;
        }
        let (view_group, offset) = views.bind(view);
        let variant = |area, clustered| Variant {
            shading,
            area,
            clustered,
            textured: scene.textured(),
            indirect: scene.has_light_map(),
        };
        let clustered = !scene.lists_save_nothing();
        pass.set_pipeline(self.pipeline(variant(0, clustered), shadows));
        pass.set_bind_group(GROUP_VIEW, view_group, &[offset]);
        pass.set_bind_group(GROUP_SCENE, &scene.scene_group, &[]);
        pass.set_bind_group(GROUP_LDT, &scene.ldts.bind_group, &[]);
        pass.set_bind_group(GROUP_SHADOW, &scene.shadows.bind_group, &[]);
        pass.set_vertex_buffer(0, scene.vertices.slice(..));
        pass.set_index_buffer(scene.indices.slice(..), wgpu::IndexFormat::Uint32);
        // The triangles near a luminous opening (the last ones, see gpu/near.rs) with the
        // area sources' shader; all others, and all in the other shadings, with points.
        let near = match shading {
            Shading::Physical => scene.near_triangles * 3,
            Shading::Paper | Shading::Point => 0,
        };
        let far = scene.index_count - near;
        if far > 0 {
            pass.draw_indexed(0..far, 0, 0..1);
        }
        if near > 0 {
            // Solids' faces only where a light that is on has one.
            let solid = packed_solid(scene);
            let area = if solid { 2 } else { 1 };
            pass.set_pipeline(self.pipeline(variant(area, true), shadows));
            pass.draw_indexed(far..scene.index_count, 0, 0..1);
        }
        // The luminous openings over the scene (a light without one draws nothing; a scene of
        // points records no draw at all).
        let packed = scene.packed_lights();
        let lights = packed.len() as u32;
        if shading == Shading::Physical && packed.iter().any(|l| l.opening[3] > 0.0) {
            pass.set_pipeline(&self.faces);
            pass.draw(0..face_vertices(packed), 0..lights);
        }
    }
}

/// Whether a light that is on has a solid opening (shape 2 or more, see
/// [`opening_record`](crate::gpu::lights::opening_record)).
fn packed_solid(scene: &GpuScene) -> bool {
    scene
        .packed_lights()
        .iter()
        .any(|l| l.enabled == 1 && l.opening[3] > 0.0 && l.opening[2] >= 2.0)
}

/// Vertices per light of the luminous faces' draw (`face.wgsl`): two triangles for a flat
/// opening, a box's twelve, a cylinder's 16 quads round and two 16-triangle ends, an
/// ellipsoid's 8 × 16 quads; the most any light needs (fewer are degenerate).
fn face_vertices(packed: &[crate::gpu::ResolvedLight]) -> u32 {
    packed
        .iter()
        .filter(|l| l.enabled == 1 && l.opening[3] > 0.0)
        .map(|l| match l.opening[2] as u32 {
            0 | 1 => 6,
            2 => 36,
            3 => 768,
            _ => 192,
        })
        .max()
        .unwrap_or(6)
}

/// The forward pipelines for `variant`, without and with shadow lookups.
fn forward_pair(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    module: &wgpu::ShaderModule,
    variant: Variant,
) -> [wgpu::RenderPipeline; 2] {
    let flag = |on: bool| f64::from(u8::from(on));
    let make_with = |shadows: bool| {
        let constants = [
            ("SHADING", shading_constant(variant.shading)),
            ("SHADOWS", flag(shadows)),
            ("AREA", f64::from(variant.area)),
            ("CLUSTERED", flag(variant.clustered)),
            ("TEXTURED", flag(variant.textured)),
            ("INDIRECT", flag(variant.indirect)),
        ];
        let options = wgpu::PipelineCompilationOptions {
            constants: &constants,
            zero_initialize_workgroup_memory: false,
        };
        scene_pipeline(
            device,
            ScenePipeline {
                label: "forward",
                layout,
                module,
                vertex_entry: "vs_main",
                vertex_buffer: true,
                fragment_entry: Some("fs_main"),
                options,
                depth_format: DEPTH_FORMAT,
                // Reversed depth: nearer is larger.
                depth_compare: wgpu::CompareFunction::Greater,
                targets: &[Some(HDR_FORMAT.into()), Some(HDR_FORMAT.into())],
            },
        )
    };
    [make_with(false), make_with(true)]
}

/// The luminous faces' pipeline: no vertex buffer (the quads come from the light records),
/// depth tested against the scene (a face wins a tie with the housing it lies on), both sides,
/// and the illuminance attachment not written (a face is a source, not a receiver).
fn face_pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    module: &wgpu::ShaderModule,
) -> wgpu::RenderPipeline {
    let targets = [
        Some(HDR_FORMAT.into()),
        Some(wgpu::ColorTargetState {
            format: HDR_FORMAT,
            blend: None,
            write_mask: wgpu::ColorWrites::empty(),
        }),
    ];
    scene_pipeline(
        device,
        ScenePipeline {
            label: "luminous faces",
            layout,
            module,
            vertex_entry: "vs_face",
            vertex_buffer: false,
            fragment_entry: Some("fs_face"),
            options: Default::default(),
            depth_format: DEPTH_FORMAT,
            // Reversed depth: nearer is larger.
            depth_compare: wgpu::CompareFunction::GreaterEqual,
            targets: &targets,
        },
    )
}
