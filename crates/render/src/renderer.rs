//! The [`Renderer`]: an opened GPU, the bind-group layouts and the passes, and the frame as a
//! sequence of them (views written, forward pass, display pass, read-back).

use crate::error::Error;
use crate::frame::{Display, FrameSettings, OutputSettings};
use crate::gpu::context::GpuContext;
use crate::gpu::device::{GpuDevice, GpuOptions};
use crate::gpu::ldt_array::LdtStorage;
use crate::gpu::readback;
use crate::gpu::scene::GpuScene;
use crate::gpu::target::{LDR_FORMAT, RenderTarget, texture_2d};
use crate::gpu::views::{View, Views};
use crate::pass::display::DisplayPass;
use crate::pass::forward::{ForwardPass, ForwardPipelines};
use crate::pass::shadow::ShadowPass;
use gonio_scene::Scene;
use gonio_scene::desc::{Exposure, Shading};
use gonio_scene::{HdrImage, RenderedImage};
use gonio_scene::{auto_ev100, ev100_of};

/// Owns the GPU and the passes; renders any number of [`GpuScene`]s into [`RenderTarget`]s.
pub struct Renderer {
    ctx: GpuContext,
    forward: ForwardPipelines,
    shadow: ShadowPass,
    display: DisplayPass,
}

impl AsRef<GpuContext> for Renderer {
    fn as_ref(&self) -> &GpuContext {
        &self.ctx
    }
}

impl Renderer {
    /// A renderer on any adapter: `WGPU_BACKEND` is honoured, no surface is needed.
    pub fn new(options: &GpuOptions) -> Result<Renderer, Error> {
        Ok(Renderer::from_device(GpuDevice::new(options)?))
    }

    /// A renderer on an adapter of `instance` that can present to `surface` (for a window).
    pub async fn with_instance(
        instance: wgpu::Instance,
        surface: Option<&wgpu::Surface<'_>>,
        power_preference: wgpu::PowerPreference,
    ) -> Result<Renderer, Error> {
        let options = GpuOptions {
            power_preference,
            ..Default::default()
        };
        Ok(Renderer::from_device(
            GpuDevice::open(instance, surface, &options).await?,
        ))
    }

    /// Builds the passes on an opened device.
    pub fn from_device(gpu: GpuDevice) -> Renderer {
        Renderer::from_device_with_forward_shader(gpu, &crate::shaders::forward())
    }

    /// Like [`Renderer::from_device`], with `forward_wgsl` in place of the composed forward
    /// shader ([`crate::shaders::forward`]). It must keep that shader's bindings, entry points
    /// and `SHADING` constant; this exists so that the benchmarks can time variants of the
    /// lookup against the real pipelines.
    pub fn from_device_with_forward_shader(gpu: GpuDevice, forward_wgsl: &str) -> Renderer {
        let ctx = GpuContext::new(gpu);
        let forward = ForwardPipelines::new(ctx.device(), &ctx.layouts, forward_wgsl);
        let display = DisplayPass::new(ctx.device(), &ctx.layouts, &crate::shaders::display());
        let shadow = ShadowPass::new(ctx.device(), &ctx.layouts, &crate::shaders::shadow_depth());
        Renderer {
            ctx,
            forward,
            shadow,
            display,
        }
    }

    /// The opened GPU.
    pub fn gpu(&self) -> &GpuDevice {
        &self.ctx.gpu
    }
    /// The adapter in use (name, backend, driver).
    pub fn adapter_info(&self) -> wgpu::AdapterInfo {
        self.ctx.gpu.adapter.get_info()
    }
    /// A one-line description of the adapter.
    pub fn adapter_summary(&self) -> String {
        self.ctx.gpu.adapter_summary()
    }
    /// The wgpu instance (for creating surfaces).
    pub fn instance(&self) -> &wgpu::Instance {
        &self.ctx.gpu.instance
    }
    /// The adapter.
    pub fn adapter(&self) -> &wgpu::Adapter {
        &self.ctx.gpu.adapter
    }
    /// The device.
    pub fn device(&self) -> &wgpu::Device {
        &self.ctx.gpu.device
    }
    /// The queue.
    pub fn queue(&self) -> &wgpu::Queue {
        &self.ctx.gpu.queue
    }

    /// The device, layouts and sampler GPU resources are made with.
    pub fn context(&self) -> &GpuContext {
        &self.ctx
    }

    /// A buffer of `capacity` view slots (see [`Views`]).
    pub fn create_views(&self, capacity: usize) -> Views {
        Views::new(self, capacity)
    }

    /// Writes `views` into slots `first..` of `views_buffer`; call before recording the passes
    /// that read them.
    pub fn write_views(
        &self,
        views_buffer: &Views,
        first: usize,
        views: &[View],
    ) -> Result<(), Error> {
        views_buffer.write(self, first, views)
    }

    /// Uploads a scene: geometry, materials, lights and every LDT resampled to `ldt_size`.
    pub fn upload(&self, scene: &Scene, ldt_size: u32) -> Result<GpuScene, Error> {
        self.upload_with(scene, ldt_size, LdtStorage::Auto)
    }

    /// [`Renderer::upload`] with a choice of LDT storage.
    pub fn upload_with(
        &self,
        scene: &Scene,
        ldt_size: u32,
        ldt_storage: LdtStorage,
    ) -> Result<GpuScene, Error> {
        GpuScene::new(&self.ctx, scene, ldt_size, ldt_storage)
    }

    /// Creates the attachments for `width × height` frames.
    pub fn create_target(&self, width: u32, height: u32) -> Result<RenderTarget, Error> {
        RenderTarget::new(&self.ctx.gpu.device, width, height)
    }

    /// Records the depth passes of every shadow-map face `scene`'s lights need for `shading`
    /// that is not rendered for their present positions (none when no light moved); returns how
    /// many. Call before [`Renderer::record_forward`] with shadows, in the same encoder.
    pub fn record_shadows(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        scene: &GpuScene,
        shading: Shading,
    ) -> Result<usize, Error> {
        scene.shadows.update(
            &self.ctx,
            scene.packed_lights(),
            shading == Shading::Point,
            |encoder, views, page, faces| {
                self.shadow.record_page(encoder, scene, views, page, faces)
            },
            encoder,
        )?;
        Ok(scene.shadow_faces_rendered())
    }

    /// Renders `scene` as `frame` into `target` and submits: the shadow faces that are stale
    /// (when the frame has shadows), the camera into the scene's own view slot, then the forward
    /// pass.
    pub fn render(&self, scene: &GpuScene, frame: &FrameSettings, target: &RenderTarget) {
        let view = View::from_camera(
            &frame.camera,
            target.width(),
            target.height(),
            frame.ambient_cd_m2,
        );
        // Slot 0 always exists, so this cannot fail.
        let _ = scene.views.write(self, 0, &[view]);
        self.prepare_clusters(scene, &view, frame.shading);
        let mut encoder = self.encoder("forward");
        // Only a view slot out of range can fail here, and the face slots always exist.
        let shadows = frame.shadows
            && self
                .record_shadows(&mut encoder, scene, frame.shading)
                .is_ok();
        let pass = ForwardPass {
            scene,
            views: &scene.views,
            view: 0,
            shading: frame.shading,
            shadows,
            target,
        };
        self.record_forward(&mut encoder, &pass, None);
        self.ctx.gpu.queue.submit([encoder.finish()]);
    }

    /// Makes `scene`'s clustered light lists for `view` (the lights each part of its frustum
    /// can see; see [`crate::gpu::clusters`]) and uploads them, unless they were made for the
    /// same view, lights and shading. [`Renderer::render`] calls it; call it before recording a
    /// forward pass of your own from `view`. A pass from another view is still exact (its
    /// fragments outside the lists' frustum shade every light), only slower.
    pub fn prepare_clusters(&self, scene: &GpuScene, view: &View, shading: Shading) {
        scene.prepare_clusters(&self.ctx, view.view_proj, shading == Shading::Point);
    }

    /// Records the forward pass into `encoder` (the caller submits): what [`ForwardPass`] says,
    /// with the view slot written before with [`Renderer::write_views`] and, with shadows, after
    /// [`Renderer::record_shadows`]; optionally with GPU timestamps at the start and end of the
    /// pass (for benchmarks). Nothing is written to the GPU here, so any number of passes can go
    /// into one submission.
    pub fn record_forward(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        pass: &ForwardPass<'_>,
        timestamp_writes: Option<wgpu::RenderPassTimestampWrites<'_>>,
    ) {
        debug_assert!(
            pass.views.has(pass.view),
            "view slot {} out of range",
            pass.view
        );
        self.forward.record(encoder, pass, timestamp_writes);
    }

    /// Draws `target` through the display pass into `view` (of `format`, the same size as the
    /// target: an offscreen texture or a surface texture). sRGB encoding is done by the hardware
    /// for `*Srgb` formats and by the shader otherwise.
    pub fn display(
        &self,
        target: &RenderTarget,
        display: &Display,
        view: &wgpu::TextureView,
        format: wgpu::TextureFormat,
    ) {
        let mut encoder = self.encoder("display");
        self.record_display(&mut encoder, target, display, view, format);
        self.ctx.gpu.queue.submit([encoder.finish()]);
    }

    /// Records the display pass into `encoder` (the caller submits; e.g. together with the
    /// forward pass and a UI pass into a surface texture).
    pub fn record_display(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        target: &RenderTarget,
        display: &Display,
        view: &wgpu::TextureView,
        format: wgpu::TextureFormat,
    ) {
        self.display
            .record(&self.ctx, encoder, target, display, view, format);
    }

    fn encoder(&self, label: &str) -> wgpu::CommandEncoder {
        self.ctx
            .device()
            .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some(label) })
    }

    /// Blocks until the GPU has finished all submitted work (for timing and read-back).
    pub fn wait_idle(&self) -> Result<(), Error> {
        self.ctx.gpu.wait_idle()
    }

    /// Reads a whole 2D texture back (waiting for the GPU): rows from the top, tightly packed,
    /// `bytes_per_pixel` per texel. The texture needs `COPY_SRC`.
    pub fn read_texture(
        &self,
        texture: &wgpu::Texture,
        bytes_per_pixel: u32,
    ) -> Result<Vec<u8>, Error> {
        readback::read_texture(&self.ctx.gpu, texture, bytes_per_pixel)
    }

    /// The EV100 to display `target` with, by the one metering policy: `exposure` itself when
    /// fixed, else metered on the target's luminance (read back only then) by [`auto_ev100`].
    pub fn meter(&self, target: &RenderTarget, exposure: Exposure) -> Result<f64, Error> {
        match exposure {
            Exposure::Ev100(ev) => Ok(ev),
            Exposure::Auto => Ok(auto_ev100(&self.read_luminance(target)?)),
        }
    }

    /// Reads the luminance attachment back (cd/m²).
    pub fn read_luminance(&self, target: &RenderTarget) -> Result<HdrImage, Error> {
        readback::read_hdr(&self.ctx.gpu, target.luminance_texture())
    }
    /// Reads the illuminance attachment back (lux).
    pub fn read_illuminance(&self, target: &RenderTarget) -> Result<HdrImage, Error> {
        readback::read_hdr(&self.ctx.gpu, target.illuminance_texture())
    }

    /// Renders one frame of `scene` and reads everything back: luminance, illuminance and the
    /// displayed 8-bit image (exposure metered on the luminance when `Auto`; false colour with
    /// its legend when asked for).
    pub fn render_image(
        &self,
        scene: &GpuScene,
        frame: &FrameSettings,
        output: &OutputSettings,
    ) -> Result<RenderedImage, Error> {
        let OutputSettings {
            width,
            height,
            exposure,
            tone_curve: curve,
            false_colour,
        } = *output;
        let target = self.create_target(width, height)?;
        self.render(scene, frame, &target);
        let luminance = self.read_luminance(&target)?;
        let illuminance = self.read_illuminance(&target)?;
        let ev100 = ev100_of(exposure, &luminance);
        let (display, scale) = match false_colour {
            Some(fc) => {
                let scale = fc.scale_for(&illuminance);
                (Display::FalseColour(scale.clone()), Some(scale))
            }
            None => (Display::Tone { ev100, curve }, None),
        };
        let ldr = texture_2d(
            &self.ctx.gpu.device,
            "display",
            width,
            height,
            LDR_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        );
        self.display(
            &target,
            &display,
            &ldr.create_view(&Default::default()),
            LDR_FORMAT,
        );
        let mut rgba8 = self.read_texture(&ldr, 4)?;
        if let Some(scale) = scale {
            gonio_scene::false_colour::draw_legend(&mut rgba8, width, height, &scale);
        }
        Ok(RenderedImage {
            luminance,
            illuminance,
            rgba8,
            ev100,
        })
    }
}
